/* Options, run and print of the gyroscope-record verbs. */
#include "record_impl.h"
#include <errno.h>
#include <sys/stat.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

const char *const record_assumptions[] = {
    "bias: the mean rate of the still segment, or of the whole record (a "
    "settled oscillation has a mean rate of about zero); without a still "
    "segment wz's is the model's estimate, the mean of wz + gamma' sin(psi) "
    "cos(theta) (the body rate wz has a mean of its own)",
    "drift: the angles' trend removed, their moving average over one period "
    "of the dominant line taken twice (the first and last two periods not "
    "analysed)",
    "angles: eq. (2) inverted with the pitch at its equilibrium (theta' ~ "
    "0): psi' = wy + gamma' sin theta, gamma' cos theta = wx cos psi - wz "
    "sin psi",
    "sideslip: eq. (8) at the record's speed, beta = psi - gamma_t / (w0 "
    "nu), w0 = sqrt(g/l) of the parameters",
    "samples uniform at the mean read-out interval",
    "rates: amplitude and frequency of the dominant spectral line of wx and "
    "wy (Hann window, FFTW)",
    "regime: a constant roll or beating whose roll frequency lies off the "
    "pendulum band pendulum_lo-pendulum_hi w0 is the roll the yaw forces, "
    "counted as yaw-only (as regime's verdict and fit read it)",
    NULL};

int record_parse_scale(const cli_ctx *ctx, const char *name, const char *arg,
                       int accel, double *out) {
  int rc = cli_parse_double(ctx, name, arg, out);
  if (rc != CLI_OK)
    return rc;
  double lo = accel ? CYLSTAB_REC_ACCEL_SCALE_MIN : CYLSTAB_REC_GYRO_SCALE_MIN,
         hi = accel ? CYLSTAB_REC_ACCEL_SCALE_MAX : CYLSTAB_REC_GYRO_SCALE_MAX;
  if (!(*out >= lo && *out <= hi))
    return cli_error(ctx, CLI_USAGE,
                     "%s %s: accepted [%s, %s] counts per %s: the "
                     "MPU-6050's %s, a factor 10 either way",
                     name, arg, cli_n(lo).s, cli_n(hi).s, accel ? "g" : "deg/s",
                     accel ? "16384 to 2048 (full scale 2 to 16 g)"
                           : "131 to 16.4 (full scale 250 to 2000 deg/s)");
  return CLI_OK;
}

int record_parse_opts(cli_ctx *ctx, int argc, char **argv, const char *help,
                      record_args *a, const cli_opt *extra,
                      int allow_calibrate) {
  const char *nu_arg = NULL, *vel_arg = NULL, *tu = NULL, *gu = NULL,
             *gs = NULL, *as = NULL, *still = NULL, *cp = NULL, *in = NULL;
  cli_opt opts[64];
  const cli_opt mine[] = {
      CLI_ARG("in", &in),
      CLI_ARG("record", &in),
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("columns", &a->columns),
      CLI_ARG("time-unit", &tu),
      CLI_ARG("gyro-units", &gu),
      CLI_ARG("gyro-scale", &gs),
      CLI_ARG("accel-scale", &as),
      CLI_ARG("axes", &a->axes),
      CLI_ARG("still", &still),
      CLI_ARG("calibrate", &a->calibrate),
      CLI_ARG("calib-periods", &cp),
  };
  size_t n = 0;
  for (size_t i = 0; i < sizeof mine / sizeof *mine; i++)
    if (allow_calibrate || (strcmp(mine[i].name, "calibrate") != 0 &&
                            strcmp(mine[i].name, "calib-periods") != 0))
      opts[n++] = mine[i];
  for (size_t i = 0; extra != NULL && extra[i].name != NULL && n < 63; i++)
    opts[n++] = extra[i];
  opts[n] = (cli_opt)CLI_OPTS_END;
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  if (in != NULL) {
    if (a->file != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "give the record once (FILE or --in "
                       "FILE)");
    a->file = in;
  }
  /* inputs: no --out (--rates-out) may overwrite them */
  cli_note_input(ctx, "--record", a->file);
  cli_note_input(ctx, "--calibrate", a->calibrate);
  cylstab_record_format_default(&a->fmt);
  cylstab_record_opts_default(&a->ro);
  cylstab_classify_opts_from_params(&ctx->params, &a->ro.classify);
  a->ro.pendulum_lo = ctx->params.pendulum_lo;
  a->ro.pendulum_hi = ctx->params.pendulum_hi;
  a->calib_periods = 4.0;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (a->columns != NULL &&
      cylstab_record_parse_columns(a->columns, &a->fmt, &d) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "%s", d.message);
  if (a->axes != NULL &&
      cylstab_record_parse_axes(a->axes, &a->fmt, &d) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "%s", d.message);
  if (tu != NULL) {
    if (strcmp(tu, "ms") == 0)
      a->fmt.time_scale = 1e-3;
    else if (strcmp(tu, "s") == 0)
      a->fmt.time_scale = 1.0;
    else
      return cli_error(ctx, CLI_USAGE, "--time-unit '%s': accepted: ms, s", tu);
  }
  if (gu != NULL) {
    if (strcmp(gu, "counts") == 0)
      a->fmt.gyro_units = CYLSTAB_GYRO_COUNTS;
    else if (strcmp(gu, "deg/s") == 0)
      a->fmt.gyro_units = CYLSTAB_GYRO_DEG_S;
    else if (strcmp(gu, "rad/s") == 0)
      a->fmt.gyro_units = CYLSTAB_GYRO_RAD_S;
    else
      return cli_error(ctx, CLI_USAGE,
                       "--gyro-units '%s': accepted: counts, deg/s, rad/s", gu);
  }
  if (gs != NULL && (rc = record_parse_scale(ctx, "--gyro-scale", gs, 0,
                                             &a->fmt.gyro_scale)) != CLI_OK)
    return rc;
  /* a scale of counts: rates given in deg/s or rad/s have none */
  if (gs != NULL && a->fmt.gyro_units != CYLSTAB_GYRO_COUNTS)
    return cli_error(ctx, CLI_USAGE,
                     "--gyro-scale: only with --gyro-units counts (the rates "
                     "are given in %s)",
                     gu);
  if (as != NULL && (rc = record_parse_scale(ctx, "--accel-scale", as, 1,
                                             &a->fmt.accel_scale)) != CLI_OK)
    return rc;
  if (still != NULL) {
    double step;
    if ((rc = cli_parse_range(ctx, "--still", still, 0, &a->ro.still_t0,
                              &a->ro.still_t1, &step)) != CLI_OK)
      return rc;
    if (!isnan(step))
      return cli_error(ctx, CLI_USAGE, "--still '%s': expected A:B seconds",
                       still);
  }
  if (cp != NULL) {
    if (a->calibrate == NULL)
      return cli_error(ctx, CLI_USAGE,
                       "--calib-periods: only with --calibrate (the windows "
                       "of the swing)");
    if ((rc = cli_parse_double(ctx, "--calib-periods", cp,
                               &a->calib_periods)) != CLI_OK)
      return rc;
    if (!(a->calib_periods >= 1.0 && a->calib_periods <= 1000.0 &&
          a->calib_periods == floor(a->calib_periods)))
      return cli_error(ctx, CLI_USAGE,
                       "--calib-periods %s: a whole number of swing periods "
                       "in [1, 1000]",
                       cp);
  }
  if (a->calibrate != NULL) {
    /* the swing is read in counts, its bias not removed */
    if (gu != NULL || still != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "%s: not with --calibrate (the swing record is read "
                       "in counts, as a whole)",
                       gu != NULL ? "--gyro-units" : "--still");
    if (a->file != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "--calibrate SWING takes the swing record alone (no "
                       "FILE beside it)");
    if (nu_arg != NULL || vel_arg != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "--calibrate: the swing is at zero flow (no --nu or "
                       "--velocity)");
    return CLI_OK;
  }
  if (a->file == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "a record is required: cylstab %s FILE|- (or --in "
                     "FILE), or --calibrate SWING",
                     ctx->verb);
  if (nu_arg == NULL && vel_arg == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "the record's speed is required: the sideslip comes "
                     "from eq. (8), psi = beta + gamma'/nu (--nu X or "
                     "--velocity V)");
  if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &a->speed, NULL)) !=
      CLI_OK)
    return rc;
  a->have_speed = 1;
  return CLI_OK;
}

int record_parse(cli_ctx *ctx, int argc, char **argv, const char *help,
                 record_args *a) {
  return record_parse_opts(ctx, argc, argv, help, a, NULL, 1);
}

void record_result_free(record_result *r) { cylstab_record_free(&r->rec); }

static int read_file(const cli_ctx *ctx, const char *path,
                     const cylstab_record_format *fmt, cylstab_record *rec) {
  FILE *f = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
  if (f == NULL)
    return cli_error(ctx, CLI_USAGE, "%s: cannot open the record: %s", path,
                     strerror(errno));
  /* fopen opens a directory; reading it fails (was 'read error after
   * line 0', exit 1) */
  struct stat st_in;
  if (fstat(fileno(f), &st_in) == 0 && S_ISDIR(st_in.st_mode)) {
    if (f != stdin)
      fclose(f);
    return cli_error(ctx, CLI_USAGE, "%s: is a directory (need a record file)",
                     path);
  }
  /* the bound on every time series the tool reads or writes */
  cylstab_record_format bounded = *fmt;
  bounded.max_lines = (size_t)ctx->params.series_max_rows;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_record_read(f, strcmp(path, "-") == 0 ? "stdin" : path,
                               &bounded, rec, &d);
  if (f != stdin)
    fclose(f);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &d);
  return CLI_OK;
}

int record_run(const cli_ctx *ctx, const record_args *a, record_result *r) {
  int rc = cli_model_init(ctx, &r->model);
  if (rc != CLI_OK)
    return rc;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (a->calibrate != NULL) {
    cylstab_record_format f = a->fmt;
    f.gyro_units = CYLSTAB_GYRO_COUNTS;
    if ((rc = read_file(ctx, a->calibrate, &f, &r->rec)) != CLI_OK)
      return rc;
    int st =
        cylstab_record_calibrate(&r->rec, ctx->params.l, ctx->params.g,
                                 f.gyro_scale, a->calib_periods, &r->cal, &d);
    return st != CYLSTAB_OK ? cli_lib_error(ctx, st, &d) : CLI_OK;
  }
  if ((rc = read_file(ctx, a->file, &a->fmt, &r->rec)) != CLI_OK)
    return rc;
  cylstab_record_opts ro = a->ro;
  ro.nu = a->speed.nu;
  ro.w0 = r->model.derived.w0;
  ro.theta_eq = cylstab_model_trivial_theta(&r->model, a->speed.nu);
  /* the kinematics of the selected model */
  ro.rotation_rates = r->model.kind == CYLSTAB_MODEL_LARGE ||
                      r->model.rates == CYLSTAB_RATES_ROTATION;
  ro.exact_flow_angle = r->model.kind == CYLSTAB_MODEL_LARGE;
  int st = cylstab_record_analyse(&r->rec, &ro, &r->an, &d);
  return st != CYLSTAB_OK ? cli_lib_error(ctx, st, &d) : CLI_OK;
}

static size_t clipped_total(const cylstab_record_analysis *an) {
  return an->clipped[0] + an->clipped[1] + an->clipped[2];
}

static void num_or_null(cJSON *j, const char *key, double v) {
  if (isfinite(v))
    cJSON_AddNumberToObject(j, key, v);
  else
    cJSON_AddNullToObject(j, key);
}

/* "t,wx,wy,wz,ax,ay,az" of the columns read ("-" for a field not used) */
static void columns_text(const cylstab_record *rec, char *buf, size_t len) {
  static const char *const nm[CYLSTAB_REC_NCHAN + 1] = {"t",  "ax", "ay", "az",
                                                        "wx", "wy", "wz", "-"};
  size_t pos = 0;
  buf[0] = '\0';
  for (size_t i = 0; i < rec->n_columns && pos + 4 < len; i++)
    pos += (size_t)snprintf(buf + pos, len - pos, "%s%s", i ? "," : "",
                            nm[rec->columns[i]]);
}

static const char *columns_source(const record_args *a,
                                  const cylstab_record *rec) {
  return rec->columns_from_header ? "header"
         : a->columns != NULL     ? "--columns"
                                  : "default";
}

/* wz follows the kinematics when what is left of it is at most half the
 * kinematic term (0.05-0.09 on the synthetic records with 1% noise, 1 for
 * a dead channel) */
#define RECORD_WZ_RESIDUAL_MAX 0.5

const char *record_bias_warning(const cylstab_record_analysis *an, char *buf,
                                size_t len) {
  static const char axis[3] = {'x', 'y', 'z'};
  for (int k = 0; k < 3; k++) {
    double diff = an->bias[k] - an->mean[k];
    /* the two differ by the kinematic term's mean whenever the body
     * rolls; that is expected where the channel follows the kinematics,
     * suspect where it does not (what is left of it is as large as the
     * term: a dead or misassigned channel) */
    if (an->bias_model[k] && fabs(diff) > an->noise[k] &&
        !(an->wz_residual <= RECORD_WZ_RESIDUAL_MAX)) {
      snprintf(buf, len,
               "w%c's bias removed, the model's estimate %.4g 1/s, differs "
               "from the channel's plain mean %.4g 1/s by more than its "
               "noise (%.3g 1/s), and the channel does not follow the "
               "kinematics (what is left of it beside the term gamma' "
               "sin(psi) cos(theta) is %.2f of the term, more than %g): a "
               "dead or misassigned w%c channel (see --columns, --axes), or "
               "a motion the kinematics assumed (the pitch at its "
               "equilibrium) does not describe; a still segment (--still "
               "A:B) gives the bias without the model",
               axis[k], an->bias[k], an->mean[k], an->noise[k], an->wz_residual,
               RECORD_WZ_RESIDUAL_MAX, axis[k]);
      return buf;
    }
  }
  return NULL;
}

int record_print(const cli_ctx *ctx, const record_args *a,
                 const record_result *r) {
  if (a->calibrate != NULL) {
    const cylstab_calibration *c = &r->cal;
    const char axis[3] = {'x', 'y', 'z'};
    if (ctx->json) {
      cJSON *j = cJSON_CreateObject();
      cJSON_AddStringToObject(j, "file", a->calibrate);
      cJSON_AddNumberToObject(j, "samples", (double)r->rec.n);
      cJSON_AddNumberToObject(j, "counts_per_rad_s", c->counts_per_rad_s);
      cJSON_AddNumberToObject(j, "gyro_scale", c->counts_per_deg_s);
      cJSON_AddNumberToObject(j, "assumed_gyro_scale", a->fmt.gyro_scale);
      cJSON_AddNumberToObject(j, "swing_amp", c->swing_amp);
      cJSON_AddNumberToObject(j, "swing_amp_last", c->swing_amp_last);
      cJSON_AddNumberToObject(j, "period_s", c->period_s);
      char ax[2] = {axis[c->axis], '\0'};
      cJSON_AddStringToObject(j, "axis", ax);
      cJSON_AddNumberToObject(j, "windows", (double)c->windows);
      cJSON_AddNumberToObject(j, "spread", c->spread);
      return cli_print_json(ctx, j);
    }
    printf("swing record: %s, %zu samples\n", a->calibrate, r->rec.n);
    printf("swing: about body axis %c, period %s s, amplitude %.4g rad "
           "(first window) to %.4g rad (last)\n",
           axis[c->axis], cli_n(c->period_s).s, c->swing_amp,
           c->swing_amp_last);
    printf("gyroscope: %s counts per (1/s) = %s counts per deg/s (%zu "
           "windows, spread %.3g)\n",
           cli_n(c->counts_per_rad_s).s, cli_n(c->counts_per_deg_s).s,
           c->windows, c->spread);
    printf("use: --gyro-scale %s\n", cli_n(c->counts_per_deg_s).s);
    return CLI_OK;
  }
  const cylstab_record_analysis *an = &r->an;
  const cylstab_window_stats *ws = &an->stats;
  int undetermined = an->regime == CYLSTAB_REGIME_UNDETERMINED;
  size_t clip = clipped_total(an);
  if (ctx->json) {
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "file", a->file);
    cJSON_AddNumberToObject(j, "samples", (double)r->rec.n);
    cJSON_AddNumberToObject(j, "duration_s", an->duration_s);
    cJSON_AddNumberToObject(j, "dt_s", an->dt_s);
    cJSON_AddNumberToObject(j, "nu", a->speed.nu);
    cJSON_AddNumberToObject(j, "velocity_ms", a->speed.velocity);
    cJSON_AddStringToObject(j, "regime",
                            cylstab_record_regime_name(an->regime));
    if (undetermined) {
      cJSON_AddStringToObject(j, "reason", an->reason);
      num_or_null(j, "needed_s", an->needed_s);
    }
    cJSON_AddStringToObject(
        j, "window_regime",
        cylstab_regime_name((cylstab_regime)an->window_regime));
    num_or_null(j, "roll_rate_amp", an->lines.roll_rate_amp);
    num_or_null(j, "yaw_rate_amp", an->lines.yaw_rate_amp);
    num_or_null(j, "roll_freq_hz", an->lines.roll_freq_hz);
    num_or_null(j, "yaw_freq_hz", an->lines.yaw_freq_hz);
    num_or_null(j, "roll_rate_peak", an->lines.roll_rate_peak);
    num_or_null(j, "yaw_rate_peak", an->lines.yaw_rate_peak);
    num_or_null(j, "mod_depth", ws->mod_depth);
    num_or_null(j, "mod_period_s", an->mod_period_s);
    num_or_null(j, "roll_amp", ws->roll_amp);
    num_or_null(j, "yaw_amp", ws->yaw_amp);
    if (isfinite(an->roll_freq_w0))
      cJSON_AddNumberToObject(j, "roll_freq_w0", an->roll_freq_w0);
    else
      cJSON_AddNullToObject(j, "roll_freq_w0");
    cJSON_AddBoolToObject(j, "pendulum_band", an->pendulum_band);
    cJSON_AddBoolToObject(j, "forced_roll", an->forced);
    char cols[256];
    columns_text(&r->rec, cols, sizeof cols);
    cJSON_AddStringToObject(j, "columns", cols);
    cJSON_AddStringToObject(j, "columns_from", columns_source(a, &r->rec));
    cJSON *b = cJSON_AddArrayToObject(j, "bias");
    cJSON *bm = cJSON_AddArrayToObject(j, "bias_mean");
    cJSON *bs = cJSON_AddArrayToObject(j, "bias_removed");
    cJSON *bn = cJSON_AddArrayToObject(j, "noise");
    for (int k = 0; k < 3; k++) {
      cJSON_AddItemToArray(b, cJSON_CreateNumber(an->bias[k]));
      cJSON_AddItemToArray(bm, cJSON_CreateNumber(an->mean[k]));
      cJSON_AddItemToArray(
          bs, cJSON_CreateString(an->bias_model[k] ? "model" : "mean"));
      cJSON_AddItemToArray(bn, cJSON_CreateNumber(an->noise[k]));
    }
    num_or_null(j, "wz_residual", an->wz_residual);
    char warn[768];
    const char *w = record_bias_warning(an, warn, sizeof warn);
    if (w != NULL)
      cJSON_AddStringToObject(j, "bias_warning", w);
    else
      cJSON_AddNullToObject(j, "bias_warning");
    cJSON_AddNumberToObject(j, "clipped", (double)clip);
    cJSON *cl = cJSON_AddArrayToObject(j, "clipped_by_axis");
    for (int k = 0; k < 3; k++)
      cJSON_AddItemToArray(cl, cJSON_CreateNumber((double)an->clipped[k]));
    num_or_null(j, "full_scale", an->full_scale);
    cJSON *as = cJSON_AddArrayToObject(j, "assumptions");
    for (size_t k = 0; record_assumptions[k] != NULL; k++)
      cJSON_AddItemToArray(as, cJSON_CreateString(record_assumptions[k]));
    return cli_print_json(ctx, j);
  }
  printf("record: %s, %zu samples over %s s (dt %s s), nu = %s\n", a->file,
         r->rec.n, cli_n(an->duration_s).s, cli_n(an->dt_s).s,
         cli_n(a->speed.nu).s);
  char cols[256];
  columns_text(&r->rec, cols, sizeof cols);
  printf("columns: %s (%s)\n", cols,
         r->rec.columns_from_header ? "from the header"
         : a->columns != NULL       ? "--columns"
                                    : "the default order");
  printf("assumptions:\n");
  for (size_t k = 0; record_assumptions[k] != NULL; k++)
    printf("  - %s\n", record_assumptions[k]);
  printf("bias removed (1/s):");
  for (int k = 0; k < 3; k++) {
    printf(" w%c %.4g", "xyz"[k], an -> bias[k]);
    if (an->bias_model[k])
      printf(" (the model's estimate; plain mean %.4g)", an->mean[k]);
    else
      printf(" (the plain mean)");
    printf(k < 2 ? "," : "\n");
  }
  char warn[768];
  const char *bw = record_bias_warning(an, warn, sizeof warn);
  if (bw != NULL)
    printf("WARNING: %s\n", bw);
  if (clip > 0)
    printf("CLIPPING: %zu samples at the full scale %.4g 1/s (wx %zu, wy %zu, "
           "wz %zu): the amplitudes are lower bounds\n",
           clip, an->full_scale, an->clipped[0], an->clipped[1],
           an->clipped[2]);
  else if (isfinite(an->full_scale))
    printf("clipping: none (full scale %.4g 1/s)\n", an->full_scale);
  printf("regime: %s\n", cylstab_record_regime_name(an->regime));
  if (an->forced)
    printf("  the window statistics say %s, but the roll (%.3g rad) is at "
           "%.3g w0, outside the pendulum band %s-%s w0: the roll the yaw "
           "forces, counted as yaw-only (as fit counts it)\n",
           cylstab_regime_name((cylstab_regime)an->window_regime), ws->roll_amp,
           an->roll_freq_w0, cli_n(a->ro.pendulum_lo).s,
           cli_n(a->ro.pendulum_hi).s);
  else if (isfinite(an->roll_freq_w0))
    printf("  roll at %.3g w0, %s the pendulum band %s-%s w0\n",
           an->roll_freq_w0, an->pendulum_band ? "inside" : "outside",
           cli_n(a->ro.pendulum_lo).s, cli_n(a->ro.pendulum_hi).s);
  if (undetermined)
    printf("  why: %s\n", an->reason);
  printf("roll rate (wx): amplitude %.4g 1/s at %.5g Hz (peak %.4g 1/s)\n",
         an->lines.roll_rate_amp, an->lines.roll_freq_hz,
         an->lines.roll_rate_peak);
  printf("yaw rate (wy):  amplitude %.4g 1/s at %.5g Hz (peak %.4g 1/s)\n",
         an->lines.yaw_rate_amp, an->lines.yaw_freq_hz,
         an->lines.yaw_rate_peak);
  printf("angles: roll %.4g rad, sideslip %.4g rad (half peak-to-peak)\n",
         ws->roll_amp, ws->yaw_amp);
  if (isfinite(ws->mod_depth))
    printf("envelope: depth %.3g%s", ws->mod_depth,
           isfinite(an->mod_period_s) ? "" : "\n");
  if (isfinite(an->mod_period_s))
    printf(", period %.4g s\n", an->mod_period_s);
  return CLI_OK;
}
