/* The slow cases of core/test_curve.c, run by `make test-slow` (CI runs
 * it): the NS curve single-stepped through set / iterate / test with
 * Broyden's Jacobian, and the PD curve meeting an NS and a fold of cycles.
 * Core only (linked with the whole library as every slow test is). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../core/support_core.h"
#include "../core/support_curve.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The same curve with cycle_jac = BROYDEN and single-stepped through set /
 * iterate / test: the same points to the same tolerances. */
static void ns_curve_should_single_step_with_broyden(void **state) {
  (void)state;
  qpar u = {1.25, HUGE_VAL, 0};
  cylstab_ode ode;
  cylstab_cont_point ns = ns_start(&u, &ode);
  cylstab_curve_problem pb = problem(ode, 1.25);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(0.9, 1.6, 1.0, 2.0, &co);
  co.cycle_jac = CYLSTAB_CURVE_JAC_BROYDEN;
  cylstab_curve_run *r = NULL;
  cylstab_diag d;
  assert_int_equal(
      cylstab_curve_cycle_set(&pb, CYLSTAB_CURVE_NS, &ns, &co, &r, &d),
      CYLSTAB_OK);
  assert_int_equal(cylstab_curve_last(r)->label, CYLSTAB_CL_START);
  size_t steps = 0;
  while (cylstab_curve_test(r) == CYLSTAB_NOT_CONVERGED) {
    assert_int_equal(cylstab_curve_iterate(r, &d), CYLSTAB_OK);
    const cylstab_curve_point *l = cylstab_curve_last(r);
    assert_true(fabs(l->q - (1.5 - (l->p - 1.0) * (l->p - 1.0))) < 1e-7);
    assert_true(++steps < 1000);
  }
  cylstab_curve c;
  assert_int_equal(cylstab_curve_finish(r, &c, &d), CYLSTAB_OK);
  cylstab_curve_run_free(r);
  fprintf(stderr, "NS, Broyden: %zu points in %zu steps, %ld iterations\n", c.n,
          steps, c.newton_iters);
  const cylstab_curve_point *r4 = find_label(&c, CYLSTAB_CL_R4, 0);
  assert_non_null(r4);
  assert_true(fabs(r4->p - 4.0 / 3.0) < 1e-7);
  assert_non_null(find_label(&c, CYLSTAB_CL_FOLD, 0));
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

/* The same Moebius cycle with a decoupled oscillator (u, v), u' = c u -
 * 0.3 v, v' = 0.3 u + c v, c = q - 4/5 (multipliers e^{2 pi c} e^{+-0.6 pi
 * i}), and a decoupled real mode e' = (q - 1) e (multiplier e^{2 pi (q -
 * 1)}): on the PD curve p = 1 - q^2/2 the pair crosses the unit circle at
 * q = 4/5 (PDNS at (0.68, 0.8)) and the real multiplier crosses +1 at q = 1
 * (LPPD at (0.5, 1)). To 1e-7 (products of multipliers through zero,
 * linear in the arclength). */
static int pd_meet_rhs(double t, const double *y, double p, double *f,
                       void *user) {
  double q = ((const qpar *)user)->q, c = q - 0.8;
  pd_rhs(t, y, p, f, user);
  f[3] = c * y[3] - 0.3 * y[4];
  f[4] = 0.3 * y[3] + c * y[4];
  f[5] = (q - 1.0) * y[5];
  return 0;
}

static void pd_curve_should_meet_ns_and_a_fold_of_cycles(void **state) {
  (void)state;
  qpar u = {0.5, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(6, pd_meet_rhs, &u);
  const double y0[6] = {1.1, 0.0, 0.05, 0.01, 0.0, 0.01};
  cylstab_cont_point pd =
      branch_point(&ode, 0.8, y0, 0.8, 0.95, 1, CYLSTAB_PT_PD);
  cylstab_curve_problem pb = problem(ode, 0.5);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(0.0, 1.5, 0.4, 1.2, &co);
  co.direction = 1;
  cylstab_curve c;
  run_cycle(&pb, CYLSTAB_CURVE_PD, &pd, &co, &c);
  print_ends("PD meeting NS", &c);
  const cylstab_curve_point *pdns = find_label(&c, CYLSTAB_CL_PDNS, 0);
  const cylstab_curve_point *lppd = find_label(&c, CYLSTAB_CL_LPPD, 0);
  assert_non_null(pdns);
  assert_non_null(lppd);
  fprintf(stderr,
          "PDNS at p = %.12f, q = %.12f; LPPD at p = %.12f, q = %.12f\n",
          pdns->p, pdns->q, lppd->p, lppd->q);
  assert_true(fabs(pdns->q - 0.8) < 1e-7 && fabs(pdns->p - 0.68) < 1e-7);
  assert_true(fabs(lppd->q - 1.0) < 1e-7 && fabs(lppd->p - 0.5) < 1e-7);
  assert_int_equal(count_label(&c, CYLSTAB_CL_PDNS), 1);
  assert_int_equal(count_label(&c, CYLSTAB_CL_LPPD), 1);
  for (size_t i = 0; i < c.n; i++)
    assert_true(fabs(c.pts[i].p - (1.0 - 0.5 * c.pts[i].q * c.pts[i].q)) <
                1e-7);
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ns_curve_should_single_step_with_broyden),
      cmocka_unit_test(pd_curve_should_meet_ns_and_a_fold_of_cycles),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
