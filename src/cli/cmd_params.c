/* cylstab params: every parameter, the derived groups and a speed. The
 * output is itself a parameter file ([derived] and [speed] are skipped when
 * it is read back with --params). */
#include "cli.h"
#include "verbs.h"

#include "cylstab/cylinder/params.h"

#include <math.h>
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
    "  --velocity V      flow speed in m/s, > 0\n" CLI_COMMON_HELP;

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

static void print_value(const char *key, double v, const char *note) {
  char buf[40];
  cylstab_format_double(v, buf, sizeof buf);
  printf("%s = %s", key, buf);
  if (note != NULL)
    printf("\n# ^ %s", note);
  putchar('\n');
}

int cli_cmd_params(int argc, char **argv) {
  cli_ctx ctx;
  cli_init(&ctx, "params", argc);
  const char *nu_arg = NULL, *vel_arg = NULL;
  const cli_opt opts[] = {
      CLI_ARG("nu", &nu_arg),
      CLI_ARG("velocity", &vel_arg),
      CLI_OPTS_END,
  };
  int rc = CLI_OK;
  if (cli_parse(&ctx, argc, argv, opts, help, &rc))
    goto done;
  cylstab_speed speed;
  int have_speed = 0;
  if ((rc = cli_resolve_speed(&ctx, nu_arg, vel_arg, 0, &speed, &have_speed)) !=
      CLI_OK)
    goto done;
  cylstab_derived d;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_params_derive(&ctx.params, &d, &diag);
  if (st != CYLSTAB_OK) {
    rc = cli_lib_error(&ctx, st, &diag);
    goto done;
  }

  printf("# cylstab parameters (MODEL.md section 4); read back with "
         "--params\n");
  const char *section = "";
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    const cylstab_param_info *info = cylstab_params_info(i);
    char buf[64];
    if (strcmp(section, info->section) != 0) {
      section = info->section;
      printf("\n[%s]\n", section);
    }
    cylstab_params_format(&ctx.params, i, buf, sizeof buf);
    print_comment(info->doc);
    printf("%s = %s\n", info->key, buf);
  }
  printf("\n[derived]\n");
  printf("# similarity numbers in use (given ones override the dimensional "
         "inputs)\n");
  print_value("s_m2", d.s, "cross-section pi D^2/4, m^2");
  print_value("R", d.R, d.R_given ? "given" : "derived: rho s l/(2 m)");
  print_value("R1", d.R1, d.R1_given ? "given" : "derived: rho s L l^2/(2 Jy)");
  print_value("L_over_l", d.L_over_l, d.L_over_l_given ? "given" : "derived");
  print_value("k", d.k, "L/(2 l)");
  print_value("rho_s_l_over_m", d.rho_sl_m, "rho s l/m");
  print_value("Jy_over_m_l2", d.Jy_ml2, "Jy/(m l^2)");
  print_value("delta_eff", d.delta_eff,
              "delta mu(L/l)/(mu(L/l) - mys k): yaw amplitude ~ "
              "2/sqrt(delta_eff) at R = 0");
  print_value("eps_vdp", d.eps_vdp,
              "mu (L/l) sqrt(R1/|my_b|): van der Pol eps of the linear table");
  print_value("w0", d.w0, "pendulum frequency sqrt(g/l), 1/s (t = tau/w0)");
  print_value("v_scale_ms", d.v_scale, "sqrt(g l), m/s (v = nu sqrt(g l))");
  if (have_speed) {
    printf("\n[speed]\n");
    print_value("nu", speed.nu, "v/sqrt(g l), Froude number");
    print_value("velocity_ms", speed.velocity, "m/s");
    print_value("Re", speed.Re, "v D/nu_air");
    print_value("Sh", speed.Sh, "Strouhal number 1/(2 pi nu)");
  }
done:
  cli_free(&ctx);
  return rc;
}
