/* The regime map: warm-started sweeps in nu, settling detection, OpenMP
 * over independent work. */
#include "cylstab/cylinder/map.h"

#include "../core/hermite_impl.h"
#include "cylstab/core/abm.h"
#include "cylstab/core/periodic.h"
#include "cylstab/core/rk4.h"
#include "cylstab/cylinder/options.h"

#include <math.h>
#include <omp.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static const char *const sweep_names[] = {"up", "down", "both", "cold"};

const char *cylstab_sweep_name(cylstab_sweep s) {
  return (int)s >= 0 && s <= CYLSTAB_SWEEP_COLD ? sweep_names[s] : "?";
}

int cylstab_sweep_parse(const char *name, cylstab_sweep *out) {
  for (int i = 0; i <= CYLSTAB_SWEEP_COLD; i++)
    if (name != NULL && strcmp(name, sweep_names[i]) == 0) {
      *out = (cylstab_sweep)i;
      return CYLSTAB_OK;
    }
  return CYLSTAB_ERR_INPUT;
}

void cylstab_map_opts_set_params(const cylstab_params *p, cylstab_map_opts *o) {
  o->h = p->map_step;
  o->order = (int)p->map_order;
  o->hyst_tol = p->hyst_tol;
  o->predict = (int)p->map_predict;
  o->max_samples = p->series_max_rows > 0 ? (size_t)p->series_max_rows : 0;
  cylstab_periodic_opts_from_params(p, &o->periodic);
  o->periodic.sim_transient = 0.0; /* the map hands on a settled state */
  cylstab_classify_opts_from_params(p, &o->classify);
}

void cylstab_map_opts_from_params(const cylstab_params *p,
                                  cylstab_map_opts *out) {
  memset(out, 0, sizeof *out);
  out->sweep = CYLSTAB_SWEEP_UP;
  out->threads = 1;
  out->t_fixed = 0.0;
  out->floquet = 0;
  out->floquet_from_sim = 0;
  cylstab_model_start s;
  cylstab_model_start_default((cylstab_model_kind)p->model, &s);
  memcpy(out->y0, s.q, sizeof out->y0);
  out->y0_euler = s.euler;
  out->cancel = NULL;
  cylstab_map_opts_set_params(p, out);
}

/* Tolerance of a grid's end point, in steps (as cylstab_grid_count): b is
 * included when it lies within 1e-9 steps of a grid speed (decimal steps
 * are not exact). */
#define GRID_END_TOL 1e-9

size_t cylstab_map_grid_size(double a, double b, double step) {
  if (!(a > 0.0) || !(b > a))
    return 0;
  return cylstab_grid_count(a, b, step);
}

/* Per-thread workspace. */
typedef struct worker {
  const cylstab_model *model;
  const cylstab_map_opts *o;
  cylstab_rk4 *rk;          /* the brute force, and the sweeps at order 0 */
  cylstab_abm *ab;          /* the sweeps at order > 0 */
  cylstab_shooter *shooter; /* floquet cross-check, one per job */
  int warm;                 /* running a warm sweep (uses the section) */
  size_t cap;
  double *buf; /* 6 arrays of cap: t, theta, gamma, dgamma, beta, dbeta */
} worker;

static int worker_reserve(worker *w, size_t n, cylstab_diag *diag) {
  if (n <= w->cap)
    return CYLSTAB_OK;
  size_t cap = n + n / 2 + 16;
  double *b = realloc(w->buf, 6 * cap * sizeof *b);
  if (b == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "map", 0,
                            "out of memory (%zu samples)", n);
  w->buf = b;
  w->cap = cap;
  return CYLSTAB_OK;
}

static void store(worker *w, size_t k, double t, const double *y) {
  double *b = w->buf;
  size_t c = w->cap;
  b[k] = t;
  b[c + k] = y[CYLSTAB_THETA];
  b[2 * c + k] = y[CYLSTAB_GAMMA];
  b[3 * c + k] = y[CYLSTAB_DGAMMA];
  b[4 * c + k] = y[CYLSTAB_BETA];
  b[5 * c + k] = y[CYLSTAB_DBETA];
}

static cylstab_series series_of(const worker *w, size_t n) {
  size_t c = w->cap;
  cylstab_series s = {n,
                      w->buf,
                      w->buf + 2 * c,
                      w->buf + 4 * c,
                      w->buf + 3 * c,
                      w->buf + 5 * c,
                      w->buf + c};
  return s;
}

static double angle_max(const double *y) {
  return fmax(fabs(y[CYLSTAB_THETA]),
              fmax(fabs(y[CYLSTAB_GAMMA]), fabs(y[CYLSTAB_BETA])));
}

static void mark_diverged(cylstab_map_point *pt, double t, const double *y) {
  memset(&pt->c, 0, sizeof pt->c);
  pt->c.regime = CYLSTAB_REGIME_DIVERGED;
  pt->c.settle_time = t;
  pt->c.max_angle = angle_max(y);
  pt->c.valid = 2;
  pt->c.stats.roll_amp = pt->c.stats.yaw_amp = NAN;
  pt->c.stats.mod_depth = pt->c.stats.env_max = pt->c.stats.env_min = NAN;
  pt->c.stats.roll_freq = pt->c.stats.yaw_freq = NAN;
}

/* The sweeps integrate with ABM (order > 0), the brute force with RK4. */
static int use_abm(const worker *w) {
  return w->ab != NULL && !(w->o->t_fixed > 0.0);
}

/* Start the integrator of a settling run at time 0 from y (ABM builds its
 * history from there). */
static int begin(worker *w, double nu, const double *y, cylstab_diag *diag) {
  if (!use_abm(w))
    return CYLSTAB_OK;
  int st = cylstab_abm_start(w->ab, 0.0, y, diag);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "map", 0, "at nu = %.10g: %s", nu,
                            diag != NULL ? diag->message : "");
  return CYLSTAB_OK;
}

/* One step of h from time *k_abs * h (ABM or RK4); *k_abs counts it. An
 * angle past the bound marks pt diverged there (CYLSTAB_DIVERGED); a
 * failure is returned with the speed in diag. */
static int advance(worker *w, double nu, long *k_abs, double *y,
                   cylstab_map_point *pt, cylstab_diag *diag) {
  double h = w->o->h;
  int st = use_abm(w) ? cylstab_abm_step(w->ab, y, diag)
                      : cylstab_rk4_step(w->rk, (double)*k_abs * h, y, diag);
  (*k_abs)++;
  if (st == CYLSTAB_DIVERGED) {
    mark_diverged(pt, (double)*k_abs * h, y);
    pt->singular = cylstab_model_domain(y, nu, (void *)w->model);
    pt->t_integrated = (double)*k_abs * h;
  } else if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "map", 0, "at nu = %.10g: %s", nu,
                            diag != NULL ? diag->message : "");
  return st;
}

/* Brute force: [0, t_fixed] from y, then classify the whole series. */
static int run_fixed(worker *w, double nu, double *y, cylstab_map_point *pt,
                     cylstab_diag *diag) {
  const cylstab_map_opts *o = w->o;
  double h = o->h;
  size_t n = (size_t)ceil(o->t_fixed / h * (1.0 - 1e-12));
  int st = worker_reserve(w, n + 1, diag);
  if (st != CYLSTAB_OK)
    return st;
  store(w, 0, 0.0, y);
  long k_abs = 0;
  for (size_t k = 1; k <= n; k++) {
    if ((st = advance(w, nu, &k_abs, y, pt, diag)) != CYLSTAB_OK)
      return st == CYLSTAB_DIVERGED ? CYLSTAB_OK : st;
    store(w, k, (double)k_abs * h, y);
  }
  cylstab_series s = series_of(w, n + 1);
  cylstab_classify_opts co = o->classify;
  co.settle_t_max = o->t_fixed;
  pt->t_integrated = (double)n * h;
  return cylstab_classify_series(&s, &co, &pt->c, diag);
}

/* A settled motion with one roll maximum per period: its state at a roll
 * maximum is a point of the orbit, comparable from speed to speed. */
static int periodic(const cylstab_classification *c) {
  return cylstab_regime_is_periodic(c->regime) && c->stats.env_period == 1;
}

/* Bisection steps locating the section inside one step: 2^-40 of h. */
#define SECTION_BISECT 40

/* Integrate on to the next roll maximum above the midline (gamma' from +
 * to -), at most MAX_SECTION_PERIODS roll periods, and leave there the
 * state interpolated (cubic Hermite, O(h^4)) on the section in y, with
 * pt->section = 1. Not found: pt->section = 0 and y the state reached. */
#define MAX_SECTION_PERIODS 3.0

static int to_section(worker *w, double nu, long *k_abs, double *y,
                      cylstab_map_point *pt, cylstab_diag *diag) {
  double h = w->o->h;
  const cylstab_window_stats *ws = &pt->c.stats;
  double mid = ws->env_max - ws->roll_amp; /* ~ midline of gamma */
  double span = isfinite(ws->roll_freq) && ws->roll_freq > 0.0
                    ? MAX_SECTION_PERIODS / ws->roll_freq
                    : 0.0;
  long n = (long)ceil(span / h);
  double ya[CYLSTAB_NSTATE], fa[CYLSTAB_NSTATE], fb[CYLSTAB_NSTATE];
  cylstab_ode mo;
  cylstab_model_ode(w->model, nu, &mo);
  for (long k = 0; k < n; k++) {
    memcpy(ya, y, sizeof ya);
    int st = advance(w, nu, k_abs, y, pt, diag);
    if (st != CYLSTAB_OK)
      return st == CYLSTAB_DIVERGED ? CYLSTAB_OK : st;
    if (!(ya[CYLSTAB_DGAMMA] > 0.0 && y[CYLSTAB_DGAMMA] <= 0.0 &&
          y[CYLSTAB_GAMMA] > mid))
      continue;
    double ta = (double)(*k_abs - 1) * h;
    if (mo.rhs(ta, ya, nu, fa, mo.user) != 0 ||
        mo.rhs(ta + h, y, nu, fb, mo.user) != 0)
      return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "map", 0,
                              "right-hand side failed at nu = %.10g", nu);
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < SECTION_BISECT; it++) {
      double s = 0.5 * (lo + hi);
      double d = cylstab_hermite(s, h, ya[CYLSTAB_DGAMMA], fa[CYLSTAB_DGAMMA],
                                 y[CYLSTAB_DGAMMA], fb[CYLSTAB_DGAMMA]);
      if (d > 0.0)
        lo = s;
      else
        hi = s;
    }
    double s = 0.5 * (lo + hi);
    for (int i = 0; i < CYLSTAB_NSTATE; i++)
      pt->y_section[i] = cylstab_hermite(s, h, ya[i], fa[i], y[i], fb[i]);
    pt->section = 1;
    memcpy(y, pt->y_section, sizeof pt->y_section);
    /* the next speed starts on the section, at time 0 of its own */
    return CYLSTAB_OK;
  }
  return CYLSTAB_OK;
}

/* Window by window until settled or settle_t_max. y: start in, end out. */
static int run_settle(worker *w, double nu, double *y, int cold,
                      cylstab_map_point *pt, cylstab_diag *diag) {
  const cylstab_map_opts *o = w->o;
  const cylstab_classify_opts *co = &o->classify;
  double h = o->h;
  long k_abs = 0; /* time = k_abs * h exactly, no drift */
  int st = begin(w, nu, y, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (cold && co->settle_t_min > 0.0) {
    long n0 = (long)ceil(co->settle_t_min / h * (1.0 - 1e-12));
    while (k_abs < n0)
      if ((st = advance(w, nu, &k_abs, y, pt, diag)) != CYLSTAB_OK)
        return st == CYLSTAB_DIVERGED ? CYLSTAB_OK : st;
  }
  cylstab_settle set;
  cylstab_settle_init(&set, co,
                      fmin(co->settle_window_max, 0.25 * co->settle_t_max));
  for (;;) {
    size_t n = (size_t)ceil(set.window / h * (1.0 - 1e-12));
    if ((st = worker_reserve(w, n + 1, diag)) != CYLSTAB_OK)
      return st;
    store(w, 0, (double)k_abs * h, y);
    for (size_t k = 1; k <= n; k++) {
      if ((st = advance(w, nu, &k_abs, y, pt, diag)) != CYLSTAB_OK)
        return st == CYLSTAB_DIVERGED ? CYLSTAB_OK : st;
      store(w, k, (double)k_abs * h, y);
    }
    cylstab_series s = series_of(w, n + 1);
    cylstab_window_stats ws;
    if ((st = cylstab_classify_window(&s, 0, n + 1, co, &ws, diag)) !=
        CYLSTAB_OK)
      return st;
    if (cylstab_settle_push(&set, &ws, co))
      break;
    if ((double)k_abs * h + set.window > co->settle_t_max * (1.0 + 1e-12)) {
      cylstab_settle_finish(&set, co);
      break;
    }
  }
  pt->c = set.result;
  pt->t_integrated = (double)k_abs * h;
  if (w->o->predict && w->warm && periodic(&pt->c)) {
    st = to_section(w, nu, &k_abs, y, pt, diag);
    pt->t_integrated = (double)k_abs * h;
  }
  return st;
}

/* The Floquet cross-check of a periodic verdict. A failure to find the
 * orbit is a result of the cross-check (noted), not an error of the map. */
static void cross_check(worker *w, double nu, cylstab_map_point *pt) {
  if (!cylstab_regime_is_periodic(pt->c.regime))
    return;
  pt->orbit_period = pt->mu_max = NAN;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  cylstab_orbit *orb = malloc(sizeof *orb);
  int st = orb == NULL ? CYLSTAB_ERR_NOMEM : CYLSTAB_OK;
  /* The run ended on a settled periodic motion whose period the window
   * gives: the yaw maxima for a yaw-only motion (its roll, if any, can be
   * a residual mode of another frequency), the roll maxima for a constant
   * roll with one maximum per period. Start the Newton solve from the
   * final state with that period. A constant roll whose envelope repeats
   * only after several maxima may be one orbit of that many turns or a
   * one-turn orbit with a residual alternation: only the recurrence test
   * of a simulation tells, so it starts from a simulation, as does any
   * speed where the start from the final state fails. */
  const cylstab_window_stats *ws = &pt->c.stats;
  double period = NAN;
  if (pt->c.regime == CYLSTAB_REGIME_YAW_ONLY && ws->yaw_freq > 0.0)
    period = 1.0 / ws->yaw_freq;
  else if (ws->env_period == 1 && ws->roll_freq > 0.0)
    period = 1.0 / ws->roll_freq;
  int solved = 0;
  if (st == CYLSTAB_OK && isfinite(period) && !w->o->floquet_from_sim) {
    st = cylstab_periodic_guess_point(w->shooter, nu, pt->y_end, period, orb,
                                      &d);
    if (st == CYLSTAB_OK)
      st = cylstab_periodic_solve(w->shooter, orb, &d);
    solved = st == CYLSTAB_OK;
    if (!solved && st != CYLSTAB_ERR_NOMEM) {
      cylstab_diag_clear(&d);
      st = CYLSTAB_OK;
    }
  }
  if (st == CYLSTAB_OK && !solved) {
    st = cylstab_periodic_guess_sim(w->shooter, nu, pt->y_end, orb, &d);
    if (st == CYLSTAB_OK)
      st = cylstab_periodic_solve(w->shooter, orb, &d);
  }
  if (st != CYLSTAB_OK) {
    pt->floquet = -1;
    snprintf(pt->floquet_note, sizeof pt->floquet_note, "%s",
             st == CYLSTAB_ERR_NOCONV && strstr(d.message, "recurrence")
                 ? "no-recurrence"
             : st == CYLSTAB_DIVERGED ? "diverged"
                                      : "newton-failed");
    free(orb);
    return;
  }
  pt->floquet = 1;
  pt->orbit_period = orb->period;
  pt->n_unstable = orb->n_unstable;
  pt->mu_max = 0.0;
  for (size_t k = 0; k < orb->n; k++)
    if (k != orb->trivial)
      pt->mu_max = fmax(pt->mu_max, hypot(orb->mult_re[k], orb->mult_im[k]));
  snprintf(pt->floquet_note, sizeof pt->floquet_note, "%s",
           orb->stable ? "stable" : "unstable");
  free(orb);
}

/* One speed from start (NULL: the map's start o->y0 at nu). */
static int run_speed(worker *w, double nu, const double *start, int cold,
                     cylstab_sweep which, cylstab_map_point *pt,
                     cylstab_diag *diag) {
  memset(pt, 0, sizeof *pt);
  pt->nu = nu;
  /* at 15 digits: a speed given in m/s comes back as given (3 m/s was
   * 3.000000000000001 from nu = 3 / sqrt(g l)) */
  pt->velocity = cylstab_round15(nu * w->model->derived.v_scale);
  pt->sweep = which;
  double y[CYLSTAB_NSTATE];
  if (start != NULL)
    memcpy(y, start, sizeof y);
  else {
    /* the map's start y0, converted at nu when it is in Euler angles */
    cylstab_model_start s = {w->o->y0_euler, {0}};
    memcpy(s.q, w->o->y0, sizeof s.q);
    int st = cylstab_model_start_state(w->model, nu, &s, y);
    if (st != CYLSTAB_OK)
      return cylstab_diag_set(diag, st, "map", 0,
                              "at nu = %.10g: the start y0 (Euler angles) "
                              "has no state: %s",
                              nu, cylstab_strerror(st));
  }
  cylstab_rk4_set_param(w->rk, nu);
  if (w->ab != NULL)
    cylstab_abm_set_param(w->ab, nu);
  int st = w->o->t_fixed > 0.0 ? run_fixed(w, nu, y, pt, diag)
                               : run_settle(w, nu, y, cold, pt, diag);
  memcpy(pt->y_end, y, sizeof y);
  if (st == CYLSTAB_OK && w->shooter != NULL)
    cross_check(w, nu, pt);
  return st;
}

/* One unit of independent work: a whole warm sweep or one cold speed. */
typedef struct job {
  cylstab_sweep kind;
  size_t index; /* the speed, for cold jobs */
} job;

typedef struct shared {
  const cylstab_map_opts *o;
  size_t done, total;
} shared;

static void tick(shared *sh) {
#pragma omp critical(cylstab_map_progress)
  {
    sh->done++;
    if (sh->o->progress != NULL)
      sh->o->progress(sh->done, sh->total, sh->o->progress_user);
  }
}

static double grid_nu(const cylstab_map_opts *o, size_t i) {
  return cylstab_grid_point(o->nu_a, o->nu_step, i);
}

static int run_job_inner(worker *w, const job *jb, cylstab_map *map, shared *sh,
                         cylstab_diag *diag);

/* A job with its own shooter (created fresh, so that the cross-check does
 * not depend on which jobs a thread ran before). */
static int run_job(worker *w, const job *jb, cylstab_map *map, shared *sh,
                   cylstab_diag *diag) {
  w->shooter = NULL;
  w->warm = jb->kind != CYLSTAB_SWEEP_COLD;
  if (w->o->floquet) {
    cylstab_ode ode;
    cylstab_model_ode(w->model, w->o->nu_a, &ode);
    int st = cylstab_shooter_create(&ode, &w->o->periodic, &w->shooter, diag);
    if (st != CYLSTAB_OK)
      return st;
  }
  int st = run_job_inner(w, jb, map, sh, diag);
  cylstab_shooter_free(w->shooter);
  w->shooter = NULL;
  return st;
}

/* Why a warm sweep starts a speed from y0 instead of the previous final
 * state: that state diverged, or it is at rest (the equilibrium to within
 * rest_amp), where it carries no perturbation and would stay put even
 * where the equilibrium is unstable (docs/model.md section 7). 0: inherit. */
static int restart_reason(const cylstab_map_point *prev) {
  if (prev->c.regime == CYLSTAB_REGIME_DIVERGED)
    return CYLSTAB_MAP_RESTART_DIVERGED;
  if (prev->c.regime == CYLSTAB_REGIME_REST)
    return CYLSTAB_MAP_RESTART_REST;
  return 0;
}

/* A cancel request, checked before every speed. */
static int cancelled(const cylstab_map_opts *o, cylstab_diag *diag) {
  if (o->cancel == NULL || *o->cancel == 0)
    return 0;
  cylstab_diag_set(diag, CYLSTAB_INTERRUPTED, "map", 0, "stopped on request");
  return 1;
}

/* A warm sweep over the speeds nus[0..n-1] (increasing), upwards or
 * (down) from the top; pts[i] is the point of nus[i]. */
static int warm_sweep(worker *w, const double *nus, size_t n, int down,
                      cylstab_sweep kind, cylstab_map_point *pts, shared *sh,
                      cylstab_diag *diag) {
  const cylstab_map_opts *o = w->o;
  const double *start = NULL;
  double pred[CYLSTAB_NSTATE];
  int cold = 1, restart = 0;
  for (size_t k = 0; k < n; k++) {
    size_t i = down ? n - 1 - k : k;
    if (k > 0 && cancelled(o, diag))
      return CYLSTAB_INTERRUPTED;
    int st = run_speed(w, nus[i], start, cold, kind, &pts[i], diag);
    if (st != CYLSTAB_OK)
      return st;
    pts[i].restart = restart;
    if (sh != NULL)
      tick(sh);
    restart = restart_reason(&pts[i]);
    cold = restart != 0;
    start = cold ? NULL : pts[i].y_end;
    /* secant predictor along a branch of periodic orbits: both previous
     * speeds ended on the section with the same regime */
    size_t ip = down ? i + 1 : i - 1;
    if (!cold && k > 0 && pts[i].section && pts[ip].section &&
        pts[i].c.regime == pts[ip].c.regime) {
      for (int c = 0; c < CYLSTAB_NSTATE; c++)
        pred[c] = 2.0 * pts[i].y_section[c] - pts[ip].y_section[c];
      start = pred;
    }
  }
  return CYLSTAB_OK;
}

static int run_job_inner(worker *w, const job *jb, cylstab_map *map, shared *sh,
                         cylstab_diag *diag) {
  const cylstab_map_opts *o = w->o;
  size_t n = map->n_nu;
  if (cancelled(o, diag))
    return CYLSTAB_INTERRUPTED;
  if (jb->kind == CYLSTAB_SWEEP_COLD) {
    int st = run_speed(w, grid_nu(o, jb->index), NULL, 1, CYLSTAB_SWEEP_COLD,
                       &map->cold[jb->index], diag);
    if (st == CYLSTAB_OK)
      tick(sh);
    return st;
  }
  double *nus = malloc(n * sizeof *nus);
  if (nus == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "map", 0, "out of memory");
  for (size_t i = 0; i < n; i++)
    nus[i] = grid_nu(o, i);
  int down = jb->kind == CYLSTAB_SWEEP_DOWN;
  int st = warm_sweep(w, nus, n, down, jb->kind, down ? map->down : map->up, sh,
                      diag);
  free(nus);
  return st;
}

/* The integrators of a worker, as the map's threads make them. */
static int worker_open(worker *w, const cylstab_model *model,
                       const cylstab_map_opts *o, cylstab_diag *diag) {
  memset(w, 0, sizeof *w);
  w->model = model;
  w->o = o;
  cylstab_ode ode;
  cylstab_model_ode(model, o->nu_a > 0.0 ? o->nu_a : 1.0, &ode);
  int st =
      cylstab_rk4_create(&ode, o->h, o->classify.diverge_bound, &w->rk, diag);
  if (st == CYLSTAB_OK && o->order > 0 && !(o->t_fixed > 0.0))
    st = cylstab_abm_create(&ode, o->h, o->order, o->classify.diverge_bound,
                            &w->ab, diag);
  return st;
}

static void worker_close(worker *w) {
  cylstab_rk4_free(w->rk);
  cylstab_abm_free(w->ab);
  cylstab_shooter_free(w->shooter);
  free(w->buf);
  memset(w, 0, sizeof *w);
}

/* The steps of map_step one speed may take, bounded up front: the settling
 * runs up to settle_t_max (the brute force over t_fixed), and its windows
 * are stored at every step. */
static int check_samples(const cylstab_map_opts *o, cylstab_diag *diag) {
  if (o->max_samples == 0)
    return CYLSTAB_OK;
  int fixed = o->t_fixed > 0.0;
  double t = fixed ? o->t_fixed : o->classify.settle_t_max;
  double n = ceil(t / o->h * (1.0 - 1e-12)) + 1.0;
  if (!(n <= (double)o->max_samples))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "%s = %g at map_step = %g: %.3g steps per speed, "
                            "more than series_max_rows = %zu (raise map_step "
                            "or series_max_rows)",
                            fixed ? "the brute-force window" : "settle_t_max",
                            t, o->h, n, o->max_samples);
  return CYLSTAB_OK;
}

/* Most speeds a warm sweep to one speed may take. */
#define SPEED_MAX_STEPS 100000

int cylstab_map_speed(const cylstab_model *model, const cylstab_map_opts *o,
                      double nu, double nu_from, cylstab_map_point *out,
                      cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  if (!(nu > 0.0) || !isfinite(nu))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "nu = %g must be > 0", nu);
  int sweep = nu_from > 0.0 && nu_from != nu;
  if (sweep && (!(o->nu_step > 0.0) || !isfinite(nu_from)))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "a sweep from nu = %g needs a step > 0 (got %g)",
                            nu_from, o->nu_step);
  if (!(o->h > 0.0) || !(o->classify.settle_window >= 10.0 * o->h))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "settle_window = %g must hold at least 10 steps "
                            "of map_step = %g",
                            o->classify.settle_window, o->h);
  int chk = check_samples(o, diag);
  if (chk != CYLSTAB_OK)
    return chk;
  size_t k = 0;
  if (sweep) {
    double steps = ceil(fabs(nu - nu_from) / o->nu_step - GRID_END_TOL);
    if (!(steps <= SPEED_MAX_STEPS))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                              "a sweep from %g to %g in steps of %g takes "
                              "more than %d speeds",
                              nu_from, nu, o->nu_step, SPEED_MAX_STEPS);
    k = steps < 1.0 ? 1 : (size_t)steps;
  }
  size_t n = k + 1;
  double *nus = malloc(n * sizeof *nus);
  cylstab_map_point *pts = calloc(n, sizeof *pts);
  worker w;
  int st =
      nus == NULL || pts == NULL
          ? cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "map", 0, "out of memory")
          : worker_open(&w, model, o, diag);
  if (st == CYLSTAB_OK) {
    /* increasing grid: lo + i (hi - lo)/k, the end points exact */
    double lo = sweep ? fmin(nu, nu_from) : nu,
           hi = sweep ? fmax(nu, nu_from) : nu;
    for (size_t i = 0; i < n; i++)
      nus[i] = i == 0   ? lo
               : i == k ? hi
                        : lo + (double)i * (hi - lo) / (double)k;
    int down = sweep && nu_from > nu;
    w.warm = 1;
    cylstab_sweep kind = down ? CYLSTAB_SWEEP_DOWN : CYLSTAB_SWEEP_UP;
    if (!sweep) {
      w.warm = 0;
      st = run_speed(&w, nu, NULL, 1, CYLSTAB_SWEEP_COLD, &pts[0], diag);
    } else
      st = warm_sweep(&w, nus, n, down, kind, pts, NULL, diag);
    cylstab_map_point *last = &pts[down || !sweep ? 0 : n - 1];
    if (st == CYLSTAB_OK && o->floquet) {
      cylstab_ode ode;
      cylstab_model_ode(model, nu, &ode);
      st = cylstab_shooter_create(&ode, &o->periodic, &w.shooter, diag);
      if (st == CYLSTAB_OK)
        cross_check(&w, nu, last);
    }
    if (st == CYLSTAB_OK)
      *out = *last;
  }
  if (nus != NULL && pts != NULL)
    worker_close(&w);
  free(nus);
  free(pts);
  return st;
}

void cylstab_map_free(cylstab_map *map) {
  if (map == NULL)
    return;
  free(map->up);
  free(map->down);
  free(map->cold);
  memset(map, 0, sizeof *map);
}

int cylstab_map_opts_check(const cylstab_map_opts *o, cylstab_diag *diag) {
  size_t n = cylstab_map_grid_size(o->nu_a, o->nu_b, o->nu_step);
  if (n == 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "bad speed grid %g:%g:%g (need 0 < A < B, STEP > "
                            "0)",
                            o->nu_a, o->nu_b, o->nu_step);
  if (o->threads < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "threads must be >= 1 (got %d)", o->threads);
  if (!(o->h > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "map_step must be > 0 (got %g)", o->h);
  if (o->order != 0 && (o->order < 2 || o->order > CYLSTAB_ABM_MAX_ORDER))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "map_order must be 0 (RK4) or in [2, %d] (got %d)",
                            CYLSTAB_ABM_MAX_ORDER, o->order);
  if (!(o->classify.settle_window > 0.0) ||
      !(o->classify.settle_window >= 10.0 * o->h))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "settle_window = %g must hold at least 10 steps "
                            "of map_step = %g",
                            o->classify.settle_window, o->h);
  int chk = check_samples(o, diag);
  if (chk != CYLSTAB_OK)
    return chk;
  double span = cylstab_classify_min_span(&o->classify);
  if (o->t_fixed > 0.0 && o->t_fixed < span)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "map", 0,
                            "the brute-force window %g must be at least "
                            "settle_t_min + 2 settle_window = %g (two windows "
                            "to compare)",
                            o->t_fixed, span);
  return CYLSTAB_OK;
}

size_t cylstab_map_points(const cylstab_map_opts *o) {
  size_t n = cylstab_map_grid_size(o->nu_a, o->nu_b, o->nu_step);
  if (o->t_fixed > 0.0 || o->sweep == CYLSTAB_SWEEP_UP ||
      o->sweep == CYLSTAB_SWEEP_DOWN || o->sweep == CYLSTAB_SWEEP_COLD)
    return n;
  return 2 * n;
}

int cylstab_map_run(const cylstab_model *model, const cylstab_map_opts *o,
                    cylstab_map *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  int chk = cylstab_map_opts_check(o, diag);
  if (chk != CYLSTAB_OK)
    return chk;
  size_t n = cylstab_map_grid_size(o->nu_a, o->nu_b, o->nu_step);
  out->n_nu = n;
  out->w0 = model->derived.w0;
  out->floquet = o->floquet;
  int want_up = o->sweep == CYLSTAB_SWEEP_UP || o->sweep == CYLSTAB_SWEEP_BOTH;
  int want_down =
      o->sweep == CYLSTAB_SWEEP_DOWN || o->sweep == CYLSTAB_SWEEP_BOTH;
  int want_cold = o->sweep == CYLSTAB_SWEEP_COLD;
  if (o->t_fixed > 0.0) { /* brute force: no warm starts at all */
    want_up = want_down = 0;
    want_cold = 1;
  }
  size_t n_jobs = (size_t)(want_up + want_down) + (want_cold ? n : 0);
  job *jobs = calloc(n_jobs, sizeof *jobs);
  int *status = calloc(n_jobs, sizeof *status);
  cylstab_diag *diags = calloc(n_jobs, sizeof *diags);
  if (want_up)
    out->up = calloc(n, sizeof *out->up);
  if (want_down)
    out->down = calloc(n, sizeof *out->down);
  if (want_cold)
    out->cold = calloc(n, sizeof *out->cold);
  if (jobs == NULL || status == NULL || diags == NULL ||
      (want_up && out->up == NULL) || (want_down && out->down == NULL) ||
      (want_cold && out->cold == NULL)) {
    free(jobs);
    free(status);
    free(diags);
    cylstab_map_free(out);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "map", 0, "out of memory");
  }
  size_t nj = 0;
  if (want_up)
    jobs[nj++].kind = CYLSTAB_SWEEP_UP;
  if (want_down)
    jobs[nj++].kind = CYLSTAB_SWEEP_DOWN;
  for (size_t i = 0; want_cold && i < n; i++) {
    jobs[nj].kind = CYLSTAB_SWEEP_COLD;
    jobs[nj++].index = i;
  }
  shared sh = {o, 0, (size_t)(want_up + want_down + want_cold) * n};
  long n_jobs_l = (long)n_jobs;
#pragma omp parallel num_threads(o->threads)
  {
    worker w = {model, o, NULL, NULL, NULL, 0, 0, NULL};
    cylstab_ode ode;
    cylstab_model_ode(model, o->nu_a, &ode);
    cylstab_diag d0;
    cylstab_diag_clear(&d0);
    int st0 =
        cylstab_rk4_create(&ode, o->h, o->classify.diverge_bound, &w.rk, &d0);
    if (st0 == CYLSTAB_OK && o->order > 0 && !(o->t_fixed > 0.0))
      st0 = cylstab_abm_create(&ode, o->h, o->order, o->classify.diverge_bound,
                               &w.ab, &d0);
#pragma omp for schedule(dynamic, 1)
    for (long j = 0; j < n_jobs_l; j++) {
      cylstab_diag_clear(&diags[j]);
      if (st0 != CYLSTAB_OK) {
        status[j] = st0;
        diags[j] = d0;
        continue;
      }
      status[j] = run_job(&w, &jobs[j], out, &sh, &diags[j]);
    }
    cylstab_rk4_free(w.rk);
    cylstab_abm_free(w.ab);
    free(w.buf);
  }
  int st = CYLSTAB_OK;
  for (size_t j = 0; j < n_jobs; j++)
    if (status[j] != CYLSTAB_OK) { /* the first failing job, by index */
      st = status[j];
      if (diag != NULL)
        *diag = diags[j];
      break;
    }
  free(jobs);
  free(status);
  free(diags);
  if (st != CYLSTAB_OK)
    cylstab_map_free(out);
  return st;
}

const char *cylstab_map_restart_note(int restart) {
  switch (restart) {
  case CYLSTAB_MAP_RESTART_REST:
    return "restarted from y0: the previous speed ended at rest";
  case CYLSTAB_MAP_RESTART_DIVERGED:
    return "restarted from y0: the previous speed diverged";
  default:
    return "";
  }
}

int cylstab_map_differs(const cylstab_map *map, size_t i, double hyst_tol) {
  if (map->up == NULL || map->down == NULL || i >= map->n_nu)
    return 0;
  const cylstab_classification *a = &map->up[i].c, *b = &map->down[i].c;
  if (a->regime != b->regime)
    return 1;
  double ra = a->stats.roll_amp, rb = b->stats.roll_amp;
  if (isnan(ra) || isnan(rb))
    return 0;
  return fabs(ra - rb) > hyst_tol * fmax(fabs(ra), fabs(rb));
}

/* ",v" in the shortest form that reads back to v ("nan" where it does
 * not apply); sep = 0 for the first field. */
static void put_field(FILE *f, double v, int sep) {
  char buf[40];
  if (isnan(v))
    snprintf(buf, sizeof buf, "nan");
  else
    cylstab_format_double(v, buf, sizeof buf);
  fprintf(f, "%s%s", sep ? "," : "", buf);
}

static void put(FILE *f, double v) { put_field(f, v, 1); }

int cylstab_map_write_csv_header(int floquet, FILE *f) {
  fputs("nu,velocity_ms,sweep,regime,roll_amp,yaw_amp,mod_depth,yaw_freq,"
        "roll_freq,valid,max_angle,env_max,env_min,mod_period,settle_tau,"
        "tau_integrated",
        f);
  if (floquet)
    fputs(",period,mu_max,n_unstable,floquet_note", f);
  fputs(",note", f);
  fputc('\n', f);
  return ferror(f) ? CYLSTAB_ERR_IO : CYLSTAB_OK;
}

int cylstab_map_write_csv(const cylstab_map *map, FILE *f) {
  int st = cylstab_map_write_csv_header(map->floquet, f);
  if (st == CYLSTAB_OK)
    st = cylstab_map_write_csv_rows(map, "", f);
  return st;
}

int cylstab_map_write_csv_rows(const cylstab_map *map, const char *prefix,
                               FILE *f) {
  int fl = map->floquet;
  const cylstab_map_point *sets[3] = {map->up, map->down, map->cold};
  const double two_pi = 6.283185307179586;
  for (int s = 0; s < 3; s++) {
    if (sets[s] == NULL)
      continue;
    for (size_t i = 0; i < map->n_nu; i++) {
      const cylstab_map_point *p = &sets[s][i];
      const cylstab_window_stats *w = &p->c.stats;
      int real = p->c.regime != CYLSTAB_REGIME_DIVERGED;
      fputs(prefix, f);
      put_field(f, p->nu, 0);
      put(f, p->velocity);
      fprintf(f, ",%s,%s", cylstab_sweep_name(p->sweep),
              cylstab_regime_name(p->c.regime));
      put(f, real ? w->roll_amp : NAN);
      put(f, real ? w->yaw_amp : NAN);
      put(f, real ? w->mod_depth : NAN);
      put(f, real ? two_pi * w->yaw_freq : NAN);
      put(f, real ? two_pi * w->roll_freq : NAN);
      fprintf(f, ",%d", p->c.valid);
      put(f, p->c.max_angle);
      put(f, real ? w->env_max : NAN);
      put(f, real ? w->env_min : NAN);
      put(f, real && w->mod_period > 0.0 ? w->mod_period : NAN);
      put(f, p->c.settle_time);
      put(f, p->t_integrated);
      if (fl && p->floquet == 1) {
        put(f, p->orbit_period);
        put(f, p->mu_max);
        fprintf(f, ",%zu,%s", p->n_unstable, p->floquet_note);
      } else if (fl)
        fprintf(f, ",nan,nan,nan,%s",
                p->floquet == 0 ? "not-periodic" : p->floquet_note);
      const char *rn = cylstab_map_restart_note(p->restart);
      fprintf(f, ",%s", rn);
      if (p->singular != 0)
        fprintf(f, "%sreached the coordinate singularity: %s",
                rn[0] != '\0' ? "; " : "",
                cylstab_model_domain_name(p->singular));
      fputc('\n', f);
    }
  }
  return ferror(f) ? CYLSTAB_ERR_IO : CYLSTAB_OK;
}

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static int
append(char *buf, size_t len, size_t *pos, const char *fmt, ...) {
  if (*pos >= len)
    return CYLSTAB_ERR_INPUT;
  va_list ap;
  va_start(ap, fmt);
  int k = vsnprintf(buf + *pos, len - *pos, fmt, ap);
  va_end(ap);
  if (k < 0 || (size_t)k >= len - *pos) {
    *pos = len;
    return CYLSTAB_ERR_INPUT;
  }
  *pos += (size_t)k;
  return CYLSTAB_OK;
}

/* The points of one sweep (NULL if the map has not got it). */
static const cylstab_map_point *sweep_points(const cylstab_map *map,
                                             cylstab_sweep which) {
  return which == CYLSTAB_SWEEP_UP     ? map->up
         : which == CYLSTAB_SWEEP_DOWN ? map->down
         : which == CYLSTAB_SWEEP_COLD ? map->cold
                                       : NULL;
}

/* "a-b", or "a" for a band of one grid speed, the speeds to 15 digits
 * (printed %.2f, a band of one speed read "2.79-2.79", and 2.785-2.79 on a
 * grid of 0.005 the same) */
static void speed_span(double a, double b, int single, char *buf, size_t len) {
  char ta[40], tb[40];
  cylstab_format_double(cylstab_round15(a), ta, sizeof ta);
  cylstab_format_double(cylstab_round15(b), tb, sizeof tb);
  if (single)
    snprintf(buf, len, "%s", ta);
  else
    snprintf(buf, len, "%s-%s", ta, tb);
}

/* The verdict of p: as computed (depth_min NaN), or judged again with the
 * envelope threshold depth_min. */
static cylstab_regime verdict_at(const cylstab_map_point *p,
                                 const cylstab_classify_opts *opts,
                                 double depth_min) {
  return isnan(depth_min) ? p->c.regime
                          : cylstab_classify_rejudge(&p->c, opts, depth_min);
}

/* Runs of equal verdict, a beating run with the range of its depths. */
static int bands_of(const cylstab_map *map, cylstab_sweep which,
                    const cylstab_classify_opts *opts, double depth_min,
                    char *buf, size_t len) {
  const cylstab_map_point *p = sweep_points(map, which);
  if (len > 0)
    buf[0] = '\0';
  if (p == NULL)
    return CYLSTAB_ERR_INPUT;
  size_t pos = 0;
  int st = CYLSTAB_OK;
  for (size_t i = 0; i < map->n_nu && st == CYLSTAB_OK;) {
    cylstab_regime r = verdict_at(&p[i], opts, depth_min);
    size_t j = i;
    double dlo = p[i].c.stats.mod_depth, dhi = dlo;
    while (j + 1 < map->n_nu && verdict_at(&p[j + 1], opts, depth_min) == r) {
      j++;
      dlo = fmin(dlo, p[j].c.stats.mod_depth);
      dhi = fmax(dhi, p[j].c.stats.mod_depth);
    }
    char span[96];
    speed_span(p[i].nu, p[j].nu, i == j, span, sizeof span);
    st = append(buf, len, &pos, "%s%s %s", i ? " | " : "",
                cylstab_regime_name(r), span);
    if (st == CYLSTAB_OK && r == CYLSTAB_REGIME_BEATING)
      st = append(buf, len, &pos, " (depth %.3g-%.3g)", dlo, dhi);
    i = j + 1;
  }
  return st;
}

int cylstab_map_bands(const cylstab_map *map, cylstab_sweep which, char *buf,
                      size_t len) {
  return bands_of(map, which, NULL, NAN, buf, len);
}

int cylstab_map_bands_at_depth(const cylstab_map *map, cylstab_sweep which,
                               const cylstab_classify_opts *opts,
                               double depth_min, char *buf, size_t len) {
  if (opts == NULL || !(depth_min > 0.0 && depth_min < 1.0)) {
    if (len > 0)
      buf[0] = '\0';
    return CYLSTAB_ERR_INPUT;
  }
  return bands_of(map, which, opts, depth_min, buf, len);
}

/* The grid speeds where marked(map, i, arg) holds, as runs "a-b, c";
 * "none" if there are none. */
typedef int (*speed_mark)(const cylstab_map *map, size_t i, const void *arg);

static int speed_runs(const cylstab_map *map, speed_mark marked,
                      const void *arg, const cylstab_map_point *grid, char *buf,
                      size_t len) {
  size_t pos = 0;
  int st = CYLSTAB_OK, any = 0;
  for (size_t i = 0; i < map->n_nu && st == CYLSTAB_OK; i++) {
    if (!marked(map, i, arg))
      continue;
    size_t j = i;
    while (j + 1 < map->n_nu && marked(map, j + 1, arg))
      j++;
    char span[96];
    speed_span(grid[i].nu, grid[j].nu, i == j, span, sizeof span);
    st = append(buf, len, &pos, "%s%s", any ? ", " : "", span);
    any = 1;
    i = j;
  }
  if (!any)
    st = append(buf, len, &pos, "none");
  return st;
}

typedef struct regime_arg {
  const cylstab_map_point *p;
  cylstab_regime regime;
} regime_arg;

static int regime_mark(const cylstab_map *map, size_t i, const void *arg) {
  (void)map;
  const regime_arg *a = arg;
  return a->p[i].c.regime == a->regime;
}

int cylstab_map_regime_runs(const cylstab_map *map, cylstab_sweep which,
                            cylstab_regime regime, char *buf, size_t len) {
  const cylstab_map_point *p = sweep_points(map, which);
  if (len > 0)
    buf[0] = '\0';
  if (p == NULL)
    return CYLSTAB_ERR_INPUT;
  regime_arg a = {p, regime};
  return speed_runs(map, regime_mark, &a, p, buf, len);
}

static int differs_mark(const cylstab_map *map, size_t i, const void *arg) {
  return cylstab_map_differs(map, i, *(const double *)arg);
}

int cylstab_map_hysteresis(const cylstab_map *map, double hyst_tol, char *buf,
                           size_t len) {
  if (len > 0)
    buf[0] = '\0';
  if (map->up == NULL || map->down == NULL)
    return CYLSTAB_ERR_INPUT;
  return speed_runs(map, differs_mark, &hyst_tol, map->up, buf, len);
}

static int unstable_mark(const cylstab_map *map, size_t i, const void *arg) {
  (void)map;
  const cylstab_map_point *p = (const cylstab_map_point *)arg + i;
  return p->floquet == 1 && p->n_unstable > 0 &&
         cylstab_regime_is_periodic(p->c.regime);
}

int cylstab_map_floquet_unstable(const cylstab_map *map, cylstab_sweep which,
                                 char *buf, size_t len) {
  const cylstab_map_point *p = sweep_points(map, which);
  if (len > 0)
    buf[0] = '\0';
  if (p == NULL || !map->floquet)
    return CYLSTAB_ERR_INPUT;
  return speed_runs(map, unstable_mark, p, p, buf, len);
}
/* The sweeps a map has, in the order of the CSV, with their labels. */
static const cylstab_sweep summary_kinds[3] = {
    CYLSTAB_SWEEP_UP, CYLSTAB_SWEEP_DOWN, CYLSTAB_SWEEP_COLD};

/* Room for the runs of a long grid of speeds. */
#define SUMMARY_LINE 16384

int cylstab_map_write_summary(const cylstab_map *map, double hyst_tol,
                              FILE *f) {
  char *line = malloc(SUMMARY_LINE);
  if (line == NULL)
    return CYLSTAB_ERR_NOMEM;
  for (int k = 0; k < 3; k++) {
    if (cylstab_map_bands(map, summary_kinds[k], line, SUMMARY_LINE) ==
        CYLSTAB_OK)
      fprintf(f, "%-5s %s\n",
              k == 0   ? "up:"
              : k == 1 ? "down:"
                       : "cold:",
              line);
  }
  if (map->up != NULL && map->down != NULL &&
      cylstab_map_hysteresis(map, hyst_tol, line, SUMMARY_LINE) == CYLSTAB_OK)
    fprintf(f, "hysteresis (up and down differ): %s\n", line);
  for (int k = 0; k < 3 && map->floquet; k++) {
    if (cylstab_map_floquet_unstable(map, summary_kinds[k], line,
                                     SUMMARY_LINE) == CYLSTAB_OK &&
        strcmp(line, "none") != 0)
      fprintf(f,
              "%s: periodic verdict next to an unstable orbit (a torus "
              "around it, or a transient too slow to see) at %s\n",
              cylstab_sweep_name(summary_kinds[k]), line);
  }
  free(line);
  return ferror(f) ? CYLSTAB_ERR_IO : CYLSTAB_OK;
}

/* "NAME: up RUNS, down RUNS" over the sweeps the map has; with optional,
 * nothing when no sweep has the regime. */
static void regime_part(const cylstab_map *map, cylstab_regime r, int optional,
                        char *line, FILE *f) {
  int any = 0, first = 1;
  for (int k = 0; k < 3; k++)
    if (cylstab_map_regime_runs(map, summary_kinds[k], r, line, SUMMARY_LINE) ==
            CYLSTAB_OK &&
        strcmp(line, "none") != 0)
      any = 1;
  if (optional && !any)
    return;
  fprintf(f, "%s%s:", optional ? " | " : "", cylstab_regime_name(r));
  for (int k = 0; k < 3; k++)
    if (cylstab_map_regime_runs(map, summary_kinds[k], r, line, SUMMARY_LINE) ==
        CYLSTAB_OK) {
      fprintf(f, "%s %s %s", first ? "" : ",",
              cylstab_sweep_name(summary_kinds[k]), line);
      first = 0;
    }
}

int cylstab_map_write_compact(const cylstab_map *map, double hyst_tol,
                              FILE *f) {
  char *line = malloc(SUMMARY_LINE);
  if (line == NULL)
    return CYLSTAB_ERR_NOMEM;
  regime_part(map, CYLSTAB_REGIME_BEATING, 0, line, f);
  if (map->up != NULL && map->down != NULL &&
      cylstab_map_hysteresis(map, hyst_tol, line, SUMMARY_LINE) == CYLSTAB_OK)
    fprintf(f, " | hysteresis %s", line);
  regime_part(map, CYLSTAB_REGIME_IRREGULAR, 1, line, f);
  regime_part(map, CYLSTAB_REGIME_UNSETTLED, 1, line, f);
  regime_part(map, CYLSTAB_REGIME_DIVERGED, 1, line, f);
  fputc('\n', f);
  free(line);
  return ferror(f) ? CYLSTAB_ERR_IO : CYLSTAB_OK;
}
