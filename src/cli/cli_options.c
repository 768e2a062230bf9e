/* Long options matched exactly. getopt_long accepts any unambiguous
 * prefix (`--par delta` is taken as `--params delta`), so a typo or an
 * option another verb has can silently mean something else; here a name
 * is either exactly one of the verb's options or refused, with the
 * options it could have meant (those it is a prefix of, and those within
 * a small edit distance). */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

/* The common options; their index in the table built below. */
enum {
  COMMON_PARAMS,
  COMMON_SET,
  COMMON_HELP,
  COMMON_JSON,
  N_COMMON,
  COMMON_SPEED_SCALE = N_COMMON /* only for verbs that take a velocity */
};

/* The help of --speed-scale, printed after a verb's help when the verb
 * takes a velocity. */
static const char speed_scale_help[] =
    "\n  --speed-scale S   how --velocity (m/s) becomes nu: model (the "
    "default),\n"
    "                    v = nu sqrt(g l) of the parameters (3.2247 m/s at\n"
    "                    l = 1.06 m); paper, nu = v / 3.114 m/s, the scale of "
    "the\n"
    "                    paper's figures (7.1 m/s = 2.28, 8.1 m/s = 2.6); a "
    "speed\n"
    "                    in m/s is reported as given, a file's velocity_ms "
    "column\n"
    "                    stays nu sqrt(g l)\n";

typedef struct opt_entry {
  const char *name;
  int takes_value;
  int common;         /* COMMON_* or -1 */
  const cli_opt *opt; /* the verb's option, or NULL */
} opt_entry;

/* Levenshtein distance of a[0..la) and b[0..lb), capped at 9 (names are
 * short; only small distances matter). */
static size_t edit_distance(const char *a, size_t la, const char *b,
                            size_t lb) {
  size_t row[64];
  if (la >= 63 || lb >= 63)
    return 9;
  for (size_t j = 0; j <= lb; j++)
    row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t up = row[j];
      size_t best = diag + (a[i - 1] != b[j - 1]);
      if (up + 1 < best)
        best = up + 1;
      if (row[j - 1] + 1 < best)
        best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[lb] < 9 ? row[lb] : 9;
}

/* "did you mean --a, --b or --c?" for the name (len characters) into buf,
 * or "" when nothing is close. */
static void suggestions(const char *name, size_t len, const opt_entry *tab,
                        size_t n, char *buf, size_t cap) {
  const opt_entry *hit[8];
  size_t nh = 0;
  /* options the name abbreviates first, then near misses */
  for (int pass = 0; pass < 2; pass++)
    for (size_t i = 0; i < n && nh < 8; i++) {
      const char *o = tab[i].name;
      size_t lo = strlen(o);
      int dup = 0;
      for (size_t k = 0; k < nh; k++)
        dup |= strcmp(hit[k]->name, o) == 0;
      if (dup)
        continue;
      int close;
      if (pass == 0)
        close = len > 0 && len < lo && strncmp(o, name, len) == 0;
      else {
        size_t d = edit_distance(name, len, o, lo);
        close = len >= 3 && d <= (len >= 6 ? 2u : 1u);
      }
      if (close)
        hit[nh++] = &tab[i];
    }
  buf[0] = '\0';
  if (nh == 0)
    return;
  size_t pos = (size_t)snprintf(buf, cap, "did you mean ");
  for (size_t k = 0; k < nh && pos < cap; k++)
    pos += (size_t)snprintf(buf + pos, cap - pos, "%s--%s",
                            k == 0        ? ""
                            : k + 1 == nh ? " or "
                                          : ", ",
                            hit[k]->name);
  if (pos < cap)
    snprintf(buf + pos, cap - pos, "?");
}

/* The entries with exactly this name (a verb may list "json" beside the
 * common one). */
static size_t find_exact(const char *name, size_t len, const opt_entry *tab,
                         size_t n, const opt_entry *found[2]) {
  size_t k = 0;
  for (size_t i = 0; i < n && k < 2; i++)
    if (strlen(tab[i].name) == len && strncmp(tab[i].name, name, len) == 0)
      found[k++] = &tab[i];
  return k;
}

static void apply(cli_ctx *ctx, const opt_entry *e, const char *value) {
  if (e->opt != NULL) {
    if (e->opt->flag != NULL)
      *e->opt->flag = 1;
    else if (e->opt->list != NULL)
      e->opt->list[(*e->opt->n_list)++] = value;
    else
      *e->opt->arg = value;
    return;
  }
  switch (e->common) {
  case COMMON_PARAMS:
    ctx->params_file = value;
    break;
  case COMMON_SET:
    if (ctx->sets != NULL)
      ctx->sets[ctx->n_sets++] = value;
    break;
  case COMMON_HELP:
    ctx->want_help = 1;
    break;
  case COMMON_JSON:
    ctx->json = 1;
    break;
  case COMMON_SPEED_SCALE:
    ctx->speed_scale_arg = value;
    break;
  default:
    break;
  }
}

/* One pass over the arguments. With report = 0 nothing is stored or
 * printed and problems are stepped over: it only tells whether --json is
 * among the options, so that an error met before --json in argv is still
 * reported as JSON. With report = 1 options are stored and the first
 * problem is reported. Returns CLI_OK or CLI_USAGE. */
static int scan(cli_ctx *ctx, int argc, char **argv, const opt_entry *tab,
                size_t n, int report, int *json) {
  const char *see = ctx->verb;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--") == 0) {
      if (report && i + 1 < argc)
        return cli_error(ctx, CLI_USAGE, "unexpected argument '%s'",
                         argv[i + 1]);
      break;
    }
    if (a[0] != '-' || a[1] == '\0') {
      if (!report)
        continue;
      return cli_error(ctx, CLI_USAGE, "unexpected argument '%s'", a);
    }
    if (a[1] != '-') { /* a short option: the verbs have none */
      if (!report)
        continue;
      const opt_entry *f[2];
      if (find_exact(a + 1, strlen(a + 1), tab, n, f) > 0)
        return cli_error(ctx, CLI_USAGE,
                         "unknown option %s: did you mean --%s? (see "
                         "`cylstab %s --help`)",
                         a, f[0]->name, see);
      return cli_error(ctx, CLI_USAGE,
                       "unknown option %s (see `cylstab %s --help`)", a, see);
    }
    const char *name = a + 2, *eq = strchr(name, '=');
    size_t len = eq != NULL ? (size_t)(eq - name) : strlen(name);
    const opt_entry *found[2];
    size_t nf = find_exact(name, len, tab, n, found);
    if (nf == 0) {
      if (!report)
        continue;
      char hint[512];
      suggestions(name, len, tab, n, hint, sizeof hint);
      return cli_error(ctx, CLI_USAGE,
                       "unknown option --%.*s%s%s (long options are matched "
                       "exactly; see `cylstab %s --help`)",
                       (int)len, name, hint[0] ? ": " : "", hint, see);
    }
    const char *value = NULL;
    if (found[0]->takes_value) {
      if (eq != NULL)
        value = eq + 1;
      else if (i + 1 < argc)
        value = argv[++i];
      else if (!report)
        break;
      else
        return cli_error(ctx, CLI_USAGE,
                         "option --%s needs a value (see `cylstab %s --help`)",
                         found[0]->name, see);
    } else if (eq != NULL) {
      if (!report)
        continue;
      return cli_error(ctx, CLI_USAGE,
                       "option --%s takes no value (got '%s'; see `cylstab "
                       "%s --help`)",
                       found[0]->name, a, see);
    }
    for (size_t k = 0; k < nf; k++) {
      if (found[k]->common == COMMON_JSON)
        *json = 1;
      const cli_opt *o = found[k]->opt;
      if (report && o != NULL && o->list != NULL && *o->n_list >= o->max_list)
        return cli_error(ctx, CLI_USAGE, "--%s given more than %zu times",
                         o->name, o->max_list);
      if (report)
        apply(ctx, found[k], value);
    }
  }
  return CLI_OK;
}

int cli_parse_options(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
                      const char *help, int *rc) {
  size_t n_verb = 0;
  while (opts != NULL && opts[n_verb].name != NULL)
    n_verb++;
  int velocity = 0;
  for (size_t i = 0; i < n_verb; i++)
    velocity |= strncmp(opts[i].name, "velocity", 8) == 0;
  opt_entry *tab = calloc(N_COMMON + 1 + n_verb, sizeof *tab);
  if (tab == NULL) {
    *rc = cli_error(ctx, CLI_FAIL, "out of memory");
    return 1;
  }
  tab[COMMON_PARAMS] = (opt_entry){"params", 1, COMMON_PARAMS, NULL};
  tab[COMMON_SET] = (opt_entry){"set", 1, COMMON_SET, NULL};
  tab[COMMON_HELP] = (opt_entry){"help", 0, COMMON_HELP, NULL};
  tab[COMMON_JSON] = (opt_entry){"json", 0, COMMON_JSON, NULL};
  for (size_t i = 0; i < n_verb; i++)
    tab[N_COMMON + i] =
        (opt_entry){opts[i].name, opts[i].flag == NULL, -1, &opts[i]};
  size_t n = N_COMMON + n_verb;
  if (velocity)
    tab[n++] = (opt_entry){"speed-scale", 1, COMMON_SPEED_SCALE, NULL};
  /* first pass: is --json among the options (before any error)? */
  int json = 0;
  (void)scan(ctx, argc, argv, tab, n, 0, &json);
  ctx->json = json;
  *rc = scan(ctx, argc, argv, tab, n, 1, &json);
  free(tab);
  if (*rc != CLI_OK)
    return 1;
  if (ctx->want_help) {
    fputs(help, stdout);
    if (velocity)
      fputs(speed_scale_help, stdout);
    *rc = CLI_OK;
    return 1;
  }
  if (ctx->speed_scale_arg != NULL) {
    if (strcmp(ctx->speed_scale_arg, "paper") == 0)
      ctx->speed_scale = 1;
    else if (strcmp(ctx->speed_scale_arg, "model") == 0)
      ctx->speed_scale = 0;
    else {
      *rc = cli_error(ctx, CLI_USAGE,
                      "--speed-scale '%s': accepted: model (v = nu sqrt(g "
                      "l), the default), paper (nu = v / %g m/s)",
                      ctx->speed_scale_arg, CLI_PAPER_V_SCALE);
      return 1;
    }
  }
  return 0;
}

int cli_parse(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
              const char *help, int *rc) {
  if (cli_parse_options(ctx, argc, argv, opts, help, rc))
    return 1;
  return (*rc = cli_load_params(ctx)) != CLI_OK;
}

int cli_parse_status(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
                     const char *help) {
  int rc = CLI_OK;
  if (cli_parse(ctx, argc, argv, opts, help, &rc))
    return rc == CLI_OK ? CLI_STOP : rc;
  return CLI_OK;
}
