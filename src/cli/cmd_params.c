/* cylstab params: every parameter, the derived groups and a speed. The
 * output is itself a parameter file ([derived] and [speed] are skipped when
 * it is read back with --params). */
#include "cli.h"
#include "verbs.h"

#include "cylstab/cylinder/params.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *help =
    "usage: cylstab params [--params FILE] [--set KEY=VALUE]... "
    "[--nu X | --velocity V]\n\n"
    "Print every parameter (as a parameter file that --params reads back),\n"
    "the derived similarity numbers R, R1, L/l, Jy/(m l^2), delta_eff and the\n"
    "van der Pol eps of the linear table, and for a given speed nu = "
    "v/sqrt(g l),\n"
    "the speed in m/s, the Reynolds and the Strouhal numbers.\n\n"
    "  --nu X            dimensionless flow speed (Froude number), > 0\n"
    "  --velocity V      flow speed in m/s, > 0\n"
    "With a speed, [speed] gives nu, velocity_ms, nu_paper_scale = v / 3.114 "
    "m/s\n"
    "(the nu of the paper's figures: its quoted pairs imply sqrt(g l) = "
    "3.114 m/s),\n"
    "Re and Sh.\n\n"
    "  --json            {\"parameters\": {SECTION: {KEY: value}}, "
    "\"derived\": {...},\n"
    "                    \"speed\": {nu, velocity_ms, nu_paper_scale, Re, "
    "Sh}} (speed\n"
    "                    only with --nu or --velocity; an optional number "
    "not given\n"
    "                    is null)\n" CLI_COMMON_HELP;

/* A comment wrapped at word boundaries into lines of at most 78
 * characters: libinih reads lines of at most 200, so a long key
 * description must not end up on one line when the output is read back. */
static void print_comment(const char *text) {
  const size_t width = 76;
  while (*text != '\0') {
    size_t len = strlen(text);
    size_t cut = len;
    if (len > width) {
      cut = width;
      while (cut > 0 && text[cut] != ' ')
        cut--;
      if (cut == 0)
        cut = width;
    }
    printf("# %.*s\n", (int)cut, text);
    text += cut;
    while (*text == ' ')
      text++;
  }
}

typedef struct params_args {
  cylstab_speed speed;
  int have_speed;
} params_args;

static int params_parse(cli_ctx *ctx, int argc, char **argv, params_args *a) {
  const char *nu_arg = NULL, *vel_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_OPTS_END,
  };
  int rc = cli_parse_status(ctx, argc, argv, opts, help);
  if (rc != CLI_OK)
    return rc;
  return cli_resolve_speed(ctx, nu_arg, vel_arg, 0, &a->speed, &a->have_speed);
}

static int params_run(const cli_ctx *ctx, cylstab_derived *d) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_params_derive(&ctx->params, d, &diag);
  return st == CYLSTAB_OK ? CLI_OK : cli_lib_error(ctx, st, &diag);
}

/* The derived groups and the speed, in the order printed: key, value,
 * note (NULL: none). */
typedef struct named_value {
  const char *key;
  double v;
  const char *note;
} named_value;

static size_t derived_values(const cylstab_derived *d, named_value *nv) {
  size_t n = 0;
  nv[n++] = (named_value){"s_m2", d->s, "cross-section pi D^2/4, m^2"};
  nv[n++] =
      (named_value){"R", d->R, d->R_given ? "given" : "derived: rho s l/(2 m)"};
  nv[n++] = (named_value){
      "R1", d->R1, d->R1_given ? "given" : "derived: rho s L l^2/(2 Jy)"};
  nv[n++] = (named_value){"L_over_l", d->L_over_l,
                          d->L_over_l_given ? "given" : "derived"};
  nv[n++] = (named_value){"k", d->k, "L/(2 l)"};
  nv[n++] = (named_value){"rho_s_l_over_m", d->rho_sl_m, "rho s l/m"};
  nv[n++] = (named_value){"Jy_over_m_l2", d->Jy_ml2, "Jy/(m l^2)"};
  nv[n++] = (named_value){"delta_eff", d->delta_eff,
                          "delta mu(L/l)/(mu(L/l) - mys k): yaw amplitude ~ "
                          "2/sqrt(delta_eff) at R = 0"};
  nv[n++] = (named_value){
      "eps_vdp", d->eps_vdp,
      "mu (L/l) sqrt(R1/|my_b|): van der Pol eps of the linear table"};
  nv[n++] = (named_value){"w0", d->w0,
                          "pendulum frequency sqrt(g/l), 1/s (t = tau/w0)"};
  nv[n++] = (named_value){"v_scale_ms", d->v_scale,
                          "sqrt(g l), m/s (v = nu sqrt(g l))"};
  return n;
}

static size_t speed_values(const cylstab_speed *sp, named_value *nv) {
  size_t n = 0;
  nv[n++] = (named_value){"nu", sp->nu, "v/sqrt(g l), Froude number"};
  nv[n++] = (named_value){"velocity_ms", sp->velocity, "m/s"};
  nv[n++] = (named_value){"nu_paper_scale", sp->velocity / CLI_PAPER_V_SCALE,
                          "v / 3.114 m/s: the nu of the paper's figures "
                          "(its quoted pairs imply sqrt(g l) = 3.114 m/s)"};
  nv[n++] = (named_value){"Re", sp->Re, "v D/nu_air"};
  nv[n++] = (named_value){"Sh", sp->Sh, "Strouhal number 1/(2 pi nu)"};
  return n;
}

static void print_value(const named_value *v) {
  printf("%s = %s", v->key, cli_n(v->v).s);
  if (v->note != NULL)
    printf("\n# ^ %s", v->note);
  putchar('\n');
}

static void params_print_text(const cli_ctx *ctx, const params_args *a,
                              const cylstab_derived *d) {
  printf("# cylstab parameters; read back with --params\n");
  const char *section = "";
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    const cylstab_param_info *info = cylstab_params_info(i);
    char buf[64];
    if (strcmp(section, info->section) != 0) {
      section = info->section;
      printf("\n[%s]\n", section);
    }
    cylstab_params_format(&ctx->params, i, buf, sizeof buf);
    print_comment(info->doc);
    printf("%s = %s\n", info->key, buf);
  }
  named_value nv[16];
  printf("\n[derived]\n");
  printf("# similarity numbers in use (given ones override the dimensional "
         "inputs)\n");
  size_t n = derived_values(d, nv);
  for (size_t i = 0; i < n; i++)
    print_value(&nv[i]);
  if (a->have_speed) {
    printf("\n[speed]\n");
    n = speed_values(&a->speed, nv);
    for (size_t i = 0; i < n; i++)
      print_value(&nv[i]);
  }
}

static cJSON *params_json(const cli_ctx *ctx, const params_args *a,
                          const cylstab_derived *d) {
  cJSON *root = cJSON_CreateObject();
  cJSON *par = cJSON_AddObjectToObject(root, "parameters");
  cJSON *sec = NULL;
  const char *section = "";
  for (size_t i = 0; par != NULL && i < cylstab_params_count(); i++) {
    const cylstab_param_info *info = cylstab_params_info(i);
    if (sec == NULL || strcmp(section, info->section) != 0) {
      section = info->section;
      sec = cJSON_GetObjectItemCaseSensitive(par, section);
      if (sec == NULL)
        sec = cJSON_AddObjectToObject(par, section);
    }
    char buf[64];
    cylstab_params_format(&ctx->params, i, buf, sizeof buf);
    if (info->type == CYLSTAB_PARAM_DOUBLE ||
        info->type == CYLSTAB_PARAM_LONG) {
      if (buf[0] == '\0')
        cJSON_AddNullToObject(sec, info->key);
      else /* the text reads back exactly (cylstab_format_double) */
        cJSON_AddNumberToObject(sec, info->key, strtod(buf, NULL));
    } else
      cJSON_AddStringToObject(sec, info->key, buf);
  }
  named_value nv[16];
  cJSON *dj = cJSON_AddObjectToObject(root, "derived");
  size_t n = derived_values(d, nv);
  for (size_t i = 0; i < n; i++)
    cJSON_AddNumberToObject(dj, nv[i].key, nv[i].v);
  cJSON_AddBoolToObject(dj, "R_given", d->R_given);
  cJSON_AddBoolToObject(dj, "R1_given", d->R1_given);
  cJSON_AddBoolToObject(dj, "L_over_l_given", d->L_over_l_given);
  if (a->have_speed) {
    cJSON *sj = cJSON_AddObjectToObject(root, "speed");
    n = speed_values(&a->speed, nv);
    for (size_t i = 0; i < n; i++)
      cJSON_AddNumberToObject(sj, nv[i].key, nv[i].v);
  }
  return root;
}

int cli_cmd_params(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "params", argc);
  params_args a;
  memset(&a, 0, sizeof a);
  cylstab_derived d;
  int rc = params_parse(&ctx, argc, argv, &a);
  if (rc == CLI_OK)
    rc = params_run(&ctx, &d);
  if (rc == CLI_OK) {
    if (ctx.json)
      rc = cli_print_json(&ctx, params_json(&ctx, &a, &d));
    else
      params_print_text(&ctx, &a, &d);
  }
  return cli_finish(&ctx, rc);
}
