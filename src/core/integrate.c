/* CVODE wrapper: dense output, restarts at switching functions, divergence
 * bound. */
#include "cylstab/core/integrate.h"

#include "sundials_impl.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

struct cylstab_integrator {
  cylstab_ode ode;
  cylstab_integrate_opts opts;
  SUNContext ctx;
  void *mem;
  N_Vector y;
  /* wraps the caller's array of a dense output (N_VSetArrayPointer), so
   * that an interpolation allocates nothing */
  N_Vector yout;
  SUNMatrix A;
  SUNLinearSolver LS;
  SUNNonlinearSolver NLS; /* fixed-point iteration only */
  double t;               /* time of the last returned state */
  double tn; /* end of the last step, or the switch crossing it hit */
  long restarts;
  /* A switch crossing was returned at tn: CVODE is restarted there at the
   * next step, not at once, so that the dense output of the step that
   * contained the crossing stays usable up to tn. */
  int restart_pending;
  /* The right-hand side failed (non-zero status or non-finite value). */
  int rhs_failed;
  double rhs_fail_t;
  long acc[3]; /* steps, rhs and Jacobian evaluations before restarts */
  cylstab_sundials_msg last_error; /* from CVODE's error handler */
};

/* A failing right-hand side (non-zero status, or a non-finite value, which
 * the ODE interface counts as failure) is unrecoverable: CVODE stops at once
 * with CV_UNREC_RHSFUNC_ERR instead of shrinking the step towards the place
 * of the failure until the step limit hides the cause. */
static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *data) {
  struct cylstab_integrator *it = data;
  double *f = N_VGetArrayPointer(ydot);
  int bad =
      it->ode.rhs(t, N_VGetArrayPointer(y), it->ode.p, f, it->ode.user) != 0;
  for (size_t i = 0; i < it->ode.n && !bad; i++)
    bad = !isfinite(f[i]);
  if (bad) {
    it->rhs_failed = 1;
    it->rhs_fail_t = t;
    return -1;
  }
  return 0;
}

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J,
                  void *data, N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)fy;
  (void)t1;
  (void)t2;
  (void)t3;
  struct cylstab_integrator *it = data;
  return it->ode.jac(t, N_VGetArrayPointer(y), it->ode.p, SM_DATA_D(J),
                     it->ode.user) == 0
             ? 0
             : 1;
}

static int cv_roots(sunrealtype t, N_Vector y, sunrealtype *g, void *data) {
  struct cylstab_integrator *it = data;
  return it->ode.switches(t, N_VGetArrayPointer(y), it->ode.p, g,
                          it->ode.user) == 0
             ? 0
             : 1;
}

/* Translate a SUNDIALS flag at the boundary, keeping callee and raw flag. */
static int check_cv(struct cylstab_integrator *it, int flag, const char *fn,
                    cylstab_diag *diag) {
  if (flag >= 0)
    return CYLSTAB_OK;
  int st = (flag == CV_RHSFUNC_FAIL || flag == CV_FIRST_RHSFUNC_ERR ||
            flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR)
               ? CYLSTAB_ERR_RHS
               : CYLSTAB_ERR_SOLVER;
  if (st == CYLSTAB_ERR_RHS && it != NULL && it->rhs_failed)
    return cylstab_diag_set(diag, st, fn, flag,
                            "the right-hand side failed (error status or "
                            "non-finite value) at t = %.10g, p = %.10g "
                            "(%s flag %d)",
                            it->rhs_fail_t, it->ode.p, fn, flag);
  return cylstab_diag_set(diag, st, fn, flag,
                          "%s failed at t = %.10g (flag %d)%s%s", fn,
                          it != NULL ? it->tn : 0.0, flag,
                          it != NULL && it->last_error.text[0] ? ": " : "",
                          it != NULL ? it->last_error.text : "");
}

void cylstab_integrate_opts_default(cylstab_integrate_opts *out) {
  memset(out, 0, sizeof *out);
  /* rtol 1e-8, atol 1e-10: eight digits of a trajectory over the
   * thousands of time units a transient can last, well inside what the
   * classification of a settled motion needs (relative 1e-3) */
  out->rtol = 1e-8;
  out->atol = 1e-10;
  /* a bound on the work of one call, not on the accuracy: 1e5 steps cover
   * 1e4 time units at the shortest steps seen on smooth problems */
  out->max_steps = 100000;
  /* Adams: the systems here are not stiff */
  out->method = CYLSTAB_METHOD_ADAMS;
  /* no divergence bound unless the caller sets one */
  out->bound = 0.0;
  out->h_max = 0.0;
  /* Newton: safe on any problem (a caller that knows its system is not
   * stiff may choose the cheaper fixed-point iteration) */
  out->iteration = CYLSTAB_ITER_NEWTON;
  /* SUNDIALS' own: every integration bit for bit as before; the shooter's
   * variational integrations choose cylstab's */
  out->vector_ops = CYLSTAB_VECOPS_SUNDIALS;
}

void cylstab_integrator_free(cylstab_integrator *it) {
  if (it == NULL)
    return;
  if (it->mem != NULL)
    CVodeFree(&it->mem);
  if (it->LS != NULL)
    SUNLinSolFree(it->LS);
  if (it->NLS != NULL)
    SUNNonlinSolFree(it->NLS);
  if (it->A != NULL)
    SUNMatDestroy(it->A);
  if (it->y != NULL)
    N_VDestroy(it->y);
  if (it->yout != NULL)
    N_VDestroy(it->yout);
  if (it->ctx != NULL)
    SUNContext_Free(&it->ctx);
  free(it);
}

/* Newton iteration with SUNDIALS' dense linear solver and the ODE's
 * Jacobian when it has one. */
static int set_newton(struct cylstab_integrator *it, cylstab_diag *diag) {
  sunindextype n = (sunindextype)it->ode.n;
  it->A = SUNDenseMatrix(n, n, it->ctx);
  it->LS = it->A != NULL ? SUNLinSol_Dense(it->y, it->A, it->ctx) : NULL;
  if (it->LS == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "SUNLinSol_Dense", 0,
                            "cannot create the dense linear solver");
  int st = check_cv(it, CVodeSetLinearSolver(it->mem, it->LS, it->A),
                    "CVodeSetLinearSolver", diag);
  if (st == CYLSTAB_OK && it->ode.jac != NULL)
    st = check_cv(it, CVodeSetJacFn(it->mem, cv_jac), "CVodeSetJacFn", diag);
  return st;
}

/* Fixed-point iteration (no acceleration vectors): no matrix, no linear
 * solver. */
static int set_fixed_point(struct cylstab_integrator *it, cylstab_diag *diag) {
  it->NLS = SUNNonlinSol_FixedPoint(it->y, 0, it->ctx);
  if (it->NLS == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "SUNNonlinSol_FixedPoint",
                            0, "cannot create the fixed-point solver");
  return check_cv(it, CVodeSetNonlinearSolver(it->mem, it->NLS),
                  "CVodeSetNonlinearSolver", diag);
}

int cylstab_integrator_create(const cylstab_ode *ode,
                              const cylstab_integrate_opts *opts, double t0,
                              const double *y0, cylstab_integrator **out,
                              cylstab_diag *diag) {
  *out = NULL;
  if (ode == NULL || ode->n == 0 || ode->rhs == NULL ||
      (ode->n_switch > 0 && ode->switches == NULL))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "integrator", 0,
                            "incomplete ODE description");
  if (!(opts->rtol > 0.0) || !(opts->atol > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "integrator", 0,
                            "tolerances must be positive (rtol %g, atol %g)",
                            opts->rtol, opts->atol);
  struct cylstab_integrator *it = calloc(1, sizeof *it);
  if (it == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "integrator", 0,
                            "out of memory");
  it->ode = *ode;
  it->opts = *opts;
  it->t = it->tn = t0;
  sunindextype n = (sunindextype)ode->n;
  int flag = SUNContext_Create(NULL, &it->ctx);
  if (flag != 0) {
    free(it);
    return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "SUNContext_Create", flag,
                            "SUNContext_Create failed (flag %d)", flag);
  }
  int st = CYLSTAB_OK;
  it->y = N_VNew_Serial(n, it->ctx);
  if (it->y == NULL) {
    cylstab_integrator_free(it);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "N_VNew_Serial", 0,
                            "out of memory");
  }
  memcpy(N_VGetArrayPointer(it->y), y0, ode->n * sizeof(double));
  it->yout = N_VMake_Serial(n, N_VGetArrayPointer(it->y), it->ctx);
  if (it->yout == NULL) {
    cylstab_integrator_free(it);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "N_VMake_Serial", 0,
                            "out of memory");
  }
  /* before CVodeInit, whose clones of y copy the operations */
  if (opts->vector_ops == CYLSTAB_VECOPS_OWN) {
    cylstab_nvector_own_ops(it->y);
    /* CVodeGetDky computes the dense output with the output vector's
     * operations */
    cylstab_nvector_own_ops(it->yout);
  }
  it->mem = CVodeCreate(opts->method == CYLSTAB_METHOD_BDF ? CV_BDF : CV_ADAMS,
                        it->ctx);
  if (it->mem == NULL) {
    cylstab_integrator_free(it);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "CVodeCreate", 0,
                            "CVodeCreate failed");
  }
  flag = CVodeSetErrHandlerFn(it->mem, cylstab_sundials_keep_error,
                              &it->last_error);
  if (st == CYLSTAB_OK)
    st = check_cv(it, flag, "CVodeSetErrHandlerFn", diag);
  if (st == CYLSTAB_OK)
    st = check_cv(it, CVodeInit(it->mem, cv_rhs, t0, it->y), "CVodeInit", diag);
  if (st == CYLSTAB_OK)
    st = check_cv(it, CVodeSetUserData(it->mem, it), "CVodeSetUserData", diag);
  if (st == CYLSTAB_OK)
    st = check_cv(it, CVodeSStolerances(it->mem, opts->rtol, opts->atol),
                  "CVodeSStolerances", diag);
  if (st == CYLSTAB_OK)
    st = check_cv(it, CVodeSetMaxNumSteps(it->mem, -1), "CVodeSetMaxNumSteps",
                  diag);
  if (st == CYLSTAB_OK && opts->h_max > 0.0)
    st = check_cv(it, CVodeSetMaxStep(it->mem, opts->h_max), "CVodeSetMaxStep",
                  diag);
  if (st == CYLSTAB_OK) {
    if (opts->iteration == CYLSTAB_ITER_FIXED_POINT)
      st = set_fixed_point(it, diag);
    else
      st = set_newton(it, diag);
  }
  if (st == CYLSTAB_OK && ode->n_switch > 0) {
    st = check_cv(it, CVodeRootInit(it->mem, (int)ode->n_switch, cv_roots),
                  "CVodeRootInit", diag);
  }
  if (st != CYLSTAB_OK) {
    cylstab_integrator_free(it);
    return st;
  }
  *out = it;
  return CYLSTAB_OK;
}

int cylstab_integrator_reset(cylstab_integrator *it, double t0,
                             const double *y0, double p, cylstab_diag *diag) {
  if (!isnan(p))
    it->ode.p = p;
  memcpy(N_VGetArrayPointer(it->y), y0, it->ode.n * sizeof(double));
  it->t = it->tn = t0;
  it->restarts = 0;
  it->restart_pending = 0;
  it->rhs_failed = 0;
  memset(it->acc, 0, sizeof it->acc);
  it->last_error.text[0] = '\0';
  return check_cv(it, CVodeReInit(it->mem, t0, it->y), "CVodeReInit", diag);
}

static int out_of_bound(const struct cylstab_integrator *it, const double *y) {
  if (it->ode.domain != NULL && it->ode.domain(y, it->ode.p, it->ode.user) != 0)
    return 1;
  if (!(it->opts.bound > 0.0))
    return 0;
  for (size_t i = 0; i < it->ode.n; i++) {
    if (it->ode.bounded != NULL && !it->ode.bounded[i])
      continue;
    if (!(fabs(y[i]) <= it->opts.bound))
      return 1;
  }
  return 0;
}

/* CVodeReInit zeroes CVODE's counters: keep them. */
static void add_counts(struct cylstab_integrator *it) {
  long v = 0;
  if (CVodeGetNumSteps(it->mem, &v) == CV_SUCCESS)
    it->acc[0] += v;
  if (CVodeGetNumRhsEvals(it->mem, &v) == CV_SUCCESS)
    it->acc[1] += v;
  if (CVodeGetNumJacEvals(it->mem, &v) == CV_SUCCESS)
    it->acc[2] += v;
}

/* One CVODE step. At a switching-function crossing the step ends there
 * (it->y is the state at the crossing) and the restart (CVodeReInit, so
 * that the next step starts on the new polynomial piece with fresh
 * history) is done at the beginning of the next step: until then the dense
 * output of the step that contained the crossing serves output times up to
 * it (CVodeReInit discards it). Leaves the state in it->y and its time in
 * it->tn. */
static int one_step(struct cylstab_integrator *it, double t_toward,
                    cylstab_diag *diag) {
  if (it->restart_pending) {
    add_counts(it);
    it->restart_pending = 0;
    int st =
        check_cv(it, CVodeReInit(it->mem, it->tn, it->y), "CVodeReInit", diag);
    if (st != CYLSTAB_OK)
      return st;
  }
  sunrealtype tret = it->tn;
  int flag = CVode(it->mem, t_toward, it->y, &tret, CV_ONE_STEP);
  if (flag < 0)
    return check_cv(it, flag, "CVode", diag);
  it->tn = tret;
  if (flag == CV_ROOT_RETURN) {
    it->restarts++;
    it->restart_pending = 1;
  }
  return CYLSTAB_OK;
}

int cylstab_integrator_advance(cylstab_integrator *it, double t_out,
                               double *y_out, cylstab_diag *diag) {
  long steps = 0;
  if (t_out < it->t)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "integrator", 0,
                            "output time %.10g is before the current time "
                            "%.10g",
                            t_out, it->t);
  while (it->tn < t_out) {
    if (++steps > it->opts.max_steps)
      return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "CVode", 0,
                              "more than max_steps = %ld steps between "
                              "t = %.10g and %.10g (stopped at %.10g)",
                              it->opts.max_steps, it->t, t_out, it->tn);
    int st = one_step(it, t_out, diag);
    if (st != CYLSTAB_OK)
      return st;
    const double *y = N_VGetArrayPointer(it->y);
    if (out_of_bound(it, y)) {
      memcpy(y_out, y, it->ode.n * sizeof *y_out);
      it->t = it->tn;
      return CYLSTAB_DIVERGED;
    }
  }
  int st = cylstab_integrator_interpolate(it, t_out, y_out, diag);
  if (st == CYLSTAB_OK)
    it->t = t_out;
  return st;
}

int cylstab_integrator_step(cylstab_integrator *it, double t_limit, double *t,
                            double *y, cylstab_diag *diag) {
  int st;
  if (it->tn >= t_limit) {
    st = cylstab_integrator_interpolate(it, t_limit, y, diag);
    if (st == CYLSTAB_OK)
      *t = it->t = t_limit;
    return st;
  }
  st = one_step(it, t_limit, diag);
  if (st != CYLSTAB_OK)
    return st;
  const double *yc = N_VGetArrayPointer(it->y);
  if (out_of_bound(it, yc)) {
    memcpy(y, yc, it->ode.n * sizeof *y);
    *t = it->t = it->tn;
    return CYLSTAB_DIVERGED;
  }
  if (it->tn > t_limit) {
    st = cylstab_integrator_interpolate(it, t_limit, y, diag);
    if (st == CYLSTAB_OK)
      *t = it->t = t_limit;
    return st;
  }
  memcpy(y, yc, it->ode.n * sizeof *y);
  *t = it->t = it->tn;
  return CYLSTAB_OK;
}

double cylstab_integrator_time(const cylstab_integrator *it) { return it->t; }

int cylstab_integrator_interpolate(cylstab_integrator *it, double t, double *y,
                                   cylstab_diag *diag) {
  /* past a crossing the interpolant would still follow the old piece */
  if (t > it->tn)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "integrator", 0,
                            "interpolation at t = %.17g past the last state "
                            "at t = %.17g",
                            t, it->tn);
  if (t == it->tn) {
    memcpy(y, N_VGetArrayPointer(it->y), it->ode.n * sizeof *y);
    return CYLSTAB_OK;
  }
  N_VSetArrayPointer(y, it->yout);
  return check_cv(it, CVodeGetDky(it->mem, t, 0, it->yout), "CVodeGetDky",
                  diag);
}

void cylstab_integrator_stats(const cylstab_integrator *it,
                              cylstab_integrate_stats *out) {
  long v = 0;
  memset(out, 0, sizeof *out);
  out->steps = it->acc[0];
  out->rhs_evals = it->acc[1];
  out->jac_evals = it->acc[2];
  if (CVodeGetNumSteps(it->mem, &v) == CV_SUCCESS)
    out->steps += v;
  if (CVodeGetNumRhsEvals(it->mem, &v) == CV_SUCCESS)
    out->rhs_evals += v;
  if (CVodeGetNumJacEvals(it->mem, &v) == CV_SUCCESS)
    out->jac_evals += v;
  out->restarts = it->restarts;
}

int cylstab_integrate(const cylstab_ode *ode,
                      const cylstab_integrate_opts *opts, double t0,
                      const double *y0, double t1, double *y1,
                      cylstab_diag *diag) {
  cylstab_integrator *it = NULL;
  int st = cylstab_integrator_create(ode, opts, t0, y0, &it, diag);
  if (st != CYLSTAB_OK)
    return st;
  st = cylstab_integrator_advance(it, t1, y1, diag);
  cylstab_integrator_free(it);
  return st;
}

double cylstab_grid_point(double a, double step, size_t k) {
  double x = a + (double)k * step;
  char buf[40];
  snprintf(buf, sizeof buf, "%.15g", x);
  return strtod(buf, NULL);
}

/* The end of a grid is included within this many steps of a grid point. */
#define GRID_END_TOL 1e-9
/* The most points a grid may have (a guard against a step of 1e-300). */
#define GRID_MAX_POINTS 1e8

size_t cylstab_grid_count(double a, double b, double step) {
  if (!isfinite(a) || !isfinite(b) || !isfinite(step) || !(b >= a) ||
      !(step > 0.0))
    return 0;
  double n = floor((b - a) / step + GRID_END_TOL) + 1.0;
  if (!(n >= 1.0) || n > GRID_MAX_POINTS)
    return 0;
  return (size_t)n;
}

int cylstab_integrate_grid(const cylstab_ode *ode,
                           const cylstab_integrate_opts *opts, double t0,
                           const double *y0, double t1, double dt,
                           cylstab_sample_fn sample, void *user, double *t_last,
                           double *y_last, cylstab_diag *diag) {
  size_t n = cylstab_grid_count(t0, t1, dt);
  if (!(t1 > t0) || n == 0 || sample == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_integrate_grid",
                            0,
                            "need t1 > t0, dt > 0 and at most 1e8 samples "
                            "(got t0 = %g, t1 = %g, dt = %g)",
                            t0, t1, dt);
  double *y = malloc(2 * ode->n * sizeof *y), *last = y + ode->n;
  if (y == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "cylstab_integrate_grid",
                            0, "out of memory");
  memcpy(y, y0, ode->n * sizeof *y);
  memcpy(last, y0, ode->n * sizeof *y);
  cylstab_integrator *it = NULL;
  int st = cylstab_integrator_create(ode, opts, t0, y0, &it, diag);
  double t = t0;
  /* the grid, then t1 itself when the last grid point falls short of it by
   * more than the grid's end tolerance */
  double t_grid_end = cylstab_grid_point(t0, dt, n - 1);
  size_t n_out = n + (t1 - t_grid_end > GRID_END_TOL * dt ? 1 : 0);
  for (size_t k = 0; st == CYLSTAB_OK && k < n_out; k++) {
    double tk = k < n ? cylstab_grid_point(t0, dt, k) : t1;
    if (k > 0) {
      st = cylstab_integrator_advance(it, tk, y, diag);
      if (st == CYLSTAB_DIVERGED)
        tk = cylstab_integrator_time(it);
      else if (st != CYLSTAB_OK)
        break;
    }
    t = tk;
    memcpy(last, y, ode->n * sizeof *y);
    int s = sample(tk, y, user);
    if (s != CYLSTAB_OK)
      st = s;
  }
  if (t_last != NULL)
    *t_last = t;
  if (y_last != NULL)
    memcpy(y_last, last, ode->n * sizeof *y);
  cylstab_integrator_free(it);
  free(y);
  return st;
}
