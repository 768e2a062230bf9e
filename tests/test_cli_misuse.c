/* The tool misused as a hostile user would: an output checked only after
 * the work, a write failure that named neither the option nor the reason,
 * empty parts of a list, options that do not apply or with values out of
 * range, implausible sensor scales, and a fit setting that reached the
 * message as NaN. Each case is a command that was accepted (or refused
 * late, or vaguely) and now is refused up front: exit 2, one line on
 * standard error naming the option and what is accepted; a write that
 * fails is exit 1 naming the option, the file and the reason, with no
 * file left. Run as a program ($CYLSTAB_BIN, default bin/cylstab). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

static support_cli cli;

static int setup(void **state) {
  (void)state;
  support_cli_init(&cli);
  /* a record of 1700 samples (the paper's files) for record and compare */
  char cmd[512];
  snprintf(cmd, sizeof cmd,
           "%s simulate --format gy521 --nu 2.28 --out %s 2>/dev/null",
           support_tool(), support_cli_path(&cli, "rec.txt"));
  return system(cmd) == 0 ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  support_cli_done(&cli);
  return 0;
}

#define W(...)                                                                 \
  (const char *const[]) { __VA_ARGS__, NULL }

/* Exit code want and exactly one line on stderr holding every word, for
 * "cylstab ARGS" (printf format); with want != 0 nothing on stdout. */
static void expect(int want, const char *const *words, const char *fmt, ...) {
  char args[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  int rc = support_cli_run(&cli, "%s", args);
  if (rc != want)
    fail_msg("exit %d (want %d) for: %s\nstderr: %s", rc, want, args, cli.err);
  for (size_t i = 0; words[i] != NULL; i++)
    if (strstr(cli.err, words[i]) == NULL)
      fail_msg("no '%s' in the message of: %s\nstderr: %s", words[i], args,
               cli.err);
  const char *nl = strchr(cli.err, '\n');
  if (nl == NULL || nl[1] != '\0')
    fail_msg("not one line on stderr for: %s\nstderr: %s", args, cli.err);
  if (want != 0 && cli.out[0] != '\0')
    fail_msg("output on stdout for: %s\nstdout: %s", args, cli.out);
}

static const char *rec(void) { return support_cli_path(&cli, "rec.txt"); }

/* curve computed the whole curve (53 s for a long NS curve) before it
 * found that --out names a directory, then exited 2 with two lines (the
 * curve's note and the refusal); fit did the same after the whole fit.
 * Now the target is refused before any work: one line. */
static void outputs_should_be_checked_before_the_work(void **state) {
  (void)state;
  expect(2, W("--out", cli.dir, "a directory"),
         "curve hopf --nu0 2.7 --par delta --range 80:100 --out %s", cli.dir);
  expect(2, W("--out", cli.dir, "a directory"),
         "fit --target analyses/calibration/paper.ini --max-evals 3 "
         "--no-profiles --quiet --out %s",
         cli.dir);
  /* compare's second output likewise, and named as itself (was --out) */
  expect(2, W("--rates-out", cli.dir, "a directory"),
         "compare --record %s --nu 2.28 --rates-out %s", rec(), cli.dir);
}

/* simulate --format gy521 on a full device said only "write error";
 * compare's --rates-out failures said "--out". Now the option, the file
 * and the reason (ENOSPC: /dev/full). */
static void write_failures_should_name_the_option_and_the_reason(void **state) {
  (void)state;
  expect(1, W("--out /dev/full: writing failed: No space left on device"),
         "simulate --format gy521 --nu 2.28 --out /dev/full");
  expect(1, W("--rates-out /dev/full: writing failed: No space left on device"),
         "compare --record %s --nu 2.28 --rates-out /dev/full", rec());
}

/* Empty parts of the lists of record (and of simulate --format gy521's
 * --axes) were skipped (strtok), so 't,,ay,az,wx,wy,wz' read six columns
 * and 'x,y,z,' three axes; the docs say empty parts are refused. */
static void list_options_should_refuse_empty_parts(void **state) {
  (void)state;
  expect(2, W("--columns 't,,ay,az,wx,wy,wz'", "part 2 is empty"),
         "record %s --nu 2.28 --columns 't,,ay,az,wx,wy,wz'", rec());
  expect(2, W("--columns ',t,ax,ay,az,wx,wy,wz'", "part 1 is empty"),
         "record %s --nu 2.28 --columns ',t,ax,ay,az,wx,wy,wz'", rec());
  expect(2, W("--axes 'x,y,z,'", "part 4 is empty"),
         "record %s --nu 2.28 --axes 'x,y,z,'", rec());
  expect(2, W("--axes 'x,,y,z'", "part 2 is empty"),
         "simulate --format gy521 --nu 2.28 --axes 'x,,y,z' --out %s",
         support_cli_path(&cli, "no.txt"));
  assert_int_equal(access(support_cli_path(&cli, "no.txt"), F_OK), -1);
}

/* Options that do not apply, or out of range, were accepted: a NaN swing
 * decay without a swing, a negative swing amplitude (the message says
 * (0, 1)), --resume of a map written to standard output (nothing to
 * resume from), a count of swing periods of 1.5, calibration options
 * without --calibrate, the gyroscope's count scale with rates in deg/s,
 * regime's sweep step without its sweep, orbit's and continue's options
 * of starts that are not run. */
static void options_that_do_not_apply_should_be_refused(void **state) {
  (void)state;
  char out[192]; /* support_cli_path's buffers are reused */
  snprintf(out, sizeof out, "%s", support_cli_path(&cli, "no.txt"));
  expect(2, W("--swing-decay", "only with --swing"),
         "simulate --format gy521 --nu 2.28 --swing-decay nan --out %s", out);
  expect(2, W("--swing-decay", "only with --swing"),
         "simulate --format gy521 --nu 2.28 --swing-decay 0.01 --out %s", out);
  expect(2, W("--swing-decay", "not a finite number"),
         "simulate --format gy521 --swing 0.1 --swing-decay nan --out %s", out);
  expect(2, W("--swing -0.1", "(0, 1)"),
         "simulate --format gy521 --swing -0.1 --out %s", out);
  assert_int_equal(access(out, F_OK), -1);
  expect(2, W("--resume", "--out -", "journal"),
         "map --nu 2.2:2.3:0.05 --par mu=1:2:0.5 --quiet --out - --resume");
  expect(2, W("--calib-periods 1.5", "whole number", "[1, 1000]"),
         "record --calibrate %s --calib-periods 1.5", rec());
  expect(2, W("--calib-periods", "only with --calibrate"),
         "record %s --nu 2.28 --calib-periods 4", rec());
  expect(2, W("--still", "not with --calibrate"),
         "record --calibrate %s --still 0:1", rec());
  expect(2, W("--gyro-scale", "only with --gyro-units counts"),
         "record %s --nu 2.28 --gyro-units deg/s --gyro-scale 131", rec());
  /* found by hand beside the fuzzer: a sweep step without the sweep, the
   * speed of a branch start that is not run (--all searches from below
   * and above), a simulation's start where none is run */
  expect(2, W("--sweep-step", "only with --sweep-from"),
         "regime --nu 2.28 --sweep-step 0.01");
  expect(2, W("--branch-nu0", "only with --from branch"),
         "orbit --nu 2.8 --branch-nu0 2.7");
  expect(2, W("--branch-nu0", "not with --all"),
         "orbit --nu 2.8 --all --branch-nu0 2.7");
  expect(2, W("--y0", "not with --from hopf"),
         "orbit --nu 2.8 --from hopf --y0 0,0,0,0,0,0.01");
  expect(2, W("--y0", "not with --from hopf"),
         "continue --from hopf --nu0 2.8 --range 2.7:2.9 --y0 "
         "0,0,0,0,0,0.01 --out %s",
         out);
  assert_int_equal(access(out, F_OK), -1);
}

/* record --gyro-scale 1e-300 printed rates of 4e302 1/s and angles of
 * 6e301 rad, exit 0. The scales are bounded by the MPU-6050's documented
 * sensitivities a factor 10 either way: gyroscope 16.4-131 counts per
 * deg/s, accelerometer 2048-16384 counts per g. */
static void sensor_scales_should_be_plausible(void **state) {
  (void)state;
  const char *const bad_gyro[] = {"1e-300", "1.6", "1311", "1e300"};
  for (size_t i = 0; i < 4; i++) {
    expect(2, W("--gyro-scale", "accepted [1.64, 1310] counts per deg/s"),
           "record %s --nu 2.28 --gyro-scale %s", rec(), bad_gyro[i]);
    expect(2, W("--gyro-scale", "accepted [1.64, 1310] counts per deg/s"),
           "simulate --format gy521 --nu 2.28 --gyro-scale %s --out %s",
           bad_gyro[i], support_cli_path(&cli, "no.txt"));
  }
  const char *const bad_accel[] = {"1e-300", "204", "163841"};
  for (size_t i = 0; i < 3; i++)
    expect(2, W("--accel-scale", "accepted [204.8, 163840] counts per g"),
           "compare --record %s --nu 2.28 --accel-scale %s", rec(),
           bad_accel[i]);
  /* the ends themselves are accepted */
  assert_int_equal(support_cli_run(&cli,
                                   "record %s --nu 2.28 --gyro-scale "
                                   "1310 --accel-scale 204.8 --json",
                                   rec()),
                   0);
}

/* [fit] edge_search = 1e308 was refused with "a sweep of nu over [-nan,
 * -nan] ... -nan speeds"; edge_tol = 1e308 met every edge, nu_scale =
 * 1e-300 gave residuals of 1e300. Each is now refused naming the key and
 * what is accepted. */
static void fit_settings_should_be_bounded_by_name(void **state) {
  (void)state;
  const char *const cases[][3] = {
      {"edge_search", "1e308", "accepted (0, 10]"},
      {"edge_exact", "1e308", "accepted (0, 10]"},
      {"edge_tol", "1e308", "accepted (0, 10]"},
      {"nu_scale", "1e-300", "accepted [1e-06, 10]"},
      {"nu_scale", "1e308", "accepted [1e-06, 10]"},
      {"amp_tol", "1e-300", "accepted [1e-06, 1)"},
  };
  const char *t = support_cli_path(&cli, "target.ini");
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    FILE *f = fopen(t, "w");
    assert_non_null(f);
    fprintf(f,
            "[free]\ndelta = 10:400\n[observed]\n"
            "edge.constant-roll.beating = 2.30\n[fit]\n%s = %s\n",
            cases[i][0], cases[i][1]);
    fclose(f);
    expect(2, W(cases[i][0], cases[i][2]),
           "fit --target %s --max-evals 3 --no-profiles --quiet", t);
    assert_null(strstr(cli.err, "nan"));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(outputs_should_be_checked_before_the_work),
      cmocka_unit_test(write_failures_should_name_the_option_and_the_reason),
      cmocka_unit_test(list_options_should_refuse_empty_parts),
      cmocka_unit_test(options_that_do_not_apply_should_be_refused),
      cmocka_unit_test(sensor_scales_should_be_plausible),
      cmocka_unit_test(fit_settings_should_be_bounded_by_name),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
