/* Parameters (docs/model.md section 4): defaults, the key table, setting keys
 * from text with every kind of bad value, INI files with their errors,
 * derived similarity numbers, given R/R1/L_over_l, speeds. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/cylinder/params.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PI 3.14159265358979323846

static int same_params(const cylstab_params *a, const cylstab_params *b) {
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    char x[64], y[64];
    cylstab_params_format(a, i, x, sizeof x);
    cylstab_params_format(b, i, y, sizeof y);
    if (strcmp(x, y) != 0)
      return 0;
  }
  return 1;
}

static void defaults_should_be_the_model_md_values(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  assert_true(p.rho == 1.2 && p.g == 9.81 && p.l == 1.06 && p.L == 0.46);
  assert_true(p.D == 0.25 && p.mass == 2.0 && p.Jy == 0.06);
  assert_true(p.czs == 2.0 && p.mys == 1.0 && p.mu == 2.0 && p.delta == 88.0);
  assert_true(p.cxa0 == 0.962 && p.cza_b == -4.187 && p.my_b == -2.553);
  assert_int_equal(p.aero, CYLSTAB_AERO_PIECEWISE);
  assert_true(isnan(p.R) && isnan(p.R1) && isnan(p.L_over_l));
  assert_true(p.diverge_bound == 10.0); /* docs/model.md section 7 */
  assert_true(p.roll_amp_min == 0.05);  /* yaw-only threshold */
  assert_true(p.mod_depth_min == 0.01); /* beating threshold */
  assert_true(p.valid_angle == 0.35);   /* 20 degrees */
  assert_true(fabs(p.valid_angle_max - PI / 2) < 1e-15);
  assert_int_equal(cylstab_params_validate(&p, NULL), 0);
}

/* docs/model.md: R = 0.0156098, R1 = 0.253711, L/l = 0.433962 (six digits:
 * relative 5e-6); the rest from their definitions. */
static void derive_should_give_the_similarity_numbers(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_derived d;
  assert_int_equal(cylstab_params_derive(&p, &d, NULL), 0);
  assert_true(fabs(d.R / 0.0156098 - 1.0) < 5e-6);
  assert_true(fabs(d.R1 / 0.253711 - 1.0) < 5e-6);
  assert_true(fabs(d.L_over_l / 0.433962 - 1.0) < 5e-6);
  assert_false(d.R_given || d.R1_given || d.L_over_l_given);
  double s = PI * 0.25 * 0.25 / 4.0;
  assert_true(fabs(d.s - s) < 1e-16);
  assert_true(fabs(d.k - 0.46 / (2.0 * 1.06)) < 1e-16);
  assert_true(fabs(d.w0 - sqrt(9.81 / 1.06)) < 1e-15);
  assert_true(fabs(d.v_scale - sqrt(9.81 * 1.06)) < 1e-15);
  assert_true(fabs(d.Jy_ml2 - 0.06 / (2.0 * 1.06 * 1.06)) < 1e-16);
  assert_true(fabs(d.rho_sl_m - 1.2 * s * 1.06 / 2.0) < 1e-16);
  /* delta mu (L/l) / (mu L/l - mys k) = 88 * 2 / (2 - 1/2) */
  assert_true(fabs(d.delta_eff - 88.0 * 4.0 / 3.0) < 1e-12);
  /* mu (L/l) sqrt(R1/|my_b|) */
  assert_true(fabs(d.eps_vdp - 2.0 * d.L_over_l * sqrt(d.R1 / 2.553)) < 1e-15);
  /* mys k >= mu L/l: no saturating yaw cycle, delta_eff undefined */
  p.mys = 4.0;
  assert_int_equal(cylstab_params_derive(&p, &d, NULL), 0);
  assert_true(isnan(d.delta_eff));
}

/* A given R, R1 or L_over_l wins over the value derived from the
 * dimensional inputs, whatever those are; empty means "derive" again. */
static void given_similarity_numbers_should_override(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag diag;
  assert_int_equal(cylstab_params_set(&p, "R", "0.02", &diag), 0);
  assert_int_equal(cylstab_params_set(&p, "R1", "0.3", &diag), 0);
  assert_int_equal(cylstab_params_set(&p, "L_over_l", "0.5", &diag), 0);
  assert_int_equal(cylstab_params_set(&p, "mass", "7", &diag), 0);
  assert_int_equal(cylstab_params_set(&p, "Jy", "0.5", &diag), 0);
  assert_int_equal(cylstab_params_set(&p, "L", "0.9", &diag), 0);
  cylstab_derived d;
  assert_int_equal(cylstab_params_derive(&p, &d, NULL), 0);
  assert_true(d.R == 0.02 && d.R1 == 0.3 && d.L_over_l == 0.5);
  assert_true(d.R_given && d.R1_given && d.L_over_l_given);
  assert_true(d.k == 0.25);
  /* R = 0 is allowed (the averaging tests use it) */
  assert_int_equal(cylstab_params_set(&p, "R", "0", &diag), 0);
  assert_int_equal(cylstab_params_derive(&p, &d, NULL), 0);
  assert_true(d.R == 0.0 && d.R_given);
  assert_int_equal(cylstab_params_set(&p, "R", "", &diag), 0);
  assert_int_equal(cylstab_params_derive(&p, &d, NULL), 0);
  assert_false(d.R_given);
  assert_true(fabs(d.R - 1.2 * PI * 0.25 * 0.25 / 4.0 * 1.06 / 14.0) < 1e-16);
}

static void keys_should_be_unique_with_known_sections(void **state) {
  (void)state;
  const char *sections[] = {"model",        "body",       "air",      "aero",
                            "damping",      "similarity", "classify", "solver",
                            "continuation", "curve"};
  size_t n = cylstab_params_count();
  assert_true(n > 20);
  for (size_t i = 0; i < n; i++) {
    const cylstab_param_info *a = cylstab_params_info(i);
    assert_non_null(a);
    assert_true(cylstab_params_find(a->key) == a);
    int known = 0;
    for (size_t s = 0; s < sizeof sections / sizeof sections[0]; s++)
      known |= strcmp(a->section, sections[s]) == 0;
    assert_true(known);
    assert_true(a->doc != NULL && a->doc[0] != '\0');
    for (size_t j = i + 1; j < n; j++)
      assert_string_not_equal(a->key, cylstab_params_info(j)->key);
  }
  assert_null(cylstab_params_info(n));
  assert_null(cylstab_params_find("nonsense"));
  /* the docs/model.md names */
  const char *model_keys[] = {
      "rho", "g",     "l", "L",  "D",        "mass", "Jy",   "czs",   "mys",
      "mu",  "delta", "R", "R1", "L_over_l", "aero", "cxa0", "cza_b", "my_b"};
  for (size_t i = 0; i < sizeof model_keys / sizeof model_keys[0]; i++)
    assert_non_null(cylstab_params_find(model_keys[i]));
}

/* A rejected value: CYLSTAB_ERR_INPUT, the key in the message, p
 * unchanged. */
static void expect_rejected(const char *key, const char *value) {
  cylstab_params p, before;
  cylstab_params_default(&p);
  before = p;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_params_set(&p, key, value, &diag);
  if (st != CYLSTAB_ERR_INPUT)
    fail_msg("%s = '%s' accepted (status %d)", key, value, st);
  if (strstr(diag.message, key) == NULL)
    fail_msg("%s = '%s': message does not name the key: %s", key, value,
             diag.message);
  assert_null(strchr(diag.message, '\n'));
  assert_true(same_params(&p, &before));
}

static void set_should_reject_bad_values(void **state) {
  (void)state;
  /* unparsable, partial, empty (the key is not optional), non-finite,
   * overflowing */
  const char *bad[] = {"abc", "1.5x", "",         " ",     "nan", "NaN",
                       "inf", "-inf", "infinity", "1e999", "1,5", "0x"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    expect_rejected("delta", bad[i]);
    expect_rejected("l", bad[i]);
  }
  /* non-positive lengths, masses, inertia, density, gravity */
  const char *positive[] = {"l", "L", "D", "mass", "Jy", "rho", "g", "nu_air"};
  for (size_t i = 0; i < sizeof positive / sizeof positive[0]; i++) {
    expect_rejected(positive[i], "0");
    expect_rejected(positive[i], "-1");
    expect_rejected(positive[i], "-1e-300");
  }
  /* out of range elsewhere */
  expect_rejected("R", "-0.1");
  expect_rejected("R1", "-1");
  expect_rejected("L_over_l", "0");
  expect_rejected("delta", "-1");
  expect_rejected("rtol", "0");
  expect_rejected("rtol", "0.5");
  expect_rejected("max_steps", "1.5");
  expect_rejected("max_steps", "0");
  expect_rejected("aero", "quadratic");
  expect_rejected("method", "rk4");
  expect_rejected("model", "medium");
  expect_rejected("model", "");
  expect_rejected("model", "Large");
  expect_rejected("rates", "printed");
  expect_rejected("stab_roll", "minus");
  expect_rejected("singular_tol", "0");
  expect_rejected("singular_tol", "1");
  /* the range is in the message */
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag diag;
  assert_int_equal(cylstab_params_set(&p, "mass", "0", &diag),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "> 0"));
  /* a choice names the accepted values */
  assert_int_equal(cylstab_params_set(&p, "model", "medium", &diag),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "accepted: small, large"));
  /* unknown key */
  assert_int_equal(cylstab_params_set(&p, "deltaa", "1", &diag),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "deltaa"));
}

static void set_should_accept_good_values(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag diag;
  assert_int_equal(cylstab_params_set(&p, "delta", " 120 ", &diag), 0);
  assert_true(p.delta == 120.0);
  assert_int_equal(cylstab_params_set(&p, "mu", "-0.5", &diag), 0);
  assert_true(p.mu == -0.5);
  assert_int_equal(cylstab_params_set(&p, "mys", "0", &diag), 0);
  assert_int_equal(cylstab_params_set(&p, "aero", "printed", &diag), 0);
  assert_int_equal(p.aero, CYLSTAB_AERO_PRINTED);
  assert_int_equal(cylstab_params_set(&p, "method", "bdf", &diag), 0);
  assert_int_equal(p.method, CYLSTAB_METHOD_BDF);
  assert_int_equal(cylstab_params_set(&p, "max_steps", "5000", &diag), 0);
  assert_true(p.max_steps == 5000);
  assert_int_equal(cylstab_params_set(&p, "rtol", "1e-10", &diag), 0);
  assert_true(p.rtol == 1e-10);
  assert_int_equal(p.model, CYLSTAB_MODEL_SMALL);
  assert_int_equal(cylstab_params_set(&p, "model", " large ", &diag), 0);
  assert_int_equal(p.model, CYLSTAB_MODEL_LARGE);
  assert_int_equal(cylstab_params_set(&p, "model", "small", &diag), 0);
  assert_int_equal(p.model, CYLSTAB_MODEL_SMALL);
  assert_int_equal(cylstab_params_set(&p, "rates", "rotation", &diag), 0);
  assert_int_equal(p.rates, CYLSTAB_RATES_ROTATION);
  assert_int_equal(cylstab_params_set(&p, "stab_roll", "derived", &diag), 0);
  assert_int_equal(p.stab_roll, CYLSTAB_STAB_ROLL_DERIVED);
}

/* What `--par KEY` may vary: the real-valued keys, R, R1 and L_over_l
 * included; not the speed (nu is the axis every such computation already
 * has), not a table or method name, not an integer setting, not an unknown
 * key; each refusal says which of these it is. */
static void check_numeric_should_accept_real_keys_only(void **state) {
  (void)state;
  const char *good[] = {"delta", "mu",       "Jy",   "mass",      "R",
                        "R1",    "L_over_l", "rtol", "settle_tol"};
  for (size_t i = 0; i < sizeof good / sizeof good[0]; i++)
    assert_int_equal(cylstab_params_check_numeric(good[i], NULL), CYLSTAB_OK);
  struct {
    const char *key, *says;
  } bad[] = {{"nu", "flow speed"},
             {"velocity", "flow speed"},
             {"aero", "table"},
             {"method", "method"},
             {"model", "one of: small, large"},
             {"max_steps", "integer"},
             {"map_max_rows", "integer"},
             {"deltaa", "unknown"},
             {"", "required"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cylstab_diag diag;
    cylstab_diag_clear(&diag);
    assert_int_equal(cylstab_params_check_numeric(bad[i].key, &diag),
                     CYLSTAB_ERR_INPUT);
    if (strstr(diag.message, bad[i].says) == NULL)
      print_error("%s: '%s' lacks '%s'\n", bad[i].key, diag.message,
                  bad[i].says);
    assert_non_null(strstr(diag.message, bad[i].says));
  }
}

/* set_number stores the double itself (no text in between), checks the
 * key's range, leaves p as it was on a refusal, and makes a derived group
 * given; get_number reads back what the model uses. */
static void set_number_should_set_given_values_in_range(void **state) {
  (void)state;
  cylstab_params p, before;
  cylstab_params_default(&p);
  cylstab_diag diag;
  const double v = 0.1 + 0.2; /* not a short decimal */
  assert_int_equal(cylstab_params_set_number(&p, "Jy", v, &diag), CYLSTAB_OK);
  assert_true(p.Jy == v);
  double got = 0.0;
  assert_int_equal(cylstab_params_get_number(&p, "Jy", &got, &diag),
                   CYLSTAB_OK);
  assert_true(got == v);
  /* R1 derived until set, then given */
  cylstab_derived d;
  assert_int_equal(cylstab_params_derive(&p, &d, NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_params_get_number(&p, "R1", &got, &diag),
                   CYLSTAB_OK);
  assert_true(got == d.R1);
  assert_int_equal(cylstab_params_set_number(&p, "R1", 0.3, &diag), CYLSTAB_OK);
  assert_int_equal(cylstab_params_derive(&p, &d, NULL), CYLSTAB_OK);
  assert_true(d.R1_given && d.R1 == 0.3);
  assert_int_equal(cylstab_params_get_number(&p, "R1", &got, &diag),
                   CYLSTAB_OK);
  assert_true(got == 0.3);
  /* refusals leave p as it was */
  before = p;
  assert_int_equal(cylstab_params_set_number(&p, "Jy", 0.0, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "Jy"));
  assert_non_null(strstr(diag.message, "> 0"));
  assert_int_equal(cylstab_params_set_number(&p, "delta", NAN, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_params_set_number(&p, "delta", INFINITY, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_params_set_number(&p, "nu", 2.0, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "flow speed"));
  assert_int_equal(cylstab_params_set_number(&p, "max_steps", 10.0, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_true(same_params(&p, &before));
  assert_int_equal(cylstab_params_get_number(&p, "aero", &got, &diag),
                   CYLSTAB_ERR_INPUT);
}

/* `--set delta=120` names no section. */
static void assign_should_take_key_equals_value(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag diag;
  assert_int_equal(cylstab_params_assign(&p, "delta=120", &diag), 0);
  assert_true(p.delta == 120.0);
  assert_int_equal(cylstab_params_assign(&p, "mass = 3", &diag), 0);
  assert_true(p.mass == 3.0);
  assert_int_equal(cylstab_params_assign(&p, "delta", &diag),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "delta"));
  assert_int_equal(cylstab_params_assign(&p, "=3", &diag), CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_params_assign(&p, "damping.delta=3", &diag),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_params_assign(&p, "l=0", &diag), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "l"));
  assert_true(p.l == 1.06);
}

/* Every value survives format -> set unchanged (the numbers round-trip). */
static void format_should_round_trip(void **state) {
  (void)state;
  cylstab_params p, q;
  cylstab_params_default(&p);
  p.delta = 1.0 / 3.0;
  p.R1 = 0.1 + 0.2;
  p.aero = CYLSTAB_AERO_LINEAR;
  p.method = CYLSTAB_METHOD_BDF;
  p.model = CYLSTAB_MODEL_LARGE;
  p.rates = CYLSTAB_RATES_ROTATION;
  p.stab_roll = CYLSTAB_STAB_ROLL_DERIVED;
  cylstab_params_default(&q);
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    char buf[64];
    cylstab_params_format(&p, i, buf, sizeof buf);
    assert_int_equal(
        cylstab_params_set(&q, cylstab_params_info(i)->key, buf, NULL), 0);
  }
  assert_true(memcmp(&p.delta, &q.delta, sizeof p.delta) == 0);
  assert_true(q.R1 == p.R1 && isnan(q.R) && q.aero == p.aero);
  assert_true(q.method == p.method && q.model == p.model);
  assert_true(q.rates == p.rates && q.stab_roll == p.stab_roll);
  assert_true(same_params(&p, &q));
}

static char tmpdir[64];

static const char *write_file(const char *name, const char *text) {
  static char path[128];
  snprintf(path, sizeof path, "%s/%s", tmpdir, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  return path;
}

static int setup_dir(void **state) {
  (void)state;
  snprintf(tmpdir, sizeof tmpdir, "/tmp/cylstab-test-params-XXXXXX");
  return mkdtemp(tmpdir) == NULL ? -1 : 0;
}

static int remove_dir(void **state) {
  (void)state;
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  return system(cmd) == 0 ? 0 : -1;
}

static void load_should_read_sections_and_keys(void **state) {
  (void)state;
  const char *path = write_file("good.ini", "# a comment\n"
                                            "; another\n"
                                            "[body]\n"
                                            "l = 1.5\n"
                                            "mass=3\n"
                                            "[damping]\n"
                                            "delta = 120\n"
                                            "[aero]\n"
                                            "aero = printed\n"
                                            "[similarity]\n"
                                            "R =\n"
                                            "R1 = 0.4\n"
                                            "[derived]\n"
                                            "R = 5\n"
                                            "whatever = 1\n"
                                            "[speed]\n"
                                            "nu = 2\n");
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  int st = cylstab_params_load(&p, path, &diag);
  if (st != 0)
    fail_msg("%s", diag.message);
  assert_true(p.l == 1.5 && p.mass == 3.0 && p.delta == 120.0);
  assert_int_equal(p.aero, CYLSTAB_AERO_PRINTED);
  assert_true(isnan(p.R) && p.R1 == 0.4);
  /* keys before any section header are accepted too */
  path = write_file("nosection.ini", "delta = 99\n");
  assert_int_equal(cylstab_params_load(&p, path, &diag), 0);
  assert_true(p.delta == 99.0);
}

/* Errors name the file, the line and the key; p is unchanged. */
static void expect_load_error(const char *text, const char *line,
                              const char *word) {
  const char *path = write_file("bad.ini", text);
  cylstab_params p, before;
  cylstab_params_default(&p);
  before = p;
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  assert_int_equal(cylstab_params_load(&p, path, &diag), CYLSTAB_ERR_INPUT);
  char want[200];
  snprintf(want, sizeof want, "%s:%s:", path, line);
  if (strstr(diag.message, want) == NULL ||
      (word != NULL && strstr(diag.message, word) == NULL))
    fail_msg("expected '%s' and '%s' in: %s", want, word ? word : "",
             diag.message);
  assert_null(strchr(diag.message, '\n'));
  assert_true(same_params(&p, &before));
}

static void load_should_report_bad_files(void **state) {
  (void)state;
  expect_load_error("[body]\nl = 1\nfoo = 2\n", "3", "foo");
  expect_load_error("[damping]\ndelta = x\n", "2", "delta");
  expect_load_error("[damping]\ndelta = nan\n", "2", "delta");
  expect_load_error("[body]\nJy = -1\n", "2", "Jy");
  expect_load_error("[body]\nl = 0\n", "2", "l");
  /* the right key in the wrong section */
  expect_load_error("[body]\ndelta = 100\n", "2", "delta");
  expect_load_error("[solver]\nl = 1\n", "2", "[body]");
  /* a line that is neither a section nor key = value */
  expect_load_error("[body]\nl = 1\njunk line\n", "3", NULL);
  expect_load_error("[body\nl = 1\n", "1", NULL);
  /* the first error in file order, whatever its kind */
  expect_load_error("[body]\njunk\n[damping]\ndelta = x\n", "2", NULL);
  expect_load_error("[damping]\ndelta = x\njunk\n", "2", "delta");
  /* a key given twice, or an indented continuation line (libinih's
   * multi-line values), is refused rather than the last value winning */
  expect_load_error("[damping]\ndelta = 90\ndelta = 91\n", "3", "twice");
  expect_load_error("[damping]\ndelta = 90\n  91\n", "3", "delta");
  /* unreadable: missing file, a directory */
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag diag;
  char missing[128];
  snprintf(missing, sizeof missing, "%s/none.ini", tmpdir);
  assert_int_equal(cylstab_params_load(&p, missing, &diag), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, missing));
  assert_int_equal(cylstab_params_load(&p, tmpdir, &diag), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, tmpdir));
}

/* Lines are read whole (libinih's own fgets cuts them at 199 bytes): the
 * tail of a long comment is not a live key, line numbers after a long
 * line are the file's, a long key line and a NUL byte are refused (the
 * old reader read 'mass = 5\0x' as 5), and so are /dev/zero and a file
 * past CYLSTAB_PARAMS_MAX_BYTES, at once. */
static void load_should_read_whole_lines(void **state) {
  (void)state;
  char text[4096];
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag diag;
  /* a 222-byte comment whose tail reads "mass = 50" */
  snprintf(text, sizeof text, "[body]\n# a long comment %0182dmass = 50\n", 0);
  const char *path = write_file("comment.ini", text);
  assert_int_equal(cylstab_params_load(&p, path, &diag), CYLSTAB_OK);
  assert_true(p.mass == 2.0);
  /* the error after a long comment is on the file's line 3 */
  snprintf(text, sizeof text, "[body]\n# %0400d\nmass = abc\n", 0);
  expect_load_error(text, "3", "mass");
  /* a key line past the reader's buffer: refused, not cut */
  snprintf(text, sizeof text, "[body]\nl = 1\nmass = 2.%0250d\n", 0);
  expect_load_error(text, "3", "longer than");
  /* a NUL byte, on the line it is on */
  path = write_file("nul.ini", "");
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  fwrite("[body]\nl = 1\nmass = 5\0x\n", 1, 24, f);
  fclose(f);
  cylstab_params_default(&p);
  assert_int_equal(cylstab_params_load(&p, path, &diag), CYLSTAB_ERR_INPUT);
  if (strstr(diag.message, ":3: a NUL byte") == NULL)
    fail_msg("%s", diag.message);
  assert_true(p.mass == 2.0);
  /* /dev/zero: the first byte */
  assert_int_equal(cylstab_params_load(&p, "/dev/zero", &diag),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "/dev/zero:1: a NUL byte"));
  /* past the size bound (comments, so only the size can refuse it) */
  path = write_file("huge.ini", "");
  f = fopen(path, "w");
  assert_non_null(f);
  for (size_t n = 0; n <= CYLSTAB_PARAMS_MAX_BYTES; n += 10)
    fputs("# comment\n", f);
  fclose(f);
  assert_int_equal(cylstab_params_load(&p, path, &diag), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "longer than"));
  /* Windows line ends and a byte order mark still read */
  path = write_file("crlf.ini", "\xEF\xBB\xBF[body]\r\nmass = 3\r\n");
  assert_int_equal(cylstab_params_load(&p, path, &diag), CYLSTAB_OK);
  assert_true(p.mass == 3.0);
}

/* Derived groups are checked like given keys, naming the inputs they come
 * from: D = 1e200 gave R = inf (params printed it, exit 0; stability said
 * "non-finite matrix entry 7"; equilibria found "0 distinct equilibria",
 * exit 0), l = 1e-300 gives R1 = 0 by underflow. A given R = 0 (the van
 * der Pol limit) stays accepted. */
static void validate_should_check_derived_groups(void **state) {
  (void)state;
  const struct {
    const char *set[4], *want;
  } bad[] = {
      {{"D=1e200"}, "R = rho s l/(2 m) = inf from rho, D, l, mass"},
      {{"l=1e-300"}, "R1 = rho s L l^2/(2 Jy) = 0 from rho, D, L, l, Jy"},
      {{"mass=1e-300", "D=1e10"}, "R = rho s l/(2 m) = inf"},
      {{"Jy=1e-300", "L=1e10"}, "R1 = rho s L l^2/(2 Jy) = inf"},
      {{"R=0.02", "R1=0.25", "g=1e-300", "l=1e300"},
       "w0 = sqrt(g/l) = 0 from g, l"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cylstab_params p;
    cylstab_params_default(&p);
    for (size_t k = 0; k < 4 && bad[i].set[k] != NULL; k++)
      assert_int_equal(cylstab_params_assign(&p, bad[i].set[k], NULL),
                       CYLSTAB_OK);
    cylstab_diag d;
    cylstab_diag_clear(&d);
    assert_int_equal(cylstab_params_validate(&p, &d), CYLSTAB_ERR_INPUT);
    if (strstr(d.message, bad[i].want) == NULL ||
        strstr(d.message, "must be finite and > 0") == NULL)
      fail_msg("%s: %s", bad[i].set[0], d.message);
    cylstab_derived dv;
    assert_int_equal(cylstab_params_derive(&p, &dv, NULL), CYLSTAB_ERR_INPUT);
  }
  /* given similarity numbers win over the inputs they replace */
  cylstab_params p;
  cylstab_params_default(&p);
  assert_int_equal(cylstab_params_assign(&p, "R=0", NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_params_validate(&p, NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_params_assign(&p, "D=1e200", NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_params_assign(&p, "R1=0.25", NULL), CYLSTAB_OK);
  /* s itself is inf: still refused (it is reported by `params`) */
  assert_int_equal(cylstab_params_validate(&p, NULL), CYLSTAB_ERR_INPUT);
  /* continuation steps below the corrector's accuracy */
  cylstab_params_default(&p);
  assert_int_equal(cylstab_params_assign(&p, "cont_ds=1e-300", NULL),
                   CYLSTAB_OK);
  assert_int_equal(cylstab_params_assign(&p, "cont_ds_min=1e-300", NULL),
                   CYLSTAB_OK);
  cylstab_diag d;
  assert_int_equal(cylstab_params_validate(&p, &d), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(d.message, "newton_tol"));
}

/* Numbers are whole and finite; names are whole: trailing junk after a
 * name ("piecewise junk", "bdf xyz") was accepted as the name, a
 * subnormal 1e-320 was refused as "not a finite number" (it is finite,
 * and read as the nearest double: the tool's own CSV holds such values);
 * a nonzero number that underflows to 0 is refused. */
static void values_should_be_read_whole(void **state) {
  (void)state;
  double v;
  const char *why;
  assert_int_equal(cylstab_parse_number("2.5", &v, &why), 0);
  assert_true(v == 2.5);
  assert_int_equal(cylstab_parse_number("0", &v, &why), 0);
  assert_int_equal(cylstab_parse_number("2.2250738585072014e-308", &v, &why),
                   0);
  assert_int_equal(cylstab_parse_number("1e-320", &v, &why), 0);
  assert_true(v == 1e-320);
  assert_int_equal(cylstab_parse_number("-5e-324", &v, &why), 0);
  assert_true(v < 0.0 && v > -DBL_MIN);
  const struct {
    const char *text, *why;
  } bad[] = {{"", "empty"},
             {"1e-400", "underflows to 0"},
             {"1e999", "out of the range"},
             {"-1e999", "out of the range"},
             {"nan", "nan"},
             {"inf", "inf"},
             {"1x", "not a number"},
             {" 1", "not a number"},
             {"1 ", "not a number"},
             {"0x", "not a number"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    assert_int_equal(cylstab_parse_number(bad[i].text, &v, &why), -1);
    if (strstr(why, bad[i].why) == NULL)
      fail_msg("'%s': %s", bad[i].text, why);
  }
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag d;
  const char *sets[] = {"aero=piecewise junk", "method=bdf xyz",
                        "aero=", "mass=1e-400", "delta=8 8"};
  for (size_t i = 0; i < sizeof sets / sizeof sets[0]; i++)
    if (cylstab_params_assign(&p, sets[i], &d) != CYLSTAB_ERR_INPUT)
      fail_msg("accepted: %s", sets[i]);
  assert_int_equal(cylstab_params_assign(&p, "aero =  linear ", &d),
                   CYLSTAB_OK);
  assert_int_equal(p.aero, CYLSTAB_AERO_LINEAR);
  assert_int_equal(cylstab_params_assign(&p, "method= bdf", &d), CYLSTAB_OK);
  assert_int_equal(p.method, CYLSTAB_METHOD_BDF);
  assert_int_equal(cylstab_params_assign(&p, "mass = 3 ", &d), CYLSTAB_OK);
  assert_true(p.mass == 3.0);
}

static void validate_should_check_key_pairs(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag diag;
  p.valid_angle = 2.0;
  assert_int_equal(cylstab_params_validate(&p, &diag), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "valid_angle"));
  cylstab_derived d;
  assert_int_equal(cylstab_params_derive(&p, &d, &diag), CYLSTAB_ERR_INPUT);
  cylstab_params_default(&p);
  p.settle_t_min = p.settle_t_max;
  assert_int_equal(cylstab_params_validate(&p, &diag), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "settle_t_min"));
  /* room for two windows after settle_t_min, no less */
  cylstab_params_default(&p);
  p.settle_t_min = 500.0;
  p.settle_t_max = p.settle_t_min + 2.0 * p.settle_window;
  assert_int_equal(cylstab_params_validate(&p, &diag), CYLSTAB_OK);
  p.settle_t_max = nextafter(p.settle_t_max, 0.0);
  assert_int_equal(cylstab_params_validate(&p, &diag), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "settle_t_max"));
  cylstab_params_default(&p);
  p.cont_ds = 1.0;
  assert_int_equal(cylstab_params_validate(&p, &diag), CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "cont_ds"));
}

/* v = nu sqrt(g l), Re = v D / nu_air, Sh = 1 / (2 pi nu); nu <= 0
 * rejected (the model is singular at nu = 0). */
static void speed_should_convert_and_reject_non_positive(void **state) {
  (void)state;
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_speed s;
  cylstab_diag diag;
  assert_int_equal(cylstab_params_speed(&p, 2.28, 0.0, &s, &diag), 0);
  double vs = sqrt(9.81 * 1.06);
  assert_true(fabs(s.velocity - 2.28 * vs) < 1e-14);
  assert_true(fabs(s.Re - 2.28 * vs * 0.25 / 1.5e-5) < 1e-8);
  assert_true(fabs(s.Sh - 1.0 / (2.0 * PI * 2.28)) < 1e-16);
  assert_int_equal(cylstab_params_speed(&p, 0.0, 7.1, &s, &diag), 0);
  assert_true(fabs(s.nu - 7.1 / vs) < 1e-15);
  assert_true(fabs(s.velocity - 7.1) < 1e-14);
  assert_int_equal(cylstab_params_speed(&p, 0.0, 0.0, &s, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(diag.message, "nu"));
  assert_int_equal(cylstab_params_speed(&p, -1.0, 0.0, &s, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_params_speed(&p, 0.0, -3.0, &s, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_params_speed(&p, NAN, NAN, &s, &diag),
                   CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_params_speed(&p, INFINITY, 0.0, &s, &diag),
                   CYLSTAB_ERR_INPUT);
  /* below CYLSTAB_NU_MIN (1e-320 gave Sh = inf and was accepted) */
  assert_int_equal(cylstab_params_speed(&p, CYLSTAB_NU_MIN, 0.0, &s, &diag), 0);
  const double tiny[] = {0.99 * CYLSTAB_NU_MIN, 1e-160, 1e-320};
  for (int i = 0; i < 3; i++) {
    assert_int_equal(cylstab_params_speed(&p, tiny[i], 0.0, &s, &diag),
                     CYLSTAB_ERR_INPUT);
    assert_non_null(strstr(diag.message, "nu >= 0.0001"));
  }
  assert_int_equal(cylstab_params_speed(&p, 0.0, 1e-4, &s, &diag),
                   CYLSTAB_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(defaults_should_be_the_model_md_values),
      cmocka_unit_test(derive_should_give_the_similarity_numbers),
      cmocka_unit_test(given_similarity_numbers_should_override),
      cmocka_unit_test(keys_should_be_unique_with_known_sections),
      cmocka_unit_test(set_should_reject_bad_values),
      cmocka_unit_test(set_should_accept_good_values),
      cmocka_unit_test(assign_should_take_key_equals_value),
      cmocka_unit_test(check_numeric_should_accept_real_keys_only),
      cmocka_unit_test(set_number_should_set_given_values_in_range),
      cmocka_unit_test(format_should_round_trip),
      cmocka_unit_test(load_should_read_sections_and_keys),
      cmocka_unit_test(load_should_report_bad_files),
      cmocka_unit_test(load_should_read_whole_lines),
      cmocka_unit_test(validate_should_check_derived_groups),
      cmocka_unit_test(values_should_be_read_whole),
      cmocka_unit_test(validate_should_check_key_pairs),
      cmocka_unit_test(speed_should_convert_and_reject_non_positive),
  };
  return cmocka_run_group_tests(tests, setup_dir, remove_dir);
}
