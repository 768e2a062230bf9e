#!/bin/sh
# Installs the Debian packages cylstab needs when they are missing; does
# nothing when they are all there. Not root: prints the apt-get line and
# fails, so that the user can run it.
#   sh mk/deps.sh      what make, make test, make install and make map need:
#                      the libraries (NLopt for fit), cmocka, gnuplot, help2man (man pages
#                      from the --help texts), groff (the man-page test),
#                      pkg-config (the example built against the install),
#                      python3 (the tests' strict CSV and JSON reader),
#                      python3-numpy (the Python package), python3-pytest
#                      (its tests), python3-matplotlib (its example)
#   sh mk/deps.sh ci   also clang (CI builds with gcc and clang)
#   sh mk/deps.sh mpi  Open MPI alone, for `make mpi` (bin/cylstab-mpi): the
#                      library and bin/cylstab do not need it
#   sh mk/deps.sh fuzz      clang and its runtime libraries (libFuzzer, ASan,
#                           UBSan), for `make fuzz`
#   sh mk/deps.sh tsan      clang, its runtime (TSan) and LLVM's OpenMP with
#                           its Archer tool, for `make tsan`
#   sh mk/deps.sh valgrind  valgrind, for `make valgrind`
set -u
PKGS="libsundials-dev liblapacke-dev libopenblas-dev libinih-dev libnlopt-dev libcmocka-dev libcjson-dev libfftw3-dev gnuplot-nox help2man groff-base pkgconf python3 python3-numpy python3-pytest python3-matplotlib"
[ "${1:-}" = ci ] && PKGS="$PKGS clang libclang-rt-dev libomp-dev valgrind"
[ "${1:-}" = fuzz ] && PKGS="clang libclang-rt-dev"
[ "${1:-}" = tsan ] && PKGS="clang libclang-rt-dev libomp-dev"
[ "${1:-}" = valgrind ] && PKGS="valgrind"
[ "${1:-}" = mpi ] && PKGS="libopenmpi-dev openmpi-bin"
missing=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing="$missing $p"
  fi
done
[ -z "$missing" ] && exit 0
line="apt-get install -y$missing"
if [ "$(id -u)" != 0 ]; then
  echo "cylstab: missing packages:$missing" >&2
  echo "cylstab: run as root:  apt-get update && $line" >&2
  exit 1
fi
echo "cylstab: installing:$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >&2 || exit 1
# shellcheck disable=SC2086
apt-get install -y -qq $missing >&2 || exit 1
