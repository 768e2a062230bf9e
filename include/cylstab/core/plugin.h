/* cylstab/core/plugin.h — a model of one's own, loaded from a shared
 * object: the interface a plugin implements, and the loader that turns it
 * into a cylstab_ode in any one of its parameters.
 *
 * A plugin is a shared object built against the installed headers (only
 * this one is needed: `cc -shared -fPIC $(pkg-config --cflags cylstab)
 * model.c -o model.so`) that exports
 *
 *   const cylstab_plugin *cylstab_plugin_get(void);
 *
 * returning a description that lives as long as the object is loaded:
 * the state dimension and names, the parameters with their names and
 * defaults, the right-hand side and (optionally) its Jacobian, row major.
 * The callbacks must not keep state between calls (the solvers call them
 * in any order) and return 0, or nonzero on failure. */
#ifndef CYLSTAB_CORE_PLUGIN_H
#define CYLSTAB_CORE_PLUGIN_H

#include "cylstab/core/errors.h"
#include "cylstab/core/ode.h"

#include <stddef.h>

typedef struct cylstab_plugin {
  const char *name;               /* the model's name, for messages */
  size_t n, n_par;                /* state dimension, number of parameters */
  const char *const *state_names; /* n names (CSV columns) */
  const char *const *par_names;   /* n_par names (--set NAME=V, --par NAME) */
  const double *par_default;      /* n_par values */
  int (*rhs)(double t, const double *y, const double *par, double *f);
  /* may be NULL (then central differences); row-major:
   * J[i*n + j] = df_i/dy_j */
  int (*jac)(double t, const double *y, const double *par, double *J);
} cylstab_plugin;

/* The symbol a plugin exports and its type. */
#define CYLSTAB_PLUGIN_SYMBOL "cylstab_plugin_get"
typedef const cylstab_plugin *(*cylstab_plugin_get_fn)(void);

/* Most states and parameters a plugin may have. */
#define CYLSTAB_PLUGIN_MAX_N 64
#define CYLSTAB_PLUGIN_MAX_PAR 64

/* A loaded plugin with its own parameter values (the defaults, then
 * whatever cylstab_plugin_set changed). Mutable user data of the ODEs it
 * gives: one per thread. */
typedef struct cylstab_plugin_model {
  void *handle;             /* dlopen's */
  const cylstab_plugin *pl; /* the plugin's description */
  double par[CYLSTAB_PLUGIN_MAX_PAR];
  size_t ipar; /* the parameter that is the ODE's p */
  double jac_rm[CYLSTAB_PLUGIN_MAX_N * CYLSTAB_PLUGIN_MAX_N];
} cylstab_plugin_model;

/* Load the shared object at path (a name without '/' is taken in the
 * current folder, never searched for) and check its description: name,
 * rhs, names and defaults present, 1 <= n <= CYLSTAB_PLUGIN_MAX_N,
 * n_par <= CYLSTAB_PLUGIN_MAX_PAR, names non-empty and distinct, parameter
 * names identifiers ([A-Za-z_][A-Za-z0-9_]*), defaults finite. On success
 * *out (free with cylstab_plugin_close) holds the defaults; on failure
 * *out is NULL and diag says why (CYLSTAB_ERR_INPUT: cannot be loaded, no
 * symbol, or the description is inconsistent). */
int cylstab_plugin_open(const char *path, cylstab_plugin_model **out,
                        cylstab_diag *diag);
void cylstab_plugin_close(cylstab_plugin_model *m);

/* The index of parameter `name`; CYLSTAB_ERR_INPUT (the names listed in
 * diag) when there is none. */
int cylstab_plugin_par_index(const cylstab_plugin_model *m, const char *name,
                             size_t *idx, cylstab_diag *diag);

/* Set parameter `name` to v (finite). */
int cylstab_plugin_set(cylstab_plugin_model *m, const char *name, double v,
                       cylstab_diag *diag);

/* The plugin as an ODE whose p is parameter ipar (< n_par; the others
 * keep their values), ode->p = its current value, ode->user = m (which
 * must outlive it), names the state names. With n_par = 0, ipar is
 * ignored and p is not used. */
void cylstab_plugin_ode(cylstab_plugin_model *m, size_t ipar, cylstab_ode *ode);

#endif
