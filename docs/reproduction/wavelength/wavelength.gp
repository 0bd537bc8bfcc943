# Stripe wavelength against the drive: phase_diagram.csv of
#   trayseg sweep scenarios/stripes.toml --grid tray.amplitude=0.6,1.2,2.4 \
#     --grid tray.frequency=8,12,16 --set run.dt=2e-5 --jobs 1 --out runs/wavelength
# (columns: 2 amplitude (cm), 3 frequency (Hz), 5 class, 7 m*). The wavelength
# is Lx / m* = 40 / m* cm; filled: striped (LS/CS), open: no stripes (M/G).
# Redraw: gnuplot wavelength.gp
set terminal pngcairo size 900,600 font ',11'
set output 'wavelength.png'
set datafile separator ','
set xlabel 'tray amplitude A (cm)'
set ylabel 'stripe wavelength L_x / m* (cm)'
set title 'Stripe wavelength at 100 s, (Phi_s, Phi_b) = (0.34, 0.30), L_x = 40 cm'
set key top left
set grid
set xrange [0:2.7]
set yrange [0:*]
striped(c) = (strcol(5) eq 'LS' || strcol(5) eq 'CS')
lam(f, want) = (column(3) == f && striped(0) == want && column(7) > 0) ? 40.0 / column(7) : NaN
plot for [f in "8 12 16"] 'phase_diagram.csv' every ::1 using 2:(lam(f+0, 1)) with linespoints pt 7 ps 1.5 lw 2 title sprintf('nu = %s Hz, striped', f), \
     for [f in "8 12 16"] 'phase_diagram.csv' every ::1 using 2:(lam(f+0, 0)) with points pt 6 ps 1.5 title sprintf('nu = %s Hz, no stripes', f)
