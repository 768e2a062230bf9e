/* cylstab/core/equilibria.h — equilibria f(x; p) = 0 of a cylstab_ode
 * with the dense Newton solver of newton.h (KINSOL: Newton with a line
 * search, the ODE's analytic Jacobian when it has one, SUNDIALS' dense
 * linear solver).
 *
 * A solve succeeds only when the residual max-norm, evaluated again after
 * KINSOL returns, is <= ftol: KINSOL's "step below tolerance" return on its
 * own is not taken as convergence. KINSOL's messages go into the
 * cylstab_diag, never to a stream. */
#ifndef CYLSTAB_CORE_EQUILIBRIA_H
#define CYLSTAB_CORE_EQUILIBRIA_H

#include "cylstab/core/errors.h"
#include "cylstab/core/ode.h"

#include <stddef.h>

typedef struct cylstab_equilibria_opts {
  double ftol;      /* accepted residual max-norm (default 1e-12) */
  long max_iter;    /* Newton iterations per start (default 100) */
  double dedup_tol; /* two roots closer than this (max-norm) are one
                       (default 1e-7) */
} cylstab_equilibria_opts;

void cylstab_equilibria_opts_default(cylstab_equilibria_opts *opts);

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

#endif
