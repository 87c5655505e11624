set terminal pngcairo size 1520,1075 font 'Sans,9'
set output 'fig2_parameters.png'
set multiplot title 'Fig. 2: median translation error vs parameter, all environments and overlaps' font 'Sans,11'
set logscale y
set yrange [9.986495891:1405.36329]
set grid xtics ytics mytics lc rgb '#dddddd'
set ylabel 'median |Δt| (mm)'
set key off
set lmargin 9
set rmargin 3
set bmargin 3.5
set tmargin 1.8
set origin 0,0.6604651163
set size 0.25,0.2976744186
set title 'Huber MAD'
set xlabel 'k'
set logscale x
set format x '10^{%L}'
unset object 1
set object 1 rect from 0.000316227766, graph 0 to 0.000316227766, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 0 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 0 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 1 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 1 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 1 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0.25,0.6604651163
set size 0.25,0.2976744186
set title 'Cauchy'
set xlabel 'k'
set logscale x
set format x '10^{%L}'
unset object 1
set object 1 rect from 1e-06, graph 0 to 0.2682695795, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 2 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 2 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 3 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 3 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 3 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0.5,0.6604651163
set size 0.25,0.2976744186
set title 'Cauchy MAD'
set xlabel 'k'
set logscale x
set format x '10^{%L}'
unset object 1
set object 1 rect from 1e-06, graph 0 to 0.719685673, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 4 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 4 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 5 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 5 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 5 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0.75,0.6604651163
set size 0.25,0.2976744186
set title 'Cauchy Berg'
set xlabel 'target scale σ* (m)'
set logscale x
set format x '10^{%L}'
unset object 1
set object 1 rect from 1e-06, graph 0 to 0.1, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 6 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 6 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 7 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 7 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 7 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0,0.3627906977
set size 0.25,0.2976744186
set title 'SC MAD'
set xlabel 'k'
set logscale x
set format x '10^{%L}'
unset object 1
set object 1 rect from 0.1, graph 0 to 1.930697729, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 8 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 8 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 9 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 9 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 9 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0.25,0.3627906977
set size 0.25,0.2976744186
set title 'GM MAD'
set xlabel 'k'
set logscale x
set format x '10^{%L}'
unset object 1
set object 1 rect from 0.1, graph 0 to 1.930697729, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 10 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 10 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 11 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 11 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 11 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0.5,0.3627906977
set size 0.25,0.2976744186
set title 'Welsch MAD'
set xlabel 'k'
set logscale x
set format x '10^{%L}'
unset object 1
set object 1 rect from 0.2682695795, graph 0 to 1.930697729, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 12 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 12 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 13 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 13 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 13 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0.75,0.3627906977
set size 0.25,0.2976744186
set title 'Tukey MAD'
set xlabel 'k'
set logscale x
set format x '10^{%L}'
unset object 1
set object 1 rect from 0.719685673, graph 0 to 1.930697729, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 14 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 14 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 15 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 15 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 15 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0,0.06511627907
set size 0.25,0.2976744186
set title 'Student'
set xlabel 'k'
set logscale x
set format x '10^{%L}'
unset object 1
set object 1 rect from 0.1, graph 0 to 100, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 16 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 16 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 17 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 17 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 17 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0.25,0.06511627907
set size 0.25,0.2976744186
set title 'Max. Dist.'
set xlabel 'max. distance (m)'
unset logscale x
set format x '%g'
unset object 1
set object 1 rect from 0.48, graph 0 to 1.24, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 18 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 18 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 19 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 19 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 19 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0.5,0.06511627907
set size 0.25,0.2976744186
set title 'Trim'
set xlabel 'overlap ratio f'
unset logscale x
set format x '%g'
unset object 1
set object 1 rect from 0.2000008, graph 0 to 0.6000004, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 20 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 20 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 21 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 21 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 21 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0.75,0.06511627907
set size 0.25,0.2976744186
set title 'Var. Trim.'
set xlabel 'λ'
unset logscale x
set format x '%g'
unset object 1
set object 1 rect from 0.8, graph 0 to 0.8, graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder
plot 'fig2_parameters.dat' index 22 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index 22 using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f', 134.3572687 with lines dt 2 lw 2 lc rgb '#ff7f0e' title '', 936.9088598 with lines dt 2 lw 2 lc rgb '#7f7f7f' title '', '' index 23 using 1:($3 == 0 ? $2 : NaN) with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4', '' index 23 using 1:($3 == 1 ? $2 : NaN) with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd', '' index 23 using 1:($3 == 2 ? $2 : NaN) with points pt 8 ps 3 lw 2 lc rgb '#d62728'
set origin 0,0
set size 1,0.06511627907
unset title
unset xlabel
unset ylabel
unset logscale
unset object 1
unset border
unset tics
unset grid
set xrange [0:1]
set yrange [0:1]
set key on horizontal center center samplen 4 width 2 font 'Sans,10'
plot NaN with linespoints pt 7 lw 1.5 lc rgb 'black' title 'median, all environments', NaN with lines dt 2 lw 2 lc rgb '#ff7f0e' title 'L1', NaN with lines dt 2 lw 2 lc rgb '#7f7f7f' title 'L2', NaN with boxes fs solid 1.0 lc rgb '#d8eed8' title 'flat valley (below L1)', NaN with points pt 7 ps 1.2 lc rgb '#2ca25f' title 'in the valley', NaN with points pt 4 ps 1.8 lw 2 lc rgb '#1f77b4' title 'structured best', NaN with points pt 6 ps 2.4 lw 2 lc rgb '#9467bd' title 'semi-structured best', NaN with points pt 8 ps 3 lw 2 lc rgb '#d62728' title 'unstructured best'
unset multiplot
