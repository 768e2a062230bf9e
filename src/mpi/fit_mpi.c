/* fit_mpi.h: the items of a batch, item i from rank i % size, to every
 * rank. */
#include "fit_mpi.h"
#include "grid_mpi.h"

#include <limits.h>
#include <mpi.h>

int fit_mpi_share(void *items, size_t n, size_t bytes, void *user) {
  grid_mpi *m = user;
  char *p = items;
  if (bytes > (size_t)INT_MAX) {
    m->clean = 0;
    return 1;
  }
  for (size_t i = 0; i < n; i++)
    if (MPI_Bcast(p + i * bytes, (int)bytes, MPI_BYTE,
                  (int)(i % (size_t)m->size), MPI_COMM_WORLD) != MPI_SUCCESS) {
      m->clean = 0;
      return 1;
    }
  return 0;
}
