# Branches of periodic orbits of the two models against nu: roll amplitude
# above, yaw amplitude below (half peak-to-peak, rad); system (10) in greys,
# the large-angle model in colour; stable solid, unstable dashed; special
# points (LPC, NS, SC, H) labelled (H: the Hopf points of the equilibrium,
# where a branch starts or ends).
#   gnuplot -e "slow='results/large_angle_branch_small_low.csv'; \
#               shigh='results/large_angle_branch_small_high.csv'; \
#               llow='results/large_angle_branch_large_low.csv'; \
#               lhigh='results/large_angle_branch_large_high.csv'; \
#               outfile='results/large_angle_branches.png'" \
#           plots/large_angle_branches.gp
if (!exists("slow")) slow = 'results/large_angle_branch_small_low.csv'
if (!exists("shigh")) shigh = 'results/large_angle_branch_small_high.csv'
if (!exists("llow")) llow = 'results/large_angle_branch_large_low.csv'
if (!exists("lhigh")) lhigh = 'results/large_angle_branch_large_high.csv'
if (!exists("outfile")) outfile = 'results/large_angle_branches.png'

set terminal pngcairo size 1200,900 font ",10"
set output outfile
set datafile separator ','
NU = 1; BETA = 4; GAMMA = 5; STABLE = 9; LABEL = 10
stab(c) = (column(STABLE) == 1 || strcol(LABEL) ne "") ? column(c) : NaN
unst(c) = (column(STABLE) == 0 || strcol(LABEL) ne "") ? column(c) : NaN
special(c) = (strcol(LABEL) ne "" && strcol(LABEL) ne "START" && strcol(LABEL) ne "EP") ? column(c) : NaN

set style line 1 lc rgb '#999999' lw 2 dt 1
set style line 2 lc rgb '#999999' lw 2 dt 2
set style line 3 lc rgb '#d95f02' lw 2 dt 1
set style line 4 lc rgb '#d95f02' lw 2 dt 2
set style line 5 lc rgb '#7570b3' lw 2 dt 1
set style line 6 lc rgb '#7570b3' lw 2 dt 2
set style line 7 lc rgb '#555555' lw 1.5 dt 1
set style line 8 lc rgb '#555555' lw 1.5 dt 2

set multiplot layout 2,1 title "Periodic orbits: system (10) (grey) and the large-angle model (colour); solid stable, dashed unstable"
set grid
set xrange [0.5:3.5]
do for [row = 1:2] {
  c = row == 1 ? GAMMA : BETA
  set ylabel (row == 1 ? "roll amplitude gamma (rad)" : "yaw amplitude beta (rad)")
  if (row == 2) { set xlabel "nu = v / sqrt(g l)"; unset key } else { unset xlabel; set key top left }
  plot slow  skip 1 using NU:(stab(c)) with lines ls 1 title "(10): low-speed branch", \
       slow  skip 1 using NU:(unst(c)) with lines ls 2 notitle, \
       shigh skip 1 using NU:(stab(c)) with lines ls 7 title "(10): high-speed yaw branch", \
       shigh skip 1 using NU:(unst(c)) with lines ls 8 notitle, \
       llow  skip 1 using NU:(stab(c)) with lines ls 3 title "large: low-speed branch", \
       llow  skip 1 using NU:(unst(c)) with lines ls 4 notitle, \
       lhigh skip 1 using NU:(stab(c)) with lines ls 5 title "large: high-speed yaw branch", \
       lhigh skip 1 using NU:(unst(c)) with lines ls 6 notitle, \
       slow  skip 1 using NU:(special(c)):LABEL with labels point pt 6 ps 0.8 tc rgb '#666666' offset char 0.8,-0.8 notitle, \
       shigh skip 1 using NU:(special(c)):LABEL with labels point pt 6 ps 0.8 tc rgb '#666666' offset char 0.8,-0.8 notitle, \
       llow  skip 1 using NU:(special(c)):LABEL with labels point pt 7 ps 0.8 tc rgb '#d95f02' offset char 0.8,0.8 notitle, \
       lhigh skip 1 using NU:(special(c)):LABEL with labels point pt 7 ps 0.8 tc rgb '#7570b3' offset char 0.8,0.8 notitle
}
unset multiplot
