/* The core's options from a parameter set; see options.h. */
#include "cylstab/cylinder/options.h"

#include <math.h>

void cylstab_integrate_opts_from_params(const cylstab_params *p,
                                        cylstab_integrate_opts *out) {
  cylstab_integrate_opts_default(out);
  out->rtol = p->rtol;
  out->atol = p->atol;
  out->max_steps = p->max_steps;
  out->method = p->method;
  out->bound = p->diverge_bound;
}

void cylstab_equilibria_opts_from_params(const cylstab_params *p,
                                         cylstab_equilibria_opts *out) {
  cylstab_equilibria_opts_default(out);
  out->ftol = p->eq_tol;
  out->max_iter = p->eq_max_iter;
  out->dedup_tol = p->eq_dedup_tol;
}

void cylstab_hopf_opts_from_params(const cylstab_params *p,
                                   cylstab_hopf_opts *out) {
  cylstab_hopf_opts_default(out);
  out->p_tol = p->hopf_tol;
}

void cylstab_periodic_opts_from_params(const cylstab_params *p,
                                       cylstab_periodic_opts *out) {
  cylstab_periodic_opts_default(out);
  out->segments = (size_t)p->shoot_segments;
  out->newton_tol = p->newton_tol;
  out->newton_max_iter = p->newton_max_iter;
  out->floquet_tol = p->floquet_tol;
  cylstab_integrate_opts_from_params(p, &out->integ);
  out->integ.rtol = p->shoot_rtol;
  out->integ.atol = p->shoot_atol;
  out->sim_transient = p->orbit_transient;
  out->sim_window = p->orbit_window;
  out->sim_recur_tol = p->orbit_recur_tol;
}

void cylstab_cont_opts_from_params(const cylstab_params *p, double p_min,
                                   double p_max, cylstab_cont_opts *out) {
  cylstab_cont_opts_default(p_min, p_max, out);
  out->ds = p->cont_ds;
  out->ds_min = p->cont_ds_min;
  out->ds_max = p->cont_ds_max;
  out->max_points = (size_t)p->cont_max_points;
  out->locate_tol = p->cont_locate_tol;
}

void cylstab_classify_opts_from_params(const cylstab_params *p,
                                       cylstab_classify_opts *out) {
  cylstab_classify_opts_default(out);
  out->roll_amp_min = p->roll_amp_min;
  out->mod_depth_min = p->mod_depth_min;
  out->rest_amp = p->rest_amp;
  /* the first level is about system (10)'s small-angle assumptions; the
   * large model makes none: its flag has the valid_angle_max level alone */
  out->valid_angle =
      p->model == CYLSTAB_MODEL_LARGE ? p->valid_angle_max : p->valid_angle;
  out->valid_angle_max = p->valid_angle_max;
  out->settle_window = p->settle_window;
  out->settle_tol = p->settle_tol;
  out->settle_atol = p->settle_atol;
  out->settle_depth_tol = p->settle_depth_tol;
  out->settle_depth_floor = p->settle_depth_floor;
  out->settle_window_max = p->settle_window_max;
  out->settle_t_min = p->settle_t_min;
  out->settle_t_max = p->settle_t_max;
  out->env_repeat_tol = p->env_repeat_tol;
  out->env_period_max = p->env_period_max;
  out->cross_hyst = p->cross_hyst;
  out->irregular_cv = p->irregular_cv;
  out->min_maxima = p->min_maxima;
  out->diverge_bound = p->diverge_bound;
}

void cylstab_curve_opts_from_params(const cylstab_params *p, double nu_min,
                                    double nu_max, double q_min, double q_max,
                                    double q0, cylstab_curve_opts *out) {
  cylstab_curve_opts_default(nu_min, nu_max, q_min, q_max, out);
  out->ds = p->curve_ds;
  out->ds_min = p->curve_ds_min;
  out->ds_max = p->curve_ds_max;
  out->max_points = (size_t)p->curve_max_points;
  out->newton_tol = p->curve_newton_tol;
  out->locate_tol = p->cont_locate_tol;
  out->p_scale = 1.0;
  out->q_scale = p->curve_q_scale > 0.0 ? p->curve_q_scale
                 : fabs(q0) > 0.0       ? fabs(q0)
                                        : 1.0;
  cylstab_periodic_opts_from_params(p, &out->shoot);
}
