/* cylstab/equilibria.h — equilibria f(x; p) = 0 of a cylstab_ode with
 * KINSOL (Newton with line search, the ODE's analytic Jacobian when it has
 * one, SUNDIALS' dense linear solver), and the search for every
 * equilibrium of the cylinder in a range of sideslip angles.
 *
 * A solve succeeds only when the residual max-norm, evaluated here again
 * after KINSOL returns, is <= ftol: KINSOL's "step below tolerance" return
 * on its own is not taken as convergence. KINSOL's messages go into the
 * cylstab_diag, never to a stream. */
#ifndef CYLSTAB_EQUILIBRIA_H
#define CYLSTAB_EQUILIBRIA_H

#include "cylstab/errors.h"
#include "cylstab/model.h"
#include "cylstab/ode.h"
#include "cylstab/params.h"

#include <stddef.h>

typedef struct cylstab_equilibria_opts {
  double ftol;      /* accepted residual max-norm (default 1e-12) */
  long max_iter;    /* Newton iterations per start (default 100) */
  double dedup_tol; /* two roots closer than this (max-norm) are one
                       (default 1e-7) */
} cylstab_equilibria_opts;

void cylstab_equilibria_opts_default(cylstab_equilibria_opts *opts);
/* eq_tol, eq_max_iter, eq_dedup_tol of the [solver] section. */
void cylstab_equilibria_opts_from_params(const cylstab_params *p,
                                         cylstab_equilibria_opts *out);

/* A KINSOL solver for systems of dimension n; owns its SUNContext (one per
 * thread). Free with cylstab_equilibria_solver_free (accepts NULL). */
typedef struct cylstab_equilibria_solver cylstab_equilibria_solver;

int cylstab_equilibria_solver_create(size_t n,
                                     const cylstab_equilibria_opts *opts,
                                     cylstab_equilibria_solver **out,
                                     cylstab_diag *diag);
void cylstab_equilibria_solver_free(cylstab_equilibria_solver *s);

/* Solve ode->rhs(0, x, ode->p) = 0 from x0. On success x (n values) holds
 * the root, *res_norm (may be NULL) its residual max-norm and *iters (may
 * be NULL) the Newton iterations. Failure: CYLSTAB_ERR_NOCONV (KINSOL's
 * flag and message in diag, x = the last iterate, *res_norm its residual),
 * CYLSTAB_ERR_RHS, CYLSTAB_ERR_INPUT (ode->n differs from the solver's n). */
int cylstab_equilibria_solve(cylstab_equilibria_solver *s,
                             const cylstab_ode *ode, const double *x0,
                             double *x, double *res_norm, long *iters,
                             cylstab_diag *diag);

/* Residual max-norm of ode at x (CYLSTAB_ERR_RHS if the rhs fails). */
int cylstab_equilibria_residual(const cylstab_ode *ode, const double *x,
                                double *res_norm);

/* One equilibrium of the cylinder. */
typedef struct cylstab_equilibrium {
  double x[CYLSTAB_NSTATE];
  double residual; /* max-norm of the right-hand side at x */
  int trivial;     /* gamma = beta = 0 (to dedup_tol) */
  size_t n_starts; /* starts that converged to it */
} cylstab_equilibrium;

/* Every equilibrium of the model at nu with beta in [beta_lo, beta_hi]:
 * KINSOL from n_starts starting points (beta on an equally spaced grid,
 * theta and gamma from the equilibrium relations of system (10) for that
 * beta, rates 0), plus the trivial state; roots outside the beta range
 * are dropped; deduplicated; sorted by beta. Up to max go into out;
 * *n_found counts them all, *n_failed (may be NULL) the starts that did
 * not converge (not an error: a start may lie in no basin). */
int cylstab_equilibria_model_find(const cylstab_model *model, double nu,
                                  double beta_lo, double beta_hi,
                                  size_t n_starts,
                                  const cylstab_equilibria_opts *opts,
                                  cylstab_equilibrium *out, size_t max,
                                  size_t *n_found, size_t *n_failed,
                                  cylstab_diag *diag);

/* The trivial equilibrium of the cylinder at p = nu, in the form of a
 * cylstab_hopf_equilibrium_fn (ctx: const cylstab_model *). */
int cylstab_equilibria_model_trivial(const cylstab_ode *ode, double p,
                                     double *x, void *ctx, cylstab_diag *diag);

#endif
