/* The slow case of test_fit.c, run by `make test-slow` (CI runs it):
 * recovery of known parameter sets by the calibration (cylinder/fit.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../support.h"

#include "cylstab/core/continuation.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/fit.h"
#include "cylstab/cylinder/map.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Write text to a temporary file and read it as a target. */
static int load_text(const char *name, const char *text,
                     const cylstab_params *base, cylstab_fit_target *t,
                     cylstab_diag *d) {
  char path[512];
  support_tmp_path(path, sizeof path, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  cylstab_diag_clear(d);
  return cylstab_fit_target_load(t, path, base, d);
}

/* ---- recovery ---- */

/* The observations of a known parameter set, computed here by the map
 * and the continuation: the first constant-roll -> beating change of the
 * up sweep over [1.6, 3.2] (roll frequency in the band), its NS point
 * located by cylstab_continue from the settled orbit, constant roll two
 * grid speeds below the bracket, beating just above it. */
typedef struct known_obs {
  double nu_cr, nu_beat, nu_ns;
} known_obs;

static void observe(const cylstab_params *p, known_obs *k) {
  cylstab_model m;
  assert_int_equal(cylstab_model_init(p, &m, NULL), CYLSTAB_OK);
  cylstab_map_opts mo;
  cylstab_map_opts_from_params(p, &mo);
  mo.nu_a = 1.6;
  mo.nu_b = 3.2;
  mo.nu_step = 0.02;
  mo.sweep = CYLSTAB_SWEEP_UP;
  cylstab_map map;
  assert_int_equal(cylstab_map_run(&m, &mo, &map, NULL), CYLSTAB_OK);
  size_t i = 0;
  while (i + 1 < map.n_nu &&
         !(map.up[i].c.regime == CYLSTAB_REGIME_CONSTANT_ROLL &&
           map.up[i + 1].c.regime == CYLSTAB_REGIME_BEATING))
    i++;
  assert_true(i + 1 < map.n_nu && i >= 2);
  double f = map.up[i + 1].c.stats.roll_freq * 2.0 * 3.14159265358979;
  assert_true(f >= p->pendulum_lo && f <= p->pendulum_hi);
  k->nu_cr = map.up[i - 2].nu;
  k->nu_beat = map.up[i + 1].nu;
  /* the orbit at the constant-roll end, continued upwards across */
  cylstab_periodic_opts po;
  cylstab_periodic_opts_from_params(p, &po);
  cylstab_ode ode;
  cylstab_model_ode(&m, map.up[i].nu, &ode);
  cylstab_shooter *sh;
  assert_int_equal(cylstab_shooter_create(&ode, &po, &sh, NULL), CYLSTAB_OK);
  cylstab_orbit *o = malloc(sizeof *o);
  assert_non_null(o);
  assert_int_equal(
      cylstab_periodic_guess_sim(sh, map.up[i].nu, map.up[i].y_end, o, NULL),
      CYLSTAB_OK);
  assert_int_equal(cylstab_periodic_solve(sh, o, NULL), CYLSTAB_OK);
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(p, map.up[i].nu - 0.06, map.up[i + 1].nu + 0.02,
                                &co);
  co.direction = 0;
  cylstab_branch br;
  assert_int_equal(cylstab_continue(sh, o, &co, &br, NULL), CYLSTAB_OK);
  k->nu_ns = NAN;
  for (size_t j = 0; j < br.n; j++)
    if (br.pts[j].type == CYLSTAB_PT_NS && br.pts[j].located &&
        !isfinite(k->nu_ns))
      k->nu_ns = br.pts[j].orbit.p;
  assert_true(isfinite(k->nu_ns));
  cylstab_branch_free(&br);
  free(o);
  cylstab_shooter_free(sh);
  cylstab_map_free(&map);
}

static void recover(const char *name, cylstab_params truth, double jy_true) {
  truth.Jy = jy_true;
  known_obs k;
  observe(&truth, &k);
  char text[512];
  snprintf(text, sizeof text,
           "[free]\nJy = 0.02:0.15\n[observed]\nconstant-roll = %.17g\n"
           "beating = %.17g\nedge.constant-roll.beating = %.17g\n",
           k.nu_cr, k.nu_beat, k.nu_ns);
  cylstab_params start = truth;
  start.Jy = 0.06; /* the default start */
  cylstab_fit_target t;
  cylstab_diag d;
  assert_int_equal(load_text("recover.ini", text, &start, &t, &d), CYLSTAB_OK);
  cylstab_fit_opts o;
  cylstab_fit_opts_default(&o);
  o.threads = 2;
  cylstab_fit_result *r = malloc(sizeof *r);
  assert_non_null(r);
  cylstab_diag_clear(&d);
  int st = cylstab_fit_run(&t, &start, &o, r, &d);
  if (st != CYLSTAB_OK)
    print_error("%s: %s\n", name, d.message);
  assert_int_equal(st, CYLSTAB_OK);
  const cylstab_fit_profile *pr = &r->profile[0];
  print_message("%s: Jy %.6g (true %.6g, error %.3g = %.3g %%), edge %.10g "
                "(true NS %.10g), misfit %.3g, %zu evaluations; profile: %s "
                "within %.6g .. %.6g\n",
                name, r->x[0], jy_true, r->x[0] - jy_true,
                100.0 * (r->x[0] - jy_true) / jy_true, r->best.obs[2].got,
                k.nu_ns, r->best.misfit, r->evaluations,
                cylstab_fit_verdict_name(pr->verdict), pr->lo, pr->hi);
  assert_true(r->best.reproduced);
  /* Jy moves the resonance and with it the whole band: the profile
   * determines it, and the truth lies within its consistent interval, the
   * tolerance the profile implies: one step of its 15-point grid, 0.0093
   * kg m^2 (0.0479-0.0571 for Jy = 0.05); edge_tol 0.01 over the edge's
   * slope, about 22 in nu per kg m^2, would allow 4.6e-4. Measured (slow
   * run, 2 threads, the default budget of 250 and the 15 of the profile):
   * Jy 0.0500035, 0.0700013, 0.0650051 against 0.05, 0.07, 0.065 (errors
   * 0.007 %, 0.002 %, 0.008 %), 265 evaluations each, 130 s CPU in all;
   * with the previous optimizer (NLopt's CRS2, 50 evaluations) 0.06 %,
   * 0.18 %, 0.12 %. */
  assert_int_equal(pr->verdict, CYLSTAB_FIT_DETERMINED);
  assert_true(pr->lo <= jy_true && jy_true <= pr->hi);
  free(r);
}

static void fit_should_recover_known_sets(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  recover("Jy = 0.05", p, 0.05);
  recover("Jy = 0.07", p, 0.07);
  p.mass = 3.0;
  recover("Jy = 0.065, mass = 3", p, 0.065);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(fit_should_recover_known_sets),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
