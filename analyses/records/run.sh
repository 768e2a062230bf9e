#!/bin/sh
# Synthetic GY-521 records of the model's settled motion at nu = 1.0
# (yaw-only), 2.28 (constant roll) and 2.6 (beating), each 29 s (the
# paper's files: 1700 read-outs of 0.017 s) and 120 s, with a gyroscope
# bias of 0.05 1/s, noise of 1% of the full scale (0.044 1/s) and 16-bit
# counts; each classified (`cylstab record`) and compared with the model
# (`cylstab compare`, plots/compare.gp); then the table of what a verdict
# needs: every record length x noise level, the regime `record` gives.
# Run from the top of the tree:   sh analyses/records/run.sh
# Writes results/records/: rec_NU_LEN.txt (the records), record_NU_LEN.json,
# compare_NU_LEN.txt, rates_NU_LEN.csv, compare_NU_LEN.png, table.csv.
set -eu
make -s bin/cylstab
out=results/records
mkdir -p "$out"
B=bin/cylstab
for nu in 1.0 2.28 2.6; do
  for n in 1700 7059; do
    len=$([ $n = 1700 ] && echo 29 || echo 120)
    r="$out/rec_${nu}_${len}.txt"
    $B simulate --format gy521 --nu $nu --samples $n --bias 0.05 \
      --noise 0.044 --seed 1 --out "$r" --json >"$out/truth_${nu}_${len}.json"
    $B record "$r" --nu $nu --json >"$out/record_${nu}_${len}.json"
    $B compare --record "$r" --nu $nu --rates-out "$out/rates_${nu}_${len}.csv" \
      >"$out/compare_${nu}_${len}.txt"
    gnuplot -e "datafile='$out/rates_${nu}_${len}.csv'; title0='nu = $nu, synthetic GY-521 record of $len s (bias 0.05 1/s, noise 0.044 1/s): measured left, model right'; outfile='$out/compare_${nu}_${len}.png'" \
      plots/compare.gp
    printf 'nu = %s, %s s: ' "$nu" "$len"
    sed -n 's/^regime  *\([^ ]*\)  *\([^ ]*\).*/record \1, model \2/p' \
      "$out/compare_${nu}_${len}.txt"
  done
done
# What the verdict needs: record length (s) x gyroscope noise (fraction of
# the 4.37 1/s full scale), bias 0.05 1/s, seed 1 each.
t="$out/table.csv"
echo "nu,model_regime,length_s,noise_fs,noise,regime,mod_depth,roll_rate_err,yaw_rate_err,roll_freq_err" >"$t"
for nu in 1.0 2.28 2.6; do
  for len in 29 60 90 120 240; do
    n=$(awk -v l=$len 'BEGIN { printf "%d", l / 0.017 + 1 }')
    for fs in 0 0.005 0.01 0.03 0.05; do
      sigma=$(awk -v f=$fs 'BEGIN { printf "%.6g", f * 4.3656 }')
      r="$out/tab.txt"
      $B simulate --format gy521 --nu $nu --samples $n --bias 0.05 \
        --noise "$sigma" --seed 1 --out "$r" --json >"$out/tab_truth.json"
      $B record "$r" --nu $nu --json >"$out/tab_rec.json"
      python3 - "$nu" "$len" "$fs" "$sigma" "$out/tab_truth.json" \
        "$out/tab_rec.json" >>"$t" <<'PY'
import json, sys
nu, ln, fs, sg, tf, rf = sys.argv[1:]
t = json.load(open(tf)); r = json.load(open(rf))
err = lambda k: r[k] / t[k] - 1.0
print("%s,%s,%s,%s,%s,%s,%.4g,%.3g,%.3g,%.3g" % (
    nu, t["regime"], ln, fs, sg, r["regime"], r["mod_depth"] or 0.0,
    err("roll_rate_amp"), err("yaw_rate_amp"), err("roll_freq_hz")))
PY
    done
  done
done
rm -f "$out/tab.txt" "$out/tab_truth.json" "$out/tab_rec.json"
echo "cylstab: wrote $out/ (records, record_*.json, compare_*.txt and .png, table.csv)"
