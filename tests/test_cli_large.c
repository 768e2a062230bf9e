/* The parameter `model = small|large` through the tool: an unknown value is
 * refused by every verb with exit 2, naming the key and the accepted
 * values, no file written; model = small (the default, spelled out or not)
 * gives exactly the output of the tool before the large model existed
 * (rows recorded from that build); on model = large a map and a
 * continuation run to completion on short ranges, and a motion that
 * reaches the singularity of the large model's coordinates is reported,
 * not continued; a gyroscope record is analysed with the kinematics of the
 * selected model; a start in the body's Euler angles (--y0-euler) releases
 * the airless pendulum with its elliptic period, converts with (10)'s own
 * kinematics on system (10), and bad ones are refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static char out_text[1 << 18];
static char err_text[1 << 14];

/* Run `cylstab ARGS`, stdout into out_text, stderr into err_text. */
static int run(const char *fmt, ...) {
  char args[1024], cmd[1200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  snprintf(cmd, sizeof cmd, "%s %s", support_tool(), args);
  char out_path[512], err_path[512];
  return support_run_captured(
      cmd, support_tmp_path(out_path, sizeof out_path, "out"),
      support_tmp_path(err_path, sizeof err_path, "err"), out_text,
      sizeof out_text, err_text, sizeof err_text);
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

static void read_file(const char *path, char *buf, size_t cap) {
  support_slurp(path, buf, cap);
  assert_true(buf[0] != '\0');
}

/* The large model's modelling options: an unknown value is refused with
 * exit 2 naming the key and the accepted values, one line, nothing on
 * standard output; `params` lists both with their defaults. */
static void model_options_should_be_checked_and_listed(void **state) {
  (void)state;
  const char *keys[][2] = {{"stab_rate", "(accepted: wy, psi_dot)"},
                           {"rel_speed", "(accepted: exact, printed)"}};
  for (size_t i = 0; i < 2; i++) {
    int rc =
        run("regime --nu 2.28 --set model=large --set %s=bogus", keys[i][0]);
    assert_int_equal(rc, 2);
    char want[64];
    snprintf(want, sizeof want, "%s: unknown value 'bogus'", keys[i][0]);
    assert_non_null(strstr(err_text, want));
    assert_non_null(strstr(err_text, keys[i][1]));
    assert_int_equal(strchr(err_text, '\n') - err_text + 1,
                     (long)strlen(err_text));
    assert_string_equal(out_text, "");
  }
  assert_int_equal(run("params --set model=large"), 0);
  assert_non_null(strstr(out_text, "stab_rate = wy\n"));
  assert_non_null(strstr(out_text, "rel_speed = exact\n"));
}

/* Every verb that builds a model, with arguments it would otherwise
 * accept, and with an output file where it writes one. */
static void bad_model_should_exit_2_naming_the_key(void **state) {
  (void)state;
  char path[512];
  support_tmp_path(path, sizeof path, "bad.csv");
  const char *verbs[] = {
      "params",
      "simulate --nu 1 --t-end 1 --out %s",
      "map --nu 1:1.1:0.1 --out %s",
      "equilibria --nu 1",
      "stability --nu 1",
      "hopf --nu 1:2",
      "spectrum --nu 1:2:0.5 --out %s",
      "orbit --nu 1",
      "continue --from sim --nu0 1 --nu 0.9:1.1 --out %s",
      "regime --nu 1",
  };
  const char *values[] = {"medium", ""};
  for (size_t i = 0; i < sizeof verbs / sizeof verbs[0]; i++)
    for (size_t k = 0; k < sizeof values / sizeof values[0]; k++) {
      char args[600];
      snprintf(args, sizeof args, verbs[i], path);
      remove(path);
      int rc = run("%s --set 'model=%s'", args, values[k]);
      if (rc != 2)
        print_error("cylstab %s --set model=%s: exit %d\n", args, values[k],
                    rc);
      assert_int_equal(rc, 2);
      assert_non_null(strstr(err_text, "model: unknown value"));
      assert_non_null(strstr(err_text, "(accepted: small, large)"));
      assert_int_equal(strchr(err_text, '\n') - err_text + 1,
                       (long)strlen(err_text)); /* one line */
      assert_string_equal(out_text, "");
      assert_false(exists(path));
    }
  /* the verbs that read a file first: the model is checked all the same,
   * nothing written (fit's --out) */
  char in[512], tgt[512];
  FILE *g = fopen(support_tmp_path(in, sizeof in, "in.csv"), "w");
  assert_non_null(g);
  fputs("t,ax,ay,az,wx,wy,wz\n", g);
  fclose(g);
  g = fopen(support_tmp_path(tgt, sizeof tgt, "target.ini"), "w");
  assert_non_null(g);
  fputs("[free]\nJy = 0.05:0.07\n[observed]\nbeating = 2.4\n", g);
  fclose(g);
  remove(path);
  assert_int_equal(
      run("fit --target %s --out %s --set model=medium", tgt, path), 2);
  assert_non_null(strstr(err_text, "model: unknown value 'medium'"));
  assert_false(exists(path));
  assert_int_equal(run("record %s --nu 2 --set model=medium", in), 2);
  assert_non_null(strstr(err_text, "model: unknown value 'medium'"));
  assert_int_equal(run("compare --record %s --nu 2 --set model=medium", in), 2);
  assert_non_null(strstr(err_text, "model: unknown value 'medium'"));
  assert_int_equal(run("classify --in %s --set model=medium", in), 2);
  assert_non_null(strstr(err_text, "model: unknown value 'medium'"));
  /* the names are matched exactly, whole */
  assert_int_equal(run("equilibria --nu 1 --set model=Large"), 2);
  assert_int_equal(run("equilibria --nu 1 --set model=small,large"), 2);
  /* with --json: the error object on stdout */
  assert_int_equal(run("stability --nu 1 --set model=medium --json"), 2);
  cJSON *j = cJSON_Parse(out_text);
  assert_non_null(j);
  assert_non_null(strstr(cJSON_GetObjectItem(j, "error")->valuestring,
                         "model: unknown value 'medium'"));
  assert_true(cJSON_GetObjectItem(j, "exit")->valuedouble == 2.0);
  cJSON_Delete(j);
  /* and from a parameter file, with its line */
  char ini[512];
  FILE *f = fopen(support_tmp_path(ini, sizeof ini, "bad.ini"), "w");
  assert_non_null(f);
  fputs("[model]\nmodel = tiny\n", f);
  fclose(f);
  assert_int_equal(run("equilibria --nu 1 --params %s", ini), 2);
  assert_non_null(strstr(err_text, "bad.ini:2: model: unknown value 'tiny'"));
}

/* The rows of `map --nu 2.2:2.3:0.05` and `simulate --nu 2.28 --t-end 3
 * --dt-out 1` as the tool printed them before the parameter model existed
 * (main at f37294b, the build of the layered layout). The default, model =
 * small spelled out, and the options at their defaults spelled out (rates =
 * spec, stab_roll = spec) all print exactly these, and a continuation
 * (`continue --from hopf --nu0 2.8 --nu 2.7:2.9`) prints the same bytes in
 * the three spellings. (A change elsewhere meant to move system (10)'s
 * numbers, in RK4 or CVODE, moves these rows too: record them again from
 * that build. The continuation's rows moved at 1e-14 with a later change of
 * the Newton solver's residual check, which is why they are compared
 * between spellings only.) */
static const char *const MAP_ROWS =
    "2.2,7.094309268702628,up,constant-roll,0.7848006038969099,"
    "0.3191947124977891,2.0884243327138996e-06,0.9630134485917639,"
    "0.9630128880535167,1,0.7848006048814603,0.7848006048814603,"
    "0.7847973268947478,nan,1200,1602.4,\n"
    "2.25,7.2555435702640505,up,constant-roll,0.8506030905581605,"
    "0.31777706065807976,2.74824717034267e-06,0.9652620348707988,"
    "0.9652627693553784,1,0.8506031155642503,0.8506031155642503,"
    "0.8505984402369987,nan,300,501.20000000000005,\n"
    "2.3,7.416777871825474,up,constant-roll,0.9200140550206901,"
    "0.31582255798279646,2.7628204142497144e-06,0.9674300264219428,"
    "0.967428133413389,1,0.9200140564308602,0.92001405361052,"
    "0.9200089700710218,nan,200,305.3,\n";
static const char *const SIM_ROWS =
    "0,0,0,0,0,0.01,0,0,0,0.004531208931905591,0\n"
    "1,-0.03512061333209132,-0.06351818076397224,0.0011833680593037043,"
    "0.0013685014938928308,-0.004039818344225417,-0.021105661197203026,"
    "0.3287141723984166,0.0048252440293435825,-0.06708762043491112,"
    "-0.19321680103034863\n"
    "2,-0.10612797928232963,-0.0664530256013248,0.00039465915521547356,"
    "-0.0033594645949884144,-0.011773154426986085,0.012156057477791339,"
    "0.6574283447968332,-0.0074837632090343055,0.029944543428328082,"
    "-0.20227739098010833\n"
    "3,-0.14758262764892646,-0.010090435852671425,-0.003447656595967907,"
    "-0.0022661565084824502,0.011982719145577464,0.021982791211080707,"
    "0.9861425171952498,-0.007155962322784935,0.07550953665230284,"
    "-0.030619901282586483\n";
/* The rows as printed since the velocity column is written to 15
 * significant digits (3 m/s was 3.000000000000001: nu = v / sqrt(g l)
 * times sqrt(g l)): each row of rows with its second field v replaced by
 * the shortest text of the double nearest its %.15g text. */
static void velocity_at_15_digits(const char *rows, char *out, size_t cap) {
  size_t pos = 0;
  for (const char *p = rows; *p != '\0';) {
    const char *c1 = strchr(p, ',');
    assert_non_null(c1);
    const char *c2 = strchr(c1 + 1, ',');
    assert_non_null(c2);
    const char *nl = strchr(p, '\n');
    assert_non_null(nl);
    char v15[40], txt[40];
    snprintf(v15, sizeof v15, "%.15g", strtod(c1 + 1, NULL));
    double v = strtod(v15, NULL);
    for (int prec = 15; prec <= 17; prec++) {
      snprintf(txt, sizeof txt, "%.*g", prec, v);
      if (strtod(txt, NULL) == v)
        break;
    }
    int n = snprintf(out + pos, cap - pos, "%.*s%s%.*s", (int)(c1 + 1 - p), p,
                     txt, (int)(nl + 1 - c2), c2);
    assert_true(n > 0 && (size_t)n < cap - pos);
    pos += (size_t)n;
    p = nl + 1;
  }
}

/* The n-th line (0 = the header) of text into buf. */
static const char *line_of(const char *text, int n, char *buf, size_t cap) {
  const char *p = text;
  for (int i = 0; i < n && p != NULL; i++) {
    p = strchr(p, '\n');
    if (p != NULL)
      p++;
  }
  assert_non_null(p);
  size_t len = strcspn(p, "\n");
  assert_true(len < cap);
  memcpy(buf, p, len);
  buf[len] = '\0';
  return buf;
}

static void
model_small_should_print_what_the_tool_printed_before(void **state) {
  (void)state;
  const char *all_spec =
      "--set model=small --set rates=spec --set stab_roll=spec";
  const char *sets[3] = {"", "--set model=small", all_spec};
  static char text[1 << 16], first[1 << 16], map_rows[1 << 12];
  velocity_at_15_digits(MAP_ROWS, map_rows, sizeof map_rows);
  char path[512];
  support_tmp_path(path, sizeof path, "small.csv");
  for (int k = 0; k < 3; k++) {
    assert_int_equal(run("map --nu 2.2:2.3:0.05 --out %s %s", path, sets[k]),
                     0);
    read_file(path, text, sizeof text);
    assert_string_equal(strchr(text, '\n') + 1, map_rows);
    assert_int_equal(run("simulate --nu 2.28 --t-end 3 --dt-out 1 --out %s %s",
                         path, sets[k]),
                     0);
    read_file(path, text, sizeof text);
    assert_string_equal(strchr(text, '\n') + 1, SIM_ROWS);
    assert_int_equal(
        run("continue --from hopf --nu0 2.8 --nu 2.7:2.9 --out %s %s", path,
            sets[k]),
        0);
    read_file(path, text, sizeof text);
    if (k == 0)
      memcpy(first, text, sizeof first);
    else
      assert_string_equal(text, first);
  }
  assert_non_null(strstr(first, ",H,")); /* it ends on the Hopf point */
}

/* Field k (0-based) of a CSV line. */
static const char *field(const char *line, int k, char *buf, size_t cap) {
  const char *p = line;
  for (int i = 0; i < k && p != NULL; i++) {
    p = strchr(p, ',');
    if (p != NULL)
      p++;
  }
  assert_non_null(p);
  size_t n = strcspn(p, ",\n");
  assert_true(n < cap);
  memcpy(buf, p, n);
  buf[n] = '\0';
  return buf;
}

/* model = large: a map over 2.2:2.3:0.05 runs to completion, every row a
 * settled verdict with a roll in the pendulum band (roll_freq 0.8-1.25)
 * and validity below 2 (no angle past pi/2; the small-angle level does not
 * apply to this model), none diverged; the rows differ from (10)'s. A
 * continuation from the large model's roll Hopf point (nu = 2.9547, found
 * by hopf on the same model) runs over 2.85:2.96 and ends on it. */
static void map_and_continue_should_run_on_the_large_model(void **state) {
  (void)state;
  static char text[1 << 16];
  char path[512], line[2048], b[64];
  support_tmp_path(path, sizeof path, "large.csv");
  assert_int_equal(
      run("map --nu 2.2:2.3:0.05 --set model=large --out %s", path), 0);
  read_file(path, text, sizeof text);
  assert_string_not_equal(strchr(text, '\n') + 1, MAP_ROWS);
  for (int r = 1; r <= 3; r++) {
    line_of(text, r, line, sizeof line);
    const char *regime = field(line, 3, b, sizeof b);
    assert_true(strcmp(regime, "constant-roll") == 0 ||
                strcmp(regime, "beating") == 0);
    double roll_freq = atof(field(line, 8, b, sizeof b));
    assert_true(roll_freq > 0.8 && roll_freq < 1.25);
    assert_int_equal(atoi(field(line, 9, b, sizeof b)), 0);
    assert_string_equal(field(line, 16, b, sizeof b), "");
  }
  assert_int_equal(run("hopf --nu 2.8:3.1 --set model=large --json"), 0);
  cJSON *h = cJSON_Parse(out_text);
  assert_non_null(h);
  assert_int_equal(cJSON_GetArraySize(h), 1);
  double nu_h =
      cJSON_GetObjectItem(cJSON_GetArrayItem(h, 0), "nu")->valuedouble;
  cJSON_Delete(h);
  assert_true(fabs(nu_h - 2.9547) < 1e-3);
  assert_int_equal(run("continue --from hopf --nu0 2.9 --nu 2.85:2.96 --set "
                       "model=large --out %s --json",
                       path),
                   0);
  cJSON *j = cJSON_Parse(out_text);
  assert_non_null(j);
  assert_true(cJSON_GetObjectItem(j, "rows")->valuedouble >= 3);
  const cJSON *sp = cJSON_GetObjectItem(j, "special_points");
  int n_h = 0;
  for (int i = 0; i < cJSON_GetArraySize(sp); i++) {
    const cJSON *o = cJSON_GetArrayItem(sp, i);
    if (strcmp(cJSON_GetObjectItem(o, "type")->valuestring, "H") == 0) {
      assert_true(fabs(cJSON_GetObjectItem(o, "nu")->valuedouble - nu_h) <
                  1e-9);
      n_h++;
    }
  }
  assert_int_equal(n_h, 1);
  const cJSON *ends = cJSON_GetObjectItem(j, "ends");
  for (int i = 0; i < cJSON_GetArraySize(ends); i++)
    assert_true(
        cJSON_IsTrue(cJSON_GetObjectItem(cJSON_GetArrayItem(ends, i), "ok")));
  cJSON_Delete(j);
}

/* Without air a pitch swing started at theta' = 2.1 goes over the top and
 * reaches the singularity of the Euler angles at theta = pi/2: simulate
 * stops there (exit 0, the file ends there) and says so on stderr and in
 * the JSON ("singular": true); the last row is past cos theta = 0.01. */
static void simulate_should_stop_at_the_coordinate_singularity(void **state) {
  (void)state;
  char path[512];
  support_tmp_path(path, sizeof path, "over.csv");
  assert_int_equal(run("simulate --nu 1 --set model=large --set R=0 --set "
                       "R1=0 --y0 0,2.1,0,0,0,0 --t-end 10 --out %s --json",
                       path),
                   0);
  assert_non_null(strstr(err_text, "singularity of the large model's "
                                   "coordinates (cos theta below "
                                   "singular_tol"));
  cJSON *j = cJSON_Parse(out_text);
  assert_non_null(j);
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(j, "diverged")));
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(j, "singular")));
  double th =
      cJSON_GetObjectItem(cJSON_GetObjectItem(j, "final_state"), "theta")
          ->valuedouble;
  assert_true(cos(th) < 0.01);
  double tau = cJSON_GetObjectItem(j, "tau_end")->valuedouble;
  assert_true(tau > 0.5 && tau < 2.0); /* pi/2 is reached in ~0.84 tau */
  cJSON_Delete(j);
  /* (10) has no such singularity: the same start runs to the end */
  assert_int_equal(run("simulate --nu 1 --set R=0 --set R1=0 --y0 "
                       "0,2.1,0,0,0,0 --t-end 10 --out %s --json",
                       path),
                   0);
  j = cJSON_Parse(out_text);
  assert_non_null(j);
  assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "diverged")));
  assert_null(cJSON_GetObjectItem(j, "singular"));
  cJSON_Delete(j);
}

/* equilibria and stability on model = large: the search (Newton on the
 * large model from (10)'s start relations) finds the trivial equilibrium
 * at the closed-form pitch tan theta0 = -R nu^2 cxa(0) (to 1e-12; with the
 * default R = 0.0156098 and cxa(0) = 0.962 at nu = 2, theta0 = -0.059994,
 * (10)'s -0.060066), and the eigenvalue labelled yaw at nu = 2.28 is the
 * large model's, Re 0.0790 (docs/large-angle-model.md section 8), not
 * (10)'s 0.1569. */
static void equilibria_and_stability_should_use_the_large_model(void **state) {
  (void)state;
  assert_int_equal(run("equilibria --nu 2 --set model=large --json"), 0);
  cJSON *j = cJSON_Parse(out_text);
  assert_non_null(j);
  const cJSON *eq = cJSON_GetObjectItem(j, "equilibria");
  int trivial = 0;
  const double R =
      1.2 * 3.14159265358979323846 * 0.25 * 0.25 / 4.0 * 1.06 / (2.0 * 2.0);
  for (int i = 0; i < cJSON_GetArraySize(eq); i++) {
    const cJSON *e = cJSON_GetArrayItem(eq, i);
    if (!cJSON_IsTrue(cJSON_GetObjectItem(e, "trivial")))
      continue;
    double th = cJSON_GetObjectItem(e, "theta")->valuedouble;
    assert_true(fabs(th - atan(-R * 4.0 * 0.962)) < 1e-12);
    trivial++;
  }
  assert_int_equal(trivial, 1);
  cJSON_Delete(j);
  for (int k = 0; k < 2; k++) {
    assert_int_equal(
        run("stability --nu 2.28 --json%s", k ? " --set model=large" : ""), 0);
    j = cJSON_Parse(out_text);
    assert_non_null(j);
    const cJSON *ev = cJSON_GetObjectItem(j, "eigenvalues");
    double yaw_re = NAN;
    for (int i = 0; i < cJSON_GetArraySize(ev); i++) {
      const cJSON *e = cJSON_GetArrayItem(ev, i);
      if (strcmp(cJSON_GetObjectItem(e, "mode")->valuestring, "yaw") == 0 &&
          cJSON_GetObjectItem(e, "im")->valuedouble > 0.0)
        yaw_re = cJSON_GetObjectItem(e, "re")->valuedouble;
    }
    cJSON_Delete(j);
    assert_true(fabs(yaw_re - (k ? 0.07902 : 0.15688)) < 1e-4);
  }
}

/* A gyroscope record of the large model (simulate --format gy521, no
 * noise, no bias, not quantized, 8000 read-outs = 136 s) analysed by
 * `record` with the kinematics of the model it came from: with --set
 * model=large (the rotation rates and the exact flow angle of eq. (6)) the
 * roll and yaw amplitudes come out within 1 % and 10 % of the settled
 * motion `regime` reports for the large model at nu = 2.0 (measured 0.4 %
 * and 4.9 %: the inversion takes theta' = 0, which the large model's pitch
 * does not quite keep); with system (10)'s kinematics (the default) the
 * same record gives a roll 17 % low and a yaw 41 % high. */
static double json_num(const char *key) {
  cJSON *j = cJSON_Parse(out_text);
  assert_non_null(j);
  const cJSON *v = cJSON_GetObjectItem(j, key);
  assert_true(cJSON_IsNumber(v));
  double x = v->valuedouble;
  cJSON_Delete(j);
  return x;
}

static void record_should_invert_the_kinematics_of_the_model(void **state) {
  (void)state;
  char rec[512];
  support_tmp_path(rec, sizeof rec, "large.gy521");
  assert_int_equal(run("simulate --format gy521 --nu 2 --set model=large "
                       "--samples 8000 --noise 0 --no-quantize --bias 0 "
                       "--out %s",
                       rec),
                   0);
  assert_int_equal(run("regime --nu 2 --set model=large --json"), 0);
  double roll = json_num("roll_amp"), yaw = json_num("yaw_amp");
  assert_int_equal(run("record %s --nu 2 --set model=large --json", rec), 0);
  double rl = json_num("roll_amp"), yl = json_num("yaw_amp");
  assert_int_equal(run("record %s --nu 2 --json", rec), 0);
  double rs = json_num("roll_amp"), ys = json_num("yaw_amp");
  print_message("model roll %.4f yaw %.4f; record as large %.4f %.4f, as "
                "(10) %.4f %.4f\n",
                roll, yaw, rl, yl, rs, ys);
  assert_true(fabs(rl - roll) < 0.01 * roll);
  assert_true(fabs(yl - yaw) < 0.10 * yaw);
  assert_true(fabs(rs - roll) > 0.10 * roll); /* the check tells them apart */
}

/* fit evaluates the model the parameter set selects: beating at nu = 2.4
 * is inside the large model's band (2.27-2.86 with the defaults; its warm
 * up sweep on the fit's grid beats at 2.36-2.64, unsettled at 2.32-2.34)
 * and below (10)'s (2.55-2.63, constant roll at 2.4). With Jy free in a
 * narrow range around its default (0.059-0.061; (10)'s band moves by 0.021
 * in nu per 0.001 kg m^2, analyses/regime_chart; 2.4 is 0.15 below it and
 * 0.06 above the large model's unsettled island), two evaluations: model =
 * large reproduces the observation, the default does not and says it saw
 * constant-roll; the best set written by --out keeps model = large, so
 * --params reads back the model that was fitted. Cost 0.35 s of CPU (the
 * large model's sweep up to 2.4). */
static void fit_should_evaluate_the_selected_model(void **state) {
  (void)state;
  char t[512], o[512];
  support_tmp_path(t, sizeof t, "fit_target.ini");
  support_tmp_path(o, sizeof o, "fit_best.ini");
  FILE *f = fopen(t, "w");
  assert_non_null(f);
  fputs("[free]\nJy = 0.059:0.061\n[observed]\nbeating = 2.4\n"
        "[fit]\nsweep = up\n",
        f);
  fclose(f);
  const char *models[2] = {"small", "large"};
  for (int k = 0; k < 2; k++) {
    remove(o);
    assert_int_equal(run("fit --target %s --set model=%s --max-evals 2 "
                         "--no-profiles --json --out %s",
                         t, models[k], o),
                     0);
    cJSON *j = cJSON_Parse(out_text);
    assert_non_null(j);
    const cJSON *obs =
        cJSON_GetArrayItem(cJSON_GetObjectItem(j, "observations"), 0);
    const char *got = cJSON_GetObjectItem(obs, "got")->valuestring;
    print_message("model = %s: beating at 2.4 -> %s\n", models[k], got);
    if (k == 1) {
      assert_true(cJSON_IsTrue(cJSON_GetObjectItem(j, "reproduced")));
      assert_string_equal(got, "beating");
    } else {
      assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "reproduced")));
      assert_string_equal(got, "constant-roll");
    }
    cJSON_Delete(j);
    assert_int_equal(run("params --params %s --json", o), 0);
    j = cJSON_Parse(out_text);
    assert_non_null(j);
    char *text = cJSON_PrintUnformatted(j);
    char want[64];
    snprintf(want, sizeof want, "\"model\":\"%s\"", models[k]);
    assert_non_null(strstr(text, want));
    free(text);
    cJSON_Delete(j);
  }
}

/* ---- starts in the body's angles (--y0-euler) ------------------------- */

/* A CSV written by simulate, parsed by its header. */
#define SIM_MAX_ROWS 4096
#define SIM_MAX_COLS 16
typedef struct sim_csv {
  char names[SIM_MAX_COLS][16];
  int n_cols;
  size_t n;
  double v[SIM_MAX_COLS][SIM_MAX_ROWS];
} sim_csv;

static void sim_csv_read(const char *path, sim_csv *c) {
  static char text[1 << 21];
  read_file(path, text, sizeof text);
  char *save = NULL, *line = strtok_r(text, "\n", &save);
  assert_non_null(line);
  c->n_cols = 0;
  for (char *f = line; f != NULL && c->n_cols < SIM_MAX_COLS;) {
    char *comma = strchr(f, ',');
    size_t len = comma != NULL ? (size_t)(comma - f) : strlen(f);
    assert_true(len < sizeof c->names[0]);
    memcpy(c->names[c->n_cols], f, len);
    c->names[c->n_cols++][len] = '\0';
    f = comma != NULL ? comma + 1 : NULL;
  }
  c->n = 0;
  while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
    assert_true(c->n < SIM_MAX_ROWS);
    char *p = line;
    for (int k = 0; k < c->n_cols; k++) {
      char *end;
      c->v[k][c->n] = strtod(p, &end);
      assert_true(end != p);
      p = *end == ',' ? end + 1 : end;
    }
    c->n++;
  }
}

static const double *sim_col(const sim_csv *c, const char *name) {
  for (int k = 0; k < c->n_cols; k++)
    if (strcmp(c->names[k], name) == 0)
      return c->v[k];
  fail_msg("no column %s", name);
  return NULL;
}

/* K(k) = pi / (2 AGM(1, k')) (Abramowitz & Stegun 17.6); 8 rounds of the
 * quadratically converging AGM are far more than double precision needs. */
static double ellip_k(double k) {
  double a = 1.0, b = sqrt(1.0 - k * k);
  for (int i = 0; i < 8; i++) {
    double an = 0.5 * (a + b);
    b = sqrt(a * b);
    a = an;
  }
  return 3.14159265358979323846 / (2.0 * a);
}

/* The times of the downward zero crossings of gamma: in each bracketing
 * output interval, the root of the cubic Hermite interpolant of gamma and
 * gamma' (both in the file) by bisection. */
static size_t down_crossings(const sim_csv *c, double *t, size_t max) {
  const double *tau = sim_col(c, "tau"), *g = sim_col(c, "gamma"),
               *dg = sim_col(c, "dgamma");
  size_t n = 0;
  for (size_t i = 0; i + 1 < c->n && n < max; i++) {
    if (!(g[i] > 0.0 && g[i + 1] <= 0.0))
      continue;
    double h = tau[i + 1] - tau[i], lo = 0.0, hi = 1.0;
    for (int it = 0; it < 60; it++) {
      double m = 0.5 * (lo + hi), m2 = m * m, m3 = m2 * m;
      double v = (2 * m3 - 3 * m2 + 1) * g[i] + (m3 - 2 * m2 + m) * h * dg[i] +
                 (-2 * m3 + 3 * m2) * g[i + 1] + (m3 - m2) * h * dg[i + 1];
      if (v > 0.0)
        lo = m;
      else
        hi = m;
    }
    t[n++] = tau[i] + h * lo;
  }
  return n;
}

/* Without air (R = R1 = 0) the large model released from the Euler angles
 * theta = psi = 0, gamma = gamma0, all rates zero (--y0-euler) is the
 * plane pendulum gamma'' = -sin gamma: wy stays 0 (Jy wy' = 0 without an
 * aerodynamic moment), theta and psi stay 0, and the period is
 * 4 K(sin(gamma0/2)) in tau. The conversion's beta'(0) is sin(gamma0)/nu
 * (beta' = -eps' = -gamma''/nu at rest, gamma'' = -sin gamma0). Error
 * budget of the period: CVODE at rtol = 1e-12, atol = 1e-14 over two
 * periods, and the crossings from the cubic Hermite interpolant on output
 * steps of 0.01 (error h^4/384 max|gamma''''| ~ 3e-11); measured
 * 2.4e-12 (gamma0 = 1) and 7.4e-12 (gamma0 = 2) against 1e-8. The same
 * numbers as the state (--y0 0,0,gamma0,0,0,0, beta' = 0) are a body
 * spinning in yaw at psi' = -sin(gamma0)/nu, which leaves the plane
 * (|theta| > 0.03) and winds beta past the divergence bound. */
static void y0_euler_should_release_the_airless_pendulum(void **state) {
  (void)state;
  static sim_csv c;
  char path[512];
  support_tmp_path(path, sizeof path, "pendulum.csv");
  const char *common = "simulate --nu 1 --set model=large --set R=0 --set "
                       "R1=0 --set rtol=1e-12 --set atol=1e-14 --t-end 20 "
                       "--dt-out 0.01";
  const double g0s[2] = {1.0, 2.0};
  for (int i = 0; i < 2; i++) {
    double g0 = g0s[i];
    assert_int_equal(
        run("%s --y0-euler 0,0,%.17g,0,0,0 --out %s", common, g0, path), 0);
    sim_csv_read(path, &c);
    assert_true(c.n == 2001);
    assert_true(fabs(sim_col(&c, "dbeta")[0] - sin(g0)) < 1e-15);
    assert_true(sim_col(&c, "beta")[0] == 0.0);
    const double *th = sim_col(&c, "theta"), *ps = sim_col(&c, "psi"),
                 *dps = sim_col(&c, "dpsi");
    double off = 0.0;
    for (size_t r = 0; r < c.n; r++)
      off = fmax(off, fmax(fabs(th[r]), fmax(fabs(ps[r]), fabs(dps[r]))));
    double t[3];
    assert_int_equal(down_crossings(&c, t, 3), 3);
    double per = 0.5 * (t[2] - t[0]), want = 4.0 * ellip_k(sin(0.5 * g0));
    print_message("gamma0 = %g: period %.15f, theory %.15f, error %.2g; "
                  "theta, psi, psi' within %.2g of 0\n",
                  g0, per, want, per - want, off);
    assert_true(fabs(per - want) < 1e-8);
    assert_true(off < 1e-8);
    /* the state with beta' = 0 spins */
    assert_int_equal(run("%s --y0 0,0,%.17g,0,0,0 --out %s", common, g0, path),
                     0);
    sim_csv_read(path, &c);
    assert_true(fabs(sim_col(&c, "dpsi")[0] + sin(g0)) < 1e-15);
    th = sim_col(&c, "theta");
    off = 0.0;
    for (size_t r = 0; r < c.n; r++)
      off = fmax(off, fabs(th[r]));
    assert_true(off > 0.03);
  }
}

/* System (10): its CSV keeps its columns (no psi), and --y0-euler takes
 * psi as (10)'s yaw of eq. (8): beta = psi - gamma'/nu, and the yaw rate
 * psi' = wy/w0 + gamma' sin theta read back from the file's gyroscope
 * column wy (cylstab_model_body_rates) is the one given, here 0 and 0.3
 * (rounding: 1e-14); w0 = tau/t_s of the file. */
static void
y0_euler_should_convert_with_the_kinematics_of_system_10(void **state) {
  (void)state;
  static sim_csv c;
  char path[512];
  support_tmp_path(path, sizeof path, "small_euler.csv");
  const double dps[2] = {0.0, 0.3};
  for (int i = 0; i < 2; i++) {
    assert_int_equal(run("simulate --nu 2.28 --t-end 1 --dt-out 1 --y0-euler "
                         "0.05,-0.1,0.3,0.2,0.1,%g --out %s",
                         dps[i], path),
                     0);
    sim_csv_read(path, &c);
    assert_int_equal(c.n_cols, 11);
    assert_string_equal(c.names[10], "wz");
    double w0 = sim_col(&c, "tau")[1] / sim_col(&c, "t_s")[1];
    assert_true(sim_col(&c, "gamma")[0] == 0.3);
    assert_true(fabs(sim_col(&c, "beta")[0] - (0.1 - 0.2 / 2.28)) < 1e-16);
    double dpsi = sim_col(&c, "wy")[0] / w0 + 0.2 * sin(0.05);
    assert_true(fabs(dpsi - dps[i]) < 1e-14);
  }
}

/* Bad --y0-euler on every verb that takes --y0: the wrong count, a
 * non-finite value, together with --y0, and a start with no state (the
 * large model at rho = 0: nu cos theta + theta' = 0 and gamma' = 0, where
 * the sideslip is undefined): exit 2, the option named, no file. */
static void y0_euler_should_refuse_bad_input_naming_the_option(void **state) {
  (void)state;
  char path[512];
  support_tmp_path(path, sizeof path, "bad_euler.out");
  const char *verbs[4] = {
      "simulate --nu 1 --t-end 1 --out %s",
      "simulate --format gy521 --nu 1 --samples 16 --out %s",
      "continue --from sim --nu0 1 --nu 0.9:1.1 --out %s",
      "orbit --nu 1 --json",
  };
  struct {
    const char *args, *says;
  } bad[4] = {
      {"--y0-euler 0,0,0.1,0,0", "--y0-euler '0,0,0.1,0,0': expected 6"},
      {"--y0-euler 0,0,0.1,0,0,inf", "--y0-euler '0,0,0.1,0,0,inf': number 6"},
      {"--y0 0,0,0,0,0.01,0 --y0-euler 0,0,0,0,0.01,0",
       "--y0 and --y0-euler do not go together"},
      {"--set model=large --y0-euler 0,-1,0,0,0,0",
       "--y0-euler 0,-1,0,0,0,0: no state of the large model"},
  };
  for (int v = 0; v < 4; v++)
    for (int b = 0; b < 4; b++) {
      remove(path);
      char cmd[512];
      snprintf(cmd, sizeof cmd, verbs[v], path);
      assert_int_equal(run("%s %s", cmd, bad[b].args), 2);
      const char *says = bad[b].says;
      if (v == 3 && b == 3) /* orbit names the start in its failure */
        says = "--from sim at nu = 1: --y0-euler: no state of the large "
               "model";
      if (strstr(err_text, says) == NULL)
        fail_msg("%s %s: stderr '%s' lacks '%s'", cmd, bad[b].args, err_text,
                 says);
      assert_false(exists(path));
    }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bad_model_should_exit_2_naming_the_key),
      cmocka_unit_test(model_options_should_be_checked_and_listed),
      cmocka_unit_test(model_small_should_print_what_the_tool_printed_before),
      cmocka_unit_test(map_and_continue_should_run_on_the_large_model),
      cmocka_unit_test(simulate_should_stop_at_the_coordinate_singularity),
      cmocka_unit_test(record_should_invert_the_kinematics_of_the_model),
      cmocka_unit_test(equilibria_and_stability_should_use_the_large_model),
      cmocka_unit_test(fit_should_evaluate_the_selected_model),
      cmocka_unit_test(y0_euler_should_release_the_airless_pendulum),
      cmocka_unit_test(
          y0_euler_should_convert_with_the_kinematics_of_system_10),
      cmocka_unit_test(y0_euler_should_refuse_bad_input_naming_the_option),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
