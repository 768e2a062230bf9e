/* cylstab/stability.h — linear stability of an equilibrium.
 *
 *  - eigenvalues and right/left eigenvectors of a real n x n matrix
 *    (column major, like SUNDenseMatrix) with LAPACKE_dgeev_work and a
 *    preallocated workspace;
 *  - the characteristic polynomial computed independently of the
 *    eigenvalues (Householder reduction to Hessenberg form, then the
 *    Hessenberg determinant recurrence), the Routh array with the number of
 *    sign changes of its first column (zero first entry: the epsilon rule;
 *    zero row: the derivative of the auxiliary polynomial) and the Hurwitz
 *    determinants Delta_1..Delta_n;
 *  - for the cylinder (the 6-state of cylstab/model.h): mode labels pitch /
 *    roll / yaw from the eigenvector energy in (theta, theta'), (gamma,
 *    gamma'), (beta, beta'), and a full stability report. */
#ifndef CYLSTAB_STABILITY_H
#define CYLSTAB_STABILITY_H

#include "cylstab/errors.h"
#include "cylstab/hopf.h"
#include "cylstab/model.h"

#include <stddef.h>

/* Modes of the cylinder, from the eigenvector. */
enum {
  CYLSTAB_MODE_NONE = -1,
  CYLSTAB_MODE_PITCH = 0,
  CYLSTAB_MODE_ROLL = 1,
  CYLSTAB_MODE_YAW = 2
};

/* "pitch", "roll", "yaw" (or "-" for CYLSTAB_MODE_NONE / unknown). */
const char *cylstab_mode_name(int mode);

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
 * (trailing zero coefficients) are counted in n_axis. */
int cylstab_routh_compute(const double *c, size_t n, double zero_tol,
                          cylstab_routh *out, cylstab_diag *diag);

/* ---- the cylinder ---------------------------------------------------- */

/* Mode of a 6-state eigenvector: the pair of components (angle, rate)
 * with the largest share of sum |v_i|^2; energy[3] (may be NULL) gets
 * the shares (pitch, roll, yaw), summing to 1. */
int cylstab_stability_mode(const double *v_re, const double *v_im,
                           double energy[3]);

typedef struct cylstab_stability_report {
  double nu;
  double x[CYLSTAB_NSTATE]; /* the equilibrium */
  double jac[CYLSTAB_NSTATE * CYLSTAB_NSTATE];
  double wr[CYLSTAB_NSTATE], wi[CYLSTAB_NSTATE];
  int mode[CYLSTAB_NSTATE];
  double energy[CYLSTAB_NSTATE][3];
  double freq_hz[CYLSTAB_NSTATE]; /* |Im lambda| w0 / (2 pi) */
  int n_unstable;                 /* eigenvalues with Re > 0 */
  double charpoly[CYLSTAB_NSTATE + 1];
  cylstab_routh routh;
} cylstab_stability_report;

/* Eigenvalues (sorted by decreasing Im, then decreasing Re), mode labels,
 * characteristic polynomial and Routh-Hurwitz at the equilibrium x of the
 * model at nu. w: a workspace for n = 6. */
int cylstab_stability_model(const cylstab_model *model, double nu,
                            const double x[CYLSTAB_NSTATE],
                            double routh_zero_tol, cylstab_eigen_work *w,
                            cylstab_stability_report *out, cylstab_diag *diag);

/* Hopf points of the trivial equilibrium of the model on [nu_lo, nu_hi]
 * (grid step nu_step, refined to opts->p_tol), each labelled with the mode
 * of its critical eigenvector. Same returns as cylstab_hopf_scan. */
int cylstab_stability_hopf_model(const cylstab_model *model, double nu_lo,
                                 double nu_hi, double nu_step,
                                 const cylstab_hopf_opts *opts,
                                 cylstab_hopf_point *out, size_t max,
                                 size_t *n_found, cylstab_diag *diag);

/* One oscillatory pair of the stability query, followed in nu. */
typedef struct cylstab_stability_pair {
  size_t index; /* into report.wr/wi (the member with Im > 0) */
  int mode;
  double re, im; /* at the queried nu */
  int has_below, has_above;
  cylstab_hopf_point below; /* its crossing followed down in nu; if none,
                               below.p is where the follow stopped and
                               below.l1 the coefficient evaluated there
                               (off the axis: an indication only) */
  cylstab_hopf_point above; /* its crossing followed up in nu */
} cylstab_stability_pair;

#define CYLSTAB_STABILITY_MAX_HOPF 64

typedef struct cylstab_stability_query {
  cylstab_stability_report rep;
  double nu_lo, nu_hi; /* range of the Hopf scan and of the follows */
  size_t n_pairs;
  cylstab_stability_pair pair[CYLSTAB_NSTATE / 2];
  size_t n_hopf; /* Hopf points on [nu_lo, nu_hi] (stored up to
                    CYLSTAB_STABILITY_MAX_HOPF) */
  cylstab_hopf_point hopf[CYLSTAB_STABILITY_MAX_HOPF];
  long i_below, i_above; /* nearest Hopf point below / above nu, -1 */
  char verdict[2048];    /* plain-language conclusion */
} cylstab_stability_query;

/* The engineer's query at speed nu: the trivial equilibrium, its
 * eigenvalues by mode, Routh-Hurwitz, the Hopf points on [nu_lo, nu_hi]
 * (nu_lo < nu < nu_hi), every oscillatory pair followed down and up to its
 * Hopf crossings, and a verdict built from these numbers. w: a workspace
 * for n = 6. out is large: allocate it, not on a small stack. */
int cylstab_stability_query_run(
    const cylstab_model *model, double nu, double nu_lo, double nu_hi,
    double nu_step, double routh_zero_tol, const cylstab_hopf_opts *opts,
    cylstab_eigen_work *w, cylstab_stability_query *out, cylstab_diag *diag);

#endif
