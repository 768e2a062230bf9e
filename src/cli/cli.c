/* The context of a verb, errors and the JSON error object, JSON results
 * with shortest round-trip numbers, numbers and CSV rows as text, and
 * output files written atomically. Options: cli_options.c; speeds and
 * numbers from arguments: cli_args.c. */
/* Linux's signals that POSIX does not name (SIGSTKFLT, SIGIO), for the
 * cleanup of temporaries on every signal that ends the process. */
#define _DEFAULT_SOURCE
#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The reason of a failed write to standard output seen before the end
 * (cli_json_write), for cli_close_stdout's message; 0 if none. */
static int stdout_errno;
/* a failed write on standard output already reported (by cli_out_commit
 * for --out -): cli_close_stdout does not report it a second time */
static int stdout_reported;

/* The verb run by cli_embed_run on this thread, or NULL (the tool): what
 * it would print goes into it instead (each thread of the program that
 * embeds the tool runs its own verb). */
static _Thread_local cli_embed *embedded;

void cli_embed_begin(cli_embed *e) { embedded = e; }
void cli_embed_end(void) { embedded = NULL; }

int cli_embedded(void) { return embedded != NULL; }

const volatile sig_atomic_t *cli_embed_cancel(void) {
  return embedded != NULL ? embedded->cancel : NULL;
}

void cli_init(cli_ctx *ctx, const char *verb, int argc) {
  memset(ctx, 0, sizeof *ctx);
  ctx->verb = verb;
  ctx->sets = calloc((size_t)(argc > 0 ? argc : 1), sizeof *ctx->sets);
  ctx->rep = calloc(1, sizeof *ctx->rep);
  cylstab_params_default(&ctx->params);
}

/* ---- errors and notes ---- */

/* Control bytes (below 0x20, and 0x7f) of s rewritten as \xNN in place,
 * cut to fit cap: a message quotes what the user gave (a value, a cell of
 * a file, a file name), and raw escape sequences must not reach the
 * terminal, nor a newline split the one-line message. */
void cli_escape_controls(char *s, size_t cap) {
  char out[2048];
  size_t n = 0;
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p < 0x20 || *p == 0x7f) {
      if (n + 5 >= sizeof out || n + 5 >= cap)
        break;
      snprintf(out + n, sizeof out - n, "\\x%02x", *p);
      n += 4;
    } else {
      if (n + 2 >= sizeof out || n + 2 >= cap)
        break;
      out[n++] = (char)*p;
    }
  }
  out[n] = '\0';
  memcpy(s, out, n + 1);
}

int cli_error(const cli_ctx *ctx, int code, const char *fmt, ...) {
  char msg[sizeof ctx->rep->err_msg];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  cli_escape_controls(msg, sizeof msg);
  if (embedded == NULL)
    fprintf(stderr, "cylstab: %s: %s\n", ctx->verb, msg);
  if (code != CLI_OK && ctx->rep != NULL && ctx->rep->err_code == 0) {
    ctx->rep->err_code = code;
    memcpy(ctx->rep->err_msg, msg, sizeof msg);
  }
  return code;
}

void cli_note(const cli_ctx *ctx, const char *fmt, ...) {
  if (ctx->rep == NULL)
    return;
  char *notes = ctx->rep->notes;
  size_t cap = sizeof ctx->rep->notes, pos = strlen(notes);
  int k = snprintf(notes + pos, cap - pos, "cylstab: %s: note: ", ctx->verb);
  if (k < 0 || (size_t)k >= cap - pos) {
    notes[pos] = '\0'; /* no room: the note is dropped whole */
    return;
  }
  va_list ap;
  va_start(ap, fmt);
  int m = vsnprintf(notes + pos + (size_t)k, cap - pos - (size_t)k, fmt, ap);
  va_end(ap);
  if (m < 0 || (size_t)m + 1 >= cap - pos - (size_t)k) {
    notes[pos] = '\0';
    return;
  }
  cli_escape_controls(notes + pos + (size_t)k, cap - pos - (size_t)k - 1);
  strcat(notes, "\n");
}

int cli_lib_error(const cli_ctx *ctx, int status, const cylstab_diag *diag) {
  int code = status == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL;
  if (diag != NULL && diag->message[0] != '\0')
    return cli_error(ctx, code, "%s", diag->message);
  return cli_error(ctx, code, "%s", cylstab_strerror(status));
}

void cli_json_error_write(FILE *f, const char *message, int code) {
  fputs("{\"error\": \"", f);
  for (const unsigned char *p = (const unsigned char *)message; *p; p++) {
    if (*p == '"' || *p == '\\')
      fprintf(f, "\\%c", *p);
    else if (*p == '\n')
      fputs("\\n", f);
    else if (*p == '\t')
      fputs("\\t", f);
    else if (*p < 0x20 || *p == 0x7f)
      fprintf(f, "\\u%04x", *p);
    else
      fputc(*p, f);
  }
  fprintf(f, "\", \"exit\": %d}\n", code);
}

static void free_ctx(cli_ctx *ctx) {
  free(ctx->sets);
  ctx->sets = NULL;
  free(ctx->rep);
  ctx->rep = NULL;
}

/* cli_finish for cli_embed_run: the outcome into the embedder's record,
 * nothing printed. */
static int embed_finish(cli_ctx *ctx, int rc) {
  cli_embed *e = embedded;
  cli_report *r = ctx->rep;
  if (r != NULL && rc != CLI_USAGE)
    snprintf(e->notes, sizeof e->notes, "%s", r->notes);
  if (r != NULL && r->result != NULL) {
    cJSON *j = r->result;
    r->result = NULL;
    if (rc != CLI_OK)
      cJSON_Delete(j);
    else {
      char *txt = NULL;
      size_t len = 0;
      FILE *f = open_memstream(&txt, &len);
      int bad = f == NULL || cli_json_write(j, f) != 0;
      if (f == NULL)
        cJSON_Delete(j);
      if (f != NULL && fclose(f) != 0)
        bad = 1;
      if (bad) {
        free(txt);
        txt = NULL;
        rc = cli_error(ctx, CLI_FAIL, "out of memory (printing the JSON)");
      }
      e->json = txt;
    }
  }
  e->code = rc;
  if (rc != CLI_OK) {
    if (r != NULL && r->err_code != 0)
      snprintf(e->message, sizeof e->message, "%s", r->err_msg);
    else
      snprintf(e->message, sizeof e->message, "failed (exit code %d)", rc);
    free(e->json);
    e->json = NULL;
  }
  free_ctx(ctx);
  return rc;
}

int cli_finish(cli_ctx *ctx, int rc) {
  if (rc == CLI_STOP)
    rc = CLI_OK;
  if (ctx->finished)
    return rc;
  ctx->finished = 1;
  cli_report *r = ctx->rep;
  if (embedded != NULL)
    return embed_finish(ctx, rc);
  if (r != NULL && rc != CLI_USAGE && r->notes[0] != '\0')
    fputs(r->notes, stderr);
  if (r != NULL && r->result != NULL) {
    cJSON *j = r->result;
    r->result = NULL;
    if (rc != CLI_OK)
      cJSON_Delete(j);
    else if (cli_json_write(j, stdout) != 0)
      rc = cli_error(ctx, CLI_FAIL, "out of memory (printing the JSON)");
  }
  if (rc != CLI_OK && ctx->json) {
    char generic[64];
    snprintf(generic, sizeof generic, "failed (exit code %d)", rc);
    cli_json_error_write(
        stdout, r != NULL && r->err_code != 0 ? r->err_msg : generic, rc);
  }
  /* a failure here is reported by cli_close_stdout, with its reason */
  errno = 0;
  if (fflush(stdout) != 0 && stdout_errno == 0)
    stdout_errno = errno != 0 ? errno : EIO;
  free_ctx(ctx);
  return rc;
}

void cli_free(cli_ctx *ctx) {
  cli_finish(ctx, ctx->rep != NULL ? ctx->rep->err_code : CLI_OK);
}

/* ---- JSON ---- */

/* Every number below node into a raw item with the shortest text that
 * reads back to it (null for NaN and infinities), in place: the key and
 * the position are kept. Returns -1 when out of memory. */
static int shortest_numbers(cJSON *node) {
  for (cJSON *it = node->child; it != NULL; it = it->next) {
    if (cJSON_IsNumber(it)) {
      int keep = it->type & cJSON_StringIsConst;
      if (!isfinite(it->valuedouble)) {
        it->type = cJSON_NULL | keep;
        continue;
      }
      cli_num n = cli_n(it->valuedouble);
      size_t len = strlen(n.s) + 1;
      char *txt = cJSON_malloc(len);
      if (txt == NULL)
        return -1;
      memcpy(txt, n.s, len);
      it->valuestring = txt;
      it->type = cJSON_Raw | keep;
    } else if ((cJSON_IsArray(it) || cJSON_IsObject(it)) &&
               shortest_numbers(it) != 0)
      return -1;
  }
  return 0;
}

int cli_json_write(cJSON *j, FILE *f) {
  if (j == NULL)
    return -1;
  char *txt = NULL;
  if (cJSON_IsNumber(j)) { /* a bare number: wrap it to reuse the pass */
    cJSON *box = cJSON_CreateArray();
    if (box == NULL) {
      cJSON_Delete(j);
      return -1;
    }
    cJSON_AddItemToArray(box, j);
    int st = shortest_numbers(box);
    txt = st == 0 ? cJSON_Print(box->child) : NULL;
    cJSON_Delete(box);
  } else {
    txt = shortest_numbers(j) == 0 ? cJSON_Print(j) : NULL;
    cJSON_Delete(j);
  }
  if (txt == NULL)
    return -1;
  errno = 0;
  int bad = fputs(txt, f) == EOF || fputc('\n', f) == EOF;
  cJSON_free(txt);
  /* a write larger than the buffer fails here, not at the final flush:
   * keep the reason for cli_close_stdout, which reports it */
  if (bad && f == stdout)
    stdout_errno = errno != 0 ? errno : EIO;
  return 0;
}

int cli_print_json(const cli_ctx *ctx, cJSON *j) {
  if (j == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory (building the JSON)");
  if (ctx->rep == NULL) { /* no report: print now */
    if (cli_json_write(j, stdout) != 0)
      return cli_error(ctx, CLI_FAIL, "out of memory (printing the JSON)");
    return CLI_OK;
  }
  cJSON_Delete(ctx->rep->result);
  ctx->rep->result = j;
  return CLI_OK;
}

/* ---- numbers and CSV rows ---- */

cli_num cli_n(double v) {
  cli_num n;
  if (isnan(v))
    strcpy(n.s, "nan");
  else if (isinf(v))
    strcpy(n.s, v > 0 ? "inf" : "-inf");
  else
    cylstab_format_double(v, n.s, sizeof n.s);
  return n;
}

void cli_csv_begin(cli_csv *c, FILE *f) {
  c->f = f;
  c->col = 0;
}

static void csv_sep(cli_csv *c) {
  if (c->col++ > 0)
    fputc(',', c->f);
}

void cli_csv_num(cli_csv *c, double v) {
  csv_sep(c);
  fputs(cli_n(v).s, c->f);
}

void cli_csv_int(cli_csv *c, long v) {
  csv_sep(c);
  fprintf(c->f, "%ld", v);
}

void cli_csv_str(cli_csv *c, const char *s) {
  csv_sep(c);
  fputs(s != NULL ? s : "", c->f);
}

void cli_csv_end(cli_csv *c) {
  fputc('\n', c->f);
  c->col = 0;
}

/* ---- the verb's set-up ---- */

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

int cli_parse_start(const cli_ctx *ctx, const char *y0_arg,
                    const char *euler_arg, cli_start *out) {
  cylstab_model_start_default((cylstab_model_kind)ctx->params.model, &out->s);
  out->option = NULL;
  if (y0_arg != NULL && euler_arg != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--y0 and --y0-euler do not go together (the state, or "
                     "the Euler angles and rates)");
  if (y0_arg == NULL && euler_arg == NULL)
    return CLI_OK;
  out->option = y0_arg != NULL ? "--y0" : "--y0-euler";
  out->s.euler = euler_arg != NULL;
  return cli_parse_vector(ctx, out->option, y0_arg != NULL ? y0_arg : euler_arg,
                          CYLSTAB_NSTATE, out->s.q);
}

int cli_start_state(const cli_ctx *ctx, const cylstab_model *model, double nu,
                    const cli_start *st, double y[CYLSTAB_NSTATE]) {
  int s = cylstab_model_start_state(model, nu, &st->s, y);
  if (s == CYLSTAB_OK)
    return CLI_OK;
  char q[256];
  size_t len = 0;
  for (int k = 0; k < CYLSTAB_NSTATE && len < sizeof q; k++)
    len += (size_t)snprintf(q + len, sizeof q - len, "%s%s", k ? "," : "",
                            cli_n(st->s.q[k]).s);
  return cli_error(ctx, st->option != NULL ? CLI_USAGE : CLI_FAIL,
                   "%s %s: no state of the %s model at nu = %s (%s: cos theta "
                   "= 0, or the sideslip undefined)",
                   st->option != NULL ? st->option : "the default start", q,
                   cylstab_model_kind_name(model->kind), cli_n(nu).s,
                   cylstab_strerror(s));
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

/* ---- output files ------------------------------------------------------
 *
 * A regular file is written under a temporary name beside the file it
 * replaces (the end of its chain of symbolic links, so that a link stays a
 * link) and renamed over it when complete; it keeps the mode (and, where
 * the system allows, the owner) of the file it replaces. A character
 * device or a FIFO (/dev/null, /dev/stdout, a named pipe) is written
 * through. Anything else (a directory, a block device, a socket) is
 * refused, and so is a file that is one of the verb's inputs.
 *
 * A temporary being written is listed in a table that a signal handler
 * (every signal whose default action ends the process: fatal_signals)
 * and an atexit handler read, so that an interrupted run leaves the final name
 * as it was (the previous file or nothing) and no temporary behind. The table
 * is the one mutable global of the tool: a signal handler has no other way to
 * know what to remove. */

/* Temporaries written at once (a verb writes one or two). */
#define CLI_OUT_MAX_PENDING 8
/* Symbolic links followed before giving up (the kernel's own limit). */
#define CLI_OUT_MAX_LINKS 40

static char pending_tmp[CLI_OUT_MAX_PENDING][PATH_MAX];
static volatile sig_atomic_t pending_armed[CLI_OUT_MAX_PENDING];
static int cleanup_installed;

static void remove_pending(void) {
  for (int i = 0; i < CLI_OUT_MAX_PENDING; i++)
    if (pending_armed[i]) {
      unlink(pending_tmp[i]); /* async-signal-safe */
      pending_armed[i] = 0;
    }
}

static void on_fatal_signal(int sig) {
  remove_pending();
  /* SA_RESETHAND restored the default action: die of the same signal */
  raise(sig);
}

/* The signals whose default action ends the process (POSIX's "T" and
 * "A" signals, Linux's own among them, and the real-time ones), but
 * SIGKILL, which no handler catches: a run ended by any of them leaves
 * no temporary. The first CLI_CLASSIC_SIGNALS are taken over from any
 * handler but SIG_IGN (as always); the others only from the default
 * action, so that a handler of a sanitizer (ASan's SIGSEGV) or of a
 * runtime (MPI's) is not replaced. The faults come last (*n_faults of
 * them): they are not blocked. Returns the count. */
#define CLI_CLASSIC_SIGNALS 6
static size_t fatal_signals(int *sigs, size_t cap, size_t *n_faults) {
  static const int plain[] = {
    SIGINT,
    SIGTERM,
    SIGHUP,
    SIGPIPE,
    SIGQUIT,
    SIGXFSZ, /* classic */
    SIGALRM,
    SIGUSR1,
    SIGUSR2,
    SIGVTALRM,
    SIGPROF,
    SIGXCPU,
#if defined(SIGPOLL)
    SIGPOLL,
#elif defined(SIGIO)
    SIGIO,
#endif
#ifdef SIGSTKFLT
    SIGSTKFLT,
#endif
#ifdef SIGPWR
    SIGPWR,
#endif
  };
  static const int faults[] = {SIGABRT, SIGBUS, SIGFPE, SIGILL,
                               SIGSEGV, SIGSYS, SIGTRAP};
  size_t n = 0;
  for (size_t i = 0; i < sizeof plain / sizeof plain[0] && n < cap; i++)
    sigs[n++] = plain[i];
  for (int s = SIGRTMIN; s <= SIGRTMAX && n < cap; s++)
    sigs[n++] = s;
  for (size_t i = 0; i < sizeof faults / sizeof faults[0] && n < cap; i++)
    sigs[n++] = faults[i];
  *n_faults = sizeof faults / sizeof faults[0];
  return n;
}

/* Room for every signal number of fatal_signals. */
#define CLI_MAX_SIGNALS 128

static void install_cleanup(void) {
  if (cleanup_installed)
    return;
  cleanup_installed = 1;
  atexit(remove_pending);
  int sigs[CLI_MAX_SIGNALS];
  size_t n_faults, n = fatal_signals(sigs, CLI_MAX_SIGNALS, &n_faults);
  for (size_t i = 0; i < n; i++) {
    struct sigaction old, sa;
    /* a signal the caller ignores (nohup) stays ignored; another's
     * handler stays, but on the classic ones */
    if (sigaction(sigs[i], NULL, &old) != 0 || old.sa_handler == SIG_IGN ||
        (i >= CLI_CLASSIC_SIGNALS &&
         ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL)))
      continue;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = (int)SA_RESETHAND; /* 0x80000000 in an int field */
    sigaction(sigs[i], &sa, NULL);
  }
}

/* The signals of install_cleanup, for blocking them around the creation
 * of a temporary and its entry in the table (the faults apart: blocking
 * a fault the process causes is undefined). */
static void fatal_signal_set(sigset_t *set) {
  int sigs[CLI_MAX_SIGNALS];
  size_t n_faults, n = fatal_signals(sigs, CLI_MAX_SIGNALS, &n_faults);
  sigemptyset(set);
  for (size_t i = 0; i + n_faults < n; i++)
    sigaddset(set, sigs[i]);
}

/* path with its chain of symbolic links followed to the name it ends at,
 * which need not exist (a dangling link names the file to create). NULL
 * with errno set on a loop (ELOOP), a name too long, or out of memory. */
static char *follow_links(const char *path) {
  char *cur = strdup(path);
  for (int hop = 0; cur != NULL; hop++) {
    struct stat st;
    if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
      return cur;
    char link[PATH_MAX];
    ssize_t n = hop < CLI_OUT_MAX_LINKS ? readlink(cur, link, sizeof link - 1)
                                        : (errno = ELOOP, -1);
    if (n < 0 || (size_t)n >= sizeof link - 1) {
      if (n >= 0)
        errno = ENAMETOOLONG;
      free(cur);
      return NULL;
    }
    link[n] = '\0';
    const char *slash = strrchr(cur, '/');
    size_t dir_len = link[0] == '/' || slash == NULL
                         ? 0
                         : (size_t)(slash - cur) + 1; /* keeps the '/' */
    char *next = malloc(dir_len + (size_t)n + 1);
    if (next != NULL) {
      memcpy(next, cur, dir_len);
      memcpy(next + dir_len, link, (size_t)n + 1);
    }
    free(cur);
    cur = next;
  }
  return NULL;
}

static const char *file_kind(mode_t m) {
  if (S_ISDIR(m))
    return "a directory";
  if (S_ISBLK(m))
    return "a block device";
  if (S_ISSOCK(m))
    return "a socket";
  return "not a regular file";
}

void cli_note_input(cli_ctx *ctx, const char *option, const char *path) {
  if (path == NULL || ctx->n_inputs >= CLI_MAX_INPUTS)
    return;
  ctx->inputs[ctx->n_inputs].option = option;
  ctx->inputs[ctx->n_inputs].path = path;
  ctx->n_inputs++;
}

/* CLI_USAGE (printed) when the regular file st is one of ctx's inputs. */
static int refuse_input(const cli_ctx *ctx, const char *path,
                        const struct stat *st) {
  const char *opt[CLI_MAX_INPUTS + 1], *in[CLI_MAX_INPUTS + 1];
  size_t n = 0;
  if (ctx->params_file != NULL) {
    opt[n] = "--params";
    in[n++] = ctx->params_file;
  }
  for (size_t i = 0; i < ctx->n_inputs; i++) {
    opt[n] = ctx->inputs[i].option;
    in[n++] = ctx->inputs[i].path;
  }
  for (size_t i = 0; i < n; i++) {
    struct stat si;
    if (stat(in[i], &si) == 0 && si.st_dev == st->st_dev &&
        si.st_ino == st->st_ino)
      return cli_error(ctx, CLI_USAGE,
                       "the output %s is the same file as %s %s (it would "
                       "be overwritten): write the output elsewhere",
                       path, opt[i], in[i]);
  }
  return CLI_OK;
}

/* What --out path names. CLI_OUT_STDOUT: "-" or a name of our own
 * standard output; CLI_OUT_DIRECT: a character device or a FIFO;
 * CLI_OUT_FILE: a regular file, or nothing yet (*exists = 0); -1: refused
 * (printed; a directory, a block device, a socket, an input of the verb, a
 * loop of links). */
enum { CLI_OUT_STDOUT, CLI_OUT_DIRECT, CLI_OUT_FILE };

static int out_kind(const cli_ctx *ctx, const char *opt, const char *path,
                    struct stat *st, int *exists) {
  if (path == NULL) {
    cli_error(ctx, CLI_USAGE, "%s FILE.csv is required", opt);
    return -1;
  }
  if (*path == '\0') {
    cli_error(ctx, CLI_USAGE, "%s: a file name is required", opt);
    return -1;
  }
  if (ctx->json && strcmp(path, "-") == 0) {
    cli_error(ctx, CLI_USAGE,
              "%s -: with --json standard output carries the JSON; give "
              "the CSV a file name",
              opt);
    return -1;
  }
  struct stat so;
  *exists = stat(path, st) == 0;
  int e = errno;
  if (strcmp(path, "-") == 0 ||
      (*exists && fstat(STDOUT_FILENO, &so) == 0 && so.st_dev == st->st_dev &&
       so.st_ino == st->st_ino && !S_ISDIR(st->st_mode)))
    return CLI_OUT_STDOUT; /* write to it in order with the rest */
  if (!*exists && e == ELOOP) {
    cli_error(ctx, CLI_USAGE, "%s %s: %s", opt, path, strerror(e));
    return -1;
  }
  if (*exists && (S_ISCHR(st->st_mode) || S_ISFIFO(st->st_mode)))
    return CLI_OUT_DIRECT;
  if (*exists && !S_ISREG(st->st_mode)) {
    cli_error(ctx, CLI_USAGE,
              "%s %s: %s (accepted: a regular file, a character device "
              "such as /dev/null, a FIFO, or '-')",
              opt, path, file_kind(st->st_mode));
    return -1;
  }
  if (*exists && refuse_input(ctx, path, st) != CLI_OK)
    return -1;
  return CLI_OUT_FILE;
}

int cli_check_out_as(const cli_ctx *ctx, const char *option, const char *path) {
  struct stat st;
  int exists;
  return out_kind(ctx, option, path, &st, &exists) < 0 ? CLI_USAGE : CLI_OK;
}

int cli_check_out(const cli_ctx *ctx, const char *path) {
  return cli_check_out_as(ctx, "--out", path);
}

/* The new file's mode: the replaced file's (st) and, if allowed, its
 * owner; 0666 less the umask for a new one (st NULL). */
static void set_mode(int fd, const struct stat *st) {
  if (st != NULL) {
    /* failing to give the file away is normal for a non-root user
     * (rename's own semantics) */
    fchmod(fd, st->st_mode & 07777);
    if ((st->st_uid != geteuid() || st->st_gid != getegid()) &&
        fchown(fd, st->st_uid, st->st_gid) != 0)
      fchmod(fd, st->st_mode & 0777);
  } else {
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
  }
}

/* A regular file's temporary for cli_embed_run: its own name (out->tmp
 * malloc'd, out->slot 0), no signal handler and no entry in the table of
 * the tool's process: the embedding program owns the signals, and a
 * failure removes the temporary (cli_out_abort). */
static int open_embedded(const cli_ctx *ctx, const char *path,
                         const struct stat *st, size_t len, cli_out *out) {
  if (len > PATH_MAX || (out->tmp = malloc(len)) == NULL) {
    cli_out_abort(out);
    return cli_error(ctx, CLI_USAGE, "--out %s: %s", path,
                     len > PATH_MAX ? "the name is too long" : "out of memory");
  }
  snprintf(out->tmp, len, "%s.tmp.XXXXXX", out->target);
  int fd = mkstemp(out->tmp);
  if (fd < 0) {
    int e = errno;
    free(out->tmp);
    out->tmp = NULL;
    cli_out_abort(out);
    return cli_error(ctx, CLI_USAGE, "--out %s: cannot create the file: %s",
                     path, strerror(e));
  }
  set_mode(fd, st);
  out->f = fdopen(fd, "w");
  if (out->f == NULL) {
    close(fd);
    cli_out_abort(out);
    return cli_error(ctx, CLI_FAIL, "--out %s: fdopen failed", path);
  }
  return CLI_OK;
}

int cli_out_is_file(const cli_ctx *ctx, const char *path) {
  struct stat st;
  int exists;
  return out_kind(ctx, "--out", path, &st, &exists) == CLI_OUT_FILE;
}

int cli_out_open(const cli_ctx *ctx, const char *path, cli_out *out) {
  return cli_out_open_as(ctx, "--out", path, out);
}

int cli_out_open_as(const cli_ctx *ctx, const char *opt, const char *path,
                    cli_out *out) {
  memset(out, 0, sizeof *out);
  out->option = opt;
  struct stat st;
  int exists, kind = out_kind(ctx, opt, path, &st, &exists);
  if (kind < 0)
    return CLI_USAGE;
  if (kind == CLI_OUT_STDOUT) {
    out->f = stdout;
    out->is_stdout = 1;
    return CLI_OK;
  }
  if (kind == CLI_OUT_DIRECT) {
    /* write through (the kernel follows the links, /proc/self/fd too) */
    int fd = open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0 || (out->f = fdopen(fd, "w")) == NULL) {
      int e = errno;
      if (fd >= 0)
        close(fd);
      return cli_error(ctx, CLI_USAGE, "%s %s: cannot open: %s", opt, path,
                       strerror(e));
    }
    out->path = strdup(path);
    if (out->path == NULL) {
      cli_out_abort(out);
      return cli_error(ctx, CLI_FAIL, "out of memory");
    }
    out->direct = 1;
    return CLI_OK;
  }
  out->path = strdup(path);
  out->target = follow_links(path);
  if (out->path == NULL || out->target == NULL) {
    int e = errno;
    cli_out_abort(out);
    return cli_error(ctx, CLI_USAGE, "%s %s: %s", opt, path, strerror(e));
  }
  size_t len = strlen(out->target) + sizeof ".tmp.XXXXXX";
  if (embedded != NULL)
    return open_embedded(ctx, path, exists ? &st : NULL, len, out);
  int slot = 0;
  while (slot < CLI_OUT_MAX_PENDING && pending_armed[slot])
    slot++;
  if (len > PATH_MAX || slot == CLI_OUT_MAX_PENDING) {
    cli_out_abort(out);
    return cli_error(ctx, CLI_USAGE, "%s %s: %s", opt, path,
                     len > PATH_MAX ? "the name is too long"
                                    : "too many output files at once");
  }
  install_cleanup();
  /* no signal between the creation of the temporary and its entry */
  sigset_t block, old;
  fatal_signal_set(&block);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  snprintf(pending_tmp[slot], PATH_MAX, "%s.tmp.XXXXXX", out->target);
  int fd = mkstemp(pending_tmp[slot]);
  int e = errno;
  if (fd >= 0)
    pending_armed[slot] = 1;
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (fd < 0) {
    cli_out_abort(out);
    return cli_error(ctx, CLI_USAGE, "%s %s: cannot create the file: %s", opt,
                     path, strerror(e));
  }
  out->slot = slot + 1;
  out->tmp = pending_tmp[slot];
  set_mode(fd, exists ? &st : NULL);
  out->f = fdopen(fd, "w");
  if (out->f == NULL) {
    close(fd);
    cli_out_abort(out);
    return cli_error(ctx, CLI_FAIL, "%s %s: fdopen failed", opt, path);
  }
  return CLI_OK;
}

/* fflush and ferror of f: 0, or the errno of the failure (EIO when the
 * stream only remembers that an earlier write failed). */
static int stream_error(FILE *f) {
  errno = 0;
  int bad = fflush(f) != 0;
  int e = errno;
  bad |= ferror(f) != 0;
  return bad ? (e != 0 ? e : EIO) : 0;
}

/* The option that named out's file, for messages. */
static const char *out_option(const cli_out *out) {
  return out->option != NULL ? out->option : "--out";
}

int cli_out_commit(const cli_ctx *ctx, cli_out *out) {
  if (out->is_stdout) {
    int e = stream_error(stdout);
    if (e != 0) {
      stdout_reported = 1;
      return cli_error(ctx, CLI_FAIL, "%s -: writing failed: %s",
                       out_option(out), strerror(e));
    }
    return CLI_OK;
  }
  int e = stream_error(out->f);
  /* the data on the disk before the name: a crash after the rename must
   * not leave an empty file (fsync is refused by some special files) */
  if (e == 0 && !out->direct && fsync(fileno(out->f)) != 0 && errno != EINVAL)
    e = errno;
  if (fclose(out->f) != 0 && e == 0)
    e = errno;
  out->f = NULL;
  if (e == 0 && !out->direct && rename(out->tmp, out->target) != 0)
    e = errno;
  if (e != 0) {
    int rc = cli_error(ctx, CLI_FAIL, "%s %s: writing failed: %s",
                       out_option(out), out->path, strerror(e));
    cli_out_abort(out);
    return rc;
  }
  if (out->slot > 0)
    pending_armed[out->slot - 1] = 0; /* renamed: nothing left to remove */
  else
    free(out->tmp); /* cli_embed_run's own name (NULL otherwise) */
  free(out->path);
  free(out->target);
  memset(out, 0, sizeof *out);
  return CLI_OK;
}

int cli_out_fail(const cli_ctx *ctx, cli_out *out) {
  int e = out->f != NULL ? stream_error(out->f) : 0;
  if (out->is_stdout)
    stdout_reported = 1;
  int rc = cli_error(ctx, CLI_FAIL, "%s %s: writing failed: %s",
                     out_option(out), out->path != NULL ? out->path : "-",
                     strerror(e != 0 ? e : EIO));
  cli_out_abort(out);
  return rc;
}

void cli_out_abort(cli_out *out) {
  if (out->f != NULL && !out->is_stdout)
    fclose(out->f);
  if (out->slot > 0 && pending_armed[out->slot - 1]) {
    unlink(out->tmp);
    pending_armed[out->slot - 1] = 0;
  } else if (out->slot == 0 && out->tmp != NULL) {
    unlink(out->tmp); /* cli_embed_run's own name */
    free(out->tmp);
  }
  free(out->path);
  free(out->target);
  memset(out, 0, sizeof *out);
}

int cli_close_stdout(const char *verb, int rc) {
  int e = stream_error(stdout);
  if (fclose(stdout) != 0 && e == 0)
    e = errno;
  if (e == 0 && stdout_errno == 0)
    return rc;
  if (stdout_reported)
    return rc != CLI_OK ? rc : CLI_FAIL;
  /* the reason seen at the failed write, when the stream only remembers
   * that one failed */
  if (stdout_errno != 0 && (e == 0 || e == EIO))
    e = stdout_errno;
  fprintf(stderr, "cylstab: %s: writing failed: %s (standard output)\n", verb,
          strerror(e));
  return rc != CLI_OK ? rc : CLI_FAIL;
}

int cli_stderr_is_tty(void) {
  return embedded == NULL && isatty(STDERR_FILENO);
}

/* word, in single quotes unless it is made of characters the shell takes
 * as they are */
static size_t shell_word(const char *w, char *buf, size_t len) {
  int plain = *w != '\0';
  for (const char *c = w; *c != '\0'; c++)
    if (!(isalnum((unsigned char)*c) || strchr("_./=:,+-@%", *c) != NULL))
      plain = 0;
  if (plain)
    return (size_t)snprintf(buf, len, " %s", w);
  size_t pos = (size_t)snprintf(buf, len, " '");
  for (const char *c = w; *c != '\0' && pos + 5 < len; c++)
    pos += (size_t)(*c == '\'' ? snprintf(buf + pos, len - pos, "'\\''")
                               : snprintf(buf + pos, len - pos, "%c", *c));
  if (pos + 1 < len)
    pos += (size_t)snprintf(buf + pos, len - pos, "'");
  return pos;
}

void cli_followup(const cli_ctx *ctx, const char *verb, const char *rest,
                  char *buf, size_t len) {
  size_t pos = (size_t)snprintf(buf, len, "cylstab %s", verb);
  if (ctx->params_file != NULL && pos < len) {
    pos += (size_t)snprintf(buf + pos, len - pos, " --params");
    if (pos < len)
      pos += shell_word(ctx->params_file, buf + pos, len - pos);
  }
  for (size_t i = 0; i < ctx->n_sets && pos < len; i++) {
    pos += (size_t)snprintf(buf + pos, len - pos, " --set");
    if (pos < len)
      pos += shell_word(ctx->sets[i], buf + pos, len - pos);
  }
  if (rest != NULL && rest[0] != '\0' && pos < len)
    snprintf(buf + pos, len - pos, " %s", rest);
}

void cli_speed_option(const cli_ctx *ctx, const cylstab_speed *speed,
                      int velocity_given, char *buf, size_t len) {
  if (velocity_given)
    snprintf(buf, len, "--velocity %s%s", cli_n(speed->velocity).s,
             ctx->speed_scale ? " --speed-scale paper" : "");
  else
    snprintf(buf, len, "--nu %s", cli_n(speed->nu).s);
}
