/* Linear algebra of linear stability: dgeev eigenvalues with a
 * preallocated workspace, the characteristic polynomial via Hessenberg
 * reduction, the Routh array and the Hurwitz determinants. */
#include "cylstab/core/linalg.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- eigenvalues ------------------------------------------------------ */

struct cylstab_eigen_work {
  size_t n;
  double *a;       /* copy of A (dgeev overwrites it) */
  double *vl, *vr; /* scratch when the caller passes NULL */
  double *work;
  lapack_int lwork;
};

void cylstab_eigen_work_free(cylstab_eigen_work *w) {
  if (w == NULL)
    return;
  free(w->a);
  free(w->vl);
  free(w->vr);
  free(w->work);
  free(w);
}

int cylstab_eigen_work_create(size_t n, cylstab_eigen_work **out,
                              cylstab_diag *diag) {
  *out = NULL;
  if (n == 0 || n > 4096)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_eigen", 0,
                            "matrix size %zu out of range", n);
  cylstab_eigen_work *w = calloc(1, sizeof *w);
  if (w == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "cylstab_eigen", 0,
                            "out of memory");
  w->n = n;
  w->a = malloc(n * n * sizeof *w->a);
  w->vl = malloc(n * n * sizeof *w->vl);
  w->vr = malloc(n * n * sizeof *w->vr);
  if (w->a == NULL || w->vl == NULL || w->vr == NULL) {
    cylstab_eigen_work_free(w);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "cylstab_eigen", 0,
                            "out of memory");
  }
  /* Workspace query. */
  lapack_int ln = (lapack_int)n;
  double q = 0.0, wr1, wi1;
  memset(w->a, 0, n * n * sizeof *w->a);
  lapack_int info =
      LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'V', 'V', ln, w->a, ln, &wr1, &wi1,
                         w->vl, ln, w->vr, ln, &q, -1);
  if (info != 0) {
    cylstab_eigen_work_free(w);
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "LAPACKE_dgeev_work",
                            (int)info, "workspace query failed (info %d)",
                            (int)info);
  }
  w->lwork = (lapack_int)q;
  if (w->lwork < 4 * ln)
    w->lwork = 4 * ln;
  w->work = malloc((size_t)w->lwork * sizeof *w->work);
  if (w->work == NULL) {
    cylstab_eigen_work_free(w);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "cylstab_eigen", 0,
                            "out of memory");
  }
  *out = w;
  return CYLSTAB_OK;
}

int cylstab_eigen(cylstab_eigen_work *w, const double *A, double *wr,
                  double *wi, double *vr, double *vl, cylstab_diag *diag) {
  size_t n = w->n;
  for (size_t i = 0; i < n * n; i++)
    if (!isfinite(A[i]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_eigen", 0,
                              "non-finite matrix entry %zu", i);
  memcpy(w->a, A, n * n * sizeof *w->a);
  lapack_int ln = (lapack_int)n;
  lapack_int info = LAPACKE_dgeev_work(
      LAPACK_COL_MAJOR, vl != NULL ? 'V' : 'N', vr != NULL ? 'V' : 'N', ln,
      w->a, ln, wr, wi, vl != NULL ? vl : w->vl, ln, vr != NULL ? vr : w->vr,
      ln, w->work, w->lwork);
  if (info != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "LAPACKE_dgeev_work",
                            (int)info, "dgeev failed (info %d)", (int)info);
  return CYLSTAB_OK;
}

void cylstab_eigen_vector(const double *v, const double *wi, size_t n, size_t j,
                          double *re, double *im) {
  if (wi[j] == 0.0) {
    for (size_t i = 0; i < n; i++) {
      re[i] = v[i + j * n];
      im[i] = 0.0;
    }
  } else if (wi[j] > 0.0) {
    for (size_t i = 0; i < n; i++) {
      re[i] = v[i + j * n];
      im[i] = v[i + (j + 1) * n];
    }
  } else {
    for (size_t i = 0; i < n; i++) {
      re[i] = v[i + (j - 1) * n];
      im[i] = -v[i + j * n];
    }
  }
}

/* ---- characteristic polynomial ------------------------------------- */

int cylstab_charpoly(const double *A, size_t n, double *c, cylstab_diag *diag) {
  if (n == 0 || n > CYLSTAB_ROUTH_MAX)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_charpoly", 0,
                            "degree %zu out of range 1..%d", n,
                            CYLSTAB_ROUTH_MAX);
  enum { M = CYLSTAB_ROUTH_MAX };
  double H[M][M], v[M];
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      H[i][j] = A[i + j * n];
      if (!isfinite(H[i][j]))
        return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_charpoly", 0,
                                "non-finite matrix entry (%zu, %zu)", i, j);
    }
  /* Householder similarity transforms: zero H[k+2.., k]. */
  for (size_t k = 0; k + 2 < n; k++) {
    double alpha = 0.0;
    for (size_t i = k + 1; i < n; i++)
      alpha += H[i][k] * H[i][k];
    alpha = sqrt(alpha);
    if (alpha == 0.0)
      continue;
    if (H[k + 1][k] > 0.0)
      alpha = -alpha;
    for (size_t i = 0; i < n; i++)
      v[i] = 0.0;
    v[k + 1] = H[k + 1][k] - alpha;
    for (size_t i = k + 2; i < n; i++)
      v[i] = H[i][k];
    double vv = 0.0;
    for (size_t i = k + 1; i < n; i++)
      vv += v[i] * v[i];
    if (vv == 0.0)
      continue;
    /* H <- P H P, P = I - 2 v v^T / vv */
    for (size_t j = 0; j < n; j++) {
      double s = 0.0;
      for (size_t i = k + 1; i < n; i++)
        s += v[i] * H[i][j];
      s *= 2.0 / vv;
      for (size_t i = k + 1; i < n; i++)
        H[i][j] -= s * v[i];
    }
    for (size_t i = 0; i < n; i++) {
      double s = 0.0;
      for (size_t j = k + 1; j < n; j++)
        s += H[i][j] * v[j];
      s *= 2.0 / vv;
      for (size_t j = k + 1; j < n; j++)
        H[i][j] -= s * v[j];
    }
    for (size_t i = k + 2; i < n; i++)
      H[i][k] = 0.0;
  }
  /* Determinant recurrence of the Hessenberg matrix (Wilkinson):
   * p_0 = 1, p_k = (l - h_kk) p_{k-1}
   *               - sum_{i<k} h_ik (prod_{j=i+1..k} h_{j,j-1}) p_{i-1},
   * indices 1-based; P[k][m] = coefficient of l^m in p_k. */
  double P[M + 1][M + 1];
  memset(P, 0, sizeof P);
  P[0][0] = 1.0;
  for (size_t k = 1; k <= n; k++) {
    double hkk = H[k - 1][k - 1];
    for (size_t m = 0; m <= k; m++)
      P[k][m] = (m > 0 ? P[k - 1][m - 1] : 0.0) - hkk * P[k - 1][m];
    double prod = 1.0;
    for (size_t i = k - 1; i >= 1; i--) {
      prod *= H[i][i - 1]; /* h_{i+1,i} in 1-based indices */
      double f = H[i - 1][k - 1] * prod;
      if (f != 0.0)
        for (size_t m = 0; m < i; m++)
          P[k][m] -= f * P[i - 1][m];
    }
  }
  for (size_t k = 0; k <= n; k++)
    c[k] = P[n][n - k];
  return CYLSTAB_OK;
}

/* ---- Routh array ------------------------------------------------------- */

static int sgn(double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

/* Determinant of the leading k x k block of the M x M row-major matrix
 * by Gaussian elimination with partial pivoting. */
static double det_leading(const double *Hm, size_t ld, size_t k) {
  double a[CYLSTAB_ROUTH_MAX][CYLSTAB_ROUTH_MAX];
  for (size_t i = 0; i < k; i++)
    for (size_t j = 0; j < k; j++)
      a[i][j] = Hm[i * ld + j];
  double det = 1.0;
  for (size_t col = 0; col < k; col++) {
    size_t piv = col;
    for (size_t i = col + 1; i < k; i++)
      if (fabs(a[i][col]) > fabs(a[piv][col]))
        piv = i;
    if (a[piv][col] == 0.0)
      return 0.0;
    if (piv != col) {
      for (size_t j = 0; j < k; j++) {
        double t = a[col][j];
        a[col][j] = a[piv][j];
        a[piv][j] = t;
      }
      det = -det;
    }
    det *= a[col][col];
    for (size_t i = col + 1; i < k; i++) {
      double f = a[i][col] / a[col][col];
      for (size_t j = col; j < k; j++)
        a[i][j] -= f * a[col][j];
    }
  }
  return det;
}

int cylstab_routh_compute(const double *c_in, size_t n, double zero_tol,
                          cylstab_routh *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  if (n == 0 || n > CYLSTAB_ROUTH_MAX)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_routh", 0,
                            "degree %zu out of range 1..%d", n,
                            CYLSTAB_ROUTH_MAX);
  if (!(zero_tol >= 0.0) || !(c_in[0] != 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_routh", 0,
                            "need c[0] != 0 and zero_tol >= 0");
  double cmax = 0.0;
  for (size_t k = 0; k <= n; k++) {
    if (!isfinite(c_in[k]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_routh", 0,
                              "non-finite coefficient c[%zu]", k);
    cmax = fmax(cmax, fabs(c_in[k]));
  }
  out->n = n;
  /* Normalize so that c[0] > 0 (same roots). */
  double c[CYLSTAB_ROUTH_MAX + 1];
  for (size_t k = 0; k <= n; k++)
    c[k] = c_in[0] > 0.0 ? c_in[k] : -c_in[k];

  /* Hurwitz determinants of the full polynomial: H_ij = a_{2j - i + 1}
   * (0-based i, j), a_k = c[k] for 0 <= k <= n, else 0. */
  {
    double Hm[CYLSTAB_ROUTH_MAX * CYLSTAB_ROUTH_MAX];
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++) {
        long idx = 2 * (long)j - (long)i + 1;
        Hm[i * n + j] = (idx >= 0 && idx <= (long)n) ? c[idx] : 0.0;
      }
    out->hurwitz_stable = 1;
    for (size_t k = 1; k <= n; k++) {
      out->hurwitz[k - 1] = det_leading(Hm, n, k);
      if (!(out->hurwitz[k - 1] > 0.0))
        out->hurwitz_stable = 0;
    }
  }

  /* Roots at s = 0: trailing zero coefficients. */
  size_t deg = n;
  while (deg > 0 && fabs(c[deg]) <= zero_tol * cmax) {
    deg--;
    out->n_axis++;
  }
  if (deg == 0) {
    out->first_col[0] = c[0];
    return CYLSTAB_OK;
  }

  /* rows[i][j]: row i (power s^(deg-i)), entry j. */
  enum { W = CYLSTAB_ROUTH_MAX / 2 + 2 };
  double rows[CYLSTAB_ROUTH_MAX + 1][W];
  memset(rows, 0, sizeof rows);
  for (size_t k = 0; k <= deg; k++)
    rows[k % 2][k / 2] = c[k];
  size_t width = deg / 2 + 1;
  int first_aux = 1;
  size_t aux_row = 0;
  for (size_t i = 2; i <= deg; i++) {
    double scale = 0.0;
    for (size_t j = 0; j < width; j++)
      scale = fmax(scale, fmax(fabs(rows[i - 1][j]), fabs(rows[i - 2][j])));
    for (size_t j = 0; j + 1 < W; j++)
      rows[i][j] = (rows[i - 1][0] * rows[i - 2][j + 1] -
                    rows[i - 2][0] * rows[i - 1][j + 1]) /
                   rows[i - 1][0];
    double thr = zero_tol * scale;
    int all_zero = 1;
    for (size_t j = 0; j < W; j++) {
      if (fabs(rows[i][j]) <= thr)
        rows[i][j] = 0.0;
      else
        all_zero = 0;
    }
    if (all_zero) {
      /* Auxiliary polynomial from row i-1, degree d = deg - i + 1 (even):
       * A(s) = sum_j rows[i-1][j] s^(d - 2j); replace row i by A'(s). */
      size_t d = deg - i + 1;
      for (size_t j = 0; j < W; j++) {
        long pw = (long)d - 2 * (long)j;
        rows[i][j] = pw > 0 ? rows[i - 1][j] * (double)pw : 0.0;
      }
      out->zero_rows++;
      if (first_aux) {
        first_aux = 0;
        aux_row = i - 1;
      }
    }
    if (rows[i][0] == 0.0) {
      /* Epsilon rule: a small positive number in place of the zero. */
      rows[i][0] = fmax(thr, DBL_MIN);
      out->eps_rows++;
    }
  }
  int changes = 0;
  for (size_t i = 0; i <= deg; i++) {
    out->first_col[i] = rows[i][0];
    if (i > 0 && sgn(rows[i][0]) != sgn(rows[i - 1][0]))
      changes++;
  }
  out->sign_changes = changes;
  /* products of the coefficients past a double: no sign can be read from
   * an infinity or a NaN (1, -2.5e299, -inf, -nan ... was printed as a
   * result) */
  for (size_t i = 0; i <= deg; i++)
    if (!isfinite(out->first_col[i]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "cylstab_routh", 0,
                              "Routh array: first-column entry %zu is %g "
                              "(the products of the coefficients, up to "
                              "%.3g, overflow a double)",
                              i, out->first_col[i], cmax);
  for (size_t k = 0; k < n; k++)
    if (!isfinite(out->hurwitz[k]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "cylstab_routh", 0,
                              "Hurwitz determinant Delta_%zu is %g (the "
                              "products of the coefficients, up to %.3g, "
                              "overflow a double)",
                              k + 1, out->hurwitz[k], cmax);
  if (!first_aux) {
    /* Roots of the auxiliary polynomial: as many in the right half-plane
     * as sign changes from its row down (k), as many in the left; the rest
     * (d - 2k) on the imaginary axis. */
    size_t d = deg - aux_row;
    int k = 0;
    for (size_t i = aux_row + 1; i <= deg; i++)
      if (sgn(rows[i][0]) != sgn(rows[i - 1][0]))
        k++;
    out->n_axis += (int)d - 2 * k;
  }
  return CYLSTAB_OK;
}
