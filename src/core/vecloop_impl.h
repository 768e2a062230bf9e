/* The column update of a variational right-hand side, shared by the
 * shooter (variational.c) and the cycle curves' segment flows
 * (curve_flow.c): dz += J[:, j] zj, two components at a time in the vector
 * extension of GCC and Clang (the compiler does not vectorize this loop at
 * -O2). Each lane does the scalar operations in the same order, so the
 * results are bit for bit those of the scalar loop. */
#ifndef CYLSTAB_VECLOOP_IMPL_H
#define CYLSTAB_VECLOOP_IMPL_H

#include "cylstab/core/ode.h"

#include <math.h>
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

/* The right-hand side of the state and its n + 1 variational columns (the
 * n columns of the monodromy, then the derivative in p): f = rhs(y), and
 * for each column c, dz_c = J z_c, plus df/dp by central differences of
 * step fd_step * max(1, |p|) in the last. jx (n x n), f1 and f2 (n) are the
 * caller's scratch. One body for the shooter and the curves' segment flows,
 * whose variational systems are the same. Returns 0, or 1 when the model
 * fails (a non-finite component is caught by the integrator). */
static inline int cylstab_var_rhs_eval(cylstab_ode o, size_t n, double t,
                                       const double *y, double p, double *f,
                                       double *jx, double *f1, double *f2,
                                       double fd_step) {
  o.p = p;
  if (o.rhs(t, y, p, f, o.user) != 0)
    return 1;
  if (cylstab_ode_jacobian(&o, t, y, jx) != CYLSTAB_OK)
    return 1;
  double h = fd_step * fmax(1.0, fabs(p));
  if (o.rhs(t, y, p + h, f1, o.user) != 0 ||
      o.rhs(t, y, p - h, f2, o.user) != 0)
    return 1;
  for (size_t c = 0; c <= n; c++) {
    const double *z = y + n + c * n;
    double *dz = f + n + c * n;
    for (size_t i = 0; i < n; i++)
      dz[i] = c == n ? (f1[i] - f2[i]) / (2.0 * h) : 0.0;
    for (size_t j = 0; j < n; j++)
      cylstab_axpy_column(n, jx + j * n, z[j], dz);
  }
  return 0;
}

#endif
