/* cylstab/core/hopf.h — Hopf points of an equilibrium branch along the
 * parameter p of a cylstab_ode: detection of complex pairs crossing
 * Re = 0, refinement, transversality and the first Lyapunov coefficient l1
 * (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed., eq. (10.62)
 * form with the second and third derivatives of the right-hand side).
 *
 * Conventions (Kuznetsov): A = Jacobian at the equilibrium, A q = i w q,
 * A^T p = -i w p, <q, q> = 1, <p, q> = 1 with <u, v> = sum conj(u_i) v_i, w >
 * 0, l1 = 1/(2 w) Re[ <p, C(q,q,qbar)> - 2 <p, B(q, A^{-1} B(q,qbar))>
 *                    + <p, B(qbar, (2 i w I - A)^{-1} B(q,q))> ].
 * With this normalization the planar normal form
 *   x' = a x - w y + s x (x^2+y^2),  y' = w x + a y + s y (x^2+y^2)
 * (complex z' = (a + i w) z + s z |z|^2) has l1 = 2 s / w at a = 0: only the
 * sign of l1 is independent of the normalization of q. l1 < 0:
 * supercritical (a stable cycle is born), l1 > 0: subcritical.
 *
 * B and C are evaluated by finite differences of the right-hand side
 * (second and third directional differences, multilinear forms by
 * polarization, complex arguments split into real and imaginary parts), so
 * any cylstab_ode works; the steps are named options. */
#ifndef CYLSTAB_CORE_HOPF_H
#define CYLSTAB_CORE_HOPF_H

#include "cylstab/core/errors.h"
#include "cylstab/core/ode.h"

#include <stddef.h>

#define CYLSTAB_HOPF_MAX_N 16

typedef struct cylstab_hopf_point {
  double p;          /* parameter at the crossing (nu_H for the cylinder) */
  double omega;      /* Im lambda at the crossing, 1/tau */
  double dre_dp;     /* d(Re lambda)/dp: transversality */
  int secondary;     /* 1: another pair already had Re > 0 there */
  double l1;         /* first Lyapunov coefficient */
  int supercritical; /* 1 if l1 < 0, 0 if l1 > 0 */
  int mode;          /* a label the caller may set (the cylinder: its mode
                        pitch/roll/yaw); -1 when none */
  size_t n;
  double x[CYLSTAB_HOPF_MAX_N];    /* the equilibrium at p */
  double q_re[CYLSTAB_HOPF_MAX_N]; /* critical eigenvector q, A q = i w q, */
  double q_im[CYLSTAB_HOPF_MAX_N]; /* normalized <q, q> = 1 */
  double p_re[CYLSTAB_HOPF_MAX_N]; /* adjoint eigenvector p, A^T p = -i w p, */
  double p_im[CYLSTAB_HOPF_MAX_N]; /* normalized <p, q> = 1 */
  double re_lambda; /* Re lambda of the critical pair at p (residual) */
  double p_bracket; /* width of the final bracket of the refinement */
  int n_unstable;   /* eigenvalues with Re > 0 other than the pair */
  /* Routh-Hurwitz view of the same crossing: Delta_{n-1} (Hurwitz
   * determinant, from the characteristic polynomial, not from the
   * eigenvalues) at the ends of the scan interval that bracketed it, and
   * whether it changes sign there (it must at a simple crossing, Orlando's
   * formula: Delta_{n-1} ~ prod_{i<j} (lambda_i + lambda_j)). NAN / 0 when
   * not computed (cylstab_hopf_analyse alone). */
  double hurwitz_lo, hurwitz_hi;
  int hurwitz_sign_change;
} cylstab_hopf_point;

/* How the equilibrium at parameter p is obtained: on entry x holds a guess
 * (the equilibrium at a nearby p), on return the equilibrium at p. ode is
 * a copy of the template with ode->p = p. Return CYLSTAB_OK or a negative
 * status (with diag filled). Pass NULL to cylstab_hopf_scan/_refine to use
 * the built-in continuation: a KINSOL solve (cylstab/equilibria.h) started
 * from the previous equilibrium. */
typedef int (*cylstab_hopf_equilibrium_fn)(const cylstab_ode *ode, double p,
                                           double *x, void *ctx,
                                           cylstab_diag *diag);

/* Progress report for long scans (the library never prints; the CLI shows
 * it on a terminal). done of total grid points. */
typedef void (*cylstab_hopf_progress_fn)(size_t done, size_t total, void *ctx);

typedef struct cylstab_hopf_opts {
  double p_tol;    /* refinement: bracket width in p (default 1e-10) */
  long max_iter;   /* refinement iterations (default 200) */
  double imag_min; /* |Im lambda| below which an eigenvalue counts as
                      real, relative to max(1, |lambda|) (default 1e-8) */
  double re_zero;  /* |Re lambda| below which another eigenvalue counts
                      as on the axis (not unstable) for `secondary`,
                      relative to max(1, |lambda|) (default 1e-9) */
  double dp_rel;   /* step for d(Re lambda)/dp, relative to max(1, |p|)
                      (default 1e-5) */
  double h2;       /* step of the second differences, relative to
                      max(1, |x|) (default 2e-4) */
  double h3;       /* step of the third differences (default 1e-3) */
  /* equilibrium KINSOL solve when eq_fn == NULL */
  double eq_ftol;   /* residual max-norm accepted (default 1e-12) */
  long eq_max_iter; /* Newton iterations (default 100) */
  cylstab_hopf_progress_fn progress; /* may be NULL */
  void *progress_ctx;
} cylstab_hopf_opts;

void cylstab_hopf_opts_default(cylstab_hopf_opts *opts);

/* Analyse the equilibrium x of ode (at ode->p) as a Hopf point: take the
 * complex pair with the smallest |Re lambda| (or, when omega_hint > 0, the
 * one with Im lambda closest to omega_hint among those with Im > 0),
 * compute q, p, l1 with the formula above, secondary/n_unstable and fill
 * out (p, omega, l1, supercritical, n, x, q, p_*, re_lambda; mode = -1,
 * dre_dp = NAN, p_bracket = 0). The pair need not be exactly on the axis:
 * Re lambda is reported and l1 is evaluated with w = Im lambda.
 * Returns CYLSTAB_OK; CYLSTAB_ERR_INPUT (n > CYLSTAB_HOPF_MAX_N or no
 * complex pair); CYLSTAB_ERR_RHS; CYLSTAB_ERR_LAPACK. */
int cylstab_hopf_analyse(const cylstab_ode *ode, const double *x,
                         double omega_hint, const cylstab_hopf_opts *opts,
                         cylstab_hopf_point *out, cylstab_diag *diag);

/* First Lyapunov coefficient alone, at the equilibrium x of ode, with the
 * given critical eigenvector q (A q = i omega q, any scaling: it is
 * renormalized) and adjoint p (A^T p = -i omega p, any scaling). */
int cylstab_hopf_l1(const cylstab_ode *ode, const double *x, double omega,
                    const double *q_re, const double *q_im, const double *p_re,
                    const double *p_im, const cylstab_hopf_opts *opts,
                    double *l1, cylstab_diag *diag);

/* Refine a crossing bracketed by [p_a, p_b]: the complex pair whose
 * eigenvalue (Im > 0) is nearest to lambda_a at p_a (lambda_a_re, _im)
 * changes the sign of its real part between p_a and p_b. Brent's method on
 * p -> Re lambda(p), to a bracket of width opts->p_tol; then
 * cylstab_hopf_analyse at the root and d(Re lambda)/dp by central
 * differences. x_guess: equilibrium near p_a (n values). eq_fn NULL: KINSOL
 * continuation. Returns CYLSTAB_OK, CYLSTAB_ERR_INPUT (no sign change),
 * CYLSTAB_ERR_NOCONV (refinement or an equilibrium solve did not converge),
 * or the failure of a callee. */
int cylstab_hopf_refine(const cylstab_ode *ode_template, double p_a, double p_b,
                        double lambda_a_re, double lambda_a_im,
                        cylstab_hopf_equilibrium_fn eq_fn, void *eq_ctx,
                        const double *x_guess, const cylstab_hopf_opts *opts,
                        cylstab_hopf_point *out, cylstab_diag *diag);

/* Scan p over n_grid equally spaced points of [p_lo, p_hi] (n_grid >= 2),
 * track each complex pair from point to point (nearest eigenvalue), and
 * refine every sign change of its real part with cylstab_hopf_refine.
 * x0: the equilibrium (or a guess) at p_lo. Up to max points go into out,
 * in increasing p; *n_found is the number found (may exceed max: then the
 * rest is not stored). A crossing whose refinement fails stops the scan
 * with that failure (diag says where). */
int cylstab_hopf_scan(const cylstab_ode *ode_template, double p_lo, double p_hi,
                      size_t n_grid, cylstab_hopf_equilibrium_fn eq_fn,
                      void *eq_ctx, const double *x0,
                      const cylstab_hopf_opts *opts, cylstab_hopf_point *out,
                      size_t max, size_t *n_found, cylstab_diag *diag);

/* Follow one complex pair from p_from towards p_to (either direction) over
 * n_steps equal steps: the pair nearest lambda (Im > 0) at p_from, tracked
 * by the nearest eigenvalue from step to step. At the first sign change of
 * its real part, refine it (cylstab_hopf_refine) into *out and set
 * *found = 1; *found = 0 if its real part keeps its sign up to p_to (or the
 * pair becomes real on the way: then *found = 0 and out->p is the last p
 * where it was complex). x_from: the equilibrium at p_from. */
int cylstab_hopf_follow(const cylstab_ode *ode_template, double p_from,
                        double p_to, size_t n_steps,
                        cylstab_hopf_equilibrium_fn eq_fn, void *eq_ctx,
                        const double *x_from, double lambda_re,
                        double lambda_im, const cylstab_hopf_opts *opts,
                        cylstab_hopf_point *out, int *found,
                        cylstab_diag *diag);

#endif
