/* cylstab simulate --model FILE.so: a plugin's motion integrated with
 * CVODE (cylstab/core/integrate.h), the trajectory as CSV. */
#include "cli.h"
#include "simulate_impl.h"

#include "cylstab/core/integrate.h"
#include "cylstab/core/plugin.h"
#include "cylstab/cylinder/options.h"

#include <math.h>
#include <string.h>

typedef struct sm_args {
  const char *model_path, *out_path;
  cylstab_plugin_model *plug;
  double t_end, dt;
  double y0[CYLSTAB_PLUGIN_MAX_N];
} sm_args;

static int sm_parse(cli_ctx *ctx, int argc, char **argv, const char *help,
                    sm_args *a) {
  const char *tend_arg = NULL, *dt_arg = NULL, *y0_arg = NULL, *nu_arg = NULL,
             *vel_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("model", &a->model_path), CLI_ARG("out", &a->out_path),
      CLI_ARG("t-end", &tend_arg),      CLI_ARG("dt-out", &dt_arg),
      CLI_ARG("y0", &y0_arg),           CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),    CLI_OPTS_END,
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
  a->dt = 0.1;
  if ((rc = cli_require(ctx, tend_arg, "--t-end T is required (> 0)")) !=
          CLI_OK ||
      (rc = cli_parse_positive(ctx, "--t-end", tend_arg, &a->t_end)) != CLI_OK)
    return rc;
  if (dt_arg != NULL &&
      (rc = cli_parse_positive(ctx, "--dt-out", dt_arg, &a->dt)) != CLI_OK)
    return rc;
  if (floor(a->t_end / a->dt) + 1.0 > (double)ctx->params.series_max_rows)
    return cli_error(ctx, CLI_USAGE,
                     "--t-end/--dt-out = %.0f rows: more than "
                     "series_max_rows = %ld (raise --dt-out or "
                     "series_max_rows)",
                     floor(a->t_end / a->dt) + 1.0,
                     ctx->params.series_max_rows);
  if ((rc = cli_require(ctx, y0_arg,
                        "--y0 LIST is required with --model (the initial "
                        "state)")) != CLI_OK ||
      (rc = cli_parse_vector(ctx, "--y0", y0_arg, pl->n, a->y0)) != CLI_OK)
    return rc;
  if ((rc = cli_require(ctx, a->out_path, "--out FILE.csv is required")) !=
      CLI_OK)
    return rc;
  return cli_check_out(ctx, a->out_path);
}

typedef struct sm_sink {
  FILE *f;
  size_t n, rows;
} sm_sink;

static int sm_row(double t, const double *y, void *user) {
  sm_sink *s = user;
  cli_csv c;
  cli_csv_begin(&c, s->f);
  cli_csv_num(&c, t);
  for (size_t k = 0; k < s->n; k++)
    cli_csv_num(&c, y[k]);
  cli_csv_end(&c);
  s->rows++;
  return ferror(s->f) ? CYLSTAB_ERR_IO : CYLSTAB_OK;
}

int cli_simulate_model(int argc, char **argv, const char *help) {
  cli_ctx ctx;
  cli_init(&ctx, "simulate", argc);
  sm_args a;
  memset(&a, 0, sizeof a);
  int rc = sm_parse(&ctx, argc, argv, help, &a);
  double t_last = 0.0, y_last[CYLSTAB_PLUGIN_MAX_N] = {0};
  size_t rows = 0;
  if (rc == CLI_OK) {
    const cylstab_plugin *pl = a.plug->pl;
    cylstab_ode ode;
    cylstab_plugin_ode(a.plug, 0, &ode);
    cylstab_integrate_opts io;
    cylstab_integrate_opts_from_params(&ctx.params, &io);
    io.bound = 0.0; /* the bound is in the cylinder's radians */
    cli_out out;
    rc = cli_out_open(&ctx, a.out_path, &out);
    if (rc == CLI_OK) {
      cli_csv c;
      cli_csv_begin(&c, out.f);
      cli_csv_str(&c, "t");
      for (size_t k = 0; k < pl->n; k++)
        cli_csv_str(&c, pl->state_names[k]);
      cli_csv_end(&c);
      sm_sink sink = {out.f, pl->n, 0};
      cylstab_diag diag;
      cylstab_diag_clear(&diag);
      int st = cylstab_integrate_grid(&ode, &io, 0.0, a.y0, a.t_end, a.dt,
                                      sm_row, &sink, &t_last, y_last, &diag);
      rows = sink.rows;
      if (st == CYLSTAB_ERR_IO) {
        rc = cli_out_fail(&ctx, &out);
      } else if (st != CYLSTAB_OK) {
        cli_out_abort(&out);
        rc = cli_error(&ctx, st == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL,
                       "integration of %s (--model %s) failed after t = %s: "
                       "%s",
                       pl->name, a.model_path, cli_n(t_last).s, diag.message);
      } else {
        rc = cli_out_commit(&ctx, &out);
      }
    }
  }
  if (rc == CLI_OK && ctx.json) {
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "file", a.out_path);
    cJSON_AddNumberToObject(j, "rows", (double)rows);
    cJSON_AddStringToObject(j, "model", a.plug->pl->name);
    cJSON_AddNumberToObject(j, "t_end", t_last);
    cJSON *fs = cJSON_AddObjectToObject(j, "final_state");
    for (size_t k = 0; k < a.plug->pl->n; k++)
      cJSON_AddNumberToObject(fs, a.plug->pl->state_names[k], y_last[k]);
    rc = cli_print_json(&ctx, j);
  }
  cylstab_plugin_close(a.plug);
  return cli_finish(&ctx, rc);
}
