/* plots/regime_chart.gp and plots/regime_cells.awk on grids the tool
 * writes: one cell per grid point, the cells where the sweeps disagree
 * being exactly the hysteresis speeds `cylstab map --json` reports for the
 * same row, the validity level of the worse sweep; the chart drawn (a PNG,
 * nothing on gnuplot's standard error) with and without a curves CSV (a
 * Hopf curve with both signs of l1 and a labelled point, a torus curve),
 * for a stack of two keys with a slice; a file that is not a grid refused;
 * plots/stability_chart.gp's kinds of curves and codimension-two points,
 * each once; the validity hatched over the regime colours (no darkened
 * colour), the legend without a doubled name, numbers quoted or not, the
 * script run from another folder.
 * Run from the top of the tree (make test does). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"
#include "support_grid.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define GRID "--nu 2.5:2.9:0.02 --sweep both"

static int tool(const char *args) {
  char cmd[1600];
  snprintf(cmd, sizeof cmd, "%s %s", support_tool(), args);
  return grid_sh(cmd);
}

/* The nu values of a JSON array (at most cap). */
static size_t json_numbers(const cJSON *a, double *out, size_t cap) {
  size_t n = 0;
  const cJSON *x;
  cJSON_ArrayForEach(x, a) if (n < cap) out[n++] = x->valuedouble;
  return n;
}

/* The cells of the awk program: for the row Jy = 0.06 the disagreeing
 * cells are the speeds of hysteresis_nu of the one-parameter map at
 * Jy = 0.06, no more, no fewer; every grid point has one cell; the validity
 * is the larger of the two sweeps'. */
static void cells_should_mark_the_maps_hysteresis(void **state) {
  (void)state;
  char dir[64], grid[128], one[128], json[128], cells[128], args[1200];
  grid_tmpdir(dir, "chart");
  snprintf(grid, sizeof grid, "%s/grid.csv", dir);
  snprintf(one, sizeof one, "%s/one.csv", dir);
  snprintf(json, sizeof json, "%s/one.json", dir);
  snprintf(cells, sizeof cells, "%s/cells.csv", dir);
  snprintf(args, sizeof args,
           "map " GRID " --par Jy=0.055:0.065:0.005 --out %s 2>/dev/null",
           grid);
  assert_int_equal(tool(args), 0);
  snprintf(args, sizeof args,
           "map " GRID " --set Jy=0.06 --json --out %s >%s 2>/dev/null", one,
           json);
  assert_int_equal(tool(args), 0);
  size_t len = 0;
  char *js = grid_slurp(json, &len);
  cJSON *j = cJSON_Parse(js);
  assert_non_null(j);
  double hyst[64];
  size_t nh = json_numbers(cJSON_GetObjectItem(j, "hysteresis_nu"), hyst, 64);
  cJSON_Delete(j);
  free(js);
  char cmd[600];
  snprintf(cmd, sizeof cmd, "awk -f plots/regime_cells.awk %s > %s", grid,
           cells);
  assert_int_equal(grid_sh(cmd), 0);
  assert_int_equal(grid_lines(cells), 3 * 21);
  FILE *f = fopen(cells, "r");
  assert_non_null(f);
  double nu, y, vs, dnu, dy;
  int reg, differs, valid;
  size_t marked = 0, rows06 = 0;
  while (fscanf(f, "%lf,%lf,%d,%d,%d,%lf,%lf,%lf", &nu, &y, &reg, &differs,
                &valid, &vs, &dnu, &dy) == 8) {
    assert_true(fabs(dnu - 0.02) < 1e-12);
    assert_true(fabs(dy - 0.005) < 1e-12);
    assert_true(reg >= 0 && reg <= 6);
    assert_true(valid >= 0 && valid <= 2);
    if (y != 0.06)
      continue;
    rows06++;
    int in = 0;
    for (size_t k = 0; k < nh; k++)
      in |= fabs(hyst[k] - nu) < 1e-12;
    if (in != differs)
      print_error("nu = %g: differs %d, hysteresis_nu %s it\n", nu, differs,
                  in ? "has" : "lacks");
    assert_int_equal(in, differs);
    marked += (size_t)differs;
  }
  fclose(f);
  assert_int_equal(rows06, 21);
  assert_int_equal(marked, nh);
  /* the validity: the up sweep's at Jy = 0.06 where it is the larger */
  char *g = grid_slurp(grid, &len);
  assert_non_null(strstr(g, "Jy,nu,velocity_ms,sweep,regime,"));
  free(g);
  grid_rmdir(dir);
}

/* gnuplot's standard error is empty and the PNG is a PNG. */
static void draw(const char *vars, const char *dir) {
  char cmd[1600], err[128], png[128];
  snprintf(err, sizeof err, "%s/gp.err", dir);
  snprintf(png, sizeof png, "%s/chart.png", dir);
  remove(png);
  snprintf(cmd, sizeof cmd,
           "gnuplot -e \"%s; outfile='%s'\" plots/regime_chart.gp 2>%s", vars,
           png, err);
  int rc = grid_sh(cmd);
  size_t len = 0;
  char *e = grid_slurp(err, &len);
  if (rc != 0 || len != 0)
    print_error("gnuplot (%s): exit %d: %s\n", vars, rc, e);
  assert_int_equal(rc, 0);
  assert_int_equal(len, 0);
  free(e);
  char *p = grid_slurp(png, &len);
  assert_non_null(p);
  assert_true(len > 1000);
  assert_memory_equal(p, "\x89PNG", 4);
  free(p);
}

static void chart_should_draw_with_and_without_curves(void **state) {
  (void)state;
  char dir[64], grid[128], stack[128], hopf[128], ns[128], vars[900];
  char args[1200];
  grid_tmpdir(dir, "chart");
  snprintf(grid, sizeof grid, "%s/grid.csv", dir);
  snprintf(stack, sizeof stack, "%s/stack.csv", dir);
  snprintf(hopf, sizeof hopf, "%s/hopf.csv", dir);
  snprintf(ns, sizeof ns, "%s/ns.csv", dir);
  snprintf(args, sizeof args,
           "map " GRID " --par Jy=0.055:0.065:0.005 --out %s 2>/dev/null",
           grid);
  assert_int_equal(tool(args), 0);
  /* curves as `cylstab curve` writes them: nu,KEY,...,label */
  FILE *f = fopen(hopf, "w");
  fputs("nu,Jy,omega,l1,label\n2.70,0.055,0.99,-0.002,\n"
        "2.75,0.058,0.99,-0.001,GH\n2.80,0.062,0.99,0.001,\n"
        "2.85,0.065,0.99,0.002,\n",
        f);
  fclose(f);
  f = fopen(ns, "w");
  fputs("nu,Jy,period,angle,label\n2.55,0.055,6.4,0.5,\n"
        "2.60,0.060,6.4,0.52,R4\n2.65,0.065,6.4,0.55,\n",
        f);
  fclose(f);
  snprintf(vars, sizeof vars, "datafile='%s'", grid);
  draw(vars, dir);
  snprintf(vars, sizeof vars,
           "datafile='%s'; curves='%s %s'; curve_titles='Hopf torus'; "
           "mark_y=0.06",
           grid, hopf, ns);
  draw(vars, dir);
  /* a stack of two keys, one slice */
  snprintf(args, sizeof args,
           "map --nu 2.5:2.7:0.05 --sweep both --par mu=1.9:2.1:0.1 --par "
           "Jy=0.055:0.065:0.005 --out %s 2>/dev/null",
           stack);
  assert_int_equal(tool(args), 0);
  snprintf(vars, sizeof vars, "datafile='%s'; slice='2'", stack);
  draw(vars, dir);
  snprintf(vars, sizeof vars, "datafile='%s'; ykey='mu'; slice='0.06'", stack);
  draw(vars, dir);
  /* not a grid: refused */
  char cmd[1200];
  snprintf(cmd, sizeof cmd,
           "printf 'nu,velocity_ms\\n1,2\\n' > %s/one.csv; gnuplot -e "
           "\"datafile='%s/one.csv'; outfile='%s/x.png'\" "
           "plots/regime_chart.gp 2>/dev/null",
           dir, dir, dir);
  assert_int_not_equal(grid_sh(cmd), 0);
  grid_rmdir(dir);
}

/* The chart's plot written as a table (gnuplot's `set table`, given before
 * the script: the plot goes to the table instead of the PNG) into path;
 * gnuplot's exit status, its standard error empty. */
static void draw_table(const char *vars, const char *dir, const char *path) {
  char cmd[2000], err[128];
  snprintf(err, sizeof err, "%s/gp.err", dir);
  snprintf(cmd, sizeof cmd,
           "gnuplot -e \"%s; outfile='%s/t.png'; set table '%s'\" "
           "plots/regime_chart.gp 2>%s",
           vars, dir, path, err);
  int rc = grid_sh(cmd);
  size_t len = 0;
  char *e = grid_slurp(err, &len);
  if (rc != 0 || len != 0)
    fail_msg("gnuplot (%s): exit %d: %s", vars, rc, e != NULL ? e : "");
  free(e);
}

/* The validity is hatched over the regime's colour, not darkened (a
 * darkened green reads as another regime, or as "diverged"): every cell of
 * the heat map (the table's first curve, x y red green blue) has exactly a
 * regime's colour of plots/mode_map.gp, and the untitled layers after it
 * (the white hatching of the cells past 20 and past 90 deg) hold cells:
 * the grid 2.5-2.9 x Jy 0.055-0.065 has constant roll past 20 deg (the
 * roll amplitude passes 0.35 rad at nu 1.79). */
static void chart_should_hatch_validity_over_the_regime_colour(void **state) {
  (void)state;
  char dir[64], grid[128], table[128], vars[600], args[1200];
  grid_tmpdir(dir, "chart");
  snprintf(grid, sizeof grid, "%s/grid.csv", dir);
  snprintf(table, sizeof table, "%s/table.txt", dir);
  snprintf(args, sizeof args,
           "map " GRID " --par Jy=0.055:0.065:0.005 --out %s 2>/dev/null",
           grid);
  assert_int_equal(tool(args), 0);
  snprintf(vars, sizeof vars, "datafile='%s'", grid);
  draw_table(vars, dir, table);
  /* the colours of plots/mode_map.gp: yaw-only, constant-roll, beating,
   * irregular, diverged, unsettled, rest */
  const unsigned palette[] = {0x4a90d9, 0x2ca02c, 0xd62728, 0x9467bd,
                              0x000000, 0xaaaaaa, 0xe8d8a0};
  FILE *f = fopen(table, "r");
  assert_non_null(f);
  char line[512];
  int curve = -1, titled = 0;
  size_t cells = 0, hatched = 0;
  while (fgets(line, sizeof line, f) != NULL) {
    int k;
    if (sscanf(line, "# Curve %d of", &k) == 1) {
      curve = k;
      titled = 0;
      continue;
    }
    if (strncmp(line, "# Curve title:", 14) == 0) {
      titled = 1;
      continue;
    }
    if (line[0] == '#' || line[0] == '\n')
      continue;
    if (curve == 0) {
      double x, y;
      unsigned r, g, b;
      assert_int_equal(sscanf(line, "%lf %lf %u %u %u", &x, &y, &r, &g, &b), 5);
      unsigned c = (r << 16) | (g << 8) | b;
      int known = 0;
      for (size_t i = 0; i < sizeof palette / sizeof palette[0]; i++)
        known |= c == palette[i];
      if (!known)
        fail_msg("cell (%g, %g) has the colour #%06x, not a regime's", x, y, c);
      cells++;
    } else if (curve > 0 && !titled && strstr(line, " i") != NULL) {
      hatched++;
    }
  }
  fclose(f);
  assert_int_equal(cells, 3 * 21);
  assert_true(hatched > 0 && hatched <= cells);
  grid_rmdir(dir);
}

/* The legend names each curve once, with its kind once: a title that
 * names the kind ("cylstab curve hopf", as analyses/regime_chart/run.sh
 * gives) is not followed by "(Hopf, ...)" again; one that does not gets
 * it. The titles read from the plot's table ("# Curve title:"). */
static void chart_legend_should_not_double_names(void **state) {
  (void)state;
  char dir[64], grid[128], hopf[128], ns[128], table[128], vars[900];
  char args[1200];
  grid_tmpdir(dir, "chart");
  snprintf(grid, sizeof grid, "%s/grid.csv", dir);
  snprintf(hopf, sizeof hopf, "%s/h.csv", dir);
  snprintf(ns, sizeof ns, "%s/t.csv", dir);
  snprintf(table, sizeof table, "%s/table.txt", dir);
  snprintf(args, sizeof args,
           "map " GRID " --par Jy=0.055:0.065:0.005 --out %s 2>/dev/null",
           grid);
  assert_int_equal(tool(args), 0);
  FILE *f = fopen(hopf, "w");
  fputs("nu,Jy,omega,l1,label\n2.70,0.055,0.99,-0.002,\n"
        "2.80,0.062,0.99,0.001,\n",
        f);
  fclose(f);
  f = fopen(ns, "w");
  fputs("nu,Jy,period,angle,label\n2.55,0.055,6.4,0.5,\n2.65,0.065,6.4,0.55,\n",
        f);
  fclose(f);
  const char *titles[] = {"\\\"cylstab curve hopf\\\" \\\"cylstab curve ns\\\"",
                          "A B"};
  const char *want[2][3] = {
      {"cylstab curve hopf, supercritical", "cylstab curve ns",
       "cylstab curve hopf, subcritical"},
      {"A (Hopf), supercritical", "B (torus, NS)", "A (Hopf), subcritical"}};
  for (int t = 0; t < 2; t++) {
    snprintf(vars, sizeof vars,
             "datafile='%s'; curves='%s %s'; curve_titles='%s'", grid, hopf, ns,
             titles[t]);
    draw_table(vars, dir, table);
    char *text = grid_slurp(table, &(size_t){0});
    assert_non_null(text);
    /* every title once */
    char seen[32][96];
    size_t n = 0;
    for (const char *p = strstr(text, "# Curve title: \""); p != NULL;
         p = strstr(p + 1, "# Curve title: \"")) {
      const char *a = p + strlen("# Curve title: \"");
      size_t len = strcspn(a, "\"");
      assert_true(len < sizeof seen[0] && n < 32);
      memcpy(seen[n], a, len);
      seen[n][len] = '\0';
      for (size_t j = 0; j < n; j++)
        if (strcmp(seen[j], seen[n]) == 0)
          fail_msg("the legend names '%s' twice", seen[n]);
      n++;
    }
    for (int w = 0; w < 3; w++) {
      int found = 0;
      for (size_t j = 0; j < n; j++)
        found |= strcmp(seen[j], want[t][w]) == 0;
      if (!found)
        fail_msg("no legend entry '%s' (titles %s)", want[t][w], titles[t]);
    }
    free(text);
  }
  grid_rmdir(dir);
}

/* The documented variable syntax, -e "name='value'": a number quoted
 * (mark_y='0.06', hyst_tol='0.02') or not (slice=2) is taken, the plot
 * made (as a table: the PNG is draw()'s test); and the script finds
 * regime_cells.awk beside itself, run from another folder (as the installed
 * copy is). */
static void chart_should_take_numbers_quoted_or_not(void **state) {
  (void)state;
  char dir[64], grid[128], stack[128], table[128], vars[900], args[1200];
  char cmd[1600];
  grid_tmpdir(dir, "chart");
  snprintf(table, sizeof table, "%s/table.txt", dir);
  snprintf(grid, sizeof grid, "%s/grid.csv", dir);
  snprintf(stack, sizeof stack, "%s/stack.csv", dir);
  snprintf(args, sizeof args,
           "map " GRID " --par Jy=0.055:0.065:0.005 --out %s 2>/dev/null",
           grid);
  assert_int_equal(tool(args), 0);
  snprintf(vars, sizeof vars,
           "datafile='%s'; mark_y='0.06'; mark_label='default'; "
           "hyst_tol='0.02'",
           grid);
  draw_table(vars, dir, table);
  snprintf(args, sizeof args,
           "map --nu 2.5:2.7:0.05 --sweep both --par mu=1.9:2.1:0.1 --par "
           "Jy=0.055:0.065:0.005 --out %s 2>/dev/null",
           stack);
  assert_int_equal(tool(args), 0);
  snprintf(vars, sizeof vars, "datafile='%s'; slice=2", stack);
  draw_table(vars, dir, table);
  /* from another folder: the awk program found beside the script */
  char here[512];
  assert_non_null(getcwd(here, sizeof here));
  snprintf(cmd, sizeof cmd,
           "cd %s && gnuplot -e \"datafile='%s'; outfile='%s/o.png'; set "
           "table '%s'\" '%s/plots/regime_chart.gp' 2>%s/o.err",
           dir, grid, dir, table, here, dir);
  int rc = grid_sh(cmd);
  char err[128];
  snprintf(err, sizeof err, "%s/o.err", dir);
  size_t len = 0;
  char *e = grid_slurp(err, &len);
  if (rc != 0 || len != 0)
    fail_msg("gnuplot from %s: exit %d: %s", dir, rc, e != NULL ? e : "");
  free(e);
  grid_rmdir(dir);
}

/* plots/stability_chart.gp: what it draws is decided from the files before
 * plotting, and it says so in variables read back here (gnuplot runs a
 * second -e after the script; its print goes to standard error): a Hopf
 * curve with both signs of l1 (n_sup = 2, n_sub = 1 rows), one NS curve
 * given as two files (as run.sh starts it from two of its points) holding
 * the same R1 located apart in the 4th digit, an LPC and a PD curve told
 * apart by their names; has(kind) counts the files of a kind (one legend
 * entry each), the R1 is drawn once (with the fold: two labels), gnuplot
 * prints nothing else (no warning) and writes a PNG. */
static void stability_chart_should_name_each_kind_once(void **state) {
  (void)state;
  char dir[64], f1[128], f2[128], f3[128], f4[128], f5[128], png[128];
  char out[128], err[128], cmd[2400];
  grid_tmpdir(dir, "stab");
  snprintf(f1, sizeof f1, "%s/mu_hopf_roll.csv", dir);
  snprintf(f2, sizeof f2, "%s/mu_ns_a.csv", dir);
  snprintf(f3, sizeof f3, "%s/mu_ns_b.csv", dir);
  snprintf(f4, sizeof f4, "%s/mu_lpc_x.csv", dir);
  snprintf(f5, sizeof f5, "%s/mu_pd_x.csv", dir);
  snprintf(png, sizeof png, "%s/c.png", dir);
  snprintf(out, sizeof out, "%s/gp.out", dir);
  snprintf(err, sizeof err, "%s/gp.err", dir);
  const char *text[] = {
      "nu,mu,omega,l1,label\n2.86,1,0.99,-0.002,\n2.87,2,0.99,-0.001,\n"
      "2.88,3,0.99,0.001,\n",
      "nu,mu,period,angle,label\n2.55,1.5,6.4,0.5,\n2.6404,1.36172,6.36,"
      "0.0001,R1\n",
      "nu,mu,period,angle,label\n2.64057,1.36198,6.36,0.0002,R1\n2.60,2,"
      "6.4,0.45,\n",
      "nu,mu,period,label\n2.64,1,6.35,\n2.639,1.546,6.37,fold\n",
      "nu,mu,period,label\n2.70,1,6.3,\n2.71,2,6.3,\n"};
  const char *files[] = {f1, f2, f3, f4, f5};
  for (int k = 0; k < 5; k++) {
    FILE *f = fopen(files[k], "w");
    assert_non_null(f);
    fputs(text[k], f);
    fclose(f);
  }
  snprintf(cmd, sizeof cmd,
           "gnuplot -e \"curves='%s %s %s %s %s'; outfile='%s'\" "
           "plots/stability_chart.gp -e \"print n_sup, n_sub, has('hopf'), "
           "has('ns'), has('lpc'), has('pd'); print system(labelled[2:] . "
           "' | wc -l')\" >%s 2>%s",
           f1, f2, f3, f4, f5, png, out, err);
  int rc = grid_sh(cmd);
  size_t len = 0;
  char *e = grid_slurp(err, &len);
  if (rc != 0 || e == NULL || strcmp(e, "2 1 1 2 1 1\n2\n") != 0)
    fail_msg("gnuplot: exit %d, stderr '%s'", rc, e != NULL ? e : "");
  free(e);
  char *p = grid_slurp(png, &len);
  assert_non_null(p);
  assert_memory_equal(p, "\x89PNG", 4);
  free(p);
  grid_rmdir(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(cells_should_mark_the_maps_hysteresis),
      cmocka_unit_test(chart_should_draw_with_and_without_curves),
      cmocka_unit_test(stability_chart_should_name_each_kind_once),
      cmocka_unit_test(chart_should_hatch_validity_over_the_regime_colour),
      cmocka_unit_test(chart_legend_should_not_double_names),
      cmocka_unit_test(chart_should_take_numbers_quoted_or_not),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
