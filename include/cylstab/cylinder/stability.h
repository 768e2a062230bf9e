/* cylstab/cylinder/stability.h — linear stability of the cylinder's
 * equilibrium: mode labels pitch / roll / yaw from the eigenvector energy
 * in (theta, theta'), (gamma, gamma'), (beta, beta'), the stability report
 * (eigenvalues by mode, characteristic polynomial, Routh-Hurwitz), the Hopf
 * points of the trivial equilibrium along nu, and the engineer's query at
 * one speed with its plain-language verdict. */
#ifndef CYLSTAB_CYLINDER_STABILITY_H
#define CYLSTAB_CYLINDER_STABILITY_H

#include "cylstab/core/errors.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/linalg.h"
#include "cylstab/cylinder/model.h"

#include <stddef.h>

/* Modes of the cylinder, from the eigenvector. */
enum {
  CYLSTAB_MODE_NONE = -1,
  CYLSTAB_MODE_PITCH = 0,
  CYLSTAB_MODE_ROLL = 1,
  CYLSTAB_MODE_YAW = 2
};

/* "pitch", "roll", "yaw" (or "-" for CYLSTAB_MODE_NONE / unknown). */
const char *cylstab_mode_name(int mode);

/* Mode of a 6-state eigenvector: the pair of components (angle, rate)
 * with the largest share of sum |v_i|^2; energy[3] (may be NULL) gets
 * the shares (pitch, roll, yaw), summing to 1. */
int cylstab_stability_mode(const double *v_re, const double *v_im,
                           double energy[3]);

typedef struct cylstab_stability_report {
  double nu;
  double x[CYLSTAB_NSTATE]; /* the equilibrium */
  double jac[CYLSTAB_NSTATE * CYLSTAB_NSTATE];
  double wr[CYLSTAB_NSTATE], wi[CYLSTAB_NSTATE];
  int mode[CYLSTAB_NSTATE];
  double energy[CYLSTAB_NSTATE][3];
  double freq_hz[CYLSTAB_NSTATE]; /* |Im lambda| w0 / (2 pi) */
  int n_unstable;                 /* eigenvalues with Re > 0 */
  double charpoly[CYLSTAB_NSTATE + 1];
  cylstab_routh routh;
} cylstab_stability_report;

/* Eigenvalues (sorted by decreasing Im, then decreasing Re), mode labels,
 * characteristic polynomial and Routh-Hurwitz at the equilibrium x of the
 * model at nu. w: a workspace for n = 6. */
int cylstab_stability_model(const cylstab_model *model, double nu,
                            const double x[CYLSTAB_NSTATE],
                            double routh_zero_tol, cylstab_eigen_work *w,
                            cylstab_stability_report *out, cylstab_diag *diag);

/* Hopf points of the trivial equilibrium of the model on [nu_lo, nu_hi]
 * (grid step nu_step, refined to opts->p_tol), each labelled with the mode
 * of its critical eigenvector. Same returns as cylstab_hopf_scan. */
int cylstab_stability_hopf_model(const cylstab_model *model, double nu_lo,
                                 double nu_hi, double nu_step,
                                 const cylstab_hopf_opts *opts,
                                 cylstab_hopf_point *out, size_t max,
                                 size_t *n_found, cylstab_diag *diag);

/* One oscillatory pair of the stability query, followed in nu. */
typedef struct cylstab_stability_pair {
  size_t index; /* into report.wr/wi (the member with Im > 0) */
  int mode;
  double re, im; /* at the queried nu */
  int on_axis;   /* |re| <= opts->re_zero max(1, |lambda|): zero to
                    rounding (an undamped pair: roll and pitch at R = 0),
                    neither stable nor unstable at linear order */
  int has_below, has_above;
  cylstab_hopf_point below; /* its crossing followed down in nu; if none,
                               below.p is where the follow stopped and
                               below.l1 the coefficient evaluated there
                               (off the axis: an indication only) */
  cylstab_hopf_point above; /* its crossing followed up in nu */
} cylstab_stability_pair;

#define CYLSTAB_STABILITY_MAX_HOPF 64

typedef struct cylstab_stability_query {
  cylstab_stability_report rep;
  double nu_lo, nu_hi; /* range of the Hopf scan and of the follows */
  size_t n_pairs;
  cylstab_stability_pair pair[CYLSTAB_NSTATE / 2];
  size_t n_hopf; /* Hopf points on [nu_lo, nu_hi] (stored up to
                    CYLSTAB_STABILITY_MAX_HOPF) */
  cylstab_hopf_point hopf[CYLSTAB_STABILITY_MAX_HOPF];
  long i_below, i_above; /* nearest Hopf point below / above nu, -1 */
  char verdict[2048];    /* plain-language conclusion */
} cylstab_stability_query;

/* The engineer's query at speed nu: the trivial equilibrium, its
 * eigenvalues by mode, Routh-Hurwitz, the Hopf points on [nu_lo, nu_hi]
 * (nu_lo < nu < nu_hi), every oscillatory pair followed down and up to its
 * Hopf crossings, and a verdict built from these numbers. w: a workspace
 * for n = 6. out is large: allocate it, not on a small stack. */
int cylstab_stability_query_run(
    const cylstab_model *model, double nu, double nu_lo, double nu_hi,
    double nu_step, double routh_zero_tol, const cylstab_hopf_opts *opts,
    cylstab_eigen_work *w, cylstab_stability_query *out, cylstab_diag *diag);

/* One row of the spectrum along nu: the report at the trivial equilibrium
 * and, for each mode (pitch, roll, yaw), the oscillatory pair (Im > 0)
 * with the largest share of its eigenvector energy in that mode's (angle,
 * rate) pair, NaN when there is no pair (near the 1:1 resonance of yaw
 * and pendulum the pairs exchange character: label from the eigenvector,
 * not the order). rep.wr/wi[0 .. n_pairs) are the pairs, by decreasing
 * Im. */
typedef struct cylstab_spectrum_row {
  cylstab_stability_report rep;
  size_t n_pairs;
  double mode_re[3], mode_im[3];
} cylstab_spectrum_row;

/* Called with each row in increasing nu; a return other than CYLSTAB_OK
 * stops cylstab_stability_spectrum, which returns that value. */
typedef int (*cylstab_spectrum_fn)(const cylstab_spectrum_row *row, void *user);

/* The spectrum of the trivial equilibrium on the grid nu_k =
 * cylstab_grid_point(a, step, k), k < n (integrate.h), each row handed to
 * row_fn as it is computed. a <= 0, step <= 0 or n = 0:
 * CYLSTAB_ERR_INPUT; a failure at one speed: its status, with the speed
 * in diag (the rows before it were handed on). */
int cylstab_stability_spectrum(const cylstab_model *model, double a,
                               double step, size_t n, double routh_zero_tol,
                               cylstab_spectrum_fn row_fn, void *user,
                               cylstab_diag *diag);

#endif
