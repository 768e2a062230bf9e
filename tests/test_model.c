/* The equations of motion, system (10) of docs/model.md section 2: right-hand
 * side against the equations written out here independently, the analytic
 * Jacobian against central differences in every aerodynamic sub-range, the
 * trivial equilibrium, switching functions and body-axis rates; the two
 * options on (10) (rates = rotation, stab_roll = derived) against
 * independent computations (the rates of the rotation matrices, the force
 * of the stabilizer plate from its velocity); the selection of the model. */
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

/* Deterministic generator (xorshift64*), so a failure is reproducible. */
static double uniform(uint64_t *s, double lo, double hi) {
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  uint64_t r = *s * 2685821657736338717ull;
  return lo + (hi - lo) * (double)(r >> 11) / 9007199254740992.0;
}

static void make_model(cylstab_aero_kind kind, cylstab_model *m) {
  cylstab_params p;
  cylstab_params_default(&p);
  p.aero = kind;
  /* the linear table with values unlike the defaults, so that a mix-up of
   * table parameters shows */
  p.cxa0 = 1.1;
  p.cza_b = -3.7;
  p.my_b = -2.2;
  cylstab_diag diag;
  assert_int_equal(cylstab_model_init(&p, m, &diag), 0);
}

static const cylstab_aero_kind kinds[3] = {
    CYLSTAB_AERO_PIECEWISE, CYLSTAB_AERO_PRINTED, CYLSTAB_AERO_LINEAR};

/* System (10) as docs/model.md writes it. */
static void rhs_by_hand(const cylstab_model *m, const double *y, double nu,
                        double *f) {
  double c[3];
  cylstab_aero_coeffs(&m->aero, y[4], c);
  double cxa = c[0], cza = c[1], my = c[2];
  double k = m->L_over_l / 2.0;
  double sb = y[5] - y[2] / nu;
  f[0] = y[1];
  f[1] = -y[0] + m->R * nu * (-nu * cxa + y[3] * cza - 2.0 * cxa * y[1]);
  f[2] = y[3];
  f[3] = -y[2] + m->R * nu * (-nu * cza - cxa * y[3] - m->czs * k * sb);
  f[4] = y[5];
  f[5] = m->R1 * nu * nu * my +
         m->R1 * nu *
             (-m->mys * k * sb +
              m->mu * m->L_over_l * y[5] * (1.0 - m->delta * y[4] * y[4])) +
         y[3] / nu;
}

/* A random state with |beta| in [lo, hi] and the given sign. */
static void random_state(uint64_t *s, double lo, double hi, double sgn,
                         double *y, double *nu) {
  y[0] = uniform(s, -0.3, 0.3);
  y[1] = uniform(s, -0.5, 0.5);
  y[2] = uniform(s, -1.0, 1.0);
  y[3] = uniform(s, -1.0, 1.0);
  y[4] = sgn * uniform(s, lo, hi);
  y[5] = uniform(s, -1.0, 1.0);
  *nu = uniform(s, 0.3, 3.0);
}

/* Sub-ranges of |beta|, kept 1e-3 away from the table boundaries 0.27 and
 * 0.34 (much more than the difference step below, so that no difference
 * straddles a jump of the printed table). */
static const double ranges[3][2] = {{0.0, 0.269}, {0.271, 0.339}, {0.341, 0.8}};

static void rhs_should_match_system_10(void **state) {
  (void)state;
  uint64_t s = 12345;
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    for (int r = 0; r < 3; r++)
      for (int sgn = -1; sgn <= 1; sgn += 2)
        for (int rep = 0; rep < 20; rep++) {
          double y[N], nu, f[N], g[N];
          random_state(&s, ranges[r][0], ranges[r][1], sgn, y, &nu);
          assert_int_equal(cylstab_model_rhs(0.0, y, nu, f, &m), 0);
          rhs_by_hand(&m, y, nu, g);
          /* same formula, possibly other evaluation order: rounding of
           * terms of size <= ~10 */
          for (int i = 0; i < N; i++)
            assert_true(fabs(f[i] - g[i]) <= 1e-13 * fmax(1.0, fabs(g[i])));
        }
  }
}

/* Central differences with step h: truncation error h^2/6 |f'''|, with
 * |f'''| <= ~2e3 here (third beta-derivatives of the middle cubics, up to
 * 5262 for cza, times R nu^2 <= 0.14, and of my, 642, times R1 nu^2 <= 2.3),
 * i.e. <= 3.5e-8 for h = 1e-5; rounding eps |f| / h <= 2e-16 * 10 / 1e-5 =
 * 2e-10. The Frobenius norm of the Jacobian is >= sqrt(3) (the three unit
 * entries), so the norm-relative error of a correct Jacobian is below
 * sqrt(36) * 3.5e-8 / sqrt(3) = 1.3e-7 (measured: 4.8e-9), under the 1e-6
 * asked for; the smallest term of the Jacobian, R czs k = 7e-3, against a
 * norm <= ~30 makes a wrong or missing entry > 2e-4. */
#define FD_STEP 1e-5
#define JAC_REL_TOL 1e-6

static double jac_rel_error(const cylstab_model *m, const double *y,
                            double nu) {
  double jac[N * N], fp[N], fm[N], yp[N];
  assert_int_equal(cylstab_model_jac(0.0, y, nu, jac, (void *)m), 0);
  double num = 0.0, den = 0.0;
  for (int j = 0; j < N; j++) {
    double h = FD_STEP * fmax(1.0, fabs(y[j]));
    memcpy(yp, y, sizeof yp);
    yp[j] = y[j] + h;
    assert_int_equal(cylstab_model_rhs(0.0, yp, nu, fp, (void *)m), 0);
    yp[j] = y[j] - h;
    assert_int_equal(cylstab_model_rhs(0.0, yp, nu, fm, (void *)m), 0);
    for (int i = 0; i < N; i++) {
      double fd = (fp[i] - fm[i]) / (2.0 * h);
      double e = jac[i + j * N] - fd;
      num += e * e;
      den += jac[i + j * N] * jac[i + j * N];
    }
  }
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
        for (int rep = 0; rep < 30; rep++) {
          double y[N], nu;
          random_state(&s, ranges[r][0], ranges[r][1], sgn, y, &nu);
          double e = jac_rel_error(&m, y, nu);
          worst = fmax(worst, e);
          if (!(e < JAC_REL_TOL))
            fail_msg("table %d range %d sign %d: Jacobian error %g", t, r, sgn,
                     e);
        }
  }
  print_message("Jacobian: worst norm-relative error %.3g\n", worst);
}

/* The stabilizer and roll-coupling terms are off with the defaults' R
 * small; exercise them with larger values as well. */
static void jac_should_match_with_strong_coupling(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.R = 0.3;
  p.R1 = 1.5;
  p.L_over_l = 0.9;
  p.czs = 3.0;
  p.mys = 2.0;
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
  uint64_t s = 42;
  for (int r = 0; r < 3; r++)
    for (int rep = 0; rep < 20; rep++) {
      double y[N], nu;
      random_state(&s, ranges[r][0], ranges[r][1], rep % 2 ? 1.0 : -1.0, y,
                   &nu);
      assert_true(jac_rel_error(&m, y, nu) < JAC_REL_TOL);
    }
}

/* docs/model.md section 5: gamma = beta = 0, theta = -R nu^2 cxa(0) is an
 * equilibrium for every nu > 0. cxa(0) = 0.962 for the measured tables and
 * cxa0 for the linear one; R is the derived default. Rounding: the two
 * terms of theta'' are R nu^2 cxa ~ 0.1 in size. */
static void trivial_state_should_be_an_equilibrium(void **state) {
  (void)state;
  const double nus[] = {0.1, 0.8, 1.5, 2.28, 2.6, 5.0};
  const double cxa0[3] = {0.962, 0.962, 1.1};
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    /* R = rho s l / (2 m), s = pi D^2 / 4, from the docs/model.md defaults */
    double R =
        1.2 * (3.14159265358979323846 * 0.25 * 0.25 / 4.0) * 1.06 / (2.0 * 2.0);
    for (size_t i = 0; i < sizeof nus / sizeof nus[0]; i++) {
      double nu = nus[i];
      double want = -R * nu * nu * cxa0[t];
      double th = cylstab_model_trivial_theta(&m, nu);
      assert_true(fabs(th - want) <= 1e-14 * fabs(want));
      double y[N], f[N];
      cylstab_model_trivial_state(&m, nu, y);
      assert_true(y[0] == th);
      for (int k = 1; k < N; k++)
        assert_true(y[k] == 0.0);
      assert_int_equal(cylstab_model_rhs(0.0, y, nu, f, &m), 0);
      for (int k = 0; k < N; k++)
        assert_true(fabs(f[k]) <= 1e-15 * fmax(1.0, nu * nu));
    }
  }
}

static void rhs_should_reject_bad_speed_and_non_finite_state(void **state) {
  (void)state;
  cylstab_model m;
  make_model(CYLSTAB_AERO_PIECEWISE, &m);
  double y[N] = {0, 0, 0, 0, 0.01, 0}, f[N], jac[N * N];
  assert_int_not_equal(cylstab_model_rhs(0.0, y, 0.0, f, &m), 0);
  assert_int_not_equal(cylstab_model_rhs(0.0, y, -1.0, f, &m), 0);
  assert_int_not_equal(cylstab_model_rhs(0.0, y, NAN, f, &m), 0);
  assert_int_not_equal(cylstab_model_jac(0.0, y, 0.0, jac, &m), 0);
  assert_int_not_equal(cylstab_model_jac(0.0, y, -1.0, jac, &m), 0);
  y[3] = NAN;
  assert_int_not_equal(cylstab_model_rhs(0.0, y, 1.0, f, &m), 0);
  y[3] = INFINITY;
  assert_int_not_equal(cylstab_model_rhs(0.0, y, 1.0, f, &m), 0);
}

/* Only the printed table has jumps, so only it carries switching functions,
 * which vanish exactly at beta = +-0.27 and +-0.34. */
static void ode_should_carry_switches_for_the_printed_table_only(void **state) {
  (void)state;
  for (int t = 0; t < 3; t++) {
    cylstab_model m;
    make_model(kinds[t], &m);
    cylstab_ode ode;
    cylstab_model_ode(&m, 1.7, &ode);
    assert_int_equal(ode.n, N);
    assert_true(ode.p == 1.7);
    assert_true(ode.user == &m);
    assert_non_null(ode.jac);
    assert_non_null(ode.bounded);
    /* the three angles are bounded, the rates not (docs/model.md section 7) */
    assert_int_equal(ode.bounded[0] + ode.bounded[2] + ode.bounded[4], 3);
    assert_int_equal(ode.bounded[1] + ode.bounded[3] + ode.bounded[5], 0);
    if (kinds[t] != CYLSTAB_AERO_PRINTED) {
      assert_int_equal(ode.n_switch, 0);
      continue;
    }
    assert_int_equal(ode.n_switch, 4);
    const double at[4] = {0.27, -0.27, 0.34, -0.34};
    for (int i = 0; i < 4; i++) {
      double y[N] = {0, 0, 0, 0, at[i], 0}, g[4];
      assert_int_equal(ode.switches(0.0, y, ode.p, g, ode.user), 0);
      int zeros = 0;
      for (int j = 0; j < 4; j++)
        zeros += g[j] == 0.0;
      assert_int_equal(zeros, 1);
    }
  }
}

/* docs/model.md section 7, psi = beta + gamma'/nu:
 * wx = theta' sin psi + gamma' cos psi cos theta, wy = psi' - gamma' sin
 * theta, wz = theta' cos psi - gamma' sin psi cos theta, times w0. */
static void body_rates_should_follow_section_7(void **state) {
  (void)state;
  cylstab_model m;
  make_model(CYLSTAB_AERO_PIECEWISE, &m);
  double nu = 1.3;
  double y[N] = {0.05, -0.2, 0.3, 0.4, 0.1, -0.25}, f[N], w[3];
  assert_int_equal(cylstab_model_rhs(0.0, y, nu, f, &m), 0);
  assert_int_equal(cylstab_model_body_rates(&m, nu, y, w), 0);
  double w0 = sqrt(9.81 / 1.06);
  double psi = y[4] + y[3] / nu, dpsi = y[5] + f[3] / nu;
  double wx = y[1] * sin(psi) + y[3] * cos(psi) * cos(y[0]);
  double wy = dpsi - y[3] * sin(y[0]);
  double wz = y[1] * cos(psi) - y[3] * sin(psi) * cos(y[0]);
  assert_true(fabs(w[0] - w0 * wx) < 1e-14);
  assert_true(fabs(w[1] - w0 * wy) < 1e-14);
  assert_true(fabs(w[2] - w0 * wz) < 1e-14);
  /* theta' = gamma' = 0: wx = wz = 0, wy = w0 psi' = w0 (beta' +
   * gamma''/nu) */
  double yy[N] = {0, 0, 0, 0, 0, 0.3};
  assert_int_equal(cylstab_model_rhs(0.0, yy, nu, f, &m), 0);
  assert_int_equal(cylstab_model_body_rates(&m, nu, yy, w), 0);
  assert_true(fabs(w[1] - w0 * (0.3 + f[3] / nu)) < 1e-14);
  assert_true(w[0] == 0.0 && w[2] == 0.0);
  assert_int_not_equal(cylstab_model_body_rates(&m, 0.0, y, w), 0);
}

/* cylstab_model_from_euler on system (10) inverts (10)'s own kinematics
 * (eq. (8), docs/model.md section 7): the yaw angle and rate recovered
 * from the body rates cylstab_model_body_rates gives at the converted
 * state (rates = spec: with a = gamma' cos theta, wx = theta' sin psi +
 * a cos psi and wz = theta' cos psi - a sin psi give psi = atan2(theta' wx
 * - a wz, a wx + theta' wz); wy = w0 (psi' - gamma' sin theta)) are q's,
 * with either sign of the stabilizer's roll term (which makes gamma''
 * depend on beta': the affine solve of the conversion). Rounding only:
 * 1e-12 (measured 3.3e-16). theta, theta', gamma, gamma' are kept. */
static void from_euler_should_invert_the_kinematics_of_eq_8(void **state) {
  (void)state;
  uint64_t s = 1618;
  double worst = 0.0;
  for (int sr = 0; sr < 2; sr++) {
    cylstab_params p;
    cylstab_params_default(&p);
    p.stab_roll = sr ? CYLSTAB_STAB_ROLL_DERIVED : CYLSTAB_STAB_ROLL_SPEC;
    cylstab_model m;
    assert_int_equal(cylstab_model_init(&p, &m, NULL), CYLSTAB_OK);
    assert_true(m.czs_roll != 0.0);
    double w0 = m.derived.w0;
    for (int rep = 0; rep < 50; rep++) {
      double q[N], y[N], w[3], nu = uniform(&s, 0.5, 3.0);
      q[0] = uniform(&s, -0.3, 0.3);
      q[1] = uniform(&s, 0.2, 0.8) * (rep % 2 ? 1.0 : -1.0);
      q[2] = uniform(&s, -0.5, 0.5);
      q[3] = uniform(&s, 0.2, 0.8) * (rep % 3 ? 1.0 : -1.0);
      q[4] = uniform(&s, -0.4, 0.4);
      q[5] = uniform(&s, -1.0, 1.0);
      assert_int_equal(cylstab_model_from_euler(&m, nu, q, y), CYLSTAB_OK);
      for (int c = 0; c < 4; c++)
        assert_true(y[c] == q[c]);
      assert_int_equal(cylstab_model_body_rates(&m, nu, y, w), CYLSTAB_OK);
      double a = q[3] * cos(q[0]);
      double psi = atan2(q[1] * w[0] - a * w[2], a * w[0] + q[1] * w[2]);
      double dpsi = w[1] / w0 + q[3] * sin(q[0]);
      worst = fmax(worst, fmax(fabs(psi - q[4]), fabs(dpsi - q[5])));
      assert_true(fabs(psi - q[4]) < 1e-12);
      assert_true(fabs(dpsi - q[5]) < 1e-12);
    }
    double q[N] = {0, 0, 0.1, 0, 0, 0}, y[N];
    assert_int_equal(cylstab_model_from_euler(&m, 0.0, q, y),
                     CYLSTAB_ERR_INPUT);
    q[5] = NAN;
    assert_int_equal(cylstab_model_from_euler(&m, 1.0, q, y), CYLSTAB_ERR_RHS);
  }
  print_message("(10) from Euler angles: worst %.2g\n", worst);
}

/* The model takes the derived numbers of the parameter set. */
static void init_should_take_the_derived_numbers(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.mys = 0.7;
  p.czs = 1.5;
  p.mu = 2.5;
  p.delta = 100.0;
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
  /* docs/model.md: R = 0.0156098, R1 = 0.253711, L/l = 0.433962 (six digits) */
  assert_true(fabs(m.R / 0.0156098 - 1.0) < 5e-6);
  assert_true(fabs(m.R1 / 0.253711 - 1.0) < 5e-6);
  assert_true(fabs(m.L_over_l / 0.433962 - 1.0) < 5e-6);
  assert_true(fabs(m.k - 0.46 / (2.0 * 1.06)) < 1e-15);
  assert_true(m.mys == 0.7 && m.czs == 1.5 && m.mu == 2.5 && m.delta == 100.0);
  assert_int_equal(m.aero.kind, CYLSTAB_AERO_PIECEWISE);
  p.valid_angle = 2.0; /* > valid_angle_max: inconsistent set */
  cylstab_diag diag;
  assert_int_equal(cylstab_model_init(&p, &m, &diag), CYLSTAB_ERR_INPUT);
  assert_true(strstr(diag.message, "valid_angle") != NULL);
}

/* ---- rates = spec | rotation ------------------------------------------- */

static void mat_mul(double a[3][3], double b[3][3], double c[3][3]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      c[i][j] = 0.0;
      for (int k = 0; k < 3; k++)
        c[i][j] += a[i][k] * b[k][j];
    }
}

/* Body axes in normal axes (columns) for the rotation order of Section 2:
 * gamma about x_g, then theta about z'_g, then psi about y, all
 * right-handed: B = Rx(gamma) Rz(theta) Ry(psi). */
static void rotation(double ga, double th, double ps, double B[3][3]) {
  double rx[3][3] = {{1, 0, 0}, {0, cos(ga), -sin(ga)}, {0, sin(ga), cos(ga)}};
  double rz[3][3] = {{cos(th), -sin(th), 0}, {sin(th), cos(th), 0}, {0, 0, 1}};
  double ry[3][3] = {{cos(ps), 0, sin(ps)}, {0, 1, 0}, {-sin(ps), 0, cos(ps)}};
  double t[3][3];
  mat_mul(rx, rz, t);
  mat_mul(t, ry, B);
}

/* The body angular velocity: the axial vector of B^T dB/dtau, dB/dtau by
 * central differences along the angle rates (h = 1e-5: truncation
 * h^2/6 |B'''| < 1e-10 for rates ~ 1, rounding 1e-16/h = 1e-11). */
static void rotation_rates(double ga, double th, double ps, double dga,
                           double dth, double dps, double om[3]) {
  const double h = 1e-5;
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
  om[0] = Om[2][1];
  om[1] = Om[0][2];
  om[2] = Om[1][0];
}

/* rates = rotation: the body rates of system (10) (psi = beta + gamma'/nu,
 * psi' = beta' + gamma''/nu) are the rotation matrices' rates to 1e-8
 * (measured ~1e-11). rates = spec (the default) keeps docs/model.md's set: it
 * differs from them by exactly 2 theta' sin psi in wx and
 * -2 gamma' sin psi cos theta in wz (to rounding, 1e-12), wy unchanged;
 * a difference of 0.2 or more somewhere over the sample shows that the
 * check can tell the two apart. The large model ignores the key. */
static void rates_option_should_select_the_rotation_rates(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_model spec, rot;
  assert_int_equal(cylstab_model_init(&p, &spec, NULL), 0);
  assert_int_equal(spec.rates, CYLSTAB_RATES_SPEC);
  p.rates = CYLSTAB_RATES_ROTATION;
  assert_int_equal(cylstab_model_init(&p, &rot, NULL), 0);
  const double w0 = sqrt(9.81 / 1.06);
  uint64_t s = 4242;
  double worst = 0.0, apart = 0.0;
  for (int rep = 0; rep < 50; rep++) {
    double y[N], nu, f[N], ws[3], wr[3], om[3];
    random_state(&s, 0.0, 0.6, rep % 2 ? 1.0 : -1.0, y, &nu);
    assert_int_equal(cylstab_model_rhs(0.0, y, nu, f, &rot), 0);
    double psi = y[4] + y[3] / nu, dpsi = y[5] + f[3] / nu;
    rotation_rates(y[2], y[0], psi, y[3], y[1], dpsi, om);
    assert_int_equal(cylstab_model_body_rates(&rot, nu, y, wr), 0);
    assert_int_equal(cylstab_model_body_rates(&spec, nu, y, ws), 0);
    for (int i = 0; i < 3; i++) {
      worst = fmax(worst, fabs(wr[i] / w0 - om[i]));
      assert_true(fabs(wr[i] / w0 - om[i]) < 1e-8);
    }
    double dx = 2.0 * y[1] * sin(psi), dz = -2.0 * y[3] * sin(psi) * cos(y[0]);
    assert_true(fabs((ws[0] - wr[0]) / w0 - dx) < 1e-12);
    assert_true(fabs(ws[1] - wr[1]) < 1e-14);
    assert_true(fabs((ws[2] - wr[2]) / w0 - dz) < 1e-12);
    apart = fmax(apart, fmax(fabs(dx), fabs(dz)));
  }
  print_message("rates = rotation: worst %.2g against B^T dB; spec apart by "
                "up to %.3g\n",
                worst, apart);
  assert_true(apart > 0.2);
  /* the large model: the rotation rates whatever rates says */
  p.model = CYLSTAB_MODEL_LARGE;
  cylstab_model l1, l2;
  assert_int_equal(cylstab_model_init(&p, &l1, NULL), 0);
  p.rates = CYLSTAB_RATES_SPEC;
  assert_int_equal(cylstab_model_init(&p, &l2, NULL), 0);
  double y[N] = {0.1, 0.3, 0.6, -0.4, 0.2, 0.5}, a[3], b[3], c[3];
  assert_int_equal(cylstab_model_body_rates(&l1, 2.0, y, a), 0);
  assert_int_equal(cylstab_model_body_rates(&l2, 2.0, y, b), 0);
  assert_int_equal(cylstab_model_large_body_rates(&l2, 2.0, y, c), 0);
  for (int i = 0; i < 3; i++)
    assert_true(a[i] == b[i] && b[i] == c[i]);
}

/* ---- stab_roll = spec | derived ---------------------------------------- */

static void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Moments about the suspension point (dimensional, N m) at the upright
 * state (all angles zero; body axes = normal axes: x forward along the
 * motion of the suspension point, y up the cable, z = x cross y) with the
 * body turning at the yaw rate wy (1/s) about +y, at flow speed v, of
 * (a) the stabilizer plate: at the tail r = -l y - (L/2) x, its velocity
 *     relative to the air v x + wy y cross (-(L/2) x); a flat plate in the
 *     x-y plane feels a normal force against the normal component of that
 *     velocity, F = -q s czs (w . z / |w|) z (czs the paper's lift slope
 *     referred to the cylinder's cross-section s);
 * (b) the cylinder's crosswind force q s cza z at the centre -l y (the
 *     convention of (10)'s -R nu^2 cza: the same formula for both forces).
 * m_plate, m_body: r x F. */
static void plate_moments(const cylstab_params *p, double v, double wy,
                          double cza, double m_plate[3], double m_body[3]) {
  double s = 3.14159265358979323846 * p->D * p->D / 4.0;
  double q = 0.5 * p->rho * v * v;
  double r_tail[3] = {-0.5 * p->L, -p->l, 0.0};
  double omega[3] = {0.0, wy, 0.0}, arm[3] = {-0.5 * p->L, 0.0, 0.0}, rot[3];
  cross(omega, arm, rot);
  double w[3] = {v + rot[0], rot[1], rot[2]};
  double speed = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  double F[3] = {0.0, 0.0, -q * s * p->czs * w[2] / speed};
  cross(r_tail, F, m_plate);
  double r_c[3] = {0.0, -p->l, 0.0}, Fb[3] = {0.0, 0.0, q * s * cza};
  cross(r_c, Fb, m_body);
}

/* The sign of the stabilizer term in (10)'s roll equation against the
 * plate's force computed from its velocity (plate_moments). At the upright
 * state with gamma = 0, s_b = beta' is the yaw rate psi' of (10), so
 * d gamma''/d beta' (Jacobian entry (3,5)) is the plate's roll moment per
 * unit yaw rate, made dimensionless: (M_x/(m l^2))/w0^2 per wy/w0
 * (Jx = m l^2 as (10)'s pendulum frequency implies), the derivative taken
 * by a central difference in wy (step 1e-6 w0 of the exact expression:
 * 1e-12 relative truncation; tolerance 1e-7 relative). The same
 * computation reproduces (10)'s crosswind entry (3,4) = -R nu^2 cza'(0)
 * (the convention check), gives the yaw damping of the plate, which (10)
 * has (its -R1 nu mys k, with mys = czs/2 the paper's arm L/2), and the
 * roll drive +R nu czs k: stab_roll = derived has it, spec the opposite.
 * The large model (derived sign, with theta0 and the exact psi' of its
 * own) has the plate's sign too. */
static void stab_roll_should_have_the_sign_of_the_plate_force(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_model spec, der, large;
  assert_int_equal(cylstab_model_init(&p, &spec, NULL), 0);
  p.stab_roll = CYLSTAB_STAB_ROLL_DERIVED;
  assert_int_equal(cylstab_model_init(&p, &der, NULL), 0);
  p.stab_roll = CYLSTAB_STAB_ROLL_SPEC;
  p.model = CYLSTAB_MODEL_LARGE;
  assert_int_equal(cylstab_model_init(&p, &large, NULL), 0);
  const double w0 = sqrt(p.g / p.l), ml2 = p.mass * p.l * p.l;
  const double nus[3] = {1.0, 2.28, 3.0};
  for (int i = 0; i < 3; i++) {
    double nu = nus[i], v = nu * sqrt(p.g * p.l), dw = 1e-6 * w0;
    double mp1[3], mp2[3], mb[3], unused[3];
    plate_moments(&p, v, dw, 0.0, mp1, unused);
    plate_moments(&p, v, -dw, 0.0, mp2, unused);
    double roll = (mp1[0] - mp2[0]) / (2.0 * dw) / ml2 / w0;
    double yaw = (mp1[1] - mp2[1]) / (2.0 * dw) / (p.Jy * w0);
    double dcza = 1e-6, c_p[3], c_m[3];
    cylstab_aero_coeffs(&spec.aero, dcza, c_p);
    cylstab_aero_coeffs(&spec.aero, -dcza, c_m);
    plate_moments(&p, v, 0.0, c_p[CYLSTAB_AERO_CZA], unused, mb);
    double body = mb[0];
    plate_moments(&p, v, 0.0, c_m[CYLSTAB_AERO_CZA], unused, mb);
    body = (body - mb[0]) / (2.0 * dcza) / (ml2 * w0 * w0);
    double y[N], js[N * N], jd[N * N], jl[N * N];
    cylstab_model_trivial_state(&spec, nu, y);
    assert_int_equal(cylstab_model_jac(0.0, y, nu, js, &spec), 0);
    assert_int_equal(cylstab_model_jac(0.0, y, nu, jd, &der), 0);
    print_message("nu = %.2f: plate roll %+.6f yaw %+.6f per beta'; J(3,5) "
                  "spec %+.6f derived %+.6f; crosswind %+.6f vs J(3,4) "
                  "%+.6f\n",
                  nu, roll, yaw, js[3 + 5 * N], jd[3 + 5 * N], body,
                  js[3 + 4 * N]);
    assert_true(roll > 0.0); /* the plate drives roll with the yaw rate */
    assert_true(fabs(jd[3 + 5 * N] - roll) < 1e-7 * fabs(roll));
    assert_true(fabs(js[3 + 5 * N] + roll) < 1e-7 * fabs(roll));
    /* and through s_b = beta' - gamma/nu the gamma entries (3,2) */
    assert_true(fabs((jd[3 + 2 * N] + 1.0) + roll / nu) < 1e-7 * roll);
    assert_true(fabs((js[3 + 2 * N] + 1.0) - roll / nu) < 1e-7 * roll);
    /* the convention check and the yaw damping, the same in both */
    assert_true(fabs(js[3 + 4 * N] - body) < 1e-6 * fabs(body));
    assert_true(jd[3 + 4 * N] == js[3 + 4 * N]);
    double own = spec.R1 * nu * spec.mu * spec.L_over_l; /* (5) at beta 0 */
    assert_true(yaw < 0.0);
    assert_true(fabs((js[5 + 5 * N] - own) - yaw) < 1e-7 * fabs(yaw));
    assert_true(jd[5 + 5 * N] == js[5 + 5 * N]);
    /* the large model: the plate's sign (within 10%: the pitch theta0 and
     * the exact psi' change the size at O(R, theta0)) */
    double yl[N];
    cylstab_model_trivial_state(&large, nu, yl);
    assert_int_equal(cylstab_model_jac(0.0, yl, nu, jl, &large), 0);
    assert_true(fabs(jl[3 + 5 * N] - roll) < 0.1 * roll);
  }
}

/* ---- the selection ----------------------------------------------------- */

/* model = small (the default) is system (10) and nothing else: the ODE's
 * callbacks are (10)'s, no domain; model = large: the large model's, with
 * the domain of its coordinates; cylstab_model_rhs / _jac dispatch on the
 * kind; an out-of-range kind is refused. */
static void model_key_should_select_the_equations(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
  assert_int_equal(m.kind, CYLSTAB_MODEL_SMALL);
  assert_true(m.czs_roll == m.czs);
  cylstab_ode ode;
  cylstab_model_ode(&m, 2.0, &ode);
  assert_true(ode.rhs == cylstab_model_small_rhs);
  assert_true(ode.jac == cylstab_model_small_jac);
  assert_null(ode.domain);
  double y[N] = {0.1, 0.3, 0.6, -0.4, 0.2, 0.5}, f[N], g[N], jf[N * N],
         jg[N * N];
  assert_int_equal(cylstab_model_rhs(0.0, y, 2.0, f, &m), 0);
  assert_int_equal(cylstab_model_small_rhs(0.0, y, 2.0, g, &m), 0);
  assert_memory_equal(f, g, sizeof f);
  assert_int_equal(cylstab_model_domain(y, 2.0, &m), 0);
  p.model = CYLSTAB_MODEL_LARGE;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
  cylstab_model_ode(&m, 2.0, &ode);
  assert_true(ode.rhs == cylstab_model_large_rhs);
  assert_true(ode.jac == cylstab_model_large_jac);
  assert_true(ode.domain == cylstab_model_domain);
  assert_int_equal(cylstab_model_rhs(0.0, y, 2.0, f, &m), 0);
  assert_int_equal(cylstab_model_large_rhs(0.0, y, 2.0, g, &m), 0);
  assert_memory_equal(f, g, sizeof f);
  assert_int_equal(cylstab_model_jac(0.0, y, 2.0, jf, &m), 0);
  assert_int_equal(cylstab_model_large_jac(0.0, y, 2.0, jg, &m), 0);
  assert_memory_equal(jf, jg, sizeof jf);
  /* the trivial equilibrium: tan theta0 = -R nu^2 cxa(0) */
  double x = -m.R * 4.0 * 0.962;
  assert_true(fabs(cylstab_model_trivial_theta(&m, 2.0) - atan(x)) < 1e-16);
  /* the domain: cos theta and rho/nu against singular_tol = 0.01 */
  double in[N] = {1.5, 0, 0, 0, 0, 0};            /* cos = 0.0707 */
  double past[N] = {1.565, 0, 0, 0, 0, 0};        /* cos = 0.0058 */
  double flow[N] = {0.0, -1.995, 0, 0.0, 0.0, 0}; /* rho/nu = 0.0025 */
  assert_int_equal(cylstab_model_domain(in, 2.0, &m), 0);
  assert_int_equal(cylstab_model_domain(past, 2.0, &m),
                   CYLSTAB_MODEL_SINGULAR_THETA);
  assert_int_equal(cylstab_model_domain(flow, 2.0, &m),
                   CYLSTAB_MODEL_SINGULAR_FLOW);
  assert_string_equal(cylstab_model_domain_name(0), "");
  assert_null(strchr(cylstab_model_domain_name(1), ','));
  assert_null(strchr(cylstab_model_domain_name(2), ','));
  p.model = 2;
  cylstab_diag diag;
  assert_int_equal(cylstab_model_init(&p, &m, &diag), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "model"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(rhs_should_match_system_10),
      cmocka_unit_test(jac_should_match_central_differences),
      cmocka_unit_test(jac_should_match_with_strong_coupling),
      cmocka_unit_test(trivial_state_should_be_an_equilibrium),
      cmocka_unit_test(rhs_should_reject_bad_speed_and_non_finite_state),
      cmocka_unit_test(ode_should_carry_switches_for_the_printed_table_only),
      cmocka_unit_test(body_rates_should_follow_section_7),
      cmocka_unit_test(from_euler_should_invert_the_kinematics_of_eq_8),
      cmocka_unit_test(init_should_take_the_derived_numbers),
      cmocka_unit_test(rates_option_should_select_the_rotation_rates),
      cmocka_unit_test(stab_roll_should_have_the_sign_of_the_plate_force),
      cmocka_unit_test(model_key_should_select_the_equations),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
