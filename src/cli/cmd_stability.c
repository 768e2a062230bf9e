/* cylstab stability: the engineer's query at one speed — eigenvalues by
 * mode, Routh-Hurwitz, the Hopf points around, and a verdict. */
#include "cli.h"
#include "model_impl.h"
#include "verbs.h"

#include "cylstab/cylinder/equilibria.h"
#include "cylstab/cylinder/stability.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab stability (--nu X | --velocity V) [--json]\n"
    "                         [--hopf-range A:B] [--params FILE] [--set "
    "K=V]...\n"
    "       cylstab stability --model FILE.so [--y0 LIST] [--set NAME=V]... "
    "[--json]\n\n"
    "Linear stability of the trivial equilibrium (gamma = beta = 0, theta =\n"
    "-R nu^2 cxa(0)) at one speed, seen two ways side by side:\n"
    " - Routh-Hurwitz on the characteristic polynomial (computed from the\n"
    "   Jacobian, not from the eigenvalues): sign changes of the first "
    "column of\n"
    "   the Routh array = roots in the right half-plane, Hurwitz "
    "determinants;\n"
    " - the eigenvalues (LAPACK dgeev) labelled pitch / roll / yaw from the\n"
    "   eigenvector, each oscillatory pair followed in nu to the Hopf points "
    "where\n"
    "   it changes stability, with the first Lyapunov coefficient l1 there: "
    "a\n"
    "   supercritical Hopf (l1 < 0) means the instability saturates into a "
    "bounded\n"
    "   oscillation, a subcritical one that it does not.\n"
    "Then a plain-language verdict built from these numbers.\n\n"
    "  --nu X            dimensionless flow speed v/sqrt(g l), > 0\n"
    "  --velocity V      flow speed in m/s, > 0\n"
    "  --json            JSON with the keys nu, velocity_ms, equilibrium, "
    "eigenvalues,\n"
    "                    routh, hopf, pairs, verdict (a Hopf point: nu, "
    "velocity_ms,\n"
    "                    omega, freq_hz, dre_dnu, secondary, l1, "
    "criticality, mode)\n"
    "  --hopf-range A:B  nu range searched for Hopf points, A < X < B\n"
    "                    (default min(0.05, X/2) : max(5, 2X))\n"
    "  --model FILE.so   a model of one's own (docs/library.md section 6): "
    "its\n"
    "                    equilibrium by Newton from --y0 (default the "
    "origin), the\n"
    "                    eigenvalues, how many have Re > 0, the Routh-Hurwitz "
    "count\n"
    "                    (JSON: model, equilibrium, residual, eigenvalues as "
    "[re, im],\n"
    "                    n_unstable, routh_sign_changes, stable)\n"
    "Grid step hopf_step, refinement hopf_tol, Routh zero test "
    "routh_zero_tol\n"
    "([solver]).\n" CLI_COMMON_HELP;

static cJSON *hopf_json(const cylstab_hopf_point *h, double vs, double w0) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "nu", h->p);
  cJSON_AddNumberToObject(o, "velocity_ms", h->p * vs);
  cJSON_AddNumberToObject(o, "omega", h->omega);
  cJSON_AddNumberToObject(o, "freq_hz", h->omega * w0 / 6.283185307179586);
  cJSON_AddNumberToObject(o, "dre_dnu", h->dre_dp);
  cJSON_AddBoolToObject(o, "secondary", h->secondary);
  cJSON_AddNumberToObject(o, "l1", h->l1);
  cJSON_AddStringToObject(o, "criticality",
                          h->supercritical ? "supercritical" : "subcritical");
  cJSON_AddStringToObject(o, "mode", cylstab_mode_name(h->mode));
  return o;
}

static void print_hopf_line(const char *what, const cylstab_hopf_point *h,
                            double vs) {
  printf("  %s nu = %.10g (%.4g m/s): omega = %.6g, dRe/dnu = %.4g, l1 = "
         "%.4g, %s, %s pair%s\n",
         what, h->p, h->p * vs, h->omega, h->dre_dp, h->l1,
         h->supercritical ? "supercritical" : "subcritical",
         cylstab_mode_name(h->mode), h->secondary ? ", secondary" : "");
}

typedef struct stability_args {
  cylstab_speed speed;
  int velocity_given;
  double lo, hi; /* the Hopf search range */
} stability_args;

typedef struct stability_result {
  cylstab_stability_query *q;
  double residual; /* of the equilibrium */
  double v_scale, w0;
} stability_result;

static int stability_parse(cli_ctx *ctx, int argc, char **argv,
                           stability_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *range_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("hopf-range", &range_arg),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &a->speed, NULL)) !=
      CLI_OK)
    return rc;
  a->velocity_given = vel_arg != NULL;
  double nu = a->speed.nu;
  a->lo = fmin(0.05, nu / 2.0);
  a->hi = fmax(5.0, 2.0 * nu);
  if (range_arg != NULL) {
    if ((rc = cli_parse_interval(
             ctx, "--hopf-range", range_arg, 1, &a->lo, &a->hi,
             "expected A:B (the step is hopf_step)")) != CLI_OK ||
        (rc = cli_check_nu(ctx, "--hopf-range", range_arg, a->lo, 0)) != CLI_OK)
      return rc;
    if (!(a->lo < nu && nu < a->hi))
      return cli_error(ctx, CLI_USAGE,
                       "--hopf-range %s must contain nu = %s strictly inside",
                       range_arg, cli_n(nu).s);
  }
  /* the scan over [lo, hi] and the follows of each pair from nu to either
   * end: all on that grid */
  char what[300];
  snprintf(what, sizeof what, "%s%s (nu = %s)",
           range_arg != NULL ? "--hopf-range " : "the default range",
           range_arg != NULL ? range_arg : "", cli_n(nu).s);
  return cli_check_hopf_grid(ctx, what, a->lo, a->hi, ctx->params.hopf_step);
}

static int stability_run(const cli_ctx *ctx, const stability_args *a,
                         stability_result *r) {
  cylstab_model model;
  int rc = cli_model_init(ctx, &model);
  if (rc != CLI_OK)
    return rc;
  r->v_scale = model.derived.v_scale;
  r->w0 = model.derived.w0;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  cylstab_eigen_work *w = NULL;
  int st = cylstab_eigen_work_create(CYLSTAB_NSTATE, &w, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  r->q = malloc(sizeof *r->q);
  if (r->q == NULL) {
    cylstab_eigen_work_free(w);
    return cli_error(ctx, CLI_FAIL, "out of memory");
  }
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  ho.p_tol = ctx->params.hopf_tol;
  st = cylstab_stability_query_run(
      &model, a->speed.nu, a->lo, a->hi, ctx->params.hopf_step,
      ctx->params.routh_zero_tol, &ho, w, r->q, &diag);
  cylstab_eigen_work_free(w);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  /* the verdict's follow-up (the library names the speed alone) asks
   * the user's question: their parameters and speed */
  char *hint = strstr(r->q->verdict, "`cylstab regime ");
  if (hint != NULL) {
    char speed_opt[64], cmd[1024];
    cli_speed_option(ctx, &a->speed, a->velocity_given, speed_opt,
                     sizeof speed_opt);
    cli_followup(ctx, "regime", speed_opt, cmd, sizeof cmd);
    size_t room = sizeof r->q->verdict - (size_t)(hint - r->q->verdict);
    snprintf(hint, room, "`%s`.", cmd);
  }
  cylstab_ode ode;
  cylstab_model_ode(&model, a->speed.nu, &ode);
  r->residual = NAN;
  cylstab_equilibria_residual(&ode, r->q->rep.x, &r->residual);
  return CLI_OK;
}

static cJSON *stability_json(const stability_args *a,
                             const stability_result *res) {
  const cylstab_stability_query *q = res->q;
  const cylstab_stability_report *r = &q->rep;
  double vs = res->v_scale, w0 = res->w0;
  cJSON *root = cJSON_CreateObject();
  cJSON_AddNumberToObject(root, "nu", a->speed.nu);
  cJSON_AddNumberToObject(root, "velocity_ms", a->speed.velocity);
  cJSON *eq = cJSON_AddObjectToObject(root, "equilibrium");
  cJSON_AddNumberToObject(eq, "theta", r->x[CYLSTAB_THETA]);
  cJSON_AddNumberToObject(eq, "gamma", r->x[CYLSTAB_GAMMA]);
  cJSON_AddNumberToObject(eq, "beta", r->x[CYLSTAB_BETA]);
  cJSON_AddItemToObject(eq, "state",
                        cJSON_CreateDoubleArray(r->x, CYLSTAB_NSTATE));
  cJSON_AddNumberToObject(eq, "residual", res->residual);
  cJSON *ev = cJSON_AddArrayToObject(root, "eigenvalues");
  for (int i = 0; i < CYLSTAB_NSTATE; i++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "re", r->wr[i]);
    cJSON_AddNumberToObject(o, "im", r->wi[i]);
    cJSON_AddStringToObject(o, "mode", cylstab_mode_name(r->mode[i]));
    cJSON_AddNumberToObject(o, "freq_hz", r->freq_hz[i]);
    cJSON *e = cJSON_AddObjectToObject(o, "energy");
    cJSON_AddNumberToObject(e, "pitch", r->energy[i][0]);
    cJSON_AddNumberToObject(e, "roll", r->energy[i][1]);
    cJSON_AddNumberToObject(e, "yaw", r->energy[i][2]);
    cJSON_AddItemToArray(ev, o);
  }
  cJSON *ro = cJSON_AddObjectToObject(root, "routh");
  cJSON_AddNumberToObject(ro, "sign_changes", r->routh.sign_changes);
  cJSON_AddItemToObject(
      ro, "hurwitz", cJSON_CreateDoubleArray(r->routh.hurwitz, CYLSTAB_NSTATE));
  cJSON_AddItemToObject(
      ro, "first_column",
      cJSON_CreateDoubleArray(r->routh.first_col, CYLSTAB_NSTATE + 1));
  cJSON_AddItemToObject(
      ro, "charpoly", cJSON_CreateDoubleArray(r->charpoly, CYLSTAB_NSTATE + 1));
  cJSON_AddNumberToObject(ro, "on_axis", r->routh.n_axis);
  cJSON_AddBoolToObject(ro, "stable", r->routh.hurwitz_stable);
  cJSON *hj = cJSON_AddArrayToObject(root, "hopf");
  if (q->i_below >= 0) {
    cJSON *o = hopf_json(&q->hopf[q->i_below], vs, w0);
    cJSON_AddStringToObject(o, "side", "below");
    cJSON_AddItemToArray(hj, o);
  }
  if (q->i_above >= 0) {
    cJSON *o = hopf_json(&q->hopf[q->i_above], vs, w0);
    cJSON_AddStringToObject(o, "side", "above");
    cJSON_AddItemToArray(hj, o);
  }
  cJSON *pj = cJSON_AddArrayToObject(root, "pairs");
  for (size_t k = 0; k < q->n_pairs; k++) {
    const cylstab_stability_pair *p = &q->pair[k];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "mode", cylstab_mode_name(p->mode));
    cJSON_AddBoolToObject(o, "on_axis", p->on_axis);
    cJSON_AddNumberToObject(o, "re", p->re);
    cJSON_AddNumberToObject(o, "im", p->im);
    cJSON_AddItemToObject(o, "hopf_below",
                          p->has_below ? hopf_json(&p->below, vs, w0)
                                       : cJSON_CreateNull());
    cJSON_AddItemToObject(o, "hopf_above",
                          p->has_above ? hopf_json(&p->above, vs, w0)
                                       : cJSON_CreateNull());
    cJSON_AddItemToArray(pj, o);
  }
  cJSON_AddStringToObject(root, "verdict", q->verdict);
  return root;
}

static void stability_text(const stability_args *a,
                           const stability_result *res) {
  const cylstab_stability_query *q = res->q;
  const cylstab_stability_report *r = &q->rep;
  double vs = res->v_scale;
  printf("Stability of the trivial equilibrium at nu = %s (v = %s m/s, "
         "Re = %.3g, Sh = %.4g;\n  nu = %.4g on the paper's speed scale v / "
         "%g m/s)\n\n",
         cli_n(a->speed.nu).s, cli_n(a->speed.velocity).s, a->speed.Re,
         a->speed.Sh, a->speed.velocity / CLI_PAPER_V_SCALE, CLI_PAPER_V_SCALE);
  printf("Equilibrium: theta = %.6g rad (%.4g deg nose-down), gamma = beta = "
         "0; residual %.2g\n\n",
         r->x[CYLSTAB_THETA], -r->x[CYLSTAB_THETA] * 57.29577951308232,
         res->residual);
  printf("Eigenvalues (1/tau; frequency in Hz; eigenvector energy "
         "pitch/roll/yaw):\n");
  for (int i = 0; i < CYLSTAB_NSTATE; i++)
    printf("  %+.6e %+.6ei  %8.4f Hz  %-5s  %.2f/%.2f/%.2f%s\n", r->wr[i],
           r->wi[i], r->freq_hz[i], cylstab_mode_name(r->mode[i]),
           r->energy[i][0], r->energy[i][1], r->energy[i][2],
           r->wr[i] > 0.0 ? "  unstable" : "");
  printf("\nRouth-Hurwitz (characteristic polynomial from the Hessenberg "
         "form):\n  first column:");
  for (int i = 0; i <= CYLSTAB_NSTATE; i++)
    printf(" %.4g", r->routh.first_col[i]);
  printf("\n  sign changes: %d;  Hurwitz determinants:", r->routh.sign_changes);
  for (int i = 0; i < CYLSTAB_NSTATE; i++)
    printf(" D%d = %.4g", i + 1, r->routh.hurwitz[i]);
  printf("\n\nHopf points on nu in [%.4g, %.4g]: %zu\n", q->nu_lo, q->nu_hi,
         q->n_hopf);
  if (q->i_below >= 0)
    print_hopf_line("nearest below:", &q->hopf[q->i_below], vs);
  else
    printf("  none below\n");
  if (q->i_above >= 0)
    print_hopf_line("nearest above:", &q->hopf[q->i_above], vs);
  else
    printf("  none above\n");
  printf("\nVerdict: %s\n", q->verdict);
}

int cli_cmd_stability(int argc, char **argv) {
  if (cli_wants_model(argc, argv))
    return cli_stability_model(argc, argv, help);
  cli_ctx ctx;
  cli_init(&ctx, "stability", argc);
  stability_args a;
  memset(&a, 0, sizeof a);
  stability_result r;
  memset(&r, 0, sizeof r);
  int rc = stability_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = stability_run(&ctx, &a, &r);
  if (rc == CLI_OK) {
    if (ctx.json)
      rc = cli_print_json(&ctx, stability_json(&a, &r));
    else
      stability_text(&a, &r);
  }
  free(r.q);
  return cli_finish(&ctx, rc);
}
