/* cylstab/cylinder/model_large.h — the large-angle model: the paper's equations
 * (1)-(7) and the stabilizer of (9) without the small-angle reduction to
 * system (10). The derivation, the assumptions and the list of printed
 * defects are in docs/large-angle-model.md.
 *
 * State (the same six components, in the same order, as system (10), so
 * that every tool reading gamma at 2 and beta at 4 reads the same angles):
 *
 *   0 theta, 1 theta', 2 gamma, 3 gamma', 4 beta, 5 beta'
 *
 * The yaw angle psi of eq. (2) is not a component: it follows from the
 * state as psi = beta + eps, with the flow angle eps of eq. (6)
 * (tan eps = gamma' cos theta / (nu cos theta + theta')), and psi' from
 * beta' = psi' - eps' (eps' involves the accelerations, and so psi' itself;
 * the relation is affine in psi' and is solved exactly). Consequently
 * beta'' contains eps'', the time derivative of accelerations; it is
 * computed exactly by forward-mode automatic differentiation, and so is
 * the Jacobian (see model_large.c).
 *
 * Because beta'' contains the time derivative of the roll force, the
 * right-hand side contains the first beta-derivatives of the aerodynamic
 * tables: with the default (C^1) piecewise table it is continuous but its
 * Jacobian jumps at |beta| = 0.27 and 0.34; with the printed table the
 * right-hand side itself jumps there (the switching functions of the ODE
 * mark those places, as for system (10)).
 *
 * Time tau = t w0, w0 = sqrt(g/l); parameter nu = v / sqrt(g l) > 0.
 * The coordinates are singular at cos(theta) = 0 (cable horizontal) and
 * where the sideslip is undefined: gamma' cos theta = 0 and
 * nu cos theta + theta' = 0 (the centre moving along the cable relative
 * to the air). cylstab_model_domain (model.h) says when a state comes
 * within singular_tol of either; the model's ODE stops integrators there
 * (diverged). */
#ifndef CYLSTAB_CYLINDER_MODEL_LARGE_H
#define CYLSTAB_CYLINDER_MODEL_LARGE_H

#include "cylstab/core/ode.h"
#include "cylstab/cylinder/model.h"

/* The model is a cylstab_model (model.h) built by cylstab_model_init, with
 * kind = CYLSTAB_MODEL_LARGE for cylstab_model_rhs / _ode to select it;
 * the functions here are the large model's whatever kind says. They read
 * the parameters with exactly their meaning in system (10):
 * R = rho s l/(2m), R1 = rho s L l^2/(2 Jy), L_over_l, k = L/(2l), czs,
 * mys, mu, delta and the aerodynamic table, and Jy_ml2 = Jy/(m l^2). The
 * moments of inertia about the suspension point are taken as
 * Jx = Jz = m l^2 (the body's own inertia about its centre neglected, as in
 * the paper, and as its R and w0 = sqrt(g/l) require) and Jy as given;
 * Jy_ml2 enters the gyroscopic terms of Euler's equations.
 *
 * Stabilizer sign: the stabilizer's crosswind force is -czs*dpsi_s along
 * the crosswind axis z_a, the same axis and sign convention as the body's
 * cza, as the paper defines it below eq. (9). System (10) as printed has
 * the opposite sign in its roll equation (see the document; the parameter
 * stab_roll selects either for system (10)); setting czs to -czs in the
 * model reproduces (10)'s roll term for comparisons (czs enters only the
 * roll and pitch equations, mys the yaw equation). czs_roll and rates are
 * not read. */

/* Right-hand side and Jacobian (column major 6x6, exact derivatives) of
 * the large-angle model. user is a const cylstab_model *; p is nu.
 * Return non-zero for nu <= 0 or a non-finite result (e.g. cos theta = 0,
 * or a state where the flow angle is undefined: gamma' cos theta = 0 and
 * nu cos theta + theta' = 0). */
int cylstab_model_large_rhs(double t, const double *y, double nu, double *f,
                            void *user);
int cylstab_model_large_jac(double t, const double *y, double nu, double *jac,
                            void *user);

/* Both at once, from the Jacobian's passes (which carry the right-hand
 * side in their value and flow parts): f as cylstab_model_large_rhs gives
 * it, the same operations in the other kind of number; f may be NULL.
 * Returns 0, or nonzero where either is not finite. */
int cylstab_model_large_rhs_jac(double t, const double *y, double nu, double *f,
                                double *jac, void *user);

/* Angles and rates that follow from the state (dimensionless, tau). */
typedef struct cylstab_model_large_kin {
  double beta, dbeta; /* sideslip and its rate: y[4], y[5] */
  double psi, dpsi;   /* yaw angle of eq. (2) and its rate */
  double ddpsi;       /* psi'' */
  double eps, deps;   /* flow angle of eq. (6), psi - beta, and its rate */
  double alpha;       /* angle of attack of eq. (6) */
  double u;           /* speed of the centre relative to the air, / (l w0) */
  double wy;          /* body yaw rate psi' - gamma' sin theta */
} cylstab_model_large_kin;

/* kin from the state y at speed nu. Returns CYLSTAB_OK, CYLSTAB_ERR_INPUT
 * for nu <= 0, CYLSTAB_ERR_RHS for a non-finite result. */
int cylstab_model_large_kinematics(const cylstab_model *model, double nu,
                                   const double y[CYLSTAB_NSTATE],
                                   cylstab_model_large_kin *kin);

/* The state y from Euler angles and their rates
 * q = (theta, theta', gamma, gamma', psi, psi'): the inverse of
 * cylstab_model_large_kinematics. Same returns. */
int cylstab_model_large_from_euler(const cylstab_model *model, double nu,
                                   const double q[CYLSTAB_NSTATE],
                                   double y[CYLSTAB_NSTATE]);

/* Body-axis angular rates in 1/s (dimensionless rates times w0) from
 * eq. (2) with the sign the rotation order of Section 2 requires:
 *   wx = gamma' cos psi cos theta - theta' sin psi,
 *   wy = psi' - gamma' sin theta,
 *   wz = theta' cos psi + gamma' sin psi cos theta.
 * Same returns as cylstab_model_large_kinematics. */
int cylstab_model_large_body_rates(const cylstab_model *model, double nu,
                                   const double y[CYLSTAB_NSTATE], double w[3]);

/* Pitch of the trivial equilibrium gamma = beta = 0: the balance of the
 * horizontal drag and gravity, tan theta = -R nu^2 cxa(0) (exact at any
 * angle; see the document for why it is not transcendental). */
double cylstab_model_large_trivial_theta(const cylstab_model *model, double nu);

/* The trivial equilibrium as a state vector. */
void cylstab_model_large_trivial_state(const cylstab_model *model, double nu,
                                       double y[CYLSTAB_NSTATE]);

#endif
