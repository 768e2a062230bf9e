/* cylstab spectrum: eigenvalues by mode and the Routh-Hurwitz count of the
 * trivial equilibrium along nu, as CSV. */
#include "cli.h"
#include "verbs.h"

#include "cylstab/cylinder/stability.h"

#include "cylstab/core/integrate.h"

#include <math.h>
#include <string.h>

static const char *help =
    "usage: cylstab spectrum (--nu A:B:STEP | --velocity A:B:STEP) --out "
    "FILE.csv\n"
    "                        [--json] [--params FILE] [--set K=V]...\n\n"
    "Linear stability of the trivial equilibrium on a grid of speeds. One "
    "row per\n"
    "nu with the columns\n"
    "  nu,velocity_ms,routh_sign_changes,routh_on_axis,n_unstable,hurwitz5,\n"
    "  re_pitch,im_pitch,re_roll,im_roll,re_yaw,im_yaw,\n"
    "  pair1_re,pair1_im,pair1_mode,pair2_re,...,pair3_mode\n"
    "routh_sign_changes: sign changes of the first column of the Routh "
    "array (from\n"
    "the characteristic polynomial, not the eigenvalues); n_unstable: "
    "eigenvalues\n"
    "with Re > 0 (dgeev); hurwitz5: the Hurwitz determinant Delta_5 (zero "
    "at a\n"
    "Hopf point). re_<mode>/im_<mode>: the oscillatory pair (Im > 0) with "
    "the\n"
    "largest share of its eigenvector energy in that mode's (angle, rate) "
    "pair;\n"
    "pairK: the three pairs by decreasing Im with the label of their "
    "eigenvector\n"
    "(near the 1:1 resonance of yaw and pendulum the pairs exchange "
    "character);\n"
    "nan (mode -) where there is no such pair. Grid speeds are A + k STEP "
    "rounded\n"
    "to 15 digits (the decimal meant).\n\n"
    "  --nu A:B:STEP     speeds, 0 < A < B, STEP > 0\n"
    "  --velocity A:B:STEP  the same in m/s (A, B, STEP divided by sqrt(g "
    "l)); the\n"
    "                    output is still in nu and velocity_ms\n"
    "  --out FILE        output CSV ('-' for standard output; not with "
    "--json)\n"
    "  --json            {\"file\" (null without --out), \"rows\", \"nu\": "
    "{from, to,\n"
    "                    step}, \"spectrum\": [one object per row, keyed by "
    "the CSV's\n"
    "                    column names]} on stdout; --out is then "
    "optional\n" CLI_COMMON_HELP;

typedef struct spectrum_args {
  double a, b, step;
  size_t n;
  const char *out_path;
} spectrum_args;

static const char *const mode_keys[3][2] = {
    {"re_pitch", "im_pitch"}, {"re_roll", "im_roll"}, {"re_yaw", "im_yaw"}};

static int spectrum_parse(cli_ctx *ctx, int argc, char **argv,
                          spectrum_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("out", &a->out_path),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  cli_speed_range r;
  if ((rc = cli_resolve_speed_range(ctx, "--nu", nu_arg, "--velocity", vel_arg,
                                    CLI_STEP_REQUIRED, NULL, &r)) != CLI_OK)
    return rc;
  a->a = r.a;
  a->b = r.b;
  a->step = r.step;
  a->n = cylstab_grid_count(a->a, a->b, a->step);
  if ((a->b - a->a) / a->step + 1.0 > (double)ctx->params.hopf_max_points ||
      a->n == 0)
    return cli_error(ctx, CLI_USAGE,
                     "%s %s: %.3g rows, more than hopf_max_points = %ld (the "
                     "bound on a scan in nu; raise the step or "
                     "hopf_max_points)",
                     r.option, r.text, (a->b - a->a) / a->step + 1.0,
                     ctx->params.hopf_max_points);
  if (ctx->json && a->out_path == NULL)
    return CLI_OK; /* the rows go into the JSON only */
  return cli_check_out(ctx, a->out_path);
}

/* The print side: each row into the CSV and/or the JSON array. */
typedef struct spectrum_sink {
  FILE *f;     /* NULL: no CSV */
  cJSON *rows; /* NULL: no JSON */
  double v_scale;
  size_t n;
  int oom;
} spectrum_sink;

static void row_csv(FILE *f, const cylstab_spectrum_row *row, double vs) {
  const cylstab_stability_report *r = &row->rep;
  cli_csv c;
  cli_csv_begin(&c, f);
  cli_csv_num(&c, r->nu);
  cli_csv_num(&c, r->nu * vs);
  cli_csv_int(&c, r->routh.sign_changes);
  cli_csv_int(&c, r->routh.n_axis);
  cli_csv_int(&c, r->n_unstable);
  cli_csv_num(&c, r->routh.hurwitz[4]);
  for (int m = 0; m < 3; m++) {
    cli_csv_num(&c, row->mode_re[m]);
    cli_csv_num(&c, row->mode_im[m]);
  }
  for (size_t i = 0; i < 3; i++) {
    int have = i < row->n_pairs;
    cli_csv_num(&c, have ? r->wr[i] : NAN);
    cli_csv_num(&c, have ? r->wi[i] : NAN);
    cli_csv_str(&c, have ? cylstab_mode_name(r->mode[i]) : "-");
  }
  cli_csv_end(&c);
}

static cJSON *row_json(const cylstab_spectrum_row *row, double vs) {
  const cylstab_stability_report *r = &row->rep;
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "nu", r->nu);
  cJSON_AddNumberToObject(o, "velocity_ms", r->nu * vs);
  cJSON_AddNumberToObject(o, "routh_sign_changes", r->routh.sign_changes);
  cJSON_AddNumberToObject(o, "routh_on_axis", r->routh.n_axis);
  cJSON_AddNumberToObject(o, "n_unstable", r->n_unstable);
  cJSON_AddNumberToObject(o, "hurwitz5", r->routh.hurwitz[4]);
  for (int m = 0; m < 3; m++) {
    cJSON_AddNumberToObject(o, mode_keys[m][0], row->mode_re[m]);
    cJSON_AddNumberToObject(o, mode_keys[m][1], row->mode_im[m]);
  }
  for (size_t i = 0; i < 3; i++) {
    char key[16];
    int have = i < row->n_pairs;
    snprintf(key, sizeof key, "pair%zu_re", i + 1);
    cJSON_AddNumberToObject(o, key, have ? r->wr[i] : NAN);
    snprintf(key, sizeof key, "pair%zu_im", i + 1);
    cJSON_AddNumberToObject(o, key, have ? r->wi[i] : NAN);
    snprintf(key, sizeof key, "pair%zu_mode", i + 1);
    cJSON_AddStringToObject(o, key, have ? cylstab_mode_name(r->mode[i]) : "-");
  }
  return o;
}

static int spectrum_row(const cylstab_spectrum_row *row, void *user) {
  spectrum_sink *s = user;
  if (s->f != NULL) {
    row_csv(s->f, row, s->v_scale);
    if (ferror(s->f))
      return CYLSTAB_ERR_IO;
  }
  if (s->rows != NULL) {
    cJSON *o = row_json(row, s->v_scale);
    if (o == NULL) {
      s->oom = 1;
      return CYLSTAB_ERR_NOMEM;
    }
    cJSON_AddItemToArray(s->rows, o);
  }
  s->n++;
  return CYLSTAB_OK;
}

/* One call into the library, the rows written as they come. */
static int spectrum_run(const cli_ctx *ctx, const spectrum_args *a,
                        cJSON **rows) {
  cylstab_model model;
  int rc = cli_model_init(ctx, &model);
  if (rc != CLI_OK)
    return rc;
  cli_out out;
  memset(&out, 0, sizeof out);
  if (a->out_path != NULL &&
      (rc = cli_out_open(ctx, a->out_path, &out)) != CLI_OK)
    return rc;
  spectrum_sink sink = {out.f, NULL, model.derived.v_scale, 0, 0};
  if (ctx->json && (sink.rows = *rows = cJSON_CreateArray()) == NULL) {
    cli_out_abort(&out);
    return cli_error(ctx, CLI_FAIL, "out of memory");
  }
  if (out.f != NULL)
    fprintf(out.f, "nu,velocity_ms,routh_sign_changes,routh_on_axis,"
                   "n_unstable,hurwitz5,re_pitch,im_pitch,re_roll,im_roll,"
                   "re_yaw,im_yaw,pair1_re,pair1_im,pair1_mode,pair2_re,"
                   "pair2_im,pair2_mode,pair3_re,pair3_im,pair3_mode\n");
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_stability_spectrum(&model, a->a, a->step, a->n,
                                      ctx->params.routh_zero_tol, spectrum_row,
                                      &sink, &diag);
  if (st == CYLSTAB_ERR_IO)
    return cli_out_fail(ctx, &out);
  if (st != CYLSTAB_OK) {
    cli_out_abort(&out);
    if (sink.oom)
      return cli_error(ctx, CLI_FAIL, "out of memory");
    return cli_lib_error(ctx, st, &diag);
  }
  return out.f != NULL ? cli_out_commit(ctx, &out) : CLI_OK;
}

static int spectrum_print(const cli_ctx *ctx, const spectrum_args *a,
                          cJSON **rows) {
  if (!ctx->json)
    return CLI_OK;
  cJSON *j = cJSON_CreateObject();
  if (a->out_path != NULL)
    cJSON_AddStringToObject(j, "file", a->out_path);
  else
    cJSON_AddNullToObject(j, "file");
  cJSON_AddNumberToObject(j, "rows", (double)cJSON_GetArraySize(*rows));
  cJSON *g = cJSON_AddObjectToObject(j, "nu");
  cJSON_AddNumberToObject(g, "from", a->a);
  cJSON_AddNumberToObject(g, "to", a->b);
  cJSON_AddNumberToObject(g, "step", a->step);
  cJSON_AddItemToObject(j, "spectrum", *rows);
  *rows = NULL;
  return cli_print_json(ctx, j);
}

int cli_cmd_spectrum(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "spectrum", argc);
  spectrum_args a;
  memset(&a, 0, sizeof a);
  cJSON *rows = NULL;
  int rc = spectrum_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = spectrum_run(&ctx, &a, &rows);
  if (rc == CLI_OK)
    rc = spectrum_print(&ctx, &a, &rows);
  cJSON_Delete(rows);
  return cli_finish(&ctx, rc);
}
