#!/bin/sh
# The layers: the core (src/core, include/cylstab/core) includes nothing of
# the cylinder, and the core's tests neither; the linker checks the code
# itself (tests/core link against libcylstab_core alone). Prints the
# offending lines and fails.
cd "$(dirname "$0")/.." || exit 2
bad=$(grep -n '#include *"cylstab/cylinder/\|#include *"\.\./cylinder/\|#include *"support\.h"' \
        src/core/*.[ch] include/cylstab/core/*.h tests/core/*.[ch] 2>/dev/null)
if [ -n "$bad" ]; then
  echo "layers: the core includes the cylinder:" >&2
  echo "$bad" >&2
  exit 1
fi
echo "layers: the core includes no cylinder header"
# MPI only in src/mpi (bin/cylstab-mpi): the library and bin/cylstab build
# without it
bad=$(grep -ln '#include *<mpi.h>' src/core/*.[ch] src/cylinder/*.[ch] \
        src/cli/*.[ch] include/cylstab/*/*.h 2>/dev/null)
if [ -n "$bad" ]; then
  echo "layers: MPI outside src/mpi:" >&2
  echo "$bad" >&2
  exit 1
fi
echo "layers: MPI only in src/mpi"
