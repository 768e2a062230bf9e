# The regime map of `cylstab map` (results/map.csv): roll and yaw amplitude
# against the speed nu, coloured by regime, for any range and step of
# speeds. Along the top of each panel one strip per sweep (labelled: up,
# down, cold) shows its regime speed by speed, each bar one grid step
# wide; the background is the first sweep's regime. Points are the
# amplitudes (first sweep filled circles, second open triangles); a beating
# speed is drawn as its envelope, a bar from env_min to env_max (the least
# and largest roll maxima), not as one amplitude. The small-angle validity:
# dashed lines at the amplitudes 20 deg (valid_angle) and 90 deg
# (valid_angle_max) where they lie in the panel, and a strip along the
# bottom of the roll panel where the map's `valid` column says an angle of
# the motion passed them (light: 20 deg, dark: 90 deg). nu along the
# bottom, the speed in m/s along the top (v = nu sqrt(g l), read from the
# CSV: drawn when it is the same on every row). The paper's observations
# (Figs. 3 and 4) are marked at nu = 2.28 and 2.6 when they lie in the
# range. Columns are found by name, so that a CSV with --floquet's columns
# reads as well.
#   gnuplot -e "datafile='results/map.csv'; outfile='results/mode_map.png'" \
#           plots/mode_map.gp
# Variables (-e "name='value'; ..."; a number quoted or not):
#   datafile, outfile  the CSV and the PNG (defaults results/map.csv and
#                      results/mode_map.png)
#   models             for a CSV whose first column is `model` (several
#                      models in one file): the models to draw, separated by
#                      spaces (default every one, in the order of the file);
#                      each gets its strips, labelled with its name, and its
#                      point shapes. Without that column: the whole file.
#   title              the title
#   valid_angle, valid_angle_max  the levels of the validity lines in rad
#                      (defaults 20 and 90 deg, the keys' defaults)
if (!exists("datafile")) datafile = 'results/map.csv'
if (!exists("outfile")) outfile = 'results/mode_map.png'
if (!exists("title")) title = "cylstab regime map: settled motion against the flow speed"
if (!exists("valid_angle")) valid_angle = 20 * pi / 180
if (!exists("valid_angle_max")) valid_angle_max = pi / 2
# (numbers given quoted or not: valid_angle='0.35' as valid_angle=0.35)
valid_angle = valid_angle + 0
valid_angle_max = valid_angle_max + 0

set encoding utf8
set datafile separator ","
set datafile missing "nan"
set datafile columnheaders

# the header: the model column, the column of the sweep
header = system(sprintf("head -n 1 '%s'", datafile))
if (strstrt(header, "nu,") == 0) exit error "mode_map.gp: " . datafile . " has no column nu (not a map's CSV)"
has_model = strstrt(header, "model,") == 1
col_of(name) = int("0" . system(sprintf("head -n 1 '%s' | tr ',' '\\n' | grep -n '^%s$' | cut -d: -f1", datafile, name)))
c_sweep = col_of("sweep")
if (c_sweep == 0) exit error "mode_map.gp: " . datafile . " has no column sweep"
if (has_model && !exists("models")) \
  models = system(sprintf("awk -F, 'NR > 1 && !s[$1]++ { printf \"%%s \", $1 }' '%s'", datafile))
if (!has_model) models = ''
nm = has_model ? words(models) : 1
if (nm < 1) exit error "mode_map.gp: no model to draw in " . datafile
# the sweeps present, in the order of the file (up, down; or cold)
sweeps = system(sprintf("awk -F, -v c=%d 'NR > 1 && !s[$c]++ { printf \"%%s \", $c }' '%s'", c_sweep, datafile))
ns = words(sweeps)
if (ns < 1) exit error "mode_map.gp: no rows in " . datafile

# rows of model i (1..nm) and of sweep j (1..ns)
of_model(i) = has_model ? strcol("model") eq word(models, i) : 1
of(i, j) = of_model(i) && strcol("sweep") eq word(sweeps, j)
beating(i, j) = of(i, j) && strcol("regime") eq "beating"
# a strip's label: the sweep, with the model's name when there are several
strip_name(i, j) = nm > 1 ? word(models, i) . " " . word(sweeps, j) : word(sweeps, j)

# the speeds: the range, and the grid step from the first sweep's count
stats datafile using (column("nu")) nooutput
nu_lo = STATS_min
nu_hi = STATS_max
# (each model's own: the first sweep's rows of it over their range)
array steps[nm]
do for [i = 1:nm] {
  stats datafile using (of(i, 1) ? column("nu") : NaN) nooutput
  steps[i] = STATS_records > 1 ? (STATS_max - STATS_min) / (STATS_records - 1) : 0.01
}
step = steps[1]
# v / nu = sqrt(g l), when it is one number for the whole file
stats datafile using (column("velocity_ms") / column("nu")) nooutput
ms_per_nu = (STATS_max - STATS_min <= 1e-9 * STATS_max) ? STATS_mean : 0
# the largest roll (amplitude or envelope) and yaw amplitudes drawn
stats datafile using (column("roll_amp")) nooutput
roll_top = STATS_max
stats datafile using (column("env_max")) nooutput
roll_top = STATS_max > roll_top ? STATS_max : roll_top
stats datafile using (column("yaw_amp")) nooutput
yaw_top = STATS_max

regimes = "rest yaw-only constant-roll beating irregular diverged unsettled"
ri(s) = s eq "yaw-only" ? 0 : s eq "constant-roll" ? 1 : s eq "beating" ? 2 : \
        s eq "irregular" ? 3 : s eq "diverged" ? 4 : s eq "rest" ? 6 : 5
col(i) = i == 0 ? 0x4a90d9 : i == 1 ? 0x2ca02c : i == 2 ? 0xd62728 : \
         i == 3 ? 0x9467bd : i == 4 ? 0x000000 : i == 6 ? 0xe8d8a0 : 0xaaaaaa
rcol = '(col(ri(strcol("regime"))))'
# the strips along the top: strip k (1 = topmost) of nstrips, each a
# fraction hstrip of the panel; the data below them
nstrips = nm * ns
hstrip = 0.035
data_frac = 1 - nstrips * hstrip - 0.03
strip_k(i, j) = (i - 1) * ns + j
strip_mid(k, top) = top * (1 - (k - 0.5) * hstrip)
# the point shape of model i, sweep j: filled circles, open triangles, ...
pt_of(i, j) = j == 1 ? (i == 1 ? 7 : 5) : (i == 1 ? 8 : 4)
ps_of(j) = j == 1 ? 0.7 : 0.9
validcol(v) = v >= 2 ? 0xc0392b : v >= 1 ? 0xf5b041 : -1

set terminal pngcairo size 1200,900 font ",11"
set output outfile
set multiplot title title
set grid
set xrange [nu_lo - step / 2 : nu_hi + step / 2]
set key outside right top vertical
# the same plot area in both panels (the keys differ in width), so that a
# speed lies at the same place on the page in both
set lmargin at screen 0.08
set rmargin at screen 0.80
set tmargin at screen 0.87
set bmargin at screen 0.53
set style textbox opaque noborder

# the speed in m/s along the top of the upper panel
if (ms_per_nu > 0) {
  set x2range [(nu_lo - step / 2) * ms_per_nu : (nu_hi + step / 2) * ms_per_nu]
  set x2tics nomirror
  set xtics nomirror
  set x2label sprintf("flow speed v (m/s) = {/Symbol n} × %.4g m/s", ms_per_nu)
}

# the paper's observations, where they lie in the range
if (2.28 >= nu_lo && 2.28 <= nu_hi) {
  set arrow 1 from 2.28, graph 0 to 2.28, graph data_frac nohead dt 2 lw 1.5 lc rgb "#444444"
  set label 1 "paper Fig. 3:\nconstant amplitude" at 2.28, graph 0.8 * data_frac right offset -0.5,0 font ",9"
}
if (2.6 >= nu_lo && 2.6 <= nu_hi) {
  set arrow 2 from 2.6, graph 0 to 2.6, graph data_frac nohead dt 2 lw 1.5 lc rgb "#444444"
  set label 2 "paper Fig. 4:\nbeating" at 2.6, graph 0.4 * data_frac left offset 0.5,0 font ",9"
}

# ---- the roll panel ----
ymax = (roll_top > 0 ? 1.08 * roll_top : 0.1) / data_frac
roll_ymax = ymax
set ylabel "roll amplitude A_{/Symbol g} (rad)"
set yrange [0:ymax]
do for [i = 1:nm] for [j = 1:ns] {
  set label 10 + strip_k(i, j) strip_name(i, j) at graph 0.005, graph 1 - (strip_k(i, j) - 0.5) * hstrip \
      left front font ",8" boxed
}
set label 9 "validity (" . word(sweeps, 1) . ")" at graph 0.005, graph 0.02 left front font ",8" boxed
vline(a) = a < ymax * data_frac ? a : NaN
plot datafile using (column("nu")):(of(1, 1) ? 0.5 * ymax : NaN):(step / 2):(0.5 * ymax):@rcol \
       with boxxyerror fs transparent solid 0.15 noborder lc rgb variable notitle, \
     for [i = 1:nm] for [j = 1:ns] datafile \
       using (column("nu")):(of(i, j) ? strip_mid(strip_k(i, j), ymax) : NaN):(steps[i] / 2):(0.5 * hstrip * ymax):@rcol \
       with boxxyerror fs solid 0.75 noborder lc rgb variable notitle, \
     datafile using (column("nu")):(of(1, 1) && column("valid") > 0 ? 0.02 * ymax : NaN):(step / 2):(0.02 * ymax):(validcol(column("valid"))) \
       with boxxyerror fs solid 0.8 noborder lc rgb variable notitle, \
     for [r in regimes] 1/0 with boxes lc rgb col(ri(r)) fs solid 0.6 title r, \
     1/0 with boxes lc rgb validcol(1) fs solid 0.8 title "an angle past 20°", \
     1/0 with boxes lc rgb validcol(2) fs solid 0.8 title "an angle past 90°", \
     for [i = 1:nm] for [j = 1:ns] datafile \
       using (column("nu")):(of(i, j) && !(strcol("regime") eq "beating") ? column("roll_amp") : NaN):@rcol \
       with points pt pt_of(i, j) ps ps_of(j) lc rgb variable title strip_name(i, j) . " sweep", \
     for [i = 1:nm] for [j = 1:ns] datafile \
       using (column("nu") + (j - 1.5) * steps[i] / 4 * (ns > 1)):(beating(i, j) ? column("env_min") : NaN):(0):(column("env_max") - column("env_min")) \
       with vectors nohead lw (j == 1 ? 3 : 1.5) lc rgb col(2) \
       title (i == 1 && j == 1 ? "beating: env\\_min–env\\_max" : ""), \
     vline(valid_angle) with lines dt 2 lw 1.5 lc rgb "#e67e22" title "20° (valid\\_angle)", \
     vline(valid_angle_max) with lines dt 2 lw 1.5 lc rgb "#c0392b" title "90° (valid\\_angle\\_max)", \
     0.05 with lines dt 3 lc rgb "#888888" title "roll\\_amp\\_min"

# ---- the yaw panel ----
unset label 1
unset label 2
unset label 9
unset x2label
unset x2tics
set xtics mirror
set tmargin at screen 0.47
set bmargin at screen 0.08
set xlabel "dimensionless flow speed {/Symbol n} = v / (g l)^{1/2}"
set ylabel "yaw (sideslip) amplitude A_{/Symbol b} (rad)"
ymax = (yaw_top > 0 ? 1.08 * yaw_top : 0.1) / data_frac
yaw_ymax = ymax
set yrange [0:ymax]
vline(a) = a < ymax * data_frac ? a : NaN
plot datafile using (column("nu")):(of(1, 1) ? 0.5 * ymax : NaN):(step / 2):(0.5 * ymax):@rcol \
       with boxxyerror fs transparent solid 0.15 noborder lc rgb variable notitle, \
     for [i = 1:nm] for [j = 1:ns] datafile \
       using (column("nu")):(of(i, j) ? strip_mid(strip_k(i, j), ymax) : NaN):(steps[i] / 2):(0.5 * hstrip * ymax):@rcol \
       with boxxyerror fs solid 0.75 noborder lc rgb variable notitle, \
     for [i = 1:nm] for [j = 1:ns] datafile \
       using (column("nu")):(of(i, j) ? column("yaw_amp") : NaN):@rcol \
       with points pt pt_of(i, j) ps ps_of(j) lc rgb variable title strip_name(i, j) . " sweep", \
     vline(valid_angle) with lines dt 2 lw 1.5 lc rgb "#e67e22" title "20° (valid\\_angle)", \
     vline(valid_angle_max) with lines dt 2 lw 1.5 lc rgb "#c0392b" title "90° (valid\\_angle\\_max)"
unset multiplot
