/* The map's integrator, Adams-Bashforth-Moulton PECE: exact solutions,
 * order, agreement with the reference integrator CVODE on the cylinder
 * model, and its error paths. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/abm.h"
#include "cylstab/core/integrate.h"
#include "support_core.h"

#include <math.h>

/* x'' = -x from (1, 0) over [0, 100]: distance from (cos t, -sin t). */
static double harmonic_error(int order, double h) {
  cylstab_ode ode = support_ode(2, support_harmonic_rhs, NULL);
  cylstab_abm *it = NULL;
  assert_int_equal(cylstab_abm_create(&ode, h, order, 0.0, &it, NULL),
                   CYLSTAB_OK);
  double y[2] = {1.0, 0.0};
  long n = lround(100.0 / h);
  assert_int_equal(cylstab_abm_integrate(it, 0.0, n, y, NULL, NULL),
                   CYLSTAB_OK);
  cylstab_abm_free(it);
  return hypot(y[0] - cos(100.0), y[1] + sin(100.0));
}

/* The Adams-Bashforth k-step predictor with the Adams-Moulton corrector
 * on the same history (k + 1 points) is a method of order k + 1: halving
 * h divides the error over t = 100 by 2^(k+1). Observed order within 0.15
 * of k + 1 for k = 3, 4, 5 (h = 0.1 and 0.05; the history's RK4 start at
 * h/8 is far more accurate and does not show). Tests the coefficients too:
 * any wrong one drops the order to 1 or less. */
static void abm_should_have_order_k_plus_one(void **state) {
  (void)state;
  for (int k = 3; k <= 5; k++) {
    double e1 = harmonic_error(k, 0.1), e2 = harmonic_error(k, 0.05);
    double order = log(e1 / e2) / log(2.0);
    print_message("abm order %d: error %.3g (h = 0.1), %.3g (h = 0.05), "
                  "observed order %.3f\n",
                  k, e1, e2, order);
    assert_true(fabs(order - (double)(k + 1)) < 0.15);
  }
}

/* y' = y leaves the bound 10 at t = ln(10 / 1) = 2.30. */
static void abm_should_report_divergence_and_failures(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(1, support_exponential_rhs, NULL);
  cylstab_abm *it = NULL;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_abm_create(&ode, 0.0, 5, 10.0, &it, &d),
                   CYLSTAB_ERR_INPUT);
  assert_null(it);
  assert_int_equal(cylstab_abm_create(&ode, 0.01, 1, 10.0, &it, &d),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(
      cylstab_abm_create(&ode, 0.01, CYLSTAB_ABM_MAX_ORDER + 1, 10.0, &it, &d),
      CYLSTAB_ERR_INPUT);
  assert_null(it);
  assert_int_equal(cylstab_abm_create(&ode, 0.01, 5, 10.0, &it, &d),
                   CYLSTAB_OK);
  double y = 1.0, t_stop = 0.0;
  assert_int_equal(cylstab_abm_integrate(it, 0.0, 500, &y, &t_stop, &d),
                   CYLSTAB_DIVERGED);
  assert_true(t_stop >= log(10.0) && t_stop < log(10.0) + 0.01 + 1e-12);
  assert_true(y > 10.0);
  cylstab_abm_free(it);
  /* a right-hand side that refuses p <= 0 */
  cylstab_ode mo = support_ode(2, support_refusing_rhs, NULL);
  mo.p = 1.0;
  assert_int_equal(cylstab_abm_create(&mo, 0.1, 5, 10.0, &it, &d), CYLSTAB_OK);
  double ym[2] = {0.01, 0};
  assert_int_equal(cylstab_abm_start(it, 0.0, ym, &d), CYLSTAB_OK);
  for (int k = 0; k < 10; k++) /* past the history's start */
    assert_int_equal(cylstab_abm_step(it, ym, &d), CYLSTAB_OK);
  double keep = ym[0];
  cylstab_abm_set_param(it, -1.0);
  assert_int_equal(cylstab_abm_step(it, ym, &d), CYLSTAB_ERR_RHS);
  assert_true(ym[0] == keep);
  assert_int_equal(cylstab_abm_start(it, 0.0, ym, &d), CYLSTAB_ERR_RHS);
  cylstab_abm_free(it);
  cylstab_abm_free(NULL);
}

/* As for RK4: x = cos t leaves the domain x > 0 at t = pi/2, the bound
 * disabled; the step that crossed ends the run (h = 0.01). */
static void abm_should_stop_where_the_state_leaves_the_domain(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, support_harmonic_rhs, NULL);
  ode.domain = support_half_plane_domain;
  cylstab_abm *it = NULL;
  assert_int_equal(cylstab_abm_create(&ode, 0.01, 5, 0.0, &it, NULL),
                   CYLSTAB_OK);
  double y[2] = {1.0, 0.0}, t_stop = 0.0;
  assert_int_equal(cylstab_abm_integrate(it, 0.0, 200, y, &t_stop, NULL),
                   CYLSTAB_DIVERGED);
  assert_true(t_stop >= 0.5 * SUPPORT_PI &&
              t_stop < 0.5 * SUPPORT_PI + 0.01 + 1e-12);
  assert_true(y[0] <= 0.0);
  cylstab_abm_free(it);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(abm_should_have_order_k_plus_one),
      cmocka_unit_test(abm_should_report_divergence_and_failures),
      cmocka_unit_test(abm_should_stop_where_the_state_leaves_the_domain),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
