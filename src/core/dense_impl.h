/* Small dense linear solves for the library's own algorithms (continuation
 * tangents, the Lyapunov coefficient), done with SUNDIALS' dense LU
 * (SUNDlsMat_denseGETRF/GETRS: partial pivoting, single-threaded), so that
 * results do not depend on how many threads the BLAS uses and the CSV of a
 * run is byte-identical for any thread count. */
#ifndef CYLSTAB_DENSE_IMPL_H
#define CYLSTAB_DENSE_IMPL_H

#include <complex.h>
#include <stddef.h>
#include <sundials/sundials_types.h>

/* Solve A x = b in place: A column major n x n (overwritten by its LU
 * factors), b overwritten by x. cols (n pointers) and piv (n entries) are
 * the caller's workspace. Returns 0, or the 1-based column of an exactly
 * zero pivot (A singular; b is then unchanged). */
size_t cylstab_dense_solve(double *A, size_t n, double *b, double **cols,
                           sunindextype *piv);

/* Solve M z = r for complex M (column major n x n, n <= max_n) through the
 * equivalent real system [Re M, -Im M; Im M, Re M] [x; y] = [Re r; Im r] of
 * size 2n. work holds 4 n^2 + 2 n doubles, cols 2n pointers, piv 2n. Returns
 * 0 or non-zero if singular; r is overwritten by z. */
size_t cylstab_dense_solve_complex(const double complex *M, size_t n,
                                   double complex *r, double *work,
                                   double **cols, sunindextype *piv);

#endif
