/* The slow case of test_cli_curve.c, run by `make test-slow` (CI runs it):
 * the NS curve of the default branch in (nu, delta) against `continue` at
 * fixed delta (two branches and a curve: ~15 s of CPU). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../support_cli.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static support_cli C;

static cJSON *json_out(void) {
  cJSON *j = cJSON_Parse(C.out);
  if (j == NULL)
    fail_msg("not JSON: %.200s", C.out);
  return j;
}

/* The NS curve in (nu, delta) from the default branch: a point of it with
 * delta held fixed is the NS point `continue` locates on the branch at
 * that delta (--set delta=...) to 1e-6 in nu (continue locates to
 * cont_locate_tol = 1e-8; the curve's point solves the torus condition to
 * 1e-10). Two branches and a curve. */
static void curve_ns_should_agree_with_continue_at_fixed_key(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&C, "curve ns --nu0 2.77 --par delta "
                                       "--range 80:100 --json"),
                   0);
  cJSON *j = json_out();
  const cJSON *pts = cJSON_GetObjectItem(j, "points");
  int n = cJSON_GetArraySize(pts);
  assert_true(n >= 3);
  double worst = 0.0;
  for (int i = 0; i < n; i += n - 1) {
    const cJSON *pt = cJSON_GetArrayItem(pts, i);
    double nu = support_json_num(pt, "nu"), q = support_json_num(pt, "delta");
    const char *csv = support_cli_path(&C, "ns_branch.csv");
    assert_int_equal(support_cli_run(&C,
                                     "continue --from sim --nu0 1 --nu "
                                     "0.9:2.9 --set delta=%.17g --out %s "
                                     "--json",
                                     q, csv),
                     0);
    cJSON *b = json_out();
    const cJSON *sp = cJSON_GetObjectItem(b, "special_points");
    double best = HUGE_VAL;
    for (int k = 0; k < cJSON_GetArraySize(sp); k++) {
      const cJSON *s = cJSON_GetArrayItem(sp, k);
      if (strcmp(cJSON_GetObjectItem(s, "type")->valuestring, "NS") == 0)
        best = fmin(best, fabs(support_json_num(s, "nu") - nu));
    }
    cJSON_Delete(b);
    fprintf(stderr, "NS curve point (%.10f, %.6f): continue's NS %.3g away\n",
            nu, q, best);
    worst = fmax(worst, best);
  }
  cJSON_Delete(j);
  assert_true(worst < 1e-6);
}

static int setup(void **state) {
  (void)state;
  support_cli_init(&C);
  return 0;
}

static int teardown(void **state) {
  (void)state;
  support_cli_done(&C);
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(curve_ns_should_agree_with_continue_at_fixed_key),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
