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
    "Prints nu, the period in tau and in s, the yaw and roll amplitudes "
    "(half\n"
    "peak-to-peak of beta and gamma, rad), the mean pitch, the multipliers, "
    "the\n"
    "error of the trivial multiplier |mu - 1| and the stability (all "
    "nontrivial\n"
    "|mu| <= 1 + floquet_tol).\n\n"
    "  --nu X            dimensionless flow speed v/sqrt(g l), > 0\n"
    "  --velocity V      flow speed in m/s, > 0\n"
    "  --from sim        start from a simulation (the only start for one "
    "orbit)\n"
    "  --y0 LIST         initial state of the simulation (default beta = "
    "0.01)\n"
    "  --json            JSON object with the keys nu, velocity_ms, period, "
    "period_s,\n"
    "                    yaw_amp, roll_amp, theta_mean, multipliers ([re, "
    "im] pairs),\n"
    "                    trivial_multiplier_error, mu_max (largest "
    "nontrivial |mu|),\n"
    "                    n_unstable, stable, residual, "
    "newton_iters\n" CLI_COMMON_HELP
    "\nExit code 1 when no orbit is found (the simulation diverged, did not "
    "recur,\nor Newton failed): the message says which.\n";

typedef struct orbit_args {
  cylstab_speed speed;
  double y0[CYLSTAB_NSTATE];
} orbit_args;

static int orbit_parse(cli_ctx *ctx, int argc, char **argv, orbit_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *from = "sim", *y0_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg), CLI_ARG("velocity", &vel_arg),
      CLI_ARG("from", &from), CLI_ARG("y0", &y0_arg),
      CLI_OPTS_END,
  };
  int rc = CLI_OK;
  /* --from is checked before the parameters are loaded */
  if (cli_parse_options(ctx, argc, argv, opts, help, &rc))
    return rc == CLI_OK ? CLI_STOP : rc;
  if (strcmp(from, "sim") != 0)
    return cli_error(ctx, CLI_USAGE,
                     "--from '%s': accepted: sim (a Hopf start belongs to "
                     "`cylstab continue --from hopf`)",
                     from);
  if ((rc = cli_load_params(ctx)) != CLI_OK)
    return rc;
  if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &a->speed, NULL)) !=
      CLI_OK)
    return rc;
  return cli_parse_y0(ctx, y0_arg, a->y0);
}

static int orbit_run(const cli_ctx *ctx, const orbit_args *a,
                     cli_orbit_env *env, cylstab_orbit *o) {
  int rc = cli_orbit_setup(ctx, a->speed.nu, env);
  if (rc != CLI_OK)
    return rc;
  return cli_orbit_from_sim(ctx, env, a->speed.nu, a->y0, o);
}

static int orbit_print(const cli_ctx *ctx, const orbit_args *a,
                       const cli_orbit_env *env, const cylstab_orbit *o) {
  if (ctx->json) {
    cJSON *j = cli_orbit_json(&env->model, o);
    if (j != NULL)
      cJSON_AddNumberToObject(j, "velocity_ms", a->speed.velocity);
    return cli_print_json(ctx, j);
  }
  printf("nu = %s\nperiod = %s tau = %s s\n", cli_n(o->p).s,
         cli_n(o->period).s, cli_n(o->period / env->model.derived.w0).s);
  printf("yaw_amp = %s rad\nroll_amp = %s rad\ntheta_mean = %s rad\n",
         cli_n(cli_orbit_amp(o, CYLSTAB_BETA)).s,
         cli_n(cli_orbit_amp(o, CYLSTAB_GAMMA)).s,
         cli_n(o->xmean[CYLSTAB_THETA]).s);
  printf("multipliers (re, im, |mu|):\n");
  for (size_t i = 0; i < o->n; i++)
    printf("  %s %s  %s%s\n", cli_n(o->mult_re[i]).s, cli_n(o->mult_im[i]).s,
           cli_n(hypot(o->mult_re[i], o->mult_im[i])).s,
           i == o->trivial ? "  (trivial)" : "");
  printf("trivial_multiplier_error = %s\nresidual = %s (%ld Newton "
         "iterations)\n",
         cli_n(o->trivial_error).s, cli_n(o->residual).s, o->newton_iters);
  printf("stable = %s (%zu unstable multipliers)\n", o->stable ? "yes" : "no",
         o->n_unstable);
  return CLI_OK;
}

int cli_cmd_orbit(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "orbit", argc);
  orbit_args a;
  memset(&a, 0, sizeof a);
  cli_orbit_env env;
  memset(&env, 0, sizeof env);
  cylstab_orbit o;
  memset(&o, 0, sizeof o);
  int rc = orbit_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = orbit_run(&ctx, &a, &env, &o);
  if (rc == CLI_OK)
    rc = orbit_print(&ctx, &a, &env, &o);
  cli_orbit_teardown(&env);
  return cli_finish(&ctx, rc);
}
