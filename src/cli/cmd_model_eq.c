/* cylstab equilibria --model and stability --model: a plugin's equilibria
 * from starting states by Newton (cylstab/core/equilibria.h) and the
 * linear stability of one (eigenvalues, Routh-Hurwitz). */
#include "cli.h"
#include "model_impl.h"

#include "cylstab/core/equilibria.h"
#include "cylstab/core/linalg.h"
#include "cylstab/core/plugin.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Most --y0 starts. */
#define MAX_STARTS 64

typedef struct me_args {
  const char *model_path;
  cylstab_plugin_model *plug;
  const char *y0_list[MAX_STARTS];
  size_t n_y0;
} me_args;

/* Options of both verbs: --model, --y0 (repeatable for equilibria). */
static int me_parse(cli_ctx *ctx, int argc, char **argv, const char *help,
                    size_t max_y0, me_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("model", &a->model_path),
      CLI_LIST("y0", a->y0_list, &a->n_y0, max_y0),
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
  if (nu_arg != NULL || vel_arg != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "%s: the flow speed does not apply to --model %s (the "
                     "model %s has parameters of its own: --set NAME=V)",
                     nu_arg != NULL ? "--nu" : "--velocity", a->model_path,
                     a->plug->pl->name);
  return CLI_OK;
}

/* The starts: every --y0, or the origin. */
static int me_starts(const cli_ctx *ctx, const me_args *a, double *y,
                     size_t *n_starts) {
  size_t n = a->plug->pl->n;
  *n_starts = a->n_y0 > 0 ? a->n_y0 : 1;
  memset(y, 0, *n_starts * n * sizeof *y);
  for (size_t i = 0; i < a->n_y0; i++) {
    int rc = cli_parse_vector(ctx, "--y0", a->y0_list[i], n, y + i * n);
    if (rc != CLI_OK)
      return rc;
  }
  return CLI_OK;
}

static int me_solver(const cli_ctx *ctx, size_t n,
                     cylstab_equilibria_solver **s) {
  cylstab_equilibria_opts eo;
  cylstab_equilibria_opts_default(&eo);
  eo.ftol = ctx->params.eq_tol;
  eo.max_iter = ctx->params.eq_max_iter;
  eo.dedup_tol = ctx->params.eq_dedup_tol;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_equilibria_solver_create(n, &eo, s, &diag);
  return st == CYLSTAB_OK ? CLI_OK : cli_lib_error(ctx, st, &diag);
}

int cli_equilibria_model(int argc, char **argv, const char *help) {
  cli_ctx ctx;
  cli_init(&ctx, "equilibria", argc);
  me_args a;
  memset(&a, 0, sizeof a);
  cylstab_equilibria_solver *s = NULL;
  double *y = NULL, *roots = NULL, *res = NULL;
  size_t *hits = NULL, n_roots = 0, n_starts = 0, failed = 0;
  int rc = me_parse(&ctx, argc, argv, help, MAX_STARTS, &a);
  size_t n = rc == CLI_OK ? a.plug->pl->n : 0;
  if (rc == CLI_OK) {
    y = malloc(MAX_STARTS * n * sizeof *y);
    roots = malloc(MAX_STARTS * n * sizeof *roots);
    res = malloc(MAX_STARTS * sizeof *res);
    hits = malloc(MAX_STARTS * sizeof *hits);
    if (y == NULL || roots == NULL || res == NULL || hits == NULL)
      rc = cli_error(&ctx, CLI_FAIL, "out of memory");
  }
  if (rc == CLI_OK)
    rc = me_starts(&ctx, &a, y, &n_starts);
  if (rc == CLI_OK)
    rc = me_solver(&ctx, n, &s);
  if (rc == CLI_OK) {
    cylstab_ode ode;
    cylstab_plugin_ode(a.plug, 0, &ode);
    for (size_t i = 0; i < n_starts; i++) {
      double *x = roots + n_roots * n, r;
      cylstab_diag diag;
      cylstab_diag_clear(&diag);
      if (cylstab_equilibria_solve(s, &ode, y + i * n, x, &r, NULL, &diag) !=
          CYLSTAB_OK) {
        failed++;
        continue;
      }
      size_t k = 0;
      for (; k < n_roots; k++) {
        double d = 0.0;
        for (size_t c = 0; c < n; c++)
          d = fmax(d, fabs(roots[k * n + c] - x[c]));
        if (d <= ctx.params.eq_dedup_tol)
          break;
      }
      if (k < n_roots) {
        hits[k]++;
      } else {
        res[n_roots] = r;
        hits[n_roots++] = 1;
      }
    }
    cli_error(&ctx, CLI_OK,
              "note: equilibria of %s (--model %s): %zu starts, %zu did not "
              "converge, %zu found",
              a.plug->pl->name, a.model_path, n_starts, failed, n_roots);
    const char *const *names = a.plug->pl->state_names;
    if (ctx.json) {
      cJSON *j = cJSON_CreateObject();
      cJSON_AddStringToObject(j, "model", a.plug->pl->name);
      cJSON_AddNumberToObject(j, "starts", (double)n_starts);
      cJSON_AddNumberToObject(j, "not_converged", (double)failed);
      cJSON *arr = cJSON_AddArrayToObject(j, "equilibria");
      for (size_t k = 0; k < n_roots; k++) {
        cJSON *o = cJSON_CreateObject();
        for (size_t c = 0; c < n; c++)
          cJSON_AddNumberToObject(o, names[c], roots[k * n + c]);
        cJSON_AddNumberToObject(o, "residual", res[k]);
        cJSON_AddNumberToObject(o, "starts", (double)hits[k]);
        cJSON_AddItemToArray(arr, o);
      }
      rc = cli_print_json(&ctx, j);
    } else {
      cli_csv c;
      cli_csv_begin(&c, stdout);
      for (size_t k = 0; k < n; k++)
        cli_csv_str(&c, names[k]);
      cli_csv_str(&c, "residual");
      cli_csv_str(&c, "starts");
      cli_csv_end(&c);
      for (size_t k = 0; k < n_roots; k++) {
        cli_csv_begin(&c, stdout);
        for (size_t i = 0; i < n; i++)
          cli_csv_num(&c, roots[k * n + i]);
        cli_csv_num(&c, res[k]);
        cli_csv_int(&c, (long)hits[k]);
        cli_csv_end(&c);
      }
    }
  }
  cylstab_equilibria_solver_free(s);
  free(y);
  free(roots);
  free(res);
  free(hits);
  cylstab_plugin_close(a.plug);
  return cli_finish(&ctx, rc);
}

int cli_stability_model(int argc, char **argv, const char *help) {
  cli_ctx ctx;
  cli_init(&ctx, "stability", argc);
  me_args a;
  memset(&a, 0, sizeof a);
  cylstab_equilibria_solver *s = NULL;
  cylstab_eigen_work *ew = NULL;
  double *buf = NULL;
  size_t n_starts = 0;
  int rc = me_parse(&ctx, argc, argv, help, 1, &a);
  size_t n = rc == CLI_OK ? a.plug->pl->n : 0;
  if (rc == CLI_OK) {
    buf = malloc((2 * n + n * n + 2 * n + n + 1) * sizeof *buf);
    if (buf == NULL)
      rc = cli_error(&ctx, CLI_FAIL, "out of memory");
  }
  double *y0 = buf, *x = buf + n, *J = x + n, *wr = J + n * n, *wi = wr + n,
         *cp = wi + n;
  if (rc == CLI_OK)
    rc = me_starts(&ctx, &a, y0, &n_starts);
  if (rc == CLI_OK)
    rc = me_solver(&ctx, n, &s);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  cylstab_ode ode;
  double resid = NAN;
  if (rc == CLI_OK) {
    cylstab_plugin_ode(a.plug, 0, &ode);
    int st = cylstab_equilibria_solve(s, &ode, y0, x, &resid, NULL, &diag);
    if (st != CYLSTAB_OK)
      rc = cli_error(&ctx, CLI_FAIL,
                     "no equilibrium of %s near --y0 (Newton): %s",
                     a.plug->pl->name, diag.message);
  }
  if (rc == CLI_OK) {
    int st = cylstab_ode_jacobian(&ode, 0.0, x, J);
    if (st == CYLSTAB_OK)
      st = cylstab_eigen_work_create(n, &ew, &diag);
    if (st == CYLSTAB_OK)
      st = cylstab_eigen(ew, J, wr, wi, NULL, NULL, &diag);
    if (st != CYLSTAB_OK)
      rc = cli_lib_error(&ctx, st, &diag);
  }
  int n_unstable = 0, routh = -1;
  if (rc == CLI_OK) {
    for (size_t k = 0; k < n; k++)
      if (wr[k] > 0.0)
        n_unstable++;
    cylstab_routh ro;
    if (n <= CYLSTAB_ROUTH_MAX && cylstab_charpoly(J, n, cp, NULL) == 0 &&
        cylstab_routh_compute(cp, n, ctx.params.routh_zero_tol, &ro, NULL) == 0)
      routh = ro.sign_changes;
    const char *const *names = a.plug->pl->state_names;
    if (ctx.json) {
      cJSON *j = cJSON_CreateObject();
      cJSON_AddStringToObject(j, "model", a.plug->pl->name);
      cJSON *eq = cJSON_AddObjectToObject(j, "equilibrium");
      for (size_t k = 0; k < n; k++)
        cJSON_AddNumberToObject(eq, names[k], x[k]);
      cJSON_AddNumberToObject(j, "residual", resid);
      cJSON *ev = cJSON_AddArrayToObject(j, "eigenvalues");
      for (size_t k = 0; k < n; k++) {
        cJSON *pair = cJSON_CreateArray();
        cJSON_AddItemToArray(pair, cJSON_CreateNumber(wr[k]));
        cJSON_AddItemToArray(pair, cJSON_CreateNumber(wi[k]));
        cJSON_AddItemToArray(ev, pair);
      }
      cJSON_AddNumberToObject(j, "n_unstable", n_unstable);
      if (routh >= 0)
        cJSON_AddNumberToObject(j, "routh_sign_changes", routh);
      else
        cJSON_AddNullToObject(j, "routh_sign_changes");
      cJSON_AddBoolToObject(j, "stable", n_unstable == 0);
      rc = cli_print_json(&ctx, j);
    } else {
      printf("model %s, equilibrium", a.plug->pl->name);
      for (size_t k = 0; k < n; k++)
        printf(" %s = %s", names[k], cli_n(x[k]).s);
      printf(" (residual %s)\neigenvalues:\n", cli_n(resid).s);
      for (size_t k = 0; k < n; k++)
        printf("  %s, %s i\n", cli_n(wr[k]).s, cli_n(wi[k]).s);
      printf("%d with Re > 0", n_unstable);
      if (routh >= 0)
        printf(" (Routh-Hurwitz: %d sign changes)", routh);
      printf(": %s\n", n_unstable == 0 ? "stable" : "unstable");
    }
  }
  cylstab_eigen_work_free(ew);
  cylstab_equilibria_solver_free(s);
  free(buf);
  cylstab_plugin_close(a.plug);
  return cli_finish(&ctx, rc);
}
