/* cylstab's own loops for the hottest operations of SUNDIALS' serial
 * N_Vector (see sundials_impl.h).
 *
 * Why not SUNDIALS' own: the SUNDIALS this project builds against (the
 * Debian packages libsundials-* 6.4.1+dfsg1-3, what mk/deps.sh installs)
 * is compiled without optimization: objdump -d of N_VLinearSum_Serial in
 * libsundials_nvecserial.so.6.4.1 shows every operand loaded from and
 * stored to the stack, about 20 instructions per component of a linear
 * sum where these loops take 2 to 5. SUNDIALS' facility for fewer passes
 * over the data, its fused operations (N_VEnableFusedOps_Serial), runs in
 * the same unoptimized code and does not recover it. Measured on the
 * default branch of tests/bench_continuation.c (callgrind, instructions
 * of cylstab_continue alone, every vector of the shooter's integrators):
 * SUNDIALS' serial operations 14.86e9, with its fused operations enabled
 * 14.68e9, cylstab's loops 7.16e9, cylstab's loops with SUNDIALS' fused
 * operations 8.41e9 (its fused loops replace the generic fallbacks that
 * call the linear sum here). So the shooter uses these loops
 * (CYLSTAB_VECOPS_OWN) and every other integration keeps SUNDIALS'
 * (CYLSTAB_VECOPS_SUNDIALS, the default). Against an optimized SUNDIALS
 * build the measurement should be repeated: the gain would be the
 * four-way unrolling and partial sums alone. */
#include "sundials_impl.h"

#include <math.h>
#include <nvector/nvector_serial.h>

/* z = a x + b y over n components, z distinct from x and y, or z = a z +
 * b y (x = z): four components per pass (the compiler does not vectorize
 * these loops at -O2; the unrolled form halves the loop overhead). */
static void lsum_into(sunindextype n, sunrealtype a,
                      const sunrealtype *restrict x, sunrealtype b,
                      const sunrealtype *restrict y, sunrealtype *restrict z) {
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) {
    z[i] = a * x[i] + b * y[i];
    z[i + 1] = a * x[i + 1] + b * y[i + 1];
    z[i + 2] = a * x[i + 2] + b * y[i + 2];
    z[i + 3] = a * x[i + 3] + b * y[i + 3];
  }
  for (; i < n; i++)
    z[i] = a * x[i] + b * y[i];
}

static void lsum_inplace(sunindextype n, sunrealtype a, sunrealtype *restrict z,
                         sunrealtype b, const sunrealtype *restrict y) {
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) {
    z[i] = a * z[i] + b * y[i];
    z[i + 1] = a * z[i + 1] + b * y[i + 1];
    z[i + 2] = a * z[i + 2] + b * y[i + 2];
    z[i + 3] = a * z[i + 3] + b * y[i + 3];
  }
  for (; i < n; i++)
    z[i] = a * z[i] + b * y[i];
}

/* z = a x + b y; in the two cases where the serial implementation factors
 * the coefficient out (a = b, a = -b, other than +-1) the same factored
 * form, so that the result is the same to the last bit. */
static void own_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y,
                          N_Vector z) {
  sunindextype n = NV_LENGTH_S(x);
  const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
  sunrealtype *zd = NV_DATA_S(z);
  if (a == b && a != 1.0 && a != -1.0) {
    for (sunindextype i = 0; i < n; i++)
      zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b && a != 1.0 && a != -1.0) {
    for (sunindextype i = 0; i < n; i++)
      zd[i] = a * (xd[i] - yd[i]);
  } else if (zd == xd && zd != yd) {
    lsum_inplace(n, a, zd, b, yd);
  } else if (zd == yd && zd != xd) {
    lsum_inplace(n, b, zd, a, xd);
  } else if (zd != xd && zd != yd && xd != yd) {
    lsum_into(n, a, xd, b, yd, zd);
  } else {
    for (sunindextype i = 0; i < n; i++)
      zd[i] = a * xd[i] + b * yd[i];
  }
}

/* z = c x (in place or not), four components per pass */
static void own_scale(sunrealtype c, N_Vector x, N_Vector z) {
  sunindextype n = NV_LENGTH_S(x), i = 0;
  const sunrealtype *xd = NV_DATA_S(x);
  sunrealtype *zd = NV_DATA_S(z);
  for (; i + 4 <= n; i += 4) {
    sunrealtype x0 = xd[i], x1 = xd[i + 1], x2 = xd[i + 2], x3 = xd[i + 3];
    zd[i] = c * x0;
    zd[i + 1] = c * x1;
    zd[i + 2] = c * x2;
    zd[i + 3] = c * x3;
  }
  for (; i < n; i++)
    zd[i] = c * xd[i];
}

/* z = |x| */
static void own_abs(N_Vector x, N_Vector z) {
  sunindextype n = NV_LENGTH_S(x);
  const sunrealtype *xd = NV_DATA_S(x);
  sunrealtype *zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; i++)
    zd[i] = fabs(xd[i]);
}

/* z = 1 / x */
static void own_inv(N_Vector x, N_Vector z) {
  sunindextype n = NV_LENGTH_S(x);
  const sunrealtype *xd = NV_DATA_S(x);
  sunrealtype *zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; i++)
    zd[i] = 1.0 / xd[i];
}

/* z = x + b */
static void own_addconst(N_Vector x, sunrealtype b, N_Vector z) {
  sunindextype n = NV_LENGTH_S(x);
  const sunrealtype *xd = NV_DATA_S(x);
  sunrealtype *zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; i++)
    zd[i] = xd[i] + b;
}

/* sqrt(sum (x_i w_i)^2 / n) with four partial sums: a single running sum
 * is a chain of dependent additions, one addition latency per component
 * (the sum is rounded in another order than the serial implementation's,
 * so the norm may differ from it in the last bits) */
static sunrealtype own_wrmsnorm(N_Vector x, N_Vector w) {
  sunindextype n = NV_LENGTH_S(x), i = 0;
  const sunrealtype *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
  sunrealtype s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  for (; i + 4 <= n; i += 4) {
    sunrealtype p0 = xd[i] * wd[i], p1 = xd[i + 1] * wd[i + 1];
    sunrealtype p2 = xd[i + 2] * wd[i + 2], p3 = xd[i + 3] * wd[i + 3];
    s0 += p0 * p0;
    s1 += p1 * p1;
    s2 += p2 * p2;
    s3 += p3 * p3;
  }
  for (; i < n; i++) {
    sunrealtype p = xd[i] * wd[i];
    s0 += p * p;
  }
  return sqrt(((s0 + s1) + (s2 + s3)) / (sunrealtype)n);
}

void cylstab_nvector_own_ops(N_Vector v) {
  v->ops->nvlinearsum = own_linearsum;
  v->ops->nvscale = own_scale;
  v->ops->nvabs = own_abs;
  v->ops->nvinv = own_inv;
  v->ops->nvaddconst = own_addconst;
  v->ops->nvwrmsnorm = own_wrmsnorm;
}
