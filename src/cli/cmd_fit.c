/* cylstab fit: the unmeasured parameters from observed regimes, band edges
 * and amplitudes (cylinder/fit.h). */
#include "cli.h"
#include "fit_driver.h"
#include "verbs.h"

#include "cylstab/cylinder/fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char *help =
    "usage: cylstab fit --target FILE [--params FILE] [--set K=V]... "
    "[--out BEST.ini]\n"
    "                   [--json] [--seed N] [--max-evals N] [--threads N] "
    "[--quick]\n"
    "                   [--no-profiles] [--global crs2|direct-l|mlsl] "
    "[--quiet]\n"
    "                   [--sample N]\n\n"
    "Fit the free parameters of a target file to what was observed; every "
    "other\nparameter comes from --params and --set. The target (INI; "
    "docs/fit.md):\n"
    "  [free]      KEY = LO:HI[:log|:linear]   a numeric parameter "
    "(default log scale\n"
    "              where LO > 0 and HI/LO >= 10)\n"
    "  [observed]  REGIME = NU | A:B           rest, yaw-only, "
    "constant-roll, beating,\n"
    "                                          irregular\n"
    "              edge.R1.R2 = NU             R1 turns into R2 as nu "
    "rises (neighbours)\n"
    "              roll_amp | yaw_amp = NU:RAD, roll_rate_amp | "
    "yaw_rate_amp = NU:1/S\n"
    "              mod_depth = NU:D            the roll envelope's depth, "
    "0 < D < 1\n"
    "  [weights]   KEY = W                     per observation (1)\n"
    "  [fit]       step 0.02, nu_scale 0.05, edge_tol 0.01, amp_tol 0.1, "
    "edge_search\n"
    "              0.5, edge_exact 0.1, sweep both|up\n"
    "Each key once; a bad file is refused naming its line (exit 2).\n\n"
    "A candidate is measured by the map's warm sweep up over the "
    "target's speeds\n(and down beside it: a regime seen on either "
    "counts), under the paper's rules:\na constant-roll or beating "
    "counts only with its roll frequency in the\npendulum band "
    "pendulum_lo-pendulum_hi w0 and a roll >= roll_amp_min (else it\n"
    "is the yaw's forced roll: yaw-only); rest is never yaw-only. An "
    "edge is the\nchange on the up sweep nearest its speed, located "
    "where it is a local\nbifurcation: constant-roll <-> beating at the "
    "Neimark-Sacker point of the\nbranch of periodic orbits (continued "
    "from the sweep's orbit, located by\nNewton to cont_locate_tol; on "
    "the default model the map's beating band\n2.55-2.63 lies between "
    "the NS points 2.5477, where the orbit loses\nstability, and "
    "2.6365, where it regains it), rest <-> yaw-only at the Hopf\npoint; "
    "yaw-only <-> constant-roll at the threshold roll_amp_min (or the "
    "band),\ninterpolated. misfit = sum of weight * residual^2.\n\n"
    "On the parameters scaled to [0, 1]: a global stage over 70 % of the "
    "evaluations\n(crs2: CRS2 on a Latin-hypercube population, seeded; "
    "direct-l, mlsl: NLopt's),\nSbplx from its 3 best distinct points, "
    "restarted when it stalls; then the\nprofiles: each parameter held at "
    "15 values, the others re-fitted (--quick:\nnot), and which "
    "parameters the observations determine. The same seed gives\nthe same "
    "result for any --threads.\n\n"
    "  --target FILE     the target (required)\n"
    "  --out FILE        the best set as a parameter file for --params\n"
    "  --seed N          the seed of the random numbers (default 1)\n"
    "  --max-evals N     evaluations of the fit (default 250 per free "
    "parameter; the\n"
    "                    profiles come on top)\n"
    "  --threads N       threads: the sweeps, the population, the "
    "polish, profiles\n"
    "  --quick           profiles as a one-at-a-time scan through the best "
    "set\n"
    "  --no-profiles     no profiles\n"
    "  --global G        crs2 (default), direct-l or mlsl\n"
    "  --sample N        instead of the fit: the best of N Latin-hypercube "
    "sets\n"
    "                    within the bounds (seeded), no profiles\n"
    "  --quiet           no progress on a terminal\n"
    "  --json            {best: {KEY: value}, misfit, reproduced, "
    "observations:\n"
    "                    [{key, nu, want, got, ok, residual, how, text}], "
    "unmet,\n"
    "                    evaluations, evaluations_failed, failed_first, "
    "seconds,\n"
    "                    profiles: [{key, verdict, lo, hi, pieces, points}], "
    "determined}\n";

/* The rest of the help (one string would pass the 4095 characters C
 * compilers must support). */
static const char *help_tail = CLI_COMMON_HELP
    "\nAn unmet observation at the best set: the first line says \"no set "
    "that\nreproduces ...: none found in N evaluations; closest: ...\", "
    "exit 0, reproduced\nfalse. No candidate evaluated: exit 1, no --out.\n";

typedef struct fit_args {
  const char *target, *out, *seed, *max_evals, *threads, *global, *sample;
  int quick, no_profiles, quiet;
  unsigned long n_sample;
  cylstab_fit_target t;
  cylstab_fit_opts o;
} fit_args;

static int parse_count(const cli_ctx *ctx, const char *name, const char *arg,
                       unsigned long lo, unsigned long hi, unsigned long *out) {
  char *end;
  if (arg[0] == '-' || arg[0] == '\0') {
    return cli_error(ctx, CLI_USAGE, "%s '%s': a whole number in [%lu, %lu]",
                     name, arg, lo, hi);
  }
  unsigned long v = strtoul(arg, &end, 10);
  if (*end != '\0' || v < lo || v > hi)
    return cli_error(ctx, CLI_USAGE, "%s '%s': a whole number in [%lu, %lu]",
                     name, arg, lo, hi);
  *out = v;
  return CLI_OK;
}

static int fit_parse(cli_ctx *ctx, int argc, char **argv, fit_args *a) {
  memset(a, 0, sizeof *a);
  cli_opt opts[] = {CLI_ARG("target", &a->target),
                    CLI_ARG("out", &a->out),
                    CLI_ARG("seed", &a->seed),
                    CLI_ARG("max-evals", &a->max_evals),
                    CLI_ARG("threads", &a->threads),
                    CLI_ARG("global", &a->global),
                    CLI_ARG("sample", &a->sample),
                    CLI_FLAG("quick", &a->quick),
                    CLI_FLAG("no-profiles", &a->no_profiles),
                    CLI_FLAG("quiet", &a->quiet),
                    CLI_OPTS_END};
  char full[8192];
  snprintf(full, sizeof full, "%s%s", help, help_tail);
  int rc = cli_parse_status(ctx, argc, argv, opts, full);
  if (rc != CLI_OK)
    return rc;
  if ((rc = cli_require(ctx, a->target, "--target FILE is required")) != CLI_OK)
    return rc;
  cli_note_input(ctx, "--target", a->target);
  cylstab_fit_opts_default(&a->o);
  unsigned long v;
  if (a->seed != NULL) {
    if ((rc = parse_count(ctx, "--seed", a->seed, 0, 4294967295ul, &v)) !=
        CLI_OK)
      return rc;
    a->o.seed = v;
  }
  if (a->max_evals != NULL) {
    if ((rc = parse_count(ctx, "--max-evals", a->max_evals, 2, 10000000ul,
                          &v)) != CLI_OK)
      return rc;
    a->o.max_evals = v;
  }
  if (a->threads != NULL) {
    if ((rc = parse_count(ctx, "--threads", a->threads, 1, 1024, &v)) != CLI_OK)
      return rc;
    a->o.threads = (int)v;
  }
  if (a->global != NULL &&
      cylstab_fit_global_parse(a->global, &a->o.global) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--global '%s': crs2, direct-l or mlsl",
                     a->global);
  if (a->quick && a->no_profiles)
    return cli_error(ctx, CLI_USAGE,
                     "--quick and --no-profiles exclude each "
                     "other");
  a->o.profiles = a->no_profiles ? 0 : a->quick ? 1 : 2;
  a->n_sample = 0;
  if (a->sample != NULL) {
    if ((rc = parse_count(ctx, "--sample", a->sample, 1, 10000000ul, &v)) !=
        CLI_OK)
      return rc;
    a->n_sample = v;
  }
  if (a->out != NULL && strcmp(a->out, "-") == 0 && ctx->json)
    return cli_error(ctx, CLI_USAGE,
                     "--out -: standard output carries the JSON object; "
                     "give a file");
  /* the target before the fit (minutes of work) */
  if (a->out != NULL && (rc = cli_check_out(ctx, a->out)) != CLI_OK)
    return rc;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_fit_target_load(&a->t, a->target, &ctx->params, &d);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &d);
  return CLI_OK;
}

/* Progress on a terminal: stage, evaluations, best misfit, time left. */
typedef struct progress_state {
  double t0, last;
  int stage;
  double stage_t0;
  size_t budget[3]; /* each stage's evaluations (cylstab_fit_stage_budgets;
                       all 0 for --sample) */
  double per_eval;  /* seconds per evaluation of the last stage seen */
} progress_state;

static double mono_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress(int stage, size_t done, size_t total, double best,
                     void *user) {
  progress_state *ps = user;
  double t = mono_s();
  if (stage != ps->stage) {
    ps->stage = stage;
    ps->stage_t0 = t;
  }
  if (t - ps->last < 0.25 && done < total)
    return;
  ps->last = t;
  static const char *const names[] = {"global", "polish", "profiles", "sample"};
  double el = t - ps->stage_t0;
  if (done > 0)
    ps->per_eval = el / (double)done;
  /* what is left of this stage and every later one (a stage may end
   * early: a misfit of 0 ends the fit) */
  double later = 0.0;
  for (int k = stage + 1; k >= 1 && k < 3; k++)
    later += (double)ps->budget[k];
  double left =
      ps->per_eval * ((double)(total > done ? total - done : 0) + later);
  fprintf(stderr,
          "\rcylstab: fit: %-8s %6zu/%-6zu evaluations  best misfit %-10.4g "
          " %5.0f s, ~%.0f s left in all ",
          names[stage & 3], done, total, best, t - ps->t0, left);
  if (done >= total)
    fprintf(stderr, "\n");
}

static void free_values(const fit_args *a, const cylstab_fit_result *r,
                        char *buf, size_t len) {
  buf[0] = '\0';
  size_t pos = 0;
  for (size_t i = 0; i < a->t.n_free && pos < len; i++)
    pos += (size_t)snprintf(buf + pos, len - pos, "%s%s = %s", i ? ", " : "",
                            a->t.free[i].key, cli_n(r->x[i]).s);
}

static void want_text(const cylstab_fit_obs *o, char *buf, size_t len) {
  if (o->kind == CYLSTAB_FIT_REGIME) {
    if (o->nu_a == o->nu_b)
      snprintf(buf, len, "%s", cylstab_regime_name(o->regime));
    else
      snprintf(buf, len, "%s over %s-%s", cylstab_regime_name(o->regime),
               cli_n(o->nu_a).s, cli_n(o->nu_b).s);
  } else if (o->kind == CYLSTAB_FIT_EDGE)
    snprintf(buf, len, "%s -> %s at %s", cylstab_regime_name(o->regime),
             cylstab_regime_name(o->regime_hi), cli_n(o->value).s);
  else
    snprintf(buf, len, "%s", cli_n(o->value).s);
}

/* "beating over 2.32-3 (got ...)" for the unmet line */
static void unmet_text(const fit_args *a, const cylstab_fit_result *r,
                       char *buf, size_t len) {
  buf[0] = '\0';
  size_t pos = 0;
  int first = 1;
  for (size_t k = 0; k < a->t.n_obs && pos + 1 < len; k++) {
    if (r->best.obs[k].ok)
      continue;
    const cylstab_fit_obs *o = &a->t.obs[k];
    char w[96];
    if (o->kind == CYLSTAB_FIT_REGIME)
      want_text(o, w, sizeof w);
    else if (o->kind == CYLSTAB_FIT_EDGE)
      snprintf(w, sizeof w, "%s at %s", o->key, cli_n(o->value).s);
    else
      snprintf(w, sizeof w, "%s = %s at %s", o->key, cli_n(o->value).s,
               cli_n(o->nu_a).s);
    if (o->kind == CYLSTAB_FIT_REGIME && o->nu_a == o->nu_b)
      snprintf(w + strlen(w), sizeof w - strlen(w), " at %s", cli_n(o->nu_a).s);
    pos +=
        (size_t)snprintf(buf + pos, len - pos, "%s%s", first ? "" : " and ", w);
    first = 0;
  }
}

static int write_best(const cli_ctx *ctx, const fit_args *a,
                      const cylstab_fit_result *r) {
  cylstab_params p;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_fit_params(&a->t, &ctx->params, r->x, &p, &d);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &d);
  cli_out out;
  int rc = cli_out_open(ctx, a->out, &out);
  if (rc != CLI_OK)
    return rc;
  char fv[512];
  free_values(a, r, fv, sizeof fv);
  fprintf(out.f, "# cylstab fit --target %s: %s\n# misfit %s, %s\n", a->target,
          fv, cli_n(cylstab_round15(r->best.misfit)).s,
          r->best.reproduced ? "every observation met"
                             : "not every observation met");
  const char *section = "";
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    const cylstab_param_info *info = cylstab_params_info(i);
    if (strcmp(info->section, section) != 0) {
      fprintf(out.f, "\n[%s]\n", info->section);
      section = info->section;
    }
    char buf[64];
    cylstab_params_format(&p, i, buf, sizeof buf);
    fprintf(out.f, "%s = %s\n", info->key, buf);
  }
  return cli_out_commit(ctx, &out);
}

static cJSON *fit_json(const cli_ctx *ctx, const fit_args *a,
                       const cylstab_fit_result *r) {
  (void)ctx;
  cJSON *j = cJSON_CreateObject();
  cJSON *best = cJSON_AddObjectToObject(j, "best");
  for (size_t i = 0; i < a->t.n_free; i++)
    cJSON_AddNumberToObject(best, a->t.free[i].key, r->x[i]);
  cJSON_AddNumberToObject(j, "misfit", r->best.misfit);
  cJSON_AddNumberToObject(j, "misfit_search", r->misfit_search);
  cJSON_AddBoolToObject(j, "reproduced", r->best.reproduced);
  cJSON *obs = cJSON_AddArrayToObject(j, "observations");
  cJSON *unmet = cJSON_AddArrayToObject(j, "unmet");
  for (size_t k = 0; k < a->t.n_obs; k++) {
    const cylstab_fit_obs *o = &a->t.obs[k];
    const cylstab_fit_got *g = &r->best.obs[k];
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "key", o->key);
    if (o->nu_a == o->nu_b)
      cJSON_AddNumberToObject(e, "nu", o->nu_a);
    else {
      cJSON *nu = cJSON_AddArrayToObject(e, "nu");
      cJSON_AddItemToArray(nu, cJSON_CreateNumber(o->nu_a));
      cJSON_AddItemToArray(nu, cJSON_CreateNumber(o->nu_b));
    }
    if (o->kind == CYLSTAB_FIT_REGIME)
      cJSON_AddStringToObject(e, "want", cylstab_regime_name(o->regime));
    else
      cJSON_AddNumberToObject(e, "want", o->value);
    if (o->kind == CYLSTAB_FIT_REGIME)
      cJSON_AddStringToObject(e, "got", g->text);
    else
      cJSON_AddNumberToObject(e, "got", g->got);
    cJSON_AddBoolToObject(e, "ok", g->ok);
    cJSON_AddNumberToObject(e, "residual", g->residual);
    if (o->kind == CYLSTAB_FIT_EDGE)
      cJSON_AddStringToObject(e, "how", cylstab_fit_how_name(g->how));
    cJSON_AddStringToObject(e, "text", g->text);
    cJSON_AddNumberToObject(e, "weight", o->weight);
    cJSON_AddItemToArray(obs, e);
    if (!g->ok)
      cJSON_AddItemToArray(unmet, cJSON_CreateString(o->key));
  }
  cJSON_AddNumberToObject(j, "evaluations", (double)r->evaluations);
  cJSON_AddNumberToObject(j, "evaluations_fit", (double)r->evaluations_fit);
  cJSON_AddNumberToObject(j, "evaluations_failed",
                          (double)r->evaluations_failed);
  if (r->evaluations_failed > 0)
    cJSON_AddStringToObject(j, "failed_first", r->failed_note);
  cJSON_AddNumberToObject(j, "seconds", r->seconds);
  cJSON_AddNumberToObject(j, "seconds_fit", r->seconds_fit);
  cJSON_AddNumberToObject(j, "seed", (double)a->o.seed);
  cJSON_AddNumberToObject(j, "threads", a->o.threads);
  if (a->n_sample > 0)
    cJSON_AddNumberToObject(j, "sample", (double)a->n_sample);
  else
    cJSON_AddStringToObject(j, "global", cylstab_fit_global_name(a->o.global));
  cJSON_AddStringToObject(j, "profiles_kind",
                          a->o.profiles == 2   ? "refitted"
                          : a->o.profiles == 1 ? "one-at-a-time"
                                               : "none");
  cJSON *pr = cJSON_AddArrayToObject(j, "profiles");
  cJSON *det = cJSON_AddArrayToObject(j, "determined");
  for (size_t i = 0; i < r->n_profiles; i++) {
    const cylstab_fit_profile *p = &r->profile[i];
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "key", p->key);
    cJSON_AddStringToObject(e, "verdict", cylstab_fit_verdict_name(p->verdict));
    cJSON_AddNumberToObject(e, "lo", p->lo);
    cJSON_AddNumberToObject(e, "hi", p->hi);
    double plo[CYLSTAB_FIT_MAX_PROFILE], phi[CYLSTAB_FIT_MAX_PROFILE];
    size_t np = cylstab_fit_profile_pieces(p, &a->t.free[i], plo, phi,
                                           CYLSTAB_FIT_MAX_PROFILE);
    cJSON *pc = cJSON_AddArrayToObject(e, "pieces");
    for (size_t k = 0; k < np && k < CYLSTAB_FIT_MAX_PROFILE; k++) {
      cJSON *ab = cJSON_CreateArray();
      cJSON_AddItemToArray(ab, cJSON_CreateNumber(plo[k]));
      cJSON_AddItemToArray(ab, cJSON_CreateNumber(phi[k]));
      cJSON_AddItemToArray(pc, ab);
    }
    cJSON *pts = cJSON_AddArrayToObject(e, "points");
    for (size_t k = 0; k < p->n; k++) {
      cJSON *q = cJSON_CreateObject();
      cJSON_AddNumberToObject(q, "value", p->value[k]);
      cJSON_AddNumberToObject(q, "misfit", p->misfit[k]);
      cJSON_AddBoolToObject(q, "consistent", p->consistent[k]);
      cJSON_AddItemToArray(pts, q);
    }
    cJSON_AddItemToArray(pr, e);
    if (p->verdict == CYLSTAB_FIT_DETERMINED)
      cJSON_AddItemToArray(det, cJSON_CreateString(p->key));
  }
  cJSON_AddBoolToObject(j, "improved_by_profile", r->improved_by_profile);
  return j;
}

/* Text output gives the misfit to 15 digits (a sum of squared residuals
 * 1.4^2 printed 1.960000000000001); the JSON keeps every digit. */
static void print_text(const fit_args *a, const cylstab_fit_result *r) {
  char fv[512], um[1024];
  free_values(a, r, fv, sizeof fv);
  if (!r->best.reproduced) {
    unmet_text(a, r, um, sizeof um);
    printf("no set that reproduces %s: none found in %zu evaluations; "
           "closest: %s (misfit %s)\n",
           um, r->evaluations, fv, cli_n(cylstab_round15(r->best.misfit)).s);
  }
  printf("best: %s\n", fv);
  printf("misfit: %s (%s)\n", cli_n(cylstab_round15(r->best.misfit)).s,
         r->best.reproduced ? "every observation met"
                            : "not every observation met");
  printf("observations:\n");
  for (size_t k = 0; k < a->t.n_obs; k++) {
    const cylstab_fit_obs *o = &a->t.obs[k];
    const cylstab_fit_got *g = &r->best.obs[k];
    char w[128];
    want_text(o, w, sizeof w);
    if (o->kind == CYLSTAB_FIT_AMP)
      printf("  %-4s %s at %s: want %s, got %s (residual %.3g)\n",
             g->ok ? "ok" : "NOT", o->key, cli_n(o->nu_a).s, w, g->text,
             g->residual);
    else if (o->kind == CYLSTAB_FIT_EDGE)
      printf("  %-4s %s: want %s, got %s (residual %.3g)\n",
             g->ok ? "ok" : "NOT", o->key, cli_n(o->value).s, g->text,
             g->residual);
    else if (o->nu_a == o->nu_b)
      printf("  %-4s %s at %s: got %s (residual %.3g)\n", g->ok ? "ok" : "NOT",
             o->key, cli_n(o->nu_a).s, g->text, g->residual);
    else
      printf("  %-4s %s over %s-%s: got %s (residual %.3g)\n",
             g->ok ? "ok" : "NOT", o->key, cli_n(o->nu_a).s, cli_n(o->nu_b).s,
             g->text, g->residual);
  }
  if (r->n_profiles > 0) {
    printf("profiles (%s; consistent = meets every observation the best "
           "set meets):\n",
           r->profiles == 2 ? "each value with the others re-fitted"
                            : "one at a time through the best set");
    for (size_t i = 0; i < r->n_profiles; i++) {
      const cylstab_fit_profile *p = &r->profile[i];
      printf("  %s: %s", p->key, cylstab_fit_verdict_name(p->verdict));
      double plo[CYLSTAB_FIT_MAX_PROFILE], phi[CYLSTAB_FIT_MAX_PROFILE];
      size_t np = cylstab_fit_profile_pieces(p, &a->t.free[i], plo, phi,
                                             CYLSTAB_FIT_MAX_PROFILE);
      if (p->verdict == CYLSTAB_FIT_NOT_PROFILED)
        printf(" (one at a time, the others held: consistent at least "
               "within %s .. %s; re-fitted profiles, without --quick, "
               "bound it)",
               cli_n(p->lo).s, cli_n(p->hi).s);
      else if (p->verdict == CYLSTAB_FIT_PIECES) {
        printf(":");
        for (size_t k = 0; k < np && k < CYLSTAB_FIT_MAX_PROFILE; k++)
          printf("%s %s .. %s", k ? "," : "", cli_n(plo[k]).s, cli_n(phi[k]).s);
      } else if (isfinite(p->lo))
        printf(", consistent within %s .. %s", cli_n(p->lo).s, cli_n(p->hi).s);
      printf("\n    ");
      for (size_t k = 0; k < p->n; k++)
        printf("%s%s:%.3g%s", k ? " " : "", cli_n(p->value[k]).s, p->misfit[k],
               p->consistent[k] ? "*" : "");
      printf("\n");
    }
    char det[256] = "", und[256] = "", unk[256] = "";
    for (size_t i = 0; i < r->n_profiles; i++) {
      const cylstab_fit_profile *p = &r->profile[i];
      char *dst = p->verdict == CYLSTAB_FIT_DETERMINED     ? det
                  : p->verdict == CYLSTAB_FIT_NOT_PROFILED ? unk
                                                           : und;
      size_t l = strlen(dst);
      snprintf(dst + l, 256 - l, "%s%s", l ? ", " : "", p->key);
    }
    if (unk[0] != '\0')
      printf("not profiled (one at a time cannot bound a range): %s; they do "
             "not determine (within the bounds): %s\n",
             unk, und[0] ? und : "none");
    else if (r->best.reproduced)
      printf("the observations determine: %s; they do not determine (within "
             "the bounds): %s\n",
             det[0] ? det : "none", und[0] ? und : "none");
    else
      printf("no set reproduces the target; the best compromise is "
             "determined in: %s; not in: %s\n",
             det[0] ? det : "none", und[0] ? und : "none");
    if (r->improved_by_profile)
      printf("(a profile point was better than the fit's best and "
             "replaced it)\n");
  }
  printf("evaluations: %zu (fit %zu, profiles %zu); time %.1f s (fit %.1f "
         "s, %.3g s per evaluation)\n",
         r->evaluations, r->evaluations_fit,
         r->evaluations - r->evaluations_fit, r->seconds, r->seconds_fit,
         r->evaluations_fit > 0 ? r->seconds_fit / (double)r->evaluations_fit
                                : 0.0);
  if (r->evaluations_failed > 0)
    printf("not evaluated: %zu of the %zu candidates (the first: %s)\n",
           r->evaluations_failed, r->evaluations, r->failed_note);
}

int cli_cmd_fit(int argc, char **argv) {
  const cli_fit_driver drv = {1, NULL, NULL, NULL};
  return cli_fit_main(argc, argv, &drv);
}

int cli_fit_main(int argc, char **argv, const cli_fit_driver *drv) {
  cli_ctx ctx;
  cli_init(&ctx, "fit", argc);
  fit_args a;
  int rc = fit_parse(&ctx, argc, argv, &a);
  /* every process of the job has read the arguments: go on only if all
   * took them (a file one of them cannot read) */
  if (drv->agree != NULL && !drv->agree(rc == CLI_OK, drv->user) &&
      rc == CLI_OK)
    rc = cli_error(&ctx, CLI_USAGE,
                   "another process of the job refused these arguments (a "
                   "file it cannot read?)");
  cylstab_fit_result *r = NULL;
  progress_state ps = {mono_s(), 0.0, -1, mono_s(), {0, 0, 0}, 0.0};
  if (rc == CLI_OK) {
    r = calloc(1, sizeof *r);
    if (r == NULL)
      rc = cli_error(&ctx, CLI_FAIL, "out of memory");
  }
  if (rc == CLI_OK) {
    a.o.dist = drv->dist;
    if (drv->root && !a.quiet && cli_stderr_is_tty()) {
      a.o.progress = progress;
      a.o.progress_user = &ps;
      if (a.n_sample == 0)
        cylstab_fit_stage_budgets(&a.t, &a.o, ps.budget);
    }
    a.o.cancel = cli_embed_cancel(); /* NULL in the tool: a signal kills */
    cylstab_diag d;
    cylstab_diag_clear(&d);
    int st = a.n_sample > 0 ? cylstab_fit_sample_opts(&a.t, &ctx.params,
                                                      a.n_sample, &a.o, r, &d)
                            : cylstab_fit_run(&a.t, &ctx.params, &a.o, r, &d);
    if (st != CYLSTAB_OK)
      rc = cli_lib_error(&ctx, st, &d);
  }
  /* the other processes of a job have the same result and write nothing */
  if (rc == CLI_OK && a.out != NULL && drv->root)
    rc = write_best(&ctx, &a, r);
  if (rc == CLI_OK && drv->root) {
    if (ctx.json)
      rc = cli_print_json(&ctx, fit_json(&ctx, &a, r));
    else
      print_text(&a, r);
  }
  free(r);
  return cli_finish(&ctx, rc);
}
