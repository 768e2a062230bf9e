/* cylstab continue --of equilibrium: a branch of equilibria of the
 * cylinder continued in nu or any numeric key, with its LP, BP and Hopf
 * points (cylstab/core/eqcont.h), and the branches through its BPs. */
#include "cli.h"
#include "continue_impl.h"
#include "restart_impl.h"

#include "cylstab/core/eqcont.h"
#include "cylstab/core/plugin.h"
#include "cylstab/cylinder/parmodel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The part of `cylstab continue --help` about --of equilibrium. */
const char *const cli_continue_eq_help =
    "\nBranches of equilibria:\n"
    "       cylstab continue --of equilibrium --par KEY --range A:B\n"
    "                        [--nu X | --velocity V] [--par0 Q] [--y0 LIST]\n"
    "                        [--direction both|up|down] [--switch] --out "
    "FILE.csv\n"
    "                        [--model FILE.so] [--json] [--params FILE] "
    "[--set K=V]...\n"
    "       cylstab continue --of equilibrium --par KEY --range A:B\n"
    "                        --from FILE.json:LABEL --out FILE.csv [...]\n\n"
    "Continue the branch of equilibria through the one at KEY = Q (the "
    "trivial\n"
    "state gamma = beta = 0, or --y0 refined by Newton) by pseudo-arclength "
    "in\n"
    "(state, KEY) to the ends of A:B (the steps cont_ds within "
    "[cont_ds_min,\n"
    "cont_ds_max] in the units of KEY and the state, Newton to eq_tol in at "
    "most\n"
    "eq_max_iter iterations), and detect and locate (to cont_locate_tol in "
    "arclength)\n"
    "LP (a fold: a real eigenvalue through 0, KEY turning), BP (a branch "
    "point:\n"
    "the Jacobian singular without a fold, where another branch crosses) and "
    "H (a\n"
    "complex pair through the imaginary axis, with omega and l1).\n\n"
    "  --of equilibrium  branches of equilibria (--of cycle: the periodic "
    "orbits\n"
    "                    above, the default)\n"
    "  --par KEY         nu or a numeric key of `cylstab params` (mys, delta, "
    "mu,\n"
    "                    Jy, R1, ...); for a KEY other than nu at the speed "
    "--nu X\n"
    "  --range A:B       the range of KEY\n"
    "  --par0 Q          the start KEY = Q (default: its value in the "
    "parameters;\n"
    "                    required for nu)\n"
    "  --y0 LIST         a guess of the starting equilibrium (6 numbers), "
    "refined\n"
    "                    by Newton at KEY = Q (default: the trivial one)\n"
    "  --from FILE.json:LABEL\n"
    "                    instead, the state of the point LABEL of an earlier "
    "run's\n"
    "                    --json as --y0, at the point's speed and parameters "
    "(those\n"
    "                    of the model must be the parameter set's); not with "
    "--par0,\n"
    "                    --y0, --nu, --velocity, --model\n"
    "  --direction D     both, up or down: the start tangent oriented with "
    "KEY\n"
    "                    increasing, reversed, or both (default)\n"
    "  --model FILE.so   a model of one's own instead of the cylinder: a\n"
    "                    shared object exporting cylstab_plugin_get\n"
    "                    (docs/library.md); --par NAME and --set NAME=V are "
    "its\n"
    "                    parameters, --y0 its state (default the origin), "
    "the CSV\n"
    "                    columns its state names; --nu and --velocity do "
    "not apply\n"
    "                    (also for cycles: continue --model FILE.so --from "
    "sim|hopf\n"
    "                    --par NAME --range A:B [--par0 Q] [--y0 LIST]; CSV "
    "NAME,\n"
    "                    period, <state>_amp..., n_unstable, stable, label, "
    "angle,\n"
    "                    located, residual, newton_iters, mu1_re, mu1_im, "
    "...)\n"
    "  --switch          also continue the other branch through every located "
    "BP\n"
    "                    (both ways from it; branch 1, 2, ... in the file)\n"
    "  --out FILE        CSV, one row per point in branch order: KEY,theta,"
    "dtheta,\n"
    "                    gamma,dgamma,beta,dbeta,n_unstable,label,located,"
    "residual,\n"
    "                    branch (n_unstable: eigenvalues with Re > 0; label "
    "START,\n"
    "                    EP1.. (range end), MX1.. (stopped), LP1.., BP1.., "
    "H1..\n"
    "                    or empty, numbered over the run; branch 0 the one "
    "started,\n"
    "                    k the k-th switched)\n"
    "  --json            {\"file\", \"rows\", \"par\", \"nu\" or \"model\", "
    "\"special_points\":\n"
    "                    [{\"label\", \"type\", KEY, \"state\", "
    "\"n_unstable\", \"located\",\n"
    "                    \"omega\", \"l1\" (H), \"branch\", \"ordinal\", "
    "\"restart\"}],\n"
    "                    \"ends\": [{\"branch\", \"direction\", \"ok\", "
    "\"reason\"}], \"points\",\n"
    "                    \"newton_iters\", \"failed_steps\", "
    "\"parameters\"}: the\n"
    "                    data of --from FILE.json:LABEL (`continue`, `curve "
    "hopf`)\n"
    "A branch that stops before the range ends is written up to there and "
    "reported\nas a failure (exit code 1).\n";

/* Most branches switched onto from the BPs of the first. */
#define MAX_SWITCHED 8

typedef struct eq_args {
  const char *par, *out_path, *model_path;
  int is_nu;       /* --par nu */
  int direction;   /* 0 both, 1 up, -1 down */
  int do_switch;   /* --switch */
  double a, b, p0; /* range and start of KEY */
  double nu;       /* the fixed speed (KEY not nu) */
  int y0_given;
  double y0[CYLSTAB_PLUGIN_MAX_N];
  cylstab_plugin_model *plug; /* --model FILE */
  size_t ipar;                /* its parameter --par */
} eq_args;

typedef struct eq_result {
  cylstab_model model; /* --par nu */
  cylstab_parmodel *pm;
  cylstab_ode ode;
  size_t nb;
  cylstab_eqbranch br[1 + MAX_SWITCHED];
} eq_result;

/* --model FILE: --par NAME of the plugin, --range, --par0, --y0 of its
 * dimension (default the origin); the flow speed does not apply. */
static int eq_parse_plugin(cli_ctx *ctx, eq_args *a, const char *nu_arg,
                           const char *vel_arg, const char *range_arg,
                           const char *par0_arg, const char *y0_arg) {
  const cylstab_plugin *pl = a->plug->pl;
  if (nu_arg != NULL || vel_arg != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "%s: the flow speed does not apply to --model %s (the "
                     "model %s has parameters of its own: --set NAME=V)",
                     nu_arg != NULL ? "--nu" : "--velocity", a->model_path,
                     pl->name);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (cylstab_plugin_par_index(a->plug, a->par, &a->ipar, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
  int rc = cli_parse_interval(ctx, "--range", range_arg, 0, &a->a, &a->b,
                              "expected A:B (the step is adaptive: cont_ds, "
                              "cont_ds_min, cont_ds_max)");
  if (rc != CLI_OK)
    return rc;
  a->p0 = a->plug->par[a->ipar];
  if (par0_arg != NULL &&
      (rc = cli_parse_double(ctx, "--par0", par0_arg, &a->p0)) != CLI_OK)
    return rc;
  if (!(a->p0 >= a->a && a->p0 <= a->b))
    return cli_error(
        ctx, CLI_USAGE, "the start %s = %s lies outside --range %s%s", a->par,
        cli_n(a->p0).s, range_arg, par0_arg == NULL ? " (give --par0 Q)" : "");
  a->y0_given = y0_arg != NULL;
  memset(a->y0, 0, sizeof a->y0);
  if (y0_arg != NULL &&
      (rc = cli_parse_vector(ctx, "--y0", y0_arg, pl->n, a->y0)) != CLI_OK)
    return rc;
  if ((rc = cli_require(ctx, a->out_path, "--out FILE.csv is required")) !=
      CLI_OK)
    return rc;
  return cli_check_out(ctx, a->out_path);
}

/* --from FILE.json:LABEL: the branch from the state of a labelled point
 * of an earlier run (an equilibrium branch's point, or a Hopf point of a
 * Hopf curve or of a branch of cycles from --from hopf), refined by Newton
 * as --y0 is, at the point's speed (--par KEY) or from it (--par nu); the
 * parameter the point's run moved is set to its value there. */
static int eq_parse_restart(cli_ctx *ctx, eq_args *a, const char *spec,
                            const char *range_arg, const char *refused) {
  if (refused != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "%s: not with --from FILE.json:LABEL (the point is the "
                     "start)",
                     refused);
  cli_restart r;
  int rc = cli_restart_load(ctx, "--from", spec, &r);
  if (rc != CLI_OK)
    return rc;
  if (!r.has_state || r.h.n != CYLSTAB_NSTATE)
    return cli_restart_wrong_type(ctx, "--from", &r,
                                  "continue --of equilibrium starts from a "
                                  "point with the equilibrium's state (of a "
                                  "branch of equilibria, or a Hopf point)");
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (strcmp(r.par, "nu") != 0 &&
      cylstab_params_set_number(&ctx->params, r.par, r.value, &diag) !=
          CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--from %s:%s: %s = %s: %s", r.file,
                     r.label, r.par, cli_n(r.value).s, diag.message);
  a->is_nu = strcmp(a->par, "nu") == 0;
  if (!a->is_nu && cylstab_params_check_numeric(a->par, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s (or nu)", a->par,
                     diag.message);
  if ((rc =
           cli_parse_interval(ctx, "--range", range_arg, a->is_nu, &a->a, &a->b,
                              "expected A:B (the step is adaptive: "
                              "cont_ds, cont_ds_min, cont_ds_max)")) != CLI_OK)
    return rc;
  if ((rc = a->is_nu ? cli_check_nu(ctx, "--range", range_arg, a->a, 0)
                     : cli_check_par_range(ctx, a->par, a->a, a->b,
                                           range_arg)) != CLI_OK)
    return rc;
  a->nu = r.nu;
  if (a->is_nu)
    a->p0 = r.nu;
  else if (cylstab_params_get_number(&ctx->params, a->par, &a->p0, &diag) !=
           CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
  if (!(a->p0 >= a->a && a->p0 <= a->b))
    return cli_error(ctx, CLI_USAGE,
                     "--from %s:%s: the point's %s = %s lies outside --range "
                     "%s",
                     r.file, r.label, a->par, cli_n(a->p0).s, range_arg);
  a->y0_given = 1;
  memcpy(a->y0, r.h.x, CYLSTAB_NSTATE * sizeof *a->y0);
  if ((rc = cli_require(ctx, a->out_path, "--out FILE.csv is required")) !=
      CLI_OK)
    return rc;
  return cli_check_out(ctx, a->out_path);
}

static int eq_parse(cli_ctx *ctx, int argc, char **argv, const char *help,
                    eq_args *a) {
  const char *of = NULL, *range_arg = NULL, *nu_arg = NULL, *vel_arg = NULL,
             *par0_arg = NULL, *y0_arg = NULL, *dir_arg = NULL, *from = NULL;
  const cli_opt opts[] = {
      CLI_ARG("of", &of),
      CLI_ARG("from", &from),
      CLI_ARG("par", &a->par),
      CLI_ARG("range", &range_arg),
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("par0", &par0_arg),
      CLI_ARG("y0", &y0_arg),
      CLI_ARG("direction", &dir_arg),
      CLI_FLAG("switch", &a->do_switch),
      CLI_ARG("out", &a->out_path),
      CLI_ARG("model", &a->model_path),
      CLI_OPTS_END,
  };
  int rc = CLI_OK;
  if (cli_parse_options(ctx, argc, argv, opts, help, &rc))
    return rc == CLI_OK ? CLI_STOP : rc;
  if (a->model_path != NULL &&
      (rc = cli_plugin_load(ctx, a->model_path, &a->plug)) != CLI_OK)
    return rc;
  if ((rc = cli_load_params(ctx)) != CLI_OK)
    return rc;
  if (dir_arg == NULL || strcmp(dir_arg, "both") == 0)
    a->direction = 0;
  else if (strcmp(dir_arg, "up") == 0)
    a->direction = 1;
  else if (strcmp(dir_arg, "down") == 0)
    a->direction = -1;
  else
    return cli_error(ctx, CLI_USAGE,
                     "--direction '%s': accepted: both, up, down", dir_arg);
  if (a->par == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--of equilibrium needs --par KEY (nu or a numeric key "
                     "of `cylstab params`) and --range A:B");
  if (range_arg == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--par %s needs --range A:B (the range "
                     "of %s)",
                     a->par, a->par);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (from != NULL && a->plug != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--from: not with --model (a plugin's runs keep no "
                     "restart data)");
  if (from != NULL)
    return eq_parse_restart(ctx, a, from, range_arg,
                            par0_arg != NULL  ? "--par0"
                            : y0_arg != NULL  ? "--y0"
                            : nu_arg != NULL  ? "--nu"
                            : vel_arg != NULL ? "--velocity"
                                              : NULL);
  if (a->plug != NULL)
    return eq_parse_plugin(ctx, a, nu_arg, vel_arg, range_arg, par0_arg,
                           y0_arg);
  a->is_nu = strcmp(a->par, "nu") == 0;
  if (a->is_nu) {
    if (nu_arg != NULL || vel_arg != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "%s: with --par nu the speed is the continued "
                       "parameter (--range A:B, --par0 Q)",
                       nu_arg != NULL ? "--nu" : "--velocity");
    if ((rc = cli_parse_interval(ctx, "--range", range_arg, 1, &a->a, &a->b,
                                 "expected A:B (the step is adaptive: "
                                 "cont_ds, cont_ds_min, cont_ds_max)")) !=
        CLI_OK)
      return rc;
    if ((rc = cli_check_nu(ctx, "--range", range_arg, a->a, 0)) != CLI_OK)
      return rc;
    if (par0_arg == NULL)
      return cli_error(ctx, CLI_USAGE,
                       "--par nu needs its start --par0 Q (a speed in "
                       "--range %s)",
                       range_arg);
    if ((rc = cli_parse_nu(ctx, "--par0", par0_arg, &a->p0)) != CLI_OK)
      return rc;
  } else {
    if (cylstab_params_check_numeric(a->par, &diag) != CYLSTAB_OK)
      return cli_error(ctx, CLI_USAGE, "--par %s: %s (or nu)", a->par,
                       diag.message);
    if ((rc = cli_parse_interval(ctx, "--range", range_arg, 0, &a->a, &a->b,
                                 "expected A:B (the step is adaptive: "
                                 "cont_ds, cont_ds_min, cont_ds_max)")) !=
        CLI_OK)
      return rc;
    if ((rc = cli_check_par_range(ctx, a->par, a->a, a->b, range_arg)) !=
        CLI_OK)
      return rc;
    cylstab_speed s;
    if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &s, NULL)) != CLI_OK)
      return rc;
    a->nu = s.nu;
    if (par0_arg != NULL) {
      if ((rc = cli_parse_double(ctx, "--par0", par0_arg, &a->p0)) != CLI_OK)
        return rc;
    } else if (cylstab_params_get_number(&ctx->params, a->par, &a->p0, &diag) !=
               CYLSTAB_OK) {
      return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
    }
  }
  if (!(a->p0 >= a->a && a->p0 <= a->b))
    return cli_error(
        ctx, CLI_USAGE, "the start %s = %s lies outside --range %s%s", a->par,
        cli_n(a->p0).s, range_arg, par0_arg == NULL ? " (give --par0 Q)" : "");
  a->y0_given = y0_arg != NULL;
  if (y0_arg != NULL &&
      (rc = cli_parse_vector(ctx, "--y0", y0_arg, CYLSTAB_NSTATE, a->y0)) !=
          CLI_OK)
    return rc;
  if ((rc = cli_require(ctx, a->out_path, "--out FILE.csv is required")) !=
      CLI_OK)
    return rc;
  return cli_check_out(ctx, a->out_path);
}

/* The ODE in KEY (p = KEY) and the start guess. */
static int eq_setup(const cli_ctx *ctx, const eq_args *a, eq_result *r,
                    double *x0) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st;
  if (a->plug != NULL) {
    a->plug->par[a->ipar] = a->p0;
    cylstab_plugin_ode(a->plug, a->ipar, &r->ode);
    memcpy(x0, a->y0, a->plug->pl->n * sizeof *x0);
    return CLI_OK;
  }
  if (a->is_nu) {
    int rc = cli_model_init(ctx, &r->model);
    if (rc != CLI_OK)
      return rc;
    cylstab_model_ode(&r->model, a->p0, &r->ode);
    cylstab_model_trivial_state(&r->model, a->p0, x0);
  } else {
    r->pm = malloc(sizeof *r->pm);
    if (r->pm == NULL)
      return cli_error(ctx, CLI_FAIL, "out of memory");
    st = cylstab_parmodel_init(&ctx->params, a->par, a->nu, r->pm, &diag);
    if (st == CYLSTAB_OK)
      st = cylstab_parmodel_set(r->pm, a->p0, &diag);
    if (st != CYLSTAB_OK)
      return cli_lib_error(ctx, st, &diag);
    cylstab_parmodel_ode(r->pm, a->p0, &r->ode);
    cylstab_model_trivial_state(&r->pm->model, a->nu, x0);
  }
  if (a->y0_given)
    memcpy(x0, a->y0, sizeof a->y0);
  return CLI_OK;
}

/* The labels of the switched branches go on from those of the branches
 * before them (LP1, LP2 on branch 1 after branch 0's LP1 become LP2, LP3),
 * so that a label names one point of the run; each branch's own START
 * stays. */
static void relabel(eq_result *r) {
  int count[CYLSTAB_EQ_H + 1] = {0};
  for (size_t ib = 0; ib < r->nb; ib++)
    for (size_t i = 0; i < r->br[ib].n; i++) {
      cylstab_eq_point *pt = &r->br[ib].pts[i];
      if (pt->type <= CYLSTAB_EQ_START || pt->type > CYLSTAB_EQ_H)
        continue;
      pt->ordinal = ++count[pt->type];
      snprintf(pt->label, sizeof pt->label, "%s%d",
               cylstab_eq_point_type_name(pt->type), pt->ordinal);
    }
}

static int eq_run(const cli_ctx *ctx, const eq_args *a, eq_result *r) {
  double x0[CYLSTAB_PLUGIN_MAX_N];
  int rc = eq_setup(ctx, a, r, x0);
  if (rc != CLI_OK)
    return rc;
  const cylstab_params *p = &ctx->params;
  cylstab_eqcont_opts o;
  cylstab_eqcont_opts_default(a->a, a->b, &o);
  o.ds = p->cont_ds;
  o.ds_min = p->cont_ds_min;
  o.ds_max = p->cont_ds_max;
  o.max_points = (size_t)p->cont_max_points;
  o.locate_tol = p->cont_locate_tol;
  o.newton_tol = p->eq_tol;
  o.newton_max_iter = p->eq_max_iter;
  o.direction = a->direction;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  r->nb = 1;
  int st = cylstab_eqcont(&r->ode, a->p0, x0, &o, &r->br[0], &diag);
  if (st != CYLSTAB_OK)
    return cli_error(ctx, st == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL,
                     "start at %s = %s: %s", a->par, cli_n(a->p0).s,
                     diag.message);
  if (!a->do_switch)
    return CLI_OK;
  o.direction = 0;
  const cylstab_eqbranch *b0 = &r->br[0];
  for (size_t i = 0; i < b0->n && r->nb < 1 + MAX_SWITCHED; i++) {
    if (b0->pts[i].type != CYLSTAB_EQ_BP || !b0->pts[i].located)
      continue;
    st = cylstab_eqcont_switch(&r->ode, b0, i, &o, &r->br[r->nb], &diag);
    r->nb++;
    if (st != CYLSTAB_OK)
      return cli_error(ctx, CLI_FAIL, "switch at %s (%s = %s): %s",
                       b0->pts[i].label, a->par, cli_n(b0->pts[i].p).s,
                       diag.message);
  }
  relabel(r);
  return CLI_OK;
}

static int eq_write_csv(const cli_ctx *ctx, const eq_args *a,
                        const eq_result *r) {
  cli_out out;
  int rc = cli_out_open(ctx, a->out_path, &out);
  if (rc != CLI_OK)
    return rc;
  size_t n = r->ode.n;
  cli_csv c;
  cli_csv_begin(&c, out.f);
  cli_csv_str(&c, a->par);
  for (size_t k = 0; k < n; k++)
    cli_csv_str(&c, r->ode.names[k]);
  cli_csv_str(&c, "n_unstable");
  cli_csv_str(&c, "label");
  cli_csv_str(&c, "located");
  cli_csv_str(&c, "residual");
  cli_csv_str(&c, "branch");
  cli_csv_end(&c);
  for (size_t ib = 0; ib < r->nb; ib++) {
    const cylstab_eqbranch *b = &r->br[ib];
    for (size_t i = 0; i < b->n; i++) {
      const cylstab_eq_point *pt = &b->pts[i];
      const double *x = cylstab_eqbranch_state(b, i);
      cli_csv_begin(&c, out.f);
      cli_csv_num(&c, pt->p);
      for (size_t k = 0; k < n; k++)
        cli_csv_num(&c, x[k]);
      cli_csv_int(&c, pt->n_unstable);
      cli_csv_str(&c, pt->label);
      cli_csv_int(&c, pt->located);
      cli_csv_num(&c, pt->residual);
      cli_csv_int(&c, (long)ib);
      cli_csv_end(&c);
    }
  }
  return cli_out_commit(ctx, &out);
}

static int is_special(const cylstab_eq_point *pt) {
  return pt->type != CYLSTAB_EQ_REGULAR;
}

/* What `curve hopf` needs to start at the point (--from FILE.json:LABEL):
 * the branch's parameter and its value, the speed, the equilibrium, and
 * at a Hopf point omega. */
static void add_restart(cJSON *o, const eq_args *a, const cylstab_eqbranch *b,
                        size_t i) {
  const cylstab_eq_point *pt = &b->pts[i];
  cJSON *rs = cJSON_AddObjectToObject(o, "restart");
  cJSON_AddStringToObject(rs, "par", a->par);
  cJSON_AddNumberToObject(rs, "value", pt->p);
  cJSON_AddNumberToObject(rs, "nu", a->is_nu ? pt->p : a->nu);
  cJSON *st = cJSON_AddArrayToObject(rs, "state");
  const double *x = cylstab_eqbranch_state(b, i);
  for (size_t k = 0; k < b->n_state; k++)
    cJSON_AddItemToArray(st, cJSON_CreateNumber(x[k]));
  if (pt->type == CYLSTAB_EQ_H)
    cJSON_AddNumberToObject(rs, "omega", pt->omega);
}

static cJSON *eq_json(const cli_ctx *ctx, const eq_args *a,
                      const eq_result *r) {
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "file", a->out_path);
  size_t rows = 0, iters = 0, failed = 0;
  for (size_t ib = 0; ib < r->nb; ib++) {
    rows += r->br[ib].n;
    iters += (size_t)r->br[ib].newton_iters;
    failed += r->br[ib].failed_steps;
  }
  cJSON_AddNumberToObject(j, "rows", (double)rows);
  cJSON_AddStringToObject(j, "par", a->par);
  if (a->plug != NULL)
    cJSON_AddStringToObject(j, "model", a->plug->pl->name);
  else if (!a->is_nu)
    cJSON_AddNumberToObject(j, "nu", a->nu);
  cJSON *sp = cJSON_AddArrayToObject(j, "special_points");
  for (size_t ib = 0; ib < r->nb; ib++) {
    const cylstab_eqbranch *b = &r->br[ib];
    for (size_t i = 0; i < b->n; i++) {
      const cylstab_eq_point *pt = &b->pts[i];
      if (!is_special(pt))
        continue;
      cJSON *o = cJSON_CreateObject();
      cJSON_AddStringToObject(o, "label", pt->label);
      cJSON_AddStringToObject(o, "type", cylstab_eq_point_type_name(pt->type));
      cJSON_AddNumberToObject(o, a->par, pt->p);
      cJSON *st = cJSON_AddArrayToObject(o, "state");
      const double *x = cylstab_eqbranch_state(b, i);
      for (size_t k = 0; k < b->n_state; k++)
        cJSON_AddItemToArray(st, cJSON_CreateNumber(x[k]));
      cJSON_AddNumberToObject(o, "n_unstable", pt->n_unstable);
      cJSON_AddBoolToObject(o, "located", pt->located);
      if (pt->type == CYLSTAB_EQ_H) {
        cJSON_AddNumberToObject(o, "omega", pt->omega);
        if (isfinite(pt->l1))
          cJSON_AddNumberToObject(o, "l1", pt->l1);
        else
          cJSON_AddNullToObject(o, "l1");
      }
      if (pt->note[0] != '\0')
        cJSON_AddStringToObject(o, "note", pt->note);
      cJSON_AddNumberToObject(o, "branch", (double)ib);
      if (pt->ordinal > 0)
        cJSON_AddNumberToObject(o, "ordinal", pt->ordinal);
      if (a->plug == NULL)
        add_restart(o, a, b, i);
      cJSON_AddItemToArray(sp, o);
    }
  }
  cJSON *ends = cJSON_AddArrayToObject(j, "ends");
  for (size_t ib = 0; ib < r->nb; ib++)
    for (int k = 0; k < 2; k++) {
      if (ib == 0 &&
          ((k == 0 && a->direction > 0) || (k == 1 && a->direction < 0)))
        continue;
      cJSON *e = cJSON_CreateObject();
      cJSON_AddNumberToObject(e, "branch", (double)ib);
      cJSON_AddStringToObject(e, "direction", k == 0 ? "down" : "up");
      cJSON_AddBoolToObject(e, "ok", r->br[ib].end_status[k] >= 0);
      cJSON_AddStringToObject(e, "reason", r->br[ib].end_reason[k]);
      cJSON_AddItemToArray(ends, e);
    }
  cJSON_AddNumberToObject(j, "points", (double)rows);
  cJSON_AddNumberToObject(j, "newton_iters", (double)iters);
  cJSON_AddNumberToObject(j, "failed_steps", (double)failed);
  if (a->plug == NULL)
    cli_restart_add_params(j, &ctx->params);
  return j;
}

static void eq_text(const eq_args *a, const eq_result *r) {
  size_t rows = 0;
  long iters = 0;
  for (size_t ib = 0; ib < r->nb; ib++) {
    const cylstab_eqbranch *b = &r->br[ib];
    rows += b->n;
    iters += b->newton_iters;
    for (size_t i = 0; i < b->n; i++) {
      const cylstab_eq_point *pt = &b->pts[i];
      if (!is_special(pt))
        continue;
      const double *x = cylstab_eqbranch_state(b, i);
      printf("%-6s %s = %s", pt->label, a->par, cli_n(pt->p).s);
      if (a->plug == NULL)
        printf("  beta = %s  gamma = %s", cli_n(x[CYLSTAB_BETA]).s,
               cli_n(x[CYLSTAB_GAMMA]).s);
      else
        for (size_t k = 0; k < b->n_state && k < 6; k++)
          printf("  %s = %s", r->ode.names[k], cli_n(x[k]).s);
      printf("  n_unstable = %d", pt->n_unstable);
      if (pt->type == CYLSTAB_EQ_H)
        printf("  omega = %s  l1 = %s", cli_n(pt->omega).s, cli_n(pt->l1).s);
      if (r->nb > 1)
        printf("  branch %zu", ib);
      printf("%s\n", pt->located ? "" : "  (detected, not located)");
    }
  }
  printf("%zu points on %zu branch%s, %ld Newton iterations\n", rows, r->nb,
         r->nb > 1 ? "es" : "", iters);
}

static int eq_print(const cli_ctx *ctx, const eq_args *a, const eq_result *r) {
  int rc = eq_write_csv(ctx, a, r);
  if (rc != CLI_OK)
    return rc;
  if (ctx->json)
    rc = cli_print_json(ctx, eq_json(ctx, a, r));
  else
    eq_text(a, r);
  fflush(stdout);
  for (size_t ib = 0; ib < r->nb; ib++)
    for (int k = 0; k < 2; k++) {
      const cylstab_eqbranch *b = &r->br[ib];
      if (b->end_reason[k][0] == '\0')
        continue;
      if (b->end_status[k] < 0)
        rc = cli_error(ctx, CLI_FAIL,
                       "branch %zu %s: %s (%s written up to there)", ib,
                       k == 0 ? "down" : "up", b->end_reason[k], a->out_path);
      else if (b->end_status[k] != CYLSTAB_OK)
        cli_error(ctx, CLI_OK, "note: branch %zu %s: %s", ib,
                  k == 0 ? "down" : "up", b->end_reason[k]);
    }
  return rc;
}

int cli_cmd_continue_eq(int argc, char **argv, const char *help) {
  cli_ctx ctx;
  cli_init(&ctx, "continue", argc);
  eq_args a;
  memset(&a, 0, sizeof a);
  eq_result r;
  memset(&r, 0, sizeof r);
  int rc = eq_parse(&ctx, argc, argv, help, &a);
  if (rc == CLI_OK)
    rc = eq_run(&ctx, &a, &r);
  if (rc == CLI_OK)
    rc = eq_print(&ctx, &a, &r);
  for (size_t ib = 0; ib < r.nb; ib++)
    cylstab_eqbranch_free(&r.br[ib]);
  free(r.pm);
  cylstab_plugin_close(a.plug);
  return cli_finish(&ctx, rc);
}
