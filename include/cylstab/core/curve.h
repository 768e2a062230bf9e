/* cylstab/core/curve.h — curves of codimension-one bifurcations in a plane
 * of two parameters (p, q), each computed directly by pseudo-arclength
 * continuation of a defining system (as AUTO-07p and MatCont do), with the
 * codimension-two points on them detected and located.
 *
 * The problem: a cylstab_ode whose parameter p is the first parameter,
 * plus a callback that sets the second one, q, in the ODE's user data
 * (for the cylinder: rebuild the model from a parameter set with one key
 * set to q). The run calls it with the ODE's `user`; it must change what
 * every callback of the ODE sees and should be cheap when q is unchanged
 * (a cache of the last value). A run owns a copy of the problem but not
 * the user data: the user data must not be shared between runs that go
 * on at the same time (one per thread). When a run ends (finished or
 * freed) it has set q back to its start value.
 *
 * Curves and their defining systems (references, and why these, in the
 * source files named):
 *
 *  Hopf curve of equilibria (src/core/curve_hopf.c): Govaerts'
 *    minimally augmented system (Govaerts 2000, sec. 4.3.4, as in MatCont's
 *    hopf curve): f(x; p, q) = 0 and two entries of the 2x2 matrix G of
 *      [A^2 + kappa I, W; V^T, 0] [Phi; G] = [0; I_2],   A = f_x,
 *    unknowns (x, p, q, kappa), kappa = omega^2. Passes through
 *    Bogdanov-Takens points (kappa = 0) into neutral saddles (kappa < 0).
 *    Along it: omega and the first Lyapunov coefficient l1 of hopf.h.
 *    Test functions: BT kappa; ZH the product of the eigenvalues other than
 *    the critical pair; HH the product of the sums lambda_i + lambda_j of
 *    those eigenvalues (a neutral-saddle zero is discarded); GH l1.
 *
 *  Cycle curves by multiple shooting (src/core/curve_cycle.c): the M n + 1
 *    shooting and phase equations of periodic.h in the unknowns
 *    (x_0 .. x_{M-1}, T, p, q), plus a minimally augmented condition on the
 *    monodromy matrix M (Govaerts 2000, ch. 6-7; Kuznetsov, Elements of
 *    Applied Bifurcation Theory, 3rd ed., sec. 10.3):
 *      LPC  one scalar g of [[M - I, f(x_0)], [f(x_0)^T, 0]] bordered;
 *      PD   one scalar g of M + I bordered;
 *      NS   two entries of G of M^2 - 2 kappa M + I bordered by 2 columns,
 *           kappa = cos(theta) an extra unknown.
 *    Test functions: NS: R1..R4 (kappa = 1, -1, -1/2, 0), LPNS, PDNS, NSNS
 *    from the other multipliers; PD: LPPD, PDNS; LPC: LPPD, LPNS.
 *
 *  Every curve: "fold", the curve's extremum in q (dq/ds changes sign).
 *
 * Continuation (src/core/curve.c): predictor along the tangent, corrector
 * on the defining system plus sum_k w_k t_k (z_k - z_pred,k) = 0; step
 * control as in continuation.c (a failed correction or one that lands
 * further than 2 ds from its predictor halves ds, down to ds_min; <= 2
 * Newton iterations grow ds by 1.5, >= 6 shrink it by 0.7, within [ds_min,
 * ds_max]); both directions from the start until the curve leaves the box
 * [p_min, p_max] x [q_min, q_max] (the crossing located: "range"), returns
 * to its start ("closed"), turns into neutral saddles ("neutral": a BT on
 * a Hopf curve, R1/R2 on an NS curve, when stop_at_neutral), reaches
 * max_points ("max_points") or fails ("failure": where and why). A test
 * function that changes sign between two points is located by the
 * Illinois secant method in the arclength, each evaluation a corrected
 * point, to a bracket narrower than locate_tol. */
#ifndef CYLSTAB_CORE_CURVE_H
#define CYLSTAB_CORE_CURVE_H

#include "cylstab/core/continuation.h"
#include "cylstab/core/errors.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/ode.h"
#include "cylstab/core/periodic.h"

#include <stddef.h>

/* Set the second parameter q in user (the ODE's user data). Return 0, or
 * non-zero if q is not acceptable (the run then reports the failure). */
typedef int (*cylstab_curve_set_q_fn)(void *user, double q);

typedef struct cylstab_curve_problem {
  cylstab_ode ode;              /* ode.p is ignored: the start gives p */
  cylstab_curve_set_q_fn set_q; /* required */
  double q;                     /* q at the start */
} cylstab_curve_problem;

typedef enum cylstab_curve_kind {
  CYLSTAB_CURVE_HOPF = 0, /* "hopf" */
  CYLSTAB_CURVE_LPC,      /* "lpc": fold of cycles */
  CYLSTAB_CURVE_PD,       /* "pd": period doubling */
  CYLSTAB_CURVE_NS        /* "ns": Neimark-Sacker */
} cylstab_curve_kind;

const char *cylstab_curve_kind_name(int kind);

/* Labels of the points of a curve. */
typedef enum cylstab_curve_label {
  CYLSTAB_CL_REGULAR = 0,
  CYLSTAB_CL_START, /* "START" */
  CYLSTAB_CL_EP,    /* "EP": the crossing of the box boundary */
  CYLSTAB_CL_MX,    /* "MX": last point before a failure or max_points */
  CYLSTAB_CL_FOLD,  /* "fold": extremum of q along the curve */
  CYLSTAB_CL_BT,    /* "BT": Bogdanov-Takens (Hopf curve) */
  CYLSTAB_CL_ZH,    /* "ZH": zero-Hopf, a real eigenvalue through 0 */
  CYLSTAB_CL_HH,    /* "HH": double Hopf, another pair on the axis */
  CYLSTAB_CL_GH,    /* "GH": generalized Hopf (Bautin), l1 = 0 */
  CYLSTAB_CL_R1,    /* "R1".."R4": strong resonances on an NS curve */
  CYLSTAB_CL_R2,
  CYLSTAB_CL_R3,
  CYLSTAB_CL_R4,
  CYLSTAB_CL_LPNS, /* "LPNS": fold-NS (a multiplier through +1 on NS, a
                      pair on the unit circle on LPC) */
  CYLSTAB_CL_PDNS, /* "PDNS": flip-NS */
  CYLSTAB_CL_LPPD, /* "LPPD": fold-flip */
  CYLSTAB_CL_NSNS  /* "NSNS": double NS (another pair on the circle) */
} cylstab_curve_label;

const char *cylstab_curve_label_name(int label);

/* How a direction of a curve ended. */
typedef enum cylstab_curve_end {
  CYLSTAB_CURVE_END_NONE = 0,   /* "": not run */
  CYLSTAB_CURVE_END_RANGE,      /* "range": left the (p, q) box */
  CYLSTAB_CURVE_END_CLOSED,     /* "closed": returned to the start */
  CYLSTAB_CURVE_END_NEUTRAL,    /* "neutral": BT (Hopf) or R1/R2 (NS) */
  CYLSTAB_CURVE_END_MAX_POINTS, /* "max_points" */
  CYLSTAB_CURVE_END_FAILURE     /* "failure": end_status < 0, see reason */
} cylstab_curve_end;

const char *cylstab_curve_end_name(int end);

/* Jacobian of the cycle conditions (cycle curves only; see curve_cycle.c).
 * NEWTON: every Newton iteration differentiates the condition along the
 * three directions that matter (the orbit's correction and the kernel of
 * the shooting Jacobian: one flow of a few tangent vectors each); BROYDEN:
 * along the kernel only at the first iteration of a correction, then
 * Broyden's rank-one update, the orbit's correction still differentiated
 * every iteration (one flow instead of three). */
enum { CYLSTAB_CURVE_JAC_NEWTON = 0, CYLSTAB_CURVE_JAC_BROYDEN = 1 };

typedef struct cylstab_curve_opts {
  double ds, ds_min, ds_max;         /* pseudo-arclength steps */
  size_t max_points;                 /* per direction */
  double p_min, p_max, q_min, q_max; /* the box */
  double p_scale, q_scale; /* typical sizes of p and q: the arclength norm
                              weighs them by 1 / scale^2 (delta ~ 88 next to
                              nu ~ 3 needs q_scale ~ 30) */
  int direction;           /* +1: the way q grows at the start (p if the curve
                              starts parallel to the p axis), -1, 0 both */
  double locate_tol;       /* special points: bracket width in arclength */
  double newton_tol;       /* max-norm of every equation accepted, each
                              row relative to its scale max(1, sum_j
                              |J_ij| |u_j|) (a cycle curve's condition
                              rows, functions of the monodromy, as they
                              are); cycle curves also accept a point whose
                              last Newton correction was at most
                              newton_tol max(1, |z|) in the arclength norm
                              with the shooting, phase and arclength rows
                              within newton_tol (the monodromy's condition
                              at its integration noise: see
                              curve_cycle.c) */
  long newton_max_iter;
  double start_tol;    /* correcting the start at fixed q may move p by at
                          most start_tol max(1, |p|) */
  double close_tol;    /* "closed": the start within close_tol ds of the
                          step that passes it */
  int stop_at_neutral; /* stop at BT (Hopf) and R1/R2 (NS) */
  const char *p_name, *q_name; /* p and q in messages (NULL: "p", "q";
                                  the tool gives "nu" and KEY) */
  double fd_rel;               /* cycles: forward differences of the flow along
                                  a direction of unit weighted norm (Newton) */
  double fd_par_rel;           /* central differences: Hopf: of the Jacobian in
                                  x (along a direction), p and q; cycles: of the
                                  flow in q and along a direction (the precise
                                  tangent at the start and in location) */
  int cycle_jac;               /* CYLSTAB_CURVE_JAC_* */
  double imag_min;        /* |Im| below imag_min max(1, |lambda|) is real */
  int l1_richardson;      /* l1 from hopf.h with its steps and with half its
                             steps, extrapolated (1) or once (0) */
  cylstab_hopf_opts hopf; /* the steps of l1 */
  cylstab_periodic_opts shoot; /* integ (rtol, atol, ...) and floquet_tol
                                  of the shooting; its segments, newton_*
                                  are not used (the start orbit and the
                                  options above decide) */
} cylstab_curve_opts;

/* The documented defaults (reasons in curve.c); the box is the caller's:
 * ds 0.02 in [1e-6, 0.1], p_scale = q_scale = 1, 500 points per
 * direction, both directions, locate_tol 1e-8, newton_tol 1e-10 in at most 20
 * iterations, start_tol 1e-3, close_tol 0.5, stop_at_neutral 1, fd_rel 1e-6,
 * fd_par_rel 1e-5, cycle_jac NEWTON, imag_min 1e-8, l1_richardson 1, hopf and
 * shoot their modules' defaults. */
void cylstab_curve_opts_default(double p_min, double p_max, double q_min,
                                double q_max, cylstab_curve_opts *out);

#define CYLSTAB_CURVE_MAX_TESTS 8

/* One point of a curve: plain data, may be copied. */
typedef struct cylstab_curve_point {
  int label;   /* cylstab_curve_label */
  int located; /* special points: 1 located on the test function, 0 only
                  detected (then the point is the step end, note says why) */
  char note[200];
  double p, q;
  double s;            /* arclength from the start (along the direction) */
  double dp_ds, dq_ds; /* tangent, in the weighted norm of the curve */
  long newton_iters;   /* iterations of the correction that gave it */
  double residual;     /* max-norm of the defining system there (each
                          row relative to its scale, as accepted) */
  double correction;   /* cycle curves: weighted norm of the last Newton
                          correction of that solve relative to max(1,
                          |z|) in that norm, as accepted (0: none
                          needed); 0 on Hopf curves */
  /* The state: the equilibrium (m = 1, period 2 pi / omega) on a Hopf
   * curve, the orbit (its m segment starts, period, Floquet multipliers
   * sorted by decreasing modulus, trivial, n_unstable, stable) on a cycle
   * curve. orbit.p = p. The profile (xmin, xmax, xmean) is not filled. */
  cylstab_orbit orbit;
  double kappa; /* omega^2 (Hopf) or cos(theta) (NS); NAN otherwise */
  double omega; /* Hopf: sqrt(kappa), NAN for a neutral saddle */
  double l1;    /* Hopf: first Lyapunov coefficient, NAN if undefined */
  double angle; /* NS: theta = acos(kappa) in [0, pi], NAN if |kappa| > 1 */
  double eig_re[CYLSTAB_HOPF_MAX_N], eig_im[CYLSTAB_HOPF_MAX_N];
  /* Hopf: eigenvalues of the Jacobian; cycles: the multipliers again */
  size_t n_tests;
  double tests[CYLSTAB_CURVE_MAX_TESTS]; /* the curve's test functions */
} cylstab_curve_point;

typedef struct cylstab_curve {
  int kind;
  size_t n, cap;
  cylstab_curve_point *pts; /* ordered along the curve: the direction -1
                               reversed, the start, the direction +1 */
  size_t i_start;           /* index of the START point */
  /* per direction (0: -1, 1: +1) */
  int end[2];              /* cylstab_curve_end */
  int end_status[2];       /* CYLSTAB_OK, or the failure's status */
  char end_reason[2][512]; /* in words, with where (p, q) and why */
  long newton_iters;       /* over every correction, location included */
  size_t corrections;      /* accepted corrections */
  size_t failed_steps;     /* corrections that failed and were retried */
  size_t solves;           /* Newton solves (steps, retries, location) */
  size_t n_special;        /* points with a label other than REGULAR */
  size_t flows_var;        /* cycles: segment flows of the variational
                              system (state, Phi, d phi/dp) */
  size_t flows_tan;        /* cycles: segment flows of a few tangent
                              vectors (directional derivatives) */
  size_t flows_state;      /* cycles: segment flows of the state alone */
} cylstab_curve;

void cylstab_curve_free(cylstab_curve *c); /* accepts NULL; c reusable */

/* ---- set / iterate / test ---------------------------------------------
 * A run: created from a start (corrected here at fixed q; a start that
 * does not converge or moves by more than start_tol is refused), advanced
 * one step per cylstab_curve_iterate, finished when cylstab_curve_test
 * says so; cylstab_curve_finish moves the curve out. */
typedef struct cylstab_curve_run cylstab_curve_run;

/* A Hopf curve from a Hopf point at q = pb->q (cylstab_hopf_refine or
 * _scan at that q; its x, omega, q_re/q_im, p_re/p_im are used).
 * CYLSTAB_ERR_INPUT: bad options, start outside the box, n mismatch,
 * omega <= 0, not a Hopf point (the correction moved p beyond start_tol);
 * CYLSTAB_ERR_NOCONV: the correction of the start did not converge. On
 * failure *out is NULL and q has been set back to pb->q. */
int cylstab_curve_hopf_set(const cylstab_curve_problem *pb,
                           const cylstab_hopf_point *start,
                           const cylstab_curve_opts *opts,
                           cylstab_curve_run **out, cylstab_diag *diag);

/* An LPC, PD or NS curve (kind) from a special point of a one-parameter
 * branch at q = pb->q (cylstab_continue; start->type must be the same
 * kind; its orbit, and for NS its angle, are used; its m segments are the
 * curve's). Same returns as cylstab_curve_hopf_set; also CYLSTAB_ERR_INPUT
 * when start->type does not match kind, and (NS) when the start's pair is
 * not on the unit circle after the correction. */
int cylstab_curve_cycle_set(const cylstab_curve_problem *pb, int kind,
                            const cylstab_cont_point *start,
                            const cylstab_curve_opts *opts,
                            cylstab_curve_run **out, cylstab_diag *diag);

/* One step of the current direction: a correction accepted (with the
 * special points on its step), or refused and retried with a smaller
 * step, or the end of a direction. Returns CYLSTAB_OK; a negative status
 * only when the run cannot go on at all (out of memory): how a direction
 * ended is not an error of this call but part of the curve. */
int cylstab_curve_iterate(cylstab_curve_run *r, cylstab_diag *diag);

/* CYLSTAB_NOT_CONVERGED while a direction remains, CYLSTAB_OK when done. */
int cylstab_curve_test(const cylstab_curve_run *r);

/* The last point accepted (the start before the first step). */
const cylstab_curve_point *cylstab_curve_last(const cylstab_curve_run *r);

/* The curve so far (both directions, ordered) into out (initialized here,
 * free with cylstab_curve_free), q set back to its start value. May be
 * called before the run is done; the run stays usable. */
int cylstab_curve_finish(cylstab_curve_run *r, cylstab_curve *out,
                         cylstab_diag *diag);

void cylstab_curve_run_free(cylstab_curve_run *r); /* accepts NULL */

/* ---- one call -----------------------------------------------------------
 * Set, iterate until done, finish. out is initialized here and must be
 * freed with cylstab_curve_free, also on failure (then it is empty).
 * Returns the set's failure, or CYLSTAB_OK with the curve (how each
 * direction ended is in out->end*, a failure there is reported, not
 * hidden). */
int cylstab_curve_hopf(const cylstab_curve_problem *pb,
                       const cylstab_hopf_point *start,
                       const cylstab_curve_opts *opts, cylstab_curve *out,
                       cylstab_diag *diag);
int cylstab_curve_cycle(const cylstab_curve_problem *pb, int kind,
                        const cylstab_cont_point *start,
                        const cylstab_curve_opts *opts, cylstab_curve *out,
                        cylstab_diag *diag);

#endif
