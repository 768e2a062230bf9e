/* Benchmark of the regime chart (run by `make bench`): the default chart of
 * `make chart`, nu 1.0:3.5:0.01 x Jy 0.03:0.10:0.001, both sweeps (71 rows
 * of 251 speeds x 2 = 35 642 speed runs),
 *   - in the library (cylstab_mapgrid_run, an anonymous journal) on 1 and 2
 *     threads: wall time, rows per second, speed runs per second;
 *   - as programs, side by side in turn (threads, MPI, threads, MPI ...,
 *     the fastest of each kept): `cylstab map --threads 2` and `mpirun -n
 *     2 cylstab-mpi map` (CYLSTAB_MPI_BIN; the row is skipped without it),
 *     each writing the CSV, so that the ratio is the MPI engine's overhead
 *     (the launch by mpirun, MPI_Init, the rows sent to rank 0) on this
 *     machine; the two CSVs compared byte for byte.
 * The load average (/proc/loadavg) is printed beside every figure: the
 * machine is shared, and on a loaded machine wall times say little; the
 * CPU time (user + system: the process's own for the library rows, its
 * children's for the programs, mpirun and the ranks included) is printed
 * beside them, and with it the wall time the run would take on 2 idle
 * cores, cpu / 2 (a lower bound: the last rows leave a core idle).
 * Targets: under 15 s on 2 threads; MPI on 2 ranks within 10 % of 2
 * threads. */
#include "cylstab/core/journal.h"
#include "cylstab/cylinder/mapgrid.h"
#include "cylstab/cylinder/options.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define PROCESS_REPEATS 2
#define TARGET_2T_S 15.0
#define TARGET_MPI_RATIO 1.10
#define CHART_ARGS                                                             \
  "--nu 1.0:3.5:0.01 --par Jy=0.03:0.10:0.001 --sweep both --quiet"

static double cpu_self(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the children waited for so far. */
static double cpu_children(void) {
  struct rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  return (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The 1-minute load average. */
static double load(void) {
  double l = NAN;
  FILE *f = fopen("/proc/loadavg", "r");
  if (f != NULL) {
    if (fscanf(f, "%lf", &l) != 1)
      l = NAN;
    fclose(f);
  }
  return l;
}

static int chart_in_library(int threads, double *wall, double *cpu,
                            size_t *rows, size_t *points) {
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_map_opts o;
  cylstab_map_opts_from_params(&p, &o);
  o.nu_a = 1.0;
  o.nu_b = 3.5;
  o.nu_step = 0.01;
  o.sweep = CYLSTAB_SWEEP_BOTH;
  cylstab_mapgrid g;
  cylstab_mapgrid_init(&g);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_mapgrid_add_axis(&g, "Jy", 0.03, 0.10, 0.001,
                               (size_t)p.map_max_rows, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_mapgrid: %s\n", d.message);
    return 1;
  }
  cylstab_journal *j = NULL;
  if (cylstab_journal_open(NULL, "bench", g.n_rows, CYLSTAB_MAPGRID_FIELDS, 0,
                           &j, NULL, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_mapgrid: %s\n", d.message);
    return 1;
  }
  cylstab_mapgrid_run_opts ro = {threads, NULL, NULL, NULL};
  cylstab_mapgrid_report rep;
  double t0 = now_s(), c0 = cpu_self();
  int st = cylstab_mapgrid_run(&g, &p, &o, &ro, j, &rep, &d);
  *wall = now_s() - t0;
  *cpu = cpu_self() - c0;
  cylstab_mapgrid_report_free(&rep);
  cylstab_journal_free(j, 1);
  if (st != CYLSTAB_OK) {
    fprintf(stderr, "bench_mapgrid: %s\n", d.message);
    return 1;
  }
  *rows = g.n_rows;
  *points = g.n_rows * cylstab_map_points(&o);
  return 0;
}

/* Wall time of a shell command (and its CPU time in *cpu); -1 if it
 * failed. */
static double timed(const char *cmd, double *cpu) {
  double t0 = now_s(), c0 = cpu_children();
  int rc = system(cmd);
  double t = now_s() - t0;
  *cpu = cpu_children() - c0;
  return WIFEXITED(rc) && WEXITSTATUS(rc) == 0 ? t : -1.0;
}

static int same_file(const char *a, const char *b) {
  char cmd[600];
  snprintf(cmd, sizeof cmd, "cmp -s '%s' '%s'", a, b);
  int rc = system(cmd);
  return WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
}

int main(void) {
  printf("bench_mapgrid: the default chart nu 1.0:3.5:0.01 x Jy "
         "0.03:0.10:0.001, both sweeps\n");
  printf("%-22s %9s %8s %12s %6s %8s %10s\n", "engine", "wall_s", "rows/s",
         "speed_runs/s", "load", "cpu_s", "idle2_s");
  double wall[3] = {0, 0, 0}, cpu[3] = {0, 0, 0};
  size_t rows = 0, points = 0;
  const int threads[2] = {1, 2};
  for (int k = 0; k < 2; k++) {
    double l = load();
    if (chart_in_library(threads[k], &wall[k], &cpu[k], &rows, &points) != 0)
      return 1;
    printf("library, %d thread%s     %9.2f %8.2f %12.0f %6.2f %8.2f %10.2f\n",
           threads[k], threads[k] > 1 ? "s" : " ", wall[k],
           (double)rows / wall[k], (double)points / wall[k],
           0.5 * (l + load()), cpu[k], cpu[k] / 2.0);
  }
  printf("bench_mapgrid: 2 threads %.2f s (target < %.0f s: %s), speed-up "
         "%.2f over 1 thread\n",
         wall[1], TARGET_2T_S, wall[1] < TARGET_2T_S ? "met" : "NOT met",
         wall[0] / wall[1]);
  const char *tool = getenv("CYLSTAB_BIN");
  const char *mpi = getenv("CYLSTAB_MPI_BIN");
  if (tool == NULL || *tool == '\0')
    tool = "bin/cylstab";
  char dir[] = "/tmp/cylstab_bench_mapgrid_XXXXXX";
  if (mkdtemp(dir) == NULL)
    return 1;
  char csv_t[128], csv_m[128], cmd_t[800], cmd_m[800];
  snprintf(csv_t, sizeof csv_t, "%s/threads.csv", dir);
  snprintf(csv_m, sizeof csv_m, "%s/mpi.csv", dir);
  snprintf(cmd_t, sizeof cmd_t,
           "%s map " CHART_ARGS " --threads 2 --out %s 2>/dev/null", tool,
           csv_t);
  int have_mpi = mpi != NULL && *mpi != '\0' && access(mpi, X_OK) == 0;
  if (have_mpi)
    snprintf(cmd_m, sizeof cmd_m,
             "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
             "mpirun -n 2 %s map " CHART_ARGS " --out %s 2>/dev/null",
             mpi, csv_m);
  double best_t = INFINITY, best_m = INFINITY, load_t = NAN, load_m = NAN;
  double cpu_t = NAN, cpu_m = NAN, c;
  for (int r = 0; r < PROCESS_REPEATS; r++) {
    remove(csv_t);
    double l = load();
    double t = timed(cmd_t, &c);
    if (t < 0.0) {
      fprintf(stderr, "bench_mapgrid: %s failed\n", cmd_t);
      return 1;
    }
    if (t < best_t) {
      best_t = t;
      cpu_t = c;
      load_t = 0.5 * (l + load());
    }
    if (!have_mpi)
      continue;
    remove(csv_m);
    l = load();
    double m = timed(cmd_m, &c);
    if (m < 0.0) {
      fprintf(stderr, "bench_mapgrid: %s failed\n", cmd_m);
      return 1;
    }
    if (m < best_m) {
      best_m = m;
      cpu_m = c;
      load_m = 0.5 * (l + load());
    }
  }
  printf("cylstab map --threads 2 %9.2f %8.2f %12.0f %6.2f %8.2f %10.2f\n",
         best_t, (double)rows / best_t, (double)points / best_t, load_t, cpu_t,
         cpu_t / 2.0);
  if (have_mpi) {
    printf("mpirun -n 2 cylstab-mpi %9.2f %8.2f %12.0f %6.2f %8.2f %10.2f\n",
           best_m, (double)rows / best_m, (double)points / best_m, load_m,
           cpu_m, cpu_m / 2.0);
    int same = same_file(csv_t, csv_m);
    printf("bench_mapgrid: MPI on 2 ranks / 2 threads = %.3f in wall time "
           "(target <= %.2f: %s), %.3f in CPU time; the CSVs %s\n",
           best_m / best_t, TARGET_MPI_RATIO,
           best_m / best_t <= TARGET_MPI_RATIO ? "met" : "NOT met",
           cpu_m / cpu_t, same ? "byte-identical" : "DIFFER");
    if (!same)
      return 1;
  } else
    printf("bench_mapgrid: mpirun row skipped: no MPI (CYLSTAB_MPI_BIN)\n");
  remove(csv_t);
  remove(csv_m);
  rmdir(dir);
  return 0;
}
