/* Periodic orbits by multiple shooting (CVODE + KINSOL), monodromy and
 * Floquet multipliers (LAPACKE dgeev), starting guesses from a simulation
 * or a Hopf point. */
#include "cylstab/periodic.h"

#include "dense_impl.h"
#include "sundials_impl.h"

#include <kinsol/kinsol.h>
#include <lapacke.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#define PI 3.14159265358979323846

/* Relative step of the central difference in p for d f/d p (the right-hand
 * sides carry no parameter derivative): cbrt(machine epsilon) balances
 * truncation and rounding. */
#define FD_STEP_P 6.0e-6
/* Secant/bisection iterations that locate an extremum or a section crossing
 * on the dense output (each halves the bracket at least every other step;
 * 60 reaches the resolution of double precision). */
#define LOCATE_ITERS 60
/* Most section crossings recorded by the --from sim start. */
#define SIM_MAX_CROSSINGS 400
/* The transient is integrated in this many pieces (max_steps applies to
 * each). */
#define SIM_TRANSIENT_PIECES 100
/* A simulation whose every component varies by less than this (relative
 * to 1 + |y|) over the window has settled on an equilibrium. */
#define SIM_EQ_RANGE 1e-9
/* KINSOL's smallest scaled step (below it KINSOL stops; the residual is
 * then checked here like after any other stop). */
#define KIN_STEP_TOL 1e-14

struct cylstab_shooter {
  cylstab_ode ode; /* the base system */
  cylstab_ode var; /* the variational system, user = this shooter */
  cylstab_periodic_opts opts;
  size_t n, m, nv;
  unsigned char *var_bounded;
  cylstab_integrator *it, *itv;
  /* KINSOL: [0] fixed p (N = m n + 1), [1] pseudo-arclength (m n + 2) */
  SUNContext ctx;
  void *kin[2];
  N_Vector ku[2], kscale[2];
  SUNMatrix kJ[2];
  SUNLinearSolver kLS[2];
  /* state of the current solve */
  double p_fixed;
  double xref[CYLSTAB_ORBIT_MAX_N], fref[CYLSTAB_ORBIT_MAX_N];
  const double *u_pred, *tangent, *weights;
  int fail_status; /* why the last callback failed (CYLSTAB_*) */
  cylstab_diag fail_diag;
  cylstab_sundials_msg kin_msg; /* KINSOL's error handler */
  /* workspaces */
  double *yv;     /* nv */
  double *phi;    /* m blocks of n*n */
  double *dphidp; /* m blocks of n */
  double *xend;   /* m blocks of n */
  double *phi_u;  /* (x, T, p) the monodromies in phi belong to */
  int phi_valid;
  double *fbuf;          /* N */
  double *tan_a;         /* N*N */
  double **tan_cols;     /* N column pointers into tan_a (LU workspace) */
  sunindextype *tan_piv; /* N pivots */
  double *mono, *mono_tmp, *geev_a, *geev_work;
  lapack_int geev_lwork;
  double jx[CYLSTAB_ORBIT_MAX_N * CYLSTAB_ORBIT_MAX_N];
  double f1[CYLSTAB_ORBIT_MAX_N], f2[CYLSTAB_ORBIT_MAX_N];
};

/* ---------------------------------------------------------------- opts */

void cylstab_periodic_opts_from_params(const cylstab_params *p,
                                       cylstab_periodic_opts *out) {
  memset(out, 0, sizeof *out);
  out->segments = (size_t)p->shoot_segments;
  out->newton_tol = p->newton_tol;
  out->newton_max_iter = p->newton_max_iter;
  out->floquet_tol = p->floquet_tol;
  cylstab_integrate_opts_from_params(p, &out->integ);
  out->integ.rtol = p->shoot_rtol;
  out->integ.atol = p->shoot_atol;
  out->sim_transient = p->orbit_transient;
  out->sim_window = p->orbit_window;
  out->sim_recur_tol = p->orbit_recur_tol;
}

/* --------------------------------------------------- variational system */

/* y = (x, Z (n x n, column major), z_p): x' = f, Z' = J Z, z_p' = J z_p +
 * f_p. */
static int var_rhs(double t, const double *y, double p, double *f, void *user) {
  struct cylstab_shooter *s = user;
  size_t n = s->n;
  cylstab_ode o = s->ode;
  o.p = p;
  if (o.rhs(t, y, p, f, o.user) != 0)
    return 1;
  if (cylstab_ode_jacobian(&o, t, y, s->jx) != CYLSTAB_OK)
    return 1;
  double h = FD_STEP_P * fmax(1.0, fabs(p));
  if (o.rhs(t, y, p + h, s->f1, o.user) != 0 ||
      o.rhs(t, y, p - h, s->f2, o.user) != 0)
    return 1;
  for (size_t c = 0; c <= n; c++) {
    const double *z = y + n + c * n;
    double *dz = f + n + c * n;
    for (size_t i = 0; i < n; i++) {
      double acc = c == n ? (s->f1[i] - s->f2[i]) / (2.0 * h) : 0.0;
      for (size_t j = 0; j < n; j++)
        acc += s->jx[i + j * n] * z[j];
      dz[i] = acc;
    }
  }
  for (size_t i = 0; i < s->nv; i++)
    if (!isfinite(f[i]))
      return 1;
  return 0;
}

/* Block-diagonal approximation (the second derivatives of f coupling Z to
 * x are left out): good enough for CVODE's Newton iteration. */
static int var_jac(double t, const double *y, double p, double *jac,
                   void *user) {
  struct cylstab_shooter *s = user;
  size_t n = s->n, nv = s->nv;
  cylstab_ode o = s->ode;
  o.p = p;
  if (cylstab_ode_jacobian(&o, t, y, s->jx) != CYLSTAB_OK)
    return 1;
  memset(jac, 0, nv * nv * sizeof *jac);
  for (size_t b = 0; b < n + 2; b++)
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++)
        jac[(b * n + i) + (b * n + j) * nv] = s->jx[i + j * n];
  return 0;
}

/* ------------------------------------------------------------ segments */

static int fail(struct cylstab_shooter *s, int st) {
  s->fail_status = st;
  return st;
}

/* x1 = phi(x0, dt) at p. */
static int flow(struct cylstab_shooter *s, const double *x0, double dt,
                double p, double *x1) {
  cylstab_diag *d = &s->fail_diag;
  if (!(dt > 0.0) || !isfinite(dt))
    return fail(s, cylstab_diag_set(d, CYLSTAB_ERR_NOCONV, "shooting", 0,
                                    "non-positive period %.6g in the "
                                    "iteration",
                                    dt));
  int st = cylstab_integrator_reset(s->it, 0.0, x0, p, d);
  if (st == CYLSTAB_OK)
    st = cylstab_integrator_advance(s->it, dt, x1, d);
  if (st == CYLSTAB_DIVERGED)
    st = cylstab_diag_set(d, CYLSTAB_ERR_NOCONV, "shooting", 0,
                          "a segment left the divergence bound at t = %.6g",
                          cylstab_integrator_time(s->it));
  return st == CYLSTAB_OK ? CYLSTAB_OK : fail(s, st);
}

/* Variational flow of segment i from x0: Phi_i, d phi/dp, end state. */
static int var_flow(struct cylstab_shooter *s, size_t i, const double *x0,
                    double dt, double p) {
  size_t n = s->n;
  cylstab_diag *d = &s->fail_diag;
  if (!(dt > 0.0) || !isfinite(dt))
    return fail(s, cylstab_diag_set(d, CYLSTAB_ERR_NOCONV, "shooting", 0,
                                    "non-positive period in the iteration"));
  memset(s->yv, 0, s->nv * sizeof *s->yv);
  memcpy(s->yv, x0, n * sizeof *x0);
  for (size_t j = 0; j < n; j++)
    s->yv[n + j * n + j] = 1.0;
  int st = cylstab_integrator_reset(s->itv, 0.0, s->yv, p, d);
  if (st == CYLSTAB_OK)
    st = cylstab_integrator_advance(s->itv, dt, s->yv, d);
  if (st == CYLSTAB_DIVERGED)
    st = cylstab_diag_set(d, CYLSTAB_ERR_NOCONV, "shooting", 0,
                          "a segment left the divergence bound");
  if (st != CYLSTAB_OK)
    return fail(s, st);
  memcpy(s->xend + i * n, s->yv, n * sizeof *s->yv);
  memcpy(s->phi + i * n * n, s->yv + n, n * n * sizeof *s->yv);
  memcpy(s->dphidp + i * n, s->yv + n + n * n, n * sizeof *s->yv);
  return CYLSTAB_OK;
}

/* --------------------------------------------------- residual, Jacobian */

static double u_param(const struct cylstab_shooter *s, const double *u,
                      size_t N) {
  return N == s->n * s->m + 2 ? u[s->n * s->m + 1] : s->p_fixed;
}

/* F(u) for the system of size N (m n + 1: fixed p; m n + 2: arclength). */
static int residual(struct cylstab_shooter *s, const double *u, size_t N,
                    double *F) {
  size_t n = s->n, m = s->m, mn = n * m;
  double T = u[mn], p = u_param(s, u, N);
  for (size_t i = 0; i < m; i++) {
    double *xe = s->xend + i * n;
    int st = flow(s, u + i * n, T / (double)m, p, xe);
    if (st != CYLSTAB_OK)
      return st;
    const double *xn = u + ((i + 1) % m) * n;
    for (size_t k = 0; k < n; k++)
      F[i * n + k] = xn[k] - xe[k];
  }
  double ph = 0.0;
  for (size_t k = 0; k < n; k++)
    ph += s->fref[k] * (u[k] - s->xref[k]);
  F[mn] = ph;
  if (N == mn + 2) {
    double a = 0.0;
    for (size_t k = 0; k < N; k++)
      a += s->weights[k] * s->tangent[k] * (u[k] - s->u_pred[k]);
    F[mn + 1] = a;
  }
  return CYLSTAB_OK;
}

/* Dense Jacobian (column major, leading dimension N) of the system of size
 * N; for N = m n + 2 the last row is w .* tangent. */
static int jacobian(struct cylstab_shooter *s, const double *u, size_t N,
                    double *J) {
  size_t n = s->n, m = s->m, mn = n * m;
  double T = u[mn], p = u_param(s, u, N);
  memset(J, 0, N * N * sizeof *J);
  cylstab_ode o = s->ode;
  o.p = p;
  s->phi_valid = 0;
  for (size_t i = 0; i < m; i++) {
    int st = var_flow(s, i, u + i * n, T / (double)m, p);
    if (st != CYLSTAB_OK)
      return st;
    const double *ph = s->phi + i * n * n;
    size_t inext = (i + 1) % m;
    for (size_t c = 0; c < n; c++)
      for (size_t r = 0; r < n; r++)
        J[(i * n + r) + (i * n + c) * N] -= ph[r + c * n];
    for (size_t r = 0; r < n; r++)
      J[(i * n + r) + (inext * n + r) * N] += 1.0;
    if (o.rhs(0.0, s->xend + i * n, p, s->f1, o.user) != 0)
      return fail(s, cylstab_diag_set(&s->fail_diag, CYLSTAB_ERR_RHS,
                                      "shooting", 0,
                                      "right-hand side failed at a segment "
                                      "end"));
    for (size_t r = 0; r < n; r++)
      J[(i * n + r) + mn * N] = -s->f1[r] / (double)m;
    if (N == mn + 2)
      for (size_t r = 0; r < n; r++)
        J[(i * n + r) + (mn + 1) * N] = -s->dphidp[i * n + r];
  }
  memcpy(s->phi_u, u, (mn + 1) * sizeof *u);
  s->phi_u[mn + 1] = p;
  s->phi_valid = 1;
  for (size_t c = 0; c < n; c++)
    J[mn + c * N] = s->fref[c];
  if (N == mn + 2)
    for (size_t c = 0; c < N; c++)
      J[(mn + 1) + c * N] = s->weights[c] * s->tangent[c];
  return CYLSTAB_OK;
}

static int kin_func(N_Vector uu, N_Vector fval, void *data) {
  struct cylstab_shooter *s = data;
  size_t N = (size_t)N_VGetLength(uu);
  /* positive: recoverable, KINSOL's line search shortens the step */
  return residual(s, N_VGetArrayPointer(uu), N, N_VGetArrayPointer(fval)) ==
                 CYLSTAB_OK
             ? 0
             : 1;
}

static int kin_jac(N_Vector uu, N_Vector fu, SUNMatrix Jm, void *data,
                   N_Vector t1, N_Vector t2) {
  (void)fu;
  (void)t1;
  (void)t2;
  struct cylstab_shooter *s = data;
  size_t N = (size_t)N_VGetLength(uu);
  return jacobian(s, N_VGetArrayPointer(uu), N, SM_DATA_D(Jm)) == CYLSTAB_OK
             ? 0
             : 1;
}

/* ------------------------------------------------------------- create */

void cylstab_shooter_free(cylstab_shooter *s) {
  if (s == NULL)
    return;
  for (int k = 0; k < 2; k++) {
    if (s->kin[k] != NULL)
      KINFree(&s->kin[k]);
    if (s->kLS[k] != NULL)
      SUNLinSolFree(s->kLS[k]);
    if (s->kJ[k] != NULL)
      SUNMatDestroy(s->kJ[k]);
    if (s->ku[k] != NULL)
      N_VDestroy(s->ku[k]);
    if (s->kscale[k] != NULL)
      N_VDestroy(s->kscale[k]);
  }
  if (s->ctx != NULL)
    SUNContext_Free(&s->ctx);
  cylstab_integrator_free(s->it);
  cylstab_integrator_free(s->itv);
  free(s->var_bounded);
  free(s->yv);
  free(s->phi);
  free(s->dphidp);
  free(s->xend);
  free(s->phi_u);
  free(s->fbuf);
  free(s->tan_a);
  free(s->tan_cols);
  free(s->tan_piv);
  free(s->mono);
  free(s->mono_tmp);
  free(s->geev_a);
  free(s->geev_work);
  free(s);
}

int cylstab_shooter_create(const cylstab_ode *ode,
                           const cylstab_periodic_opts *opts,
                           cylstab_shooter **out, cylstab_diag *diag) {
  *out = NULL;
  if (ode == NULL || ode->rhs == NULL || ode->n == 0 ||
      ode->n > CYLSTAB_ORBIT_MAX_N)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "shooter", 0,
                            "the ODE must have 1 .. %d components",
                            CYLSTAB_ORBIT_MAX_N);
  if (opts->segments < 1 || opts->segments > CYLSTAB_ORBIT_MAX_M)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "shooter", 0,
                            "shoot_segments must be 1 .. %d (got %zu)",
                            CYLSTAB_ORBIT_MAX_M, opts->segments);
  if (!(opts->newton_tol > 0.0) || opts->newton_max_iter < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "shooter", 0,
                            "newton_tol must be > 0 and newton_max_iter >= "
                            "1");
  struct cylstab_shooter *s = calloc(1, sizeof *s);
  if (s == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "shooter", 0,
                            "out of memory");
  size_t n = ode->n, m = opts->segments, N = m * n + 2;
  s->ode = *ode;
  s->opts = *opts;
  s->n = n;
  s->m = m;
  s->nv = n * (n + 2);
  s->var_bounded = calloc(s->nv, 1);
  s->yv = calloc(s->nv, sizeof *s->yv);
  s->phi = calloc(m * n * n, sizeof *s->phi);
  s->dphidp = calloc(m * n, sizeof *s->dphidp);
  s->xend = calloc(m * n, sizeof *s->xend);
  s->phi_u = calloc(N, sizeof *s->phi_u);
  s->fbuf = calloc(N, sizeof *s->fbuf);
  s->tan_a = calloc(N * N, sizeof *s->tan_a);
  s->tan_cols = calloc(N, sizeof *s->tan_cols);
  s->tan_piv = calloc(N, sizeof *s->tan_piv);
  s->mono = calloc(n * n, sizeof *s->mono);
  s->mono_tmp = calloc(n * n, sizeof *s->mono_tmp);
  s->geev_a = calloc(n * n, sizeof *s->geev_a);
  if (s->var_bounded == NULL || s->yv == NULL || s->phi == NULL ||
      s->dphidp == NULL || s->xend == NULL || s->phi_u == NULL ||
      s->fbuf == NULL || s->tan_a == NULL || s->tan_cols == NULL ||
      s->tan_piv == NULL || s->mono == NULL || s->mono_tmp == NULL ||
      s->geev_a == NULL) {
    cylstab_shooter_free(s);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "shooter", 0,
                            "out of memory");
  }
  for (size_t i = 0; i < n; i++)
    s->var_bounded[i] = ode->bounded == NULL ? 1 : ode->bounded[i];
  /* dgeev workspace query, once */
  double wq = 0.0, dummy[1];
  lapack_int ln = (lapack_int)n;
  lapack_int info =
      LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', ln, s->geev_a, ln, s->f1,
                         s->f2, dummy, 1, dummy, 1, &wq, -1);
  if (info != 0) {
    cylstab_shooter_free(s);
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "dgeev", (int)info,
                            "workspace query failed (info %d)", (int)info);
  }
  s->geev_lwork = (lapack_int)wq;
  s->geev_work = calloc((size_t)s->geev_lwork + 1, sizeof *s->geev_work);
  if (s->geev_work == NULL) {
    cylstab_shooter_free(s);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "shooter", 0,
                            "out of memory");
  }
  /* integrators */
  memset(&s->var, 0, sizeof s->var);
  s->var.n = s->nv;
  s->var.rhs = var_rhs;
  s->var.jac = var_jac;
  s->var.p = ode->p;
  s->var.user = s;
  s->var.bounded = s->var_bounded;
  s->var.n_switch = 0; /* shooting assumes a C^1 right-hand side */
  int st =
      cylstab_integrator_create(ode, &opts->integ, 0.0, s->yv, &s->it, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_integrator_create(&s->var, &opts->integ, 0.0, s->yv, &s->itv,
                                   diag);
  if (st != CYLSTAB_OK) {
    cylstab_shooter_free(s);
    return st;
  }
  /* KINSOL */
  int flag = SUNContext_Create(NULL, &s->ctx);
  if (flag != 0) {
    cylstab_shooter_free(s);
    return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "SUNContext_Create", flag,
                            "SUNContext_Create failed");
  }
  for (int k = 0; k < 2 && st == CYLSTAB_OK; k++) {
    sunindextype Nk = (sunindextype)(m * n + 1 + (size_t)k);
    s->ku[k] = N_VNew_Serial(Nk, s->ctx);
    s->kscale[k] = N_VNew_Serial(Nk, s->ctx);
    s->kJ[k] = SUNDenseMatrix(Nk, Nk, s->ctx);
    s->kLS[k] = s->ku[k] != NULL && s->kJ[k] != NULL
                    ? SUNLinSol_Dense(s->ku[k], s->kJ[k], s->ctx)
                    : NULL;
    s->kin[k] = KINCreate(s->ctx);
    if (s->kscale[k] == NULL || s->kLS[k] == NULL || s->kin[k] == NULL) {
      st = cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "KINCreate", 0,
                            "cannot create the KINSOL solver");
      break;
    }
    N_VConst(1.0, s->kscale[k]);
    N_VConst(0.0, s->ku[k]);
    void *mem = s->kin[k];
    st = cylstab_sundials_check(
        KINSetErrHandlerFn(mem, cylstab_sundials_keep_error, &s->kin_msg),
        "KINSetErrHandlerFn", diag);
    if (st == CYLSTAB_OK)
      st = cylstab_sundials_check(KINInit(mem, kin_func, s->ku[k]), "KINInit",
                                  diag);
    if (st == CYLSTAB_OK)
      st = cylstab_sundials_check(KINSetUserData(mem, s), "KINSetUserData",
                                  diag);
    if (st == CYLSTAB_OK)
      st = cylstab_sundials_check(KINSetLinearSolver(mem, s->kLS[k], s->kJ[k]),
                                  "KINSetLinearSolver", diag);
    if (st == CYLSTAB_OK)
      st = cylstab_sundials_check(KINSetJacFn(mem, kin_jac), "KINSetJacFn",
                                  diag);
    /* a fresh Jacobian every iteration: exact Newton, quadratic
     * convergence, and the segment monodromies are cheap next to the
     * failed steps a stale Jacobian causes on strongly unstable orbits */
    if (st == CYLSTAB_OK)
      st = cylstab_sundials_check(KINSetMaxSetupCalls(mem, 1),
                                  "KINSetMaxSetupCalls", diag);
    if (st == CYLSTAB_OK)
      st = cylstab_sundials_check(KINSetFuncNormTol(mem, opts->newton_tol),
                                  "KINSetFuncNormTol", diag);
    if (st == CYLSTAB_OK)
      st = cylstab_sundials_check(KINSetScaledStepTol(mem, KIN_STEP_TOL),
                                  "KINSetScaledStepTol", diag);
    if (st == CYLSTAB_OK)
      st = cylstab_sundials_check(KINSetNumMaxIters(mem, opts->newton_max_iter),
                                  "KINSetNumMaxIters", diag);
  }
  if (st != CYLSTAB_OK) {
    cylstab_shooter_free(s);
    return st;
  }
  *out = s;
  return CYLSTAB_OK;
}

const cylstab_periodic_opts *cylstab_shooter_opts(const cylstab_shooter *s) {
  return &s->opts;
}

size_t cylstab_shooter_size(const cylstab_shooter *s) {
  return s->m * s->n + 2;
}

int cylstab_shooter_set_phase(cylstab_shooter *s, const double *x_ref, double p,
                              cylstab_diag *diag) {
  memcpy(s->xref, x_ref, s->n * sizeof *x_ref);
  if (s->ode.rhs(0.0, x_ref, p, s->fref, s->ode.user) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "shooting", 0,
                            "right-hand side failed at the phase reference");
  return CYLSTAB_OK;
}

void cylstab_orbit_to_u(const cylstab_orbit *o, double *u) {
  size_t mn = o->m * o->n;
  memcpy(u, o->x, mn * sizeof *u);
  u[mn] = o->period;
  u[mn + 1] = o->p;
}

void cylstab_orbit_from_u(const double *u, size_t n, size_t m,
                          cylstab_orbit *o) {
  size_t mn = m * n;
  o->n = n;
  o->m = m;
  memcpy(o->x, u, mn * sizeof *u);
  o->period = u[mn];
  o->p = u[mn + 1];
}

/* ----------------------------------------------------------- Newton */

static double max_abs(const double *v, size_t n) {
  double r = 0.0;
  for (size_t i = 0; i < n; i++)
    r = fmax(r, fabs(v[i]));
  return isfinite(r) ? r : HUGE_VAL;
}

/* Run KINSOL k on s->ku[k] (holding the guess); check the residual. */
static int newton(struct cylstab_shooter *s, int k, long *iters, double *res,
                  cylstab_diag *diag) {
  size_t N = s->m * s->n + 1 + (size_t)k;
  s->kin_msg.text[0] = '\0';
  s->fail_status = CYLSTAB_OK;
  cylstab_diag_clear(&s->fail_diag);
  int flag =
      KINSol(s->kin[k], s->ku[k], KIN_LINESEARCH, s->kscale[k], s->kscale[k]);
  long nni = 0;
  KINGetNumNonlinSolvIters(s->kin[k], &nni);
  *iters = nni;
  if (flag < 0) {
    /* KINSOL gave up (e.g. its line search found no decrease at the noise
     * floor of the integration): the iterate still counts if its residual,
     * recomputed here, meets newton_tol */
    const char *why =
        s->fail_diag.message[0] ? s->fail_diag.message : s->kin_msg.text;
    char *name = KINGetReturnFlagName(flag);
    char msg[320];
    snprintf(msg, sizeof msg, "%s%s%.200s", name != NULL ? name : "?",
             why[0] ? ": " : "", why);
    free(name);
    int rs = (flag == KIN_LINESEARCH_NONCONV || flag == KIN_MAXITER_REACHED)
                 ? residual(s, N_VGetArrayPointer(s->ku[k]), N, s->fbuf)
                 : CYLSTAB_ERR_NOCONV;
    double r = rs == CYLSTAB_OK ? max_abs(s->fbuf, N) : HUGE_VAL;
    if (!(r <= s->opts.newton_tol)) {
      cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "KINSol", flag,
                       "Newton (KINSOL) failed after %ld iterations "
                       "(residual %.3g, newton_tol %.3g): %s",
                       nni, r, s->opts.newton_tol, msg);
      return CYLSTAB_ERR_NOCONV;
    }
    *res = r;
    return CYLSTAB_OK;
  }
  /* never take KINSOL's word for it: recompute the residual */
  int st = residual(s, N_VGetArrayPointer(s->ku[k]), N, s->fbuf);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "shooting", 0,
                            "residual at KINSOL's solution: %s",
                            s->fail_diag.message);
  *res = max_abs(s->fbuf, N);
  if (!(*res <= s->opts.newton_tol)) {
    char *name = KINGetReturnFlagName(flag);
    cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "KINSol", flag,
                     "KINSOL stopped (%s) with residual %.3g > newton_tol "
                     "%.3g after %ld iterations",
                     name != NULL ? name : "?", *res, s->opts.newton_tol, nni);
    free(name);
    return CYLSTAB_ERR_NOCONV;
  }
  return CYLSTAB_OK;
}

int cylstab_shooter_solve_arclength(cylstab_shooter *s, const double *u_pred,
                                    const double *tangent,
                                    const double *weights, double *u,
                                    long *iters, double *res,
                                    cylstab_diag *diag) {
  size_t N = cylstab_shooter_size(s);
  s->u_pred = u_pred;
  s->tangent = tangent;
  s->weights = weights;
  memcpy(N_VGetArrayPointer(s->ku[1]), u_pred, N * sizeof *u);
  int st = newton(s, 1, iters, res, diag);
  if (st == CYLSTAB_OK)
    memcpy(u, N_VGetArrayPointer(s->ku[1]), N * sizeof *u);
  return st;
}

int cylstab_shooter_tangent(cylstab_shooter *s, const double *u,
                            const double *t_prev, const double *weights,
                            double *tangent, cylstab_diag *diag) {
  size_t N = cylstab_shooter_size(s);
  s->tangent = t_prev;
  s->weights = weights;
  cylstab_diag_clear(&s->fail_diag);
  int st = jacobian(s, u, N, s->tan_a);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "tangent", 0, "%s", s->fail_diag.message);
  memset(tangent, 0, N * sizeof *tangent);
  tangent[N - 1] = 1.0;
  /* SUNDIALS' dense LU: single-threaded, so the tangent (and the CSV) does
   * not depend on the BLAS thread count, which LAPACK's dgesv did at this
   * size. */
  if (cylstab_dense_solve(s->tan_a, N, tangent, s->tan_cols, s->tan_piv) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "tangent", 0,
                            "tangent: singular extended Jacobian");
  double nrm = 0.0, dot = 0.0;
  for (size_t k = 0; k < N; k++) {
    nrm += weights[k] * tangent[k] * tangent[k];
    dot += weights[k] * tangent[k] * t_prev[k];
  }
  nrm = sqrt(nrm);
  if (!(nrm > 0.0) || !isfinite(nrm))
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "tangent", 0,
                            "tangent: non-finite solution");
  double sg = dot < 0.0 ? -1.0 : 1.0;
  for (size_t k = 0; k < N; k++)
    tangent[k] *= sg / nrm;
  return CYLSTAB_OK;
}

/* ------------------------------------------------------------ Floquet */

static double cabs2(double re, double im) { return hypot(re, im); }

int cylstab_periodic_floquet(cylstab_shooter *s, cylstab_orbit *o, double *mono,
                             cylstab_diag *diag) {
  size_t n = s->n, m = s->m;
  cylstab_diag_clear(&s->fail_diag);
  /* the monodromies of the last Jacobian are reused when they belong to
   * this very orbit (bitwise: the continuation computes the tangent at a
   * point just before its multipliers) */
  int cached = s->phi_valid && s->phi_u[m * n] == o->period &&
               s->phi_u[m * n + 1] == o->p &&
               memcmp(s->phi_u, o->x, m * n * sizeof *o->x) == 0;
  for (size_t i = 0; i < m && !cached; i++) {
    s->phi_valid = 0;
    int st = var_flow(s, i, o->x + i * n, o->period / (double)m, o->p);
    if (st != CYLSTAB_OK)
      return cylstab_diag_set(diag, st, "floquet", 0, "%s",
                              s->fail_diag.message);
  }
  /* M = Phi_{m-1} ... Phi_0 */
  memcpy(s->mono, s->phi, n * n * sizeof *s->mono);
  for (size_t i = 1; i < m; i++) {
    const double *ph = s->phi + i * n * n;
    for (size_t c = 0; c < n; c++)
      for (size_t r = 0; r < n; r++) {
        double acc = 0.0;
        for (size_t k = 0; k < n; k++)
          acc += ph[r + k * n] * s->mono[k + c * n];
        s->mono_tmp[r + c * n] = acc;
      }
    memcpy(s->mono, s->mono_tmp, n * n * sizeof *s->mono);
  }
  if (mono != NULL)
    memcpy(mono, s->mono, n * n * sizeof *mono);
  memcpy(s->geev_a, s->mono, n * n * sizeof *s->mono);
  double dummy[1];
  lapack_int info = LAPACKE_dgeev_work(
      LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, s->geev_a, (lapack_int)n,
      o->mult_re, o->mult_im, dummy, 1, dummy, 1, s->geev_work, s->geev_lwork);
  if (info != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "dgeev", (int)info,
                            "eigenvalues of the monodromy matrix failed "
                            "(info %d)",
                            (int)info);
  /* sort by decreasing modulus (insertion sort, n is small); ties keep a
   * conjugate pair together with Im > 0 first */
  for (size_t i = 1; i < n; i++) {
    double re = o->mult_re[i], im = o->mult_im[i];
    size_t j = i;
    while (j > 0) {
      double a = cabs2(o->mult_re[j - 1], o->mult_im[j - 1]), b = cabs2(re, im);
      if (a > b || (a == b && o->mult_im[j - 1] >= im))
        break;
      o->mult_re[j] = o->mult_re[j - 1];
      o->mult_im[j] = o->mult_im[j - 1];
      j--;
    }
    o->mult_re[j] = re;
    o->mult_im[j] = im;
  }
  size_t triv = 0;
  double best = HUGE_VAL;
  for (size_t i = 0; i < n; i++) {
    double d = cabs2(o->mult_re[i] - 1.0, o->mult_im[i]);
    if (d < best) {
      best = d;
      triv = i;
    }
  }
  o->trivial = triv;
  o->trivial_error = best;
  o->n_unstable = 0;
  for (size_t i = 0; i < n; i++)
    if (i != triv &&
        cabs2(o->mult_re[i], o->mult_im[i]) > 1.0 + s->opts.floquet_tol)
      o->n_unstable++;
  o->stable = o->n_unstable == 0;
  return CYLSTAB_OK;
}

/* ------------------------------------------------------------ profile */

/* Locate a zero of component k of f along the last internal step
 * [ta, tb] (g(ta) = ga, g(tb) = gb of opposite signs) by the Illinois
 * method on the dense output; the state there into y. */
static int locate_on_step(struct cylstab_shooter *s, size_t k, int use_f,
                          double level, double ta, double ga, double tb,
                          double gb, double *tz, double *y,
                          cylstab_diag *diag) {
  double t = tb;
  int side = 0;
  for (int it = 0; it < LOCATE_ITERS && tb - ta > 0.0; it++) {
    t = (ta * gb - tb * ga) / (gb - ga);
    if (!(t > ta && t < tb))
      t = 0.5 * (ta + tb);
    int st = cylstab_integrator_interpolate(s->it, t, y, diag);
    if (st != CYLSTAB_OK)
      return st;
    double g;
    if (use_f) {
      if (s->ode.rhs(t, y, s->ode.p, s->f1, s->ode.user) != 0)
        return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "profile", 0,
                                "right-hand side failed");
      g = s->f1[k];
    } else {
      g = y[k] - level;
    }
    if (g == 0.0)
      break;
    if ((g < 0.0) == (ga < 0.0)) {
      ta = t;
      ga = g;
      if (side == -1)
        gb *= 0.5;
      side = -1;
    } else {
      tb = t;
      gb = g;
      if (side == 1)
        ga *= 0.5;
      side = 1;
    }
  }
  *tz = t;
  return CYLSTAB_OK;
}

int cylstab_periodic_profile(cylstab_shooter *s, cylstab_orbit *o,
                             cylstab_diag *diag) {
  size_t n = s->n;
  double y[CYLSTAB_ORBIT_MAX_N], yprev[CYLSTAB_ORBIT_MAX_N],
      fprev[CYLSTAB_ORBIT_MAX_N], fcur[CYLSTAB_ORBIT_MAX_N],
      ymid[CYLSTAB_ORBIT_MAX_N], yz[CYLSTAB_ORBIT_MAX_N];
  double sum[CYLSTAB_ORBIT_MAX_N];
  s->ode.p = o->p;
  int st = cylstab_integrator_reset(s->it, 0.0, o->x, o->p, diag);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(yprev, o->x, n * sizeof *y);
  if (s->ode.rhs(0.0, yprev, o->p, fprev, s->ode.user) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "profile", 0,
                            "right-hand side failed");
  for (size_t k = 0; k < n; k++) {
    o->xmin[k] = o->xmax[k] = yprev[k];
    sum[k] = 0.0;
  }
  double t = 0.0, T = o->period;
  long steps = 0;
  while (t < T) {
    double tp = t;
    if (++steps > s->opts.integ.max_steps)
      return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "profile", 0,
                              "more than max_steps steps over one period");
    st = cylstab_integrator_step(s->it, T, &t, y, diag);
    if (st == CYLSTAB_DIVERGED)
      return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "profile", 0,
                              "the orbit left the divergence bound");
    if (st != CYLSTAB_OK)
      return st;
    if (s->ode.rhs(t, y, o->p, fcur, s->ode.user) != 0)
      return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "profile", 0,
                              "right-hand side failed");
    /* Simpson on the step for the mean */
    st = cylstab_integrator_interpolate(s->it, 0.5 * (tp + t), ymid, diag);
    if (st != CYLSTAB_OK)
      return st;
    for (size_t k = 0; k < n; k++) {
      sum[k] += (t - tp) * (yprev[k] + 4.0 * ymid[k] + y[k]) / 6.0;
      o->xmin[k] = fmin(o->xmin[k], y[k]);
      o->xmax[k] = fmax(o->xmax[k], y[k]);
      if ((fprev[k] > 0.0 && fcur[k] < 0.0) ||
          (fprev[k] < 0.0 && fcur[k] > 0.0)) {
        double tz;
        st = locate_on_step(s, k, 1, 0.0, tp, fprev[k], t, fcur[k], &tz, yz,
                            diag);
        if (st != CYLSTAB_OK)
          return st;
        o->xmin[k] = fmin(o->xmin[k], yz[k]);
        o->xmax[k] = fmax(o->xmax[k], yz[k]);
      }
    }
    memcpy(yprev, y, n * sizeof *y);
    memcpy(fprev, fcur, n * sizeof *y);
  }
  for (size_t k = 0; k < n; k++)
    o->xmean[k] = sum[k] / T;
  return CYLSTAB_OK;
}

int cylstab_periodic_sample(cylstab_shooter *s, const cylstab_orbit *o,
                            double t, double *y, cylstab_diag *diag) {
  int st = cylstab_integrator_reset(s->it, 0.0, o->x, o->p, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (t <= 0.0) {
    memcpy(y, o->x, s->n * sizeof *y);
    return CYLSTAB_OK;
  }
  st = cylstab_integrator_advance(s->it, t, y, diag);
  return st == CYLSTAB_DIVERGED
             ? cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "sample", 0,
                                "the orbit left the divergence bound")
             : st;
}

/* -------------------------------------------------------------- solve */

int cylstab_periodic_solve(cylstab_shooter *s, cylstab_orbit *o,
                           cylstab_diag *diag) {
  size_t n = s->n, m = s->m, mn = n * m;
  if (o->n != n || o->m != m)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "periodic", 0,
                            "guess has n = %zu, m = %zu; the solver %zu, %zu",
                            o->n, o->m, n, m);
  if (!(o->period > 0.0) || !isfinite(o->period))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "periodic", 0,
                            "the period guess must be positive (got %g)",
                            o->period);
  s->p_fixed = o->p;
  s->ode.p = o->p;
  int st = cylstab_shooter_set_phase(s, o->x, o->p, diag);
  if (st != CYLSTAB_OK)
    return st;
  double *u = N_VGetArrayPointer(s->ku[0]);
  memcpy(u, o->x, mn * sizeof *u);
  u[mn] = o->period;
  long iters = 0;
  double res = 0.0;
  st = newton(s, 0, &iters, &res, diag);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(o->x, u, mn * sizeof *u);
  o->period = u[mn];
  o->residual = res;
  o->newton_iters = iters;
  st = cylstab_periodic_floquet(s, o, NULL, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_profile(s, o, diag);
  return st;
}

/* -------------------------------------------------------------- guesses */

/* The guess at p: segment starts sampled along [0, period] from x0 (the
 * integrator's own trajectory, so the guess is continuous but for the
 * period's error). */
static int sample_segments(cylstab_shooter *s, double p, const double *x0,
                           double period, cylstab_orbit *g,
                           cylstab_diag *diag) {
  size_t n = s->n, m = s->m;
  g->n = n;
  g->m = m;
  g->p = p;
  g->period = period;
  memcpy(g->x, x0, n * sizeof *x0);
  int st = cylstab_integrator_reset(s->it, 0.0, g->x, p, diag);
  for (size_t i = 1; i < m && st == CYLSTAB_OK; i++)
    st = cylstab_integrator_advance(s->it, period * (double)i / (double)m,
                                    g->x + i * n, diag);
  if (st == CYLSTAB_DIVERGED)
    st = cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "orbit", 0,
                          "the orbit left the divergence bound");
  return st;
}

int cylstab_periodic_guess_sim(cylstab_shooter *s, double p, const double *y0,
                               cylstab_orbit *g, cylstab_diag *diag) {
  size_t n = s->n;
  const cylstab_periodic_opts *op = &s->opts;
  double y[CYLSTAB_ORBIT_MAX_N], yp[CYLSTAB_ORBIT_MAX_N];
  double lo[CYLSTAB_ORBIT_MAX_N], hi[CYLSTAB_ORBIT_MAX_N];
  if (!(op->sim_transient >= 0.0) || !(op->sim_window > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "orbit", 0,
                            "orbit_transient must be >= 0 and orbit_window "
                            "> 0");
  s->ode.p = p;
  int st = cylstab_integrator_reset(s->it, 0.0, y0, p, diag);
  if (st != CYLSTAB_OK)
    return st;
  double t = 0.0;
  memcpy(y, y0, n * sizeof *y);
  /* the transient in pieces: max_steps bounds each piece, not the whole */
  for (size_t c = 1; c <= SIM_TRANSIENT_PIECES && st == CYLSTAB_OK; c++)
    st = cylstab_integrator_advance(
        s->it, op->sim_transient * (double)c / SIM_TRANSIENT_PIECES, y, diag);
  t = op->sim_transient;
  if (st != CYLSTAB_OK)
    return st;
  /* pass 1: ranges */
  for (size_t k = 0; k < n; k++)
    lo[k] = hi[k] = y[k];
  double t_end = t + op->sim_window;
  long steps = 0;
  while (t < t_end) {
    if (++steps > op->integ.max_steps * 100)
      return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "orbit", 0,
                              "too many steps in the simulation window");
    st = cylstab_integrator_step(s->it, t_end, &t, y, diag);
    if (st != CYLSTAB_OK)
      return st;
    for (size_t k = 0; k < n; k++) {
      lo[k] = fmin(lo[k], y[k]);
      hi[k] = fmax(hi[k], y[k]);
    }
  }
  size_t ks = 0;
  double scale = 0.0;
  for (size_t k = 0; k < n; k++)
    if (hi[k] - lo[k] > scale) {
      scale = hi[k] - lo[k];
      ks = k;
    }
  double ymag = 0.0;
  for (size_t k = 0; k < n; k++)
    ymag = fmax(ymag, fmax(fabs(lo[k]), fabs(hi[k])));
  if (!(scale > SIM_EQ_RANGE * (1.0 + ymag)))
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "orbit", 0,
                            "the simulation settled on an equilibrium (no "
                            "oscillation to start from)");
  double level = 0.5 * (lo[ks] + hi[ks]);
  /* pass 2: crossings */
  double *ct = malloc(SIM_MAX_CROSSINGS * sizeof *ct);
  double *cy = malloc(SIM_MAX_CROSSINGS * n * sizeof *cy);
  if (ct == NULL || cy == NULL) {
    free(ct);
    free(cy);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "orbit", 0,
                            "out of memory");
  }
  size_t nc = 0;
  memcpy(yp, y, n * sizeof *y);
  t_end = t + op->sim_window;
  steps = 0;
  while (t < t_end && nc < SIM_MAX_CROSSINGS && st == CYLSTAB_OK) {
    double tp = t;
    if (++steps > op->integ.max_steps * 100) {
      st = cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "orbit", 0,
                            "too many steps in the simulation window");
      break;
    }
    st = cylstab_integrator_step(s->it, t_end, &t, y, diag);
    if (st != CYLSTAB_OK)
      break;
    double ga = yp[ks] - level, gb = y[ks] - level;
    if (ga < 0.0 && gb >= 0.0) {
      double tz;
      st = locate_on_step(s, ks, 0, level, tp, ga, t, gb, &tz, cy + nc * n,
                          diag);
      ct[nc++] = tz;
    }
    memcpy(yp, y, n * sizeof *y);
  }
  if (st != CYLSTAB_OK) {
    free(ct);
    free(cy);
    return st;
  }
  double period = 0.0;
  const double *yl = NULL;
  if (nc >= 2) {
    const double *last = cy + (nc - 1) * n;
    for (size_t j = nc - 1; j-- > 0;) {
      double d = 0.0;
      for (size_t k = 0; k < n; k++)
        d = fmax(d, fabs(cy[j * n + k] - last[k]));
      if (d <= op->sim_recur_tol * scale) {
        period = ct[nc - 1] - ct[j];
        yl = last;
        break;
      }
    }
  }
  if (yl == NULL) {
    free(ct);
    free(cy);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "orbit", 0,
                            "no periodic recurrence within orbit_window = %g "
                            "(%zu section crossings of %s): the motion may "
                            "be quasi-periodic, chaotic or still transient",
                            op->sim_window, nc,
                            s->ode.names != NULL ? s->ode.names[ks] : "x");
  }
  st = sample_segments(s, p, yl, period, g, diag);
  free(ct);
  free(cy);
  return st;
}

int cylstab_periodic_guess_point(cylstab_shooter *s, double p, const double *x0,
                                 double period, cylstab_orbit *guess,
                                 cylstab_diag *diag) {
  if (!(period > 0.0) || !isfinite(period))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "orbit", 0,
                            "the period of the start must be > 0 (got %g)",
                            period);
  for (size_t k = 0; k < s->n; k++)
    if (!isfinite(x0[k]))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "orbit", 0,
                              "the start point is not finite");
  s->ode.p = p;
  return sample_segments(s, p, x0, period, guess, diag);
}

int cylstab_periodic_guess_hopf(const cylstab_hopf_point *h, double p, size_t m,
                                cylstab_orbit *g, cylstab_diag *diag) {
  if (h->n == 0 || h->n > CYLSTAB_ORBIT_MAX_N || m < 1 ||
      m > CYLSTAB_ORBIT_MAX_M || !(h->omega > 0.0) || !(h->l1 != 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "hopf start", 0,
                            "the Hopf point needs omega > 0 and l1 != 0");
  double r2 = -h->dre_dp * (p - h->p) / (h->omega * h->l1);
  if (!(r2 > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "hopf start", 0,
                            "no small cycle at p = %.10g on this side of the "
                            "Hopf point p_H = %.10g (l1 = %.4g, "
                            "dRe/dp = %.4g)",
                            p, h->p, h->l1, h->dre_dp);
  double r = sqrt(r2);
  size_t n = h->n;
  g->n = n;
  g->m = m;
  g->p = p;
  g->period = 2.0 * PI / h->omega;
  for (size_t i = 0; i < m; i++) {
    double ph = 2.0 * PI * (double)i / (double)m;
    for (size_t k = 0; k < n; k++)
      g->x[i * n + k] =
          h->x[k] + 2.0 * r * (h->q_re[k] * cos(ph) - h->q_im[k] * sin(ph));
  }
  return CYLSTAB_OK;
}
