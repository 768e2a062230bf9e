#!/bin/sh
# Calibration of the parameters the paper did not measure, with `cylstab fit`
# (docs/fit.md). Run from the top of the tree:
#   sh analyses/calibration/run.sh            (THREADS=2 by default)
# Writes results/calibration/: paper.json, paper_best.ini (the paper's
# procedure), ns_delta.txt (its edge against delta by continuation),
# paper_map.csv, paper_mode_map.png (the map at its best delta), paper_mu.json
# (mu free too), full.json, full_best.ini (the Section-4 fit), full_map.csv,
# full_mode_map.png, full_floquet.csv, full_branch.csv, full_chart.csv (the
# map, the Floquet-checked map and the branch's NS points, the regime chart
# over (nu, Jy) at the best set, full_chart.png), lhs.json (the best of 2000 Latin-hypercube
# sets, same target and misfit; LHS=N for another count, LHS=0 to skip),
# paper_map.txt, full_map.txt, full_branch.txt (the summaries), times.txt (wall and CPU seconds of each
# fit). OBSERVED=1: also section4_observed.ini. FULL_PROFILES=1: the Section-4 profiles with
# the others re-fitted (about 9000 evaluations) instead of one at a time.
set -eu
make -s bin/cylstab
A=analyses/calibration
out=results/calibration
T=${THREADS:-2}
mkdir -p "$out"
sum() { python3 "$A/summary.py" "$1"; }
# cpu NAME CMD...: runs CMD, appends its wall and CPU seconds (user + system,
# its threads included) and the load average to times.txt (and stderr:
# standard output is the command's)
cpu() {
  n=$1
  shift
  /usr/bin/time -o "$out/.time" -f "%e %U %S" "$@"
  read -r w u s <"$out/.time"
  echo "$n: wall $w s, cpu $(awk "BEGIN{print $u + $s}") s, load $(cut -d' ' -f1-3 /proc/loadavg)" |
    tee -a "$out/times.txt" >&2
  rm -f "$out/.time"
}
: >"$out/times.txt"

echo "== the paper's procedure: mu = 2, delta in [10, 400], edge constant-roll -> beating at 2.30"
cpu paper bin/cylstab fit --target "$A/paper.ini" --set mu=2 --threads "$T" --quiet \
  --json --out "$out/paper_best.ini" >"$out/paper.json"
sum "$out/paper.json"
# The edge (the NS point where the constant-roll orbit loses stability) as a
# function of delta at mu = 2, each by `continue` from the orbit at 2.45.
echo "== the NS point against delta (mu = 2), by continuation"
: >"$out/ns_delta.txt"
for d in 62 66 70 75 80 85 88 92 95 98; do
  bin/cylstab continue --from sim --nu0 2.45 --nu 2.45:2.7 --direction up \
    --set mu=2 --set delta=$d --json --out /dev/null |
    python3 -c "import json,sys; j=json.load(sys.stdin); ns=[p['nu'] for p in j['special_points'] if p['type']=='NS']; print('delta = $d: first NS at nu = %s' % (('%.6f' % ns[0]) if ns else 'none in 2.45-2.7'))" |
    tee -a "$out/ns_delta.txt"
done
bin/cylstab map --params "$out/paper_best.ini" --nu 0.5:3.5:0.01 --sweep both \
  --threads "$T" --quiet --out "$out/paper_map.csv" 2>"$out/paper_map.txt"
cat "$out/paper_map.txt"
gnuplot -e "datafile='$out/paper_map.csv'; outfile='$out/paper_mode_map.png'" \
  plots/mode_map.gp

echo "== the paper's procedure with mu free too"
cpu paper_mu bin/cylstab fit --target "$A/paper_mu.ini" --threads "$T" --quiet --json \
  --out "$out/paper_mu_best.ini" >"$out/paper_mu.json"
sum "$out/paper_mu.json"

echo "== the full fit: mu, delta, mass, Jy, czs, mys; Section 4"
Q=--quick
[ "${FULL_PROFILES:-0}" = 1 ] && Q=
cpu full bin/cylstab fit --target "$A/section4.ini" --threads "$T" --quiet $Q --json \
  --out "$out/full_best.ini" >"$out/full.json"
sum "$out/full.json"
bin/cylstab map --params "$out/full_best.ini" --nu 0.5:3.5:0.01 --sweep both \
  --threads "$T" --quiet --out "$out/full_map.csv" 2>"$out/full_map.txt"
cat "$out/full_map.txt"
gnuplot -e "datafile='$out/full_map.csv'; outfile='$out/full_mode_map.png'" \
  plots/mode_map.gp
# the stability of the orbits: the map with the Floquet cross-check around
# the bands, and the branch of orbits from nu = 1 with its NS points
bin/cylstab map --params "$out/full_best.ini" --nu 1.8:3.2:0.02 --sweep up \
  --floquet --quiet --out "$out/full_floquet.csv"
bin/cylstab continue --params "$out/full_best.ini" --from sim --nu0 1 \
  --nu 0.5:3.5 --out "$out/full_branch.csv" >"$out/full_branch.txt" 2>&1 || true
cat "$out/full_branch.txt"
# the NS curve of the band's onset in (nu, Jy) at the best set's others,
# from the fit's onset (rounded to 0.01), over 0.8-1.2 of the best Jy
jy=$(python3 -c "import json; print(json.load(open('$out/full.json'))['best']['Jy'])")
nu_ns=$(python3 -c "import json; print(['%.2f' % o['got'] for o in json.load(open('$out/full.json'))['observations'] if o['key'] == 'edge.constant-roll.beating'][0])")
bin/cylstab curve ns --params "$out/full_best.ini" --nu0 "$nu_ns" --par Jy \
  --range "$(python3 -c "j=$jy; print('%.4f:%.4f' % (0.8*j, 1.2*j))")" \
  --nu-range 1.0:2.9 --out "$out/full_ns_curve.csv" || true
# the regime chart over (nu, Jy) around the best Jy
bin/cylstab map --params "$out/full_best.ini" --nu 1.5:3.2:0.02 --sweep up \
  --par "Jy=$(python3 -c "j=$jy; print('%.4f:%.4f:%.4f' % (0.8*j, 1.2*j, 0.04*j))")" \
  --threads "$T" --quiet --out "$out/full_chart.csv" 2>"$out/full_chart.txt"
gnuplot -e "datafile='$out/full_chart.csv'; outfile='$out/full_chart.png'; mark_y=$jy; mark_label='best Jy = $jy'" \
  plots/regime_chart.gp

N=${LHS:-2000}
if [ "$N" -gt 0 ]; then
  echo "== brute force: the best of $N Latin-hypercube sets, same target and misfit"
  cpu lhs bin/cylstab fit --target "$A/section4.ini" --sample "$N" --threads "$T" \
    --quiet --json >"$out/lhs.json"
  sum "$out/lhs.json"
fi
if [ "${OBSERVED:-0}" = 1 ]; then
  echo "== the observations alone (without beating persisting)"
  cpu observed bin/cylstab fit --target "$A/section4_observed.ini" --threads "$T" \
    --quiet --quick --json --out "$out/observed_best.ini" >"$out/observed.json"
  sum "$out/observed.json"
fi
echo "cylstab: wrote $out/"
