/* The sweep engine: the default model's regimes on the up sweep at the
 * paper's speeds, independence of the thread count, band summaries, bad
 * grids. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/options.h"
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The map options of p on the grid nu_a:nu_step:nu_b. */
static cylstab_map_opts grid_opts(const cylstab_params *p, double nu_a,
                                  double nu_b, double nu_step) {
  cylstab_map_opts o;
  cylstab_map_opts_from_params(p, &o);
  o.nu_a = nu_a;
  o.nu_b = nu_b;
  o.nu_step = nu_step;
  return o;
}

/* A map run that must succeed. */
static void run_map(const cylstab_model *m, const cylstab_map_opts *o,
                    cylstab_map *map) {
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_map_run(m, o, map, &d);
  if (st != CYLSTAB_OK)
    print_message("map run: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
}

static const cylstab_map_point *at(const cylstab_map *map,
                                   const cylstab_map_point *pts, double nu) {
  for (size_t i = 0; i < map->n_nu; i++)
    if (fabs(pts[i].nu - nu) < 1e-9)
      return &pts[i];
  fail_msg("nu = %g not on the grid", nu);
  return NULL;
}

/* docs/model.md section 7 and the paper's Section 4: yaw-only at low speed,
 * constant-amplitude roll at nu = 2.28 (Fig. 3), beating at nu = 2.6
 * (Fig. 4), on the up sweep from the default start with the default
 * parameters. The regime thresholds are docs/regimes.md's (0.05 rad, depth
 * 0.01); settled beating at the defaults is a few per cent deep, so its depth
 * is asserted between 0.01 and 0.1. */
static void default_up_sweep_should_give_the_papers_regimes(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  cylstab_map_opts o = grid_opts(&p, 0.5, 2.6, 0.01);
  o.sweep = CYLSTAB_SWEEP_UP;
  cylstab_map map;
  run_map(&m, &o, &map);
  assert_int_equal(map.n_nu, 211);
  const cylstab_map_point *a = at(&map, map.up, 1.0);
  const cylstab_map_point *b = at(&map, map.up, 2.28);
  const cylstab_map_point *c = at(&map, map.up, 2.6);
  print_message("nu = 1.0: %s A_g %.4f; 2.28: %s A_g %.4f; 2.6: %s A_g %.4f "
                "depth %.4f\n",
                cylstab_regime_name(a->c.regime), a->c.stats.roll_amp,
                cylstab_regime_name(b->c.regime), b->c.stats.roll_amp,
                cylstab_regime_name(c->c.regime), c->c.stats.roll_amp,
                c->c.stats.mod_depth);
  assert_int_equal(a->c.regime, CYLSTAB_REGIME_YAW_ONLY);
  assert_int_equal(b->c.regime, CYLSTAB_REGIME_CONSTANT_ROLL);
  assert_int_equal(c->c.regime, CYLSTAB_REGIME_BEATING);
  assert_true(c->c.stats.mod_depth >= 0.01 && c->c.stats.mod_depth < 0.1);
  /* velocities are nu sqrt(g l) */
  assert_true(fabs(b->velocity - 2.28 * sqrt(9.81 * 1.06)) < 1e-9);
  cylstab_map_free(&map);
}

/* Both sweeps and cold starts on 1 and 2 threads: the same numbers, bit
 * for bit (each sweep is sequential and does the same work whichever
 * thread runs it). */
static void results_should_not_depend_on_threads(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  const cylstab_sweep kinds[2] = {CYLSTAB_SWEEP_BOTH, CYLSTAB_SWEEP_COLD};
  for (int k = 0; k < 2; k++) {
    cylstab_map_opts o = grid_opts(&p, 2.5, 2.7, 0.05);
    o.sweep = kinds[k];
    o.floquet = k == 0; /* the cross-check too */
    cylstab_map m1, m2;
    o.threads = 1;
    run_map(&m, &o, &m1);
    o.threads = 2;
    run_map(&m, &o, &m2);
    /* the CSV, byte for byte */
    char *c1 = NULL, *c2 = NULL;
    size_t l1 = 0, l2 = 0;
    FILE *f1 = open_memstream(&c1, &l1), *f2 = open_memstream(&c2, &l2);
    assert_non_null(f1);
    assert_non_null(f2);
    assert_int_equal(cylstab_map_write_csv(&m1, f1), CYLSTAB_OK);
    assert_int_equal(cylstab_map_write_csv(&m2, f2), CYLSTAB_OK);
    fclose(f1);
    fclose(f2);
    assert_true(l1 > 100);
    assert_int_equal(l1, l2);
    assert_memory_equal(c1, c2, l1);
    free(c1);
    free(c2);
    /* and the states handed on along the sweeps */
    const cylstab_map_point *s1[3] = {m1.up, m1.down, m1.cold};
    const cylstab_map_point *s2[3] = {m2.up, m2.down, m2.cold};
    for (int s = 0; s < 3; s++)
      for (size_t i = 0; s1[s] != NULL && i < m1.n_nu; i++)
        assert_memory_equal(s1[s][i].y_end, s2[s][i].y_end,
                            sizeof s1[s][i].y_end);
    cylstab_map_free(&m1);
    cylstab_map_free(&m2);
  }
}

/* The Floquet cross-check beside periodic verdicts near nu = 2.28: the
 * orbit solved by shooting is stable (all nontrivial |mu| < 1) like the
 * simulation says, and its period agrees with the roll frequency the
 * classifier measured from the maxima of the settled motion (two
 * independent estimates of one period: the classifier's over a 100 tau
 * window to the maxima-time error ~1e-6, so 1e-4 relative is ample). */
static void floquet_cross_check_should_agree_with_the_verdict(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  cylstab_map_opts o = grid_opts(&p, 2.26, 2.30, 0.02);
  o.floquet = 1;
  cylstab_map map;
  run_map(&m, &o, &map);
  for (size_t i = 0; i < map.n_nu; i++) {
    const cylstab_map_point *pt = &map.up[i];
    assert_int_equal(pt->c.regime, CYLSTAB_REGIME_CONSTANT_ROLL);
    assert_int_equal(pt->floquet, 1);
    assert_int_equal(pt->n_unstable, 0);
    assert_true(pt->mu_max < 1.0);
    double T_cls = 1.0 / pt->c.stats.roll_freq;
    assert_true(fabs(pt->orbit_period - T_cls) < 1e-4 * T_cls);
  }
  cylstab_map_free(&map);
}

/* The cross-check starts its Newton solve from the run's final state and
 * the period of the settled window. It must reach the orbit that a start
 * from a simulation of that state reaches (the recurrence of section
 * crossings, cylstab_periodic_guess_sim): the same period and largest
 * multiplier. Both solves stop at a shooting residual <= newton_tol with
 * CVODE at rtol 1e-12, so two starts give one orbit to ~1e-9 (measured
 * over the default map: 8e-10 in period, 6e-10 in |mu|); 1e-8 leaves a
 * margin of 10. Yaw-only at delta = 60 from nu = 3.0 down is the case where
 * the roll maxima do not give the orbit's period (their envelope repeats
 * every second maximum), so the yaw maxima must. */
static void
floquet_start_should_reach_the_simulated_starts_orbit(void **state) {
  (void)state;
  const double delta[2] = {0.0, 60.0};
  const double grid[2][2] = {{2.26, 2.30}, {2.94, 3.0}};
  for (int c = 0; c < 2; c++) {
    cylstab_params p;
    cylstab_model m;
    cylstab_params_default(&p);
    if (delta[c] > 0.0)
      p.delta = delta[c];
    cylstab_diag d;
    assert_int_equal(cylstab_model_init(&p, &m, &d), CYLSTAB_OK);
    cylstab_map_opts o = grid_opts(&p, grid[c][0], grid[c][1], 0.02);
    o.sweep = c == 0 ? CYLSTAB_SWEEP_UP : CYLSTAB_SWEEP_DOWN;
    o.floquet = 1;
    cylstab_map map;
    run_map(&m, &o, &map);
    const cylstab_map_point *pts = c == 0 ? map.up : map.down;
    cylstab_ode ode;
    cylstab_model_ode(&m, o.nu_a, &ode);
    cylstab_shooter *s = NULL;
    assert_int_equal(cylstab_shooter_create(&ode, &o.periodic, &s, &d),
                     CYLSTAB_OK);
    for (size_t i = 0; i < map.n_nu; i++) {
      const cylstab_map_point *pt = &pts[i];
      assert_true(cylstab_regime_is_periodic(pt->c.regime));
      assert_int_equal(pt->floquet, 1);
      cylstab_orbit orb;
      assert_int_equal(
          cylstab_periodic_guess_sim(s, pt->nu, pt->y_end, &orb, &d),
          CYLSTAB_OK);
      assert_int_equal(cylstab_periodic_solve(s, &orb, &d), CYLSTAB_OK);
      double mu = 0.0;
      for (size_t k = 0; k < orb.n; k++)
        if (k != orb.trivial)
          mu = fmax(mu, hypot(orb.mult_re[k], orb.mult_im[k]));
      print_message("delta %g nu %.2f %s: period %.10g / %.10g, |mu| %.10g / "
                    "%.10g\n",
                    p.delta, pt->nu, cylstab_regime_name(pt->c.regime),
                    pt->orbit_period, orb.period, pt->mu_max, mu);
      assert_true(fabs(pt->orbit_period - orb.period) < 1e-8 * orb.period);
      assert_true(fabs(pt->mu_max - mu) < 1e-8);
      assert_int_equal(pt->n_unstable, orb.n_unstable);
    }
    cylstab_shooter_free(s);
    cylstab_map_free(&map);
  }
}

/* nu = 2.77 on the down sweep: the yaw-only orbit of the high branch has
 * lost stability at its Neimark-Sacker point nu = 2.7731 (the periodic-orbit
 * continuation), so the motion inherited from 2.78 lingers next to it while
 * its roll modulation grows (e-folding times of 1e4 tau and more, RK4 at
 * h = 0.025 from the map's start). No verdict may come from that
 * transient. The
 * first window of the run holds the decay of the start's fast transient
 * too (yaw amplitude 1.1e-3 above the next window's): with settle_tol just
 * above that (1.2e-3, 1.5e-3) the two first windows used to agree and the
 * first one's inflated depth hid the growth, giving yaw-only. */
static void slow_growth_next_to_an_orbit_should_not_be_a_verdict(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  const double tols[3] = {1e-3, 1.2e-3, 1.5e-3};
  for (int k = 0; k < 3; k++) {
    cylstab_map_opts o = grid_opts(&p, 0.5, 3.5, 0.01);
    o.sweep = CYLSTAB_SWEEP_DOWN;
    o.classify.settle_tol = tols[k];
    cylstab_map map;
    run_map(&m, &o, &map);
    const cylstab_map_point *pt = at(&map, map.down, 2.77);
    print_message("settle_tol %g: nu = 2.77 down %s after %.0f tau\n", tols[k],
                  cylstab_regime_name(pt->c.regime), pt->t_integrated);
    assert_int_not_equal(pt->c.regime, CYLSTAB_REGIME_YAW_ONLY);
    cylstab_map_free(&map);
  }
}

/* With a divergence bound below the settled roll (0.89 rad at nu = 2.28)
 * every speed leaves the bound: diverged, at the time it crossed, with no
 * amplitudes; the next speed of the sweep starts again from y0. The
 * crossing is seen at the end of an RK4 step, at most |gamma'| h ~ 1.2 *
 * 0.1 rad past the bound. */
static void leaving_the_bound_should_be_diverged(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  cylstab_map_opts o = grid_opts(&p, 2.2, 2.3, 0.05);
  o.classify.diverge_bound = 0.5;
  cylstab_map map;
  run_map(&m, &o, &map);
  for (size_t i = 0; i < map.n_nu; i++) {
    const cylstab_map_point *pt = &map.up[i];
    assert_int_equal(pt->c.regime, CYLSTAB_REGIME_DIVERGED);
    assert_true(pt->c.max_angle > 0.5 && pt->c.max_angle < 0.6);
    assert_true(pt->c.settle_time > 0.0 &&
                pt->c.settle_time == pt->t_integrated);
    assert_true(isnan(pt->c.stats.roll_amp));
  }
  cylstab_map_free(&map);
}

/* The large model's coordinates are singular at cos theta = 0: without
 * air (R = R1 = 0) a pitch swing started at theta' = 2.1 > 2 goes over the
 * top (energy theta'^2/2 - cos theta > 1), reaching theta = pi/2 with
 * theta' = sqrt(2.1^2 - 2) = 1.55. The map reports it diverged there,
 * naming the singularity (in the CSV note too), seen at the end of the RK4
 * step that crossed cos theta = singular_tol: theta within
 * pi/2 - 0.01 .. pi/2 + 1.55 h (h = 0.1); the sweep restarts from y0.
 * System (10) has no such singularity: the same start is a bounded linear
 * pitch swing there (never diverged, the flag at pi/2). */
static void
the_coordinate_singularity_should_be_diverged_and_named(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.R = 0.0;
  p.R1 = 0.0;
  p.model = CYLSTAB_MODEL_LARGE;
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), CYLSTAB_OK);
  cylstab_map_opts o = grid_opts(&p, 1.0, 1.1, 0.1);
  const double y0[CYLSTAB_NSTATE] = {0.0, 2.1, 0.0, 0.0, 0.0, 0.0};
  memcpy(o.y0, y0, sizeof y0);
  cylstab_map map;
  run_map(&m, &o, &map);
  for (size_t i = 0; i < map.n_nu; i++) {
    const cylstab_map_point *pt = &map.up[i];
    assert_int_equal(pt->c.regime, CYLSTAB_REGIME_DIVERGED);
    assert_int_equal(pt->singular, CYLSTAB_MODEL_SINGULAR_THETA);
    double th = pt->y_end[CYLSTAB_THETA];
    assert_true(th > 0.5 * 3.14159265358979 - 0.01 &&
                th < 0.5 * 3.14159265358979 + 0.16);
    assert_int_equal(pt->restart, i == 0 ? 0 : CYLSTAB_MAP_RESTART_DIVERGED);
  }
  char path[300], text[4096];
  FILE *f = fopen(support_tmp_path(path, sizeof path, "singular.csv"), "w");
  assert_non_null(f);
  assert_int_equal(cylstab_map_write_csv(&map, f), CYLSTAB_OK);
  fclose(f);
  support_slurp(path, text, sizeof text);
  assert_non_null(strstr(text, ",reached the coordinate singularity: cos "
                               "theta below singular_tol"));
  assert_non_null(strstr(text, "diverged; reached the coordinate"));
  cylstab_map_free(&map);
  p.model = CYLSTAB_MODEL_SMALL;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), CYLSTAB_OK);
  cylstab_map_opts o10 = grid_opts(&p, 1.0, 1.1, 0.1);
  memcpy(o10.y0, y0, sizeof y0);
  run_map(&m, &o10, &map);
  for (size_t i = 0; i < map.n_nu; i++) {
    assert_int_not_equal(map.up[i].c.regime, CYLSTAB_REGIME_DIVERGED);
    assert_int_equal(map.up[i].singular, 0);
    assert_int_equal(map.up[i].c.valid, 2);
  }
  cylstab_map_free(&map);
}

/* Band and hysteresis summaries of a map built by hand. */
static void summaries_should_list_runs_of_equal_regime(void **state) {
  (void)state;
  cylstab_map_point up[5], down[5];
  memset(up, 0, sizeof up);
  memset(down, 0, sizeof down);
  const int ru[5] = {0, 0, 1, 2, 2}, rd[5] = {0, 0, 1, 1, 2};
  for (int i = 0; i < 5; i++) {
    up[i].nu = down[i].nu = 1.0 + 0.1 * i;
    up[i].c.regime = (cylstab_regime)ru[i];
    down[i].c.regime = (cylstab_regime)rd[i];
    up[i].c.stats.roll_amp = down[i].c.stats.roll_amp = 0.5;
  }
  down[0].c.stats.roll_amp = 0.6; /* same regime, other amplitude */
  /* the beating speeds' windows, as the classifier leaves them: settled
   * on a beating window of depth 0.05 and 0.02 (regular modulation) */
  for (int i = 3; i < 5; i++) {
    up[i].c.stats.regime = CYLSTAB_REGIME_BEATING;
    up[i].c.stats.mod_depth = i == 3 ? 0.05 : 0.02;
    up[i].c.stats.mod_period = 90.0;
    up[i].c.stats.n_roll_max = 100;
    up[i].c.stats.yaw_amp = 0.2;
  }
  cylstab_map map = {5, up, down, NULL, 1.0, 0};
  char buf[256];
  assert_int_equal(cylstab_map_bands(&map, CYLSTAB_SWEEP_UP, buf, sizeof buf),
                   CYLSTAB_OK);
  /* a band of one grid speed is that speed (was "1.20-1.20"), the speeds
   * to 15 digits (1 + 0.1 * 2 = 1.2000000000000002 prints 1.2) */
  assert_string_equal(buf, "yaw-only 1-1.1 | constant-roll 1.2 | "
                           "beating 1.3-1.4 (depth 0.02-0.05)");
  /* judged again: at 0.03 the shallower speed is constant roll, at 0.06
   * both are; the others do not depend on the threshold */
  cylstab_classify_opts co;
  cylstab_classify_opts_default(&co);
  assert_int_equal(cylstab_map_bands_at_depth(&map, CYLSTAB_SWEEP_UP, &co, 0.03,
                                              buf, sizeof buf),
                   CYLSTAB_OK);
  assert_string_equal(buf, "yaw-only 1-1.1 | constant-roll 1.2 | "
                           "beating 1.3 (depth 0.05-0.05) | "
                           "constant-roll 1.4");
  assert_int_equal(cylstab_map_bands_at_depth(&map, CYLSTAB_SWEEP_UP, &co, 0.06,
                                              buf, sizeof buf),
                   CYLSTAB_OK);
  assert_string_equal(buf, "yaw-only 1-1.1 | constant-roll 1.2-1.4");
  assert_int_equal(cylstab_map_bands_at_depth(&map, CYLSTAB_SWEEP_UP, &co, 1.0,
                                              buf, sizeof buf),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_map_hysteresis(&map, 0.01, buf, sizeof buf),
                   CYLSTAB_OK);
  assert_string_equal(buf, "1, 1.3");
  assert_int_equal(cylstab_map_bands(&map, CYLSTAB_SWEEP_UP, buf, 10),
                   CYLSTAB_ERR_INPUT); /* does not fit */
  /* the Floquet summary: only periodic verdicts on unstable orbits */
  assert_int_equal(
      cylstab_map_floquet_unstable(&map, CYLSTAB_SWEEP_UP, buf, sizeof buf),
      CYLSTAB_ERR_INPUT); /* no cross-check run */
  map.floquet = 1;
  assert_int_equal(
      cylstab_map_floquet_unstable(&map, CYLSTAB_SWEEP_UP, buf, sizeof buf),
      CYLSTAB_OK);
  assert_string_equal(buf, "none");
  for (int i = 0; i < 5; i++) {
    down[i].floquet = 1;
    down[i].n_unstable = i >= 1 ? 2 : 0; /* 1.00 stable */
  }
  down[4].floquet = -1; /* 1.40: beating, no orbit */
  assert_int_equal(
      cylstab_map_floquet_unstable(&map, CYLSTAB_SWEEP_DOWN, buf, sizeof buf),
      CYLSTAB_OK);
  assert_string_equal(buf, "1.1-1.3");
  /* a grid of 0.005: printed %.2f, 2.785 and 2.79 both read 2.79 */
  for (int i = 0; i < 5; i++)
    up[i].nu = 2.775 + 0.005 * i;
  assert_int_equal(cylstab_map_bands(&map, CYLSTAB_SWEEP_UP, buf, sizeof buf),
                   CYLSTAB_OK);
  assert_string_equal(buf, "yaw-only 2.775-2.78 | constant-roll 2.785 | "
                           "beating 2.79-2.795 (depth 0.02-0.05)");
}

static void bad_grids_should_be_rejected(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  cylstab_map_opts o;
  cylstab_map_opts_from_params(&p, &o);
  const double bad[4][3] = {
      {1.0, 2.0, 0.0}, {1.0, 2.0, -0.1}, {2.0, 2.0, 0.1}, {0.0, 2.0, 0.1}};
  for (int k = 0; k < 4; k++) {
    o.nu_a = bad[k][0];
    o.nu_b = bad[k][1];
    o.nu_step = bad[k][2];
    cylstab_map map;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    assert_int_equal(cylstab_map_run(&m, &o, &map, &d), CYLSTAB_ERR_INPUT);
    assert_null(map.up);
  }
  assert_int_equal(cylstab_map_grid_size(0.5, 3.5, 0.01), 301);
  cylstab_sweep s;
  assert_int_equal(cylstab_sweep_parse("sideways", &s), CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_sweep_parse("both", &s), CYLSTAB_OK);
  assert_int_equal(s, CYLSTAB_SWEEP_BOTH);
}

/* docs/model.md section 6: aero = linear, R = 0, mys = czs = 0 leaves the roll
 * exactly zero and the sideslip a van der Pol oscillator; with R1 =
 * |my_b| / (mu L/l)^2 its eps is 1, so the limit cycle's amplitude is the
 * published A_vdp(1) = 2.0086198608748431 over sqrt(delta). The map must
 * call it yaw-only (a roll of exactly zero has no envelope: before the
 * fix every speed was unsettled) with that amplitude, to the 1% the
 * classifier's amplitude is asked for here (its window accuracy is
 * settle_tol = 1e-3). */
static void
vdp_limit_should_be_yaw_only_with_the_cycles_amplitude(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.aero = CYLSTAB_AERO_LINEAR;
  p.R = 0.0;
  p.mys = 0.0;
  p.czs = 0.0;
  double lol = p.L / p.l;
  p.R1 = fabs(p.my_b) / (p.mu * lol * p.mu * lol);
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), CYLSTAB_OK);
  assert_true(fabs(m.derived.eps_vdp - 1.0) < 1e-14);
  cylstab_map_opts o = grid_opts(&p, 1.0, 1.3, 0.3);
  cylstab_map map;
  run_map(&m, &o, &map);
  double amp = 2.0086198608748431 / sqrt(p.delta);
  for (size_t i = 0; i < map.n_nu; i++) {
    const cylstab_map_point *pt = &map.up[i];
    print_message("vdp nu = %g: %s yaw_amp %.9f (cycle %.9f, rel %.2e) "
                  "roll_amp %g\n",
                  pt->nu, cylstab_regime_name(pt->c.regime),
                  pt->c.stats.yaw_amp, amp,
                  fabs(pt->c.stats.yaw_amp - amp) / amp, pt->c.stats.roll_amp);
    assert_int_equal(pt->c.regime, CYLSTAB_REGIME_YAW_ONLY);
    assert_true(pt->c.stats.roll_amp == 0.0);
    assert_true(fabs(pt->c.stats.yaw_amp - amp) < 0.01 * amp);
  }
  cylstab_map_free(&map);
}

/* A parameter set whose equilibrium is stable at low speed and unstable
 * from nu ~ 1.05 (the example: mu = 0.35, delta = 256, mass = 6,
 * czs = 4, mys = 2). Up to 1.04 the motion from the default start decays:
 * rest (amplitudes below rest_amp, not yaw-only). A warm start inherits a
 * state at the equilibrium to round-off, which stays there even where the
 * equilibrium is unstable (before the fix: amplitudes of 1e-87 at 1.12,
 * called yaw-only); the sweep restarts such a speed from y0 and says so.
 * Above the loss of stability the up sweep then reaches the same yaw
 * oscillation as a start from y0 (amplitudes to the settle accuracy,
 * 1e-3, asserted to 1e-2). */
static void
sweep_after_rest_should_restart_from_the_default_start(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.mu = 0.35;
  p.delta = 256.0;
  p.mass = 6.0;
  p.czs = 4.0;
  p.mys = 2.0;
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), CYLSTAB_OK);
  cylstab_map_opts o = grid_opts(&p, 0.9, 1.2, 0.02);
  cylstab_map map, cold;
  run_map(&m, &o, &map);
  o.sweep = CYLSTAB_SWEEP_COLD;
  run_map(&m, &o, &cold);
  const cylstab_map_point *lo = at(&map, map.up, 0.92);
  assert_int_equal(at(&map, map.up, 0.9)->c.regime, CYLSTAB_REGIME_REST);
  assert_int_equal(lo->c.regime, CYLSTAB_REGIME_REST);
  assert_int_equal(lo->restart, CYLSTAB_MAP_RESTART_REST);
  assert_int_equal(at(&map, map.up, 0.9)->restart, 0);
  const double hi[3] = {1.12, 1.16, 1.2};
  for (int k = 0; k < 3; k++) {
    const cylstab_map_point *u = at(&map, map.up, hi[k]);
    const cylstab_map_point *c = at(&cold, cold.cold, hi[k]);
    print_message("nu = %g: up %s yaw %.6g, cold %s yaw %.6g\n", hi[k],
                  cylstab_regime_name(u->c.regime), u->c.stats.yaw_amp,
                  cylstab_regime_name(c->c.regime), c->c.stats.yaw_amp);
    assert_int_equal(u->c.regime, CYLSTAB_REGIME_YAW_ONLY);
    assert_int_equal(c->c.regime, CYLSTAB_REGIME_YAW_ONLY);
    assert_true(u->c.stats.yaw_amp > 0.05);
    assert_true(fabs(u->c.stats.yaw_amp - c->c.stats.yaw_amp) <
                0.01 * c->c.stats.yaw_amp);
  }
  char buf[4096];
  FILE *f = tmpfile();
  assert_non_null(f);
  assert_int_equal(cylstab_map_write_csv(&map, f), CYLSTAB_OK);
  rewind(f);
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  assert_non_null(strstr(buf, ",note\n"));
  assert_non_null(strstr(buf, "restarted from y0: the previous speed ended at "
                              "rest"));
  cylstab_map_free(&map);
  cylstab_map_free(&cold);
}

/* The large model's default start is in Euler angles (psi = 0.01, all
 * rates zero: no yaw spin), converted at each speed it starts: a speed
 * mapped from it (brute force over [0, 1], which shows the start) ends
 * exactly where the same speed from the converted state ends, at two
 * speeds whose conversions differ; the state itself (beta' = 0) ends
 * elsewhere. System (10)'s default start is the state beta = 0.01. */
static void
large_default_start_should_be_converted_at_each_speed(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_map_opts o;
  cylstab_map_opts_from_params(&p, &o);
  assert_int_equal(o.y0_euler, 0);
  for (int k = 0; k < CYLSTAB_NSTATE; k++)
    assert_true(o.y0[k] == (k == CYLSTAB_BETA ? 0.01 : 0.0));
  p.model = CYLSTAB_MODEL_LARGE;
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), CYLSTAB_OK);
  cylstab_map_opts_from_params(&p, &o);
  assert_int_equal(o.y0_euler, 1);
  o.t_fixed = 1.0;
  const double nus[2] = {1.0, 2.5};
  double dbeta[2];
  for (int i = 0; i < 2; i++) {
    cylstab_diag d;
    cylstab_diag_clear(&d);
    cylstab_map_point a, b, c;
    assert_int_equal(cylstab_map_speed(&m, &o, nus[i], 0.0, &a, &d),
                     CYLSTAB_OK);
    cylstab_map_opts s = o;
    assert_int_equal(cylstab_model_from_euler(&m, nus[i], o.y0, s.y0),
                     CYLSTAB_OK);
    dbeta[i] = s.y0[CYLSTAB_DBETA];
    s.y0_euler = 0;
    assert_int_equal(cylstab_map_speed(&m, &s, nus[i], 0.0, &b, &d),
                     CYLSTAB_OK);
    memcpy(s.y0, o.y0, sizeof s.y0);
    assert_int_equal(cylstab_map_speed(&m, &s, nus[i], 0.0, &c, &d),
                     CYLSTAB_OK);
    for (int k = 0; k < CYLSTAB_NSTATE; k++)
      assert_true(a.y_end[k] == b.y_end[k]);
    assert_true(a.y_end[CYLSTAB_DBETA] != c.y_end[CYLSTAB_DBETA]);
  }
  assert_true(dbeta[0] != 0.0 && dbeta[1] != 0.0 && dbeta[0] != dbeta[1]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(default_up_sweep_should_give_the_papers_regimes),
      cmocka_unit_test(results_should_not_depend_on_threads),
      cmocka_unit_test(floquet_cross_check_should_agree_with_the_verdict),
      cmocka_unit_test(floquet_start_should_reach_the_simulated_starts_orbit),
      cmocka_unit_test(slow_growth_next_to_an_orbit_should_not_be_a_verdict),
      cmocka_unit_test(leaving_the_bound_should_be_diverged),
      cmocka_unit_test(the_coordinate_singularity_should_be_diverged_and_named),
      cmocka_unit_test(summaries_should_list_runs_of_equal_regime),
      cmocka_unit_test(bad_grids_should_be_rejected),
      cmocka_unit_test(vdp_limit_should_be_yaw_only_with_the_cycles_amplitude),
      cmocka_unit_test(sweep_after_rest_should_restart_from_the_default_start),
      cmocka_unit_test(large_default_start_should_be_converted_at_each_speed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
