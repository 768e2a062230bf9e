#!/bin/sh
# Runs one test binary or check: tests/run_one.sh LOG COMMAND [ARGS...].
# Its standard output and error go to LOG, followed by the line
# "run_one: exit status N, S s, cpu C s"; the script itself always succeeds, so that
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
# CPU time of the children (user + system, from the shell's `times`): the
# figure that does not depend on what else the shared machine runs
# (written to a file first: `times` in a command substitution would report
# the subshell's children, none)
times >"$log.times"
cpu=$(awk 'NR == 2 { n = split($0, f, " "); c = 0
  for (i = 1; i <= n; i++) { split(f[i], ms, "m"); c += ms[1] * 60 + ms[2] }
  print c }' "$log.times")
rm -f "$log.times"
printf 'run_one: exit status %d, %.2f s, cpu %.2f s\n' "$rc" \
  "$(echo "$end - $start" | awk '{print $1 - $3}')" "$cpu" >>"$log.part"
mv "$log.part" "$log"
exit 0
