/* cylstab hopf: the Hopf points of the trivial equilibrium along nu. */
#include "cli.h"
#include "verbs.h"

#include "cylstab/cylinder/stability.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab hopf --nu A:B[:STEP] [--json] [--params FILE] [--set "
    "K=V]...\n\n"
    "Hopf points of the trivial equilibrium (gamma = beta = 0) for nu in "
    "[A, B]:\n"
    "eigenvalues on a grid of step STEP (default hopf_step = 0.005), every\n"
    "complex pair followed from point to point, each sign change of its "
    "real\n"
    "part refined with Brent's method to hopf_tol (1e-10) in nu. For each:\n"
    "  nu         nu_H; v_ms the speed in m/s\n"
    "  omega      crossing frequency Im lambda, 1/tau (freq_hz in Hz)\n"
    "  dre_dnu    transversality d(Re lambda)/d nu (> 0: loses stability as "
    "nu grows)\n"
    "  secondary  another pair already unstable there\n"
    "  l1         first Lyapunov coefficient (Kuznetsov, <q,q> = 1)\n"
    "  criticality supercritical (l1 < 0, a stable cycle) or subcritical\n"
    "  mode       pitch / roll / yaw from the critical eigenvector\n"
    "  hurwitz    whether Delta_5 changes sign across the crossing (the "
    "Routh-Hurwitz\n"
    "             view of the same event)\n\n"
    "  --nu A:B[:STEP]   range of the dimensionless speed, 0 < A < B\n"
    "  --json            a JSON list of objects instead of the table\n"
    "Progress goes to standard error when it is a terminal.\n" CLI_COMMON_HELP;

enum { MAX_HOPF = 256 };

static void progress(size_t done, size_t total, void *ctx) {
  (void)ctx;
  if (done % 50 == 0 || done == total)
    fprintf(stderr, "\rcylstab: hopf: %zu of %zu grid points", done, total);
}

int cli_cmd_hopf(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "hopf", argc);
  const char *nu_arg = NULL;
  int rc = CLI_OK, json = 0;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_FLAG("json", &json),
      CLI_OPTS_END,
  };
  cylstab_hopf_point *hp = NULL;
  if (cli_parse(&ctx, argc, argv, opts, help, &rc))
    goto done;
  if ((rc = cli_require(&ctx, nu_arg, "--nu A:B is required (0 < A < B)")) !=
      CLI_OK)
    goto done;
  double a, b, step;
  if ((rc = cli_parse_range(&ctx, "--nu", nu_arg, 1, &a, &b, &step)) != CLI_OK)
    goto done;
  if (isnan(step))
    step = ctx.params.hopf_step;
  if ((b - a) / step > 1e7) {
    rc = cli_error(&ctx, CLI_USAGE, "--nu %s: %.3g grid points, too many",
                   nu_arg, (b - a) / step);
    goto done;
  }
  cylstab_model model;
  if ((rc = cli_model_init(&ctx, &model)) != CLI_OK)
    goto done;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  ho.p_tol = ctx.params.hopf_tol;
  int show = cli_stderr_is_tty() && (b - a) / step > 2000;
  if (show)
    ho.progress = progress;
  hp = calloc(MAX_HOPF, sizeof *hp);
  if (hp == NULL) {
    rc = cli_error(&ctx, CLI_FAIL, "out of memory");
    goto done;
  }
  size_t nf = 0;
  int st = cylstab_stability_hopf_model(&model, a, b, step, &ho, hp, MAX_HOPF,
                                        &nf, &diag);
  if (show)
    fputc('\n', stderr);
  if (st != CYLSTAB_OK) {
    rc = cli_lib_error(&ctx, st, &diag);
    goto done;
  }
  size_t ns = nf < MAX_HOPF ? nf : MAX_HOPF;
  double vs = model.derived.v_scale, w0 = model.derived.w0;
  const double two_pi = 6.283185307179586;
  if (json) {
    cJSON *arr = cJSON_CreateArray();
    for (size_t i = 0; i < ns; i++) {
      cJSON *o = cJSON_CreateObject();
      cJSON_AddNumberToObject(o, "nu", hp[i].p);
      cJSON_AddNumberToObject(o, "v_ms", hp[i].p * vs);
      cJSON_AddNumberToObject(o, "omega", hp[i].omega);
      cJSON_AddNumberToObject(o, "freq_hz", hp[i].omega * w0 / two_pi);
      cJSON_AddNumberToObject(o, "dre_dnu", hp[i].dre_dp);
      cJSON_AddBoolToObject(o, "secondary", hp[i].secondary);
      cJSON_AddNumberToObject(o, "l1", hp[i].l1);
      cJSON_AddStringToObject(o, "criticality",
                              hp[i].supercritical ? "supercritical"
                                                  : "subcritical");
      cJSON_AddStringToObject(o, "mode", cylstab_mode_name(hp[i].mode));
      cJSON_AddBoolToObject(o, "hurwitz_sign_change",
                            hp[i].hurwitz_sign_change);
      cJSON_AddItemToArray(arr, o);
    }
    if ((rc = cli_print_json(&ctx, arr)) != CLI_OK)
      goto done;
  } else {
    printf("# Hopf points of the trivial equilibrium, nu in [%.17g, %.17g], "
           "grid step %g, refined to %g: %zu found\n",
           a, b, step, ho.p_tol, nf);
    printf("nu,v_ms,omega,freq_hz,dre_dnu,secondary,l1,criticality,mode,"
           "hurwitz_sign_change\n");
    for (size_t i = 0; i < ns; i++)
      printf("%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%s,%s,%d\n", hp[i].p,
             hp[i].p * vs, hp[i].omega, hp[i].omega * w0 / two_pi, hp[i].dre_dp,
             hp[i].secondary, hp[i].l1,
             hp[i].supercritical ? "supercritical" : "subcritical",
             cylstab_mode_name(hp[i].mode), hp[i].hurwitz_sign_change);
  }
  if (nf > ns)
    cli_error(&ctx, CLI_OK, "note: %zu Hopf points, only the first %zu shown",
              nf, ns);
done:
  free(hp);
  cli_free(&ctx);
  return rc;
}
