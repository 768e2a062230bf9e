/* cylstab/core/ode.h — the one small interface through which every solver of
 * the toolkit sees an ODE: the cylinder model and the textbook systems of the
 * tests (van der Pol, Hopf normal form, Brusselator, Rössler, ...) alike.
 *
 *   y' = f(t, y; p)
 *
 * p is the scalar parameter being varied (for the cylinder: nu). Everything
 * else the system needs travels in `user`, which the solvers pass through
 * untouched. Callbacks return 0 on success and non-zero on failure (a
 * non-finite value, a parameter out of range); solvers report that failure
 * as CYLSTAB_ERR_RHS instead of using the numbers. */
#ifndef CYLSTAB_CORE_ODE_H
#define CYLSTAB_CORE_ODE_H

#include <stddef.h>

/* f[0..n-1] = right-hand side at (t, y, p). */
typedef int (*cylstab_rhs_fn)(double t, const double *y, double p, double *f,
                              void *user);

/* jac[i + j*n] = d f_i / d y_j (column major, like SUNDenseMatrix and
 * LAPACK). */
typedef int (*cylstab_jac_fn)(double t, const double *y, double p, double *jac,
                              void *user);

/* g[0..n_switch-1]: functions whose zeros are places where the right-hand
 * side is not smooth (a jump of a tabulated coefficient). Integrators locate
 * those crossings and restart there instead of stepping across them. */
typedef int (*cylstab_switch_fn)(double t, const double *y, double p, double *g,
                                 void *user);

/* 0 while y lies in the domain of the system's coordinates, non-zero once
 * it has left it: a chart of the state that becomes singular somewhere
 * (Euler angles at gimbal lock, an angle undefined where a speed vanishes)
 * says so here. Every integrator checks it after each step, whether or not
 * a divergence bound is set, and stops there as at the bound
 * (CYLSTAB_DIVERGED: the motion has left what the equations describe); a
 * caller tells the two apart by calling domain on the final state. */
typedef int (*cylstab_domain_fn)(const double *y, double p, void *user);

typedef struct cylstab_ode {
  size_t n;                   /* dimension */
  cylstab_rhs_fn rhs;         /* required */
  cylstab_jac_fn jac;         /* may be NULL: solvers then use differences */
  double p;                   /* value of the parameter being varied */
  void *user;                 /* passed to every callback */
  size_t n_switch;            /* number of switching functions (0 = none) */
  cylstab_switch_fn switches; /* NULL when n_switch == 0 */
  /* Components checked against a divergence bound (1 = checked); NULL
   * means every component. For the cylinder: the three angles. */
  const unsigned char *bounded;
  const char *const *names; /* component names for output, may be NULL */
  cylstab_domain_fn domain; /* NULL: the coordinates hold everywhere */
} cylstab_ode;

/* Central finite-difference Jacobian of ode at (t, y), column major into
 * jac (n*n). h_rel scales the step: h_j = h_rel * max(1, |y_j|). */
int cylstab_ode_jac_fd(const cylstab_ode *ode, double t, const double *y,
                       double h_rel, double *jac);

/* Evaluate the Jacobian: the analytic one when ode->jac is set, otherwise
 * central differences with a step suited to double precision. */
int cylstab_ode_jacobian(const cylstab_ode *ode, double t, const double *y,
                         double *jac);

#endif
