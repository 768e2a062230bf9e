/* The classify verb's CSV reader (series_csv.h). */
#include "series_csv.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char *const cli_series_csv_names[CSV_N_COLS] = {
    "tau", "t_s", "gamma", "beta", "dgamma", "dbeta", "theta"};

void cli_series_csv_free(cli_series_csv *r) {
  for (int c = 0; c < CSV_N_COLS; c++) {
    free(r->v[c]);
    r->v[c] = NULL;
  }
  r->n = r->cap = 0;
}

/* One line of f into *buf (grown as needed, NUL-terminated, without its
 * end): 1, 0 at the end of the file, -1 with *why set on a NUL byte or a
 * line past CLI_CSV_MAX_LINE, -2 when out of memory. LF, CR LF and CR end
 * a line. */
static int read_line(FILE *f, char **buf, size_t *cap, size_t *len,
                     const char **why) {
  size_t n = 0;
  int c, any = 0;
  while ((c = getc(f)) != EOF) {
    any = 1;
    if (c == '\n')
      break;
    if (c == '\r') {
      int d = getc(f);
      if (d != '\n' && d != EOF)
        ungetc(d, f);
      break;
    }
    if (c == '\0') {
      *why = "a NUL byte: not a text file";
      return -1;
    }
    if (n + 1 >= *cap) {
      if (*cap >= CLI_CSV_MAX_LINE) {
        *why = "line longer than CLI_CSV_MAX_LINE = 1 MiB";
        return -1;
      }
      size_t nc = *cap ? 2 * *cap : 256;
      if (nc > CLI_CSV_MAX_LINE)
        nc = CLI_CSV_MAX_LINE;
      char *b = realloc(*buf, nc);
      if (b == NULL)
        return -2;
      *buf = b;
      *cap = nc;
    }
    (*buf)[n++] = (char)c;
  }
  if (!any)
    return 0;
  if (*buf == NULL) { /* an empty first line */
    *buf = malloc(1);
    if (*buf == NULL)
      return -2;
    *cap = 1;
  }
  (*buf)[n] = '\0';
  *len = n;
  return 1;
}

/* The field starting at p (up to the next comma or the end), spaces and
 * tabs trimmed, as [*s, *s + *m); returns the position after it (at the
 * comma or the end). */
static const char *next_field(const char *p, const char **s, size_t *m) {
  const char *end = strchr(p, ',');
  if (end == NULL)
    end = p + strlen(p);
  while (p < end && (*p == ' ' || *p == '\t'))
    p++;
  const char *q = end;
  while (q > p && (q[-1] == ' ' || q[-1] == '\t'))
    q--;
  *s = p;
  *m = (size_t)(q - p);
  return end;
}

/* Room for one more row in the columns the header has. */
static int grow(cli_series_csv *r) {
  if (r->n < r->cap)
    return 0;
  size_t cap = r->cap ? 2 * r->cap : 4096;
  for (int c = 0; c < CSV_N_COLS; c++) {
    if (r->idx[c] < 0)
      continue;
    double *b = realloc(r->v[c], cap * sizeof *b);
    if (b == NULL)
      return -1;
    r->v[c] = b;
  }
  r->cap = cap;
  return 0;
}

static int read_header(const cli_ctx *ctx, const char *name, char *line,
                       cli_series_csv *r) {
  for (int c = 0; c < CSV_N_COLS; c++)
    r->idx[c] = -1;
  /* a spreadsheet's UTF-8 byte order mark before the first name */
  const char *p = strncmp(line, "\xEF\xBB\xBF", 3) == 0 ? line + 3 : line;
  for (long k = 0;; k++) {
    const char *s;
    size_t m;
    p = next_field(p, &s, &m);
    for (int c = 0; c < CSV_N_COLS; c++)
      if (r->idx[c] < 0 && strlen(cli_series_csv_names[c]) == m &&
          memcmp(s, cli_series_csv_names[c], m) == 0)
        r->idx[c] = k;
    if (*p == '\0')
      break;
    p++;
  }
  if (r->idx[CSV_COL_TAU] < 0 && r->idx[CSV_COL_TS] < 0)
    return cli_error(ctx, CLI_USAGE,
                     "--in %s: no time column (need 'tau' or 't_s' in the "
                     "header)",
                     name);
  if (r->idx[CSV_COL_GAMMA] < 0 || r->idx[CSV_COL_BETA] < 0)
    return cli_error(ctx, CLI_USAGE,
                     "--in %s: no '%s' column in the header (need gamma and "
                     "beta, rad)",
                     name, r->idx[CSV_COL_GAMMA] < 0 ? "gamma" : "beta");
  return CLI_OK;
}

/* One data row: every field walked once, the ones the header named parsed
 * into row r->n. */
static int read_row(const cli_ctx *ctx, const char *name, long lineno,
                    const char *line, cli_series_csv *r) {
  long last = -1;
  for (int c = 0; c < CSV_N_COLS; c++)
    if (r->idx[c] > last)
      last = r->idx[c];
  int got[CSV_N_COLS] = {0};
  const char *p = line;
  for (long k = 0; k <= last; k++) {
    const char *s;
    size_t m;
    p = next_field(p, &s, &m);
    for (int c = 0; c < CSV_N_COLS; c++) {
      if (r->idx[c] != k)
        continue;
      char cell[128];
      if (m >= sizeof cell)
        m = sizeof cell - 1; /* too long for a number: refused below */
      memcpy(cell, s, m);
      cell[m] = '\0';
      char where[256];
      snprintf(where, sizeof where, "%.200s:%ld: column '%s'", name, lineno,
               cli_series_csv_names[c]);
      if (cli_parse_double(ctx, where, cell, &r->v[c][r->n]) != CLI_OK)
        return CLI_USAGE;
      got[c] = 1;
    }
    if (*p == '\0')
      break;
    p++;
  }
  for (int c = 0; c < CSV_N_COLS; c++)
    if (r->idx[c] >= 0 && !got[c])
      return cli_error(ctx, CLI_USAGE, "%s:%ld: no '%s' field (line too short)",
                       name, lineno, cli_series_csv_names[c]);
  return CLI_OK;
}

int cli_series_csv_read(const cli_ctx *ctx, const char *name, FILE *f,
                        long max_rows, cli_series_csv *r) {
  memset(r, 0, sizeof *r);
  struct stat st;
  if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode))
    return cli_error(ctx, CLI_USAGE,
                     "--in %s: is a directory (need a CSV "
                     "file)",
                     name);
  char *line = NULL;
  size_t cap = 0, len = 0;
  const char *why = "";
  long lineno = 1;
  int got = read_line(f, &line, &cap, &len, &why), rc = CLI_OK;
  if (got == 0 && !ferror(f))
    rc = cli_error(ctx, CLI_USAGE, "--in %s: empty file (need a header)", name);
  else if (got > 0)
    rc = read_header(ctx, name, line, r);
  while (rc == CLI_OK && got > 0) {
    lineno++; /* the line being read */
    if ((got = read_line(f, &line, &cap, &len, &why)) <= 0)
      break;
    if (strspn(line, " \t") == len)
      continue; /* blank line */
    if ((long)r->n >= max_rows) {
      rc = cli_error(ctx, CLI_USAGE,
                     "%s:%ld: more than series_max_rows = %ld rows (raise "
                     "series_max_rows to read it)",
                     name, lineno, max_rows);
      break;
    }
    if (grow(r) != 0) {
      got = -2;
      break;
    }
    if ((rc = read_row(ctx, name, lineno, line, r)) == CLI_OK)
      r->n++;
  }
  if (rc == CLI_OK && got == -1)
    rc = cli_error(ctx, CLI_USAGE, "%s:%ld: %s", name, lineno, why);
  else if (rc == CLI_OK && got == -2)
    rc = cli_error(ctx, CLI_FAIL, "out of memory (%zu rows)", r->n);
  else if (rc == CLI_OK && ferror(f))
    rc = cli_error(ctx, CLI_USAGE, "--in %s: read error: %s", name,
                   strerror(errno));
  free(line);
  return rc;
}
