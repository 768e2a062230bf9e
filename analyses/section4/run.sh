#!/bin/sh
# Section 4 of the paper with cylstab: the regime map (both sweeps) and the
# calculated panels of Figs. 3 and 4 (body-axis rates wx, wy in 1/s against
# time in s at nu = 2.28 and 2.6). Run from the top of the tree:
#   sh analyses/section4/run.sh
# Writes results/section4/{map.csv,mode_map.png,map_floquet.csv,sim_2.28.csv,
# sim_2.6.csv,rates.png} and prints the band summary. Default parameters (params.ini
# here only documents that).
set -eu
make -s bin/cylstab
out=results/section4
mkdir -p "$out"
P=analyses/section4/params.ini
bin/cylstab map --params "$P" --nu 0.5:3.5:0.01 --sweep both --threads 2 \
  --out "$out/map.csv"
gnuplot -e "datafile='$out/map.csv'; outfile='$out/mode_map.png'" \
  plots/mode_map.gp
# The cross-check around the band edges: Floquet multipliers of the orbit
# solved by shooting from each periodic verdict (a few seconds).
bin/cylstab map --params "$P" --nu 2.2:2.9:0.01 --sweep both --threads 2 \
  --floquet --out "$out/map_floquet.csv"
# Figs. 3 and 4: from the default start (beta = 0.01 rad); the motion has
# settled well before tau = 2500 (t = 822 s) at both speeds; shown: 60 s of
# the settled motion, t = 900..960 s.
for nu in 2.28 2.6; do
  bin/cylstab simulate --params "$P" --nu $nu --t-end 3000 --dt-out 0.02 \
    --out "$out/sim_$nu.csv"
done
gnuplot -e "file1='$out/sim_2.28.csv'; title1='nu = 2.28 (paper Fig. 3; the paper quotes v = 7.1 m/s): constant-amplitude roll'; file2='$out/sim_2.6.csv'; title2='nu = 2.6 (paper Fig. 4; the paper quotes v = 8.1 m/s): beating'; t0=900; t1=960; outfile='$out/rates.png'" \
  plots/body_rates.gp
echo "cylstab: wrote $out/map.csv, mode_map.png, sim_2.28.csv, sim_2.6.csv, rates.png"
