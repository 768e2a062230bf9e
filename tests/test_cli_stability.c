/* The stability verbs run as a user runs them: cylstab stability / hopf /
 * equilibria. The tool is found through CYLSTAB_BIN (default bin/cylstab);
 * run from the top of the tree (make test does). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/stability.h"
#include "support.h"

#include <cjson/cJSON.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

/* Run `cylstab ARGS`, capture stdout (malloc'd) and the exit code; stderr
 * goes to a file so that tests can look at it. */
static char *run(const char *args, int *code, char *err, size_t errlen) {
  char cmd[1024], err_path[512];
  support_tmp_path(err_path, sizeof err_path, "err");
  snprintf(cmd, sizeof cmd, "%s %s 2>%s", support_tool(), args, err_path);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  size_t cap = 1 << 16, len = 0;
  char *buf = malloc(cap);
  assert_non_null(buf);
  size_t got;
  while ((got = fread(buf + len, 1, cap - len - 1, p)) > 0) {
    len += got;
    if (len + 1 >= cap) {
      cap *= 2;
      buf = realloc(buf, cap);
      assert_non_null(buf);
    }
  }
  buf[len] = '\0';
  int st = pclose(p);
  *code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (err != NULL) {
    err[0] = '\0';
    FILE *e = fopen(err_path, "r");
    if (e != NULL) {
      size_t n = fread(err, 1, errlen - 1, e);
      err[n] = '\0';
      fclose(e);
    }
  }
  return buf;
}

/* det(M) of a complex n x n matrix (row major) by elimination with
 * partial pivoting, and Hadamard's bound prod_j ||column j||. */
static double complex cdet(double complex *m, int n, double *hadamard) {
  *hadamard = 1.0;
  for (int j = 0; j < n; j++) {
    double s = 0.0;
    for (int i = 0; i < n; i++)
      s += creal(m[i * n + j] * conj(m[i * n + j]));
    *hadamard *= sqrt(s);
  }
  double complex det = 1.0;
  for (int k = 0; k < n; k++) {
    int piv = k;
    for (int i = k + 1; i < n; i++)
      if (cabs(m[i * n + k]) > cabs(m[piv * n + k]))
        piv = i;
    if (piv != k) {
      for (int j = 0; j < n; j++) {
        double complex t = m[k * n + j];
        m[k * n + j] = m[piv * n + j];
        m[piv * n + j] = t;
      }
      det = -det;
    }
    if (m[k * n + k] == 0.0)
      return 0.0;
    det *= m[k * n + k];
    for (int i = k + 1; i < n; i++) {
      double complex f = m[i * n + k] / m[k * n + k];
      for (int j = k; j < n; j++)
        m[i * n + j] -= f * m[k * n + j];
    }
  }
  return det;
}

/* |det(J - lambda I)| relative to Hadamard's bound: for an eigenvalue
 * printed to 17 digits the ratio is ~1e-15 (rounding of lambda times
 * |p'(lambda)|); for a number off the spectrum by 1e-6 it is already
 * ~1e-6. The bound 1e-10 separates the two. */
static void stability_json_should_parse_and_give_eigenvalues(void **state) {
  (void)state;
  double nus[3] = {0.7, 2.0, 3.3};
  cylstab_params par;
  cylstab_params_default(&par);
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&par, &m, NULL), 0);
  for (int k = 0; k < 3; k++) {
    char args[128];
    snprintf(args, sizeof args, "stability --nu %.17g --json", nus[k]);
    int code;
    char *out = run(args, &code, NULL, 0);
    assert_int_equal(code, 0);
    cJSON *root = cJSON_Parse(out);
    assert_non_null(root);
    cJSON *eq = cJSON_GetObjectItem(root, "equilibrium");
    cJSON *st = cJSON_GetObjectItem(eq, "state");
    assert_int_equal(cJSON_GetArraySize(st), 6);
    double x[6], J[36];
    for (int i = 0; i < 6; i++)
      x[i] = cJSON_GetArrayItem(st, i)->valuedouble;
    assert_true(fabs(x[0] - cylstab_model_trivial_theta(&m, nus[k])) < 1e-15);
    assert_int_equal(cylstab_model_jac(0.0, x, nus[k], J, &m), 0);
    cJSON *ev = cJSON_GetObjectItem(root, "eigenvalues");
    assert_int_equal(cJSON_GetArraySize(ev), 6);
    int n_unstable = 0;
    for (int e = 0; e < 6; e++) {
      cJSON *o = cJSON_GetArrayItem(ev, e);
      double re = cJSON_GetObjectItem(o, "re")->valuedouble;
      double im = cJSON_GetObjectItem(o, "im")->valuedouble;
      assert_non_null(cJSON_GetStringValue(cJSON_GetObjectItem(o, "mode")));
      n_unstable += re > 0.0;
      double complex M[36];
      for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
          M[i * 6 + j] = J[i + 6 * j] - (i == j ? re + I * im : 0.0);
      double had;
      double complex d = cdet(M, 6, &had);
      assert_true(cabs(d) <= 1e-10 * had);
    }
    cJSON *ro = cJSON_GetObjectItem(root, "routh");
    assert_int_equal((int)cJSON_GetObjectItem(ro, "sign_changes")->valuedouble,
                     n_unstable);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(ro, "hurwitz")), 6);
    assert_true(cJSON_IsArray(cJSON_GetObjectItem(root, "hopf")));
    const char *v = cJSON_GetStringValue(cJSON_GetObjectItem(root, "verdict"));
    assert_non_null(v);
    assert_non_null(strstr(v, "Routh-Hurwitz: unstable"));
    cJSON_Delete(root);
    free(out);
  }
}

/* Every Hopf point the verb reports has, at that nu, an eigenvalue pair of
 * the Jacobian (computed here with the library's dgeev, independent of the
 * verb's refinement) within 1e-8 of +-i omega: nu_H is refined to 1e-10
 * and |dRe/dnu| < 1, so |Re| there is below 1e-9. */
static void hopf_json_should_list_crossings_on_the_axis(void **state) {
  (void)state;
  int code;
  char *out = run("hopf --nu 0.2:4 --json", &code, NULL, 0);
  assert_int_equal(code, 0);
  cJSON *arr = cJSON_Parse(out);
  assert_non_null(arr);
  assert_true(cJSON_IsArray(arr));
  assert_true(cJSON_GetArraySize(arr) >= 1);
  cylstab_params par;
  cylstab_params_default(&par);
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&par, &m, NULL), 0);
  cylstab_eigen_work *w = NULL;
  assert_int_equal(cylstab_eigen_work_create(6, &w, NULL), 0);
  const char *keys[7] = {"nu", "omega",       "dre_dnu", "secondary",
                         "l1", "criticality", "mode"};
  for (int i = 0; i < cJSON_GetArraySize(arr); i++) {
    cJSON *o = cJSON_GetArrayItem(arr, i);
    for (int k = 0; k < 7; k++)
      assert_non_null(cJSON_GetObjectItem(o, keys[k]));
    double nu = cJSON_GetObjectItem(o, "nu")->valuedouble;
    double om = cJSON_GetObjectItem(o, "omega")->valuedouble;
    double l1 = cJSON_GetObjectItem(o, "l1")->valuedouble;
    const char *c = cJSON_GetStringValue(cJSON_GetObjectItem(o, "criticality"));
    assert_string_equal(c, l1 < 0 ? "supercritical" : "subcritical");
    double x[6], J[36], wr[6], wi[6];
    cylstab_model_trivial_state(&m, nu, x);
    assert_int_equal(cylstab_model_jac(0.0, x, nu, J, &m), 0);
    assert_int_equal(cylstab_eigen(w, J, wr, wi, NULL, NULL, NULL), 0);
    double best = INFINITY;
    for (int e = 0; e < 6; e++)
      best = fmin(best, cabs(wr[e] + I * wi[e] - I * om));
    assert_true(best < 1e-8);
  }
  cylstab_eigen_work_free(w);
  cJSON_Delete(arr);
  free(out);
}

static void equilibria_should_list_the_trivial_state(void **state) {
  (void)state;
  int code;
  char *out = run("equilibria --nu 2", &code, NULL, 0);
  assert_int_equal(code, 0);
  assert_non_null(
      strstr(out, "theta,dtheta,gamma,dgamma,beta,dbeta,residual,trivial"));
  cylstab_params par;
  cylstab_params_default(&par);
  cylstab_model m;
  assert_int_equal(cylstab_model_init(&par, &m, NULL), 0);
  /* the trivial row starts with theta = -R nu^2 cxa(0), printed in the
   * shortest form that reads back to it */
  char theta[40], want[64];
  cylstab_format_double(cylstab_model_trivial_theta(&m, 2.0), theta,
                        sizeof theta);
  snprintf(want, sizeof want, "\n%s,0,0,0,0,0,", theta);
  assert_non_null(strstr(out, want));
  free(out);
}

static void verbs_should_reject_bad_input_with_exit_2(void **state) {
  (void)state;
  const char *bad[] = {
      "stability --nu 0",
      "stability --nu -1",
      "stability --velocity 0",
      "stability",
      "stability --nu 1 --velocity 3",
      "stability --nu abc",
      "stability --nu 1 --frobnicate",
      "stability --nu 2 --hopf-range 3:4",
      "stability --nu 2 --hopf-range 3:1",
      "hopf --nu 2:1",
      "hopf --nu 1:1",
      "hopf --nu 0:2",
      "hopf --nu -1:2",
      "hopf --nu 1:2:0",
      "hopf --nu 1:2:-0.1",
      "hopf --nu 1",
      "hopf --set curve_nu_min=3 --set curve_nu_max=2", /* no default */
      "hopf --nu 1:2 --bogus",
      "equilibria --nu 0",
      "equilibria --nu 1 --beta-range 1:-1",
      "equilibria --nu 1 --beta-range 0.5:0.5",
      "equilibria --nu 1 --starts 1",
      "equilibria --nu 1 --extra",
      "stability --nu 1 --set eq_beta_lo=2",
      "spectrum --nu 1:2 --out -",
      "spectrum --nu 2:1:0.1 --out -",
      "spectrum --nu 0:1:0.1 --out -",
      "spectrum --nu 1:2:0.1",
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    int code;
    char err[1024];
    char *out = run(bad[i], &code, err, sizeof err);
    if (code != 2)
      print_error("'%s' exited %d\n", bad[i], code);
    assert_int_equal(code, 2);
    assert_string_equal(out, ""); /* nothing written */
    assert_non_null(strstr(err, "cylstab: "));
    assert_non_null(strchr(err, '\n'));
    assert_true(strchr(err, '\n') == err + strlen(err) - 1); /* one line */
    free(out);
  }
}

/* The spectrum table: on every row the Routh count (characteristic
 * polynomial) equals dgeev's count except within rounding of a crossing,
 * where Delta_5 is tiny; and the count never drops below 2 (docs/model.md
 * section 5: an oscillatory pair is unstable at every nu > 0). */
static void spectrum_should_tabulate_consistent_counts(void **state) {
  (void)state;
  int code;
  char *out = run("spectrum --nu 0.2:4:0.01 --out -", &code, NULL, 0);
  assert_int_equal(code, 0);
  char *line = strtok(out, "\n");
  assert_non_null(line);
  assert_non_null(strstr(line, "routh_sign_changes"));
  int rows = 0;
  while ((line = strtok(NULL, "\n")) != NULL) {
    double nu, v, h5;
    int rh, ax, nun;
    assert_int_equal(
        sscanf(line, "%lf,%lf,%d,%d,%d,%lf", &nu, &v, &rh, &ax, &nun, &h5), 6);
    if (fabs(h5) > 1e-12)
      assert_int_equal(rh, nun);
    assert_true(nun >= 2);
    rows++;
  }
  assert_int_equal(rows, 381);
  free(out);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(stability_json_should_parse_and_give_eigenvalues),
      cmocka_unit_test(hopf_json_should_list_crossings_on_the_axis),
      cmocka_unit_test(equilibria_should_list_the_trivial_state),
      cmocka_unit_test(verbs_should_reject_bad_input_with_exit_2),
      cmocka_unit_test(spectrum_should_tabulate_consistent_counts),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
