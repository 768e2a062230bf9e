/* Linear stability of the cylinder: the Routh count against the
 * eigenvalues of the model's Jacobian over nu, and the mode labels. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/cylinder/stability.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The model's Jacobian at the trivial equilibrium, nu = 0.2 .. 4: the Routh
 * count from the characteristic polynomial equals dgeev's count of
 * eigenvalues with Re > 0 (points within 1e-7 of a crossing skipped: there
 * the count is a matter of rounding). */
static void routh_should_match_the_eigenvalues_of_the_model(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
  cylstab_eigen_work *w = NULL;
  assert_int_equal(cylstab_eigen_work_create(6, &w, NULL), 0);
  int checked = 0;
  for (int k = 0; k <= 380; k++) {
    double nu = 0.2 + 0.01 * k, x[6];
    cylstab_model_trivial_state(&m, nu, x);
    cylstab_stability_report rep;
    assert_int_equal(cylstab_stability_model(&m, nu, x, 1e-10, w, &rep, NULL),
                     0);
    double minre = INFINITY;
    for (int i = 0; i < 6; i++)
      minre = fmin(minre, fabs(rep.wr[i]));
    if (minre < 1e-7)
      continue;
    assert_int_equal(rep.routh.sign_changes, rep.n_unstable);
    /* docs/model.md section 5: at least one oscillatory pair unstable */
    assert_true(rep.n_unstable >= 2);
    for (int i = 0; i < 6; i++) {
      double s = rep.energy[i][0] + rep.energy[i][1] + rep.energy[i][2];
      assert_true(fabs(s - 1.0) < 1e-12);
    }
    checked++;
  }
  assert_true(checked > 370);
  cylstab_eigen_work_free(w);
}

/* With R = 0 the pitch equation decouples: theta'' = -theta, a pure pitch
 * pair at +-i whose eigenvector has no roll or yaw component. */
static void mode_should_label_the_decoupled_pitch_pair(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.R = 0.0;
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
  cylstab_eigen_work *w = NULL;
  assert_int_equal(cylstab_eigen_work_create(6, &w, NULL), 0);
  double x[6];
  cylstab_model_trivial_state(&m, 2.0, x);
  cylstab_stability_report rep;
  assert_int_equal(cylstab_stability_model(&m, 2.0, x, 1e-10, w, &rep, NULL),
                   0);
  int n_pitch = 0;
  for (int i = 0; i < 6; i++)
    if (rep.mode[i] == CYLSTAB_MODE_PITCH) {
      n_pitch++;
      assert_true(fabs(rep.wr[i]) < 1e-12);
      assert_true(fabs(fabs(rep.wi[i]) - 1.0) < 1e-12);
      assert_true(rep.energy[i][0] > 1.0 - 1e-12);
    }
  assert_int_equal(n_pitch, 2);
  assert_string_equal(cylstab_mode_name(CYLSTAB_MODE_ROLL), "roll");
  cylstab_eigen_work_free(w);
}

typedef struct spectrum_rows {
  size_t n;
  double nu[64];
  cylstab_spectrum_row last;
} spectrum_rows;

static int keep_row(const cylstab_spectrum_row *row, void *user) {
  spectrum_rows *s = user;
  if (s->n < 64)
    s->nu[s->n] = row->rep.nu;
  s->last = *row;
  s->n++;
  /* R = 0: theta'' = -theta decouples, so the pitch pair is +-i exactly
   * (to the eigensolver's rounding, 1e-12) and holds all the pitch
   * energy: the per-mode columns must pick it */
  assert_true(fabs(row->mode_re[CYLSTAB_MODE_PITCH]) < 1e-12);
  assert_true(fabs(row->mode_im[CYLSTAB_MODE_PITCH] - 1.0) < 1e-12);
  assert_int_equal(row->n_pairs, 3);
  return CYLSTAB_OK;
}

/* The spectrum along nu: one row per grid speed (cylstab_grid_point), the
 * report the same as cylstab_stability_model's at that speed, the pitch
 * pair of the decoupled case found by its eigenvector; bad input
 * refused. */
static void spectrum_should_give_one_row_per_grid_speed(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  p.R = 0.0;
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), 0);
  spectrum_rows s;
  memset(&s, 0, sizeof s);
  assert_int_equal(
      cylstab_stability_spectrum(&m, 0.5, 0.1, 21, 1e-10, keep_row, &s, NULL),
      CYLSTAB_OK);
  assert_int_equal(s.n, 21);
  assert_true(s.nu[2] == 0.7 && s.nu[20] == 2.5);
  cylstab_eigen_work *w = NULL;
  assert_int_equal(cylstab_eigen_work_create(6, &w, NULL), 0);
  double x[6];
  cylstab_model_trivial_state(&m, 2.5, x);
  cylstab_stability_report rep;
  assert_int_equal(cylstab_stability_model(&m, 2.5, x, 1e-10, w, &rep, NULL),
                   0);
  assert_memory_equal(rep.wr, s.last.rep.wr, sizeof rep.wr);
  assert_memory_equal(rep.wi, s.last.rep.wi, sizeof rep.wi);
  assert_int_equal(rep.routh.sign_changes, s.last.rep.routh.sign_changes);
  cylstab_eigen_work_free(w);
  cylstab_diag diag;
  assert_int_equal(
      cylstab_stability_spectrum(&m, 0.0, 0.1, 3, 1e-10, keep_row, &s, &diag),
      CYLSTAB_ERR_INPUT);
  assert_int_equal(
      cylstab_stability_spectrum(&m, 1.0, 0.1, 0, 1e-10, keep_row, &s, &diag),
      CYLSTAB_ERR_INPUT);
}

/* The stability query at R = 0 (the van der Pol limit's roll: an undamped
 * pendulum, Re lambda = 0 exactly) and at a tiny R (mass = 1e20: damping
 * 1e-21, below rounding): the scan does not take the rounding of the
 * on-axis pairs for Hopf crossings (it stopped with "Re lambda does not
 * change sign on [0.07, 0.075]", exit 2), and the pairs are reported on
 * the axis, neither stable nor unstable. A grid step too coarse to track
 * the pairs (hopf_step = 1) is a solver failure naming the step
 * (CYLSTAB_ERR_NOCONV: exit 1), not bad input. */
static cylstab_stability_query *query(const char *set, double step, int *st,
                                      cylstab_diag *d) {
  cylstab_params p;
  cylstab_params_default(&p);
  if (set != NULL)
    assert_int_equal(cylstab_params_assign(&p, set, NULL), CYLSTAB_OK);
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&p, &m, NULL), CYLSTAB_OK);
  cylstab_eigen_work *w = NULL;
  assert_int_equal(cylstab_eigen_work_create(CYLSTAB_NSTATE, &w, NULL),
                   CYLSTAB_OK);
  cylstab_stability_query *q = malloc(sizeof *q);
  assert_non_null(q);
  cylstab_hopf_opts ho;
  cylstab_hopf_opts_default(&ho);
  *st = cylstab_stability_query_run(&m, 2.28, 0.05, 5.0, step, 1e-10, &ho, w, q,
                                    d);
  cylstab_eigen_work_free(w);
  return q;
}

static void query_should_report_undamped_pairs_on_the_axis(void **state) {
  (void)state;
  const char *sets[] = {"R=0", "mass=1e20"};
  for (size_t k = 0; k < 2; k++) {
    int st;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    cylstab_stability_query *q = query(sets[k], 0.005, &st, &d);
    if (st != CYLSTAB_OK)
      fail_msg("%s: %s", sets[k], d.message);
    /* the yaw pair: unstable (Re 0.188 at 2.28), the pitch and roll pairs
     * undamped */
    size_t axis = 0;
    for (size_t i = 0; i < q->n_pairs; i++) {
      if (q->pair[i].mode == CYLSTAB_MODE_YAW)
        assert_true(q->pair[i].re > 0.1 && !q->pair[i].on_axis);
      else {
        assert_true(q->pair[i].on_axis);
        axis++;
      }
    }
    assert_int_equal(axis, 2);
    assert_int_equal(q->n_hopf, 0);
    assert_non_null(strstr(q->verdict, "imaginary axis"));
    free(q);
  }
  /* the default parameters: no pair on the axis */
  int st;
  cylstab_stability_query *q = query(NULL, 0.005, &st, NULL);
  assert_int_equal(st, CYLSTAB_OK);
  for (size_t i = 0; i < q->n_pairs; i++)
    assert_false(q->pair[i].on_axis);
  free(q);
}

static void coarse_hopf_grid_should_be_a_solver_failure(void **state) {
  (void)state;
  int st;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  cylstab_stability_query *q = query(NULL, 1.0, &st, &d);
  free(q);
  assert_int_equal(st, CYLSTAB_ERR_NOCONV);
  if (strstr(d.message, "too coarse") == NULL)
    fail_msg("%s", d.message);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(query_should_report_undamped_pairs_on_the_axis),
      cmocka_unit_test(coarse_hopf_grid_should_be_a_solver_failure),
      cmocka_unit_test(routh_should_match_the_eigenvalues_of_the_model),
      cmocka_unit_test(mode_should_label_the_decoupled_pitch_pair),
      cmocka_unit_test(spectrum_should_give_one_row_per_grid_speed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
