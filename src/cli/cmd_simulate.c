/* cylstab simulate: integrate the model (system (10), or the large-angle
 * model with model = large) with CVODE and write the
 * trajectory and the body-axis angular rates as CSV. */
#include "cli.h"
#include "simulate_impl.h"
#include "verbs.h"

#include "cylstab/core/integrate.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/model_large.h"

#include <math.h>
#include <string.h>

static const char *help =
    "usage: cylstab simulate (--nu X | --velocity V) --t-end T --out "
    "FILE.csv\n"
    "                        [--dt-out H] [--y0 LIST | --y0-euler LIST] "
    "[--json]\n"
    "                        [--params FILE] [--set K=V]...\n"
    "       cylstab simulate --format gy521 ...   (a GY-521 gyroscope "
    "record;\n"
    "                        `cylstab simulate --format gy521 --help`)\n"
    "       cylstab simulate --model FILE.so --y0 LIST --t-end T --out "
    "FILE.csv\n"
    "                        [--dt-out H] [--set NAME=V]... [--json]\n\n"
    "Integrate the equations of motion (system 10, or with --set "
    "model=large the\n"
    "large-angle model) from tau = 0 to T with CVODE and write a CSV with "
    "the columns\n"
    "  tau,theta,dtheta,gamma,dgamma,beta,dbeta,t_s,wx,wy,wz\n"
    "(tau = t w0 dimensionless, angles in rad, t_s in s, wx wy wz the "
    "body-axis\n"
    "angular rates in 1/s that the paper's gyroscope records); with model = "
    "large\n"
    "also psi,dpsi, the yaw angle psi = beta + eps of eq. (2) and its rate.\n"
    "Output times are k H rounded to 15 digits (the decimal meant), and T.\n\n"
    "  --nu X            dimensionless flow speed v/sqrt(g l), > 0\n"
    "  --velocity V      flow speed in m/s, > 0\n"
    "  --t-end T         end time in tau units, > 0\n"
    "  --dt-out H        output interval in tau units (default 0.1)\n"
    "  --y0 LIST         initial state theta,theta',gamma,gamma',beta,beta'\n"
    "  --y0-euler LIST   instead, the body's Euler angles and rates\n"
    "                    theta,theta',gamma,gamma',psi,psi' (pitch, roll, "
    "yaw),\n"
    "                    converted exactly to the state at the speed of the\n"
    "                    motion: with model = large psi = beta + eps, eps the\n"
    "                    flow angle of eq. (6); for system (10) psi is its "
    "yaw\n"
    "                    of eq. (8), psi = beta + gamma'/nu, psi' = beta' +\n"
    "                    gamma''/nu (docs/model.md section 7). Not with --y0.\n"
    "                    Default start: system (10) the state all zero but\n"
    "                    beta = 0.01; model = large the Euler angles all zero\n"
    "                    but psi = 0.01, all rates zero (no yaw spin)\n"
    "  --model FILE.so   a model of one's own (docs/library.md section 6): "
    "its\n"
    "                    state from --y0 (its n numbers, required), "
    "--set NAME=V its\n"
    "                    parameters; columns t and its state names; no "
    "divergence\n"
    "                    bound; --json {\"file\", \"rows\", \"model\", "
    "\"t_end\",\n"
    "                    \"final_state\"}; --nu, --velocity do not apply\n"
    "  --format F        csv (default) or gy521 (a record of the paper's "
    "gyroscope)\n"
    "  --out FILE        output CSV ('-' for standard output; not with "
    "--json)\n"
    "  --json            a summary instead of nothing on stdout: {\"file\", "
    "\"rows\",\n"
    "                    \"nu\", \"velocity_ms\", \"tau_start\", "
    "\"tau_end\", \"t_s_end\",\n"
    "                    \"diverged\", \"final_state\": {theta, dtheta, "
    "gamma, dgamma,\n"
    "                    beta, dbeta}} (tau_end: the last row; with "
    "model = large\n"
    "                    also \"singular\": the motion stopped at the "
    "singularity of\n"
    "                    the large model's coordinates)\n" CLI_COMMON_HELP
    "\nIf an angle leaves the divergence bound (diverge_bound, [solver]) the "
    "file\nholds the motion up to there and a note says so (exit code 0).\n";

typedef struct simulate_args {
  cylstab_speed speed;
  double t_end, dt;
  cli_start start;
  const char *out_path;
} simulate_args;

typedef struct simulate_result {
  size_t rows;
  double tau_last;
  double y_last[CYLSTAB_NSTATE];
  int diverged;
  int large;    /* model = large */
  int singular; /* diverged at its coordinates' singularity (model.h) */
  double bound; /* the divergence bound, for the note */
} simulate_result;

static int simulate_parse(cli_ctx *ctx, int argc, char **argv,
                          simulate_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL, *tend_arg = NULL, *dt_arg = NULL,
             *y0_arg = NULL, *euler_arg = NULL, *format = NULL;
  const cli_opt opts[] = {
      CLI_ARG("format", &format),
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_ARG("out", &a->out_path),
      CLI_ARG("t-end", &tend_arg),
      CLI_ARG("dt-out", &dt_arg),
      CLI_ARG("y0", &y0_arg),
      CLI_ARG("y0-euler", &euler_arg),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  if (format != NULL && strcmp(format, "csv") != 0)
    return cli_error(ctx, CLI_USAGE, "--format '%s': accepted: csv, gy521",
                     format);
  if ((rc = cli_resolve_speed(ctx, nu_arg, vel_arg, 1, &a->speed, NULL)) !=
      CLI_OK)
    return rc;
  a->dt = 0.1;
  if ((rc = cli_require(ctx, tend_arg,
                        "--t-end T is required (tau units, > 0)")) != CLI_OK ||
      (rc = cli_parse_positive(ctx, "--t-end", tend_arg, &a->t_end)) != CLI_OK)
    return rc;
  if (dt_arg != NULL &&
      (rc = cli_parse_positive(ctx, "--dt-out", dt_arg, &a->dt)) != CLI_OK)
    return rc;
  if (floor(a->t_end / a->dt) + 1.0 > (double)ctx->params.series_max_rows)
    return cli_error(ctx, CLI_USAGE,
                     "--t-end/--dt-out = %.0f rows: more than "
                     "series_max_rows = %ld (about 230 bytes a row; raise "
                     "--dt-out or series_max_rows)",
                     floor(a->t_end / a->dt) + 1.0,
                     ctx->params.series_max_rows);
  if ((rc = cli_parse_start(ctx, y0_arg, euler_arg, &a->start)) != CLI_OK)
    return rc;
  return cli_check_out(ctx, a->out_path);
}

/* The print side of the run: each sample is a CSV row (and, on a
 * terminal, a throttled progress line). */
typedef struct row_sink {
  const cylstab_model *model;
  double nu, t_end;
  FILE *f;
  size_t rows;
  int progress;
} row_sink;

static int write_row(double tau, const double *y, void *user) {
  row_sink *s = user;
  double w[3];
  cylstab_model_body_rates(s->model, s->nu, y, w);
  cli_csv c;
  cli_csv_begin(&c, s->f);
  cli_csv_num(&c, tau);
  for (int k = 0; k < CYLSTAB_NSTATE; k++)
    cli_csv_num(&c, y[k]);
  cli_csv_num(&c, tau / s->model->derived.w0);
  for (int k = 0; k < 3; k++)
    cli_csv_num(&c, w[k]);
  if (s->model->kind == CYLSTAB_MODEL_LARGE) {
    cylstab_model_large_kin kin;
    if (cylstab_model_large_kinematics(s->model, s->nu, y, &kin) != CYLSTAB_OK)
      kin.psi = kin.dpsi = NAN;
    cli_csv_num(&c, kin.psi);
    cli_csv_num(&c, kin.dpsi);
  }
  cli_csv_end(&c);
  if (s->progress && s->rows % 2000 == 0)
    fprintf(stderr, "\rcylstab: simulate: tau %.0f of %.0f", tau, s->t_end);
  s->rows++;
  return ferror(s->f) ? CYLSTAB_ERR_IO : CYLSTAB_OK;
}

/* One call into the library (cylstab_integrate_grid) with the rows
 * written to the output file as they come. */
static int simulate_run(const cli_ctx *ctx, const simulate_args *a,
                        simulate_result *r) {
  cylstab_model model;
  int rc = cli_model_init(ctx, &model);
  if (rc != CLI_OK)
    return rc;
  double y0[CYLSTAB_NSTATE];
  if ((rc = cli_start_state(ctx, &model, a->speed.nu, &a->start, y0)) != CLI_OK)
    return rc;
  cylstab_ode ode;
  cylstab_model_ode(&model, a->speed.nu, &ode);
  cylstab_integrate_opts io;
  cylstab_integrate_opts_from_params(&ctx->params, &io);
  r->bound = io.bound;
  cli_out out;
  if ((rc = cli_out_open(ctx, a->out_path, &out)) != CLI_OK)
    return rc;
  fprintf(out.f, "tau,theta,dtheta,gamma,dgamma,beta,dbeta,t_s,wx,wy,wz%s\n",
          model.kind == CYLSTAB_MODEL_LARGE ? ",psi,dpsi" : "");
  row_sink sink = {&model,   a->speed.nu,
                   a->t_end, out.f,
                   0,        cli_stderr_is_tty() && a->t_end / a->dt > 10000};
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st =
      cylstab_integrate_grid(&ode, &io, 0.0, y0, a->t_end, a->dt, write_row,
                             &sink, &r->tau_last, r->y_last, &diag);
  if (sink.progress)
    fputc('\n', stderr);
  r->rows = sink.rows;
  r->diverged = st == CYLSTAB_DIVERGED;
  r->large = model.kind == CYLSTAB_MODEL_LARGE;
  r->singular =
      r->diverged ? cylstab_model_domain(r->y_last, a->speed.nu, &model) : 0;
  if (st == CYLSTAB_ERR_IO)
    return cli_out_fail(ctx, &out);
  if (st != CYLSTAB_OK && st != CYLSTAB_DIVERGED) {
    cli_out_abort(&out);
    return cli_error(ctx, st == CYLSTAB_ERR_INPUT ? CLI_USAGE : CLI_FAIL,
                     "integration failed at nu = %s after tau = %s: %s",
                     cli_n(a->speed.nu).s, cli_n(r->tau_last).s, diag.message);
  }
  return cli_out_commit(ctx, &out);
}

static int simulate_print(const cli_ctx *ctx, const simulate_args *a,
                          const simulate_result *r) {
  if (r->diverged && r->singular != 0)
    cli_error(ctx, CLI_OK,
              "note: diverged at tau = %s: the motion reached the "
              "singularity of the large model's coordinates (%s); the file "
              "ends there",
              cli_n(r->tau_last).s, cylstab_model_domain_name(r->singular));
  else if (r->diverged)
    cli_error(ctx, CLI_OK,
              "note: diverged at tau = %s (an angle left the bound %s rad); "
              "the file ends there",
              cli_n(r->tau_last).s, cli_n(r->bound).s);
  if (!ctx->json)
    return CLI_OK;
  cylstab_derived d;
  if (cylstab_params_derive(&ctx->params, &d, NULL) != CYLSTAB_OK)
    d.w0 = NAN;
  static const char *const names[CYLSTAB_NSTATE] = {
      "theta", "dtheta", "gamma", "dgamma", "beta", "dbeta"};
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "file", a->out_path);
  cJSON_AddNumberToObject(j, "rows", (double)r->rows);
  cJSON_AddNumberToObject(j, "nu", a->speed.nu);
  cJSON_AddNumberToObject(j, "velocity_ms", a->speed.velocity);
  cJSON_AddNumberToObject(j, "tau_start", 0.0);
  cJSON_AddNumberToObject(j, "tau_end", r->tau_last);
  cJSON_AddNumberToObject(j, "t_s_end", r->tau_last / d.w0);
  cJSON_AddBoolToObject(j, "diverged", r->diverged);
  if (r->large)
    cJSON_AddBoolToObject(j, "singular", r->singular != 0);
  cJSON *fs = cJSON_AddObjectToObject(j, "final_state");
  for (int k = 0; k < CYLSTAB_NSTATE; k++)
    cJSON_AddNumberToObject(fs, names[k], r->y_last[k]);
  return cli_print_json(ctx, j);
}

/* --format gy521 anywhere among the options (as "--format gy521" or
 * "--format=gy521") selects the record writer, which has options of its
 * own. */
static int wants_gy521(int argc, char **argv) {
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--format=gy521") == 0)
      return 1;
    if (strcmp(argv[i], "--format") == 0 && i + 1 < argc &&
        strcmp(argv[i + 1], "gy521") == 0)
      return 1;
  }
  return 0;
}

int cli_cmd_simulate(int argc, char **argv) {
  if (wants_gy521(argc, argv))
    return cli_simulate_gy521(argc, argv);
  if (cli_wants_model(argc, argv))
    return cli_simulate_model(argc, argv, help);
  cli_ctx ctx;
  cli_init(&ctx, "simulate", argc);
  simulate_args a;
  memset(&a, 0, sizeof a);
  simulate_result r;
  memset(&r, 0, sizeof r);
  int rc = simulate_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = simulate_run(&ctx, &a, &r);
  if (rc == CLI_OK)
    rc = simulate_print(&ctx, &a, &r);
  return cli_finish(&ctx, rc);
}
