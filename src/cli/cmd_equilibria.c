/* cylstab equilibria: every equilibrium of system (10) at one speed, found
 * with KINSOL from a grid of sideslip starts, deduplicated. */
#include "cli.h"
#include "model_impl.h"
#include "verbs.h"

#include "cylstab/cylinder/equilibria.h"
#include "cylstab/cylinder/model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab equilibria (--nu X | --velocity V) [--beta-range A:B]\n"
    "       cylstab equilibria --model FILE.so [--y0 LIST]... [--set "
    "NAME=V]...\n"
    "                          [--starts N] [--json] [--params FILE] "
    "[--set K=V]...\n\n"
    "Every equilibrium of the equations of motion (system 10, or the "
    "large-angle\n"
    "model with --set model=large) at one speed with\n"
    "the sideslip beta in [A, B]: KINSOL (Newton, analytic Jacobian) from N\n"
    "starting points on that range, plus the trivial state; roots closer "
    "than\n"
    "eq_dedup_tol are one. Output: CSV on standard output with the columns\n"
    "  theta,dtheta,gamma,dgamma,beta,dbeta,residual,trivial,starts\n"
    "(angles in rad; residual = max-norm of the right-hand side there, the\n"
    "yaw equation divided by its aerodynamic moment R1 nu^2, compared with\n"
    "eq_tol;\n"
    "starts = how many starting points converged to it); the speed and the\n"
    "search are summed up on standard error.\n\n"
    "  --nu X            dimensionless flow speed v/sqrt(g l), > 0\n"
    "  --velocity V      flow speed in m/s, > 0\n"
    "  --beta-range A:B  sideslip range, rad (default eq_beta_lo:eq_beta_hi "
    "=\n"
    "                    -1.2:1.2)\n"
    "  --starts N        starting points (default eq_starts = 97)\n"
    "  --json            instead of the CSV: {\"nu\", \"velocity_ms\", "
    "\"beta_range\":\n"
    "                    [A, B], \"starts\", \"not_converged\", "
    "\"equilibria\": [{theta,\n"
    "                    dtheta, gamma, dgamma, beta, dbeta, residual, "
    "trivial,\n"
    "                    starts}]}\n"
    "  --model FILE.so   a model of one's own (docs/library.md section 6) "
    "instead:\n"
    "                    Newton from each --y0 LIST (repeatable; default the "
    "origin),\n"
    "                    --set NAME=V its parameters; columns its state "
    "names,\n"
    "                    residual, starts (JSON: {\"model\", \"starts\", "
    "\"not_converged\",\n"
    "                    \"equilibria\"}); --nu, --velocity do not apply\n"
    "Tolerances: eq_tol (accepted residual), eq_max_iter, eq_dedup_tol "
    "([solver]).\n" CLI_COMMON_HELP;

typedef struct equilibria_args {
  cylstab_speed speed;
  double beta_lo, beta_hi;
  long n_starts;
} equilibria_args;

typedef struct equilibria_result {
  cylstab_equilibrium *eq;
  size_t n, n_failed;
} equilibria_result;

static int equilibria_parse(cli_ctx *ctx, int argc, char **argv,
                            equilibria_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *beta_arg = NULL,
             *starts_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("beta-range", &beta_arg),
      CLI_ARG("starts", &starts_arg),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &a->speed, NULL)) !=
      CLI_OK)
    return rc;
  a->beta_lo = ctx->params.eq_beta_lo;
  a->beta_hi = ctx->params.eq_beta_hi;
  if (beta_arg != NULL &&
      (rc = cli_parse_interval(
           ctx, "--beta-range", beta_arg, 0, &a->beta_lo, &a->beta_hi,
           "expected A:B (the grid is --starts)")) != CLI_OK)
    return rc;
  a->n_starts = ctx->params.eq_starts;
  if (starts_arg != NULL) {
    double v;
    if ((rc = cli_parse_double(ctx, "--starts", starts_arg, &v)) != CLI_OK)
      return rc;
    if (!(v >= 2.0 && v <= 1e6 && v == floor(v)))
      return cli_error(ctx, CLI_USAGE,
                       "--starts %s: expected an integer in [2, 1e6]",
                       starts_arg);
    a->n_starts = (long)v;
  }
  return CLI_OK;
}

static int equilibria_run(const cli_ctx *ctx, const equilibria_args *a,
                          equilibria_result *r) {
  cylstab_model model;
  int rc = cli_model_init(ctx, &model);
  if (rc != CLI_OK)
    return rc;
  cylstab_equilibria_opts eo;
  cylstab_equilibria_opts_from_params(&ctx->params, &eo);
  size_t cap = (size_t)a->n_starts + 1;
  r->eq = calloc(cap, sizeof *r->eq);
  if (r->eq == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory");
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_equilibria_model_find(
      &model, a->speed.nu, a->beta_lo, a->beta_hi, (size_t)a->n_starts, &eo,
      r->eq, cap, &r->n, &r->n_failed, &diag);
  return st == CYLSTAB_OK ? CLI_OK : cli_lib_error(ctx, st, &diag);
}

static const char *const state_names[CYLSTAB_NSTATE] = {
    "theta", "dtheta", "gamma", "dgamma", "beta", "dbeta"};

static int equilibria_print(const cli_ctx *ctx, const equilibria_args *a,
                            const equilibria_result *r) {
  cli_error(ctx, CLI_OK,
            "note: equilibria at nu = %s (v = %s m/s): beta in [%s, %s], %ld "
            "starts + the trivial state, %zu did not converge; %zu distinct",
            cli_n(a->speed.nu).s, cli_n(a->speed.velocity).s,
            cli_n(a->beta_lo).s, cli_n(a->beta_hi).s, a->n_starts, r->n_failed,
            r->n);
  if (ctx->json) {
    cJSON *j = cJSON_CreateObject();
    cJSON_AddNumberToObject(j, "nu", a->speed.nu);
    cJSON_AddNumberToObject(j, "velocity_ms", a->speed.velocity);
    double range[2] = {a->beta_lo, a->beta_hi};
    cJSON_AddItemToObject(j, "beta_range", cJSON_CreateDoubleArray(range, 2));
    cJSON_AddNumberToObject(j, "starts", (double)a->n_starts);
    cJSON_AddNumberToObject(j, "not_converged", (double)r->n_failed);
    cJSON *arr = cJSON_AddArrayToObject(j, "equilibria");
    for (size_t i = 0; i < r->n; i++) {
      cJSON *o = cJSON_CreateObject();
      for (int k = 0; k < CYLSTAB_NSTATE; k++)
        cJSON_AddNumberToObject(o, state_names[k], r->eq[i].x[k] + 0.0);
      cJSON_AddNumberToObject(o, "residual", r->eq[i].residual);
      cJSON_AddBoolToObject(o, "trivial", r->eq[i].trivial);
      cJSON_AddNumberToObject(o, "starts", (double)r->eq[i].n_starts);
      cJSON_AddItemToArray(arr, o);
    }
    return cli_print_json(ctx, j);
  }
  printf("theta,dtheta,gamma,dgamma,beta,dbeta,residual,trivial,starts\n");
  cli_csv c;
  cli_csv_begin(&c, stdout);
  for (size_t i = 0; i < r->n; i++) {
    for (int k = 0; k < CYLSTAB_NSTATE; k++)
      cli_csv_num(&c, r->eq[i].x[k] + 0.0); /* no -0 */
    cli_csv_num(&c, r->eq[i].residual);
    cli_csv_int(&c, r->eq[i].trivial);
    cli_csv_int(&c, (long)r->eq[i].n_starts);
    cli_csv_end(&c);
  }
  return CLI_OK;
}

int cli_cmd_equilibria(int argc, char **argv) {
  if (cli_wants_model(argc, argv))
    return cli_equilibria_model(argc, argv, help);
  cli_ctx ctx;
  cli_init(&ctx, "equilibria", argc);
  equilibria_args a;
  memset(&a, 0, sizeof a);
  equilibria_result r = {NULL, 0, 0};
  int rc = equilibria_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = equilibria_run(&ctx, &a, &r);
  if (rc == CLI_OK)
    rc = equilibria_print(&ctx, &a, &r);
  free(r.eq);
  return cli_finish(&ctx, rc);
}
