/* The linear algebra of linear stability: dgeev eigenvalues, the
 * characteristic polynomial from the Hessenberg form, Routh counts against
 * constructed roots and against the eigenvalues, the special cases of the
 * Routh array, Hurwitz determinants in closed form. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/linalg.h"

#include <complex.h>
#include <math.h>
#include <string.h>

/* Fixed-seed generator (SplitMix64), so the test is reproducible. */
static uint64_t rng_state = 0x2545F4914F6CDD1DULL;
static double urand(void) {
  uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (double)(z >> 11) / 9007199254740992.0;
}
static double urange(double a, double b) { return a + (b - a) * urand(); }

/* Multiply the monic polynomial c (degree deg, c[0] = 1) by (s^2 + b s + d)
 * or (s + b). */
static size_t mul_lin(double *c, size_t deg, double b) {
  c[deg + 1] = 0.0;
  for (size_t k = deg + 1; k >= 1; k--)
    c[k] += b * c[k - 1];
  return deg + 1;
}
static size_t mul_quad(double *c, size_t deg, double b, double d) {
  c[deg + 1] = c[deg + 2] = 0.0;
  for (size_t k = deg + 2; k >= 1; k--) {
    c[k] += b * c[k - 1];
    if (k >= 2)
      c[k] += d * c[k - 2];
  }
  return deg + 2;
}

/* Companion matrix (column major) of the monic c. */
static void companion(const double *c, size_t n, double *A) {
  memset(A, 0, n * n * sizeof *A);
  for (size_t j = 0; j < n; j++)
    A[0 + j * n] = -c[j + 1];
  for (size_t i = 1; i < n; i++)
    A[i + (i - 1) * n] = 1.0;
}

/* Roots are drawn with |Re| >= 0.05 and moduli in [0.05, 3], so no root
 * is within rounding of the axis: the Routh count has one right answer,
 * the number of roots drawn with Re > 0; dgeev's count must agree. */
static void
routh_should_count_right_half_plane_roots_of_random_polys(void **state) {
  (void)state;
  cylstab_eigen_work *w[7] = {NULL};
  for (size_t n = 2; n <= 6; n++)
    assert_int_equal(cylstab_eigen_work_create(n, &w[n], NULL), 0);
  for (int trial = 0; trial < 400; trial++) {
    size_t n = 2 + (size_t)(urand() * 5.0);
    if (n > 6)
      n = 6;
    double c[8] = {1.0};
    size_t deg = 0;
    int unstable = 0;
    while (deg < n) {
      double re = urange(0.05, 3.0) * (urand() < 0.5 ? -1.0 : 1.0);
      if (n - deg >= 2 && urand() < 0.6) {
        double im = urange(0.05, 3.0);
        deg = mul_quad(c, deg, -2.0 * re, re * re + im * im);
        unstable += re > 0.0 ? 2 : 0;
      } else {
        deg = mul_lin(c, deg, -re);
        unstable += re > 0.0;
      }
    }
    cylstab_routh r;
    assert_int_equal(cylstab_routh_compute(c, n, 1e-10, &r, NULL), 0);
    assert_int_equal(r.sign_changes, unstable);
    assert_int_equal(r.n_axis, 0);
    assert_int_equal(r.hurwitz_stable, unstable == 0);
    double A[36], wr[6], wi[6];
    companion(c, n, A);
    assert_int_equal(cylstab_eigen(w[n], A, wr, wi, NULL, NULL, NULL), 0);
    int ne = 0;
    for (size_t i = 0; i < n; i++)
      ne += wr[i] > 0.0;
    assert_int_equal(ne, unstable);
  }
  for (size_t n = 2; n <= 6; n++)
    cylstab_eigen_work_free(w[n]);
}

/* The characteristic polynomial from the Hessenberg recurrence equals
 * prod (s - lambda_i) from dgeev's eigenvalues on random dense matrices:
 * both are backward stable, so the coefficients agree to a few hundred ulps
 * of their scale (entries O(1), n = 6: coefficients O(10^2)). */
static void charpoly_should_match_the_eigenvalues(void **state) {
  (void)state;
  cylstab_eigen_work *w = NULL;
  assert_int_equal(cylstab_eigen_work_create(6, &w, NULL), 0);
  for (int trial = 0; trial < 100; trial++) {
    double A[36], c[7], wr[6], wi[6];
    for (int i = 0; i < 36; i++)
      A[i] = urange(-1.0, 1.0);
    assert_int_equal(cylstab_charpoly(A, 6, c, NULL), 0);
    assert_int_equal(cylstab_eigen(w, A, wr, wi, NULL, NULL, NULL), 0);
    double complex e[7] = {1.0};
    for (int i = 0; i < 6; i++) {
      double complex l = wr[i] + I * wi[i];
      for (int k = i + 1; k >= 1; k--)
        e[k] -= l * e[k - 1];
    }
    double scale = 0.0;
    for (int k = 0; k <= 6; k++)
      scale = fmax(scale, fabs(c[k]));
    for (int k = 0; k <= 6; k++)
      assert_true(fabs(c[k] - creal(e[k])) <= 1e-12 * scale);
    /* Routh on this polynomial counts dgeev's unstable roots. */
    cylstab_routh r;
    assert_int_equal(cylstab_routh_compute(c, 6, 1e-10, &r, NULL), 0);
    int ne = 0;
    double minre = INFINITY;
    for (int i = 0; i < 6; i++) {
      ne += wr[i] > 0.0;
      minre = fmin(minre, fabs(wr[i]));
    }
    if (minre > 1e-6)
      assert_int_equal(r.sign_changes, ne);
  }
  cylstab_eigen_work_free(w);
}

/* Textbook special cases. */
static void routh_should_handle_a_zero_first_entry(void **state) {
  (void)state;
  /* s^4 + s^3 + 2 s^2 + 2 s + 3: the s^2 row starts with 0 (epsilon rule);
   * two roots in the right half-plane. */
  double c1[5] = {1, 1, 2, 2, 3};
  cylstab_routh r;
  assert_int_equal(cylstab_routh_compute(c1, 4, 1e-10, &r, NULL), 0);
  assert_int_equal(r.sign_changes, 2);
  assert_true(r.eps_rows >= 1);
  assert_int_equal(r.zero_rows, 0);
  /* s^5 + 2 s^4 + 2 s^3 + 4 s^2 + 11 s + 10: zero first entry in the s^3
   * row; two right-half-plane roots. */
  double c2[6] = {1, 2, 2, 4, 11, 10};
  assert_int_equal(cylstab_routh_compute(c2, 5, 1e-10, &r, NULL), 0);
  assert_int_equal(r.sign_changes, 2);
  assert_true(r.eps_rows >= 1);
}

static void routh_should_handle_a_zero_row(void **state) {
  (void)state;
  cylstab_routh r;
  /* (s^2 + 1)(s^2 + s + 1) = s^4 + s^3 + 2 s^2 + s + 1: zero row, roots +-i
   * on the axis, none in the right half-plane. */
  double c1[5] = {1, 1, 2, 1, 1};
  assert_int_equal(cylstab_routh_compute(c1, 4, 1e-10, &r, NULL), 0);
  assert_int_equal(r.zero_rows, 1);
  assert_int_equal(r.sign_changes, 0);
  assert_int_equal(r.n_axis, 2);
  assert_int_equal(r.hurwitz_stable, 0); /* Delta_3 = 0 on the axis */
  /* (s + 2)(s - 1)(s + 1) = s^3 + 2 s^2 - s - 2: zero row, auxiliary
   * polynomial 2 s^2 - 2 with roots +-1: one root in the right half-plane,
   * none on the axis. */
  double c2[4] = {1, 2, -1, -2};
  assert_int_equal(cylstab_routh_compute(c2, 3, 1e-10, &r, NULL), 0);
  assert_int_equal(r.zero_rows, 1);
  assert_int_equal(r.sign_changes, 1);
  assert_int_equal(r.n_axis, 0);
  /* (s^2 + 1)(s^2 + 4)(s + 1)(s + 2): six roots, four on the axis. */
  double c3[7] = {1.0};
  size_t deg = mul_quad(c3, 0, 0.0, 1.0);
  deg = mul_quad(c3, deg, 0.0, 4.0);
  deg = mul_lin(c3, deg, 1.0);
  deg = mul_lin(c3, deg, 2.0);
  assert_int_equal(cylstab_routh_compute(c3, deg, 1e-10, &r, NULL), 0);
  assert_int_equal(r.sign_changes, 0);
  assert_int_equal(r.n_axis, 4);
  /* (s^2 - 2 s + 5)(s^2 + 2 s + 5)(s + 3) = (s^4 + 6 s^2 + 25)(s + 3):
   * auxiliary polynomial with roots +-1 +-2i: two right-half-plane roots. */
  double c4[6] = {1.0};
  deg = mul_quad(c4, 0, -2.0, 5.0);
  deg = mul_quad(c4, deg, 2.0, 5.0);
  deg = mul_lin(c4, deg, 3.0);
  assert_int_equal(cylstab_routh_compute(c4, deg, 1e-10, &r, NULL), 0);
  assert_int_equal(r.sign_changes, 2);
  assert_int_equal(r.n_axis, 0);
}

static void routh_should_count_roots_at_the_origin(void **state) {
  (void)state;
  /* s (s + 1)(s - 2) = s^3 - s^2 - 2 s */
  double c[4] = {1, -1, -2, 0};
  cylstab_routh r;
  assert_int_equal(cylstab_routh_compute(c, 3, 1e-10, &r, NULL), 0);
  assert_int_equal(r.sign_changes, 1);
  assert_int_equal(r.n_axis, 1);
  double bad[3] = {0, 1, 1};
  assert_int_equal(cylstab_routh_compute(bad, 2, 1e-10, &r, NULL),
                   CYLSTAB_ERR_INPUT);
}

/* Cubic s^3 + a1 s^2 + a2 s + a3: Delta_1 = a1, Delta_2 = a1 a2 - a3,
 * Delta_3 = a3 Delta_2. */
static void hurwitz_should_match_the_cubic_closed_form(void **state) {
  (void)state;
  double c[4] = {1.0, 3.0, 2.5, 7.0};
  cylstab_routh r;
  assert_int_equal(cylstab_routh_compute(c, 3, 1e-10, &r, NULL), 0);
  assert_true(fabs(r.hurwitz[0] - 3.0) < 1e-14);
  assert_true(fabs(r.hurwitz[1] - 0.5) < 1e-14);
  assert_true(fabs(r.hurwitz[2] - 3.5) < 1e-13);
  assert_true(r.hurwitz_stable);
  assert_int_equal(r.sign_changes, 0);
}

static void eigen_should_reject_non_finite_input(void **state) {
  (void)state;
  cylstab_eigen_work *w = NULL;
  assert_int_equal(cylstab_eigen_work_create(2, &w, NULL), 0);
  double A[4] = {1, NAN, 0, 1}, wr[2], wi[2];
  assert_int_equal(cylstab_eigen(w, A, wr, wi, NULL, NULL, NULL),
                   CYLSTAB_ERR_INPUT);
  cylstab_eigen_work_free(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(
          routh_should_count_right_half_plane_roots_of_random_polys),
      cmocka_unit_test(charpoly_should_match_the_eigenvalues),
      cmocka_unit_test(routh_should_handle_a_zero_first_entry),
      cmocka_unit_test(routh_should_handle_a_zero_row),
      cmocka_unit_test(routh_should_count_roots_at_the_origin),
      cmocka_unit_test(hurwitz_should_match_the_cubic_closed_form),
      cmocka_unit_test(eigen_should_reject_non_finite_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
