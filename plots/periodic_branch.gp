# Branches of periodic orbits against nu: roll amplitude (gamma) above, yaw
# amplitude (beta) below, half peak-to-peak in rad; stable orbits solid,
# unstable dashed (a labelled point joins both, so the line is unbroken where
# stability changes); special points (LPC, PD, NS, H, SC, EP) labelled.
# Input (analyses/periodic_branch/run.sh writes both):
#   low, high  CSVs of `cylstab continue` (header line)
#   outfile    PNG to write
# gnuplot -e "low='results/periodic_branch_low.csv'; \
#             high='results/periodic_branch_high.csv'; \
#             outfile='results/periodic_branch.png'" plots/periodic_branch.gp
if (!exists("low")) low = 'results/periodic_branch_low.csv'
if (!exists("high")) high = 'results/periodic_branch_high.csv'
if (!exists("outfile")) outfile = 'results/periodic_branch.png'

set terminal pngcairo size 1000,800 font ",10"
set output outfile
set datafile separator ','

# columns of `cylstab continue` (nu, ..., yaw_amp = 4, roll_amp = 5, ...,
# stable = 9, label = 10)
NU = 1; BETA = 4; GAMMA = 5; STABLE = 9; LABEL = 10

stab(c) = (column(STABLE) == 1 || strcol(LABEL) ne "") ? column(c) : NaN
unst(c) = (column(STABLE) == 0 || strcol(LABEL) ne "") ? column(c) : NaN
special(c) = (strcol(LABEL) ne "" && strcol(LABEL) ne "START") ? column(c) : NaN

set style line 1 lc rgb '#d95f02' lw 2 dt 1
set style line 2 lc rgb '#d95f02' lw 2 dt 2
set style line 3 lc rgb '#7570b3' lw 2 dt 1
set style line 4 lc rgb '#7570b3' lw 2 dt 2

set multiplot layout 2,1 title "Periodic orbits of the suspended cylinder (solid: stable, dashed: unstable)"
set grid
set key top left
set xrange [0.5:3.5]
set ylabel "roll amplitude gamma (rad)"
plot low  skip 1 using NU:(stab(GAMMA)) with lines ls 1 title "low-speed branch (yaw, then roll)", \
     low  skip 1 using NU:(unst(GAMMA)) with lines ls 2 notitle, \
     high skip 1 using NU:(stab(GAMMA)) with lines ls 3 title "high-speed yaw branch", \
     high skip 1 using NU:(unst(GAMMA)) with lines ls 4 notitle, \
     low  skip 1 using NU:(special(GAMMA)):LABEL with labels point pt 7 ps 0.8 offset char 0.8,0.8 notitle, \
     high skip 1 using NU:(special(GAMMA)):LABEL with labels point pt 7 ps 0.8 offset char 0.8,0.8 notitle
set xlabel "nu = v / sqrt(g l)"
set ylabel "yaw amplitude beta (rad)"
plot low  skip 1 using NU:(stab(BETA)) with lines ls 1 notitle, \
     low  skip 1 using NU:(unst(BETA)) with lines ls 2 notitle, \
     high skip 1 using NU:(stab(BETA)) with lines ls 3 notitle, \
     high skip 1 using NU:(unst(BETA)) with lines ls 4 notitle, \
     low  skip 1 using NU:(special(BETA)):LABEL with labels point pt 7 ps 0.8 offset char 0.8,0.8 notitle, \
     high skip 1 using NU:(special(BETA)):LABEL with labels point pt 7 ps 0.8 offset char 0.8,0.8 notitle
unset multiplot
