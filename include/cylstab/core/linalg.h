/* cylstab/core/linalg.h — the linear algebra of linear stability.
 *
 *  - eigenvalues and right/left eigenvectors of a real n x n matrix
 *    (column major, like SUNDenseMatrix) with LAPACKE_dgeev_work and a
 *    preallocated workspace;
 *  - the characteristic polynomial computed independently of the
 *    eigenvalues (Householder reduction to Hessenberg form, then the
 *    Hessenberg determinant recurrence), the Routh array with the number of
 *    sign changes of its first column (zero first entry: the epsilon rule;
 *    zero row: the derivative of the auxiliary polynomial) and the Hurwitz
 *    determinants Delta_1..Delta_n. */
#ifndef CYLSTAB_CORE_LINALG_H
#define CYLSTAB_CORE_LINALG_H

#include "cylstab/core/errors.h"

#include <stddef.h>

/* Largest degree the Routh/Hurwitz routines accept. */
#define CYLSTAB_ROUTH_MAX 16

/* ---- eigenvalues ------------------------------------------------------ */

typedef struct cylstab_eigen_work cylstab_eigen_work;

/* Workspace for n x n problems (queried once from dgeev). Free with
 * cylstab_eigen_work_free (accepts NULL). */
int cylstab_eigen_work_create(size_t n, cylstab_eigen_work **out,
                              cylstab_diag *diag);
void cylstab_eigen_work_free(cylstab_eigen_work *w);

/* Eigenvalues wr + i wi of A (n x n column major, not modified). vr / vl
 * (n x n, may be NULL) receive the right / left eigenvectors in LAPACK's
 * packed form (a complex pair j, j+1 with wi[j] > 0: v = col j + i col
 * j+1 for lambda_j, its conjugate for lambda_j+1). Left eigenvectors u
 * satisfy u^H A = lambda u^H. Returns CYLSTAB_ERR_LAPACK (raw info in
 * diag) when dgeev fails, CYLSTAB_ERR_INPUT for non-finite entries. */
int cylstab_eigen(cylstab_eigen_work *w, const double *A, double *wr,
                  double *wi, double *vr, double *vl, cylstab_diag *diag);

/* Eigenvector j (0-based) of the packed array v (n x n) as real and
 * imaginary parts. */
void cylstab_eigen_vector(const double *v, const double *wi, size_t n, size_t j,
                          double *re, double *im);

/* ---- characteristic polynomial, Routh, Hurwitz ---------------------- */

/* det(lambda I - A) = c[0] lambda^n + c[1] lambda^(n-1) + ... + c[n],
 * c[0] = 1, without computing eigenvalues. n <= CYLSTAB_ROUTH_MAX. */
int cylstab_charpoly(const double *A, size_t n, double *c, cylstab_diag *diag);

typedef struct cylstab_routh {
  size_t n;                                /* degree */
  double first_col[CYLSTAB_ROUTH_MAX + 1]; /* after the special rules */
  int sign_changes; /* sign changes of the first column = roots Re > 0 */
  int n_axis;       /* roots on the imaginary axis (zero-row rule and
                       roots at 0); 0 when none was detected */
  int eps_rows;     /* rows whose zero first entry became +eps */
  int zero_rows;    /* rows replaced by the auxiliary polynomial's
                       derivative */
  double hurwitz[CYLSTAB_ROUTH_MAX]; /* Delta_1..Delta_n in [0..n-1] */
  int hurwitz_stable;                /* c[0] > 0 and every Delta_k > 0 */
} cylstab_routh;

/* Routh array of c[0] s^n + ... + c[n] (c[0] != 0) and the Hurwitz
 * determinants. zero_tol: an entry with |a| <= zero_tol * (largest |a| of
 * the two rows it was computed from) counts as zero. Roots at s = 0
 * (trailing zero coefficients) are counted in n_axis. A first-column
 * entry or a Hurwitz determinant that is not finite (the coefficients'
 * products overflow) is CYLSTAB_ERR_SOLVER, naming it. */
int cylstab_routh_compute(const double *c, size_t n, double zero_tol,
                          cylstab_routh *out, cylstab_diag *diag);

#endif
