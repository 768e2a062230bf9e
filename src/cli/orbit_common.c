/* Shared pieces of the periodic-orbit verbs. */
#include "orbit_common.h"

#include "cylstab/core/continuation.h"
#include "cylstab/cylinder/stability.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* The name of the ODE's parameter: nu, or the --par KEY. */
#define PNAME(env) ((env)->pm != NULL ? (env)->pm->key : "nu")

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
  int rc = cli_model_init(ctx, &env->model);
  if (rc != CLI_OK)
    return rc;
  cylstab_model_ode(&env->model, nu, &env->ode);
  cylstab_periodic_opts_from_params(&ctx->params, &env->popts);
  int st = cylstab_shooter_create(&env->ode, &env->popts, &env->s, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  return CLI_OK;
}

void cli_orbit_teardown(cli_orbit_env *env) {
  cylstab_shooter_free(env->s);
  env->s = NULL;
  free(env->pm);
  env->pm = NULL;
}

int cli_orbit_setup_par(const cli_ctx *ctx, const char *key, double nu,
                        double q, cli_orbit_env *env) {
  int rc = cli_orbit_setup(ctx, nu, env);
  if (rc != CLI_OK)
    return rc;
  cylstab_shooter_free(env->s);
  env->s = NULL;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  env->pm = malloc(sizeof *env->pm);
  if (env->pm == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory");
  int st = cylstab_parmodel_init(&ctx->params, key, nu, env->pm, &diag);
  if (st == CYLSTAB_OK)
    st = cylstab_parmodel_set(env->pm, q, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  cylstab_parmodel_ode(env->pm, q, &env->ode);
  st = cylstab_shooter_create(&env->ode, &env->popts, &env->s, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  env->model = env->pm->model;
  return CLI_OK;
}

int cli_orbit_start_state(const cli_ctx *ctx, cli_orbit_env *env, double p,
                          const cli_start *start, double y[CYLSTAB_NSTATE]) {
  if (env->pm == NULL)
    return cli_start_state(ctx, &env->model, p, start, y);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (cylstab_parmodel_set(env->pm, p, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "%s = %.10g: %s", env->pm->key, p,
                     diag.message);
  return cli_start_state(ctx, &env->pm->model, env->pm->nu, start, y);
}

int cli_orbit_from_sim(const cli_ctx *ctx, cli_orbit_env *env, double nu,
                       const cli_start *start, cylstab_orbit *o) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  memset(o, 0, sizeof *o);
  double y0[CYLSTAB_NSTATE];
  int rc = cli_orbit_start_state(ctx, env, nu, start, y0);
  if (rc != CLI_OK)
    return rc;
  int st = cylstab_periodic_guess_sim(env->s, nu, y0, o, &diag);
  if (st == CYLSTAB_DIVERGED)
    return cli_error(ctx, CLI_FAIL,
                     "--from sim at %s = %.10g: the simulation left the "
                     "divergence bound (%g rad): no bounded orbit to start "
                     "from",
                     PNAME(env), nu, env->popts.integ.bound);
  if (st != CYLSTAB_OK)
    return cli_error(ctx, st == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL,
                     "--from sim at %s = %.10g: %s", PNAME(env), nu,
                     diag.message);
  double T0 = o->period;
  st = cylstab_periodic_solve(env->s, o, &diag);
  if (st != CYLSTAB_OK)
    return cli_error(ctx, CLI_FAIL,
                     "no periodic orbit at %s = %.10g from the simulation's "
                     "period %.10g: %s",
                     PNAME(env), nu, T0, diag.message);
  return CLI_OK;
}

#define MAX_HOPF 64

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static int
why_set(int code, char *why, size_t len, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(why, len, fmt, ap);
  va_end(ap);
  return code;
}

int cli_orbit_from_hopf_quiet(const cli_ctx *ctx, cli_orbit_env *env,
                              double nu0, double a, double b, cylstab_orbit *o,
                              cylstab_hopf_point *h, char *why,
                              size_t why_len) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  ho.p_tol = ctx->params.hopf_tol;
  double step = env->pm != NULL ? (b - a) / (double)ctx->params.hopf_par_grid
                                : ctx->params.hopf_step;
  double n_grid = (b - a) / step + 1.0;
  if (env->pm == NULL && n_grid > (double)ctx->params.hopf_max_points)
    return why_set(CLI_USAGE, why, why_len,
                   "the Hopf scan of nu in [%s, %s] at hopf_step = %s needs "
                   "%.3g grid points, more than hopf_max_points = %ld (narrow "
                   "the range, or raise hopf_step or hopf_max_points)",
                   cli_n(a).s, cli_n(b).s, cli_n(ctx->params.hopf_step).s,
                   n_grid, ctx->params.hopf_max_points);
  cylstab_hopf_point *hp = calloc(MAX_HOPF, sizeof *hp);
  if (hp == NULL)
    return why_set(CLI_FAIL, why, why_len, "out of memory");
  size_t nf = 0;
  int st = env->pm != NULL
               ? cylstab_parmodel_hopf(env->pm, a, b, step, &ho, hp, MAX_HOPF,
                                       &nf, &diag)
               : cylstab_stability_hopf_model(&env->model, a, b, step, &ho, hp,
                                              MAX_HOPF, &nf, &diag);
  if (st != CYLSTAB_OK) {
    free(hp);
    return why_set(st == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL, why, why_len,
                   "%s", diag.message);
  }
  size_t ns = nf < MAX_HOPF ? nf : MAX_HOPF, best = ns;
  for (size_t i = 0; i < ns; i++)
    if (isfinite(hp[i].l1) && hp[i].l1 != 0.0 && isfinite(hp[i].dre_dp) &&
        hp[i].dre_dp != 0.0 &&
        (best == ns || fabs(hp[i].p - nu0) < fabs(hp[best].p - nu0)))
      best = i;
  if (best == ns) {
    free(hp);
    return why_set(CLI_FAIL, why, why_len,
                   "--from hopf: no Hopf point of the trivial equilibrium "
                   "with l1 != 0 for %s in [%g, %g] (%zu crossings found)",
                   env->pm != NULL ? env->pm->key : "nu", a, b, nf);
  }
  *h = hp[best];
  free(hp);
  /* under --par the points are in KEY at the fixed speed: say which */
  const char *pn = PNAME(env);
  char at[64] = "";
  if (env->pm != NULL)
    snprintf(at, sizeof at, " (at nu = %s)", cli_n(env->pm->nu).s);
  /* amplitude: x - x_H = 2 r Re(q e^{i phi}) has max-norm 2 r max|q_k| */
  double qmax = 0.0;
  for (size_t k = 0; k < h->n; k++)
    qmax = fmax(qmax, hypot(h->q_re[k], h->q_im[k]));
  double r = ctx->params.hopf_start_amp / (2.0 * qmax);
  /* r^2 = -dre_dp (p - p_H) / (omega l1) */
  double dp = -r * r * h->omega * h->l1 / h->dre_dp;
  double p = h->p + dp;
  if (!(p > a && p < b))
    return why_set(CLI_FAIL, why, why_len,
                   "--from hopf: the cycle of amplitude hopf_start_amp = "
                   "%g born at the Hopf point %s = %.10g lies at %s = "
                   "%.10g, outside the range [%g, %g]%s",
                   ctx->params.hopf_start_amp, pn, h->p, pn, p, a, b, at);
  memset(o, 0, sizeof *o);
  st = cylstab_periodic_guess_hopf(h, p, env->popts.segments, o, &diag);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(env->s, o, &diag);
  if (st != CYLSTAB_OK)
    return why_set(CLI_FAIL, why, why_len,
                   "--from hopf: no periodic orbit at %s = %.10g next to "
                   "the Hopf point %s = %.10g (l1 = %.6g)%s: %s",
                   pn, p, pn, h->p, h->l1, at, diag.message);
  return CLI_OK;
}

int cli_orbit_from_hopf(const cli_ctx *ctx, cli_orbit_env *env, double nu0,
                        double a, double b, cylstab_orbit *o,
                        cylstab_hopf_point *h) {
  char why[1024];
  int rc =
      cli_orbit_from_hopf_quiet(ctx, env, nu0, a, b, o, h, why, sizeof why);
  if (rc != CLI_OK)
    return cli_error(ctx, rc, "%s", why);
  return CLI_OK;
}

double cli_orbit_amp(const cylstab_orbit *o, int k) {
  return 0.5 * (o->xmax[k] - o->xmin[k]);
}

void cli_orbit_csv_header(FILE *f) {
  fprintf(f, "nu,period,period_s,yaw_amp,roll_amp,theta_mean,mu_max,"
             "n_unstable,stable,label,angle,located,trivial_multiplier_error,"
             "residual,newton_iters");
  for (int i = 1; i <= CYLSTAB_NSTATE; i++)
    fprintf(f, ",mu%d_re,mu%d_im", i, i);
}

void cli_orbit_csv_row(FILE *f, const cylstab_model *model,
                       const cylstab_orbit *o, const char *label, double angle,
                       int located) {
  cli_csv c;
  cli_csv_begin(&c, f);
  cli_csv_num(&c, o->p);
  cli_csv_num(&c, o->period);
  cli_csv_num(&c, o->period / model->derived.w0);
  cli_csv_num(&c, cli_orbit_amp(o, CYLSTAB_BETA));
  cli_csv_num(&c, cli_orbit_amp(o, CYLSTAB_GAMMA));
  cli_csv_num(&c, o->xmean[CYLSTAB_THETA]);
  cli_csv_num(&c, cylstab_orbit_max_nontrivial(o));
  cli_csv_int(&c, (long)o->n_unstable);
  cli_csv_int(&c, o->stable);
  cli_csv_str(&c, label);
  cli_csv_num(&c, angle); /* nan but at NS points */
  cli_csv_int(&c, located);
  cli_csv_num(&c, o->trivial_error);
  cli_csv_num(&c, o->residual);
  cli_csv_int(&c, o->newton_iters);
  for (size_t i = 0; i < o->n; i++) {
    cli_csv_num(&c, o->mult_re[i]);
    cli_csv_num(&c, o->mult_im[i]);
  }
}

cJSON *cli_orbit_json(const cylstab_model *model, const cylstab_orbit *o) {
  cJSON *j = cJSON_CreateObject();
  if (j == NULL)
    return NULL;
  cJSON_AddNumberToObject(j, "nu", o->p);
  cJSON_AddNumberToObject(j, "period", o->period);
  cJSON_AddNumberToObject(j, "period_s", o->period / model->derived.w0);
  cJSON_AddNumberToObject(j, "yaw_amp", cli_orbit_amp(o, CYLSTAB_BETA));
  cJSON_AddNumberToObject(j, "roll_amp", cli_orbit_amp(o, CYLSTAB_GAMMA));
  cJSON_AddNumberToObject(j, "theta_mean", o->xmean[CYLSTAB_THETA]);
  cJSON *mu = cJSON_AddArrayToObject(j, "multipliers");
  for (size_t i = 0; mu != NULL && i < o->n; i++) {
    cJSON *pair = cJSON_CreateArray();
    cJSON_AddItemToArray(pair, cJSON_CreateNumber(o->mult_re[i]));
    cJSON_AddItemToArray(pair, cJSON_CreateNumber(o->mult_im[i]));
    cJSON_AddItemToArray(mu, pair);
  }
  cJSON_AddNumberToObject(j, "trivial_multiplier_error", o->trivial_error);
  cJSON_AddNumberToObject(j, "mu_max", cylstab_orbit_max_nontrivial(o));
  cJSON_AddNumberToObject(j, "n_unstable", (double)o->n_unstable);
  cJSON_AddBoolToObject(j, "stable", o->stable);
  cJSON_AddNumberToObject(j, "residual", o->residual);
  cJSON_AddNumberToObject(j, "newton_iters", (double)o->newton_iters);
  return j;
}
