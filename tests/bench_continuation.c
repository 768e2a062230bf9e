/* Benchmark of the periodic-orbit continuation (run by `make bench`).
 *
 * continuation_default: the default branch of analyses/periodic_branch,
 * from a simulation at nu = 0.5 (beta = 0.01, the default parameters)
 * continued over nu in [0.5, 3.5] (it ends on the roll Hopf point near
 * nu = 2.876). continuation_nu1_both: the same branch from nu = 1 in both
 * directions (what AUTO-07p was timed on: issue of the two-parameter
 * curves). Timed: the continuation alone (the start orbit is solved
 * before the clock starts); the fastest of the repeats (the machine is
 * shared, the minimum is the least disturbed figure; `bench_continuation
 * R` runs R repeats, default 3). Reported: points on the branch (located
 * special points included), Newton solves (steps, retries, location of
 * special points, the end), KINSOL iterations in all and per solve,
 * evaluations of the model's right-hand side and of its Jacobian (each
 * step of a variational integration evaluates the Jacobian once), failed
 * steps retried, and the worst |mu_trivial - 1| over the branch. */
#include "cylstab/core/continuation.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The model with its evaluations counted. */
typedef struct counted {
  const cylstab_model *model;
  long rhs, jac;
} counted;

static int counted_rhs(double t, const double *y, double p, double *f,
                       void *user) {
  counted *c = user;
  c->rhs++;
  return cylstab_model_rhs(t, y, p, f, (void *)c->model);
}

static int counted_jac(double t, const double *y, double p, double *jac,
                       void *user) {
  counted *c = user;
  c->jac++;
  return cylstab_model_jac(t, y, p, jac, (void *)c->model);
}

/* One row: the branch through the orbit found from a simulation at nu0,
 * over [0.5, 3.5] in direction dir (0: both). */
static int bench_row(const char *name, const cylstab_params *par,
                     const cylstab_model *model, double nu0, int dir,
                     int repeats) {
  counted cnt = {model, 0, 0};
  cylstab_ode ode;
  cylstab_model_ode(model, nu0, &ode);
  ode.rhs = counted_rhs;
  ode.jac = counted_jac;
  ode.user = &cnt;
  cylstab_periodic_opts po;
  cylstab_periodic_opts_from_params(par, &po);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  cylstab_shooter *s = NULL;
  if (cylstab_shooter_create(&ode, &po, &s, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_continuation: %s\n", d.message);
    return 1;
  }
  const double y0[6] = {0, 0, 0, 0, 0.01, 0};
  cylstab_orbit start;
  memset(&start, 0, sizeof start);
  int st = cylstab_periodic_guess_sim(s, nu0, y0, &start, &d);
  if (st == CYLSTAB_OK)
    st = cylstab_periodic_solve(s, &start, &d);
  if (st != CYLSTAB_OK) {
    fprintf(stderr, "bench_continuation: start orbit: %s\n", d.message);
    cylstab_shooter_free(s);
    return 1;
  }
  cylstab_cont_opts co;
  cylstab_cont_opts_from_params(par, 0.5, 3.5, &co);
  co.direction = dir;
  double best = INFINITY;
  long rhs = 0, jac = 0;
  cylstab_branch br;
  memset(&br, 0, sizeof br);
  for (int r = 0; r < repeats; r++) {
    cylstab_branch_free(&br);
    long r0 = cnt.rhs, j0 = cnt.jac;
    double t0 = omp_get_wtime();
    st = cylstab_continue(s, &start, &co, &br, &d);
    double dt = omp_get_wtime() - t0;
    rhs = cnt.rhs - r0;
    jac = cnt.jac - j0;
    if (st != CYLSTAB_OK) {
      fprintf(stderr, "bench_continuation: %s\n", d.message);
      cylstab_branch_free(&br);
      cylstab_shooter_free(s);
      return 1;
    }
    if (dt < best)
      best = dt;
  }
  double worst = 0.0, nu_lo = start.p, nu_hi = start.p;
  size_t n_special = 0;
  for (size_t i = 0; i < br.n; i++) {
    worst = fmax(worst, br.pts[i].orbit.trivial_error);
    nu_lo = fmin(nu_lo, br.pts[i].orbit.p);
    nu_hi = fmax(nu_hi, br.pts[i].orbit.p);
    if (br.pts[i].type != CYLSTAB_PT_REGULAR)
      n_special++;
  }
  printf("%-22s %8.3f %7zu %7zu %7zu %7ld %7.2f %9ld %9ld %6zu %14.3g   "
         "nu %.4f..%.4f\n",
         name, best, br.n, n_special, br.solves, br.newton_iters,
         br.solves > 0 ? (double)br.newton_iters / (double)br.solves : 0.0, rhs,
         jac, br.failed_steps, worst, nu_lo, nu_hi);
  cylstab_branch_free(&br);
  cylstab_shooter_free(s);
  return 0;
}

int main(int argc, char **argv) {
  int repeats = argc > 1 ? atoi(argv[1]) : 3;
  if (repeats < 1) {
    fprintf(stderr, "usage: bench_continuation [REPEATS >= 1]\n");
    return 2;
  }
  cylstab_params par;
  cylstab_params_default(&par);
  cylstab_model model;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_model_init(&par, &model, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_continuation: %s\n", d.message);
    return 1;
  }
  printf("bench_continuation: default parameters, range 0.5..3.5, M = %ld "
         "segments, fastest of %d\n",
         par.shoot_segments, repeats);
  printf("%-22s %8s %7s %7s %7s %7s %7s %9s %9s %6s %14s\n", "row", "time_s",
         "points", "special", "solves", "newton", "per_sol", "rhs", "jac",
         "failed", "max|mu_triv-1|");
  int st = bench_row("continuation_default", &par, &model, 0.5, 0, repeats);
  if (st == 0)
    st = bench_row("continuation_nu1_both", &par, &model, 1.0, 0, repeats);
  return st;
}
