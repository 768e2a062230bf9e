/* Hopf points: detection along p, Brent refinement, transversality, and
 * the first Lyapunov coefficient by Kuznetsov's formula with finite
 * differences of the right-hand side. */
#include "cylstab/core/hopf.h"

#include "dense_impl.h"

#include "cylstab/core/equilibria.h"
#include "cylstab/core/linalg.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { NMAX = CYLSTAB_HOPF_MAX_N };

void cylstab_hopf_opts_default(cylstab_hopf_opts *opts) {
  memset(opts, 0, sizeof *opts);
  opts->p_tol = 1e-10;
  opts->max_iter = 200;
  opts->imag_min = 1e-8;
  opts->re_zero = 1e-9;
  opts->dp_rel = 1e-5;
  /* Second differences: truncation ~ h^2 f'''', rounding ~ eps/h^2; the
   * two balance near eps^(1/4) ~ 1e-4. Third differences: h^2 f^(5) vs
   * eps/h^3, balance near eps^(1/5) ~ 7e-4. */
  opts->h2 = 2e-4;
  opts->h3 = 1e-3;
  opts->eq_ftol = 1e-12;
  opts->eq_max_iter = 100;
}

/* ---- multilinear forms by finite differences ------------------------- */

typedef struct fd_ctx {
  const cylstab_ode *ode;
  const double *x;
  size_t n;
  double h2, h3; /* absolute steps for unit (max-norm) directions */
  double f0[NMAX];
  int failed;
} fd_ctx;

static double norm_inf(const double *v, size_t n) {
  double m = 0.0;
  for (size_t i = 0; i < n; i++)
    m = fmax(m, fabs(v[i]));
  return m;
}

static void eval_at(fd_ctx *c, const double *w, double h, double *f) {
  double y[NMAX];
  for (size_t i = 0; i < c->n; i++)
    y[i] = c->x[i] + h * w[i];
  if (c->ode->rhs(0.0, y, c->ode->p, f, c->ode->user) != 0)
    c->failed = 1;
}

/* w = w_in / s with s = its max-norm, returned; 0 (and out zeroed: every
 * derivative along a zero direction is zero) if w_in is zero. */
static double unit_direction(size_t n, const double *w_in, double *w,
                             double *out) {
  double s = norm_inf(w_in, n);
  if (s == 0.0) {
    memset(out, 0, n * sizeof *out);
    return 0.0;
  }
  for (size_t i = 0; i < n; i++)
    w[i] = w_in[i] / s;
  return s;
}

/* D^2 F[w, w] */
static void q2(fd_ctx *c, const double *w_in, double *out) {
  size_t n = c->n;
  double w[NMAX], fp[NMAX], fm[NMAX];
  double s = unit_direction(n, w_in, w, out);
  if (s == 0.0)
    return;
  double h = c->h2;
  eval_at(c, w, h, fp);
  eval_at(c, w, -h, fm);
  for (size_t i = 0; i < n; i++)
    out[i] = s * s * (fp[i] - 2.0 * c->f0[i] + fm[i]) / (h * h);
}

/* D^3 F[w, w, w] */
static void t3(fd_ctx *c, const double *w_in, double *out) {
  size_t n = c->n;
  double w[NMAX], f1[NMAX], f2[NMAX], m1[NMAX], m2[NMAX];
  double s = unit_direction(n, w_in, w, out);
  if (s == 0.0)
    return;
  double h = c->h3;
  eval_at(c, w, h, f1);
  eval_at(c, w, 2.0 * h, f2);
  eval_at(c, w, -h, m1);
  eval_at(c, w, -2.0 * h, m2);
  for (size_t i = 0; i < n; i++)
    out[i] = s * s * s * (f2[i] - 2.0 * f1[i] + 2.0 * m1[i] - m2[i]) /
             (2.0 * h * h * h);
}

/* B(u, v) for real u, v, by polarization. */
static void bform(fd_ctx *c, const double *u, const double *v, double *out) {
  size_t n = c->n;
  double su = norm_inf(u, n), sv = norm_inf(v, n);
  if (su == 0.0 || sv == 0.0) {
    memset(out, 0, n * sizeof *out);
    return;
  }
  double a[NMAX] = {0}, b[NMAX] = {0}, qa[NMAX] = {0}, qb[NMAX] = {0};
  for (size_t i = 0; i < n; i++) {
    a[i] = u[i] / su + v[i] / sv;
    b[i] = u[i] / su - v[i] / sv;
  }
  q2(c, a, qa);
  q2(c, b, qb);
  for (size_t i = 0; i < n; i++)
    out[i] = su * sv * (qa[i] - qb[i]) / 4.0;
}

/* B(u, w) for complex u, w (real and imaginary parts). */
static void bform_c(fd_ctx *c, const double complex *u, const double complex *w,
                    double complex *out) {
  size_t n = c->n;
  double ur[NMAX] = {0}, ui[NMAX] = {0}, wr[NMAX] = {0}, wi[NMAX] = {0};
  double b1[NMAX] = {0}, b2[NMAX] = {0}, b3[NMAX] = {0}, b4[NMAX] = {0};
  for (size_t i = 0; i < n; i++) {
    ur[i] = creal(u[i]);
    ui[i] = cimag(u[i]);
    wr[i] = creal(w[i]);
    wi[i] = cimag(w[i]);
  }
  bform(c, ur, wr, b1);
  bform(c, ui, wi, b2);
  bform(c, ur, wi, b3);
  bform(c, ui, wr, b4);
  for (size_t i = 0; i < n; i++)
    out[i] = (b1[i] - b2[i]) + I * (b3[i] + b4[i]);
}

/* C(q, q, qbar) with q = a + i b:
 *   Re = C(a,a,a) + C(a,b,b) = (4 T(a) + T(a+b) + T(a-b)) / 6,
 *   Im = C(a,a,b) + C(b,b,b) = (T(a+b) - T(a-b) + 4 T(b)) / 6,
 * T(w) = C(w,w,w), from T(a+-b) = T(a) +- 3C(a,a,b) + 3C(a,b,b) +- T(b). */
static void cform_qqqbar(fd_ctx *c, const double *a, const double *b,
                         double complex *out) {
  size_t n = c->n;
  double s[NMAX] = {0}, d[NMAX] = {0}, ta[NMAX] = {0}, tb[NMAX] = {0},
         ts[NMAX] = {0}, td[NMAX] = {0};
  for (size_t i = 0; i < n; i++) {
    s[i] = a[i] + b[i];
    d[i] = a[i] - b[i];
  }
  t3(c, a, ta);
  t3(c, b, tb);
  t3(c, s, ts);
  t3(c, d, td);
  for (size_t i = 0; i < n; i++)
    out[i] = (4.0 * ta[i] + ts[i] + td[i]) / 6.0 +
             I * (ts[i] - td[i] + 4.0 * tb[i]) / 6.0;
}

static double complex cdot(const double complex *p, const double complex *v,
                           size_t n) {
  double complex s = 0.0;
  for (size_t i = 0; i < n; i++)
    s += conj(p[i]) * v[i];
  return s;
}

/* l1 with A (column major) given. q, p already normalized. */
static int l1_core(const cylstab_ode *ode, const double *x, const double *A,
                   double omega, const double complex *q,
                   const double complex *p, const cylstab_hopf_opts *opts,
                   double *l1, cylstab_diag *diag) {
  size_t n = ode->n;
  fd_ctx c;
  memset(&c, 0, sizeof c);
  c.ode = ode;
  c.x = x;
  c.n = n;
  double xs = fmax(1.0, norm_inf(x, n));
  c.h2 = opts->h2 * xs;
  c.h3 = opts->h3 * xs;
  if (ode->rhs(0.0, x, ode->p, c.f0, ode->user) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "cylstab_hopf_l1", 0,
                            "right-hand side fails at the equilibrium");
  double complex qb[NMAX], bqqb[NMAX], bqq[NMAX], w1[NMAX], w2[NMAX], t1[NMAX],
      t2[NMAX], cq[NMAX], m[NMAX * NMAX];
  double a[NMAX] = {0}, b[NMAX] = {0};
  for (size_t i = 0; i < n; i++) {
    qb[i] = conj(q[i]);
    a[i] = creal(q[i]);
    b[i] = cimag(q[i]);
  }
  bform_c(&c, q, qb, bqqb);
  bform_c(&c, q, q, bqq);
  cform_qqqbar(&c, a, b, cq);
  /* w1 = A^{-1} B(q, qbar) */
  double work[4 * NMAX * NMAX + 2 * NMAX], *cols[2 * NMAX];
  sunindextype piv[2 * NMAX];
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++)
      m[i + j * n] = A[i + j * n];
  memcpy(w1, bqqb, n * sizeof *w1);
  if (cylstab_dense_solve_complex(m, n, w1, work, cols, piv) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_l1", 0,
                            "the Jacobian is singular (a zero eigenvalue: "
                            "Bogdanov-Takens or fold-Hopf, l1 undefined)");
  /* w2 = (2 i w I - A)^{-1} B(q, q) */
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++)
      m[i + j * n] = (i == j ? 2.0 * I * omega : 0.0) - A[i + j * n];
  memcpy(w2, bqq, n * sizeof *w2);
  if (cylstab_dense_solve_complex(m, n, w2, work, cols, piv) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_l1", 0,
                            "2 i omega is an eigenvalue (1:2 resonance), l1 "
                            "undefined");
  bform_c(&c, q, w1, t1);
  bform_c(&c, qb, w2, t2);
  if (c.failed)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "cylstab_hopf_l1", 0,
                            "right-hand side fails near the equilibrium "
                            "(finite-difference stencil)");
  double complex s = cdot(p, cq, n) - 2.0 * cdot(p, t1, n) + cdot(p, t2, n);
  *l1 = creal(s) / (2.0 * omega);
  if (!isfinite(*l1))
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "cylstab_hopf_l1", 0,
                            "non-finite Lyapunov coefficient");
  return CYLSTAB_OK;
}

/* q <- q / sqrt(<q,q>), p <- p / conj(<p,q>). */
static int normalize_qp(double complex *q, double complex *p, size_t n) {
  double nq = sqrt(creal(cdot(q, q, n)));
  if (!(nq > 0.0))
    return -1;
  for (size_t i = 0; i < n; i++)
    q[i] /= nq;
  double complex s = cdot(p, q, n);
  if (cabs(s) == 0.0)
    return -1;
  for (size_t i = 0; i < n; i++)
    p[i] /= conj(s);
  return 0;
}

/* q and p from their real and imaginary parts, then normalize_qp. */
static int qp_of_parts(const double *q_re, const double *q_im,
                       const double *p_re, const double *p_im, size_t n,
                       double complex *q, double complex *p) {
  for (size_t i = 0; i < n; i++) {
    q[i] = q_re[i] + I * q_im[i];
    p[i] = p_re[i] + I * p_im[i];
  }
  return normalize_qp(q, p, n);
}

int cylstab_hopf_l1(const cylstab_ode *ode, const double *x, double omega,
                    const double *q_re, const double *q_im, const double *p_re,
                    const double *p_im, const cylstab_hopf_opts *opts,
                    double *l1, cylstab_diag *diag) {
  size_t n = ode->n;
  if (n == 0 || n > NMAX || !(omega > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_l1", 0,
                            "need 0 < n <= %d and omega > 0", NMAX);
  double A[NMAX * NMAX];
  if (cylstab_ode_jacobian(ode, 0.0, x, A) != CYLSTAB_OK)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "cylstab_hopf_l1", 0,
                            "Jacobian fails at the equilibrium");
  double complex q[NMAX], p[NMAX];
  if (qp_of_parts(q_re, q_im, p_re, p_im, n, q, p) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_l1", 0,
                            "q = 0 or <p, q> = 0");
  return l1_core(ode, x, A, omega, q, p, opts, l1, diag);
}

/* ---- eigenvalues along the branch ---------------------------------- */

typedef struct branch {
  cylstab_ode ode;
  size_t n;
  cylstab_hopf_equilibrium_fn eq_fn;
  void *eq_ctx;
  const cylstab_hopf_opts *opts;
  cylstab_eigen_work *ew;
  cylstab_equilibria_solver *es;
  double x[NMAX]; /* last equilibrium */
  double A[NMAX * NMAX];
  double wr[NMAX], wi[NMAX];
  cylstab_diag *diag;
} branch;

static void branch_free(branch *b) {
  cylstab_eigen_work_free(b->ew);
  cylstab_equilibria_solver_free(b->es);
  b->ew = NULL;
  b->es = NULL;
}

static int branch_init(branch *b, const cylstab_ode *tmpl,
                       cylstab_hopf_equilibrium_fn eq_fn, void *eq_ctx,
                       const double *x0, const cylstab_hopf_opts *opts,
                       cylstab_diag *diag) {
  memset(b, 0, sizeof *b);
  if (tmpl == NULL || tmpl->rhs == NULL || tmpl->n < 2 || tmpl->n > NMAX)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf", 0,
                            "need an ODE with 2 <= n <= %d", NMAX);
  b->ode = *tmpl;
  b->n = tmpl->n;
  b->eq_fn = eq_fn;
  b->eq_ctx = eq_ctx;
  b->opts = opts;
  b->diag = diag;
  memcpy(b->x, x0, b->n * sizeof *x0);
  int st = cylstab_eigen_work_create(b->n, &b->ew, diag);
  if (st == CYLSTAB_OK && eq_fn == NULL) {
    cylstab_equilibria_opts eo;
    cylstab_equilibria_opts_default(&eo);
    eo.ftol = opts->eq_ftol;
    eo.max_iter = opts->eq_max_iter;
    st = cylstab_equilibria_solver_create(b->n, &eo, &b->es, diag);
  }
  if (st != CYLSTAB_OK)
    branch_free(b);
  return st;
}

/* Equilibrium at p (from the last one), Jacobian, eigenvalues. */
static int branch_at(branch *b, double p) {
  b->ode.p = p;
  int st;
  if (b->eq_fn != NULL)
    st = b->eq_fn(&b->ode, p, b->x, b->eq_ctx, b->diag);
  else {
    double xn[NMAX];
    st =
        cylstab_equilibria_solve(b->es, &b->ode, b->x, xn, NULL, NULL, b->diag);
    if (st == CYLSTAB_OK)
      memcpy(b->x, xn, b->n * sizeof *xn);
  }
  if (st != CYLSTAB_OK)
    return st;
  if (cylstab_ode_jacobian(&b->ode, 0.0, b->x, b->A) != CYLSTAB_OK)
    return cylstab_diag_set(b->diag, CYLSTAB_ERR_RHS, "cylstab_hopf", 0,
                            "Jacobian fails at p = %.10g", p);
  return cylstab_eigen(b->ew, b->A, b->wr, b->wi, NULL, NULL, b->diag);
}

static int is_complex_up(const branch *b, size_t i) {
  double mag = fmax(1.0, hypot(b->wr[i], b->wi[i]));
  return b->wi[i] > b->opts->imag_min * mag;
}

/* Index of the upper eigenvalue nearest to ref, or -1. */
static long nearest_up(const branch *b, double complex ref) {
  long best = -1;
  double bd = INFINITY;
  for (size_t i = 0; i < b->n; i++) {
    if (!is_complex_up(b, i))
      continue;
    double d = cabs(b->wr[i] + I * b->wi[i] - ref);
    if (d < bd) {
      bd = d;
      best = (long)i;
    }
  }
  return best;
}

/* Delta_{n-1} of the characteristic polynomial of the current A. */
static double hurwitz_nm1(const branch *b) {
  double c[CYLSTAB_ROUTH_MAX + 1];
  cylstab_routh r;
  if (cylstab_charpoly(b->A, b->n, c, NULL) != CYLSTAB_OK ||
      cylstab_routh_compute(c, b->n, 0.0, &r, NULL) != CYLSTAB_OK)
    return NAN;
  return r.hurwitz[b->n - 2];
}

/* ---- analyse ----------------------------------------------------------- */

static int analyse_with(cylstab_eigen_work *ew, const cylstab_ode *ode,
                        const double *x, double omega_hint,
                        const cylstab_hopf_opts *opts, cylstab_hopf_point *out,
                        cylstab_diag *diag) {
  size_t n = ode->n;
  double A[NMAX * NMAX], wr[NMAX], wi[NMAX], vr[NMAX * NMAX], vl[NMAX * NMAX];
  memset(out, 0, sizeof *out);
  if (cylstab_ode_jacobian(ode, 0.0, x, A) != CYLSTAB_OK)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "cylstab_hopf_analyse", 0,
                            "Jacobian fails at p = %.10g", ode->p);
  int st = cylstab_eigen(ew, A, wr, wi, vr, vl, diag);
  if (st != CYLSTAB_OK)
    return st;
  long j = -1;
  double best = INFINITY;
  for (size_t i = 0; i < n; i++) {
    double mag = fmax(1.0, hypot(wr[i], wi[i]));
    if (!(wi[i] > opts->imag_min * mag))
      continue;
    double score = omega_hint > 0.0 ? fabs(wi[i] - omega_hint) : fabs(wr[i]);
    if (score < best) {
      best = score;
      j = (long)i;
    }
  }
  if (j < 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_analyse", 0,
                            "no complex pair at p = %.10g", ode->p);
  size_t jj = (size_t)j;
  double qr[NMAX], qi[NMAX], pr[NMAX], pi_[NMAX];
  cylstab_eigen_vector(vr, wi, n, jj, qr, qi);
  cylstab_eigen_vector(vl, wi, n, jj, pr, pi_);
  double complex q[NMAX], p[NMAX];
  if (qp_of_parts(qr, qi, pr, pi_, n, q, p) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "cylstab_hopf_analyse", 0,
                            "degenerate eigenvectors (<p, q> = 0)");
  out->p = ode->p;
  out->omega = wi[jj];
  out->re_lambda = wr[jj];
  out->dre_dp = NAN;
  out->mode = -1;
  out->n = n;
  out->hurwitz_lo = out->hurwitz_hi = NAN;
  memcpy(out->x, x, n * sizeof *x);
  for (size_t i = 0; i < n; i++) {
    out->q_re[i] = creal(q[i]);
    out->q_im[i] = cimag(q[i]);
    out->p_re[i] = creal(p[i]);
    out->p_im[i] = cimag(p[i]);
  }
  for (size_t i = 0; i < n; i++) {
    if (i == jj || (i == jj + 1 && wi[jj] > 0.0))
      continue; /* the pair itself (dgeev stores lambda, conj lambda) */
    double mag = fmax(1.0, hypot(wr[i], wi[i]));
    if (wr[i] > opts->re_zero * mag)
      out->n_unstable++;
  }
  out->secondary = out->n_unstable > 0;
  st = l1_core(ode, x, A, out->omega, q, p, opts, &out->l1, diag);
  if (st != CYLSTAB_OK)
    return st;
  out->supercritical = out->l1 < 0.0;
  return CYLSTAB_OK;
}

int cylstab_hopf_analyse(const cylstab_ode *ode, const double *x,
                         double omega_hint, const cylstab_hopf_opts *opts,
                         cylstab_hopf_point *out, cylstab_diag *diag) {
  if (ode == NULL || ode->rhs == NULL || ode->n < 2 || ode->n > NMAX)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_analyse", 0,
                            "need an ODE with 2 <= n <= %d", NMAX);
  cylstab_eigen_work *ew = NULL;
  int st = cylstab_eigen_work_create(ode->n, &ew, diag);
  if (st == CYLSTAB_OK)
    st = analyse_with(ew, ode, x, omega_hint, opts, out, diag);
  cylstab_eigen_work_free(ew);
  return st;
}

/* ---- refinement ---------------------------------------------------------- */

/* Re lambda(p) of the tracked pair; updates *ref to the eigenvalue found. */
static int track_re(branch *b, double p, double complex *ref, double *re) {
  int st = branch_at(b, p);
  if (st != CYLSTAB_OK)
    return st;
  long j = nearest_up(b, *ref);
  if (j < 0)
    return cylstab_diag_set(b->diag, CYLSTAB_ERR_NOCONV, "cylstab_hopf", 0,
                            "the complex pair became real at p = %.10g", p);
  *ref = b->wr[j] + I * b->wi[j];
  *re = b->wr[j];
  return CYLSTAB_OK;
}

static int refine_in(branch *b, double pa, double pb, double complex ref_a,
                     cylstab_hopf_point *out) {
  const cylstab_hopf_opts *o = b->opts;
  cylstab_diag *diag = b->diag;
  double complex ref = ref_a;
  double fa, fb, xa[NMAX];
  int st = track_re(b, pa, &ref, &fa);
  if (st != CYLSTAB_OK)
    return st;
  memcpy(xa, b->x, b->n * sizeof *xa);
  double complex ref_b = ref;
  st = track_re(b, pb, &ref_b, &fb);
  if (st != CYLSTAB_OK)
    return st;
  if ((fa > 0.0) == (fb > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_refine", 0,
                            "Re lambda does not change sign on [%.10g, "
                            "%.10g] (%.3g, %.3g)",
                            pa, pb, fa, fb);
  /* Brent's method (zeroin), bracket [b_, c_]. */
  double a = pa, bb = pb, c = pa, fc = fa, d = bb - a, e = d;
  long it = 0;
  memcpy(b->x, xa, b->n * sizeof *xa);
  for (;; it++) {
    if ((fb > 0.0) == (fc > 0.0)) {
      c = a;
      fc = fa;
      d = e = bb - a;
    }
    if (fabs(fc) < fabs(fb)) {
      a = bb;
      bb = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    double tol1 = 2.0 * DBL_EPSILON * fabs(bb) + 0.5 * o->p_tol;
    double xm = 0.5 * (c - bb);
    if (fabs(xm) <= tol1 || fb == 0.0)
      break;
    if (it >= o->max_iter)
      return cylstab_diag_set(diag, CYLSTAB_ERR_NOCONV, "cylstab_hopf_refine",
                              0,
                              "no convergence in %ld iterations (bracket "
                              "[%.12g, %.12g])",
                              it, bb, c);
    if (fabs(e) >= tol1 && fabs(fa) > fabs(fb)) {
      double s = fb / fa, pp, qq;
      if (a == c) {
        pp = 2.0 * xm * s;
        qq = 1.0 - s;
      } else {
        double q0 = fa / fc, r = fb / fc;
        pp = s * (2.0 * xm * q0 * (q0 - r) - (bb - a) * (r - 1.0));
        qq = (q0 - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (pp > 0.0)
        qq = -qq;
      pp = fabs(pp);
      if (2.0 * pp < fmin(3.0 * xm * qq - fabs(tol1 * qq), fabs(e * qq))) {
        e = d;
        d = pp / qq;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = bb;
    fa = fb;
    bb += fabs(d) > tol1 ? d : (xm > 0.0 ? tol1 : -tol1);
    st = track_re(b, bb, &ref, &fb);
    if (st != CYLSTAB_OK)
      return st;
  }
  double p_h = bb, width = fabs(c - bb);
  /* The equilibrium and pair at p_h. */
  st = track_re(b, p_h, &ref, &fb);
  if (st != CYLSTAB_OK)
    return st;
  double x_h[NMAX];
  memcpy(x_h, b->x, b->n * sizeof *x_h);
  double omega = cimag(ref);
  /* Transversality by central differences. */
  double dp = o->dp_rel * fmax(1.0, fabs(p_h)), rp, rm;
  double complex rref = ref;
  st = track_re(b, p_h + dp, &rref, &rp);
  if (st == CYLSTAB_OK) {
    rref = ref;
    memcpy(b->x, x_h, b->n * sizeof *x_h);
    st = track_re(b, p_h - dp, &rref, &rm);
  }
  if (st != CYLSTAB_OK)
    return st;
  cylstab_ode ode = b->ode;
  ode.p = p_h;
  st = analyse_with(b->ew, &ode, x_h, omega, o, out, diag);
  if (st != CYLSTAB_OK)
    return st;
  out->dre_dp = (rp - rm) / (2.0 * dp);
  out->p_bracket = width;
  memcpy(b->x, x_h, b->n * sizeof *x_h);
  return CYLSTAB_OK;
}

int cylstab_hopf_refine(const cylstab_ode *ode_template, double p_a, double p_b,
                        double lambda_a_re, double lambda_a_im,
                        cylstab_hopf_equilibrium_fn eq_fn, void *eq_ctx,
                        const double *x_guess, const cylstab_hopf_opts *opts,
                        cylstab_hopf_point *out, cylstab_diag *diag) {
  if (!(p_a != p_b) || !isfinite(p_a) || !isfinite(p_b) || !(opts->p_tol > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_refine", 0,
                            "need a bracket p_a != p_b and p_tol > 0");
  branch b;
  int st = branch_init(&b, ode_template, eq_fn, eq_ctx, x_guess, opts, diag);
  if (st != CYLSTAB_OK)
    return st;
  st = refine_in(&b, p_a, p_b, lambda_a_re + I * lambda_a_im, out);
  branch_free(&b);
  return st;
}

/* Re lambda is zero to round-off: |re| <= re_zero max(1, |lambda|). A
 * pair that sits on the imaginary axis at both ends of a step (a
 * conservative, undamped oscillator: the roll pendulum at R = 0) changes
 * the sign of its real part by rounding alone; that is not a crossing. */
static int on_axis(const cylstab_hopf_opts *o, double re, double im) {
  return fabs(re) <= o->re_zero * fmax(1.0, hypot(re, im));
}

/* A refinement inside a scan or a follow that fails for want of a sign
 * change (or of a pair) is not the caller's bad input: the grid saw a
 * crossing that the direct tracking does not, so the grid step is too
 * coarse to tell the pairs apart. Reported as CYLSTAB_ERR_NOCONV with the
 * step's ends. */
static int refine_failed(cylstab_diag *diag, int st, double pa, double pb) {
  if (st != CYLSTAB_ERR_INPUT)
    return st;
  char inner[sizeof diag->message];
  snprintf(inner, sizeof inner, "%s", diag != NULL ? diag->message : "");
  return cylstab_diag_set(
      diag, CYLSTAB_ERR_NOCONV, "cylstab_hopf_scan", 0,
      "a pair's real part changes sign between p = %.10g and %.10g on the "
      "grid, but refining it failed (%s): the grid step %.3g is too coarse to "
      "track the pairs",
      pa, pb, inner, fabs(pb - pa));
}

/* ---- scan
 * -------------------------------------------------------------------- */

int cylstab_hopf_scan(const cylstab_ode *ode_template, double p_lo, double p_hi,
                      size_t n_grid, cylstab_hopf_equilibrium_fn eq_fn,
                      void *eq_ctx, const double *x0,
                      const cylstab_hopf_opts *opts, cylstab_hopf_point *out,
                      size_t max, size_t *n_found, cylstab_diag *diag) {
  *n_found = 0;
  if (!(p_lo < p_hi) || !isfinite(p_lo) || !isfinite(p_hi) || n_grid < 2)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_scan", 0,
                            "need p_lo < p_hi and n_grid >= 2 (got [%g, %g], "
                            "%zu)",
                            p_lo, p_hi, n_grid);
  branch b;
  int st = branch_init(&b, ode_template, eq_fn, eq_ctx, x0, opts, diag);
  if (st != CYLSTAB_OK)
    return st;
  size_t n = b.n, found = 0;
  double prev_wr[NMAX], prev_wi[NMAX], prev_x[NMAX], prev_h = NAN;
  size_t n_prev = 0;
  double p_prev = p_lo;
  /* Each pair's last sign off the axis (0: none yet), with where it was:
   * a crossing whose neighbouring grid points both lie within re_zero of
   * the axis (a grid step below re_zero / |dRe/dp|) is skipped by the
   * step-by-step test below, which must skip a pair that stays on the
   * axis; it is counted when the pair leaves the axis on the other side. */
  int rec_sg[NMAX] = {0};
  double rec_p[NMAX], rec_wr[NMAX], rec_wi[NMAX], rec_h[NMAX];
  double rec_x[NMAX][NMAX];
  for (size_t k = 0; k < n_grid && st == CYLSTAB_OK; k++) {
    double p = k + 1 == n_grid
                   ? p_hi
                   : p_lo + (p_hi - p_lo) * (double)k / (double)(n_grid - 1);
    st = branch_at(&b, p);
    if (st != CYLSTAB_OK)
      break;
    double h = hurwitz_nm1(&b);
    double cur_x[NMAX];
    memcpy(cur_x, b.x, n * sizeof *cur_x);
    /* Upper eigenvalues here. */
    double cwr[NMAX], cwi[NMAX];
    size_t n_cur = 0;
    for (size_t i = 0; i < n; i++)
      if (is_complex_up(&b, i)) {
        cwr[n_cur] = b.wr[i];
        cwi[n_cur] = b.wi[i];
        n_cur++;
      }
    if (k > 0) {
      /* Greedy nearest matching of the previous upper eigenvalues to the
       * current ones. */
      int used_prev[NMAX] = {0}, used_cur[NMAX] = {0};
      size_t match[NMAX];
      for (size_t m = 0; m < n_prev && m < n_cur; m++) {
        double bd = INFINITY;
        size_t bi = 0, bj = 0;
        for (size_t i = 0; i < n_prev; i++)
          for (size_t j = 0; j < n_cur; j++) {
            if (used_prev[i] || used_cur[j])
              continue;
            double d = hypot(prev_wr[i] - cwr[j], prev_wi[i] - cwi[j]);
            if (d < bd) {
              bd = d;
              bi = i;
              bj = j;
            }
          }
        used_prev[bi] = used_cur[bj] = 1;
        match[bi] = bj;
      }
      /* Crossings, in increasing order of the previous index. */
      int cur_sg[NMAX] = {0};
      double cur_rp[NMAX], cur_rwr[NMAX], cur_rwi[NMAX], cur_rh[NMAX];
      double cur_rx[NMAX][NMAX];
      for (size_t i = 0; i < n_prev && st == CYLSTAB_OK; i++) {
        if (!used_prev[i])
          continue;
        size_t j = match[i];
        int off = !on_axis(opts, cwr[j], cwi[j]);
        int sg = cwr[j] > 0.0 ? 1 : -1;
        double pa = p_prev, ha = prev_h;
        const double *xa = prev_x;
        double complex la = prev_wr[i] + I * prev_wi[i];
        int cross = (prev_wr[i] > 0.0) != (cwr[j] > 0.0) &&
                    !(on_axis(opts, prev_wr[i], prev_wi[i]) && !off);
        if (!cross && off && rec_sg[i] != 0 && rec_sg[i] != sg) {
          /* off the axis again, on the other side: from the last point
           * off it */
          cross = 1;
          pa = rec_p[i];
          ha = rec_h[i];
          xa = rec_x[i];
          la = rec_wr[i] + I * rec_wi[i];
        }
        /* the record: this point if off the axis, else carried */
        if (off || cross) {
          cur_sg[j] = sg;
          cur_rp[j] = p;
          cur_rwr[j] = cwr[j];
          cur_rwi[j] = cwi[j];
          cur_rh[j] = h;
          memcpy(cur_rx[j], cur_x, n * sizeof *cur_x);
        } else if (rec_sg[i] != 0) {
          cur_sg[j] = rec_sg[i];
          cur_rp[j] = rec_p[i];
          cur_rwr[j] = rec_wr[i];
          cur_rwi[j] = rec_wi[i];
          cur_rh[j] = rec_h[i];
          memcpy(cur_rx[j], rec_x[i], n * sizeof *cur_x);
        }
        if (!cross)
          continue;
        cylstab_hopf_point hp;
        memcpy(b.x, xa, n * sizeof *xa);
        st = refine_in(&b, pa, p, la, &hp);
        if (st != CYLSTAB_OK) {
          st = refine_failed(diag, st, pa, p);
          break;
        }
        hp.hurwitz_lo = ha;
        hp.hurwitz_hi = h;
        hp.hurwitz_sign_change = (ha > 0.0) != (h > 0.0);
        if (found < max)
          out[found] = hp;
        found++;
      }
      for (size_t j = 0; j < n_cur; j++) {
        rec_sg[j] = cur_sg[j];
        if (cur_sg[j] != 0) {
          rec_p[j] = cur_rp[j];
          rec_wr[j] = cur_rwr[j];
          rec_wi[j] = cur_rwi[j];
          rec_h[j] = cur_rh[j];
          memcpy(rec_x[j], cur_rx[j], n * sizeof *cur_x);
        }
      }
      memcpy(b.x, cur_x, n * sizeof *cur_x);
    } else {
      for (size_t j = 0; j < n_cur; j++) {
        rec_sg[j] = on_axis(opts, cwr[j], cwi[j]) ? 0 : (cwr[j] > 0.0 ? 1 : -1);
        rec_p[j] = p;
        rec_wr[j] = cwr[j];
        rec_wi[j] = cwi[j];
        rec_h[j] = h;
        memcpy(rec_x[j], cur_x, n * sizeof *cur_x);
      }
    }
    memcpy(prev_wr, cwr, n_cur * sizeof *cwr);
    memcpy(prev_wi, cwi, n_cur * sizeof *cwi);
    memcpy(prev_x, cur_x, n * sizeof *cur_x);
    n_prev = n_cur;
    prev_h = h;
    p_prev = p;
    if (opts->progress != NULL)
      opts->progress(k + 1, n_grid, opts->progress_ctx);
  }
  branch_free(&b);
  /* Sort the stored points by p (crossings of one interval come in pair
   * order). */
  size_t ns = found < max ? found : max;
  for (size_t i = 1; i < ns; i++) {
    cylstab_hopf_point t = out[i];
    size_t j = i;
    while (j > 0 && out[j - 1].p > t.p) {
      out[j] = out[j - 1];
      j--;
    }
    out[j] = t;
  }
  *n_found = found;
  return st;
}

int cylstab_hopf_follow(const cylstab_ode *ode_template, double p_from,
                        double p_to, size_t n_steps,
                        cylstab_hopf_equilibrium_fn eq_fn, void *eq_ctx,
                        const double *x_from, double lambda_re,
                        double lambda_im, const cylstab_hopf_opts *opts,
                        cylstab_hopf_point *out, int *found,
                        cylstab_diag *diag) {
  *found = 0;
  memset(out, 0, sizeof *out);
  out->p = p_from;
  out->re_lambda = lambda_re;
  out->omega = lambda_im;
  if (!isfinite(p_from) || !isfinite(p_to) || p_from == p_to || n_steps < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "cylstab_hopf_follow", 0,
                            "need p_from != p_to and n_steps >= 1");
  branch b;
  int st = branch_init(&b, ode_template, eq_fn, eq_ctx, x_from, opts, diag);
  if (st != CYLSTAB_OK)
    return st;
  double complex ref = lambda_re + I * lambda_im;
  double re_prev = lambda_re, p_prev = p_from, x_prev[NMAX];
  memcpy(x_prev, x_from, b.n * sizeof *x_prev);
  for (size_t k = 1; k <= n_steps && st == CYLSTAB_OK; k++) {
    double p = k == n_steps
                   ? p_to
                   : p_from + (p_to - p_from) * (double)k / (double)n_steps;
    st = branch_at(&b, p);
    if (st != CYLSTAB_OK)
      break;
    long j = nearest_up(&b, ref);
    if (j < 0)
      break; /* the pair became real */
    double re = b.wr[j];
    out->re_lambda = re;
    out->omega = b.wi[j];
    if ((re > 0.0) != (re_prev > 0.0) &&
        !(on_axis(opts, re, b.wi[j]) && on_axis(opts, re_prev, cimag(ref)))) {
      double xc[NMAX];
      memcpy(xc, b.x, b.n * sizeof *xc);
      memcpy(b.x, x_prev, b.n * sizeof *x_prev);
      double pa = p_prev < p ? p_prev : p, pb = p_prev < p ? p : p_prev;
      double complex ra = ref;
      if (pa == p) {
        ra = b.wr[j] + I * b.wi[j];
        memcpy(b.x, xc, b.n * sizeof *xc);
      }
      st = refine_in(&b, pa, pb, ra, out);
      if (st == CYLSTAB_OK)
        *found = 1;
      else
        st = refine_failed(diag, st, pa, pb);
      break;
    }
    ref = b.wr[j] + I * b.wi[j];
    re_prev = re;
    p_prev = p;
    out->p = p;
    memcpy(x_prev, b.x, b.n * sizeof *x_prev);
  }
  branch_free(&b);
  return st;
}
