/* The dominant spectral line on signals whose answer is known: a sinusoid
 * off the bin grid, beside a harmonic, an offset and seeded noise. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/spectrum.h"

#include <math.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

static uint64_t rng = 0x2545F4914F6CDD1DULL;
static double gauss(void) {
  double u[2];
  for (int k = 0; k < 2; k++) {
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    u[k] = ((double)((rng * 2685821657736338717ULL) >> 11) + 0.5) /
           9007199254740992.0;
  }
  return sqrt(-2.0 * log(u[0])) * cos(2.0 * PI * u[1]);
}

/* 1700 samples at dt = 0.017 s (a GY-521 record of the paper: 28.9 s, a
 * bin of 0.0346 Hz). A line of 2.7 at 14.0 .. 14.8 bins (0.484 .. 0.512
 * Hz, on and off the bin grid), a third harmonic of 0.3, an offset of 0.05 and
 * Gaussian noise of 0.044 (1% of 4.4). The estimator's own error (Hann
 * window, padded 16x, parabola) is < 1e-4 bin and < 1e-3 in amplitude;
 * the noise adds ~sigma/(A sqrt(n)) ~ 4e-4 relative to each: the test asks
 * 1e-3 of the frequency and 3e-3 of the amplitude. */
static void sine_should_give_its_frequency_and_amplitude(void **state) {
  (void)state;
  const size_t n = 1700;
  const double dt = 0.017;
  double *x = malloc(n * sizeof *x);
  assert_non_null(x);
  cylstab_spectrum_opts o;
  cylstab_spectrum_opts_default(&o);
  for (int k = 0; k < 5; k++) {
    double f = (14.0 + 0.2 * k) / ((double)n * dt);
    for (size_t i = 0; i < n; i++) {
      double t = (double)i * dt;
      x[i] = 0.05 + 2.7 * sin(2.0 * PI * f * t + 0.3) +
             0.3 * sin(6.0 * PI * f * t) + 0.044 * gauss();
    }
    cylstab_spectrum_peak p;
    assert_int_equal(cylstab_spectrum_peak_find(x, n, dt, &o, &p, NULL),
                     CYLSTAB_OK);
    print_message("f %.6f: found %.6f (%.2e), amp %.6f (%.2e)\n", f, p.freq,
                  p.freq / f - 1.0, p.amp, p.amp / 2.7 - 1.0);
    assert_true(fabs(p.freq / f - 1.0) < 1e-3);
    assert_true(fabs(p.amp / 2.7 - 1.0) < 3e-3);
    assert_true(fabs(p.resolution - 1.0 / ((double)n * dt)) < 1e-12);
  }
  /* the band excludes the fundamental: the harmonic is found */
  o.f_min = 1.0;
  cylstab_spectrum_peak p;
  assert_int_equal(cylstab_spectrum_peak_find(x, n, dt, &o, &p, NULL),
                   CYLSTAB_OK);
  double f3 = 3.0 * (14.8) / ((double)n * dt);
  assert_true(fabs(p.freq / f3 - 1.0) < 2e-3);
  assert_true(fabs(p.amp / 0.3 - 1.0) < 3e-2);
  free(x);
}

static void bad_input_should_be_refused(void **state) {
  (void)state;
  double x[16] = {0};
  cylstab_spectrum_opts o;
  cylstab_spectrum_opts_default(&o);
  cylstab_spectrum_peak p;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_spectrum_peak_find(x, 4, 0.1, &o, &p, &d),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_spectrum_peak_find(x, 16, 0.0, &o, &p, &d),
                   CYLSTAB_ERR_INPUT);
  x[3] = NAN;
  assert_int_equal(cylstab_spectrum_peak_find(x, 16, 0.1, &o, &p, &d),
                   CYLSTAB_ERR_INPUT);
  x[3] = 0.0;
  assert_int_equal(cylstab_spectrum_peak_find(x, 16, 0.1, &o, &p, &d),
                   CYLSTAB_OK);
  assert_true(p.amp == 0.0 && isnan(p.freq));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(sine_should_give_its_frequency_and_amplitude),
      cmocka_unit_test(bad_input_should_be_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
