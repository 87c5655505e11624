set terminal pngcairo size 2100,900 font 'Sans,9'
set output 'fig3_distributions.png'
set multiplot layout 2,3 title "Fig. 3: errors at each filter's best parameter in each environment\n{/*0.8 box: quartiles, line: median, whiskers: 5th-95th percentiles}" font 'Sans,11'
set logscale y
set format y '10^{%L}'
set grid ytics mytics lc rgb '#dddddd'
set key off
set style fill solid 0.5 border -1
set boxwidth 0.6
set xrange [0.3:14.7]
set xtics rotate by 50 right font 'Sans,8' nomirror
set bmargin 9
set lmargin 9
set yrange [0.1849849664:16474.57916]
set title 'structured: translation'
set ylabel '|Δt| (mm)'
plot 'fig3_distributions.dat' index 0 using 1:2:3:4:5:12:xtic(13) with candlesticks whiskerbars 0.5 lc rgb variable, '' index 0 using 1:6:6:6:6 with candlesticks lw 2 lc rgb 'black'
set title 'semi-structured: translation'
set ylabel '|Δt| (mm)'
plot 'fig3_distributions.dat' index 1 using 1:2:3:4:5:12:xtic(13) with candlesticks whiskerbars 0.5 lc rgb variable, '' index 1 using 1:6:6:6:6 with candlesticks lw 2 lc rgb 'black'
set title 'unstructured: translation'
set ylabel '|Δt| (mm)'
plot 'fig3_distributions.dat' index 2 using 1:2:3:4:5:12:xtic(13) with candlesticks whiskerbars 0.5 lc rgb variable, '' index 2 using 1:6:6:6:6 with candlesticks lw 2 lc rgb 'black'
set yrange [0.003778388397:92.56613895]
set title 'structured: rotation'
set ylabel 'θ (deg)'
plot 'fig3_distributions.dat' index 0 using 1:7:8:9:10:12:xtic(13) with candlesticks whiskerbars 0.5 lc rgb variable, '' index 0 using 1:11:11:11:11 with candlesticks lw 2 lc rgb 'black'
set title 'semi-structured: rotation'
set ylabel 'θ (deg)'
plot 'fig3_distributions.dat' index 1 using 1:7:8:9:10:12:xtic(13) with candlesticks whiskerbars 0.5 lc rgb variable, '' index 1 using 1:11:11:11:11 with candlesticks lw 2 lc rgb 'black'
set title 'unstructured: rotation'
set ylabel 'θ (deg)'
plot 'fig3_distributions.dat' index 2 using 1:7:8:9:10:12:xtic(13) with candlesticks whiskerbars 0.5 lc rgb variable, '' index 2 using 1:11:11:11:11 with candlesticks lw 2 lc rgb 'black'
unset multiplot
