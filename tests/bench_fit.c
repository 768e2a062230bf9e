/* Benchmark of the calibration (run by `make bench`), on 2 threads:
 *
 *   fit-2   the paper's procedure with mu free beside delta (the paper:
 *           "with mu assuming a different value, the value of delta will
 *           also change"): mu in [0.2, 10], delta in [10, 400], target the
 *           constant-roll -> beating edge at nu = 2.30; the fit alone (no
 *           profiles), then with the one-at-a-time profiles (--quick);
 *   fit-4   mu, delta, mass, Jy free, the Section-4 target of
 *           analyses/calibration (yaw-only 0.5-1.0, constant roll at
 *           2.28, the edge at 2.30, beating 2.32-3.0), the fit alone at
 *           the default budget;
 *   fit-4 large  the same on the large-angle model (model = large), the
 *           fit alone at the default budget (1000 evaluations: tens of
 *           minutes of CPU; CYLSTAB_BENCH_LARGE_FIT=0 leaves it out);
 * and, opt-in (CYLSTAB_BENCH_LHS=N, N > 0: they take tens of minutes), the
 * brute-force comparison:
 *   lhs-4   the best of N Latin-hypercube sets of the same four within the
 *           same bounds, evaluated with the same misfit, beside fit-4;
 *   fit-6   the full Section-4 fit: czs in [1, 4] and mys in [0.5, 2] free
 *           too (analyses/calibration/section4.ini);
 *   lhs-6   the best of N Latin-hypercube sets of those six, beside fit-6.
 *   mpi     as programs: `cylstab fit` on the paper's target
 *           (analyses/calibration/paper.ini, delta free, 100 evaluations,
 *           no profiles) with --threads 2, beside `mpirun -n 2
 *           cylstab-mpi fit` of the same with 1 and 2 threads per rank
 *           (CYLSTAB_MPI_BIN, which `make bench` passes; skipped without
 *           it): wall and CPU time (of the processes and their children),
 *           and whether --out is the same file;
 * Each row: evaluations, seconds per evaluation, wall and CPU time (of the
 * process: user + system of every thread), misfit. The comparison is of
 * the misfits as the search saw them (misfit_search; the rows show the
 * best set's misfit with every edge solved). The machine is shared: the
 * load average is printed with the rows. Measured figures:
 * analyses/calibration/README.md, section 4. */
#include "cylstab/cylinder/fit.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int load(const char *text, const cylstab_params *p,
                cylstab_fit_target *t) {
  char path[] = "/tmp/cylstab_bench_fit_XXXXXX";
  int fd = mkstemp(path);
  if (fd < 0)
    return -1;
  FILE *f = fdopen(fd, "w");
  fputs(text, f);
  fclose(f);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_fit_target_load(t, path, p, &d);
  remove(path);
  if (st != CYLSTAB_OK)
    fprintf(stderr, "bench_fit: %s\n", d.message);
  return st;
}

static void row(const char *name, const cylstab_fit_result *r, double cpu) {
  printf("%-28s %6zu evaluations  %.3f s/evaluation  wall %.1f s  cpu %.1f "
         "s  misfit %.6g (search %.6g)  %s\n",
         name, r->evaluations, r->seconds / (double)r->evaluations, r->seconds,
         cpu, r->best.misfit, r->misfit_search,
         r->best.reproduced ? "reproduced" : "not reproduced");
}

/* The fit of t beside the best of n Latin-hypercube sets of the same
 * bounds (seed 1, 2 threads); returns 0 or 1 on failure. */
static int compare(const char *what, const cylstab_fit_target *t,
                   const cylstab_params *p, double fit_search, size_t n,
                   cylstab_fit_result *r, cylstab_diag *d) {
  double c0 = cpu_s();
  if (cylstab_fit_sample(t, p, n, 1, 2, NULL, NULL, r, d) != CYLSTAB_OK)
    return 1;
  char name[64];
  snprintf(name, sizeof name, "lhs-%s (best of %zu)", what, n);
  row(name, r, cpu_s() - c0);
  printf("bench_fit: fit-%s misfit %.6g %s the best of %zu Latin-hypercube "
         "sets, %.6g (as the searches saw them)\n",
         what, fit_search, fit_search <= r->misfit_search ? "<=" : ">", n,
         r->misfit_search);
  return 0;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the children waited for so far (with theirs: mpirun's
 * ranks). */
static double cpu_children(void) {
  struct rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  return (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

/* Wall time of the shell command cmd, its CPU into *cpu; -1 if it
 * failed. */
static double timed(const char *cmd, double *cpu) {
  double t0 = now_s(), c0 = cpu_children();
  int rc = system(cmd);
  double t = now_s() - t0;
  *cpu = cpu_children() - c0;
  return WIFEXITED(rc) && WEXITSTATUS(rc) == 0 ? t : -1.0;
}

#define MPI_FIT_ARGS                                                           \
  "--target analyses/calibration/paper.ini --max-evals 100 --no-profiles "     \
  "--quiet"

/* `cylstab fit --threads 2` beside `mpirun -n 2 cylstab-mpi fit` (1 and 2
 * threads per rank); returns 0 or 1 on failure. */
static int mpi_rows(void) {
  const char *tool = getenv("CYLSTAB_BIN");
  const char *mpi = getenv("CYLSTAB_MPI_BIN");
  if (tool == NULL || *tool == '\0')
    tool = "bin/cylstab";
  if (mpi == NULL || *mpi == '\0' || access(mpi, X_OK) != 0) {
    printf("bench_fit: the mpi rows need CYLSTAB_MPI_BIN (make bench "
           "passes it when Open MPI is installed)\n");
    return 0;
  }
  char dir[] = "/tmp/cylstab_bench_fit_mpi_XXXXXX";
  if (mkdtemp(dir) == NULL)
    return 1;
  char cmd[1200], ref[128], out[128];
  snprintf(ref, sizeof ref, "%s/threads.ini", dir);
  snprintf(cmd, sizeof cmd,
           "%s fit " MPI_FIT_ARGS " --threads 2 --out %s "
           ">/dev/null",
           tool, ref);
  double cpu, wall = timed(cmd, &cpu);
  if (wall < 0.0) {
    fprintf(stderr, "bench_fit: %s failed\n", cmd);
    return 1;
  }
  printf("%-34s wall %.2f s  cpu %.2f s\n", "fit paper --threads 2", wall, cpu);
  int status = 0;
  for (int threads = 1; threads <= 2; threads++) {
    snprintf(out, sizeof out, "%s/mpi%d.ini", dir, threads);
    snprintf(cmd, sizeof cmd,
             "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
             "mpirun -n 2 %s fit " MPI_FIT_ARGS " --threads %d --out %s "
             ">/dev/null 2>&1",
             mpi, threads, out);
    double c, w = timed(cmd, &c);
    if (w < 0.0) {
      fprintf(stderr, "bench_fit: %s failed\n", cmd);
      status = 1;
      break;
    }
    snprintf(cmd, sizeof cmd, "cmp -s %s %s", ref, out);
    int rc = system(cmd);
    int same = WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
    char name[64];
    snprintf(name, sizeof name, "cylstab-mpi fit, 2 ranks x %d", threads);
    printf("%-34s wall %.2f s  cpu %.2f s  (x %.2f wall, x %.2f cpu)  --out "
           "%s\n",
           name, w, c, w / wall, c / cpu, same ? "the same" : "DIFFERS");
    if (!same)
      status = 1;
  }
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0)
    status = 1;
  return status;
}

static void load_average(void) {
  FILE *f = fopen("/proc/loadavg", "r");
  char buf[128] = "?";
  if (f != NULL) {
    if (fgets(buf, sizeof buf, f) == NULL)
      snprintf(buf, sizeof buf, "?\n");
    fclose(f);
  }
  printf("bench_fit: load average %s", buf);
}

int main(void) {
  /* rows as they come: the whole bench takes many minutes on a shared
   * machine, and a redirected stdout would hold them all to the end */
  setvbuf(stdout, NULL, _IOLBF, 0);
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t2, t4, t6;
  const char *section4 = "[observed]\nyaw-only = 0.5:1.0\nconstant-roll = "
                         "2.28\nedge.constant-roll.beating = 2.30\nbeating = "
                         "2.32:3.0\n";
  char text4[512], text6[512];
  snprintf(text4, sizeof text4,
           "[free]\nmu = 0.2:10\ndelta = 10:400\nmass = 1:6\nJy = "
           "0.02:0.15\n%s",
           section4);
  snprintf(text6, sizeof text6,
           "[free]\nmu = 0.2:10\ndelta = 10:400\nmass = 1:6\nJy = "
           "0.02:0.15\nczs = 1:4\nmys = 0.5:2\n%s",
           section4);
  if (load("[free]\nmu = 0.2:10\ndelta = 10:400\n[observed]\n"
           "edge.constant-roll.beating = 2.30\n",
           &p, &t2) != CYLSTAB_OK ||
      load(text4, &p, &t4) != CYLSTAB_OK || load(text6, &p, &t6) != CYLSTAB_OK)
    return 1;
  cylstab_fit_result *r = malloc(sizeof *r);
  if (r == NULL)
    return 1;
  cylstab_fit_opts o;
  cylstab_fit_opts_default(&o);
  o.threads = 2;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  load_average();
  if (mpi_rows() != 0) {
    free(r);
    return 1;
  }
  load_average();
  o.profiles = 0;
  double c0 = cpu_s();
  if (cylstab_fit_run(&t2, &p, &o, r, &d) != CYLSTAB_OK)
    goto fail;
  row("fit-2 (mu, delta)", r, cpu_s() - c0);
  o.profiles = 1;
  c0 = cpu_s();
  if (cylstab_fit_run(&t2, &p, &o, r, &d) != CYLSTAB_OK)
    goto fail;
  row("fit-2 with --quick profiles", r, cpu_s() - c0);
  load_average();
  o.profiles = 0;
  c0 = cpu_s();
  if (cylstab_fit_run(&t4, &p, &o, r, &d) != CYLSTAB_OK)
    goto fail;
  row("fit-4 (mu, delta, mass, Jy)", r, cpu_s() - c0);
  double fit4 = r->misfit_search;
  const char *large_env = getenv("CYLSTAB_BENCH_LARGE_FIT");
  if (large_env == NULL || strcmp(large_env, "0") != 0) {
    cylstab_params pl = p;
    pl.model = CYLSTAB_MODEL_LARGE;
    cylstab_fit_target t4l;
    if (load(text4, &pl, &t4l) != CYLSTAB_OK)
      goto fail;
    load_average();
    c0 = cpu_s();
    if (cylstab_fit_run(&t4l, &pl, &o, r, &d) != CYLSTAB_OK)
      goto fail;
    row("fit-4 on the large model", r, cpu_s() - c0);
    load_average();
  }
  const char *env = getenv("CYLSTAB_BENCH_LHS");
  size_t n = env != NULL ? (size_t)strtoul(env, NULL, 10) : 0;
  if (n > 0) {
    if (compare("4", &t4, &p, fit4, n, r, &d) != 0)
      goto fail;
    load_average();
    c0 = cpu_s();
    if (cylstab_fit_run(&t6, &p, &o, r, &d) != CYLSTAB_OK)
      goto fail;
    row("fit-6 (and czs, mys)", r, cpu_s() - c0);
    if (compare("6", &t6, &p, r->misfit_search, n, r, &d) != 0)
      goto fail;
  } else
    printf("bench_fit: the brute-force rows (lhs-4, fit-6, lhs-6) with "
           "CYLSTAB_BENCH_LHS=2000\n");
  load_average();
  free(r);
  return 0;
fail:
  fprintf(stderr, "bench_fit: %s\n", d.message);
  free(r);
  return 1;
}
