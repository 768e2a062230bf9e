# The stability chart in the plane (nu, KEY): the curves of `cylstab curve`
# (Hopf curves black, solid where l1 < 0: supercritical, a stable cycle is
# born; dashed where l1 > 0: subcritical; torus (Neimark-Sacker) curves
# red; fold (LPC) and period-doubling (PD) curves blue dotted), their
# codimension-two points marked and named (GH, BT, HH, ZH, R1-R4, LPNS,
# PDNS, LPPD, fold), and the regions between them named by the regime the
# one-parameter analysis finds there (a file of labels).
#   gnuplot -e "curves='a.csv b.csv'; regions='r.csv'; outfile='c.png'" \
#           plots/stability_chart.gp
# Variables (-e "name='value'; ..."):
#   curves     one or more CSV files of `cylstab curve` (separated by
#              spaces): nu,KEY,... with label last; a header with l1 is a
#              Hopf curve, one with angle an NS curve, any other LPC/PD
#   regions    optional: a CSV nu,KEY,name (a header line, then one line per
#              region): the name written at (nu, KEY)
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

# what a file holds, from its header
kind(f) = system(sprintf("head -n 1 '%s' | grep -q ',l1,' && echo hopf || (head -n 1 '%s' | grep -q ',angle,' && echo ns || echo cycle)", f, f))
# the labelled points of a file: nu,KEY,label (awk: a trailing empty field
# is no label)
labelled(f) = sprintf("< awk -F, 'NR > 1 && $NF != \"\" {print $1 \",\" $2 \",\" $NF}' '%s'", f)

plot for [i=1:words(curves)] word(curves, i) \
       using 1:((kind(word(curves, i)) eq "hopf" && column(4) <= 0) ? column(2) : NaN) \
       with lines lw 2 lc rgb "black" dt 1 \
       title (kind(word(curves, i)) eq "hopf" ? "Hopf, supercritical (l1 < 0)" : ""), \
     for [i=1:words(curves)] word(curves, i) \
       using 1:((kind(word(curves, i)) eq "hopf" && column(4) > 0) ? column(2) : NaN) \
       with lines lw 2 lc rgb "black" dt 2 \
       title (kind(word(curves, i)) eq "hopf" ? "Hopf, subcritical (l1 > 0)" : ""), \
     for [i=1:words(curves)] word(curves, i) \
       using 1:(kind(word(curves, i)) eq "ns" ? column(2) : NaN) \
       with lines lw 2 lc rgb "#d62728" \
       title (kind(word(curves, i)) eq "ns" ? "torus (Neimark-Sacker)" : ""), \
     for [i=1:words(curves)] word(curves, i) \
       using 1:(kind(word(curves, i)) eq "cycle" ? column(2) : NaN) \
       with lines lw 2 lc rgb "#1f77b4" dt 3 \
       title (kind(word(curves, i)) eq "cycle" ? "fold / flip of cycles" : ""), \
     for [i=1:words(curves)] labelled(word(curves, i)) \
       using 1:2:3 with labels point pt 7 ps 1.2 lc rgb "#2ca02c" offset 1, 0.6 notitle, \
     (regions ne '' ? regions : '/dev/null') using 1:2:3 \
       with labels tc rgb "#444444" font ",12" notitle
