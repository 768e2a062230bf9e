/* Two-parameter bifurcation curves (curve.h) against closed forms: a
 * closed Hopf curve (an ellipse) with l1 along it, the Bautin, Bogdanov-
 * Takens, double-Hopf and zero-Hopf points of textbook systems, an NS
 * curve with its angle and strong resonances, an LPC curve and a PD curve
 * of systems whose cycles are known exactly; and the error paths. The NS
 * curve single-stepped with Broyden's Jacobian and the PD curve meeting an
 * NS and a fold of cycles (seconds each) are in ../slow/test_curve.c, run
 * by `make test-slow`; the helpers both use are in support_curve.h. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/continuation.h"
#include "cylstab/core/curve.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/periodic.h"
#include "support_core.h"
#include "support_curve.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- a closed Hopf curve: an ellipse -------------------------------------
 * With u = x - c(p, q), c = (0.3 sin q, 0.2 p q) (an equilibrium that
 * moves), and r^2 = |u|^2,
 *   u' = (a + b r^2 - r^4) u + w J u,   a = p^2 + q^2/4 - 1,
 *   w = 1 + 0.3 q,  b = 3 + q:
 * the Jacobian at x = c is [[a, -w], [w, a]], so the Hopf set is the
 * ellipse p^2 + q^2/4 = 1, the equilibrium is c, omega = w, and (hopf.h's
 * normalization, z' = (a + i w) z + b z|z|^2) l1 = 2 b / w; the quintic
 * term does not enter l1 but does the finite differences' truncation. */
static int ellipse_rhs(double t, const double *y, double p, double *f,
                       void *user) {
  (void)t;
  double q = ((const qpar *)user)->q;
  double u = y[0] - 0.3 * sin(q), v = y[1] - 0.2 * p * q, r2 = u * u + v * v;
  double a = p * p + q * q / 4.0 - 1.0, w = 1.0 + 0.3 * q, b = 3.0 + q;
  double g = a + b * r2 - r2 * r2;
  f[0] = g * u - w * v;
  f[1] = w * u + g * v;
  return 0;
}

static cylstab_hopf_point ellipse_start(qpar *u, cylstab_ode *ode) {
  *ode = support_ode(2, ellipse_rhs, u);
  const double x0[2] = {0.3 * sin(u->q), 0.2 * 0.5 * u->q};
  return hopf_start(ode, 0.5, 1.5, x0);
}

/* Tolerances: the curve, 1e-8 (required; Newton stops at a residual of
 * 1e-10 on O(1) quantities); the equilibrium likewise; l1 1e-6 relative
 * (required: with Richardson extrapolation the finite differences of
 * hopf.h leave ~1e-8 here, without it the quintic term's h^2 truncation
 * alone is ~1e-5, which the second test checks); the folds of the ellipse
 * in q at (0, +-2) to 1e-7 (located to locate_tol = 1e-8 in arclength, dq/ds
 * linear there); closed, both folds, nothing else. */
static void ellipse_hopf_curve_should_follow_the_closed_form(void **state) {
  (void)state;
  qpar u = {0.5, HUGE_VAL, 0};
  cylstab_ode ode;
  cylstab_hopf_point h = ellipse_start(&u, &ode);
  cylstab_curve_problem pb = problem(ode, 0.5);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-2.0, 2.0, -3.0, 3.0, &co);
  cylstab_curve c;
  run_hopf(&pb, &h, &co, &c);
  double e_set = 0.0, e_x = 0.0, e_w = 0.0, e_l1 = 0.0;
  for (size_t i = 0; i < c.n; i++) {
    const cylstab_curve_point *pt = &c.pts[i];
    double p = pt->p, q = pt->q;
    e_set = fmax(e_set, fabs(p * p + q * q / 4.0 - 1.0));
    e_x = fmax(e_x, fmax(fabs(pt->orbit.x[0] - 0.3 * sin(q)),
                         fabs(pt->orbit.x[1] - 0.2 * p * q)));
    e_w = fmax(e_w, fabs(pt->omega - (1.0 + 0.3 * q)));
    double l1 = 2.0 * (3.0 + q) / (1.0 + 0.3 * q);
    e_l1 = fmax(e_l1, fabs(pt->l1 - l1) / fabs(l1));
  }
  fprintf(stderr,
          "ellipse: %zu points, max |p^2 + q^2/4 - 1| %.3g, equilibrium "
          "%.3g, omega %.3g, l1 rel %.3g; %ld Newton iterations, %zu "
          "corrections\n",
          c.n, e_set, e_x, e_w, e_l1, c.newton_iters, c.corrections);
  print_ends("ellipse", &c);
  assert_true(e_set < 1e-8);
  assert_true(e_x < 1e-8);
  assert_true(e_w < 1e-8);
  assert_true(e_l1 < 1e-6);
  assert_true(c.n > 20);
  /* one direction went round and closed; the other was not needed */
  int closed = c.end[0] == CYLSTAB_CURVE_END_CLOSED ||
               c.end[1] == CYLSTAB_CURVE_END_CLOSED;
  assert_true(closed);
  assert_int_equal(count_label(&c, CYLSTAB_CL_FOLD), 2);
  assert_int_equal(c.n_special, 2);
  for (size_t k = 0; k < 2; k++) {
    const cylstab_curve_point *f = find_label(&c, CYLSTAB_CL_FOLD, k);
    assert_non_null(f);
    fprintf(stderr, "ellipse fold: p = %.3g, q = %.12f\n", f->p, f->q);
    assert_true(f->located);
    assert_true(fabs(f->p) < 1e-7);
    assert_true(fabs(fabs(f->q) - 2.0) < 1e-7);
  }
  assert_residuals(&c, co.newton_tol);
  /* q set back to the start's value */
  assert_true(u.q == 0.5);
  cylstab_curve_free(&c);
}

/* l1 once, without the extrapolation: the quintic term's truncation is
 * seen (the extrapolation is what the 1e-6 above rests on). */
static void ellipse_l1_without_richardson_should_be_less_accurate(void **s) {
  (void)s;
  qpar u = {0.5, HUGE_VAL, 0};
  cylstab_ode ode;
  cylstab_hopf_point h = ellipse_start(&u, &ode);
  cylstab_curve_problem pb = problem(ode, 0.5);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-2.0, 2.0, -3.0, 3.0, &co);
  co.l1_richardson = 0;
  co.max_points = 5;
  cylstab_curve c;
  run_hopf(&pb, &h, &co, &c);
  double e = 0.0;
  for (size_t i = 0; i < c.n; i++) {
    double q = c.pts[i].q, l1 = 2.0 * (3.0 + q) / (1.0 + 0.3 * q);
    e = fmax(e, fabs(c.pts[i].l1 - l1) / l1);
  }
  fprintf(stderr, "ellipse l1 without Richardson: rel err %.3g\n", e);
  assert_true(e > 1e-6);
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_MAX_POINTS);
  assert_int_equal(c.pts[0].label, CYLSTAB_CL_MX);
  cylstab_curve_free(&c);
}

/* ---- Bautin: z' = (p + i) z + q z|z|^2 - z|z|^4 ---------------------------
 * Hopf curve p = 0, l1 = 2 q (omega = 1): GH at (0, 0). Located to 1e-7
 * (the required figure; l1 is linear in q there and known to ~1e-9). */
static int bautin_rhs(double t, const double *y, double p, double *f,
                      void *user) {
  (void)t;
  double q = ((const qpar *)user)->q, r2 = y[0] * y[0] + y[1] * y[1];
  double g = p + q * r2 - r2 * r2;
  f[0] = g * y[0] - y[1];
  f[1] = y[0] + g * y[1];
  return 0;
}

static void bautin_gh_should_be_at_the_origin(void **state) {
  (void)state;
  qpar u = {-1.0, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(2, bautin_rhs, &u);
  const double x0[2] = {0.0, 0.0};
  cylstab_hopf_point h = hopf_start(&ode, -0.5, 0.5, x0);
  cylstab_curve_problem pb = problem(ode, -1.0);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-1.0, 1.0, -1.5, 1.0, &co);
  cylstab_curve c;
  run_hopf(&pb, &h, &co, &c);
  const cylstab_curve_point *gh = find_label(&c, CYLSTAB_CL_GH, 0);
  assert_non_null(gh);
  fprintf(stderr, "Bautin: GH at p = %.3g, q = %.3g, l1 = %.3g\n", gh->p, gh->q,
          gh->l1);
  print_ends("Bautin", &c);
  assert_true(gh->located);
  assert_true(fabs(gh->q) < 1e-7);
  assert_true(fabs(gh->p) < 1e-7);
  assert_int_equal(count_label(&c, CYLSTAB_CL_GH), 1);
  for (size_t i = 0; i < c.n; i++) /* l1 = 2 q */
    assert_true(fabs(c.pts[i].l1 - 2.0 * c.pts[i].q) < 1e-6);
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_RANGE);
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

/* ---- Bogdanov-Takens: x' = y, y' = p + q^2/2 + q x + x^2 - x y -----------
 * Equilibria x^2 + q x + p + q^2/2 = 0; trace -x, so Hopf at x = 0: p =
 * -q^2/2 with det -q > 0, omega^2 = -q; BT at (0, 0). kappa is an unknown
 * crossing zero linearly, located to locate_tol: the required 1e-6 holds
 * with room. With stop_at_neutral = 0 the curve goes on as neutral saddles,
 * kappa = -q for q > 0 (eigenvalues +-sqrt(q)). */
static int bt_rhs(double t, const double *y, double p, double *f, void *user) {
  (void)t;
  double q = ((const qpar *)user)->q;
  f[0] = y[1];
  f[1] = p + 0.5 * q * q + q * y[0] + y[0] * y[0] - y[0] * y[1];
  return 0;
}

static void bt_point_should_be_at_the_origin(void **state) {
  (void)state;
  qpar u = {-1.0, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(2, bt_rhs, &u);
  const double x0[2] = {0.5 * (1.0 - sqrt(3.0)), 0.0};
  cylstab_hopf_point h = hopf_start(&ode, -1.0, -0.3, x0);
  assert_true(fabs(h.p + 0.5) < 1e-8);
  cylstab_curve_problem pb = problem(ode, -1.0);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-3.0, 1.0, -2.0, 1.0, &co);
  cylstab_curve c;
  run_hopf(&pb, &h, &co, &c);
  print_ends("BT", &c);
  const cylstab_curve_point *bt = find_label(&c, CYLSTAB_CL_BT, 0);
  assert_non_null(bt);
  fprintf(stderr, "BT at p = %.3g, q = %.3g (kappa %.3g)\n", bt->p, bt->q,
          bt->kappa);
  assert_true(bt->located);
  assert_true(fabs(bt->p) < 1e-6 && fabs(bt->q) < 1e-6);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_NEUTRAL);
  assert_non_null(strstr(c.end_reason[1], "BT"));
  /* the reason suggests no option the tool's --set refuses */
  assert_null(strstr(c.end_reason[1], "stop_at_neutral"));
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_RANGE);
  for (size_t i = 0; i < c.n; i++) {
    assert_true(fabs(c.pts[i].p + 0.5 * c.pts[i].q * c.pts[i].q) < 1e-8);
    if (c.pts[i].label == CYLSTAB_CL_REGULAR)
      assert_true(fabs(c.pts[i].omega - sqrt(-c.pts[i].q)) < 1e-8);
  }
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
  /* through BT into neutral saddles */
  co.stop_at_neutral = 0;
  co.direction = 1;
  run_hopf(&pb, &h, &co, &c);
  print_ends("BT, stop_at_neutral = 0", &c);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_RANGE);
  size_t nsad = 0;
  for (size_t i = 0; i < c.n; i++)
    if (c.pts[i].q > 1e-3) {
      nsad++;
      assert_true(fabs(c.pts[i].kappa + c.pts[i].q) < 1e-8);
      assert_true(isnan(c.pts[i].omega));
    }
  assert_true(nsad > 3);
  assert_int_equal(count_label(&c, CYLSTAB_CL_BT), 1);
  cylstab_curve_free(&c);
}

/* ---- double Hopf: two uncoupled oscillators ------------------------------
 * (x1, y1): a1 = p - q^2, omega 1; (x2, y2): a2 = p + q - 2, omega sqrt 2;
 * each with -r_i^2. The first one's Hopf curve p = q^2 meets a2 = 0 at
 * q^2 + q - 2 = 0: (1, 1) and (4, -2). To 1e-7 (located on lambda + lambda
 * bar = 2 a2, linear in the arclength, to 1e-8). */
static int hh_rhs(double t, const double *y, double p, double *f, void *user) {
  (void)t;
  double q = ((const qpar *)user)->q, w2 = sqrt(2.0);
  double a1 = p - q * q, a2 = p + q - 2.0;
  double r1 = y[0] * y[0] + y[1] * y[1], r2 = y[2] * y[2] + y[3] * y[3];
  f[0] = (a1 - r1) * y[0] - y[1];
  f[1] = y[0] + (a1 - r1) * y[1];
  f[2] = (a2 - r2) * y[2] - w2 * y[3];
  f[3] = w2 * y[2] + (a2 - r2) * y[3];
  return 0;
}

static void double_hopf_should_be_where_the_curves_cross(void **state) {
  (void)state;
  qpar u = {0.0, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(4, hh_rhs, &u);
  const double x0[4] = {0, 0, 0, 0};
  cylstab_hopf_point h = hopf_start(&ode, -0.5, 0.5, x0);
  cylstab_curve_problem pb = problem(ode, 0.0);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-1.0, 5.0, -2.5, 1.5, &co);
  cylstab_curve c;
  run_hopf(&pb, &h, &co, &c);
  print_ends("HH", &c);
  assert_int_equal(count_label(&c, CYLSTAB_CL_HH), 2);
  const double want[2][2] = {{4.0, -2.0}, {1.0, 1.0}}; /* in curve order */
  for (size_t k = 0; k < 2; k++) {
    const cylstab_curve_point *hh = find_label(&c, CYLSTAB_CL_HH, k);
    fprintf(stderr, "HH at p = %.12f, q = %.12f\n", hh->p, hh->q);
    assert_true(hh->located);
    assert_true(fabs(hh->p - want[k][0]) < 1e-7);
    assert_true(fabs(hh->q - want[k][1]) < 1e-7);
  }
  for (size_t i = 0; i < c.n; i++)
    assert_true(fabs(c.pts[i].p - c.pts[i].q * c.pts[i].q) < 1e-8);
  assert_null(find_label(&c, CYLSTAB_CL_ZH, 0));
  assert_null(find_label(&c, CYLSTAB_CL_GH, 0));
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

/* ---- a neutral saddle among the other eigenvalues is no double Hopf ------
 * The Hopf normal form (p + i) z - z|z|^2 beside two real modes with
 * eigenvalues q - 1/2 and -1/5: along the Hopf curve p = 0 the first passes
 * 0 at q = 1/2 (ZH there) and the two sum to zero at q = 7/10, which zeroes
 * the double-Hopf product without a pair on the axis: no HH. */
static int ns_rest_rhs(double t, const double *y, double p, double *f,
                       void *user) {
  (void)t;
  double q = ((const qpar *)user)->q, r2 = y[0] * y[0] + y[1] * y[1];
  f[0] = (p - r2) * y[0] - y[1];
  f[1] = y[0] + (p - r2) * y[1];
  f[2] = (q - 0.5) * y[2];
  f[3] = -0.2 * y[3];
  return 0;
}

static void neutral_saddle_of_the_rest_should_not_be_double_hopf(void **s) {
  (void)s;
  qpar u = {0.0, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(4, ns_rest_rhs, &u);
  const double x0[4] = {0, 0, 0, 0};
  cylstab_hopf_point h = hopf_start(&ode, -0.5, 0.5, x0);
  cylstab_curve_problem pb = problem(ode, 0.0);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-1.0, 1.0, -0.5, 1.0, &co);
  cylstab_curve c;
  run_hopf(&pb, &h, &co, &c);
  const cylstab_curve_point *zh = find_label(&c, CYLSTAB_CL_ZH, 0);
  assert_non_null(zh);
  fprintf(stderr, "rest: ZH at q = %.12f, %zu HH\n", zh->q,
          count_label(&c, CYLSTAB_CL_HH));
  assert_true(fabs(zh->q - 0.5) < 1e-7);
  assert_int_equal(count_label(&c, CYLSTAB_CL_HH), 0);
  /* the product did change sign between q = 0.5 and 1 */
  double g0 = c.pts[0].tests[2], g1 = c.pts[c.n - 1].tests[2];
  assert_true((g0 < 0.0) != (g1 < 0.0));
  cylstab_curve_free(&c);
}

/* ---- zero-Hopf: a real eigenvalue through 0 ------------------------------
 * x' = (p - z/2) x - y - x r^2, y' = x + (p - z/2) y - y r^2, z' = q - 1 -
 * z^2: equilibria (0, 0, +-sqrt(q - 1)), eigenvalues p - z/2 +- i and -2z.
 * Hopf curve p = z/2, i.e. q = 1 + 4 p^2, through the fold of the
 * equilibria at (0, 1) where -2z crosses 0: ZH there, and q's extremum
 * (fold) at the same point. To 1e-7. */
static int zh_rhs(double t, const double *y, double p, double *f, void *user) {
  (void)t;
  double q = ((const qpar *)user)->q;
  double a = p - 0.5 * y[2], r2 = y[0] * y[0] + y[1] * y[1];
  f[0] = (a - r2) * y[0] - y[1];
  f[1] = y[0] + (a - r2) * y[1];
  f[2] = q - 1.0 - y[2] * y[2];
  return 0;
}

static void zero_hopf_should_be_at_the_fold_of_equilibria(void **state) {
  (void)state;
  qpar u = {2.0, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(3, zh_rhs, &u);
  const double x0[3] = {0, 0, 1.0};
  cylstab_hopf_point h = hopf_start(&ode, 0.0, 1.0, x0);
  cylstab_curve_problem pb = problem(ode, 2.0);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-1.0, 1.0, 0.0, 3.0, &co);
  cylstab_curve c;
  run_hopf(&pb, &h, &co, &c);
  print_ends("ZH", &c);
  const cylstab_curve_point *zh = find_label(&c, CYLSTAB_CL_ZH, 0);
  const cylstab_curve_point *fo = find_label(&c, CYLSTAB_CL_FOLD, 0);
  assert_non_null(zh);
  assert_non_null(fo);
  fprintf(stderr, "ZH at p = %.3g, q = %.12f; fold at p = %.3g, q = %.12f\n",
          zh->p, zh->q, fo->p, fo->q);
  assert_true(fabs(zh->p) < 1e-7 && fabs(zh->q - 1.0) < 1e-7);
  assert_true(fabs(fo->p) < 1e-7 && fabs(fo->q - 1.0) < 1e-7);
  assert_int_equal(count_label(&c, CYLSTAB_CL_ZH), 1);
  for (size_t i = 0; i < c.n; i++)
    assert_true(fabs(c.pts[i].q - 1.0 - 4.0 * c.pts[i].p * c.pts[i].p) < 1e-8);
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

/* Tolerances: the curve 1e-7 and the angle 1e-8 (required; Newton's
 * residual 1e-10 with multipliers from CVODE at rtol 1e-12 leave ~5e-11);
 * R4 at (4/3, 25/18) and R3 at (17/9, 1.5 - (8/9)^2) to 1e-7 (kappa is an
 * unknown, located to 1e-8 in arclength); the fold at (1, 3/2) to 1e-6 in
 * p (its test is the tangent, from central differences of flows, ~1e-8
 * relative, over d(dq/ds)/ds ~ 2) and 1e-8 in q (quadratic there). */
static void ns_curve_should_follow_the_closed_form(void **state) {
  (void)state;
  qpar u = {1.25, HUGE_VAL, 0};
  cylstab_ode ode;
  cylstab_cont_point ns = ns_start(&u, &ode);
  fprintf(stderr, "NS start: p = %.12f, angle %.12f\n", ns.orbit.p, ns.angle);
  cylstab_curve_problem pb = problem(ode, 1.25);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(0.9, 2.0, 0.0, 2.0, &co);
  cylstab_curve c;
  run_cycle(&pb, CYLSTAB_CURVE_NS, &ns, &co, &c);
  print_ends("NS", &c);
  double e_c = 0.0, e_a = 0.0, e_T = 0.0, e_mu = 0.0;
  for (size_t i = 0; i < c.n; i++) {
    const cylstab_curve_point *pt = &c.pts[i];
    double p = pt->p, q = pt->q;
    e_c = fmax(e_c, fabs(q - (1.5 - (p - 1.0) * (p - 1.0))));
    e_a = fmax(e_a, fabs(pt->angle - 2.0 * PI * (0.05 + 0.15 * p)));
    e_T = fmax(e_T, fabs(pt->orbit.period - 2.0 * PI));
    /* an independent check: a pair of the multipliers is e^{+-i angle} */
    double best = HUGE_VAL;
    for (size_t k = 0; k < 4; k++)
      best = fmin(best, hypot(pt->orbit.mult_re[k] - cos(pt->angle),
                              fabs(pt->orbit.mult_im[k]) - sin(pt->angle)));
    e_mu = fmax(e_mu, best);
  }
  fprintf(stderr,
          "NS curve: %zu points, max |q - (3/2 - (p-1)^2)| %.3g, angle %.3g, "
          "period %.3g, multiplier %.3g; %ld Newton iterations, %zu "
          "corrections, flows: %zu variational, %zu tangent, %zu state\n",
          c.n, e_c, e_a, e_T, e_mu, c.newton_iters, c.corrections, c.flows_var,
          c.flows_tan, c.flows_state);
  assert_true(e_c < 1e-7);
  assert_true(e_a < 1e-8);
  assert_true(e_T < 1e-8);
  assert_true(e_mu < 1e-8);
  const cylstab_curve_point *r4 = find_label(&c, CYLSTAB_CL_R4, 0);
  const cylstab_curve_point *r3 = find_label(&c, CYLSTAB_CL_R3, 0);
  const cylstab_curve_point *fo = find_label(&c, CYLSTAB_CL_FOLD, 0);
  assert_non_null(r4);
  assert_non_null(r3);
  assert_non_null(fo);
  fprintf(stderr,
          "R4 at p = %.12f, q = %.12f (angle %.12f); R3 at p = %.12f; fold "
          "at p = %.12f, q = %.12f\n",
          r4->p, r4->q, r4->angle, r3->p, fo->p, fo->q);
  assert_true(fabs(r4->p - 4.0 / 3.0) < 1e-7);
  assert_true(fabs(r4->q - 25.0 / 18.0) < 1e-7);
  assert_true(fabs(r4->angle - PI / 2.0) < 1e-7);
  assert_true(fabs(r3->p - 17.0 / 9.0) < 1e-7);
  assert_true(fabs(r3->q - (1.5 - 64.0 / 81.0)) < 1e-7);
  assert_true(fabs(fo->p - 1.0) < 1e-6);
  assert_true(fabs(fo->q - 1.5) < 1e-8);
  assert_int_equal(c.n_special, 5); /* R4, R3, fold and the two ends */
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_RANGE);
  assert_residuals(&c, co.newton_tol);
  assert_true(u.q == 1.25);
  cylstab_curve_free(&c);
}

/* ---- fold of cycles: r' = r (a + b r^2 - r^4), th' = 1 + r^2/2 -------------
 * p = a, q = b. Cycles r^2 = (b +- sqrt(b^2 + 4a))/2: they meet in a fold
 * on the parabola b^2 + 4a = 0 (b > 0), at r^2 = b/2 with the period
 * 2 pi / (1 + b/4) (the phase speed depends on r, so the double multiplier
 * 1 has a Jordan block, the generic LPC). To 1e-7 (required), the
 * period and radius to 1e-8. */
static int lpc_rhs(double t, const double *y, double p, double *f, void *user) {
  (void)t;
  double q = ((const qpar *)user)->q, r2 = y[0] * y[0] + y[1] * y[1];
  double g = p + q * r2 - r2 * r2, w = 1.0 + 0.5 * r2;
  f[0] = g * y[0] - w * y[1];
  f[1] = w * y[0] + g * y[1];
  return 0;
}

static void lpc_curve_should_follow_the_parabola(void **state) {
  (void)state;
  qpar u = {1.0, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(2, lpc_rhs, &u);
  const double y0[2] = {1.0, 0.0};
  cylstab_cont_point lpc =
      branch_point(&ode, -0.1, y0, -0.4, -0.1, -1, CYLSTAB_PT_LPC);
  fprintf(stderr, "LPC start: p = %.12f\n", lpc.orbit.p);
  cylstab_curve_problem pb = problem(ode, 1.0);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-1.0, 0.0, 0.5, 1.5, &co);
  cylstab_curve c;
  run_cycle(&pb, CYLSTAB_CURVE_LPC, &lpc, &co, &c);
  print_ends("LPC", &c);
  double e_c = 0.0, e_T = 0.0, e_r = 0.0;
  for (size_t i = 0; i < c.n; i++) {
    const cylstab_curve_point *pt = &c.pts[i];
    double p = pt->p, q = pt->q;
    e_c = fmax(e_c, fabs(q * q + 4.0 * p));
    e_T = fmax(e_T, fabs(pt->orbit.period - 2.0 * PI / (1.0 + q / 4.0)));
    for (size_t k = 0; k < pt->orbit.m; k++) {
      const double *x = pt->orbit.x + 2 * k;
      e_r = fmax(e_r, fabs(x[0] * x[0] + x[1] * x[1] - q / 2.0));
    }
  }
  fprintf(stderr,
          "LPC curve: %zu points, max |b^2 + 4a| %.3g, period %.3g, r^2 %.3g; "
          "%ld iterations\n",
          c.n, e_c, e_T, e_r, c.newton_iters);
  assert_true(e_c < 1e-7);
  assert_true(e_T < 1e-8);
  assert_true(e_r < 1e-8);
  assert_true(c.n > 10);
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.n_special, 2); /* the two ends only */
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

/* ---- the fold of cycles at a large scale ---------------------------------
 * The system above in the state y = S x, S = 1e4: cycles |y|^2 = S^2 r^2,
 * the same parabola b^2 + 4a = 0, period 2 pi / (1 + b/4) and |y|^2 =
 * S^2 b/2 on it. The shooting rows sum terms of size |y| ~ 1e4, whose
 * rounding (~1e-12) an absolute newton_tol 1e-10 barely clears and the
 * integration's (rtol 1e-12 of 1e4) does not: the corrector is held to
 * newton_tol relative to the rows' scale and the correction to newton_tol
 * relative to the iterate's size. The curve to 1e-7 (as at S = 1), the
 * period to 1e-8 and |y|^2 / S^2 to 1e-8. */
#define LPC_SCALE 1e4
static int lpc_big_rhs(double t, const double *y, double p, double *f,
                       void *user) {
  double x[2] = {y[0] / LPC_SCALE, y[1] / LPC_SCALE};
  int st = lpc_rhs(t, x, p, f, user);
  f[0] *= LPC_SCALE;
  f[1] *= LPC_SCALE;
  return st;
}

static void lpc_curve_at_a_large_scale_should_follow_the_parabola(void **s) {
  (void)s;
  qpar u = {1.0, HUGE_VAL, 0};
  /* the start: the unit system's located fold of cycles, its state scaled
   * by S (corrected again at fixed q by the curve's start); the arclength
   * measures the state as it is, so the steps are scaled by S to cover
   * (p, q) as at S = 1 */
  cylstab_ode ode1 = support_ode(2, lpc_rhs, &u);
  const double y1[2] = {1.0, 0.0};
  cylstab_cont_point lpc =
      branch_point(&ode1, -0.1, y1, -0.4, -0.1, -1, CYLSTAB_PT_LPC);
  for (size_t k = 0; k < lpc.orbit.m * lpc.orbit.n; k++)
    lpc.orbit.x[k] *= LPC_SCALE;
  for (size_t k = 0; k < lpc.orbit.n; k++) {
    lpc.orbit.xmin[k] *= LPC_SCALE;
    lpc.orbit.xmax[k] *= LPC_SCALE;
    lpc.orbit.xmean[k] *= LPC_SCALE;
  }
  cylstab_ode ode = support_ode(2, lpc_big_rhs, &u);
  cylstab_curve_problem pb = problem(ode, 1.0);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-1.0, 0.0, 0.5, 1.5, &co);
  co.ds *= LPC_SCALE;
  co.ds_min *= LPC_SCALE;
  co.ds_max *= LPC_SCALE;
  cylstab_curve c;
  run_cycle(&pb, CYLSTAB_CURVE_LPC, &lpc, &co, &c);
  print_ends("LPC x 1e4", &c);
  double e_c = 0.0, e_T = 0.0, e_r = 0.0;
  for (size_t i = 0; i < c.n; i++) {
    const cylstab_curve_point *pt = &c.pts[i];
    double p = pt->p, q = pt->q;
    e_c = fmax(e_c, fabs(q * q + 4.0 * p));
    e_T = fmax(e_T, fabs(pt->orbit.period - 2.0 * PI / (1.0 + q / 4.0)));
    for (size_t k = 0; k < pt->orbit.m; k++) {
      const double *x = pt->orbit.x + 2 * k;
      e_r =
          fmax(e_r, fabs((x[0] * x[0] + x[1] * x[1]) / (LPC_SCALE * LPC_SCALE) -
                         q / 2.0));
    }
  }
  fprintf(stderr,
          "LPC curve x 1e4: %zu points, max |b^2 + 4a| %.3g, period %.3g, "
          "|y|^2/S^2 %.3g; %ld iterations\n",
          c.n, e_c, e_T, e_r, c.newton_iters);
  assert_true(e_c < 1e-7);
  assert_true(e_T < 1e-8);
  assert_true(e_r < 1e-8);
  assert_true(c.n > 10);
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.n_special, 2);
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

static void pd_curve_should_follow_the_closed_form(void **state) {
  (void)state;
  qpar u = {0.5, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(3, pd_rhs, &u);
  const double y0[3] = {1.1, 0.0, 0.05};
  cylstab_cont_point pd =
      branch_point(&ode, 0.8, y0, 0.8, 0.95, 1, CYLSTAB_PT_PD);
  fprintf(stderr, "PD start: p = %.12f\n", pd.orbit.p);
  assert_true(fabs(pd.orbit.p - 0.875) < 1e-6);
  cylstab_curve_problem pb = problem(ode, 0.5);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(0.0, 1.5, -1.0, 1.2, &co);
  cylstab_curve c;
  run_cycle(&pb, CYLSTAB_CURVE_PD, &pd, &co, &c);
  print_ends("PD", &c);
  double e_c = 0.0, e_mu = 0.0, e_T = 0.0;
  for (size_t i = 0; i < c.n; i++) {
    const cylstab_curve_point *pt = &c.pts[i];
    e_c = fmax(e_c, fabs(pt->p - (1.0 - 0.5 * pt->q * pt->q)));
    e_T = fmax(e_T, fabs(pt->orbit.period - 2.0 * PI));
    double best = HUGE_VAL;
    for (size_t k = 0; k < 3; k++)
      best =
          fmin(best, hypot(pt->orbit.mult_re[k] + 1.0, pt->orbit.mult_im[k]));
    e_mu = fmax(e_mu, best);
  }
  fprintf(stderr,
          "PD curve: %zu points, max |p - (1 - q^2/2)| %.3g, |mu + 1| %.3g, "
          "period %.3g\n",
          c.n, e_c, e_mu, e_T);
  assert_true(e_c < 1e-7);
  assert_true(e_mu < 1e-7);
  assert_true(e_T < 1e-8);
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.n_special, 2);
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

/* ---- error paths ------------------------------------------------------------
 */

/* A start that is not a Hopf point (p moved by 0.3 off the ellipse): the
 * correction at fixed q finds the true one 0.3 away and the start is
 * refused; nothing is returned and q is back at its start value. */
static void hopf_start_off_the_curve_should_be_refused(void **state) {
  (void)state;
  qpar u = {0.5, HUGE_VAL, 0};
  cylstab_ode ode;
  cylstab_hopf_point h = ellipse_start(&u, &ode);
  h.p += 0.3;
  cylstab_curve_problem pb = problem(ode, 0.5);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-2.0, 2.0, -3.0, 3.0, &co);
  cylstab_curve_run *r = (cylstab_curve_run *)&co; /* must become NULL */
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_curve_hopf_set(&pb, &h, &co, &r, &d);
  fprintf(stderr, "off the curve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_ERR_INPUT);
  assert_null(r);
  assert_non_null(strstr(d.message, "not a hopf point"));
  assert_true(u.q == 0.5);
  /* omega <= 0: not a Hopf point either */
  h.p -= 0.3;
  h.omega = 0.0;
  cylstab_curve c;
  assert_int_equal(cylstab_curve_hopf(&pb, &h, &co, &c, &d), CYLSTAB_ERR_INPUT);
  assert_int_equal(c.n, 0);
  assert_null(c.pts);
}

/* A regular orbit passed off as an NS point (the branch's start at p =
 * 1.7, 0.2 from the NS point), and an NS point passed as a PD start. */
static void cycle_start_that_is_not_special_should_be_refused(void **state) {
  (void)state;
  qpar u = {1.25, HUGE_VAL, 0};
  cylstab_ode ode;
  cylstab_cont_point ns = ns_start(&u, &ode);
  cylstab_curve_problem pb = problem(ode, 1.25);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(0.4, 2.2, 0.0, 2.0, &co);
  cylstab_curve_run *r = NULL;
  cylstab_diag d;
  assert_int_equal(
      cylstab_curve_cycle_set(&pb, CYLSTAB_CURVE_PD, &ns, &co, &r, &d),
      CYLSTAB_ERR_INPUT);
  fprintf(stderr, "NS as PD: %s\n", d.message);
  assert_null(r);
  /* the regular orbit at p = 1.7 on the same cycle branch */
  cylstab_cont_point reg = ns;
  cylstab_shooter *s = shooter(&ode);
  const double y0[4] = {1.0, 0.0, 0.01, 0.0};
  memset(&reg.orbit, 0, sizeof reg.orbit);
  assert_int_equal(cylstab_periodic_guess_sim(s, 1.7, y0, &reg.orbit, &d),
                   CYLSTAB_OK);
  assert_int_equal(cylstab_periodic_solve(s, &reg.orbit, &d), CYLSTAB_OK);
  cylstab_shooter_free(s);
  int st = cylstab_curve_cycle_set(&pb, CYLSTAB_CURVE_NS, &reg, &co, &r, &d);
  fprintf(stderr, "regular orbit as NS: %s\n", d.message);
  assert_true(st == CYLSTAB_ERR_INPUT || st == CYLSTAB_ERR_NOCONV);
  assert_null(r);
  assert_true(u.q == 1.25);
}

/* Newton that cannot converge: newton_tol below what the arithmetic (Hopf)
 * or the integration (cycles) can deliver. */
static void impossible_newton_tol_should_fail_the_start(void **state) {
  (void)state;
  qpar u = {0.5, HUGE_VAL, 0};
  cylstab_ode ode;
  cylstab_hopf_point h = ellipse_start(&u, &ode);
  cylstab_curve_problem pb = problem(ode, 0.5);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-2.0, 2.0, -3.0, 3.0, &co);
  co.newton_tol = 1e-30;
  cylstab_curve c;
  cylstab_diag d;
  assert_int_equal(cylstab_curve_hopf(&pb, &h, &co, &c, &d),
                   CYLSTAB_ERR_NOCONV);
  fprintf(stderr, "Hopf, newton_tol 1e-30: %s\n", d.message);
  assert_non_null(strstr(d.message, "could not be corrected"));
  assert_int_equal(c.n, 0);
  qpar v = {1.25, HUGE_VAL, 0};
  cylstab_cont_point ns = ns_start(&v, &ode);
  pb = problem(ode, 1.25);
  cylstab_curve_opts_default(0.4, 2.2, 0.0, 2.0, &co);
  co.newton_tol = 1e-20;
  co.newton_max_iter = 3;
  assert_int_equal(cylstab_curve_cycle(&pb, CYLSTAB_CURVE_NS, &ns, &co, &c, &d),
                   CYLSTAB_ERR_NOCONV);
  fprintf(stderr, "NS, newton_tol 1e-20: %s\n", d.message);
  assert_non_null(strstr(d.message, "did not converge"));
  assert_int_equal(c.n, 0);
}

/* A problem that refuses q > 1.5: the direction that gets there fails,
 * and says where and why; the points up to there are kept, the last one
 * marked MX; the other direction is unaffected. */
static void refused_q_should_end_the_direction_with_a_failure(void **state) {
  (void)state;
  qpar u = {0.5, HUGE_VAL, 0};
  cylstab_ode ode;
  cylstab_hopf_point h = ellipse_start(&u, &ode);
  u.q_refuse = 1.5;
  cylstab_curve_problem pb = problem(ode, 0.5);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(-2.0, 2.0, -3.0, 3.0, &co);
  co.direction = 1;
  cylstab_curve c;
  run_hopf(&pb, &h, &co, &c);
  print_ends("refused q", &c);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_FAILURE);
  assert_true(c.end_status[1] < 0);
  assert_non_null(strstr(c.end_reason[1], "refused q"));
  assert_non_null(strstr(c.end_reason[1], "(p, q)"));
  cylstab_curve_free(&c);
  /* with names given, the messages use them, not p and q */
  co.p_name = "nu";
  co.q_name = "delta";
  run_hopf(&pb, &h, &co, &c);
  assert_non_null(strstr(c.end_reason[1], "(nu, delta) = ("));
  assert_null(strstr(c.end_reason[1], "(p, q)"));
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_NONE);
  assert_int_equal(c.pts[c.n - 1].label, CYLSTAB_CL_MX);
  assert_true(c.pts[c.n - 1].q <= 1.5 && c.pts[c.n - 1].q > 1.4);
  assert_true(c.failed_steps > 0);
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

static void bad_options_should_be_refused(void **state) {
  (void)state;
  qpar u = {0.5, HUGE_VAL, 0};
  cylstab_ode ode;
  cylstab_hopf_point h = ellipse_start(&u, &ode);
  cylstab_curve_problem pb = problem(ode, 0.5);
  cylstab_curve_opts good, co;
  cylstab_curve_opts_default(-2.0, 2.0, -3.0, 3.0, &good);
  cylstab_curve c;
  cylstab_diag d;
  co = good;
  co.ds_min = 1.0; /* above ds */
  assert_int_equal(cylstab_curve_hopf(&pb, &h, &co, &c, &d), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(d.message, "ds_min"));
  co = good;
  co.q_min = 3.0; /* empty box */
  assert_int_equal(cylstab_curve_hopf(&pb, &h, &co, &c, &d), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(d.message, "box"));
  co = good;
  co.p_max = 0.5; /* start outside the box */
  assert_int_equal(cylstab_curve_hopf(&pb, &h, &co, &c, &d), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(d.message, "outside"));
  co = good;
  co.locate_tol = NAN;
  assert_int_equal(cylstab_curve_hopf(&pb, &h, &co, &c, &d), CYLSTAB_ERR_INPUT);
  co = good;
  co.cycle_jac = 7;
  assert_int_equal(cylstab_curve_hopf(&pb, &h, &co, &c, &d), CYLSTAB_ERR_INPUT);
  co = good;
  co.q_scale = 0.0;
  assert_int_equal(cylstab_curve_hopf(&pb, &h, &co, &c, &d), CYLSTAB_ERR_INPUT);
  cylstab_curve_problem bad = pb;
  bad.set_q = NULL;
  assert_int_equal(cylstab_curve_hopf(&bad, &h, &good, &c, &d),
                   CYLSTAB_ERR_INPUT);
  bad = pb;
  bad.q = NAN;
  assert_int_equal(cylstab_curve_hopf(&bad, &h, &good, &c, &d),
                   CYLSTAB_ERR_INPUT);
  cylstab_cont_point cp;
  memset(&cp, 0, sizeof cp);
  cylstab_curve_run *r = NULL;
  assert_int_equal(
      cylstab_curve_cycle_set(&pb, CYLSTAB_CURVE_HOPF, &cp, &good, &r, &d),
      CYLSTAB_ERR_INPUT);
  assert_null(r);
  assert_int_equal(c.n, 0);
  assert_true(u.q == 0.5);
}

static void names_should_be_stable(void **state) {
  (void)state;
  assert_string_equal(cylstab_curve_label_name(CYLSTAB_CL_FOLD), "fold");
  assert_string_equal(cylstab_curve_label_name(CYLSTAB_CL_NSNS), "NSNS");
  assert_string_equal(cylstab_curve_label_name(99), "");
  assert_string_equal(cylstab_curve_end_name(CYLSTAB_CURVE_END_CLOSED),
                      "closed");
  assert_string_equal(cylstab_curve_kind_name(CYLSTAB_CURVE_NS), "ns");
}

/* ---- a cusp of folds of cycles: r' = r f(r^2), th' = 1 + r^2/20 ----------
 * f(u) = a + b u + 3 u^2 - u^3, p = a, q = b. Cycles are the roots u = r^2
 * > 0 of f; two of them meet in a fold where also f'(u) = b + 6 u - 3 u^2
 * = 0, so for -3 < b < 0 the branch has two folds, at u = 1 +- sqrt(1 +
 * b/3). With u = 1 + v the fold set is b + 3 = 3 v^2, a - 1 = -3 v^2 -
 * 2 v^3: the two LPC curves meet in a cusp at (a, b) = (1, -3), the
 * curve's extremum in q. Started near the cusp (b = -2.99, the inner
 * fold), the curve turns there and comes back along the outer fold, which
 * at the start's b lies 7e-4 away in a with a period 0.03 shorter: it
 * passes within a step of the start, travelling the other way, so it must
 * go on to the box, not end "closed". The points to 1e-7 of f = f' = 0 (as
 * the parabola above); the cusp to 1e-7 in a and b (v is located to
 * locate_tol = 1e-8 in arclength, and a, b are quadratic in v there). */
static int cusp_rhs(double t, const double *y, double p, double *f,
                    void *user) {
  (void)t;
  double q = ((const qpar *)user)->q, u = y[0] * y[0] + y[1] * y[1];
  double g = p + q * u + 3.0 * u * u - u * u * u, w = 1.0 + 0.05 * u;
  f[0] = g * y[0] - w * y[1];
  f[1] = w * y[0] + g * y[1];
  return 0;
}

static void lpc_curve_past_a_cusp_should_not_close(void **state) {
  (void)state;
  const double b0 = -2.99;
  qpar u = {b0, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(2, cusp_rhs, &u);
  const double y0[2] = {1.2, 0.0};
  /* a = 1.2: one cycle (u ~ 2.2); down in a to the first fold */
  cylstab_cont_point lpc =
      branch_point(&ode, 1.2, y0, 0.8, 1.2, -1, CYLSTAB_PT_LPC);
  double uf = 1.0 - sqrt(1.0 + b0 / 3.0); /* the inner fold */
  fprintf(stderr, "cusp LPC start: p = %.12f (closed form %.12f)\n",
          lpc.orbit.p, -(b0 * uf + 3.0 * uf * uf - uf * uf * uf));
  cylstab_curve_problem pb = problem(ode, b0);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(0.0, 2.0, -3.5, -2.0, &co);
  cylstab_curve c;
  run_cycle(&pb, CYLSTAB_CURVE_LPC, &lpc, &co, &c);
  print_ends("cusp LPC", &c);
  double e_f = 0.0, e_d = 0.0;
  for (size_t i = 0; i < c.n; i++) {
    const cylstab_curve_point *pt = &c.pts[i];
    double a = pt->p, b = pt->q;
    for (size_t k = 0; k < pt->orbit.m; k++) {
      const double *x = pt->orbit.x + 2 * k;
      double r2 = x[0] * x[0] + x[1] * x[1];
      e_f = fmax(e_f, fabs(a + b * r2 + 3.0 * r2 * r2 - r2 * r2 * r2));
      e_d = fmax(e_d, fabs(b + 6.0 * r2 - 3.0 * r2 * r2));
    }
  }
  fprintf(stderr, "cusp LPC curve: %zu points, max |f| %.3g, |f'| %.3g\n", c.n,
          e_f, e_d);
  assert_true(e_f < 1e-7);
  assert_true(e_d < 1e-7);
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_RANGE);
  const cylstab_curve_point *cusp = find_label(&c, CYLSTAB_CL_FOLD, 0);
  assert_non_null(cusp);
  fprintf(stderr, "cusp: (%.12f, %.12f)\n", cusp->p, cusp->q);
  assert_true(fabs(cusp->q + 3.0) < 1e-7);
  assert_true(fabs(cusp->p - 1.0) < 1e-7);
  assert_int_equal(count_label(&c, CYLSTAB_CL_FOLD), 1);
  assert_residuals(&c, co.newton_tol);
  cylstab_curve_free(&c);
}

/* ---- the Lorenz system: x' = s (y - x), y' = x (p - z) - y, z' = x y - q z
 * with s = 10 and q = beta: the equilibria C+- = (+-sqrt(q (p - 1)),
 * +-sqrt(q (p - 1)), p - 1) lose stability at the Hopf point p = s (s + q
 * + 3) / (s - q - 1) (24.7368 at q = 8/3), omega^2 = 2 s (s + 1) / (s - q
 * - 1) (Sparrow 1982). Its scale is not O(1): z ~ 24, the Jacobian's
 * entries up to 24, the augmented system's rows of that size and larger,
 * so a residual of 1e-10 in absolute terms is a few units of rounding of
 * the terms summed; the tolerances are relative to the problem's scale. */
static int lorenz_rhs(double t, const double *y, double p, double *f,
                      void *user) {
  (void)t;
  double q = ((const qpar *)user)->q, s = 10.0;
  f[0] = s * (y[1] - y[0]);
  f[1] = y[0] * (p - y[2]) - y[1];
  f[2] = y[0] * y[1] - q * y[2];
  return 0;
}

static void lorenz_hopf_curve_should_follow_the_closed_form(void **state) {
  (void)state;
  qpar u = {8.0 / 3.0, HUGE_VAL, 0};
  cylstab_ode ode = support_ode(3, lorenz_rhs, &u);
  double p0 = 10.0 * (10.0 + u.q + 3.0) / (10.0 - u.q - 1.0);
  double e = sqrt(u.q * (p0 - 1.0));
  const double x0[3] = {e, e, p0 - 1.0};
  cylstab_hopf_point h = hopf_start(&ode, 20.0, 30.0, x0);
  fprintf(stderr, "Lorenz Hopf at p = %.12g (closed form %.12g)\n", h.p, p0);
  assert_true(fabs(h.p - p0) < 1e-7 * p0);
  cylstab_curve_problem pb = problem(ode, u.q);
  cylstab_curve_opts co;
  cylstab_curve_opts_default(20.0, 30.0, 2.4, 2.9, &co);
  cylstab_curve c;
  run_hopf(&pb, &h, &co, &c);
  print_ends("Lorenz", &c);
  assert_true(c.n > 10);
  double e_set = 0.0;
  for (size_t i = 0; i < c.n; i++) {
    double q = c.pts[i].q, p = c.pts[i].p;
    double ph = 10.0 * (10.0 + q + 3.0) / (10.0 - q - 1.0);
    e_set = fmax(e_set, fabs(p - ph) / ph);
  }
  fprintf(stderr,
          "Lorenz Hopf curve: %zu points, max |p - p_H(q)| / p_H "
          "%.3g\n",
          c.n, e_set);
  assert_true(e_set < 1e-8);
  for (int k = 0; k < 2; k++)
    assert_int_equal(c.end[k], CYLSTAB_CURVE_END_RANGE);
  cylstab_curve_free(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(lorenz_hopf_curve_should_follow_the_closed_form),
      cmocka_unit_test(ellipse_hopf_curve_should_follow_the_closed_form),
      cmocka_unit_test(ellipse_l1_without_richardson_should_be_less_accurate),
      cmocka_unit_test(bautin_gh_should_be_at_the_origin),
      cmocka_unit_test(bt_point_should_be_at_the_origin),
      cmocka_unit_test(double_hopf_should_be_where_the_curves_cross),
      cmocka_unit_test(neutral_saddle_of_the_rest_should_not_be_double_hopf),
      cmocka_unit_test(zero_hopf_should_be_at_the_fold_of_equilibria),
      cmocka_unit_test(ns_curve_should_follow_the_closed_form),
      cmocka_unit_test(lpc_curve_should_follow_the_parabola),
      cmocka_unit_test(lpc_curve_at_a_large_scale_should_follow_the_parabola),
      cmocka_unit_test(lpc_curve_past_a_cusp_should_not_close),
      cmocka_unit_test(pd_curve_should_follow_the_closed_form),
      cmocka_unit_test(hopf_start_off_the_curve_should_be_refused),
      cmocka_unit_test(cycle_start_that_is_not_special_should_be_refused),
      cmocka_unit_test(impossible_newton_tol_should_fail_the_start),
      cmocka_unit_test(refused_q_should_end_the_direction_with_a_failure),
      cmocka_unit_test(bad_options_should_be_refused),
      cmocka_unit_test(names_should_be_stable),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
