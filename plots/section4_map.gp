# The Section-4 picture of `make map` (results/map.csv, first column
# `model`: small = system (10), large = the large-angle model): both
# models' regime maps over the flow speed, side by side with what the
# paper saw in the tunnel.
#   top:    the roll amplitude of each model's up sweep against nu; a beating
#           speed is drawn as its envelope, a bar from env_min to env_max; the
#           validity limits of the angles at 20 deg ((10)'s small-angle
#           assumptions) and 90 deg (a body above its suspension point);
#   bottom: four strips of regimes, (10) up and down, large up and down;
#           a speed past 20 deg is hatched in its strip (valid = 1), past 90
#           deg cross-hatched (valid = 2);
#   both:   the paper's observations (yaw only at low speed; constant roll at
#           nu = 2.28, 7.1 m/s on the paper's scale v / 3.114 m/s; beating
#           at nu = 2.6, 8.1 m/s there; its onset at 2.3), and an axis in m/s
#           along the top (v = nu sqrt(g l) of the run's parameter set, from
#           the CSV's velocity_ms).
#   gnuplot -e "datafile='results/map.csv'; outfile='results/mode_map.png'" \
#           plots/section4_map.gp
if (!exists("datafile")) datafile = 'results/map.csv'
if (!exists("outfile")) outfile = 'results/mode_map.png'

set terminal pngcairo size 1300,950 font ",11"
set output outfile
set datafile separator ","
set datafile missing "nan"

# columns: 1 model, 2 nu, 3 velocity_ms, 4 sweep, 5 regime, 6 roll_amp,
# 7 yaw_amp, 8 mod_depth, ..., 11 valid, 12 max_angle, 13 env_max, 14 env_min
ri(s) = s eq "yaw-only" ? 0 : s eq "constant-roll" ? 1 : s eq "beating" ? 2 : \
        s eq "irregular" ? 3 : s eq "diverged" ? 4 : s eq "rest" ? 6 : 5
col(i) = i == 0 ? 0x4a90d9 : i == 1 ? 0x2ca02c : i == 2 ? 0xd62728 : \
         i == 3 ? 0x9467bd : i == 4 ? 0x000000 : i == 6 ? 0xe8d8a0 : 0xaaaaaa
is(m, s) = strcol(1) eq m && strcol(4) eq s

# the grid from the data: speeds, step (bar width), the m/s scale
stats datafile skip 1 using 2 nooutput
nu_lo = STATS_min
nu_hi = STATS_max
n_nu = STATS_records
stats datafile skip 1 using ($3 / $2) nooutput
vs = STATS_mean
# rows per model and sweep: the grid's step from the span and the count
step = (nu_hi - nu_lo) / (n_nu / 4.0 - 1.0)
hw = 0.5 * step

set multiplot title "cylstab: system (10) and the large-angle model against the paper's Section 4"
set lmargin at screen 0.08
set rmargin at screen 0.82
set xrange [nu_lo - step : nu_hi + step]
set x2range [(nu_lo - step) * vs : (nu_hi + step) * vs]
set grid

# the paper's observations, in both panels
set arrow 1 from 2.28, graph 0 to 2.28, graph 1 nohead dt 2 lw 1.5 lc rgb "#2ca02c" front
set arrow 2 from 2.6, graph 0 to 2.6, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728" front
set arrow 3 from 2.3, graph 0 to 2.3, graph 1 nohead dt 3 lw 1.2 lc rgb "#444444" front

# ---- top: roll amplitude ----
set origin 0, 0.42
set size 1, 0.52
set tmargin 4
set bmargin 0
set format x ""
set x2tics
set x2label "flow speed v (m/s), v = {/Symbol n} (g l)^{1/2}"
set ylabel "roll amplitude A_{/Symbol g} (rad)"
set yrange [0:1.8]
set key outside right top vertical font ",10"
set label 1 "paper Fig. 3:\nconstant roll\n({/Symbol n} 2.28, 7.1 m/s)" at 2.28, 1.72 right offset -0.4,0 font ",9" front
set label 2 "paper Fig. 4:\nbeating\n({/Symbol n} 2.6, 8.1 m/s)" at 2.6, 1.72 left offset 0.4,0 font ",9" front
set label 3 "onset 2.3" at 2.3, 0.06 left offset 0.3,0 font ",9" front
set label 4 "paper: yaw only" at nu_lo + step, 0.12 left font ",9" front
pi = 3.141592653589793
plot datafile skip 1 using 2:(is("small", "up") && strcol(5) ne "beating" ? $6 : NaN):(col(ri(strcol(5)))) \
       with points pt 7 ps 0.6 lc rgb variable title "(10), up", \
     datafile skip 1 using 2:(is("small", "up") && strcol(5) eq "beating" ? 0.5 * ($13 + $14) : NaN):($14):($13) \
       with yerrorbars pt 7 ps 0.3 lc rgb "#d62728" title "(10), beating: envelope", \
     datafile skip 1 using 2:(is("large", "up") && strcol(5) ne "beating" ? $6 : NaN):(col(ri(strcol(5)))) \
       with points pt 4 ps 0.7 lc rgb variable title "large, up", \
     datafile skip 1 using 2:(is("large", "up") && strcol(5) eq "beating" ? 0.5 * ($13 + $14) : NaN):($14):($13) \
       with yerrorbars pt 4 ps 0.4 lc rgb "#8c1c13" title "large, beating: envelope", \
     20.0 * pi / 180.0 with lines dt 4 lc rgb "#888888" title "20 deg ((10)'s validity)", \
     pi / 2.0 with lines dt 5 lc rgb "#444444" title "90 deg", \
     for [r in "rest yaw-only constant-roll beating irregular diverged unsettled"] \
       1/0 with boxes lc rgb col(ri(r)) fs solid 0.6 title r

# ---- bottom: four strips ----
unset label
unset x2tics
unset x2label
set origin 0, 0.04
set size 1, 0.38
set tmargin 0
set bmargin 4
set format x "%g"
set xlabel "dimensionless flow speed {/Symbol n} = v / (g l)^{1/2}"
set ylabel ""
set yrange [0:4]
set ytics ("(10) up" 3.5, "(10) down" 2.5, "large up" 1.5, "large down" 0.5)
set grid noytics
set key outside right bottom vertical font ",10"
row(m, s) = (m eq "small" ? 2 : 0) + (s eq "up" ? 1 : 0) + 0.5
plot datafile skip 1 using 2:(row(strcol(1), strcol(4))):(hw):(0.42):(col(ri(strcol(5)))) \
       with boxxyerror fs solid 0.85 noborder lc rgb variable notitle, \
     datafile skip 1 using 2:($11 == 1 ? row(strcol(1), strcol(4)) : NaN):(hw):(0.42) \
       with boxxyerror fs transparent pattern 4 border lc rgb "#222222" title "past 20 deg", \
     datafile skip 1 using 2:($11 == 2 ? row(strcol(1), strcol(4)) : NaN):(hw):(0.42) \
       with boxxyerror fs transparent pattern 2 border lc rgb "#000000" title "past 90 deg"
unset multiplot
