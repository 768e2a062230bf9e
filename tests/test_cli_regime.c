/* `cylstab regime` run as a program: at the paper's speeds it must give
 * what the map gives for the same start (the same computation: the map's
 * rows are the reference), with --sweep-from what the map's up sweep
 * gives, and bad input refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

static support_cli cli;

static cJSON *regime_json(const char *args) {
  assert_int_equal(support_cli_run(&cli, "regime %s --json", args), 0);
  cJSON *j = cJSON_Parse(cli.out);
  assert_non_null(j);
  return j;
}

static double cell(const char *csv, double nu, const char *col) {
  char buf[64];
  assert_int_equal(support_csv_cell(csv, nu, col, buf, sizeof buf), 0);
  return strtod(buf, NULL);
}

static void check_row(cJSON *j, const char *csv, double nu) {
  char reg[64];
  assert_int_equal(support_csv_cell(csv, nu, "regime", reg, sizeof reg), 0);
  const char *r = cJSON_GetStringValue(cJSON_GetObjectItem(j, "regime"));
  assert_non_null(r);
  print_message("nu = %g: regime %s (map %s), roll_amp %.10g (map %.10g), "
                "yaw_amp %.10g (map %.10g), roll rate %.4g 1/s at %.4g Hz\n",
                nu, r, reg, support_json_num(j, "roll_amp"),
                cell(csv, nu, "roll_amp"), support_json_num(j, "yaw_amp"),
                cell(csv, nu, "yaw_amp"), support_json_num(j, "roll_rate_amp"),
                support_json_num(j, "roll_freq_hz"));
  assert_string_equal(r, reg);
  /* the map prints 10 significant digits */
  const char *keys[3] = {"roll_amp", "yaw_amp", "mod_depth"};
  for (int k = 0; k < 3; k++) {
    double a = support_json_num(j, keys[k]), b = cell(csv, nu, keys[k]);
    assert_true(fabs(a - b) <= 1e-9 * fabs(b) + 1e-15);
  }
  /* roll frequency: the map's omega/w0 column, in Hz in the JSON */
  assert_true(fabs(support_json_num(j, "roll_freq") -
                   cell(csv, nu, "roll_freq")) < 1e-9);
}

/* From the default start, regime is the map's first speed (a cold start):
 * nu = 1.0 yaw-only, 2.28 constant-roll, 2.6 beating with the map's
 * amplitudes and depth to its 10 printed digits. */
static void regime_should_match_the_maps_rows(void **state) {
  (void)state;
  const double nus[3] = {1.0, 2.28, 2.6};
  const char *want[3] = {"yaw-only", "constant-roll", "beating"};
  for (int k = 0; k < 3; k++) {
    assert_int_equal(support_cli_run(&cli, "map --nu %g:%g:0.01 --out -",
                                     nus[k], nus[k] + 0.01),
                     0);
    char *csv = strdup(cli.out);
    assert_non_null(csv);
    char args[64];
    snprintf(args, sizeof args, "--nu %g", nus[k]);
    cJSON *j = regime_json(args);
    check_row(j, csv, nus[k]);
    assert_string_equal(cJSON_GetStringValue(cJSON_GetObjectItem(j, "regime")),
                        want[k]);
    /* rates present and positive; the beating's modulation period in s */
    assert_true(support_json_num(j, "roll_rate_amp") > 0.0);
    assert_true(support_json_num(j, "yaw_rate_amp") > 0.0);
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(j, "orbit")));
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "equilibrium_stable")));
    if (k == 2)
      assert_true(support_json_num(j, "mod_period_s") > 10.0);
    cJSON_Delete(j);
    free(csv);
  }
}

/* --sweep-from A: the end of the up sweep from A, as the map's up sweep
 * over the same speeds (the grids differ in the last bits only: 2.26 +
 * i 0.01 against 2.26 + i 0.04/4), to 1e-6 of the amplitudes. */
static void sweep_from_should_match_the_maps_up_sweep(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&cli, "map --nu 2.5:2.56:0.02 --out -"), 0);
  char *csv = strdup(cli.out);
  assert_non_null(csv);
  cJSON *j = regime_json("--nu 2.56 --sweep-from 2.5 --sweep-step 0.02");
  char reg[64];
  assert_int_equal(support_csv_cell(csv, 2.56, "regime", reg, sizeof reg), 0);
  assert_string_equal(cJSON_GetStringValue(cJSON_GetObjectItem(j, "regime")),
                      reg);
  double a = support_json_num(j, "roll_amp"), b = cell(csv, 2.56, "roll_amp");
  print_message("sweep from 2.5: %s roll_amp %.10g, map %.10g\n", reg, a, b);
  assert_true(fabs(a - b) < 1e-6 * b);
  assert_true(support_json_num(j, "sweep_from") == 2.5);
  cJSON_Delete(j);
  free(csv);
}

/* --velocity: the nu it becomes and the paper's scale; --floquet at 2.28
 * the stable orbit of the map's cross-check. */
static void velocity_and_floquet_should_be_reported(void **state) {
  (void)state;
  cJSON *j = regime_json("--velocity 7.1 --floquet");
  double nu = support_json_num(j, "nu");
  assert_true(fabs(nu - 7.1 / sqrt(9.81 * 1.06)) < 1e-12);
  assert_true(fabs(support_json_num(j, "nu_paper_scale") - 7.1 / 3.114) <
              1e-12);
  cJSON *o = cJSON_GetObjectItem(j, "orbit");
  assert_true(cJSON_IsObject(o));
  assert_true(support_json_num(o, "period") > 0.0);
  cJSON_Delete(j);
  assert_int_equal(support_cli_run(&cli, "regime --nu 2.28"), 0);
  assert_non_null(strstr(cli.out, "verdict: Constant-amplitude roll"));
  assert_non_null(strstr(cli.out, "pendulum band"));
}

static void bad_input_should_exit_2(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&cli, "regime --nu 0"), 2);
  assert_non_null(strstr(cli.err, "--nu"));
  assert_int_equal(support_cli_run(&cli, "regime --nu 1 --sweep-from -1"), 2);
  assert_non_null(strstr(cli.err, "--sweep-from"));
  assert_int_equal(support_cli_run(&cli, "regime"), 2);
  assert_int_equal(support_cli_run(&cli, "regime --nu 1 --rate-span 0"), 2);
  assert_int_equal(support_cli_run(&cli, "stability --nu 2.28"), 0);
  assert_non_null(strstr(cli.out, "cylstab regime --nu 2.28"));
}

/* A printed follow-up command asks the user's question: their --params,
 * every --set (quoted for the shell where needed) and the speed as they
 * gave it, to the last digit (2.2800000000000002 is not 2.28: the old hint
 * printed %.6g, and no --params or --set). */
static void hints_should_keep_the_question(void **state) {
  (void)state;
  FILE *f = fopen(support_cli_path(&cli, "my set.ini"), "w");
  assert_non_null(f);
  fprintf(f, "delta = 90\n");
  fclose(f);
  char ini[192];
  snprintf(ini, sizeof ini, "%s", support_cli_path(&cli, "my set.ini"));
  assert_int_equal(support_cli_run(&cli,
                                   "regime --params '%s' --set mu=1.5 "
                                   "--velocity 8.1",
                                   ini),
                   0);
  char want[512];
  snprintf(want, sizeof want,
           "`cylstab stability --params '%s' --set mu=1.5 --velocity 8.1`",
           ini);
  assert_non_null(strstr(cli.out, want));
  assert_int_equal(support_cli_run(&cli, "regime --nu 2.2800000000000002"), 0);
  assert_non_null(
      strstr(cli.out, "`cylstab stability --nu 2.2800000000000002`"));
  assert_int_equal(support_cli_run(&cli, "stability --set delta=90 --nu "
                                         "2.2800000000000002"),
                   0);
  assert_non_null(strstr(
      cli.out, "`cylstab regime --set delta=90 --nu 2.2800000000000002`."));
}

/* A verdict that hangs on a threshold prints the measured value beside
 * it: (10) beating at 2.6 says its modulation depth in % and mod_depth_min
 * (1 %), the depth the JSON's mod_depth (rounded to the two digits
 * printed); a constant roll at 2.28 says its depth is below the threshold;
 * with --set mod_depth_min=0.02 the threshold printed follows the key. */
static void verdict_should_print_the_depth_beside_its_threshold(void **state) {
  (void)state;
  cJSON *j = regime_json("--nu 2.6");
  double depth = support_json_num(j, "mod_depth");
  cJSON_Delete(j);
  assert_true(depth >= 0.01 && depth < 1.0);
  assert_int_equal(support_cli_run(&cli, "regime --nu 2.6"), 0);
  char want[160];
  snprintf(want, sizeof want,
           "its amplitude modulated by %.2g %% (beating from mod_depth_min = "
           "1 %%)",
           100.0 * depth);
  assert_non_null(strstr(cli.out, want));
  assert_non_null(strstr(cli.out, "(beating from mod_depth_min = 0.01)"));
  assert_int_equal(support_cli_run(&cli, "regime --nu 2.28"), 0);
  assert_non_null(strstr(cli.out, "(below mod_depth_min = 0.01: a constant "
                                  "amplitude)"));
  assert_int_equal(
      support_cli_run(&cli, "regime --nu 2.6 --set mod_depth_min=0.02"), 0);
  assert_non_null(strstr(cli.out, "mod_depth_min = 2 %"));
}

/* --speed-scale paper: a velocity is nu = v / 3.114 m/s, the scale of the
 * paper's figures (8.1 m/s = 2.601, where the paper saw beating), on
 * every verb that takes --velocity; the verdict names the other scale's
 * regime where it differs (8.1 m/s is nu = 2.512 with sqrt(g l) of l =
 * 1.06 m: constant roll; docs/fit.md's beating band 2.55-2.63). */
static void speed_scale_paper_should_convert_with_3114(void **state) {
  (void)state;
  cJSON *j = regime_json("--velocity 8.1 --speed-scale paper");
  assert_true(support_json_num(j, "nu") == 8.1 / 3.114);
  assert_true(support_json_num(j, "velocity_ms") == 8.1);
  assert_string_equal(cJSON_GetStringValue(cJSON_GetObjectItem(j, "regime")),
                      "beating");
  cJSON *o = cJSON_GetObjectItem(j, "other_scale");
  assert_string_equal(cJSON_GetStringValue(cJSON_GetObjectItem(o, "regime")),
                      "constant-roll");
  assert_true(fabs(support_json_num(o, "nu") - 8.1 / sqrt(9.81 * 1.06)) <
              1e-12);
  assert_non_null(
      strstr(cJSON_GetStringValue(cJSON_GetObjectItem(j, "verdict")),
             "shows constant-roll at 8.1 m/s instead"));
  cJSON_Delete(j);
  j = regime_json("--velocity 8.1");
  assert_string_equal(cJSON_GetStringValue(cJSON_GetObjectItem(j, "regime")),
                      "constant-roll");
  assert_non_null(
      strstr(cJSON_GetStringValue(cJSON_GetObjectItem(j, "verdict")),
             "paper's speed scale (v / 3.114 m/s, --speed-scale paper), nu = "
             "2.601, the model shows beating"));
  cJSON_Delete(j);
  /* 7.1 m/s: constant roll on both scales (2.202 and 2.280): no other */
  j = regime_json("--velocity 7.1");
  assert_null(strstr(cJSON_GetStringValue(cJSON_GetObjectItem(j, "verdict")),
                     "instead"));
  cJSON_Delete(j);
  /* the other verbs: the same nu */
  const char *verbs[3] = {"stability --velocity 8.1",
                          "equilibria --velocity 8.1", "params --velocity 8.1"};
  for (int k = 0; k < 3; k++) {
    assert_int_equal(
        support_cli_run(&cli, "%s --speed-scale paper --json", verbs[k]), 0);
    cJSON *v = cJSON_Parse(cli.out);
    assert_non_null(v);
    cJSON *sp = cJSON_GetObjectItem(v, "speed");
    assert_true(support_json_num(sp != NULL ? sp : v, "nu") == 8.1 / 3.114);
    cJSON_Delete(v);
  }
  assert_int_equal(support_cli_run(&cli, "hopf --velocity 4:10 --speed-scale "
                                         "paper --json"),
                   0);
  assert_non_null(strstr(cli.err, "--nu 1.2845215157353886:"));
  assert_int_equal(
      support_cli_run(&cli, "regime --velocity 8.1 --speed-scale 3.114"), 2);
  assert_non_null(strstr(cli.err, "--speed-scale '3.114': accepted: model"));
  /* only on verbs that take a velocity */
  assert_int_equal(support_cli_run(&cli, "classify --in x --speed-scale paper"),
                   2);
  assert_non_null(strstr(cli.err, "unknown option --speed-scale"));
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
      cmocka_unit_test(regime_should_match_the_maps_rows),
      cmocka_unit_test(sweep_from_should_match_the_maps_up_sweep),
      cmocka_unit_test(velocity_and_floquet_should_be_reported),
      cmocka_unit_test(bad_input_should_exit_2),
      cmocka_unit_test(hints_should_keep_the_question),
      cmocka_unit_test(verdict_should_print_the_depth_beside_its_threshold),
      cmocka_unit_test(speed_scale_paper_should_convert_with_3114),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
