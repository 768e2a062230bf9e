/* The minimally augmented conditions of the cycle curves on the monodromy
 * matrix M of the orbit (Govaerts 2000, ch. 3 for bordered matrices and
 * ch. 7 for cycles; Kuznetsov 3rd ed., sec. 10.3.2 for the test matrices):
 *
 *   LPC  B = [M - I, f(x_0); f(x_0)^T, 0]  (n + 1): singular exactly when
 *        the multiplier 1 is not simple (the fold of cycles; the column is
 *        the derivative of the return map in the period, the row fixes the
 *        phase);
 *   PD   B = M + I: a multiplier -1;
 *   NS   B = M^2 - 2 kappa M + I, kappa = cos(theta): the pair e^{+-i
 *        theta} (|kappa| < 1; |kappa| > 1 is a neutral saddle mu, 1/mu).
 *
 * Bordered by k = 1 (LPC, PD) or k = 2 (NS) columns W and rows V^T:
 *   [B W; V^T 0] [Phi; G] = [0; I_k],   [B W; V^T 0]^T [Psi; H] = [0; I_k],
 * G (k x k) vanishes exactly on the curve (for any borders that keep the
 * bordered matrix regular), and the derivative of its entries along any
 * perturbation of B is  dG_ij = -psi_i^T dB phi_j  (H = G^T). With dB
 * written through dM applied to a few vectors,
 *   PD   dB phi = dM phi;
 *   LPC  dB phi = (dM phi_x + df_0 phi_T, df_0^T phi_x);
 *   NS   psi^T dB phi = psi^T dM (M phi) + (M^T psi)^T dM phi
 *                       - 2 kappa psi^T dM phi,
 *        and dG/dkappa = 2 psi_i^T M phi_j exactly,
 * the directional derivative of the condition costs one flow of those kt
 * vectors (1 for LPC and PD, 4 for NS) through the perturbed orbit, not a
 * monodromy (curve_cycle.c). */
#include "curve_impl.h"

#include <math.h>
#include <string.h>

void curve_cond_init(curve_cond *c, int kind, size_t n) {
  memset(c, 0, sizeof *c);
  c->kind = kind;
  c->n = n;
  c->nb = kind == CYLSTAB_CURVE_LPC ? n + 1 : n;
  c->k = kind == CYLSTAB_CURVE_NS ? 2 : 1;
  c->kt = kind == CYLSTAB_CURVE_NS ? 4 : 1;
}

/* B into c->B (nb x nb). */
static void build(curve_cond *c, const double *M, const double *f0,
                  double kappa) {
  size_t n = c->n, nb = c->nb;
  double *B = c->B;
  memset(B, 0, nb * nb * sizeof *B);
  if (c->kind == CYLSTAB_CURVE_NS) {
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++) {
        double s = (i == j ? 1.0 : 0.0) - 2.0 * kappa * M[i + j * n];
        for (size_t k = 0; k < n; k++)
          s += M[i + k * n] * M[k + j * n];
        B[i + j * nb] = s;
      }
    return;
  }
  double d = c->kind == CYLSTAB_CURVE_PD ? 1.0 : -1.0;
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++)
      B[i + j * nb] = M[i + j * n] + (i == j ? d : 0.0);
  if (c->kind == CYLSTAB_CURVE_LPC)
    for (size_t i = 0; i < n; i++) {
      B[i + n * nb] = f0[i];
      B[n + i * nb] = f0[i];
    }
}

int curve_cond_borders_init(curve_cond *c, const double *M, const double *f0,
                            double kappa, cylstab_diag *diag) {
  build(c, M, f0, kappa);
  return curve_border_svd(c->B, c->nb, c->k, c->V, c->W, diag);
}

int curve_cond_eval(curve_cond *c, const double *M, const double *f0,
                    double kappa) {
  size_t nb = c->nb, k = c->k, N = nb + k;
  build(c, M, f0, kappa);
  double *A = c->lu;
  memset(A, 0, N * N * sizeof *A);
  for (size_t j = 0; j < nb; j++)
    for (size_t i = 0; i < nb; i++)
      A[i + j * N] = c->B[i + j * nb];
  for (size_t b = 0; b < k; b++)
    for (size_t i = 0; i < nb; i++) {
      A[i + (nb + b) * N] = c->W[i + b * nb];
      A[(nb + b) + i * N] = c->V[i + b * nb];
    }
  if (curve_lu_factor(A, N, c->piv) != 0)
    return 1;
  double rhs[COND_NMAX + 3];
  for (size_t b = 0; b < k; b++) {
    memset(rhs, 0, N * sizeof *rhs);
    rhs[nb + b] = 1.0;
    curve_lu_solve(A, N, c->piv, rhs, 0);
    memcpy(c->Phi + b * nb, rhs, nb * sizeof *rhs);
    for (size_t i = 0; i < k; i++)
      c->G[i * k + b] = rhs[nb + i];
    memset(rhs, 0, N * sizeof *rhs);
    rhs[nb + b] = 1.0;
    curve_lu_solve(A, N, c->piv, rhs, 1);
    memcpy(c->Psi + b * nb, rhs, nb * sizeof *rhs);
  }
  for (size_t i = 0; i < k * k; i++)
    if (!isfinite(c->G[i]))
      return 1;
  return 0;
}

void curve_cond_vectors(const curve_cond *c, const double *M, double *U) {
  size_t n = c->n, nb = c->nb;
  if (c->kind != CYLSTAB_CURVE_NS) {
    memcpy(U, c->Phi, n * sizeof *U); /* phi (PD) or phi_x (LPC) */
    return;
  }
  for (size_t j = 0; j < 2; j++) {
    const double *phi = c->Phi + j * nb;
    memcpy(U + j * n, phi, n * sizeof *U);
    for (size_t i = 0; i < n; i++) {
      double s = 0.0;
      for (size_t r = 0; r < n; r++)
        s += M[i + r * n] * phi[r];
      U[(2 + j) * n + i] = s;
    }
  }
}

void curve_cond_dg(const curve_cond *c, const double *M, double kappa,
                   const double *dMU, const double *df0, double *dG) {
  size_t n = c->n, nb = c->nb;
  if (c->kind == CYLSTAB_CURVE_PD) {
    double s = 0.0;
    for (size_t r = 0; r < n; r++)
      s += c->Psi[r] * dMU[r];
    dG[0] = -s;
    return;
  }
  if (c->kind == CYLSTAB_CURVE_LPC) {
    const double *psi = c->Psi, *phi = c->Phi;
    double s = 0.0, a = 0.0, b = 0.0;
    for (size_t r = 0; r < n; r++) {
      s += psi[r] * dMU[r];
      a += psi[r] * df0[r];
      b += df0[r] * phi[r];
    }
    dG[0] = -(s + a * phi[n] + psi[n] * b);
    return;
  }
  for (size_t i = 0; i < 2; i++) {
    const double *psi = c->Psi + i * nb;
    double MTpsi[COND_NMAX];
    for (size_t r = 0; r < n; r++) {
      double s = 0.0;
      for (size_t k = 0; k < n; k++)
        s += M[k + r * n] * psi[k];
      MTpsi[r] = s;
    }
    for (size_t j = 0; j < 2; j++) {
      const double *dphi = dMU + j * n, *dMphi = dMU + (2 + j) * n;
      double s = 0.0;
      for (size_t r = 0; r < n; r++)
        s += psi[r] * dMphi[r] + MTpsi[r] * dphi[r] -
             2.0 * kappa * psi[r] * dphi[r];
      dG[i * 2 + j] = -s;
    }
  }
}

void curve_cond_dkappa(const curve_cond *c, const double *M, double *dG) {
  size_t n = c->n, nb = c->nb;
  for (size_t i = 0; i < 2; i++)
    for (size_t j = 0; j < 2; j++) {
      const double *psi = c->Psi + i * nb, *phi = c->Phi + j * nb;
      double s = 0.0;
      for (size_t r = 0; r < n; r++) {
        double mp = 0.0;
        for (size_t k = 0; k < n; k++)
          mp += M[r + k * n] * phi[k];
        s += psi[r] * mp;
      }
      dG[i * 2 + j] = 2.0 * s;
    }
}

int curve_cond_borders_update(curve_cond *c) {
  size_t nb = c->nb, k = c->k;
  double V[(COND_NMAX + 1) * 2], W[(COND_NMAX + 1) * 2];
  memcpy(V, c->Phi, nb * k * sizeof *V);
  memcpy(W, c->Psi, nb * k * sizeof *W);
  if (curve_orth(V, nb, k) != 0 || curve_orth(W, nb, k) != 0)
    return 1;
  memcpy(c->V, V, nb * k * sizeof *V);
  memcpy(c->W, W, nb * k * sizeof *W);
  return 0;
}

double curve_cond_growth(const curve_cond *c) {
  size_t nb = c->nb, k = c->k;
  double g = 0.0;
  for (size_t b = 0; b < k; b++) {
    double a = 0.0, d = 0.0;
    for (size_t i = 0; i < nb; i++) {
      a += c->Phi[i + b * nb] * c->Phi[i + b * nb];
      d += c->Psi[i + b * nb] * c->Psi[i + b * nb];
    }
    g = fmax(g, fmax(sqrt(a), sqrt(d)));
  }
  return g;
}
