/* cylstab spectrum: eigenvalues by mode and the Routh-Hurwitz count of the
 * trivial equilibrium along nu, as CSV. */
#include "cli.h"
#include "verbs.h"

#include "cylstab/cylinder/stability.h"

#include <math.h>
#include <string.h>

static const char *help =
    "usage: cylstab spectrum --nu A:B:STEP --out FILE.csv\n"
    "                        [--params FILE] [--set K=V]...\n\n"
    "Linear stability of the trivial equilibrium on a grid of speeds. One "
    "row per\n"
    "nu with the columns\n"
    "  nu,v_ms,routh_sign_changes,routh_on_axis,n_unstable,hurwitz5,\n"
    "  re_pitch,im_pitch,re_roll,im_roll,re_yaw,im_yaw,\n"
    "  pair1_re,pair1_im,pair1_mode,pair2_re,...,pair3_mode\n"
    "routh_sign_changes: sign changes of the first column of the Routh "
    "array (from\n"
    "the characteristic polynomial, not the eigenvalues); n_unstable: "
    "eigenvalues\n"
    "with Re > 0 (dgeev); hurwitz5: the Hurwitz determinant Delta_5 (zero "
    "at a\n"
    "Hopf point). re_<mode>/im_<mode>: the oscillatory pair (Im > 0) with "
    "the\n"
    "largest share of its eigenvector energy in that mode's (angle, rate) "
    "pair;\n"
    "pairK: the three pairs by decreasing Im with the label of their "
    "eigenvector\n"
    "(near the 1:1 resonance of yaw and pendulum the pairs exchange "
    "character).\n\n"
    "  --nu A:B:STEP     speeds, 0 < A < B, STEP > 0\n"
    "  --out FILE        output CSV ('-' for standard "
    "output)\n" CLI_COMMON_HELP;

int cli_cmd_spectrum(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "spectrum", argc);
  const char *nu_arg = NULL, *out_path = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("out", &out_path),
      CLI_OPTS_END,
  };
  int rc = CLI_OK;
  cylstab_eigen_work *w = NULL;
  cli_out out = {0};
  if (cli_parse(&ctx, argc, argv, opts, help, &rc))
    goto done;
  if ((rc = cli_require(&ctx, nu_arg, "--nu A:B:STEP is required")) != CLI_OK)
    goto done;
  double a, b, step;
  if ((rc = cli_parse_range(&ctx, "--nu", nu_arg, 1, &a, &b, &step)) != CLI_OK)
    goto done;
  if (isnan(step)) {
    rc = cli_error(&ctx, CLI_USAGE, "--nu %s: give the step, A:B:STEP", nu_arg);
    goto done;
  }
  if ((b - a) / step > 1e7) {
    rc = cli_error(&ctx, CLI_USAGE, "--nu %s: %.3g rows, too many", nu_arg,
                   (b - a) / step);
    goto done;
  }
  if ((rc = cli_require(&ctx, out_path, "--out FILE.csv is required")) !=
      CLI_OK)
    goto done;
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
  if ((rc = cli_out_open(&ctx, out_path, &out)) != CLI_OK)
    goto done;
  fprintf(out.f, "nu,v_ms,routh_sign_changes,routh_on_axis,n_unstable,"
                 "hurwitz5,re_pitch,im_pitch,re_roll,im_roll,re_yaw,im_yaw,"
                 "pair1_re,pair1_im,pair1_mode,pair2_re,pair2_im,pair2_mode,"
                 "pair3_re,pair3_im,pair3_mode\n");
  size_t n = (size_t)floor((b - a) / step + 1e-9);
  for (size_t k = 0; k <= n; k++) {
    double nu = a + step * (double)k, x[CYLSTAB_NSTATE];
    cylstab_model_trivial_state(&model, nu, x);
    cylstab_stability_report r;
    st = cylstab_stability_model(&model, nu, x, ctx.params.routh_zero_tol, w,
                                 &r, &diag);
    if (st != CYLSTAB_OK) {
      cli_out_abort(&out);
      rc = cli_error(&ctx, CLI_FAIL, "at nu = %.10g: %s", nu, diag.message);
      goto done;
    }
    fprintf(out.f, "%.17g,%.17g,%d,%d,%d,%.17g", nu, nu * model.derived.v_scale,
            r.routh.sign_changes, r.routh.n_axis, r.n_unstable,
            r.routh.hurwitz[4]);
    /* The pairs (Im > 0) come first in the report (sorted by Im). */
    size_t np = 0;
    while (np < CYLSTAB_NSTATE && r.wi[np] > 0.0)
      np++;
    for (int m = 0; m < 3; m++) {
      long best = -1;
      for (size_t i = 0; i < np; i++)
        if (best < 0 || r.energy[i][m] > r.energy[best][m])
          best = (long)i;
      if (best >= 0)
        fprintf(out.f, ",%.17g,%.17g", r.wr[best], r.wi[best]);
      else
        fprintf(out.f, ",nan,nan");
    }
    for (size_t i = 0; i < 3; i++) {
      if (i < np)
        fprintf(out.f, ",%.17g,%.17g,%s", r.wr[i], r.wi[i],
                cylstab_mode_name(r.mode[i]));
      else
        fprintf(out.f, ",nan,nan,-");
    }
    fputc('\n', out.f);
  }
  rc = cli_out_commit(&ctx, &out);
done:
  cylstab_eigen_work_free(w);
  cli_free(&ctx);
  return rc;
}
