/* cylstab regime: the settled motion at one speed, as the map computes it,
 * with its amplitudes in rad, degrees and body rates, frequencies, the
 * validity flag, optionally its periodic orbit, and a plain verdict. */
#include "cli.h"
#include "orbit_common.h"
#include "verbs.h"

#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/rates.h"
#include "cylstab/cylinder/stability.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab regime (--nu X | --velocity V) [--sweep-from A] "
    "[--sweep-step S]\n"
    "                      [--floquet] [--rate-span T] [--json] [--params "
    "FILE] [--set K=V]...\n\n"
    "What the load does at one speed: the settled motion as `cylstab map` "
    "computes\n"
    "it (fixed-step integration window by window until two windows agree, "
    "docs/model.md\n"
    "section 7), from the default start (beta = 0.01; model = large: psi = "
    "0.01, all\n"
    "rates zero, see `cylstab simulate --help`), or with --sweep-from "
    "A at the\n"
    "end of a warm-started sweep from nu = A to the speed (the branch a "
    "slowly\n"
    "changing tunnel speed follows). Then, from the settled state, T "
    "seconds of the\n"
    "motion (CVODE, sampled every 0.017 s as the paper's GY-521) give the "
    "body-axis\n"
    "rates wx (roll rate) and wy (yaw rate): the amplitude and frequency of "
    "the\n"
    "dominant spectral line of each (the estimator `cylstab record` applies "
    "to a\n"
    "measured record) and the largest |w|.\n\n"
    "Printed: regime; roll and yaw amplitudes (half peak-to-peak of gamma, "
    "beta) in\n"
    "rad and degrees; roll-rate and yaw-rate amplitudes in 1/s; roll and "
    "yaw\n"
    "frequencies in Hz and as omega/w0 (the roll frequency beside the "
    "verdict, with\n"
    "whether it lies in the pendulum band pendulum_lo-pendulum_hi (0.8-1.25 "
    "w0)\nwhere the paper's "
    "roll\n"
    "regimes live); modulation depth and period (s) for beating; the "
    "validity flag\n"
    "(0: every angle within valid_angle, 1: past it, 2: past "
    "valid_angle_max) and\n"
    "the largest angle that sets it; the settle time; the equilibrium's "
    "verdict in\n"
    "one line (`cylstab stability` says more); a plain verdict.\n\n"
    "  --nu X            dimensionless flow speed v/sqrt(g l), > 0\n"
    "  --velocity V      flow speed in m/s, > 0 (the nu it becomes is "
    "printed, and\n"
    "                    the nu of the paper's scale v/3.114 m/s)\n"
    "  --sweep-from A    start a warm sweep at nu = A (> 0) and follow it "
    "to the speed\n"
    "  --sweep-step S    its step in nu (default 0.01, as `make map`; only "
    "with\n"
    "                    --sweep-from)\n"
    "  --floquet         the periodic orbit and its multipliers: for a "
    "periodic\n"
    "                    verdict the orbit the motion settled on; for "
    "beating the\n"
    "                    unstable orbit inside the torus (Newton from the "
    "settled\n"
    "                    state with the roll period) and the angle of its "
    "unstable\n"
    "                    complex pair (Neimark-Sacker)\n"
    "  --rate-span T     seconds of motion for the rates (default 120; at "
    "least\n"
    "                    3 modulation periods for beating)\n"
    "  --json            one JSON object: nu, velocity_ms, regime, roll_amp, "
    "yaw_amp,\n"
    "                    roll_amp_deg, yaw_amp_deg, roll_rate_amp, "
    "yaw_rate_amp,\n"
    "                    roll_rate_peak, yaw_rate_peak, roll_freq_hz, "
    "yaw_freq_hz,\n"
    "                    roll_freq (omega/w0), pendulum_band, mod_depth, "
    "mod_period_s,\n"
    "                    valid, max_angle, settle_tau, orbit ({period, "
    "period_s,\n"
    "                    mu_max, stable, n_unstable, ns_angle} or null), "
    "equilibrium_stable,\n"
    "                    equilibrium, verdict; with --velocity also "
    "nu_paper_scale,\n"
    "                    speed_scale and other_scale ({speed_scale, nu, "
    "regime}: the\n"
    "                    regime at the other scale's nu, which the verdict "
    "names when\n"
    "                    it differs)\n" CLI_COMMON_HELP
    "\nExit code 1 when the integration fails (not for a motion that "
    "diverges or\ndoes not settle: those are verdicts).\n";

#define PI 3.14159265358979323846
#define RAD2DEG (180.0 / PI)
/* sample interval of the rates: the paper's GY-521 read-out */
#define RATE_DT 0.017

typedef struct orbit_result {
  int found;
  double period, mu_max, ns_angle;
  int stable;
  size_t n_unstable;
  char note[160];
} orbit_result;

/* The orbit of --floquet: the map's cross-check for a periodic verdict;
 * for beating the orbit inside the torus from the final state. */
static void find_orbit(const cli_ctx *ctx, double nu,
                       const cylstab_map_point *pt, orbit_result *r) {
  memset(r, 0, sizeof *r);
  r->ns_angle = NAN;
  if (cylstab_regime_is_periodic(pt->c.regime)) {
    if (pt->floquet == 1) {
      r->found = 1;
      r->period = pt->orbit_period;
      r->mu_max = pt->mu_max;
      r->stable = pt->n_unstable == 0;
      r->n_unstable = pt->n_unstable;
    } else
      snprintf(r->note, sizeof r->note, "no orbit found (%s)",
               pt->floquet_note);
    return;
  }
  if (pt->c.regime != CYLSTAB_REGIME_BEATING) {
    snprintf(r->note, sizeof r->note, "no orbit looked for: the motion is %s",
             cylstab_regime_name(pt->c.regime));
    return;
  }
  cli_orbit_env env;
  if (cli_orbit_setup(ctx, nu, &env) != CLI_OK) {
    snprintf(r->note, sizeof r->note,
             "the shooting solver could not be set "
             "up");
    return;
  }
  cylstab_orbit *o = malloc(sizeof *o);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = o == NULL ? CYLSTAB_ERR_NOMEM : CYLSTAB_OK;
  double period = 1.0 / pt->c.stats.roll_freq;
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_guess_point(env.s, nu, pt->y_end, period, o, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(env.s, o, &d);
  if (st == CYLSTAB_OK) {
    r->found = 1;
    r->period = o->period;
    r->mu_max = cylstab_orbit_max_nontrivial(o);
    r->stable = o->stable;
    r->n_unstable = o->n_unstable;
    for (size_t k = 0; k < o->n; k++)
      if (k != o->trivial && o->mult_im[k] > 0.0 &&
          hypot(o->mult_re[k], o->mult_im[k]) > 1.0 + env.popts.floquet_tol) {
        r->ns_angle = atan2(o->mult_im[k], o->mult_re[k]);
        break;
      }
  } else
    snprintf(r->note, sizeof r->note,
             "no orbit inside the torus from the settled state: %.100s",
             d.message);
  free(o);
  cli_orbit_teardown(&env);
}

/* The equilibrium's verdict in one line. */
static int equilibrium_line(const cli_ctx *ctx, const cylstab_model *m,
                            double nu, const char *speed_opt, int *stable,
                            char *buf, size_t len) {
  cylstab_eigen_work *w = NULL;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_eigen_work_create(CYLSTAB_NSTATE, &w, &d);
  cylstab_stability_report *r = malloc(sizeof *r);
  if (st == CYLSTAB_OK && r == NULL)
    st = CYLSTAB_ERR_NOMEM;
  double x[CYLSTAB_NSTATE];
  cylstab_model_trivial_state(m, nu, x);
  if (st == CYLSTAB_OK)
    st =
        cylstab_stability_model(m, nu, x, ctx->params.routh_zero_tol, w, r, &d);
  if (st == CYLSTAB_OK) {
    *stable = r->n_unstable == 0;
    size_t pos =
        (size_t)snprintf(buf, len, "the equilibrium (gamma = beta = 0) is %s",
                         *stable ? "stable" : "unstable");
    const char *sep = ": ";
    for (int i = 0; i < CYLSTAB_NSTATE && pos < len; i++)
      if (r->wr[i] > 0.0 && r->wi[i] >= 0.0) {
        pos += (size_t)snprintf(buf + pos, len - pos,
                                "%sthe %s pair grows (Re lambda = %.3g)", sep,
                                cylstab_mode_name(r->mode[i]), r->wr[i]);
        sep = ", ";
      }
    char cmd[1024];
    cli_followup(ctx, "stability", speed_opt, cmd, sizeof cmd);
    if (pos < len)
      snprintf(buf + pos, len - pos, " (details: `%s`)", cmd);
  }
  free(r);
  cylstab_eigen_work_free(w);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &d);
  return CLI_OK;
}

typedef struct regime_args {
  cylstab_speed speed;
  int velocity_given;
  double nu_from, step, span; /* span: seconds of motion for the rates */
  int floquet;
} regime_args;

typedef struct regime_result {
  double w0;
  cylstab_map_point pt;
  cylstab_rate_lines rl;
  orbit_result orb;
  char eq[2048];
  int eq_stable;
  /* a speed given in m/s: the regime at the nu of the other speed scale
   * (--speed-scale), which the verdict names when it differs */
  int have_other;
  double other_nu;
  cylstab_regime other_regime;
} regime_result;

static int regime_parse(cli_ctx *ctx, int argc, char **argv, regime_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *from_arg = NULL,
             *step_arg = NULL, *span_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("sweep-from", &from_arg),
      CLI_ARG("sweep-step", &step_arg),
      CLI_ARG("rate-span", &span_arg),
      CLI_FLAG("floquet", &a->floquet),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &a->speed, NULL)) !=
      CLI_OK)
    return rc;
  a->velocity_given = vel_arg != NULL;
  a->nu_from = 0.0;
  a->step = 0.01;
  a->span = 120.0;
  if (from_arg != NULL &&
      (rc = cli_parse_nu(ctx, "--sweep-from", from_arg, &a->nu_from)) != CLI_OK)
    return rc;
  if (step_arg != NULL && from_arg == NULL)
    return cli_error(ctx, CLI_USAGE,
                     "--sweep-step: only with --sweep-from (the step of its "
                     "sweep)");
  if (step_arg != NULL &&
      (rc = cli_parse_positive(ctx, "--sweep-step", step_arg, &a->step)) !=
          CLI_OK)
    return rc;
  if (from_arg != NULL && ceil(fabs(a->speed.nu - a->nu_from) / a->step) >
                              (double)ctx->params.map_max_rows)
    return cli_error(ctx, CLI_USAGE,
                     "--sweep-from %s --sweep-step %s: %.3g speeds, more "
                     "than map_max_rows = %ld",
                     from_arg, step_arg != NULL ? step_arg : "0.01",
                     ceil(fabs(a->speed.nu - a->nu_from) / a->step),
                     ctx->params.map_max_rows);
  if (span_arg != NULL && (rc = cli_parse_positive(ctx, "--rate-span", span_arg,
                                                   &a->span)) != CLI_OK)
    return rc;
  if (a->span > 1e5)
    return cli_error(ctx, CLI_USAGE, "--rate-span %s: at most 1e5 s", span_arg);
  if (ceil(a->span / RATE_DT) + 1.0 > (double)ctx->params.series_max_rows)
    return cli_error(ctx, CLI_USAGE,
                     "--rate-span %s: %.3g samples of %g s, more than "
                     "series_max_rows = %ld",
                     span_arg != NULL ? span_arg : "120 (the default)",
                     ceil(a->span / RATE_DT) + 1.0, RATE_DT,
                     ctx->params.series_max_rows);
  if (ctx->params.aero == CYLSTAB_AERO_PRINTED && a->floquet)
    return cli_error(ctx, CLI_USAGE,
                     "--floquet needs a C^1 right-hand side: aero = printed "
                     "has jumps (use piecewise or linear)");
  return CLI_OK;
}

/* The settled motion (cylstab_map_speed), then from its final state the
 * rates, the orbit (--floquet) and the equilibrium's one-line verdict. */
static int regime_run(const cli_ctx *ctx, const regime_args *a,
                      regime_result *r) {
  cylstab_model model;
  int rc = cli_model_init(ctx, &model);
  if (rc != CLI_OK)
    return rc;
  double nu = a->speed.nu;
  r->w0 = model.derived.w0;
  cylstab_map_opts mo;
  cylstab_map_opts_from_params(&ctx->params, &mo);
  mo.nu_step = a->step;
  mo.floquet = a->floquet;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_map_speed(&model, &mo, nu, a->nu_from, &r->pt, &diag);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &diag);
  const cylstab_classification *c = &r->pt.c;
  const cylstab_window_stats *ws = &c->stats;
  int beating = c->regime == CYLSTAB_REGIME_BEATING;
  double mod_period_s =
      beating && ws->mod_period > 0.0 ? ws->mod_period / r->w0 : NAN;
  double span = a->span;
  if (beating && isfinite(mod_period_s) && span < 3.0 * mod_period_s)
    span = 3.0 * mod_period_s;
  memset(&r->rl, 0, sizeof r->rl);
  r->rl.roll_rate_amp = r->rl.yaw_rate_amp = NAN;
  r->rl.roll_rate_peak = r->rl.yaw_rate_peak = NAN;
  if (c->regime != CYLSTAB_REGIME_DIVERGED) {
    cylstab_integrate_opts io;
    cylstab_integrate_opts_from_params(&ctx->params, &io);
    size_t n = (size_t)ceil(span / RATE_DT) + 1;
    cylstab_trajectory tr;
    memset(&tr, 0, sizeof tr);
    st = cylstab_trajectory_sample(&model, nu, r->pt.y_end, n, RATE_DT, &io,
                                   &tr, &diag);
    cylstab_spectrum_opts so;
    cylstab_spectrum_opts_default(&so);
    if (st == CYLSTAB_OK)
      st = cylstab_rate_lines_of(tr.w, tr.n, tr.dt_s, &so, &r->rl, &diag);
    cylstab_trajectory_free(&tr);
    if (st != CYLSTAB_OK)
      return cli_lib_error(ctx, st, &diag);
  }
  memset(&r->orb, 0, sizeof r->orb);
  if (a->floquet)
    find_orbit(ctx, nu, &r->pt, &r->orb);
  r->have_other = 0;
  if (a->velocity_given) {
    double other;
    (void)cli_v_scale(ctx, &other);
    r->other_nu = a->speed.velocity / other;
    cylstab_map_opts mo2 = mo;
    mo2.floquet = 0;
    cylstab_map_point *op = malloc(sizeof *op);
    if (op == NULL)
      return cli_error(ctx, CLI_FAIL, "out of memory");
    st = cylstab_map_speed(&model, &mo2, r->other_nu, a->nu_from, op, &diag);
    if (st == CYLSTAB_OK) {
      r->have_other = 1;
      r->other_regime = op->c.regime;
    }
    free(op);
    if (st != CYLSTAB_OK)
      return cli_lib_error(ctx, st, &diag);
  }
  char speed_opt[64];
  cli_speed_option(ctx, &a->speed, a->velocity_given, speed_opt,
                   sizeof speed_opt);
  return equilibrium_line(ctx, &model, nu, speed_opt, &r->eq_stable, r->eq,
                          sizeof r->eq);
}

/* The figures both outputs print, derived from the result. */
typedef struct regime_figures {
  int beating, real, band;
  double mod_period_s, roll_hz, yaw_hz, roll_rel;
  double band_lo, band_hi; /* the pendulum band (docs/model.md section 7) */
} regime_figures;

static regime_figures figures_of(const cli_ctx *ctx, const regime_result *r) {
  const cylstab_classification *c = &r->pt.c;
  const cylstab_window_stats *ws = &c->stats;
  regime_figures f;
  f.beating = c->regime == CYLSTAB_REGIME_BEATING;
  f.real = c->regime != CYLSTAB_REGIME_DIVERGED;
  f.mod_period_s =
      f.beating && ws->mod_period > 0.0 ? ws->mod_period / r->w0 : NAN;
  /* maxima per tau times w0 (tau per second) = cycles per second */
  f.roll_hz = ws->roll_freq * r->w0;
  f.yaw_hz = ws->yaw_freq * r->w0;
  f.roll_rel = ws->roll_freq * 2.0 * PI;
  f.band_lo = ctx->params.pendulum_lo;
  f.band_hi = ctx->params.pendulum_hi;
  f.band = isfinite(f.roll_rel) && f.roll_rel >= f.band_lo &&
           f.roll_rel <= f.band_hi;
  return f;
}

/* The plain verdict. */
static void regime_verdict(const cli_ctx *ctx, const regime_args *a,
                           const regime_result *r, const regime_figures *f,
                           char *verdict, size_t len) {
  const cylstab_classification *c = &r->pt.c;
  const cylstab_window_stats *ws = &c->stats;
  double nu = a->speed.nu;
  int large = ctx->params.model == CYLSTAB_MODEL_LARGE;
  const char *valid_txt =
      c->valid == 0 && large
          ? "every angle stays below pi/2 (the large-angle model makes no "
            "small-angle assumption)"
      : c->valid == 0 ? "every angle stays within the small-angle range of "
                        "the model"
      : c->valid == 1
          ? "an angle passes valid_angle (20 deg): the small-angle model no "
            "longer holds there, take the figures as indicative"
          : "an angle passes pi/2: physically meaningless for a suspended "
            "body; the model has left its range";
  switch (c->regime) {
  case CYLSTAB_REGIME_REST:
    snprintf(verdict, len,
             "The load comes to rest at its equilibrium at nu = %.4g: no "
             "sustained oscillation.",
             nu);
    break;
  case CYLSTAB_REGIME_YAW_ONLY:
    snprintf(verdict, len,
             "Yaw only at nu = %.4g: a sustained oscillation about the "
             "suspension of %.3g deg (yaw rate %.3g 1/s at %.3g Hz), roll "
             "%.3g deg; harmless in the paper's sense. %c%s.",
             nu, ws->yaw_amp * RAD2DEG, r->rl.yaw_rate_amp, f->yaw_hz,
             ws->roll_amp * RAD2DEG, (char)(valid_txt[0] - 'a' + 'A'),
             valid_txt + 1);
    break;
  case CYLSTAB_REGIME_CONSTANT_ROLL:
  case CYLSTAB_REGIME_BEATING: {
    /* the verdict's margin: the measured depth beside its threshold */
    char depth[96] = "";
    if (f->beating)
      snprintf(depth, sizeof depth,
               ", its amplitude modulated by %.2g %% (beating from "
               "mod_depth_min = %.2g %%)",
               100.0 * ws->mod_depth, 100.0 * ctx->params.mod_depth_min);
    snprintf(verdict, len,
             "%s at nu = %.4g: the load swings transversely by %.3g deg "
             "(roll rate %.3g 1/s) at %.3g Hz = %.3g w0, %s the pendulum "
             "band%s%s; yaw %.3g deg. %c%s.",
             f->beating ? "Beating" : "Constant-amplitude roll", nu,
             ws->roll_amp * RAD2DEG, r->rl.roll_rate_amp, f->roll_hz,
             f->roll_rel, f->band ? "inside" : "outside",
             f->band ? ""
                     : " (a roll forced by the yaw, not the paper's "
                       "pendulum swing)",
             depth, ws->yaw_amp * RAD2DEG, (char)(valid_txt[0] - 'a' + 'A'),
             valid_txt + 1);
    break;
  }
  case CYLSTAB_REGIME_IRREGULAR:
    snprintf(verdict, len,
             "Irregular roll at nu = %.4g: a deep modulation that does not "
             "repeat, roll up to %.3g deg.",
             nu, ws->roll_amp * RAD2DEG);
    break;
  case CYLSTAB_REGIME_DIVERGED:
    if (r->pt.singular != 0)
      snprintf(verdict, len,
               "The motion reaches the singularity of the large model's "
               "coordinates at nu = %.4g (%s): the equations stop holding "
               "there; no bounded motion from this start.",
               nu, cylstab_model_domain_name(r->pt.singular));
    else
      snprintf(verdict, len,
               "The motion diverges at nu = %.4g (an angle left %g rad): no "
               "bounded motion from this start.",
               nu, ctx->params.diverge_bound);
    break;
  default:
    snprintf(verdict, len,
             "Not settled by tau = %g at nu = %.4g: no verdict (a transient "
             "near an unstable orbit can last thousands of tau; raise "
             "settle_t_max or try --sweep-from).",
             ctx->params.settle_t_max, nu);
  }
}

static cJSON *regime_json(const cli_ctx *ctx, const regime_args *a,
                          const regime_result *r, const regime_figures *f,
                          const char *verdict) {
  const cylstab_classification *c = &r->pt.c;
  const cylstab_window_stats *ws = &c->stats;
  const orbit_result *orb = &r->orb;
  int real = f->real;
  cJSON *j = cJSON_CreateObject();
  cJSON_AddNumberToObject(j, "nu", a->speed.nu);
  cJSON_AddNumberToObject(j, "velocity_ms", a->speed.velocity);
  if (a->velocity_given) {
    cJSON_AddNumberToObject(j, "nu_paper_scale",
                            a->speed.velocity / CLI_PAPER_V_SCALE);
    cJSON_AddStringToObject(j, "speed_scale",
                            ctx->speed_scale ? "paper" : "model");
    if (r->have_other) {
      cJSON *o = cJSON_AddObjectToObject(j, "other_scale");
      cJSON_AddStringToObject(o, "speed_scale",
                              ctx->speed_scale ? "model" : "paper");
      cJSON_AddNumberToObject(o, "nu", r->other_nu);
      cJSON_AddStringToObject(o, "regime",
                              cylstab_regime_name(r->other_regime));
    }
  }
  if (a->nu_from > 0.0)
    cJSON_AddNumberToObject(j, "sweep_from", a->nu_from);
  cJSON_AddStringToObject(j, "regime", cylstab_regime_name(c->regime));
#define NUM(key, v)                                                            \
  do {                                                                         \
    double v_ = (v);                                                           \
    if (isfinite(v_))                                                          \
      cJSON_AddNumberToObject(j, key, v_);                                     \
    else                                                                       \
      cJSON_AddNullToObject(j, key);                                           \
  } while (0)
  NUM("roll_amp", real ? ws->roll_amp : NAN);
  NUM("yaw_amp", real ? ws->yaw_amp : NAN);
  NUM("roll_amp_deg", real ? ws->roll_amp * RAD2DEG : NAN);
  NUM("yaw_amp_deg", real ? ws->yaw_amp * RAD2DEG : NAN);
  NUM("roll_rate_amp", r->rl.roll_rate_amp);
  NUM("yaw_rate_amp", r->rl.yaw_rate_amp);
  NUM("roll_rate_peak", r->rl.roll_rate_peak);
  NUM("yaw_rate_peak", r->rl.yaw_rate_peak);
  NUM("roll_freq_hz", real ? f->roll_hz : NAN);
  NUM("yaw_freq_hz", real ? f->yaw_hz : NAN);
  NUM("roll_freq", real ? f->roll_rel : NAN);
  cJSON_AddBoolToObject(j, "pendulum_band", f->band);
  NUM("mod_depth", real ? ws->mod_depth : NAN);
  NUM("mod_period_s", f->mod_period_s);
  cJSON_AddNumberToObject(j, "valid", c->valid);
  NUM("max_angle", c->max_angle);
  NUM("settle_tau", c->settle_time);
#undef NUM
  if (r->pt.restart)
    cJSON_AddStringToObject(j, "note", cylstab_map_restart_note(r->pt.restart));
  if (a->floquet && orb->found) {
    cJSON *o = cJSON_AddObjectToObject(j, "orbit");
    cJSON_AddNumberToObject(o, "period", orb->period);
    cJSON_AddNumberToObject(o, "period_s", orb->period / r->w0);
    cJSON_AddNumberToObject(o, "mu_max", orb->mu_max);
    cJSON_AddBoolToObject(o, "stable", orb->stable);
    cJSON_AddNumberToObject(o, "n_unstable", (double)orb->n_unstable);
    if (isfinite(orb->ns_angle))
      cJSON_AddNumberToObject(o, "ns_angle", orb->ns_angle);
  } else {
    cJSON_AddNullToObject(j, "orbit");
    if (a->floquet)
      cJSON_AddStringToObject(j, "orbit_note", orb->note);
  }
  cJSON_AddBoolToObject(j, "equilibrium_stable", r->eq_stable);
  cJSON_AddStringToObject(j, "equilibrium", r->eq);
  cJSON_AddStringToObject(j, "verdict", verdict);
  return j;
}

static void regime_text(const cli_ctx *ctx, const regime_args *a,
                        const regime_result *r, const regime_figures *f,
                        const char *verdict) {
  const cylstab_classification *c = &r->pt.c;
  const cylstab_window_stats *ws = &c->stats;
  const orbit_result *orb = &r->orb;
  double nu = a->speed.nu, w0 = r->w0;
  if (a->velocity_given && ctx->speed_scale)
    printf("velocity = %.6g m/s -> nu = %.6g on the paper's scale (v / %.4g "
           "m/s); with sqrt(g l) of l = %g m nu = %.6g\n",
           a->speed.velocity, nu, CLI_PAPER_V_SCALE, ctx->params.l,
           r->other_nu);
  else if (a->velocity_given)
    printf("velocity = %.6g m/s -> nu = %.6g (l = %g m); on the paper's "
           "scale (v / %.4g m/s) nu = %.4g\n",
           a->speed.velocity, nu, ctx->params.l, CLI_PAPER_V_SCALE,
           a->speed.velocity / CLI_PAPER_V_SCALE);
  else
    printf("nu = %.10g (velocity %.6g m/s)\n", nu, a->speed.velocity);
  if (a->nu_from > 0.0)
    printf("start: a warm sweep from nu = %g in steps of at most %g%s\n",
           a->nu_from, a->step,
           r->pt.restart ? " (the last speed restarted from y0)" : "");
  else
    printf("start: y0 (%s), as the first speed of a map\n",
           ctx->params.model == CYLSTAB_MODEL_LARGE
               ? "psi = 0.01, all rates zero"
               : "beta = 0.01");
  printf("regime: %s\n", cylstab_regime_name(c->regime));
  if (f->real) {
    printf("roll amplitude: %.6g rad = %.4g deg\n", ws->roll_amp,
           ws->roll_amp * RAD2DEG);
    printf("yaw amplitude:  %.6g rad = %.4g deg\n", ws->yaw_amp,
           ws->yaw_amp * RAD2DEG);
    printf("roll-rate amplitude (wx): %.4g 1/s (peak %.4g 1/s)\n",
           r->rl.roll_rate_amp, r->rl.roll_rate_peak);
    printf("yaw-rate amplitude (wy):  %.4g 1/s (peak %.4g 1/s)\n",
           r->rl.yaw_rate_amp, r->rl.yaw_rate_peak);
    printf("roll frequency: %.6g Hz = %.4g w0 (%s the pendulum band %.2f-%.2f "
           "w0)\n",
           f->roll_hz, f->roll_rel, f->band ? "inside" : "outside", f->band_lo,
           f->band_hi);
    printf("yaw frequency:  %.6g Hz = %.4g w0\n", f->yaw_hz,
           ws->yaw_freq * 2.0 * PI);
    if (f->beating)
      printf("modulation: depth %.4g (beating from mod_depth_min = %g), "
             "period %.4g s (%.4g tau)\n",
             ws->mod_depth, ctx->params.mod_depth_min, f->mod_period_s,
             ws->mod_period);
    else if (c->regime == CYLSTAB_REGIME_CONSTANT_ROLL &&
             isfinite(ws->mod_depth))
      printf("modulation: depth %.4g (below mod_depth_min = %g: a constant "
             "amplitude)\n",
             ws->mod_depth, ctx->params.mod_depth_min);
    if (ctx->params.model == CYLSTAB_MODEL_LARGE)
      printf("validity: %d (largest angle %.4g rad = %.3g deg; the large "
             "model: valid_angle_max %.4g alone)\n",
             c->valid, c->max_angle, c->max_angle * RAD2DEG,
             ctx->params.valid_angle_max);
    else
      printf("validity: %d (largest angle %.4g rad = %.3g deg; valid_angle "
             "%g, valid_angle_max %.4g)\n",
             c->valid, c->max_angle, c->max_angle * RAD2DEG,
             ctx->params.valid_angle, ctx->params.valid_angle_max);
  }
  if (isfinite(c->settle_time))
    printf("settled from tau = %g (%.4g s after the start of the speed)\n",
           c->settle_time, c->settle_time / w0);
  if (a->floquet) {
    if (orb->found) {
      printf("orbit: period %.10g tau = %.6g s, largest |mu| %.10g, %s (%zu "
             "unstable)",
             orb->period, orb->period / w0, orb->mu_max,
             orb->stable ? "stable" : "unstable", orb->n_unstable);
      if (isfinite(orb->ns_angle))
        printf(", NS angle %.6g rad", orb->ns_angle);
      printf("\n");
    } else
      printf("orbit: %s\n", orb->note);
  }
  printf("equilibrium: %s\n", r->eq);
  printf("verdict: %s\n", verdict);
}

static int regime_print(const cli_ctx *ctx, const regime_args *a,
                        const regime_result *r) {
  regime_figures f = figures_of(ctx, r);
  char verdict[1536];
  regime_verdict(ctx, a, r, &f, verdict, sizeof verdict);
  if (r->have_other && r->other_regime != r->pt.c.regime) {
    size_t l = strlen(verdict);
    snprintf(verdict + l, sizeof verdict - l,
             " %s, nu = %.4g, the model shows %s at %s m/s instead.",
             ctx->speed_scale ? "With v = nu sqrt(g l) of the parameters"
                              : "On the paper's speed scale (v / 3.114 m/s, "
                                "--speed-scale paper)",
             r->other_nu, cylstab_regime_name(r->other_regime),
             cli_n(a->speed.velocity).s);
  }
  if (ctx->json)
    return cli_print_json(ctx, regime_json(ctx, a, r, &f, verdict));
  regime_text(ctx, a, r, &f, verdict);
  return CLI_OK;
}

int cli_cmd_regime(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "regime", argc);
  regime_args a;
  memset(&a, 0, sizeof a);
  regime_result *r = calloc(1, sizeof *r);
  int rc = r == NULL ? cli_error(&ctx, CLI_FAIL, "out of memory") : CLI_OK;
  if (rc == CLI_OK)
    rc = regime_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = regime_run(&ctx, &a, r);
  if (rc == CLI_OK)
    rc = regime_print(&ctx, &a, r);
  free(r);
  return cli_finish(&ctx, rc);
}
