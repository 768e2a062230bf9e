/* Starting guesses for the shooting solve: from a simulation (returns to a
 * Poincare section), from a point on a settled motion with its period, and
 * from a Hopf point (the normal form's small cycle). */
#include "periodic_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The guess at p: segment starts sampled along [0, period] from x0 (the
 * integrator's own trajectory, so the guess is continuous but for the
 * period's error). */
static int sample_segments(cylstab_shooter *s, double p, const double *x0,
                           double period, cylstab_orbit *g,
                           cylstab_diag *diag) {
  size_t n = s->n, m = s->m;
  g->n = n;
  g->m = m;
  g->p = p;
  g->period = period;
  memcpy(g->x, x0, n * sizeof *x0);
  int st = cylstab_integrator_reset(s->it, 0.0, g->x, p, diag);
  for (size_t i = 1; i < m && st == CYLSTAB_OK; i++)
    st = cylstab_integrator_advance(s->it, period * (double)i / (double)m,
                                    g->x + i * n, diag);
  if (st == CYLSTAB_DIVERGED)
    st = cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "orbit", 0,
                          "the orbit left the divergence bound");
  return st;
}

/* The transient of the --from sim start: integrated from y0 over
 * opts->sim_transient in pieces (max_steps bounds each piece, not the
 * whole); the state at its end into y. */
static int sim_transient(cylstab_shooter *s, double p, const double *y0,
                         double *y, cylstab_diag *diag) {
  const cylstab_periodic_opts *op = &s->opts;
  int st = cylstab_integrator_reset(s->it, 0.0, y0, p, diag);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(y, y0, s->n * sizeof *y);
  for (size_t c = 1; c <= SIM_TRANSIENT_PIECES && st == CYLSTAB_OK; c++)
    st = cylstab_integrator_advance(
        s->it, op->sim_transient * (double)c / SIM_TRANSIENT_PIECES, y, diag);
  return st;
}

/* Pass 1: the range [lo, hi] of each component over the window from (*t,
 * y); *t and y advance to the end of the window. */
static int sim_ranges(cylstab_shooter *s, double *t, double *y, double *lo,
                      double *hi, cylstab_diag *diag) {
  size_t n = s->n;
  const cylstab_periodic_opts *op = &s->opts;
  for (size_t k = 0; k < n; k++)
    lo[k] = hi[k] = y[k];
  double t_end = *t + op->sim_window;
  long steps = 0;
  while (*t < t_end) {
    if (++steps > op->integ.max_steps * 100)
      return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "orbit", 0,
                              "too many steps in the simulation window");
    int st = cylstab_integrator_step(s->it, t_end, t, y, diag);
    if (st != CYLSTAB_OK)
      return st;
    for (size_t k = 0; k < n; k++) {
      lo[k] = fmin(lo[k], y[k]);
      hi[k] = fmax(hi[k], y[k]);
    }
  }
  return CYLSTAB_OK;
}

/* The section: the component *ks with the largest range (*scale), cut at
 * mid-range *level. A simulation that varies too little has settled on an
 * equilibrium: CYLSTAB_ERR_NOCONV. */
static int sim_section(size_t n, const double *lo, const double *hi, size_t *ks,
                       double *scale, double *level, cylstab_diag *diag) {
  *ks = 0;
  *scale = 0.0;
  for (size_t k = 0; k < n; k++)
    if (hi[k] - lo[k] > *scale) {
      *scale = hi[k] - lo[k];
      *ks = k;
    }
  double ymag = 0.0;
  for (size_t k = 0; k < n; k++)
    ymag = fmax(ymag, fmax(fabs(lo[k]), fabs(hi[k])));
  if (!(*scale > SIM_EQ_RANGE * (1.0 + ymag)))
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "orbit", 0,
                            "the simulation settled on an equilibrium (no "
                            "oscillation to start from)");
  *level = 0.5 * (lo[*ks] + hi[*ks]);
  return CYLSTAB_OK;
}

/* Pass 2: the upward crossings of x_ks = level over the window from (*t,
 * y), times into ct and states into cy (at most SIM_MAX_CROSSINGS), their
 * number into *nc. */
static int sim_crossings(cylstab_shooter *s, size_t ks, double level, double *t,
                         double *y, double *ct, double *cy, size_t *nc,
                         cylstab_diag *diag) {
  size_t n = s->n;
  const cylstab_periodic_opts *op = &s->opts;
  double yp[CYLSTAB_ORBIT_MAX_N];
  int st = CYLSTAB_OK;
  *nc = 0;
  memcpy(yp, y, n * sizeof *y);
  double t_end = *t + op->sim_window;
  long steps = 0;
  while (*t < t_end && *nc < SIM_MAX_CROSSINGS && st == CYLSTAB_OK) {
    double tp = *t;
    if (++steps > op->integ.max_steps * 100)
      return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "orbit", 0,
                              "too many steps in the simulation window");
    st = cylstab_integrator_step(s->it, t_end, t, y, diag);
    if (st != CYLSTAB_OK)
      break;
    double ga = yp[ks] - level, gb = y[ks] - level;
    if (ga < 0.0 && gb >= 0.0) {
      double tz;
      st = cylstab_shoot_locate_on_step(s, s->it, s->ode.p, ks, 0, level, tp,
                                        ga, *t, gb, &tz, cy + *nc * n, diag);
      ct[(*nc)++] = tz;
    }
    memcpy(yp, y, n * sizeof *y);
  }
  return st;
}

/* The period: the time back from the last crossing to the latest earlier
 * one whose state agrees with it to sim_recur_tol * scale; *yl = the last
 * crossing's state, NULL when there is no such return. */
static double sim_recurrence(const cylstab_shooter *s, const double *ct,
                             const double *cy, size_t nc, double scale,
                             const double **yl) {
  size_t n = s->n;
  *yl = NULL;
  if (nc < 2)
    return 0.0;
  const double *last = cy + (nc - 1) * n;
  for (size_t j = nc - 1; j-- > 0;) {
    double d = 0.0;
    for (size_t k = 0; k < n; k++)
      d = fmax(d, fabs(cy[j * n + k] - last[k]));
    if (d <= s->opts.sim_recur_tol * scale) {
      *yl = last;
      return ct[nc - 1] - ct[j];
    }
  }
  return 0.0;
}

int cylstab_periodic_guess_sim(cylstab_shooter *s, double p, const double *y0,
                               cylstab_orbit *g, cylstab_diag *diag) {
  size_t n = s->n;
  const cylstab_periodic_opts *op = &s->opts;
  double y[CYLSTAB_ORBIT_MAX_N];
  double lo[CYLSTAB_ORBIT_MAX_N], hi[CYLSTAB_ORBIT_MAX_N];
  if (!(op->sim_transient >= 0.0) || !(op->sim_window > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "orbit", 0,
                            "orbit_transient must be >= 0 and orbit_window "
                            "> 0");
  s->ode.p = p;
  int st = sim_transient(s, p, y0, y, diag);
  if (st != CYLSTAB_OK)
    return st;
  double t = op->sim_transient;
  st = sim_ranges(s, &t, y, lo, hi, diag);
  if (st != CYLSTAB_OK)
    return st;
  size_t ks = 0;
  double scale = 0.0, level = 0.0;
  st = sim_section(n, lo, hi, &ks, &scale, &level, diag);
  if (st != CYLSTAB_OK)
    return st;
  double *ct = malloc(SIM_MAX_CROSSINGS * sizeof *ct);
  double *cy = malloc(SIM_MAX_CROSSINGS * n * sizeof *cy);
  if (ct == NULL || cy == NULL) {
    free(ct);
    free(cy);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "orbit", 0,
                            "out of memory");
  }
  size_t nc = 0;
  const double *yl = NULL;
  double period = 0.0;
  st = sim_crossings(s, ks, level, &t, y, ct, cy, &nc, diag);
  if (st == CYLSTAB_OK) {
    period = sim_recurrence(s, ct, cy, nc, scale, &yl);
    if (yl == NULL)
      st = cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "orbit", 0,
                            "no periodic recurrence within orbit_window = %g "
                            "(%zu section crossings of %s): the motion may "
                            "be quasi-periodic, chaotic or still transient",
                            op->sim_window, nc,
                            s->ode.names != NULL ? s->ode.names[ks] : "x");
  }
  if (st == CYLSTAB_OK)
    st = sample_segments(s, p, yl, period, g, diag);
  free(ct);
  free(cy);
  return st;
}

int cylstab_periodic_guess_point(cylstab_shooter *s, double p, const double *x0,
                                 double period, cylstab_orbit *guess,
                                 cylstab_diag *diag) {
  if (!(period > 0.0) || !isfinite(period))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "orbit", 0,
                            "the period of the start must be > 0 (got %g)",
                            period);
  for (size_t k = 0; k < s->n; k++)
    if (!isfinite(x0[k]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "orbit", 0,
                              "the start point is not finite");
  s->ode.p = p;
  return sample_segments(s, p, x0, period, guess, diag);
}

int cylstab_periodic_guess_hopf(const cylstab_hopf_point *h, double p, size_t m,
                                cylstab_orbit *g, cylstab_diag *diag) {
  if (h->n == 0 || h->n > CYLSTAB_ORBIT_MAX_N || m < 1 ||
      m > CYLSTAB_ORBIT_MAX_M || !(h->omega > 0.0) || !(h->l1 != 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "hopf start", 0,
                            "the Hopf point needs omega > 0 and l1 != 0");
  double r2 = -h->dre_dp * (p - h->p) / (h->omega * h->l1);
  if (!(r2 > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "hopf start", 0,
                            "no small cycle at p = %.10g on this side of the "
                            "Hopf point p_H = %.10g (l1 = %.4g, "
                            "dRe/dp = %.4g)",
                            p, h->p, h->l1, h->dre_dp);
  double r = sqrt(r2);
  size_t n = h->n;
  g->n = n;
  g->m = m;
  g->p = p;
  g->period = 2.0 * CYLSTAB_PI / h->omega;
  for (size_t i = 0; i < m; i++) {
    double ph = 2.0 * CYLSTAB_PI * (double)i / (double)m;
    for (size_t k = 0; k < n; k++)
      g->x[i * n + k] =
          h->x[k] + 2.0 * r * (h->q_re[k] * cos(ph) - h->q_im[k] * sin(ph));
  }
  return CYLSTAB_OK;
}
