/* Branches of periodic orbits of the cylinder through the generic
 * continuation: the model's van der Pol limit against the published
 * period and amplitude, and the default branch (trivial multiplier, the
 * special points, agreement of its Hopf ends with the Hopf scan). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/continuation.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"
#include "cylstab/cylinder/stability.h"
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

static cylstab_params defaults(void) {
  cylstab_params p;
  cylstab_params_default(&p);
  return p;
}

static cylstab_shooter *make_shooter(const cylstab_ode *ode,
                                     const cylstab_params *par) {
  cylstab_periodic_opts op;
  cylstab_periodic_opts_from_params(par, &op);
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  int st = cylstab_shooter_create(ode, &op, &s, &d);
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

static void run_branch(cylstab_shooter *s, const cylstab_orbit *start,
                       const cylstab_params *par, double a, double b, int dir,
                       cylstab_branch *br) {
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(par, a, b, &co);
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
                                        const cylstab_params *par, double p0,
                                        const double *y0, double a, double b,
                                        int dir, cylstab_branch *br) {
  cylstab_shooter *s = make_shooter(ode, par);
  cylstab_orbit o;
  start_from_sim(s, p0, y0, &o);
  run_branch(s, &o, par, a, b, dir, br);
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

/* ---- the model's van der Pol limit (docs/model.md section 6) ----
 * aero = linear, R = 0, mys = czs = 0; L_over_l = 0.5, mu = 2 and
 * R1 = |my_b| make eps = mu (L/l) sqrt(R1/|my_b|) = 1, so the published
 * eps = 1 values apply: period T_vdp/w with w = nu sqrt(R1 |my_b|),
 * amplitude of beta A_vdp/sqrt(delta). eps does not depend on nu, so this
 * holds along the whole branch. With R = 0 pitch and roll are undamped
 * pendulums (multipliers e^{+-iT} on the unit circle); over nu in
 * [0.5, 3.5] T = 2.61/nu stays below 2 pi, so they never resonate with
 * the orbit. Tolerance 1e-8 relative: residual <= 1e-10, CVODE at 1e-12. */
static void model_vdp_branch_should_have_period_tvdp_over_w(void **state) {
  (void)state;
  cylstab_params par = defaults();
  cylstab_diag d;
  assert_int_equal(cylstab_params_set(&par, "aero", "linear", &d), 0);
  par.R = 0.0;
  par.mys = 0.0;
  par.czs = 0.0;
  par.L_over_l = 0.5;
  par.mu = 2.0;
  par.R1 = fabs(par.my_b);
  cylstab_model model;
  assert_int_equal(cylstab_model_init(&par, &model, &d), CYLSTAB_OK);
  assert_true(fabs(model.derived.eps_vdp - 1.0) < 1e-15);
  cylstab_ode ode;
  cylstab_model_ode(&model, 1.0, &ode);
  const double y0[6] = {0, 0, 0, 0, 0.01, 0};
  cylstab_branch br;
  cylstab_shooter *s = branch_from_sim(&ode, &par, 1.0, y0, 0.5, 3.5, 0, &br);
  const double T = 6.6632868593231301, A = 2.0086198608748431;
  double wfac = sqrt(par.R1 * fabs(par.my_b));
  double worst_T = 0.0, worst_A = 0.0, worst_g = 0.0;
  for (size_t i = 0; i < br.n; i++) {
    const cylstab_orbit *oi = &br.pts[i].orbit;
    double Tx = T / (wfac * oi->p);
    worst_T = fmax(worst_T, fabs(oi->period - Tx) / Tx);
    double Ax = A / sqrt(par.delta);
    worst_A = fmax(worst_A, fabs(oi->xmax[CYLSTAB_BETA] - Ax) / Ax);
    worst_g = fmax(worst_g, fabs(oi->xmax[CYLSTAB_GAMMA]));
  }
  fprintf(stderr,
          "model vdp branch: %zu points nu %.3f..%.3f, worst period rel "
          "err %.3g, worst beta amplitude rel err %.3g, max |gamma| %.3g\n",
          br.n, br.pts[0].orbit.p, br.pts[br.n - 1].orbit.p, worst_T, worst_A,
          worst_g);
  assert_true(fabs(br.pts[0].orbit.p - 0.5) < 1e-12);
  assert_true(fabs(br.pts[br.n - 1].orbit.p - 3.5) < 1e-12);
  assert_int_equal(br.end_status[0], CYLSTAB_OK);
  assert_int_equal(br.end_status[1], CYLSTAB_OK);
  assert_true(worst_T < 1e-8);
  assert_true(worst_A < 1e-8);
  assert_true(worst_g < 1e-9); /* roll stays zero (docs/model.md section 6) */
  assert_residuals(&br, par.newton_tol);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}

/* ---- the default cylinder branch ----
 * The whole branch over nu in [0.5, 3.5] (73 orbits, each shot with its
 * variational equations; about 4 s): a slow case, run by make test-slow
 * (CI runs it). */
static void default_branch_should_have_trivial_multiplier_one(void **st_) {
  (void)st_;
  support_slow();
  cylstab_params par = defaults();
  cylstab_model model;
  cylstab_diag d;
  assert_int_equal(cylstab_model_init(&par, &model, &d), CYLSTAB_OK);
  cylstab_ode ode;
  cylstab_model_ode(&model, 0.5, &ode);
  const double y0[6] = {0, 0, 0, 0, 0.01, 0};
  cylstab_branch br;
  cylstab_shooter *s = branch_from_sim(&ode, &par, 0.5, y0, 0.5, 3.5, 0, &br);
  double worst = 0.0;
  for (size_t i = 0; i < br.n; i++)
    worst = fmax(worst, br.pts[i].orbit.trivial_error);
  fprintf(stderr,
          "default branch: %zu points, nu %.4f .. %.4f, worst "
          "|mu_triv - 1| = %.3g\n",
          br.n, br.pts[0].orbit.p, br.pts[br.n - 1].orbit.p, worst);
  assert_true(br.n > 10);
  assert_true(worst < 1e-6);
  /* the branch ends where it shrinks onto the equilibrium: at a Hopf point
   * the stability work finds independently (eigenvalues of the
   * equilibrium, Brent to 1e-10). 1e-5 in nu and in the relative period:
   * the end is located on dp/ds next to a degenerate shooting problem
   * (amplitude -> 0), which limits it to ~1e-6. */
  const cylstab_cont_point *h = find_type(&br, CYLSTAB_PT_H);
  assert_non_null(h);
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  cylstab_hopf_point hp[8];
  size_t nf = 0;
  assert_int_equal(cylstab_stability_hopf_model(&model, 0.5, 3.5, par.hopf_step,
                                                &ho, hp, 8, &nf, &d),
                   CYLSTAB_OK);
  double best = HUGE_VAL, Th = 0.0;
  for (size_t i = 0; i < nf && i < 8; i++)
    if (fabs(hp[i].p - h->orbit.p) < best) {
      best = fabs(hp[i].p - h->orbit.p);
      Th = 2.0 * PI / hp[i].omega;
    }
  fprintf(stderr,
          "default branch H at nu = %.10f, period %.10f; nearest "
          "Hopf point of the equilibrium %.3g away in nu, period "
          "rel diff %.3g\n",
          h->orbit.p, h->orbit.period, best, fabs(h->orbit.period - Th) / Th);
  assert_true(h->located);
  assert_true(best < 1e-5);
  assert_true(fabs(h->orbit.period - Th) / Th < 1e-5);
  assert_residuals(&br, par.newton_tol);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}
int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(model_vdp_branch_should_have_period_tvdp_over_w),
      cmocka_unit_test(default_branch_should_have_trivial_multiplier_one),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
