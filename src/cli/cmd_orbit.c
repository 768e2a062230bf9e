/* cylstab orbit: the periodic orbit(s) at one speed with their Floquet
 * multipliers: from a simulation, from the nearest Hopf point continued to
 * the speed, or from a stable orbit at another speed continued to it (so
 * that unstable orbits, which no simulation settles on, are found too). */
#include "cli.h"
#include "orbit_common.h"
#include "verbs.h"

#include "cylstab/core/continuation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab orbit (--nu X | --velocity V) [--from sim|hopf|branch] "
    "[--all]\n"
    "                     [--branch-nu0 Y] [--y0 LIST | --y0-euler LIST] "
    "[--json]\n"
    "                     [--params FILE] [--set K=V]...\n\n"
    "The periodic orbit at one speed, solved by multiple shooting "
    "(shoot_segments\n"
    "segments, Newton by KINSOL to newton_tol), with the Floquet multipliers "
    "of its\n"
    "monodromy matrix. Three starts:\n"
    "  --from sim        (default) integrate from y0 past the transient "
    "(orbit_transient),\n"
    "                    take the period between returns to a Poincare "
    "section\n"
    "                    (orbit_window, orbit_recur_tol): finds the stable "
    "orbit the\n"
    "                    motion settles on, and fails where there is none "
    "(beating:\n"
    "                    the attractor is a torus)\n"
    "  --from hopf       the Hopf point of the equilibrium nearest the speed "
    "(as\n"
    "                    `cylstab hopf` finds them on [min(0.05, X/2), "
    "max(5, 2X)]),\n"
    "                    its normal-form cycle continued by pseudo-arclength "
    "to the\n"
    "                    speed (as `cylstab continue --from hopf`)\n"
    "  --from branch     the stable orbit found by simulation at "
    "--branch-nu0 Y\n"
    "                    (default: the nearest speed X +- 0.05 k, k = 1 .. "
    "40, where a\n"
    "                    simulation finds a stable orbit), continued to the "
    "speed\n"
    "                    (as `cylstab continue --from sim --nu0 Y --range "
    "Y:X`)\n"
    "  --all             every start (sim, hopf, branch from below and from "
    "above the\n"
    "                    speed); each distinct orbit once, with the starts "
    "that\n"
    "                    found it\n"
    "  --branch-nu0 Y    the speed of the stable orbit --from branch starts "
    "from\n"
    "                    (only with --from branch, not with --all)\n"
    "  --nu X            dimensionless flow speed v/sqrt(g l), > 0\n"
    "  --velocity V      flow speed in m/s, > 0\n"
    "  --y0 LIST         initial state of the simulations (default: the "
    "model's\n"
    "                    default start, see `cylstab simulate --help`; not "
    "with\n"
    "                    --from hopf)\n"
    "  --y0-euler LIST   instead, the body's Euler angles and rates "
    "theta,theta',\n"
    "                    gamma,gamma',psi,psi', converted at the speed of "
    "each\n"
    "                    simulation (see `cylstab simulate --help`)\n"
    "  --json            JSON object with the keys nu, velocity_ms, period, "
    "period_s,\n"
    "                    yaw_amp, roll_amp, theta_mean, multipliers ([re, "
    "im] pairs),\n"
    "                    trivial_multiplier_error, mu_max (largest "
    "nontrivial |mu|),\n"
    "                    n_unstable, stable, residual, newton_iters, from, "
    "start_nu and the\n"
    "                    special points passed on the way "
    "(passed: [{type, nu}]);\n"
    "                    with --all {\"nu\", \"orbits\": [...], "
    "\"failed\": [{from, reason}]}\n" CLI_COMMON_HELP
    "\nPrinted: nu, the period in tau and in s, the yaw and roll "
    "amplitudes (half\npeak-to-peak of beta and gamma, rad), the mean pitch, "
    "the multipliers, "
    "|mu - 1| of the trivial one\nand the stability (all nontrivial |mu| <= "
    "1 + floquet_tol). Exit code 1 when no\norbit is found (the message says "
    "why: the simulation diverged or did not recur,\nthe branch turned back "
    "before the speed, Newton failed).\n";

/* the search for the stable orbit of --from branch */
#define BRANCH_SEARCH_STEP 0.05
#define BRANCH_SEARCH_MAX 40
/* two orbits are the same when period and amplitudes agree to this
 * (relative): far above newton_tol, far below the gap between branches */
#define SAME_ORBIT_TOL 1e-6

typedef struct found {
  cylstab_orbit o;
  char from[64];
  double start_nu;
  char passed[512]; /* special points on the way, "NS 2.5477, ..." */
  cJSON *passed_json;
} found;

/* Continue the branch through start to nu; the orbit at nu (an EP of the
 * branch) into *o, the special points passed into f. */
static int continue_to(const cli_ctx *ctx, cli_orbit_env *env,
                       const cylstab_orbit *start, double nu, found *f,
                       char *why, size_t why_len) {
  if (fabs(start->p - nu) <= 1e-12 * nu) {
    f->o = *start;
    return CLI_OK;
  }
  cylstab_cont_opts co;
  double a = fmin(start->p, nu), b = fmax(start->p, nu);
  cylstab_cont_opts_from_params(&ctx->params, a, b, &co);
  co.p_name = "nu";
  co.direction = nu > start->p ? 1 : -1;
  cylstab_branch br;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_continue(env->s, start, &co, &br, &d);
  int rc = CLI_FAIL;
  if (st != CYLSTAB_OK)
    snprintf(why, why_len, "continuation from nu = %.10g: %s", start->p,
             d.message);
  else {
    int k = co.direction > 0 ? 1 : 0;
    const cylstab_cont_point *last = br.n > 0 ? &br.pts[br.n - 1] : NULL;
    if (co.direction < 0)
      last = br.n > 0 ? &br.pts[0] : NULL;
    size_t pos = 0;
    f->passed[0] = '\0';
    f->passed_json = cJSON_CreateArray();
    for (size_t i = 0; i < br.n; i++) {
      const cylstab_cont_point *pt = &br.pts[i];
      if (pt->type == CYLSTAB_PT_REGULAR || pt->type == CYLSTAB_PT_START ||
          pt->type == CYLSTAB_PT_EP)
        continue;
      if (pos < sizeof f->passed)
        pos += (size_t)snprintf(f->passed + pos, sizeof f->passed - pos,
                                "%s%s %.6g", pos ? ", " : "",
                                cylstab_point_type_name(pt->type), pt->orbit.p);
      cJSON *o = cJSON_CreateObject();
      cJSON_AddStringToObject(o, "type", cylstab_point_type_name(pt->type));
      cJSON_AddNumberToObject(o, "nu", pt->orbit.p);
      cJSON_AddItemToArray(f->passed_json, o);
    }
    if (last != NULL && last->type == CYLSTAB_PT_EP &&
        fabs(last->orbit.p - nu) <= 1e-9 * nu) {
      f->o = last->orbit;
      rc = CLI_OK;
    } else
      snprintf(why, why_len,
               "the branch from nu = %.10g did not reach nu = %.10g (%s)",
               start->p, nu,
               br.end_reason[k][0] != '\0' ? br.end_reason[k]
               : last != NULL              ? "it ended elsewhere"
                                           : "no point");
  }
  cylstab_branch_free(&br);
  return rc;
}

/* A stable orbit from a simulation at nu0 (0: none, *o untouched). */
static int stable_from_sim(cli_orbit_env *env, double nu0,
                           const cli_start *start, cylstab_orbit *o) {
  cylstab_diag d;
  cylstab_diag_clear(&d);
  double y0[CYLSTAB_NSTATE];
  if (cylstab_model_start_state(&env->model, nu0, &start->s, y0) != CYLSTAB_OK)
    return 0;
  if (cylstab_periodic_guess_sim(env->s, nu0, y0, o, &d) != CYLSTAB_OK)
    return 0;
  if (cylstab_periodic_solve(env->s, o, &d) != CYLSTAB_OK)
    return 0;
  return o->stable;
}

/* --from branch: the start at nu0, or (nu0 <= 0) the nearest speed
 * nu + side * k * step with a stable orbit (side 0: both, below first). */
static int from_branch(const cli_ctx *ctx, cli_orbit_env *env, double nu,
                       double nu0, int side, const cli_start *y0, found *f,
                       char *why, size_t why_len) {
  cylstab_orbit *start = malloc(sizeof *start);
  if (start == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory");
  int ok = 0;
  if (nu0 > 0.0) {
    ok = stable_from_sim(env, nu0, y0, start);
    if (!ok)
      snprintf(why, why_len,
               "--branch-nu0 %g: no stable orbit found by simulation there",
               nu0);
  } else {
    for (int k = 1; k <= BRANCH_SEARCH_MAX && !ok; k++)
      for (int s = -1; s <= 1 && !ok; s += 2) {
        if (side != 0 && s != side)
          continue;
        /* at 15 digits: 2.6 + 0.2 is 2.8, not 2.8000000000000003 */
        double p =
            cylstab_round15(nu + (double)s * (double)k * BRANCH_SEARCH_STEP);
        if (p > 0.0 && stable_from_sim(env, p, y0, start)) {
          ok = 1;
          nu0 = p;
        }
      }
    if (!ok)
      snprintf(why, why_len,
               "no stable orbit found by simulation at nu %s %g +- %g k, k "
               "<= %d",
               side < 0   ? "below"
               : side > 0 ? "above"
                          : "around",
               nu, BRANCH_SEARCH_STEP, BRANCH_SEARCH_MAX);
  }
  int rc = CLI_FAIL;
  if (ok) {
    f->start_nu = nu0;
    rc = continue_to(ctx, env, start, nu, f, why, why_len);
  }
  free(start);
  return rc;
}

static int from_hopf(const cli_ctx *ctx, cli_orbit_env *env, double nu,
                     found *f, char *why, size_t why_len) {
  cylstab_orbit *start = malloc(sizeof *start);
  if (start == NULL)
    return cli_error(ctx, CLI_FAIL, "out of memory");
  cylstab_hopf_point h;
  double a = fmin(0.05, nu / 2.0), b = fmax(5.0, 2.0 * nu);
  int rc =
      cli_orbit_from_hopf_quiet(ctx, env, nu, a, b, start, &h, why, why_len);
  if (rc == CLI_OK) {
    f->start_nu = h.p;
    rc = continue_to(ctx, env, start, nu, f, why, why_len);
  }
  free(start);
  return rc;
}

static int from_sim(cli_orbit_env *env, double nu, const cli_start *start,
                    found *f, char *why, size_t why_len) {
  cylstab_diag d;
  cylstab_diag_clear(&d);
  double y0[CYLSTAB_NSTATE];
  int st = cylstab_model_start_state(&env->model, nu, &start->s, y0);
  if (st != CYLSTAB_OK) {
    snprintf(why, why_len, "%s: no state of the %s model at this speed (%s)",
             start->option != NULL ? start->option : "the default start",
             cylstab_model_kind_name(env->model.kind), cylstab_strerror(st));
    return start->option != NULL ? CLI_USAGE : CLI_FAIL;
  }
  st = cylstab_periodic_guess_sim(env->s, nu, y0, &f->o, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(env->s, &f->o, &d);
  if (st == CYLSTAB_OK)
    return CLI_OK;
  snprintf(why, why_len, "%s",
           st == CYLSTAB_DIVERGED ? "the simulation left the divergence bound"
                                  : d.message);
  return st == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL;
}

static int same_orbit(const cylstab_orbit *a, const cylstab_orbit *b) {
  if (fabs(a->period - b->period) > SAME_ORBIT_TOL * a->period)
    return 0;
  for (int k = 0; k < CYLSTAB_NSTATE; k++) {
    double ra = cli_orbit_amp(a, k), rb = cli_orbit_amp(b, k);
    if (fabs(ra - rb) > SAME_ORBIT_TOL * fmax(1e-3, fmax(ra, rb)))
      return 0;
  }
  return 1;
}

static void print_orbit(const cli_orbit_env *env, const found *f) {
  const cylstab_orbit *o = &f->o;
  printf("nu = %s\nperiod = %s tau = %s s\n", cli_n(o->p).s, cli_n(o->period).s,
         cli_n(o->period / env->model.derived.w0).s);
  printf("from: %s", f->from);
  if (f->start_nu > 0.0)
    printf(" (start at nu = %s%s%s)", cli_n(f->start_nu).s,
           f->passed[0] ? "; passed " : "", f->passed);
  printf("\n");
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
}

static cJSON *orbit_json(const cli_orbit_env *env, double velocity, found *f) {
  cJSON *j = cli_orbit_json(&env->model, &f->o);
  if (j == NULL)
    return NULL;
  cJSON_AddNumberToObject(j, "velocity_ms", velocity);
  cJSON_AddStringToObject(j, "from", f->from);
  if (f->start_nu > 0.0)
    cJSON_AddNumberToObject(j, "start_nu", f->start_nu);
  cJSON_AddItemToObject(j, "passed",
                        f->passed_json != NULL ? f->passed_json
                                               : cJSON_CreateArray());
  f->passed_json = NULL;
  return j;
}

typedef struct orbit_args {
  cylstab_speed speed;
  cli_start start;
  const char *from;
  double branch_nu0;
  int all;
  int velocity_given;
} orbit_args;

static int orbit_parse(cli_ctx *ctx, int argc, char **argv, orbit_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *y0_arg = NULL, *bnu0_arg = NULL,
             *euler_arg = NULL;
  a->from = "sim";
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),           CLI_ARG("velocity", &vel_arg),
      CLI_ARG("from", &a->from),        CLI_ARG("y0", &y0_arg),
      CLI_ARG("y0-euler", &euler_arg),  CLI_FLAG("all", &a->all),
      CLI_ARG("branch-nu0", &bnu0_arg), CLI_OPTS_END,
  };
  int rc = CLI_OK;
  /* --from is checked before the parameters are loaded */
  if (cli_parse_options(ctx, argc, argv, opts, help, &rc))
    return rc == CLI_OK ? CLI_STOP : rc;
  if (strcmp(a->from, "sim") != 0 && strcmp(a->from, "hopf") != 0 &&
      strcmp(a->from, "branch") != 0)
    return cli_error(ctx, CLI_USAGE, "--from '%s': accepted: sim, hopf, branch",
                     a->from);
  if ((rc = cli_load_params(ctx)) != CLI_OK)
    return rc;
  if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &a->speed, NULL)) !=
      CLI_OK)
    return rc;
  a->velocity_given = vel_arg != NULL;
  a->branch_nu0 = 0.0;
  if (bnu0_arg != NULL && (rc = cli_parse_nu(ctx, "--branch-nu0", bnu0_arg,
                                             &a->branch_nu0)) != CLI_OK)
    return rc;
  /* the options of the starts that are not run (--all searches the
   * branches from below and from above the speed) */
  if (bnu0_arg != NULL && (a->all || strcmp(a->from, "branch") != 0))
    return cli_error(ctx, CLI_USAGE,
                     "--branch-nu0: only with --from branch (the speed that "
                     "start continues from), not with --all");
  if ((y0_arg != NULL || euler_arg != NULL) && !a->all &&
      strcmp(a->from, "hopf") == 0)
    return cli_error(ctx, CLI_USAGE,
                     "%s: not with --from hopf (the start of the "
                     "simulations of --from sim and branch)",
                     y0_arg != NULL ? "--y0" : "--y0-euler");
  return cli_parse_start(ctx, y0_arg, euler_arg, &a->start);
}

#define MAX_STARTS 4

typedef struct orbit_result {
  cli_orbit_env env;
  size_t n;
  found f[MAX_STARTS];
  int ok[MAX_STARTS]; /* 0 failed, 1 found, 2 the same as an earlier one */
  char why[MAX_STARTS][600];
  size_t n_distinct;
} orbit_result;

static void orbit_result_free(orbit_result *r) {
  for (size_t i = 0; i < MAX_STARTS; i++)
    cJSON_Delete(r->f[i].passed_json);
  cli_orbit_teardown(&r->env);
}

static int orbit_run(const cli_ctx *ctx, const orbit_args *a, orbit_result *r) {
  double nu = a->speed.nu;
  int rc = cli_orbit_setup(ctx, nu, &r->env);
  if (rc != CLI_OK)
    return rc;
  /* the starts: one, or with --all every one */
  const char *starts[MAX_STARTS] = {a->from, NULL, NULL, NULL};
  r->n = 1;
  if (a->all) {
    starts[0] = "sim";
    starts[1] = "hopf";
    starts[2] = "branch-below";
    starts[3] = "branch-above";
    r->n = MAX_STARTS;
  }
  for (size_t i = 0; i < r->n; i++) {
    found *f = &r->f[i];
    snprintf(f->from, sizeof f->from, "%s", starts[i]);
    char *why = r->why[i];
    size_t wl = sizeof r->why[i];
    why[0] = '\0';
    if (strcmp(starts[i], "sim") == 0)
      rc = from_sim(&r->env, nu, &a->start, f, why, wl);
    else if (strcmp(starts[i], "hopf") == 0)
      rc = from_hopf(ctx, &r->env, nu, f, why, wl);
    else
      rc = from_branch(ctx, &r->env, nu, a->all ? 0.0 : a->branch_nu0,
                       strcmp(starts[i], "branch-below") == 0   ? -1
                       : strcmp(starts[i], "branch-above") == 0 ? 1
                                                                : 0,
                       &a->start, f, why, wl);
    r->ok[i] = rc == CLI_OK;
    if (!a->all && rc == CLI_FAIL && strcmp(a->from, "sim") == 0) {
      /* no stable orbit to settle on here (beating, a transient): the
       * orbit continued from a speed where one is stable */
      char speed_opt[64], rest[128], cmd[1024];
      cli_speed_option(ctx, &a->speed, a->velocity_given, speed_opt,
                       sizeof speed_opt);
      snprintf(rest, sizeof rest, "%s --from branch", speed_opt);
      cli_followup(ctx, "orbit", rest, cmd, sizeof cmd);
      return cli_error(ctx, rc,
                       "--from sim at nu = %s: %s; the simulation settles on "
                       "an orbit only where one is stable: --from branch "
                       "continues the orbit from the nearest speed with a "
                       "stable one (`%s`), --all tries every start",
                       cli_n(nu).s, why, cmd);
    }
    if (!a->all && rc != CLI_OK)
      return cli_error(ctx, rc, "--from %s at nu = %s: %s", a->from,
                       cli_n(nu).s, why);
  }
  /* distinct orbits, each with the starts that found it */
  r->n_distinct = 0;
  for (size_t i = 0; i < r->n; i++) {
    if (!r->ok[i])
      continue;
    for (size_t k = 0; k < i; k++)
      if (r->ok[k] == 1 && same_orbit(&r->f[k].o, &r->f[i].o)) {
        size_t len = strlen(r->f[k].from);
        snprintf(r->f[k].from + len, sizeof r->f[k].from - len, ",%s",
                 r->f[i].from);
        r->ok[i] = 2;
        break;
      }
    if (r->ok[i] == 1)
      r->n_distinct++;
  }
  if (r->n_distinct == 0)
    return cli_error(ctx, CLI_FAIL, "no orbit at nu = %s from any start",
                     cli_n(nu).s);
  return CLI_OK;
}

static int orbit_print(const cli_ctx *ctx, const orbit_args *a,
                       orbit_result *r) {
  double v = a->speed.velocity;
  if (!a->all) {
    if (ctx->json)
      return cli_print_json(ctx, orbit_json(&r->env, v, &r->f[0]));
    print_orbit(&r->env, &r->f[0]);
    return CLI_OK;
  }
  if (ctx->json) {
    cJSON *j = cJSON_CreateObject();
    if (j == NULL)
      return cli_print_json(ctx, NULL);
    cJSON_AddNumberToObject(j, "nu", a->speed.nu);
    cJSON_AddNumberToObject(j, "velocity_ms", v);
    cJSON *arr = cJSON_AddArrayToObject(j, "orbits");
    cJSON *bad = cJSON_AddArrayToObject(j, "failed");
    for (size_t i = 0; i < r->n; i++) {
      if (r->ok[i] == 1)
        cJSON_AddItemToArray(arr, orbit_json(&r->env, v, &r->f[i]));
      else if (r->ok[i] == 0) {
        cJSON *b = cJSON_CreateObject();
        cJSON_AddStringToObject(b, "from", r->f[i].from);
        cJSON_AddStringToObject(b, "reason", r->why[i]);
        cJSON_AddItemToArray(bad, b);
      }
    }
    return cli_print_json(ctx, j);
  }
  printf("%zu distinct orbit%s at nu = %s\n", r->n_distinct,
         r->n_distinct == 1 ? "" : "s", cli_n(a->speed.nu).s);
  size_t c = 0;
  for (size_t i = 0; i < r->n; i++)
    if (r->ok[i] == 1) {
      printf("\norbit %zu:\n", ++c);
      print_orbit(&r->env, &r->f[i]);
    }
  for (size_t i = 0; i < r->n; i++)
    if (r->ok[i] == 0)
      printf("\nfrom %s: none (%s)\n", r->f[i].from, r->why[i]);
  return CLI_OK;
}

int cli_cmd_orbit(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "orbit", argc);
  orbit_args a;
  memset(&a, 0, sizeof a);
  orbit_result *r = calloc(1, sizeof *r);
  int rc = r == NULL ? cli_error(&ctx, CLI_FAIL, "out of memory") : CLI_OK;
  if (rc == CLI_OK)
    rc = orbit_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = orbit_run(&ctx, &a, r);
  if (rc == CLI_OK)
    rc = orbit_print(&ctx, &a, r);
  if (r != NULL)
    orbit_result_free(r);
  free(r);
  return cli_finish(&ctx, rc);
}
