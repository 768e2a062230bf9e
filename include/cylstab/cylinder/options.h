/* cylstab/cylinder/options.h — the options of the core's solvers from a
 * parameter set of the cylinder (the [solver], [classify] and
 * [continuation] sections of the parameter file). Each starts from the
 * core's documented default and sets what the parameter file holds. */
#ifndef CYLSTAB_CYLINDER_OPTIONS_H
#define CYLSTAB_CYLINDER_OPTIONS_H

#include "cylstab/core/classify.h"
#include "cylstab/core/continuation.h"
#include "cylstab/core/curve.h"
#include "cylstab/core/equilibria.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/integrate.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/params.h"

/* rtol, atol, max_steps, method, diverge_bound of [solver]. */
void cylstab_integrate_opts_from_params(const cylstab_params *p,
                                        cylstab_integrate_opts *out);

/* eq_tol, eq_max_iter, eq_dedup_tol of [solver]. */
void cylstab_equilibria_opts_from_params(const cylstab_params *p,
                                         cylstab_equilibria_opts *out);

/* hopf_tol of [solver]: the bracket width of the refinement in nu. */
void cylstab_hopf_opts_from_params(const cylstab_params *p,
                                   cylstab_hopf_opts *out);

/* shoot_segments, newton_tol, newton_max_iter, floquet_tol, shoot_rtol,
 * shoot_atol, orbit_transient, orbit_window, orbit_recur_tol of
 * [continuation] and max_steps, method, diverge_bound of [solver]. */
void cylstab_periodic_opts_from_params(const cylstab_params *p,
                                       cylstab_periodic_opts *out);

/* cont_ds, cont_ds_min, cont_ds_max, cont_max_points, cont_locate_tol of
 * [continuation]; the range and direction are the caller's. */
void cylstab_cont_opts_from_params(const cylstab_params *p, double p_min,
                                   double p_max, cylstab_cont_opts *out);

/* A two-parameter curve in (nu, KEY) over the box [nu_min, nu_max] x
 * [q_min, q_max] (cylstab/core/curve.h): curve_ds, curve_ds_min,
 * curve_ds_max, curve_max_points, curve_newton_tol of [curve]; q_scale =
 * curve_q_scale, or |q0| (KEY at the start) when that is 0, or 1 when both
 * are; locate_tol = cont_locate_tol; the shooting (integ, floquet_tol) as
 * cylstab_periodic_opts_from_params. p_scale is 1 (nu). */
void cylstab_curve_opts_from_params(const cylstab_params *p, double nu_min,
                                    double nu_max, double q_min, double q_max,
                                    double q0, cylstab_curve_opts *out);

/* The thresholds of [classify] and diverge_bound of [solver]. */
void cylstab_classify_opts_from_params(const cylstab_params *p,
                                       cylstab_classify_opts *out);

#endif
