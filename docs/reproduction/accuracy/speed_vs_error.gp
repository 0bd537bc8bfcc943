# speed_vs_error.csv columns: 1 backend, 6 observable, 7 error, 9 wall s per simulated s, 12 pareto
set terminal pngcairo size 1400,900 font ',10'
set output 'speed_vs_error.png'
set termoption noenhanced
set datafile separator ','
set logscale xy
set key outside right top
set xlabel 'cost: wall seconds per simulated second (one thread, 993 discs)'
set ylabel 'error against the converged reference (relative; phase in rad; segregation against its baseline)'
set title 'trayseg accuracy: error against cost; lines join each backend''s Pareto front'
sel(b,o,p) = (strcol(1) eq b && strcol(6) eq o && (p == 0 || column(12) == 1) && column(7) > 0) ? column(7) : NaN
plot 'speed_vs_error.csv' every ::1 using 9:(sel('reference','free_amplitude',0)) with points pt 1 lc rgb '#0072B2' title 'reference free_amplitude', \
     'speed_vs_error_pareto.dat' index 0 using 1:2 with lines lc rgb '#0072B2' dt 1 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','free_phase',0)) with points pt 2 lc rgb '#0072B2' title 'reference free_phase', \
     'speed_vs_error_pareto.dat' index 1 using 1:2 with lines lc rgb '#0072B2' dt 2 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','restitution',0)) with points pt 3 lc rgb '#0072B2' title 'reference restitution', \
     'speed_vs_error_pareto.dat' index 2 using 1:2 with lines lc rgb '#0072B2' dt 3 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','contact_time',0)) with points pt 4 lc rgb '#0072B2' title 'reference contact_time', \
     'speed_vs_error_pareto.dat' index 3 using 1:2 with lines lc rgb '#0072B2' dt 4 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','chain',0)) with points pt 5 lc rgb '#0072B2' title 'reference chain', \
     'speed_vs_error_pareto.dat' index 4 using 1:2 with lines lc rgb '#0072B2' dt 5 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','kT_big',0)) with points pt 6 lc rgb '#0072B2' title 'reference kT_big', \
     'speed_vs_error_pareto.dat' index 5 using 1:2 with lines lc rgb '#0072B2' dt 1 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','kT_small',0)) with points pt 7 lc rgb '#0072B2' title 'reference kT_small', \
     'speed_vs_error_pareto.dat' index 6 using 1:2 with lines lc rgb '#0072B2' dt 2 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','wall_pressure',0)) with points pt 8 lc rgb '#0072B2' title 'reference wall_pressure', \
     'speed_vs_error_pareto.dat' index 7 using 1:2 with lines lc rgb '#0072B2' dt 3 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','gr_distance',0)) with points pt 9 lc rgb '#0072B2' title 'reference gr_distance', \
     'speed_vs_error_pareto.dat' index 8 using 1:2 with lines lc rgb '#0072B2' dt 4 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','segregation_order',0)) with points pt 10 lc rgb '#0072B2' title 'reference segregation_order', \
     'speed_vs_error_pareto.dat' index 9 using 1:2 with lines lc rgb '#0072B2' dt 5 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','segregation_order_cg',0)) with points pt 11 lc rgb '#0072B2' title 'reference segregation_order_cg', \
     'speed_vs_error_pareto.dat' index 10 using 1:2 with lines lc rgb '#0072B2' dt 1 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','stripe_count',0)) with points pt 12 lc rgb '#0072B2' title 'reference stripe_count', \
     'speed_vs_error_pareto.dat' index 11 using 1:2 with lines lc rgb '#0072B2' dt 2 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('reference','stripe_count_rs',0)) with points pt 13 lc rgb '#0072B2' title 'reference stripe_count_rs', \
     'speed_vs_error_pareto.dat' index 12 using 1:2 with lines lc rgb '#0072B2' dt 3 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','free_amplitude',0)) with points pt 1 lc rgb '#D55E00' title 'box2d free_amplitude', \
     'speed_vs_error_pareto.dat' index 13 using 1:2 with lines lc rgb '#D55E00' dt 1 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','free_phase',0)) with points pt 2 lc rgb '#D55E00' title 'box2d free_phase', \
     'speed_vs_error_pareto.dat' index 14 using 1:2 with lines lc rgb '#D55E00' dt 2 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','restitution',0)) with points pt 3 lc rgb '#D55E00' title 'box2d restitution', \
     'speed_vs_error_pareto.dat' index 15 using 1:2 with lines lc rgb '#D55E00' dt 3 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','contact_time',0)) with points pt 4 lc rgb '#D55E00' title 'box2d contact_time', \
     'speed_vs_error_pareto.dat' index 16 using 1:2 with lines lc rgb '#D55E00' dt 4 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','chain',0)) with points pt 5 lc rgb '#D55E00' title 'box2d chain', \
     'speed_vs_error_pareto.dat' index 17 using 1:2 with lines lc rgb '#D55E00' dt 5 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','kT_big',0)) with points pt 6 lc rgb '#D55E00' title 'box2d kT_big', \
     'speed_vs_error_pareto.dat' index 18 using 1:2 with lines lc rgb '#D55E00' dt 1 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','kT_small',0)) with points pt 7 lc rgb '#D55E00' title 'box2d kT_small', \
     'speed_vs_error_pareto.dat' index 19 using 1:2 with lines lc rgb '#D55E00' dt 2 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','wall_pressure',0)) with points pt 8 lc rgb '#D55E00' title 'box2d wall_pressure', \
     'speed_vs_error_pareto.dat' index 20 using 1:2 with lines lc rgb '#D55E00' dt 3 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','gr_distance',0)) with points pt 9 lc rgb '#D55E00' title 'box2d gr_distance', \
     'speed_vs_error_pareto.dat' index 21 using 1:2 with lines lc rgb '#D55E00' dt 4 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','segregation_order',0)) with points pt 10 lc rgb '#D55E00' title 'box2d segregation_order', \
     'speed_vs_error_pareto.dat' index 22 using 1:2 with lines lc rgb '#D55E00' dt 5 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','segregation_order_cg',0)) with points pt 11 lc rgb '#D55E00' title 'box2d segregation_order_cg', \
     'speed_vs_error_pareto.dat' index 23 using 1:2 with lines lc rgb '#D55E00' dt 1 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','stripe_count',0)) with points pt 12 lc rgb '#D55E00' title 'box2d stripe_count', \
     'speed_vs_error_pareto.dat' index 24 using 1:2 with lines lc rgb '#D55E00' dt 2 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('box2d','stripe_count_rs',0)) with points pt 13 lc rgb '#D55E00' title 'box2d stripe_count_rs', \
     'speed_vs_error_pareto.dat' index 25 using 1:2 with lines lc rgb '#D55E00' dt 3 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','free_amplitude',0)) with points pt 1 lc rgb '#009E73' title 'lammps free_amplitude', \
     'speed_vs_error_pareto.dat' index 26 using 1:2 with lines lc rgb '#009E73' dt 1 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','free_phase',0)) with points pt 2 lc rgb '#009E73' title 'lammps free_phase', \
     'speed_vs_error_pareto.dat' index 27 using 1:2 with lines lc rgb '#009E73' dt 2 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','restitution',0)) with points pt 3 lc rgb '#009E73' title 'lammps restitution', \
     'speed_vs_error_pareto.dat' index 28 using 1:2 with lines lc rgb '#009E73' dt 3 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','contact_time',0)) with points pt 4 lc rgb '#009E73' title 'lammps contact_time', \
     'speed_vs_error_pareto.dat' index 29 using 1:2 with lines lc rgb '#009E73' dt 4 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','chain',0)) with points pt 5 lc rgb '#009E73' title 'lammps chain', \
     'speed_vs_error_pareto.dat' index 30 using 1:2 with lines lc rgb '#009E73' dt 5 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','kT_big',0)) with points pt 6 lc rgb '#009E73' title 'lammps kT_big', \
     'speed_vs_error_pareto.dat' index 31 using 1:2 with lines lc rgb '#009E73' dt 1 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','kT_small',0)) with points pt 7 lc rgb '#009E73' title 'lammps kT_small', \
     'speed_vs_error_pareto.dat' index 32 using 1:2 with lines lc rgb '#009E73' dt 2 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','wall_pressure',0)) with points pt 8 lc rgb '#009E73' title 'lammps wall_pressure', \
     'speed_vs_error_pareto.dat' index 33 using 1:2 with lines lc rgb '#009E73' dt 3 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','gr_distance',0)) with points pt 9 lc rgb '#009E73' title 'lammps gr_distance', \
     'speed_vs_error_pareto.dat' index 34 using 1:2 with lines lc rgb '#009E73' dt 4 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','segregation_order',0)) with points pt 10 lc rgb '#009E73' title 'lammps segregation_order', \
     'speed_vs_error_pareto.dat' index 35 using 1:2 with lines lc rgb '#009E73' dt 5 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','segregation_order_cg',0)) with points pt 11 lc rgb '#009E73' title 'lammps segregation_order_cg', \
     'speed_vs_error_pareto.dat' index 36 using 1:2 with lines lc rgb '#009E73' dt 1 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','stripe_count',0)) with points pt 12 lc rgb '#009E73' title 'lammps stripe_count', \
     'speed_vs_error_pareto.dat' index 37 using 1:2 with lines lc rgb '#009E73' dt 2 notitle, \
     'speed_vs_error.csv' every ::1 using 9:(sel('lammps','stripe_count_rs',0)) with points pt 13 lc rgb '#009E73' title 'lammps stripe_count_rs', \
     'speed_vs_error_pareto.dat' index 38 using 1:2 with lines lc rgb '#009E73' dt 3 notitle
