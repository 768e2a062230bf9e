#!/bin/sh
# Routh-Hurwitz versus Hopf over nu in [0.2, 4] (docs/model.md section 5).
#
# Writes, for the parameter file next to this script:
#   results/routh_vs_hopf.csv       per nu: the Routh-Hurwitz count (from the
#                                   characteristic polynomial), dgeev's count,
#                                   Delta_5, the real parts by mode
#                                   (cylstab spectrum);
#   results/routh_vs_hopf_hopf.csv  the Hopf points: nu_H, omega, dRe/dnu,
#                                   secondary, l1, criticality, mode
#                                   (cylstab hopf);
#   results/routh_vs_hopf.png       Re lambda by mode against nu with the Hopf
#                                   points marked, and the Routh count
#                                   (plots/routh_vs_hopf.gp; needs gnuplot).
# Usage: sh analyses/routh_vs_hopf/run.sh [RESULTS_DIR]   (from the top of the
# tree; the tool is $CYLSTAB_BIN, default bin/cylstab).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
bin=${CYLSTAB_BIN:-$top/bin/cylstab}
out=${1:-$top/results}
params=$here/params.ini
nu_lo=0.2
nu_hi=4
step=0.005
mkdir -p "$out"
"$bin" spectrum --params "$params" --nu "$nu_lo:$nu_hi:$step" \
  --out "$out/routh_vs_hopf.csv"
tmp=$out/routh_vs_hopf_hopf.csv.tmp.$$
"$bin" hopf --params "$params" --nu "$nu_lo:$nu_hi" >"$tmp" || {
  rm -f "$tmp"
  exit 1
}
mv "$tmp" "$out/routh_vs_hopf_hopf.csv"
echo "cylstab: wrote $out/routh_vs_hopf.csv and $out/routh_vs_hopf_hopf.csv"
if command -v gnuplot >/dev/null 2>&1; then
  gnuplot -e "spectrum='$out/routh_vs_hopf.csv'; hopf='$out/routh_vs_hopf_hopf.csv'; outfile='$out/routh_vs_hopf.png'" \
    "$top/plots/routh_vs_hopf.gp"
  echo "cylstab: wrote $out/routh_vs_hopf.png"
else
  echo "cylstab: gnuplot not found; no plot" >&2
fi
