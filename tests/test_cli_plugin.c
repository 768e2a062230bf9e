/* --model FILE.so: models of one's own on the command line, the plugins
 * written and built here (cc -shared against include/) and run by
 * `cylstab continue --of equilibrium`: the fold x' = r - x^2 (LP at r = 0),
 * the pitchfork x' = r x - x^3 (BP at r = 0, its branch by --switch), the
 * Hopf normal form x' = a x - y - x (x^2 + y^2), y' = x + a y - y (x^2 +
 * y^2) (H at a = 0, omega 1, l1 = -2 in hopf.h's normalization; l1 < 0);
 * plugins that cannot be used refused with exit code 2 naming the file
 * and the reason; `hopf --model` on examples/bautin_plugin.c on both
 * sides of its GH point; `simulate --model` against the normal form's
 * closed-form solution; `equilibria` and `stability --model` on
 * examples/brusselator_plugin.c.
 *
 * Tolerances as tests/core/test_eqcont.c: location to 1e-8 in arclength
 * with |dp/ds| <= 1 (BP, H within 1e-8 in the parameter; a fold, quadratic
 * in the arclength, within 1e-10 with the corrector's 1e-12). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

#include <sys/stat.h>

static support_cli C;

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* Write src into NAME.c in the test folder and build NAME.so from it;
 * returns the .so's path (static buffer of support_cli_path). */
static const char *build_plugin(const char *name, const char *src) {
  char c_path[256], so_path[256], cmd[1024];
  snprintf(c_path, sizeof c_path, "%s/%s.c", C.dir, name);
  snprintf(so_path, sizeof so_path, "%s/%s.so", C.dir, name);
  FILE *f = fopen(c_path, "w");
  assert_non_null(f);
  fputs("#include <cylstab/core/plugin.h>\n", f);
  fputs(src, f);
  assert_int_equal(fclose(f), 0);
  const char *cc = getenv("CC");
  snprintf(cmd, sizeof cmd,
           "%s -std=c11 -shared -fPIC -Iinclude %s -o %s 2>%s/cc.err",
           cc != NULL && cc[0] != '\0' ? cc : "cc", c_path, so_path, C.dir);
  assert_int_equal(system(cmd), 0);
  char so_name[64];
  snprintf(so_name, sizeof so_name, "%.40s.so", name);
  return support_cli_path(&C, so_name);
}

#define PLUGIN_OF(NAME, N, NPAR, STATES, PARS, DEFAULTS, BODY)                 \
  "static const char *const sn[] = {" STATES "};\n"                            \
  "static const char *const pn[] = {" PARS "};\n"                              \
  "static const double pd[] = {" DEFAULTS "};\n"                               \
  "static int rhs(double t, const double *y, const double *par, double *f) "   \
  "{\n  (void)t;\n  " BODY "\n  return 0;\n}\n"                                \
  "static const cylstab_plugin P = {\"" NAME "\", " N ", " NPAR                \
  ", sn, pn, pd, rhs, 0};\n"                                                   \
  "const cylstab_plugin *cylstab_plugin_get(void) { return &P; }\n"

/* The special point labelled label of the JSON in C.out; *root freed by
 * the caller. */
static const cJSON *special(cJSON **root, const char *label) {
  *root = cJSON_Parse(C.out);
  assert_non_null(*root);
  const cJSON *o;
  cJSON_ArrayForEach(o, cJSON_GetObjectItem(*root, "special_points")) {
    const cJSON *l = cJSON_GetObjectItem(o, "label");
    if (cJSON_IsString(l) && strcmp(l->valuestring, label) == 0)
      return o;
  }
  return NULL;
}

static void fold_plugin_should_have_its_lp_at_zero(void **state) {
  (void)state;
  const char *so =
      build_plugin("fold", PLUGIN_OF("fold", "1", "1", "\"x\"", "\"r\"", "1.0",
                                     "f[0] = par[0] - y[0] * y[0];"));
  char so_copy[256];
  snprintf(so_copy, sizeof so_copy, "%s", so);
  const char *csv = support_cli_path(&C, "fold.csv");
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --model %s "
                                   "--par r --range -1:2 --y0 0.9 --out %s "
                                   "--json",
                                   so_copy, csv),
                   0);
  cJSON *root;
  const cJSON *o = special(&root, "LP1");
  assert_non_null(o);
  assert_true(fabs(support_json_num(o, "r")) < 1e-10);
  assert_true(fabs(cJSON_GetArrayItem(cJSON_GetObjectItem(o, "state"), 0)
                       ->valuedouble) < 1e-7);
  assert_string_equal(cJSON_GetObjectItem(root, "model")->valuestring, "fold");
  cJSON_Delete(root);
  /* the CSV's columns: the parameter, the plugin's state names */
  char text[1 << 16];
  support_slurp(csv, text, sizeof text);
  const char *cols = "r,x,n_unstable,label,located,residual,branch\n";
  assert_int_equal(strncmp(text, cols, strlen(cols)), 0);
  /* --set of the model's parameter moves the start: r = 0.25, x = 0.5 */
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --model %s "
                                   "--par r --range -1:2 --set r=0.25 --y0 "
                                   "0.4 --out %s --json",
                                   so_copy, csv),
                   0);
  o = special(&root, "START");
  assert_non_null(o);
  assert_true(fabs(support_json_num(o, "r") - 0.25) < 1e-15);
  assert_true(
      fabs(cJSON_GetArrayItem(cJSON_GetObjectItem(o, "state"), 0)->valuedouble -
           0.5) < 1e-12);
  cJSON_Delete(root);
}

static void pitchfork_plugin_should_have_its_bp_at_zero(void **state) {
  (void)state;
  const char *so = build_plugin(
      "pitch", PLUGIN_OF("pitchfork", "1", "1", "\"x\"", "\"r\"", "-0.5",
                         "f[0] = par[0] * y[0] - y[0] * y[0] * y[0];"));
  char so_copy[256];
  snprintf(so_copy, sizeof so_copy, "%s", so);
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --model %s "
                                   "--par r --range -1:1 --switch --out %s "
                                   "--json",
                                   so_copy, support_cli_path(&C, "p.csv")),
                   0);
  cJSON *root;
  const cJSON *o = special(&root, "BP1");
  assert_non_null(o);
  assert_true(fabs(support_json_num(o, "r")) < 1e-8);
  cJSON_Delete(root);
  /* the switched branch x = +-sqrt(r) ends at r = 1, x = +-1 */
  int ends = 0;
  root = cJSON_Parse(C.out);
  const cJSON *p;
  cJSON_ArrayForEach(p, cJSON_GetObjectItem(root, "special_points")) {
    if (support_json_num(p, "branch") != 1.0 ||
        strcmp(cJSON_GetObjectItem(p, "type")->valuestring, "EP") != 0)
      continue;
    double x =
        cJSON_GetArrayItem(cJSON_GetObjectItem(p, "state"), 0)->valuedouble;
    assert_true(fabs(support_json_num(p, "r") - 1.0) < 1e-12);
    assert_true(fabs(fabs(x) - 1.0) < 1e-10);
    ends++;
  }
  cJSON_Delete(root);
  assert_int_equal(ends, 2);
}

static void hopf_plugin_should_have_omega_one_and_l1_negative(void **state) {
  (void)state;
  const char *so =
      build_plugin("hopf", PLUGIN_OF("hopf normal form", "2", "1",
                                     "\"x\", \"y\"", "\"a\"", "-0.3",
                                     "double r2 = y[0] * y[0] + y[1] * y[1];"
                                     " f[0] = par[0] * y[0] - y[1] - y[0] * "
                                     "r2; f[1] = y[0] + par[0] * y[1] - y[1] "
                                     "* r2;"));
  char so_copy[256];
  snprintf(so_copy, sizeof so_copy, "%s", so);
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --model %s "
                                   "--par a --range -1:1 --out %s --json",
                                   so_copy, support_cli_path(&C, "h.csv")),
                   0);
  cJSON *root;
  const cJSON *o = special(&root, "H1");
  assert_non_null(o);
  assert_true(fabs(support_json_num(o, "a")) < 1e-8);
  assert_true(fabs(support_json_num(o, "omega") - 1.0) < 1e-9);
  double l1 = support_json_num(o, "l1");
  assert_true(l1 < 0.0);
  assert_true(fabs(l1 + 2.0) < 2e-4);
  cJSON_Delete(root);
  assert_null(special(&root, "H2")); /* one Hopf point only */
  cJSON_Delete(root);

  /* continue --model --from hopf: the cycles born at a = 0 have radius
   * sqrt(a) (x = sqrt(a) cos t) and period 2 pi; at the range end a = 0.5
   * within the shooting's 1e-9 (measured 2e-12 in the amplitude, 4e-11
   * in the period) */
  assert_int_equal(support_cli_run(&C,
                                   "continue --model %s --from hopf --par a "
                                   "--range -0.5:0.5 --par0 0.1 --out %s "
                                   "--json",
                                   so_copy, support_cli_path(&C, "c.csv")),
                   0);
  root = cJSON_Parse(C.out);
  assert_non_null(root);
  int n_ep = 0, n_h = 0;
  const cJSON *q;
  cJSON_ArrayForEach(q, cJSON_GetObjectItem(root, "special_points")) {
    const char *ty = cJSON_GetObjectItem(q, "type")->valuestring;
    if (strcmp(ty, "H") == 0) {
      n_h++;
      assert_true(fabs(support_json_num(q, "a")) < 1e-9);
    }
    if (strcmp(ty, "EP") != 0)
      continue;
    n_ep++;
    assert_true(fabs(support_json_num(q, "a") - 0.5) < 1e-12);
    const cJSON *am = cJSON_GetObjectItem(q, "amplitudes");
    assert_true(fabs(support_json_num(am, "x") - sqrt(0.5)) < 1e-9);
    assert_true(fabs(support_json_num(q, "period") -
                     2.0 * 3.14159265358979323846) < 1e-9);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(q, "stable")));
  }
  assert_int_equal(n_ep, 1);
  assert_int_equal(n_h, 1);
  cJSON_Delete(root);

  /* simulate --model: r' = a r - r^3, theta' = 1, so from (r0, 0)
   * 1/r^2 = 1/a + (1/r0^2 - 1/a) e^(-2 a t) and theta = t; at a = -0.3,
   * r0 = 0.5, t = 5 against CVODE at the default rtol 1e-8, atol 1e-10
   * (4e-10 measured; the global error of a few hundred steps at rtol 1e-8
   * stays well inside 1e-7, asked) */
  assert_int_equal(support_cli_run(&C,
                                   "simulate --model %s --set a=-0.3 --y0 "
                                   "0.5,0 --t-end 5 --dt-out 1 --out %s "
                                   "--json",
                                   so_copy, support_cli_path(&C, "s.csv")),
                   0);
  cJSON *j = cJSON_Parse(C.out);
  assert_non_null(j);
  const cJSON *fs = cJSON_GetObjectItem(j, "final_state");
  double a = -0.3, r0 = 0.5, t = 5.0;
  double r =
      1.0 / sqrt(1.0 / a + (1.0 / (r0 * r0) - 1.0 / a) * exp(-2 * a * t));
  assert_true(fabs(support_json_num(fs, "x") - r * cos(t)) < 1e-7);
  assert_true(fabs(support_json_num(fs, "y") - r * sin(t)) < 1e-7);
  assert_int_equal((int)support_json_num(j, "rows"), 6);
  cJSON_Delete(j);
}

static void bad_plugins_should_be_refused_naming_the_file(void **state) {
  (void)state;
  char nosym[256], zero[256], dup[256];
  snprintf(nosym, sizeof nosym, "%s",
           build_plugin("nosym", "int cylstab_plugin_other(void);\n"
                                 "int cylstab_plugin_other(void) { return "
                                 "0; }\n"));
  snprintf(zero, sizeof zero, "%s",
           build_plugin("zero", PLUGIN_OF("zero", "0", "1", "\"x\"", "\"r\"",
                                          "1.0", "f[0] = par[0];")));
  snprintf(dup, sizeof dup, "%s",
           build_plugin("dup", PLUGIN_OF("dup", "2", "2", "\"x\", \"y\"",
                                         "\"r\", \"r\"", "1.0, 2.0",
                                         "f[0] = par[0]; f[1] = par[1];")));
  const char *csv = support_cli_path(&C, "bad.csv");
  struct {
    const char *so, *why;
  } cases[] = {
      {nosym, "has no symbol cylstab_plugin_get"},
      {zero, "inconsistent: n = 0"},
      {dup, "a name given twice"},
      {"/nonexistent/model.so", "cannot be loaded"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    assert_int_equal(support_cli_run(&C,
                                     "continue --of equilibrium --model %s "
                                     "--par r --range 0:1 --out %s",
                                     cases[i].so, csv),
                     2);
    assert_non_null(strstr(C.err, cases[i].so));
    assert_non_null(strstr(C.err, cases[i].why));
    assert_false(exists(csv));
  }
}

/* hopf --model on the shipped example examples/bautin_plugin.c (built
 * here as examples/Makefile builds it, against include/): the Hopf point
 * of the origin at beta1 = 0 (Brent to hopf_tol = 1e-10) with omega 1 and
 * l1 = 2 beta2 (hopf.h's normalization; the cubic's differences exact to
 * ~1e-5 relative with the quintic term, asked to 1e-4 relative), its sign
 * that of beta2: the two sides of the GH point. */
static void bautin_example_should_change_criticality_with_beta2(void **state) {
  (void)state;
  char so[256], cmd[1024];
  snprintf(so, sizeof so, "%s/bautin_plugin.so", C.dir);
  const char *cc = getenv("CC");
  snprintf(cmd, sizeof cmd,
           "%s -std=c11 -Wall -Wextra -Wpedantic -Werror -shared -fPIC "
           "-Iinclude examples/bautin_plugin.c -o %s",
           cc != NULL && cc[0] != '\0' ? cc : "cc", so);
  assert_int_equal(system(cmd), 0);
  const double beta2[2] = {0.5, -0.5};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(support_cli_run(&C,
                                     "hopf --model %s --par beta1 --range "
                                     "-1:1 --set beta2=%g --json",
                                     so, beta2[k]),
                     0);
    cJSON *j = cJSON_Parse(C.out);
    assert_non_null(j);
    assert_int_equal(cJSON_GetArraySize(j), 1);
    const cJSON *h = cJSON_GetArrayItem(j, 0);
    assert_true(fabs(support_json_num(h, "beta1")) < 1e-10);
    assert_true(fabs(support_json_num(h, "omega") - 1.0) < 1e-9);
    double l1 = support_json_num(h, "l1");
    assert_true(fabs(l1 - 2.0 * beta2[k]) < 1e-4 * fabs(2.0 * beta2[k]));
    assert_string_equal(cJSON_GetObjectItem(h, "criticality")->valuestring,
                        beta2[k] > 0 ? "subcritical" : "supercritical");
    cJSON_Delete(j);
  }
  /* the flow speed is the cylinder's */
  assert_int_equal(
      support_cli_run(&C, "hopf --model %s --par beta1 --range -1:1 --nu 2",
                      so),
      2);
  assert_non_null(strstr(C.err, "does not apply"));
  assert_int_equal(
      support_cli_run(&C, "hopf --model %s --par gamma --range -1:1", so), 2);
  assert_non_null(strstr(C.err, "beta1, beta2"));
}

/* equilibria and stability --model on the shipped example
 * examples/brusselator_plugin.c: the one equilibrium (A, B / A) from any
 * start, and at A = 1 the eigenvalues of J = [[B - 1, 1], [-B, -1]],
 * (B - 2) / 2 +- i sqrt(1 - (B - 2)^2 / 4): stable for B = 1.5, two
 * unstable for B = 2.5 (to 1e-12: LAPACK on a 2 x 2 matrix of O(1)). */
static void
brusselator_example_should_have_its_equilibrium_and_spectrum(void **state) {
  (void)state;
  char so[256], cmd[1024];
  snprintf(so, sizeof so, "%s/brusselator_plugin.so", C.dir);
  const char *cc = getenv("CC");
  snprintf(cmd, sizeof cmd,
           "%s -std=c11 -Wall -Wextra -Wpedantic -Werror -shared -fPIC "
           "-Iinclude examples/brusselator_plugin.c -o %s",
           cc != NULL && cc[0] != '\0' ? cc : "cc", so);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(support_cli_run(&C,
                                   "equilibria --model %s --set A=2 --set "
                                   "B=3 --y0 1,1 --y0 0.5,4 --y0 3,0.1 "
                                   "--json",
                                   so),
                   0);
  cJSON *j = cJSON_Parse(C.out);
  assert_non_null(j);
  const cJSON *eqs = cJSON_GetObjectItem(j, "equilibria");
  assert_int_equal(cJSON_GetArraySize(eqs), 1);
  const cJSON *e = cJSON_GetArrayItem(eqs, 0);
  assert_true(fabs(support_json_num(e, "x") - 2.0) < 1e-12);
  assert_true(fabs(support_json_num(e, "y") - 1.5) < 1e-12);
  assert_int_equal((int)support_json_num(e, "starts"), 3);
  cJSON_Delete(j);
  const double B[2] = {1.5, 2.5};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(support_cli_run(&C,
                                     "stability --model %s --set B=%g --y0 "
                                     "1,1 --json",
                                     so, B[k]),
                     0);
    j = cJSON_Parse(C.out);
    assert_non_null(j);
    double re = (B[k] - 2.0) / 2.0, im = sqrt(1.0 - re * re);
    const cJSON *ev = cJSON_GetObjectItem(j, "eigenvalues");
    assert_int_equal(cJSON_GetArraySize(ev), 2);
    for (int i = 0; i < 2; i++) {
      const cJSON *pair = cJSON_GetArrayItem(ev, i);
      assert_true(fabs(cJSON_GetArrayItem(pair, 0)->valuedouble - re) < 1e-12);
      assert_true(fabs(fabs(cJSON_GetArrayItem(pair, 1)->valuedouble) - im) <
                  1e-12);
    }
    int nu = B[k] > 2.0 ? 2 : 0;
    assert_int_equal((int)support_json_num(j, "n_unstable"), nu);
    assert_int_equal((int)support_json_num(j, "routh_sign_changes"), nu);
    assert_true(cJSON_IsBool(cJSON_GetObjectItem(j, "stable")));
    assert_int_equal(cJSON_IsTrue(cJSON_GetObjectItem(j, "stable")), nu == 0);
    cJSON_Delete(j);
  }
  assert_int_equal(
      support_cli_run(&C, "stability --model %s --y0 1,1 --velocity 3", so), 2);
  assert_non_null(strstr(C.err, "does not apply"));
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
      cmocka_unit_test(fold_plugin_should_have_its_lp_at_zero),
      cmocka_unit_test(pitchfork_plugin_should_have_its_bp_at_zero),
      cmocka_unit_test(hopf_plugin_should_have_omega_one_and_l1_negative),
      cmocka_unit_test(bad_plugins_should_be_refused_naming_the_file),
      cmocka_unit_test(bautin_example_should_change_criticality_with_beta2),
      cmocka_unit_test(
          brusselator_example_should_have_its_equilibrium_and_spectrum),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
