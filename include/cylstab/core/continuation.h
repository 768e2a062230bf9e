/* cylstab/core/continuation.h — pseudo-arclength continuation of a branch of
 * periodic orbits in the parameter p of a cylstab_ode, with step-size
 * control and the detection and location of cycle bifurcations.
 *
 * Unknowns u = (x_0 .. x_{M-1}, T, p) of the shooting system
 * (cylstab/periodic.h). Each step predicts along the tangent,
 * u_pred = u + ds t, and corrects with KINSOL on the shooting equations
 * plus sum_k w_k t_k (u_k - u_pred_k) = 0. Weights: 1/M on each state
 * component (the M segment states count as one state), 1/T^2 on the
 * period (relative change), 1 on p. Step control: a failed correction
 * halves ds (below cont_ds_min the branch stops and says why); a
 * correction of <= 2 Newton iterations grows ds by 1.5, >= 6 iterations
 * shrinks it by 0.7, within [cont_ds_min, cont_ds_max]; a corrected point
 * further than 2 ds from the predictor is rejected like a failure (branch
 * jumping). A branch whose p stays within cont_locate_tol over 50
 * accepted points with no fold among them makes no progress and stops
 * (end status CYLSTAB_NOT_CONVERGED, the reason says so).
 *
 * Test functions between consecutive points (the trivial multiplier left
 * out; counts use floquet_tol):
 *   LPC  fold of cycles: dp/ds of the tangent changes sign;
 *   PD   period doubling: the number of real multipliers < -1 changes;
 *        located on mu + 1 of that real multiplier;
 *   NS   Neimark-Sacker (torus): the number of complex multipliers with
 *        |mu| > 1 changes; located on |mu| - 1 of that complex pair; its angle
 * arg(mu) in (0, pi); H    a fold located on an orbit smaller than 1% of the
 * largest orbit of the branch: the amplitude passes through zero there, the
 *        branch has reached a Hopf point of the equilibrium and stops;
 *   SC   the number of unstable multipliers changes without one of the
 *        above (e.g. a real multiplier through +1 that is not a fold):
 *        marked at the later point, not located.
 * Location: Illinois secant/bisection in the arclength on the step,
 * each evaluation a corrected point, until the bracket is narrower than
 * cont_locate_tol (which bounds the width in p, |dp/ds| <= 1). Each
 * located point is inserted into the branch with its type. A point that is
 * detected but cannot be located (a Newton failure inside the step) is
 * still inserted, as the end of the step (for H: the smaller orbit of the
 * two ends) with located = 0 and the reason in note. */
#ifndef CYLSTAB_CORE_CONTINUATION_H
#define CYLSTAB_CORE_CONTINUATION_H

#include "cylstab/core/errors.h"
#include "cylstab/core/periodic.h"

#include <stddef.h>

typedef enum cylstab_point_type {
  CYLSTAB_PT_REGULAR = 0,
  CYLSTAB_PT_START, /* "START": the orbit the branch was started from */
  CYLSTAB_PT_EP,    /* "EP": end at a range limit (solved at the limit) */
  CYLSTAB_PT_MX,    /* "MX": last point before a failure or max points */
  CYLSTAB_PT_LPC,   /* "LPC": fold of cycles */
  CYLSTAB_PT_PD,    /* "PD": period doubling */
  CYLSTAB_PT_NS,    /* "NS": Neimark-Sacker */
  CYLSTAB_PT_SC,    /* "SC": stability change (not located) */
  CYLSTAB_PT_H      /* "H": the branch shrank onto a Hopf point */
} cylstab_point_type;

/* "", "START", "EP", "MX", "LPC", "PD", "NS", "SC", "H" */
const char *cylstab_point_type_name(int type);

typedef struct cylstab_cont_point {
  cylstab_orbit orbit; /* converged, with multipliers and profile */
  int type;            /* cylstab_point_type */
  double angle;        /* NS: arg of the critical multiplier, rad */
  double critical;     /* PD/NS: the test function at the located point */
  double dp_ds;        /* p-component of the tangent */
  int located;         /* special points: 1 located on the test function,
                          0 only detected (orbit = a step end) */
  char note[400];      /* why a detected point was not located */
} cylstab_cont_point;

typedef struct cylstab_branch {
  size_t n, cap;
  cylstab_cont_point *pts; /* ordered along the branch, p decreasing part
                              first when both directions were run */
  /* per direction (0: towards lower p first, 1: higher p): CYLSTAB_OK if
   * it reached a range limit, a negative status if it stopped on a
   * failure, CYLSTAB_NOT_CONVERGED if it hit cont_max_points or collapsed
   * onto an equilibrium; reason in words. -1 direction not run: status
   * CYLSTAB_OK, reason "". */
  int end_status[2];
  char end_reason[2][512];
  long newton_iters;   /* over all Newton solves, located points included */
  size_t solves;       /* Newton solves (steps, retries, location, ends) */
  size_t corrections;  /* accepted corrections */
  size_t failed_steps; /* corrections that failed and were retried */
} cylstab_branch;

typedef struct cylstab_cont_opts {
  double ds, ds_min, ds_max;
  size_t max_points; /* per direction */
  double p_min, p_max;
  double locate_tol;
  int direction;      /* +1: increasing p, -1: decreasing, 0: both */
  const char *p_name; /* p in messages (NULL: "p"; the tool gives "nu" or
                         the --par KEY) */
  /* called after each accepted point (may be NULL) */
  void (*progress)(const cylstab_cont_point *pt, void *data);
  void *progress_data;
} cylstab_cont_opts;

/* The documented defaults (reasons in continuation.c): ds 0.02 within
 * [1e-6, 0.1], 2000 points per direction, special points located to 1e-8,
 * both directions; the range [p_min, p_max] is the caller's. */
void cylstab_cont_opts_default(double p_min, double p_max,
                               cylstab_cont_opts *out);

/* Continue the branch through start (a converged orbit from
 * cylstab_periodic_solve, p_min <= start->p <= p_max) with the shooter s.
 * out is initialized here and must be freed with cylstab_branch_free even
 * on failure. Returns CYLSTAB_OK when the branch was computed (how each
 * direction ended is in out->end_status/end_reason: a failure there is
 * reported, not hidden); a negative status only when nothing could be
 * computed (bad input, no tangent at the start, out of memory). */
int cylstab_continue(cylstab_shooter *s, const cylstab_orbit *start,
                     const cylstab_cont_opts *opts, cylstab_branch *out,
                     cylstab_diag *diag);

void cylstab_branch_free(cylstab_branch *b);

/* The Hopf point h as the zero-amplitude end of a branch: the "orbit" is
 * the equilibrium x_H with period 2 pi / omega, its multipliers those of
 * the constant solution (exp(A T), the critical pair at 1), type H,
 * located (by the Hopf refinement). Inserted before the first point when
 * h->p lies below the branch's first p, after the last one otherwise. */
int cylstab_branch_add_hopf(cylstab_shooter *s, const cylstab_hopf_point *h,
                            cylstab_branch *b, cylstab_diag *diag);

/* Largest modulus among the nontrivial multipliers of an orbit. */
double cylstab_orbit_max_nontrivial(const cylstab_orbit *o);

#endif
