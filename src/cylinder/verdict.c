/* The plain-language verdict of the stability query: what the numbers of
 * the report, the Hopf points and the pairs followed in nu say, in words. */
#include "verdict_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Append printf-style text to buf. */
static void cat(char *buf, size_t len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void cat(char *buf, size_t len, const char *fmt, ...) {
  size_t used = strlen(buf);
  if (used + 1 >= len)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf + used, len - used, fmt, ap);
  va_end(ap);
}

static const char *crit(const cylstab_hopf_point *h) {
  return h->supercritical ? "supercritical" : "subcritical";
}

void cylstab_stability_build_verdict(cylstab_stability_query *q) {
  char *v = q->verdict;
  size_t len = sizeof q->verdict;
  const cylstab_stability_report *r = &q->rep;
  v[0] = '\0';
  int rh = r->routh.sign_changes;
  if (rh == 0 && r->routh.n_axis == 0)
    cat(v, len,
        "Routh-Hurwitz: stable (no sign change in the first column, all "
        "Hurwitz determinants positive).");
  else {
    cat(v, len, "Routh-Hurwitz: unstable (%d root%s in the right half-plane",
        rh, rh == 1 ? "" : "s");
    int first = 1;
    for (size_t k = 0; k < q->n_pairs; k++)
      if (q->pair[k].re > 0.0) {
        cat(v, len, "%s the %s pair", first ? ":" : " and",
            cylstab_mode_name(q->pair[k].mode));
        first = 0;
      }
    for (size_t i = 0; i < CYLSTAB_NSTATE; i++)
      if (r->wi[i] == 0.0 && r->wr[i] > 0.0) {
        cat(v, len, "%s a real root %.4g (%s)", first ? ":" : " and", r->wr[i],
            cylstab_mode_name(r->mode[i]));
        first = 0;
      }
    cat(v, len, ")");
    if (r->routh.n_axis > 0)
      cat(v, len, ", %d on the imaginary axis", r->routh.n_axis);
    cat(v, len, ".");
    if (rh != r->n_unstable)
      cat(v, len,
          " (The eigenvalues count %d: the equilibrium is within rounding "
          "of a crossing.)",
          r->n_unstable);
  }
  for (size_t k = 0; k < q->n_pairs; k++) {
    const cylstab_stability_pair *p = &q->pair[k];
    const char *m = cylstab_mode_name(p->mode);
    double f_hz = q->rep.freq_hz[p->index];
    if (p->on_axis) {
      cat(v, len,
          " The %s pair (%.4g Hz) lies on the imaginary axis (Re lambda = "
          "%.3g, zero to rounding): undamped at linear order, neither "
          "stable nor unstable, so the linearization does not decide its "
          "fate (at R = 0 the aerodynamic damping of the pendulum "
          "vanishes)",
          m, f_hz, p->re);
      if (p->has_above)
        cat(v, len, "; it crosses at nu = %.6g (%s Hopf, l1 = %.3g)",
            p->above.p, crit(&p->above), p->above.l1);
      cat(v, len, ".");
    } else if (p->re > 0.0) {
      cat(v, len, " The %s pair (%.4g Hz) is unstable, Re lambda = %.3g", m,
          f_hz, p->re);
      if (p->has_below) {
        cat(v, len, "; it became unstable at the %s%s Hopf point nu = %.6g",
            p->below.secondary ? "secondary " : "", crit(&p->below),
            p->below.p);
        if (p->below.mode != p->mode)
          cat(v, len,
              " (where its eigenvector is %s-like: the pairs exchange "
              "character between there and here)",
              cylstab_mode_name(p->below.mode));
        if (p->below.supercritical && p->below.secondary)
          cat(v, len,
              " (l1 = %.3g < 0): the %s oscillation born there saturates "
              "in its own mode, but the equilibrium was already unstable "
              "through another pair, so at its birth that cycle is not an "
              "attractor (its fate further on is a question for the "
              "periodic orbits)",
              p->below.l1, m);
        else if (p->below.supercritical)
          cat(v, len,
              " (l1 = %.3g < 0): the instability saturates into a bounded "
              "%s oscillation, not a divergence",
              p->below.l1, m);
        else
          cat(v, len,
              " (l1 = %.3g > 0): the cycle born there is unstable; the "
              "instability does not saturate locally (a jump to a large "
              "oscillation or a divergence)",
              p->below.l1);
      } else {
        cat(v, len,
            "; it stays unstable down to nu = %.4g (Re lambda = %.3g "
            "there), no Hopf point below",
            p->below.p, p->below.re_lambda);
        if (p->below.mode != p->mode && p->below.mode >= 0)
          cat(v, len,
              "; followed down in nu it becomes the %s pair (the pairs "
              "exchange character near the 1:1 resonance of the yaw and "
              "pendulum frequencies)",
              cylstab_mode_name(p->below.mode));
        if (isfinite(p->below.l1))
          cat(v, len,
              "; its Lyapunov coefficient evaluated there, l1 = %.3g, "
              "says the nonlinearity %s it (%s)",
              p->below.l1,
              p->below.l1 < 0.0 ? "saturates" : "does not saturate",
              p->below.l1 < 0.0 ? "a bounded oscillation"
                                : "no small bounded oscillation");
      }
      if (p->has_above)
        cat(v, len, "; it restabilizes at nu = %.6g (%s Hopf, l1 = %.3g)",
            p->above.p, crit(&p->above), p->above.l1);
      cat(v, len, ".");
    } else {
      cat(v, len, " %c%s pair (%.4g Hz): stable, margin Re lambda = %.3g",
          m[0] >= 'a' && m[0] <= 'z' ? (char)(m[0] - 'a' + 'A') : m[0], m + 1,
          f_hz, p->re);
      if (p->has_above)
        cat(v, len, "; it loses stability at nu = %.6g (%s Hopf, l1 = %.3g)",
            p->above.p, crit(&p->above), p->above.l1);
      else
        cat(v, len, "; no crossing up to nu = %.4g", q->nu_hi);
      if (p->has_below)
        cat(v, len, " (it was unstable below nu = %.6g)", p->below.p);
      cat(v, len, ".");
    }
  }
  cat(v, len,
      " This describes the equilibrium only; the motion the load settles "
      "into at this speed (regime, amplitudes, rates): `cylstab regime "
      "--nu %.6g`.",
      q->rep.nu);
}
