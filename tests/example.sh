#!/bin/sh
# The installed tree, used as a user uses it: tests/example.sh STAGE PREFIX
# OUT, STAGE holding `make install DESTDIR=STAGE PREFIX=PREFIX`.
#  - `make all` in a fresh build folder (a fresh clone) builds every file
#    `make install` copies from it;
#  - the files install put there (listed into the log): the tool, libraries,
#    headers, .pc files, man pages, docs with every file their links name
#    (figures), share/cylstab/default.ini and the gnuplot scripts;
#  - with PKG_CONFIG_PATH alone (as README says), pkg-config finds the
#    staged .pc files and points into the stage;
#  - `pkg-config --modversion cylstab` equals `cylstab --version`;
#  - examples/brusselator.c builds with `pkg-config --cflags --libs cylstab`
#    (examples/Makefile) against the staged headers and shared library,
#    runs with that library (ldd says so) and exits 0: its Hopf point and
#    l1 agree with the closed forms;
#  - the Python package imports from the stage (PYTHONPATH) and computes
#    with the staged library;
#  - examples/*_plugin.c build into shared objects with `pkg-config
#    --cflags cylstab` alone, and the installed tool runs the Brusselator's
#    (--model): its Hopf point at B = 2;
#  - `make uninstall` removes every file it installed, and says nothing of
#    an error (no "Error ... (ignored)" for a folder left in place).
set -u
# the makes below are not part of the calling make (no jobserver here)
unset MAKEFLAGS MFLAGS MAKELEVEL
stage=$1
prefix=$2
out=$3
case $out in /*) ;; *) out=$(pwd)/$out ;; esac
status=0
fail() { echo "example: $*"; status=1; }

# What `make all` does in a fresh build folder (make -n: nothing is built)
# must make each file that install takes from the build folder.
fresh=$(mktemp -d)
dry=$(make --no-print-directory -n all BUILD="$fresh" BIN="$fresh/cylstab" 2>&1)
version=$("$stage$prefix/bin/cylstab" --version | sed -n '1s/^cylstab //p')
for f in cylstab libcylstab.a libcylstab_core.a libcylstab.so.$version \
         libcylstab_core.so.$version; do
  echo "$dry" | grep -q -- "$fresh/$f\( \|\$\)" ||
    fail "make all on a fresh clone does not build $f, which make install needs"
done
rmdir "$fresh"

echo "installed files (DESTDIR=$stage, PREFIX=$prefix):"
(cd "$stage" && find . \( -type f -o -type l \) ! -name .stamp | sort)
for f in bin/cylstab lib/libcylstab.a lib/libcylstab_core.a \
         lib/libcylstab.so lib/libcylstab_core.so lib/pkgconfig/cylstab.pc \
         lib/pkgconfig/cylstab_core.pc include/cylstab.h \
         include/cylstab/version.h share/man/man1/cylstab.1 \
         share/man/man1/cylstab-simulate.1 share/doc/cylstab/LICENSE \
         share/doc/cylstab/README.md share/doc/cylstab/docs/README.md \
         share/cylstab/default.ini; do
  [ -e "$stage$prefix/$f" ] || fail "not installed: $prefix/$f"
done
for f in include/cylstab/*.h include/cylstab/*/*.h docs/*.md plots/*.gp \
         plots/*.awk; do
  case $f in
    include/*) to=$f ;;
    docs/*) to=share/doc/cylstab/$f ;;
    plots/*) to=share/cylstab/$f ;;
  esac
  [ -e "$stage$prefix/$to" ] || fail "not installed: $prefix/$to (from $f)"
done
# every relative link of the installed docs (figures, other docs) is there
for md in "$stage$prefix"/share/doc/cylstab/*.md \
          "$stage$prefix"/share/doc/cylstab/docs/*.md; do
  for link in $(grep -o '](\([^)#:]*\))' "$md" | sed 's/^](\(.*\))$/\1/'); do
    [ -e "$(dirname "$md")/$link" ] ||
      fail "${md#"$stage"} links $link, which is not installed"
  done
done

# pkg-config finds the staged .pc files with PKG_CONFIG_PATH alone (the
# .pc files find their tree from where they lie), and points into the
# stage; the loader finds the staged library.
PKG_CONFIG_PATH=$stage$prefix/lib/pkgconfig
LD_LIBRARY_PATH=$stage$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
export PKG_CONFIG_PATH LD_LIBRARY_PATH
unset PKG_CONFIG_SYSROOT_DIR
for m in cylstab cylstab_core; do
  inc=$(pkg-config --variable=includedir $m)
  [ "$(cd "$inc" 2>/dev/null && pwd -P)" = "$(cd "$stage$prefix/include" && pwd -P)" ] ||
    fail "pkg-config's includedir of $m is '$inc', not the stage's $stage$prefix/include"
  lib=$(pkg-config --variable=libdir $m)
  [ "$(cd "$lib" 2>/dev/null && pwd -P)" = "$(cd "$stage$prefix/lib" && pwd -P)" ] ||
    fail "pkg-config's libdir of $m is '$lib', not the stage's $stage$prefix/lib"
done

pcv=$(pkg-config --modversion cylstab) || fail "pkg-config does not find cylstab"
pcc=$(pkg-config --modversion cylstab_core) || fail "pkg-config does not find cylstab_core"
tool=$("$stage$prefix/bin/cylstab" --version)
echo "pkg-config --modversion cylstab: $pcv, cylstab_core: $pcc; cylstab --version: $tool"
[ "cylstab $pcv" = "$tool" ] || fail "pkg-config says $pcv, the tool '$tool'"
[ "$pcc" = "$pcv" ] || fail "cylstab_core.pc says $pcc, cylstab.pc $pcv"
echo "pkg-config --cflags --libs cylstab: $(pkg-config --cflags --libs cylstab)"

# (SANITIZE: make asan's instrumentation, which a program linking the
# instrumented library needs too)
if make --no-print-directory -s -C examples OUT="$out" CC="${CC:-cc}" \
     CFLAGS="-O2 -g -Werror ${SANITIZE:-}" LDFLAGS="${SANITIZE:-}" \
     >"$out.build.log" 2>&1 ||
   { cat "$out.build.log"; false; }; then
  lib=$(ldd "$out/brusselator" | grep 'libcylstab\.so')
  echo "brusselator links $lib"
  case $lib in
    *"$stage$prefix/lib/libcylstab.so.1"*) ;;
    *) fail "the example does not run with the staged libcylstab.so" ;;
  esac
  "$out/brusselator" || fail "examples/brusselator exited with status $?"
  # the plugins, built with the headers alone, run by the installed tool:
  # the Brusselator's Hopf point at B = 1 + A^2 = 2
  if "$stage$prefix/bin/cylstab" continue --of equilibrium \
       --model "$out/brusselator_plugin.so" --par B --range 1:3 --par0 1 \
       --y0 1,1 --out "$out/brusselator_plugin.csv" >/dev/null; then
    awk -F, '$5 == "H1" { h = $1 } END { d = h - 2; if (d < 0) d = -d
      exit !(h != "" && d < 1e-8) }' "$out/brusselator_plugin.csv" ||
      fail "the Brusselator plugin's H1 is not at B = 2"
  else
    fail "cylstab continue --model brusselator_plugin.so failed"
  fi
  [ -f "$out/bautin_plugin.so" ] || fail "examples/bautin_plugin.so not built"
else
  fail "examples/brusselator.c does not build against the installed tree"
fi

# The Python package: imported from the stage with PYTHONPATH alone (no
# LD_LIBRARY_PATH: its _cylstab.so finds the staged libcylstab.so.1 by its
# rpath), the Hopf points of the defaults computed with it. Under make asan
# the interpreter needs the sanitizer's runtime first.
py=${CYLSTAB_PYTHON:-/usr/bin/python3}
pydir=$("$py" mk/pydir.py "$prefix")
case ${SANITIZE:-} in
  *address*) preload=$(${CC:-cc} -print-file-name=libasan.so) ;;
  *) preload= ;;
esac
got=$(env -u LD_LIBRARY_PATH PYTHONPATH="$stage$pydir" PYTHONDONTWRITEBYTECODE=1         ${preload:+LD_PRELOAD=$preload ASAN_OPTIONS=detect_leaks=0} "$py" -c '
import cylstab
print(cylstab.__file__)
print(" ".join("%.10f" % p["nu"] for p in cylstab.hopf((0.5, 3.5))))
print([l.split()[-1] for l in open("/proc/self/maps") if "libcylstab.so" in l][0])
' 2>&1) || fail "the staged Python package does not import: $got"
echo "python: $got" | tr '\n' ' '; echo
case $got in
  *"$stage$pydir/cylstab/__init__.py"*"1.4513396143 2.8760564458"*"$stage$prefix/lib/libcylstab.so"*) ;;
  *) fail "the staged Python package: $got" ;;
esac

un=$(make --no-print-directory uninstall DESTDIR="$stage" PREFIX="$prefix" 2>&1) ||
  fail "make uninstall failed: $un"
case $un in
  *rror*) fail "make uninstall reports an error: $un" ;;
esac
left=$(cd "$stage" && find . \( -type f -o -type l \) ! -name .stamp)
[ -z "$left" ] || fail "make uninstall left: $left"
rm -f "$stage/.stamp"
exit $status
