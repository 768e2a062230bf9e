/* The CVODE wrapper: textbook systems through the cylstab_ode interface
 * (exact solutions, a right-hand side with a jump, divergence, a failing
 * right-hand side), and the cylinder model in its van der Pol limit
 * (docs/model.md section 6), with the stabilizer (averaging), at the default
 * parameters, and with the discontinuous printed table. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/integrate.h"
#include "support_core.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static cylstab_integrate_opts tight(double rtol, double atol) {
  cylstab_integrate_opts o;
  memset(&o, 0, sizeof o);
  o.rtol = rtol;
  o.atol = atol;
  o.max_steps = 1000000;
  o.method = CYLSTAB_METHOD_ADAMS;
  o.bound = 0.0;
  return o;
}

/* An integrator from (0, y0) whose creation must succeed. */
static cylstab_integrator *start(const cylstab_ode *ode,
                                 const cylstab_integrate_opts *o,
                                 const double *y0) {
  cylstab_integrator *it = NULL;
  cylstab_diag diag;
  assert_int_equal(cylstab_integrator_create(ode, o, 0.0, y0, &it, &diag), 0);
  return it;
}

/* ---- textbook systems ------------------------------------------------ */

/* x' = v, v' = -x (support_harmonic_rhs); switching functions x -+ 0.3
 * where nothing jumps, so the solution is cos t whatever the restarts do. */

static int osc_switches(double t, const double *y, double p, double *g,
                        void *user) {
  (void)t;
  (void)p;
  (void)user;
  g[0] = y[0] - 0.3;
  g[1] = y[0] + 0.3;
  return 0;
}

/* Dense output at many times while the integrator restarts at every switch
 * crossing: outputs that fall inside a step that ends at a crossing, or
 * whose step is cut by a restart, must still be the interpolated solution.
 * rtol 1e-10 over ~5 periods: global error ~1e-9; 1e-7 leaves a margin and
 * is far below the error of a wrong interpolant (>= 1e-3). */
static void advance_should_interpolate_across_restarts(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, support_harmonic_rhs, NULL);
  ode.n_switch = 2;
  ode.switches = osc_switches;
  cylstab_integrate_opts o = tight(1e-10, 1e-12);
  double y0[2] = {1.0, 0.0}, y[2];
  cylstab_integrator *it = start(&ode, &o, y0);
  cylstab_diag diag;
  double worst = 0.0;
  for (int i = 1; i <= 3000; i++) {
    double t = 0.01 * i;
    int st = cylstab_integrator_advance(it, t, y, &diag);
    if (st != CYLSTAB_OK)
      fail_msg("advance to %g: %s", t, diag.message);
    worst = fmax(worst, fmax(fabs(y[0] - cos(t)), fabs(y[1] + sin(t))));
  }
  cylstab_integrate_stats stats;
  cylstab_integrator_stats(it, &stats);
  /* x = cos t crosses +-0.3 four times per period 2 pi: 19 times in 30 */
  assert_int_equal(stats.restarts, 19);
  print_message("oscillator: worst error %.3g over %ld restarts\n", worst,
                stats.restarts);
  assert_true(worst < 1e-7);
  cylstab_integrator_free(it);
}

/* x'' = -sign(x): a right-hand side that jumps at x = 0. From x = 1,
 * x' = 0 the exact motion is made of parabolas, period 4 sqrt(2), crossing
 * x = 0 at t = (2k+1) sqrt(2). */
static int bang_rhs(double t, const double *y, double p, double *f,
                    void *user) {
  (void)t;
  (void)p;
  (void)user;
  f[0] = y[1];
  f[1] = y[0] > 0.0 ? -1.0 : (y[0] < 0.0 ? 1.0 : (y[1] > 0.0 ? 1.0 : -1.0));
  return 0;
}

static int bang_switch(double t, const double *y, double p, double *g,
                       void *user) {
  (void)t;
  (void)p;
  (void)user;
  g[0] = y[0];
  return 0;
}

static void bang_exact(double t, double *x, double *v) {
  double q = sqrt(2.0), T = 4.0 * q;
  double s = fmod(t, T);
  if (s <= q) {
    *x = 1.0 - s * s / 2.0;
    *v = -s;
  } else if (s <= 3.0 * q) {
    *x = -1.0 + (s - 2.0 * q) * (s - 2.0 * q) / 2.0;
    *v = s - 2.0 * q;
  } else {
    *x = 1.0 - (s - T) * (s - T) / 2.0;
    *v = -(s - T);
  }
}

static void advance_should_restart_at_a_jump(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, bang_rhs, NULL);
  ode.n_switch = 1;
  ode.switches = bang_switch;
  cylstab_integrate_opts o = tight(1e-10, 1e-12);
  double y0[2] = {1.0, 0.0}, y[2];
  cylstab_integrator *it = start(&ode, &o, y0);
  cylstab_diag diag;
  double worst = 0.0;
  for (int i = 1; i <= 200; i++) {
    double t = 0.1 * i, x, v;
    int st = cylstab_integrator_advance(it, t, y, &diag);
    if (st != CYLSTAB_OK)
      fail_msg("advance to %g: %s", t, diag.message);
    bang_exact(t, &x, &v);
    worst = fmax(worst, fmax(fabs(y[0] - x), fabs(y[1] - v)));
  }
  cylstab_integrate_stats stats;
  cylstab_integrator_stats(it, &stats);
  print_message("bang-bang: worst error %.3g, %ld restarts, %ld steps\n", worst,
                stats.restarts, stats.steps);
  /* crossings at (2k+1) sqrt(2) <= 20: k = 0..6 */
  assert_int_equal(stats.restarts, 7);
  /* local errors of rtol 1e-10 accumulate over ~350 steps and 20 time
   * units: ~1e-8 measured (with or without restarts, CVODE's own step
   * control copes with this jump); 1e-7 bounds it. */
  assert_true(worst < 1e-7);

  /* step by step: the steps end at the crossings (the restart points) */
  assert_int_equal(cylstab_integrator_reset(it, 0.0, y0, NAN, &diag), 0);
  long seen = 0;
  double t = 0.0, t_prev = 0.0;
  while (t < 20.0) {
    t_prev = t;
    assert_int_equal(cylstab_integrator_step(it, 20.0, &t, y, &diag), 0);
    cylstab_integrator_stats(it, &stats);
    if (stats.restarts > seen) {
      seen = stats.restarts;
      double tc = (2.0 * (double)seen - 1.0) * sqrt(2.0);
      /* the numerical x crosses where the numerical solution does: its
       * time is off by the solution error (< 1e-7, |x'| = sqrt(2) there),
       * but x itself is at the switch to the root tolerance */
      if (!(fabs(t - tc) < 1e-7))
        fail_msg("crossing %ld at %.17g, exact %.17g (x %g)", seen, t, tc,
                 y[0]);
      assert_true(fabs(y[0]) < 1e-12);
      /* the interpolant of the step that ended at the crossing is still
       * there (the restart happens at the next step) */
      double ym[2], xm, vm, tm = 0.5 * (t_prev + t);
      assert_int_equal(cylstab_integrator_interpolate(it, tm, ym, &diag), 0);
      bang_exact(tm, &xm, &vm);
      assert_true(fabs(ym[0] - xm) < 1e-7);
      /* and nothing past the crossing */
      assert_int_equal(cylstab_integrator_interpolate(it, t + 1e-3, ym, &diag),
                       CYLSTAB_ERR_INPUT);
    }
  }
  assert_int_equal(seen, 7);
  cylstab_integrator_free(it);
}

/* y' = y leaves any bound: a named result, with the state where it left. */
static int grow_rhs(double t, const double *y, double p, double *f,
                    void *user) {
  (void)t;
  (void)user;
  f[0] = p * y[0];
  f[1] = 0.0;
  return 0;
}

static void advance_should_stop_on_divergence(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, grow_rhs, NULL);
  ode.p = 1.0;
  cylstab_integrate_opts o = tight(1e-8, 1e-10);
  o.bound = 100.0;
  double y0[2] = {1.0, 0.5}, y[2];
  cylstab_integrator *it = start(&ode, &o, y0);
  cylstab_diag diag;
  int st = cylstab_integrator_advance(it, 50.0, y, &diag);
  assert_int_equal(st, CYLSTAB_DIVERGED);
  double t = cylstab_integrator_time(it);
  /* left |y| <= 100 at t = ln 100 = 4.605, detected at the end of the
   * step that crossed: within one step (< 1 time unit here) after it */
  assert_true(y[0] > 100.0);
  assert_true(t >= log(100.0) && t < log(100.0) + 1.0);
  assert_true(fabs(y[0] - exp(t)) < 1e-6 * exp(t));
  cylstab_integrator_free(it);

  /* the same through the one-call convenience function */
  assert_int_equal(cylstab_integrate(&ode, &o, 0.0, y0, 50.0, y, &diag),
                   CYLSTAB_DIVERGED);

  /* only the bounded components count */
  const unsigned char mask[2] = {0, 1};
  ode.bounded = mask;
  assert_int_equal(cylstab_integrate(&ode, &o, 0.0, y0, 6.0, y, &diag),
                   CYLSTAB_OK);
  assert_true(fabs(y[0] - exp(6.0)) < 1e-6 * exp(6.0));
  /* and a bound <= 0 disables the check */
  ode.bounded = NULL;
  o.bound = 0.0;
  assert_int_equal(cylstab_integrate(&ode, &o, 0.0, y0, 6.0, y, &diag),
                   CYLSTAB_OK);
}

/* cylstab's vector operations (CYLSTAB_VECOPS_OWN) integrate as
 * accurately as SUNDIALS': 12 uncoupled oscillators x'' = -w^2 x (24
 * components, past the norm's unrolled part), fixed-point and Newton
 * iterations, rtol 1e-10 over t = 10. The norms differ in the last bit,
 * and CVODE's step and order choices react to that (224 against 182 steps
 * with Newton here), so the two runs differ by their global errors: each
 * within 3e-8 of the exact solution, and of each other (rtol 1e-10 per
 * step over ~300 steps; measured 3e-9 .. 1.2e-8). */
static int oscillators_rhs(double t, const double *y, double p, double *f,
                           void *user) {
  (void)t;
  (void)p;
  (void)user;
  for (size_t k = 0; k < 12; k++) {
    double w = 0.5 + 0.1 * (double)k;
    f[2 * k] = y[2 * k + 1];
    f[2 * k + 1] = -w * w * y[2 * k];
  }
  return 0;
}

static void own_vector_ops_should_match_sundials(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(24, oscillators_rhs, NULL);
  double y0[24], ys[24], yo[24];
  for (size_t k = 0; k < 12; k++) {
    y0[2 * k] = 1.0 + 0.1 * (double)k;
    y0[2 * k + 1] = -0.3;
  }
  cylstab_diag diag;
  for (int fp = 0; fp < 2; fp++) {
    cylstab_integrate_opts o = tight(1e-10, 1e-12);
    o.iteration = fp ? CYLSTAB_ITER_FIXED_POINT : CYLSTAB_ITER_NEWTON;
    cylstab_integrate_stats st_s, st_o;
    cylstab_integrator *it = start(&ode, &o, y0);
    assert_int_equal(cylstab_integrator_advance(it, 10.0, ys, &diag), 0);
    cylstab_integrator_stats(it, &st_s);
    cylstab_integrator_free(it);
    o.vector_ops = CYLSTAB_VECOPS_OWN;
    it = start(&ode, &o, y0);
    assert_int_equal(cylstab_integrator_advance(it, 10.0, yo, &diag), 0);
    cylstab_integrator_stats(it, &st_o);
    cylstab_integrator_free(it);
    double err_o = 0.0, err_s = 0.0;
    for (size_t k = 0; k < 12; k++) {
      double w = 0.5 + 0.1 * (double)k;
      double x = y0[2 * k] * cos(w * 10.0) + y0[2 * k + 1] / w * sin(w * 10.0);
      err_o = fmax(err_o, fabs(yo[2 * k] - x));
      err_s = fmax(err_s, fabs(ys[2 * k] - x));
    }
    fprintf(stderr,
            "own vector ops (%s): error %.3g (SUNDIALS' %.3g), |own - "
            "sundials| = %.3g, steps %ld (%ld)\n",
            fp ? "fixed point" : "Newton", err_o, err_s,
            support_max_diff(yo, ys, 24), st_o.steps, st_s.steps);
    assert_true(err_o < 3e-8);
    assert_true(err_s < 3e-8);
    assert_true(support_max_diff(yo, ys, 24) < 3e-8);
  }
}

/* Fixed-point iteration (no Jacobian, no linear solver) on a non-stiff
 * system: x'' = -x over ~3 periods at rtol 1e-10 gives cos t to 1e-8 (the
 * global error of that tolerance, as with Newton's iteration; the two
 * agree to the same level) and evaluates no Jacobian. */
static void fixed_point_should_integrate_a_non_stiff_system(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, support_harmonic_rhs, NULL);
  const double y0[2] = {1.0, 0.0};
  double yn[2], yf[2];
  cylstab_integrate_opts o = tight(1e-10, 1e-12);
  cylstab_diag diag;
  cylstab_integrator *it = start(&ode, &o, y0);
  assert_int_equal(cylstab_integrator_advance(it, 20.0, yn, &diag), 0);
  cylstab_integrator_free(it);
  o.iteration = CYLSTAB_ITER_FIXED_POINT;
  it = start(&ode, &o, y0);
  assert_int_equal(cylstab_integrator_advance(it, 20.0, yf, &diag), 0);
  cylstab_integrate_stats stats;
  cylstab_integrator_stats(it, &stats);
  cylstab_integrator_free(it);
  fprintf(stderr,
          "fixed point: |x - cos 20| = %.3g, |x_fp - x_newton| = %.3g, %ld "
          "steps\n",
          fabs(yf[0] - cos(20.0)), support_max_diff(yf, yn, 2), stats.steps);
  assert_true(fabs(yf[0] - cos(20.0)) < 1e-8);
  assert_true(fabs(yf[1] + sin(20.0)) < 1e-8);
  assert_true(support_max_diff(yf, yn, 2) < 1e-8);
  assert_true(stats.steps > 0);
  assert_int_equal(stats.jac_evals, 0);
}

/* The domain is checked after every step, the bound disabled: x = cos t
 * leaves x > 0 at t = pi/2 and the integration stops at the end of that
 * CVODE step, the state there (x <= 0, on the exact solution to the
 * tolerance). */
static void advance_should_stop_where_the_state_leaves_the_domain(void **st) {
  (void)st;
  cylstab_ode ode = support_ode(2, support_harmonic_rhs, NULL);
  ode.domain = support_half_plane_domain;
  cylstab_integrate_opts o = tight(1e-10, 1e-12);
  double y0[2] = {1.0, 0.0}, y[2];
  cylstab_integrator *it = start(&ode, &o, y0);
  cylstab_diag diag;
  assert_int_equal(cylstab_integrator_advance(it, 10.0, y, &diag),
                   CYLSTAB_DIVERGED);
  double t = cylstab_integrator_time(it);
  assert_true(t >= 0.5 * SUPPORT_PI && t < 0.5 * SUPPORT_PI + 1.0);
  assert_true(y[0] <= 0.0 && fabs(y[0] - cos(t)) < 1e-7);
  cylstab_integrator_free(it);
}

/* Right-hand sides that fail: a non-finite value written with status 0,
 * a non-zero status from the first call, and one that starts failing
 * part-way (t > 1). Each is CYLSTAB_ERR_RHS with a diagnostic, never
 * numbers and never a hang. */
static int nan_rhs(double t, const double *y, double p, double *f, void *user) {
  (void)t;
  (void)y;
  (void)p;
  (void)user;
  f[0] = NAN;
  return 0;
}

static int fail_rhs(double t, const double *y, double p, double *f,
                    void *user) {
  (void)p;
  (void)user;
  f[0] = -y[0];
  return t > *(const double *)user ? 1 : 0;
}

static int late_nan_rhs(double t, const double *y, double p, double *f,
                        void *user) {
  (void)p;
  (void)user;
  f[0] = t > 1.0 ? NAN : -y[0];
  return 0;
}

static void advance_should_report_a_failing_rhs(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(1, NULL, NULL);
  cylstab_integrate_opts o = tight(1e-8, 1e-10);
  o.max_steps = 100000;
  double y0[1] = {1.0}, y[1];
  cylstab_diag diag;

  ode.rhs = nan_rhs;
  cylstab_diag_clear(&diag);
  assert_int_equal(cylstab_integrate(&ode, &o, 0.0, y0, 2.0, y, &diag),
                   CYLSTAB_ERR_RHS);
  assert_true(diag.status == CYLSTAB_ERR_RHS && diag.message[0] != '\0');
  print_message("NaN rhs: %s: %s\n", diag.where, diag.message);

  double always = -1.0;
  ode.rhs = fail_rhs;
  ode.user = &always;
  cylstab_diag_clear(&diag);
  assert_int_equal(cylstab_integrate(&ode, &o, 0.0, y0, 2.0, y, &diag),
                   CYLSTAB_ERR_RHS);
  assert_true(diag.message[0] != '\0');

  double after_one = 1.0;
  ode.user = &after_one;
  cylstab_diag_clear(&diag);
  assert_int_equal(cylstab_integrate(&ode, &o, 0.0, y0, 2.0, y, &diag),
                   CYLSTAB_ERR_RHS);
  print_message("rhs failing at t > 1: %s: %s\n", diag.where, diag.message);

  ode.rhs = late_nan_rhs;
  ode.user = NULL;
  cylstab_diag_clear(&diag);
  assert_int_equal(cylstab_integrate(&ode, &o, 0.0, y0, 2.0, y, &diag),
                   CYLSTAB_ERR_RHS);
  assert_true(strstr(diag.message, "t = 1") != NULL ||
              strstr(diag.message, "t = 0.9") != NULL);
  print_message("NaN at t > 1: %s: %s\n", diag.where, diag.message);
}

static void create_should_reject_bad_input(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, support_harmonic_rhs, NULL);
  double y0[2] = {1.0, 0.0};
  cylstab_integrator *it = (cylstab_integrator *)&ode;
  cylstab_diag diag;
  cylstab_integrate_opts o = tight(0.0, 1e-10);
  assert_int_equal(cylstab_integrator_create(&ode, &o, 0.0, y0, &it, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_null(it);
  o = tight(1e-8, 1e-10);
  ode.n_switch = 1; /* but no switching function */
  assert_int_equal(cylstab_integrator_create(&ode, &o, 0.0, y0, &it, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_null(it);
  ode.n_switch = 0;
  ode.rhs = NULL;
  assert_int_equal(cylstab_integrator_create(&ode, &o, 0.0, y0, &it, &diag),
                   CYLSTAB_ERR_INPUT);
  cylstab_integrator_free(NULL);
  /* going backwards is refused */
  ode.rhs = support_harmonic_rhs;
  assert_int_equal(cylstab_integrator_create(&ode, &o, 0.0, y0, &it, &diag), 0);
  double y[2];
  assert_int_equal(cylstab_integrator_advance(it, 1.0, y, &diag), 0);
  assert_int_equal(cylstab_integrator_advance(it, 0.5, y, &diag),
                   CYLSTAB_ERR_INPUT);
  /* reset with a new parameter reuses the integrator from scratch */
  assert_int_equal(cylstab_integrator_reset(it, 0.0, y0, NAN, &diag), 0);
  assert_int_equal(cylstab_integrator_advance(it, 1.0, y, &diag), 0);
  assert_true(fabs(y[0] - cos(1.0)) < 1e-6);
  cylstab_integrator_free(it);
}

/* ---- output on a time grid ----------------------------------------- */

/* Grid points are the decimals meant: 0.1 + 2 * 0.1 is 0.30000000000000004
 * in binary, the grid point is the double nearest 0.3; every point stays
 * within 5e-15 relative of the plain sum (15 significant digits). The
 * count includes the end within 1e-9 steps and refuses bad grids. */
static void grid_should_give_the_decimal_points(void **state) {
  (void)state;
  assert_true(0.1 + 2.0 * 0.1 != 0.3);
  assert_true(cylstab_grid_point(0.1, 0.1, 2) == 0.3);
  assert_true(cylstab_grid_point(0.5, 0.01, 220) == 2.7);
  assert_true(cylstab_grid_point(0.2, 0.01, 380) == 4.0);
  for (size_t k = 0; k < 1000; k++) {
    double sum = 0.2 + (double)k * 0.003, g = cylstab_grid_point(0.2, 0.003, k);
    assert_true(fabs(g - sum) <= 5e-15 * fabs(sum));
  }
  assert_int_equal(cylstab_grid_count(0.0, 1.0, 0.1), 11);
  assert_int_equal(cylstab_grid_count(0.5, 3.5, 0.01), 301);
  assert_int_equal(cylstab_grid_count(0.2, 4.0, 0.01), 381);
  assert_int_equal(cylstab_grid_count(1.0, 1.0, 0.1), 1);
  assert_int_equal(cylstab_grid_count(0.0, 1.0, 0.3), 4);
  assert_int_equal(cylstab_grid_count(2.0, 1.0, 0.1), 0);
  assert_int_equal(cylstab_grid_count(0.0, 1.0, 0.0), 0);
  assert_int_equal(cylstab_grid_count(0.0, 1.0, -0.1), 0);
  assert_int_equal(cylstab_grid_count(0.0, NAN, 0.1), 0);
  assert_int_equal(cylstab_grid_count(0.0, 1.0, 1e-9), 0); /* > 1e8 */
}

typedef struct samples {
  size_t n, stop_at;
  double t[64], x[64];
} samples;

static int keep(double t, const double *y, void *user) {
  samples *s = user;
  if (s->n < 64) {
    s->t[s->n] = t;
    s->x[s->n] = y[0];
  }
  s->n++;
  return s->stop_at > 0 && s->n == s->stop_at ? CYLSTAB_ERR_IO : CYLSTAB_OK;
}

/* x'' = -x from (1, 0): samples at 0, 0.25, ..., 1 and at the end 1.1
 * (off the grid), each cos t to 1e-7 (rtol 1e-10: the global error over
 * one time unit is ~1e-10); the last sample returned. */
static void integrate_grid_should_sample_the_solution(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, support_harmonic_rhs, NULL);
  cylstab_integrate_opts o = tight(1e-10, 1e-12);
  double y0[2] = {1.0, 0.0}, y_last[2], t_last = NAN;
  samples s = {0};
  assert_int_equal(cylstab_integrate_grid(&ode, &o, 0.0, y0, 1.1, 0.25, keep,
                                          &s, &t_last, y_last, NULL),
                   CYLSTAB_OK);
  assert_int_equal(s.n, 6);
  const double want[6] = {0.0, 0.25, 0.5, 0.75, 1.0, 1.1};
  for (size_t i = 0; i < 6; i++) {
    assert_true(s.t[i] == want[i]);
    assert_true(fabs(s.x[i] - cos(want[i])) < 1e-7);
  }
  assert_true(t_last == 1.1);
  assert_true(fabs(y_last[0] - cos(1.1)) < 1e-7);
  /* an end on the grid is sampled once */
  memset(&s, 0, sizeof s);
  assert_int_equal(cylstab_integrate_grid(&ode, &o, 0.0, y0, 1.0, 0.1, keep, &s,
                                          NULL, NULL, NULL),
                   CYLSTAB_OK);
  assert_int_equal(s.n, 11);
  assert_true(s.t[3] == 0.3 && s.t[10] == 1.0);
  /* a sink that stops: its status, the samples before it stand */
  memset(&s, 0, sizeof s);
  s.stop_at = 3;
  assert_int_equal(cylstab_integrate_grid(&ode, &o, 0.0, y0, 1.0, 0.1, keep, &s,
                                          &t_last, NULL, NULL),
                   CYLSTAB_ERR_IO);
  assert_int_equal(s.n, 3);
  assert_true(t_last == 0.2);
  /* bad input */
  cylstab_diag diag;
  assert_int_equal(cylstab_integrate_grid(&ode, &o, 1.0, y0, 1.0, 0.1, keep, &s,
                                          NULL, NULL, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_integrate_grid(&ode, &o, 0.0, y0, 1.0, 0.0, keep, &s,
                                          NULL, NULL, &diag),
                   CYLSTAB_ERR_INPUT);
}

/* y' = y from 1 with the bound 100: CYLSTAB_DIVERGED, the last sample the
 * state where the bound was crossed (t >= ln 100, within a step); a
 * failing right-hand side is its error status. */
static void integrate_grid_should_end_at_divergence(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, grow_rhs, NULL);
  ode.p = 1.0;
  cylstab_integrate_opts o = tight(1e-8, 1e-10);
  o.bound = 100.0;
  double y0[2] = {1.0, 0.5}, y_last[2], t_last = NAN;
  samples s = {0};
  assert_int_equal(cylstab_integrate_grid(&ode, &o, 0.0, y0, 50.0, 1.0, keep,
                                          &s, &t_last, y_last, NULL),
                   CYLSTAB_DIVERGED);
  assert_true(t_last >= log(100.0) && t_last < log(100.0) + 1.0);
  assert_true(y_last[0] > 100.0);
  assert_int_equal(s.n, 6); /* t = 0, 1, 2, 3, 4 and the crossing */
  assert_true(s.t[5] == t_last);
  cylstab_ode bad = support_ode(2, nan_rhs, NULL);
  cylstab_diag diag;
  memset(&s, 0, sizeof s);
  assert_int_equal(cylstab_integrate_grid(&bad, &o, 0.0, y0, 1.0, 0.1, keep, &s,
                                          NULL, NULL, &diag),
                   CYLSTAB_ERR_RHS);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(advance_should_interpolate_across_restarts),
      cmocka_unit_test(advance_should_restart_at_a_jump),
      cmocka_unit_test(advance_should_stop_on_divergence),
      cmocka_unit_test(advance_should_stop_where_the_state_leaves_the_domain),
      cmocka_unit_test(advance_should_report_a_failing_rhs),
      cmocka_unit_test(fixed_point_should_integrate_a_non_stiff_system),
      cmocka_unit_test(own_vector_ops_should_match_sundials),
      cmocka_unit_test(create_should_reject_bad_input),
      cmocka_unit_test(grid_should_give_the_decimal_points),
      cmocka_unit_test(integrate_grid_should_sample_the_solution),
      cmocka_unit_test(integrate_grid_should_end_at_divergence),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
