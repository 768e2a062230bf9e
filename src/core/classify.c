/* Regime classification of a roll/sideslip time series (docs/model.md section
 * 7). */
#include "cylstab/core/classify.h"

#include "hermite_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const regime_names[CYLSTAB_REGIME_COUNT] = {
    "yaw-only", "constant-roll", "beating", "irregular",
    "diverged", "unsettled",     "rest"};

const char *cylstab_regime_name(cylstab_regime r) {
  return (int)r >= 0 && r < CYLSTAB_REGIME_COUNT ? regime_names[r] : "?";
}

int cylstab_regime_is_periodic(cylstab_regime r) {
  return r == CYLSTAB_REGIME_YAW_ONLY || r == CYLSTAB_REGIME_CONSTANT_ROLL;
}

void cylstab_classify_opts_default(cylstab_classify_opts *out) {
  memset(out, 0, sizeof *out);
  /* thresholds for a pendulum-like motion in radians, time in units of
   * 1/w0 (one pendulum period is 2 pi) */
  out->roll_amp_min = 0.05;  /* a roll below 3 degrees is no roll swing */
  out->mod_depth_min = 0.01; /* shallow beating near a torus' birth */
  /* rest: far above round-off (1e-16) and the settle_atol floor of the
   * integration error (1e-9), far below any physical oscillation (the
   * paper's gyroscope resolves ~1e-3 rad of swing) */
  out->rest_amp = 1e-6;
  out->valid_angle = 0.35; /* 20 degrees: small-angle models fail */
  out->valid_angle_max = 1.57079632679489661923; /* pi/2 */
  out->settle_window = 100.0;     /* ~15 periods of a ~6.5-unit oscillation */
  out->settle_tol = 1e-3;         /* the accuracy asked of amplitudes */
  out->settle_atol = 1e-9;        /* above integration round-off */
  out->settle_depth_tol = 2e-3;   /* a fifth of mod_depth_min */
  out->settle_depth_floor = 1e-5; /* above the integration error */
  out->settle_window_max = 800.0; /* 3 periods of a 270-unit modulation */
  out->settle_t_min = 0.0;        /* settling is detected, not assumed */
  out->settle_t_max = 20000.0;    /* transients near unstable orbits last
                                     thousands of units */
  out->env_repeat_tol = 1e-3;     /* envelope repeats: periodic motion */
  out->env_period_max = 8;        /* longest repeat looked for, in maxima */
  out->cross_hyst = 0.2;          /* midline hysteresis against noise */
  out->irregular_cv = 0.1;        /* regular modulation = beating */
  out->min_maxima = 8;            /* maxima a window needs for a verdict */
  out->diverge_bound = 10.0;      /* rad: far past any bounded swing */
}

double cylstab_classify_min_span(const cylstab_classify_opts *opts) {
  return opts->settle_t_min + 2.0 * opts->settle_window;
}

int cylstab_classify_validity(double max_angle,
                              const cylstab_classify_opts *opts) {
  if (!(max_angle <= opts->valid_angle_max))
    return 2;
  if (!(max_angle <= opts->valid_angle))
    return 1;
  return 0;
}

/* Vertex of the parabola through three points (nonuniform abscissae); the
 * middle value if the points are collinear or the vertex falls outside. */
static void parabola_peak(double t0, double x0, double t1, double x1, double t2,
                          double x2, double *tp, double *xp) {
  double d0 = (x1 - x0) / (t1 - t0), d1 = (x2 - x1) / (t2 - t1);
  double a = (d1 - d0) / (t2 - t0); /* second divided difference */
  *tp = t1;
  *xp = x1;
  if (a == 0.0)
    return;
  /* x(t) = x1 + b (t - t1) + a (t - t1)^2 with b = d0 + a (t1 - t0) */
  double b = d0 + a * (t1 - t0);
  double s = -b / (2.0 * a);
  if (t1 + s < t0 || t1 + s > t2)
    return;
  *tp = t1 + s;
  *xp = x1 + b * s + a * s * s;
}

/* Extremum of the cubic Hermite interpolant on [ta, tb] where its slope
 * changes sign (sign = +1: a maximum, slope from + to -; -1: a minimum).
 * Returns 0 and the extremum, or -1 if there is no such root. */
static int hermite_peak(double ta, double xa, double da, double tb, double xb,
                        double db, double sign, double *tp, double *xp) {
  double H = tb - ta;
  double dx = xa - xb;
  double a = 6.0 * dx + 3.0 * H * (da + db);
  double b = -6.0 * dx - H * (4.0 * da + 2.0 * db);
  double c = H * da;
  /* p'(s) = a s^2 + b s + c on [0, 1]; p'(0) = H da, p'(1) = H db */
  double s = -1.0;
  if (fabs(a) < 1e-14 * (fabs(b) + fabs(c))) {
    if (b != 0.0)
      s = -c / b;
  } else {
    double disc = b * b - 4.0 * a * c;
    if (disc < 0.0)
      disc = 0.0;
    double q = -0.5 * (b + copysign(sqrt(disc), b));
    double r1 = q / a, r2 = q != 0.0 ? c / q : -1.0;
    /* the root where the slope changes sign in the wanted direction */
    double roots[2] = {r1, r2};
    for (int k = 0; k < 2; k++) {
      double r = roots[k];
      if (!(r >= 0.0 && r <= 1.0))
        continue;
      double slope2 = 2.0 * a * r + b; /* d p'/ds at the root */
      if (sign * slope2 <= 0.0) {
        s = r;
        break;
      }
    }
  }
  if (!(s >= 0.0 && s <= 1.0))
    return -1;
  *tp = ta + s * H;
  *xp = cylstab_hermite(s, H, xa, da, xb, db);
  return 0;
}

/* Refined maximum (sign +1) or minimum (-1) near sample j. */
static void refine(const double *t, const double *x, const double *dx,
                   size_t i0, size_t i1, size_t j, double sign, double *tp,
                   double *xp) {
  *tp = t[j];
  *xp = x[j];
  if (j == i0 || j + 1 >= i1)
    return;
  if (dx != NULL) {
    size_t a = sign * dx[j] >= 0.0 ? j : j - 1;
    if (hermite_peak(t[a], x[a], dx[a], t[a + 1], x[a + 1], dx[a + 1], sign, tp,
                     xp) == 0)
      return;
  }
  double tv, xv;
  parabola_peak(t[j - 1], sign * x[j - 1], t[j], sign * x[j], t[j + 1],
                sign * x[j + 1], &tv, &xv);
  *tp = tv;
  *xp = sign * xv;
}

/* One pass over samples i0..i1-1 of x: the maxima of the complete
 * excursions above its midline m (hysteresis h), times and values into te,
 * ve (capacity cap, count returned), and the smallest refined minimum of
 * the complete excursions below it into *vmin (unchanged if none). */
static size_t excursions(const double *t, const double *x, const double *dx,
                         size_t i0, size_t i1, double m, double h, double *te,
                         double *ve, size_t cap, double *vmin) {
  int state = 0; /* 0 unknown, +-1 above/below, +-2 after the other side */
  size_t jx = i0, n = 0;
  for (size_t i = i0; i < i1; i++) {
    double u = x[i] - m;
    if (u < -h) {
      if (state == 2 && n < cap) {
        refine(t, x, dx, i0, i1, jx, 1.0, &te[n], &ve[n]);
        n++;
      }
      if (state > 0 || state == 0) {
        state = state == 0 ? -1 : -2;
        jx = i;
      } else if (x[i] < x[jx])
        jx = i;
    } else if (u > h) {
      if (state == -2) {
        double tp, v;
        refine(t, x, dx, i0, i1, jx, -1.0, &tp, &v);
        if (v < *vmin)
          *vmin = v;
      }
      if (state < 0 || state == 0) {
        state = state == 0 ? 1 : 2;
        jx = i;
      } else if (x[i] > x[jx])
        jx = i;
    }
  }
  return n;
}

static double dmax(double a, double b) { return a > b ? a : b; }

static double frequency(const double *te, size_t n) {
  if (n < 2 || !(te[n - 1] > te[0]))
    return NAN;
  return (double)(n - 1) / (te[n - 1] - te[0]);
}

/* Envelope analysis: repeat period, refined extremes, modulation. */
static void envelope(const double *te, const double *ve, size_t n, double mid,
                     const cylstab_classify_opts *o, cylstab_window_stats *s) {
  size_t imax = 0, imin = 0;
  for (size_t i = 1; i < n; i++) {
    if (ve[i] > ve[imax])
      imax = i;
    if (ve[i] < ve[imin])
      imin = i;
  }
  s->env_max = ve[imax];
  s->env_min = ve[imin];
  s->env_period = 0;
  double tol = o->env_repeat_tol * s->roll_amp;
  for (long p = 1; p <= o->env_period_max && (size_t)(3 * p) <= n; p++) {
    double worst = 0.0;
    for (size_t i = 0; i + (size_t)p < n; i++)
      worst = fmax(worst, fabs(ve[i + (size_t)p] - ve[i]));
    if (worst <= tol) {
      s->env_period = p;
      break;
    }
  }
  if (s->env_period == 0) {
    /* a smoothly modulated envelope: its extremes lie between maxima */
    double tp;
    if (imax > 0 && imax + 1 < n)
      parabola_peak(te[imax - 1], ve[imax - 1], te[imax], ve[imax],
                    te[imax + 1], ve[imax + 1], &tp, &s->env_max);
    if (imin > 0 && imin + 1 < n) {
      double v;
      parabola_peak(te[imin - 1], -ve[imin - 1], te[imin], -ve[imin],
                    te[imin + 1], -ve[imin + 1], &tp, &v);
      s->env_min = -v;
    }
  }
  /* envelope heights above the midline of gamma (= the maxima themselves
   * for a roll symmetric about 0, the definition of docs/regimes.md) */
  double sum = s->env_max + s->env_min - 2.0 * mid;
  s->mod_depth = sum > 0.0 ? (s->env_max - s->env_min) / sum : 0.0;
  s->mod_period = 0.0;
  s->mod_cv = 0.0;
  if (s->env_period != 0)
    return;
  /* upward crossings of the envelope through its midline */
  double m = 0.5 * (s->env_max + s->env_min);
  double h = o->cross_hyst * 0.5 * (s->env_max - s->env_min);
  int state = 0;
  double tc_prev = NAN, sum_dt = 0.0, sum_dt2 = 0.0;
  size_t n_dt = 0;
  for (size_t i = 1; i < n; i++) {
    if (ve[i] < m - h)
      state = -1;
    else if (ve[i] > m + h && state == -1) {
      state = 1;
      /* last crossing of m before i, by linear interpolation */
      size_t k = i;
      while (k > 0 && ve[k - 1] >= m)
        k--;
      double tc = te[k];
      if (k > 0)
        tc = te[k - 1] +
             (m - ve[k - 1]) / (ve[k] - ve[k - 1]) * (te[k] - te[k - 1]);
      if (!isnan(tc_prev)) {
        double d = tc - tc_prev;
        sum_dt += d;
        sum_dt2 += d * d;
        n_dt++;
      }
      tc_prev = tc;
    }
  }
  if (n_dt >= 2) {
    double mean = sum_dt / (double)n_dt;
    double var = sum_dt2 / (double)n_dt - mean * mean;
    s->mod_period = mean;
    s->mod_cv = var > 0.0 ? sqrt(var) / mean : 0.0;
  }
}

/* The steps of the decision of cylstab_classify_window that read
 * mod_depth_min. */
static cylstab_regime depth_verdict(const cylstab_window_stats *w,
                                    const cylstab_classify_opts *opts,
                                    double depth_min) {
  if (w->env_period != 0 || w->mod_depth < depth_min)
    return CYLSTAB_REGIME_CONSTANT_ROLL;
  if (w->mod_period == 0.0)
    return CYLSTAB_REGIME_UNSETTLED;
  return w->mod_cv < opts->irregular_cv ? CYLSTAB_REGIME_BEATING
                                        : CYLSTAB_REGIME_IRREGULAR;
}

int cylstab_classify_window(const cylstab_series *s, size_t i0, size_t i1,
                            const cylstab_classify_opts *opts,
                            cylstab_window_stats *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  if (i1 > s->n || i1 < i0 + 3)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "classify", 0,
                            "a window needs at least 3 samples (got %zu)",
                            i1 > i0 ? i1 - i0 : (size_t)0);
  out->t0 = s->t[i0];
  out->t1 = s->t[i1 - 1];
  out->finite = 1;
  out->regime = CYLSTAB_REGIME_UNSETTLED;
  out->roll_freq = out->yaw_freq = NAN;
  double gmin = INFINITY, gmax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
  double amax = 0.0;
  for (size_t i = i0; i < i1; i++) {
    double g = s->gamma[i], b = s->beta[i];
    double th = s->theta != NULL ? s->theta[i] : 0.0;
    if (!isfinite(g + b + th + s->t[i])) {
      out->finite = 0;
      out->max_angle = INFINITY;
      return CYLSTAB_OK;
    }
    if (i > i0 && !(s->t[i] > s->t[i - 1]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "classify", 0,
                              "time must increase (t[%zu] = %.10g after "
                              "%.10g)",
                              i, s->t[i], s->t[i - 1]);
    /* finite here: plain comparisons (fmin/fmax are library calls) */
    if (g < gmin)
      gmin = g;
    if (g > gmax)
      gmax = g;
    if (b < bmin)
      bmin = b;
    if (b > bmax)
      bmax = b;
    amax = dmax(amax, dmax(fabs(g), dmax(fabs(b), fabs(th))));
  }
  out->max_angle = amax;
  out->roll_amp = 0.5 * (gmax - gmin);
  out->yaw_amp = 0.5 * (bmax - bmin);
  size_t cap = i1 - i0;
  double *buf = malloc(2 * cap * sizeof *buf);
  if (buf == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "classify", 0,
                            "out of memory");
  double *te = buf, *ve = buf + cap;
  /* amplitudes from the extrema refined between samples (a sampled peak
   * is low by up to A (w h)^2 / 8) */
  double bm = 0.5 * (bmax + bmin), bh = opts->cross_hyst * out->yaw_amp;
  double gm = 0.5 * (gmax + gmin), gh = opts->cross_hyst * out->roll_amp;
  size_t nb =
      excursions(s->t, s->beta, s->dbeta, i0, i1, bm, bh, te, ve, cap, &bmin);
  for (size_t i = 0; i < nb; i++)
    bmax = dmax(bmax, ve[i]);
  out->yaw_amp = 0.5 * (bmax - bmin);
  out->yaw_freq = frequency(te, nb);
  size_t ng =
      excursions(s->t, s->gamma, s->dgamma, i0, i1, gm, gh, te, ve, cap, &gmin);
  for (size_t i = 0; i < ng; i++)
    gmax = dmax(gmax, ve[i]);
  out->roll_amp = 0.5 * (gmax - gmin);
  out->max_angle = dmax(out->max_angle, dmax(dmax(fabs(gmax), fabs(gmin)),
                                             dmax(fabs(bmax), fabs(bmin))));
  out->n_roll_max = ng;
  out->roll_freq = frequency(te, ng);
  out->env_max = out->env_min = NAN;
  out->mod_depth = NAN;
  if (ng >= 2)
    envelope(te, ve, ng, gm, opts, out);
  free(buf);
  if (out->roll_amp < opts->rest_amp && out->yaw_amp < opts->rest_amp)
    out->regime = CYLSTAB_REGIME_REST;
  else if (out->roll_amp < opts->roll_amp_min)
    out->regime = CYLSTAB_REGIME_YAW_ONLY;
  else if (ng < (size_t)opts->min_maxima)
    out->regime = CYLSTAB_REGIME_UNSETTLED; /* undecided: too few maxima */
  else /* unsettled there: too few modulation periods */
    out->regime = depth_verdict(out, opts, opts->mod_depth_min);
  return CYLSTAB_OK;
}

cylstab_regime cylstab_classify_rejudge(const cylstab_classification *c,
                                        const cylstab_classify_opts *opts,
                                        double depth_min) {
  cylstab_regime r = c->regime;
  const cylstab_window_stats *w = &c->stats;
  /* a settled verdict reached through the depth steps: the deciding
   * window's own provisional verdict is that verdict (an unsettled one
   * there is "too few modulation periods", not the time limit) */
  int from_depth =
      (r == CYLSTAB_REGIME_CONSTANT_ROLL || r == CYLSTAB_REGIME_BEATING ||
       r == CYLSTAB_REGIME_IRREGULAR) &&
      w->regime == r &&
      !(w->roll_amp < opts->rest_amp && w->yaw_amp < opts->rest_amp) &&
      !(w->roll_amp < opts->roll_amp_min) &&
      !(w->n_roll_max < (size_t)opts->min_maxima);
  if (!from_depth)
    return r;
  return depth_verdict(w, opts, depth_min);
}

static int close_to(double a, double b, const cylstab_classify_opts *o) {
  if (isnan(a) && isnan(b))
    return 1;
  return fabs(a - b) <= o->settle_tol * fmax(fabs(a), fabs(b)) + o->settle_atol;
}

int cylstab_classify_agree(const cylstab_window_stats *a,
                           const cylstab_window_stats *b,
                           const cylstab_classify_opts *o) {
  if (!a->finite || !b->finite || a->regime != b->regime ||
      a->regime == CYLSTAB_REGIME_UNSETTLED)
    return 0;
  /* at rest: settled unless the amplitudes grow (no absolute floor: a
   * motion growing from round-off leaves an unstable equilibrium) */
  if (a->regime == CYLSTAB_REGIME_REST)
    return b->roll_amp <= a->roll_amp * (1.0 + o->settle_tol) &&
           b->yaw_amp <= a->yaw_amp * (1.0 + o->settle_tol);
  if (!close_to(a->roll_amp, b->roll_amp, o) ||
      !close_to(a->yaw_amp, b->yaw_amp, o))
    return 0;
  /* a periodic envelope: any residual modulation must not grow (a start
   * close to an orbit that has just lost stability lingers there with a
   * slowly growing modulation, which the amplitudes alone do not show) */
  if (cylstab_regime_is_periodic(a->regime) &&
      b->mod_depth > o->settle_depth_floor && b->mod_depth > a->mod_depth)
    return 0;
  /* a yaw-only motion is judged on its roll envelope too once that carries
   * a residual modulation: its half peak-to-peak can stay put while the
   * roll maxima still move (a drifting midline, a modulation that grows
   * unevenly next to an orbit that has lost stability) */
  if (a->regime == CYLSTAB_REGIME_YAW_ONLY &&
      !(b->mod_depth > o->settle_depth_floor))
    return 1; /* NaN: no roll maxima at all (a roll exactly zero) */
  if (!close_to(a->env_max, b->env_max, o) ||
      !close_to(a->env_min, b->env_min, o))
    return 0;
  return fabs(a->mod_depth - b->mod_depth) <= o->settle_depth_tol;
}

/* First index with t[i] >= t0 (binary search; n if none). */
static size_t lower_index(const double *t, size_t n, double t0) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (t[mid] < t0)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

void cylstab_settle_init(cylstab_settle *s, const cylstab_classify_opts *opts,
                         double window_max) {
  memset(s, 0, sizeof *s);
  s->window = opts->settle_window;
  s->window_max = fmax(window_max, s->window);
  s->result.regime = CYLSTAB_REGIME_UNSETTLED;
  s->result.settle_time = NAN;
}

int cylstab_settle_push(cylstab_settle *s, const cylstab_window_stats *w,
                        const cylstab_classify_opts *opts) {
  s->result.stats = *w;
  if (!w->finite || !(w->max_angle <= opts->diverge_bound)) {
    s->result.regime = CYLSTAB_REGIME_DIVERGED;
    s->result.settle_time = w->t0;
    s->result.max_angle = w->max_angle;
    s->result.valid = 2;
    return 1;
  }
  s->pushed++;
  int agree = s->have_prev && cylstab_classify_agree(&s->prev, w, opts);
  /* The first window of a run also holds the decay of the fast transient
   * that the start (a change of speed) sets off, which can make its
   * modulation depth larger than the next window's while the modulation
   * itself grows: against it, a residual modulation above the floor
   * proves nothing, and the next pair decides. */
  int periodic = cylstab_regime_is_periodic(w->regime);
  if (agree && periodic && s->pushed == 2 &&
      w->mod_depth > opts->settle_depth_floor)
    agree = 0;
  if (agree) {
    s->result.regime = w->regime;
    s->result.settle_time = w->t0;
    s->result.max_angle = w->max_angle;
    s->result.valid = cylstab_classify_validity(w->max_angle, opts);
    return 1;
  }
  int irregular = w->regime == CYLSTAB_REGIME_IRREGULAR;
  if (w->regime == CYLSTAB_REGIME_UNSETTLED && w->roll_amp > 0.0 &&
      2.0 * s->window <= s->window_max) {
    s->window *= 2.0; /* undecided: too short for the modulation */
    s->have_prev = 0;
    s->prev_irregular = 0;
    return 0;
  }
  s->result.regime = irregular && s->prev_irregular ? CYLSTAB_REGIME_IRREGULAR
                                                    : CYLSTAB_REGIME_UNSETTLED;
  s->result.settle_time = irregular && s->prev_irregular ? w->t0 : NAN;
  s->prev = *w;
  s->have_prev = 1;
  s->prev_irregular = irregular;
  return 0;
}

void cylstab_settle_finish(cylstab_settle *s,
                           const cylstab_classify_opts *opts) {
  if (s->result.regime != CYLSTAB_REGIME_IRREGULAR) {
    s->result.regime = CYLSTAB_REGIME_UNSETTLED;
    s->result.settle_time = NAN;
  }
  s->result.max_angle = s->result.stats.max_angle;
  s->result.valid = cylstab_classify_validity(s->result.max_angle, opts);
}

int cylstab_classify_series(const cylstab_series *s,
                            const cylstab_classify_opts *opts,
                            cylstab_classification *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  out->regime = CYLSTAB_REGIME_UNSETTLED;
  out->settle_time = NAN;
  if (s == NULL || s->n < 3 || s->t == NULL || s->gamma == NULL ||
      s->beta == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "classify", 0,
                            "a series needs t, gamma, beta and at least 3 "
                            "samples");
  if (!(opts->settle_window > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "classify", 0,
                            "settle_window must be > 0");
  /* divergence anywhere in the series */
  for (size_t i = 0; i < s->n; i++) {
    double th = s->theta != NULL ? s->theta[i] : 0.0;
    double a = fmax(fabs(s->gamma[i]), fmax(fabs(s->beta[i]), fabs(th)));
    if (!(a <= opts->diverge_bound)) {
      out->regime = CYLSTAB_REGIME_DIVERGED;
      out->max_angle = a;
      out->valid = 2;
      out->settle_time = s->t[i];
      return CYLSTAB_OK;
    }
  }
  double t_first = s->t[0];
  double t_end = fmin(s->t[s->n - 1], t_first + opts->settle_t_max);
  double ts = t_first + opts->settle_t_min;
  cylstab_settle set;
  cylstab_settle_init(&set, opts,
                      fmin(opts->settle_window_max, 0.25 * (t_end - t_first)));
  while (ts + set.window <= t_end * (1.0 + 1e-12)) {
    double W = set.window;
    size_t i0 = lower_index(s->t, s->n, ts);
    size_t i1 = lower_index(s->t, s->n, ts + W);
    if (i1 < s->n && s->t[i1] <= ts + W)
      i1++;
    if (i1 < i0 + 3)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "classify", 0,
                              "window [%.6g, %.6g] holds fewer than 3 samples",
                              ts, ts + W);
    cylstab_window_stats cur;
    int st = cylstab_classify_window(s, i0, i1, opts, &cur, diag);
    if (st != CYLSTAB_OK)
      return st;
    ts += W;
    if (cylstab_settle_push(&set, &cur, opts)) {
      *out = set.result;
      return CYLSTAB_OK;
    }
  }
  cylstab_settle_finish(&set, opts);
  *out = set.result;
  return CYLSTAB_OK;
}
