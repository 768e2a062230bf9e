/* cylstab/cylinder/parmodel.h — the cylinder with any numeric parameter
 * free: system (10) at a fixed speed nu as an ODE in the parameter KEY (a
 * key of cylstab/cylinder/params.h for which cylstab_params_check_numeric
 * holds: delta, mu, Jy, mass, R1, ...), and the set-q callback of a
 * two-parameter curve in (nu, KEY) (cylstab/core/curve.h).
 *
 * The model is rebuilt from the parameter set with KEY = q whenever q
 * changes (cached: a run of callbacks at the same q rebuilds nothing).
 * A cylstab_parmodel is therefore mutable user data: one per thread, never
 * shared between runs that go on at the same time. */
#ifndef CYLSTAB_CYLINDER_PARMODEL_H
#define CYLSTAB_CYLINDER_PARMODEL_H

#include "cylstab/core/errors.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/ode.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/params.h"

#include <stddef.h>

typedef struct cylstab_parmodel {
  cylstab_model model; /* first: the model's callbacks read it at this
                          address (the curve in (nu, KEY) uses the plain
                          model ODE with this struct as its user data) */
  cylstab_params par;  /* the parameter set, KEY = q */
  char key[32];
  double nu; /* the fixed speed of the ODE in KEY */
  double q;  /* the current value of KEY */
  size_t rebuilds;
} cylstab_parmodel;

/* From the parameter set p, KEY = key (checked by
 * cylstab_params_check_numeric), at speed nu > 0; q starts at the value p
 * gives KEY (cylstab_params_get_number: for R, R1, L_over_l not given, the
 * derived value). CYLSTAB_ERR_INPUT with the reason in diag. */
int cylstab_parmodel_init(const cylstab_params *p, const char *key, double nu,
                          cylstab_parmodel *out, cylstab_diag *diag);

/* Set KEY = q (the model rebuilt unless q is the current value).
 * CYLSTAB_ERR_INPUT (q outside the key's range, or the parameter set then
 * invalid): pm unchanged. */
int cylstab_parmodel_set(cylstab_parmodel *pm, double q, cylstab_diag *diag);

/* The set-q callback of cylstab_curve_problem (user: a cylstab_parmodel):
 * 0 or 1 as the curve's interface asks. */
int cylstab_parmodel_set_q(void *user, double q);

/* The ODE y' = f(y; nu, KEY = p) at the fixed nu, p = q (ode->user = pm,
 * which must outlive it): the model's callbacks after a cached rebuild. */
void cylstab_parmodel_ode(cylstab_parmodel *pm, double q, cylstab_ode *ode);

/* Equilibrium callback of hopf.h for the ODE in KEY: the trivial
 * equilibrium gamma = beta = 0 at the fixed nu with KEY = p (ctx: the
 * cylstab_parmodel). */
int cylstab_parmodel_trivial(const cylstab_ode *ode, double p, double *x,
                             void *ctx, cylstab_diag *diag);

/* Hopf points of the trivial equilibrium along KEY in [lo, hi] at the fixed
 * nu: the grid scan and refinement of cylstab_hopf_scan (grid step step),
 * each point's mode from its eigenvector (cylstab_stability_mode). As
 * cylstab_stability_hopf_model, in KEY instead of nu; KEY is set back to
 * its value on entry. */
int cylstab_parmodel_hopf(cylstab_parmodel *pm, double lo, double hi,
                          double step, const cylstab_hopf_opts *opts,
                          cylstab_hopf_point *out, size_t max, size_t *n_found,
                          cylstab_diag *diag);

#endif
