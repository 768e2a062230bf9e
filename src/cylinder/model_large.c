/* The large-angle model (docs/large-angle-model.md): right-hand side,
 * exact Jacobian, kinematics, body rates, trivial equilibrium.
 *
 * The equations are written once, in the coordinates
 *   w = (theta, theta', gamma, gamma', beta, psi'),
 * in which they are explicit (core() below): the roll and pitch
 * accelerations, then eps' and beta' = psi' - eps', then psi''. The public
 * state y = (theta, theta', gamma, gamma', beta, beta') differs from w in
 * its last component only; psi' is recovered from beta' by solving
 * beta'(w) = y[5], which is affine in psi' (psi' enters the accelerations
 * only through the body yaw rate, linearly). beta'' is d/dtau of beta'(w)
 * along the flow. evaluate() runs core() up to three times: at psi' = 0
 * with the psi' direction seeded (psi' and the accelerations, by the
 * affinity), with the gradients seeded (Jacobian only), and with the flow
 * direction seeded (beta'').
 *
 * The coordinates are singular where beta is undefined: rho = 0, the
 * centre moving along the cable relative to the air (gamma' cos theta = 0
 * and nu cos theta + theta' = 0); and at cos theta = 0 (Euler angles).
 *
 * Derivatives are exact, by forward-mode automatic differentiation
 * (truncated Taylor arithmetic, Griewank & Walther, "Evaluating
 * Derivatives", 2nd ed., SIAM 2008, ch. 3 and 13): every quantity of core()
 * is a `jet` carrying its value, its derivative along the flow (t), its
 * gradient in w (g) and the gradient of its flow derivative (gt). beta''
 * is then the t-part of beta'(w), and the Jacobian of beta'' the gt-part.
 * A hand-written Jacobian would need the second derivatives of the
 * accelerations (beta'' contains their time derivatives); the jets give
 * them from the one implementation of the equations. */
#include "cylstab/cylinder/model_large.h"

#include "cylstab/core/errors.h"

#include <math.h>
#include <string.h>

#define NW CYLSTAB_NSTATE

/* components of w */
enum { W_TH = 0, W_DTH = 1, W_GA = 2, W_DGA = 3, W_BE = 4, W_DPS = 5 };

typedef struct jet {
  int n;         /* number of active w-directions in g, gt: 0 or NW */
  double v;      /* value */
  double t;      /* derivative along one seeded direction: d/dpsi' or
                    d/dtau along the flow, see evaluate() */
  double g[NW];  /* d/dw_i */
  double gt[NW]; /* d/dw_i of t */
} jet;

/* The operations write *r; r may be one of the operands (each reads its
 * operands' components before writing the same components of r). */

/* A constant with n active directions (all derivatives zero). */
static void jconst(jet *r, double c, int n) {
  memset(r, 0, sizeof *r);
  r->n = n;
  r->v = c;
}

static void jadd(jet *r, const jet *a, const jet *b) {
  r->n = a->n;
  r->v = a->v + b->v;
  r->t = a->t + b->t;
  for (int i = 0; i < a->n; i++) {
    r->g[i] = a->g[i] + b->g[i];
    r->gt[i] = a->gt[i] + b->gt[i];
  }
}

static void jsub(jet *r, const jet *a, const jet *b) {
  r->n = a->n;
  r->v = a->v - b->v;
  r->t = a->t - b->t;
  for (int i = 0; i < a->n; i++) {
    r->g[i] = a->g[i] - b->g[i];
    r->gt[i] = a->gt[i] - b->gt[i];
  }
}

static void jscale(jet *r, const jet *a, double c) {
  r->n = a->n;
  r->v = c * a->v;
  r->t = c * a->t;
  for (int i = 0; i < a->n; i++) {
    r->g[i] = c * a->g[i];
    r->gt[i] = c * a->gt[i];
  }
}

static void jmul(jet *r, const jet *a, const jet *b) {
  double av = a->v, at = a->t, bv = b->v, bt = b->t;
  for (int i = 0; i < a->n; i++) {
    double ag = a->g[i], agt = a->gt[i], bg = b->g[i], bgt = b->gt[i];
    r->g[i] = ag * bv + av * bg;
    r->gt[i] = agt * bv + ag * bt + at * bg + av * bgt;
  }
  r->n = a->n;
  r->v = av * bv;
  r->t = at * bv + av * bt;
}

/* f(a) from f(a.v), f'(a.v), f''(a.v) (the chain rule to the order kept:
 * d/dw_i of f'(a) a.t = f''(a) a.g_i a.t + f'(a) a.gt_i). */
static void jchain(jet *r, const jet *a, double f0, double f1, double f2) {
  double at = a->t;
  for (int i = 0; i < a->n; i++) {
    double ag = a->g[i];
    r->g[i] = f1 * ag;
    r->gt[i] = f2 * ag * at + f1 * a->gt[i];
  }
  r->n = a->n;
  r->v = f0;
  r->t = f1 * at;
}

static void jsqrt(jet *r, const jet *a) {
  double s = sqrt(a->v);
  jchain(r, a, s, 0.5 / s, -0.25 / (s * a->v));
}

static void jdiv(jet *r, const jet *a, const jet *b) {
  double q = 1.0 / b->v;
  jet rb;
  jchain(&rb, b, q, -q * q, 2.0 * q * q * q);
  jmul(r, a, &rb);
}

/* What core() computes at w. */
typedef struct core_out {
  jet tdd, gdd, dbe, pdd; /* theta'', gamma'', beta', psi'' */
  jet N, D;               /* gamma' cos theta, nu cos theta + theta' */
  jet deps, u, wy;        /* eps', relative speed, body yaw rate */
} core_out;

/* What every pass of core() at the same state shares: the aerodynamic
 * tables and their first two derivatives at beta, and the sines and
 * cosines of theta, gamma, beta (the passes differ in the seeded
 * derivatives only). Computed once per evaluation instead of once per
 * pass: the same numbers (the same calls on the same arguments) for 26 %
 * fewer instructions per right-hand side (6452 -> 4760, Jacobian 26146 ->
 * 22999; callgrind, the default parameters at nu = 2.28). */
typedef struct core_pre {
  double d[3][CYLSTAB_AERO_MAX_ORDER + 1];
  double sth, cth, sga, cga, sbe, cbe;
} core_pre;

static void core_prepare(const cylstab_model *m, double th, double ga,
                         double be, core_pre *pc) {
  cylstab_aero_eval(&m->aero, be, 2, pc->d);
  pc->sth = sin(th);
  pc->cth = cos(th);
  pc->sga = sin(ga);
  pc->cga = cos(ga);
  pc->sbe = sin(be);
  pc->cbe = cos(be);
}

/* The equations of motion in w (docs/large-angle-model.md, section 6).
 * The comment above each block gives the formula it evaluates. Every
 * output is affine in psi' = w[5] (evaluate() relies on it: a change that
 * makes psi' enter non-linearly must replace its one-step solve by an
 * iteration). pc: core_prepare at the values of w. */
static void core(const cylstab_model *m, double nu, const jet w[NW],
                 const core_pre *pc, core_out *o) {
  const cylstab_model *b = m;
  const jet *th = &w[W_TH], *dth = &w[W_DTH], *ga = &w[W_GA];
  const jet *dga = &w[W_DGA], *be = &w[W_BE], *dps = &w[W_DPS];
  const double(*d)[CYLSTAB_AERO_MAX_ORDER + 1] = pc->d;
  jet cxa, cza, my, sth, cth, sga, cga, cbe, x, y;
  jchain(&cxa, be, d[CYLSTAB_AERO_CXA][0], d[CYLSTAB_AERO_CXA][1],
         d[CYLSTAB_AERO_CXA][2]);
  jchain(&cza, be, d[CYLSTAB_AERO_CZA][0], d[CYLSTAB_AERO_CZA][1],
         d[CYLSTAB_AERO_CZA][2]);
  jchain(&my, be, d[CYLSTAB_AERO_MY][0], d[CYLSTAB_AERO_MY][1],
         d[CYLSTAB_AERO_MY][2]);
  /* sin and cos with their derivatives */
  jchain(&sth, th, pc->sth, pc->cth, -pc->sth);
  jchain(&cth, th, pc->cth, -pc->sth, -pc->cth);
  jchain(&sga, ga, pc->sga, pc->cga, -pc->sga);
  jchain(&cga, ga, pc->cga, -pc->sga, -pc->cga);
  jchain(&cbe, be, pc->cbe, -pc->sbe, -pc->cbe);

  /* relative velocity of the centre in the axes after the first two
   * rotations: (D, -nu sin theta, -N); rho = its part normal to y:
   * N = gamma' cos theta, D = nu cos theta + theta', rho^2 = N^2 + D^2,
   * u^2 = rho^2 + nu^2 sin^2 theta */
  jet *N = &o->N, *D = &o->D, *u = &o->u, rho2, rho, u2;
  jmul(N, dga, &cth);
  jscale(D, &cth, nu);
  jadd(D, D, dth);
  jmul(&rho2, N, N);
  jmul(&x, D, D);
  jadd(&rho2, &rho2, &x);
  jsqrt(&rho, &rho2);
  jmul(&x, &sth, &sth);
  jscale(&x, &x, nu * nu);
  jadd(&u2, &rho2, &x);
  jsqrt(u, &u2);

  /* body yaw rate wy = psi' - gamma' sin theta; the stabilizer's extra
   * sideslip dpsi_s = k wy cos(beta) / rho (k = L/(2l), rho = u cos alpha);
   * its crosswind force adds to the body's: cz = cza - czs dpsi_s */
  jet *wy = &o->wy, dpsi_s, cz;
  jmul(&x, dga, &sth);
  jsub(wy, dps, &x);
  jmul(&x, wy, &cbe);
  jdiv(&dpsi_s, &x, &rho);
  jscale(&dpsi_s, &dpsi_s, b->k);
  jscale(&x, &dpsi_s, b->czs);
  jsub(&cz, &cza, &x);

  /* aerodynamic moments about the suspension point / (m g l) in the axes
   * x1, z1: roll -R (cxa u N + cz u^2 D / rho),
   * pitch R (cz u^2 N / rho - cxa u D) */
  jet czr, cxu, aero_x, aero_z;
  jmul(&x, &cz, &u2);
  jdiv(&czr, &x, &rho);
  jmul(&cxu, &cxa, u);
  jmul(&x, &cxu, N);
  jmul(&y, &czr, D);
  jadd(&aero_x, &x, &y);
  jscale(&aero_x, &aero_x, -b->R);
  jmul(&x, &czr, N);
  jmul(&y, &cxu, D);
  jsub(&aero_z, &x, &y);
  jscale(&aero_z, &aero_z, b->R);

  /* Euler's equations (1) with Jx = Jz = m l^2, in the axes x1, y, z1
   * (j = Jy/(m l^2)):
   * gamma'' cos theta = 2 gamma' theta' sin theta + j wy theta' - sin gamma
   *                     + aero_x
   * theta'' = -gamma'^2 sin theta cos theta - j wy gamma' cos theta
   *           - sin theta cos gamma + aero_z */
  jet jwy, gdt, acc;
  jscale(&jwy, wy, m->Jy_ml2);
  jmul(&gdt, dga, dth);
  jmul(&acc, &gdt, &sth);
  jscale(&acc, &acc, 2.0);
  jmul(&x, &jwy, dth);
  jadd(&acc, &acc, &x);
  jsub(&acc, &acc, &sga);
  jadd(&acc, &acc, &aero_x);
  jdiv(&o->gdd, &acc, &cth);
  jmul(&x, dga, dga);
  jmul(&y, &sth, &cth);
  jmul(&acc, &x, &y);
  jmul(&x, &jwy, dga);
  jmul(&x, &x, &cth);
  jadd(&acc, &acc, &x);
  jsub(&acc, &aero_z, &acc);
  jmul(&x, &sth, &cga);
  jsub(&o->tdd, &acc, &x);

  /* eps' from tan eps = N / D: eps' = (D N' - N D') / rho^2 with
   * N' = gamma'' cos theta - gamma' theta' sin theta,
   * D' = theta'' - nu theta' sin theta; beta' = psi' - eps' */
  jet dN, dD;
  jmul(&dN, &o->gdd, &cth);
  jmul(&x, &gdt, &sth);
  jsub(&dN, &dN, &x);
  jmul(&x, dth, &sth);
  jscale(&x, &x, nu);
  jsub(&dD, &o->tdd, &x);
  jmul(&x, D, &dN);
  jmul(&y, N, &dD);
  jsub(&x, &x, &y);
  jdiv(&o->deps, &x, &rho2);
  jsub(&o->dbe, dps, &o->deps);

  /* yaw, Jy wy' = L'_y:
   * psi'' = gamma'' sin theta + gamma' theta' cos theta + R1 u^2 mom,
   * mom = my - mys dpsi_s + mu (L/l) (1 - delta beta^2) beta' / u
   * (the rotational derivative (5) at the reduced rate (L/l) beta' / u) */
  jet mom;
  jmul(&x, be, be);
  jscale(&x, &x, -b->delta);
  jconst(&y, 1.0, x.n);
  jadd(&x, &x, &y);
  jmul(&x, &x, &o->dbe);
  jdiv(&mom, &x, u);
  jscale(&mom, &mom, b->mu * b->L_over_l);
  jadd(&mom, &mom, &my);
  jscale(&x, &dpsi_s, b->mys);
  jsub(&mom, &mom, &x);
  jmul(&mom, &mom, &u2);
  jscale(&mom, &mom, b->R1);
  jmul(&x, &o->gdd, &sth);
  jmul(&y, &gdt, &cth);
  jadd(&x, &x, &y);
  jadd(&o->pdd, &x, &mom);
}

/* w from y with psi' given, n active w-directions, nothing seeded. */
static void w_values(const double *y, double dpsi, int n, jet w[NW]) {
  for (int i = 0; i < W_DPS; i++)
    jconst(&w[i], y[i], n);
  jconst(&w[W_DPS], dpsi, n);
}

/* Everything at y: psi', the flow derivative of w, and the last pass of
 * core() (seeded with that derivative along t, so that o.dbe.t = beta''),
 * with want_gradients also the gradients in w (o.*.g, o.dbe.gt). */
typedef struct eval {
  double dpsi;
  double wdot[NW]; /* theta', theta'', gamma', gamma'', beta', psi'' */
  core_out o;
} eval;

static int evaluate(const cylstab_model *m, double nu, const double *y,
                    int want_gradients, eval *e) {
  if (!(nu > 0.0))
    return CYLSTAB_ERR_INPUT;
  /* pass 1 at psi' = 0 with t along psi': every output of core() is
   * affine in psi', out(psi') = out.v + psi' out.t, so this pass gives
   * psi' from beta'(w) = y[5] and the accelerations there */
  jet w[NW];
  core_out o;
  core_pre pc;
  core_prepare(m, y[CYLSTAB_THETA], y[CYLSTAB_GAMMA], y[CYLSTAB_BETA], &pc);
  w_values(y, 0.0, 0, w);
  w[W_DPS].t = 1.0;
  core(m, nu, w, &pc, &o);
  double dpsi = (y[CYLSTAB_DBETA] - o.dbe.v) / o.dbe.t;
  e->dpsi = dpsi;
  e->wdot[W_TH] = y[CYLSTAB_DTHETA];
  e->wdot[W_DTH] = o.tdd.v + dpsi * o.tdd.t;
  e->wdot[W_GA] = y[CYLSTAB_DGAMMA];
  e->wdot[W_DGA] = o.gdd.v + dpsi * o.gdd.t;
  e->wdot[W_BE] = y[CYLSTAB_DBETA];
  e->wdot[W_DPS] = o.pdd.v + dpsi * o.pdd.t;
  int n = want_gradients ? NW : 0;
  if (want_gradients) {
    /* pass 2: gradients in w of the accelerations and of beta' */
    w_values(y, dpsi, n, w);
    for (int i = 0; i < NW; i++)
      w[i].g[i] = 1.0;
    core(m, nu, w, &pc, &o);
  }
  /* pass 3: d/dtau along the flow, w' = wdot (and its gradient, from
   * pass 2, when the Jacobian is wanted) */
  w_values(y, dpsi, n, w);
  for (int i = 0; i < NW; i++)
    w[i].t = e->wdot[i];
  if (want_gradients) {
    for (int i = 0; i < NW; i++)
      w[i].g[i] = 1.0;
    w[W_TH].gt[W_DTH] = 1.0;
    w[W_GA].gt[W_DGA] = 1.0;
    memcpy(w[W_DTH].gt, o.tdd.g, sizeof o.tdd.g);
    memcpy(w[W_DGA].gt, o.gdd.g, sizeof o.gdd.g);
    memcpy(w[W_BE].gt, o.dbe.g, sizeof o.dbe.g);
    memcpy(w[W_DPS].gt, o.pdd.g, sizeof o.pdd.g);
  }
  core(m, nu, w, &pc, &e->o);
  double sum = dpsi + e->o.dbe.t;
  for (int i = 0; i < NW; i++)
    sum += e->wdot[i];
  return isfinite(sum) ? CYLSTAB_OK : CYLSTAB_ERR_RHS;
}

int cylstab_model_large_rhs(double t, const double *y, double nu, double *f,
                            void *user) {
  (void)t;
  const cylstab_model *m = user;
  eval e;
  if (evaluate(m, nu, y, 0, &e) != CYLSTAB_OK)
    return 1;
  f[CYLSTAB_THETA] = y[CYLSTAB_DTHETA];
  f[CYLSTAB_DTHETA] = e.wdot[W_DTH];
  f[CYLSTAB_GAMMA] = y[CYLSTAB_DGAMMA];
  f[CYLSTAB_DGAMMA] = e.wdot[W_DGA];
  f[CYLSTAB_BETA] = y[CYLSTAB_DBETA];
  f[CYLSTAB_DBETA] = e.o.dbe.t;
  return 0;
}

int cylstab_model_large_jac(double t, const double *y, double nu, double *jac,
                            void *user) {
  (void)t;
  const cylstab_model *m = user;
  eval e;
  if (evaluate(m, nu, y, 1, &e) != CYLSTAB_OK)
    return 1;
  const core_out *o = &e.o;
  /* df/dw, rows f = (theta', theta'', gamma', gamma'', beta', beta'') */
  double fw[NW][NW];
  memset(fw, 0, sizeof fw);
  fw[0][W_DTH] = 1.0;
  fw[2][W_DGA] = 1.0;
  for (int j = 0; j < NW; j++) {
    fw[1][j] = o->tdd.g[j];
    fw[3][j] = o->gdd.g[j];
    fw[4][j] = o->dbe.g[j];
    fw[5][j] = o->dbe.gt[j];
  }
  /* dw/dy: identity but for psi'(y), from beta'(w) = y[5] */
  double b5 = o->dbe.g[W_DPS];
  double dpsi_dy[NW];
  for (int j = 0; j < NW - 1; j++)
    dpsi_dy[j] = -o->dbe.g[j] / b5;
  dpsi_dy[NW - 1] = 1.0 / b5;
  const int n = NW;
  double sum = 0.0;
  for (int i = 0; i < NW; i++)
    for (int j = 0; j < NW; j++) {
      double v = fw[i][W_DPS] * dpsi_dy[j];
      if (j < NW - 1)
        v += fw[i][j];
      jac[i + j * n] = v;
      sum += v;
    }
  return isfinite(sum) ? 0 : 1;
}

int cylstab_model_large_kinematics(const cylstab_model *model, double nu,
                                   const double y[CYLSTAB_NSTATE],
                                   cylstab_model_large_kin *kin) {
  eval e;
  int st = evaluate(model, nu, y, 0, &e);
  if (st != CYLSTAB_OK)
    return st;
  const core_out *o = &e.o;
  kin->beta = y[CYLSTAB_BETA];
  kin->dbeta = y[CYLSTAB_DBETA];
  kin->eps = atan2(o->N.v, o->D.v);
  kin->deps = o->deps.v;
  kin->psi = kin->beta + kin->eps;
  kin->dpsi = e.dpsi;
  kin->ddpsi = e.wdot[W_DPS];
  kin->u = o->u.v;
  kin->alpha = asin(nu * sin(y[CYLSTAB_THETA]) / o->u.v);
  kin->wy = o->wy.v;
  return isfinite(kin->psi + kin->alpha) ? CYLSTAB_OK : CYLSTAB_ERR_RHS;
}

int cylstab_model_large_from_euler(const cylstab_model *model, double nu,
                                   const double q[CYLSTAB_NSTATE],
                                   double y[CYLSTAB_NSTATE]) {
  if (!(nu > 0.0))
    return CYLSTAB_ERR_INPUT;
  double th = q[0], dth = q[1], dga = q[3];
  double eps = atan2(dga * cos(th), nu * cos(th) + dth);
  jet w[NW];
  double ys[NW] = {q[0], q[1], q[2], q[3], q[4] - eps, 0.0};
  w_values(ys, q[5], 0, w);
  core_out o;
  core_pre pc;
  core_prepare(model, ys[W_TH], ys[W_GA], ys[W_BE], &pc);
  core(model, nu, w, &pc, &o);
  memcpy(y, ys, sizeof ys);
  y[CYLSTAB_DBETA] = o.dbe.v;
  double sum = 0.0;
  for (int i = 0; i < NW; i++)
    sum += y[i];
  return isfinite(sum) ? CYLSTAB_OK : CYLSTAB_ERR_RHS;
}

int cylstab_model_large_body_rates(const cylstab_model *model, double nu,
                                   const double y[CYLSTAB_NSTATE],
                                   double w[3]) {
  cylstab_model_large_kin kin;
  int st = cylstab_model_large_kinematics(model, nu, y, &kin);
  if (st != CYLSTAB_OK)
    return st;
  double th = y[CYLSTAB_THETA], dth = y[CYLSTAB_DTHETA];
  double dga = y[CYLSTAB_DGAMMA];
  double w0 = model->derived.w0;
  double sp = sin(kin.psi), cp = cos(kin.psi);
  w[0] = w0 * (dga * cp * cos(th) - dth * sp);
  w[1] = w0 * kin.wy;
  w[2] = w0 * (dth * cp + dga * sp * cos(th));
  return CYLSTAB_OK;
}

double cylstab_model_large_trivial_theta(const cylstab_model *model,
                                         double nu) {
  double c[3];
  cylstab_aero_coeffs(&model->aero, 0.0, c);
  return atan(-model->R * nu * nu * c[CYLSTAB_AERO_CXA]);
}

void cylstab_model_large_trivial_state(const cylstab_model *model, double nu,
                                       double y[CYLSTAB_NSTATE]) {
  memset(y, 0, CYLSTAB_NSTATE * sizeof *y);
  y[CYLSTAB_THETA] = cylstab_model_large_trivial_theta(model, nu);
}
