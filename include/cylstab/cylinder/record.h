/* cylstab/cylinder/record.h — gyroscope records of the paper's set-up: a
 * GY-521 (MPU-6050) inside the cylinder read by an Arduino, a text file of
 * lines "time ax ay az wx wy wz" (Delta t = 0.017 s, 1700 lines a file).
 *
 * Axes. The body axes are the paper's: x along the cylinder (aft to fore),
 * y up the suspension, z transverse. The sensor is mounted some way: axis
 * k of the sensor measures sign_k times body axis index_k (the same map for
 * the accelerometer and the gyroscope), e.g. "x,-z,y": the sensor's X is
 * body x, its Y is -z, its Z is y. Identity by default.
 *
 * Units. Time in ms (the Arduino's millis()) or s; gyroscope in counts
 * (gyro_scale counts per deg/s, 131 for the MPU-6050's +-250 deg/s
 * range), deg/s or rad/s; accelerometer in counts (accel_scale counts per
 * g, 16384 for +-2 g). A count at the 16-bit limits (-32768 or 32767) is a
 * clipped sample: the rate there is only known to be at least the full
 * scale (32767 / 131 deg/s = 4.37 1/s, the paper's 4.4 1/s).
 *
 * Processing (cylstab_record_analyse), each step an assumption stated in
 * the analysis:
 *  1. bias: the mean rate of a still segment [still_t0, still_t1] if given,
 *     else the record's mean (a settled oscillation has a mean rate of
 *     about zero; the body rates of eq. (2) have a small mean of their own,
 *     which this removes too);
 *  2. drift: the rates are integrated (trapezoid) to angles and the trend
 *     of each angle removed: its moving average over one period of the
 *     dominant line, taken twice (a triangular window of two periods, which
 *     passes the line, its harmonics and the sidebands of a beating, and
 *     takes out the bias left, its drift and the slow random walk of
 *     integrated noise); the first and last two periods, where the average
 *     is not defined, are not analysed;
 *  3. angles: the kinematics of eq. (2) inverted with the pitch at its
 *     equilibrium theta_eq (theta' ~ 0): psi' = wy + gamma_t sin(theta),
 *     gamma_t cos(theta) = wx cos(psi) - wz sin(psi) (with
 *     opts.rotation_rates: + wz sin(psi)), by fixed-point
 *     iteration from gamma_t = wx (each integral's trend removed), the
 *     bias of wz from the still segment or the mean of wz + gamma_t
 *     sin(psi) cos(theta) (the body rate wz has a mean of its own);
 *  4. sideslip from eq. (8), psi = beta + gamma'/nu: beta = psi -
 *     gamma_t / (w0 nu) at the record's speed nu (with
 *     opts.exact_flow_angle: psi - atan(gamma_t / (w0 nu)), eq. (6));
 *  5. classification: the window statistics of the classifier
 *     (classify.h, the same thresholds) over the whole record, in tau =
 *     t w0; a record too short for the verdict is undetermined, with the
 *     reason and the length it would need: fewer than min_maxima roll
 *     maxima; a modulated envelope with fewer than two modulation periods;
 *     a roll shorter than the two windows of settle_window the classifier
 *     compares (cylstab_classify_min_span) to tell constant roll from a
 *     beating;
 *  6. rates: amplitude and frequency of the dominant line of wx and wy
 *     (rates.h, the estimator `regime` applies to the model). */
#ifndef CYLSTAB_CYLINDER_RECORD_H
#define CYLSTAB_CYLINDER_RECORD_H

#include "cylstab/core/classify.h"
#include "cylstab/core/errors.h"
#include "cylstab/core/spectrum.h"
#include "cylstab/cylinder/rates.h"

#include <stdint.h>
#include <stdio.h>

enum {
  CYLSTAB_REC_T = 0,
  CYLSTAB_REC_AX,
  CYLSTAB_REC_AY,
  CYLSTAB_REC_AZ,
  CYLSTAB_REC_WX,
  CYLSTAB_REC_WY,
  CYLSTAB_REC_WZ,
  CYLSTAB_REC_SKIP, /* a field not used */
  CYLSTAB_REC_NCHAN = 7
};

enum { CYLSTAB_GYRO_COUNTS = 0, CYLSTAB_GYRO_DEG_S, CYLSTAB_GYRO_RAD_S };

#define CYLSTAB_REC_MAX_COLUMNS 32
#define CYLSTAB_REC_COUNT_MIN (-32768)
#define CYLSTAB_REC_COUNT_MAX 32767
/* Plausible scales of a record's counts: the MPU-6050's documented
 * sensitivities, gyroscope 131, 65.5, 32.8 and 16.4 counts per deg/s
 * (full scale 250 to 2000 deg/s), accelerometer 16384 to 2048 counts per
 * g (2 to 16 g), widened by a factor 10 either way for sensors of its
 * kind. A scale outside reads every sample as a rate or acceleration no
 * such sensor measures (1e-300 gave rates of 4e302 1/s). */
#define CYLSTAB_REC_GYRO_SCALE_MIN 1.64
#define CYLSTAB_REC_GYRO_SCALE_MAX 1310.0
#define CYLSTAB_REC_ACCEL_SCALE_MIN 204.8
#define CYLSTAB_REC_ACCEL_SCALE_MAX 163840.0

typedef struct cylstab_record_format {
  int columns[CYLSTAB_REC_MAX_COLUMNS]; /* channel of each field */
  size_t n_columns;
  double time_scale;  /* seconds per unit of the time column */
  int gyro_units;     /* CYLSTAB_GYRO_* */
  double gyro_scale;  /* counts per deg/s */
  double accel_scale; /* counts per g */
  int axis_index[3], axis_sign[3];
  size_t max_lines; /* the longest record read, samples (and, apart,
                     * blank or comment lines); the tool sets it to
                     * series_max_rows */
  int header_names; /* 1: a header line's names give the columns (the
                     * default); 0: columns as set (--columns), a header
                     * line skipped */
} cylstab_record_format;

/* t,ax,ay,az,wx,wy,wz (or the header's names); ms; counts at 131 per
 * deg/s and 16384 per g; identity axes; at most 10 million lines. */
void cylstab_record_format_default(cylstab_record_format *out);

/* "t,ax,ay,az,wx,wy,wz" (names t, ax, ay, az, wx, wy, wz, or - for a
 * field not used; t and wx, wy, wz required, each once). Sets
 * header_names to 0: these columns override a header's names. */
int cylstab_record_parse_columns(const char *spec, cylstab_record_format *f,
                                 cylstab_diag *diag);
/* "x,-z,y": for each sensor axis the signed body axis it measures, a
 * permutation. */
int cylstab_record_parse_axes(const char *spec, cylstab_record_format *f,
                              cylstab_diag *diag);

/* The channel a header's column name denotes, case-insensitive: t (time,
 * t_ms, time_ms, millis, ms, t_s, time_s, timestamp), ax (acc_x, accel_x,
 * a_x, accx, acx, the Arduino sketches' AcX), likewise ay, az, and wx
 * (gx, gyro_x, gyrox, gyr_x, w_x, the sketches' GyX), likewise wy, wz;
 * the MPU-6050's temperature (tmp, temp) and "-" are CYLSTAB_REC_SKIP.
 * -1 for any other name. */
int cylstab_record_channel_of(const char *name);

/* A record in body axes: t in s, w in 1/s and acc in g, 3 per sample
 * (acc all NaN when the file has no accelerometer columns). */
typedef struct cylstab_record {
  size_t n;
  double *t, *w, *acc;
  size_t clipped[3]; /* gyroscope samples at the count limits, per body
                        axis (counts only) */
  double full_scale; /* 1/s of the count limit (counts only), else NaN */
  size_t first_line; /* line of the first sample */
  int has_acc;
  int columns[CYLSTAB_REC_MAX_COLUMNS]; /* the channel of each field read */
  size_t n_columns;
  int columns_from_header; /* 1: the header's names gave them */
} cylstab_record;

/* Read a record: whitespace- or comma-separated fields; blank lines and
 * lines starting with '#' skipped. A first line that is not numbers is a
 * header: with fmt->header_names its names give the columns
 * (cylstab_record_channel_of); a name that is no channel, a channel named
 * twice, or a header without t, wx, wy and wz is refused naming them
 * (--columns overrides); without header_names it is skipped. Every error
 * names the file and the line: a line with fewer
 * fields than the columns, a field that is not a finite number, a time
 * that does not increase, fewer than 16 samples, a gyroscope that is
 * zero (or constant) throughout. CYLSTAB_ERR_INPUT; free with
 * cylstab_record_free. */
int cylstab_record_read(FILE *in, const char *name,
                        const cylstab_record_format *fmt, cylstab_record *out,
                        cylstab_diag *diag);
void cylstab_record_free(cylstab_record *r);

typedef struct cylstab_record_opts {
  double still_t0, still_t1; /* s; NaN: bias from the whole record */
  /* The paper's rules (docs/model.md section 7), as `regime` and `fit`
   * read them: a constant roll or beating whose roll frequency lies off
   * the pendulum band [pendulum_lo, pendulum_hi] w0 is the roll the yaw
   * oscillation forces, counted as yaw-only (0.8, 1.25). */
  double pendulum_lo, pendulum_hi;
  /* What the sensor and the pendulum can do, checked so that a time
   * column read in the wrong unit is refused: the mean read-out interval
   * within [dt_min_s, pi/w0] (1/8000 s: the MPU-6050's fastest
   * gyroscope output; pi/w0: half the pendulum period, beyond which the
   * swing aliases), the dominant lines of wx and wy at most freq_max_w0
   * max(1, nu) w0 (10: the yaw's aerodynamic stiffness grows like nu^2,
   * its frequency like nu; the model's lines lie below 0.75 max(1, nu)
   * w0, 0.97 w0 at nu = 2.28, 4.46 w0 at nu = 6). */
  double dt_min_s, freq_max_w0;
  double nu;       /* the record's speed (eq. 8), > 0 */
  double theta_eq; /* the pitch of the equilibrium at nu, rad */
  double w0;       /* sqrt(g/l), 1/s */
  /* The kinematics inverted in steps 3-4, those of the model the record
   * is compared with (0 for both: system (10) as docs/model.md writes
   * it): rotation_rates 1 = the angular velocity of the rotation order,
   * wz = theta' cos psi + gamma' sin psi cos theta (rates = rotation, and
   * the large model; docs/large-angle-model.md section 3), so that
   * gamma_t cos(theta) = wx cos(psi) + wz sin(psi); exact_flow_angle 1 =
   * the flow angle of eq. (6), beta = psi - atan(gamma_t / (w0 nu)) (the
   * large model), instead of eq. (8). */
  int rotation_rates, exact_flow_angle;
  cylstab_classify_opts classify;
  cylstab_spectrum_opts spectrum;
} cylstab_record_opts;

/* No still segment; nu, w0 are the caller's (zero here), the classifier's
 * and the spectrum's options their defaults. */
void cylstab_record_opts_default(cylstab_record_opts *out);

#define CYLSTAB_REGIME_UNDETERMINED (-1)

typedef struct cylstab_record_analysis {
  double duration_s, dt_s;
  double analysed_s;   /* the part classified (the drift removal's ends cut) */
  double bias[3];      /* 1/s, body axes, removed */
  double mean[3];      /* 1/s, the plain mean of each channel over the
                        * samples the bias is taken from */
  int bias_model[3];   /* 1: bias[k] is the model-based estimate (wz
                        * without a still segment: the mean of wz + gamma_t
                        * sin(psi) cos(theta)), 0: the plain mean */
  double noise[3];     /* 1/s, each channel's sample noise: the rms of its
                        * second differences / sqrt(6) */
  double wz_residual;  /* rms of wz - bias - the kinematic term (-+ gamma_t
                        * sin(psi) cos(theta)) over the term's standard
                        * deviation: ~0 when
                        * wz follows the kinematics (0.05-0.09 with 1% of
                        * full-scale noise at nu = 2.28-2.6), 1 for a dead
                        * channel (NaN: no term) */
  double roll_freq_w0; /* the roll's frequency / w0 (NaN: no roll line) */
  int pendulum_band;   /* 1 inside [pendulum_lo, pendulum_hi], else 0 */
  int forced;          /* 1: a roll regime off the band, counted as
                        * yaw-only (window_regime keeps what it was) */
  cylstab_rate_lines lines;
  int regime;        /* a cylstab_regime, or CYLSTAB_REGIME_UNDETERMINED */
  int window_regime; /* what the window statistics alone say */
  char reason[512];  /* why undetermined */
  double needed_s;   /* record length a verdict would need (NaN: none) */
  cylstab_window_stats stats; /* of the angles (rad; times in tau) */
  double mod_period_s;        /* NaN where none */
  size_t clipped[3];
  double full_scale;
} cylstab_record_analysis;

int cylstab_record_analyse(const cylstab_record *r,
                           const cylstab_record_opts *opts,
                           cylstab_record_analysis *out, cylstab_diag *diag);

/* "undetermined" for CYLSTAB_REGIME_UNDETERMINED, else the regime's name */
const char *cylstab_record_regime_name(int regime);

/* ---- calibration from a zero-flow swing (the paper's Section 1) ----
 * The cylinder swings in the plane of the suspension and its axis and the
 * swing decays slowly. For a swing theta = Theta sin(w t) of the sensor at
 * l below the suspension, the channel along the suspension reads the
 * specific force g cos(theta) + l theta_t^2, whose mean and 2w harmonic
 * are g (J0(Theta) + k Theta^2 / 2) and g (2 J2(Theta) + k Theta^2 / 2),
 * k = l w^2 / g: their ratio gives Theta without the accelerometer's
 * scale. The gyroscope channel of the swing axis (the one with the
 * largest line) reads the harmonic rate Theta w cos(w t). Over windows of
 * calib_periods swing periods each (least squares at the frequency of the
 * gyroscope's line) the ratio of the measured rate amplitude to Theta w
 * is the correction of the assumed scale; the median over the windows is
 * returned. */
typedef struct cylstab_calibration {
  double counts_per_rad_s, counts_per_deg_s; /* the coefficient */
  double swing_amp, swing_amp_last; /* Theta of the first and last window */
  double period_s;                  /* of the swing */
  int axis;                         /* body axis of the swing's rate */
  size_t windows;
  double spread; /* (max - min)/median of the window estimates */
} cylstab_calibration;

/* r must hold the accelerometer; assumed_counts_per_deg_s the scale the
 * record was read with (rates in counts). l in m, g in m/s^2. */
int cylstab_record_calibrate(const cylstab_record *r, double l, double g,
                             double assumed_counts_per_deg_s,
                             double calib_periods, cylstab_calibration *out,
                             cylstab_diag *diag);

/* ---- synthetic records (simulate --format gy521) ---- */
typedef struct cylstab_gy521_opts {
  double dt_s;        /* 0.017 */
  double gyro_scale;  /* counts per deg/s, 131 */
  double accel_scale; /* counts per g, 16384 */
  double bias[3];     /* 1/s, added to the sensor's channels */
  double noise;       /* gyroscope noise sigma, 1/s */
  double accel_noise; /* accelerometer noise sigma, g */
  int quantize;       /* 1: integer counts clipped to 16 bits */
  int axis_index[3], axis_sign[3];
  uint64_t seed; /* of the Gaussian noise (xorshift64*, Box-Muller) */
  int time_ms;   /* 1: time in ms (integers), 0: in s */
} cylstab_gy521_opts;

void cylstab_gy521_opts_default(cylstab_gy521_opts *out);

/* Write the header line "t ax ay az wx wy wz" and one line per sample of
 * the motion: time (from 0), the accelerometer (the specific force at the
 * sensor of a rigid pendulum of length l: along y g (cos theta cos gamma
 * + theta'^2 + gamma'^2), along x g (theta'' + sin theta), along z g
 * (gamma'' + sin gamma), tau derivatives), the gyroscope (the body rates),
 * both in the sensor's axes, plus bias and noise, in counts. state: 6 per
 * sample, w: 3 per sample (1/s), acc_extra NULL. Counts past the limits
 * are clipped (the number of gyroscope counts clipped into *clipped, may
 * be NULL; the accelerometer's +-2 g clip silently). */
int cylstab_gy521_write(FILE *f, const cylstab_model *model, double nu,
                        const cylstab_trajectory *tr,
                        const cylstab_gy521_opts *opts, size_t *clipped,
                        cylstab_diag *diag);

/* A zero-flow swing: theta'' = -sin theta - 2 zeta theta' from theta(0) =
 * theta0 at rest, n samples every dt_s, into a trajectory (state and
 * rates: wz = theta_t). */
int cylstab_swing_sample(const cylstab_model *model, double theta0, double zeta,
                         size_t n, double dt_s, cylstab_trajectory *out,
                         cylstab_diag *diag);

#endif
