#!/bin/sh
# System (10) and the large-angle model side by side (docs/large-angle-model.md).
#
# With the default parameters, for model = small and model = large:
#   - the regime map over nu in [0.5, 3.5] step 0.01, both sweeps (the
#     default map of `make map`), its band summary and its run time;
#   - the Hopf points of the trivial equilibrium over nu in [0.3, 4];
#   - the two branches of periodic orbits of analyses/periodic_branch (the
#     low-speed branch from a simulation at nu = 0.5, the fast yaw branch
#     from the yaw Hopf point) with their special points;
# and, to tell the stabilizer's sign apart from the rest of the large-angle
# model, the map and Hopf points of system (10) with stab_roll = derived.
# Then the calibration search for the paper's Section-4 picture with the
# large model (section4_target.ini, once per aerodynamic table), if the
# tool has the verb `fit`; otherwise a note says that this step did not run.
#
# Writes to RESULTS_DIR (default results/):
#   large_angle_map_{small,large,small_derived}.csv        the maps
#   large_angle_map_{small,large,small_derived}.txt        their band summaries
#   large_angle_hopf_{small,large,small_derived}.csv       Hopf points
#   large_angle_branch_{small,large}_{low,high}.{csv,json} branches, special points
#   large_angle_grid_delta_mu.{csv,txt}  the large model's up sweep for nine
#                             (delta, mu) pairs, and its per-row summary
#   large_angle_timing.txt    wall and CPU seconds of each run, with the load
#   large_angle_summary.txt   the figures side by side (needs python3)
#   large_angle_maps.txt      the two maps as a text figure (text_figure.py;
#                             docs/large-angle-model.md section 13 shows it)
#   large_angle_maps.png      the two mode maps on one figure (gnuplot)
#   large_angle_branches.png  the branches of both models (gnuplot)
#   large_angle_fit_{piecewise,printed,linear}.{json,ini}  with `fit`
# Usage: sh analyses/large_angle/run.sh [RESULTS_DIR]   (from the top of the
# tree; the tool is $CYLSTAB_BIN, default bin/cylstab). FIT_ARGS adds options
# to `cylstab fit` (e.g. FIT_ARGS="--max-evals 60 --quick").
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
bin=${CYLSTAB_BIN:-$top/bin/cylstab}
out=${1:-$top/results}
branch_params=$top/analyses/periodic_branch/params.ini
mkdir -p "$out"
timing=$out/large_angle_timing.txt
: >"$timing"

# cpu_seconds: user + system CPU time of this shell's children so far
# (`times` of this shell, not of a subshell: through a file)
times_file=$out/.large_angle_times.$$
cpu_seconds() {
  awk 'NR == 2 { split($1, u, /[ms]/); split($2, s, /[ms]/);
                 print u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$times_file"
}
load() { uptime | sed 's/.*load average: */load average /'; }

map() { # name, then --set options
  name=$1
  shift
  t0=$(date +%s.%N)
  times >"$times_file"
  c0=$(cpu_seconds)
  "$bin" map --nu 0.5:3.5:0.01 --sweep both --threads 2 "$@" \
    --out "$out/large_angle_map_$name.csv" 2>"$out/large_angle_map_$name.txt"
  t1=$(date +%s.%N)
  times >"$times_file"
  c1=$(cpu_seconds)
  echo "map $name: $(awk "BEGIN { print $t1 - $t0 }") s wall, $(awk "BEGIN { print $c1 - $c0 }") s CPU (2 threads); $(load)" >>"$timing"
  "$bin" hopf --nu 0.3:4 "$@" >"$out/large_angle_hopf_$name.csv" 2>/dev/null
}

branch() { # model, name, then the continue options
  model=$1
  name=$2
  shift 2
  tmp=$out/large_angle_branch_${model}_$name.json.tmp.$$
  t0=$(date +%s.%N)
  times >"$times_file"
  c0=$(cpu_seconds)
  "$bin" continue --params "$branch_params" --set model="$model" --nu 0.5:3.5 \
    "$@" --out "$out/large_angle_branch_${model}_$name.csv" --json >"$tmp" 2>/dev/null || {
    rm -f "$tmp"
    exit 1
  }
  t1=$(date +%s.%N)
  times >"$times_file"
  c1=$(cpu_seconds)
  echo "continue $model $name: $(awk "BEGIN { print $t1 - $t0 }") s wall, $(awk "BEGIN { print $c1 - $c0 }") s CPU; $(load)" >>"$timing"
  mv "$tmp" "$out/large_angle_branch_${model}_$name.json"
}

map small --set model=small
map large --set model=large
map small_derived --set model=small --set stab_roll=derived

# the fast yaw branch starts at each model's yaw Hopf point (the first
# Hopf point, the yaw pair's, in its hopf CSV)
yaw_hopf() { awk -F, 'NR == 2 { print $1 }' "$out/large_angle_hopf_$1.csv"; }
for model in small large; do
  branch "$model" low --from sim --nu0 0.5
  branch "$model" high --from hopf --nu0 "$(yaw_hopf "$model")"
done
echo "cylstab: wrote the maps, Hopf points and branches of both models to $out"

# A coarse look at two unmeasured parameters with the large model (not the
# calibration search, which is `fit`'s, below): the up sweep over nu 2.0 to
# 3.4 for delta = 40, 120, 200 and mu = 1, 2.5, 4 (the paper: 88 and 2).
rm -f "$out/large_angle_grid_delta_mu.csv" "$out/large_angle_grid_delta_mu.csv.journal"
times >"$times_file"
c0=$(cpu_seconds)
t0=$(date +%s.%N)
"$bin" map --nu 2.0:3.4:0.02 --sweep up --set model=large --par delta=40:200:80 \
  --par mu=1:4:1.5 --threads 2 --quiet --out "$out/large_angle_grid_delta_mu.csv" \
  2>"$out/large_angle_grid_delta_mu.txt"
t1=$(date +%s.%N)
times >"$times_file"
c1=$(cpu_seconds)
echo "map --par delta, mu (large, 9 rows): $(awk "BEGIN { print $t1 - $t0 }") s wall, $(awk "BEGIN { print $c1 - $c0 }") s CPU; $(load)" >>"$timing"
rm -f "$times_file"

if command -v python3 >/dev/null 2>&1; then
  python3 "$here/summary.py" "$out" >"$out/large_angle_summary.txt"
  python3 "$here/text_figure.py" "$out/large_angle_map_small.csv" \
    "$out/large_angle_map_large.csv" >"$out/large_angle_maps.txt"
  echo "cylstab: wrote $out/large_angle_summary.txt and $out/large_angle_maps.txt"
else
  echo "cylstab: python3 not found; no summary" >&2
fi

if command -v gnuplot >/dev/null 2>&1; then
  gnuplot -e "small='$out/large_angle_map_small.csv'; large='$out/large_angle_map_large.csv'; outfile='$out/large_angle_maps.png'" \
    "$top/plots/large_angle_maps.gp"
  gnuplot -e "slow='$out/large_angle_branch_small_low.csv'; shigh='$out/large_angle_branch_small_high.csv'; llow='$out/large_angle_branch_large_low.csv'; lhigh='$out/large_angle_branch_large_high.csv'; outfile='$out/large_angle_branches.png'" \
    "$top/plots/large_angle_branches.gp"
  echo "cylstab: wrote $out/large_angle_maps.png and $out/large_angle_branches.png"
else
  echo "cylstab: gnuplot not found; no plots" >&2
fi

# The calibration search with the large model: does any plausible set give
# the Section-4 picture? Needs the verb `fit`.
if "$bin" fit --help >/dev/null 2>&1; then
  for aero in piecewise printed linear; do
    # shellcheck disable=SC2086
    "$bin" fit --target "$here/section4_target.ini" --set model=large \
      --set aero="$aero" --threads 2 --quiet ${FIT_ARGS:-} \
      --out "$out/large_angle_fit_$aero.ini" --json \
      >"$out/large_angle_fit_$aero.json"
    echo "cylstab: fit with aero = $aero: $out/large_angle_fit_$aero.json"
  done
else
  echo "cylstab: this tool has no verb 'fit': the calibration search with the large model (section4_target.ini) did not run" >&2
fi
