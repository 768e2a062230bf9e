/* Gyroscope records (GY-521 / MPU-6050 logs): reading, processing,
 * calibration from a zero-flow swing, synthetic records. */
#include "cylstab/cylinder/record.h"
#include "cylstab/cylinder/params.h"

#include <ctype.h>
#include <errno.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static const char *const channel_names[CYLSTAB_REC_NCHAN] = {
    "t", "ax", "ay", "az", "wx", "wy", "wz"};

void cylstab_record_format_default(cylstab_record_format *f) {
  memset(f, 0, sizeof *f);
  f->n_columns = CYLSTAB_REC_NCHAN;
  for (size_t i = 0; i < CYLSTAB_REC_NCHAN; i++)
    f->columns[i] = (int)i;
  f->time_scale = 1e-3; /* the Arduino's millis() */
  f->gyro_units = CYLSTAB_GYRO_COUNTS;
  f->gyro_scale = 131.0;    /* MPU-6050 at +-250 deg/s */
  f->accel_scale = 16384.0; /* MPU-6050 at +-2 g */
  for (int k = 0; k < 3; k++) {
    f->axis_index[k] = k;
    f->axis_sign[k] = 1;
  }
  f->max_lines = 10000000; /* 47 hours at 0.017 s */
  f->header_names = 1;
}

static int lower_equal(const char *a, const char *b) {
  for (; *a != '\0' && *b != '\0'; a++, b++)
    if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
      return 0;
  return *a == *b;
}

int cylstab_record_channel_of(const char *name) {
  static const char *const times[] = {"t",       "time",   "t_ms",
                                      "time_ms", "millis", "ms",
                                      "t_s",     "time_s", "timestamp"};
  static const char *const skips[] = {"-", "tmp", "temp"};
  /* per axis: the prefix before x, y or z */
  static const char *const acc[] = {"a",     "acc", "acc_", "accel_",
                                    "accel", "a_",  "ac"};
  static const char *const gyr[] = {"w",    "g",  "gyro_", "gyro",
                                    "gyr_", "w_", "gy"};
  for (size_t i = 0; i < sizeof times / sizeof *times; i++)
    if (lower_equal(name, times[i]))
      return CYLSTAB_REC_T;
  for (size_t i = 0; i < sizeof skips / sizeof *skips; i++)
    if (lower_equal(name, skips[i]))
      return CYLSTAB_REC_SKIP;
  size_t n = strlen(name);
  if (n < 2 || n > 16)
    return -1;
  int axis = tolower((unsigned char)name[n - 1]) - 'x';
  if (axis < 0 || axis > 2)
    return -1;
  char pre[17];
  memcpy(pre, name, n - 1);
  pre[n - 1] = '\0';
  for (size_t i = 0; i < sizeof acc / sizeof *acc; i++)
    if (lower_equal(pre, acc[i]))
      return CYLSTAB_REC_AX + axis;
  for (size_t i = 0; i < sizeof gyr / sizeof *gyr; i++)
    if (lower_equal(pre, gyr[i]))
      return CYLSTAB_REC_WX + axis;
  return -1;
}

/* The next comma-separated part of the list at *p (split in place, empty
 * parts kept: "t,,ay" is three parts, the middle one empty), NULL after
 * the last. strtok_r would skip the empty part. */
static char *next_part(char **p) {
  char *part = *p;
  if (part == NULL)
    return NULL;
  char *comma = strchr(part, ',');
  if (comma != NULL)
    *comma++ = '\0';
  *p = comma;
  return part;
}

int cylstab_record_parse_columns(const char *spec, cylstab_record_format *f,
                                 cylstab_diag *diag) {
  char buf[512];
  if (spec == NULL || strlen(spec) >= sizeof buf)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "--columns: expected a list like "
                            "t,ax,ay,az,wx,wy,wz");
  strcpy(buf, spec);
  int seen[CYLSTAB_REC_NCHAN] = {0};
  size_t n = 0;
  char *rest = buf;
  for (char *tok = next_part(&rest); tok != NULL; tok = next_part(&rest)) {
    if (*tok == '\0')
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "--columns '%s': part %zu is empty (a field "
                              "not used is '-')",
                              spec, n + 1);
    if (n >= CYLSTAB_REC_MAX_COLUMNS)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "--columns: at most %d columns",
                              CYLSTAB_REC_MAX_COLUMNS);
    int c = -1;
    if (strcmp(tok, "-") == 0)
      c = CYLSTAB_REC_SKIP;
    for (int k = 0; k < CYLSTAB_REC_NCHAN && c < 0; k++)
      if (strcmp(tok, channel_names[k]) == 0)
        c = k;
    if (c < 0)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "--columns: no such column '%s' (accepted: t, "
                              "ax, ay, az, wx, wy, wz, - for a field not "
                              "used)",
                              tok);
    if (c != CYLSTAB_REC_SKIP && seen[c]++)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "--columns: '%s' given twice", tok);
    f->columns[n++] = c;
  }
  const int need[4] = {CYLSTAB_REC_T, CYLSTAB_REC_WX, CYLSTAB_REC_WY,
                       CYLSTAB_REC_WZ};
  for (int k = 0; k < 4; k++)
    if (!seen[need[k]])
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "--columns '%s': the column %s is required", spec,
                              channel_names[need[k]]);
  f->n_columns = n;
  f->header_names = 0;
  return CYLSTAB_OK;
}

int cylstab_record_parse_axes(const char *spec, cylstab_record_format *f,
                              cylstab_diag *diag) {
  char buf[64];
  if (spec == NULL || strlen(spec) >= sizeof buf)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "--axes: expected three signed axes like x,-z,y");
  strcpy(buf, spec);
  int used[3] = {0, 0, 0}, k = 0;
  char *rest = buf;
  for (char *tok = next_part(&rest); tok != NULL;
       tok = next_part(&rest), k++) {
    if (*tok == '\0')
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "--axes '%s': part %d is empty (expected "
                              "three signed axes like x,-z,y)",
                              spec, k + 1);
    int sign = 1;
    if (*tok == '-' || *tok == '+') {
      sign = *tok == '-' ? -1 : 1;
      tok++;
    }
    int idx = strcmp(tok, "x") == 0   ? 0
              : strcmp(tok, "y") == 0 ? 1
              : strcmp(tok, "z") == 0 ? 2
                                      : -1;
    if (k >= 3 || idx < 0 || used[idx]++)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "--axes '%s': expected a signed permutation of "
                              "x, y, z (e.g. x,-z,y)",
                              spec);
    f->axis_index[k] = idx;
    f->axis_sign[k] = sign;
  }
  if (k != 3)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "--axes '%s': expected three axes", spec);
  return CYLSTAB_OK;
}

void cylstab_record_free(cylstab_record *r) {
  if (r == NULL)
    return;
  free(r->t);
  free(r->w);
  free(r->acc);
  memset(r, 0, sizeof *r);
}

/* Split a line into fields at whitespace and commas; returns the count
 * (at most cap). */
static size_t split(char *line, char **fields, size_t cap) {
  size_t n = 0;
  char *p = line;
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r' || *p == '\n')
      p++;
    if (*p == '\0')
      break;
    if (n < cap)
      fields[n] = p;
    n++;
    while (*p != '\0' && *p != ' ' && *p != '\t' && *p != ',' && *p != '\r' &&
           *p != '\n')
      p++;
    if (*p != '\0')
      *p++ = '\0';
  }
  return n;
}

/* A whole field as a finite double (subnormal values included, as the
 * tool's other readers): 0, or -1 with *why. */
static int number(const char *s, double *v, const char **why) {
  return cylstab_parse_number(s, v, why);
}

/* One line of in into line (cap bytes, NUL-terminated, the newline kept;
 * a line ends at LF, CR LF or a CR alone, each kept as LF):
 * 1 and its length in *len (NUL bytes counted: strlen would stop at the
 * first), 0 at the end of the input, -1 when the line does not fit. */
static int read_line(FILE *in, char *line, size_t cap, size_t *len) {
  size_t n = 0;
  int c = EOF;
  while (n + 1 < cap && (c = getc(in)) != EOF) {
    if (c == '\r') { /* CR LF or a CR alone ends the line, as LF */
      int d = getc(in);
      if (d != '\n' && d != EOF)
        ungetc(d, in);
      c = '\n';
    }
    line[n++] = (char)c;
    if (c == '\n')
      break;
  }
  line[n] = '\0';
  *len = n;
  if (n == 0 && c == EOF)
    return 0;
  return n + 1 >= cap && c != '\n' ? -1 : 1;
}

static int grow(cylstab_record *r, size_t *cap) {
  size_t c = *cap ? *cap * 2 : 4096;
  double *t = realloc(r->t, c * sizeof *t);
  if (t != NULL)
    r->t = t;
  double *w = realloc(r->w, 3 * c * sizeof *w);
  if (w != NULL)
    r->w = w;
  double *a = realloc(r->acc, 3 * c * sizeof *a);
  if (a != NULL)
    r->acc = a;
  if (t == NULL || w == NULL || a == NULL)
    return -1;
  *cap = c;
  return 0;
}

/* The columns a header's fields name (nf of them) into f: every name a
 * channel (cylstab_record_channel_of), none twice, t, wx, wy and wz among
 * them; else an error naming the names. */
static int header_columns(char **fields, size_t nf, const char *nm,
                          size_t lineno, cylstab_record_format *f,
                          cylstab_diag *diag) {
  char unknown[256] = "", twice[256] = "";
  int seen[CYLSTAB_REC_NCHAN] = {0};
  int cols[CYLSTAB_REC_MAX_COLUMNS];
  if (nf > CYLSTAB_REC_MAX_COLUMNS)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "%s: line %zu: a header of %zu names: at most %d "
                            "columns",
                            nm, lineno, nf, CYLSTAB_REC_MAX_COLUMNS);
  for (size_t i = 0; i < nf; i++) {
    int c = cylstab_record_channel_of(fields[i]);
    cols[i] = c < 0 ? CYLSTAB_REC_SKIP : c;
    char *into = c < 0 ? unknown : NULL;
    if (c >= 0 && c != CYLSTAB_REC_SKIP && seen[c]++ == 1)
      into = twice;
    if (into != NULL) {
      size_t pos = strlen(into);
      if (pos + 48 < sizeof unknown)
        snprintf(into + pos, sizeof unknown - pos, "%s'%.40s'",
                 pos > 0 ? ", " : "", fields[i]);
    }
  }
  if (unknown[0] != '\0' || twice[0] != '\0')
    return cylstab_diag_set(
        diag, CYLSTAB_ERR_INPUT, "record", 0,
        "%s: line %zu: the header names %s%s%s%s%s (accepted: t, ax, ay, az, "
        "wx, wy, wz, case-insensitive, or the aliases time, t_ms, gx, "
        "gyro_x, acc_x, ...; --columns LIST gives the columns and skips "
        "the header)",
        nm, lineno, unknown[0] != '\0' ? "channels it does not know: " : "",
        unknown, unknown[0] != '\0' && twice[0] != '\0' ? "; " : "",
        twice[0] != '\0' ? "a channel twice: " : "", twice);
  const int need[4] = {CYLSTAB_REC_T, CYLSTAB_REC_WX, CYLSTAB_REC_WY,
                       CYLSTAB_REC_WZ};
  for (int k = 0; k < 4; k++)
    if (!seen[need[k]])
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "%s: line %zu: the header names no %s column "
                              "(t, wx, wy and wz are required; --columns "
                              "LIST gives the columns and skips the header)",
                              nm, lineno, channel_names[need[k]]);
  memcpy(f->columns, cols, nf * sizeof *cols);
  f->n_columns = nf;
  return CYLSTAB_OK;
}

/* Where each channel is among the fields (-1: absent) and whether the
 * three accelerometer channels are there. */
static void layout_of(const cylstab_record_format *f,
                      int col_of[CYLSTAB_REC_NCHAN], int *has_acc) {
  for (int k = 0; k < CYLSTAB_REC_NCHAN; k++)
    col_of[k] = -1;
  for (size_t i = 0; i < f->n_columns; i++)
    if (f->columns[i] != CYLSTAB_REC_SKIP)
      col_of[f->columns[i]] = (int)i;
  *has_acc = col_of[CYLSTAB_REC_AX] >= 0 && col_of[CYLSTAB_REC_AY] >= 0 &&
             col_of[CYLSTAB_REC_AZ] >= 0;
}

int cylstab_record_read(FILE *in, const char *name,
                        const cylstab_record_format *fmt_in,
                        cylstab_record *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  out->full_scale = NAN;
  /* the columns, a header's names may change them */
  cylstab_record_format fmt_local = *fmt_in;
  cylstab_record_format *fmt = &fmt_local;
  if (!(fmt->time_scale > 0.0) || !(fmt->gyro_scale > 0.0) ||
      !(fmt->accel_scale > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "time unit, gyro_scale and accel_scale must be > "
                            "0");
  int col_of[CYLSTAB_REC_NCHAN];
  layout_of(fmt, col_of, &out->has_acc);
  double to_rad = fmt->gyro_units == CYLSTAB_GYRO_COUNTS ? DEG / fmt->gyro_scale
                  : fmt->gyro_units == CYLSTAB_GYRO_DEG_S ? DEG
                                                          : 1.0;
  if (fmt->gyro_units == CYLSTAB_GYRO_COUNTS)
    out->full_scale = CYLSTAB_REC_COUNT_MAX * to_rad;
  /* scales whose full scale is not a normal number (gyro_scale = 1e-320:
   * every rate infinite, "sample 0 is not finite", naming no option) */
  if (fmt->gyro_units == CYLSTAB_GYRO_COUNTS && !isnormal(out->full_scale))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "--gyro-scale %g: the full scale of %d counts is "
                            "%g rad/s (accepted: a scale whose full scale is "
                            "a finite, normal number)",
                            fmt->gyro_scale, CYLSTAB_REC_COUNT_MAX,
                            out->full_scale);
  if (!isnormal(CYLSTAB_REC_COUNT_MAX / fmt->accel_scale))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "--accel-scale %g: the full scale of %d counts is "
                            "%g g (accepted: a scale whose full scale is a "
                            "finite, normal number)",
                            fmt->accel_scale, CYLSTAB_REC_COUNT_MAX,
                            CYLSTAB_REC_COUNT_MAX / fmt->accel_scale);
  char line[4096];
  char *fields[CYLSTAB_REC_MAX_COLUMNS + 1];
  size_t lineno = 0, cap = 0, data_lines = 0, skipped = 0, len;
  int st = CYLSTAB_OK, got;
  const char *nm = name != NULL ? name : "record";
  while (st == CYLSTAB_OK && (got = read_line(in, line, sizeof line, &len))) {
    lineno++;
    if (got < 0 && memchr(line, '\0', len) == NULL) {
      st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "%s: line %zu: longer than %zu characters", nm,
                            lineno, sizeof line - 2);
      break;
    }
    /* a NUL byte: not text (/dev/zero was read as endless empty lines) */
    if (memchr(line, '\0', len) != NULL) {
      st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "%s: line %zu: a NUL byte: not a text file", nm,
                            lineno);
      break;
    }
    char *p = line;
    while (isspace((unsigned char)*p))
      p++;
    if (*p == '\0' || *p == '#') {
      /* blank and comment lines are bounded like samples (an endless
       * stream of them never ended) */
      if (++skipped > fmt->max_lines) {
        st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "%s: line %zu: more than %zu blank or comment "
                              "lines (series_max_rows)",
                              nm, lineno, fmt->max_lines);
        break;
      }
      continue;
    }
    size_t nf = split(p, fields, CYLSTAB_REC_MAX_COLUMNS + 1);
    double v[CYLSTAB_REC_MAX_COLUMNS];
    const char *why = "";
    int numeric = nf >= fmt->n_columns;
    for (size_t i = 0; numeric && i < fmt->n_columns; i++)
      if (fmt->columns[i] != CYLSTAB_REC_SKIP &&
          number(fields[i], &v[i], &why) != 0)
        numeric = 0;
    if (!numeric && data_lines == 0 && out->n == 0 && lineno == 1 && nf > 0 &&
        number(fields[0], &v[0], &why) != 0) {
      /* a header line: its names give the columns unless --columns did */
      if (fmt->header_names) {
        st = header_columns(fields, nf, nm, lineno, fmt, diag);
        if (st != CYLSTAB_OK)
          break;
        layout_of(fmt, col_of, &out->has_acc);
        out->columns_from_header = 1;
      }
      continue;
    }
    data_lines++;
    if (nf < fmt->n_columns) {
      st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "%s: line %zu: %zu fields, the columns need %zu "
                            "(a missing channel)",
                            nm, lineno, nf, fmt->n_columns);
      break;
    }
    for (size_t i = 0; i < fmt->n_columns; i++)
      if (fmt->columns[i] != CYLSTAB_REC_SKIP &&
          number(fields[i], &v[i], &why) != 0) {
        st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "%s: line %zu: field %zu (%s) '%.40s': %s", nm,
                              lineno, i + 1, channel_names[fmt->columns[i]],
                              fields[i], why);
        break;
      }
    if (st != CYLSTAB_OK)
      break;
    if (out->n >= fmt->max_lines) {
      st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "%s: line %zu: more than %zu samples "
                            "(series_max_rows)",
                            nm, lineno, fmt->max_lines);
      break;
    }
    if (out->n >= cap && grow(out, &cap) != 0) {
      st = cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "record", 0,
                            "out of memory at line %zu", lineno);
      break;
    }
    size_t k = out->n;
    double t = v[col_of[CYLSTAB_REC_T]] * fmt->time_scale;
    if (k > 0 && !(t > out->t[k - 1])) {
      st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "%s: line %zu: time %g s does not increase (the "
                            "sample before: %g s)",
                            nm, lineno, t, out->t[k - 1]);
      break;
    }
    if (k == 0)
      out->first_line = lineno;
    out->t[k] = t;
    for (int s = 0; s < 3; s++) {
      double g = v[col_of[CYLSTAB_REC_WX + s]];
      double a = out->has_acc ? v[col_of[CYLSTAB_REC_AX + s]] : NAN;
      int b = fmt->axis_index[s];
      double sg = (double)fmt->axis_sign[s];
      if (fmt->gyro_units == CYLSTAB_GYRO_COUNTS &&
          (g <= CYLSTAB_REC_COUNT_MIN || g >= CYLSTAB_REC_COUNT_MAX))
        out->clipped[b]++;
      out->w[3 * k + (size_t)b] = sg * g * to_rad;
      out->acc[3 * k + (size_t)b] = sg * a / fmt->accel_scale;
    }
    out->n++;
  }
  memcpy(out->columns, fmt->columns, sizeof out->columns);
  out->n_columns = fmt->n_columns;
  if (st == CYLSTAB_OK && ferror(in))
    st = cylstab_diag_set(diag, CYLSTAB_ERR_IO, "record", 0,
                          "%s: read error after line %zu", nm, lineno);
  if (st == CYLSTAB_OK && out->n < 16)
    st =
        cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                         "%s: %zu samples (lines %zu-%zu): a record needs "
                         "at least 16",
                         nm, out->n, out->n ? out->first_line : lineno, lineno);
  if (st == CYLSTAB_OK) {
    int moves = 0;
    for (size_t i = 1; i < out->n && !moves; i++)
      for (int s = 0; s < 3; s++)
        if (out->w[3 * i + (size_t)s] != out->w[s])
          moves = 1;
    if (!moves)
      st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "%s: lines %zu-%zu: every gyroscope sample is the "
                            "same (%s): no motion recorded (a disconnected "
                            "sensor?)",
                            nm, out->first_line, lineno,
                            out->w[0] == 0.0 && out->w[1] == 0.0 &&
                                    out->w[2] == 0.0
                                ? "all zero"
                                : "constant");
  }
  if (st != CYLSTAB_OK)
    cylstab_record_free(out);
  return st;
}

void cylstab_record_opts_default(cylstab_record_opts *o) {
  memset(o, 0, sizeof *o);
  o->still_t0 = o->still_t1 = NAN;
  o->pendulum_lo = 0.8;
  o->pendulum_hi = 1.25;
  o->dt_min_s = 1.0 / 8000.0;
  o->freq_max_w0 = 10.0;
  cylstab_classify_opts_default(&o->classify);
  cylstab_spectrum_opts_default(&o->spectrum);
}

const char *cylstab_record_regime_name(int regime) {
  return regime == CYLSTAB_REGIME_UNDETERMINED
             ? "undetermined"
             : cylstab_regime_name((cylstab_regime)regime);
}

/* Centered moving average of x over p samples (p odd) into m, defined
 * for i in [p/2, n - p/2); prefix sums in work (n + 1). */
static void moving_average(const double *x, size_t n, size_t p, double *m,
                           double *work) {
  work[0] = 0.0;
  for (size_t i = 0; i < n; i++)
    work[i + 1] = work[i] + x[i];
  size_t h = p / 2;
  for (size_t i = 0; i < n; i++)
    m[i] =
        i >= h && i + h < n ? (work[i + h + 1] - work[i - h]) / (double)p : NAN;
}

/* x minus its trend, the twice-repeated moving average over one period of
 * p samples (a triangular window of two periods: zero response at the
 * period's frequency and its harmonics, and at f0 (1 +- 0.07), the
 * sidebands of the paper's beating, a response of sinc^2 < 0.005). Valid
 * on [p, n - p): the range into *lo, *hi. */
static void remove_trend(double *x, size_t n, size_t p, double *m1, double *m2,
                         double *work, size_t *lo, size_t *hi) {
  if (p % 2 == 0)
    p++;
  moving_average(x, n, p, m1, work);
  size_t h = p / 2;
  /* the second pass over the valid part of the first */
  size_t a = h, b = n - h;
  moving_average(m1 + a, b - a, p, m2 + a, work);
  *lo = a + h;
  *hi = b - h;
  for (size_t i = *lo; i < *hi; i++)
    x[i] -= m2[i];
}

/* The mean read-out interval against what the sensor and the pendulum
 * can do, with the likely fix when the time column's unit is wrong. */
static int record_check_interval(double dt, double w0, double dt_min,
                                 cylstab_diag *diag) {
  double dt_max = PI / w0;
  if (dt < dt_min)
    return cylstab_diag_set(
        diag, CYLSTAB_ERR_INPUT, "record", 0,
        "a mean read-out interval of %.3g s is shorter than the sensor can "
        "read out (the MPU-6050's fastest, %.3g s): is the time column in "
        "seconds? (--time-unit s; the default is ms)",
        dt, dt_min);
  if (dt > dt_max)
    return cylstab_diag_set(
        diag, CYLSTAB_ERR_INPUT, "record", 0,
        "a mean read-out interval of %.4g s is longer than half the "
        "pendulum period (pi/w0 = %.4g s), beyond which the swing aliases: "
        "is the time column in milliseconds? (--time-unit ms)",
        dt, dt_max);
  return CYLSTAB_OK;
}

/* The dominant lines against what a pendulum of this size does at the
 * record's speed. */
static int record_check_lines(const cylstab_rate_lines *l,
                              const cylstab_record_opts *o, double dt,
                              cylstab_diag *diag) {
  double fhi = o->freq_max_w0 * fmax(1.0, o->nu) * o->w0 / (2.0 * PI);
  double f = fmax(l->roll_freq_hz, l->yaw_freq_hz);
  if (f > fhi)
    return cylstab_diag_set(
        diag, CYLSTAB_ERR_INPUT, "record", 0,
        "the motion's line at %.4g Hz = %.3g w0 is faster than a pendulum "
        "of this length moves at nu = %.4g (at most %g max(1, nu) w0 = "
        "%.4g Hz; read-out interval %.3g s): is the time column in "
        "seconds? (--time-unit s; the default is ms)",
        f, 2.0 * PI * f / o->w0, o->nu, o->freq_max_w0, fhi, dt);
  return CYLSTAB_OK;
}

/* Fixed-point iterations of the kinematic inversion: the correction of
 * each is of the order sin(theta_eq) ~ 0.1 of the previous one's. */
#define RECORD_KINEMATIC_ITERATIONS 6

int cylstab_record_analyse(const cylstab_record *r,
                           const cylstab_record_opts *o,
                           cylstab_record_analysis *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  out->regime = CYLSTAB_REGIME_UNDETERMINED;
  out->window_regime = CYLSTAB_REGIME_UNSETTLED;
  out->needed_s = NAN;
  out->mod_period_s = NAN;
  out->full_scale = r->full_scale;
  memcpy(out->clipped, r->clipped, sizeof out->clipped);
  if (!(o->nu > 0.0) || !(o->w0 > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                            "the sideslip from eq. (8) needs the record's "
                            "speed nu > 0 (got %g)",
                            o->nu);
  size_t n = r->n;
  out->duration_s = r->t[n - 1] - r->t[0];
  out->dt_s = out->duration_s / (double)(n - 1);
  out->roll_freq_w0 = NAN;
  out->wz_residual = NAN;
  double dt = out->dt_s;
  int st = record_check_interval(dt, o->w0, o->dt_min_s, diag);
  if (st != CYLSTAB_OK)
    return st;
  /* the samples are taken as uniform at the mean interval (the Arduino's
   * read-out is); a jitter above 10% of it is refused */
  for (size_t i = 1; i < n; i++) {
    double d = r->t[i] - r->t[i - 1];
    if (fabs(d - dt) > 0.1 * dt + 1.5e-3)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "sample %zu (line %zu or later): interval %g s "
                              "against a mean of %g s: not a uniform record",
                              i, r->first_line + i, d, dt);
  }
  double *buf = malloc(6 * n * sizeof *buf);
  if (buf == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "record", 0,
                            "out of memory");
  double *wr = buf, *wy = buf + n, *tau = buf + 2 * n, *g = buf + 3 * n,
         *b = buf + 4 * n, *dg = buf + 5 * n;
  /* each channel's sample noise: its second differences, whose variance
   * is 6 sigma^2 for white noise and (w dt)^4 of a line's for the motion
   * (2e-5 at 0.5 Hz and 0.017 s) */
  for (int s = 0; s < 3; s++) {
    double sum = 0.0;
    for (size_t i = 1; i + 1 < n; i++) {
      double d2 = r->w[3 * (i + 1) + (size_t)s] -
                  2.0 * r->w[3 * i + (size_t)s] + r->w[3 * (i - 1) + (size_t)s];
      sum += d2 * d2;
    }
    out->noise[s] = sqrt(sum / (6.0 * (double)(n - 2)));
  }
  /* 1. bias */
  for (int s = 0; s < 3; s++) {
    double sum = 0.0;
    size_t cnt = 0;
    for (size_t i = 0; i < n; i++) {
      int in_still = !isnan(o->still_t0)
                         ? r->t[i] >= o->still_t0 && r->t[i] <= o->still_t1
                         : 1;
      if (in_still) {
        sum += r->w[3 * i + (size_t)s];
        cnt++;
      }
    }
    if (cnt == 0) {
      free(buf);
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                              "the still segment [%g, %g] s holds no sample "
                              "(the record spans [%g, %g] s)",
                              o->still_t0, o->still_t1, r->t[0], r->t[n - 1]);
    }
    out->bias[s] = out->mean[s] = sum / (double)cnt;
  }
  for (size_t i = 0; i < n; i++) {
    wr[i] = r->w[3 * i] - out->bias[0];
    wy[i] = r->w[3 * i + 1] - out->bias[1];
  }
  /* 6. the lines, from the bias-free rates */
  double *w3 = malloc(3 * n * sizeof *w3);
  if (w3 == NULL) {
    free(buf);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "record", 0,
                            "out of memory");
  }
  for (size_t i = 0; i < n; i++)
    for (int s = 0; s < 3; s++)
      w3[3 * i + (size_t)s] = r->w[3 * i + (size_t)s] - out->bias[s];
  st = cylstab_rate_lines_of(w3, n, dt, &o->spectrum, &out->lines, diag);
  free(w3);
  if (st == CYLSTAB_OK)
    st = record_check_lines(&out->lines, o, dt, diag);
  /* 2.-3. angles: the kinematics of eq. (2) inverted with the pitch at
   * its equilibrium theta_eq (theta' ~ 0):
   *   psi' = wy + gamma_t sin(theta),
   *   gamma_t cos(theta) = wx cos(psi) - wz sin(psi),
   * psi and gamma_t by fixed-point iteration from gamma_t = wx, each
   * integral with its trend removed (the drift); the bias of wz from the
   * still segment, else the mean of wz + gamma_t sin(psi) cos(theta) (the
   * body rate wz has a mean of its own) */
  size_t lo = 0, hi = n;
  double *gd = NULL, *m1 = NULL;
  if (st == CYLSTAB_OK) {
    gd = malloc(n * sizeof *gd);
    m1 = malloc(3 * (n + 1) * sizeof *m1);
    if (gd == NULL || m1 == NULL)
      st = cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "record", 0,
                            "out of memory");
  }
  double fr = out->lines.roll_freq_hz, fy = out->lines.yaw_freq_hz;
  size_t pr = fr > 0.0 ? (size_t)lround(1.0 / (fr * dt)) : 0;
  size_t py = fy > 0.0 ? (size_t)lround(1.0 / (fy * dt)) : 0;
  if (st == CYLSTAB_OK &&
      (pr < 3 || py < 3 || 4 * (pr > py ? pr : py) + 16 > n))
    st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "record", 0,
                          "the record (%zu samples) is too short for its "
                          "drift removal: two periods of its lines (%.4g "
                          "Hz, %.4g Hz) at each end and 16 samples",
                          n, fr, fy);
  if (st == CYLSTAB_OK) {
    double ct = cos(o->theta_eq), stt = sin(o->theta_eq);
    /* the sign of wz's gamma' sin(psi) cos(theta) term */
    double sg = o->rotation_rates ? 1.0 : -1.0;
    int still = !isnan(o->still_t0);
    double bz = out->bias[2];
    size_t l2 = 0, h2 = n;
    for (size_t i = 0; i < n; i++)
      gd[i] = wr[i];
    for (int it = 0; it < RECORD_KINEMATIC_ITERATIONS; it++) {
      double psi = 0.0;
      b[0] = 0.0;
      for (size_t i = 1; i < n; i++) {
        psi += 0.5 * dt * (wy[i] + gd[i] * stt + wy[i - 1] + gd[i - 1] * stt);
        b[i] = psi;
      }
      remove_trend(b, n, py, m1, m1 + (n + 1), m1 + 2 * (n + 1), &l2, &h2);
      if (!still) {
        double sum = 0.0;
        for (size_t i = l2; i < h2; i++)
          sum += r->w[3 * i + 2] - sg * gd[i] * sin(b[i]) * ct;
        bz = sum / (double)(h2 - l2);
      }
      for (size_t i = l2; i < h2; i++)
        gd[i] =
            (wr[i] * cos(b[i]) + sg * (r->w[3 * i + 2] - bz) * sin(b[i])) / ct;
    }
    out->bias[2] = bz;
    out->bias_model[2] = !still;
    /* how far wz follows the kinematics: the rms of what is left of it
     * beside the spread of the kinematic term (a dead channel leaves the
     * term less its mean: 1) */
    double se = 0.0, sp = 0.0, sm = 0.0, cnt = (double)(h2 - l2);
    for (size_t i = l2; i < h2; i++)
      sm += sg * gd[i] * sin(b[i]) * ct;
    sm /= cnt;
    for (size_t i = l2; i < h2; i++) {
      double pk = sg * gd[i] * sin(b[i]) * ct;
      double e = r->w[3 * i + 2] - bz - pk;
      se += e * e;
      sp += (pk - sm) * (pk - sm);
    }
    out->wz_residual = sp > 0.0 ? sqrt(se / sp) : NAN;
    double gam = 0.0;
    g[0] = 0.0;
    for (size_t i = 1; i < n; i++) {
      gam += 0.5 * dt * (gd[i] + gd[i - 1]);
      g[i] = gam;
    }
    size_t l1, h1;
    remove_trend(g, n, pr, m1, m1 + (n + 1), m1 + 2 * (n + 1), &l1, &h1);
    lo = l1 > l2 ? l1 : l2;
    hi = h1 < h2 ? h1 : h2;
  }
  free(m1);
  if (st == CYLSTAB_OK) {
    /* 4. beta = psi - gamma_t / (w0 nu) (eq. 8) */
    for (size_t i = lo; i < hi; i++) {
      b[i] = o->exact_flow_angle ? b[i] - atan(gd[i] / (o->w0 * o->nu))
                                 : b[i] - gd[i] / (o->w0 * o->nu);
      dg[i] = gd[i] / o->w0; /* gamma' in tau */
      tau[i] = (r->t[i] - r->t[0]) * o->w0;
    }
    out->analysed_s = r->t[hi - 1] - r->t[lo];
    /* 5. the window statistics over the analysed part */
    cylstab_series ser = {hi - lo, tau + lo, g + lo, b + lo,
                          dg + lo, NULL,     NULL};
    st = cylstab_classify_window(&ser, 0, hi - lo, &o->classify, &out->stats,
                                 diag);
  }
  free(gd);
  free(buf);
  if (st != CYLSTAB_OK)
    return st;
  const cylstab_classify_opts *co = &o->classify;
  cylstab_window_stats *ws = &out->stats;
  out->window_regime = (int)ws->regime;
  double span_tau = out->analysed_s * o->w0;
  double need_tau = cylstab_classify_min_span(co);
  if (ws->mod_period > 0.0)
    out->mod_period_s = ws->mod_period / o->w0;
  out->regime = (int)ws->regime;
  /* the paper's rules: a roll off the pendulum band is the yaw's forced
   * roll, counted as yaw-only (as fit counts it) */
  if (isfinite(ws->roll_freq) && ws->roll_freq > 0.0)
    out->roll_freq_w0 = ws->roll_freq * 2.0 * PI;
  out->pendulum_band = out->roll_freq_w0 >= o->pendulum_lo &&
                       out->roll_freq_w0 <= o->pendulum_hi;
  if ((ws->regime == CYLSTAB_REGIME_CONSTANT_ROLL ||
       ws->regime == CYLSTAB_REGIME_BEATING) &&
      !out->pendulum_band) {
    out->forced = 1;
    out->regime = CYLSTAB_REGIME_YAW_ONLY;
  }
  if (ws->regime == CYLSTAB_REGIME_UNSETTLED) {
    out->regime = CYLSTAB_REGIME_UNDETERMINED;
    if (ws->n_roll_max < (size_t)co->min_maxima) {
      double per = isfinite(ws->roll_freq) && ws->roll_freq > 0.0
                       ? 1.0 / ws->roll_freq / o->w0
                       : NAN;
      out->needed_s = isfinite(per) ? (double)co->min_maxima * per : NAN;
      snprintf(out->reason, sizeof out->reason,
               "%zu roll maxima in the record; a verdict on a roll needs "
               "min_maxima = %ld",
               ws->n_roll_max, co->min_maxima);
    } else {
      /* a modulated envelope with fewer than two modulation periods: the
       * modulation is slower than half the record */
      out->needed_s = fmax(2.0 * out->duration_s, need_tau / o->w0);
      snprintf(out->reason, sizeof out->reason,
               "the roll envelope is modulated (depth %.3g >= mod_depth_min "
               "= %g) but the %.4g s record holds fewer than two "
               "modulation periods: beating cannot be told from a slower "
               "modulation or a transient; two periods of a modulation "
               "slower than %.4g s need at least %.4g s",
               ws->mod_depth, co->mod_depth_min, out->duration_s,
               0.5 * out->duration_s, out->needed_s);
    }
  } else if (!out->forced &&
             (ws->regime == CYLSTAB_REGIME_CONSTANT_ROLL ||
              ws->regime == CYLSTAB_REGIME_BEATING ||
              ws->regime == CYLSTAB_REGIME_IRREGULAR) &&
             span_tau < need_tau * (1.0 - 1e-9)) {
    out->regime = CYLSTAB_REGIME_UNDETERMINED;
    out->needed_s = need_tau / o->w0;
    snprintf(
        out->reason, sizeof out->reason,
        "a roll of %.3g rad, envelope depth %.3g, but the record is "
        "%.4g s, %.4g tau analysed: telling constant roll from beating takes "
        "the two windows of settle_window = %g tau the classifier "
        "compares (two modulation periods of the slowest beating it "
        "resolves), %.4g tau = %.4g s at this w0",
        ws->roll_amp, ws->mod_depth, out->duration_s, span_tau,
        co->settle_window, need_tau, out->needed_s);
  }
  return CYLSTAB_OK;
}

/* ---- calibration ---- */

/* J0 and J2 by their series (|x| < 2 here: 12 terms reach 1e-16). */
static double bessel_j(int nu, double x) {
  double term = 1.0, sum = 0.0, h = 0.5 * x;
  for (int k = 1; k <= nu; k++)
    term *= h / (double)k;
  for (int m = 0; m < 30; m++) {
    sum += term;
    term *= -h * h / ((double)(m + 1) * (double)(m + 1 + nu));
  }
  return sum;
}

/* Least squares of x[i0..i1) on 1, cos(w t), sin(w t): amplitude of the
 * harmonic and the mean. */
static void fit_harmonic(const double *t, const double *x, size_t stride,
                         size_t i0, size_t i1, double w, double *amp,
                         double *mean) {
  double A[3][3] = {{0}}, rhs[3] = {0};
  for (size_t i = i0; i < i1; i++) {
    double f[3] = {1.0, cos(w * t[i]), sin(w * t[i])};
    double y = x[stride * i];
    for (int a = 0; a < 3; a++) {
      rhs[a] += f[a] * y;
      for (int c = 0; c < 3; c++)
        A[a][c] += f[a] * f[c];
    }
  }
  /* Gaussian elimination (3 x 3, symmetric positive definite) */
  for (int k = 0; k < 3; k++)
    for (int a = k + 1; a < 3; a++) {
      double m = A[a][k] / A[k][k];
      for (int c = k; c < 3; c++)
        A[a][c] -= m * A[k][c];
      rhs[a] -= m * rhs[k];
    }
  double s[3];
  for (int a = 2; a >= 0; a--) {
    double v = rhs[a];
    for (int c = a + 1; c < 3; c++)
      v -= A[a][c] * s[c];
    s[a] = v / A[a][a];
  }
  *mean = s[0];
  *amp = hypot(s[1], s[2]);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int cylstab_record_calibrate(const cylstab_record *r, double l, double g,
                             double assumed, double periods,
                             cylstab_calibration *out, cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  if (!r->has_acc)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "calibrate", 0,
                            "the swing record has no accelerometer columns "
                            "(ax, ay, az): the swing's amplitude comes from "
                            "them");
  if (!(periods >= 1.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "calibrate", 0,
                            "calibration windows of %g periods: need >= 1",
                            periods);
  size_t n = r->n;
  double dt = (r->t[n - 1] - r->t[0]) / (double)(n - 1);
  cylstab_record_opts ro;
  cylstab_record_opts_default(&ro);
  if (!(l > 0.0) || !(g > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "calibrate", 0,
                            "l = %g m, g = %g m/s^2: need both > 0", l, g);
  int sti = record_check_interval(dt, sqrt(g / l), ro.dt_min_s, diag);
  if (sti != CYLSTAB_OK)
    return sti;
  /* the swing's axis: the gyroscope channel with the largest line */
  cylstab_spectrum_opts so;
  cylstab_spectrum_opts_default(&so);
  double *x = malloc(n * sizeof *x);
  if (x == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "calibrate", 0,
                            "out of memory");
  cylstab_spectrum_peak best = {0};
  int axis = -1, st = CYLSTAB_OK;
  for (int s = 0; s < 3 && st == CYLSTAB_OK; s++) {
    for (size_t i = 0; i < n; i++)
      x[i] = r->w[3 * i + (size_t)s];
    cylstab_spectrum_peak p;
    memset(&p, 0, sizeof p);
    st = cylstab_spectrum_peak_find(x, n, dt, &so, &p, diag);
    if (st == CYLSTAB_OK && p.amp > best.amp) {
      best = p;
      axis = s;
    }
  }
  free(x);
  if (st != CYLSTAB_OK)
    return st;
  if (axis < 0 || !(best.freq > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "calibrate", 0,
                            "no swing in the gyroscope channels");
  double w = 2.0 * PI * best.freq;
  double k = l * w * w / g;
  out->period_s = 1.0 / best.freq;
  out->axis = axis;
  double win = periods * out->period_s;
  size_t per_win = (size_t)floor(win / dt);
  size_t nw = per_win > 0 ? n / per_win : 0;
  if (nw < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "calibrate", 0,
                            "the record (%g s) is shorter than one window of "
                            "%g swing periods (%g s)",
                            r->t[n - 1] - r->t[0], periods, win);
  double *est = malloc(nw * sizeof *est);
  if (est == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "calibrate", 0,
                            "out of memory");
  size_t ne = 0;
  for (size_t j = 0; j < nw; j++) {
    size_t i0 = j * per_win, i1 = i0 + per_win;
    double a2, m, G, gm;
    fit_harmonic(r->t, r->acc + 1, 3, i0, i1, 2.0 * w, &a2, &m);
    fit_harmonic(r->t, r->w + axis, 3, i0, i1, w, &G, &gm);
    if (!(m > 0.0) || !(a2 > 0.0))
      continue;
    /* Theta from the scale-free ratio a2 / m */
    double ratio = a2 / m, lo = 0.0, hi = 1.5;
    for (int it = 0; it < 80; it++) {
      double th = 0.5 * (lo + hi);
      double q = 0.5 * k * th * th;
      double rr = (2.0 * bessel_j(2, th) + q) / (bessel_j(0, th) + q);
      if (rr < ratio)
        lo = th;
      else
        hi = th;
    }
    double theta = 0.5 * (lo + hi);
    if (ne == 0)
      out->swing_amp = theta;
    out->swing_amp_last = theta;
    /* measured rate amplitude G (1/s at the assumed scale) vs theta w */
    est[ne++] = assumed / DEG * G / (theta * w);
  }
  if (ne == 0) {
    free(est);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "calibrate", 0,
                            "no window shows the accelerometer's 2w "
                            "harmonic of the swing");
  }
  qsort(est, ne, sizeof *est, cmp_double);
  double med = ne % 2 ? est[ne / 2] : 0.5 * (est[ne / 2 - 1] + est[ne / 2]);
  out->counts_per_rad_s = med;
  out->counts_per_deg_s = med * DEG;
  out->windows = ne;
  out->spread = (est[ne - 1] - est[0]) / med;
  free(est);
  return CYLSTAB_OK;
}

/* ---- synthetic records ---- */

void cylstab_gy521_opts_default(cylstab_gy521_opts *o) {
  memset(o, 0, sizeof *o);
  o->dt_s = 0.017;
  o->gyro_scale = 131.0;
  o->accel_scale = 16384.0;
  o->quantize = 1;
  for (int k = 0; k < 3; k++) {
    o->axis_index[k] = k;
    o->axis_sign[k] = 1;
  }
  o->seed = 1;
  o->time_ms = 1;
}

typedef struct rng {
  uint64_t s;
  int have;
  double spare;
} rng;

static double uniform01(rng *r) {
  r->s ^= r->s >> 12;
  r->s ^= r->s << 25;
  r->s ^= r->s >> 27;
  return ((double)((r->s * 2685821657736338717ULL) >> 11) + 0.5) /
         9007199254740992.0;
}

static double gauss(rng *r) {
  if (r->have) {
    r->have = 0;
    return r->spare;
  }
  double u = uniform01(r), v = uniform01(r);
  double m = sqrt(-2.0 * log(u));
  r->spare = m * sin(2.0 * PI * v);
  r->have = 1;
  return m * cos(2.0 * PI * v);
}

static long to_counts(double x, int quantize, size_t *clipped) {
  double c = nearbyint(x);
  if (!quantize)
    return (long)c;
  if (c >= CYLSTAB_REC_COUNT_MAX) {
    (*clipped)++;
    return CYLSTAB_REC_COUNT_MAX;
  }
  if (c <= CYLSTAB_REC_COUNT_MIN) {
    (*clipped)++;
    return CYLSTAB_REC_COUNT_MIN;
  }
  return (long)c;
}

int cylstab_gy521_write(FILE *f, const cylstab_model *model, double nu,
                        const cylstab_trajectory *tr,
                        const cylstab_gy521_opts *o, size_t *clipped,
                        cylstab_diag *diag) {
  (void)nu;
  size_t clip = 0;
  if (tr->n < 3 || !(o->gyro_scale > 0.0) || !(o->accel_scale > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "gy521", 0,
                            "need 3 samples and scales > 0");
  rng R = {o->seed != 0 ? o->seed : 0x9E3779B97F4A7C15ULL, 0, 0.0};
  double w0 = model->derived.w0, h = tr->dt_s * w0; /* tau per sample */
  fprintf(f, "t ax ay az wx wy wz\n");
  for (size_t i = 0; i < tr->n; i++) {
    const double *y = tr->state + CYLSTAB_NSTATE * i;
    /* second derivatives (tau) by central differences of the rates */
    size_t ia = i > 0 ? i - 1 : i, ib = i + 1 < tr->n ? i + 1 : i;
    double span = (double)(ib - ia) * h;
    const double *ya = tr->state + CYLSTAB_NSTATE * ia,
                 *yb = tr->state + CYLSTAB_NSTATE * ib;
    double thdd = (yb[CYLSTAB_DTHETA] - ya[CYLSTAB_DTHETA]) / span;
    double gdd = (yb[CYLSTAB_DGAMMA] - ya[CYLSTAB_DGAMMA]) / span;
    double th = y[CYLSTAB_THETA], ga = y[CYLSTAB_GAMMA];
    double acc[3] = {thdd + sin(th),
                     cos(th) * cos(ga) + y[CYLSTAB_DTHETA] * y[CYLSTAB_DTHETA] +
                         y[CYLSTAB_DGAMMA] * y[CYLSTAB_DGAMMA],
                     gdd + sin(ga)};
    const double *wb = tr->w + 3 * i;
    double tt = (double)i * tr->dt_s;
    if (o->time_ms)
      fprintf(f, "%ld", (long)nearbyint(tt * 1000.0));
    else
      fprintf(f, "%.6f", tt);
    for (int pass = 0; pass < 2; pass++) /* accelerometer, gyroscope */
      for (int k = 0; k < 3; k++) {
        int b = o->axis_index[k];
        double sg = (double)o->axis_sign[k];
        double v =
            pass == 0
                ? (sg * acc[b] + o->accel_noise * gauss(&R)) * o->accel_scale
                : (sg * wb[b] + o->bias[k] + o->noise * gauss(&R)) / DEG *
                      o->gyro_scale;
        size_t accel_clip = 0;
        if (o->quantize)
          fprintf(f, " %ld", to_counts(v, 1, pass ? &clip : &accel_clip));
        else
          fprintf(f, " %.6f", v);
      }
    fputc('\n', f);
  }
  if (clipped != NULL)
    *clipped = clip;
  return ferror(f)
             ? cylstab_diag_set(diag, CYLSTAB_ERR_IO, "gy521", 0, "write error")
             : CYLSTAB_OK;
}

int cylstab_swing_sample(const cylstab_model *model, double theta0, double zeta,
                         size_t n, double dt_s, cylstab_trajectory *out,
                         cylstab_diag *diag) {
  memset(out, 0, sizeof *out);
  if (n < 3 || !(dt_s > 0.0) || !(fabs(theta0) < 1.5) || !(zeta >= 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "swing", 0,
                            "need n >= 3, dt > 0, |theta0| < 1.5 rad, zeta "
                            ">= 0");
  out->state = calloc(n * CYLSTAB_NSTATE, sizeof *out->state);
  out->w = calloc(n * 3, sizeof *out->w);
  if (out->state == NULL || out->w == NULL) {
    cylstab_trajectory_free(out);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "swing", 0,
                            "out of memory");
  }
  out->n = n;
  out->dt_s = dt_s;
  double w0 = model->derived.w0;
  /* RK4 in tau with 64 steps a sample: error ~ (h/64)^4, far below 1e-12 */
  const int sub = 64;
  double h = dt_s * w0 / sub, th = theta0, om = 0.0;
  for (size_t i = 0; i < n; i++) {
    double *y = out->state + CYLSTAB_NSTATE * i;
    y[CYLSTAB_THETA] = th;
    y[CYLSTAB_DTHETA] = om;
    out->w[3 * i + 2] = om * w0;
    for (int s = 0; s < sub; s++) {
      double k1t = om, k1o = -sin(th) - 2.0 * zeta * om;
      double k2t = om + 0.5 * h * k1o,
             k2o = -sin(th + 0.5 * h * k1t) - 2.0 * zeta * k2t;
      double k3t = om + 0.5 * h * k2o,
             k3o = -sin(th + 0.5 * h * k2t) - 2.0 * zeta * k3t;
      double k4t = om + h * k3o, k4o = -sin(th + h * k3t) - 2.0 * zeta * k4t;
      th += h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
      om += h / 6.0 * (k1o + 2.0 * k2o + 2.0 * k3o + k4o);
    }
  }
  return CYLSTAB_OK;
}
