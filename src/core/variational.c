/* The variational system of the shooting method: the state, the
 * monodromy of a segment and the derivative of the flow in p, integrated
 * together; and the flows of one segment. */
#include "periodic_impl.h"
#include "vecloop_impl.h"

#include <math.h>
#include <string.h>

/* --------------------------------------------------- variational system */

/* y = (x, Z (n x n, column major), z_p): x' = f, Z' = J Z, z_p' = J z_p +
 * f_p. Each component of J z is summed over j in increasing order from
 * f_p (or 0), column by column of J. A non-finite value is caught by the
 * integrator (integrate.c checks every component). */
static int var_rhs(double t, const double *y, double p, double *f, void *user) {
  struct cylstab_shooter *s = user;
  return cylstab_var_rhs_eval(s->ode, s->n, t, y, p, f, s->jx, s->f1, s->f2,
                              FD_STEP_P);
}

/* The domain of the state x, the first n components. */
static int var_domain(const double *y, double p, void *user) {
  const struct cylstab_shooter *s = user;
  return s->ode.domain(y, p, s->ode.user);
}

/* Block-diagonal approximation (the second derivatives of f coupling Z to
 * x are left out): good enough for CVODE's Newton iteration. */
static int var_jac(double t, const double *y, double p, double *jac,
                   void *user) {
  struct cylstab_shooter *s = user;
  size_t n = s->n, nv = s->nv;
  cylstab_ode o = s->ode;
  o.p = p;
  if (cylstab_ode_jacobian(&o, t, y, s->jx) != CYLSTAB_OK)
    return 1;
  memset(jac, 0, nv * nv * sizeof *jac);
  for (size_t b = 0; b < n + 2; b++)
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++)
        jac[(b * n + i) + (b * n + j) * nv] = s->jx[i + j * n];
  return 0;
}

/* ------------------------------------------------------------ segments */

int cylstab_shoot_fail(struct cylstab_shooter *s, int st) {
  s->fail_status = st;
  return st;
}

/* What a diverged segment ending in y left. */
static const char *left_what(const cylstab_ode *o, double p, const double *y) {
  return o->domain != NULL && o->domain(y, p, o->user) != 0
             ? "domain of the coordinates"
             : "divergence bound";
}

/* x1 = phi(x0, dt) at p. */
int cylstab_shoot_flow(struct cylstab_shooter *s, const double *x0, double dt,
                       double p, double *x1) {
  cylstab_diag *d = &s->fail_diag;
  if (!(dt > 0.0) || !isfinite(dt))
    return cylstab_shoot_fail(
        s, cylstab_diag_set(d, CYLSTAB_ERR_NOCONV, "shooting", 0,
                            "non-positive period %.6g in the "
                            "iteration",
                            dt));
  int st = cylstab_integrator_reset(s->it, 0.0, x0, p, d);
  if (st == CYLSTAB_OK)
    st = cylstab_integrator_advance(s->it, dt, x1, d);
  if (st == CYLSTAB_DIVERGED)
    st = cylstab_diag_set(d, CYLSTAB_ERR_NOCONV, "shooting", 0,
                          "a segment left the %s at t = %.6g",
                          left_what(&s->ode, p, x1),
                          cylstab_integrator_time(s->it));
  return st == CYLSTAB_OK ? CYLSTAB_OK : cylstab_shoot_fail(s, st);
}

/* The exact variational flow of segment i (s->itv) from the state in
 * s->yv to dt, step by step, each step added to the profile of the orbit
 * (s->prof_*, begun at segment 0): the steps are those of
 * cylstab_integrator_advance (the same calls of CVODE; the dense output
 * read between them changes nothing), so the monodromies are the same. */
static int var_advance_profile(struct cylstab_shooter *s, size_t i, double dt,
                               double p, cylstab_diag *d) {
  size_t n = s->n;
  double xa[CYLSTAB_ORBIT_MAX_N], fa[CYLSTAB_ORBIT_MAX_N],
      fb[CYLSTAB_ORBIT_MAX_N];
  memcpy(xa, s->yv, n * sizeof *xa);
  if (s->ode.rhs(0.0, xa, p, fa, s->ode.user) != 0)
    return cylstab_diag_set(d, CYLSTAB_ERR_RHS, "profile", 0,
                            "right-hand side failed");
  for (size_t k = 0; k < n; k++) {
    if (i == 0) {
      s->prof_min[k] = s->prof_max[k] = xa[k];
      s->prof_sum[k] = 0.0;
    }
    s->prof_min[k] = fmin(s->prof_min[k], xa[k]);
    s->prof_max[k] = fmax(s->prof_max[k], xa[k]);
  }
  double t = 0.0;
  long steps = 0;
  while (t < dt) {
    double ta = t;
    if (++steps > s->opts.integ.max_steps)
      return cylstab_diag_set(d, CYLSTAB_ERR_SOLVER, "CVode", 0,
                              "more than max_steps = %ld steps over a "
                              "segment",
                              s->opts.integ.max_steps);
    int st = cylstab_integrator_step(s->itv, dt, &t, s->yv, d);
    if (st != CYLSTAB_OK)
      return st;
    st = cylstab_profile_step(s, s->itv, p, ta, xa, fa, t, s->yv, fb, s->yv_loc,
                              s->prof_min, s->prof_max, s->prof_sum, d);
    if (st != CYLSTAB_OK)
      return st;
    memcpy(xa, s->yv, n * sizeof *xa);
    memcpy(fa, fb, n * sizeof *fa);
  }
  return CYLSTAB_OK;
}

/* Variational flow of segment i from x0: Phi_i, d phi/dp, end state; with
 * the exact integrator also the segment's part of the profile. */
int cylstab_shoot_var_flow(struct cylstab_shooter *s, cylstab_integrator *iv,
                           size_t i, const double *x0, double dt, double p) {
  size_t n = s->n;
  cylstab_diag *d = &s->fail_diag;
  if (!(dt > 0.0) || !isfinite(dt))
    return cylstab_shoot_fail(
        s, cylstab_diag_set(d, CYLSTAB_ERR_NOCONV, "shooting", 0,
                            "non-positive period in the iteration"));
  memset(s->yv, 0, s->nv * sizeof *s->yv);
  memcpy(s->yv, x0, n * sizeof *x0);
  for (size_t j = 0; j < n; j++)
    s->yv[n + j * n + j] = 1.0;
  int st = cylstab_integrator_reset(iv, 0.0, s->yv, p, d);
  if (st == CYLSTAB_OK && iv == s->itv)
    st = var_advance_profile(s, i, dt, p, d);
  else if (st == CYLSTAB_OK)
    st = cylstab_integrator_advance(iv, dt, s->yv, d);
  if (st == CYLSTAB_DIVERGED)
    st =
        cylstab_diag_set(d, CYLSTAB_ERR_NOCONV, "shooting", 0,
                         "a segment left the %s", left_what(&s->ode, p, s->yv));
  if (st != CYLSTAB_OK)
    return cylstab_shoot_fail(s, st);
  memcpy(s->xend + i * n, s->yv, n * sizeof *s->yv);
  memcpy(s->phi + i * n * n, s->yv + n, n * n * sizeof *s->yv);
  memcpy(s->dphidp + i * n, s->yv + n + n * n, n * sizeof *s->yv);
  return CYLSTAB_OK;
}

void cylstab_shoot_variational_ode(struct cylstab_shooter *s) {
  memset(&s->var, 0, sizeof s->var);
  s->var.n = s->nv;
  s->var.rhs = var_rhs;
  s->var.jac = var_jac;
  s->var.p = s->ode.p;
  s->var.user = s;
  s->var.bounded = s->var_bounded;
  s->var.domain = s->ode.domain != NULL ? var_domain : NULL;
  s->var.n_switch = 0; /* shooting assumes a C^1 right-hand side */
}
