/* Linear stability of the cylinder: the Routh count against the
 * eigenvalues of the model's Jacobian over nu, and the mode labels. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/cylinder/stability.h"

#include <math.h>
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
  assert_int_equal(cylstab_stability_spectrum(&m, 0.5, 0.1, 21, 1e-10,
                                              keep_row, &s, NULL),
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(routh_should_match_the_eigenvalues_of_the_model),
      cmocka_unit_test(mode_should_label_the_decoupled_pitch_pair),
      cmocka_unit_test(spectrum_should_give_one_row_per_grid_speed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
