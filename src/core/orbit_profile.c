/* The profile of a periodic orbit (extrema located on the dense output,
 * mean by Simpson's rule on each step) and samples along it. */
#include "periodic_impl.h"

#include <math.h>
#include <string.h>

/* Locate a zero of component k of f (at p) along the last internal step
 * [ta, tb] of it (g(ta) = ga, g(tb) = gb of opposite signs) by the
 * Illinois method on the dense output; its vector there into y. */
int cylstab_shoot_locate_on_step(struct cylstab_shooter *s,
                                 cylstab_integrator *it, double p, size_t k,
                                 int use_f, double level, double ta, double ga,
                                 double tb, double gb, double *tz, double *y,
                                 cylstab_diag *diag) {
  double t = tb;
  int side = 0;
  for (int iter = 0; iter < LOCATE_ITERS && tb - ta > 0.0; iter++) {
    double tn = (ta * gb - tb * ga) / (gb - ga);
    if (!(tn > ta && tn < tb))
      tn = 0.5 * (ta + tb);
    /* an extremum (use_f): no double left strictly inside the bracket,
     * the zero is located to the resolution of t, and the last iterate (an
     * end of the bracket, its state in y) is the answer; further
     * iterations would only evaluate the ends again, and the extremal
     * value is stationary there. A section crossing keeps every
     * iteration: its time and state seed the start orbit of a branch, and
     * a change in their last bits changes the branch's step sequence (the
     * bench's branch from nu = 1: 103 solves, 100 with the early stop) */
    if (use_f && iter > 0 && !(tn > ta && tn < tb))
      break;
    t = tn;
    int st = cylstab_integrator_interpolate(it, t, y, diag);
    if (st != CYLSTAB_OK)
      return st;
    double g;
    if (use_f) {
      if (s->ode.rhs(t, y, p, s->f1, s->ode.user) != 0)
        return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "profile", 0,
                                "right-hand side failed");
      g = s->f1[k];
    } else {
      g = y[k] - level;
    }
    if (g == 0.0)
      break;
    if ((g < 0.0) == (ga < 0.0)) {
      ta = t;
      ga = g;
      if (side == -1)
        gb *= 0.5;
      side = -1;
    } else {
      tb = t;
      gb = g;
      if (side == 1)
        ga *= 0.5;
      side = 1;
    }
  }
  *tz = t;
  return CYLSTAB_OK;
}

int cylstab_profile_step(struct cylstab_shooter *s, cylstab_integrator *it,
                         double p, double ta, const double *xa,
                         const double *fa, double tb, const double *y,
                         double *fb, double *ybuf, double *xmin, double *xmax,
                         double *sum, cylstab_diag *diag) {
  size_t n = s->n;
  if (s->ode.rhs(tb, y, p, fb, s->ode.user) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "profile", 0,
                            "right-hand side failed");
  /* Simpson on the step for the mean */
  int st = cylstab_integrator_interpolate(it, 0.5 * (ta + tb), ybuf, diag);
  if (st != CYLSTAB_OK)
    return st;
  for (size_t k = 0; k < n; k++)
    sum[k] += (tb - ta) * (xa[k] + 4.0 * ybuf[k] + y[k]) / 6.0;
  for (size_t k = 0; k < n; k++) {
    xmin[k] = fmin(xmin[k], y[k]);
    xmax[k] = fmax(xmax[k], y[k]);
    if ((fa[k] > 0.0 && fb[k] < 0.0) || (fa[k] < 0.0 && fb[k] > 0.0)) {
      double tz;
      st = cylstab_shoot_locate_on_step(s, it, p, k, 1, 0.0, ta, fa[k], tb,
                                        fb[k], &tz, ybuf, diag);
      if (st != CYLSTAB_OK)
        return st;
      xmin[k] = fmin(xmin[k], ybuf[k]);
      xmax[k] = fmax(xmax[k], ybuf[k]);
    }
  }
  return CYLSTAB_OK;
}

/* The profile gathered along the integrations of the monodromies of this
 * very orbit (variational.c), when phi holds them: no integration of its
 * own. */
static int profile_cached(const struct cylstab_shooter *s,
                          const cylstab_orbit *o) {
  size_t mn = s->m * s->n;
  return s->phi_valid && s->phi_u[mn] == o->period &&
         s->phi_u[mn + 1] == o->p &&
         memcmp(s->phi_u, o->x, mn * sizeof *o->x) == 0;
}

int cylstab_periodic_profile(cylstab_shooter *s, cylstab_orbit *o,
                             cylstab_diag *diag) {
  size_t n = s->n;
  double y[CYLSTAB_ORBIT_MAX_N], yprev[CYLSTAB_ORBIT_MAX_N],
      fprev[CYLSTAB_ORBIT_MAX_N], fcur[CYLSTAB_ORBIT_MAX_N],
      ybuf[CYLSTAB_ORBIT_MAX_N];
  double sum[CYLSTAB_ORBIT_MAX_N];
  s->ode.p = o->p;
  if (profile_cached(s, o)) {
    for (size_t k = 0; k < n; k++) {
      o->xmin[k] = s->prof_min[k];
      o->xmax[k] = s->prof_max[k];
      o->xmean[k] = s->prof_sum[k] / o->period;
    }
    return CYLSTAB_OK;
  }
  int st = cylstab_integrator_reset(s->it, 0.0, o->x, o->p, diag);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(yprev, o->x, n * sizeof *y);
  if (s->ode.rhs(0.0, yprev, o->p, fprev, s->ode.user) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "profile", 0,
                            "right-hand side failed");
  for (size_t k = 0; k < n; k++) {
    o->xmin[k] = o->xmax[k] = yprev[k];
    sum[k] = 0.0;
  }
  double t = 0.0, T = o->period;
  long steps = 0;
  while (t < T) {
    double tp = t;
    if (++steps > s->opts.integ.max_steps)
      return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "profile", 0,
                              "more than max_steps steps over one period");
    st = cylstab_integrator_step(s->it, T, &t, y, diag);
    if (st == CYLSTAB_DIVERGED)
      return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "profile", 0,
                              "the orbit left the divergence bound");
    if (st != CYLSTAB_OK)
      return st;
    st = cylstab_profile_step(s, s->it, o->p, tp, yprev, fprev, t, y, fcur,
                              ybuf, o->xmin, o->xmax, sum, diag);
    if (st != CYLSTAB_OK)
      return st;
    memcpy(yprev, y, n * sizeof *y);
    memcpy(fprev, fcur, n * sizeof *y);
  }
  for (size_t k = 0; k < n; k++)
    o->xmean[k] = sum[k] / T;
  return CYLSTAB_OK;
}

int cylstab_periodic_sample(cylstab_shooter *s, const cylstab_orbit *o,
                            double t, double *y, cylstab_diag *diag) {
  int st = cylstab_integrator_reset(s->it, 0.0, o->x, o->p, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (t <= 0.0) {
    memcpy(y, o->x, s->n * sizeof *y);
    return CYLSTAB_OK;
  }
  st = cylstab_integrator_advance(s->it, t, y, diag);
  return st == CYLSTAB_DIVERGED
             ? cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "sample", 0,
                                "the orbit left the divergence bound")
             : st;
}
