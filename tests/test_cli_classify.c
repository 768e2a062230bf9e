/* `cylstab classify` run as a program on CSV files written here from
 * signals with known answers (the regime and its statistics in closed
 * form), on a simulation piped into it, and on bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include "cylstab/cylinder/params.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#define PI 3.14159265358979323846

static char out_text[1 << 16], err_text[1 << 12];
/* The signal file and the captured output, in this run's temporary folder
 * (set by main). */
static char csv[512], out_file[512], err_file[512];

/* Run "cylstab classify ARGS"; stdout into out_text, stderr into
 * err_text. */
static int run(const char *fmt, ...) {
  char args[1024], cmd[1200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  snprintf(cmd, sizeof cmd, "%s classify %s", support_tool(), args);
  return support_run_captured(cmd, out_file, err_file, out_text,
                              sizeof out_text, err_text, sizeof err_text);
}

/* Write t, gamma, beta (and their derivatives when with_d) sampled every
 * dt over [0, t_end]; time column named time_col, scaled by 1/w0 when it
 * is t_s. gamma = A (1 + m sin(W t)) sin(t) e^(g t), beta = B sin(t + 0.5). */
typedef struct test_signal {
  double A, m, W, g, B;
} test_signal;

static void write_signal(const test_signal *s, double t_end, double dt,
                         int with_d, const char *time_col, double w0) {
  FILE *f = fopen(csv, "w");
  assert_non_null(f);
  fprintf(f, "%s,gamma,beta%s\n", time_col, with_d ? ",dgamma,dbeta" : "");
  long n = lround(t_end / dt);
  for (long i = 0; i <= n; i++) {
    double t = (double)i * dt;
    double env = s->A * (1.0 + s->m * sin(s->W * t)) * exp(s->g * t);
    double denv =
        s->A * exp(s->g * t) *
        (s->m * s->W * cos(s->W * t) + s->g * (1.0 + s->m * sin(s->W * t)));
    double ga = env * sin(t), dga = denv * sin(t) + env * cos(t);
    double be = s->B * sin(t + 0.5), dbe = s->B * cos(t + 0.5);
    fprintf(f, "%.17g,%.17g,%.17g", strcmp(time_col, "t_s") == 0 ? t / w0 : t,
            ga, be);
    if (with_d)
      fprintf(f, ",%.17g,%.17g", dga, dbe);
    fputc('\n', f);
  }
  fclose(f);
}

static cJSON *verdict(void) {
  assert_int_equal(run("--in %s --json", csv), 0);
  cJSON *j = cJSON_Parse(out_text);
  if (j == NULL)
    fail_msg("not JSON: %.200s", out_text);
  return j;
}

static const char *regime_of(const cJSON *j) {
  const cJSON *r = cJSON_GetObjectItemCaseSensitive(j, "regime");
  assert_true(cJSON_IsString(r));
  return r->valuestring;
}

static double window_value(const cJSON *j, const char *key) {
  const cJSON *w = cJSON_GetObjectItemCaseSensitive(j, "window");
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(w, key);
  assert_true(cJSON_IsNumber(v));
  return v->valuedouble;
}

static double default_w0(void) {
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_derived d;
  cylstab_diag diag;
  assert_int_equal(cylstab_params_derive(&p, &d, &diag), CYLSTAB_OK);
  return d.w0;
}

/* A pure sine in roll, amplitude 0.5: constant-roll, amplitude 0.5 and
 * frequency 1 rad/tau. The maxima are placed between samples (by cubic
 * Hermite interpolation with the derivatives, on the samples alone
 * without them); at 125 samples a period both place them far inside 1e-3
 * (measured: 1e-9 and 6e-9). The same series with its time in seconds
 * (t_s = tau / w0) must give the same verdict and the frequency in Hz =
 * w0 / (2 pi). */
static void sine_should_be_constant_roll_in_either_time_unit(void **state) {
  (void)state;
  test_signal s = {0.5, 0.0, 0.0, 0.0, 0.3};
  double w0 = default_w0();
  for (int k = 0; k < 3; k++) {
    write_signal(&s, 1000.0, 0.05, k != 1, k == 2 ? "t_s" : "tau", w0);
    cJSON *j = verdict();
    assert_string_equal(regime_of(j), "constant-roll");
    double a = window_value(j, "roll_amp");
    double y = window_value(j, "yaw_amp");
    double f = window_value(j, "roll_freq");
    double hz = window_value(j, "roll_freq_hz");
    print_message("case %d: roll_amp %.9g yaw_amp %.9g roll_freq %.9g (%.9g "
                  "Hz)\n",
                  k, a, y, f, hz);
    assert_true(fabs(a - 0.5) < 1e-3 * 0.5);
    assert_true(fabs(y - 0.3) < 1e-3 * 0.3);
    assert_true(fabs(f - 1.0) < 1e-3);
    assert_true(fabs(hz - w0 / (2.0 * PI)) < 1e-3 * w0 / (2.0 * PI));
    cJSON_Delete(j);
  }
}

/* The amplitude-modulated sine of the issue: envelope 0.8 (1 + 0.2 sin(W
 * t)) with a modulation period of 80 tau: beating, depth 0.2 to 1 % as the
 * issue asks. The envelope is sampled once a roll period, every 0.49 rad of
 * the modulation's phase, and 80 / (2 pi) is not a whole number, so over
 * the deciding window the samples come close to the true extremes
 * (measured: 0.19998). The modulation period to 5 %. */
static void modulated_sine_should_be_beating_with_its_depth(void **state) {
  (void)state;
  test_signal s = {0.8, 0.2, 2.0 * PI / 80.0, 0.0, 0.3};
  write_signal(&s, 3000.0, 0.05, 1, "tau", 1.0);
  cJSON *j = verdict();
  assert_string_equal(regime_of(j), "beating");
  double depth = window_value(j, "mod_depth");
  double period = window_value(j, "mod_period");
  print_message("depth %.6g, modulation period %.6g tau\n", depth, period);
  assert_true(fabs(depth - 0.2) < 0.01 * 0.2);
  assert_true(fabs(period - 80.0) < 0.05 * 80.0);
  cJSON_Delete(j);
}

/* A header written by a spreadsheet: a UTF-8 byte order mark before the
 * first name, spaces around the names, Windows line ends. */
static void spreadsheet_header_should_be_read(void **state) {
  (void)state;
  FILE *f = fopen(csv, "w");
  assert_non_null(f);
  fputs("\xEF\xBB\xBFtau , gamma , beta\r\n", f);
  for (long i = 0; i <= 20000; i++) {
    double t = 0.05 * (double)i;
    fprintf(f, "%.17g, %.17g, %.17g\r\n", t, 0.5 * sin(t), 0.3 * cos(t));
  }
  fclose(f);
  cJSON *j = verdict();
  assert_string_equal(regime_of(j), "constant-roll");
  assert_true(fabs(window_value(j, "roll_amp") - 0.5) < 1e-3 * 0.5);
  cJSON_Delete(j);
}

/* A small roll (0.01 rad, below roll_amp_min = 0.05): yaw-only. A roll
 * growing as e^(0.01 tau) from 0.01 passes diverge_bound (10 rad) after
 * ln(1000)/0.01 = 691 tau: diverged. A slow growth that never settles
 * (e^(1e-3 tau): 10 % per window, far above settle_tol) and stays bounded
 * over the record: unsettled, never a verdict from a transient. */
static void
small_growing_and_drifting_signals_should_be_told_apart(void **state) {
  (void)state;
  test_signal small = {0.01, 0.0, 0.0, 0.0, 0.3};
  write_signal(&small, 1000.0, 0.05, 1, "tau", 1.0);
  cJSON *j = verdict();
  assert_string_equal(regime_of(j), "yaw-only");
  cJSON_Delete(j);
  test_signal grow = {0.01, 0.0, 0.0, 0.01, 0.3};
  write_signal(&grow, 1000.0, 0.05, 1, "tau", 1.0);
  j = verdict();
  assert_string_equal(regime_of(j), "diverged");
  cJSON_Delete(j);
  test_signal slow = {0.1, 0.0, 0.0, 1e-3, 0.3};
  write_signal(&slow, 1000.0, 0.05, 1, "tau", 1.0);
  j = verdict();
  assert_string_equal(regime_of(j), "unsettled");
  assert_true(cJSON_IsNull(cJSON_GetObjectItemCaseSensitive(j, "settle_tau")));
  cJSON_Delete(j);
}

/* A simulation piped in: the default model at nu = 1.0 is yaw-only (the
 * issue's test point; docs/model.md section 7). The text report names it. */
static void simulation_piped_in_should_be_classified(void **state) {
  (void)state;
  char cmd[600];
  snprintf(cmd, sizeof cmd,
           "%s simulate --nu 1.0 --t-end 1500 --out - | %s classify --in -",
           support_tool(), support_tool());
  assert_int_equal(support_run_captured(cmd, out_file, err_file, out_text,
                                        sizeof out_text, err_text,
                                        sizeof err_text),
                   0);
  assert_non_null(strstr(out_text, "regime: yaw-only"));
}

/* Exit 2 and one line on stderr that contains word, nothing on stdout. */
static void expect_usage_error(const char *word, const char *fmt, ...) {
  char args[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  int rc = run("%s", args);
  size_t len = strlen(err_text);
  if (rc != 2 || len == 0 || strchr(err_text, '\n') != err_text + len - 1 ||
      strstr(err_text, word) == NULL || out_text[0] != '\0')
    fail_msg("classify %s: exit %d, stderr '%s' (want 2, one line with "
             "'%s')",
             args, rc, err_text, word);
}

static void write_text(const char *text) {
  FILE *f = fopen(csv, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static void bad_input_should_exit_2_naming_the_problem(void **state) {
  (void)state;
  expect_usage_error("--in", "");
  expect_usage_error("cannot open", "--in /nonexistent/x.csv");
  write_text("");
  expect_usage_error("empty", "--in %s", csv);
  write_text("time,roll,yaw\n0,0,0\n");
  expect_usage_error("tau", "--in %s", csv);
  write_text("tau,gamma\n0,0\n");
  expect_usage_error("beta", "--in %s", csv);
  write_text("tau,gamma,beta\n0,0,0\n1,0,x\n");
  expect_usage_error(":3: column 'beta'", "--in %s", csv);
  write_text("tau,gamma,beta\n0,0,0\n1,0\n");
  expect_usage_error(":3: no 'beta'", "--in %s", csv);
  write_text("tau,gamma,beta\n0,0,0\n2,0,0\n1,0,0\n");
  expect_usage_error("does not increase", "--in %s", csv);
  write_text("tau,gamma,beta\n0,0,0\n");
  expect_usage_error("rows", "--in %s", csv);
  write_text("tau,gamma,beta\n");
  expect_usage_error("0 rows", "--in %s", csv);
  test_signal s = {0.5, 0.0, 0.0, 0.0, 0.3};
  write_signal(&s, 150.0, 0.05, 0, "tau", 1.0);
  expect_usage_error("settle_window", "--in %s", csv);
  expect_usage_error("--time", "--in %s --time seconds", csv);
  expect_usage_error("--time t_s", "--in %s --time t_s", csv);
  expect_usage_error("roll_amp_min", "--in %s --set roll_amp_min=-1", csv);
  remove(csv);
  remove(out_file);
  remove(err_file);
}

int main(void) {
  support_tmp_path(csv, sizeof csv, "signal.csv");
  support_tmp_path(out_file, sizeof out_file, "out");
  support_tmp_path(err_file, sizeof err_file, "err");
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(sine_should_be_constant_roll_in_either_time_unit),
      cmocka_unit_test(modulated_sine_should_be_beating_with_its_depth),
      cmocka_unit_test(spreadsheet_header_should_be_read),
      cmocka_unit_test(small_growing_and_drifting_signals_should_be_told_apart),
      cmocka_unit_test(simulation_piped_in_should_be_classified),
      cmocka_unit_test(bad_input_should_exit_2_naming_the_problem),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
