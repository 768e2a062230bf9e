/* Branches of periodic orbits of the cylinder through the generic
 * continuation: the model's van der Pol limit against the published
 * period and amplitude, and the default branch (trivial multiplier, the
 * special points, agreement of its Hopf ends with the Hopf scan). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/continuation.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"
#include "cylstab/cylinder/stability.h"
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

static cylstab_params defaults(void) {
  cylstab_params p;
  cylstab_params_default(&p);
  return p;
}

static cylstab_shooter *make_shooter(const cylstab_ode *ode,
                                     const cylstab_params *par) {
  cylstab_periodic_opts op;
  cylstab_periodic_opts_from_params(par, &op);
  cylstab_shooter *s = NULL;
  cylstab_diag d;
  int st = cylstab_shooter_create(ode, &op, &s, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "shooter: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  return s;
}

static void start_from_sim(cylstab_shooter *s, double p, const double *y0,
                           cylstab_orbit *o) {
  cylstab_diag d;
  memset(o, 0, sizeof *o);
  int st = cylstab_periodic_guess_sim(s, p, y0, o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "guess: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
  st = cylstab_periodic_solve(s, o, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "solve: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
}

static void run_branch(cylstab_shooter *s, const cylstab_orbit *start,
                       const cylstab_params *par, double a, double b, int dir,
                       cylstab_branch *br) {
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(par, a, b, &co);
  co.direction = dir;
  cylstab_diag d;
  int st = cylstab_continue(s, start, &co, br, &d);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "continue: %s\n", d.message);
  assert_int_equal(st, CYLSTAB_OK);
}

/* The branch of ode through the orbit found from a simulation at p0 from
 * y0, continued over [a, b] in direction dir. Returns the shooter. */
static cylstab_shooter *branch_from_sim(const cylstab_ode *ode,
                                        const cylstab_params *par, double p0,
                                        const double *y0, double a, double b,
                                        int dir, cylstab_branch *br) {
  cylstab_shooter *s = make_shooter(ode, par);
  cylstab_orbit o;
  start_from_sim(s, p0, y0, &o);
  run_branch(s, &o, par, a, b, dir, br);
  return s;
}

/* Every point the branch reports as converged has a recomputed residual
 * within newton_tol (the library's own check; asserted here for every
 * point of every branch in this file). */
static void assert_residuals(const cylstab_branch *br, double tol) {
  for (size_t i = 0; i < br->n; i++)
    assert_true(br->pts[i].orbit.residual <= tol);
}

static const cylstab_cont_point *find_type(const cylstab_branch *br, int type) {
  for (size_t i = 0; i < br->n; i++)
    if (br->pts[i].type == type)
      return &br->pts[i];
  return NULL;
}

/* ---- the model's van der Pol limit (docs/model.md section 6) ----
 * aero = linear, R = 0, mys = czs = 0; L_over_l = 0.5, mu = 2 and
 * R1 = |my_b| make eps = mu (L/l) sqrt(R1/|my_b|) = 1, so the published
 * eps = 1 values apply: period T_vdp/w with w = nu sqrt(R1 |my_b|),
 * amplitude of beta A_vdp/sqrt(delta). eps does not depend on nu, so this
 * holds along the whole branch. With R = 0 pitch and roll are undamped
 * pendulums (multipliers e^{+-iT} on the unit circle); over nu in
 * [0.5, 3.5] T = 2.61/nu stays below 2 pi, so they never resonate with
 * the orbit. Tolerance 1e-8 relative: residual <= 1e-10, CVODE at 1e-12. */
static void model_vdp_branch_should_have_period_tvdp_over_w(void **state) {
  (void)state;
  cylstab_params par = defaults();
  cylstab_diag d;
  assert_int_equal(cylstab_params_set(&par, "aero", "linear", &d), 0);
  par.R = 0.0;
  par.mys = 0.0;
  par.czs = 0.0;
  par.L_over_l = 0.5;
  par.mu = 2.0;
  par.R1 = fabs(par.my_b);
  cylstab_model model;
  assert_int_equal(cylstab_model_init(&par, &model, &d), CYLSTAB_OK);
  assert_true(fabs(model.derived.eps_vdp - 1.0) < 1e-15);
  cylstab_ode ode;
  cylstab_model_ode(&model, 1.0, &ode);
  const double y0[6] = {0, 0, 0, 0, 0.01, 0};
  cylstab_branch br;
  cylstab_shooter *s = branch_from_sim(&ode, &par, 1.0, y0, 0.5, 3.5, 0, &br);
  const double T = 6.6632868593231301, A = 2.0086198608748431;
  double wfac = sqrt(par.R1 * fabs(par.my_b));
  double worst_T = 0.0, worst_A = 0.0, worst_g = 0.0;
  for (size_t i = 0; i < br.n; i++) {
    const cylstab_orbit *oi = &br.pts[i].orbit;
    double Tx = T / (wfac * oi->p);
    worst_T = fmax(worst_T, fabs(oi->period - Tx) / Tx);
    double Ax = A / sqrt(par.delta);
    worst_A = fmax(worst_A, fabs(oi->xmax[CYLSTAB_BETA] - Ax) / Ax);
    worst_g = fmax(worst_g, fabs(oi->xmax[CYLSTAB_GAMMA]));
  }
  fprintf(stderr,
          "model vdp branch: %zu points nu %.3f..%.3f, worst period rel "
          "err %.3g, worst beta amplitude rel err %.3g, max |gamma| %.3g\n",
          br.n, br.pts[0].orbit.p, br.pts[br.n - 1].orbit.p, worst_T, worst_A,
          worst_g);
  assert_true(fabs(br.pts[0].orbit.p - 0.5) < 1e-12);
  assert_true(fabs(br.pts[br.n - 1].orbit.p - 3.5) < 1e-12);
  assert_int_equal(br.end_status[0], CYLSTAB_OK);
  assert_int_equal(br.end_status[1], CYLSTAB_OK);
  assert_true(worst_T < 1e-8);
  assert_true(worst_A < 1e-8);
  assert_true(worst_g < 1e-9); /* roll stays zero (docs/model.md section 6) */
  assert_residuals(&br, par.newton_tol);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
}

/* ---- the default cylinder branch ----
 * The branch of `make bench` (tests/bench_continuation.c): from a
 * simulation at nu = 0.5 (beta = 0.01), continued over [0.5, 3.5] (73
 * orbits, each shot with its variational equations; 0.7 s of CPU for all
 * five cases since the shooter's vector loops, so they run in `make test`):
 * the first computes the branch, the others reuse it (freed by the group
 * teardown). */
static struct {
  int done;
  cylstab_params par;
  cylstab_model model;
  cylstab_ode ode;
  cylstab_shooter *s;
  cylstab_branch br;
} dflt;

static void default_branch(void) {
  if (dflt.done)
    return;
  dflt.par = defaults();
  cylstab_diag d;
  assert_int_equal(cylstab_model_init(&dflt.par, &dflt.model, &d), CYLSTAB_OK);
  cylstab_model_ode(&dflt.model, 0.5, &dflt.ode);
  const double y0[6] = {0, 0, 0, 0, 0.01, 0};
  dflt.s =
      branch_from_sim(&dflt.ode, &dflt.par, 0.5, y0, 0.5, 3.5, 0, &dflt.br);
  dflt.done = 1;
}

static int default_branch_teardown(void **state) {
  (void)state;
  if (dflt.done) {
    cylstab_branch_free(&dflt.br);
    cylstab_shooter_free(dflt.s);
  }
  return 0;
}

static void default_branch_should_have_trivial_multiplier_one(void **st_) {
  (void)st_;
  default_branch();
  const cylstab_branch *br = &dflt.br;
  cylstab_diag d;
  double worst = 0.0;
  for (size_t i = 0; i < br->n; i++)
    worst = fmax(worst, br->pts[i].orbit.trivial_error);
  fprintf(stderr,
          "default branch: %zu points, nu %.4f .. %.4f, worst "
          "|mu_triv - 1| = %.3g\n",
          br->n, br->pts[0].orbit.p, br->pts[br->n - 1].orbit.p, worst);
  assert_true(br->n > 10);
  assert_true(worst < 1e-6);
  /* the branch ends where it shrinks onto the equilibrium: at a Hopf point
   * the stability work finds independently (eigenvalues of the
   * equilibrium, Brent to 1e-10). 1e-5 in nu and in the relative period:
   * the end is located on dp/ds next to a degenerate shooting problem
   * (amplitude -> 0), which limits it to ~1e-6. */
  const cylstab_cont_point *h = find_type(br, CYLSTAB_PT_H);
  assert_non_null(h);
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  cylstab_hopf_point hp[8];
  size_t nf = 0;
  assert_int_equal(cylstab_stability_hopf_model(&dflt.model, 0.5, 3.5,
                                                dflt.par.hopf_step, &ho, hp, 8,
                                                &nf, &d),
                   CYLSTAB_OK);
  double best = HUGE_VAL, Th = 0.0;
  for (size_t i = 0; i < nf && i < 8; i++)
    if (fabs(hp[i].p - h->orbit.p) < best) {
      best = fabs(hp[i].p - h->orbit.p);
      Th = 2.0 * PI / hp[i].omega;
    }
  fprintf(stderr,
          "default branch H at nu = %.10f, period %.10f; nearest "
          "Hopf point of the equilibrium %.3g away in nu, period "
          "rel diff %.3g\n",
          h->orbit.p, h->orbit.period, best, fabs(h->orbit.period - Th) / Th);
  assert_true(h->located);
  assert_true(best < 1e-5);
  assert_true(fabs(h->orbit.period - Th) / Th < 1e-5);
  /* measured 1.0e-7 (the orbit at the located fold still has a roll
   * amplitude of 8e-4): 1e-6 holds with a margin of ten */
  assert_true(best < 1e-6);
  assert_residuals(br, dflt.par.newton_tol);
}

/* The monodromy of every orbit of the branch is accurate to better than
 * 1e-8: the trivial multiplier, exactly 1 in exact arithmetic, is within
 * 1e-8 of it at every point (segments integrated to rtol 1e-12 over a
 * period, residual <= 1e-10: ~1e-9 expected; measured 5.9e-10 before the
 * speedups of the variational integration and after). */
static void
default_branch_should_have_accurate_multipliers_everywhere(void **st_) {
  (void)st_;
  default_branch();
  for (size_t i = 0; i < dflt.br.n; i++)
    if (!(dflt.br.pts[i].orbit.trivial_error < 1e-8))
      fail_msg("point %zu (nu %.10f): |mu_triv - 1| = %.3g", i,
               dflt.br.pts[i].orbit.p, dflt.br.pts[i].orbit.trivial_error);
}

/* The special points of the default branch, as the code computed them
 * before the variational system was integrated by fixed-point iteration
 * (the dense-Newton CVODE integration of commit 7e97d59): a regression to
 * cont_locate_tol = 1e-8 in nu, period and angle. Independent checks of
 * the same points follow (the Hopf point above, the crossings below). */
static const struct {
  int type;
  double nu, period, angle;
} default_special[] = {
    {CYLSTAB_PT_START, 0.5, 17.651365935713912, 0.0},
    {CYLSTAB_PT_NS, 2.5476792942577862, 6.423693143897184, 0.69793583986718077},
    {CYLSTAB_PT_NS, 2.636472545685979, 6.3708280957199621, 0.27100556917358265},
    {CYLSTAB_PT_NS, 2.7667116751721674, 6.3223427100450023,
     0.52231341088846739},
    {CYLSTAB_PT_H, 2.8760563430185564, 6.3163535373304924, 0.0},
};
#define N_DEFAULT_SPECIAL (sizeof default_special / sizeof *default_special)

static void
default_branch_should_locate_the_special_points_as_before(void **st_) {
  (void)st_;
  default_branch();
  const cylstab_branch *br = &dflt.br;
  size_t k = 0;
  for (size_t i = 0; i < br->n; i++) {
    const cylstab_cont_point *pt = &br->pts[i];
    if (pt->type == CYLSTAB_PT_REGULAR)
      continue;
    if (k >= N_DEFAULT_SPECIAL)
      fail_msg("an extra special point %s at nu %.10f",
               cylstab_point_type_name(pt->type), pt->orbit.p);
    fprintf(stderr, "%-5s nu %.12f (%+.2e)  period %+.2e  angle %+.2e\n",
            cylstab_point_type_name(pt->type), pt->orbit.p,
            pt->orbit.p - default_special[k].nu,
            pt->orbit.period - default_special[k].period,
            pt->angle - default_special[k].angle);
    assert_int_equal(pt->type, default_special[k].type);
    assert_true(pt->located);
    assert_true(fabs(pt->orbit.p - default_special[k].nu) < 1e-8);
    assert_true(fabs(pt->orbit.period - default_special[k].period) < 1e-8);
    assert_true(fabs(pt->angle - default_special[k].angle) < 1e-8);
    k++;
  }
  assert_int_equal(k, N_DEFAULT_SPECIAL);
}

/* The orbit of the branch point nearest to nu. */
static const cylstab_orbit *nearest_point(const cylstab_branch *br, double nu) {
  size_t best = 0;
  for (size_t i = 0; i < br->n; i++)
    if (fabs(br->pts[i].orbit.p - nu) < fabs(br->pts[best].orbit.p - nu))
      best = i;
  return &br->pts[best].orbit;
}

/* The orbit at nu, solved at fixed nu from the nearest branch point. */
static void solve_at(double nu, cylstab_orbit *o) {
  cylstab_diag d;
  *o = *nearest_point(&dflt.br, nu);
  o->p = nu;
  int st = cylstab_periodic_solve(dflt.s, o, &d);
  if (st != CYLSTAB_OK)
    fail_msg("orbit at nu %.10f: %s", nu, d.message);
}

/* |mu| - 1 of the complex pair nearest the unit circle (the trivial
 * multiplier left out); NAN without a complex pair. */
static double critical_pair(const cylstab_orbit *o) {
  double best = NAN;
  for (size_t i = 0; i < o->n; i++) {
    if (i == o->trivial || o->mult_im[i] == 0.0)
      continue;
    double g = hypot(o->mult_re[i], o->mult_im[i]) - 1.0;
    if (isnan(best) || fabs(g) < fabs(best))
      best = g;
  }
  return best;
}

/* Each NS point lies within 2e-8 in nu of a crossing of the unit circle by
 * a complex pair found without the continuation: orbits solved at fixed
 * nu_NS -/+ 2e-8 have |mu| - 1 of opposite signs. |mu| - 1 changes by
 * 2.5 .. 17 per unit of nu at these points, so +-5e-8 or more, above the
 * multipliers' error (|mu_triv - 1| ~ 1e-10 there). */
static void default_branch_ns_points_should_sit_on_a_crossing(void **st_) {
  (void)st_;
  default_branch();
  size_t found = 0;
  for (size_t i = 0; i < dflt.br.n; i++) {
    const cylstab_cont_point *pt = &dflt.br.pts[i];
    if (pt->type != CYLSTAB_PT_NS)
      continue;
    found++;
    cylstab_orbit lo, hi;
    solve_at(pt->orbit.p - 2e-8, &lo);
    solve_at(pt->orbit.p + 2e-8, &hi);
    double glo = critical_pair(&lo), ghi = critical_pair(&hi);
    fprintf(stderr, "NS nu %.10f: |mu|-1 = %+.3g at -2e-8, %+.3g at +2e-8\n",
            pt->orbit.p, glo, ghi);
    assert_true(isfinite(glo) && isfinite(ghi));
    assert_true(glo * ghi < 0.0);
  }
  assert_int_equal(found, 3);
}

/* Orbits of the default branch solved at fixed nu (from the nearest
 * branch point), as the code before the speedups computed them: the
 * period and the moduli of the multipliers (decreasing). Tolerances: the
 * period to 1e-9 relative (residual <= 1e-10; measured differences
 * <= 2e-11), the multipliers to 1e-8 (their error is that of the trivial
 * one, <= 2e-10 here; measured differences <= 3e-10). */
static const struct {
  double nu, period, mod[6];
} default_orbits[] = {
    {0.6,
     14.800889889569113,
     {0.99999999982140375, 0.8472970529020587, 0.8472970529020587,
      0.750747753931305, 0.750747753931305, 0.088882627264547445}},
    {1.0,
     9.1426509145779224,
     {1.0000000000678437, 0.84020389239863413, 0.84020389239863413,
      0.77939993794796825, 0.77939993794796825, 0.037489034730947023}},
    {1.45,
     7.1159256936751998,
     {0.99999999999541656, 0.81314363489004726, 0.81314363489004726,
      0.6695873177549545, 0.6695873177549545, 0.0020172309367297052}},
    {2.0,
     6.5963616368846241,
     {1.0000000000351288, 0.75588110182436641, 0.75588110182436641,
      0.52625453911766829, 0.52625453911766829, 6.6927024153562556e-06}},
    {2.4,
     6.4666823329066201,
     {0.99999999998859224, 0.73957612980753229, 0.73957612980753229,
      0.71999700789943333, 0.71999700789943333, 4.4402999226477552e-07}},
    {2.56,
     6.4195512851718721,
     {1.0310241048499713, 1.0310241048499713, 1.0000000000918892,
      0.71056287603821944, 0.71056287603821944, 5.8838661269393734e-07}},
    {2.6,
     6.4037816473981479,
     {1.142791248499101, 1.142791248499101, 1.0000000000429872,
      0.70963282460187882, 0.70963282460187882, 1.1315304596563685e-06}},
    {2.7,
     6.3315343523333372,
     {1.0000000000037388, 0.95351397160393625, 0.73962807697989008,
      0.73962807697989008, 0.24640765341645995, 0.24640765341645995}},
    {2.8,
     6.3198273864234267,
     {1.6288666161079783, 1.6288666161079783, 1.0000000000054972,
      0.98171639017462953, 0.75472670017451338, 0.75472670017451338}},
    {2.87,
     6.3165480435975789,
     {3.6776649350081749, 3.6776649350081749, 1.0000000000399225,
      0.99859108779645367, 0.76081145616797075, 0.76081145616797075}},
};

static void default_branch_should_keep_its_orbits(void **st_) {
  (void)st_;
  default_branch();
  double worst_T = 0.0, worst_mu = 0.0;
  for (size_t k = 0; k < sizeof default_orbits / sizeof *default_orbits; k++) {
    cylstab_orbit o;
    solve_at(default_orbits[k].nu, &o);
    double dT =
        fabs(o.period - default_orbits[k].period) / default_orbits[k].period;
    worst_T = fmax(worst_T, dT);
    if (!(dT < 1e-9))
      fail_msg("nu %g: period %.17g, before %.17g", default_orbits[k].nu,
               o.period, default_orbits[k].period);
    for (size_t i = 0; i < 6; i++) {
      double dm =
          fabs(hypot(o.mult_re[i], o.mult_im[i]) - default_orbits[k].mod[i]);
      worst_mu = fmax(worst_mu, dm);
      if (!(dm < 1e-8))
        fail_msg("nu %g: |mu_%zu| = %.17g, before %.17g", default_orbits[k].nu,
                 i + 1, hypot(o.mult_re[i], o.mult_im[i]),
                 default_orbits[k].mod[i]);
    }
  }
  fprintf(stderr,
          "default branch orbits against the recorded ones: period %.2g "
          "relative, multipliers %.2g\n",
          worst_T, worst_mu);
}
int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(model_vdp_branch_should_have_period_tvdp_over_w),
      cmocka_unit_test(default_branch_should_have_trivial_multiplier_one),
      cmocka_unit_test(
          default_branch_should_have_accurate_multipliers_everywhere),
      cmocka_unit_test(
          default_branch_should_locate_the_special_points_as_before),
      cmocka_unit_test(default_branch_ns_points_should_sit_on_a_crossing),
      cmocka_unit_test(default_branch_should_keep_its_orbits),
  };
  return cmocka_run_group_tests(tests, NULL, default_branch_teardown);
}
