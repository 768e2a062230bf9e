/* cylstab map: the regime map over a range of speeds (one call into
 * cylstab_map_run), the CSV, and the band summary on standard error. */
#include "cli.h"
#include "verbs.h"

#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab map --nu A:B:STEP --out FILE.csv [--sweep up|down|both|"
    "cold]\n"
    "                   [--threads N] [--brute-force T] [--floquet] [--quiet]\n"
    "                   [--params FILE] [--set K=V]...\n\n"
    "For each speed nu = A, A+STEP, ... <= B integrate system (10) past its\n"
    "transient and classify the settled motion (rest, yaw-only, "
    "constant-roll,\nbeating, irregular, diverged, or unsettled at "
    "settle_t_max). A warm sweep\nrestarts a speed from the default start "
    "where the previous one ended at rest\nor diverged (note column).\n\n"
    "  --nu A:B:STEP     the speeds (0 < A < B, STEP > 0)\n"
    "  --sweep S         up: each speed starts from the final state of the\n"
    "                    previous one (the first from the default start);\n"
    "                    down: the same from the top; both: the two, side by\n"
    "                    side, and the speeds where they differ (hysteresis);\n"
    "                    cold: every speed from the default start (default "
    "up)\n"
    "  --threads N       OpenMP threads (default 1); the CSV is the same for\n"
    "                    any N\n"
    "  --brute-force T   instead: every speed from the default start over\n"
    "                    tau in [0, T], the whole series classified after\n"
    "  --floquet         cross-check: at each periodic verdict solve the "
    "orbit by\n"
    "                    multiple shooting from the settled state and add "
    "the\n"
    "                    columns orbit_period,mu_max (largest nontrivial\n"
    "                    |multiplier|),n_unstable,floquet_note (stable,\n"
    "                    unstable, no-recurrence, newton-failed, "
    "not-periodic);\n"
    "                    ~0.1-0.2 s per speed; standard error names the "
    "speeds\n"
    "                    where a periodic verdict sits next to an unstable "
    "orbit\n"
    "  --quiet           no progress bar\n"
    "  --out FILE        output CSV ('-' for standard output)\n" CLI_COMMON_HELP
    "\nThe CSV columns: nu,velocity_ms,sweep,regime,roll_amp,yaw_amp,"
    "mod_depth,\nyaw_freq,roll_freq,valid,max_angle,env_max,env_min,"
    "mod_period,settle_tau,\ntau_integrated[,orbit_period,mu_max,n_unstable,"
    "floquet_note],note (amplitudes in rad; frequencies "
    "as omega/w0, the pendulum\nfrequency being 1; valid 0 = all angles "
    "within valid_angle, 1 = past it,\n2 = past valid_angle_max; times in "
    "tau). The band summary and the hysteresis\nspeeds go to standard error; "
    "a progress bar too when it is a terminal.\n";

static void progress(size_t done, size_t total, void *user) {
  (void)user;
  const int width = 40;
  int k = (int)((double)width * (double)done / (double)total);
  fprintf(stderr, "\rcylstab: map: [%.*s%*s] %zu/%zu", k,
          "########################################", width - k, "", done,
          total);
  if (done == total)
    fputc('\n', stderr);
  fflush(stderr);
}

int cli_cmd_map(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "map", argc);
  const char *nu_arg = NULL, *out_path = NULL, *sweep_arg = NULL;
  const char *threads_arg = NULL, *tfixed_arg = NULL;
  int quiet = 0, floquet = 0, rc = CLI_OK;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("out", &out_path),
      CLI_ARG("sweep", &sweep_arg),
      CLI_ARG("threads", &threads_arg),
      CLI_ARG("brute-force", &tfixed_arg),
      CLI_FLAG("quiet", &quiet),
      CLI_FLAG("floquet", &floquet),
      CLI_OPTS_END,
  };
  cylstab_map map = {0};
  cli_out out = {0};
  if (cli_parse(&ctx, argc, argv, opts, help, &rc))
    goto done;
  cylstab_map_opts mo;
  cylstab_map_opts_from_params(&ctx.params, &mo);
  mo.floquet = floquet;
  if ((rc = cli_require(&ctx, nu_arg, "--nu A:B:STEP is required")) != CLI_OK)
    goto done;
  if ((rc = cli_parse_range(&ctx, "--nu", nu_arg, 1, &mo.nu_a, &mo.nu_b,
                            &mo.nu_step)) != CLI_OK)
    goto done;
  if (isnan(mo.nu_step)) {
    rc = cli_error(&ctx, CLI_USAGE, "--nu '%s': STEP is required (A:B:STEP)",
                   nu_arg);
    goto done;
  }
  if (cylstab_map_grid_size(mo.nu_a, mo.nu_b, mo.nu_step) == 0) {
    rc = cli_error(&ctx, CLI_USAGE, "--nu '%s': too many speeds", nu_arg);
    goto done;
  }
  if (sweep_arg != NULL &&
      cylstab_sweep_parse(sweep_arg, &mo.sweep) != CYLSTAB_OK) {
    rc = cli_error(&ctx, CLI_USAGE,
                   "--sweep '%s': unknown sweep (accepted: up, down, both, "
                   "cold)",
                   sweep_arg);
    goto done;
  }
  if (threads_arg != NULL) {
    double v;
    if ((rc = cli_parse_positive(&ctx, "--threads", threads_arg, &v)) != CLI_OK)
      goto done;
    if (v != floor(v) || v > 256) {
      rc = cli_error(&ctx, CLI_USAGE,
                     "--threads %s: expected a whole number 1..256",
                     threads_arg);
      goto done;
    }
    mo.threads = (int)v;
  }
  if (tfixed_arg != NULL &&
      (rc = cli_parse_positive(&ctx, "--brute-force", tfixed_arg,
                               &mo.t_fixed)) != CLI_OK)
    goto done;
  if ((rc = cli_require(&ctx, out_path, "--out FILE.csv is required")) !=
      CLI_OK)
    goto done;
  cylstab_model model;
  if ((rc = cli_model_init(&ctx, &model)) != CLI_OK)
    goto done;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if ((rc = cli_out_open(&ctx, out_path, &out)) != CLI_OK)
    goto done;
  if (!quiet && cli_stderr_is_tty())
    mo.progress = progress;
  int st = cylstab_map_run(&model, &mo, &map, &diag);
  if (st != CYLSTAB_OK) {
    cli_out_abort(&out);
    rc = cli_lib_error(&ctx, st, &diag);
    goto done;
  }
  if (cylstab_map_write_csv(&map, out.f) != CYLSTAB_OK) {
    cli_out_abort(&out);
    rc = cli_error(&ctx, CLI_FAIL, "--out %s: writing failed", out_path);
    goto done;
  }
  if ((rc = cli_out_commit(&ctx, &out)) != CLI_OK)
    goto done;
  char line[4096];
  const cylstab_sweep kinds[3] = {CYLSTAB_SWEEP_UP, CYLSTAB_SWEEP_DOWN,
                                  CYLSTAB_SWEEP_COLD};
  for (int k = 0; k < 3; k++) {
    if (cylstab_map_bands(&map, kinds[k], line, sizeof line) == CYLSTAB_OK)
      fprintf(stderr, "%-5s %s\n",
              k == 0   ? "up:"
              : k == 1 ? "down:"
                       : "cold:",
              line);
  }
  if (map.up != NULL && map.down != NULL &&
      cylstab_map_hysteresis(&map, mo.hyst_tol, line, sizeof line) ==
          CYLSTAB_OK)
    fprintf(stderr, "hysteresis (up and down differ): %s\n", line);
  for (int k = 0; k < 3 && map.floquet; k++) {
    if (cylstab_map_floquet_unstable(&map, kinds[k], line, sizeof line) ==
            CYLSTAB_OK &&
        strcmp(line, "none") != 0)
      fprintf(stderr,
              "%s: periodic verdict next to an unstable orbit (a torus "
              "around it, or a transient too slow to see) at %s\n",
              cylstab_sweep_name(kinds[k]), line);
  }
done:
  cylstab_map_free(&map);
  cli_free(&ctx);
  return rc;
}
