/* cylstab orbit: the periodic orbit at one speed, by multiple shooting
 * from a simulation, with its Floquet multipliers. */
#include "cli.h"
#include "orbit_common.h"
#include "verbs.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab orbit (--nu X | --velocity V) [--from sim] [--y0 LIST] "
    "[--json]\n"
    "                     [--params FILE] [--set K=V]...\n\n"
    "Find the periodic orbit at one speed: integrate from y0 past the "
    "transient\n"
    "(orbit_transient), measure the period between returns to a Poincare "
    "section\n"
    "(orbit_window, orbit_recur_tol), then solve the multiple-shooting "
    "problem\n"
    "(shoot_segments segments, Newton with a line search by KINSOL to "
    "newton_tol)\n"
    "and compute the Floquet multipliers of the monodromy matrix.\n"
    "Prints nu, the period in tau and in s, the beta and gamma amplitudes "
    "(half\n"
    "peak-to-peak, rad), the mean pitch, the multipliers, the error of the "
    "trivial\n"
    "multiplier |mu - 1| and the stability (all nontrivial |mu| <= 1 + "
    "floquet_tol).\n\n"
    "  --nu X            dimensionless flow speed v/sqrt(g l), > 0\n"
    "  --velocity V      flow speed in m/s, > 0\n"
    "  --from sim        start from a simulation (the only start for one "
    "orbit)\n"
    "  --y0 LIST         initial state of the simulation (default beta = "
    "0.01)\n"
    "  --json            JSON object with the keys nu, period, period_s, "
    "beta_amp,\n"
    "                    gamma_amp, theta_mean, multipliers ([re, im] "
    "pairs),\n"
    "                    trivial_multiplier_error, max_abs_multiplier, "
    "n_unstable,\n"
    "                    stable, residual, newton_iters\n" CLI_COMMON_HELP
    "\nExit code 1 when no orbit is found (the simulation diverged, did not "
    "recur,\nor Newton failed): the message says which.\n";

int cli_cmd_orbit(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "orbit", argc);
  const char *nu_arg = NULL, *vel_arg = NULL, *from = "sim", *y0_arg = NULL;
  int rc = CLI_OK, json = 0;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),  CLI_ARG("velocity", &vel_arg),
      CLI_FLAG("json", &json), CLI_ARG("from", &from),
      CLI_ARG("y0", &y0_arg),  CLI_OPTS_END,
  };
  cli_orbit_env env;
  memset(&env, 0, sizeof env);
  /* --from is checked before the parameters are loaded */
  if (cli_parse_options(&ctx, argc, argv, opts, help, &rc))
    goto done;
  if (strcmp(from, "sim") != 0) {
    rc = cli_error(&ctx, CLI_USAGE,
                   "--from '%s': accepted: sim (a Hopf start belongs to "
                   "`cylstab continue --from hopf`)",
                   from);
    goto done;
  }
  if ((rc = cli_load_params(&ctx)) != CLI_OK)
    goto done;
  cylstab_speed speed;
  if ((rc = cli_resolve_speed(&ctx, nu_arg, vel_arg, 1, &speed, NULL)) !=
      CLI_OK)
    goto done;
  double y0[CYLSTAB_NSTATE];
  if ((rc = cli_parse_y0(&ctx, y0_arg, y0)) != CLI_OK)
    goto done;
  if ((rc = cli_orbit_setup(&ctx, speed.nu, &env)) != CLI_OK)
    goto done;
  cylstab_orbit o;
  if ((rc = cli_orbit_from_sim(&ctx, &env, speed.nu, y0, &o)) != CLI_OK)
    goto done;
  if (json) {
    if ((rc = cli_print_json(&ctx, cli_orbit_json(&env.model, &o))) != CLI_OK)
      goto done;
  } else {
    printf("nu = %.10g\nperiod = %.12g tau = %.12g s\n", o.p, o.period,
           o.period / env.model.derived.w0);
    printf("beta_amp = %.10g rad\ngamma_amp = %.10g rad\ntheta_mean = "
           "%.10g rad\n",
           cli_orbit_amp(&o, CYLSTAB_BETA), cli_orbit_amp(&o, CYLSTAB_GAMMA),
           o.xmean[CYLSTAB_THETA]);
    printf("multipliers (re, im, |mu|):\n");
    for (size_t i = 0; i < o.n; i++)
      printf("  %+.10e %+.10e  %.10g%s\n", o.mult_re[i], o.mult_im[i],
             hypot(o.mult_re[i], o.mult_im[i]),
             i == o.trivial ? "  (trivial)" : "");
    printf("trivial_multiplier_error = %.3g\nresidual = %.3g (%ld Newton "
           "iterations)\n",
           o.trivial_error, o.residual, o.newton_iters);
    printf("stable = %s (%zu unstable multipliers)\n", o.stable ? "yes" : "no",
           o.n_unstable);
  }
  fflush(stdout);
done:
  cli_orbit_teardown(&env);
  cli_free(&ctx);
  return rc;
}
