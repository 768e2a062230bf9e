/* `cylstab orbit --from branch|hopf` run as a program: at nu = 2.6 the
 * attractor is a torus (no simulation settles on an orbit: --from sim
 * fails), and the unstable constant-roll orbit inside it must be found by
 * continuation, equal to the end point of `cylstab continue` started
 * elsewhere on the same branch. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

static support_cli cli;

static double csv_last(const char *csv, const char *col) {
  /* the EP row at the upper end: the last row of the branch */
  const char *last = NULL;
  for (const char *p = strchr(csv, '\n'); p != NULL && p[1] != '\0';
       p = strchr(p + 1, '\n'))
    last = p + 1;
  assert_non_null(last);
  char buf[64];
  assert_int_equal(
      support_csv_cell(csv, strtod(last, NULL), col, buf, sizeof buf), 0);
  return strtod(buf, NULL);
}

/* --from branch: the orbit at 2.6 from the stable orbit the search finds
 * (nu = 2.5) against `continue --from sim --nu0 2.45 --range 2.45:2.6`
 * (another start, another path: the same orbit to the Newton tolerance
 * newton_tol = 1e-10 of both, asked to 1e-8). */
static void branch_should_give_the_unstable_orbit_of_continue(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&cli, "orbit --nu 2.6 --from sim"), 1);
  assert_non_null(strstr(cli.err, "recurrence"));
  assert_int_equal(support_cli_run(&cli, "orbit --nu 2.6 --from branch --json"),
                   0);
  cJSON *j = cJSON_Parse(cli.out);
  assert_non_null(j);
  assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "stable")));
  double T = support_json_num(j, "period");
  double mu = support_json_num(j, "mu_max");
  double g = support_json_num(j, "roll_amp");
  assert_true(g > 0.05); /* a constant-roll orbit */
  assert_true(support_json_num(j, "start_nu") > 0.0);
  cJSON_Delete(j);
  assert_int_equal(
      support_cli_run(&cli,
                      "continue --from sim --nu0 2.45 --range 2.45:2.6 "
                      "--direction up --out %s",
                      support_cli_path(&cli, "branch.csv")),
      0);
  char *csv = malloc(1 << 18);
  assert_non_null(csv);
  support_slurp(support_cli_path(&cli, "branch.csv"), csv, 1 << 18);
  double T_c = csv_last(csv, "period"), mu_c = csv_last(csv, "mu_max");
  print_message("orbit --from branch at 2.6: period %.15g, |mu| %.15g; "
                "continue: %.15g, %.15g (differences %.2e, %.2e)\n",
                T, mu, T_c, mu_c, fabs(T - T_c), fabs(mu - mu_c));
  assert_true(fabs(T - T_c) < 1e-8);
  assert_true(fabs(mu - mu_c) < 1e-8);
  assert_true(mu > 1.0);
  free(csv);
}

static void bad_starts_should_be_refused(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&cli, "orbit --nu 2.6 --from nowhere"), 2);
  assert_non_null(strstr(cli.err, "sim, hopf, branch"));
  assert_int_equal(
      support_cli_run(&cli, "orbit --nu 2.6 --from branch --branch-nu0 0"), 2);
  /* a speed where the simulation finds no stable orbit */
  assert_int_equal(
      support_cli_run(&cli, "orbit --nu 2.6 --from branch --branch-nu0 2.6"),
      1);
  assert_non_null(strstr(cli.err, "no stable orbit"));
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
      cmocka_unit_test(branch_should_give_the_unstable_orbit_of_continue),
      cmocka_unit_test(bad_starts_should_be_refused),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
