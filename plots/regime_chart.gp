# The regime chart of `cylstab map --par KEY=A:B:STEP` (results/chart.csv):
# a heat map over (nu, KEY) coloured by the settled regime of the up sweep
# in the colours of plots/mode_map.gp; cells where the up and down sweeps
# disagree (another regime, or roll amplitudes apart by more than hyst_tol:
# hysteresis, coexisting attractors) hatched in black (\\\); cells past the
# small-angle validity hatched in white over their regime's colour (///: an
# angle past valid_angle = 20 deg; crossed: past valid_angle_max = 90 deg),
# so that the regime stays readable; nu along the bottom and the speed in
# m/s along the top (v = nu sqrt(g l), read from the CSV: drawn when it is
# the same on every row, i.e. KEY is not l or g).
#   gnuplot -e "datafile='results/chart.csv'; outfile='results/regime_chart.png'" \
#           plots/regime_chart.gp
# Variables (-e "name='value'; ...", a number also unquoted: mark_y=88 and
# mark_y='88' are the same):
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
#                      share one legend entry; the kind is added to a title
#                      that does not name it (Hopf, torus / NS)
#   ykey               the key on the y axis (default: the column before nu)
#   slice              for a stack of two keys: the value of the other key
#                      to draw (default its first value)
#   hyst_tol           the relative roll-amplitude difference that counts as
#                      disagreement (default 0.01, the key's default)
#   mark_y             optional: a value of KEY to mark with a dashed line
#                      (e.g. its default), labelled mark_label
#   title              the chart's title
#   plotdir            the folder of regime_cells.awk (default: this
#                      script's folder, so that the installed copy in
#                      share/cylstab/plots runs from anywhere)
# Needs awk (POSIX), which turns the CSV into one line per cell.
if (!exists("datafile")) datafile = 'results/chart.csv'
if (!exists("outfile")) outfile = 'results/regime_chart.png'
if (!exists("curves")) curves = ''
if (!exists("curve_titles")) curve_titles = ''
if (!exists("ykey")) ykey = ''
# (slice as a number or a numeric string, written back as the number)
if (exists("slice")) { slice = sprintf("%.15g", slice + 0) } else { slice = '' }
if (!exists("hyst_tol")) hyst_tol = 0.01
# numbers given as strings or as numbers alike
hyst_tol = hyst_tol + 0
if (exists("mark_y")) mark_y = mark_y + 0
if (!exists("plotdir")) {
  plotdir = '.'
  do for [k = strlen(ARG0):1:-1] {
    if (plotdir eq '.' && ARG0[k:k] eq '/') { plotdir = k > 1 ? ARG0[1:k-1] : '/' }
  }
}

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
# a channel of the cell colour (the regime's, never darkened: the validity
# is hatched on top)
chan(c, k) = (c >> (8 * k)) & 255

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
  array cname[ncurves]
  do for [i = 1:ncurves] {
    h = head1(word(curves, i))
    ckind[i] = strstrt(h, ",l1") > 0 ? 1 : strstrt(h, ",angle") > 0 ? 2 : 3
    cncol[i] = words(system(sprintf("head -n 1 '%s' | tr ',' ' '", word(curves, i))))
    cl1[i] = ckind[i] == 1 ? col_of(word(curves, i), "l1") : 0
    csub[i] = ckind[i] == 1 ? \
      int(system(sprintf("awk -F, -v c=%d 'NR > 1 && $c + 0 > 0' '%s' | wc -l", cl1[i], word(curves, i)))) > 0 : 0
    # whether the title names the kind already (case aside): then the
    # legend does not add it again ("cylstab curve hopf (Hopf, ...)")
    t = system(sprintf("printf '%%s' '%s' | tr A-Z a-z", curve_title(i)))
    named = ckind[i] == 1 ? strstrt(t, "hopf") > 0 : \
            ckind[i] == 2 ? strstrt(t, "torus") > 0 || strstrt(t, "neimark") > 0 || \
                            strstrt(" " . t . " ", " ns ") > 0 : 1
    cname[i] = named ? curve_title(i) : \
               curve_title(i) . (ckind[i] == 1 ? " (Hopf)" : " (torus, NS)")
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
base = 'cells using 1:2:(chan(col($3), 2)):(chan(col($3), 1)):(chan(col($3), 0)) with rgbimage notitle, ' . \
  'for [r in "yaw-only constant-roll beating irregular unsettled rest diverged"] 1/0 with boxes lc rgb col(ri(r)) fs solid 1.0 title r, ' . \
  'cells using 1:($5 == 1 ? $2 : NaN):(dnu / 2.0):(dy / 2.0) with boxxyerror fs transparent pattern 7 noborder lc rgb "#ffffff" notitle, ' . \
  'cells using 1:($5 >= 2 ? $2 : NaN):(dnu / 2.0):(dy / 2.0) with boxxyerror fs transparent pattern 1 noborder lc rgb "#ffffff" notitle, ' . \
  '1/0 with boxes lc rgb "#707070" fs transparent pattern 7 title "hatched white: an angle past 20°", ' . \
  '1/0 with boxes lc rgb "#707070" fs transparent pattern 1 title "cross-hatched white: past 90°", ' . \
  'cells using 1:($4 > 0 ? $2 : NaN):(dnu / 2.0):(dy / 2.0) with boxxyerror fs transparent pattern 4 noborder lc rgb "#000000" title "hatched black: the sweeps disagree"'

if (ncurves == 0) {
  plot @base
} else {
  plot @base, \
     for [i = 1:ncurves] cdata(i) \
       using 1:(ckind[i] != 1 || column(cl1[i]) < 0 ? $2 : NaN) \
       with lines lw 2.5 dt curve_dt(i) \
       lc rgb (ckind[i] == 2 ? "#ff9900" : "#000000") \
       title (!first(i) ? "" : \
              cname[i] . (ckind[i] == 1 ? ", supercritical" : "")), \
     for [i = 1:ncurves] cdata(i) \
       using 1:(ckind[i] == 1 && column(cl1[i]) >= 0 ? $2 : NaN) \
       with lines lw 2.5 dt 2 lc rgb "#000000" \
       title (ckind[i] == 1 && csub[i] && \
              (sum [j = 1:i-1] ((curve_title(j) eq curve_title(i) && ckind[j] == 1 && csub[j]) ? 1 : 0)) == 0 ? \
              cname[i] . ", subcritical" : ""), \
     for [i = 1:ncurves] cdata(i) \
       using 1:(strcol(cncol[i]) ne "-" ? $2 : NaN):(strcol(cncol[i])) \
       with labels point pt 7 ps 1.2 lc rgb "#000000" offset 1.2,0.6 font ",10" \
       notitle
}

unset output
system("rm -f '" . cells . "'")
