#!/bin/sh
# The CLI tests under valgrind's memcheck: sh tests/valgrind.sh BUILD TOOL.
# Every tests/test_cli*.c binary runs with the tool under test replaced by
# "valgrind ... TOOL" (CYLSTAB_BIN is a shell command in the CLI tests);
# any memcheck error (invalid access, uninitialised value, overlap, a
# definite leak) makes the tool exit 99, which fails the test that ran it.
# The logs are BUILD/tests/*.vg-log; the closing line counts the errors.
set -u
build=$1
tool=$2
vlog=$build/tests/valgrind
rm -rf "$vlog"
mkdir -p "$vlog"
CYLSTAB_BIN="valgrind -q --error-exitcode=99 --leak-check=full \
--errors-for-leak-kinds=definite --show-leak-kinds=definite \
--log-file=$vlog/%p.log $tool"
export CYLSTAB_BIN
# under a 20-50x slowdown only what `make test` runs: the slow cases are
# the binaries of tests/slow/, which the loop below does not see
status=0
for t in "$build"/tests/test_cli*; do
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
