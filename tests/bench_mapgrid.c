/* Benchmark of the regime chart (run by `make bench`): the default chart of
 * `make chart`, nu 1.0:3.5:0.01 x Jy 0.03:0.10:0.001, both sweeps (71 rows
 * of 251 speeds x 2 = 35 642 speed runs),
 *   - in the library on 1 thread (row by row) and on 2 (cylstab_mapgrid_run,
 *     an anonymous journal): wall time, rows per second, speed runs per
 *     second;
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
 * The 1-thread row computes the rows one by one (cylstab_mapgrid_run_row,
 * what cylstab_mapgrid_run does on one thread) and takes each row's CPU
 * time (CLOCK_THREAD_CPUTIME_ID, which other processes' load hardly
 * changes); from them, the wall time of the threads' schedule on 2 idle
 * cores: rows handed out in row order to whichever thread is free
 * (OpenMP's schedule(dynamic, 1) of cylstab_mapgrid_run), its last rows
 * included: the figure the 15 s target is judged on when the machine is
 * shared.
 * The engine's fixed cost (mpirun's launch, MPI_Init and MPI_Finalize) is
 * measured apart on a grid of 2 rows of one speed, MPI against threads,
 * and added to that schedule for the MPI ratio on 2 idle cores: at most
 * its wall time on the loaded machine, at least its CPU time over 2 cores.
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
#define TINY_ARGS "--nu 2.4:2.41:0.01 --par Jy=0.05:0.051:0.001 --quiet"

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

static double cpu_thread(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The chart's rows one after the other on this thread, each row's CPU time
 * in row_cpu[] (n_rows of them, malloc'd). */
static int chart_by_rows(double *wall, double *cpu, size_t *rows,
                         size_t *points, double **row_cpu) {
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
  *row_cpu = malloc(g.n_rows * sizeof **row_cpu);
  if (*row_cpu == NULL)
    return 1;
  double t0 = now_s(), c0 = cpu_self();
  for (size_t r = 0; r < g.n_rows; r++) {
    char *fields[CYLSTAB_MAPGRID_FIELDS];
    double r0 = cpu_thread();
    if (cylstab_mapgrid_run_row(&g, &p, &o, r, 1, fields, &d) != CYLSTAB_OK) {
      fprintf(stderr, "bench_mapgrid: %s\n", d.message);
      return 1;
    }
    (*row_cpu)[r] = cpu_thread() - r0;
    cylstab_mapgrid_fields_free(fields);
  }
  *wall = now_s() - t0;
  *cpu = cpu_self() - c0;
  *rows = g.n_rows;
  *points = g.n_rows * cylstab_map_points(&o);
  return 0;
}

/* The end of n rows of the given costs handed out in order to whichever
 * of k workers is free first (k <= 8). */
static double makespan(const double *cost, size_t n, int k) {
  double busy[8] = {0};
  for (size_t r = 0; r < n; r++) {
    int w = 0;
    for (int i = 1; i < k; i++)
      if (busy[i] < busy[w])
        w = i;
    busy[w] += cost[r];
  }
  double end = 0.0;
  for (int i = 0; i < k; i++)
    end = busy[i] > end ? busy[i] : end;
  return end;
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
  double *row_cpu = NULL;
  for (int k = 0; k < 2; k++) {
    double l = load();
    if ((k == 0 ? chart_by_rows(&wall[k], &cpu[k], &rows, &points, &row_cpu)
                : chart_in_library(threads[k], &wall[k], &cpu[k], &rows,
                                   &points)) != 0)
      return 1;
    printf("library, %d thread%s     %9.2f %8.2f %12.0f %6.2f %8.2f %10.2f\n",
           threads[k], threads[k] > 1 ? "s" : " ", wall[k],
           (double)rows / wall[k], (double)points / wall[k], 0.5 * (l + load()),
           cpu[k], cpu[k] / 2.0);
  }
  double sum = 0.0, longest = 0.0;
  for (size_t r = 0; r < rows; r++) {
    sum += row_cpu[r];
    longest = row_cpu[r] > longest ? row_cpu[r] : longest;
  }
  double idle2 = makespan(row_cpu, rows, 2);
  free(row_cpu);
  printf("bench_mapgrid: 2 threads %.2f s wall at load %.2f (target < %.0f "
         "s: %s there), speed-up %.2f over 1 thread\n",
         wall[1], load(), TARGET_2T_S,
         wall[1] < TARGET_2T_S ? "met" : "NOT met", wall[0] / wall[1]);
  printf("bench_mapgrid: rows' CPU times %.2f s in all (longest row %.3f s); "
         "their schedule on 2 threads of 2 idle cores ends at %.2f s "
         "(target < %.0f s: %s)\n",
         sum, longest, idle2, TARGET_2T_S,
         idle2 < TARGET_2T_S ? "met" : "NOT met");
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
    /* the engine's fixed cost alone: a grid of 2 rows of one speed, the
     * same two ways (fastest of 3 each) */
    snprintf(cmd_t, sizeof cmd_t,
             "%s map " TINY_ARGS " --threads 2 --out %s 2>/dev/null", tool,
             csv_t);
    snprintf(cmd_m, sizeof cmd_m,
             "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
             "mpirun -n 2 %s map " TINY_ARGS " --out %s 2>/dev/null",
             mpi, csv_m);
    double tiny_t = INFINITY, tiny_m = INFINITY, ctiny_t = NAN, ctiny_m = NAN;
    double l0 = load();
    for (int r = 0; r < 3; r++) {
      remove(csv_t);
      remove(csv_m);
      double t = timed(cmd_t, &c), ct = c, m = timed(cmd_m, &c);
      if (t < 0.0 || m < 0.0) {
        fprintf(stderr, "bench_mapgrid: the 2-row grid failed\n");
        return 1;
      }
      if (t < tiny_t) {
        tiny_t = t;
        ctiny_t = ct;
      }
      if (m < tiny_m) {
        tiny_m = m;
        ctiny_m = c;
      }
    }
    /* on idle cores the fixed cost takes at most its wall time here and at
     * least its CPU time over the 2 cores */
    double fixed = tiny_m - tiny_t, fixed_cpu = ctiny_m - ctiny_t;
    double hi = (idle2 + fixed) / idle2, lo = (idle2 + 0.5 * fixed_cpu) / idle2;
    printf("bench_mapgrid: MPI's fixed cost (mpirun, MPI_Init, MPI_Finalize: "
           "a 2-row grid of one speed) %.2f s wall at load %.2f, %.2f s CPU "
           "beyond the threaded tool's; added to the 2-idle-core schedule "
           "(%.2f s): MPI / threads between %.3f and %.3f (target <= %.2f: "
           "%s)\n",
           fixed, 0.5 * (l0 + load()), fixed_cpu, idle2, lo, hi,
           TARGET_MPI_RATIO,
           hi <= TARGET_MPI_RATIO   ? "met"
           : lo <= TARGET_MPI_RATIO ? "met at the low end, not at the high"
                                    : "NOT met");
  } else
    printf("bench_mapgrid: mpirun row skipped: no MPI (CYLSTAB_MPI_BIN)\n");
  remove(csv_t);
  remove(csv_m);
  rmdir(dir);
  return 0;
}
