/* Linear stability: dgeev eigenvalues, characteristic polynomial via
 * Hessenberg reduction, Routh array, Hurwitz determinants, cylinder mode
 * labels. */
#include "cylstab/stability.h"

#include "cylstab/equilibria.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *cylstab_mode_name(int mode) {
  switch (mode) {
  case CYLSTAB_MODE_PITCH:
    return "pitch";
  case CYLSTAB_MODE_ROLL:
    return "roll";
  case CYLSTAB_MODE_YAW:
    return "yaw";
  default:
    return "-";
  }
}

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

/* ---- the cylinder -------------------------------------------------------- */

int cylstab_stability_mode(const double *v_re, const double *v_im,
                           double energy[3]) {
  double e[3] = {0.0, 0.0, 0.0}, tot = 0.0;
  for (int m = 0; m < 3; m++) {
    for (int k = 0; k < 2; k++) {
      int i = 2 * m + k;
      e[m] += v_re[i] * v_re[i] + (v_im != NULL ? v_im[i] * v_im[i] : 0.0);
    }
    tot += e[m];
  }
  int best = 0;
  for (int m = 1; m < 3; m++)
    if (e[m] > e[best])
      best = m;
  if (energy != NULL)
    for (int m = 0; m < 3; m++)
      energy[m] = tot > 0.0 ? e[m] / tot : 0.0;
  return tot > 0.0 ? best : CYLSTAB_MODE_NONE;
}

int cylstab_stability_model(const cylstab_model *model, double nu,
                            const double x[CYLSTAB_NSTATE],
                            double routh_zero_tol, cylstab_eigen_work *w,
                            cylstab_stability_report *out, cylstab_diag *diag) {
  enum { N = CYLSTAB_NSTATE };
  memset(out, 0, sizeof *out);
  if (!(nu > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "stability", 0,
                            "nu = %g: must be > 0", nu);
  out->nu = nu;
  memcpy(out->x, x, sizeof out->x);
  if (cylstab_model_jac(0.0, x, nu, out->jac, (void *)model) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "cylstab_model_jac", 0,
                            "Jacobian failed at nu = %g", nu);
  double wr[N], wi[N], vr[N * N];
  int st = cylstab_eigen(w, out->jac, wr, wi, vr, NULL, diag);
  if (st != CYLSTAB_OK)
    return st;
  /* Sort: decreasing Im, then decreasing Re (selection sort, keep the
   * original index for the eigenvector). */
  size_t idx[N];
  for (size_t i = 0; i < N; i++)
    idx[i] = i;
  for (size_t i = 0; i < N; i++)
    for (size_t j = i + 1; j < N; j++) {
      size_t a = idx[i], b = idx[j];
      if (wi[b] > wi[a] || (wi[b] == wi[a] && wr[b] > wr[a])) {
        idx[i] = b;
        idx[j] = a;
      }
    }
  double w0 = model->derived.w0;
  for (size_t i = 0; i < N; i++) {
    size_t j = idx[i];
    double re[N], im[N];
    cylstab_eigen_vector(vr, wi, N, j, re, im);
    out->wr[i] = wr[j];
    out->wi[i] = wi[j];
    out->mode[i] = cylstab_stability_mode(re, im, out->energy[i]);
    out->freq_hz[i] = fabs(wi[j]) * w0 / (2.0 * 3.14159265358979323846);
    if (wr[j] > 0.0)
      out->n_unstable++;
  }
  st = cylstab_charpoly(out->jac, N, out->charpoly, diag);
  if (st != CYLSTAB_OK)
    return st;
  return cylstab_routh_compute(out->charpoly, N, routh_zero_tol, &out->routh,
                               diag);
}

/* ---- Hopf points and the stability query of the cylinder ------------- */

int cylstab_stability_hopf_model(const cylstab_model *model, double nu_lo,
                                 double nu_hi, double nu_step,
                                 const cylstab_hopf_opts *opts,
                                 cylstab_hopf_point *out, size_t max,
                                 size_t *n_found, cylstab_diag *diag) {
  *n_found = 0;
  if (!(nu_lo > 0.0) || !(nu_lo < nu_hi) || !(nu_step > 0.0) ||
      !isfinite(nu_hi))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "stability", 0,
                            "need 0 < nu_lo < nu_hi and a step > 0 (got "
                            "[%g, %g], step %g)",
                            nu_lo, nu_hi, nu_step);
  double span = (nu_hi - nu_lo) / nu_step;
  if (span > 1e7)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "stability", 0,
                            "%.3g grid points: too many (step %g)", span,
                            nu_step);
  size_t n_grid = (size_t)ceil(span - 1e-9) + 1;
  if (n_grid < 2)
    n_grid = 2;
  cylstab_ode ode;
  cylstab_model_ode(model, nu_lo, &ode);
  double x0[CYLSTAB_NSTATE];
  cylstab_model_trivial_state(model, nu_lo, x0);
  int st = cylstab_hopf_scan(&ode, nu_lo, nu_hi, n_grid,
                             cylstab_equilibria_model_trivial, (void *)model,
                             x0, opts, out, max, n_found, diag);
  size_t ns = *n_found < max ? *n_found : max;
  for (size_t i = 0; i < ns; i++)
    out[i].mode = cylstab_stability_mode(out[i].q_re, out[i].q_im, NULL);
  return st;
}

static size_t follow_steps(double a, double b, double step) {
  double s = fabs(b - a) / step;
  return s < 1.0 ? 1 : (size_t)ceil(s - 1e-9);
}

/* Append printf-style text to buf. */
static void cat(char *buf, size_t len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void cat(char *buf, size_t len, const char *fmt, ...) {
  size_t used = strlen(buf);
  if (used + 1 >= len)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf + used, len - used, fmt, ap);
  va_end(ap);
}

static const char *crit(const cylstab_hopf_point *h) {
  return h->supercritical ? "supercritical" : "subcritical";
}

static void build_verdict(cylstab_stability_query *q) {
  char *v = q->verdict;
  size_t len = sizeof q->verdict;
  const cylstab_stability_report *r = &q->rep;
  v[0] = '\0';
  int rh = r->routh.sign_changes;
  if (rh == 0 && r->routh.n_axis == 0)
    cat(v, len,
        "Routh-Hurwitz: stable (no sign change in the first column, all "
        "Hurwitz determinants positive).");
  else {
    cat(v, len, "Routh-Hurwitz: unstable (%d root%s in the right half-plane",
        rh, rh == 1 ? "" : "s");
    int first = 1;
    for (size_t k = 0; k < q->n_pairs; k++)
      if (q->pair[k].re > 0.0) {
        cat(v, len, "%s the %s pair", first ? ":" : " and",
            cylstab_mode_name(q->pair[k].mode));
        first = 0;
      }
    for (size_t i = 0; i < CYLSTAB_NSTATE; i++)
      if (r->wi[i] == 0.0 && r->wr[i] > 0.0) {
        cat(v, len, "%s a real root %.4g (%s)", first ? ":" : " and", r->wr[i],
            cylstab_mode_name(r->mode[i]));
        first = 0;
      }
    cat(v, len, ")");
    if (r->routh.n_axis > 0)
      cat(v, len, ", %d on the imaginary axis", r->routh.n_axis);
    cat(v, len, ".");
    if (rh != r->n_unstable)
      cat(v, len,
          " (The eigenvalues count %d: the equilibrium is within rounding "
          "of a crossing.)",
          r->n_unstable);
  }
  for (size_t k = 0; k < q->n_pairs; k++) {
    const cylstab_stability_pair *p = &q->pair[k];
    const char *m = cylstab_mode_name(p->mode);
    double f_hz = q->rep.freq_hz[p->index];
    if (p->re > 0.0) {
      cat(v, len, " The %s pair (%.4g Hz) is unstable, Re lambda = %.3g", m,
          f_hz, p->re);
      if (p->has_below) {
        cat(v, len, "; it became unstable at the %s%s Hopf point nu = %.6g",
            p->below.secondary ? "secondary " : "", crit(&p->below),
            p->below.p);
        if (p->below.mode != p->mode)
          cat(v, len,
              " (where its eigenvector is %s-like: the pairs exchange "
              "character between there and here)",
              cylstab_mode_name(p->below.mode));
        if (p->below.supercritical && p->below.secondary)
          cat(v, len,
              " (l1 = %.3g < 0): the %s oscillation born there saturates "
              "in its own mode, but the equilibrium was already unstable "
              "through another pair, so at its birth that cycle is not an "
              "attractor (its fate further on is a question for the "
              "periodic orbits)",
              p->below.l1, m);
        else if (p->below.supercritical)
          cat(v, len,
              " (l1 = %.3g < 0): the instability saturates into a bounded "
              "%s oscillation, not a divergence",
              p->below.l1, m);
        else
          cat(v, len,
              " (l1 = %.3g > 0): the cycle born there is unstable; the "
              "instability does not saturate locally (a jump to a large "
              "oscillation or a divergence)",
              p->below.l1);
      } else {
        cat(v, len,
            "; it stays unstable down to nu = %.4g (Re lambda = %.3g "
            "there), no Hopf point below",
            p->below.p, p->below.re_lambda);
        if (p->below.mode != p->mode && p->below.mode >= 0)
          cat(v, len,
              "; followed down in nu it becomes the %s pair (the pairs "
              "exchange character near the 1:1 resonance of the yaw and "
              "pendulum frequencies)",
              cylstab_mode_name(p->below.mode));
        if (isfinite(p->below.l1))
          cat(v, len,
              "; its Lyapunov coefficient evaluated there, l1 = %.3g, "
              "says the nonlinearity %s it (%s)",
              p->below.l1,
              p->below.l1 < 0.0 ? "saturates" : "does not saturate",
              p->below.l1 < 0.0 ? "a bounded oscillation"
                                : "no small bounded oscillation");
      }
      if (p->has_above)
        cat(v, len, "; it restabilizes at nu = %.6g (%s Hopf, l1 = %.3g)",
            p->above.p, crit(&p->above), p->above.l1);
      cat(v, len, ".");
    } else {
      cat(v, len, " %c%s pair (%.4g Hz): stable, margin Re lambda = %.3g",
          m[0] >= 'a' && m[0] <= 'z' ? (char)(m[0] - 'a' + 'A') : m[0], m + 1,
          f_hz, p->re);
      if (p->has_above)
        cat(v, len, "; it loses stability at nu = %.6g (%s Hopf, l1 = %.3g)",
            p->above.p, crit(&p->above), p->above.l1);
      else
        cat(v, len, "; no crossing up to nu = %.4g", q->nu_hi);
      if (p->has_below)
        cat(v, len, " (it was unstable below nu = %.6g)", p->below.p);
      cat(v, len, ".");
    }
  }
}

int cylstab_stability_query_run(
    const cylstab_model *model, double nu, double nu_lo, double nu_hi,
    double nu_step, double routh_zero_tol, const cylstab_hopf_opts *opts,
    cylstab_eigen_work *w, cylstab_stability_query *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  out->i_below = out->i_above = -1;
  if (!(nu > 0.0) || !(nu_lo > 0.0) || !(nu_lo < nu) || !(nu < nu_hi))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "stability", 0,
                            "need 0 < nu_lo < nu < nu_hi (got %g < %g < %g)",
                            nu_lo, nu, nu_hi);
  out->nu_lo = nu_lo;
  out->nu_hi = nu_hi;
  double x[CYLSTAB_NSTATE];
  cylstab_model_trivial_state(model, nu, x);
  int st =
      cylstab_stability_model(model, nu, x, routh_zero_tol, w, &out->rep, diag);
  if (st != CYLSTAB_OK)
    return st;
  st = cylstab_stability_hopf_model(model, nu_lo, nu_hi, nu_step, opts,
                                    out->hopf, CYLSTAB_STABILITY_MAX_HOPF,
                                    &out->n_hopf, diag);
  if (st != CYLSTAB_OK)
    return st;
  size_t ns = out->n_hopf < CYLSTAB_STABILITY_MAX_HOPF
                  ? out->n_hopf
                  : CYLSTAB_STABILITY_MAX_HOPF;
  for (size_t i = 0; i < ns; i++) {
    if (out->hopf[i].p <= nu)
      out->i_below = (long)i;
    else if (out->i_above < 0)
      out->i_above = (long)i;
  }
  cylstab_ode ode;
  cylstab_model_ode(model, nu, &ode);
  const cylstab_stability_report *r = &out->rep;
  for (size_t i = 0; i < CYLSTAB_NSTATE && st == CYLSTAB_OK; i++) {
    double mag = fmax(1.0, hypot(r->wr[i], r->wi[i]));
    if (!(r->wi[i] > opts->imag_min * mag))
      continue;
    cylstab_stability_pair *p = &out->pair[out->n_pairs++];
    p->index = i;
    p->mode = r->mode[i];
    p->re = r->wr[i];
    p->im = r->wi[i];
    int found = 0;
    st = cylstab_hopf_follow(&ode, nu, nu_lo, follow_steps(nu, nu_lo, nu_step),
                             cylstab_equilibria_model_trivial, (void *)model, x,
                             p->re, p->im, opts, &p->below, &found, diag);
    if (st != CYLSTAB_OK)
      break;
    p->has_below = found;
    if (found)
      p->below.mode =
          cylstab_stability_mode(p->below.q_re, p->below.q_im, NULL);
    else {
      /* No crossing below: l1 of the pair where the follow stopped. */
      cylstab_hopf_point hp;
      cylstab_ode o2 = ode;
      o2.p = p->below.p;
      double x2[CYLSTAB_NSTATE];
      cylstab_model_trivial_state(model, o2.p, x2);
      cylstab_diag d2;
      cylstab_diag_clear(&d2);
      if (cylstab_hopf_analyse(&o2, x2, p->below.omega, opts, &hp, &d2) ==
          CYLSTAB_OK) {
        p->below.l1 = hp.l1;
        p->below.mode = cylstab_stability_mode(hp.q_re, hp.q_im, NULL);
      } else {
        p->below.l1 = NAN;
        p->below.mode = CYLSTAB_MODE_NONE;
      }
    }
    st = cylstab_hopf_follow(&ode, nu, nu_hi, follow_steps(nu, nu_hi, nu_step),
                             cylstab_equilibria_model_trivial, (void *)model, x,
                             p->re, p->im, opts, &p->above, &found, diag);
    if (st != CYLSTAB_OK)
      break;
    p->has_above = found;
    if (found)
      p->above.mode =
          cylstab_stability_mode(p->above.q_re, p->above.q_im, NULL);
  }
  if (st == CYLSTAB_OK)
    build_verdict(out);
  return st;
}
