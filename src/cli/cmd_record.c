/* cylstab record: a GY-521 gyroscope record of the paper's set-up read,
 * its bias and drift removed, integrated to angles, the sideslip recovered
 * with eq. (8), classified with the regime classifier, its rate lines
 * measured; or, with --calibrate, the gyroscope's scale from a zero-flow
 * swing. */
#include "cli.h"
#include "record_impl.h"
#include "verbs.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The help in two strings (one would pass the 4095 characters C11
 * compilers must support), joined in cli_cmd_record. */
static const char *help_options =
    "usage: cylstab record FILE|- (--nu X | --velocity V) [--columns LIST] "
    "[--time-unit ms|s]\n"
    "                      [--gyro-units counts|deg/s|rad/s] [--gyro-scale "
    "C] [--axes LIST]\n"
    "                      [--still A:B] [--json] ...\n"
    "       cylstab record --calibrate SWING.txt [--gyro-scale C] [...]\n\n"
    "A record of the paper's GY-521 (MPU-6050) in the cylinder: a text file, "
    "one line\n"
    "per read-out with the time and six channels (three accelerations, "
    "three angular\n"
    "rates), whitespace- or comma-separated; '#' lines and blank lines are "
    "skipped.\n"
    "A header line's names give the columns (t ax ay az wx wy wz in any "
    "order and\n"
    "case, or the aliases time, t_ms, millis, gx, gyro_x, GyX, acc_x, AcX, "
    "...; tmp\n"
    "not used); a name that is no channel, or a channel named twice, is "
    "refused.\n"
    "FILE comes first ('-': standard input; or --in FILE).\n\n"
    "  --columns LIST    the fields in order (default: the header's names, "
    "else\n"
    "                    t,ax,ay,az,wx,wy,wz; - for a field not used; t and "
    "wx, wy,\n"
    "                    wz required); overrides the header\n"
    "  --time-unit U     ms (default: the Arduino's millis()) or s; a "
    "read-out\n"
    "                    interval outside [1/8000 s, pi/w0] or a line faster "
    "than\n"
    "                    10 max(1, nu) w0 is refused naming the likely fix\n"
    "  --gyro-units U    counts (default), deg/s or rad/s\n"
    "  --gyro-scale C    counts per deg/s (default 131: the MPU-6050 at "
    "+-250 deg/s;\n"
    "                    accepted 1.64 to 1310, its 131 to 16.4 a factor 10 "
    "either\n"
    "                    way; only with --gyro-units counts)\n"
    "  --accel-scale C   accelerometer counts per g (default 16384: +-2 g; "
    "accepted\n"
    "                    204.8 to 163840, its 16384 to 2048 a factor 10 "
    "either way)\n"
    "  --axes LIST       the body axis each sensor axis measures (the "
    "paper's body axes:\n"
    "                    x along the cylinder, y up the suspension, z "
    "transverse), e.g.\n"
    "                    x,-z,y (default x,y,z)\n"
    "  --still A:B       seconds of the record when the body was still: the "
    "bias is\n"
    "                    their mean rate (default: the mean of the whole "
    "record;\n"
    "                    wz's the model's estimate, the mean of wz + gamma' "
    "sin(psi)\n"
    "                    cos(theta), printed beside the plain mean, with a "
    "warning\n"
    "                    when they differ by more than the noise and wz does "
    "not\n"
    "                    follow the kinematics)\n"

    "  --nu X | --velocity V   the record's speed: the sideslip comes from "
    "eq. (8),\n"
    "                    psi = beta + gamma'/nu, and needs it\n"
    "  --calibrate FILE  instead: a zero-flow record of the decaying "
    "pendulum swing in\n"
    "                    the plane of the suspension and the cylinder's "
    "axis: the\n"
    "                    swing's amplitude from the accelerometer channel "
    "along the\n"
    "                    suspension (the ratio of its 2w harmonic to its "
    "mean, no\n"
    "                    accelerometer scale needed), its period from the "
    "gyroscope,\n"
    "                    and the gyroscope's counts per (1/s) from the "
    "harmonic rate;\n"
    "                    prints the coefficient for --gyro-scale\n"
    "  --calib-periods N whole swing periods per calibration window, 1 to "
    "1000\n"
    "                    (default 4; only with --calibrate)\n"
    "  --json            one object: file, samples, duration_s, dt_s, nu, "
    "velocity_ms,\n"
    "                    regime (or undetermined, with reason and "
    "needed_s),\n"
    "                    window_regime, roll_freq_w0, pendulum_band, "
    "forced_roll,\n"
    "                    columns, columns_from, roll_rate_amp, "
    "yaw_rate_amp,\n"
    "                    roll_freq_hz, yaw_freq_hz, roll_rate_peak, "
    "yaw_rate_peak,\n"
    "                    mod_depth, "
    "mod_period_s, roll_amp, yaw_amp, bias,\n                    "
    "bias_mean,\n"
    "                    bias_removed (mean or model), noise, wz_residual,\n"
    "                    bias_warning, clipped, full_scale,\n"
    "                    assumptions; with --calibrate: counts_per_rad_s, "
    "gyro_scale,\n"
    "                    swing_amp, period_s, axis, windows, "
    "spread\n";

static const char *help_notes = CLI_COMMON_HELP
    "\nThe rate amplitudes and frequencies are those of the dominant "
    "spectral line of\nwx and wy (FFTW: Hann window, padded 16 times, "
    "parabolic peak), the estimator\n`cylstab regime` applies to the model. "
    "A constant roll or beating whose roll\nfrequency lies off the pendulum "
    "band pendulum_lo-pendulum_hi w0 is the roll the\nyaw forces, counted "
    "as yaw-only (as fit counts it). Bad records exit 2 naming\nthe line.\n";

int cli_cmd_record(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "record", argc);
  /* FILE first (a positional argument), or --in FILE */
  const char *file = NULL;
  char **av = malloc((size_t)(argc + 1) * sizeof *av);
  int ac = 0;
  if (av == NULL)
    return cli_finish(&ctx, cli_error(&ctx, CLI_FAIL, "out of memory"));
  av[ac++] = argv[0];
  int first = 1;
  if (argc > 1 && (argv[1][0] != '-' || strcmp(argv[1], "-") == 0)) {
    file = argv[1];
    first = 2;
  }
  for (int i = first; i < argc; i++)
    av[ac++] = argv[i];
  av[ac] = NULL;
  record_args a;
  memset(&a, 0, sizeof a);
  a.file = file;
  record_result r;
  memset(&r, 0, sizeof r);
  char help[8192];
  snprintf(help, sizeof help, "%s%s", help_options, help_notes);
  int rc = record_parse(&ctx, ac, av, help, &a);
  if (rc == CLI_OK)
    rc = record_run(&ctx, &a, &r);
  if (rc == CLI_OK)
    rc = record_print(&ctx, &a, &r);
  record_result_free(&r);
  free(av);
  return cli_finish(&ctx, rc);
}
