# Drawn by sphdemo study validation from validation/*.dat
set terminal pngcairo size 720,440 font 'DejaVu Sans,11'
set grid
set key left top
set output 'martin_moyce.png'
set title 'Dam break: the surge front against Martin and Moyce (1952)'
set xlabel 'T = t sqrt(2g/a)'
set ylabel 'Z = x / a'
plot 'martin_moyce.dat' using 1:2 with points pt 7 ps 1.2 title 'Martin and Moyce 1952, measured', '' using 1:3 with linespoints lw 2 title 'sphdemo, the dam break scene with DFSPH'
set output 'slosh.png'
set title 'Sloshing: the rise at the end walls against the shaking frequency'
set xlabel 'f / f1 (f1 = sqrt(g k tanh(k H)) / 2 pi, the first mode)'
set ylabel 'highest rise over 4 s, mm'
set arrow from 1, graph 0 to 1, graph 1 nohead dt 2
plot 'slosh.dat' using 1:2 with linespoints lw 2 pt 7 title 'sphdemo: 0.4 m tank, 0.15 m of water, 4 mm shake'
unset arrow
