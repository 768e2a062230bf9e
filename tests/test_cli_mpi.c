/* bin/cylstab-mpi under mpirun (Open MPI), run as programs: rank 0 writes
 * the CSV of the serial tool byte for byte on 2 and 3 ranks (3 on two
 * cores: --oversubscribe); bad input is refused by rank 0 alone, once,
 * with exit 2 and no file, also when only rank 0 can see it (an existing
 * journal); a row whose solver fails is reported with its rank, the
 * others kept. `cylstab-mpi fit` on 1, 2 and 3 ranks gives the --out and
 * the JSON (but for the timings) of `cylstab fit --threads 2`. The slow cases,
 * in slow/test_cli_mpi.c (make test-slow): 1 rank, 2 ranks of 2 threads, and
 * the jobs stopped part-way (SIGKILL of rank 1, SIGTERM to rank 0, SIGTERM to
 * mpirun: each a run of LONG long enough for the signal to arrive part-way, and
 * its resume). Needs Open MPI (support_mpi.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>
#include <cmocka.h>

#include "support.h"
#include "support_grid.h"
#include "support_mpi.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 2 and 3 ranks (3 on two cores: --oversubscribe): the serial tool's
 * file (1 rank and 2 ranks of 2 threads: slow/test_cli_mpi.c). */
static void mpi_ranks_should_write_the_serial_csv(void **state) {
  (void)state;
  need_mpi();
  const int ranks[] = {2, 3}, threads[] = {1, 1};
  mpi_ranks_should_match_serial(ranks, threads, 2);
}

/* Bad input: rank 0 says it once, every rank stops, exit 2, no file; an
 * existing journal (which only rank 0 looks at) the same, without a hang;
 * a rank without a thread to compute on (OMP_THREAD_LIMIT=1) likewise. */
static void mpi_bad_input_should_exit_2_once(void **state) {
  (void)state;
  need_mpi();
  char dir[64], out[128], errp[128], args[1200];
  grid_tmpdir(dir, "cli_mpi_bad");
  snprintf(out, sizeof out, "%s/bad.csv", dir);
  snprintf(errp, sizeof errp, "%s/err", dir);
  const char *bad[] = {"--par nu=2:3:0.1",
                       "--par Jy=0.03:0.1:0.001 --set map_max_rows=10"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(args, sizeof args, "--nu 2.4:2.7:0.05 %s --out %s 2>%s", bad[i],
             out, errp);
    int rc = mpirun(2, args);
    if (rc != 2)
      print_error("%s: exit %d\n", bad[i], rc);
    assert_int_equal(rc, 2);
    assert_false(grid_exists(out));
    /* one line of ours (mpirun adds its own note on the exit code) */
    char cmd[300];
    snprintf(cmd, sizeof cmd, "test $(grep -c '^cylstab' %s) = 1", errp);
    assert_int_equal(grid_sh(cmd), 0);
  }
  /* no thread to compute with (rank 0 talks on one, computes on the
   * others): refused, and the journal of a run that did nothing removed */
  char cmd[1400], journal0[160];
  snprintf(journal0, sizeof journal0, "%s.journal", out);
  snprintf(cmd, sizeof cmd,
           "OMP_THREAD_LIMIT=1 " TIMEOUT
           "mpirun -n 2 --oversubscribe %s map " SMALL " --out %s 2>%s",
           mpi_tool(), out, errp);
  assert_int_equal(grid_sh(cmd), 2);
  assert_false(grid_exists(out));
  assert_false(grid_exists(journal0));
  size_t len0 = 0;
  char *err0 = grid_slurp(errp, &len0);
  assert_non_null(strstr(err0, "OMP_THREAD_LIMIT"));
  free(err0);
  /* a journal in the way */
  char journal[160];
  snprintf(journal, sizeof journal, "%s.journal", out);
  FILE *f = fopen(journal, "w");
  fputs("not a journal\n", f);
  fclose(f);
  snprintf(args, sizeof args, SMALL " --out %s 2>%s", out, errp);
  assert_int_equal(mpirun(2, args), 2);
  assert_false(grid_exists(out));
  size_t len = 0;
  char *err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "--resume"));
  free(err);
  snprintf(args, sizeof args, SMALL " --resume --out %s 2>%s", out, errp);
  assert_int_equal(mpirun(2, args), 2);
  err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "not a cylstab journal"));
  free(err);
  grid_rmdir(dir);
}

/* A row whose solver fails on some rank is reported with the row and the
 * rank; the rows that succeed are in the journal; exit 1, no CSV. */
static void mpi_failing_row_should_be_reported_with_its_rank(void **state) {
  (void)state;
  need_mpi();
  char dir[64], out[128], errp[128], args[1200];
  grid_tmpdir(dir, "cli_mpi_fail");
  snprintf(out, sizeof out, "%s/f.csv", dir);
  snprintf(errp, sizeof errp, "%s/err", dir);
  snprintf(args, sizeof args,
           "--nu 2.4:2.45:0.05 --set delta=1e-12 --par "
           "diverge_bound=10:1e300:5e299 --out %s 2>%s",
           out, errp);
  assert_int_equal(mpirun(2, args), 1);
  assert_false(grid_exists(out));
  size_t len = 0;
  char *err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "a row failed on rank "));
  assert_non_null(strstr(err, ": diverge_bound=5e+299: "));
  assert_non_null(strstr(err, "2 of 3 rows failed"));
  free(err);
  char journal[160];
  snprintf(journal, sizeof journal, "%s.journal", out);
  assert_int_equal(grid_lines(journal), 2); /* header and row 0 */
  grid_rmdir(dir);
}

/* The fit's JSON of path without its timings ("seconds", "seconds_fit":
 * every key starting with "seconds"). */
static cJSON *fit_json_untimed(const char *path) {
  size_t len = 0;
  char *txt = grid_slurp(path, &len);
  assert_non_null(txt);
  cJSON *j = cJSON_Parse(txt);
  free(txt);
  if (j == NULL)
    print_error("%s: not JSON\n", path);
  assert_non_null(j);
  cJSON *e = j->child;
  while (e != NULL) {
    cJSON *next = e->next;
    if (strncmp(e->string, "seconds", 7) == 0)
      cJSON_Delete(cJSON_DetachItemViaPointer(j, e));
    e = next;
  }
  assert_null(cJSON_GetObjectItemCaseSensitive(j, "seconds"));
  assert_non_null(cJSON_GetObjectItemCaseSensitive(j, "best"));
  return j;
}

#define FIT_ARGS                                                               \
  "--target analyses/calibration/paper.ini --max-evals 12 --quick "            \
  "--threads 2 --json"
#define FIT_ARGS2 "--max-evals 16 --no-profiles --threads 2 --json"

/* The fit on 1, 2 and 3 ranks: rank 0 writes the --out file of `cylstab
 * fit --threads 2` byte for byte and its JSON but for the timings (the
 * paper's target, one parameter: its 8 global and 4 polish evaluations,
 * 15 profile values, on 1, 2, 3 ranks; a target of two parameters, its
 * population of 11 and 3 polish starts, on 2 ranks; a
 * --sample of 7 points on 3), and the ranks leave no other file. */
static void mpi_fit_should_give_the_threaded_result(void **state) {
  (void)state;
  need_mpi();
  char dir[64], cmd[1600], target[128];
  grid_tmpdir(dir, "cli_mpi_fit");
  snprintf(target, sizeof target, "%s/two.ini", dir);
  FILE *f = fopen(target, "w");
  assert_non_null(f);
  fputs("[free]\ndelta = 10:400\nmu = 1:4\n\n[observed]\n"
        "edge.constant-roll.beating = 2.30\n",
        f);
  fclose(f);
  char args[3][400];
  snprintf(args[0], sizeof args[0], "%s", FIT_ARGS);
  snprintf(args[1], sizeof args[1], "--target %s " FIT_ARGS2, target);
  snprintf(args[2], sizeof args[2], "--target %s --sample 7 --threads 2 --json",
           target);
  const int ranks[3][3] = {{1, 2, 3}, {2, 0, 0}, {3, 0, 0}};
  for (int c = 0; c < 3; c++) {
    snprintf(cmd, sizeof cmd, "%s fit %s --out %s/s%d.ini >%s/s%d.json",
             support_tool(), args[c], dir, c, dir, c);
    assert_int_equal(grid_sh(cmd), 0);
    char ref_ini[128], ref_json[128];
    snprintf(ref_ini, sizeof ref_ini, "%s/s%d.ini", dir, c);
    snprintf(ref_json, sizeof ref_json, "%s/s%d.json", dir, c);
    cJSON *ref = fit_json_untimed(ref_json);
    for (int k = 0; k < 3 && ranks[c][k] > 0; k++) {
      int n = ranks[c][k];
      char out[128], js[128];
      snprintf(out, sizeof out, "%s/m%d_%d.ini", dir, c, n);
      snprintf(js, sizeof js, "%s/m%d_%d.json", dir, c, n);
      snprintf(cmd, sizeof cmd,
               TIMEOUT "mpirun -n %d --oversubscribe %s fit %s --out %s >%s "
                       "2>%s/err",
               n, mpi_tool(), args[c], out, js, dir);
      int rc = grid_sh(cmd);
      if (rc != 0)
        print_error("fit %s on %d ranks: exit %d\n", args[c], n, rc);
      assert_int_equal(rc, 0);
      grid_assert_same_file(ref_ini, out);
      cJSON *got = fit_json_untimed(js);
      if (!cJSON_Compare(ref, got, 1))
        print_error("fit %s on %d ranks: the JSON differs\n", args[c], n);
      assert_true(cJSON_Compare(ref, got, 1));
      cJSON_Delete(got);
    }
    cJSON_Delete(ref);
  }
  /* no temporary of --out left by any rank: the target, err, the 3
   * references' 2 files and the 5 runs' 2 files */
  snprintf(cmd, sizeof cmd, "test $(ls %s | wc -l) = 18", dir);
  assert_int_equal(grid_sh(cmd), 0);
  grid_rmdir(dir);
}

/* Bad input to the fit: rank 0 says it in one line, exit 2, no file. */
static void mpi_fit_bad_input_should_exit_2_once(void **state) {
  (void)state;
  need_mpi();
  char dir[64], out[128], errp[128], cmd[1600];
  grid_tmpdir(dir, "cli_mpi_fit_bad");
  snprintf(out, sizeof out, "%s/bad.ini", dir);
  snprintf(errp, sizeof errp, "%s/err", dir);
  const char *bad[] = {
      "--target analyses/calibration/paper.ini --max-evals 1",
      "--target analyses/calibration/paper.ini --quick --no-profiles",
      "--target /nonexistent/target.ini"};
  const char *says[] = {"--max-evals '1'", "--no-profiles", "--target"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(cmd, sizeof cmd,
             TIMEOUT "mpirun -n 2 --oversubscribe %s fit %s --out %s 2>%s",
             mpi_tool(), bad[i], out, errp);
    int rc = grid_sh(cmd);
    if (rc != 2)
      print_error("%s: exit %d\n", bad[i], rc);
    assert_int_equal(rc, 2);
    assert_false(grid_exists(out));
    snprintf(cmd, sizeof cmd, "test $(grep -c '^cylstab' %s) = 1", errp);
    assert_int_equal(grid_sh(cmd), 0);
    size_t len = 0;
    char *err = grid_slurp(errp, &len);
    assert_non_null(strstr(err, says[i]));
    assert_non_null(strstr(err, "cylstab: fit: "));
    free(err);
  }
  grid_rmdir(dir);
}

int main(void) {
  /* Every job here ends by itself, and five of them with a nonzero exit
   * (bad input, a failed row): mpirun then terminates the job and waits
   * odls_base_sigkill_timeout (1 s by default) before it kills ranks that
   * are still there, which none is. Without the wait: 12.5 -> 4.5 s
   * wall. Not for the slow cases (slow/test_cli_mpi.c), whose ranks are
   * stopped by signals and need the grace to remove their files. */
  setenv("OMPI_MCA_odls_base_sigkill_timeout", "0", 1);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(mpi_ranks_should_write_the_serial_csv),
      cmocka_unit_test(mpi_bad_input_should_exit_2_once),
      cmocka_unit_test(mpi_failing_row_should_be_reported_with_its_rank),
      cmocka_unit_test(mpi_fit_should_give_the_threaded_result),
      cmocka_unit_test(mpi_fit_bad_input_should_exit_2_once),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
