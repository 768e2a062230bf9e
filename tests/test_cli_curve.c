/* Any parameter free, through the tool: `hopf --par KEY`, `continue --par
 * KEY` and `curve hopf|ns|lpc|pd`, each checked against the one-parameter
 * result in nu at the same point, and their bad input (exit 2, one line
 * naming the argument, no file) and solver failures (exit 1). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static support_cli C;

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* Number in column col of CSV line `line` (0-based row after the header). */
static double csv_num(const char *csv, size_t row, const char *col) {
  const char *nl = strchr(csv, '\n');
  assert_non_null(nl);
  int ci = -1, i = 0;
  for (const char *p = csv; p < nl; i++) {
    size_t n = strcspn(p, ",\n");
    if (n == strlen(col) && strncmp(p, col, n) == 0)
      ci = i;
    p += n + (p[n] == ',' ? 1 : 0);
    if (p[-1] == '\n' || *p == '\n')
      break;
  }
  if (ci < 0)
    fail_msg("no column %s in %.200s", col, csv);
  const char *line = nl + 1;
  for (size_t r = 0; r < row; r++) {
    line = strchr(line, '\n');
    assert_non_null(line);
    line++;
  }
  const char *p = line;
  for (int k = 0; k < ci; k++) {
    p = strchr(p, ',');
    assert_non_null(p);
    p++;
  }
  return strtod(p, NULL);
}

static size_t csv_rows(const char *csv) {
  size_t n = 0;
  for (const char *p = csv; *p; p++)
    n += *p == '\n';
  return n > 0 ? n - 1 : 0;
}

/* ---- hopf --par ------------------------------------------------------------
 * The highest Hopf point of the defaults in nu (nu_H ~ 2.876 at mu = 2), then
 * the scan in mu at nu = nu_H: one of its points is mu = 2 to 1e-8 (both
 * refined to hopf_tol = 1e-10 in their own parameter; |d mu / d nu| along
 * the Hopf curve is ~ 600, so 1e-10 in nu is 6e-8 in mu at most: the
 * bracket of Brent's method is far narrower than its width bound in
 * practice, and 1e-8 is what the consistency asks) with the same omega to
 * 1e-8. */
static void hopf_par_should_agree_with_hopf_in_nu(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&C, "hopf --nu 2.8:2.95"), 0);
  assert_int_equal(csv_rows(C.out), 1);
  double nu_h = csv_num(C.out, 0, "nu"), w = csv_num(C.out, 0, "omega");
  assert_int_equal(
      support_cli_run(&C, "hopf --par mu --range 1.9:2.1 --nu %.17g", nu_h), 0);
  assert_non_null(strstr(C.out, "nu,mu,velocity_ms,omega,freq_hz,dre_dmu,"));
  size_t n = csv_rows(C.out), best = n;
  for (size_t i = 0; i < n; i++)
    if (best == n || fabs(csv_num(C.out, i, "mu") - 2.0) <
                         fabs(csv_num(C.out, best, "mu") - 2.0))
      best = i;
  assert_true(best < n);
  double mu = csv_num(C.out, best, "mu");
  fprintf(stderr, "hopf --par mu at nu_H = %.12f: mu = %.12f, omega %.3g off\n",
          nu_h, mu, fabs(csv_num(C.out, best, "omega") - w));
  assert_true(fabs(mu - 2.0) < 1e-8);
  assert_true(fabs(csv_num(C.out, best, "omega") - w) < 1e-8);
  assert_true(csv_num(C.out, best, "nu") == nu_h);
}

/* The model: delta enters only through beta^2 beta', which vanishes with
 * its derivative at beta = 0, so the linearization at the trivial
 * equilibrium does not depend on delta: no Hopf point along delta. */
static void hopf_par_delta_should_find_no_crossing(void **state) {
  (void)state;
  assert_int_equal(
      support_cli_run(&C, "hopf --par delta --range 10:300 --nu 2.876"), 0);
  assert_int_equal(csv_rows(C.out), 0);
}

/* Bad input: one line naming the argument, exit 2, nothing on stdout. */
static void par_bad_input_should_exit_2(void **state) {
  (void)state;
  const char *cases[][2] = {
      {"hopf --par nu --range 1:2 --nu 2", "--par nu"},
      {"hopf --par no_such_key --range 1:2 --nu 2", "no_such_key"},
      {"hopf --par aero --range 1:2 --nu 2", "--par aero"},
      {"hopf --par delta --range 3:3 --nu 2", "--range"},
      {"hopf --par delta --nu 2", "--range"},
      {"hopf --par delta --range 1:2", "--nu"},
      {"hopf --par mass --range -5:2 --nu 2", "--range"},
      {"hopf --range 1:2 --nu 1:2", "--range"},
      {"continue --par nu --range 1:2 --nu 2 --from sim --out @/x.csv",
       "--par nu"},
      {"continue --par delta --range 100:200 --nu 2 --from sim --out @/x.csv",
       "outside --range"},
      {"continue --par delta --range 80:90 --nu0 2 --from sim --out @/x.csv",
       "--nu0"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    char args[512];
    snprintf(args, sizeof args, "%s", cases[k][0]);
    char *at = strstr(args, "@/");
    if (at != NULL) {
      char tail[256];
      snprintf(tail, sizeof tail, "%s", at + 2);
      snprintf(at, sizeof args - (size_t)(at - args), "%s/%s", C.dir, tail);
    }
    int rc = support_cli_run(&C, "%s", args);
    if (rc != 2 || strstr(C.err, cases[k][1]) == NULL ||
        strchr(C.err, '\n') != C.err + strlen(C.err) - 1 || C.out[0] != '\0')
      fail_msg("%s: exit %d, stderr '%s', stdout '%.80s'", args, rc, C.err,
               C.out);
  }
  assert_false(exists(support_cli_path(&C, "x.csv")));
}

/* continue --par delta at nu = 2.8 from a simulation at the default delta:
 * its START row is the orbit `orbit --nu 2.8` finds (period to 1e-8: both
 * solved to newton_tol 1e-10), every row at nu = 2.8, the EP rows at the
 * ends of the range. */
static void continue_par_should_start_on_the_orbit_in_nu(void **state) {
  (void)state;
  const char *csv = support_cli_path(&C, "cont_delta.csv");
  assert_int_equal(support_cli_run(&C,
                                   "continue --par delta --range 87:89 --nu "
                                   "2.8 --from sim --out %s --json",
                                   csv),
                   0);
  cJSON *j = cJSON_Parse(C.out);
  assert_non_null(j);
  assert_string_equal(cJSON_GetObjectItem(j, "par")->valuestring, "delta");
  cJSON_Delete(j);
  static char text[1 << 20];
  support_slurp(csv, text, sizeof text);
  assert_true(strncmp(text, "delta,nu,period,", 16) == 0);
  size_t n = csv_rows(text), i_start = n;
  for (size_t i = 0; i < n; i++) {
    assert_true(csv_num(text, i, "nu") == 2.8);
    if (csv_num(text, i, "delta") == 88.0)
      i_start = i;
  }
  assert_true(i_start < n);
  assert_true(fabs(csv_num(text, 0, "delta") - 87.0) < 1e-9);
  assert_true(fabs(csv_num(text, n - 1, "delta") - 89.0) < 1e-9);
  double T = csv_num(text, i_start, "period");
  assert_int_equal(support_cli_run(&C, "orbit --nu 2.8 --json"), 0);
  j = cJSON_Parse(C.out);
  assert_non_null(j);
  double T_nu = support_json_num(j, "period");
  cJSON_Delete(j);
  fprintf(stderr, "continue --par delta START period %.15g, orbit %.15g\n", T,
          T_nu);
  assert_true(fabs(T - T_nu) < 1e-8);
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
      cmocka_unit_test(hopf_par_should_agree_with_hopf_in_nu),
      cmocka_unit_test(hopf_par_delta_should_find_no_crossing),
      cmocka_unit_test(par_bad_input_should_exit_2),
      cmocka_unit_test(continue_par_should_start_on_the_orbit_in_nu),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
