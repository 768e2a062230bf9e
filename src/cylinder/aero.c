/* Aerodynamic tables of docs/model.md section 3. */
#include "cylstab/cylinder/aero.h"

#include "cylstab/core/errors.h"

#include <math.h>
#include <string.h>

/* Printed polynomials for beta >= 0 (coefficients of 1, b, b^2, b^3, b^4). */
static const double inner_printed[3][5] = {
    {0.962, 0.0, 12.1, 0.0, -75.0}, /* cxa */
    {0.0, -4.187, 0.0, 19.5, 0.0},  /* cza */
    {0.0, -2.553, 0.0, 14.2, 0.0},  /* my  */
};
static const double middle_printed[3][5] = {
    {15.861, -145.0, 478.0, -514.0, 0.0},
    {22.47, -236.0, 792.0, -877.0, 0.0},
    {1.396, -21.73, 84.6, -107.0, 0.0},
};
static const double outer_printed[3][5] = {
    {1.303, 0.0, 2.93, 0.0, -2.4},
    {0.0, -2.148, 0.0, 2.3, 0.0},
    {0.0, -1.189, 0.0, -0.33, 0.0},
};

/* cxa is even, cza and my are odd. */
static const int parity[3] = {0, 1, 1};

/* k-th derivative (k <= 4) of the polynomial at s. */
static double poly_deriv(const double c[5], double s, int k) {
  /* falling factorial weights: d^k/ds^k s^m = m!/(m-k)! s^(m-k) */
  double sum = 0.0;
  for (int m = 4; m >= k; m--) {
    double w = 1.0;
    for (int j = 0; j < k; j++)
      w *= (double)(m - j);
    sum = sum * s + w * c[m];
  }
  return sum;
}

static void set_poly(cylstab_aero_poly *p, double shift, const double c[5]) {
  p->shift = shift;
  memcpy(p->c, c, sizeof p->c);
}

/* Cubic in s = b - a on [a, a+h] with value/slope (f0, d0) at a and
 * (f1, d1) at a+h. */
static void hermite(double a, double h, double f0, double d0, double f1,
                    double d1, cylstab_aero_poly *p) {
  double c[5] = {f0, d0, 0.0, 0.0, 0.0};
  double delta = (f1 - f0) / h;
  c[2] = (3.0 * delta - 2.0 * d0 - d1) / h;
  c[3] = (d0 + d1 - 2.0 * delta) / (h * h);
  set_poly(p, a, c);
}

int cylstab_aero_init(cylstab_aero_kind kind, double cxa0, double cza_b,
                      double my_b, cylstab_aero *out) {
  memset(out, 0, sizeof *out);
  out->kind = kind;
  switch (kind) {
  case CYLSTAB_AERO_LINEAR: {
    const double lin[3][5] = {
        {cxa0, 0, 0, 0, 0}, {0, cza_b, 0, 0, 0}, {0, my_b, 0, 0, 0}};
    for (int c = 0; c < 3; c++)
      for (int s = 0; s < 3; s++)
        set_poly(&out->seg[c][s], 0.0, lin[c]);
    return CYLSTAB_OK;
  }
  case CYLSTAB_AERO_PRINTED:
  case CYLSTAB_AERO_PIECEWISE:
    for (int c = 0; c < 3; c++) {
      set_poly(&out->seg[c][0], 0.0, inner_printed[c]);
      set_poly(&out->seg[c][2], 0.0, outer_printed[c]);
      if (kind == CYLSTAB_AERO_PRINTED) {
        set_poly(&out->seg[c][1], 0.0, middle_printed[c]);
      } else {
        const double a = CYLSTAB_AERO_B1, b = CYLSTAB_AERO_B2;
        hermite(a, b - a, poly_deriv(inner_printed[c], a, 0),
                poly_deriv(inner_printed[c], a, 1),
                poly_deriv(outer_printed[c], b, 0),
                poly_deriv(outer_printed[c], b, 1), &out->seg[c][1]);
      }
    }
    return CYLSTAB_OK;
  }
  return CYLSTAB_ERR_INPUT;
}

static int segment_of(double ab) {
  if (ab < CYLSTAB_AERO_B1)
    return 0;
  if (ab <= CYLSTAB_AERO_B2)
    return 1;
  return 2;
}

void cylstab_aero_eval(const cylstab_aero *aero, double beta, int order,
                       double d[3][CYLSTAB_AERO_MAX_ORDER + 1]) {
  double ab = fabs(beta);
  double sg = beta < 0.0 ? -1.0 : 1.0;
  int seg = segment_of(ab);
  if (order > CYLSTAB_AERO_MAX_ORDER)
    order = CYLSTAB_AERO_MAX_ORDER;
  for (int c = 0; c < 3; c++) {
    const cylstab_aero_poly *p = &aero->seg[c][seg];
    double s = ab - p->shift;
    for (int k = 0; k <= CYLSTAB_AERO_MAX_ORDER; k++) {
      if (k > order) {
        d[c][k] = 0.0;
        continue;
      }
      /* f(beta) = sg^parity F(|beta|)  =>  f^(k) = sg^(parity+k) F^(k) */
      double v = poly_deriv(p->c, s, k);
      d[c][k] = ((parity[c] + k) % 2 == 1) ? sg * v : v;
    }
  }
}

/* Value of a piece at s: Horner from the top, the same operations (and so
 * the same result) as poly_deriv(c, s, 0), without its loops. */
static double poly_value(const double c[5], double s) {
  return (((c[4] * s + c[3]) * s + c[2]) * s + c[1]) * s + c[0];
}

void cylstab_aero_coeffs(const cylstab_aero *aero, double beta, double out[3]) {
  double ab = fabs(beta);
  double sg = beta < 0.0 ? -1.0 : 1.0;
  int seg = segment_of(ab);
  const cylstab_aero_poly *px = &aero->seg[CYLSTAB_AERO_CXA][seg];
  const cylstab_aero_poly *pz = &aero->seg[CYLSTAB_AERO_CZA][seg];
  const cylstab_aero_poly *pm = &aero->seg[CYLSTAB_AERO_MY][seg];
  /* cxa even, cza and my odd (parity[]) */
  out[CYLSTAB_AERO_CXA] = poly_value(px->c, ab - px->shift);
  out[CYLSTAB_AERO_CZA] = sg * poly_value(pz->c, ab - pz->shift);
  out[CYLSTAB_AERO_MY] = sg * poly_value(pm->c, ab - pm->shift);
}

void cylstab_aero_eval1(const cylstab_aero *aero, double beta, double v[3],
                        double d1[3]) {
  double ab = fabs(beta);
  double sg = beta < 0.0 ? -1.0 : 1.0;
  int seg = segment_of(ab);
  for (int c = 0; c < 3; c++) {
    const cylstab_aero_poly *p = &aero->seg[c][seg];
    const double *k = p->c;
    double s = ab - p->shift;
    /* poly_deriv(c, s, 0) and (c, s, 1), the same operations unrolled */
    double f0 = poly_value(k, s);
    double f1 = ((4.0 * k[4] * s + 3.0 * k[3]) * s + 2.0 * k[2]) * s + k[1];
    v[c] = parity[c] == 1 ? sg * f0 : f0;
    d1[c] = parity[c] == 0 ? sg * f1 : f1;
  }
}

const char *cylstab_aero_kind_name(cylstab_aero_kind kind) {
  switch (kind) {
  case CYLSTAB_AERO_PIECEWISE:
    return "piecewise";
  case CYLSTAB_AERO_PRINTED:
    return "printed";
  case CYLSTAB_AERO_LINEAR:
    return "linear";
  }
  return "unknown";
}

int cylstab_aero_kind_parse(const char *name, cylstab_aero_kind *out) {
  static const cylstab_aero_kind kinds[] = {
      CYLSTAB_AERO_PIECEWISE, CYLSTAB_AERO_PRINTED, CYLSTAB_AERO_LINEAR};
  for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
    if (strcmp(name, cylstab_aero_kind_name(kinds[i])) == 0) {
      *out = kinds[i];
      return CYLSTAB_OK;
    }
  }
  return CYLSTAB_ERR_INPUT;
}

int cylstab_aero_is_discontinuous(const cylstab_aero *aero) {
  return aero->kind == CYLSTAB_AERO_PRINTED;
}
