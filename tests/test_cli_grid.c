/* `cylstab map --par` run as a program: the rows of a grid equal separate
 * maps run with --set KEY=value; the CSV is the same on 1, 2 and 3
 * threads; a run stopped by SIGINT (Ctrl-C) or by a full disk and
 * resumed writes the CSV of an uninterrupted run (stopped by SIGTERM or
 * SIGKILL: slow/test_cli_grid.c, make test-slow); a damaged journal line
 * is found and its row computed again; bad input is refused with exit 2
 * and no file; the progress bar on a terminal is throttled and says the
 * time left. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/journal.h"
#include "support.h"
#include "support_grid.h"
#include "support_grid_stop.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A grid small enough for a test, wide enough to hold every regime of the
 * band edges: 7 speeds x 2 sweeps per row. */
#define SMALL "--nu 2.4:2.7:0.05 --sweep both"
/* A grid of 5 short rows (7 speeds x 2 sweeps, ~3.3 kB a row in the
 * journal), cut part-way by a limit on its size (a count of bytes, not a
 * race with the clock: no window to leave), then resumed. */
#define MID SMALL " --par Jy=0.05:0.058:0.002"

/* The CSVs of LONG and MID run without interruption, each computed once
 * for the tests that compare with it. LONG's runs on a terminal when
 * script(1) is there (the progress test reads what it drew, in ref_tty,
 * and its wall time, ref_wall; 0 without a terminal). */
static char ref_dir[64], ref_csv[128], ref_tty[128], mid_csv[128];
static double ref_wall;

static int have_script(void) {
  return grid_sh("command -v script >/dev/null 2>&1") == 0;
}

static const char *reference_dir(void) {
  if (ref_dir[0] == '\0')
    grid_tmpdir(ref_dir, "cli_grid_ref");
  return ref_dir;
}

static const char *reference(void) {
  if (ref_csv[0] == '\0') {
    snprintf(ref_csv, sizeof ref_csv, "%s/ref.csv", reference_dir());
    char cmd[1600];
    if (have_script()) {
      snprintf(ref_tty, sizeof ref_tty, "%s/tty.log", ref_dir);
      snprintf(cmd, sizeof cmd,
               "script -qefc \"%s map " LONG " --threads 2 --out %s\" %s "
               ">/dev/null 2>&1",
               support_tool(), ref_csv, ref_tty);
    } else
      snprintf(cmd, sizeof cmd,
               "%s map " LONG " --threads 2 --out %s 2>/dev/null",
               support_tool(), ref_csv);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(grid_sh(cmd), 0);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    ref_wall = (double)(t1.tv_sec - t0.tv_sec) +
               1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  }
  return ref_csv;
}

static const char *mid_reference(void) {
  if (mid_csv[0] == '\0') {
    snprintf(mid_csv, sizeof mid_csv, "%s/mid.csv", reference_dir());
    char args[400];
    snprintf(args, sizeof args, MID " --out %s 2>/dev/null", mid_csv);
    assert_int_equal(map(args), 0);
  }
  return mid_csv;
}

/* Run MID into csv with the shell's file size limit at `blocks` (512
 * bytes each) and SIGXFSZ ignored, so that the journal's write fails
 * with EFBIG as on a full disk (ENOSPC); stderr to errp. The exit status. */
static int map_on_full_disk(const char *csv, int blocks, const char *errp) {
  char cmd[1600];
  snprintf(cmd, sizeof cmd,
           "sh -c \"trap '' XFSZ; ulimit -f %d; exec %s map " MID
           " --out %s\" 2>%s",
           blocks, support_tool(), csv, errp);
  return grid_sh(cmd);
}

/* The lines of text that start with prefix, with the prefix cut off. */
static char *rows_with(const char *text, const char *prefix) {
  size_t n = strlen(text), k = strlen(prefix), pos = 0;
  char *out = malloc(n + 1);
  assert_non_null(out);
  for (const char *s = text; *s != '\0';) {
    size_t len = strcspn(s, "\n") + 1;
    if (strncmp(s, prefix, k) == 0) {
      memcpy(out + pos, s + k, len - k);
      pos += len - k;
    }
    s += len;
  }
  out[pos] = '\0';
  return out;
}

/* Each row of --par Jy=0.05:0.07:0.01 is, line for line, the map run with
 * --set Jy=0.05, 0.06, 0.07 (its value cut off the front); together they
 * are the whole grid CSV after its header. */
static void par_rows_should_equal_maps_run_with_set(void **state) {
  (void)state;
  char dir[64], args[1200], grid[128], one[128];
  grid_tmpdir(dir, "cli_grid");
  snprintf(grid, sizeof grid, "%s/grid.csv", dir);
  snprintf(args, sizeof args,
           SMALL " --par Jy=0.05:0.07:0.01 --out %s 2>%s/err", grid, dir);
  assert_int_equal(map(args), 0);
  size_t len = 0;
  char *g = grid_slurp(grid, &len);
  assert_non_null(g);
  const char *head = "Jy,nu,velocity_ms,sweep,regime,";
  assert_true(strncmp(g, head, strlen(head)) == 0);
  size_t rows = 0;
  const char *values[] = {"0.05", "0.06", "0.07"};
  for (size_t i = 0; i < 3; i++) {
    snprintf(one, sizeof one, "%s/one.csv", dir);
    snprintf(args, sizeof args, SMALL " --set Jy=%s --out %s 2>/dev/null",
             values[i], one);
    assert_int_equal(map(args), 0);
    char *m = grid_slurp(one, &len);
    assert_non_null(m);
    char prefix[16];
    snprintf(prefix, sizeof prefix, "%s,", values[i]);
    char *mine = rows_with(g, prefix);
    const char *body = strchr(m, '\n') + 1;
    assert_string_equal(mine, body);
    for (const char *s = body; *s; s++)
      rows += *s == '\n';
    free(mine);
    free(m);
  }
  assert_int_equal(rows, 3 * 14);
  assert_int_equal(grid_lines(grid), 1 + rows);
  /* the summary names each row, with its bands */
  char errp[128];
  snprintf(errp, sizeof errp, "%s/err", dir);
  char *err = grid_slurp(errp, &len);
  assert_non_null(err);
  assert_non_null(strstr(err, "Jy=0.06:\n  up:   "));
  assert_non_null(strstr(err, "  hysteresis (up and down differ): "));
  free(err);
  free(g);
  grid_rmdir(dir);
}

/* Two parameters (a 3 x 3 stack), on 1, 2 and 3 threads: one file, byte
 * for byte; and more than 8 rows get one summary line each. */
static void par_threads_should_give_identical_csv(void **state) {
  (void)state;
  char dir[64], args[1200], f[3][128];
  grid_tmpdir(dir, "cli_grid");
  for (int t = 0; t < 3; t++) {
    snprintf(f[t], sizeof f[t], "%s/t%d.csv", dir, t + 1);
    snprintf(args, sizeof args,
             SMALL " --par mu=1.9:2.1:0.1 --par Jy=0.05:0.07:0.01 "
                   "--threads %d --out %s 2>%s/err%d",
             t + 1, f[t], dir, t + 1);
    assert_int_equal(map(args), 0);
  }
  grid_assert_same_file(f[0], f[1]);
  grid_assert_same_file(f[0], f[2]);
  assert_int_equal(grid_lines(f[0]), 1 + 9 * 14);
  size_t len = 0;
  char *g = grid_slurp(f[0], &len);
  assert_true(strncmp(g, "mu,Jy,nu,", 9) == 0);
  assert_non_null(strstr(g, "\n1.9,0.05,2.4,"));
  assert_non_null(strstr(g, "\n2.1,0.07,2.7,"));
  free(g);
  char errp[128];
  snprintf(errp, sizeof errp, "%s/err2", dir);
  char *err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "\nmu=2, Jy=0.06: beating: up "));
  assert_null(strstr(err, "  up:   "));
  free(err);
  grid_rmdir(dir);
}

/* Ctrl-C (SIGINT, what a terminal sends to make chart): the run says it
 * was interrupted by SIGINT, how far it got and that --resume continues,
 * dies of the signal, keeps its journal; resumed on 1 thread (the
 * reference ran on 2), it writes the uninterrupted CSV. One interrupted
 * run and one resume: the reference is shared with the other cases. The
 * same stopped by SIGTERM and by SIGKILL: slow/test_cli_grid.c (make
 * test-slow); a journal ending in a cut line, which SIGKILL may leave, is
 * resumed here too (a full disk). */
static void sigint_should_stop_and_resume_to_the_same_csv(void **state) {
  (void)state;
  char dir[64], csv[128], journal[160], args[1400], errp[160];
  const char *ref = reference();
  grid_tmpdir(dir, "cli_grid_int");
  snprintf(csv, sizeof csv, "%s/run.csv", dir);
  snprintf(journal, sizeof journal, "%s.journal", csv);
  /* a suite started in the background of a shell without job control has
   * SIGINT ignored, and the tool rightly keeps an ignored signal ignored:
   * the run under test gets the default disposition */
  struct sigaction old, dfl;
  memset(&dfl, 0, sizeof dfl);
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  assert_int_equal(sigaction(SIGINT, &dfl, &old), 0);
  grid_interrupt(dir, SIGINT, csv);
  sigaction(SIGINT, &old, NULL);
  snprintf(errp, sizeof errp, "%s/interrupted.err", dir);
  size_t len = 0;
  char *err = grid_slurp(errp, &len);
  assert_non_null(err);
  if (strstr(err, "interrupted (SIGINT): ") == NULL)
    print_error("stderr: %s\n", err);
  assert_non_null(strstr(err, "interrupted (SIGINT): "));
  assert_non_null(strstr(err, "--resume continues"));
  free(err);
  assert_true(grid_lines(journal) >= 3);
  snprintf(args, sizeof args, LONG " --resume --out %s 2>%s/resume.err", csv,
           dir);
  assert_int_equal(map(args), 0);
  grid_assert_same_file(ref, csv);
  assert_false(grid_exists(journal));
  grid_rmdir(dir);
}

/* A journal line damaged by hand (one digit changed): the resume names the
 * line and why, computes that row again, and the CSV is still the
 * uninterrupted one. A journal written with other parameters is refused
 * (exit 2), naming the difference, and left alone. (The journal is one
 * cut by a full disk after three rows: lines 1-3, the header and two
 * rows, are whole.) */
static void damaged_journal_line_should_be_found_and_redone(void **state) {
  (void)state;
  char dir[64], csv[128], journal[160], args[1400], errp[160];
  const char *ref = mid_reference();
  grid_tmpdir(dir, "cli_grid");
  snprintf(csv, sizeof csv, "%s/run.csv", dir);
  snprintf(journal, sizeof journal, "%s.journal", csv);
  snprintf(errp, sizeof errp, "%s/cut.err", dir);
  assert_int_equal(map_on_full_disk(csv, 24, errp), 1);
  assert_true(grid_lines(journal) >= 3);
  /* change one digit of the second record (line 3) */
  size_t len = 0;
  char *j = grid_slurp(journal, &len);
  char *line3 = strchr(strchr(j, '\n') + 1, '\n') + 1;
  char *digit = strstr(line3, ",2.");
  assert_non_null(digit);
  assert_true(digit < strchr(line3, '\n'));
  digit[1] = '3';
  FILE *f = fopen(journal, "wb");
  fwrite(j, 1, len, f);
  fclose(f);
  free(j);
  /* another run's journal */
  snprintf(args, sizeof args,
           MID " --set delta=90 --resume --out %s 2>%s/other.err", csv, dir);
  assert_int_equal(map(args), 2);
  assert_false(grid_exists(csv));
  snprintf(errp, sizeof errp, "%s/other.err", dir);
  char *err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "another run ('delta=88' there, 'delta=90' "
                              "here)"));
  free(err);
  snprintf(args, sizeof args, MID " --resume --out %s 2>%s/resume.err", csv,
           dir);
  assert_int_equal(map(args), 0);
  grid_assert_same_file(ref, csv);
  snprintf(errp, sizeof errp, "%s/resume.err", dir);
  err = grid_slurp(errp, &len);
  char want[200];
  snprintf(want, sizeof want, "%s:3: checksum mismatch", journal);
  if (strstr(err, want) == NULL)
    print_error("stderr: %s\n", err);
  assert_non_null(strstr(err, want));
  free(err);
  grid_rmdir(dir);
}

/* A line "CRC BODY\n" with the journal's checksum of BODY appended to f. */
static void put_record(FILE *f, const char *body) {
  fprintf(f, "%08x %s\n", (unsigned)cylstab_crc32(0, body, strlen(body)), body);
}

/* Records with a valid checksum but content that is not their row were
 * trusted: "1 GARBAGE\nMORE,1,2 x y" went into the CSV as row 1, a record
 * with an empty CSV field dropped row 2, and a duplicate of row 0's record
 * was counted but never reported (docs/grids.md says resume reports
 * duplicates). Now each record's lines are checked against its row (as
 * many as the row's map has points, each beginning with the row's
 * values): the forged ones are reported as damaged and their rows
 * computed again, the duplicate is reported with the line used, and the
 * CSV is the uninterrupted one. */
static void forged_journal_records_should_be_redone(void **state) {
  (void)state;
  char dir[64], csv[128], journal[160], args[1400], errp[160];
  const char *ref = mid_reference();
  grid_tmpdir(dir, "cli_grid_forged");
  snprintf(csv, sizeof csv, "%s/run.csv", dir);
  snprintf(journal, sizeof journal, "%s.journal", csv);
  snprintf(errp, sizeof errp, "%s/cut.err", dir);
  assert_int_equal(map_on_full_disk(csv, 24, errp), 1);
  assert_true(grid_lines(journal) >= 3);
  /* keep the header and row 0's record (lines 1-2), then the forgeries */
  size_t len = 0;
  char *j = grid_slurp(journal, &len);
  char *line3 = strchr(strchr(j, '\n') + 1, '\n') + 1;
  assert_true(strncmp(strchr(j, '\n') + 1 + 9, "0 ", 2) == 0);
  FILE *f = fopen(journal, "wb");
  assert_non_null(f);
  fwrite(j, 1, (size_t)(line3 - j), f);
  put_record(f, "1 GARBAGE\\nMORE,1,2 x y");
  put_record(f, "2  x y");
  fwrite(strchr(j, '\n') + 1, 1, (size_t)(line3 - strchr(j, '\n') - 1), f);
  fclose(f);
  free(j);
  snprintf(args, sizeof args, MID " --resume --out %s 2>%s/resume.err", csv,
           dir);
  assert_int_equal(map(args), 0);
  grid_assert_same_file(ref, csv);
  snprintf(errp, sizeof errp, "%s/resume.err", dir);
  char *err = grid_slurp(errp, &len);
  char want[3][240];
  snprintf(want[0], sizeof want[0],
           "%s:3: a CSV line that is not of the record's row", journal);
  snprintf(want[1], sizeof want[1], "%s:4: an empty CSV field", journal);
  snprintf(want[2], sizeof want[2],
           "%s:5: a duplicate record of row Jy=0.05 (line 2 is the one "
           "used)",
           journal);
  for (int k = 0; k < 3; k++) {
    if (strstr(err, want[k]) == NULL)
      print_error("no '%s' in: %s\n", want[k], err);
    assert_non_null(strstr(err, want[k]));
  }
  assert_non_null(strstr(err, "1 of 5 rows done"));
  free(err);
  grid_rmdir(dir);
}

/* Two --resume runs of one grid at the same time both computed every
 * missing row, then both ended "record of item 11 changed on disk (line
 * cut short)", exit 1. The journal is locked while a run has it open: here
 * this test holds the lock (a journal it opened), and the run is refused
 * at once, exit 2, naming the process that holds it; no CSV. */
static void concurrent_resume_should_be_refused(void **state) {
  (void)state;
  char dir[64], csv[128], journal[160], args[1400], errp[160];
  grid_tmpdir(dir, "cli_grid_lock");
  snprintf(csv, sizeof csv, "%s/run.csv", dir);
  snprintf(journal, sizeof journal, "%s.journal", csv);
  snprintf(errp, sizeof errp, "%s/err", dir);
  cylstab_journal *held = NULL;
  assert_int_equal(cylstab_journal_open(journal, "another run\n", 5, 3, 0,
                                        &held, NULL, NULL),
                   CYLSTAB_OK);
  snprintf(args, sizeof args, MID " --resume --quiet --out %s 2>%s", csv, errp);
  assert_int_equal(map(args), 2);
  assert_false(grid_exists(csv));
  size_t len = 0;
  char *err = grid_slurp(errp, &len);
  char want[300];
  snprintf(want, sizeof want,
           "%s is in use by another run (process %ld holds its lock)", journal,
           (long)getpid());
  if (strstr(err, want) == NULL)
    print_error("no '%s' in: %s\n", want, err);
  assert_non_null(strstr(err, want));
  free(err);
  assert_int_equal(grid_lines(errp), 1);
  cylstab_journal_free(held, 1);
  grid_rmdir(dir);
}

/* A full disk (here the file size limit of the shell, with SIGXFSZ
 * ignored so that the write fails with EFBIG as on ENOSPC): the run stops
 * with exit 1 saying the journal could not be written, no CSV, the rows
 * written before kept; --resume (without the limit) redoes the cut row and
 * the rest and writes the uninterrupted CSV. */
static void full_disk_should_keep_the_rows_written(void **state) {
  (void)state;
  char dir[64], csv[128], journal[160], args[1400], errp[128];
  const char *ref = mid_reference();
  grid_tmpdir(dir, "cli_grid_full");
  snprintf(csv, sizeof csv, "%s/full.csv", dir);
  snprintf(journal, sizeof journal, "%s.journal", csv);
  snprintf(errp, sizeof errp, "%s/full.err", dir);
  /* room for the header and a few rows: 12 kB, a row is ~3.3 kB */
  assert_int_equal(map_on_full_disk(csv, 24, errp), 1);
  assert_false(grid_exists(csv));
  size_t kept = grid_lines(journal);
  size_t len = 0;
  char *err = grid_slurp(errp, &len);
  if (strstr(err, "writing failed") == NULL)
    print_error("stderr: %s\n", err);
  assert_non_null(strstr(err, "writing failed"));
  free(err);
  assert_true(kept >= 2); /* the header and at least one row */
  /* without --resume the journal is refused, not overwritten */
  snprintf(args, sizeof args, MID " --out %s 2>%s", csv, errp);
  assert_int_equal(map(args), 2);
  assert_false(grid_exists(csv));
  assert_int_equal(grid_lines(journal), kept);
  err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "--resume"));
  free(err);
  snprintf(args, sizeof args, MID " --resume --out %s 2>%s", csv, errp);
  assert_int_equal(map(args), 0);
  grid_assert_same_file(ref, csv);
  grid_rmdir(dir);
}

/* An output that is not a regular file gets no journal: --out /dev/null
 * made /dev/null.journal (as root; otherwise exit 2 "Permission denied",
 * though devices are written through), /dev/full left /dev/full.journal,
 * a FIFO got FIFO.journal beside it. Here a grid whose first row fails
 * (delta = 1e-12: the right-hand side fails at nu = 2.4) and whose second
 * is done: exit 1, the done row kept nowhere, no journal; --resume with
 * such an output (or -) is refused, exit 2. */
static void devices_should_get_no_journal(void **state) {
  (void)state;
  char dir[64], fifo[128], args[1400], errp[128], jpath[160];
  grid_tmpdir(dir, "cli_grid_dev");
  snprintf(fifo, sizeof fifo, "%s/pipe", dir);
  snprintf(errp, sizeof errp, "%s/err", dir);
  char cmd[256];
  snprintf(cmd, sizeof cmd, "mkfifo %s", fifo);
  assert_int_equal(grid_sh(cmd), 0);
  const char *outs[] = {fifo, "/dev/null", "/dev/full"};
  for (size_t i = 0; i < 3; i++) {
    snprintf(jpath, sizeof jpath, "%s.journal", outs[i]);
    int existed = grid_exists(jpath); /* left by an older build */
    snprintf(args, sizeof args,
             SMALL " --par delta=1e-12:88:88 --set diverge_bound=1e300 "
                   "--quiet --out %s 2>%s",
             outs[i], errp);
    int rc = map(args);
    size_t len = 0;
    char *err = grid_slurp(errp, &len);
    if (rc != 1 || strstr(err, "kept nowhere") == NULL)
      print_error("--out %s: exit %d: %s\n", outs[i], rc, err);
    assert_int_equal(rc, 1);
    assert_non_null(strstr(err, "the rows done (1) are kept nowhere"));
    free(err);
    if (!existed)
      assert_false(grid_exists(jpath));
    snprintf(args, sizeof args,
             SMALL " --par Jy=0.05:0.052:0.002 --resume --quiet --out %s "
                   "2>%s",
             outs[i], errp);
    assert_int_equal(map(args), 2);
    err = grid_slurp(errp, &len);
    assert_non_null(strstr(err, "is not a regular file"));
    free(err);
  }
  snprintf(args, sizeof args,
           SMALL " --par Jy=0.05:0.052:0.002 --resume --quiet --out - "
                 ">/dev/null 2>%s",
           errp);
  assert_int_equal(map(args), 2);
  /* written through, the CSV in full */
  snprintf(args, sizeof args,
           SMALL " --par Jy=0.05:0.052:0.002 --quiet --out /dev/null 2>%s",
           errp);
  assert_int_equal(map(args), 0);
  grid_rmdir(dir);
}

/* Bad input: exit 2, one line naming the option, neither a CSV nor a
 * journal. */
static void bad_par_should_exit_2_without_a_file(void **state) {
  (void)state;
  const char *bad[] = {
      "--par delta",                                   /* no range */
      "--par =1:2:1",                                  /* no key */
      "--par aero=1:2:1",                              /* not numeric */
      "--par max_steps=100:200:10",                    /* an integer setting */
      "--par nu=2:3:0.1",                              /* the speed */
      "--par velocity=7:9:0.5",                        /* the speed again */
      "--par deltaa=1:2:1",                            /* unknown */
      "--par Jy=0.1:0.05:0.01",                        /* empty: reversed */
      "--par Jy=0.05:0.05:0.01",                       /* empty: A = B */
      "--par Jy=0.05:0.1",                             /* no step */
      "--par Jy=0.05:0.1:0",                           /* step 0 */
      "--par Jy=x:0.1:0.01",                           /* not a number */
      "--par Jy=0.03:0.1:0.001 --set map_max_rows=70", /* 71 rows */
      "--par Jy=0.03:0.1:0.001 --par mu=1:2:0.01",     /* 7171 > 5000 */
      "--par Jy=0.05:0.07:0.01 --par Jy=0.05:0.07:0.01", /* twice */
      "--par Jy=0.05:0.07:0.01 --par mu=1:2:1 --par delta=1:2:1",
      "--par Jy=-0.01:0.05:0.01",       /* a row out of Jy's range */
      "--par settle_t_max=150:400:250", /* a row breaking a rule */
      "--resume",                       /* without --par */
  };
  char dir[64];
  grid_tmpdir(dir, "cli_grid_bad");
  char out[128], journal[160], errp[128];
  snprintf(out, sizeof out, "%s/bad.csv", dir);
  snprintf(journal, sizeof journal, "%s.journal", out);
  snprintf(errp, sizeof errp, "%s/err", dir);
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char args[600];
    snprintf(args, sizeof args,
             SMALL " %s --set map_max_rows=5000 --out %s 2>%s", bad[i], out,
             errp);
    /* the test's own map_max_rows comes first: a later --set wins */
    if (strstr(bad[i], "map_max_rows") != NULL)
      snprintf(args, sizeof args, SMALL " %s --out %s 2>%s", bad[i], out, errp);
    int rc = map(args);
    if (rc != 2)
      print_error("cylstab map %s: exit %d, expected 2\n", bad[i], rc);
    assert_int_equal(rc, 2);
    assert_false(grid_exists(out));
    assert_false(grid_exists(journal));
    assert_int_equal(grid_lines(errp), 1);
  }
  size_t len = 0;
  snprintf(out, sizeof out, "%s/one.csv", dir);
  char args[600];
  snprintf(args, sizeof args, SMALL " --par nu=2:3:0.1 --out %s 2>%s", out,
           errp);
  assert_int_equal(map(args), 2);
  char *err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "--par nu=2:3:0.1: 'nu' is the flow speed"));
  free(err);
  grid_rmdir(dir);
}

/* On a terminal (script(1) gives the run one), the bar is redrawn at most
 * 4 times a second (the first draw, then one per 0.25 s, and the last)
 * and says the time left; with --quiet there is none; off a terminal
 * neither. The run on a terminal is LONG's reference run (reference()):
 * its bar drawn over 4530 speeds and its wall time. */
static void progress_should_be_throttled_with_time_left(void **state) {
  (void)state;
  if (!have_script())
    support_unavailable("no script(1) (util-linux) to give the run a "
                        "terminal");
  char dir[64], cmd[1600], log[128], csv[128];
  reference();
  grid_tmpdir(dir, "cli_grid_tty");
  snprintf(log, sizeof log, "%s/tty.log", dir);
  snprintf(csv, sizeof csv, "%s/p.csv", dir);
  double wall = ref_wall;
  size_t len = 0;
  char *out = grid_slurp(ref_tty, &len);
  assert_non_null(out);
  size_t draws = 0;
  for (size_t i = 0; i < len; i++)
    draws += out[i] == '\r' && i + 1 < len && out[i + 1] == 'c';
  print_message("%zu redraws in %.2f s\n", draws, wall);
  assert_true(draws >= 2);
  assert_true((double)draws <= 2.0 + wall / 0.25);
  assert_non_null(strstr(out, " left"));
  /* the last draw once, with every row counted (the last speed used to be
   * drawn as final before its row was: two final bars) */
  const char *last = strstr(out, "speeds 4530/4530");
  assert_non_null(last);
  assert_null(strstr(last + 1, "speeds 4530/4530"));
  assert_non_null(strstr(out, "rows 15/15, speeds 4530/4530"));
  free(out);
  snprintf(cmd, sizeof cmd,
           "script -qefc \"%s map " SMALL " --par Jy=0.05:0.06:0.01 --quiet "
           "--out %s\" %s >/dev/null 2>&1",
           support_tool(), csv, log);
  assert_int_equal(grid_sh(cmd), 0);
  out = grid_slurp(log, &len);
  assert_null(strstr(out, "cylstab: map: ["));
  free(out);
  grid_rmdir(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(par_rows_should_equal_maps_run_with_set),
      cmocka_unit_test(par_threads_should_give_identical_csv),
      cmocka_unit_test(sigint_should_stop_and_resume_to_the_same_csv),
      cmocka_unit_test(damaged_journal_line_should_be_found_and_redone),
      cmocka_unit_test(forged_journal_records_should_be_redone),
      cmocka_unit_test(concurrent_resume_should_be_refused),
      cmocka_unit_test(full_disk_should_keep_the_rows_written),
      cmocka_unit_test(devices_should_get_no_journal),
      cmocka_unit_test(bad_par_should_exit_2_without_a_file),
      cmocka_unit_test(progress_should_be_throttled_with_time_left),
  };
  int failed = cmocka_run_group_tests(tests, NULL, NULL);
  if (ref_dir[0] != '\0')
    grid_rmdir(ref_dir);
  return failed;
}
