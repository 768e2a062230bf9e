#!/bin/sh
# The installed tree, used as a user uses it: tests/example.sh STAGE PREFIX
# OUT, STAGE holding `make install DESTDIR=STAGE PREFIX=PREFIX`.
#  - the files install put there (listed into the log);
#  - `pkg-config --modversion cylstab` equals `cylstab --version`;
#  - examples/brusselator.c builds with `pkg-config --cflags --libs cylstab`
#    (examples/Makefile) against the staged headers and shared library,
#    runs with that library (ldd says so) and exits 0: its Hopf point and
#    l1 agree with the closed forms;
#  - `make uninstall` removes every file it installed.
set -u
# the makes below are not part of the calling make (no jobserver here)
unset MAKEFLAGS MFLAGS MAKELEVEL
stage=$1
prefix=$2
out=$3
case $out in /*) ;; *) out=$(pwd)/$out ;; esac
status=0
fail() { echo "example: $*"; status=1; }

echo "installed files (DESTDIR=$stage, PREFIX=$prefix):"
(cd "$stage" && find . \( -type f -o -type l \) ! -name .stamp | sort)
for f in bin/cylstab lib/libcylstab.a lib/libcylstab_core.a \
         lib/libcylstab.so lib/libcylstab_core.so lib/pkgconfig/cylstab.pc \
         lib/pkgconfig/cylstab_core.pc include/cylstab.h \
         include/cylstab/version.h share/man/man1/cylstab.1 \
         share/doc/cylstab/LICENSE; do
  [ -e "$stage$prefix/$f" ] || fail "not installed: $prefix/$f"
done

# pkg-config finds the staged .pc files and prefixes their paths with the
# stage (sysroot); the loader finds the staged library.
PKG_CONFIG_PATH=$stage$prefix/lib/pkgconfig
PKG_CONFIG_SYSROOT_DIR=$stage
LD_LIBRARY_PATH=$stage$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
export PKG_CONFIG_PATH PKG_CONFIG_SYSROOT_DIR LD_LIBRARY_PATH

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
else
  fail "examples/brusselator.c does not build against the installed tree"
fi

make --no-print-directory -s uninstall DESTDIR="$stage" PREFIX="$prefix" ||
  fail "make uninstall failed"
left=$(cd "$stage" && find . \( -type f -o -type l \) ! -name .stamp)
[ -z "$left" ] || fail "make uninstall left: $left"
rm -f "$stage/.stamp"
exit $status
