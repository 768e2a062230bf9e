/* The CSV time series read by `cylstab classify`: a header naming its
 * columns, then rows of numbers. Kept apart from the verb so that a fuzz
 * harness (tests/fuzz/) reads exactly what the verb reads. */
#ifndef CYLSTAB_CLI_SERIES_CSV_H
#define CYLSTAB_CLI_SERIES_CSV_H

#include "cli.h"

#include <stdio.h>

/* The columns read, in this order; tau or t_s, gamma and beta are
 * required, the others optional. */
enum {
  CSV_COL_TAU,
  CSV_COL_TS,
  CSV_COL_GAMMA,
  CSV_COL_BETA,
  CSV_COL_DGAMMA,
  CSV_COL_DBETA,
  CSV_COL_THETA,
  CSV_N_COLS
};

/* The longest line read, bytes (a header of 7 names and a row of 11
 * numbers are a few hundred; the bound stops a file with no line ends, or
 * CR-only ones read as one line, from being held whole). */
#define CLI_CSV_MAX_LINE (1024 * 1024)

typedef struct cli_series_csv {
  size_t n, cap;
  double *v[CSV_N_COLS]; /* v[c] NULL when column c is not in the header */
  long idx[CSV_N_COLS];  /* field index of column c in the header, -1 */
} cli_series_csv;

/* Read the header and the rows of f (name for the messages) into r, in
 * one pass over each line (linear in the size of the file). Lines end
 * with LF, CR LF or CR alone. Blank lines are skipped. Refused, with the
 * line number (the error printed, CLI_USAGE): a NUL byte, a line longer
 * than CLI_CSV_MAX_LINE, more than max_rows rows, a missing column, a
 * short row, a cell that is not a finite number, a directory or a read
 * error. CLI_FAIL when out of memory. r is freed by cli_series_csv_free
 * whatever the result. */
int cli_series_csv_read(const cli_ctx *ctx, const char *name, FILE *f,
                        long max_rows, cli_series_csv *r);

void cli_series_csv_free(cli_series_csv *r);

/* The column names, in the order of the enum. */
extern const char *const cli_series_csv_names[CSV_N_COLS];

#endif
