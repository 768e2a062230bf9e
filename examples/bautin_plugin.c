/* The Bautin (generalized Hopf) normal form as a model for the command
 * line (cylstab/core/plugin.h): in polar coordinates
 * r' = r (beta1 + beta2 r^2 - r^4), theta' = 1, that is
 *
 *   x' = beta1 x - y + (beta2 - r^2) r^2 x
 *   y' = x + beta1 y + (beta2 - r^2) r^2 y,   r^2 = x^2 + y^2.
 *
 * The origin has a Hopf point at beta1 = 0 (omega 1) whose first Lyapunov
 * coefficient has the sign of beta2: subcritical for beta2 > 0,
 * supercritical for beta2 < 0, degenerate (the GH point) at beta2 = 0.
 *
 *   cylstab continue --of equilibrium --model ./bautin_plugin.so \
 *       --par beta1 --range -1:1 --par0 -0.5 --set beta2=0.5 --out b.csv
 *
 * finds H1 at beta1 = 0 with l1 > 0 (l1 = 2 beta2 in hopf.h's
 * normalization). */
#include <cylstab/core/plugin.h>

static const char *const state_names[] = {"x", "y"};
static const char *const par_names[] = {"beta1", "beta2"};
static const double par_default[] = {-0.5, -1.0};

static int rhs(double t, const double *u, const double *par, double *f) {
  (void)t;
  double x = u[0], y = u[1], r2 = x * x + y * y;
  double g = par[0] + (par[1] - r2) * r2;
  f[0] = g * x - y;
  f[1] = x + g * y;
  return 0;
}

static const cylstab_plugin bautin = {"bautin",  2,           2,   state_names,
                                      par_names, par_default, rhs, NULL};

const cylstab_plugin *cylstab_plugin_get(void) { return &bautin; }
