/* cylstab/core/newton.h — a dense Newton solver for F(u) = 0: KINSOL
 * (Newton with a line search, SUNDIALS' dense linear solver, a fresh
 * Jacobian at every iteration), shared by the equilibrium solver
 * (equilibria.h) and the shooting solver of periodic orbits (periodic.h).
 *
 * A solve is accepted only when the residual at the final iterate, taken
 * here after KINSOL returns (from the residual callback's own value at
 * that very iterate, or a new evaluation when KINSOL's last one was at
 * another point), is at most ftol relative to the problem's scale: the
 * max over the rows of |F_i| / max(1, sum_j |J_ij| |u_j|) (J the last
 * Jacobian KINSOL asked for, at the iterate before), the size of the
 * terms row i sums, whose rounding a residual cannot go below (an
 * absolute 1e-10 is a few units of rounding of the Lorenz system's terms
 * at z ~ 24, and its Hopf curve failed at its start; for O(1) problems the
 * test is the absolute one). KINSOL's "step below tolerance" return
 * on its own is not convergence, and a KINSOL failure (line search without
 * decrease at the noise floor of an integration, iteration limit) still
 * counts when the residual meets ftol. KINSOL's messages go into the
 * cylstab_diag, never to a stream.
 *
 * One solver owns its SUNContext: create one per thread. */
#ifndef CYLSTAB_CORE_NEWTON_H
#define CYLSTAB_CORE_NEWTON_H

#include "cylstab/core/errors.h"

#include <stddef.h>

/* F[0..n-1] at u. Return 0 on success, > 0 for a recoverable failure (the
 * line search backs off), < 0 to stop the solve. */
typedef int (*cylstab_newton_fn)(const double *u, double *F, void *user);

/* J[i + j*n] = d F_i / d u_j (column major) at u; same returns. */
typedef int (*cylstab_newton_jac_fn)(const double *u, double *J, void *user);

typedef struct cylstab_newton_opts {
  double ftol;     /* max-norm of F accepted */
  long max_iter;   /* Newton iterations per solve */
  double step_tol; /* KINSOL's smallest scaled step; 0 = KINSOL's default */
} cylstab_newton_opts;

/* ftol 1e-12 (a residual at the rounding level of O(1) quantities, a
 * thousand times double epsilon), max_iter 100 (quadratic convergence
 * needs a handful; the line search may need more from a poor start),
 * step_tol 0 (KINSOL's own, about epsilon^(2/3)). */
void cylstab_newton_opts_default(cylstab_newton_opts *opts);

typedef struct cylstab_newton cylstab_newton;

/* A solver for systems of dimension n with residual f and Jacobian jac
 * (both required), user passed to both. On failure *out is NULL and diag
 * says which SUNDIALS call failed. Free with cylstab_newton_free (accepts
 * NULL). */
int cylstab_newton_create(size_t n, const cylstab_newton_opts *opts,
                          cylstab_newton_fn f, cylstab_newton_jac_fn jac,
                          void *user, cylstab_newton **out, cylstab_diag *diag);
void cylstab_newton_free(cylstab_newton *s);

size_t cylstab_newton_size(const cylstab_newton *s);

/* Solve from the guess in u (n values); on success u holds the root,
 * *res_norm (may be NULL) its residual (relative, as accepted) and *iters
 * (may be NULL)
 * the Newton iterations. On failure (CYLSTAB_ERR_NOCONV) u holds the last
 * iterate and diag says why: KINSOL's flag (raw_flag) and its name and
 * message, or the residual that was too large; `why` (may be NULL) is the
 * callbacks' own account of their last failure, appended to the message.
 * A residual that cannot be evaluated at the start or at the end:
 * CYLSTAB_ERR_RHS. */
int cylstab_newton_solve(cylstab_newton *s, double *u, const cylstab_diag *why,
                         double *res_norm, long *iters, cylstab_diag *diag);

/* The residual at u as the solve judges it (the max-norm of F relative to
 * the rows' scales of the last solve's last Jacobian; absolute before any
 * solve), HUGE_VAL if it fails or is not finite; F_out (may be NULL)
 * receives F. */
double cylstab_newton_residual(cylstab_newton *s, const double *u,
                               double *F_out);

#endif
