# The regime chart of `cylstab map --par KEY=A:B:STEP` (results/chart.csv):
# a heat map over (nu, KEY) coloured by the settled regime of the up sweep
# in the colours of plots/mode_map.gp; cells where the up and down sweeps
# disagree (another regime, or roll amplitudes apart by more than hyst_tol:
# hysteresis, coexisting attractors) hatched; cells past the small-angle
# validity shaded (light: an angle past valid_angle = 20 deg, dark: past
# valid_angle_max = 90 deg); nu along the bottom and the speed in m/s along
# the top (v = nu sqrt(g l), read from the CSV: drawn when it is the same on
# every row, i.e. KEY is not l or g).
#   gnuplot -e "datafile='results/chart.csv'; outfile='results/regime_chart.png'" \
#           plots/regime_chart.gp
# Variables (-e "name='value'; ..."):
#   datafile, outfile  the CSV and the PNG (defaults results/chart.csv and
#                      results/regime_chart.png)
#   curves             optional: one or more CSV files (separated by spaces)
#                      of curves in the same plane, as `cylstab curve` writes
#                      them: columns nu,KEY,... then label last. A file whose
#                      header has l1 is a Hopf curve (black, solid where
#                      l1 < 0, supercritical; dashed where l1 > 0); one with
#                      angle a torus (Neimark-Sacker) curve (orange, dashed);
#                      any other (LPC, PD) black dotted. Points with a label
#                      (codim-2: GH, BT, HH, ZH, R1-R4, fold) are marked and
#                      named.
#   curve_titles       their legend titles, in the same order (default the
#                      file names); curves of one kind with the same title
#                      share one legend entry
#   ykey               the key on the y axis (default: the column before nu)
#   slice              for a stack of two keys: the value of the other key
#                      to draw (default its first value)
#   hyst_tol           the relative roll-amplitude difference that counts as
#                      disagreement (default 0.01, the key's default)
#   mark_y             optional: a value of KEY to mark with a dashed line
#                      (e.g. its default), labelled mark_label
#   title              the chart's title
#   plotdir            the folder of regime_cells.awk (default plots)
# Needs awk (POSIX), which turns the CSV into one line per cell.
if (!exists("datafile")) datafile = 'results/chart.csv'
if (!exists("outfile")) outfile = 'results/regime_chart.png'
if (!exists("curves")) curves = ''
if (!exists("curve_titles")) curve_titles = ''
if (!exists("ykey")) ykey = ''
if (!exists("slice")) slice = ''
if (!exists("hyst_tol")) hyst_tol = 0.01
if (!exists("plotdir")) plotdir = 'plots'

# the cells, computed once into a temporary file (removed at the end)
cells = system("mktemp")
rc = system(sprintf("awk -v tol=%.10g -v ykey='%s' -v slice='%s' -f '%s/regime_cells.awk' '%s' > '%s'; echo $?", \
                    hyst_tol, ykey, slice, plotdir, datafile, cells))
if (rc ne "0") { system("rm -f '" . cells . "'"); exit error "regime_chart.gp: cannot read " . datafile }

set encoding utf8
set datafile separator ","
set datafile missing "nan"

# the key on the y axis, from the header
keys = system(sprintf("head -n 1 '%s' | sed 's/,nu,.*//' | tr ',' ' '", datafile))
if (ykey eq '') ykey = word(keys, words(keys))
if (!exists("title")) title = sprintf("cylstab regime chart over (nu, %s): the up sweep's settled regime", ykey)

# grid steps, extent and the speed scale
stats cells using 7:8 nooutput
dnu = STATS_min_x
dy = STATS_min_y
stats cells using 1:2 nooutput
xlo = STATS_min_x - dnu / 2.0
xhi = STATS_max_x + dnu / 2.0
ylo = STATS_min_y - dy / 2.0
yhi = STATS_max_y + dy / 2.0
stats cells using 6 nooutput
vs = STATS_mean
vs_same = STATS_max - STATS_min <= 1e-9 * STATS_max

set terminal pngcairo size 1400,900 font ",11"
set output outfile
set title title
ri(s) = s eq "yaw-only" ? 0 : s eq "constant-roll" ? 1 : s eq "beating" ? 2 : \
        s eq "irregular" ? 3 : s eq "diverged" ? 4 : s eq "rest" ? 6 : 5
col(i) = i == 0 ? 0x4a90d9 : i == 1 ? 0x2ca02c : i == 2 ? 0xd62728 : \
         i == 3 ? 0x9467bd : i == 4 ? 0x000000 : i == 6 ? 0xe8d8a0 : 0xaaaaaa

set xrange [xlo:xhi]
set yrange [ylo:yhi]
set xlabel "dimensionless flow speed {/Symbol n} = v / (g l)^{1/2}"
set ylabel ykey
set xtics nomirror
set ytics nomirror
if (vs_same) {
  set x2label "flow speed v (m/s)"
  set link x2 via x * vs inverse x / vs
  set x2tics 1 nomirror format "%g"
} else {
  set label 1 sprintf("(no m/s axis: sqrt(g l) varies with %s)", ykey) \
      at graph 0.99, graph 1.02 right font ",9"
}
set key outside right top vertical font ",10" spacing 1.1
set lmargin at screen 0.06
set rmargin at screen 0.76
set style fill solid 1.0 noborder
if (exists("mark_y")) {
  if (!exists("mark_label")) { mark_label = sprintf("%s = %g", ykey, mark_y) }
  set arrow 2 from graph 0, first mark_y to graph 1, first mark_y nohead front \
      lw 1.5 dt 4 lc rgb "#ffffff"
  set label 2 mark_label at graph 0.01, first mark_y offset 0,0.7 front \
      tc rgb "#ffffff" font ",9"
}
# the cell colour, darkened past the small-angle validity (the shading)
shade(v) = v >= 2 ? 0.35 : v >= 1 ? 0.62 : 1.0
chan(c, k, v) = int(((c >> (8 * k)) & 255) * shade(v))

# the curves' files and titles; what each file is, read from its header
# before plotting (system() must not run while gnuplot reads a data file)
ncurves = words(curves)
curve_title(i) = words(curve_titles) >= i ? word(curve_titles, i) : word(curves, i)
head1(f) = system(sprintf("head -n 1 '%s'", f))
col_of(f, name) = int("0" . system(sprintf("head -n 1 '%s' | tr ',' '\\n' | grep -n '^%s$' | cut -d: -f1", f, name)))
if (ncurves > 0) {
  array ckind[ncurves]
  array cncol[ncurves]
  array cl1[ncurves]
  array csub[ncurves]
  do for [i = 1:ncurves] {
    h = head1(word(curves, i))
    ckind[i] = strstrt(h, ",l1") > 0 ? 1 : strstrt(h, ",angle") > 0 ? 2 : 3
    cncol[i] = words(system(sprintf("head -n 1 '%s' | tr ',' ' '", word(curves, i))))
    cl1[i] = ckind[i] == 1 ? col_of(word(curves, i), "l1") : 0
    csub[i] = ckind[i] == 1 ? \
      int(system(sprintf("awk -F, -v c=%d 'NR > 1 && $c + 0 > 0' '%s' | wc -l", cl1[i], word(curves, i)))) > 0 : 0
  }
}
curve_dt(i) = ckind[i] == 1 ? 1 : ckind[i] == 2 ? 2 : 3
# a legend entry once per (title, kind): curves given the same title (e.g.
# one per kind, as analyses/regime_chart/run.sh does) share one entry
first(i) = (sum [j = 1:i-1] ((curve_title(j) eq curve_title(i) && ckind[j] == ckind[i]) ? 1 : 0)) == 0
# a curve's points without its header, an empty label as "-" (gnuplot 5.4
# hands the first line's empty last field the text of a line before)
cdata(i) = sprintf("< awk -F, -v OFS=, 'NR > 1 { if ($NF == \"\") $NF = \"-\"; print }' '%s'", word(curves, i))

# the heat map, its key and the hatching (a macro: with no curves the plot
# must not name a curve file at all, even in an empty iteration)
base = 'cells using 1:2:(chan(col($3), 2, $5)):(chan(col($3), 1, $5)):(chan(col($3), 0, $5)) with rgbimage notitle, ' . \
  'for [r in "yaw-only constant-roll beating irregular unsettled rest diverged"] 1/0 with boxes lc rgb col(ri(r)) fs solid 1.0 title r, ' . \
  '1/0 with boxes lc rgb "#9e9e9e" fs solid 1.0 title "darker: past 20° (valid\\_angle)", ' . \
  '1/0 with boxes lc rgb "#595959" fs solid 1.0 title "darkest: past 90° (valid\\_angle\\_max)", ' . \
  'cells using 1:($4 > 0 ? $2 : NaN):(dnu / 2.0):(dy / 2.0) with boxxyerror fs transparent pattern 4 noborder lc rgb "#000000" title "up and down sweeps disagree"'

if (ncurves == 0) {
  plot @base
} else {
  plot @base, \
     for [i = 1:ncurves] cdata(i) \
       using 1:(ckind[i] != 1 || column(cl1[i]) < 0 ? $2 : NaN) \
       with lines lw 2.5 dt curve_dt(i) \
       lc rgb (ckind[i] == 2 ? "#ff9900" : "#000000") \
       title (!first(i) ? "" : \
              curve_title(i) . (ckind[i] == 1 ? " (Hopf, supercritical)" : \
                                ckind[i] == 2 ? " (torus, NS)" : "")), \
     for [i = 1:ncurves] cdata(i) \
       using 1:(ckind[i] == 1 && column(cl1[i]) >= 0 ? $2 : NaN) \
       with lines lw 2.5 dt 2 lc rgb "#000000" \
       title (ckind[i] == 1 && csub[i] && \
              (sum [j = 1:i-1] ((curve_title(j) eq curve_title(i) && ckind[j] == 1 && csub[j]) ? 1 : 0)) == 0 ? \
              curve_title(i) . " (Hopf, subcritical)" : ""), \
     for [i = 1:ncurves] cdata(i) \
       using 1:(strcol(cncol[i]) ne "-" ? $2 : NaN):(strcol(cncol[i])) \
       with labels point pt 7 ps 1.2 lc rgb "#000000" offset 1.2,0.6 font ",10" \
       notitle
}

unset output
system("rm -f '" . cells . "'")
