/* The large-angle model (docs/large-angle-model.md) against theory: the
 * large-amplitude pendulum and the conservation laws without air, the
 * roll-yaw reflection, the exact Jacobian against central differences, the
 * linearization against system (10) and the terms the paper's reduction
 * drops, the body rates against the rates of the rotation matrices, the
 * trivial equilibrium, reference values of an independent symbolic
 * evaluation, the agreement of small orbits with system (10), the state
 * from Euler angles against the rotation matrices, and the default start
 * without yaw spin. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/model_large.h"

#include <math.h>
#include <string.h>

#define N CYLSTAB_NSTATE
#define PI 3.14159265358979323846

/* Deterministic generator (xorshift64*), so a failure is reproducible. */
static double uniform(uint64_t *s, double lo, double hi) {
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  uint64_t r = *s * 2685821657736338717ull;
  return lo + (hi - lo) * (double)(r >> 11) / 9007199254740992.0;
}

/* The model of p with kind large (cylstab_model_init). */
static void large_init(cylstab_params *p, cylstab_model *m) {
  p->model = CYLSTAB_MODEL_LARGE;
  assert_int_equal(cylstab_model_init(p, m, NULL), CYLSTAB_OK);
  assert_int_equal(m->kind, CYLSTAB_MODEL_LARGE);
}

/* The same parameters as system (10) (kind small; czs_roll, the printed
 * sign, from the parameters). */
static cylstab_model as_small(const cylstab_model *m) {
  cylstab_model s = *m;
  s.kind = CYLSTAB_MODEL_SMALL;
  return s;
}

static void make_model(cylstab_aero_kind kind, cylstab_model *m) {
  cylstab_params p;
  cylstab_params_default(&p);
  p.aero = kind;
  p.cxa0 = 1.1;
  p.cza_b = -3.7;
  p.my_b = -2.2;
  large_init(&p, m);
}

/* No air: rho = 0, i.e. R = R1 = 0; the inertia ratio stays that of the
 * default body (Jy/(m l^2) = 0.06/(2 * 1.06^2) = 0.0267). */
static void make_airless(cylstab_model *m) {
  cylstab_params p;
  cylstab_params_default(&p);
  p.R = 0.0;
  p.R1 = 0.0;
  large_init(&p, m);
  assert_true(fabs(m->Jy_ml2 - 0.06 / (2.0 * 1.06 * 1.06)) < 1e-15);
}

static const cylstab_aero_kind kinds[3] = {
    CYLSTAB_AERO_PIECEWISE, CYLSTAB_AERO_PRINTED, CYLSTAB_AERO_LINEAR};

static void rhs_ok(const cylstab_model *m, double nu, const double *y,
                   double *f) {
  assert_int_equal(cylstab_model_large_rhs(0.0, y, nu, f, (void *)m), 0);
}

/* Classical fourth-order Runge-Kutta step of size h for any right-hand
 * side (a textbook method; the test keeps its own so that its error is the
 * known C h^4). */
static void rk4_step_fn(cylstab_rhs_fn fn, void *user, double nu, double h,
                        double *y) {
  double k1[N], k2[N], k3[N], k4[N], z[N];
  assert_int_equal(fn(0.0, y, nu, k1, user), 0);
  for (int i = 0; i < N; i++)
    z[i] = y[i] + 0.5 * h * k1[i];
  assert_int_equal(fn(0.0, z, nu, k2, user), 0);
  for (int i = 0; i < N; i++)
    z[i] = y[i] + 0.5 * h * k2[i];
  assert_int_equal(fn(0.0, z, nu, k3, user), 0);
  for (int i = 0; i < N; i++)
    z[i] = y[i] + h * k3[i];
  assert_int_equal(fn(0.0, z, nu, k4, user), 0);
  for (int i = 0; i < N; i++)
    y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

static void rk4_step(const cylstab_model *m, double nu, double h, double *y) {
  rk4_step_fn(cylstab_model_large_rhs, (void *)m, nu, h, y);
}

static void from_euler(const cylstab_model *m, double nu, const double *q,
                       double *y) {
  assert_int_equal(cylstab_model_large_from_euler(m, nu, q, y), CYLSTAB_OK);
}

static void kinematics(const cylstab_model *m, double nu, const double *y,
                       cylstab_model_large_kin *kin) {
  assert_int_equal(cylstab_model_large_kinematics(m, nu, y, kin), CYLSTAB_OK);
}

/* ---- the pendulum without air ------------------------------------------ */

/* Complete elliptic integral of the first kind K(k) = pi / (2 AGM(1, k')),
 * k' = sqrt(1 - k^2) (Abramowitz & Stegun 17.6); the AGM converges
 * quadratically, 8 rounds are far more than double precision needs. */
static double ellip_k(double k) {
  double a = 1.0, b = sqrt(1.0 - k * k);
  for (int i = 0; i < 8; i++) {
    double an = 0.5 * (a + b);
    b = sqrt(a * b);
    a = an;
  }
  return PI / (2.0 * a);
}

/* Time of the n-th downward zero crossing of gamma after tau = 0 with RK4
 * steps h. Inside the step that brackets it, Newton on the length d of one
 * RK4 step from the step's start (gamma' of the stepped state as slope):
 * the crossing is located to the accuracy of the trajectory itself. */
static double gamma_crossing(const cylstab_model *m, double nu,
                             const double *y0, double h, int n) {
  double y[N], ya[N];
  memcpy(y, y0, sizeof y);
  double t = 0.0;
  int found = 0;
  for (long s = 0; s < 10000000; s++) {
    memcpy(ya, y, sizeof ya);
    rk4_step(m, nu, h, y);
    if (ya[CYLSTAB_GAMMA] > 0.0 && y[CYLSTAB_GAMMA] <= 0.0 && ++found == n) {
      double d = h * ya[CYLSTAB_GAMMA] / (ya[CYLSTAB_GAMMA] - y[CYLSTAB_GAMMA]);
      for (int it = 0; it < 8; it++) {
        double z[N];
        memcpy(z, ya, sizeof z);
        rk4_step(m, nu, d, z);
        d -= z[CYLSTAB_GAMMA] / z[CYLSTAB_DGAMMA];
      }
      return t + d;
    }
    t += h;
  }
  fail_msg("no crossing");
  return NAN;
}

/* With R = R1 = 0 the yaw equation says Jy wy' = 0 (no aerodynamic moment;
 * gravity acts on the y axis): a start with theta = theta' = 0 and
 * psi = psi' = 0 keeps theta = 0, wy = 0, and the roll is exactly the
 * pendulum gamma'' = -sin gamma, of period 4 K(sin(gamma0/2)) in tau.
 * Error budget: the RK4 error of a crossing time is C h^4; the period is
 * taken from the 1st to the 3rd downward crossing (two periods) at
 * h = 0.004 and h/2. Measured errors 0.7-1.3e-11 at h and 0.7-1.5e-12 at
 * h/2 (a ratio of ~9 rather than 16: at h/2 the error nears the rounding
 * of the summed steps), against the 1e-8 asked; the change between h and
 * h/2 is checked too (< 1.5e-8), so that the error estimate of the h/2
 * result by step refinement is below the tolerance as well. */
static void pendulum_should_have_the_elliptic_period(void **state) {
  (void)state;
  cylstab_model m;
  make_airless(&m);
  const double nu = 1.0; /* defines the flow angles; no force without air */
  const double g0s[3] = {0.1, 1.0, 2.0};
  for (int i = 0; i < 3; i++) {
    double q[N] = {0.0, 0.0, g0s[i], 0.0, 0.0, 0.0}, y0[N];
    from_euler(&m, nu, q, y0);
    double want = 4.0 * ellip_k(sin(0.5 * g0s[i]));
    double per[2];
    for (int r = 0; r < 2; r++) {
      double h = 0.004 / (double)(1 + r);
      double t1 = gamma_crossing(&m, nu, y0, h, 1);
      double t3 = gamma_crossing(&m, nu, y0, h, 3);
      per[r] = 0.5 * (t3 - t1);
    }
    double err = fabs(per[1] - want), change = fabs(per[1] - per[0]);
    print_message("gamma0 = %.1f: period %.15f, theory %.15f, error %.2g "
                  "(h = 0.004: %.2g)\n",
                  g0s[i], per[1], want, err, fabs(per[0] - want));
    assert_true(err < 1e-8);
    assert_true(change < 1.5e-8);
  }
}

/* Mechanical energy and the vertical angular momentum about the suspension
 * point, per m g l and m l^2 w0, from the Euler angles:
 *   E = (wx^2 + wz^2 + j wy^2)/2 - cos theta cos gamma,
 *       wx^2 + wz^2 = theta'^2 + gamma'^2 cos^2 theta,
 *   h = wx ex + j wy ey + wz ez, e = the vertical y_g in body axes
 *       = (cos psi sin theta cos gamma + sin psi sin gamma,
 *          cos theta cos gamma,
 *          sin psi sin theta cos gamma - cos psi sin gamma),
 * the body rates (wx, wy, wz) written here from the rotation order. */
static void invariants(const cylstab_model *m, double nu, const double *y,
                       double *energy, double *hv) {
  cylstab_model_large_kin kin;
  kinematics(m, nu, y, &kin);
  double th = y[CYLSTAB_THETA], dth = y[CYLSTAB_DTHETA];
  double ga = y[CYLSTAB_GAMMA], dga = y[CYLSTAB_DGAMMA];
  double ps = kin.psi, dps = kin.dpsi, j = m->Jy_ml2;
  double wx = dga * cos(ps) * cos(th) - dth * sin(ps);
  double wy = dps - dga * sin(th);
  double wz = dth * cos(ps) + dga * sin(ps) * cos(th);
  *energy = 0.5 * (wx * wx + wz * wz + j * wy * wy) - cos(th) * cos(ga);
  double ex = cos(ps) * sin(th) * cos(ga) + sin(ps) * sin(ga);
  double ey = cos(th) * cos(ga);
  double ez = sin(ps) * sin(th) * cos(ga) - cos(ps) * sin(ga);
  *hv = wx * ex + j * wy * ey + wz * ez;
}

/* Without air the body is a heavy rigid body on a fixed point: E and the
 * vertical component of the angular momentum are conserved. A fully
 * three-dimensional start (pitch, roll and yaw all moving; |theta| reaches
 * 1.14, cos theta 0.41) over 1000 tau with RK4 at h = 0.005: the drift of
 * RK4 is ~ C h^4 per unit time; measured |dE| = 5.2e-11 and
 * |dh| = 9.7e-11 (h = 0.01 gives 8.1e-10 and 1.5e-9: 15.5x, order 4),
 * against 1e-9. nu = 10 only keeps the flow angles defined: at nu = 1
 * this motion passes close to rho = 0 (the centre moving along the cable
 * relative to the air), where beta and so the state's coordinates are
 * singular. */
static void energy_should_be_conserved_without_air(void **state) {
  (void)state;
  cylstab_model m;
  make_airless(&m);
  m.Jy_ml2 = 0.2; /* a larger Jy makes the gyroscopic terms count */
  const double nu = 10.0, h = 0.005;
  double q[N] = {0.4, 0.3, 1.0, -0.5, 0.3, 0.8}, y[N];
  from_euler(&m, nu, q, y);
  double e0, h0;
  invariants(&m, nu, y, &e0, &h0);
  double de = 0.0, dh = 0.0, thmax = 0.0;
  for (long s = 1; s <= 200000; s++) {
    rk4_step(&m, nu, h, y);
    if (s % 100 == 0) {
      double e, hv;
      invariants(&m, nu, y, &e, &hv);
      de = fmax(de, fabs(e - e0));
      dh = fmax(dh, fabs(hv - h0));
    }
    thmax = fmax(thmax, fabs(y[CYLSTAB_THETA]));
  }
  print_message("E0 = %.6f h0 = %.6f: max |dE| = %.2g, max |dh| = %.2g, "
                "max |theta| = %.3f\n",
                e0, h0, de, dh, thmax);
  assert_true(de < 1e-9);
  assert_true(dh < 1e-9);
}

/* ---- symmetry and derivatives ---------------------------------------- */

/* A random state with |beta| in [lo, hi] and the given sign; large angles
 * (|gamma| <= 1.2, |theta| <= 0.6) and rates. */
static void random_state(uint64_t *s, double lo, double hi, double sgn,
                         double *y, double *nu) {
  y[0] = uniform(s, -0.6, 0.6);
  y[1] = uniform(s, -0.6, 0.6);
  y[2] = uniform(s, -1.2, 1.2);
  y[3] = uniform(s, -1.0, 1.0);
  y[4] = sgn * uniform(s, lo, hi);
  y[5] = uniform(s, -1.0, 1.0);
  *nu = uniform(s, 0.8, 3.0);
}

static const double ranges[3][2] = {{0.0, 0.269}, {0.271, 0.339}, {0.341, 0.8}};

/* (gamma, beta) -> (-gamma, -beta) with the rates (psi -> -psi follows):
 * cxa even, cza and my odd, and every term of the roll and yaw equations
 * odd, of the pitch equation even, so f(S y) = S f(y). The same floating
 * point operations run with flipped signs (sin is odd in the C library),
 * so equality is expected to rounding: 1e-14 relative (measured: 0). */
static void rhs_should_commute_with_the_roll_yaw_reflection(void **state) {
  (void)state;
  uint64_t s = 2024;
  const double S[N] = {1, 1, -1, -1, -1, -1};
  double worst = 0.0;
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    for (int r = 0; r < 3; r++)
      for (int rep = 0; rep < 20; rep++) {
        double y[N], sy[N], f[N], fs[N], nu;
        random_state(&s, ranges[r][0], ranges[r][1], 1.0, y, &nu);
        for (int i = 0; i < N; i++)
          sy[i] = S[i] * y[i];
        rhs_ok(&m, nu, y, f);
        rhs_ok(&m, nu, sy, fs);
        for (int i = 0; i < N; i++) {
          double e = fabs(fs[i] - S[i] * f[i]) / fmax(1.0, fabs(f[i]));
          worst = fmax(worst, e);
          assert_true(e <= 1e-14);
        }
        cylstab_model_large_kin k1, k2;
        kinematics(&m, nu, y, &k1);
        kinematics(&m, nu, sy, &k2);
        assert_true(fabs(k2.psi + k1.psi) <= 1e-14);
        assert_true(fabs(k2.dpsi + k1.dpsi) <= 1e-14 * fmax(1, fabs(k1.dpsi)));
      }
  }
  print_message("reflection: worst relative mismatch %.2g\n", worst);
}

/* The right-hand side evaluates the equations in duals (value and one
 * derivative), the Jacobian in jets (value, derivative, gradients): the
 * same text of the equations, two kinds of number. At 10^4 random states
 * (every table, every sub-range of beta, both signs) the two right-hand
 * sides agree to 1e-12 relative to max(1, |f|): the duals' operations are
 * those of the jets' value and t parts, so the difference is expected to
 * be 0 (measured: 0); a wrong operation in either would differ at O(1). */
static void rhs_should_match_the_jacobian_passes(void **state) {
  (void)state;
  uint64_t s = 77;
  double worst = 0.0;
  int n = 0;
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    for (int k = 0; n < 10000 && k < 3334; k++, n++) {
      double y[N], f[N], g[N], jac[N * N], nu;
      random_state(&s, ranges[k % 3][0], ranges[k % 3][1],
                   k % 2 == 0 ? 1.0 : -1.0, y, &nu);
      rhs_ok(&m, nu, y, f);
      assert_int_equal(
          cylstab_model_large_rhs_jac(0.0, y, nu, g, jac, (void *)&m), 0);
      for (int i = 0; i < N; i++) {
        double e = fabs(f[i] - g[i]) / fmax(1.0, fabs(g[i]));
        worst = fmax(worst, e);
        assert_true(e <= 1e-12);
      }
    }
  }
  assert_int_equal(n, 10000);
  print_message("duals against jets at %d states: worst relative difference "
                "%.2g\n",
                n, worst);
}

/* Central differences, step h = 1e-5 max(1, |y_j|): truncation h^2/6 |f'''|
 * and rounding eps |f|/h. |f'''| is larger than for system (10): beta''
 * contains the time derivative of the roll force, so the aerodynamic
 * tables enter with one derivative more (up to 4th derivatives of the
 * quartic cxa, 24*75 = 1800, times R nu^2 <= 0.14); with |f'''| <= ~1e4
 * the truncation is <= 2e-7 per entry, rounding <= 2e-16 * 30 / 1e-5 =
 * 6e-10. Relative to the Frobenius norm of the Jacobian (>= sqrt(3)) a
 * correct Jacobian is within ~1e-6 (measured: 1.1e-8 worst), while a wrong
 * or missing entry as small as R czs k = 7e-3 would show as > 2e-4.
 * |beta| is kept 1e-3 away from the table boundaries, where the printed
 * table jumps and the piecewise table's second derivative does (the
 * large model's right-hand side contains the tables' first derivatives,
 * so there its Jacobian jumps). */
#define FD_STEP 1e-5
#define JAC_REL_TOL 1e-6

static double jac_rel_error(const cylstab_model *m, const double *y,
                            double nu) {
  double jac[N * N], fp[N], fm[N], yp[N];
  assert_int_equal(cylstab_model_large_jac(0.0, y, nu, jac, (void *)m), 0);
  double num = 0.0, den = 0.0;
  for (int j = 0; j < N; j++) {
    double h = FD_STEP * fmax(1.0, fabs(y[j]));
    memcpy(yp, y, sizeof yp);
    yp[j] = y[j] + h;
    rhs_ok(m, nu, yp, fp);
    yp[j] = y[j] - h;
    rhs_ok(m, nu, yp, fm);
    for (int i = 0; i < N; i++) {
      double fd = (fp[i] - fm[i]) / (2.0 * h);
      double e = jac[i + j * N] - fd;
      num += e * e;
      den += jac[i + j * N] * jac[i + j * N];
    }
  }
  /* the row of beta' is the unit row e5 (f[4] = y[5]) */
  for (int j = 0; j < N; j++)
    assert_true(fabs(jac[4 + j * N] - (j == 5 ? 1.0 : 0.0)) < 1e-12);
  return sqrt(num / den);
}

static void jac_should_match_central_differences(void **state) {
  (void)state;
  uint64_t s = 987654321;
  double worst = 0.0;
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    for (int r = 0; r < 3; r++)
      for (int sgn = -1; sgn <= 1; sgn += 2)
        for (int rep = 0; rep < 20; rep++) {
          double y[N], nu;
          random_state(&s, ranges[r][0], ranges[r][1], sgn, y, &nu);
          double e = jac_rel_error(&m, y, nu);
          worst = fmax(worst, e);
          if (!(e < JAC_REL_TOL))
            fail_msg("table %d range %d: Jacobian error %g", t, r, e);
        }
  }
  /* strong coupling: every term of the size of the others */
  cylstab_params p;
  cylstab_params_default(&p);
  p.R = 0.3;
  p.R1 = 1.5;
  p.L_over_l = 0.9;
  p.czs = 3.0;
  p.mys = 2.0;
  cylstab_model m;
  large_init(&p, &m);
  m.Jy_ml2 = 0.2;
  for (int r = 0; r < 3; r++)
    for (int rep = 0; rep < 20; rep++) {
      double y[N], nu;
      random_state(&s, ranges[r][0], ranges[r][1], rep % 2 ? 1.0 : -1.0, y,
                   &nu);
      double e = jac_rel_error(&m, y, nu);
      worst = fmax(worst, e);
      assert_true(e < JAC_REL_TOL);
    }
  print_message("Jacobian: worst norm-relative error %.3g\n", worst);
}

/* The modelling options of the large model, each against what it means:
 * - rel_speed = printed: the relative speed u of the kinematics is (7)'s,
 *   sqrt(nu^2 + 2 nu theta' cos theta), to rounding (1e-14 relative);
 * - stab_rate = psi_dot: the stabilizer's rate is psi' instead of the body
 *   yaw rate wy = psi' - gamma' sin theta, so at theta = gamma' = 0 (wy =
 *   psi', and so are their time derivatives, which beta'' contains)
 *   every component of f equals the default's to rounding, and at
 *   gamma' sin theta != 0 the roll acceleration differs (by O(R czs k
 *   gamma' sin theta), > 1e-6 at the states drawn);
 * - both: the Jacobian matches central differences as the default's does
 *   (JAC_REL_TOL, the argument above). */
static void options_should_change_only_their_terms(void **state) {
  (void)state;
  uint64_t s = 4242;
  for (int t = 0; t < 3; t++) {
    cylstab_model def, pr, pd;
    make_model(kinds[t], &def);
    pr = def;
    pr.rel_speed = CYLSTAB_REL_SPEED_PRINTED;
    pd = def;
    pd.stab_rate = CYLSTAB_STAB_RATE_PSI_DOT;
    for (int rep = 0; rep < 30; rep++) {
      double y[N], nu, f0[N], f1[N];
      random_state(&s, ranges[rep % 3][0], ranges[rep % 3][1],
                   rep % 2 ? -1.0 : 1.0, y, &nu);
      /* keep (7)'s u^2 positive: |theta'| < nu / 2 */
      y[1] = fmin(fmax(y[1], -0.4 * nu), 0.4 * nu);
      cylstab_model_large_kin k;
      kinematics(&pr, nu, y, &k);
      double want = sqrt(nu * nu + 2.0 * nu * y[1] * cos(y[0]));
      assert_true(fabs(k.u - want) <= 1e-14 * want);
      assert_true(jac_rel_error(&pr, y, nu) < JAC_REL_TOL);
      assert_true(jac_rel_error(&pd, y, nu) < JAC_REL_TOL);
      /* stab_rate at sin theta != 0, gamma' != 0: the roll differs */
      rhs_ok(&def, nu, y, f0);
      rhs_ok(&pd, nu, y, f1);
      if (fabs(y[3] * sin(y[0])) > 0.05)
        assert_true(fabs(f1[3] - f0[3]) > 1e-6);
      /* at theta = gamma' = 0 the two rates are one */
      y[0] = 0.0;
      y[3] = 0.0;
      rhs_ok(&def, nu, y, f0);
      rhs_ok(&pd, nu, y, f1);
      for (int c = 0; c < N; c++)
        assert_true(fabs(f1[c] - f0[c]) <= 1e-14 * fmax(1.0, fabs(f0[c])));
    }
  }
}

/* beta'' (f[5]) is the derivative of beta' along the flow: along the Euler
 * angles q = (theta, theta', gamma, gamma', psi, psi') and their rates
 * q' = (theta', theta'', gamma', gamma'', psi', psi''), beta'(q +- hq')
 * from cylstab_model_large_from_euler (one plain evaluation, no
 * differentiation) differenced centrally: O(h^2) = 1e-8 with h = 1e-4
 * and derivatives of order 10-100 here, rounding 1e-16 / 1e-4 = 1e-12:
 * tolerance 1e-6 relative (measured 9e-9). */
static void
rhs_should_give_the_flow_derivative_of_the_sideslip_rate(void **state) {
  (void)state;
  uint64_t s = 77;
  double worst = 0.0;
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    for (int rep = 0; rep < 30; rep++) {
      double y[N], nu, f[N];
      random_state(&s, 0.0, 0.26, rep % 2 ? 1.0 : -1.0, y, &nu);
      rhs_ok(&m, nu, y, f);
      cylstab_model_large_kin kin;
      kinematics(&m, nu, y, &kin);
      double q[N] = {y[0], y[1], y[2], y[3], kin.psi, kin.dpsi};
      double dq[N] = {y[1], f[1], y[3], f[3], kin.dpsi, kin.ddpsi};
      const double h = 1e-4;
      double qp[N], qm[N], yp[N], ym[N];
      for (int i = 0; i < N; i++) {
        qp[i] = q[i] + h * dq[i];
        qm[i] = q[i] - h * dq[i];
      }
      from_euler(&m, nu, qp, yp);
      from_euler(&m, nu, qm, ym);
      double fd = (yp[CYLSTAB_DBETA] - ym[CYLSTAB_DBETA]) / (2.0 * h);
      double e = fabs(fd - f[CYLSTAB_DBETA]) / fmax(1.0, fabs(fd));
      /* and beta' itself, the derivative of beta */
      double fdb = (yp[CYLSTAB_BETA] - ym[CYLSTAB_BETA]) / (2.0 * h);
      double eb = fabs(fdb - f[CYLSTAB_BETA]) / fmax(1.0, fabs(fdb));
      worst = fmax(worst, fmax(e, eb));
      assert_true(e < 1e-6 && eb < 1e-6);
    }
  }
  print_message("beta'' against the flow difference: worst %.2g\n", worst);
}

/* ---- linearization against system (10) --------------------------------- */

/* The linearization at the trivial equilibrium, written out by hand from
 * the equations of the document (section 8) in the coordinates of the
 * state, as a function of the flags:
 *   c_th0:  cos and sin of the equilibrium pitch (1, 0: theta0 -> 0);
 *   sgn:    the sign of czs in the roll equation (+1 derived, -1 as
 *           printed in (10));
 *   exact:  1 = eps' = gamma''/nu and eps'' = gamma'''/nu as they are;
 *           0 = the pendulum substitution of the paper's reduction,
 *           gamma'' -> -gamma, gamma''' -> -gamma'.
 * c0 = cxa(0), z1 = cza'(0), m1 = my'(0). Applied to the perturbation dy,
 * gives the linear right-hand side into out. */
typedef struct lin_flags {
  double cs, sn, sgn;
  int exact;
} lin_flags;

static void lin_apply(const cylstab_model *m, double nu, double c0, double z1,
                      double m1, const lin_flags *fl, const double *dy,
                      double *out) {
  const cylstab_model *b = m;
  double R = b->R, R1 = b->R1, k = b->k, czs = fl->sgn * b->czs;
  double mys = b->mys, ml = b->mu * b->L_over_l, cs = fl->cs, sn = fl->sn;
  double th = dy[0], dth = dy[1], ga = dy[2], dga = dy[3], be = dy[4],
         dbe = dy[5];
  /* pitch: a pendulum in a horizontal wind, effective gravity 1/cos th0 */
  out[0] = dth;
  out[1] = -th / cs - R * c0 * nu * (1.0 + cs * cs) * dth;
  /* roll: gamma'' cs = -gamma - R (c0 nu cs gamma' + nu^2 cz),
   * cz = z1 beta - czs k wy / (nu cs), wy = psi' - gamma' sn */
  double g0 = (-ga - R * c0 * nu * cs * dga - R * nu * nu * z1 * be -
               R * nu * czs * k * dga * sn / cs) /
              cs;
  double g1 = R * nu * czs * k / (cs * cs); /* d gamma'' / d psi' */
  double dpsi;
  if (fl->exact) /* beta' = psi' - gamma''/nu, gamma'' = g0 + g1 psi' */
    dpsi = (dbe + g0 / nu) / (1.0 - g1 / nu);
  else /* psi' = beta' + eps', eps' = gamma''/nu -> -gamma/nu */
    dpsi = dbe - ga / nu;
  double gdd = g0 + g1 * dpsi;
  double wy = dpsi - dga * sn;
  /* yaw: psi'' = gamma'' sn + R1 nu^2 (m1 beta - mys k wy/(nu cs)
   *              + mu (L/l) beta'/nu) */
  double pdd =
      gdd * sn +
      R1 * nu * nu * (m1 * be - mys * k * wy / (nu * cs) + ml * dbe / nu);
  /* gamma''' = d/dtau gamma'' (same coefficients, one derivative on) */
  double gddd = (-dga - R * c0 * nu * cs * gdd - R * nu * nu * z1 * dbe +
                 R * nu * czs * k * (pdd - gdd * sn) / cs) /
                cs;
  double eps2 = fl->exact ? gddd / nu : -dga / nu;
  out[2] = dga;
  out[3] = gdd; /* (10) replaces gamma'' by -gamma only inside eps' */
  out[4] = dbe;
  out[5] = pdd - eps2;
}

static void lin_matrix(const cylstab_model *m, double nu, double c0, double z1,
                       double m1, const lin_flags *fl, double *jac) {
  for (int j = 0; j < N; j++) {
    double e[N] = {0}, col[N];
    e[j] = 1.0;
    lin_apply(m, nu, c0, z1, m1, fl, e, col);
    for (int i = 0; i < N; i++)
      jac[i + j * N] = col[i];
  }
}

static double max_abs_diff(const double *a, const double *b) {
  double d = 0.0;
  for (int i = 0; i < N * N; i++)
    d = fmax(d, fabs(a[i] - b[i]));
  return d;
}

/* (a) The large model's Jacobian at its equilibrium equals the hand
 *     linearization at the equilibrium pitch theta0 (exact, derived sign).
 * (b) System (10)'s Jacobian equals the same hand linearization with
 *     theta0 -> 0, the printed stabilizer sign and the pendulum
 *     substitution: so the three differences are exactly the finite pitch
 *     of the equilibrium, the sign of the stabilizer's roll term, and the
 *     pendulum substitution of the reduction (the terms are listed in the
 *     document, section 8). Both to 1e-10 (sums of terms of size <= ~10:
 *     rounding 1e-14; measured 4e-16).
 * (c) With cxa(0) = 0 (theta0 = 0) and the printed sign, only the
 *     pendulum substitution remains, and the differences are, with
 *     a = R czs k, in closed form (independently of lin_apply):
 *       d[3][2] = -a^2/(1+a),        d[3][4] = a R nu^2 z1/(1+a),
 *       d[3][5] = a^2 nu/(1+a),      d[5][4] = R R1 k nu^2 (czs m1 + mys z1),
 *       d[5][5] = R nu (R1 czs k mu L/l + z1), every other entry 0. */
static void
linearization_should_match_system_10_up_to_the_dropped_terms(void **state) {
  (void)state;
  const double nus[] = {0.7, 1.5, 2.28, 2.6, 3.4};
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    double d[3][CYLSTAB_AERO_MAX_ORDER + 1];
    cylstab_aero_eval(&m.aero, 0.0, 1, d);
    double c0 = d[CYLSTAB_AERO_CXA][0], z1 = d[CYLSTAB_AERO_CZA][1],
           m1 = d[CYLSTAB_AERO_MY][1];
    for (size_t i = 0; i < sizeof nus / sizeof nus[0]; i++) {
      double nu = nus[i], y[N], y10[N], jl[N * N], j10[N * N], jh[N * N];
      cylstab_model_large_trivial_state(&m, nu, y);
      cylstab_model m10 = as_small(&m);
      cylstab_model_trivial_state(&m10, nu, y10);
      assert_int_equal(cylstab_model_large_jac(0.0, y, nu, jl, &m), 0);
      assert_int_equal(cylstab_model_jac(0.0, y10, nu, j10, &m10), 0);
      double th0 = y[CYLSTAB_THETA];
      lin_flags exact = {cos(th0), sin(th0), 1.0, 1};
      lin_matrix(&m, nu, c0, z1, m1, &exact, jh);
      double ea = max_abs_diff(jl, jh);
      lin_flags paper = {1.0, 0.0, -1.0, 0};
      lin_matrix(&m, nu, c0, z1, m1, &paper, jh);
      double eb = max_abs_diff(j10, jh);
      if (t == 0 && i == 2)
        print_message("nu = 2.28: (a) %.2g (b) %.2g; |J - J10|max = %.3g\n", ea,
                      eb, max_abs_diff(jl, j10));
      assert_true(ea < 1e-10);
      assert_true(eb < 1e-10);
    }
  }
  /* (c) */
  cylstab_params p;
  cylstab_params_default(&p);
  p.aero = CYLSTAB_AERO_LINEAR;
  p.cxa0 = 0.0;
  p.R = 0.2; /* larger than the default so that the O(R^2) terms count */
  cylstab_model m;
  large_init(&p, &m);
  m.czs = -p.czs; /* (10)'s sign */
  double R = m.R, R1 = m.R1, k = m.k, czs = p.czs;
  double mys = m.mys, ml = m.mu * m.L_over_l;
  double z1 = p.cza_b, m1 = p.my_b, a = R * czs * k;
  for (int i = 0; i < 3; i++) {
    double nu = 0.9 + 0.8 * i, y[N], y10[N], jl[N * N], j10[N * N];
    cylstab_model_large_trivial_state(&m, nu, y);
    assert_true(y[CYLSTAB_THETA] == 0.0);
    cylstab_model m10 = as_small(&m);
    m10.czs = m10.czs_roll = czs;
    cylstab_model_trivial_state(&m10, nu, y10);
    assert_int_equal(cylstab_model_large_jac(0.0, y, nu, jl, &m), 0);
    assert_int_equal(cylstab_model_jac(0.0, y10, nu, j10, &m10), 0);
    double want[N][N] = {{0}};
    want[3][2] = -a * a / (1.0 + a);
    want[3][4] = a * R * nu * nu * z1 / (1.0 + a);
    want[3][5] = a * a * nu / (1.0 + a);
    want[5][4] = R * R1 * k * nu * nu * (czs * m1 + mys * z1);
    want[5][5] = R * nu * (R1 * czs * k * ml + z1);
    for (int r = 0; r < N; r++)
      for (int c = 0; c < N; c++) {
        double diff = jl[r + c * N] - j10[r + c * N];
        assert_true(fabs(diff - want[r][c]) < 1e-10);
      }
  }
}

/* ---- body rates --------------------------------------------------------- */

static void mat_mul(double a[3][3], double b[3][3], double c[3][3]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      c[i][j] = 0.0;
      for (int k = 0; k < 3; k++)
        c[i][j] += a[i][k] * b[k][j];
    }
}

/* Body axes in the normal axes (columns): first gamma about x_g, then
 * theta about z'_g, then psi about y: B = Rx(gamma) Rz(theta) Ry(psi). */
static void rotation(double ga, double th, double ps, double B[3][3]) {
  double rx[3][3] = {{1, 0, 0}, {0, cos(ga), -sin(ga)}, {0, sin(ga), cos(ga)}};
  double rz[3][3] = {{cos(th), -sin(th), 0}, {sin(th), cos(th), 0}, {0, 0, 1}};
  double ry[3][3] = {{cos(ps), 0, sin(ps)}, {0, 1, 0}, {-sin(ps), 0, cos(ps)}};
  double t[3][3];
  mat_mul(rx, rz, t);
  mat_mul(t, ry, B);
}

/* Omega = B^T dB/dtau is skew; its axial vector is the body angular
 * velocity. dB/dtau by central differences along (gamma', theta', psi')
 * with h = 1e-5: truncation h^2/6 |B'''| <= 2e-11 for rates <= ~2,
 * rounding 1e-16/h = 1e-11: tolerance 1e-8 (measured 7e-11). The rates of
 * eq. (2) as printed differ by 2 theta' sin psi in wx, and docs/model.md's
 * version by 2 gamma' sin psi cos theta in wz as well: both fail here. */
static void body_rates_should_match_rotation_matrix_rates(void **state) {
  (void)state;
  cylstab_model m;
  make_model(CYLSTAB_AERO_PIECEWISE, &m);
  uint64_t s = 31337;
  double w0 = sqrt(9.81 / 1.06), worst = 0.0, printed_off = 0.0;
  for (int rep = 0; rep < 50; rep++) {
    double y[N], nu, w[3];
    random_state(&s, 0.0, 0.6, rep % 2 ? 1.0 : -1.0, y, &nu);
    assert_int_equal(cylstab_model_large_body_rates(&m, nu, y, w), 0);
    cylstab_model_large_kin kin;
    kinematics(&m, nu, y, &kin);
    const double h = 1e-5;
    double ga = y[2], th = y[0], ps = kin.psi;
    double dga = y[3], dth = y[1], dps = kin.dpsi;
    double B[3][3], Bp[3][3], Bm[3][3], Bt[3][3], dB[3][3], Om[3][3];
    rotation(ga, th, ps, B);
    rotation(ga + h * dga, th + h * dth, ps + h * dps, Bp);
    rotation(ga - h * dga, th - h * dth, ps - h * dps, Bm);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        dB[i][j] = (Bp[i][j] - Bm[i][j]) / (2.0 * h);
        Bt[i][j] = B[j][i];
      }
    mat_mul(Bt, dB, Om);
    double om[3] = {Om[2][1], Om[0][2], Om[1][0]};
    for (int i = 0; i < 3; i++) {
      assert_true(fabs(Om[i][i]) < 1e-8);
      double e = fabs(w[i] / w0 - om[i]);
      worst = fmax(worst, e);
      assert_true(e < 1e-8);
    }
    /* the printed wx: theta' sin psi + gamma' cos psi cos theta */
    double wx_printed = dth * sin(ps) + dga * cos(ps) * cos(th);
    printed_off = fmax(printed_off, fabs(wx_printed - om[0]));
  }
  print_message("body rates: worst %.2g; printed wx off by up to %.3g\n", worst,
                printed_off);
  assert_true(printed_off > 0.1);
}

/* ---- the aerodynamic loads as vectors ---------------------------------- */

static void mat_vec(double a[3][3], const double *x, double *r) {
  for (int i = 0; i < 3; i++)
    r[i] = a[i][0] * x[0] + a[i][1] * x[1] + a[i][2] * x[2];
}

static void cross(const double *a, const double *b, double *r) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The aerodynamic loads computed as vectors in the normal axes, without the
 * derivation of the document's sections 4-6 (which the model implements):
 * the body axes are the columns of B = Rx(gamma) Rz(theta) Ry(psi), the
 * angular velocity is gamma' x_g + theta' z1 + psi' y (z1 = Rx(gamma) e_z),
 * the centre is at r = -y, its velocity relative to the air
 * V = nu x_g + omega x r (lengths per l, speeds per l w0). The flow angles
 * are those of V in body axes, the velocity axes the columns of B M with M
 * the paper's printed matrix (body components from velocity-axes ones),
 * the force R |V|^2 (-cxa x_a + cz z_a) per m g (q s / (m g) = R |V|^2),
 * cz = cza - czs dpsi_s with the tail plate's extra sideslip dpsi_s the
 * first-order change of atan2(V.z, V.x) by the tail's extra velocity
 * omega x (-k x) = (0, -k wz, k wy) (body components), and the moment about
 * the suspension point r x F per m g l, read in the axes x1, z1 of the first
 * two rotations. The model gives the same loads as the change of its
 * accelerations when the air is switched off at the same Euler-angle state
 * (the gyroscopic and gravity terms do not depend on the air):
 *   cos(theta) (gamma''_air - gamma''_0) = (r x F).x1,
 *   theta''_air - theta''_0 = (r x F).z1,
 *   psi''_air - psi''_0 = sin(theta) (gamma''_air - gamma''_0)
 *       + R1 |V|^2 (my - mys dpsi_s) + R1 |V| mu (L/l)(1 - delta beta^2) beta'
 *     (the yaw moment (5) about y; the force at the centre has none).
 * Also: x_a is the direction of V (eq. (6) exact), and beta and alpha of
 * the state are V's. Large angles and rates, the three tables, strong
 * coupling (R = 0.3, R1 = 1.5) so that every term counts; tolerance 1e-12
 * relative to the size of the loads (sums of terms of order one; measured
 * ~1e-15). A sign error in any load (the cxa of the printed (4), the
 * stabilizer's roll term of (10), the arm of the force) is of the size of
 * the load itself. */
static void
aero_loads_should_be_the_moments_of_the_force_vectors(void **state) {
  (void)state;
  uint64_t s = 4242;
  double worst = 0.0;
  for (int t = 0; t < 3; t++) {
    cylstab_params p;
    cylstab_params_default(&p);
    p.aero = kinds[t];
    p.R = 0.3;
    p.R1 = 1.5;
    cylstab_model m, m0;
    large_init(&p, &m);
    p.R = 0.0;
    p.R1 = 0.0;
    large_init(&p, &m0);
    assert_true(m0.Jy_ml2 == m.Jy_ml2);
    for (int rep = 0; rep < 40; rep++) {
      double q[N], nu;
      q[0] = uniform(&s, -0.6, 0.6);
      q[1] = uniform(&s, -0.6, 0.6);
      q[2] = uniform(&s, -1.2, 1.2);
      q[3] = uniform(&s, -1.0, 1.0);
      q[4] = uniform(&s, -0.8, 0.8);
      q[5] = uniform(&s, -1.5, 1.5);
      nu = uniform(&s, 0.8, 3.0);
      /* the model, with and without air, at the same Euler-angle state */
      double y[N], y0[N], f[N], f0[N];
      from_euler(&m, nu, q, y);
      from_euler(&m0, nu, q, y0);
      rhs_ok(&m, nu, y, f);
      assert_int_equal(cylstab_model_large_rhs(0.0, y0, nu, f0, &m0), 0);
      cylstab_model_large_kin kin, kin0;
      kinematics(&m, nu, y, &kin);
      assert_int_equal(cylstab_model_large_kinematics(&m0, nu, y0, &kin0),
                       CYLSTAB_OK);
      double th = q[0], ga = q[2];
      double got_x = cos(th) * (f[CYLSTAB_DGAMMA] - f0[CYLSTAB_DGAMMA]);
      double got_z = f[CYLSTAB_DTHETA] - f0[CYLSTAB_DTHETA];
      double got_y = kin.ddpsi - kin0.ddpsi;
      /* the vectors */
      double B[3][3], Bt[3][3], R1m[3][3], Rz1[3][3], Rx1[3][3];
      rotation(ga, th, q[4], B);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
          Bt[i][j] = B[j][i];
      double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
      double xb[3], yb[3], zb[3], x1[3], z1[3];
      mat_vec(B, ex, xb);
      mat_vec(B, ey, yb);
      mat_vec(B, ez, zb);
      double rx[3][3] = {
          {1, 0, 0}, {0, cos(ga), -sin(ga)}, {0, sin(ga), cos(ga)}};
      double rz[3][3] = {
          {cos(th), -sin(th), 0}, {sin(th), cos(th), 0}, {0, 0, 1}};
      memcpy(Rx1, rx, sizeof rx);
      memcpy(Rz1, rz, sizeof rz);
      mat_mul(Rx1, Rz1, R1m);
      mat_vec(R1m, ex, x1);
      mat_vec(R1m, ez, z1);
      double om[3], r[3] = {-yb[0], -yb[1], -yb[2]}, V[3], oxr[3];
      for (int i = 0; i < 3; i++)
        om[i] = q[3] * ex[i] + q[1] * z1[i] + q[5] * yb[i];
      cross(om, r, oxr);
      for (int i = 0; i < 3; i++)
        V[i] = nu * ex[i] + oxr[i];
      double Vb[3], wb[3], speed = sqrt(dot(V, V));
      mat_vec(Bt, V, Vb);
      mat_vec(Bt, om, wb);
      double beta = atan2(Vb[2], Vb[0]), alpha = asin(-Vb[1] / speed);
      assert_true(fabs(beta - y[CYLSTAB_BETA]) < 1e-13);
      assert_true(fabs(alpha - kin.alpha) < 1e-13);
      assert_true(fabs(speed - kin.u) < 1e-13 * speed);
      double cb = cos(beta), sb = sin(beta), ca = cos(alpha), sa = sin(alpha);
      double M[3][3] = {
          {cb * ca, cb * sa, -sb}, {-sa, ca, 0}, {sb * ca, sb * sa, cb}};
      double BM[3][3], xa[3], za[3];
      mat_mul(B, M, BM);
      mat_vec(BM, ex, xa);
      mat_vec(BM, ez, za);
      for (int i = 0; i < 3; i++)
        assert_true(fabs(xa[i] - V[i] / speed) < 1e-13);
      /* the tail's extra sideslip: d atan2(Vz, Vx) for dVz = k wy, dVx = 0 */
      double rho_b = hypot(Vb[0], Vb[2]);
      double dpsi_s = m.k * wb[1] * Vb[0] / (rho_b * rho_b);
      double c[3];
      cylstab_aero_coeffs(&m.aero, beta, c);
      double cz = c[CYLSTAB_AERO_CZA] - m.czs * dpsi_s;
      double F[3], mom[3];
      for (int i = 0; i < 3; i++)
        F[i] =
            m.R * speed * speed * (-c[CYLSTAB_AERO_CXA] * xa[i] + cz * za[i]);
      cross(r, F, mom);
      assert_true(fabs(dot(mom, yb)) < 1e-13 * (1.0 + sqrt(dot(mom, mom))));
      double want_x = dot(mom, x1), want_z = dot(mom, z1);
      double want_y =
          sin(th) * got_x / cos(th) +
          m.R1 * speed * speed * (c[CYLSTAB_AERO_MY] - m.mys * dpsi_s) +
          m.R1 * speed * m.mu * m.L_over_l * (1.0 - m.delta * beta * beta) *
              y[CYLSTAB_DBETA];
      double size = 1.0 + fabs(want_x) + fabs(want_z) + fabs(want_y);
      double e = fmax(fabs(got_x - want_x),
                      fmax(fabs(got_z - want_z), fabs(got_y - want_y))) /
                 size;
      worst = fmax(worst, e);
      if (!(e < 1e-12))
        fail_msg("table %d: loads (%g %g %g), vectors (%g %g %g)", t, got_x,
                 got_z, got_y, want_x, want_z, want_y);
    }
  }
  print_message("aerodynamic loads against r x F: worst %.2g\n", worst);
}

/* ---- equilibrium, errors, round trips, reference values ---------------- */

/* tan theta0 = -R nu^2 cxa(0); f = 0 there to rounding (terms R nu^2 cxa
 * <= 0.7 in size: 1e-15); and theta0 = atan(x) = x - x^3/3 + O(x^5), with
 * x = -R nu^2 cxa(0) the pitch of system (10). */
static void trivial_state_should_be_an_equilibrium(void **state) {
  (void)state;
  const double nus[] = {0.1, 0.8, 1.5, 2.28, 2.6, 5.0};
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    for (size_t i = 0; i < sizeof nus / sizeof nus[0]; i++) {
      double nu = nus[i], y[N], f[N];
      cylstab_model_large_trivial_state(&m, nu, y);
      for (int c = 1; c < N; c++)
        assert_true(y[c] == 0.0);
      rhs_ok(&m, nu, y, f);
      for (int c = 0; c < N; c++)
        assert_true(fabs(f[c]) <= 1e-15);
      cylstab_model m10 = as_small(&m);
      double x = cylstab_model_trivial_theta(&m10, nu);
      double th = y[CYLSTAB_THETA];
      assert_true(fabs(th - (x - x * x * x / 3.0)) <=
                  0.21 * fabs(x * x * x * x * x) + 1e-16);
    }
  }
}

static void rhs_should_reject_bad_speed_and_non_finite_state(void **state) {
  (void)state;
  cylstab_model m;
  make_model(CYLSTAB_AERO_PIECEWISE, &m);
  double y[N] = {0, 0, 0, 0, 0.01, 0}, f[N], jac[N * N], w[3], q[N] = {0};
  cylstab_model_large_kin kin;
  assert_int_not_equal(cylstab_model_large_rhs(0.0, y, 0.0, f, &m), 0);
  assert_int_not_equal(cylstab_model_large_rhs(0.0, y, -1.0, f, &m), 0);
  assert_int_not_equal(cylstab_model_large_rhs(0.0, y, NAN, f, &m), 0);
  assert_int_not_equal(cylstab_model_large_jac(0.0, y, 0.0, jac, &m), 0);
  assert_int_not_equal(cylstab_model_large_jac(0.0, y, -2.0, jac, &m), 0);
  assert_int_equal(cylstab_model_large_kinematics(&m, 0.0, y, &kin),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_model_large_body_rates(&m, -1.0, y, w),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_model_large_from_euler(&m, 0.0, q, y),
                   CYLSTAB_ERR_INPUT);
  y[3] = NAN;
  assert_int_not_equal(cylstab_model_large_rhs(0.0, y, 1.0, f, &m), 0);
  assert_int_not_equal(cylstab_model_large_jac(0.0, y, 1.0, jac, &m), 0);
  y[3] = INFINITY;
  assert_int_not_equal(cylstab_model_large_rhs(0.0, y, 1.0, f, &m), 0);
  /* the flow angle is undefined where the centre is at rest in the air:
   * gamma' = 0 and nu cos theta + theta' = 0 */
  double z[N] = {0.0, -1.0, 0.2, 0.0, 0.0, 0.0};
  assert_int_not_equal(cylstab_model_large_rhs(0.0, z, 1.0, f, &m), 0);
  assert_int_equal(cylstab_model_large_kinematics(&m, 1.0, z, &kin),
                   CYLSTAB_ERR_RHS);
}

/* From Euler angles to the state and back: psi = beta + eps and psi' from
 * beta' = psi' - eps' (solved exactly in the model); the round trip loses
 * only rounding (1e-13 for values of order one; measured 2e-16). */
static void kinematics_should_round_trip_through_euler_angles(void **state) {
  (void)state;
  uint64_t s = 99;
  double worst = 0.0;
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    for (int rep = 0; rep < 50; rep++) {
      double q[N], y[N], nu;
      q[0] = uniform(&s, -0.6, 0.6);
      q[1] = uniform(&s, -0.6, 0.6);
      q[2] = uniform(&s, -1.2, 1.2);
      q[3] = uniform(&s, -1.0, 1.0);
      q[4] = uniform(&s, -0.8, 0.8);
      q[5] = uniform(&s, -1.5, 1.5);
      nu = uniform(&s, 0.8, 3.0);
      from_euler(&m, nu, q, y);
      cylstab_model_large_kin kin;
      kinematics(&m, nu, y, &kin);
      worst = fmax(worst, fmax(fabs(kin.psi - q[4]), fabs(kin.dpsi - q[5])));
      assert_true(fabs(kin.psi - q[4]) < 1e-13);
      assert_true(fabs(kin.dpsi - q[5]) < 1e-13);
      assert_true(fabs(kin.eps - (kin.psi - kin.beta)) < 1e-15);
      assert_true(kin.beta == y[4] && kin.dbeta == y[5]);
      /* (6): tan eps = gamma' cos theta / (theta' + nu cos theta) */
      double te = q[3] * cos(q[0]) / (q[1] + nu * cos(q[0]));
      assert_true(fabs(tan(kin.eps) - te) < 1e-13);
      /* (7) without its approximation: u^2 = nu^2 + 2 nu theta' cos
       * theta + theta'^2 + gamma'^2 cos^2 theta */
      double u2 = nu * nu + 2.0 * nu * q[1] * cos(q[0]) + q[1] * q[1] +
                  q[3] * q[3] * cos(q[0]) * cos(q[0]);
      assert_true(fabs(kin.u * kin.u - u2) < 1e-13);
      assert_true(fabs(kin.wy - (q[5] - q[3] * sin(q[0]))) < 1e-13);
    }
  }
  print_message("Euler round trip: worst %.2g\n", worst);
}

/* The conversion cylstab_model_from_euler (the dispatching function) on
 * the large model against the rotation matrices, nothing of the model's
 * flow-angle formulas used: with B = Rx(gamma) Rz(theta) Ry(psi) of q's
 * angles,
 *   - the body angular velocity, the axial vector of B^T dB/dtau along
 *     q's rates (dB/dtau by the product rule from the derivatives of the
 *     elementary rotations: exact to rounding), is what
 *     cylstab_model_body_rates gives at the converted state (1e-12);
 *   - the velocity of the centre (at -y, lengths per l) relative to the
 *     air in body axes, u = B^T (nu, 0, 0) + w x (0, -1, 0), has the
 *     sideslip of the state: beta = atan2(u_z, u_x) (the body axes are the
 *     velocity axes rotated by alpha about z_a, then by beta about y), and
 *     its length is the model's u;
 *   - beta' is the time derivative of that atan2 along the motion: q taken
 *     to tau +- h by its Taylor polynomial with the accelerations the
 *     model gives at the state (theta'', gamma'', psi''), and the central
 *     difference of beta: error O(h^2) (the omitted third derivatives
 *     enter both sides alike) plus rounding 1e-16/h; measured 1.4e-8 at
 *     h = 1e-4 and 1.5e-10 at h = 1e-5 (order 2), which is used, against
 *     a tolerance of 1e-8.
 * theta, theta', gamma, gamma' are the state's as given (exactly). */
static double sideslip_of(double nu, const double *q, double *u_len,
                          double *om) {
  /* dB/dtau = Rx' gamma' Rz Ry + Rx Rz' theta' Ry + Rx Rz Ry' psi', the
   * derivatives of the elementary rotations exact */
  double ga = q[2], th = q[0], ps = q[4];
  double rx[3][3] = {{1, 0, 0}, {0, cos(ga), -sin(ga)}, {0, sin(ga), cos(ga)}};
  double rz[3][3] = {{cos(th), -sin(th), 0}, {sin(th), cos(th), 0}, {0, 0, 1}};
  double ry[3][3] = {{cos(ps), 0, sin(ps)}, {0, 1, 0}, {-sin(ps), 0, cos(ps)}};
  double drx[3][3] = {
      {0, 0, 0}, {0, -sin(ga), -cos(ga)}, {0, cos(ga), -sin(ga)}};
  double drz[3][3] = {
      {-sin(th), -cos(th), 0}, {cos(th), -sin(th), 0}, {0, 0, 0}};
  double dry[3][3] = {
      {-sin(ps), 0, cos(ps)}, {0, 0, 0}, {-cos(ps), 0, -sin(ps)}};
  double B[3][3], t[3][3], a[3][3], b[3][3], c[3][3], dB[3][3], Bt[3][3],
      Om[3][3];
  rotation(ga, th, ps, B);
  mat_mul(drx, rz, t);
  mat_mul(t, ry, a);
  mat_mul(rx, drz, t);
  mat_mul(t, ry, b);
  mat_mul(rx, rz, t);
  mat_mul(t, dry, c);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      dB[i][j] = a[i][j] * q[3] + b[i][j] * q[1] + c[i][j] * q[5];
      Bt[i][j] = B[j][i];
    }
  mat_mul(Bt, dB, Om);
  double w[3] = {Om[2][1], Om[0][2], Om[1][0]};
  /* u = B^T (nu e_x) + w x (0, -1, 0) = B^T (nu e_x) + (w_z, 0, -w_x) */
  double u[3] = {nu * B[0][0] + w[2], nu * B[0][1], nu * B[0][2] - w[0]};
  if (u_len != NULL)
    *u_len = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (om != NULL)
    memcpy(om, w, sizeof w);
  return atan2(u[2], u[0]);
}

static void from_euler_should_agree_with_the_rotation_matrices(void **state) {
  (void)state;
  uint64_t s = 2718;
  double worst_w = 0.0, worst_b = 0.0, worst_db = 0.0;
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    double w0 = m.derived.w0;
    for (int rep = 0; rep < 40; rep++) {
      double q[N], y[N], nu;
      q[0] = uniform(&s, -0.6, 0.6);
      q[1] = uniform(&s, -0.6, 0.6);
      q[2] = uniform(&s, -1.2, 1.2);
      q[3] = uniform(&s, -1.0, 1.0);
      q[4] = uniform(&s, -0.8, 0.8);
      q[5] = uniform(&s, -1.5, 1.5);
      nu = uniform(&s, 0.8, 3.0);
      assert_int_equal(cylstab_model_from_euler(&m, nu, q, y), CYLSTAB_OK);
      for (int c = 0; c < 4; c++)
        assert_true(y[c] == q[c]);
      double u_len, om[3], w[3];
      double beta = sideslip_of(nu, q, &u_len, om);
      assert_int_equal(cylstab_model_body_rates(&m, nu, y, w), CYLSTAB_OK);
      for (int i = 0; i < 3; i++) {
        worst_w = fmax(worst_w, fabs(w[i] / w0 - om[i]));
        assert_true(fabs(w[i] / w0 - om[i]) < 1e-12);
      }
      worst_b = fmax(worst_b, fabs(y[CYLSTAB_BETA] - beta));
      assert_true(fabs(y[CYLSTAB_BETA] - beta) < 1e-12);
      cylstab_model_large_kin kin;
      kinematics(&m, nu, y, &kin);
      assert_true(fabs(kin.u - u_len) < 1e-12);
      /* beta' along the motion */
      double f[N];
      rhs_ok(&m, nu, y, f);
      double acc[3] = {f[CYLSTAB_DTHETA], f[CYLSTAB_DGAMMA], kin.ddpsi};
      const double h = 1e-5;
      double qp[N], qm[N];
      for (int k = 0; k < 3; k++) {
        int a = 2 * k, r = 2 * k + 1;
        qp[a] = q[a] + h * q[r] + 0.5 * h * h * acc[k];
        qm[a] = q[a] - h * q[r] + 0.5 * h * h * acc[k];
        qp[r] = q[r] + h * acc[k];
        qm[r] = q[r] - h * acc[k];
      }
      double dbeta =
          (sideslip_of(nu, qp, NULL, NULL) - sideslip_of(nu, qm, NULL, NULL)) /
          (2.0 * h);
      worst_db = fmax(worst_db, fabs(y[CYLSTAB_DBETA] - dbeta));
      assert_true(fabs(y[CYLSTAB_DBETA] - dbeta) < 1e-8);
    }
  }
  print_message("from Euler angles against the rotation matrices: rates "
                "%.2g, beta %.2g, beta' %.2g\n",
                worst_w, worst_b, worst_db);
}

/* The large model's default start is the body at rest in yaw: psi = 0.01,
 * psi' = 0 (kinematics of the converted state), all else zero, so
 * beta = 0.01 and beta' = -eps' = -gamma''/nu (eps' = N'/D at gamma' =
 * theta = theta' = 0, N' = gamma''); the old start, the state with
 * beta' = 0, spins at psi' = eps' = gamma''/nu != 0. System (10)'s default
 * start stays the state all zero but beta = 0.01. */
static void
default_start_should_release_the_body_without_yaw_spin(void **state) {
  (void)state;
  cylstab_model m;
  make_model(CYLSTAB_AERO_PIECEWISE, &m);
  cylstab_model_start st;
  cylstab_model_start_default(CYLSTAB_MODEL_LARGE, &st);
  assert_int_equal(st.euler, 1);
  const double nus[] = {0.5, 1.5, 2.28, 3.5};
  for (size_t i = 0; i < sizeof nus / sizeof nus[0]; i++) {
    double nu = nus[i], y[N], f[N];
    assert_int_equal(cylstab_model_start_state(&m, nu, &st, y), CYLSTAB_OK);
    cylstab_model_large_kin kin;
    kinematics(&m, nu, y, &kin);
    assert_true(fabs(kin.psi - 0.01) < 1e-15);
    assert_true(fabs(kin.dpsi) < 1e-15);
    for (int c = 0; c < 4; c++)
      assert_true(y[c] == 0.0);
    assert_true(y[CYLSTAB_BETA] == 0.01);
    rhs_ok(&m, nu, y, f);
    assert_true(f[CYLSTAB_DGAMMA] != 0.0);
    assert_true(fabs(y[CYLSTAB_DBETA] + f[CYLSTAB_DGAMMA] / nu) <
                1e-14 * fabs(f[CYLSTAB_DGAMMA] / nu));
    double old[N] = {0, 0, 0, 0, 0.01, 0};
    kinematics(&m, nu, old, &kin);
    assert_true(fabs(kin.dpsi) > 1e-4);
  }
  cylstab_model_start_default(CYLSTAB_MODEL_SMALL, &st);
  assert_int_equal(st.euler, 0);
  cylstab_model m10 = as_small(&m);
  double y[N];
  assert_int_equal(cylstab_model_start_state(&m10, 2.28, &st, y), CYLSTAB_OK);
  for (int c = 0; c < N; c++)
    assert_true(y[c] == (c == CYLSTAB_BETA ? 0.01 : 0.0));
}

/* Reference values of the right-hand side from an independent evaluation
 * of the equations of the document (sympy, exact rationals, the psi'
 * equation solved to 40 digits, beta'' as the gradient of beta'(w) along
 * w'), linear table cxa = 1.1, cza = -3.7 beta, my = -2.2 beta, R = 0.3,
 * R1 = 1.5, L/l = 0.45, czs = 3, mys = 2, mu = 2, delta = 88,
 * Jy/(m l^2) = 0.05, nu = 2.3. Agreement to 1e-13 relative (the values are
 * rounded to 17 digits; measured 7e-16). */
static void rhs_should_match_symbolic_reference_values(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.aero = CYLSTAB_AERO_LINEAR;
  p.cxa0 = 1.1;
  p.cza_b = -3.7;
  p.my_b = -2.2;
  p.R = 0.3;
  p.R1 = 1.5;
  p.L_over_l = 0.45;
  p.czs = 3.0;
  p.mys = 2.0;
  p.mu = 2.0;
  p.delta = 88.0;
  cylstab_model m;
  large_init(&p, &m);
  m.Jy_ml2 = 0.05;
  const double ys[3][N] = {{-0.3, 0.4, 0.7, -0.5, 0.15, 0.25},
                           {0.1, -0.2, -1.2, 0.9, -0.2, -0.6},
                           {0.0, 0.0, 1.5, 0.0, 0.0, 0.0}};
  const double want[3][N] = {
      {0.4, -1.7531997017720551, -0.5, 1.4772255901507263, 0.25,
       -4.9210912729822658},
      {-0.2, -1.003960169007027, 0.9, -1.2694292381738963, -0.6,
       8.483505168784383},
      {0.0, -1.7457, 0.0, -1.2507774126696607, 0.0, 0.98184463422802526}};
  const double dpsi[3] = {0.65210889037285535, -0.93744805384181196,
                          -0.54381626637811331};
  double worst = 0.0;
  for (int i = 0; i < 3; i++) {
    double f[N];
    rhs_ok(&m, 2.3, ys[i], f);
    for (int c = 0; c < N; c++) {
      double e = fabs(f[c] - want[i][c]) / fmax(1.0, fabs(want[i][c]));
      worst = fmax(worst, e);
      assert_true(e <= 1e-13);
    }
    cylstab_model_large_kin kin;
    kinematics(&m, 2.3, ys[i], &kin);
    assert_true(fabs(kin.dpsi - dpsi[i]) < 1e-13);
  }
  print_message("symbolic reference: worst relative difference %.2g\n", worst);
}

/* The ODE wrapper carries the large model's callbacks and (10)'s layout. */
static void ode_should_use_the_large_callbacks(void **state) {
  (void)state;
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    cylstab_ode ode;
    cylstab_model_ode(&m, 1.7, &ode);
    assert_int_equal(ode.n, N);
    assert_true(ode.p == 1.7);
    assert_true(ode.user == &m);
    assert_true(ode.rhs == cylstab_model_large_rhs);
    assert_true(ode.jac == cylstab_model_large_jac);
    assert_int_equal(ode.n_switch, kinds[t] == CYLSTAB_AERO_PRINTED ? 4 : 0);
    assert_int_equal(ode.bounded[0] + ode.bounded[2] + ode.bounded[4], 3);
    assert_string_equal(ode.names[4], "beta");
    assert_true(ode.domain == cylstab_model_domain);
  }
}

/* ---- small orbits ------------------------------------------------------ */

/* Largest deviation between the large model and system (10) over
 * tau in [0, 2 pi] (RK4, h = 0.01, the same steps for both) from the
 * equilibrium of each plus amp * v; per block: pitch (0, 1) and
 * roll-yaw (2..5). */
static void orbit_difference(const cylstab_model *m, double nu, const double *v,
                             double amp, double *d_pitch, double *d_rollyaw) {
  double yl[N], ys[N], el[N], es[N];
  cylstab_model m10 = as_small(m);
  cylstab_model_large_trivial_state(m, nu, el);
  cylstab_model_trivial_state(&m10, nu, es);
  for (int i = 0; i < N; i++) {
    yl[i] = el[i] + amp * v[i];
    ys[i] = es[i] + amp * v[i];
  }
  *d_pitch = *d_rollyaw = 0.0;
  const double h = 0.01;
  for (int s = 0; s < 628; s++) {
    rk4_step(m, nu, h, yl);
    rk4_step_fn(cylstab_model_rhs, &m10, nu, h, ys);
    for (int i = 0; i < N; i++) {
      double d = fabs((yl[i] - el[i]) - (ys[i] - es[i]));
      if (i < 2)
        *d_pitch = fmax(*d_pitch, d);
      else
        *d_rollyaw = fmax(*d_rollyaw, d);
    }
  }
}

/* Least-squares slope of log d against log amp. */
static double log_slope(const double *amp, const double *d, int n) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; i++) {
    double x = log(amp[i]), y = log(d[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* With R = 0 the two models have the same equilibrium (theta0 = 0) and the
 * same linearization (every term the reduction drops at linear order
 * carries a factor R or theta0 = O(R)), so orbits from the same start near
 * the equilibrium differ at second order in the amplitude. Start on the
 * pendulum mode of the linearization (gamma = e^{i tau}, beta = B e^{i tau},
 * B from the yaw equation forced by the roll), amplitudes 1e-3 .. 1e-1 over
 * tau in [0, 2 pi], and fit the slope of log(difference):
 *  - pitch: 2 (measured 1.975): the large model's gyroscopic term
 *    -j wy gamma' cos theta drives the pitch at second order, (10) not;
 *  - roll and yaw: 3 (measured 2.97): their equations agree to second
 *    order too;
 *  - both together: > 1.9, i.e. no first-order difference (measured 2.4,
 *    the third-order part dominating at the larger amplitudes).
 * The RK4 errors of the two runs are the same to first order in the
 * amplitude (the same linear map, the same steps) and cancel. With the
 * defaults (R > 0) the linearizations differ (section 8 of the document):
 * the difference is first order, the slope between the two smallest
 * amplitudes 1 (measured 0.999). Tolerances 0.1 on the slopes (0.05 on the
 * first-order one, which has no competing term). */
static void
small_orbits_should_agree_with_system_10_to_second_order(void **state) {
  (void)state;
  const double amps[5] = {1e-3, 3e-3, 1e-2, 3e-2, 1e-1};
  for (int with_air = 0; with_air < 2; with_air++) {
    cylstab_params p;
    cylstab_params_default(&p);
    if (!with_air)
      p.R = 0.0;
    cylstab_model m;
    large_init(&p, &m);
    const double nu = 1.5;
    double R1 = m.R1, k = m.k, mys = m.mys;
    double ml = m.mu * m.L_over_l, m1 = -2.553;
    /* B (-1 - i R1 nu (mu L/l - mys k) - R1 nu^2 m1) = R1 mys k + i/nu */
    double ar = -1.0 - R1 * nu * nu * m1, ai = -R1 * nu * (ml - mys * k);
    double br = R1 * mys * k, bi = 1.0 / nu, den = ar * ar + ai * ai;
    double Br = (br * ar + bi * ai) / den, Bi = (bi * ar - br * ai) / den;
    double v[N] = {0.0, 0.0, 1.0, 0.0, Br, -Bi};
    double dp[5], dr[5], dt[5];
    for (int i = 0; i < 5; i++) {
      orbit_difference(&m, nu, v, amps[i], &dp[i], &dr[i]);
      dt[i] = fmax(dp[i], dr[i]);
    }
    double s_all = log_slope(amps, dt, 5), s_ry = log_slope(amps, dr, 5);
    print_message("R = %.4g: differences %.2g .. %.2g; slope %.3f "
                  "(pitch %.3f, roll-yaw %.3f)\n",
                  m.R, dt[0], dt[4], s_all, log_slope(amps, dp, 5), s_ry);
    if (!with_air) {
      assert_true(s_all > 1.9);
      assert_true(fabs(log_slope(amps, dp, 5) - 2.0) < 0.1);
      assert_true(fabs(s_ry - 3.0) < 0.1);
    } else {
      double s01 = log(dt[1] / dt[0]) / log(amps[1] / amps[0]);
      print_message("R > 0: slope between the two smallest amplitudes %.3f\n",
                    s01);
      assert_true(fabs(s01 - 1.0) < 0.05);
    }
  }
}

/* The linear system z' = J z (user: the column-major 6x6 matrix J). */
static int linear_rhs(double t, const double *y, double nu, double *f,
                      void *user) {
  (void)t;
  (void)nu;
  const double *J = user;
  for (int i = 0; i < N; i++) {
    f[i] = 0.0;
    for (int j = 0; j < N; j++)
      f[i] += J[i + j * N] * y[j];
  }
  return 0;
}

/* With the defaults (R > 0) the two linearizations differ by the terms the
 * reduction drops (linearization_should_match_system_10_up_to_the_dropped_
 * terms checks that difference against its closed form), so small orbits
 * differ at first order. This says that this is the only first-order
 * difference: the difference of the orbits minus amp times the difference
 * of the two linear flows, z' = J_large z and z' = J_10 z from the same
 * start v (each Jacobian at its own equilibrium), is second order in the
 * amplitude. The linear flows are stepped with the same RK4 steps: at an
 * equilibrium the derivative of an RK4 step of the nonlinear system is the
 * RK4 step of its linearization, so the discretization cancels at first
 * order and what remains is the quadratic part of the equations (the
 * large model's pitch, even under the reflection, is driven at second
 * order by roll and yaw; (10)'s is not). Amplitudes 1e-3 .. 1e-1, tau in
 * [0, 2 pi] at nu = 1.5 and 2.28, start on the roll direction plus a
 * sideslip. The remainder / amp^2 is constant at the small amplitudes
 * (0.483, 0.483, 0.681, 1.87, 3.01 at nu = 1.5; 0.2023, 0.2023, 0.2021,
 * 0.396, 1.15 at 2.28: the third order shows at the larger ones, where the
 * sines and cosines and the flow angles of the large model part from (10)'s
 * polynomials), so: the slope between the two smallest amplitudes is 2
 * (measured 1.9988, 1.9999; tolerance 0.05), the slope fitted over all five
 * is above 1.9 (no first-order part left: measured 2.44, 2.36), and at 1e-3
 * the remainder is below 1 % of the difference (0.13 %, 0.03 %). Without
 * the linear flows' difference the same figures are the difference's own,
 * of slope 1: the test tells the two apart. */
static void
small_orbits_should_differ_from_system_10_by_the_linear_terms(void **state) {
  (void)state;
  const double amps[5] = {1e-3, 3e-3, 1e-2, 3e-2, 1e-1};
  const double nus[2] = {1.5, 2.28};
  const double v[N] = {0.0, 0.0, 1.0, 0.0, 0.3, -0.2};
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_model m;
  large_init(&p, &m);
  cylstab_model m10 = as_small(&m);
  for (int k = 0; k < 2; k++) {
    const double nu = nus[k], h = 0.01;
    double el[N], es[N], Jl[N * N], Js[N * N];
    cylstab_model_large_trivial_state(&m, nu, el);
    cylstab_model_trivial_state(&m10, nu, es);
    assert_int_equal(cylstab_model_large_jac(0.0, el, nu, Jl, &m), 0);
    assert_int_equal(cylstab_model_jac(0.0, es, nu, Js, &m10), 0);
    double rem[5], dif[5];
    for (int a = 0; a < 5; a++) {
      double yl[N], ys[N], zl[N], zs[N];
      for (int i = 0; i < N; i++) {
        yl[i] = el[i] + amps[a] * v[i];
        ys[i] = es[i] + amps[a] * v[i];
        zl[i] = zs[i] = v[i];
      }
      rem[a] = dif[a] = 0.0;
      for (int s = 0; s < 628; s++) {
        rk4_step(&m, nu, h, yl);
        rk4_step_fn(cylstab_model_rhs, &m10, nu, h, ys);
        rk4_step_fn(linear_rhs, Jl, nu, h, zl);
        rk4_step_fn(linear_rhs, Js, nu, h, zs);
        for (int i = 0; i < N; i++) {
          double d = (yl[i] - el[i]) - (ys[i] - es[i]);
          dif[a] = fmax(dif[a], fabs(d));
          rem[a] = fmax(rem[a], fabs(d - amps[a] * (zl[i] - zs[i])));
        }
      }
    }
    double slope = log_slope(amps, rem, 5);
    print_message("nu = %.2f: difference %.3g .. %.3g, remainder %.3g .. "
                  "%.3g (%.2g %% at 1e-3), slope %.3f\n",
                  nu, dif[0], dif[4], rem[0], rem[4], 100.0 * rem[0] / dif[0],
                  slope);
    double s01 = log(rem[1] / rem[0]) / log(amps[1] / amps[0]);
    print_message("nu = %.2f: slope of the remainder between the two "
                  "smallest amplitudes %.4f\n",
                  nu, s01);
    assert_true(slope > 1.9);
    assert_true(fabs(s01 - 2.0) < 0.05);
    assert_true(rem[0] < 0.01 * dif[0]);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(pendulum_should_have_the_elliptic_period),
      cmocka_unit_test(energy_should_be_conserved_without_air),
      cmocka_unit_test(rhs_should_commute_with_the_roll_yaw_reflection),
      cmocka_unit_test(rhs_should_match_the_jacobian_passes),
      cmocka_unit_test(jac_should_match_central_differences),
      cmocka_unit_test(options_should_change_only_their_terms),
      cmocka_unit_test(
          rhs_should_give_the_flow_derivative_of_the_sideslip_rate),
      cmocka_unit_test(
          linearization_should_match_system_10_up_to_the_dropped_terms),
      cmocka_unit_test(body_rates_should_match_rotation_matrix_rates),
      cmocka_unit_test(aero_loads_should_be_the_moments_of_the_force_vectors),
      cmocka_unit_test(trivial_state_should_be_an_equilibrium),
      cmocka_unit_test(rhs_should_reject_bad_speed_and_non_finite_state),
      cmocka_unit_test(kinematics_should_round_trip_through_euler_angles),
      cmocka_unit_test(from_euler_should_agree_with_the_rotation_matrices),
      cmocka_unit_test(default_start_should_release_the_body_without_yaw_spin),
      cmocka_unit_test(rhs_should_match_symbolic_reference_values),
      cmocka_unit_test(ode_should_use_the_large_callbacks),
      cmocka_unit_test(
          small_orbits_should_agree_with_system_10_to_second_order),
      cmocka_unit_test(
          small_orbits_should_differ_from_system_10_by_the_linear_terms),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
