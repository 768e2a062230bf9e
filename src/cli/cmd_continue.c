/* cylstab continue: a branch of periodic orbits continued in nu by
 * pseudo-arclength, with its cycle bifurcations (LPC, PD, NS). */
#include "cli.h"
#include "continue_impl.h"
#include "orbit_common.h"
#include "restart_impl.h"
#include "verbs.h"

#include "cylstab/core/continuation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help_cycle =
    "usage: cylstab continue --from sim|hopf (--nu0 X | --velocity0 V)\n"
    "                        (--nu A:B | --velocity A:B) --out FILE.csv\n"
    "                        [--direction both|up|down] [--y0 LIST | "
    "--y0-euler LIST]\n"
    "                        [--json] [--params FILE] [--set K=V]...\n"
    "       cylstab continue --par KEY --range A:B (--nu X | --velocity V)\n"
    "                        --from sim|hopf [--par0 Q] --out FILE.csv "
    "[...]\n"
    "       cylstab continue --from FILE.json:LABEL (--nu A:B | --par KEY\n"
    "                        --range A:B) --out FILE.csv [...]\n"
    "       cylstab continue --of equilibrium --par KEY --range A:B ... "
    "(below)\n\n"
    "Continue the branch of periodic orbits through the orbit at nu0 in "
    "both\n"
    "directions to the ends of the range A:B (0 < A <= nu0 <= B), by "
    "pseudo-arclength\n"
    "(steps cont_ds within [cont_ds_min, cont_ds_max], halved on a Newton "
    "failure),\n"
    "each orbit by multiple shooting with its Floquet multipliers, and "
    "detect and\n"
    "locate (to cont_locate_tol in nu) the cycle bifurcations: LPC (fold), "
    "PD (a\n"
    "real multiplier through -1), NS (a complex pair through the unit "
    "circle, with\n"
    "its angle), SC (another change of stability, marked, not located).\n\n"
    "  --of cycle        branches of periodic orbits (the default; --of "
    "equilibrium:\n"
    "                    branches of equilibria, below)\n"
    "  --from sim        start from a simulation at nu0 from y0 "
    "(orbit_transient,\n"
    "                    orbit_window; see `cylstab orbit --help`)\n"
    "  --from hopf       start at the Hopf point of the trivial equilibrium "
    "nearest\n"
    "                    to nu0 (as `cylstab hopf` finds them): the "
    "normal-form cycle\n"
    "                    of amplitude hopf_start_amp at the nu that l1 "
    "gives for it\n"
    "  --nu0 X           starting speed, > 0\n"
    "  --velocity0 V     the same in m/s\n"
    "  --nu A:B          continuation range in nu (--range A:B: the same)\n"
    "  --velocity A:B    the same in m/s (A and B divided by sqrt(g l)); the "
    "output\n"
    "                    is still in nu\n"
    "  --direction D     both, up or down (default: both; --from hopf: "
    "away from\n"
    "                    the Hopf point, which then ends the branch as H)\n"
    "  --y0 LIST         initial state of the simulation (default: the "
    "model's\n"
    "                    default start, see `cylstab simulate --help`; not "
    "with\n"
    "                    --from hopf)\n"
    "  --y0-euler LIST   instead, the body's Euler angles and rates "
    "theta,theta',\n"
    "                    gamma,gamma',psi,psi' (see `cylstab simulate "
    "--help`)\n"
    "  --par KEY         continue in the numeric key KEY of `cylstab params` "
    "(delta,\n"
    "                    mu, Jy, R1, ...; nu: the branch in nu, start --par0)\n"
    "                    at the speed --nu X; "
    "--range A:B\n"
    "                    is then KEY's, the steps cont_ds... are in its "
    "units, the CSV\n"
    "                    starts with a column KEY\n"
    "  --par0 Q          the start KEY = Q (default: its value in the "
    "parameters)\n"
    "  --out FILE        branch CSV, one row per orbit in branch order "
    "('-' for\n"
    "                    standard output; not with --json):\n"
    "                    nu,period,period_s,yaw_amp,roll_amp,theta_mean,"
    "mu_max,\n"
    "                    n_unstable,stable,label,angle,located,"
    "trivial_multiplier_error,\n"
    "                    residual,newton_iters,mu1_re,mu1_im,...,mu6_re,"
    "mu6_im\n"
    "                    (multipliers by decreasing modulus; amplitudes half\n"
    "                    peak-to-peak of beta and gamma, rad; mu_max the "
    "largest\n"
    "                    nontrivial |mu|; angle nan but at NS; label START, "
    "EP (range\n"
    "                    end), MX (stopped), LPC, PD, NS, SC, H or empty)\n"
    "  --json            the special points and how the branch ended as "
    "JSON on\n"
    "                    stdout: {\"file\", \"rows\", \"special_points\": "
    "[{\"type\", \"nu\",\n"
    "                    \"period\", \"angle\" (NS), \"located\", "
    "\"yaw_amp\", \"roll_amp\",\n"
    "                    \"stable\", \"stability_change\" (NS, PD, LPC: "
    "e.g. \"stable\n"
    "                    below, unstable above in nu (0 -> 2 unstable)\"}, "
    "...],\n"
    "                    \"ends\": [{\"direction\", "
    "\"ok\", \"reason\"}],\n"
    "                    \"hopf\" (--from hopf), \"points\", "
    "\"newton_iters\",\n"
    "                    \"failed_steps\"}\n";

/* The rest of the help (one string would pass the 4095 characters C
 * compilers must support). */
static const char *help_tail =
    "  --from FILE.json:LABEL\n"
    "                    (--of cycle) start from the orbit of the special "
    "point LABEL\n"
    "                    of an earlier run's --json (`continue`, `curve "
    "ns|lpc|pd`),\n"
    "                    solved again, at its speed, without the "
    "simulation or the\n"
    "                    branch before it: --nu A:B (or --par KEY --range "
    "A:B) around\n"
    "                    the point; the file's model parameters must be the "
    "parameter\n"
    "                    set's (but the one its run moved, set to the "
    "point's value);\n"
    "                    not with --nu0, --par0, --y0\n"
    "With --of cycle every special point of --json carries \"label\" "
    "(START, or its\ntype and ordinal along the branch: NS1, NS2, LPC1, "
    "PD1, EP1, H1, ...), \"ordinal\"\nand \"restart\" (the branch's "
    "parameter and its value, nu, the orbit's segment\nstarts, period and, "
    "at NS, angle), and the object \"parameters\" (the model's):\nwhat "
    "`curve TYPE --from FILE.json:LABEL` starts from.\n" CLI_COMMON_HELP
    "\nWithout --json the special points are printed one a line. A branch "
    "that stops\nbefore the range ends (Newton failure below cont_ds_min) "
    "is written up to there\nand reported as a failure (exit code 1).\n";

typedef struct progress_ctx {
  size_t count;
  const char *name; /* the branch's parameter: nu, or the --par KEY */
} progress_ctx;

static void progress(const cylstab_cont_point *pt, void *data) {
  progress_ctx *pc = data;
  pc->count++;
  fprintf(stderr, "\rcylstab: continue: %zu points, %s = %.6g, period %.6f  ",
          pc->count, pc->name, pt->orbit.p, pt->orbit.period);
}

typedef struct continue_args {
  int from_hopf;
  int direction;    /* 0 both, 1 up, -1 down */
  int dir_given;    /* --direction was given */
  double nu0, a, b; /* start and range, nu */
  cli_start start;
  const char *out_path;
  const char *par; /* --par KEY: the ODE's parameter is KEY at nu = nu_fixed */
  double nu_fixed;
  const char *from_spec; /* --from FILE.json:LABEL, or NULL */
  cli_restart rs;        /* its point */
} continue_args;

typedef struct continue_result {
  cli_orbit_env env;
  cylstab_branch br;
  cylstab_orbit start;
  cylstab_hopf_point hopf;
  int direction; /* as run (from a Hopf point: away from it) */
} continue_result;

/* --par KEY --range A:B --nu X [--par0 Q] */
static int continue_parse_par(cli_ctx *ctx, continue_args *a,
                              const char *nu_arg, const char *vel_arg,
                              const char *range_arg, const char *par0_arg,
                              const char *start_opt, const char *y0_arg,
                              const char *euler_arg) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (cylstab_params_check_numeric(a->par, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
  if (start_opt != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "%s: with --par the speed is --nu X and the start "
                     "--par0 Q",
                     start_opt);
  if (range_arg == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--par %s needs --range A:B (the range "
                     "of %s)",
                     a->par, a->par);
  int rc = cli_parse_interval(ctx, "--range", range_arg, 0, &a->a, &a->b,
                              "expected A:B (the step is adaptive: cont_ds, "
                              "cont_ds_min, cont_ds_max)");
  if (rc != CLI_OK)
    return rc;
  if ((rc = cli_check_par_range(ctx, a->par, a->a, a->b, range_arg)) != CLI_OK)
    return rc;
  cylstab_speed s;
  if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &s, NULL)) != CLI_OK)
    return rc;
  a->nu_fixed = s.nu;
  if (par0_arg != NULL) {
    if ((rc = cli_parse_double(ctx, "--par0", par0_arg, &a->nu0)) != CLI_OK)
      return rc;
  } else if (cylstab_params_get_number(&ctx->params, a->par, &a->nu0, &diag) !=
             CYLSTAB_OK) {
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
  }
  if (!(a->nu0 >= a->a && a->nu0 <= a->b))
    return cli_error(
        ctx, CLI_USAGE, "the start %s = %s lies outside --range %s%s", a->par,
        cli_n(a->nu0).s, range_arg, par0_arg == NULL ? " (give --par0 Q)" : "");
  if ((rc = cli_parse_start(ctx, y0_arg, euler_arg, &a->start)) != CLI_OK)
    return rc;
  return cli_check_out(ctx, a->out_path);
}

/* --from FILE.json:LABEL: the orbit of a special point of an earlier run
 * (a branch of cycles, or a cycle curve), continued in nu (--nu A:B) or in
 * --par KEY (--range A:B) at the point's speed; the parameter the point's
 * run moved is set to its value there. */
static int continue_parse_restart(cli_ctx *ctx, continue_args *a,
                                  const char *nu_arg, const char *vel_arg,
                                  const char *range_arg) {
  cli_restart *r = &a->rs;
  int rc = cli_restart_load(ctx, "--from", a->from_spec, r);
  if (rc != CLI_OK)
    return rc;
  if (!r->has_orbit)
    return cli_restart_wrong_type(ctx, "--from", r,
                                  "continue (--of cycle) starts from a point "
                                  "with an orbit (of a branch of cycles or a "
                                  "cycle curve)");
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (strcmp(r->par, "nu") != 0 &&
      cylstab_params_set_number(&ctx->params, r->par, r->value, &diag) !=
          CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--from %s:%s: %s = %s: %s", r->file,
                     r->label, r->par, cli_n(r->value).s, diag.message);
  const char *range_name = a->par != NULL ? "--range" : "--nu";
  const char *range_text = NULL;
  if (a->par != NULL) {
    if (cylstab_params_check_numeric(a->par, &diag) != CYLSTAB_OK)
      return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
    if (range_arg == NULL)
      return cli_error(ctx, CLI_USAGE,
                       "--par %s needs --range A:B (the range of %s)", a->par,
                       a->par);
    if ((rc = cli_parse_interval(ctx, "--range", range_arg, 0, &a->a, &a->b,
                                 "expected A:B (the step is adaptive: "
                                 "cont_ds, cont_ds_min, cont_ds_max)")) !=
            CLI_OK ||
        (rc = cli_check_par_range(ctx, a->par, a->a, a->b, range_arg)) !=
            CLI_OK)
      return rc;
    range_text = range_arg;
    a->nu_fixed = r->nu;
    if (cylstab_params_get_number(&ctx->params, a->par, &a->nu0, &diag) !=
        CYLSTAB_OK)
      return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->par, diag.message);
  } else {
    if (nu_arg != NULL && range_arg != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "give --nu A:B or its alias --range A:B, not both");
    range_name = range_arg != NULL ? "--range" : "--nu";
    cli_speed_range sr;
    if ((rc = cli_resolve_speed_range(
             ctx, range_name, nu_arg != NULL ? nu_arg : range_arg, "--velocity",
             vel_arg, CLI_STEP_REFUSED,
             "no STEP here (the step is adaptive: cont_ds, cont_ds_min, "
             "cont_ds_max; the start is the point's)",
             &sr)) != CLI_OK)
      return rc;
    a->a = sr.a;
    a->b = sr.b;
    range_name = sr.option;
    range_text = sr.text;
    a->nu0 = r->nu;
  }
  if (!(a->nu0 >= a->a && a->nu0 <= a->b))
    return cli_error(ctx, CLI_USAGE,
                     "--from %s:%s: the point's %s = %s lies outside %s %s",
                     r->file, r->label, a->par != NULL ? a->par : "nu",
                     cli_n(a->nu0).s, range_name, range_text);
  r->pt.orbit.p = a->nu0;
  return cli_check_out(ctx, a->out_path);
}

static int continue_parse(cli_ctx *ctx, int argc, char **argv, const char *help,
                          continue_args *a) {
  const char *from = NULL, *nu0_arg = NULL, *vel0_arg = NULL, *nu_arg = NULL,
             *range_arg = NULL, *vel_arg = NULL, *y0_arg = NULL,
             *dir_arg = NULL, *par0_arg = NULL, *euler_arg = NULL, *of = NULL;
  const cli_opt opts[] = {
      CLI_ARG("of", &of),
      CLI_ARG("par", &a->par),
      CLI_ARG("par0", &par0_arg),
      CLI_ARG("out", &a->out_path),
      CLI_ARG("from", &from),
      CLI_ARG("nu0", &nu0_arg),
      CLI_ARG("velocity0", &vel0_arg),
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("range", &range_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("y0", &y0_arg),
      CLI_ARG("direction", &dir_arg),
      CLI_ARG("y0-euler", &euler_arg),
      CLI_OPTS_END,
  };
  int rc = CLI_OK;
  /* --from and --direction are checked before the parameters are loaded */
  char full[16384];
  snprintf(full, sizeof full, "%s%s", help, help_tail);
  if (cli_parse_options(ctx, argc, argv, opts, full, &rc))
    return rc == CLI_OK ? CLI_STOP : rc;
  if (of != NULL && strcmp(of, "cycle") != 0)
    return cli_error(ctx, CLI_USAGE, "--of '%s': accepted: cycle, equilibrium",
                     of);
  if (cli_restart_is_spec(from)) {
    a->from_spec = from;
    const char *opt = nu0_arg != NULL     ? "--nu0"
                      : vel0_arg != NULL  ? "--velocity0"
                      : par0_arg != NULL  ? "--par0"
                      : y0_arg != NULL    ? "--y0"
                      : euler_arg != NULL ? "--y0-euler"
                      : a->par != NULL && (nu_arg != NULL || vel_arg != NULL)
                          ? (nu_arg != NULL ? "--nu" : "--velocity")
                          : NULL;
    if (opt != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "%s: not with --from FILE.json:LABEL (the point is "
                       "the start)",
                       opt);
  } else if (from == NULL ||
             (strcmp(from, "sim") != 0 && strcmp(from, "hopf") != 0))
    return cli_error(ctx, CLI_USAGE,
                     "--from sim|hopf|FILE.json:LABEL is required%s%s%s",
                     from != NULL ? " (got '" : "", from != NULL ? from : "",
                     from != NULL ? "')" : "");
  a->from_hopf = a->from_spec == NULL && strcmp(from, "hopf") == 0;
  if (a->from_hopf && (y0_arg != NULL || euler_arg != NULL))
    return cli_error(ctx, CLI_USAGE,
                     "%s: not with --from hopf (the start of the "
                     "simulation of --from sim)",
                     y0_arg != NULL ? "--y0" : "--y0-euler");
  a->dir_given = dir_arg != NULL;
  if (dir_arg == NULL || strcmp(dir_arg, "both") == 0)
    a->direction = 0;
  else if (strcmp(dir_arg, "up") == 0)
    a->direction = 1;
  else if (strcmp(dir_arg, "down") == 0)
    a->direction = -1;
  else
    return cli_error(ctx, CLI_USAGE,
                     "--direction '%s': accepted: both, up, down", dir_arg);
  if ((rc = cli_load_params(ctx)) != CLI_OK)
    return rc;
  if (a->from_spec != NULL)
    return continue_parse_restart(ctx, a, nu_arg, vel_arg, range_arg);
  if (a->par != NULL && strcmp(a->par, "nu") == 0) {
    /* the speed as a parameter like any other: --par nu --range A:B
     * --par0 Q is the branch in nu, --nu A:B --nu0 Q */
    if (nu_arg != NULL || vel_arg != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "--par nu continues the speed itself: its range is "
                       "--range A:B and its start --par0 Q (or --nu0), not "
                       "%s",
                       nu_arg != NULL ? "--nu" : "--velocity");
    if (par0_arg != NULL && (nu0_arg != NULL || vel0_arg != NULL))
      return cli_error(ctx, CLI_USAGE,
                       "--par nu: give its start as --par0 Q or --nu0 X, "
                       "not both");
    a->par = NULL;
    if (par0_arg != NULL)
      nu0_arg = par0_arg;
    par0_arg = NULL;
  }
  if (a->par != NULL)
    return continue_parse_par(ctx, a, nu_arg, vel_arg, range_arg, par0_arg,
                              nu0_arg != NULL    ? "--nu0"
                              : vel0_arg != NULL ? "--velocity0"
                                                 : NULL,
                              y0_arg, euler_arg);
  if (par0_arg != NULL)
    return cli_error(ctx, CLI_USAGE, "--par0 is the start of --par KEY");
  cylstab_speed s0;
  if ((rc = cli_resolve_speed_named(ctx, "--nu0", nu0_arg, "--velocity0",
                                    vel0_arg, 1, &s0, NULL)) != CLI_OK)
    return rc;
  a->nu0 = s0.nu;
  if (nu_arg != NULL && range_arg != NULL)
    return cli_error(ctx, CLI_USAGE,
                     "give --nu A:B or its alias --range A:B, not both");
  const char *nu_name = range_arg != NULL ? "--range" : "--nu";
  cli_speed_range r;
  if ((rc = cli_resolve_speed_range(
           ctx, nu_name, nu_arg != NULL ? nu_arg : range_arg, "--velocity",
           vel_arg, CLI_STEP_REFUSED,
           "no STEP here (the step is adaptive: cont_ds, cont_ds_min, "
           "cont_ds_max; the start is --nu0)",
           &r)) != CLI_OK)
    return rc;
  a->a = r.a;
  a->b = r.b;
  if (!(a->nu0 >= a->a && a->nu0 <= a->b))
    return cli_error(ctx, CLI_USAGE, "the start nu0 = %s lies outside %s %s",
                     cli_n(a->nu0).s, r.option, r.text);
  if ((rc = cli_parse_start(ctx, y0_arg, euler_arg, &a->start)) != CLI_OK)
    return rc;
  return cli_check_out(ctx, a->out_path);
}

/* The orbit of --from FILE.json:LABEL, solved again by the shooter (its
 * multipliers and profile; from a converged orbit Newton has nothing to
 * correct). */
static int restart_orbit(const cli_ctx *ctx, const continue_args *a,
                         continue_result *r) {
  const cli_restart *rs = &a->rs;
  const cylstab_periodic_opts *po = cylstab_shooter_opts(r->env.s);
  if (rs->pt.orbit.n != CYLSTAB_NSTATE || rs->pt.orbit.m != po->segments)
    return cli_error(ctx, CLI_USAGE,
                     "--from %s:%s: the orbit has %zu segments of %zu states; "
                     "the solver %zu of %d (shoot_segments)",
                     rs->file, rs->label, rs->pt.orbit.m, rs->pt.orbit.n,
                     po->segments, CYLSTAB_NSTATE);
  r->start = rs->pt.orbit;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_periodic_solve(r->env.s, &r->start, &diag);
  if (st != CYLSTAB_OK)
    return cli_error(ctx, CLI_FAIL,
                     "--from %s:%s: no periodic orbit at %s = %s from the "
                     "point's: %s",
                     rs->file, rs->label, a->par != NULL ? a->par : "nu",
                     cli_n(a->nu0).s, diag.message);
  return CLI_OK;
}

/* The start (from a simulation or a Hopf point), then one call into the
 * library: the continuation (and, from a Hopf point, the point itself
 * added as the branch's end). */
static int continue_run(const cli_ctx *ctx, const continue_args *a,
                        continue_result *r) {
  int rc = a->par != NULL
               ? cli_orbit_setup_par(ctx, a->par, a->nu_fixed, a->nu0, &r->env)
               : cli_orbit_setup(ctx, a->nu0, &r->env);
  if (rc != CLI_OK)
    return rc;
  if (a->from_spec != NULL)
    rc = restart_orbit(ctx, a, r);
  else if (a->from_hopf)
    rc = cli_orbit_from_hopf(ctx, &r->env, a->nu0, a->a, a->b, &r->start,
                             &r->hopf);
  else
    rc = cli_orbit_from_sim(ctx, &r->env, a->nu0, &a->start, &r->start);
  if (rc != CLI_OK)
    return rc;
  /* from a Hopf point, by default continue away from it and end the
   * branch on the Hopf point itself (the shooting problem degenerates next
   * to it, so the side towards it is not continued) */
  int add_hopf = a->from_hopf && !a->dir_given;
  r->direction = a->direction;
  if (add_hopf)
    r->direction = r->start.p > r->hopf.p ? 1 : -1;
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(&ctx->params, a->a, a->b, &co);
  co.direction = r->direction;
  co.p_name = a->par != NULL ? a->par : "nu";
  progress_ctx pc = {0, a->par != NULL ? a->par : "nu"};
  int show = cli_stderr_is_tty();
  if (show) {
    co.progress = progress;
    co.progress_data = &pc;
  }
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_continue(r->env.s, &r->start, &co, &r->br, &diag);
  if (show)
    fputc('\n', stderr);
  if (st == CYLSTAB_OK && add_hopf)
    st = cylstab_branch_add_hopf(r->env.s, &r->hopf, &r->br, &diag);
  return st == CYLSTAB_OK ? CLI_OK : cli_lib_error(ctx, st, &diag);
}

static int continue_write_csv(const cli_ctx *ctx, const continue_args *a,
                              const continue_result *r) {
  cli_out out;
  int rc = cli_out_open(ctx, a->out_path, &out);
  if (rc != CLI_OK)
    return rc;
  if (a->par != NULL)
    fprintf(out.f, "%s,", a->par);
  cli_orbit_csv_header(out.f);
  fputc('\n', out.f);
  for (size_t i = 0; i < r->br.n; i++) {
    const cylstab_cont_point *pt = &r->br.pts[i];
    cylstab_orbit o = pt->orbit;
    const cylstab_model *m = &r->env.model;
    if (a->par != NULL) {
      /* KEY, then the orbit's row at its speed, with the model of its
       * KEY (the period in seconds depends on l and g) */
      fprintf(out.f, "%s,", cli_n(o.p).s);
      if (cylstab_parmodel_set(r->env.pm, o.p, NULL) == CYLSTAB_OK)
        m = &r->env.pm->model;
      o.p = a->nu_fixed;
    }
    cli_orbit_csv_row(out.f, m, &o, cylstab_point_type_name(pt->type),
                      pt->type == CYLSTAB_PT_NS ? pt->angle : NAN, pt->located);
    fputc('\n', out.f);
  }
  return cli_out_commit(ctx, &out);
}

/* For a bifurcation point i of the branch: how the orbit's stability
 * changes across it, from the nearest regular points on either side (in
 * p), into buf ("" when one side has none). */
static void stability_change(const cylstab_branch *br, size_t i,
                             const char *pname, char *buf, size_t len) {
  buf[0] = '\0';
  const cylstab_cont_point *pt = &br->pts[i];
  if (pt->type != CYLSTAB_PT_NS && pt->type != CYLSTAB_PT_LPC &&
      pt->type != CYLSTAB_PT_PD)
    return;
  const cylstab_cont_point *before = NULL, *after = NULL;
  for (size_t j = i; j-- > 0 && before == NULL;)
    if (br->pts[j].type == CYLSTAB_PT_REGULAR)
      before = &br->pts[j];
  for (size_t j = i + 1; j < br->n && after == NULL; j++)
    if (br->pts[j].type == CYLSTAB_PT_REGULAR)
      after = &br->pts[j];
  if (before == NULL || after == NULL)
    return;
  const cylstab_orbit *lo = &before->orbit, *hi = &after->orbit;
  if (lo->p > hi->p) {
    lo = &after->orbit;
    hi = &before->orbit;
  }
  if (pt->type == CYLSTAB_PT_LPC) {
    /* at a fold the branch turns back: both sides lie on one side in p */
    snprintf(
        buf, len,
        "the branch folds back here: %s (%zu unstable) on one side, %s "
        "(%zu) on the other",
        before->orbit.stable ? "stable" : "unstable", before->orbit.n_unstable,
        after->orbit.stable ? "stable" : "unstable", after->orbit.n_unstable);
    return;
  }
  if (lo->n_unstable == hi->n_unstable)
    snprintf(buf, len, "%s on both sides (%zu unstable multipliers)",
             lo->stable ? "stable" : "unstable", lo->n_unstable);
  else if (lo->stable != hi->stable)
    snprintf(buf, len, "%s below, %s above in %s (%zu -> %zu unstable)",
             lo->stable ? "stable" : "unstable",
             hi->stable ? "stable" : "unstable", pname, lo->n_unstable,
             hi->n_unstable);
  else
    snprintf(buf, len,
             "unstable on both sides, %zu -> %zu unstable "
             "multipliers going up in %s",
             lo->n_unstable, hi->n_unstable, pname);
}

/* The ends of the branch that were continued (k = 0 down, 1 up). */
static int end_run(const continue_result *r, int k) {
  return !((k == 0 && r->direction > 0) || (k == 1 && r->direction < 0));
}

/* The label of special point i along the branch: START, or its type and
 * ordinal among the points of that type before it (NS1, NS2, EP1, ...);
 * returns the ordinal (0 for START). */
static int point_label(const cylstab_branch *br, size_t i, char *buf,
                       size_t len) {
  int type = br->pts[i].type, k = 0;
  const char *name = cylstab_point_type_name(type);
  if (type == CYLSTAB_PT_START) {
    snprintf(buf, len, "%s", name);
    return 0;
  }
  for (size_t j = 0; j <= i; j++)
    k += br->pts[j].type == type;
  cli_restart_label(name, k, buf, len);
  return k;
}

/* What `continue` and `curve` need to start at the point (--from
 * FILE.json:LABEL): the branch's parameter and its value, the speed, the
 * orbit's segment starts and period (NS: the angle); at the Hopf point
 * that ends a branch from --from hopf, its equilibrium and omega. */
static void add_restart(cJSON *o, const continue_args *a,
                        const continue_result *r,
                        const cylstab_cont_point *pt) {
  cJSON *rs = cJSON_AddObjectToObject(o, "restart");
  const cylstab_orbit *orb = &pt->orbit;
  cJSON_AddStringToObject(rs, "par", a->par != NULL ? a->par : "nu");
  cJSON_AddNumberToObject(rs, "value", orb->p);
  cJSON_AddNumberToObject(rs, "nu", a->par != NULL ? a->nu_fixed : orb->p);
  cJSON_AddNumberToObject(rs, "period", orb->period);
  cJSON_AddNumberToObject(rs, "segments", (double)orb->m);
  if (pt->type == CYLSTAB_PT_NS)
    cJSON_AddNumberToObject(rs, "angle", pt->angle);
  cJSON *x = cJSON_AddArrayToObject(rs, "x");
  for (size_t k = 0; k < orb->m * orb->n; k++)
    cJSON_AddItemToArray(x, cJSON_CreateNumber(orb->x[k]));
  if (pt->type == CYLSTAB_PT_H && a->from_hopf && r->hopf.n > 0) {
    cJSON_AddNumberToObject(rs, "omega", r->hopf.omega);
    cJSON *st = cJSON_AddArrayToObject(rs, "state");
    for (size_t k = 0; k < r->hopf.n; k++)
      cJSON_AddItemToArray(st, cJSON_CreateNumber(r->hopf.x[k]));
  }
}

static cJSON *continue_json(const cli_ctx *ctx, const continue_args *a,
                            const continue_result *r) {
  const cylstab_branch *br = &r->br;
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "file", a->out_path);
  cJSON_AddNumberToObject(j, "rows", (double)br->n);
  cJSON *sp = cJSON_AddArrayToObject(j, "special_points");
  for (size_t i = 0; i < br->n; i++) {
    const cylstab_cont_point *pt = &br->pts[i];
    if (pt->type == CYLSTAB_PT_REGULAR)
      continue;
    cJSON *o = cJSON_CreateObject();
    char label[32];
    int ordinal = point_label(br, i, label, sizeof label);
    cJSON_AddStringToObject(o, "label", label);
    cJSON_AddStringToObject(o, "type", cylstab_point_type_name(pt->type));
    if (ordinal > 0)
      cJSON_AddNumberToObject(o, "ordinal", ordinal);
    if (a->par != NULL) {
      cJSON_AddNumberToObject(o, "nu", a->nu_fixed);
      cJSON_AddNumberToObject(o, a->par, pt->orbit.p);
    } else {
      cJSON_AddNumberToObject(o, "nu", pt->orbit.p);
    }
    cJSON_AddNumberToObject(o, "period", pt->orbit.period);
    if (pt->type == CYLSTAB_PT_NS)
      cJSON_AddNumberToObject(o, "angle", pt->angle);
    cJSON_AddBoolToObject(o, "located", pt->located);
    if (!pt->located)
      cJSON_AddStringToObject(o, "note", pt->note);
    cJSON_AddNumberToObject(o, "yaw_amp",
                            cli_orbit_amp(&pt->orbit, CYLSTAB_BETA));
    cJSON_AddNumberToObject(o, "roll_amp",
                            cli_orbit_amp(&pt->orbit, CYLSTAB_GAMMA));
    cJSON_AddBoolToObject(o, "stable", pt->orbit.stable);
    char chg[256];
    stability_change(br, i, a->par != NULL ? a->par : "nu", chg, sizeof chg);
    if (chg[0] != '\0')
      cJSON_AddStringToObject(o, "stability_change", chg);
    add_restart(o, a, r, pt);
    cJSON_AddItemToArray(sp, o);
  }
  cJSON *ends = cJSON_AddArrayToObject(j, "ends");
  for (int k = 0; k < 2; k++) {
    if (!end_run(r, k))
      continue;
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "direction", k == 0 ? "down" : "up");
    cJSON_AddBoolToObject(e, "ok", br->end_status[k] >= 0);
    cJSON_AddStringToObject(e, "reason", br->end_reason[k]);
    cJSON_AddItemToArray(ends, e);
  }
  if (a->from_hopf) {
    cJSON *hj = cJSON_AddObjectToObject(j, "hopf");
    if (a->par != NULL) {
      cJSON_AddStringToObject(j, "par", a->par);
      cJSON_AddNumberToObject(hj, "nu", a->nu_fixed);
      cJSON_AddNumberToObject(hj, a->par, r->hopf.p);
    } else
      cJSON_AddNumberToObject(hj, "nu", r->hopf.p);
    cJSON_AddNumberToObject(hj, "omega", r->hopf.omega);
    cJSON_AddNumberToObject(hj, "period", 6.283185307179586 / r->hopf.omega);
    cJSON_AddNumberToObject(hj, "l1", r->hopf.l1);
    cJSON_AddNumberToObject(hj, "dre_dnu", r->hopf.dre_dp);
    cJSON_AddNumberToObject(hj, "start_nu", r->start.p);
  }
  if (a->par != NULL && !a->from_hopf) {
    cJSON_AddStringToObject(j, "par", a->par);
    cJSON_AddNumberToObject(j, "nu", a->nu_fixed);
  }
  if (a->par != NULL && a->from_hopf)
    cJSON_AddNumberToObject(j, "nu", a->nu_fixed);
  cJSON_AddNumberToObject(j, "points", (double)br->n);
  cJSON_AddNumberToObject(j, "newton_iters", (double)br->newton_iters);
  cJSON_AddNumberToObject(j, "failed_steps", (double)br->failed_steps);
  cli_restart_add_params(j, &ctx->params);
  return j;
}

static void continue_text(const continue_args *a, const continue_result *r) {
  const cylstab_branch *br = &r->br;
  if (a->from_hopf)
    printf("start: Hopf point %s = %s (omega %s, period %s, l1 %s); first "
           "orbit at %s = %s\n",
           a->par != NULL ? a->par : "nu", cli_n(r->hopf.p).s,
           cli_n(r->hopf.omega).s, cli_n(6.283185307179586 / r->hopf.omega).s,
           cli_n(r->hopf.l1).s, a->par != NULL ? a->par : "nu",
           cli_n(r->start.p).s);
  for (size_t i = 0; i < br->n; i++) {
    const cylstab_cont_point *pt = &br->pts[i];
    if (pt->type == CYLSTAB_PT_REGULAR)
      continue;
    printf("%-5s %s = %s  period = %s", cylstab_point_type_name(pt->type),
           a->par != NULL ? a->par : "nu", cli_n(pt->orbit.p).s,
           cli_n(pt->orbit.period).s);
    if (pt->type == CYLSTAB_PT_NS)
      printf("  angle = %s rad", cli_n(pt->angle).s);
    char chg[256];
    stability_change(br, i, a->par != NULL ? a->par : "nu", chg, sizeof chg);
    printf("  yaw_amp = %s  roll_amp = %s  %s%s\n",
           cli_n(cli_orbit_amp(&pt->orbit, CYLSTAB_BETA)).s,
           cli_n(cli_orbit_amp(&pt->orbit, CYLSTAB_GAMMA)).s,
           chg[0] != '\0'     ? chg
           : pt->orbit.stable ? "stable"
                              : "unstable",
           pt->located ? "" : "  (detected, not located)");
  }
  printf("%zu points, %ld Newton iterations, %zu failed steps retried\n", br->n,
         br->newton_iters, br->failed_steps);
}

/* The file (written also when an end failed: up to there), the summary,
 * and the ends: a branch that stopped short is a failure (exit 1). */
static int continue_print(const cli_ctx *ctx, const continue_args *a,
                          const continue_result *r) {
  int rc = continue_write_csv(ctx, a, r);
  if (rc != CLI_OK)
    return rc;
  if (ctx->json)
    rc = cli_print_json(ctx, continue_json(ctx, a, r));
  else
    continue_text(a, r);
  fflush(stdout);
  for (int k = 0; k < 2; k++) {
    if (!end_run(r, k))
      continue;
    if (r->br.end_status[k] < 0)
      rc = cli_error(ctx, CLI_FAIL, "branch %s: %s (%s written up to there)",
                     k == 0 ? "down" : "up", r->br.end_reason[k], a->out_path);
    else if (r->br.end_status[k] != CYLSTAB_OK)
      cli_error(ctx, CLI_OK, "note: branch %s: %s", k == 0 ? "down" : "up",
                r->br.end_reason[k]);
  }
  return rc;
}

/* --of equilibrium (or --of=equilibrium) among the arguments. */
static int wants_equilibrium(int argc, char **argv) {
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--of=equilibrium") == 0)
      return 1;
    if (strcmp(argv[i], "--of") == 0 && i + 1 < argc)
      return strcmp(argv[i + 1], "equilibrium") == 0;
  }
  return 0;
}

int cli_cmd_continue(int argc, char **argv) {
  /* the help of both kinds of branch, one text (each part within the
   * length of a string literal C11 guarantees) */
  size_t l1 = strlen(help_cycle), l2 = strlen(cli_continue_eq_help);
  char *help = malloc(l1 + l2 + 1);
  if (help == NULL) {
    fputs("cylstab: continue: out of memory\n", stderr);
    return CLI_FAIL;
  }
  memcpy(help, help_cycle, l1);
  memcpy(help + l1, cli_continue_eq_help, l2 + 1);
  int rc_eq = -1;
  if (wants_equilibrium(argc, argv))
    rc_eq = cli_cmd_continue_eq(argc, argv, help);
  else if (cli_wants_model(argc, argv))
    rc_eq = cli_cmd_continue_model(argc, argv, help);
  if (rc_eq >= 0) {
    free(help);
    return rc_eq;
  }
  cli_ctx ctx;
  cli_init(&ctx, "continue", argc);
  continue_args a;
  memset(&a, 0, sizeof a);
  continue_result r;
  memset(&r, 0, sizeof r);
  int rc = continue_parse(&ctx, argc, argv, help, &a);
  if (rc == CLI_OK)
    rc = continue_run(&ctx, &a, &r);
  if (rc == CLI_OK)
    rc = continue_print(&ctx, &a, &r);
  cylstab_branch_free(&r.br);
  cli_orbit_teardown(&r.env);
  free(help);
  return cli_finish(&ctx, rc);
}
