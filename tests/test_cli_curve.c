/* Any parameter free, through the tool: `hopf --par KEY`, `continue --par
 * KEY` and `curve hopf|ns|lpc|pd`, each checked against the one-parameter
 * result in nu at the same point, and their bad input (exit 2, one line
 * naming the argument, no file) and solver failures (exit 1). The NS
 * curve against `continue` is slow: tests/slow/test_cli_curve.c. */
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

/* ---- curve --------------------------------------------------------------- */

static cJSON *json_out(void) {
  cJSON *j = cJSON_Parse(C.out);
  if (j == NULL)
    fail_msg("not JSON: %.200s", C.out);
  return j;
}

/* The Hopf curve in (nu, mu) through the highest Hopf point: each of three
 * interior points, mu held fixed, is the Hopf point `hopf --nu` finds at
 * that mu (--set mu=...) to 1e-8 in nu (the curve's points solve the
 * minimally augmented system to curve_newton_tol = 1e-10, the scan refines
 * to hopf_tol = 1e-10), with the same omega to 1e-8; the CSV on stdout has
 * the columns of the help. */
static void curve_hopf_should_agree_with_hopf_at_fixed_key(void **state) {
  (void)state;
  assert_int_equal(
      support_cli_run(&C, "curve hopf --nu0 2.87 --par mu --range 1.5:2.5"), 0);
  assert_true(strncmp(C.out, "nu,mu,omega,l1,label\n", 21) == 0);
  assert_int_equal(
      support_cli_run(&C, "curve hopf --nu0 2.87 --par mu --range 1.5:2.5 "
                          "--json"),
      0);
  cJSON *j = json_out();
  assert_string_equal(cJSON_GetObjectItem(j, "type")->valuestring, "hopf");
  assert_string_equal(cJSON_GetObjectItem(j, "par")->valuestring, "mu");
  const cJSON *pts = cJSON_GetObjectItem(j, "points");
  int n = cJSON_GetArraySize(pts);
  assert_true(n >= 5);
  const cJSON *end = cJSON_GetObjectItem(j, "end");
  assert_int_equal(cJSON_GetArraySize(end), 2);
  for (int k = 0; k < 2; k++)
    assert_string_equal(
        cJSON_GetObjectItem(cJSON_GetArrayItem(end, k), "type")->valuestring,
        "range");
  double worst = 0.0, worst_w = 0.0;
  for (int i = 1; i<n - 1; i += (n - 2) / 3> 0 ? (n - 2) / 3 : 1) {
    const cJSON *pt = cJSON_GetArrayItem(pts, i);
    double nu = support_json_num(pt, "nu"), mu = support_json_num(pt, "mu");
    double w = support_json_num(pt, "omega");
    assert_int_equal(
        support_cli_run(&C, "hopf --nu 2.8:2.95 --set mu=%.17g", mu), 0);
    size_t rows = csv_rows(C.out), best = rows;
    for (size_t r = 0; r < rows; r++)
      if (best == rows || fabs(csv_num(C.out, r, "nu") - nu) <
                              fabs(csv_num(C.out, best, "nu") - nu))
        best = r;
    assert_true(best < rows);
    worst = fmax(worst, fabs(csv_num(C.out, best, "nu") - nu));
    worst_w = fmax(worst_w, fabs(csv_num(C.out, best, "omega") - w));
  }
  cJSON_Delete(j);
  fprintf(stderr, "curve hopf vs hopf at fixed mu: nu %.3g, omega %.3g\n",
          worst, worst_w);
  assert_true(worst < 1e-8);
  assert_true(worst_w < 1e-8);
}

/* delta enters system (10) only through beta^2 beta' (the yaw damping
 * mu (1 - delta beta^2)), which vanishes to second order at beta = 0: the
 * linearization at the trivial equilibrium, hence every Hopf point, does
 * not depend on delta. The Hopf curves in (nu, delta) are the lines
 * nu = nu_H: every point within 1e-9 of the start's nu, the curve crossing
 * the whole range. */
static void curve_hopf_in_delta_should_be_a_vertical_line(void **state) {
  (void)state;
  const char *csv = support_cli_path(&C, "hopf_delta.csv");
  assert_int_equal(support_cli_run(&C,
                                   "curve hopf --nu0 2.87 --par delta --range "
                                   "10:300 --out %s --json",
                                   csv),
                   0);
  cJSON *j = json_out();
  const cJSON *pts = cJSON_GetObjectItem(j, "points");
  int n = cJSON_GetArraySize(pts);
  assert_true(n >= 3);
  double nu0 = support_json_num(cJSON_GetArrayItem(pts, 0), "nu"), dev = 0.0;
  for (int i = 0; i < n; i++)
    dev = fmax(dev,
               fabs(support_json_num(cJSON_GetArrayItem(pts, i), "nu") - nu0));
  assert_true(fabs(support_json_num(cJSON_GetArrayItem(pts, 0), "delta") -
                   10.0) < 1e-9);
  assert_true(fabs(support_json_num(cJSON_GetArrayItem(pts, n - 1), "delta") -
                   300.0) < 1e-9);
  assert_true(support_json_num(j, "rows") == n);
  cJSON_Delete(j);
  fprintf(stderr, "Hopf curve in (nu, delta): %d points, max |nu - nu0| %.3g\n",
          n, dev);
  assert_true(dev < 1e-9);
  static char text[1 << 16];
  support_slurp(csv, text, sizeof text);
  assert_int_equal(csv_rows(text), (size_t)n);
}

/* Bad input: exit 2, one line naming the argument, no file; a start that
 * cannot be had: exit 1, one line saying where and why, no file. */
/* continue --par KEY --from hopf: a failure names the parameter the Hopf
 * point and the cycle are counted in (mu here, the speed fixed at nu =
 * 2.87), never "nu =" for a value of mu. The roll Hopf point in mu at nu =
 * 2.87 is mu_H = 2.9119 (hopf --par); the normal form puts the cycle of
 * amplitude hopf_start_amp on the side of smaller mu (l1 < 0, dRe/dmu < 0),
 * outside --range 2.911:2.95: exit 1, one line. */
static void continue_par_from_hopf_should_name_the_parameter(void **state) {
  (void)state;
  const char *out = support_cli_path(&C, "hopf_par.csv");
  int rc = support_cli_run(&C,
                           "continue --par mu --range 2.911:2.95 --nu 2.87 "
                           "--from hopf --par0 2.92 --out %s",
                           out);
  const char *nl = strchr(C.err, '\n');
  if (rc != 1 || strstr(C.err, "the Hopf point mu = 2.91") == NULL ||
      strstr(C.err, "lies at mu = 2.91") == NULL ||
      strstr(C.err, "(at nu = 2.87)") == NULL ||
      strstr(C.err, "nu = 2.91") != NULL || nl == NULL || nl[1] != '\0' ||
      exists(out))
    fail_msg("exit %d, stderr '%s'", rc, C.err);
}

/* The NS angle is the argument of the critical multipliers, never a NaN:
 * the NS curve in (nu, delta) through the default branch's NS point nu =
 * 2.767 ends at a 1:1 resonance R1 at delta ~ 66.8 (docs/curves.md), where
 * the pair reaches +1 and turns real (kappa = cos(angle) > 1 past it). Every
 * row's angle is a number in [0, pi]; the R1 row's is 0 to 1e-3 (0 where
 * its kappa >= 1: a real positive pair; else the location in arclength to
 * cont_locate_tol leaves it within sqrt(2 |kappa - 1|) of 0); the JSON
 * points carry kappa, consistent with the angle (cos(angle) = kappa to
 * 1e-12 where |kappa| <= 1). */
static void curve_ns_angle_should_be_a_number_at_r1(void **state) {
  (void)state;
  const char *csv = support_cli_path(&C, "ns_r1.csv");
  assert_int_equal(support_cli_run(&C,
                                   "curve ns --nu0 2.767 --par delta --range "
                                   "60:90 --out %s --json",
                                   csv),
                   0);
  cJSON *j = json_out();
  cJSON *pts = cJSON_GetObjectItem(j, "points");
  assert_true(cJSON_GetArraySize(pts) > 2);
  int n_r1 = 0;
  cJSON *sp;
  cJSON_ArrayForEach(sp, cJSON_GetObjectItem(j, "special_points")) {
    if (strcmp(cJSON_GetObjectItem(sp, "type")->valuestring, "R1") != 0)
      continue;
    n_r1++;
    double ang = support_json_num(sp, "angle"),
           kappa = support_json_num(sp, "kappa");
    fprintf(stderr, "R1 at delta %.10g: angle %.3g, kappa - 1 = %.3g\n",
            support_json_num(sp, "delta"), ang, kappa - 1.0);
    assert_true(isfinite(ang) && isfinite(kappa));
    assert_true(ang >= 0.0 && ang < 1e-3);
    if (kappa >= 1.0)
      assert_true(ang == 0.0);
  }
  assert_int_equal(n_r1, 1);
  cJSON *pt;
  cJSON_ArrayForEach(pt, pts) {
    double ang = support_json_num(pt, "angle"),
           kappa = support_json_num(pt, "kappa");
    assert_true(ang >= 0.0 && ang <= acos(-1.0));
    if (fabs(kappa) <= 1.0)
      assert_true(fabs(cos(ang) - kappa) < 1e-12);
  }
  cJSON_Delete(j);
  static char text[1 << 16];
  support_slurp(csv, text, sizeof text);
  assert_null(strstr(text, "nan"));
  size_t n = csv_rows(text);
  assert_true(n > 2);
  for (size_t i = 0; i < n; i++) {
    double ang = csv_num(text, i, "angle");
    assert_true(ang >= 0.0 && ang <= acos(-1.0));
  }
}

static void curve_bad_input_should_exit_2_and_failures_1(void **state) {
  (void)state;
  const char *cases[][3] = {
      {"2", "curve hopf --nu0 2.87 --par nu --range 1:2 --out @", "--par nu"},
      {"2", "curve hopf --nu0 2.87 --par no_such_key --range 1:2 --out @",
       "no_such_key"},
      {"2", "curve hopf --nu0 2.87 --par aero --range 1:2 --out @",
       "--par aero"},
      {"2", "curve hopf --nu0 2.87 --par mu --range 2:2 --out @", "--range"},
      {"2", "curve hopf --nu0 2.87 --par mu --range 3:4 --out @", "--range"},
      {"2", "curve hopf --nu0 2.87 --par mu --out @", "--range"},
      {"2", "curve hopf --par mu --range 1:3 --out @", "--nu0"},
      {"2", "curve hopf --nu0 -1 --par mu --range 1:3 --out @", "--nu0"},
      {"2", "curve torus --nu0 2.87 --par mu --range 1:3 --out @", "torus"},
      {"2", "curve --nu0 2.87 --par mu --range 1:3 --out @", "TYPE"},
      {"2", "curve hopf --nu0 2.87 --par mu --range 1:3 --from sim --out @",
       "--from"},
      {"2", "curve ns --nu0 2.87 --par mu --range 1:3 --from x --out @",
       "--from"},
      {"2", "curve hopf --nu0 5 --par mu --range 1:3 --out @", "--nu0"},
      {"2", "curve hopf --nu0 2.87 --par mu --range 1:3 --nu-range 3:2 --out @",
       "--nu-range"},
      {"1",
       "curve ns --nu0 1 --nu-range 0.9:1.1 --par mu --range 1.9:2.1 --out @",
       "no ns point on the branch"},
      {"1",
       "curve hopf --nu0 2.87 --par mu --range 1.9:2.1 --set "
       "curve_newton_tol=1e-30 --out @",
       "could not be corrected"},
      {"1",
       "curve hopf --nu0 1 --nu-range 0.9:1.1 --par mu --range 1.9:2.1 "
       "--out @",
       "no Hopf point"},
  };
  const char *out = support_cli_path(&C, "bad.csv");
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    char args[512];
    snprintf(args, sizeof args, "%s", cases[k][1]);
    char *at = strstr(args, "--out @");
    assert_non_null(at);
    snprintf(at, sizeof args - (size_t)(at - args), "--out %s", out);
    int rc = support_cli_run(&C, "%s", args);
    const char *nl = strchr(C.err, '\n');
    if (rc != atoi(cases[k][0]) || strstr(C.err, cases[k][2]) == NULL ||
        nl == NULL || nl[1] != '\0' || C.out[0] != '\0' || exists(out))
      fail_msg("%s: exit %d (want %s), stderr '%s', stdout '%.80s'", args, rc,
               cases[k][0], C.err, C.out);
    /* with --json: the error object, the same exit code */
    rc = support_cli_run(&C, "%s --json", args);
    if (rc != atoi(cases[k][0]) || strstr(C.out, "\"error\"") == NULL ||
        exists(out))
      fail_msg("%s --json: exit %d, stdout '%.200s'", args, rc, C.out);
  }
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
      cmocka_unit_test(curve_hopf_should_agree_with_hopf_at_fixed_key),
      cmocka_unit_test(curve_hopf_in_delta_should_be_a_vertical_line),
      cmocka_unit_test(curve_bad_input_should_exit_2_and_failures_1),
      cmocka_unit_test(continue_par_from_hopf_should_name_the_parameter),
      cmocka_unit_test(curve_ns_angle_should_be_a_number_at_r1),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
