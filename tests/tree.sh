#!/bin/sh
# The tree a user clones is whole: tests/tree.sh [CC].
#  - nothing points outside it: no path to ../shared or to a MODEL.md (the
#    model is docs/model.md), no tracker's issue numbers;
#  - include/cylstab.h includes every public header, and it and every
#    public header compile alone (-std=c11 -Wall -Wextra -Wpedantic -Werror);
#  - the version is one: `cylstab --version` prints the version.h number.
cd "$(dirname "$0")/.." || exit 2
cc=${1:-cc}
bin=${CYLSTAB_BIN:-bin/cylstab}
status=0
fail() { echo "tree: $*"; status=1; }

# Files a user reads or builds: everything tracked and everything new
# (git ls-files works in a clone; outside git, find).
if git rev-parse --git-dir >/dev/null 2>&1; then
  files=$(git ls-files --cached --others --exclude-standard -- README.md LICENSE \
            Makefile docs src include tests analyses plots examples mk .ci python |
          while read -r f; do [ -f "$f" ] && echo "$f"; done)
else
  files=$(find README.md LICENSE Makefile docs src include tests analyses plots python \
            examples mk .ci -type f 2>/dev/null)
fi
# (this file names the patterns it looks for, so it is left out)
files=$(echo "$files" | grep -v '^tests/tree\.sh$')
# shellcheck disable=SC2086
hits=$(grep -n -I -E '\.\./shared|MODEL\.md|/work/' $files 2>/dev/null)
[ -z "$hits" ] || fail "points outside the tree (the model is docs/model.md):
$hits"
# shellcheck disable=SC2086
hits=$(grep -n -I -E '[Ii]ssues? #?[0-9]+' $files 2>/dev/null)
[ -z "$hits" ] || fail "issue numbers of a tracker the user cannot see:
$hits"

# The umbrella header.
for h in include/cylstab/*.h include/cylstab/*/*.h; do
  rel=${h#include/}
  grep -q "^#include \"$rel\"" include/cylstab.h ||
    fail "include/cylstab.h does not include $rel"
done
tmp=$(mktemp -d "${TMPDIR:-/tmp}/cylstab-tree-XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT
for h in include/cylstab.h include/cylstab/*.h include/cylstab/*/*.h; do
  rel=${h#include/}
  printf '#include <%s>\n#include <%s>\nint cylstab_tree_check(void);\nint cylstab_tree_check(void) { return 0; }\n' \
    "$rel" "$rel" >"$tmp/t.c"
  "$cc" -std=c11 -Wall -Wextra -Wpedantic -Werror -Iinclude -c "$tmp/t.c" \
    -o "$tmp/t.o" 2>"$tmp/err" || fail "$rel does not compile alone (or twice):
$(cat "$tmp/err")"
done

# The version.
v=$(sed -n 's/^#define CYLSTAB_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\).*/\2/p' \
      include/cylstab/version.h | paste -sd.)
got=$("$bin" --version)
[ "$got" = "cylstab $v" ] || fail "'$bin --version' says '$got', version.h $v"

[ $status = 0 ] && echo "tree: no pointer outside the tree, no issue number;" \
  "cylstab.h includes every public header; each compiles alone; version $v"
exit $status
