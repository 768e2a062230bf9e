/* Shared pieces of the command-line tool. They carry the convention every
 * verb follows, so that a verb gets it by using them:
 *
 *  - options: long options matched exactly (no abbreviation); an unknown
 *    or abbreviated one is refused (exit 2) naming the options it could
 *    have meant. The common options --params, --set, --help and --json
 *    come with every verb (cli_parse_options).
 *  - errors: cli_error / cli_lib_error write "cylstab: <verb>: <message>"
 *    on stderr and return the exit code (0 ok, 1 solver failure, 2 bad
 *    input). With --json the first failure is also the only thing on
 *    standard output: {"error": "<message>", "exit": N} (cli_finish).
 *  - JSON results: cli_print_json holds the object; cli_finish prints it
 *    (every number in the shortest form that reads back to the same
 *    double, NaN and infinities as null) unless the verb failed.
 *  - numbers in text and CSV: cli_n (the shortest round-trip text) and the
 *    cli_csv_* row writer ("nan" for a number that does not apply).
 *  - speeds: --nu X | --velocity V (cli_resolve_speed) and ranges --nu
 *    A:B[:STEP] | --velocity A:B[:STEP] (cli_resolve_speed_range); a speed
 *    given in m/s is converted with v = nu sqrt(g l) of the parameter set
 *    and a note on stderr gives the nu it becomes and the nu of the
 *    paper's scale v / 3.114 m/s.
 *  - output files are written under a temporary name and renamed when
 *    complete (cli_out_*).
 *
 * A verb is three functions: parse (options into an arguments struct),
 * run (one call into the library), print; its entry point is
 *
 *   int cli_cmd_x(int argc, char **argv) {
 *     cli_ctx ctx;
 *     cli_init(&ctx, "x", argc);
 *     x_args a; x_result r = {0};
 *     int rc = x_parse(&ctx, argc, argv, &a);  // CLI_STOP after --help
 *     if (rc == CLI_OK) rc = x_run(&ctx, &a, &r);
 *     if (rc == CLI_OK) rc = x_print(&ctx, &a, &r);
 *     x_result_free(&r);
 *     return cli_finish(&ctx, rc);
 *   }
 */
#ifndef CYLSTAB_CLI_H
#define CYLSTAB_CLI_H

#include "cylstab/core/errors.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"
#include "cylstab/cylinder/params.h"

#include <cjson/cJSON.h>
#include <signal.h>
#include <stdio.h>

/* Exit codes. CLI_STOP is not one: a parse function returns it when the
 * verb should stop with exit code 0 (--help printed); cli_finish maps it
 * to CLI_OK. */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2, CLI_STOP = -1 };

#define CLI_COMMON_HELP                                                        \
  "  --params FILE     parameter file (INI; every key with its default in\n"   \
  "                    share/cylstab/default.ini where cylstab is "            \
  "installed)\n"                                                               \
  "  --set KEY=VALUE   override one parameter (repeatable), e.g. delta=120\n"  \
  "  --json            the result as JSON on standard output; a failure as\n"  \
  "                    {\"error\": \"<message>\", \"exit\": N} (and the "      \
  "usual\n"                                                                    \
  "                    line on standard error), nothing else on stdout\n"      \
  "  --help            this text\n"                                            \
  "Long options are matched exactly (no abbreviations).\n"

/* What a verb reports, kept apart from the context so that functions
 * given a const cli_ctx can still record a failure. */
typedef struct cli_report {
  int err_code;       /* the first failure's exit code (0: none) */
  char err_msg[1024]; /* its message (without "cylstab: <verb>: ") */
  cJSON *result;      /* held by cli_print_json, printed by cli_finish */
  char notes[2048];   /* speed conversions, printed by cli_finish */
} cli_report;

/* Input files besides --params that an output must not overwrite. */
#define CLI_MAX_INPUTS 4

typedef struct cli_ctx {
  const char *verb;
  const char *params_file;
  const char **sets;
  size_t n_sets;
  cylstab_params params;
  int want_help;
  int json; /* --json was given */
  /* --speed-scale (verbs that take a velocity): 0 model, v = nu sqrt(g l)
   * (the default); 1 paper, nu = v / CLI_PAPER_V_SCALE */
  const char *speed_scale_arg;
  int speed_scale;
  cli_report *rep;
  int finished;
  struct {
    const char *option, *path;
  } inputs[CLI_MAX_INPUTS]; /* cli_note_input */
  size_t n_inputs;
} cli_ctx;

/* argc: the verb's argument count (room for the --set overrides). */
void cli_init(cli_ctx *ctx, const char *verb, int argc);

/* The end of a verb: with rc != 0 and --json, the error object on
 * standard output (the first failure's message, "exit" = rc); with rc ==
 * 0 the held JSON result. The notes go to stderr unless the input was bad
 * (rc = 2). Frees ctx. Returns the exit code (CLI_STOP -> CLI_OK; CLI_FAIL
 * if printing the result failed). Calling it again does nothing. */
int cli_finish(cli_ctx *ctx, int rc);

/* cli_finish with the exit code of the first failure reported (for verbs
 * that end with cli_free(&ctx); return rc;). */
void cli_free(cli_ctx *ctx);

/* One option of a verb, for cli_parse: its long name and where it goes:
 * CLI_ARG (takes a value) stores the value in *arg, CLI_FLAG (no value)
 * sets *flag to 1, CLI_LIST (takes a value, repeatable) appends the value
 * to list[*n_list], at most max_list times (one more is refused). A verb's
 * table ends with CLI_OPTS_END; the common options (--params, --set,
 * --help, --json) need not be listed (a verb that lists "json" as a flag
 * gets it set as well as ctx->json). Values are given as "--name VALUE" or
 * "--name=VALUE"; a repeated option keeps its last value (but --set and a
 * CLI_LIST, which accumulate). */
typedef struct cli_opt {
  const char *name;
  const char **arg;
  int *flag;
  const char **list;
  size_t *n_list;
  size_t max_list;
} cli_opt;

#define CLI_ARG(name, var)                                                     \
  { (name), (var), NULL, NULL, NULL, 0 }
#define CLI_FLAG(name, var)                                                    \
  { (name), NULL, (var), NULL, NULL, 0 }
#define CLI_LIST(name, list, n_list, max_list)                                 \
  { (name), NULL, NULL, (list), (n_list), (max_list) }
#define CLI_OPTS_END                                                           \
  { NULL, NULL, NULL, NULL, NULL, 0 }

/* The option loop of a verb: exact matching of the common options and
 * opts; an unknown or abbreviated option, a missing value, a value given
 * to a flag or a positional argument is refused (*rc = 2). With --help the
 * help text is printed (*rc = 0). Returns 1 when the verb should stop
 * there (*rc set), 0 to go on. */
int cli_parse_options(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
                      const char *help, int *rc);

/* cli_parse_options, then cli_load_params. Returns 1 when the verb should
 * stop there (*rc set), 0 to go on. */
int cli_parse(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
              const char *help, int *rc);

/* cli_parse as a parse function's status: CLI_OK to go on, CLI_STOP after
 * --help, or the error's exit code. */
int cli_parse_status(cli_ctx *ctx, int argc, char **argv, const cli_opt *opts,
                     const char *help);

/* --model FILE: the plugin at path loaded into *out (close with
 * cylstab_plugin_close) and every --set NAME=V naming one of its
 * parameters applied to it and taken out of ctx's list (the rest are for
 * cli_load_params). A plugin that cannot be loaded, lacks the symbol or
 * describes itself inconsistently, or a bad value: CLI_USAGE, the message
 * naming the file and the reason. */
struct cylstab_plugin_model; /* cylstab/core/plugin.h */
int cli_plugin_load(cli_ctx *ctx, const char *path,
                    struct cylstab_plugin_model **out);
/* 1 when --model (or --model=FILE) is among a verb's arguments. */
int cli_wants_model(int argc, char **argv);

/* cylstab_model_init from ctx->params; prints the error. Returns a CLI
 * exit code. */
int cli_model_init(const cli_ctx *ctx, cylstab_model *model);

/* "MESSAGE" (e.g. "--out FILE.csv is required") and CLI_USAGE when arg is
 * NULL, CLI_OK otherwise. */
int cli_require(const cli_ctx *ctx, const char *arg, const char *message);

/* The start of a motion on the command line: --y0 LIST (the state),
 * --y0-euler LIST (the body's Euler angles and rates theta, theta', gamma,
 * gamma', psi, psi', converted to the state at each speed it starts, by
 * cylstab_model_from_euler), or neither: the default start of the model
 * ctx->params selects (cylstab_model_start_default). option is the option
 * given ("--y0", "--y0-euler") or NULL. */
typedef struct cli_start {
  cylstab_model_start s;
  const char *option;
} cli_start;

/* Parse it; both options at once are refused. Prints the error and
 * returns CLI_USAGE on bad input. */
int cli_parse_start(const cli_ctx *ctx, const char *y0_arg,
                    const char *euler_arg, cli_start *out);

/* The state of the start at speed nu of model (cylstab_model_start_state);
 * a conversion with no finite state is refused naming the option (exit 2;
 * the default start: exit 1). */
int cli_start_state(const cli_ctx *ctx, const cylstab_model *model, double nu,
                    const cli_start *st, double y[CYLSTAB_NSTATE]);

/* Hand the JSON result j to ctx (it is printed by cli_finish when the verb
 * succeeds, deleted otherwise; a result held before is replaced). j NULL:
 * out of memory, CLI_FAIL with the error reported. Returns CLI_OK. */
int cli_print_json(const cli_ctx *ctx, cJSON *j);

/* Print j on f, every number in the shortest form that reads back to the
 * same double (cJSON 1.7.15 prints %.15g when that reads back within a
 * relative DBL_EPSILON, which is not exact: 0.30000000000000004 comes out
 * as 0.3; and never tries %.16g: 1/3 comes out with 17 digits). NaN and
 * infinities as null. Deletes j. Returns 0, or -1 when out of memory. */
int cli_json_write(cJSON *j, FILE *f);

/* Load the file and apply the --set overrides (file first). Prints the
 * error and returns CLI_USAGE on bad input, CLI_OK otherwise. */
int cli_load_params(cli_ctx *ctx);

/* "cylstab: <verb>: <message>" on stderr; returns code. A code other than
 * CLI_OK is a failure: the first one is kept for the JSON error object.
 * Code CLI_OK is a note (stderr only). */
int cli_error(const cli_ctx *ctx, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Control bytes (below 0x20, and 0x7f) of the string s (cap bytes of
 * room) rewritten as \xNN in place, cut to fit: what cli_error and
 * cli_note do to every message, so that input quoted in a message never
 * reaches the terminal raw. */
void cli_escape_controls(char *s, size_t cap);

/* A note kept until cli_finish (printed on stderr unless the input turns
 * out bad): "cylstab: <verb>: note: <text>". */
void cli_note(const cli_ctx *ctx, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Report a library failure: exit code 2 for CYLSTAB_ERR_INPUT, 1 otherwise. */
int cli_lib_error(const cli_ctx *ctx, int status, const cylstab_diag *diag);

/* The error object {"error": message, "exit": code} and a newline on f
 * (written without allocating). */
void cli_json_error_write(FILE *f, const char *message, int code);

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
/* --range A:B of the numeric parameter KEY (--par): both ends must be
 * values KEY accepts (as --set would); refused with "--range ARG: why"
 * (CLI_USAGE). */
int cli_check_par_range(const cli_ctx *ctx, const char *key, double a, double b,
                        const char *range_arg);
/* Comma-separated list of exactly n numbers (n <= CLI_MAX_VECTOR); an
 * empty item ("0,,0") is refused, not skipped. */
#define CLI_MAX_VECTOR 64
int cli_parse_vector(const cli_ctx *ctx, const char *name, const char *arg,
                     size_t n, double *out);
/* Comma-separated list of 1 to max numbers (max <= CLI_MAX_VECTOR), each
 * finite, in the open interval (lo, hi), increasing; *n the count. Refused
 * naming the option and the accepted range (CLI_USAGE). */
int cli_parse_increasing(const cli_ctx *ctx, const char *name, const char *arg,
                         double lo, double hi, size_t max, double *out,
                         size_t *n);

/* An output file (--out PATH), every verb's way to write one:
 * - "-" (refused with --json, whose object standard output carries), or a
 *   name of the process's own standard output (/dev/stdout, the file
 *   stdout is redirected to): written to stdout;
 * - a character device or a FIFO (/dev/null, a named pipe): written
 *   through;
 * - a regular file, new or not: written under a temporary name beside the
 *   file (after following symbolic links, so a link stays a link) and
 *   renamed over it by cli_out_commit, keeping the replaced file's mode
 *   (new files: 0666 less the umask); cli_out_abort removes it, and so do
 *   a signal whose default action ends the process (SIGINT, SIGTERM,
 *   SIGALRM, SIGUSR1, ...; not SIGKILL) and exit: the final name holds
 *   the previous file or nothing;
 * - anything else (a directory, a block device, a socket), or a file that
 *   is an input of the verb (--params, cli_note_input): refused, exit 2.
 * cli_out_commit checks every write (fflush, ferror, fclose) and fails
 * with "writing failed: REASON", exit 1, leaving no file. */
typedef struct cli_out {
  FILE *f;
  char *tmp;    /* the temporary's name (in the cleanup table), or NULL */
  char *path;   /* the name given */
  char *target; /* the name renamed over: path, its links followed */
  int is_stdout;
  int direct;         /* written through (device or FIFO) */
  int slot;           /* entry + 1 in the cleanup table, 0 = none */
  const char *option; /* the option that named it ("--out"), for messages */
} cli_out;

int cli_out_open(const cli_ctx *ctx, const char *path, cli_out *out);
/* cli_out_open for a file named by another option than --out (e.g.
 * "--rates-out", a static string): every message names that option. */
int cli_out_open_as(const cli_ctx *ctx, const char *option, const char *path,
                    cli_out *out);
int cli_out_commit(const cli_ctx *ctx, cli_out *out);
void cli_out_abort(cli_out *out);
/* A write to out failed (a writer returned CYLSTAB_ERR_IO): "--out PATH:
 * writing failed: REASON", the file removed; returns CLI_FAIL. */
int cli_out_fail(const cli_ctx *ctx, cli_out *out);

/* An input file of the verb (option is its name, e.g. "--in"): refused as
 * an --out target. path must outlive ctx (an argv string). */
void cli_note_input(cli_ctx *ctx, const char *option, const char *path);

/* At the end of the tool (main, after the verb): flush and close standard
 * output, checking every step; on failure "cylstab: VERB: writing failed:
 * REASON (standard output)" on stderr and CLI_FAIL (rc if already an
 * error), else rc. */
int cli_close_stdout(const char *verb, int rc);

/* --out PATH checked before any work: required, and not "-" with --json.
 * Prints the error and returns CLI_USAGE, or CLI_OK. */
int cli_check_out(const cli_ctx *ctx, const char *path);
/* cli_check_out for the file of another option (e.g. "--rates-out"). */
int cli_check_out_as(const cli_ctx *ctx, const char *option, const char *path);

/* --out PATH (checked by cli_check_out) is written as a regular file,
 * under a temporary name renamed over it: 1; written to standard output or
 * through a device or FIFO (nothing beside it, e.g. no journal): 0. */
int cli_out_is_file(const cli_ctx *ctx, const char *path);

/* Standard error is a terminal (for progress bars). */
int cli_stderr_is_tty(void);

/* A Hopf scan of nu over [lo, hi] at step: refused (printed, CLI_USAGE)
 * when it needs more than hopf_max_points grid points. what names the
 * argument that set the range (e.g. "--nu 24000"). */
int cli_check_hopf_grid(const cli_ctx *ctx, const char *what, double lo,
                        double hi, double step);

/* ---- numbers as text ---- */

/* The shortest decimal text that reads back to v (cylstab_format_double),
 * "nan", "inf", "-inf". Used as cli_n(x).s in a printf argument list: the
 * value lives to the end of the full expression (C11 6.2.4p8). */
typedef struct cli_num {
  char s[32];
} cli_num;
cli_num cli_n(double v);

/* A follow-up command printed for the user: "cylstab VERB", the user's
 * --params FILE and every --set KEY=VALUE (shell-quoted where needed),
 * then rest (options, as given, may be ""), into buf. So that the hint
 * asks the same question (the same parameters and speed) the user asked. */
void cli_followup(const cli_ctx *ctx, const char *verb, const char *rest,
                  char *buf, size_t len);

/* "--nu X" or "--velocity V" (X, V the shortest text that reads back to
 * the speed) as the user gave the speed, for cli_followup. */
void cli_speed_option(const cli_ctx *ctx, const cylstab_speed *speed,
                      int velocity_given, char *buf, size_t len);

/* A CSV row: fields separated by commas, numbers by cli_n ("nan" where a
 * number does not apply), names as they are (a name must hold no comma,
 * quote or line break: CSV on stdout is a header line and rows, nothing
 * else). */
typedef struct cli_csv {
  FILE *f;
  size_t col;
} cli_csv;
void cli_csv_begin(cli_csv *c, FILE *f);
void cli_csv_num(cli_csv *c, double v);
void cli_csv_int(cli_csv *c, long v);
void cli_csv_str(cli_csv *c, const char *s);
void cli_csv_end(cli_csv *c);

/* ---- speeds ---- */

/* m/s per unit of nu of the scale in effect (--speed-scale): sqrt(g l)
 * of the parameters, or CLI_PAPER_V_SCALE; the other scale's into *other
 * (may be NULL). */
double cli_v_scale(const cli_ctx *ctx, double *other);

/* The nu of the paper's own speed scale: v / 3.114 m/s (the sqrt(g l)
 * implied by its pairs 7.1 m/s = 2.28 and 8.1 m/s = 2.6; docs/model.md
 * section 4). */
#define CLI_PAPER_V_SCALE 3.114

/* --nu X | --velocity V: exactly one (required != 0) or at most one.
 * *given (when not NULL) is set to 1 when a speed was given. A velocity
 * adds the note "--velocity V m/s is nu = ... (sqrt(g l) = ... m/s); nu =
 * ... on the paper's scale v / 3.114 m/s". */
int cli_resolve_speed(const cli_ctx *ctx, const char *nu_arg,
                      const char *velocity_arg, int required,
                      cylstab_speed *out, int *given);

/* A speed nu read from option `name` (argument text arg) or, with
 * velocity != 0, from a speed in m/s converted to nu: refused unless nu >=
 * CYLSTAB_NU_MIN (cylinder/params.h says why), with one line naming the
 * option and the accepted range (in m/s too for a velocity). Every speed
 * the CLI takes, single or the ends of a range, goes through here. */
int cli_check_nu(const cli_ctx *ctx, const char *name, const char *arg,
                 double nu, int velocity);

/* A single nu given as a number (e.g. --nu0, --branch-nu0): a finite
 * number, then cli_check_nu. */
int cli_parse_nu(const cli_ctx *ctx, const char *name, const char *arg,
                 double *out);

/* cli_resolve_speed with the option names given (e.g. "--nu0",
 * "--velocity0"). */
int cli_resolve_speed_named(const cli_ctx *ctx, const char *nu_name,
                            const char *nu_arg, const char *velocity_name,
                            const char *velocity_arg, int required,
                            cylstab_speed *out, int *given);

/* A range of speeds, always in nu: from --nu A:B[:STEP], or from
 * --velocity A:B[:STEP] in m/s with A, B and STEP each divided by sqrt(g l)
 * (so the grid is the same as that of the --nu range of the converted
 * numbers, and a note gives both). */
typedef enum cli_step_rule {
  CLI_STEP_REQUIRED, /* A:B:STEP */
  CLI_STEP_OPTIONAL, /* A:B or A:B:STEP; step NAN when absent */
  CLI_STEP_REFUSED   /* A:B; why_no_step says why */
} cli_step_rule;

typedef struct cli_speed_range {
  double a, b, step; /* nu */
  int from_velocity;
  const char *option; /* "--nu" or "--velocity" (or the alias given) */
  const char *text;   /* the argument as given */
} cli_speed_range;

/* Exactly one of nu_arg, velocity_arg (the option names nu_name,
 * velocity_name). Prints the error and returns CLI_USAGE on bad input. */
int cli_resolve_speed_range(const cli_ctx *ctx, const char *nu_name,
                            const char *nu_arg, const char *velocity_name,
                            const char *velocity_arg, cli_step_rule rule,
                            const char *why_no_step, cli_speed_range *out);

/* ---- the tool inside another program (the Python package) ----
 *
 * cli_embed_run runs a verb as `cylstab VERB ARGS...` would, on the calling
 * thread, and prints nothing: no error line, no note, no progress bar, no
 * summary on standard error, no JSON on standard output. What the verb
 * would have printed is in *e: its exit code (0, 1 solver failure, 2 bad
 * input), the first failure's message (as after "cylstab: VERB: "), the
 * notes, and the JSON result of a verb run with --json. Output files are
 * written as the tool writes them (a temporary renamed over the name),
 * without the tool's signal handlers: the embedding program owns its
 * signals. When *cancel (may be NULL) becomes non-zero, a map (over the
 * speeds or a grid) stops before its next speed or row with exit code 1.
 * Threads may run verbs side by side, each its own. */
typedef struct cli_embed {
  const volatile sig_atomic_t *cancel; /* in */
  int code;                            /* out: the exit code */
  char message[1024];                  /* out: "" when code is 0 */
  char notes[2048]; /* out: "cylstab: VERB: note: ..." lines */
  char *json;       /* out: malloc'd, or NULL */
} cli_embed;

/* argv[0] is the verb's name. Returns e->code; an unknown verb is exit
 * code 2 with the tool's message. */
int cli_embed_run(int argc, char **argv, cli_embed *e);

/* What cli_embed_run does around the verb: the thread's output goes into
 * e from begin to end. */
void cli_embed_begin(cli_embed *e);
void cli_embed_end(void);

/* The calling thread runs a verb for cli_embed_run. */
int cli_embedded(void);

/* cli_embed_run's cancel flag on this thread, or NULL. */
const volatile sig_atomic_t *cli_embed_cancel(void);

#endif
