/* cylstab/core/spectrum.h — the dominant line of a sampled signal: its
 * frequency and amplitude from a windowed, zero-padded FFT (FFTW).
 *
 * Method: the mean is removed, a Hann window applied, the signal
 * zero-padded to pad times its length (rounded up to a power of two) and
 * transformed (FFTW r2c). The largest magnitude in [f_min, f_max] is
 * refined by the parabola through it and its two neighbours (on the
 * padded grid, where the Hann main lobe is many bins wide and the parabola
 * fits it closely). The amplitude of a sinusoid A sin(2 pi f t) is
 * returned as A: the magnitude times 2 / sum(window). Peak-picking on a
 * padded periodogram is the textbook estimator of a single tone (e.g.
 * Quinn & Hannan, "The Estimation and Tracking of Frequency", 2001, ch. 2);
 * the Hann window keeps the leakage of other lines (a harmonic, the
 * negative-frequency image) out of the peak.
 *
 * FFTW's planner is not thread-safe: do not call this from two threads at
 * once (plans are made with FFTW_ESTIMATE, no wisdom is kept). */
#ifndef CYLSTAB_CORE_SPECTRUM_H
#define CYLSTAB_CORE_SPECTRUM_H

#include "cylstab/core/errors.h"

#include <stddef.h>

typedef struct cylstab_spectrum_opts {
  size_t pad;   /* zero-padding factor, >= 1 */
  double f_min; /* search band, in cycles per unit of dt; f_min > 0 keeps
                   the residual of the mean out */
  double f_max; /* <= 0: up to the Nyquist frequency */
} cylstab_spectrum_opts;

/* pad 16 (the parabola's frequency error is then below 1e-4 of a bin of
 * the unpadded record), f_min 0 (every bin but DC), f_max 0 (Nyquist). */
void cylstab_spectrum_opts_default(cylstab_spectrum_opts *out);

typedef struct cylstab_spectrum_peak {
  double freq;       /* cycles per unit of dt */
  double amp;        /* amplitude of the sinusoid */
  double rms;        /* rms of the signal about its mean */
  double resolution; /* 1 / (n dt): the unpadded bin width */
} cylstab_spectrum_peak;

/* The dominant line of x[0..n-1] sampled every dt. CYLSTAB_ERR_INPUT for
 * n < 8, dt <= 0, a non-finite sample or an empty band; CYLSTAB_ERR_NOMEM.
 * A constant signal gives amp 0 and freq NaN. */
int cylstab_spectrum_peak_find(const double *x, size_t n, double dt,
                               const cylstab_spectrum_opts *opts,
                               cylstab_spectrum_peak *out, cylstab_diag *diag);

#endif
