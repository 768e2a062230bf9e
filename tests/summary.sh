#!/bin/sh
# Reads the logs tests/run_one.sh wrote and prints one line per log, then
# the whole log of every one that failed, then the closing line
# "N passed, N failed" (", N skipped" when cases were skipped) over all of
# them. A cmocka log counts its cases, and so does a pytest log (its
# closing line); any other check counts as one test, passed when it exited
# 0. A binary that exited non-zero without reporting
# a failure (a crash, a sanitizer) counts as one failure more. Exit status
# non-zero on any failure.
passed=0
failed=0
skipped=0
bad=""
for log in "$@"; do
  name=${log%.log}
  if [ ! -f "$log" ]; then
    echo "FAIL $name: no log" >&2
    failed=$((failed + 1))
    continue
  fi
  rc=$(sed -n 's/^run_one: exit status \([0-9]*\),.*/\1/p' "$log" | tail -n 1)
  secs=$(sed -n 's/^run_one: exit status [0-9]*, \([0-9.]*\) s.*/\1/p' "$log" | tail -n 1)
  cpu=$(sed -n 's/^run_one: .*, cpu \([0-9.]*\) s$/\1/p' "$log" | tail -n 1)
  cpu_total=$(echo "${cpu_total:-0} ${cpu:-0}" | awk '{print $1 + $2}')
  p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
  f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
  s=$(sed -n 's/^\[  SKIPPED \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
  if [ -z "$p$f$s" ]; then
    # pytest's closing line: "N failed, N passed, N skipped, N errors in S s"
    # (each part when not 0), errors (a test that could not run) counted
    # as failures
    line=$(grep -E '^=* *[0-9]+ (passed|failed|skipped|errors?|deselected)' \
             "$log" | grep -E ' in [0-9.]+s' | tail -n 1)
    if [ -n "$line" ]; then
      count() { echo " $line" | sed -n "s/.*[^0-9]\([0-9][0-9]*\) $1.*/\1/p"; }
      p=$(count passed)
      p=${p:-0}
      s=$(count skipped)
      f=$(( $(count failed | grep . || echo 0) + $(count error | grep . || echo 0) ))
      # none failed: empty, so that a non-zero exit still counts as one
      [ "$f" = 0 ] && f=""
    fi
  fi
  if [ -z "$p$f$s" ]; then
    # a check, not a cmocka binary
    if [ "${rc:-1}" = 0 ]; then p=1; else f=1; fi
  fi
  extra=0
  if [ "${rc:-1}" != 0 ] && [ -z "$f" ]; then
    extra=1
  fi
  passed=$((passed + ${p:-0}))
  failed=$((failed + ${f:-0} + extra))
  skipped=$((skipped + ${s:-0}))
  if [ "${rc:-1}" = 0 ] && [ "${f:-0}" = 0 ]; then
    printf 'ok   %-40s %3s passed%-12s %6s s (cpu %s s)\n' "$name" "${p:-0}" \
      "$([ -n "$s" ] && echo ", $s skipped")" "$secs" "${cpu:-?}"
  else
    printf 'FAIL %-40s exit status %s  %6s s\n' "$name" "${rc:-?}" "$secs"
    bad="$bad $log"
  fi
done
echo "cpu time of the tests: ${cpu_total:-0} s (user + system)"
for log in $bad; do
  echo
  echo "==== $log"
  cat "$log"
done
echo
if [ "$skipped" -gt 0 ]; then
  echo "$passed passed, $failed failed, $skipped skipped"
else
  echo "$passed passed, $failed failed"
fi
[ "$failed" = 0 ]
