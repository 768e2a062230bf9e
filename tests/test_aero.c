/* Aerodynamic tables: continuity of the Hermite-matched middle segments,
 * the printed polynomials and their documented jumps, symmetry, the linear
 * table (docs/model.md section 3). The printed polynomials are written out here
 * again, independently of src/cylinder/aero.c, as the paper prints them. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/cylinder/aero.h"

#include <math.h>

static double value(const cylstab_aero *a, int c, double b, int k) {
  double d[3][CYLSTAB_AERO_MAX_ORDER + 1];
  cylstab_aero_eval(a, b, CYLSTAB_AERO_MAX_ORDER, d);
  return d[c][k];
}

/* The paper's polynomials for beta >= 0, and their derivatives, written as
 * expressions (not as a coefficient table). range 0: |b| < 0.27,
 * 1: 0.27 <= |b| <= 0.34, 2: |b| > 0.34. */
static double paper(int c, int range, double b, int k) {
  double b2 = b * b, b3 = b2 * b, b4 = b2 * b2;
  switch (c * 3 + range) {
  case 0: /* cxa inner: 0.962 + 12.1 b^2 - 75 b^4 */
    return k == 0   ? 0.962 + 12.1 * b2 - 75.0 * b4
           : k == 1 ? 24.2 * b - 300.0 * b3
           : k == 2 ? 24.2 - 900.0 * b2
                    : -1800.0 * b;
  case 1: /* cxa middle: 15.861 - 145 b + 478 b^2 - 514 b^3 */
    return k == 0   ? 15.861 - 145.0 * b + 478.0 * b2 - 514.0 * b3
           : k == 1 ? -145.0 + 956.0 * b - 1542.0 * b2
           : k == 2 ? 956.0 - 3084.0 * b
                    : -3084.0;
  case 2: /* cxa outer: 1.303 + 2.93 b^2 - 2.4 b^4 */
    return k == 0   ? 1.303 + 2.93 * b2 - 2.4 * b4
           : k == 1 ? 5.86 * b - 9.6 * b3
           : k == 2 ? 5.86 - 28.8 * b2
                    : -57.6 * b;
  case 3: /* cza inner: -4.187 b + 19.5 b^3 */
    return k == 0   ? -4.187 * b + 19.5 * b3
           : k == 1 ? -4.187 + 58.5 * b2
           : k == 2 ? 117.0 * b
                    : 117.0;
  case 4: /* cza middle: 22.47 - 236 b + 792 b^2 - 877 b^3 */
    return k == 0   ? 22.47 - 236.0 * b + 792.0 * b2 - 877.0 * b3
           : k == 1 ? -236.0 + 1584.0 * b - 2631.0 * b2
           : k == 2 ? 1584.0 - 5262.0 * b
                    : -5262.0;
  case 5: /* cza outer: -2.148 b + 2.3 b^3 */
    return k == 0   ? -2.148 * b + 2.3 * b3
           : k == 1 ? -2.148 + 6.9 * b2
           : k == 2 ? 13.8 * b
                    : 13.8;
  case 6: /* my inner: -2.553 b + 14.2 b^3 */
    return k == 0   ? -2.553 * b + 14.2 * b3
           : k == 1 ? -2.553 + 42.6 * b2
           : k == 2 ? 85.2 * b
                    : 85.2;
  case 7: /* my middle: 1.396 - 21.73 b + 84.6 b^2 - 107 b^3 */
    return k == 0   ? 1.396 - 21.73 * b + 84.6 * b2 - 107.0 * b3
           : k == 1 ? -21.73 + 169.2 * b - 321.0 * b2
           : k == 2 ? 169.2 - 642.0 * b
                    : -642.0;
  default: /* my outer: -1.189 b - 0.33 b^3 */
    return k == 0   ? -1.189 * b - 0.33 * b3
           : k == 1 ? -1.189 - 0.99 * b2
           : k == 2 ? -1.98 * b
                    : -1.98;
  }
}

/* cxa even, cza and my odd: f^(k)(-b) = (-1)^(parity + k) f^(k)(b). */
static const int parity[3] = {0, 1, 1};

static void init(cylstab_aero_kind kind, cylstab_aero *a) {
  assert_int_equal(cylstab_aero_init(kind, 0.9, -4.0, -2.5, a), 0);
}

/* One-sided limits at a boundary, from the neighbouring doubles on either
 * side (one ulp, ~6e-17): a C^1 table changes there by at most
 * |f''| * 1e-16 ~ 1e-13, below the 1e-12 asked for; the printed table jumps
 * by 1e-5 or more. */
static void piecewise_should_be_c1_at_the_boundaries(void **state) {
  (void)state;
  cylstab_aero a;
  init(CYLSTAB_AERO_PIECEWISE, &a);
  const double bs[2] = {CYLSTAB_AERO_B1, CYLSTAB_AERO_B2};
  for (int sgn = -1; sgn <= 1; sgn += 2)
    for (int i = 0; i < 2; i++)
      for (int c = 0; c < 3; c++)
        for (int k = 0; k < 2; k++) {
          double b = sgn * bs[i];
          double lo = value(&a, c, nextafter(b, 0.0), k);
          double hi = value(&a, c, nextafter(b, sgn * 1.0), k);
          assert_true(fabs(hi - lo) < 1e-12);
        }
}

/* Polynomial values are O(1), the largest term of a middle cubic is
 * ~800 * 0.34^2 ~ 90: rounding differences between two evaluation orders
 * stay below 1e3 * 1e-16 = 1e-13; 1e-11 leaves room and is still far below
 * any coefficient's last printed digit (>= 1e-4). The derivatives (up to
 * ~3e3 in size) get a relative 1e-12. */
#define POLY_TOL 1e-11

/* Sample points inside each range (not on the boundaries). */
static const double samples[3][4] = {{0.0, 0.05, 0.17, 0.2699},
                                     {0.2701, 0.29, 0.31, 0.3399},
                                     {0.3401, 0.4, 0.6, 1.2}};

static void printed_should_reproduce_the_paper_polynomials(void **state) {
  (void)state;
  cylstab_aero a;
  init(CYLSTAB_AERO_PRINTED, &a);
  for (int r = 0; r < 3; r++)
    for (int i = 0; i < 4; i++)
      for (int sgn = -1; sgn <= 1; sgn += 2)
        for (int c = 0; c < 3; c++)
          for (int k = 0; k <= CYLSTAB_AERO_MAX_ORDER; k++) {
            double b = samples[r][i];
            /* negative side by symmetry (the paper's negative-side cxa
             * is a sign typo, docs/model.md section 3) */
            double sign = sgn > 0 ? 1.0 : ((parity[c] + k) % 2 ? -1.0 : 1.0);
            double want = sign * paper(c, r, b, k);
            double got = value(&a, c, sgn * b, k);
            assert_true(fabs(got - want) <= POLY_TOL * fmax(1.0, fabs(want)));
          }
}

/* The printed middle cubic at the negative side agrees with the paper's
 * own negative-side cza and my (printed as such), which confirms that only
 * cxa's negative side is a typo: cza(b) = -22.47 - 236 b - 792 b^2 - 877 b^3
 * and my(b) = -1.396 - 21.73 b - 84.6 b^2 - 107 b^3 for -0.34 <= b <= -0.27.
 */
static void printed_should_match_the_paper_negative_side(void **state) {
  (void)state;
  cylstab_aero a;
  init(CYLSTAB_AERO_PRINTED, &a);
  for (double b = -0.34; b <= -0.27; b += 0.005) {
    double b2 = b * b, b3 = b2 * b;
    double cza = -22.47 - 236.0 * b - 792.0 * b2 - 877.0 * b3;
    double my = -1.396 - 21.73 * b - 84.6 * b2 - 107.0 * b3;
    assert_true(fabs(value(&a, CYLSTAB_AERO_CZA, b, 0) - cza) < POLY_TOL);
    assert_true(fabs(value(&a, CYLSTAB_AERO_MY, b, 0) - my) < POLY_TOL);
  }
  /* and the printed negative-side cxa would be 10.05 at -0.27, far off the
   * 1.446 of symmetry (docs/model.md; 1.446 is the inner polynomial there, the
   * middle cubic gives 1.440, the two differ by the documented jump) */
  double b = -0.27;
  double typo = 15.861 - 145.0 * b - 478.0 * b * b + 514.0 * b * b * b;
  assert_true(fabs(typo - 10.05) < 0.01);
  double sym = value(&a, CYLSTAB_AERO_CXA, b, 0);
  assert_true(fabs(sym - paper(CYLSTAB_AERO_CXA, 1, 0.27, 0)) < POLY_TOL);
  assert_true(fabs(sym - 1.446) < 0.006);
  assert_true(fabs(value(&a, CYLSTAB_AERO_CXA, nextafter(b, 0.0), 0) - 1.446) <
              0.0005);
}

/* docs/model.md: "cza jumps by 0.029 at |b| = 0.27 and by 0.044 at |b| = 0.34,
 * cxa by 0.005 and 0.006". Those are the paper's figures rounded to the
 * digit shown, so each measured jump (one-sided limits through the API)
 * must lie within half a unit of that digit of the figure. */
static void printed_should_jump_as_documented(void **state) {
  (void)state;
  cylstab_aero a;
  init(CYLSTAB_AERO_PRINTED, &a);
  const struct {
    int c;
    double b, jump, half_unit;
  } cases[] = {{CYLSTAB_AERO_CZA, CYLSTAB_AERO_B1, 0.029, 0.0005},
               {CYLSTAB_AERO_CZA, CYLSTAB_AERO_B2, 0.044, 0.0005},
               {CYLSTAB_AERO_CXA, CYLSTAB_AERO_B1, 0.005, 0.0005},
               {CYLSTAB_AERO_CXA, CYLSTAB_AERO_B2, 0.006, 0.0005}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      double b = sgn * cases[i].b;
      double in = value(&a, cases[i].c, nextafter(b, 0.0), 0);
      double out = value(&a, cases[i].c, nextafter(b, sgn * 1.0), 0);
      double jump = fabs(out - in);
      assert_true(fabs(jump - cases[i].jump) <= cases[i].half_unit);
      /* and it is the jump of the paper's own polynomials */
      int r = cases[i].b < 0.3 ? 0 : 1;
      double want = fabs(paper(cases[i].c, r + 1, cases[i].b, 0) -
                         paper(cases[i].c, r, cases[i].b, 0));
      assert_true(fabs(jump - want) < 1e-9);
    }
}

/* Outside the middle ranges the piecewise table is the printed one. */
static void piecewise_should_keep_inner_and_outer_polynomials(void **state) {
  (void)state;
  cylstab_aero a;
  init(CYLSTAB_AERO_PIECEWISE, &a);
  for (int r = 0; r < 3; r += 2)
    for (int i = 0; i < 4; i++)
      for (int c = 0; c < 3; c++)
        for (int k = 0; k <= CYLSTAB_AERO_MAX_ORDER; k++) {
          double want = paper(c, r, samples[r][i], k);
          double got = value(&a, c, samples[r][i], k);
          assert_true(fabs(got - want) <= POLY_TOL * fmax(1.0, fabs(want)));
        }
}

/* The middle of the piecewise table is a cubic that meets the inner
 * polynomial's value and slope at 0.27 and the outer one's at 0.34
 * (checked against the paper's polynomials, not only continuity). */
static void piecewise_should_hermite_match_the_paper(void **state) {
  (void)state;
  cylstab_aero a;
  init(CYLSTAB_AERO_PIECEWISE, &a);
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 2; k++) {
      double at1 = value(&a, c, CYLSTAB_AERO_B1, k);
      double at2 = value(&a, c, CYLSTAB_AERO_B2, k);
      assert_true(fabs(at1 - paper(c, 0, CYLSTAB_AERO_B1, k)) < POLY_TOL);
      assert_true(fabs(at2 - paper(c, 2, CYLSTAB_AERO_B2, k)) < POLY_TOL);
      /* a cubic: constant third derivative over the segment */
      double d3a = value(&a, c, 0.2705, 3), d3b = value(&a, c, 0.3395, 3);
      assert_true(fabs(d3a - d3b) <= 1e-9 * fmax(1.0, fabs(d3a)));
    }
}

/* docs/model.md: the piecewise middle "differs from the printed middle cubic by
 * at most 0.0059 (cxa), 0.044 (cza), 0.0007 (my)". The figures are rounded
 * to two significant digits; the maxima (at |b| = 0.34, where the printed
 * middle jumps) are 0.005908, 0.04449, 0.000738: each within half a unit of
 * the last digit shown, which is the tolerance asserted. The maximum is at
 * the end point |b| = 0.34, which the samples include (the last one is
 * clamped onto it), so the sampling step only has to resolve the shape. */
static void
piecewise_should_differ_from_printed_middle_as_documented(void **state) {
  (void)state;
  cylstab_aero pw, pr;
  init(CYLSTAB_AERO_PIECEWISE, &pw);
  init(CYLSTAB_AERO_PRINTED, &pr);
  const double figure[3] = {0.0059, 0.044, 0.0007};
  const double half_unit[3] = {0.00005, 0.0005, 0.00005};
  for (int c = 0; c < 3; c++) {
    double worst = 0.0;
    for (int i = 0; i <= 7000; i++) {
      double b = CYLSTAB_AERO_B1 + 1e-5 * i;
      if (b > CYLSTAB_AERO_B2)
        b = CYLSTAB_AERO_B2;
      worst = fmax(worst, fabs(value(&pw, c, b, 0) - value(&pr, c, b, 0)));
    }
    assert_true(worst <= figure[c] + half_unit[c]);
    assert_true(worst >= figure[c] - half_unit[c]);
  }
}

static void tables_should_have_the_documented_symmetry(void **state) {
  (void)state;
  const cylstab_aero_kind kinds[3] = {
      CYLSTAB_AERO_PIECEWISE, CYLSTAB_AERO_PRINTED, CYLSTAB_AERO_LINEAR};
  for (int t = 0; t < 3; t++) {
    cylstab_aero a;
    init(kinds[t], &a);
    for (int i = 1; i <= 150; i++) {
      double b = 0.0073 * i; /* 0.0073 .. 1.095, all ranges */
      for (int c = 0; c < 3; c++)
        for (int k = 0; k <= CYLSTAB_AERO_MAX_ORDER; k++) {
          double sign = (parity[c] + k) % 2 ? -1.0 : 1.0;
          /* exact: the table evaluates |b| and applies the sign */
          assert_true(value(&a, c, -b, k) == sign * value(&a, c, b, k));
        }
      double co[3], cn[3];
      cylstab_aero_coeffs(&a, b, co);
      cylstab_aero_coeffs(&a, -b, cn);
      assert_true(cn[CYLSTAB_AERO_CXA] == co[CYLSTAB_AERO_CXA]);
      assert_true(cn[CYLSTAB_AERO_CZA] == -co[CYLSTAB_AERO_CZA]);
      assert_true(cn[CYLSTAB_AERO_MY] == -co[CYLSTAB_AERO_MY]);
    }
    /* odd coefficients vanish at 0 */
    assert_true(value(&a, CYLSTAB_AERO_CZA, 0.0, 0) == 0.0);
    assert_true(value(&a, CYLSTAB_AERO_MY, 0.0, 0) == 0.0);
  }
}

/* cylstab_aero_coeffs is the value part of cylstab_aero_eval. */
static void coeffs_should_equal_eval_values(void **state) {
  (void)state;
  cylstab_aero a;
  init(CYLSTAB_AERO_PRINTED, &a);
  for (int i = -100; i <= 100; i++) {
    double b = 0.0061 * i, co[3];
    cylstab_aero_coeffs(&a, b, co);
    for (int c = 0; c < 3; c++)
      assert_true(co[c] == value(&a, c, b, 0));
  }
}

static void linear_should_be_constant_and_linear(void **state) {
  (void)state;
  cylstab_aero a;
  assert_int_equal(
      cylstab_aero_init(CYLSTAB_AERO_LINEAR, 0.962, -4.187, -2.553, &a), 0);
  for (int i = -20; i <= 20; i++) {
    double b = 0.05 * i; /* crosses 0.27 and 0.34: no pieces */
    assert_true(fabs(value(&a, CYLSTAB_AERO_CXA, b, 0) - 0.962) < 1e-15);
    assert_true(fabs(value(&a, CYLSTAB_AERO_CZA, b, 0) + 4.187 * b) < 1e-15);
    assert_true(fabs(value(&a, CYLSTAB_AERO_MY, b, 0) + 2.553 * b) < 1e-15);
    assert_true(value(&a, CYLSTAB_AERO_CXA, b, 1) == 0.0);
    assert_true(fabs(value(&a, CYLSTAB_AERO_CZA, b, 1) + 4.187) < 1e-15);
    assert_true(fabs(value(&a, CYLSTAB_AERO_MY, b, 1) + 2.553) < 1e-15);
    for (int c = 0; c < 3; c++)
      for (int k = 2; k <= CYLSTAB_AERO_MAX_ORDER; k++)
        assert_true(value(&a, c, b, k) == 0.0);
  }
  assert_int_equal(cylstab_aero_is_discontinuous(&a), 0);
}

/* The inner linear coefficients are the linear table's defaults (docs/model.md:
 * cxa0 = 0.962, cza_b = -4.187, my_b = -2.553 are the inner polynomials at
 * beta = 0). */
static void piecewise_should_linearize_to_the_linear_defaults(void **state) {
  (void)state;
  cylstab_aero a;
  init(CYLSTAB_AERO_PIECEWISE, &a);
  assert_true(fabs(value(&a, CYLSTAB_AERO_CXA, 0.0, 0) - 0.962) < 1e-15);
  assert_true(fabs(value(&a, CYLSTAB_AERO_CZA, 0.0, 1) + 4.187) < 1e-15);
  assert_true(fabs(value(&a, CYLSTAB_AERO_MY, 0.0, 1) + 2.553) < 1e-15);
}

static void kinds_should_parse_and_name(void **state) {
  (void)state;
  const char *names[3] = {"piecewise", "printed", "linear"};
  for (int i = 0; i < 3; i++) {
    cylstab_aero_kind k;
    assert_int_equal(cylstab_aero_kind_parse(names[i], &k), 0);
    assert_string_equal(cylstab_aero_kind_name(k), names[i]);
  }
  cylstab_aero_kind k;
  assert_int_not_equal(cylstab_aero_kind_parse("Printed", &k), 0);
  assert_int_not_equal(cylstab_aero_kind_parse("", &k), 0);
  cylstab_aero a;
  assert_int_not_equal(cylstab_aero_init((cylstab_aero_kind)7, 0, 0, 0, &a), 0);
  init(CYLSTAB_AERO_PRINTED, &a);
  assert_int_equal(cylstab_aero_is_discontinuous(&a), 1);
  init(CYLSTAB_AERO_PIECEWISE, &a);
  assert_int_equal(cylstab_aero_is_discontinuous(&a), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(piecewise_should_be_c1_at_the_boundaries),
      cmocka_unit_test(printed_should_reproduce_the_paper_polynomials),
      cmocka_unit_test(printed_should_match_the_paper_negative_side),
      cmocka_unit_test(printed_should_jump_as_documented),
      cmocka_unit_test(piecewise_should_keep_inner_and_outer_polynomials),
      cmocka_unit_test(piecewise_should_hermite_match_the_paper),
      cmocka_unit_test(
          piecewise_should_differ_from_printed_middle_as_documented),
      cmocka_unit_test(tables_should_have_the_documented_symmetry),
      cmocka_unit_test(coeffs_should_equal_eval_values),
      cmocka_unit_test(linear_should_be_constant_and_linear),
      cmocka_unit_test(piecewise_should_linearize_to_the_linear_defaults),
      cmocka_unit_test(kinds_should_parse_and_name),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
