/* cylstab map: the regime map over a range of speeds (one call into
 * cylstab_map_run), or over a grid of one or two parameters besides the
 * speed (--par: rows of such maps, cylstab_mapgrid_run, journaled so that
 * an interrupted run resumes); the CSV, and the band summary on standard
 * error. The grid's rows are computed by an engine (map_driver.h): the
 * threads of this process, or the ranks of an MPI job (bin/cylstab-mpi). */
#include "cli.h"
#include "map_driver.h"
#include "verbs.h"

#include "cylstab/core/journal.h"
#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/mapgrid.h"
#include "cylstab/cylinder/model.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static const char *help_options =
    "usage: cylstab map (--nu A:B:STEP | --velocity A:B:STEP) --out FILE.csv\n"
    "                   [--sweep up|down|both|cold] [--threads N] "
    "[--brute-force T]\n"
    "                   [--par KEY=A:B:STEP [--par KEY2=A:B:STEP]] "
    "[--resume]\n"
    "                   [--floquet] [--depths D1,D2,...] [--quiet] [--json]\n"
    "                   [--params FILE] "
    "[--set K=V]...\n\n"
    "For each speed nu = A, A+STEP, ... <= B integrate the model (system 10,\n"
    "or with --set model=large the large-angle model) past its transient "
    "and\nclassify the settled motion (rest, yaw-only, constant-roll, "
    "beating,\nirregular, diverged, or unsettled at settle_t_max). A warm "
    "sweep restarts a\nspeed from the default start where the previous one "
    "ended at rest or\ndiverged (note column; with the large model also a "
    "motion stopped at the\nsingularity of its coordinates, named "
    "there).\n\n"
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
    "  --par KEY=A:B:STEP  a grid: the map at each KEY = A, A+STEP, ... <= B,\n"
    "                    KEY a real-valued key of `cylstab params` (R, R1,\n"
    "                    L_over_l then given; not nu); twice: every pair of\n"
    "                    values. A row is the map --set KEY=value gives, KEY\n"
    "                    first in the CSV; at most map_max_rows rows\n"
    "  --resume          continue an interrupted grid run (see below)\n"
    "  --threads N       OpenMP threads (default 1): the sweeps of a map, or\n"
    "                    with --par the rows; the CSV is the same for any N\n"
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
    "                    diverged, not-periodic); about 4 ms of CPU per\n"
    "                    periodic speed; standard error names the speeds\n"
    "                    where a periodic verdict sits next to an unstable\n"
    "                    orbit\n";

/* The help's options, continued (one string would pass the 4095
 * characters C compilers must support). */
static const char *help_options2 =
    "  --depths D1,D2,...  the bands each envelope threshold mod_depth_min =\n"
    "                    D (0 < D < 1, increasing) would give, judged again\n"
    "                    from the motions of this run (no second\n"
    "                    integration), after the summary; not with --par\n"
    "  --quiet           no progress bar\n"
    "  --out FILE        output CSV ('-' for standard output; not with "
    "--json)\n"
    "  --json            a summary on stdout: {\"file\", \"rows\", \"nu\": "
    "{from, to,\n"
    "                    step, points}, \"sweeps\": [{\"sweep\", \"bands\": "
    "[{regime,\n"
    "                    nu_from, nu_to, points, depth_min and depth_max\n"
    "                    for beating}], \"floquet_unstable_nu\" (with\n"
    "                    --floquet)}], \"hysteresis_nu\": [...] (both "
    "sweeps),\n"
    "                    \"mod_depth_min\", with --depths \"depths\":\n"
    "                    [{mod_depth_min, sweeps: [{sweep, bands}]}]};\n"
    "                    with --par: file, rows, nu, par [{key, from, to, "
    "step,\n"
    "                    values}], grid_rows, resumed_rows, "
    "computed_rows\n" CLI_COMMON_HELP;

/* The rest of the help (one string would pass the 4095 characters C
 * compilers must support). */
static const char *help_csv =
    "\nThe CSV columns: nu,velocity_ms,sweep,regime,roll_amp,yaw_amp,"
    "mod_depth,\nyaw_freq,roll_freq,valid,max_angle,env_max,env_min,"
    "mod_period,settle_tau,\ntau_integrated[,period,mu_max,n_unstable,"
    "floquet_note],note (amplitudes in rad; frequencies "
    "as omega/w0, the pendulum\nfrequency being 1; valid 0 = all angles "
    "within valid_angle, 1 = past it,\n2 = past valid_angle_max; times in "
    "tau; nan where a number does not apply);\nwith --par the keys' values "
    "first. The band summary and the hysteresis\nspeeds go to standard "
    "error (with --par: per row, or one line per row past 8\nrows); a "
    "progress bar with the time left too when it is a terminal.\n\n"
    "A grid run journals each finished row in FILE.csv.journal (only beside "
    "a\nregular file: not with -, /dev/null, a FIFO).\nInterrupted, the same "
    "command with --resume computes only "
    "the rows missing\nor damaged there and writes the CSV of an "
    "uninterrupted run.\nThe journal is locked while a run has it: a "
    "second run of the same output\nmeanwhile is refused (exit 2), naming "
    "the process that holds it.\n\n"
    "The gnuplot scripts in share/cylstab/plots where cylstab is installed "
    "draw\nthe CSV: mode_map.gp a map, regime_chart.gp a grid (--par); "
    "each says\nhow at its top.\n";

/* ---- progress ---- */

/* Redraws of the bar at most this often, s. */
#define PROGRESS_MIN_INTERVAL 0.25

typedef struct bar {
  double t0, last;
  int drawn;
  size_t rows_total; /* 0: a one-parameter map */
} bar;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void format_left(double s, char *buf, size_t len) {
  if (!isfinite(s) || s < 0.0) {
    snprintf(buf, len, "--:--");
    return;
  }
  long t = (long)(s + 0.5);
  if (t >= 3600)
    snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

/* Draw the bar: done of total speed runs (base of them done before this
 * run, not in the rate), rows when a grid; at most every
 * PROGRESS_MIN_INTERVAL, and the last. */
static void draw(bar *b, size_t done, size_t total, size_t base,
                 size_t rows_done) {
  double t = now_s();
  /* a grid's last speed is counted before its row is: the bar is final
   * (drawn once, with its newline) when both are */
  int final = done >= total && rows_done >= b->rows_total;
  if (!final && b->drawn && t - b->last < PROGRESS_MIN_INTERVAL)
    return;
  b->last = t;
  b->drawn = 1;
  const int width = 30;
  int k = total > 0 ? (int)((double)width * (double)done / (double)total) : 0;
  double rate = done > base ? (double)(done - base) / (t - b->t0) : 0.0;
  char left[32];
  format_left(rate > 0.0 ? (double)(total - done) / rate : NAN, left,
              sizeof left);
  if (b->rows_total > 0)
    fprintf(stderr,
            "\rcylstab: map: [%.*s%*s] rows %zu/%zu, speeds %zu/%zu, %s left ",
            k, "##############################", width - k, "", rows_done,
            b->rows_total, done, total, final ? "0:00" : left);
  else
    fprintf(stderr, "\rcylstab: map: [%.*s%*s] %zu/%zu, %s left ", k,
            "##############################", width - k, "", done, total,
            final ? "0:00" : left);
  if (final)
    fputc('\n', stderr);
  fflush(stderr);
}

static void progress_1d(size_t done, size_t total, void *user) {
  draw(user, done, total, 0, 0);
}

static void progress_grid(const cylstab_mapgrid_progress *pr, void *user) {
  draw(user, pr->points_done, pr->points_total, pr->points_resumed,
       pr->rows_done);
}

/* ---- signals ---- */

/* Set by the handler of SIGINT, SIGTERM and SIGHUP during a grid run: the
 * signal's number. A handler can reach nothing else, hence the one piece
 * of static state of the verb. */
static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig) { stop_signal = sig; }

static const int stop_signals[] = {SIGINT, SIGTERM, SIGHUP};
#define N_STOP_SIGNALS (sizeof stop_signals / sizeof stop_signals[0])

static void catch_signals(struct sigaction old[N_STOP_SIGNALS]) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (size_t i = 0; i < N_STOP_SIGNALS; i++) {
    /* a signal the caller ignores (nohup) stays ignored */
    if (sigaction(stop_signals[i], NULL, &old[i]) == 0 &&
        old[i].sa_handler != SIG_IGN)
      sigaction(stop_signals[i], &sa, NULL);
  }
}

static void restore_signals(const struct sigaction old[N_STOP_SIGNALS]) {
  for (size_t i = 0; i < N_STOP_SIGNALS; i++)
    sigaction(stop_signals[i], &old[i], NULL);
}

/* ---- arguments ---- */

#define MAX_PARS CYLSTAB_MAPGRID_MAX_AXES
/* --depths: at most this many thresholds */
#define MAX_DEPTHS 16
/* Rows up to which the summary gives each row's bands in full. */
#define FULL_SUMMARY_ROWS 8

typedef struct map_args {
  cylstab_map_opts mo;
  const char *out_path;
  int quiet, resume;
  int journaled; /* --out is a regular file: a grid run's journal beside it */
  int threads;   /* with --par: rows in parallel (mo.threads is then 1) */
  cylstab_mapgrid grid;
  size_t resumed, computed;  /* grid rows, for the JSON summary */
  int signal;                /* the run was stopped by this signal */
  double depths[MAX_DEPTHS]; /* --depths: thresholds to judge again at */
  size_t n_depths;
} map_args;

/* --par KEY=A:B:STEP into g. */
static int parse_par(const cli_ctx *ctx, const char *arg, cylstab_mapgrid *g) {
  const char *eq = strchr(arg, '=');
  char key[CYLSTAB_MAPGRID_KEY_MAX];
  if (eq == NULL || eq == arg || (size_t)(eq - arg) >= sizeof key)
    return cli_error(ctx, CLI_USAGE,
                     "--par '%s': expected KEY=A:B:STEP (e.g. Jy=0.03:0.1:"
                     "0.001)",
                     arg);
  memcpy(key, arg, (size_t)(eq - arg));
  key[eq - arg] = '\0';
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (cylstab_params_check_numeric(key, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", arg, diag.message);
  char name[64];
  snprintf(name, sizeof name, "--par %s", key);
  double a, b, step;
  int rc = cli_parse_range(ctx, name, eq + 1, 0, &a, &b, &step);
  if (rc != CLI_OK)
    return rc;
  if (isnan(step))
    return cli_error(ctx, CLI_USAGE, "--par %s: STEP is required (A:B:STEP)",
                     arg);
  if (cylstab_mapgrid_add_axis(g, key, a, b, step,
                               (size_t)ctx->params.map_max_rows,
                               &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", arg, diag.message);
  return CLI_OK;
}

static int map_parse(cli_ctx *ctx, int argc, char **argv, map_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *sweep_arg = NULL;
  const char *threads_arg = NULL, *tfixed_arg = NULL, *depths_arg = NULL;
  const char *pars[MAX_PARS];
  size_t n_pars = 0;
  int floquet = 0;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("out", &a->out_path),
      CLI_ARG("sweep", &sweep_arg),
      CLI_ARG("threads", &threads_arg),
      CLI_ARG("brute-force", &tfixed_arg),
      CLI_ARG("depths", &depths_arg),
      CLI_LIST("par", pars, &n_pars, MAX_PARS),
      CLI_FLAG("resume", &a->resume),
      CLI_FLAG("quiet", &a->quiet),
      CLI_FLAG("floquet", &floquet),
      CLI_OPTS_END,
  };
  cylstab_mapgrid_init(&a->grid);
  char help[8192];
  snprintf(help, sizeof help, "%s%s%s", help_options, help_options2, help_csv);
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
  size_t n_speeds = cylstab_map_grid_size(mo->nu_a, mo->nu_b, mo->nu_step);
  if (n_speeds == 0)
    return cli_error(ctx, CLI_USAGE, "%s '%s': too many speeds", r.option,
                     r.text);
  /* a speed is a map run of its own: a mistyped step is bounded as the
   * rows of a grid are */
  if (n_speeds > (size_t)ctx->params.map_max_rows)
    return cli_error(ctx, CLI_USAGE,
                     "%s '%s': %zu speeds, more than map_max_rows = %ld "
                     "(raise STEP or map_max_rows)",
                     r.option, r.text, n_speeds, ctx->params.map_max_rows);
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
  /* the brute force keeps the whole series of each speed in memory */
  if (tfixed_arg != NULL &&
      mo->t_fixed / mo->h + 1.0 > (double)ctx->params.series_max_rows)
    return cli_error(ctx, CLI_USAGE,
                     "--brute-force %s: %.3g samples of step map_step = %s "
                     "per speed, more than series_max_rows = %ld (48 bytes "
                     "each, per thread)",
                     tfixed_arg, mo->t_fixed / mo->h + 1.0, cli_n(mo->h).s,
                     ctx->params.series_max_rows);
  for (size_t i = 0; i < n_pars; i++)
    if ((rc = parse_par(ctx, pars[i], &a->grid)) != CLI_OK)
      return rc;
  if (depths_arg != NULL) {
    if (n_pars > 0)
      return cli_error(ctx, CLI_USAGE,
                       "--depths applies to a map over the speeds alone, "
                       "not with --par");
    if ((rc = cli_parse_increasing(ctx, "--depths", depths_arg, 0.0, 1.0,
                                   MAX_DEPTHS, a->depths, &a->n_depths)) !=
        CLI_OK)
      return rc;
  }
  if (n_pars == 0) { /* a grid checks every row below */
    cylstab_diag diag;
    cylstab_diag_clear(&diag);
    int st = cylstab_map_opts_check(mo, &diag);
    if (st != CYLSTAB_OK)
      return cli_lib_error(ctx, st, &diag);
  }
  if (a->resume && n_pars == 0)
    return cli_error(ctx, CLI_USAGE,
                     "--resume continues a grid run (--par); a map over the "
                     "speeds alone is not journaled");
  if (a->resume && a->out_path != NULL && strcmp(a->out_path, "-") == 0)
    return cli_error(ctx, CLI_USAGE,
                     "--resume with --out -: standard output keeps no "
                     "journal to continue from (give --out a file)");
  if ((rc = cli_check_out(ctx, a->out_path)) != CLI_OK)
    return rc;
  a->journaled = cli_out_is_file(ctx, a->out_path);
  if (a->resume && !a->journaled)
    return cli_error(ctx, CLI_USAGE,
                     "--resume: --out %s is not a regular file, so a grid "
                     "run keeps no journal beside it to resume from",
                     a->out_path);
  a->threads = mo->threads;
  if (a->grid.n_axes > 0) {
    mo->threads = 1; /* a row's sweeps; the rows go on the threads */
    cylstab_diag diag;
    cylstab_diag_clear(&diag);
    if (cylstab_mapgrid_check(&a->grid, &ctx->params, mo, &diag) != CYLSTAB_OK)
      return cli_error(ctx, CLI_USAGE, "%s", diag.message);
  }
  return CLI_OK;
}

/* ---- one-parameter map ---- */

/* The output file is opened before the run (a path that cannot be written
 * is found before the work, not after); the map itself is one call. */
static int map_run(const cli_ctx *ctx, map_args *a, cli_out *out,
                   cylstab_map *map, bar *b) {
  cylstab_model model;
  int rc = cli_model_init(ctx, &model);
  if (rc != CLI_OK)
    return rc;
  if ((rc = cli_out_open(ctx, a->out_path, out)) != CLI_OK)
    return rc;
  if (!a->quiet && cli_stderr_is_tty()) {
    a->mo.progress = progress_1d;
    a->mo.progress_user = b;
  }
  a->mo.cancel = cli_embed_cancel(); /* NULL in the tool: a signal kills */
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

/* The verdict of p, or judged again at depth_min (NaN: as computed). */
static cylstab_regime verdict(const map_args *a, const cylstab_map_point *p,
                              double depth_min) {
  return isnan(depth_min)
             ? p->c.regime
             : cylstab_classify_rejudge(&p->c, &a->mo.classify, depth_min);
}

/* [{regime, nu_from, nu_to, points[, depth_min, depth_max]}] of a sweep:
 * runs of equal verdict; a beating run with the smallest and largest
 * envelope modulation depth of its speeds. */
static cJSON *bands_json(const map_args *a, const cylstab_map *map,
                         const cylstab_map_point *p, double depth_min) {
  cJSON *bands = cJSON_CreateArray();
  for (size_t i = 0; i < map->n_nu;) {
    cylstab_regime r = verdict(a, &p[i], depth_min);
    size_t e = i;
    double dlo = p[i].c.stats.mod_depth, dhi = dlo;
    while (e + 1 < map->n_nu && verdict(a, &p[e + 1], depth_min) == r) {
      e++;
      dlo = fmin(dlo, p[e].c.stats.mod_depth);
      dhi = fmax(dhi, p[e].c.stats.mod_depth);
    }
    cJSON *b = cJSON_CreateObject();
    cJSON_AddStringToObject(b, "regime", cylstab_regime_name(r));
    cJSON_AddNumberToObject(b, "nu_from", p[i].nu);
    cJSON_AddNumberToObject(b, "nu_to", p[e].nu);
    cJSON_AddNumberToObject(b, "points", (double)(e - i + 1));
    if (r == CYLSTAB_REGIME_BEATING) {
      cJSON_AddNumberToObject(b, "depth_min", dlo);
      cJSON_AddNumberToObject(b, "depth_max", dhi);
    }
    cJSON_AddItemToArray(bands, b);
    i = e + 1;
  }
  return bands;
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
    cJSON_AddItemToObject(o, "bands", bands_json(a, map, p, NAN));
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
  cJSON_AddNumberToObject(j, "mod_depth_min", a->mo.classify.mod_depth_min);
  if (a->n_depths > 0) {
    cJSON *ds = cJSON_AddArrayToObject(j, "depths");
    for (size_t d = 0; d < a->n_depths; d++) {
      cJSON *o = cJSON_CreateObject();
      cJSON_AddItemToArray(ds, o);
      cJSON_AddNumberToObject(o, "mod_depth_min", a->depths[d]);
      cJSON *sws = cJSON_AddArrayToObject(o, "sweeps");
      for (int k = 0; k < 3; k++) {
        const cylstab_map_point *p = sweep_points(map, k);
        if (p == NULL)
          continue;
        cJSON *s = cJSON_CreateObject();
        cJSON_AddItemToArray(sws, s);
        cJSON_AddStringToObject(s, "sweep", cylstab_sweep_name(kinds[k]));
        cJSON_AddItemToObject(s, "bands", bands_json(a, map, p, a->depths[d]));
      }
    }
  }
  return j;
}

/* --depths: the bands each threshold gives from the same run, on standard
 * error after the summary. */
static void print_depths(const map_args *a, const cylstab_map *map) {
  char *line = malloc(16384);
  if (line == NULL)
    return;
  for (size_t d = 0; d < a->n_depths; d++) {
    fprintf(stderr, "at mod_depth_min = %g:\n", a->depths[d]);
    for (int k = 0; k < 3; k++)
      if (cylstab_map_bands_at_depth(map, kinds[k], &a->mo.classify,
                                     a->depths[d], line, 16384) == CYLSTAB_OK)
        fprintf(stderr, "  %-5s %s\n",
                k == 0   ? "up:"
                : k == 1 ? "down:"
                         : "cold:",
                line);
  }
  free(line);
}

static cJSON *grid_summary_json(const map_args *a) {
  const cylstab_mapgrid *g = &a->grid;
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "file", a->out_path);
  size_t n_nu = cylstab_map_grid_size(a->mo.nu_a, a->mo.nu_b, a->mo.nu_step);
  cJSON_AddNumberToObject(j, "rows",
                          (double)(g->n_rows * cylstab_map_points(&a->mo)));
  cJSON *nu = cJSON_AddObjectToObject(j, "nu");
  cJSON_AddNumberToObject(nu, "from", a->mo.nu_a);
  cJSON_AddNumberToObject(nu, "to", a->mo.nu_b);
  cJSON_AddNumberToObject(nu, "step", a->mo.nu_step);
  cJSON_AddNumberToObject(nu, "points", (double)n_nu);
  cJSON *par = cJSON_AddArrayToObject(j, "par");
  for (size_t k = 0; k < g->n_axes; k++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToArray(par, o);
    cJSON_AddStringToObject(o, "key", g->axis[k].key);
    cJSON_AddNumberToObject(o, "from", g->axis[k].a);
    cJSON_AddNumberToObject(o, "to", g->axis[k].b);
    cJSON_AddNumberToObject(o, "step", g->axis[k].step);
    cJSON_AddNumberToObject(o, "values", (double)g->axis[k].n);
  }
  cJSON_AddNumberToObject(j, "grid_rows", (double)g->n_rows);
  cJSON_AddNumberToObject(j, "resumed_rows", (double)a->resumed);
  cJSON_AddNumberToObject(j, "computed_rows", (double)a->computed);
  return j;
}

static int map_print(const cli_ctx *ctx, const map_args *a, cli_out *out,
                     const cylstab_map *map) {
  if (cylstab_map_write_csv(map, out->f) != CYLSTAB_OK)
    return cli_out_fail(ctx, out);
  int rc = cli_out_commit(ctx, out);
  if (rc != CLI_OK)
    return rc;
  if (!cli_embedded()) {
    cylstab_map_write_summary(map, a->mo.hyst_tol, stderr);
    print_depths(a, map);
  }
  if (ctx->json)
    rc = cli_print_json(ctx, map_summary_json(a, map));
  return rc;
}

/* ---- the grid ---- */

/* The rows' summaries in row order from the journal. */
static void print_summaries(const cylstab_mapgrid *g,
                            const cylstab_journal *j) {
  int full = g->n_rows <= FULL_SUMMARY_ROWS;
  for (size_t r = 0; r < g->n_rows; r++) {
    char *block = NULL, label[128];
    const char *f[CYLSTAB_MAPGRID_FIELDS];
    if (cylstab_journal_get(j, r, &block, f, NULL) != CYLSTAB_OK)
      continue;
    cylstab_mapgrid_row_label(g, r, label, sizeof label);
    if (full) {
      fprintf(stderr, "%s:\n", label);
      for (const char *s = f[CYLSTAB_MAPGRID_FIELD_BANDS]; *s != '\0';) {
        size_t n = strcspn(s, "\n");
        fprintf(stderr, "  %.*s\n", (int)n, s);
        s += n + (s[n] == '\n');
      }
    } else
      fprintf(stderr, "%s: %s", label, f[CYLSTAB_MAPGRID_FIELD_COMPACT]);
    free(block);
  }
}

/* What the journal held on resume. */
static void print_scan(const cli_ctx *ctx, const char *path,
                       const cylstab_mapgrid *g,
                       const cylstab_journal_scan *scan) {
  size_t n_rows = g->n_rows;
  if (!scan->existed)
    return;
  cli_error(ctx, CLI_OK, "resuming %s: %zu of %zu rows done", path,
            scan->n_records, n_rows);
  for (size_t i = 0; i < scan->n_listed; i++)
    cli_error(ctx, CLI_OK,
              "%s:%zu: %s: its row, unless found intact elsewhere in the "
              "journal, is computed again",
              path, scan->bad[i].line, scan->bad[i].why);
  if (scan->n_corrupt > scan->n_listed)
    cli_error(ctx, CLI_OK, "%s: %zu more damaged lines", path,
              scan->n_corrupt - scan->n_listed);
  for (size_t i = 0; i < scan->n_dup_listed; i++) {
    char label[128];
    cylstab_mapgrid_row_label(g, scan->dup[i].item, label, sizeof label);
    cli_error(ctx, CLI_OK,
              "%s:%zu: a duplicate record of row %s (line %zu is the one "
              "used)",
              path, scan->dup[i].line, label, scan->dup[i].first);
  }
  if (scan->n_duplicate > scan->n_dup_listed)
    cli_error(ctx, CLI_OK, "%s: %zu more duplicate records", path,
              scan->n_duplicate - scan->n_dup_listed);
}

static void print_running(const cli_ctx *ctx, const cylstab_mapgrid *g,
                          const cylstab_mapgrid_report *rep) {
  if (rep->n_running == 0)
    return;
  char list[1024];
  size_t pos = 0;
  list[0] = '\0';
  for (size_t i = 0; i < rep->n_running && pos < sizeof list; i++) {
    char label[128], rank[32] = "";
    cylstab_mapgrid_row_label(g, rep->running[i], label, sizeof label);
    if (rep->running_rank != NULL)
      snprintf(rank, sizeof rank, " (rank %d)", rep->running_rank[i]);
    int w = snprintf(list + pos, sizeof list - pos, "%s%s%s", i ? "; " : "",
                     label, rank);
    if (w < 0)
      break;
    pos += (size_t)w;
  }
  cli_error(ctx, CLI_OK, "rows in progress, not kept: %s", list);
}

static void release(const cli_map_driver *drv) {
  if (drv->release != NULL)
    drv->release(drv->user);
}

/* The journal beside the output ("FILE.journal") when it is a regular
 * file, or NULL (an anonymous one) for standard output, a device or a
 * FIFO (/dev/null.journal is no place for it): *path malloc'd. */
static int journal_path(const char *out_path, int journaled, char **path) {
  *path = NULL;
  if (!journaled)
    return 0;
  size_t n = strlen(out_path) + 16;
  *path = malloc(n);
  if (*path == NULL)
    return -1;
  snprintf(*path, n, "%s.journal", out_path);
  return 0;
}

static int grid_run(cli_ctx *ctx, map_args *a, const cli_map_driver *drv) {
  const cylstab_mapgrid *g = &a->grid;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  char *jpath = NULL, *run = NULL;
  if (journal_path(a->out_path, a->journaled, &jpath) != 0 ||
      cylstab_mapgrid_describe(g, &ctx->params, &a->mo, &run) != CYLSTAB_OK) {
    free(jpath);
    release(drv);
    return cli_error(ctx, CLI_FAIL, "out of memory");
  }
  struct stat sb;
  if (jpath != NULL && !a->resume && stat(jpath, &sb) == 0) {
    int rc = cli_error(ctx, CLI_USAGE,
                       "%s holds an interrupted run of this output: add "
                       "--resume to continue it, or remove it to start again",
                       jpath);
    free(jpath);
    free(run);
    release(drv);
    return rc;
  }
  cylstab_journal *j = NULL;
  cylstab_journal_scan scan;
  cylstab_mapgrid_checker chk;
  cylstab_mapgrid_checker_init(&chk, g, &a->mo);
  int st = cylstab_journal_open_checked(
      jpath, run, g->n_rows, CYLSTAB_MAPGRID_FIELDS, a->resume,
      cylstab_mapgrid_check_record, &chk, &j, &scan, &diag);
  free(run);
  if (st != CYLSTAB_OK) {
    free(jpath);
    release(drv);
    return cli_lib_error(ctx, st == CYLSTAB_ERR_IO ? CYLSTAB_ERR_INPUT : st,
                         &diag);
  }
  print_scan(ctx, jpath, g, &scan);
  bar b = {now_s(), 0.0, 0, g->n_rows};
  /* embedded, the caller's flag stops the run and the signals are its own */
  int embedded = cli_embedded();
  cylstab_mapgrid_run_opts ro = {a->threads, NULL, NULL,
                                 embedded ? cli_embed_cancel() : &stop_signal};
  if (!a->quiet && cli_stderr_is_tty()) {
    ro.progress = progress_grid;
    ro.progress_user = &b;
  }
  struct sigaction old[N_STOP_SIGNALS];
  stop_signal = 0;
  if (!embedded)
    catch_signals(old);
  cylstab_mapgrid_report rep;
  st = drv->run(g, &ctx->params, &a->mo, &ro, j, &rep, &diag, drv->user);
  if (!embedded)
    restore_signals(old);
  if (b.drawn && st != CYLSTAB_OK)
    fputc('\n', stderr);
  a->resumed = rep.n_resumed;
  a->computed = rep.n_computed;
  int rc = CLI_OK;
  char kept[4200];
  snprintf(kept, sizeof kept, "%s%s", jpath != NULL ? "in " : "",
           jpath != NULL ? jpath
                         : "nowhere (no journal beside an --out that is not "
                           "a regular file)");
  if (st == CYLSTAB_INTERRUPTED) {
    int sig = stop_signal;
    print_running(ctx, g, &rep);
    rc = cli_error(
        ctx, CLI_FAIL, "interrupted%s: %zu of %zu rows done, kept %s%s",
        sig == SIGINT    ? " (SIGINT)"
        : sig == SIGTERM ? " (SIGTERM)"
        : sig == SIGHUP  ? " (SIGHUP)"
                         : "",
        cylstab_journal_count(j), g->n_rows, kept,
        jpath != NULL ? "; the same command with --resume continues" : "");
    a->signal = sig;
  } else {
    for (size_t i = 0; i < rep.n_failed; i++) {
      char where[32] = "";
      if (rep.failed[i].rank >= 0)
        snprintf(where, sizeof where, " on rank %d", rep.failed[i].rank);
      cli_error(ctx, CLI_OK, "a row failed%s: %s", where,
                rep.failed[i].message);
    }
    if (st == CYLSTAB_ERR_SOLVER && jpath != NULL)
      rc = cli_error(ctx, CLI_FAIL,
                     "%zu of %zu rows failed (above); the rows done (%zu) "
                     "are kept %s, and --resume computes only the "
                     "missing rows",
                     rep.n_failed, g->n_rows, cylstab_journal_count(j), kept);
    else if (st == CYLSTAB_ERR_SOLVER)
      rc = cli_error(ctx, CLI_FAIL,
                     "%zu of %zu rows failed (above); the rows done (%zu) "
                     "are kept %s",
                     rep.n_failed, g->n_rows, cylstab_journal_count(j), kept);
    else if (st != CYLSTAB_OK) {
      print_running(ctx, g, &rep);
      rc = cli_lib_error(ctx, st, &diag);
    }
  }
  cylstab_mapgrid_report_free(&rep);
  cli_out out = {0};
  if (rc == CLI_OK && (rc = cli_out_open(ctx, a->out_path, &out)) == CLI_OK) {
    if (cylstab_mapgrid_write_csv(g, a->mo.floquet, j, out.f, &diag) !=
        CYLSTAB_OK) {
      cli_out_abort(&out);
      rc = cli_error(ctx, CLI_FAIL, "--out %s: %s", a->out_path, diag.message);
    } else
      rc = cli_out_commit(ctx, &out);
  }
  if (rc == CLI_OK && !embedded)
    print_summaries(g, j);
  /* kept for --resume, unless complete or holding nothing this run did not
   * create (an interruption before the first row) */
  cylstab_journal_free(j, rc == CLI_OK || (cylstab_journal_count(j) == 0 &&
                                           !scan.existed && a->signal == 0));
  free(jpath);
  if (rc == CLI_OK && ctx->json)
    rc = cli_print_json(ctx, grid_summary_json(a));
  return rc;
}

/* The threaded engine of bin/cylstab. */
static int run_threads(const cylstab_mapgrid *g, const cylstab_params *base,
                       const cylstab_map_opts *tmpl,
                       const cylstab_mapgrid_run_opts *ro, cylstab_journal *j,
                       cylstab_mapgrid_report *rep, cylstab_diag *diag,
                       void *user) {
  (void)user;
  return cylstab_mapgrid_run(g, base, tmpl, ro, j, rep, diag);
}

int cli_cmd_map(int argc, char **argv) {
  const cli_map_driver drv = {1, run_threads, NULL, NULL, NULL, NULL};
  return cli_map_main(argc, argv, &drv);
}

int cli_map_main(int argc, char **argv, const cli_map_driver *drv) {
  cli_ctx ctx;
  cli_init(&ctx, "map", argc);
  map_args a;
  memset(&a, 0, sizeof a);
  cylstab_map map;
  memset(&map, 0, sizeof map);
  cli_out out;
  memset(&out, 0, sizeof out);
  int rc = map_parse(&ctx, argc, argv, &a);
  /* every process of the job has read the arguments: go on only if all
   * took them (a file one of them cannot read) */
  if (drv->agree != NULL && !drv->agree(rc == CLI_OK, drv->user) &&
      rc == CLI_OK)
    rc = cli_error(&ctx, CLI_USAGE,
                   "another process of the job refused these arguments (a "
                   "file it cannot read?)");
  if (rc == CLI_OK && a.grid.n_axes > 0)
    rc = drv->root
             ? grid_run(&ctx, &a, drv)
             : drv->serve(&a.grid, &ctx.params, &a.mo, a.threads, drv->user);
  else if (rc == CLI_OK && drv->root) {
    bar b = {now_s(), 0.0, 0, 0};
    rc = map_run(&ctx, &a, &out, &map, &b);
    if (rc == CLI_OK)
      rc = map_print(&ctx, &a, &out, &map);
  }
  cylstab_map_free(&map);
  rc = cli_finish(&ctx, rc);
  if (a.signal != 0) /* die of it, as the caller expects */
    raise(a.signal);
  return rc;
}
