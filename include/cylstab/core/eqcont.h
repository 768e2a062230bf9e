/* cylstab/core/eqcont.h — pseudo-arclength continuation of a branch of
 * equilibria f(x; p) = 0 of a cylstab_ode in its parameter p, with the
 * detection and location of its codimension-one points: LP (fold), BP
 * (branch point) and H (Hopf, with omega and l1), and the switch onto the
 * other branch through a BP.
 *
 * The problem. The continued parameter is the ODE's p: a model with a
 * vector of named parameters maps p onto the one being continued in its
 * callbacks (the cylinder's parmodel.h does so for any numeric key at a
 * fixed speed, its plain ODE for nu), so this engine never names a
 * parameter or a model.
 *
 * Unknowns u = (x, p), n + 1 of them, the Euclidean norm unweighted. A step
 * predicts along the unit tangent t, u_pred = u + ds t, and corrects with
 * KINSOL (newton.h) on f(x; p) = 0 plus t . (v - u_pred) = 0. The tangent
 * at a point solves [f_x f_p; t_prev^T] w = e_{n+1} (f_x the ODE's
 * Jacobian, f_p by central differences), normalized: the orientation goes
 * on continuously through folds and branch points. Step control (the
 * factors of continuation.h): a failed correction halves ds (below ds_min
 * the branch stops and says why); a correction of <= 2 Newton iterations
 * grows ds by 1.5, >= 6 shrinks it by 0.7, within [ds_min, ds_max]; a
 * corrected point further than 2 ds from its predictor is rejected like a
 * failure (branch jumping).
 *
 * Test functions between consecutive points:
 *   LP  dp/ds, the tangent's p-component, changes sign (a real eigenvalue
 *       through 0 with the parameter turning);
 *   BP  det [f_x f_p; t^T] changes sign (f_x singular while p goes on: the
 *       extended Jacobian [f_x f_p] loses rank, another branch crosses);
 *   H   a complex pair (|Im| > hopf.imag_min relative) changes the sign of
 *       its real part, tracked by the nearest eigenvalue; omega and l1 at
 *       the located point by cylstab_hopf_analyse (hopf.h).
 * Location: Illinois secant/bisection on the arclength s of the step (each
 * evaluation a corrected point on t . (v - u) = s) until the bracket in s
 * is narrower than locate_tol; |dp/ds| <= 1, so that also bounds the width
 * in p (at a fold far below it: p is quadratic in s there). A point that
 * is detected but cannot be located is inserted as the later end of its
 * step with located = 0 and the reason in note.
 *
 * Ends (per direction): EP, the range end [p_min, p_max] crossed, solved at
 * the end value (end status CYLSTAB_OK); a closed loop, the branch back at
 * its start travelling the same way (CYLSTAB_OK, "closed"); MX after
 * max_points points (CYLSTAB_NOT_CONVERGED) or a step below ds_min (the
 * failure's negative status); MX is then the last point reached. */
#ifndef CYLSTAB_CORE_EQCONT_H
#define CYLSTAB_CORE_EQCONT_H

#include "cylstab/core/errors.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/ode.h"

#include <stddef.h>

typedef enum cylstab_eq_point_type {
  CYLSTAB_EQ_REGULAR = 0,
  CYLSTAB_EQ_START, /* "START": where the branch was started */
  CYLSTAB_EQ_EP,    /* "EP": end at a range limit (solved at the limit) */
  CYLSTAB_EQ_MX,    /* "MX": last point before a failure or max points */
  CYLSTAB_EQ_LP,    /* "LP": fold (limit point) */
  CYLSTAB_EQ_BP,    /* "BP": branch point */
  CYLSTAB_EQ_H      /* "H": Hopf point */
} cylstab_eq_point_type;

/* "", "START", "EP", "MX", "LP", "BP", "H" */
const char *cylstab_eq_point_type_name(int type);

typedef struct cylstab_eq_point {
  double p;
  int type;        /* cylstab_eq_point_type */
  int ordinal;     /* 1, 2, ... per type along the branch (START: 0) */
  char label[16];  /* type and ordinal, "LP1", "BP1", "H2", "EP1", ...;
                      "START"; "" for a regular point */
  int located;     /* special points: 1 located on the test function, 0
                      only detected (then a step end, note says why) */
  int n_unstable;  /* eigenvalues with Re > zero_tol max(1, |lambda|) */
  double dp_ds;    /* the tangent's p-component */
  double bp_test;  /* det [f_x f_p; t^T] (NAN where t is not defined) */
  double omega;    /* H: Im lambda of the critical pair; NAN otherwise */
  double l1;       /* H: first Lyapunov coefficient (hopf.h's
                      normalization; NAN if not computed, note says why) */
  double residual; /* max-norm of f at the point */
  char note[200];
} cylstab_eq_point;

typedef struct cylstab_eqbranch {
  size_t n_state;        /* n */
  size_t n, cap;         /* points */
  cylstab_eq_point *pts; /* ordered along the branch: the part run with
                            the tangent reversed first, reversed */
  double *x;             /* n_state values per point */
  double *t;             /* n_state + 1 per point: the unit tangent
                            (dx/ds, dp/ds) */
  /* per direction (0: the start tangent reversed, 1: as it is; the start
   * tangent has dp/ds > 0 unless it starts on a BP's other branch): as
   * in continuation.h; direction not run: CYLSTAB_OK, reason "". */
  int end_status[2];
  char end_reason[2][320];
  long newton_iters;
  size_t solves, failed_steps;
} cylstab_eqbranch;

typedef struct cylstab_eqcont_opts {
  double ds, ds_min, ds_max;
  size_t max_points; /* per direction */
  double p_min, p_max;
  double locate_tol; /* bracket width in s */
  double newton_tol; /* residual max-norm accepted (KINSOL ftol) */
  long newton_max_iter;
  double dp_rel;   /* step of the f_p differences, relative to max(1,|p|) */
  double zero_tol; /* Re lambda > zero_tol max(1, |lambda|) is unstable */
  int direction;   /* +1: the start tangent, -1: reversed, 0: both */
  cylstab_hopf_opts hopf; /* imag_min and the l1 differences */
  /* called after each accepted point (may be NULL) */
  void (*progress)(const cylstab_eq_point *pt, void *data);
  void *progress_data;
} cylstab_eqcont_opts;

/* ds 0.02 in [1e-6, 0.1], 2000 points per direction, locate_tol 1e-8,
 * newton_tol 1e-12, 100 iterations (newton.h's reasons), dp_rel 1e-6
 * (central differences: error ~ dp_rel^2 |f_ppp|, rounding ~ eps /
 * dp_rel, both ~1e-11 relative), zero_tol 1e-9 (hopf.h's re_zero), both
 * directions, cylstab_hopf_opts_default; [p_min, p_max] the caller's. */
void cylstab_eqcont_opts_default(double p_min, double p_max,
                                 cylstab_eqcont_opts *out);

/* The branch through the equilibrium near x0 at p0 (p_min <= p0 <= p_max):
 * x0 refined by Newton at p0 first (x alone), then continued. out is
 * initialized here and must be freed with cylstab_eqbranch_free even on
 * failure. Returns CYLSTAB_OK when the branch was computed (how each
 * direction ended is in end_status / end_reason); a negative status when
 * nothing could be computed: bad input (CYLSTAB_ERR_INPUT), no equilibrium
 * near x0 (CYLSTAB_ERR_NOCONV), f_x singular at the start (no tangent:
 * CYLSTAB_ERR_INPUT, start elsewhere), out of memory. */
int cylstab_eqcont(const cylstab_ode *ode, double p0, const double *x0,
                   const cylstab_eqcont_opts *opts, cylstab_eqbranch *out,
                   cylstab_diag *diag);

/* The other branch through the located BP point i of the branch from (run
 * with ode): the direction of the null space of [f_x f_p] there orthogonal
 * to the branch's tangent (the right singular vector of [f_x f_p; t^T] of
 * the smallest singular value, LAPACK dgesvd), its largest component made
 * positive, continued both ways (or as opts->direction says) from the BP,
 * which is the new branch's START. Returns as cylstab_eqcont;
 * CYLSTAB_ERR_INPUT when point i is not a located BP. */
int cylstab_eqcont_switch(const cylstab_ode *ode, const cylstab_eqbranch *from,
                          size_t i, const cylstab_eqcont_opts *opts,
                          cylstab_eqbranch *out, cylstab_diag *diag);

/* The state of point i (n_state values). */
const double *cylstab_eqbranch_state(const cylstab_eqbranch *b, size_t i);

void cylstab_eqbranch_free(cylstab_eqbranch *b);

#endif
