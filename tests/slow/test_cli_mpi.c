/* The slow cases of test_cli_mpi.c, run by `make test-slow` (CI runs it):
 * rank 0 writes the serial tool's CSV on 1 rank and on 2 ranks of 2
 * threads; a job of LONG on 2 ranks stopped part-way by the SIGKILL of
 * rank 1 (mpirun then ends the job; rank 0 keeps what it journaled),
 * resumed on 3 ranks; by SIGTERM to rank 0 (it says how far it got, then
 * dies of it, and mpirun ends the job), and by SIGTERM to mpirun (which
 * passes it to the ranks; what rank 0 says then may not reach mpirun's
 * standard error, as mpirun is going down), both resumed by the serial
 * tool: each ends with the serial file. Each stopped job costs a run of
 * LONG (21 rows of 151 speeds x 2 sweeps, long enough for the signal to
 * arrive part-way on 2 ranks) and its resume. Needs Open MPI
 * (support_mpi.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../support.h"
#include "../support_grid.h"
#include "../support_mpi.h"

/* The serial file of LONG, computed once for the stopped jobs. */
static char dir[64], ref[128];

static int setup(void **state) {
  (void)state;
  grid_tmpdir(dir, "cli_mpi_slow");
  return 0;
}

static int teardown(void **state) {
  (void)state;
  grid_rmdir(dir);
  return 0;
}

static const char *reference(void) {
  if (ref[0] == '\0')
    mpi_long_reference(dir, ref, sizeof ref);
  return ref;
}

static void mpi_ranks_should_write_the_serial_csv(void **state) {
  (void)state;
  need_mpi();
  const int ranks[] = {1, 2}, threads[] = {1, 2};
  mpi_ranks_should_match_serial(ranks, threads, 2);
}

static void mpi_rank1_killed_should_resume_to_the_same_csv(void **state) {
  (void)state;
  need_mpi();
  mpi_stop_and_resume(dir, reference(), MPI_KILL_RANK1);
}

static void mpi_rank0_terminated_should_resume_to_the_same_csv(void **state) {
  (void)state;
  need_mpi();
  mpi_stop_and_resume(dir, reference(), MPI_TERM_RANK0);
}

static void mpi_mpirun_terminated_should_resume_to_the_same_csv(void **state) {
  (void)state;
  need_mpi();
  mpi_stop_and_resume(dir, reference(), MPI_TERM_MPIRUN);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(mpi_ranks_should_write_the_serial_csv),
      cmocka_unit_test(mpi_rank1_killed_should_resume_to_the_same_csv),
      cmocka_unit_test(mpi_rank0_terminated_should_resume_to_the_same_csv),
      cmocka_unit_test(mpi_mpirun_terminated_should_resume_to_the_same_csv),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
