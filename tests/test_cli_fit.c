/* The fit verb run as a program: bad targets (exit 2, nothing written),
 * the one line that says what no set reproduces, the best set as a
 * parameter file, the same result for --threads 1 and 2, progress on a
 * terminal only, --sample and --params. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

#include <cjson/cJSON.h>

static support_cli cli;

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static void cli_fit_should_refuse_bad_targets_writing_nothing(void **state) {
  (void)state;
  static const struct {
    const char *text, *line;
  } bad[] = {
      {"[free]\nmu = 0.2:10\n[observed]\nbeating = 2.6\nwobble = 3\n", ":5:"},
      {"[free]\nmu = 0.2:10\n[observed]\nswaying = 2.6\n", ":4:"},
      {"[free]\ndelta = -1:400\n[observed]\nbeating = 2.6\n", ":2:"},
      {"[free]\nmu = 0.2:10\n[observed]\nbeating = 0\n", ":4:"},
      {"[free]\nmu = 0.2:10\n[observed]\nedge.yaw-only.beating = 2.3\n", ":4:"},
  };
  const char *target = support_cli_path(&cli, "bad.ini");
  const char *out = support_cli_path(&cli, "never.ini");
  char t[256], o[256];
  snprintf(t, sizeof t, "%s", target);
  snprintf(o, sizeof o, "%s", out);
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    write_file(t, bad[i].text);
    assert_int_equal(support_cli_run(&cli, "fit --target %s --out %s", t, o),
                     2);
    assert_non_null(strstr(cli.err, "cylstab: fit: "));
    assert_non_null(strstr(cli.err, bad[i].line));
    assert_int_equal(access(o, F_OK), -1); /* nothing written */
    assert_int_equal(
        support_cli_run(&cli, "fit --target %s --out %s --json", t, o), 2);
    cJSON *j = cJSON_Parse(cli.out);
    assert_non_null(j);
    assert_true(support_json_num(j, "exit") == 2.0);
    cJSON_Delete(j);
    assert_int_equal(access(o, F_OK), -1);
  }
  /* a missing file, a bad option value */
  assert_int_equal(support_cli_run(&cli, "fit --target %s/none.ini", cli.dir),
                   2);
  write_file(t, "[free]\nmu = 0.2:10\n[observed]\nbeating = 2.6\n");
  assert_int_equal(support_cli_run(&cli, "fit --target %s --global nope", t),
                   2);
  assert_int_equal(support_cli_run(&cli, "fit --target %s --threads 0", t), 2);
  assert_int_equal(support_cli_run(&cli, "fit --out %s", o), 2);
}

/* Beating at 1.0 cannot be had with Jy in 0.05-0.07 (the band lies at
 * 2.1-3.1): the first line says so, exit 0, reproduced false. */
static void cli_fit_should_say_first_what_no_set_reproduces(void **state) {
  (void)state;
  char t[256];
  snprintf(t, sizeof t, "%s", support_cli_path(&cli, "unmeetable.ini"));
  write_file(t, "[free]\nJy = 0.05:0.07\n[observed]\nbeating = 1.0\n"
                "yaw-only = 0.9\n[fit]\nsweep = up\n");
  assert_int_equal(support_cli_run(&cli,
                                   "fit --target %s --max-evals 8 "
                                   "--no-profiles",
                                   t),
                   0);
  /* what was searched, not a claim about every set within the bounds */
  const char *want = "no set that reproduces beating at 1: none found in 8 "
                     "evaluations; closest: Jy = ";
  if (strncmp(cli.out, want, strlen(want)) != 0)
    print_error("stdout: %s\n", cli.out);
  assert_true(strncmp(cli.out, want, strlen(want)) == 0);
  assert_int_equal(support_cli_run(&cli,
                                   "fit --target %s --max-evals 8 "
                                   "--no-profiles --json",
                                   t),
                   0);
  cJSON *j = cJSON_Parse(cli.out);
  assert_non_null(j);
  assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "reproduced")));
  const cJSON *unmet = cJSON_GetObjectItem(j, "unmet");
  assert_int_equal(cJSON_GetArraySize(unmet), 1);
  assert_string_equal(cJSON_GetArrayItem(unmet, 0)->valuestring, "beating");
  const cJSON *obs = cJSON_GetObjectItem(j, "observations");
  assert_int_equal(cJSON_GetArraySize(obs), 2);
  const cJSON *o0 = cJSON_GetArrayItem(obs, 0);
  assert_string_equal(cJSON_GetObjectItem(o0, "key")->valuestring, "beating");
  assert_true(support_json_num(o0, "nu") == 1.0);
  assert_string_equal(cJSON_GetObjectItem(o0, "want")->valuestring, "beating");
  assert_true(cJSON_IsFalse(cJSON_GetObjectItem(o0, "ok")));
  assert_true(support_json_num(j, "evaluations") == 8.0);
  cJSON_Delete(j);
}

/* Every candidate failing was presented as a result: with delta = 1e-12
 * and diverge_bound = 1e300 every map's right-hand side fails at nu = 2.2
 * (test_cli_edges: map_failure_should_name_the_speed_once), yet fit said
 * "best: Jy = ...", exit 0, and wrote --out (so with mass = 1e-300, mu =
 * 1e300, Jy = 1e-300). Now exit 1 with the reason, no --out, also for
 * --sample; and where only some fail (mass over 1e-300:2 on a log scale:
 * the model refuses the light part, whose R passes 1e12) the JSON counts
 * them. */
static void
cli_fit_should_fail_when_no_candidate_can_be_evaluated(void **state) {
  (void)state;
  char t[256], o[256];
  snprintf(t, sizeof t, "%s", support_cli_path(&cli, "failing.ini"));
  snprintf(o, sizeof o, "%s", support_cli_path(&cli, "failing_best.ini"));
  write_file(t, "[free]\nJy = 0.05:0.07\n[observed]\nconstant-roll = 2.2\n"
                "[fit]\nsweep = up\n");
  const char *modes[] = {"--max-evals 8 --no-profiles", "--sample 4",
                         "--max-evals 8 --quick"};
  for (size_t i = 0; i < 3; i++) {
    assert_int_equal(support_cli_run(&cli,
                                     "fit --target %s %s --set delta=1e-12 "
                                     "--set diverge_bound=1e300 --out %s",
                                     t, modes[i], o),
                     1);
    assert_non_null(strstr(cli.err, "cylstab: fit: no candidate could be "
                                    "evaluated"));
    assert_non_null(strstr(cli.err, "right-hand side failed"));
    assert_string_equal(cli.out, "");
    assert_int_not_equal(access(o, F_OK), 0);
  }
  /* an observation the start (mass 2) does not meet, so that the fit does
   * not end at a misfit of 0 on its first evaluation */
  write_file(t, "[free]\nmass = 1e-300:2\n[observed]\nbeating = "
                "2.2\n[fit]\nsweep = up\n");
  assert_int_equal(support_cli_run(&cli,
                                   "fit --target %s --max-evals 8 "
                                   "--no-profiles --json",
                                   t),
                   0);
  cJSON *j = cJSON_Parse(cli.out);
  assert_non_null(j);
  double failed = support_json_num(j, "evaluations_failed");
  assert_true(failed >= 1.0 && failed < support_json_num(j, "evaluations"));
  const cJSON *first = cJSON_GetObjectItem(j, "failed_first");
  assert_true(cJSON_IsString(first));
  assert_non_null(strstr(first->valuestring, "R = rho s l/(2 m)"));
  cJSON_Delete(j);
}

/* --out: a parameter file that --params reads back to the best set. */
static void
cli_fit_should_write_the_best_set_as_a_parameter_file(void **state) {
  (void)state;
  char t[256], o[256];
  snprintf(t, sizeof t, "%s", support_cli_path(&cli, "best_target.ini"));
  snprintf(o, sizeof o, "%s", support_cli_path(&cli, "best.ini"));
  write_file(t, "[free]\nJy = 0.04:0.08\n[observed]\nconstant-roll = 2.2\n"
                "[fit]\nsweep = up\n");
  assert_int_equal(support_cli_run(&cli,
                                   "fit --target %s --max-evals 6 "
                                   "--no-profiles --json --out %s "
                                   "--set mass=2.5",
                                   t, o),
                   0);
  cJSON *j = cJSON_Parse(cli.out);
  assert_non_null(j);
  double jy = support_json_num(cJSON_GetObjectItem(j, "best"), "Jy");
  assert_true(jy >= 0.04 && jy <= 0.08);
  cJSON_Delete(j);
  assert_int_equal(support_cli_run(&cli, "params --params %s --json", o), 0);
  j = cJSON_Parse(cli.out);
  assert_non_null(j);
  const cJSON *body =
      cJSON_GetObjectItem(cJSON_GetObjectItem(j, "parameters"), "body");
  assert_true(support_json_num(body, "Jy") == jy);
  assert_true(support_json_num(body, "mass") == 2.5); /* --set kept */
  cJSON_Delete(j);
}

static void
cli_fit_should_give_the_same_result_on_one_and_two_threads(void **state) {
  (void)state;
  char t[256];
  snprintf(t, sizeof t, "%s", support_cli_path(&cli, "threads.ini"));
  write_file(t, "[free]\nJy = 0.04:0.08\nmu = 0.5:4\n[observed]\n"
                "beating = 2.36\nconstant-roll = 2.2\n");
  char best[2][512];
  for (int k = 0; k < 2; k++) {
    assert_int_equal(support_cli_run(&cli,
                                     "fit --target %s --max-evals 8 --quick "
                                     "--seed 3 --threads %d --json",
                                     t, k + 1),
                     0);
    cJSON *j = cJSON_Parse(cli.out);
    assert_non_null(j);
    char *b = cJSON_PrintUnformatted(cJSON_GetObjectItem(j, "best"));
    char *pr = cJSON_PrintUnformatted(cJSON_GetObjectItem(j, "profiles"));
    snprintf(best[k], sizeof best[k], "%s %.17g %s", b,
             support_json_num(j, "misfit"), pr);
    free(b);
    free(pr);
    cJSON_Delete(j);
  }
  assert_string_equal(best[0], best[1]);
}

/* On a terminal (script(1) gives the run one) the progress line names the
 * stage, the evaluations, the best misfit and the time left, on stderr;
 * with --quiet, and off a terminal, there is none. */
static void cli_fit_should_show_progress_on_a_terminal_only(void **state) {
  (void)state;
  if (system("command -v script >/dev/null 2>&1") != 0) {
    print_message("skipped: no script(1) to give the run a terminal\n");
    return;
  }
  char t[256], log[256], cmd[1400];
  snprintf(t, sizeof t, "%s", support_cli_path(&cli, "progress.ini"));
  snprintf(log, sizeof log, "%s", support_cli_path(&cli, "tty.log"));
  write_file(t, "[free]\nJy = 0.05:0.07\n[observed]\nconstant-roll = 2.2\n"
                "[fit]\nsweep = up\n");
  static const char *const extra[] = {"", " --quiet"};
  for (int k = 0; k < 2; k++) {
    snprintf(cmd, sizeof cmd,
             "script -qefc \"%s fit --target %s --max-evals 4 --no-profiles"
             "%s 2>&1 >/dev/null\" %s >/dev/null 2>&1",
             support_tool(), t, extra[k], log);
    assert_int_equal(system(cmd), 0);
    FILE *f = fopen(log, "r");
    assert_non_null(f);
    char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    const char *bar = strstr(buf, "cylstab: fit: global");
    if (k == 0) {
      if (bar == NULL)
        print_error("terminal: %s\n", buf);
      assert_non_null(bar);
      assert_non_null(strstr(bar, "/3")); /* 70 % of 4: the global stage */
      assert_non_null(strstr(bar, "evaluations"));
      assert_non_null(strstr(bar, "best misfit"));
      assert_non_null(strstr(bar, " left"));
    } else {
      assert_null(bar);
    }
  }
  /* off a terminal: stderr holds no progress */
  assert_int_equal(support_cli_run(&cli,
                                   "fit --target %s --max-evals 4 "
                                   "--no-profiles",
                                   t),
                   0);
  assert_null(strstr(cli.err, "evaluations"));
}

/* --sample N: N Latin-hypercube sets within the bounds, the best reported
 * like a fit (no profiles); --params gives the parameters not free. */
static void cli_fit_should_sample_and_read_params(void **state) {
  (void)state;
  char t[256], p[256];
  snprintf(t, sizeof t, "%s", support_cli_path(&cli, "sample.ini"));
  snprintf(p, sizeof p, "%s", support_cli_path(&cli, "base.ini"));
  write_file(t, "[free]\nJy = 0.05:0.07\n[observed]\nconstant-roll = 2.2\n"
                "[fit]\nsweep = up\n");
  write_file(p, "[body]\nmass = 2.5\n");
  assert_int_equal(
      support_cli_run(&cli,
                      "fit --target %s --params %s --sample 5 --json "
                      "--out %s",
                      t, p, support_cli_path(&cli, "sampled.ini")),
      0);
  cJSON *j = cJSON_Parse(cli.out);
  assert_non_null(j);
  assert_true(support_json_num(j, "evaluations") == 5.0);
  assert_true(support_json_num(j, "sample") == 5.0);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "profiles")), 0);
  double jy = support_json_num(cJSON_GetObjectItem(j, "best"), "Jy");
  assert_true(jy >= 0.05 && jy <= 0.07);
  cJSON_Delete(j);
  assert_int_equal(support_cli_run(&cli, "params --params %s --json",
                                   support_cli_path(&cli, "sampled.ini")),
                   0);
  j = cJSON_Parse(cli.out);
  assert_non_null(j);
  const cJSON *body =
      cJSON_GetObjectItem(cJSON_GetObjectItem(j, "parameters"), "body");
  assert_true(support_json_num(body, "mass") == 2.5); /* from --params */
  assert_true(support_json_num(body, "Jy") == jy);
  cJSON_Delete(j);
  assert_int_equal(support_cli_run(&cli, "fit --target %s --sample 0", t), 2);
  assert_int_equal(
      support_cli_run(&cli, "fit --target %s --quick --no-profiles", t), 2);
}

static void cli_fit_help_should_name_the_edge_definition(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&cli, "fit --help"), 0);
  assert_non_null(strstr(cli.out, "Neimark-Sacker"));
  assert_non_null(strstr(cli.out, "pendulum band"));
}

static cJSON *fit_json_of(const char *name, const char *target,
                          const char *opts) {
  char t[256];
  snprintf(t, sizeof t, "%s", support_cli_path(&cli, name));
  write_file(t, target);
  assert_int_equal(support_cli_run(&cli, "fit --target %s --json %s", t, opts),
                   0);
  cJSON *j = cJSON_Parse(cli.out);
  if (j == NULL)
    print_error("stdout: %s\nstderr: %s\n", cli.out, cli.err);
  assert_non_null(j);
  return j;
}

/* A misfit of 0 meets every observation, the least a misfit can be: the
 * default set (delta = 88) shows constant roll at 2.28, so the fit of
 * delta ends at its start, one evaluation (it ran its whole budget of
 * 250); the profiles still run (15 values, one evaluation each). */
static void cli_fit_should_stop_at_a_misfit_of_0(void **state) {
  (void)state;
  cJSON *j = fit_json_of("zero.ini",
                         "[free]\ndelta = 20:400\n[observed]\n"
                         "constant-roll = 2.28\n[fit]\nsweep = up\n",
                         "");
  assert_true(support_json_num(j, "misfit") == 0.0);
  assert_true(support_json_num(j, "evaluations_fit") == 1.0);
  assert_true(support_json_num(j, "evaluations") == 16.0);
  cJSON_Delete(j);
}

/* An observation key may repeat: constant roll at 2.28 and at 2.4 (both
 * shown by the default set, docs/fit.md's band 2.2-2.55). */
static void cli_fit_should_take_a_repeated_key(void **state) {
  (void)state;
  cJSON *j = fit_json_of("rep.ini",
                         "[free]\ndelta = 20:400\n[observed]\n"
                         "constant-roll = 2.28\nconstant-roll = 2.4\n"
                         "[fit]\nsweep = up\n",
                         "--max-evals 3 --no-profiles");
  const cJSON *obs = cJSON_GetObjectItem(j, "observations");
  assert_int_equal(cJSON_GetArraySize(obs), 2);
  for (int k = 0; k < 2; k++)
    assert_true(
        cJSON_IsTrue(cJSON_GetObjectItem(cJSON_GetArrayItem(obs, k), "ok")));
  cJSON_Delete(j);
}

/* Quick profiles hold the other parameters at the best set: they can show
 * that a range is not determined, never that it is bounded. Here delta
 * and mu free, the default set (delta 88, mu 2) meets every observation:
 * the one-at-a-time profile of delta is consistent over 58-89 only (it
 * said "determined"), but re-fitting mu widens it; no profile says
 * determined or bounded, and "determined" is empty. */
static void cli_fit_quick_profiles_should_not_claim_determined(void **state) {
  (void)state;
  cJSON *j = fit_json_of("quick.ini",
                         "[free]\ndelta = 20:400\nmu = 0.5:4\n[observed]\n"
                         "constant-roll = 2.28\nbeating = 2.6\n"
                         "yaw-only = 1.0\n[fit]\nsweep = up\n",
                         "--quick --max-evals 10");
  assert_true(support_json_num(j, "misfit") == 0.0);
  const cJSON *pr = cJSON_GetObjectItem(j, "profiles");
  assert_int_equal(cJSON_GetArraySize(pr), 2);
  for (int k = 0; k < 2; k++) {
    const char *v = cJSON_GetStringValue(
        cJSON_GetObjectItem(cJSON_GetArrayItem(pr, k), "verdict"));
    print_message("quick profile %d: %s\n", k, v);
    assert_true(strcmp(v, "not profiled") == 0 ||
                strcmp(v, "not determined") == 0);
  }
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "determined")), 0);
  cJSON_Delete(j);
}

/* An amplitude is read at the observed speed: the grid of this target runs
 * 2.27, 2.29, ... (from the lowest speed, step 0.02), and roll_amp at 2.28
 * is the default set's own (0.89179 rad, regime --nu 2.28): interpolated
 * between 2.27 and 2.29 it is met to 1e-3 rad (linear interpolation over
 * 0.02: (0.02/2)^2 A''/2 ~ 1e-4 with A'' ~ 1.4 from the map's rows); read
 * at 2.27 it was 0.8779, a residual of -0.156. */
static void cli_fit_should_read_an_amplitude_at_its_speed(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&cli, "regime --nu 2.28 --json"), 0);
  cJSON *r = cJSON_Parse(cli.out);
  assert_non_null(r);
  double truth = support_json_num(r, "roll_amp");
  cJSON_Delete(r);
  char target[256];
  snprintf(target, sizeof target,
           "[free]\ndelta = 20:400\n[observed]\nconstant-roll = 2.27\n"
           "roll_amp = 2.28:%.17g\n[fit]\nsweep = up\n",
           truth);
  cJSON *j = fit_json_of("amp.ini", target, "--max-evals 2 --no-profiles");
  const cJSON *o =
      cJSON_GetArrayItem(cJSON_GetObjectItem(j, "observations"), 1);
  double got = support_json_num(o, "got");
  print_message("roll_amp at 2.28: %.6g against %.6g (%s)\n", got, truth,
                cJSON_GetStringValue(cJSON_GetObjectItem(o, "text")));
  assert_true(fabs(got - truth) < 1e-3);
  assert_non_null(strstr(cJSON_GetStringValue(cJSON_GetObjectItem(o, "text")),
                         "interpolated between nu = 2.27 and 2.29"));
  cJSON_Delete(j);
}

/* "determined" or "bounded" only when the consistent values are one
 * interval: constant roll at 2.6 with delta free is had below and above
 * the default delta = 88, which beats there (docs/fit.md: the band
 * 2.55-2.63), so the consistent values are two pieces around 88 (it said
 * "bounded below"). */
static void cli_fit_should_list_the_pieces_of_a_profile(void **state) {
  (void)state;
  cJSON *j = fit_json_of("pieces.ini",
                         "[free]\ndelta = 10:400\n[observed]\n"
                         "constant-roll = 2.6\n[fit]\nsweep = up\n",
                         "--max-evals 4");
  assert_true(support_json_num(j, "misfit") == 0.0);
  const cJSON *p = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "profiles"), 0);
  assert_string_equal(cJSON_GetStringValue(cJSON_GetObjectItem(p, "verdict")),
                      "consistent in pieces");
  /* each piece between its neighbours that are not consistent: the first
   * ends below 88, the last above it */
  const cJSON *pc = cJSON_GetObjectItem(p, "pieces");
  int np = cJSON_GetArraySize(pc);
  assert_true(np >= 2);
  for (int k = 0; k < np; k++)
    print_message(
        "piece %g .. %g\n",
        cJSON_GetArrayItem(cJSON_GetArrayItem(pc, k), 0)->valuedouble,
        cJSON_GetArrayItem(cJSON_GetArrayItem(pc, k), 1)->valuedouble);
  assert_true(cJSON_GetArrayItem(cJSON_GetArrayItem(pc, 0), 1)->valuedouble <
              88.0);
  assert_true(
      cJSON_GetArrayItem(cJSON_GetArrayItem(pc, np - 1), 1)->valuedouble >
      88.0);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "determined")), 0);
  cJSON_Delete(j);
}

int main(void) {
  support_cli_init(&cli);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(cli_fit_should_refuse_bad_targets_writing_nothing),
      cmocka_unit_test(cli_fit_should_say_first_what_no_set_reproduces),
      cmocka_unit_test(cli_fit_should_write_the_best_set_as_a_parameter_file),
      cmocka_unit_test(cli_fit_should_fail_when_no_candidate_can_be_evaluated),
      cmocka_unit_test(
          cli_fit_should_give_the_same_result_on_one_and_two_threads),
      cmocka_unit_test(cli_fit_should_show_progress_on_a_terminal_only),
      cmocka_unit_test(cli_fit_should_sample_and_read_params),
      cmocka_unit_test(cli_fit_help_should_name_the_edge_definition),
      cmocka_unit_test(cli_fit_should_stop_at_a_misfit_of_0),
      cmocka_unit_test(cli_fit_should_take_a_repeated_key),
      cmocka_unit_test(cli_fit_quick_profiles_should_not_claim_determined),
      cmocka_unit_test(cli_fit_should_read_an_amplitude_at_its_speed),
      cmocka_unit_test(cli_fit_should_list_the_pieces_of_a_profile),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  support_cli_done(&cli);
  return rc;
}
