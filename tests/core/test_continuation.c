/* Continuation of periodic orbits and cycle bifurcations, against closed
 * forms and published values: the model's van der Pol limit, the Hopf
 * normal form, a Neimark-Sacker case with a closed-form answer, the first
 * period doubling of the Rossler system, and the default cylinder branch. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/continuation.h"
#include "cylstab/core/periodic.h"
#include "support_core.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

static cylstab_periodic_opts popts(void) {
  cylstab_periodic_opts op;
  cylstab_periodic_opts_default(&op);
  return op;
}

static cylstab_shooter *make_shooter(const cylstab_ode *ode,
                                     const cylstab_periodic_opts *op) {
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  int st = cylstab_shooter_create(ode, op, &s, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "shooter: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  return s;
}

static void start_from_sim(cylstab_shooter *s, double p, const double *y0,
                           cylstab_orbit *o) {
  cylstab_diag d;
  memset(o, 0, sizeof *o);
  int st = cylstab_periodic_guess_sim(s, p, y0, o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "guess: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  st = cylstab_periodic_solve(s, o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "solve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
}

static void run_branch(cylstab_shooter *s, const cylstab_orbit *start, double a,
                       double b, int dir, cylstab_branch *br) {
  cylstab_cont_opts co;
  cylstab_cont_opts_default(a, b, &co);
  co.direction = dir;
  cylstab_diag d;
  int st = cylstab_continue(s, start, &co, br, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "continue: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
}

/* The branch of ode through the orbit found from a simulation at p0 from
 * y0, continued over [a, b] in direction dir. Returns the shooter. */
static cylstab_shooter *branch_from_sim(const cylstab_ode *ode,
                                        const cylstab_periodic_opts *op,
                                        double p0, const double *y0, double a,
                                        double b, int dir, cylstab_branch *br) {
  cylstab_shooter *s = make_shooter(ode, op);
  cylstab_orbit o;
  start_from_sim(s, p0, y0, &o);
  run_branch(s, &o, a, b, dir, br);
  return s;
}

/* Every point the branch reports as converged has a recomputed residual
 * within newton_tol (the library's own check; asserted here for every
 * point of every branch in this file). */
static void assert_residuals(const cylstab_branch *br, double tol) {
  for (size_t i = 0; i < br->n; i++)
    assert_true(br->pts[i].orbit.residual <= tol);
}

static const cylstab_cont_point *find_type(const cylstab_branch *br, int type) {
  for (size_t i = 0; i < br->n; i++)
    if (br->pts[i].type == type)
      return &br->pts[i];
  return NULL;
}

/* ---- Hopf normal form x' = p x - w y - x r^2, y' = w x + p y - y r^2 ---
 * cycle r = sqrt(p) for p > 0, period 2 pi / w, born at p = 0
 * (support_hopf_nf_rhs) */
/* The Hopf point of the normal form as the stability work finds it:
 * cylstab_hopf_scan (src/core/hopf.c) over p in [-0.5, 0.5] from the
 * equilibrium 0. Its conventions (hopf.h, Kuznetsov): <q, q> = 1 and, for
 * z' = (a + i w) z + s z|z|^2 in x, y with s = -1, l1 = 2 s / w. */
static cylstab_hopf_point hnf_hopf(double *w) {
  cylstab_ode ode = support_ode(2, support_hopf_nf_rhs, w);
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  cylstab_hopf_point h[4];
  size_t nf = 0;
  cylstab_diag d;
  const double x0[2] = {0.0, 0.0};
  int st = cylstab_hopf_scan(&ode, -0.5, 0.5, 11, NULL, NULL, x0, &ho, h, 4,
                             &nf, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "hopf scan: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  assert_int_equal(nf, 1);
  /* the record the periodic start relies on, against the closed form */
  assert_true(fabs(h[0].p) < 1e-8);
  assert_true(fabs(h[0].omega - *w) < 1e-8);
  assert_true(fabs(h[0].dre_dp - 1.0) < 1e-5);
  assert_true(fabs(h[0].l1 - (-2.0 / *w)) < 1e-4);
  return h[0];
}

/* Radius sqrt(p) and period 2 pi / w (closed form) of the cycle started
 * at the Hopf point; the branch continued towards the Hopf point ends
 * there (H) at p = 0. w = 2 so that a missing 1/omega in the amplitude
 * formula would show. Tolerances: 1e-8 relative (residual 1e-10); the
 * end at p = 0 to 1e-6 (located on dp/ds to cont_locate_tol = 1e-8 in
 * arclength, p(s) quadratic there). */
static void hopf_normal_form_branch_should_start_at_the_hopf_point(void **s_) {
  (void)s_;
  double w = 2.0;
  cylstab_ode ode = support_ode(2, support_hopf_nf_rhs, &w);
  cylstab_periodic_opts par = popts();
  cylstab_shooter *s = make_shooter(&ode, &par);
  cylstab_hopf_point h = hnf_hopf(&w);
  cylstab_orbit o;
  cylstab_diag d;
  double p0 = 0.04;
  assert_int_equal(cylstab_periodic_guess_hopf(&h, p0, par.segments, &o, &d),
                   CYLSTAB_OK);
  /* the guess itself is the cycle of the normal form (to the accuracy of
   * l1 and dRe/dp from the finite differences of src/core/hopf.c) */
  fprintf(stderr, "hopf guess radius rel err %.3g\n",
          fabs(hypot(o.x[0], o.x[1]) - sqrt(p0)) / sqrt(p0));
  assert_true(fabs(hypot(o.x[0], o.x[1]) - sqrt(p0)) / sqrt(p0) < 1e-3);
  int st = cylstab_periodic_solve(s, &o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "solve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  fprintf(stderr,
          "hopf normal form p = %.2f: radius rel err %.3g, period rel err "
          "%.3g, |mu_triv - 1| %.3g\n",
          p0, fabs(o.xmax[0] - sqrt(p0)) / sqrt(p0), fabs(o.period - PI) / PI,
          o.trivial_error);
  assert_true(fabs(o.xmax[0] - sqrt(p0)) / sqrt(p0) < 1e-8);
  assert_true(fabs(o.period - 2.0 * PI / w) / (2.0 * PI / w) < 1e-8);
  /* nontrivial multiplier exp(-2 p T) */
  size_t k = 1 - o.trivial;
  assert_true(fabs(o.mult_re[k] - exp(-2.0 * p0 * PI)) < 1e-8);
  /* the wrong side of the Hopf point has no cycle */
  assert_int_equal(cylstab_periodic_guess_hopf(&h, -0.01, 4, &o, &d),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_periodic_guess_hopf(&h, p0, 4, &o, &d), CYLSTAB_OK);
  assert_int_equal(cylstab_periodic_solve(s, &o, &d), CYLSTAB_OK);
  cylstab_branch br;
  run_branch(s, &o, -0.5, 0.5, -1, &br);
  const cylstab_cont_point *hp = find_type(&br, CYLSTAB_PT_H);
  assert_non_null(hp);
  fprintf(stderr,
          "hopf normal form branch: %zu points, ends at H p = %.3g "
          "(period %.12g)\n",
          br.n, hp->orbit.p, hp->orbit.period);
  assert_true(fabs(hp->orbit.p) < 1e-6);
  assert_true(fabs(hp->orbit.period - PI) < 1e-6);
  for (size_t i = 0; i < br.n; i++) {
    const cylstab_orbit *oi = &br.pts[i].orbit;
    if (br.pts[i].type != CYLSTAB_PT_H) {
      assert_true(fabs(oi->xmax[0] - sqrt(oi->p)) < 1e-8);
      assert_true(oi->stable);
    }
  }
  assert_residuals(&br, par.newton_tol);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}

/* ---- Neimark-Sacker with a closed form: two Hopf normal forms ----
 * r' = r (p - r^2), th1' = 1; rho' = rho (r^2 - a - rho^2), th2' = w2.
 * The cycle rho = 0, r = sqrt(p) has multipliers 1, exp(-2 p 2pi) and
 * exp((p - a) 2 pi) e^{+-i w2 2 pi}: a torus is born at p = a with angle
 * 2 pi w2 (mod 2 pi). */
typedef struct ns_par {
  double a, w2;
} ns_par;

static int ns_rhs(double t, const double *y, double p, double *f, void *user) {
  (void)t;
  const ns_par *q = user;
  double r2 = y[0] * y[0] + y[1] * y[1];
  double g = r2 - q->a - (y[2] * y[2] + y[3] * y[3]);
  f[0] = y[0] * (p - r2) - y[1];
  f[1] = y[1] * (p - r2) + y[0];
  f[2] = y[2] * g - q->w2 * y[3];
  f[3] = y[3] * g + q->w2 * y[2];
  return 0;
}

/* Located to 1e-6 in p as the issue asks (cont_locate_tol = 1e-8); the
 * angle to 1e-6 (the multipliers carry ~1e-9 errors). w2 = 1.3 so that
 * the "mod 2 pi" matters: 2 pi w2 mod 2 pi = 0.6 pi. */
static void ns_case_should_be_located_at_p_equal_a(void **state) {
  (void)state;
  ns_par q = {1.0, 1.3};
  cylstab_ode ode = support_ode(4, ns_rhs, &q);
  cylstab_periodic_opts par = popts();
  cylstab_shooter *s = make_shooter(&ode, &par);
  const double y0[4] = {0.5, 0.0, 0.01, 0.0};
  cylstab_orbit o;
  start_from_sim(s, 0.8, y0, &o);
  assert_true(fabs(o.period - 2.0 * PI) < 1e-8);
  cylstab_branch br;
  run_branch(s, &o, 0.8, 1.3, 1, &br);
  const cylstab_cont_point *ns = find_type(&br, CYLSTAB_PT_NS);
  assert_non_null(ns);
  double angle = fmod(2.0 * PI * q.w2, 2.0 * PI);
  fprintf(stderr, "NS: p = %.12f (error %.3g), angle %.12f (error %.3g)\n",
          ns->orbit.p, fabs(ns->orbit.p - q.a), ns->angle,
          fabs(ns->angle - angle));
  assert_true(fabs(ns->orbit.p - q.a) < 1e-6);
  assert_true(fabs(ns->angle - angle) < 1e-6);
  /* exactly one NS, stable before, unstable after */
  size_t n_ns = 0;
  for (size_t i = 0; i < br.n; i++) {
    const cylstab_cont_point *pt = &br.pts[i];
    if (pt->type == CYLSTAB_PT_NS)
      n_ns++;
    else if (pt->orbit.p < q.a - 1e-3)
      assert_true(pt->orbit.stable);
    else if (pt->orbit.p > q.a + 1e-3)
      assert_false(pt->orbit.stable);
  }
  assert_int_equal(n_ns, 1);
  assert_null(find_type(&br, CYLSTAB_PT_PD));
  assert_null(find_type(&br, CYLSTAB_PT_LPC));
  assert_residuals(&br, par.newton_tol);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}

/* ---- Rossler x' = -y - z, y' = x + a y, z' = b + z (x - c) ---- */
static int rossler_rhs(double t, const double *y, double c, double *f,
                       void *user) {
  (void)t;
  (void)user;
  const double a = 0.2, b = 0.2;
  f[0] = -y[1] - y[2];
  f[1] = y[0] + a * y[1];
  f[2] = b + y[2] * (y[0] - c);
  return 0;
}

/* The first period doubling on the branch from c = 2.5, confirmed by a
 * period-2 orbit found by the same solver (from a simulation) just past
 * it: its period is twice the period at the PD point to 1e-3 relative
 * (the figure; the period varies by O(c - c_PD)), and it is not
 * the period-1 orbit traversed twice (its half-period state is far from
 * its start). */
static void
rossler_first_pd_should_be_confirmed_by_a_period_two_orbit(void **state) {
  (void)state;
  cylstab_ode ode = support_ode(3, rossler_rhs, NULL);
  cylstab_periodic_opts par = popts();
  par.newton_tol = 1e-9; /* |x| ~ 10 here: 1e-10 relative */
  const double y0[3] = {1.0, 1.0, 0.0};
  cylstab_branch br;
  cylstab_shooter *s = branch_from_sim(&ode, &par, 2.5, y0, 2.5, 3.5, 1, &br);
  const cylstab_cont_point *pd = find_type(&br, CYLSTAB_PT_PD);
  assert_non_null(pd);
  assert_residuals(&br, par.newton_tol);
  double c2 = pd->orbit.p + 0.01;
  cylstab_orbit o2;
  start_from_sim(s, c2, y0, &o2);
  double half[3];
  cylstab_diag d;
  assert_int_equal(cylstab_periodic_sample(s, &o2, 0.5 * o2.period, half, &d),
                   CYLSTAB_OK);
  double sep = support_max_diff(half, o2.x, 3);
  double rel = fabs(o2.period - 2.0 * pd->orbit.period) / o2.period;
  fprintf(stderr,
          "Rossler: PD at c = %.10f (period %.10f); period-2 orbit at c = "
          "%.4f: period %.10f, |T2 - 2 T_PD|/T2 = %.3g, half-period "
          "separation %.3g\n",
          pd->orbit.p, pd->orbit.period, c2, o2.period, rel, sep);
  assert_true(rel < 1e-3);
  assert_true(sep > 1e-2);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}

/* A Newton failure is reported, never hidden: with a newton_tol below
 * what the integration can deliver no point is accepted; the branch stops
 * with a failure status and reason instead of reporting points whose
 * residual exceeds the tolerance. */
static void
impossible_tolerance_should_stop_the_branch_with_a_failure(void **state) {
  (void)state;
  double w = 1.0;
  cylstab_ode ode = support_ode(2, support_hopf_nf_rhs, &w);
  cylstab_periodic_opts par = popts();
  cylstab_shooter *s = make_shooter(&ode, &par);
  cylstab_hopf_point h = hnf_hopf(&w);
  cylstab_orbit o;
  cylstab_diag d;
  assert_int_equal(cylstab_periodic_guess_hopf(&h, 0.25, 4, &o, &d),
                   CYLSTAB_OK);
  assert_int_equal(cylstab_periodic_solve(s, &o, &d), CYLSTAB_OK);
  cylstab_shooter_free(s);
  /* now the same start with a tolerance CVODE at rtol 1e-4 cannot meet */
  par.integ.rtol = 1e-4;
  par.integ.atol = 1e-6;
  par.newton_tol = 1e-14;
  s = make_shooter(&ode, &par);
  cylstab_orbit g = o;
  g.p = 0.3;
  assert_int_equal(cylstab_periodic_solve(s, &g, &d), CYLSTAB_ERR_NOCONV);
  fprintf(stderr, "impossible tolerance: %s\n", d.message);
  cylstab_branch br;
  run_branch(s, &o, 0.1, 0.5, 1, &br);
  assert_true(br.end_status[1] < 0);
  assert_non_null(strstr(br.end_reason[1], "cont_ds_min"));
  assert_int_equal(br.n, 1); /* only the start: no step was accepted */
  assert_int_equal(br.pts[0].type, CYLSTAB_PT_START);
  assert_true(br.failed_steps > 0);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}

/* A branch that makes no progress in p stops and says so: steps of 1e-10
 * (cont_ds = cont_ds_min = cont_ds_max) on the normal form's branch
 * r = sqrt(p) move p by about 1e-10 each, so 50 points stay within
 * cont_locate_tol = 1e-8 of the start with no fold among them. Before, the
 * direction ran to cont_max_points (4001 points all at the start's p in
 * the cylinder at cont_ds = 1e-300: 223 s). */
static void stalled_branch_should_stop_and_say_so(void **state) {
  (void)state;
  double w = 1.0;
  cylstab_ode ode = support_ode(2, support_hopf_nf_rhs, &w);
  cylstab_periodic_opts par = popts();
  cylstab_shooter *s = make_shooter(&ode, &par);
  cylstab_hopf_point h = hnf_hopf(&w);
  cylstab_orbit o;
  cylstab_diag d;
  assert_int_equal(cylstab_periodic_guess_hopf(&h, 0.25, 4, &o, &d),
                   CYLSTAB_OK);
  assert_int_equal(cylstab_periodic_solve(s, &o, &d), CYLSTAB_OK);
  cylstab_cont_opts co;
  cylstab_cont_opts_default(0.1, 0.5, &co);
  co.ds = co.ds_min = co.ds_max = 1e-10;
  co.direction = 1;
  cylstab_branch br;
  assert_int_equal(cylstab_continue(s, &o, &co, &br, &d), CYLSTAB_OK);
  fprintf(stderr, "stalled branch: %zu points: %s\n", br.n, br.end_reason[1]);
  assert_int_equal(br.end_status[1], CYLSTAB_NOT_CONVERGED);
  assert_non_null(strstr(br.end_reason[1], "no progress in p"));
  assert_true(br.n <= 1 + 50);
  assert_int_equal(br.pts[br.n - 1].type, CYLSTAB_PT_MX);
  assert_true(fabs(br.pts[br.n - 1].orbit.p - 0.25) < 1e-8);
  cylstab_branch_free(&br);
  /* the default steps on the same branch do progress (no false stop) */
  cylstab_cont_opts_default(0.1, 0.5, &co);
  co.direction = 1;
  assert_int_equal(cylstab_continue(s, &o, &co, &br, &d), CYLSTAB_OK);
  assert_null(strstr(br.end_reason[1], "no progress"));
  assert_true(br.pts[br.n - 1].orbit.p > 0.5 - 1e-9);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(hopf_normal_form_branch_should_start_at_the_hopf_point),
      cmocka_unit_test(ns_case_should_be_located_at_p_equal_a),
      cmocka_unit_test(
          rossler_first_pd_should_be_confirmed_by_a_period_two_orbit),
      cmocka_unit_test(
          impossible_tolerance_should_stop_the_branch_with_a_failure),
      cmocka_unit_test(stalled_branch_should_stop_and_say_so),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
