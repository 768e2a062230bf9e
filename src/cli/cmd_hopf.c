/* cylstab hopf: the Hopf points of the trivial equilibrium along nu. */
#include "cli.h"
#include "hopf_impl.h"
#include "verbs.h"

#include "cylstab/cylinder/parmodel.h"
#include "cylstab/cylinder/stability.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab hopf [--nu A:B[:STEP] | --velocity A:B[:STEP]] [--json]\n"
    "                    [--params FILE] [--set K=V]...\n"
    "       cylstab hopf --par KEY --range A:B[:STEP] (--nu X | --velocity V)\n"
    "                    [--json] [--params FILE] [--set K=V]...\n"
    "       cylstab hopf --model FILE.so --par NAME --range A:B[:STEP] "
    "[--y0 LIST]\n"
    "                    [--json] [--set NAME=V]...\n\n"
    "Hopf points of the trivial equilibrium (gamma = beta = 0) for nu in "
    "[A, B]:\n"
    "eigenvalues on a grid of step STEP (default hopf_step = 0.005), every\n"
    "complex pair followed from point to point, each sign change of its "
    "real\n"
    "part refined with Brent's method to hopf_tol (1e-10) in nu. CSV on "
    "standard\n"
    "output, one row per Hopf point (the search is summed up on standard "
    "error):\n"
    "  nu          nu_H; velocity_ms the speed in m/s\n"
    "  omega       crossing frequency Im lambda, 1/tau (freq_hz in Hz)\n"
    "  dre_dnu     transversality d(Re lambda)/d nu (> 0: loses stability "
    "as nu grows)\n"
    "  secondary   another pair already unstable there (0/1)\n"
    "  l1          first Lyapunov coefficient (Kuznetsov, <q,q> = 1)\n"
    "  criticality supercritical (l1 < 0, a stable cycle) or subcritical\n"
    "  mode        pitch / roll / yaw from the critical eigenvector\n"
    "  hurwitz_sign_change  whether Delta_5 changes sign across the crossing "
    "(the\n"
    "              Routh-Hurwitz view of the same event; 0/1)\n\n"
    "  --nu A:B[:STEP]   range of the dimensionless speed, 0 < A < B "
    "(default\n"
    "                    curve_nu_min:curve_nu_max, 0.5:3.5, at hopf_step)\n"
    "  --velocity A:B[:STEP]  the same in m/s (A, B, STEP divided by "
    "sqrt(g l));\n"
    "                    the output is still in nu and velocity_ms\n"
    "  --par KEY         scan the numeric parameter KEY (a key of `cylstab "
    "params`:\n"
    "                    delta, mu, Jy, mass, R1, ...; nu: the same as --nu)\n"
    "                    instead of nu, "
    "at the\n"
    "                    one speed --nu X (or --velocity V); a derived key "
    "(R, R1,\n"
    "                    L_over_l) set this way is given, the others stay\n"
    "  --range A:B[:STEP]  with --par: the range of KEY (A < B), grid STEP\n"
    "                    (default (B - A) / hopf_par_grid, 500 intervals); "
    "the rows\n"
    "                    get a column KEY after nu, and dre_dKEY (d Re "
    "lambda / d KEY)\n"
    "                    replaces dre_dnu\n"
    "  --json            a JSON list of objects with the same keys "
    "(secondary and\n"
    "                    hurwitz_sign_change as true/false) instead of the "
    "CSV\n"
    "  --model FILE.so   a model of one's own (docs/library.md section 6): "
    "the Hopf\n"
    "                    points of its equilibrium near --y0 (default the "
    "origin),\n"
    "                    followed by Newton along its parameter --par NAME "
    "over\n"
    "                    --range; --set NAME=V sets its parameters; the "
    "columns\n"
    "                    NAME,omega,dre_dNAME,secondary,l1,criticality,\n"
    "                    hurwitz_sign_change (JSON: also the state); --nu "
    "and\n"
    "                    --velocity do not apply\n"
    "Progress goes to standard error when it is a terminal.\n" CLI_COMMON_HELP;

enum { MAX_HOPF = 256 };

static void progress(size_t done, size_t total, void *ctx) {
  (void)ctx;
  if (done % 50 == 0 || done == total)
    fprintf(stderr, "\rcylstab: hopf: %zu of %zu grid points", done, total);
}

typedef struct hopf_args {
  double a, b, step;
  const char *par; /* --par KEY, or NULL: the scan is in nu */
  double nu;       /* with --par: the speed */
} hopf_args;

typedef struct hopf_result {
  cylstab_hopf_point *hp;
  cylstab_parmodel *pm; /* --par */
  size_t n_found, n_kept;
  double p_tol, v_scale, w0;
} hopf_result;

/* --par KEY --range A:B[:STEP] --nu X */
static int hopf_parse_par(cli_ctx *ctx, const char *range_arg,
                          const char *nu_arg, const char *vel_arg,
                          hopf_args *a) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (cylstab_params_check_numeric(a->par, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
  if (range_arg == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--par %s needs --range A:B[:STEP] (the range of %s)",
                     a->par, a->par);
  double step;
  int rc = cli_parse_range(ctx, "--range", range_arg, 0, &a->a, &a->b, &step);
  if (rc != CLI_OK)
    return rc;
  if ((rc = cli_check_par_range(ctx, a->par, a->a, a->b, range_arg)) != CLI_OK)
    return rc;
  a->step =
      isnan(step) ? (a->b - a->a) / (double)ctx->params.hopf_par_grid : step;
  if ((a->b - a->a) / a->step + 1.0 > (double)ctx->params.hopf_max_points)
    return cli_error(ctx, CLI_USAGE,
                     "--range %s: %.3g grid points, more than "
                     "hopf_max_points = %ld (raise STEP)",
                     range_arg, (a->b - a->a) / a->step + 1.0,
                     ctx->params.hopf_max_points);
  cylstab_speed s;
  if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &s, NULL)) != CLI_OK)
    return rc;
  a->nu = s.nu;
  return CLI_OK;
}

static int hopf_parse(cli_ctx *ctx, int argc, char **argv, hopf_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *range_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("par", &a->par),
      CLI_ARG("range", &range_arg),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  if (a->par != NULL && strcmp(a->par, "nu") == 0) {
    /* the speed as a parameter like any other: --par nu --range A:B[:STEP]
     * is the scan along nu, --nu A:B[:STEP] */
    if (nu_arg != NULL || vel_arg != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "--par nu scans the speed itself: its range is "
                       "--range A:B[:STEP], not %s",
                       nu_arg != NULL ? "--nu" : "--velocity");
    if (range_arg == NULL)
      return cli_error(ctx, CLI_USAGE,
                       "--par nu needs --range A:B[:STEP] (the range of nu)");
    a->par = NULL;
    nu_arg = range_arg;
    range_arg = NULL;
  }
  if (a->par != NULL)
    return hopf_parse_par(ctx, range_arg, nu_arg, vel_arg, a);
  if (range_arg != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--range %s is the range of --par KEY (without --par "
                     "the range is --nu A:B)",
                     range_arg);
  char what[300];
  if (nu_arg == NULL && vel_arg == NULL) {
    /* no range: the default of the two-parameter curves,
     * curve_nu_min:curve_nu_max */
    a->a = ctx->params.curve_nu_min;
    a->b = ctx->params.curve_nu_max;
    a->step = ctx->params.hopf_step;
    snprintf(what, sizeof what,
             "the default range curve_nu_min:curve_nu_max = %s:%s",
             cli_n(a->a).s, cli_n(a->b).s);
    if (!(a->a < a->b))
      return cli_error(ctx, CLI_USAGE,
                       "%s: curve_nu_min must be below curve_nu_max (or give "
                       "--nu A:B)",
                       what);
    return cli_check_hopf_grid(ctx, what, a->a, a->b, a->step);
  }
  cli_speed_range r;
  if ((rc = cli_resolve_speed_range(ctx, "--nu", nu_arg, "--velocity", vel_arg,
                                    CLI_STEP_OPTIONAL, NULL, &r)) != CLI_OK)
    return rc;
  a->a = r.a;
  a->b = r.b;
  a->step = isnan(r.step) ? ctx->params.hopf_step : r.step;
  snprintf(what, sizeof what, "%s %s", r.option, r.text);
  return cli_check_hopf_grid(ctx, what, a->a, a->b, a->step);
}

static int hopf_run(const cli_ctx *ctx, const hopf_args *a, hopf_result *r) {
  cylstab_model model;
  int rc = cli_model_init(ctx, &model);
  if (rc != CLI_OK)
    return rc;
  r->v_scale = model.derived.v_scale;
  r->w0 = model.derived.w0;
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  ho.p_tol = ctx->params.hopf_tol;
  r->p_tol = ho.p_tol;
  int show = cli_stderr_is_tty() && (a->b - a->a) / a->step > 2000;
  if (show)
    ho.progress = progress;
  r->hp = calloc(MAX_HOPF, sizeof *r->hp);
  if (r->hp == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory");
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st;
  if (a->par != NULL) {
    r->pm = malloc(sizeof *r->pm);
    if (r->pm == NULL)
      return cli_error(ctx, CLI_FAIL, "out of memory");
    st = cylstab_parmodel_init(&ctx->params, a->par, a->nu, r->pm, &diag);
    if (st == CYLSTAB_OK)
      st = cylstab_parmodel_hopf(r->pm, a->a, a->b, a->step, &ho, r->hp,
                                 MAX_HOPF, &r->n_found, &diag);
  } else {
    st = cylstab_stability_hopf_model(&model, a->a, a->b, a->step, &ho, r->hp,
                                      MAX_HOPF, &r->n_found, &diag);
  }
  if (show)
    fputc('\n', stderr);
  r->n_kept = r->n_found < MAX_HOPF ? r->n_found : MAX_HOPF;
  return st == CYLSTAB_OK ? CLI_OK : cli_lib_error(ctx, st, &diag);
}

static const double two_pi = 6.283185307179586;

/* The point's speed, its scales (with --par KEY may be l or g) and the
 * name of its transversality. */
typedef struct row_scales {
  double nu, v_scale, w0;
  char dre[48];
} row_scales;

static row_scales scales_of(const hopf_args *a, const hopf_result *r,
                            const cylstab_hopf_point *h) {
  row_scales s = {h->p, r->v_scale, r->w0, "dre_dnu"};
  if (a->par != NULL) {
    s.nu = a->nu;
    if (cylstab_parmodel_set(r->pm, h->p, NULL) == CYLSTAB_OK) {
      s.v_scale = r->pm->model.derived.v_scale;
      s.w0 = r->pm->model.derived.w0;
    }
    snprintf(s.dre, sizeof s.dre, "dre_d%s", a->par);
  }
  return s;
}

static cJSON *hopf_json(const hopf_args *a, const hopf_result *r) {
  cJSON *arr = cJSON_CreateArray();
  for (size_t i = 0; arr != NULL && i < r->n_kept; i++) {
    const cylstab_hopf_point *h = &r->hp[i];
    row_scales sc = scales_of(a, r, h);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "nu", sc.nu);
    if (a->par != NULL)
      cJSON_AddNumberToObject(o, a->par, h->p);
    cJSON_AddNumberToObject(o, "velocity_ms", sc.nu * sc.v_scale);
    cJSON_AddNumberToObject(o, "omega", h->omega);
    cJSON_AddNumberToObject(o, "freq_hz", h->omega * sc.w0 / two_pi);
    cJSON_AddNumberToObject(o, sc.dre, h->dre_dp);
    cJSON_AddBoolToObject(o, "secondary", h->secondary);
    cJSON_AddNumberToObject(o, "l1", h->l1);
    cJSON_AddStringToObject(o, "criticality",
                            h->supercritical ? "supercritical" : "subcritical");
    cJSON_AddStringToObject(o, "mode", cylstab_mode_name(h->mode));
    cJSON_AddBoolToObject(o, "hurwitz_sign_change", h->hurwitz_sign_change);
    cJSON_AddItemToArray(arr, o);
  }
  return arr;
}

static void hopf_csv(const hopf_args *a, const hopf_result *r) {
  if (a->par != NULL)
    printf("nu,%s,velocity_ms,omega,freq_hz,dre_d%s,secondary,l1,criticality,"
           "mode,hurwitz_sign_change\n",
           a->par, a->par);
  else
    printf("nu,velocity_ms,omega,freq_hz,dre_dnu,secondary,l1,criticality,"
           "mode,hurwitz_sign_change\n");
  cli_csv c;
  cli_csv_begin(&c, stdout);
  for (size_t i = 0; i < r->n_kept; i++) {
    const cylstab_hopf_point *h = &r->hp[i];
    row_scales sc = scales_of(a, r, h);
    cli_csv_num(&c, sc.nu);
    if (a->par != NULL)
      cli_csv_num(&c, h->p);
    cli_csv_num(&c, sc.nu * sc.v_scale);
    cli_csv_num(&c, h->omega);
    cli_csv_num(&c, h->omega * sc.w0 / two_pi);
    cli_csv_num(&c, h->dre_dp);
    cli_csv_int(&c, h->secondary);
    cli_csv_num(&c, h->l1);
    cli_csv_str(&c, h->supercritical ? "supercritical" : "subcritical");
    cli_csv_str(&c, cylstab_mode_name(h->mode));
    cli_csv_int(&c, h->hurwitz_sign_change);
    cli_csv_end(&c);
  }
}

static int hopf_print(const cli_ctx *ctx, const hopf_args *a,
                      const hopf_result *r) {
  if (a->par != NULL)
    cli_error(ctx, CLI_OK,
              "note: Hopf points of the trivial equilibrium at nu = %s, %s "
              "in [%s, %s], grid step %s, refined to %s: %zu found",
              cli_n(a->nu).s, a->par, cli_n(a->a).s, cli_n(a->b).s,
              cli_n(a->step).s, cli_n(r->p_tol).s, r->n_found);
  else
    cli_error(ctx, CLI_OK,
              "note: Hopf points of the trivial equilibrium, nu in [%s, %s], "
              "grid step %s, refined to %s: %zu found",
              cli_n(a->a).s, cli_n(a->b).s, cli_n(a->step).s, cli_n(r->p_tol).s,
              r->n_found);
  if (r->n_found > r->n_kept)
    cli_error(ctx, CLI_OK, "note: %zu Hopf points, only the first %zu shown",
              r->n_found, r->n_kept);
  if (ctx->json)
    return cli_print_json(ctx, hopf_json(a, r));
  hopf_csv(a, r);
  return CLI_OK;
}

int cli_cmd_hopf(int argc, char **argv) {
  if (cli_wants_model(argc, argv))
    return cli_cmd_hopf_model(argc, argv, help);
  cli_ctx ctx;
  cli_init(&ctx, "hopf", argc);
  hopf_args a;
  memset(&a, 0, sizeof a);
  hopf_result r;
  memset(&r, 0, sizeof r);
  int rc = hopf_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = hopf_run(&ctx, &a, &r);
  if (rc == CLI_OK)
    rc = hopf_print(&ctx, &a, &r);
  free(r.hp);
  free(r.pm);
  return cli_finish(&ctx, rc);
}
