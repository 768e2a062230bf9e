/* cylstab/cylinder/equilibria.h — the equilibria of the cylinder: the
 * trivial one (gamma = beta = 0) in closed form, and the search for every
 * equilibrium in a range of sideslip angles with the solver of
 * cylstab/core/equilibria.h. */
#ifndef CYLSTAB_CYLINDER_EQUILIBRIA_H
#define CYLSTAB_CYLINDER_EQUILIBRIA_H

#include "cylstab/core/equilibria.h"
#include "cylstab/core/errors.h"
#include "cylstab/core/ode.h"
#include "cylstab/cylinder/model.h"

#include <stddef.h>

/* One equilibrium of the cylinder. */
typedef struct cylstab_equilibrium {
  double x[CYLSTAB_NSTATE];
  double residual; /* max-norm of the right-hand side at x, the yaw row
                      in units of its aerodynamic moment R1 nu^2: the
                      number compared with ftol (eq_tol) */
  int trivial;     /* gamma = beta = 0 (to dedup_tol) */
  size_t n_starts; /* starts that converged to it */
} cylstab_equilibrium;

/* Every equilibrium of the model at nu with beta in [beta_lo, beta_hi]:
 * the equations with the yaw row divided by R1 nu^2 (so that opts->ftol
 * bounds the yaw moment relative to its size, which vanishes like nu^2;
 * the roots are those of the equations), by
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
