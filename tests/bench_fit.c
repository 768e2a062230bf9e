/* Benchmark of the calibration (run by `make bench`), on 2 threads:
 *
 *   fit-2   the paper's procedure with mu free beside delta (the paper:
 *           "with mu assuming a different value, the value of delta will
 *           also change"): mu in [0.2, 10], delta in [10, 400], target the
 *           constant-roll -> beating edge at nu = 2.30; the fit alone (no
 *           profiles), then with the one-at-a-time profiles (--quick);
 *   fit-4   mu, delta, mass, Jy free, the Section-4 target of
 *           analyses/calibration (yaw-only 0.5-1.0, constant roll at
 *           2.28, the edge at 2.30, beating 2.32-3.0), the fit alone;
 *   lhs-4   the best of CYLSTAB_BENCH_LHS (default 2000) Latin-hypercube
 *           sets of the same four within the same bounds, evaluated with
 *           the same misfit, beside fit-4's best misfit (skipped when
 *           CYLSTAB_BENCH_LHS=0).
 * Each row: evaluations, seconds per evaluation, wall time. The machine is
 * shared: the load average is printed with the rows.
 *
 * One run (2 threads, nice 10, load 8-18, 491 s of CPU in all): fit-2 100
 * evaluations in 15.3 s, misfit 12.11 (the target: under 30 s); fit-4 201
 * in 465 s (under 10 minutes), misfit 25.24, search 24.52; lhs-4 the best
 * of 2000 at 17.82, so at its default budget fit-4 does NOT beat the
 * Latin-hypercube sample on this staircase-shaped misfit
 * (analyses/calibration/README.md, section 4). */
#include "cylstab/cylinder/fit.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static void row(const char *name, const cylstab_fit_result *r) {
  printf("%-28s %6zu evaluations  %.3f s/evaluation  wall %.1f s  misfit "
         "%.6g  %s\n",
         name, r->evaluations, r->seconds / (double)r->evaluations, r->seconds,
         r->best.misfit, r->best.reproduced ? "reproduced" : "not reproduced");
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
  cylstab_fit_target t2, t4;
  if (load("[free]\nmu = 0.2:10\ndelta = 10:400\n[observed]\n"
           "edge.constant-roll.beating = 2.30\n",
           &p, &t2) != CYLSTAB_OK ||
      load("[free]\nmu = 0.2:10\ndelta = 10:400\nmass = 1:6\nJy = "
           "0.02:0.15\n[observed]\nyaw-only = 0.5:1.0\nconstant-roll = "
           "2.28\nedge.constant-roll.beating = 2.30\nbeating = 2.32:3.0\n",
           &p, &t4) != CYLSTAB_OK)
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
  o.profiles = 0;
  if (cylstab_fit_run(&t2, &p, &o, r, &d) != CYLSTAB_OK)
    goto fail;
  row("fit-2 (mu, delta)", r);
  o.profiles = 1;
  if (cylstab_fit_run(&t2, &p, &o, r, &d) != CYLSTAB_OK)
    goto fail;
  row("fit-2 with --quick profiles", r);
  load_average();
  o.profiles = 0;
  if (cylstab_fit_run(&t4, &p, &o, r, &d) != CYLSTAB_OK)
    goto fail;
  row("fit-4 (mu, delta, mass, Jy)", r);
  double fit4 = r->misfit_search, fit4_exact = r->best.misfit;
  const char *env = getenv("CYLSTAB_BENCH_LHS");
  size_t n = env != NULL ? (size_t)strtoul(env, NULL, 10) : 2000;
  if (n > 0) {
    if (cylstab_fit_sample(&t4, &p, n, 1, 2, NULL, NULL, r, &d) != CYLSTAB_OK)
      goto fail;
    char name[64];
    snprintf(name, sizeof name, "lhs-4 (best of %zu)", n);
    row(name, r);
    printf("bench_fit: fit-4 misfit %.6g %s the best of %zu Latin-hypercube "
           "sets, %.6g (the search's misfit; every edge solved: %.6g and "
           "%.6g)\n",
           fit4, fit4 <= r->misfit_search ? "<=" : ">", n, r->misfit_search,
           fit4_exact, r->best.misfit);
  }
  load_average();
  free(r);
  return 0;
fail:
  fprintf(stderr, "bench_fit: %s\n", d.message);
  free(r);
  return 1;
}
