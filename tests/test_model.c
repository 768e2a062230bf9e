/* The equations of motion, system (10) of docs/model.md section 2: right-hand
 * side against the equations written out here independently, the analytic
 * Jacobian against central differences in every aerodynamic sub-range, the
 * trivial equilibrium, switching functions and body-axis rates. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/cylinder/model.h"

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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(rhs_should_match_system_10),
      cmocka_unit_test(jac_should_match_central_differences),
      cmocka_unit_test(jac_should_match_with_strong_coupling),
      cmocka_unit_test(trivial_state_should_be_an_equilibrium),
      cmocka_unit_test(rhs_should_reject_bad_speed_and_non_finite_state),
      cmocka_unit_test(ode_should_carry_switches_for_the_printed_table_only),
      cmocka_unit_test(body_rates_should_follow_section_7),
      cmocka_unit_test(init_should_take_the_derived_numbers),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
