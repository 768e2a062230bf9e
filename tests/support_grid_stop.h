/* Helpers of test_cli_grid.c and its slow cases (slow/test_cli_grid.c):
 * the grid LONG, `cylstab map ARGS`, a run of LONG stopped by a signal
 * once its journal holds two rows and resumed. Include after <cmocka.h>,
 * support.h and support_grid.h. */
#ifndef CYLSTAB_TESTS_SUPPORT_GRID_STOP_H
#define CYLSTAB_TESTS_SUPPORT_GRID_STOP_H

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A grid that takes a second or two on one thread (15 rows of 151 speeds x
 * 2 sweeps), to be interrupted by a signal part-way (after two rows: the
 * other 13 leave the test ample time to send its signal). */
#define LONG "--nu 1.5:3.0:0.01 --sweep both --par Jy=0.05:0.064:0.001"

/* `cylstab map ARGS` (a shell command line); its exit status. */
static inline int map(const char *args) {
  char cmd[1600];
  snprintf(cmd, sizeof cmd, "%s map %s", support_tool(), args);
  return grid_sh(cmd);
}

/* Stop a run of LONG with sig once its journal holds two rows; the run
 * dies of the signal (SIGTERM: after saying how far it got), leaves no
 * CSV, and keeps its journal. */
static inline void grid_interrupt(const char *dir, int sig, const char *csv) {
  char cmd[1400], journal[160];
  snprintf(journal, sizeof journal, "%s.journal", csv);
  snprintf(cmd, sizeof cmd, "%s map " LONG " --out %s 2>%s/interrupted.err",
           support_tool(), csv, dir);
  pid_t pid = grid_spawn(cmd);
  int ok = grid_wait_lines(journal, 3, pid, 60.0);
  if (!ok)
    print_error("the run ended before its journal had two rows\n");
  assert_true(ok);
  assert_int_equal(kill(pid, sig), 0);
  int status = grid_wait(pid);
  assert_true(WIFSIGNALED(status));
  assert_int_equal(WTERMSIG(status), sig);
  assert_false(grid_exists(csv));
  assert_true(grid_exists(journal));
  if (sig == SIGTERM) {
    char errp[160];
    snprintf(errp, sizeof errp, "%s/interrupted.err", dir);
    size_t len = 0;
    char *err = grid_slurp(errp, &len);
    assert_non_null(strstr(err, "interrupted (SIGTERM): "));
    assert_non_null(strstr(err, "--resume"));
    free(err);
  }
}

/* A run of LONG (into dir) interrupted by sig (SIGTERM: the tool's
 * handler; SIGKILL: no chance to do anything, the journal may end in a cut
 * line) and resumed: the CSV is ref, the one of an uninterrupted run, byte
 * for byte, and the journal is gone. Without --resume the journal is not
 * overwritten. */
static inline void grid_interrupt_and_resume(const char *dir, const char *ref,
                                             int sig) {
  char csv[128], journal[160], args[1400];
  snprintf(csv, sizeof csv, "%s/run.csv", dir);
  snprintf(journal, sizeof journal, "%s.journal", csv);
  grid_interrupt(dir, sig, csv);
  size_t kept = grid_lines(journal) - 1;
  snprintf(args, sizeof args, LONG " --out %s 2>%s/again.err", csv, dir);
  assert_int_equal(map(args), 2);
  assert_false(grid_exists(csv));
  assert_int_equal(grid_lines(journal) - 1, kept);
  snprintf(args, sizeof args,
           LONG " --resume --threads 2 --out %s 2>%s/resume.err", csv, dir);
  assert_int_equal(map(args), 0);
  grid_assert_same_file(ref, csv);
  assert_false(grid_exists(journal));
  char errp[160];
  snprintf(errp, sizeof errp, "%s/resume.err", dir);
  size_t len = 0;
  char *err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "resuming"));
  free(err);
  remove(csv);
}

#endif
