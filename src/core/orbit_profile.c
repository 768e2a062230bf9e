/* The profile of a periodic orbit (extrema located on the dense output,
 * mean by Simpson's rule on each step) and samples along it. */
#include "periodic_impl.h"

#include <math.h>
#include <string.h>

/* Locate a zero of component k of f along the last internal step
 * [ta, tb] (g(ta) = ga, g(tb) = gb of opposite signs) by the Illinois
 * method on the dense output; the state there into y. */
int cylstab_shoot_locate_on_step(struct cylstab_shooter *s, size_t k, int use_f,
                                 double level, double ta, double ga, double tb,
                                 double gb, double *tz, double *y,
                                 cylstab_diag *diag) {
  double t = tb;
  int side = 0;
  for (int it = 0; it < LOCATE_ITERS && tb - ta > 0.0; it++) {
    t = (ta * gb - tb * ga) / (gb - ga);
    if (!(t > ta && t < tb))
      t = 0.5 * (ta + tb);
    int st = cylstab_integrator_interpolate(s->it, t, y, diag);
    if (st != CYLSTAB_OK)
      return st;
    double g;
    if (use_f) {
      if (s->ode.rhs(t, y, s->ode.p, s->f1, s->ode.user) != 0)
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

int cylstab_periodic_profile(cylstab_shooter *s, cylstab_orbit *o,
                             cylstab_diag *diag) {
  size_t n = s->n;
  double y[CYLSTAB_ORBIT_MAX_N], yprev[CYLSTAB_ORBIT_MAX_N],
      fprev[CYLSTAB_ORBIT_MAX_N], fcur[CYLSTAB_ORBIT_MAX_N],
      ymid[CYLSTAB_ORBIT_MAX_N], yz[CYLSTAB_ORBIT_MAX_N];
  double sum[CYLSTAB_ORBIT_MAX_N];
  s->ode.p = o->p;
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
    if (s->ode.rhs(t, y, o->p, fcur, s->ode.user) != 0)
      return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "profile", 0,
                              "right-hand side failed");
    /* Simpson on the step for the mean */
    st = cylstab_integrator_interpolate(s->it, 0.5 * (tp + t), ymid, diag);
    if (st != CYLSTAB_OK)
      return st;
    for (size_t k = 0; k < n; k++) {
      sum[k] += (t - tp) * (yprev[k] + 4.0 * ymid[k] + y[k]) / 6.0;
      o->xmin[k] = fmin(o->xmin[k], y[k]);
      o->xmax[k] = fmax(o->xmax[k], y[k]);
      if ((fprev[k] > 0.0 && fcur[k] < 0.0) ||
          (fprev[k] < 0.0 && fcur[k] > 0.0)) {
        double tz;
        st = cylstab_shoot_locate_on_step(s, k, 1, 0.0, tp, fprev[k], t,
                                          fcur[k], &tz, yz, diag);
        if (st != CYLSTAB_OK)
          return st;
        o->xmin[k] = fmin(o->xmin[k], yz[k]);
        o->xmax[k] = fmax(o->xmax[k], yz[k]);
      }
    }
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
