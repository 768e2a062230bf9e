/* The tool at the edges of its input, run as a program ($CYLSTAB_BIN,
 * default bin/cylstab): each case is a command that misbehaved (what it
 * did is in the comment) and now either is refused up front (exit 2, one
 * line naming the key or argument and the accepted range) or reports the
 * solver failure it is (exit 1, where and why), within a bounded time.
 * Commands that ran unboundedly are run under `timeout`, so that a
 * regression fails the test instead of hanging it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char dir[64];
static char out_text[1 << 16], err_text[1 << 13];

/* Run "timeout SECONDS TOOL ARGS" (printf format) and return its exit
 * status (124: timed out); stdout and stderr in out_text, err_text. */
static int run_for(int seconds, const char *fmt, ...) {
  char args[2048], cmd[2300], out_path[96], err_path[96];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  snprintf(cmd, sizeof cmd, "timeout %d %s %s", seconds, support_tool(), args);
  snprintf(out_path, sizeof out_path, "%s/stdout", dir);
  snprintf(err_path, sizeof err_path, "%s/stderr", dir);
  int rc = support_run_captured(cmd, out_path, err_path, out_text,
                                sizeof out_text, err_text, sizeof err_text);
  assert_true(rc >= 0);
  return rc;
}

static const char *in_dir(const char *name) {
  static char path[4][128];
  static int k;
  k = (k + 1) % 4;
  snprintf(path[k], sizeof path[k], "%s/%s", dir, name);
  return path[k];
}

static int setup_dir(void **state) {
  (void)state;
  snprintf(dir, sizeof dir, "/tmp/cylstab-test-edges-XXXXXX");
  return mkdtemp(dir) == NULL ? -1 : 0;
}

static int remove_dir(void **state) {
  (void)state;
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  return system(cmd) == 0 ? 0 : -1;
}

/* Exit code want, one line on stderr holding every word (NULL-terminated
 * list), for the command (printf format, run for at most 60 s). */
static void expect(int want, const char *const *words, const char *fmt, ...) {
  char args[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  int rc = run_for(60, "%s", args);
  if (rc != want)
    fail_msg("exit %d (want %d) for: %s\nstderr: %s", rc, want, args, err_text);
  for (size_t i = 0; words != NULL && words[i] != NULL; i++)
    if (strstr(err_text, words[i]) == NULL)
      fail_msg("no '%s' in the message of: %s\nstderr: %s", words[i], args,
               err_text);
  const char *nl = strchr(err_text, '\n');
  if (want != 0 && (nl == NULL || nl[1] != '\0'))
    fail_msg("not one line on stderr for: %s\nstderr: %s", args, err_text);
}

#define W(...)                                                                 \
  (const char *const[]) { __VA_ARGS__, NULL }

/* The map prefixed a callee's message by formatting diag->message into
 * itself: "at nu = 2.2: at nu = 2.2: de failed in the step from t = 39". */
static void map_failure_should_name_the_speed_once(void **state) {
  (void)state;
  expect(1, W("at nu = 2.2: right-hand side failed in the step from t = 39"),
         "map --nu 2.2:2.3:0.05 --set delta=1e-12 --set diverge_bound=1e300 "
         "--quiet --out %s",
         in_dir("m.csv"));
  assert_null(strstr(strstr(err_text, "at nu =") + 1, "at nu ="));
}

/* Derived groups that overflow or underflow are refused naming their
 * inputs (D = 1e200: params printed R = inf, exit 0; stability exited 2
 * with "non-finite matrix entry 7"; equilibria exited 0 with "0 distinct
 * equilibria"). R = 0 and a tiny R (mass = 1e20) stay accepted and the
 * undamped pairs are reported on the axis (stability exited 2 with "Re
 * lambda does not change sign on [0.07, 0.075]"); a grid too coarse to
 * track the pairs is a solver failure (exit 1), not bad input (exit 2). */
static void
derived_and_degenerate_parameters_should_be_reported_honestly(void **state) {
  (void)state;
  const char *simulate = "simulate --nu 2 --t-end 1 --out -";
  const char *verbs[] = {"params", "stability --nu 2.28",
                         "equilibria --nu 2.28", simulate};
  for (size_t i = 0; i < sizeof verbs / sizeof verbs[0]; i++) {
    expect(2,
           W("R = rho s l/(2 m) = inf from rho, D, l, mass",
             "must be finite and > 0"),
           "%s --set D=1e200", verbs[i]);
    expect(2, W("R1 = rho s L l^2/(2 Jy) = 0"), "%s --set l=1e-300", verbs[i]);
  }
  const char *undamped[] = {"R=0", "mass=1e20"};
  for (size_t i = 0; i < 2; i++) {
    int rc = run_for(60, "stability --nu 2.28 --set %s", undamped[i]);
    if (rc != 0)
      fail_msg("stability --set %s: exit %d: %s", undamped[i], rc, err_text);
    assert_non_null(strstr(out_text, "roll pair (0.4842 Hz) lies on the "
                                     "imaginary axis"));
    rc = run_for(60, "hopf --nu 0.05:5 --set %s", undamped[i]);
    assert_int_equal(rc, 0);
  }
  expect(1, W("between p = 1.04 and 2.03", "too coarse"),
         "stability --nu 2.28 --set hopf_step=1");
}

/* Absurd values printed as results: equilibria --nu 2 --set mass=1e-300
 * printed theta = -1.2e299 rad with residual 0 (R = 3.1e298), stability
 * --set model=large --set mu=1e300 printed -inf and -nan in the Routh
 * column, exit 0. A group of the equations past CYLSTAB_GROUP_MAX = 1e12
 * is refused up front naming its inputs (exit 2); an overflow within the
 * bounds (groups at 9e11, nu = 1e8: the Hurwitz determinant Delta_6 of
 * products of 21 entries of ~1e25) is a failure where it arose (exit 1),
 * not a number. */
static void absurd_values_should_not_be_printed_as_results(void **state) {
  (void)state;
  const char *const *r_words =
      W("R = rho s l/(2 m) = 3.121957699504857e+298 from rho, D, l, mass",
        "more than the model can represent", "at most 1e+12");
  expect(2, r_words, "equilibria --nu 2 --set mass=1e-300");
  expect(2, r_words, "simulate --nu 2 --t-end 1 --set mass=1e-300 --out -");
  expect(2, W("R1 = rho s L l^2/(2 Jy)", "from rho, D, L, l, Jy"),
         "stability --nu 2.28 --set Jy=1e-300");
  expect(2, W("eps = mu (L/l) sqrt(R1/|my_b|)", "from mu, L, l"),
         "stability --nu 2.28 --set model=large --set mu=1e300");
  expect(2, W("R = 1e+300 is out of range", "1e+12"),
         "stability --nu 2.28 --set R=1e300");
  expect(1,
         W("stability: at nu = 1e+08: Hurwitz determinant Delta_6 is",
           "overflow a double"),
         "stability --nu 1e8 --hopf-range 99999999:100000001 --set R=9e11 "
         "--set R1=9e11 --set mu=1e6");
  assert_string_equal(out_text, "");
}

/* Small requests that ran unboundedly are refused before any work, each
 * naming its limit: stability --nu 24000 (82 s), hopf_step = 1e-6 (58 s),
 * cont_ds = cont_ds_min = 1e-300 (223 s, 4001 points at one p),
 * continue --from hopf over a huge range (no cap), params --params
 * /dev/zero (never ended), simulate with 1e8 rows (~22 GB), a brute-force
 * map holding 1e9 samples per speed. */
static void unbounded_requests_should_be_refused_up_front(void **state) {
  (void)state;
  expect(2, W("hopf_max_points = 100000", "9.6e+06 grid points"),
         "stability --nu 24000");
  expect(2, W("hopf_max_points"), "stability --nu 2.28 --set hopf_step=1e-6");
  expect(2, W("hopf_max_points"), "hopf --nu 0.05:5 --set hopf_step=1e-6");
  expect(2, W("cont_ds_min = 1e-300", "newton_tol"),
         "continue --from sim --nu0 2.28 --range 2.2:2.4 --set cont_ds=1e-300 "
         "--set cont_ds_min=1e-300 --out %s",
         in_dir("c.csv"));
  expect(2, W("hopf_max_points"),
         "continue --from hopf --nu0 2 --nu 0.001:1000 --set hopf_step=0.001 "
         "--out %s",
         in_dir("c.csv"));
  expect(2, W("hopf_max_points"), "spectrum --nu 0.1:5:1e-6 --out %s",
         in_dir("s.csv"));
  expect(2, W("/dev/zero:1: a NUL byte"), "params --params /dev/zero");
  expect(2, W("series_max_rows = 10000000"),
         "simulate --nu 1 --t-end 1e7 --out %s", in_dir("s.csv"));
  expect(2, W("series_max_rows"),
         "map --nu 1:1.1:0.1 --brute-force 1e8 --out %s", in_dir("m.csv"));
  struct stat st;
  assert_int_not_equal(stat(in_dir("c.csv"), &st), 0);
  assert_int_not_equal(stat(in_dir("s.csv"), &st), 0);
}

/* The steps of map_step a speed may take were not bounded: regime --set
 * map_step=1e-6 held 7.5 GB and ran past 120 s (map_step=1e-9: "out of
 * memory (100000000001 samples)", exit 1); settle_t_max = 1e12 likewise, a
 * grid whose rows set map_step too. Now settle_t_max / map_step + 1 steps
 * per speed (2e+10 at the default 20000 tau) are held against
 * series_max_rows before any work, and the samples of regime's rates and
 * of a simulated GY-521 record too (--samples 1e6 with series_max_rows =
 * 1000; --rate-span 120 s at 0.017 s is 7060 samples), and the
 * speeds of a map against map_max_rows. */
static void map_steps_should_be_bounded_up_front(void **state) {
  (void)state;
  const char *const *bound =
      W("settle_t_max = 20000 at map_step = 1e-06", "2e+10 steps per speed",
        "series_max_rows = 10000000");
  expect(2, bound, "regime --nu 2.28 --set map_step=1e-6");
  expect(2, bound, "map --nu 2:2.1:0.1 --set map_step=1e-6 --quiet --out %s",
         in_dir("m.csv"));
  expect(2, W("settle_t_max = 1e+12", "series_max_rows"),
         "map --nu 2:2.1:0.1 --set settle_t_max=1e12 --quiet --out %s",
         in_dir("m.csv"));
  expect(2, W("map_step=1e-05: settle_t_max = 20000", "series_max_rows"),
         "map --nu 2:2.1:0.1 --par map_step=1e-5:0.1:0.05 --quiet --out %s",
         in_dir("m.csv"));
  expect(2, W("--samples 1000000", "series_max_rows = 1000"),
         "simulate --format gy521 --nu 2.28 --samples 1000000 --set "
         "series_max_rows=1000 --out %s",
         in_dir("g.txt"));
  expect(2,
         W("--rate-span 120 (the default)", "7.06e+03 samples",
           "series_max_rows = 1000"),
         "regime --nu 2.28 --set series_max_rows=1000");
  /* the speeds of a map (2e7 ran on) and of regime's warm sweep (at most
   * 1e5, the library's own limit, naming no key) against map_max_rows */
  expect(2, W("--nu '1:3:1e-7': 20000001 speeds", "map_max_rows = 100000"),
         "map --nu 1:3:1e-7 --quiet --out %s", in_dir("m.csv"));
  expect(2, W("--sweep-step 0.01: 128 speeds", "map_max_rows = 100"),
         "regime --nu 2.28 --sweep-from 1 --set map_max_rows=100");
  struct stat st;
  assert_int_not_equal(stat(in_dir("m.csv"), &st), 0);
  assert_int_not_equal(stat(in_dir("g.txt"), &st), 0);
}

/* A bound raised to its largest accepted value still names itself: the
 * keys accepted values past the library's own limits (a scan of 1e7
 * points, 1e8 samples of an integration or points of a grid), which then
 * refused with a message naming no key ("7.5e+07 grid points: too many",
 * "integration failed ... at most 1e8 samples") or a wrong one ("9e+08
 * rows, more than map_max_rows = 1000000000"). */
static void raised_bounds_should_still_be_named(void **state) {
  (void)state;
  expect(2, W("hopf_max_points", "[2, 1e+07]"),
         "params --set hopf_max_points=1e9");
  expect(2, W("series_max_rows", "[2, 1e+08]"),
         "params --set series_max_rows=1e10");
  expect(2, W("map_max_rows", "[1, 1e+08]"), "params --set map_max_rows=1e9");
  expect(2, W("cont_max_points", "[1, 1e+07]"),
         "params --set cont_max_points=1e300");
  expect(2, W("more than hopf_max_points = 10000000"),
         "continue --from hopf --set hopf_max_points=1e7 --nu0 2.28 --range "
         "0.5:8 --set hopf_step=1e-7 --out %s",
         in_dir("c.csv"));
  expect(2, W("more than hopf_max_points = 10000000"),
         "orbit --from hopf --set hopf_max_points=1e7 --nu 2.9 --set "
         "hopf_step=1e-7");
  expect(2, W("1000000001 rows", "series_max_rows = 100000000"),
         "simulate --nu 2.28 --set series_max_rows=1e8 --t-end 1e8 --out %s",
         in_dir("s.csv"));
  expect(2, W("900000001 rows, more than map_max_rows = 100000000"),
         "map --set map_max_rows=1e8 --nu 2.2:2.3:0.05 --par "
         "Jy=0.01:0.1:1e-10 --out %s",
         in_dir("m.csv"));
  struct stat st;
  assert_int_not_equal(stat(in_dir("s.csv"), &st), 0);
}

/* Input that was silently accepted: empty parts of a range or a list
 * (strtok collapsed them: "1::2" was 1:2, "0,,0,0,0,0,0" six numbers),
 * trailing junk after a name. A subnormal number (refused as "not a
 * finite number") is a number: mass = 1e-320 is refused for the R it
 * makes, a number that underflows to 0 for that. */
static void silently_accepted_input_should_be_refused(void **state) {
  (void)state;
  expect(2, W("--nu '1::2'", "B '' is empty"), "hopf --nu 1::2");
  expect(2, W("--nu ':1:2'", "A '' is empty"), "hopf --nu :1:2");
  expect(2, W("--nu '1:2:'", "STEP '' is empty"), "hopf --nu 1:2:");
  expect(2, W("--beta-range"), "equilibria --nu 1 --beta-range -1::1");
  expect(2, W("--nu"), "map --nu 1:2:0.5: --quiet --out %s", in_dir("m.csv"));
  expect(2, W("--y0", "got 7"),
         "simulate --nu 1 --t-end 1 --y0 0,,0,0,0,0,0 --out %s",
         in_dir("s.csv"));
  expect(2, W("--y0", "number 2 '' is empty"),
         "simulate --nu 1 --t-end 1 --y0 0,,0,0,0,0 --out %s", in_dir("s.csv"));
  expect(2, W("aero", "piecewise junk"), "params --set 'aero=piecewise junk'");
  expect(2, W("method", "bdf xyz"), "params --set 'method=bdf xyz'");
  expect(2, W("R = rho s l/(2 m) = inf", "mass"), "params --set mass=1e-320");
  expect(2, W("--nu: '1e-400' is too small for a double"),
         "params --nu 1e-400");
  expect(2, W("out of the range of a double"), "params --nu 1e999");
  expect(0, NULL, "params --set 'aero = linear '");
}

/* A header of N commas was parsed in O(N^2) (100 000 commas: 40 s); a file
 * with CR-only line ends was one line and took minutes. Both read in
 * linear time now; a line past 1 MiB is refused. */
static void classify_should_read_in_linear_time(void **state) {
  (void)state;
  FILE *f = fopen(in_dir("wide.csv"), "w");
  assert_non_null(f);
  fputs("tau,gamma,beta", f);
  for (int i = 0; i < 300000; i++)
    fputc(',', f);
  fputs("\n0,0,0\n1,0,0\n", f);
  fclose(f);
  expect(2, W("2 rows (need at least 3)"), "classify --in %s",
         in_dir("wide.csv"));
  f = fopen(in_dir("cr.csv"), "w");
  assert_non_null(f);
  fputs("tau,gamma,beta\r", f);
  for (int i = 0; i < 400000; i++)
    fprintf(f, "%d,0.1,0.2\r", i);
  fclose(f);
  int rc = run_for(60, "classify --in %s --json", in_dir("cr.csv"));
  if (rc != 0)
    fail_msg("exit %d: %s", rc, err_text);
  assert_non_null(strstr(out_text, "\"samples\":\t400000"));
  f = fopen(in_dir("long.csv"), "w");
  assert_non_null(f);
  fputs("tau,gamma,beta", f);
  for (int i = 0; i < (1 << 20); i++)
    fputc(',', f);
  fputs("\n", f);
  fclose(f);
  expect(2, W("long.csv:1: line longer than"), "classify --in %s",
         in_dir("long.csv"));
}

/* A record at rest (constant gamma and beta, here off zero) is the
 * regime of a motion at rest, not "unsettled" (its modulation depth was
 * NaN and never agreed); a directory is named as such, not "empty file";
 * a NUL byte is refused on its line. */
static void classify_should_handle_rest_directories_and_nul(void **state) {
  (void)state;
  FILE *f = fopen(in_dir("rest.csv"), "w");
  assert_non_null(f);
  fputs("tau,gamma,beta\n", f);
  for (int i = 0; i < 5000; i++)
    fprintf(f, "%g,0.01,-0.02\n", 0.1 * i);
  fclose(f);
  int rc = run_for(60, "classify --in %s --json", in_dir("rest.csv"));
  assert_int_equal(rc, 0);
  assert_non_null(strstr(out_text, "\"regime\":\t\"rest\""));
  expect(2, W("is a directory"), "classify --in %s", dir);
  f = fopen(in_dir("nul.csv"), "wb");
  assert_non_null(f);
  fwrite("tau,gamma,beta\n0,1,2\n1,1\0,2\n", 1, 27, f);
  fclose(f);
  expect(2, W("nul.csv:3: a NUL byte"), "classify --in %s", in_dir("nul.csv"));
}

/* Files with CR line ends (old Mac) were one line to libinih: a parameter
 * file '[damping]\rdelta = 120\r' left delta at 88, '[body]\rmass = -1\r'
 * was exit 0; fit --target said "no free parameter", record "line 1:
 * longer than 4094 characters". They are read as classify reads its CSV:
 * LF, CR LF or a CR alone ends a line, the line numbers the file's. */
static void cr_line_ends_should_end_lines(void **state) {
  (void)state;
  FILE *f = fopen(in_dir("cr.ini"), "w");
  assert_non_null(f);
  fputs("[damping]\rdelta = 120\r", f);
  fclose(f);
  expect(0, NULL, "params --params %s", in_dir("cr.ini"));
  assert_non_null(strstr(out_text, "delta = 120\n"));
  f = fopen(in_dir("crbad.ini"), "w");
  assert_non_null(f);
  fputs("# a body\r\n[body]\rmass = -1\r", f);
  fclose(f);
  expect(2, W("crbad.ini:3: mass = -1 is out of range"), "params --params %s",
         in_dir("crbad.ini"));
  f = fopen(in_dir("crtarget.ini"), "w");
  assert_non_null(f);
  fputs("[free]\rJy = 0.05:0.07\r[observed]\rconstant-roll = 2.2\r"
        "[fit]\rsweep = up\rstep = 0\r",
        f);
  fclose(f);
  expect(2, W("crtarget.ini:7", "step"), "fit --target %s",
         in_dir("crtarget.ini"));
  expect(0, NULL, "simulate --format gy521 --nu 2.28 --samples 2000 --out %s",
         in_dir("lf.txt"));
  char cmd[512], lf[1 << 16];
  snprintf(cmd, sizeof cmd, "tr '\\n' '\\r' < %s > %s", in_dir("lf.txt"),
           in_dir("cr.txt"));
  assert_int_equal(system(cmd), 0);
  expect(0, NULL, "record %s --nu 2.28", in_dir("lf.txt"));
  snprintf(lf, sizeof lf, "%s", out_text);
  expect(0, NULL, "record %s --nu 2.28", in_dir("cr.txt"));
  /* the same analysis but for the file's name on the first line */
  assert_non_null(strchr(lf, '\n'));
  assert_non_null(strchr(out_text, '\n'));
  assert_string_equal(strchr(out_text, '\n'), strchr(lf, '\n'));
}

/* simulate writes the values of a motion decayed below the smallest
 * normal double in the shortest form that reads back (-2.84e-309), and
 * classify refused its own output as "subnormal"; a gyroscope record
 * refused 1e-320 as "not a finite number". Both read them now. */
static void readers_should_read_subnormal_numbers(void **state) {
  (void)state;
  expect(0, NULL,
         "simulate --nu 0.8 --t-end 200 --y0 0,0,3e-308,0,3e-308,0 --out %s",
         in_dir("decay.csv"));
  char text[1 << 16];
  support_slurp(in_dir("decay.csv"), text, sizeof text);
  assert_non_null(strstr(text, "e-309")); /* the case is in the file */
  expect(0, NULL, "classify --in %s", in_dir("decay.csv"));
  expect(0, NULL, "simulate --format gy521 --nu 2.28 --samples 4000 --out %s",
         in_dir("rec.txt"));
  char cmd[256];
  snprintf(cmd, sizeof cmd, "sed -i '5s/[^ ]*$/1e-320/' %s", in_dir("rec.txt"));
  assert_int_equal(system(cmd), 0);
  support_slurp(in_dir("rec.txt"), text, sizeof text);
  assert_non_null(strstr(text, " 1e-320\n"));
  expect(0, NULL, "record %s --nu 2.28", in_dir("rec.txt"));
}

/* The gyroscope record reader: a directory was "read error after line 0"
 * (exit 1; a directory as --params was "cannot open or read the file");
 * /dev/zero (NUL bytes, no newline) and an endless stream of comment lines were
 * read forever; the samples were bounded by a fixed 10 million, not by
 * series_max_rows. */
static void record_reader_should_refuse_what_is_not_a_record(void **state) {
  (void)state;
  expect(2, W("is a directory"), "record %s --nu 2.28", dir);
  /* the parameter file likewise ('cannot open or read the file' for both) */
  expect(2, W("--params", "a directory"), "params --params %s", dir);
  expect(2, W("cannot open the file: No such file or directory"),
         "params --params %s", in_dir("none.ini"));
  expect(2, W("/dev/zero: line 1: a NUL byte"), "record /dev/zero --nu 2.28");
  FILE *f = fopen(in_dir("comments.txt"), "w");
  assert_non_null(f);
  for (int i = 0; i < 1001; i++)
    fputs("# a comment\n\n", f);
  fclose(f);
  expect(2, W("more than 1000 blank or comment lines", "series_max_rows"),
         "record %s --nu 2.28 --set series_max_rows=1000",
         in_dir("comments.txt"));
  f = fopen(in_dir("long.txt"), "w");
  assert_non_null(f);
  fputs("t ax ay az wx wy wz\n", f);
  for (int i = 0; i < 1001; i++)
    fprintf(f, "%d 0 0 16384 %d 0 0\n", 17 * i, (i % 40) - 20);
  fclose(f);
  expect(2, W("more than 1000 samples", "series_max_rows"),
         "record %s --nu 2.28 --set series_max_rows=1000", in_dir("long.txt"));
}

/* Raw control bytes from the input are not echoed to the terminal: a
 * message quoting them shows \xNN. */
static void messages_should_escape_control_bytes(void **state) {
  (void)state;
  FILE *f = fopen(in_dir("ctl.csv"), "w");
  assert_non_null(f);
  fputs("tau,gamma,beta\n0,1\x1b[2J,2\n", f);
  fclose(f);
  expect(2, W("'1\\x1b[2J' is not a number"), "classify --in %s",
         in_dir("ctl.csv"));
  assert_null(strchr(err_text, '\x1b'));
  expect(2, W("\\x1b[31m"), "params --set \"$(printf 'delta=1\\033[31m')\"");
  assert_null(strchr(err_text, '\x1b'));
  /* a newline inside a value stays on the message's one line */
  expect(2, W("\\x0a"), "params --set \"$(printf 'delta=1\\nx')\"");
}

/* Speeds below CYLSTAB_NU_MIN = 1e-4 were accepted when > 0: stability
 * --nu 1e-160 exited 2 with "non-finite coefficient c[0]" naming no key;
 * params --nu 1e-320 printed Sh = inf and exited 0; equilibria --nu 1e-5
 * found 97 "distinct" equilibria (the residual test was absolute where the
 * yaw equation scales like nu^2). Every speed, single or a range's end, in
 * nu or in m/s (1e-4 m/s is nu = 3.1e-5 here), is refused in one line
 * naming its option and the bound, exit 2, no output file; at the bound the
 * equilibria are the one of every nu (the trivial one: docs/model.md
 * section 5). */
static void tiny_speeds_should_be_refused_naming_the_option(void **state) {
  (void)state;
  const char *const cases[][2] = {
      {"stability --nu 1e-160", "--nu 1e-160"},
      {"stability --nu 5e-5", "--nu 5e-5"},
      {"stability --velocity 1e-4", "--velocity 1e-4 m/s is nu = "},
      {"params --nu 1e-320", "--nu 1e-320"},
      {"equilibria --nu 1e-5", "--nu 1e-5"},
      {"simulate --nu 1e-300 --t-end 1 --out OUT", "--nu 1e-300"},
      {"hopf --nu 1e-5:1", "--nu 1e-5:1"},
      {"map --nu 1e-6:1:0.1 --out OUT", "--nu 1e-6:1:0.1"},
      {"spectrum --velocity 1e-5:1:0.1", "--velocity 1e-5:1:0.1 m/s"},
      {"continue --from sim --nu0 1e-5 --nu 1e-6:1 --out OUT", "--nu0 1e-5"},
      {"stability --nu 1 --hopf-range 1e-6:2", "--hopf-range 1e-6:2"},
      {"curve hopf --par mu --range 1:3 --nu0 1e-5", "--nu0 1e-5"},
      {"curve hopf --par mu --range 1:3 --nu0 1 --nu-range 1e-9:2",
       "--nu-range 1e-9:2"},
      {"orbit --nu 1 --branch-nu0 1e-9", "--branch-nu0 1e-9"},
      {"regime --nu 1 --sweep-from 1e-7", "--sweep-from 1e-7"},
      {"params --set curve_nu_min=1e-5", "curve_nu_min"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char cmd[512];
    snprintf(cmd, sizeof cmd, "%s", cases[i][0]);
    char *o = strstr(cmd, "OUT");
    if (o != NULL)
      snprintf(o, sizeof cmd - (size_t)(o - cmd), "%s", in_dir("tiny.csv"));
    expect(2, W(cases[i][1], "0.0001"), "%s", cmd);
    assert_int_equal(access(in_dir("tiny.csv"), F_OK), -1);
    assert_int_equal(out_text[0], '\0');
  }
  FILE *f = fopen(in_dir("tiny.ini"), "w");
  assert_non_null(f);
  fputs("[free]\nmu = 0.2:10\n[observed]\nbeating = 1e-5\n", f);
  fclose(f);
  expect(2, W(":4:", "a speed must be >= 0.0001"), "fit --target %s --out %s",
         in_dir("tiny.ini"), in_dir("tiny.csv"));
  assert_int_equal(access(in_dir("tiny.csv"), F_OK), -1);
  expect(0, W("1 distinct"), "equilibria --nu 1e-4");
}

/* Hostile values for the newer verbs' options (map --par, record): a
 * step of 1e-300 was refused with its row count printed in 301 digits; a
 * gyroscope or accelerometer scale of 1e-320 made every sample infinite
 * ("sample 0 is not finite", naming no option). */
static void hostile_values_should_be_named_in_one_short_line(void **state) {
  (void)state;
  expect(2, W("--par mu=1:2:1e-300", "1e+300 rows, more than map_max_rows"),
         "map --nu 2.2:2.3:0.05 --par mu=1:2:1e-300 --out %s",
         in_dir("hostile.csv"));
  assert_true(strlen(err_text) < 300);
  assert_int_equal(access(in_dir("hostile.csv"), F_OK), -1);
  expect(0, NULL, "simulate --format gy521 --nu 2.28 --samples 400 --out %s",
         in_dir("rec2.txt"));
  expect(2, W("--gyro-scale 1e-320", "accepted"),
         "record %s --nu 2.28 --gyro-scale 1e-320", in_dir("rec2.txt"));
  expect(2, W("--accel-scale 1e-320", "accepted"),
         "record %s --nu 2.28 --accel-scale 1e-320", in_dir("rec2.txt"));
  assert_int_equal(out_text[0], '\0');
  /* the sample spacing of a simulated record: 1e-320 s and 1e300 s were
   * taken and the integration failed (exit 1, "at t = -nan") */
  const char *dts[] = {"1e-320", "1e-4", "1e300", "2"};
  for (size_t i = 0; i < 4; i++) {
    expect(2, W("--dt-s", "accepted [0.001, 1.0326"),
           "simulate --format gy521 --nu 2.28 --samples 100 --dt-s %s --out %s",
           dts[i], in_dir("hostile.txt"));
    assert_int_equal(access(in_dir("hostile.txt"), F_OK), -1);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(map_failure_should_name_the_speed_once),
      cmocka_unit_test(
          derived_and_degenerate_parameters_should_be_reported_honestly),
      cmocka_unit_test(absurd_values_should_not_be_printed_as_results),
      cmocka_unit_test(unbounded_requests_should_be_refused_up_front),
      cmocka_unit_test(map_steps_should_be_bounded_up_front),
      cmocka_unit_test(raised_bounds_should_still_be_named),
      cmocka_unit_test(silently_accepted_input_should_be_refused),
      cmocka_unit_test(classify_should_read_in_linear_time),
      cmocka_unit_test(classify_should_handle_rest_directories_and_nul),
      cmocka_unit_test(messages_should_escape_control_bytes),
      cmocka_unit_test(readers_should_read_subnormal_numbers),
      cmocka_unit_test(cr_line_ends_should_end_lines),
      cmocka_unit_test(record_reader_should_refuse_what_is_not_a_record),
      cmocka_unit_test(tiny_speeds_should_be_refused_naming_the_option),
      cmocka_unit_test(hostile_values_should_be_named_in_one_short_line),
  };
  return cmocka_run_group_tests(tests, setup_dir, remove_dir);
}
