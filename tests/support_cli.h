/* Helpers of the CLI tests that run the tool on files of their own: a
 * private temporary folder (mkdtemp), the tool run with its output
 * captured, JSON numbers and CSV cells looked up by name. */
#ifndef CYLSTAB_TESTS_SUPPORT_CLI_H
#define CYLSTAB_TESTS_SUPPORT_CLI_H

#include "support.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct support_cli {
  char dir[64];
  char out_path[128], err_path[128];
  char out[1 << 18], err[1 << 13];
  int rc;
} support_cli;

/* A fresh folder under /tmp for one test binary. */
static inline void support_cli_init(support_cli *c) {
  snprintf(c->dir, sizeof c->dir, "/tmp/cylstab_test_XXXXXX");
  assert_non_null(mkdtemp(c->dir));
  snprintf(c->out_path, sizeof c->out_path, "%s/stdout", c->dir);
  snprintf(c->err_path, sizeof c->err_path, "%s/stderr", c->dir);
}

/* path of NAME inside the folder (static buffer: use before the next call) */
static inline const char *support_cli_path(support_cli *c, const char *name) {
  static char buf[4][192];
  static int k = 0;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", c->dir, name);
  return buf[k];
}

/* Run "cylstab ARGS" (ARGS printf-style); the exit status in c->rc. */
static inline int support_cli_run(support_cli *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static inline int support_cli_run(support_cli *c, const char *fmt, ...) {
  char args[2048], cmd[2300];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  snprintf(cmd, sizeof cmd, "%s %s", support_tool(), args);
  c->rc = support_run_captured(cmd, c->out_path, c->err_path, c->out,
                               sizeof c->out, c->err, sizeof c->err);
  return c->rc;
}

static inline void support_cli_done(support_cli *c) {
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", c->dir);
  if (system(cmd) != 0)
    print_error("could not remove %s\n", c->dir);
}

/* A number of a JSON object (NaN if absent or not a number). */
static inline double support_json_num(const cJSON *j, const char *key) {
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(j, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The cell of column `col` in the first data row of CSV text whose first
 * cell reads as the number `key` (to 1e-9), copied into buf; 0 if found. */
static inline int support_csv_cell(const char *csv, double key, const char *col,
                                   char *buf, size_t len) {
  const char *nl = strchr(csv, '\n');
  if (nl == NULL)
    return -1;
  int ci = -1, i = 0;
  for (const char *p = csv; p < nl; i++) {
    const char *e = p;
    while (e < nl && *e != ',')
      e++;
    if ((size_t)(e - p) == strlen(col) && strncmp(p, col, (size_t)(e - p)) == 0)
      ci = i;
    p = e < nl ? e + 1 : nl;
  }
  if (ci < 0)
    return -1;
  for (const char *row = nl + 1; *row != '\0';) {
    const char *end = strchr(row, '\n');
    if (end == NULL)
      end = row + strlen(row);
    if (fabs(strtod(row, NULL) - key) < 1e-9) {
      const char *p = row;
      for (int k = 0; k < ci && p < end; k++) {
        p = memchr(p, ',', (size_t)(end - p));
        if (p == NULL)
          return -1;
        p++;
      }
      const char *e = p;
      while (e < end && *e != ',')
        e++;
      size_t n = (size_t)(e - p) < len - 1 ? (size_t)(e - p) : len - 1;
      memcpy(buf, p, n);
      buf[n] = '\0';
      return 0;
    }
    row = *end != '\0' ? end + 1 : end;
  }
  return -1;
}

#endif
