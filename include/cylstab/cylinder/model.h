/* cylstab/cylinder/model.h — the equations of motion, system (10) of the paper
 * (docs/model.md section 2), as a cylstab_ode.
 *
 * State (in this order): theta, theta', gamma, gamma', beta, beta'; time is
 * tau = t w0; the parameter is the dimensionless speed nu > 0. */
#ifndef CYLSTAB_CYLINDER_MODEL_H
#define CYLSTAB_CYLINDER_MODEL_H

#include "cylstab/core/ode.h"
#include "cylstab/cylinder/aero.h"
#include "cylstab/cylinder/params.h"

enum {
  CYLSTAB_THETA = 0,
  CYLSTAB_DTHETA = 1,
  CYLSTAB_GAMMA = 2,
  CYLSTAB_DGAMMA = 3,
  CYLSTAB_BETA = 4,
  CYLSTAB_DBETA = 5,
  CYLSTAB_NSTATE = 6
};

/* Everything the right-hand side needs; the user data of its callbacks.
 * Plain data: may be copied (one per thread is fine, it is read-only). */
typedef struct cylstab_model {
  double R, R1, L_over_l, k;
  double czs, mys, mu, delta;
  cylstab_aero aero;
  cylstab_derived derived;
} cylstab_model;

/* Build the model from a parameter set (validates it). */
int cylstab_model_init(const cylstab_params *p, cylstab_model *out,
                       cylstab_diag *diag);

/* Right-hand side and analytic Jacobian (column major 6x6) of system (10).
 * user is a const cylstab_model *; p is nu. Return non-zero for nu <= 0 or
 * a non-finite result. */
int cylstab_model_rhs(double t, const double *y, double nu, double *f,
                      void *user);
int cylstab_model_jac(double t, const double *y, double nu, double *jac,
                      void *user);

/* Switching functions of the printed table: beta -/+ 0.27, beta -/+ 0.34. */
int cylstab_model_switches(double t, const double *y, double nu, double *g,
                           void *user);

/* The model as an ODE at speed nu (ode keeps a pointer to model). */
void cylstab_model_ode(const cylstab_model *model, double nu, cylstab_ode *ode);

/* Pitch of the trivial equilibrium gamma = beta = 0: -R nu^2 cxa(0). */
double cylstab_model_trivial_theta(const cylstab_model *model, double nu);

/* The trivial equilibrium as a state vector. */
void cylstab_model_trivial_state(const cylstab_model *model, double nu,
                                 double y[CYLSTAB_NSTATE]);

/* Body-axis angular rates (docs/model.md section 7) in 1/s at state y:
 * psi = beta + gamma'/nu and
 *   wx = theta' sin psi + gamma' cos psi cos theta,
 *   wy = psi' - gamma' sin theta,
 *   wz = theta' cos psi - gamma' sin psi cos theta,
 * each multiplied by w0. */
int cylstab_model_body_rates(const cylstab_model *model, double nu,
                             const double y[CYLSTAB_NSTATE], double w[3]);

/* Names of the state components ("theta", "dtheta", ...). */
extern const char *const cylstab_model_state_names[CYLSTAB_NSTATE];

#endif
