/* The Brusselator as a model for the command line (cylstab/core/plugin.h):
 *
 *   x' = A - (B + 1) x + x^2 y,   y' = B x - x^2 y
 *
 * Its equilibrium (A, B / A) has a Hopf point at B = 1 + A^2 with omega =
 * A. Build it with `make` here (pkg-config finds the headers), then e.g.
 *
 *   cylstab continue --of equilibrium --model ./brusselator_plugin.so \
 *       --par B --range 1:3 --par0 1 --y0 1,1 --out bru.csv
 *
 * finds H1 at B = 2 (A = 1). */
#include <cylstab/core/plugin.h>

static const char *const state_names[] = {"x", "y"};
static const char *const par_names[] = {"A", "B"};
static const double par_default[] = {1.0, 1.5};

static int rhs(double t, const double *u, const double *par, double *f) {
  (void)t;
  double x = u[0], y = u[1], A = par[0], B = par[1];
  f[0] = A - (B + 1.0) * x + x * x * y;
  f[1] = B * x - x * x * y;
  return 0;
}

/* row major: J[i*n + j] = df_i/du_j */
static int jac(double t, const double *u, const double *par, double *J) {
  (void)t;
  double x = u[0], y = u[1], B = par[1];
  J[0] = -(B + 1.0) + 2.0 * x * y;
  J[1] = x * x;
  J[2] = B - 2.0 * x * y;
  J[3] = -x * x;
  return 0;
}

static const cylstab_plugin brusselator = {
    "brusselator", 2, 2, state_names, par_names, par_default, rhs, jac};

const cylstab_plugin *cylstab_plugin_get(void) { return &brusselator; }
