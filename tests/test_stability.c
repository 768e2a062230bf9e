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
    /* MODEL.md section 5: at least one oscillatory pair unstable */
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(routh_should_match_the_eigenvalues_of_the_model),
      cmocka_unit_test(mode_should_label_the_decoupled_pitch_pair),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
