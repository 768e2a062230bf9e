/* Helpers shared by the core's test files. Every tests/core/test_*.c is
 * its own binary linked only against the core library and cmocka, so
 * everything here is static inline (no warning where a file does not use a
 * helper). Include after <cmocka.h>. */
#ifndef CYLSTAB_TESTS_SUPPORT_CORE_H
#define CYLSTAB_TESTS_SUPPORT_CORE_H

#include "cylstab/core/integrate.h"
#include "cylstab/core/ode.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A case that cannot run on this machine because it lacks what the case
 * needs (what: "no MPI (mpicc, mpirun)", ...). Under CI (CI=true, where
 * .ci/run installs everything the suite uses) a failure; elsewhere the
 * case says why and is skipped (counted as skipped by tests/summary.sh).
 * Slow cases are not skipped: they live in tests/slow/ (make test-slow).
 * Call first in the case. */
static inline void support_unavailable(const char *what) {
  const char *ci = getenv("CI");
  if (ci != NULL && strcmp(ci, "true") == 0)
    fail_msg("%s: CI installs what every case needs (.ci/run), so this case "
             "may not be skipped there",
             what);
  print_message("skipped: %s\n", what);
  skip();
}

/* An ode of dimension n with right-hand side rhs and user data user; every
 * other field zero (no Jacobian, p = 0, no switches, every component
 * bounded, no names). */
static inline cylstab_ode support_ode(size_t n, cylstab_rhs_fn rhs,
                                      void *user) {
  cylstab_ode ode;
  memset(&ode, 0, sizeof ode);
  ode.n = n;
  ode.rhs = rhs;
  ode.user = user;
  return ode;
}

#define SUPPORT_PI 3.14159265358979323846

/* The domain x > 0 (a chart singular at x = 0, say): with
 * support_harmonic_rhs from (1, 0), x = cos t leaves it at t = pi/2. */
static inline int support_half_plane_domain(const double *y, double p,
                                            void *user) {
  (void)p;
  (void)user;
  return !(y[0] > 0.0);
}

/* max_i |a[i] - b[i]| */
static inline double support_max_diff(const double *a, const double *b,
                                      size_t n) {
  double d = 0.0;
  for (size_t i = 0; i < n; i++)
    d = fmax(d, fabs(a[i] - b[i]));
  return d;
}

/* x'' = -x: exact solution cos t. */
static inline int support_harmonic_rhs(double t, const double *y, double p,
                                       double *f, void *user) {
  (void)t;
  (void)p;
  (void)user;
  f[0] = y[1];
  f[1] = -y[0];
  return 0;
}

/* y' = y */
static inline int support_exponential_rhs(double t, const double *y, double p,
                                          double *f, void *user) {
  (void)t;
  (void)p;
  (void)user;
  f[0] = y[0];
  return 0;
}

/* Hopf normal form x' = p x - w y - x r^2, y' = w x + p y - y r^2, w =
 * *(double *)user: the cycle r = sqrt(p) for p > 0, period 2 pi / w,
 * multipliers 1, exp(-2 p T), born at p = 0. */
static inline int support_hopf_nf_rhs(double t, const double *y, double p,
                                      double *f, void *user) {
  (void)t;
  double w = *(const double *)user;
  double r2 = y[0] * y[0] + y[1] * y[1];
  f[0] = p * y[0] - w * y[1] - y[0] * r2;
  f[1] = w * y[0] + p * y[1] - y[1] * r2;
  return 0;
}

/* x'' = -x like support_harmonic_rhs, but the right-hand side refuses
 * p <= 0 (returns non-zero), as a model singular at p = 0 does: the error
 * paths of the solvers. */
static inline int support_refusing_rhs(double t, const double *y, double p,
                                       double *f, void *user) {
  if (!(p > 0.0))
    return 1;
  return support_harmonic_rhs(t, y, p, f, user);
}

#endif
