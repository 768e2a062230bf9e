/* cylstab/core/abm.h — a fast integrator for the map's sweeps: the fixed-step
 * Adams-Bashforth-Moulton predictor-corrector (PECE) over any cylstab_ode.
 *
 * Order k: the Adams-Bashforth k-step predictor and the Adams-Moulton
 * corrector of order k + 1 on the same history, two right-hand sides per
 * step (RK4 needs four): y_{n+1} is a sample at every step like with rk4.h.
 * The first k - 1 steps after a start (the history) are taken with RK4 in
 * 8 substeps each (ABM_START_SUBSTEPS in abm.c), so that the history's
 * error is far below the method's. tests/test_abm.c shows the order and
 * the agreement with CVODE on the cylinder model.
 *
 * In the map (map_order = 5): on system (10) at a step of 0.1 ABM of order
 * 5 is as accurate as RK4 at the same step (tests/test_abm.c; the map
 * reproduces the same verdicts) with half the right-hand sides and 13%
 * fewer instructions, but measured no faster than RK4 in wall time
 * (analyses/section4/README.md), so RK4 stays the default. Higher orders
 * at larger steps lose stability or accuracy on the fast yaw at high speed
 * (omega ~ 2.6 at nu = 3.5).
 *
 * Switching functions are not located (like rk4.h); the divergence bound
 * and the ODE's domain (ode.h) are checked after every step. */
#ifndef CYLSTAB_CORE_ABM_H
#define CYLSTAB_CORE_ABM_H

#include "cylstab/core/errors.h"
#include "cylstab/core/ode.h"

#include <stddef.h>

/* Highest order. */
#define CYLSTAB_ABM_MAX_ORDER 12

typedef struct cylstab_abm cylstab_abm;

/* Create a stepper for ode (copied; ode->user must outlive it) with step
 * h > 0, order 2 <= k <= CYLSTAB_ABM_MAX_ORDER and divergence bound (<= 0
 * disables the check). Free with cylstab_abm_free (accepts NULL). */
int cylstab_abm_create(const cylstab_ode *ode, double h, int order,
                       double bound, cylstab_abm **out, cylstab_diag *diag);
void cylstab_abm_free(cylstab_abm *it);

/* Change the parameter p of the ODE (call cylstab_abm_start after it). */
void cylstab_abm_set_param(cylstab_abm *it, double p);

/* Start a new integration at (t0, y0): the history is rebuilt. */
int cylstab_abm_start(cylstab_abm *it, double t0, const double *y0,
                      cylstab_diag *diag);

/* One step of h: y (the current state, as left by the last call) is
 * overwritten with the state h later. Returns CYLSTAB_OK, CYLSTAB_DIVERGED
 * (y past the bound) or CYLSTAB_ERR_RHS (y and the history unchanged). */
int cylstab_abm_step(cylstab_abm *it, double *y, cylstab_diag *diag);

/* Integrate from t0 to t0 + n h. Same returns as _step; on
 * CYLSTAB_DIVERGED *t_stop (may be NULL) is the time of that step. */
int cylstab_abm_integrate(cylstab_abm *it, double t0, long n, double *y,
                          double *t_stop, cylstab_diag *diag);

#endif
