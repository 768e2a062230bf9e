/* cylstab classify: the regime of a recorded time series of roll and
 * sideslip (simulated or measured), read from a CSV with a header. */
#include "cli.h"
#include "series_csv.h"
#include "verbs.h"

#include "cylstab/core/classify.h"
#include "cylstab/cylinder/model.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab classify --in FILE.csv [--time tau|t_s] [--json]\n"
    "                        [--params FILE] [--set K=V]...\n\n"
    "The regime of a recorded motion (docs/model.md section 7): rest, "
    "yaw-only, "
    "constant-roll,\n"
    "beating, irregular, diverged, or unsettled when successive windows "
    "still\n"
    "disagree at the end of the record. The CSV needs a header naming its "
    "columns\n"
    "(as `cylstab simulate` writes); these are read, the others ignored:\n"
    "  tau or t_s      time: dimensionless tau = t w0, or seconds (converted "
    "with\n"
    "                  w0 = sqrt(g/l) of the parameters); increasing\n"
    "  gamma, beta     roll and sideslip angles, rad\n"
    "  dgamma, dbeta   their derivatives in tau (optional: they place the "
    "maxima\n"
    "                  between samples more exactly)\n"
    "  theta           pitch angle, rad (optional: counts in the largest "
    "angle)\n\n"
    "  --in FILE       the series ('-' for standard input)\n"
    "  --time COL      the time column when both are present (default tau)\n"
    "  --json          the verdict and the deciding window's statistics as "
    "JSON:\n"
    "                  {regime, samples, time_column, settle_tau, max_angle, "
    "valid,\n"
    "                  window: {t0, t1, roll_amp, yaw_amp, env_max, env_min, "
    "mod_depth,\n"
    "                  mod_period, yaw_freq, roll_freq (rad/tau), "
    "yaw_freq_hz,\n"
    "                  roll_freq_hz, roll_maxima}} (null where a number does "
    "not\n"
    "                  apply)\n" CLI_COMMON_HELP
    "\nWindows of settle_window tau from settle_t_min, tolerances and "
    "thresholds are\nthe [classify] parameters. Frequencies are printed in "
    "rad per tau and in Hz.\n";

/* The columns (series_csv.h). */
enum {
  COL_TAU = CSV_COL_TAU,
  COL_TS = CSV_COL_TS,
  COL_GAMMA = CSV_COL_GAMMA,
  COL_BETA = CSV_COL_BETA,
  COL_DGAMMA = CSV_COL_DGAMMA,
  COL_DBETA = CSV_COL_DBETA,
  COL_THETA = CSV_COL_THETA
};

static cJSON *verdict_json(const cylstab_classification *c, double w0,
                           const char *time_col, size_t n) {
  const cylstab_window_stats *s = &c->stats;
  const double two_pi = 6.283185307179586;
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "regime", cylstab_regime_name(c->regime));
  cJSON_AddNumberToObject(j, "samples", (double)n);
  cJSON_AddStringToObject(j, "time_column", time_col);
  if (isfinite(c->settle_time))
    cJSON_AddNumberToObject(j, "settle_tau", c->settle_time);
  else
    cJSON_AddNullToObject(j, "settle_tau");
  cJSON_AddNumberToObject(j, "max_angle", c->max_angle);
  cJSON_AddNumberToObject(j, "valid", c->valid);
  if (c->regime == CYLSTAB_REGIME_DIVERGED)
    return j;
  cJSON *w = cJSON_AddObjectToObject(j, "window");
  const struct {
    const char *name;
    double v;
  } f[] = {{"t0", s->t0},
           {"t1", s->t1},
           {"roll_amp", s->roll_amp},
           {"yaw_amp", s->yaw_amp},
           {"env_max", s->env_max},
           {"env_min", s->env_min},
           {"mod_depth", s->mod_depth},
           {"mod_period", s->mod_period > 0.0 ? s->mod_period : NAN},
           {"yaw_freq", two_pi * s->yaw_freq},
           {"roll_freq", two_pi * s->roll_freq},
           {"yaw_freq_hz", s->yaw_freq * w0},
           {"roll_freq_hz", s->roll_freq * w0}};
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
    if (isfinite(f[i].v))
      cJSON_AddNumberToObject(w, f[i].name, f[i].v);
    else
      cJSON_AddNullToObject(w, f[i].name);
  cJSON_AddNumberToObject(w, "roll_maxima", (double)s->n_roll_max);
  return j;
}

static void verdict_text(const cylstab_classification *c, double w0,
                         const char *path, size_t n, double t_first,
                         double t_last) {
  const cylstab_window_stats *s = &c->stats;
  const double two_pi = 6.283185307179586;
  printf("%s: %zu samples, tau %.6g to %.6g\n", path, n, t_first, t_last);
  if (isfinite(c->settle_time))
    printf("regime: %s (settled: the windows from tau = %.6g agree)\n",
           cylstab_regime_name(c->regime), c->settle_time);
  else
    printf("regime: %s\n", cylstab_regime_name(c->regime));
  if (c->regime != CYLSTAB_REGIME_DIVERGED) {
    printf("%s window tau %.6g to %.6g:\n",
           isfinite(c->settle_time) ? "deciding" : "last", s->t0, s->t1);
    printf("  roll amplitude %.6g rad, yaw amplitude %.6g rad\n", s->roll_amp,
           s->yaw_amp);
    printf("  roll maxima %zu, envelope %.6g to %.6g rad, modulation depth "
           "%.6g",
           s->n_roll_max, s->env_min, s->env_max, s->mod_depth);
    if (s->mod_period > 0.0)
      printf(", period %.6g tau", s->mod_period);
    printf("\n  yaw frequency %.6g rad/tau (%.6g Hz), roll frequency %.6g "
           "rad/tau (%.6g Hz)\n",
           two_pi * s->yaw_freq, s->yaw_freq * w0, two_pi * s->roll_freq,
           s->roll_freq * w0);
  }
  printf("largest angle %.6g rad, validity %d (%s)\n", c->max_angle, c->valid,
         c->valid == 0   ? "small angles"
         : c->valid == 1 ? "past valid_angle: small-angle model strained"
                         : "past valid_angle_max: not physical");
}

typedef struct classify_args {
  const char *in_path, *time_arg;
} classify_args;

typedef struct classify_data {
  cli_series_csv r;
  const char *time_col;
  double *t; /* the time column, in tau */
  double w0;
  cylstab_classification c;
} classify_data;

static int classify_parse(cli_ctx *ctx, int argc, char **argv,
                          classify_args *a) {
  const cli_opt opts[] = {
      CLI_ARG("in", &a->in_path),
      CLI_ARG("time", &a->time_arg),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  if ((rc = cli_require(ctx, a->in_path,
                        "--in FILE.csv is required ('-' for standard "
                        "input)")) != CLI_OK)
    return rc;
  if (a->time_arg != NULL && strcmp(a->time_arg, "tau") != 0 &&
      strcmp(a->time_arg, "t_s") != 0)
    return cli_error(ctx, CLI_USAGE, "--time '%s': expected tau or t_s",
                     a->time_arg);
  return CLI_OK;
}

/* Read the series and check it: a time column that increases, at least 3
 * rows spanning two settle windows. */
static int classify_load(const cli_ctx *ctx, const classify_args *a,
                         classify_data *d) {
  cylstab_model model;
  int rc = cli_model_init(ctx, &model);
  if (rc != CLI_OK)
    return rc;
  d->w0 = model.derived.w0;
  FILE *f = strcmp(a->in_path, "-") == 0 ? stdin : fopen(a->in_path, "r");
  if (f == NULL)
    return cli_error(ctx, CLI_USAGE, "--in %s: cannot open: %s", a->in_path,
                     strerror(errno));
  rc = cli_series_csv_read(ctx, a->in_path, f, ctx->params.series_max_rows,
                           &d->r);
  if (f != stdin)
    fclose(f);
  if (rc != CLI_OK)
    return rc;
  const long *idx = d->r.idx;
  int use_ts =
      a->time_arg != NULL ? strcmp(a->time_arg, "t_s") == 0 : idx[COL_TAU] < 0;
  d->time_col = use_ts ? "t_s" : "tau";
  if (idx[use_ts ? COL_TS : COL_TAU] < 0)
    return cli_error(ctx, CLI_USAGE, "--time %s: no such column in %s",
                     d->time_col, a->in_path);
  size_t n = d->r.n;
  if (n < 3)
    return cli_error(ctx, CLI_USAGE, "--in %s: %zu rows (need at least 3)",
                     a->in_path, n);
  double *t = d->t = d->r.v[use_ts ? COL_TS : COL_TAU];
  for (size_t i = 0; i < n; i++) {
    if (use_ts)
      t[i] *= d->w0; /* seconds to tau */
    if (i > 0 && !(t[i] > t[i - 1]))
      return cli_error(ctx, CLI_USAGE,
                       "--in %s: column '%s' does not increase at data row %zu",
                       a->in_path, d->time_col, i + 1);
  }
  return CLI_OK;
}

static int classify_run(const cli_ctx *ctx, const classify_args *a,
                        classify_data *d) {
  const cli_series_csv *r = &d->r;
  cylstab_series s = {r->n,
                      d->t,
                      r->v[COL_GAMMA],
                      r->v[COL_BETA],
                      r->v[COL_DGAMMA],
                      r->v[COL_DBETA],
                      r->v[COL_THETA]};
  cylstab_classify_opts co;
  cylstab_classify_opts_from_params(&ctx->params, &co);
  double span = cylstab_classify_min_span(&co);
  double have = d->t[r->n - 1] - d->t[0];
  if (have < span)
    return cli_error(ctx, CLI_USAGE,
                     "--in %s: the record spans %.6g tau, less than "
                     "settle_t_min + 2 settle_window = %.6g (two windows to "
                     "compare)",
                     a->in_path, have, span);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_classify_series(&s, &co, &d->c, &diag);
  return st == CYLSTAB_OK ? CLI_OK : cli_lib_error(ctx, st, &diag);
}

int cli_cmd_classify(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "classify", argc);
  classify_args a = {NULL, NULL};
  classify_data d;
  memset(&d, 0, sizeof d);
  int rc = classify_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = classify_load(&ctx, &a, &d);
  if (rc == CLI_OK)
    rc = classify_run(&ctx, &a, &d);
  if (rc == CLI_OK) {
    if (ctx.json)
      rc = cli_print_json(&ctx, verdict_json(&d.c, d.w0, d.time_col, d.r.n));
    else
      verdict_text(&d.c, d.w0, a.in_path, d.r.n, d.t[0], d.t[d.r.n - 1]);
  }
  cli_series_csv_free(&d.r);
  return cli_finish(&ctx, rc);
}
