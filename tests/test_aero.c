/* Aerodynamic tables: continuity of the Hermite-matched middle segments,
 * the printed polynomials and their documented jumps, symmetry. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/aero.h"

#include <math.h>

static double value(const cylstab_aero *a, int c, double b, int k) {
  double d[3][CYLSTAB_AERO_MAX_ORDER + 1];
  cylstab_aero_eval(a, b, 1, d);
  return d[c][k];
}

/* One-sided limits at a boundary, from the neighbouring doubles on either
 * side (one ulp, ~6e-17): a C^1 table changes there by at most
 * |f''| * 1e-16 ~ 1e-13, below the 1e-12 asked for; the printed table jumps
 * by 1e-5 or more. */
static void piecewise_should_be_c1_at_the_boundaries(void **state) {
  (void)state;
  cylstab_aero a;
  assert_int_equal(cylstab_aero_init(CYLSTAB_AERO_PIECEWISE, 0, 0, 0, &a), 0);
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(piecewise_should_be_c1_at_the_boundaries),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
