# The stability chart in the plane (nu, KEY): the curves of `cylstab curve`
# (Hopf curves black, solid where l1 < 0: supercritical, a stable cycle is
# born; dashed where l1 > 0: subcritical; torus (Neimark-Sacker) curves
# red; fold (LPC) curves blue dotted, period-doubling (PD) curves green
# dash-dotted), their codimension-two points marked and named once (GH, BT,
# HH, ZH, R1-R4, LPNS, PDNS, LPPD, fold; a point two files of the same curve
# both hold is drawn once), and the regions between them named by the
# regime the one-parameter analysis finds there (a file of labels, drawn as
# one letter each: Y yaw-only, C constant-amplitude roll, B beating, 0
# rest, I irregular, U unsettled, D diverged, ? no verdict). One legend
# entry per kind of curve present.
#   gnuplot -e "curves='a.csv b.csv'; regions='r.csv'; outfile='c.png'" \
#           plots/stability_chart.gp
# Variables (-e "name='value'; ..."):
#   curves     one or more CSV files of `cylstab curve` (separated by
#              spaces): nu,KEY,... with label last; a header with l1 is a
#              Hopf curve, one with angle an NS curve, any other a cycle
#              curve: PD when the file's name contains "_pd", else LPC
#   regions    optional: a CSV nu,KEY,name[,map_up,map_down] (a header
#              line, then one line per region): the name's letter written
#              at (nu, KEY), with a * where the map's sweeps up or down
#              name another regime there
#   outfile    the PNG (default results/stability_chart.png)
#   ykey       the key on the y axis (default: the second column of the
#              first curve)
#   xrange_lo, xrange_hi, yrange_lo, yrange_hi  optional limits
#   mark_y     optional: a value of KEY marked with a dashed line (its
#              default), labelled mark_label
#   title      the chart's title
if (!exists("curves")) exit error "stability_chart.gp: give curves='FILE.csv ...'"
if (!exists("regions")) regions = ''
if (!exists("outfile")) outfile = 'results/stability_chart.png'
first = word(curves, 1)
if (!exists("ykey")) ykey = system(sprintf("head -n 1 '%s' | cut -d, -f2", first))
if (!exists("title")) title = sprintf("cylstab stability chart over (nu, %s)", ykey)

set encoding utf8
set datafile separator ","
set datafile missing "nan"
set terminal pngcairo size 1400,900 font ",11"
set output outfile
set title title
set xlabel "nu (dimensionless flow speed)"
set ylabel ykey
set key outside right top
set grid lc rgb "#dddddd"
if (exists("xrange_lo") && exists("xrange_hi")) set xrange [xrange_lo:xrange_hi]
if (exists("yrange_lo") && exists("yrange_hi")) set yrange [yrange_lo:yrange_hi]
if (!exists("mark_label")) mark_label = ''
if (exists("mark_y")) {
  set arrow from graph 0, first mark_y to graph 1, first mark_y nohead dt 2 lc rgb "#888888"
  set label mark_label at graph 0.01, first mark_y offset 0, 0.6 tc rgb "#666666"
}

# what a file holds, from its header (and for cycle curves its name)
kind(f) = system(sprintf("head -n 1 '%s' | grep -q ',l1,' && echo hopf || (head -n 1 '%s' | grep -q ',angle,' && echo ns || (echo '%s' | grep -q '_pd' && echo pd || echo lpc))", f, f, f))
n = words(curves)
array K[n]
do for [i=1:n] { K[i] = kind(word(curves, i)) }
# which kinds are present (a legend entry each), Hopf split by the sign of l1
has(k) = sum [i=1:n] (K[i] eq k ? 1 : 0)
hopf_files = ''
do for [i=1:n] { if (K[i] eq "hopf") { hopf_files = hopf_files . " '" . word(curves, i) . "'" } }
hopf_rows(cond) = (hopf_files eq '' ? 0 : int(system(sprintf("awk -F, 'FNR > 1 && $4 != \"nan\" && $4 %s 0' %s | wc -l", cond, hopf_files))))
n_sup = hopf_rows("<=")
n_sub = hopf_rows(">")
# the labelled points of every file, each (nu, KEY, label) once to 3 digits
# (two files of one curve, started from two of its points, hold the same
# codimension-two points): nu,KEY,label
all_files = ''
do for [i=1:n] { all_files = all_files . " '" . word(curves, i) . "'" }
labelled = "< awk -F, -v CONVFMT=%.3g 'FNR > 1 && $NF != \"\" {k = ($1 + 0) \" \" ($2 + 0) \" \" $NF; if (!(k in seen)) {seen[k] = 1; print $1 \",\" $2 \",\" $NF}}'" . all_files
# a region's name as one letter (the legend says which)
letter(s) = s eq "yaw-only" ? "Y" : s eq "constant-roll" ? "C" : s eq "beating" ? "B" : s eq "rest" ? "0" : s eq "irregular" ? "I" : s eq "unsettled" ? "U" : s eq "diverged" ? "D" : "?"
set style textbox opaque noborder margins 1, 1
# a region: its letter, * where a sweep of the map disagrees
mark(n, u, d) = (u eq "" && d eq "") || (u eq n && d eq n) ? "" : "*"
region(n, u, d) = letter(n) . mark(n, u, d)
if (regions ne '') {
  set label 100 "Regions (cylstab regime at a point): Y yaw-only, C constant-amplitude roll, B beating, 0 rest, I irregular, U unsettled, D diverged; * the map's sweep up or down finds another regime there" at screen 0.01, screen 0.015 font ",10" tc rgb "#444444"
  set bmargin 5
}

# the regions' letters, last (a macro: without regions no file is named,
# which gnuplot would warn about)
region_plot = regions eq '' ? '' : \
  ", regions using 1:2:(region(strcol(3), strcol(4), strcol(5))) with labels boxed tc rgb \"#444444\" font \",13\" notitle"

# curves without titles; the legend from keyentry, one per kind present
plot for [i=1:n] word(curves, i) \
       using 1:((K[i] eq "hopf" && column(4) <= 0) ? column(2) : NaN) \
       with lines lw 2 lc rgb "black" dt 1 notitle, \
     for [i=1:n] word(curves, i) \
       using 1:((K[i] eq "hopf" && column(4) > 0) ? column(2) : NaN) \
       with lines lw 2 lc rgb "black" dt 2 notitle, \
     for [i=1:n] word(curves, i) \
       using 1:(K[i] eq "ns" ? column(2) : NaN) \
       with lines lw 2 lc rgb "#d62728" notitle, \
     for [i=1:n] word(curves, i) \
       using 1:(K[i] eq "lpc" ? column(2) : NaN) \
       with lines lw 2 lc rgb "#1f77b4" dt 3 notitle, \
     for [i=1:n] word(curves, i) \
       using 1:(K[i] eq "pd" ? column(2) : NaN) \
       with lines lw 2 lc rgb "#2ca02c" dt 4 notitle, \
     labelled using 1:2:3 with labels point pt 7 ps 1.2 lc rgb "#9467bd" \
       offset 1, 0.6 notitle, \
     keyentry with lines lw 2 lc rgb "black" dt 1 \
       title (n_sup > 0 ? "Hopf, supercritical (l1 < 0)" : ""), \
     keyentry with lines lw 2 lc rgb "black" dt 2 \
       title (n_sub > 0 ? "Hopf, subcritical (l1 > 0)" : ""), \
     keyentry with lines lw 2 lc rgb "#d62728" \
       title (has("ns") > 0 ? "torus (Neimark-Sacker)" : ""), \
     keyentry with lines lw 2 lc rgb "#1f77b4" dt 3 \
       title (has("lpc") > 0 ? "fold of cycles (LPC)" : ""), \
     keyentry with lines lw 2 lc rgb "#2ca02c" dt 4 \
       title (has("pd") > 0 ? "period doubling (PD)" : ""), \
     keyentry with points pt 7 ps 1.2 lc rgb "#9467bd" \
       title "codimension-two point" @region_plot
