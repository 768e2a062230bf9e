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

/* Everything the right-hand sides need; the user data of their callbacks.
 * kind selects the equations (parameter `model`): system (10), or the
 * large-angle model of model_large.h, which reads the same fields with
 * the same meaning plus Jy_ml2 and singular_tol.
 * Plain data: may be copied (one per thread is fine, it is read-only). */
typedef struct cylstab_model {
  double R, R1, L_over_l, k;
  double czs, mys, mu, delta;
  cylstab_aero aero;
  cylstab_derived derived;
  cylstab_model_kind kind;
  /* System (10) only (the large model always uses the rotation rates and
   * the derived sign): the body rates (`rates`), and the coefficient of
   * (10)'s roll stabilizer term -R nu czs_roll k s_b: czs as printed
   * (`stab_roll = spec`) or -czs (`derived`). */
  cylstab_rates_kind rates;
  double czs_roll;
  /* The large model: Jy/(m l^2) (from the dimensional inputs, even when R
   * or R1 are given, so that R = R1 = 0 keeps the body's inertia), and
   * the guard of its coordinates' singularity (cylstab_model_domain). */
  double Jy_ml2;
  /* the large model's stabilizer rate and relative speed
   * (cylstab_stab_rate_kind, cylstab_rel_speed_kind) */
  int stab_rate, rel_speed;
  double singular_tol;
} cylstab_model;

/* Build the model from a parameter set (validates it). */
int cylstab_model_init(const cylstab_params *p, cylstab_model *out,
                       cylstab_diag *diag);

/* Right-hand side and analytic Jacobian (column major 6x6) of the model
 * model->kind selects. user is a const cylstab_model *; p is nu. Return
 * non-zero for nu <= 0 or a non-finite result. */
int cylstab_model_rhs(double t, const double *y, double nu, double *f,
                      void *user);
int cylstab_model_jac(double t, const double *y, double nu, double *jac,
                      void *user);

/* The same for system (10) whatever kind says (czs_roll in the roll
 * equation). */
int cylstab_model_small_rhs(double t, const double *y, double nu, double *f,
                            void *user);
int cylstab_model_small_jac(double t, const double *y, double nu, double *jac,
                            void *user);

/* Switching functions of the printed table: beta -/+ 0.27, beta -/+ 0.34. */
int cylstab_model_switches(double t, const double *y, double nu, double *g,
                           void *user);

/* The model as an ODE at speed nu (ode keeps a pointer to model): the
 * callbacks of model->kind; for the large model also its domain
 * (cylstab_model_domain). */
void cylstab_model_ode(const cylstab_model *model, double nu, cylstab_ode *ode);

/* Pitch of the trivial equilibrium gamma = beta = 0: system (10)
 * -R nu^2 cxa(0); the large model tan theta = -R nu^2 cxa(0). */
double cylstab_model_trivial_theta(const cylstab_model *model, double nu);

/* The trivial equilibrium as a state vector. */
void cylstab_model_trivial_state(const cylstab_model *model, double nu,
                                 double y[CYLSTAB_NSTATE]);

/* The state y at speed nu from the body's Euler angles and their rates
 * q = (theta, theta', gamma, gamma', psi, psi'): pitch, roll and yaw of the
 * rotation order of Section 2 (docs/large-angle-model.md section 2).
 *   Large model: the inverse of its kinematics, psi = beta + eps (the flow
 *   angle of eq. (6)) and beta' = psi' - eps' (cylstab_model_large_from_euler).
 *   System (10): psi is the yaw angle of (10)'s own kinematics, eq. (8)
 *   (docs/model.md section 7; cylstab_model_body_rates):
 *   psi = beta + gamma'/nu, psi' = beta' + gamma''/nu, so beta = psi -
 *   gamma'/nu, and beta' solves beta' + gamma''(beta')/nu = psi' (gamma''
 *   is affine in beta' through the stabilizer's roll term: solved exactly).
 * theta, theta', gamma, gamma' are taken as they are. Returns CYLSTAB_OK,
 * CYLSTAB_ERR_INPUT for nu <= 0, CYLSTAB_ERR_RHS for a non-finite result
 * (y then undefined). */
int cylstab_model_from_euler(const cylstab_model *model, double nu,
                             const double q[CYLSTAB_NSTATE],
                             double y[CYLSTAB_NSTATE]);

/* The start of a motion: the state itself, or the body's Euler angles and
 * rates, converted (cylstab_model_from_euler) at the speed of each motion
 * started from it. Plain data. */
typedef struct cylstab_model_start {
  int euler; /* 0: q is the state; 1: q = (theta, theta', gamma, gamma',
              * psi, psi') */
  double q[CYLSTAB_NSTATE];
} cylstab_model_start;

/* The default start of simulations and maps for a model kind: all zero
 * but the yaw 0.01. For system (10) the state beta = 0.01 (euler = 0, as
 * it always was); for the large model the Euler angles theta = gamma = 0,
 * psi = 0.01 with all rates zero (euler = 1): a body released without yaw
 * spin (beta = 0.01, beta' = -eps'; the state with beta' = 0 would spin
 * at psi' = eps'). */
void cylstab_model_start_default(cylstab_model_kind kind,
                                 cylstab_model_start *out);

/* The state of start s at speed nu: s->q, or its conversion. Returns as
 * cylstab_model_from_euler (always CYLSTAB_OK for euler = 0). */
int cylstab_model_start_state(const cylstab_model *model, double nu,
                              const cylstab_model_start *s,
                              double y[CYLSTAB_NSTATE]);

/* Body-axis angular rates in 1/s at state y, each dimensionless rate
 * multiplied by w0. System (10) (docs/model.md section 7): psi = beta +
 * gamma'/nu, psi' = beta' + gamma''/nu, wy = psi' - gamma' sin theta and
 *   rates = spec:     wx = theta' sin psi + gamma' cos psi cos theta,
 *                     wz = theta' cos psi - gamma' sin psi cos theta;
 *   rates = rotation: wx = gamma' cos psi cos theta - theta' sin psi,
 *                     wz = theta' cos psi + gamma' sin psi cos theta
 * (the angular velocity of the rotation order of Section 2; the two differ
 * at second order in small angles). The large model: its psi, psi' and
 * the rotation rates (cylstab_model_large_body_rates). */
int cylstab_model_body_rates(const cylstab_model *model, double nu,
                             const double y[CYLSTAB_NSTATE], double w[3]);

/* 0 while the state y at speed nu lies in the domain of the model's
 * coordinates; for the large model CYLSTAB_MODEL_SINGULAR_THETA when
 * cos theta < singular_tol (the Euler angles' singularity) and
 * CYLSTAB_MODEL_SINGULAR_FLOW when rho/nu < singular_tol, rho = the speed of
 * the centre relative to the air normal to the cable (the sideslip is
 * undefined at rho = 0). System (10) has no such singularity: always 0.
 * The ODE's domain callback (core/ode.h): integrators stop there as
 * diverged. */
enum { CYLSTAB_MODEL_SINGULAR_THETA = 1, CYLSTAB_MODEL_SINGULAR_FLOW = 2 };
int cylstab_model_domain(const double *y, double nu, void *user);

/* "cos theta below singular_tol" / "rho/nu below singular_tol" for a
 * non-zero cylstab_model_domain, "" for 0. */
const char *cylstab_model_domain_name(int code);

/* "small" or "large". */
const char *cylstab_model_kind_name(cylstab_model_kind kind);

/* Names of the state components ("theta", "dtheta", ...). */
extern const char *const cylstab_model_state_names[CYLSTAB_NSTATE];

#endif
