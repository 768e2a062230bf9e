#!/bin/sh
# The regime charts over (nu, KEY) for KEY = Jy, mu, delta and mass at the
# defaults (params.ini): `cylstab map --par KEY=A:B:STEP --sweep both` over
# nu 1.0-3.5 step 0.01, each drawn by plots/regime_chart.gp with a line at
# the default value of KEY. Run from the top of the tree:
#   sh analyses/regime_chart/run.sh
# Writes results/regime_chart/{Jy,mu,delta,mass}.csv and .png,
# results/regime_chart/KEY_table.txt (per row: the main beating band of each
# sweep and its speeds, the roll onset, where yaw-only returns, the speeds
# where the sweeps disagree: table.awk) and results/regime_chart/bands.txt
# (for each chart the rows' one-line summaries of the tool). Interrupted, it
# continues where it stopped (--resume: the rows done are in the journals).
# THREADS (default 2) threads; MPI="mpirun -n K" runs the grids on
# bin/cylstab-mpi instead (make mpi).
# CURVES_DIR (default results/stability_chart, where
# analyses/stability_chart/run.sh writes them): the curves of `cylstab curve`
# named KEY_hopf_*.csv, KEY_ns_*.csv, KEY_lpc_*.csv, KEY_pd_*.csv, drawn on
# the chart of their KEY (one legend entry per kind); a KEY without any is drawn
# without curves, and said.
set -eu
make -s bin/cylstab
out=results/regime_chart
mkdir -p "$out"
P=analyses/regime_chart/params.ini
NU=1.0:3.5:0.01
THREADS=${THREADS:-2}
: > "$out/bands.txt"
chart() { # KEY RANGE DEFAULT UNIT
  key=$1 range=$2 default=$3 unit=$4
  if [ -n "${MPI:-}" ]; then
    make -s mpi
    # shellcheck disable=SC2086
    $MPI bin/cylstab-mpi map --params "$P" --nu $NU --par "$key=$range" \
      --sweep both --threads "$THREADS" --resume --quiet \
      --out "$out/$key.csv" 2>"$out/$key.err"
  else
    bin/cylstab map --params "$P" --nu $NU --par "$key=$range" --sweep both \
      --threads "$THREADS" --resume --quiet --out "$out/$key.csv" \
      2>"$out/$key.err"
  fi
  { echo "== $key ($range$unit; default $default)"; grep "^$key=" "$out/$key.err"; } \
    >>"$out/bands.txt"
  curves="" titles=""
  cdir=${CURVES_DIR:-results/stability_chart}
  for c in "$cdir/${key}"_hopf_*.csv "$cdir/${key}"_ns_*.csv \
           "$cdir/${key}"_lpc_*.csv "$cdir/${key}"_pd_*.csv; do
    [ -f "$c" ] || continue
    curves="$curves $c"
    # one legend entry per kind of curve (the file's name says which)
    case $(basename "$c") in
      *_hopf_*) t="cylstab curve hopf" ;;
      *_ns_*) t="cylstab curve ns" ;;
      *_lpc_*) t="cylstab curve lpc (fold of cycles)" ;;
      *) t="cylstab curve pd (flip)" ;;
    esac
    titles="$titles \"$t\""
  done
  [ -n "$curves" ] || echo "cylstab: no curves of $key in $cdir (sh analyses/stability_chart/run.sh computes them): $key.png drawn without" >&2
  gnuplot -e "datafile='$out/$key.csv'; outfile='$out/$key.png'; curves='${curves# }'; curve_titles='${titles# }'; mark_y=$default; mark_label='default $key = $default'" \
    plots/regime_chart.gp
  awk -f analyses/regime_chart/table.awk "$out/$key.csv" >"$out/${key}_table.txt"
}
chart Jy 0.03:0.10:0.001 0.06 " kg m^2"
chart mu 1.0:3.0:0.02 2 ""
chart delta 10:300:4 88 " 1/rad^2"
chart mass 1.0:4.0:0.04 2 " kg"
echo "cylstab: wrote $out/{Jy,mu,delta,mass}.csv, .png, _table.txt and bands.txt"
