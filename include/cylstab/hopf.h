/* cylstab/hopf.h — Hopf points of an equilibrium branch along the
 * parameter p of a cylstab_ode: detection of complex pairs crossing
 * Re = 0, refinement, transversality and the first Lyapunov coefficient l1
 * (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed., eq. (10.62)
 * form with the second and third derivatives of the right-hand side).
 *
 * (Interface agreed between the stability and periodic-orbit work; the
 * implementation lives in src/hopf.c.) */
#ifndef CYLSTAB_HOPF_H
#define CYLSTAB_HOPF_H

#include "cylstab/errors.h"
#include "cylstab/ode.h"

#include <stddef.h>

#define CYLSTAB_HOPF_MAX_N 16

typedef struct cylstab_hopf_point {
  double p;          /* parameter at the crossing (nu_H for the cylinder) */
  double omega;      /* Im lambda at the crossing, 1/tau */
  double dre_dp;     /* d(Re lambda)/dp: transversality */
  int secondary;     /* 1: another pair already had Re > 0 there */
  double l1;         /* first Lyapunov coefficient */
  int supercritical; /* 1 if l1 < 0, 0 if l1 > 0 */
  int mode;          /* cylinder: CYLSTAB_MODE_*; -1 for other systems */
  size_t n;
  double x[CYLSTAB_HOPF_MAX_N];    /* the equilibrium at p */
  double q_re[CYLSTAB_HOPF_MAX_N]; /* critical eigenvector q, A q = i w q, */
  double q_im[CYLSTAB_HOPF_MAX_N]; /* normalized <q, q> = 1 */
} cylstab_hopf_point;

#endif
