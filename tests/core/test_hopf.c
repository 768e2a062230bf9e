/* Hopf points and the first Lyapunov coefficient on textbook systems with
 * closed-form answers, through the same generic code as the cylinder.
 *
 * Normalization (cylstab/core/hopf.h, Kuznetsov): <q,q> = 1, <p,q> = 1. For the
 * planar normal form z' = (mu + i w) z + s z|z|^2 this gives l1 = 2 s/w
 * (q = (1, -i)/sqrt 2, B = 0, C(q,q,qbar) = 4 s q, so
 * l1 = <p, 4 s q>/(2 w)); Kuznetsov's normal-form coefficient Re c1/w = s/w
 * corresponds to |q|^2 = 1/2 — the two differ by the positive factor 2 and
 * agree in sign. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/hopf.h"
#include "support_core.h"

#include <math.h>
#include <string.h>

/* ---- the planar normal form, parameter mu ---- */
typedef struct nf_par {
  double w, s;
} nf_par;

static int nf_rhs(double t, const double *y, double mu, double *f, void *user) {
  (void)t;
  const nf_par *q = user;
  double r2 = y[0] * y[0] + y[1] * y[1];
  f[0] = mu * y[0] - q->w * y[1] + q->s * y[0] * r2;
  f[1] = q->w * y[0] + mu * y[1] + q->s * y[1] * r2;
  return 0;
}

static int nf_jac(double t, const double *y, double mu, double *J, void *user) {
  (void)t;
  const nf_par *q = user;
  double x = y[0], z = y[1], r2 = x * x + z * z;
  J[0] = mu + q->s * (r2 + 2 * x * x);
  J[1] = q->w + 2 * q->s * x * z;
  J[2] = -q->w + 2 * q->s * x * z;
  J[3] = mu + q->s * (r2 + 2 * z * z);
  return 0;
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/* Hopf at mu = 0, omega = w, dRe/dmu = 1, l1 = 2 s/w (see the header of
 * this file). The 1e-4 relative bound on l1 is the issue's; the finite
 * differences of a cubic are exact up to rounding (~1e-8 here). The
 * location is asked to 1e-10 (the refinement tolerance). */
static void scan_should_find_the_normal_form_hopf(void **state) {
  (void)state;
  double ss[2] = {-0.7, 0.45};
  for (int k = 0; k < 2; k++) {
    nf_par par = {1.5, ss[k]};
    cylstab_ode ode = support_ode(2, nf_rhs, &par);
    ode.jac = nf_jac;
    cylstab_hopf_opts o;
    cylstab_hopf_opts_default(&o);
    double x0[2] = {1e-3, -2e-3}; /* KINSOL continuation from here */
    cylstab_hopf_point hp[4];
    size_t nf = 0;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    assert_int_equal(cylstab_hopf_scan(&ode, -0.3, 0.25, 12, NULL, NULL, x0, &o,
                                       hp, 4, &nf, &d),
                     CYLSTAB_OK);
    assert_int_equal(nf, 1);
    assert_true(fabs(hp[0].p) < 1e-10);
    assert_true(fabs(hp[0].omega - 1.5) < 1e-9);
    assert_true(fabs(hp[0].dre_dp - 1.0) < 1e-8);
    assert_true(rel(hp[0].l1, 2.0 * ss[k] / 1.5) < 1e-4);
    assert_int_equal(hp[0].supercritical, ss[k] < 0.0);
    assert_int_equal(hp[0].secondary, 0);
    assert_int_equal(hp[0].hurwitz_sign_change, 1);
    /* <q, q> = 1 */
    assert_true(fabs(hp[0].q_re[0] * hp[0].q_re[0] +
                     hp[0].q_im[0] * hp[0].q_im[0] +
                     hp[0].q_re[1] * hp[0].q_re[1] +
                     hp[0].q_im[1] * hp[0].q_im[1] - 1.0) < 1e-12);
  }
}

/* ---- the Brusselator, parameter b: x' = a - (b+1) x + x^2 y,
 * y' = b x - x^2 y. Equilibrium (a, b/a); trace of the Jacobian b - 1 - a^2,
 * determinant a^2: Hopf at b = 1 + a^2 with omega = a, dRe/db = 1/2.
 * l1 (normalization above, derived symbolically from Kuznetsov's formula
 * with q ~ (1, -1 + i/a), p ~ (1 - i/a, 1)):
 *   l1 = -(a^2 + 2) / (2 a (2 a^2 + 1)). */
static int br_rhs(double t, const double *y, double b, double *f, void *user) {
  (void)t;
  double a = *(const double *)user;
  f[0] = a - (b + 1.0) * y[0] + y[0] * y[0] * y[1];
  f[1] = b * y[0] - y[0] * y[0] * y[1];
  return 0;
}

static void scan_should_find_the_brusselator_hopf(void **state) {
  (void)state;
  double as[3] = {1.0, 2.0, 0.5};
  for (int k = 0; k < 3; k++) {
    double a = as[k];
    /* no analytic Jacobian: the difference path */
    cylstab_ode ode = support_ode(2, br_rhs, &a);
    cylstab_hopf_opts o;
    cylstab_hopf_opts_default(&o);
    double bh = 1.0 + a * a;
    double lo = bh - 0.37, hi = bh + 0.61;
    double x0[2] = {a * 1.01, lo / a * 0.99};
    cylstab_hopf_point hp[4];
    size_t nf = 0;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    assert_int_equal(
        cylstab_hopf_scan(&ode, lo, hi, 9, NULL, NULL, x0, &o, hp, 4, &nf, &d),
        CYLSTAB_OK);
    assert_int_equal(nf, 1);
    /* Difference Jacobian (error ~1e-11) limits the location to ~1e-10. */
    assert_true(fabs(hp[0].p - bh) < 1e-9);
    assert_true(fabs(hp[0].omega - a) < 1e-8);
    assert_true(fabs(hp[0].dre_dp - 0.5) < 1e-6);
    double l1 = -(a * a + 2.0) / (2.0 * a * (2.0 * a * a + 1.0));
    assert_true(rel(hp[0].l1, l1) < 1e-4);
    assert_true(hp[0].supercritical);
    assert_true(fabs(hp[0].x[0] - a) < 1e-10);
  }
}

/* ---- a 3-D system with a centre-manifold correction, rotated:
 *   x' = mu x - w y + s x r^2 + al x z,  y' = w x + mu y + s y r^2 + al y z,
 *   z' = -lam z + ka r^2,
 * then u = Q (x, y, z) with Q orthogonal. On the centre manifold
 * z = ka r^2/lam + ..., so the effective cubic coefficient is
 * s + al ka/lam; Kuznetsov's formula gives exactly that through the
 * -2 <p, B(q, A^{-1} B(q, qbar))> term: l1 = 2 (s + al ka/lam)/w, and an
 * orthogonal change of variables keeps <q, q> and hence l1. With s = 0.3,
 * al = -1, ka = 1, lam = 2 the cubic alone says subcritical and the
 * correction makes it supercritical: l1 = -0.4/w. */
typedef struct s3 {
  double w, s, al, ka, lam;
  double Q[3][3];
} s3;

static int s3_rhs(double t, const double *u, double mu, double *f, void *user) {
  (void)t;
  const s3 *c = user;
  double v[3], g[3];
  for (int i = 0; i < 3; i++) /* v = Q^T u */
    v[i] = c->Q[0][i] * u[0] + c->Q[1][i] * u[1] + c->Q[2][i] * u[2];
  double r2 = v[0] * v[0] + v[1] * v[1];
  g[0] = mu * v[0] - c->w * v[1] + c->s * v[0] * r2 + c->al * v[0] * v[2];
  g[1] = c->w * v[0] + mu * v[1] + c->s * v[1] * r2 + c->al * v[1] * v[2];
  g[2] = -c->lam * v[2] + c->ka * r2;
  for (int i = 0; i < 3; i++)
    f[i] = c->Q[i][0] * g[0] + c->Q[i][1] * g[1] + c->Q[i][2] * g[2];
  return 0;
}

static void rotation(double Q[3][3], double a, double b) {
  /* Rz(a) Rx(b) */
  double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b);
  double Rz[3][3] = {{ca, -sa, 0}, {sa, ca, 0}, {0, 0, 1}};
  double Rx[3][3] = {{1, 0, 0}, {0, cb, -sb}, {0, sb, cb}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      Q[i][j] = 0;
      for (int k = 0; k < 3; k++)
        Q[i][j] += Rz[i][k] * Rx[k][j];
    }
}

static void
scan_should_find_the_3d_hopf_with_centre_manifold_term(void **state) {
  (void)state;
  s3 c = {0.8, 0.3, -1.0, 1.0, 2.0, {{0}}};
  rotation(c.Q, 0.7, -1.1);
  cylstab_ode ode = support_ode(3, s3_rhs, &c);
  cylstab_hopf_opts o;
  cylstab_hopf_opts_default(&o);
  double x0[3] = {0.01, 0.0, -0.01};
  cylstab_hopf_point hp[4];
  size_t nf = 0;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(
      cylstab_hopf_scan(&ode, -0.2, 0.3, 7, NULL, NULL, x0, &o, hp, 4, &nf, &d),
      CYLSTAB_OK);
  assert_int_equal(nf, 1);
  assert_true(fabs(hp[0].p) < 1e-9);
  assert_true(fabs(hp[0].omega - 0.8) < 1e-8);
  assert_true(rel(hp[0].l1, -0.4 / 0.8) < 1e-4);
  assert_true(hp[0].supercritical);
  /* the stable direction -lam: not secondary */
  assert_int_equal(hp[0].secondary, 0);
  assert_int_equal(hp[0].hurwitz_sign_change, 1);
}

/* Secondary Hopf: two decoupled normal forms with their crossings at
 * mu = 0 and mu = 0.1; at the second the first pair is already unstable. */
static int two_rhs(double t, const double *y, double mu, double *f,
                   void *user) {
  (void)t;
  (void)user;
  double r1 = y[0] * y[0] + y[1] * y[1], r2 = y[2] * y[2] + y[3] * y[3];
  f[0] = mu * y[0] - y[1] - y[0] * r1;
  f[1] = y[0] + mu * y[1] - y[1] * r1;
  f[2] = (mu - 0.1) * y[2] - 2.0 * y[3] + y[2] * r2;
  f[3] = 2.0 * y[2] + (mu - 0.1) * y[3] + y[3] * r2;
  return 0;
}

static int origin_eq(const cylstab_ode *ode, double p, double *x, void *ctx,
                     cylstab_diag *diag) {
  (void)p;
  (void)ctx;
  (void)diag;
  memset(x, 0, ode->n * sizeof *x);
  return 0;
}

static void scan_should_flag_a_secondary_hopf(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(4, two_rhs, NULL);
  cylstab_hopf_opts o;
  cylstab_hopf_opts_default(&o);
  double x0[4] = {0};
  cylstab_hopf_point hp[4];
  size_t nf = 0;
  assert_int_equal(cylstab_hopf_scan(&ode, -0.23, 0.31, 11, origin_eq, NULL, x0,
                                     &o, hp, 4, &nf, NULL),
                   CYLSTAB_OK);
  assert_int_equal(nf, 2);
  assert_true(fabs(hp[0].p) < 1e-9 && fabs(hp[1].p - 0.1) < 1e-9);
  assert_true(fabs(hp[0].omega - 1.0) < 1e-8);
  assert_true(fabs(hp[1].omega - 2.0) < 1e-8);
  assert_int_equal(hp[0].secondary, 0);
  assert_int_equal(hp[1].secondary, 1);
  assert_true(rel(hp[0].l1, -2.0) < 1e-4);      /* 2 s/w, s = -1, w = 1 */
  assert_true(rel(hp[1].l1, 2.0 / 2.0) < 1e-4); /* s = 1, w = 2 */
  assert_false(hp[1].supercritical);
}

static void refine_should_reject_a_bracket_without_crossing(void **state) {
  (void)state;
  nf_par par = {1.0, -1.0};
  cylstab_ode ode = support_ode(2, nf_rhs, &par);
  cylstab_hopf_opts o;
  cylstab_hopf_opts_default(&o);
  double x0[2] = {0, 0};
  cylstab_hopf_point hp;
  assert_int_equal(cylstab_hopf_refine(&ode, 0.1, 0.2, 0.1, 1.0, origin_eq,
                                       NULL, x0, &o, &hp, NULL),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_hopf_scan(&ode, 0.2, 0.1, 5, origin_eq, NULL, x0, &o,
                                     &hp, 1, &(size_t){0}, NULL),
                   CYLSTAB_ERR_INPUT);
}

/* ---- a slow crossing: the normal form with mu = c (p - p0) ----
 * With c = 1e-4 and a grid step of 4e-6 the real part at the grid points
 * next to p0 is at most 4e-10, within re_zero max(1, |lambda|) = 1.5e-9 of
 * the axis on both sides, as for a pair that stays on the axis; it leaves
 * the axis 1.5e-5 from p0. The crossing is found from the last points off
 * the axis, at p0 to 1e-10 (hopf_tol; Re is linear in p, rounded to
 * ~1e-16, i.e. 1e-12 in p), dRe/dp = c to 1e-6 relative (the refinement's
 * finite difference of a linear function). With c = 0 the pair sits on the
 * axis over the whole range (an undamped oscillator): no crossing. */
typedef struct slow_par {
  double c, p0;
} slow_par;

static int slow_rhs(double t, const double *y, double p, double *f,
                    void *user) {
  (void)t;
  const slow_par *q = user;
  double mu = q->c * (p - q->p0), r2 = y[0] * y[0] + y[1] * y[1];
  f[0] = mu * y[0] - 1.5 * y[1] - 0.5 * y[0] * r2;
  f[1] = 1.5 * y[0] + mu * y[1] - 0.5 * y[1] * r2;
  return 0;
}

/* analytic: a Jacobian by differences carries ~1e-11 in Re lambda, 1e-7
 * in p at this slope */
static int slow_jac(double t, const double *y, double p, double *J,
                    void *user) {
  (void)t;
  const slow_par *q = user;
  double mu = q->c * (p - q->p0), x = y[0], z = y[1], r2 = x * x + z * z;
  J[0] = mu - 0.5 * (r2 + 2 * x * x);
  J[1] = 1.5 - x * z;
  J[2] = -1.5 - x * z;
  J[3] = mu - 0.5 * (r2 + 2 * z * z);
  return 0;
}

static void scan_should_find_a_crossing_slower_than_re_zero(void **state) {
  (void)state;
  const double cs[2] = {1e-4, 0.0};
  for (int k = 0; k < 2; k++) {
    slow_par par = {cs[k], 2.9118};
    cylstab_ode ode = support_ode(2, slow_rhs, &par);
    ode.jac = slow_jac;
    cylstab_hopf_opts o;
    cylstab_hopf_opts_default(&o);
    double x0[2] = {1e-3, -2e-3};
    cylstab_hopf_point hp[4];
    size_t nf = 0;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    assert_int_equal(cylstab_hopf_scan(&ode, par.p0 - 1e-3, par.p0 + 1e-3, 501,
                                       NULL, NULL, x0, &o, hp, 4, &nf, &d),
                     CYLSTAB_OK);
    if (cs[k] == 0.0) {
      assert_int_equal(nf, 0);
      continue;
    }
    assert_int_equal(nf, 1);
    assert_true(fabs(hp[0].p - par.p0) < 1e-10);
    assert_true(rel(hp[0].dre_dp, cs[k]) < 1e-6);
    assert_true(fabs(hp[0].omega - 1.5) < 1e-9);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(scan_should_find_the_normal_form_hopf),
      cmocka_unit_test(scan_should_find_the_brusselator_hopf),
      cmocka_unit_test(scan_should_find_the_3d_hopf_with_centre_manifold_term),
      cmocka_unit_test(scan_should_flag_a_secondary_hopf),
      cmocka_unit_test(refine_should_reject_a_bracket_without_crossing),
      cmocka_unit_test(scan_should_find_a_crossing_slower_than_re_zero),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
