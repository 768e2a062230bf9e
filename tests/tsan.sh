#!/bin/sh
# The threaded verbs under ThreadSanitizer: sh tests/tsan.sh TOOL, TOOL
# built with clang -fsanitize=thread (make tsan). OpenMP's own
# synchronisation is made visible to TSan by LLVM's Archer tool
# (libarcher.so, loaded by the OpenMP runtime through OMPT). Every command
# below must exit 0 with no ThreadSanitizer report. A verb that gains
# --threads gets a line here (the same short forms, a few seconds each).
set -u
tool=$1
tmp=$(mktemp -d /tmp/cylstab-tsan-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
archer=$(clang -print-file-name=libarcher.so 2>/dev/null)
[ -f "$archer" ] || archer=$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | head -n 1)
if [ ! -f "$archer" ]; then
  echo "tsan: libarcher.so not found (libomp-dev): OpenMP would give false reports" >&2
  exit 1
fi
export OMP_TOOL_LIBRARIES="$archer"
# the OpenMP runtime is not instrumented: Archer supplies its semantics
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 ignore_noninstrumented_modules=1"
# OpenBLAS threads of its own would be invisible to TSan
export OPENBLAS_NUM_THREADS=1
status=0
run() {
  name=$1
  shift
  if "$tool" "$@" >"$tmp/out" 2>"$tmp/err" && ! grep -q 'ThreadSanitizer' "$tmp/err"
  then
    echo "tsan: ok   $name"
  else
    echo "tsan: FAIL $name: $*" >&2
    head -n 60 "$tmp/err" >&2
    status=1
  fi
}
run "map, both sweeps, 2 threads" map --nu 2.2:2.7:0.1 --sweep both \
  --threads 2 --quiet --out "$tmp/m.csv"
run "map, cold starts, 3 threads" map --nu 0.9:1.4:0.1 --sweep cold \
  --threads 3 --quiet --out "$tmp/c.csv"
run "map --floquet, 2 threads" map --nu 2.2:2.5:0.1 --floquet --threads 2 \
  --quiet --out "$tmp/f.csv"
run "map --brute-force, 2 threads" map --nu 1:1.3:0.1 --brute-force 600 \
  --threads 2 --quiet --out "$tmp/b.csv"
run "map --par grid, 2 threads" map --nu 2.4:2.6:0.1 --par mu=1.9:2.1:0.1 \
  --threads 2 --quiet --out "$tmp/g.csv"
# fit evaluates its candidates on --threads threads
printf '[free]\nJy = 0.04:0.08\nmu = 0.5:4\n[observed]\nbeating = 2.36\nconstant-roll = 2.2\n' \
  >"$tmp/target.ini"
run "fit, 2 threads" fit --target "$tmp/target.ini" --max-evals 4 --quick \
  --seed 3 --threads 2 --quiet --out "$tmp/best.ini"
# the CSV is the same for any number of threads (the map's promise)
if "$tool" map --nu 2.2:2.7:0.1 --sweep both --threads 1 --quiet \
  --out "$tmp/m1.csv" 2>/dev/null && ! cmp -s "$tmp/m.csv" "$tmp/m1.csv"; then
  echo "tsan: FAIL map: --threads 2 and --threads 1 differ" >&2
  status=1
fi
exit $status
