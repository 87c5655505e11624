set terminal pngcairo size 1200,800 font ',10'
set output 'fig4.png'
set title 'Simulated indoor-outdoor route (360 scans, 170 m): scan-to-map ICP'
set size ratio -1
set grid
set key outside right
set xlabel 'x (m)'
set ylabel 'y (m)'
plot 'fig4.dat' index 0 with lines lc rgb 'black' lw 2 title 'reference', 'fig4.dat' index 0 every ::359 with points pt 6 ps 2 lc rgb 'black' lw 2 notitle, \
  'fig4.dat' index 1 with lines lc rgb '#e41a1c' lw 1.2 title 'Cauchy MAD 0.4', 'fig4.dat' index 1 every ::359 with points pt 6 ps 2 lc rgb '#e41a1c' lw 1.2 notitle, \
  'fig4.dat' index 2 with lines lc rgb '#377eb8' lw 1.2 title 'Cauchy MAD 0.8', 'fig4.dat' index 2 every ::359 with points pt 6 ps 2 lc rgb '#377eb8' lw 1.2 notitle, \
  'fig4.dat' index 3 with lines lc rgb '#4daf4a' lw 1.2 title 'Cauchy MAD 1.6', 'fig4.dat' index 3 every ::359 with points pt 6 ps 2 lc rgb '#4daf4a' lw 1.2 notitle, \
  'fig4.dat' index 4 with lines lc rgb '#984ea3' lw 1.2 title 'Var. Trim. 1.0', 'fig4.dat' index 4 every ::359 with points pt 6 ps 2 lc rgb '#984ea3' lw 1.2 notitle, \
  'fig4.dat' index 5 with lines lc rgb '#ff7f00' lw 1.2 title 'Var. Trim. 1.91', 'fig4.dat' index 5 every ::359 with points pt 6 ps 2 lc rgb '#ff7f00' lw 1.2 notitle, \
  'fig4.dat' index 6 with lines lc rgb '#a65628' lw 1.2 title 'Var. Trim. 3.0', 'fig4.dat' index 6 every ::359 with points pt 6 ps 2 lc rgb '#a65628' lw 1.2 notitle, \
  'fig4.dat' index 7 with lines lc rgb '#f781bf' lw 1.2 title 'L1', 'fig4.dat' index 7 every ::359 with points pt 6 ps 2 lc rgb '#f781bf' lw 1.2 notitle, \
  'fig4.dat' index 8 with lines lc rgb '#999999' lw 1.2 title 'L2', 'fig4.dat' index 8 every ::359 with points pt 6 ps 2 lc rgb '#999999' lw 1.2 notitle
