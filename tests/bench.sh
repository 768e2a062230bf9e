#!/bin/sh
# Runs every benchmark binary (tests/bench_*.c) in one go, so that the
# figures they print are measured side by side on the same machine state.
# Each prints its own rows; see the comments at the top of each bench file.
: "${CYLSTAB_BIN:=bin/cylstab}"
export CYLSTAB_BIN
status=0
echo "cylstab benchmarks on $(nproc) cores, $(date -u '+%Y-%m-%d %H:%M UTC')"
for b in "$@"; do
  "$b" || status=1
done
exit $status
