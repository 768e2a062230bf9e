/* The slow case of test_model_curve.c, run by `make test-slow` (CI runs
 * it): the NS curve of the default branch in (nu, delta) followed down to
 * delta = 10 (~5 s of CPU). Below delta ~ 25 the monodromy's integration
 * noise (CVODE at rtol 1e-12) keeps the torus condition's residual at
 * 1e-10..1e-8 while the Newton corrections fall below newton_tol: the
 * points there are accepted on the correction (curve.h, newton_tol), and
 * checked here against the same point corrected with flows at rtol 1e-14,
 * where the condition's noise is ~1e-11. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/continuation.h"
#include "cylstab/core/curve.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"
#include "cylstab/cylinder/parmodel.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static cylstab_parmodel PM;

/* The problem of the curve in (nu, delta) at delta = q through the model
 * of PM. */
static cylstab_curve_problem problem(double nu, double q) {
  cylstab_curve_problem pb;
  memset(&pb, 0, sizeof pb);
  cylstab_model_ode(&PM.model, nu, &pb.ode);
  pb.ode.user = &PM;
  pb.set_q = cylstab_parmodel_set_q;
  pb.q = q;
  return pb;
}

/* From the NS point of the default branch at nu ~ 2.548 (delta = 88)
 * down to the box's edge delta = 10 (direction -1): the curve ends there
 * ("range"), its last point at delta = 10; every point converged (its
 * residual within newton_tol, or its last correction), and the point of
 * the largest residual is the NS point at its delta to 1e-10 in nu and
 * 1e-9 in the period when corrected with flows 100 times more accurate. */
static void ns_curve_in_delta_should_reach_delta_10(void **state) {
  (void)state;
  cylstab_params par;
  cylstab_params_default(&par);
  cylstab_model model;
  cylstab_diag d;
  assert_int_equal(cylstab_model_init(&par, &model, &d), CYLSTAB_OK);
  cylstab_ode ode;
  cylstab_model_ode(&model, 1.0, &ode);
  cylstab_periodic_opts po;
  cylstab_periodic_opts_from_params(&par, &po);
  cylstab_shooter *s = NULL;
  assert_int_equal(cylstab_shooter_create(&ode, &po, &s, &d), CYLSTAB_OK);
  cylstab_orbit o;
  memset(&o, 0, sizeof o);
  const double y0[6] = {0, 0, 0, 0, 0.01, 0};
  assert_int_equal(cylstab_periodic_guess_sim(s, 1.0, y0, &o, &d), CYLSTAB_OK);
  assert_int_equal(cylstab_periodic_solve(s, &o, &d), CYLSTAB_OK);
  cylstab_cont_opts cop;
  cylstab_cont_opts_from_params(&par, 0.5, 3.5, &cop);
  cop.direction = 0;
  cylstab_branch br;
  assert_int_equal(cylstab_continue(s, &o, &cop, &br, &d), CYLSTAB_OK);
  const cylstab_cont_point *ns = NULL;
  for (size_t i = 0; i < br.n; i++)
    if (br.pts[i].type == CYLSTAB_PT_NS &&
        (ns == NULL ||
         fabs(br.pts[i].orbit.p - 2.548) < fabs(ns->orbit.p - 2.548)))
      ns = &br.pts[i];
  assert_non_null(ns);
  assert_true(fabs(ns->orbit.p - 2.548) < 1e-3);
  assert_int_equal(cylstab_parmodel_init(&par, "delta", ns->orbit.p, &PM, &d),
                   CYLSTAB_OK);
  cylstab_curve_problem pb = problem(ns->orbit.p, PM.q);
  cylstab_curve_opts co;
  cylstab_curve_opts_from_params(&par, 0.5, 3.5, 10.0, 300.0, PM.q, &co);
  co.direction = -1;
  cylstab_curve c;
  int st = cylstab_curve_cycle(&pb, CYLSTAB_CURVE_NS, ns, &co, &c, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "NS curve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  fprintf(stderr,
          "NS curve in delta: %zu points, %ld Newton iterations, %zu "
          "failed steps; ended %s: %s\n",
          c.n, c.newton_iters, c.failed_steps, cylstab_curve_end_name(c.end[0]),
          c.end_reason[0]);
  assert_int_equal(c.end[0], CYLSTAB_CURVE_END_RANGE);
  assert_int_equal(c.pts[0].label, CYLSTAB_CL_EP);
  assert_true(fabs(c.pts[0].q - 10.0) < 1e-6);
  size_t worst = c.i_start;
  for (size_t i = 0; i < c.n; i++) {
    const cylstab_curve_point *pt = &c.pts[i];
    assert_true(pt->residual <= co.newton_tol ||
                pt->correction <= co.newton_tol);
    if (pt->residual > c.pts[worst].residual)
      worst = i;
  }
  const cylstab_curve_point *pw = &c.pts[worst];
  fprintf(stderr,
          "largest residual %.3g at delta = %.10g (nu = %.12f, correction "
          "%.3g)\n",
          pw->residual, pw->q, pw->p, pw->correction);
  /* the same point as the start of a curve at fixed delta, flows at rtol
   * 1e-14 */
  cylstab_cont_point cp;
  memset(&cp, 0, sizeof cp);
  cp.type = CYLSTAB_PT_NS;
  cp.orbit = pw->orbit;
  cp.angle = pw->angle;
  cylstab_curve_problem pb2 = problem(pw->p, pw->q);
  cylstab_curve_opts co2 = co;
  co2.shoot.integ.rtol = 1e-14;
  co2.shoot.integ.atol = 1e-15;
  cylstab_curve_run *r = NULL;
  assert_int_equal(
      cylstab_curve_cycle_set(&pb2, CYLSTAB_CURVE_NS, &cp, &co2, &r, &d),
      CYLSTAB_OK);
  const cylstab_curve_point *ref = cylstab_curve_last(r);
  fprintf(stderr,
          "corrected at rtol 1e-14: nu moved %.3g, period %.3g, residual "
          "%.3g\n",
          ref->p - pw->p, ref->orbit.period - pw->orbit.period, ref->residual);
  assert_true(fabs(ref->p - pw->p) < 1e-10);
  assert_true(fabs(ref->orbit.period - pw->orbit.period) < 1e-9);
  assert_true(ref->residual <= co.newton_tol);
  cylstab_curve_run_free(r);
  cylstab_curve_free(&c);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ns_curve_in_delta_should_reach_delta_10),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
