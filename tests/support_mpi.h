/* Helpers of the tests of bin/cylstab-mpi under mpirun (Open MPI),
 * test_cli_mpi.c and its slow cases slow/test_cli_mpi.c: the tools, the
 * grids, a rank's pid, a job of LONG stopped and resumed. Needs Open MPI:
 * CYLSTAB_MPI_BIN (set by `make test` when mpicc and mpirun are there)
 * names the tool; without it every case is skipped, saying "no MPI" (a
 * failure under CI=true). As root Open MPI refuses to start unless
 * OMPI_ALLOW_RUN_AS_ROOT and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM are 1;
 * need_mpi() sets them. Include after <cmocka.h>, support.h and
 * support_grid.h. */
#ifndef CYLSTAB_TESTS_SUPPORT_MPI_H
#define CYLSTAB_TESTS_SUPPORT_MPI_H

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SMALL                                                                  \
  "--nu 2.4:2.7:0.05 --sweep both --par Jy=0.05:0.07:0.005 --par "             \
  "mu=1.9:2.1:0.1"
/* Long enough to be stopped part-way on 2 ranks (21 rows of 151 speeds x
 * 2 sweeps). */
#define LONG "--nu 1.5:3.0:0.01 --sweep both --par Jy=0.05:0.07:0.001"
/* No test job may hang the suite. */
#define TIMEOUT "timeout -k 5 180 "

static inline const char *mpi_tool(void) {
  const char *b = getenv("CYLSTAB_MPI_BIN");
  return b != NULL ? b : "";
}

/* The MPI tool and mpirun are there (else the case is skipped, or fails
 * under CI: support_unavailable); sets what Open MPI needs to start. */
static inline void need_mpi(void) {
  if (mpi_tool()[0] == '\0' || access(mpi_tool(), X_OK) != 0 ||
      grid_sh("command -v mpirun >/dev/null 2>&1") != 0)
    support_unavailable("no MPI (CYLSTAB_MPI_BIN and mpirun; make mpi-deps "
                        "installs Open MPI)");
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
}

static inline int mpirun(int ranks, const char *args) {
  char cmd[1600];
  snprintf(cmd, sizeof cmd, TIMEOUT "mpirun -n %d --oversubscribe %s map %s",
           ranks, mpi_tool(), args);
  return grid_sh(cmd);
}

static inline int serial(const char *args) {
  char cmd[1600];
  snprintf(cmd, sizeof cmd, "%s map %s", support_tool(), args);
  return grid_sh(cmd);
}

/* The pid of the process of MPI rank `rank` among the children of mpirun
 * (it starts the ranks itself on one machine; each has its rank in
 * OMPI_COMM_WORLD_RANK); -1 if not found yet. */
static inline pid_t rank_pid(pid_t mpirun_pid, int rank) {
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

/* Jobs of SMALL on ranks[k] ranks of threads[k] threads each (k < n):
 * each writes the serial tool's file, with the rows-per-rank note and the
 * summary once (rank 0's), not once per rank. */
static inline void mpi_ranks_should_match_serial(const int *ranks,
                                                 const int *threads, size_t n) {
  char dir[64], ref[128], out[128], args[1200];
  grid_tmpdir(dir, "cli_mpi");
  snprintf(ref, sizeof ref, "%s/serial.csv", dir);
  snprintf(args, sizeof args, SMALL " --out %s 2>/dev/null", ref);
  assert_int_equal(serial(args), 0);
  for (size_t k = 0; k < n; k++) {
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

/* The serial tool's CSV of LONG (2 threads) into ref, in dir. */
static inline void mpi_long_reference(const char *dir, char *ref, size_t cap) {
  char args[1200];
  snprintf(ref, cap, "%s/serial.csv", dir);
  snprintf(args, sizeof args, LONG " --threads 2 --out %s 2>/dev/null", ref);
  assert_int_equal(serial(args), 0);
}

/* Ways to stop a job of LONG on 2 ranks once its journal holds two rows,
 * and how it is resumed. */
enum mpi_stop {
  MPI_KILL_RANK1, /* SIGKILL to rank 1, resumed on 3 ranks */
  MPI_TERM_RANK0, /* SIGTERM to rank 0, resumed by the serial tool */
  MPI_TERM_MPIRUN /* SIGTERM to mpirun, resumed by the serial tool */
};

/* Stop a job of LONG (in dir) the way k says, check what is left (no
 * CSV, a journal of at least one row, rank 0's last words for SIGTERM to
 * rank 0), resume it and compare with ref, the serial tool's CSV. */
static inline void mpi_stop_and_resume(const char *dir, const char *ref,
                                       enum mpi_stop k) {
  char csv[128], journal[160], args[1200], cmd[1600];
  snprintf(csv, sizeof csv, "%s/job.csv", dir);
  snprintf(journal, sizeof journal, "%s.journal", csv);
  snprintf(cmd, sizeof cmd,
           "mpirun -n 2 --oversubscribe %s map " LONG
           " --out %s >%s/job.out 2>%s/job.err",
           mpi_tool(), csv, dir, dir);
  pid_t pid = grid_spawn(cmd);
  int ok = grid_wait_lines(journal, 3, pid, 120.0);
  if (!ok)
    print_error("the job ended before its journal had two rows\n");
  assert_true(ok);
  if (k != MPI_TERM_MPIRUN) {
    pid_t r = rank_pid(pid, k == MPI_KILL_RANK1 ? 1 : 0);
    assert_true(r > 0);
    assert_int_equal(kill(r, k == MPI_KILL_RANK1 ? SIGKILL : SIGTERM), 0);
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
  if (k == MPI_TERM_RANK0 && !said)
    print_error("stderr: %s\n", err);
  if (k == MPI_TERM_RANK0)
    assert_true(said);
  if (k == MPI_TERM_MPIRUN && !said)
    print_message("(mpirun did not pass on rank 0's last words)\n");
  free(err);
  snprintf(args, sizeof args, LONG " --resume --out %s 2>%s/resume.err", csv,
           dir);
  int rc = k == MPI_KILL_RANK1 ? mpirun(3, args) : serial(args);
  assert_int_equal(rc, 0);
  grid_assert_same_file(ref, csv);
  assert_false(grid_exists(journal));
  remove(csv);
}

#endif
