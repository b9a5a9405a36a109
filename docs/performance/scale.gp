# The cost per particle-step and the memory per particle against the particle count (scripts/scale-sweep).
set terminal pngcairo size 900,420 font "sans,10"
set output png
set multiplot layout 1,2
set logscale x
set xlabel "particles"
set grid
set key bottom right
set format x "10^{%T}"
set xrange [5000:1.5e6]
set title "core time per particle and step (2 threads)"
set ylabel "ns per particle-step"
set yrange [0:*]
plot dat using ($2):(strcol(1) eq "Pbf" ? $4 : 1/0) with linespoints lw 2 title "PBF, 4 iterations", \
     dat using ($2):(strcol(1) eq "Dfsph" ? $4 : 1/0) with linespoints lw 2 title "DFSPH, 2 + 1 iterations"
set title "memory per particle (peak resident set over the start)"
set ylabel "bytes per particle"
set yrange [0:1200]
plot dat using ($2):(strcol(1) eq "Pbf" ? $5 : 1/0) with linespoints lw 2 title "PBF", \
     dat using ($2):(strcol(1) eq "Dfsph" ? $5 : 1/0) with linespoints lw 2 title "DFSPH", \
     1000 with lines dt 2 lc rgb "gray" title "1 kB"
unset multiplot
