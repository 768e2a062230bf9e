/* The cylinder's equilibria: KINSOL's convergence to the trivial
 * equilibrium, and the search against an independent bracketing of its
 * scalar equilibrium condition (the generic solver's failure paths are in
 * core/test_equilibria.c). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/cylinder/equilibria.h"
#include "cylstab/cylinder/model.h"
#include "support.h"

#include <math.h>
#include <string.h>

static void model_at(cylstab_model *m, const char *set) {
  cylstab_params p;
  cylstab_params_default(&p);
  if (set != NULL)
    assert_int_equal(cylstab_params_assign(&p, set, NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_model_init(&p, m, NULL), CYLSTAB_OK);
}

/* KINSOL's Newton iteration converges quadratically, so from a start 1e-2
 * away it reaches the asked residual 1e-12; the Jacobian's condition number
 * is O(10) here, so the root itself is within ~1e-12 (the bound). */
static void
solve_should_find_the_trivial_equilibrium_from_a_perturbed_start(void **state) {
  (void)state;
  cylstab_model m;
  model_at(&m, NULL);
  double nus[3] = {0.5, 2.0, 3.7};
  for (int k = 0; k < 3; k++) {
    cylstab_ode ode;
    cylstab_model_ode(&m, nus[k], &ode);
    double xt[6], x0[6], x[6], r;
    cylstab_model_trivial_state(&m, nus[k], xt);
    for (int i = 0; i < 6; i++)
      x0[i] = xt[i] + 0.01 * (i % 2 ? -1.0 : 1.0) * (1.0 + 0.1 * i);
    cylstab_equilibria_opts o;
    cylstab_equilibria_opts_default(&o);
    cylstab_equilibria_solver *s = NULL;
    assert_int_equal(cylstab_equilibria_solver_create(6, &o, &s, NULL), 0);
    cylstab_diag d;
    cylstab_diag_clear(&d);
    long it;
    assert_int_equal(cylstab_equilibria_solve(s, &ode, x0, x, &r, &it, &d),
                     CYLSTAB_OK);
    assert_true(r <= 1e-12);
    for (int i = 0; i < 6; i++)
      assert_true(fabs(x[i] - xt[i]) <= 1e-12);
    cylstab_equilibria_solver_free(s);
  }
}

/* With all rates zero the equilibria of system (10) satisfy
 *   gamma = -R nu^2 cza(beta)/(1 - R czs k),
 *   g(beta) = nu^2 my(beta) + mys k gamma(beta) = 0,
 * a scalar equation: bracket its sign changes on a fine grid (independent
 * of KINSOL) and compare with the search. */
static size_t bracket_roots(const cylstab_model *m, double nu, double lo,
                            double hi, double *roots, size_t max) {
  size_t nr = 0, N = 24000;
  double prev = NAN, bprev = lo;
  for (size_t i = 0; i <= N; i++) {
    double b = lo + (hi - lo) * (double)i / (double)N, c[3];
    cylstab_aero_coeffs(&m->aero, b, c);
    double ga = -m->R * nu * nu * c[1] / (1.0 - m->R * m->czs * m->k);
    double g = nu * nu * c[2] + m->mys * m->k * ga;
    if (g == 0.0 && nr < max)
      roots[nr++] = b;
    else if (i > 0 && prev != 0.0 && (g > 0.0) != (prev > 0.0) && nr < max)
      roots[nr++] = 0.5 * (b + bprev);
    prev = g;
    bprev = b;
  }
  return nr;
}

static void find_should_match_the_bracketed_roots(void **state) {
  (void)state;
  /* mys = 200: docs/model.md says other equilibria may exist where my and cza
   * have other zeros; a strong stabilizer moment creates a pair at
   * |beta| ~ 0.38; the defaults have only the trivial one. */
  const char *sets[3] = {NULL, "mys=200", "mys=400"};
  for (int k = 0; k < 3; k++) {
    cylstab_model m;
    model_at(&m, sets[k]);
    double nu = 1.7, roots[16];
    size_t nb = bracket_roots(&m, nu, -1.2, 1.2, roots, 16);
    cylstab_equilibria_opts o;
    cylstab_equilibria_opts_default(&o);
    cylstab_equilibrium eq[16];
    size_t nf = 0, nfail = 0;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    assert_int_equal(cylstab_equilibria_model_find(&m, nu, -1.2, 1.2, 97, &o,
                                                   eq, 16, &nf, &nfail, &d),
                     CYLSTAB_OK);
    assert_int_equal(nf, nb);
    assert_true(nf >= 1);
    for (size_t i = 0; i < nf; i++) {
      /* grid spacing 1e-4: the bracket midpoint is within 5e-5 */
      assert_true(fabs(eq[i].x[CYLSTAB_BETA] - roots[i]) < 1e-4);
      assert_true(eq[i].residual <= 1e-12);
    }
    if (k == 0)
      assert_true(eq[0].trivial);
  }
}

/* At equilibrium the yaw row reads R1 nu^2 (my(beta) + mys k gamma/nu^2)
 * = 0 and the roll row gamma (1 - R czs k) = -R nu^2 cza(beta): the
 * sideslips are the zeros of a function of beta alone, the same at every
 * nu, and gamma = -nu^2 my(beta)/(mys k). So the search must find the same
 * set as nu -> 0 (down to CYLSTAB_NU_MIN), where the yaw row is 1e-8 of its
 * size at nu ~ 1 and an absolute residual test let 35 of 97 starts through
 * as distinct roots at nu = 1e-4. Tolerances: the bracket's half spacing
 * 5e-5 for beta against the grid; 1e-9 for beta between speeds (each a
 * Newton root to a scaled residual 1e-12 with an O(1) slope of the scaled
 * yaw row, ~1e-11); gamma within 1e-11 of the closed form (the roll row's
 * residual 1e-12 with its O(1) restoring coefficient). */
static void find_should_give_the_same_set_as_nu_tends_to_zero(void **state) {
  (void)state;
  const char *sets[2] = {NULL, "mys=200"};
  const double nus[3] = {CYLSTAB_NU_MIN, 1e-3, 1.7};
  for (int k = 0; k < 2; k++) {
    cylstab_model m;
    model_at(&m, sets[k]);
    double roots[16];
    size_t nb = bracket_roots(&m, 1.0, -1.2, 1.2, roots, 16);
    assert_true(nb == (k == 0 ? 1u : 3u));
    cylstab_equilibria_opts o;
    cylstab_equilibria_opts_default(&o);
    double beta_ref[16];
    for (int j = 0; j < 3; j++) {
      double nu = nus[j];
      cylstab_equilibrium eq[128];
      size_t nf = 0, nfail = 0;
      assert_int_equal(cylstab_equilibria_model_find(&m, nu, -1.2, 1.2, 97, &o,
                                                     eq, 128, &nf, &nfail,
                                                     NULL),
                       CYLSTAB_OK);
      assert_int_equal(nf, nb);
      for (size_t i = 0; i < nf; i++) {
        double b = eq[i].x[CYLSTAB_BETA], c[3];
        assert_true(fabs(b - roots[i]) < 5e-5 + 1e-12);
        if (j == 0)
          beta_ref[i] = b;
        else
          assert_true(fabs(b - beta_ref[i]) <= 1e-9);
        cylstab_aero_coeffs(&m.aero, b, c);
        double gamma = -nu * nu * c[2] / (m.mys * m.k);
        assert_true(fabs(eq[i].x[CYLSTAB_GAMMA] - gamma) <= 1e-11);
        assert_true(eq[i].residual <= 1e-12);
      }
    }
  }
}

static void find_should_reject_bad_input(void **state) {
  (void)state;
  cylstab_model m;
  model_at(&m, NULL);
  cylstab_equilibria_opts o;
  cylstab_equilibria_opts_default(&o);
  cylstab_equilibrium eq[4];
  size_t nf;
  assert_int_equal(cylstab_equilibria_model_find(&m, 0.0, -1, 1, 10, &o, eq, 4,
                                                 &nf, NULL, NULL),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_equilibria_model_find(&m, 1.0, 1, -1, 10, &o, eq, 4,
                                                 &nf, NULL, NULL),
                   CYLSTAB_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(
          solve_should_find_the_trivial_equilibrium_from_a_perturbed_start),
      cmocka_unit_test(find_should_match_the_bracketed_roots),
      cmocka_unit_test(find_should_give_the_same_set_as_nu_tends_to_zero),
      cmocka_unit_test(find_should_reject_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
