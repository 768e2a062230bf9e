/* The equilibria of the cylinder: the trivial one in closed form, and the
 * search for every equilibrium in a range of sideslip angles. */
#include "cylstab/cylinder/equilibria.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int cylstab_equilibria_model_trivial(const cylstab_ode *ode, double p,
                                     double *x, void *ctx, cylstab_diag *diag) {
  (void)ode;
  if (!(p > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "nu = %g: must be > 0", p);
  cylstab_model_trivial_state(ctx, p, x);
  return CYLSTAB_OK;
}

/* Starting point for a given beta: theta, gamma from the equilibrium
 * relations of system (10) with all rates zero:
 *   theta = -R nu^2 cxa(beta),
 *   gamma (1 - R czs k) = -R nu^2 cza(beta),
 * czs with the sign of the roll term of the selected equations (czs_roll
 * for (10), the derived sign, -czs here, for the large model). Starts
 * only: the Newton solve is on the selected model. */
static void start_for_beta(const cylstab_model *m, double nu, double beta,
                           double x[CYLSTAB_NSTATE]) {
  double c[3];
  cylstab_aero_coeffs(&m->aero, beta, c);
  memset(x, 0, CYLSTAB_NSTATE * sizeof *x);
  x[CYLSTAB_THETA] = -m->R * nu * nu * c[CYLSTAB_AERO_CXA];
  double czs = m->kind == CYLSTAB_MODEL_LARGE ? -m->czs : m->czs_roll;
  double den = 1.0 - m->R * czs * m->k;
  x[CYLSTAB_GAMMA] =
      den != 0.0 ? -m->R * nu * nu * c[CYLSTAB_AERO_CZA] / den : 0.0;
  x[CYLSTAB_BETA] = beta;
}

/* The search solves the equations of motion with the yaw row divided by
 * its natural scale, the aerodynamic yaw moment R1 nu^2 (every term of
 * that row at an equilibrium, R1 nu^2 my(beta) and R1 mys k gamma with
 * gamma ~ nu^2, has that factor). The roots are the same; what changes is
 * what eq_tol bounds: the yaw moment relative to its own size instead of in
 * absolute units. Without it, near nu -> 0 where the row vanishes like
 * nu^2 (2.5e-11 at nu = 1e-5), any sideslip passed eq_tol = 1e-12 within a
 * few hundredths of a rad: 97 starts gave 97 "distinct" equilibria at nu =
 * 1e-5 (35 at 1e-4, 7 at 5e-4) where the model has the nu-independent set
 * of zeros of my(beta) (1 - R czs k) - R mys k cza(beta) (1, the trivial
 * one, with the defaults). The other rows (kinematics, and the pitch and
 * roll equations with their O(1) restoring term -theta, -gamma) keep
 * scale 1. */
typedef struct scaled_ode {
  cylstab_ode base;
  double inv_yaw; /* 1 / (R1 nu^2), or 1 where that is not a normal number */
} scaled_ode;

static int scaled_rhs(double t, const double *y, double p, double *f,
                      void *user) {
  const scaled_ode *s = user;
  int rc = s->base.rhs(t, y, p, f, s->base.user);
  f[CYLSTAB_DBETA] *= s->inv_yaw;
  return rc;
}

static int scaled_jac(double t, const double *y, double p, double *jac,
                      void *user) {
  const scaled_ode *s = user;
  (void)p;
  if (cylstab_ode_jacobian(&s->base, t, y, jac) != CYLSTAB_OK)
    return 1;
  for (size_t j = 0; j < CYLSTAB_NSTATE; j++)
    jac[CYLSTAB_DBETA + j * CYLSTAB_NSTATE] *= s->inv_yaw;
  return 0;
}

static void scaled_ode_init(const cylstab_model *model, double nu,
                            scaled_ode *s, cylstab_ode *ode) {
  cylstab_model_ode(model, nu, &s->base);
  double scale = model->R1 * nu * nu;
  s->inv_yaw = isnormal(scale) && isnormal(1.0 / scale) ? 1.0 / scale : 1.0;
  *ode = s->base;
  ode->rhs = scaled_rhs;
  ode->jac = scaled_jac;
  ode->user = s;
}

static double dist_inf(const double *a, const double *b, size_t n) {
  double d = 0.0;
  for (size_t i = 0; i < n; i++)
    d = fmax(d, fabs(a[i] - b[i]));
  return d;
}

int cylstab_equilibria_model_find(const cylstab_model *model, double nu,
                                  double beta_lo, double beta_hi,
                                  size_t n_starts,
                                  const cylstab_equilibria_opts *opts,
                                  cylstab_equilibrium *out, size_t max,
                                  size_t *n_found, size_t *n_failed,
                                  cylstab_diag *diag) {
  *n_found = 0;
  if (n_failed != NULL)
    *n_failed = 0;
  if (!(nu > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "nu = %g: must be > 0 (the model is singular at "
                            "nu = 0)",
                            nu);
  if (!(beta_lo < beta_hi) || !isfinite(beta_lo) || !isfinite(beta_hi))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "beta range [%g, %g]: empty or reversed", beta_lo,
                            beta_hi);
  if (n_starts < 2)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "equilibria", 0,
                            "need at least 2 starting points");
  cylstab_equilibria_solver *s = NULL;
  int st = cylstab_equilibria_solver_create(CYLSTAB_NSTATE, opts, &s, diag);
  if (st != CYLSTAB_OK)
    return st;
  scaled_ode sc;
  cylstab_ode ode;
  scaled_ode_init(model, nu, &sc, &ode);
  /* Collected roots (kept locally so that dedup sees all of them). */
  size_t cap = n_starts + 1, nr = 0;
  cylstab_equilibrium *roots = calloc(cap, sizeof *roots);
  if (roots == NULL) {
    cylstab_equilibria_solver_free(s);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "equilibria", 0,
                            "out of memory");
  }
  for (size_t k = 0; k <= n_starts && st == CYLSTAB_OK; k++) {
    double x0[CYLSTAB_NSTATE], x[CYLSTAB_NSTATE], r;
    if (k == n_starts)
      cylstab_model_trivial_state(model, nu, x0);
    else
      start_for_beta(model, nu,
                     beta_lo + (beta_hi - beta_lo) * (double)k /
                                   (double)(n_starts - 1),
                     x0);
    cylstab_diag d1;
    cylstab_diag_clear(&d1);
    int s1 = cylstab_equilibria_solve(s, &ode, x0, x, &r, NULL, &d1);
    if (s1 == CYLSTAB_ERR_NOCONV || s1 == CYLSTAB_ERR_RHS) {
      if (n_failed != NULL)
        (*n_failed)++;
      continue;
    }
    if (s1 != CYLSTAB_OK) {
      st = s1;
      if (diag != NULL)
        *diag = d1;
      break;
    }
    if (x[CYLSTAB_BETA] < beta_lo - opts->dedup_tol ||
        x[CYLSTAB_BETA] > beta_hi + opts->dedup_tol)
      continue;
    size_t j = 0;
    for (; j < nr; j++)
      if (dist_inf(roots[j].x, x, CYLSTAB_NSTATE) <= opts->dedup_tol)
        break;
    if (j < nr) {
      roots[j].n_starts++;
      if (r < roots[j].residual) {
        memcpy(roots[j].x, x, sizeof roots[j].x);
        roots[j].residual = r;
      }
      continue;
    }
    memcpy(roots[nr].x, x, sizeof roots[nr].x);
    roots[nr].residual = r;
    roots[nr].n_starts = 1;
    roots[nr].trivial = fabs(x[CYLSTAB_GAMMA]) <= opts->dedup_tol &&
                        fabs(x[CYLSTAB_BETA]) <= opts->dedup_tol;
    nr++;
  }
  cylstab_equilibria_solver_free(s);
  if (st == CYLSTAB_OK) {
    /* Sort by beta (insertion sort; few roots). */
    for (size_t i = 1; i < nr; i++) {
      cylstab_equilibrium t = roots[i];
      size_t j = i;
      while (j > 0 && roots[j - 1].x[CYLSTAB_BETA] > t.x[CYLSTAB_BETA]) {
        roots[j] = roots[j - 1];
        j--;
      }
      roots[j] = t;
    }
    for (size_t i = 0; i < nr && i < max; i++)
      out[i] = roots[i];
    *n_found = nr;
  }
  free(roots);
  return st;
}
