set terminal pngcairo size 1600,805 font 'Sans,9'
set output 'fig1_toy.png'
set multiplot layout 4,4 title 'Fig. 1: 2D toy registration (blue circles: reference, red squares: reading; m) and weight fields w(e) of a reading point (normalised per panel)' font 'Sans,11'
set size ratio -1
set xrange [-0.537501:8.50501]
set yrange [-1.21088:1.61516]
unset key
unset colorbox
set tics font 'Sans,7'
set cbrange [0:1]
set palette defined (0 '#000004', 0.25 '#51127c', 0.5 '#b73779', 0.75 '#fc8961', 1 '#fcfdbf')
ref = "'fig1_toy_points.dat' index 0 using 1:2 with points pt 6 ps 0.6 lc rgb '#1f77b4'"
set title 'initial: nearest-neighbour matches'
plot 'fig1_toy_points.dat' index 2 using 1:2:3:4 with vectors nohead lc rgb '#999999', @ref, '' index 1 using 1:2 with points pt 4 ps 0.6 lc rgb '#d62728'
set title 'final: Cauchy MAD, k = 0.80'
plot @ref, 'fig1_toy_points.dat' index 3 using 1:2 with points pt 4 ps 0.6 lc rgb '#d62728'
set title 'L2'
plot 'fig1_toy_fields.dat' using 1:2:3 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'L1'
plot 'fig1_toy_fields.dat' using 1:2:4 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Huber MAD, k = 0.33'
plot 'fig1_toy_fields.dat' using 1:2:5 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Cauchy, k = 0.20'
plot 'fig1_toy_fields.dat' using 1:2:6 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Cauchy MAD, k = 0.80'
plot 'fig1_toy_fields.dat' using 1:2:7 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Cauchy Berg, σ* = 0.01'
plot 'fig1_toy_fields.dat' using 1:2:8 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'SC MAD, k = 1.00'
plot 'fig1_toy_fields.dat' using 1:2:9 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'GM MAD, k = 4.52'
plot 'fig1_toy_fields.dat' using 1:2:10 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Welsch MAD, k = 1.59'
plot 'fig1_toy_fields.dat' using 1:2:11 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Tukey MAD, k = 3.18'
plot 'fig1_toy_fields.dat' using 1:2:12 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Student, k = 0.16'
plot 'fig1_toy_fields.dat' using 1:2:13 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Max. Dist., d = 0.40'
plot 'fig1_toy_fields.dat' using 1:2:14 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Trim, f = 0.68'
plot 'fig1_toy_fields.dat' using 1:2:15 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
set title 'Var. Trim., λ = 1.91'
plot 'fig1_toy_fields.dat' using 1:2:16 with image, 'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'
unset multiplot
