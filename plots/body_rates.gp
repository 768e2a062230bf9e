# Body-axis angular rates wx, wy (1/s) against time (s) in the style of the
# paper's Figs. 3 and 4 (right-hand, calculated panels), from two files of
# `cylstab simulate` (columns tau,...,t_s,wx,wy,wz = 1..11).
#   gnuplot -e "file1='a.csv'; title1='...'; file2='b.csv'; title2='...'; \
#               t0=600; t1=660; outfile='rates.png'" plots/body_rates.gp
if (!exists("outfile")) outfile = 'results/body_rates.png'
if (!exists("t0")) t0 = 0
if (!exists("t1")) t1 = 60
set terminal pngcairo size 1200,800 font ",11"
set output outfile
set datafile separator ","
set grid
set key top right
set xlabel "t (s)"
set ylabel "angular rate (1/s)"
set xrange [t0:t1]
set yrange [-4.4:4.4]
set multiplot layout 2,1
set title title1
plot file1 skip 1 using 8:9 with lines lw 1.2 lc rgb "#1f77b4" title "w_x (roll axis)", \
     file1 skip 1 using 8:10 with lines lw 1.2 lc rgb "#d62728" title "w_y (yaw axis)"
set title title2
plot file2 skip 1 using 8:9 with lines lw 1.2 lc rgb "#1f77b4" title "w_x (roll axis)", \
     file2 skip 1 using 8:10 with lines lw 1.2 lc rgb "#d62728" title "w_y (yaw axis)"
unset multiplot
