/* The map verb with the engine that computes a grid's rows: the OpenMP
 * threads of one process (cylstab_mapgrid_run, bin/cylstab), or the ranks of
 * an MPI job (src/mpi, bin/cylstab-mpi). Everything else — options,
 * checks, the journal, the CSV, the summaries, signals — is the same code,
 * so that the two tools write the same file. */
#ifndef CYLSTAB_CLI_MAP_DRIVER_H
#define CYLSTAB_CLI_MAP_DRIVER_H

#include "cylstab/cylinder/mapgrid.h"

typedef struct cli_map_driver {
  /* 1: this process writes the output and the journal (the only process,
   * or rank 0); 0: it computes rows for the root (serve) and writes
   * nothing, not even an error message. */
  int root;
  /* The root: compute every row not in j (as cylstab_mapgrid_run). */
  int (*run)(const cylstab_mapgrid *g, const cylstab_params *base,
             const cylstab_map_opts *tmpl, const cylstab_mapgrid_run_opts *ro,
             cylstab_journal *j, cylstab_mapgrid_report *rep,
             cylstab_diag *diag, void *user);
  /* Not the root: compute the rows the root hands out until it says stop.
   * Returns a CLI exit code. */
  int (*serve)(const cylstab_mapgrid *g, const cylstab_params *base,
               const cylstab_map_opts *tmpl, int threads, void *user);
  /* The root stops before run (bad input found only there, such as an
   * existing journal): release the processes waiting in serve. May be
   * NULL. */
  void (*release)(void *user);
  /* Every process, once, when its arguments are read and checked (ok) or
   * refused (!ok): 1 if every process of the job took them, so that none
   * waits for another that has stopped. May be NULL (one process). */
  int (*agree)(int ok, void *user);
  void *user;
} cli_map_driver;

/* `map` with the given engine (argv[0] is "map"). */
int cli_map_main(int argc, char **argv, const cli_map_driver *drv);

#endif
