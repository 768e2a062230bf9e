/* The context of a verb, errors and the JSON error object, JSON results
 * with shortest round-trip numbers, numbers and CSV rows as text, and
 * output files written atomically. Options: cli_options.c; speeds and
 * numbers from arguments: cli_args.c. */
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
  ctx->rep = calloc(1, sizeof *ctx->rep);
  cylstab_params_default(&ctx->params);
}

/* ---- errors and notes ---- */

int cli_error(const cli_ctx *ctx, int code, const char *fmt, ...) {
  char msg[sizeof ctx->rep->err_msg];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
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

int cli_finish(cli_ctx *ctx, int rc) {
  if (rc == CLI_STOP)
    rc = CLI_OK;
  if (ctx->finished)
    return rc;
  ctx->finished = 1;
  cli_report *r = ctx->rep;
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
    cli_json_error_write(stdout,
                         r != NULL && r->err_code != 0 ? r->err_msg : generic,
                         rc);
  }
  fflush(stdout);
  free(ctx->sets);
  ctx->sets = NULL;
  free(ctx->rep);
  ctx->rep = NULL;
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
  fputs(txt, f);
  fputc('\n', f);
  cJSON_free(txt);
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

int cli_parse_y0(const cli_ctx *ctx, const char *arg,
                 double y0[CYLSTAB_NSTATE]) {
  for (int k = 0; k < CYLSTAB_NSTATE; k++)
    y0[k] = k == CYLSTAB_BETA ? 0.01 : 0.0;
  if (arg == NULL)
    return CLI_OK;
  return cli_parse_vector(ctx, "--y0", arg, CYLSTAB_NSTATE, y0);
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

/* ---- output files ---- */

int cli_check_out(const cli_ctx *ctx, const char *path) {
  if (path == NULL)
    return cli_error(ctx, CLI_USAGE, "--out FILE.csv is required");
  if (*path == '\0')
    return cli_error(ctx, CLI_USAGE, "--out: a file name is required");
  if (ctx->json && strcmp(path, "-") == 0)
    return cli_error(ctx, CLI_USAGE,
                     "--out -: with --json standard output carries the JSON; "
                     "give the CSV a file name");
  return CLI_OK;
}

int cli_out_open(const cli_ctx *ctx, const char *path, cli_out *out) {
  memset(out, 0, sizeof *out);
  if (path == NULL || *path == '\0')
    return cli_error(ctx, CLI_USAGE, "--out: a file name is required");
  if (strcmp(path, "-") == 0) {
    if (ctx->json)
      return cli_check_out(ctx, path);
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
