/* The Hopf curve of equilibria in (p, q): Govaerts' minimally augmented
 * system (W. Govaerts, Numerical Methods for Bifurcations of Dynamical
 * Equilibria, SIAM 2000, sec. 4.3.4; the form MatCont's Hopf curve uses):
 *
 *   f(x; p, q) = 0,   g_a(x, p, q, kappa) = 0,   g_b(x, p, q, kappa) = 0,
 *
 * where g_a, g_b are two of the four entries of G in
 *
 *   [A^2 + kappa I   W] [Phi]   [0  ]
 *   [V^T             0] [G  ] = [I_2],     A = f_x(x; p, q),
 *
 * unknowns z = (x, p, q, kappa), kappa = omega^2. A^2 + kappa I has a
 * two-dimensional kernel exactly when +-i omega (kappa > 0: Hopf) or
 * +-sqrt(-kappa) (kappa < 0: a neutral saddle) are eigenvalues, and then G
 * = 0 whatever the borders V, W (n x 2) as long as the bordered matrix is
 * regular: they are the (orthonormalized) right and left null vectors Phi,
 * Psi of the last point, and the two entries are those whose gradients
 * along the curve's kernel are the least dependent (MatCont chooses by a
 * condition number; curve_pick_pair uses the smallest singular value).
 *
 * Why this system and not the standard extended one (x, v, w, omega: 3n+2
 * equations, Kuznetsov ch. 10): n + 2 equations instead of 3n + 2, no
 * eigenvector unknowns to normalize, and it is regular through a
 * Bogdanov-Takens point (kappa = 0, where the standard system's omega
 * vanishes and its eigenvector pair degenerates), so BT is a plain zero of
 * the unknown kappa. Its Jacobian needs second derivatives of f only along
 * four directions: with the symmetry of D^2 f,
 *   d/dx_k (A u) = D^2 f[u, e_k] = H_u e_k,  H_u = (A(x + h u) - A(x - h u))
 *   / 2h,
 * and dG_ij = -psi_i^T d(A^2 + kappa I) phi_j gives the row
 *   -(psi_i^T H_{A phi_j} + (A^T psi_i)^T H_{phi_j})   (x),
 *   -(psi_i^T A_p A phi_j + (A^T psi_i)^T A_p phi_j)   (p; q alike),
 *   -psi_i^T phi_j                                    (kappa):
 * central differences of the ODE's Jacobian (analytic or not) in x, p, q.
 * The Newton iteration is KINSOL's (newton.h) on these n + 3 equations with
 * the pseudo-arclength row.
 *
 * Along the curve: omega = sqrt(kappa), and the first Lyapunov coefficient
 * of hopf.h with q = A phi + i omega phi (A q = i omega q for phi in the
 * kernel) and p = A^T psi - i omega psi (A^T p = -i omega p), evaluated
 * with hopf.h's steps and with half of them and extrapolated (Richardson:
 * their h^2 truncation cancels, which a quintic right-hand side needs for
 * l1 to 1e-6).
 *
 * Test functions (as MatCont's hopf curve; Kuznetsov sec. 10.2.2), the
 * critical pair being the two eigenvalues with the smallest |lambda^2 +
 * kappa|, the others "the rest":
 *   BT  kappa;
 *   ZH  the product of the rest (scaled: a real one through 0 changes its
 *       sign, a complex pair contributes |lambda|^2 > 0);
 *   HH  the product of lambda_i + lambda_j over pairs of the rest (zero
 *       when a pair of the rest reaches the axis, or at a neutral saddle of
 *       the rest: the located point is kept only if the pair is complex);
 *   GH  l1 (kappa > 0 only). */
#include "curve_impl.h"

#include "cylstab/core/linalg.h"
#include "cylstab/core/newton.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { NMAX = CYLSTAB_HOPF_MAX_N, ZMAX = NMAX + 3, BMAX = NMAX + 2 };
enum { T_BT = 0, T_ZH, T_HH, T_GH, NTEST };

typedef struct hopf_sys {
  cylstab_ode ode;
  curve_q *qc;
  const cylstab_curve_opts *opts;
  size_t n, nz, ip, iq, ik;
  double V[2 * NMAX], W[2 * NMAX];
  int ia, ib; /* entries of G (2 i + j for G_ij) */
  /* the start's (rewind) */
  double V0[2 * NMAX], W0[2 * NMAX];
  int ia0, ib0, saved;
  const double *zpred, *tang, *wts;
  cylstab_newton *newton;
  cylstab_eigen_work *ew;
  /* evaluation at zc */
  double zc[ZMAX];
  int valid;
  double A[NMAX * NMAX], G[4], Phi[2 * NMAX], Psi[2 * NMAX];
  double f0[NMAX];
  /* tests at zc */
  double wr[NMAX], wi[NMAX], l1;
  int crit[2];
  /* gradients of the four entries: row e at grad[e * ZMAX] */
  double grad[4 * ZMAX];
  /* the last callback failure */
  cylstab_diag fail;
  /* work */
  double Jfull[ZMAX * ZMAX];
  double bord[BMAX * BMAX], bordT[BMAX * BMAX];
  size_t piv[BMAX], pivT[BMAX];
  double A1[NMAX * NMAX], A2[NMAX * NMAX], Ap[NMAX * NMAX], Aq[NMAX * NMAX];
  double H[4][NMAX * NMAX];
  double nsw[ZMAX * (ZMAX + 2)];
} hopf_sys;

/* ---- evaluations ----------------------------------------------------------
 */

static int at(hopf_sys *h, double p, double q, cylstab_diag *diag) {
  h->ode.p = p;
  return curve_q_set(h->qc, q, diag);
}

static int jac_at(hopf_sys *h, const double *x, double p, double q, double *A,
                  cylstab_diag *diag) {
  int st = at(h, p, q, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (cylstab_ode_jacobian(&h->ode, 0.0, x, A) != CYLSTAB_OK)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "hopf curve", 0,
                            "the Jacobian fails at %s = %.10g, %s = %.10g",
                            PN(h->opts), p, QN(h->opts), q);
  for (size_t i = 0; i < h->n * h->n; i++)
    if (!isfinite(A[i]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "hopf curve", 0,
                              "non-finite Jacobian at %s = %.10g, %s = %.10g",
                              PN(h->opts), p, QN(h->opts), q);
  return CYLSTAB_OK;
}

/* Phi, Psi, G of the bordered A^2 + kappa I with the current borders. */
static int bordered(hopf_sys *h, const double *A, double kappa,
                    cylstab_diag *diag) {
  size_t n = h->n, N = n + 2;
  double *M = h->bord, *MT = h->bordT;
  memset(M, 0, N * N * sizeof *M);
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      double s = i == j ? kappa : 0.0;
      for (size_t k = 0; k < n; k++)
        s += A[i + k * n] * A[k + j * n];
      M[i + j * N] = s;
    }
  for (size_t c = 0; c < 2; c++)
    for (size_t i = 0; i < n; i++) {
      M[i + (n + c) * N] = h->W[i + c * n];
      M[(n + c) + i * N] = h->V[i + c * n];
    }
  memcpy(MT, M, N * N * sizeof *M);
  if (curve_lu_factor(MT, N, h->piv) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "hopf curve", 0,
                            "the bordered A^2 + kappa I is singular (the "
                            "borders no longer fit: a step too long)");
  double b[BMAX];
  for (size_t c = 0; c < 2; c++) {
    memset(b, 0, N * sizeof *b);
    b[n + c] = 1.0;
    curve_lu_solve(MT, N, h->piv, b, 0);
    memcpy(h->Phi + c * n, b, n * sizeof *b);
    h->G[0 * 2 + c] = b[n];
    h->G[1 * 2 + c] = b[n + 1];
    memset(b, 0, N * sizeof *b);
    b[n + c] = 1.0;
    curve_lu_solve(MT, N, h->piv, b, 1);
    memcpy(h->Psi + c * n, b, n * sizeof *b);
  }
  return CYLSTAB_OK;
}

/* f, A and the bordered solution at z into the cache. */
static int evaluate(hopf_sys *h, const double *z, cylstab_diag *diag) {
  size_t n = h->n;
  h->valid = 0;
  int st = jac_at(h, z, z[h->ip], z[h->iq], h->A, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (h->ode.rhs(0.0, z, h->ode.p, h->f0, h->ode.user) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "hopf curve", 0,
                            "the right-hand side fails at %s = %.10g, %s = "
                            "%.10g",
                            PN(h->opts), z[h->ip], QN(h->opts), z[h->iq]);
  for (size_t i = 0; i < n; i++)
    if (!isfinite(h->f0[i]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "hopf curve", 0,
                              "non-finite right-hand side");
  st = bordered(h, h->A, z[h->ik], diag);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(h->zc, z, h->nz * sizeof *z);
  h->valid = 1;
  return CYLSTAB_OK;
}

static int cached(const hopf_sys *h, const double *z) {
  return h->valid && memcmp(h->zc, z, h->nz * sizeof *z) == 0;
}

static double norm_inf(const double *v, size_t n) {
  double m = 0.0;
  for (size_t i = 0; i < n; i++)
    m = fmax(m, fabs(v[i]));
  return m;
}

/* H_u = d/dx (A u), the x-part of the entry gradients, into H. */
static int hmat(hopf_sys *h, const double *z, const double *u, double *H,
                cylstab_diag *diag) {
  size_t n = h->n;
  double un = norm_inf(u, n);
  if (un == 0.0) {
    memset(H, 0, n * n * sizeof *H);
    return CYLSTAB_OK;
  }
  double hs = h->opts->fd_par_rel * fmax(1.0, norm_inf(z, n)) / un;
  double xp[NMAX], xm[NMAX];
  for (size_t i = 0; i < n; i++) {
    xp[i] = z[i] + hs * u[i];
    xm[i] = z[i] - hs * u[i];
  }
  int st = jac_at(h, xp, z[h->ip], z[h->iq], h->A1, diag);
  if (st == CYLSTAB_OK)
    st = jac_at(h, xm, z[h->ip], z[h->iq], h->A2, diag);
  if (st != CYLSTAB_OK)
    return st;
  for (size_t i = 0; i < n * n; i++)
    H[i] = (h->A1[i] - h->A2[i]) / (2.0 * hs);
  return CYLSTAB_OK;
}

/* dA/dp or dA/dq by central differences (which: 0 p, 1 q) into D. */
static int apar(hopf_sys *h, const double *z, int which, double *D,
                cylstab_diag *diag) {
  size_t n = h->n;
  size_t k = which ? h->iq : h->ip;
  double v = z[k], hs = h->opts->fd_par_rel * fmax(1.0, fabs(v));
  double pp = z[h->ip], qq = z[h->iq];
  int st = which ? jac_at(h, z, pp, qq + hs, h->A1, diag)
                 : jac_at(h, z, pp + hs, qq, h->A1, diag);
  if (st == CYLSTAB_OK)
    st = which ? jac_at(h, z, pp, qq - hs, h->A2, diag)
               : jac_at(h, z, pp - hs, qq, h->A2, diag);
  if (st != CYLSTAB_OK)
    return st;
  for (size_t i = 0; i < n * n; i++)
    D[i] = (h->A1[i] - h->A2[i]) / (2.0 * hs);
  return CYLSTAB_OK;
}

static void matvec(const double *A, size_t n, const double *x, double *y,
                   int transpose) {
  for (size_t i = 0; i < n; i++) {
    double s = 0.0;
    for (size_t k = 0; k < n; k++)
      s += (transpose ? A[k + i * n] : A[i + k * n]) * x[k];
    y[i] = s;
  }
}

/* f_p or f_q by central differences into fd. */
static int fpar(hopf_sys *h, const double *z, int which, double *fd,
                cylstab_diag *diag) {
  size_t n = h->n;
  size_t k = which ? h->iq : h->ip;
  double v = z[k], hs = h->opts->fd_par_rel * fmax(1.0, fabs(v));
  double fp[NMAX], fm[NMAX];
  double pp = z[h->ip], qq = z[h->iq];
  for (int s = 0; s < 2; s++) {
    double d = s == 0 ? hs : -hs;
    int st = which ? at(h, pp, qq + d, diag) : at(h, pp + d, qq, diag);
    if (st != CYLSTAB_OK)
      return st;
    if (h->ode.rhs(0.0, z, h->ode.p, s == 0 ? fp : fm, h->ode.user) != 0)
      return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "hopf curve", 0,
                              "the right-hand side fails near %s = %.10g, %s = "
                              "%.10g",
                              PN(h->opts), pp, QN(h->opts), qq);
  }
  for (size_t i = 0; i < n; i++)
    fd[i] = (fp[i] - fm[i]) / (2.0 * hs);
  return CYLSTAB_OK;
}

/* The full Jacobian (nz - 1 rows of the defining system, all four entries'
 * gradients into h->grad) at z, which must be the cache. Rows 0..n-1: f;
 * n, n+1: entries ia, ib; column major with leading dimension nz. */
static int jacobian(hopf_sys *h, const double *z, cylstab_diag *diag) {
  size_t n = h->n, nz = h->nz;
  double *J = h->Jfull;
  memset(J, 0, nz * nz * sizeof *J);
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++)
      J[i + j * nz] = h->A[i + j * n];
  double fp[NMAX], fq[NMAX];
  int st = fpar(h, z, 0, fp, diag);
  if (st == CYLSTAB_OK)
    st = fpar(h, z, 1, fq, diag);
  if (st == CYLSTAB_OK)
    st = apar(h, z, 0, h->Ap, diag);
  if (st == CYLSTAB_OK)
    st = apar(h, z, 1, h->Aq, diag);
  double Aphi[2][NMAX];
  for (size_t j = 0; j < 2 && st == CYLSTAB_OK; j++) {
    matvec(h->A, n, h->Phi + j * n, Aphi[j], 0);
    st = hmat(h, z, h->Phi + j * n, h->H[2 * j], diag);
    if (st == CYLSTAB_OK)
      st = hmat(h, z, Aphi[j], h->H[2 * j + 1], diag);
  }
  if (st != CYLSTAB_OK)
    return st;
  for (size_t i = 0; i < n; i++) {
    J[i + h->ip * nz] = fp[i];
    J[i + h->iq * nz] = fq[i];
  }
  double ATpsi[2][NMAX], t1[NMAX], t2[NMAX];
  for (size_t i = 0; i < 2; i++)
    matvec(h->A, n, h->Psi + i * n, ATpsi[i], 1);
  for (size_t i = 0; i < 2; i++)
    for (size_t j = 0; j < 2; j++) {
      double *row = h->grad + (2 * i + j) * ZMAX;
      const double *psi = h->Psi + i * n, *phi = h->Phi + j * n;
      /* x: psi^T H_{A phi} + (A^T psi)^T H_phi */
      for (size_t k = 0; k < n; k++) {
        double s = 0.0;
        for (size_t r = 0; r < n; r++)
          s += psi[r] * h->H[2 * j + 1][r + k * n] +
               ATpsi[i][r] * h->H[2 * j][r + k * n];
        row[k] = -s;
      }
      for (int w = 0; w < 2; w++) {
        const double *D = w == 0 ? h->Ap : h->Aq;
        matvec(D, n, Aphi[j], t1, 0);
        matvec(D, n, phi, t2, 0);
        double s = 0.0;
        for (size_t r = 0; r < n; r++)
          s += psi[r] * t1[r] + ATpsi[i][r] * t2[r];
        row[w == 0 ? h->ip : h->iq] = -s;
      }
      double s = 0.0;
      for (size_t r = 0; r < n; r++)
        s += psi[r] * phi[r];
      row[h->ik] = -s;
    }
  for (size_t c = 0; c < nz; c++) {
    J[n + c * nz] = h->grad[(size_t)h->ia * ZMAX + c];
    J[n + 1 + c * nz] = h->grad[(size_t)h->ib * ZMAX + c];
  }
  return CYLSTAB_OK;
}

/* ---- KINSOL callbacks ------------------------------------------------------
 */

static int kin_f(const double *u, double *F, void *user) {
  hopf_sys *h = user;
  size_t n = h->n, nz = h->nz;
  if (evaluate(h, u, &h->fail) != CYLSTAB_OK)
    return 1;
  memcpy(F, h->f0, n * sizeof *F);
  F[n] = h->G[h->ia];
  F[n + 1] = h->G[h->ib];
  double a = 0.0;
  for (size_t k = 0; k < nz; k++)
    a += h->wts[k] * h->tang[k] * (u[k] - h->zpred[k]);
  F[n + 2] = a;
  return 0;
}

static int kin_jac(const double *u, double *J, void *user) {
  hopf_sys *h = user;
  size_t nz = h->nz;
  if (!cached(h, u) && evaluate(h, u, &h->fail) != CYLSTAB_OK)
    return 1;
  if (jacobian(h, u, &h->fail) != CYLSTAB_OK)
    return 1;
  memcpy(J, h->Jfull, nz * nz * sizeof *J);
  for (size_t c = 0; c < nz; c++)
    J[(nz - 1) + c * nz] = h->wts[c] * h->tang[c];
  return 0;
}

/* ---- the interface --------------------------------------------------------
 */

static int h_correct(void *self, const double *z_pred, const double *z_init,
                     const double *t, const double *w, double *z, long *iters,
                     double *res, cylstab_diag *diag) {
  hopf_sys *h = self;
  h->zpred = z_pred;
  h->tang = t;
  h->wts = w;
  double u[ZMAX];
  memcpy(u, z_init != NULL ? z_init : z_pred, h->nz * sizeof *u);
  cylstab_diag_clear(&h->fail);
  int st = cylstab_newton_solve(h->newton, u, &h->fail, res, iters, diag);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(z, u, h->nz * sizeof *z);
  if (!cached(h, z))
    st = evaluate(h, z, diag);
  return st;
}

static int h_tangent(void *self, const double *z, const double *t_ref,
                     const double *w, int precise, double *t,
                     cylstab_diag *diag) {
  hopf_sys *h = self;
  (void)precise; /* central differences always: they are cheap here */
  size_t nz = h->nz;
  int st = cached(h, z) ? CYLSTAB_OK : evaluate(h, z, diag);
  if (st == CYLSTAB_OK)
    st = jacobian(h, z, diag);
  if (st != CYLSTAB_OK)
    return st;
  /* the null vector of the nz - 1 rows */
  double Jr[ZMAX * ZMAX];
  for (size_t c = 0; c < nz; c++)
    for (size_t r = 0; r + 1 < nz; r++)
      Jr[r + c * (nz - 1)] = h->Jfull[r + c * nz];
  curve_nullspace(Jr, nz - 1, nz, 1, t, h->nsw);
  double nrm = 0.0, dot = 0.0;
  for (size_t k = 0; k < nz; k++) {
    nrm += w[k] * t[k] * t[k];
    dot += w[k] * t[k] * t_ref[k];
  }
  nrm = sqrt(nrm);
  if (!(nrm > 0.0) || !isfinite(nrm))
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "hopf curve", 0,
                            "no tangent: the Jacobian is rank deficient");
  double sg = dot < 0.0 ? -1.0 : 1.0;
  for (size_t k = 0; k < nz; k++)
    t[k] *= sg / nrm;
  return CYLSTAB_OK;
}

/* l1 with hopf.h's steps scaled by f. */
static int l1_with(hopf_sys *h, const double *x, double omega, const double *qr,
                   const double *qi, const double *pr, const double *pi,
                   double f, double *l1) {
  cylstab_hopf_opts ho = h->opts->hopf;
  ho.h2 *= f;
  ho.h3 *= f;
  return cylstab_hopf_l1(&h->ode, x, omega, qr, qi, pr, pi, &ho, l1, NULL);
}

static double first_lyapunov(hopf_sys *h, const double *z) {
  size_t n = h->n;
  double kappa = z[h->ik];
  if (!(kappa > 0.0))
    return NAN;
  double omega = sqrt(kappa);
  /* the kernel columns with the larger norms */
  size_t jv = norm_inf(h->Phi, n) >= norm_inf(h->Phi + n, n) ? 0 : 1;
  size_t jw = norm_inf(h->Psi, n) >= norm_inf(h->Psi + n, n) ? 0 : 1;
  const double *v = h->Phi + jv * n, *u = h->Psi + jw * n;
  double qr[NMAX], qi[NMAX], pr[NMAX], pi[NMAX];
  matvec(h->A, n, v, qr, 0);
  matvec(h->A, n, u, pr, 1);
  for (size_t i = 0; i < n; i++) {
    qi[i] = omega * v[i];
    pi[i] = -omega * u[i];
  }
  if (at(h, z[h->ip], z[h->iq], NULL) != CYLSTAB_OK)
    return NAN;
  double a = NAN, b = NAN;
  if (l1_with(h, z, omega, qr, qi, pr, pi, 1.0, &a) != CYLSTAB_OK)
    return NAN;
  if (!h->opts->l1_richardson)
    return a;
  if (l1_with(h, z, omega, qr, qi, pr, pi, 0.5, &b) != CYLSTAB_OK)
    return NAN;
  return (4.0 * b - a) / 3.0;
}

static int h_tests(void *self, const double *z, double *g, cylstab_diag *diag) {
  hopf_sys *h = self;
  size_t n = h->n;
  int st = cached(h, z) ? CYLSTAB_OK : evaluate(h, z, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_eigen(h->ew, h->A, h->wr, h->wi, NULL, NULL, diag);
  if (st != CYLSTAB_OK)
    return st;
  double kappa = z[h->ik];
  /* the critical pair: the two smallest |lambda^2 + kappa| */
  double d[NMAX];
  for (size_t i = 0; i < n; i++)
    d[i] = cabs(cpow(h->wr[i] + I * h->wi[i], 2) + kappa);
  size_t c0 = 0;
  for (size_t i = 1; i < n; i++)
    if (d[i] < d[c0])
      c0 = i;
  size_t c1 = c0 == 0 ? 1 : 0;
  for (size_t i = 0; i < n; i++)
    if (i != c0 && d[i] < d[c1])
      c1 = i;
  h->crit[0] = (int)c0;
  h->crit[1] = (int)c1;
  double complex zh = 1.0, hh = 1.0;
  for (size_t i = 0; i < n; i++) {
    if (i == c0 || i == c1)
      continue;
    double complex li = h->wr[i] + I * h->wi[i];
    zh *= li / fmax(1.0, cabs(li));
    for (size_t j = i + 1; j < n; j++) {
      if (j == c0 || j == c1)
        continue;
      double complex lj = h->wr[j] + I * h->wi[j];
      hh *= (li + lj) / fmax(1.0, cabs(li) + cabs(lj));
    }
  }
  h->l1 = first_lyapunov(h, z);
  g[T_BT] = kappa;
  g[T_ZH] = creal(zh);
  g[T_HH] = creal(hh);
  g[T_GH] = h->l1;
  return CYLSTAB_OK;
}

static int h_genuine(void *self, size_t k) {
  hopf_sys *h = self;
  if (k != T_HH)
    return 1;
  /* the pair of the rest with the smallest |lambda_i + lambda_j| must be a
   * complex pair (two real ones are a neutral saddle) */
  size_t n = h->n, bi = 0, bj = 0;
  double best = HUGE_VAL;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      if ((int)i == h->crit[0] || (int)i == h->crit[1] ||
          (int)j == h->crit[0] || (int)j == h->crit[1])
        continue;
      double s = hypot(h->wr[i] + h->wr[j], h->wi[i] + h->wi[j]);
      if (s < best) {
        best = s;
        bi = i;
        bj = j;
      }
    }
  if (!isfinite(best))
    return 0;
  double mag = fmax(1.0, hypot(h->wr[bi], h->wi[bi]));
  return fabs(h->wi[bi]) > h->opts->imag_min * mag &&
         fabs(h->wi[bj]) > h->opts->imag_min * mag;
}

static int h_fill(void *self, const double *z, cylstab_curve_point *pt,
                  cylstab_diag *diag) {
  hopf_sys *h = self;
  (void)diag;
  size_t n = h->n;
  double kappa = z[h->ik];
  pt->orbit.n = n;
  pt->orbit.m = 1;
  memcpy(pt->orbit.x, z, n * sizeof *z);
  pt->kappa = kappa;
  pt->omega = kappa > 0.0 ? sqrt(kappa) : NAN;
  pt->orbit.period = kappa > 0.0 ? 2.0 * CURVE_PI / pt->omega : NAN;
  pt->l1 = h->l1;
  pt->angle = NAN;
  for (size_t i = 0; i < n; i++) {
    pt->eig_re[i] = h->wr[i];
    pt->eig_im[i] = h->wi[i];
  }
  return CYLSTAB_OK;
}

/* New borders from the null vectors at z, and the two entries. */
static int h_accept(void *self, const double *z, cylstab_diag *diag) {
  hopf_sys *h = self;
  size_t n = h->n;
  int st = cached(h, z) ? CYLSTAB_OK : evaluate(h, z, diag);
  if (st != CYLSTAB_OK)
    return st;
  double V[2 * NMAX], W[2 * NMAX];
  memcpy(V, h->Phi, 2 * n * sizeof *V);
  memcpy(W, h->Psi, 2 * n * sizeof *W);
  if (curve_orth(V, n, 2) == 0 && curve_orth(W, n, 2) == 0) {
    memcpy(h->V, V, 2 * n * sizeof *V);
    memcpy(h->W, W, 2 * n * sizeof *W);
    if ((st = evaluate(h, z, diag)) != CYLSTAB_OK)
      return st;
  }
  if ((st = jacobian(h, z, diag)) != CYLSTAB_OK)
    return st;
  /* the kernel of [A f_p f_q] and the entries' gradients along it */
  size_t nz = h->nz, nc = n + 2;
  double Jf[NMAX * (NMAX + 2)], K[2 * (NMAX + 2)], S[4 * 3];
  for (size_t c = 0; c < nc; c++)
    for (size_t r = 0; r < n; r++)
      Jf[r + c * n] = h->Jfull[r + c * nz];
  curve_nullspace(Jf, n, nc, 2, K, h->nsw);
  for (size_t e = 0; e < 4; e++) {
    const double *row = h->grad + e * ZMAX;
    for (size_t c = 0; c < 2; c++) {
      double s = 0.0;
      for (size_t k = 0; k < nc; k++)
        s += row[k] * K[k + c * nc];
      S[e * 3 + c] = s;
    }
    S[e * 3 + 2] = row[h->ik];
  }
  curve_pick_pair(S, 4, 3, &h->ia, &h->ib);
  return CYLSTAB_OK;
}

/* The first call records the borders and entries, later calls restore
 * them. */
static void h_rewind(void *self) {
  hopf_sys *h = self;
  size_t k = 2 * h->n;
  if (!h->saved) {
    memcpy(h->V0, h->V, k * sizeof *h->V);
    memcpy(h->W0, h->W, k * sizeof *h->W);
    h->ia0 = h->ia;
    h->ib0 = h->ib;
    h->saved = 1;
    return;
  }
  memcpy(h->V, h->V0, k * sizeof *h->V);
  memcpy(h->W, h->W0, k * sizeof *h->W);
  h->ia = h->ia0;
  h->ib = h->ib0;
  h->valid = 0;
}

static void h_weights(void *self, const double *z, double *w) {
  hopf_sys *h = self;
  (void)z;
  for (size_t k = 0; k < h->nz; k++)
    w[k] = 1.0;
  w[h->ip] = 1.0 / (h->opts->p_scale * h->opts->p_scale);
  w[h->iq] = 1.0 / (h->opts->q_scale * h->opts->q_scale);
}

static void h_destroy(void *self) {
  hopf_sys *h = self;
  if (h == NULL)
    return;
  cylstab_newton_free(h->newton);
  cylstab_eigen_work_free(h->ew);
  free(h);
}

int curve_hopf_sys_create(const cylstab_curve_problem *pb, curve_q *qc,
                          const cylstab_hopf_point *start,
                          const cylstab_curve_opts *opts, curve_sys *sys,
                          double **z0, cylstab_diag *diag) {
  *z0 = NULL;
  size_t n = pb->ode.n;
  if (n < 2 || n > NMAX || start->n != n)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "hopf curve", 0,
                            "need 2 <= n <= %d and a Hopf point of the same "
                            "dimension (ODE %zu, point %zu)",
                            NMAX, n, start->n);
  if (!(start->omega > 0.0) || !isfinite(start->omega) || !isfinite(start->p) ||
      !isfinite(norm_inf(start->x, n)))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "hopf curve", 0,
                            "the start needs a finite p and x and omega > 0 "
                            "(got p = %g, omega = %g)",
                            start->p, start->omega);
  hopf_sys *h = calloc(1, sizeof *h);
  double *z = calloc(n + 3, sizeof *z);
  if (h == NULL || z == NULL) {
    free(h);
    free(z);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "hopf curve", 0,
                            "out of memory");
  }
  h->ode = pb->ode;
  h->qc = qc;
  h->opts = opts;
  h->n = n;
  h->nz = n + 3;
  h->ip = n;
  h->iq = n + 1;
  h->ik = n + 2;
  memcpy(z, start->x, n * sizeof *z);
  z[h->ip] = start->p;
  z[h->iq] = pb->q;
  z[h->ik] = start->omega * start->omega;
  cylstab_newton_opts no;
  cylstab_newton_opts_default(&no);
  no.ftol = opts->newton_tol;
  no.max_iter = opts->newton_max_iter;
  int st = cylstab_eigen_work_create(n, &h->ew, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_newton_create(h->nz, &no, kin_f, kin_jac, h, &h->newton, diag);
  /* initial borders: the singular vectors of A^2 + kappa I at the start */
  if (st == CYLSTAB_OK)
    st = jac_at(h, z, z[h->ip], z[h->iq], h->A, diag);
  if (st == CYLSTAB_OK) {
    double B[NMAX * NMAX];
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++) {
        double s = i == j ? z[h->ik] : 0.0;
        for (size_t k = 0; k < n; k++)
          s += h->A[i + k * n] * h->A[k + j * n];
        B[i + j * n] = s;
      }
    st = curve_border_svd(B, n, 2, h->V, h->W, diag);
  }
  if (st == CYLSTAB_OK)
    st = h_accept(h, z, diag);
  if (st != CYLSTAB_OK) {
    h_destroy(h);
    free(z);
    return st;
  }
  memset(sys, 0, sizeof *sys);
  sys->self = h;
  sys->nz = h->nz;
  sys->ip = h->ip;
  sys->iq = h->iq;
  sys->ntest = NTEST;
  sys->test_label[T_BT] = CYLSTAB_CL_BT;
  sys->test_label[T_ZH] = CYLSTAB_CL_ZH;
  sys->test_label[T_HH] = CYLSTAB_CL_HH;
  sys->test_label[T_GH] = CYLSTAB_CL_GH;
  sys->correct = h_correct;
  sys->tangent = h_tangent;
  sys->tests = h_tests;
  sys->genuine = h_genuine;
  sys->fill = h_fill;
  sys->accept = h_accept;
  sys->rewind = h_rewind;
  sys->weights = h_weights;
  sys->destroy = h_destroy;
  *z0 = z;
  return CYLSTAB_OK;
}
