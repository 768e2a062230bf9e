/* The MPI engine of a grid map (bin/cylstab-mpi only; nothing else
 * includes MPI). Rank 0 holds the journal and hands out rows one at a time
 * to whichever rank, or thread of its own, asks first (dynamic assignment:
 * rows differ a lot in cost); every rank computes its rows on its own
 * threads with cylstab_mapgrid_run_row and sends back the row's text, which
 * rank 0 journals. Since a row's text does not depend on where it was
 * computed and the CSV is assembled from the journal in row order, rank 0
 * writes the file the threaded tool writes.
 *
 * Per rank: OpenMP thread 0 talks to the other ranks (MPI_THREAD_FUNNELED:
 * only it calls MPI), polling with MPI_Iprobe and sleeping 1 ms when idle,
 * so that it costs no core of its own; threads 1..N compute rows. */
#ifndef CYLSTAB_MPI_GRID_MPI_H
#define CYLSTAB_MPI_GRID_MPI_H

#include "cylstab/cylinder/mapgrid.h"

typedef struct grid_mpi {
  int rank, size;
  /* 1 once every other rank has said it is done: MPI_Finalize is safe;
   * else the job must end with MPI_Abort (rank 0 gave up part-way). */
  int clean;
} grid_mpi;

/* The engines of cli_map_driver (user: a grid_mpi). */
int grid_mpi_run(const cylstab_mapgrid *g, const cylstab_params *base,
                 const cylstab_map_opts *tmpl,
                 const cylstab_mapgrid_run_opts *ro, cylstab_journal *j,
                 cylstab_mapgrid_report *rep, cylstab_diag *diag, void *user);
int grid_mpi_serve(const cylstab_mapgrid *g, const cylstab_params *base,
                   const cylstab_map_opts *tmpl, int threads, void *user);
void grid_mpi_release(void *user);
int grid_mpi_agree(int ok, void *user);

#endif
