/* Dense linear solves with SUNDIALS' LU (see dense_impl.h). */
#include "dense_impl.h"

#include <string.h>
#include <sundials/sundials_dense.h>

size_t cylstab_dense_solve(double *A, size_t n, double *b, double **cols,
                           sunindextype *piv) {
  for (size_t j = 0; j < n; j++)
    cols[j] = A + j * n;
  sunindextype ni = (sunindextype)n;
  sunindextype bad = SUNDlsMat_denseGETRF(cols, ni, ni, piv);
  if (bad != 0)
    return (size_t)bad;
  SUNDlsMat_denseGETRS(cols, ni, piv, b);
  return 0;
}

size_t cylstab_dense_solve_complex(const double complex *M, size_t n,
                                   double complex *r, double *work,
                                   double **cols, sunindextype *piv) {
  size_t m = 2 * n;
  double *A = work, *b = work + m * m;
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      double re = creal(M[i + j * n]), im = cimag(M[i + j * n]);
      A[i + j * m] = re;             /* top left: Re M */
      A[i + (j + n) * m] = -im;      /* top right: -Im M */
      A[(i + n) + j * m] = im;       /* bottom left: Im M */
      A[(i + n) + (j + n) * m] = re; /* bottom right: Re M */
    }
  for (size_t i = 0; i < n; i++) {
    b[i] = creal(r[i]);
    b[i + n] = cimag(r[i]);
  }
  size_t bad = cylstab_dense_solve(A, m, b, cols, piv);
  if (bad != 0)
    return bad;
  for (size_t i = 0; i < n; i++)
    r[i] = b[i] + I * b[i + n];
  return 0;
}
