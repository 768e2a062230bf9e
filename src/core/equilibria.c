/* Equilibria of a cylstab_ode: f(x; p) = 0 by the dense Newton solver of
 * newton.h (KINSOL), with the ODE's analytic Jacobian when it has one. */
#include "cylstab/core/equilibria.h"

#include "cylstab/core/newton.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct cylstab_equilibria_solver {
  size_t n;
  cylstab_equilibria_opts opts;
  cylstab_newton *newton;
  const cylstab_ode *ode; /* during a solve */
};

void cylstab_equilibria_opts_default(cylstab_equilibria_opts *opts) {
  cylstab_newton_opts nd;
  cylstab_newton_opts_default(&nd);
  opts->ftol = nd.ftol;
  opts->max_iter = nd.max_iter;
  /* two roots closer than this are one: far above the scatter of roots
   * converged to ftol (~1e-12 in a well-conditioned system), far below
   * the distance of distinct equilibria of a physical model */
  opts->dedup_tol = 1e-7;
}

static int eq_f(const double *x, double *f, void *user) {
  const struct cylstab_equilibria_solver *s = user;
  const cylstab_ode *ode = s->ode;
  /* recoverable: the line search may back off */
  return ode->rhs(0.0, x, ode->p, f, ode->user) != 0 ? 1 : 0;
}

static int eq_jac(const double *x, double *jac, void *user) {
  const struct cylstab_equilibria_solver *s = user;
  return cylstab_ode_jacobian(s->ode, 0.0, x, jac) == CYLSTAB_OK ? 0 : 1;
}

void cylstab_equilibria_solver_free(cylstab_equilibria_solver *s) {
  if (s == NULL)
    return;
  cylstab_newton_free(s->newton);
  free(s);
}

int cylstab_equilibria_solver_create(size_t n,
                                     const cylstab_equilibria_opts *opts,
                                     cylstab_equilibria_solver **out,
                                     cylstab_diag *diag) {
  *out = NULL;
  if (n == 0 || !(opts->ftol > 0.0) || opts->max_iter < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "need n > 0, ftol > 0, max_iter >= 1");
  cylstab_equilibria_solver *s = calloc(1, sizeof *s);
  if (s == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "equilibria", 0,
                            "out of memory");
  s->n = n;
  s->opts = *opts;
  cylstab_newton_opts no;
  cylstab_newton_opts_default(&no);
  no.ftol = opts->ftol;
  no.max_iter = opts->max_iter;
  int st = cylstab_newton_create(n, &no, eq_f, eq_jac, s, &s->newton, diag);
  if (st != CYLSTAB_OK) {
    cylstab_equilibria_solver_free(s);
    return st;
  }
  *out = s;
  return CYLSTAB_OK;
}

int cylstab_equilibria_residual(const cylstab_ode *ode, const double *x,
                                double *res_norm) {
  double f[64], *fp = f, *heap = NULL;
  if (ode->n > 64) {
    heap = malloc(ode->n * sizeof *heap);
    if (heap == NULL)
      return CYLSTAB_ERR_NOMEM;
    fp = heap;
  }
  int st = CYLSTAB_OK;
  if (ode->rhs(0.0, x, ode->p, fp, ode->user) != 0)
    st = CYLSTAB_ERR_RHS;
  double r = 0.0;
  for (size_t i = 0; st == CYLSTAB_OK && i < ode->n; i++) {
    if (!isfinite(fp[i]))
      st = CYLSTAB_ERR_RHS;
    r = fmax(r, fabs(fp[i]));
  }
  free(heap);
  *res_norm = st == CYLSTAB_OK ? r : INFINITY;
  return st;
}

int cylstab_equilibria_solve(cylstab_equilibria_solver *s,
                             const cylstab_ode *ode, const double *x0,
                             double *x, double *res_norm, long *iters,
                             cylstab_diag *diag) {
  if (res_norm != NULL)
    *res_norm = INFINITY;
  if (iters != NULL)
    *iters = 0;
  if (ode == NULL || ode->rhs == NULL || ode->n != s->n)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "ODE dimension %zu differs from the solver's %zu",
                            ode != NULL ? ode->n : 0, s->n);
  double r0;
  memcpy(x, x0, s->n * sizeof *x);
  if (cylstab_equilibria_residual(ode, x0, &r0) != CYLSTAB_OK)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "equilibria", 0,
                            "right-hand side fails at the starting point "
                            "(p = %.10g)",
                            ode->p);
  s->ode = ode;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  double r = INFINITY;
  int st = cylstab_newton_solve(s->newton, x, NULL, &r, iters, &d);
  s->ode = NULL;
  if (res_norm != NULL)
    *res_norm = r;
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(
        diag, st == CYLSTAB_ERR_RHS ? CYLSTAB_ERR_NOCONV : st, d.where,
        d.raw_flag, "at p = %.10g: %s", ode->p, d.message);
  return CYLSTAB_OK;
}
