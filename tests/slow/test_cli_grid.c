/* The slow cases of test_cli_grid.c, run by `make test-slow` (CI runs
 * it): a run of LONG stopped by SIGTERM (the tool's handler) and one
 * stopped by SIGKILL (no chance to do anything, the journal may end in a
 * cut line), each resumed to the CSV of an uninterrupted run; each costs a
 * run of LONG, 15 rows long enough for the signal to arrive part-way, and
 * the reference another. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../support.h"
#include "../support_grid.h"
#include "../support_grid_stop.h"

/* The CSV of LONG run without interruption, once for both cases. */
static char dir[64], ref[128];

static int setup(void **state) {
  (void)state;
  grid_tmpdir(dir, "cli_grid_slow");
  snprintf(ref, sizeof ref, "%s/ref.csv", dir);
  char args[400];
  snprintf(args, sizeof args, LONG " --threads 2 --out %s 2>/dev/null", ref);
  return map(args) == 0 ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  grid_rmdir(dir);
  return 0;
}

static void resume_should_finish_a_terminated_run(void **state) {
  (void)state;
  grid_interrupt_and_resume(dir, ref, SIGTERM);
}

static void resume_should_finish_a_killed_run(void **state) {
  (void)state;
  grid_interrupt_and_resume(dir, ref, SIGKILL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(resume_should_finish_a_terminated_run),
      cmocka_unit_test(resume_should_finish_a_killed_run),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
