#!/bin/sh
# Section 4 of the paper with cylstab: the regime map (both sweeps) and the
# calculated panels of Figs. 3 and 4 (body-axis rates wx, wy in 1/s against
# time in s at nu = 2.28 and 2.6). Run from the top of the tree:
#   sh analyses/section4/run.sh
# Writes results/section4/{map.csv,mode_map.png,map_floquet.csv,sim_2.28.csv,
# sim_2.6.csv,classify_2.28.txt,classify_2.6.txt,rates.png} and prints the
# band summary and the regime of each simulated series. Default parameters (params.ini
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
# Figs. 3 and 4: from the default start (beta = 0.01 rad); shown: 60 s of
# the motion, t = 900..960 s (tau 2740..2920). Whether it has settled by
# then is not assumed: `classify` says where its windows first agree (with
# the default parameters, tau 1300 at 2.28 and 2200 at 2.6, where the
# beating's slow transient still lingers at tau = 2500).
for nu in 2.28 2.6; do
  bin/cylstab simulate --params "$P" --nu $nu --t-end 3000 --dt-out 0.02 \
    --out "$out/sim_$nu.csv"
  bin/cylstab classify --params "$P" --in "$out/sim_$nu.csv" \
    >"$out/classify_$nu.txt"
  sed -n 2p "$out/classify_$nu.txt" | sed "s/^/nu = $nu: /"
done
gnuplot -e "file1='$out/sim_2.28.csv'; title1='nu = 2.28 (paper Fig. 3; the paper quotes v = 7.1 m/s): constant-amplitude roll'; file2='$out/sim_2.6.csv'; title2='nu = 2.6 (paper Fig. 4; the paper quotes v = 8.1 m/s): beating'; t0=900; t1=960; outfile='$out/rates.png'" \
  plots/body_rates.gp
echo "cylstab: wrote $out/map.csv, mode_map.png, map_floquet.csv, sim_2.28.csv, sim_2.6.csv, classify_*.txt, rates.png"
