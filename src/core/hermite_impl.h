/* Private: the cubic Hermite interpolant of one step, shared by the
 * classifier (extrema between samples) and the map (the roll section). */
#ifndef CYLSTAB_HERMITE_IMPL_H
#define CYLSTAB_HERMITE_IMPL_H

/* Value at s in [0, 1] of the cubic with values ya, yb and derivatives fa,
 * fb (per unit time) at the ends of a step of length H. */
static inline double cylstab_hermite(double s, double H, double ya, double fa,
                                     double yb, double fb) {
  double h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
  double h10 = s * (1.0 - s) * (1.0 - s);
  double h01 = s * s * (3.0 - 2.0 * s);
  double h11 = s * s * (s - 1.0);
  return h00 * ya + h10 * H * fa + h01 * yb + h11 * H * fb;
}

#endif
