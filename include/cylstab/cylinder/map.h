/* cylstab/cylinder/map.h — the regime map: sweeps in the speed nu, each speed
 * integrated past its transient and classified (classify.h).
 *
 * Grid: nu_i = a + i*step rounded to 15 significant digits (the decimal
 * meant: cylstab_grid_point), i = 0 .. N-1, the last one <= b (+1e-9
 * step).
 *
 * Sweeps:
 *   up    each speed starts from the final state of the previous one, the
 *         first from y0 ("warm starts": the motion is followed along its
 *         attractor, so the transient is short);
 *   down  the same from the top;
 *   both  the two, side by side on two threads; where their verdicts
 *         differ (regime, or roll amplitude by more than hyst_tol) two
 *         attractors coexist: hysteresis;
 *   cold  every speed from y0 (independent, parallel over the speeds).
 * A speed that diverged, or ended at rest (regime rest: at the equilibrium
 * to within rest_amp, where a state carries no perturbation and would stay
 * there even where the equilibrium is unstable), hands y0 on instead of
 * its state: the next speed restarts from the default perturbation, and
 * its point says so (restart, and the CSV's note column). With predict
 * (map_predict = 1), a settled periodic motion (one roll maximum per
 * period) is integrated on to its next roll maximum (the section gamma' =
 * 0, gamma above its midline), and where the two previous speeds of the
 * sweep both ended on the section in the same regime the next speed starts
 * from the secant prediction 2 y_k - y_{k-1} of the orbit's point on the
 * section: the start is then off the new orbit by O(step^2) instead of
 * O(step), and settles in fewer windows.
 *
 * Each speed is integrated with fixed steps of map_step window by window
 * (cylstab_settle): from a cold start after settle_t_min, until two
 * successive windows agree or settle_t_max. The integrator (map_order): 0
 * = the classical RK4 of rk4.h (four right-hand sides per step); k > 0 =
 * the Adams-Bashforth-Moulton predictor-corrector of abm.h of order k (two
 * per step), restarted at every speed. Every step is a sample of the
 * classified series.
 * With t_fixed > 0 the map is instead the brute-force method of the paper:
 * every speed from y0 over tau in [0, t_fixed], the whole series classified
 * afterwards (cylstab_classify_series).
 *
 * Cross-check (floquet): at every speed with a periodic verdict (yaw-only
 * or constant-roll) the periodic orbit is solved by multiple shooting
 * (periodic.h) from the settled state (CVODE, no transient: the guess is
 * taken over orbit_window) and its Floquet multipliers written beside the
 * verdict: a stable orbit (all nontrivial |mu| <= 1 + floquet_tol) agrees
 * with a periodic verdict; beating is born where a complex pair leaves the
 * unit circle. Costs ~0.1-0.2 s per speed.
 *
 * Results do not depend on the number of threads: the work of each sweep
 * and each cold speed is the same whichever thread does it. */
#ifndef CYLSTAB_CYLINDER_MAP_H
#define CYLSTAB_CYLINDER_MAP_H

#include "cylstab/core/classify.h"
#include "cylstab/core/errors.h"
#include "cylstab/core/periodic.h"
#include "cylstab/cylinder/model.h"

#include <signal.h>
#include <stdio.h>

typedef enum cylstab_sweep {
  CYLSTAB_SWEEP_UP = 0,
  CYLSTAB_SWEEP_DOWN = 1,
  CYLSTAB_SWEEP_BOTH = 2,
  CYLSTAB_SWEEP_COLD = 3
} cylstab_sweep;

/* "up", "down", "both", "cold" <-> the enum; parse: CYLSTAB_ERR_INPUT on an
 * unknown name. */
const char *cylstab_sweep_name(cylstab_sweep s);
int cylstab_sweep_parse(const char *name, cylstab_sweep *out);

/* Called after each speed with the number done and the total (serialised:
 * never from two threads at once). */
typedef void (*cylstab_map_progress_fn)(size_t done, size_t total, void *user);

typedef struct cylstab_map_opts {
  double nu_a, nu_b, nu_step;
  cylstab_sweep sweep;
  int threads;     /* >= 1 */
  double h;        /* step (map_step) */
  int order;       /* sweeps: 0 RK4, k > 0 Adams-Bashforth-Moulton (abm.h) */
  double t_fixed;  /* > 0: brute force over [0, t_fixed] */
  double hyst_tol; /* relative roll-amplitude difference */
  int predict;     /* secant predictor on the roll section */
  int floquet;     /* cross-check periodic verdicts with shooting */
  int floquet_from_sim;           /* 1: its Newton solve always starts from a
                                   * simulation of the final state (the slower
                                   * start, for comparison); 0: from the final state
                                   * with the settled window's period where that is
                                   * unambiguous */
  cylstab_periodic_opts periodic; /* its settings */
  double y0[CYLSTAB_NSTATE];
  int y0_euler; /* 1: y0 holds the body's Euler angles and rates, converted
                 * to the state at each speed (cylstab_model_from_euler) */
  cylstab_classify_opts classify;
  cylstab_map_progress_fn progress; /* may be NULL */
  void *progress_user;
  /* may be NULL; when *cancel becomes non-zero (a signal handler sets it)
   * the map stops before its next speed with CYLSTAB_INTERRUPTED */
  const volatile sig_atomic_t *cancel;
  /* most steps of map_step one speed may take: settle_t_max / h (t_fixed /
   * h for the brute force) + 1 above it is refused (series_max_rows); 0 =
   * no bound */
  size_t max_samples;
} cylstab_map_opts;

/* Defaults from a parameter set: up sweep, 1 thread, y0 = the default start
 * of `simulate` for the model p selects (cylstab_model_start_default: for
 * system (10) the state all zero but beta = 0.01; for the large model the
 * Euler angles all zero but psi = 0.01, y0_euler = 1); the grid is left
 * to the caller. */
void cylstab_map_opts_from_params(const cylstab_params *p,
                                  cylstab_map_opts *out);

/* The members of o that come from a parameter set (h, order, hyst_tol,
 * predict, max_samples, periodic, classify) from p, the others (grid,
 * sweep, threads, t_fixed, floquet, y0, y0_euler, progress, cancel) left as
 * they are: the options of one row of a grid whose parameter may be a
 * setting of the map. */
void cylstab_map_opts_set_params(const cylstab_params *p, cylstab_map_opts *o);

/* Why a warm sweep started a speed from y0 (cylstab_map_point.restart). */
enum {
  CYLSTAB_MAP_RESTART_REST = 1,    /* the previous speed ended at rest */
  CYLSTAB_MAP_RESTART_DIVERGED = 2 /* the previous speed diverged */
};

/* The note for the CSV ("" for 0). */
const char *cylstab_map_restart_note(int restart);

typedef struct cylstab_map_point {
  double nu, velocity; /* velocity in m/s */
  cylstab_sweep sweep; /* UP, DOWN or COLD */
  cylstab_classification c;
  double t_integrated; /* tau integrated at this speed */
  double y_end[CYLSTAB_NSTATE];
  int section; /* 1: y_section is the state at a roll maximum */
  double y_section[CYLSTAB_NSTATE];
  /* Floquet cross-check (opts.floquet, periodic verdicts only):
   * floquet = 1 orbit found, -1 not found (floquet_note says why), 0 not
   * attempted. */
  int floquet;
  double orbit_period; /* tau */
  double mu_max;       /* largest nontrivial |multiplier| */
  size_t n_unstable;   /* nontrivial |mu| > 1 + floquet_tol */
  char floquet_note[96];
  int restart; /* 0, or CYLSTAB_MAP_RESTART_*: started from y0 */
  /* diverged where the state left the domain of the model's coordinates:
   * the code of cylstab_model_domain (the large model), else 0 */
  int singular;
} cylstab_map_point;

typedef struct cylstab_map {
  size_t n_nu;
  cylstab_map_point *up, *down, *cold; /* n_nu each, or NULL */
  double w0;                           /* 1/s, to convert frequencies */
  int floquet;                         /* the cross-check was run */
} cylstab_map;

/* Number of grid speeds for a:b:step, or 0 if the grid is invalid. */
size_t cylstab_map_grid_size(double a, double b, double step);

/* The checks of cylstab_map_run on its options alone (grid, threads,
 * step, order, windows): CYLSTAB_ERR_INPUT naming the key. */
int cylstab_map_opts_check(const cylstab_map_opts *o, cylstab_diag *diag);

/* Number of speed runs the map of o makes: the grid's speeds times the
 * sweeps (two for both). */
size_t cylstab_map_points(const cylstab_map_opts *o);

/* Compute the map. Bad grid (a <= 0, a >= b, step <= 0), threads < 1 or
 * h <= 0: CYLSTAB_ERR_INPUT, nothing allocated. A right-hand-side failure
 * is a negative status with the speed in diag; a cancel request
 * CYLSTAB_INTERRUPTED (nothing kept). On success free with
 * cylstab_map_free (accepts NULL members). */
int cylstab_map_run(const cylstab_model *model, const cylstab_map_opts *opts,
                    cylstab_map *out, cylstab_diag *diag);
void cylstab_map_free(cylstab_map *map);

/* The settled motion at one speed nu as the map computes it. nu_from <= 0
 * (or == nu): from y0, as the first speed of a sweep (a cold start). Else
 * at the end of a warm sweep from nu_from to nu (up or down) over the
 * speeds nu_from + i (nu - nu_from)/k, k = ceil(|nu - nu_from| / nu_step),
 * the last one exactly nu: the branch a slowly changing tunnel speed
 * follows. With opts->floquet the cross-check is run at nu alone. The
 * grid fields nu_a, nu_b of opts are not used. */
int cylstab_map_speed(const cylstab_model *model, const cylstab_map_opts *opts,
                      double nu, double nu_from, cylstab_map_point *out,
                      cylstab_diag *diag);

/* 1 where up and down verdicts at grid speed i differ (both present). */
int cylstab_map_differs(const cylstab_map *map, size_t i, double hyst_tol);

/* CSV with a header line: nu,velocity_ms,sweep,regime,roll_amp,yaw_amp,
 * mod_depth,yaw_freq,roll_freq,valid,max_angle,env_max,env_min,mod_period,
 * settle_tau,tau_integrated (and with floquet: period (of the orbit
 * solved by shooting), mu_max,n_unstable,floquet_note), note (empty, or
 * why a warm sweep restarted the speed from y0, and for a motion that
 * diverged at the coordinate singularity of the large model which one it
 * reached; no commas) — frequencies as omega/w0
 * (the pendulum is 1), mod_period and times in tau; every number in the
 * shortest form that reads back to the same double, "nan" where it does
 * not apply; up rows, then down rows, then cold rows, each in increasing
 * nu. Returns CYLSTAB_ERR_IO if the stream failed. */
int cylstab_map_write_csv(const cylstab_map *map, FILE *f);

/* The two parts of cylstab_map_write_csv: the header line (floquet: with
 * the cross-check's columns), and the rows, each preceded by prefix (e.g.
 * "0.05," for the extra parameter of a grid row; "" for none). */
int cylstab_map_write_csv_header(int floquet, FILE *f);
int cylstab_map_write_csv_rows(const cylstab_map *map, const char *prefix,
                               FILE *f);

/* One line of bands for a sweep, e.g.
 * "yaw-only 0.50-2.20 | constant-roll 2.21-2.29 | beating 2.30-3.50
 * (depth 0.0112-0.093)" (runs of equal regime, from the first to the last
 * grid speed of the run; validity levels do not split runs; a beating run
 * gives the smallest and largest envelope modulation depth of its speeds,
 * the margin over mod_depth_min). */
int cylstab_map_bands(const cylstab_map *map, cylstab_sweep which, char *buf,
                      size_t len);

/* The same bands with every verdict judged again at the envelope threshold
 * mod_depth_min = depth_min in (0, 1) (cylstab_classify_rejudge: the
 * settled motions of this run, not a new integration); opts: the
 * classification options of the run. CYLSTAB_ERR_INPUT without the sweep,
 * opts NULL, depth_min outside (0, 1), or buf too small. */
int cylstab_map_bands_at_depth(const cylstab_map *map, cylstab_sweep which,
                               const cylstab_classify_opts *opts,
                               double depth_min, char *buf, size_t len);

/* The speeds of a sweep whose verdict is regime, as runs "2.55-2.63, 2.70";
 * "none" if there are none. CYLSTAB_ERR_INPUT without the sweep, or if buf
 * is too small. */
int cylstab_map_regime_runs(const cylstab_map *map, cylstab_sweep which,
                            cylstab_regime regime, char *buf, size_t len);

/* The speeds where up and down differ, as runs "2.31-2.45, 3.10"; "none"
 * if there are none. */
int cylstab_map_hysteresis(const cylstab_map *map, double hyst_tol, char *buf,
                           size_t len);

/* With the Floquet cross-check (map->floquet): the speeds of a sweep whose
 * periodic verdict (yaw-only, constant-roll) sits next to an orbit the
 * cross-check found unstable, as runs "2.76-2.79"; "none" if there are
 * none. A stable periodic orbit is what such a verdict means (docs/model.md
 * section 7); next to an unstable one the motion is a torus around it or a
 * transient too slow for the windows to see. CYLSTAB_ERR_INPUT without the
 * cross-check or the sweep, or if buf is too small. */
int cylstab_map_floquet_unstable(const cylstab_map *map, cylstab_sweep which,
                                 char *buf, size_t len);

/* The summary `cylstab map` prints on standard error: the bands of each
 * sweep ("up:   yaw-only 0.50-1.18 | ..."), the hysteresis speeds with both
 * sweeps, and with the cross-check the speeds of a periodic verdict next to
 * an unstable orbit; one line each. CYLSTAB_ERR_IO if the stream failed. */
int cylstab_map_write_summary(const cylstab_map *map, double hyst_tol, FILE *f);

/* The same in one line, for a grid of many rows: where each sweep beats,
 * the hysteresis speeds, and the speeds of any irregular, unsettled or
 * diverged verdict, e.g.
 * "beating: up 2.55-2.63, down 2.55-2.63 | hysteresis 2.76-2.79 |
 *  unsettled: up 2.79, down 2.76-2.77". */
int cylstab_map_write_compact(const cylstab_map *map, double hyst_tol, FILE *f);

#endif
