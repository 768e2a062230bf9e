#!/bin/sh
# Runs one test binary or check: tests/run_one.sh LOG COMMAND [ARGS...].
# Its standard output and error go to LOG, followed by the line
# "run_one: exit status N, S s"; the script itself always succeeds, so that
# `make -k`-less parallel runs still run every test (tests/summary.sh reads
# the logs and fails the suite). CYLSTAB_BIN is passed on as set by make.
log=$1
shift
# Tests run side by side (make -j2): each single-threaded unless it asks for
# threads itself (map --threads N, a test setting these), and waiting
# threads sleep instead of spinning, so that OpenBLAS' and OpenMP's pools of
# two binaries do not spin against each other on two cores.
: "${OPENBLAS_NUM_THREADS:=1}" "${OMP_NUM_THREADS:=1}" "${OMP_WAIT_POLICY:=PASSIVE}"
export OPENBLAS_NUM_THREADS OMP_NUM_THREADS OMP_WAIT_POLICY
mkdir -p "$(dirname "$log")"
start=$(date +%s.%N)
"$@" >"$log.part" 2>&1
rc=$?
end=$(date +%s.%N)
printf 'run_one: exit status %d, %.2f s\n' "$rc" \
  "$(echo "$end - $start" | awk '{print $1 - $3}')" >>"$log.part"
mv "$log.part" "$log"
exit 0
