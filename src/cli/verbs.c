/* The verbs of the tool, for main and cli_embed_run. */
#include "verbs.h"
#include "cli.h"

#include <stdio.h>

const cli_verb cli_verbs[] = {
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
     "continue a branch of periodic orbits or (--of equilibrium) of "
     "equilibria"},
    {"fit", cli_cmd_fit,
     "fit unmeasured parameters to observed regimes, band edges, "
     "amplitudes"},
    {"curve", cli_cmd_curve,
     "a curve of Hopf, torus (NS), fold or flip points in (nu, KEY)"},
};

const size_t cli_n_verbs = sizeof cli_verbs / sizeof cli_verbs[0];

void cli_unknown_verb(const char *name, char *msg, size_t cap) {
  size_t pos =
      (size_t)snprintf(msg, cap, "unknown verb '%.200s' (accepted: ", name);
  for (size_t i = 0; i < cli_n_verbs && pos < cap; i++)
    pos += (size_t)snprintf(msg + pos, cap - pos, "%s%s", i ? ", " : "",
                            cli_verbs[i].name);
  if (pos < cap)
    snprintf(msg + pos, cap - pos, ")");
  cli_escape_controls(msg, cap);
}
