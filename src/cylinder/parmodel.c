/* The cylinder with any numeric parameter free (parmodel.h). */
#include "cylstab/cylinder/parmodel.h"

#include "cylstab/cylinder/stability.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int cylstab_parmodel_init(const cylstab_params *p, const char *key, double nu,
                          cylstab_parmodel *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  int st = cylstab_params_check_numeric(key, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (strlen(key) >= sizeof out->key)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "parmodel", 0,
                            "key '%.40s': too long", key);
  if (!(nu > 0.0) || !isfinite(nu))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "parmodel", 0,
                            "nu = %g: must be > 0", nu);
  double q;
  if ((st = cylstab_params_get_number(p, key, &q, diag)) != CYLSTAB_OK)
    return st;
  out->par = *p;
  /* a derived key (R, R1, L_over_l) is given from here on: the value the
   * model used, so that moving it moves nothing else */
  if ((st = cylstab_params_set_number(&out->par, key, q, diag)) != CYLSTAB_OK)
    return st;
  if ((st = cylstab_model_init(&out->par, &out->model, diag)) != CYLSTAB_OK)
    return st;
  snprintf(out->key, sizeof out->key, "%s", key);
  out->nu = nu;
  out->q = q;
  return CYLSTAB_OK;
}

int cylstab_parmodel_set(cylstab_parmodel *pm, double q, cylstab_diag *diag) {
  if (q == pm->q)
    return CYLSTAB_OK;
  cylstab_params p = pm->par;
  int st = cylstab_params_set_number(&p, pm->key, q, diag);
  if (st != CYLSTAB_OK)
    return st;
  cylstab_model m;
  if ((st = cylstab_model_init(&p, &m, diag)) != CYLSTAB_OK)
    return st;
  pm->par = p;
  pm->model = m;
  pm->q = q;
  pm->rebuilds++;
  return CYLSTAB_OK;
}

int cylstab_parmodel_set_q(void *user, double q) {
  return cylstab_parmodel_set(user, q, NULL) == CYLSTAB_OK ? 0 : 1;
}

static int par_rhs(double t, const double *y, double q, double *f, void *user) {
  cylstab_parmodel *pm = user;
  if (cylstab_parmodel_set(pm, q, NULL) != CYLSTAB_OK)
    return 1;
  return cylstab_model_rhs(t, y, pm->nu, f, &pm->model);
}

static int par_jac(double t, const double *y, double q, double *jac,
                   void *user) {
  cylstab_parmodel *pm = user;
  if (cylstab_parmodel_set(pm, q, NULL) != CYLSTAB_OK)
    return 1;
  return cylstab_model_jac(t, y, pm->nu, jac, &pm->model);
}

static int par_switches(double t, const double *y, double q, double *g,
                        void *user) {
  cylstab_parmodel *pm = user;
  if (cylstab_parmodel_set(pm, q, NULL) != CYLSTAB_OK)
    return 1;
  return cylstab_model_switches(t, y, pm->nu, g, &pm->model);
}

static int par_domain(const double *y, double q, void *user) {
  cylstab_parmodel *pm = user;
  if (cylstab_parmodel_set(pm, q, NULL) != CYLSTAB_OK)
    return 1;
  return cylstab_model_domain(y, pm->nu, &pm->model);
}

void cylstab_parmodel_ode(cylstab_parmodel *pm, double q, cylstab_ode *ode) {
  /* the model's own ODE for its dimension, bounds, names and which
   * callbacks it has; each callback replaced by one that sets KEY = p */
  cylstab_model_ode(&pm->model, pm->nu, ode);
  ode->rhs = par_rhs;
  ode->jac = ode->jac != NULL ? par_jac : NULL;
  ode->switches = ode->switches != NULL ? par_switches : NULL;
  ode->domain = ode->domain != NULL ? par_domain : NULL;
  ode->p = q;
  ode->user = pm;
}

int cylstab_parmodel_trivial(const cylstab_ode *ode, double p, double *x,
                             void *ctx, cylstab_diag *diag) {
  (void)ode;
  cylstab_parmodel *pm = ctx;
  int st = cylstab_parmodel_set(pm, p, diag);
  if (st != CYLSTAB_OK)
    return st;
  cylstab_model_trivial_state(&pm->model, pm->nu, x);
  return CYLSTAB_OK;
}

int cylstab_parmodel_hopf(cylstab_parmodel *pm, double lo, double hi,
                          double step, const cylstab_hopf_opts *opts,
                          cylstab_hopf_point *out, size_t max, size_t *n_found,
                          cylstab_diag *diag) {
  *n_found = 0;
  if (!(lo < hi) || !(step > 0.0) || !isfinite(lo) || !isfinite(hi))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "parmodel", 0,
                            "%s: need lo < hi and a step > 0 (got [%g, %g], "
                            "step %g)",
                            pm->key, lo, hi, step);
  double span = (hi - lo) / step;
  if (span > 1e7)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "parmodel", 0,
                            "%.3g grid points: too many (step %g)", span, step);
  size_t n_grid = (size_t)ceil(span - 1e-9) + 1;
  if (n_grid < 2)
    n_grid = 2;
  double q0 = pm->q;
  int st = cylstab_parmodel_set(pm, lo, diag);
  if (st != CYLSTAB_OK)
    return st;
  cylstab_ode ode;
  cylstab_parmodel_ode(pm, lo, &ode);
  double x0[CYLSTAB_NSTATE];
  cylstab_model_trivial_state(&pm->model, pm->nu, x0);
  st = cylstab_hopf_scan(&ode, lo, hi, n_grid, cylstab_parmodel_trivial, pm, x0,
                         opts, out, max, n_found, diag);
  size_t ns = *n_found < max ? *n_found : max;
  for (size_t i = 0; i < ns; i++)
    out[i].mode = cylstab_stability_mode(out[i].q_re, out[i].q_im, NULL);
  cylstab_parmodel_set(pm, q0, NULL);
  return st;
}
