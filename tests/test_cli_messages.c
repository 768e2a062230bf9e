/* What the tool says, run as a program: numbers without the noise of
 * their last rounding, the user's names instead of the library's (p, q),
 * a suggestion for a mistyped key, the way stability changes at an NS
 * point, the default range of `hopf` and the way out of `orbit` where the
 * simulation finds no orbit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

static support_cli cli;

static cJSON *json_of_run(void) {
  cJSON *j = cJSON_Parse(cli.out);
  if (j == NULL)
    print_error("not JSON: %s\nstderr: %s\n", cli.out, cli.err);
  assert_non_null(j);
  return j;
}

static void write_file(const char *name, const char *text) {
  FILE *f = fopen(support_cli_path(&cli, name), "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* The field k (0-based) of line `line` (1-based) of a CSV text. */
static void csv_field(const char *text, int line, int k, char *buf,
                      size_t len) {
  const char *p = text;
  for (int i = 1; i < line && p != NULL; i++) {
    p = strchr(p, '\n');
    if (p != NULL)
      p++;
  }
  assert_non_null(p);
  for (int i = 0; i < k && p != NULL; i++) {
    p = strchr(p, ',');
    if (p != NULL)
      p++;
  }
  assert_non_null(p);
  size_t n = strcspn(p, ",\n");
  assert_true(n < len);
  memcpy(buf, p, n);
  buf[n] = '\0';
}

/* A speed given in m/s comes back as given: map --velocity 3:3.2:0.1
 * wrote velocity_ms 3.000000000000001 and 3.1000000000000014 (nu = v /
 * sqrt(g l) times sqrt(g l)); a grid speed found by orbit --from branch,
 * 2.6 + 0.2, was printed 2.8000000000000003; a fit started at delta = 88
 * (the default) wrote delta = 88.00000000000003 (lo + u (hi - lo) of u =
 * (88 - lo) / (hi - lo)) and evaluated it. */
static void numbers_should_come_without_rounding_noise(void **state) {
  (void)state;
  char csv[192];
  snprintf(csv, sizeof csv, "%s", support_cli_path(&cli, "v.csv"));
  assert_int_equal(
      support_cli_run(&cli, "map --velocity 3:3.2:0.1 --out %s", csv), 0);
  static char text[1 << 16];
  support_slurp(csv, text, sizeof text);
  const char *want[3] = {"3", "3.1", "3.2"};
  for (int i = 0; i < 3; i++) {
    char f[64];
    csv_field(text, 2 + i, 1, f, sizeof f);
    assert_string_equal(f, want[i]);
  }
  assert_int_equal(support_cli_run(&cli, "orbit --nu 2.7 --from branch"), 0);
  assert_non_null(strstr(cli.out, "start at nu = 2.8;"));
  write_file("t88.ini", "[free]\ndelta = 20:400\n[observed]\n"
                        "constant-roll = 2.28\n[fit]\nsweep = up\n");
  char t[192], o[192];
  snprintf(t, sizeof t, "%s", support_cli_path(&cli, "t88.ini"));
  snprintf(o, sizeof o, "%s", support_cli_path(&cli, "best88.ini"));
  assert_int_equal(support_cli_run(&cli,
                                   "fit --target %s --max-evals 6 "
                                   "--no-profiles --json --out %s",
                                   t, o),
                   0);
  cJSON *j = json_of_run();
  /* the default set meets the observation (constant roll at 2.28):
   * misfit 0 at the start, which is the best */
  assert_true(support_json_num(j, "misfit") == 0.0);
  assert_true(support_json_num(cJSON_GetObjectItem(j, "best"), "delta") ==
              88.0);
  cJSON_Delete(j);
  support_slurp(o, text, sizeof text);
  assert_non_null(strstr(text, "\ndelta = 88\n"));
  /* a misfit in the text to 15 digits (beating at 2.7, not met by the
   * default set: 1.960000000000001 was printed), every digit in the JSON */
  write_file("t27.ini", "[free]\ndelta = 20:400\n[observed]\n"
                        "beating = 2.7\n[fit]\nsweep = up\n");
  snprintf(t, sizeof t, "%s", support_cli_path(&cli, "t27.ini"));
  assert_int_equal(support_cli_run(&cli,
                                   "fit --target %s --max-evals 4 --json "
                                   "--no-profiles",
                                   t),
                   0);
  j = json_of_run();
  double m = support_json_num(j, "misfit");
  cJSON_Delete(j);
  assert_int_equal(
      support_cli_run(&cli, "fit --target %s --max-evals 4 --no-profiles", t),
      0);
  const char *line = strstr(cli.out, "\nmisfit: ");
  assert_non_null(line);
  char num[64];
  assert_int_equal(sscanf(line + 9, "%63s", num), 1);
  char m15[64];
  snprintf(m15, sizeof m15, "%.15g", m);
  print_message("misfit %.17g printed %s\n", m, num);
  assert_string_equal(num, m15);
}

/* The library's curves and branches name their parameters p and q; the
 * tool's messages name them as the user did. */
static void messages_should_name_the_users_parameters(void **state) {
  (void)state;
  assert_int_equal(
      support_cli_run(&cli, "curve hopf --nu0 2.87 --par mu --range 1.5:2.5"),
      0);
  assert_non_null(strstr(cli.err, "left the box at (nu, mu) = ("));
  assert_null(strstr(cli.err, "(p, q)"));
  char csv[192];
  snprintf(csv, sizeof csv, "%s", support_cli_path(&cli, "b.csv"));
  assert_int_equal(support_cli_run(&cli,
                                   "continue --from hopf --nu0 2.87 --nu "
                                   "2.0:3.0 --out %s --json",
                                   csv),
                   0);
  cJSON *j = json_of_run();
  cJSON *ends = cJSON_GetObjectItem(j, "ends");
  int names = 0;
  for (int k = 0; k < cJSON_GetArraySize(ends); k++) {
    const char *r = cJSON_GetStringValue(
        cJSON_GetObjectItem(cJSON_GetArrayItem(ends, k), "reason"));
    assert_non_null(r);
    print_message("end: %s\n", r);
    assert_null(strstr(r, " p = "));
    names += strstr(r, " nu = ") != NULL;
  }
  assert_true(names >= 1);
  /* at each NS point, which way stability changes (docs/fit.md: the
   * constant roll loses stability at 2.5477 going up, regains it at
   * 2.6365 and loses it again at 2.7667) */
  const char *want[3] = {"stable below, unstable above in nu",
                         "unstable below, stable above in nu",
                         "stable below, unstable above in nu"};
  cJSON *sp = cJSON_GetObjectItem(j, "special_points");
  int ns = 0;
  for (int i = 0; i < cJSON_GetArraySize(sp); i++) {
    cJSON *o = cJSON_GetArrayItem(sp, i);
    if (strcmp(cJSON_GetStringValue(cJSON_GetObjectItem(o, "type")), "NS"))
      continue;
    const char *c =
        cJSON_GetStringValue(cJSON_GetObjectItem(o, "stability_change"));
    assert_non_null(c);
    print_message("NS at %.6g: %s\n", support_json_num(o, "nu"), c);
    assert_true(ns < 3);
    assert_non_null(strstr(c, want[ns]));
    ns++;
  }
  assert_int_equal(ns, 3);
  cJSON_Delete(j);
}

/* A mistyped key: the nearest one suggested (a transposition, a case, a
 * letter too many); nothing for a name far from every key. */
static void a_mistyped_key_should_be_suggested(void **state) {
  (void)state;
  const char *typo[4][2] = {
      {"dleta", "delta"}, {"Delta", "delta"}, {"jyy", "Jy"}, {"mu_", "mu"}};
  for (int k = 0; k < 4; k++) {
    assert_int_equal(
        support_cli_run(&cli, "regime --nu 2 --set %s=3", typo[k][0]), 2);
    char want[64];
    snprintf(want, sizeof want, "did you mean '%s'?", typo[k][1]);
    assert_non_null(strstr(cli.err, want));
  }
  assert_int_equal(support_cli_run(&cli, "regime --nu 2 --set xyzzy=3"), 2);
  assert_null(strstr(cli.err, "did you mean"));
}

/* hopf without a range scans curve_nu_min:curve_nu_max (the default
 * 0.5:3.5), the same scan as --nu 0.5:3.5; orbit at a speed with no
 * stable orbit (beating at 2.6) says how to get the orbit there. */
static void defaults_and_ways_out_should_be_given(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&cli, "hopf"), 0);
  static char a[sizeof cli.out];
  memcpy(a, cli.out, sizeof a);
  assert_non_null(strstr(cli.err, "nu in [0.5, 3.5]"));
  assert_int_equal(support_cli_run(&cli, "hopf --nu 0.5:3.5"), 0);
  assert_string_equal(a, cli.out);
  assert_int_equal(support_cli_run(&cli, "hopf --set curve_nu_max=2"), 0);
  assert_non_null(strstr(cli.err, "nu in [0.5, 2]"));
  assert_int_equal(support_cli_run(&cli, "orbit --nu 2.6 --set mu=1.5"), 1);
  assert_non_null(
      strstr(cli.err, "`cylstab orbit --set mu=1.5 --nu 2.6 --from branch`"));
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

/* The flow speed is a parameter like any other: `hopf --par nu --range
 * A:B` is the scan of `hopf --nu A:B` (the same output, byte for byte),
 * `continue --par nu --par0 Q --range A:B` the branch of `--nu0 Q --nu
 * A:B` (the same CSV and summary); --nu beside --par nu is refused naming
 * both (exit 2, one line). */
static void nu_should_be_a_parameter_like_any_other(void **state) {
  (void)state;
  static char a[1 << 18];
  assert_int_equal(support_cli_run(&cli, "hopf --nu 1:3.5"), 0);
  memcpy(a, cli.out, sizeof a);
  assert_int_equal(support_cli_run(&cli, "hopf --par nu --range 1:3.5"), 0);
  assert_string_equal(cli.out, a);
  assert_non_null(strstr(a, "2.876056445"));
  char c1[256], c2[256];
  snprintf(c1, sizeof c1, "%s", support_cli_path(&cli, "a.csv"));
  snprintf(c2, sizeof c2, "%s", support_cli_path(&cli, "b.csv"));
  assert_int_equal(support_cli_run(&cli,
                                   "continue --from sim --nu0 1 --nu 0.9:1.3 "
                                   "--out '%s'",
                                   c1),
                   0);
  memcpy(a, cli.out, sizeof a);
  assert_int_equal(support_cli_run(&cli,
                                   "continue --from sim --par nu --par0 1 "
                                   "--range 0.9:1.3 --out '%s'",
                                   c2),
                   0);
  assert_string_equal(cli.out, a);
  char cmd[700];
  snprintf(cmd, sizeof cmd, "cmp -s '%s' '%s'", c1, c2);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(support_cli_run(&cli, "hopf --par nu --nu 2 --range 1:3"),
                   2);
  assert_non_null(strstr(cli.err, "--par nu"));
  assert_non_null(strstr(cli.err, "not --nu"));
  assert_int_equal(support_cli_run(&cli,
                                   "continue --from sim --par nu --nu 2 "
                                   "--range 1:3 --out '%s'",
                                   c2),
                   2);
  assert_non_null(strstr(cli.err, "not --nu"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(numbers_should_come_without_rounding_noise),
      cmocka_unit_test(messages_should_name_the_users_parameters),
      cmocka_unit_test(a_mistyped_key_should_be_suggested),
      cmocka_unit_test(nu_should_be_a_parameter_like_any_other),
      cmocka_unit_test(defaults_and_ways_out_should_be_given),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
