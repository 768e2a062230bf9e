/* cylstab simulate --format gy521: the model's motion (or a zero-flow
 * swing) written as a GY-521 record of the paper's set-up, with a known
 * truth: counts in the sensor's axes, the read-out interval, gyroscope
 * bias, Gaussian noise, 16-bit quantization and saturation. */
#include "cli.h"
#include "record_impl.h"
#include "simulate_impl.h"

#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/rates.h"
#include "cylstab/cylinder/record.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab simulate --format gy521 (--nu X | --velocity V | --swing "
    "THETA0) --out FILE\n"
    "                        [--samples N] [--dt-s S] [--bias B[,B,B]] "
    "[--noise SIGMA]\n"
    "                        [--accel-noise SIGMA] [--gyro-scale C] "
    "[--accel-scale C]\n"
    "                        [--no-quantize] [--axes LIST] [--seed N] "
    "[--time-unit ms|s]\n"
    "                        [--y0 LIST | --y0-euler LIST] [--transient T]\n"
    "                        [--swing-decay Z] [--json] ...\n\n"
    "The model's motion written as a GY-521 (MPU-6050) record of the "
    "paper's set-up:\n"
    "a header line \"t ax ay az wx wy wz\" and one line per sample: the "
    "read-out time\n"
    "(ms from 0, or s), the accelerometer (counts, accel-scale per g: the "
    "specific\n"
    "force at the sensor of a rigid pendulum of length l) and the gyroscope "
    "(counts,\n"
    "gyro-scale per deg/s: the body rates of eq. (2)), both in the sensor's "
    "axes,\n"
    "with the bias added, Gaussian noise of the given sigma (a seeded "
    "generator:\n"
    "the same record on every run and machine), rounded to integer counts "
    "and\n"
    "clipped at the 16-bit limits -32768..32767 (with 131 counts per deg/s "
    "the\n"
    "full scale is 250 deg/s = 4.36 1/s, the paper's 4.4 1/s).\n\n"
    "The motion: by default the settled motion at the speed as `cylstab "
    "regime`\n"
    "computes it (from y0 until two windows agree); with --y0 or "
    "--y0-euler (and\n"
    "--transient T tau) from that start instead (the state, or the body's "
    "Euler\n"
    "angles and rates theta,theta',gamma,gamma',psi,psi': see `cylstab "
    "simulate\n"
    "--help`). With --swing THETA0 (rad) the zero-flow "
    "swing of\n"
    "the paper's calibration instead: theta'' = -sin theta - 2 Z theta' in "
    "the plane\n"
    "of the suspension and the cylinder's axis, from theta0 in (0, 1) at "
    "rest (no\n"
    "speed).\n\n"
    "  --samples N       lines of data (default 1700, the paper's files)\n"
    "  --dt-s S          read-out interval in s (default 0.017)\n"
    "  --bias B[,B,B]    gyroscope bias per sensor channel, 1/s (default 0)\n"
    "  --noise SIGMA     gyroscope noise, 1/s (default 0; 1% of full scale "
    "is 0.044)\n"
    "  --accel-noise S   accelerometer noise, g (default 0)\n"
    "  --gyro-scale C    counts per deg/s (default 131: +-250 deg/s; accepted\n"
    "                    1.64 to 1310, the MPU-6050's 131 to 16.4 a factor 10\n"
    "                    either way)\n"
    "  --accel-scale C   counts per g (default 16384: +-2 g; accepted 204.8 "
    "to\n"
    "                    163840, its 16384 to 2048 a factor 10 either way)\n"
    "  --no-quantize     counts as real numbers, no 16-bit clipping\n"
    "  --axes LIST       the body axis each sensor axis measures, e.g. "
    "x,-z,y\n"
    "                    (default x,y,z)\n"
    "  --seed N          the noise generator's seed (default 1)\n"
    "  --time-unit U     ms (default, integers as the Arduino's millis()) or "
    "s\n"
    "  --swing-decay Z   damping ratio of the swing, in [0, 1) (default "
    "0.002;\n"
    "                    only with --swing)\n"
    "  --out FILE        the record ('-' for standard output; not with "
    "--json)\n"
    "  --json            the truth on stdout: {file, samples, dt_s, nu, "
    "velocity_ms,\n"
    "                    regime, gyro_scale, accel_scale, bias, noise, "
    "accel_noise,\n"
    "                    axes, seed, quantized, clipped, full_scale, and the "
    "noise-free\n"
    "                    lines of the motion: roll_rate_amp, yaw_rate_amp, "
    "roll_freq_hz,\n"
    "                    yaw_freq_hz (as `cylstab record` estimates "
    "them)}\n" CLI_COMMON_HELP;

typedef struct gy_args {
  cylstab_speed speed;
  int have_speed, swing, have_y0;
  double theta0, zeta, transient;
  size_t samples;
  cli_start start;
  cylstab_gy521_opts g;
  const char *out_path, *axes;
} gy_args;

static int parse_count(const cli_ctx *ctx, const char *name, const char *arg,
                       double lo, double hi, double *v) {
  int rc = cli_parse_double(ctx, name, arg, v);
  if (rc == CLI_OK && !(*v >= lo && *v <= hi && *v == floor(*v)))
    rc = cli_error(ctx, CLI_USAGE, "%s %s: an integer in [%g, %g]", name, arg,
                   lo, hi);
  return rc;
}

static int gy_parse(cli_ctx *ctx, int argc, char **argv, gy_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *n_arg = NULL, *dt_arg = NULL,
             *bias_arg = NULL, *noise_arg = NULL, *anoise_arg = NULL,
             *gs_arg = NULL, *as_arg = NULL, *seed_arg = NULL, *tu_arg = NULL,
             *swing_arg = NULL, *decay_arg = NULL, *y0_arg = NULL,
             *tr_arg = NULL, *format = NULL, *euler_arg = NULL;
  int noq = 0;
  const cli_opt opts[] = {
      CLI_ARG("format", &format),
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("out", &a->out_path),
      CLI_ARG("samples", &n_arg),
      CLI_ARG("dt-s", &dt_arg),
      CLI_ARG("bias", &bias_arg),
      CLI_ARG("noise", &noise_arg),
      CLI_ARG("accel-noise", &anoise_arg),
      CLI_ARG("gyro-scale", &gs_arg),
      CLI_ARG("accel-scale", &as_arg),
      CLI_FLAG("no-quantize", &noq),
      CLI_ARG("axes", &a->axes),
      CLI_ARG("seed", &seed_arg),
      CLI_ARG("time-unit", &tu_arg),
      CLI_ARG("swing", &swing_arg),
      CLI_ARG("swing-decay", &decay_arg),
      CLI_ARG("y0", &y0_arg),
      CLI_ARG("transient", &tr_arg),
      CLI_ARG("y0-euler", &euler_arg),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  cylstab_gy521_opts_default(&a->g);
  a->samples = 1700;
  a->zeta = 0.002;
  double v;
  if (swing_arg != NULL) {
    if (nu_arg != NULL || vel_arg != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "--swing is the zero-flow calibration swing: no --nu "
                       "or --velocity with it");
    if ((rc = cli_parse_double(ctx, "--swing", swing_arg, &a->theta0)) !=
        CLI_OK)
      return rc;
    if (!(a->theta0 > 0.0 && a->theta0 < 1.0))
      return cli_error(ctx, CLI_USAGE,
                       "--swing %s: the swing amplitude must be in (0, 1) "
                       "rad",
                       swing_arg);
    a->swing = 1;
    if (decay_arg != NULL &&
        ((rc = cli_parse_double(ctx, "--swing-decay", decay_arg, &a->zeta)) !=
             CLI_OK ||
         !(a->zeta >= 0.0 && a->zeta < 1.0)))
      return rc != CLI_OK ? rc
                          : cli_error(ctx, CLI_USAGE,
                                      "--swing-decay %s: in [0, 1)", decay_arg);
  } else if (decay_arg != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--swing-decay: only with --swing (the damping of the "
                     "zero-flow swing)");
  else if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &a->speed, NULL)) !=
           CLI_OK)
    return rc;
  if (n_arg != NULL) {
    if ((rc = parse_count(ctx, "--samples", n_arg, 16, 1e7, &v)) != CLI_OK)
      return rc;
    if (v > (double)ctx->params.series_max_rows)
      return cli_error(ctx, CLI_USAGE,
                       "--samples %s: more than series_max_rows = %ld", n_arg,
                       ctx->params.series_max_rows);
    a->samples = (size_t)v;
  }
  if (dt_arg != NULL &&
      (rc = cli_parse_positive(ctx, "--dt-s", dt_arg, &a->g.dt_s)) != CLI_OK)
    return rc;
  if (bias_arg != NULL) {
    if (strchr(bias_arg, ',') != NULL)
      rc = cli_parse_vector(ctx, "--bias", bias_arg, 3, a->g.bias);
    else if ((rc = cli_parse_double(ctx, "--bias", bias_arg, &v)) == CLI_OK)
      a->g.bias[0] = a->g.bias[1] = a->g.bias[2] = v;
    if (rc != CLI_OK)
      return rc;
  }
  if (noise_arg != NULL && ((rc = cli_parse_double(ctx, "--noise", noise_arg,
                                                   &a->g.noise)) != CLI_OK ||
                            !(a->g.noise >= 0.0)))
    return rc != CLI_OK ? rc
                        : cli_error(ctx, CLI_USAGE, "--noise %s: must be >= 0",
                                    noise_arg);
  if (anoise_arg != NULL &&
      ((rc = cli_parse_double(ctx, "--accel-noise", anoise_arg,
                              &a->g.accel_noise)) != CLI_OK ||
       !(a->g.accel_noise >= 0.0)))
    return rc != CLI_OK
               ? rc
               : cli_error(ctx, CLI_USAGE, "--accel-noise %s: must be >= 0",
                           anoise_arg);
  if (gs_arg != NULL && (rc = record_parse_scale(ctx, "--gyro-scale", gs_arg, 0,
                                                 &a->g.gyro_scale)) != CLI_OK)
    return rc;
  if (as_arg != NULL &&
      (rc = record_parse_scale(ctx, "--accel-scale", as_arg, 1,
                               &a->g.accel_scale)) != CLI_OK)
    return rc;
  a->g.quantize = !noq;
  if (seed_arg != NULL) {
    if ((rc = parse_count(ctx, "--seed", seed_arg, 0, 9007199254740992.0,
                          &v)) != CLI_OK)
      return rc;
    a->g.seed = (uint64_t)v;
  }
  if (tu_arg != NULL) {
    if (strcmp(tu_arg, "ms") == 0)
      a->g.time_ms = 1;
    else if (strcmp(tu_arg, "s") == 0)
      a->g.time_ms = 0;
    else
      return cli_error(ctx, CLI_USAGE, "--time-unit '%s': accepted: ms, s",
                       tu_arg);
  }
  /* the sample spacing: at least the resolution of the time column (1 ms
   * as millis(), 1 us in s), at most half the pendulum period pi/w0 (a
   * slower record aliases the swing); 1e-320 and 1e300 were taken and the
   * integration failed, exit 1, "at t = -nan" */
  double dt_min = a->g.time_ms ? 1e-3 : 1e-6;
  double dt_max = 3.14159265358979323846 / sqrt(ctx->params.g / ctx->params.l);
  if (!(a->g.dt_s >= dt_min && a->g.dt_s <= dt_max))
    return cli_error(ctx, CLI_USAGE,
                     "--dt-s %s: accepted [%g, %s] s (the resolution of the "
                     "time column in %s; half the pendulum period pi/w0)",
                     cli_n(a->g.dt_s).s, dt_min, cli_n(dt_max).s,
                     a->g.time_ms ? "ms" : "s");
  if (a->axes != NULL) {
    cylstab_record_format f;
    cylstab_record_format_default(&f);
    cylstab_diag d;
    cylstab_diag_clear(&d);
    if (cylstab_record_parse_axes(a->axes, &f, &d) != CYLSTAB_OK)
      return cli_error(ctx, CLI_USAGE, "%s", d.message);
    memcpy(a->g.axis_index, f.axis_index, sizeof f.axis_index);
    memcpy(a->g.axis_sign, f.axis_sign, sizeof f.axis_sign);
  }
  if (y0_arg != NULL || euler_arg != NULL) {
    if (a->swing)
      return cli_error(ctx, CLI_USAGE, "%s does not go with --swing",
                       y0_arg != NULL ? "--y0" : "--y0-euler");
    if ((rc = cli_parse_start(ctx, y0_arg, euler_arg, &a->start)) != CLI_OK)
      return rc;
    a->have_y0 = 1;
  }
  if (tr_arg != NULL) {
    if (!a->have_y0)
      return cli_error(ctx, CLI_USAGE,
                       "--transient goes with --y0 or --y0-euler (the "
                       "default start is the settled motion)");
    if ((rc = cli_parse_double(ctx, "--transient", tr_arg, &a->transient)) !=
            CLI_OK ||
        !(a->transient >= 0.0 && a->transient <= 1e6))
      return rc != CLI_OK
                 ? rc
                 : cli_error(ctx, CLI_USAGE, "--transient %s: in [0, 1e6] tau",
                             tr_arg);
  }
  return cli_check_out(ctx, a->out_path);
}

int cli_simulate_gy521(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "simulate", argc);
  gy_args a;
  memset(&a, 0, sizeof a);
  cylstab_trajectory tr;
  memset(&tr, 0, sizeof tr);
  int rc = gy_parse(&ctx, argc, argv, &a);
  cylstab_model model;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int regime = -2;
  if (rc == CLI_OK)
    rc = cli_model_init(&ctx, &model);
  if (rc == CLI_OK && a.swing) {
    int st = cylstab_swing_sample(&model, a.theta0, a.zeta, a.samples, a.g.dt_s,
                                  &tr, &diag);
    if (st != CYLSTAB_OK)
      rc = cli_lib_error(&ctx, st, &diag);
  } else if (rc == CLI_OK) {
    double y[CYLSTAB_NSTATE];
    cylstab_integrate_opts io;
    cylstab_integrate_opts_from_params(&ctx.params, &io);
    int st = CYLSTAB_OK;
    if (a.have_y0) {
      rc = cli_start_state(&ctx, &model, a.speed.nu, &a.start, y);
      if (rc == CLI_OK && a.transient > 0.0) {
        cylstab_ode ode;
        cylstab_model_ode(&model, a.speed.nu, &ode);
        cylstab_integrator *it = NULL;
        st = cylstab_integrator_create(&ode, &io, 0.0, y, &it, &diag);
        if (st == CYLSTAB_OK)
          st = cylstab_integrator_advance(it, a.transient, y, &diag);
        cylstab_integrator_free(it);
      }
    } else {
      cylstab_map_opts mo;
      cylstab_map_opts_from_params(&ctx.params, &mo);
      cylstab_map_point pt;
      st = cylstab_map_speed(&model, &mo, a.speed.nu, 0.0, &pt, &diag);
      if (st == CYLSTAB_OK) {
        regime = (int)pt.c.regime;
        memcpy(y, pt.y_end, sizeof y);
      }
    }
    if (rc == CLI_OK && st == CYLSTAB_OK)
      st = cylstab_trajectory_sample(&model, a.speed.nu, y, a.samples, a.g.dt_s,
                                     &io, &tr, &diag);
    if (rc == CLI_OK && st != CYLSTAB_OK)
      rc = cli_lib_error(&ctx, st, &diag);
  }
  size_t clipped = 0;
  if (rc == CLI_OK) {
    cli_out out;
    rc = cli_out_open(&ctx, a.out_path, &out);
    if (rc == CLI_OK) {
      int st = cylstab_gy521_write(out.f, &model, a.speed.nu, &tr, &a.g,
                                   &clipped, &diag);
      if (st == CYLSTAB_ERR_IO)
        rc = cli_out_fail(&ctx, &out); /* --out NAME: writing failed: WHY */
      else if (st != CYLSTAB_OK) {
        cli_out_abort(&out);
        rc = cli_lib_error(&ctx, st, &diag);
      } else
        rc = cli_out_commit(&ctx, &out);
    }
  }
  if (rc == CLI_OK && clipped > 0)
    cli_note(&ctx, "%zu samples clipped at the 16-bit limits", clipped);
  if (rc == CLI_OK && ctx.json) {
    cylstab_rate_lines rl;
    cylstab_spectrum_opts so;
    cylstab_spectrum_opts_default(&so);
    int st = cylstab_rate_lines_of(tr.w, tr.n, tr.dt_s, &so, &rl, &diag);
    if (st != CYLSTAB_OK)
      rc = cli_lib_error(&ctx, st, &diag);
    else {
      cJSON *j = cJSON_CreateObject();
      cJSON_AddStringToObject(j, "file", a.out_path);
      cJSON_AddNumberToObject(j, "samples", (double)tr.n);
      cJSON_AddNumberToObject(j, "dt_s", a.g.dt_s);
      if (a.swing) {
        cJSON_AddNumberToObject(j, "swing", a.theta0);
        cJSON_AddNumberToObject(j, "swing_decay", a.zeta);
      } else {
        cJSON_AddNumberToObject(j, "nu", a.speed.nu);
        cJSON_AddNumberToObject(j, "velocity_ms", a.speed.velocity);
      }
      if (regime >= 0)
        cJSON_AddStringToObject(j, "regime",
                                cylstab_regime_name((cylstab_regime)regime));
      cJSON_AddNumberToObject(j, "gyro_scale", a.g.gyro_scale);
      cJSON_AddNumberToObject(j, "accel_scale", a.g.accel_scale);
      cJSON *b = cJSON_AddArrayToObject(j, "bias");
      for (int k = 0; k < 3; k++)
        cJSON_AddItemToArray(b, cJSON_CreateNumber(a.g.bias[k]));
      cJSON_AddNumberToObject(j, "noise", a.g.noise);
      cJSON_AddNumberToObject(j, "accel_noise", a.g.accel_noise);
      cJSON_AddStringToObject(j, "axes", a.axes != NULL ? a.axes : "x,y,z");
      cJSON_AddNumberToObject(j, "seed", (double)a.g.seed);
      cJSON_AddBoolToObject(j, "quantized", a.g.quantize);
      cJSON_AddNumberToObject(j, "clipped", (double)clipped);
      cJSON_AddNumberToObject(j, "full_scale",
                              CYLSTAB_REC_COUNT_MAX / a.g.gyro_scale *
                                  3.14159265358979323846 / 180.0);
      cJSON_AddNumberToObject(j, "roll_rate_amp", rl.roll_rate_amp);
      cJSON_AddNumberToObject(j, "yaw_rate_amp", rl.yaw_rate_amp);
      cJSON_AddNumberToObject(j, "roll_freq_hz", rl.roll_freq_hz);
      cJSON_AddNumberToObject(j, "yaw_freq_hz", rl.yaw_freq_hz);
      cJSON_AddNumberToObject(j, "roll_rate_peak", rl.roll_rate_peak);
      cJSON_AddNumberToObject(j, "yaw_rate_peak", rl.yaw_rate_peak);
      rc = cli_print_json(&ctx, j);
    }
  }
  cylstab_trajectory_free(&tr);
  return cli_finish(&ctx, rc);
}
