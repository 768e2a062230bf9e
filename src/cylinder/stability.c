/* Linear stability of the cylinder: mode labels of eigenvectors, the
 * stability report at an equilibrium, the Hopf points of the trivial
 * equilibrium, and the engineer's query at one speed (the verdict text is
 * built in verdict.c). */
#include "cylstab/cylinder/stability.h"

#include "cylstab/core/integrate.h"
#include "cylstab/cylinder/equilibria.h"
#include "verdict_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *cylstab_mode_name(int mode) {
  switch (mode) {
  case CYLSTAB_MODE_PITCH:
    return "pitch";
  case CYLSTAB_MODE_ROLL:
    return "roll";
  case CYLSTAB_MODE_YAW:
    return "yaw";
  default:
    return "-";
  }
}

int cylstab_stability_mode(const double *v_re, const double *v_im,
                           double energy[3]) {
  double e[3] = {0.0, 0.0, 0.0}, tot = 0.0;
  for (int m = 0; m < 3; m++) {
    for (int k = 0; k < 2; k++) {
      int i = 2 * m + k;
      e[m] += v_re[i] * v_re[i] + (v_im != NULL ? v_im[i] * v_im[i] : 0.0);
    }
    tot += e[m];
  }
  int best = 0;
  for (int m = 1; m < 3; m++)
    if (e[m] > e[best])
      best = m;
  if (energy != NULL)
    for (int m = 0; m < 3; m++)
      energy[m] = tot > 0.0 ? e[m] / tot : 0.0;
  return tot > 0.0 ? best : CYLSTAB_MODE_NONE;
}

int cylstab_stability_model(const cylstab_model *model, double nu,
                            const double x[CYLSTAB_NSTATE],
                            double routh_zero_tol, cylstab_eigen_work *w,
                            cylstab_stability_report *out, cylstab_diag *diag) {
  enum { N = CYLSTAB_NSTATE };
  memset(out, 0, sizeof *out);
  if (!(nu > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "stability", 0,
                            "nu = %g: must be > 0", nu);
  out->nu = nu;
  memcpy(out->x, x, sizeof out->x);
  if (cylstab_model_jac(0.0, x, nu, out->jac, (void *)model) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "cylstab_model_jac", 0,
                            "Jacobian failed at nu = %g", nu);
  double wr[N], wi[N], vr[N * N];
  int st = cylstab_eigen(w, out->jac, wr, wi, vr, NULL, diag);
  if (st != CYLSTAB_OK)
    return st;
  /* Sort: decreasing Im, then decreasing Re (selection sort, keep the
   * original index for the eigenvector). */
  size_t idx[N];
  for (size_t i = 0; i < N; i++)
    idx[i] = i;
  for (size_t i = 0; i < N; i++)
    for (size_t j = i + 1; j < N; j++) {
      size_t a = idx[i], b = idx[j];
      if (wi[b] > wi[a] || (wi[b] == wi[a] && wr[b] > wr[a])) {
        idx[i] = b;
        idx[j] = a;
      }
    }
  double w0 = model->derived.w0;
  for (size_t i = 0; i < N; i++) {
    size_t j = idx[i];
    double re[N], im[N];
    cylstab_eigen_vector(vr, wi, N, j, re, im);
    out->wr[i] = wr[j];
    out->wi[i] = wi[j];
    out->mode[i] = cylstab_stability_mode(re, im, out->energy[i]);
    out->freq_hz[i] = fabs(wi[j]) * w0 / (2.0 * 3.14159265358979323846);
    if (wr[j] > 0.0)
      out->n_unstable++;
  }
  st = cylstab_charpoly(out->jac, N, out->charpoly, diag);
  for (size_t k = 0; st == CYLSTAB_OK && k <= N; k++)
    if (!isfinite(out->charpoly[k]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "stability", 0,
                              "at nu = %g: the characteristic polynomial's "
                              "coefficient c[%zu] is %g (the Jacobian's "
                              "products overflow a double)",
                              nu, k, out->charpoly[k]);
  if (st != CYLSTAB_OK)
    return st;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  st = cylstab_routh_compute(out->charpoly, N, routh_zero_tol, &out->routh, &d);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "stability", 0, "at nu = %g: %s", nu,
                            d.message);
  return CYLSTAB_OK;
}

/* ---- Hopf points and the stability query of the cylinder ------------- */

int cylstab_stability_hopf_model(const cylstab_model *model, double nu_lo,
                                 double nu_hi, double nu_step,
                                 const cylstab_hopf_opts *opts,
                                 cylstab_hopf_point *out, size_t max,
                                 size_t *n_found, cylstab_diag *diag) {
  *n_found = 0;
  if (!(nu_lo > 0.0) || !(nu_lo < nu_hi) || !(nu_step > 0.0) ||
      !isfinite(nu_hi))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "stability", 0,
                            "need 0 < nu_lo < nu_hi and a step > 0 (got "
                            "[%g, %g], step %g)",
                            nu_lo, nu_hi, nu_step);
  double span = (nu_hi - nu_lo) / nu_step;
  if (span > 1e7)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "stability", 0,
                            "%.3g grid points: too many (step %g)", span,
                            nu_step);
  size_t n_grid = (size_t)ceil(span - 1e-9) + 1;
  if (n_grid < 2)
    n_grid = 2;
  cylstab_ode ode;
  cylstab_model_ode(model, nu_lo, &ode);
  double x0[CYLSTAB_NSTATE];
  cylstab_model_trivial_state(model, nu_lo, x0);
  int st = cylstab_hopf_scan(&ode, nu_lo, nu_hi, n_grid,
                             cylstab_equilibria_model_trivial, (void *)model,
                             x0, opts, out, max, n_found, diag);
  size_t ns = *n_found < max ? *n_found : max;
  for (size_t i = 0; i < ns; i++)
    out[i].mode = cylstab_stability_mode(out[i].q_re, out[i].q_im, NULL);
  return st;
}

static size_t follow_steps(double a, double b, double step) {
  double s = fabs(b - a) / step;
  return s < 1.0 ? 1 : (size_t)ceil(s - 1e-9);
}

int cylstab_stability_query_run(
    const cylstab_model *model, double nu, double nu_lo, double nu_hi,
    double nu_step, double routh_zero_tol, const cylstab_hopf_opts *opts,
    cylstab_eigen_work *w, cylstab_stability_query *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  out->i_below = out->i_above = -1;
  if (!(nu > 0.0) || !(nu_lo > 0.0) || !(nu_lo < nu) || !(nu < nu_hi))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "stability", 0,
                            "need 0 < nu_lo < nu < nu_hi (got %g < %g < %g)",
                            nu_lo, nu, nu_hi);
  out->nu_lo = nu_lo;
  out->nu_hi = nu_hi;
  double x[CYLSTAB_NSTATE];
  cylstab_model_trivial_state(model, nu, x);
  int st =
      cylstab_stability_model(model, nu, x, routh_zero_tol, w, &out->rep, diag);
  if (st != CYLSTAB_OK)
    return st;
  st = cylstab_stability_hopf_model(model, nu_lo, nu_hi, nu_step, opts,
                                    out->hopf, CYLSTAB_STABILITY_MAX_HOPF,
                                    &out->n_hopf, diag);
  if (st != CYLSTAB_OK)
    return st;
  size_t ns = out->n_hopf < CYLSTAB_STABILITY_MAX_HOPF
                  ? out->n_hopf
                  : CYLSTAB_STABILITY_MAX_HOPF;
  for (size_t i = 0; i < ns; i++) {
    if (out->hopf[i].p <= nu)
      out->i_below = (long)i;
    else if (out->i_above < 0)
      out->i_above = (long)i;
  }
  cylstab_ode ode;
  cylstab_model_ode(model, nu, &ode);
  const cylstab_stability_report *r = &out->rep;
  for (size_t i = 0; i < CYLSTAB_NSTATE && st == CYLSTAB_OK; i++) {
    double mag = fmax(1.0, hypot(r->wr[i], r->wi[i]));
    if (!(r->wi[i] > opts->imag_min * mag))
      continue;
    cylstab_stability_pair *p = &out->pair[out->n_pairs++];
    p->index = i;
    p->mode = r->mode[i];
    p->re = r->wr[i];
    p->im = r->wi[i];
    p->on_axis = fabs(p->re) <= opts->re_zero * mag;
    int found = 0;
    st = cylstab_hopf_follow(&ode, nu, nu_lo, follow_steps(nu, nu_lo, nu_step),
                             cylstab_equilibria_model_trivial, (void *)model, x,
                             p->re, p->im, opts, &p->below, &found, diag);
    if (st != CYLSTAB_OK)
      break;
    p->has_below = found;
    if (found)
      p->below.mode =
          cylstab_stability_mode(p->below.q_re, p->below.q_im, NULL);
    else {
      /* No crossing below: l1 of the pair where the follow stopped. */
      cylstab_hopf_point hp;
      cylstab_ode o2 = ode;
      o2.p = p->below.p;
      double x2[CYLSTAB_NSTATE];
      cylstab_model_trivial_state(model, o2.p, x2);
      cylstab_diag d2;
      cylstab_diag_clear(&d2);
      if (cylstab_hopf_analyse(&o2, x2, p->below.omega, opts, &hp, &d2) ==
          CYLSTAB_OK) {
        p->below.l1 = hp.l1;
        p->below.mode = cylstab_stability_mode(hp.q_re, hp.q_im, NULL);
      } else {
        p->below.l1 = NAN;
        p->below.mode = CYLSTAB_MODE_NONE;
      }
    }
    st = cylstab_hopf_follow(&ode, nu, nu_hi, follow_steps(nu, nu_hi, nu_step),
                             cylstab_equilibria_model_trivial, (void *)model, x,
                             p->re, p->im, opts, &p->above, &found, diag);
    if (st != CYLSTAB_OK)
      break;
    p->has_above = found;
    if (found)
      p->above.mode =
          cylstab_stability_mode(p->above.q_re, p->above.q_im, NULL);
  }
  if (st == CYLSTAB_OK)
    cylstab_stability_build_verdict(out);
  return st;
}

int cylstab_stability_spectrum(const cylstab_model *model, double a,
                               double step, size_t n, double routh_zero_tol,
                               cylstab_spectrum_fn row_fn, void *user,
                               cylstab_diag *diag) {
  if (!(a > 0.0) || !(step > 0.0) || n == 0 || row_fn == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT,
                            "cylstab_stability_spectrum", 0,
                            "need nu > 0, step > 0 and at least one speed "
                            "(got %g, %g, %zu)",
                            a, step, n);
  cylstab_eigen_work *w = NULL;
  int st = cylstab_eigen_work_create(CYLSTAB_NSTATE, &w, diag);
  if (st != CYLSTAB_OK)
    return st;
  cylstab_spectrum_row row;
  for (size_t k = 0; k < n && st == CYLSTAB_OK; k++) {
    double nu = cylstab_grid_point(a, step, k), x[CYLSTAB_NSTATE];
    cylstab_model_trivial_state(model, nu, x);
    st = cylstab_stability_model(model, nu, x, routh_zero_tol, w, &row.rep,
                                 diag);
    if (st != CYLSTAB_OK) {
      char msg[sizeof diag->message];
      snprintf(msg, sizeof msg, "%s", diag != NULL ? diag->message : "");
      cylstab_diag_set(diag, st, "cylstab_stability_spectrum", 0,
                       "at nu = %.17g: %s", nu, msg);
      break;
    }
    /* the pairs (Im > 0) come first in the report (sorted by Im) */
    row.n_pairs = 0;
    while (row.n_pairs < CYLSTAB_NSTATE && row.rep.wi[row.n_pairs] > 0.0)
      row.n_pairs++;
    for (int m = 0; m < 3; m++) {
      long best = -1;
      for (size_t i = 0; i < row.n_pairs; i++)
        if (best < 0 || row.rep.energy[i][m] > row.rep.energy[best][m])
          best = (long)i;
      row.mode_re[m] = best >= 0 ? row.rep.wr[best] : NAN;
      row.mode_im[m] = best >= 0 ? row.rep.wi[best] : NAN;
    }
    st = row_fn(&row, user);
  }
  cylstab_eigen_work_free(w);
  return st;
}
