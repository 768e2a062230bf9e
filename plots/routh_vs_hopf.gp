# Routh-Hurwitz versus Hopf: Re lambda of the three oscillatory pairs of the
# trivial equilibrium against nu, by mode, with the Hopf points marked, and
# below it the number of right-half-plane roots from the Routh array.
# Input (analyses/routh_vs_hopf/run.sh writes both):
#   spectrum  CSV of `cylstab spectrum` (header line)
#   hopf      CSV of `cylstab hopf` (a comment line, then a header line)
#   outfile   PNG to write
# gnuplot -e "spectrum='results/routh_vs_hopf.csv'; \
#             hopf='results/routh_vs_hopf_hopf.csv'; \
#             outfile='results/routh_vs_hopf.png'" plots/routh_vs_hopf.gp
if (!exists("spectrum")) spectrum = 'results/routh_vs_hopf.csv'
if (!exists("hopf")) hopf = 'results/routh_vs_hopf_hopf.csv'
if (!exists("outfile")) outfile = 'results/routh_vs_hopf.png'

set terminal pngcairo size 1000,800 font ",10"
set output outfile
set datafile separator ','
set datafile missing 'nan'

# columns of the spectrum file
NU = 1; RH = 3; NUNST = 5
REP = 7; RER = 9; REY = 11
P1RE = 13; P1MODE = 15; P2RE = 16; P2MODE = 18; P3RE = 19; P3MODE = 21
# columns of the Hopf file
HNU = 1; HOM = 3; HL1 = 7; HCRIT = 8; HMODE = 9

modecolor(s) = (s eq "pitch") ? 0x1b9e77 : (s eq "roll") ? 0xd95f02 : \
               (s eq "yaw") ? 0x7570b3 : 0x999999

stats spectrum skip 1 using NU nooutput
set xrange [STATS_min:STATS_max]
set lmargin 12
set rmargin 4
set multiplot title "Routh-Hurwitz versus Hopf: trivial equilibrium of system (10)"

set size 1,0.64
set origin 0,0.32
set ylabel "Re {/Symbol l}  (1/{/Symbol t})"
set xlabel ""
set format x ""
set grid
set key top left box opaque
set xzeroaxis lt -1 lw 1.5
plot spectrum skip 1 using NU:REP with lines lw 2 lc rgb modecolor("pitch") \
       title "pair with most pitch energy", \
     '' skip 1 using NU:RER with lines lw 2 lc rgb modecolor("roll") \
       title "pair with most roll energy", \
     '' skip 1 using NU:REY with lines lw 2 lc rgb modecolor("yaw") \
       title "pair with most yaw energy", \
     '' skip 1 every 4 using NU:P1RE:(modecolor(strcol(P1MODE))) \
       with points pt 7 ps 0.35 lc rgb variable title "pairs, coloured by eigenvector label", \
     '' skip 1 every 4 using NU:P2RE:(modecolor(strcol(P2MODE))) \
       with points pt 7 ps 0.35 lc rgb variable notitle, \
     '' skip 1 every 4 using NU:P3RE:(modecolor(strcol(P3MODE))) \
       with points pt 7 ps 0.35 lc rgb variable notitle, \
     hopf skip 1 using HNU:(0.0):(modecolor(strcol(HMODE))) \
       with points pt 6 ps 2.5 lw 2 lc rgb variable title "Hopf points", \
     '' skip 1 using HNU:(0.0):(sprintf(" {/Symbol n}_H = %.4f\n %s %s\n l_1 = %.3g", \
       column(HNU), strcol(HMODE), strcol(HCRIT), column(HL1))) \
       with labels left offset 1,2.5 font ",9" notitle

set size 1,0.32
set origin 0,0
set format x "%g"
set xlabel "{/Symbol n} = v / sqrt(g l)"
set ylabel "roots with Re > 0"
set yrange [-0.5:6.5]
set ytics 0,2,6
unset xzeroaxis
plot spectrum skip 1 using NU:RH with steps lw 2 lc rgb "black" \
       title "Routh array: sign changes of the first column", \
     '' skip 1 using NU:NUNST with points pt 1 ps 0.4 lc rgb "red" \
       title "dgeev: eigenvalues with Re > 0"
unset multiplot
