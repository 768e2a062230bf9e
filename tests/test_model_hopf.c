/* Hopf points of the cylinder's trivial equilibrium through the generic
 * code: agreement with the Hurwitz determinant at every refined point, and
 * the first Lyapunov coefficient in the model's van der Pol limit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/hopf.h"
#include "cylstab/cylinder/equilibria.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/stability.h"
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/* ---- the cylinder ------------------------------------------------------ */

/* Every refined Hopf point of the model is also a sign change of the
 * Hurwitz determinant Delta_5 (computed from the characteristic polynomial,
 * not from the eigenvalues), and the critical pair is on the axis there. */
static void model_scan_should_agree_with_hurwitz(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  cylstab_ode ode;
  cylstab_model_ode(&m, 0.2, &ode);
  cylstab_hopf_opts o;
  cylstab_hopf_opts_default(&o);
  double x0[6];
  cylstab_model_trivial_state(&m, 0.2, x0);
  cylstab_hopf_point hp[16];
  size_t nf = 0;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_hopf_scan(&ode, 0.2, 4.0, 381,
                                     cylstab_equilibria_model_trivial, &m, x0,
                                     &o, hp, 16, &nf, &d),
                   CYLSTAB_OK);
  assert_true(nf >= 1);
  for (size_t i = 0; i < nf; i++) {
    assert_int_equal(hp[i].hurwitz_sign_change, 1);
    assert_true(hp[i].p_bracket <= 1e-10);
    assert_true(fabs(hp[i].re_lambda) < 1e-9);
    assert_true(isfinite(hp[i].l1));
  }
}

/* The van der Pol limit of docs/model.md section 6 (aero = linear, R = 0,
 * mys = czs = 0): the sideslip obeys
 *   beta'' - R1 nu mu (L/l) (1 - delta beta^2) beta' + w^2 beta = 0,
 * w = nu sqrt(R1 |my_b|), an invariant plane of the 6-D system. With mu ->
 * 0 at fixed K = R1 nu (L/l) mu delta the yaw pair sits on the axis (Re =
 * R1 nu mu (L/l)/2 = 1e-10 here) and the nonlinearity is x'' + w^2 x
 * + K x^2 x' = 0, whose l1 by the formula of cylstab/core/hopf.h is
 *   l1 = -K / (2 w (1 + w^2))
 * (q = (1, i w)/sqrt(1 + w^2), p = i sqrt(1 + w^2)/(2 w) (-i w, 1)^*, only
 * C contributes; the other pairs at +-i do not enter). This checks the
 * difference forms on the model itself, to 1e-4 relative. */
static void analyse_should_give_the_van_der_pol_l1_on_the_model(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  const char *sets[] = {"aero=linear", "R=0",     "mys=0",
                        "czs=0",       "mu=1e-9", "delta=88e9"};
  for (size_t i = 0; i < 6; i++)
    assert_int_equal(cylstab_params_assign(&p, sets[i], NULL), CYLSTAB_OK);
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
  double nu = 2.0;
  double w = nu * sqrt(m.R1 * fabs(p.my_b));
  double K = m.R1 * nu * m.L_over_l * p.mu * p.delta;
  cylstab_ode ode;
  cylstab_model_ode(&m, nu, &ode);
  double x[6];
  cylstab_model_trivial_state(&m, nu, x);
  cylstab_hopf_opts o;
  cylstab_hopf_opts_default(&o);
  cylstab_hopf_point hp;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_hopf_analyse(&ode, x, w, &o, &hp, &d), CYLSTAB_OK);
  assert_true(fabs(hp.omega - w) < 1e-9);
  assert_int_equal(cylstab_stability_mode(hp.q_re, hp.q_im, NULL),
                   CYLSTAB_MODE_YAW);
  assert_true(rel(hp.l1, -K / (2.0 * w * (1.0 + w * w))) < 1e-4);
  assert_true(hp.supercritical);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(model_scan_should_agree_with_hurwitz),
      cmocka_unit_test(analyse_should_give_the_van_der_pol_l1_on_the_model),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
