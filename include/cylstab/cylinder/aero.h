/* cylstab/cylinder/aero.h — aerodynamic coefficients of the cylinder with
 * stabilizer as functions of the sideslip angle beta (docs/model.md section 3).
 *
 *   cxa(beta): drag, even;  cza(beta): crosswind force, odd;
 *   my(beta):  yaw moment, odd.
 *
 * Three tables:
 *   CYLSTAB_AERO_PIECEWISE (default) inner and outer polynomials as printed,
 *       middle segments 0.27 <= |beta| <= 0.34 the cubic Hermite interpolants
 *       matching value and slope of the inner polynomial at 0.27 and of the
 *       outer one at 0.34 (computed here, C^1 everywhere);
 *   CYLSTAB_AERO_PRINTED   exactly the printed polynomials (jumps at 0.27 and
 *       0.34; the negative-side cxa by symmetry, the printed one is a typo);
 *   CYLSTAB_AERO_LINEAR    cxa = cxa0, cza = cza_b*beta, my = my_b*beta.
 */
#ifndef CYLSTAB_CYLINDER_AERO_H
#define CYLSTAB_CYLINDER_AERO_H

#include <stddef.h>

typedef enum cylstab_aero_kind {
  CYLSTAB_AERO_PIECEWISE = 0,
  CYLSTAB_AERO_PRINTED = 1,
  CYLSTAB_AERO_LINEAR = 2
} cylstab_aero_kind;

enum { CYLSTAB_AERO_CXA = 0, CYLSTAB_AERO_CZA = 1, CYLSTAB_AERO_MY = 2 };

/* Sub-range boundaries of the measured tables, |beta| in rad. */
#define CYLSTAB_AERO_B1 0.27
#define CYLSTAB_AERO_B2 0.34

/* Highest derivative cylstab_aero_eval can return. */
#define CYLSTAB_AERO_MAX_ORDER 3

/* One polynomial piece, in the local variable s = |beta| - shift. */
typedef struct cylstab_aero_poly {
  double shift;
  double c[5]; /* c[0] + c[1] s + ... + c[4] s^4 */
} cylstab_aero_poly;

/* A table ready for evaluation. Built by cylstab_aero_init; plain data, may
 * be copied freely. seg[coef][0] inner, [1] middle, [2] outer. */
typedef struct cylstab_aero {
  cylstab_aero_kind kind;
  cylstab_aero_poly seg[3][3];
} cylstab_aero;

/* Build a table. cxa0, cza_b, my_b are used by the linear table only.
 * Returns CYLSTAB_OK or CYLSTAB_ERR_INPUT for an unknown kind. */
int cylstab_aero_init(cylstab_aero_kind kind, double cxa0, double cza_b,
                      double my_b, cylstab_aero *out);

/* Coefficients at beta: out[c] for c in CXA, CZA, MY. */
void cylstab_aero_coeffs(const cylstab_aero *aero, double beta, double out[3]);

/* Coefficients and their beta-derivatives up to `order` (<= 3):
 * d[c][k] = k-th derivative of coefficient c at beta. Derivatives are those
 * of the polynomial piece that contains beta (one-sided at the jumps of the
 * printed table). */
void cylstab_aero_eval(const cylstab_aero *aero, double beta, int order,
                       double d[3][CYLSTAB_AERO_MAX_ORDER + 1]);

/* The same to order 1 without the general loops (the right-hand side of
 * the large-angle model): v[c] = d[c][0], d1[c] = d[c][1] of
 * cylstab_aero_eval, bit for bit. */
void cylstab_aero_eval1(const cylstab_aero *aero, double beta, double v[3],
                        double d1[3]);

/* Name <-> kind, for parameter files ("piecewise", "printed", "linear").
 * cylstab_aero_kind_parse returns CYLSTAB_ERR_INPUT on an unknown name. */
const char *cylstab_aero_kind_name(cylstab_aero_kind kind);
int cylstab_aero_kind_parse(const char *name, cylstab_aero_kind *out);

/* Whether the table has jumps (so integrators must locate the crossings). */
int cylstab_aero_is_discontinuous(const cylstab_aero *aero);

#endif
