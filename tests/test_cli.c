/* The command-line tool, run as a program ($CYLSTAB_BIN, default
 * bin/cylstab): every bad input is exit code 2 with a one-line message on
 * stderr that names the key or argument, and no output file (nor a
 * leftover temporary); --help on every verb; `params` output reads back. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[64];
static char out_text[1 << 16], err_text[1 << 12];

/* Run the tool with args (a shell fragment; %s in it is replaced by the
 * test folder) and return its exit status; stdout and stderr in out_text,
 * err_text. */
static int run(const char *fmt, ...) {
  char args[1024], cmd[1200], out_path[96], err_path[96];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  snprintf(cmd, sizeof cmd, "%s %s", support_tool(), args);
  snprintf(out_path, sizeof out_path, "%s/stdout", dir);
  snprintf(err_path, sizeof err_path, "%s/stderr", dir);
  int rc = support_run_captured(cmd, out_path, err_path, out_text,
                                sizeof out_text, err_text, sizeof err_text);
  assert_true(rc >= 0);
  return rc;
}

static int exists(const char *name) {
  char path[128];
  struct stat st;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return stat(path, &st) == 0;
}

/* No "*.tmp.*" file in the test folder. */
static int leftover_temporaries(void) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL)
    n += strstr(e->d_name, ".tmp.") != NULL;
  closedir(d);
  return n;
}

static void remove_out(void) {
  char path[128];
  snprintf(path, sizeof path, "%s/o.csv", dir);
  remove(path);
}

static void write_file(const char *name, const char *text) {
  char path[128];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static int setup_dir(void **state) {
  (void)state;
  snprintf(dir, sizeof dir, "/tmp/cylstab-test-cli-XXXXXX");
  return mkdtemp(dir) == NULL ? -1 : 0;
}

static int remove_dir(void **state) {
  (void)state;
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  return system(cmd) == 0 ? 0 : -1;
}

/* The simulate call every bad-input case modifies: short, valid. */
#define SIM "simulate --nu 1 --t-end 1 --out %s/o.csv"

/* Exit 2, exactly one line on stderr, "cylstab: <verb>: " and the word,
 * nothing on stdout, no o.csv and no temporary. */
static void expect_usage_error(const char *word, const char *fmt, ...) {
  char args[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  remove_out();
  int rc = run("%s", args);
  if (rc != 2)
    fail_msg("exit %d (want 2) for: %s\nstderr: %s", rc, args, err_text);
  size_t len = strlen(err_text);
  if (len == 0 || err_text[len - 1] != '\n' ||
      strchr(err_text, '\n') != err_text + len - 1)
    fail_msg("not one line on stderr for: %s\nstderr: %s", args, err_text);
  if (strncmp(err_text, "cylstab: ", 9) != 0 || strstr(err_text, word) == NULL)
    fail_msg("message does not name '%s' for: %s\nstderr: %s", word, args,
             err_text);
  assert_false(exists("o.csv"));
  assert_int_equal(leftover_temporaries(), 0);
}

static void simulate_should_reject_bad_parameters(void **state) {
  (void)state;
  expect_usage_error("'foo'", SIM " --set foo=1", dir);
  expect_usage_error("delta", SIM " --set delta=abc", dir);
  expect_usage_error("delta", SIM " --set delta=nan", dir);
  expect_usage_error("delta", SIM " --set delta=inf", dir);
  expect_usage_error("delta", SIM " --set delta=", dir);
  expect_usage_error("delta", SIM " --set delta", dir);
  expect_usage_error("mu", SIM " --set mu=1e999", dir);
  const char *positive[] = {"l", "L", "D", "mass", "Jy", "rho", "g"};
  for (size_t i = 0; i < sizeof positive / sizeof positive[0]; i++) {
    char word[32];
    snprintf(word, sizeof word, "%s = ", positive[i]);
    expect_usage_error(word, SIM " --set %s=0", dir, positive[i]);
    expect_usage_error(word, SIM " --set %s=-1", dir, positive[i]);
  }
  expect_usage_error("R = ", SIM " --set R=-0.01", dir);
  expect_usage_error("aero", SIM " --set aero=cubic", dir);
}

static void simulate_should_reject_bad_arguments(void **state) {
  (void)state;
  expect_usage_error("--nu", "simulate --nu 0 --t-end 1 --out %s/o.csv", dir);
  expect_usage_error("--nu", "simulate --nu -1 --t-end 1 --out %s/o.csv", dir);
  expect_usage_error("--nu", "simulate --nu abc --t-end 1 --out %s/o.csv", dir);
  expect_usage_error("--nu", "simulate --nu nan --t-end 1 --out %s/o.csv", dir);
  expect_usage_error("--velocity",
                     "simulate --velocity 0 --t-end 1 --out %s/o.csv", dir);
  expect_usage_error("--velocity",
                     "simulate --velocity -3 --t-end 1 --out %s/o.csv", dir);
  expect_usage_error("--velocity", SIM " --velocity 3", dir);
  expect_usage_error("--nu", "simulate --t-end 1 --out %s/o.csv", dir);
  expect_usage_error("--t-end", "simulate --nu 1 --out %s/o.csv", dir);
  expect_usage_error("--t-end", "simulate --nu 1 --t-end 0 --out %s/o.csv",
                     dir);
  expect_usage_error("--t-end", "simulate --nu 1 --t-end -5 --out %s/o.csv",
                     dir);
  expect_usage_error("--t-end", "simulate --nu 1 --out %s/o.csv --t-end", dir);
  expect_usage_error("--out", "simulate --nu 1 --t-end 1");
  expect_usage_error("--out", "simulate --nu 1 --t-end 1 --out");
  expect_usage_error("--dt-out", SIM " --dt-out 0", dir);
  expect_usage_error("--y0", SIM " --y0 1,2", dir);
  expect_usage_error("--y0", SIM " --y0 0,0,0,0,x,0", dir);
  expect_usage_error("--bogus", SIM " --bogus", dir);
  expect_usage_error("--bogus", SIM " --bogus=3", dir);
  expect_usage_error("-x", SIM " -x", dir);
  /* a flag given a value is named as such, not as a missing value */
  expect_usage_error("--help takes no value", SIM " --help=1", dir);
  expect_usage_error("--floquet takes no value",
                     "map --nu 1:1.1:0.1 --out %s/o.csv --floquet=yes", dir);
  expect_usage_error("--out needs a value", "map --nu 1:1.1:0.1 --out");
  expect_usage_error("extra", SIM " extra", dir);
}

static void simulate_should_reject_bad_parameter_files(void **state) {
  (void)state;
  write_file("wrong_section.ini", "[body]\ndelta = 100\n");
  expect_usage_error("delta", SIM " --params %s/wrong_section.ini", dir, dir);
  write_file("unknown.ini", "[damping]\nfoo = 1\n");
  expect_usage_error("foo", SIM " --params %s/unknown.ini", dir, dir);
  write_file("number.ini", "[damping]\ndelta = 8 8\n");
  expect_usage_error("delta", SIM " --params %s/number.ini", dir, dir);
  write_file("mass.ini", "[body]\nmass = 0\n");
  expect_usage_error("mass", SIM " --params %s/mass.ini", dir, dir);
  write_file("malformed.ini", "[body]\nl = 1\nthis is not a key\n");
  expect_usage_error("malformed.ini:3", SIM " --params %s/malformed.ini", dir,
                     dir);
  expect_usage_error("none.ini", SIM " --params %s/none.ini", dir, dir);
  expect_usage_error("--params", SIM " --params", dir);
}

/* A numerical failure is exit 1, and also leaves no file. */
static void simulate_should_leave_no_file_on_failure(void **state) {
  (void)state;
  remove_out();
  int rc = run(SIM " --set max_steps=1", dir);
  assert_int_equal(rc, 1);
  assert_non_null(strstr(err_text, "max_steps"));
  assert_false(exists("o.csv"));
  assert_int_equal(leftover_temporaries(), 0);
}

static void simulate_should_write_the_csv(void **state) {
  (void)state;
  int rc =
      run("simulate --nu 0.8 --t-end 1 --dt-out 0.25 --out %s/ok.csv", dir);
  if (rc != 0)
    fail_msg("%s", err_text);
  char path[128], text[4096];
  snprintf(path, sizeof path, "%s/ok.csv", dir);
  support_slurp(path, text, sizeof text);
  assert_true(strncmp(text,
                      "tau,theta,dtheta,gamma,dgamma,beta,dbeta,t_s,wx,wy,wz\n",
                      54) == 0);
  int lines = 0;
  for (const char *c = text; *c; c++)
    lines += *c == '\n';
  assert_int_equal(lines, 1 + 5); /* header, tau = 0, 0.25, ..., 1 */
  /* the default start: all zero but beta = 0.01 */
  assert_non_null(strstr(text, "\n0,0,0,0,0,0.01"));
  assert_int_equal(leftover_temporaries(), 0);
  /* --velocity in m/s is the same motion as its nu */
  assert_int_equal(run("params --velocity 6.449372062456934"), 0);
  assert_non_null(strstr(out_text, "nu = 2"));
}

/* `--set delta=120` needs no section; a given R overrides the derived
 * one; params' output is a parameter file that gives the same values. */
static void params_should_apply_overrides_and_read_back(void **state) {
  (void)state;
  assert_int_equal(run("params --set delta=120"), 0);
  assert_non_null(strstr(out_text, "\ndelta = 120\n"));
  assert_non_null(strstr(out_text, "\ndelta_eff = 160"));

  assert_int_equal(run("params --set R=0.02 --set mass=5"), 0);
  assert_non_null(strstr(out_text, "\nR = 0.02\n# ^ given"));
  assert_int_equal(run("params --set R1=0.4 --set L_over_l=0.5"), 0);
  assert_non_null(strstr(out_text, "\nR1 = 0.4\n# ^ given"));
  assert_non_null(strstr(out_text, "\nL_over_l = 0.5\n# ^ given"));
  assert_non_null(strstr(out_text, "\nk = 0.25\n"));

  const char *sets = "--set delta=120.5 --set R1=0.3 --set aero=printed "
                     "--set mass=2.125 --set rtol=1e-9 --set method=bdf "
                     "--set mu=0.1 --nu 1.7";
  assert_int_equal(run("params %s", sets), 0);
  char first[sizeof out_text];
  strcpy(first, out_text);
  write_file("back.ini", first);
  assert_int_equal(run("params --params %s/back.ini --nu 1.7", dir), 0);
  assert_string_equal(out_text, first);
  /* and the file differs from the defaults where it should */
  assert_int_equal(run("params --nu 1.7"), 0);
  assert_string_not_equal(out_text, first);

  expect_usage_error("foo", "params --set foo=1");
  expect_usage_error("--nu", "params --nu 0");
  expect_usage_error("--velocity", "params --velocity -1");
  expect_usage_error("--nu", "params --nu -1");
}

/* Ranges A:B:STEP (cli_parse_range, through the map verb): reversed,
 * empty, non-positive speeds, bad steps and unparsable parts are rejected
 * before any work, naming the argument. */
static void map_should_reject_bad_ranges(void **state) {
  (void)state;
  const char *bad[] = {"2:1:0.1", "2:2:0.1",  "0:2:0.1", "-1:2:0.1",
                       "1:2:0",   "1:2:-1",   "1:x:0.1", "1:2:0.1:3",
                       "1",       "nan:2:0.1"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
    expect_usage_error("--nu", "map --quiet --nu %s --out %s/o.csv", bad[i],
                       dir);
}

/* Every verb the tool lists answers --help with exit 0 and a usage text. */
static void help_should_work_on_every_verb(void **state) {
  (void)state;
  assert_int_equal(run("--help"), 0);
  char list[sizeof out_text];
  strcpy(list, out_text);
  const char *v = strstr(list, "verbs:\n");
  assert_non_null(v);
  int n = 0;
  char name[64];
  for (const char *line = strchr(v, '\n') + 1; *line;) {
    if (sscanf(line, " %63s", name) == 1) {
      int rc = run("%s --help", name);
      if (rc != 0 || strstr(out_text, "usage: cylstab") == NULL)
        fail_msg("%s --help: exit %d, stdout %.80s", name, rc, out_text);
      n++;
    }
    const char *nl = strchr(line, '\n');
    if (nl == NULL)
      break;
    line = nl + 1;
  }
  assert_true(n >= 2);
  assert_int_equal(run("no-such-verb"), 2);
  assert_non_null(strstr(err_text, "no-such-verb"));
  assert_int_equal(run(""), 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(simulate_should_reject_bad_parameters),
      cmocka_unit_test(simulate_should_reject_bad_arguments),
      cmocka_unit_test(simulate_should_reject_bad_parameter_files),
      cmocka_unit_test(simulate_should_leave_no_file_on_failure),
      cmocka_unit_test(simulate_should_write_the_csv),
      cmocka_unit_test(params_should_apply_overrides_and_read_back),
      cmocka_unit_test(map_should_reject_bad_ranges),
      cmocka_unit_test(help_should_work_on_every_verb),
  };
  return cmocka_run_group_tests(tests, setup_dir, remove_dir);
}
