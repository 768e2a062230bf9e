/* cylstab equilibria: every equilibrium of system (10) at one speed, found
 * with KINSOL from a grid of sideslip starts, deduplicated. */
#include "cli.h"
#include "verbs.h"

#include "cylstab/cylinder/equilibria.h"
#include "cylstab/cylinder/model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab equilibria (--nu X | --velocity V) [--beta-range A:B]\n"
    "                          [--starts N] [--params FILE] [--set K=V]...\n\n"
    "Every equilibrium of the equations of motion (system 10) at one speed "
    "with\n"
    "the sideslip beta in [A, B]: KINSOL (Newton, analytic Jacobian) from N\n"
    "starting points on that range, plus the trivial state; roots closer "
    "than\n"
    "eq_dedup_tol are one. Output: CSV on standard output with the columns\n"
    "  theta,dtheta,gamma,dgamma,beta,dbeta,residual,trivial,starts\n"
    "(angles in rad; residual = max-norm of the right-hand side there;\n"
    "starts = how many starting points converged to it), preceded by "
    "comment\n"
    "lines (#) with the speed and the search.\n\n"
    "  --nu X            dimensionless flow speed v/sqrt(g l), > 0\n"
    "  --velocity V      flow speed in m/s, > 0\n"
    "  --beta-range A:B  sideslip range, rad (default eq_beta_lo:eq_beta_hi "
    "=\n"
    "                    -1.2:1.2)\n"
    "  --starts N        starting points (default eq_starts = 97)\n"
    "Tolerances: eq_tol (accepted residual), eq_max_iter, eq_dedup_tol "
    "([solver]).\n" CLI_COMMON_HELP;

int cli_cmd_equilibria(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "equilibria", argc);
  const char *nu_arg = NULL, *vel_arg = NULL, *beta_arg = NULL,
             *starts_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("beta-range", &beta_arg),
      CLI_ARG("starts", &starts_arg),
      CLI_OPTS_END,
  };
  int rc = CLI_OK;
  cylstab_equilibrium *eq = NULL;
  if (cli_parse(&ctx, argc, argv, opts, help, &rc))
    goto done;
  cylstab_speed speed;
  if ((rc = cli_resolve_speed(&ctx, nu_arg, vel_arg, 1, &speed, NULL)) !=
      CLI_OK)
    goto done;
  double blo = ctx.params.eq_beta_lo, bhi = ctx.params.eq_beta_hi;
  if (beta_arg != NULL) {
    if ((rc = cli_parse_interval(&ctx, "--beta-range", beta_arg, 0, &blo, &bhi,
                                 "expected A:B (the grid is --starts)")) !=
        CLI_OK)
      goto done;
  }
  long n_starts = ctx.params.eq_starts;
  if (starts_arg != NULL) {
    double v;
    if ((rc = cli_parse_double(&ctx, "--starts", starts_arg, &v)) != CLI_OK)
      goto done;
    if (!(v >= 2.0 && v <= 1e6 && v == floor(v))) {
      rc =
          cli_error(&ctx, CLI_USAGE,
                    "--starts %s: expected an integer in [2, 1e6]", starts_arg);
      goto done;
    }
    n_starts = (long)v;
  }
  cylstab_model model;
  if ((rc = cli_model_init(&ctx, &model)) != CLI_OK)
    goto done;
  cylstab_equilibria_opts eo;
  cylstab_equilibria_opts_from_params(&ctx.params, &eo);
  size_t cap = (size_t)n_starts + 1, nf = 0, nfail = 0;
  eq = calloc(cap, sizeof *eq);
  if (eq == NULL) {
    rc = cli_error(&ctx, CLI_FAIL, "out of memory");
    goto done;
  }
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_equilibria_model_find(&model, speed.nu, blo, bhi,
                                         (size_t)n_starts, &eo, eq, cap, &nf,
                                         &nfail, &diag);
  if (st != CYLSTAB_OK) {
    rc = cli_lib_error(&ctx, st, &diag);
    goto done;
  }
  printf("# equilibria of system (10) at nu = %.17g (v = %.6g m/s)\n", speed.nu,
         speed.velocity);
  printf("# beta in [%.17g, %.17g], %ld starts + the trivial state, %zu did "
         "not converge; %zu distinct equilibria\n",
         blo, bhi, n_starts, nfail, nf);
  printf("theta,dtheta,gamma,dgamma,beta,dbeta,residual,trivial,starts\n");
  for (size_t i = 0; i < nf; i++) {
    for (int k = 0; k < CYLSTAB_NSTATE; k++)
      printf("%.17g,", eq[i].x[k] + 0.0); /* no -0 */
    printf("%.3g,%d,%zu\n", eq[i].residual, eq[i].trivial, eq[i].n_starts);
  }
done:
  free(eq);
  cli_free(&ctx);
  return rc;
}
