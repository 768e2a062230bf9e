/* cylstab/cylinder/fit.h — calibration: the parameters that were not
 * measured (mu, delta, mass, Jy, ...) fitted to observed regimes, band
 * edges and amplitudes (docs/fit.md).
 *
 * A target (an INI file, cylstab_fit_target_load) names the free
 * parameters with their bounds and what was observed:
 *
 *   [free]       KEY = LO:HI[:log|:linear]   any numeric parameter key
 *   [observed]   REGIME = NU | A:B           rest, yaw-only, constant-roll,
 *                                            beating, irregular
 *                edge.R1.R2 = NU             where R1 turns into R2 as the
 *                                            speed rises (neighbours only)
 *                roll_amp | yaw_amp | roll_rate_amp | yaw_rate_amp
 *                             = NU:VALUE     rad, rad, 1/s, 1/s
 *                mod_depth = NU:VALUE        the roll envelope's depth
 *                             (env_max - env_min)/(env_max + env_min),
 *                             0 < VALUE < 1, met within amp_tol
 *   [weights]    OBSERVATION-KEY = W > 0     (default 1)
 *   [fit]        step, nu_scale, edge_tol, amp_tol, edge_search,
 *                edge_exact, sweep
 *
 * Every key of [free], [weights] and [fit] may be given once; a key of
 * [observed] may repeat (constant-roll = 2.28 and constant-roll = 2.4 are
 * two observations; a weight applies to every observation of its key).
 * The parameters that are not free come from the parameter set the caller
 * passes (--params / --set).
 *
 * What a candidate gives (cylstab_fit_evaluate): one warm sweep up in nu
 * over the grid lo, lo + step, ... hi covering every speed of the target
 * (an edge widened by edge_search on both sides), and with sweep = both
 * (the default) a sweep down beside it (two attractors coexist where they
 * differ: hysteresis). Each grid speed's regime counts as the paper's
 * regime only under the paper's rules (docs/model.md section 7): a
 * constant roll or beating whose roll frequency is outside the pendulum
 * band [pendulum_lo, pendulum_hi] w0, or whose roll is below roll_amp_min,
 * is the yaw oscillation's forced side effect and counts as yaw-only; rest
 * never counts as yaw-only.
 *
 *   regime at NU (or at every grid speed of A:B): met when the up sweep
 *     or (sweep = both) the down sweep shows it there; residual 0 when
 *     met, else the distance in nu to the nearest grid speed that shows it
 *     over nu_scale (no such speed: the whole grid span over nu_scale, plus
 *     1); an interval's residual is the root mean square over its speeds.
 *   edge.R1.R2 = NU: on the up sweep, the change from R1 (at grid speed
 *     nu_k) to R2 (at nu_{k+1}) nearest NU, then located where it is a
 *     local bifurcation:
 *       constant-roll -> beating, beating -> constant-roll: the
 *         Neimark-Sacker point of the branch of periodic orbits: the orbit
 *         solved by shooting from the sweep's settled state at the
 *         constant-roll end of the bracket, continued into the bracket
 *         (cylstab_continue), which locates the NS point by Newton to
 *         cont_locate_tol. On the default model the map's beating band
 *         2.55-2.63 lies between the first two NS points of the branch
 *         from nu = 1, 2.5477 (where the orbit loses stability: the band's
 *         lower edge; the torus appears there with a finite modulation,
 *         about 3 % deep) and 2.6365 (where it regains it, the modulation
 *         shrinking to zero: the upper edge); docs/fit.md.
 *       rest -> yaw-only, yaw-only -> rest: the Hopf point of the trivial
 *         equilibrium in the bracket (cylstab_hopf_scan, refined to
 *         hopf_tol).
 *       yaw-only <-> constant-roll: not a bifurcation but the threshold
 *         roll_amp_min (or the pendulum band) on one branch of orbits:
 *         interpolated linearly in the roll amplitude (or roll frequency)
 *         between the bracket's two speeds.
 *       beating <-> irregular: the bracket's midpoint.
 *     The NS or Hopf point is solved when the bracket's middle lies within
 *     edge_exact of the wanted speed; a candidate whose edge is further
 *     off is nowhere near meeting it, and its residual is taken from the
 *     bracket's middle, within a grid step or two of the exact one (each
 *     NS solve costs some ten shooting solves, the whole map a fraction of
 *     that). A bracket whose NS or Hopf point cannot be located falls back
 *     to its middle too (got says "grid" and why). Met when |got - NU| <=
 * edge_tol; residual (got - NU) / nu_scale; no such change on the sweep: the
 *     span over nu_scale, plus 1.
 *   amplitudes at NU: of the up sweep's settled motion at the grid speed
 *     nearest NU (roll_amp, yaw_amp: half the peak-to-peak of gamma,
 *     beta; roll_rate_amp, yaw_rate_amp: the dominant line of wx, wy over
 *     120 s sampled at 0.017 s, rates.h); met when within amp_tol
 *     (relative) of the value; residual (got - want) / (amp_tol want).
 *
 * misfit = sum over observations of weight * residual^2; reproduced when
 * every observation is met. A candidate the model refuses or whose
 * integration fails gets every residual at its largest (the span over
 * nu_scale, plus 1; amplitudes 1 / amp_tol) and the reason in note.
 *
 * The fit (cylstab_fit_run): the free parameters scaled to [0, 1] (log
 * scale where marked or where LO > 0 and HI / LO >= 10), a global stage
 * over global_share of max_evals (default 250 per free parameter): CRS2
 * with local mutation (our own, seeded) on a population of population
 * points, the start and a Latin hypercube, or NLopt's DIRECT-L or MLSL;
 * then NLopt's Sbplx polish from the local_starts best points of the
 * global stage that lie more than 2 local_step apart (initial step
 * local_step in the scaled cube), each restarted from its best point when
 * it stops (the initial step again after an improvement, twice the last
 * one after none, until a step of half the cube finds nothing), the rest
 * of the budget shared among them. Threads are used inside one
 * evaluation (the up and down sweeps side by side) and across the
 * population's points, the polish starts and the independent fits of
 * the profiles, whose results are stored by index: the result is the
 * same for any number of threads.
 *
 * Profiles (identifiability): for each free parameter, profile_points
 * values across its bounds (in its scale, the ends included), each with
 * the parameter held there and the others re-fitted by Sbplx from the best
 * point (profile_evals evaluations; quick: not re-fitted, a one-at-a-time
 * scan through the best point). A value is consistent with the
 * observations when its (re-fitted) set meets every observation the best
 * set meets and its misfit exceeds the best one by at most
 * CYLSTAB_FIT_PROFILE_DELTA = 1 (one unit of residual squared: one
 * observation a further nu_scale off; the usual rise of 1 in a profile of
 * one parameter). The best point itself is one of the profile's points.
 * Verdict: determined (the consistent values lie strictly inside the bounds:
 * both ends refused), bounded below / bounded above (one end refused), not
 * determined (both ends consistent); none (no value consistent, e.g. the best
 * point lies between grid values). The interval [lo, hi] is that of the
 * consistent values widened by one grid spacing on each side where it does not
 * reach a bound: the resolution the profile gives. A profile point better than
 * the best replaces it. */
#ifndef CYLSTAB_CYLINDER_FIT_H
#define CYLSTAB_CYLINDER_FIT_H

#include "cylstab/core/classify.h"
#include "cylstab/core/errors.h"
#include "cylstab/cylinder/params.h"

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#define CYLSTAB_FIT_MAX_FREE 8
#define CYLSTAB_FIT_MAX_OBS 32
#define CYLSTAB_FIT_MAX_PROFILE 64
#define CYLSTAB_FIT_KEY_LEN 48
/* the rise of a profile over the best misfit still consistent */
#define CYLSTAB_FIT_PROFILE_DELTA 1.0

typedef enum cylstab_fit_obs_kind {
  CYLSTAB_FIT_REGIME = 0,
  CYLSTAB_FIT_EDGE = 1,
  CYLSTAB_FIT_AMP = 2
} cylstab_fit_obs_kind;

typedef enum cylstab_fit_amp {
  CYLSTAB_FIT_ROLL_AMP = 0,
  CYLSTAB_FIT_YAW_AMP,
  CYLSTAB_FIT_ROLL_RATE_AMP,
  CYLSTAB_FIT_YAW_RATE_AMP,
  CYLSTAB_FIT_MOD_DEPTH /* the roll envelope's modulation depth, 0..1 */
} cylstab_fit_amp;

/* How an edge was located (cylstab_fit_got.how). */
typedef enum cylstab_fit_how {
  CYLSTAB_FIT_HOW_NONE = 0,  /* no such change on the sweep */
  CYLSTAB_FIT_HOW_NS,        /* Neimark-Sacker point, Newton */
  CYLSTAB_FIT_HOW_HOPF,      /* Hopf point of the equilibrium */
  CYLSTAB_FIT_HOW_THRESHOLD, /* roll_amp_min / band, interpolated */
  CYLSTAB_FIT_HOW_GRID       /* the bracket's midpoint */
} cylstab_fit_how;

/* "none", "ns", "hopf", "threshold", "grid" */
const char *cylstab_fit_how_name(int how);

typedef struct cylstab_fit_free {
  char key[CYLSTAB_FIT_KEY_LEN];
  double lo, hi;
  int log_scale;
  int line; /* in the target file */
} cylstab_fit_free;

typedef struct cylstab_fit_obs {
  char key[CYLSTAB_FIT_KEY_LEN]; /* as written */
  cylstab_fit_obs_kind kind;
  cylstab_regime regime;    /* REGIME: the regime; EDGE: the one below */
  cylstab_regime regime_hi; /* EDGE: the one above */
  cylstab_fit_amp amp;      /* AMP */
  double nu_a, nu_b;        /* the speed (nu_a == nu_b) or interval */
  double value;             /* EDGE: nu_a; AMP: the amplitude */
  double weight;
  int line;
} cylstab_fit_obs;

typedef struct cylstab_fit_target {
  size_t n_free;
  cylstab_fit_free free[CYLSTAB_FIT_MAX_FREE];
  size_t n_obs;
  cylstab_fit_obs obs[CYLSTAB_FIT_MAX_OBS];
  /* [fit] */
  double step;        /* grid step of the sweeps in nu (0.02) */
  double nu_scale;    /* a speed difference worth one unit of residual (0.05) */
  double edge_tol;    /* an edge is met within this, nu (0.01) */
  double amp_tol;     /* an amplitude is met within this, relative (0.1) */
  double edge_search; /* the sweep reaches this far past an edge (0.5) */
  double edge_exact;  /* the NS or Hopf point is solved when the bracket's
                         middle is within this of the edge's speed (0.1) */
  int sweep_both;     /* 1: up and down sweeps; 0: up only */
} cylstab_fit_target;

/* Defaults of the [fit] section, no free parameter, no observation. */
void cylstab_fit_target_default(cylstab_fit_target *t);

/* Read a target file. base: the parameter set the fit starts from (the
 * bounds are checked against each key's accepted range, and the key must
 * be numeric: cylstab_params_check_numeric). Bad input: CYLSTAB_ERR_INPUT
 * with "FILE:LINE: message" in diag (unknown key, section or regime, a
 * malformed value, a bound outside the key's range, a speed below
 * CYLSTAB_NU_MIN, an edge between regimes that are not neighbours, a key
 * of [free], [weights] or [fit] given twice, no free parameter or no
 * observation, observed speeds whose
 * sweep at [fit] step needs more than base->map_max_rows speeds or a step
 * below their resolution); t unchanged then. */
int cylstab_fit_target_load(cylstab_fit_target *t, const char *path,
                            const cylstab_params *base, cylstab_diag *diag);

/* cylstab_fit_target_load from an open stream (path names it in the
 * messages; f is not closed). */
int cylstab_fit_target_load_file(cylstab_fit_target *t, FILE *f,
                                 const char *path, const cylstab_params *base,
                                 cylstab_diag *diag);

/* The speed grid of a target: lo, hi (grid step t->step, lo a grid
 * point). */
void cylstab_fit_target_span(const cylstab_fit_target *t, double *lo,
                             double *hi);

/* What one observation gave. */
typedef struct cylstab_fit_got {
  double got;      /* EDGE: nu; AMP: the amplitude; REGIME: the fraction of
                      its speeds where it is met */
  int ok;          /* met */
  double residual; /* signed for edges and amplitudes, >= 0 for regimes */
  int how;         /* EDGE: cylstab_fit_how */
  char text[320];  /* what the candidate shows, in words */
} cylstab_fit_got;

typedef struct cylstab_fit_eval {
  double misfit;
  int reproduced;
  size_t n_obs;
  cylstab_fit_got obs[CYLSTAB_FIT_MAX_OBS];
  unsigned long long met; /* bit i: observation i met */
  int failed;             /* the candidate could not be evaluated */
  char note[256];         /* why (failed) */
} cylstab_fit_eval;

/* The misfit of the parameter set base with the free parameters of t set
 * to x (t->n_free values, in the parameters' own units). threads (>= 1):
 * the sweeps side by side when 2 or more. A candidate that the model
 * refuses or whose integration fails is not an error: out->failed, every
 * residual at its largest. Returns CYLSTAB_ERR_INPUT (x outside a bound,
 * threads < 1) or CYLSTAB_ERR_NOMEM; CYLSTAB_OK otherwise. */
int cylstab_fit_evaluate(const cylstab_fit_target *t,
                         const cylstab_params *base, const double *x,
                         int threads, cylstab_fit_eval *out,
                         cylstab_diag *diag);

/* The parameter set of a candidate: base with the free keys set to x. */
int cylstab_fit_params(const cylstab_fit_target *t, const cylstab_params *base,
                       const double *x, cylstab_params *out,
                       cylstab_diag *diag);

typedef enum cylstab_fit_global {
  CYLSTAB_FIT_CRS2 = 0, /* "crs2": NLopt GN_CRS2_LM, seeded */
  CYLSTAB_FIT_DIRECT_L, /* "direct-l": NLopt GN_DIRECT_L */
  CYLSTAB_FIT_MLSL      /* "mlsl": NLopt G_MLSL_LDS with Sbplx */
} cylstab_fit_global;

const char *cylstab_fit_global_name(int g);
int cylstab_fit_global_parse(const char *name, int *out);

/* Stages, for the progress callback. */
enum {
  CYLSTAB_FIT_STAGE_GLOBAL = 0,
  CYLSTAB_FIT_STAGE_LOCAL = 1,
  CYLSTAB_FIT_STAGE_PROFILE = 2,
  CYLSTAB_FIT_STAGE_SAMPLE = 3
};

/* After each evaluation (serialised): the stage, evaluations done of that
 * stage's budget, the best misfit so far. */
typedef void (*cylstab_fit_progress_fn)(int stage, size_t done, size_t total,
                                        double best, void *user);

/* The evaluations of a fit spread over cooperating processes (the ranks of
 * an MPI job, bin/cylstab-mpi), each running the same fit with the same
 * options: where the fit evaluates independent items side by side (the
 * global stage's population, the polish starts, the profile values, a
 * sample's points), process `rank` of `size` computes only the items i
 * with i % size == rank, then share(items, n, bytes, user) must give every
 * process every item (n items of `bytes` bytes each, flat, no pointers;
 * item i as computed by process i % size) and return 0, nonzero if that
 * failed (the fit then fails with CYLSTAB_ERR_SOLVER). Everything else runs
 * on every process alike, so every process ends with the same result, the
 * one a single process gives. */
typedef int (*cylstab_fit_share_fn)(void *items, size_t n, size_t bytes,
                                    void *user);

typedef struct cylstab_fit_dist {
  int rank, size; /* 0 <= rank < size */
  cylstab_fit_share_fn share;
  void *user;
} cylstab_fit_dist;

typedef struct cylstab_fit_opts {
  unsigned long seed;    /* the random numbers (CRS2; NLopt's for MLSL) */
  size_t max_evals;      /* global + local (0: 250 per free parameter) */
  double global_share;   /* of max_evals for the global stage (0.7) */
  double local_step;     /* Sbplx's initial step in the scaled cube (0.05) */
  double xtol;           /* Sbplx's stop: change in the scaled cube (1e-4) */
  int global;            /* cylstab_fit_global */
  int threads;           /* >= 1 */
  int profiles;          /* 0 none, 1 quick (one at a time), 2 re-fitted */
  size_t profile_points; /* values per parameter (15) */
  size_t profile_evals;  /* Sbplx evaluations per re-fitted value (0: 20 per
                            other free parameter) */
  size_t population;     /* CRS2's population (0: 10 (n + 1)) */
  size_t local_starts;   /* polish starts (3) */
  cylstab_fit_progress_fn progress;
  void *progress_user;
  /* may be NULL; when *cancel becomes non-zero (a signal handler, another
   * thread) no further point is evaluated and the fit returns
   * CYLSTAB_INTERRUPTED */
  const volatile sig_atomic_t *cancel;
  /* may be NULL (one process); not owned */
  const cylstab_fit_dist *dist;
} cylstab_fit_opts;

void cylstab_fit_opts_default(cylstab_fit_opts *o);

typedef enum cylstab_fit_verdict {
  CYLSTAB_FIT_DETERMINED = 0, /* "determined" */
  CYLSTAB_FIT_BOUNDED_BELOW,  /* "bounded below" */
  CYLSTAB_FIT_BOUNDED_ABOVE,  /* "bounded above" */
  CYLSTAB_FIT_UNDETERMINED,   /* "not determined" */
  CYLSTAB_FIT_NO_CONSISTENT,  /* "none consistent" */
  CYLSTAB_FIT_PIECES,         /* "consistent in pieces": the consistent
                                 values inside the bounds are not one
                                 interval (cylstab_fit_profile_pieces) */
  CYLSTAB_FIT_NOT_PROFILED    /* "not profiled": a quick profile (one at a
                                 time, the others held at the best set)
                                 that would say determined or bounded; its
                                 interval is a lower bound on the
                                 consistent range, which re-fitting the
                                 others can only widen */
} cylstab_fit_verdict;

const char *cylstab_fit_verdict_name(int v);

typedef struct cylstab_fit_profile {
  char key[CYLSTAB_FIT_KEY_LEN];
  size_t n;
  double value[CYLSTAB_FIT_MAX_PROFILE];
  double misfit[CYLSTAB_FIT_MAX_PROFILE];
  unsigned long long met[CYLSTAB_FIT_MAX_PROFILE];
  int consistent[CYLSTAB_FIT_MAX_PROFILE];
  int verdict;   /* cylstab_fit_verdict */
  double lo, hi; /* the consistent interval with its resolution */
} cylstab_fit_profile;

/* The runs of consistent values of a profile, each as the interval
 * [lo, hi] between its neighbours not consistent (or the bound): into
 * lo[], hi[] (at most max), the number of runs returned. */
size_t cylstab_fit_profile_pieces(const cylstab_fit_profile *pr,
                                  const cylstab_fit_free *f, double *lo,
                                  double *hi, size_t max);

/* The evaluations each stage of cylstab_fit_run may take (global,
 * polish, profiles), from t's free parameters and opts: what the progress
 * counts against. A stage may end early (a misfit of 0 ends the fit). */
void cylstab_fit_stage_budgets(const cylstab_fit_target *t,
                               const cylstab_fit_opts *o, size_t out[3]);

typedef struct cylstab_fit_result {
  size_t n_free;
  double x[CYLSTAB_FIT_MAX_FREE]; /* the best set, parameters' units */
  cylstab_fit_eval best;          /* its observations, every edge solved */
  double misfit_search;   /* its misfit as the search saw it (edges beyond
                             edge_exact from the bracket's middle): what
                             the profiles are compared with */
  size_t evaluations;     /* every misfit evaluated, profiles included */
  size_t evaluations_fit; /* global + local stages */
  /* of evaluations (and of evaluations_fit), the candidates that could not
   * be evaluated (cylstab_fit_eval.failed), and why the first of them */
  size_t evaluations_failed, evaluations_failed_fit;
  char failed_note[256];
  double seconds; /* wall time, fit and profiles */
  double seconds_fit;
  int nlopt_global, nlopt_local; /* NLopt's return codes */
  int profiles;                  /* as opts->profiles */
  size_t n_profiles;
  cylstab_fit_profile profile[CYLSTAB_FIT_MAX_FREE];
  int improved_by_profile; /* a profile point replaced the best */
} cylstab_fit_result;

/* The fit. CYLSTAB_ERR_INPUT for bad options; CYLSTAB_ERR_NOMEM; a
 * failure of NLopt itself as CYLSTAB_ERR_SOLVER, and so is a fit none of
 * whose candidates could be evaluated (the first one's reason in diag; no
 * best set, no profiles). A target that no set reproduces is a result
 * (out->best.reproduced = 0), not an error; candidates that failed among
 * others that did not are counted (evaluations_failed). */
int cylstab_fit_run(const cylstab_fit_target *t, const cylstab_params *base,
                    const cylstab_fit_opts *opts, cylstab_fit_result *out,
                    cylstab_diag *diag);

/* Brute force for comparison: n Latin-hypercube points of the scaled cube
 * (seeded; the same points for any threads), each evaluated with the same
 * misfit, in parallel over threads; the best into out (its misfit as the
 * search saw it in misfit_search, its observations with every edge solved
 * in best; out->evaluations = n, no profiles). Every point failed:
 * CYLSTAB_ERR_SOLVER, as cylstab_fit_run. */
int cylstab_fit_sample(const cylstab_fit_target *t, const cylstab_params *base,
                       size_t n, unsigned long seed, int threads,
                       cylstab_fit_progress_fn progress, void *progress_user,
                       cylstab_fit_result *out, cylstab_diag *diag);

/* cylstab_fit_sample with the seed, threads, progress and distribution
 * (dist) of o; its other fields are not used. */
int cylstab_fit_sample_opts(const cylstab_fit_target *t,
                            const cylstab_params *base, size_t n,
                            const cylstab_fit_opts *o, cylstab_fit_result *out,
                            cylstab_diag *diag);

/* Scaled coordinate in [0, 1] <-> the parameter's value. */
double cylstab_fit_unscale(const cylstab_fit_free *f, double u);
double cylstab_fit_scale(const cylstab_fit_free *f, double v);

#endif
