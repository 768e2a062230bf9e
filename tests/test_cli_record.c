/* `cylstab simulate --format gy521`, `cylstab record` and `cylstab
 * compare` run as programs on synthetic GY-521 records with a known truth:
 * the model's settled motion at nu = 1.0 (yaw-only), 2.28 (constant roll)
 * and 2.6 (beating), written with a gyroscope bias of 0.05 1/s, noise of
 * sigma = 1% of the full scale (0.044 1/s) and 16-bit quantization, read
 * back and classified; the noise-free lines of the same motion (the
 * generator's --json) are the truth. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

static support_cli cli;

#define NOISY "--bias 0.05 --noise 0.044"
/* 120 s: 7059 read-outs of 0.017 s */
#define LONG_N 7059

static cJSON *json_of_run(void) {
  cJSON *j = cJSON_Parse(cli.out);
  if (j == NULL)
    print_error("not JSON: %s\nstderr: %s\n", cli.out, cli.err);
  assert_non_null(j);
  return j;
}

static const char *str(const cJSON *j, const char *key) {
  const char *s = cJSON_GetStringValue(cJSON_GetObjectItem(j, key));
  return s != NULL ? s : "";
}

/* Write a record at nu (n samples, extra options), return the truth. */
static cJSON *synth(double nu, int n, const char *name, const char *extra) {
  assert_int_equal(support_cli_run(&cli,
                                   "simulate --format gy521 --nu %g --samples "
                                   "%d %s --out %s --json",
                                   nu, n, extra, support_cli_path(&cli, name)),
                   0);
  return json_of_run();
}

static cJSON *analyse(double nu, const char *name, const char *extra) {
  assert_int_equal(support_cli_run(&cli, "record %s --nu %g %s --json",
                                   support_cli_path(&cli, name), nu, extra),
                   0);
  return json_of_run();
}

/* The tolerances: rate amplitudes to 3%, frequencies to 1%. The
 * estimator's statistical error on a line of amplitude A in white noise of
 * sigma over n samples (Hann window: noise bandwidth 1.5 bins) is about
 * sigma sqrt(3 / n) / A: 0.0009 / A at 120 s. Every line here is far above
 * that, but the roll rate at nu = 1.0 (A = 0.052 1/s, 1.2% of the full
 * scale: a forced roll of 1.4 degrees) is not: its 1-sigma error is 1.7%,
 * so it is held to 3 sigma of the estimator (5.2%), not to 3%. */
static void check_lines(const cJSON *rec, const cJSON *truth, double nu) {
  const char *amp[2] = {"roll_rate_amp", "yaw_rate_amp"};
  const char *frq[2] = {"roll_freq_hz", "yaw_freq_hz"};
  for (int k = 0; k < 2; k++) {
    double a = support_json_num(rec, amp[k]),
           t = support_json_num(truth, amp[k]);
    double f = support_json_num(rec, frq[k]),
           tf = support_json_num(truth, frq[k]);
    double stat = 3.0 * 0.044 * sqrt(3.0 / LONG_N) / t;
    double tol = fmax(0.03, stat);
    print_message("nu %g %s: %.5g vs %.5g (%.2e, tol %.3g); %s %.6g vs %.6g "
                  "(%.2e)\n",
                  nu, amp[k], a, t, a / t - 1.0, tol, frq[k], f, tf,
                  f / tf - 1.0);
    assert_true(fabs(a / t - 1.0) < tol);
    assert_true(fabs(f / tf - 1.0) < 0.01);
  }
}

static void noisy_records_should_give_the_regime_and_the_lines(void **state) {
  (void)state;
  const double nus[3] = {1.0, 2.28, 2.6};
  const char *want[3] = {"yaw-only", "constant-roll", "beating"};
  for (int k = 0; k < 3; k++) {
    char name[32];
    snprintf(name, sizeof name, "r%d.txt", k);
    cJSON *truth = synth(nus[k], LONG_N, name, NOISY);
    assert_string_equal(str(truth, "regime"), want[k]);
    cJSON *rec = analyse(nus[k], name, "");
    print_message("nu %g: record %s (depth %.4g, modulation %.4g s), model "
                  "%s\n",
                  nus[k], str(rec, "regime"),
                  support_json_num(rec, "mod_depth"),
                  support_json_num(rec, "mod_period_s"), str(truth, "regime"));
    assert_string_equal(str(rec, "regime"), want[k]);
    check_lines(rec, truth, nus[k]);
    if (k == 2) {
      /* the beating's modulation period against the model's (regime):
       * the record's envelope crossings over ~4 periods, asked to 3% */
      assert_int_equal(support_cli_run(&cli, "regime --nu 2.6 --json"), 0);
      cJSON *m = json_of_run();
      double tm = support_json_num(m, "mod_period_s");
      double tr = support_json_num(rec, "mod_period_s");
      print_message("nu 2.6 modulation: record %.5g s, model %.5g s\n", tr, tm);
      assert_true(fabs(tr / tm - 1.0) < 0.03);
      cJSON_Delete(m);
    }
    /* the bias removed: 0.05 1/s, to the record's own mean rate */
    double bx =
        cJSON_GetArrayItem(cJSON_GetObjectItem(rec, "bias"), 0)->valuedouble;
    assert_true(fabs(bx - 0.05) < 0.02);
    cJSON_Delete(rec);
    cJSON_Delete(truth);
  }
}

/* The paper's 29-s file at nu = 2.6 holds less than one period of the
 * model's 31-s modulation: undetermined, with its reason and a length. */
static void short_beating_record_should_be_undetermined(void **state) {
  (void)state;
  cJSON *truth = synth(2.6, 1700, "short.txt", NOISY);
  cJSON *rec = analyse(2.6, "short.txt", "");
  assert_string_equal(str(rec, "regime"), "undetermined");
  assert_non_null(strstr(str(rec, "reason"), "two modulation periods"));
  assert_true(support_json_num(rec, "needed_s") >= 2.0 * 28.0);
  cJSON_Delete(rec);
  cJSON_Delete(truth);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.6",
                                   support_cli_path(&cli, "short.txt")),
                   0);
  assert_non_null(strstr(cli.out, "regime: undetermined"));
  assert_non_null(strstr(cli.out, "why: "));
}

/* With 262 counts per deg/s (the MPU-6050's +-125 deg/s) the full scale is
 * 2.18 1/s, below the roll rate of 2.2 1/s at nu = 2.28: clipped, and
 * said; the sensor mounted x,-z,y and read with the same --axes gives the
 * lines of the identity mounting (the same counts, permuted). */
static void clipping_and_axes_should_be_reported(void **state) {
  (void)state;
  cJSON *t = synth(2.28, 1700, "clip.txt", "--gyro-scale 262");
  assert_true(support_json_num(t, "clipped") > 0);
  cJSON_Delete(t);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28 --gyro-scale 262",
                                   support_cli_path(&cli, "clip.txt")),
                   0);
  assert_non_null(strstr(cli.out, "CLIPPING"));
  cJSON *rec = analyse(2.28, "clip.txt", "--gyro-scale 262");
  assert_true(support_json_num(rec, "clipped") > 0);
  cJSON_Delete(rec);
  cJSON_Delete(synth(2.28, 1700, "id.txt", NOISY));
  cJSON_Delete(synth(2.28, 1700, "mounted.txt", NOISY " --axes x,-z,y"));
  cJSON *a = analyse(2.28, "id.txt", "");
  cJSON *b = analyse(2.28, "mounted.txt", "--axes x,-z,y");
  print_message("axes: roll rate %.9g vs %.9g\n",
                support_json_num(a, "roll_rate_amp"),
                support_json_num(b, "roll_rate_amp"));
  /* the noise is drawn per sensor channel: body x is the sensor's X in
   * both mountings (the same draw), body y the sensor's Y or Z (another
   * draw): the lines agree to the noise */
  assert_true(fabs(support_json_num(a, "roll_rate_amp") /
                       support_json_num(b, "roll_rate_amp") -
                   1.0) < 1e-2);
  assert_true(fabs(support_json_num(a, "yaw_freq_hz") /
                       support_json_num(b, "yaw_freq_hz") -
                   1.0) < 1e-3);
  cJSON_Delete(a);
  cJSON_Delete(b);
}

/* A zero-flow swing of 0.15 rad written with 140 counts per deg/s, read
 * as if it had the nominal 131: the calibration recovers 140 to 1%. */
static void calibration_should_recover_the_scale(void **state) {
  (void)state;
  assert_int_equal(
      support_cli_run(&cli,
                      "simulate --format gy521 --swing 0.15 --gyro-scale 140 "
                      "--noise 0.01 --accel-noise 0.002 --samples 7059 --out "
                      "%s",
                      support_cli_path(&cli, "swing.txt")),
      0);
  assert_int_equal(support_cli_run(&cli, "record --calibrate %s --json",
                                   support_cli_path(&cli, "swing.txt")),
                   0);
  cJSON *j = json_of_run();
  double c = support_json_num(j, "gyro_scale");
  print_message("calibration: %.6g counts per deg/s (true 140, %.2e), swing "
                "%.4g rad, period %.5g s\n",
                c, c / 140.0 - 1.0, support_json_num(j, "swing_amp"),
                support_json_num(j, "period_s"));
  assert_true(fabs(c / 140.0 - 1.0) < 0.01);
  /* the swing's period: 2 pi sqrt(l/g) = 2.0655 s, lengthened by the
   * amplitude (1 + Theta^2/16) */
  assert_true(fabs(support_json_num(j, "period_s") / 2.0655 - 1.0) < 0.005);
  cJSON_Delete(j);
}

static void bad_records_should_exit_2_naming_the_line(void **state) {
  (void)state;
  FILE *f = fopen(support_cli_path(&cli, "missing.txt"), "w");
  assert_non_null(f);
  fprintf(f, "t ax ay az wx wy wz\n0 1 2 3 4 5 6\n17 1 2 3 4 5\n");
  fclose(f);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 1",
                                   support_cli_path(&cli, "missing.txt")),
                   2);
  assert_non_null(strstr(cli.err, "line 3"));
  f = fopen(support_cli_path(&cli, "back.txt"), "w");
  assert_non_null(f);
  for (int i = 0; i < 30; i++)
    fprintf(f, "%d 0 0 0 %d %d 0\n", i == 20 ? 100 : 17 * i, i % 7, i % 5);
  fclose(f);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 1",
                                   support_cli_path(&cli, "back.txt")),
                   2);
  assert_non_null(strstr(cli.err, "line 21"));
  assert_non_null(strstr(cli.err, "does not increase"));
  f = fopen(support_cli_path(&cli, "zero.txt"), "w");
  assert_non_null(f);
  for (int i = 0; i < 30; i++)
    fprintf(f, "%d 0 0 0 0 0 0\n", 17 * i);
  fclose(f);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 1",
                                   support_cli_path(&cli, "zero.txt")),
                   2);
  assert_non_null(strstr(cli.err, "lines 1-30"));
  assert_non_null(strstr(cli.err, "all zero"));
  /* no such column: the columns ask for 10 fields, line 1 has 7 */
  assert_int_equal(support_cli_run(&cli,
                                   "record %s --nu 1 --columns "
                                   "t,ax,ay,az,-,-,-,wx,wy,wz",
                                   support_cli_path(&cli, "back.txt")),
                   2);
  assert_non_null(strstr(cli.err, "line 1:"));
  assert_int_equal(support_cli_run(&cli, "record %s --nu 1 --columns t,wq",
                                   support_cli_path(&cli, "back.txt")),
                   2);
  assert_non_null(strstr(cli.err, "no such column 'wq'"));
  /* the speed eq. (8) needs */
  assert_int_equal(
      support_cli_run(&cli, "record %s", support_cli_path(&cli, "back.txt")),
      2);
  assert_non_null(strstr(cli.err, "eq. (8)"));
  assert_int_equal(support_cli_run(&cli, "record %s --json",
                                   support_cli_path(&cli, "back.txt")),
                   2);
  assert_non_null(strstr(cli.out, "\"exit\": 2"));
}

/* compare: the record beside the model, ratios near 1, and the rates CSV
 * for plots/compare.gp. */
static void compare_should_put_the_record_beside_the_model(void **state) {
  (void)state;
  cJSON_Delete(synth(2.28, LONG_N, "cmp.txt", NOISY));
  assert_int_equal(support_cli_run(&cli,
                                   "compare --record %s --nu 2.28 --rates-out "
                                   "%s --json",
                                   support_cli_path(&cli, "cmp.txt"),
                                   support_cli_path(&cli, "rates.csv")),
                   0);
  cJSON *j = json_of_run();
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(j, "regime_agrees")));
  cJSON *q = cJSON_GetObjectItem(j, "ratio");
  const char *keys[4] = {"roll_rate_amp", "yaw_rate_amp", "roll_freq_hz",
                         "yaw_freq_hz"};
  for (int k = 0; k < 4; k++)
    assert_true(fabs(support_json_num(q, keys[k]) - 1.0) < 0.03);
  cJSON_Delete(j);
  char head[256];
  support_slurp(support_cli_path(&cli, "rates.csv"), head, sizeof head);
  assert_int_equal(
      strncmp(head, "t_s,wx_record,wy_record,wx_model,wy_model\n", 42), 0);
}

/* The seeded generator: the same record on every run; another seed, another
 * record; the header and the time column in ms. */
static void records_should_be_reproducible(void **state) {
  (void)state;
  static char a[1 << 17], b[1 << 17];
  const char *names[3] = {"s1.txt", "s1b.txt", "s2.txt"};
  const int seeds[3] = {1, 1, 2};
  for (int k = 0; k < 3; k++)
    assert_int_equal(support_cli_run(&cli,
                                     "simulate --format gy521 --nu 2.28 "
                                     "--samples 300 " NOISY " --seed %d "
                                     "--out %s",
                                     seeds[k],
                                     support_cli_path(&cli, names[k])),
                     0);
  support_slurp(support_cli_path(&cli, names[0]), a, sizeof a);
  support_slurp(support_cli_path(&cli, names[1]), b, sizeof b);
  assert_string_equal(a, b);
  assert_int_equal(strncmp(a, "t ax ay az wx wy wz\n0 ", 22), 0);
  assert_non_null(strstr(a, "\n17 "));
  support_slurp(support_cli_path(&cli, names[2]), b, sizeof b);
  assert_true(strcmp(a, b) != 0);
}

/* A record the test writes itself: n read-outs every dt_s seconds, the
 * time in ms (integers) or in s (time_s), a roll rate of a roll
 * roll_amp sin(2 pi f t) and a yaw rate of 0.1 rad at the same frequency
 * (counts at 131 per deg/s), the accelerometer at rest (1 g along y), wz
 * zero. */
static void write_roll(const char *name, int n, double dt_s, int time_s,
                       double roll_amp, double f) {
  FILE *fp = fopen(support_cli_path(&cli, name), "w");
  assert_non_null(fp);
  const double pi = 3.14159265358979323846, k = 131.0 * 180.0 / pi;
  fprintf(fp, "t ax ay az wx wy wz\n");
  for (int i = 0; i < n; i++) {
    double t = i * dt_s, w = 2.0 * pi * f;
    long wx = lround(roll_amp * w * cos(w * t) * k);
    long wy = lround(0.1 * w * cos(w * t + 0.5) * k);
    if (time_s)
      fprintf(fp, "%.6f 0 16384 0 %ld %ld 0\n", t, wx, wy);
    else
      fprintf(fp, "%ld 0 16384 0 %ld %ld 0\n", lround(t * 1000.0), wx, wy);
  }
  fclose(fp);
}

/* A 1 Hz roll of 0.6 rad is 2 pi / w0 = 2.065 w0 at l = 1.06 m (w0 =
 * sqrt(9.81 / 1.06) = 3.0421 1/s): off the pendulum band 0.8-1.25, the
 * roll the yaw forces, counted as yaw-only as fit counts it; compare at
 * nu = 2.28, where the model rolls at 0.468 Hz = 0.967 w0, does not
 * agree. The same roll at 0.468 Hz stays constant-roll. */
static void roll_off_the_pendulum_band_should_count_as_yaw_only(void **state) {
  (void)state;
  const double w0 = sqrt(9.81 / 1.06), pi = 3.14159265358979323846;
  write_roll("roll2w0.txt", LONG_N, 0.017, 0, 0.6, 1.0);
  cJSON *rec = analyse(2.28, "roll2w0.txt", "");
  print_message("1 Hz roll: %s (windows %s), %.5g w0, band %d\n",
                str(rec, "regime"), str(rec, "window_regime"),
                support_json_num(rec, "roll_freq_w0"),
                cJSON_IsTrue(cJSON_GetObjectItem(rec, "pendulum_band")));
  assert_string_equal(str(rec, "regime"), "yaw-only");
  assert_string_equal(str(rec, "window_regime"), "constant-roll");
  assert_true(cJSON_IsFalse(cJSON_GetObjectItem(rec, "pendulum_band")));
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(rec, "forced_roll")));
  /* the roll's frequency to the estimator's 1% */
  assert_true(fabs(support_json_num(rec, "roll_freq_w0") / (2.0 * pi / w0) -
                   1.0) < 0.01);
  cJSON_Delete(rec);
  assert_int_equal(support_cli_run(&cli, "compare --record %s --nu 2.28 --json",
                                   support_cli_path(&cli, "roll2w0.txt")),
                   0);
  cJSON *j = json_of_run();
  assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "regime_agrees")));
  assert_string_equal(str(cJSON_GetObjectItem(j, "record"), "regime"),
                      "yaw-only");
  assert_string_equal(str(cJSON_GetObjectItem(j, "model"), "regime"),
                      "constant-roll");
  cJSON_Delete(j);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28",
                                   support_cli_path(&cli, "roll2w0.txt")),
                   0);
  assert_non_null(strstr(cli.out, "regime: yaw-only"));
  assert_non_null(strstr(cli.out, "outside the pendulum band"));
  write_roll("roll1w0.txt", LONG_N, 0.017, 0, 0.6, 0.468);
  rec = analyse(2.28, "roll1w0.txt", "");
  assert_string_equal(str(rec, "regime"), "constant-roll");
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(rec, "pendulum_band")));
  cJSON_Delete(rec);
}

/* Rewrite a whitespace-separated file with its fields in the order cols
 * (0-based), the first line replaced by header, or (zero_col >= 0) with
 * one field of every data line set to 0. */
static void rewrite(const char *from, const char *to, const int *cols,
                    int ncols, const char *header, int zero_col) {
  char src[192], dst[192];
  snprintf(src, sizeof src, "%s", support_cli_path(&cli, from));
  snprintf(dst, sizeof dst, "%s", support_cli_path(&cli, to));
  FILE *in = fopen(src, "r"), *out = fopen(dst, "w");
  assert_non_null(in);
  assert_non_null(out);
  char line[512];
  int first = 1;
  while (fgets(line, sizeof line, in) != NULL) {
    if (first) {
      fprintf(out, "%s\n", header);
      first = 0;
      continue;
    }
    char *f[16], *save = NULL;
    int n = 0;
    for (char *tok = strtok_r(line, " \n", &save); tok != NULL && n < 16;
         tok = strtok_r(NULL, " \n", &save))
      f[n++] = tok;
    assert_int_equal(n, 7);
    for (int i = 0; i < ncols; i++)
      fprintf(out, "%s%s", i ? " " : "",
              cols[i] == zero_col ? "0" : f[cols[i]]);
    fprintf(out, "\n");
  }
  fclose(in);
  fclose(out);
}

/* The header's names give the columns: the record written as t wx wy wz
 * ax ay az (and as an Arduino sketch's Time GyX GyY GyZ AcX AcY AcZ)
 * reads the same counts as the original (the same lines, bit for bit);
 * unknown or repeated names are refused naming them, and --columns
 * overrides the header. */
static void header_names_should_give_the_columns(void **state) {
  (void)state;
  cJSON_Delete(synth(2.28, 1700, "hdr.txt", NOISY));
  const int gyro_first[7] = {0, 4, 5, 6, 1, 2, 3};
  rewrite("hdr.txt", "hdr_w.txt", gyro_first, 7, "t wx wy wz ax ay az", -1);
  rewrite("hdr.txt", "hdr_a.txt", gyro_first, 7, "Time GyX GyY GyZ AcX AcY AcZ",
          -1);
  rewrite("hdr.txt", "hdr_u.txt", gyro_first, 7, "t wx wy wz ax ay temp2", -1);
  rewrite("hdr.txt", "hdr_r.txt", gyro_first, 7, "t wx wx wz ax ay az", -1);
  cJSON *a = analyse(2.28, "hdr.txt", "");
  const char *names[2] = {"hdr_w.txt", "hdr_a.txt"};
  for (int k = 0; k < 2; k++) {
    cJSON *b = analyse(2.28, names[k], "");
    assert_string_equal(str(b, "columns"), "t,wx,wy,wz,ax,ay,az");
    assert_string_equal(str(b, "columns_from"), "header");
    const char *keys[3] = {"roll_rate_amp", "yaw_rate_amp", "roll_amp"};
    for (int q = 0; q < 3; q++)
      assert_true(support_json_num(a, keys[q]) == support_json_num(b, keys[q]));
    cJSON_Delete(b);
  }
  cJSON_Delete(a);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28",
                                   support_cli_path(&cli, "hdr_u.txt")),
                   2);
  assert_non_null(strstr(cli.err, "line 1"));
  assert_non_null(strstr(cli.err, "'temp2'"));
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28",
                                   support_cli_path(&cli, "hdr_r.txt")),
                   2);
  assert_non_null(strstr(cli.err, "twice: 'wx'"));
  /* --columns overrides the header */
  assert_int_equal(support_cli_run(&cli,
                                   "record %s --nu 2.28 --json --columns "
                                   "t,wx,wy,wz,ax,ay,az",
                                   support_cli_path(&cli, "hdr_r.txt")),
                   0);
  cJSON *c = json_of_run();
  assert_string_equal(str(c, "columns_from"), "--columns");
  cJSON_Delete(c);
}

/* The time unit: the paper's record (0.017 s) written in seconds and read
 * as ms has a read-out interval of 1.7e-5 s, faster than the MPU-6050's
 * 1/8000 s; one every 0.2 s read as ms (2e-4 s) puts the 0.468 Hz roll at
 * 468 Hz, far above 10 max(1, nu) w0; one in ms read as seconds has an
 * interval of 17 s, longer than half the pendulum period (1.03 s). Each
 * refused (exit 2) naming the fix; read right, each is analysed. */
static void a_wrong_time_unit_should_be_refused_naming_the_fix(void **state) {
  (void)state;
  write_roll("secs.txt", 1700, 0.017, 1, 0.6, 0.468);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28",
                                   support_cli_path(&cli, "secs.txt")),
                   2);
  assert_non_null(strstr(cli.err, "1.7e-05 s"));
  assert_non_null(strstr(cli.err, "--time-unit s"));
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28 --time-unit s",
                                   support_cli_path(&cli, "secs.txt")),
                   0);
  write_roll("secs_slow.txt", 1700, 0.2, 1, 0.6, 0.468);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28",
                                   support_cli_path(&cli, "secs_slow.txt")),
                   2);
  assert_non_null(strstr(cli.err, "468 Hz"));
  assert_non_null(strstr(cli.err, "--time-unit s"));
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28 --time-unit s",
                                   support_cli_path(&cli, "secs_slow.txt")),
                   0);
  write_roll("ms.txt", 1700, 0.017, 0, 0.6, 0.468);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28 --time-unit s",
                                   support_cli_path(&cli, "ms.txt")),
                   2);
  assert_non_null(strstr(cli.err, "--time-unit ms"));
  assert_int_equal(support_cli_run(&cli, "compare --record %s --nu 2.28",
                                   support_cli_path(&cli, "secs.txt")),
                   2);
}

/* The bias says what it is: wx's and wy's are the plain means (the 0.05
 * 1/s the generator added, to the noise); wz's is the model's estimate,
 * the plain mean beside it. With the wz channel dead (every sample 0) its
 * plain mean is 0, the estimate is not, and wz does not follow the
 * kinematics: warned; the live channel is not warned. */
static void a_dead_z_channel_should_be_warned(void **state) {
  (void)state;
  cJSON_Delete(synth(2.28, LONG_N, "live.txt", NOISY));
  const int same[7] = {0, 1, 2, 3, 4, 5, 6};
  rewrite("live.txt", "dead.txt", same, 7, "t ax ay az wx wy wz", 6);
  cJSON *live = analyse(2.28, "live.txt", "");
  cJSON *dead = analyse(2.28, "dead.txt", "");
  cJSON *removed = cJSON_GetObjectItem(live, "bias_removed");
  assert_string_equal(cJSON_GetArrayItem(removed, 0)->valuestring, "mean");
  assert_string_equal(cJSON_GetArrayItem(removed, 2)->valuestring, "model");
  cJSON *b = cJSON_GetObjectItem(live, "bias"),
        *m = cJSON_GetObjectItem(live, "bias_mean");
  assert_true(cJSON_GetArrayItem(b, 0)->valuedouble ==
              cJSON_GetArrayItem(m, 0)->valuedouble);
  /* the estimate of wz's bias finds the 0.05 added, to 0.02 as wx's */
  assert_true(fabs(cJSON_GetArrayItem(b, 2)->valuedouble - 0.05) < 0.02);
  assert_true(cJSON_IsNull(cJSON_GetObjectItem(live, "bias_warning")));
  double zd =
      cJSON_GetArrayItem(cJSON_GetObjectItem(dead, "bias"), 2)->valuedouble;
  print_message("dead wz: estimate %.4g, mean %.4g, residual %.3g; live "
                "residual %.3g\n",
                zd,
                cJSON_GetArrayItem(cJSON_GetObjectItem(dead, "bias_mean"), 2)
                    ->valuedouble,
                support_json_num(dead, "wz_residual"),
                support_json_num(live, "wz_residual"));
  assert_true(cJSON_GetArrayItem(cJSON_GetObjectItem(dead, "bias_mean"), 2)
                  ->valuedouble == 0.0);
  assert_true(fabs(zd) > 0.1);
  assert_true(cJSON_IsString(cJSON_GetObjectItem(dead, "bias_warning")));
  cJSON_Delete(live);
  cJSON_Delete(dead);
  assert_int_equal(support_cli_run(&cli, "record %s --nu 2.28",
                                   support_cli_path(&cli, "dead.txt")),
                   0);
  assert_non_null(strstr(cli.out, "WARNING: wz's bias"));
  assert_non_null(strstr(cli.out, "plain mean 0)"));
}

static int setup(void **state) {
  (void)state;
  support_cli_init(&cli);
  return 0;
}

static int teardown(void **state) {
  (void)state;
  support_cli_done(&cli);
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(noisy_records_should_give_the_regime_and_the_lines),
      cmocka_unit_test(short_beating_record_should_be_undetermined),
      cmocka_unit_test(clipping_and_axes_should_be_reported),
      cmocka_unit_test(calibration_should_recover_the_scale),
      cmocka_unit_test(bad_records_should_exit_2_naming_the_line),
      cmocka_unit_test(compare_should_put_the_record_beside_the_model),
      cmocka_unit_test(records_should_be_reproducible),
      cmocka_unit_test(roll_off_the_pendulum_band_should_count_as_yaw_only),
      cmocka_unit_test(header_names_should_give_the_columns),
      cmocka_unit_test(a_wrong_time_unit_should_be_refused_naming_the_fix),
      cmocka_unit_test(a_dead_z_channel_should_be_warned),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
