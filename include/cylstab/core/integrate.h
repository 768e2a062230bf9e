/* cylstab/core/integrate.h — the reference time integrator: CVODE (Adams or
 * BDF) with the ODE's analytic Jacobian handed to SUNDIALS' dense linear
 * solver, dense output at requested times, and two kinds of events:
 *
 *  - switching functions of the ODE (jumps of the printed aerodynamic table):
 *    each crossing is located with CVODE's root finding and the integrator
 *    restarts there (CVodeReInit), so that the steps after a crossing start
 *    on the new piece with fresh history. CVODE looks for roots in accepted
 *    steps only, so the one step that contains a crossing is still taken
 *    across the jump (its error test shrinks it until it passes). That
 *    works to rtol 1e-11 (printed table, nu = 0.5..3.5, tau 3000) but at
 *    rtol 1e-12 the Newton iteration of that step can diverge (nu = 2.28,
 *    tau 1687.7: CYLSTAB_ERR_RHS with a non-finite state); never stepping
 *    across a jump needs discontinuity locking (the right-hand side held
 *    on one piece per step), which cylstab_ode does not express yet;
 *  - divergence: a bounded component leaving |y_i| <= bound, or the state
 *    leaving the ODE's domain (ode.h), stops the integration with the
 *    named result CYLSTAB_DIVERGED.
 *
 * One integrator owns its own SUNContext: create one per thread. */
#ifndef CYLSTAB_CORE_INTEGRATE_H
#define CYLSTAB_CORE_INTEGRATE_H

#include "cylstab/core/errors.h"
#include "cylstab/core/ode.h"

/* The linear multistep family of CVODE. */
typedef enum cylstab_ode_method {
  CYLSTAB_METHOD_ADAMS = 0, /* Adams-Moulton: non-stiff problems */
  CYLSTAB_METHOD_BDF = 1    /* backward differentiation: stiff problems */
} cylstab_ode_method;

/* How CVODE solves the implicit equation of each step. */
typedef enum cylstab_ode_iteration {
  /* Newton with the dense linear solver and the ODE's Jacobian (or
   * CVODE's difference quotients): any problem, stiff ones included */
  CYLSTAB_ITER_NEWTON = 0,
  /* fixed-point (functional) iteration, no Jacobian and no linear
   * algebra: non-stiff problems with Adams, where it converges at the
   * steps accuracy asks for; on a stiff problem it forces tiny steps */
  CYLSTAB_ITER_FIXED_POINT = 1
} cylstab_ode_iteration;

/* The vector operations CVODE's steps are made of. */
typedef enum cylstab_vector_ops {
  /* SUNDIALS' serial N_Vector as it is */
  CYLSTAB_VECOPS_SUNDIALS = 0,
  /* cylstab's loops for the linear sum, scaling, constant fill, absolute
   * value, inverse, constant shift and weighted RMS norm (two components
   * at a time, in the vector extension of GCC and Clang): the same
   * results but for the norm's last bit (four partial sums, not one chain
   * of additions), to which CVODE's step and order choices may react
   * (another step sequence, the same accuracy); on the 48 components of
   * a 6-state variational system about a third less wall time per step.
   * Why
   * cylstab has loops of its own: the SUNDIALS packages it is built
   * against are compiled without optimization, and SUNDIALS' fused
   * operations do not make up for it (the measurements are beside the
   * loops, in the sources' nvector_ops.c) */
  CYLSTAB_VECOPS_OWN = 1
} cylstab_vector_ops;

typedef struct cylstab_integrate_opts {
  double rtol, atol;
  long max_steps; /* per call of _advance */
  cylstab_ode_method method;
  double bound; /* divergence bound; <= 0 disables the check */
  double h_max; /* largest step, 0 = no limit */
  cylstab_ode_iteration iteration;
  cylstab_vector_ops vector_ops;
} cylstab_integrate_opts;

/* rtol 1e-8, atol 1e-10, max_steps 1e5, Adams, no divergence bound, no
 * step limit, Newton iteration, SUNDIALS' vector operations (the reasons
 * beside each in integrate.c). */
void cylstab_integrate_opts_default(cylstab_integrate_opts *out);

typedef struct cylstab_integrate_stats {
  long steps; /* internal steps since the last reset */
  long rhs_evals;
  long jac_evals;
  long restarts; /* switching-function crossings (restarts) */
} cylstab_integrate_stats;

typedef struct cylstab_integrator cylstab_integrator;

/* Create an integrator for ode (copied; ode->user must outlive it), at
 * (t0, y0). On failure *out is NULL and diag says which SUNDIALS call
 * failed. Free with cylstab_integrator_free. */
int cylstab_integrator_create(const cylstab_ode *ode,
                              const cylstab_integrate_opts *opts, double t0,
                              const double *y0, cylstab_integrator **out,
                              cylstab_diag *diag);

/* Restart from (t0, y0), optionally with a new parameter value p (pass NAN
 * to keep it). Reuses all memory. */
int cylstab_integrator_reset(cylstab_integrator *it, double t0,
                             const double *y0, double p, cylstab_diag *diag);

/* Integrate to t_out (>= the current output time) and write y(t_out).
 * Returns CYLSTAB_OK; CYLSTAB_DIVERGED (a named result, not an error: y_out
 * then holds the state where the bound was crossed, at
 * cylstab_integrator_time); or a negative status (solver or right-hand-side
 * failure, too many steps) with the place and CVODE's flag in diag. */
int cylstab_integrator_advance(cylstab_integrator *it, double t_out,
                               double *y_out, cylstab_diag *diag);

/* One internal step (not past t_limit): *t and y get the state at the end
 * of the step. Same returns as _advance. For callers that watch every step
 * (event detection, maxima of a signal). */
int cylstab_integrator_step(cylstab_integrator *it, double t_limit, double *t,
                            double *y, cylstab_diag *diag);

/* Time of the last returned state. */
double cylstab_integrator_time(const cylstab_integrator *it);

/* Dense output: state at t within the last internal step, t not past the
 * last returned state (a step that hit a switch crossing ends there; its
 * interpolant stays usable until the next step restarts CVODE). */
int cylstab_integrator_interpolate(cylstab_integrator *it, double t, double *y,
                                   cylstab_diag *diag);

void cylstab_integrator_stats(const cylstab_integrator *it,
                              cylstab_integrate_stats *out);

/* Accepts NULL. */
void cylstab_integrator_free(cylstab_integrator *it);

/* Convenience: integrate ode from (t0, y0) to t1 and return y(t1) in y1. */
int cylstab_integrate(const cylstab_ode *ode,
                      const cylstab_integrate_opts *opts, double t0,
                      const double *y0, double t1, double *y1,
                      cylstab_diag *diag);

/* ---- output on a time grid ---- */

/* The k-th point a + k step of a decimal grid, rounded to 15 significant
 * digits: the decimal the caller meant (0.1 + 2 * 0.1 is
 * 0.30000000000000004 in binary; the grid point meant is 0.3), at most
 * 5e-15 relative from the sum, so that printed grid values read as
 * written. */
double cylstab_grid_point(double a, double step, size_t k);

/* The number of grid points a + k step <= b, the end included when it lies
 * within 1e-9 steps of a grid point (decimal steps are not exact); 0 if
 * the grid is invalid (a, b, step not finite, b < a, step <= 0) or holds
 * more than 1e8 points. */
size_t cylstab_grid_count(double a, double b, double step);

/* Called at each output time with the state there; a return other than
 * CYLSTAB_OK stops cylstab_integrate_grid, which returns that value (a
 * sink that cannot write returns CYLSTAB_ERR_IO). */
typedef int (*cylstab_sample_fn)(double t, const double *y, void *user);

/* Integrate ode from (t0, y0) and hand the state to sample at the grid
 * times t0 + k dt (cylstab_grid_point) up to t1, and at t1 when it lies off
 * the grid. Returns CYLSTAB_OK; CYLSTAB_DIVERGED (a named result: the last
 * sample is the state where the bound was crossed, at that time); a
 * negative status (bad input: t1 <= t0, dt <= 0, more than 1e8 samples; or
 * a solver failure, with diag: the samples handed on before it stand); or
 * what sample returned. *t_last and y_last (each may be NULL) get the last
 * sample. */
int cylstab_integrate_grid(const cylstab_ode *ode,
                           const cylstab_integrate_opts *opts, double t0,
                           const double *y0, double t1, double dt,
                           cylstab_sample_fn sample, void *user, double *t_last,
                           double *y_last, cylstab_diag *diag);

#endif
