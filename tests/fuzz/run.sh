#!/bin/sh
# Runs the fuzz harnesses: sh tests/fuzz/run.sh BUILD SECONDS NAME...
# For each NAME: first every input of the committed corpus
# tests/fuzz/corpus/NAME once (the regression test: a crash found earlier
# and added there must stay fixed), then, when SECONDS > 0, libFuzzer for
# SECONDS from that corpus, new inputs into BUILD/corpus/NAME (not the
# tree), a crash into BUILD/crash-NAME-*. One line per harness: runs,
# corpus size, result. Exit status non-zero when any harness crashed.
set -u
build=$1
secs=$2
shift 2
status=0
for name in "$@"; do
  bin=$build/fuzz_$name
  seeds=tests/fuzz/corpus/$name
  work=$build/corpus/$name
  log=$build/fuzz_$name.log
  mkdir -p "$work"
  if [ ! -d "$seeds" ] || [ -z "$(ls -A "$seeds" 2>/dev/null)" ]; then
    echo "fuzz $name: no seed corpus in $seeds" >&2
    status=1
    continue
  fi
  # leaks are failures too (detect_leaks); a slow input (10 s) is a hang
  opts="-timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1"
  if ! "$bin" $opts -runs=0 "$seeds" >"$log" 2>&1; then
    echo "fuzz $name: the committed corpus crashes (log: $log)" >&2
    tail -n 30 "$log" >&2
    status=1
    continue
  fi
  if [ "$secs" -gt 0 ]; then
    if "$bin" $opts -max_total_time="$secs" \
      -artifact_prefix="$build/crash-$name-" "$work" "$seeds" >"$log" 2>&1
    then
      res="no crash"
    else
      res="CRASH (input: $(ls "$build"/crash-"$name"-* 2>/dev/null | head -n 1); log: $log)"
      status=1
      tail -n 40 "$log" >&2
    fi
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    echo "fuzz $name: ${runs:-?} runs in $secs s, corpus $(ls "$work" | wc -l) + $(ls "$seeds" | wc -l) seeds: $res"
  else
    echo "fuzz $name: $(ls "$seeds" | wc -l) corpus inputs, no crash"
  fi
done
exit $status
