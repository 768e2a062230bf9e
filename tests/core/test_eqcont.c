/* Branches of equilibria (eqcont.h) on systems with closed-form answers:
 * the fold x' = r - x^2 (LP at r = 0), the pitchfork x' = r x - x^3 (BP at
 * r = 0, the other branch x^2 = r), the Hopf normal form
 * x' = a x - y - x (x^2 + y^2), y' = x + a y - y (x^2 + y^2) (H at a = 0,
 * omega 1, l1 = 2 s / w = -2 in hopf.h's normalization).
 *
 * Tolerances. Location stops when the bracket in arclength is below
 * locate_tol = 1e-8 and |dp/ds| <= 1, so a BP or H (test function ~linear
 * in s) is within 1e-8 in p; at a fold p is quadratic in s, so r_LP is
 * within (1e-8)^2 of 0 plus the corrector's residual (newton_tol 1e-12):
 * asked to 1e-10, and x_LP to 1e-7 (|x| <= the bracket, dx/ds ~ 1). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/eqcont.h"
#include "support_core.h"

#include <math.h>
#include <string.h>

static int fold_rhs(double t, const double *y, double r, double *f,
                    void *user) {
  (void)t;
  (void)user;
  f[0] = r - y[0] * y[0];
  return 0;
}

static int pitch_rhs(double t, const double *y, double r, double *f,
                     void *user) {
  (void)t;
  (void)user;
  f[0] = r * y[0] - y[0] * y[0] * y[0];
  return 0;
}

static int hopf_rhs(double t, const double *y, double a, double *f,
                    void *user) {
  (void)t;
  (void)user;
  double r2 = y[0] * y[0] + y[1] * y[1];
  f[0] = a * y[0] - y[1] - y[0] * r2;
  f[1] = y[0] + a * y[1] - y[1] * r2;
  return 0;
}

/* The special points of type `type` of b (their indices into idx). */
static size_t find_type(const cylstab_eqbranch *b, int type, size_t *idx,
                        size_t max) {
  size_t k = 0;
  for (size_t i = 0; i < b->n; i++)
    if (b->pts[i].type == type && k < max)
      idx[k++] = i;
  return k;
}

/* Every point of the branch an equilibrium to the corrector's tolerance,
 * and the parameter within the range. */
static void assert_on_branch(const cylstab_eqbranch *b, double lo, double hi) {
  for (size_t i = 0; i < b->n; i++) {
    assert_true(b->pts[i].residual <= 1e-10);
    assert_true(b->pts[i].p >= lo - 1e-12 && b->pts[i].p <= hi + 1e-12);
  }
}

static void fold_should_be_located_at_zero(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(1, fold_rhs, NULL);
  cylstab_eqcont_opts o;
  cylstab_eqcont_opts_default(-1.0, 2.0, &o);
  double x0 = 1.1; /* refined to sqrt(1) = 1 at r = 1 */
  cylstab_eqbranch b;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_eqcont(&ode, 1.0, &x0, &o, &b, &d), CYLSTAB_OK);
  size_t lp[4];
  assert_int_equal(find_type(&b, CYLSTAB_EQ_LP, lp, 4), 1);
  const cylstab_eq_point *pt = &b.pts[lp[0]];
  assert_string_equal(pt->label, "LP1");
  assert_true(pt->located);
  assert_true(fabs(pt->p) < 1e-10);
  assert_true(fabs(cylstab_eqbranch_state(&b, lp[0])[0]) < 1e-7);
  /* both ends at the range end r = 2, x = +-sqrt 2; no BP, no H */
  size_t ep[4];
  assert_int_equal(find_type(&b, CYLSTAB_EQ_EP, ep, 4), 2);
  for (int k = 0; k < 2; k++) {
    assert_true(fabs(b.pts[ep[k]].p - 2.0) < 1e-12);
    assert_true(fabs(fabs(cylstab_eqbranch_state(&b, ep[k])[0]) - sqrt(2.0)) <
                1e-10);
    assert_int_equal(b.end_status[k], CYLSTAB_OK);
  }
  assert_int_equal(find_type(&b, CYLSTAB_EQ_BP, lp, 4), 0);
  assert_int_equal(find_type(&b, CYLSTAB_EQ_H, lp, 4), 0);
  /* x > 0 stable (f_x = -2x), x < 0 unstable */
  for (size_t i = 0; i < b.n; i++) {
    double x = cylstab_eqbranch_state(&b, i)[0];
    if (fabs(x) > 1e-3)
      assert_int_equal(b.pts[i].n_unstable, x < 0 ? 1 : 0);
  }
  assert_on_branch(&b, -1.0, 2.0);
  cylstab_eqbranch_free(&b);
}

static void pitchfork_should_be_a_branch_point_with_its_branch(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(1, pitch_rhs, NULL);
  cylstab_eqcont_opts o;
  cylstab_eqcont_opts_default(-1.0, 1.0, &o);
  double x0 = 0.0;
  cylstab_eqbranch b;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_eqcont(&ode, -0.5, &x0, &o, &b, &d), CYLSTAB_OK);
  size_t bp[4];
  assert_int_equal(find_type(&b, CYLSTAB_EQ_BP, bp, 4), 1);
  assert_string_equal(b.pts[bp[0]].label, "BP1");
  assert_true(b.pts[bp[0]].located);
  assert_true(fabs(b.pts[bp[0]].p) < 1e-8);
  assert_int_equal(find_type(&b, CYLSTAB_EQ_LP, bp + 1, 3), 0);
  /* the trivial branch is stable below r = 0, unstable above */
  for (size_t i = 0; i < b.n; i++)
    if (fabs(b.pts[i].p) > 1e-3)
      assert_int_equal(b.pts[i].n_unstable, b.pts[i].p > 0 ? 1 : 0);
  assert_on_branch(&b, -1.0, 1.0);

  /* the other branch x^2 = r, stable, from the BP to r = 1 both ways */
  cylstab_eqbranch s;
  assert_int_equal(cylstab_eqcont_switch(&ode, &b, bp[0], &o, &s, &d),
                   CYLSTAB_OK);
  assert_true(s.n > 10);
  size_t ep[4];
  assert_int_equal(find_type(&s, CYLSTAB_EQ_EP, ep, 4), 2);
  double xs[2];
  for (int k = 0; k < 2; k++) {
    assert_true(fabs(s.pts[ep[k]].p - 1.0) < 1e-12);
    xs[k] = cylstab_eqbranch_state(&s, ep[k])[0];
    assert_true(fabs(fabs(xs[k]) - 1.0) < 1e-10);
  }
  assert_true(xs[0] * xs[1] < 0.0); /* x = -1 and x = +1 */
  for (size_t i = 0; i < s.n; i++) {
    double x = cylstab_eqbranch_state(&s, i)[0];
    /* the residual |x (r - x^2)| <= newton_tol = 1e-12 bounds r - x^2 by
     * 1e-12 / |x|; at the BP itself (x ~ 0) by the location, 1e-8 */
    if (fabs(x) > 1e-2)
      assert_true(fabs(x * x - s.pts[i].p) < 1e-10);
    else
      assert_true(fabs(x * x - s.pts[i].p) < 1e-8);
    if (fabs(x) > 1e-3)
      assert_int_equal(s.pts[i].n_unstable, 0);
    assert_true(s.pts[i].type != CYLSTAB_EQ_LP &&
                s.pts[i].type != CYLSTAB_EQ_BP);
  }
  /* a point that is not a BP is refused */
  cylstab_eqbranch s2;
  assert_int_equal(cylstab_eqcont_switch(&ode, &b, 0, &o, &s2, &d),
                   CYLSTAB_ERR_INPUT);
  cylstab_eqbranch_free(&s2);
  cylstab_eqbranch_free(&s);
  cylstab_eqbranch_free(&b);
}

static void hopf_should_have_omega_one_and_negative_l1(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(2, hopf_rhs, NULL);
  cylstab_eqcont_opts o;
  cylstab_eqcont_opts_default(-1.0, 1.0, &o);
  o.direction = 1;
  double x0[2] = {1e-3, -2e-3};
  cylstab_eqbranch b;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_eqcont(&ode, -0.3, x0, &o, &b, &d), CYLSTAB_OK);
  size_t h[4];
  assert_int_equal(find_type(&b, CYLSTAB_EQ_H, h, 4), 1);
  const cylstab_eq_point *pt = &b.pts[h[0]];
  assert_string_equal(pt->label, "H1");
  assert_true(pt->located);
  assert_true(fabs(pt->p) < 1e-8);
  /* omega: Im lambda = 1 exactly on the branch */
  assert_true(fabs(pt->omega - 1.0) < 1e-9);
  /* l1 = 2 s / w = -2 (hopf.h); its 1e-4 relative bound (the cubic's
   * third differences exact up to rounding) */
  assert_true(fabs(pt->l1 + 2.0) < 2e-4);
  assert_int_equal(find_type(&b, CYLSTAB_EQ_LP, h, 4), 0);
  assert_int_equal(find_type(&b, CYLSTAB_EQ_BP, h, 4), 0);
  for (size_t i = 0; i < b.n; i++)
    if (fabs(b.pts[i].p) > 1e-3)
      assert_int_equal(b.pts[i].n_unstable, b.pts[i].p > 0 ? 2 : 0);
  /* only the up direction was run: the start is the first point */
  assert_int_equal(b.pts[0].type, CYLSTAB_EQ_START);
  assert_int_equal(b.pts[b.n - 1].type, CYLSTAB_EQ_EP);
  assert_true(fabs(b.pts[b.n - 1].p - 1.0) < 1e-12);
  cylstab_eqbranch_free(&b);
}

static void bad_input_should_be_refused(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(1, fold_rhs, NULL);
  cylstab_eqcont_opts o;
  cylstab_eqcont_opts_default(-1.0, 2.0, &o);
  double x0 = 1.0;
  cylstab_eqbranch b;
  cylstab_diag d;
  /* the start outside the range */
  assert_int_equal(cylstab_eqcont(&ode, 3.0, &x0, &o, &b, &d),
                   CYLSTAB_ERR_INPUT);
  cylstab_eqbranch_free(&b);
  /* no equilibrium at r = -0.5 (x^2 = -0.5) */
  assert_int_equal(cylstab_eqcont(&ode, -0.5, &x0, &o, &b, &d) < 0, 1);
  assert_non_null(strstr(d.message, "no equilibrium"));
  cylstab_eqbranch_free(&b);
  /* steps out of order */
  o.ds_min = 1.0;
  assert_int_equal(cylstab_eqcont(&ode, 1.0, &x0, &o, &b, &d),
                   CYLSTAB_ERR_INPUT);
  cylstab_eqbranch_free(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(fold_should_be_located_at_zero),
      cmocka_unit_test(pitchfork_should_be_a_branch_point_with_its_branch),
      cmocka_unit_test(hopf_should_have_omega_one_and_negative_l1),
      cmocka_unit_test(bad_input_should_be_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
