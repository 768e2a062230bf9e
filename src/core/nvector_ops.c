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
 * call the linear sum here); these four with the scalar loops cylstab had
 * first: with the two-lane loops below and the shooter's later changes
 * the branch takes 5.87e9. So the shooter uses these loops
 * (CYLSTAB_VECOPS_OWN) and every other integration keeps SUNDIALS'
 * (CYLSTAB_VECOPS_SUNDIALS, the default). Against an optimized SUNDIALS
 * build the measurement should be repeated: the gain would be the
 * unrolling, the two lanes and the partial sums alone. */
#include "sundials_impl.h"

#include <math.h>
#include <nvector/nvector_serial.h>
#include <string.h>

/* Two components at a time in the vector extension of GCC and Clang (on
 * x86-64 the SSE2 registers every such processor has; elsewhere what the
 * compiler makes of it): the compiler does not vectorize these loops at
 * -O2. Each lane does the scalar code's IEEE operations in the same order,
 * so the results are bit for bit those of the scalar loops. */
typedef double v2 __attribute__((vector_size(2 * sizeof(double))));
static inline v2 ld2(const double *p) {
  v2 v;
  memcpy(&v, p, sizeof v);
  return v;
}
static inline void st2(double *p, v2 v) { memcpy(p, &v, sizeof v); }

/* z = a x + b y over n components, z distinct from x and y; four
 * components per pass */
static void lsum_into(sunindextype n, double a, const double *restrict x,
                      double b, const double *restrict y, double *restrict z) {
  const v2 va = {a, a}, vb = {b, b};
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) {
    st2(z + i, va * ld2(x + i) + vb * ld2(y + i));
    st2(z + i + 2, va * ld2(x + i + 2) + vb * ld2(y + i + 2));
  }
  for (; i < n; i++)
    z[i] = a * x[i] + b * y[i];
}

/* z = a z + b y */
static void lsum_inplace(sunindextype n, double a, double *restrict z, double b,
                         const double *restrict y) {
  const v2 va = {a, a}, vb = {b, b};
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) {
    st2(z + i, va * ld2(z + i) + vb * ld2(y + i));
    st2(z + i + 2, va * ld2(z + i + 2) + vb * ld2(y + i + 2));
  }
  for (; i < n; i++)
    z[i] = a * z[i] + b * y[i];
}

/* z = z + y: what 1 z + 1 y gives exactly (multiplying by 1 is exact), in
 * fewer operations; CVODE's predictor (the Nordsieck array's Pascal
 * triangle, q (q + 1) / 2 sums per step at order q) is made of these */
static void sum_inplace(sunindextype n, double *restrict z,
                        const double *restrict y) {
  sunindextype i = 0;
  for (; i + 8 <= n; i += 8) {
    st2(z + i, ld2(z + i) + ld2(y + i));
    st2(z + i + 2, ld2(z + i + 2) + ld2(y + i + 2));
    st2(z + i + 4, ld2(z + i + 4) + ld2(y + i + 4));
    st2(z + i + 6, ld2(z + i + 6) + ld2(y + i + 6));
  }
  for (; i + 2 <= n; i += 2)
    st2(z + i, ld2(z + i) + ld2(y + i));
  for (; i < n; i++)
    z[i] = z[i] + y[i];
}

/* z = a x + b y; in the two cases where the serial implementation factors
 * the coefficient out (a = b, a = -b, other than +-1) the same factored
 * form, so that the result is the same to the last bit. */
static void own_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y,
                          N_Vector z) {
  sunindextype n = NV_LENGTH_S(x);
  const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
  sunrealtype *zd = NV_DATA_S(z);
  /* the predictor's case first (neither factored form applies to it) */
  if (a == 1.0 && b == 1.0 && zd == xd && zd != yd) {
    sum_inplace(n, zd, yd);
  } else if (a == 1.0 && b == 1.0 && zd == yd && zd != xd) {
    sum_inplace(n, zd, xd);
  } else if (a == b && a != 1.0 && a != -1.0) {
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
  const v2 vc = {c, c};
  for (; i + 4 <= n; i += 4) {
    v2 x0 = ld2(xd + i), x1 = ld2(xd + i + 2);
    st2(zd + i, vc * x0);
    st2(zd + i + 2, vc * x1);
  }
  for (; i < n; i++)
    zd[i] = c * xd[i];
}

/* z_i = c */
static void own_const(sunrealtype c, N_Vector z) {
  sunindextype n = NV_LENGTH_S(z);
  sunrealtype *zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; i++)
    zd[i] = c;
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
  /* lanes (s0, s1) and (s2, s3) */
  v2 s01 = {0.0, 0.0}, s23 = {0.0, 0.0};
  for (; i + 4 <= n; i += 4) {
    v2 p01 = ld2(xd + i) * ld2(wd + i), p23 = ld2(xd + i + 2) * ld2(wd + i + 2);
    s01 += p01 * p01;
    s23 += p23 * p23;
  }
  sunrealtype s0 = s01[0], s1 = s01[1], s2 = s23[0], s3 = s23[1];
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
  v->ops->nvconst = own_const;
}
