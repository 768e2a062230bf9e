/* The MPI side of a fit spread over the ranks (bin/cylstab-mpi fit): every
 * rank runs the same fit; the independent evaluations of each batch are
 * computed by the rank i % size and broadcast from it (cylstab_fit_dist).
 * All ranks are the same binary on one machine, so the flat results go as
 * bytes. */
#ifndef CYLSTAB_MPI_FIT_MPI_H
#define CYLSTAB_MPI_FIT_MPI_H

#include <stddef.h>

/* cylstab_fit_share_fn over MPI_COMM_WORLD (user: a grid_mpi, whose clean
 * becomes 0 when a broadcast fails: the job must end with MPI_Abort). */
int fit_mpi_share(void *items, size_t n, size_t bytes, void *user);

#endif
