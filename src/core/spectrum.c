/* The dominant spectral line of a sampled signal (FFTW). */
#include "cylstab/core/spectrum.h"

#include <fftw3.h>
#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

void cylstab_spectrum_opts_default(cylstab_spectrum_opts *out) {
  memset(out, 0, sizeof *out);
  out->pad = 16;    /* parabola error < 1e-4 bin (Hann lobe 64 bins wide) */
  out->f_min = 0.0; /* every bin above DC */
  out->f_max = 0.0; /* up to Nyquist */
}

static size_t pow2_at_least(size_t n) {
  size_t m = 1;
  while (m < n)
    m <<= 1;
  return m;
}

int cylstab_spectrum_peak_find(const double *x, size_t n, double dt,
                               const cylstab_spectrum_opts *o,
                               cylstab_spectrum_peak *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  out->freq = NAN;
  if (n < 8 || !(dt > 0.0) || o->pad < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "spectrum", 0,
                            "need at least 8 samples, dt > 0 and pad >= 1 "
                            "(got %zu, %g, %zu)",
                            n, dt, o->pad);
  if (n > ((size_t)1 << 26) / o->pad)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "spectrum", 0,
                            "%zu samples padded %zu times: too long", n,
                            o->pad);
  double mean = 0.0;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(x[i]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "spectrum", 0,
                              "sample %zu is not finite", i);
    mean += x[i];
  }
  mean /= (double)n;
  double ss = 0.0;
  for (size_t i = 0; i < n; i++)
    ss += (x[i] - mean) * (x[i] - mean);
  out->rms = sqrt(ss / (double)n);
  out->resolution = 1.0 / ((double)n * dt);
  size_t N = pow2_at_least(n * o->pad);
  size_t nc = N / 2 + 1;
  double df = 1.0 / ((double)N * dt);
  double fmax = o->f_max > 0.0 ? o->f_max : 0.5 / dt;
  size_t k0 = (size_t)ceil(o->f_min / df);
  if (k0 < 1)
    k0 = 1;
  size_t k1 = (size_t)floor(fmax / df);
  if (k1 > nc - 2)
    k1 = nc - 2;
  if (k0 > k1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "spectrum", 0,
                            "empty band [%g, %g] for a record of %zu samples",
                            o->f_min, fmax, n);
  double *in = fftw_malloc(N * sizeof *in);
  fftw_complex *X = fftw_malloc(nc * sizeof *X);
  double *mag = fftw_malloc(nc * sizeof *mag);
  if (in == NULL || X == NULL || mag == NULL) {
    fftw_free(in);
    fftw_free(X);
    fftw_free(mag);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "spectrum", 0,
                            "out of memory (%zu points)", N);
  }
  fftw_plan plan = fftw_plan_dft_r2c_1d((int)N, in, X, FFTW_ESTIMATE);
  if (plan == NULL) {
    fftw_free(in);
    fftw_free(X);
    fftw_free(mag);
    return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "spectrum", 0,
                            "fftw_plan_dft_r2c_1d failed for %zu points", N);
  }
  /* filled after planning: FFTW_ESTIMATE leaves the arrays alone, but
   * the documented rule is to initialize after the plan */
  double wsum = 0.0;
  for (size_t i = 0; i < N; i++) {
    if (i < n) {
      double w = 0.5 - 0.5 * cos(2.0 * PI * ((double)i + 0.5) / (double)n);
      in[i] = w * (x[i] - mean);
      wsum += w;
    } else
      in[i] = 0.0;
  }
  fftw_execute(plan);
  for (size_t k = 0; k < nc; k++)
    mag[k] = hypot(X[k][0], X[k][1]);
  size_t kb = k0;
  for (size_t k = k0; k <= k1; k++)
    if (mag[k] > mag[kb])
      kb = k;
  double a = mag[kb - 1], b = mag[kb], c = mag[kb + 1];
  double den = a - 2.0 * b + c, d = 0.0;
  if (den < 0.0)
    d = 0.5 * (a - c) / den;
  if (d > 0.5 || d < -0.5)
    d = 0.0;
  double peak = b - 0.25 * (a - c) * d;
  out->freq = b > 0.0 ? ((double)kb + d) * df : NAN;
  out->amp = wsum > 0.0 ? 2.0 * peak / wsum : 0.0;
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(X);
  fftw_free(mag);
  return CYLSTAB_OK;
}
