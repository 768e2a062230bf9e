/* cylstab-mpi — `cylstab map` with its grid's rows spread over the ranks of
 * an MPI job: `mpirun -n K bin/cylstab-mpi map --nu ... --par ...`. Every
 * rank reads the same arguments; rank 0 checks the output, keeps the
 * journal and writes the CSV (the one bin/cylstab writes), the others
 * compute the rows it hands out and stay silent. Without --par (one row)
 * rank 0 computes the map alone.
 *
 * `mpirun -n K bin/cylstab-mpi fit --target ...`: every rank runs the same
 * fit, the independent evaluations of each batch (population, polish
 * starts, profile values, sample points) split over the ranks and shared
 * (fit_mpi.h); rank 0 writes --out and the result (those of `cylstab fit`
 * with the same options). */
#include "../cli/cli.h"
#include "../cli/fit_driver.h"
#include "../cli/map_driver.h"
#include "fit_mpi.h"
#include "grid_mpi.h"

#include <fcntl.h>
#include <mpi.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static void usage(FILE *f) {
  fprintf(f, "usage: mpirun -n K cylstab-mpi map [options of `cylstab map`]\n"
             "       mpirun -n K cylstab-mpi fit [options of `cylstab fit`]\n"
             "       (cylstab-mpi map --help, cylstab-mpi fit --help)\n\n"
             "map: the regime map of `cylstab map`, its --par grid's rows "
             "spread over the\nranks of an MPI job (dynamic assignment, "
             "--threads N threads per rank);\nrank 0 writes the same CSV as "
             "`cylstab map` and keeps the journal for\n--resume.\n\n"
             "fit: the fit of `cylstab fit`, every rank running it and the "
             "evaluations\nthat are independent (the global stage's "
             "population, the polish starts,\nthe profile values, --sample's "
             "points) split over the ranks (--threads N\nthreads per rank); "
             "the others, one after the other, are on every rank.\nrank 0 "
             "writes the result and --out of `cylstab fit` with the same "
             "options,\nfor any K.\n");
}

int main(int argc, char **argv) {
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) !=
      MPI_SUCCESS) {
    fprintf(stderr, "cylstab-mpi: MPI_Init_thread failed\n");
    return CLI_FAIL;
  }
  grid_mpi m = {0, 1, 0};
  MPI_Comm_rank(MPI_COMM_WORLD, &m.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &m.size);
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  int rc;
  if (provided < MPI_THREAD_FUNNELED) {
    if (m.rank == 0)
      fprintf(stderr, "cylstab-mpi: the MPI library does not support "
                      "threads (MPI_THREAD_FUNNELED)\n");
    rc = CLI_FAIL;
  } else if (argc < 2 ||
             (strcmp(argv[1], "map") != 0 && strcmp(argv[1], "fit") != 0)) {
    if (m.rank == 0) {
      int help = argc >= 2 &&
                 (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0);
      usage(help ? stdout : stderr);
      if (!help && argc >= 2)
        fprintf(stderr,
                "cylstab-mpi: only the verbs map and fit (got '%s'); "
                "the other verbs are in cylstab\n",
                argv[1]);
    }
    rc = argc >= 2 &&
                 (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)
             ? CLI_OK
             : CLI_USAGE;
    m.clean = 1;
  } else {
    /* the other ranks read the same arguments and would print the same
     * errors and help: only rank 0 speaks */
    if (m.rank != 0) {
      int null = open("/dev/null", O_WRONLY);
      if (null >= 0) {
        dup2(null, STDOUT_FILENO);
        dup2(null, STDERR_FILENO);
        close(null);
      }
    }
    m.clean = 1; /* until a grid run or a fit's sharing says otherwise */
    if (strcmp(argv[1], "fit") == 0) {
      const cylstab_fit_dist dist = {m.rank, m.size, fit_mpi_share, &m};
      const cli_fit_driver drv = {m.rank == 0, &dist, grid_mpi_agree, &m};
      rc = cli_fit_main(argc - 1, argv + 1, &drv);
    } else {
      const cli_map_driver drv = {m.rank == 0,    grid_mpi_run,
                                  grid_mpi_serve, grid_mpi_release,
                                  grid_mpi_agree, &m};
      rc = cli_map_main(argc - 1, argv + 1, &drv);
    }
  }
  fflush(stdout);
  fflush(stderr);
  if (!m.clean)
    MPI_Abort(MPI_COMM_WORLD, rc != 0 ? rc : CLI_FAIL);
  MPI_Finalize();
  return rc;
}
