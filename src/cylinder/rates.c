/* Body-axis rates of a motion of the model, sampled, and their lines. */
#include "cylstab/cylinder/rates.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void cylstab_trajectory_free(cylstab_trajectory *t) {
  if (t == NULL)
    return;
  free(t->state);
  free(t->w);
  memset(t, 0, sizeof *t);
}

int cylstab_trajectory_sample(const cylstab_model *model, double nu,
                              const double y0[CYLSTAB_NSTATE], size_t n,
                              double dt_s, const cylstab_integrate_opts *opts,
                              cylstab_trajectory *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  if (n < 1 || !(dt_s > 0.0) || n > (size_t)1e8)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "rates", 0,
                            "need 1 <= n <= 1e8 samples and dt > 0 (got %zu, "
                            "%g)",
                            n, dt_s);
  out->state = malloc(n * CYLSTAB_NSTATE * sizeof *out->state);
  out->w = malloc(n * 3 * sizeof *out->w);
  if (out->state == NULL || out->w == NULL) {
    cylstab_trajectory_free(out);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "rates", 0,
                            "out of memory (%zu samples)", n);
  }
  out->n = n;
  out->dt_s = dt_s;
  cylstab_ode ode;
  cylstab_model_ode(model, nu, &ode);
  double y[CYLSTAB_NSTATE];
  memcpy(y, y0, sizeof y);
  cylstab_integrator *it = NULL;
  int st = cylstab_integrator_create(&ode, opts, 0.0, y, &it, diag);
  double w0 = model->derived.w0;
  for (size_t i = 0; st == CYLSTAB_OK && i < n; i++) {
    if (i > 0)
      st = cylstab_integrator_advance(it, (double)i * dt_s * w0, y, diag);
    if (st == CYLSTAB_DIVERGED)
      st = cylstab_diag_set(diag, CYLSTAB_DIVERGED, "rates", 0,
                            "the motion left the divergence bound at t = %g s",
                            (double)i * dt_s);
    if (st == CYLSTAB_OK) {
      memcpy(out->state + CYLSTAB_NSTATE * i, y, sizeof y);
      st = cylstab_model_body_rates(model, nu, y, out->w + 3 * i);
    }
  }
  cylstab_integrator_free(it);
  if (st != CYLSTAB_OK)
    cylstab_trajectory_free(out);
  return st;
}

int cylstab_rate_lines_of(const double *w, size_t n, double dt_s,
                          const cylstab_spectrum_opts *opts,
                          cylstab_rate_lines *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  double *x = malloc(n * sizeof *x);
  if (x == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "rates", 0,
                            "out of memory");
  int st = CYLSTAB_OK;
  for (int c = 0; c < 2 && st == CYLSTAB_OK; c++) {
    double peak = 0.0;
    for (size_t i = 0; i < n; i++) {
      x[i] = w[3 * i + (size_t)c];
      peak = fmax(peak, fabs(x[i]));
    }
    cylstab_spectrum_peak p;
    memset(&p, 0, sizeof p);
    st = cylstab_spectrum_peak_find(x, n, dt_s, opts, &p, diag);
    if (c == 0) {
      out->roll_rate_amp = p.amp;
      out->roll_freq_hz = p.freq;
      out->roll_rate_peak = peak;
    } else {
      out->yaw_rate_amp = p.amp;
      out->yaw_freq_hz = p.freq;
      out->yaw_rate_peak = peak;
    }
  }
  free(x);
  return st;
}
