/* Monodromy matrix of a periodic orbit (the product of the segment
 * monodromies) and its Floquet multipliers (LAPACKE dgeev with the
 * shooter's preallocated workspace). */
#include "periodic_impl.h"

#include <math.h>
#include <string.h>

static double cabs2(double re, double im) { return hypot(re, im); }

int cylstab_periodic_floquet(cylstab_shooter *s, cylstab_orbit *o, double *mono,
                             cylstab_diag *diag) {
  size_t n = s->n, m = s->m;
  cylstab_diag_clear(&s->fail_diag);
  /* the monodromies of the last Jacobian are reused when they belong to
   * this very orbit (bitwise: the continuation computes the tangent at a
   * point just before its multipliers) */
  int cached = s->phi_valid && s->phi_u[m * n] == o->period &&
               s->phi_u[m * n + 1] == o->p &&
               memcmp(s->phi_u, o->x, m * n * sizeof *o->x) == 0;
  for (size_t i = 0; i < m && !cached; i++) {
    s->phi_valid = 0;
    int st = cylstab_shoot_var_flow(s, s->itv, i, o->x + i * n,
                                    o->period / (double)m, o->p);
    if (st != CYLSTAB_OK)
      return cylstab_diag_set(diag, st, "floquet", 0, "%s",
                              s->fail_diag.message);
  }
  if (!cached) {
    /* this orbit's monodromies (and profile) are in phi now */
    memcpy(s->phi_u, o->x, m * n * sizeof *o->x);
    s->phi_u[m * n] = o->period;
    s->phi_u[m * n + 1] = o->p;
    s->phi_valid = 1;
  }
  /* M = Phi_{m-1} ... Phi_0 */
  memcpy(s->mono, s->phi, n * n * sizeof *s->mono);
  for (size_t i = 1; i < m; i++) {
    const double *ph = s->phi + i * n * n;
    for (size_t c = 0; c < n; c++)
      for (size_t r = 0; r < n; r++) {
        double acc = 0.0;
        for (size_t k = 0; k < n; k++)
          acc += ph[r + k * n] * s->mono[k + c * n];
        s->mono_tmp[r + c * n] = acc;
      }
    memcpy(s->mono, s->mono_tmp, n * n * sizeof *s->mono);
  }
  if (mono != NULL)
    memcpy(mono, s->mono, n * n * sizeof *mono);
  memcpy(s->geev_a, s->mono, n * n * sizeof *s->mono);
  double dummy[1];
  lapack_int info = LAPACKE_dgeev_work(
      LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, s->geev_a, (lapack_int)n,
      o->mult_re, o->mult_im, dummy, 1, dummy, 1, s->geev_work, s->geev_lwork);
  if (info != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_LAPACK, "dgeev", (int)info,
                            "eigenvalues of the monodromy matrix failed "
                            "(info %d)",
                            (int)info);
  /* sort by decreasing modulus (insertion sort, n is small); ties keep a
   * conjugate pair together with Im > 0 first */
  for (size_t i = 1; i < n; i++) {
    double re = o->mult_re[i], im = o->mult_im[i];
    size_t j = i;
    while (j > 0) {
      double a = cabs2(o->mult_re[j - 1], o->mult_im[j - 1]), b = cabs2(re, im);
      if (a > b || (a == b && o->mult_im[j - 1] >= im))
        break;
      o->mult_re[j] = o->mult_re[j - 1];
      o->mult_im[j] = o->mult_im[j - 1];
      j--;
    }
    o->mult_re[j] = re;
    o->mult_im[j] = im;
  }
  size_t triv = 0;
  double best = HUGE_VAL;
  for (size_t i = 0; i < n; i++) {
    double d = cabs2(o->mult_re[i] - 1.0, o->mult_im[i]);
    if (d < best) {
      best = d;
      triv = i;
    }
  }
  o->trivial = triv;
  o->trivial_error = best;
  o->n_unstable = 0;
  for (size_t i = 0; i < n; i++)
    if (i != triv &&
        cabs2(o->mult_re[i], o->mult_im[i]) > 1.0 + s->opts.floquet_tol)
      o->n_unstable++;
  o->stable = o->n_unstable == 0;
  return CYLSTAB_OK;
}
