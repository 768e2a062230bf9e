/* cylstab stability: the engineer's query at one speed — eigenvalues by
 * mode, Routh-Hurwitz, the Hopf points around, and a verdict. */
#include "cli.h"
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
    "K=V]...\n\n"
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
    "  --json            JSON with the keys equilibrium, eigenvalues, routh, "
    "hopf,\n"
    "                    pairs, verdict\n"
    "  --hopf-range A:B  nu range searched for Hopf points, A < X < B\n"
    "                    (default min(0.05, X/2) : max(5, 2X))\n"
    "Grid step hopf_step, refinement hopf_tol, Routh zero test "
    "routh_zero_tol\n"
    "([solver]).\n" CLI_COMMON_HELP;

static cJSON *hopf_json(const cylstab_hopf_point *h, double vs) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "nu", h->p);
  cJSON_AddNumberToObject(o, "v_ms", h->p * vs);
  cJSON_AddNumberToObject(o, "omega", h->omega);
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

int cli_cmd_stability(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "stability", argc);
  const char *nu_arg = NULL, *vel_arg = NULL, *range_arg = NULL;
  int rc = CLI_OK, json = 0;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_FLAG("json", &json),
      CLI_ARG("hopf-range", &range_arg),
      CLI_OPTS_END,
  };
  cylstab_stability_query *q = NULL;
  cylstab_eigen_work *w = NULL;
  if (cli_parse(&ctx, argc, argv, opts, help, &rc))
    goto done;
  cylstab_speed speed;
  if ((rc = cli_resolve_speed(&ctx, nu_arg, vel_arg, 1, &speed, NULL)) !=
      CLI_OK)
    goto done;
  double nu = speed.nu;
  double lo = fmin(0.05, nu / 2.0), hi = fmax(5.0, 2.0 * nu);
  if (range_arg != NULL) {
    if ((rc = cli_parse_interval(&ctx, "--hopf-range", range_arg, 1, &lo, &hi,
                                 "expected A:B (the step is hopf_step)")) !=
        CLI_OK)
      goto done;
    if (!(lo < nu && nu < hi)) {
      rc = cli_error(&ctx, CLI_USAGE,
                     "--hopf-range %s must contain nu = %g strictly inside",
                     range_arg, nu);
      goto done;
    }
  }
  cylstab_model model;
  if ((rc = cli_model_init(&ctx, &model)) != CLI_OK)
    goto done;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_eigen_work_create(CYLSTAB_NSTATE, &w, &diag);
  if (st != CYLSTAB_OK) {
    rc = cli_lib_error(&ctx, st, &diag);
    goto done;
  }
  q = malloc(sizeof *q);
  if (q == NULL) {
    rc = cli_error(&ctx, CLI_FAIL, "out of memory");
    goto done;
  }
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  ho.p_tol = ctx.params.hopf_tol;
  st = cylstab_stability_query_run(&model, nu, lo, hi, ctx.params.hopf_step,
                                   ctx.params.routh_zero_tol, &ho, w, q, &diag);
  if (st != CYLSTAB_OK) {
    rc = cli_lib_error(&ctx, st, &diag);
    goto done;
  }
  const cylstab_stability_report *r = &q->rep;
  cylstab_ode ode;
  cylstab_model_ode(&model, nu, &ode);
  double res = NAN;
  cylstab_equilibria_residual(&ode, r->x, &res);
  double vs = model.derived.v_scale;
  if (json) {
    cJSON *root = cJSON_CreateObject();
    cJSON_AddNumberToObject(root, "nu", nu);
    cJSON_AddNumberToObject(root, "v_ms", speed.velocity);
    cJSON *eq = cJSON_AddObjectToObject(root, "equilibrium");
    cJSON_AddNumberToObject(eq, "theta", r->x[CYLSTAB_THETA]);
    cJSON_AddNumberToObject(eq, "gamma", r->x[CYLSTAB_GAMMA]);
    cJSON_AddNumberToObject(eq, "beta", r->x[CYLSTAB_BETA]);
    cJSON_AddItemToObject(eq, "state",
                          cJSON_CreateDoubleArray(r->x, CYLSTAB_NSTATE));
    cJSON_AddNumberToObject(eq, "residual", res);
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
        ro, "hurwitz",
        cJSON_CreateDoubleArray(r->routh.hurwitz, CYLSTAB_NSTATE));
    cJSON_AddItemToObject(
        ro, "first_column",
        cJSON_CreateDoubleArray(r->routh.first_col, CYLSTAB_NSTATE + 1));
    cJSON_AddItemToObject(
        ro, "charpoly",
        cJSON_CreateDoubleArray(r->charpoly, CYLSTAB_NSTATE + 1));
    cJSON_AddNumberToObject(ro, "on_axis", r->routh.n_axis);
    cJSON_AddBoolToObject(ro, "stable", r->routh.hurwitz_stable);
    cJSON *hj = cJSON_AddArrayToObject(root, "hopf");
    if (q->i_below >= 0) {
      cJSON *o = hopf_json(&q->hopf[q->i_below], vs);
      cJSON_AddStringToObject(o, "side", "below");
      cJSON_AddItemToArray(hj, o);
    }
    if (q->i_above >= 0) {
      cJSON *o = hopf_json(&q->hopf[q->i_above], vs);
      cJSON_AddStringToObject(o, "side", "above");
      cJSON_AddItemToArray(hj, o);
    }
    cJSON *pj = cJSON_AddArrayToObject(root, "pairs");
    for (size_t k = 0; k < q->n_pairs; k++) {
      const cylstab_stability_pair *p = &q->pair[k];
      cJSON *o = cJSON_CreateObject();
      cJSON_AddStringToObject(o, "mode", cylstab_mode_name(p->mode));
      cJSON_AddNumberToObject(o, "re", p->re);
      cJSON_AddNumberToObject(o, "im", p->im);
      cJSON_AddItemToObject(o, "hopf_below",
                            p->has_below ? hopf_json(&p->below, vs)
                                         : cJSON_CreateNull());
      cJSON_AddItemToObject(o, "hopf_above",
                            p->has_above ? hopf_json(&p->above, vs)
                                         : cJSON_CreateNull());
      cJSON_AddItemToArray(pj, o);
    }
    cJSON_AddStringToObject(root, "verdict", q->verdict);
    rc = cli_print_json(&ctx, root);
    goto done;
  }
  printf("Stability of the trivial equilibrium at nu = %.10g (v = %.4g m/s, "
         "Re = %.3g, Sh = %.4g)\n\n",
         nu, speed.velocity, speed.Re, speed.Sh);
  printf("Equilibrium: theta = %.6g rad (%.4g deg nose-down), gamma = beta = "
         "0; residual %.2g\n\n",
         r->x[CYLSTAB_THETA], -r->x[CYLSTAB_THETA] * 57.29577951308232, res);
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
done:
  free(q);
  cylstab_eigen_work_free(w);
  cli_free(&ctx);
  return rc;
}
