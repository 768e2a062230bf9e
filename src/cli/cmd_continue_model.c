/* cylstab continue --model FILE.so: a branch of periodic orbits of a
 * plugin model in one of its parameters (cylstab/core/continuation.h, the
 * plugin as the ODE of cylstab/core/plugin.h), started from a simulation
 * or at a Hopf point of its equilibrium. */
#include "cli.h"
#include "continue_impl.h"

#include "cylstab/core/continuation.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/plugin.h"
#include "cylstab/cylinder/options.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_HOPF_CM = 64 };

typedef struct cm_args {
  const char *model_path, *par, *out_path;
  cylstab_plugin_model *plug;
  size_t ipar;
  int from_hopf, direction, dir_given, y0_given;
  double a, b, p0;
  double y0[CYLSTAB_PLUGIN_MAX_N];
} cm_args;

static int cm_parse(cli_ctx *ctx, int argc, char **argv, const char *help,
                    cm_args *a) {
  const char *of = NULL, *from = NULL, *range_arg = NULL, *par0_arg = NULL,
             *y0_arg = NULL, *dir_arg = NULL, *nu_arg = NULL, *vel_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("of", &of),
      CLI_ARG("model", &a->model_path),
      CLI_ARG("par", &a->par),
      CLI_ARG("range", &range_arg),
      CLI_ARG("par0", &par0_arg),
      CLI_ARG("from", &from),
      CLI_ARG("y0", &y0_arg),
      CLI_ARG("direction", &dir_arg),
      CLI_ARG("out", &a->out_path),
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_OPTS_END,
  };
  int rc = CLI_OK;
  if (cli_parse_options(ctx, argc, argv, opts, help, &rc))
    return rc == CLI_OK ? CLI_STOP : rc;
  if (of != NULL && strcmp(of, "cycle") != 0)
    return cli_error(ctx, CLI_USAGE, "--of '%s': accepted: cycle, equilibrium",
                     of);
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
  if (from == NULL || (strcmp(from, "sim") != 0 && strcmp(from, "hopf") != 0))
    return cli_error(ctx, CLI_USAGE, "--from sim|hopf is required");
  a->from_hopf = strcmp(from, "hopf") == 0;
  a->dir_given = dir_arg != NULL;
  if (dir_arg == NULL || strcmp(dir_arg, "both") == 0)
    a->direction = 0;
  else if (strcmp(dir_arg, "up") == 0)
    a->direction = 1;
  else if (strcmp(dir_arg, "down") == 0)
    a->direction = -1;
  else
    return cli_error(ctx, CLI_USAGE,
                     "--direction '%s': accepted: both, up, down", dir_arg);
  if (a->par == NULL || range_arg == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--model needs --par NAME --range A:B (the parameter "
                     "of %s continued)",
                     pl->name);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (cylstab_plugin_par_index(a->plug, a->par, &a->ipar, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
  if ((rc = cli_parse_interval(ctx, "--range", range_arg, 0, &a->a, &a->b,
                               "expected A:B (the step is adaptive)")) !=
      CLI_OK)
    return rc;
  a->p0 = a->plug->par[a->ipar];
  if (par0_arg != NULL &&
      (rc = cli_parse_double(ctx, "--par0", par0_arg, &a->p0)) != CLI_OK)
    return rc;
  if (!(a->p0 >= a->a && a->p0 <= a->b))
    return cli_error(
        ctx, CLI_USAGE, "the start %s = %s lies outside --range %s%s", a->par,
        cli_n(a->p0).s, range_arg, par0_arg == NULL ? " (give --par0 Q)" : "");
  if (pl->n > CYLSTAB_ORBIT_MAX_N || pl->n > CYLSTAB_HOPF_MAX_N)
    return cli_error(ctx, CLI_USAGE,
                     "--model %s: n = %zu states, periodic orbits take at "
                     "most %d",
                     a->model_path, pl->n,
                     CYLSTAB_ORBIT_MAX_N < CYLSTAB_HOPF_MAX_N
                         ? CYLSTAB_ORBIT_MAX_N
                         : CYLSTAB_HOPF_MAX_N);
  a->y0_given = y0_arg != NULL;
  if (!a->from_hopf && y0_arg == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--from sim needs --y0 LIST (the start of the "
                     "simulation, %zu numbers)",
                     pl->n);
  if (y0_arg != NULL &&
      (rc = cli_parse_vector(ctx, "--y0", y0_arg, pl->n, a->y0)) != CLI_OK)
    return rc;
  if ((rc = cli_require(ctx, a->out_path, "--out FILE.csv is required")) !=
      CLI_OK)
    return rc;
  return cli_check_out(ctx, a->out_path);
}

/* The Hopf point of the equilibrium (from y0) nearest p0 and the
 * normal-form cycle of amplitude hopf_start_amp next to it. */
static int cm_from_hopf(const cli_ctx *ctx, const cm_args *a,
                        const cylstab_ode *ode, cylstab_shooter *s,
                        const cylstab_periodic_opts *po, cylstab_orbit *o,
                        cylstab_hopf_point *h) {
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  ho.p_tol = ctx->params.hopf_tol;
  ho.eq_ftol = ctx->params.eq_tol;
  ho.eq_max_iter = ctx->params.eq_max_iter;
  cylstab_hopf_point *hp = calloc(MAX_HOPF_CM, sizeof *hp);
  if (hp == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory");
  cylstab_ode od = *ode;
  a->plug->par[a->ipar] = a->a;
  od.p = a->a;
  size_t nf = 0;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st =
      cylstab_hopf_scan(&od, a->a, a->b, (size_t)ctx->params.hopf_par_grid + 1,
                        NULL, NULL, a->y0, &ho, hp, MAX_HOPF_CM, &nf, &diag);
  if (st != CYLSTAB_OK) {
    free(hp);
    return cli_lib_error(ctx, st, &diag);
  }
  size_t ns = nf < MAX_HOPF_CM ? nf : MAX_HOPF_CM, best = ns;
  for (size_t i = 0; i < ns; i++)
    if (isfinite(hp[i].l1) && hp[i].l1 != 0.0 && isfinite(hp[i].dre_dp) &&
        hp[i].dre_dp != 0.0 &&
        (best == ns || fabs(hp[i].p - a->p0) < fabs(hp[best].p - a->p0)))
      best = i;
  if (best == ns) {
    free(hp);
    return cli_error(ctx, CLI_FAIL,
                     "--from hopf: no Hopf point with l1 != 0 of the "
                     "equilibrium of %s for %s in [%g, %g] (%zu crossings)",
                     a->plug->pl->name, a->par, a->a, a->b, nf);
  }
  *h = hp[best];
  free(hp);
  double qmax = 0.0;
  for (size_t k = 0; k < h->n; k++)
    qmax = fmax(qmax, hypot(h->q_re[k], h->q_im[k]));
  double r = ctx->params.hopf_start_amp / (2.0 * qmax);
  double p = h->p - r * r * h->omega * h->l1 / h->dre_dp;
  if (!(p > a->a && p < a->b))
    return cli_error(ctx, CLI_FAIL,
                     "--from hopf: the cycle of amplitude hopf_start_amp = "
                     "%g born at the Hopf point %s = %.10g lies at %s = "
                     "%.10g, outside the range [%g, %g]",
                     ctx->params.hopf_start_amp, a->par, h->p, a->par, p, a->a,
                     a->b);
  memset(o, 0, sizeof *o);
  st = cylstab_periodic_guess_hopf(h, p, po->segments, o, &diag);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(s, o, &diag);
  if (st != CYLSTAB_OK)
    return cli_error(ctx, CLI_FAIL,
                     "--from hopf: no periodic orbit at %s = %.10g next to "
                     "the Hopf point %s = %.10g (l1 = %.6g): %s",
                     a->par, p, a->par, h->p, h->l1, diag.message);
  return CLI_OK;
}

static double amp(const cylstab_orbit *o, size_t k) {
  return 0.5 * (o->xmax[k] - o->xmin[k]);
}

static int cm_write(const cli_ctx *ctx, const cm_args *a,
                    const cylstab_branch *br) {
  cli_out out;
  int rc = cli_out_open(ctx, a->out_path, &out);
  if (rc != CLI_OK)
    return rc;
  const cylstab_plugin *pl = a->plug->pl;
  char name[96];
  cli_csv c;
  cli_csv_begin(&c, out.f);
  cli_csv_str(&c, a->par);
  cli_csv_str(&c, "period");
  for (size_t k = 0; k < pl->n; k++) {
    snprintf(name, sizeof name, "%.80s_amp", pl->state_names[k]);
    cli_csv_str(&c, name);
  }
  const char *cols[] = {"n_unstable", "stable",   "label",       "angle",
                        "located",    "residual", "newton_iters"};
  for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++)
    cli_csv_str(&c, cols[k]);
  for (size_t k = 0; k < pl->n; k++) {
    snprintf(name, sizeof name, "mu%zu_re", k + 1);
    cli_csv_str(&c, name);
    snprintf(name, sizeof name, "mu%zu_im", k + 1);
    cli_csv_str(&c, name);
  }
  cli_csv_end(&c);
  for (size_t i = 0; i < br->n; i++) {
    const cylstab_cont_point *pt = &br->pts[i];
    const cylstab_orbit *o = &pt->orbit;
    cli_csv_begin(&c, out.f);
    cli_csv_num(&c, o->p);
    cli_csv_num(&c, o->period);
    for (size_t k = 0; k < pl->n; k++)
      cli_csv_num(&c, amp(o, k));
    cli_csv_int(&c, (long)o->n_unstable);
    cli_csv_int(&c, o->stable);
    cli_csv_str(&c, cylstab_point_type_name(pt->type));
    cli_csv_num(&c, pt->type == CYLSTAB_PT_NS ? pt->angle : NAN);
    cli_csv_int(&c, pt->located);
    cli_csv_num(&c, o->residual);
    cli_csv_int(&c, o->newton_iters);
    for (size_t k = 0; k < pl->n; k++) {
      cli_csv_num(&c, o->mult_re[k]);
      cli_csv_num(&c, o->mult_im[k]);
    }
    cli_csv_end(&c);
  }
  return cli_out_commit(ctx, &out);
}

static cJSON *cm_json(const cm_args *a, const cylstab_branch *br, int dir,
                      const cylstab_hopf_point *h) {
  const cylstab_plugin *pl = a->plug->pl;
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "file", a->out_path);
  cJSON_AddNumberToObject(j, "rows", (double)br->n);
  cJSON_AddStringToObject(j, "model", pl->name);
  cJSON_AddStringToObject(j, "par", a->par);
  cJSON *sp = cJSON_AddArrayToObject(j, "special_points");
  for (size_t i = 0; i < br->n; i++) {
    const cylstab_cont_point *pt = &br->pts[i];
    if (pt->type == CYLSTAB_PT_REGULAR)
      continue;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", cylstab_point_type_name(pt->type));
    cJSON_AddNumberToObject(o, a->par, pt->orbit.p);
    cJSON_AddNumberToObject(o, "period", pt->orbit.period);
    if (pt->type == CYLSTAB_PT_NS)
      cJSON_AddNumberToObject(o, "angle", pt->angle);
    cJSON_AddBoolToObject(o, "located", pt->located);
    cJSON *am = cJSON_AddObjectToObject(o, "amplitudes");
    for (size_t k = 0; k < pl->n; k++)
      cJSON_AddNumberToObject(am, pl->state_names[k], amp(&pt->orbit, k));
    cJSON_AddBoolToObject(o, "stable", pt->orbit.stable);
    cJSON_AddItemToArray(sp, o);
  }
  cJSON *ends = cJSON_AddArrayToObject(j, "ends");
  for (int k = 0; k < 2; k++) {
    if ((k == 0 && dir > 0) || (k == 1 && dir < 0))
      continue;
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "direction", k == 0 ? "down" : "up");
    cJSON_AddBoolToObject(e, "ok", br->end_status[k] >= 0);
    cJSON_AddStringToObject(e, "reason", br->end_reason[k]);
    cJSON_AddItemToArray(ends, e);
  }
  if (h != NULL) {
    cJSON *hj = cJSON_AddObjectToObject(j, "hopf");
    cJSON_AddNumberToObject(hj, a->par, h->p);
    cJSON_AddNumberToObject(hj, "omega", h->omega);
    cJSON_AddNumberToObject(hj, "l1", h->l1);
  }
  cJSON_AddNumberToObject(j, "points", (double)br->n);
  cJSON_AddNumberToObject(j, "newton_iters", (double)br->newton_iters);
  cJSON_AddNumberToObject(j, "failed_steps", (double)br->failed_steps);
  return j;
}

int cli_cmd_continue_model(int argc, char **argv, const char *help) {
  cli_ctx ctx;
  cli_init(&ctx, "continue", argc);
  cm_args a;
  memset(&a, 0, sizeof a);
  cylstab_shooter *s = NULL;
  cylstab_branch br;
  memset(&br, 0, sizeof br);
  cylstab_orbit *start = calloc(1, sizeof *start);
  cylstab_hopf_point h;
  memset(&h, 0, sizeof h);
  int rc = start != NULL ? cm_parse(&ctx, argc, argv, help, &a)
                         : cli_error(&ctx, CLI_FAIL, "out of memory");
  cylstab_ode ode;
  cylstab_periodic_opts po;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int dir = 0, ran = 0;
  if (rc == CLI_OK) {
    a.plug->par[a.ipar] = a.p0;
    cylstab_plugin_ode(a.plug, a.ipar, &ode);
    cylstab_periodic_opts_from_params(&ctx.params, &po);
    po.integ.bound = 0.0; /* the bound is in the cylinder's radians */
    int st = cylstab_shooter_create(&ode, &po, &s, &diag);
    if (st != CYLSTAB_OK)
      rc = cli_lib_error(&ctx, st, &diag);
  }
  if (rc == CLI_OK && a.from_hopf) {
    rc = cm_from_hopf(&ctx, &a, &ode, s, &po, start, &h);
  } else if (rc == CLI_OK) {
    int st = cylstab_periodic_guess_sim(s, a.p0, a.y0, start, &diag);
    if (st == CYLSTAB_OK)
      st = cylstab_periodic_solve(s, start, &diag);
    if (st != CYLSTAB_OK)
      rc = cli_error(&ctx, CLI_FAIL,
                     "--from sim at %s = %.10g: no periodic orbit: %s", a.par,
                     a.p0, diag.message);
  }
  if (rc == CLI_OK) {
    int add_hopf = a.from_hopf && !a.dir_given;
    dir = add_hopf ? (start->p > h.p ? 1 : -1) : a.direction;
    cylstab_cont_opts co;
    cylstab_cont_opts_from_params(&ctx.params, a.a, a.b, &co);
    co.direction = dir;
    int st = cylstab_continue(s, start, &co, &br, &diag);
    ran = 1;
    if (st == CYLSTAB_OK && add_hopf)
      st = cylstab_branch_add_hopf(s, &h, &br, &diag);
    if (st != CYLSTAB_OK)
      rc = cli_lib_error(&ctx, st, &diag);
  }
  if (rc == CLI_OK)
    rc = cm_write(&ctx, &a, &br);
  if (rc == CLI_OK && ctx.json)
    rc = cli_print_json(&ctx, cm_json(&a, &br, dir, a.from_hopf ? &h : NULL));
  if (rc == CLI_OK && !ctx.json)
    for (size_t i = 0; i < br.n; i++) {
      const cylstab_cont_point *pt = &br.pts[i];
      if (pt->type == CYLSTAB_PT_REGULAR)
        continue;
      printf("%-5s %s = %s  period = %s  %s\n",
             cylstab_point_type_name(pt->type), a.par, cli_n(pt->orbit.p).s,
             cli_n(pt->orbit.period).s,
             pt->orbit.stable ? "stable" : "unstable");
    }
  for (int k = 0; ran && rc == CLI_OK && k < 2; k++) {
    if ((k == 0 && dir > 0) || (k == 1 && dir < 0))
      continue;
    if (br.end_status[k] < 0)
      rc = cli_error(&ctx, CLI_FAIL, "branch %s: %s (%s written up to there)",
                     k == 0 ? "down" : "up", br.end_reason[k], a.out_path);
  }
  if (ran)
    cylstab_branch_free(&br);
  cylstab_shooter_free(s);
  free(start);
  cylstab_plugin_close(a.plug);
  return cli_finish(&ctx, rc);
}
