/* cylstab compare: a gyroscope record beside the model at its speed. */
#include "cli.h"
#include "record_impl.h"
#include "verbs.h"

#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/rates.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define M_PI_VALUE 3.14159265358979323846

static const char *help =
    "usage: cylstab compare --record FILE (--nu X | --velocity V) "
    "[--rates-out FILE.csv]\n"
    "                       [the options of `cylstab record`] [--json] "
    "[--params FILE] [--set K=V]...\n\n"
    "The record (analysed as `cylstab record` does) beside the model at the "
    "same speed:\n"
    "the settled motion as `cylstab regime` computes it, sampled like the "
    "record (its\n"
    "read-out interval and length) and measured with the same estimators. "
    "For each\n"
    "quantity (regime, roll-rate and yaw-rate amplitudes in 1/s and their "
    "frequencies\n"
    "in Hz, modulation depth and period, roll and sideslip amplitudes in "
    "rad) the\n"
    "measured value, the model's and their ratio. Both regimes under the "
    "paper's\n"
    "rules: a constant roll or beating whose roll frequency lies off the "
    "pendulum\n"
    "band pendulum_lo-pendulum_hi w0 is the roll the yaw forces, counted as "
    "yaw-only.\n\n"
    "  --record FILE     the gyroscope record ('-': standard input)\n"
    "  --rates-out FILE  CSV t_s,wx_record,wy_record,wx_model,wy_model (1/s; "
    "the record's\n"
    "                    rates with the bias removed) for the gnuplot "
    "script\n"
    "                    share/cylstab/plots/compare.gp, the layout of the "
    "paper's\n"
    "                    Figs. 3-4 (measured left, model right)\n"
    "  --json            {nu, velocity_ms, record: {...}, model: {...}, "
    "ratio: {...},\n"
    "                    regime_agrees}; record and model each with regime,\n"
    "                    roll_freq_w0, pendulum_band, "
    "forced_roll\n" CLI_COMMON_HELP;

typedef struct compare_model {
  cylstab_map_point pt;
  cylstab_rate_lines lines;
  cylstab_trajectory tr;
  double mod_period_s;
} compare_model;

static int model_run(const cli_ctx *ctx, const record_args *a,
                     const record_result *r, compare_model *m) {
  cylstab_map_opts mo;
  cylstab_map_opts_from_params(&ctx->params, &mo);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_map_speed(&r->model, &mo, a->speed.nu, 0.0, &m->pt, &d);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &d);
  if (m->pt.c.regime == CYLSTAB_REGIME_DIVERGED)
    return cli_error(ctx, CLI_FAIL,
                     "the model diverges at nu = %s: nothing to compare",
                     cli_n(a->speed.nu).s);
  cylstab_integrate_opts io;
  cylstab_integrate_opts_from_params(&ctx->params, &io);
  st = cylstab_trajectory_sample(&r->model, a->speed.nu, m->pt.y_end, r->rec.n,
                                 r->an.dt_s, &io, &m->tr, &d);
  cylstab_spectrum_opts so;
  cylstab_spectrum_opts_default(&so);
  if (st == CYLSTAB_OK)
    st =
        cylstab_rate_lines_of(m->tr.w, m->tr.n, m->tr.dt_s, &so, &m->lines, &d);
  if (st != CYLSTAB_OK)
    return cli_lib_error(ctx, st, &d);
  m->mod_period_s = m->pt.c.stats.mod_period > 0.0
                        ? m->pt.c.stats.mod_period / r->model.derived.w0
                        : NAN;
  return CLI_OK;
}

static int write_rates(const cli_ctx *ctx, const char *path,
                       const record_result *r, const compare_model *m) {
  cli_out out;
  int rc = cli_out_open_as(ctx, "--rates-out", path, &out);
  if (rc != CLI_OK)
    return rc;
  fprintf(out.f, "t_s,wx_record,wy_record,wx_model,wy_model\n");
  for (size_t i = 0; i < r->rec.n; i++) {
    cli_csv c;
    cli_csv_begin(&c, out.f);
    cli_csv_num(&c, r->rec.t[i] - r->rec.t[0]);
    cli_csv_num(&c, r->rec.w[3 * i] - r->an.bias[0]);
    cli_csv_num(&c, r->rec.w[3 * i + 1] - r->an.bias[1]);
    cli_csv_num(&c, m->tr.w[3 * i]);
    cli_csv_num(&c, m->tr.w[3 * i + 1]);
    cli_csv_end(&c);
  }
  return cli_out_commit(ctx, &out);
}

typedef struct row {
  const char *key, *unit;
  double rec, mod;
} row;

int cli_cmd_compare(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "compare", argc);
  record_args a;
  memset(&a, 0, sizeof a);
  record_result r;
  memset(&r, 0, sizeof r);
  compare_model m;
  memset(&m, 0, sizeof m);
  const char *rates_out = NULL;
  const cli_opt extra[] = {CLI_ARG("rates-out", &rates_out), CLI_OPTS_END};
  int rc = record_parse_opts(&ctx, argc, argv, help, &a, extra, 0);
  /* the target checked before the work (standard output with --json, a
   * directory, an input of the verb) */
  if (rc == CLI_OK && rates_out != NULL)
    rc = cli_check_out_as(&ctx, "--rates-out", rates_out);
  if (rc == CLI_OK)
    rc = record_run(&ctx, &a, &r);
  if (rc == CLI_OK)
    rc = model_run(&ctx, &a, &r, &m);
  if (rc == CLI_OK && rates_out != NULL)
    rc = write_rates(&ctx, rates_out, &r, &m);
  if (rc != CLI_OK) {
    cylstab_trajectory_free(&m.tr);
    record_result_free(&r);
    return cli_finish(&ctx, rc);
  }
  const cylstab_record_analysis *an = &r.an;
  const cylstab_window_stats *ms = &m.pt.c.stats;
  const row rows[] = {
      {"roll_rate_amp", "1/s", an->lines.roll_rate_amp, m.lines.roll_rate_amp},
      {"yaw_rate_amp", "1/s", an->lines.yaw_rate_amp, m.lines.yaw_rate_amp},
      {"roll_freq_hz", "Hz", an->lines.roll_freq_hz, m.lines.roll_freq_hz},
      {"yaw_freq_hz", "Hz", an->lines.yaw_freq_hz, m.lines.yaw_freq_hz},
      {"roll_rate_peak", "1/s", an->lines.roll_rate_peak,
       m.lines.roll_rate_peak},
      {"yaw_rate_peak", "1/s", an->lines.yaw_rate_peak, m.lines.yaw_rate_peak},
      {"mod_depth", "", an->stats.mod_depth, ms->mod_depth},
      {"mod_period_s", "s", an->mod_period_s, m.mod_period_s},
      {"roll_amp", "rad", an->stats.roll_amp, ms->roll_amp},
      {"yaw_amp", "rad", an->stats.yaw_amp, ms->yaw_amp},
  };
  const size_t nrows = sizeof rows / sizeof *rows;
  const char *rreg = cylstab_record_regime_name(an->regime);
  /* the model's regime under the paper's rules, as the record's: a roll
   * off the pendulum band is the yaw's forced roll, counted as yaw-only */
  double m_rel = ms->roll_freq * 2.0 * M_PI_VALUE;
  int m_band = isfinite(m_rel) && m_rel >= ctx.params.pendulum_lo &&
               m_rel <= ctx.params.pendulum_hi;
  int m_forced = (m.pt.c.regime == CYLSTAB_REGIME_CONSTANT_ROLL ||
                  m.pt.c.regime == CYLSTAB_REGIME_BEATING) &&
                 !m_band;
  const char *mreg =
      cylstab_regime_name(m_forced ? CYLSTAB_REGIME_YAW_ONLY : m.pt.c.regime);
  int agrees = strcmp(rreg, mreg) == 0;
  if (ctx.json) {
    cJSON *j = cJSON_CreateObject();
    cJSON_AddNumberToObject(j, "nu", a.speed.nu);
    cJSON_AddNumberToObject(j, "velocity_ms", a.speed.velocity);
    cJSON *jr = cJSON_AddObjectToObject(j, "record");
    cJSON *jm = cJSON_AddObjectToObject(j, "model");
    cJSON *jq = cJSON_AddObjectToObject(j, "ratio");
    cJSON_AddStringToObject(jr, "regime", rreg);
    if (an->regime == CYLSTAB_REGIME_UNDETERMINED)
      cJSON_AddStringToObject(jr, "reason", an->reason);
    cJSON_AddStringToObject(jm, "regime", mreg);
    cJSON_AddBoolToObject(jr, "pendulum_band", an->pendulum_band);
    cJSON_AddBoolToObject(jr, "forced_roll", an->forced);
    if (isfinite(an->roll_freq_w0))
      cJSON_AddNumberToObject(jr, "roll_freq_w0", an->roll_freq_w0);
    else
      cJSON_AddNullToObject(jr, "roll_freq_w0");
    cJSON_AddBoolToObject(jm, "pendulum_band", m_band);
    cJSON_AddBoolToObject(jm, "forced_roll", m_forced);
    if (isfinite(m_rel))
      cJSON_AddNumberToObject(jm, "roll_freq_w0", m_rel);
    else
      cJSON_AddNullToObject(jm, "roll_freq_w0");
    cJSON_AddNumberToObject(jr, "duration_s", an->duration_s);
    cJSON_AddNumberToObject(
        jr, "clipped",
        (double)(an->clipped[0] + an->clipped[1] + an->clipped[2]));
    for (size_t i = 0; i < nrows; i++) {
      const row *q = &rows[i];
      double ratio = q->rec / q->mod;
      if (isfinite(q->rec))
        cJSON_AddNumberToObject(jr, q->key, q->rec);
      else
        cJSON_AddNullToObject(jr, q->key);
      if (isfinite(q->mod))
        cJSON_AddNumberToObject(jm, q->key, q->mod);
      else
        cJSON_AddNullToObject(jm, q->key);
      if (isfinite(ratio))
        cJSON_AddNumberToObject(jq, q->key, ratio);
      else
        cJSON_AddNullToObject(jq, q->key);
    }
    cJSON_AddBoolToObject(j, "regime_agrees", agrees);
    rc = cli_print_json(&ctx, j);
  } else {
    printf("nu = %s: record %s (%s s) beside the model (settled, sampled "
           "like the record)\n",
           cli_n(a.speed.nu).s, a.file, cli_n(an->duration_s).s);
    printf("%-22s %-14s %-14s %s\n", "", "record", "model", "record/model");
    printf("%-22s %-14s %-14s %s\n", "regime", rreg, mreg,
           agrees ? "agree" : "differ");
    printf("%-22s %-14.5g %-14.5g %.4g\n", "roll_freq (w0)", an->roll_freq_w0,
           m_rel, an->roll_freq_w0 / m_rel);
    for (size_t i = 0; i < nrows; i++) {
      const row *q = &rows[i];
      char u[32];
      snprintf(u, sizeof u, "%s%s%s%s", q->key, q->unit[0] ? " (" : "", q->unit,
               q->unit[0] ? ")" : "");
      printf("%-22s %-14.5g %-14.5g %.4g\n", u, q->rec, q->mod,
             q->rec / q->mod);
    }
    if (an->regime == CYLSTAB_REGIME_UNDETERMINED) {
      printf("record undetermined: %s\n", an->reason);
      if (isfinite(m.mod_period_s) && an->lines.roll_freq_hz > 0.0)
        printf("the model's modulation period here is %.4g s: two of them "
               "take %.4g s of analysed record, %.4g s with the two line "
               "periods the drift removal cuts at each end\n",
               m.mod_period_s, 2.0 * m.mod_period_s,
               2.0 * m.mod_period_s + 4.0 / an->lines.roll_freq_hz);
    }
    if (an->forced || m_forced)
      printf("the pendulum band %s-%s w0: %s%s%s counted as yaw-only, the "
             "roll the yaw forces (as regime and fit read it)\n",
             cli_n(ctx.params.pendulum_lo).s, cli_n(ctx.params.pendulum_hi).s,
             an->forced ? "the record's roll off it" : "",
             an->forced && m_forced ? " and " : "",
             m_forced ? "the model's roll off it" : "");
    size_t clip = an->clipped[0] + an->clipped[1] + an->clipped[2];
    if (clip > 0)
      printf("CLIPPING: %zu record samples at full scale: its amplitudes are "
             "lower bounds\n",
             clip);
  }
  cylstab_trajectory_free(&m.tr);
  record_result_free(&r);
  return cli_finish(&ctx, rc);
}
