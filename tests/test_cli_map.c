/* `cylstab map` run as a program: identical CSV for --threads 1 and 2, the
 * band summary on standard error, bad input rejected with exit code 2 and
 * no file written. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include <cjson/cJSON.h>
#include <math.h>

#include "support_cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static int run(const char *args) {
  char cmd[1400];
  snprintf(cmd, sizeof cmd, "%s map %s", support_tool(), args);
  int rc = system(cmd);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  assert_non_null(b);
  *len = fread(b, 1, (size_t)n, f);
  b[*len] = '\0';
  fclose(f);
  return b;
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static void threads_should_give_identical_csv(void **state) {
  (void)state;
  char args[1024], a[256], b[256], err[256];
  support_tmp_path(a, sizeof a, "t1.csv");
  support_tmp_path(b, sizeof b, "t2.csv");
  support_tmp_path(err, sizeof err, "err.txt");
  snprintf(args, sizeof args,
           "--nu 2.2:2.7:0.05 --sweep both --threads 1 --out %s 2>%s", a, err);
  assert_int_equal(run(args), 0);
  snprintf(args, sizeof args,
           "--nu 2.2:2.7:0.05 --sweep both --threads 2 --out %s 2>/dev/null",
           b);
  assert_int_equal(run(args), 0);
  size_t la = 0, lb = 0, le = 0;
  char *ca = slurp(a, &la), *cb = slurp(b, &lb), *ce = slurp(err, &le);
  assert_non_null(ca);
  assert_non_null(cb);
  assert_non_null(ce);
  const char *head = "nu,velocity_ms,sweep,regime,roll_amp,yaw_amp,mod_depth,"
                     "yaw_freq,roll_freq,valid,";
  assert_true(strncmp(ca, head, strlen(head)) == 0);
  assert_int_equal(la, lb);
  assert_memory_equal(ca, cb, la);
  /* 11 speeds, two sweeps, a header */
  size_t lines = 0;
  for (size_t i = 0; i < la; i++)
    lines += ca[i] == '\n';
  assert_int_equal(lines, 23);
  assert_non_null(strstr(ce, "up:   "));
  assert_non_null(strstr(ce, "down: "));
  assert_non_null(strstr(ce, "hysteresis"));
  free(ca);
  free(cb);
  free(ce);
  remove(a);
  remove(b);
  remove(err);
}

static void bad_input_should_exit_2_without_a_file(void **state) {
  (void)state;
  const char *bad[] = {
      "--nu 1:2:0",    /* step = 0 */
      "--nu 1:2:-0.1", /* step < 0 */
      "--nu 2:1:0.1",  /* A > B */
      "--nu 2:2:0.1",  /* A = B */
      "--nu 0:2:0.1",  /* nu = 0 */
      "--nu -1:2:0.1", /* nu < 0 */
      "--nu 1:2",      /* no step */
      "--nu 1:2:0.1 --sweep sideways",
      "--nu 1:2:0.1 --threads 0",
      "--nu 1:2:0.1 --set settle_tol=2",
      "--nu 1:2:0.1 --set settle_t_max=150", /* < 2 settle windows */
      "--nu 1:2:0.1 --brute-force 150",      /* the same for the window */
  };
  char out[256];
  support_tmp_path(out, sizeof out, "bad.csv");
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    remove(out);
    char args[1024];
    snprintf(args, sizeof args, "%s --out %s 2>/dev/null", bad[i], out);
    int rc = run(args);
    if (rc != 2)
      print_error("cylstab map %s: exit %d, expected 2\n", bad[i], rc);
    assert_int_equal(rc, 2);
    assert_false(exists(out));
  }
  assert_int_equal(run("--help >/dev/null"), 0);
}

/* --depths judges the run's settled motions again: at the run's own
 * threshold the bands are the summary's, at 0.5 (deeper than (10)'s
 * beating over 2.55-2.63 gets, 0.03-0.2) none is beating; every beating
 * band names the range of its speeds' depths, which holds the CSV's
 * mod_depth of each of those speeds and lies above the threshold. */
static void depths_should_judge_the_same_run_again(void **state) {
  (void)state;
  char csv[256], js[256], cmd[1400];
  support_tmp_path(csv, sizeof csv, "depths.csv");
  support_tmp_path(js, sizeof js, "depths.json");
  snprintf(cmd, sizeof cmd,
           "--nu 2.5:2.7:0.02 --sweep up --depths 0.01,0.5 --json --out %s "
           ">%s 2>/dev/null",
           csv, js);
  assert_int_equal(run(cmd), 0);
  size_t n = 0;
  char *text = slurp(js, &n);
  assert_non_null(text);
  cJSON *j = cJSON_Parse(text);
  assert_non_null(j);
  cJSON *sw = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "sweeps"), 0);
  cJSON *bands = cJSON_GetObjectItem(sw, "bands");
  cJSON *ds = cJSON_GetObjectItem(j, "depths");
  assert_int_equal(cJSON_GetArraySize(ds), 2);
  cJSON *at01 = cJSON_GetArrayItem(ds, 0), *at05 = cJSON_GetArrayItem(ds, 1);
  assert_true(cJSON_GetObjectItem(at01, "mod_depth_min")->valuedouble == 0.01);
  char *a = cJSON_PrintUnformatted(bands);
  char *b = cJSON_PrintUnformatted(cJSON_GetObjectItem(
      cJSON_GetArrayItem(cJSON_GetObjectItem(at01, "sweeps"), 0), "bands"));
  assert_string_equal(a, b);
  cJSON_free(a);
  cJSON_free(b);
  size_t nc = 0;
  char *rows = slurp(csv, &nc);
  assert_non_null(rows);
  int beating = 0;
  cJSON *band;
  cJSON_ArrayForEach(band, bands) {
    if (strcmp(cJSON_GetObjectItem(band, "regime")->valuestring, "beating"))
      continue;
    beating++;
    double lo = cJSON_GetObjectItem(band, "depth_min")->valuedouble;
    double hi = cJSON_GetObjectItem(band, "depth_max")->valuedouble;
    double from = cJSON_GetObjectItem(band, "nu_from")->valuedouble;
    double to = cJSON_GetObjectItem(band, "nu_to")->valuedouble;
    assert_true(lo >= 0.01 && lo <= hi);
    for (double nu = from; nu <= to + 1e-9; nu += 0.02) {
      char depth[64];
      assert_int_equal(
          support_csv_cell(rows, nu, "mod_depth", depth, sizeof depth), 0);
      double d = strtod(depth, NULL);
      assert_true(d >= lo && d <= hi);
    }
  }
  assert_true(beating > 0);
  cJSON_ArrayForEach(
      band, cJSON_GetObjectItem(
                cJSON_GetArrayItem(cJSON_GetObjectItem(at05, "sweeps"), 0),
                "bands")) {
    assert_string_not_equal(cJSON_GetObjectItem(band, "regime")->valuestring,
                            "beating");
  }
  cJSON_Delete(j);
  free(text);
  free(rows);
  remove(csv);
  remove(js);
}

/* --depths refused with exit 2 naming the option, one line, no file. */
static void bad_depths_should_exit_2_naming_the_option(void **state) {
  (void)state;
  const char *bad[] = {"''",
                       "0.05,0.01",
                       "0,0.1",
                       "1",
                       "0.1,nan",
                       "0.1,,0.2",
                       "0.1 --par Jy=0.05:0.06:0.01"};
  char out[256], err[256], cmd[1400];
  support_tmp_path(out, sizeof out, "bad_depths.csv");
  support_tmp_path(err, sizeof err, "bad_depths.err");
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    remove(out);
    snprintf(cmd, sizeof cmd, "--nu 1:1.1:0.1 --depths %s --out %s 2>%s",
             bad[i], out, err);
    int rc = run(cmd);
    if (rc != 2)
      print_error("cylstab map --depths %s: exit %d\n", bad[i], rc);
    assert_int_equal(rc, 2);
    assert_false(exists(out));
    size_t n = 0;
    char *e = slurp(err, &n);
    assert_non_null(e);
    assert_non_null(strstr(e, "--depths"));
    assert_true(n > 0 && strchr(e, '\n') == e + n - 1);
    free(e);
  }
  remove(err);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(threads_should_give_identical_csv),
      cmocka_unit_test(bad_input_should_exit_2_without_a_file),
      cmocka_unit_test(depths_should_judge_the_same_run_again),
      cmocka_unit_test(bad_depths_should_exit_2_naming_the_option),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
