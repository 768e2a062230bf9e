#!/bin/sh
# Branches of periodic orbits over nu in [0.5, 3.5].
#
# The default model has two branches of periodic orbits on this range:
#   low   the yaw oscillation that exists from low speed: started from a
#         simulation at nu = 0.5 (beta = 0.01) and continued up; near the
#         yaw/pendulum resonance it turns into the constant-amplitude roll,
#         loses and regains stability at Neimark-Sacker points (beating is
#         born there), and ends on the roll Hopf point of the equilibrium;
#   high  the fast yaw oscillation born at the yaw Hopf point of the
#         equilibrium (found as `cylstab hopf` finds it) and continued up to
#         nu = 3.5.
# Writes, for the parameter file next to this script:
#   results/periodic_branch_low.csv, results/periodic_branch_high.csv
#       one row per orbit (columns: `cylstab continue --help`);
#   results/periodic_branch_low.json, results/periodic_branch_high.json
#       the special points (type, nu, period, NS angle) and how each branch
#       ended;
#   results/periodic_branch.png
#       roll and yaw amplitudes against nu, stable solid, unstable dashed,
#       special points labelled (plots/periodic_branch.gp; needs gnuplot).
# Usage: sh analyses/periodic_branch/run.sh [RESULTS_DIR]   (from the top of
# the tree; the tool is $CYLSTAB_BIN, default bin/cylstab).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
bin=${CYLSTAB_BIN:-$top/bin/cylstab}
out=${1:-$top/results}
params=$here/params.ini
range=0.5:3.5
mkdir -p "$out"
run() { # name, then the continue options
  name=$1
  shift
  tmp=$out/periodic_branch_$name.json.tmp.$$
  "$bin" continue --params "$params" --nu "$range" "$@" \
    --out "$out/periodic_branch_$name.csv" --json >"$tmp" || {
    rm -f "$tmp"
    exit 1
  }
  mv "$tmp" "$out/periodic_branch_$name.json"
}
run low --from sim --nu0 0.5
run high --from hopf --nu0 1.45
echo "cylstab: wrote $out/periodic_branch_low.csv, $out/periodic_branch_high.csv and their .json"
if command -v gnuplot >/dev/null 2>&1; then
  gnuplot -e "low='$out/periodic_branch_low.csv'; high='$out/periodic_branch_high.csv'; outfile='$out/periodic_branch.png'" \
    "$top/plots/periodic_branch.gp"
  echo "cylstab: wrote $out/periodic_branch.png"
else
  echo "cylstab: gnuplot not found; no plot" >&2
fi
