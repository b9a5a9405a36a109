# Drawn by sphdemo study accuracy from study.csv (gnuplot 5)
set datafile separator ','
set grid
set logscale x
set key off
set xlabel 'wall time per simulated second (ms)'
set style line 1 lc rgb '#1f77b4' lw 2 pt 7 ps 1.2
set style line 2 lc rgb '#d62728' pt 2 ps 2 lw 2
set terminal pngcairo noenhanced size 640,420 font 'DejaVu Sans,10'
set output 'study_stiffness.png'
set title 'Stiffness B (labels: Pa), hydrostatic tank'
set ylabel 'bottom density error (%)'
set logscale y
set yrange [*:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'stiffness' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'stiffness' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'stiffness' && $11 == 0 ? $7 : 1/0):6 with points ls 2
unset output
set terminal pngcairo noenhanced size 640,420 font 'DejaVu Sans,10'
set output 'study_dt.png'
set title 'Fixed dt at B = 1e5 Pa (labels: s; x = unstable)'
set ylabel 'bottom density error (%)'
set logscale y
set yrange [*:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'dt' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'dt' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'dt' && $11 == 0 ? $7 : 1/0):6 with points ls 2
unset output
set terminal pngcairo noenhanced size 640,420 font 'DejaVu Sans,10'
set output 'study_spacing.png'
set title 'Spacing on the dam break (labels: m)'
set ylabel 'surge-front error (%)'
unset logscale y
set yrange [0:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'spacing' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'spacing' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'spacing' && $11 == 0 ? $7 : 1/0):6 with points ls 2
unset output
set terminal pngcairo noenhanced size 640,420 font 'DejaVu Sans,10'
set output 'study_kernel.png'
set title 'Kernel at equal h, hydrostatic tank'
set ylabel 'pressure error (%)'
unset logscale y
set yrange [0:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'kernel' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'kernel' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'kernel' && $11 == 0 ? $7 : 1/0):6 with points ls 2
unset output
set terminal pngcairo noenhanced size 640,420 font 'DejaVu Sans,10'
set output 'study_boundary.png'
set title 'Boundary method, hydrostatic tank'
set ylabel 'pressure error (%)'
unset logscale y
set yrange [0:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'boundary' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'boundary' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'boundary' && $11 == 0 ? $7 : 1/0):6 with points ls 2
unset output
set terminal pngcairo noenhanced size 640,420 font 'DejaVu Sans,10'
set output 'study_surface_step.png'
set title 'Marching-cubes step (labels: fraction of h)'
set ylabel 'volume error (%)'
set logscale y
set yrange [*:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'surface_step' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'surface_step' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'surface_step' && $11 == 0 ? $7 : 1/0):6 with points ls 2
unset output
set terminal pngcairo noenhanced size 640,420 font 'DejaVu Sans,10'
set output 'study_surface_tension.png'
set title 'Rayleigh frequency of a free drop against spacing (labels: m)'
set ylabel 'Rayleigh frequency error (%)'
set logscale y
set yrange [*:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'surface_tension' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'surface_tension' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'surface_tension' && $11 == 0 ? $7 : 1/0):6 with points ls 2
unset output
set terminal pngcairo noenhanced size 760,480 font 'DejaVu Sans,10'
set output 'study_pressure_solver.png'
set title 'Pressure solvers: average compression against time (tank: solid, dam break: dashed)'
set logscale xy
set xlabel 'wall ms per simulated second'
set ylabel 'average compression (%)'
set key outside right
plot 'study.csv' every ::1 using (strcol(1) eq 'pressure_solver' && strcol(14) eq 'wcsph' && strcol(2) eq 'hydrostatic (narrowed tank)' ? $7 : 1/0):15 with linespoints lw 2 pt 7 dt 1 lc rgb '#1f77b4' title 'wcsph, tank', 'study.csv' every ::1 using (strcol(1) eq 'pressure_solver' && strcol(14) eq 'wcsph' && strcol(2) eq 'dam_break' ? $7 : 1/0):15 with linespoints lw 2 pt 7 dt 2 lc rgb '#1f77b4' title 'wcsph, dam break', 'study.csv' every ::1 using (strcol(1) eq 'pressure_solver' && strcol(14) eq 'dfsph' && strcol(2) eq 'hydrostatic (narrowed tank)' ? $7 : 1/0):15 with linespoints lw 2 pt 7 dt 1 lc rgb '#d62728' title 'dfsph, tank', 'study.csv' every ::1 using (strcol(1) eq 'pressure_solver' && strcol(14) eq 'dfsph' && strcol(2) eq 'dam_break' ? $7 : 1/0):15 with linespoints lw 2 pt 7 dt 2 lc rgb '#d62728' title 'dfsph, dam break', 'study.csv' every ::1 using (strcol(1) eq 'pressure_solver' && strcol(14) eq 'pbf' && strcol(2) eq 'hydrostatic (narrowed tank)' ? $7 : 1/0):15 with linespoints lw 2 pt 7 dt 1 lc rgb '#2ca02c' title 'pbf, tank', 'study.csv' every ::1 using (strcol(1) eq 'pressure_solver' && strcol(14) eq 'pbf' && strcol(2) eq 'dam_break' ? $7 : 1/0):15 with linespoints lw 2 pt 7 dt 2 lc rgb '#2ca02c' title 'pbf, dam break'
unset logscale
unset key
set terminal pngcairo noenhanced size 760,480 font 'DejaVu Sans,10'
set output 'study_viscosity.png'
set title 'Viscosity on a shear wave: cost against mu (labels: decay-rate error, %)'
set logscale xy
set xlabel 'mu (Pa s)'
set ylabel 'wall ms per simulated second'
set key top left
plot 'study.csv' every ::1 using (strcol(1) eq 'viscosity' && strcol(14) eq 'explicit' ? $4 : 1/0):7 with linespoints lw 2 pt 7 lc rgb '#1f77b4' title 'explicit', '' every ::1 using (strcol(1) eq 'viscosity' && strcol(14) eq 'explicit' ? $4 : 1/0):7:(sprintf('%.2g', $6)) with labels offset char 0,1 font ',9' notitle, 'study.csv' every ::1 using (strcol(1) eq 'viscosity' && strcol(14) eq 'implicit' ? $4 : 1/0):7 with linespoints lw 2 pt 7 lc rgb '#d62728' title 'implicit', '' every ::1 using (strcol(1) eq 'viscosity' && strcol(14) eq 'implicit' ? $4 : 1/0):7:(sprintf('%.2g', $6)) with labels offset char 0,1 font ',9' notitle
unset logscale
unset key
set xlabel 'wall time per simulated second (ms)'
set logscale x
set terminal pngcairo noenhanced size 1500,1300 font 'DejaVu Sans,10'
set output 'study.png'
set multiplot layout 3,3 title 'What accuracy costs in time (sphdemo study accuracy)'
set title 'Stiffness B (labels: Pa), hydrostatic tank'
set ylabel 'bottom density error (%)'
set logscale y
set yrange [*:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'stiffness' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'stiffness' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'stiffness' && $11 == 0 ? $7 : 1/0):6 with points ls 2
set title 'Fixed dt at B = 1e5 Pa (labels: s; x = unstable)'
set ylabel 'bottom density error (%)'
set logscale y
set yrange [*:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'dt' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'dt' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'dt' && $11 == 0 ? $7 : 1/0):6 with points ls 2
set title 'Spacing on the dam break (labels: m)'
set ylabel 'surge-front error (%)'
unset logscale y
set yrange [0:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'spacing' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'spacing' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'spacing' && $11 == 0 ? $7 : 1/0):6 with points ls 2
set title 'Kernel at equal h, hydrostatic tank'
set ylabel 'pressure error (%)'
unset logscale y
set yrange [0:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'kernel' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'kernel' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'kernel' && $11 == 0 ? $7 : 1/0):6 with points ls 2
set title 'Boundary method, hydrostatic tank'
set ylabel 'pressure error (%)'
unset logscale y
set yrange [0:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'boundary' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'boundary' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'boundary' && $11 == 0 ? $7 : 1/0):6 with points ls 2
set title 'Marching-cubes step (labels: fraction of h)'
set ylabel 'volume error (%)'
set logscale y
set yrange [*:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'surface_step' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'surface_step' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'surface_step' && $11 == 0 ? $7 : 1/0):6 with points ls 2
set title 'Rayleigh frequency of a free drop against spacing (labels: m)'
set ylabel 'Rayleigh frequency error (%)'
set logscale y
set yrange [*:*]
plot 'study.csv' every ::1 using (strcol(1) eq 'surface_tension' ? $7 : 1/0):6 with linespoints ls 1, '' every ::1 using (strcol(1) eq 'surface_tension' ? $7 : 1/0):6:4 with labels offset char 1,1 font ',9', '' every ::1 using (strcol(1) eq 'surface_tension' && $11 == 0 ? $7 : 1/0):6 with points ls 2
unset multiplot
unset output
