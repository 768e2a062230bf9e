/* `cylstab map` run as a program: identical CSV for --threads 1 and 2, the
 * band summary on standard error, bad input rejected with exit code 2 and
 * no file written. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(threads_should_give_identical_csv),
      cmocka_unit_test(bad_input_should_exit_2_without_a_file),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
