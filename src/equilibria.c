/* Equilibria with KINSOL; the cylinder's equilibrium search. */
#include "cylstab/equilibria.h"

#include "sundials_impl.h"

#include <kinsol/kinsol.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

struct cylstab_equilibria_solver {
  size_t n;
  cylstab_equilibria_opts opts;
  SUNContext ctx;
  void *mem;
  N_Vector u, scale;
  SUNMatrix J;
  SUNLinearSolver LS;
  const cylstab_ode *ode; /* during a solve */
  int rhs_failed;
  cylstab_sundials_msg last_error; /* KINSOL's error handler */
  char last_info[128];             /* KINSOL's info handler (last line) */
};

void cylstab_equilibria_opts_default(cylstab_equilibria_opts *opts) {
  opts->ftol = 1e-12;
  opts->max_iter = 100;
  opts->dedup_tol = 1e-7;
}

void cylstab_equilibria_opts_from_params(const cylstab_params *p,
                                         cylstab_equilibria_opts *out) {
  cylstab_equilibria_opts_default(out);
  out->ftol = p->eq_tol;
  out->max_iter = p->eq_max_iter;
  out->dedup_tol = p->eq_dedup_tol;
}

static void info_handler(const char *module, const char *function, char *msg,
                         void *data) {
  (void)module;
  (void)function;
  struct cylstab_equilibria_solver *s = data;
  snprintf(s->last_info, sizeof s->last_info, "%s", msg);
}

static int kin_f(N_Vector u, N_Vector fval, void *data) {
  struct cylstab_equilibria_solver *s = data;
  const cylstab_ode *ode = s->ode;
  if (ode->rhs(0.0, N_VGetArrayPointer(u), ode->p, N_VGetArrayPointer(fval),
               ode->user) != 0) {
    s->rhs_failed = 1;
    return 1; /* recoverable: the line search may back off */
  }
  return 0;
}

static int kin_jac(N_Vector u, N_Vector fu, SUNMatrix J, void *data,
                   N_Vector t1, N_Vector t2) {
  (void)fu;
  (void)t1;
  (void)t2;
  struct cylstab_equilibria_solver *s = data;
  return cylstab_ode_jacobian(s->ode, 0.0, N_VGetArrayPointer(u),
                              SM_DATA_D(J)) == CYLSTAB_OK
             ? 0
             : 1;
}

void cylstab_equilibria_solver_free(cylstab_equilibria_solver *s) {
  if (s == NULL)
    return;
  if (s->mem != NULL)
    KINFree(&s->mem);
  if (s->LS != NULL)
    SUNLinSolFree(s->LS);
  if (s->J != NULL)
    SUNMatDestroy(s->J);
  if (s->u != NULL)
    N_VDestroy(s->u);
  if (s->scale != NULL)
    N_VDestroy(s->scale);
  if (s->ctx != NULL)
    SUNContext_Free(&s->ctx);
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
  int flag = SUNContext_Create(NULL, &s->ctx);
  int st = cylstab_sundials_check(flag, "SUNContext_Create", diag);
  sunindextype sn = (sunindextype)n;
  if (st == CYLSTAB_OK) {
    s->u = N_VNew_Serial(sn, s->ctx);
    s->scale = N_VNew_Serial(sn, s->ctx);
    s->J = SUNDenseMatrix(sn, sn, s->ctx);
    s->LS = s->u != NULL && s->J != NULL ? SUNLinSol_Dense(s->u, s->J, s->ctx)
                                         : NULL;
    s->mem = KINCreate(s->ctx);
    if (s->u == NULL || s->scale == NULL || s->J == NULL || s->LS == NULL ||
        s->mem == NULL)
      st = cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "KINCreate", 0,
                            "could not allocate the KINSOL solver");
  }
  if (st == CYLSTAB_OK) {
    N_VConst(1.0, s->scale);
    N_VConst(0.0, s->u);
    st = cylstab_sundials_check(
        KINSetErrHandlerFn(s->mem, cylstab_sundials_keep_error, &s->last_error),
        "KINSetErrHandlerFn", diag);
  }
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetInfoHandlerFn(s->mem, info_handler, s),
                                "KINSetInfoHandlerFn", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetPrintLevel(s->mem, 0), "KINSetPrintLevel",
                                diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINInit(s->mem, kin_f, s->u), "KINInit", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetUserData(s->mem, s), "KINSetUserData",
                                diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetLinearSolver(s->mem, s->LS, s->J),
                                "KINSetLinearSolver", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetJacFn(s->mem, kin_jac), "KINSetJacFn",
                                diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetFuncNormTol(s->mem, opts->ftol),
                                "KINSetFuncNormTol", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetNumMaxIters(s->mem, opts->max_iter),
                                "KINSetNumMaxIters", diag);
  /* A fresh Jacobian every iteration: these systems are tiny. */
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetMaxSetupCalls(s->mem, 1),
                                "KINSetMaxSetupCalls", diag);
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
  memcpy(N_VGetArrayPointer(s->u), x0, s->n * sizeof *x0);
  if (cylstab_equilibria_residual(ode, x0, &r0) != CYLSTAB_OK) {
    memcpy(x, x0, s->n * sizeof *x);
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "equilibria", 0,
                            "right-hand side fails at the starting point "
                            "(p = %.10g)",
                            ode->p);
  }
  s->ode = ode;
  s->rhs_failed = 0;
  s->last_error.text[0] = '\0';
  s->last_info[0] = '\0';
  int flag = KINSol(s->mem, s->u, KIN_LINESEARCH, s->scale, s->scale);
  long nni = 0;
  KINGetNumNonlinSolvIters(s->mem, &nni);
  if (iters != NULL)
    *iters = nni;
  memcpy(x, N_VGetArrayPointer(s->u), s->n * sizeof *x);
  s->ode = NULL;
  double r;
  int rst = cylstab_equilibria_residual(ode, x, &r);
  if (res_norm != NULL)
    *res_norm = r;
  if (flag < 0)
    return cylstab_diag_set(
        diag, CYLSTAB_ERR_NOCONV, "KINSol", flag,
        "KINSol failed at p = %.10g after %ld iterations (flag %d), "
        "residual %.3g%s%s",
        ode->p, nni, flag, r, s->last_error.text[0] ? ": " : "",
        s->last_error.text);
  if (rst != CYLSTAB_OK || !(r <= s->opts.ftol))
    return cylstab_diag_set(
        diag, CYLSTAB_ERR_NOCONV, "KINSol", flag,
        "KINSol stopped at p = %.10g (flag %d) with residual %.3g > %.3g: "
        "not a root",
        ode->p, flag, r, s->opts.ftol);
  return CYLSTAB_OK;
}

/* ---- the cylinder ------------------------------------------------------ */

int cylstab_equilibria_model_trivial(const cylstab_ode *ode, double p,
                                     double *x, void *ctx, cylstab_diag *diag) {
  (void)ode;
  if (!(p > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "nu = %g: must be > 0", p);
  cylstab_model_trivial_state(ctx, p, x);
  return CYLSTAB_OK;
}

/* Starting point for a given beta: theta, gamma from the equilibrium
 * relations of system (10) with all rates zero:
 *   theta = -R nu^2 cxa(beta),
 *   gamma (1 - R czs k) = -R nu^2 cza(beta). */
static void start_for_beta(const cylstab_model *m, double nu, double beta,
                           double x[CYLSTAB_NSTATE]) {
  double c[3];
  cylstab_aero_coeffs(&m->aero, beta, c);
  memset(x, 0, CYLSTAB_NSTATE * sizeof *x);
  x[CYLSTAB_THETA] = -m->R * nu * nu * c[CYLSTAB_AERO_CXA];
  double den = 1.0 - m->R * m->czs * m->k;
  x[CYLSTAB_GAMMA] =
      den != 0.0 ? -m->R * nu * nu * c[CYLSTAB_AERO_CZA] / den : 0.0;
  x[CYLSTAB_BETA] = beta;
}

static double dist_inf(const double *a, const double *b, size_t n) {
  double d = 0.0;
  for (size_t i = 0; i < n; i++)
    d = fmax(d, fabs(a[i] - b[i]));
  return d;
}

int cylstab_equilibria_model_find(const cylstab_model *model, double nu,
                                  double beta_lo, double beta_hi,
                                  size_t n_starts,
                                  const cylstab_equilibria_opts *opts,
                                  cylstab_equilibrium *out, size_t max,
                                  size_t *n_found, size_t *n_failed,
                                  cylstab_diag *diag) {
  *n_found = 0;
  if (n_failed != NULL)
    *n_failed = 0;
  if (!(nu > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "nu = %g: must be > 0 (the model is singular at "
                            "nu = 0)",
                            nu);
  if (!(beta_lo < beta_hi) || !isfinite(beta_lo) || !isfinite(beta_hi))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "beta range [%g, %g]: empty or reversed", beta_lo,
                            beta_hi);
  if (n_starts < 2)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "need at least 2 starting points");
  cylstab_equilibria_solver *s = NULL;
  int st = cylstab_equilibria_solver_create(CYLSTAB_NSTATE, opts, &s, diag);
  if (st != CYLSTAB_OK)
    return st;
  cylstab_ode ode;
  cylstab_model_ode(model, nu, &ode);
  /* Collected roots (kept locally so that dedup sees all of them). */
  size_t cap = n_starts + 1, nr = 0;
  cylstab_equilibrium *roots = calloc(cap, sizeof *roots);
  if (roots == NULL) {
    cylstab_equilibria_solver_free(s);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "equilibria", 0,
                            "out of memory");
  }
  for (size_t k = 0; k <= n_starts && st == CYLSTAB_OK; k++) {
    double x0[CYLSTAB_NSTATE], x[CYLSTAB_NSTATE], r;
    if (k == n_starts)
      cylstab_model_trivial_state(model, nu, x0);
    else
      start_for_beta(model, nu,
                     beta_lo + (beta_hi - beta_lo) * (double)k /
                                   (double)(n_starts - 1),
                     x0);
    cylstab_diag d1;
    cylstab_diag_clear(&d1);
    int s1 = cylstab_equilibria_solve(s, &ode, x0, x, &r, NULL, &d1);
    if (s1 == CYLSTAB_ERR_NOCONV || s1 == CYLSTAB_ERR_RHS) {
      if (n_failed != NULL)
        (*n_failed)++;
      continue;
    }
    if (s1 != CYLSTAB_OK) {
      st = s1;
      if (diag != NULL)
        *diag = d1;
      break;
    }
    if (x[CYLSTAB_BETA] < beta_lo - opts->dedup_tol ||
        x[CYLSTAB_BETA] > beta_hi + opts->dedup_tol)
      continue;
    size_t j = 0;
    for (; j < nr; j++)
      if (dist_inf(roots[j].x, x, CYLSTAB_NSTATE) <= opts->dedup_tol)
        break;
    if (j < nr) {
      roots[j].n_starts++;
      if (r < roots[j].residual) {
        memcpy(roots[j].x, x, sizeof roots[j].x);
        roots[j].residual = r;
      }
      continue;
    }
    memcpy(roots[nr].x, x, sizeof roots[nr].x);
    roots[nr].residual = r;
    roots[nr].n_starts = 1;
    roots[nr].trivial = fabs(x[CYLSTAB_GAMMA]) <= opts->dedup_tol &&
                        fabs(x[CYLSTAB_BETA]) <= opts->dedup_tol;
    nr++;
  }
  cylstab_equilibria_solver_free(s);
  if (st == CYLSTAB_OK) {
    /* Sort by beta (insertion sort; few roots). */
    for (size_t i = 1; i < nr; i++) {
      cylstab_equilibrium t = roots[i];
      size_t j = i;
      while (j > 0 && roots[j - 1].x[CYLSTAB_BETA] > t.x[CYLSTAB_BETA]) {
        roots[j] = roots[j - 1];
        j--;
      }
      roots[j] = t;
    }
    for (size_t i = 0; i < nr && i < max; i++)
      out[i] = roots[i];
    *n_found = nr;
  }
  free(roots);
  return st;
}
