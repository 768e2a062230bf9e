/* The fit verb with the processes its evaluations run on: the OpenMP
 * threads of one process (bin/cylstab), or every rank of an MPI job, each
 * running the same fit and sharing the independent evaluations
 * (cylstab_fit_dist; src/mpi, bin/cylstab-mpi). Options, checks, the
 * output and the summaries are the same code, so that the two tools write
 * the same file. */
#ifndef CYLSTAB_CLI_FIT_DRIVER_H
#define CYLSTAB_CLI_FIT_DRIVER_H

#include "cylstab/cylinder/fit.h"

typedef struct cli_fit_driver {
  /* 1: this process shows the progress and writes --out and the result
   * (the only process, or rank 0); 0: it computes its share and writes
   * nothing. */
  int root;
  /* the distribution of the evaluations; NULL: one process */
  const cylstab_fit_dist *dist;
  /* Every process, once, when its arguments are read and checked (ok) or
   * refused (!ok): 1 if every process of the job took them. May be NULL
   * (one process). */
  int (*agree)(int ok, void *user);
  void *user;
} cli_fit_driver;

/* `fit` with the given processes (argv[0] is "fit"). */
int cli_fit_main(int argc, char **argv, const cli_fit_driver *drv);

#endif
