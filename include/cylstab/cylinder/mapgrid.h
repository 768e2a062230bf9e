/* cylstab/cylinder/mapgrid.h — the regime map over a grid of parameters: for
 * each value of one numeric parameter, or each pair of values of two (a
 * "row"), the one-parameter map in nu of map.h with the same sweeps and
 * warm starts within each sweep.
 *
 * Rows: the values of each axis are the points of the decimal grid a + i
 * step <= b (cylstab_grid_point and cylstab_grid_count of integrate.h, as
 * the speeds: rounded to 15 significant digits, so that 0.03 + 5 x 0.001 is
 * the double 0.035 that `--set Jy=0.035` gives, not 0.034999999999999996;
 * and a value within 1e-9 step of zero is 0). With two axes the first is
 * the outer one: row = i0 n1 + i1.
 *
 * A row's work does not depend on where it runs: its parameters are the
 * base set with the row's values set (cylstab_params_set_number: a derived
 * R, R1, L_over_l set this way is given), its map options those of the
 * template with the members that come from the parameters taken from the
 * row's set (cylstab_map_opts_set_params: the row's key may be a setting of
 * the map such as settle_tol), and its map runs on its own. Its result is
 * text: the CSV lines of its map, each preceded by the row's values, and two
 * summaries (the band lines of `cylstab map` and a one-line form), the three
 * fields of its record in the journal (journal.h). The CSV of a grid is the
 * header and the rows' lines in row order, so it is the same byte for byte
 * whichever threads, processes or machines computed the rows, and whether
 * the run was interrupted and resumed. */
#ifndef CYLSTAB_CYLINDER_MAPGRID_H
#define CYLSTAB_CYLINDER_MAPGRID_H

#include "cylstab/core/errors.h"
#include "cylstab/core/journal.h"
#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/params.h"

#include <signal.h>
#include <stdio.h>

#define CYLSTAB_MAPGRID_MAX_AXES 2
#define CYLSTAB_MAPGRID_KEY_MAX 32

typedef struct cylstab_mapgrid_axis {
  char key[CYLSTAB_MAPGRID_KEY_MAX]; /* a numeric parameter */
  double a, b, step;
  size_t n; /* values */
} cylstab_mapgrid_axis;

typedef struct cylstab_mapgrid {
  size_t n_axes; /* 0 (one row: the one-parameter map), 1 or 2 */
  cylstab_mapgrid_axis axis[CYLSTAB_MAPGRID_MAX_AXES];
  size_t n_rows; /* the product of the axes' n */
} cylstab_mapgrid;

/* No axes: one row. */
void cylstab_mapgrid_init(cylstab_mapgrid *g);

/* Add the axis key = a:b:step. CYLSTAB_ERR_INPUT with the reason: a key
 * that is not numeric (cylstab_params_check_numeric: nu among them), a key
 * already an axis, a third axis, a, b or step not finite, b <= a (an empty
 * range), step <= 0, or more than max_rows rows with this axis (the
 * map_max_rows key). g is unchanged on failure. */
int cylstab_mapgrid_add_axis(cylstab_mapgrid *g, const char *key, double a,
                             double b, double step, size_t max_rows,
                             cylstab_diag *diag);

/* The value of axis k at row r (rounded as above). */
double cylstab_mapgrid_value(const cylstab_mapgrid *g, size_t row, size_t k);

/* "Jy=0.033" or "mu=1.5, delta=100" (shortest round-trip numbers); "" for
 * a grid without axes. */
void cylstab_mapgrid_row_label(const cylstab_mapgrid *g, size_t row, char *buf,
                               size_t len);

/* The parameters of a row: base with the row's values set. A value outside
 * its key's range, or a set that fails cylstab_params_validate:
 * CYLSTAB_ERR_INPUT naming the row. */
int cylstab_mapgrid_row_params(const cylstab_mapgrid *g,
                               const cylstab_params *base, size_t row,
                               cylstab_params *out, cylstab_diag *diag);

/* Every row checked before any is computed: its parameters, its model and
 * its map options (cylstab_map_opts_check), so that bad input is refused
 * before any work, naming the first bad row. */
int cylstab_mapgrid_check(const cylstab_mapgrid *g, const cylstab_params *base,
                          const cylstab_map_opts *tmpl, cylstab_diag *diag);

/* The description of a run (grid, speeds, sweep, options, every
 * parameter but the axes' own), one `key=value` per line: the journal's
 * run description, so that a journal is resumed only by the same run (any
 * number of threads or processes). *out: malloc'd text. */
int cylstab_mapgrid_describe(const cylstab_mapgrid *g,
                             const cylstab_params *base,
                             const cylstab_map_opts *tmpl, char **out);

/* The fields of a row's record. */
enum {
  CYLSTAB_MAPGRID_FIELD_CSV = 0,     /* its CSV lines, each ending in \n */
  CYLSTAB_MAPGRID_FIELD_BANDS = 1,   /* cylstab_map_write_summary */
  CYLSTAB_MAPGRID_FIELD_COMPACT = 2, /* cylstab_map_write_compact */
  CYLSTAB_MAPGRID_FIELDS = 3
};

/* Compute row r: its map (threads threads over its sweeps), then the
 * fields (malloc'd; free with cylstab_mapgrid_fields_free). tmpl's progress
 * and cancel are used as they are. A failure of its map is returned with
 * the row's label in diag; fields are then NULL. */
int cylstab_mapgrid_run_row(const cylstab_mapgrid *g,
                            const cylstab_params *base,
                            const cylstab_map_opts *tmpl, size_t row,
                            int threads, char *fields[CYLSTAB_MAPGRID_FIELDS],
                            cylstab_diag *diag);
void cylstab_mapgrid_fields_free(char *fields[CYLSTAB_MAPGRID_FIELDS]);

/* What a row's journal record must hold, for cylstab_journal_open_checked
 * (user: a cylstab_mapgrid_checker, outliving the journal): the row's CSV
 * lines, as many as its map has points (cylstab_map_points of the
 * template), each ending in a newline and beginning with the row's values
 * as the row writes them, and both summaries non-empty. A record with a
 * valid checksum but other content (another row's lines, lines cut out, an
 * empty field, "035" for row 35) is a damaged line, its row computed
 * again. */
typedef struct cylstab_mapgrid_checker {
  const cylstab_mapgrid *g;
  size_t lines; /* CSV lines of every row */
} cylstab_mapgrid_checker;

void cylstab_mapgrid_checker_init(cylstab_mapgrid_checker *c,
                                  const cylstab_mapgrid *g,
                                  const cylstab_map_opts *tmpl);
int cylstab_mapgrid_check_record(size_t row, const char *const *fields,
                                 void *user, const char **why);

/* Progress of a grid run: rows and speed runs done of the total, those
 * found in the journal at the start among them (not computed by this run,
 * so not counted in a rate). */
typedef struct cylstab_mapgrid_progress {
  size_t rows_done, rows_total, rows_resumed;
  size_t points_done, points_total, points_resumed;
} cylstab_mapgrid_progress;

/* Called from one thread at a time, after every speed run. */
typedef void (*cylstab_mapgrid_progress_fn)(const cylstab_mapgrid_progress *pr,
                                            void *user);

/* A row that failed: which, where it ran (its MPI rank; -1 for the threads
 * of one process), why (the message names the row). */
typedef struct cylstab_mapgrid_failure {
  size_t row;
  int rank;
  int status;
  char message[320];
} cylstab_mapgrid_failure;

typedef struct cylstab_mapgrid_report {
  size_t n_resumed;  /* rows found in the journal */
  size_t n_computed; /* rows computed and journaled by this run */
  size_t n_failed;
  cylstab_mapgrid_failure *failed; /* n_failed, in row order (malloc'd) */
  size_t n_running;                /* interrupted: rows in progress then */
  size_t *running;                 /* their indices (malloc'd) */
  int *running_rank;               /* and ranks (MPI), or NULL */
} cylstab_mapgrid_report;

void cylstab_mapgrid_report_free(cylstab_mapgrid_report *rep);

/* Append a failure to rep (for drivers); CYLSTAB_ERR_NOMEM if it cannot. */
int cylstab_mapgrid_report_fail(cylstab_mapgrid_report *rep, size_t row,
                                int rank, int status, const char *message);

/* Sort the failures by row. */
void cylstab_mapgrid_report_sort(cylstab_mapgrid_report *rep);

typedef struct cylstab_mapgrid_run_opts {
  int threads;                          /* rows in parallel (>= 1) */
  cylstab_mapgrid_progress_fn progress; /* may be NULL */
  void *progress_user;
  const volatile sig_atomic_t *cancel; /* may be NULL */
} cylstab_mapgrid_run_opts;

/* Compute every row not yet in the journal j, rows in parallel on
 * ro->threads OpenMP threads (dynamic assignment, one row at a time; a
 * grid with a single row to do runs its sweeps on the threads instead),
 * each row appended to j when done. A row whose map fails is recorded in
 * rep and the others go on. Returns CYLSTAB_OK when every row is in the
 * journal; CYLSTAB_ERR_SOLVER when some rows failed (rep->failed);
 * CYLSTAB_INTERRUPTED on a cancel request (the rows done are in j, the
 * rows in progress in rep->running); CYLSTAB_ERR_IO when the journal
 * cannot be written (the run stops). rep: free with
 * cylstab_mapgrid_report_free. */
int cylstab_mapgrid_run(const cylstab_mapgrid *g, const cylstab_params *base,
                        const cylstab_map_opts *tmpl,
                        const cylstab_mapgrid_run_opts *ro, cylstab_journal *j,
                        cylstab_mapgrid_report *rep, cylstab_diag *diag);

/* The CSV of the grid from a journal holding every row: a header line of
 * the axes' keys and the map's columns, then the rows' lines in row order.
 * CYLSTAB_ERR_INPUT if a row is missing, CYLSTAB_ERR_IO if the journal or
 * the stream fails. */
int cylstab_mapgrid_write_csv(const cylstab_mapgrid *g, int floquet,
                              const cylstab_journal *j, FILE *f,
                              cylstab_diag *diag);

#endif
