/* The continuation driver of the two-parameter curves: options, the start,
 * pseudo-arclength steps with step control, detection and location of the
 * special points, the ends of a direction, the curve as plain data. The
 * defining systems are behind the curve_sys interface (curve_impl.h).
 *
 * The method is Keller's pseudo-arclength continuation as AUTO uses it
 * (E. Doedel, Lecture notes on numerical analysis of nonlinear equations,
 * and the AUTO-07p manual, ch. on two-parameter continuation): a predictor
 * along the unit tangent, a corrector on the defining system plus the
 * arclength row sum_k w_k t_k (z_k - z_pred,k) = 0 with weights that make
 * the state, the period and the parameters comparable, and test functions
 * evaluated at every point, a sign change located by secant steps on
 * corrected points (MatCont's scheme, Dhooge, Govaerts and Kuznetsov, ACM
 * TOMS 29 (2003)). The defining systems are the minimally augmented ones
 * of Govaerts (2000) rather than AUTO's fully extended ones: a scalar or
 * 2-vector condition in place of n or 2n eigenvector unknowns, which for a
 * cycle would each cost a monodromy to differentiate. */
#include "curve_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Step control, as in continuation.c: a correction of <= EASY_ITERS Newton
 * iterations grows ds by DS_GROW, one of >= HARD_ITERS shrinks it by
 * DS_SHRINK; a failed one halves it. */
#define DS_GROW 1.5
#define DS_SHRINK 0.7
#define EASY_ITERS 2
#define HARD_ITERS 6
/* A corrected point further than JUMP_FACTOR ds from its predictor is a
 * jump to another curve: refused like a failure. */
#define JUMP_FACTOR 2.0
/* Most secant/bisection evaluations locating one special point (the
 * bracket at least halves every second one: 2^-30 of a step is far below
 * any useful locate_tol). */
#define LOCATE_MAX 60
/* Points of a direction before "closed" is looked for. */
#define CLOSE_MIN_POINTS 2

const char *cylstab_curve_kind_name(int kind) {
  switch (kind) {
  case CYLSTAB_CURVE_HOPF:
    return "hopf";
  case CYLSTAB_CURVE_LPC:
    return "lpc";
  case CYLSTAB_CURVE_PD:
    return "pd";
  case CYLSTAB_CURVE_NS:
    return "ns";
  default:
    return "";
  }
}

const char *cylstab_curve_label_name(int label) {
  static const char *const names[] = {
      "",   "START", "EP", "MX", "fold", "BT",   "ZH",   "HH",  "GH",
      "R1", "R2",    "R3", "R4", "LPNS", "PDNS", "LPPD", "NSNS"};
  if (label < 0 || (size_t)label >= sizeof names / sizeof names[0])
    return "";
  return names[label];
}

const char *cylstab_curve_end_name(int end) {
  static const char *const names[] = {"",        "range",      "closed",
                                      "neutral", "max_points", "failure"};
  if (end < 0 || (size_t)end >= sizeof names / sizeof names[0])
    return "";
  return names[end];
}

void cylstab_curve_opts_default(double p_min, double p_max, double q_min,
                                double q_max, cylstab_curve_opts *out) {
  memset(out, 0, sizeof *out);
  /* the steps of continuation.c: a small fraction of an O(1) parameter
   * range, grown by the step control on easy corrections */
  out->ds = 0.02;
  out->ds_min = 1e-6;
  out->ds_max = 0.1;
  /* a bound on the work of one direction, far above the ~100 points of a
   * smooth curve across an O(1) box */
  out->max_points = 500;
  out->p_min = p_min;
  out->p_max = p_max;
  out->q_min = q_min;
  out->q_max = q_max;
  out->p_scale = 1.0;
  out->q_scale = 1.0;
  out->direction = 0;
  /* special points to 1e-8 in arclength, as continuation.c: two orders
   * above newton_tol's effect on the test functions */
  out->locate_tol = 1e-8;
  /* every equation to 1e-10: the shooting tolerance of periodic.h, two
   * orders above the integration noise at rtol 1e-12 */
  out->newton_tol = 1e-10;
  out->newton_max_iter = 20;
  /* a start found by a one-parameter scan (to 1e-8 or better) moves by
   * far less; a point that is not a bifurcation moves by O(1) */
  out->start_tol = 1e-3;
  /* closing passes the start within a fraction of the step (curvature
   * puts it O(ds^2) off the tangent line) */
  out->close_tol = 0.5;
  out->stop_at_neutral = 1;
  /* forward differences of a flow integrated to rtol 1e-12: the step
   * sqrt(1e-12) balances noise/h and h (each ~1e-6 relative); central
   * differences of a smooth Jacobian or right-hand side in p, q: 1e-5
   * balances h^2 and eps/h */
  out->fd_rel = 1e-6;
  out->fd_par_rel = 1e-5;
  /* NEWTON: on the closed-form NS case it needs 2.7 iterations per
   * correction where BROYDEN needs 3.6, and so takes the larger steps
   * (72 points against 203, 3.4 s against 7.9 s) */
  out->cycle_jac = CYLSTAB_CURVE_JAC_NEWTON;
  /* the threshold of hopf.h */
  out->imag_min = 1e-8;
  out->l1_richardson = 1;
  cylstab_hopf_opts_default(&out->hopf);
  cylstab_periodic_opts_default(&out->shoot);
}

static int check_opts(const cylstab_curve_opts *o, cylstab_diag *diag) {
  if (!(o->ds_min > 0.0) || !(o->ds_min <= o->ds) || !(o->ds <= o->ds_max) ||
      !isfinite(o->ds_max))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "curve", 0,
                            "need 0 < ds_min <= ds <= ds_max < inf (got %g, "
                            "%g, %g)",
                            o->ds_min, o->ds, o->ds_max);
  if (!(o->p_min < o->p_max) || !(o->q_min < o->q_max))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "curve", 0,
                            "the box needs p_min < p_max and q_min < q_max "
                            "(got [%g, %g] x [%g, %g])",
                            o->p_min, o->p_max, o->q_min, o->q_max);
  if (o->max_points < 1 || !(o->locate_tol > 0.0) || !(o->newton_tol > 0.0) ||
      o->newton_max_iter < 1 || !(o->start_tol > 0.0) ||
      !(o->close_tol > 0.0) || !(o->fd_rel > 0.0) || !(o->fd_par_rel > 0.0) ||
      !(o->p_scale > 0.0) || !(o->q_scale > 0.0) || !isfinite(o->p_scale) ||
      !isfinite(o->q_scale) || !(o->imag_min > 0.0) || o->direction < -1 ||
      o->direction > 1 ||
      (o->cycle_jac != CYLSTAB_CURVE_JAC_NEWTON &&
       o->cycle_jac != CYLSTAB_CURVE_JAC_BROYDEN))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "curve", 0,
                            "need max_points >= 1, locate_tol, newton_tol, "
                            "start_tol, close_tol, fd_rel, fd_par_rel, "
                            "p_scale, q_scale, "
                            "imag_min > 0, newton_max_iter >= 1, direction "
                            "in {-1, 0, 1}, cycle_jac NEWTON or BROYDEN");
  return CYLSTAB_OK;
}

int curve_q_set(curve_q *c, double q, cylstab_diag *diag) {
  if (c->cur == q)
    return CYLSTAB_OK;
  if (!isfinite(q) || c->set_q(c->user, q) != 0) {
    c->cur = NAN;
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "set_q", 0,
                            "the problem refused q = %.17g", q);
  }
  c->cur = q;
  return CYLSTAB_OK;
}

/* ---- the run ------------------------------------------------------------ */

typedef struct pt_list {
  cylstab_curve_point *pts;
  size_t n, cap;
} pt_list;

struct cylstab_curve_run {
  curve_sys sys;
  int kind;
  cylstab_curve_opts opts;
  curve_q qc;
  double q_start;
  size_t nz;
  double *buf;
  double *z0, *t0, *g0; /* the start */
  double *z, *t, *g;    /* the base of the next step */
  double *zn, *tn, *gn; /* the new point */
  double *zl, *tl, *gl; /* location */
  double *zp, *w;
  double *za, *zb, *zi; /* location: the bracket's ends, the first iterate */
  cylstab_curve_point start_pt, last_pt, new_pt;
  pt_list dir[2]; /* 0: direction -1, 1: direction +1 */
  int run_dir[2]; /* which directions are to be run */
  int cur;        /* direction index being run; 2 when done */
  int dir_ready;  /* the current direction has been set up */
  double ds, s;
  size_t count;
  cylstab_curve st; /* ends and counters (no points) */
};

static int push(pt_list *l, const cylstab_curve_point *pt) {
  if (l->n == l->cap) {
    size_t nc = l->cap ? 2 * l->cap : 64;
    cylstab_curve_point *q = realloc(l->pts, nc * sizeof *q);
    if (q == NULL)
      return CYLSTAB_ERR_NOMEM;
    l->pts = q;
    l->cap = nc;
  }
  l->pts[l->n++] = *pt;
  return CYLSTAB_OK;
}

void cylstab_curve_run_free(cylstab_curve_run *r) {
  if (r == NULL)
    return;
  curve_q_set(&r->qc, r->q_start, NULL);
  if (r->sys.destroy != NULL)
    r->sys.destroy(r->sys.self);
  free(r->dir[0].pts);
  free(r->dir[1].pts);
  free(r->buf);
  free(r);
}

static double wnorm2(const double *w, const double *a, size_t n) {
  double s = 0.0;
  for (size_t k = 0; k < n; k++)
    s += w[k] * a[k] * a[k];
  return s;
}

static double wdist(const double *w, const double *a, const double *b,
                    size_t n) {
  double s = 0.0;
  for (size_t k = 0; k < n; k++)
    s += w[k] * (a[k] - b[k]) * (a[k] - b[k]);
  return sqrt(s);
}

/* Corrected point at distance s along (zb, tb) into (zo, to, go) and its
 * record; the record is filled only when pt != NULL. Newton starts from zi
 * (NULL: the predictor zb + s tb). */
static int corrected(cylstab_curve_run *r, const double *zb, const double *tb,
                     double s, const double *zi, int precise, double *zo,
                     double *to, double *go, cylstab_curve_point *pt,
                     long *iters, cylstab_diag *diag) {
  size_t nz = r->nz;
  for (size_t k = 0; k < nz; k++)
    r->zp[k] = zb[k] + s * tb[k];
  double res = 0.0;
  long it = 0;
  int st =
      r->sys.correct(r->sys.self, r->zp, zi, tb, r->w, zo, &it, &res, diag);
  r->st.solves++;
  r->st.newton_iters += it;
  *iters = it;
  if (st != CYLSTAB_OK)
    return st;
  double jump = wdist(r->w, zo, r->zp, nz);
  if (jump > JUMP_FACTOR * fabs(s))
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "curve", 0,
                            "the corrected point is %.3g away from its "
                            "predictor (step %.3g): jumping to another curve",
                            jump, s);
  st = r->sys.tangent(r->sys.self, zo, tb, r->w, precise, to, diag);
  if (st == CYLSTAB_OK)
    st = r->sys.tests(r->sys.self, zo, go, diag);
  if (st == CYLSTAB_OK && pt != NULL) {
    memset(pt, 0, sizeof *pt);
    st = r->sys.fill(r->sys.self, zo, pt, diag);
    pt->p = zo[r->sys.ip];
    pt->q = zo[r->sys.iq];
    pt->orbit.p = pt->p;
    double tn = sqrt(wnorm2(r->w, to, nz));
    pt->dp_ds = to[r->sys.ip] / tn;
    pt->dq_ds = to[r->sys.iq] / tn;
    pt->newton_iters = it;
    pt->residual = res;
    pt->located = 1;
    pt->n_tests = r->sys.ntest;
    for (size_t k = 0; k < r->sys.ntest; k++)
      pt->tests[k] = go[k];
  }
  return st;
}

/* An event to locate on the step: which function changes sign. */
enum { EV_SYS = 0, EV_FOLD, EV_EDGE };
typedef struct event {
  int kind;  /* EV_* */
  size_t k;  /* EV_SYS: test index; EV_EDGE: 0 p_min, 1 p_max, 2 q_min,
                3 q_max */
  int label; /* cylstab_curve_label */
  double s;  /* located arclength from the base */
  int keep;  /* 1: a point to insert */
  cylstab_curve_point pt;
} event;

static double edge_value(const cylstab_curve_run *r, size_t k,
                         const double *z) {
  double p = z[r->sys.ip], q = z[r->sys.iq];
  switch (k) {
  case 0:
    return p - r->opts.p_min;
  case 1:
    return r->opts.p_max - p;
  case 2:
    return q - r->opts.q_min;
  default:
    return r->opts.q_max - q;
  }
}

static double event_value(const cylstab_curve_run *r, const event *e,
                          const double *z, const double *t, const double *g) {
  if (e->kind == EV_SYS)
    return g[e->k];
  if (e->kind == EV_FOLD)
    return t[r->sys.iq];
  return edge_value(r, e->k, z);
}

/* Locate the zero of e's function on the step of length ds from the base
 * (values v0 at 0 and v1 at ds) by the Illinois method; the last
 * evaluation is the located point. On a Newton failure inside the step
 * the event is kept at the step's end (the new point), located = 0. Each
 * evaluation solves the equations of the step's predictor at sm (the
 * arclength row from the base) but starts Newton from the chord between
 * the corrected points at the bracket's ends, which lies O(h^2) from the
 * curve for a bracket of width h, where the predictor lies O(sm^2) off:
 * fewer iterations, the same solution. */
static int locate(cylstab_curve_run *r, event *e, double v0, double v1) {
  double a = 0.0, b = r->ds, va = v0, vb = v1;
  int side = 0, have = 0;
  size_t nz = r->nz;
  memcpy(r->za, r->z, nz * sizeof *r->za);
  memcpy(r->zb, r->zn, nz * sizeof *r->zb);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  for (int it = 0; it < LOCATE_MAX; it++) {
    if (have && fabs(b - a) < r->opts.locate_tol)
      break;
    double sm = (a * vb - b * va) / (vb - va);
    if (!(sm > fmin(a, b) && sm < fmax(a, b)))
      sm = 0.5 * (a + b);
    long iters = 0;
    double f = (sm - a) / (b - a);
    for (size_t k = 0; k < nz; k++)
      r->zi[k] = r->za[k] + f * (r->zb[k] - r->za[k]);
    /* the tangent is the fold's test function: precise there only */
    int st = corrected(r, r->z, r->t, sm, r->zi, e->kind == EV_FOLD, r->zl,
                       r->tl, r->gl, &e->pt, &iters, &d);
    if (st == CYLSTAB_ERR_NOMEM)
      return st;
    double v = st == CYLSTAB_OK ? event_value(r, e, r->zl, r->tl, r->gl) : NAN;
    if (st != CYLSTAB_OK || !isfinite(v)) {
      e->pt = r->new_pt;
      e->pt.located = 0;
      e->s = r->ds;
      snprintf(e->pt.note, sizeof e->pt.note, "not located: %.180s",
               st != CYLSTAB_OK ? d.message
                                : "the test function is undefined inside "
                                  "the step");
      e->keep = 1;
      return CYLSTAB_OK;
    }
    e->s = sm;
    have = 1;
    if (v == 0.0)
      break;
    if ((v < 0.0) == (va < 0.0)) {
      a = sm;
      va = v;
      memcpy(r->za, r->zl, nz * sizeof *r->za);
      if (side == -1)
        vb *= 0.5;
      side = -1;
    } else {
      b = sm;
      vb = v;
      memcpy(r->zb, r->zl, nz * sizeof *r->zb);
      if (side == 1)
        va *= 0.5;
      side = 1;
    }
  }
  e->keep = 1;
  double vl = event_value(r, e, r->zl, r->tl, r->gl);
  /* a root, not a pole (a test function through infinity changes sign
   * too), and for system tests the system's own check (a neutral saddle
   * zeroes the double-Hopf product like a double Hopf point) */
  if (e->kind == EV_SYS &&
      (!(fabs(vl) <= fmax(fabs(v0), fabs(v1))) ||
       (r->sys.genuine != NULL && !r->sys.genuine(r->sys.self, e->k))))
    e->keep = 0;
  return CYLSTAB_OK;
}

static void end_direction(cylstab_curve_run *r, int end, int status,
                          const char *reason) {
  int k = r->cur;
  r->st.end[k] = end;
  r->st.end_status[k] = status;
  snprintf(r->st.end_reason[k], sizeof r->st.end_reason[k], "%s", reason);
  pt_list *l = &r->dir[k];
  if ((end == CYLSTAB_CURVE_END_FAILURE ||
       end == CYLSTAB_CURVE_END_MAX_POINTS) &&
      l->n > 0 && l->pts[l->n - 1].label == CYLSTAB_CL_REGULAR)
    l->pts[l->n - 1].label = CYLSTAB_CL_MX;
  r->cur++;
  while (r->cur < 2 && !r->run_dir[r->cur])
    r->cur++;
  r->dir_ready = 0;
}

static int setup_direction(cylstab_curve_run *r, cylstab_diag *diag) {
  double sg = r->cur == 0 ? -1.0 : 1.0;
  memcpy(r->z, r->z0, r->nz * sizeof *r->z);
  memcpy(r->g, r->g0, r->sys.ntest * sizeof *r->g);
  for (size_t k = 0; k < r->nz; k++)
    r->t[k] = sg * r->t0[k];
  r->ds = r->opts.ds;
  r->s = 0.0;
  r->count = 0;
  r->last_pt = r->start_pt;
  /* the references of the start (the other direction moved them) */
  r->sys.rewind(r->sys.self);
  int st = r->sys.accept(r->sys.self, r->z, diag);
  if (st != CYLSTAB_OK)
    return st;
  r->dir_ready = 1;
  return CYLSTAB_OK;
}

static int is_neutral(const cylstab_curve_run *r, int label) {
  if (!r->opts.stop_at_neutral)
    return 0;
  return (r->kind == CYLSTAB_CURVE_HOPF && label == CYLSTAB_CL_BT) ||
         (r->kind == CYLSTAB_CURVE_NS &&
          (label == CYLSTAB_CL_R1 || label == CYLSTAB_CL_R2));
}

#define MAX_EVENTS (CYLSTAB_CURVE_MAX_TESTS + 5)

int cylstab_curve_iterate(cylstab_curve_run *r, cylstab_diag *diag) {
  if (r->cur >= 2)
    return CYLSTAB_OK;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  char reason[512];
  if (!r->dir_ready) {
    int st = setup_direction(r, &d);
    if (st == CYLSTAB_ERR_NOMEM)
      return cylstab_diag_set(diag, st, "curve", 0, "out of memory");
    if (st != CYLSTAB_OK) {
      snprintf(reason, sizeof reason,
               "could not restart from the start (%s, %s) = (%.10g, %.10g): "
               "%s",
               PN(&r->opts), QN(&r->opts), r->z0[r->sys.ip], r->z0[r->sys.iq],
               d.message);
      end_direction(r, CYLSTAB_CURVE_END_FAILURE, st, reason);
      return CYLSTAB_OK;
    }
  }
  const cylstab_curve_opts *op = &r->opts;
  size_t nz = r->nz, ip = r->sys.ip, iq = r->sys.iq;
  pt_list *l = &r->dir[r->cur];
  if (r->count >= op->max_points) {
    snprintf(reason, sizeof reason,
             "stopped after max_points = %zu points at (%s, %s) = (%.10g, "
             "%.10g)",
             op->max_points, PN(op), QN(op), r->z[ip], r->z[iq]);
    end_direction(r, CYLSTAB_CURVE_END_MAX_POINTS, CYLSTAB_NOT_CONVERGED,
                  reason);
    return CYLSTAB_OK;
  }
  r->sys.weights(r->sys.self, r->z, r->w);
  long iters = 0;
  int st = corrected(r, r->z, r->t, r->ds, NULL, 0, r->zn, r->tn, r->gn,
                     &r->new_pt, &iters, &d);
  if (st == CYLSTAB_ERR_NOMEM)
    return cylstab_diag_set(diag, st, "curve", 0, "out of memory");
  if (st != CYLSTAB_OK) {
    r->st.failed_steps++;
    r->ds *= 0.5;
    if (r->ds < op->ds_min) {
      snprintf(reason, sizeof reason,
               "step size below ds_min = %.3g after Newton failures at (%s, "
               "%s) = (%.10g, %.10g): %s",
               op->ds_min, PN(op), QN(op), r->z[ip], r->z[iq], d.message);
      end_direction(r, CYLSTAB_CURVE_END_FAILURE, st, reason);
    }
    return CYLSTAB_OK;
  }
  r->st.corrections++;
  r->new_pt.s = r->s + r->ds;
  /* events on the step */
  event ev[MAX_EVENTS];
  size_t ne = 0;
  for (size_t k = 0; k < r->sys.ntest; k++) {
    double a = r->g[k], b = r->gn[k];
    if (isfinite(a) && isfinite(b) && (a < 0.0) != (b < 0.0)) {
      ev[ne].kind = EV_SYS;
      ev[ne].k = k;
      ev[ne].label = r->sys.test_label[k];
      ne++;
    }
  }
  if ((r->t[iq] < 0.0) != (r->tn[iq] < 0.0)) {
    ev[ne].kind = EV_FOLD;
    ev[ne].k = 0;
    ev[ne].label = CYLSTAB_CL_FOLD;
    ne++;
  }
  int crossed = 0;
  for (size_t k = 0; k < 4; k++)
    if (edge_value(r, k, r->zn) < 0.0) {
      ev[ne].kind = EV_EDGE;
      ev[ne].k = k;
      ev[ne].label = CYLSTAB_CL_EP;
      ne++;
      crossed = 1;
    }
  for (size_t e = 0; e < ne; e++) {
    double v0 = event_value(r, &ev[e], r->z, r->t, r->g);
    double v1 = event_value(r, &ev[e], r->zn, r->tn, r->gn);
    st = locate(r, &ev[e], v0, v1);
    if (st != CYLSTAB_OK)
      return cylstab_diag_set(diag, st, "curve", 0, "out of memory");
    ev[e].pt.label = ev[e].label;
    ev[e].pt.s = r->s + ev[e].s;
  }
  /* in the order of the curve */
  for (size_t i = 1; i < ne; i++)
    for (size_t j = i; j > 0 && ev[j - 1].s > ev[j].s; j--) {
      event t = ev[j];
      ev[j] = ev[j - 1];
      ev[j - 1] = t;
    }
  /* where this step ends the direction, if it does */
  double s_end = HUGE_VAL;
  int end = CYLSTAB_CURVE_END_NONE;
  for (size_t e = 0; e < ne; e++)
    if (ev[e].keep && (ev[e].kind == EV_EDGE || is_neutral(r, ev[e].label)) &&
        ev[e].s < s_end) {
      s_end = ev[e].s;
      end = ev[e].kind == EV_EDGE ? CYLSTAB_CURVE_END_RANGE
                                  : CYLSTAB_CURVE_END_NEUTRAL;
    }
  if (crossed && end != CYLSTAB_CURVE_END_RANGE &&
      end != CYLSTAB_CURVE_END_NEUTRAL) {
    s_end = r->ds; /* an edge that could not be located: end here */
    end = CYLSTAB_CURVE_END_RANGE;
  }
  /* closed: the start lies on this step (in the components the system
   * compares), and the curve arrives there travelling the way it left it
   * in this direction (the start's tangent, signed as setup_direction
   * does). A curve that turns back (round a cusp, onto the other fold of
   * a pair, or retracing itself from a degenerate end) can pass near the
   * start in these few components the other way; that is not a closed
   * curve. */
  if (r->count + 1 >= CLOSE_MIN_POINTS) {
    const unsigned char *mk = r->sys.close_mask;
    double sg = r->cur == 0 ? -1.0 : 1.0;
    double tt = 0.0, td = 0.0, dd = 0.0, t0t = 0.0;
    for (size_t k = 0; k < nz; k++) {
      if (mk != NULL && !mk[k])
        continue;
      double dk = r->z0[k] - r->z[k];
      tt += r->w[k] * r->t[k] * r->t[k];
      td += r->w[k] * r->t[k] * dk;
      dd += r->w[k] * dk * dk;
      t0t += r->w[k] * sg * r->t0[k] * r->t[k];
    }
    double tl = sqrt(tt), proj = tl > 0.0 ? td / tl : 0.0;
    double step = r->ds * tl;
    double perp = sqrt(fmax(0.0, dd - proj * proj));
    if (proj > 0.0 && proj <= step && perp <= op->close_tol * step &&
        t0t > 0.0 && proj / tl < s_end) {
      s_end = proj / tl;
      end = CYLSTAB_CURVE_END_CLOSED;
    }
  }
  size_t kept = 0;
  for (size_t e = 0; e < ne; e++) {
    if (!ev[e].keep || ev[e].s > s_end)
      continue;
    if (end == CYLSTAB_CURVE_END_CLOSED && ev[e].s == s_end)
      continue;
    if ((st = push(l, &ev[e].pt)) != CYLSTAB_OK)
      return cylstab_diag_set(diag, st, "curve", 0, "out of memory");
    kept++;
    r->last_pt = ev[e].pt;
    if (ev[e].s == s_end && end != CYLSTAB_CURVE_END_NONE &&
        end != CYLSTAB_CURVE_END_CLOSED)
      break; /* the point that ends the direction */
  }
  r->st.n_special += kept;
  if (end != CYLSTAB_CURVE_END_NONE) {
    const cylstab_curve_point *lp = &r->last_pt;
    if (end == CYLSTAB_CURVE_END_RANGE)
      snprintf(reason, sizeof reason,
               "left the box at (%s, %s) = (%.10g, %.10g)%s", PN(&r->opts),
               QN(&r->opts), lp->p, lp->q,
               lp->located ? "" : " (the crossing not located)");
    else if (end == CYLSTAB_CURVE_END_NEUTRAL)
      snprintf(reason, sizeof reason,
               "reached %s at (%s, %s) = (%.10g, %.10g): past it the curve "
               "goes on as neutral saddles (no bifurcation of the orbit), "
               "not followed",
               cylstab_curve_label_name(lp->label), PN(&r->opts), QN(&r->opts),
               lp->p, lp->q);
    else
      snprintf(reason, sizeof reason,
               "closed: back at the start (%s, %s) = (%.10g, %.10g) after s "
               "= %.6g",
               PN(&r->opts), QN(&r->opts), r->z0[ip], r->z0[iq], r->s + s_end);
    end_direction(r, end, CYLSTAB_OK, reason);
    if (end == CYLSTAB_CURVE_END_CLOSED && r->cur < 2) {
      /* the whole curve is done: the other direction is not run */
      r->st.end[r->cur] = CYLSTAB_CURVE_END_NONE;
      snprintf(r->st.end_reason[r->cur], sizeof r->st.end_reason[r->cur],
               "not run: the curve closed");
      r->cur = 2;
    }
    return CYLSTAB_OK;
  }
  if ((st = push(l, &r->new_pt)) != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "curve", 0, "out of memory");
  r->last_pt = r->new_pt;
  st = r->sys.accept(r->sys.self, r->zn, &d);
  if (st != CYLSTAB_OK) {
    snprintf(reason, sizeof reason,
             "could not take (%s, %s) = (%.10g, %.10g) as the base of the "
             "next step: %s",
             PN(&r->opts), QN(&r->opts), r->zn[ip], r->zn[iq], d.message);
    end_direction(r, CYLSTAB_CURVE_END_FAILURE, st, reason);
    return CYLSTAB_OK;
  }
  memcpy(r->z, r->zn, nz * sizeof *r->z);
  memcpy(r->t, r->tn, nz * sizeof *r->t);
  memcpy(r->g, r->gn, r->sys.ntest * sizeof *r->g);
  r->s += r->ds;
  r->count++;
  if (iters <= EASY_ITERS)
    r->ds = fmin(r->ds * DS_GROW, op->ds_max);
  else if (iters >= HARD_ITERS)
    r->ds = fmax(r->ds * DS_SHRINK, op->ds_min);
  return CYLSTAB_OK;
}

int cylstab_curve_test(const cylstab_curve_run *r) {
  return r->cur >= 2 ? CYLSTAB_OK : CYLSTAB_NOT_CONVERGED;
}

const cylstab_curve_point *cylstab_curve_last(const cylstab_curve_run *r) {
  return &r->last_pt;
}

void cylstab_curve_free(cylstab_curve *c) {
  if (c == NULL)
    return;
  free(c->pts);
  memset(c, 0, sizeof *c);
}

int cylstab_curve_finish(cylstab_curve_run *r, cylstab_curve *out,
                         cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  *out = r->st;
  out->pts = NULL;
  out->kind = r->kind;
  size_t nd = r->dir[0].n, nu = r->dir[1].n;
  out->cap = nd + nu + 1;
  out->pts = malloc(out->cap * sizeof *out->pts);
  if (out->pts == NULL) {
    memset(out, 0, sizeof *out);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "curve", 0,
                            "out of memory");
  }
  for (size_t i = 0; i < nd; i++)
    out->pts[out->n++] = r->dir[0].pts[nd - 1 - i];
  out->i_start = out->n;
  out->pts[out->n++] = r->start_pt;
  for (size_t i = 0; i < nu; i++)
    out->pts[out->n++] = r->dir[1].pts[i];
  /* arclength along the listing: the direction -1 negative */
  for (size_t i = 0; i < out->i_start; i++)
    out->pts[i].s = -out->pts[i].s;
  if (r->sys.stats != NULL)
    r->sys.stats(r->sys.self, out);
  curve_q_set(&r->qc, r->q_start, NULL);
  return CYLSTAB_OK;
}

/* ---- set ------------------------------------------------------------------
 */

static int run_alloc(cylstab_curve_run *r, cylstab_diag *diag) {
  size_t nz = r->sys.nz, nt = CYLSTAB_CURVE_MAX_TESTS;
  r->nz = nz;
  r->buf = calloc(17 * nz + 4 * nt, sizeof *r->buf);
  if (r->buf == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "curve", 0,
                            "out of memory");
  double *b = r->buf;
  r->z0 = b;
  r->t0 = (b += nz);
  r->z = (b += nz);
  r->t = (b += nz);
  r->zn = (b += nz);
  r->tn = (b += nz);
  r->zl = (b += nz);
  r->tl = (b += nz);
  r->zp = (b += nz);
  r->w = (b += nz);
  r->za = (b += nz);
  r->zb = (b += nz);
  r->zi = (b += nz);
  r->g0 = (b += nz);
  r->g = (b += nt);
  r->gn = (b += nt);
  r->gl = (b += nt);
  return CYLSTAB_OK;
}

/* Correct the start at fixed q, check it, its tangent (oriented along +q,
 * or +p when the curve starts parallel to the p axis), tests, record. */
static int start_run(cylstab_curve_run *r, const double *zs,
                     cylstab_diag *diag) {
  size_t nz = r->nz, ip = r->sys.ip, iq = r->sys.iq;
  double p0 = zs[ip];
  r->sys.weights(r->sys.self, zs, r->w);
  double *eq = r->tl;
  memset(eq, 0, nz * sizeof *eq);
  eq[iq] = 1.0;
  /* the arclength row w_q (q - q0) = 0 holds q */
  double res = 0.0;
  long it = 0;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st =
      r->sys.correct(r->sys.self, zs, NULL, eq, r->w, r->z0, &it, &res, &d);
  r->st.solves++;
  r->st.newton_iters += it;
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(
        diag, st == CYLSTAB_ERR_NOMEM ? st : CYLSTAB_ERR_NOCONV, "curve start",
        d.raw_flag,
        "the start (%s, %s) = (%.10g, %.10g) could not be "
        "corrected at fixed %s: %s",
        PN(&r->opts), QN(&r->opts), p0, zs[iq], QN(&r->opts), d.message);
  if (!(fabs(r->z0[ip] - p0) <= r->opts.start_tol * fmax(1.0, fabs(p0))))
    return cylstab_diag_set(
        diag, CYLSTAB_ERR_INPUT, "curve start", 0,
        "the start is not a %s point: at fixed %s = %.10g the nearest one is "
        "at %s = %.10g, %.3g away from the start's %s = %.10g (start_tol "
        "%.3g)",
        cylstab_curve_kind_name(r->kind), QN(&r->opts), zs[iq], PN(&r->opts),
        r->z0[ip], fabs(r->z0[ip] - p0), PN(&r->opts), p0, r->opts.start_tol);
  if (r->sys.check_start != NULL &&
      (st = r->sys.check_start(r->sys.self, r->z0, diag)) != CYLSTAB_OK)
    return st;
  r->sys.weights(r->sys.self, r->z0, r->w);
  st = r->sys.tangent(r->sys.self, r->z0, eq, r->w, 1, r->t0, &d);
  if (st == CYLSTAB_OK)
    st = r->sys.tests(r->sys.self, r->z0, r->g0, &d);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "curve start", d.raw_flag,
                            "no tangent at the start (%s, %s) = (%.10g, "
                            "%.10g): %s",
                            PN(&r->opts), QN(&r->opts), r->z0[ip], r->z0[iq],
                            d.message);
  double tn = sqrt(wnorm2(r->w, r->t0, nz));
  double sg = fabs(r->t0[iq]) > 1e-9 * tn ? (r->t0[iq] > 0.0 ? 1.0 : -1.0)
                                          : (r->t0[ip] >= 0.0 ? 1.0 : -1.0);
  for (size_t k = 0; k < nz; k++)
    r->t0[k] *= sg;
  cylstab_curve_point *pt = &r->start_pt;
  memset(pt, 0, sizeof *pt);
  if ((st = r->sys.fill(r->sys.self, r->z0, pt, &d)) != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "curve start", d.raw_flag, "%s",
                            d.message);
  pt->label = CYLSTAB_CL_START;
  pt->located = 1;
  pt->p = r->z0[ip];
  pt->q = r->z0[iq];
  pt->orbit.p = pt->p;
  pt->dp_ds = r->t0[ip] / tn;
  pt->dq_ds = r->t0[iq] / tn;
  pt->newton_iters = it;
  pt->residual = res;
  pt->n_tests = r->sys.ntest;
  for (size_t k = 0; k < r->sys.ntest; k++)
    pt->tests[k] = r->g0[k];
  r->last_pt = *pt;
  if ((st = r->sys.accept(r->sys.self, r->z0, &d)) != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "curve start", d.raw_flag, "%s",
                            d.message);
  r->sys.rewind(r->sys.self); /* records them the first time */
  r->run_dir[0] = r->opts.direction <= 0;
  r->run_dir[1] = r->opts.direction >= 0;
  r->cur = r->run_dir[0] ? 0 : 1;
  r->dir_ready = 0;
  return CYLSTAB_OK;
}

static int run_set(const cylstab_curve_problem *pb, int kind, const void *start,
                   const cylstab_curve_opts *opts, cylstab_curve_run **out,
                   cylstab_diag *diag) {
  *out = NULL;
  if (pb == NULL || start == NULL || opts == NULL || pb->ode.rhs == NULL ||
      pb->set_q == NULL || pb->ode.n == 0 || !isfinite(pb->q))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "curve", 0,
                            "need a problem with a right-hand side, a set_q "
                            "callback and a finite q, a start and options");
  int st = check_opts(opts, diag);
  if (st != CYLSTAB_OK)
    return st;
  cylstab_curve_run *r = calloc(1, sizeof *r);
  if (r == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "curve", 0,
                            "out of memory");
  r->kind = kind;
  r->opts = *opts;
  r->qc.set_q = pb->set_q;
  r->qc.user = pb->ode.user;
  r->qc.cur = NAN;
  r->q_start = pb->q;
  double *zs = NULL;
  if ((st = curve_q_set(&r->qc, pb->q, diag)) == CYLSTAB_OK) {
    if (kind == CYLSTAB_CURVE_HOPF)
      st = curve_hopf_sys_create(pb, &r->qc, start, &r->opts, &r->sys, &zs,
                                 diag);
    else
      st = curve_cycle_sys_create(pb, &r->qc, kind, start, &r->opts, &r->sys,
                                  &zs, diag);
  }
  if (st == CYLSTAB_OK) {
    double p0 = zs[r->sys.ip];
    if (!(p0 >= opts->p_min && p0 <= opts->p_max && pb->q >= opts->q_min &&
          pb->q <= opts->q_max))
      st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "curve", 0,
                            "the start (%s, %s) = (%.10g, %.10g) lies outside "
                            "the box [%.10g, %.10g] x [%.10g, %.10g]",
                            PN(opts), QN(opts), p0, pb->q, opts->p_min,
                            opts->p_max, opts->q_min, opts->q_max);
  }
  if (st == CYLSTAB_OK)
    st = run_alloc(r, diag);
  if (st == CYLSTAB_OK)
    st = start_run(r, zs, diag);
  free(zs);
  if (st != CYLSTAB_OK) {
    cylstab_curve_run_free(r);
    return st;
  }
  *out = r;
  return CYLSTAB_OK;
}

int cylstab_curve_hopf_set(const cylstab_curve_problem *pb,
                           const cylstab_hopf_point *start,
                           const cylstab_curve_opts *opts,
                           cylstab_curve_run **out, cylstab_diag *diag) {
  return run_set(pb, CYLSTAB_CURVE_HOPF, start, opts, out, diag);
}

int cylstab_curve_cycle_set(const cylstab_curve_problem *pb, int kind,
                            const cylstab_cont_point *start,
                            const cylstab_curve_opts *opts,
                            cylstab_curve_run **out, cylstab_diag *diag) {
  if (kind != CYLSTAB_CURVE_LPC && kind != CYLSTAB_CURVE_PD &&
      kind != CYLSTAB_CURVE_NS) {
    *out = NULL;
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "curve", 0,
                            "a cycle curve is of kind LPC, PD or NS (got %d)",
                            kind);
  }
  return run_set(pb, kind, start, opts, out, diag);
}

static int run_all(cylstab_curve_run *r, cylstab_curve *out,
                   cylstab_diag *diag) {
  int st = CYLSTAB_OK;
  while (st == CYLSTAB_OK && cylstab_curve_test(r) == CYLSTAB_NOT_CONVERGED)
    st = cylstab_curve_iterate(r, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_curve_finish(r, out, diag);
  cylstab_curve_run_free(r);
  return st;
}

int cylstab_curve_hopf(const cylstab_curve_problem *pb,
                       const cylstab_hopf_point *start,
                       const cylstab_curve_opts *opts, cylstab_curve *out,
                       cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  cylstab_curve_run *r = NULL;
  int st = cylstab_curve_hopf_set(pb, start, opts, &r, diag);
  return st == CYLSTAB_OK ? run_all(r, out, diag) : st;
}

int cylstab_curve_cycle(const cylstab_curve_problem *pb, int kind,
                        const cylstab_cont_point *start,
                        const cylstab_curve_opts *opts, cylstab_curve *out,
                        cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  cylstab_curve_run *r = NULL;
  int st = cylstab_curve_cycle_set(pb, kind, start, opts, &r, diag);
  return st == CYLSTAB_OK ? run_all(r, out, diag) : st;
}
