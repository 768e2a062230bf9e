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
    "usage: cylstab map (--nu A:B:STEP | --velocity A:B:STEP) --out FILE.csv\n"
    "                   [--sweep up|down|both|cold] [--threads N] "
    "[--brute-force T]\n"
    "                   [--floquet] [--quiet] [--json] [--params FILE] "
    "[--set K=V]...\n\n"
    "For each speed nu = A, A+STEP, ... <= B integrate system (10) past its\n"
    "transient and classify the settled motion (rest, yaw-only, "
    "constant-roll,\nbeating, irregular, diverged, or unsettled at "
    "settle_t_max). A warm sweep\nrestarts a speed from the default start "
    "where the previous one ended at rest\nor diverged (note column).\n\n"
    "  --nu A:B:STEP     the speeds (0 < A < B, STEP > 0)\n"
    "  --velocity A:B:STEP  the same in m/s: A, B and STEP divided by "
    "sqrt(g l)\n"
    "                    (the grid is that of the --nu range they become; "
    "the CSV\n"
    "                    is still in nu and velocity_ms)\n"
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
    "                    columns period (of that orbit, tau), mu_max "
    "(largest\n"
    "                    nontrivial |multiplier|), n_unstable, floquet_note\n"
    "                    (stable, unstable, no-recurrence, newton-failed,\n"
    "                    diverged, not-periodic); ~0.1-0.2 s per speed; "
    "standard\n"
    "                    error names the speeds where a periodic verdict "
    "sits\n"
    "                    next to an unstable orbit\n"
    "  --quiet           no progress bar\n"
    "  --out FILE        output CSV ('-' for standard output; not with "
    "--json)\n"
    "  --json            a summary on stdout: {\"file\", \"rows\", \"nu\": "
    "{from, to,\n"
    "                    step, points}, \"sweeps\": [{\"sweep\", \"bands\": "
    "[{regime,\n"
    "                    nu_from, nu_to, points}], \"floquet_unstable_nu\" "
    "(with\n"
    "                    --floquet)}], \"hysteresis_nu\": [...] (both "
    "sweeps)}\n" CLI_COMMON_HELP
    "\nThe CSV columns: nu,velocity_ms,sweep,regime,roll_amp,yaw_amp,"
    "mod_depth,\nyaw_freq,roll_freq,valid,max_angle,env_max,env_min,"
    "mod_period,settle_tau,\ntau_integrated[,period,mu_max,n_unstable,"
    "floquet_note],note (amplitudes in rad; frequencies "
    "as omega/w0, the pendulum\nfrequency being 1; valid 0 = all angles "
    "within valid_angle, 1 = past it,\n2 = past valid_angle_max; times in "
    "tau; nan where a number does not apply).\nThe band summary and the "
    "hysteresis speeds go to standard error; a progress\nbar too when it is "
    "a terminal.\n";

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

typedef struct map_args {
  cylstab_map_opts mo;
  const char *out_path;
  int quiet;
} map_args;

static int map_parse(cli_ctx *ctx, int argc, char **argv, map_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *sweep_arg = NULL;
  const char *threads_arg = NULL, *tfixed_arg = NULL;
  int floquet = 0;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("out", &a->out_path),
      CLI_ARG("sweep", &sweep_arg),
      CLI_ARG("threads", &threads_arg),
      CLI_ARG("brute-force", &tfixed_arg),
      CLI_FLAG("quiet", &a->quiet),
      CLI_FLAG("floquet", &floquet),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  cylstab_map_opts *mo = &a->mo;
  cylstab_map_opts_from_params(&ctx->params, mo);
  mo->floquet = floquet;
  cli_speed_range r;
  if ((rc = cli_resolve_speed_range(ctx, "--nu", nu_arg, "--velocity", vel_arg,
                                    CLI_STEP_REQUIRED, NULL, &r)) != CLI_OK)
    return rc;
  mo->nu_a = r.a;
  mo->nu_b = r.b;
  mo->nu_step = r.step;
  if (cylstab_map_grid_size(mo->nu_a, mo->nu_b, mo->nu_step) == 0)
    return cli_error(ctx, CLI_USAGE, "%s '%s': too many speeds", r.option,
                     r.text);
  if (sweep_arg != NULL &&
      cylstab_sweep_parse(sweep_arg, &mo->sweep) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE,
                     "--sweep '%s': unknown sweep (accepted: up, down, both, "
                     "cold)",
                     sweep_arg);
  if (threads_arg != NULL) {
    double v;
    if ((rc = cli_parse_positive(ctx, "--threads", threads_arg, &v)) != CLI_OK)
      return rc;
    if (v != floor(v) || v > 256)
      return cli_error(ctx, CLI_USAGE,
                       "--threads %s: expected a whole number 1..256",
                       threads_arg);
    mo->threads = (int)v;
  }
  if (tfixed_arg != NULL &&
      (rc = cli_parse_positive(ctx, "--brute-force", tfixed_arg,
                               &mo->t_fixed)) != CLI_OK)
    return rc;
  return cli_check_out(ctx, a->out_path);
}

/* The output file is opened before the run (a path that cannot be written
 * is found before the work, not after); the map itself is one call. */
static int map_run(const cli_ctx *ctx, map_args *a, cli_out *out,
                   cylstab_map *map) {
  cylstab_model model;
  int rc = cli_model_init(ctx, &model);
  if (rc != CLI_OK)
    return rc;
  if ((rc = cli_out_open(ctx, a->out_path, out)) != CLI_OK)
    return rc;
  if (!a->quiet && cli_stderr_is_tty())
    a->mo.progress = progress;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_map_run(&model, &a->mo, map, &diag);
  if (st != CYLSTAB_OK) {
    cli_out_abort(out);
    return cli_lib_error(ctx, st, &diag);
  }
  return CLI_OK;
}

static const cylstab_map_point *sweep_points(const cylstab_map *map, int k) {
  return k == 0 ? map->up : k == 1 ? map->down : map->cold;
}

static const cylstab_sweep kinds[3] = {CYLSTAB_SWEEP_UP, CYLSTAB_SWEEP_DOWN,
                                       CYLSTAB_SWEEP_COLD};

/* A periodic verdict next to an orbit the cross-check found unstable. */
static int floquet_unstable(const cylstab_map_point *p) {
  return p->floquet == 1 && p->n_unstable > 0 &&
         cylstab_regime_is_periodic(p->c.regime);
}

static void map_summary_text(const cylstab_map *map, double hyst_tol) {
  char line[4096];
  for (int k = 0; k < 3; k++) {
    if (cylstab_map_bands(map, kinds[k], line, sizeof line) == CYLSTAB_OK)
      fprintf(stderr, "%-5s %s\n",
              k == 0   ? "up:"
              : k == 1 ? "down:"
                       : "cold:",
              line);
  }
  if (map->up != NULL && map->down != NULL &&
      cylstab_map_hysteresis(map, hyst_tol, line, sizeof line) == CYLSTAB_OK)
    fprintf(stderr, "hysteresis (up and down differ): %s\n", line);
  for (int k = 0; k < 3 && map->floquet; k++) {
    if (cylstab_map_floquet_unstable(map, kinds[k], line, sizeof line) ==
            CYLSTAB_OK &&
        strcmp(line, "none") != 0)
      fprintf(stderr,
              "%s: periodic verdict next to an unstable orbit (a torus "
              "around it, or a transient too slow to see) at %s\n",
              cylstab_sweep_name(kinds[k]), line);
  }
}

static cJSON *map_summary_json(const map_args *a, const cylstab_map *map) {
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "file", a->out_path);
  size_t rows = 0;
  for (int k = 0; k < 3; k++)
    rows += sweep_points(map, k) != NULL ? map->n_nu : 0;
  cJSON_AddNumberToObject(j, "rows", (double)rows);
  cJSON *g = cJSON_AddObjectToObject(j, "nu");
  cJSON_AddNumberToObject(g, "from", a->mo.nu_a);
  cJSON_AddNumberToObject(g, "to", a->mo.nu_b);
  cJSON_AddNumberToObject(g, "step", a->mo.nu_step);
  cJSON_AddNumberToObject(g, "points", (double)map->n_nu);
  cJSON *sw = cJSON_AddArrayToObject(j, "sweeps");
  for (int k = 0; k < 3; k++) {
    const cylstab_map_point *p = sweep_points(map, k);
    if (p == NULL)
      continue;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToArray(sw, o);
    cJSON_AddStringToObject(o, "sweep", cylstab_sweep_name(kinds[k]));
    cJSON *bands = cJSON_AddArrayToObject(o, "bands");
    for (size_t i = 0; i < map->n_nu;) {
      size_t e = i;
      while (e + 1 < map->n_nu && p[e + 1].c.regime == p[i].c.regime)
        e++;
      cJSON *b = cJSON_CreateObject();
      cJSON_AddStringToObject(b, "regime", cylstab_regime_name(p[i].c.regime));
      cJSON_AddNumberToObject(b, "nu_from", p[i].nu);
      cJSON_AddNumberToObject(b, "nu_to", p[e].nu);
      cJSON_AddNumberToObject(b, "points", (double)(e - i + 1));
      cJSON_AddItemToArray(bands, b);
      i = e + 1;
    }
    if (map->floquet) {
      cJSON *fu = cJSON_AddArrayToObject(o, "floquet_unstable_nu");
      for (size_t i = 0; i < map->n_nu; i++)
        if (floquet_unstable(&p[i]))
          cJSON_AddItemToArray(fu, cJSON_CreateNumber(p[i].nu));
    }
  }
  if (map->up != NULL && map->down != NULL) {
    cJSON *h = cJSON_AddArrayToObject(j, "hysteresis_nu");
    for (size_t i = 0; i < map->n_nu; i++)
      if (cylstab_map_differs(map, i, a->mo.hyst_tol))
        cJSON_AddItemToArray(h, cJSON_CreateNumber(map->up[i].nu));
  }
  return j;
}

static int map_print(const cli_ctx *ctx, const map_args *a, cli_out *out,
                     const cylstab_map *map) {
  if (cylstab_map_write_csv(map, out->f) != CYLSTAB_OK)
    return cli_out_fail(ctx, out);
  int rc = cli_out_commit(ctx, out);
  if (rc != CLI_OK)
    return rc;
  map_summary_text(map, a->mo.hyst_tol);
  if (ctx->json)
    rc = cli_print_json(ctx, map_summary_json(a, map));
  return rc;
}

int cli_cmd_map(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "map", argc);
  map_args a;
  memset(&a, 0, sizeof a);
  cylstab_map map;
  memset(&map, 0, sizeof map);
  cli_out out;
  memset(&out, 0, sizeof out);
  int rc = map_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = map_run(&ctx, &a, &out, &map);
  if (rc == CLI_OK)
    rc = map_print(&ctx, &a, &out, &map);
  cylstab_map_free(&map);
  return cli_finish(&ctx, rc);
}
