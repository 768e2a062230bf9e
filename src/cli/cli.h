/* Shared pieces of the command-line tool: option handling common to every
 * verb, error reporting with exit codes, and output files that are written
 * to a temporary name and renamed only when complete. */
#ifndef CYLSTAB_CLI_H
#define CYLSTAB_CLI_H

#include "cylstab/core/errors.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"
#include "cylstab/cylinder/params.h"

#include <cjson/cJSON.h>
#include <getopt.h>
#include <stdio.h>

/* Exit codes. */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

/* Options every verb takes; their long-option ids. */
enum {
  CLI_OPT_PARAMS = 1000,
  CLI_OPT_SET,
  CLI_OPT_HELP,
  CLI_OPT_FIRST_VERB = 1100 /* a verb's options, numbered by cli_parse */
};

#define CLI_COMMON_HELP                                                        \
  "  --params FILE     parameter file (INI; see analyses/default.ini)\n"       \
  "  --set KEY=VALUE   override one parameter (repeatable), e.g. delta=120\n"  \
  "  --help            this text\n"

typedef struct cli_ctx {
  const char *verb;
  const char *params_file;
  const char **sets;
  size_t n_sets;
  cylstab_params params;
  int want_help;
} cli_ctx;

void cli_init(cli_ctx *ctx, const char *verb, int argc);
void cli_free(cli_ctx *ctx);

/* One option of a verb, for cli_parse: its long name and where it goes:
 * CLI_ARG (required_argument) stores the value in *arg, CLI_FLAG
 * (no_argument) sets *flag to 1. A verb's table ends with CLI_OPTS_END;
 * the common options (--params, --set, --help) come first by themselves. */
typedef struct cli_opt {
  const char *name;
  const char **arg;
  int *flag;
} cli_opt;

#define CLI_ARG(name, var)                                                     \
  { (name), (var), NULL }
#define CLI_FLAG(name, var)                                                    \
  { (name), NULL, (var) }
#define CLI_OPTS_END                                                           \
  { NULL, NULL, NULL }

/* The option loop of a verb: getopt_long over the common options and
 * opts, the common ones into ctx, a bad option reported (cli_bad_option),
 * then cli_after_options. Returns 1 when the verb should stop there (*rc
 * set: the help was printed or an error), 0 to go on. */
int cli_parse_options(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
                      const char *help, int *rc);

/* cli_parse_options, then cli_load_params. Returns 1 when the verb should
 * stop there (*rc set), 0 to go on. */
int cli_parse(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
              const char *help, int *rc);

/* cylstab_model_init from ctx->params; prints the error. Returns a CLI
 * exit code. */
int cli_model_init(const cli_ctx *ctx, cylstab_model *model);

/* "MESSAGE" (e.g. "--out FILE.csv is required") and CLI_USAGE when arg is
 * NULL, CLI_OK otherwise. */
int cli_require(const cli_ctx *ctx, const char *arg, const char *message);

/* The initial state of a simulation: --y0 LIST (CYLSTAB_NSTATE numbers) when
 * arg is not NULL, else all zero but beta = 0.01. Prints the error and
 * returns CLI_USAGE on bad input. */
int cli_parse_y0(const cli_ctx *ctx, const char *arg,
                 double y0[CYLSTAB_NSTATE]);

/* Print j (NULL: out of memory) on standard output and delete it. Returns
 * CLI_OK, or CLI_FAIL with the error printed when out of memory. */
int cli_print_json(const cli_ctx *ctx, cJSON *j);

/* Load the file and apply the --set overrides (file first). Prints the
 * error and returns CLI_USAGE on bad input, CLI_OK otherwise. */
int cli_load_params(cli_ctx *ctx);

/* "cylstab: <verb>: <message>" on stderr; returns code. */
int cli_error(const cli_ctx *ctx, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Report a library failure: exit code 2 for CYLSTAB_ERR_INPUT, 1 otherwise. */
int cli_lib_error(const cli_ctx *ctx, int status, const cylstab_diag *diag);

/* Numbers from arguments: whole string, finite. Print and return CLI_USAGE
 * on failure. */
int cli_parse_double(const cli_ctx *ctx, const char *name, const char *arg,
                     double *out);
int cli_parse_positive(const cli_ctx *ctx, const char *name, const char *arg,
                       double *out);
/* "A:B" or "A:B:STEP" with A < B, both > 0 when positive != 0; step > 0.
 * *step is NAN when absent. */
int cli_parse_range(const cli_ctx *ctx, const char *name, const char *arg,
                    int positive, double *a, double *b, double *step);
/* cli_parse_range for an interval: "A:B" alone. A STEP is refused with
 * "NAME 'ARG': no_step" (no_step says why, e.g. "expected A:B (the grid is
 * --starts)"). */
int cli_parse_interval(const cli_ctx *ctx, const char *name, const char *arg,
                       int positive, double *a, double *b, const char *no_step);
/* Comma-separated list of exactly n numbers. */
int cli_parse_vector(const cli_ctx *ctx, const char *name, const char *arg,
                     size_t n, double *out);

/* An output file written under a temporary name in the same folder and
 * renamed over the final name by cli_out_commit; cli_out_abort removes it.
 * "-" means standard output. */
typedef struct cli_out {
  FILE *f;
  char *tmp;
  char *path;
  int is_stdout;
} cli_out;

int cli_out_open(const cli_ctx *ctx, const char *path, cli_out *out);
int cli_out_commit(const cli_ctx *ctx, cli_out *out);
void cli_out_abort(cli_out *out);

/* Standard error is a terminal (for progress bars). */
int cli_stderr_is_tty(void);

/* --nu X | --velocity V: exactly one (required != 0) or at most one.
 * *given (when not NULL) is set to 1 when a speed was given. */
int cli_resolve_speed(const cli_ctx *ctx, const char *nu_arg,
                      const char *velocity_arg, int required,
                      cylstab_speed *out, int *given);
#endif
