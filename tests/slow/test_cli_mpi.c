/* The slow cases of test_cli_mpi.c, run by `make test-slow` (CI runs it):
 * a job of LONG on 2 ranks stopped part-way by SIGTERM to rank 0 (it says
 * how far it got, then dies of it, and mpirun ends the job), and by
 * SIGTERM to mpirun (which passes it to the ranks; what rank 0 says then
 * may not reach mpirun's standard error, as mpirun is going down), each
 * resumed by the serial tool to the serial file. Each costs a run of LONG
 * (21 rows of 151 speeds x 2 sweeps, long enough for the signal to arrive
 * part-way on 2 ranks). Needs Open MPI (support_mpi.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../support.h"
#include "../support_grid.h"
#include "../support_mpi.h"

/* The serial file of LONG, computed once for both cases. */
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
      cmocka_unit_test(mpi_rank0_terminated_should_resume_to_the_same_csv),
      cmocka_unit_test(mpi_mpirun_terminated_should_resume_to_the_same_csv),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
