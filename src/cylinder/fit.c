/* The calibration driver (fit.h): the global stage and NLopt's Sbplx
 * polish on the free parameters scaled to [0, 1], the identifiability
 * profiles and the Latin-hypercube comparison.
 *
 * Methods: CRS2 with local mutation (Kaelo and Ali, J. Optim. Theory
 * Appl. 130, 2006, after Price's CRS2, J. Optim. Theory Appl. 40,
 * 1983) on a Latin-hypercube population (McKay, Beckman and Conover,
 * Technometrics 21, 1979), DIRECT-L (Gablonsky and Kelley, J. Global Optim. 21,
 * 2001), MLSL on a low-discrepancy sequence (Rinnooy Kan and Timmer, Math.
 * Programming 39, 1987), Sbplx (Rowan's subplex, thesis, U. Texas 1990), the
 * last three as NLopt implements them; profiles as in profile likelihood (the
 * others re-optimized with one parameter held). */
#include "cylstab/cylinder/fit.h"

#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

const char *cylstab_fit_global_name(int g) {
  switch (g) {
  case CYLSTAB_FIT_DIRECT_L:
    return "direct-l";
  case CYLSTAB_FIT_MLSL:
    return "mlsl";
  default:
    return "crs2";
  }
}

int cylstab_fit_global_parse(const char *name, int *out) {
  for (int g = CYLSTAB_FIT_CRS2; g <= CYLSTAB_FIT_MLSL; g++)
    if (strcmp(name, cylstab_fit_global_name(g)) == 0) {
      *out = g;
      return CYLSTAB_OK;
    }
  return CYLSTAB_ERR_INPUT;
}

const char *cylstab_fit_verdict_name(int v) {
  switch (v) {
  case CYLSTAB_FIT_DETERMINED:
    return "determined";
  case CYLSTAB_FIT_BOUNDED_BELOW:
    return "bounded below";
  case CYLSTAB_FIT_BOUNDED_ABOVE:
    return "bounded above";
  case CYLSTAB_FIT_UNDETERMINED:
    return "not determined";
  case CYLSTAB_FIT_PIECES:
    return "consistent in pieces";
  case CYLSTAB_FIT_NOT_PROFILED:
    return "not profiled";
  default:
    return "none consistent";
  }
}

void cylstab_fit_opts_default(cylstab_fit_opts *o) {
  memset(o, 0, sizeof *o);
  o->seed = 1;
  o->max_evals = 0; /* 250 per free parameter (docs/fit.md) */
  /* 0.7: most of the budget explores; the polish needs a few dozen
   * evaluations per parameter to settle */
  o->global_share = 0.7;
  /* 0.05 of each parameter's (scaled) range: the polish starts inside the
   * basin the global stage found */
  o->local_step = 0.05;
  /* 1e-4 of the scaled range: below the resolution the observations give */
  o->xtol = 1e-4;
  o->global = CYLSTAB_FIT_CRS2;
  o->threads = 1;
  o->profiles = 2;
  o->profile_points = 15;
  o->profile_evals = 0; /* 20 per other free parameter */
  o->population = 0;    /* 10 (n + 1) */
  /* 3: the best point and two others apart from it, each polished */
  o->local_starts = 3;
}

/* ---- Latin hypercube ---- */

/* splitmix64 (Steele, Lea and Flood, OOPSLA 2014): a seeded generator of
 * our own, so that the sample does not depend on NLopt's state. */
static unsigned long long splitmix(unsigned long long *s) {
  unsigned long long z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static double uniform01(unsigned long long *s) {
  return (double)(splitmix(s) >> 11) * (1.0 / 9007199254740992.0);
}

/* n Latin-hypercube points of the d-dimensional unit cube (McKay, Beckman
 * and Conover, Technometrics 21, 1979) into u (n x d, row-major): in each
 * coordinate one point per stratum [i/n, (i+1)/n), uniformly within it,
 * the strata paired at random across coordinates. */
static void lhs_fill(size_t n, size_t d, unsigned long long *s, size_t *perm,
                     double *u) {
  for (size_t j = 0; j < d; j++) {
    for (size_t i = 0; i < n; i++)
      perm[i] = i;
    for (size_t i = n - 1; i > 0; i--) { /* Fisher-Yates */
      size_t k = (size_t)(splitmix(s) % (unsigned long long)(i + 1));
      size_t tmp = perm[i];
      perm[i] = perm[k];
      perm[k] = tmp;
    }
    for (size_t i = 0; i < n; i++)
      u[i * d + j] = ((double)perm[i] + uniform01(s)) / (double)n;
  }
}

/* The candidates that could not be evaluated (cylstab_fit_eval.failed):
 * how many, and why the first of them (in the order the evaluations are
 * recorded, the same for any threads). */
typedef struct fail_count {
  size_t n;
  char note[256];
} fail_count;

static void fail_add(fail_count *fc, const char *note) {
  if (fc->n++ == 0)
    snprintf(fc->note, sizeof fc->note, "%s", note);
}

static void fail_merge(fail_count *to, const fail_count *from) {
  if (from->n > 0 && to->n == 0)
    snprintf(to->note, sizeof to->note, "%s", from->note);
  to->n += from->n;
}

/* ---- the distribution over processes (opts->dist) ---- */

/* This process computes item i of a batch of independent items. */
static int dist_mine(const cylstab_fit_opts *o, size_t i) {
  const cylstab_fit_dist *d = o != NULL ? o->dist : NULL;
  return d == NULL || d->size <= 1 || i % (size_t)d->size == (size_t)d->rank;
}

/* The indices of the n items this process computes, into mine (n
 * entries); how many. */
static size_t dist_list(const cylstab_fit_opts *o, size_t n, size_t *mine) {
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if (dist_mine(o, i))
      mine[m++] = i;
  return m;
}

/* Every process's items to every process (nothing to do alone). */
static int dist_share(const cylstab_fit_opts *o, void *items, size_t n,
                      size_t bytes, cylstab_diag *diag) {
  const cylstab_fit_dist *d = o != NULL ? o->dist : NULL;
  if (d == NULL || d->size <= 1 || n == 0)
    return CYLSTAB_OK;
  if (d->share(items, n, bytes, d->user) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "fit", 0,
                            "sharing %zu evaluations among the %d processes "
                            "failed",
                            n, d->size);
  return CYLSTAB_OK;
}

/* What one point of a batch gave (flat: shared as bytes). */
typedef struct point_res {
  double f;
  int st;
  cylstab_diag dg;
  fail_count fl;
} point_res;

/* One optimization over some of the scaled coordinates. */
typedef struct fit_ctx {
  const cylstab_fit_target *t;
  const cylstab_params *base;
  int threads;
  size_t n_opt;
  size_t idx[CYLSTAB_FIT_MAX_FREE]; /* optimized coordinate -> free index */
  double u[CYLSTAB_FIT_MAX_FREE];   /* the full scaled point (held ones) */
  size_t evals, budget;
  fail_count failed; /* over every evaluation of the context */
  int stage;
  double best_f;
  double best_u[CYLSTAB_FIT_MAX_FREE];
  cylstab_fit_eval best;
  int status;
  cylstab_diag diag;
  const cylstab_fit_opts *opts;
  size_t *shared_done; /* progress across parallel fits (NULL: evals) */
  size_t shared_total;
  double *shared_best;
  /* every point evaluated (scaled, n_free each) and its misfit, when
   * arch_u != NULL: where the polish's starts are chosen */
  double *arch_u, *arch_f;
  size_t n_arch, cap_arch;
} fit_ctx;

static void report(fit_ctx *c, double f) {
  if (c->opts == NULL || c->opts->progress == NULL)
    return;
  if (c->shared_done == NULL) {
    c->opts->progress(c->stage, c->evals, c->budget, c->best_f,
                      c->opts->progress_user);
    return;
  }
#pragma omp critical(cylstab_fit_progress)
  {
    (*c->shared_done)++;
    if (f < *c->shared_best)
      *c->shared_best = f;
    c->opts->progress(c->stage, *c->shared_done, c->shared_total,
                      *c->shared_best, c->opts->progress_user);
  }
}

/* A stop was requested (opts->cancel). */
static int cancelled(const fit_ctx *c) {
  return c->opts != NULL && c->opts->cancel != NULL && *c->opts->cancel != 0;
}

static int stop_requested(cylstab_diag *d) {
  return cylstab_diag_set(d, CYLSTAB_INTERRUPTED, "fit", 0,
                          "stopped on request");
}

static double evaluate_u(fit_ctx *c, const double *u_full,
                         cylstab_fit_eval *ev) {
  if (cancelled(c)) {
    if (c->status == CYLSTAB_OK)
      c->status = stop_requested(&c->diag);
    return HUGE_VAL;
  }
  double x[CYLSTAB_FIT_MAX_FREE];
  for (size_t i = 0; i < c->t->n_free; i++)
    x[i] = cylstab_fit_unscale(&c->t->free[i], u_full[i]);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_fit_evaluate(c->t, c->base, x, c->threads, ev, &d);
  if (st != CYLSTAB_OK) {
    ev->failed = 0; /* an error, not a candidate that failed */
    if (c->status == CYLSTAB_OK) {
      c->status = st;
      c->diag = d;
    }
    return HUGE_VAL;
  }
  return ev->misfit;
}

/* One evaluated point u (full, scaled) with misfit f into the context:
 * the count, the best (strictly: the first of equal misfits stays), the
 * archive, the progress. */
static void record(fit_ctx *c, const double *u, double f,
                   const cylstab_fit_eval *ev) {
  c->evals++;
  if (ev != NULL && ev->failed)
    fail_add(&c->failed, ev->note);
  if (f < c->best_f) {
    c->best_f = f;
    memcpy(c->best_u, u, c->t->n_free * sizeof *u);
    if (ev != NULL)
      c->best = *ev;
  }
  if (c->arch_u != NULL && c->n_arch < c->cap_arch) {
    memcpy(c->arch_u + c->n_arch * c->t->n_free, u, c->t->n_free * sizeof *u);
    c->arch_f[c->n_arch++] = f;
  }
  report(c, f);
}

/* One point u (full, scaled) evaluated on c->threads and recorded. */
static double eval_one(fit_ctx *c, const double *u) {
  cylstab_fit_eval *ev = malloc(sizeof *ev);
  if (ev == NULL) {
    c->status = CYLSTAB_ERR_NOMEM;
    return HUGE_VAL;
  }
  double f = evaluate_u(c, u, ev);
  record(c, u, f, ev);
  free(ev);
  return f;
}

static double objective(unsigned n, const double *v, double *grad, void *data) {
  (void)grad;
  fit_ctx *c = data;
  double u[CYLSTAB_FIT_MAX_FREE];
  memcpy(u, c->u, sizeof u);
  for (unsigned k = 0; k < n; k++)
    u[c->idx[k]] = fmin(1.0, fmax(0.0, v[k]));
  return eval_one(c, u);
}

static void ctx_init(fit_ctx *c, const cylstab_fit_target *t,
                     const cylstab_params *base, const cylstab_fit_opts *o,
                     int threads) {
  memset(c, 0, sizeof *c);
  c->t = t;
  c->base = base;
  c->threads = threads;
  c->best_f = HUGE_VAL;
  c->status = CYLSTAB_OK;
  c->opts = o;
  cylstab_diag_clear(&c->diag);
}

/* A context of its own for one job of a parallel stage (a polish start, a
 * profile value), counting into the stage's shared progress and best; NULL
 * when out of memory. */
static fit_ctx *job_ctx_new(const cylstab_fit_target *t,
                            const cylstab_params *base,
                            const cylstab_fit_opts *o, int threads, int stage,
                            size_t *done, size_t total, double *shared_best) {
  fit_ctx *c = malloc(sizeof *c);
  if (c == NULL)
    return NULL;
  ctx_init(c, t, base, o, threads);
  c->stage = stage;
  c->shared_done = done;
  c->shared_total = total;
  c->shared_best = shared_best;
  return c;
}

/* Run NLopt algorithm alg over the coordinates c->idx from v0 with
 * budget evaluations; the best point is in c. */
static int run_nlopt(fit_ctx *c, nlopt_algorithm alg, const double *v0,
                     size_t budget, double step, double xtol, int *code) {
  unsigned n = (unsigned)c->n_opt;
  nlopt_opt opt = nlopt_create(alg, n);
  if (opt == NULL)
    return CYLSTAB_ERR_NOMEM;
  double lo[CYLSTAB_FIT_MAX_FREE], hi[CYLSTAB_FIT_MAX_FREE],
      v[CYLSTAB_FIT_MAX_FREE];
  for (unsigned k = 0; k < n; k++) {
    lo[k] = 0.0;
    hi[k] = 1.0;
    v[k] = v0[k];
  }
  nlopt_opt local = NULL;
  int ok = nlopt_set_lower_bounds(opt, lo) > 0 &&
           nlopt_set_upper_bounds(opt, hi) > 0 &&
           nlopt_set_min_objective(opt, objective, c) > 0 &&
           nlopt_set_maxeval(opt, (int)budget) > 0 &&
           /* a misfit of 0 meets every observation: nothing is better */
           nlopt_set_stopval(opt, 0.0) > 0;
  if (ok && alg == NLOPT_LN_SBPLX)
    ok = nlopt_set_initial_step1(opt, step) > 0 &&
         nlopt_set_xtol_abs1(opt, xtol) > 0;
  if (ok && alg == NLOPT_G_MLSL_LDS) {
    local = nlopt_create(NLOPT_LN_SBPLX, n);
    ok = local != NULL && nlopt_set_xtol_abs1(local, 1e-3) > 0 &&
         nlopt_set_initial_step1(local, step) > 0 &&
         nlopt_set_local_optimizer(opt, local) > 0;
  }
  c->budget = budget;
  c->evals = 0;
  int st = CYLSTAB_OK;
  if (!ok)
    st = CYLSTAB_ERR_SOLVER;
  else {
    double f;
    nlopt_result r = nlopt_optimize(opt, v, &f);
    *code = (int)r;
    /* running out of evaluations or being stopped is the normal end;
     * NLopt's own failures (bad arguments, out of memory) are errors,
     * "roundoff limited" is a result */
    if (r == NLOPT_OUT_OF_MEMORY)
      st = CYLSTAB_ERR_NOMEM;
    else if (r == NLOPT_INVALID_ARGS)
      st = CYLSTAB_ERR_SOLVER;
  }
  nlopt_destroy(local);
  nlopt_destroy(opt);
  if (c->status != CYLSTAB_OK)
    return c->status;
  return st;
}

static nlopt_algorithm global_alg(int g) {
  switch (g) {
  case CYLSTAB_FIT_DIRECT_L:
    return NLOPT_GN_DIRECT_L;
  case CYLSTAB_FIT_MLSL:
    return NLOPT_G_MLSL_LDS;
  default:
    return NLOPT_GN_CRS2_LM;
  }
}

/* ---- the global stage: CRS2 with local mutation ---- */

/* Evaluate the m full scaled points U (m x n_free) into f, side by side
 * over c->threads (each evaluation on one thread), then record them in
 * index order: the same counts, best and archive for any threads. */
static int eval_points(fit_ctx *c, const double *U, size_t m, double *f) {
  size_t d = c->t->n_free;
  point_res *res = calloc(m, sizeof *res);
  size_t *mine = malloc(m * sizeof *mine);
  if (res == NULL || mine == NULL) {
    free(res);
    free(mine);
    return CYLSTAB_ERR_NOMEM;
  }
  /* this process's share of the points (all of them alone) */
  size_t nm = dist_list(c->opts, m, mine);
  long nm_l = (long)nm;
  int par = c->threads > 1 && nm > 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(c->threads) if (par)
  for (long k = 0; k < nm_l; k++) {
    size_t i = mine[k];
    point_res *r = &res[i];
    double x[CYLSTAB_FIT_MAX_FREE];
    for (size_t j = 0; j < d; j++)
      x[j] = cylstab_fit_unscale(&c->t->free[j], U[i * d + j]);
    cylstab_diag_clear(&r->dg);
    int stop = cancelled(c);
    cylstab_fit_eval *ev = stop ? NULL : malloc(sizeof *ev);
    r->st = stop ? stop_requested(&r->dg)
            : ev == NULL
                ? CYLSTAB_ERR_NOMEM
                : cylstab_fit_evaluate(c->t, c->base, x, par ? 1 : c->threads,
                                       ev, &r->dg);
    r->f = r->st == CYLSTAB_OK ? ev->misfit : HUGE_VAL;
    if (r->st == CYLSTAB_OK && ev->failed)
      fail_add(&r->fl, ev->note);
    free(ev);
  }
  free(mine);
  cylstab_diag sd;
  int sst = dist_share(c->opts, res, m, sizeof *res, &sd);
  if (sst != CYLSTAB_OK) {
    free(res);
    if (c->status == CYLSTAB_OK) {
      c->status = sst;
      c->diag = sd;
    }
    return c->status;
  }
  for (size_t i = 0; i < m; i++) {
    f[i] = res[i].f;
    if (res[i].st != CYLSTAB_OK && c->status == CYLSTAB_OK) {
      c->status = res[i].st;
      c->diag = res[i].dg;
    }
    fail_merge(&c->failed, &res[i].fl);
    record(c, U + i * d, f[i], NULL);
  }
  free(res);
  return c->status;
}

/* CRS2 with local mutation (Kaelo and Ali 2006, after Price's controlled
 * random search, 1983) over all free coordinates, budget evaluations,
 * from a population of pop points: u0 (the start) and a Latin hypercube
 * for the rest, evaluated side by side. Each step: the best point x_l and
 * n others drawn from the population; the trial is the reflection
 * 2 G - x_n of the last through the centroid G of x_l and the n - 1 others;
 * when it leaves the cube or is no better than the worst point, the local
 * mutation x_l + w (x_l - trial) (w uniform in [0, 1] per coordinate,
 * clipped to the cube) is tried instead; a trial better than the worst
 * point replaces it. Trials are sequential (each evaluation on
 * c->threads). Written here, not NLopt's NLOPT_GN_CRS2_LM: that one draws
 * its population at random inside the optimizer and takes none from the
 * caller, so it can neither start from the Latin hypercube nor evaluate
 * the population side by side on the threads. */
static int crs2_lm(fit_ctx *c, const double *u0, size_t pop, size_t budget,
                   unsigned long long *rng) {
  size_t n = c->t->n_free;
  if (pop > budget)
    pop = budget;
  double *U = malloc(pop * n * sizeof *U);
  double *F = malloc(pop * sizeof *F);
  size_t *perm = malloc(pop * sizeof *perm);
  if (U == NULL || F == NULL || perm == NULL) {
    free(U);
    free(F);
    free(perm);
    return CYLSTAB_ERR_NOMEM;
  }
  c->budget = budget;
  lhs_fill(pop, n, rng, perm, U);
  memcpy(U, u0, n * sizeof *U);
  /* the start first: where it meets every observation (misfit 0, the
   * least there is) the search ends there (it ran its whole budget) */
  int st = eval_points(c, U, 1, F);
  if (st == CYLSTAB_OK && !(F[0] <= 0.0))
    st = eval_points(c, U + n, pop - 1, F + 1);
  else
    pop = 0;
  while (st == CYLSTAB_OK && pop > n && c->evals < budget &&
         !(c->best_f <= 0.0)) {
    size_t l = 0, h = 0;
    for (size_t i = 1; i < pop; i++) {
      if (F[i] < F[l])
        l = i;
      if (F[i] >= F[h])
        h = i;
    }
    /* n distinct others (a partial Fisher-Yates over the rest) */
    size_t m = 0;
    for (size_t i = 0; i < pop; i++)
      if (i != l)
        perm[m++] = i;
    for (size_t k = 0; k < n; k++) {
      size_t r = k + (size_t)(splitmix(rng) % (unsigned long long)(m - k));
      size_t tmp = perm[k];
      perm[k] = perm[r];
      perm[r] = tmp;
    }
    double g[CYLSTAB_FIT_MAX_FREE], trial[CYLSTAB_FIT_MAX_FREE];
    int inside = 1;
    for (size_t j = 0; j < n; j++) {
      double sum = U[l * n + j];
      for (size_t k = 0; k + 1 < n; k++)
        sum += U[perm[k] * n + j];
      g[j] = sum / (double)n;
      trial[j] = 2.0 * g[j] - U[perm[n - 1] * n + j];
      inside = inside && trial[j] >= 0.0 && trial[j] <= 1.0;
    }
    double f = HUGE_VAL;
    if (inside)
      f = eval_one(c, trial);
    if (!(f < F[h]) && c->status == CYLSTAB_OK && c->evals < budget) {
      for (size_t j = 0; j < n; j++) {
        double w = uniform01(rng);
        double v = U[l * n + j] + w * (U[l * n + j] - trial[j]);
        trial[j] = fmin(1.0, fmax(0.0, v));
      }
      f = eval_one(c, trial);
    }
    if (f < F[h]) {
      memcpy(U + h * n, trial, n * sizeof *U);
      F[h] = f;
    }
    st = c->status;
  }
  free(U);
  free(F);
  free(perm);
  return st;
}

/* ---- the polish: Sbplx from several starts, restarted ---- */

typedef struct polish_job {
  double u0[CYLSTAB_FIT_MAX_FREE], f0;
  size_t budget, evals;
  fail_count failed;
  double best_f, best_u[CYLSTAB_FIT_MAX_FREE];
  int code, status;
  cylstab_diag diag;
} polish_job;

/* Sbplx from u0 until its budget is spent: each time it stops (its steps
 * below xtol on a flat step of the misfit) it is started again from its
 * best point, with the initial step local_step after an improvement and
 * twice the last step after none, until a step of half the cube finds
 * nothing better. */
static void polish_run(const cylstab_fit_target *t, const cylstab_params *base,
                       const cylstab_fit_opts *o, int threads, size_t *done,
                       size_t total, double *shared_best, polish_job *jb) {
  fit_ctx *c = job_ctx_new(t, base, o, threads, CYLSTAB_FIT_STAGE_LOCAL, done,
                           total, shared_best);
  if (c == NULL) {
    jb->status = CYLSTAB_ERR_NOMEM;
    return;
  }
  c->n_opt = t->n_free;
  for (size_t i = 0; i < t->n_free; i++)
    c->idx[i] = i;
  memcpy(c->u, jb->u0, sizeof c->u);
  c->best_f = jb->f0;
  memcpy(c->best_u, jb->u0, sizeof c->best_u);
  double step = o->local_step;
  size_t used = 0;
  while (used < jb->budget && !(c->best_f <= 0.0)) {
    double from = c->best_f, v[CYLSTAB_FIT_MAX_FREE];
    memcpy(v, c->best_u, sizeof v);
    int st = run_nlopt(c, NLOPT_LN_SBPLX, v, jb->budget - used, step, o->xtol,
                       &jb->code);
    used += c->evals;
    if (st != CYLSTAB_OK) {
      jb->status = st;
      jb->diag = c->diag;
      break;
    }
    if (c->evals == 0)
      break;
    if (c->best_f < from)
      step = o->local_step;
    else if ((step *= 2.0) > 0.5)
      break;
  }
  jb->evals = used;
  jb->failed = c->failed;
  jb->best_f = c->best_f;
  memcpy(jb->best_u, c->best_u, sizeof jb->best_u);
  free(c);
}

/* The polish's starts: the best points of the archive (f, u: n points of
 * d coordinates), in increasing misfit (the first of equal ones first),
 * each farther than sep (max norm) from those chosen before; at most k. */
static size_t polish_starts(const double *u, const double *f, size_t n,
                            size_t d, size_t k, double sep, polish_job *jobs) {
  size_t got = 0;
  unsigned char *used = calloc(n, 1);
  if (used == NULL)
    return 0;
  while (got < k) {
    size_t b = n;
    for (size_t i = 0; i < n; i++)
      if (!used[i] && isfinite(f[i]) && (b == n || f[i] < f[b]))
        b = i;
    if (b == n)
      break;
    used[b] = 1;
    int far = 1;
    for (size_t g = 0; g < got && far; g++) {
      double dist = 0.0;
      for (size_t j = 0; j < d; j++)
        dist = fmax(dist, fabs(u[b * d + j] - jobs[g].u0[j]));
      far = dist > sep;
    }
    if (!far)
      continue;
    memset(&jobs[got], 0, sizeof jobs[got]);
    memcpy(jobs[got].u0, u + b * d, d * sizeof *u);
    jobs[got].f0 = f[b];
    jobs[got].status = CYLSTAB_OK;
    cylstab_diag_clear(&jobs[got].diag);
    got++;
  }
  free(used);
  return got;
}

/* The set x once more with every edge solved, however far off (the
 * optimizer's evaluations skip the solve beyond edge_exact): what is
 * reported. */
static int evaluate_exact(const cylstab_fit_target *t,
                          const cylstab_params *base, const double *x,
                          int threads, cylstab_fit_eval *out,
                          cylstab_diag *diag) {
  cylstab_fit_target *exact = malloc(sizeof *exact);
  cylstab_fit_eval *ev = malloc(sizeof *ev);
  if (exact == NULL || ev == NULL) {
    free(exact);
    free(ev);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "fit", 0, "out of memory");
  }
  *exact = *t;
  exact->edge_exact = INFINITY;
  int st = cylstab_fit_evaluate(exact, base, x, threads, ev, diag);
  if (st == CYLSTAB_OK)
    *out = *ev;
  free(exact);
  free(ev);
  return st;
}

/* ---- profiles ---- */

typedef struct profile_job {
  size_t par, k;
  double value, misfit;
  unsigned long long met;
  double u[CYLSTAB_FIT_MAX_FREE];
  cylstab_fit_eval ev;
  size_t evals;
  fail_count failed;
  int status;
  cylstab_diag diag;
} profile_job;

static void profile_run(const cylstab_fit_target *t, const cylstab_params *base,
                        const cylstab_fit_opts *o, const double *best_u,
                        int threads, size_t *done, size_t total,
                        double *shared_best, profile_job *jb) {
  fit_ctx *c = job_ctx_new(t, base, o, threads, CYLSTAB_FIT_STAGE_PROFILE, done,
                           total, shared_best);
  if (c == NULL) {
    jb->status = CYLSTAB_ERR_NOMEM;
    return;
  }
  memcpy(c->u, best_u, sizeof c->u);
  c->u[jb->par] = cylstab_fit_scale(&t->free[jb->par], jb->value);
  size_t n_other = t->n_free - 1;
  if (o->profiles == 1 || n_other == 0) {
    c->n_opt = 0;
    cylstab_fit_eval *ev = malloc(sizeof *ev);
    if (ev == NULL) {
      jb->status = CYLSTAB_ERR_NOMEM;
      free(c);
      return;
    }
    double f = evaluate_u(c, c->u, ev);
    c->evals = 1;
    if (f < HUGE_VAL && ev->failed)
      fail_add(&c->failed, ev->note);
    c->best_f = f;
    c->best = *ev;
    memcpy(c->best_u, c->u, sizeof c->u);
    free(ev);
    report(c, f);
  } else {
    double v0[CYLSTAB_FIT_MAX_FREE];
    for (size_t i = 0, k = 0; i < t->n_free; i++)
      if (i != jb->par) {
        c->idx[k] = i;
        v0[k++] = best_u[i];
      }
    c->n_opt = n_other;
    size_t budget = o->profile_evals > 0 ? o->profile_evals : 20 * n_other;
    int code = 0;
    int st =
        run_nlopt(c, NLOPT_LN_SBPLX, v0, budget, o->local_step, o->xtol, &code);
    if (st != CYLSTAB_OK) {
      jb->status = st;
      jb->diag = c->diag;
    }
  }
  if (c->status != CYLSTAB_OK && jb->status == CYLSTAB_OK) {
    jb->status = c->status;
    jb->diag = c->diag;
  }
  jb->misfit = c->best_f;
  jb->met = c->best.met;
  jb->ev = c->best;
  memcpy(jb->u, c->best_u, sizeof jb->u);
  jb->evals = c->evals;
  jb->failed = c->failed;
  free(c);
}

size_t cylstab_fit_profile_pieces(const cylstab_fit_profile *pr,
                                  const cylstab_fit_free *f, double *lo,
                                  double *hi, size_t max) {
  size_t n = 0;
  for (size_t k = 0; k < pr->n; k++) {
    if (!pr->consistent[k])
      continue;
    size_t e = k;
    while (e + 1 < pr->n && pr->consistent[e + 1])
      e++;
    if (n < max) {
      lo[n] = k > 0 ? pr->value[k - 1] : f->lo;
      hi[n] = e + 1 < pr->n ? pr->value[e + 1] : f->hi;
    }
    n++;
    k = e;
  }
  return n;
}

/* quick: the profile was one at a time (the others held), which can show
 * a range not determined but cannot bound one */
static void profile_verdict(cylstab_fit_profile *pr, const cylstab_fit_free *f,
                            int quick) {
  size_t kmin = pr->n, kmax = 0;
  for (size_t k = 0; k < pr->n; k++)
    if (pr->consistent[k]) {
      if (kmin == pr->n)
        kmin = k;
      kmax = k;
    }
  if (kmin == pr->n) {
    pr->verdict = CYLSTAB_FIT_NO_CONSISTENT;
    pr->lo = pr->hi = NAN;
    return;
  }
  int c0 = pr->consistent[0], c1 = pr->consistent[pr->n - 1];
  pr->verdict = c0 && c1 ? CYLSTAB_FIT_UNDETERMINED
                : c0     ? CYLSTAB_FIT_BOUNDED_ABOVE
                : c1     ? CYLSTAB_FIT_BOUNDED_BELOW
                         : CYLSTAB_FIT_DETERMINED;
  pr->lo = kmin > 0 ? pr->value[kmin - 1] : f->lo;
  pr->hi = kmax + 1 < pr->n ? pr->value[kmax + 1] : f->hi;
  /* "determined" (or bounded) only when the consistent values are one
   * interval */
  for (size_t k = kmin; k <= kmax; k++)
    if (!pr->consistent[k] && pr->verdict != CYLSTAB_FIT_UNDETERMINED) {
      pr->verdict = CYLSTAB_FIT_PIECES;
      break;
    }
  if (quick && pr->verdict != CYLSTAB_FIT_UNDETERMINED)
    pr->verdict = CYLSTAB_FIT_NOT_PROFILED;
}

static int profiles(const cylstab_fit_target *t, const cylstab_params *base,
                    const cylstab_fit_opts *o, cylstab_fit_result *out,
                    double *best_u, cylstab_diag *diag) {
  size_t P = o->profile_points, nj = t->n_free * P;
  profile_job *jobs = calloc(nj, sizeof *jobs);
  if (jobs == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "fit", 0, "out of memory");
  for (size_t i = 0; i < t->n_free; i++)
    for (size_t k = 0; k < P; k++) {
      profile_job *jb = &jobs[i * P + k];
      jb->par = i;
      jb->k = k;
      jb->value = cylstab_fit_unscale(&t->free[i], (double)k / (double)(P - 1));
      jb->status = CYLSTAB_OK;
      cylstab_diag_clear(&jb->diag);
    }
  size_t done = 0;
  double shared_best = out->misfit_search;
  size_t budgets[3];
  cylstab_fit_stage_budgets(t, o, budgets);
  size_t total = budgets[2];
  /* this process's share of the fits (all of them alone) */
  size_t *mine = malloc(nj * sizeof *mine);
  if (mine == NULL) {
    free(jobs);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "fit", 0, "out of memory");
  }
  size_t nm = dist_list(o, nj, mine);
  int par = o->threads > 1 && nm > 1;
  long nm_l = (long)nm;
  /* parallel over the independent fits, each evaluation on one thread;
   * with one thread, the same fits one after the other: the same work and
   * results either way */
#pragma omp parallel for schedule(dynamic, 1) num_threads(o->threads) if (par)
  for (long k = 0; k < nm_l; k++)
    profile_run(t, base, o, best_u, 1, &done, total, &shared_best,
                &jobs[mine[k]]);
  free(mine);
  int st = dist_share(o, jobs, nj, sizeof *jobs, diag);
  if (st != CYLSTAB_OK) {
    free(jobs);
    return st;
  }
  fail_count fc = {out->evaluations_failed, ""};
  snprintf(fc.note, sizeof fc.note, "%s", out->failed_note);
  for (size_t j = 0; j < nj; j++) {
    out->evaluations += jobs[j].evals;
    fail_merge(&fc, &jobs[j].failed);
    if (st == CYLSTAB_OK && jobs[j].status != CYLSTAB_OK) {
      st = jobs[j].status;
      if (diag != NULL)
        *diag = jobs[j].diag;
    }
  }
  out->evaluations_failed = fc.n;
  snprintf(out->failed_note, sizeof out->failed_note, "%s", fc.note);
  if (st != CYLSTAB_OK) {
    free(jobs);
    return st;
  }
  /* a profile point better than the best replaces it (the first of equal
   * ones, in job order) */
  size_t better = nj;
  for (size_t j = 0; j < nj; j++)
    if (jobs[j].misfit < out->misfit_search &&
        (better == nj || jobs[j].misfit < jobs[better].misfit))
      better = j;
  if (better < nj) {
    out->misfit_search = jobs[better].misfit;
    memcpy(best_u, jobs[better].u, CYLSTAB_FIT_MAX_FREE * sizeof *best_u);
    for (size_t i = 0; i < t->n_free; i++)
      out->x[i] = cylstab_fit_unscale(&t->free[i], best_u[i]);
    out->improved_by_profile = 1;
    int est = evaluate_exact(t, base, out->x, o->threads, &out->best, diag);
    if (est != CYLSTAB_OK) {
      free(jobs);
      return est;
    }
  }
  out->n_profiles = t->n_free;
  for (size_t i = 0; i < t->n_free; i++) {
    cylstab_fit_profile *pr = &out->profile[i];
    memset(pr, 0, sizeof *pr);
    snprintf(pr->key, sizeof pr->key, "%s", t->free[i].key);
    /* the grid values and the best point itself, in increasing value
     * (a grid value equal to the best one is the best point) */
    pr->value[0] = out->x[i];
    pr->misfit[0] = out->misfit_search;
    pr->met[0] = out->best.met;
    pr->n = 1;
    for (size_t k = 0; k < P; k++) {
      const profile_job *jb = &jobs[i * P + k];
      if (jb->value == out->x[i])
        continue;
      size_t pos = pr->n;
      while (pos > 0 && pr->value[pos - 1] > jb->value) {
        pr->value[pos] = pr->value[pos - 1];
        pr->misfit[pos] = pr->misfit[pos - 1];
        pr->met[pos] = pr->met[pos - 1];
        pos--;
      }
      pr->value[pos] = jb->value;
      pr->misfit[pos] = jb->misfit;
      pr->met[pos] = jb->met;
      pr->n++;
    }
    for (size_t k = 0; k < pr->n; k++)
      pr->consistent[k] =
          (pr->met[k] & out->best.met) == out->best.met &&
          pr->misfit[k] <= out->misfit_search + CYLSTAB_FIT_PROFILE_DELTA;
    profile_verdict(pr, &t->free[i], o->profiles == 1 && t->n_free > 1);
  }
  free(jobs);
  return CYLSTAB_OK;
}

static int check_dist(const cylstab_fit_opts *o, cylstab_diag *diag) {
  const cylstab_fit_dist *d = o->dist;
  if (d != NULL && (d->size < 1 || d->rank < 0 || d->rank >= d->size ||
                    (d->size > 1 && d->share == NULL)))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", 0,
                            "dist: rank %d of %d processes (0 <= rank < "
                            "size) and a share function",
                            d->rank, d->size);
  return CYLSTAB_OK;
}

static int check_opts(const cylstab_fit_target *t, const cylstab_fit_opts *o,
                      cylstab_diag *diag) {
  if (check_dist(o, diag) != CYLSTAB_OK)
    return CYLSTAB_ERR_INPUT;
  if (o->threads < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", 0,
                            "threads must be >= 1 (got %d)", o->threads);
  if (!(o->global_share >= 0.0 && o->global_share <= 1.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", 0,
                            "global_share must be in [0, 1] (got %g)",
                            o->global_share);
  if (o->profiles && (o->profile_points < 3 ||
                      o->profile_points + 1 > CYLSTAB_FIT_MAX_PROFILE))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", 0,
                            "profile_points must be in [3, %d] (got %zu)",
                            CYLSTAB_FIT_MAX_PROFILE - 1, o->profile_points);
  if (t->n_free < 1 || t->n_free > CYLSTAB_FIT_MAX_FREE || t->n_obs < 1 ||
      t->n_obs > CYLSTAB_FIT_MAX_OBS)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", 0,
                            "a target needs 1..%d free parameters and 1..%d "
                            "observations",
                            CYLSTAB_FIT_MAX_FREE, CYLSTAB_FIT_MAX_OBS);
  return CYLSTAB_OK;
}

void cylstab_fit_stage_budgets(const cylstab_fit_target *t,
                               const cylstab_fit_opts *o, size_t out[3]) {
  size_t n = t->n_free;
  size_t budget = o->max_evals > 0 ? o->max_evals : 250 * n;
  out[0] = (size_t)floor(o->global_share * (double)budget + 0.5);
  out[1] = budget - out[0];
  size_t per = o->profiles == 1 || n <= 1
                   ? 1
                   : (o->profile_evals > 0 ? o->profile_evals : 20 * (n - 1));
  out[2] = o->profiles ? n * o->profile_points * per : 0;
}

int cylstab_fit_run(const cylstab_fit_target *t, const cylstab_params *base,
                    const cylstab_fit_opts *o, cylstab_fit_result *out,
                    cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  int st = check_opts(t, o, diag);
  if (st != CYLSTAB_OK)
    return st;
  double t0 = now_s();
  size_t n = t->n_free;
  size_t stage[3];
  cylstab_fit_stage_budgets(t, o, stage);
  size_t b_global = stage[0], b_local = stage[1];
  fit_ctx *c = malloc(sizeof *c);
  if (c == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "fit", 0, "out of memory");
  ctx_init(c, t, base, o, o->threads);
  c->n_opt = n;
  double v0[CYLSTAB_FIT_MAX_FREE];
  for (size_t i = 0; i < n; i++) {
    c->idx[i] = i;
    /* the start: the value of the parameter set, inside the bounds */
    double v = NAN;
    cylstab_params_get_number(base, t->free[i].key, &v, NULL);
    v0[i] = isfinite(v) ? cylstab_fit_scale(&t->free[i], v) : 0.5;
    c->u[i] = v0[i];
  }
  nlopt_srand(o->seed);
  unsigned long long rng = (unsigned long long)o->seed;
  size_t used = 0;
  c->cap_arch = b_global > 0 ? b_global : 1;
  c->arch_u = malloc(c->cap_arch * n * sizeof *c->arch_u);
  c->arch_f = malloc(c->cap_arch * sizeof *c->arch_f);
  if (c->arch_u == NULL || c->arch_f == NULL)
    st = CYLSTAB_ERR_NOMEM;
  if (st == CYLSTAB_OK && b_global > 0) {
    c->stage = CYLSTAB_FIT_STAGE_GLOBAL;
    if (o->global == CYLSTAB_FIT_CRS2) {
      size_t pop = o->population > 0 ? o->population : 10 * (n + 1);
      st = crs2_lm(c, v0, pop, b_global, &rng);
    } else
      st = run_nlopt(c, global_alg(o->global), v0, b_global, o->local_step,
                     o->xtol, &out->nlopt_global);
    used += c->evals;
  }
  if (st == CYLSTAB_OK && b_global == 0) {
    /* no global stage: the polish starts from the start itself */
    memcpy(c->best_u, v0, sizeof v0);
    memcpy(c->arch_u, v0, n * sizeof *v0);
    c->arch_f[0] = 0.0;
    c->n_arch = 1;
  }
  polish_job *jobs = NULL;
  size_t nj = 0;
  if (st == CYLSTAB_OK && b_local > 0) {
    size_t k = o->local_starts > 0 ? o->local_starts : 1;
    jobs = malloc(k * sizeof *jobs);
    if (jobs == NULL)
      st = CYLSTAB_ERR_NOMEM;
    else
      nj = polish_starts(c->arch_u, c->arch_f, c->n_arch, n, k,
                         2.0 * o->local_step, jobs);
    if (st == CYLSTAB_OK && b_global == 0 && nj == 1)
      jobs[0].f0 = HUGE_VAL; /* not evaluated yet */
  }
  /* a global stage that met every observation leaves nothing to polish */
  if (st == CYLSTAB_OK && b_global > 0 && c->best_f <= 0.0)
    nj = 0;
  if (st == CYLSTAB_OK && nj > 0) {
    for (size_t j = 0; j < nj; j++)
      jobs[j].budget = b_local / nj + (j == 0 ? b_local % nj : 0);
    size_t done = 0;
    double shared_best = c->best_f;
    /* this process's share of the starts (all of them alone) */
    size_t *mine = malloc(nj * sizeof *mine);
    size_t nm = mine != NULL ? dist_list(o, nj, mine) : 0;
    if (mine == NULL) {
      st = cylstab_diag_set(&c->diag, CYLSTAB_ERR_NOMEM, "fit", 0,
                            "out of memory");
      c->status = st;
    }
    int par = o->threads > 1 && nm > 1;
    int inner = !par                   ? o->threads
                : o->threads > (int)nm ? o->threads / (int)nm
                                       : 1;
    long nm_l = (long)nm;
    /* the starts side by side, each its own fit, stored by index: the
     * same results for any threads */
#pragma omp parallel for schedule(dynamic, 1) num_threads(o->threads) if (par)
    for (long k = 0; k < nm_l; k++)
      polish_run(t, base, o, inner, &done, b_local, &shared_best,
                 &jobs[mine[k]]);
    free(mine);
    cylstab_diag sd;
    int sst =
        st != CYLSTAB_OK ? st : dist_share(o, jobs, nj, sizeof *jobs, &sd);
    if (st == CYLSTAB_OK && sst != CYLSTAB_OK) {
      st = sst;
      c->status = sst;
      c->diag = sd;
      nj = 0;
    }
    for (size_t j = 0; j < nj; j++) {
      used += jobs[j].evals;
      fail_merge(&c->failed, &jobs[j].failed);
      if (st == CYLSTAB_OK && jobs[j].status != CYLSTAB_OK) {
        st = jobs[j].status;
        c->status = st;
        c->diag = jobs[j].diag;
      }
      if (jobs[j].best_f < c->best_f) {
        c->best_f = jobs[j].best_f;
        memcpy(c->best_u, jobs[j].best_u, sizeof c->best_u);
      }
    }
    out->nlopt_local = jobs[0].code;
  }
  free(jobs);
  free(c->arch_u);
  free(c->arch_f);
  if (st != CYLSTAB_OK) {
    if (diag != NULL && c->status != CYLSTAB_OK)
      *diag = c->diag;
    else if (st != CYLSTAB_OK)
      cylstab_diag_set(diag, st, "fit", 0, "NLopt failed (code %d, %d)",
                       out->nlopt_global, out->nlopt_local);
    free(c);
    return st;
  }
  out->n_free = n;
  double best_u[CYLSTAB_FIT_MAX_FREE];
  memcpy(best_u, c->best_u, sizeof best_u);
  for (size_t i = 0; i < n; i++)
    out->x[i] = cylstab_fit_unscale(&t->free[i], best_u[i]);
  out->best = c->best;
  out->misfit_search = c->best_f;
  out->evaluations = out->evaluations_fit = used;
  out->evaluations_failed = out->evaluations_failed_fit = c->failed.n;
  snprintf(out->failed_note, sizeof out->failed_note, "%s", c->failed.note);
  free(c);
  if (used > 0 && out->evaluations_failed == used)
    return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "fit", 0,
                            "no candidate could be evaluated (all %zu "
                            "failed; the first: %s)",
                            used, out->failed_note);
  st = evaluate_exact(t, base, out->x, o->threads, &out->best, diag);
  if (st != CYLSTAB_OK)
    return st;
  out->seconds_fit = now_s() - t0;
  out->profiles = o->profiles;
  if (o->profiles)
    st = profiles(t, base, o, out, best_u, diag);
  out->seconds = now_s() - t0;
  return st;
}

int cylstab_fit_sample(const cylstab_fit_target *t, const cylstab_params *base,
                       size_t n, unsigned long seed, int threads,
                       cylstab_fit_progress_fn progress, void *progress_user,
                       cylstab_fit_result *out, cylstab_diag *diag) {
  cylstab_fit_opts o;
  cylstab_fit_opts_default(&o);
  o.seed = seed;
  o.threads = threads;
  o.progress = progress;
  o.progress_user = progress_user;
  return cylstab_fit_sample_opts(t, base, n, &o, out, diag);
}

int cylstab_fit_sample_opts(const cylstab_fit_target *t,
                            const cylstab_params *base, size_t n,
                            const cylstab_fit_opts *o, cylstab_fit_result *out,
                            cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  int threads = o->threads;
  if (n < 1 || threads < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", 0,
                            "a sample needs n >= 1 and threads >= 1");
  int dst = check_dist(o, diag);
  if (dst != CYLSTAB_OK)
    return dst;
  double t0 = now_s();
  size_t d = t->n_free;
  double *u = malloc(n * d * sizeof *u);
  size_t *perm = malloc(n * sizeof *perm);
  point_res *res = calloc(n, sizeof *res);
  cylstab_fit_eval *best = malloc(sizeof *best);
  if (u == NULL || perm == NULL || res == NULL || best == NULL) {
    free(u);
    free(perm);
    free(res);
    free(best);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "fit", 0, "out of memory");
  }
  unsigned long long s = (unsigned long long)o->seed;
  lhs_fill(n, d, &s, perm, u);
  size_t done = 0;
  double shared_best = HUGE_VAL;
  /* this process's share of the points (all of them alone; perm is free
   * again) */
  size_t nm = dist_list(o, n, perm);
  long nm_l = (long)nm;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long k = 0; k < nm_l; k++) {
    size_t i = perm[k];
    point_res *r = &res[i];
    double x[CYLSTAB_FIT_MAX_FREE];
    for (size_t j = 0; j < d; j++)
      x[j] = cylstab_fit_unscale(&t->free[j], u[i * d + j]);
    cylstab_fit_eval *ev = malloc(sizeof *ev);
    cylstab_diag_clear(&r->dg);
    r->st = ev == NULL ? CYLSTAB_ERR_NOMEM
                       : cylstab_fit_evaluate(t, base, x, 1, ev, &r->dg);
    r->f = r->st == CYLSTAB_OK ? ev->misfit : HUGE_VAL;
    if (r->st == CYLSTAB_OK && ev->failed)
      fail_add(&r->fl, ev->note);
#pragma omp critical(cylstab_fit_sample)
    {
      done++;
      if (r->f < shared_best)
        shared_best = r->f;
      if (o->progress != NULL)
        o->progress(CYLSTAB_FIT_STAGE_SAMPLE, done, nm, shared_best,
                    o->progress_user);
    }
    free(ev);
  }
  int st = dist_share(o, res, n, sizeof *res, diag);
  if (st != CYLSTAB_OK) {
    free(u);
    free(perm);
    free(res);
    free(best);
    return st;
  }
  /* the first error in the order of the points, as the fit's stages */
  cylstab_diag first;
  cylstab_diag_clear(&first);
  size_t ib = 0;
  fail_count fc = {0, ""};
  for (size_t i = 0; i < n; i++) {
    if (res[i].f < res[ib].f)
      ib = i;
    if (res[i].st != CYLSTAB_OK && st == CYLSTAB_OK) {
      st = res[i].st;
      first = res[i].dg;
    }
    fail_merge(&fc, &res[i].fl);
  }
  out->evaluations_failed = out->evaluations_failed_fit = fc.n;
  snprintf(out->failed_note, sizeof out->failed_note, "%s", fc.note);
  if (st == CYLSTAB_OK && fc.n == n)
    st = cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "fit", 0,
                          "no candidate could be evaluated (all %zu failed; "
                          "the first: %s)",
                          n, fc.note);
  else if (st == CYLSTAB_OK) {
    out->n_free = d;
    for (size_t j = 0; j < d; j++)
      out->x[j] = cylstab_fit_unscale(&t->free[j], u[ib * d + j]);
    /* the best point evaluated again for its observations, every edge
     * solved, as the fit reports its best; the sample's own misfit is the
     * search's (compare it with the fit's misfit_search) */
    out->misfit_search = res[ib].f;
    st = evaluate_exact(t, base, out->x, threads, best, diag);
    if (st == CYLSTAB_OK)
      out->best = *best;
    out->evaluations = out->evaluations_fit = n;
  } else if (diag != NULL)
    *diag = first;
  out->seconds = out->seconds_fit = now_s() - t0;
  free(u);
  free(perm);
  free(res);
  free(best);
  return st;
}
