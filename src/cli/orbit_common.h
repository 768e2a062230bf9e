/* Pieces shared by the periodic-orbit verbs (orbit, continue): the model
 * and the shooting solver, the --from sim start, and the output of one
 * orbit as a CSV row or a JSON object. */
#ifndef CYLSTAB_CLI_ORBIT_COMMON_H
#define CYLSTAB_CLI_ORBIT_COMMON_H

#include "cli.h"

#include "cylstab/model.h"
#include "cylstab/periodic.h"

#include <cjson/cJSON.h>
#include <stdio.h>

typedef struct cli_orbit_env {
  cylstab_model model;
  cylstab_ode ode;
  cylstab_periodic_opts popts;
  cylstab_shooter *s;
} cli_orbit_env;

/* Model and shooter from ctx->params (rejects the printed table: its jumps
 * make shooting ill-posed). Prints the error; returns a CLI exit code. */
int cli_orbit_setup(const cli_ctx *ctx, double nu, cli_orbit_env *env);
void cli_orbit_teardown(cli_orbit_env *env);

/* Simulate from y0 at nu, take the period from the section crossings and
 * solve; prints the error (exit code 1) on failure. */
int cli_orbit_from_sim(const cli_ctx *ctx, cli_orbit_env *env, double nu,
                       const double *y0, cylstab_orbit *o);

/* The CSV columns of one orbit (no newline at the end of the header). */
void cli_orbit_csv_header(FILE *f);
void cli_orbit_csv_row(FILE *f, const cylstab_model *model,
                       const cylstab_orbit *o, const char *label, double angle);

/* The JSON object of one orbit (NULL when out of memory). */
cJSON *cli_orbit_json(const cylstab_model *model, const cylstab_orbit *o);

/* Half peak-to-peak of component k. */
double cli_orbit_amp(const cylstab_orbit *o, int k);

#endif
