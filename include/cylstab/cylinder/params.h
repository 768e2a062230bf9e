/* cylstab/cylinder/params.h — the parameter set (docs/model.md section 4) and
 * the settings of the solvers, read from INI files and `key=value` overrides.
 *
 * Every key is optional and has the docs/model.md default. Key names are unique
 * across sections, so an override names only the key (`delta=120`). The
 * similarity numbers R, R1 and L_over_l are derived from the dimensional
 * inputs unless given explicitly, in which case the given value wins. */
#ifndef CYLSTAB_CYLINDER_PARAMS_H
#define CYLSTAB_CYLINDER_PARAMS_H

#include "cylstab/core/errors.h"
#include "cylstab/core/integrate.h"
#include "cylstab/cylinder/aero.h"

#include <stddef.h>
#include <stdio.h>

/* The equations of motion (key `model`). */
typedef enum cylstab_model_kind {
  CYLSTAB_MODEL_SMALL = 0, /* system (10) of the paper (the default) */
  CYLSTAB_MODEL_LARGE =
      1 /* the large-angle model of docs/large-angle-model.md */
} cylstab_model_kind;

/* The body rates of system (10) (key `rates`; docs/large-angle-model.md
 * section 3). */
typedef enum cylstab_rates_kind {
  CYLSTAB_RATES_SPEC = 0,    /* docs/model.md: eq. (2) as printed, - in wz */
  CYLSTAB_RATES_ROTATION = 1 /* the rotation order: - in wx, + in wz */
} cylstab_rates_kind;

/* The sign of system (10)'s stabilizer term in the roll equation (key
 * `stab_roll`; docs/large-angle-model.md section 6). */
typedef enum cylstab_stab_roll_kind {
  CYLSTAB_STAB_ROLL_SPEC = 0,   /* -R nu czs k s_b, as (10) prints it */
  CYLSTAB_STAB_ROLL_DERIVED = 1 /* +R nu czs k s_b, from c_s = -czs dpsi */
} cylstab_stab_roll_kind;

/* The large model's stabilizer rate (key `stab_rate`;
 * docs/large-angle-model.md section 6): the extra sideslip of the plate
 * from the body's yaw rate, or from the paper's literal psi' of (9). */
typedef enum cylstab_stab_rate_kind {
  CYLSTAB_STAB_RATE_WY = 0,     /* dpsi_s = k wy cos(beta) / rho (default) */
  CYLSTAB_STAB_RATE_PSI_DOT = 1 /* dpsi_s = k psi' cos(beta) / rho */
} cylstab_stab_rate_kind;

/* The large model's relative speed (key `rel_speed`). */
typedef enum cylstab_rel_speed_kind {
  CYLSTAB_REL_SPEED_EXACT = 0,  /* u^2 = rho^2 + nu^2 sin^2 theta (default) */
  CYLSTAB_REL_SPEED_PRINTED = 1 /* (7): u^2 = nu^2 + 2 nu theta' cos theta */
} cylstab_rel_speed_kind;

typedef struct cylstab_params {
  /* [model]: a cylstab_model_kind, cylstab_rates_kind,
   * cylstab_stab_roll_kind, cylstab_stab_rate_kind, cylstab_rel_speed_kind
   * (stored as int, CYLSTAB_PARAM_CHOICE) */
  int model, rates, stab_roll, stab_rate, rel_speed;
  double singular_tol;
  /* [body] */
  double l, L, D, mass, Jy;
  /* [air] */
  double rho, g, nu_air;
  /* [aero] */
  cylstab_aero_kind aero;
  double cxa0, cza_b, my_b, czs, mys;
  /* [damping] */
  double mu, delta;
  /* [similarity]: NaN = derive from the dimensional inputs */
  double R, R1, L_over_l;
  /* [classify] */
  double roll_amp_min, mod_depth_min, rest_amp, valid_angle, valid_angle_max;
  double pendulum_lo, pendulum_hi; /* the pendulum band, roll freq. / w0 */
  double settle_window, settle_tol, settle_t_max, settle_t_min;
  double settle_atol, settle_depth_tol, settle_depth_floor, env_repeat_tol;
  double settle_window_max;
  double cross_hyst;
  double irregular_cv;
  long env_period_max, min_maxima;
  double hyst_tol;
  /* [solver] */
  double rtol, atol, diverge_bound;
  long max_steps;
  cylstab_ode_method method;
  /* [solver]: equilibria, linear stability, Hopf points */
  double eq_tol, eq_dedup_tol, eq_beta_lo, eq_beta_hi;
  long eq_max_iter, eq_starts;
  double routh_zero_tol, hopf_step, hopf_tol;
  long hopf_max_points; /* most grid points of one Hopf scan */
  double map_step;      /* fixed step of the map's sweeps, tau units */
  long map_order;    /* map sweeps: 0 RK4, k Adams-Bashforth-Moulton order k */
  long map_predict;  /* 1: secant predictor along branches of orbits */
  long map_max_rows; /* most rows (--par values) of one map grid */
  long series_max_rows; /* most rows of a time series written or read */
  /* [continuation] */
  double cont_ds, cont_ds_min, cont_ds_max;
  long cont_max_points, shoot_segments;
  double newton_tol;
  long newton_max_iter;
  double floquet_tol, shoot_rtol, shoot_atol, cont_locate_tol;
  double orbit_transient, orbit_window, orbit_recur_tol, hopf_start_amp;
  /* [curve]: --par and two-parameter curves (cylstab/core/curve.h) */
  long hopf_par_grid; /* hopf --par: grid intervals over the KEY range */
  double curve_ds, curve_ds_min, curve_ds_max;
  long curve_max_points;
  double curve_q_scale; /* 0: |KEY| at the start */
  double curve_newton_tol;
  double curve_nu_min, curve_nu_max; /* the nu box without --nu-range */
} cylstab_params;

typedef enum cylstab_param_type {
  CYLSTAB_PARAM_DOUBLE,
  CYLSTAB_PARAM_LONG,
  CYLSTAB_PARAM_AERO,
  CYLSTAB_PARAM_METHOD,
  CYLSTAB_PARAM_CHOICE /* an int, the index of one of info->choices */
} cylstab_param_type;

/* Description of one key, for tools that list or document them. */
typedef struct cylstab_param_info {
  const char *key;
  const char *section;
  cylstab_param_type type;
  size_t offset;        /* into cylstab_params */
  double lo, hi;        /* accepted range for numbers */
  int lo_open, hi_open; /* 1 = bound excluded */
  int optional;         /* 1 = NaN allowed, meaning "derive" */
  const char *doc;      /* one line: meaning, unit, where the default is from */
  const char *const *choices; /* CYLSTAB_PARAM_CHOICE: the names, NULL-ended */
} cylstab_param_info;

/* A whole string as a finite double: -1 with *why (may be NULL; a static
 * phrase: "not a number", "empty ...", "not a finite number (nan)", "out
 * of the range of a double ...", "too small for a double ...") for
 * anything else, 0 and *out otherwise. No spaces allowed. Subnormal values
 * (1e-320, 5e-324) are finite and read as the nearest double, as any
 * other decimal; a nonzero number that underflows to 0 (1e-400) is
 * refused. */
int cylstab_parse_number(const char *s, double *out, const char **why);

/* Fill p with the docs/model.md defaults. */
void cylstab_params_default(cylstab_params *p);

/* The key table (count and i-th entry, NULL past the end). */
size_t cylstab_params_count(void);
const cylstab_param_info *cylstab_params_info(size_t i);
const cylstab_param_info *cylstab_params_find(const char *key);

/* Set one key from its text. Unknown key, unparsable or non-finite number,
 * value out of range: CYLSTAB_ERR_INPUT with the key and the accepted range
 * in diag->message. p is unchanged on failure. */
int cylstab_params_set(cylstab_params *p, const char *key, const char *value,
                       cylstab_diag *diag);

/* The numeric parameters: the keys whose value is a real number
 * (CYLSTAB_PARAM_DOUBLE), the similarity numbers R, R1 and L_over_l among
 * them. These are what a map grid or a continuation may vary (`--par KEY`).
 * CYLSTAB_OK if key is one; otherwise CYLSTAB_ERR_INPUT with the reason in
 * diag->message: `nu` (or `velocity`) is the flow speed, the axis every such
 * computation already has, not a parameter; an unknown key; a key that is
 * not a number (aero, method, model, ...) or an integer setting (max_steps,
 * ...). */
int cylstab_params_check_numeric(const char *key, cylstab_diag *diag);

/* Set numeric key to v: the checks of cylstab_params_check_numeric, then v
 * finite and within the key's accepted range (CYLSTAB_ERR_INPUT naming the
 * key and the range; p unchanged on failure). R, R1 and L_over_l set this
 * way are given: the model uses the value set, not the one derived from the
 * dimensional inputs. Constraints between keys (valid_angle <=
 * valid_angle_max, ...) are left to cylstab_params_validate. */
int cylstab_params_set_number(cylstab_params *p, const char *key, double v,
                              cylstab_diag *diag);

/* The value of numeric key in p as the model uses it: the stored value, or
 * for R, R1, L_over_l not given, the value derived from the dimensional
 * inputs (so that a continuation in R1 starts where the model is). Errors as
 * cylstab_params_check_numeric, or those of cylstab_params_derive. */
int cylstab_params_get_number(const cylstab_params *p, const char *key,
                              double *v, cylstab_diag *diag);

/* Same, from "key=value". */
int cylstab_params_assign(cylstab_params *p, const char *assignment,
                          cylstab_diag *diag);

/* Read an INI file on top of p. The section a key appears in must be its
 * own section (or "[derived]"/"[speed]", which `cylstab params` writes and
 * which are skipped when read back). Errors name the file, line and key. */
int cylstab_params_load(cylstab_params *p, const char *path,
                        cylstab_diag *diag);

/* The longest parameter file read, bytes (a full one is a few kB; the
 * bound keeps `--params /dev/zero` or an endless pipe from running for
 * ever). */
#define CYLSTAB_PARAMS_MAX_BYTES (1024 * 1024)

/* cylstab_params_load from an open stream (name for the messages). Lines
 * are read whole: a line longer than libinih's line buffer (200 bytes
 * with its newline and NUL in Debian's build) is refused unless it is a
 * comment, and so is a NUL byte or a file past CYLSTAB_PARAMS_MAX_BYTES,
 * each with its line number. f is not closed. */
int cylstab_params_load_file(cylstab_params *p, FILE *f, const char *name,
                             cylstab_diag *diag);

/* Checks that span keys (e.g. valid_angle <= valid_angle_max). */
int cylstab_params_validate(const cylstab_params *p, cylstab_diag *diag);

/* Shortest decimal text of v that reads back to exactly v (%.15g, %.16g or
 * %.17g), so that 1.06 prints as 1.06 and every value round-trips. */
void cylstab_format_double(double v, char *buf, size_t len);

/* v at 15 significant digits (the double nearest its %.15g text): a value
 * computed in a few roundings from decimal inputs (v = nu sqrt(g l) of nu
 * = v / sqrt(g l); lo + u (hi - lo) of u = (x - lo) / (hi - lo); nu + k
 * step) comes back to the decimal (3.000000000000001 -> 3), its change at
 * most 5e-16 relative. Non-finite values unchanged. */
double cylstab_round15(double v);

/* Value of key i as text (cylstab_format_double for numbers; empty for an
 * optional number that is not given). */
void cylstab_params_format(const cylstab_params *p, size_t i, char *buf,
                           size_t len);

/* The similarity numbers and other derived groups. */
typedef struct cylstab_derived {
  double s; /* cross-section pi D^2/4, m^2 */
  double R, R1, L_over_l;
  int R_given, R1_given, L_over_l_given;
  double k;         /* L/(2l) = L_over_l/2 */
  double w0;        /* sqrt(g/l), 1/s */
  double v_scale;   /* sqrt(g l), m/s: v = nu * v_scale */
  double Jy_ml2;    /* Jy/(m l^2) */
  double rho_sl_m;  /* rho s l / m */
  double delta_eff; /* delta mu L/l / (mu L/l - mys k); NaN if undefined */
  double eps_vdp;   /* mu (L/l) sqrt(R1/|my_b|) (linear-table van der Pol) */
} cylstab_derived;

int cylstab_params_derive(const cylstab_params *p, cylstab_derived *out,
                          cylstab_diag *diag);

/* The smallest accepted flow speed nu. The model is singular at nu = 0
 * (terms 1/nu), and the aerodynamic terms, R nu^2 and R1 nu^2 beside the
 * O(1) gravity terms, shrink like nu^2 towards it. Where each derived
 * quantity breaks with the defaults (measured with cylstab stability and
 * equilibria): the Routh-Hurwitz count of the linearization agrees with the
 * eigenvalues down to nu = 2e-5 and not at 1e-5 (the determinant c[6] ~
 * 0.32 nu^2 of the characteristic polynomial falls below routh_zero_tol =
 * 1e-10 times its scale: 3 roots in the right half-plane and one on the
 * axis instead of 2); at 1e-8 the coefficients of the Hessenberg
 * characteristic polynomial (a matrix with entries 1/nu) are wrong in their
 * leading digit (c[6] = -1.1e-10 for 6.4e-17); below 1.5e-8 = sqrt(eps) the
 * aerodynamic terms are lost to rounding beside the gravity terms; from
 * 1e-50 down the stability query's Hopf scan fails (1e-45 passes);
 * below 1.2e-153 the pitch attitude R nu^2 cxa and nu^2 itself are subnormal
 * (the characteristic polynomial "non-finite"), and below 8.9e-310 Sh = 1/(2 pi
 * nu) is infinite. 1e-4 keeps a factor 5 above the first failure (v = 0.32 mm/s
 * with l = 1.06 m, Re = 5: far below any speed where the wind-tunnel
 * coefficients of the model apply). */
#define CYLSTAB_NU_MIN 1e-4

/* Largest value of a dimensionless group of the equations (R, R1, L/l,
 * Jy/(m l^2), rho s l/m, delta_eff, the van der Pol eps), given or derived:
 * the terms of the equations are such a group times nu^2 and O(1)
 * coefficients, and the linearization's Hurwitz determinant Delta_6 is a
 * sum of products of 21 of its entries, which stay within a double (10^(308
 * /21) = 4.8e14) for groups up to 1e12 at speeds up to nu ~ 10. A larger
 * group (mass = 1e-300: R = 3.1e298) is refused naming the inputs it
 * comes from; the physical groups are O(0.01-1). */
#define CYLSTAB_GROUP_MAX 1e12

/* Speed in both forms. */
typedef struct cylstab_speed {
  double nu, velocity; /* dimensionless, m/s */
  double Re, Sh;       /* Reynolds v D / nu_air, Strouhal 1/(2 pi nu) */
} cylstab_speed;

/* From nu (velocity <= 0 ignored) or from velocity in m/s (nu <= 0 then).
 * Exactly one must be positive; nu <= 0 is rejected (the model is singular
 * there), and so is nu < CYLSTAB_NU_MIN (CYLSTAB_ERR_INPUT). */
int cylstab_params_speed(const cylstab_params *p, double nu, double velocity,
                         cylstab_speed *out, cylstab_diag *diag);

#endif
