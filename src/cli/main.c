/* cylstab — bifurcation and stability analysis of a suspended cylinder with
 * a stabilizer in an air stream. Dispatches to the verbs. */
#include "cli.h"
#include "verbs.h"

#include "cylstab/version.h"

#include <string.h>

static const cli_verb verbs[] = {
    {"params", cli_cmd_params,
     "print every parameter, the derived similarity numbers and a speed"},
    {"simulate", cli_cmd_simulate,
     "integrate the model in time and write the trajectory as CSV"},
    {"classify", cli_cmd_classify,
     "regime of a recorded roll/sideslip time series (CSV, simulated or "
     "measured)"},
    {"map", cli_cmd_map,
     "regime of the settled motion over a range of speeds (sweeps, "
     "hysteresis)"},
    {"equilibria", cli_cmd_equilibria,
     "every equilibrium at one speed (KINSOL from a grid of sideslip starts)"},
    {"regime", cli_cmd_regime,
     "the settled motion at one speed: regime, amplitudes, rates, verdict"},
    {"record", cli_cmd_record,
     "a GY-521 gyroscope record: regime, rate amplitudes and frequencies; "
     "--calibrate"},
    {"compare", cli_cmd_compare,
     "a gyroscope record beside the model at its speed (measured vs "
     "model)"},
    {"stability", cli_cmd_stability,
     "linear stability at one speed: modes, Routh-Hurwitz, Hopf, verdict"},
    {"hopf", cli_cmd_hopf,
     "Hopf points along nu: frequency, transversality, l1, criticality"},
    {"spectrum", cli_cmd_spectrum,
     "eigenvalues by mode and the Routh-Hurwitz count along nu (CSV)"},
    {"orbit", cli_cmd_orbit,
     "the periodic orbit at one speed and its Floquet multipliers"},
    {"continue", cli_cmd_continue,
     "continue a branch of periodic orbits in nu, cycle bifurcations"},
    {"fit", cli_cmd_fit,
     "fit unmeasured parameters to observed regimes, band edges, "
     "amplitudes"},
    {"curve", cli_cmd_curve,
     "a curve of Hopf, torus (NS), fold or flip points in (nu, KEY)"},
};

#define N_VERBS (sizeof verbs / sizeof verbs[0])

static void usage(FILE *f) {
  fprintf(f, "usage: cylstab VERB [options]   (cylstab VERB --help)\n"
             "       cylstab --version\n\n"
             "Bifurcation and stability analysis of a cylinder with a "
             "stabilizer hung\non a cable in an air stream (a sling load in a "
             "wind tunnel).\n\n"
             "Every verb takes --help, --json (the result as JSON on standard "
             "output,\nor a failure as {\"error\": ..., \"exit\": N}), "
             "--params FILE and --set KEY=VALUE;\na speed is --nu X or "
             "--velocity V (m/s), a range --nu A:B[:STEP] or\n--velocity "
             "A:B[:STEP]; long options are matched exactly.\n\nverbs:\n");
  for (size_t i = 0; i < N_VERBS; i++)
    fprintf(f, "  %-11s %s\n", verbs[i].name, verbs[i].summary);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return CLI_USAGE;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
      strcmp(argv[1], "help") == 0) {
    usage(stdout);
    return cli_close_stdout("help", CLI_OK);
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("cylstab %s\n", cylstab_version());
    return cli_close_stdout("version", CLI_OK);
  }
  for (size_t i = 0; i < N_VERBS; i++)
    if (strcmp(argv[1], verbs[i].name) == 0)
      return cli_close_stdout(verbs[i].name, verbs[i].run(argc - 1, argv + 1));
  char msg[512];
  size_t pos = (size_t)snprintf(msg, sizeof msg,
                                "unknown verb '%.200s' (accepted: ", argv[1]);
  for (size_t i = 0; i < N_VERBS && pos < sizeof msg; i++)
    pos += (size_t)snprintf(msg + pos, sizeof msg - pos, "%s%s", i ? ", " : "",
                            verbs[i].name);
  if (pos < sizeof msg)
    snprintf(msg + pos, sizeof msg - pos, ")");
  cli_escape_controls(msg, sizeof msg);
  fprintf(stderr, "cylstab: %s\n", msg);
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--json") == 0) {
      cli_json_error_write(stdout, msg, CLI_USAGE);
      break;
    }
  return cli_close_stdout("usage", CLI_USAGE);
}
