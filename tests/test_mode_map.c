/* plots/mode_map.gp fits the map it is given: its speed range and grid step
 * from the data (not a fixed 0.5-3.5 at 0.01), the m/s axis from the CSV's
 * velocity_ms / nu, one labelled strip per sweep (and per model, for a CSV
 * whose first column is `model`), the roll axis tall enough for a beating
 * speed's envelope (env_max above every roll_amp), and it draws without a
 * word on standard error on a CSV the tool writes, with --floquet's
 * columns too. What it computed is read back: gnuplot runs a second -e
 * after the script, whose print goes to standard error.
 * Run from the top of the tree (make test does). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"
#include "support_grid.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HEADER                                                                 \
  "nu,velocity_ms,sweep,regime,roll_amp,yaw_amp,mod_depth,yaw_freq,"           \
  "roll_freq,valid,max_angle,env_max,env_min,mod_period,settle_tau,"           \
  "tau_integrated,note\n"

/* A row of a map: velocity 3 nu (sqrt(g l) = 3 m/s), a regime, the roll
 * amplitude and envelope, the validity flag. */
static void row(FILE *f, const char *model, double nu, const char *sweep,
                const char *regime, double roll, double env_min, int valid) {
  if (model != NULL)
    fprintf(f, "%s,", model);
  fprintf(f, "%.17g,%.17g,%s,%s,%g,0.2,0,1,1,%d,%g,%g,%g,nan,100,200,\n", nu,
          3.0 * nu, sweep, regime, roll, valid, roll, roll, env_min);
}

/* gnuplot on datafile with the script, then the print of what, into err;
 * the PNG checked; returns what was printed (malloc'd). */
static char *draw(const char *dir, const char *datafile, const char *vars,
                  const char *what) {
  char cmd[2000], err[128], png[128];
  snprintf(err, sizeof err, "%s/gp.err", dir);
  snprintf(png, sizeof png, "%s/map.png", dir);
  remove(png);
  snprintf(cmd, sizeof cmd,
           "gnuplot -e \"datafile='%s'; outfile='%s'%s\" plots/mode_map.gp "
           "-e \"%s\" 2>%s",
           datafile, png, vars, what, err);
  int rc = grid_sh(cmd);
  size_t len = 0;
  char *e = grid_slurp(err, &len);
  if (rc != 0)
    fail_msg("gnuplot: exit %d: %s", rc, e != NULL ? e : "");
  char *p = grid_slurp(png, &len);
  assert_non_null(p);
  assert_true(len > 1000);
  assert_memory_equal(p, "\x89PNG", 4);
  free(p);
  return e;
}

static void mode_map_should_fit_the_maps_range_and_step(void **state) {
  (void)state;
  char dir[64], csv[128];
  grid_tmpdir(dir, "modemap");
  snprintf(csv, sizeof csv, "%s/map.csv", dir);
  FILE *f = fopen(csv, "w");
  assert_non_null(f);
  fputs(HEADER, f);
  /* nu 1.0, 1.1, ..., 1.4; the beating row at 1.2 with env_max 1.5 */
  for (int s = 0; s < 2; s++)
    for (int k = 0; k < 5; k++) {
      double nu = 1.0 + 0.1 * k;
      const char *sw = s == 0 ? "up" : "down";
      if (k == 2)
        fprintf(f,
                "%.17g,%.17g,%s,beating,1.0,0.2,0.25,1,1,1,1.5,1.5,0.9,40,"
                "100,200,\n",
                nu, 3.0 * nu, sw);
      else
        row(f, NULL, nu, sw, "constant-roll", 1.0, 1.0, k > 2);
    }
  fclose(f);
  char *e = draw(dir, csv, "",
                 "print sprintf('%.12g %.12g %.12g %.12g %.12g %.12g', "
                 "nu_lo, nu_hi, step, ms_per_nu, GPVAL_X_MIN, GPVAL_X_MAX); "
                 "print nstrips, ' ', strip_name(1, 1), ' ', strip_name(1, 2); "
                 "print roll_ymax * data_frac >= 1.5");
  double lo = 0, hi = 0, step = 0, ms = 0, xmin = 0, xmax = 0;
  int nstrips = 0, tall = 0;
  char s1[32] = "", s2[32] = "";
  if (e == NULL ||
      sscanf(e, "%lf %lf %lf %lf %lf %lf %d %31s %31s %d", &lo, &hi, &step, &ms,
             &xmin, &xmax, &nstrips, s1, s2, &tall) != 10)
    fail_msg("gnuplot printed '%s'", e != NULL ? e : "");
  free(e);
  /* the grid: 1.0 to 1.4 in steps of 0.1 (to the rounding of the decimal
   * speeds, 1e-12); each speed a bar of one step, centred on it */
  assert_true(fabs(lo - 1.0) < 1e-12 && fabs(hi - 1.4) < 1e-12);
  assert_true(fabs(step - 0.1) < 1e-12);
  assert_true(fabs(xmin - 0.95) < 1e-9 && fabs(xmax - 1.45) < 1e-9);
  assert_true(fabs(ms - 3.0) < 1e-12); /* velocity_ms = 3 nu */
  assert_int_equal(nstrips, 2);
  assert_string_equal(s1, "up");
  assert_string_equal(s2, "down");
  assert_int_equal(tall, 1); /* the envelope's top fits under the strips */
  grid_rmdir(dir);
}

/* Two models in one file (first column `model`, as the map of both
 * models writes): a strip per model and sweep, named by both, each model's
 * own grid step. */
static void mode_map_should_draw_each_model_of_a_file(void **state) {
  (void)state;
  char dir[64], csv[128];
  grid_tmpdir(dir, "modemap");
  snprintf(csv, sizeof csv, "%s/two.csv", dir);
  FILE *f = fopen(csv, "w");
  assert_non_null(f);
  fputs("model," HEADER, f);
  for (int m = 0; m < 2; m++)
    for (int s = 0; s < 2; s++)
      for (int k = 0; k < (m == 0 ? 5 : 9); k++)
        row(f, m == 0 ? "small" : "large", 1.0 + (m == 0 ? 0.1 : 0.05) * k,
            s == 0 ? "up" : "down", "yaw-only", 0.01, 0.01, 0);
  fclose(f);
  char *e = draw(dir, csv, "",
                 "print sprintf('%d %.12g %.12g ', nstrips, steps[1], "
                 "steps[2]) . strip_name(1, 1) . ',' . strip_name(2, 2)");
  int n = 0;
  double st1 = 0, st2 = 0;
  char names[64] = "";
  if (e == NULL || sscanf(e, "%d %lf %lf %63[^\n]", &n, &st1, &st2, names) != 4)
    fail_msg("gnuplot printed '%s'", e != NULL ? e : "");
  free(e);
  assert_int_equal(n, 4);
  assert_true(fabs(st1 - 0.1) < 1e-12 && fabs(st2 - 0.05) < 1e-12);
  assert_string_equal(names, "small up,large down");
  /* one model of the two, chosen */
  e = draw(dir, csv, "; models='large'",
           "print sprintf('%d ', nstrips) . strip_name(1, 1)");
  assert_non_null(e);
  assert_string_equal(e, "2 up\n");
  free(e);
  grid_rmdir(dir);
}

/* A map the tool writes, with and without --floquet (four more columns
 * before note): drawn, nothing on standard error. */
static void mode_map_should_draw_the_tools_maps(void **state) {
  (void)state;
  char dir[64], csv[128], cmd[600];
  grid_tmpdir(dir, "modemap");
  snprintf(csv, sizeof csv, "%s/map.csv", dir);
  const char *extra[] = {"", " --floquet"};
  for (int k = 0; k < 2; k++) {
    snprintf(cmd, sizeof cmd,
             "%s map --nu 2.5:2.7:0.05 --sweep both%s --out %s 2>/dev/null",
             support_tool(), extra[k], csv);
    assert_int_equal(grid_sh(cmd), 0);
    char *e = draw(dir, csv, "", "print step");
    assert_non_null(e);
    if (fabs(atof(e) - 0.05) > 1e-12)
      fail_msg("gnuplot (map%s) printed '%s'", extra[k], e);
    free(e);
  }
  grid_rmdir(dir);
}

/* make map's figure: the maps of both models joined by mk/join_maps.sh
 * (a first column `model`, one header) and drawn by plots/section4_map.gp
 * without a word on standard error; the grid step and the m/s scale it
 * reads from the data are the map's (0.05; sqrt(g l) = sqrt(9.81 * 1.06)
 * = 3.22469, to the 15 digits velocity_ms is written with). Maps of other
 * headers are refused, exit 2. */
static void section4_map_should_draw_both_models(void **state) {
  (void)state;
  char dir[64], a[128], b[128], csv[128], png[128], err[128], cmd[1400];
  grid_tmpdir(dir, "s4map");
  snprintf(a, sizeof a, "%s/small.csv", dir);
  snprintf(b, sizeof b, "%s/large.csv", dir);
  snprintf(csv, sizeof csv, "%s/map.csv", dir);
  snprintf(png, sizeof png, "%s/map.png", dir);
  snprintf(err, sizeof err, "%s/gp.err", dir);
  const char *models[2] = {"small", "large"};
  const char *paths[2] = {a, b};
  for (int m = 0; m < 2; m++) {
    snprintf(cmd, sizeof cmd,
             "%s map --nu 2.25:2.35:0.05 --sweep both --set model=%s --out %s "
             "2>/dev/null",
             support_tool(), models[m], paths[m]);
    assert_int_equal(grid_sh(cmd), 0);
  }
  snprintf(cmd, sizeof cmd, "sh mk/join_maps.sh small %s large %s > %s", a, b,
           csv);
  assert_int_equal(grid_sh(cmd), 0);
  size_t len = 0;
  char *text = grid_slurp(csv, &len);
  assert_non_null(text);
  int lines = 0, small = 0, large = 0;
  for (const char *p = text; *p != '\0'; p = strchr(p, '\n') + 1) {
    lines++;
    small += strncmp(p, "small,", 6) == 0;
    large += strncmp(p, "large,", 6) == 0;
    if (strchr(p, '\n') == NULL)
      break;
  }
  assert_true(strncmp(text, "model,nu,velocity_ms,sweep,regime,", 34) == 0);
  assert_int_equal(lines, 13); /* a header, 3 speeds x 2 sweeps x 2 models */
  assert_int_equal(small, 6);
  assert_int_equal(large, 6);
  free(text);
  snprintf(cmd, sizeof cmd,
           "gnuplot -e \"datafile='%s'; outfile='%s'\" "
           "plots/section4_map.gp -e \"print sprintf('%%.17g %%.17g', step, "
           "vs)\" 2>%s",
           csv, png, err);
  assert_int_equal(grid_sh(cmd), 0);
  char *e = grid_slurp(err, &len);
  double st = 0, vs = 0;
  if (e == NULL || sscanf(e, "%lf %lf", &st, &vs) != 2 ||
      strchr(e, '\n') != e + len - 1)
    fail_msg("gnuplot printed '%s'", e != NULL ? e : "");
  free(e);
  assert_true(fabs(st - 0.05) < 1e-12);
  assert_true(fabs(vs - sqrt(9.81 * 1.06)) < 1e-12);
  char *p = grid_slurp(png, &len);
  assert_non_null(p);
  assert_memory_equal(p, "\x89PNG", 4);
  free(p);
  /* a map of another header (the joined file itself) is refused */
  snprintf(cmd, sizeof cmd,
           "sh mk/join_maps.sh small %s large %s > /dev/null 2>%s", a, csv,
           err);
  assert_int_equal(grid_sh(cmd), 2);
  grid_rmdir(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(mode_map_should_fit_the_maps_range_and_step),
      cmocka_unit_test(mode_map_should_draw_each_model_of_a_file),
      cmocka_unit_test(mode_map_should_draw_the_tools_maps),
      cmocka_unit_test(section4_map_should_draw_both_models),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
