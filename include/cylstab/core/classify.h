/* cylstab/core/classify.h — regime classification of a roll/sideslip time
 * series (docs/model.md section 7), simulated or measured.
 *
 * The series is cut into successive windows of settle_window time units,
 * the first starting at settle_t_min. Each window gives statistics
 * (cylstab_classify_window): roll amplitude A_g = half the peak-to-peak of
 * gamma, yaw amplitude likewise of beta, the envelope = the sequence of
 * roll maxima (one per excursion above the midline, refined between
 * samples), its modulation depth (max - min)/(max + min), the dominant yaw
 * and roll frequencies (maxima per time unit), the largest angle. A window
 * alone gives a provisional regime:
 *
 *   yaw-only        A_g < roll_amp_min;
 *   constant-roll   the envelope repeats exactly after p <= env_period_max
 *                   maxima (to env_repeat_tol * A_g): a periodic motion,
 *                   with one or several (unequal) maxima per period; or it
 *                   does not repeat but its depth is below mod_depth_min;
 *   beating         the envelope does not repeat, its depth is at least
 *                   mod_depth_min and the modulation is itself regular (the
 *                   intervals between its mean crossings vary by less than
 *                   irregular_cv relative): a torus;
 *   irregular       the envelope does not repeat, is deep, and its
 *                   modulation is not regular;
 *   (undecided)     too few roll maxima or modulation periods in the window
 *                   to tell.
 *
 * Settling is detected, not assumed: the motion counts as settled when two
 * successive windows give the same provisional regime and agree in roll and
 * yaw amplitude (relative settle_tol, absolute floor settle_atol), in the
 * envelope extremes for modulated motion (for yaw-only motion too once its
 * roll envelope's depth is above settle_depth_floor), and in depth
 * (absolute settle_depth_tol); for a periodic verdict (yaw-only, constant-roll)
 * the residual modulation depth must moreover not grow from one window to the
 * next once above settle_depth_floor (a start next to an orbit that has
 * just lost stability lingers there, its modulation growing slowly); a
 * pair with the run's first window does not count then, since that window
 * also holds the decay of the fast transient that a change of speed sets
 * off, which can make its depth larger than the next window's while the
 * modulation itself grows. The verdict is the later window's. A series that has
 * not settled by its end (or by settle_t_max) is CYLSTAB_REGIME_UNSETTLED,
 * never classified from a transient; an angle past diverge_bound or a
 * non-finite sample is CYLSTAB_REGIME_DIVERGED (a bounded motion is never
 * diverged, however large).
 *
 * Validity flag (two levels): 0 every angle within valid_angle; 1 some
 * angle past valid_angle (small-angle assumptions of system (10) fail);
 * 2 some angle past valid_angle_max (physically meaningless). The motion is
 * still classified. */
#ifndef CYLSTAB_CORE_CLASSIFY_H
#define CYLSTAB_CORE_CLASSIFY_H

#include "cylstab/core/errors.h"

#include <stddef.h>

typedef enum cylstab_regime {
  CYLSTAB_REGIME_YAW_ONLY = 0,
  CYLSTAB_REGIME_CONSTANT_ROLL = 1,
  CYLSTAB_REGIME_BEATING = 2,
  CYLSTAB_REGIME_IRREGULAR = 3,
  CYLSTAB_REGIME_DIVERGED = 4,
  CYLSTAB_REGIME_UNSETTLED = 5,
  CYLSTAB_REGIME_REST = 6, /* decays to the equilibrium: no oscillation */
  CYLSTAB_REGIME_COUNT = 7
} cylstab_regime;

/* "yaw-only", "constant-roll", "beating", "irregular", "diverged",
 * "unsettled", "rest"; "?" for anything else. */
const char *cylstab_regime_name(cylstab_regime r);

/* 1 for the periodic verdicts (yaw-only, constant-roll): what a stable
 * periodic orbit gives (docs/model.md section 7); 0 otherwise. */
int cylstab_regime_is_periodic(cylstab_regime r);

/* Thresholds (from the [classify] section, diverge_bound from [solver]). */
typedef struct cylstab_classify_opts {
  double roll_amp_min, mod_depth_min;
  double rest_amp; /* rad: every amplitude below it = rest */
  double valid_angle, valid_angle_max;
  double settle_window, settle_tol, settle_atol, settle_depth_tol;
  double settle_depth_floor;
  double settle_window_max; /* longest window the doubling may reach */
  double settle_t_min, settle_t_max;
  double env_repeat_tol; /* relative to A_g */
  long env_period_max;   /* longest exact repeat looked for, in maxima */
  double cross_hyst;     /* midline hysteresis, fraction of the half range */
  double irregular_cv;   /* regularity of the modulation */
  long min_maxima;       /* roll maxima a window needs for a verdict */
  double diverge_bound;  /* rad */
} cylstab_classify_opts;

/* The documented defaults, each with its reason in classify.c (the
 * cylinder's parameter file sets the same values by default). */
void cylstab_classify_opts_default(cylstab_classify_opts *out);

/* The shortest span of a series, in its time units, on which a motion can
 * settle: two windows after settle_t_min (a verdict compares two). */
double cylstab_classify_min_span(const cylstab_classify_opts *opts);

/* A time series. t strictly increasing; gamma and beta required; dgamma
 * and dbeta (their time derivatives) optional: with them the extrema are
 * located on the cubic Hermite interpolant between samples, without them on
 * the parabola through three samples; theta optional (enters the validity
 * flag only). */
typedef struct cylstab_series {
  size_t n;
  const double *t;
  const double *gamma, *beta;
  const double *dgamma, *dbeta; /* may be NULL */
  const double *theta;          /* may be NULL */
} cylstab_series;

/* Statistics of one window; provisional regime in `regime`
 * (CYLSTAB_REGIME_UNSETTLED = undecided). */
typedef struct cylstab_window_stats {
  double t0, t1;
  cylstab_regime regime;
  double roll_amp, yaw_amp;   /* half peak-to-peak, rad */
  double env_max, env_min;    /* roll envelope extremes (refined), rad */
  double mod_depth;           /* (env_max - env_min)/(env_max + env_min) */
  long env_period;            /* exact repeat in maxima, 0 = none */
  double mod_period;          /* modulation period, time units, 0 = none */
  double mod_cv;              /* relative spread of the modulation periods */
  double roll_freq, yaw_freq; /* cycles per time unit, NaN if < 2 maxima */
  double max_angle;           /* largest |gamma|, |beta|, |theta| */
  size_t n_roll_max;
  int finite; /* 0 if a sample was NaN or infinite */
} cylstab_window_stats;

/* Statistics of the samples i0 <= i < i1 of s. Returns CYLSTAB_OK, or
 * CYLSTAB_ERR_INPUT (fewer than 3 samples, t not increasing) /
 * CYLSTAB_ERR_NOMEM. */
int cylstab_classify_window(const cylstab_series *s, size_t i0, size_t i1,
                            const cylstab_classify_opts *opts,
                            cylstab_window_stats *out, cylstab_diag *diag);

/* 1 if two successive windows agree (same provisional regime, which is
 * decided, and the statistics within the settle tolerances), else 0. */
int cylstab_classify_agree(const cylstab_window_stats *a,
                           const cylstab_window_stats *b,
                           const cylstab_classify_opts *opts);

/* The verdict on a series. */
typedef struct cylstab_classification {
  cylstab_regime regime;
  cylstab_window_stats stats; /* of the deciding (or last) window */
  double settle_time;         /* start of the deciding window; NaN if none */
  double max_angle;           /* over the whole analysed series */
  int valid;                  /* 0, 1, 2 (see above) */
} cylstab_classification;

/* The verdict c's deciding window gives with the envelope threshold
 * mod_depth_min = depth_min and the rest of opts: the last steps of the
 * decision (constant roll, beating, irregular, or unsettled for too few
 * modulation periods) re-run on the measured depth. A verdict that does
 * not depend on the threshold (rest, yaw-only, diverged, too few roll
 * maxima, not settled at the time limit) is returned as it is. The same
 * settled motion judged again, without integrating: a run with
 * mod_depth_min = depth_min may settle in another window (its windows'
 * provisional verdicts use the threshold too). */
cylstab_regime cylstab_classify_rejudge(const cylstab_classification *c,
                                        const cylstab_classify_opts *opts,
                                        double depth_min);

/* Validity level of an angle magnitude. */
int cylstab_classify_validity(double max_angle,
                              const cylstab_classify_opts *opts);

/* Settling detection as set / iterate / test, for callers that produce
 * the windows themselves (the map integrates window by window):
 * _settle_init, then for each window _settle_push its statistics; it
 * returns 1 when the motion has settled (verdict in ->result) and 0 to go
 * on with a window of length ->window (doubled when a window was too short
 * to decide, up to window_max). At the time limit, _settle_finish gives
 * the verdict unsettled (or irregular, if the last two windows both showed
 * a deep irregular modulation). */
typedef struct cylstab_settle {
  double window, window_max;
  cylstab_window_stats prev;
  int have_prev, prev_irregular;
  size_t pushed; /* windows pushed so far */
  cylstab_classification result;
} cylstab_settle;

void cylstab_settle_init(cylstab_settle *s, const cylstab_classify_opts *opts,
                         double window_max);
int cylstab_settle_push(cylstab_settle *s, const cylstab_window_stats *w,
                        const cylstab_classify_opts *opts);
void cylstab_settle_finish(cylstab_settle *s,
                           const cylstab_classify_opts *opts);

/* Classify a whole series: windows of settle_window from settle_t_min (in
 * the series' own time) until two successive ones agree. Returns CYLSTAB_OK
 * with the verdict in out (UNSETTLED and DIVERGED are verdicts, not
 * errors), or CYLSTAB_ERR_INPUT / CYLSTAB_ERR_NOMEM. */
int cylstab_classify_series(const cylstab_series *s,
                            const cylstab_classify_opts *opts,
                            cylstab_classification *out, cylstab_diag *diag);

#endif
