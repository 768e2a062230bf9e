/* Periodic orbits by multiple shooting: the shooting system and its
 * Jacobian, the shooter's workspaces, Newton at fixed p and on the
 * pseudo-arclength system (newton.h), the tangent of a branch. */
#include "periodic_impl.h"

#include "dense_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- opts */

void cylstab_periodic_opts_default(cylstab_periodic_opts *out) {
  memset(out, 0, sizeof *out);
  /* quarter-period segments keep the segment monodromies well conditioned
   * on unstable orbits (a single segment's monodromy grows like the
   * largest multiplier) at a Newton system of size 4 n + 1 */
  out->segments = 4;
  /* residual 1e-10: two orders above the integration noise of rtol 1e-12
   * over a period, so that KINSOL can reach it */
  out->newton_tol = 1e-10;
  out->newton_max_iter = 20; /* quadratic convergence needs a handful */
  /* |mu| > 1 + 1e-6 is unstable: above the multipliers' error at these
   * tolerances (the trivial one's distance from 1 measures it) */
  out->floquet_tol = 1e-6;
  cylstab_integrate_opts_default(&out->integ);
  out->integ.rtol = 1e-12; /* the integration noise well below newton_tol */
  out->integ.atol = 1e-13;
  /* fixed-point iteration: the variational system is as non-stiff as the
   * ODE, and Newton's iteration costs a dense LU of n(n+2) unknowns (48
   * for n = 6) at every CVODE setup and a solve at every iteration; on
   * the cylinder's default branch the fixed-point iteration takes 2.1
   * times fewer instructions at the same multipliers (to 4e-10) */
  out->var_iteration = CYLSTAB_ITER_FIXED_POINT;
  /* the Newton matrix to 1e-8: its error then slows the convergence by
   * ~1e-8 per iteration, far below the quadratic term at the iterates
   * that decide convergence (1e-5 -> 1e-10), so a solve takes the
   * iterations of the exact matrix (on the cylinder's default branch:
   * the same points and iteration counts); 1e-5 changed the step
   * control there */
  out->jac_rtol = 1e-8;
  out->jac_atol = 1e-9;
  /* --from sim: past a transient of 1000 time units, crossings recorded
   * over 300, the orbit closing where a return agrees to 1e-3 of the
   * range */
  out->sim_transient = 1000.0;
  out->sim_window = 300.0;
  out->sim_recur_tol = 1e-3;
}

/* --------------------------------------------------- residual, Jacobian */

static double u_param(const struct cylstab_shooter *s, const double *u,
                      size_t N) {
  return N == s->n * s->m + 2 ? u[s->n * s->m + 1] : s->p_fixed;
}

/* F(u) for the system of size N (m n + 1: fixed p; m n + 2: arclength). */
int cylstab_shoot_residual(struct cylstab_shooter *s, const double *u, size_t N,
                           double *F) {
  size_t n = s->n, m = s->m, mn = n * m;
  double T = u[mn], p = u_param(s, u, N);
  for (size_t i = 0; i < m; i++) {
    double *xe = s->xend + i * n;
    int st = cylstab_shoot_flow(s, u + i * n, T / (double)m, p, xe);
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
 * N; for N = m n + 2 the last row is w .* tangent. exact: the monodromies
 * to integ.rtol (kept for the multipliers of this u); otherwise to
 * jac_rtol (a Newton matrix). */
int cylstab_shoot_jacobian(struct cylstab_shooter *s, const double *u, size_t N,
                           int exact, double *J) {
  size_t n = s->n, m = s->m, mn = n * m;
  double T = u[mn], p = u_param(s, u, N);
  memset(J, 0, N * N * sizeof *J);
  cylstab_ode o = s->ode;
  o.p = p;
  s->phi_valid = 0;
  cylstab_integrator *iv = exact || s->itj == NULL ? s->itv : s->itj;
  for (size_t i = 0; i < m; i++) {
    int st = cylstab_shoot_var_flow(s, iv, i, u + i * n, T / (double)m, p);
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
      return cylstab_shoot_fail(
          s, cylstab_diag_set(&s->fail_diag, CYLSTAB_ERR_RHS, "shooting", 0,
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
  s->phi_valid = iv == s->itv;
  for (size_t c = 0; c < n; c++)
    J[mn + c * N] = s->fref[c];
  if (N == mn + 2)
    for (size_t c = 0; c < N; c++)
      J[(mn + 1) + c * N] = s->weights[c] * s->tangent[c];
  return CYLSTAB_OK;
}

/* Newton's callbacks for the two systems: fixed p (N = m n + 1) and
 * pseudo-arclength (N = m n + 2). A failed flow is recoverable (positive):
 * KINSOL's line search shortens the step. */
static int res_fixed(const double *u, double *F, void *user) {
  struct cylstab_shooter *s = user;
  return cylstab_shoot_residual(s, u, s->m * s->n + 1, F) == CYLSTAB_OK ? 0 : 1;
}
static int jac_fixed(const double *u, double *J, void *user) {
  struct cylstab_shooter *s = user;
  return cylstab_shoot_jacobian(s, u, s->m * s->n + 1, 0, J) == CYLSTAB_OK ? 0
                                                                           : 1;
}
static int res_arc(const double *u, double *F, void *user) {
  struct cylstab_shooter *s = user;
  return cylstab_shoot_residual(s, u, s->m * s->n + 2, F) == CYLSTAB_OK ? 0 : 1;
}
static int jac_arc(const double *u, double *J, void *user) {
  struct cylstab_shooter *s = user;
  return cylstab_shoot_jacobian(s, u, s->m * s->n + 2, 0, J) == CYLSTAB_OK ? 0
                                                                           : 1;
}

/* ------------------------------------------------------------- create */

void cylstab_shooter_free(cylstab_shooter *s) {
  if (s == NULL)
    return;
  cylstab_newton_free(s->newton[0]);
  cylstab_newton_free(s->newton[1]);
  cylstab_integrator_free(s->it);
  cylstab_integrator_free(s->itv);
  cylstab_integrator_free(s->itj);
  free(s->var_bounded);
  free(s->yv);
  free(s->yv_loc);
  free(s->phi);
  free(s->dphidp);
  free(s->xend);
  free(s->phi_u);
  free(s->ubuf);
  free(s->tan_a);
  free(s->tan_cols);
  free(s->tan_piv);
  free(s->mono);
  free(s->mono_tmp);
  free(s->geev_a);
  free(s->geev_work);
  free(s);
}

static int check_opts(const cylstab_ode *ode, const cylstab_periodic_opts *opts,
                      cylstab_diag *diag) {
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
  if (!(opts->jac_rtol > 0.0) || !(opts->jac_atol > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "shooter", 0,
                            "jac_rtol and jac_atol must be > 0");
  return CYLSTAB_OK;
}

/* The workspaces, each allocated once here. */
static int alloc_workspaces(struct cylstab_shooter *s, cylstab_diag *diag) {
  size_t n = s->n, m = s->m, N = m * n + 2;
  s->var_bounded = calloc(s->nv, 1);
  s->yv = calloc(s->nv, sizeof *s->yv);
  s->yv_loc = calloc(s->nv, sizeof *s->yv_loc);
  s->phi = calloc(m * n * n, sizeof *s->phi);
  s->dphidp = calloc(m * n, sizeof *s->dphidp);
  s->xend = calloc(m * n, sizeof *s->xend);
  s->phi_u = calloc(N, sizeof *s->phi_u);
  s->ubuf = calloc(N, sizeof *s->ubuf);
  s->tan_a = calloc(N * N, sizeof *s->tan_a);
  s->tan_cols = calloc(N, sizeof *s->tan_cols);
  s->tan_piv = calloc(N, sizeof *s->tan_piv);
  s->mono = calloc(n * n, sizeof *s->mono);
  s->mono_tmp = calloc(n * n, sizeof *s->mono_tmp);
  s->geev_a = calloc(n * n, sizeof *s->geev_a);
  if (s->var_bounded == NULL || s->yv == NULL || s->yv_loc == NULL ||
      s->phi == NULL || s->dphidp == NULL || s->xend == NULL ||
      s->phi_u == NULL || s->ubuf == NULL || s->tan_a == NULL ||
      s->tan_cols == NULL || s->tan_piv == NULL || s->mono == NULL ||
      s->mono_tmp == NULL || s->geev_a == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "shooter", 0,
                            "out of memory");
  for (size_t i = 0; i < n; i++)
    s->var_bounded[i] = s->ode.bounded == NULL ? 1 : s->ode.bounded[i];
  return CYLSTAB_OK;
}

/* dgeev's workspace for the multipliers, queried once. */
static int alloc_geev(struct cylstab_shooter *s, cylstab_diag *diag) {
  double wq = 0.0, dummy[1];
  lapack_int ln = (lapack_int)s->n;
  lapack_int info =
      LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', ln, s->geev_a, ln, s->f1,
                         s->f2, dummy, 1, dummy, 1, &wq, -1);
  if (info != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "dgeev", (int)info,
                            "workspace query failed (info %d)", (int)info);
  s->geev_lwork = (lapack_int)wq;
  s->geev_work = calloc((size_t)s->geev_lwork + 1, sizeof *s->geev_work);
  if (s->geev_work == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "shooter", 0,
                            "out of memory");
  return CYLSTAB_OK;
}

/* The two Newton solvers (newton.h). */
static int create_newton(struct cylstab_shooter *s, cylstab_diag *diag) {
  cylstab_newton_opts no;
  cylstab_newton_opts_default(&no);
  no.ftol = s->opts.newton_tol;
  no.max_iter = s->opts.newton_max_iter;
  no.step_tol = KIN_STEP_TOL;
  size_t mn = s->m * s->n;
  int st = cylstab_newton_create(mn + 1, &no, res_fixed, jac_fixed, s,
                                 &s->newton[0], diag);
  if (st == CYLSTAB_OK)
    st = cylstab_newton_create(mn + 2, &no, res_arc, jac_arc, s, &s->newton[1],
                               diag);
  return st;
}

/* The variational integrators: itv to integ's tolerances (multipliers,
 * tangents); itj to jac_rtol / jac_atol for the Newton matrices, only
 * when those are looser (otherwise itj stays NULL and itv serves). */
static int create_variational(struct cylstab_shooter *s, cylstab_diag *diag) {
  cylstab_integrate_opts io = s->opts.integ;
  if (io.method == CYLSTAB_METHOD_ADAMS)
    io.iteration = s->opts.var_iteration;
  /* n (n + 2) components: CVODE's steps are mostly vector operations */
  io.vector_ops = CYLSTAB_VECOPS_OWN;
  int st = cylstab_integrator_create(&s->var, &io, 0.0, s->yv, &s->itv, diag);
  if (st != CYLSTAB_OK || !(s->opts.jac_rtol > io.rtol))
    return st;
  io.rtol = s->opts.jac_rtol;
  io.atol = fmax(s->opts.jac_atol, io.atol);
  return cylstab_integrator_create(&s->var, &io, 0.0, s->yv, &s->itj, diag);
}

int cylstab_shooter_create(const cylstab_ode *ode,
                           const cylstab_periodic_opts *opts,
                           cylstab_shooter **out, cylstab_diag *diag) {
  *out = NULL;
  int st = check_opts(ode, opts, diag);
  if (st != CYLSTAB_OK)
    return st;
  struct cylstab_shooter *s = calloc(1, sizeof *s);
  if (s == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "shooter", 0,
                            "out of memory");
  s->ode = *ode;
  s->opts = *opts;
  s->n = ode->n;
  s->m = opts->segments;
  s->nv = s->n * (s->n + 2);
  st = alloc_workspaces(s, diag);
  if (st == CYLSTAB_OK)
    st = alloc_geev(s, diag);
  if (st == CYLSTAB_OK) {
    cylstab_shoot_variational_ode(s);
    /* cylstab's vector loops here too (integrate.h): the shooter makes
     * thousands of short integrations, each step mostly vector
     * operations */
    cylstab_integrate_opts io = opts->integ;
    io.vector_ops = CYLSTAB_VECOPS_OWN;
    st = cylstab_integrator_create(ode, &io, 0.0, s->yv, &s->it, diag);
  }
  if (st == CYLSTAB_OK)
    st = create_variational(s, diag);
  if (st == CYLSTAB_OK)
    st = create_newton(s, diag);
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

/* Newton k from the guess in u (N values); u holds the solution on
 * success. */
static int newton(struct cylstab_shooter *s, int k, double *u, long *iters,
                  double *res, cylstab_diag *diag) {
  s->fail_status = CYLSTAB_OK;
  cylstab_diag_clear(&s->fail_diag);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_newton_solve(s->newton[k], u, &s->fail_diag, res, iters, &d);
  if (st == CYLSTAB_OK)
    return CYLSTAB_OK;
  return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, d.where, d.raw_flag, "%s",
                          d.message);
}

int cylstab_shooter_solve_arclength(cylstab_shooter *s, const double *u_pred,
                                    const double *tangent,
                                    const double *weights, double *u,
                                    long *iters, double *res,
                                    cylstab_diag *diag) {
  return cylstab_shooter_solve_arclength_from(s, u_pred, tangent, weights,
                                              u_pred, u, iters, res, diag);
}

int cylstab_shooter_solve_arclength_from(
    cylstab_shooter *s, const double *u_pred, const double *tangent,
    const double *weights, const double *u_guess, double *u, long *iters,
    double *res, cylstab_diag *diag) {
  size_t N = cylstab_shooter_size(s);
  s->u_pred = u_pred;
  s->tangent = tangent;
  s->weights = weights;
  memcpy(s->ubuf, u_guess, N * sizeof *u);
  int st = newton(s, 1, s->ubuf, iters, res, diag);
  if (st == CYLSTAB_OK)
    memcpy(u, s->ubuf, N * sizeof *u);
  return st;
}

int cylstab_shooter_tangent(cylstab_shooter *s, const double *u,
                            const double *t_prev, const double *weights,
                            double *tangent, cylstab_diag *diag) {
  size_t N = cylstab_shooter_size(s);
  s->tangent = t_prev;
  s->weights = weights;
  cylstab_diag_clear(&s->fail_diag);
  int st = cylstab_shoot_jacobian(s, u, N, 1, s->tan_a);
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
  double *u = s->ubuf;
  memcpy(u, o->x, mn * sizeof *u);
  u[mn] = o->period;
  long iters = 0;
  double res = 0.0;
  st = newton(s, 0, u, &iters, &res, diag);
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
