/* cylstab continue: a branch of periodic orbits continued in nu by
 * pseudo-arclength, with its cycle bifurcations (LPC, PD, NS). */
#include "cli.h"
#include "orbit_common.h"
#include "verbs.h"

#include "cylstab/core/continuation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab continue --from sim|hopf --nu0 X --range A:B --out "
    "FILE.csv\n"
    "                        [--direction both|up|down] [--y0 LIST] "
    "[--json]\n"
    "                        [--params FILE] [--set K=V]...\n\n"
    "Continue the branch of periodic orbits through the orbit at nu0 in "
    "both\n"
    "directions to the ends of the range A:B (0 < A <= nu0 <= B), by "
    "pseudo-arclength\n"
    "(steps cont_ds within [cont_ds_min, cont_ds_max], halved on a Newton "
    "failure),\n"
    "each orbit by multiple shooting with its Floquet multipliers, and "
    "detect and\n"
    "locate (to cont_locate_tol in nu) the cycle bifurcations: LPC (fold), "
    "PD (a\n"
    "real multiplier through -1), NS (a complex pair through the unit "
    "circle, with\n"
    "its angle), SC (another change of stability, marked, not located).\n\n"
    "  --from sim        start from a simulation at nu0 from y0 "
    "(orbit_transient,\n"
    "                    orbit_window; see `cylstab orbit --help`)\n"
    "  --from hopf       start at the Hopf point of the trivial equilibrium "
    "nearest\n"
    "                    to nu0 (as `cylstab hopf` finds them): the "
    "normal-form cycle\n"
    "                    of amplitude hopf_start_amp at the nu that l1 "
    "gives for it\n"
    "  --nu0 X           starting speed, > 0\n"
    "  --range A:B       continuation range in nu\n"
    "  --direction D     both, up or down (default: both; --from hopf: "
    "away from\n"
    "                    the Hopf point, which then ends the branch as H)\n"
    "  --y0 LIST         initial state of the simulation (default beta = "
    "0.01)\n"
    "  --out FILE        branch CSV, one row per orbit in branch order:\n"
    "                    nu,period,period_s,beta_amp,gamma_amp,theta_mean,\n"
    "                    max_abs_multiplier,n_unstable,stable,label,angle,"
    "located,\n"
    "                    trivial_multiplier_error,residual,newton_iters,\n"
    "                    mu1_re,mu1_im,...,mu6_re,mu6_im (multipliers by "
    "decreasing\n"
    "                    modulus; amplitudes half peak-to-peak, rad; label "
    "START, EP\n"
    "                    (range end), MX (stopped), LPC, PD, NS, SC or "
    "empty)\n"
    "  --json            the special points and how the branch ended as "
    "JSON on\n"
    "                    stdout: {\"special_points\": [{\"type\", \"nu\", "
    "\"period\",\n"
    "                    \"angle\" (NS)}, ...], \"ends\": [...], "
    "\"points\": N}\n" CLI_COMMON_HELP
    "\nWithout --json the special points are printed one a line. A branch "
    "that stops\nbefore the range ends (Newton failure below cont_ds_min) "
    "is written up to there\nand reported as a failure (exit code 1).\n";

typedef struct progress_ctx {
  size_t count;
} progress_ctx;

static void progress(const cylstab_cont_point *pt, void *data) {
  progress_ctx *pc = data;
  pc->count++;
  fprintf(stderr, "\rcylstab: continue: %zu points, nu = %.6f, period %.6f  ",
          pc->count, pt->orbit.p, pt->orbit.period);
}

int cli_cmd_continue(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "continue", argc);
  const char *from = NULL, *nu0_arg = NULL, *range_arg = NULL, *y0_arg = NULL,
             *out_path = NULL, *dir_arg = NULL;
  int rc = CLI_OK, json = 0;
  const cli_opt opts[] = {
      CLI_FLAG("json", &json),        CLI_ARG("out", &out_path),
      CLI_ARG("from", &from),         CLI_ARG("nu0", &nu0_arg),
      CLI_ARG("range", &range_arg),   CLI_ARG("y0", &y0_arg),
      CLI_ARG("direction", &dir_arg), CLI_OPTS_END,
  };
  cli_orbit_env env;
  memset(&env, 0, sizeof env);
  cylstab_branch br;
  memset(&br, 0, sizeof br);
  cli_out out = {0};
  /* --from and --direction are checked before the parameters are loaded */
  if (cli_parse_options(&ctx, argc, argv, opts, help, &rc))
    goto done;
  if (from == NULL || (strcmp(from, "sim") != 0 && strcmp(from, "hopf") != 0)) {
    rc = cli_error(&ctx, CLI_USAGE, "--from sim|hopf is required%s%s%s",
                   from != NULL ? " (got '" : "", from != NULL ? from : "",
                   from != NULL ? "')" : "");
    goto done;
  }
  int direction = 0;
  if (dir_arg == NULL)
    ;
  else if (strcmp(dir_arg, "up") == 0)
    direction = 1;
  else if (strcmp(dir_arg, "down") == 0)
    direction = -1;
  else if (strcmp(dir_arg, "both") != 0) {
    rc = cli_error(&ctx, CLI_USAGE,
                   "--direction '%s': accepted: both, up, down", dir_arg);
    goto done;
  }
  if ((rc = cli_load_params(&ctx)) != CLI_OK)
    goto done;
  double nu0, a, b;
  if ((rc = cli_require(&ctx, nu0_arg, "--nu0 X is required (> 0)")) != CLI_OK)
    goto done;
  if ((rc = cli_parse_positive(&ctx, "--nu0", nu0_arg, &nu0)) != CLI_OK)
    goto done;
  if ((rc = cli_require(&ctx, range_arg, "--range A:B is required")) != CLI_OK)
    goto done;
  if ((rc = cli_parse_interval(&ctx, "--range", range_arg, 1, &a, &b,
                               "no STEP here (the step is adaptive: "
                               "cont_ds, cont_ds_min, cont_ds_max)")) != CLI_OK)
    goto done;
  if (!(nu0 >= a && nu0 <= b)) {
    rc = cli_error(&ctx, CLI_USAGE, "--nu0 %g lies outside --range %s", nu0,
                   range_arg);
    goto done;
  }
  double y0[CYLSTAB_NSTATE];
  if ((rc = cli_parse_y0(&ctx, y0_arg, y0)) != CLI_OK)
    goto done;
  if ((rc = cli_require(&ctx, out_path, "--out FILE.csv is required")) !=
      CLI_OK)
    goto done;
  if ((rc = cli_orbit_setup(&ctx, nu0, &env)) != CLI_OK)
    goto done;
  cylstab_orbit start;
  cylstab_hopf_point hopf;
  int from_hopf = strcmp(from, "hopf") == 0;
  if (from_hopf)
    rc = cli_orbit_from_hopf(&ctx, &env, nu0, a, b, &start, &hopf);
  else
    rc = cli_orbit_from_sim(&ctx, &env, nu0, y0, &start);
  if (rc != CLI_OK)
    goto done;
  /* from a Hopf point, by default continue away from it and end the
   * branch on the Hopf point itself (the shooting problem degenerates next
   * to it, so the side towards it is not continued) */
  int add_hopf = from_hopf && dir_arg == NULL;
  if (add_hopf)
    direction = start.p > hopf.p ? 1 : -1;
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(&ctx.params, a, b, &co);
  co.direction = direction;
  progress_ctx pc = {0};
  int show = cli_stderr_is_tty();
  if (show) {
    co.progress = progress;
    co.progress_data = &pc;
  }
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_continue(env.s, &start, &co, &br, &diag);
  if (show)
    fputc('\n', stderr);
  if (st == CYLSTAB_OK && add_hopf)
    st = cylstab_branch_add_hopf(env.s, &hopf, &br, &diag);
  if (st != CYLSTAB_OK) {
    rc = cli_lib_error(&ctx, st, &diag);
    goto done;
  }
  if ((rc = cli_out_open(&ctx, out_path, &out)) != CLI_OK)
    goto done;
  cli_orbit_csv_header(out.f);
  fputc('\n', out.f);
  for (size_t i = 0; i < br.n; i++) {
    const cylstab_cont_point *pt = &br.pts[i];
    cli_orbit_csv_row(out.f, &env.model, &pt->orbit,
                      cylstab_point_type_name(pt->type),
                      pt->type == CYLSTAB_PT_NS ? pt->angle : NAN, pt->located);
    fputc('\n', out.f);
  }
  if ((rc = cli_out_commit(&ctx, &out)) != CLI_OK)
    goto done;
  int failed = 0;
  for (int k = 0; k < 2; k++)
    if (br.end_status[k] < 0)
      failed = 1;
  if (json) {
    cJSON *j = cJSON_CreateObject();
    cJSON *sp = cJSON_AddArrayToObject(j, "special_points");
    for (size_t i = 0; i < br.n; i++) {
      const cylstab_cont_point *pt = &br.pts[i];
      if (pt->type == CYLSTAB_PT_REGULAR)
        continue;
      cJSON *o = cJSON_CreateObject();
      cJSON_AddStringToObject(o, "type", cylstab_point_type_name(pt->type));
      cJSON_AddNumberToObject(o, "nu", pt->orbit.p);
      cJSON_AddNumberToObject(o, "period", pt->orbit.period);
      if (pt->type == CYLSTAB_PT_NS)
        cJSON_AddNumberToObject(o, "angle", pt->angle);
      cJSON_AddBoolToObject(o, "located", pt->located);
      if (!pt->located)
        cJSON_AddStringToObject(o, "note", pt->note);
      cJSON_AddNumberToObject(o, "beta_amp",
                              cli_orbit_amp(&pt->orbit, CYLSTAB_BETA));
      cJSON_AddNumberToObject(o, "gamma_amp",
                              cli_orbit_amp(&pt->orbit, CYLSTAB_GAMMA));
      cJSON_AddBoolToObject(o, "stable", pt->orbit.stable);
      cJSON_AddItemToArray(sp, o);
    }
    cJSON *ends = cJSON_AddArrayToObject(j, "ends");
    for (int k = 0; k < 2; k++) {
      if ((k == 0 && direction > 0) || (k == 1 && direction < 0))
        continue;
      cJSON *e = cJSON_CreateObject();
      cJSON_AddStringToObject(e, "direction", k == 0 ? "down" : "up");
      cJSON_AddBoolToObject(e, "ok", br.end_status[k] >= 0);
      cJSON_AddStringToObject(e, "reason", br.end_reason[k]);
      cJSON_AddItemToArray(ends, e);
    }
    if (from_hopf) {
      cJSON *hj = cJSON_AddObjectToObject(j, "hopf");
      cJSON_AddNumberToObject(hj, "nu", hopf.p);
      cJSON_AddNumberToObject(hj, "omega", hopf.omega);
      cJSON_AddNumberToObject(hj, "period", 6.283185307179586 / hopf.omega);
      cJSON_AddNumberToObject(hj, "l1", hopf.l1);
      cJSON_AddNumberToObject(hj, "dre_dnu", hopf.dre_dp);
      cJSON_AddNumberToObject(hj, "start_nu", start.p);
    }
    cJSON_AddNumberToObject(j, "points", (double)br.n);
    cJSON_AddNumberToObject(j, "newton_iters", (double)br.newton_iters);
    cJSON_AddNumberToObject(j, "failed_steps", (double)br.failed_steps);
    rc = cli_print_json(&ctx, j);
  } else {
    if (from_hopf)
      printf("start: Hopf point nu = %.10f (omega %.10g, period %.10g, l1 "
             "%.6g); first orbit at nu = %.10f\n",
             hopf.p, hopf.omega, 6.283185307179586 / hopf.omega, hopf.l1,
             start.p);
    for (size_t i = 0; i < br.n; i++) {
      const cylstab_cont_point *pt = &br.pts[i];
      if (pt->type == CYLSTAB_PT_REGULAR)
        continue;
      printf("%-5s nu = %.10f  period = %.10g",
             cylstab_point_type_name(pt->type), pt->orbit.p, pt->orbit.period);
      if (pt->type == CYLSTAB_PT_NS)
        printf("  angle = %.10g rad", pt->angle);
      printf("  beta_amp = %.6g  gamma_amp = %.6g  %s%s\n",
             cli_orbit_amp(&pt->orbit, CYLSTAB_BETA),
             cli_orbit_amp(&pt->orbit, CYLSTAB_GAMMA),
             pt->orbit.stable ? "stable" : "unstable",
             pt->located ? "" : "  (detected, not located)");
    }
    printf("%zu points, %ld Newton iterations, %zu failed steps retried\n",
           br.n, br.newton_iters, br.failed_steps);
  }
  fflush(stdout);
  for (int k = 0; k < 2; k++) {
    if ((k == 0 && direction > 0) || (k == 1 && direction < 0))
      continue;
    if (br.end_status[k] < 0)
      cli_error(&ctx, CLI_FAIL, "branch %s: %s (%s written up to there)",
                k == 0 ? "down" : "up", br.end_reason[k], out_path);
    else if (br.end_status[k] != CYLSTAB_OK)
      cli_error(&ctx, CLI_OK, "note: branch %s: %s", k == 0 ? "down" : "up",
                br.end_reason[k]);
  }
  if (failed)
    rc = CLI_FAIL;
done:
  cylstab_branch_free(&br);
  cli_orbit_teardown(&env);
  cli_free(&ctx);
  return rc;
}
