/* bin/cylstab-mpi under mpirun (Open MPI), run as programs: rank 0 writes
 * the CSV of the serial tool byte for byte on 1, 2 and 3 ranks (3 on two
 * cores: --oversubscribe), threads per rank included; a job whose rank 1 is
 * killed (SIGKILL) or which is stopped (SIGTERM to mpirun) leaves the rows
 * done in its journal and a resume, under MPI or not, writes the CSV of an
 * uninterrupted run; bad input is refused by rank 0 alone, once, with exit
 * 2 and no file, also when only rank 0 can see it (an existing journal);
 * a row whose solver fails is reported with its rank, the others kept.
 *
 * Needs Open MPI: CYLSTAB_MPI_BIN (set by `make test` when mpicc and
 * mpirun are there) names the tool; without it every case says "skipped:
 * no MPI". As root Open MPI refuses to start unless OMPI_ALLOW_RUN_AS_ROOT
 * and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM are 1; the tests set them. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"
#include "support_grid.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SMALL                                                                  \
  "--nu 2.4:2.7:0.05 --sweep both --par Jy=0.05:0.07:0.005 --par "            \
  "mu=1.9:2.1:0.1"
/* Long enough to be stopped part-way on 2 ranks (21 rows of 151 speeds x
 * 2 sweeps). */
#define LONG "--nu 1.5:3.0:0.01 --sweep both --par Jy=0.05:0.07:0.001"
/* No test job may hang the suite. */
#define TIMEOUT "timeout -k 5 180 "

static const char *mpi_tool(void) {
  const char *b = getenv("CYLSTAB_MPI_BIN");
  return b != NULL ? b : "";
}

/* 1 if the MPI tool and mpirun are there; else says so and skips. */
static int have_mpi(void) {
  if (mpi_tool()[0] == '\0' || access(mpi_tool(), X_OK) != 0 ||
      grid_sh("command -v mpirun >/dev/null 2>&1") != 0) {
    print_message("skipped: no MPI\n");
    return 0;
  }
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  /* Under `make asan`: Open MPI leaves its own allocations at exit (in
   * libopen-pal, libmpi and the components it loads and unloads, whose
   * frames LeakSanitizer cannot even name), none of them ours; leak
   * detection is off for the ranks, every other check of ASan stays on
   * (our code's leaks are checked by the threaded tests of the same
   * paths). */
  const char *asan = getenv("ASAN_OPTIONS");
  char opts[512];
  snprintf(opts, sizeof opts, "%s%sdetect_leaks=0", asan != NULL ? asan : "",
           asan != NULL && *asan != '\0' ? ":" : "");
  setenv("ASAN_OPTIONS", opts, 1);
  return 1;
}

static int mpirun(int ranks, const char *args) {
  char cmd[1600];
  snprintf(cmd, sizeof cmd,
           TIMEOUT "mpirun -n %d --oversubscribe %s map %s", ranks,
           mpi_tool(), args);
  return grid_sh(cmd);
}

static int serial(const char *args) {
  char cmd[1600];
  snprintf(cmd, sizeof cmd, "%s map %s", support_tool(), args);
  return grid_sh(cmd);
}

/* 1, 2, 3 ranks (and 2 ranks of 2 threads): the serial tool's file. */
static void mpi_ranks_should_write_the_serial_csv(void **state) {
  (void)state;
  if (!have_mpi())
    skip();
  char dir[64], ref[128], out[128], args[1200];
  grid_tmpdir(dir, "cli_mpi");
  snprintf(ref, sizeof ref, "%s/serial.csv", dir);
  snprintf(args, sizeof args, SMALL " --out %s 2>/dev/null", ref);
  assert_int_equal(serial(args), 0);
  const int ranks[] = {1, 2, 3, 2}, threads[] = {1, 1, 1, 2};
  for (int k = 0; k < 4; k++) {
    snprintf(out, sizeof out, "%s/n%d_t%d.csv", dir, ranks[k], threads[k]);
    snprintf(args, sizeof args, SMALL " --threads %d --out %s 2>%s/err",
             threads[k], out, dir);
    int rc = mpirun(ranks[k], args);
    if (rc != 0)
      print_error("mpirun -n %d: exit %d\n", ranks[k], rc);
    assert_int_equal(rc, 0);
    grid_assert_same_file(ref, out);
    char errp[128];
    snprintf(errp, sizeof errp, "%s/err", dir);
    size_t len = 0;
    char *err = grid_slurp(errp, &len);
    assert_non_null(strstr(err, "rows computed per rank"));
    /* the summary once (rank 0), not once per rank */
    const char *first = strstr(err, "Jy=0.05, mu=1.9: ");
    assert_non_null(first);
    assert_null(strstr(first + 1, "Jy=0.05, mu=1.9: "));
    free(err);
  }
  grid_rmdir(dir);
}

/* The pid of the process of MPI rank `rank` among the children of mpirun
 * (it starts the ranks itself on one machine; each has its rank in
 * OMPI_COMM_WORLD_RANK); -1 if not found yet. */
static pid_t rank_pid(pid_t mpirun_pid, int rank) {
  DIR *d = opendir("/proc");
  if (d == NULL)
    return -1;
  char want[48];
  snprintf(want, sizeof want, "OMPI_COMM_WORLD_RANK=%d", rank);
  pid_t found = -1;
  struct dirent *e;
  while (found < 0 && (e = readdir(d)) != NULL) {
    char *end;
    long pid = strtol(e->d_name, &end, 10);
    if (*end != '\0' || pid <= 0)
      continue;
    char path[64], buf[512];
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    FILE *f = fopen(path, "r");
    if (f == NULL)
      continue;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    const char *rp = strrchr(buf, ')');
    long ppid = 0;
    char st;
    if (rp == NULL || sscanf(rp + 1, " %c %ld", &st, &ppid) != 2 ||
        ppid != (long)mpirun_pid)
      continue;
    /* /proc files have no size: read to the end */
    snprintf(path, sizeof path, "/proc/%ld/environ", pid);
    f = fopen(path, "rb");
    if (f == NULL)
      continue;
    char env[65536];
    size_t len = fread(env, 1, sizeof env - 1, f);
    fclose(f);
    env[len] = '\0';
    for (size_t i = 0; i < len; i += strlen(env + i) + 1)
      if (strcmp(env + i, want) == 0)
        found = (pid_t)pid;
  }
  closedir(d);
  return found;
}

/* A job stopped part-way, then resumed: by SIGKILL of rank 1 (mpirun then
 * ends the job; rank 0 keeps what it journaled), resumed on 3 ranks; by
 * SIGTERM to rank 0 (it says how far it got, then dies of it, and mpirun
 * ends the job), and by SIGTERM to mpirun (which passes it to the ranks;
 * what rank 0 says then may not reach mpirun's standard error, as mpirun
 * is going down), both resumed by the serial tool. Each ends with the
 * serial file. */
static void mpi_job_stopped_should_resume_to_the_same_csv(void **state) {
  (void)state;
  if (!have_mpi())
    skip();
  char dir[64], ref[128], csv[128], journal[160], args[1200], cmd[1600];
  grid_tmpdir(dir, "cli_mpi");
  snprintf(ref, sizeof ref, "%s/serial.csv", dir);
  snprintf(csv, sizeof csv, "%s/job.csv", dir);
  snprintf(journal, sizeof journal, "%s.journal", csv);
  snprintf(args, sizeof args, LONG " --threads 2 --out %s 2>/dev/null", ref);
  assert_int_equal(serial(args), 0);
  for (int k = 0; k < 3; k++) {
    snprintf(cmd, sizeof cmd,
             "mpirun -n 2 --oversubscribe %s map " LONG
             " --out %s >%s/job.out 2>%s/job.err",
             mpi_tool(), csv, dir, dir);
    pid_t pid = grid_spawn(cmd);
    int ok = grid_wait_lines(journal, 3, pid, 120.0);
    if (!ok)
      print_error("the job ended before its journal had two rows\n");
    assert_true(ok);
    if (k < 2) {
      pid_t r = rank_pid(pid, k == 0 ? 1 : 0);
      assert_true(r > 0);
      assert_int_equal(kill(r, k == 0 ? SIGKILL : SIGTERM), 0);
    } else
      assert_int_equal(kill(pid, SIGTERM), 0);
    int status = grid_wait(pid);
    assert_false(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    assert_false(grid_exists(csv));
    size_t kept = grid_lines(journal) - 1;
    assert_true(kept >= 1);
    char errp[128];
    snprintf(errp, sizeof errp, "%s/job.err", dir);
    size_t len = 0;
    char *err = grid_slurp(errp, &len);
    int said = err != NULL && strstr(err, "interrupted (SIGTERM)") != NULL;
    if (k == 1 && !said)
      print_error("stderr: %s\n", err);
    if (k == 1)
      assert_true(said);
    if (k == 2 && !said)
      print_message("(mpirun did not pass on rank 0's last words)\n");
    free(err);
    snprintf(args, sizeof args, LONG " --resume --out %s 2>%s/resume.err", csv,
             dir);
    int rc = k == 0 ? mpirun(3, args) : serial(args);
    assert_int_equal(rc, 0);
    grid_assert_same_file(ref, csv);
    assert_false(grid_exists(journal));
    remove(csv);
  }
  grid_rmdir(dir);
}

/* Bad input: rank 0 says it once, every rank stops, exit 2, no file; an
 * existing journal (which only rank 0 looks at) the same, without a hang;
 * a rank without a thread to compute on (OMP_THREAD_LIMIT=1) likewise. */
static void mpi_bad_input_should_exit_2_once(void **state) {
  (void)state;
  if (!have_mpi())
    skip();
  char dir[64], out[128], errp[128], args[1200];
  grid_tmpdir(dir, "cli_mpi_bad");
  snprintf(out, sizeof out, "%s/bad.csv", dir);
  snprintf(errp, sizeof errp, "%s/err", dir);
  const char *bad[] = {"--par nu=2:3:0.1",
                       "--par Jy=0.03:0.1:0.001 --set map_max_rows=10"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(args, sizeof args, "--nu 2.4:2.7:0.05 %s --out %s 2>%s", bad[i],
             out, errp);
    int rc = mpirun(2, args);
    if (rc != 2)
      print_error("%s: exit %d\n", bad[i], rc);
    assert_int_equal(rc, 2);
    assert_false(grid_exists(out));
    /* one line of ours (mpirun adds its own note on the exit code) */
    char cmd[300];
    snprintf(cmd, sizeof cmd, "test $(grep -c '^cylstab' %s) = 1", errp);
    assert_int_equal(grid_sh(cmd), 0);
  }
  /* no thread to compute with (rank 0 talks on one, computes on the
   * others): refused, and the journal of a run that did nothing removed */
  char cmd[1400], journal0[160];
  snprintf(journal0, sizeof journal0, "%s.journal", out);
  snprintf(cmd, sizeof cmd,
           "OMP_THREAD_LIMIT=1 " TIMEOUT "mpirun -n 2 --oversubscribe %s map "
           SMALL " --out %s 2>%s",
           mpi_tool(), out, errp);
  assert_int_equal(grid_sh(cmd), 2);
  assert_false(grid_exists(out));
  assert_false(grid_exists(journal0));
  size_t len0 = 0;
  char *err0 = grid_slurp(errp, &len0);
  assert_non_null(strstr(err0, "OMP_THREAD_LIMIT"));
  free(err0);
  /* a journal in the way */
  char journal[160];
  snprintf(journal, sizeof journal, "%s.journal", out);
  FILE *f = fopen(journal, "w");
  fputs("not a journal\n", f);
  fclose(f);
  snprintf(args, sizeof args, SMALL " --out %s 2>%s", out, errp);
  assert_int_equal(mpirun(2, args), 2);
  assert_false(grid_exists(out));
  size_t len = 0;
  char *err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "--resume"));
  free(err);
  snprintf(args, sizeof args, SMALL " --resume --out %s 2>%s", out, errp);
  assert_int_equal(mpirun(2, args), 2);
  err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "not a cylstab journal"));
  free(err);
  grid_rmdir(dir);
}

/* A row whose solver fails on some rank is reported with the row and the
 * rank; the rows that succeed are in the journal; exit 1, no CSV. */
static void mpi_failing_row_should_be_reported_with_its_rank(void **state) {
  (void)state;
  if (!have_mpi())
    skip();
  char dir[64], out[128], errp[128], args[1200];
  grid_tmpdir(dir, "cli_mpi_fail");
  snprintf(out, sizeof out, "%s/f.csv", dir);
  snprintf(errp, sizeof errp, "%s/err", dir);
  snprintf(args, sizeof args,
           "--nu 2.4:2.45:0.05 --set delta=1e-12 --par "
           "diverge_bound=10:1e300:5e299 --out %s 2>%s",
           out, errp);
  assert_int_equal(mpirun(2, args), 1);
  assert_false(grid_exists(out));
  size_t len = 0;
  char *err = grid_slurp(errp, &len);
  assert_non_null(strstr(err, "a row failed on rank "));
  assert_non_null(strstr(err, ": diverge_bound=5e+299: "));
  assert_non_null(strstr(err, "2 of 3 rows failed"));
  free(err);
  char journal[160];
  snprintf(journal, sizeof journal, "%s.journal", out);
  assert_int_equal(grid_lines(journal), 2); /* header and row 0 */
  grid_rmdir(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(mpi_ranks_should_write_the_serial_csv),
      cmocka_unit_test(mpi_job_stopped_should_resume_to_the_same_csv),
      cmocka_unit_test(mpi_bad_input_should_exit_2_once),
      cmocka_unit_test(mpi_failing_row_should_be_reported_with_its_rank),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
