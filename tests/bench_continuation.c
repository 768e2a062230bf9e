/* Benchmark of the periodic-orbit continuation (run by `make bench`).
 *
 * The default branch of analyses/periodic_branch: from a simulation at
 * nu = 0.5 (beta = 0.01, the default parameters) continued over nu in
 * [0.5, 3.5] (it ends on the roll Hopf point near nu = 2.876). Timed: the
 * continuation alone (the start orbit is solved before the clock starts);
 * the fastest of REPEATS runs (the machine is shared, the minimum is the
 * least disturbed figure). Reported: points on the branch (located special
 * points included), Newton solves (steps, retries, location of special
 * points, the end) and KINSOL iterations per solve, failed steps retried,
 * and the worst |mu_trivial - 1| over the branch. */
#include "cylstab/core/continuation.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <string.h>

#define REPEATS 3

int main(void) {
  cylstab_params par;
  cylstab_params_default(&par);
  cylstab_model model;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_model_init(&par, &model, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_continuation: %s\n", d.message);
    return 1;
  }
  cylstab_ode ode;
  cylstab_model_ode(&model, 0.5, &ode);
  cylstab_periodic_opts po;
  cylstab_periodic_opts_from_params(&par, &po);
  cylstab_shooter *s = NULL;
  if (cylstab_shooter_create(&ode, &po, &s, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_continuation: %s\n", d.message);
    return 1;
  }
  const double y0[6] = {0, 0, 0, 0, 0.01, 0};
  cylstab_orbit start;
  memset(&start, 0, sizeof start);
  int st = cylstab_periodic_guess_sim(s, 0.5, y0, &start, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(s, &start, &d);
  if (st != CYLSTAB_OK) {
    fprintf(stderr, "bench_continuation: start orbit: %s\n", d.message);
    cylstab_shooter_free(s);
    return 1;
  }
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(&par, 0.5, 3.5, &co);
  double best = INFINITY;
  cylstab_branch br;
  memset(&br, 0, sizeof br);
  for (int r = 0; r < REPEATS; r++) {
    cylstab_branch_free(&br);
    double t0 = omp_get_wtime();
    st = cylstab_continue(s, &start, &co, &br, &d);
    double dt = omp_get_wtime() - t0;
    if (st != CYLSTAB_OK) {
      fprintf(stderr, "bench_continuation: %s\n", d.message);
      cylstab_branch_free(&br);
      cylstab_shooter_free(s);
      return 1;
    }
    if (dt < best)
      best = dt;
  }
  double worst = 0.0, nu_end = start.p;
  size_t n_special = 0;
  for (size_t i = 0; i < br.n; i++) {
    worst = fmax(worst, br.pts[i].orbit.trivial_error);
    nu_end = fmax(nu_end, br.pts[i].orbit.p);
    if (br.pts[i].type != CYLSTAB_PT_REGULAR)
      n_special++;
  }
  printf("bench_continuation: default branch, --from sim at nu 0.5, range "
         "0.5..3.5 (ends at nu %.4f: %s), M = %ld segments\n",
         nu_end, br.end_reason[1], par.shoot_segments);
  printf("%-22s %8s %8s %8s %8s %12s %8s %14s\n", "row", "time_s", "points",
         "special", "solves", "newton/solve", "failed", "max|mu_triv-1|");
  printf("%-22s %8.3f %8zu %8zu %8zu %12.2f %8zu %14.3g\n",
         "continuation_default", best, br.n, n_special, br.solves,
         br.solves > 0 ? (double)br.newton_iters / (double)br.solves : 0.0,
         br.failed_steps, worst);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
  return 0;
}
