/* Shared pieces of the periodic-orbit verbs. */
#include "orbit_common.h"

#include "cylstab/continuation.h"

#include <math.h>
#include <string.h>

int cli_orbit_setup(const cli_ctx *ctx, double nu, cli_orbit_env *env) {
  memset(env, 0, sizeof *env);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (ctx->params.aero == CYLSTAB_AERO_PRINTED)
    return cli_error(ctx, CLI_USAGE,
                     "aero = printed has jumps at |beta| = 0.27 and 0.34: "
                     "shooting and Floquet multipliers need a C^1 "
                     "right-hand side (use aero = piecewise, the default, "
                     "or linear)");
  int st = cylstab_model_init(&ctx->params, &env->model, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  cylstab_model_ode(&env->model, nu, &env->ode);
  cylstab_periodic_opts_from_params(&ctx->params, &env->popts);
  st = cylstab_shooter_create(&env->ode, &env->popts, &env->s, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  return CLI_OK;
}

void cli_orbit_teardown(cli_orbit_env *env) {
  cylstab_shooter_free(env->s);
  env->s = NULL;
}

int cli_orbit_from_sim(const cli_ctx *ctx, cli_orbit_env *env, double nu,
                       const double *y0, cylstab_orbit *o) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  memset(o, 0, sizeof *o);
  int st = cylstab_periodic_guess_sim(env->s, nu, y0, o, &diag);
  if (st == CYLSTAB_DIVERGED)
    return cli_error(ctx, CLI_FAIL,
                     "--from sim at nu = %.10g: the simulation left the "
                     "divergence bound (%g rad): no bounded orbit to start "
                     "from",
                     nu, env->popts.integ.bound);
  if (st != CYLSTAB_OK)
    return cli_error(ctx, st == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL,
                     "--from sim at nu = %.10g: %s", nu, diag.message);
  double T0 = o->period;
  st = cylstab_periodic_solve(env->s, o, &diag);
  if (st != CYLSTAB_OK)
    return cli_error(ctx, CLI_FAIL,
                     "no periodic orbit at nu = %.10g from the simulation's "
                     "period %.10g: %s",
                     nu, T0, diag.message);
  return CLI_OK;
}

double cli_orbit_amp(const cylstab_orbit *o, int k) {
  return 0.5 * (o->xmax[k] - o->xmin[k]);
}

void cli_orbit_csv_header(FILE *f) {
  fprintf(f, "nu,period,period_s,beta_amp,gamma_amp,theta_mean,"
             "max_abs_multiplier,n_unstable,stable,label,angle,"
             "trivial_multiplier_error,residual,newton_iters");
  for (int i = 1; i <= CYLSTAB_NSTATE; i++)
    fprintf(f, ",mu%d_re,mu%d_im", i, i);
}

void cli_orbit_csv_row(FILE *f, const cylstab_model *model,
                       const cylstab_orbit *o, const char *label,
                       double angle) {
  fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,%d,%s,", o->p,
          o->period, o->period / model->derived.w0,
          cli_orbit_amp(o, CYLSTAB_BETA), cli_orbit_amp(o, CYLSTAB_GAMMA),
          o->xmean[CYLSTAB_THETA], cylstab_orbit_max_nontrivial(o),
          o->n_unstable, o->stable, label);
  if (isfinite(angle))
    fprintf(f, "%.17g", angle);
  fprintf(f, ",%.17g,%.17g,%ld", o->trivial_error, o->residual,
          o->newton_iters);
  for (size_t i = 0; i < o->n; i++)
    fprintf(f, ",%.17g,%.17g", o->mult_re[i], o->mult_im[i]);
}

cJSON *cli_orbit_json(const cylstab_model *model, const cylstab_orbit *o) {
  cJSON *j = cJSON_CreateObject();
  if (j == NULL)
    return NULL;
  cJSON_AddNumberToObject(j, "nu", o->p);
  cJSON_AddNumberToObject(j, "period", o->period);
  cJSON_AddNumberToObject(j, "period_s", o->period / model->derived.w0);
  cJSON_AddNumberToObject(j, "beta_amp", cli_orbit_amp(o, CYLSTAB_BETA));
  cJSON_AddNumberToObject(j, "gamma_amp", cli_orbit_amp(o, CYLSTAB_GAMMA));
  cJSON_AddNumberToObject(j, "theta_mean", o->xmean[CYLSTAB_THETA]);
  cJSON *mu = cJSON_AddArrayToObject(j, "multipliers");
  for (size_t i = 0; mu != NULL && i < o->n; i++) {
    cJSON *pair = cJSON_CreateArray();
    cJSON_AddItemToArray(pair, cJSON_CreateNumber(o->mult_re[i]));
    cJSON_AddItemToArray(pair, cJSON_CreateNumber(o->mult_im[i]));
    cJSON_AddItemToArray(mu, pair);
  }
  cJSON_AddNumberToObject(j, "trivial_multiplier_error", o->trivial_error);
  cJSON_AddNumberToObject(j, "max_abs_multiplier",
                          cylstab_orbit_max_nontrivial(o));
  cJSON_AddNumberToObject(j, "n_unstable", (double)o->n_unstable);
  cJSON_AddBoolToObject(j, "stable", o->stable);
  cJSON_AddNumberToObject(j, "residual", o->residual);
  cJSON_AddNumberToObject(j, "newton_iters", (double)o->newton_iters);
  return j;
}
