/* cylstab/core/periodic.h — periodic orbits of a cylstab_ode by multiple
 * shooting, their monodromy matrix and Floquet multipliers.
 *
 * Unknowns: the states x_0 .. x_{M-1} at the starts of M segments of equal
 * time length T/M, and the period T. Equations (M n + 1):
 *
 *   x_{i+1} - phi(x_i, T/M) = 0      i = 0 .. M-1 (x_M = x_0)
 *   <f(x_ref), x_0 - x_ref> = 0      phase condition (Poincare-section
 *                                     type: x_0 lies on the hyperplane
 *                                     through x_ref orthogonal to the flow)
 *
 * phi is integrated with CVODE (include/cylstab/integrate.h). The shooting
 * Jacobian is assembled from the segment monodromies Phi_i = d phi/d x_i,
 * integrated as the variational system (n + n*n + n components: the state,
 * Phi, and d phi/dp for continuation) with the analytic Jacobian of the ODE
 * (or central differences when ode->jac is NULL), and handed to KINSOL
 * (Newton with a line search) as a dense Jacobian. The variational system
 * is no stiffer than the ODE: with Adams its steps are solved by
 * fixed-point iteration (var_iteration), without the dense LU of an
 * n(n+2) system. The Newton matrix needs only a few digits (an error
 * delta in it multiplies the error of each iterate by ~delta; the
 * residual alone decides the solution), so its monodromies are integrated
 * to jac_rtol; those of the multipliers and of a branch's tangent, to
 * integ.rtol. KINSOL's messages go
 * into the caller's cylstab_diag; a point KINSOL calls converged is
 * accepted only if the max-norm of the residual, recomputed here, is at
 * most newton_tol.
 *
 * The ODE must be autonomous and its right-hand side C^1 along the orbit
 * (the `printed` aerodynamic table has jumps: shooting with it is
 * ill-posed; the default `piecewise` table is C^1).
 *
 * The monodromy matrix is Phi_{M-1} ... Phi_0; its eigenvalues (LAPACK
 * dgeev, preallocated workspace) are the Floquet multipliers. The one
 * closest to 1 is the trivial multiplier (the flow direction); its distance
 * from 1 is the quality figure of every orbit. */
#ifndef CYLSTAB_CORE_PERIODIC_H
#define CYLSTAB_CORE_PERIODIC_H

#include "cylstab/core/errors.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/integrate.h"
#include "cylstab/core/ode.h"

#include <stddef.h>

#define CYLSTAB_ORBIT_MAX_N 16
#define CYLSTAB_ORBIT_MAX_M 64

typedef struct cylstab_periodic_opts {
  size_t segments;              /* M, 1 .. CYLSTAB_ORBIT_MAX_M */
  double newton_tol;            /* max-norm of the residual accepted */
  long newton_max_iter;         /* Newton iterations per solve */
  double floquet_tol;           /* |mu| > 1 + floquet_tol counts as unstable */
  cylstab_integrate_opts integ; /* segment integrations (shoot_rtol...) */
  /* How CVODE solves each step of the variational integrations when
   * integ.method is Adams (with BDF: always Newton). */
  cylstab_ode_iteration var_iteration;
  /* Tolerances of the variational integrations that build the Newton
   * matrix of a solve (the monodromies of the multipliers and of the
   * tangent of a branch are integrated to integ.rtol / integ.atol); used
   * only when looser than those. */
  double jac_rtol, jac_atol;
  /* --from sim */
  double sim_transient; /* integrated before crossings are recorded */
  double sim_window;    /* crossings are looked for over this time */
  double sim_recur_tol; /* relative return distance that closes an orbit */
} cylstab_periodic_opts;

/* The documented defaults (reasons in shooting.c): 4 segments, Newton to
 * 1e-10 in at most 20 iterations, floquet_tol 1e-6, segments integrated
 * to rtol 1e-12 / atol 1e-13, the variational systems by fixed-point
 * iteration and those of the Newton matrices to rtol 1e-8 / atol 1e-9,
 * --from sim: 1000 of transient, 300 of window, recurrence to 1e-3. */
void cylstab_periodic_opts_default(cylstab_periodic_opts *out);

/* One periodic orbit: plain data, may be copied. */
typedef struct cylstab_orbit {
  size_t n, m;   /* dimension, segments */
  double p;      /* parameter */
  double period; /* T, in the time unit of the ODE */
  double x[CYLSTAB_ORBIT_MAX_M * CYLSTAB_ORBIT_MAX_N]; /* x_i at x[i*n] */
  /* Filled by cylstab_periodic_solve on success: */
  double residual;   /* max-norm of the shooting residual */
  long newton_iters; /* KINSOL's nonlinear iterations */
  double mult_re[CYLSTAB_ORBIT_MAX_N], mult_im[CYLSTAB_ORBIT_MAX_N];
  /* multipliers sorted by decreasing modulus */
  size_t trivial;       /* index of the trivial multiplier */
  double trivial_error; /* |mu_trivial - 1| */
  size_t n_unstable;    /* nontrivial |mu| > 1 + floquet_tol */
  int stable;           /* n_unstable == 0 */
  /* Profile over one period (extrema located on the dense output): */
  double xmin[CYLSTAB_ORBIT_MAX_N], xmax[CYLSTAB_ORBIT_MAX_N];
  double xmean[CYLSTAB_ORBIT_MAX_N];
} cylstab_orbit;

typedef struct cylstab_shooter cylstab_shooter;

/* Create the solver for ode (copied; ode->user must outlive it): two CVODE
 * integrators (state, variational system), two KINSOL memories (fixed p,
 * pseudo-arclength), dense matrices and the LAPACK workspaces, all
 * allocated here once. ode->n <= CYLSTAB_ORBIT_MAX_N. Free with
 * cylstab_shooter_free (accepts NULL). */
int cylstab_shooter_create(const cylstab_ode *ode,
                           const cylstab_periodic_opts *opts,
                           cylstab_shooter **out, cylstab_diag *diag);
void cylstab_shooter_free(cylstab_shooter *s);
const cylstab_periodic_opts *cylstab_shooter_opts(const cylstab_shooter *s);

/* Newton at fixed p = orbit->p from the guess in orbit (x, period, m must
 * equal opts->segments), phase reference x_ref = the guess x_0. On success
 * orbit holds the solution, its residual, multipliers and profile. On
 * failure (CYLSTAB_ERR_NOCONV, _SOLVER, _RHS) orbit keeps the guess and
 * diag says why (KINSOL's flag and message, or the residual that was too
 * large). */
int cylstab_periodic_solve(cylstab_shooter *s, cylstab_orbit *orbit,
                           cylstab_diag *diag);

/* Monodromy at orbit (n*n column major into mono, may be NULL), Floquet
 * multipliers, trivial multiplier and stability into orbit. */
int cylstab_periodic_floquet(cylstab_shooter *s, cylstab_orbit *orbit,
                             double *mono, cylstab_diag *diag);

/* Extrema and mean of each component over one period: extrema located on
 * the dense output where a component of f changes sign, the mean by
 * Simpson's rule on each step. Right after the multipliers of the same
 * orbit (cylstab_periodic_floquet, or the tangent of a branch), these
 * come from the integrations of its monodromies, which carry the state
 * along the M segments from the orbit's x_i (to integ.rtol, with the
 * variational components in the error test): no integration of its own;
 * otherwise one integration over the period from x_0. The two differ by
 * the shooting residual carried along the period (measured <= 2e-10
 * relative on the default branch, 4e-10 in the mean of x' of van der
 * Pol). */
int cylstab_periodic_profile(cylstab_shooter *s, cylstab_orbit *orbit,
                             cylstab_diag *diag);

/* Sample the orbit: y(t) for t in [0, period] from x_0 (dense output). */
int cylstab_periodic_sample(cylstab_shooter *s, const cylstab_orbit *orbit,
                            double t, double *y, cylstab_diag *diag);

/* Start from a simulation at parameter p from y0: integrate
 * opts->sim_transient, then over opts->sim_window record upward crossings
 * of the section x_k = mid-range of the component k with the largest
 * range (crossing times interpolated on the dense output), and take as the
 * period the time back to the latest earlier crossing whose state agrees
 * with the last one to sim_recur_tol (relative to the range). Fills the
 * guess (segments sampled along one period). No periodic recurrence in the
 * window: CYLSTAB_ERR_NOCONV; divergence: CYLSTAB_DIVERGED. */
int cylstab_periodic_guess_sim(cylstab_shooter *s, double p, const double *y0,
                               cylstab_orbit *guess, cylstab_diag *diag);

/* Start from a point x0 on (or very near) a settled periodic motion at p
 * and its period, known approximately (for instance from the times of
 * successive maxima of a settled simulation): the segment starts are
 * sampled along [0, period] from x0; cylstab_periodic_solve corrects both.
 * No simulation window, so this costs one period of integration where
 * cylstab_periodic_guess_sim costs two windows. CYLSTAB_ERR_INPUT for a
 * period <= 0 or a non-finite x0. */
int cylstab_periodic_guess_point(cylstab_shooter *s, double p, const double *x0,
                                 double period, cylstab_orbit *guess,
                                 cylstab_diag *diag);

/* Start from a Hopf point: at p the guess is
 *   x(phi) = x_H + 2 r Re(q e^{i phi}),  T = 2 pi / omega,
 * with r = sqrt(-dre_dp (p - p_H) / (omega l1)) (Kuznetsov's normal form
 * z' = (alpha + i omega) z + omega l1 z|z|^2, l1 as in hopf.h, |q| = 1).
 * If p is on the side where no small cycle exists (the radicand is
 * negative), CYLSTAB_ERR_INPUT. */
int cylstab_periodic_guess_hopf(const cylstab_hopf_point *h, double p, size_t m,
                                cylstab_orbit *guess, cylstab_diag *diag);

/* --- the extended system, for continuation (continuation.c) ---------
 * u = (x_0 .. x_{M-1}, T, p), N = M n + 2. The equations are the M n + 1
 * shooting equations at the p in u, with the phase reference x_ref, and
 *   sum_k w_k t_k (u_k - u_pred_k) = 0.
 * On success u holds the solution; *iters KINSOL's iterations and
 * *residual the max-norm of the full residual (<= newton_tol). */
size_t cylstab_shooter_size(const cylstab_shooter *s); /* N */
int cylstab_shooter_set_phase(cylstab_shooter *s, const double *x_ref, double p,
                              cylstab_diag *diag);
int cylstab_shooter_solve_arclength(cylstab_shooter *s, const double *u_pred,
                                    const double *tangent,
                                    const double *weights, double *u,
                                    long *iters, double *residual,
                                    cylstab_diag *diag);
/* The same from the initial guess u_guess instead of u_pred (a point
 * already near the solution, e.g. interpolated between two solutions on
 * the branch: fewer Newton iterations). */
int cylstab_shooter_solve_arclength_from(
    cylstab_shooter *s, const double *u_pred, const double *tangent,
    const double *weights, const double *u_guess, double *u, long *iters,
    double *residual, cylstab_diag *diag);
/* Tangent at a solution u: the null vector of the (N-1) x N Jacobian,
 * normalized in the weighted norm and oriented along t_prev (which must
 * not be orthogonal to it). */
int cylstab_shooter_tangent(cylstab_shooter *s, const double *u,
                            const double *t_prev, const double *weights,
                            double *tangent, cylstab_diag *diag);
/* u <-> orbit */
void cylstab_orbit_to_u(const cylstab_orbit *o, double *u);
void cylstab_orbit_from_u(const double *u, size_t n, size_t m,
                          cylstab_orbit *o);

#endif
