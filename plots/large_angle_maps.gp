# The regime maps of the two models on one figure: roll amplitude (top row)
# and yaw amplitude (bottom row) against nu, system (10) left, the
# large-angle model right, in the colours of plots/mode_map.gp (background
# bands: the up sweep's regimes; strip along the top: the down sweep's; up
# sweep filled circles, down sweep open triangles). The paper's
# observations (Figs. 3 and 4, nu = 2.28 and 2.6) and its beating onset
# (nu = 2.3) are marked.
#   gnuplot -e "small='results/large_angle_map_small.csv'; \
#               large='results/large_angle_map_large.csv'; \
#               outfile='results/large_angle_maps.png'" plots/large_angle_maps.gp
if (!exists("small")) small = 'results/large_angle_map_small.csv'
if (!exists("large")) large = 'results/large_angle_map_large.csv'
if (!exists("outfile")) outfile = 'results/large_angle_maps.png'

set terminal pngcairo size 1600,1000 font ",11"
set output outfile
set datafile separator ","
set datafile missing "nan"

# the regime colours of plots/mode_map.gp
ri(s) = s eq "yaw-only" ? 0 : s eq "constant-roll" ? 1 : s eq "beating" ? 2 : \
        s eq "irregular" ? 3 : s eq "diverged" ? 4 : s eq "rest" ? 6 : 5
col(i) = i == 0 ? 0x4a90d9 : i == 1 ? 0x2ca02c : i == 2 ? 0xd62728 : \
         i == 3 ? 0x9467bd : i == 4 ? 0x000000 : i == 6 ? 0xe8d8a0 : 0xaaaaaa
isup(s) = s eq "up"
isdown(s) = s eq "down"

files = small." ".large
title_of(k) = k == 1 ? "system (10): model = small" : "the large-angle model: model = large"
set multiplot layout 2,2 title "Regime maps of the two models: settled motion against the flow speed (default parameters)"
set grid
set xrange [0.5:3.5]
set style fill transparent solid 0.18 noborder
do for [row = 1:2] {
  do for [k = 1:2] {
    f = word(files, k)
    ymax = row == 1 ? 1.8 : 0.4
    c = row == 1 ? 5 : 6
    set yrange [0:ymax]
    set title title_of(k) noenhanced
    # the same plot area in every panel (only the right one has the key)
    if (k == 1) { set lmargin at screen 0.05; set rmargin at screen 0.44 } else { set lmargin at screen 0.50; set rmargin at screen 0.89 }
    set ylabel (row == 1 ? "roll amplitude A_{/Symbol g} (rad)" : "yaw (sideslip) amplitude A_{/Symbol b} (rad)")
    if (row == 2) { set xlabel "dimensionless flow speed {/Symbol n} = v / (g l)^{1/2}" } else { unset xlabel }
    set arrow 1 from 2.28, graph 0 to 2.28, graph 1 nohead dt 2 lw 1.5 lc rgb "#444444"
    set arrow 2 from 2.6, graph 0 to 2.6, graph 1 nohead dt 2 lw 1.5 lc rgb "#444444"
    set arrow 3 from 2.3, graph 0.9 to 3.5, graph 0.9 head filled size screen 0.008,20 lw 1.5 lc rgb "#d62728"
    set label 3 "paper: beating from 2.3 on" at 2.32, graph 0.86 left font ",9" tc rgb "#d62728"
    if (k == 2 && row == 1) { set key outside right top vertical } else { unset key }
    plot f skip 1 using 1:(isup(strcol(3)) ? 0.47 * ymax : NaN):(0.005):(0.47 * ymax):(col(ri(strcol(4)))) \
           with boxxyerror lc rgb variable notitle, \
         f skip 1 using 1:(isdown(strcol(3)) ? 0.97 * ymax : NaN):(0.005):(0.03 * ymax):(col(ri(strcol(4)))) \
           with boxxyerror fs solid 0.6 noborder lc rgb variable notitle, \
         for [r in "rest yaw-only constant-roll beating irregular diverged unsettled"] \
           1/0 with boxes lc rgb col(ri(r)) fs solid 0.5 title r, \
         f skip 1 using 1:(isup(strcol(3)) ? column(c) : NaN):(col(ri(strcol(4)))) \
           with points pt 7 ps 0.6 lc rgb variable title "up sweep", \
         f skip 1 using 1:(isdown(strcol(3)) ? column(c) : NaN):(col(ri(strcol(4)))) \
           with points pt 8 ps 0.8 lc rgb variable title "down sweep"
  }
}
unset multiplot
