/* Regime classifier on synthetic signals whose answers are known by
 * construction: pure sines, amplitude-modulated sines of known depth,
 * periodic motion with unequal maxima, growing signals, noise (seeded). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/classify.h"

#include <math.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

/* Signals sampled at dt = 0.05 over [0, T]; roll and sideslip given as
 * functions of time. */
typedef double (*signal_fn)(double t, const double *a);

typedef struct buf {
  size_t n;
  double *t, *g, *b;
} buf;

static uint64_t rng_state;

/* xorshift64* and Box-Muller: a seeded Gaussian, same on every machine. */
static double uniform(void) {
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return ((double)((rng_state * 2685821657736338717ULL) >> 11) + 0.5) /
         9007199254740992.0;
}

static double gauss(void) {
  return sqrt(-2.0 * log(uniform())) * cos(2.0 * PI * uniform());
}

static buf make(signal_fn fg, const double *ag, signal_fn fb, const double *ab,
                double T, double noise) {
  buf s;
  double dt = 0.05;
  s.n = (size_t)(T / dt) + 1;
  s.t = malloc(s.n * sizeof *s.t);
  s.g = malloc(s.n * sizeof *s.g);
  s.b = malloc(s.n * sizeof *s.b);
  assert_non_null(s.t);
  assert_non_null(s.g);
  assert_non_null(s.b);
  rng_state = 0x9E3779B97F4A7C15ULL;
  for (size_t i = 0; i < s.n; i++) {
    s.t[i] = (double)i * dt;
    s.g[i] = fg(s.t[i], ag) + noise * gauss();
    s.b[i] = fb(s.t[i], ab) + noise * gauss();
  }
  return s;
}

static void drop(buf *s) {
  free(s->t);
  free(s->g);
  free(s->b);
}

static cylstab_classification classify(const buf *s,
                                       const cylstab_classify_opts *o) {
  cylstab_series ser = {s->n, s->t, s->g, s->b, NULL, NULL, NULL};
  cylstab_classification c;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_classify_series(&ser, o, &c, &d), CYLSTAB_OK);
  return c;
}

static cylstab_classify_opts defaults(void) {
  cylstab_classify_opts o;
  cylstab_classify_opts_default(&o);
  return o;
}

/* Noise-free signals over [0, T] classified with the default options. */
static cylstab_classification classify_clean(signal_fn fg, const double *ag,
                                             signal_fn fb, const double *ab,
                                             double T) {
  buf s = make(fg, ag, fb, ab, T, 0.0);
  cylstab_classify_opts o = defaults();
  cylstab_classification c = classify(&s, &o);
  drop(&s);
  return c;
}

/* a[0] sin(a[1] t + a[2]) */
static double sine(double t, const double *a) {
  return a[0] * sin(a[1] * t + a[2]);
}

/* a[0] (1 + a[3] cos(a[4] t)) sin(a[1] t) : envelope depth a[3] exactly */
static double am(double t, const double *a) {
  return a[0] * (1.0 + a[3] * cos(a[4] * t)) * sin(a[1] * t + a[2]);
}

/* a[0] exp(t / a[3]) sin(a[1] t) */
static double growing(double t, const double *a) {
  return a[0] * exp(t / a[3]) * sin(a[1] * t);
}

static const double yaw[3] = {0.2, 1.0, 0.5};

/* A pure sine of amplitude 0.3 rad: periodic, roll above roll_amp_min.
 * Sampled at w dt = 0.05 the refined peaks are exact to ~(w dt)^4 A/24 ~
 * 1e-7 of A, hence 1e-6 on amplitude and depth; frequency from 300 maxima
 * over ~1900 time units, exact to the peak-time error 1e-6 / 1900. */
static void pure_sine_should_be_constant_roll(void **state) {
  (void)state;
  const double g[3] = {0.3, 1.0, 0.0};
  cylstab_classification c = classify_clean(sine, g, sine, yaw, 2000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_CONSTANT_ROLL);
  assert_true(fabs(c.stats.roll_amp - 0.3) < 1e-6);
  assert_true(fabs(c.stats.yaw_amp - 0.2) < 1e-6);
  assert_true(c.stats.mod_depth < 1e-6);
  assert_true(fabs(c.stats.roll_freq - 1.0 / (2.0 * PI)) < 1e-6);
  assert_int_equal(c.stats.env_period, 1);
  assert_int_equal(c.valid, 0);
}

/* Roll 0.01 rad, below roll_amp_min = 0.05: yaw-only. */
static void small_sine_should_be_yaw_only(void **state) {
  (void)state;
  const double g[3] = {0.01, 1.0, 0.0};
  cylstab_classification c = classify_clean(sine, g, sine, yaw, 1000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_YAW_ONLY);
  assert_true(fabs(c.stats.roll_amp - 0.01) < 1e-7);
}

/* Envelope A (1 + m cos(W t)) with W incommensurate with the carrier: a
 * torus, depth (max - min)/(max + min) = m exactly. Required: depth to 1%
 * of m, for a deep (m = 0.2) and a shallow (m = 0.02, near the birth of a
 * torus) modulation. */
static void am_sine_should_be_beating_with_its_depth(void **state) {
  (void)state;
  const double ms[2] = {0.2, 0.02};
  for (int k = 0; k < 2; k++) {
    const double g[5] = {0.8, 1.0, 0.0, ms[k], 2.0 * PI / (93.0 + PI / 7)};
    cylstab_classification c = classify_clean(am, g, sine, yaw, 4000.0);
    assert_int_equal(c.regime, CYLSTAB_REGIME_BEATING);
    assert_true(fabs(c.stats.mod_depth - ms[k]) < 0.01 * ms[k]);
    /* the modulation period is that of the envelope, 93.45 */
    assert_true(fabs(c.stats.mod_period - (93.0 + PI / 7)) <
                0.02 * (93.0 + PI / 7));
  }
}

/* Judged again at other thresholds, an envelope of exact depth m (the
 * signal above, m = 0.03, measured to 1 %) is beating below m and constant
 * roll above it: at 0.01, 0.02 and 0.0295 beating, at 0.0305, 0.05 and 0.1
 * constant roll (each 1 % or more from m, outside the depth's error); the
 * threshold of the run itself (0.01) gives its own verdict back. A
 * verdict that no threshold decides (a pure sine, depth ~0 but an exact
 * repeat of its maxima; yaw-only) is returned as it is. */
static void rejudge_should_compare_the_measured_depth(void **state) {
  (void)state;
  const double g[5] = {0.8, 1.0, 0.0, 0.03, 2.0 * PI / (93.0 + PI / 7)};
  cylstab_classification c = classify_clean(am, g, sine, yaw, 4000.0);
  cylstab_classify_opts o = defaults();
  assert_int_equal(c.regime, CYLSTAB_REGIME_BEATING);
  assert_true(fabs(c.stats.mod_depth - 0.03) < 0.01 * 0.03);
  assert_int_equal(cylstab_classify_rejudge(&c, &o, o.mod_depth_min), c.regime);
  const double below[3] = {0.01, 0.02, 0.0295}, above[3] = {0.0305, 0.05, 0.1};
  for (int k = 0; k < 3; k++) {
    assert_int_equal(cylstab_classify_rejudge(&c, &o, below[k]),
                     CYLSTAB_REGIME_BEATING);
    assert_int_equal(cylstab_classify_rejudge(&c, &o, above[k]),
                     CYLSTAB_REGIME_CONSTANT_ROLL);
  }
  const double p[3] = {0.3, 1.0, 0.0};
  cylstab_classification cs = classify_clean(sine, p, sine, yaw, 2000.0);
  assert_int_equal(cs.regime, CYLSTAB_REGIME_CONSTANT_ROLL);
  assert_int_equal(cylstab_classify_rejudge(&cs, &o, 1e-9),
                   CYLSTAB_REGIME_CONSTANT_ROLL);
  const double q[3] = {0.01, 1.0, 0.0};
  cylstab_classification cy = classify_clean(sine, q, sine, yaw, 1000.0);
  assert_int_equal(cy.regime, CYLSTAB_REGIME_YAW_ONLY);
  assert_int_equal(cylstab_classify_rejudge(&cy, &o, 0.5),
                   CYLSTAB_REGIME_YAW_ONLY);
}

/* sin t (1 + 0.1 cos(t/2)): the envelope alternates between two values and
 * repeats after two maxima. Depth 0.1 but periodic: not beating. */
static void unequal_maxima_should_not_be_beating(void **state) {
  (void)state;
  const double g[5] = {0.5, 1.0, 0.0, 0.1, 0.5};
  cylstab_classification c = classify_clean(am, g, sine, yaw, 2000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_CONSTANT_ROLL);
  assert_int_equal(c.stats.env_period, 2);
  assert_true(c.stats.mod_depth > 0.05);
}

/* 0.1 e^{t/100} sin t passes 10 rad within a period after t = 100 ln 100 =
 * 460.5 (where the envelope reaches it): diverged. The same growth
 * kept below the bound (T = 400: 5.5 rad) is a transient: successive
 * windows never agree, so unsettled, never a class. */
static void growing_signal_should_diverge_or_stay_unsettled(void **state) {
  (void)state;
  const double g[4] = {0.1, 1.0, 0.0, 100.0};
  cylstab_classification c = classify_clean(growing, g, sine, yaw, 1000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_DIVERGED);
  assert_true(c.settle_time >= 100.0 * log(100.0) &&
              c.settle_time < 100.0 * log(100.0) + 2.0 * PI);
  c = classify_clean(growing, g, sine, yaw, 400.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_UNSETTLED);
}

/* 0.3 (1 + e^{-t/100}) sin t: a transient decaying onto a constant roll of
 * 0.3 rad. Two successive windows of length W differ in amplitude by
 * 0.3 e^{-t0/100} (1 - e^{-W/100}) for the later one starting at t0, which
 * is below settle_tol = 1e-3 of 0.3 only from t0 = 100 ln(632) = 645 on
 * (W = 100; later for the longer windows the classifier may switch to while
 * the envelope is too deep to be judged). So: settled, but not before 645
 * (never from the transient), and the amplitude is the settled one to the
 * agreement tolerance, 0.3e-3. */
static double decaying(double t, const double *a) {
  (void)a;
  return 0.3 * (1.0 + exp(-t / 100.0)) * sin(t);
}

static void decaying_transient_should_settle_after_it(void **state) {
  (void)state;
  cylstab_classification c = classify_clean(decaying, NULL, sine, yaw, 3000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_CONSTANT_ROLL);
  assert_true(c.settle_time >= 100.0 * log(632.0));
  assert_true(c.settle_time < 2000.0);
  assert_true(fabs(c.stats.roll_amp - 0.3) < 0.3e-3);
}

/* A small roll, 0.024 rad (yaw-only, as the map's down sweep finds at nu =
 * 2.77), whose residual modulation grows slowly, depth m(t) = 0.004
 * e^{t/5000} (2 % per 100 tau window), under an envelope dip 0.01 e^{-t/10}
 * over the first tens of tau: the decay of the fast transient a change of
 * speed sets off. The dip lowers the first window's smallest roll maximum,
 * so its depth (0.0050) is above the second window's (0.0041), while every
 * later pair of windows sees the depth grow (checked for the 30 windows of
 * [0, 3000]); the amplitudes agree to 2e-4 throughout. The motion never
 * settles: unsettled, never yaw-only from the comparison with the first
 * window. */
static double growing_modulation(double t, const double *a) {
  (void)a;
  double m = 0.004 * exp(t / 5000.0);
  double env = 1.0 + m * cos(2.0 * PI * t / 33.0) - 0.01 * exp(-t / 10.0);
  return 0.024 * env * sin(t);
}

static void first_window_transient_should_not_settle_growth(void **state) {
  (void)state;
  const double y[3] = {0.2, 0.9, 0.0};
  cylstab_classification c =
      classify_clean(growing_modulation, NULL, sine, y, 3000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_UNSETTLED);
  /* the last window is yaw-only, its depth grown (m(2900) = 0.0071) */
  assert_int_equal(c.stats.regime, CYLSTAB_REGIME_YAW_ONLY);
  assert_true(c.stats.mod_depth > 0.95 * 0.004 * exp(2900.0 / 5000.0));
}

/* 0.03 sin t + 0.0007 t/100: a small roll (yaw-only) whose midline drifts
 * by 0.0007 rad per 100 tau window. Its half peak-to-peak stays 0.0303
 * (to 1e-4 relative) and its envelope depth stays 0.010-0.011 in every
 * window, but the roll maxima move by 2.3 % from one window to the next:
 * the motion has not settled over [0, 1000], so unsettled (the roll
 * envelope used to be ignored for yaw-only, which gave yaw-only at 300). */
static double drifting_roll(double t, const double *a) {
  (void)a;
  return 0.03 * sin(t) + 0.0007 * t / 100.0;
}

static void moving_roll_maxima_should_not_settle_yaw_only(void **state) {
  (void)state;
  const double y[3] = {0.2, 0.9, 0.0};
  cylstab_classification c =
      classify_clean(drifting_roll, NULL, sine, y, 1000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_UNSETTLED);
  assert_int_equal(c.stats.regime, CYLSTAB_REGIME_YAW_ONLY);
  assert_true(fabs(c.stats.roll_amp - 0.0303) < 1e-4);
}

/* Gaussian noise of sigma = 0.002 rad on both signals. Each refined peak is
 * off by ~sigma, extremes of a window by up to ~4 sigma = 0.008 (relative
 * 0.008/0.3 = 2.7%): thresholds that compare peaks must exceed that, so
 * the test sets env_repeat_tol = 0.05 and settle_tol = 0.03 (a user of
 * measured data sets them to the noise level of the sensor). Expected: the
 * pure sine is still constant-roll with amplitude to 4 sigma; the AM sine
 * of depth 0.2 still beating, depth to 0.01 absolute (the noise raises
 * both envelope extremes alike and biases the depth by ~ -4 sigma / 0.8
 * relative ~ 1%). */
static void noisy_signals_should_keep_their_class(void **state) {
  (void)state;
  cylstab_classify_opts o = defaults();
  o.env_repeat_tol = 0.05;
  o.settle_tol = 0.03;
  o.settle_depth_tol = 0.01;
  const double g[3] = {0.3, 1.0, 0.0};
  buf s = make(sine, g, sine, yaw, 2000.0, 0.002);
  cylstab_classification c = classify(&s, &o);
  assert_int_equal(c.regime, CYLSTAB_REGIME_CONSTANT_ROLL);
  assert_true(fabs(c.stats.roll_amp - 0.3) < 0.008);
  drop(&s);
  const double ga[5] = {0.8, 1.0, 0.0, 0.2, 2.0 * PI / (93.0 + PI / 7)};
  s = make(am, ga, sine, yaw, 4000.0, 0.002);
  c = classify(&s, &o);
  assert_int_equal(c.regime, CYLSTAB_REGIME_BEATING);
  assert_true(fabs(c.stats.mod_depth - 0.2) < 0.01);
  drop(&s);
}

/* Envelope 1 + 0.3 (cos(W1 t) + cos(W2 t))/2 with W2/W1 irrational and
 * close: the crossings of the envelope's midline come at very unequal
 * intervals, so the deep modulation is not regular: irregular, not
 * beating. */
static double two_tone(double t, const double *a) {
  return a[0] *
         (1.0 + 0.15 * (cos(a[1] * t) + cos(a[2] * t)) + 0.1 * cos(a[3] * t)) *
         sin(t);
}

static void irregular_modulation_should_be_irregular(void **state) {
  (void)state;
  const double g[4] = {0.8, 2.0 * PI / 61.0, 2.0 * PI / 61.0 * sqrt(2.0),
                       2.0 * PI / 61.0 * PI};
  cylstab_classification c = classify_clean(two_tone, g, sine, yaw, 8000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_IRREGULAR);
}

/* Validity levels: 0.5 rad > valid_angle = 0.35; 2 rad > pi/2. Both still
 * classified (constant-roll). */
static void large_angles_should_be_flagged_not_rejected(void **state) {
  (void)state;
  const double amps[2] = {0.5, 2.0};
  for (int k = 0; k < 2; k++) {
    const double g[3] = {amps[k], 1.0, 0.0};
    cylstab_classification c = classify_clean(sine, g, sine, yaw, 1000.0);
    assert_int_equal(c.regime, CYLSTAB_REGIME_CONSTANT_ROLL);
    assert_int_equal(c.valid, k + 1);
  }
}

static double zero(double t, const double *a) {
  (void)t;
  (void)a;
  return 0.0;
}

/* a[0] exp(-t / a[3]) sin(a[1] t) */
static double decaying_to_zero(double t, const double *a) {
  return a[0] * exp(-t / a[3]) * sin(a[1] * t);
}

/* A roll exactly zero (the van der Pol limit of the model: no roll
 * maxima, no envelope, a NaN depth) beside a sustained yaw sine: yaw-only
 * with the yaw amplitude, never unsettled. */
static void zero_roll_should_be_yaw_only(void **state) {
  (void)state;
  cylstab_classification c = classify_clean(zero, NULL, sine, yaw, 1000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_YAW_ONLY);
  assert_true(c.stats.roll_amp == 0.0);
  assert_true(fabs(c.stats.yaw_amp - 0.2) < 1e-6);
  assert_true(c.settle_time <= 100.0 + 1e-9);
}

/* A motion decaying to the equilibrium (time constant 40: the amplitude
 * falls by e^-2.5 per window of 100, to ~1e-11 by t = 1000) is rest, not
 * yaw-only; a body exactly at rest (constant zero) too. A motion growing
 * from 1e-30 (time constant 40) is not at rest while below rest_amp:
 * its amplitudes grow from window to window. */
static void decay_to_equilibrium_should_be_rest(void **state) {
  (void)state;
  const double g[4] = {0.01, 1.0, 0.0, 40.0}, b[4] = {0.02, 1.3, 0.0, 40.0};
  cylstab_classification c =
      classify_clean(decaying_to_zero, g, decaying_to_zero, b, 2000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_REST);
  assert_true(c.stats.roll_amp < 1e-6 && c.stats.yaw_amp < 1e-6);
  c = classify_clean(zero, NULL, zero, NULL, 1000.0);
  assert_int_equal(c.regime, CYLSTAB_REGIME_REST);
  assert_string_equal(cylstab_regime_name(CYLSTAB_REGIME_REST), "rest");
  const double gg[4] = {1e-30, 1.0, 0.0, 40.0}, gb[4] = {1e-30, 1.3, 0.0, 40.0};
  c = classify_clean(growing, gg, growing, gb, 1000.0);
  assert_int_not_equal(c.regime, CYLSTAB_REGIME_REST);
}

static void bad_series_should_be_rejected(void **state) {
  (void)state;
  double t[4] = {0.0, 1.0, 1.0, 2.0}, x[4] = {0, 0, 0, 0};
  cylstab_series s = {4, t, x, x, NULL, NULL, NULL};
  cylstab_window_stats w;
  cylstab_classification c;
  cylstab_classify_opts o = defaults();
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_classify_window(&s, 0, 4, &o, &w, &d),
                   CYLSTAB_ERR_INPUT);
  s.n = 2;
  assert_int_equal(cylstab_classify_series(&s, &o, &c, &d), CYLSTAB_ERR_INPUT);
  assert_string_equal(cylstab_regime_name(CYLSTAB_REGIME_BEATING), "beating");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(pure_sine_should_be_constant_roll),
      cmocka_unit_test(small_sine_should_be_yaw_only),
      cmocka_unit_test(zero_roll_should_be_yaw_only),
      cmocka_unit_test(decay_to_equilibrium_should_be_rest),
      cmocka_unit_test(am_sine_should_be_beating_with_its_depth),
      cmocka_unit_test(rejudge_should_compare_the_measured_depth),
      cmocka_unit_test(unequal_maxima_should_not_be_beating),
      cmocka_unit_test(growing_signal_should_diverge_or_stay_unsettled),
      cmocka_unit_test(decaying_transient_should_settle_after_it),
      cmocka_unit_test(first_window_transient_should_not_settle_growth),
      cmocka_unit_test(moving_roll_maxima_should_not_settle_yaw_only),
      cmocka_unit_test(noisy_signals_should_keep_their_class),
      cmocka_unit_test(irregular_modulation_should_be_irregular),
      cmocka_unit_test(large_angles_should_be_flagged_not_rejected),
      cmocka_unit_test(bad_series_should_be_rejected),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
