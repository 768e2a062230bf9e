/* Option handling, errors and atomic output shared by the verbs. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void cli_init(cli_ctx *ctx, const char *verb, int argc) {
  memset(ctx, 0, sizeof *ctx);
  ctx->verb = verb;
  ctx->sets = calloc((size_t)(argc > 0 ? argc : 1), sizeof *ctx->sets);
  cylstab_params_default(&ctx->params);
}

void cli_free(cli_ctx *ctx) {
  free(ctx->sets);
  ctx->sets = NULL;
}

/* Handle a common option; returns 1 if it was one, 0 if not. */
static int cli_common_option(cli_ctx *ctx, int opt, const char *arg) {
  switch (opt) {
  case CLI_OPT_PARAMS:
    ctx->params_file = arg;
    return 1;
  case CLI_OPT_SET:
    if (ctx->sets != NULL)
      ctx->sets[ctx->n_sets++] = arg;
    return 1;
  case CLI_OPT_HELP:
    ctx->want_help = 1;
    return 1;
  default:
    return 0;
  }
}

int cli_error(const cli_ctx *ctx, int code, const char *fmt, ...) {
  va_list ap;
  fprintf(stderr, "cylstab: %s: ", ctx->verb);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
  return code;
}

int cli_lib_error(const cli_ctx *ctx, int status, const cylstab_diag *diag) {
  int code = status == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL;
  if (diag != NULL && diag->message[0] != '\0')
    return cli_error(ctx, code, "%s", diag->message);
  return cli_error(ctx, code, "%s", cylstab_strerror(status));
}

/* With opterr = 0 getopt_long returns '?' for an unknown option, for a
 * known one whose value is missing and for a flag given a value
 * ("--help=1"); glibc then leaves the known option's id in optopt (our long
 * options are numbered from CLI_OPT_PARAMS up), and 0 or the character of
 * an unknown option otherwise. lo: the option table given to getopt_long,
 * to tell a flag from an option that takes a value. */
static int cli_bad_option(const cli_ctx *ctx, char **argv,
                          const struct option *lo) {
  const char *arg =
      optind > 0 && argv[optind - 1] != NULL ? argv[optind - 1] : "";
  const struct option *known = NULL;
  for (size_t i = 0; optopt >= CLI_OPT_PARAMS && lo[i].name != NULL; i++)
    if (lo[i].val == optopt)
      known = &lo[i];
  if (known != NULL && known->has_arg == no_argument)
    return cli_error(ctx, CLI_USAGE,
                     "option --%s takes no value (got '%s'; see `cylstab %s "
                     "--help`)",
                     known->name, arg, ctx->verb);
  if (known != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "option %s needs a value (see `cylstab %s --help`)", arg,
                     ctx->verb);
  return cli_error(ctx, CLI_USAGE,
                   "unknown option %s (see `cylstab %s --help`)", arg,
                   ctx->verb);
}

/* After the option loop: with --help print the verb's help on standard
 * output (*rc = 0), and refuse a stray positional argument (*rc = 2).
 * Returns 1 when the verb should stop there, 0 to go on. */
static int cli_after_options(const cli_ctx *ctx, int argc, char **argv,
                             const char *help, int *rc) {
  if (ctx->want_help) {
    fputs(help, stdout);
    *rc = CLI_OK;
    return 1;
  }
  if (optind < argc) {
    *rc = cli_error(ctx, CLI_USAGE, "unexpected argument '%s'", argv[optind]);
    return 1;
  }
  return 0;
}

int cli_parse_options(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
                      const char *help, int *rc) {
  static const struct option common[] = {
      {"params", required_argument, NULL, CLI_OPT_PARAMS},
      {"set", required_argument, NULL, CLI_OPT_SET},
      {"help", no_argument, NULL, CLI_OPT_HELP}};
  const size_t n_common = sizeof common / sizeof common[0];
  size_t n = 0;
  while (opts[n].name != NULL)
    n++;
  struct option *lo = calloc(n_common + n + 1, sizeof *lo);
  if (lo == NULL) {
    *rc = cli_error(ctx, CLI_FAIL, "out of memory");
    return 1;
  }
  memcpy(lo, common, sizeof common);
  /* the verb's options are numbered from CLI_OPT_FIRST_VERB in table order */
  for (size_t i = 0; i < n; i++)
    lo[n_common + i] = (struct option){
        opts[i].name, opts[i].flag != NULL ? no_argument : required_argument,
        NULL, CLI_OPT_FIRST_VERB + (int)i};
  int opt, stop = 0;
  opterr = 0;
  while (!stop && (opt = getopt_long(argc, argv, "", lo, NULL)) != -1) {
    if (cli_common_option(ctx, opt, optarg))
      continue;
    size_t i = (size_t)(opt - CLI_OPT_FIRST_VERB);
    if (opt < CLI_OPT_FIRST_VERB || i >= n) {
      *rc = cli_bad_option(ctx, argv, lo);
      stop = 1;
    } else if (opts[i].flag != NULL)
      *opts[i].flag = 1;
    else
      *opts[i].arg = optarg;
  }
  free(lo);
  return stop || cli_after_options(ctx, argc, argv, help, rc);
}

int cli_parse(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
              const char *help, int *rc) {
  if (cli_parse_options(ctx, argc, argv, opts, help, rc))
    return 1;
  return (*rc = cli_load_params(ctx)) != CLI_OK;
}

int cli_model_init(const cli_ctx *ctx, cylstab_model *model) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_model_init(&ctx->params, model, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  return CLI_OK;
}

int cli_require(const cli_ctx *ctx, const char *arg, const char *message) {
  if (arg == NULL)
    return cli_error(ctx, CLI_USAGE, "%s", message);
  return CLI_OK;
}

int cli_parse_y0(const cli_ctx *ctx, const char *arg,
                 double y0[CYLSTAB_NSTATE]) {
  for (int k = 0; k < CYLSTAB_NSTATE; k++)
    y0[k] = k == CYLSTAB_BETA ? 0.01 : 0.0;
  if (arg == NULL)
    return CLI_OK;
  return cli_parse_vector(ctx, "--y0", arg, CYLSTAB_NSTATE, y0);
}

int cli_print_json(const cli_ctx *ctx, cJSON *j) {
  char *txt = j != NULL ? cJSON_Print(j) : NULL;
  cJSON_Delete(j);
  if (txt == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory");
  puts(txt);
  cJSON_free(txt);
  return CLI_OK;
}

int cli_load_params(cli_ctx *ctx) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (ctx->params_file != NULL &&
      cylstab_params_load(&ctx->params, ctx->params_file, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "%s", diag.message);
  for (size_t i = 0; i < ctx->n_sets; i++)
    if (cylstab_params_assign(&ctx->params, ctx->sets[i], &diag) != CYLSTAB_OK)
      return cli_error(ctx, CLI_USAGE, "--set %s: %s", ctx->sets[i],
                       diag.message);
  if (cylstab_params_validate(&ctx->params, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "%s", diag.message);
  return CLI_OK;
}

static int to_double(const char *s, double *out) {
  char *end = NULL;
  if (s == NULL || *s == '\0')
    return -1;
  errno = 0;
  double v = strtod(s, &end);
  if (*end != '\0' || errno == ERANGE || !isfinite(v))
    return -1;
  *out = v;
  return 0;
}

int cli_parse_double(const cli_ctx *ctx, const char *name, const char *arg,
                     double *out) {
  if (to_double(arg, out) != 0)
    return cli_error(ctx, CLI_USAGE, "%s: '%s' is not a finite number", name,
                     arg != NULL ? arg : "");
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

int cli_parse_range(const cli_ctx *ctx, const char *name, const char *arg,
                    int positive, double *a, double *b, double *step) {
  char buf[256];
  if (arg == NULL || strlen(arg) >= sizeof buf)
    return cli_error(ctx, CLI_USAGE, "%s: expected A:B or A:B:STEP", name);
  strcpy(buf, arg);
  char *parts[4] = {NULL, NULL, NULL, NULL};
  size_t np = 0;
  char *save = NULL;
  for (char *tok = strtok_r(buf, ":", &save); tok != NULL && np < 4;
       tok = strtok_r(NULL, ":", &save))
    parts[np++] = tok;
  if (np < 2 || np > 3 || to_double(parts[0], a) != 0 ||
      to_double(parts[1], b) != 0 ||
      (np == 3 && to_double(parts[2], step) != 0))
    return cli_error(ctx, CLI_USAGE,
                     "%s '%s': expected A:B or A:B:STEP with finite numbers",
                     name, arg);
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
  char buf[1024];
  if (arg == NULL || strlen(arg) >= sizeof buf)
    return cli_error(ctx, CLI_USAGE, "%s: expected %zu comma-separated numbers",
                     name, n);
  strcpy(buf, arg);
  size_t k = 0;
  char *save = NULL;
  for (char *tok = strtok_r(buf, ",", &save); tok != NULL;
       tok = strtok_r(NULL, ",", &save)) {
    if (k >= n || to_double(tok, &out[k]) != 0)
      return cli_error(ctx, CLI_USAGE,
                       "%s '%s': expected %zu comma-separated finite numbers",
                       name, arg, n);
    k++;
  }
  if (k != n)
    return cli_error(ctx, CLI_USAGE,
                     "%s '%s': expected %zu comma-separated numbers, got %zu",
                     name, arg, n, k);
  return CLI_OK;
}

int cli_out_open(const cli_ctx *ctx, const char *path, cli_out *out) {
  memset(out, 0, sizeof *out);
  if (path == NULL || *path == '\0')
    return cli_error(ctx, CLI_USAGE, "--out: a file name is required");
  if (strcmp(path, "-") == 0) {
    out->f = stdout;
    out->is_stdout = 1;
    return CLI_OK;
  }
  size_t len = strlen(path) + 16;
  out->tmp = malloc(len);
  out->path = strdup(path);
  if (out->tmp == NULL || out->path == NULL) {
    cli_out_abort(out);
    return cli_error(ctx, CLI_FAIL, "out of memory");
  }
  snprintf(out->tmp, len, "%s.tmp.XXXXXX", path);
  int fd = mkstemp(out->tmp);
  if (fd < 0) {
    int e = errno;
    free(out->tmp);
    out->tmp = NULL;
    cli_out_abort(out);
    return cli_error(ctx, CLI_USAGE, "--out %s: cannot create the file: %s",
                     path, strerror(e));
  }
  fchmod(fd, 0644);
  out->f = fdopen(fd, "w");
  if (out->f == NULL) {
    close(fd);
    cli_out_abort(out);
    return cli_error(ctx, CLI_FAIL, "--out %s: fdopen failed", path);
  }
  return CLI_OK;
}

int cli_out_commit(const cli_ctx *ctx, cli_out *out) {
  if (out->is_stdout) {
    fflush(stdout);
    return CLI_OK;
  }
  int bad = ferror(out->f) != 0;
  bad |= fclose(out->f) != 0;
  out->f = NULL;
  if (bad || rename(out->tmp, out->path) != 0) {
    int e = errno;
    char *p = out->path;
    out->path = NULL;
    cli_out_abort(out);
    int rc = cli_error(ctx, CLI_FAIL, "--out %s: writing failed: %s", p,
                       strerror(e));
    free(p);
    return rc;
  }
  free(out->tmp);
  free(out->path);
  out->tmp = out->path = NULL;
  return CLI_OK;
}

void cli_out_abort(cli_out *out) {
  if (out->f != NULL && !out->is_stdout)
    fclose(out->f);
  if (out->tmp != NULL)
    unlink(out->tmp);
  free(out->tmp);
  free(out->path);
  memset(out, 0, sizeof *out);
}

int cli_stderr_is_tty(void) { return isatty(STDERR_FILENO); }

int cli_resolve_speed(const cli_ctx *ctx, const char *nu_arg,
                      const char *velocity_arg, int required,
                      cylstab_speed *out, int *given) {
  int dummy;
  if (given == NULL)
    given = &dummy;
  *given = 0;
  if (nu_arg != NULL && velocity_arg != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "give either --nu or --velocity, not both");
  if (nu_arg == NULL && velocity_arg == NULL) {
    if (required)
      return cli_error(ctx, CLI_USAGE,
                       "a flow speed is required: --nu X (dimensionless, > 0) "
                       "or --velocity V (m/s, > 0)");
    return CLI_OK;
  }
  double v;
  const char *name = nu_arg != NULL ? "--nu" : "--velocity";
  if (cli_parse_double(ctx, name, nu_arg != NULL ? nu_arg : velocity_arg, &v) !=
      CLI_OK)
    return CLI_USAGE;
  if (!(v > 0.0))
    return cli_error(ctx, CLI_USAGE,
                     "%s = %g: must be > 0 (the model is singular at nu = 0)",
                     name, v);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_params_speed(&ctx->params, nu_arg != NULL ? v : 0.0,
                                nu_arg != NULL ? 0.0 : v, out, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  *given = 1;
  return CLI_OK;
}
