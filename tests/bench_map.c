/* Benchmark of the regime map (run by `make bench`).
 *
 * Side by side in one run, on 1 and 2 threads:
 *   - the default map: nu 0.5:3.5:0.01, both sweeps (602 speed runs),
 *     warm starts, secant predictor, settling detection, RK4 at map_step
 *     (map_order 0);
 *   - the brute-force method of the paper: fixed-step RK4 over tau in
 *     [0, 2500] from the default start at every speed (301 runs, parallel
 *     over the speeds), the whole series classified afterwards, at the
 *     largest step that reproduces the verdicts and amplitudes (to 1e-3) of
 *     the same method at h = 0.025. The bench finds that step itself among
 *     the candidates cand[] (0.4 ... 0.1).
 * Each timing is the fastest of REPEATS runs (the machine is shared, so
 * the minimum is the least disturbed figure), the map's and the brute
 * force's taken in turn; the ratio is of figures taken together. Two last rows,
 * for information: the map with Adams-Bashforth-Moulton sweeps of order 5 at
 * map_step (map_order = 5, two right-hand sides per step instead of four; the
 * same verdicts), and the map with RK4 at its own largest step found by the
 * brute force's rule (both sweeps against the map at h = 0.025), which is not
 * the default. Last, the Floquet cross-check's two starts side by side
 * (bench_floquet). */
#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/options.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define REPEATS 3
#define BRUTE_T 2500.0
#define AMP_TOL 1e-3

/* Candidate steps, the same for the brute force and (for information) the
 * map, against the same method at H_REF. */
static const double cand[] = {0.4, 0.3, 0.25, 0.2, 0.175, 0.15, 0.125, 0.1};
#define N_CAND (sizeof cand / sizeof cand[0])
#define H_REF 0.025

/* One timed map run; *out keeps the map when out is not NULL. */
static int timed(const cylstab_model *m, const cylstab_map_opts *o,
                 cylstab_map *out, double *dt) {
  cylstab_map map;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  double t0 = omp_get_wtime();
  int st = cylstab_map_run(m, o, &map, &d);
  *dt = omp_get_wtime() - t0;
  if (st != CYLSTAB_OK) {
    fprintf(stderr, "bench_map: %s\n", d.message);
    return st;
  }
  if (out != NULL)
    *out = map;
  else
    cylstab_map_free(&map);
  return CYLSTAB_OK;
}

static double tau_total(const cylstab_map *m) {
  double s = 0.0;
  const cylstab_map_point *sets[3] = {m->up, m->down, m->cold};
  for (int k = 0; k < 3; k++)
    for (size_t i = 0; sets[k] != NULL && i < m->n_nu; i++)
      s += sets[k][i].t_integrated;
  return s;
}

/* Worst amplitude difference and verdict mismatches of two maps over the
 * sweeps both have (cold for the brute force, up and down for the map). */
static void compare(const cylstab_map *a, const cylstab_map *b, int *n_diff,
                    double *worst) {
  *n_diff = 0;
  *worst = 0.0;
  const cylstab_map_point *pa[3] = {a->up, a->down, a->cold};
  const cylstab_map_point *pb[3] = {b->up, b->down, b->cold};
  for (int k = 0; k < 3; k++)
    for (size_t i = 0; pa[k] != NULL && pb[k] != NULL && i < a->n_nu; i++) {
      const cylstab_classification *x = &pa[k][i].c, *y = &pb[k][i].c;
      if (x->regime != y->regime) {
        (*n_diff)++;
        continue;
      }
      if (x->regime == CYLSTAB_REGIME_UNSETTLED ||
          x->regime == CYLSTAB_REGIME_DIVERGED)
        continue;
      *worst = fmax(*worst, fabs(x->stats.roll_amp - y->stats.roll_amp));
      *worst = fmax(*worst, fabs(x->stats.yaw_amp - y->stats.yaw_amp));
    }
}

/* The largest of the candidate steps (descending) whose map reproduces the
 * verdicts of ref and its amplitudes to AMP_TOL; 0 if none does. */
static int largest_step(const cylstab_model *m, cylstab_map_opts o,
                        const char *what, const cylstab_map *ref, double *out) {
  *out = 0.0;
  for (size_t k = 0; k < N_CAND; k++) {
    cylstab_map cm;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    o.h = cand[k];
    if (cylstab_map_run(m, &o, &cm, &d) != CYLSTAB_OK) {
      fprintf(stderr, "bench_map: %s\n", d.message);
      return 1;
    }
    int nd;
    double worst;
    compare(&cm, ref, &nd, &worst);
    cylstab_map_free(&cm);
    printf("bench_map: %s h = %.3g vs h = %.3g: %d verdicts differ, "
           "amplitudes within %.2g\n",
           what, cand[k], H_REF, nd, worst);
    if (nd == 0 && worst <= AMP_TOL) {
      *out = cand[k];
      return 0;
    }
  }
  return 0;
}

/* One row: the map (o) and the brute force (b) on the same threads, timed
 * in turn REPEATS times (map, brute force, map, ...), so that the two
 * figures of a ratio are taken together (the brute force is timed again
 * for every row for that reason); each is the fastest of its REPEATS runs,
 * the least disturbed on a shared machine. */
static int side_by_side(const cylstab_model *m, cylstab_map_opts *o,
                        cylstab_map_opts *b, int threads, const char *note) {
  cylstab_map mm, bm;
  double tm = INFINITY, tb = INFINITY;
  o->threads = threads;
  b->threads = threads;
  for (int r = 0; r < REPEATS; r++) {
    double t;
    int last = r + 1 == REPEATS;
    if (timed(m, o, last ? &mm : NULL, &t) != CYLSTAB_OK)
      return 1;
    tm = fmin(tm, t);
    if (timed(m, b, last ? &bm : NULL, &t) != CYLSTAB_OK) {
      if (last)
        cylstab_map_free(&mm);
      return 1;
    }
    tb = fmin(tb, t);
  }
  printf("%-8d %10.3f %12.3f %12.0f %10.3f %12.0f %8.2f%s\n", threads, tm,
         1e3 * tm / (2.0 * (double)mm.n_nu), tau_total(&mm), tb, tau_total(&bm),
         tb / tm, note);
  cylstab_map_free(&mm);
  cylstab_map_free(&bm);
  return 0;
}

/* The Floquet cross-check (map --floquet) on the band edges' range, both
 * sweeps on 2 threads, its Newton solves started from each run's final
 * state (the default) and from a simulation of it (600 tau of CVODE, the
 * start used before): the wall times side by side, one run each (seconds
 * long, so less disturbed than the map's), and how far the two starts'
 * orbits differ. */
static int bench_floquet(const cylstab_model *m, cylstab_map_opts o) {
  o.nu_a = 2.2;
  o.nu_b = 2.9;
  o.nu_step = 0.02;
  o.sweep = CYLSTAB_SWEEP_BOTH;
  o.threads = 2;
  o.floquet = 1;
  cylstab_map a, b;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  double t0 = omp_get_wtime();
  if (cylstab_map_run(m, &o, &a, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_map: %s\n", d.message);
    return 1;
  }
  double ta = omp_get_wtime() - t0;
  o.floquet_from_sim = 1;
  t0 = omp_get_wtime();
  if (cylstab_map_run(m, &o, &b, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_map: %s\n", d.message);
    cylstab_map_free(&a);
    return 1;
  }
  double tb = omp_get_wtime() - t0;
  size_t n_orbits = 0, n_other = 0;
  double dp = 0.0, dmu = 0.0;
  for (int s = 0; s < 2; s++)
    for (size_t i = 0; i < a.n_nu; i++) {
      const cylstab_map_point *x = s ? &a.down[i] : &a.up[i];
      const cylstab_map_point *y = s ? &b.down[i] : &b.up[i];
      if (x->floquet != y->floquet ||
          strcmp(x->floquet_note, y->floquet_note) != 0)
        n_other++;
      else if (x->floquet == 1) {
        n_orbits++;
        dp =
            fmax(dp, fabs(x->orbit_period - y->orbit_period) / y->orbit_period);
        dmu = fmax(dmu, fabs(x->mu_max - y->mu_max));
      }
    }
  printf("bench_map: floquet cross-check nu 2.2:2.9:0.02 both sweeps, 2 "
         "threads: start from the final state %.3f s, from a simulation "
         "%.3f s, ratio %.2f; %zu orbits, periods within %.1e relative, "
         "|mu| within %.1e, %zu outcomes differ\n",
         ta, tb, tb / ta, n_orbits, dp, dmu, n_other);
  cylstab_map_free(&a);
  cylstab_map_free(&b);
  return 0;
}

int main(void) {
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_model m;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_model_init(&p, &m, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_map: %s\n", d.message);
    return 1;
  }
  cylstab_map_opts o;
  cylstab_map_opts_from_params(&p, &o);
  o.nu_a = 0.5;
  o.nu_b = 3.5;
  o.nu_step = 0.01;

  /* the brute force's largest step among the candidates, against the same
   * method at H_REF, on 2 threads (the verdicts do not depend on threads) */
  cylstab_map_opts b = o;
  b.t_fixed = BRUTE_T;
  b.sweep = CYLSTAB_SWEEP_COLD;
  b.threads = 2;
  b.h = H_REF;
  cylstab_map ref;
  if (cylstab_map_run(&m, &b, &ref, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_map: %s\n", d.message);
    return 1;
  }
  double h_brute;
  if (largest_step(&m, b, "brute force", &ref, &h_brute) != 0)
    return 1;
  cylstab_map_free(&ref);
  if (!(h_brute > 0.0)) {
    fprintf(stderr, "bench_map: no candidate step reproduces the brute "
                    "force's reference\n");
    return 1;
  }
  b.h = h_brute;
  /* for information: the map's own largest step by the same rule (the
   * default map_step is kept below it, see analyses/section4/README.md) */
  cylstab_map_opts mo = o;
  mo.sweep = CYLSTAB_SWEEP_BOTH;
  mo.threads = 2;
  mo.h = H_REF;
  if (cylstab_map_run(&m, &mo, &ref, &d) != CYLSTAB_OK) {
    fprintf(stderr, "bench_map: %s\n", d.message);
    return 1;
  }
  double h_map;
  if (largest_step(&m, mo, "map", &ref, &h_map) != 0)
    return 1;
  cylstab_map_free(&ref);

  printf("bench_map: default map nu 0.5:3.5:0.01 both sweeps (map_step %g, "
         "map_order %d, predictor %s) vs brute force [0, %g] from y0 at every "
         "speed (RK4 h = %g)\n",
         o.h, o.order, o.predict ? "on" : "off", BRUTE_T, h_brute);
  printf("%-8s %10s %12s %12s %10s %12s %8s\n", "threads", "map_s",
         "map_ms/run", "map_tau", "brute_s", "brute_tau", "ratio");
  o.sweep = CYLSTAB_SWEEP_BOTH;
  for (int th = 1; th <= 2; th++)
    if (side_by_side(&m, &o, &b, th, "") != 0)
      return 1;
  /* for information: the map with ABM sweeps (map_order = 5) */
  o.order = 5;
  if (side_by_side(&m, &o, &b, 2,
                   "   (ABM sweeps, map_order 5, not the "
                   "default)") != 0)
    return 1;
  /* for information: the map at its own largest step */
  if (h_map > 0.0 && h_map != o.h) {
    char note[128];
    snprintf(note, sizeof note,
             "   (RK4 sweeps at map_step %g, the map's largest passing step, "
             "not the default)",
             h_map);
    o.order = 0;
    o.h = h_map;
    if (side_by_side(&m, &o, &b, 2, note) != 0)
      return 1;
  }
  printf("bench_map: ratio = brute-force wall time / map wall time, same "
         "threads, same run; map_ms/run = wall time per speed run (602 runs: "
         "301 speeds x 2 sweeps)\n");
  o.order = (int)p.map_order;
  o.h = p.map_step;
  return bench_floquet(&m, o);
}
