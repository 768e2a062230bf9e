/* The map over a grid of parameters: axes and their refusals, the values
 * of the rows (the decimals a user types), a row equal to the map with its
 * value set, a map setting as the parameter, the same CSV on 1, 2 or 3
 * threads and after an interruption and a resume, a failing row reported
 * with the others kept, bad rows named before any work. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/cylinder/mapgrid.h"
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Map options: both sweeps over a short grid of speeds around the band of
 * constant roll and beating (rows cost ~10 ms). */
static cylstab_map_opts small_opts(const cylstab_params *p) {
  cylstab_map_opts o;
  cylstab_map_opts_from_params(p, &o);
  o.nu_a = 2.4;
  o.nu_b = 2.7;
  o.nu_step = 0.05;
  o.sweep = CYLSTAB_SWEEP_BOTH;
  return o;
}

static void add(cylstab_mapgrid *g, const char *key, double a, double b,
                double step) {
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_mapgrid_add_axis(g, key, a, b, step, 100000, &d);
  if (st != CYLSTAB_OK)
    print_message("%s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
}

static void expect_refused(cylstab_mapgrid *g, const char *key, double a,
                           double b, double step, size_t max_rows,
                           const char *says) {
  cylstab_mapgrid before = *g;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_mapgrid_add_axis(g, key, a, b, step, max_rows, &d),
                   CYLSTAB_ERR_INPUT);
  if (strstr(d.message, says) == NULL)
    print_error("%s: '%s' lacks '%s'\n", key, d.message, says);
  assert_non_null(strstr(d.message, says));
  assert_memory_equal(g, &before, sizeof before);
}

/* Every refusal of an axis says why, and leaves the grid as it was; the
 * row bound is inclusive. */
static void grid_axis_should_refuse_bad_ranges(void **state) {
  (void)state;
  cylstab_mapgrid g;
  cylstab_mapgrid_init(&g);
  assert_int_equal(g.n_rows, 1);
  expect_refused(&g, "nu", 1, 2, 0.1, 1000, "flow speed");
  expect_refused(&g, "aero", 1, 2, 0.1, 1000, "not a numeric");
  expect_refused(&g, "max_steps", 1, 2, 1, 1000, "integer");
  expect_refused(&g, "Jyy", 1, 2, 0.1, 1000, "unknown");
  expect_refused(&g, "Jy", 0.1, 0.1, 0.01, 1000, "empty");
  expect_refused(&g, "Jy", 0.2, 0.1, 0.01, 1000, "empty");
  expect_refused(&g, "Jy", 0.1, 0.2, 0.0, 1000, "STEP");
  expect_refused(&g, "Jy", 0.1, 0.2, -0.01, 1000, "STEP");
  expect_refused(&g, "Jy", 0.1, NAN, 0.01, 1000, "finite");
  expect_refused(&g, "Jy", 0.03, 0.1, 0.001, 70, "map_max_rows");
  add(&g, "Jy", 0.03, 0.1, 0.001); /* 71 rows */
  assert_int_equal(g.n_rows, 71);
  expect_refused(&g, "Jy", 1, 2, 0.1, 1000, "twice");
  expect_refused(&g, "mu", 1, 2, 0.1, 71 * 11 - 1, "map_max_rows");
  cylstab_diag d;
  assert_int_equal(cylstab_mapgrid_add_axis(&g, "mu", 1, 2, 0.1, 71 * 11, &d),
                   CYLSTAB_OK);
  assert_int_equal(g.n_rows, 71 * 11);
  expect_refused(&g, "delta", 1, 2, 0.1, 1000000, "at most 2");
}

/* The values are the decimals a user types: 0.03 + 5 x 0.001 is the double
 * of "0.035" (in binary arithmetic it is 0.034999999999999996), -0.1 + 0.1 is
 * 0, the first value is a itself, the last b; two axes: the first outer. */
static void grid_values_should_be_the_typed_decimals(void **state) {
  (void)state;
  cylstab_mapgrid g;
  cylstab_mapgrid_init(&g);
  add(&g, "Jy", 0.03, 0.1, 0.001);
  assert_true(0.03 + 5 * 0.001 != 0.035); /* what the rounding is for */
  assert_true(cylstab_mapgrid_value(&g, 5, 0) == 0.035);
  assert_true(cylstab_mapgrid_value(&g, 0, 0) == 0.03);
  assert_true(cylstab_mapgrid_value(&g, 70, 0) == 0.1);
  for (size_t r = 0; r < g.n_rows; r++) {
    char text[32];
    snprintf(text, sizeof text, "%.3f", 0.03 + 0.001 * (double)r);
    assert_true(cylstab_mapgrid_value(&g, r, 0) == strtod(text, NULL));
  }
  cylstab_mapgrid h;
  cylstab_mapgrid_init(&h);
  add(&h, "mu", -0.1, 0.2, 0.1);
  add(&h, "delta", 10, 30, 10);
  assert_int_equal(h.n_rows, 12);
  assert_true(cylstab_mapgrid_value(&h, 3, 0) == 0.0); /* row 3: mu index 1 */
  assert_false(signbit(cylstab_mapgrid_value(&h, 3, 0)));
  assert_true(cylstab_mapgrid_value(&h, 3, 1) == 10.0);
  assert_true(cylstab_mapgrid_value(&h, 5, 0) == 0.0);
  assert_true(cylstab_mapgrid_value(&h, 5, 1) == 30.0);
  assert_true(cylstab_mapgrid_value(&h, 11, 0) == 0.2);
  char label[64];
  cylstab_mapgrid_row_label(&h, 4, label, sizeof label);
  assert_string_equal(label, "mu=0, delta=20");
}

/* A row is the map with the row's value set from its text (as --set
 * KEY=value does), line for line, with the value as a first column; the
 * key may be a setting of the map (map_step), which the row's map then
 * uses; a derived group (R1) set by a row is given. */
static void grid_row_should_be_the_map_with_the_value_set(void **state) {
  (void)state;
  const struct {
    const char *key;
    double a, b, step;
    size_t row;
    const char *text;
  } cases[] = {{"Jy", 0.05, 0.07, 0.01, 1, "0.06"},
               {"map_step", 0.05, 0.1, 0.05, 0, "0.05"},
               {"R1", 0.2, 0.3, 0.05, 2, "0.3"}};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    cylstab_params p;
    cylstab_model m;
    support_default_model(&p, &m);
    cylstab_map_opts o = small_opts(&p);
    cylstab_mapgrid g;
    cylstab_mapgrid_init(&g);
    add(&g, cases[c].key, cases[c].a, cases[c].b, cases[c].step);
    char *fields[CYLSTAB_MAPGRID_FIELDS];
    cylstab_diag d;
    assert_int_equal(
        cylstab_mapgrid_run_row(&g, &p, &o, cases[c].row, 1, fields, &d),
        CYLSTAB_OK);
    /* the map with the value set from text */
    cylstab_params q = p;
    assert_int_equal(cylstab_params_set(&q, cases[c].key, cases[c].text, &d),
                     CYLSTAB_OK);
    cylstab_model mq;
    assert_int_equal(cylstab_model_init(&q, &mq, &d), CYLSTAB_OK);
    cylstab_map_opts oq;
    cylstab_map_opts_from_params(&q, &oq);
    oq.nu_a = o.nu_a;
    oq.nu_b = o.nu_b;
    oq.nu_step = o.nu_step;
    oq.sweep = o.sweep;
    cylstab_map map;
    assert_int_equal(cylstab_map_run(&mq, &oq, &map, &d), CYLSTAB_OK);
    char *want = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&want, &n);
    char prefix[40];
    snprintf(prefix, sizeof prefix, "%s,", cases[c].text);
    assert_int_equal(cylstab_map_write_csv_rows(&map, prefix, f), CYLSTAB_OK);
    fclose(f);
    assert_string_equal(fields[CYLSTAB_MAPGRID_FIELD_CSV], want);
    /* the summary is the map's */
    char *bands = NULL;
    f = open_memstream(&bands, &n);
    cylstab_map_write_summary(&map, oq.hyst_tol, f);
    fclose(f);
    assert_string_equal(fields[CYLSTAB_MAPGRID_FIELD_BANDS], bands);
    assert_non_null(strstr(fields[CYLSTAB_MAPGRID_FIELD_COMPACT], "beating:"));
    free(want);
    free(bands);
    cylstab_map_free(&map);
    cylstab_mapgrid_fields_free(fields);
  }
}

/* The CSV of a run (via the journal) as text. */
static char *grid_csv(const cylstab_mapgrid *g, const cylstab_journal *j) {
  char *buf = NULL;
  size_t n = 0;
  FILE *f = open_memstream(&buf, &n);
  assert_int_equal(cylstab_mapgrid_write_csv(g, 0, j, f, NULL), CYLSTAB_OK);
  fclose(f);
  return buf;
}

static char *run_all(const cylstab_mapgrid *g, const cylstab_params *p,
                     const cylstab_map_opts *o, int threads) {
  cylstab_journal *j = NULL;
  assert_int_equal(cylstab_journal_open(NULL, "t", g->n_rows,
                                        CYLSTAB_MAPGRID_FIELDS, 0, &j, NULL,
                                        NULL),
                   CYLSTAB_OK);
  cylstab_mapgrid_run_opts ro = {threads, NULL, NULL, NULL};
  cylstab_mapgrid_report rep;
  cylstab_diag d;
  assert_int_equal(cylstab_mapgrid_run(g, p, o, &ro, j, &rep, &d), CYLSTAB_OK);
  assert_int_equal(rep.n_computed, g->n_rows);
  assert_int_equal(rep.n_failed, 0);
  cylstab_mapgrid_report_free(&rep);
  char *csv = grid_csv(g, j);
  cylstab_journal_free(j, 1);
  return csv;
}

/* Cancel once `after` rows are done (from the progress callback, as a
 * signal handler would from outside). */
typedef struct stopper {
  volatile sig_atomic_t flag;
  size_t after;
  size_t calls;
} stopper;

static void stop_after(const cylstab_mapgrid_progress *pr, void *user) {
  stopper *s = user;
  s->calls++;
  assert_true(pr->points_done <= pr->points_total);
  assert_true(pr->rows_done <= pr->rows_total);
  if (pr->rows_done >= s->after)
    s->flag = 1;
}

/* One CSV whatever the threads (1, 2, 3), and the same after a run stopped
 * part-way (cancel) and resumed from its journal on another number of
 * threads: the rows done are not computed again. */
static void grid_run_should_not_depend_on_threads_or_resume(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  cylstab_map_opts o = small_opts(&p);
  cylstab_mapgrid g;
  cylstab_mapgrid_init(&g);
  add(&g, "Jy", 0.05, 0.07, 0.005);
  add(&g, "mu", 1.9, 2.1, 0.1);
  assert_int_equal(g.n_rows, 15);
  char *one = run_all(&g, &p, &o, 1);
  char *two = run_all(&g, &p, &o, 2);
  char *three = run_all(&g, &p, &o, 3);
  assert_string_equal(one, two);
  assert_string_equal(one, three);
  /* header and 15 rows of 7 speeds x 2 sweeps */
  size_t lines = 0;
  for (const char *s = one; *s; s++)
    lines += *s == '\n';
  assert_int_equal(lines, 1 + 15 * 14);
  assert_true(strncmp(one, "Jy,mu,nu,velocity_ms,sweep,", 27) == 0);
  /* interrupted after 4 rows, on 2 threads */
  char path[] = "/tmp/cylstab_mapgrid_journal_XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  remove(path);
  cylstab_journal *j = NULL;
  assert_int_equal(cylstab_journal_open(path, "t", g.n_rows,
                                        CYLSTAB_MAPGRID_FIELDS, 0, &j, NULL,
                                        NULL),
                   CYLSTAB_OK);
  stopper s = {0, 4, 0};
  cylstab_mapgrid_run_opts ro = {2, stop_after, &s, &s.flag};
  cylstab_mapgrid_report rep;
  cylstab_diag d;
  assert_int_equal(cylstab_mapgrid_run(&g, &p, &o, &ro, j, &rep, &d),
                   CYLSTAB_INTERRUPTED);
  size_t kept = cylstab_journal_count(j);
  assert_true(kept >= 4 && kept < g.n_rows);
  assert_true(s.calls > kept); /* per speed, not only per row */
  cylstab_mapgrid_report_free(&rep);
  cylstab_journal_free(j, 0);
  /* resumed on 3 threads */
  cylstab_journal_scan scan;
  assert_int_equal(cylstab_journal_open(path, "t", g.n_rows,
                                        CYLSTAB_MAPGRID_FIELDS, 1, &j, &scan,
                                        NULL),
                   CYLSTAB_OK);
  assert_int_equal(scan.n_records, kept);
  cylstab_mapgrid_run_opts ro3 = {3, NULL, NULL, NULL};
  assert_int_equal(cylstab_mapgrid_run(&g, &p, &o, &ro3, j, &rep, &d),
                   CYLSTAB_OK);
  assert_int_equal(rep.n_resumed, kept);
  assert_int_equal(rep.n_computed, g.n_rows - kept);
  cylstab_mapgrid_report_free(&rep);
  char *resumed = grid_csv(&g, j);
  assert_string_equal(one, resumed);
  cylstab_journal_free(j, 1);
  free(one);
  free(two);
  free(three);
  free(resumed);
}

/* A row whose solver fails (a vanishing cubic damping with no divergence
 * bound: the state overflows, the right-hand side turns non-finite) is
 * reported with its label; the other rows are computed and journaled. */
static void grid_run_should_keep_the_rows_that_succeed(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  p.delta = 1e-12;
  cylstab_map_opts o = small_opts(&p);
  o.nu_b = 2.45;
  o.sweep = CYLSTAB_SWEEP_UP;
  cylstab_mapgrid g;
  cylstab_mapgrid_init(&g);
  add(&g, "diverge_bound", 10, 1e300, 5e299);
  assert_int_equal(g.n_rows, 3);
  cylstab_journal *j = NULL;
  assert_int_equal(cylstab_journal_open(NULL, "t", g.n_rows,
                                        CYLSTAB_MAPGRID_FIELDS, 0, &j, NULL,
                                        NULL),
                   CYLSTAB_OK);
  cylstab_mapgrid_run_opts ro = {2, NULL, NULL, NULL};
  cylstab_mapgrid_report rep;
  cylstab_diag d;
  assert_int_equal(cylstab_mapgrid_run(&g, &p, &o, &ro, j, &rep, &d),
                   CYLSTAB_ERR_SOLVER);
  assert_int_equal(rep.n_failed, 2);
  assert_int_equal(rep.failed[0].row, 1);
  assert_int_equal(rep.failed[1].row, 2);
  assert_int_equal(rep.failed[0].rank, -1);
  assert_true(rep.failed[0].status < 0);
  assert_non_null(strstr(rep.failed[0].message, "diverge_bound=5e+299: "));
  assert_true(cylstab_journal_has(j, 0));
  assert_false(cylstab_journal_has(j, 1));
  assert_int_equal(rep.n_computed, 1);
  cylstab_mapgrid_report_free(&rep);
  cylstab_journal_free(j, 1);
}

/* Bad rows are found before any work, naming the row: a value outside its
 * key's range is refused by the axis's key range at the row, a value that
 * breaks a rule between keys by validation, a value that breaks a map
 * option by the map's check. */
static void grid_check_should_name_the_bad_row(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  cylstab_map_opts o = small_opts(&p);
  const struct {
    const char *key;
    double a, b, step;
    const char *says;
  } cases[] = {
      {"Jy", -0.01, 0.05, 0.01, "row Jy=-0.01"},
      {"settle_t_max", 150, 400, 250, "row settle_t_max=150"},
      {"settle_window", 0.5, 100, 99.5, "settle_window=0.5: settle_window"},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    cylstab_mapgrid g;
    cylstab_mapgrid_init(&g);
    add(&g, cases[c].key, cases[c].a, cases[c].b, cases[c].step);
    cylstab_diag d;
    cylstab_diag_clear(&d);
    assert_int_equal(cylstab_mapgrid_check(&g, &p, &o, &d), CYLSTAB_ERR_INPUT);
    if (strstr(d.message, cases[c].says) == NULL)
      print_error("'%s' lacks '%s'\n", d.message, cases[c].says);
    assert_non_null(strstr(d.message, cases[c].says));
  }
  cylstab_mapgrid g;
  cylstab_mapgrid_init(&g);
  add(&g, "Jy", 0.05, 0.07, 0.01);
  assert_int_equal(cylstab_mapgrid_check(&g, &p, &o, NULL), CYLSTAB_OK);
  /* the description names every setting but the axis's own key */
  char *run = NULL;
  assert_int_equal(cylstab_mapgrid_describe(&g, &p, &o, &run), CYLSTAB_OK);
  assert_non_null(strstr(run, "\npar=Jy=0.05:0.07:0.01\n"));
  assert_non_null(strstr(run, "\nsweep=both\n"));
  assert_non_null(strstr(run, "\ndelta=88\n"));
  assert_null(strstr(run, "\nJy="));
  free(run);
}

/* A journal record with a valid checksum but not the row's content was
 * trusted. The check: a row's own fields pass; the same fields under
 * another row, a line cut out, a line added, an empty field and text that
 * is no CSV of the row are refused, each with its reason. */
static void record_check_should_accept_only_the_rows_own(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_map_opts o = small_opts(&p);
  cylstab_mapgrid g;
  cylstab_mapgrid_init(&g);
  add(&g, "Jy", 0.05, 0.06, 0.01);
  char *fields[CYLSTAB_MAPGRID_FIELDS];
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_mapgrid_run_row(&g, &p, &o, 1, 1, fields, &d),
                   CYLSTAB_OK);
  cylstab_mapgrid_checker c;
  cylstab_mapgrid_checker_init(&c, &g, &o);
  assert_int_equal(c.lines, 14); /* 7 speeds, both sweeps */
  const char *why = NULL;
  const char *f[CYLSTAB_MAPGRID_FIELDS] = {fields[0], fields[1], fields[2]};
  assert_int_equal(cylstab_mapgrid_check_record(1, f, &c, &why), 0);
  assert_int_not_equal(cylstab_mapgrid_check_record(0, f, &c, &why), 0);
  assert_string_equal(why, "a CSV line that is not of the record's row");
  /* the first line cut out, then the last line twice */
  const char *second = strchr(fields[0], '\n') + 1;
  f[0] = second;
  assert_int_not_equal(cylstab_mapgrid_check_record(1, f, &c, &why), 0);
  assert_string_equal(why, "not the row's number of lines");
  size_t n = strlen(fields[0]);
  char *more = malloc(2 * n + 1);
  assert_non_null(more);
  memcpy(more, fields[0], n);
  memcpy(more + n, second, strlen(second) + 1);
  f[0] = more;
  assert_int_not_equal(cylstab_mapgrid_check_record(1, f, &c, &why), 0);
  assert_string_equal(why, "not the row's number of lines");
  free(more);
  f[0] = "";
  assert_int_not_equal(cylstab_mapgrid_check_record(1, f, &c, &why), 0);
  assert_string_equal(why, "an empty CSV field");
  f[0] = "GARBAGE\nMORE,1,2";
  assert_int_not_equal(cylstab_mapgrid_check_record(1, f, &c, &why), 0);
  f[0] = fields[0];
  f[2] = "";
  assert_int_not_equal(cylstab_mapgrid_check_record(1, f, &c, &why), 0);
  assert_string_equal(why, "an empty summary field");
  cylstab_mapgrid_fields_free(fields);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(record_check_should_accept_only_the_rows_own),
      cmocka_unit_test(grid_axis_should_refuse_bad_ranges),
      cmocka_unit_test(grid_values_should_be_the_typed_decimals),
      cmocka_unit_test(grid_row_should_be_the_map_with_the_value_set),
      cmocka_unit_test(grid_run_should_not_depend_on_threads_or_resume),
      cmocka_unit_test(grid_run_should_keep_the_rows_that_succeed),
      cmocka_unit_test(grid_check_should_name_the_bad_row),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
