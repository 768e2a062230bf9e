/* `cylstab continue --of equilibrium` run as a program on the cylinder at
 * nu = 2.28 in mys (docs/model.md section 5): the trivial branch's
 * subcritical pitchfork against its closed form, the fold of the sideslip
 * branch against the count of `cylstab equilibria` on either side of it,
 * the same fold from the switch at the BP and from a --y0 start, the Hopf
 * points of the trivial branch in nu against `cylstab hopf`, the CSV's
 * columns, and bad input refused with exit code 2 and no file. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

#include <sys/stat.h>

#define PI 3.14159265358979323846

static support_cli C;

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* The special point labelled `label` of the JSON in C.out (NULL if none);
 * *root receives the parsed document, freed by the caller. */
static const cJSON *special(cJSON **root, const char *label) {
  *root = cJSON_Parse(C.out);
  assert_non_null(*root);
  const cJSON *sp = cJSON_GetObjectItem(*root, "special_points");
  assert_true(cJSON_IsArray(sp));
  const cJSON *o;
  cJSON_ArrayForEach(o, sp) {
    const cJSON *l = cJSON_GetObjectItem(o, "label");
    if (cJSON_IsString(l) && strcmp(l->valuestring, label) == 0)
      return o;
  }
  return NULL;
}

static size_t count_label_prefix(const char *prefix) {
  cJSON *root = cJSON_Parse(C.out);
  assert_non_null(root);
  size_t k = 0;
  const cJSON *o;
  cJSON_ArrayForEach(o, cJSON_GetObjectItem(root, "special_points")) {
    const cJSON *l = cJSON_GetObjectItem(o, "label");
    if (strncmp(l->valuestring, prefix, strlen(prefix)) == 0)
      k++;
  }
  cJSON_Delete(root);
  return k;
}

/* Equilibria `cylstab equilibria` finds at nu = 2.28, mys = m (CSV rows). */
static int equilibria_count(double m) {
  assert_int_equal(
      support_cli_run(&C, "equilibria --nu 2.28 --set mys=%.17g", m), 0);
  int rows = -1;
  for (const char *p = C.out; *p != '\0'; p++)
    if (*p == '\n')
      rows++;
  return rows;
}

/* The pitchfork of the trivial equilibrium at mys = my_b (1 - R czs k) /
 * (R k cza_b) with the defaults (R = rho pi D^2 l / (8 m), k = L / (2 l);
 * docs/model.md): 178.80. On the trivial branch the state does not move,
 * dp/ds = 1, so the location's bracket of cont_locate_tol = 1e-8 in
 * arclength is 1e-8 in mys; asked to 1e-7. Stable below, one real
 * eigenvalue unstable above. */
static void trivial_branch_should_have_the_pitchfork_bp(void **state) {
  (void)state;
  const char *csv = support_cli_path(&C, "triv.csv");
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --par mys "
                                   "--range 150:190 --par0 150 --nu 2.28 "
                                   "--out %s --json",
                                   csv),
                   0);
  double R = 1.2 * PI * 0.25 * 0.25 / 4.0 * 1.06 / (2.0 * 2.0);
  double k = 0.46 / (2.0 * 1.06);
  double bp = -2.553 * (1.0 - R * 2.0 * k) / (R * k * -4.187);
  cJSON *root;
  const cJSON *o = special(&root, "BP1");
  assert_non_null(o);
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(o, "located")));
  assert_true(fabs(support_json_num(o, "mys") - bp) < 1e-7);
  cJSON_Delete(root);
  assert_int_equal(count_label_prefix("BP"), 1);
  assert_int_equal(count_label_prefix("LP"), 0);
  /* CSV: the documented columns; stable below the BP, 1 unstable above */
  char cell[64];
  assert_int_equal(strncmp(C.out, "{", 1), 0);
  char head[4096];
  support_slurp(csv, head, sizeof head);
  const char *cols = "mys,theta,dtheta,gamma,dgamma,beta,dbeta,n_unstable,"
                     "label,located,residual,branch\n";
  assert_int_equal(strncmp(head, cols, strlen(cols)), 0);
  assert_int_equal(support_csv_cell(head, 150, "label", cell, sizeof cell), 0);
  assert_string_equal(cell, "START");
  assert_int_equal(support_csv_cell(head, 150, "n_unstable", cell, sizeof cell),
                   0);
  assert_string_equal(cell, "0");
}

/* The sideslip branch from the switch at BP1 both ways folds at LP1 and
 * LP2 (beta = +-0.276), where `cylstab equilibria` goes from one
 * equilibrium to five: 1 at LP - 1e-3, 5 at LP + 1e-3 (the two roots born
 * there are 2.5e-4 apart in beta at that distance, far above
 * eq_dedup_tol). */
static void sideslip_fold_should_bound_the_equilibria_count(void **state) {
  (void)state;
  const char *csv = support_cli_path(&C, "sw.csv");
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --par mys "
                                   "--range 150:190 --par0 150 --nu 2.28 "
                                   "--switch --out %s --json",
                                   csv),
                   0);
  cJSON *root;
  const cJSON *o = special(&root, "LP1");
  assert_non_null(o);
  double lp = support_json_num(o, "mys");
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(o, "located")));
  assert_int_equal((int)support_json_num(o, "branch"), 1);
  const cJSON *x = cJSON_GetObjectItem(o, "state");
  double beta = cJSON_GetArrayItem(x, 4)->valuedouble;
  assert_true(fabs(fabs(beta) - 0.276) < 1e-3);
  cJSON_Delete(root);
  o = special(&root, "LP2");
  assert_non_null(o);
  /* the mirror fold: the same mys (symmetry beta -> -beta) */
  assert_true(fabs(support_json_num(o, "mys") - lp) < 1e-8);
  cJSON_Delete(root);
  assert_true(lp > 160.3 && lp < 160.45);
  /* every label but the branches' STARTs names one point of the run */
  root = cJSON_Parse(C.out);
  assert_non_null(root);
  const cJSON *sp = cJSON_GetObjectItem(root, "special_points"), *p1, *p2;
  int n_sp = 0;
  cJSON_ArrayForEach(p1, sp) {
    const char *l1 = cJSON_GetObjectItem(p1, "label")->valuestring;
    n_sp++;
    if (strcmp(l1, "START") == 0)
      continue;
    int same = 0;
    cJSON_ArrayForEach(p2, sp) same +=
        strcmp(cJSON_GetObjectItem(p2, "label")->valuestring, l1) == 0;
    assert_int_equal(same, 1);
  }
  assert_int_equal(n_sp, 12); /* 3 EP, 2 START, BP, 2 LP, 4 H */
  cJSON_Delete(root);
  assert_int_equal(equilibria_count(lp - 1e-3), 1);
  assert_int_equal(equilibria_count(lp + 1e-3), 5);

  /* the same fold from an equilibrium of the outer branch at mys = 170
   * (beta 0.3032, `cylstab equilibria`), refined by Newton: it goes
   * through the fold, the BP on the way to the mirror branch, its fold */
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --par mys "
                                   "--range 150:190 --par0 170 --nu 2.28 "
                                   "--y0 -0.1228,0,0.056,0,0.3032,0 "
                                   "--out %s --json",
                                   csv),
                   0);
  assert_int_equal(count_label_prefix("LP"), 2);
  assert_int_equal(count_label_prefix("BP"), 1);
  o = special(&root, "LP1");
  assert_non_null(o);
  assert_true(fabs(support_json_num(o, "mys") - lp) < 1e-8);
  cJSON_Delete(root);
}

/* The trivial branch in nu: its Hopf points those of `cylstab hopf` (to
 * the location's 1e-8 in arclength), with omega and l1 (same formula: to
 * 1e-6 relative). */
static void nu_branch_should_have_the_hopf_points(void **state) {
  (void)state;
  assert_int_equal(support_cli_run(&C, "hopf --nu 0.5:3.5 --json"), 0);
  cJSON *h = cJSON_Parse(C.out);
  assert_non_null(h);
  const cJSON *pts = h; /* an array of the points */
  assert_true(cJSON_IsArray(pts));
  int nh = cJSON_GetArraySize(pts);
  assert_true(nh >= 1);
  const char *csv = support_cli_path(&C, "nu.csv");
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --par nu "
                                   "--range 0.5:3.5 --par0 2 --out %s --json",
                                   csv),
                   0);
  assert_int_equal((int)count_label_prefix("H"), nh);
  for (int i = 0; i < nh; i++) {
    const cJSON *hp = cJSON_GetArrayItem(pts, i);
    char label[16];
    snprintf(label, sizeof label, "H%d", i + 1);
    cJSON *root;
    const cJSON *o = special(&root, label);
    assert_non_null(o);
    assert_true(fabs(support_json_num(o, "nu") - support_json_num(hp, "nu")) <
                1e-8);
    double w = support_json_num(hp, "omega"), l1 = support_json_num(hp, "l1");
    assert_true(fabs(support_json_num(o, "omega") - w) < 1e-6 * fabs(w));
    assert_true(fabs(support_json_num(o, "l1") - l1) < 1e-6 * fabs(l1));
    cJSON_Delete(root);
  }
  cJSON_Delete(h);
}

static void bad_input_should_be_refused(void **state) {
  (void)state;
  const char *csv = support_cli_path(&C, "bad.csv");
  const char *bad[] = {
      "--of bogus --from sim --nu0 2 --nu 1:3",
      "--of equilibrium --range 150:190 --nu 2.28",
      "--of equilibrium --par mys --nu 2.28",
      "--of equilibrium --par nosuchkey --range 1:2 --nu 2.28",
      "--of equilibrium --par mys --range 150:190 --nu 2.28",
      "--of equilibrium --par nu --range 1:3 --par0 2 --nu 2",
      "--of equilibrium --par nu --range 1:3",
      "--of equilibrium --par nu --range 0:3 --par0 2",
      "--of equilibrium --par mys --range 150:190 --par0 170 --nu 2.28 "
      "--direction sideways",
      "--of equilibrium --par mys --range 150:190 --par0 170 --nu 2.28 "
      "--y0 1,2",
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    assert_int_equal(support_cli_run(&C, "continue %s --out %s", bad[i], csv),
                     2);
    assert_non_null(strstr(C.err, "cylstab: continue: "));
    assert_false(exists(csv));
  }
}

static int setup(void **state) {
  (void)state;
  support_cli_init(&C);
  return 0;
}

static int teardown(void **state) {
  (void)state;
  support_cli_done(&C);
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(trivial_branch_should_have_the_pitchfork_bp),
      cmocka_unit_test(sideslip_fold_should_bound_the_equilibria_count),
      cmocka_unit_test(nu_branch_should_have_the_hopf_points),
      cmocka_unit_test(bad_input_should_be_refused),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
