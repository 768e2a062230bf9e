/* Segment flows of the cycle curves, with CVODE (integrate.h):
 *
 *  - the state alone (n);
 *  - the variational system (state, Phi, d phi/dp: n + n^2 + n), like the
 *    shooter's of periodic.h, for the shooting Jacobian and the monodromy;
 *  - the state with kt tangent vectors (n + kt n): U' = f_x U, the
 *    linearization applied to the few vectors a bordered test function
 *    needs, so that its directional derivative costs a flow of kt vectors
 *    instead of a monodromy.
 *
 * The shooter of periodic.h is not reused for these: its public interface
 * gives the monodromy of an orbit (cylstab_periodic_floquet) but neither
 * the segment matrices Phi_i and d phi_i/dp that the Jacobian of the
 * extended system needs nor the flow of chosen tangent vectors. d phi/dq
 * is the caller's (central differences of state flows at q +- h: q is set
 * through the problem's callback, which must not be called inside a
 * right-hand side). */
#include "curve_impl.h"
#include "vecloop_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Relative step of the central difference in p for f_p inside the
 * variational right-hand side: cbrt(machine epsilon), as periodic.c. */
#define FLOW_FD_STEP_P 6.0e-6

struct curve_flow {
  cylstab_ode ode, var, tan;
  size_t n, kt, nv, nt;
  cylstab_integrator *it, *itv, *itt;
  unsigned char *bounded_v, *bounded_t;
  double *y; /* max(nv, nt) */
  double *jx, *f1, *f2;
  size_t count_var, count_tan, count_state;
};

/* y = (x, Phi (n x n), z_p): x' = f, Phi' = J Phi, z_p' = J z_p + f_p,
 * each component of J z summed over j in increasing order, column by
 * column of J, as the shooter's (variational.c). A non-finite component is
 * caught by the integrator, which checks every one (integrate.c). */
static int var_rhs(double t, const double *y, double p, double *f, void *user) {
  curve_flow *fl = user;
  return cylstab_var_rhs_eval(fl->ode, fl->n, t, y, p, f, fl->jx, fl->f1,
                              fl->f2, FLOW_FD_STEP_P);
}

/* y = (x, U (n x kt)): x' = f, U' = J U, summed as var_rhs. */
static int tan_rhs(double t, const double *y, double p, double *f, void *user) {
  curve_flow *fl = user;
  size_t n = fl->n;
  cylstab_ode o = fl->ode;
  o.p = p;
  if (o.rhs(t, y, p, f, o.user) != 0)
    return 1;
  if (cylstab_ode_jacobian(&o, t, y, fl->jx) != CYLSTAB_OK)
    return 1;
  for (size_t c = 0; c < fl->kt; c++) {
    const double *z = y + n + c * n;
    double *dz = f + n + c * n;
    memset(dz, 0, n * sizeof *dz);
    for (size_t j = 0; j < n; j++)
      cylstab_axpy_column(n, fl->jx + j * n, z[j], dz);
  }
  return 0;
}

/* Block-diagonal Jacobian of either extended system (the second
 * derivatives coupling the tangents to the state left out): enough for
 * CVODE's Newton iteration, as in the shooter. */
static int block_jac(curve_flow *fl, size_t N, double t, const double *y,
                     double p, double *jac) {
  size_t n = fl->n;
  cylstab_ode o = fl->ode;
  o.p = p;
  if (cylstab_ode_jacobian(&o, t, y, fl->jx) != CYLSTAB_OK)
    return 1;
  memset(jac, 0, N * N * sizeof *jac);
  for (size_t b = 0; b < N / n; b++)
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++)
        jac[(b * n + i) + (b * n + j) * N] = fl->jx[i + j * n];
  return 0;
}

static int var_jac(double t, const double *y, double p, double *jac,
                   void *user) {
  curve_flow *fl = user;
  return block_jac(fl, fl->nv, t, y, p, jac);
}

static int tan_jac(double t, const double *y, double p, double *jac,
                   void *user) {
  curve_flow *fl = user;
  return block_jac(fl, fl->nt, t, y, p, jac);
}

void curve_flow_free(curve_flow *fl) {
  if (fl == NULL)
    return;
  cylstab_integrator_free(fl->it);
  cylstab_integrator_free(fl->itv);
  cylstab_integrator_free(fl->itt);
  free(fl->bounded_v);
  free(fl->bounded_t);
  free(fl->y);
  free(fl->jx);
  free(fl->f1);
  free(fl->f2);
  free(fl);
}

int curve_flow_create(const cylstab_ode *ode,
                      const cylstab_periodic_opts *shoot, size_t kt,
                      curve_flow **out, cylstab_diag *diag) {
  *out = NULL;
  curve_flow *fl = calloc(1, sizeof *fl);
  if (fl == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "curve", 0,
                            "out of memory");
  size_t n = ode->n;
  fl->ode = *ode;
  fl->n = n;
  fl->kt = kt;
  fl->nv = n * (n + 2);
  fl->nt = n * (kt + 1);
  size_t ny = fl->nv > fl->nt ? fl->nv : fl->nt;
  fl->bounded_v = calloc(fl->nv, 1);
  fl->bounded_t = calloc(fl->nt, 1);
  fl->y = calloc(ny, sizeof *fl->y);
  fl->jx = calloc(n * n, sizeof *fl->jx);
  fl->f1 = calloc(n, sizeof *fl->f1);
  fl->f2 = calloc(n, sizeof *fl->f2);
  if (fl->bounded_v == NULL || fl->bounded_t == NULL || fl->y == NULL ||
      fl->jx == NULL || fl->f1 == NULL || fl->f2 == NULL) {
    curve_flow_free(fl);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "curve", 0,
                            "out of memory");
  }
  /* the divergence bound applies to the state only */
  for (size_t i = 0; i < n; i++)
    fl->bounded_v[i] = fl->bounded_t[i] =
        ode->bounded == NULL ? 1 : ode->bounded[i];
  memset(&fl->var, 0, sizeof fl->var);
  fl->var.n = fl->nv;
  fl->var.rhs = var_rhs;
  fl->var.jac = var_jac;
  fl->var.p = ode->p;
  fl->var.user = fl;
  fl->var.bounded = fl->bounded_v;
  fl->tan = fl->var;
  fl->tan.n = fl->nt;
  fl->tan.rhs = tan_rhs;
  fl->tan.jac = tan_jac;
  fl->tan.bounded = fl->bounded_t;
  /* shooting assumes a C^1 right-hand side: no switching functions */
  cylstab_ode st = *ode;
  st.n_switch = 0;
  st.switches = NULL;
  /* the shooter's integrators (shooting.c): its tolerances, cylstab's
   * vector loops (integrate.h: thousands of short integrations, each step
   * mostly vector operations), and for the extended systems, as non-stiff
   * as the ODE, its var_iteration (fixed-point with Adams: no dense LU of
   * n (n + 2) or n (kt + 1) unknowns at every CVODE setup) */
  cylstab_integrate_opts io = shoot->integ;
  io.vector_ops = CYLSTAB_VECOPS_OWN;
  int s = cylstab_integrator_create(&st, &io, 0.0, fl->y, &fl->it, diag);
  if (io.method == CYLSTAB_METHOD_ADAMS)
    io.iteration = shoot->var_iteration;
  if (s == CYLSTAB_OK)
    s = cylstab_integrator_create(&fl->var, &io, 0.0, fl->y, &fl->itv, diag);
  if (s == CYLSTAB_OK)
    s = cylstab_integrator_create(&fl->tan, &io, 0.0, fl->y, &fl->itt, diag);
  if (s != CYLSTAB_OK) {
    curve_flow_free(fl);
    return s;
  }
  *out = fl;
  return CYLSTAB_OK;
}

/* Integrate it from y over dt at p into y; DIVERGED becomes a failure. */
static int run(cylstab_integrator *it, double *y, double dt, double p,
               cylstab_diag *diag) {
  if (!(dt > 0.0) || !isfinite(dt))
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "curve shooting", 0,
                            "non-positive segment time %.6g in the iteration",
                            dt);
  int st = cylstab_integrator_reset(it, 0.0, y, p, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_integrator_advance(it, dt, y, diag);
  if (st == CYLSTAB_DIVERGED)
    st = cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "curve shooting", 0,
                          "a segment left the divergence bound at t = %.6g",
                          cylstab_integrator_time(it));
  return st;
}

int curve_flow_state(curve_flow *fl, const double *x0, double dt, double p,
                     double *x1, cylstab_diag *diag) {
  memcpy(fl->y, x0, fl->n * sizeof *x0);
  fl->count_state++;
  int st = run(fl->it, fl->y, dt, p, diag);
  if (st == CYLSTAB_OK)
    memcpy(x1, fl->y, fl->n * sizeof *x1);
  return st;
}

int curve_flow_var(curve_flow *fl, const double *x0, double dt, double p,
                   double *x1, double *Phi, double *zp, cylstab_diag *diag) {
  size_t n = fl->n;
  memset(fl->y, 0, fl->nv * sizeof *fl->y);
  memcpy(fl->y, x0, n * sizeof *x0);
  for (size_t j = 0; j < n; j++)
    fl->y[n + j * n + j] = 1.0;
  fl->count_var++;
  int st = run(fl->itv, fl->y, dt, p, diag);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(x1, fl->y, n * sizeof *x1);
  memcpy(Phi, fl->y + n, n * n * sizeof *Phi);
  memcpy(zp, fl->y + n + n * n, n * sizeof *zp);
  return CYLSTAB_OK;
}

int curve_flow_tan(curve_flow *fl, const double *x0, const double *U, double dt,
                   double p, double *x1, double *U1, cylstab_diag *diag) {
  size_t n = fl->n;
  memcpy(fl->y, x0, n * sizeof *x0);
  memcpy(fl->y + n, U, n * fl->kt * sizeof *U);
  fl->count_tan++;
  int st = run(fl->itt, fl->y, dt, p, diag);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(x1, fl->y, n * sizeof *x1);
  memcpy(U1, fl->y + n, n * fl->kt * sizeof *U1);
  return CYLSTAB_OK;
}

void curve_flow_counts(const curve_flow *fl, size_t *var, size_t *tan,
                       size_t *state) {
  *var = fl->count_var;
  *tan = fl->count_tan;
  *state = fl->count_state;
}
