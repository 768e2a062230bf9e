/* System (10): right-hand side, analytic Jacobian, body-axis rates; the
 * selection between it and the large-angle model (model_large.c). */
#include "cylstab/cylinder/model.h"

#include "cylstab/cylinder/model_large.h"

#include <math.h>
#include <string.h>

const char *const cylstab_model_state_names[CYLSTAB_NSTATE] = {
    "theta", "dtheta", "gamma", "dgamma", "beta", "dbeta"};

static const unsigned char angles_bounded[CYLSTAB_NSTATE] = {1, 0, 1, 0, 1, 0};

int cylstab_model_init(const cylstab_params *p, cylstab_model *out,
                       cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  int st = cylstab_params_derive(p, &out->derived, diag);
  if (st != CYLSTAB_OK)
    return st;
  st = cylstab_aero_init(p->aero, p->cxa0, p->cza_b, p->my_b, &out->aero);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "model", 0, "aero: unknown table");
  out->R = out->derived.R;
  out->R1 = out->derived.R1;
  out->L_over_l = out->derived.L_over_l;
  out->k = out->derived.k;
  out->czs = p->czs;
  out->mys = p->mys;
  out->mu = p->mu;
  out->delta = p->delta;
  if (p->model != CYLSTAB_MODEL_SMALL && p->model != CYLSTAB_MODEL_LARGE)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "model", 0,
                            "model: unknown kind %d (accepted: small, large)",
                            p->model);
  out->kind = (cylstab_model_kind)p->model;
  out->rates = p->rates == CYLSTAB_RATES_ROTATION ? CYLSTAB_RATES_ROTATION
                                                  : CYLSTAB_RATES_SPEC;
  out->czs_roll = p->stab_roll == CYLSTAB_STAB_ROLL_DERIVED ? -p->czs : p->czs;
  out->Jy_ml2 = out->derived.Jy_ml2;
  out->singular_tol = p->singular_tol;
  out->stab_rate = p->stab_rate == CYLSTAB_STAB_RATE_PSI_DOT
                       ? CYLSTAB_STAB_RATE_PSI_DOT
                       : CYLSTAB_STAB_RATE_WY;
  out->rel_speed = p->rel_speed == CYLSTAB_REL_SPEED_PRINTED
                       ? CYLSTAB_REL_SPEED_PRINTED
                       : CYLSTAB_REL_SPEED_EXACT;
  return CYLSTAB_OK;
}

const char *cylstab_model_kind_name(cylstab_model_kind kind) {
  return kind == CYLSTAB_MODEL_LARGE ? "large" : "small";
}

int cylstab_model_rhs(double t, const double *y, double nu, double *f,
                      void *user) {
  const cylstab_model *m = user;
  return m->kind == CYLSTAB_MODEL_LARGE
             ? cylstab_model_large_rhs(t, y, nu, f, user)
             : cylstab_model_small_rhs(t, y, nu, f, user);
}

int cylstab_model_jac(double t, const double *y, double nu, double *jac,
                      void *user) {
  const cylstab_model *m = user;
  return m->kind == CYLSTAB_MODEL_LARGE
             ? cylstab_model_large_jac(t, y, nu, jac, user)
             : cylstab_model_small_jac(t, y, nu, jac, user);
}

int cylstab_model_small_rhs(double t, const double *y, double nu, double *f,
                            void *user) {
  (void)t;
  const cylstab_model *m = user;
  if (!(nu > 0.0))
    return 1;
  double c[3];
  cylstab_aero_coeffs(&m->aero, y[CYLSTAB_BETA], c);
  double cxa = c[CYLSTAB_AERO_CXA], cza = c[CYLSTAB_AERO_CZA],
         my = c[CYLSTAB_AERO_MY];
  double th = y[0], dth = y[1], ga = y[2], dga = y[3], be = y[4], dbe = y[5];
  double sb = dbe - ga / nu;
  f[0] = dth;
  f[1] = -th + m->R * nu * (-nu * cxa + dga * cza - 2.0 * cxa * dth);
  f[2] = dga;
  f[3] = -ga + m->R * nu * (-nu * cza - cxa * dga - m->czs_roll * m->k * sb);
  f[4] = dbe;
  f[5] = m->R1 * nu * nu * my +
         m->R1 * nu *
             (-m->mys * m->k * sb +
              m->mu * m->L_over_l * dbe * (1.0 - m->delta * be * be)) +
         dga / nu;
  /* one test for all six: a NaN or an infinity in any makes the sum
   * non-finite (finite values overflow it only past 1e308) */
  return isfinite(f[0] + f[1] + f[2] + f[3] + f[4] + f[5]) ? 0 : 1;
}

int cylstab_model_small_jac(double t, const double *y, double nu, double *jac,
                            void *user) {
  (void)t;
  const cylstab_model *m = user;
  if (!(nu > 0.0))
    return 1;
  double d[3][CYLSTAB_AERO_MAX_ORDER + 1];
  cylstab_aero_eval(&m->aero, y[CYLSTAB_BETA], 1, d);
  double cxa = d[CYLSTAB_AERO_CXA][0], dcxa = d[CYLSTAB_AERO_CXA][1];
  double cza = d[CYLSTAB_AERO_CZA][0], dcza = d[CYLSTAB_AERO_CZA][1];
  double dmy = d[CYLSTAB_AERO_MY][1];
  double dth = y[1], dga = y[3], be = y[4], dbe = y[5];
  const int n = CYLSTAB_NSTATE;
  memset(jac, 0, (size_t)(n * n) * sizeof *jac);
#define J(i, j) jac[(i) + (j)*n]
  J(0, 1) = 1.0;
  J(1, 0) = -1.0;
  J(1, 1) = -2.0 * m->R * nu * cxa;
  J(1, 3) = m->R * nu * cza;
  J(1, 4) = m->R * nu * (-nu * dcxa + dga * dcza - 2.0 * dcxa * dth);
  J(2, 3) = 1.0;
  J(3, 2) = -1.0 + m->R * m->czs_roll * m->k;
  J(3, 3) = -m->R * nu * cxa;
  J(3, 4) = m->R * nu * (-nu * dcza - dcxa * dga);
  J(3, 5) = -m->R * nu * m->czs_roll * m->k;
  J(4, 5) = 1.0;
  J(5, 2) = m->R1 * m->mys * m->k;
  J(5, 3) = 1.0 / nu;
  J(5, 4) = m->R1 * nu * nu * dmy -
            2.0 * m->R1 * nu * m->mu * m->L_over_l * m->delta * dbe * be;
  J(5, 5) = m->R1 * nu *
            (-m->mys * m->k + m->mu * m->L_over_l * (1.0 - m->delta * be * be));
#undef J
  return 0;
}

int cylstab_model_switches(double t, const double *y, double nu, double *g,
                           void *user) {
  (void)t;
  (void)nu;
  (void)user;
  double b = y[CYLSTAB_BETA];
  g[0] = b - CYLSTAB_AERO_B1;
  g[1] = b + CYLSTAB_AERO_B1;
  g[2] = b - CYLSTAB_AERO_B2;
  g[3] = b + CYLSTAB_AERO_B2;
  return 0;
}

void cylstab_model_ode(const cylstab_model *model, double nu,
                       cylstab_ode *ode) {
  memset(ode, 0, sizeof *ode);
  ode->n = CYLSTAB_NSTATE;
  if (model->kind == CYLSTAB_MODEL_LARGE) {
    ode->rhs = cylstab_model_large_rhs;
    ode->jac = cylstab_model_large_jac;
    ode->domain = cylstab_model_domain;
  } else {
    ode->rhs = cylstab_model_small_rhs;
    ode->jac = cylstab_model_small_jac;
  }
  ode->p = nu;
  ode->user = (void *)model; /* callbacks treat it as const */
  /* the large model reads beta at the same index: the same switches */
  if (cylstab_aero_is_discontinuous(&model->aero)) {
    ode->n_switch = 4;
    ode->switches = cylstab_model_switches;
  }
  ode->bounded = angles_bounded;
  ode->names = cylstab_model_state_names;
}

double cylstab_model_trivial_theta(const cylstab_model *model, double nu) {
  if (model->kind == CYLSTAB_MODEL_LARGE)
    return cylstab_model_large_trivial_theta(model, nu);
  double c[3];
  cylstab_aero_coeffs(&model->aero, 0.0, c);
  return -model->R * nu * nu * c[CYLSTAB_AERO_CXA];
}

void cylstab_model_trivial_state(const cylstab_model *model, double nu,
                                 double y[CYLSTAB_NSTATE]) {
  memset(y, 0, CYLSTAB_NSTATE * sizeof *y);
  y[CYLSTAB_THETA] = cylstab_model_trivial_theta(model, nu);
}

int cylstab_model_body_rates(const cylstab_model *model, double nu,
                             const double y[CYLSTAB_NSTATE], double w[3]) {
  if (model->kind == CYLSTAB_MODEL_LARGE)
    return cylstab_model_large_body_rates(model, nu, y, w);
  double f[CYLSTAB_NSTATE];
  if (cylstab_model_small_rhs(0.0, y, nu, f, (void *)model) != 0)
    return CYLSTAB_ERR_RHS;
  double th = y[0], dth = y[1], dga = y[3];
  double psi = y[4] + dga / nu;
  double dpsi = y[5] + f[3] / nu;
  double w0 = model->derived.w0;
  if (model->rates == CYLSTAB_RATES_ROTATION) {
    w[0] = w0 * (dga * cos(psi) * cos(th) - dth * sin(psi));
    w[2] = w0 * (dth * cos(psi) + dga * sin(psi) * cos(th));
  } else {
    w[0] = w0 * (dth * sin(psi) + dga * cos(psi) * cos(th));
    w[2] = w0 * (dth * cos(psi) - dga * sin(psi) * cos(th));
  }
  w[1] = w0 * (dpsi - dga * sin(th));
  return CYLSTAB_OK;
}

int cylstab_model_from_euler(const cylstab_model *model, double nu,
                             const double q[CYLSTAB_NSTATE],
                             double y[CYLSTAB_NSTATE]) {
  if (model->kind == CYLSTAB_MODEL_LARGE)
    return cylstab_model_large_from_euler(model, nu, q, y);
  if (!(nu > 0.0))
    return CYLSTAB_ERR_INPUT;
  /* psi = beta + gamma'/nu, psi' = beta' + gamma''/nu (body_rates above);
   * gamma'' = g0 + b beta' with b = d gamma''/d beta', the Jacobian's
   * entry (3, 5) */
  memcpy(y, q, CYLSTAB_NSTATE * sizeof *y);
  y[CYLSTAB_BETA] = q[4] - q[CYLSTAB_DGAMMA] / nu;
  y[CYLSTAB_DBETA] = 0.0;
  double f[CYLSTAB_NSTATE], jac[CYLSTAB_NSTATE * CYLSTAB_NSTATE];
  if (cylstab_model_small_rhs(0.0, y, nu, f, (void *)model) != 0 ||
      cylstab_model_small_jac(0.0, y, nu, jac, (void *)model) != 0)
    return CYLSTAB_ERR_RHS;
  double b = jac[CYLSTAB_DGAMMA + CYLSTAB_DBETA * CYLSTAB_NSTATE];
  y[CYLSTAB_DBETA] = (q[5] - f[CYLSTAB_DGAMMA] / nu) / (1.0 + b / nu);
  double sum = 0.0;
  for (int i = 0; i < CYLSTAB_NSTATE; i++)
    sum += y[i];
  return isfinite(sum) ? CYLSTAB_OK : CYLSTAB_ERR_RHS;
}

void cylstab_model_start_default(cylstab_model_kind kind,
                                 cylstab_model_start *out) {
  memset(out, 0, sizeof *out);
  out->euler = kind == CYLSTAB_MODEL_LARGE;
  out->q[CYLSTAB_BETA] = 0.01; /* beta, or psi */
}

int cylstab_model_start_state(const cylstab_model *model, double nu,
                              const cylstab_model_start *s,
                              double y[CYLSTAB_NSTATE]) {
  if (s->euler)
    return cylstab_model_from_euler(model, nu, s->q, y);
  memcpy(y, s->q, CYLSTAB_NSTATE * sizeof *y);
  return CYLSTAB_OK;
}

int cylstab_model_domain(const double *y, double nu, void *user) {
  const cylstab_model *m = user;
  if (m->kind != CYLSTAB_MODEL_LARGE)
    return 0;
  double cth = cos(y[CYLSTAB_THETA]);
  if (!(cth >= m->singular_tol))
    return CYLSTAB_MODEL_SINGULAR_THETA;
  /* rho^2 = (gamma' cos theta)^2 + (nu cos theta + theta')^2 */
  double rho = hypot(y[CYLSTAB_DGAMMA] * cth, nu * cth + y[CYLSTAB_DTHETA]);
  if (!(rho >= m->singular_tol * nu))
    return CYLSTAB_MODEL_SINGULAR_FLOW;
  return 0;
}

const char *cylstab_model_domain_name(int code) {
  switch (code) {
  case CYLSTAB_MODEL_SINGULAR_THETA:
    return "cos theta below singular_tol (the Euler angles are singular "
           "where the cable is horizontal)";
  case CYLSTAB_MODEL_SINGULAR_FLOW:
    return "rho/nu below singular_tol (the flow along the cable: the "
           "sideslip is undefined there)";
  default:
    return "";
  }
}
