# A gyroscope record beside the model, in the layout of the paper's Figs. 3
# and 4: the measured body-axis rates on the left, the calculated ones on
# the right, the same time axis and the same rate scale (the gyroscope's
# full scale, +-4.4 1/s), w_x (roll axis) above w_y (yaw axis). The data:
# the CSV of `cylstab compare --rates-out FILE` (t_s,wx_record,wy_record,
# wx_model,wy_model).
#   gnuplot -e "datafile='rates.csv'; title0='nu = 2.6, 8.1 m/s'; \
#               outfile='compare.png'" plots/compare.gp
# Optional: t0, t1 (s) to show a part; ymax (1/s, default 4.4).
if (!exists("datafile")) datafile = 'results/compare_rates.csv'
if (!exists("outfile")) outfile = 'results/compare.png'
if (!exists("title0")) title0 = ''
if (!exists("ymax")) ymax = 4.4
set terminal pngcairo size 1400,800 font ",11"
set output outfile
set datafile separator ","
set grid
set key top right
set yrange [-ymax:ymax]
if (exists("t0") && exists("t1")) set xrange [t0:t1]; else set autoscale x
set multiplot layout 2,2 title title0
set ylabel "w_x (1/s)"
set title "measured (record)"
plot datafile skip 1 using 1:2 with lines lw 1.0 lc rgb "#1f77b4" title "w_x"
set title "model"
plot datafile skip 1 using 1:4 with lines lw 1.0 lc rgb "#1f77b4" title "w_x"
set xlabel "t (s)"
set ylabel "w_y (1/s)"
set title ""
plot datafile skip 1 using 1:3 with lines lw 1.0 lc rgb "#d62728" title "w_y"
plot datafile skip 1 using 1:5 with lines lw 1.0 lc rgb "#d62728" title "w_y"
unset multiplot
