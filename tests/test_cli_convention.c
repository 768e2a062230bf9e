/* The convention every verb of the tool follows, checked on every verb the
 * tool lists (`cylstab --help`), so that a verb added later is covered:
 *  - with --json a failure is exactly one object {"error", "exit"} on
 *    standard output, "exit" the process's exit code, "error" the message
 *    of the one line on standard error;
 *  - with --json a result is one JSON value, every number in the shortest
 *    form that reads back to the same double;
 *  - every CSV a verb writes reads with a strict CSV reader (Python's csv
 *    module: tests/check_output.py): a header, rows of the header's field
 *    count, numbers that parse and are in the shortest round-trip form,
 *    no comment lines; grid speeds print as written;
 *  - long options are matched exactly, an abbreviation or a typo refused
 *    naming the options meant;
 *  - --velocity ranges give the rows of the --nu ranges they convert to.
 * Run from the top of the tree (make test does); needs python3: the one
 * CYLSTAB_PYTHON names (make test: the system's /usr/bin/python3), else
 * the first python3 on PATH. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include "cylstab/cylinder/params.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char dir[64];
static char out_text[1 << 20], err_text[1 << 14];

/* The van der Pol limit of the model (fast orbits with a known period). */
#define VDP_SETS                                                               \
  "--set aero=linear --set R=0 --set mys=0 --set czs=0 --set L_over_l=0.5 "    \
  "--set R1=2.553 --set mu=2"

/* Run `cylstab ARGS` (ARGS a printf format; "@" in it stands for the test
 * folder); stdout into out_text (and the file DIR/stdout), stderr into
 * err_text. Returns the exit status. */
static int run(const char *fmt, ...) {
  char args[2048], expanded[4096], cmd[4400], out_path[96], err_path[96];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  size_t k = 0;
  for (const char *p = args; *p && k + sizeof dir < sizeof expanded; p++) {
    if (*p == '@') {
      strcpy(expanded + k, dir);
      k += strlen(dir);
    } else
      expanded[k++] = *p;
  }
  expanded[k] = '\0';
  snprintf(cmd, sizeof cmd, "%s %s", support_tool(), expanded);
  snprintf(out_path, sizeof out_path, "%s/stdout", dir);
  snprintf(err_path, sizeof err_path, "%s/stderr", dir);
  int rc = support_run_captured(cmd, out_path, err_path, out_text,
                                sizeof out_text, err_text, sizeof err_text);
  assert_true(rc >= 0);
  return rc;
}

/* The Python interpreter of the strict readers. */
static const char *python(void) {
  const char *p = getenv("CYLSTAB_PYTHON");
  return p != NULL && *p != '\0' ? p : "python3";
}

/* tests/check_output.py MODE FILE...: 0 when the files pass; its complaints
 * printed otherwise. */
static int check(const char *mode, const char *files) {
  char cmd[2048], log[96], text[8192];
  snprintf(log, sizeof log, "%s/check.log", dir);
  snprintf(cmd, sizeof cmd, "%s tests/check_output.py %s %s 2>%s", python(),
           mode, files, log);
  int rc = system(cmd);
  support_slurp(log, text, sizeof text);
  if (rc != 0)
    print_error("check_output.py %s %s:\n%s", mode, files, text);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static int setup_dir(void **state) {
  (void)state;
  snprintf(dir, sizeof dir, "/tmp/cylstab-test-convention-XXXXXX");
  if (mkdtemp(dir) == NULL)
    return -1;
  /* python3 is needed by the strict readers */
  char cmd[300];
  snprintf(cmd, sizeof cmd, "%s -c 'import csv, json' 2>/dev/null", python());
  return system(cmd) == 0 ? 0 : -1;
}

static int remove_dir(void **state) {
  (void)state;
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  return system(cmd) == 0 ? 0 : -1;
}

/* The verbs `cylstab --help` lists, into names (at most cap). */
static size_t list_verbs(char names[][32], size_t cap) {
  assert_int_equal(run("--help"), 0);
  const char *v = strstr(out_text, "verbs:\n");
  assert_non_null(v);
  size_t n = 0;
  for (const char *line = strchr(v, '\n') + 1; *line && n < cap;) {
    if (sscanf(line, " %31s", names[n]) == 1)
      n++;
    const char *nl = strchr(line, '\n');
    if (nl == NULL)
      break;
    line = nl + 1;
  }
  assert_true(n >= 10); /* params ... continue at least */
  return n;
}

/* The last run printed exactly the error object for exit code rc: one
 * JSON object, nothing after it, with exactly the keys error (a non-empty
 * string, the message of the one line "cylstab: VERB: MESSAGE" on stderr)
 * and exit (= rc). */
static void expect_error_object(const char *what, const char *verb, int rc) {
  const char *end = NULL;
  cJSON *j = cJSON_ParseWithOpts(out_text, &end, 0);
  if (j == NULL || !cJSON_IsObject(j))
    fail_msg("%s: stdout is not a JSON object: '%s'", what, out_text);
  if (strspn(end, " \t\r\n") != strlen(end))
    fail_msg("%s: something after the error object: '%s'", what, end);
  const cJSON *e = cJSON_GetObjectItemCaseSensitive(j, "error");
  const cJSON *x = cJSON_GetObjectItemCaseSensitive(j, "exit");
  if (!cJSON_IsString(e) || e->valuestring[0] == '\0' || !cJSON_IsNumber(x) ||
      cJSON_GetArraySize(j) != 2)
    fail_msg("%s: not {\"error\": \"...\", \"exit\": N}: '%s'", what, out_text);
  if ((int)x->valuedouble != rc || x->valuedouble != (double)rc)
    fail_msg("%s: \"exit\": %g but the exit code is %d", what, x->valuedouble,
             rc);
  char line[1200];
  snprintf(line, sizeof line, "cylstab: %s: %s\n", verb, e->valuestring);
  if (strstr(err_text, line) == NULL)
    fail_msg("%s: stderr does not hold the line '%s': '%s'", what, line,
             err_text);
  cJSON_Delete(j);
}

/* Every verb, a bad argument with --json (before and after it), a bad
 * parameter: exit 2 and the error object. Solver failures: exit 1 and the
 * error object, nothing else on stdout (continue writes its CSV first
 * without --json). An unknown verb too. */
static void json_errors_should_be_one_object_on_every_verb(void **state) {
  (void)state;
  char verbs[64][32];
  size_t n = list_verbs(verbs, 64);
  const char *bad[] = {"--json --no-such-option", "--no-such-option --json",
                       "--json --set no_such_key=1", "--json extra-argument",
                       "--json --help=1"};
  for (size_t i = 0; i < n; i++)
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
      char what[128];
      snprintf(what, sizeof what, "%s %s", verbs[i], bad[k]);
      int rc = run("%s %s", verbs[i], bad[k]);
      if (rc != 2)
        fail_msg("%s: exit %d, want 2 (stderr: %s)", what, rc, err_text);
      expect_error_object(what, verbs[i], rc);
    }
  const char *fail[][2] = {
      {"simulate", "simulate --nu 1 --t-end 1 --out @/f.csv --set "
                   "max_steps=1 --json"},
      {"orbit", "orbit --nu 1 --set orbit_window=1 --json"},
      {"continue", "continue --from sim --nu0 1 --nu 0.5:2 --set "
                   "orbit_window=1 --out @/f.csv --json"},
  };
  for (size_t k = 0; k < sizeof fail / sizeof fail[0]; k++) {
    int rc = run("%s", fail[k][1]);
    if (rc != 1)
      fail_msg("%s: exit %d, want 1 (stderr: %s)", fail[k][1], rc, err_text);
    expect_error_object(fail[k][1], fail[k][0], rc);
  }
  /* a CSV on stdout would mix with the object: refused */
  assert_int_equal(run("spectrum --nu 1:2:0.5 --out - --json"), 2);
  expect_error_object("spectrum --out - --json", "spectrum", 2);
  /* not a verb */
  assert_int_equal(run("no-such-verb --json"), 2);
  cJSON *j = cJSON_Parse(out_text);
  assert_non_null(j);
  assert_int_equal(cJSON_GetObjectItem(j, "exit")->valuedouble, 2);
  cJSON_Delete(j);
}

/* A successful --json run of every verb: exit 0, one JSON value with every
 * number in the shortest round-trip form (check_output.py json); a verb
 * that writes a CSV names the file and its row count. A verb the tool
 * lists without a case here fails: add its case. */
static void json_results_should_be_one_value_on_every_verb(void **state) {
  (void)state;
  assert_int_equal(run("simulate --nu 1 --t-end 1500 --out @/long.csv"), 0);
  {
    char tpath[128];
    snprintf(tpath, sizeof tpath, "%s/target.ini", dir);
    FILE *tf = fopen(tpath, "w");
    assert_non_null(tf);
    fputs("[free]\nJy = 0.05:0.07\n[observed]\nconstant-roll = 2.2\n"
          "[fit]\nsweep = up\n",
          tf);
    fclose(tf);
  }
  assert_int_equal(run("simulate --format gy521 --nu 2.28 --samples 800 "
                       "--out @/rec.txt"),
                   0);
  const struct {
    const char *verb, *args, *csv; /* csv: the file it writes, or NULL */
  } cases[] = {
      {"params", "params --velocity 8.1 --json", NULL},
      {"simulate", "simulate --nu 1 --t-end 2 --out @/sim.csv --json",
       "sim.csv"},
      {"classify", "classify --in @/long.csv --json", NULL},
      {"map", "map --nu 2.2:2.3:0.05 --sweep both --out @/map.csv --json",
       "map.csv"},
      {"equilibria", "equilibria --nu 2 --json", NULL},
      {"stability", "stability --nu 2 --json", NULL},
      {"hopf", "hopf --nu 2.7:2.9 --json", NULL},
      {"spectrum", "spectrum --nu 0.5:1:0.1 --out @/spec.csv --json",
       "spec.csv"},
      {"orbit", "orbit --nu 1 --json", NULL},
      {"continue",
       "continue --from sim --nu0 1 --nu 0.9:1.1 --out @/cont.csv --json",
       "cont.csv"},
      {"curve",
       "curve hopf --nu0 2.87 --par mu --range 1.9:2.1 --out @/curve.csv "
       "--json",
       "curve.csv"},
      {"regime", "regime --nu 1 --json", NULL},
      {"record", "record @/rec.txt --nu 2.28 --json", NULL},
      {"compare", "compare --record @/rec.txt --nu 2.28 --json", NULL},
      {"fit",
       "fit --target @/target.ini --max-evals 3 --no-profiles --json "
       "--out @/best.ini",
       NULL},
  };
  const size_t n_cases = sizeof cases / sizeof cases[0];
  char verbs[64][32];
  size_t n = list_verbs(verbs, 64);
  for (size_t i = 0; i < n; i++) {
    size_t c = 0;
    while (c < n_cases && strcmp(cases[c].verb, verbs[i]) != 0)
      c++;
    if (c == n_cases)
      fail_msg("verb '%s' has no --json case in this test: add one", verbs[i]);
  }
  char files[2048] = ""; /* the outputs, checked together at the end */
  for (size_t c = 0; c < n_cases; c++) {
    int rc = run("%s", cases[c].args);
    if (rc != 0)
      fail_msg("%s: exit %d (stderr: %s)", cases[c].args, rc, err_text);
    char file[128];
    snprintf(file, sizeof file, "%s/%s.json", dir, cases[c].verb);
    FILE *jf = fopen(file, "w");
    assert_non_null(jf);
    fputs(out_text, jf);
    fclose(jf);
    size_t len = strlen(files);
    snprintf(files + len, sizeof files - len, " %s", file);
    cJSON *j = cJSON_Parse(out_text);
    assert_non_null(j);
    if (cases[c].csv != NULL) {
      const cJSON *f = cJSON_GetObjectItemCaseSensitive(j, "file");
      const cJSON *r = cJSON_GetObjectItemCaseSensitive(j, "rows");
      assert_true(cJSON_IsString(f) && strstr(f->valuestring, cases[c].csv));
      assert_true(cJSON_IsNumber(r));
      char path[128];
      static char text[1 << 20];
      snprintf(path, sizeof path, "%s/%s", dir, cases[c].csv);
      support_slurp(path, text, sizeof text);
      int lines = 0;
      for (const char *p = text; *p; p++)
        lines += *p == '\n';
      if ((int)r->valuedouble != lines - 1)
        fail_msg("%s: \"rows\": %g, the file has %d rows", cases[c].args,
                 r->valuedouble, lines - 1);
    }
    cJSON_Delete(j);
  }
  assert_int_equal(check("json", files), 0);
}

/* Every CSV the verbs write, read strictly. A verb whose --help says it
 * writes CSV (an --out option, or CSV on standard output) without a case
 * here fails: add its case. */
static void csv_output_should_read_strictly(void **state) {
  (void)state;
  const struct {
    const char *verb, *args, *file;
  } cases[] = {
      {"simulate", "simulate --nu 2.28 --t-end 20 --dt-out 0.1 --out @/a.csv",
       "a.csv"},
      {"map",
       "map --nu 2.2:2.4:0.1 --sweep both --floquet --quiet --out @/b.csv",
       "b.csv"},
      {"spectrum", "spectrum --nu 0.2:4:0.05 --out @/c.csv", "c.csv"},
      {"hopf", "hopf --nu 0.2:4", "d.csv"},         /* CSV on stdout */
      {"equilibria", "equilibria --nu 2", "e.csv"}, /* CSV on stdout */
      {"continue", "continue --from sim --nu0 1 --nu 0.9:1.1 --out @/f.csv",
       "f.csv"},
      {"compare", "compare --record @/rec2.txt --nu 2.28 --rates-out @/g.csv",
       "g.csv"},
      {"curve", "curve hopf --nu0 2.87 --par mu --range 1.9:2.1 --out @/h.csv",
       "h.csv"},
  };
  const size_t n_cases = sizeof cases / sizeof cases[0];
  char verbs[64][32];
  size_t n = list_verbs(verbs, 64);
  for (size_t i = 0; i < n; i++) {
    assert_int_equal(run("%s --help", verbs[i]), 0);
    /* fit's --out is a parameter file (INI), not a CSV */
    int writes =
        (strstr(out_text, "--out") != NULL &&
         strstr(out_text, "as a parameter file for --params") == NULL) ||
        strstr(out_text, "CSV on standard output") != NULL;
    size_t c = 0;
    while (c < n_cases && strcmp(cases[c].verb, verbs[i]) != 0)
      c++;
    if (writes && c == n_cases)
      fail_msg("verb '%s' writes CSV (its --help says so) and has no case "
               "in this test: add one",
               verbs[i]);
  }
  char files[2048] = "";
  assert_int_equal(run("simulate --format gy521 --nu 2.28 --samples 800 "
                       "--out @/rec2.txt"),
                   0);
  for (size_t c = 0; c < n_cases; c++) {
    int rc = run("%s", cases[c].args);
    if (rc != 0)
      fail_msg("%s: exit %d (stderr: %s)", cases[c].args, rc, err_text);
    if (strstr(cases[c].args, "-out") == NULL) { /* the CSV was stdout */
      char path[128];
      snprintf(path, sizeof path, "%s/%s", dir, cases[c].file);
      FILE *f = fopen(path, "w");
      assert_non_null(f);
      fputs(out_text, f);
      fclose(f);
    }
    size_t len = strlen(files);
    snprintf(files + len, sizeof files - len, " %s/%s", dir, cases[c].file);
  }
  assert_int_equal(check("csv", files), 0);
  /* and the checker is not blind: a comment line, a short row, a number
   * with more digits than it needs, an empty number, a JSON NaN and two
   * JSON values are each refused (each file named in its complaints) */
  const char *wrong[][2] = {{"w1.csv", "# a note\nnu,x\n1,2\n"},
                            {"w2.csv", "nu,x\n1,2\n3\n"},
                            {"w3.csv", "nu,x\n1,0.30000000000000001\n"},
                            {"w4.csv", "nu,x\n1,\n"},
                            {"w5.json", "{\"a\": NaN}\n"},
                            {"w6.json", "{\"a\": 1}\n{\"a\": 2}\n"}};
  char wcsv[512] = "", wjson[512] = "";
  for (size_t k = 0; k < sizeof wrong / sizeof wrong[0]; k++) {
    char path[128];
    snprintf(path, sizeof path, "%s/%s", dir, wrong[k][0]);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(wrong[k][1], f);
    fclose(f);
    char *list = strstr(path, ".csv") != NULL ? wcsv : wjson;
    size_t len = strlen(list);
    snprintf(list + len, 512 - len, " %s", path);
  }
  char cmd[1400], log[96], text[8192];
  snprintf(log, sizeof log, "%s/wrong.log", dir);
  snprintf(cmd, sizeof cmd,
           "%s tests/check_output.py csv %s 2>%s; "
           "%s tests/check_output.py json %s 2>>%s",
           python(), wcsv, log, python(), wjson, log);
  assert_int_equal(system(cmd), 256); /* the json check's exit 1 */
  support_slurp(log, text, sizeof text);
  for (size_t k = 0; k < sizeof wrong / sizeof wrong[0]; k++)
    if (strstr(text, wrong[k][0]) == NULL)
      fail_msg("check_output.py passed %s:\n%s", wrong[k][0], wrong[k][1]);
}

/* Grid speeds and output times print as the decimals written: --nu
 * 0.1:1:0.1 gives nu = 0.1, 0.2, ..., 1 (not 0.30000000000000004), and
 * --dt-out 0.1 the times 0, 0.1, ..., 0.5. */
static void grid_values_should_print_as_written(void **state) {
  (void)state;
  assert_int_equal(run("spectrum --nu 0.1:1:0.1 --out -"), 0);
  const char *want[] = {"0.1", "0.2", "0.3", "0.4", "0.5",
                        "0.6", "0.7", "0.8", "0.9", "1"};
  const char *line = strchr(out_text, '\n');
  for (size_t k = 0; k < 10; k++) {
    assert_non_null(line);
    char field[32];
    assert_int_equal(sscanf(line + 1, "%31[^,]", field), 1);
    assert_string_equal(field, want[k]);
    line = strchr(line + 1, '\n');
  }
  assert_int_equal(run("simulate --nu 1 --t-end 0.5 --dt-out 0.1 --out -"), 0);
  const char *times[] = {"0", "0.1", "0.2", "0.3", "0.4", "0.5"};
  line = strchr(out_text, '\n');
  for (size_t k = 0; k < 6; k++) {
    char field[32];
    assert_int_equal(sscanf(line + 1, "%31[^,]", field), 1);
    assert_string_equal(field, times[k]);
    line = strchr(line + 1, '\n');
  }
}

/* Exit 2, one line on stderr holding every word (NULL-terminated list),
 * nothing on stdout. */
static void expect_refused(const char *args, ...) {
  int rc = run("%s", args);
  size_t len = strlen(err_text);
  if (rc != 2 || len == 0 || strchr(err_text, '\n') != err_text + len - 1 ||
      out_text[0] != '\0')
    fail_msg("%s: exit %d, stderr '%s', stdout '%.80s' (want 2, one line, "
             "nothing on stdout)",
             args, rc, err_text, out_text);
  va_list ap;
  va_start(ap, args);
  for (const char *w = va_arg(ap, const char *); w != NULL;
       w = va_arg(ap, const char *))
    if (strstr(err_text, w) == NULL)
      fail_msg("%s: the message does not say '%s': %s", args, w, err_text);
  va_end(ap);
}

/* Long options are matched exactly: getopt_long would take --par for
 * --params (and --nu for --nu0 where --nu did not exist); here an
 * abbreviation or a typo is refused and the options meant are named. The
 * exact names, "--name=value" and a value that starts with '-' work. */
static void long_options_should_match_exactly(void **state) {
  (void)state;
  expect_refused("params --par delta", "--par", "did you mean --params?", NULL);
  expect_refused("params --nu 1 --vel 3", "did you mean --velocity?", NULL);
  expect_refused("params --veloctiy 3", "did you mean --velocity?", NULL);
  expect_refused("simulate --nu 1 --t 1 --out @/x.csv", "--t-end", NULL);
  expect_refused("map --nu 1:2:0.1 --thread 2 --out @/x.csv",
                 "did you mean --threads?", NULL);
  expect_refused("continue --from sim --n 1", "--nu", "--nu0", NULL);
  expect_refused("stability -nu 2", "did you mean --nu?", NULL);
  expect_refused("stability --nu 2 --zzzzzz", "unknown option --zzzzzz", NULL);
  assert_null(strstr(err_text, "did you mean"));
  expect_refused("stability --nu 2 --json=yes", "--json takes no value", NULL);
  expect_refused("stability --nu", "--nu needs a value", NULL);
  expect_refused("stability --nu 2 -- extra", "unexpected argument 'extra'",
                 NULL);
  expect_refused("params extra --nu 2", "unexpected argument 'extra'", NULL);
  /* what is right works */
  assert_int_equal(run("params --nu=2.5 --set=delta=120"), 0);
  assert_non_null(strstr(out_text, "\nnu = 2.5\n"));
  assert_non_null(strstr(out_text, "\ndelta = 120\n"));
  assert_int_equal(run("simulate --nu 1 --t-end 0.2 --y0 -0.1,0,0,0,0.01,0 "
                       "--out -"),
                   0);
  assert_non_null(strstr(out_text, "\n0,-0.1,0,0,0,0.01,0,"));
}

/* sqrt(g l) of the default parameters. */
static double v_scale(void) {
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_derived d;
  assert_int_equal(cylstab_params_derive(&p, &d, NULL), 0);
  return d.v_scale;
}

/* The follow-up commands of a text ("`cylstab regime --velocity 8.1`",
 * which keep the speed as the user gave it) cut to "`cylstab`". */
static void cut_followups(char *text) {
  char *p = text;
  while ((p = strstr(p, "`cylstab ")) != NULL) {
    char *end = strchr(p + 1, '`');
    if (end == NULL)
      break;
    memmove(p + 8, end, strlen(end) + 1);
    p += 9;
  }
}

/* fmt (with one %s) run with vel and with nu in place of the %s gives
 * byte-identical output (the file DIR/file, or stdout when file is NULL;
 * follow-up commands apart);
 * the run with vel says on stderr what the velocities are in nu and on
 * the paper's scale. */
static void expect_same(const char *fmt, const char *vel, const char *nu,
                        const char *file) {
  static char first[1 << 20], second[1 << 20];
  char path[128], args[1024];
  snprintf(path, sizeof path, "%s/%s", dir, file != NULL ? file : "stdout");
  snprintf(args, sizeof args, fmt, vel);
  if (run("%s", args) != 0)
    fail_msg("%s: %s", args, err_text);
  if (strstr(err_text, " m/s is ") == NULL ||
      strstr(err_text, "on the paper's scale (v / 3.114 m/s)") == NULL)
    fail_msg("%s: no note of the conversion: %s", args, err_text);
  support_slurp(path, first, sizeof first);
  snprintf(args, sizeof args, fmt, nu);
  if (run("%s", args) != 0)
    fail_msg("%s: %s", args, err_text);
  support_slurp(path, second, sizeof second);
  /* but for the follow-up commands, which give the speed as asked */
  cut_followups(first);
  cut_followups(second);
  assert_true(strlen(first) > 40);
  if (strcmp(first, second) != 0)
    fail_msg("%s and %s differ:\n%.400s\n---\n%.400s", vel, nu, first, second);
}

/* --velocity A:B[:STEP] is --nu A/v:B/v[:STEP/v] with v = sqrt(g l): the
 * same rows (byte-identical output) for spectrum, hopf, map and continue,
 * and the same report for one speed (stability: --velocity V against --nu
 * V/v); the note gives the nu of 8.1 m/s on both scales (2.5119 with l =
 * 1.06 m, 8.1/3.114 = 2.6012 on the paper's). */
static void velocity_ranges_should_give_the_rows_of_nu_ranges(void **state) {
  (void)state;
  double vs = v_scale();
  char nu[256];
  snprintf(nu, sizeof nu, "--nu %.17g:%.17g:%.17g", 2.0 / vs, 9.0 / vs,
           0.25 / vs);
  expect_same("spectrum %s --out @/sv.csv", "--velocity 2:9:0.25", nu,
              "sv.csv");
  snprintf(nu, sizeof nu, "--nu %.17g:%.17g:%.17g", 4.0 / vs, 10.0 / vs,
           0.02 / vs);
  expect_same("hopf %s", "--velocity 4:10:0.02", nu, NULL);
  snprintf(nu, sizeof nu, "--nu %.17g:%.17g", 4.0 / vs, 10.0 / vs);
  expect_same("hopf %s --json", "--velocity 4:10", nu, NULL);
  snprintf(nu, sizeof nu, "--nu %.17g:%.17g:%.17g", 7.0 / vs, 8.0 / vs,
           0.5 / vs);
  expect_same("map %s --sweep both --quiet --out @/mv.csv",
              "--velocity 7:8:0.5", nu, "mv.csv");
  snprintf(nu, sizeof nu, "--nu %.17g:%.17g", 2.9 / vs, 3.55 / vs);
  expect_same("continue --from sim --nu0 1 %s --out @/cv.csv",
              "--velocity 2.9:3.55", nu, "cv.csv");
  snprintf(nu, sizeof nu, "--nu %.17g", 8.1 / vs);
  expect_same("stability %s --json", "--velocity 8.1", nu, NULL);
  assert_int_equal(run("stability --velocity 8.1"), 0);
  assert_non_null(strstr(out_text, "`cylstab regime --velocity 8.1`"));
  assert_non_null(strstr(err_text, "8.1 m/s is nu = 2.5118"));
  assert_non_null(strstr(err_text, "nu = 2.6011"));
  /* the start of a branch in m/s as well */
  snprintf(nu, sizeof nu, "--nu0 %.17g", 3.3 / vs);
  expect_same("continue --from sim %s --nu 0.95:1.05 --out @/cv.csv",
              "--velocity0 3.3", nu, "cv.csv");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(json_errors_should_be_one_object_on_every_verb),
      cmocka_unit_test(json_results_should_be_one_value_on_every_verb),
      cmocka_unit_test(csv_output_should_read_strictly),
      cmocka_unit_test(grid_values_should_print_as_written),
      cmocka_unit_test(long_options_should_match_exactly),
      cmocka_unit_test(velocity_ranges_should_give_the_rows_of_nu_ranges),
  };
  return cmocka_run_group_tests(tests, setup_dir, remove_dir);
}
