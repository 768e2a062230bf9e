/* Dense Newton with KINSOL; see newton.h. */
#include "cylstab/core/newton.h"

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

struct cylstab_newton {
  size_t n;
  cylstab_newton_opts opts;
  cylstab_newton_fn f;
  cylstab_newton_jac_fn jac;
  void *user;
  SUNContext ctx;
  void *mem;
  N_Vector u, scale;
  SUNMatrix J;
  SUNLinearSolver LS;
  double *F; /* n: the residual recomputed here */
  /* the last residual KINSOL had evaluated (at F_u), so that the check
   * after KINSOL returns needs no second evaluation at the same point */
  double *F_u, *F_last;
  int F_valid;
  /* each row's scale, max(1, sum_j |J_ij| |u_j|) at the last Jacobian:
   * the size of the terms the row sums, to which its residual is held
   * (have_scale 0: none yet, the residual taken as it is) */
  double *row_scale;
  int have_scale;
  cylstab_sundials_msg last_error; /* KINSOL's error handler */
};

void cylstab_newton_opts_default(cylstab_newton_opts *opts) {
  opts->ftol = 1e-12;
  opts->max_iter = 100;
  opts->step_tol = 0.0;
}

static int kin_f(N_Vector u, N_Vector fval, void *data) {
  struct cylstab_newton *s = data;
  const double *ud = N_VGetArrayPointer(u);
  double *fd = N_VGetArrayPointer(fval);
  int r = s->f(ud, fd, s->user);
  s->F_valid = r == 0;
  if (r == 0) {
    memcpy(s->F_u, ud, s->n * sizeof *ud);
    memcpy(s->F_last, fd, s->n * sizeof *fd);
  }
  return r == 0 ? 0 : (r > 0 ? 1 : -1);
}

static int kin_jac(N_Vector u, N_Vector fu, SUNMatrix J, void *data,
                   N_Vector t1, N_Vector t2) {
  (void)fu;
  (void)t1;
  (void)t2;
  struct cylstab_newton *s = data;
  const double *ud = N_VGetArrayPointer(u);
  const double *Jd = SM_DATA_D(J);
  int r = s->jac(ud, SM_DATA_D(J), s->user);
  if (r == 0) {
    for (size_t i = 0; i < s->n; i++) {
      double sum = 0.0;
      for (size_t j = 0; j < s->n; j++)
        sum += fabs(Jd[i + j * s->n]) * fabs(ud[j]);
      s->row_scale[i] = isfinite(sum) ? fmax(1.0, sum) : 1.0;
    }
    s->have_scale = 1;
  }
  return r == 0 ? 0 : (r > 0 ? 1 : -1);
}

void cylstab_newton_free(cylstab_newton *s) {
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
  free(s->F);
  free(s->F_u);
  free(s->F_last);
  free(s->row_scale);
  free(s);
}

/* The KINSOL settings, each call checked at the boundary. */
static int configure(struct cylstab_newton *s, cylstab_diag *diag) {
  void *mem = s->mem;
  int st = cylstab_sundials_check(
      KINSetErrHandlerFn(mem, cylstab_sundials_keep_error, &s->last_error),
      "KINSetErrHandlerFn", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetPrintLevel(mem, 0), "KINSetPrintLevel",
                                diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINInit(mem, kin_f, s->u), "KINInit", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetUserData(mem, s), "KINSetUserData", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetLinearSolver(mem, s->LS, s->J),
                                "KINSetLinearSolver", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetJacFn(mem, kin_jac), "KINSetJacFn", diag);
  /* A fresh Jacobian every iteration: exact Newton, quadratic convergence;
   * the systems are small, and a stale Jacobian costs failed steps on
   * strongly unstable periodic orbits. */
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetMaxSetupCalls(mem, 1),
                                "KINSetMaxSetupCalls", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetFuncNormTol(mem, s->opts.ftol),
                                "KINSetFuncNormTol", diag);
  if (st == CYLSTAB_OK && s->opts.step_tol > 0.0)
    st = cylstab_sundials_check(KINSetScaledStepTol(mem, s->opts.step_tol),
                                "KINSetScaledStepTol", diag);
  if (st == CYLSTAB_OK)
    st = cylstab_sundials_check(KINSetNumMaxIters(mem, s->opts.max_iter),
                                "KINSetNumMaxIters", diag);
  return st;
}

int cylstab_newton_create(size_t n, const cylstab_newton_opts *opts,
                          cylstab_newton_fn f, cylstab_newton_jac_fn jac,
                          void *user, cylstab_newton **out,
                          cylstab_diag *diag) {
  *out = NULL;
  if (n == 0 || f == NULL || jac == NULL || !(opts->ftol > 0.0) ||
      opts->max_iter < 1 || !(opts->step_tol >= 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "newton", 0,
                            "need n > 0, a residual and a Jacobian, ftol > "
                            "0, max_iter >= 1 and step_tol >= 0");
  struct cylstab_newton *s = calloc(1, sizeof *s);
  if (s != NULL) {
    s->F = calloc(n, sizeof *s->F);
    s->F_u = calloc(n, sizeof *s->F_u);
    s->F_last = calloc(n, sizeof *s->F_last);
    s->row_scale = calloc(n, sizeof *s->row_scale);
  }
  if (s == NULL || s->F == NULL || s->F_u == NULL || s->F_last == NULL ||
      s->row_scale == NULL) {
    if (s != NULL) {
      free(s->F);
      free(s->F_u);
      free(s->F_last);
      free(s->row_scale);
    }
    free(s);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "newton", 0,
                            "out of memory");
  }
  s->n = n;
  s->opts = *opts;
  s->f = f;
  s->jac = jac;
  s->user = user;
  int st = cylstab_sundials_check(SUNContext_Create(NULL, &s->ctx),
                                  "SUNContext_Create", diag);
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
    st = configure(s, diag);
  }
  if (st != CYLSTAB_OK) {
    cylstab_newton_free(s);
    return st;
  }
  *out = s;
  return CYLSTAB_OK;
}

size_t cylstab_newton_size(const cylstab_newton *s) { return s->n; }

/* max_i |F_i| / row_scale_i (the scales of the last Jacobian, 1 before
 * any) */
static double scaled_norm(const struct cylstab_newton *s, const double *F) {
  double r = 0.0;
  for (size_t i = 0; i < s->n; i++)
    r = fmax(r, fabs(F[i]) / (s->have_scale ? s->row_scale[i] : 1.0));
  return isfinite(r) ? r : HUGE_VAL;
}

double cylstab_newton_residual(cylstab_newton *s, const double *u,
                               double *F_out) {
  double *F = F_out != NULL ? F_out : s->F;
  if (s->f(u, F, s->user) != 0)
    return HUGE_VAL;
  return scaled_norm(s, F);
}

int cylstab_newton_solve(cylstab_newton *s, double *u, const cylstab_diag *why,
                         double *res_norm, long *iters, cylstab_diag *diag) {
  if (res_norm != NULL)
    *res_norm = HUGE_VAL;
  if (iters != NULL)
    *iters = 0;
  memcpy(N_VGetArrayPointer(s->u), u, s->n * sizeof *u);
  s->last_error.text[0] = '\0';
  s->F_valid = 0;
  s->have_scale = 0;
  int flag = KINSol(s->mem, s->u, KIN_LINESEARCH, s->scale, s->scale);
  long nni = 0;
  KINGetNumNonlinSolvIters(s->mem, &nni);
  if (iters != NULL)
    *iters = nni;
  memcpy(u, N_VGetArrayPointer(s->u), s->n * sizeof *u);
  /* never take KINSOL's word for it: the residual decides, as the callback
   * computed it at this very iterate (evaluated again when KINSOL's last
   * evaluation was at another point); a failure of KINSOL's line search at
   * the noise floor of an integrated residual still gives a root when the
   * residual meets ftol */
  double r;
  if (s->F_valid && memcmp(s->F_u, u, s->n * sizeof *u) == 0) {
    r = scaled_norm(s, s->F_last);
  } else {
    r = cylstab_newton_residual(s, u, NULL);
  }
  if (res_norm != NULL)
    *res_norm = r;
  if (r <= s->opts.ftol)
    return CYLSTAB_OK;
  const char *cb = why != NULL && why->message[0] ? why->message : "";
  const char *kin = s->last_error.text;
  char *name = KINGetReturnFlagName(flag);
  int st = r == HUGE_VAL && flag >= 0 ? CYLSTAB_ERR_RHS : CYLSTAB_ERR_NOCONV;
  cylstab_diag_set(diag, st, "KINSol", flag,
                   "Newton (KINSOL, %s) stopped after %ld iterations with "
                   "residual %.3g > %.3g (relative to each row's "
                   "scale)%s%.120s%s%.120s",
                   name != NULL ? name : "?", nni, r, s->opts.ftol,
                   cb[0] ? ": " : "", cb, kin[0] ? ": " : "", kin);
  free(name);
  return st;
}
