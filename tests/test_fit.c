/* Tests of the calibration (cylinder/fit.h): the target reader, the
 * misfit's rules (pendulum band, rest, edges at the NS and Hopf points),
 * an unmeetable target, and the same result on one and two threads and
 * over cooperating ranks (cylstab_fit_dist, threads standing in); the
 * recovery of known parameter sets (minutes) is in slow/test_fit.c, run by
 * `make test-slow`. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include "cylstab/core/continuation.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/fit.h"
#include "cylstab/cylinder/map.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Write text to a temporary file and read it as a target. */
static int load_text(const char *name, const char *text,
                     const cylstab_params *base, cylstab_fit_target *t,
                     cylstab_diag *d) {
  char path[512];
  support_tmp_path(path, sizeof path, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  cylstab_diag_clear(d);
  return cylstab_fit_target_load(t, path, base, d);
}

static void target_should_read_every_section(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t;
  cylstab_diag d;
  assert_int_equal(
      load_text("all.ini",
                "[free]\nmu = 0.2:10\ndelta = 10:400:linear\nJy = "
                "0.02:0.15\n[observed]\nyaw-only = 0.5:1.0\n"
                "constant-roll = 2.28\nbeating = 2.3:2.6\n"
                "edge.constant-roll.beating = 2.30\nroll_amp = 2.28:0.35\n"
                "roll_rate_amp = 2.28:2.0\n[weights]\nbeating = 2\n"
                "[fit]\nstep = 0.01\nsweep = up\n",
                &p, &t, &d),
      CYLSTAB_OK);
  assert_int_equal(t.n_free, 3);
  assert_true(t.free[0].log_scale);  /* 0.2:10 spans decades */
  assert_false(t.free[1].log_scale); /* said linear */
  assert_false(t.free[2].log_scale); /* 0.02:0.15: less than a decade */
  assert_int_equal(t.n_obs, 6);
  assert_int_equal(t.obs[0].kind, CYLSTAB_FIT_REGIME);
  assert_int_equal(t.obs[0].regime, CYLSTAB_REGIME_YAW_ONLY);
  assert_true(t.obs[0].nu_a == 0.5 && t.obs[0].nu_b == 1.0);
  assert_int_equal(t.obs[2].kind, CYLSTAB_FIT_REGIME);
  assert_true(t.obs[2].weight == 2.0);
  assert_int_equal(t.obs[3].kind, CYLSTAB_FIT_EDGE);
  assert_int_equal(t.obs[3].regime, CYLSTAB_REGIME_CONSTANT_ROLL);
  assert_int_equal(t.obs[3].regime_hi, CYLSTAB_REGIME_BEATING);
  assert_int_equal(t.obs[5].kind, CYLSTAB_FIT_AMP);
  assert_int_equal(t.obs[5].amp, CYLSTAB_FIT_ROLL_RATE_AMP);
  assert_true(t.obs[5].value == 2.0);
  assert_true(t.step == 0.01 && t.sweep_both == 0);
  /* the grid passes through the lowest speed */
  double lo, hi;
  cylstab_fit_target_span(&t, &lo, &hi);
  assert_true(fabs(lo - 0.5) < 1e-12);
  assert_true(hi >= 2.8 - 1e-9); /* the edge's search reaches 2.3 + 0.5 */
}

/* Each bad file: refused, with its line in the message. */
static void target_should_refuse_bad_files_naming_the_line(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  static const struct {
    const char *text;
    int line;
    const char *words;
  } bad[] = {
      {"[free]\nmu = 0.2:10\n[observed]\nbeating = 2.6\nwobble = 1\n", 5,
       "unknown key"},
      {"[free]\nmu = 0.2:10\n[observed]\nswaying = 2.6\n", 4, "unknown key"},
      {"[free]\nmu = 0.2:10\n[observed]\nedge.yaw-only.beating = 2.3\n", 4,
       "not neighbours"},
      {"[free]\nmu = 0.2:10\n[observed]\nedge.yaw-only.wobble = 2.3\n", 4,
       "edge.R1.R2"},
      {"[free]\ndelta = -5:400\n[observed]\nbeating = 2.6\n", 2, "delta"},
      {"[free]\nmass = 1:6\n[observed]\nbeating = 0\n", 4, ">= 0.0001"},
      {"[free]\nmass = 1:6\n[observed]\nbeating = -2:3\n", 4, ">= 0.0001"},
      /* below CYLSTAB_NU_MIN; sweeps beyond map_max_rows (each evaluation
       * failed with "bad speed grid 2.6:inf", exit 0; a step of 1e-300
       * looped for ever placing the grid's first speed) */
      {"[free]\nmass = 1:6\n[observed]\nbeating = 5e-5\n", 4, ">= 0.0001"},
      {"[free]\nmass = 1:6\n[observed]\nbeating = 2.6:1e308\n", 4,
       "more than map_max_rows = 100000"},
      {"[free]\nmass = 1:6\n[observed]\nedge.yaw-only.constant-roll = "
       "1e300\n",
       4, "below the resolution of a double"},
      {"[free]\nmass = 1:6\n[fit]\nstep = 1e-300\n[observed]\nbeating = "
       "0.3:0.5\n",
       6, "more than map_max_rows"},
      {"[free]\nmass = 1:6\n[fit]\nstep = 1e-300\n[observed]\nbeating = "
       "0.3\n",
       6, "below the resolution of a double"},
      /* (a key of [observed] may repeat: target_keys_should_repeat) */
      {"[free]\nmass = 1:6\n[observed]\nbeating = 2.6\n[weights]\nbeating "
       "= 2\nbeating = 3\n",
       7, "twice"},
      {"[free]\nmass = 1:6\nmass = 2:3\n[observed]\nbeating = 2.6\n", 3,
       "twice"},
      {"[free]\nnu = 1:2\n[observed]\nbeating = 2.6\n", 2, "nu"},
      {"[free]\nmax_steps = 1:2\n[observed]\nbeating = 2.6\n", 2, "integer"},
      {"[free]\nmass = 6:1\n[observed]\nbeating = 2.6\n", 2, "below"},
      {"[free]\nmass = 1:6\n[observed]\nroll_amp = 2.28\n", 4, "NU:VALUE"},
      {"[free]\nmass = 1:6\n[observed]\nmod_depth = 2.6:1.5\n", 4, "(0, 1)"},
      {"[free]\nmass = 1:6\n[observed]\nmod_depth = 2.6\n", 4, "NU:VALUE"},
      {"[free]\nmass = 1:6\n[observed]\nbeating = 2.6\n[weights]\nyaw-only = "
       "2\n",
       6, "no such observation"},
      {"[free]\nmass = 1:6\n[observed]\nbeating = 2.6\n[wind]\nx = 1\n", 6,
       "unknown section"},
      {"[free]\nmass = 1:6\n[observed]\nbeating = 2.6\nthis line\n", 5,
       "not a 'key = value'"},
      {"[free]\nmass = 1:6\n", 2, "nothing observed"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cylstab_fit_target t;
    cylstab_fit_target_default(&t);
    t.n_free = 7; /* unchanged on failure */
    cylstab_diag d;
    int st = load_text("bad.ini", bad[i].text, &p, &t, &d);
    char want[32];
    snprintf(want, sizeof want, "bad.ini:%d:", bad[i].line);
    if (st != CYLSTAB_ERR_INPUT || strstr(d.message, want) == NULL ||
        strstr(d.message, bad[i].words) == NULL)
      print_error("case %zu: status %d, message '%s' (want line %d, '%s')\n", i,
                  st, d.message, bad[i].line, bad[i].words);
    assert_int_equal(st, CYLSTAB_ERR_INPUT);
    assert_non_null(strstr(d.message, want));
    assert_non_null(strstr(d.message, bad[i].words));
    assert_int_equal(t.n_free, 7);
  }
}

static void scale_should_round_trip_in_log_and_linear(void **state) {
  (void)state;
  cylstab_fit_free f = {"delta", 10.0, 400.0, 1, 0};
  assert_true(fabs(cylstab_fit_unscale(&f, 0.5) - 63.245553203367585) < 1e-12);
  assert_true(cylstab_fit_unscale(&f, 0.0) == 10.0);
  assert_true(cylstab_fit_unscale(&f, 1.0) == 400.0);
  assert_true(fabs(cylstab_fit_scale(&f, 88.0) - log(8.8) / log(40.0)) < 1e-15);
  f.log_scale = 0;
  assert_true(fabs(cylstab_fit_unscale(&f, 0.25) - 107.5) < 1e-12);
}

/* One evaluation of a target given as text at free values x. */
static void eval_text(const char *text, const cylstab_params *p,
                      const double *x, cylstab_fit_target *t,
                      cylstab_fit_eval *ev) {
  cylstab_diag d;
  assert_int_equal(load_text("ev.ini", text, p, t, &d), CYLSTAB_OK);
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_fit_evaluate(t, p, x, 1, ev, &d), CYLSTAB_OK);
  assert_false(ev->failed);
}

/* The default model's beating band 2.55-2.63 lies between the NS points
 * 2.5476792939 and 2.6364725457 of the branch from nu = 1 (`cylstab
 * continue --from sim --nu0 1`, located to cont_locate_tol = 1e-8): the
 * edges come out at those points, by Newton, not at the grid. */
static void edge_should_be_the_ns_point_of_the_branch(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t;
  cylstab_fit_eval ev;
  double x[1] = {88.0};
  eval_text("[free]\ndelta = 10:400\n[observed]\n"
            "edge.constant-roll.beating = 2.55\n"
            "edge.beating.constant-roll = 2.64\n[fit]\nedge_search = 0.1\n",
            &p, x, &t, &ev);
  assert_int_equal(ev.obs[0].how, CYLSTAB_FIT_HOW_NS);
  assert_int_equal(ev.obs[1].how, CYLSTAB_FIT_HOW_NS);
  /* twice the location tolerance: two locations of one point */
  assert_true(fabs(ev.obs[0].got - 2.5476792939) < 2e-8);
  assert_true(fabs(ev.obs[1].got - 2.6364725457) < 2e-8);
  assert_true(ev.obs[0].ok && ev.obs[1].ok); /* within edge_tol 0.01 */
  assert_true(fabs(ev.obs[0].residual - (ev.obs[0].got - 2.55) / 0.05) < 1e-12);
}

/* mod_depth = NU:D reads the roll envelope's depth at the grid speed
 * (interpolated between the grid speeds around it): (10) beats at 2.6 (the
 * band 2.55-2.63), so the depth read is that of a beating motion, above
 * mod_depth_min = 0.01 and below 1, and its residual and verdict follow amp_tol
 * (0.1, relative) exactly. */
static void mod_depth_should_be_read_at_the_speed(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t;
  cylstab_fit_eval ev;
  double x[1] = {88.0};
  eval_text("[free]\ndelta = 10:400\n[observed]\nmod_depth = 2.6:0.05\n", &p, x,
            &t, &ev);
  assert_int_equal(t.obs[0].kind, CYLSTAB_FIT_AMP);
  assert_int_equal(t.obs[0].amp, CYLSTAB_FIT_MOD_DEPTH);
  double got = ev.obs[0].got;
  assert_true(got >= 0.01 && got < 1.0);
  assert_true(fabs(ev.obs[0].residual - (got - 0.05) / (0.1 * 0.05)) < 1e-12);
  assert_int_equal(ev.obs[0].ok, fabs(got - 0.05) <= 0.1 * 0.05);
  assert_non_null(strstr(ev.obs[0].text, " depth "));
  assert_non_null(strstr(ev.obs[0].text, "beating)"));
}

/* A roll regime off the pendulum band is the yaw's forced roll: with
 * roll_amp_min lowered to 0.02 the default model's small roll at nu = 2.9
 * (0.023 rad at about 2.2 w0) is classified constant-roll, and the fit
 * counts it as yaw-only. */
static void forced_roll_should_count_as_yaw_only(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.roll_amp_min = 0.02;
  cylstab_fit_target t;
  cylstab_fit_eval ev;
  double x[1] = {88.0};
  eval_text("[free]\ndelta = 10:400\n[observed]\nconstant-roll = 2.9\n"
            "yaw-only = 2.9:2.94\n[fit]\nsweep = up\n",
            &p, x, &t, &ev);
  assert_false(ev.obs[0].ok);
  assert_non_null(strstr(ev.obs[0].text, "forced"));
  assert_true(ev.obs[1].ok);
}

/* rest is never yaw-only: the set mu = 0.35, delta = 256, mass = 6, czs =
 * 4, mys = 2 decays to the equilibrium up to nu = 1.04 (the map's test),
 * and oscillates in yaw above; the rest -> yaw-only edge is the Hopf
 * point of the equilibrium. */
static void rest_should_never_count_as_yaw_only(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.mu = 0.35;
  p.delta = 256;
  p.mass = 6;
  p.czs = 4;
  p.mys = 2;
  cylstab_fit_target t;
  cylstab_fit_eval ev;
  double x[1] = {256.0};
  eval_text("[free]\ndelta = 10:400\n[observed]\nyaw-only = 0.95\n"
            "rest = 0.96\nedge.rest.yaw-only = 1.05\n[fit]\nsweep = up\n"
            "edge_search = 0.1\n",
            &p, x, &t, &ev);
  assert_false(ev.obs[0].ok);
  assert_non_null(strstr(ev.obs[0].text, "rest"));
  assert_true(ev.obs[1].ok);
  assert_int_equal(ev.obs[2].how, CYLSTAB_FIT_HOW_HOPF);
  /* the Hopf point lies between the last rest and the first yaw-only
   * speed of the sweep */
  assert_true(ev.obs[2].got > 1.0 && ev.obs[2].got < 1.1);
}

/* Beating at nu = 1.0 with Jy within 0.05-0.07: the band then lies at
 * 2.1-3.1 (the recovery in slow/test_fit.c), so no set meets it; the best
 * compromise comes back, not reproduced, the observation unmet. */
static void fit_should_report_an_unmeetable_target(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t;
  cylstab_diag d;
  assert_int_equal(load_text("unmeetable.ini",
                             "[free]\nJy = 0.05:0.07\n[observed]\n"
                             "beating = 1.0\nyaw-only = 0.9\n"
                             "[fit]\nsweep = up\n",
                             &p, &t, &d),
                   CYLSTAB_OK);
  cylstab_fit_opts o;
  cylstab_fit_opts_default(&o);
  o.max_evals = 12;
  o.profiles = 0;
  cylstab_fit_result *r = malloc(sizeof *r);
  assert_non_null(r);
  assert_int_equal(cylstab_fit_run(&t, &p, &o, r, &d), CYLSTAB_OK);
  assert_false(r->best.reproduced);
  assert_false(r->best.obs[0].ok);
  assert_true(r->best.obs[1].ok);
  assert_true(r->best.misfit > 0.0);
  assert_true(r->x[0] >= 0.05 && r->x[0] <= 0.07);
  assert_int_equal(r->evaluations, 12);
  free(r);
}

/* A stop requested (opts.cancel set, as a signal handler or another
 * thread would): no point evaluated, CYLSTAB_INTERRUPTED with the reason,
 * on one thread and on two (the population evaluated side by side). */
static void fit_should_stop_on_request(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t;
  cylstab_diag d;
  assert_int_equal(load_text("cancel.ini",
                             "[free]\nJy = 0.04:0.08\n[observed]\n"
                             "beating = 2.36\n",
                             &p, &t, &d),
                   CYLSTAB_OK);
  static volatile sig_atomic_t stop = 1;
  for (int threads = 1; threads <= 2; threads++) {
    cylstab_fit_opts o;
    cylstab_fit_opts_default(&o);
    o.max_evals = 1000;
    o.threads = threads;
    o.cancel = &stop;
    cylstab_fit_result *r = malloc(sizeof *r);
    assert_non_null(r);
    cylstab_diag_clear(&d);
    assert_int_equal(cylstab_fit_run(&t, &p, &o, r, &d), CYLSTAB_INTERRUPTED);
    assert_string_equal(d.message, "stopped on request");
    free(r);
  }
}

/* The same seed: the same best set, misfit, evaluations and profiles on
 * one and on two threads (the population, the polish starts and the
 * profiles' fits run side by side on two). */
static void fit_should_not_depend_on_the_threads(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t;
  cylstab_diag d;
  assert_int_equal(load_text("threads.ini",
                             "[free]\nJy = 0.04:0.08\nmu = 0.5:4\n"
                             "[observed]\nbeating = 2.36\n"
                             "constant-roll = 2.2\n[fit]\nsweep = both\n",
                             &p, &t, &d),
                   CYLSTAB_OK);
  cylstab_fit_opts o;
  cylstab_fit_opts_default(&o);
  /* a population of 5 and 20 evaluations: the Latin hypercube, CRS2's
   * trials (14 in the global stage) and three polish starts side by side
   * on two threads (2 evaluations each) */
  o.max_evals = 20;
  o.population = 5;
  o.profiles = 2;
  o.profile_points = 3;
  o.profile_evals = 3;
  o.seed = 7;
  cylstab_fit_result *r[2];
  for (int k = 0; k < 2; k++) {
    r[k] = malloc(sizeof *r[k]);
    assert_non_null(r[k]);
    o.threads = k + 1;
    assert_int_equal(cylstab_fit_run(&t, &p, &o, r[k], &d), CYLSTAB_OK);
  }
  assert_int_equal(r[0]->evaluations, r[1]->evaluations);
  assert_true(r[0]->best.misfit == r[1]->best.misfit);
  for (size_t i = 0; i < t.n_free; i++) {
    assert_true(r[0]->x[i] == r[1]->x[i]);
    assert_int_equal(r[0]->profile[i].n, r[1]->profile[i].n);
    for (size_t k = 0; k < r[0]->profile[i].n; k++)
      assert_true(r[0]->profile[i].misfit[k] == r[1]->profile[i].misfit[k]);
  }
  /* and another seed explores other points */
  o.seed = 8;
  o.threads = 1;
  cylstab_fit_result *r2 = malloc(sizeof *r2);
  assert_non_null(r2);
  assert_int_equal(cylstab_fit_run(&t, &p, &o, r2, &d), CYLSTAB_OK);
  assert_true(r2->x[0] != r[0]->x[0] || r2->x[1] != r[0]->x[1]);
  free(r2);
  free(r[0]);
  free(r[1]);
}

/* ---- cooperating processes (cylstab_fit_dist), stood in for by threads
 * of this process: each runs its own fit, and share() hands every item
 * from the one that computed it (rank i % size) to the others through a
 * table of their buffers between two barriers ---- */

#define COOP_RANKS 3

typedef struct coop {
  pthread_barrier_t bar;
  void *items[COOP_RANKS];
  size_t calls[COOP_RANKS]; /* share() calls of each rank */
} coop;

typedef struct coop_rank {
  coop *co;
  cylstab_fit_dist dist;
  const cylstab_fit_target *t;
  const cylstab_params *p;
  cylstab_fit_opts o;
  size_t sample; /* > 0: cylstab_fit_sample_opts of that many points */
  cylstab_fit_result *r;
  int st;
} coop_rank;

static int coop_share(void *items, size_t n, size_t bytes, void *user) {
  coop_rank *me = user;
  coop *co = me->co;
  int rank = me->dist.rank, size = me->dist.size;
  co->items[rank] = items;
  co->calls[rank]++;
  pthread_barrier_wait(&co->bar);
  for (size_t i = 0; i < n; i++) {
    int from = (int)(i % (size_t)size);
    if (from != rank)
      memcpy((char *)items + i * bytes, (char *)co->items[from] + i * bytes,
             bytes);
  }
  pthread_barrier_wait(&co->bar); /* every copy made before anyone goes on */
  return 0;
}

static void *coop_main(void *arg) {
  coop_rank *me = arg;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  me->o.dist = &me->dist;
  me->st = me->sample > 0 ? cylstab_fit_sample_opts(me->t, me->p, me->sample,
                                                    &me->o, me->r, &d)
                          : cylstab_fit_run(me->t, me->p, &me->o, me->r, &d);
  return NULL;
}

/* The fit (or sample) of o on COOP_RANKS cooperating ranks, each rank's
 * result into r[rank]; every rank shares the same number of times. */
static void coop_run(const cylstab_fit_target *t, const cylstab_params *p,
                     const cylstab_fit_opts *o, size_t sample,
                     cylstab_fit_result **r) {
  coop co;
  memset(&co, 0, sizeof co);
  assert_int_equal(pthread_barrier_init(&co.bar, NULL, COOP_RANKS), 0);
  coop_rank rk[COOP_RANKS];
  pthread_t th[COOP_RANKS];
  for (int k = 0; k < COOP_RANKS; k++) {
    rk[k] = (coop_rank){
        &co, {k, COOP_RANKS, coop_share, &rk[k]}, t, p, *o, sample, r[k], -1};
    assert_int_equal(pthread_create(&th[k], NULL, coop_main, &rk[k]), 0);
  }
  for (int k = 0; k < COOP_RANKS; k++) {
    pthread_join(th[k], NULL);
    assert_int_equal(rk[k].st, CYLSTAB_OK);
    assert_true(co.calls[k] == co.calls[0]);
  }
  assert_true(co.calls[0] > 0);
  pthread_barrier_destroy(&co.bar);
}

/* Two results alike in everything but the timings. */
static void assert_same_result(const cylstab_fit_result *a,
                               const cylstab_fit_result *b) {
  cylstab_fit_result x = *a, y = *b;
  x.seconds = y.seconds = 0.0;
  x.seconds_fit = y.seconds_fit = 0.0;
  assert_int_equal(x.evaluations, y.evaluations);
  assert_true(x.misfit_search == y.misfit_search);
  for (size_t i = 0; i < x.n_free; i++)
    assert_true(x.x[i] == y.x[i]);
  /* and every other byte (the results are memset before they are filled) */
  assert_memory_equal(&x, &y, sizeof x);
}

/* The fit and the sample spread over 3 cooperating ranks give, on every
 * rank, the result of one process: the population of 5 (4 side by side),
 * the 3 polish starts and the 6 profile fits split over the ranks; a
 * distribution that names no rank of its own is refused. */
static void fit_should_give_one_result_over_cooperating_ranks(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t;
  cylstab_diag d;
  assert_int_equal(load_text("coop.ini",
                             "[free]\nJy = 0.04:0.08\nmu = 0.5:4\n"
                             "[observed]\nbeating = 2.36\n"
                             "constant-roll = 2.2\n[fit]\nsweep = both\n",
                             &p, &t, &d),
                   CYLSTAB_OK);
  cylstab_fit_opts o;
  cylstab_fit_opts_default(&o);
  o.max_evals = 20;
  o.population = 5;
  o.profiles = 2;
  o.profile_points = 3;
  o.profile_evals = 3;
  o.seed = 7;
  cylstab_fit_result *one = malloc(sizeof *one), *r[COOP_RANKS];
  assert_non_null(one);
  for (int k = 0; k < COOP_RANKS; k++) {
    r[k] = malloc(sizeof *r[k]);
    assert_non_null(r[k]);
  }
  assert_int_equal(cylstab_fit_run(&t, &p, &o, one, &d), CYLSTAB_OK);
  assert_int_equal(one->n_profiles, 2);
  coop_run(&t, &p, &o, 0, r);
  for (int k = 0; k < COOP_RANKS; k++)
    assert_same_result(one, r[k]);
  /* the sample: 7 points, 3, 2 and 2 per rank */
  assert_int_equal(cylstab_fit_sample_opts(&t, &p, 7, &o, one, &d), CYLSTAB_OK);
  coop_run(&t, &p, &o, 7, r);
  for (int k = 0; k < COOP_RANKS; k++)
    assert_same_result(one, r[k]);
  /* rank 3 of 3, no share function: refused before any work */
  const cylstab_fit_dist bad[] = {{3, 3, coop_share, NULL},
                                  {-1, 2, coop_share, NULL},
                                  {1, 2, NULL, NULL},
                                  {0, 0, coop_share, NULL}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    o.dist = &bad[i];
    cylstab_diag_clear(&d);
    assert_int_equal(cylstab_fit_run(&t, &p, &o, one, &d), CYLSTAB_ERR_INPUT);
    assert_non_null(strstr(d.message, "dist: rank"));
    assert_int_equal(one->evaluations, 0);
    assert_int_equal(cylstab_fit_sample_opts(&t, &p, 7, &o, one, &d),
                     CYLSTAB_ERR_INPUT);
  }
  free(one);
  for (int k = 0; k < COOP_RANKS; k++)
    free(r[k]);
}

/* A key of [observed] may repeat (constant-roll at 2.28 and at 2.4: two
 * observations, refused as "given twice" before); a weight applies to
 * each of them. */
static void target_keys_should_repeat(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t;
  cylstab_diag d;
  assert_int_equal(load_text("rep.ini",
                             "[free]\nmass = 1:6\n[observed]\n"
                             "constant-roll = 2.28\nconstant-roll = 2.4\n"
                             "[weights]\nconstant-roll = 3\n",
                             &p, &t, &d),
                   CYLSTAB_OK);
  assert_int_equal(t.n_obs, 2);
  assert_true(t.obs[0].nu_a == 2.28 && t.obs[1].nu_a == 2.4);
  assert_true(t.obs[0].weight == 3.0 && t.obs[1].weight == 3.0);
}

/* The evaluations of each stage, as docs/fit.md states them: 250 per free
 * parameter, 0.7 of them global, the rest the polish; profiles of 15
 * values each, re-fitted with 20 evaluations per other free parameter, or
 * one each when quick (or with one free parameter). */
static void stage_budgets_should_follow_the_documented_rules(void **state) {
  (void)state;
  cylstab_fit_target t;
  cylstab_fit_target_default(&t);
  t.n_free = 2;
  cylstab_fit_opts o;
  cylstab_fit_opts_default(&o);
  size_t b[3];
  cylstab_fit_stage_budgets(&t, &o, b);
  assert_true(b[0] == 350 && b[1] == 150 && b[2] == 2 * 15 * 20);
  o.profiles = 1;
  o.max_evals = 10;
  cylstab_fit_stage_budgets(&t, &o, b);
  assert_true(b[0] == 7 && b[1] == 3 && b[2] == 30);
  t.n_free = 1;
  o.profiles = 2;
  cylstab_fit_stage_budgets(&t, &o, b);
  assert_true(b[2] == 15);
}

/* The consistent values of a profile as runs, each between its
 * neighbours that are not consistent (or the bound). */
static void profile_pieces_should_be_the_runs(void **state) {
  (void)state;
  cylstab_fit_profile pr;
  memset(&pr, 0, sizeof pr);
  const int c[7] = {1, 0, 1, 1, 0, 0, 1};
  pr.n = 7;
  for (size_t k = 0; k < pr.n; k++) {
    pr.value[k] = (double)k;
    pr.consistent[k] = c[k];
  }
  cylstab_fit_free f = {"mass", -1.0, 6.0, 0, 0};
  double lo[4], hi[4];
  assert_int_equal(cylstab_fit_profile_pieces(&pr, &f, lo, hi, 4), 3);
  assert_true(lo[0] == -1.0 && hi[0] == 1.0);
  assert_true(lo[1] == 1.0 && hi[1] == 4.0);
  assert_true(lo[2] == 5.0 && hi[2] == 6.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(target_should_read_every_section),
      cmocka_unit_test(target_should_refuse_bad_files_naming_the_line),
      cmocka_unit_test(target_keys_should_repeat),
      cmocka_unit_test(stage_budgets_should_follow_the_documented_rules),
      cmocka_unit_test(profile_pieces_should_be_the_runs),
      cmocka_unit_test(scale_should_round_trip_in_log_and_linear),
      cmocka_unit_test(edge_should_be_the_ns_point_of_the_branch),
      cmocka_unit_test(mod_depth_should_be_read_at_the_speed),
      cmocka_unit_test(forced_roll_should_count_as_yaw_only),
      cmocka_unit_test(rest_should_never_count_as_yaw_only),
      cmocka_unit_test(fit_should_report_an_unmeetable_target),
      cmocka_unit_test(fit_should_not_depend_on_the_threads),
      cmocka_unit_test(fit_should_give_one_result_over_cooperating_ranks),
      cmocka_unit_test(fit_should_stop_on_request),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
