# The regime map of `cylstab map` (results/map.csv): roll and yaw amplitude
# against the speed nu, coloured by regime; the background bands are the up
# sweep's regimes, the strip along the top the down sweep's. Up sweep:
# filled circles, down sweep: open triangles. The paper's observations
# (Figs. 3 and 4) are marked at nu = 2.28 and 2.6.
#   gnuplot -e "datafile='results/map.csv'; outfile='results/mode_map.png'" \
#           plots/mode_map.gp
if (!exists("datafile")) datafile = 'results/map.csv'
if (!exists("outfile")) outfile = 'results/mode_map.png'

set terminal pngcairo size 1200,900 font ",11"
set output outfile
set datafile separator ","
set datafile missing "nan"

ri(s) = s eq "yaw-only" ? 0 : s eq "constant-roll" ? 1 : s eq "beating" ? 2 : \
        s eq "irregular" ? 3 : s eq "diverged" ? 4 : s eq "rest" ? 6 : 5
col(i) = i == 0 ? 0x4a90d9 : i == 1 ? 0x2ca02c : i == 2 ? 0xd62728 : \
         i == 3 ? 0x9467bd : i == 4 ? 0x000000 : i == 6 ? 0xe8d8a0 : 0xaaaaaa
isup(s) = s eq "up"
isdown(s) = s eq "down"

set multiplot layout 2,1 title "cylstab regime map: settled motion against the flow speed"
set grid
set xrange [0.5:3.5]
set key outside right top vertical
# the same plot area in both panels (the keys differ in width), so that a
# speed lies at the same height on the page in both
set lmargin at screen 0.07
set rmargin at screen 0.84
set style fill transparent solid 0.18 noborder

# the paper's observations
set arrow 1 from 2.28, graph 0 to 2.28, graph 1 nohead dt 2 lw 1.5 lc rgb "#444444"
set arrow 2 from 2.6, graph 0 to 2.6, graph 1 nohead dt 2 lw 1.5 lc rgb "#444444"
set label 1 "paper Fig. 3:\nconstant amplitude" at 2.28, graph 0.88 right offset -0.5,0 font ",9"
set label 2 "paper Fig. 4:\nbeating" at 2.6, graph 0.45 left offset 0.5,0 font ",9"

# background: the up sweep's regime; strip along the top: the down sweep's
ymax = 1.8
set ylabel "roll amplitude A_{/Symbol g} (rad)"
set yrange [0:ymax]
plot datafile skip 1 using 1:(isup(strcol(3)) ? 0.47 * ymax : NaN):(0.005):(0.47 * ymax):(col(ri(strcol(4)))) \
       with boxxyerror lc rgb variable notitle, \
     datafile skip 1 using 1:(isdown(strcol(3)) ? 0.97 * ymax : NaN):(0.005):(0.03 * ymax):(col(ri(strcol(4)))) \
       with boxxyerror fs solid 0.6 noborder lc rgb variable notitle, \
     for [r in "rest yaw-only constant-roll beating irregular diverged unsettled"] \
       1/0 with boxes lc rgb col(ri(r)) fs solid 0.5 title r, \
     datafile skip 1 using 1:(isup(strcol(3)) ? $5 : NaN):(col(ri(strcol(4)))) \
       with points pt 7 ps 0.7 lc rgb variable title "up sweep", \
     datafile skip 1 using 1:(isdown(strcol(3)) ? $5 : NaN):(col(ri(strcol(4)))) \
       with points pt 8 ps 0.9 lc rgb variable title "down sweep", \
     0.05 with lines dt 3 lc rgb "#888888" title "roll\\_amp\\_min"

unset label 1
unset label 2
set xlabel "dimensionless flow speed {/Symbol n} = v / (g l)^{1/2}"
set ylabel "yaw (sideslip) amplitude A_{/Symbol b} (rad)"
ymax = 0.4
set yrange [0:ymax]
plot datafile skip 1 using 1:(isup(strcol(3)) ? 0.47 * ymax : NaN):(0.005):(0.47 * ymax):(col(ri(strcol(4)))) \
       with boxxyerror lc rgb variable notitle, \
     datafile skip 1 using 1:(isdown(strcol(3)) ? 0.97 * ymax : NaN):(0.005):(0.03 * ymax):(col(ri(strcol(4)))) \
       with boxxyerror fs solid 0.6 noborder lc rgb variable notitle, \
     datafile skip 1 using 1:(isup(strcol(3)) ? $6 : NaN):(col(ri(strcol(4)))) \
       with points pt 7 ps 0.7 lc rgb variable title "up sweep", \
     datafile skip 1 using 1:(isdown(strcol(3)) ? $6 : NaN):(col(ri(strcol(4)))) \
       with points pt 8 ps 0.9 lc rgb variable title "down sweep"
unset multiplot
