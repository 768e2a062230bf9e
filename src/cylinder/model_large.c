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
 * along the flow. The right-hand side runs core() twice in duals (value
 * and one derivative): at psi' = 0 with the psi' direction seeded (psi'
 * and the accelerations, by the affinity), then with the flow direction
 * seeded (beta''). The Jacobian adds two passes in jets: with the
 * gradients seeded, then with the flow direction and its gradient.
 *
 * The coordinates are singular where beta is undefined: rho = 0, the
 * centre moving along the cable relative to the air (gamma' cos theta = 0
 * and nu cos theta + theta' = 0); and at cos theta = 0 (Euler angles).
 *
 * Derivatives are exact, by forward-mode automatic differentiation
 * (truncated Taylor arithmetic, Griewank & Walther, "Evaluating
 * Derivatives", 2nd ed., SIAM 2008, ch. 3 and 13): for the Jacobian every
 * quantity of core() is a `jet` carrying its value, its derivative along
 * the flow (t), its gradient in w (g) and the gradient of its flow
 * derivative (gt). beta'' is then the t-part of beta'(w), and the
 * Jacobian of beta'' the gt-part. The right-hand side needs the t-part
 * only: a `dual`, the same operations on two numbers instead of fourteen
 * (4760 -> see docs/large-angle-model.md for the cost per call). The
 * equations themselves are one text, model_large_core.inc, compiled for
 * both kinds of number.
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
  double v;      /* value */
  double t;      /* derivative along one seeded direction (d/dtau along
                    the flow, see evaluate_jet()) */
  double g[NW];  /* d/dw_i */
  double gt[NW]; /* d/dw_i of t */
} jet;

/* The operations write *r; r may be one of the operands (each reads its
 * operands' components before writing the same components of r). */

static inline void jone(jet *r) {
  memset(r, 0, sizeof *r);
  r->v = 1.0;
}

static inline void jadd(jet *r, const jet *a, const jet *b) {
  r->v = a->v + b->v;
  r->t = a->t + b->t;
  for (int i = 0; i < NW; i++) {
    r->g[i] = a->g[i] + b->g[i];
    r->gt[i] = a->gt[i] + b->gt[i];
  }
}

static inline void jsub(jet *r, const jet *a, const jet *b) {
  r->v = a->v - b->v;
  r->t = a->t - b->t;
  for (int i = 0; i < NW; i++) {
    r->g[i] = a->g[i] - b->g[i];
    r->gt[i] = a->gt[i] - b->gt[i];
  }
}

static inline void jscale(jet *r, const jet *a, double c) {
  r->v = c * a->v;
  r->t = c * a->t;
  for (int i = 0; i < NW; i++) {
    r->g[i] = c * a->g[i];
    r->gt[i] = c * a->gt[i];
  }
}

static inline void jmul(jet *r, const jet *a, const jet *b) {
  double av = a->v, at = a->t, bv = b->v, bt = b->t;
  for (int i = 0; i < NW; i++) {
    double ag = a->g[i], agt = a->gt[i], bg = b->g[i], bgt = b->gt[i];
    r->g[i] = ag * bv + av * bg;
    r->gt[i] = agt * bv + ag * bt + at * bg + av * bgt;
  }
  r->v = av * bv;
  r->t = at * bv + av * bt;
}

/* f(a) from f(a.v), f'(a.v), f''(a.v) (the chain rule to the order kept:
 * d/dw_i of f'(a) a.t = f''(a) a.g_i a.t + f'(a) a.gt_i). */
static inline void jchain(jet *r, const jet *a, double f0, double f1,
                          double f2) {
  double at = a->t;
  for (int i = 0; i < NW; i++) {
    double ag = a->g[i];
    r->g[i] = f1 * ag;
    r->gt[i] = f2 * ag * at + f1 * a->gt[i];
  }
  r->v = f0;
  r->t = f1 * at;
}

static inline void jsqrt(jet *r, const jet *a) {
  double s = sqrt(a->v);
  jchain(r, a, s, 0.5 / s, -0.25 / (s * a->v));
}

static inline void jdiv(jet *r, const jet *a, const jet *b) {
  double q = 1.0 / b->v;
  jet rb;
  jchain(&rb, b, q, -q * q, 2.0 * q * q * q);
  jmul(r, a, &rb);
}

/* The same arithmetic on (value, one directional derivative) pairs: the
 * v and t parts of the jet operations above, operation for operation (so
 * the two kinds of number give the same values and t-parts to the last
 * bit). The right-hand side needs no more: its passes seed one direction
 * each. */
typedef struct dual {
  double v, t;
} dual;

static inline void done(dual *r) {
  r->v = 1.0;
  r->t = 0.0;
}

static inline void dadd(dual *r, const dual *a, const dual *b) {
  r->v = a->v + b->v;
  r->t = a->t + b->t;
}

static inline void dsub(dual *r, const dual *a, const dual *b) {
  r->v = a->v - b->v;
  r->t = a->t - b->t;
}

static inline void dscale(dual *r, const dual *a, double c) {
  r->v = c * a->v;
  r->t = c * a->t;
}

static inline void dmul(dual *r, const dual *a, const dual *b) {
  double av = a->v, at = a->t, bv = b->v, bt = b->t;
  r->v = av * bv;
  r->t = at * bv + av * bt;
}

/* f2 is that of jchain's signature, unused at this order */
static inline void dchain(dual *r, const dual *a, double f0, double f1,
                          double f2) {
  (void)f2;
  r->t = f1 * a->t;
  r->v = f0;
}

static inline void dsqrt(dual *r, const dual *a) {
  double s = sqrt(a->v);
  dchain(r, a, s, 0.5 / s, 0.0);
}

static inline void ddiv(dual *r, const dual *a, const dual *b) {
  double q = 1.0 / b->v;
  dual rb;
  dchain(&rb, b, q, -q * q, 0.0);
  dmul(r, a, &rb);
}

/* What core() computes at w, in either kind of number. */
#define CORE_OUT_FIELDS(T)                                                     \
  T tdd, gdd, dbe, pdd; /* theta'', gamma'', beta', psi'' */                   \
  T N, D;               /* gamma' cos theta, nu cos theta + theta' */          \
  T deps, u, wy;        /* eps', relative speed, body yaw rate */
typedef struct core_out_jet {
  CORE_OUT_FIELDS(jet)
} core_out_jet;
typedef struct core_out_dual {
  CORE_OUT_FIELDS(dual)
} core_out_dual;
#undef CORE_OUT_FIELDS

/* What every pass of core() at the same state shares: the aerodynamic
 * tables and their derivatives at beta (to the order the passes use: 1
 * for duals, 2 for jets), and the sines and cosines of theta, gamma, beta
 * (the passes differ in the seeded derivatives only). */
typedef struct core_pre {
  double d[3][CYLSTAB_AERO_MAX_ORDER + 1];
  double sth, cth, sga, cga, sbe, cbe;
} core_pre;

static void core_prepare(const cylstab_model *m, double th, double ga,
                         double be, int order, core_pre *pc) {
  if (order > 1) {
    cylstab_aero_eval(&m->aero, be, order, pc->d);
  } else {
    double v[3], d1[3];
    cylstab_aero_eval1(&m->aero, be, v, d1);
    for (int c = 0; c < 3; c++) {
      pc->d[c][0] = v[c];
      pc->d[c][1] = d1[c];
      pc->d[c][2] = 0.0;
    }
  }
  pc->sth = sin(th);
  pc->cth = cos(th);
  pc->sga = sin(ga);
  pc->cga = cos(ga);
  pc->sbe = sin(be);
  pc->cbe = cos(be);
}

#define T jet
#define T_OUT core_out_jet
#define CORE_NAME core_jet
#define CORE_INLINE
#define OP(name) j##name
#include "model_large_core.inc"
#undef T
#undef T_OUT
#undef CORE_NAME
#undef CORE_INLINE
#undef OP

#define T dual
#define T_OUT core_out_dual
#define CORE_NAME core_dual
/* inlined at both calls, so that the compiler drops what a pass does not
 * use (the flow pass needs beta'' only) */
#if defined(__GNUC__)
#define CORE_INLINE inline __attribute__((always_inline))
#else
#define CORE_INLINE inline
#endif
#define OP(name) d##name
#include "model_large_core.inc"
#undef T
#undef T_OUT
#undef CORE_NAME
#undef CORE_INLINE
#undef OP

/* w from y with psi' given, nothing seeded. */
static void w_dual(const double *y, double dpsi, dual w[NW]) {
  for (int i = 0; i < W_DPS; i++) {
    w[i].v = y[i];
    w[i].t = 0.0;
  }
  w[W_DPS].v = dpsi;
  w[W_DPS].t = 0.0;
}

/* Everything at y: psi', the flow derivative of w, and the last pass of
 * core() (seeded with that derivative along t, so that o.dbe.t = beta'').
 * pc: core_prepare at y (order 1 suffices). */
typedef struct eval {
  double dpsi;
  double wdot[NW]; /* theta', theta'', gamma', gamma'', beta', psi'' */
  core_out_dual o;
} eval;

static int evaluate(const cylstab_model *m, double nu, const double *y,
                    const core_pre *pc, eval *e) {
  if (!(nu > 0.0))
    return CYLSTAB_ERR_INPUT;
  /* pass 1 at psi' = 0 with t along psi': every output of core() is
   * affine in psi', out(psi') = out.v + psi' out.t, so this pass gives
   * psi' from beta'(w) = y[5] and the accelerations there */
  dual w[NW];
  core_out_dual o;
  w_dual(y, 0.0, w);
  w[W_DPS].t = 1.0;
  core_dual(m, nu, w, pc, &o);
  double dpsi = (y[CYLSTAB_DBETA] - o.dbe.v) / o.dbe.t;
  e->dpsi = dpsi;
  e->wdot[W_TH] = y[CYLSTAB_DTHETA];
  e->wdot[W_DTH] = o.tdd.v + dpsi * o.tdd.t;
  e->wdot[W_GA] = y[CYLSTAB_DGAMMA];
  e->wdot[W_DGA] = o.gdd.v + dpsi * o.gdd.t;
  e->wdot[W_BE] = y[CYLSTAB_DBETA];
  e->wdot[W_DPS] = o.pdd.v + dpsi * o.pdd.t;
  /* pass 2: d/dtau along the flow, w' = wdot */
  w_dual(y, dpsi, w);
  for (int i = 0; i < NW; i++)
    w[i].t = e->wdot[i];
  core_dual(m, nu, w, pc, &e->o);
  double sum = dpsi + e->o.dbe.t;
  for (int i = 0; i < NW; i++)
    sum += e->wdot[i];
  return isfinite(sum) ? CYLSTAB_OK : CYLSTAB_ERR_RHS;
}

static int evaluate_at(const cylstab_model *m, double nu, const double *y,
                       eval *e) {
  core_pre pc;
  core_prepare(m, y[CYLSTAB_THETA], y[CYLSTAB_GAMMA], y[CYLSTAB_BETA], 1, &pc);
  return evaluate(m, nu, y, &pc, e);
}

/* w from y with psi' given, every w-direction active, nothing seeded
 * but the identity gradient. */
static void w_jet(const double *y, double dpsi, jet w[NW]) {
  memset(w, 0, NW * sizeof *w);
  for (int i = 0; i < W_DPS; i++)
    w[i].v = y[i];
  w[W_DPS].v = dpsi;
  for (int i = 0; i < NW; i++)
    w[i].g[i] = 1.0;
}

/* The Jacobian's passes after evaluate(): the gradients in w of the
 * accelerations and of beta' (o2), then the flow derivative with its
 * gradient (o3: o3.dbe.gt is the gradient of beta''). pc: core_prepare at
 * y to order 2. */
static void evaluate_jet(const cylstab_model *m, double nu, const double *y,
                         const eval *e, const core_pre *pc, core_out_jet *o3) {
  jet w[NW];
  core_out_jet o2;
  w_jet(y, e->dpsi, w);
  core_jet(m, nu, w, pc, &o2);
  w_jet(y, e->dpsi, w);
  for (int i = 0; i < NW; i++)
    w[i].t = e->wdot[i];
  w[W_TH].gt[W_DTH] = 1.0;
  w[W_GA].gt[W_DGA] = 1.0;
  memcpy(w[W_DTH].gt, o2.tdd.g, sizeof o2.tdd.g);
  memcpy(w[W_DGA].gt, o2.gdd.g, sizeof o2.gdd.g);
  memcpy(w[W_BE].gt, o2.dbe.g, sizeof o2.dbe.g);
  memcpy(w[W_DPS].gt, o2.pdd.g, sizeof o2.pdd.g);
  core_jet(m, nu, w, pc, o3);
}

int cylstab_model_large_rhs(double t, const double *y, double nu, double *f,
                            void *user) {
  (void)t;
  const cylstab_model *m = user;
  eval e;
  if (evaluate_at(m, nu, y, &e) != CYLSTAB_OK)
    return 1;
  f[CYLSTAB_THETA] = y[CYLSTAB_DTHETA];
  f[CYLSTAB_DTHETA] = e.wdot[W_DTH];
  f[CYLSTAB_GAMMA] = y[CYLSTAB_DGAMMA];
  f[CYLSTAB_DGAMMA] = e.wdot[W_DGA];
  f[CYLSTAB_BETA] = y[CYLSTAB_DBETA];
  f[CYLSTAB_DBETA] = e.o.dbe.t;
  return 0;
}

int cylstab_model_large_rhs_jac(double t, const double *y, double nu, double *f,
                                double *jac, void *user) {
  (void)t;
  const cylstab_model *m = user;
  core_pre pc;
  core_prepare(m, y[CYLSTAB_THETA], y[CYLSTAB_GAMMA], y[CYLSTAB_BETA], 2, &pc);
  eval e;
  if (evaluate(m, nu, y, &pc, &e) != CYLSTAB_OK)
    return 1;
  core_out_jet oj;
  evaluate_jet(m, nu, y, &e, &pc, &oj);
  const core_out_jet *o = &oj;
  if (f != NULL) {
    /* the flow pass in jets carries the right-hand side in its value and
     * t parts, the same operations as the duals' */
    f[CYLSTAB_THETA] = y[CYLSTAB_DTHETA];
    f[CYLSTAB_DTHETA] = e.wdot[W_DTH];
    f[CYLSTAB_GAMMA] = y[CYLSTAB_DGAMMA];
    f[CYLSTAB_DGAMMA] = e.wdot[W_DGA];
    f[CYLSTAB_BETA] = y[CYLSTAB_DBETA];
    f[CYLSTAB_DBETA] = o->dbe.t;
  }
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

int cylstab_model_large_jac(double t, const double *y, double nu, double *jac,
                            void *user) {
  return cylstab_model_large_rhs_jac(t, y, nu, NULL, jac, user);
}

int cylstab_model_large_kinematics(const cylstab_model *model, double nu,
                                   const double y[CYLSTAB_NSTATE],
                                   cylstab_model_large_kin *kin) {
  eval e;
  int st = evaluate_at(model, nu, y, &e);
  if (st != CYLSTAB_OK)
    return st;
  const core_out_dual *o = &e.o;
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
  dual w[NW];
  double ys[NW] = {q[0], q[1], q[2], q[3], q[4] - eps, 0.0};
  w_dual(ys, q[5], w);
  core_out_dual o;
  core_pre pc;
  core_prepare(model, ys[W_TH], ys[W_GA], ys[W_BE], 1, &pc);
  core_dual(model, nu, w, &pc, &o);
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
