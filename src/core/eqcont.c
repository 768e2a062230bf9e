/* Pseudo-arclength continuation of equilibria with LP, BP and Hopf points
 * (eqcont.h). */
#include "cylstab/core/eqcont.h"

#include "cylstab/core/linalg.h"
#include "cylstab/core/newton.h"
#include "dense_impl.h"

#include <assert.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_dense.h>

/* Step control factors: those of continuation.c (see eqcont.h). */
#define DS_GROW 1.5
#define DS_SHRINK 0.7
#define EASY_ITERS 2
#define HARD_ITERS 6
/* A corrected point further than this many ds from its predictor is a
 * jump to another branch: rejected. */
#define JUMP_FACTOR 2.0
/* Most secant/bisection steps when locating a point (the Illinois bracket
 * at least halves every second step: 2^-30 of a step is below any useful
 * locate_tol). */
#define LOCATE_MAX 60
/* Most events located within one step (each test function can change sign
 * once per complex pair; more than this in one step means the step is far
 * too long for the branch to be read from it). */
#define MAX_EVENTS 8
/* A branch that comes back within this fraction of a step of its start,
 * travelling the way it left it, after at least CLOSED_MIN points, has
 * closed. */
#define CLOSED_FRACTION 0.5
#define CLOSED_MIN 3
/* A step whose tangent turns by more than this (rad) is rejected like a
 * failure (ds halved) unless ds is already ds_min: the steps follow the
 * curvature. Without it a branch that bends sharply (the cylinder's
 * sideslip branch meets the trivial one at its pitchfork with curvature
 * ~400 in (mys, beta)) is left for the other branch through the BP,
 * which the step's predictor lies closer to, and the BP goes unseen. */
#define MAX_TURN 0.1

const char *cylstab_eq_point_type_name(int type) {
  switch (type) {
  case CYLSTAB_EQ_START:
    return "START";
  case CYLSTAB_EQ_EP:
    return "EP";
  case CYLSTAB_EQ_MX:
    return "MX";
  case CYLSTAB_EQ_LP:
    return "LP";
  case CYLSTAB_EQ_BP:
    return "BP";
  case CYLSTAB_EQ_H:
    return "H";
  default:
    return "";
  }
}

void cylstab_eqcont_opts_default(double p_min, double p_max,
                                 cylstab_eqcont_opts *out) {
  memset(out, 0, sizeof *out);
  out->ds = 0.02;
  out->ds_min = 1e-6;
  out->ds_max = 0.1;
  out->max_points = 2000;
  out->p_min = p_min;
  out->p_max = p_max;
  out->locate_tol = 1e-8;
  out->newton_tol = 1e-12;
  out->newton_max_iter = 100;
  out->dp_rel = 1e-6;
  out->zero_tol = 1e-9;
  out->direction = 0;
  cylstab_hopf_opts_default(&out->hopf);
}

const double *cylstab_eqbranch_state(const cylstab_eqbranch *b, size_t i) {
  return b->x + i * b->n_state;
}

void cylstab_eqbranch_free(cylstab_eqbranch *b) {
  if (b == NULL)
    return;
  free(b->pts);
  free(b->x);
  free(b->t);
  b->pts = NULL;
  b->x = b->t = NULL;
  b->n = b->cap = 0;
}

static void branch_init(cylstab_eqbranch *b, size_t n) {
  memset(b, 0, sizeof *b);
  b->n_state = n;
}

static int branch_push(cylstab_eqbranch *b, const cylstab_eq_point *pt,
                       const double *u, const double *t) {
  size_t n = b->n_state, m = n + 1;
  if (b->n == b->cap) {
    size_t cap = b->cap == 0 ? 64 : 2 * b->cap;
    cylstab_eq_point *p2 = realloc(b->pts, cap * sizeof *p2);
    if (p2 == NULL)
      return CYLSTAB_ERR_NOMEM;
    b->pts = p2;
    double *x2 = realloc(b->x, cap * n * sizeof *x2);
    if (x2 == NULL)
      return CYLSTAB_ERR_NOMEM;
    b->x = x2;
    double *t2 = realloc(b->t, cap * m * sizeof *t2);
    if (t2 == NULL)
      return CYLSTAB_ERR_NOMEM;
    b->t = t2;
    b->cap = cap;
  }
  b->pts[b->n] = *pt;
  memcpy(b->x + b->n * n, u, n * sizeof *u);
  memcpy(b->t + b->n * m, t, m * sizeof *t);
  b->n++;
  return CYLSTAB_OK;
}

/* ---- a point of the run: u = (x, p), its tangent and test functions ---- */

typedef struct node {
  double *u, *t;   /* n + 1 each */
  double *wr, *wi; /* eigenvalues of f_x, n each */
  double g_lp;     /* dp/ds (NAN: not a test value, at a switch's start) */
  double g_bp;     /* det [f_x f_p; t^T] (NAN: not defined) */
  int n_unstable;
  double residual;
  long iters;
} node;

typedef struct eq_run {
  cylstab_ode ode; /* copy: ode.p set before every Jacobian */
  const cylstab_eqcont_opts *o;
  size_t n, m;
  cylstab_newton *nw;
  cylstab_eigen_work *ew;
  double *Jx, *f1, *f2, *M, *w, *work; /* work: m*m */
  double **cols;
  sunindextype *piv;
  /* the corrector's last row: t_con . (v - u_pred) = 0, or p = p_fix */
  int fix_p;
  double p_fix;
  double *t_con, *u_pred;
  cylstab_diag fail; /* the callbacks' last failure */
  cylstab_eqbranch *stats;
  node nodes[MAX_EVENTS + 4]; /* a, b, trial, spare, located points */
} eq_run;

enum { N_A = 0, N_B, N_TRY, N_EP, N_LOC };

static int rhs_at(eq_run *r, const double *x, double p, double *f) {
  if (r->ode.rhs(0.0, x, p, f, r->ode.user) != 0) {
    cylstab_diag_set(&r->fail, CYLSTAB_ERR_RHS, "eqcont", 0,
                     "right-hand side failed at p = %.10g", p);
    return CYLSTAB_ERR_RHS;
  }
  for (size_t i = 0; i < r->n; i++)
    if (!isfinite(f[i])) {
      cylstab_diag_set(&r->fail, CYLSTAB_ERR_RHS, "eqcont", 0,
                       "right-hand side not finite at p = %.10g", p);
      return CYLSTAB_ERR_RHS;
    }
  return CYLSTAB_OK;
}

/* f_x at (x, p) into r->Jx. */
static int jac_x(eq_run *r, const double *x, double p) {
  r->ode.p = p;
  int st = cylstab_ode_jacobian(&r->ode, 0.0, x, r->Jx);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(&r->fail, st, "eqcont", 0,
                            "Jacobian failed at p = %.10g", p);
  for (size_t i = 0; i < r->n * r->n; i++)
    if (!isfinite(r->Jx[i]))
      return cylstab_diag_set(&r->fail, CYLSTAB_ERR_RHS, "eqcont", 0,
                              "Jacobian not finite at p = %.10g", p);
  return CYLSTAB_OK;
}

/* The first n rows of the (n+1) x (n+1) matrix A (column major) at u:
 * [f_x f_p], f_p by central differences; f_x also left in r->Jx. */
static int jac_ext(eq_run *r, const double *u, double *A) {
  size_t n = r->n, m = r->m;
  double p = u[n];
  int st = jac_x(r, u, p);
  if (st != CYLSTAB_OK)
    return st;
  double h = r->o->dp_rel * fmax(1.0, fabs(p));
  if ((st = rhs_at(r, u, p + h, r->f1)) != CYLSTAB_OK ||
      (st = rhs_at(r, u, p - h, r->f2)) != CYLSTAB_OK)
    return st;
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++)
      A[i + j * m] = r->Jx[i + j * n];
  for (size_t i = 0; i < n; i++)
    A[i + n * m] = (r->f1[i] - r->f2[i]) / (2.0 * h);
  return CYLSTAB_OK;
}

static int kin_f(const double *u, double *F, void *user) {
  eq_run *r = user;
  size_t n = r->n;
  if (rhs_at(r, u, u[n], F) != CYLSTAB_OK)
    return 1;
  if (r->fix_p) {
    F[n] = u[n] - r->p_fix;
  } else {
    double s = 0.0;
    for (size_t k = 0; k < r->m; k++)
      s += r->t_con[k] * (u[k] - r->u_pred[k]);
    F[n] = s;
  }
  return 0;
}

static int kin_jac(const double *u, double *J, void *user) {
  eq_run *r = user;
  size_t n = r->n, m = r->m;
  if (jac_ext(r, u, J) != CYLSTAB_OK)
    return 1;
  for (size_t k = 0; k < m; k++)
    J[n + k * m] = r->fix_p ? (k == n ? 1.0 : 0.0) : r->t_con[k];
  return 0;
}

/* Newton from the guess in u (overwritten by the root). */
static int correct(eq_run *r, double *u, double *res, long *iters,
                   cylstab_diag *diag) {
  cylstab_diag_clear(&r->fail);
  *iters = 0;
  int st = cylstab_newton_solve(r->nw, u, &r->fail, res, iters, diag);
  r->stats->solves++;
  r->stats->newton_iters += *iters;
  return st;
}

/* det of the LU factors in r->cols with pivots r->piv (m x m). */
static double lu_det(const eq_run *r) {
  double d = 1.0;
  for (size_t k = 0; k < r->m; k++) {
    d *= r->cols[k][k];
    if ((size_t)r->piv[k] != k)
      d = -d;
  }
  return d;
}

/* The unit tangent at u from [f_x f_p; t_prev^T] w = e_{n+1} (t_prev NULL:
 * e_p, the start), and g_bp = det [f_x f_p; t^T]. CYLSTAB_ERR_INPUT when
 * the first matrix is singular. */
static int tangent(eq_run *r, node *a, const double *t_prev) {
  size_t n = r->n, m = r->m;
  int st = jac_ext(r, a->u, r->M);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(r->work, r->M, m * m * sizeof *r->work);
  for (size_t k = 0; k < m; k++) {
    r->work[n + k * m] = t_prev != NULL ? t_prev[k] : (k == n ? 1.0 : 0.0);
    r->w[k] = k == n ? 1.0 : 0.0;
  }
  if (cylstab_dense_solve(r->work, m, r->w, r->cols, r->piv) != 0) {
    if (t_prev == NULL)
      return cylstab_diag_set(&r->fail, CYLSTAB_ERR_INPUT, "eqcont", 0,
                              "no tangent at p = %.10g: [f_x f_p; e_p^T] "
                              "is singular",
                              a->u[n]);
    /* exactly on a branch point ([f_x f_p] of rank n - 1, t_prev in its
     * null space): the branch's tangent is the limit, t_prev, and the
     * test function is 0 */
    memcpy(a->t, t_prev, m * sizeof *a->t);
    a->g_bp = 0.0;
    a->g_lp = a->t[n];
    return CYLSTAB_OK;
  }
  double nrm = 0.0;
  for (size_t k = 0; k < m; k++)
    nrm += r->w[k] * r->w[k];
  nrm = sqrt(nrm);
  for (size_t k = 0; k < m; k++)
    a->t[k] = r->w[k] / nrm;
  memcpy(r->work, r->M, m * m * sizeof *r->work);
  for (size_t k = 0; k < m; k++)
    r->work[n + k * m] = a->t[k];
  for (size_t j = 0; j < m; j++)
    r->cols[j] = r->work + j * m;
  sunindextype bad =
      SUNDlsMat_denseGETRF(r->cols, (sunindextype)m, (sunindextype)m, r->piv);
  a->g_bp = bad != 0 ? 0.0 : lu_det(r);
  a->g_lp = a->t[n];
  return CYLSTAB_OK;
}

/* Eigenvalues of f_x at a (r->Jx must hold f_x at a->u) and the count of
 * unstable ones. */
static int spectrum(eq_run *r, node *a, cylstab_diag *diag) {
  int st = cylstab_eigen(r->ew, r->Jx, a->wr, a->wi, NULL, NULL, diag);
  if (st != CYLSTAB_OK)
    return st;
  a->n_unstable = 0;
  for (size_t i = 0; i < r->n; i++)
    if (a->wr[i] > r->o->zero_tol * fmax(1.0, hypot(a->wr[i], a->wi[i])))
      a->n_unstable++;
  return CYLSTAB_OK;
}

/* Max-norm of f at u (HUGE_VAL if it cannot be evaluated). */
static double f_norm(eq_run *r, const double *u) {
  if (rhs_at(r, u, u[r->n], r->f1) != CYLSTAB_OK)
    return HUGE_VAL;
  double m = 0.0;
  for (size_t i = 0; i < r->n; i++)
    m = fmax(m, fabs(r->f1[i]));
  return m;
}

/* Tangent, test functions and spectrum of the corrected point a. */
static int evaluate(eq_run *r, node *a, const double *t_prev,
                    cylstab_diag *diag) {
  int st = tangent(r, a, t_prev);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, r->fail.where, r->fail.raw_flag, "%s",
                            r->fail.message);
  if ((st = spectrum(r, a, diag)) != CYLSTAB_OK)
    return st;
  a->residual = f_norm(r, a->u);
  return CYLSTAB_OK;
}

static void node_copy(const eq_run *r, node *dst, const node *src) {
  memcpy(dst->u, src->u, r->m * sizeof *dst->u);
  memcpy(dst->t, src->t, r->m * sizeof *dst->t);
  memcpy(dst->wr, src->wr, r->n * sizeof *dst->wr);
  memcpy(dst->wi, src->wi, r->n * sizeof *dst->wi);
  dst->g_lp = src->g_lp;
  dst->g_bp = src->g_bp;
  dst->n_unstable = src->n_unstable;
  dst->residual = src->residual;
  dst->iters = src->iters;
}

/* ---- events: which test function changed sign on a step ---- */

typedef struct event {
  int type;
  double lam_re, lam_im; /* H: the pair at the step's start */
  double s;              /* located arclength */
  node *at;              /* the located (or step-end) point */
  int located;
  char note[200];
  double omega, l1;
} event;

static int is_complex(const eq_run *r, double re, double im) {
  return im > r->o->hopf.imag_min * fmax(1.0, hypot(re, im));
}

/* Index of the eigenvalue with Im > 0 of a nearest to (re, im). */
static size_t nearest_pair(const eq_run *r, const node *a, double re, double im,
                           double *dist) {
  size_t best = r->n;
  double bd = HUGE_VAL;
  for (size_t k = 0; k < r->n; k++) {
    if (!(a->wi[k] > 0.0))
      continue;
    double d = hypot(a->wr[k] - re, a->wi[k] - im);
    if (d < bd) {
      bd = d;
      best = k;
    }
  }
  *dist = bd;
  return best;
}

static double test_value(const eq_run *r, const node *a, const event *e) {
  switch (e->type) {
  case CYLSTAB_EQ_LP:
    return a->g_lp;
  case CYLSTAB_EQ_BP:
    return a->g_bp;
  default: {
    double d;
    size_t k = nearest_pair(r, a, e->lam_re, e->lam_im, &d);
    return k < r->n ? a->wr[k] : NAN;
  }
  }
}

static int opposite(double a, double b) {
  return isfinite(a) && isfinite(b) &&
         ((a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0));
}

static size_t detect(const eq_run *r, const node *a, const node *b, event *ev) {
  size_t ne = 0;
  /* both in one step: a branch through a pitchfork from its symmetric
   * side turns in p at the BP itself (p - p_BP ~ -x^2): the BP */
  if (opposite(a->g_bp, b->g_bp))
    ev[ne++] = (event){.type = CYLSTAB_EQ_BP};
  else if (opposite(a->g_lp, b->g_lp))
    ev[ne++] = (event){.type = CYLSTAB_EQ_LP};
  for (size_t k = 0; k < r->n && ne < MAX_EVENTS; k++) {
    if (!is_complex(r, a->wr[k], a->wi[k]))
      continue;
    double d;
    size_t j = nearest_pair(r, b, a->wr[k], a->wi[k], &d);
    if (j < r->n && is_complex(r, b->wr[j], b->wi[j]) &&
        opposite(a->wr[k], b->wr[j]))
      ev[ne++] =
          (event){.type = CYLSTAB_EQ_H, .lam_re = a->wr[k], .lam_im = a->wi[k]};
  }
  return ne;
}

/* The corrected point at arclength s from a (on t_a . (v - a) = s) into
 * c, evaluated. */
static int point_at(eq_run *r, const node *a, double s, node *c,
                    cylstab_diag *diag) {
  for (size_t k = 0; k < r->m; k++) {
    r->u_pred[k] = a->u[k] + s * a->t[k];
    r->t_con[k] = a->t[k];
    c->u[k] = r->u_pred[k];
  }
  r->fix_p = 0;
  int st = correct(r, c->u, &c->residual, &c->iters, diag);
  if (st != CYLSTAB_OK)
    return st;
  return evaluate(r, c, a->t, diag);
}

/* Illinois secant/bisection on s in [0, s_b] for the test function of e,
 * which has opposite signs at a and b. The last evaluated point goes into
 * e->at. */
static int locate(eq_run *r, const node *a, const node *b, double s_b, event *e,
                  cylstab_diag *diag) {
  double sa = 0.0, sb = s_b;
  double ga = test_value(r, a, e), gb = test_value(r, b, e);
  assert(opposite(ga, gb)); /* a bracket that brackets */
  int side = 0;
  double s = 0.5 * s_b;
  for (int it = 0; it < LOCATE_MAX; it++) {
    s = sb - gb * (sb - sa) / (gb - ga);
    if (!(s > sa && s < sb))
      s = 0.5 * (sa + sb);
    int st = point_at(r, a, s, e->at, diag);
    if (st != CYLSTAB_OK)
      return st;
    double gc = test_value(r, e->at, e);
    if (!isfinite(gc))
      return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "eqcont", 0,
                              "%s test function undefined inside the step",
                              cylstab_eq_point_type_name(e->type));
    if (gc == 0.0)
      break;
    if ((gc < 0.0) == (ga < 0.0)) {
      sa = s;
      ga = gc;
      if (side == 1)
        gb *= 0.5;
      side = 1;
    } else {
      sb = s;
      gb = gc;
      if (side == -1)
        ga *= 0.5;
      side = -1;
    }
    if (sb - sa <= r->o->locate_tol)
      break;
  }
  e->s = s;
  e->located = 1;
  return CYLSTAB_OK;
}

/* omega and l1 of a located Hopf point. */
static void hopf_numbers(eq_run *r, event *e) {
  e->omega = NAN;
  e->l1 = NAN;
  const node *c = e->at;
  double d;
  size_t k = nearest_pair(r, c, e->lam_re, e->lam_im, &d);
  if (k < r->n)
    e->omega = c->wi[k];
  if (r->n > CYLSTAB_HOPF_MAX_N) {
    snprintf(e->note, sizeof e->note,
             "l1 not computed: n = %zu > CYLSTAB_HOPF_MAX_N = %d", r->n,
             CYLSTAB_HOPF_MAX_N);
    return;
  }
  cylstab_ode ode = r->ode;
  ode.p = c->u[r->n];
  cylstab_hopf_point hp;
  cylstab_diag hd;
  cylstab_diag_clear(&hd);
  if (cylstab_hopf_analyse(&ode, c->u, e->omega, &r->o->hopf, &hp, &hd) !=
      CYLSTAB_OK) {
    snprintf(e->note, sizeof e->note, "l1 not computed: %.150s", hd.message);
    return;
  }
  e->omega = hp.omega;
  e->l1 = hp.l1;
}

/* ---- one direction ---- */

static void fill_point(const eq_run *r, const node *a, int type,
                       cylstab_eq_point *pt) {
  memset(pt, 0, sizeof *pt);
  pt->p = a->u[r->n];
  pt->type = type;
  pt->located = type != CYLSTAB_EQ_REGULAR;
  pt->n_unstable = a->n_unstable;
  pt->dp_ds = a->t[r->n];
  pt->bp_test = a->g_bp;
  pt->omega = NAN;
  pt->l1 = NAN;
  pt->residual = a->residual;
}

static int push_node(eq_run *r, cylstab_eqbranch *b, const node *a,
                     const cylstab_eq_point *pt) {
  int st = branch_push(b, pt, a->u, a->t);
  if (st == CYLSTAB_OK && r->o->progress != NULL)
    r->o->progress(&b->pts[b->n - 1], r->o->progress_data);
  return st;
}

static double dist(size_t m, const double *a, const double *b) {
  double s = 0.0;
  for (size_t k = 0; k < m; k++)
    s += (a[k] - b[k]) * (a[k] - b[k]);
  return sqrt(s);
}

static void end_dir(cylstab_eqbranch *b, int k, int status, const char *fmt,
                    double v) {
  b->end_status[k] = status;
  snprintf(b->end_reason[k], sizeof b->end_reason[k], fmt, v);
}

/* The located events of the step from a to b (arclength s_b), in order
 * of s, pushed into out. */
static int step_events(eq_run *r, cylstab_eqbranch *out, const node *a,
                       const node *b, double s_b, cylstab_diag *diag) {
  event ev[MAX_EVENTS];
  size_t ne = detect(r, a, b, ev);
  for (size_t i = 0; i < ne; i++) {
    ev[i].at = &r->nodes[N_LOC + i];
    ev[i].note[0] = '\0';
    cylstab_diag ld;
    cylstab_diag_clear(&ld);
    if (locate(r, a, b, s_b, &ev[i], &ld) != CYLSTAB_OK) {
      node_copy(r, ev[i].at, b);
      ev[i].s = s_b;
      ev[i].located = 0;
      snprintf(ev[i].note, sizeof ev[i].note, "not located: %.180s",
               ld.message);
    }
    if (ev[i].type == CYLSTAB_EQ_H && ev[i].located)
      hopf_numbers(r, &ev[i]);
    else
      ev[i].omega = ev[i].l1 = NAN;
  }
  /* in order along the step (insertion sort: at most MAX_EVENTS) */
  for (size_t i = 1; i < ne; i++)
    for (size_t j = i; j > 0 && ev[j].s < ev[j - 1].s; j--) {
      event tmp = ev[j];
      ev[j] = ev[j - 1];
      ev[j - 1] = tmp;
    }
  (void)diag;
  for (size_t i = 0; i < ne; i++) {
    cylstab_eq_point pt;
    fill_point(r, ev[i].at, ev[i].type, &pt);
    pt.located = ev[i].located;
    pt.omega = ev[i].omega;
    pt.l1 = ev[i].l1;
    snprintf(pt.note, sizeof pt.note, "%s", ev[i].note);
    int st = push_node(r, out, ev[i].at, &pt);
    if (st != CYLSTAB_OK)
      return st;
  }
  return CYLSTAB_OK;
}

/* From the start s0 along the tangent sign * s0->t, the points after the
 * start into out (k: the direction's slot in the final branch). */
static int run_dir(eq_run *r, const node *s0, double sign,
                   cylstab_eqbranch *out, int k, cylstab_eqbranch *res,
                   cylstab_diag *diag) {
  const cylstab_eqcont_opts *o = r->o;
  size_t n = r->n, m = r->m;
  node *a = &r->nodes[N_A], *b = &r->nodes[N_B], *e = &r->nodes[N_EP];
  node_copy(r, a, s0);
  for (size_t j = 0; j < m; j++)
    a->t[j] = sign * s0->t[j];
  a->g_lp = sign * s0->g_lp;
  a->g_bp = sign * s0->g_bp; /* its last row turned with t */
  double ds = o->ds;
  size_t count = 0;
  for (;;) {
    if (count >= o->max_points) {
      end_dir(res, k, CYLSTAB_NOT_CONVERGED,
              "stopped after max_points = %g points", (double)o->max_points);
      break;
    }
    for (size_t j = 0; j < m; j++) {
      r->u_pred[j] = a->u[j] + ds * a->t[j];
      r->t_con[j] = a->t[j];
      b->u[j] = r->u_pred[j];
    }
    r->fix_p = 0;
    cylstab_diag cd;
    cylstab_diag_clear(&cd);
    int st = correct(r, b->u, &b->residual, &b->iters, &cd);
    if (st == CYLSTAB_OK && dist(m, b->u, r->u_pred) > JUMP_FACTOR * ds) {
      st = CYLSTAB_ERR_NOCONV;
      cylstab_diag_set(&cd, st, "eqcont", 0,
                       "corrected point %.3g from its predictor (step %.3g): "
                       "a jump",
                       dist(m, b->u, r->u_pred), ds);
    }
    if (st == CYLSTAB_OK)
      st = evaluate(r, b, a->t, &cd);
    if (st == CYLSTAB_OK && ds > o->ds_min) {
      double c = 0.0;
      for (size_t j = 0; j < m; j++)
        c += a->t[j] * b->t[j];
      double turn = acos(fmin(1.0, fmax(-1.0, c)));
      if (turn > MAX_TURN) {
        st = CYLSTAB_ERR_NOCONV;
        cylstab_diag_set(&cd, st, "eqcont", 0,
                         "the tangent turned by %.3g rad in one step", turn);
      }
    }
    if (st != CYLSTAB_OK) {
      res->failed_steps++;
      if (ds > o->ds_min && 0.5 * ds < o->ds_min) {
        ds = o->ds_min; /* the last try at ds_min itself */
        continue;
      }
      ds *= 0.5;
      if (ds < o->ds_min) {
        res->end_status[k] = st < 0 ? st : CYLSTAB_ERR_NOCONV;
        snprintf(res->end_reason[k], sizeof res->end_reason[k],
                 "no point beyond p = %.10g with a step >= ds_min = %g: "
                 "%.200s",
                 a->u[n], o->ds_min, cd.message);
        break;
      }
      continue;
    }
    double s_b = ds;
    int at_end = 0;
    double bound = b->u[n] < o->p_min ? o->p_min : o->p_max;
    if (b->u[n] < o->p_min || b->u[n] > o->p_max) {
      /* the range end: solved at p = bound from the chord */
      double lam = (bound - a->u[n]) / (b->u[n] - a->u[n]);
      for (size_t j = 0; j < m; j++)
        e->u[j] = a->u[j] + lam * (b->u[j] - a->u[j]);
      r->fix_p = 1;
      r->p_fix = bound;
      st = correct(r, e->u, &e->residual, &e->iters, &cd);
      r->fix_p = 0;
      if (st == CYLSTAB_OK)
        st = evaluate(r, e, a->t, &cd);
      if (st != CYLSTAB_OK) {
        res->end_status[k] = st;
        snprintf(res->end_reason[k], sizeof res->end_reason[k],
                 "range end p = %.10g not solved: %.200s", bound, cd.message);
        break;
      }
      node_copy(r, b, e);
      s_b = 0.0;
      for (size_t j = 0; j < m; j++)
        s_b += a->t[j] * (b->u[j] - a->u[j]);
      at_end = 1;
    }
    if ((st = step_events(r, out, a, b, s_b, diag)) != CYLSTAB_OK)
      return st;
    cylstab_eq_point pt;
    fill_point(r, b, at_end ? CYLSTAB_EQ_EP : CYLSTAB_EQ_REGULAR, &pt);
    if ((st = push_node(r, out, b, &pt)) != CYLSTAB_OK)
      return st;
    count++;
    if (at_end) {
      end_dir(res, k, CYLSTAB_OK, "reached the range end p = %.10g", bound);
      break;
    }
    double back = 0.0;
    for (size_t j = 0; j < m; j++)
      back += b->t[j] * sign * s0->t[j];
    if (count >= CLOSED_MIN && back > 0.0 &&
        dist(m, b->u, s0->u) < CLOSED_FRACTION * ds) {
      end_dir(res, k, CYLSTAB_OK, "closed: back at the start p = %.10g",
              s0->u[n]);
      break;
    }
    if (b->iters <= EASY_ITERS)
      ds = fmin(ds * DS_GROW, o->ds_max);
    else if (b->iters >= HARD_ITERS)
      ds = fmax(ds * DS_SHRINK, o->ds_min);
    node_copy(r, a, b);
  }
  /* the last point of a branch that stopped short is MX */
  if (res->end_status[k] != CYLSTAB_OK && out->n > 0 &&
      out->pts[out->n - 1].type == CYLSTAB_EQ_REGULAR) {
    out->pts[out->n - 1].type = CYLSTAB_EQ_MX;
    out->pts[out->n - 1].located = 1;
  }
  return CYLSTAB_OK;
}

/* ---- set-up, assembly ---- */

static void run_free(eq_run *r) {
  cylstab_newton_free(r->nw);
  cylstab_eigen_work_free(r->ew);
  free(r->Jx);
  free(r->cols);
  free(r->piv);
  for (size_t i = 0; i < sizeof r->nodes / sizeof r->nodes[0]; i++)
    free(r->nodes[i].u);
}

static int run_init(eq_run *r, const cylstab_ode *ode,
                    const cylstab_eqcont_opts *o, cylstab_eqbranch *stats,
                    cylstab_diag *diag) {
  memset(r, 0, sizeof *r);
  r->ode = *ode;
  r->o = o;
  r->stats = stats;
  size_t n = ode->n, m = n + 1;
  r->n = n;
  r->m = m;
  r->Jx = malloc((n * n + 2 * n + 2 * m * m + 3 * m) * sizeof *r->Jx);
  r->cols = malloc(m * sizeof *r->cols);
  r->piv = malloc(m * sizeof *r->piv);
  int ok = r->Jx != NULL && r->cols != NULL && r->piv != NULL;
  for (size_t i = 0; ok && i < sizeof r->nodes / sizeof r->nodes[0]; i++) {
    node *a = &r->nodes[i];
    a->u = malloc((2 * m + 2 * n) * sizeof *a->u);
    ok = a->u != NULL;
    if (ok) {
      a->t = a->u + m;
      a->wr = a->t + m;
      a->wi = a->wr + n;
    }
  }
  if (!ok) {
    run_free(r);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "eqcont", 0,
                            "out of memory");
  }
  r->f1 = r->Jx + n * n;
  r->f2 = r->f1 + n;
  r->M = r->f2 + n;
  r->work = r->M + m * m;
  r->w = r->work + m * m;
  r->t_con = r->w + m;
  r->u_pred = r->t_con + m;
  cylstab_newton_opts no;
  cylstab_newton_opts_default(&no);
  no.ftol = o->newton_tol;
  no.max_iter = o->newton_max_iter;
  int st = cylstab_newton_create(m, &no, kin_f, kin_jac, r, &r->nw, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_eigen_work_create(n, &r->ew, diag);
  if (st != CYLSTAB_OK)
    run_free(r);
  return st;
}

static int check_opts(const cylstab_ode *ode, const cylstab_eqcont_opts *o,
                      cylstab_diag *diag) {
  if (ode == NULL || ode->rhs == NULL || ode->n == 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "eqcont", 0,
                            "no system (n = 0 or no right-hand side)");
  if (!(o->ds_min > 0.0 && o->ds_min <= o->ds && o->ds <= o->ds_max) ||
      !isfinite(o->ds_max))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "eqcont", 0,
                            "steps must satisfy 0 < ds_min <= ds <= ds_max "
                            "(got %g, %g, %g)",
                            o->ds_min, o->ds, o->ds_max);
  if (!(o->p_min < o->p_max) || !isfinite(o->p_min) || !isfinite(o->p_max))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "eqcont", 0,
                            "range [%g, %g]: need p_min < p_max, finite",
                            o->p_min, o->p_max);
  if (!(o->locate_tol > 0.0) || !(o->newton_tol > 0.0) || !(o->dp_rel > 0.0) ||
      o->max_points < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "eqcont", 0,
                            "locate_tol, newton_tol, dp_rel must be > 0 and "
                            "max_points >= 1");
  return CYLSTAB_OK;
}

/* The two directions from the start node s0 (already evaluated, pt0 its
 * point) assembled into out. */
static int run_both(eq_run *r, const node *s0, const cylstab_eq_point *pt0,
                    cylstab_eqbranch *out, cylstab_diag *diag) {
  size_t n = r->n, m = r->m;
  cylstab_eqbranch part[2];
  branch_init(&part[0], n);
  branch_init(&part[1], n);
  int st = CYLSTAB_OK;
  int dir = r->o->direction;
  for (int k = 0; k < 2 && st == CYLSTAB_OK; k++) {
    if ((k == 0 && dir > 0) || (k == 1 && dir < 0))
      continue;
    double tp = (k == 0 ? -1.0 : 1.0) * s0->t[n];
    if ((s0->u[n] <= r->o->p_min && tp < 0.0) ||
        (s0->u[n] >= r->o->p_max && tp > 0.0)) {
      end_dir(out, k, CYLSTAB_OK, "started at the range end p = %.10g",
              s0->u[n]);
      continue;
    }
    st = run_dir(r, s0, k == 0 ? -1.0 : 1.0, &part[k], k, out, diag);
  }
  /* the reversed part backwards (its tangents turned to the branch's
   * order), the start, the other part */
  for (size_t i = part[0].n; st == CYLSTAB_OK && i-- > 0;) {
    double *t = part[0].t + i * m;
    for (size_t j = 0; j < m; j++)
      t[j] = -t[j];
    part[0].pts[i].dp_ds = -part[0].pts[i].dp_ds;
    part[0].pts[i].bp_test = -part[0].pts[i].bp_test;
    st = branch_push(out, &part[0].pts[i], part[0].x + i * n, t);
  }
  if (st == CYLSTAB_OK)
    st = branch_push(out, pt0, s0->u, s0->t);
  for (size_t i = 0; st == CYLSTAB_OK && i < part[1].n; i++)
    st =
        branch_push(out, &part[1].pts[i], part[1].x + i * n, part[1].t + i * m);
  cylstab_eqbranch_free(&part[0]);
  cylstab_eqbranch_free(&part[1]);
  if (st == CYLSTAB_ERR_NOMEM)
    return cylstab_diag_set(diag, st, "eqcont", 0, "out of memory");
  /* labels: type and ordinal along the branch */
  int count[CYLSTAB_EQ_H + 1] = {0};
  for (size_t i = 0; i < out->n; i++) {
    cylstab_eq_point *pt = &out->pts[i];
    if (pt->type == CYLSTAB_EQ_REGULAR) {
      pt->label[0] = '\0';
    } else if (pt->type == CYLSTAB_EQ_START) {
      snprintf(pt->label, sizeof pt->label, "START");
    } else {
      pt->ordinal = ++count[pt->type];
      snprintf(pt->label, sizeof pt->label, "%s%d",
               cylstab_eq_point_type_name(pt->type), pt->ordinal);
    }
  }
  return st;
}

int cylstab_eqcont(const cylstab_ode *ode, double p0, const double *x0,
                   const cylstab_eqcont_opts *opts, cylstab_eqbranch *out,
                   cylstab_diag *diag) {
  branch_init(out, ode != NULL ? ode->n : 0);
  int st = check_opts(ode, opts, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (!(p0 >= opts->p_min && p0 <= opts->p_max))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "eqcont", 0,
                            "start p = %g outside [%g, %g]", p0, opts->p_min,
                            opts->p_max);
  eq_run r;
  if ((st = run_init(&r, ode, opts, out, diag)) != CYLSTAB_OK)
    return st;
  size_t n = r.n;
  node *s0 = &r.nodes[N_TRY];
  memcpy(s0->u, x0, n * sizeof *x0);
  s0->u[n] = p0;
  r.fix_p = 1;
  r.p_fix = p0;
  st = correct(&r, s0->u, &s0->residual, &s0->iters, diag);
  r.fix_p = 0;
  if (st != CYLSTAB_OK) {
    char msg[320];
    snprintf(msg, sizeof msg, "%s", diag != NULL ? diag->message : "");
    st = cylstab_diag_set(diag, st, "eqcont", 0,
                          "no equilibrium near the start at p = %.10g: %.200s",
                          p0, msg);
  }
  if (st == CYLSTAB_OK)
    st = evaluate(&r, s0, NULL, diag);
  if (st == CYLSTAB_OK) {
    if (s0->t[n] < 0.0) /* oriented with dp/ds > 0 */
      for (size_t j = 0; j <= n; j++)
        s0->t[j] = -s0->t[j];
    s0->g_lp = s0->t[n];
    cylstab_eq_point pt0;
    fill_point(&r, s0, CYLSTAB_EQ_START, &pt0);
    st = run_both(&r, s0, &pt0, out, diag);
  }
  run_free(&r);
  return st;
}

/* The right singular vector of A (m x m) of the smallest singular value. */
static int smallest_singular(const double *A, size_t m, double *v,
                             cylstab_diag *diag) {
  double *a = malloc((2 * m * m + 2 * m) * sizeof *a);
  if (a == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "eqcont", 0,
                            "out of memory");
  double *vt = a + m * m, *s = vt + m * m, *sup = s + m;
  memcpy(a, A, m * m * sizeof *a);
  lapack_int lm = (lapack_int)m;
  double u1;
  lapack_int info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', lm, lm, a, lm, s,
                                   &u1, 1, vt, lm, sup);
  if (info != 0) {
    free(a);
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "dgesvd", (int)info,
                            "singular value decomposition at the branch "
                            "point failed (info %d)",
                            (int)info);
  }
  for (size_t j = 0; j < m; j++)
    v[j] = vt[(m - 1) + j * m];
  free(a);
  return CYLSTAB_OK;
}

int cylstab_eqcont_switch(const cylstab_ode *ode, const cylstab_eqbranch *from,
                          size_t i, const cylstab_eqcont_opts *opts,
                          cylstab_eqbranch *out, cylstab_diag *diag) {
  branch_init(out, ode != NULL ? ode->n : 0);
  int st = check_opts(ode, opts, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (from == NULL || i >= from->n || from->n_state != ode->n ||
      from->pts[i].type != CYLSTAB_EQ_BP || !from->pts[i].located)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "eqcont", 0,
                            "point %zu is not a located branch point of a "
                            "branch of this system",
                            i);
  eq_run r;
  if ((st = run_init(&r, ode, opts, out, diag)) != CYLSTAB_OK)
    return st;
  size_t n = r.n, m = r.m;
  node *s0 = &r.nodes[N_TRY];
  memcpy(s0->u, cylstab_eqbranch_state(from, i), n * sizeof *s0->u);
  s0->u[n] = from->pts[i].p;
  const double *t_bp = from->t + i * m;
  st = jac_ext(&r, s0->u, r.M);
  if (st != CYLSTAB_OK)
    st = cylstab_diag_set(diag, st, r.fail.where, 0, "%s", r.fail.message);
  if (st == CYLSTAB_OK) {
    for (size_t k = 0; k < m; k++)
      r.M[n + k * m] = t_bp[k];
    st = smallest_singular(r.M, m, s0->t, diag);
  }
  if (st == CYLSTAB_OK) {
    /* the largest component positive (then the first of equal ones) */
    size_t big = 0;
    for (size_t k = 1; k < m; k++)
      if (fabs(s0->t[k]) > fabs(s0->t[big]))
        big = k;
    if (s0->t[big] < 0.0)
      for (size_t k = 0; k < m; k++)
        s0->t[k] = -s0->t[k];
    st = spectrum(&r, s0, diag); /* r.Jx: f_x at the BP */
  }
  if (st == CYLSTAB_OK) {
    s0->g_lp = NAN; /* dp/ds ~ 0 at the BP: no sign to compare */
    s0->g_bp = NAN; /* [f_x f_p; t^T] singular there */
    s0->residual = f_norm(&r, s0->u);
    cylstab_eq_point pt0;
    fill_point(&r, s0, CYLSTAB_EQ_START, &pt0);
    snprintf(pt0.note, sizeof pt0.note, "the branch point %s",
             from->pts[i].label);
    st = run_both(&r, s0, &pt0, out, diag);
  }
  run_free(&r);
  return st;
}
