/* The misfit of one candidate parameter set against a target (fit.h):
 * the map's sweeps over the target's speeds, the band edges located where
 * they are local bifurcations (NS by the continuation's Newton location,
 * Hopf by the Hopf refinement), the amplitudes of the settled motion. */
#include "cylstab/cylinder/fit.h"

#include "cylstab/core/continuation.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"
#include "cylstab/cylinder/rates.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
/* the rate amplitudes as the regime verb and the paper's record: 120 s
 * sampled at the GY-521's 0.017 s */
#define RATE_SPAN_S 120.0
#define RATE_DT_S 0.017
/* grid speeds the NS continuation reaches past the bracket on the side it
 * may lie (the map calls a torus beating only once its modulation is
 * mod_depth_min deep, so the NS point may be below the last constant-roll
 * speed) and on the other side */
#define NS_REACH_FAR 3.0
#define NS_REACH_NEAR 1.0

const char *cylstab_fit_how_name(int how) {
  switch (how) {
  case CYLSTAB_FIT_HOW_NS:
    return "ns";
  case CYLSTAB_FIT_HOW_HOPF:
    return "hopf";
  case CYLSTAB_FIT_HOW_THRESHOLD:
    return "threshold";
  case CYLSTAB_FIT_HOW_GRID:
    return "grid";
  default:
    return "none";
  }
}

double cylstab_fit_unscale(const cylstab_fit_free *f, double u) {
  u = fmin(1.0, fmax(0.0, u));
  if (u <= 0.0 || u >= 1.0)
    return u <= 0.0 ? f->lo : f->hi;
  double x = f->log_scale ? exp(log(f->lo) + u * (log(f->hi) - log(f->lo)))
                          : f->lo + u * (f->hi - f->lo);
  /* at 15 digits, so that a decimal start comes back as itself (delta =
   * 88 was evaluated and written as 88.00000000000003) */
  return fmin(f->hi, fmax(f->lo, cylstab_round15(x)));
}

double cylstab_fit_scale(const cylstab_fit_free *f, double v) {
  double u = f->log_scale ? (log(v) - log(f->lo)) / (log(f->hi) - log(f->lo))
                          : (v - f->lo) / (f->hi - f->lo);
  return fmin(1.0, fmax(0.0, u));
}

int cylstab_fit_params(const cylstab_fit_target *t, const cylstab_params *base,
                       const double *x, cylstab_params *out,
                       cylstab_diag *diag) {
  *out = *base;
  for (size_t i = 0; i < t->n_free; i++) {
    int st = cylstab_params_set_number(out, t->free[i].key, x[i], diag);
    if (st != CYLSTAB_OK)
      return st;
  }
  return cylstab_params_validate(out, diag);
}

/* The regime a grid speed counts as under the paper's rules: a roll
 * regime off the pendulum band, or below roll_amp_min, is the yaw
 * oscillation's forced side effect (yaw-only); rest stays rest. */
static cylstab_regime effective(const cylstab_map_point *pt,
                                const cylstab_params *p, int *forced) {
  cylstab_regime r = pt->c.regime;
  *forced = 0;
  if (r == CYLSTAB_REGIME_CONSTANT_ROLL || r == CYLSTAB_REGIME_BEATING) {
    double f = pt->c.stats.roll_freq * 2.0 * PI;
    if (!(pt->c.stats.roll_amp >= p->roll_amp_min) || !(f >= p->pendulum_lo) ||
        !(f <= p->pendulum_hi)) {
      *forced = 1;
      return CYLSTAB_REGIME_YAW_ONLY;
    }
  }
  return r;
}

typedef struct sweep_view {
  const cylstab_map_point *pts;
  cylstab_regime *eff;
  int *forced;
} sweep_view;

static size_t nearest(const cylstab_map *map, const cylstab_map_point *pts,
                      double nu) {
  size_t best = 0;
  for (size_t i = 1; i < map->n_nu; i++)
    if (fabs(pts[i].nu - nu) < fabs(pts[best].nu - nu))
      best = i;
  return best;
}

static void appendf(char *buf, size_t len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void appendf(char *buf, size_t len, const char *fmt, ...) {
  size_t pos = strlen(buf);
  if (pos + 1 >= len)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf + pos, len - pos, fmt, ap);
  va_end(ap);
}

/* "constant-roll" or "yaw-only (constant-roll at 2.1 w0: forced)" */
static void regime_words(const sweep_view *v, size_t i, char *buf, size_t len) {
  const cylstab_map_point *pt = &v->pts[i];
  if (v->forced[i])
    snprintf(buf, len, "yaw-only (%s, roll %.3g rad at %.3g w0: forced)",
             cylstab_regime_name(pt->c.regime), pt->c.stats.roll_amp,
             pt->c.stats.roll_freq * 2.0 * PI);
  else
    snprintf(buf, len, "%s", cylstab_regime_name(v->eff[i]));
}

/* Runs of equal effective regime over [i0, i1] of a sweep. */
static void runs_words(const sweep_view *v, size_t i0, size_t i1, char *buf,
                       size_t len) {
  buf[0] = '\0';
  size_t s = i0;
  for (size_t i = i0; i <= i1; i++) {
    if (i < i1 && v->eff[i + 1] == v->eff[s])
      continue;
    char a[32], b[32];
    cylstab_format_double(v->pts[s].nu, a, sizeof a);
    cylstab_format_double(v->pts[i].nu, b, sizeof b);
    if (s == i)
      appendf(buf, len, "%s%s %s", s == i0 ? "" : ", ",
              cylstab_regime_name(v->eff[s]), a);
    else
      appendf(buf, len, "%s%s %s-%s", s == i0 ? "" : ", ",
              cylstab_regime_name(v->eff[s]), a, b);
    s = i + 1;
  }
}

/* ---- edges ---- */

/* The NS point of the branch of periodic orbits in the bracket [i, i+1]
 * of the up sweep (cr_below: constant-roll at i, beating at i+1; else
 * beating at i, constant-roll at i+1). The orbit is solved from the
 * settled state of the constant-roll end and continued across the
 * bracket; the NS point nearest the bracket's middle is taken. */
static int locate_ns(const cylstab_model *m, const cylstab_params *p,
                     const cylstab_map_point *pts, size_t n, size_t i,
                     int cr_below, double step, double *nu_out, char *why,
                     size_t why_len) {
  size_t j = cr_below ? i : i + 1;
  const cylstab_map_point *pt = &pts[j];
  double nu = pt->nu;
  const cylstab_window_stats *ws = &pt->c.stats;
  cylstab_periodic_opts po;
  cylstab_periodic_opts_from_params(p, &po);
  cylstab_ode ode;
  cylstab_model_ode(m, nu, &ode);
  cylstab_shooter *sh = NULL;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_shooter_create(&ode, &po, &sh, &d);
  cylstab_orbit *orb = malloc(sizeof *orb);
  if (orb == NULL)
    st = CYLSTAB_ERR_NOMEM;
  int solved = 0;
  if (st == CYLSTAB_OK && ws->env_period == 1 && ws->roll_freq > 0.0) {
    st = cylstab_periodic_guess_point(sh, nu, pt->y_end, 1.0 / ws->roll_freq,
                                      orb, &d);
    if (st == CYLSTAB_OK)
      st = cylstab_periodic_solve(sh, orb, &d);
    solved = st == CYLSTAB_OK;
    if (st != CYLSTAB_ERR_NOMEM)
      st = CYLSTAB_OK;
  }
  if (st == CYLSTAB_OK && !solved) {
    cylstab_diag_clear(&d);
    st = cylstab_periodic_guess_sim(sh, nu, pt->y_end, orb, &d);
    if (st == CYLSTAB_OK)
      st = cylstab_periodic_solve(sh, orb, &d);
  }
  if (st != CYLSTAB_OK) {
    snprintf(why, why_len, "no orbit at nu = %.6g: %.120s", nu, d.message);
    free(orb);
    cylstab_shooter_free(sh);
    return st == CYLSTAB_ERR_NOMEM ? st : CYLSTAB_ERR_NOCONV;
  }
  double a = pts[i].nu, b = pts[i + 1 < n ? i + 1 : i].nu;
  double lo = cr_below ? a - NS_REACH_FAR * step : a - NS_REACH_NEAR * step;
  double hi = cr_below ? b + NS_REACH_NEAR * step : b + NS_REACH_FAR * step;
  lo = fmax(lo, 0.5 * step);
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(p, lo, hi, &co);
  /* from the constant-roll end towards the beating end while the orbit is
   * stable there; away from it when the orbit has already lost stability
   * (a modulation still below mod_depth_min) */
  int towards = cr_below ? +1 : -1;
  co.direction = orb->stable ? towards : -towards;
  cylstab_branch br;
  st = cylstab_continue(sh, orb, &co, &br, &d);
  double best = NAN, mid = 0.5 * (a + b);
  for (size_t k = 0; st == CYLSTAB_OK && k < br.n; k++) {
    const cylstab_cont_point *q = &br.pts[k];
    if (q->type != CYLSTAB_PT_NS || !q->located)
      continue;
    if (!isfinite(best) || fabs(q->orbit.p - mid) < fabs(best - mid))
      best = q->orbit.p;
  }
  if (st == CYLSTAB_OK && !isfinite(best))
    snprintf(why, why_len,
             "no NS point on the branch from nu = %.6g over %.6g-%.6g "
             "(%s)",
             nu, lo, hi, br.end_reason[co.direction > 0 ? 1 : 0]);
  else if (st != CYLSTAB_OK)
    snprintf(why, why_len, "continuation from nu = %.6g: %.120s", nu,
             d.message);
  cylstab_branch_free(&br);
  free(orb);
  cylstab_shooter_free(sh);
  if (st != CYLSTAB_OK)
    return st == CYLSTAB_ERR_NOMEM ? st : CYLSTAB_ERR_NOCONV;
  if (!isfinite(best))
    return CYLSTAB_ERR_NOCONV;
  *nu_out = best;
  return CYLSTAB_OK;
}

/* The Hopf point of the trivial equilibrium in [a, b]. */
static int locate_hopf(const cylstab_model *m, const cylstab_params *p,
                       double a, double b, double *nu_out, char *why,
                       size_t why_len) {
  cylstab_ode ode;
  cylstab_model_ode(m, a, &ode);
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_from_params(p, &ho);
  double x0[CYLSTAB_NSTATE];
  cylstab_model_trivial_state(m, a, x0);
  cylstab_hopf_point h[4];
  size_t found = 0;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st =
      cylstab_hopf_scan(&ode, a, b, 3, NULL, NULL, x0, &ho, h, 4, &found, &d);
  if (st != CYLSTAB_OK || found == 0) {
    snprintf(why, why_len, "no Hopf point in %.6g-%.6g%s%.120s", a, b,
             st != CYLSTAB_OK ? ": " : "", st != CYLSTAB_OK ? d.message : "");
    return st == CYLSTAB_ERR_NOMEM ? st : CYLSTAB_ERR_NOCONV;
  }
  double mid = 0.5 * (a + b), best = h[0].p;
  for (size_t k = 1; k < found && k < 4; k++)
    if (fabs(h[k].p - mid) < fabs(best - mid))
      best = h[k].p;
  *nu_out = best;
  return CYLSTAB_OK;
}

/* yaw-only <-> constant-roll: where the roll amplitude crosses
 * roll_amp_min, or the roll frequency a band end, interpolated linearly. */
static double threshold_cross(const cylstab_map_point *pa,
                              const cylstab_map_point *pb,
                              const cylstab_params *p, int *found) {
  double A0 = pa->c.stats.roll_amp, A1 = pb->c.stats.roll_amp;
  double f0 = pa->c.stats.roll_freq * 2.0 * PI,
         f1 = pb->c.stats.roll_freq * 2.0 * PI;
  double s = NAN;
  double lim[3] = {p->roll_amp_min, p->pendulum_lo, p->pendulum_hi};
  double u0[3] = {A0, f0, f0}, u1[3] = {A1, f1, f1};
  for (int k = 0; k < 3 && !isfinite(s); k++)
    if (isfinite(u0[k]) && isfinite(u1[k]) && u0[k] != u1[k] &&
        (u0[k] - lim[k]) * (u1[k] - lim[k]) <= 0.0)
      s = (lim[k] - u0[k]) / (u1[k] - u0[k]);
  *found = isfinite(s);
  if (!isfinite(s))
    s = 0.5;
  return pa->nu + s * (pb->nu - pa->nu);
}

/* ---- the evaluation ---- */

static int in_bounds(const cylstab_fit_target *t, const double *x) {
  for (size_t i = 0; i < t->n_free; i++) {
    double w = 1e-12 * fmax(1.0, fabs(t->free[i].hi - t->free[i].lo));
    if (!(x[i] >= t->free[i].lo - w && x[i] <= t->free[i].hi + w))
      return 0;
  }
  return 1;
}

static void fail_all(const cylstab_fit_target *t, double r_none,
                     cylstab_fit_eval *out, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static void fail_all(const cylstab_fit_target *t, double r_none,
                     cylstab_fit_eval *out, const char *fmt, ...) {
  out->failed = 1;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(out->note, sizeof out->note, fmt, ap);
  va_end(ap);
  out->misfit = 0.0;
  out->met = 0;
  out->reproduced = 0;
  for (size_t k = 0; k < t->n_obs; k++) {
    cylstab_fit_got *g = &out->obs[k];
    g->ok = 0;
    g->got = NAN;
    g->how = CYLSTAB_FIT_HOW_NONE;
    g->residual = t->obs[k].kind == CYLSTAB_FIT_AMP ? 1.0 / t->amp_tol : r_none;
    snprintf(g->text, sizeof g->text, "not evaluated: %.150s", out->note);
    out->misfit += t->obs[k].weight * g->residual * g->residual;
  }
}

static void eval_regime(const cylstab_fit_target *t, const cylstab_fit_obs *o,
                        const cylstab_map *map, const sweep_view *up,
                        const sweep_view *dn, double r_none,
                        cylstab_fit_got *g) {
  size_t n = map->n_nu, i0, i1;
  double tol = 1e-9 + 1e-6 * t->step;
  if (o->nu_a == o->nu_b) {
    i0 = i1 = nearest(map, up->pts, o->nu_a);
  } else {
    i0 = n;
    i1 = 0;
    for (size_t i = 0; i < n; i++)
      if (up->pts[i].nu >= o->nu_a - tol && up->pts[i].nu <= o->nu_b + tol) {
        if (i0 == n)
          i0 = i;
        i1 = i;
      }
    if (i0 == n) /* narrower than a grid step: its nearest speed */
      i0 = i1 = nearest(map, up->pts, 0.5 * (o->nu_a + o->nu_b));
  }
  double sum = 0.0;
  size_t met = 0, count = 0;
  for (size_t j = i0; j <= i1; j++) {
    count++;
    int shows_j = up->eff[j] == o->regime || (dn && dn->eff[j] == o->regime);
    if (shows_j) {
      met++;
      continue;
    }
    double d = INFINITY;
    for (size_t i = 0; i < n; i++)
      if (up->eff[i] == o->regime || (dn && dn->eff[i] == o->regime))
        d = fmin(d, fabs(up->pts[i].nu - up->pts[j].nu));
    double r = isfinite(d) ? d / t->nu_scale : r_none;
    sum += r * r;
  }
  g->got = (double)met / (double)count;
  g->ok = met == count;
  g->residual = sqrt(sum / (double)count);
  g->how = CYLSTAB_FIT_HOW_NONE;
  char w[160];
  if (i0 == i1) {
    regime_words(up, i0, w, sizeof w);
    snprintf(g->text, sizeof g->text, "%s", w);
    if (dn && dn->eff[i0] != up->eff[i0]) {
      regime_words(dn, i0, w, sizeof w);
      appendf(g->text, sizeof g->text, "; down sweep: %s", w);
    }
  } else {
    runs_words(up, i0, i1, g->text, sizeof g->text);
    if (dn) {
      int differ = 0;
      for (size_t j = i0; j <= i1; j++)
        differ |= dn->eff[j] != up->eff[j];
      if (differ) {
        runs_words(dn, i0, i1, w, sizeof w);
        appendf(g->text, sizeof g->text, "; down sweep: %s", w);
      }
    }
  }
}

static int eval_edge(const cylstab_fit_target *t, const cylstab_fit_obs *o,
                     const cylstab_model *m, const cylstab_params *p,
                     const cylstab_map *map, const sweep_view *up,
                     double r_none, cylstab_fit_got *g) {
  size_t n = map->n_nu, best = n;
  for (size_t i = 0; i + 1 < n; i++)
    if (up->eff[i] == o->regime && up->eff[i + 1] == o->regime_hi) {
      double mid = 0.5 * (up->pts[i].nu + up->pts[i + 1].nu);
      if (best == n ||
          fabs(mid - o->value) <
              fabs(0.5 * (up->pts[best].nu + up->pts[best + 1].nu) - o->value))
        best = i;
    }
  if (best == n) {
    g->got = NAN;
    g->ok = 0;
    g->residual = r_none;
    g->how = CYLSTAB_FIT_HOW_NONE;
    char a[32], b[32];
    cylstab_format_double(up->pts[0].nu, a, sizeof a);
    cylstab_format_double(up->pts[n - 1].nu, b, sizeof b);
    snprintf(g->text, sizeof g->text, "no %s -> %s on the up sweep over %s-%s",
             cylstab_regime_name(o->regime), cylstab_regime_name(o->regime_hi),
             a, b);
    return CYLSTAB_OK;
  }
  const cylstab_map_point *pa = &up->pts[best], *pb = &up->pts[best + 1];
  double nu = 0.5 * (pa->nu + pb->nu);
  int how = CYLSTAB_FIT_HOW_GRID;
  char why[240] = "";
  cylstab_regime lo_r = o->regime, hi_r = o->regime_hi;
  int st = CYLSTAB_OK;
  int exact = fabs(nu - o->value) <= t->edge_exact;
  const cylstab_regime cr = CYLSTAB_REGIME_CONSTANT_ROLL,
                       bt = CYLSTAB_REGIME_BEATING, rs = CYLSTAB_REGIME_REST,
                       yw = CYLSTAB_REGIME_YAW_ONLY;
  int ns_pair = (lo_r == cr && hi_r == bt) || (lo_r == bt && hi_r == cr);
  int hopf_pair = (lo_r == rs && hi_r == yw) || (lo_r == yw && hi_r == rs);
  int thr_pair = (lo_r == yw && hi_r == cr) || (lo_r == cr && hi_r == yw);
  double v;
  if ((ns_pair || hopf_pair) && !exact)
    snprintf(why, sizeof why, "not solved: more than edge_exact = %g off",
             t->edge_exact);
  else if (ns_pair) {
    st = locate_ns(m, p, up->pts, n, best, lo_r == cr, t->step, &v, why,
                   sizeof why);
    if (st == CYLSTAB_OK) {
      nu = v;
      how = CYLSTAB_FIT_HOW_NS;
    }
  } else if (hopf_pair) {
    st = locate_hopf(m, p, pa->nu, pb->nu, &v, why, sizeof why);
    if (st == CYLSTAB_OK) {
      nu = v;
      how = CYLSTAB_FIT_HOW_HOPF;
    }
  } else if (thr_pair) {
    int found;
    v = threshold_cross(pa, pb, p, &found);
    if (found) {
      nu = v;
      how = CYLSTAB_FIT_HOW_THRESHOLD;
    }
  }
  if (st == CYLSTAB_ERR_NOMEM)
    return st;
  g->got = nu;
  g->how = how;
  g->residual = (nu - o->value) / t->nu_scale;
  g->ok = fabs(nu - o->value) <= t->edge_tol;
  char a[32], b[32], c[32];
  cylstab_format_double(nu, c, sizeof c);
  cylstab_format_double(pa->nu, a, sizeof a);
  cylstab_format_double(pb->nu, b, sizeof b);
  snprintf(g->text, sizeof g->text, "%s at %s (%s; map %s %s, %s %s)",
           how == CYLSTAB_FIT_HOW_NS          ? "NS point"
           : how == CYLSTAB_FIT_HOW_HOPF      ? "Hopf point"
           : how == CYLSTAB_FIT_HOW_THRESHOLD ? "threshold"
                                              : "bracket middle",
           c,
           how == CYLSTAB_FIT_HOW_NS || how == CYLSTAB_FIT_HOW_HOPF ? "Newton"
           : how == CYLSTAB_FIT_HOW_THRESHOLD ? "interpolated"
                                              : "grid",
           cylstab_regime_name(o->regime), a, cylstab_regime_name(o->regime_hi),
           b);
  if (why[0])
    appendf(g->text, sizeof g->text, ": %s", why);
  return CYLSTAB_OK;
}

/* The amplitude of observation o at one grid point pt into *v (NaN, why
 * filled, when there is none). */
static int amp_at(const cylstab_fit_obs *o, const cylstab_model *m,
                  const cylstab_params *p, const cylstab_map_point *pt,
                  double *v, char *why, size_t why_len) {
  *v = NAN;
  if (pt->c.regime == CYLSTAB_REGIME_DIVERGED)
    snprintf(why, why_len, "the motion diverged");
  else if (o->amp == CYLSTAB_FIT_ROLL_AMP)
    *v = pt->c.stats.roll_amp;
  else if (o->amp == CYLSTAB_FIT_YAW_AMP)
    *v = pt->c.stats.yaw_amp;
  else if (o->amp == CYLSTAB_FIT_MOD_DEPTH) {
    *v = pt->c.stats.mod_depth;
    if (!isfinite(*v))
      snprintf(why, why_len, "the roll has no envelope (%s)",
               cylstab_regime_name(pt->c.regime));
  } else {
    cylstab_integrate_opts io;
    cylstab_integrate_opts_from_params(p, &io);
    size_t ns = (size_t)ceil(RATE_SPAN_S / RATE_DT_S) + 1;
    cylstab_trajectory tr;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    int st = cylstab_trajectory_sample(m, pt->nu, pt->y_end, ns, RATE_DT_S, &io,
                                       &tr, &d);
    cylstab_rate_lines rl;
    cylstab_spectrum_opts so;
    cylstab_spectrum_opts_default(&so);
    if (st == CYLSTAB_OK) {
      st = cylstab_rate_lines_of(tr.w, tr.n, tr.dt_s, &so, &rl, &d);
      cylstab_trajectory_free(&tr);
    }
    if (st == CYLSTAB_ERR_NOMEM)
      return st;
    if (st == CYLSTAB_OK)
      *v = o->amp == CYLSTAB_FIT_ROLL_RATE_AMP ? rl.roll_rate_amp
                                               : rl.yaw_rate_amp;
    else
      snprintf(why, why_len, "rates: %.140s", d.message);
  }
  return CYLSTAB_OK;
}

/* An amplitude at the observed speed: at the grid speed when it is one,
 * else interpolated linearly between the two grid speeds around it when
 * both show the same regime (an amplitude read at the nearest grid speed,
 * 1.994 for 2.0, put the truth itself at a residual of -0.108); across a
 * change of regime, or at the sweep's end, the nearest grid speed's. */
static int eval_amp(const cylstab_fit_target *t, const cylstab_fit_obs *o,
                    const cylstab_model *m, const cylstab_params *p,
                    const cylstab_map *map, const sweep_view *up,
                    cylstab_fit_got *g) {
  double nu = o->nu_a;
  size_t j = nearest(map, up->pts, nu);
  size_t j0 = j, j1 = j;
  double on_grid = 1e-9 * fmax(1.0, fabs(nu));
  if (fabs(up->pts[j].nu - nu) > on_grid) {
    if (up->pts[j].nu > nu && j > 0)
      j0 = j - 1;
    else if (up->pts[j].nu < nu && j + 1 < map->n_nu)
      j1 = j + 1;
    if (j0 != j1 && up->pts[j0].c.regime != up->pts[j1].c.regime)
      j0 = j1 = j;
  }
  const cylstab_map_point *pt = &up->pts[j];
  double v = NAN, v1 = NAN;
  char why[160] = "";
  int st = amp_at(o, m, p, &up->pts[j0], &v, why, sizeof why);
  if (st == CYLSTAB_OK && j1 != j0) {
    st = amp_at(o, m, p, &up->pts[j1], &v1, why, sizeof why);
    double a = up->pts[j0].nu, b = up->pts[j1].nu;
    v = isfinite(v) && isfinite(v1) ? v + (v1 - v) * (nu - a) / (b - a) : NAN;
  }
  if (st != CYLSTAB_OK)
    return st;
  g->got = v;
  g->how = CYLSTAB_FIT_HOW_NONE;
  if (isfinite(v)) {
    g->residual = (v - o->value) / (t->amp_tol * o->value);
    g->ok = fabs(v - o->value) <= t->amp_tol * o->value;
    char a[32], b[32], c[32];
    cylstab_format_double(v, a, sizeof a);
    const char *unit =
        o->amp == CYLSTAB_FIT_MOD_DEPTH ? "depth"
        : o->amp == CYLSTAB_FIT_ROLL_AMP || o->amp == CYLSTAB_FIT_YAW_AMP
            ? "rad"
            : "1/s";
    if (j0 != j1) {
      cylstab_format_double(cylstab_round15(up->pts[j0].nu), b, sizeof b);
      cylstab_format_double(cylstab_round15(up->pts[j1].nu), c, sizeof c);
      snprintf(g->text, sizeof g->text,
               "%s %s (interpolated between nu = %s and %s, %s)", a, unit, b, c,
               cylstab_regime_name(pt->c.regime));
    } else {
      cylstab_format_double(cylstab_round15(up->pts[j0].nu), b, sizeof b);
      snprintf(g->text, sizeof g->text, "%s %s at nu = %s (%s)", a, unit, b,
               cylstab_regime_name(up->pts[j0].c.regime));
    }
  } else {
    g->residual = 1.0 / t->amp_tol;
    g->ok = 0;
    snprintf(g->text, sizeof g->text, "no amplitude: %.150s", why);
  }
  return CYLSTAB_OK;
}

int cylstab_fit_evaluate(const cylstab_fit_target *t,
                         const cylstab_params *base, const double *x,
                         int threads, cylstab_fit_eval *out,
                         cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  out->n_obs = t->n_obs;
  if (threads < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", 0,
                            "threads must be >= 1 (got %d)", threads);
  if (!in_bounds(t, x))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", 0,
                            "a candidate outside the bounds of [free]");
  double lo, hi;
  cylstab_fit_target_span(t, &lo, &hi);
  double r_none = (hi - lo) / t->nu_scale + 1.0;
  cylstab_params p;
  cylstab_model m;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_fit_params(t, base, x, &p, &d) != CYLSTAB_OK ||
      cylstab_model_init(&p, &m, &d) != CYLSTAB_OK) {
    fail_all(t, r_none, out, "the parameter set is refused: %.200s", d.message);
    return CYLSTAB_OK;
  }
  int need_down = 0;
  for (size_t k = 0; k < t->n_obs; k++)
    need_down |= t->obs[k].kind == CYLSTAB_FIT_REGIME;
  need_down &= t->sweep_both;
  cylstab_map_opts mo;
  cylstab_map_opts_from_params(&p, &mo);
  mo.nu_a = lo;
  mo.nu_b = hi;
  mo.nu_step = t->step;
  mo.sweep = need_down ? CYLSTAB_SWEEP_BOTH : CYLSTAB_SWEEP_UP;
  mo.threads = need_down && threads >= 2 ? 2 : 1;
  mo.floquet = 0;
  mo.progress = NULL;
  cylstab_map map;
  int st = cylstab_map_run(&m, &mo, &map, &d);
  if (st == CYLSTAB_ERR_NOMEM)
    return cylstab_diag_set(diag, st, "fit", 0, "out of memory");
  if (st != CYLSTAB_OK) {
    fail_all(t, r_none, out, "the map failed: %.200s", d.message);
    return CYLSTAB_OK;
  }
  size_t n = map.n_nu;
  cylstab_regime *eff = malloc(2 * n * sizeof *eff);
  int *forced = malloc(2 * n * sizeof *forced);
  if (eff == NULL || forced == NULL) {
    free(eff);
    free(forced);
    cylstab_map_free(&map);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "fit", 0, "out of memory");
  }
  sweep_view up = {map.up, eff, forced}, dn = {map.down, eff + n, forced + n};
  for (size_t i = 0; i < n; i++) {
    eff[i] = effective(&map.up[i], &p, &forced[i]);
    if (map.down != NULL)
      eff[n + i] = effective(&map.down[i], &p, &forced[n + i]);
  }
  out->misfit = 0.0;
  out->reproduced = 1;
  for (size_t k = 0; k < t->n_obs && st == CYLSTAB_OK; k++) {
    const cylstab_fit_obs *o = &t->obs[k];
    cylstab_fit_got *g = &out->obs[k];
    if (o->kind == CYLSTAB_FIT_REGIME)
      eval_regime(t, o, &map, &up, map.down != NULL ? &dn : NULL, r_none, g);
    else if (o->kind == CYLSTAB_FIT_EDGE)
      st = eval_edge(t, o, &m, &p, &map, &up, r_none, g);
    else
      st = eval_amp(t, o, &m, &p, &map, &up, g);
    out->misfit += o->weight * g->residual * g->residual;
    if (g->ok)
      out->met |= 1ull << k;
    else
      out->reproduced = 0;
  }
  free(eff);
  free(forced);
  cylstab_map_free(&map);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "fit", 0, "out of memory");
  return CYLSTAB_OK;
}
