/* Fixed-step Adams-Bashforth-Moulton PECE. */
#include "cylstab/core/abm.h"

#include "cylstab/core/rk4.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* RK4 substeps per step while the history is built. */
#define ABM_START_SUBSTEPS 8

struct cylstab_abm {
  cylstab_ode ode;
  double h, bound, t;
  int k;                           /* order of the predictor */
  int filled;                      /* history entries valid (k once started) */
  double b[CYLSTAB_ABM_MAX_ORDER]; /* AB: on f_n .. f_{n-k+1} */
  double a[CYLSTAB_ABM_MAX_ORDER + 1]; /* AM: on f_{n+1}, f_n .. f_{n-k+1} */
  double *f; /* 2k rows of n, a ring stored twice: rows r .. r + k - 1 are
                f_n, f_{n-1}, ..., f_{n-k+1}, contiguous */
  int r;
  double *yp, *fp;
  cylstab_rk4 *starter; /* RK4 at h / ABM_START_SUBSTEPS for the history */
};

static double binom(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; i++)
    r = r * (double)(n - k + i) / (double)i;
  return r;
}

/* Lagrange-form coefficients from the backward-difference forms
 * y_{n+1} = y_n + h sum_i g_i nabla^i f_n (Bashforth) and
 * y_{n+1} = y_n + h sum_i gs_i nabla^i f_{n+1} (Moulton), with
 * g_i = 1 - sum_{m<i} g_m / (i + 1 - m), gs_i = -sum_{m<i} gs_m / (i + 1 - m)
 * (Hairer, Norsett, Wanner I, III.1). */
static void coefficients(int k, double *b, double *a) {
  double g[CYLSTAB_ABM_MAX_ORDER + 1], gs[CYLSTAB_ABM_MAX_ORDER + 1];
  g[0] = gs[0] = 1.0;
  for (int i = 1; i <= k; i++) {
    double s = 0.0, ss = 0.0;
    for (int m = 0; m < i; m++) {
      s += g[m] / (double)(i + 1 - m);
      ss += gs[m] / (double)(i + 1 - m);
    }
    g[i] = 1.0 - s;
    gs[i] = -ss;
  }
  for (int j = 0; j < k; j++) {
    double s = 0.0;
    for (int i = j; i < k; i++)
      s += g[i] * binom(i, j);
    b[j] = j % 2 ? -s : s;
  }
  for (int j = 0; j <= k; j++) {
    double s = 0.0;
    for (int i = j; i <= k; i++)
      s += gs[i] * binom(i, j);
    a[j] = j % 2 ? -s : s;
  }
}

int cylstab_abm_create(const cylstab_ode *ode, double h, int order,
                       double bound, cylstab_abm **out, cylstab_diag *diag) {
  *out = NULL;
  if (ode == NULL || ode->n == 0 || ode->rhs == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "abm", 0,
                            "incomplete ODE description");
  if (!(h > 0.0) || !isfinite(h))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "abm", 0,
                            "the step must be > 0 (got %g)", h);
  if (order < 2 || order > CYLSTAB_ABM_MAX_ORDER)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "abm", 0,
                            "order %d outside [2, %d]", order,
                            CYLSTAB_ABM_MAX_ORDER);
  size_t n = ode->n;
  struct cylstab_abm *it = calloc(1, sizeof *it);
  double *w = calloc((2 * (size_t)order + 2) * n, sizeof *w);
  if (it == NULL || w == NULL) {
    free(it);
    free(w);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "abm", 0, "out of memory");
  }
  /* the divergence bound is checked once per ABM step, not in the starter */
  int st =
      cylstab_rk4_create(ode, h / ABM_START_SUBSTEPS, 0.0, &it->starter, diag);
  if (st != CYLSTAB_OK) {
    free(it);
    free(w);
    return st;
  }
  it->ode = *ode;
  it->h = h;
  it->k = order;
  it->bound = bound;
  it->f = w;
  it->yp = w + 2 * (size_t)order * n;
  it->fp = it->yp + n;
  coefficients(order, it->b, it->a);
  *out = it;
  return CYLSTAB_OK;
}

void cylstab_abm_free(cylstab_abm *it) {
  if (it == NULL)
    return;
  cylstab_rk4_free(it->starter);
  free(it->f);
  free(it);
}

void cylstab_abm_set_param(cylstab_abm *it, double p) {
  it->ode.p = p;
  cylstab_rk4_set_param(it->starter, p);
}

static int rhs(struct cylstab_abm *it, double t, const double *y, double *f,
               cylstab_diag *diag) {
  if (it->ode.rhs(t, y, it->ode.p, f, it->ode.user) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_RHS, "abm", 0,
                            "right-hand side failed at t = %.10g (p = %.10g)",
                            t, it->ode.p);
  return CYLSTAB_OK;
}

/* Push f (the derivative at the new current point) onto the history. */
static void push(struct cylstab_abm *it, const double *f) {
  size_t n = it->ode.n, k = (size_t)it->k;
  it->r = it->r == 0 ? it->k - 1 : it->r - 1;
  memcpy(it->f + (size_t)it->r * n, f, n * sizeof *f);
  memcpy(it->f + ((size_t)it->r + k) * n, f, n * sizeof *f);
  if (it->filled < it->k)
    it->filled++;
}

int cylstab_abm_start(cylstab_abm *it, double t0, const double *y0,
                      cylstab_diag *diag) {
  it->filled = 0;
  it->r = 0;
  it->t = t0;
  int st = rhs(it, t0, y0, it->fp, diag);
  if (st != CYLSTAB_OK)
    return st;
  push(it, it->fp);
  return CYLSTAB_OK;
}

static int out_of_bound(const struct cylstab_abm *it, const double *y) {
  const double bound = it->bound;
  const cylstab_ode *o = &it->ode;
  if (o->domain != NULL && o->domain(y, o->p, o->user) != 0)
    return 1;
  if (!(bound > 0.0))
    return 0;
  const unsigned char *bd = o->bounded;
  int out = 0;
  for (size_t i = 0; i < o->n; i++)
    out |= (bd == NULL || bd[i]) && !(fabs(y[i]) <= bound);
  return out;
}

/* out = y + h (c0 f0 + sum_j c[j] F_j) over the k history rows F_j (f0
 * may be NULL), oldest row first and the newest values (f_n, f0) last:
 * the sum over the older history does not wait for the right-hand side
 * just evaluated, so it overlaps with it and only the last terms lie on
 * the critical path of the step. For COMBINE_REG components (system (10))
 * the sums are kept in registers; the same order of operations either
 * way. */
#define COMBINE_REG 6

static void combine(int k, size_t n, const double *restrict F,
                    const double *restrict c, double c0,
                    const double *restrict f0, const double *restrict y,
                    double h, double *restrict out) {
  if (n == COMBINE_REG) { /* spelled out: -O2 does not unroll it */
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0, a4 = 0.0, a5 = 0.0;
    for (int j = k - 1; j >= 0; j--) {
      const double cj = c[j], *restrict row = F + (size_t)j * COMBINE_REG;
      a0 += cj * row[0];
      a1 += cj * row[1];
      a2 += cj * row[2];
      a3 += cj * row[3];
      a4 += cj * row[4];
      a5 += cj * row[5];
    }
    if (f0 != NULL) {
      a0 += c0 * f0[0];
      a1 += c0 * f0[1];
      a2 += c0 * f0[2];
      a3 += c0 * f0[3];
      a4 += c0 * f0[4];
      a5 += c0 * f0[5];
    }
    out[0] = y[0] + h * a0;
    out[1] = y[1] + h * a1;
    out[2] = y[2] + h * a2;
    out[3] = y[3] + h * a3;
    out[4] = y[4] + h * a4;
    out[5] = y[5] + h * a5;
    return;
  }
  for (size_t i = 0; i < n; i++) {
    double s = 0.0;
    for (int j = k - 1; j >= 0; j--)
      s += c[j] * F[(size_t)j * n + i];
    if (f0 != NULL)
      s += c0 * f0[i];
    out[i] = y[i] + h * s;
  }
}

int cylstab_abm_step(cylstab_abm *it, double *y, cylstab_diag *diag) {
  size_t n = it->ode.n;
  const double h = it->h;
  int st;
  if (it->filled < it->k) { /* building the history */
    double Hs = h / ABM_START_SUBSTEPS;
    memcpy(it->yp, y, n * sizeof *y);
    for (int m = 0; m < ABM_START_SUBSTEPS; m++) {
      st = cylstab_rk4_step(it->starter, it->t + (double)m * Hs, it->yp, diag);
      if (st != CYLSTAB_OK)
        return st;
    }
  } else {
    /* f_n, f_{n-1}, ... contiguous (the ring stored twice) */
    const double *F = it->f + (size_t)it->r * n;
    combine(it->k, n, F, it->b, 0.0, NULL, y, h, it->yp);
    if ((st = rhs(it, it->t + h, it->yp, it->fp, diag)) != CYLSTAB_OK)
      return st;
    combine(it->k, n, F, it->a + 1, it->a[0], it->fp, y, h, it->yp);
  }
  if ((st = rhs(it, it->t + h, it->yp, it->fp, diag)) != CYLSTAB_OK)
    return st;
  memcpy(y, it->yp, n * sizeof *y);
  push(it, it->fp);
  it->t += h;
  return out_of_bound(it, y) ? CYLSTAB_DIVERGED : CYLSTAB_OK;
}

int cylstab_abm_integrate(cylstab_abm *it, double t0, long n, double *y,
                          double *t_stop, cylstab_diag *diag) {
  int st = cylstab_abm_start(it, t0, y, diag);
  for (long k = 0; k < n && st == CYLSTAB_OK; k++) {
    st = cylstab_abm_step(it, y, diag);
    if (st == CYLSTAB_DIVERGED && t_stop != NULL)
      *t_stop = it->t;
  }
  return st;
}
