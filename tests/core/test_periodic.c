/* Periodic orbits by multiple shooting: textbook systems with published or
 * closed-form answers run through the same solver as the cylinder. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/periodic.h"
#include "support_core.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ---- classical van der Pol x'' - eps (1 - x^2) x' + x = 0, p = eps ---- */
static int vdp_rhs(double t, const double *y, double p, double *f, void *user) {
  (void)t;
  (void)user;
  f[0] = y[1];
  f[1] = p * (1.0 - y[0] * y[0]) * y[1] - y[0];
  return 0;
}
static int vdp_jac(double t, const double *y, double p, double *j, void *user) {
  (void)t;
  (void)user;
  j[0] = 0.0;
  j[1] = -2.0 * p * y[0] * y[1] - 1.0;
  j[2] = 1.0;
  j[3] = p * (1.0 - y[0] * y[0]);
  return 0;
}
static cylstab_ode vdp_ode(double eps) {
  cylstab_ode o = support_ode(2, vdp_rhs, NULL);
  o.jac = vdp_jac;
  o.p = eps;
  return o;
}

/* ---- Hopf normal form x' = p x - w y - x r^2, y' = w x + p y - y r^2
 * (support_hopf_nf_rhs): the cycle r = sqrt(p), period 2 pi / w;
 * multipliers 1, exp(-2 p T). */

static cylstab_periodic_opts test_opts(void) {
  cylstab_periodic_opts o;
  cylstab_periodic_opts_default(&o);
  return o;
}

static void solve_vdp(double eps, cylstab_orbit *o) {
  cylstab_ode ode = vdp_ode(eps);
  cylstab_periodic_opts op = test_opts();
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  assert_int_equal(cylstab_shooter_create(&ode, &op, &s, &d), CYLSTAB_OK);
  const double y0[2] = {0.5, 0.0};
  int st = cylstab_periodic_guess_sim(s, eps, y0, o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "guess: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  st = cylstab_periodic_solve(s, o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "solve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  cylstab_shooter_free(s);
}

/* Published values (docs/model.md section 6; the 16-digit eps = 1 pair is the
 * standard benchmark value). The shooting residual is <= 1e-10 and CVODE
 * runs at rtol 1e-12, so the period and the located maximum carry errors
 * of ~1e-10 relative: 1e-8 leaves two orders of margin. */
static void vdp_should_match_published_period_and_amplitude_eps1(void **st) {
  (void)st;
  cylstab_orbit o;
  solve_vdp(1.0, &o);
  double T = 6.6632868593231301, A = 2.0086198608748431;
  fprintf(stderr,
          "vdp eps=1: period rel err %.3g, amplitude rel err %.3g, "
          "|mu_triv - 1| = %.3g, residual %.3g, %ld Newton its\n",
          fabs(o.period - T) / T, fabs(o.xmax[0] - A) / A, o.trivial_error,
          o.residual, o.newton_iters);
  assert_true(fabs(o.period - T) / T < 1e-8);
  assert_true(fabs(o.xmax[0] - A) / A < 1e-8);
  assert_true(fabs(-o.xmin[0] - A) / A < 1e-8);
  assert_true(o.residual <= 1e-10);
  assert_true(o.trivial_error < 1e-6);
  assert_int_equal(o.stable, 1);
}

/* The profile of a solved orbit is gathered along the integrations of its
 * monodromies (the state is part of the variational system, over the M
 * segments); the same orbit's profile from an integration of its own
 * over the period (the shooter's monodromies then belong to another
 * orbit) must agree with it to the shooting residual (each segment's end
 * misses the next start by at most newton_tol = 1e-10) carried along the
 * period. The mean of x' is (x(T) - x(0)) / T, exactly 0: gathered over
 * the segments it is the sum of the misses over T, from one integration
 * the end's distance from its start; measured 6e-12 and -4.3e-10, the
 * extrema within 6e-12 of each other: 1e-9. Both must match the published
 * amplitude of van der Pol at eps = 1 to 1e-8 and a mean of x of zero
 * (the cycle is symmetric under x -> -x). */
static void profile_should_not_depend_on_where_it_is_gathered(void **st) {
  (void)st;
  cylstab_ode ode = vdp_ode(1.0);
  cylstab_periodic_opts op = test_opts();
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  assert_int_equal(cylstab_shooter_create(&ode, &op, &s, &d), CYLSTAB_OK);
  const double y0[2] = {0.5, 0.0};
  cylstab_orbit o, other, own;
  assert_int_equal(cylstab_periodic_guess_sim(s, 1.0, y0, &o, &d), CYLSTAB_OK);
  assert_int_equal(cylstab_periodic_solve(s, &o, &d), CYLSTAB_OK);
  other = o;
  other.p = 1.1;
  assert_int_equal(cylstab_periodic_floquet(s, &other, NULL, &d), CYLSTAB_OK);
  own = o;
  memset(own.xmin, 0, sizeof own.xmin);
  memset(own.xmax, 0, sizeof own.xmax);
  memset(own.xmean, 0, sizeof own.xmean);
  assert_int_equal(cylstab_periodic_profile(s, &own, &d), CYLSTAB_OK);
  double A = 2.0086198608748431, worst = 0.0;
  for (size_t k = 0; k < 2; k++) {
    double dmin = fabs(own.xmin[k] - o.xmin[k]) / (1.0 + fabs(o.xmin[k]));
    double dmax = fabs(own.xmax[k] - o.xmax[k]) / (1.0 + fabs(o.xmax[k]));
    worst = fmax(worst, fmax(dmin, dmax));
    worst = fmax(worst, fabs(own.xmean[k] - o.xmean[k]));
  }
  fprintf(stderr,
          "vdp profile: monodromy integrations vs its own %.3g; amplitude "
          "rel err %.3g / %.3g\n",
          worst, fabs(o.xmax[0] - A) / A, fabs(own.xmax[0] - A) / A);
  assert_true(worst < 1e-9);
  assert_true(fabs(o.xmax[0] - A) / A < 1e-8);
  assert_true(fabs(own.xmax[0] - A) / A < 1e-8);
  assert_true(fabs(-o.xmin[0] - A) / A < 1e-8);
  assert_true(fabs(o.xmean[0]) < 1e-8);
  assert_true(fabs(own.xmean[0]) < 1e-8);
  cylstab_shooter_free(s);
}

/* eps = 5: period 11.6122306677 (published to 12 digits); the relaxation
 * oscillation has fast jumps, 1e-6 relative as the issue asks. */
static void vdp_should_match_published_period_eps5(void **st) {
  (void)st;
  cylstab_orbit o;
  solve_vdp(5.0, &o);
  double T = 11.6122306677;
  fprintf(stderr, "vdp eps=5: period rel err %.3g, |mu_triv - 1| = %.3g\n",
          fabs(o.period - T) / T, o.trivial_error);
  assert_true(fabs(o.period - T) / T < 1e-6);
  assert_true(o.trivial_error < 1e-6);
  assert_int_equal(o.stable, 1);
}

/* The variational integrations: Newton's iteration inside CVODE (the
 * dense LU of the n(n+2) system) and the fixed-point iteration give the
 * same orbit and multipliers (both integrate to rtol 1e-12: the
 * multipliers' error is ~1e-10, |mu_triv - 1| measures it), and Newton
 * matrices integrated to jac_rtol = 1e-8 instead of 1e-12 leave the
 * solve's iteration count and its solution unchanged (the residual
 * decides the solution; the matrix only the rate). vdp, eps = 1. */
static void solve_vdp_with(const cylstab_periodic_opts *op, cylstab_orbit *o) {
  cylstab_ode ode = vdp_ode(1.0);
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  assert_int_equal(cylstab_shooter_create(&ode, op, &s, &d), CYLSTAB_OK);
  /* a start off the cycle (radius 2.2 sampled on a circle, period 7), the
   * same for every variant, so that Newton has a few iterations to do */
  memset(o, 0, sizeof *o);
  o->n = 2;
  o->m = op->segments;
  o->p = 1.0;
  o->period = 7.0;
  for (size_t i = 0; i < o->m; i++) {
    double ph = 2.0 * PI * (double)i / (double)o->m;
    o->x[2 * i] = 2.2 * cos(ph);
    o->x[2 * i + 1] = -2.2 * sin(ph);
  }
  int st = cylstab_periodic_solve(s, o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "solve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  cylstab_shooter_free(s);
}

static void variational_options_should_not_change_the_orbit(void **st) {
  (void)st;
  cylstab_periodic_opts exact = test_opts();
  exact.var_iteration = CYLSTAB_ITER_NEWTON;
  exact.jac_rtol = exact.integ.rtol;
  exact.jac_atol = exact.integ.atol;
  cylstab_periodic_opts fp = exact;
  fp.var_iteration = CYLSTAB_ITER_FIXED_POINT;
  cylstab_periodic_opts dflt = test_opts();
  assert_int_equal(dflt.var_iteration, CYLSTAB_ITER_FIXED_POINT);
  assert_true(dflt.jac_rtol > dflt.integ.rtol);
  cylstab_orbit oe, of, od;
  solve_vdp_with(&exact, &oe);
  solve_vdp_with(&fp, &of);
  solve_vdp_with(&dflt, &od);
  fprintf(stderr,
          "vdp: Newton its %ld (exact) %ld (fixed point) %ld (default); "
          "period diff %.3g %.3g; |mu_2| diff %.3g %.3g\n",
          oe.newton_iters, of.newton_iters, od.newton_iters,
          fabs(of.period - oe.period), fabs(od.period - oe.period),
          fabs(of.mult_re[1] - oe.mult_re[1]),
          fabs(od.mult_re[1] - oe.mult_re[1]));
  assert_true(oe.newton_iters >= 3);
  assert_int_equal(of.newton_iters, oe.newton_iters);
  assert_int_equal(od.newton_iters, oe.newton_iters);
  assert_true(fabs(of.period - oe.period) < 1e-10 * oe.period);
  assert_true(fabs(od.period - oe.period) < 1e-10 * oe.period);
  for (size_t i = 0; i < 2; i++) {
    assert_true(fabs(of.mult_re[i] - oe.mult_re[i]) < 1e-9);
    assert_true(fabs(od.mult_re[i] - oe.mult_re[i]) < 1e-9);
  }
  assert_true(od.trivial_error < 1e-9);
}

/* The cycle of the Hopf normal form at p = 0.25, w = 1, from a poor guess
 * (radius 0.8 instead of 0.5, period 5 instead of 2 pi): Newton with the
 * line search still converges; radius sqrt(p) and period 2 pi / w to 1e-8
 * relative, nontrivial multiplier exp(-2 p T) (closed form). */
static void hopf_normal_form_should_converge_from_a_poor_guess(void **st) {
  (void)st;
  double w = 1.0;
  cylstab_ode ode = support_ode(2, support_hopf_nf_rhs, &w);
  cylstab_periodic_opts op = test_opts();
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  assert_int_equal(cylstab_shooter_create(&ode, &op, &s, &d), CYLSTAB_OK);
  cylstab_orbit o;
  memset(&o, 0, sizeof o);
  o.n = 2;
  o.m = op.segments;
  o.p = 0.25;
  o.period = 5.0;
  for (size_t i = 0; i < o.m; i++) {
    double ph = 2.0 * PI * (double)i / (double)o.m;
    o.x[2 * i] = 0.8 * cos(ph);
    o.x[2 * i + 1] = 0.8 * sin(ph);
  }
  int rc = cylstab_periodic_solve(s, &o, &d);
  if (rc != CYLSTAB_OK)
    fprintf(stderr, "%s\n", d.message);
  assert_int_equal(rc, CYLSTAB_OK);
  size_t k = 1 - o.trivial;
  fprintf(stderr,
          "hopf nf poor guess: %ld Newton its, radius err %.3g, "
          "period err %.3g, multiplier err %.3g\n",
          o.newton_iters, fabs(o.xmax[0] - 0.5), fabs(o.period - 2.0 * PI),
          fabs(o.mult_re[k] - exp(-2.0 * 0.25 * 2.0 * PI)));
  assert_true(fabs(o.xmax[0] - 0.5) / 0.5 < 1e-8);
  assert_true(fabs(o.period - 2.0 * PI) / (2.0 * PI) < 1e-8);
  assert_true(fabs(o.mult_re[k] - exp(-PI)) < 1e-8);
  assert_true(o.trivial_error < 1e-6);
  /* and the mean of x over the period is 0 (symmetry) */
  assert_true(fabs(o.xmean[0]) < 1e-8);
  /* at p = -0.5 there is no cycle: Newton must fail and say so */
  o.p = -0.5;
  o.period = 2.0 * PI;
  rc = cylstab_periodic_solve(s, &o, &d);
  assert_int_equal(rc, CYLSTAB_ERR_NOCONV);
  assert_non_null(strstr(d.message, "KINSOL"));
  cylstab_shooter_free(s);
}

/* A start from one point near the cycle and a rough period (what a settled
 * simulation gives: the state at its end and the time between maxima):
 * van der Pol at eps = 1 from (2, 0), 0.4 % inside the published
 * amplitude, with a period 2.5 % short. Newton must reach the published
 * period and amplitude to 1e-8 relative, as from the simulated start (same
 * solver, same tolerances). A period <= 0 or a non-finite point is bad
 * input. */
static void guess_point_should_reach_the_cycle_from_a_point(void **st) {
  (void)st;
  cylstab_ode ode = vdp_ode(1.0);
  cylstab_periodic_opts op = test_opts();
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  assert_int_equal(cylstab_shooter_create(&ode, &op, &s, &d), CYLSTAB_OK);
  double T = 6.6632868593231301, A = 2.0086198608748431;
  const double x0[2] = {2.0, 0.0};
  cylstab_orbit o;
  assert_int_equal(cylstab_periodic_guess_point(s, 1.0, x0, 0.975 * T, &o, &d),
                   CYLSTAB_OK);
  int rc = cylstab_periodic_solve(s, &o, &d);
  if (rc != CYLSTAB_OK)
    fprintf(stderr, "solve: %s\n", d.message);
  assert_int_equal(rc, CYLSTAB_OK);
  fprintf(stderr,
          "vdp from a point: period rel err %.3g, amplitude rel err "
          "%.3g, %ld Newton its\n",
          fabs(o.period - T) / T, fabs(o.xmax[0] - A) / A, o.newton_iters);
  assert_true(fabs(o.period - T) / T < 1e-8);
  assert_true(fabs(o.xmax[0] - A) / A < 1e-8);
  assert_int_equal(o.stable, 1);
  assert_int_equal(cylstab_periodic_guess_point(s, 1.0, x0, 0.0, &o, &d),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(d.message, "period"));
  const double bad[2] = {NAN, 0.0};
  assert_int_equal(cylstab_periodic_guess_point(s, 1.0, bad, T, &o, &d),
                   CYLSTAB_ERR_INPUT);
  cylstab_shooter_free(s);
}

static int small_x_domain(const double *y, double p, void *user) {
  (void)p;
  (void)user;
  return !(fabs(y[0]) < 1.5);
}

/* Error paths: a right-hand side that refuses p <= 0 (as the cylinder's
 * does at nu <= 0), a simulation that settles on an equilibrium, bad
 * sizes. */
static void errors_should_be_reported_not_hidden(void **st) {
  (void)st;
  cylstab_diag d;
  cylstab_ode ode = support_ode(2, support_refusing_rhs, NULL);
  ode.p = 1.0;
  cylstab_periodic_opts op = test_opts();
  cylstab_shooter *s = NULL;
  assert_int_equal(cylstab_shooter_create(&ode, &op, &s, &d), CYLSTAB_OK);
  const double y0[2] = {0.01, 0};
  cylstab_orbit o;
  memset(&o, 0, sizeof o);
  assert_true(cylstab_periodic_guess_sim(s, -1.0, y0, &o, &d) < 0);
  /* a guess at p = 0: every segment fails, Newton fails */
  o.n = 2;
  o.m = op.segments;
  o.p = 0.0;
  o.period = 6.0;
  assert_true(cylstab_periodic_solve(s, &o, &d) < 0);
  /* mismatched guess */
  o.m = op.segments + 1;
  o.p = 1.0;
  assert_int_equal(cylstab_periodic_solve(s, &o, &d), CYLSTAB_ERR_INPUT);
  cylstab_shooter_free(s);
  /* the Hopf normal form at p < 0 settles on the equilibrium */
  double w = 1.0;
  cylstab_ode h = support_ode(2, support_hopf_nf_rhs, &w);
  op.sim_transient = 2000.0;
  assert_int_equal(cylstab_shooter_create(&h, &op, &s, &d), CYLSTAB_OK);
  const double y1[2] = {0.5, 0.0};
  assert_int_equal(cylstab_periodic_guess_sim(s, -0.5, y1, &o, &d),
                   CYLSTAB_ERR_NOCONV);
  assert_non_null(strstr(d.message, "equilibrium"));
  cylstab_shooter_free(s);
  /* the van der Pol cycle (eps = 1, amplitude 2.009) through a domain
   * |x| < 1.5: the shooting segments leave it, and Newton says so */
  cylstab_ode v = vdp_ode(1.0);
  v.domain = small_x_domain;
  cylstab_periodic_opts ov = test_opts();
  assert_int_equal(cylstab_shooter_create(&v, &ov, &s, &d), CYLSTAB_OK);
  memset(&o, 0, sizeof o);
  o.n = 2;
  o.m = ov.segments;
  o.p = 1.0;
  o.period = 6.66;
  for (size_t k = 0; k < o.m; k++) {
    double ph = 2.0 * SUPPORT_PI * (double)k / (double)o.m;
    o.x[k * 2] = 2.0 * cos(ph);
    o.x[k * 2 + 1] = -2.0 * sin(ph);
  }
  assert_true(cylstab_periodic_solve(s, &o, &d) < 0);
  assert_non_null(strstr(d.message, "domain of the coordinates"));
  cylstab_shooter_free(s);
  /* sizes */
  op.segments = 0;
  assert_int_equal(cylstab_shooter_create(&h, &op, &s, &d), CYLSTAB_ERR_INPUT);
  assert_null(s);
  /* tolerances of the Newton matrices */
  op = test_opts();
  op.jac_rtol = 0.0;
  assert_int_equal(cylstab_shooter_create(&h, &op, &s, &d), CYLSTAB_ERR_INPUT);
  assert_null(s);
  assert_non_null(strstr(d.message, "jac_rtol"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(vdp_should_match_published_period_and_amplitude_eps1),
      cmocka_unit_test(vdp_should_match_published_period_eps5),
      cmocka_unit_test(profile_should_not_depend_on_where_it_is_gathered),
      cmocka_unit_test(variational_options_should_not_change_the_orbit),
      cmocka_unit_test(hopf_normal_form_should_converge_from_a_poor_guess),
      cmocka_unit_test(guess_point_should_reach_the_cycle_from_a_point),
      cmocka_unit_test(errors_should_be_reported_not_hidden),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
