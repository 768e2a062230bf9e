/* The parameter `model = small|large` through the tool: an unknown value is
 * refused by every verb with exit 2, naming the key and the accepted
 * values, no file written; model = small (the default, spelled out or not)
 * gives exactly the output of the tool before the large model existed
 * (rows recorded from that build); on model = large a map and a
 * continuation run to completion on short ranges, and a motion that
 * reaches the singularity of the large model's coordinates is reported,
 * not continued; a gyroscope record is analysed with the kinematics of the
 * selected model. */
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
  static char text[1 << 16], first[1 << 16];
  char path[512];
  support_tmp_path(path, sizeof path, "small.csv");
  for (int k = 0; k < 3; k++) {
    assert_int_equal(run("map --nu 2.2:2.3:0.05 --out %s %s", path, sets[k]),
                     0);
    read_file(path, text, sizeof text);
    assert_string_equal(strchr(text, '\n') + 1, MAP_ROWS);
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
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
