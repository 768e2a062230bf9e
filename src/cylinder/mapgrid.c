/* The regime map over a grid of parameters: rows of one-parameter maps,
 * rows in parallel on OpenMP threads, every row journaled as it completes,
 * the CSV assembled from the journal in row order. See mapgrid.h. */
#include "cylstab/cylinder/mapgrid.h"

#include "cylstab/core/integrate.h"
#include "cylstab/cylinder/model.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* A value within this many steps of zero is zero (a = -0.1, step 0.1 gives
 * 1.4e-17, which no rounding to digits turns into 0). */
#define VALUE_ZERO_TOL 1e-9

void cylstab_mapgrid_init(cylstab_mapgrid *g) {
  memset(g, 0, sizeof *g);
  g->n_rows = 1;
}

int cylstab_mapgrid_add_axis(cylstab_mapgrid *g, const char *key, double a,
                             double b, double step, size_t max_rows,
                             cylstab_diag *diag) {
  int st = cylstab_params_check_numeric(key, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (strlen(key) >= CYLSTAB_MAPGRID_KEY_MAX)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "grid", 0,
                            "key '%.40s' too long", key);
  if (g->n_axes >= CYLSTAB_MAPGRID_MAX_AXES)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "grid", 0,
                            "at most %d parameters besides nu (got a third, "
                            "%s)",
                            CYLSTAB_MAPGRID_MAX_AXES, key);
  for (size_t k = 0; k < g->n_axes; k++)
    if (strcmp(g->axis[k].key, key) == 0)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "grid", 0,
                              "%s given twice", key);
  if (!isfinite(a) || !isfinite(b) || !isfinite(step))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "grid", 0,
                            "%s: the range must be finite numbers", key);
  if (!(b > a))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "grid", 0,
                            "%s=%g:%g: empty or reversed range (need A < B)",
                            key, a, b);
  if (!(step > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "grid", 0,
                            "%s: STEP must be > 0 (got %g)", key, step);
  size_t n = cylstab_grid_count(a, b, step);
  double rows = (double)n * (double)g->n_rows;
  if (n == 0 || !(rows <= (double)max_rows))
    return cylstab_diag_set(
        diag, CYLSTAB_ERR_INPUT, "grid", 0,
        "%s=%g:%g:%g: %.10g rows, more than map_max_rows "
        "= %zu (raise it with --set map_max_rows=N to "
        "mean it)",
        key, a, b, step, n == 0 ? floor((b - a) / step) + 1.0 : rows, max_rows);
  cylstab_mapgrid_axis *ax = &g->axis[g->n_axes++];
  snprintf(ax->key, sizeof ax->key, "%s", key);
  ax->a = a;
  ax->b = b;
  ax->step = step;
  ax->n = n;
  g->n_rows *= ax->n;
  return CYLSTAB_OK;
}

/* The index of axis k at row r. */
static size_t axis_index(const cylstab_mapgrid *g, size_t row, size_t k) {
  size_t inner = 1;
  for (size_t m = k + 1; m < g->n_axes; m++)
    inner *= g->axis[m].n;
  return (row / inner) % g->axis[k].n;
}

double cylstab_mapgrid_value(const cylstab_mapgrid *g, size_t row, size_t k) {
  const cylstab_mapgrid_axis *ax = &g->axis[k];
  size_t i = axis_index(g, row, k);
  double x = cylstab_grid_point(ax->a, ax->step, i);
  return i > 0 && fabs(x) < VALUE_ZERO_TOL * ax->step ? 0.0 : x;
}

/* The row's values joined by sep, each "KEY=" first when named. */
static void join_values(const cylstab_mapgrid *g, size_t row, int named,
                        const char *sep, char *buf, size_t len) {
  size_t pos = 0;
  buf[0] = '\0';
  for (size_t k = 0; k < g->n_axes && pos < len; k++) {
    char v[32];
    cylstab_format_double(cylstab_mapgrid_value(g, row, k), v, sizeof v);
    int w = snprintf(buf + pos, len - pos, "%s%s%s%s", k ? sep : "",
                     named ? g->axis[k].key : "", named ? "=" : "", v);
    if (w < 0)
      return;
    pos += (size_t)w;
  }
}

void cylstab_mapgrid_row_label(const cylstab_mapgrid *g, size_t row, char *buf,
                               size_t len) {
  if (len > 0)
    join_values(g, row, 1, ", ", buf, len);
}

int cylstab_mapgrid_row_params(const cylstab_mapgrid *g,
                               const cylstab_params *base, size_t row,
                               cylstab_params *out, cylstab_diag *diag) {
  *out = *base;
  char label[128];
  cylstab_mapgrid_row_label(g, row, label, sizeof label);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = CYLSTAB_OK;
  for (size_t k = 0; k < g->n_axes && st == CYLSTAB_OK; k++)
    st = cylstab_params_set_number(out, g->axis[k].key,
                                   cylstab_mapgrid_value(g, row, k), &d);
  if (st == CYLSTAB_OK)
    st = cylstab_params_validate(out, &d);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "grid", 0, "row %s: %s", label,
                            d.message);
  return CYLSTAB_OK;
}

/* The parameters, model and map options of a row. */
static int row_setup(const cylstab_mapgrid *g, const cylstab_params *base,
                     const cylstab_map_opts *tmpl, size_t row,
                     cylstab_params *p, cylstab_model *m, cylstab_map_opts *o,
                     cylstab_diag *diag) {
  int st = cylstab_mapgrid_row_params(g, base, row, p, diag);
  if (st != CYLSTAB_OK)
    return st;
  char label[128];
  cylstab_mapgrid_row_label(g, row, label, sizeof label);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  *o = *tmpl;
  cylstab_map_opts_set_params(p, o);
  st = cylstab_model_init(p, m, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_map_opts_check(o, &d);
  if (st != CYLSTAB_OK)
    return cylstab_diag_set(diag, st, "grid", 0, "%s%s%s", label,
                            g->n_axes ? ": " : "", d.message);
  return CYLSTAB_OK;
}

int cylstab_mapgrid_check(const cylstab_mapgrid *g, const cylstab_params *base,
                          const cylstab_map_opts *tmpl, cylstab_diag *diag) {
  for (size_t r = 0; r < g->n_rows; r++) {
    cylstab_params p;
    cylstab_model m;
    cylstab_map_opts o;
    int st = row_setup(g, base, tmpl, r, &p, &m, &o, diag);
    if (st != CYLSTAB_OK)
      return st;
  }
  return CYLSTAB_OK;
}

/* Bumped whenever the text of a row changes, so that a journal written by
 * an older build is not mixed into a new CSV. */
#define ROW_FORMAT 1

int cylstab_mapgrid_describe(const cylstab_mapgrid *g,
                             const cylstab_params *base,
                             const cylstab_map_opts *tmpl, char **out) {
  *out = NULL;
  size_t size = 0;
  FILE *f = open_memstream(out, &size);
  if (f == NULL)
    return CYLSTAB_ERR_NOMEM;
  char a[32], b[32], s[32];
  fprintf(f, "cylstab map grid, row format %d\n", ROW_FORMAT);
  cylstab_format_double(tmpl->nu_a, a, sizeof a);
  cylstab_format_double(tmpl->nu_b, b, sizeof b);
  cylstab_format_double(tmpl->nu_step, s, sizeof s);
  fprintf(f, "nu=%s:%s:%s\nsweep=%s\n", a, b, s,
          cylstab_sweep_name(tmpl->sweep));
  cylstab_format_double(tmpl->t_fixed, a, sizeof a);
  fprintf(f, "brute_force=%s\nfloquet=%d\nfloquet_from_sim=%d\ny0=", a,
          tmpl->floquet, tmpl->floquet_from_sim);
  for (int k = 0; k < CYLSTAB_NSTATE; k++) {
    cylstab_format_double(tmpl->y0[k], a, sizeof a);
    fprintf(f, "%s%s", k ? "," : "", a);
  }
  fputc('\n', f);
  if (tmpl->y0_euler) /* (written only when set: older journals unchanged) */
    fprintf(f, "y0_euler=1\n");
  for (size_t k = 0; k < g->n_axes; k++) {
    cylstab_format_double(g->axis[k].a, a, sizeof a);
    cylstab_format_double(g->axis[k].b, b, sizeof b);
    cylstab_format_double(g->axis[k].step, s, sizeof s);
    fprintf(f, "par=%s=%s:%s:%s\n", g->axis[k].key, a, b, s);
  }
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    const cylstab_param_info *info = cylstab_params_info(i);
    int axis = 0;
    for (size_t k = 0; k < g->n_axes; k++)
      axis |= strcmp(g->axis[k].key, info->key) == 0;
    if (axis)
      continue;
    char v[64];
    cylstab_params_format(base, i, v, sizeof v);
    fprintf(f, "%s=%s\n", info->key, v);
  }
  int bad = ferror(f);
  if (fclose(f) != 0 || bad) {
    free(*out);
    *out = NULL;
    return CYLSTAB_ERR_NOMEM;
  }
  return CYLSTAB_OK;
}

void cylstab_mapgrid_fields_free(char *fields[CYLSTAB_MAPGRID_FIELDS]) {
  for (int k = 0; k < CYLSTAB_MAPGRID_FIELDS; k++) {
    free(fields[k]);
    fields[k] = NULL;
  }
}

/* One field written by fn into a string. */
typedef int (*field_writer)(const cylstab_map *map, const void *arg, FILE *f);

static int write_field(const cylstab_map *map, field_writer fn, const void *arg,
                       char **out) {
  size_t size = 0;
  *out = NULL;
  FILE *f = open_memstream(out, &size);
  if (f == NULL)
    return CYLSTAB_ERR_NOMEM;
  int st = fn(map, arg, f);
  if (fclose(f) != 0 && st == CYLSTAB_OK)
    st = CYLSTAB_ERR_NOMEM;
  if (st != CYLSTAB_OK) {
    free(*out);
    *out = NULL;
  }
  return st;
}

static int csv_writer(const cylstab_map *map, const void *arg, FILE *f) {
  return cylstab_map_write_csv_rows(map, arg, f);
}

static int bands_writer(const cylstab_map *map, const void *arg, FILE *f) {
  return cylstab_map_write_summary(map, *(const double *)arg, f);
}

static int compact_writer(const cylstab_map *map, const void *arg, FILE *f) {
  return cylstab_map_write_compact(map, *(const double *)arg, f);
}

int cylstab_mapgrid_run_row(const cylstab_mapgrid *g,
                            const cylstab_params *base,
                            const cylstab_map_opts *tmpl, size_t row,
                            int threads, char *fields[CYLSTAB_MAPGRID_FIELDS],
                            cylstab_diag *diag) {
  for (int k = 0; k < CYLSTAB_MAPGRID_FIELDS; k++)
    fields[k] = NULL;
  cylstab_params p;
  cylstab_model m;
  cylstab_map_opts o;
  int st = row_setup(g, base, tmpl, row, &p, &m, &o, diag);
  if (st != CYLSTAB_OK)
    return st;
  o.threads = threads;
  cylstab_map map;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  st = cylstab_map_run(&m, &o, &map, &d);
  if (st != CYLSTAB_OK) {
    char label[128];
    cylstab_mapgrid_row_label(g, row, label, sizeof label);
    return cylstab_diag_set(diag, st, d.where, d.raw_flag, "%s%s%s", label,
                            g->n_axes ? ": " : "", d.message);
  }
  char prefix[128];
  join_values(g, row, 0, ",", prefix, sizeof prefix);
  if (g->n_axes > 0)
    strncat(prefix, ",", sizeof prefix - strlen(prefix) - 1);
  st =
      write_field(&map, csv_writer, prefix, &fields[CYLSTAB_MAPGRID_FIELD_CSV]);
  if (st == CYLSTAB_OK)
    st = write_field(&map, bands_writer, &o.hyst_tol,
                     &fields[CYLSTAB_MAPGRID_FIELD_BANDS]);
  if (st == CYLSTAB_OK)
    st = write_field(&map, compact_writer, &o.hyst_tol,
                     &fields[CYLSTAB_MAPGRID_FIELD_COMPACT]);
  cylstab_map_free(&map);
  if (st != CYLSTAB_OK) {
    cylstab_mapgrid_fields_free(fields);
    return cylstab_diag_set(diag, st, "grid", 0, "out of memory writing a row");
  }
  return CYLSTAB_OK;
}

void cylstab_mapgrid_checker_init(cylstab_mapgrid_checker *c,
                                  const cylstab_mapgrid *g,
                                  const cylstab_map_opts *tmpl) {
  c->g = g;
  c->lines = cylstab_map_points(tmpl);
}

int cylstab_mapgrid_check_record(size_t row, const char *const *fields,
                                 void *user, const char **why) {
  const cylstab_mapgrid_checker *c = user;
  if (row >= c->g->n_rows) {
    *why = "not a row of the grid";
    return -1;
  }
  char prefix[128];
  join_values(c->g, row, 0, ",", prefix, sizeof prefix);
  if (c->g->n_axes > 0)
    strncat(prefix, ",", sizeof prefix - strlen(prefix) - 1);
  size_t np = strlen(prefix), lines = 0;
  const char *s = fields[CYLSTAB_MAPGRID_FIELD_CSV];
  while (*s != '\0') {
    const char *nl = strchr(s, '\n');
    if (nl == NULL) {
      *why = "a CSV line of the record without its newline";
      return -1;
    }
    if (strncmp(s, prefix, np) != 0 || nl == s + np) {
      *why = "a CSV line that is not of the record's row";
      return -1;
    }
    lines++;
    s = nl + 1;
  }
  if (lines != c->lines) {
    *why = lines == 0 ? "an empty CSV field" : "not the row's number of lines";
    return -1;
  }
  if (fields[CYLSTAB_MAPGRID_FIELD_BANDS][0] == '\0' ||
      fields[CYLSTAB_MAPGRID_FIELD_COMPACT][0] == '\0') {
    *why = "an empty summary field";
    return -1;
  }
  return 0;
}

void cylstab_mapgrid_report_free(cylstab_mapgrid_report *rep) {
  if (rep == NULL)
    return;
  free(rep->failed);
  free(rep->running);
  free(rep->running_rank);
  memset(rep, 0, sizeof *rep);
}

int cylstab_mapgrid_report_fail(cylstab_mapgrid_report *rep, size_t row,
                                int rank, int status, const char *message) {
  cylstab_mapgrid_failure *f =
      realloc(rep->failed, (rep->n_failed + 1) * sizeof *f);
  if (f == NULL)
    return CYLSTAB_ERR_NOMEM;
  rep->failed = f;
  f += rep->n_failed++;
  f->row = row;
  f->rank = rank;
  f->status = status;
  snprintf(f->message, sizeof f->message, "%s", message);
  return CYLSTAB_OK;
}

static int by_row(const void *a, const void *b) {
  size_t x = ((const cylstab_mapgrid_failure *)a)->row;
  size_t y = ((const cylstab_mapgrid_failure *)b)->row;
  return (x > y) - (x < y);
}

static int by_index(const void *a, const void *b) {
  size_t x = *(const size_t *)a, y = *(const size_t *)b;
  return (x > y) - (x < y);
}

void cylstab_mapgrid_report_sort(cylstab_mapgrid_report *rep) {
  if (rep->n_failed > 1)
    qsort(rep->failed, rep->n_failed, sizeof *rep->failed, by_row);
  if (rep->n_running > 1 && rep->running_rank == NULL)
    qsort(rep->running, rep->n_running, sizeof *rep->running, by_index);
}

/* The progress of a threaded run, updated from every row's map. */
typedef struct tally {
  const cylstab_mapgrid_run_opts *ro;
  cylstab_mapgrid_progress pr;
} tally;

static void tell(tally *t) {
  if (t->ro->progress != NULL)
    t->ro->progress(&t->pr, t->ro->progress_user);
}

static void point_done(size_t done, size_t total, void *user) {
  (void)done;
  (void)total;
  tally *t = user;
#pragma omp critical(cylstab_mapgrid_progress)
  {
    t->pr.points_done++;
    tell(t);
  }
}

int cylstab_mapgrid_run(const cylstab_mapgrid *g, const cylstab_params *base,
                        const cylstab_map_opts *tmpl,
                        const cylstab_mapgrid_run_opts *ro, cylstab_journal *j,
                        cylstab_mapgrid_report *rep, cylstab_diag *diag) {
  memset(rep, 0, sizeof *rep);
  if (ro->threads < 1)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "grid", 0,
                            "threads must be >= 1 (got %d)", ro->threads);
  size_t *todo = malloc(g->n_rows * sizeof *todo);
  rep->running = malloc(g->n_rows * sizeof *rep->running);
  if (todo == NULL || rep->running == NULL) {
    free(todo);
    cylstab_mapgrid_report_free(rep);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "grid", 0,
                            "out of memory");
  }
  size_t n_todo = 0;
  for (size_t r = 0; r < g->n_rows; r++)
    if (!cylstab_journal_has(j, r))
      todo[n_todo++] = r;
  rep->n_resumed = g->n_rows - n_todo;
  size_t per_row = cylstab_map_points(tmpl);
  tally t = {ro,
             {rep->n_resumed, g->n_rows, rep->n_resumed,
              rep->n_resumed * per_row, g->n_rows * per_row,
              rep->n_resumed * per_row}};
  tell(&t);
  cylstab_map_opts o = *tmpl;
  o.progress = point_done;
  o.progress_user = &t;
  o.cancel = ro->cancel;
  /* one row to do: its sweeps on the threads; else rows on the threads */
  int outer = n_todo < (size_t)ro->threads ? (int)n_todo : ro->threads;
  int inner = n_todo == 1 ? ro->threads : 1;
  if (outer < 1)
    outer = 1;
  int io_failed = 0, st_io = CYLSTAB_OK;
  cylstab_diag d_io;
  cylstab_diag_clear(&d_io);
  long n_todo_l = (long)n_todo;
#pragma omp parallel for schedule(dynamic, 1) num_threads(outer)
  for (long k = 0; k < n_todo_l; k++) {
    size_t row = todo[k];
    int stop;
#pragma omp atomic read
    stop = io_failed;
    if (stop || (ro->cancel != NULL && *ro->cancel))
      continue;
    char *fields[CYLSTAB_MAPGRID_FIELDS];
    cylstab_diag d;
    cylstab_diag_clear(&d);
    int st = cylstab_mapgrid_run_row(g, base, &o, row, inner, fields, &d);
#pragma omp critical(cylstab_mapgrid_journal)
    {
      if (st == CYLSTAB_OK) {
        int sj =
            cylstab_journal_append(j, row, (const char *const *)fields, &d_io);
        if (sj != CYLSTAB_OK) {
          st_io = sj;
#pragma omp atomic write
          io_failed = 1;
        } else {
          rep->n_computed++;
#pragma omp critical(cylstab_mapgrid_progress)
          {
            t.pr.rows_done++;
            tell(&t);
          }
        }
      } else if (st == CYLSTAB_INTERRUPTED)
        rep->running[rep->n_running++] = row;
      else if (cylstab_mapgrid_report_fail(rep, row, -1, st, d.message) !=
               CYLSTAB_OK) {
        st_io = CYLSTAB_ERR_NOMEM;
#pragma omp atomic write
        io_failed = 1;
      }
    }
    cylstab_mapgrid_fields_free(fields);
  }
  free(todo);
  cylstab_mapgrid_report_sort(rep);
  if (io_failed) {
    if (diag != NULL)
      *diag = d_io;
    return st_io == CYLSTAB_ERR_NOMEM
               ? cylstab_diag_set(diag, st_io, "grid", 0, "out of memory")
               : st_io;
  }
  if (ro->cancel != NULL && *ro->cancel && cylstab_journal_count(j) < g->n_rows)
    return cylstab_diag_set(diag, CYLSTAB_INTERRUPTED, "grid", 0,
                            "stopped on request: %zu of %zu rows done",
                            cylstab_journal_count(j), g->n_rows);
  if (rep->n_failed > 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "grid", 0,
                            "%zu of %zu rows failed", rep->n_failed, g->n_rows);
  return CYLSTAB_OK;
}

int cylstab_mapgrid_write_csv(const cylstab_mapgrid *g, int floquet,
                              const cylstab_journal *j, FILE *f,
                              cylstab_diag *diag) {
  for (size_t k = 0; k < g->n_axes; k++)
    fprintf(f, "%s,", g->axis[k].key);
  cylstab_map_write_csv_header(floquet, f);
  for (size_t r = 0; r < g->n_rows && !ferror(f); r++) {
    char *block = NULL;
    const char *fields[CYLSTAB_MAPGRID_FIELDS];
    int st = cylstab_journal_get(j, r, &block, fields, diag);
    if (st != CYLSTAB_OK)
      return st;
    fputs(fields[CYLSTAB_MAPGRID_FIELD_CSV], f);
    free(block);
  }
  if (ferror(f))
    return cylstab_diag_set(diag, CYLSTAB_ERR_IO, "grid", 0,
                            "writing the CSV failed");
  return CYLSTAB_OK;
}
