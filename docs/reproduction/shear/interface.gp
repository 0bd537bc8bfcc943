# Fig. 4 (shear instability): interface modes |h_m|(t) of runs/shear, from
# `trayseg analyze runs/shear --out docs/reproduction/shear` (interface_spectrum.csv:
# t, h1..h80 in cm; mode m has wavelength 320/m cm). Redraw: gnuplot interface.gp
set terminal pngcairo size 1100,650 font ',11'
set output 'interface.png'
set datafile separator ','
set logscale y
set key outside right top title 'mode m (wavelength)'
set xlabel 't (s)'
set ylabel '|h_m| (cm)'
set title 'Interface modulation of the layered 320 x 20 cm tray (D_s = D_b = 1 cm, reference, dt = 2e-5 s)'
set grid
plot 'interface_spectrum.csv' every ::1 using 1:(column(5))  with lines lw 2 title 'm = 4 (80 cm)', \
     ''                       every ::1 using 1:(column(9))  with lines lw 2 title 'm = 8 (40 cm)', \
     ''                       every ::1 using 1:(column(14)) with lines lw 2 title 'm = 13 (24.6 cm)', \
     ''                       every ::1 using 1:(column(17)) with lines lw 2 title 'm = 16 (20 cm)', \
     ''                       every ::1 using 1:(column(24)) with lines lw 2 title 'm = 23 (13.9 cm)', \
     ''                       every ::1 using 1:(column(41)) with lines lw 1 dt 2 title 'm = 40 (8 cm)'
