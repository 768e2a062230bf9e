/* `cylstab orbit` and `cylstab continue` run as programs: JSON keys and
 * CSV columns, the van der Pol limit through the tool, special points in
 * the JSON, bad input rejected with exit code 2 and no file, numerical
 * failure reported with exit code 1. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define PI 3.14159265358979323846

static char out_text[1 << 20];
static char err_text[1 << 14];

/* Run `cylstab ARGS`, stdout into out_text, stderr into err_text. */
static int run(const char *fmt, ...) {
  char args[1024], cmd[1200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  snprintf(cmd, sizeof cmd, "%s %s", support_tool(), args);
  char out_path[512], err_path[512];
  return support_run_captured(
      cmd, support_tmp_path(out_path, sizeof out_path, "out"),
      support_tmp_path(err_path, sizeof err_path, "err"), out_text,
      sizeof out_text, err_text, sizeof err_text);
}

/* Field k (0-based) of a CSV line into buf (empty fields kept). */
static const char *field(const char *line, int k, char *buf, size_t cap) {
  const char *p = line;
  for (int i = 0; i < k && p != NULL; i++) {
    p = strchr(p, ',');
    if (p != NULL)
      p++;
  }
  assert_non_null(p);
  size_t n = strcspn(p, ",\n");
  assert_true(n < cap);
  memcpy(buf, p, n);
  buf[n] = '\0';
  return buf;
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* The van der Pol limit of docs/model.md section 6 with eps = 1 (see
 * test_continuation.c): period 6.6632868593231301 / (2.553 nu). A transient
 * of 100 tau instead of the default 1000 (made for the cylinder's slow
 * transients near unstable orbits): this limit cycle's nontrivial Floquet
 * multiplier is 8.6e-4 per period (T = 2.61 / nu <= 3.3 tau here), so 100
 * tau is over 30 periods, and the start 0.01 grows to the cycle within a
 * few tau (growth rate nu sqrt(R1 |my_b|) / 2 per tau). The assertions are
 * on the orbit the shooting solves, whatever the start. */
#define VDP_SETS                                                               \
  "--set aero=linear --set R=0 --set mys=0 --set czs=0 --set L_over_l=0.5 "    \
  "--set R1=2.553 --set mu=2 --set orbit_transient=100"
static const double T_VDP = 6.6632868593231301, W_VDP = 2.553;

static double num(const cJSON *o, const char *key) {
  const cJSON *v = cJSON_GetObjectItem(o, key);
  assert_non_null(v);
  assert_true(cJSON_IsNumber(v));
  return v->valuedouble;
}

/* orbit --json: the documented keys; the period of the van der Pol limit
 * to 1e-8 (shooting residual 1e-10); the trivial multiplier among the
 * pairs within 1e-6 of 1; `stable` agrees with the multipliers. */
static void orbit_json_should_have_the_documented_keys(void **state) {
  (void)state;
  assert_int_equal(run("orbit --nu 2 --json " VDP_SETS), 0);
  cJSON *j = cJSON_Parse(out_text);
  assert_non_null(j);
  assert_true(fabs(num(j, "nu") - 2.0) < 1e-15);
  double T = T_VDP / (W_VDP * 2.0);
  assert_true(fabs(num(j, "period") - T) / T < 1e-8);
  assert_true(fabs(num(j, "yaw_amp") - 2.0086198608748431 / sqrt(88.0)) < 1e-8);
  assert_true(fabs(num(j, "roll_amp")) < 1e-9);
  double terr = num(j, "trivial_multiplier_error");
  assert_true(terr < 1e-6);
  const cJSON *mu = cJSON_GetObjectItem(j, "multipliers");
  assert_non_null(mu);
  assert_int_equal(cJSON_GetArraySize(mu), 6);
  double best = HUGE_VAL, maxnt = 0.0;
  for (int i = 0; i < 6; i++) {
    const cJSON *pr = cJSON_GetArrayItem(mu, i);
    assert_int_equal(cJSON_GetArraySize(pr), 2);
    double re = cJSON_GetArrayItem(pr, 0)->valuedouble,
           im = cJSON_GetArrayItem(pr, 1)->valuedouble;
    best = fmin(best, hypot(re - 1.0, im));
  }
  assert_true(fabs(best - terr) < 1e-15);
  for (int i = 0; i < 6; i++) {
    const cJSON *pr = cJSON_GetArrayItem(mu, i);
    double re = cJSON_GetArrayItem(pr, 0)->valuedouble,
           im = cJSON_GetArrayItem(pr, 1)->valuedouble;
    if (hypot(re - 1.0, im) != best)
      maxnt = fmax(maxnt, hypot(re, im));
  }
  const cJSON *st = cJSON_GetObjectItem(j, "stable");
  assert_non_null(st);
  assert_true(cJSON_IsBool(st));
  assert_int_equal(cJSON_IsTrue(st), maxnt <= 1.0 + 1e-6);
  cJSON_Delete(j);
  /* the default text form names the same figures */
  assert_int_equal(run("orbit --nu 2 " VDP_SETS), 0);
  assert_non_null(strstr(out_text, "period = "));
  assert_non_null(strstr(out_text, "trivial_multiplier_error = "));
  assert_non_null(strstr(out_text, "(trivial)"));
}

/* continue: the CSV has the documented columns, one row per orbit, the
 * branch runs from A to B (EP at both ends, START inside), and every
 * period is T_vdp / w to 1e-8. */
static void continue_should_write_the_branch_csv(void **state) {
  (void)state;
  char path_buf[512];
  const char *path = support_tmp_path(path_buf, sizeof path_buf, "branch.csv");
  remove(path);
  assert_int_equal(
      run("continue --from sim --nu0 1 --nu 0.8:1.5 --out %s " VDP_SETS, path),
      0);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  char line[4096];
  assert_non_null(fgets(line, sizeof line, f));
  const char *head = "nu,period,period_s,yaw_amp,roll_amp,theta_mean,"
                     "mu_max,n_unstable,stable,label";
  assert_true(strncmp(line, head, strlen(head)) == 0);
  assert_non_null(strstr(line, "mu6_re,mu6_im"));
  size_t rows = 0, n_ep = 0, n_start = 0;
  double first = NAN, last = NAN;
  while (fgets(line, sizeof line, f) != NULL) {
    char b[64];
    double nu = atof(field(line, 0, b, sizeof b));
    double T = atof(field(line, 1, b, sizeof b));
    double Tx = T_VDP / (W_VDP * nu);
    assert_true(fabs(T - Tx) / Tx < 1e-8);
    field(line, 9, b, sizeof b); /* label */
    if (strcmp(b, "EP") == 0)
      n_ep++;
    if (strcmp(b, "START") == 0)
      n_start++;
    if (rows == 0)
      first = nu;
    last = nu;
    rows++;
  }
  fclose(f);
  assert_true(rows > 3);
  assert_int_equal(n_ep, 2);
  assert_int_equal(n_start, 1);
  assert_true(fabs(first - 0.8) < 1e-12);
  assert_true(fabs(last - 1.5) < 1e-12);
  remove(path);
}

/* continue --json on the cylinder through its first torus bifurcation:
 * the special points are objects with type, nu, period; the NS one has
 * an angle in (0, pi), and its orbit has a multiplier on the unit circle
 * (max nontrivial |mu| = 1 to 1e-6, the definition of the point). */
static void continue_json_should_list_special_points(void **state) {
  (void)state;
  char path_buf[512];
  const char *path = support_tmp_path(path_buf, sizeof path_buf, "ns.csv");
  remove(path);
  assert_int_equal(run("continue --from sim --nu0 2.45 --nu 2.4:2.6 "
                       "--direction up --out %s --json",
                       path),
                   0);
  cJSON *j = cJSON_Parse(out_text);
  assert_non_null(j);
  const cJSON *sp = cJSON_GetObjectItem(j, "special_points");
  assert_non_null(sp);
  size_t n_ns = 0;
  double ns_nu = NAN;
  for (int i = 0; i < cJSON_GetArraySize(sp); i++) {
    const cJSON *o = cJSON_GetArrayItem(sp, i);
    const cJSON *ty = cJSON_GetObjectItem(o, "type");
    assert_true(cJSON_IsString(ty));
    (void)num(o, "nu");
    (void)num(o, "period");
    if (strcmp(ty->valuestring, "NS") == 0) {
      double a = num(o, "angle");
      assert_true(a > 0.0 && a < PI);
      ns_nu = num(o, "nu");
      n_ns++;
    }
  }
  assert_true(n_ns >= 1);
  cJSON_Delete(j);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  char line[4096];
  int found = 0;
  while (fgets(line, sizeof line, f) != NULL)
    if (strstr(line, ",NS,") != NULL) {
      char b[64];
      /* the JSON's numbers are shortest round-trip, like the CSV's: the
       * same double */
      if (atof(field(line, 0, b, sizeof b)) != ns_nu)
        continue;
      double maxmu = atof(field(line, 6, b, sizeof b));
      assert_true(fabs(maxmu - 1.0) < 1e-6);
      found = 1;
    }
  fclose(f);
  assert_true(found);
  remove(path);
}

/* Bad input: exit code 2, a one-line message, no output file. */
static void bad_input_should_exit_2_without_a_file(void **state) {
  (void)state;
  char path_buf[512];
  const char *path = support_tmp_path(path_buf, sizeof path_buf, "bad.csv");
  const char *orbit_bad[] = {
      "orbit --nu 0",
      "orbit --nu -1",
      "orbit",
      "orbit --nu 1 --set aero=printed",
      "orbit --nu 1 --from nowhere",
      "orbit --nu 1 --y0 1,2",
      "orbit --nu 1 --set shoot_segments=0",
  };
  for (size_t i = 0; i < sizeof orbit_bad / sizeof *orbit_bad; i++) {
    assert_int_equal(run("%s", orbit_bad[i]), 2);
    assert_non_null(strstr(err_text, "cylstab: orbit: "));
    assert_int_equal(out_text[0], '\0');
  }
  const char *cont_bad[] = {
      "--nu0 1 --range 0.5:2",
      "--from foo --nu0 1 --range 0.5:2",
      "--from sim --range 0.5:2",
      "--from sim --nu0 3 --range 0.5:2",
      "--from sim --nu0 1 --range 2:0.5",
      "--from sim --nu0 1 --range 0:2",
      "--from sim --nu0 1 --range 0.5:2:0.1",
      "--from sim --nu0 1",
      "--from sim --nu0 1 --range 0.5:2 --direction sideways",
      "--from sim --nu0 1 --range 0.5:2 --set aero=printed",
      /* the range as --nu A:B (--range is its alias) or --velocity A:B */
      "--from sim --nu0 1 --nu 2:0.5",
      "--from sim --nu0 1 --nu 0.5:2:0.1",
      "--from sim --nu0 1 --nu 1",
      "--from sim --nu0 1 --nu 0.5:2 --range 0.5:2",
      "--from sim --nu0 1 --nu 0.5:2 --velocity 2:6",
      "--from sim --nu0 1 --velocity 6:2",
      "--from sim --nu0 3 --velocity 2:6", /* 3 > 6 m/s / 3.22 m/s */
      "--from sim --nu0 1 --velocity0 3 --nu 0.5:2",
      "--from sim --velocity0 -3 --nu 0.5:2",
  };
  for (size_t i = 0; i < sizeof cont_bad / sizeof *cont_bad; i++) {
    remove(path);
    assert_int_equal(run("continue %s --out %s", cont_bad[i], path), 2);
    assert_non_null(strstr(err_text, "cylstab: continue: "));
    assert_false(exists(path));
  }
  /* no --out at all */
  assert_int_equal(run("continue --from sim --nu0 1 --range 0.5:2"), 2);
}

/* A numerical failure is reported as such: a window too short to see the
 * orbit return gives exit code 1 and says why; nothing on stdout. */
static void failure_should_exit_1_and_say_why(void **state) {
  (void)state;
  assert_int_equal(run("orbit --nu 1 --set orbit_window=1"), 1);
  assert_non_null(strstr(err_text, "recurrence"));
  assert_int_equal(out_text[0], '\0');
  char path_buf[512];
  const char *path = support_tmp_path(path_buf, sizeof path_buf, "fail.csv");
  remove(path);
  assert_int_equal(run("continue --from sim --nu0 1 --range 0.5:2 "
                       "--set orbit_window=1 --out %s",
                       path),
                   1);
  assert_false(exists(path));
}

/* The CSV does not depend on the number of BLAS/OpenMP threads (the
 * tangent's linear solve is written out; the multipliers are of a 6 x 6
 * matrix): byte-identical on 1 and 2 threads. */
static void csv_should_not_depend_on_threads(void **state) {
  (void)state;
  char a_buf[512], b_buf[512];
  const char *a = support_tmp_path(a_buf, sizeof a_buf, "t1.csv"),
             *b = support_tmp_path(b_buf, sizeof b_buf, "t2.csv");
  char cmd[1024];
  for (int th = 1; th <= 2; th++) {
    snprintf(cmd, sizeof cmd,
             "OPENBLAS_NUM_THREADS=%d OMP_NUM_THREADS=%d %s continue --from "
             "sim --nu0 1 --nu 0.9:1.2 --out %s >/dev/null 2>&1",
             th, th, support_tool(), th == 1 ? a : b);
    assert_int_equal(system(cmd), 0);
  }
  static char ca[1 << 16], cb[1 << 16];
  support_slurp(a, ca, sizeof ca);
  support_slurp(b, cb, sizeof cb);
  assert_true(strlen(ca) > 100);
  assert_string_equal(ca, cb);
  remove(a);
  remove(b);
}

/* continue --from hopf: the branch ends on the Hopf point `cylstab hopf`
 * reports (same nu, period 2 pi / omega), and its first orbit has the
 * amplitude the normal form predicts from l1: hopf_start_amp = 0.02 rad
 * (max-norm of the deviation; here the roll angle), to 5 % (the normal
 * form is the leading order in the amplitude), period 2 pi / omega to
 * 1e-4 (the period changes at second order). */
static void continue_from_hopf_should_start_at_the_hopf_point(void **state) {
  (void)state;
  assert_int_equal(run("hopf --nu 2.7:2.9 --json"), 0);
  cJSON *hj = cJSON_Parse(out_text);
  assert_non_null(hj);
  assert_int_equal(cJSON_GetArraySize(hj), 1);
  double nu_h = num(cJSON_GetArrayItem(hj, 0), "nu");
  double T_h = 2.0 * PI / num(cJSON_GetArrayItem(hj, 0), "omega");
  cJSON_Delete(hj);
  char path_buf[512];
  const char *path = support_tmp_path(path_buf, sizeof path_buf, "hopf.csv");
  remove(path);
  assert_int_equal(run("continue --from hopf --nu0 2.8 --nu 2.7:2.9 --out "
                       "%s --json",
                       path),
                   0);
  cJSON *j = cJSON_Parse(out_text);
  assert_non_null(j);
  const cJSON *sp = cJSON_GetObjectItem(j, "special_points");
  int n_h = 0, n_start = 0;
  for (int i = 0; i < cJSON_GetArraySize(sp); i++) {
    const cJSON *o = cJSON_GetArrayItem(sp, i);
    const char *ty = cJSON_GetObjectItem(o, "type")->valuestring;
    if (strcmp(ty, "H") == 0) {
      assert_true(fabs(num(o, "nu") - nu_h) < 1e-12);
      assert_true(fabs(num(o, "period") - T_h) < 1e-9 * T_h);
      n_h++;
    } else if (strcmp(ty, "START") == 0) {
      double amp = fmax(num(o, "roll_amp"), num(o, "yaw_amp"));
      assert_true(fabs(amp - 0.02) < 0.05 * 0.02);
      assert_true(fabs(num(o, "period") - T_h) < 1e-4 * T_h);
      n_start++;
    }
  }
  assert_int_equal(n_h, 1);
  assert_int_equal(n_start, 1);
  cJSON_Delete(j);
  remove(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(orbit_json_should_have_the_documented_keys),
      cmocka_unit_test(continue_should_write_the_branch_csv),
      cmocka_unit_test(continue_json_should_list_special_points),
      cmocka_unit_test(bad_input_should_exit_2_without_a_file),
      cmocka_unit_test(failure_should_exit_1_and_say_why),
      cmocka_unit_test(csv_should_not_depend_on_threads),
      cmocka_unit_test(continue_from_hopf_should_start_at_the_hopf_point),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
