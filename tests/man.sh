#!/bin/sh
# The man pages (make man): every page renders with groff without a
# warning, every verb that `cylstab --help` lists has its page, and the
# page names every long option of the verb's help and of the help of a
# format its help points to (`cylstab simulate --format gy521 --help`).
# tests/man.sh MANDIR; the tool is $CYLSTAB_BIN (default bin/cylstab).
dir=$1
bin=${CYLSTAB_BIN:-bin/cylstab}
status=0
n=0
for page in "$dir"/*.1; do
  [ -f "$page" ] || continue
  warn=$(groff -man -Tutf8 -ww -z "$page" 2>&1)
  if [ -n "$warn" ]; then
    echo "man: $page renders with warnings:"
    echo "$warn"
    status=1
  fi
  n=$((n + 1))
done
[ -f "$dir/cylstab.1" ] || { echo "man: no $dir/cylstab.1"; status=1; }
verbs=$("$bin" --help | sed -n '/^verbs:/,$ s/^  \([a-z][a-z0-9_-]*\)  *.*/\1/p')
[ -n "$verbs" ] || { echo "man: no verbs in '$bin --help'"; status=1; }
for v in $verbs; do
  if [ ! -f "$dir/cylstab-$v.1" ]; then
    echo "man: verb $v has no page $dir/cylstab-$v.1"
    status=1
  elif ! groff -man -Tascii -P-bcu "$dir/cylstab-$v.1" 2>/dev/null | grep -q -- "--help"; then
    echo "man: $dir/cylstab-$v.1 does not show the verb's options"
    status=1
  else
    # rendered without hyphenation or line breaks, so that an option is
    # one word
    text=$(groff -man -Tascii -P-bcu -rHY=0 -rLL=2000n "$dir/cylstab-$v.1" 2>/dev/null)
    subs=$("$bin" "$v" --help | grep -o "cylstab $v --format [a-z0-9_-]* --help" |
           sed 's/.* --format \([^ ]*\) --help/\1/' | sort -u)
    opts=$({ "$bin" "$v" --help
             for f in $subs; do "$bin" "$v" --format "$f" --help; done; } |
           grep -o -- '--[a-z][a-z0-9-]*' | sort -u)
    for o in $opts; do
      echo "$text" | grep -q -- "$o\([^a-z0-9-]\|\$\)" ||
        { echo "man: $dir/cylstab-$v.1 does not name $o"; status=1; }
    done
  fi
done
echo "man: $n pages, verbs: $(echo $verbs)"
exit $status
