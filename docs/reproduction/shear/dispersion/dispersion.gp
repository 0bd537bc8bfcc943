set terminal pngcairo size 900,600
set output 'dispersion.png'
set datafile separator ','
set key top right
set xlabel 'k = 2 pi m / L_x (1/cm)'
set ylabel 'growth rate sigma (1/s)'
set title 'layered state: interface growth rate per mode, 4 runs, fit over 0-40 s'
set x2tics ('80 cm' 0.0785398, '40' 0.15708, '20' 0.314159, '13.3' 0.471251, '10' 0.628319, '8' 0.785398)
set link x2
set grid x2tics
set zeroaxis
plot 'dispersion.csv' using 3:6 with points pt 7 ps 0.4 lc rgb '#c0c0c0' notitle, \
     'dispersion.csv' using 3:7 with points pt 7 ps 0.4 lc rgb '#c0c0c0' notitle, \
     'dispersion.csv' using 3:8 with points pt 7 ps 0.4 lc rgb '#c0c0c0' notitle, \
     'dispersion.csv' using 3:9 with points pt 7 ps 0.4 lc rgb '#c0c0c0' notitle, \
     'dispersion.csv' using 3:4 with linespoints lc rgb '#8080ff' pt 7 ps 0.6 title 'per mode, mean over the runs', \
     'dispersion_grouped.csv' using 3:5:6 with yerrorlines lc rgb 'black' lw 2 pt 7 title 'groups of 4 modes, mean +- standard error'
