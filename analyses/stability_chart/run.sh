#!/bin/sh
# The stability charts over (nu, KEY) for KEY = delta, mu, Jy and mass at
# the defaults, each curve by `cylstab curve`:
# - the Hopf curves of the trivial equilibrium through its two Hopf points
#   (nu = 1.451 yaw, 2.876 roll);
# - the torus (Neimark-Sacker) curves through the three NS points of the
#   default branch (nu = 2.548, 2.636, 2.767) and through the NS point of
#   the yaw-only cycle's branch (from the orbit at nu = 3.0: nu = 2.773);
# - the fold (LPC) curves through the cycle folds that branches at other
#   values of KEY have (the default branch has none, nor any PD point:
#   README), each started on the branch at KEY = Q (--set KEY=Q);
# then the regions between the curves named by `cylstab regime` at probe
# points (midway between consecutive crossings of the curves with lines
# KEY = const: table.awk) beside the regime `cylstab map --sweep both`
# finds at the same speed, and the torus window along lines KEY = const
# (window.py: the window of the branch `continue` computes at each KEY =
# q, the crossings of the NS and LPC curves beside it, and the map's
# beating speeds). Run from the top of the tree:
#   sh analyses/stability_chart/run.sh
# Writes results/stability_chart/: KEY_{hopf,ns,lpc}_*.csv (the curves;
# also what analyses/regime_chart/run.sh draws with CURVES_DIR), .err
# (their notes: the start, how each direction ended), KEY_map_Q.csv and
# KEY_branch_Q.csv (the map and the branch at KEY = Q), KEY_regions.csv, KEY_table.txt, KEY_window.csv and
# KEY_window.md, KEY_points.txt (the codimension-two points and the ends
# of every curve), KEY.png, KEY_zoom.png, times.txt (CPU seconds of every curve).
set -eu
make -s bin/cylstab
A=analyses/stability_chart
out=results/stability_chart
mkdir -p "$out"
: >"$out/times.txt"
B=bin/cylstab
curve() { # NAME ARGS...: one curve into $out/NAME.csv, its CPU time noted
  name=$1
  shift
  rc=0
  /usr/bin/env time -f "%U %S" -o "$out/$name.time" "$B" curve "$@" \
    --out "$out/$name.csv" 2>"$out/$name.err" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "cylstab: $name: exit $rc: $(grep -v note: "$out/$name.err" | tail -n 1)" >&2
  fi
  # (time's last line: a failure adds "Command exited with ..." before it)
  cpu=$(tail -n 1 "$out/$name.time" | awk '{print $1 + $2}')
  rows=0
  [ -f "$out/$name.csv" ] && rows=$(($(wc -l <"$out/$name.csv") - 1))
  echo "$name: $cpu s CPU, $rows points, exit $rc" >>"$out/times.txt"
  rm -f "$out/$name.time"
}
# map KEY Q NURANGE: the regime along nu at KEY = Q (once per Q)
map() {
  f="$out/$1_map_$2.csv"
  [ -f "$f" ] || "$B" map --nu "$3:0.01" --sweep both --set "$1=$2" --quiet \
    --out "$f" 2>/dev/null || echo "cylstab: map $1 = $2 failed" >&2
}
# chart KEY RANGE NURANGE DEFAULT "PROBES" "WINDOW LINES" XRANGE "EXTRA" ZOOM
#   EXTRA: TYPE:NU0:Q[:BNU0] ... cycle curves started on the branch at
#   KEY = Q (the default branch from nu = 1, or the one through the orbit
#   a simulation at nu = BNU0 settles on)
#   ZOOM: X0:X1:Y0:Y1, the box of KEY_zoom.png (the curves near the window)
chart() {
  key=$1 range=$2 nur=$3 default=$4 probes=$5 lines=$6 xr=$7 extra=$8 zoom=$9
  rm -f "$out/${key}"_hopf_*.csv "$out/${key}"_ns_*.csv "$out/${key}"_lpc_*.csv \
    "$out/${key}"_pd_*.csv "$out/${key}"_map_*.csv "$out/${key}"_branch_*.csv
  c="--par $key --range $range --nu-range $nur"
  # shellcheck disable=SC2086
  curve "${key}_hopf_yaw" hopf --nu0 1.45 $c
  # shellcheck disable=SC2086
  curve "${key}_hopf_roll" hopf --nu0 2.876 $c
  for nu0 in 2.548 2.636 2.767; do
    # shellcheck disable=SC2086
    curve "${key}_ns_$nu0" ns --nu0 "$nu0" $c
  done
  # the torus curve of the yaw-only cycle (the branch through the orbit at
  # nu = 3.0, which ends on the yaw Hopf point 1.451): its NS point 2.773
  # bounds the yaw-only regime from below
  # shellcheck disable=SC2086
  curve "${key}_ns_yaw_2.773" ns --from sim --branch-nu0 3.0 --nu0 2.773 $c
  for e in $extra; do
    t=${e%%:*} r=${e#*:}
    nu0=${r%%:*} r=${r#*:}
    q=${r%%:*} bnu=
    [ "$q" = "$r" ] || bnu=${r#*:}
    if [ -n "$bnu" ]; then
      # shellcheck disable=SC2086
      curve "${key}_${t}_${nu0}_at_${q}_from_$bnu" "$t" --nu0 "$nu0" \
        --set "$key=$q" --from sim --branch-nu0 "$bnu" $c
    else
      # shellcheck disable=SC2086
      curve "${key}_${t}_${nu0}_at_$q" "$t" --nu0 "$nu0" --set "$key=$q" $c
    fi
  done
  files=$(ls "$out/${key}"_hopf_*.csv "$out/${key}"_ns_*.csv \
    "$out/${key}"_lpc_*.csv "$out/${key}"_pd_*.csv 2>/dev/null || true)
  # the codimension-two points and the ends of every curve
  for f in $files; do
    echo "$(basename "$f" .csv): $(awk -F, 'NR > 1 && $NF != "" {printf "%s (%.6g, %.6g) ", $NF, $1, $2}' "$f")"
    grep 'ended\|curve: direction' "${f%.csv}.err" |
      sed 's/^cylstab: curve: note: /    /; s/^cylstab: curve: /    /'
  done >"$out/${key}_points.txt"
  # the crossings of every curve with KEY = q, and the probes between them
  # shellcheck disable=SC2086
  awk -v probes="$probes" -f "$A/table.awk" $files >"$out/${key}_table.txt"
  echo "nu,$key,name,map_up,map_down" >"$out/${key}_regions.csv"
  grep '^probe ' "$out/${key}_table.txt" | while read -r _ q nu; do
    name=$("$B" regime --nu "$nu" --set "$key=$q" --json 2>/dev/null |
      sed -n 's/^[[:space:]]*"regime":[[:space:]]*"\([^"]*\)".*/\1/p')
    map "$key" "$q" "$nur"
    # the map's regime at the grid speed nearest the probe, each sweep
    m=$(awk -F, -v nu="$nu" 'NR > 1 {d = $1 - nu; d = d < 0 ? -d : d
          if (!($3 in best) || d < best[$3]) {best[$3] = d; r[$3] = $4}}
        END {print r["up"] "," r["down"]}' "$out/${key}_map_$q.csv" 2>/dev/null || echo ",")
    echo "$nu,$q,${name:-?},$m" >>"$out/${key}_regions.csv"
  done
  for q in $lines; do
    map "$key" "$q" "$nur"
    "$B" continue --from sim --nu0 1 --nu "$nur" --set "$key=$q" \
      --out "$out/${key}_branch_$q.csv" >/dev/null 2>"$out/${key}_branch_$q.err" ||
      echo "cylstab: the branch at $key = $q: $(tail -n 1 "$out/${key}_branch_$q.err")" >&2
  done
  python3 "$A/window.py" "$key" "$lines" "$out" >"$out/${key}_window.md"
  # the files on one line, for gnuplot's word()
  # shellcheck disable=SC2086,SC2116
  flat=$(echo $files)
  gnuplot -e "curves='$flat'; regions='$out/${key}_regions.csv'; outfile='$out/$key.png'; mark_y=$default; mark_label='default $key = $default'; xrange_lo=${xr%%:*}; xrange_hi=${xr#*:}" \
    plots/stability_chart.gp
  z=$zoom
  x0=${z%%:*} z=${z#*:}
  x1=${z%%:*} z=${z#*:}
  y0=${z%%:*} y1=${z#*:}
  gnuplot -e "curves='$flat'; regions='$out/${key}_regions.csv'; outfile='$out/${key}_zoom.png'; mark_y=$default; mark_label='default $key = $default'; xrange_lo=$x0; xrange_hi=$x1; yrange_lo=$y0; yrange_hi=$y1; title='cylstab stability chart over (nu, $key), near the torus window'" \
    plots/stability_chart.gp
}
chart delta 10:300 0.5:3.5 88 "20 40 60 88 150" "20 40 60 75 80 88 95 100" \
  0.5:3.2 "lpc:2.6646:60 lpc:2.6895:60 lpc:0.578:20 ns:2.534:20:3.0" \
  2.2:3.0:10:120
chart mu 0.5:3.0 0.5:3.5 2 "0.8 1.5 2 2.5" "0.8 1 1.345 1.5 2 2.3 2.5 2.55" \
  1.2:3.2 "lpc:2.6407:1 lpc:2.6545:1 ns:2.76:2.9 ns:2.70:2.9:3.0" \
  2.5:2.95:0.5:3
chart Jy 0.03:0.12 0.5:4 0.06 "0.04 0.06 0.08 0.1" \
  "0.038 0.04 0.05 0.06 0.07 0.08 0.09 0.1" 1.0:3.8 \
  "lpc:3.4232:0.1 lpc:3.4292:0.1" 1.9:3.6:0.03:0.12
chart mass 0.5:6 0.5:3.5 2 "1 2 4" "0.91 1 1.5 2 3 4 6" 1.2:3.2 "" \
  2.5:2.95:0.5:6
echo "cylstab: wrote $out/{delta,mu,Jy,mass}.png, _window.md, _regions.csv, _points.txt and the curves"
