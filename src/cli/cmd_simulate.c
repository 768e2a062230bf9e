/* cylstab simulate: integrate system (10) with CVODE and write the
 * trajectory and the body-axis angular rates as CSV. */
#include "cli.h"
#include "verbs.h"

#include "cylstab/core/integrate.h"
#include "cylstab/cylinder/model.h"

#include <math.h>
#include <string.h>

static const char *help =
    "usage: cylstab simulate (--nu X | --velocity V) --t-end T --out "
    "FILE.csv\n"
    "                        [--dt-out H] [--y0 a,b,c,d,e,f] [--params FILE] "
    "[--set K=V]...\n\n"
    "Integrate the equations of motion (system 10) from tau = 0 to T with "
    "CVODE\n"
    "and write a CSV with the columns\n"
    "  tau,theta,dtheta,gamma,dgamma,beta,dbeta,t_s,wx,wy,wz\n"
    "(tau = t w0 dimensionless, angles in rad, t_s in s, wx wy wz the "
    "body-axis\n"
    "angular rates in 1/s that the paper's gyroscope records).\n\n"
    "  --nu X            dimensionless flow speed v/sqrt(g l), > 0\n"
    "  --velocity V      flow speed in m/s, > 0\n"
    "  --t-end T         end time in tau units, > 0\n"
    "  --dt-out H        output interval in tau units (default 0.1)\n"
    "  --y0 LIST         initial state theta,theta',gamma,gamma',beta,beta'\n"
    "                    (default all zero but beta = 0.01)\n"
    "  --out FILE        output CSV ('-' for standard output)\n" CLI_COMMON_HELP
    "\nIf an angle leaves the divergence bound (diverge_bound, [solver]) the "
    "file\nholds the motion up to there and a note says so (exit code 0).\n";

int cli_cmd_simulate(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "simulate", argc);
  const char *nu_arg = NULL, *vel_arg = NULL, *out_path = NULL;
  const char *tend_arg = NULL, *dt_arg = NULL, *y0_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("out", &out_path),
      CLI_ARG("t-end", &tend_arg),
      CLI_ARG("dt-out", &dt_arg),
      CLI_ARG("y0", &y0_arg),
      CLI_OPTS_END,
  };
  int rc = CLI_OK;
  cylstab_integrator *it = NULL;
  cli_out out = {0};
  if (cli_parse(&ctx, argc, argv, opts, help, &rc))
    goto done;
  cylstab_speed speed;
  if ((rc = cli_resolve_speed(&ctx, nu_arg, vel_arg, 1, &speed, NULL)) !=
      CLI_OK)
    goto done;
  double t_end, dt = 0.1;
  if ((rc = cli_require(&ctx, tend_arg,
                        "--t-end T is required (tau units, > 0)")) != CLI_OK)
    goto done;
  if ((rc = cli_parse_positive(&ctx, "--t-end", tend_arg, &t_end)) != CLI_OK)
    goto done;
  if (dt_arg != NULL &&
      (rc = cli_parse_positive(&ctx, "--dt-out", dt_arg, &dt)) != CLI_OK)
    goto done;
  if (t_end / dt > 1e8) {
    rc = cli_error(&ctx, CLI_USAGE,
                   "--t-end/--dt-out = %.3g rows: too many (at most 1e8)",
                   t_end / dt);
    goto done;
  }
  double y[CYLSTAB_NSTATE];
  if ((rc = cli_parse_y0(&ctx, y0_arg, y)) != CLI_OK)
    goto done;
  if ((rc = cli_require(&ctx, out_path, "--out FILE.csv is required")) !=
      CLI_OK)
    goto done;

  cylstab_model model;
  if ((rc = cli_model_init(&ctx, &model)) != CLI_OK)
    goto done;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  cylstab_ode ode;
  cylstab_model_ode(&model, speed.nu, &ode);
  cylstab_integrate_opts io;
  cylstab_integrate_opts_from_params(&ctx.params, &io);
  int st = cylstab_integrator_create(&ode, &io, 0.0, y, &it, &diag);
  if (st != CYLSTAB_OK) {
    rc = cli_lib_error(&ctx, st, &diag);
    goto done;
  }
  if ((rc = cli_out_open(&ctx, out_path, &out)) != CLI_OK)
    goto done;
  fprintf(out.f, "tau,theta,dtheta,gamma,dgamma,beta,dbeta,t_s,wx,wy,wz\n");
  size_t n_out = (size_t)floor(t_end / dt + 1e-9);
  int progress = cli_stderr_is_tty() && n_out > 10000;
  double w0 = model.derived.w0;
  for (size_t i = 0; i <= n_out + 1; i++) {
    double tau = i <= n_out ? (double)i * dt : t_end;
    if (i == n_out + 1 && !(t_end > (double)n_out * dt * (1.0 + 1e-12)))
      break;
    if (i > 0)
      st = cylstab_integrator_advance(it, tau, y, &diag);
    if (st == CYLSTAB_DIVERGED)
      tau = cylstab_integrator_time(it);
    else if (st != CYLSTAB_OK) {
      cli_out_abort(&out);
      if (progress)
        fputc('\n', stderr);
      rc = cli_error(&ctx, CLI_FAIL,
                     "integration failed at nu = %.10g near tau = %.10g: %s",
                     speed.nu, cylstab_integrator_time(it), diag.message);
      goto done;
    }
    double w[3];
    cylstab_model_body_rates(&model, speed.nu, y, w);
    fprintf(out.f, "%.17g", tau);
    for (int k = 0; k < CYLSTAB_NSTATE; k++)
      fprintf(out.f, ",%.17g", y[k]);
    fprintf(out.f, ",%.17g,%.17g,%.17g,%.17g\n", tau / w0, w[0], w[1], w[2]);
    if (progress && i % 2000 == 0)
      fprintf(stderr, "\rcylstab: simulate: tau %.0f of %.0f", tau, t_end);
    if (st == CYLSTAB_DIVERGED)
      break;
  }
  if (progress)
    fputc('\n', stderr);
  if ((rc = cli_out_commit(&ctx, &out)) != CLI_OK)
    goto done;
  if (st == CYLSTAB_DIVERGED)
    cli_error(&ctx, CLI_OK,
              "note: diverged at tau = %.10g (an angle left the bound %g "
              "rad); the file ends there",
              cylstab_integrator_time(it), io.bound);
done:
  cylstab_integrator_free(it);
  cli_free(&ctx);
  return rc;
}
