/* Pieces shared by the periodic-orbit verbs (orbit, continue): the model
 * and the shooting solver, the --from sim start, and the output of one
 * orbit as a CSV row or a JSON object. */
#ifndef CYLSTAB_CLI_ORBIT_COMMON_H
#define CYLSTAB_CLI_ORBIT_COMMON_H

#include "cli.h"

#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/parmodel.h"

#include <cjson/cJSON.h>
#include <stdio.h>

typedef struct cli_orbit_env {
  cylstab_model model;
  cylstab_ode ode;
  cylstab_periodic_opts popts;
  cylstab_shooter *s;
  /* --par KEY (cli_orbit_setup_par): the ODE's parameter is KEY at the
   * fixed speed pm->nu (owned, freed by teardown); NULL: it is nu */
  cylstab_parmodel *pm;
} cli_orbit_env;

/* Model and shooter from ctx->params (rejects the printed table: its jumps
 * make shooting ill-posed). Prints the error; returns a CLI exit code. */
int cli_orbit_setup(const cli_ctx *ctx, double nu, cli_orbit_env *env);
void cli_orbit_teardown(cli_orbit_env *env);

/* The same with the ODE's parameter the numeric key `key` at the fixed
 * speed nu (cylstab_parmodel_ode), started at KEY = q. Then --from sim and
 * --from hopf below take their p (nu0, a, b) in KEY, and env->model is the
 * model at the KEY last set. */
int cli_orbit_setup_par(const cli_ctx *ctx, const char *key, double nu,
                        double q, cli_orbit_env *env);

/* The state of start at the ODE's parameter p (nu, or with --par the
 * KEY at the fixed speed: the conversion of Euler angles is made with the
 * model at KEY = p). Prints the error (cli_start_state). */
int cli_orbit_start_state(const cli_ctx *ctx, cli_orbit_env *env, double p,
                          const cli_start *start, double y[CYLSTAB_NSTATE]);

/* Simulate from start at nu, take the period from the section crossings
 * and solve; prints the error (exit code 1) on failure. */
int cli_orbit_from_sim(const cli_ctx *ctx, cli_orbit_env *env, double nu,
                       const cli_start *start, cylstab_orbit *o);

/* Start at the Hopf point of the trivial equilibrium on [a, b] nearest to
 * nu0 (cylstab_stability_hopf_model, grid hopf_step, refined to hopf_tol):
 * the cycle of the normal form with amplitude hopf_start_amp (max-norm of
 * its deviation from the equilibrium), at the nu the first Lyapunov
 * coefficient gives for it, then solved. The Hopf point into *h. Prints
 * the error; returns a CLI exit code. */
int cli_orbit_from_hopf(const cli_ctx *ctx, cli_orbit_env *env, double nu0,
                        double a, double b, cylstab_orbit *o,
                        cylstab_hopf_point *h);

/* The same, the reason of a failure written into why (nothing printed). */
int cli_orbit_from_hopf_quiet(const cli_ctx *ctx, cli_orbit_env *env,
                              double nu0, double a, double b, cylstab_orbit *o,
                              cylstab_hopf_point *h, char *why, size_t why_len);

/* The CSV columns of one orbit (no newline at the end of the header or the
 * row): nu, period (tau), period_s, yaw_amp and roll_amp (half
 * peak-to-peak of beta and gamma, rad), theta_mean, mu_max (largest
 * nontrivial |multiplier|), n_unstable, stable, label, angle (NS points;
 * nan otherwise), located, trivial_multiplier_error, residual,
 * newton_iters, mu1_re, mu1_im, ... */
void cli_orbit_csv_header(FILE *f);
void cli_orbit_csv_row(FILE *f, const cylstab_model *model,
                       const cylstab_orbit *o, const char *label, double angle,
                       int located);

/* The JSON object of one orbit (NULL when out of memory): the keys of the
 * CSV row, the multipliers as [re, im] pairs. */
cJSON *cli_orbit_json(const cylstab_model *model, const cylstab_orbit *o);

/* Half peak-to-peak of component k. */
double cli_orbit_amp(const cylstab_orbit *o, int k);

#endif
