/* Benchmark of the two models' cost (run by `make bench`).
 *
 * Side by side in one run:
 *   - the right-hand side and the Jacobian of system (10) and of the
 *     large-angle model, CPU time per call over states of a settled roll
 *     motion at nu = 2.28 (the same states for both: the large model's
 *     trajectory), the fastest of REPEATS rounds;
 *   - the default map (nu 0.5:3.5:0.01, both sweeps, 2 threads) of each
 *     model: process CPU time and wall time, the fastest of REPEATS, and
 *     the tau each integrated in all. The map's cost is the tau integrated
 *     times the cost of a step, so the CPU ratio is the product of the
 *     two ratios printed beside it (tau_ratio x per-tau cost ratio). */
#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/model_large.h"
#include "cylstab/cylinder/options.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define REPEATS 3
#define N_STATES 512
#define CALLS 400 /* passes over the states per round */

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int init(int kind, cylstab_params *p, cylstab_model *m) {
  cylstab_params_default(p);
  p->model = kind;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_model_init(p, m, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_model: %s\n", d.message);
    return 1;
  }
  return 0;
}

/* States along the large model's motion at nu from its default start
 * (RK4 at h, every 7th step kept past a transient of 200). */
static int states(const cylstab_model *m, double nu, double (*ys)[6]) {
  double y[6] = {0};
  cylstab_model_large_trivial_state(m, nu, y);
  y[CYLSTAB_GAMMA] = 0.1;
  const double h = 0.05;
  size_t kept = 0;
  for (long k = 0; kept < N_STATES; k++) {
    double k1[6], k2[6], k3[6], k4[6], t[6];
    if (cylstab_model_large_rhs(0, y, nu, k1, (void *)m) != 0)
      return 1;
    for (int i = 0; i < 6; i++)
      t[i] = y[i] + 0.5 * h * k1[i];
    if (cylstab_model_large_rhs(0, t, nu, k2, (void *)m) != 0)
      return 1;
    for (int i = 0; i < 6; i++)
      t[i] = y[i] + 0.5 * h * k2[i];
    if (cylstab_model_large_rhs(0, t, nu, k3, (void *)m) != 0)
      return 1;
    for (int i = 0; i < 6; i++)
      t[i] = y[i] + h * k3[i];
    if (cylstab_model_large_rhs(0, t, nu, k4, (void *)m) != 0)
      return 1;
    for (int i = 0; i < 6; i++)
      y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    if ((double)k * h > 200.0 && k % 7 == 0)
      memcpy(ys[kept++], y, sizeof y);
  }
  return 0;
}

/* CPU seconds per call of rhs (jac = 0) or the Jacobian (jac = 1). */
static double per_call(const cylstab_model *m, double nu, double (*ys)[6],
                       int jac) {
  double best = INFINITY, sink = 0.0;
  for (int r = 0; r < REPEATS; r++) {
    double t0 = cpu_now();
    for (int c = 0; c < CALLS; c++)
      for (size_t k = 0; k < N_STATES; k++) {
        double out[36];
        if (jac)
          cylstab_model_jac(0, ys[k], nu, out, (void *)m);
        else
          cylstab_model_rhs(0, ys[k], nu, out, (void *)m);
        sink += out[5];
      }
    double dt = (cpu_now() - t0) / (CALLS * (double)N_STATES);
    if (dt < best)
      best = dt;
  }
  if (!isfinite(sink))
    fprintf(stderr, "bench_model: a non-finite evaluation\n");
  return best;
}

typedef struct map_cost {
  double cpu, wall, tau;
} map_cost;

static int map_cost_of(const cylstab_model *m, const cylstab_params *p,
                       map_cost *out) {
  cylstab_map_opts o;
  cylstab_map_opts_from_params(p, &o);
  o.nu_a = 0.5;
  o.nu_b = 3.5;
  o.nu_step = 0.01;
  o.sweep = CYLSTAB_SWEEP_BOTH;
  o.threads = 2;
  out->cpu = out->wall = INFINITY;
  for (int r = 0; r < REPEATS; r++) {
    cylstab_map map;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    double c0 = cpu_now(), w0 = omp_get_wtime();
    int st = cylstab_map_run(m, &o, &map, &d);
    double c = cpu_now() - c0, w = omp_get_wtime() - w0;
    if (st != CYLSTAB_OK) {
      fprintf(stderr, "bench_model: map: %s\n", d.message);
      return 1;
    }
    out->tau = 0.0;
    for (size_t i = 0; i < map.n_nu; i++)
      out->tau += map.up[i].t_integrated + map.down[i].t_integrated;
    cylstab_map_free(&map);
    out->cpu = fmin(out->cpu, c);
    out->wall = fmin(out->wall, w);
  }
  return 0;
}

int main(void) {
  cylstab_params ps, pl;
  cylstab_model ms, ml;
  if (init(CYLSTAB_MODEL_SMALL, &ps, &ms) ||
      init(CYLSTAB_MODEL_LARGE, &pl, &ml))
    return 1;
  const double nu = 2.28;
  static double ys[N_STATES][6];
  if (states(&ml, nu, ys) != 0) {
    fprintf(stderr, "bench_model: the large model failed on its motion\n");
    return 1;
  }
  double rs = per_call(&ms, nu, ys, 0), rl = per_call(&ml, nu, ys, 0);
  double js = per_call(&ms, nu, ys, 1), jl = per_call(&ml, nu, ys, 1);
  printf("bench_model: cost per call at %d states of the large model's "
         "motion at nu = %g (CPU, fastest of %d)\n",
         N_STATES, nu, REPEATS);
  printf("%-10s %12s %12s %8s\n", "call", "small_ns", "large_ns", "ratio");
  printf("%-10s %12.1f %12.1f %8.2f\n", "rhs", 1e9 * rs, 1e9 * rl, rl / rs);
  printf("%-10s %12.1f %12.1f %8.2f\n", "jacobian", 1e9 * js, 1e9 * jl,
         jl / js);
  map_cost cs, cl;
  if (map_cost_of(&ms, &ps, &cs) != 0 || map_cost_of(&ml, &pl, &cl) != 0)
    return 1;
  printf("bench_model: the default map nu 0.5:3.5:0.01, both sweeps, 2 "
         "threads, of each model (fastest of %d)\n",
         REPEATS);
  printf("%-8s %10s %10s %12s %14s\n", "model", "cpu_s", "wall_s", "tau",
         "cpu_us/tau");
  printf("%-8s %10.3f %10.3f %12.0f %14.3f\n", "small", cs.cpu, cs.wall, cs.tau,
         1e6 * cs.cpu / cs.tau);
  printf("%-8s %10.3f %10.3f %12.0f %14.3f\n", "large", cl.cpu, cl.wall, cl.tau,
         1e6 * cl.cpu / cl.tau);
  printf("bench_model: large/small map CPU %.2f = tau %.2f x cost per tau "
         "%.2f\n",
         cl.cpu / cs.cpu, cl.tau / cs.tau,
         (cl.cpu / cl.tau) / (cs.cpu / cs.tau));
  return 0;
}
