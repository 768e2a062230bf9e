#!/bin/sh
# The stability charts over (nu, KEY) for KEY = delta, mu, Jy and mass at
# the defaults: the Hopf curves of the trivial equilibrium through its two
# Hopf points (nu = 1.451 yaw, 2.876 roll) and the torus (Neimark-Sacker)
# curves through the three NS points of the default branch (nu = 2.548,
# 2.636, 2.767), each by `cylstab curve`; the regions between the curves
# named by `cylstab regime` at probe points (midway between consecutive
# crossings of the curves with three lines KEY = const); the table of
# where each line crosses the torus curves (table.awk). Run from the top
# of the tree:
#   sh analyses/stability_chart/run.sh
# Writes results/stability_chart/KEY_{hopf_*,ns_*}.csv (the curves; also
# what analyses/regime_chart/run.sh draws with CURVES_DIR), KEY_regions.csv,
# KEY.png, KEY_table.txt, and times.txt (CPU seconds of every curve).
set -eu
make -s bin/cylstab
out=results/stability_chart
mkdir -p "$out"
: > "$out/times.txt"
B=bin/cylstab
curve() { # NAME ARGS...: one curve into $out/NAME.csv, its CPU time noted
  name=$1
  shift
  if ! /usr/bin/env time -f "%U" -o "$out/$name.time" "$B" curve "$@" \
      --out "$out/$name.csv" 2>"$out/$name.err"; then
    echo "cylstab: $name: $(grep -v note: "$out/$name.err" | tail -1)" >&2
  fi
  echo "$name $(cat "$out/$name.time" 2>/dev/null) s CPU" >>"$out/times.txt"
}
chart() { # KEY RANGE DEFAULT PROBES(3 values of KEY)
  key=$1 range=$2 default=$3 probes=$4
  curve "${key}_hopf_yaw" hopf --nu0 1.45 --par "$key" --range "$range"
  curve "${key}_hopf_roll" hopf --nu0 2.876 --par "$key" --range "$range"
  for nu0 in 2.548 2.636 2.767; do
    curve "${key}_ns_$nu0" ns --nu0 "$nu0" --par "$key" --range "$range"
  done
  files=$(ls "$out/${key}"_hopf_*.csv "$out/${key}"_ns_*.csv 2>/dev/null || true)
  # the crossings of every curve with KEY = q, and the probes between them
  # shellcheck disable=SC2086
  awk -v probes="$probes" -f analyses/stability_chart/table.awk $files \
    >"$out/${key}_table.txt"
  echo "nu,$key,name" >"$out/${key}_regions.csv"
  grep '^probe ' "$out/${key}_table.txt" | while read -r _ q nu; do
    name=$("$B" regime --nu "$nu" --set "$key=$q" --json 2>/dev/null |
      sed -n 's/^[[:space:]]*"regime":[[:space:]]*"\([^"]*\)".*/\1/p')
    echo "$nu,$q,${name:-?}" >>"$out/${key}_regions.csv"
  done
  gnuplot -e "curves='$(echo $files)'; regions='$out/${key}_regions.csv'; outfile='$out/$key.png'; mark_y=$default; mark_label='default $key = $default'; xrange_lo=1.2; xrange_hi=3.2" \
    plots/stability_chart.gp
}
chart delta 10:300 88 "40 88 150"
chart mu 1.0:3.0 2 "1.5 2 2.5"
chart Jy 0.03:0.10 0.06 "0.04 0.06 0.08"
chart mass 1.0:4.0 2 "1.5 2 3"
echo "cylstab: wrote $out/{delta,mu,Jy,mass}.png, _table.txt, _regions.csv and the curves"
