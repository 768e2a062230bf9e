/* cylstab hopf --model FILE.so: the Hopf points of a plugin's equilibrium
 * along one of its parameters (cylstab/core/hopf.h's scan, the plugin as
 * the ODE of cylstab/core/plugin.h). */
#include "cli.h"
#include "hopf_impl.h"

#include "cylstab/core/hopf.h"
#include "cylstab/core/plugin.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_HOPF_MODEL = 256 };

typedef struct hm_args {
  const char *model_path, *par;
  cylstab_plugin_model *plug;
  size_t ipar;
  double a, b, step;
  double y0[CYLSTAB_PLUGIN_MAX_N];
} hm_args;

static int hm_parse(cli_ctx *ctx, int argc, char **argv, const char *help,
                    hm_args *a) {
  const char *range_arg = NULL, *y0_arg = NULL, *nu_arg = NULL, *vel_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("model", &a->model_path),
      CLI_ARG("par", &a->par),
      CLI_ARG("range", &range_arg),
      CLI_ARG("y0", &y0_arg),
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_OPTS_END,
  };
  int rc = CLI_OK;
  if (cli_parse_options(ctx, argc, argv, opts, help, &rc))
    return rc == CLI_OK ? CLI_STOP : rc;
  if ((rc = cli_plugin_load(ctx, a->model_path, &a->plug)) != CLI_OK)
    return rc;
  if ((rc = cli_load_params(ctx)) != CLI_OK)
    return rc;
  const cylstab_plugin *pl = a->plug->pl;
  if (nu_arg != NULL || vel_arg != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "%s: the flow speed does not apply to --model %s (the "
                     "model %s has parameters of its own: --set NAME=V)",
                     nu_arg != NULL ? "--nu" : "--velocity", a->model_path,
                     pl->name);
  if (a->par == NULL || range_arg == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--model needs --par NAME --range A:B[:STEP] (the "
                     "parameter of %s scanned)",
                     pl->name);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (cylstab_plugin_par_index(a->plug, a->par, &a->ipar, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
  double step;
  if ((rc = cli_parse_range(ctx, "--range", range_arg, 0, &a->a, &a->b,
                            &step)) != CLI_OK)
    return rc;
  a->step =
      isnan(step) ? (a->b - a->a) / (double)ctx->params.hopf_par_grid : step;
  if ((a->b - a->a) / a->step + 1.0 > (double)ctx->params.hopf_max_points)
    return cli_error(ctx, CLI_USAGE,
                     "--range %s: %.3g grid points, more than "
                     "hopf_max_points = %ld (raise STEP)",
                     range_arg, (a->b - a->a) / a->step + 1.0,
                     ctx->params.hopf_max_points);
  if (y0_arg != NULL)
    return cli_parse_vector(ctx, "--y0", y0_arg, pl->n, a->y0);
  return CLI_OK;
}

static cJSON *hm_json(const hm_args *a, const cylstab_hopf_point *hp,
                      size_t n) {
  cJSON *arr = cJSON_CreateArray();
  char dre[64];
  snprintf(dre, sizeof dre, "dre_d%s", a->par);
  for (size_t i = 0; arr != NULL && i < n; i++) {
    const cylstab_hopf_point *h = &hp[i];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, a->par, h->p);
    cJSON *x = cJSON_AddArrayToObject(o, "state");
    for (size_t k = 0; k < h->n; k++)
      cJSON_AddItemToArray(x, cJSON_CreateNumber(h->x[k]));
    cJSON_AddNumberToObject(o, "omega", h->omega);
    cJSON_AddNumberToObject(o, dre, h->dre_dp);
    cJSON_AddBoolToObject(o, "secondary", h->secondary);
    cJSON_AddNumberToObject(o, "l1", h->l1);
    cJSON_AddStringToObject(o, "criticality",
                            h->supercritical ? "supercritical" : "subcritical");
    cJSON_AddBoolToObject(o, "hurwitz_sign_change", h->hurwitz_sign_change);
    cJSON_AddItemToArray(arr, o);
  }
  return arr;
}

static void hm_csv(const hm_args *a, const cylstab_hopf_point *hp, size_t n) {
  printf("%s,omega,dre_d%s,secondary,l1,criticality,hurwitz_sign_change\n",
         a->par, a->par);
  cli_csv c;
  for (size_t i = 0; i < n; i++) {
    const cylstab_hopf_point *h = &hp[i];
    cli_csv_begin(&c, stdout);
    cli_csv_num(&c, h->p);
    cli_csv_num(&c, h->omega);
    cli_csv_num(&c, h->dre_dp);
    cli_csv_int(&c, h->secondary);
    cli_csv_num(&c, h->l1);
    cli_csv_str(&c, h->supercritical ? "supercritical" : "subcritical");
    cli_csv_int(&c, h->hurwitz_sign_change);
    cli_csv_end(&c);
  }
}

int cli_cmd_hopf_model(int argc, char **argv, const char *help) {
  cli_ctx ctx;
  cli_init(&ctx, "hopf", argc);
  hm_args a;
  memset(&a, 0, sizeof a);
  cylstab_hopf_point *hp = NULL;
  int rc = hm_parse(&ctx, argc, argv, help, &a);
  if (rc == CLI_OK && a.plug->pl->n > CYLSTAB_HOPF_MAX_N)
    rc = cli_error(&ctx, CLI_USAGE,
                   "--model %s: n = %zu states, the Hopf analysis takes at "
                   "most %d",
                   a.model_path, a.plug->pl->n, CYLSTAB_HOPF_MAX_N);
  size_t n_found = 0, n_kept = 0;
  if (rc == CLI_OK) {
    hp = calloc(MAX_HOPF_MODEL, sizeof *hp);
    if (hp == NULL)
      rc = cli_error(&ctx, CLI_FAIL, "out of memory");
  }
  if (rc == CLI_OK) {
    cylstab_hopf_opts ho;
    cylstab_hopf_opts_default(&ho);
    ho.p_tol = ctx.params.hopf_tol;
    ho.eq_ftol = ctx.params.eq_tol;
    ho.eq_max_iter = ctx.params.eq_max_iter;
    a.plug->par[a.ipar] = a.a;
    cylstab_ode ode;
    cylstab_plugin_ode(a.plug, a.ipar, &ode);
    size_t n_grid = (size_t)ceil((a.b - a.a) / a.step - 1e-9) + 1;
    if (n_grid < 2)
      n_grid = 2;
    cylstab_diag diag;
    cylstab_diag_clear(&diag);
    int st = cylstab_hopf_scan(&ode, a.a, a.b, n_grid, NULL, NULL, a.y0, &ho,
                               hp, MAX_HOPF_MODEL, &n_found, &diag);
    if (st != CYLSTAB_OK)
      rc = cli_lib_error(&ctx, st, &diag);
    n_kept = n_found < MAX_HOPF_MODEL ? n_found : MAX_HOPF_MODEL;
    if (rc == CLI_OK)
      cli_error(&ctx, CLI_OK,
                "note: Hopf points of the equilibrium of %s from y0, %s in "
                "[%s, %s], grid step %s, refined to %s: %zu found",
                a.plug->pl->name, a.par, cli_n(a.a).s, cli_n(a.b).s,
                cli_n(a.step).s, cli_n(ho.p_tol).s, n_found);
  }
  if (rc == CLI_OK) {
    if (ctx.json)
      rc = cli_print_json(&ctx, hm_json(&a, hp, n_kept));
    else
      hm_csv(&a, hp, n_kept);
  }
  free(hp);
  cylstab_plugin_close(a.plug);
  return cli_finish(&ctx, rc);
}
