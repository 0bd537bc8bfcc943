set terminal pngcairo size 900,600
set output 'coarsening.png'
set datafile separator ','
set logscale xy
set key bottom right
set xlabel 't (s)'
set ylabel 'stripe spacing L_x / n (cm)'
set title 'stripes scene: real-space stripe spacing, 8 runs'
set xrange [5:1000]
set yrange [5:45]
set ytics (5, 8, 10, 13.3, 20, 40)
plot 'coarsening.csv' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d8d8ff' title 'mean +- standard error', \
     's1.csv' using 1:(column(2) > 0 ? 40/column(2) : 1/0) with steps lc rgb '#a0a0a0' notitle, \
     's2.csv' using 1:(column(2) > 0 ? 40/column(2) : 1/0) with steps lc rgb '#a0a0a0' notitle, \
     's3.csv' using 1:(column(2) > 0 ? 40/column(2) : 1/0) with steps lc rgb '#a0a0a0' notitle, \
     's4.csv' using 1:(column(2) > 0 ? 40/column(2) : 1/0) with steps lc rgb '#a0a0a0' notitle, \
     's5.csv' using 1:(column(2) > 0 ? 40/column(2) : 1/0) with steps lc rgb '#a0a0a0' notitle, \
     's6.csv' using 1:(column(2) > 0 ? 40/column(2) : 1/0) with steps lc rgb '#a0a0a0' notitle, \
     's7.csv' using 1:(column(2) > 0 ? 40/column(2) : 1/0) with steps lc rgb '#a0a0a0' notitle, \
     's8.csv' using 1:(column(2) > 0 ? 40/column(2) : 1/0) with steps lc rgb '#a0a0a0' notitle, \
     'coarsening.csv' using 1:2 with lines lc rgb 'black' lw 2 title 'mean of the runs', \
     (x >= 50 && x <= 1000) ? 13.5116*x**-0.0192067 : 1/0 lc rgb 'red' lw 2 title 'c t^{-0.02}'
