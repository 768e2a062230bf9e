/* Benchmarks of the stability work: wall-clock time per call of
 *  - the Hopf scan of the default model on nu in [0.2, 4] (grid step 0.005,
 *    refinement to 1e-10, l1 at each point),
 *  - the full stability query at nu = 2 (scan on [0.05, 5] plus following
 *    every pair),
 *  - the equilibrium search at nu = 2 (97 KINSOL starts),
 *  - one dgeev + characteristic polynomial + Routh array of the 6x6 Jacobian.
 * Figures only; nothing is asserted (speed is not a test). */
#include "cylstab/core/hopf.h"
#include "cylstab/cylinder/equilibria.h"
#include "cylstab/cylinder/stability.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void) {
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_model m;
  if (cylstab_model_init(&p, &m, NULL) != CYLSTAB_OK)
    return 1;
  cylstab_hopf_opts o;
  cylstab_hopf_opts_default(&o);
  cylstab_hopf_point hp[16];
  size_t nf = 0;
  int reps = 20;
  double t0 = now();
  for (int r = 0; r < reps; r++)
    if (cylstab_stability_hopf_model(&m, 0.2, 4.0, 0.005, &o, hp, 16, &nf,
                                     NULL) != CYLSTAB_OK)
      return 1;
  double t_scan = (now() - t0) / reps;
  cylstab_eigen_work *w = NULL;
  if (cylstab_eigen_work_create(6, &w, NULL) != CYLSTAB_OK)
    return 1;
  cylstab_stability_query *q = malloc(sizeof *q);
  if (q == NULL)
    return 1;
  t0 = now();
  for (int r = 0; r < reps; r++)
    if (cylstab_stability_query_run(&m, 2.0, 0.05, 5.0, 0.005, 1e-10, &o, w, q,
                                    NULL) != CYLSTAB_OK)
      return 1;
  double t_query = (now() - t0) / reps;
  cylstab_equilibria_opts eo;
  cylstab_equilibria_opts_default(&eo);
  cylstab_equilibrium eq[128];
  size_t ne = 0;
  t0 = now();
  for (int r = 0; r < reps; r++)
    if (cylstab_equilibria_model_find(&m, 2.0, -1.2, 1.2, 97, &eo, eq, 128, &ne,
                                      NULL, NULL) != CYLSTAB_OK)
      return 1;
  double t_eq = (now() - t0) / reps;
  int reps2 = 20000;
  double x[6];
  cylstab_model_trivial_state(&m, 2.0, x);
  cylstab_stability_report rep;
  t0 = now();
  for (int r = 0; r < reps2; r++)
    cylstab_stability_model(&m, 2.0, x, 1e-10, w, &rep, NULL);
  double t_lin = (now() - t0) / reps2;
  printf("bench_hopf: Hopf scan nu 0.2..4 step 0.005 (%zu points): %.2f ms\n",
         nf, 1e3 * t_scan);
  printf("bench_hopf: stability query at nu = 2: %.2f ms\n", 1e3 * t_query);
  printf("bench_hopf: equilibrium search, 97 starts (%zu found): %.2f ms\n", ne,
         1e3 * t_eq);
  printf("bench_hopf: eigen + charpoly + Routh (6x6): %.2f us\n", 1e6 * t_lin);
  free(q);
  cylstab_eigen_work_free(w);
  return 0;
}
