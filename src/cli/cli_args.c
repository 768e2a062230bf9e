/* Numbers, ranges and speeds from arguments. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int cli_parse_double(const cli_ctx *ctx, const char *name, const char *arg,
                     double *out) {
  const char *why;
  if (cylstab_parse_number(arg, out, &why) != 0)
    return cli_error(ctx, CLI_USAGE, "%s: '%s' is %s", name,
                     arg != NULL ? arg : "", why);
  return CLI_OK;
}

int cli_parse_positive(const cli_ctx *ctx, const char *name, const char *arg,
                       double *out) {
  if (cli_parse_double(ctx, name, arg, out) != CLI_OK)
    return CLI_USAGE;
  if (!(*out > 0.0))
    return cli_error(ctx, CLI_USAGE, "%s = %s: must be > 0", name, arg);
  return CLI_OK;
}

/* Split buf in place at every sep, the first max parts into parts (empty
 * parts kept: "1::2" is three parts, the middle one empty); returns the
 * number of parts. */
static size_t split(char *buf, char sep, char **parts, size_t max) {
  size_t n = 0;
  for (char *p = buf;; n++) {
    char *q = strchr(p, sep);
    if (n < max)
      parts[n] = p;
    if (q == NULL)
      return n + 1;
    *q = '\0';
    p = q + 1;
  }
}

int cli_parse_range(const cli_ctx *ctx, const char *name, const char *arg,
                    int positive, double *a, double *b, double *step) {
  char buf[256];
  if (arg == NULL || strlen(arg) >= sizeof buf)
    return cli_error(ctx, CLI_USAGE, "%s: expected A:B or A:B:STEP", name);
  strcpy(buf, arg);
  char *parts[3];
  size_t np = split(buf, ':', parts, 3);
  const char *what[3] = {"A", "B", "STEP"};
  if (np < 2 || np > 3)
    return cli_error(ctx, CLI_USAGE,
                     "%s '%s': expected A:B or A:B:STEP with finite numbers",
                     name, arg);
  double *dst[3] = {a, b, step};
  for (size_t i = 0; i < np; i++) {
    const char *why;
    if (cylstab_parse_number(parts[i], dst[i], &why) != 0)
      return cli_error(ctx, CLI_USAGE,
                       "%s '%s': %s '%s' is %s (expected A:B or A:B:STEP "
                       "with finite numbers)",
                       name, arg, what[i], parts[i], why);
  }
  if (np == 2)
    *step = NAN;
  if (positive && !(*a > 0.0))
    return cli_error(ctx, CLI_USAGE,
                     "%s '%s': the range must start above 0 (nu > 0; the "
                     "model is singular at nu = 0)",
                     name, arg);
  if (!(*a < *b))
    return cli_error(ctx, CLI_USAGE,
                     "%s '%s': empty or reversed range (need A < B)", name,
                     arg);
  if (np == 3 && !(*step > 0.0))
    return cli_error(ctx, CLI_USAGE, "%s '%s': STEP must be > 0", name, arg);
  return CLI_OK;
}

int cli_check_par_range(const cli_ctx *ctx, const char *key, double a, double b,
                        const char *range_arg) {
  cylstab_params tmp = ctx->params;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (cylstab_params_set_number(&tmp, key, a, &diag) != CYLSTAB_OK ||
      cylstab_params_set_number(&tmp, key, b, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--range %s: %s", range_arg, diag.message);
  return CLI_OK;
}

int cli_parse_interval(const cli_ctx *ctx, const char *name, const char *arg,
                       int positive, double *a, double *b,
                       const char *no_step) {
  double step;
  int rc = cli_parse_range(ctx, name, arg, positive, a, b, &step);
  if (rc == CLI_OK && !isnan(step))
    rc = cli_error(ctx, CLI_USAGE, "%s '%s': %s", name, arg, no_step);
  return rc;
}

int cli_parse_vector(const cli_ctx *ctx, const char *name, const char *arg,
                     size_t n, double *out) {
  char buf[1024], *parts[CLI_MAX_VECTOR];
  if (arg == NULL || strlen(arg) >= sizeof buf || n > CLI_MAX_VECTOR)
    return cli_error(ctx, CLI_USAGE, "%s: expected %zu comma-separated numbers",
                     name, n);
  strcpy(buf, arg);
  size_t k = split(buf, ',', parts, n);
  if (k != n)
    return cli_error(ctx, CLI_USAGE,
                     "%s '%s': expected %zu comma-separated numbers, got %zu",
                     name, arg, n, k);
  for (size_t i = 0; i < n; i++) {
    const char *why;
    if (cylstab_parse_number(parts[i], &out[i], &why) != 0)
      return cli_error(ctx, CLI_USAGE,
                       "%s '%s': number %zu '%s' is %s (expected %zu "
                       "comma-separated finite numbers)",
                       name, arg, i + 1, parts[i], why, n);
  }
  return CLI_OK;
}

int cli_parse_increasing(const cli_ctx *ctx, const char *name, const char *arg,
                         double lo, double hi, size_t max, double *out,
                         size_t *n) {
  char buf[1024], *parts[CLI_MAX_VECTOR];
  if (max > CLI_MAX_VECTOR)
    max = CLI_MAX_VECTOR;
  if (arg == NULL || arg[0] == '\0' || strlen(arg) >= sizeof buf)
    return cli_error(ctx, CLI_USAGE,
                     "%s: expected 1 to %zu comma-separated numbers in "
                     "(%g, %g), increasing",
                     name, max, lo, hi);
  strcpy(buf, arg);
  size_t k = split(buf, ',', parts, max);
  if (k > max)
    return cli_error(ctx, CLI_USAGE,
                     "%s '%s': %zu numbers, at most %zu accepted", name, arg, k,
                     max);
  for (size_t i = 0; i < k; i++) {
    const char *why;
    if (cylstab_parse_number(parts[i], &out[i], &why) != 0)
      return cli_error(ctx, CLI_USAGE,
                       "%s '%s': number %zu '%s' is %s (expected "
                       "comma-separated numbers in (%g, %g), increasing)",
                       name, arg, i + 1, parts[i], why, lo, hi);
    if (!(out[i] > lo && out[i] < hi))
      return cli_error(ctx, CLI_USAGE,
                       "%s '%s': number %zu, %s, is outside the accepted "
                       "(%g, %g)",
                       name, arg, i + 1, parts[i], lo, hi);
    if (i > 0 && !(out[i] > out[i - 1]))
      return cli_error(ctx, CLI_USAGE,
                       "%s '%s': the numbers must increase (%s after %s)", name,
                       arg, parts[i], parts[i - 1]);
  }
  *n = k;
  return CLI_OK;
}

int cli_check_nu(const cli_ctx *ctx, const char *name, const char *arg,
                 double nu, int velocity) {
  if (nu >= CYLSTAB_NU_MIN && isfinite(nu))
    return CLI_OK;
  if (!velocity)
    return cli_error(ctx, CLI_USAGE,
                     "%s %s: accepted nu >= %g (the smallest speed: the "
                     "aerodynamic terms scale like nu^2, and below ~2e-5 "
                     "the linearization's tests fail in double precision)",
                     name, arg, CYLSTAB_NU_MIN);
  double vs = cli_v_scale(ctx, NULL);
  return cli_error(ctx, CLI_USAGE,
                   "%s %s m/s is nu = %s: accepted %s >= %s m/s (nu >= %g, "
                   "the smallest speed: the aerodynamic terms scale like "
                   "nu^2, and below ~2e-5 the linearization's tests fail "
                   "in double precision)",
                   name, arg, cli_n(nu).s, name, cli_n(CYLSTAB_NU_MIN * vs).s,
                   CYLSTAB_NU_MIN);
}

int cli_parse_nu(const cli_ctx *ctx, const char *name, const char *arg,
                 double *out) {
  if (cli_parse_positive(ctx, name, arg, out) != CLI_OK)
    return CLI_USAGE;
  return cli_check_nu(ctx, name, arg, *out, 0);
}

/* "... ; on the paper's scale (v / 3.114 m/s) nu = ..." for a note. */
static double paper_nu(double v) { return v / CLI_PAPER_V_SCALE; }

double cli_v_scale(const cli_ctx *ctx, double *other) {
  double model = sqrt(ctx->params.g * ctx->params.l);
  if (other != NULL)
    *other = ctx->speed_scale ? model : CLI_PAPER_V_SCALE;
  return ctx->speed_scale ? CLI_PAPER_V_SCALE : model;
}

/* The note of a speed given in m/s: v is nu on the scale in effect, and
 * the nu of the other scale. */
static void velocity_note(const cli_ctx *ctx, const char *name, const char *arg,
                          double v) {
  double other, vs = cli_v_scale(ctx, &other);
  if (ctx->speed_scale)
    cli_note(ctx,
             "%s %s m/s is nu = %s on the paper's scale (--speed-scale "
             "paper: v / %g m/s); with sqrt(g l) = %s m/s of the parameters "
             "nu = %s",
             name, arg, cli_n(v / vs).s, CLI_PAPER_V_SCALE, cli_n(other).s,
             cli_n(v / other).s);
  else
    cli_note(ctx,
             "%s %s m/s is nu = %s (v = nu sqrt(g l), sqrt(g l) = %s m/s "
             "here); on the paper's scale (v / %g m/s) nu = %s",
             name, arg, cli_n(v / vs).s, cli_n(vs).s, CLI_PAPER_V_SCALE,
             cli_n(paper_nu(v)).s);
}

int cli_resolve_speed_named(const cli_ctx *ctx, const char *nu_name,
                            const char *nu_arg, const char *velocity_name,
                            const char *velocity_arg, int required,
                            cylstab_speed *out, int *given) {
  int dummy;
  if (given == NULL)
    given = &dummy;
  *given = 0;
  if (nu_arg != NULL && velocity_arg != NULL)
    return cli_error(ctx, CLI_USAGE, "give either %s or %s, not both", nu_name,
                     velocity_name);
  if (nu_arg == NULL && velocity_arg == NULL) {
    if (required)
      return cli_error(ctx, CLI_USAGE,
                       "a flow speed is required: %s X (dimensionless, > 0) "
                       "or %s V (m/s, > 0)",
                       nu_name, velocity_name);
    return CLI_OK;
  }
  double v;
  const char *name = nu_arg != NULL ? nu_name : velocity_name;
  const char *arg = nu_arg != NULL ? nu_arg : velocity_arg;
  if (cli_parse_double(ctx, name, arg, &v) != CLI_OK)
    return CLI_USAGE;
  if (!(v > 0.0))
    return cli_error(ctx, CLI_USAGE,
                     "%s = %s: must be > 0 (the model is singular at nu = 0)",
                     name, arg);
  double vs = cli_v_scale(ctx, NULL);
  if (cli_check_nu(ctx, name, arg, nu_arg != NULL ? v : v / vs,
                   nu_arg == NULL) != CLI_OK)
    return CLI_USAGE;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  /* a velocity on the paper's scale is its nu (the speed in m/s kept as
   * given) */
  int paper = velocity_arg != NULL && ctx->speed_scale;
  int st = cylstab_params_speed(&ctx->params,
                                nu_arg != NULL ? v
                                : paper        ? v / vs
                                               : 0.0,
                                nu_arg != NULL || paper ? 0.0 : v, out, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  if (paper)
    out->velocity = v;
  if (velocity_arg != NULL)
    velocity_note(ctx, velocity_name, arg, v);
  *given = 1;
  return CLI_OK;
}

int cli_resolve_speed(const cli_ctx *ctx, const char *nu_arg,
                      const char *velocity_arg, int required,
                      cylstab_speed *out, int *given) {
  return cli_resolve_speed_named(ctx, "--nu", nu_arg, "--velocity",
                                 velocity_arg, required, out, given);
}

int cli_resolve_speed_range(const cli_ctx *ctx, const char *nu_name,
                            const char *nu_arg, const char *velocity_name,
                            const char *velocity_arg, cli_step_rule rule,
                            const char *why_no_step, cli_speed_range *out) {
  const char *form = rule == CLI_STEP_REQUIRED   ? "A:B:STEP"
                     : rule == CLI_STEP_OPTIONAL ? "A:B[:STEP]"
                                                 : "A:B";
  memset(out, 0, sizeof *out);
  if (nu_arg != NULL && velocity_arg != NULL)
    return cli_error(ctx, CLI_USAGE, "give either %s or %s, not both", nu_name,
                     velocity_name);
  if (nu_arg == NULL && velocity_arg == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "a range of speeds is required: %s %s (dimensionless, "
                     "0 < A < B) or %s %s (m/s)",
                     nu_name, form, velocity_name, form);
  out->from_velocity = velocity_arg != NULL;
  out->option = out->from_velocity ? velocity_name : nu_name;
  out->text = out->from_velocity ? velocity_arg : nu_arg;
  double a, b, step;
  if (cli_parse_range(ctx, out->option, out->text, 1, &a, &b, &step) != CLI_OK)
    return CLI_USAGE;
  if (rule == CLI_STEP_REQUIRED && isnan(step))
    return cli_error(ctx, CLI_USAGE, "%s '%s': STEP is required (%s)",
                     out->option, out->text, form);
  if (rule == CLI_STEP_REFUSED && !isnan(step))
    return cli_error(ctx, CLI_USAGE, "%s '%s': %s", out->option, out->text,
                     why_no_step != NULL ? why_no_step : "expected A:B");
  if (out->from_velocity) {
    cylstab_derived d;
    cylstab_diag diag;
    cylstab_diag_clear(&diag);
    int st = cylstab_params_derive(&ctx->params, &d, &diag);
    if (st != CYLSTAB_OK)
      return cli_lib_error(ctx, st, &diag);
    double vs = d.v_scale;
    if (ctx->speed_scale) {
      vs = CLI_PAPER_V_SCALE;
      cli_note(ctx,
               "%s %s m/s is --nu %s:%s%s%s on the paper's scale "
               "(--speed-scale paper: v / %g m/s); with sqrt(g l) = %s m/s "
               "of the parameters nu %s to %s",
               out->option, out->text, cli_n(a / vs).s, cli_n(b / vs).s,
               isnan(step) ? "" : ":", isnan(step) ? "" : cli_n(step / vs).s,
               CLI_PAPER_V_SCALE, cli_n(d.v_scale).s, cli_n(a / d.v_scale).s,
               cli_n(b / d.v_scale).s);
    } else if (isnan(step))
      cli_note(ctx,
               "%s %s m/s is --nu %s:%s (v = nu sqrt(g l), sqrt(g l) = %s "
               "m/s here); on the paper's scale (v / %g m/s) nu %s to %s",
               out->option, out->text, cli_n(a / vs).s, cli_n(b / vs).s,
               cli_n(vs).s, CLI_PAPER_V_SCALE, cli_n(paper_nu(a)).s,
               cli_n(paper_nu(b)).s);
    else
      cli_note(ctx,
               "%s %s m/s is --nu %s:%s:%s (v = nu sqrt(g l), sqrt(g l) = "
               "%s m/s here); on the paper's scale (v / %g m/s) nu %s to %s",
               out->option, out->text, cli_n(a / vs).s, cli_n(b / vs).s,
               cli_n(step / vs).s, cli_n(vs).s, CLI_PAPER_V_SCALE,
               cli_n(paper_nu(a)).s, cli_n(paper_nu(b)).s);
    a /= vs;
    b /= vs;
    step /= vs; /* NaN stays NaN */
  }
  if (cli_check_nu(ctx, out->option, out->text, a, out->from_velocity) !=
      CLI_OK)
    return CLI_USAGE;
  out->a = a;
  out->b = b;
  out->step = step;
  return CLI_OK;
}

int cli_check_hopf_grid(const cli_ctx *ctx, const char *what, double lo,
                        double hi, double step) {
  double n = (hi - lo) / step + 1.0;
  if (n <= (double)ctx->params.hopf_max_points)
    return CLI_OK;
  return cli_error(ctx, CLI_USAGE,
                   "%s: the Hopf scan of nu in [%s, %s] at step %s needs %.3g "
                   "grid points, more than hopf_max_points = %ld (narrow the "
                   "range, or raise hopf_step or hopf_max_points)",
                   what, cli_n(lo).s, cli_n(hi).s, cli_n(step).s, n,
                   ctx->params.hopf_max_points);
}
