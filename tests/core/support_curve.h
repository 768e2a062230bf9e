/* Helpers of the tests of two-parameter curves (test_curve.c and its slow
 * cases in ../slow/test_curve.c): the second parameter q and its setter,
 * the curve problem, the starts (a Hopf point, a special point of a branch
 * of cycles), runs, labels, the residual check, and the two systems with
 * cycles known exactly that both files use (the NS and the PD one).
 * Include after <cmocka.h> and support_core.h. */
#ifndef CYLSTAB_TESTS_SUPPORT_CURVE_H
#define CYLSTAB_TESTS_SUPPORT_CURVE_H

#include "cylstab/core/continuation.h"
#include "cylstab/core/curve.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/periodic.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

/* The second parameter, set by the curve through set_q. */
typedef struct qpar {
  double q;
  double q_refuse; /* set_q refuses q above this (HUGE_VAL: never) */
  size_t calls;
} qpar;

static inline int set_q(void *user, double q) {
  qpar *u = user;
  u->calls++;
  if (q > u->q_refuse)
    return 1;
  u->q = q;
  return 0;
}

static inline cylstab_curve_problem problem(cylstab_ode ode, double q) {
  cylstab_curve_problem pb;
  memset(&pb, 0, sizeof pb);
  pb.ode = ode;
  pb.set_q = set_q;
  pb.q = q;
  return pb;
}

/* The single Hopf point of ode along p in [a, b] at the current q (the
 * one-parameter scan of hopf.h). */
static inline cylstab_hopf_point hopf_start(const cylstab_ode *ode, double a,
                                            double b, const double *x0) {
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  cylstab_hopf_point h[4];
  size_t nf = 0;
  cylstab_diag d;
  int st = cylstab_hopf_scan(ode, a, b, 21, NULL, NULL, x0, &ho, h, 4, &nf, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "hopf scan: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  assert_int_equal(nf, 1);
  return h[0];
}

static inline void run_hopf(const cylstab_curve_problem *pb,
                            const cylstab_hopf_point *h,
                            const cylstab_curve_opts *co, cylstab_curve *c) {
  cylstab_diag d;
  int st = cylstab_curve_hopf(pb, h, co, c, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "hopf curve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
}

static inline const cylstab_curve_point *find_label(const cylstab_curve *c,
                                                    int label, size_t nth) {
  for (size_t i = 0; i < c->n; i++)
    if (c->pts[i].label == label && nth-- == 0)
      return &c->pts[i];
  return NULL;
}

static inline size_t count_label(const cylstab_curve *c, int label) {
  size_t k = 0;
  for (size_t i = 0; i < c->n; i++)
    k += c->pts[i].label == label;
  return k;
}

/* Every point the curve reports meets newton_tol (the library's own
 * check, asserted for every curve of this file). */
static inline void assert_residuals(const cylstab_curve *c, double tol) {
  for (size_t i = 0; i < c->n; i++)
    assert_true(c->pts[i].residual <= tol);
}

static inline void print_ends(const char *name, const cylstab_curve *c) {
  for (int k = 0; k < 2; k++)
    fprintf(stderr, "%s: direction %d ended %s: %s\n", name, k ? 1 : -1,
            cylstab_curve_end_name(c->end[k]), c->end_reason[k]);
}

/* ---- cycles
 * ------------------------------------------------------------------ */

static inline cylstab_shooter *shooter(const cylstab_ode *ode) {
  cylstab_periodic_opts po;
  cylstab_periodic_opts_default(&po);
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  assert_int_equal(cylstab_shooter_create(ode, &po, &s, &d), CYLSTAB_OK);
  return s;
}

/* The first special point of the given type on the branch through the
 * orbit found from a simulation at p0, continued over [a, b] in dir. */
static inline cylstab_cont_point branch_point(const cylstab_ode *ode, double p0,
                                              const double *y0, double a,
                                              double b, int dir, int type) {
  cylstab_shooter *s = shooter(ode);
  cylstab_orbit o;
  cylstab_diag d;
  memset(&o, 0, sizeof o);
  int st = cylstab_periodic_guess_sim(s, p0, y0, &o, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(s, &o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "orbit: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  cylstab_cont_opts cop;
  cylstab_cont_opts_default(a, b, &cop);
  cop.direction = dir;
  cylstab_branch br;
  assert_int_equal(cylstab_continue(s, &o, &cop, &br, &d), CYLSTAB_OK);
  cylstab_cont_point pt;
  memset(&pt, 0, sizeof pt);
  int found = 0;
  for (size_t i = 0; i < br.n && !found; i++)
    if (br.pts[i].type == type) {
      pt = br.pts[i];
      found = 1;
    }
  assert_true(found);
  assert_true(pt.located);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
  return pt;
}

static inline void run_cycle(const cylstab_curve_problem *pb, int kind,
                             const cylstab_cont_point *start,
                             const cylstab_curve_opts *co, cylstab_curve *c) {
  cylstab_diag d;
  int st = cylstab_curve_cycle(pb, kind, start, co, c, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "cycle curve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
}

/* ---- Neimark-Sacker: two Hopf normal forms, made two-parameter -----------
 * r' = r (p - r^2), th1' = 1;  rho' = rho (r^2 - a - rho^2), th2' = w2,
 * a = p + q + (p - 1)^2 - 3/2, w2 = 1.05 + 0.15 p. The cycle r = sqrt(p),
 * rho = 0 (period 2 pi) has multipliers 1, e^{-4 pi p} and
 * e^{2 pi (p - a)} e^{+-2 pi i w2}: NS where p = a, i.e. on the parabola
 * q = 3/2 - (p - 1)^2, with the angle 2 pi (0.05 + 0.15 p); q has its
 * maximum (fold) at p = 1, the angle passes pi/2 (R4) at p = 4/3 and
 * 2 pi/3 (R3) at p = 17/9. */
static inline int ns_rhs(double t, const double *y, double p, double *f,
                         void *user) {
  (void)t;
  double q = ((const qpar *)user)->q;
  double a = p + q + (p - 1.0) * (p - 1.0) - 1.5, w2 = 1.05 + 0.15 * p;
  double r2 = y[0] * y[0] + y[1] * y[1];
  double g = r2 - a - (y[2] * y[2] + y[3] * y[3]);
  f[0] = y[0] * (p - r2) - y[1];
  f[1] = y[1] * (p - r2) + y[0];
  f[2] = y[2] * g - w2 * y[3];
  f[3] = y[3] * g + w2 * y[2];
  return 0;
}

static inline cylstab_cont_point ns_start(qpar *u, cylstab_ode *ode) {
  *ode = support_ode(4, ns_rhs, u);
  const double y0[4] = {1.0, 0.0, 0.01, 0.0};
  return branch_point(ode, 1.7, y0, 1.3, 1.7, -1, CYLSTAB_PT_NS);
}

/* ---- period doubling on a Moebius band ------------------------------------
 * Cycle r = 1, z = 0 of theta' = 1 (cylindrical coordinates), with the
 * deviation d = (r - 1, z) driven by
 *   d' = (J/2 + R(theta/2) diag(a, b) R(theta/2)^T) d - |d|^2 d,
 * J the rotation generator: in the frame e = R(theta/2)^T d that turns by
 * half a revolution per period, e' = diag(a, b) e - |e|^2 e, so after one
 * period d returns rotated by pi: multipliers -e^{2 pi a}, -e^{2 pi b} (and
 * 1). R D R^T = (a+b)/2 I + (a-b)/2 [[cos, sin], [sin, -cos]] (theta) is
 * smooth. With a = p + q^2/2 - 1, b = -1: PD on p = 1 - q^2/2. To 1e-7. */
static inline int pd_rhs(double t, const double *y, double p, double *f,
                         void *user) {
  (void)t;
  double q = ((const qpar *)user)->q;
  double a = p + 0.5 * q * q - 1.0, b = -1.0;
  double r = hypot(y[0], y[1]), c = y[0] / r, s = y[1] / r;
  double d1 = r - 1.0, d2 = y[2], dd = d1 * d1 + d2 * d2;
  double h = 0.5 * (a + b), k = 0.5 * (a - b);
  double rp = (h + k * c) * d1 + (-0.5 + k * s) * d2 - dd * d1;
  double zp = (0.5 + k * s) * d1 + (h - k * c) * d2 - dd * d2;
  f[0] = rp * c - y[1];
  f[1] = rp * s + y[0];
  f[2] = zp;
  return 0;
}

#endif
