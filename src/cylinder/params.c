/* Parameter set, key table, INI reading (libinih) and derived groups. */
#include "cylstab/cylinder/params.h"

#include "ini_impl.h"

#include "cylstab/cylinder/options.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define INF HUGE_VAL
#define PI 3.14159265358979323846

#define D_(key, sec, lo, hi, lo_open, hi_open, doc)                            \
  {                                                                            \
#key, sec, CYLSTAB_PARAM_DOUBLE, offsetof(cylstab_params, key), lo, hi,    \
        lo_open, hi_open, 0, doc, NULL                                         \
  }
#define OPT_(key, sec, lo, hi, lo_open, doc)                                   \
  {                                                                            \
#key, sec, CYLSTAB_PARAM_DOUBLE, offsetof(cylstab_params, key), lo, hi,    \
        lo_open, 1, 1, doc, NULL                                               \
  }
#define L_(key, sec, lo, hi, doc)                                              \
  {                                                                            \
#key, sec, CYLSTAB_PARAM_LONG, offsetof(cylstab_params, key), lo, hi, 0,   \
        0, 0, doc, NULL                                                        \
  }
#define C_(key, sec, names, doc)                                               \
  {                                                                            \
#key, sec, CYLSTAB_PARAM_CHOICE, offsetof(cylstab_params, key), 0, 0, 0,   \
        0, 0, doc, names                                                       \
  }

/* The names of the choices, in the order of their enums (params.h). */
static const char *const model_names[] = {"small", "large", NULL};
static const char *const rates_names[] = {"spec", "rotation", NULL};
static const char *const stab_roll_names[] = {"spec", "derived", NULL};
static const char *const stab_rate_names[] = {"wy", "psi_dot", NULL};
static const char *const rel_speed_names[] = {"exact", "printed", NULL};

static const cylstab_param_info table[] = {
    C_(model, "model", model_names,
       "equations of motion: small = system (10) of the paper (default), "
       "large = the large-angle model (docs/large-angle-model.md)"),
    C_(rates, "model", rates_names,
       "body rates of system (10): spec = docs/model.md section 7 (wx = theta' "
       "sin psi + "
       "gamma' cos psi cos theta, wz = theta' cos psi - gamma' sin psi cos "
       "theta; default), rotation = the angular velocity of the rotation "
       "order of Section 2 (wx with -theta' sin psi, wz with +); the large "
       "model always uses rotation"),
    C_(stab_roll, "model", stab_roll_names,
       "sign of the stabilizer term of system (10)'s roll equation: spec = "
       "-R nu czs k s_b as printed (default), derived = +R nu czs k s_b, the "
       "sign of the paper's own c_s = -czs dpsi, m_s = -mys dpsi; the large "
       "model always uses derived"),
    C_(stab_rate, "model", stab_rate_names,
       "large model: the yaw rate of the stabilizer's extra sideslip "
       "dpsi_s = k rate cos(beta) / rho: wy = the body's yaw rate psi' - "
       "gamma' sin theta (default), psi_dot = the paper's literal psi' of "
       "eq. (9); system (10) is not affected"),
    C_(rel_speed, "model", rel_speed_names,
       "large model: the speed of the centre relative to the air in the "
       "forces, moments and reduced rate: exact = u^2 = rho^2 + nu^2 sin^2 "
       "theta (default), printed = the paper's approximation (7), u^2 = "
       "nu^2 + 2 nu theta' cos theta (the flow angles stay exact); system "
       "(10) is not affected"),
    D_(singular_tol, "model", 0, 1, 1, 1,
       "large model: the motion has reached the singularity of its "
       "coordinates (Euler angles at cos theta = 0, sideslip undefined at "
       "rho = 0) where cos theta or rho/nu falls below this, and stops "
       "there as diverged (0.01: 0.6 deg from the horizontal cable)"),
    D_(l, "body", 0, INF, 1, 1,
       "suspension point to cylinder axis, m (paper: 1.06)"),
    D_(L, "body", 0, INF, 1, 1, "cylinder length, m (paper: 0.46)"),
    D_(D, "body", 0, INF, 1, 1, "cylinder diameter, m (paper: 0.25)"),
    D_(mass, "body", 0, INF, 1, 1,
       "mass, kg (not in the paper: estimate 2.0 for hollow cylinder, "
       "electronics, plate)"),
    D_(Jy, "body", 0, INF, 1, 1,
       "yaw moment of inertia, kg m^2 (not in the paper: estimate 0.06, "
       "Jy/m ~ 0.03 m^2)"),
    D_(rho, "air", 0, INF, 1, 1,
       "air density, kg/m^3 (standard air 1.2; not given in the paper)"),
    D_(g, "air", 0, INF, 1, 1, "gravitational acceleration, m/s^2 (9.81)"),
    D_(nu_air, "air", 0, INF, 1, 1,
       "kinematic viscosity of air, m^2/s, for Re only (1.5e-5)"),
    {"aero", "aero", CYLSTAB_PARAM_AERO, offsetof(cylstab_params, aero), 0, 0,
     0, 0, 0,
     "aerodynamic table: piecewise (C1 Hermite middle, default), printed, "
     "linear",
     NULL},
    D_(cxa0, "aero", -INF, INF, 1, 1,
       "linear table: drag coefficient (0.962, inner cxa at beta = 0)"),
    D_(cza_b, "aero", -INF, INF, 1, 1,
       "linear table: crosswind slope, 1/rad (-4.187, inner cza)"),
    D_(my_b, "aero", -INF, INF, 1, 1,
       "linear table: yaw moment slope, 1/rad (-2.553, inner my)"),
    D_(czs, "aero", 0, INF, 0, 1,
       "stabilizer crosswind slope (paper: 2.0, plate of aspect ratio two)"),
    D_(mys, "aero", 0, INF, 0, 1,
       "stabilizer yaw moment slope (paper: 1.0, arm L/2)"),
    D_(mu, "damping", -INF, INF, 1, 1,
       "rotational yaw derivative mu of eq. (5) (paper: 2, not measured)"),
    D_(delta, "damping", 0, INF, 0, 1,
       "its cubic coefficient delta, 1/rad^2 (paper: 88, fitted to the "
       "beating onset)"),
    OPT_(R, "similarity", 0, CYLSTAB_GROUP_MAX, 0,
         "R = rho s l/(2 m); empty = derived from the dimensional inputs"),
    OPT_(R1, "similarity", 0, CYLSTAB_GROUP_MAX, 0,
         "R1 = rho s L l^2/(2 Jy); empty = derived"),
    OPT_(L_over_l, "similarity", 0, CYLSTAB_GROUP_MAX, 1,
         "L/l; empty = derived"),
    D_(roll_amp_min, "classify", 0, INF, 1, 1,
       "roll amplitude below which the motion is yaw-only, rad (0.05)"),
    D_(pendulum_lo, "classify", 0, INF, 1, 1,
       "lower end of the pendulum band, roll frequency / w0 (0.8): a "
       "constant roll or beating compared with the paper's regimes swings "
       "in the band"),
    D_(pendulum_hi, "classify", 0, INF, 1, 1,
       "upper end of the pendulum band, roll frequency / w0 (1.25)"),
    D_(mod_depth_min, "classify", 0, 1, 1, 1,
       "envelope modulation depth from which roll is beating (0.01)"),
    D_(rest_amp, "classify", 0, INF, 1, 1,
       "roll and yaw amplitudes below which the motion is at rest at the "
       "equilibrium, rad (1e-6: far above round-off and the integration "
       "error, far below any physical swing)"),
    D_(valid_angle, "classify", 0, INF, 1, 1,
       "angle past which the small-angle assumptions of system (10) fail, "
       "rad (0.35 = 20 deg); the large model makes none, its flag has the "
       "valid_angle_max level alone"),
    D_(valid_angle_max, "classify", 0, INF, 1, 1,
       "angle past which the motion is physically meaningless, rad (pi/2)"),
    D_(settle_window, "classify", 0, INF, 1, 1,
       "length of the windows compared to detect settling, tau units (100: "
       "~15 periods of the ~6.5 tau roll/yaw oscillation)"),
    D_(settle_tol, "classify", 0, 1, 1, 1,
       "relative agreement of successive windows that counts as settled "
       "(1e-3: the accuracy asked of the map's amplitudes)"),
    D_(settle_atol, "classify", 0, INF, 0, 1,
       "absolute floor of that agreement, rad (1e-9: above RK4 round-off, "
       "below any amplitude of interest)"),
    D_(settle_depth_tol, "classify", 0, 1, 0, 1,
       "agreement of the modulation depth of successive windows (0.002: a "
       "fifth of mod_depth_min)"),
    D_(settle_window_max, "classify", 0, INF, 1, 1,
       "longest window the doubling for slow modulations may reach, tau "
       "(800: 3 periods of a 270 tau = 90 s modulation)"),
    D_(settle_depth_floor, "classify", 0, 1, 0, 1,
       "residual modulation depth of a periodic motion above which it must "
       "not grow between windows, the run's first window not counting "
       "(1e-5: above the integration error)"),
    D_(settle_t_min, "classify", 0, INF, 0, 1,
       "time integrated from a cold start before the first window, tau "
       "units (0: settling is detected, not assumed)"),
    D_(settle_t_max, "classify", 0, INF, 1, 1,
       "time limit: not settled by then = unsettled, tau units (20000: "
       "transients near unstable orbits last thousands)"),
    D_(env_repeat_tol, "classify", 0, 1, 1, 1,
       "envelope counts as repeating (periodic motion) if maxima p apart "
       "agree to this fraction of the roll amplitude (1e-3)"),
    L_(env_period_max, "classify", 1, 1000,
       "longest exact envelope repeat looked for, in roll maxima (8)"),
    D_(cross_hyst, "classify", 0, 1, 0, 1,
       "hysteresis of the midline crossings that delimit one oscillation, "
       "fraction of the half range (0.2)"),
    D_(irregular_cv, "classify", 0, INF, 1, 1,
       "relative spread of the modulation periods past which a deep "
       "modulation is irregular, not beating (0.1)"),
    L_(min_maxima, "classify", 3, 1e6,
       "roll maxima a window needs before it gives a verdict (8)"),
    D_(hyst_tol, "classify", 0, INF, 1, 1,
       "map: up and down sweeps differ (hysteresis) where the regimes differ "
       "or the roll amplitudes by more than this fraction (0.01)"),
    D_(rtol, "solver", 0, 1e-2, 1, 0, "relative tolerance of CVODE (1e-8)"),
    D_(atol, "solver", 0, 1, 1, 0, "absolute tolerance of CVODE (1e-10)"),
    D_(diverge_bound, "solver", 0, INF, 1, 1,
       "an angle past this bound counts as diverged, rad (docs/regimes.md: "
       "10)"),
    L_(max_steps, "solver", 1, 1e9, "CVODE step limit per output interval"),
    {"method", "solver", CYLSTAB_PARAM_METHOD, offsetof(cylstab_params, method),
     0, 0, 0, 0, 0,
     "CVODE linear multistep method: adams (non-stiff, default) or bdf", NULL},
    D_(eq_tol, "solver", 0, 1, 1, 1,
       "equilibria: residual max-norm accepted from KINSOL, each row "
       "relative to its scale max(1, sum |J_ij u_j|), the yaw "
       "equation in units of its aerodynamic moment R1 nu^2, which vanishes "
       "like nu^2 (1e-12)"),
    L_(eq_max_iter, "solver", 1, 1e6,
       "equilibria: Newton iterations per start (100)"),
    D_(eq_dedup_tol, "solver", 0, 1, 1, 1,
       "equilibria: two roots closer than this (max-norm) are one (1e-7)"),
    D_(eq_beta_lo, "solver", -INF, INF, 1, 1,
       "equilibria: lower end of the sideslip search range, rad (-1.2)"),
    D_(eq_beta_hi, "solver", -INF, INF, 1, 1,
       "equilibria: upper end of the sideslip search range, rad (1.2)"),
    L_(eq_starts, "solver", 2, 1e6,
       "equilibria: starting points on the sideslip grid (97)"),
    D_(routh_zero_tol, "solver", 0, 1, 0, 1,
       "Routh array: entry counted as zero below this times its rows' "
       "scale (1e-10)"),
    D_(hopf_step, "solver", 0, INF, 1, 1,
       "Hopf scan: grid step in nu before refinement (0.005)"),
    D_(hopf_tol, "solver", 0, 1, 1, 1,
       "Hopf refinement: bracket width in nu (1e-10)"),
    L_(hopf_max_points, "solver", 2, 1e7,
       "most grid points of a scan in nu, (B - A)/step + 1: a Hopf scan, "
       "spectrum rows (100000: nu up to 250 at the default hopf_step, about "
       "2 s; stops a tiny step or a huge speed before it runs for minutes; "
       "at most 1e7, the scan's own limit)"),
    D_(map_step, "solver", 0, 1, 1, 0,
       "fixed step of the map's sweeps, tau units (see "
       "analyses/section4/README.md for the convergence study)"),
    L_(map_order, "solver", 0, 12,
       "integrator of the map's sweeps: 0 = classical RK4, k = the "
       "Adams-Bashforth-Moulton predictor-corrector of order k (0)"),
    L_(map_predict, "solver", 0, 1,
       "map sweeps: 1 = start each speed from the secant prediction of the "
       "orbit on the roll section, 0 = from the last state (1)"),
    L_(map_max_rows, "solver", 1, 1e8,
       "most rows (values, or pairs of values, of the --par parameters) in "
       "one map grid (100000: ~5 CPU hours of default rows; stops a typo "
       "in a step before it runs; at most 1e8, the points of one grid)"),
    L_(series_max_rows, "solver", 2, 1e8,
       "most rows of a time series written (simulate) or read (classify, "
       "record) (10000000: 2.3 GB of simulate CSV, 0.6 GB of classify "
       "columns; raise it, or --dt-out, for longer records; at most 1e8, "
       "the samples of one integration)"),
    D_(cont_ds, "continuation", 0, INF, 1, 1, "initial pseudo-arclength step"),
    D_(cont_ds_min, "continuation", 0, INF, 1, 1,
       "smallest step before continuation gives up"),
    D_(cont_ds_max, "continuation", 0, INF, 1, 1, "largest step"),
    L_(cont_max_points, "continuation", 1, 1e7, "most points on one branch"),
    L_(shoot_segments, "continuation", 1, 64,
       "shooting segments per orbit (4: quarter-period segments keep the "
       "monodromies well conditioned; Newton size 4*6+1)"),
    D_(newton_tol, "continuation", 0, 1, 1, 1,
       "max-norm of the shooting residual accepted by Newton (KINSOL), "
       "each row relative to its scale max(1, sum |J_ij u_j|), "
       "rechecked after KINSOL stops (1e-10)"),
    L_(newton_max_iter, "continuation", 1, 1000,
       "Newton iterations per periodic-orbit solve (20)"),
    D_(floquet_tol, "continuation", 0, 1, 0, 1,
       "a nontrivial Floquet multiplier with |mu| > 1 + floquet_tol is "
       "unstable (1e-6)"),
    D_(shoot_rtol, "continuation", 0, 1e-2, 1, 0,
       "CVODE relative tolerance on the shooting segments (1e-12: the "
       "integration noise must sit well below newton_tol)"),
    D_(shoot_atol, "continuation", 0, 1, 1, 0,
       "CVODE absolute tolerance on the shooting segments (1e-13: the errors "
       "of many steps add up near newton_tol otherwise)"),
    D_(cont_locate_tol, "continuation", 0, 1, 1, 1,
       "special points (LPC, PD, NS) are located to this width in the "
       "parameter (1e-8)"),
    D_(orbit_transient, "continuation", 0, INF, 0, 1,
       "--from sim: time integrated before the period is measured, tau "
       "(1000)"),
    D_(orbit_window, "continuation", 0, INF, 1, 1,
       "--from sim: time over which section crossings are recorded, tau "
       "(300)"),
    D_(orbit_recur_tol, "continuation", 0, 1, 1, 1,
       "--from sim: a crossing closes the orbit when its state agrees with "
       "the last one to this fraction of the range"),
    D_(hopf_start_amp, "continuation", 0, INF, 1, 1,
       "--from hopf: amplitude of the first cycle (max-norm of x - x_H), "
       "rad (0.02)"),
    L_(hopf_par_grid, "curve", 1, 1e7,
       "hopf --par KEY --range A:B: the grid of the scan in KEY has this "
       "many intervals when no STEP is given (500: the nu scan's hopf_step "
       "0.005 over a typical range of 2.5)"),
    D_(curve_ds, "curve", 0, INF, 1, 1,
       "two-parameter curves: initial pseudo-arclength step, in the norm "
       "where nu counts 1 and KEY counts 1/curve_q_scale (0.02)"),
    D_(curve_ds_min, "curve", 0, INF, 1, 1,
       "smallest step before a curve gives up (1e-6)"),
    D_(curve_ds_max, "curve", 0, INF, 1, 1, "largest step of a curve (0.1)"),
    L_(curve_max_points, "curve", 1, 1e7,
       "most points of a curve per direction (500)"),
    D_(curve_q_scale, "curve", 0, INF, 0, 1,
       "typical size of KEY in the arclength of a curve: KEY moves by "
       "curve_q_scale where nu moves by 1; 0 = |KEY| at the start (a "
       "relative step in KEY), 1 if that is 0 (0)"),
    D_(curve_newton_tol, "curve", 0, 1, 1, 1,
       "max-norm of every equation of a curve's defining system accepted "
       "by its Newton corrector, each row relative to its scale max(1, "
       "sum |J_ij u_j|) (a cycle curve's condition rows, functions of the "
       "monodromy, as they are; its last correction, when that decides, "
       "relative to max(1, |z|) in the arclength norm) (1e-10, as "
       "newton_tol)"),
    D_(curve_nu_min, "curve", CYLSTAB_NU_MIN, INF, 0, 1,
       "curves without --nu-range: the smallest nu (0.5)"),
    D_(curve_nu_max, "curve", CYLSTAB_NU_MIN, INF, 0, 1,
       "curves without --nu-range: the largest nu (3.5)"),
};

#define N_KEYS (sizeof table / sizeof table[0])

void cylstab_params_default(cylstab_params *p) {
  memset(p, 0, sizeof *p);
  p->model = CYLSTAB_MODEL_SMALL;
  p->rates = CYLSTAB_RATES_SPEC;
  p->stab_roll = CYLSTAB_STAB_ROLL_SPEC;
  p->stab_rate = CYLSTAB_STAB_RATE_WY;
  p->rel_speed = CYLSTAB_REL_SPEED_EXACT;
  p->singular_tol = 0.01;
  p->l = 1.06;
  p->L = 0.46;
  p->D = 0.25;
  p->mass = 2.0;
  p->Jy = 0.06;
  p->rho = 1.2;
  p->g = 9.81;
  p->nu_air = 1.5e-5;
  p->aero = CYLSTAB_AERO_PIECEWISE;
  p->cxa0 = 0.962;
  p->cza_b = -4.187;
  p->my_b = -2.553;
  p->czs = 2.0;
  p->mys = 1.0;
  p->mu = 2.0;
  p->delta = 88.0;
  p->R = NAN;
  p->R1 = NAN;
  p->L_over_l = NAN;
  p->roll_amp_min = 0.05;
  p->mod_depth_min = 0.01;
  p->pendulum_lo = 0.8;
  p->pendulum_hi = 1.25;
  p->rest_amp = 1e-6;
  p->valid_angle = 0.35;
  p->valid_angle_max = PI / 2.0;
  p->settle_window = 100.0;
  p->settle_tol = 1e-3;
  p->settle_atol = 1e-9;
  p->settle_depth_tol = 2e-3;
  p->settle_depth_floor = 1e-5;
  p->settle_window_max = 800.0;
  p->settle_t_min = 0.0;
  p->settle_t_max = 20000.0;
  p->env_repeat_tol = 1e-3;
  p->env_period_max = 8;
  p->cross_hyst = 0.2;
  p->irregular_cv = 0.1;
  p->min_maxima = 8;
  p->hyst_tol = 0.01;
  p->rtol = 1e-8;
  p->atol = 1e-10;
  p->diverge_bound = 10.0;
  p->max_steps = 100000;
  p->method = CYLSTAB_METHOD_ADAMS;
  p->eq_tol = 1e-12;
  p->eq_max_iter = 100;
  p->eq_dedup_tol = 1e-7;
  p->eq_beta_lo = -1.2;
  p->eq_beta_hi = 1.2;
  p->eq_starts = 97;
  p->routh_zero_tol = 1e-10;
  p->hopf_step = 0.005;
  p->hopf_tol = 1e-10;
  p->hopf_max_points = 100000;
  p->map_step = 0.1;
  p->map_order = 0;
  p->map_predict = 1;
  p->map_max_rows = 100000;
  p->series_max_rows = 10000000;
  p->cont_ds = 0.02;
  p->cont_ds_min = 1e-6;
  p->cont_ds_max = 0.1;
  p->cont_max_points = 2000;
  p->shoot_segments = 4;
  p->newton_tol = 1e-10;
  p->newton_max_iter = 20;
  p->floquet_tol = 1e-6;
  p->shoot_rtol = 1e-12;
  p->shoot_atol = 1e-13;
  p->cont_locate_tol = 1e-8;
  p->orbit_transient = 1000.0;
  p->orbit_window = 300.0;
  p->orbit_recur_tol = 1e-3;
  p->hopf_start_amp = 0.02;
  p->hopf_par_grid = 500;
  p->curve_ds = 0.02;
  p->curve_ds_min = 1e-6;
  p->curve_ds_max = 0.1;
  p->curve_max_points = 500;
  p->curve_q_scale = 0.0;
  p->curve_newton_tol = 1e-10;
  p->curve_nu_min = 0.5;
  p->curve_nu_max = 3.5;
}

size_t cylstab_params_count(void) { return N_KEYS; }

const cylstab_param_info *cylstab_params_info(size_t i) {
  return i < N_KEYS ? &table[i] : NULL;
}

const cylstab_param_info *cylstab_params_find(const char *key) {
  for (size_t i = 0; i < N_KEYS; i++)
    if (strcmp(table[i].key, key) == 0)
      return &table[i];
  return NULL;
}

static void describe_range(const cylstab_param_info *info, char *buf,
                           size_t len) {
  if (isinf(info->lo) && isinf(info->hi))
    snprintf(buf, len, "any finite number");
  else if (isinf(info->hi))
    snprintf(buf, len, "%s %g", info->lo_open ? ">" : ">=", info->lo);
  else if (isinf(info->lo))
    snprintf(buf, len, "%s %g", info->hi_open ? "<" : "<=", info->hi);
  else
    snprintf(buf, len, "%s%g, %g%s", info->lo_open ? "(" : "[", info->lo,
             info->hi, info->hi_open ? ")" : "]");
}

static int in_range(const cylstab_param_info *info, double v) {
  if (info->lo_open ? !(v > info->lo) : !(v >= info->lo))
    return 0;
  if (info->hi_open ? !(v < info->hi) : !(v <= info->hi))
    return 0;
  return 1;
}

/* "small, large": the names of a choice. */
static void choice_names(const cylstab_param_info *info, char *buf,
                         size_t len) {
  size_t used = 0;
  buf[0] = '\0';
  for (int i = 0; info->choices[i] != NULL && used < len; i++) {
    int w = snprintf(buf + used, len - used, "%s%s", i > 0 ? ", " : "",
                     info->choices[i]);
    if (w < 0)
      break;
    used += (size_t)w;
  }
}

int cylstab_parse_number(const char *s, double *out, const char **why) {
  const char *dummy;
  if (why == NULL)
    why = &dummy;
  *why = "";
  if (s == NULL || *s == '\0') {
    *why = "empty (a number is required)";
    return -1;
  }
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  int e = errno;
  /* strtod skips leading white space: the whole string must be the number */
  if (end == s || *end != '\0' || isspace((unsigned char)s[0])) {
    *why = "not a number";
    return -1;
  }
  if (isnan(v) || isinf(v)) {
    *why = isnan(v) ? "not a finite number (nan)"
                    : (e == ERANGE ? "out of the range of a double "
                                     "(magnitude above 1.7976931348623157e308)"
                                   : "not a finite number (inf)");
    return -1;
  }
  /* strtod sets ERANGE on underflow too. A subnormal value (1e-320,
   * 5e-324) is a finite double like any other and is kept: the tool's own
   * CSV holds such values (a motion decayed below 2.2e-308, printed in the
   * shortest form that reads back to the same double), and classify must
   * read what simulate writes. Only a nonzero number that underflows to 0
   * is refused: it would be read as another value than given. */
  if (e == ERANGE && v == 0.0) {
    *why = "too small for a double (it underflows to 0)";
    return -1;
  }
  *out = v;
  return 0;
}

/* cylstab_parse_number with spaces and tabs around the number allowed
 * (INI values and --set KEY = VALUE). */
static int parse_double(const char *s, double *out, const char **why) {
  while (*s == ' ' || *s == '\t')
    s++;
  char buf[128];
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
    n--;
  if (n >= sizeof buf) {
    *why = "not a number (too long)";
    return -1;
  }
  memcpy(buf, s, n);
  buf[n] = '\0';
  return cylstab_parse_number(buf, out, why);
}

/* A name value (aero, method): the whole value, spaces around it allowed,
 * into name (cap bytes); -1 if it is empty, too long or holds a space. */
static int parse_name(const char *value, char *name, size_t cap) {
  while (*value == ' ' || *value == '\t')
    value++;
  size_t n = strlen(value);
  while (n > 0 && (value[n - 1] == ' ' || value[n - 1] == '\t'))
    n--;
  if (n == 0 || n >= cap || memchr(value, ' ', n) != NULL ||
      memchr(value, '\t', n) != NULL)
    return -1;
  memcpy(name, value, n);
  name[n] = '\0';
  return 0;
}

/* The key nearest to an unknown name, by the optimal string alignment
 * distance (insertions, deletions, substitutions and transpositions of
 * neighbours, case-insensitive), when it is at most 1 + len/4 (dleta ->
 * delta, Jy -> jy): " (did you mean 'KEY'?)" into buf, else "". */
static void suggest_key(const char *name, char *buf, size_t len) {
  buf[0] = '\0';
  size_t n = strlen(name);
  if (n == 0 || n > 62)
    return;
  size_t best_d = (size_t)-1;
  const char *best = NULL;
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    const char *k = cylstab_params_info(i)->key;
    size_t m = strlen(k);
    if (m > 62)
      continue;
    size_t d[64][64];
    for (size_t a = 0; a <= n; a++)
      d[a][0] = a;
    for (size_t b = 0; b <= m; b++)
      d[0][b] = b;
    for (size_t a = 1; a <= n; a++)
      for (size_t b = 1; b <= m; b++) {
        int ca = tolower((unsigned char)name[a - 1]),
            cb = tolower((unsigned char)k[b - 1]);
        size_t v = d[a - 1][b - 1] + (ca != cb);
        if (d[a - 1][b] + 1 < v)
          v = d[a - 1][b] + 1;
        if (d[a][b - 1] + 1 < v)
          v = d[a][b - 1] + 1;
        if (a > 1 && b > 1 && ca == tolower((unsigned char)k[b - 2]) &&
            tolower((unsigned char)name[a - 2]) == cb &&
            d[a - 2][b - 2] + 1 < v)
          v = d[a - 2][b - 2] + 1;
        d[a][b] = v;
      }
    if (d[n][m] < best_d) {
      best_d = d[n][m];
      best = k;
    }
  }
  if (best != NULL && best_d <= 1 + n / 4)
    snprintf(buf, len, " (did you mean '%s'?)", best);
}

int cylstab_params_set(cylstab_params *p, const char *key, const char *value,
                       cylstab_diag *diag) {
  const cylstab_param_info *info = cylstab_params_find(key);
  if (info == NULL) {
    char hint[96];
    suggest_key(key, hint, sizeof hint);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "unknown parameter '%s'%s (see `cylstab params` "
                            "for the keys)",
                            key, hint);
  }
  char *base = (char *)p;
  char range[96];
  describe_range(info, range, sizeof range);
  switch (info->type) {
  case CYLSTAB_PARAM_DOUBLE: {
    double v;
    const char *s = value;
    while (*s == ' ' || *s == '\t')
      s++;
    if (info->optional && *s == '\0') {
      *(double *)(base + info->offset) = NAN;
      return CYLSTAB_OK;
    }
    const char *why;
    if (parse_double(value, &v, &why) != 0)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                              "%s: '%s' is %s (accepted: %s)", key, value, why,
                              range);
    if (!in_range(info, v))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                              "%s = %g is out of range (accepted: %s)", key, v,
                              range);
    *(double *)(base + info->offset) = v;
    return CYLSTAB_OK;
  }
  case CYLSTAB_PARAM_LONG: {
    double v;
    const char *why;
    if (parse_double(value, &v, &why) != 0 || v != floor(v))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                              "%s: '%s' is not an integer (accepted: %s)", key,
                              value, range);
    if (!in_range(info, v))
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                              "%s = %g is out of range (accepted: %s)", key, v,
                              range);
    *(long *)(base + info->offset) = (long)v;
    return CYLSTAB_OK;
  }
  case CYLSTAB_PARAM_AERO: {
    cylstab_aero_kind k;
    char name[32];
    if (parse_name(value, name, sizeof name) != 0 ||
        cylstab_aero_kind_parse(name, &k) != CYLSTAB_OK)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                              "aero: unknown table '%s' (accepted: piecewise, "
                              "printed, linear)",
                              value);
    *(cylstab_aero_kind *)(base + info->offset) = k;
    return CYLSTAB_OK;
  }
  case CYLSTAB_PARAM_CHOICE: {
    char name[32];
    if (parse_name(value, name, sizeof name) == 0)
      for (int i = 0; info->choices[i] != NULL; i++)
        if (strcmp(name, info->choices[i]) == 0) {
          *(int *)(base + info->offset) = i;
          return CYLSTAB_OK;
        }
    char names[96];
    choice_names(info, names, sizeof names);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "%s: unknown value '%s' (accepted: %s)", key, value,
                            names);
  }
  case CYLSTAB_PARAM_METHOD: {
    char name[32];
    int ok = parse_name(value, name, sizeof name) == 0;
    if (ok && strcmp(name, "adams") == 0)
      *(cylstab_ode_method *)(base + info->offset) = CYLSTAB_METHOD_ADAMS;
    else if (ok && strcmp(name, "bdf") == 0)
      *(cylstab_ode_method *)(base + info->offset) = CYLSTAB_METHOD_BDF;
    else
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                              "method: unknown method '%s' (accepted: adams, "
                              "bdf)",
                              value);
    return CYLSTAB_OK;
  }
  }
  return CYLSTAB_ERR_INPUT;
}

/* The speed by any of its names. */
static int is_speed_name(const char *key) {
  return strcmp(key, "nu") == 0 || strcmp(key, "velocity") == 0 ||
         strcmp(key, "velocity_ms") == 0;
}

int cylstab_params_check_numeric(const char *key, cylstab_diag *diag) {
  if (key == NULL || *key == '\0')
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "a parameter key is required");
  if (is_speed_name(key))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "'%s' is the flow speed, not a parameter: the "
                            "speed is given by --nu or --velocity",
                            key);
  const cylstab_param_info *info = cylstab_params_find(key);
  if (info == NULL) {
    char hint[96];
    suggest_key(key, hint, sizeof hint);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "unknown parameter '%s'%s (see `cylstab params` "
                            "for the keys)",
                            key, hint);
  }
  switch (info->type) {
  case CYLSTAB_PARAM_DOUBLE:
    return CYLSTAB_OK;
  case CYLSTAB_PARAM_LONG:
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "'%s' is an integer setting, not a numeric "
                            "parameter (one that takes any real value in a "
                            "range)",
                            key);
  case CYLSTAB_PARAM_CHOICE: {
    char names[96];
    choice_names(info, names, sizeof names);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "'%s' is not a numeric parameter (it names one "
                            "of: %s)",
                            key, names);
  }
  case CYLSTAB_PARAM_AERO:
  case CYLSTAB_PARAM_METHOD:
    break;
  }
  return cylstab_diag_set(
      diag, CYLSTAB_ERR_INPUT, "params", 0,
      "'%s' is not a numeric parameter (it names a %s)", key,
      info->type == CYLSTAB_PARAM_AERO ? "table: piecewise, printed or linear"
                                       : "method: adams or bdf");
}

int cylstab_params_set_number(cylstab_params *p, const char *key, double v,
                              cylstab_diag *diag) {
  int st = cylstab_params_check_numeric(key, diag);
  if (st != CYLSTAB_OK)
    return st;
  const cylstab_param_info *info = cylstab_params_find(key);
  char range[96];
  describe_range(info, range, sizeof range);
  if (!isfinite(v))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "%s: %g is not a finite number (accepted: %s)", key,
                            v, range);
  if (!in_range(info, v))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "%s = %.17g is out of range (accepted: %s)", key, v,
                            range);
  *(double *)((char *)p + info->offset) = v;
  return CYLSTAB_OK;
}

int cylstab_params_get_number(const cylstab_params *p, const char *key,
                              double *v, cylstab_diag *diag) {
  int st = cylstab_params_check_numeric(key, diag);
  if (st != CYLSTAB_OK)
    return st;
  const cylstab_param_info *info = cylstab_params_find(key);
  double x = *(const double *)((const char *)p + info->offset);
  if (info->optional && isnan(x)) {
    cylstab_derived d;
    if ((st = cylstab_params_derive(p, &d, diag)) != CYLSTAB_OK)
      return st;
    x = strcmp(key, "R") == 0    ? d.R
        : strcmp(key, "R1") == 0 ? d.R1
                                 : d.L_over_l;
  }
  *v = x;
  return CYLSTAB_OK;
}

int cylstab_params_assign(cylstab_params *p, const char *assignment,
                          cylstab_diag *diag) {
  const char *eq = strchr(assignment, '=');
  if (eq == NULL || eq == assignment)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "expected key=value, got '%s'", assignment);
  char key[64];
  size_t n = (size_t)(eq - assignment);
  while (n > 0 && (assignment[n - 1] == ' ' || assignment[n - 1] == '\t'))
    n--;
  if (n >= sizeof key)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "key too long in '%s'", assignment);
  memcpy(key, assignment, n);
  key[n] = '\0';
  return cylstab_params_set(p, key, eq + 1, diag);
}

struct load_ctx {
  cylstab_params *p;
  int status;
  char msg[200];              /* the first error, without file and line */
  int err_line;               /* line of the first handler error */
  unsigned char seen[N_KEYS]; /* keys already given in this file */
  cylstab_ini_lines rd;       /* the whole-line reader (ini_impl.h) */
};

static int load_handler(void *user, const char *section, const char *name,
                        const char *value) {
  struct load_ctx *ctx = user;
  if (ctx->status != CYLSTAB_OK)
    return 1; /* first error only; ini_parse reports its line */
  if (strcmp(section, "derived") == 0 || strcmp(section, "speed") == 0)
    return 1;
  const cylstab_param_info *info = cylstab_params_find(name);
  if (info != NULL && section[0] != '\0' &&
      strcmp(section, info->section) != 0) {
    ctx->status = CYLSTAB_ERR_INPUT;
    ctx->err_line = ctx->rd.line;
    snprintf(ctx->msg, sizeof ctx->msg,
             "key '%.40s' belongs in section [%s], not [%.40s]", name,
             info->section, section);
    return 0;
  }
  /* libinih hands an indented line on to the previous key as a further
   * value (multi-line values): refuse it, and a key given twice, rather
   * than letting the last one win silently. */
  if (info != NULL && ctx->seen[info - table]++) {
    ctx->status = CYLSTAB_ERR_INPUT;
    ctx->err_line = ctx->rd.line;
    snprintf(ctx->msg, sizeof ctx->msg,
             "key '%.40s' given twice (or an indented line continues its "
             "value)",
             name);
    return 0;
  }
  cylstab_diag inner;
  cylstab_diag_clear(&inner);
  int st = cylstab_params_set(ctx->p, name, value, &inner);
  if (st != CYLSTAB_OK) {
    ctx->status = st;
    ctx->err_line = ctx->rd.line;
    snprintf(ctx->msg, sizeof ctx->msg, "%.180s", inner.message);
    return 0;
  }
  return 1;
}

int cylstab_params_load_file(cylstab_params *p, FILE *f, const char *name,
                             cylstab_diag *diag) {
  cylstab_params work = *p;
  struct load_ctx ctx;
  memset(&ctx, 0, sizeof ctx);
  ctx.p = &work;
  ctx.status = CYLSTAB_OK;
  ctx.rd.f = f;
  ctx.rd.max_bytes = CYLSTAB_PARAMS_MAX_BYTES;
  ctx.rd.what = "a parameter file";
  int rc =
      ini_parse_stream(cylstab_ini_lines_read, &ctx.rd, load_handler, &ctx);
  /* fopen succeeds on a directory, reading then fails (EISDIR) */
  if (ferror(f))
    rc = -1;
  if (rc < 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", rc,
                            "--params %.100s: cannot open or read the file",
                            name);
  /* the first error in file order: a rejected key, a malformed line, or
   * the reader's refusal (reading stops there, so it comes last) */
  int line = 0, status = CYLSTAB_OK;
  const char *msg = "";
  if (ctx.status != CYLSTAB_OK) {
    line = ctx.err_line;
    status = ctx.status;
    msg = ctx.msg;
  }
  if (rc > 0 && (status == CYLSTAB_OK || rc < line)) {
    line = rc;
    status = CYLSTAB_ERR_INPUT;
    msg = "not a 'key = value' line or section";
  }
  if (ctx.rd.read_status != CYLSTAB_OK &&
      (status == CYLSTAB_OK || ctx.rd.read_line < line)) {
    line = ctx.rd.read_line;
    status = ctx.rd.read_status;
    msg = ctx.rd.read_msg;
  }
  if (status != CYLSTAB_OK)
    return cylstab_diag_set(diag, status, "params", line, "%.100s:%d: %s", name,
                            line, msg);
  *p = work;
  return CYLSTAB_OK;
}

int cylstab_params_load(cylstab_params *p, const char *path,
                        cylstab_diag *diag) {
  FILE *f = fopen(path, "r");
  if (f == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", errno,
                            "--params %.100s: cannot open the file: %s", path,
                            strerror(errno));
  /* fopen opens a directory (reading it then fails): say what it is */
  struct stat st_in;
  if (fstat(fileno(f), &st_in) == 0 && S_ISDIR(st_in.st_mode)) {
    fclose(f);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", EISDIR,
                            "--params %.100s: a directory (need a parameter "
                            "file)",
                            path);
  }
  int st = cylstab_params_load_file(p, f, path, diag);
  fclose(f);
  return st;
}

/* The derived groups, unchecked. */
static void compute_derived(const cylstab_params *p, cylstab_derived *out) {
  memset(out, 0, sizeof *out);
  out->s = PI * p->D * p->D / 4.0;
  out->R_given = !isnan(p->R);
  out->R1_given = !isnan(p->R1);
  out->L_over_l_given = !isnan(p->L_over_l);
  out->R = out->R_given ? p->R : p->rho * out->s * p->l / (2.0 * p->mass);
  out->R1 = out->R1_given
                ? p->R1
                : p->rho * out->s * p->L * p->l * p->l / (2.0 * p->Jy);
  out->L_over_l = out->L_over_l_given ? p->L_over_l : p->L / p->l;
  out->k = out->L_over_l / 2.0;
  out->w0 = sqrt(p->g / p->l);
  out->v_scale = sqrt(p->g * p->l);
  out->Jy_ml2 = p->Jy / (p->mass * p->l * p->l);
  out->rho_sl_m = p->rho * out->s * p->l / p->mass;
  double damp = p->mu * out->L_over_l;
  double net = damp - p->mys * out->k;
  out->delta_eff =
      (net != 0.0 && damp / net > 0.0) ? p->delta * damp / net : NAN;
  out->eps_vdp = p->my_b != 0.0 ? damp * sqrt(out->R1 / fabs(p->my_b)) : NAN;
}

/* Derived groups are checked like given keys: each comes from positive
 * finite inputs, so a result that is not finite and > 0 is an overflow or
 * an underflow of the inputs (D = 1e200 gives R = inf, l = 1e-300 gives
 * R1 = 0), refused naming the inputs it comes from. A given R, R1 or
 * L_over_l was checked against its own range when it was set (R = 0 is a
 * legitimate limit) and is not checked again. */
static int check_derived(const cylstab_derived *d, cylstab_diag *diag) {
  const struct {
    const char *what;
    double v;
    int given;
    int group; /* a group of the equations: at most CYLSTAB_GROUP_MAX */
  } g[] = {
      {"R = rho s l/(2 m) = %s from rho, D, l, mass", d->R, d->R_given, 1},
      {"R1 = rho s L l^2/(2 Jy) = %s from rho, D, L, l, Jy", d->R1, d->R1_given,
       1},
      {"L_over_l = L/l = %s from L, l", d->L_over_l, d->L_over_l_given, 1},
      {"w0 = sqrt(g/l) = %s from g, l", d->w0, 0, 0},
      {"v_scale = sqrt(g l) = %s from g, l", d->v_scale, 0, 0},
      {"s = pi D^2/4 = %s from D", d->s, 0, 0},
      {"Jy/(m l^2) = %s from Jy, mass, l", d->Jy_ml2, 0, 1},
      {"rho s l/m = %s from rho, D, l, mass", d->rho_sl_m, 0, 1},
  };
  for (size_t i = 0; i < sizeof g / sizeof g[0]; i++) {
    if (g[i].given)
      continue;
    int bad = !(isfinite(g[i].v) && g[i].v > 0.0);
    if (!bad && !(g[i].group && g[i].v > CYLSTAB_GROUP_MAX))
      continue;
    char num[40], what[160];
    cylstab_format_double(g[i].v, num, sizeof num);
    snprintf(what, sizeof what, g[i].what, num);
    if (bad)
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                              "%s: must be finite and > 0 (the inputs "
                              "overflow or underflow a double)",
                              what);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "%s: more than the model can represent (a group "
                            "of the equations is at most %g)",
                            what, CYLSTAB_GROUP_MAX);
  }
  /* groups of the damping, NaN where they do not apply */
  const struct {
    const char *what;
    double v;
  } h[] = {
      {"delta_eff = delta mu(L/l)/(mu(L/l) - mys k) = %s from delta, mu, "
       "mys, L, l",
       d->delta_eff},
      {"eps = mu (L/l) sqrt(R1/|my_b|) = %s from mu, L, l, R1, my_b",
       d->eps_vdp},
  };
  for (size_t i = 0; i < sizeof h / sizeof h[0]; i++) {
    if (!(fabs(h[i].v) > CYLSTAB_GROUP_MAX))
      continue;
    char num[40], what[160];
    cylstab_format_double(h[i].v, num, sizeof num);
    snprintf(what, sizeof what, h[i].what, num);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "%s: more than the model can represent (a group "
                            "of the equations is at most %g)",
                            what, CYLSTAB_GROUP_MAX);
  }
  return CYLSTAB_OK;
}

int cylstab_params_validate(const cylstab_params *p, cylstab_diag *diag) {
  if (p->valid_angle > p->valid_angle_max)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "valid_angle = %g must not exceed valid_angle_max "
                            "= %g",
                            p->valid_angle, p->valid_angle_max);
  if (!(p->pendulum_lo < 1.0 && 1.0 < p->pendulum_hi))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "the pendulum band pendulum_lo = %g .. "
                            "pendulum_hi = %g must contain the pendulum "
                            "frequency 1",
                            p->pendulum_lo, p->pendulum_hi);
  if (!(p->rest_amp < p->roll_amp_min))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "rest_amp = %g must be below roll_amp_min = %g "
                            "(rest is below any yaw-only swing)",
                            p->rest_amp, p->roll_amp_min);
  if (!(p->eq_beta_lo < p->eq_beta_hi))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "eq_beta_lo = %g must be below eq_beta_hi = %g",
                            p->eq_beta_lo, p->eq_beta_hi);
  if (p->settle_t_min >= p->settle_t_max)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "settle_t_min = %g must be below settle_t_max = %g",
                            p->settle_t_min, p->settle_t_max);
  cylstab_classify_opts co;
  cylstab_classify_opts_from_params(p, &co);
  double span = cylstab_classify_min_span(&co);
  if (p->settle_t_max < span)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "settle_t_max = %g must be at least settle_t_min "
                            "+ 2 settle_window = %g (two windows to compare)",
                            p->settle_t_max, span);
  if (p->cont_ds_min > p->cont_ds || p->cont_ds > p->cont_ds_max)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "continuation steps must satisfy cont_ds_min <= "
                            "cont_ds <= cont_ds_max (got %g, %g, %g)",
                            p->cont_ds_min, p->cont_ds, p->cont_ds_max);
  /* a step shorter than the accuracy of each corrected point cannot be
   * told from no step: the branch would make no progress */
  if (p->cont_ds_min < p->newton_tol)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "cont_ds_min = %g must be at least newton_tol = "
                            "%g (a shorter step is below the accuracy of the "
                            "points it joins)",
                            p->cont_ds_min, p->newton_tol);
  if (p->curve_ds_min > p->curve_ds || p->curve_ds > p->curve_ds_max)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "curve steps must satisfy curve_ds_min <= "
                            "curve_ds <= curve_ds_max (got %g, %g, %g)",
                            p->curve_ds_min, p->curve_ds, p->curve_ds_max);
  if (!(p->curve_nu_min < p->curve_nu_max))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "params", 0,
                            "curve_nu_min = %g must be below curve_nu_max = "
                            "%g",
                            p->curve_nu_min, p->curve_nu_max);
  cylstab_derived d;
  compute_derived(p, &d);
  return check_derived(&d, diag);
}

void cylstab_format_double(double v, char *buf, size_t len) {
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(buf, len, "%.*g", prec, v);
    if (strtod(buf, NULL) == v)
      return;
  }
}

double cylstab_round15(double v) {
  if (!isfinite(v))
    return v;
  char buf[40];
  snprintf(buf, sizeof buf, "%.15g", v);
  return strtod(buf, NULL);
}

void cylstab_params_format(const cylstab_params *p, size_t i, char *buf,
                           size_t len) {
  const cylstab_param_info *info = cylstab_params_info(i);
  if (info == NULL || len == 0) {
    if (len > 0)
      buf[0] = '\0';
    return;
  }
  const char *base = (const char *)p;
  switch (info->type) {
  case CYLSTAB_PARAM_DOUBLE: {
    double v = *(const double *)(base + info->offset);
    if (isnan(v))
      snprintf(buf, len, "%s", "");
    else
      cylstab_format_double(v, buf, len);
    break;
  }
  case CYLSTAB_PARAM_LONG:
    snprintf(buf, len, "%ld", *(const long *)(base + info->offset));
    break;
  case CYLSTAB_PARAM_AERO:
    snprintf(buf, len, "%s",
             cylstab_aero_kind_name(
                 *(const cylstab_aero_kind *)(base + info->offset)));
    break;
  case CYLSTAB_PARAM_CHOICE:
    snprintf(buf, len, "%s",
             info->choices[*(const int *)(base + info->offset)]);
    break;
  case CYLSTAB_PARAM_METHOD:
    snprintf(buf, len, "%s",
             *(const cylstab_ode_method *)(base + info->offset) ==
                     CYLSTAB_METHOD_BDF
                 ? "bdf"
                 : "adams");
    break;
  }
}

int cylstab_params_derive(const cylstab_params *p, cylstab_derived *out,
                          cylstab_diag *diag) {
  int st = cylstab_params_validate(p, diag);
  if (st != CYLSTAB_OK)
    return st;
  compute_derived(p, out);
  return CYLSTAB_OK;
}

int cylstab_params_speed(const cylstab_params *p, double nu, double velocity,
                         cylstab_speed *out, cylstab_diag *diag) {
  double vs = sqrt(p->g * p->l);
  if (!(nu > 0.0) && !(velocity > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "speed", 0,
                            "the flow speed must be positive (nu > 0 or "
                            "--velocity > 0 m/s): the model is singular at "
                            "nu = 0");
  if (!(nu > 0.0))
    nu = velocity / vs;
  if (!isfinite(nu))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "speed", 0,
                            "the flow speed must be a finite number");
  if (!(nu >= CYLSTAB_NU_MIN))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "speed", 0,
                            "nu = %g: below the smallest accepted speed, nu "
                            ">= %g (CYLSTAB_NU_MIN: the aerodynamic terms "
                            "scale like nu^2 and the linearization's tests "
                            "fail below ~2e-5)",
                            nu, CYLSTAB_NU_MIN);
  out->nu = nu;
  out->velocity = nu * vs;
  out->Re = out->velocity * p->D / p->nu_air;
  out->Sh = 1.0 / (2.0 * PI * nu);
  if (!(isfinite(out->velocity) && out->velocity > 0.0 && isfinite(out->Re) &&
        out->Re > 0.0 && out->Sh > 0.0))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "speed", 0,
                            "nu = %g: the speed %g m/s or the Reynolds number "
                            "v D/nu_air = %g is not finite and > 0",
                            nu, out->velocity, out->Re);
  return CYLSTAB_OK;
}
