/* The diagnostic: status strings, and cylstab_diag_set given the
 * diagnostic's own message or where as an argument (a caller prefixing a
 * callee's message: the map wrote "at nu = 2.2: at nu = 2.2: de failed in
 * the step from t = 39", formatting diag->message into itself). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/errors.h"

#include <string.h>

static void diag_set_should_prefix_its_own_message(void **state) {
  (void)state;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  cylstab_diag_set(&d, CYLSTAB_ERR_RHS, "rk4", 0,
                   "right-hand side failed in the step from t = %g", 39.0);
  assert_int_equal(cylstab_diag_set(&d, CYLSTAB_ERR_RHS, "map", 0,
                                    "at nu = %g: %s", 2.2, d.message),
                   CYLSTAB_ERR_RHS);
  assert_string_equal(d.message, "at nu = 2.2: right-hand side failed in the "
                                 "step from t = 39");
  /* where from where, message from where */
  cylstab_diag_set(&d, CYLSTAB_ERR_SOLVER, "CVode", -3, "%s", "x");
  cylstab_diag_set(&d, d.status, d.where, d.raw_flag, "%s (in %s)", d.message,
                   d.where);
  assert_string_equal(d.where, "CVode");
  assert_string_equal(d.message, "x (in CVode)");
  assert_int_equal(d.raw_flag, -3);
  /* a prefix that overflows is cut at the buffer, not past it */
  char big[400];
  memset(big, 'a', sizeof big - 1);
  big[sizeof big - 1] = '\0';
  cylstab_diag_set(&d, CYLSTAB_ERR_INPUT, "x", 0, "%s", big);
  cylstab_diag_set(&d, CYLSTAB_ERR_INPUT, "x", 0, "p: %s", d.message);
  assert_int_equal(strlen(d.message), sizeof d.message - 1);
  assert_true(strncmp(d.message, "p: aaa", 6) == 0);
}

static void diag_set_should_accept_null(void **state) {
  (void)state;
  assert_int_equal(cylstab_diag_set(NULL, CYLSTAB_ERR_NOMEM, "x", 0, "y"),
                   CYLSTAB_ERR_NOMEM);
  assert_string_equal(cylstab_strerror(CYLSTAB_ERR_NOMEM), "out of memory");
  assert_string_equal(cylstab_strerror(12345), "unknown status");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(diag_set_should_prefix_its_own_message),
      cmocka_unit_test(diag_set_should_accept_null),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
