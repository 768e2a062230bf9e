/* cylstab/cylinder/rates.h — the body-axis angular rates of a motion of the
 * model (what the paper's gyroscope records), sampled in time, and their
 * dominant spectral lines.
 *
 * The rates are those of cylstab_model_body_rates (eq. (2) with psi = beta
 * + gamma'/nu, docs/model.md section 7), in 1/s. "Roll rate" is wx (about the
 * cylinder's axis), "yaw rate" wy (about the suspension). A rate amplitude
 * is the amplitude of the signal's dominant spectral line
 * (cylstab/core/spectrum.h): for a sinusoid its amplitude, for a beating
 * signal that of its carrier; the same estimator is applied to a measured
 * record (record.h), so that model and measurement are compared on one
 * definition. */
#ifndef CYLSTAB_CYLINDER_RATES_H
#define CYLSTAB_CYLINDER_RATES_H

#include "cylstab/core/errors.h"
#include "cylstab/core/integrate.h"
#include "cylstab/core/spectrum.h"
#include "cylstab/cylinder/model.h"

#include <stddef.h>

/* A sampled motion: n samples every dt_s seconds from t = 0; state[6 i ..]
 * the state and w[3 i ..] the body rates (1/s) of sample i. */
typedef struct cylstab_trajectory {
  size_t n;
  double dt_s;
  double *state; /* 6 n */
  double *w;     /* 3 n */
} cylstab_trajectory;

/* Integrate the model at nu from y0 (CVODE with opts) and sample n points
 * every dt_s seconds (tau = t w0). On success out owns two arrays (free
 * with cylstab_trajectory_free); a divergence or solver failure is a
 * negative status with the time in diag, out empty. */
int cylstab_trajectory_sample(const cylstab_model *model, double nu,
                              const double y0[CYLSTAB_NSTATE], size_t n,
                              double dt_s, const cylstab_integrate_opts *opts,
                              cylstab_trajectory *out, cylstab_diag *diag);
void cylstab_trajectory_free(cylstab_trajectory *t);

/* The dominant lines of wx and wy of a sampled motion. */
typedef struct cylstab_rate_lines {
  double roll_rate_amp, yaw_rate_amp;   /* 1/s */
  double roll_freq_hz, yaw_freq_hz;     /* of those lines */
  double roll_rate_peak, yaw_rate_peak; /* largest |wx|, |wy|, 1/s */
} cylstab_rate_lines;

/* Lines of the channels wx = w[0], wy = w[1] of n samples every dt_s
 * (stride 3 between samples). */
int cylstab_rate_lines_of(const double *w, size_t n, double dt_s,
                          const cylstab_spectrum_opts *opts,
                          cylstab_rate_lines *out, cylstab_diag *diag);

#endif
