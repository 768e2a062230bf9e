/* Pseudo-arclength continuation of periodic orbits, step control, test
 * functions and location of cycle bifurcations (LPC, PD, NS). */
#include "cylstab/core/continuation.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Step control factors (see the header). */
#define DS_GROW 1.5
#define DS_SHRINK 0.7
#define EASY_ITERS 2
#define HARD_ITERS 6
/* A corrected point further than this many ds from its predictor is a
 * jump to another branch: rejected. */
#define JUMP_FACTOR 2.0
/* Most secant/bisection steps when locating a special point (the bracket
 * at least halves every second step: 2^-30 of a step is below any useful
 * cont_locate_tol). */
#define LOCATE_MAX 60
/* A branch whose every component varies by less than this over the period
 * has collapsed onto an equilibrium (a Hopf point): the shooting problem
 * degenerates there, so the branch stops and says so. */
#define COLLAPSE_RANGE 1e-7
/* A fold located on an orbit smaller than this fraction of the largest
 * orbit of the branch is the branch reaching a Hopf point (the amplitude
 * passes through zero there and p(s) turns). */
#define HOPF_FRACTION 0.01
/* ... or smaller than this fraction of the larger orbit at the ends of its
 * step (a genuine fold changes the size little within a step). */
#define HOPF_STEP_FRACTION 0.25
/* When a fold cannot be located (Newton fails next to the equilibrium) and
 * the smaller orbit at the ends of its step is below this fraction of the
 * largest orbit of the branch, it is taken as a Hopf point (not located). */
#define HOPF_SMALL 0.3

/* A branch whose p stays within cont_locate_tol (relative to max(1, |p|))
 * over this many accepted points, with no fold (dp/ds changing sign) among
 * them, is not being followed: its steps are at the round-off of the
 * points (cont_ds = 1e-300 gave 4001 points all at the start's p). It
 * stops and says so. 50 points at the default smallest step 1e-6 cover an
 * arclength of 5e-5, which moves p by far more than 1e-8 anywhere but at
 * a fold. */
#define STALL_POINTS 50

const char *cylstab_point_type_name(int type) {
  switch (type) {
  case CYLSTAB_PT_START:
    return "START";
  case CYLSTAB_PT_EP:
    return "EP";
  case CYLSTAB_PT_MX:
    return "MX";
  case CYLSTAB_PT_LPC:
    return "LPC";
  case CYLSTAB_PT_PD:
    return "PD";
  case CYLSTAB_PT_NS:
    return "NS";
  case CYLSTAB_PT_SC:
    return "SC";
  case CYLSTAB_PT_H:
    return "H";
  default:
    return "";
  }
}

void cylstab_cont_opts_default(double p_min, double p_max,
                               cylstab_cont_opts *out) {
  memset(out, 0, sizeof *out);
  /* ds 0.02, within [1e-6, 0.1]: the first step a small fraction of an O(1)
   * parameter range; the control grows it on easy corrections; below 1e-6
   * the branch is not being followed but stuck */
  out->ds = 0.02;
  out->ds_min = 1e-6;
  out->ds_max = 0.1;
  /* a bound on the work of one direction, far above a smooth branch's
   * hundred points */
  out->max_points = 2000;
  out->p_min = p_min;
  out->p_max = p_max;
  /* special points to 1e-8 in the parameter: two orders above the
   * Newton tolerance's effect on the test functions */
  out->locate_tol = 1e-8;
  out->direction = 0;
}

void cylstab_branch_free(cylstab_branch *b) {
  if (b == NULL)
    return;
  free(b->pts);
  b->pts = NULL;
  b->n = b->cap = 0;
}

double cylstab_orbit_max_nontrivial(const cylstab_orbit *o) {
  double r = 0.0;
  for (size_t i = 0; i < o->n; i++)
    if (i != o->trivial)
      r = fmax(r, hypot(o->mult_re[i], o->mult_im[i]));
  return r;
}

/* Counts of the nontrivial multipliers that define the events. */
/* the name of p in messages (opts->p_name; "p" when the caller gave
 * none) */
#define PN(o) ((o)->p_name != NULL ? (o)->p_name : "p")

static size_t count_pd(const cylstab_orbit *o, double tol) {
  size_t c = 0;
  for (size_t i = 0; i < o->n; i++)
    if (i != o->trivial && o->mult_im[i] == 0.0 && o->mult_re[i] < -1.0 - tol)
      c++;
  return c;
}
static size_t count_ns(const cylstab_orbit *o, double tol) {
  size_t c = 0;
  for (size_t i = 0; i < o->n; i++)
    if (i != o->trivial && o->mult_im[i] != 0.0 &&
        hypot(o->mult_re[i], o->mult_im[i]) > 1.0 + tol)
      c++;
  return c;
}
/* Local test functions, tracking the multiplier whose crossing changed the
 * count: with c = the smaller of the two counts at the ends of the step,
 * PD: mu + 1 of the (c+1)-th most negative real multiplier;
 * NS: |mu| - 1 of the (c/2+1)-th largest complex pair (Im > 0), its angle
 * into *angle. NAN when there is no such multiplier. */
static double test_pd(const cylstab_orbit *o, size_t c) {
  double v[CYLSTAB_ORBIT_MAX_N];
  size_t k = 0;
  for (size_t i = 0; i < o->n; i++)
    if (i != o->trivial && o->mult_im[i] == 0.0)
      v[k++] = o->mult_re[i];
  for (size_t i = 1; i < k; i++) /* ascending */
    for (size_t j = i; j > 0 && v[j - 1] > v[j]; j--) {
      double t = v[j];
      v[j] = v[j - 1];
      v[j - 1] = t;
    }
  return c < k ? v[c] + 1.0 : NAN;
}
static double test_ns(const cylstab_orbit *o, size_t c, double *angle) {
  size_t pair = c / 2, k = 0;
  /* multipliers are sorted by decreasing modulus */
  for (size_t i = 0; i < o->n; i++)
    if (i != o->trivial && o->mult_im[i] > 0.0) {
      if (k++ == pair) {
        if (angle != NULL)
          *angle = atan2(o->mult_im[i], o->mult_re[i]);
        return hypot(o->mult_re[i], o->mult_im[i]) - 1.0;
      }
    }
  return NAN;
}

/* Largest range of a component over the period. */
static double orbit_size(const cylstab_orbit *o) {
  double r = 0.0;
  for (size_t k = 0; k < o->n; k++)
    r = fmax(r, o->xmax[k] - o->xmin[k]);
  return r;
}

static int push(cylstab_cont_point **pts, size_t *n, size_t *cap,
                const cylstab_cont_point *pt) {
  if (*n == *cap) {
    size_t nc = *cap ? 2 * *cap : 64;
    cylstab_cont_point *q = realloc(*pts, nc * sizeof *q);
    if (q == NULL)
      return CYLSTAB_ERR_NOMEM;
    *pts = q;
    *cap = nc;
  }
  (*pts)[(*n)++] = *pt;
  return CYLSTAB_OK;
}

/* Working memory of one continuation run. */
typedef struct run {
  cylstab_shooter *s;
  const cylstab_cont_opts *opts;
  size_t n, m, N;
  double ftol;
  double *u, *t, *w, *upred, *unew, *tnew, *uloc, *tloc, *ep;
  double *ua, *ub, *uguess; /* location: the bracket's ends, the guess */
  cylstab_branch *b;
} run;

static void set_weights(run *r, double T) {
  size_t mn = r->n * r->m;
  for (size_t k = 0; k < mn; k++)
    r->w[k] = 1.0 / (double)r->m;
  r->w[mn] = 1.0 / (T * T);
  r->w[mn + 1] = 1.0;
}

static double wdist(const run *r, const double *a, const double *b) {
  double s = 0.0;
  for (size_t k = 0; k < r->N; k++)
    s += r->w[k] * (a[k] - b[k]) * (a[k] - b[k]);
  return sqrt(s);
}

/* Corrected point at arclength ds from (u, t) into uout, with its orbit
 * (Floquet, profile); Newton from guess (NULL: the predictor u + ds t).
 * With tan_out != NULL also its tangent, computed before the multipliers
 * so that the monodromies of the tangent's Jacobian are reused for them. */
static int correct(run *r, const double *u, const double *t, double ds,
                   const double *guess, double *uout, double *tan_out,
                   cylstab_orbit *o, long *iters, cylstab_diag *diag) {
  size_t N = r->N;
  for (size_t k = 0; k < N; k++)
    r->upred[k] = u[k] + ds * t[k];
  int st = cylstab_shooter_set_phase(r->s, u, u[N - 1], diag);
  if (st != CYLSTAB_OK)
    return st;
  double res = 0.0;
  st = cylstab_shooter_solve_arclength_from(r->s, r->upred, t, r->w,
                                            guess != NULL ? guess : r->upred,
                                            uout, iters, &res, diag);
  r->b->newton_iters += *iters;
  r->b->solves++;
  if (st != CYLSTAB_OK)
    return st;
  if (wdist(r, uout, r->upred) > JUMP_FACTOR * fabs(ds))
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "continuation", 0,
                            "the corrected point is %.3g away from its "
                            "predictor (step %.3g): branch jumping",
                            wdist(r, uout, r->upred), ds);
  if (tan_out != NULL) {
    st = cylstab_shooter_tangent(r->s, uout, t, r->w, tan_out, diag);
    if (st != CYLSTAB_OK)
      return st;
  }
  memset(o, 0, sizeof *o);
  cylstab_orbit_from_u(uout, r->n, r->m, o);
  o->residual = res;
  o->newton_iters = *iters;
  st = cylstab_periodic_floquet(r->s, o, NULL, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_profile(r->s, o, diag);
  return st;
}

/* Locate the zero of a test function on the step from (u, t) of length ds
 * to unew (values g0 at 0 and g1 at ds, opposite signs). kind: LPC, PD or
 * NS. Each evaluation's Newton starts from the point interpolated between
 * the solutions at the ends of the bracket (both on the branch and on the
 * evaluation's arclength hyperplane's family: its error shrinks with the
 * bracket, quadratically in its width). */
static int locate(run *r, int kind, size_t cidx, const double *u,
                  const double *t, double ds, const double *unew, double g0,
                  double g1, cylstab_cont_point *pt, cylstab_diag *diag) {
  size_t N = r->N;
  double a = 0.0, b = ds, ga = g0, gb = g1;
  int side = 0, have = 0;
  cylstab_orbit o;
  memcpy(r->ua, u, N * sizeof *u);
  memcpy(r->ub, unew, N * sizeof *u);
  for (int it = 0; it < LOCATE_MAX; it++) {
    if (have && fabs(b - a) < r->opts->locate_tol)
      break;
    double sm = (a * gb - b * ga) / (gb - ga);
    if (!(sm > fmin(a, b) && sm < fmax(a, b)))
      sm = 0.5 * (a + b);
    double th = (sm - a) / (b - a);
    for (size_t k = 0; k < N; k++)
      r->uguess[k] = r->ua[k] + th * (r->ub[k] - r->ua[k]);
    long iters = 0;
    int st = correct(r, u, t, sm, r->uguess, r->uloc,
                     kind == CYLSTAB_PT_LPC ? r->tloc : NULL, &o, &iters, diag);
    if (st != CYLSTAB_OK)
      return st;
    double angle = 0.0, g;
    if (kind == CYLSTAB_PT_LPC) {
      g = r->tloc[r->N - 1];
    } else if (kind == CYLSTAB_PT_PD) {
      g = test_pd(&o, cidx);
    } else {
      g = test_ns(&o, cidx, &angle);
    }
    if (!isfinite(g))
      return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "locate", 0,
                              "%s test function undefined inside the step",
                              cylstab_point_type_name(kind));
    memset(pt, 0, sizeof *pt);
    pt->orbit = o;
    pt->type = kind;
    pt->located = 1;
    pt->angle = kind == CYLSTAB_PT_NS ? angle : 0.0;
    pt->critical = g;
    pt->dp_ds = kind == CYLSTAB_PT_LPC ? g : NAN;
    have = 1;
    if (g == 0.0)
      break;
    if ((g < 0.0) == (ga < 0.0)) {
      a = sm;
      ga = g;
      memcpy(r->ua, r->uloc, N * sizeof *r->ua);
      if (side == -1)
        gb *= 0.5;
      side = -1;
    } else {
      b = sm;
      gb = g;
      memcpy(r->ub, r->uloc, N * sizeof *r->ub);
      if (side == 1)
        ga *= 0.5;
      side = 1;
    }
  }
  return CYLSTAB_OK;
}

/* Solve at p = p_lim with a guess interpolated between u and unew. */
static int end_point(run *r, const double *u, const double *unew, double p_lim,
                     cylstab_orbit *o, cylstab_diag *diag) {
  size_t N = r->N;
  double pa = u[N - 1], pb = unew[N - 1];
  double th = pb != pa ? (p_lim - pa) / (pb - pa) : 1.0;
  for (size_t k = 0; k < N; k++)
    r->ep[k] = u[k] + th * (unew[k] - u[k]);
  r->ep[N - 1] = p_lim;
  memset(o, 0, sizeof *o);
  cylstab_orbit_from_u(r->ep, r->n, r->m, o);
  int st = cylstab_periodic_solve(r->s, o, diag);
  r->b->solves++;
  if (st == CYLSTAB_OK)
    r->b->newton_iters += o->newton_iters;
  return st;
}

static int collapsed(const cylstab_orbit *o) {
  for (size_t k = 0; k < o->n; k++)
    if (o->xmax[k] - o->xmin[k] > COLLAPSE_RANGE)
      return 0;
  return 1;
}

/* The state of one direction: where its points go, how it ended, and the
 * step control between points. */
typedef struct direction {
  cylstab_cont_point **pts;
  size_t *np, *cap;
  int *end_status;
  char *reason;
  size_t reason_len;
  cylstab_orbit prev; /* the last accepted orbit */
  double ds;
  size_t count;    /* accepted points */
  double size_max; /* largest orbit so far */
  double stall_p;  /* p at the start of the current stall window */
  size_t stall_n;  /* points accepted since then */
  int stall_turn;  /* a fold (dp/ds sign change) since then */
} direction;

/* Append pt to the direction's points and report it to the progress
 * callback. */
static int emit(run *r, direction *dn, const cylstab_cont_point *pt,
                cylstab_diag *diag) {
  int st = push(dn->pts, dn->np, dn->cap, pt);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "continuation", 0, "out of memory");
  if (r->opts->progress != NULL)
    r->opts->progress(pt, r->opts->progress_data);
  return CYLSTAB_OK;
}

/* The direction ends with status st, for the reason in the format. */
static void finish(direction *dn, int st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void finish(direction *dn, int st, const char *fmt, ...) {
  *dn->end_status = st;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(dn->reason, dn->reason_len, fmt, ap);
  va_end(ap);
}

/* The start of a direction: u = the start orbit, its weights, and its
 * tangent oriented along dir * e_p. */
static int start_direction(run *r, const cylstab_cont_point *start, int dir,
                           direction *dn, cylstab_diag *diag) {
  size_t N = r->N;
  dn->prev = start->orbit;
  cylstab_orbit_to_u(&dn->prev, r->u);
  set_weights(r, dn->prev.period);
  memset(r->tnew, 0, N * sizeof *r->tnew);
  r->tnew[N - 1] = (double)dir;
  /* the phase row of the Jacobian: the start's own x_0 as reference (the
   * shooter may hold the reference of another direction's last step) */
  int st = cylstab_shooter_set_phase(r->s, r->u, dn->prev.p, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_shooter_tangent(r->s, r->u, r->tnew, r->w, r->t, diag);
  if (st != CYLSTAB_OK)
    return st;
  dn->ds = r->opts->ds;
  dn->count = 0;
  dn->size_max = orbit_size(&dn->prev);
  dn->stall_p = dn->prev.p;
  dn->stall_n = 0;
  dn->stall_turn = 0;
  *dn->end_status = CYLSTAB_OK;
  dn->reason[0] = '\0';
  return CYLSTAB_OK;
}

/* Values of the test function of kind at the two ends of the step (prev,
 * o) into g0, g1, and c, the smaller of the counts at the ends (PD, NS);
 * returns 1 when they bracket a zero. */
static int event_on_step(const run *r, int kind, const cylstab_orbit *prev,
                         const cylstab_orbit *o, double *g0, double *g1,
                         size_t *c) {
  size_t N = r->N, c0 = 0, c1 = 0;
  *g0 = *g1 = NAN;
  if (kind == CYLSTAB_PT_LPC) {
    *g0 = r->t[N - 1];
    *g1 = r->tnew[N - 1];
  } else if (kind == CYLSTAB_PT_PD) {
    c0 = count_pd(prev, r->ftol);
    c1 = count_pd(o, r->ftol);
  } else {
    c0 = count_ns(prev, r->ftol);
    c1 = count_ns(o, r->ftol);
  }
  *c = c0 < c1 ? c0 : c1;
  if (kind != CYLSTAB_PT_LPC && c0 != c1) {
    *g0 = kind == CYLSTAB_PT_PD ? test_pd(prev, *c) : test_ns(prev, *c, NULL);
    *g1 = kind == CYLSTAB_PT_PD ? test_pd(o, *c) : test_ns(o, *c, NULL);
  }
  return isfinite(*g0) && isfinite(*g1) && (*g0 < 0.0) != (*g1 < 0.0);
}

/* A special point detected on the step but not located (why in dl): the
 * end of the step, with located = 0; a fold next to the equilibrium is
 * taken as the Hopf end (the smaller orbit of the two ends), *hopf_end =
 * 1. */
static void unlocated_event(const run *r, const direction *dn, int kind,
                            size_t c, const cylstab_orbit *o,
                            const cylstab_diag *dl, cylstab_cont_point *lp,
                            int *hopf_end) {
  memset(lp, 0, sizeof *lp);
  lp->orbit = *o;
  lp->type = kind;
  lp->located = 0;
  lp->dp_ds = r->tnew[r->N - 1];
  if (kind == CYLSTAB_PT_NS)
    test_ns(o, c, &lp->angle);
  if (kind == CYLSTAB_PT_LPC &&
      fmin(orbit_size(&dn->prev), orbit_size(o)) < HOPF_SMALL * dn->size_max) {
    lp->orbit = orbit_size(&dn->prev) < orbit_size(o) ? dn->prev : *o;
    lp->type = CYLSTAB_PT_H;
    *hopf_end = 1;
  }
  snprintf(lp->note, sizeof lp->note, "not located: %s", dl->message);
}

/* A located fold is the branch reaching a Hopf point when its orbit is
 * small: p(s) turns where the amplitude passes through zero, and
 * continuing would retrace the branch phase-shifted by half a period. */
static int fold_is_hopf(const direction *dn, const cylstab_orbit *o,
                        const cylstab_cont_point *lp) {
  double sz = orbit_size(&lp->orbit);
  return sz < HOPF_FRACTION * dn->size_max ||
         sz < HOPF_STEP_FRACTION * fmax(orbit_size(&dn->prev), orbit_size(o));
}

/* The special points on the step from dn->prev to o (kept only inside the
 * range), each located and appended: *located = 1 if any was; *hopf_end
 * = 1 when the branch reached a Hopf point (lp is that point). */
static int step_events(run *r, direction *dn, const cylstab_orbit *o,
                       int *located, int *hopf_end, cylstab_cont_point *lp,
                       cylstab_diag *diag) {
  const cylstab_cont_opts *op = r->opts;
  int kinds[3] = {CYLSTAB_PT_LPC, CYLSTAB_PT_PD, CYLSTAB_PT_NS};
  *located = *hopf_end = 0;
  for (int e = 0; e < 3; e++) {
    double g0, g1;
    size_t cm;
    if (!event_on_step(r, kinds[e], &dn->prev, o, &g0, &g1, &cm))
      continue;
    cylstab_diag dl;
    cylstab_diag_clear(&dl);
    int st =
        locate(r, kinds[e], cm, r->u, r->t, dn->ds, r->unew, g0, g1, lp, &dl);
    if (st == CYLSTAB_ERR_NOMEM)
      return cylstab_diag_set(diag, st, "continuation", 0, "out of memory");
    if (st != CYLSTAB_OK) {
      /* detected, not located: never dropped */
      unlocated_event(r, dn, kinds[e], cm, o, &dl, lp, hopf_end);
    } else if (kinds[e] == CYLSTAB_PT_LPC && fold_is_hopf(dn, o, lp)) {
      lp->type = CYLSTAB_PT_H;
      *hopf_end = 1;
    }
    if (lp->orbit.p >= op->p_min && lp->orbit.p <= op->p_max) {
      if ((st = emit(r, dn, lp, diag)) != CYLSTAB_OK)
        return st;
      *located = 1;
    }
    if (*hopf_end)
      break;
  }
  return CYLSTAB_OK;
}

/* The step left the range: the end point solved at the limit, and the
 * direction ends there (or on the failure to solve it). */
static int end_at_limit(run *r, direction *dn, cylstab_diag *diag) {
  const cylstab_cont_opts *op = r->opts;
  double pn = r->unew[r->N - 1];
  double plim = pn > op->p_max ? op->p_max : op->p_min;
  cylstab_cont_point ep;
  memset(&ep, 0, sizeof ep);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = end_point(r, r->u, r->unew, plim, &ep.orbit, &d);
  if (st != CYLSTAB_OK) {
    finish(dn, st, "no orbit at the range limit %s = %.10g: %s", PN(r->opts),
           plim, d.message);
    return CYLSTAB_OK;
  }
  ep.type = CYLSTAB_PT_EP;
  ep.located = 1;
  ep.dp_ds = r->tnew[r->N - 1];
  if ((st = emit(r, dn, &ep, diag)) != CYLSTAB_OK)
    return st;
  finish(dn, CYLSTAB_OK, "reached the range limit %s = %.10g", PN(r->opts),
         plim);
  return CYLSTAB_OK;
}

/* Append the corrected point o (SC when the stability changed without a
 * located special point) and make it the current one; *stop = 1 when the
 * orbit collapsed onto an equilibrium. */
static int accept_point(run *r, direction *dn, const cylstab_orbit *o,
                        int located, int *stop, cylstab_diag *diag) {
  size_t N = r->N;
  cylstab_cont_point pt;
  memset(&pt, 0, sizeof pt);
  pt.orbit = *o;
  pt.located = 1;
  pt.dp_ds = r->tnew[N - 1];
  pt.type = (!located && o->n_unstable != dn->prev.n_unstable)
                ? CYLSTAB_PT_SC
                : CYLSTAB_PT_REGULAR;
  int st = emit(r, dn, &pt, diag);
  if (st != CYLSTAB_OK)
    return st;
  dn->count++;
  if ((r->t[N - 1] > 0.0) != (r->tnew[N - 1] > 0.0))
    dn->stall_turn = 1;
  dn->stall_n++;
  memcpy(r->t, r->tnew, N * sizeof *r->t);
  memcpy(r->u, r->unew, N * sizeof *r->u);
  dn->prev = *o;
  *stop = 0;
  if (dn->stall_n >= STALL_POINTS) {
    double tol = r->opts->locate_tol * fmax(1.0, fabs(o->p));
    if (!dn->stall_turn && fabs(o->p - dn->stall_p) <= tol) {
      (*dn->pts)[*dn->np - 1].type = CYLSTAB_PT_MX;
      finish(dn, CYLSTAB_NOT_CONVERGED,
             "no progress in p: the last %d points stay within %.3g of p = "
             "%.10g (step %.3g, cont_ds_min %.3g): the branch is not being "
             "followed",
             STALL_POINTS, fabs(o->p - dn->stall_p), o->p, dn->ds,
             r->opts->ds_min);
      *stop = 1;
      return CYLSTAB_OK;
    }
    dn->stall_p = o->p;
    dn->stall_n = 0;
    dn->stall_turn = 0;
  }
  if (collapsed(o)) {
    (*dn->pts)[*dn->np - 1].type = CYLSTAB_PT_MX;
    finish(dn, CYLSTAB_NOT_CONVERGED,
           "the orbit collapsed onto an equilibrium (a Hopf point) at "
           "%s = %.10g",
           PN(r->opts), o->p);
    *stop = 1;
  }
  return CYLSTAB_OK;
}

/* Step control after an accepted correction of iters Newton iterations. */
static void adapt_step(run *r, direction *dn, long iters) {
  if (iters <= EASY_ITERS)
    dn->ds = fmin(dn->ds * DS_GROW, r->opts->ds_max);
  else if (iters >= HARD_ITERS)
    dn->ds = fmax(dn->ds * DS_SHRINK, r->opts->ds_min);
}

/* One step of the direction: correct, look for special points on it, end
 * at a Hopf point or a range limit, or accept the point. *stop = 1 when
 * the direction has ended (how: dn->end_status, dn->reason). */
static int direction_step(run *r, direction *dn, int *stop,
                          cylstab_diag *diag) {
  const cylstab_cont_opts *op = r->opts;
  size_t N = r->N;
  *stop = 1;
  long iters = 0;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  cylstab_orbit o;
  set_weights(r, r->u[N - 2]);
  int st =
      correct(r, r->u, r->t, dn->ds, NULL, r->unew, r->tnew, &o, &iters, &d);
  if (st == CYLSTAB_ERR_NOMEM)
    return cylstab_diag_set(diag, st, "continuation", 0, "out of memory");
  if (st != CYLSTAB_OK) {
    r->b->failed_steps++;
    dn->ds *= 0.5;
    if (dn->ds < op->ds_min)
      finish(dn, st,
             "step size below cont_ds_min = %.3g after Newton failures "
             "at %s = %.10g: %s",
             op->ds_min, PN(op), r->u[N - 1], d.message);
    else
      *stop = 0;
    return CYLSTAB_OK;
  }
  r->b->corrections++;
  double pn = r->unew[N - 1];
  int beyond = pn > op->p_max || pn < op->p_min;
  dn->size_max = fmax(dn->size_max, orbit_size(&o));
  int located = 0, hopf_end = 0;
  cylstab_cont_point lp;
  st = step_events(r, dn, &o, &located, &hopf_end, &lp, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (hopf_end) {
    finish(dn, CYLSTAB_NOT_CONVERGED,
           "the orbit shrank onto the equilibrium: Hopf point at %s = "
           "%.10g (period %.10g)%s",
           PN(op), lp.orbit.p, lp.orbit.period,
           lp.located ? ""
                      : ", not located: Newton failed next to the "
                        "equilibrium; p is that of the nearest "
                        "orbit");
    return CYLSTAB_OK;
  }
  if (beyond)
    return end_at_limit(r, dn, diag);
  st = accept_point(r, dn, &o, located, stop, diag);
  if (st == CYLSTAB_OK && !*stop)
    adapt_step(r, dn, iters);
  return st;
}

/* One direction: points appended to (*pts, *np) after the start. */
static int run_direction(run *r, const cylstab_cont_point *start, int dir,
                         cylstab_cont_point **pts, size_t *np, size_t *cap,
                         int *end_status, char *reason, size_t reason_len,
                         cylstab_diag *diag) {
  direction dn;
  memset(&dn, 0, sizeof dn);
  dn.pts = pts;
  dn.np = np;
  dn.cap = cap;
  dn.end_status = end_status;
  dn.reason = reason;
  dn.reason_len = reason_len;
  int st = start_direction(r, start, dir, &dn, diag);
  if (st != CYLSTAB_OK)
    return st;
  for (int stop = 0; !stop;) {
    if (dn.count >= r->opts->max_points) {
      finish(&dn, CYLSTAB_NOT_CONVERGED,
             "stopped after cont_max_points = %zu points at %s = %.10g",
             r->opts->max_points, PN(r->opts), r->u[r->N - 1]);
      break;
    }
    st = direction_step(r, &dn, &stop, diag);
    if (st != CYLSTAB_OK)
      return st;
  }
  if (*end_status != CYLSTAB_OK && *np > 0 &&
      (*pts)[*np - 1].type == CYLSTAB_PT_REGULAR)
    (*pts)[*np - 1].type = CYLSTAB_PT_MX;
  return CYLSTAB_OK;
}

int cylstab_continue(cylstab_shooter *s, const cylstab_orbit *start,
                     const cylstab_cont_opts *opts, cylstab_branch *out,
                     cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  if (!(opts->p_min < opts->p_max) || !(start->p >= opts->p_min) ||
      !(start->p <= opts->p_max))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "continuation", 0,
                            "the start %s = %.10g must lie in the range "
                            "[%.10g, %.10g]",
                            PN(opts), start->p, opts->p_min, opts->p_max);
  if (!(opts->ds_min > 0.0) || !(opts->ds_min <= opts->ds) ||
      !(opts->ds <= opts->ds_max) || opts->max_points < 1 ||
      !(opts->locate_tol > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "continuation", 0,
                            "need 0 < cont_ds_min <= cont_ds <= cont_ds_max, "
                            "cont_max_points >= 1, cont_locate_tol > 0");
  const cylstab_periodic_opts *po = cylstab_shooter_opts(s);
  if (start->n == 0 || start->m != po->segments)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "continuation", 0,
                            "the start orbit does not match the solver");
  run r;
  memset(&r, 0, sizeof r);
  r.s = s;
  r.opts = opts;
  r.n = start->n;
  r.m = start->m;
  r.N = cylstab_shooter_size(s);
  r.ftol = po->floquet_tol;
  r.b = out;
  double *work = calloc(12 * r.N, sizeof *work);
  if (work == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "continuation", 0,
                            "out of memory");
  double *wp = work;
  r.u = wp;
  r.t = (wp += r.N);
  r.w = (wp += r.N);
  r.upred = (wp += r.N);
  r.unew = (wp += r.N);
  r.tnew = (wp += r.N);
  r.uloc = (wp += r.N);
  r.tloc = (wp += r.N);
  r.ep = (wp += r.N);
  r.ua = (wp += r.N);
  r.ub = (wp += r.N);
  r.uguess = (wp += r.N);
  cylstab_cont_point sp;
  memset(&sp, 0, sizeof sp);
  sp.orbit = *start;
  sp.type = CYLSTAB_PT_START;
  sp.located = 1;
  /* down: computed into its own list, then reversed in front */
  cylstab_cont_point *down = NULL, *up = NULL;
  size_t nd = 0, cd = 0, nu = 0, cu = 0;
  int st = CYLSTAB_OK;
  /* a start on a range limit has nothing to continue towards it */
  if (opts->direction <= 0 && start->p <= opts->p_min)
    snprintf(out->end_reason[0], sizeof out->end_reason[0],
             "the start lies on the range limit %s = %.10g", PN(opts),
             opts->p_min);
  else if (opts->direction <= 0)
    st = run_direction(&r, &sp, -1, &down, &nd, &cd, &out->end_status[0],
                       out->end_reason[0], sizeof out->end_reason[0], diag);
  if (st == CYLSTAB_OK && opts->direction >= 0 && start->p >= opts->p_max)
    snprintf(out->end_reason[1], sizeof out->end_reason[1],
             "the start lies on the range limit %s = %.10g", PN(opts),
             opts->p_max);
  else if (st == CYLSTAB_OK && opts->direction >= 0)
    st = run_direction(&r, &sp, +1, &up, &nu, &cu, &out->end_status[1],
                       out->end_reason[1], sizeof out->end_reason[1], diag);
  if (st == CYLSTAB_OK) {
    out->cap = nd + nu + 1;
    out->pts = malloc(out->cap * sizeof *out->pts);
    if (out->pts == NULL)
      st = cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "continuation", 0,
                            "out of memory");
  }
  if (st == CYLSTAB_OK) {
    for (size_t i = 0; i < nd; i++)
      out->pts[out->n++] = down[nd - 1 - i];
    out->pts[out->n++] = sp;
    for (size_t i = 0; i < nu; i++)
      out->pts[out->n++] = up[i];
    /* dp/ds at the start along the direction of the listing */
    cylstab_orbit_to_u(start, r.u);
    set_weights(&r, start->period);
    memset(r.tnew, 0, r.N * sizeof *r.tnew);
    r.tnew[r.N - 1] = 1.0;
    if (cylstab_shooter_set_phase(s, r.u, start->p, NULL) == CYLSTAB_OK &&
        cylstab_shooter_tangent(s, r.u, r.tnew, r.w, r.t, NULL) == CYLSTAB_OK)
      out->pts[nd].dp_ds = r.t[r.N - 1];
  }
  free(down);
  free(up);
  free(work);
  return st;
}

int cylstab_branch_add_hopf(cylstab_shooter *s, const cylstab_hopf_point *h,
                            cylstab_branch *b, cylstab_diag *diag) {
  const cylstab_periodic_opts *po = cylstab_shooter_opts(s);
  if (b->n == 0 || h->n != b->pts[0].orbit.n || !(h->omega > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "branch", 0,
                            "the Hopf point does not match the branch");
  cylstab_cont_point pt;
  memset(&pt, 0, sizeof pt);
  cylstab_orbit *o = &pt.orbit;
  o->n = h->n;
  o->m = po->segments;
  o->p = h->p;
  o->period = 2.0 * 3.14159265358979323846 / h->omega;
  for (size_t i = 0; i < o->m; i++)
    memcpy(o->x + i * o->n, h->x, o->n * sizeof *h->x);
  int st = cylstab_periodic_floquet(s, o, NULL, diag);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_profile(s, o, diag);
  if (st != CYLSTAB_OK)
    return st;
  pt.type = CYLSTAB_PT_H;
  pt.located = 1;
  pt.dp_ds = NAN;
  if (b->n == b->cap) {
    cylstab_cont_point *q = realloc(b->pts, (b->cap + 1) * sizeof *q);
    if (q == NULL)
      return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "branch", 0,
                              "out of memory");
    b->pts = q;
    b->cap++;
  }
  if (h->p < b->pts[0].orbit.p) {
    memmove(b->pts + 1, b->pts, b->n * sizeof *b->pts);
    b->pts[0] = pt;
  } else {
    b->pts[b->n] = pt;
  }
  b->n++;
  return CYLSTAB_OK;
}
