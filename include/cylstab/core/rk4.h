/* cylstab/rk4.h — the fast integrator of the sweeps: the classical
 * fixed-step fourth-order Runge-Kutta method over any cylstab_ode.
 *
 * CVODE (integrate.h) stays the reference integrator. A regime map needs
 * hundreds of long integrations of a smooth, non-stiff right-hand side that
 * costs ~25 ns: CVODE's ~2 us of overhead per step dominates there, while a
 * fixed-step RK4 costs four right-hand sides per step and nothing else.
 * tests/test_rk4.c shows the agreement with CVODE at the map's step.
 *
 * Switching functions of the ODE are not located: a step that straddles a
 * jump of the printed table is only first-order accurate there (the default
 * piecewise table has no jumps). The divergence bound and the ODE's
 * domain (ode.h) are checked after every step like in the CVODE wrapper. */
#ifndef CYLSTAB_RK4_H
#define CYLSTAB_RK4_H

#include "cylstab/core/errors.h"
#include "cylstab/core/ode.h"

#include <stddef.h>

typedef struct cylstab_rk4 cylstab_rk4;

/* Create a stepper for ode (copied; ode->user must outlive it) with step h
 * > 0 and divergence bound (<= 0 disables the check). Free with
 * cylstab_rk4_free (accepts NULL). */
int cylstab_rk4_create(const cylstab_ode *ode, double h, double bound,
                       cylstab_rk4 **out, cylstab_diag *diag);
void cylstab_rk4_free(cylstab_rk4 *it);

/* Change the parameter p of the ODE (e.g. the next speed of a sweep). */
void cylstab_rk4_set_param(cylstab_rk4 *it, double p);

/* One step of size h from (t, y): y is overwritten with y(t + h).
 * Returns CYLSTAB_OK, CYLSTAB_DIVERGED (y holds the state past the bound
 * or outside the domain),
 * or CYLSTAB_ERR_RHS (y unchanged) with the time in diag. */
int cylstab_rk4_step(cylstab_rk4 *it, double t, double *y, cylstab_diag *diag);

/* Integrate from t0 to t1 (> t0) with steps of h (the last one shortened):
 * y overwritten with y(t1). Same returns as _step; on CYLSTAB_DIVERGED
 * *t_stop (may be NULL) is the time of the step that left the bound. */
int cylstab_rk4_integrate(cylstab_rk4 *it, double t0, double t1, double *y,
                          double *t_stop, cylstab_diag *diag);

#endif
