#!/bin/sh
# The CLI tests under valgrind's memcheck: sh tests/valgrind.sh BUILD TOOL.
# Every tests/test_cli*.c binary runs with the tool under test replaced by
# "valgrind ... TOOL" (CYLSTAB_BIN is a shell command in the CLI tests);
# any memcheck error (invalid access, uninitialised value, overlap, a
# definite leak) makes the tool exit 99, which fails the test that ran it.
# The tests' output is in BUILD/tests/*.vg-log, memcheck's in one log per
# run of the tool, BUILD/tests/valgrind/PID.log; the closing line counts
# the runs and those with errors. VALGRIND_TESTS="BUILD/tests/test_cli_x
# ..." runs only those test binaries.
#
# The log is opened by a wrapper on descriptor 9 (--log-fd=9), not by
# valgrind's --log-file: a test that runs the tool with standard output
# closed (`TOOL --version >&-`) left descriptor 1 free, valgrind opened its
# log there, and the tool's output went into the log with exit 0 (the test
# wants "writing failed", exit 1). The shell's `exec 9>>LOG` leaves 1
# closed; the wrapper then execs valgrind, so the run keeps the wrapper's
# PID (signals the tests send reach the tool) and the log its own file.
set -u
build=$1
tool=$2
vlog=$build/tests/valgrind
rm -rf "$vlog"
mkdir -p "$vlog"
{
  echo '#!/bin/sh'
  echo "exec 9>>\"$vlog/\$\$.log\""
  echo "exec valgrind -q --error-exitcode=99 --leak-check=full" \
    "--errors-for-leak-kinds=definite --show-leak-kinds=definite" \
    "--log-fd=9 \"$tool\" \"\$@\""
} >"$vlog/run.sh"
CYLSTAB_BIN="sh $vlog/run.sh"
export CYLSTAB_BIN
# under a 20-50x slowdown only what `make test` runs: the slow cases are
# the binaries of tests/slow/, which the loop below does not see
status=0
for t in ${VALGRIND_TESTS:-"$build"/tests/test_cli*}; do
  case $t in *.log | *.o | *.d | *.vg-log) continue ;; esac
  [ -x "$t" ] || continue
  if "$t" >"$t.vg-log" 2>&1; then
    echo "valgrind: ok   $t"
  else
    echo "valgrind: FAIL $t (log $t.vg-log)"
    status=1
  fi
done
# with -q a clean run leaves an empty log
errors=$(find "$vlog" -name '*.log' -size +0 | wc -l)
runs=$(find "$vlog" -name '*.log' | wc -l)
echo "valgrind: $runs runs of the tool, $errors with memcheck errors"
for f in $(find "$vlog" -name '*.log' -size +0 | head -n 5); do
  echo "== $f" >&2
  head -n 40 "$f" >&2
done
[ "$errors" = 0 ] || status=1
exit $status
