/* LPC, PD and NS curves of periodic orbits in (p, q) by multiple shooting.
 *
 * Unknowns z = (x_0 .. x_{M-1}, T, p, q [, kappa]) (N = M n + 3, plus
 * kappa for NS); equations: the M n shooting equations x_{i+1} -
 * phi(x_i, T/M; p, q) = 0 and the phase condition <f(x_ref), x_0 - x_ref>
 * = 0 of periodic.h (F, M n + 1 rows), the condition g = 0 of
 * curve_cond.c (1 row, or 2 of the 4 entries of G for NS), and the
 * pseudo-arclength row. This is the minimally augmented formulation
 * (Govaerts 2000, ch. 7; MatCont's LPC/PD/NS curves use it with
 * collocation, AUTO-07p's with the full extended systems), here on
 * multiple shooting; see Kuznetsov 3rd ed., sec. 10.3.
 *
 * The Newton iteration (why it is built this way). The Jacobian of F is
 * the shooting Jacobian (segment matrices Phi_i, d phi_i/dp and, by
 * central differences of state flows in q, d phi_i/dq): one flow of the
 * variational system per segment, as periodic.h. The rows of g need
 * second derivatives of the flow: differentiated column by column, each
 * of the N unknowns would cost a monodromy (N = 27 for the cylinder with
 * M = 4). They are never formed. F_z (M n + 1 rows, N columns) has a
 * two-dimensional kernel K; a Newton correction is
 *   dz = D0 + K a,   F_z D0 = -F,
 * and only the derivatives of g along D0, K_1 and K_2 enter the small
 * system for a (and dkappa) that the g rows and the arclength row leave:
 *   g + g'[D0] + g'[K] a + g_kappa dkappa = 0,
 *   r + c.D0 + c.K a + c_kappa dkappa = 0      (c = w .* t),
 * exactly the Newton step of the full system (a Schur complement onto the
 * kernel). K and D0 come from one LU of [F_z; K_ref^T] (K_ref a basis of
 * the kernel at an earlier point, so that K_ref^T K = I fixes the basis
 * smoothly along the curve); each derivative g'[d] is a forward difference
 * along d through curve_cond.c's formula, one flow of kt vectors (1 for
 * LPC and PD, 4 for NS, plus the state) through the perturbed orbit. With
 * cycle_jac = BROYDEN the derivatives along K are taken once per point
 * (at the tangent, where they are needed anyway) and corrected by Broyden's
 * rank-one update during the next correction; only g'[D0] is recomputed
 * each iteration. The tangent is K b with b the null vector of [g'[K]
 * g_kappa]. LPC curves need the kernel form: there F_XT alone is singular,
 * so eliminating the orbit at fixed (p, q) would not work.
 *
 * Convergence, on the residual or on the correction (as AUTO judges it on
 * the corrections, MatCont on both). The shooting, phase and arclength
 * rows reach newton_tol like the shooter's; the condition's rows need not:
 * they are a function of the monodromy, whose entries carry the
 * integration noise of the variational flows (CVODE re-chooses its steps
 * when x_0 moves), and that noise grows along some curves far beyond
 * rtol. On the NS curve of the cylinder in (nu, delta) at rtol 1e-12:
 * perturbing x_0 by 1e-13 relative moves entries of M by 1.5e-10 at
 * delta = 88 and 2.2e-9 at delta = 17 (|M| ~ 1.8; 4e-10 at rtol 1e-13,
 * 1.6e-11 at 1e-14), and G by 1e-10 and 3e-9: the condition's residual
 * stayed at 1e-10..7e-9 while the Newton corrections were 1e-11..5e-11,
 * each correction step failed after newton_max_iter iterations and the
 * curve stopped at delta = 17.3. So an iterate is also converged when the
 * correction that produced it was at most newton_tol in the arclength
 * norm (relative to max(1, |z|) in that norm) and the noise-free rows are
 * within newton_tol (each relative to its scale max(1, sum_j |J_ij|
 * |z_j|), as newton.h: a fold of cycles of radius 1e4 has shooting
 * residuals of 3e-8 at its rounding and integration noise, and failed at
 * its start with the absolute test): the point is then
 * fixed to newton_tol, the condition's residual being its noise (the same
 * points corrected with flows at rtol 1e-14 move by < 4.1e-11 in nu and
 * reach residuals ~1e-12; tests/slow/test_model_curve.c checks one).
 *
 * References (phase x_ref, K_ref, the borders) are those of an earlier
 * point: x_ref is updated at every accepted point, K_ref and the borders
 * only when they have drifted (the columns of K, Phi, Psi grow beyond
 * REF_GROWTH), so that g and its derivatives along K stay the same
 * functions from one point to the next.
 *
 * Test functions, from the multipliers (eigenvalues of M; the trivial one,
 * nearest to 1, and the critical ones left out, "the rest"): NS: R1..R4
 * (kappa - 1, kappa + 1, kappa + 1/2, kappa), LPNS (prod of mu - 1 over the
 * rest), PDNS (prod of mu + 1), NSNS (prod of mu_i mu_j - 1 over pairs of
 * the rest: a pair on the unit circle; a real pair mu, 1/mu is a neutral
 * saddle and is discarded); PD: LPPD (mu - 1), PDNS (mu_i mu_j - 1); LPC:
 * LPPD (mu + 1), LPNS (mu_i mu_j - 1). */
#include "curve_impl.h"

#include "cylstab/core/linalg.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* K_ref and the borders are renewed when a column of K, Phi or Psi has
 * grown beyond this (they are 1 when the references fit exactly; 2 is an
 * angle of 60 degrees, still far from singular). */
#define REF_GROWTH 2.0
/* |kappa| up to 1 + KAPPA_EDGE still has an angle (0 or pi): a point
 * located on R1 or R2 lies within the location's tolerance of |kappa| = 1,
 * on either side. */
#define KAPPA_EDGE 1e-6

enum { NMAX = CYLSTAB_ORBIT_MAX_N };

typedef struct cyc_sys {
  int kind;
  cylstab_ode ode;
  curve_q *qc;
  const cylstab_curve_opts *opts;
  size_t n, m, mn, N, nz, ip, iq, ik, iT;
  size_t ne, kt; /* entries of G (1 or 4), vectors of dM */
  curve_flow *fl;
  curve_cond cond;
  int ia, ib; /* NS: the entries used */
  double xref[NMAX], fref[NMAX];
  double *Kref;    /* N x 2 */
  double S[4 * 3]; /* dG_e along K_1, K_2, kappa */
  int S_valid;
  int S_recent; /* S is fresh from the iteration that converged at zc */
  /* the start's references (rewind) */
  double *Kref0;
  curve_cond cond0;
  int ia0, ib0, saved;
  /* the evaluation at zc */
  double *zc;
  int valid, kvalid;
  double *xend, *Phi, *zp, *zq, *F, *Fz, *M, *f0, *K, *D0;
  double res;
  /* the weighted norm of the last Newton correction of the last
   * correction (0 when none was needed), divided by max(1, |z|) in that
   * norm once accepted */
  double step;
  double mre[NMAX], mim[NMAX];
  /* work */
  double *Q, *xa, *xb, *U, *MU0, *MU1, *zt, *mt, *rhs;
  size_t *piv;
  unsigned char *mask;
  cylstab_eigen_work *ew;
} cyc_sys;

static double max_abs(const double *v, size_t n) {
  double r = 0.0;
  for (size_t i = 0; i < n; i++)
    r = fmax(r, fabs(v[i]));
  return isfinite(r) ? r : HUGE_VAL;
}

/* max_i |F_i| / max(1, sum_j |F_z,ij| |u_j|) over the shooting and phase
 * rows at the cache (HUGE_VAL if not finite) */
static double row_residual(const cyc_sys *c, const double *u) {
  size_t R = c->mn + 1;
  double res = 0.0;
  for (size_t i = 0; i < R; i++) {
    double sc = 0.0;
    for (size_t j = 0; j < c->N; j++)
      sc += fabs(c->Fz[i + j * R]) * fabs(u[j]);
    res = fmax(res, fabs(c->F[i]) / (isfinite(sc) ? fmax(1.0, sc) : 1.0));
  }
  return isfinite(res) ? res : HUGE_VAL;
}

static int set_q(cyc_sys *c, double q, cylstab_diag *diag) {
  return curve_q_set(c->qc, q, diag);
}

static int rhs_at(cyc_sys *c, const double *x, double p, double *f,
                  cylstab_diag *diag) {
  if (c->ode.rhs(0.0, x, p, f, c->ode.user) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "cycle curve", 0,
                            "the right-hand side fails at %s = %.10g",
                            PN(c->opts), p);
  for (size_t i = 0; i < c->n; i++)
    if (!isfinite(f[i]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "cycle curve", 0,
                              "non-finite right-hand side at %s = %.10g",
                              PN(c->opts), p);
  return CYLSTAB_OK;
}

/* M = Phi_{m-1} ... Phi_0 into c->M. */
static void monodromy(cyc_sys *c) {
  size_t n = c->n;
  memcpy(c->M, c->Phi, n * n * sizeof *c->M);
  for (size_t i = 1; i < c->m; i++) {
    const double *ph = c->Phi + i * n * n;
    for (size_t col = 0; col < n; col++)
      for (size_t r = 0; r < n; r++) {
        double acc = 0.0;
        for (size_t k = 0; k < n; k++)
          acc += ph[r + k * n] * c->M[k + col * n];
        c->mt[r + col * n] = acc;
      }
    memcpy(c->M, c->mt, n * n * sizeof *c->M);
  }
}

/* Flows, F, F_z, M, f(x_0) and (with_cond) the condition at z into the
 * cache. */
static int evaluate_part(cyc_sys *c, const double *z, int with_cond,
                         cylstab_diag *diag) {
  size_t n = c->n, m = c->m, mn = c->mn, N = c->N;
  c->valid = c->kvalid = 0;
  double T = z[c->iT], p = z[c->ip], q = z[c->iq], dt = T / (double)m;
  if (!(T > 0.0) || !isfinite(T))
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cycle curve", 0,
                            "non-positive period %.6g in the iteration", T);
  int st = set_q(c, q, diag);
  for (size_t i = 0; i < m && st == CYLSTAB_OK; i++)
    st = curve_flow_var(c->fl, z + i * n, dt, p, c->xend + i * n,
                        c->Phi + i * n * n, c->zp + i * n, diag);
  /* d phi_i/dq by central differences of the state flows */
  double hq = c->opts->fd_par_rel * fmax(1.0, fabs(q));
  if (st == CYLSTAB_OK)
    st = set_q(c, q + hq, diag);
  for (size_t i = 0; i < m && st == CYLSTAB_OK; i++)
    st = curve_flow_state(c->fl, z + i * n, dt, p, c->xa + i * n, diag);
  if (st == CYLSTAB_OK)
    st = set_q(c, q - hq, diag);
  for (size_t i = 0; i < m && st == CYLSTAB_OK; i++)
    st = curve_flow_state(c->fl, z + i * n, dt, p, c->xb + i * n, diag);
  if (st == CYLSTAB_OK)
    st = set_q(c, q, diag);
  if (st != CYLSTAB_OK)
    return st;
  for (size_t k = 0; k < mn; k++)
    c->zq[k] = (c->xa[k] - c->xb[k]) / (2.0 * hq);
  /* F and F_z (leading dimension mn + 1) */
  size_t R = mn + 1;
  memset(c->Fz, 0, R * N * sizeof *c->Fz);
  double fe[NMAX];
  for (size_t i = 0; i < m; i++) {
    size_t in = (i + 1) % m;
    const double *ph = c->Phi + i * n * n;
    for (size_t k = 0; k < n; k++)
      c->F[i * n + k] = z[in * n + k] - c->xend[i * n + k];
    for (size_t col = 0; col < n; col++)
      for (size_t r = 0; r < n; r++)
        c->Fz[(i * n + r) + (i * n + col) * R] -= ph[r + col * n];
    for (size_t r = 0; r < n; r++)
      c->Fz[(i * n + r) + (in * n + r) * R] += 1.0;
    if ((st = rhs_at(c, c->xend + i * n, p, fe, diag)) != CYLSTAB_OK)
      return st;
    for (size_t r = 0; r < n; r++) {
      c->Fz[(i * n + r) + c->iT * R] = -fe[r] / (double)m;
      c->Fz[(i * n + r) + c->ip * R] = -c->zp[i * n + r];
      c->Fz[(i * n + r) + c->iq * R] = -c->zq[i * n + r];
    }
  }
  double ph = 0.0;
  for (size_t k = 0; k < n; k++) {
    ph += c->fref[k] * (z[k] - c->xref[k]);
    c->Fz[mn + k * R] = c->fref[k];
  }
  c->F[mn] = ph;
  monodromy(c);
  if ((st = rhs_at(c, z, p, c->f0, diag)) != CYLSTAB_OK)
    return st;
  if (!with_cond)
    return CYLSTAB_OK;
  double kappa = c->kind == CYLSTAB_CURVE_NS ? z[c->ik] : 0.0;
  if (curve_cond_eval(&c->cond, c->M, c->f0, kappa) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cycle curve", 0,
                            "the bordered %s matrix is singular (the borders "
                            "no longer fit: a step too long)",
                            cylstab_curve_kind_name(c->kind));
  memcpy(c->zc, z, c->nz * sizeof *z);
  c->valid = 1;
  return CYLSTAB_OK;
}

static int evaluate(cyc_sys *c, const double *z, cylstab_diag *diag) {
  return evaluate_part(c, z, 1, diag);
}

static int cached(const cyc_sys *c, const double *z) {
  return c->valid && memcmp(c->zc, z, c->nz * sizeof *z) == 0;
}

/* The condition's values: g[0] (PD, LPC) or g[0..1] = G_ia, G_ib. */
static void g_sel(const cyc_sys *c, const double *G, double *g) {
  if (c->kind == CYLSTAB_CURVE_NS) {
    g[0] = G[c->ia];
    g[1] = G[c->ib];
  } else {
    g[0] = G[0];
  }
}

/* K (N x 2) and D0 (N) from [F_z; K_ref^T] at the cache. */
static int kernel(cyc_sys *c, cylstab_diag *diag) {
  size_t mn = c->mn, N = c->N, R = mn + 1;
  double *Q = c->Q;
  for (size_t col = 0; col < N; col++) {
    for (size_t r = 0; r < R; r++)
      Q[r + col * N] = c->Fz[r + col * R];
    Q[R + col * N] = c->Kref[col];
    Q[R + 1 + col * N] = c->Kref[col + N];
  }
  if (curve_lu_factor(Q, N, c->piv) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cycle curve", 0,
                            "the shooting Jacobian bordered by the kernel "
                            "reference is singular");
  for (size_t j = 0; j < 3; j++) {
    double *b = j == 0 ? c->D0 : c->K + (j - 1) * N;
    memset(b, 0, N * sizeof *b);
    if (j == 0)
      for (size_t r = 0; r < R; r++)
        b[r] = -c->F[r];
    else
      b[R + j - 1] = 1.0;
    curve_lu_solve(Q, N, c->piv, b, 0);
  }
  if (!isfinite(max_abs(c->K, 2 * N)) || !isfinite(max_abs(c->D0, N)))
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cycle curve", 0,
                            "non-finite kernel of the shooting Jacobian");
  c->kvalid = 1;
  return CYLSTAB_OK;
}

/* M(z') U, z' = z + eps d (d over the N orbit unknowns; d == NULL: z
 * itself), by flows of the state and the kt vectors U; df0 (LPC) the
 * difference quotient of f(x_0). Leaves q as it found it (z's). */
static int flow_vectors(cyc_sys *c, const double *z, const double *d,
                        double eps, double *MU, double *df0,
                        cylstab_diag *diag) {
  size_t n = c->n, m = c->m, N = c->N;
  for (size_t k = 0; k < N; k++)
    c->zt[k] = z[k] + (d != NULL ? eps * d[k] : 0.0);
  double T = c->zt[c->iT], p = c->zt[c->ip], q = c->zt[c->iq];
  int st = set_q(c, q, diag);
  memcpy(MU, c->U, n * c->kt * sizeof *MU);
  double xe[NMAX];
  for (size_t i = 0; i < m && st == CYLSTAB_OK; i++)
    st = curve_flow_tan(c->fl, c->zt + i * n, MU, T / (double)m, p, xe, MU,
                        diag);
  if (st == CYLSTAB_OK && df0 != NULL && d != NULL) {
    double f1[NMAX];
    st = rhs_at(c, c->zt, p, f1, diag);
    for (size_t i = 0; i < n && st == CYLSTAB_OK; i++)
      df0[i] = (f1[i] - c->f0[i]) / eps;
  }
  int st2 = set_q(c, z[c->iq], diag);
  return st != CYLSTAB_OK ? st : st2;
}

/* Directional derivatives of every entry of G along nd directions (N
 * values each) at the cache point z: dG[j * 4 + e]. */
/* Forward differences from the base M U (the product with the monodromy
 * already computed: no flow), or (central) central differences with the
 * step fd_par_rel, for the precise tangent: the base's integration error
 * differs from the perturbed flows' and limits forward differences to
 * about rtol / fd_rel ~ 1e-6, central ones reach ~rtol / fd_par_rel. */
static int dirder(cyc_sys *c, const double *z, const double *w,
                  const double *const *dirs, size_t nd, int central, double *dG,
                  cylstab_diag *diag) {
  size_t n = c->n, kt = c->kt;
  curve_cond_vectors(&c->cond, c->M, c->U);
  int st = CYLSTAB_OK;
  for (size_t j = 0; j < kt; j++)
    for (size_t i = 0; i < n; i++) {
      double acc = 0.0;
      for (size_t k = 0; k < n; k++)
        acc += c->M[i + k * n] * c->U[k + j * n];
      c->MU0[i + j * n] = acc;
    }
  double kappa = c->kind == CYLSTAB_CURVE_NS ? z[c->ik] : 0.0;
  double df0[NMAX] = {0}, df1[NMAX] = {0};
  for (size_t j = 0; j < nd; j++) {
    const double *d = dirs[j];
    double nrm = 0.0;
    for (size_t k = 0; k < c->N; k++)
      nrm += w[k] * d[k] * d[k];
    nrm = sqrt(nrm);
    if (!(nrm > 0.0)) {
      memset(dG + j * 4, 0, 4 * sizeof *dG);
      continue;
    }
    double eps = (central ? c->opts->fd_par_rel : c->opts->fd_rel) / nrm;
    st = flow_vectors(c, z, d, eps, c->MU1, df0, diag);
    if (st != CYLSTAB_OK)
      return st;
    if (central) {
      double *mu2 = c->MU0; /* the base is not needed: reuse its space */
      st = flow_vectors(c, z, d, -eps, mu2, df1, diag);
      if (st != CYLSTAB_OK)
        return st;
      for (size_t k = 0; k < n * kt; k++)
        c->MU1[k] = (c->MU1[k] - mu2[k]) / (2.0 * eps);
      for (size_t k = 0; k < n; k++)
        df0[k] = 0.5 * (df0[k] + df1[k]); /* (f(+) - f(-)) / 2 eps */
    } else {
      for (size_t k = 0; k < n * kt; k++)
        c->MU1[k] = (c->MU1[k] - c->MU0[k]) / eps;
    }
    curve_cond_dg(&c->cond, c->M, kappa, c->MU1, df0, dG + j * 4);
  }
  return CYLSTAB_OK;
}

/* S (entries along K_1, K_2; kappa) at the cache, with its kernel. */
static int compute_S(cyc_sys *c, const double *z, const double *w, int central,
                     cylstab_diag *diag) {
  double dG[2 * 4];
  const double *dirs[2] = {c->K, c->K + c->N};
  int st = dirder(c, z, w, dirs, 2, central, dG, diag);
  if (st != CYLSTAB_OK)
    return st;
  double dk[4] = {0};
  if (c->kind == CYLSTAB_CURVE_NS)
    curve_cond_dkappa(&c->cond, c->M, dk);
  for (size_t e = 0; e < c->ne; e++) {
    c->S[e * 3 + 0] = dG[0 * 4 + e];
    c->S[e * 3 + 1] = dG[1 * 4 + e];
    c->S[e * 3 + 2] = dk[e];
  }
  c->S_valid = 1;
  return CYLSTAB_OK;
}

static size_t sel_entry(const cyc_sys *c, size_t r) {
  return c->kind == CYLSTAB_CURVE_NS ? (size_t)(r == 0 ? c->ia : c->ib) : 0;
}

/* ---- the interface --------------------------------------------------------
 */

static int c_correct(void *self, const double *z_pred, const double *z_init,
                     const double *t, const double *w, double *z, long *iters,
                     double *res, cylstab_diag *diag) {
  cyc_sys *c = self;
  size_t N = c->N, nz = c->nz, ng = c->kind == CYLSTAB_CURVE_NS ? 2 : 1;
  int ns = c->kind == CYLSTAB_CURVE_NS;
  double *u = c->rhs; /* the iterate, nz values */
  memcpy(u, z_init != NULL ? z_init : z_pred, nz * sizeof *u);
  double gpred[2] = {0, 0}, a_prev[3] = {0, 0, 0};
  double step_last = HUGE_VAL; /* weighted norm of the last correction */
  int have_pred = 0, fresh_last = 0;
  long it = 0;
  c->S_recent = 0;
  c->step = 0.0;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  for (;; it++) {
    int st = evaluate(c, u, &d);
    if (st != CYLSTAB_OK) {
      *iters = it;
      return cylstab_diag_set(
          diag, st == CYLSTAB_ERR_NOMEM ? st : CYLSTAB_ERR_NOCONV,
          "cycle curve", d.raw_flag, "Newton iteration %ld: %s", it, d.message);
    }
    double g[2];
    g_sel(c, c->cond.G, g);
    /* the residuals relative to the problem's scale (as newton.h): the
     * shooting and phase rows and the arclength row each against max(1,
     * sum_j |J_ij| |u_j|), the size of the terms the row sums; the
     * condition's rows, functions of the monodromy (unchanged by a scaling
     * of the state), as they are */
    double r = 0.0, r_scale = 0.0, u_norm = 0.0;
    for (size_t k = 0; k < nz; k++) {
      r += w[k] * t[k] * (u[k] - z_pred[k]);
      r_scale += fabs(w[k] * t[k]) * fabs(u[k]);
      u_norm += w[k] * u[k] * u[k];
    }
    double rF = row_residual(c, u), rg = max_abs(g, ng);
    double ra = fabs(r) / (isfinite(r_scale) ? fmax(1.0, r_scale) : 1.0);
    if (!isfinite(ra))
      ra = HUGE_VAL;
    u_norm = isfinite(u_norm) ? fmax(1.0, sqrt(u_norm)) : 1.0;
    c->res = fmax(fmax(rF, rg), ra);
    /* converged: every row within newton_tol, or (the condition's rows at
     * their noise floor) the last correction moved the point by at most
     * newton_tol relative to its size, max(1, |u|), in the weighted norm
     * while the rows free of that noise (shooting, phase, arclength) are
     * within newton_tol */
    int conv = c->res <= c->opts->newton_tol ||
               (step_last <= c->opts->newton_tol * u_norm &&
                fmax(rF, ra) <= c->opts->newton_tol);
    if (conv) {
      *iters = it;
      *res = c->res;
      /* the last correction as the test judged it, relative to u's size */
      c->step = it > 0 ? step_last / u_norm : 0.0;
      memcpy(z, u, nz * sizeof *z);
      /* Newton's last S is from one short step before: good enough for
       * the tangent of an ordinary step (not for a precise one) */
      c->S_recent = fresh_last ||
                    (it > 0 && c->opts->cycle_jac == CYLSTAB_CURVE_JAC_BROYDEN);
      return kernel(c, diag);
    }
    if (it >= c->opts->newton_max_iter || !isfinite(c->res)) {
      *iters = it;
      return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cycle curve", 0,
                              "Newton did not converge in %ld iterations "
                              "(shooting residual %.3g relative to its rows' "
                              "scale, %s condition %.3g, newton_tol %.3g)",
                              it, rF, cylstab_curve_kind_name(c->kind), rg,
                              c->opts->newton_tol);
    }
    /* Broyden: what the last step predicted for g against what it got */
    if (have_pred && c->opts->cycle_jac == CYLSTAB_CURVE_JAC_BROYDEN) {
      double aa = a_prev[0] * a_prev[0] + a_prev[1] * a_prev[1];
      if (aa > 0.0)
        for (size_t rr = 0; rr < ng; rr++) {
          size_t e = sel_entry(c, rr);
          double err = g[rr] - gpred[rr];
          c->S[e * 3 + 0] += err * a_prev[0] / aa;
          c->S[e * 3 + 1] += err * a_prev[1] / aa;
        }
    }
    if ((st = kernel(c, &d)) != CYLSTAB_OK) {
      *iters = it;
      return cylstab_diag_set(diag, st, "cycle curve", 0, "%s", d.message);
    }
    const double *dirs[3];
    size_t nd = 0;
    int fresh = c->opts->cycle_jac == CYLSTAB_CURVE_JAC_NEWTON || it == 0 ||
                !c->S_valid;
    int use_d0 = rF > 0.0;
    if (use_d0)
      dirs[nd++] = c->D0;
    if (fresh) {
      dirs[nd++] = c->K;
      dirs[nd++] = c->K + N;
    }
    double dG[3 * 4] = {0};
    if (nd > 0 && (st = dirder(c, u, w, dirs, nd, 0, dG, &d)) != CYLSTAB_OK) {
      *iters = it;
      return cylstab_diag_set(diag, st, "cycle curve", d.raw_flag,
                              "Newton iteration %ld: %s", it, d.message);
    }
    size_t j0 = use_d0 ? 1 : 0;
    if (fresh) {
      double dk[4] = {0};
      if (ns)
        curve_cond_dkappa(&c->cond, c->M, dk);
      for (size_t e = 0; e < c->ne; e++) {
        c->S[e * 3 + 0] = dG[j0 * 4 + e];
        c->S[e * 3 + 1] = dG[(j0 + 1) * 4 + e];
        c->S[e * 3 + 2] = dk[e];
      }
      c->S_valid = 1;
    }
    fresh_last = fresh;
    /* the reduced system in (a_1, a_2 [, dkappa]) */
    size_t nr = ns ? 3 : 2;
    double A[9], b[3];
    size_t piv[3];
    for (size_t rr = 0; rr < ng; rr++) {
      size_t e = sel_entry(c, rr);
      double gd0 = use_d0 ? dG[e] : 0.0;
      for (size_t col = 0; col < nr; col++)
        A[rr + col * nr] = c->S[e * 3 + col];
      b[rr] = -(g[rr] + gd0);
    }
    double cK1 = 0.0, cK2 = 0.0, cD = 0.0;
    for (size_t k = 0; k < N; k++) {
      double ck = w[k] * t[k];
      cK1 += ck * c->K[k];
      cK2 += ck * c->K[k + N];
      cD += ck * c->D0[k];
    }
    A[ng + 0 * nr] = cK1;
    A[ng + 1 * nr] = cK2;
    if (ns)
      A[ng + 2 * nr] = w[c->ik] * t[c->ik];
    b[ng] = -(r + cD);
    if (curve_lu_factor(A, nr, piv) != 0) {
      *iters = it;
      return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cycle curve", 0,
                              "Newton iteration %ld: the reduced system of "
                              "the %s condition is singular",
                              it, cylstab_curve_kind_name(c->kind));
    }
    curve_lu_solve(A, nr, piv, b, 0);
    double du2 = ns ? w[c->ik] * b[2] * b[2] : 0.0;
    for (size_t k = 0; k < N; k++) {
      double dk = c->D0[k] + c->K[k] * b[0] + c->K[k + N] * b[1];
      u[k] += dk;
      du2 += w[k] * dk * dk;
    }
    if (ns)
      u[c->ik] += b[2];
    step_last = sqrt(du2);
    c->step = step_last;
    for (size_t rr = 0; rr < ng; rr++) {
      size_t e = sel_entry(c, rr);
      gpred[rr] = g[rr] + (use_d0 ? dG[e] : 0.0) + c->S[e * 3] * b[0] +
                  c->S[e * 3 + 1] * b[1] + (ns ? c->S[e * 3 + 2] * b[2] : 0.0);
    }
    a_prev[0] = b[0];
    a_prev[1] = b[1];
    have_pred = 1;
  }
}

static int c_tangent(void *self, const double *z, const double *t_ref,
                     const double *w, int precise, double *t,
                     cylstab_diag *diag) {
  cyc_sys *c = self;
  size_t N = c->N, nz = c->nz;
  int reuse = !precise && c->S_recent && cached(c, z);
  int st = cached(c, z) ? CYLSTAB_OK : evaluate(c, z, diag);
  if (st == CYLSTAB_OK && !c->kvalid)
    st = kernel(c, diag);
  if (st == CYLSTAB_OK && !reuse)
    st = compute_S(c, z, w, precise, diag);
  if (st != CYLSTAB_OK)
    return st;
  double Sr[6], v[3];
  if (c->kind == CYLSTAB_CURVE_NS) {
    for (size_t col = 0; col < 3; col++) {
      Sr[col] = c->S[(size_t)c->ia * 3 + col];
      Sr[3 + col] = c->S[(size_t)c->ib * 3 + col];
    }
    curve_small_null(Sr, 2, v);
  } else {
    Sr[0] = c->S[0];
    Sr[1] = c->S[1];
    curve_small_null(Sr, 1, v);
    v[2] = 0.0;
  }
  for (size_t k = 0; k < N; k++)
    t[k] = c->K[k] * v[0] + c->K[k + N] * v[1];
  if (c->kind == CYLSTAB_CURVE_NS)
    t[c->ik] = v[2];
  double nrm = 0.0, dot = 0.0;
  for (size_t k = 0; k < nz; k++) {
    nrm += w[k] * t[k] * t[k];
    dot += w[k] * t[k] * t_ref[k];
  }
  nrm = sqrt(nrm);
  if (!(nrm > 0.0) || !isfinite(nrm))
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cycle curve", 0,
                            "no tangent: the condition's derivative vanishes "
                            "along the kernel");
  double sg = dot < 0.0 ? -1.0 : 1.0;
  for (size_t k = 0; k < nz; k++)
    t[k] *= sg / nrm;
  return CYLSTAB_OK;
}

/* Multipliers sorted by decreasing modulus (a conjugate pair Im > 0
 * first) and the index of the trivial one. */
static size_t sorted_multipliers(cyc_sys *c, double *re, double *im) {
  size_t n = c->n;
  memcpy(re, c->mre, n * sizeof *re);
  memcpy(im, c->mim, n * sizeof *im);
  for (size_t i = 1; i < n; i++) {
    double a = re[i], b = im[i];
    size_t j = i;
    while (j > 0) {
      double x = hypot(re[j - 1], im[j - 1]), y = hypot(a, b);
      if (x > y || (x == y && im[j - 1] >= b))
        break;
      re[j] = re[j - 1];
      im[j] = im[j - 1];
      j--;
    }
    re[j] = a;
    im[j] = b;
  }
  size_t triv = 0;
  double best = HUGE_VAL;
  for (size_t i = 0; i < n; i++) {
    double dd = hypot(re[i] - 1.0, im[i]);
    if (dd < best) {
      best = dd;
      triv = i;
    }
  }
  return triv;
}

/* Which multipliers are "the rest" (excluded: trivial and critical). */
static void rest_set(const cyc_sys *c, double kappa, int *rest) {
  size_t n = c->n;
  double dist[NMAX];
  size_t nx = c->kind == CYLSTAB_CURVE_NS ? 3 : 2;
  for (size_t i = 0; i < n; i++)
    rest[i] = 1;
  /* the trivial one */
  for (size_t i = 0; i < n; i++)
    dist[i] = cabs(c->mre[i] + I * c->mim[i] - 1.0);
  size_t tr = 0;
  for (size_t i = 1; i < n; i++)
    if (dist[i] < dist[tr])
      tr = i;
  rest[tr] = 0;
  for (size_t i = 0; i < n; i++) {
    double complex mu = c->mre[i] + I * c->mim[i];
    if (c->kind == CYLSTAB_CURVE_LPC)
      dist[i] = cabs(mu - 1.0);
    else if (c->kind == CYLSTAB_CURVE_PD)
      dist[i] = cabs(mu + 1.0);
    else
      dist[i] = cabs(mu * mu - 2.0 * kappa * mu + 1.0);
  }
  size_t excluded = 1;
  while (excluded < nx && excluded < n) {
    size_t best = n;
    for (size_t i = 0; i < n; i++)
      if (rest[i] && (best == n || dist[i] < dist[best]))
        best = i;
    if (best == n)
      break;
    rest[best] = 0;
    excluded++;
  }
}

static int c_tests(void *self, const double *z, double *g, cylstab_diag *diag) {
  cyc_sys *c = self;
  size_t n = c->n;
  int st = cached(c, z) ? CYLSTAB_OK : evaluate(c, z, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_eigen(c->ew, c->M, c->mre, c->mim, NULL, NULL, diag);
  if (st != CYLSTAB_OK)
    return st;
  double kappa = c->kind == CYLSTAB_CURVE_NS ? z[c->ik] : NAN;
  int rest[NMAX];
  rest_set(c, kappa, rest);
  double complex tp = 1.0, tm = 1.0, tc = 1.0;
  for (size_t i = 0; i < n; i++) {
    if (!rest[i])
      continue;
    double complex mi = c->mre[i] + I * c->mim[i];
    tp *= (mi - 1.0) / fmax(1.0, cabs(mi) + 1.0);
    tm *= (mi + 1.0) / fmax(1.0, cabs(mi) + 1.0);
    for (size_t j = i + 1; j < n; j++) {
      if (!rest[j])
        continue;
      double complex mj = c->mre[j] + I * c->mim[j];
      tc *= (mi * mj - 1.0) / fmax(1.0, cabs(mi * mj) + 1.0);
    }
  }
  if (c->kind == CYLSTAB_CURVE_NS) {
    g[0] = kappa - 1.0;
    g[1] = kappa + 1.0;
    g[2] = kappa + 0.5;
    g[3] = kappa;
    g[4] = creal(tp);
    g[5] = creal(tm);
    g[6] = creal(tc);
  } else if (c->kind == CYLSTAB_CURVE_PD) {
    g[0] = creal(tp);
    g[1] = creal(tc);
  } else {
    g[0] = creal(tm);
    g[1] = creal(tc);
  }
  return CYLSTAB_OK;
}

static int c_genuine(void *self, size_t k) {
  cyc_sys *c = self;
  size_t kc = c->kind == CYLSTAB_CURVE_NS ? 6 : 1;
  if (k != kc)
    return 1;
  double kappa = c->kind == CYLSTAB_CURVE_NS ? c->zc[c->ik] : NAN;
  int rest[NMAX];
  rest_set(c, kappa, rest);
  size_t n = c->n, bi = n, bj = n;
  double best = HUGE_VAL;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      if (!rest[i] || !rest[j])
        continue;
      double complex p =
          (c->mre[i] + I * c->mim[i]) * (c->mre[j] + I * c->mim[j]);
      double dd = cabs(p - 1.0);
      if (dd < best) {
        best = dd;
        bi = i;
        bj = j;
      }
    }
  if (bi == n)
    return 0;
  double mag = fmax(1.0, hypot(c->mre[bi], c->mim[bi]));
  return fabs(c->mim[bi]) > c->opts->imag_min * mag &&
         fabs(c->mim[bj]) > c->opts->imag_min * mag;
}

static int c_fill(void *self, const double *z, cylstab_curve_point *pt,
                  cylstab_diag *diag) {
  cyc_sys *c = self;
  (void)diag;
  size_t n = c->n, mn = c->mn;
  cylstab_orbit *o = &pt->orbit;
  o->n = n;
  o->m = c->m;
  o->p = z[c->ip];
  o->period = z[c->iT];
  memcpy(o->x, z, mn * sizeof *z);
  o->residual = c->res;
  pt->correction = c->step;
  o->trivial = sorted_multipliers(c, o->mult_re, o->mult_im);
  o->trivial_error =
      hypot(o->mult_re[o->trivial] - 1.0, o->mult_im[o->trivial]);
  o->n_unstable = 0;
  for (size_t i = 0; i < n; i++)
    if (i != o->trivial &&
        hypot(o->mult_re[i], o->mult_im[i]) > 1.0 + c->opts->shoot.floquet_tol)
      o->n_unstable++;
  o->stable = o->n_unstable == 0;
  for (size_t i = 0; i < n; i++) {
    pt->eig_re[i] = o->mult_re[i];
    pt->eig_im[i] = o->mult_im[i];
  }
  pt->omega = NAN;
  pt->l1 = NAN;
  if (c->kind == CYLSTAB_CURVE_NS) {
    double kappa = z[c->ik];
    pt->kappa = kappa;
    pt->angle = fabs(kappa) <= 1.0 + KAPPA_EDGE
                    ? acos(fmax(-1.0, fmin(1.0, kappa)))
                    : NAN;
  } else {
    pt->kappa = NAN;
    pt->angle = NAN;
  }
  return CYLSTAB_OK;
}

/* Renew K_ref, the borders and (NS) the two entries at the cache. */
static int renew_refs(cyc_sys *c, const double *z, const double *w,
                      cylstab_diag *diag) {
  size_t N = c->N;
  memcpy(c->Kref, c->K, 2 * N * sizeof *c->Kref);
  if (curve_orth(c->Kref, N, 2) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cycle curve", 0,
                            "the kernel of the shooting Jacobian degenerates");
  if (curve_cond_borders_update(&c->cond) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cycle curve", 0,
                            "the null vectors of the %s matrix degenerate",
                            cylstab_curve_kind_name(c->kind));
  int st = evaluate(c, z, diag);
  if (st == CYLSTAB_OK)
    st = kernel(c, diag);
  if (st == CYLSTAB_OK)
    st = compute_S(c, z, w, 0, diag);
  if (st == CYLSTAB_OK && c->kind == CYLSTAB_CURVE_NS)
    curve_pick_pair(c->S, 4, 3, &c->ia, &c->ib);
  return st;
}

static void c_weights(void *self, const double *z, double *w) {
  cyc_sys *c = self;
  for (size_t k = 0; k < c->mn; k++)
    w[k] = 1.0 / (double)c->m;
  w[c->iT] = 1.0 / (z[c->iT] * z[c->iT]);
  w[c->ip] = 1.0 / (c->opts->p_scale * c->opts->p_scale);
  w[c->iq] = 1.0 / (c->opts->q_scale * c->opts->q_scale);
  if (c->kind == CYLSTAB_CURVE_NS)
    w[c->ik] = 1.0;
}

static int c_accept(void *self, const double *z, cylstab_diag *diag) {
  cyc_sys *c = self;
  int st = cached(c, z) ? CYLSTAB_OK : evaluate(c, z, diag);
  if (st == CYLSTAB_OK && !c->kvalid)
    st = kernel(c, diag);
  if (st != CYLSTAB_OK)
    return st;
  /* the phase reference: this point (as continuation.c) */
  memcpy(c->xref, z, c->n * sizeof *z);
  memcpy(c->fref, c->f0, c->n * sizeof *c->fref);
  double grow = curve_cond_growth(&c->cond);
  for (size_t j = 0; j < 2; j++) {
    double s = 0.0;
    for (size_t k = 0; k < c->N; k++)
      s += c->K[k + j * c->N] * c->K[k + j * c->N];
    grow = fmax(grow, sqrt(s));
  }
  /* the phase row changed: the cache no longer matches the references */
  c->valid = c->kvalid = 0;
  if (grow > REF_GROWTH) {
    double w[CYLSTAB_ORBIT_MAX_N * CYLSTAB_ORBIT_MAX_M + 4];
    c_weights(c, z, w);
    if ((st = evaluate(c, z, diag)) == CYLSTAB_OK &&
        (st = kernel(c, diag)) == CYLSTAB_OK)
      st = renew_refs(c, z, w, diag);
  }
  return st;
}

/* The first call records K_ref, the borders and the entries, later calls
 * restore them (the phase reference follows from the next accept). */
static void c_rewind(void *self) {
  cyc_sys *c = self;
  if (!c->saved) {
    memcpy(c->Kref0, c->Kref, 2 * c->N * sizeof *c->Kref);
    c->cond0 = c->cond;
    c->ia0 = c->ia;
    c->ib0 = c->ib;
    c->saved = 1;
    return;
  }
  memcpy(c->Kref, c->Kref0, 2 * c->N * sizeof *c->Kref);
  memcpy(c->cond.V, c->cond0.V, sizeof c->cond.V);
  memcpy(c->cond.W, c->cond0.W, sizeof c->cond.W);
  c->ia = c->ia0;
  c->ib = c->ib0;
  c->valid = c->kvalid = 0;
  c->S_valid = c->S_recent = 0;
}

static int c_check_start(void *self, const double *z, cylstab_diag *diag) {
  cyc_sys *c = self;
  if (c->kind == CYLSTAB_CURVE_NS && !(fabs(z[c->ik]) <= 1.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "curve start", 0,
                            "the start is a neutral saddle of cycles "
                            "(kappa = %.10g: a real pair mu, 1/mu), not a "
                            "Neimark-Sacker point",
                            z[c->ik]);
  return CYLSTAB_OK;
}

static void c_stats(void *self, cylstab_curve *cv) {
  cyc_sys *c = self;
  curve_flow_counts(c->fl, &cv->flows_var, &cv->flows_tan, &cv->flows_state);
}

static void c_destroy(void *self) {
  cyc_sys *c = self;
  if (c == NULL)
    return;
  curve_flow_free(c->fl);
  cylstab_eigen_work_free(c->ew);
  free(c->Kref); /* the block */
  free(c->piv);
  free(c->mask);
  free(c);
}

int curve_cycle_sys_create(const cylstab_curve_problem *pb, curve_q *qc,
                           int kind, const cylstab_cont_point *start,
                           const cylstab_curve_opts *opts, curve_sys *sys,
                           double **z0, cylstab_diag *diag) {
  *z0 = NULL;
  const cylstab_orbit *o = &start->orbit;
  size_t n = pb->ode.n, m = o->m;
  int want = kind == CYLSTAB_CURVE_LPC  ? CYLSTAB_PT_LPC
             : kind == CYLSTAB_CURVE_PD ? CYLSTAB_PT_PD
                                        : CYLSTAB_PT_NS;
  if (start->type != want)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cycle curve", 0,
                            "a %s curve starts from a point of type %s of a "
                            "branch (got \"%s\")",
                            cylstab_curve_kind_name(kind),
                            cylstab_point_type_name(want),
                            cylstab_point_type_name(start->type));
  if (n < 2 || n > NMAX || o->n != n || m < 1 || m > CYLSTAB_ORBIT_MAX_M ||
      !(o->period > 0.0) || !isfinite(o->period) || !isfinite(o->p))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cycle curve", 0,
                            "the start orbit does not fit the ODE (n %zu vs "
                            "%zu, %zu segments, period %g)",
                            o->n, n, m, o->period);
  if (kind == CYLSTAB_CURVE_NS && !isfinite(start->angle))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cycle curve", 0,
                            "an NS start needs its angle");
  cyc_sys *c = calloc(1, sizeof *c);
  if (c == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "cycle curve", 0,
                            "out of memory");
  c->kind = kind;
  c->ode = pb->ode;
  c->qc = qc;
  c->opts = opts;
  c->n = n;
  c->m = m;
  c->mn = m * n;
  c->N = c->mn + 3;
  c->nz = c->N + (kind == CYLSTAB_CURVE_NS ? 1 : 0);
  c->iT = c->mn;
  c->ip = c->mn + 1;
  c->iq = c->mn + 2;
  c->ik = c->mn + 3;
  c->ne = kind == CYLSTAB_CURVE_NS ? 4 : 1;
  curve_cond_init(&c->cond, kind, n);
  c->kt = c->cond.kt;
  size_t N = c->N, nz = c->nz, mn = c->mn, R = mn + 1, nk = n * c->kt;
  /* every work array in one block: (pointer, length) in order */
  double **ptr[] = {&c->Kref, &c->Kref0, &c->zc, &c->xend, &c->zp, &c->zq,
                    &c->Phi,  &c->F,     &c->Fz, &c->M,    &c->mt, &c->f0,
                    &c->K,    &c->D0,    &c->Q,  &c->xa,   &c->xb, &c->U,
                    &c->MU0,  &c->MU1,   &c->zt, &c->rhs};
  size_t len[] = {2 * N, 2 * N, nz,    mn, mn,    mn, m * n * n, R,
                  R * N, n * n, n * n, n,  2 * N, N,  N * N,     mn,
                  mn,    nk,    nk,    nk, N,     nz};
  size_t nd = 0;
  for (size_t i = 0; i < sizeof len / sizeof len[0]; i++)
    nd += len[i];
  double *buf = calloc(nd, sizeof *buf);
  c->piv = calloc(N, sizeof *c->piv);
  c->mask = calloc(nz, 1);
  if (buf == NULL || c->piv == NULL || c->mask == NULL) {
    free(buf);
    c_destroy(c);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "cycle curve", 0,
                            "out of memory");
  }
  double *b = buf;
  for (size_t i = 0; i < sizeof len / sizeof len[0]; i++) {
    *ptr[i] = b;
    b += len[i];
  }
  for (size_t k = c->iT; k < nz; k++)
    c->mask[k] = 1; /* closed: T, p, q (kappa) return; the phase need not */
  double *z = calloc(nz, sizeof *z);
  if (z == NULL) {
    c_destroy(c);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "cycle curve", 0,
                            "out of memory");
  }
  memcpy(z, o->x, mn * sizeof *z);
  z[c->iT] = o->period;
  z[c->ip] = o->p;
  z[c->iq] = pb->q;
  if (kind == CYLSTAB_CURVE_NS)
    z[c->ik] = cos(start->angle);
  int st = curve_flow_create(&pb->ode, &opts->shoot, c->kt, &c->fl, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_eigen_work_create(n, &c->ew, diag);
  /* references at the start: phase x_0, borders from the SVD of B, the
   * kernel of F_z by Householder, then the entries (NS) */
  if (st == CYLSTAB_OK) {
    memcpy(c->xref, z, n * sizeof *z);
    st = set_q(c, pb->q, diag);
    if (st == CYLSTAB_OK)
      st = rhs_at(c, z, o->p, c->fref, diag);
  }
  if (st == CYLSTAB_OK)
    st = evaluate_part(c, z, 0, diag); /* M and f(x_0) for the borders */
  if (st == CYLSTAB_OK)
    st = curve_cond_borders_init(
        &c->cond, c->M, c->f0, kind == CYLSTAB_CURVE_NS ? z[c->ik] : 0.0, diag);
  if (st == CYLSTAB_OK)
    st = evaluate(c, z, diag);
  if (st == CYLSTAB_OK) {
    double *work = calloc(N * (R + 1) + N + 2 * R, sizeof *work);
    if (work == NULL)
      st = cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "cycle curve", 0,
                            "out of memory");
    else {
      curve_nullspace(c->Fz, R, N, 2, c->Kref, work);
      free(work);
      if (curve_orth(c->Kref, N, 2) != 0)
        st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cycle curve", 0,
                              "the shooting Jacobian at the start has no "
                              "two-dimensional kernel");
    }
  }
  if (st == CYLSTAB_OK)
    st = kernel(c, diag);
  if (st == CYLSTAB_OK) {
    double w[CYLSTAB_ORBIT_MAX_N * CYLSTAB_ORBIT_MAX_M + 4];
    c_weights(c, z, w);
    st = compute_S(c, z, w, 0, diag);
  }
  if (st == CYLSTAB_OK && kind == CYLSTAB_CURVE_NS)
    curve_pick_pair(c->S, 4, 3, &c->ia, &c->ib);
  if (st != CYLSTAB_OK) {
    c_destroy(c);
    free(z);
    return st;
  }
  memset(sys, 0, sizeof *sys);
  sys->self = c;
  sys->nz = nz;
  sys->ip = c->ip;
  sys->iq = c->iq;
  if (kind == CYLSTAB_CURVE_NS) {
    static const int lab[] = {CYLSTAB_CL_R1,  CYLSTAB_CL_R2,   CYLSTAB_CL_R3,
                              CYLSTAB_CL_R4,  CYLSTAB_CL_LPNS, CYLSTAB_CL_PDNS,
                              CYLSTAB_CL_NSNS};
    sys->ntest = 7;
    memcpy(sys->test_label, lab, sizeof lab);
  } else {
    sys->ntest = 2;
    sys->test_label[0] = CYLSTAB_CL_LPPD;
    sys->test_label[1] =
        kind == CYLSTAB_CURVE_PD ? CYLSTAB_CL_PDNS : CYLSTAB_CL_LPNS;
  }
  sys->correct = c_correct;
  sys->tangent = c_tangent;
  sys->tests = c_tests;
  sys->genuine = c_genuine;
  sys->fill = c_fill;
  sys->accept = c_accept;
  sys->rewind = c_rewind;
  sys->check_start = c_check_start;
  sys->weights = c_weights;
  sys->close_mask = c->mask;
  sys->stats = c_stats;
  sys->destroy = c_destroy;
  *z0 = z;
  return CYLSTAB_OK;
}
