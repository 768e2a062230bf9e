/* A user's own ODE through cylstab's public API: the Brusselator
 *
 *   x' = a - (b + 1) x + x^2 y,   y' = b x - x^2 y,
 *
 * with the parameter b varied and a fixed (a = 1.5 here, or argv[1]).
 *
 * Closed forms (derived in docs/library.md, section "A worked example"):
 * the equilibrium is (a, b/a); its Jacobian has trace b - 1 - a^2 and
 * determinant a^2, so a Hopf point sits at b_H = 1 + a^2 with frequency
 * omega = a and d(Re lambda)/db = 1/2; with the normalization of
 * <cylstab/core/hopf.h>, the first Lyapunov coefficient there is
 *
 *   l1 = -(a^2 + 2) / (2 a (2 a^2 + 1))   (< 0: supercritical).
 *
 * The program finds the Hopf point along b (cylstab_hopf_scan) and its l1,
 * starts a periodic orbit from it (cylstab_periodic_guess_hopf,
 * cylstab_periodic_solve), continues the branch of orbits in b
 * (cylstab_continue) and prints every orbit with its Floquet multipliers.
 * It exits 1 if the Hopf point is not within 1e-8 of b_H, if l1 is not
 * within 1e-4 (relative) of the closed form, or if a solver fails.
 *
 * Build against an installed cylstab:
 *   cc -std=c11 brusselator.c $(pkg-config --cflags --libs cylstab) -lm -o
 * brusselator
 */
#include <cylstab.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

/* The right-hand side: p is b, user points to a. */
static int rhs(double t, const double *y, double b, double *f, void *user) {
  (void)t;
  double a = *(const double *)user;
  f[0] = a - (b + 1.0) * y[0] + y[0] * y[0] * y[1];
  f[1] = b * y[0] - y[0] * y[0] * y[1];
  return 0;
}

/* Its Jacobian, column major: jac[i + 2 j] = d f_i / d y_j. */
static int jac(double t, const double *y, double b, double *J, void *user) {
  (void)t;
  (void)user;
  J[0] = -(b + 1.0) + 2.0 * y[0] * y[1];
  J[1] = b - 2.0 * y[0] * y[1];
  J[2] = y[0] * y[0];
  J[3] = -y[0] * y[0];
  return 0;
}

/* A failed call: say where and why, exit 1. */
static int fail(const char *what, int status, const cylstab_diag *d) {
  fprintf(stderr, "brusselator: %s: %s (%s: %s)\n", what,
          cylstab_strerror(status), d->where, d->message);
  return 1;
}

int main(int argc, char **argv) {
  double a = argc > 1 ? strtod(argv[1], NULL) : 1.5;
  if (!(a > 0.0) || !isfinite(a)) {
    fprintf(stderr, "brusselator: a must be a positive number\n");
    return 2;
  }
  printf("cylstab %s (headers %s), Brusselator a = %g\n", cylstab_version(),
         CYLSTAB_VERSION_STRING, a);

  cylstab_ode ode = {0};
  ode.n = 2;
  ode.rhs = rhs;
  ode.jac = jac;
  ode.user = &a;

  /* 1. The Hopf point along b: the eigenvalues on a grid of 11 values of b
   * in [b_H - 0.37, b_H + 0.61] (not centred, so that b_H is no grid
   * point), the crossing refined by Brent's method; the equilibrium is
   * followed by the built-in Newton solve (eq_fn NULL) from a guess at the
   * low end. */
  const double b_h = 1.0 + a * a;
  const double l1_closed = -(a * a + 2.0) / (2.0 * a * (2.0 * a * a + 1.0));
  const double b_lo = b_h - 0.37, b_hi = b_h + 0.61;
  double x0[2] = {a, b_lo / a};
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  cylstab_hopf_point hp[4];
  size_t n_hopf = 0;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_hopf_scan(&ode, b_lo, b_hi, 11, NULL, NULL, x0, &ho, hp, 4,
                             &n_hopf, &d);
  if (st != CYLSTAB_OK)
    return fail("cylstab_hopf_scan", st, &d);
  if (n_hopf != 1) {
    fprintf(stderr, "brusselator: %zu Hopf points in [%g, %g], expected 1\n",
            n_hopf, b_lo, b_hi);
    return 1;
  }
  const cylstab_hopf_point *h = &hp[0];
  double err_b = fabs(h->p - b_h);
  double err_l1 = fabs(h->l1 - l1_closed) / fabs(l1_closed);
  printf("Hopf point: b = %.15g (closed form 1 + a^2 = %.15g, error %.2g)\n",
         h->p, b_h, err_b);
  printf("  omega = %.15g (closed form a: error %.2g), d(Re lambda)/db = "
         "%.10g (1/2)\n",
         h->omega, fabs(h->omega - a), h->dre_dp);
  printf("  l1 = %.12g (closed form %.12g, relative error %.2g), %s\n", h->l1,
         l1_closed, err_l1, h->supercritical ? "supercritical" : "subcritical");

  /* 2. A periodic orbit next to the Hopf point: the normal-form guess at
   * b_H + 0.01 (a stable cycle exists for b > b_H, since l1 < 0), solved by
   * multiple shooting. */
  cylstab_periodic_opts po;
  cylstab_periodic_opts_default(&po);
  cylstab_shooter *s = NULL;
  st = cylstab_shooter_create(&ode, &po, &s, &d);
  if (st != CYLSTAB_OK)
    return fail("cylstab_shooter_create", st, &d);
  cylstab_orbit orb;
  st = cylstab_periodic_guess_hopf(h, b_h + 0.01, po.segments, &orb, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(s, &orb, &d);
  if (st != CYLSTAB_OK) {
    cylstab_shooter_free(s);
    return fail("the orbit at b_H + 0.01", st, &d);
  }
  /* Near the Hopf point the normal form predicts the nontrivial multiplier
   * exp(-2 alpha T), alpha = d(Re lambda)/db (b - b_H): leading order only,
   * printed for comparison. */
  double mu_nf = exp(-2.0 * h->dre_dp * (orb.p - h->p) * orb.period);
  printf("orbit at b = %.6g: period %.10g (2 pi / omega = %.10g), residual "
         "%.2g\n",
         orb.p, orb.period, 2.0 * PI / h->omega, orb.residual);
  for (size_t i = 0; i < orb.n; i++)
    printf("  multiplier %zu: %+.10f %+.10fi%s\n", i, orb.mult_re[i],
           orb.mult_im[i], i == orb.trivial ? "  (trivial)" : "");
  printf("  normal form: nontrivial multiplier ~ exp(-2 alpha T) = %.6f\n",
         mu_nf);

  /* 3. The branch of orbits from there, away from the Hopf point to
   * b = b_H + 1 (EP), with the Hopf point itself as its zero-amplitude end
   * (H; shooting an orbit of amplitude -> 0 is degenerate, so the branch
   * is not continued into it). */
  cylstab_cont_opts co;
  cylstab_cont_opts_default(b_h, b_h + 1.0, &co);
  co.direction = +1;
  cylstab_branch br;
  st = cylstab_continue(s, &orb, &co, &br, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_branch_add_hopf(s, h, &br, &d);
  if (st != CYLSTAB_OK) {
    cylstab_branch_free(&br);
    cylstab_shooter_free(s);
    return fail("cylstab_continue", st, &d);
  }
  printf("branch: %zu orbits\n", br.n);
  printf("%-5s %12s %12s %12s %14s %14s %s\n", "label", "b", "period", "x_amp",
         "mu_1", "|mu_2|", "stable");
  double worst_trivial = 0.0;
  int h_end = 0;
  for (size_t i = 0; i < br.n; i++) {
    const cylstab_cont_point *pt = &br.pts[i];
    const cylstab_orbit *o = &pt->orbit;
    size_t other = o->trivial == 0 ? 1 : 0;
    printf("%-5s %12.8f %12.8f %12.8f %+14.10f %14.10f %s\n",
           cylstab_point_type_name(pt->type), o->p, o->period,
           0.5 * (o->xmax[0] - o->xmin[0]), o->mult_re[o->trivial],
           hypot(o->mult_re[other], o->mult_im[other]),
           o->stable ? "yes" : "no");
    if (pt->type == CYLSTAB_PT_H)
      h_end = 1;
    else
      worst_trivial = fmax(worst_trivial, o->trivial_error);
  }
  int reached = br.end_status[1] == CYLSTAB_OK;
  if (!reached)
    fprintf(stderr, "brusselator: the branch stopped: %s\n", br.end_reason[1]);
  printf("worst |mu_trivial - 1| on the branch: %.2g; %s\n", worst_trivial,
         h_end ? "starts on the Hopf point (H)" : "no Hopf end");
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
  if (!reached)
    return 1;

  /* The checks: location to 1e-8 (refined to a bracket of 1e-10 with the
   * analytic Jacobian), l1 to 1e-4 (second and third derivatives by finite
   * differences of the right-hand side). */
  int ok = err_b < 1e-8 && err_l1 < 1e-4;
  printf("%s: Hopf point error %.2g (< 1e-8), l1 relative error %.2g "
         "(< 1e-4)\n",
         ok ? "ok" : "FAILED", err_b, err_l1);
  return ok ? 0 : 1;
}
