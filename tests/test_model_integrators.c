/* The integrators on the cylinder model: the fast fixed-step ones of the
 * map (RK4, Adams-Bashforth-Moulton) against the reference CVODE at
 * nu = 2.28, and CVODE on the model in its van der Pol limit (docs/model.md
 * section 6), with the stabilizer (averaging), at the default parameters,
 * and with the discontinuous printed table. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/abm.h"
#include "cylstab/core/integrate.h"
#include "cylstab/core/rk4.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static cylstab_integrate_opts tight(double rtol, double atol) {
  cylstab_integrate_opts o;
  memset(&o, 0, sizeof o);
  o.rtol = rtol;
  o.atol = atol;
  o.max_steps = 1000000;
  o.method = CYLSTAB_METHOD_ADAMS;
  o.bound = 0.0;
  return o;
}

/* An integrator from (0, y0) whose creation must succeed. */
static cylstab_integrator *start(const cylstab_ode *ode,
                                 const cylstab_integrate_opts *o,
                                 const double *y0) {
  cylstab_integrator *it = NULL;
  cylstab_diag diag;
  assert_int_equal(cylstab_integrator_create(ode, o, 0.0, y0, &it, &diag), 0);
  return it;
}

/* ---- the fixed-step integrators of the map ---------------------------- */

#define MAP_ABM_ORDER 5

static void abm_run(const cylstab_ode *ode, double h, double t1, double *y) {
  cylstab_abm *it = NULL;
  assert_int_equal(cylstab_abm_create(ode, h, MAP_ABM_ORDER, 10.0, &it, NULL),
                   CYLSTAB_OK);
  assert_int_equal(
      cylstab_abm_integrate(it, 0.0, lround(t1 / h), y, NULL, NULL),
      CYLSTAB_OK);
  cylstab_abm_free(it);
}

/* System (10) at nu = 2.28 from the default start over tau in [0, 300]
 * (the roll grows from 0 to 0.9 rad and settles; beta crosses the C^1
 * junction of the aerodynamic table at 0.27): ABM of order 5 (the order
 * that reproduces the map's verdicts, map_order = 5) at the map's step
 * against CVODE at rtol 1e-11. Required: 1e-3 at the map
 * step (the accuracy asked of the map's amplitudes; measured 6.6e-4, RK4
 * at the same step 7e-4), and a convergence ratio between h and h/2 of at
 * least 2^5 = 32 (a method of order 6 gives 64 asymptotically; measured
 * 158, the h = 0.1 error being dominated by the phase drift of the
 * orbit). */
static void abm_should_agree_with_cvode_on_the_model(void **state) {
  (void)state;
  double h, err[2];
  support_fixed_step_vs_cvode(2.28, 300.0, abm_run, &h, err);
  print_message("abm (order %d) vs CVODE at nu = 2.28, tau = 300: %.3g (h = "
                "%g), %.3g (h/2)\n",
                MAP_ABM_ORDER, err[0], h, err[1]);
  assert_true(err[0] < 1e-3);
  assert_true(err[0] / err[1] > 32.0);
}

/* System (10) at nu = 2.28 from the default start over tau in [0, 300]
 * (the roll grows from 0 to 0.9 rad and settles): RK4 at the map's step
 * against CVODE at rtol 1e-11. The RK4 global error grows with the
 * amplitude and the phase drift of the orbit; measured 7e-4 at h = 0.1 and
 * 14x less at h = 0.05. Required: 1e-3 at the map step (the accuracy asked
 * of the map's amplitudes) and the order-4 ratio between h and h/2 within
 * [12, 20]. */
static void rk4_run(const cylstab_ode *ode, double h, double t1, double *y) {
  cylstab_rk4 *rk = NULL;
  assert_int_equal(cylstab_rk4_create(ode, h, 10.0, &rk, NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_rk4_integrate(rk, 0.0, t1, y, NULL, NULL),
                   CYLSTAB_OK);
  cylstab_rk4_free(rk);
}

static void rk4_should_agree_with_cvode_on_the_model(void **state) {
  (void)state;
  double h, err[2];
  support_fixed_step_vs_cvode(2.28, 300.0, rk4_run, &h, err);
  print_message("rk4 vs CVODE at nu = 2.28, tau = 300: %.3g (h = %g), %.3g "
                "(h/2)\n",
                err[0], h, err[1]);
  assert_true(err[0] < 1e-3);
  assert_true(err[0] / err[1] > 12.0 && err[0] / err[1] < 20.0);
}

/* ---- CVODE on the cylinder ------------------------------------------- */

/* Events of one component along a trajectory, refined on CVODE's dense
 * output of the step that contains them (bisection to 1e-13 in time; the
 * interpolant is as accurate as the step): the times of upward zero
 * crossings of y[ix] and the values of y[ix] at the zeros of y[iv] from
 * + to - (maxima, as y[iv] = y[ix]'). */
typedef struct events {
  double up[4096];
  size_t n_up;
  double max[4096];
  size_t n_max;
  double min[4096];
  size_t n_min;
} events;

static double refine(cylstab_integrator *it, size_t n, int comp, double ta,
                     double fa, double tb, double *y) {
  for (int k = 0; k < 200 && tb - ta > 1e-13 * fmax(1.0, fabs(tb)); k++) {
    double tm = 0.5 * (ta + tb);
    assert_int_equal(cylstab_integrator_interpolate(it, tm, y, NULL), 0);
    if ((y[comp] > 0.0) == (fa > 0.0)) {
      ta = tm;
      fa = y[comp];
    } else {
      tb = tm;
    }
  }
  double t = 0.5 * (ta + tb);
  assert_int_equal(cylstab_integrator_interpolate(it, t, y, NULL), 0);
  (void)n;
  return t;
}

/* Integrate from t0 to t1 step by step, recording events after t_rec. */
static void record(cylstab_integrator *it, size_t n, int ix, int iv, double t1,
                   double t_rec, events *ev) {
  memset(ev, 0, sizeof *ev);
  double y[8], yp[8], t, tp = cylstab_integrator_time(it), yr[8];
  assert_int_equal(cylstab_integrator_interpolate(it, tp, yp, NULL), 0);
  while (tp < t1) {
    cylstab_diag diag;
    int st = cylstab_integrator_step(it, t1, &t, y, &diag);
    if (st != CYLSTAB_OK)
      fail_msg("step at t = %g: %s", tp, diag.message);
    if (t > t_rec) {
      if (yp[ix] < 0.0 && y[ix] >= 0.0 && ev->n_up < 4096)
        ev->up[ev->n_up++] = refine(it, n, ix, tp, yp[ix], t, yr);
      if (yp[iv] > 0.0 && y[iv] <= 0.0 && ev->n_max < 4096) {
        refine(it, n, iv, tp, yp[iv], t, yr);
        ev->max[ev->n_max++] = yr[ix];
      }
      if (yp[iv] < 0.0 && y[iv] >= 0.0 && ev->n_min < 4096) {
        refine(it, n, iv, tp, yp[iv], t, yr);
        ev->min[ev->n_min++] = yr[ix];
      }
    }
    tp = t;
    memcpy(yp, y, n * sizeof *y);
  }
}

/* docs/model.md section 6: aero = linear, R = 0, mys = czs = 0 and no roll: the
 * sideslip obeys van der Pol with eps = mu (L/l) sqrt(R1/|my_b|); choosing
 * R1 = |my_b| / (mu L/l)^2 makes eps = 1. Amplitude
 * 2.0086198608748431/sqrt(delta), period 6.6632868593231301/w,
 * w = nu sqrt(R1 |my_b|), each to 1e-6. */
#define VDP_A 2.0086198608748431
#define VDP_T 6.6632868593231301

static void vdp_model(double delta, cylstab_model *m) {
  cylstab_params p;
  cylstab_params_default(&p);
  p.aero = CYLSTAB_AERO_LINEAR;
  p.R = 0.0;
  p.mys = 0.0;
  p.czs = 0.0;
  p.delta = delta;
  double lol = p.L / p.l;
  p.R1 = fabs(p.my_b) / (p.mu * lol * p.mu * lol);
  assert_int_equal(cylstab_model_init(&p, m, NULL), 0);
  assert_true(fabs(m->derived.eps_vdp - 1.0) < 1e-14);
}

static void vdp_limit_should_give_the_classical_cycle(void **state) {
  (void)state;
  const double deltas[3] = {22.0, 88.0, 200.0};
  const double nu = 1.3;
  for (int i = 0; i < 3; i++) {
    cylstab_model m;
    vdp_model(deltas[i], &m);
    cylstab_ode ode;
    cylstab_model_ode(&m, nu, &ode);
    double w = nu * sqrt(m.R1 * 2.553); /* |my_b|, docs/model.md default */
    double period = VDP_T / w, amp = VDP_A / sqrt(deltas[i]);
    /* start on x = 2, x' = 0, 0.4% off the cycle. The cycle's nontrivial
     * Floquet multiplier at eps = 1 is exp(-integral of eps (x^2 - 1))
     * ~ 1e-3 per period, so after 8 periods the transient is below
     * 1e-20; the test still checks that the last cycles agree. */
    double y0[CYLSTAB_NSTATE] = {0, 0, 0, 0, 2.0 / sqrt(deltas[i]), 0};
    cylstab_integrate_opts o = tight(1e-11, 1e-14);
    cylstab_integrator *it = start(&ode, &o, y0);
    static events ev;
    record(it, CYLSTAB_NSTATE, CYLSTAB_BETA, CYLSTAB_DBETA, 12.0 * period,
           8.0 * period, &ev);
    assert_true(ev.n_up >= 3 && ev.n_max >= 3);
    double a = ev.max[ev.n_max - 1], a_prev = ev.max[ev.n_max - 2];
    double T = ev.up[ev.n_up - 1] - ev.up[ev.n_up - 2];
    double T_prev = ev.up[ev.n_up - 2] - ev.up[ev.n_up - 3];
    /* settled: successive cycles agree far below the tolerance tested */
    assert_true(fabs(a - a_prev) < 1e-9 * a);
    assert_true(fabs(T - T_prev) < 1e-9 * T);
    double ea = a / amp - 1.0, et = T / period - 1.0;
    print_message("vdP delta %g: amplitude rel. error %.2e, period %.2e\n",
                  deltas[i], ea, et);
    assert_true(fabs(ea) < 1e-6);
    assert_true(fabs(et) < 1e-6);
    /* roll and pitch stay exactly zero */
    double y[CYLSTAB_NSTATE];
    assert_int_equal(cylstab_integrator_interpolate(
                         it, cylstab_integrator_time(it), y, NULL),
                     0);
    assert_true(y[0] == 0.0 && y[2] == 0.0 && y[3] == 0.0);
    cylstab_integrator_free(it);
  }
}

/* Integrate ode from y0 until the maxima of y[ix] settle: successive
 * maxima agree to settle_rel (transient detected, not assumed). Returns the
 * last maximum; *cycles gets the number of maxima seen. */
static double settled_max(const cylstab_ode *ode, const double *y0,
                          double period, double settle_rel, int max_cycles,
                          int ix, int iv, int *cycles) {
  cylstab_integrate_opts o = tight(1e-11, 1e-14);
  cylstab_integrator *it = start(ode, &o, y0);
  static events ev;
  double prev = NAN, a = NAN;
  int n = 0;
  for (int chunk = 0; chunk < max_cycles / 4; chunk++) {
    double t1 = cylstab_integrator_time(it) + 4.0 * period;
    record(it, ode->n, ix, iv, t1, 0.0, &ev);
    for (size_t k = 0; k < ev.n_max; k++) {
      prev = a;
      a = ev.max[k];
      n++;
    }
    if (n >= 3 && fabs(a - prev) < settle_rel * fabs(a))
      break;
  }
  cylstab_integrator_free(it);
  *cycles = n;
  assert_true(fabs(a - prev) < settle_rel * fabs(a));
  return a;
}

/* docs/model.md section 6: stabilizer on (mys = 1), piecewise table, R = 0:
 * roll stays zero and averaging gives the yaw amplitude 2/sqrt(delta_eff),
 * delta_eff = delta mu (L/l) / (mu (L/l) - mys k) = delta mu / (mu - mys/2)
 * (k = L/(2l)) = 4 delta / 3 with the defaults, within 2% for delta >= 50,
 * the error shrinking as delta grows (the cubic stiffness of my and the
 * finite eps correct it at second order). With R = 0 the equation in
 * s = nu tau does not contain nu at all, so the amplitude is the same at
 * every speed: to the accuracy of the measurement, rtol 1e-11 and
 * maxima refined on the interpolant, i.e. ~1e-10; asserted to 1e-8. */
static void stabilizer_should_give_the_averaged_amplitude(void **state) {
  (void)state;
  const double deltas[4] = {50.0, 88.0, 150.0, 300.0};
  const double nus[2] = {0.8, 2.0};
  double prev_err = INFINITY;
  for (int i = 0; i < 4; i++) {
    cylstab_params p;
    cylstab_params_default(&p);
    p.R = 0.0;
    p.delta = deltas[i];
    cylstab_model m;
    assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
    double delta_eff = deltas[i] * p.mu / (p.mu - p.mys / 2.0);
    assert_true(fabs(m.derived.delta_eff / delta_eff - 1.0) < 1e-14);
    double want = 2.0 / sqrt(delta_eff), amp[2];
    for (int j = 0; j < 2; j++) {
      cylstab_ode ode;
      cylstab_model_ode(&m, nus[j], &ode);
      /* yaw period ~ 2 pi / (nu sqrt(R1 |my_b|)); the settling check
       * compares successive maxima, the averaged decay rate of amplitude
       * deviations is eps_eff/2 = R1 (mu L/l - mys k)/(2 sqrt(R1|my_b|))
       * ~ 0.1 per radian of s, i.e. a factor ~0.5 per cycle: ~35 cycles
       * for 1e-10 */
      double period = 2.0 * 3.14159265358979 / (nus[j] * sqrt(m.R1 * 2.553));
      double y0[CYLSTAB_NSTATE] = {0, 0, 0, 0, want, 0};
      int cycles;
      amp[j] = settled_max(&ode, y0, period, 1e-10, 400, CYLSTAB_BETA,
                           CYLSTAB_DBETA, &cycles);
      print_message("stabilizer delta %g nu %g: amplitude %.10f, "
                    "2/sqrt(delta_eff) %.10f, rel. error %.3e (%d cycles)\n",
                    deltas[i], nus[j], amp[j], want, amp[j] / want - 1.0,
                    cycles);
    }
    double err = fabs(amp[0] / want - 1.0);
    assert_true(err < 0.02);
    assert_true(err < prev_err);
    prev_err = err;
    assert_true(fabs(amp[1] / amp[0] - 1.0) < 1e-8);
  }
}

/* docs/model.md section 7 / the paper: at nu = 0.8 the default model is in
 * the yaw-only regime, roll amplitude (half the peak-to-peak of gamma after
 * the transient) below 0.05 rad. The transient is detected: windows of 200
 * tau are compared until their roll amplitudes agree to 1e-3 (the
 * classification's settle_tol); the roll damping R nu cxa / 2 ~ 0.006 per
 * tau lets it settle within ~1000 tau. */
static void default_model_should_be_yaw_only_at_low_speed(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  cylstab_ode ode;
  cylstab_model_ode(&m, 0.8, &ode);
  cylstab_integrate_opts o;
  cylstab_integrate_opts_from_params(&p, &o);
  double y0[CYLSTAB_NSTATE] = {0, 0, 0, 0, 0.01, 0};
  cylstab_integrator *it = start(&ode, &o, y0);
  static events ev;
  double amp = NAN, prev = NAN;
  int settled = 0;
  for (int w = 0; w < 25 && !settled; w++) {
    record(it, CYLSTAB_NSTATE, CYLSTAB_GAMMA, CYLSTAB_DGAMMA, 200.0 * (w + 1),
           0.0, &ev);
    assert_true(ev.n_max > 10 && ev.n_min > 10);
    double hi = -INFINITY, lo = INFINITY;
    for (size_t k = 0; k < ev.n_max; k++)
      hi = fmax(hi, ev.max[k]);
    for (size_t k = 0; k < ev.n_min; k++)
      lo = fmin(lo, ev.min[k]);
    prev = amp;
    amp = 0.5 * (hi - lo);
    settled = w > 0 && fabs(amp - prev) < 1e-3 * amp;
  }
  cylstab_integrator_free(it);
  print_message("default nu 0.8: roll amplitude %.6f rad (settled %d)\n", amp,
                settled);
  assert_true(settled);
  assert_true(amp < 0.05);
}

/* aero = printed at nu = 2.28 (constant-amplitude roll, paper Fig. 3): the
 * motion crosses the jumps of the table hundreds of times; the integrator
 * locates each crossing and restarts there. No solver failure to tau =
 * 2000, and the final state agrees between rtol 1e-8 and 1e-10 (atol =
 * rtol / 100, so that the absolute part does not dominate for angles ~0.1)
 * to 1e-4. Measured: ~1e-5 (a phase drift growing linearly in time on a
 * stable periodic motion; rtol 1e-11 and 1e-12 agree with 1e-10 to 1e-7).
 */
static void printed_table_should_integrate_across_the_jumps(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.aero = CYLSTAB_AERO_PRINTED;
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
  cylstab_ode ode;
  cylstab_model_ode(&m, 2.28, &ode);
  assert_int_equal(ode.n_switch, 4);
  const double rtol[2] = {1e-8, 1e-10};
  double yend[2][CYLSTAB_NSTATE];
  long restarts[2];
  for (int k = 0; k < 2; k++) {
    cylstab_integrate_opts o;
    cylstab_integrate_opts_from_params(&p, &o);
    o.rtol = rtol[k];
    o.atol = rtol[k] / 100.0;
    o.max_steps = 10000000;
    double y0[CYLSTAB_NSTATE] = {0, 0, 0, 0, 0.01, 0};
    cylstab_integrator *it = start(&ode, &o, y0);
    cylstab_diag diag;
    /* output every 0.1 as `cylstab simulate` does, so that dense output
     * across restarts is exercised too */
    for (int i = 1; i <= 20000; i++) {
      int st = cylstab_integrator_advance(it, 0.1 * i, yend[k], &diag);
      if (st != CYLSTAB_OK)
        fail_msg("rtol %g: tau %g: %s", rtol[k], 0.1 * i, diag.message);
    }
    cylstab_integrate_stats stats;
    cylstab_integrator_stats(it, &stats);
    restarts[k] = stats.restarts;
    print_message("printed nu 2.28 rtol %g: %ld steps, %ld restarts\n", rtol[k],
                  stats.steps, stats.restarts);
    cylstab_integrator_free(it);
  }
  double diff = support_max_diff(yend[0], yend[1], CYLSTAB_NSTATE);
  print_message("printed nu 2.28: final states differ by %.3g\n", diff);
  assert_true(diff < 1e-4);
  /* it did cross the jumps, and the crossings were restarts: after the
   * transient |beta| peaks at 0.319, past 0.27 (not 0.34) on either side in
   * about 2 of 3 yaw half-cycles, ~940 crossings in all (the issue's
   * "thousands" is an overstatement). Both tolerances see the same ones. */
  assert_true(restarts[0] > 500);
  assert_true(labs(restarts[0] - restarts[1]) <= 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(abm_should_agree_with_cvode_on_the_model),
      cmocka_unit_test(rk4_should_agree_with_cvode_on_the_model),
      cmocka_unit_test(vdp_limit_should_give_the_classical_cycle),
      cmocka_unit_test(stabilizer_should_give_the_averaged_amplitude),
      cmocka_unit_test(default_model_should_be_yaw_only_at_low_speed),
      cmocka_unit_test(printed_table_should_integrate_across_the_jumps),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
