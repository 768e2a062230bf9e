#!/bin/sh
# Writes the man pages of the tool into a folder: mk/man.sh BIN OUTDIR.
# cylstab(1) from `cylstab --help`, and cylstab-VERB(1) from `cylstab VERB
# --help` for every verb that `cylstab --help` lists (the lines under
# "verbs:"), so that a verb added to the tool gets its page without a change
# here. help2man (Debian package help2man) runs each through a small
# wrapper that answers --version (help2man needs it; "cylstab-VERB X.Y.Z"
# names the page) and hands help2man the usage lines in the form it
# recognizes for the SYNOPSIS ("Usage:", an alternative as "or:", a wrapped
# line joined to the one before); everything else is the tool's own text.
set -eu
bin=$1
out=$2
case $bin in /*) ;; *) bin=$(pwd)/$bin ;; esac
rm -rf "$out"
mkdir -p "$out/wrap"
version=$("$bin" --version | sed -n '1s/^cylstab //p')
verbs=$("$bin" --help | sed -n '/^verbs:/,$ s/^  \([a-z][a-z0-9_-]*\)  *.*/\1/p')
[ -n "$verbs" ] || { echo "man.sh: no verbs in '$bin --help'" >&2; exit 1; }

cat >"$out/wrap/usage.awk" <<'AWK'
# "usage: A\n       B ..." -> "Usage: A B" (B continues A) or "or: B" (B is
# another command line: it starts with cylstab); the rest unchanged.
NR == 1 && /^usage:/ { u = "Usage:" substr($0, 7); inu = 1; next }
inu && /^ +cylstab / { print u; sub(/^ +/, ""); u = "  or: " $0; next }
inu && /^ +[^ ]/ { sub(/^ +/, " "); u = u $0; next }
inu { print u; inu = 0 }
{ print }
END { if (inu) print u }
AWK
# wrap NAME ARGS...: a script $out/wrap/NAME running "$bin ARGS". A verb
# whose help points to the help of a format of its own (`cylstab VERB
# --format F --help`: simulate's gy521 record) gets that text too, after
# its own, so that the page lists every option of the verb.
wrap() {
  name=$1
  shift
  sub=""
  if [ $# -gt 0 ]; then
    sub=$("$bin" "$@" --help | grep -o "cylstab $1 --format [a-z0-9_-]* --help" |
          sed 's/.* --format \([^ ]*\) --help/\1/' | sort -u)
  fi
  {
    echo '#!/bin/sh'
    echo 'case "${1:-}" in'
    echo "--version) echo \"$name $version\" ;;"
    echo "--help) \"$bin\" $* --help | awk -f \"$out/wrap/usage.awk\""
    for f in $sub; do
      printf '%s\n' "  echo; echo 'With --format $f:'; echo" \
        "  \"$bin\" $* --format $f --help | sed '1,/^\$/s/^usage: */  /; 1,/^\$/s/^  */  /'"
    done
    echo '  ;;'
    echo "*) exec \"$bin\" $* \"\$@\" ;;"
    echo 'esac'
  } >"$out/wrap/$name"
  chmod +x "$out/wrap/$name"
}

see="\\%cylstab(1)"
for v in $verbs; do see="$see, \\%cylstab\\-$v(1)"; done
# The section every page ends with: the other pages and the docs.
cat >"$out/wrap/common.h2m" <<H2M
[see also]
$see.
.PP
The model, the regimes and the library are described in docs/model.md,
docs/regimes.md and docs/library.md of the source tree, installed under
share/doc/cylstab/docs; every parameter with its default is in
share/cylstab/default.ini (analyses/default.ini of the source tree), the
gnuplot scripts in share/cylstab/plots.
H2M
page() { # page NAME SUMMARY
  help2man --no-info --section=1 --source="cylstab $version" --name="$2" \
    --include="$out/wrap/common.h2m" --output="$out/$1.1" "$out/wrap/$1"
}
wrap cylstab
page cylstab "bifurcation and stability analysis of a suspended cylinder with stabilizer"
for v in $verbs; do
  wrap "cylstab-$v" "$v"
  page "cylstab-$v" "$("$bin" --help | sed -n "/^verbs:/,\$ s/^  $v  *//p")"
done
# Left-adjusted text: the CSV column lists of the help texts are single
# words too long to justify (groff -wbreak: "cannot adjust line").
for p in "$out"/*.1; do
  sed -i '/^\.TH /a .ad l' "$p"
done
rm -rf "$out/wrap"
