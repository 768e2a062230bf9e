/* Benchmark of the two-parameter torus curves (run by `make bench`).
 *
 * ns_curve_delta: the NS curve of the default branch through its first NS
 * point (nu ~ 2.548, where the torus window opens) in (nu, delta) over
 * delta in [10, 300], nu in [0.5, 3.5], options from the default
 * parameters (curve_*: q_scale |delta| = 88); ns_curve_Jy: the same in
 * (nu, Jy) over Jy in [0.03, 0.10]. Timed: the curve alone (the branch it
 * starts from is computed before the clock starts, and timed apart:
 * branch_default). Reported: points, corrections, Newton iterations in all
 * and per point, failed steps, how each direction ended, wall and CPU
 * seconds.
 *
 * naive_*: the alternative, one-parameter continuation at 30 equally
 * spaced values of KEY over the same range (each: the parameter set with
 * KEY = value, a simulation at nu = 1, the branch over [0.5, 3.5] in both
 * directions, its NS points located), wall and CPU, and the ratio naive /
 * curve. CYLSTAB_BENCH_NAIVE=N runs only N of the 30 values (spread over
 * the range) and scales the times by 30 / N, saying so on the row: the
 * full naive run takes minutes on a loaded machine.
 *
 * The machine is shared: `uptime` is printed beside the rows. */
#include "cylstab/core/continuation.h"
#include "cylstab/core/curve.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"
#include "cylstab/cylinder/parmodel.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The default branch of `continue --from sim --nu0 1 --nu 0.5:3.5` with
 * the parameter set par; the number of NS points into *n_ns. */
static int branch(const cylstab_params *par, cylstab_branch *br, size_t *n_ns) {
  cylstab_model model;
  cylstab_diag d;
  if (cylstab_model_init(par, &model, &d) != CYLSTAB_OK)
    return -1;
  cylstab_ode ode;
  cylstab_model_ode(&model, 1.0, &ode);
  cylstab_periodic_opts po;
  cylstab_periodic_opts_from_params(par, &po);
  cylstab_shooter *s = NULL;
  if (cylstab_shooter_create(&ode, &po, &s, &d) != CYLSTAB_OK)
    return -1;
  cylstab_orbit o;
  memset(&o, 0, sizeof o);
  const double y0[6] = {0, 0, 0, 0, 0.01, 0};
  int st = cylstab_periodic_guess_sim(s, 1.0, y0, &o, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(s, &o, &d);
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(par, 0.5, 3.5, &co);
  co.direction = 0;
  if (st == CYLSTAB_OK)
    st = cylstab_continue(s, &o, &co, br, &d);
  else
    memset(br, 0, sizeof *br);
  cylstab_shooter_free(s);
  *n_ns = 0;
  for (size_t i = 0; st == CYLSTAB_OK && i < br->n; i++)
    *n_ns += br->pts[i].type == CYLSTAB_PT_NS;
  return st;
}

typedef struct row {
  double wall, cpu;
  size_t points, corrections, failed;
  long iters;
  char ends[2][80];
} row;

static int curve_row(const cylstab_params *par, const cylstab_branch *br,
                     const char *key, double lo, double hi, row *r) {
  const cylstab_cont_point *ns = NULL;
  for (size_t i = 0; i < br->n; i++)
    if (br->pts[i].type == CYLSTAB_PT_NS &&
        (ns == NULL ||
         fabs(br->pts[i].orbit.p - 2.548) < fabs(ns->orbit.p - 2.548)))
      ns = &br->pts[i];
  if (ns == NULL)
    return -1;
  static cylstab_parmodel pm;
  cylstab_diag d;
  if (cylstab_parmodel_init(par, key, ns->orbit.p, &pm, &d) != CYLSTAB_OK)
    return -1;
  cylstab_curve_problem pb;
  memset(&pb, 0, sizeof pb);
  cylstab_model_ode(&pm.model, ns->orbit.p, &pb.ode);
  pb.ode.user = &pm;
  pb.set_q = cylstab_parmodel_set_q;
  pb.q = pm.q;
  cylstab_curve_opts co;
  cylstab_curve_opts_from_params(par, 0.5, 3.5, lo, hi, pm.q, &co);
  cylstab_curve c;
  double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
  int st = cylstab_curve_cycle(&pb, CYLSTAB_CURVE_NS, ns, &co, &c, &d);
  r->wall = now(CLOCK_MONOTONIC) - w0;
  r->cpu = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
  if (st != CYLSTAB_OK) {
    fprintf(stderr, "bench_curve: %s: %s\n", key, d.message);
    cylstab_curve_free(&c);
    return -1;
  }
  r->points = c.n;
  r->corrections = c.corrections;
  r->failed = c.failed_steps;
  r->iters = c.newton_iters;
  for (int k = 0; k < 2; k++) {
    snprintf(r->ends[k], sizeof r->ends[k], "%s",
             cylstab_curve_end_name(c.end[k]));
    if (c.end[k] == CYLSTAB_CURVE_END_FAILURE)
      fprintf(stderr, "bench_curve: %s direction %d: %s\n", key, k ? 1 : -1,
              c.end_reason[k]);
    else
      fprintf(stderr, "bench_curve: %s direction %d ended %s: %s\n", key,
              k ? 1 : -1, r->ends[k], c.end_reason[k]);
  }
  cylstab_curve_free(&c);
  return 0;
}

/* n of the 30 values of the naive sweep, spread over the range; the times
 * scaled to 30 values. */
static int naive_row(const cylstab_params *par, const char *key, double lo,
                     double hi, int n, double *wall, double *cpu,
                     size_t *ns_total) {
  *ns_total = 0;
  double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
  for (int i = 0; i < n; i++) {
    int j = n == 1 ? 0 : (int)lround(29.0 * i / (n - 1));
    cylstab_params p = *par;
    cylstab_diag d;
    if (cylstab_params_set_number(&p, key, lo + (hi - lo) * j / 29.0, &d) !=
        CYLSTAB_OK)
      return -1;
    cylstab_branch br;
    size_t k = 0;
    if (branch(&p, &br, &k) == CYLSTAB_OK)
      *ns_total += k;
    cylstab_branch_free(&br);
  }
  *wall = (now(CLOCK_MONOTONIC) - w0) * 30.0 / n;
  *cpu = (now(CLOCK_PROCESS_CPUTIME_ID) - c0) * 30.0 / n;
  return 0;
}

int main(void) {
  cylstab_params par;
  cylstab_params_default(&par);
  const char *env = getenv("CYLSTAB_BENCH_NAIVE");
  int n_naive = env != NULL ? atoi(env) : 30;
  if (n_naive < 1 || n_naive > 30)
    n_naive = 30;
  char load[128] = "?";
  FILE *f = fopen("/proc/loadavg", "r");
  if (f != NULL) {
    if (fgets(load, sizeof load, f) == NULL)
      snprintf(load, sizeof load, "?");
    fclose(f);
    load[strcspn(load, "\n")] = '\0';
  }
  printf("bench_curve (load average %s)\n", load);
  cylstab_branch br;
  size_t n_ns = 0;
  double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
  if (branch(&par, &br, &n_ns) != CYLSTAB_OK) {
    fprintf(stderr, "bench_curve: the default branch failed\n");
    return 1;
  }
  printf("  %-16s %3zu points, %zu NS, %.2f s wall, %.2f s CPU\n",
         "branch_default", br.n, n_ns, now(CLOCK_MONOTONIC) - w0,
         now(CLOCK_PROCESS_CPUTIME_ID) - c0);
  const struct {
    const char *name, *key;
    double lo, hi;
  } rows[] = {{"ns_curve_delta", "delta", 10.0, 300.0},
              {"ns_curve_Jy", "Jy", 0.03, 0.10}};
  int status = 0;
  for (size_t i = 0; i < 2; i++) {
    row r;
    memset(&r, 0, sizeof r);
    if (curve_row(&par, &br, rows[i].key, rows[i].lo, rows[i].hi, &r) != 0) {
      printf("  %-16s failed\n", rows[i].name);
      status = 1;
      continue;
    }
    printf("  %-16s %3zu points, %zu corrections, %ld Newton iterations "
           "(%.1f per point), %zu failed steps, ends %s/%s: %.2f s wall, "
           "%.2f s CPU\n",
           rows[i].name, r.points, r.corrections, r.iters,
           (double)r.iters / (double)(r.points > 0 ? r.points : 1), r.failed,
           r.ends[0], r.ends[1], r.wall, r.cpu);
    double nw = 0.0, nc = 0.0;
    size_t ns_total = 0;
    if (naive_row(&par, rows[i].key, rows[i].lo, rows[i].hi, n_naive, &nw, &nc,
                  &ns_total) != 0) {
      printf("  naive_%-10s failed\n", rows[i].key);
      status = 1;
      continue;
    }
    printf("  naive_%-10s 30 branches%s, %zu NS located in the %d run: "
           "%.2f s wall, %.2f s CPU; naive / curve = %.1f (CPU)\n",
           rows[i].key, n_naive < 30 ? " (times scaled from a subset)" : "",
           ns_total, n_naive, nw, nc, nc / r.cpu);
  }
  cylstab_branch_free(&br);
  return status;
}
