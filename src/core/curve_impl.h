/* Private to the two-parameter curves (curve.c, curve_hopf.c,
 * curve_cycle.c, curve_cond.c, curve_flow.c, curve_linalg.c): the interface
 * between the continuation driver and a defining system, and the helpers
 * the systems share. */
#ifndef CYLSTAB_CURVE_IMPL_H
#define CYLSTAB_CURVE_IMPL_H

#include "cylstab/core/curve.h"
#include "cylstab/core/integrate.h"

#include <stddef.h>

#define CURVE_PI 3.14159265358979323846

/* ---- q, set through the problem's callback (curve.c) ------------------ */
typedef struct curve_q {
  cylstab_curve_set_q_fn set_q;
  void *user;
  double cur; /* the value last set (NAN: none yet) */
} curve_q;

/* Set q (nothing when unchanged); CYLSTAB_ERR_RHS if the callback
 * refuses. */
int curve_q_set(curve_q *c, double q, cylstab_diag *diag);

/* ---- a defining system as the driver (curve.c) sees it ----------------
 * z: the continuation vector (nz values, p at ip, q at iq). "The last
 * corrected point" is the z of the last successful correct(); tangent,
 * tests, genuine and fill refer to it. correct() uses the references
 * (borders, phase, ...) set by the last accept() and never changes them;
 * accept(z) may be called for any corrected z (the system re-evaluates
 * when z is not the last corrected point). */
typedef struct curve_sys {
  void *self;
  size_t nz, ip, iq;
  size_t ntest;
  int test_label[CYLSTAB_CURVE_MAX_TESTS];
  /* z_init: the first iterate (NULL: z_pred); the equations are those of
   * z_pred and t whatever it is */
  int (*correct)(void *self, const double *z_pred, const double *z_init,
                 const double *t, const double *w, double *z, long *iters,
                 double *res, cylstab_diag *diag);
  /* precise: at the start and while locating (central differences where
   * the system would otherwise reuse or take forward differences) */
  int (*tangent)(void *self, const double *z, const double *t_ref,
                 const double *w, int precise, double *t, cylstab_diag *diag);
  int (*tests)(void *self, const double *z, double *g, cylstab_diag *diag);
  int (*genuine)(void *self, size_t k); /* event of test k: 1 genuine */
  int (*fill)(void *self, const double *z, cylstab_curve_point *pt,
              cylstab_diag *diag);
  int (*accept)(void *self, const double *z, cylstab_diag *diag);
  /* the references of the start's accept() back (before the second
   * direction, which must not inherit the first one's) */
  void (*rewind)(void *self);
  /* optional: a check of the corrected start (NULL: none) */
  int (*check_start)(void *self, const double *z, cylstab_diag *diag);
  void (*weights)(void *self, const double *z, double *w);
  /* components compared to decide that the curve closed (NULL: all) */
  const unsigned char *close_mask;
  void (*stats)(void *self, cylstab_curve *c); /* may be NULL */
  void (*destroy)(void *self);
} curve_sys;

/* curve_hopf.c: the Hopf system from its start; *z0 (allocated here, nz
 * values, freed by the caller) the uncorrected start. */
int curve_hopf_sys_create(const cylstab_curve_problem *pb, curve_q *qc,
                          const cylstab_hopf_point *start,
                          const cylstab_curve_opts *opts, curve_sys *sys,
                          double **z0, cylstab_diag *diag);

/* curve_cycle.c: an LPC, PD or NS system from its start. */
int curve_cycle_sys_create(const cylstab_curve_problem *pb, curve_q *qc,
                           int kind, const cylstab_cont_point *start,
                           const cylstab_curve_opts *opts, curve_sys *sys,
                           double **z0, cylstab_diag *diag);

/* ---- small dense linear algebra (curve_linalg.c) ----------------------
 * Column major. LU with partial pivoting that also solves with the
 * transpose (the bordered systems need both). */
int curve_lu_factor(double *a, size_t n, size_t *piv); /* 0, or 1 if
                                                           singular */
void curve_lu_solve(const double *lu, size_t n, const size_t *piv, double *b,
                    int transpose);

/* The last k columns of Q in A^T = Q R (Householder; A rows x cols, rows
 * < cols, k <= cols - rows): an orthonormal basis of the null space of A
 * when A has full row rank. N: cols x k. work: cols * (rows + 1) + cols
 * doubles. */
void curve_nullspace(const double *A, size_t rows, size_t cols, size_t k,
                     double *N, double *work);

/* Orthonormalize the k columns of V (n x k) by modified Gram-Schmidt;
 * 1 if they are dependent. */
int curve_orth(double *V, size_t n, size_t k);

/* Left and right singular vectors of the k smallest singular values of
 * the n x n matrix B (LAPACK dgesvd): the initial borders. */
int curve_border_svd(const double *B, size_t n, size_t k, double *V, double *W,
                     cylstab_diag *diag);

/* Of the rows of S (nrow x ncol, row i at S[i*ncol..]), the pair (ia, ib)
 * whose 2 x ncol matrix has the largest smallest singular value. */
void curve_pick_pair(const double *S, size_t nrow, size_t ncol, int *ia,
                     int *ib);

/* Null vector of the 2 x 3 (rows == 2) or 1 x 2 (rows == 1) matrix S
 * (row major): the cross product, or (-s1, s0). */
void curve_small_null(const double *S, size_t rows, double *v);

/* ---- segment flows of the cycle curves (curve_flow.c) ------------------ */
typedef struct curve_flow curve_flow;

/* Integrators for ode (copied, user shared) to the shooter's options
 * shoot (integ, var_iteration): the state, the variational system (state,
 * Phi, d phi/dp) and the state with kt tangent vectors. */
int curve_flow_create(const cylstab_ode *ode,
                      const cylstab_periodic_opts *shoot, size_t kt,
                      curve_flow **out, cylstab_diag *diag);
void curve_flow_free(curve_flow *fl);

/* x1 = phi(x0, dt; p). */
int curve_flow_state(curve_flow *fl, const double *x0, double dt, double p,
                     double *x1, cylstab_diag *diag);
/* The variational flow: end state, Phi (n x n), d phi/dp (n). */
int curve_flow_var(curve_flow *fl, const double *x0, double dt, double p,
                   double *x1, double *Phi, double *zp, cylstab_diag *diag);
/* The state and the kt vectors U (n x kt) carried by the linearization:
 * x1 and U1 = Phi U. */
int curve_flow_tan(curve_flow *fl, const double *x0, const double *U, double dt,
                   double p, double *x1, double *U1, cylstab_diag *diag);
/* Counts of the flows so far: var, tan, state. */
void curve_flow_counts(const curve_flow *fl, size_t *var, size_t *tan,
                       size_t *state);

/* ---- the bordered conditions of the cycle curves (curve_cond.c) -------- */
#define COND_NMAX CYLSTAB_ORBIT_MAX_N
typedef struct curve_cond {
  int kind;
  size_t n, nb, k, kt; /* state, size of B, border width, vectors of dM */
  double V[(COND_NMAX + 1) * 2], W[(COND_NMAX + 1) * 2]; /* borders */
  double Phi[(COND_NMAX + 1) * 2], Psi[(COND_NMAX + 1) * 2];
  double G[4]; /* G_ij at G[i * k + j] */
  double B[(COND_NMAX + 1) * (COND_NMAX + 1)];
  double lu[(COND_NMAX + 3) * (COND_NMAX + 3)];
  size_t piv[COND_NMAX + 3];
} curve_cond;

void curve_cond_init(curve_cond *c, int kind, size_t n);
/* Borders from the singular vectors of B at (M, f0, kappa). */
int curve_cond_borders_init(curve_cond *c, const double *M, const double *f0,
                            double kappa, cylstab_diag *diag);
/* G, Phi, Psi at (M, f0 = f(x_0), kappa); 1 if the bordered matrix is
 * singular or G not finite. */
int curve_cond_eval(curve_cond *c, const double *M, const double *f0,
                    double kappa);
/* The kt vectors (n x kt) whose images under dM the derivative needs. */
void curve_cond_vectors(const curve_cond *c, const double *M, double *U);
/* dG (k x k) from dMU = dM U and df0 (LPC) along one perturbation. */
void curve_cond_dg(const curve_cond *c, const double *M, double kappa,
                   const double *dMU, const double *df0, double *dG);
/* NS: dG/dkappa. */
void curve_cond_dkappa(const curve_cond *c, const double *M, double *dG);
/* Borders from the last Phi, Psi (orthonormalized); 1 if degenerate. */
int curve_cond_borders_update(curve_cond *c);
/* The largest norm of a column of Phi, Psi: 1 when the borders fit the
 * null vectors exactly, growing as they drift apart. */
double curve_cond_growth(const curve_cond *c);

/* The names of p and q in messages (opts->p_name, q_name of a
 * cylstab_curve_opts; "p", "q" when the caller gave none). */
#define PN(o) ((o)->p_name != NULL ? (o)->p_name : "p")
#define QN(o) ((o)->q_name != NULL ? (o)->q_name : "q")

#endif
