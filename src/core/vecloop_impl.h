/* The column update of a variational right-hand side, shared by the
 * shooter (variational.c) and the cycle curves' segment flows
 * (curve_flow.c): dz += J[:, j] zj, two components at a time in the vector
 * extension of GCC and Clang (the compiler does not vectorize this loop at
 * -O2). Each lane does the scalar operations in the same order, so the
 * results are bit for bit those of the scalar loop. */
#ifndef CYLSTAB_VECLOOP_IMPL_H
#define CYLSTAB_VECLOOP_IMPL_H

#include <stddef.h>
#include <string.h>

typedef double cylstab_v2 __attribute__((vector_size(2 * sizeof(double))));

/* dz += J[:, j] zj over the n rows of column j of J (jc, contiguous). */
static inline void cylstab_axpy_column(size_t n, const double *restrict jc,
                                       double zj, double *restrict dz) {
  const cylstab_v2 vz = {zj, zj};
  size_t i = 0;
  for (; i + 2 <= n; i += 2) {
    cylstab_v2 a, d;
    memcpy(&a, jc + i, sizeof a);
    memcpy(&d, dz + i, sizeof d);
    d += a * vz;
    memcpy(dz + i, &d, sizeof d);
  }
  for (; i < n; i++)
    dz[i] += jc[i] * zj;
}

#endif
