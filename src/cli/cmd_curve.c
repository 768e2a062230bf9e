/* cylstab curve hopf|ns|lpc|pd: a curve of Hopf, torus (NS), fold (LPC) or
 * period-doubling points in the plane (nu, KEY), by pseudo-arclength
 * continuation of a defining system (cylstab/core/curve.h), with its
 * codimension-two points. */
#include "cli.h"
#include "orbit_common.h"
#include "restart_impl.h"
#include "verbs.h"

#include "cylstab/core/continuation.h"
#include "cylstab/core/curve.h"
#include "cylstab/cylinder/parmodel.h"
#include "cylstab/cylinder/stability.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab curve hopf --nu0 X --par KEY --range A:B [--nu-range A:B]\n"
    "                          [--out FILE.csv] [--json]\n"
    "       cylstab curve ns|lpc|pd --nu0 X --par KEY --range A:B\n"
    "                          [--from sim|hopf] [--branch-nu0 Y] "
    "[--nu-range A:B]\n"
    "                          [--out FILE.csv] [--json]\n"
    "                          [--params FILE] [--set K=V]...\n"
    "       cylstab curve TYPE --from FILE.json:LABEL --par KEY --range A:B "
    "[...]\n\n"
    "The curve of Hopf points of the trivial equilibrium (hopf), of torus "
    "births\n"
    "(ns: Neimark-Sacker, where the beating regime begins), of folds of "
    "cycles (lpc)\n"
    "or of period doublings (pd) in the plane of nu and the numeric "
    "parameter KEY\n"
    "(a key of `cylstab params`: delta, mu, Jy, mass, R1, ...; not nu), "
    "computed\n"
    "directly by pseudo-arclength continuation of a defining system "
    "(Govaerts'\n"
    "minimally augmented systems: the Hopf system with A^2 + omega^2 I "
    "bordered; for\n"
    "cycles multiple shooting with the bordered fold, flip or torus "
    "condition on the\n"
    "monodromy matrix), in both directions from the start until the curve "
    "leaves the\n"
    "box --nu-range x --range, closes, or ends at a neutral point (a "
    "Bogdanov-Takens\n"
    "point on a Hopf curve, R1/R2 on an NS curve).\n\n"
    "  hopf              start at the Hopf point nearest nu0 of the scan "
    "`cylstab\n"
    "                    hopf --nu` makes over --nu-range (at KEY's value "
    "in the\n"
    "                    parameter set)\n"
    "  ns, lpc, pd       start at the special point of that type nearest "
    "nu0 on the\n"
    "                    branch `cylstab continue --from F --nu0 Y --nu "
    "RANGE`\n"
    "                    computes (F = --from, default sim; Y = "
    "--branch-nu0,\n"
    "                    default 1.0; RANGE = --nu-range)\n"
    "  --nu0 X           the start: the point nearest nu = X (> 0)\n"
    "  --par KEY         the second parameter; its start value is the "
    "parameter\n"
    "                    set's (--set KEY=V to move it)\n"
    "  --range A:B       the range of KEY (A < B, the start inside)\n"
    "  --nu-range A:B    the range of nu (default curve_nu_min:curve_nu_max "
    "=\n"
    "                    0.5:3.5)\n"
    "  --from sim|hopf   ns/lpc/pd: the branch's start (as `continue "
    "--from`)\n"
    "  --branch-nu0 Y    ns/lpc/pd: the branch's starting speed (default "
    "1.0)\n"
    "  --out FILE        the curve as CSV (without --out and --json: on "
    "standard\n"
    "                    output), one row per point along the curve:\n"
    "                    nu,KEY, then hopf: omega,l1 (frequency 1/tau, "
    "first\n"
    "                    Lyapunov coefficient: < 0 supercritical); ns: "
    "period,angle\n"
    "                    (tau; the multipliers' argument, rad: 0 or pi "
    "past R1/R2);\n"
    "                    lpc, pd: period; then\n"
    "                    label: empty, or the codimension-two point: "
    "hopf: GH (l1 =\n"
    "                    0), BT (omega -> 0), HH (a second pair on the "
    "axis), ZH (a\n"
    "                    real eigenvalue through 0); ns: R1..R4 (angle 0, "
    "pi, 2pi/3,\n"
    "                    pi/2), LPNS, PDNS, NSNS; lpc/pd: LPPD, LPNS, "
    "PDNS; every\n"
    "                    curve: fold (its extremum in KEY: where a window "
    "in KEY\n"
    "                    closes), located to cont_locate_tol in arclength\n"
    "  --json            {\"type\", \"par\", \"nu_range\", \"range\", "
    "\"points\": [{\"nu\", KEY,\n"
    "                    ..., ns: \"kappa\"}], \"special_points\": "
    "[{\"type\", \"nu\", KEY,\n"
    "                    ..., \"located\"}], \"end\": [{\"direction\", "
    "\"type\" (range,\n"
    "                    closed, neutral, max_points, failure), \"reason\"}], "
    "\"newton_iters\"}\n"
    "Steps, tolerances: curve_ds, curve_ds_min, curve_ds_max, "
    "curve_max_points,\n"
    "curve_q_scale (KEY's weight in the arclength: 0 = |KEY| at the start), "
    "curve_newton_tol,\n"
    "cont_locate_tol; see `cylstab params`. Progress on standard error when "
    "it is a\n"
    "terminal.\n";
/* The rest of the help (one string would pass the 4095 characters C
 * compilers must support). */
static const char *help_tail =
    "  --from FILE.json:LABEL\n"
    "                    start at the special point LABEL of an earlier "
    "run's --json\n"
    "                    (`continue`, `continue --of equilibrium`, "
    "`curve`), without\n"
    "                    the scan or the branch: hopf from an H point, ns, "
    "lpc, pd\n"
    "                    from an NS, LPC, PD point of a branch of cycles; "
    "the point's\n"
    "                    run in nu (KEY from the parameter set) or in KEY "
    "(nu and KEY\n"
    "                    the point's); the file's model parameters must be "
    "the\n"
    "                    parameter set's (solver settings may differ); not "
    "with --nu0\n"
    "                    or --branch-nu0\n" CLI_COMMON_HELP "\n"
    "Every special point of --json carries \"label\" (its type and ordinal "
    "along the\ncurve: GH1, fold1, R1_1 (an underscore after a type ending "
    "in a digit)),\n\"ordinal\" and \"restart\" (KEY, its value, nu, and "
    "the equilibrium and omega\nor the orbit's segment starts, period, "
    "angle); the object carries \"parameters\",\nthe model's.\n"
    "\nA direction that fails (Newton below curve_ds_min) is reported with "
    "where and why\n(exit 1; --out is written up to there).\n";

typedef struct curve_args {
  int kind; /* cylstab_curve_kind */
  const char *key;
  double nu0, q0, q_min, q_max, nu_min, nu_max, branch_nu0;
  int from_hopf;
  const char *out_path;
  const char *from_spec; /* --from FILE.json:LABEL, or NULL */
  cli_restart rs;        /* its point */
} curve_args;

typedef struct curve_result {
  cylstab_parmodel *pm; /* the curve's user data: model first */
  cylstab_curve c;
  char start_note[1024];
} curve_result;

static int parse_kind(const cli_ctx *ctx, const char *s, int *kind) {
  static const struct {
    const char *name;
    int kind;
  } kinds[] = {{"hopf", CYLSTAB_CURVE_HOPF},
               {"ns", CYLSTAB_CURVE_NS},
               {"lpc", CYLSTAB_CURVE_LPC},
               {"pd", CYLSTAB_CURVE_PD}};
  for (size_t i = 0; s != NULL && i < 4; i++)
    if (strcmp(s, kinds[i].name) == 0) {
      *kind = kinds[i].kind;
      return CLI_OK;
    }
  if (s == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "the curve's TYPE is required: hopf, ns, lpc or pd");
  return cli_error(ctx, CLI_USAGE, "TYPE '%s': accepted: hopf, ns, lpc, pd", s);
}

/* --from FILE.json:LABEL: the point, of the curve's type (a Hopf point
 * with its equilibrium and omega for hopf; an NS, LPC or PD point with its
 * orbit for the others), on a run in nu or in --par KEY; the start nu0 and
 * q0 from it. */
static int restart_point(const cli_ctx *ctx, curve_args *a) {
  cli_restart *r = &a->rs;
  int rc = cli_restart_load(ctx, "--from", a->from_spec, r);
  if (rc != CLI_OK)
    return rc;
  const char *want = cylstab_curve_kind_name(a->kind);
  char what[160];
  if (a->kind == CYLSTAB_CURVE_HOPF) {
    if (strcmp(r->type, "H") != 0 || !r->has_state || !(r->h.omega > 0.0)) {
      snprintf(what, sizeof what,
               "curve hopf starts from a Hopf point (type H, with its "
               "equilibrium and omega)");
      return cli_restart_wrong_type(ctx, "--from", r, what);
    }
  } else {
    const char *t = a->kind == CYLSTAB_CURVE_NS    ? "NS"
                    : a->kind == CYLSTAB_CURVE_LPC ? "LPC"
                                                   : "PD";
    if (strcmp(r->type, t) != 0 || !r->has_orbit) {
      snprintf(what, sizeof what,
               "curve %s starts from a point of type %s of a branch of "
               "cycles",
               want, t);
      return cli_restart_wrong_type(ctx, "--from", r, what);
    }
  }
  if (strcmp(r->par, "nu") == 0)
    a->nu0 = r->value;
  else if (strcmp(r->par, a->key) == 0) {
    a->nu0 = r->nu;
    a->q0 = r->value;
  } else
    return cli_error(ctx, CLI_USAGE,
                     "--from %s:%s: the point lies on a run in %s; a curve "
                     "in (nu, %s) starts from a point of a run in nu or in "
                     "%s",
                     r->file, r->label, r->par, a->key, a->key);
  r->pt.orbit.p = a->nu0;
  r->h.p = a->nu0;
  return CLI_OK;
}

static int curve_parse(cli_ctx *ctx, int argc, char **argv, curve_args *a) {
  const char *nu0_arg = NULL, *range_arg = NULL, *nu_range_arg = NULL,
             *from = NULL, *bnu0_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu0", &nu0_arg),     CLI_ARG("par", &a->key),
      CLI_ARG("range", &range_arg), CLI_ARG("nu-range", &nu_range_arg),
      CLI_ARG("from", &from),       CLI_ARG("branch-nu0", &bnu0_arg),
      CLI_ARG("out", &a->out_path), CLI_OPTS_END,
  };
  /* TYPE is the first argument (before the options); --help alone is
   * handled by the option loop */
  const char *type = NULL;
  if (argc > 1 && argv[1][0] != '-') {
    type = argv[1];
    argv++;
    argc--;
  }
  char help_all[8192];
  snprintf(help_all, sizeof help_all, "%s%s", help, help_tail);
  int rc = cli_parse_status(ctx, argc, argv, opts, help_all);
  if (rc != CLI_OK)
    return rc;
  if ((rc = parse_kind(ctx, type, &a->kind)) != CLI_OK)
    return rc;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if ((rc = cli_require(ctx, a->key,
                        "--par KEY is required (the second "
                        "parameter)")) != CLI_OK)
    return rc;
  if (cylstab_params_check_numeric(a->key, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->key, diag.message);
  if (from != NULL && !cli_restart_is_spec(from) && strcmp(from, "sim") != 0 &&
      strcmp(from, "hopf") != 0)
    return cli_error(ctx, CLI_USAGE,
                     "--from '%s': accepted: sim, hopf (ns, lpc, pd: the "
                     "branch's start) or FILE.json:LABEL (a special point "
                     "of an earlier run)",
                     from);
  if (cli_restart_is_spec(from)) {
    a->from_spec = from;
    if (nu0_arg != NULL || bnu0_arg != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "%s: not with --from FILE.json:LABEL (the point is "
                       "the start)",
                       nu0_arg != NULL ? "--nu0" : "--branch-nu0");
  } else if ((rc = cli_require(ctx, nu0_arg,
                               "--nu0 X is required (the start)")) != CLI_OK ||
             (rc = cli_parse_nu(ctx, "--nu0", nu0_arg, &a->nu0)) != CLI_OK)
    return rc;
  if ((rc = cli_require(ctx, range_arg,
                        "--range A:B is required (the range "
                        "of --par KEY)")) != CLI_OK)
    return rc;
  if ((rc = cli_parse_interval(ctx, "--range", range_arg, 0, &a->q_min,
                               &a->q_max,
                               "expected A:B (the step is "
                               "adaptive: curve_ds ...)")) != CLI_OK)
    return rc;
  if ((rc = cli_check_par_range(ctx, a->key, a->q_min, a->q_max, range_arg)) !=
      CLI_OK)
    return rc;
  if (cylstab_params_get_number(&ctx->params, a->key, &a->q0, &diag) !=
      CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--par %s: %s", a->key, diag.message);
  if (a->from_spec != NULL && (rc = restart_point(ctx, a)) != CLI_OK)
    return rc;
  if (!(a->q0 >= a->q_min && a->q0 <= a->q_max))
    return cli_error(ctx, CLI_USAGE,
                     "--range %s: the start %s = %s (%s) lies outside",
                     range_arg, a->key, cli_n(a->q0).s,
                     a->from_spec != NULL ? "the point's"
                                          : "the parameter set's; --set "
                                            "KEY=V moves it");
  a->nu_min = ctx->params.curve_nu_min;
  a->nu_max = ctx->params.curve_nu_max;
  if (nu_range_arg != NULL &&
      ((rc = cli_parse_interval(ctx, "--nu-range", nu_range_arg, 1, &a->nu_min,
                                &a->nu_max, "expected A:B")) != CLI_OK ||
       (rc = cli_check_nu(ctx, "--nu-range", nu_range_arg, a->nu_min, 0)) !=
           CLI_OK))
    return rc;
  if (!(a->nu0 >= a->nu_min && a->nu0 <= a->nu_max))
    return cli_error(ctx, CLI_USAGE,
                     "%s %s lies outside the nu range "
                     "[%s, %s] (--nu-range)",
                     a->from_spec != NULL ? "the point's nu" : "--nu0",
                     a->from_spec != NULL ? cli_n(a->nu0).s : nu0_arg,
                     cli_n(a->nu_min).s, cli_n(a->nu_max).s);
  a->branch_nu0 = 1.0;
  if (a->from_spec != NULL) {
    /* the point is the start: no branch, no scan */
  } else if (a->kind == CYLSTAB_CURVE_HOPF) {
    if (from != NULL || bnu0_arg != NULL)
      return cli_error(ctx, CLI_USAGE,
                       "%s: only for the cycle curves (ns, "
                       "lpc, pd)",
                       from != NULL ? "--from" : "--branch-nu0");
  } else {
    if (from != NULL && strcmp(from, "sim") != 0 && strcmp(from, "hopf") != 0)
      return cli_error(ctx, CLI_USAGE, "--from '%s': accepted: sim, hopf",
                       from);
    a->from_hopf = from != NULL && strcmp(from, "hopf") == 0;
    if (bnu0_arg != NULL && (rc = cli_parse_nu(ctx, "--branch-nu0", bnu0_arg,
                                               &a->branch_nu0)) != CLI_OK)
      return rc;
    if (!(a->branch_nu0 >= a->nu_min && a->branch_nu0 <= a->nu_max))
      return cli_error(ctx, CLI_USAGE,
                       "--branch-nu0 %s lies outside the nu "
                       "range [%s, %s] (--nu-range)",
                       cli_n(a->branch_nu0).s, cli_n(a->nu_min).s,
                       cli_n(a->nu_max).s);
  }
  if (a->out_path != NULL && ctx->json && strcmp(a->out_path, "-") == 0)
    return cli_error(ctx, CLI_USAGE,
                     "--out -: standard output carries the "
                     "JSON object with --json (give a file)");
  /* the target before the curve (a long one takes a minute) */
  return a->out_path != NULL ? cli_check_out(ctx, a->out_path) : CLI_OK;
}

/* ---- the start -------------------------------------------------------- */

static int start_hopf(const cli_ctx *ctx, const curve_args *a,
                      const cylstab_model *model, cylstab_hopf_point *h,
                      char *note, size_t len) {
  char what[96];
  snprintf(what, sizeof what, "--nu-range %s:%s", cli_n(a->nu_min).s,
           cli_n(a->nu_max).s);
  int rc = cli_check_hopf_grid(ctx, what, a->nu_min, a->nu_max,
                               ctx->params.hopf_step);
  if (rc != CLI_OK)
    return rc;
  enum { MAX_H = 64 };
  cylstab_hopf_point *hp = calloc(MAX_H, sizeof *hp);
  if (hp == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory");
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  ho.p_tol = ctx->params.hopf_tol;
  size_t nf = 0;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_stability_hopf_model(model, a->nu_min, a->nu_max,
                                        ctx->params.hopf_step, &ho, hp, MAX_H,
                                        &nf, &diag);
  if (st != CYLSTAB_OK) {
    free(hp);
    return cli_lib_error(ctx, st, &diag);
  }
  size_t ns = nf < MAX_H ? nf : MAX_H, best = ns;
  for (size_t i = 0; i < ns; i++)
    if (best == ns || fabs(hp[i].p - a->nu0) < fabs(hp[best].p - a->nu0))
      best = i;
  if (best == ns) {
    free(hp);
    return cli_error(ctx, CLI_FAIL,
                     "no Hopf point of the trivial equilibrium for nu in "
                     "[%s, %s] at %s = %s: no Hopf curve to start",
                     cli_n(a->nu_min).s, cli_n(a->nu_max).s, a->key,
                     cli_n(a->q0).s);
  }
  *h = hp[best];
  free(hp);
  snprintf(note, len, "Hopf point nu = %s (omega %s, l1 %s) of %zu found",
           cli_n(h->p).s, cli_n(h->omega).s, cli_n(h->l1).s, nf);
  return CLI_OK;
}

static int pt_type_of(int kind) {
  return kind == CYLSTAB_CURVE_NS    ? CYLSTAB_PT_NS
         : kind == CYLSTAB_CURVE_LPC ? CYLSTAB_PT_LPC
                                     : CYLSTAB_PT_PD;
}

/* The branch `continue` computes, and its special point of the curve's
 * type nearest nu0 (located ones first). */
static int start_cycle(const cli_ctx *ctx, const curve_args *a,
                       cli_orbit_env *env, cylstab_branch *br,
                       const cylstab_cont_point **start, char *note,
                       size_t len) {
  int rc = cli_orbit_setup(ctx, a->branch_nu0, env);
  if (rc != CLI_OK)
    return rc;
  cylstab_orbit o;
  cylstab_hopf_point h;
  cli_start y0; /* the model's default start */
  cylstab_model_start_default((cylstab_model_kind)ctx->params.model, &y0.s);
  y0.option = NULL;
  rc = a->from_hopf ? cli_orbit_from_hopf(ctx, env, a->branch_nu0, a->nu_min,
                                          a->nu_max, &o, &h)
                    : cli_orbit_from_sim(ctx, env, a->branch_nu0, &y0, &o);
  if (rc != CLI_OK)
    return rc;
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(&ctx->params, a->nu_min, a->nu_max, &co);
  co.p_name = "nu";
  co.direction = 0;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_continue(env->s, &o, &co, br, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  int type = pt_type_of(a->kind);
  const cylstab_cont_point *best = NULL;
  size_t count = 0;
  for (size_t i = 0; i < br->n; i++) {
    const cylstab_cont_point *pt = &br->pts[i];
    if (pt->type != type)
      continue;
    count++;
    if (best == NULL || (pt->located && !best->located) ||
        (pt->located == best->located &&
         fabs(pt->orbit.p - a->nu0) < fabs(best->orbit.p - a->nu0)))
      best = pt;
  }
  if (best == NULL) {
    char ends[600] = "";
    for (int k = 0; k < 2; k++)
      if (br->end_status[k] < 0) {
        size_t l = strlen(ends);
        snprintf(ends + l, sizeof ends - l, "; branch %s: %s",
                 k == 0 ? "down" : "up", br->end_reason[k]);
      }
    return cli_error(ctx, CLI_FAIL,
                     "no %s point on the branch from --from %s at nu = %s "
                     "over nu in [%s, %s] (%zu points)%s: no %s curve to "
                     "start",
                     cylstab_curve_kind_name(a->kind),
                     a->from_hopf ? "hopf" : "sim", cli_n(a->branch_nu0).s,
                     cli_n(a->nu_min).s, cli_n(a->nu_max).s, br->n, ends,
                     cylstab_curve_kind_name(a->kind));
  }
  *start = best;
  snprintf(note, len, "%s point nu = %s (period %s%s%s) of %zu on the branch",
           cylstab_point_type_name(best->type), cli_n(best->orbit.p).s,
           cli_n(best->orbit.period).s,
           best->type == CYLSTAB_PT_NS ? ", angle " : "",
           best->type == CYLSTAB_PT_NS ? cli_n(best->angle).s : "", count);
  return CLI_OK;
}

/* ---- the run ---------------------------------------------------------- */

static int run_curve(const cli_ctx *ctx, cylstab_curve_run *run,
                     curve_result *r) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int show = cli_stderr_is_tty();
  size_t steps = 0;
  int st = CYLSTAB_OK;
  while (cylstab_curve_test(run) == CYLSTAB_NOT_CONVERGED) {
    if ((st = cylstab_curve_iterate(run, &diag)) != CYLSTAB_OK)
      break;
    if (show && ++steps % 5 == 0) {
      const cylstab_curve_point *pt = cylstab_curve_last(run);
      fprintf(stderr, "\rcylstab: curve: %zu steps, nu = %.6f, %s = %.6g  ",
              steps, pt->p, r->pm->key, pt->q);
    }
  }
  if (show)
    fputc('\n', stderr);
  if (st == CYLSTAB_OK)
    st = cylstab_curve_finish(run, &r->c, &diag);
  cylstab_curve_run_free(run);
  return st == CYLSTAB_OK ? CLI_OK : cli_lib_error(ctx, st, &diag);
}

static int curve_run(const cli_ctx *ctx, const curve_args *a, curve_result *r) {
  r->pm = malloc(sizeof *r->pm);
  if (r->pm == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory");
  if (ctx->params.aero == CYLSTAB_AERO_PRINTED && a->kind != CYLSTAB_CURVE_HOPF)
    return cli_error(ctx, CLI_USAGE,
                     "aero = printed has jumps at |beta| = 0.27 and 0.34: "
                     "shooting needs a C^1 right-hand side (use aero = "
                     "piecewise, the default, or linear)");
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_parmodel_init(&ctx->params, a->key, a->nu0, r->pm, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  cylstab_curve_problem pb;
  memset(&pb, 0, sizeof pb);
  cylstab_model_ode(&r->pm->model, a->nu0, &pb.ode);
  pb.ode.user = r->pm;
  pb.set_q = cylstab_parmodel_set_q;
  pb.q = a->q0;
  cylstab_curve_opts co;
  cylstab_curve_opts_from_params(&ctx->params, a->nu_min, a->nu_max, a->q_min,
                                 a->q_max, a->q0, &co);
  co.p_name = "nu";
  co.q_name = a->key;
  cylstab_curve_run *run = NULL;
  int rc = CLI_OK;
  if (a->from_spec != NULL) {
    const cli_restart *rs = &a->rs;
    snprintf(
        r->start_note, sizeof r->start_note,
        "%s point %s of %s at nu = %s, %s = %s (%s %s)", rs->type, rs->label,
        rs->file, cli_n(a->nu0).s, a->key, cli_n(a->q0).s,
        a->kind == CYLSTAB_CURVE_HOPF ? "omega" : "period",
        cli_n(a->kind == CYLSTAB_CURVE_HOPF ? rs->h.omega : rs->pt.orbit.period)
            .s);
    if (a->kind == CYLSTAB_CURVE_HOPF)
      st = cylstab_curve_hopf_set(&pb, &rs->h, &co, &run, &diag);
    else
      st = cylstab_curve_cycle_set(&pb, a->kind, &rs->pt, &co, &run, &diag);
  } else if (a->kind == CYLSTAB_CURVE_HOPF) {
    cylstab_hopf_point h;
    rc = start_hopf(ctx, a, &r->pm->model, &h, r->start_note,
                    sizeof r->start_note);
    if (rc != CLI_OK)
      return rc;
    st = cylstab_curve_hopf_set(&pb, &h, &co, &run, &diag);
  } else {
    cli_orbit_env env;
    memset(&env, 0, sizeof env);
    cylstab_branch br;
    memset(&br, 0, sizeof br);
    const cylstab_cont_point *start = NULL;
    rc = start_cycle(ctx, a, &env, &br, &start, r->start_note,
                     sizeof r->start_note);
    if (rc == CLI_OK)
      st = cylstab_curve_cycle_set(&pb, a->kind, start, &co, &run, &diag);
    cylstab_branch_free(&br);
    cli_orbit_teardown(&env);
    if (rc != CLI_OK)
      return rc;
  }
  if (st != CYLSTAB_OK)
    return cli_error(ctx, st == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL,
                     "the start (%s): %s", r->start_note, diag.message);
  return run_curve(ctx, run, r);
}

/* ---- output ------------------------------------------------------------ */

/* The label of a point in the CSV: a codimension-two point or fold. */
static const char *csv_label(const cylstab_curve_point *pt) {
  switch (pt->label) {
  case CYLSTAB_CL_REGULAR:
  case CYLSTAB_CL_START:
  case CYLSTAB_CL_EP:
  case CYLSTAB_CL_MX:
    return "";
  default:
    return cylstab_curve_label_name(pt->label);
  }
}

/* The NS angle printed: the argument of the critical multipliers, in
 * [0, pi], from the defining system's kappa = cos(angle). Where the pair
 * has turned real (|kappa| > 1, a neutral saddle mu, 1/mu: past an R1 or
 * R2, as the step end of one detected but not located is) the argument of
 * that real pair: 0 (kappa > 1) or pi (kappa < -1), never a NaN for a
 * point that has a kappa. Inside [-1, 1] the core's angle, bit for bit. */
static double ns_angle(const cylstab_curve_point *pt) {
  if (!isfinite(pt->kappa))
    return pt->angle;
  return acos(fmax(-1.0, fmin(1.0, pt->kappa)));
}

static void row(cli_csv *c, int kind, const cylstab_curve_point *pt) {
  cli_csv_num(c, pt->p);
  cli_csv_num(c, pt->q);
  if (kind == CYLSTAB_CURVE_HOPF) {
    cli_csv_num(c, pt->omega);
    cli_csv_num(c, pt->l1);
  } else {
    cli_csv_num(c, pt->orbit.period);
    if (kind == CYLSTAB_CURVE_NS)
      cli_csv_num(c, ns_angle(pt));
  }
}

static void header(FILE *f, int kind, const char *key) {
  fprintf(f, "nu,%s,%s,label\n", key,
          kind == CYLSTAB_CURVE_HOPF ? "omega,l1"
          : kind == CYLSTAB_CURVE_NS ? "period,angle"
                                     : "period");
}

static int write_csv(const cli_ctx *ctx, const curve_args *a,
                     const curve_result *r) {
  cli_out out;
  int rc = cli_out_open(ctx, a->out_path != NULL ? a->out_path : "-", &out);
  if (rc != CLI_OK)
    return rc;
  header(out.f, a->kind, a->key);
  cli_csv c;
  cli_csv_begin(&c, out.f);
  for (size_t i = 0; i < r->c.n; i++) {
    row(&c, a->kind, &r->c.pts[i]);
    cli_csv_str(&c, csv_label(&r->c.pts[i]));
    cli_csv_end(&c);
  }
  return cli_out_commit(ctx, &out);
}

static void add_values(cJSON *o, int kind, const char *key,
                       const cylstab_curve_point *pt) {
  cJSON_AddNumberToObject(o, "nu", pt->p);
  cJSON_AddNumberToObject(o, key, pt->q);
  if (kind == CYLSTAB_CURVE_HOPF) {
    cJSON_AddNumberToObject(o, "omega", pt->omega);
    cJSON_AddNumberToObject(o, "l1", pt->l1);
  } else {
    cJSON_AddNumberToObject(o, "period", pt->orbit.period);
    if (kind == CYLSTAB_CURVE_NS) {
      cJSON_AddNumberToObject(o, "angle", ns_angle(pt));
      cJSON_AddNumberToObject(o, "kappa", pt->kappa);
    }
  }
}

/* What a run needs to start at the point (--from FILE.json:LABEL): KEY
 * and its value, the speed, and the equilibrium (omega) on a Hopf curve,
 * the orbit's segment starts and period (NS: the angle) on a cycle curve. */
static void add_restart(cJSON *s, const curve_args *a,
                        const cylstab_curve_point *pt) {
  cJSON *rs = cJSON_AddObjectToObject(s, "restart");
  const cylstab_orbit *o = &pt->orbit;
  cJSON_AddStringToObject(rs, "par", a->key);
  cJSON_AddNumberToObject(rs, "value", pt->q);
  cJSON_AddNumberToObject(rs, "nu", pt->p);
  if (a->kind == CYLSTAB_CURVE_HOPF) {
    cJSON_AddNumberToObject(rs, "omega", pt->omega);
    cJSON *st = cJSON_AddArrayToObject(rs, "state");
    for (size_t k = 0; k < o->n; k++)
      cJSON_AddItemToArray(st, cJSON_CreateNumber(o->x[k]));
    return;
  }
  cJSON_AddNumberToObject(rs, "period", o->period);
  cJSON_AddNumberToObject(rs, "segments", (double)o->m);
  if (a->kind == CYLSTAB_CURVE_NS)
    cJSON_AddNumberToObject(rs, "angle", ns_angle(pt));
  cJSON *x = cJSON_AddArrayToObject(rs, "x");
  for (size_t k = 0; k < o->m * o->n; k++)
    cJSON_AddItemToArray(x, cJSON_CreateNumber(o->x[k]));
}

static cJSON *curve_json(const cli_ctx *ctx, const curve_args *a,
                         const curve_result *r) {
  const cylstab_curve *c = &r->c;
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "type", cylstab_curve_kind_name(a->kind));
  cJSON_AddStringToObject(j, "par", a->key);
  cJSON *nr = cJSON_AddArrayToObject(j, "nu_range");
  cJSON_AddItemToArray(nr, cJSON_CreateNumber(a->nu_min));
  cJSON_AddItemToArray(nr, cJSON_CreateNumber(a->nu_max));
  cJSON *qr = cJSON_AddArrayToObject(j, "range");
  cJSON_AddItemToArray(qr, cJSON_CreateNumber(a->q_min));
  cJSON_AddItemToArray(qr, cJSON_CreateNumber(a->q_max));
  cJSON_AddStringToObject(j, "start", r->start_note);
  if (a->out_path != NULL) {
    cJSON_AddStringToObject(j, "file", a->out_path);
    cJSON_AddNumberToObject(j, "rows", (double)c->n);
  }
  cJSON *pts = cJSON_AddArrayToObject(j, "points");
  cJSON *sp = cJSON_AddArrayToObject(j, "special_points");
  for (size_t i = 0; i < c->n; i++) {
    const cylstab_curve_point *pt = &c->pts[i];
    cJSON *o = cJSON_CreateObject();
    add_values(o, a->kind, a->key, pt);
    cJSON_AddItemToArray(pts, o);
    if (csv_label(pt)[0] == '\0')
      continue;
    cJSON *s = cJSON_CreateObject();
    char label[32];
    int k = 0;
    for (size_t j2 = 0; j2 <= i; j2++)
      k += c->pts[j2].label == pt->label;
    cli_restart_label(cylstab_curve_label_name(pt->label), k, label,
                      sizeof label);
    cJSON_AddStringToObject(s, "label", label);
    cJSON_AddStringToObject(s, "type", cylstab_curve_label_name(pt->label));
    cJSON_AddNumberToObject(s, "ordinal", k);
    add_values(s, a->kind, a->key, pt);
    cJSON_AddBoolToObject(s, "located", pt->located);
    if (!pt->located)
      cJSON_AddStringToObject(s, "note", pt->note);
    add_restart(s, a, pt);
    cJSON_AddItemToArray(sp, s);
  }
  cJSON *ends = cJSON_AddArrayToObject(j, "end");
  for (int k = 0; k < 2; k++) {
    if (c->end[k] == CYLSTAB_CURVE_END_NONE)
      continue;
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "direction", k == 0 ? "-" : "+");
    cJSON_AddStringToObject(e, "type", cylstab_curve_end_name(c->end[k]));
    cJSON_AddStringToObject(e, "reason", c->end_reason[k]);
    cJSON_AddItemToArray(ends, e);
  }
  cJSON_AddNumberToObject(j, "newton_iters", (double)c->newton_iters);
  cJSON_AddNumberToObject(j, "failed_steps", (double)c->failed_steps);
  cli_restart_add_params(j, &ctx->params);
  return j;
}

static int curve_print(const cli_ctx *ctx, const curve_args *a,
                       const curve_result *r) {
  cli_error(ctx, CLI_OK,
            "note: %s curve in (nu, %s) from the %s: %zu points, "
            "%ld Newton iterations",
            cylstab_curve_kind_name(a->kind), a->key, r->start_note, r->c.n,
            r->c.newton_iters);
  int rc = CLI_OK;
  if (a->out_path != NULL || !ctx->json)
    rc = write_csv(ctx, a, r);
  if (rc != CLI_OK)
    return rc;
  if (ctx->json)
    rc = cli_print_json(ctx, curve_json(ctx, a, r));
  for (int k = 0; k < 2 && rc == CLI_OK; k++) {
    if (r->c.end[k] == CYLSTAB_CURVE_END_FAILURE)
      rc =
          cli_error(ctx, CLI_FAIL, "direction %s: %s%s%s%s", k == 0 ? "-" : "+",
                    r->c.end_reason[k], a->out_path != NULL ? " (" : "",
                    a->out_path != NULL ? a->out_path : "",
                    a->out_path != NULL ? " written up to there)" : "");
    else if (r->c.end[k] != CYLSTAB_CURVE_END_NONE)
      cli_error(ctx, CLI_OK, "note: direction %s ended %s: %s",
                k == 0 ? "-" : "+", cylstab_curve_end_name(r->c.end[k]),
                r->c.end_reason[k]);
  }
  return rc;
}

int cli_cmd_curve(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "curve", argc);
  curve_args a;
  memset(&a, 0, sizeof a);
  curve_result r;
  memset(&r, 0, sizeof r);
  int rc = curve_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = curve_run(&ctx, &a, &r);
  if (rc == CLI_OK)
    rc = curve_print(&ctx, &a, &r);
  cylstab_curve_free(&r.c);
  free(r.pm);
  return cli_finish(&ctx, rc);
}
