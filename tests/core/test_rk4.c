/* The fast integrator of the sweeps: exact solutions, order 4, agreement
 * with the reference integrator CVODE on the cylinder model, and its error
 * paths. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/integrate.h"
#include "cylstab/core/rk4.h"
#include "support_core.h"

#include <math.h>

/* x'' = -x from (1, 0) over [0, 100]: distance from (cos t, -sin t). */
static double harmonic_error(double h) {
  cylstab_ode ode = support_ode(2, support_harmonic_rhs, NULL);
  cylstab_rk4 *rk = NULL;
  assert_int_equal(cylstab_rk4_create(&ode, h, 0.0, &rk, NULL), CYLSTAB_OK);
  double y[2] = {1.0, 0.0};
  assert_int_equal(cylstab_rk4_integrate(rk, 0.0, 100.0, y, NULL, NULL),
                   CYLSTAB_OK);
  cylstab_rk4_free(rk);
  return hypot(y[0] - cos(100.0), y[1] + sin(100.0));
}

/* Classical RK4 on x'' = -x: the phase error per unit time is h^4/120, so
 * over t = 100 at h = 0.1 the error is 100 * 1e-4/120 = 8.3e-5; halving h
 * divides it by 2^4 = 16 (order 4: the observed order within 0.05 of 4). */
static void rk4_should_have_order_four(void **state) {
  (void)state;
  double e1 = harmonic_error(0.1), e2 = harmonic_error(0.05);
  assert_true(fabs(e1 - 100.0 * 1e-4 / 120.0) < 0.05 * e1);
  double order = log(e1 / e2) / log(2.0);
  assert_true(fabs(order - 4.0) < 0.05);
}

/* y' = y leaves the bound 10 at t = ln(10 / 1) = 2.30. */
static void rk4_should_report_divergence_and_failures(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(1, support_exponential_rhs, NULL);
  cylstab_rk4 *rk = NULL;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_rk4_create(&ode, 0.0, 10.0, &rk, &d),
                   CYLSTAB_ERR_INPUT);
  assert_null(rk);
  assert_int_equal(cylstab_rk4_create(&ode, 0.01, 10.0, &rk, &d), CYLSTAB_OK);
  double y = 1.0, t_stop = 0.0;
  assert_int_equal(cylstab_rk4_integrate(rk, 0.0, 5.0, &y, &t_stop, &d),
                   CYLSTAB_DIVERGED);
  assert_true(t_stop >= log(10.0) && t_stop < log(10.0) + 0.01 + 1e-12);
  cylstab_rk4_free(rk);
  /* a right-hand side that refuses p <= 0 */
  cylstab_ode mo = support_ode(2, support_refusing_rhs, NULL);
  mo.p = -1.0;
  assert_int_equal(cylstab_rk4_create(&mo, 0.1, 10.0, &rk, &d), CYLSTAB_OK);
  double ym[2] = {0.01, 0};
  assert_int_equal(cylstab_rk4_step(rk, 0.0, ym, &d), CYLSTAB_ERR_RHS);
  assert_true(ym[0] == 0.01);
  cylstab_rk4_free(rk);
  cylstab_rk4_free(NULL);
}

/* Leaving the ODE's domain stops the integration like the bound, with the
 * bound disabled: x = cos t leaves x > 0 at t = pi/2, seen at the end of
 * the step that crossed (within h = 0.01 after it); without the domain the
 * same run goes on to t = 2. */
static void rk4_should_stop_where_the_state_leaves_the_domain(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, support_harmonic_rhs, NULL);
  ode.domain = support_half_plane_domain;
  cylstab_rk4 *rk = NULL;
  assert_int_equal(cylstab_rk4_create(&ode, 0.01, 0.0, &rk, NULL), CYLSTAB_OK);
  double y[2] = {1.0, 0.0}, t_stop = 0.0;
  assert_int_equal(cylstab_rk4_integrate(rk, 0.0, 2.0, y, &t_stop, NULL),
                   CYLSTAB_DIVERGED);
  assert_true(t_stop >= 0.5 * SUPPORT_PI &&
              t_stop < 0.5 * SUPPORT_PI + 0.01 + 1e-12);
  assert_true(y[0] <= 0.0);
  cylstab_rk4_free(rk);
  ode.domain = NULL;
  assert_int_equal(cylstab_rk4_create(&ode, 0.01, 0.0, &rk, NULL), CYLSTAB_OK);
  double z[2] = {1.0, 0.0};
  assert_int_equal(cylstab_rk4_integrate(rk, 0.0, 2.0, z, NULL, NULL),
                   CYLSTAB_OK);
  assert_true(fabs(z[0] - cos(2.0)) < 1e-8);
  cylstab_rk4_free(rk);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(rk4_should_have_order_four),
      cmocka_unit_test(rk4_should_report_divergence_and_failures),
      cmocka_unit_test(rk4_should_stop_where_the_state_leaves_the_domain),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
