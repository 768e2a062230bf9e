/* Private to the periodic-orbit module (shooting.c, variational.c,
 * floquet.c, orbit_profile.c, orbit_guess.c): the shooter and the pieces
 * its files share. */
#ifndef CYLSTAB_PERIODIC_IMPL_H
#define CYLSTAB_PERIODIC_IMPL_H

#include "cylstab/core/newton.h"
#include "cylstab/core/periodic.h"

#include <lapacke.h>
#include <sundials/sundials_types.h>

#define CYLSTAB_PI 3.14159265358979323846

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
 * then checked like after any other stop). */
#define KIN_STEP_TOL 1e-14

struct cylstab_shooter {
  cylstab_ode ode; /* the base system */
  cylstab_ode var; /* the variational system, user = this shooter */
  cylstab_periodic_opts opts;
  size_t n, m, nv;
  unsigned char *var_bounded;
  /* state; variational to integ's tolerances; variational to jac_rtol
   * (NULL when not looser) */
  cylstab_integrator *it, *itv, *itj;
  /* Newton: [0] fixed p (N = m n + 1), [1] pseudo-arclength (m n + 2) */
  cylstab_newton *newton[2];
  /* state of the current solve */
  double p_fixed;
  double xref[CYLSTAB_ORBIT_MAX_N], fref[CYLSTAB_ORBIT_MAX_N];
  const double *u_pred, *tangent, *weights;
  int fail_status; /* why the last callback failed (CYLSTAB_*) */
  cylstab_diag fail_diag;
  /* workspaces */
  double *yv;     /* nv */
  double *phi;    /* m blocks of n*n */
  double *dphidp; /* m blocks of n */
  double *xend;   /* m blocks of n */
  double *phi_u;  /* (x, T, p) the monodromies in phi belong to */
  int phi_valid;  /* phi holds integ.rtol monodromies of phi_u */
  /* The profile of the orbit phi_u (cylstab_periodic_profile) gathered
   * along the same integrations as the monodromies in phi (the state is
   * the first n components of the variational system): extrema, the
   * integral of the state over the period; valid with phi_valid. */
  double prof_min[CYLSTAB_ORBIT_MAX_N], prof_max[CYLSTAB_ORBIT_MAX_N];
  double prof_sum[CYLSTAB_ORBIT_MAX_N];
  double *yv_loc;        /* nv: dense output of the variational integrator */
  double *ubuf;          /* N: the Newton iterate */
  double *tan_a;         /* N*N */
  double **tan_cols;     /* N column pointers into tan_a (LU workspace) */
  sunindextype *tan_piv; /* N pivots */
  double *mono, *mono_tmp, *geev_a, *geev_work;
  lapack_int geev_lwork;
  double jx[CYLSTAB_ORBIT_MAX_N * CYLSTAB_ORBIT_MAX_N];
  double f1[CYLSTAB_ORBIT_MAX_N], f2[CYLSTAB_ORBIT_MAX_N];
};

/* variational.c: the variational system (state, monodromy, d phi/dp) as a
 * cylstab_ode whose user data is the shooter; the flows of one segment. */
void cylstab_shoot_variational_ode(struct cylstab_shooter *s);
/* Record st as the reason of the last failure; returns st. */
int cylstab_shoot_fail(struct cylstab_shooter *s, int st);
/* x1 = phi(x0, dt) at p. */
int cylstab_shoot_flow(struct cylstab_shooter *s, const double *x0, double dt,
                       double p, double *x1);
/* Variational flow of segment i from x0 over dt at p with the integrator
 * iv (s->itv or s->itj): Phi_i, d phi/dp and the end state into the
 * shooter's workspaces. */
int cylstab_shoot_var_flow(struct cylstab_shooter *s, cylstab_integrator *iv,
                           size_t i, const double *x0, double dt, double p);

/* shooting.c: the residual and the dense Jacobian of the system of size N
 * (m n + 1: fixed p; m n + 2: arclength); exact: monodromies to
 * integ.rtol (and kept in phi for the multipliers), else to jac_rtol. */
int cylstab_shoot_residual(struct cylstab_shooter *s, const double *u, size_t N,
                           double *F);
int cylstab_shoot_jacobian(struct cylstab_shooter *s, const double *u, size_t N,
                           int exact, double *J);

/* orbit_profile.c: a zero of component k of f (use_f) or of y_k - level
 * along the last internal step [ta, tb] of the integrator it at p (the state
 * integrator s->it, or a variational one: the state is the first n
 * components of its vector), by the Illinois method on the dense output;
 * its whole vector there into y (the integrator's length). */
int cylstab_shoot_locate_on_step(struct cylstab_shooter *s,
                                 cylstab_integrator *it, double p, size_t k,
                                 int use_f, double level, double ta, double ga,
                                 double tb, double gb, double *tz, double *y,
                                 cylstab_diag *diag);
/* One internal step [ta, tb] of the integrator it (the state integrator,
 * or a variational one) added to a profile: y its vector at tb, xa the
 * state at ta and fa its derivative there; fb gets the derivative at tb.
 * The state at tb and at the extrema inside the step (zeros of a
 * component of f, located on the dense output into ybuf, the
 * integrator's length) update xmin / xmax; the integral over the step by
 * Simpson's rule (the midpoint from the dense output) is added to sum. */
int cylstab_profile_step(struct cylstab_shooter *s, cylstab_integrator *it,
                         double p, double ta, const double *xa,
                         const double *fa, double tb, const double *y,
                         double *fb, double *ybuf, double *xmin, double *xmax,
                         double *sum, cylstab_diag *diag);

#endif
