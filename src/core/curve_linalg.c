/* Small dense linear algebra of the two-parameter curves: an LU that also
 * solves with the transpose (the bordered systems need the right and the
 * adjoint null vectors), a Householder null space, Gram-Schmidt, the
 * initial borders from an SVD, and the choice of two equations from the
 * four entries of a 2 x 2 bordered matrix G.
 *
 * The LU and the Householder reflections are written out here, not taken
 * from LAPACK, for the reason dense_impl.h gives: results that do not
 * depend on the BLAS thread count. The SVD (once per start, and when the
 * borders must be rebuilt) comes from LAPACK: the borders only need to
 * make a matrix regular, the curve does not depend on them. */
#include "curve_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int curve_lu_factor(double *a, size_t n, size_t *piv) {
  for (size_t k = 0; k < n; k++) {
    size_t pk = k;
    double best = fabs(a[k + k * n]);
    for (size_t i = k + 1; i < n; i++)
      if (fabs(a[i + k * n]) > best) {
        best = fabs(a[i + k * n]);
        pk = i;
      }
    piv[k] = pk;
    if (!(best > 0.0) || !isfinite(best))
      return 1;
    if (pk != k)
      for (size_t j = 0; j < n; j++) {
        double t = a[k + j * n];
        a[k + j * n] = a[pk + j * n];
        a[pk + j * n] = t;
      }
    double d = a[k + k * n];
    for (size_t i = k + 1; i < n; i++)
      a[i + k * n] /= d;
    for (size_t j = k + 1; j < n; j++) {
      double akj = a[k + j * n];
      if (akj == 0.0)
        continue;
      for (size_t i = k + 1; i < n; i++)
        a[i + j * n] -= a[i + k * n] * akj;
    }
  }
  return 0;
}

void curve_lu_solve(const double *lu, size_t n, const size_t *piv, double *b,
                    int transpose) {
  if (!transpose) {
    for (size_t k = 0; k < n; k++)
      if (piv[k] != k) {
        double t = b[k];
        b[k] = b[piv[k]];
        b[piv[k]] = t;
      }
    for (size_t j = 0; j < n; j++) /* L y = P b, unit diagonal */
      for (size_t i = j + 1; i < n; i++)
        b[i] -= lu[i + j * n] * b[j];
    for (size_t j = n; j-- > 0;) { /* U x = y */
      b[j] /= lu[j + j * n];
      for (size_t i = 0; i < j; i++)
        b[i] -= lu[i + j * n] * b[j];
    }
    return;
  }
  /* A^T = U^T L^T P: U^T w = b, L^T v = w, x = P^T v */
  for (size_t i = 0; i < n; i++) {
    double s = b[i];
    for (size_t k = 0; k < i; k++)
      s -= lu[k + i * n] * b[k];
    b[i] = s / lu[i + i * n];
  }
  for (size_t i = n; i-- > 0;) {
    double s = b[i];
    for (size_t k = i + 1; k < n; k++)
      s -= lu[k + i * n] * b[k];
    b[i] = s;
  }
  for (size_t k = n; k-- > 0;)
    if (piv[k] != k) {
      double t = b[k];
      b[k] = b[piv[k]];
      b[piv[k]] = t;
    }
}

void curve_nullspace(const double *A, size_t rows, size_t cols, size_t k,
                     double *N, double *work) {
  /* B = A^T (cols x rows), reflected in place; v_j below the diagonal of
   * column j with its first entry in beta's companion d[j] */
  double *B = work, *beta = work + cols * rows, *d = beta + rows;
  for (size_t j = 0; j < rows; j++)
    for (size_t i = 0; i < cols; i++)
      B[i + j * cols] = A[j + i * rows];
  for (size_t j = 0; j < rows; j++) {
    double nrm = 0.0;
    for (size_t i = j; i < cols; i++)
      nrm += B[i + j * cols] * B[i + j * cols];
    nrm = sqrt(nrm);
    if (nrm == 0.0) {
      beta[j] = 0.0;
      d[j] = 0.0;
      continue;
    }
    double x0 = B[j + j * cols];
    double alpha = x0 > 0.0 ? -nrm : nrm;
    double v0 = x0 - alpha; /* v = x - alpha e1 */
    double vv = v0 * v0 + (nrm * nrm - x0 * x0);
    beta[j] = vv > 0.0 ? 2.0 / vv : 0.0;
    d[j] = v0;
    /* apply H = I - beta v v^T to the columns right of j */
    for (size_t c = j + 1; c < rows; c++) {
      double s = v0 * B[j + c * cols];
      for (size_t i = j + 1; i < cols; i++)
        s += B[i + j * cols] * B[i + c * cols];
      s *= beta[j];
      B[j + c * cols] -= s * v0;
      for (size_t i = j + 1; i < cols; i++)
        B[i + c * cols] -= s * B[i + j * cols];
    }
    B[j + j * cols] = alpha;
  }
  /* columns cols-k .. cols-1 of Q = H_0 H_1 ... H_{rows-1} */
  for (size_t c = 0; c < k; c++) {
    double *y = N + c * cols;
    memset(y, 0, cols * sizeof *y);
    y[cols - k + c] = 1.0;
    for (size_t j = rows; j-- > 0;) {
      if (beta[j] == 0.0)
        continue;
      double s = d[j] * y[j];
      for (size_t i = j + 1; i < cols; i++)
        s += B[i + j * cols] * y[i];
      s *= beta[j];
      y[j] -= s * d[j];
      for (size_t i = j + 1; i < cols; i++)
        y[i] -= s * B[i + j * cols];
    }
  }
}

int curve_orth(double *V, size_t n, size_t k) {
  for (size_t j = 0; j < k; j++) {
    double *v = V + j * n;
    for (size_t i = 0; i < j; i++) {
      const double *u = V + i * n;
      double s = 0.0;
      for (size_t r = 0; r < n; r++)
        s += u[r] * v[r];
      for (size_t r = 0; r < n; r++)
        v[r] -= s * u[r];
    }
    double nrm = 0.0;
    for (size_t r = 0; r < n; r++)
      nrm += v[r] * v[r];
    nrm = sqrt(nrm);
    if (!(nrm > 0.0) || !isfinite(nrm))
      return 1;
    for (size_t r = 0; r < n; r++)
      v[r] /= nrm;
  }
  return 0;
}

int curve_border_svd(const double *B, size_t n, size_t k, double *V, double *W,
                     cylstab_diag *diag) {
  double *a = malloc((3 * n * n + 2 * n) * sizeof *a);
  if (a == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "curve", 0,
                            "out of memory");
  double *u = a + n * n, *vt = u + n * n, *s = vt + n * n, *sup = s + n;
  memcpy(a, B, n * n * sizeof *a);
  lapack_int ln = (lapack_int)n;
  lapack_int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'A', 'A', ln, ln, a, ln, s,
                                   u, ln, vt, ln, sup);
  if (info != 0) {
    free(a);
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "dgesvd", (int)info,
                            "singular value decomposition of the bordered "
                            "block failed (info %d)",
                            (int)info);
  }
  for (size_t c = 0; c < k; c++) {
    size_t idx = n - k + c; /* singular values are in decreasing order */
    for (size_t r = 0; r < n; r++) {
      V[r + c * n] = vt[idx + r * n];
      W[r + c * n] = u[r + idx * n];
    }
  }
  free(a);
  return CYLSTAB_OK;
}

void curve_pick_pair(const double *S, size_t nrow, size_t ncol, int *ia,
                     int *ib) {
  double best = -1.0;
  *ia = 0;
  *ib = nrow > 1 ? 1 : 0;
  for (size_t a = 0; a < nrow; a++)
    for (size_t b = a + 1; b < nrow; b++) {
      double aa = 0.0, bb = 0.0, ab = 0.0;
      for (size_t c = 0; c < ncol; c++) {
        aa += S[a * ncol + c] * S[a * ncol + c];
        bb += S[b * ncol + c] * S[b * ncol + c];
        ab += S[a * ncol + c] * S[b * ncol + c];
      }
      double h = 0.5 * (aa - bb);
      double lmin = 0.5 * (aa + bb) - sqrt(h * h + ab * ab);
      if (isfinite(lmin) && lmin > best) {
        best = lmin;
        *ia = (int)a;
        *ib = (int)b;
      }
    }
}

void curve_small_null(const double *S, size_t rows, double *v) {
  if (rows == 1) {
    v[0] = -S[1];
    v[1] = S[0];
    return;
  }
  const double *a = S, *b = S + 3;
  v[0] = a[1] * b[2] - a[2] * b[1];
  v[1] = a[2] * b[0] - a[0] * b[2];
  v[2] = a[0] * b[1] - a[1] * b[0];
}
