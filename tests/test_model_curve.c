/* Two-parameter curves of the cylinder (curve.h on system (10)): the NS
 * curve of the default branch in (nu, delta) and a Hopf curve of the
 * trivial equilibrium in (nu, mu), each point checked by the
 * one-parameter tools (the shooter of periodic.h, the Hopf analysis of
 * hopf.h) at its own (nu, q); and the work and time they take. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/continuation.h"
#include "cylstab/core/curve.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"
#include "cylstab/cylinder/stability.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

/* The problem's user data: the model first (the ODE's callbacks read a
 * cylstab_model at this address), rebuilt from the parameter set with
 * key = q, cached. */
typedef struct cyl {
  cylstab_model model;
  cylstab_params par;
  const char *key;
  double q;
  size_t rebuilds;
} cyl;

static int cyl_set_q(void *user, double q) {
  cyl *c = user;
  if (c->q == q)
    return 0;
  char buf[40];
  snprintf(buf, sizeof buf, "%.17g", q);
  cylstab_params p = c->par;
  if (cylstab_params_set(&p, c->key, buf, NULL) != CYLSTAB_OK ||
      cylstab_model_init(&p, &c->model, NULL) != CYLSTAB_OK)
    return 1;
  c->par = p;
  c->q = q;
  c->rebuilds++;
  return 0;
}

static void cyl_init(cyl *c, const char *key, double q) {
  memset(c, 0, sizeof *c);
  cylstab_params_default(&c->par);
  c->key = key;
  c->q = NAN;
  assert_int_equal(cyl_set_q(c, q), 0);
}

static double cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- the NS curve in (nu, delta) -------------------------------------------
 * The default branch has NS points at nu ~ 2.548, 2.636 and 2.767 (the
 * orbit is stable between the last two); the last one, at delta = 88, is
 * found by continuation down from a simulation at nu = 2.82 (below 2.767
 * the orbit is unstable: a simulation at 2.7 settles on a torus) and followed
 * in (nu, delta) over delta in [70, 110] (q_scale 30: delta ~ 88 next to nu ~
 * 3). Every fifth point is re-solved by the shooter of periodic.h at its
 * own (nu, delta) and its multipliers computed there: a complex pair of
 * modulus 1 at the point's angle, to 1e-7 (the shooter's residual 1e-10
 * and CVODE's rtol 1e-12 leave the multipliers ~1e-9 off: its trivial one
 * is 1 to ~1e-11 here), and the orbit the same (period to 1e-8). */
static void cylinder_ns_curve_should_be_confirmed_by_the_shooter(void **st_) {
  (void)st_;
  static cyl C;
  cyl_init(&C, "delta", 88.0);
  cylstab_ode ode;
  cylstab_model_ode(&C.model, 2.82, &ode);
  ode.user = &C;
  cylstab_periodic_opts po;
  cylstab_periodic_opts_from_params(&C.par, &po);
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  assert_int_equal(cylstab_shooter_create(&ode, &po, &s, &d), CYLSTAB_OK);
  cylstab_orbit o;
  memset(&o, 0, sizeof o);
  const double y0[6] = {0, 0, 0, 0, 0.01, 0};
  int st = cylstab_periodic_guess_sim(s, 2.82, y0, &o, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(s, &o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "orbit: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  cylstab_cont_opts cop;
  cylstab_cont_opts_from_params(&C.par, 2.74, 2.82, &cop);
  cop.direction = -1;
  cylstab_branch br;
  assert_int_equal(cylstab_continue(s, &o, &cop, &br, &d), CYLSTAB_OK);
  const cylstab_cont_point *ns = NULL;
  for (size_t i = 0; i < br.n && ns == NULL; i++)
    if (br.pts[i].type == CYLSTAB_PT_NS)
      ns = &br.pts[i];
  assert_non_null(ns);
  fprintf(stderr, "cylinder NS start: nu = %.10f, angle %.10f\n", ns->orbit.p,
          ns->angle);
  assert_true(fabs(ns->orbit.p - 2.7731) < 1e-3);
  cylstab_curve_problem pb;
  memset(&pb, 0, sizeof pb);
  pb.ode = ode;
  pb.set_q = cyl_set_q;
  pb.q = 88.0;
  cylstab_curve_opts co;
  cylstab_curve_opts_default(2.5, 3.0, 70.0, 110.0, &co);
  co.q_scale = 30.0;
  co.shoot = po;
  cylstab_curve c;
  size_t rb0 = C.rebuilds;
  double t0 = cpu_seconds();
  st = cylstab_curve_cycle(&pb, CYLSTAB_CURVE_NS, ns, &co, &c, &d);
  double cpu = cpu_seconds() - t0;
  if (st != CYLSTAB_OK)
    fprintf(stderr, "NS curve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  for (int k = 0; k < 2; k++)
    fprintf(stderr, "cylinder NS curve: direction %d ended %s: %s\n",
            k ? 1 : -1, cylstab_curve_end_name(c.end[k]), c.end_reason[k]);
  fprintf(stderr,
          "cylinder NS curve: %zu points (%zu corrections, %zu solves, %ld "
          "Newton iterations) in %.2f s CPU: %.0f ms per point, %.1f ms per "
          "iteration; segment flows %zu variational, %zu tangent, %zu "
          "state; %zu model rebuilds\n",
          c.n, c.corrections, c.solves, c.newton_iters, cpu,
          1e3 * cpu / (double)c.n, 1e3 * cpu / (double)c.newton_iters,
          c.flows_var, c.flows_tan, c.flows_state, C.rebuilds - rb0);
  assert_true(c.n >= 10);
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.end[1], CYLSTAB_CURVE_END_RANGE);
  /* the work, which unlike the time does not depend on the machine: two
   * evaluations (4 segments each) per Newton step, ~3 per correction */
  assert_true(c.flows_var <= 20 * c.solves);
  double worst_mu = 0.0, worst_T = 0.0;
  for (size_t i = 0; i < c.n; i += 5) {
    const cylstab_curve_point *pt = &c.pts[i];
    assert_true(pt->residual <= co.newton_tol);
    assert_int_equal(cyl_set_q(&C, pt->q), 0);
    cylstab_orbit oi = pt->orbit;
    assert_int_equal(cylstab_periodic_solve(s, &oi, &d), CYLSTAB_OK);
    double best = HUGE_VAL;
    for (size_t k = 0; k < 6; k++) {
      double complex mu = oi.mult_re[k] + I * oi.mult_im[k];
      if (oi.mult_im[k] > 0.0)
        best = fmin(best, cabs(mu - cexp(I * pt->angle)));
    }
    worst_mu = fmax(worst_mu, best);
    worst_T = fmax(worst_T, fabs(oi.period - pt->orbit.period));
  }
  fprintf(stderr,
          "cylinder NS curve, shooter check: |mu - e^{i angle}| %.3g, period "
          "%.3g\n",
          worst_mu, worst_T);
  assert_true(worst_mu < 1e-7);
  assert_true(worst_T < 1e-8);
  assert_true(C.q == 88.0 || cyl_set_q(&C, 88.0) == 0);
  cylstab_curve_free(&c);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}

/* ---- a Hopf curve of the trivial equilibrium in (nu, mu) ------------------
 * The highest Hopf point of the default parameters (where the default
 * branch shrinks onto the equilibrium, nu ~ 2.876), followed in (nu, mu)
 * over mu in [1.5, 2.5]. Each point checked by hopf.h at its own (nu, mu):
 * cylstab_hopf_analyse finds a pair with |Re lambda| < 1e-9 (Newton's
 * 1e-10 on the equilibrium and the bordered system) at Im lambda = omega
 * to 1e-8, and its l1 (hopf.h's finite differences once; the curve's are
 * extrapolated) to 1e-4 relative. */
static void cylinder_hopf_curve_should_be_confirmed_by_hopf_analyse(void **s_) {
  (void)s_;
  static cyl C;
  cyl_init(&C, "mu", 2.0);
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  cylstab_hopf_point hp[16];
  size_t nf = 0;
  cylstab_diag d;
  assert_int_equal(cylstab_stability_hopf_model(&C.model, 0.5, 3.5,
                                                C.par.hopf_step, &ho, hp, 16,
                                                &nf, &d),
                   CYLSTAB_OK);
  assert_true(nf >= 1 && nf <= 16);
  cylstab_hopf_point h = hp[nf - 1];
  fprintf(stderr, "cylinder Hopf start: nu = %.10f, omega %.10f, l1 %.6g\n",
          h.p, h.omega, h.l1);
  cylstab_ode ode;
  cylstab_model_ode(&C.model, h.p, &ode);
  ode.user = &C;
  cylstab_curve_problem pb;
  memset(&pb, 0, sizeof pb);
  pb.ode = ode;
  pb.set_q = cyl_set_q;
  pb.q = 2.0;
  cylstab_curve_opts co;
  cylstab_curve_opts_default(0.5, 3.5, 1.5, 2.5, &co);
  cylstab_curve c;
  double t0 = cpu_seconds();
  int st = cylstab_curve_hopf(&pb, &h, &co, &c, &d);
  double cpu = cpu_seconds() - t0;
  if (st != CYLSTAB_OK)
    fprintf(stderr, "Hopf curve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  for (int k = 0; k < 2; k++)
    fprintf(stderr, "cylinder Hopf curve: direction %d ended %s: %s\n",
            k ? 1 : -1, cylstab_curve_end_name(c.end[k]), c.end_reason[k]);
  double e_re = 0.0, e_w = 0.0, e_l1 = 0.0;
  for (size_t i = 0; i < c.n; i++) {
    const cylstab_curve_point *pt = &c.pts[i];
    if (pt->label != CYLSTAB_CL_REGULAR)
      fprintf(stderr, "  %s at nu = %.10f, mu = %.10f (omega %.6f, l1 %.6g)\n",
              cylstab_curve_label_name(pt->label), pt->p, pt->q, pt->omega,
              pt->l1);
    assert_int_equal(cyl_set_q(&C, pt->q), 0);
    cylstab_ode oi;
    cylstab_model_ode(&C.model, pt->p, &oi);
    cylstab_hopf_point a;
    assert_int_equal(
        cylstab_hopf_analyse(&oi, pt->orbit.x, pt->omega, &ho, &a, &d),
        CYLSTAB_OK);
    e_re = fmax(e_re, fabs(a.re_lambda));
    e_w = fmax(e_w, fabs(a.omega - pt->omega));
    e_l1 = fmax(e_l1, fabs(a.l1 - pt->l1) / fabs(pt->l1));
  }
  fprintf(stderr,
          "cylinder Hopf curve: %zu points in %.3f s CPU, nu %.4f .. %.4f; "
          "hopf_analyse: |Re lambda| %.3g, omega %.3g, l1 rel %.3g\n",
          c.n, cpu, c.pts[0].p, c.pts[c.n - 1].p, e_re, e_w, e_l1);
  assert_true(c.n >= 5);
  assert_true(e_re < 1e-9);
  assert_true(e_w < 1e-8);
  assert_true(e_l1 < 1e-4);
  cylstab_curve_free(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(cylinder_ns_curve_should_be_confirmed_by_the_shooter),
      cmocka_unit_test(cylinder_hopf_curve_should_be_confirmed_by_hopf_analyse),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
