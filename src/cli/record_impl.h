/* The gyroscope-record pieces shared by `record` and `compare`: options,
 * reading and analysis, printing. */
#ifndef CYLSTAB_CLI_RECORD_IMPL_H
#define CYLSTAB_CLI_RECORD_IMPL_H

#include "cli.h"

#include "cylstab/cylinder/record.h"

typedef struct record_args {
  const char *file;      /* the record (NULL: none given) */
  const char *calibrate; /* the swing record of --calibrate */
  cylstab_speed speed;
  int have_speed;
  cylstab_record_format fmt;
  cylstab_record_opts ro;
  double calib_periods;
  const char *columns, *axes; /* as given, for the report */
} record_args;

typedef struct record_result {
  cylstab_record rec;
  cylstab_record_analysis an;
  cylstab_calibration cal;
  cylstab_model model;
} record_result;

/* The options of record (extra: more options of the caller, may be NULL;
 * --calibrate accepted when allow_calibrate). FILE may be given as --in. */
int record_parse_opts(cli_ctx *ctx, int argc, char **argv, const char *help,
                      record_args *a, const cli_opt *extra,
                      int allow_calibrate);
int record_parse(cli_ctx *ctx, int argc, char **argv, const char *help,
                 record_args *a);
/* Read (FILE, or standard input for "-") and analyse, or calibrate. */
int record_run(const cli_ctx *ctx, const record_args *a, record_result *r);
int record_print(const cli_ctx *ctx, const record_args *a,
                 const record_result *r);
void record_result_free(record_result *r);

/* The warning when a model-based bias differs from its channel's plain
 * mean by more than the channel's noise (into buf), else NULL. */
const char *record_bias_warning(const cylstab_record_analysis *an, char *buf,
                                size_t len);
/* --gyro-scale (accel = 0) or --accel-scale (accel = 1) ARG: a number
 * within the plausible scales (CYLSTAB_REC_GYRO_SCALE_MIN ...), else
 * refused naming the option and the range (printed, CLI_USAGE). */
int record_parse_scale(const cli_ctx *ctx, const char *name, const char *arg,
                       int accel, double *out);

/* The assumptions of the analysis, one sentence each, NULL-terminated. */
extern const char *const record_assumptions[];

#endif
