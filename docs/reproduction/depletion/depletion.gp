# depletion.png from depletion.csv (trayseg depletion); redraw with: gnuplot depletion.gp
set terminal pngcairo size 900,800 font 'sans,11'
set output 'depletion.png'
set datafile separator ','
set key top right
set multiplot layout 2,1 title 'Two fixed big discs in small discs: mean force and potential'
set grid
set xlabel 'surface gap r (cm)'
set ylabel 'F (dyn), > 0 repulsive'
set arrow 1 from 0.7, graph 0 to 0.7, graph 1 nohead dt 2 lc rgb '#888888'
set label 1 'r = D_s' at 0.7, graph 0.92 offset 0.5,0
plot 'depletion.csv' skip 1 using 1:2:3 with yerrorlines pt 7 ps 0.6 lc rgb '#0072B2' title 'F(r)', 0 with lines lc rgb 'black' notitle
set ylabel 'V / kT,  kT = Gamma / mu_s'
plot 'depletion.csv' skip 1 using 1:4:5 with yerrorlines pt 7 ps 0.6 lc rgb '#D55E00' title 'V(r) / kT', 0 with lines lc rgb 'black' notitle
unset multiplot
