/* Fixed-step classical Runge-Kutta integrator over a cylstab_ode. */
#include "cylstab/core/rk4.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct cylstab_rk4 {
  cylstab_ode ode;
  double h, bound;
  double *k1, *k2, *k3, *k4, *yt;
};

int cylstab_rk4_create(const cylstab_ode *ode, double h, double bound,
                       cylstab_rk4 **out, cylstab_diag *diag) {
  *out = NULL;
  if (ode == NULL || ode->n == 0 || ode->rhs == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "rk4", 0,
                            "incomplete ODE description");
  if (!(h > 0.0) || !isfinite(h))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "rk4", 0,
                            "the step must be > 0 (got %g)", h);
  struct cylstab_rk4 *it = calloc(1, sizeof *it);
  double *w = malloc(5 * ode->n * sizeof *w);
  if (it == NULL || w == NULL) {
    free(it);
    free(w);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "rk4", 0, "out of memory");
  }
  it->ode = *ode;
  it->h = h;
  it->bound = bound;
  it->k1 = w;
  it->k2 = w + ode->n;
  it->k3 = w + 2 * ode->n;
  it->k4 = w + 3 * ode->n;
  it->yt = w + 4 * ode->n;
  *out = it;
  return CYLSTAB_OK;
}

void cylstab_rk4_free(cylstab_rk4 *it) {
  if (it == NULL)
    return;
  free(it->k1);
  free(it);
}

void cylstab_rk4_set_param(cylstab_rk4 *it, double p) { it->ode.p = p; }

static int step_h(struct cylstab_rk4 *it, double t, double h, double *y,
                  cylstab_diag *diag) {
  const cylstab_ode *o = &it->ode;
  size_t n = o->n;
  double *k1 = it->k1, *k2 = it->k2, *k3 = it->k3, *k4 = it->k4, *yt = it->yt;
  int bad = o->rhs(t, y, o->p, k1, o->user);
  for (size_t i = 0; i < n && !bad; i++)
    yt[i] = y[i] + 0.5 * h * k1[i];
  bad = bad || o->rhs(t + 0.5 * h, yt, o->p, k2, o->user);
  for (size_t i = 0; i < n && !bad; i++)
    yt[i] = y[i] + 0.5 * h * k2[i];
  bad = bad || o->rhs(t + 0.5 * h, yt, o->p, k3, o->user);
  for (size_t i = 0; i < n && !bad; i++)
    yt[i] = y[i] + h * k3[i];
  bad = bad || o->rhs(t + h, yt, o->p, k4, o->user);
  if (bad)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "rk4", 0,
                            "right-hand side failed in the step from t = "
                            "%.10g (p = %.10g)",
                            t, o->p);
  const double h6 = h / 6.0;
  int out = 0;
  for (size_t i = 0; i < n; i++) {
    y[i] += h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    if (it->bound > 0.0 && (o->bounded == NULL || o->bounded[i]) &&
        !(fabs(y[i]) <= it->bound))
      out = 1;
  }
  if (!out && o->domain != NULL && o->domain(y, o->p, o->user) != 0)
    out = 1;
  return out ? CYLSTAB_DIVERGED : CYLSTAB_OK;
}

int cylstab_rk4_step(cylstab_rk4 *it, double t, double *y, cylstab_diag *diag) {
  return step_h(it, t, it->h, y, diag);
}

int cylstab_rk4_integrate(cylstab_rk4 *it, double t0, double t1, double *y,
                          double *t_stop, cylstab_diag *diag) {
  if (!(t1 > t0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "rk4", 0,
                            "end time %.10g must follow the start %.10g", t1,
                            t0);
  double span = t1 - t0;
  long n = (long)ceil(span / it->h * (1.0 - 1e-12));
  for (long k = 0; k < n; k++) {
    double t = t0 + (double)k * it->h;
    double h = k + 1 < n ? it->h : t1 - t;
    int st = step_h(it, t, h, y, diag);
    if (st != CYLSTAB_OK) {
      if (st == CYLSTAB_DIVERGED && t_stop != NULL)
        *t_stop = t + h;
      return st;
    }
  }
  return CYLSTAB_OK;
}
