/* The equilibrium solver (KINSOL through newton.h): honest failure where
 * no root exists, and a right-hand side that refuses its input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/equilibria.h"
#include "support_core.h"

#include <math.h>
#include <string.h>

/* f(x, y) = (x^2 + y^2 + 1, x - y) has no real root. */
static int no_root_rhs(double t, const double *y, double p, double *f,
                       void *user) {
  (void)t;
  (void)p;
  (void)user;
  f[0] = y[0] * y[0] + y[1] * y[1] + 1.0;
  f[1] = y[0] - y[1];
  return 0;
}

static void solve_should_report_failure_when_there_is_no_root(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, no_root_rhs, NULL);
  cylstab_equilibria_opts o;
  cylstab_equilibria_opts_default(&o);
  cylstab_equilibria_solver *s = NULL;
  assert_int_equal(cylstab_equilibria_solver_create(2, &o, &s, NULL), 0);
  double x0s[3][2] = {{1.0, 0.5}, {-3.0, 2.0}, {0.1, 0.1}};
  for (int k = 0; k < 3; k++) {
    double x[2], r;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    int st = cylstab_equilibria_solve(s, &ode, x0s[k], x, &r, NULL, &d);
    assert_int_equal(st, CYLSTAB_ERR_NOCONV);
    assert_string_equal(d.where, "KINSol");
    assert_true(strlen(d.message) > 0);
    assert_true(r >= 1.0); /* f0 >= 1 everywhere: no wrong root returned */
  }
  cylstab_equilibria_solver_free(s);
}

/* A start in the right-hand side's failure region (p <= 0, as nu <= 0 for
 * the cylinder) is reported as a right-hand-side failure, not as a root. */
static void solve_should_reject_a_failing_rhs(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, support_refusing_rhs, NULL);
  ode.p = -1.0;
  cylstab_equilibria_opts o;
  cylstab_equilibria_opts_default(&o);
  cylstab_equilibria_solver *s = NULL;
  assert_int_equal(cylstab_equilibria_solver_create(2, &o, &s, NULL), 0);
  double x0[2] = {0}, x[2];
  assert_int_equal(cylstab_equilibria_solve(s, &ode, x0, x, NULL, NULL, NULL),
                   CYLSTAB_ERR_RHS);
  cylstab_equilibria_solver_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(solve_should_report_failure_when_there_is_no_root),
      cmocka_unit_test(solve_should_reject_a_failing_rhs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
