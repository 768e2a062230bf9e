#!/bin/sh
# Runs every cmocka test binary and prints one closing line
# "N passed, N failed" over all of them. Exit status non-zero on any failure.
# The CLI tests find the tool through CYLSTAB_BIN (default bin/cylstab).
dir=$1
shift
: "${CYLSTAB_BIN:=bin/cylstab}"
export CYLSTAB_BIN
passed=0
failed=0
crashed=0
for t in "$@"; do
  log="$t.log"
  "$t" >"$log" 2>&1
  rc=$?
  cat "$log"
  p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
  f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
  passed=$((passed + ${p:-0}))
  failed=$((failed + ${f:-0}))
  if [ "$rc" != 0 ] && [ -z "$f" ]; then
    echo "$t: exited with status $rc before reporting" >&2
    crashed=$((crashed + 1))
  fi
done
failed=$((failed + crashed))
echo
echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
