/* Labels and restart through the tool: the special points of `continue`,
 * `continue --of equilibrium` and `curve` carry their label (type and
 * ordinal along the run) and restart data, and `curve TYPE --from
 * FILE.json:LABEL` starts there without the branch or the scan, giving the
 * curve of the direct start; the refusals of a bad FILE:LABEL (exit 2, one
 * line naming the file and the label). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support_cli.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static support_cli C;

static cJSON *json_out(void) {
  cJSON *j = cJSON_Parse(C.out);
  if (j == NULL)
    fail_msg("stdout is not JSON: %.200s", C.out);
  return j;
}

static const char *str(const cJSON *o, const char *key) {
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsString(v) ? v->valuestring : "";
}

static const cJSON *special(const cJSON *j, const char *label) {
  const cJSON *sp;
  cJSON_ArrayForEach(
      sp, cJSON_GetObjectItemCaseSensitive(
              j, "special_points")) if (strcmp(str(sp, "label"), label) ==
                                        0) return sp;
  fail_msg("no special point %s", label);
  return NULL;
}

/* The branch of cycles from the simulation at nu = 2.3 over [2.3, 2.7]:
 * its torus births NS at nu = 2.5477 and 2.6365 (`cylstab continue`'s
 * known points of the defaults), in the order of the run, with START and
 * the range end; the file the other tests start from. */
static const char *branch_path(void) {
  static char path[192];
  if (path[0] != '\0')
    return path;
  snprintf(path, sizeof path, "%s", support_cli_path(&C, "branch.json"));
  assert_int_equal(support_cli_run(&C,
                                   "continue --from sim --nu0 2.3 --nu "
                                   "2.3:2.7 --out %s --json",
                                   support_cli_path(&C, "branch.csv")),
                   0);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(C.out, f);
  assert_int_equal(fclose(f), 0);
  return path;
}

static void branch_should_label_its_special_points_in_order(void **state) {
  (void)state;
  static char text[1 << 16];
  support_slurp(branch_path(), text, sizeof text);
  cJSON *j = cJSON_Parse(text);
  assert_non_null(j);
  const char *want[] = {"START", "NS1", "NS2", "EP1"};
  const int ord[] = {0, 1, 2, 1};
  const double nu[] = {2.3, 2.5477, 2.6365, 2.7};
  size_t k = 0;
  const cJSON *sp;
  cJSON_ArrayForEach(sp,
                     cJSON_GetObjectItemCaseSensitive(j, "special_points")) {
    assert_true(k < 4);
    assert_string_equal(str(sp, "label"), want[k]);
    if (ord[k] > 0)
      assert_true(support_json_num(sp, "ordinal") == ord[k]);
    assert_true(fabs(support_json_num(sp, "nu") - nu[k]) < 1e-4);
    const cJSON *rs = cJSON_GetObjectItemCaseSensitive(sp, "restart");
    assert_string_equal(str(rs, "par"), "nu");
    assert_true(support_json_num(rs, "value") == support_json_num(sp, "nu"));
    assert_true(support_json_num(rs, "period") ==
                support_json_num(sp, "period"));
    /* the orbit: shoot_segments = 4 starts of the 6 states */
    assert_true(support_json_num(rs, "segments") == 4);
    assert_int_equal(
        cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(rs, "x")), 24);
    k++;
  }
  assert_int_equal(k, 4);
  assert_true(
      support_json_num(
          cJSON_GetObjectItemCaseSensitive(special(j, "NS1"), "restart"),
          "angle") == support_json_num(special(j, "NS1"), "angle"));
  const cJSON *par = cJSON_GetObjectItemCaseSensitive(j, "parameters");
  assert_string_equal(str(par, "delta"), "88");
  assert_string_equal(str(par, "mys"), "1");
  cJSON_Delete(j);
}

/* A curve's special points ("type" and the value of KEY) of the last
 * run, in order. */
typedef struct sp_list {
  size_t n, n_pts;
  char label[8][16];
  double nu[8], q[8];
} sp_list;

static sp_list curve_specials(const char *key) {
  sp_list s;
  memset(&s, 0, sizeof s);
  cJSON *j = json_out();
  s.n_pts = (size_t)cJSON_GetArraySize(cJSON_GetObjectItem(j, "points"));
  const cJSON *sp;
  cJSON_ArrayForEach(sp,
                     cJSON_GetObjectItemCaseSensitive(j, "special_points")) {
    assert_true(s.n < 8);
    snprintf(s.label[s.n], sizeof s.label[s.n], "%s", str(sp, "label"));
    s.nu[s.n] = support_json_num(sp, "nu");
    s.q[s.n] = support_json_num(sp, key);
    s.n++;
  }
  cJSON_Delete(j);
  return s;
}

/* curve ns --from branch.json:NS1 against the direct start from the same
 * branch (--nu0 2.5477 --branch-nu0 2.3: the branch recomputed, its NS
 * point located again): the same orbit starts the same curve, so the
 * special points (a fold of the curve in delta, R1) agree to the location
 * tolerance cont_locate_tol = 1e-8 (both runs do the same arithmetic; the
 * bound is what the consistency asks). Against the default direct start
 * (the branch from nu = 1, whose NS orbit has another phase, so another
 * discretization of the same curve) the fold agrees to 1e-6. The labels
 * are the curve's: fold1, R1_1. */
static void curve_ns_from_label_should_equal_the_direct_start(void **state) {
  (void)state;
  const char *b = branch_path();
  assert_int_equal(support_cli_run(&C,
                                   "curve ns --from %s:NS1 --par delta "
                                   "--range 60:120 --json",
                                   b),
                   0);
  assert_non_null(strstr(C.err, "NS1"));
  sp_list r = curve_specials("delta");
  assert_int_equal(support_cli_run(&C, "curve ns --nu0 2.5477 --branch-nu0 "
                                       "2.3 --par delta --range 60:120 "
                                       "--json"),
                   0);
  sp_list d = curve_specials("delta");
  assert_int_equal(r.n, 2);
  assert_int_equal(d.n, r.n);
  assert_int_equal(d.n_pts, r.n_pts);
  assert_string_equal(r.label[0], "fold1");
  assert_string_equal(r.label[1], "R1_1");
  for (size_t i = 0; i < r.n; i++) {
    assert_string_equal(r.label[i], d.label[i]);
    assert_true(fabs(r.nu[i] - d.nu[i]) < 1e-8);
    assert_true(fabs(r.q[i] - d.q[i]) < 1e-8);
  }
  assert_int_equal(support_cli_run(&C, "curve ns --nu0 2.5477 --par delta "
                                       "--range 60:120 --json"),
                   0);
  sp_list d1 = curve_specials("delta");
  assert_string_equal(d1.label[0], "fold1");
  assert_true(fabs(r.nu[0] - d1.nu[0]) < 1e-6);
  assert_true(fabs(r.q[0] - d1.q[0]) < 1e-6);
}

/* The branch of equilibria in nu from nu = 1 over [0.5, 3.5]: its Hopf
 * points H1, H2 at the two of `cylstab hopf --nu 0.5:3.5` (1.45134,
 * 2.87606), labelled in order; curve hopf --from eq.json:H2 --par mu
 * against --nu0 2.876 (the scan's Hopf point): both corrected onto the
 * curve to curve_newton_tol = 1e-10, the points agree to 1e-9. */
static void curve_hopf_from_label_should_equal_the_direct_start(void **state) {
  (void)state;
  const char *eq = support_cli_path(&C, "eq.json");
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --par nu "
                                   "--par0 1 --range 0.5:3.5 --out %s --json",
                                   support_cli_path(&C, "eq.csv")),
                   0);
  cJSON *j = json_out();
  const char *want[] = {"EP1", "START", "H1", "H2", "EP2"};
  const double nu[] = {0.5, 1.0, 1.45134, 2.87606, 3.5};
  size_t k = 0;
  const cJSON *sp;
  cJSON_ArrayForEach(sp,
                     cJSON_GetObjectItemCaseSensitive(j, "special_points")) {
    assert_true(k < 5);
    assert_string_equal(str(sp, "label"), want[k]);
    assert_true(fabs(support_json_num(sp, "nu") - nu[k]) < 1e-5);
    const cJSON *rs = cJSON_GetObjectItemCaseSensitive(sp, "restart");
    assert_int_equal(
        cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(rs, "state")), 6);
    k++;
  }
  assert_int_equal(k, 5);
  assert_true(support_json_num(special(j, "H2"), "ordinal") == 2);
  cJSON_Delete(j);
  FILE *f = fopen(eq, "w");
  assert_non_null(f);
  fputs(C.out, f);
  assert_int_equal(fclose(f), 0);
  assert_int_equal(
      support_cli_run(&C, "curve hopf --from %s:H2 --par mu --range 1:3 --json",
                      eq),
      0);
  cJSON *r = json_out();
  assert_int_equal(
      support_cli_run(&C, "curve hopf --nu0 2.876 --par mu --range 1:3 --json"),
      0);
  cJSON *d = json_out();
  const cJSON *pr = cJSON_GetObjectItem(r, "points"),
              *pd = cJSON_GetObjectItem(d, "points");
  assert_true(cJSON_GetArraySize(pr) > 2);
  assert_int_equal(cJSON_GetArraySize(pr), cJSON_GetArraySize(pd));
  for (int i = 0; i < cJSON_GetArraySize(pr); i++) {
    const cJSON *a = cJSON_GetArrayItem(pr, i), *b = cJSON_GetArrayItem(pd, i);
    assert_true(fabs(support_json_num(a, "nu") - support_json_num(b, "nu")) <
                1e-9);
    assert_true(fabs(support_json_num(a, "mu") - support_json_num(b, "mu")) <
                1e-9);
  }
  cJSON_Delete(r);
  cJSON_Delete(d);
}

/* A missing file, a file that is not JSON, an unknown label, a label of
 * the wrong type for the verb, a file of other model parameters, --nu0
 * besides the point: exit 2, one line naming the file and the label,
 * nothing on stdout (with --json the error object). */
static void restart_errors_should_exit_2_naming_file_and_label(void **state) {
  (void)state;
  const char *b = branch_path();
  const char *bad = support_cli_path(&C, "bad.json");
  FILE *f = fopen(bad, "w");
  assert_non_null(f);
  fputs("{\"special_points\": [", f);
  assert_int_equal(fclose(f), 0);
  char nofile[192], badf[192], br[192];
  snprintf(nofile, sizeof nofile, "%s", support_cli_path(&C, "none.json"));
  snprintf(badf, sizeof badf, "%s", bad);
  snprintf(br, sizeof br, "%s", b);
  const struct {
    const char *verb, *file, *label, *extra, *why;
  } cases[] = {
      {"ns", nofile, "NS1", "", "cannot read"},
      {"ns", badf, "NS1", "", "not JSON"},
      {"ns", br, "NS9", "", "labels: START, NS1, NS2, EP1"},
      {"ns", br, "EP1", "", "type NS"},
      {"lpc", br, "NS1", "", "type LPC"},
      {"hopf", br, "NS1", "", "Hopf point"},
      {"ns", br, "NS1", "--set mys=2", "mys = 1 in the file, 2 here"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    char args[1024];
    snprintf(args, sizeof args,
             "curve %s --from %s:%s --par delta --range 10:300 %s",
             cases[k].verb, cases[k].file, cases[k].label, cases[k].extra);
    char spec[400];
    snprintf(spec, sizeof spec, "%s:%s", cases[k].file, cases[k].label);
    int rc = support_cli_run(&C, "%s", args);
    const char *nl = strchr(C.err, '\n');
    if (rc != 2 || strstr(C.err, spec) == NULL ||
        strstr(C.err, cases[k].why) == NULL || nl == NULL || nl[1] != '\0' ||
        C.out[0] != '\0')
      fail_msg("%s: exit %d, stderr '%s', stdout '%.80s'", args, rc, C.err,
               C.out);
    rc = support_cli_run(&C, "%s --json", args);
    if (rc != 2 || strstr(C.out, "\"error\"") == NULL)
      fail_msg("%s --json: exit %d, stdout '%.200s'", args, rc, C.out);
  }
  assert_int_equal(support_cli_run(&C,
                                   "curve ns --from %s:NS1 --nu0 2.5 --par "
                                   "delta --range 10:300",
                                   br),
                   2);
  assert_non_null(strstr(C.err, "--nu0"));
}

/* continue --from branch.json:START over the same range: the same start
 * orbit (solved again), the same branch: its NS points to the location
 * tolerance cont_locate_tol = 1e-8 (measured 4e-12). From NS1 in --par
 * delta at its speed: the branch in delta meets the torus birth again at
 * delta = 88, where the point was (to 1e-6: 1e-8 in the arclength, whose
 * delta steps are of order 1). A point without an orbit (an equilibrium's
 * H1), a point outside the range, --nu0 besides the point: exit 2. */
static void continue_from_label_should_equal_the_direct_start(void **state) {
  (void)state;
  static char text[1 << 16];
  const char *b = branch_path();
  support_slurp(b, text, sizeof text);
  cJSON *orig = cJSON_Parse(text);
  assert_non_null(orig);
  const char *csv = support_cli_path(&C, "restart.csv");
  assert_int_equal(support_cli_run(&C,
                                   "continue --from %s:START --nu 2.3:2.7 "
                                   "--out %s --json",
                                   b, csv),
                   0);
  cJSON *j = json_out();
  const char *labels[] = {"NS1", "NS2"};
  for (size_t k = 0; k < 2; k++)
    assert_true(fabs(support_json_num(special(j, labels[k]), "nu") -
                     support_json_num(special(orig, labels[k]), "nu")) < 1e-8);
  cJSON_Delete(j);
  assert_int_equal(support_cli_run(&C,
                                   "continue --from %s:NS1 --par delta "
                                   "--range 85:91 --out %s --json",
                                   b, csv),
                   0);
  j = json_out();
  int near88 = 0;
  const cJSON *sp;
  cJSON_ArrayForEach(sp,
                     cJSON_GetObjectItemCaseSensitive(j, "special_points")) {
    if (strcmp(str(sp, "type"), "NS") == 0 &&
        fabs(support_json_num(sp, "delta") - 88.0) < 1e-6)
      near88++;
    assert_true(support_json_num(sp, "nu") ==
                support_json_num(special(orig, "NS1"), "nu"));
  }
  assert_int_equal(near88, 1);
  cJSON_Delete(j);
  cJSON_Delete(orig);
  const char *bad[][2] = {
      {"--nu 2.3:2.7 --nu0 2.4", "--nu0"},
      {"--nu 2.6:2.7", "lies outside --nu 2.6:2.7"},
      {"--nu 2.3:2.7 --y0 0,0,0,0,0,0", "--y0"},
  };
  for (size_t k = 0; k < 3; k++) {
    int rc = support_cli_run(&C, "continue --from %s:NS1 %s --out %s", b,
                             bad[k][0], csv);
    if (rc != 2 || strstr(C.err, bad[k][1]) == NULL ||
        strchr(C.err, '\n')[1] != '\0')
      fail_msg("%s: exit %d, stderr '%s'", bad[k][0], rc, C.err);
  }
  assert_int_equal(support_cli_run(&C,
                                   "continue --from %s:NOPE --nu 2.3:2.7 "
                                   "--out %s",
                                   b, csv),
                   2);
  assert_non_null(strstr(C.err, "NOPE"));
}

/* The branches of equilibria in mys at nu = 2.28 from mys = 170 with the
 * switch at BP1 (178.8039, the pitchfork's closed form): the sideslip
 * branch's fold LP (160.3749) and Hopf points (160.9434, 180.4363). From
 * its LP1, --of equilibrium --from FILE:LP1 continues the sideslip branch
 * from the point's state (Newton-refined as --y0) without the trivial
 * branch and the switch: its Hopf points and fold are the direct run's to
 * 1e-9 (each located to cont_locate_tol = 1e-8 in arclength, measured
 * 6e-13 apart). A point without an equilibrium state (a cycle's NS1) and
 * --par0 besides the point are refused (exit 2). */
static void continue_eq_from_label_should_equal_the_direct_start(void **state) {
  (void)state;
  const char *eq = support_cli_path(&C, "mys.json");
  char eqp[192];
  snprintf(eqp, sizeof eqp, "%s", eq);
  const char *csv = support_cli_path(&C, "mys.csv");
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --par mys "
                                   "--par0 170 --nu 2.28 --range 150:200 "
                                   "--switch --out %s --json",
                                   csv),
                   0);
  FILE *f = fopen(eqp, "w");
  assert_non_null(f);
  fputs(C.out, f);
  assert_int_equal(fclose(f), 0);
  cJSON *d = json_out();
  const cJSON *lp = special(d, "LP1");
  assert_true(fabs(support_json_num(lp, "mys") - 160.3749) < 1e-4);
  assert_true(support_json_num(lp, "ordinal") == 1);
  assert_true(support_json_num(lp, "branch") == 1);
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --par mys "
                                   "--from %s:LP1 --range 150:200 --out %s "
                                   "--json",
                                   eqp, csv),
                   0);
  cJSON *r = json_out();
  const char *hl[] = {"H1", "H2"};
  /* the sideslip branch meets each Hopf mys twice (beta > 0 and its
   * mirror beta < 0), in both runs */
  for (size_t k = 0; k < 2; k++) {
    double want = support_json_num(special(d, hl[k]), "mys");
    int found[2] = {0, 0};
    const cJSON *runs[2] = {d, r};
    for (int i = 0; i < 2; i++) {
      const cJSON *sp;
      cJSON_ArrayForEach(
          sp, cJSON_GetObjectItemCaseSensitive(runs[i], "special_points"))
          found[i] += strcmp(str(sp, "type"), "H") == 0 &&
                      fabs(support_json_num(sp, "mys") - want) < 1e-9;
    }
    assert_int_equal(found[0], 2);
    assert_int_equal(found[1], 2);
  }
  assert_true(fabs(support_json_num(special(r, "LP1"), "mys") -
                   support_json_num(lp, "mys")) < 1e-9);
  cJSON_Delete(r);
  cJSON_Delete(d);
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --par mys "
                                   "--from %s:NS1 --range 150:200 --out %s",
                                   branch_path(), csv),
                   2);
  assert_non_null(strstr(C.err, "NS1"));
  assert_non_null(strstr(C.err, "state"));
  assert_int_equal(support_cli_run(&C,
                                   "continue --of equilibrium --par mys "
                                   "--from %s:LP1 --par0 170 --range 150:200 "
                                   "--out %s",
                                   eqp, csv),
                   2);
  assert_non_null(strstr(C.err, "--par0"));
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
      cmocka_unit_test(branch_should_label_its_special_points_in_order),
      cmocka_unit_test(curve_ns_from_label_should_equal_the_direct_start),
      cmocka_unit_test(curve_hopf_from_label_should_equal_the_direct_start),
      cmocka_unit_test(restart_errors_should_exit_2_naming_file_and_label),
      cmocka_unit_test(continue_from_label_should_equal_the_direct_start),
      cmocka_unit_test(continue_eq_from_label_should_equal_the_direct_start),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
