/* bin/cylstab-mpi under mpirun (Open MPI), run as programs: rank 0 writes
 * the CSV of the serial tool byte for byte on 1, 2 and 3 ranks (3 on two
 * cores: --oversubscribe), threads per rank included; a job whose rank 1 is
 * killed (SIGKILL) or which is stopped (SIGTERM to mpirun) leaves the rows
 * done in its journal and a resume, under MPI or not, writes the CSV of an
 * uninterrupted run; bad input is refused by rank 0 alone, once, with exit
 * 2 and no file, also when only rank 0 can see it (an existing journal);
 * a row whose solver fails is reported with its rank, the others kept.
 *
 * Of the stopped jobs, the SIGKILL of rank 1 (resumed on 3 ranks) is here;
 * SIGTERM to rank 0 and to mpirun (each a job of LONG and its resume) are
 * in slow/test_cli_mpi.c, run by `make test-slow`. Needs Open MPI
 * (support_mpi.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"
#include "support_grid.h"
#include "support_mpi.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 1, 2, 3 ranks (and 2 ranks of 2 threads): the serial tool's file. */
static void mpi_ranks_should_write_the_serial_csv(void **state) {
  (void)state;
  need_mpi();
  char dir[64], ref[128], out[128], args[1200];
  grid_tmpdir(dir, "cli_mpi");
  snprintf(ref, sizeof ref, "%s/serial.csv", dir);
  snprintf(args, sizeof args, SMALL " --out %s 2>/dev/null", ref);
  assert_int_equal(serial(args), 0);
  const int ranks[] = {1, 2, 3, 2}, threads[] = {1, 1, 1, 2};
  for (int k = 0; k < 4; k++) {
    snprintf(out, sizeof out, "%s/n%d_t%d.csv", dir, ranks[k], threads[k]);
    snprintf(args, sizeof args, SMALL " --threads %d --out %s 2>%s/err",
             threads[k], out, dir);
    int rc = mpirun(ranks[k], args);
    if (rc != 0)
      print_error("mpirun -n %d: exit %d\n", ranks[k], rc);
    assert_int_equal(rc, 0);
    grid_assert_same_file(ref, out);
    char errp[128];
    snprintf(errp, sizeof errp, "%s/err", dir);
    size_t len = 0;
    char *err = grid_slurp(errp, &len);
    assert_non_null(strstr(err, "rows computed per rank"));
    /* the summary once (rank 0), not once per rank */
    const char *first = strstr(err, "Jy=0.05, mu=1.9: ");
    assert_non_null(first);
    assert_null(strstr(first + 1, "Jy=0.05, mu=1.9: "));
    free(err);
  }
  grid_rmdir(dir);
}

/* A job stopped part-way by the SIGKILL of rank 1 (mpirun then ends the
 * job; rank 0 keeps what it journaled), resumed on 3 ranks: the serial
 * file. */
static void mpi_job_stopped_should_resume_to_the_same_csv(void **state) {
  (void)state;
  need_mpi();
  char dir[64], ref[128];
  grid_tmpdir(dir, "cli_mpi");
  mpi_long_reference(dir, ref, sizeof ref);
  mpi_stop_and_resume(dir, ref, MPI_KILL_RANK1);
  grid_rmdir(dir);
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
           "OMP_THREAD_LIMIT=1 " TIMEOUT "mpirun -n 2 --oversubscribe %s map "
           SMALL " --out %s 2>%s",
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(mpi_ranks_should_write_the_serial_csv),
      cmocka_unit_test(mpi_job_stopped_should_resume_to_the_same_csv),
      cmocka_unit_test(mpi_bad_input_should_exit_2_once),
      cmocka_unit_test(mpi_failing_row_should_be_reported_with_its_rank),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
