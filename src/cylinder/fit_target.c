/* The calibration target file (fit.h): [free], [observed], [weights],
 * [fit], read with libinih through the whole-line reader of params.c. */
#include "cylstab/cylinder/fit.h"

#include "ini_impl.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A target file is a few hundred bytes. */
#define TARGET_MAX_BYTES (64 * 1024)

void cylstab_fit_target_default(cylstab_fit_target *t) {
  memset(t, 0, sizeof *t);
  /* 0.02: the paper quotes speeds to two decimals (2.28, 2.3, 2.6), all
   * on this grid from 0.5; the default map's bands are read at 0.02 too */
  t->step = 0.02;
  /* 0.05: a speed off by 0.05 (about 0.16 m/s at 3.114 m/s per nu, the
   * paper's resolution of "from about 2.3") is one unit of misfit */
  t->nu_scale = 0.05;
  /* 0.01: an edge quoted as 2.30 is met between 2.29 and 2.31 */
  t->edge_tol = 0.01;
  /* 0.1: an amplitude within 10 % (the gyroscope's error is 3 % of full
   * scale; the model is not expected to do better than 10 %) */
  t->amp_tol = 0.1;
  /* 0.5: an edge is looked for this far on either side of its speed, so
   * that a candidate whose edge is far off still has one (and a residual
   * that says how far) */
  t->edge_search = 0.5;
  /* 0.1: five grid steps; within it the exact location decides whether
   * the edge is met (edge_tol 0.01) */
  t->edge_exact = 0.1;
  t->sweep_both = 1;
}

static const char *const regime_names[] = {"rest", "yaw-only", "constant-roll",
                                           "beating", "irregular"};
static const cylstab_regime regime_values[] = {
    CYLSTAB_REGIME_REST, CYLSTAB_REGIME_YAW_ONLY, CYLSTAB_REGIME_CONSTANT_ROLL,
    CYLSTAB_REGIME_BEATING, CYLSTAB_REGIME_IRREGULAR};
#define N_REGIMES (sizeof regime_names / sizeof regime_names[0])

/* The order of the regimes as the speed rises: neighbours are adjacent. */
static int regime_rank(cylstab_regime r) {
  for (size_t i = 0; i < N_REGIMES; i++)
    if (regime_values[i] == r)
      return (int)i;
  return -1;
}

static int parse_regime(const char *s, size_t len, cylstab_regime *out) {
  for (size_t i = 0; i < N_REGIMES; i++)
    if (strlen(regime_names[i]) == len &&
        strncmp(s, regime_names[i], len) == 0) {
      *out = regime_values[i];
      return 1;
    }
  return 0;
}

/* in the order of cylstab_fit_amp */
static const char *const amp_names[] = {"roll_amp", "yaw_amp", "roll_rate_amp",
                                        "yaw_rate_amp", "mod_depth"};

struct target_ctx {
  cylstab_fit_target t;
  const cylstab_params *base;
  int status;
  int err_line;
  char msg[240];
  cylstab_ini_lines rd;
  /* weights read before their observation: resolved at the end */
  struct {
    char key[CYLSTAB_FIT_KEY_LEN];
    double w;
    int line;
  } weights[CYLSTAB_FIT_MAX_OBS];
  size_t n_weights;
  unsigned seen_fit; /* bits: the [fit] keys given */
};

static int fail(struct target_ctx *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static int fail(struct target_ctx *c, const char *fmt, ...) {
  if (c->status == CYLSTAB_OK) {
    c->status = CYLSTAB_ERR_INPUT;
    c->err_line = c->rd.line;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->msg, sizeof c->msg, fmt, ap);
    va_end(ap);
  }
  return 0;
}

/* A whole finite number. */
static int number(const char *s, size_t len, double *out) {
  char buf[64];
  while (len > 0 && (*s == ' ' || *s == '\t')) {
    s++;
    len--;
  }
  while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\t'))
    len--;
  if (len == 0 || len >= sizeof buf)
    return 0;
  memcpy(buf, s, len);
  buf[len] = '\0';
  char *end;
  errno = 0;
  double v = strtod(buf, &end);
  if (*end != '\0' || errno == ERANGE || !isfinite(v))
    return 0;
  *out = v;
  return 1;
}

/* "A" or "A:B" (n = 1 or 2 numbers; a third field into tail). */
static int split(const char *value, double *a, double *b, int *n,
                 const char **tail) {
  const char *c1 = strchr(value, ':');
  *tail = NULL;
  if (c1 == NULL) {
    *n = 1;
    return number(value, strlen(value), a);
  }
  const char *c2 = strchr(c1 + 1, ':');
  *n = 2;
  if (!number(value, (size_t)(c1 - value), a))
    return 0;
  if (c2 != NULL) {
    *tail = c2 + 1;
    return number(c1 + 1, (size_t)(c2 - c1 - 1), b);
  }
  return number(c1 + 1, strlen(c1 + 1), b);
}

static int is_blank(const char *s) {
  for (; *s; s++)
    if (*s != ' ' && *s != '\t')
      return 0;
  return 1;
}

static int free_key(struct target_ctx *c, const char *name, const char *value) {
  cylstab_fit_target *t = &c->t;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_params_check_numeric(name, &d) != CYLSTAB_OK)
    return fail(c, "[free] %s: %.180s", name, d.message);
  if (strlen(name) >= CYLSTAB_FIT_KEY_LEN)
    return fail(c, "[free] key '%.40s...' is too long", name);
  for (size_t i = 0; i < t->n_free; i++)
    if (strcmp(t->free[i].key, name) == 0)
      return fail(c, "[free] %s given twice (line %d)", name, t->free[i].line);
  if (t->n_free >= CYLSTAB_FIT_MAX_FREE)
    return fail(c, "[free] at most %d free parameters", CYLSTAB_FIT_MAX_FREE);
  double lo = NAN, hi = NAN;
  int n;
  const char *tail;
  if (!split(value, &lo, &hi, &n, &tail) || n != 2)
    return fail(c, "[free] %s = '%.60s': expected LO:HI[:log|:linear]", name,
                value);
  if (!(lo < hi))
    return fail(c, "[free] %s = %.60s: LO must be below HI", name, value);
  int log_scale = lo > 0.0 && hi / lo >= 10.0;
  if (tail != NULL) {
    while (*tail == ' ')
      tail++;
    char word[16] = {0};
    size_t k = 0;
    while (tail[k] && tail[k] != ' ' && tail[k] != '\t' && k < 15) {
      word[k] = tail[k];
      k++;
    }
    if (!is_blank(tail + k) || (strcmp(word, "log") && strcmp(word, "linear")))
      return fail(c, "[free] %s = %.60s: the third field is 'log' or 'linear'",
                  name, value);
    log_scale = strcmp(word, "log") == 0;
    if (log_scale && !(lo > 0.0))
      return fail(c, "[free] %s = %.60s: a log scale needs LO > 0", name,
                  value);
  }
  cylstab_params p = *c->base;
  double ends[2] = {lo, hi};
  for (int k = 0; k < 2; k++) {
    cylstab_diag_clear(&d);
    if (cylstab_params_set_number(&p, name, ends[k], &d) != CYLSTAB_OK)
      return fail(c, "[free] %s: bound %g: %.160s", name, ends[k], d.message);
  }
  cylstab_fit_free *f = &t->free[t->n_free++];
  snprintf(f->key, sizeof f->key, "%s", name);
  f->lo = lo;
  f->hi = hi;
  f->log_scale = log_scale;
  f->line = c->rd.line;
  return 1;
}

static cylstab_fit_obs *new_obs(struct target_ctx *c, const char *name) {
  cylstab_fit_target *t = &c->t;
  if (strlen(name) >= CYLSTAB_FIT_KEY_LEN) {
    fail(c, "[observed] key '%.40s...' is too long", name);
    return NULL;
  }
  /* a key may repeat: constant-roll at 2.28 and at 2.4 are two
   * observations */
  if (t->n_obs >= CYLSTAB_FIT_MAX_OBS) {
    fail(c, "[observed] at most %d observations", CYLSTAB_FIT_MAX_OBS);
    return NULL;
  }
  cylstab_fit_obs *o = &t->obs[t->n_obs];
  memset(o, 0, sizeof *o);
  snprintf(o->key, sizeof o->key, "%s", name);
  o->weight = 1.0;
  o->line = c->rd.line;
  return o;
}

static int observed_key(struct target_ctx *c, const char *name,
                        const char *value) {
  double a = NAN, b = NAN;
  int n;
  const char *tail;
  cylstab_regime r;
  if (parse_regime(name, strlen(name), &r)) {
    if (!split(value, &a, &b, &n, &tail) || tail != NULL)
      return fail(c,
                  "[observed] %s = '%.60s': expected a speed NU or an "
                  "interval A:B",
                  name, value);
    if (n == 1)
      b = a;
    if (!(a >= CYLSTAB_NU_MIN))
      return fail(c,
                  "[observed] %s = %.60s: a speed must be >= %g (the model "
                  "is singular at nu = 0; CYLSTAB_NU_MIN)",
                  name, value, CYLSTAB_NU_MIN);
    if (!(a <= b))
      return fail(c, "[observed] %s = %.60s: A must not exceed B", name, value);
    cylstab_fit_obs *o = new_obs(c, name);
    if (o == NULL)
      return 0;
    o->kind = CYLSTAB_FIT_REGIME;
    o->regime = r;
    o->nu_a = a;
    o->nu_b = b;
    o->value = NAN;
    c->t.n_obs++;
    return 1;
  }
  if (strncmp(name, "edge.", 5) == 0) {
    const char *r1 = name + 5, *dot = strchr(r1, '.');
    cylstab_regime lo_r, hi_r;
    if (dot == NULL || !parse_regime(r1, (size_t)(dot - r1), &lo_r) ||
        !parse_regime(dot + 1, strlen(dot + 1), &hi_r))
      return fail(c,
                  "[observed] %s: an edge is edge.R1.R2 with R1, R2 among "
                  "rest, yaw-only, constant-roll, beating, irregular",
                  name);
    int d = regime_rank(lo_r) - regime_rank(hi_r);
    if (d != 1 && d != -1)
      return fail(c,
                  "[observed] %s: %s and %s are not neighbours (an edge "
                  "joins adjacent regimes of rest, yaw-only, "
                  "constant-roll, beating, irregular)",
                  name, cylstab_regime_name(lo_r), cylstab_regime_name(hi_r));
    if (!split(value, &a, &b, &n, &tail) || n != 1)
      return fail(c, "[observed] %s = '%.60s': expected one speed NU", name,
                  value);
    if (!(a >= CYLSTAB_NU_MIN))
      return fail(c, "[observed] %s = %.60s: a speed must be >= %g", name,
                  value, CYLSTAB_NU_MIN);
    cylstab_fit_obs *o = new_obs(c, name);
    if (o == NULL)
      return 0;
    o->kind = CYLSTAB_FIT_EDGE;
    o->regime = lo_r;
    o->regime_hi = hi_r;
    o->nu_a = o->nu_b = o->value = a;
    c->t.n_obs++;
    return 1;
  }
  for (size_t k = 0; k < sizeof amp_names / sizeof amp_names[0]; k++)
    if (strcmp(name, amp_names[k]) == 0) {
      if (!split(value, &a, &b, &n, &tail) || n != 2 || tail != NULL)
        return fail(c, "[observed] %s = '%.60s': expected NU:VALUE", name,
                    value);
      if (!(a >= CYLSTAB_NU_MIN))
        return fail(c, "[observed] %s = %.60s: a speed must be >= %g", name,
                    value, CYLSTAB_NU_MIN);
      if (!(b > 0.0))
        return fail(c, "[observed] %s = %.60s: the amplitude must be > 0", name,
                    value);
      if (k == CYLSTAB_FIT_MOD_DEPTH && !(b < 1.0))
        return fail(c, "[observed] %s = %.60s: a modulation depth is in (0, 1)",
                    name, value);
      cylstab_fit_obs *o = new_obs(c, name);
      if (o == NULL)
        return 0;
      o->kind = CYLSTAB_FIT_AMP;
      o->amp = (cylstab_fit_amp)k;
      o->nu_a = o->nu_b = a;
      o->value = b;
      c->t.n_obs++;
      return 1;
    }
  return fail(c,
              "[observed] unknown key '%.60s' (a regime: rest, yaw-only, "
              "constant-roll, beating, irregular; edge.R1.R2; roll_amp, "
              "yaw_amp, roll_rate_amp, yaw_rate_amp, mod_depth)",
              name);
}

static int weight_key(struct target_ctx *c, const char *name,
                      const char *value) {
  double w;
  if (!number(value, strlen(value), &w) || !(w > 0.0))
    return fail(c, "[weights] %s = '%.60s': a weight is a number > 0", name,
                value);
  for (size_t i = 0; i < c->n_weights; i++)
    if (strcmp(c->weights[i].key, name) == 0)
      return fail(c, "[weights] %s given twice (line %d)", name,
                  c->weights[i].line);
  if (c->n_weights >= CYLSTAB_FIT_MAX_OBS ||
      strlen(name) >= CYLSTAB_FIT_KEY_LEN)
    return fail(c, "[weights] %s: not an observation key", name);
  snprintf(c->weights[c->n_weights].key, CYLSTAB_FIT_KEY_LEN, "%s", name);
  c->weights[c->n_weights].w = w;
  c->weights[c->n_weights].line = c->rd.line;
  c->n_weights++;
  return 1;
}

/* Bounds of the [fit] settings (fit_key). */
#define FIT_NU_DIST_MAX 10.0
#define FIT_TOL_MIN 1e-6

static int fit_key(struct target_ctx *c, const char *name, const char *value) {
  static const char *const keys[] = {"step",    "nu_scale",    "edge_tol",
                                     "amp_tol", "edge_search", "edge_exact",
                                     "sweep"};
  size_t k = 0;
  while (k < sizeof keys / sizeof keys[0] && strcmp(keys[k], name) != 0)
    k++;
  if (k == sizeof keys / sizeof keys[0])
    return fail(c,
                "[fit] unknown key '%.60s' (step, nu_scale, edge_tol, "
                "amp_tol, edge_search, edge_exact, sweep)",
                name);
  if (c->seen_fit & (1u << k))
    return fail(c, "[fit] %s given twice", name);
  c->seen_fit |= 1u << k;
  if (k == 6) {
    char w[16] = {0};
    if (sscanf(value, " %15s", w) != 1 ||
        (strcmp(w, "up") != 0 && strcmp(w, "both") != 0))
      return fail(c, "[fit] sweep = '%.40s': up or both", value);
    c->t.sweep_both = strcmp(w, "both") == 0;
    return 1;
  }
  double v;
  if (!number(value, strlen(value), &v) || !(v > 0.0))
    return fail(c, "[fit] %s = '%.60s': a number > 0", name, value);
  if (k == 0 && v > 0.5)
    return fail(c, "[fit] step = %g: at most 0.5 (a grid in nu)", v);
  /* the distances in nu (nu_scale, edge_tol, edge_search, edge_exact) at
   * most FIT_NU_DIST_MAX, three times the span of the paper's speeds
   * (0.5 to 3.5): edge_search = 1e308 swept over [-nan, -nan], edge_tol =
   * 1e308 met every edge; nu_scale and amp_tol, which divide residuals,
   * at least FIT_TOL_MIN (nu_scale = 1e-300 gave residuals of 1e300, an
   * infinite misfit) */
  if (k == 3 && !(v >= FIT_TOL_MIN && v < 1.0))
    return fail(c,
                "[fit] amp_tol = %g: accepted [%g, 1) (a relative "
                "tolerance)",
                v, FIT_TOL_MIN);
  if (k == 1 && !(v >= FIT_TOL_MIN && v <= FIT_NU_DIST_MAX))
    return fail(c,
                "[fit] nu_scale = %g: accepted [%g, %g] (a distance in nu; "
                "the paper's speeds span 0.5 to 3.5)",
                v, FIT_TOL_MIN, FIT_NU_DIST_MAX);
  if ((k == 2 || k == 4 || k == 5) && !(v <= FIT_NU_DIST_MAX))
    return fail(c,
                "[fit] %s = %g: accepted (0, %g] (a distance in nu; the "
                "paper's speeds span 0.5 to 3.5)",
                name, v, FIT_NU_DIST_MAX);
  double *dst[] = {&c->t.step,    &c->t.nu_scale,    &c->t.edge_tol,
                   &c->t.amp_tol, &c->t.edge_search, &c->t.edge_exact};
  *dst[k] = v;
  return 1;
}

static int target_handler(void *user, const char *section, const char *name,
                          const char *value) {
  struct target_ctx *c = user;
  if (c->status != CYLSTAB_OK)
    return 1;
  if (value == NULL)
    return fail(c, "'%.60s' without a value", name);
  if (strcmp(section, "free") == 0)
    return free_key(c, name, value);
  if (strcmp(section, "observed") == 0)
    return observed_key(c, name, value);
  if (strcmp(section, "weights") == 0)
    return weight_key(c, name, value);
  if (strcmp(section, "fit") == 0)
    return fit_key(c, name, value);
  if (section[0] == '\0')
    return fail(c,
                "'%.60s' outside a section ([free], [observed], "
                "[weights], [fit])",
                name);
  return fail(c,
              "unknown section [%.40s] ([free], [observed], [weights], "
              "[fit])",
              section);
}

int cylstab_fit_target_load(cylstab_fit_target *t, const char *path,
                            const cylstab_params *base, cylstab_diag *diag) {
  FILE *f = fopen(path, "r");
  if (f == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", -1,
                            "--target %.200s: cannot open or read the file",
                            path);
  int st = cylstab_fit_target_load_file(t, f, path, base, diag);
  fclose(f);
  return st;
}

int cylstab_fit_target_load_file(cylstab_fit_target *t, FILE *f,
                                 const char *path, const cylstab_params *base,
                                 cylstab_diag *diag) {
  struct target_ctx *c = calloc(1, sizeof *c);
  if (c == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "fit", 0, "out of memory");
  cylstab_fit_target_default(&c->t);
  c->base = base;
  c->status = CYLSTAB_OK;
  c->rd.f = f;
  c->rd.max_bytes = TARGET_MAX_BYTES;
  c->rd.what = "a target file";
  int rc = ini_parse_stream(cylstab_ini_lines_read, &c->rd, target_handler, c);
  if (ferror(f))
    rc = -1;
  int st = CYLSTAB_OK, line = 0;
  const char *msg = "";
  if (rc < 0) {
    free(c);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "fit", -1,
                            "--target %.200s: cannot open or read the file",
                            path);
  }
  if (c->status != CYLSTAB_OK) {
    st = c->status;
    line = c->err_line;
    msg = c->msg;
  }
  if (rc > 0 && (st == CYLSTAB_OK || rc < line)) {
    st = CYLSTAB_ERR_INPUT;
    line = rc;
    msg = "not a 'key = value' line or section";
  }
  if (c->rd.read_status != CYLSTAB_OK &&
      (st == CYLSTAB_OK || c->rd.read_line < line)) {
    st = c->rd.read_status;
    line = c->rd.read_line;
    msg = c->rd.read_msg;
  }
  /* weights name observations: every observation of the key */
  for (size_t i = 0; st == CYLSTAB_OK && i < c->n_weights; i++) {
    size_t found = 0;
    for (size_t k = 0; k < c->t.n_obs; k++)
      if (strcmp(c->t.obs[k].key, c->weights[i].key) == 0) {
        c->t.obs[k].weight = c->weights[i].w;
        found++;
      }
    if (found == 0) {
      st = CYLSTAB_ERR_INPUT;
      line = c->weights[i].line;
      snprintf(c->msg, sizeof c->msg,
               "[weights] %.60s: no such observation in [observed]",
               c->weights[i].key);
      msg = c->msg;
    }
  }
  if (st == CYLSTAB_OK && c->t.n_free == 0) {
    st = CYLSTAB_ERR_INPUT;
    line = c->rd.line;
    msg = "no free parameter: a [free] section with KEY = LO:HI is required";
  }
  if (st == CYLSTAB_OK && c->t.n_obs == 0) {
    st = CYLSTAB_ERR_INPUT;
    line = c->rd.line;
    msg = "nothing observed: an [observed] section is required";
  }
  /* the sweep of every evaluation covers the observed speeds at [fit] step:
   * bounded like any map grid (beating = 2.6:1e308 was accepted and each
   * evaluation failed with "bad speed grid 2.6:inf", exit 0) */
  if (st == CYLSTAB_OK) {
    double lo, hi;
    cylstab_fit_target_span(&c->t, &lo, &hi);
    double rows = (hi - lo) / c->t.step + 1.0;
    if (!(isfinite(rows) && rows <= (double)base->map_max_rows)) {
      st = CYLSTAB_ERR_INPUT;
      line = c->rd.line;
      snprintf(c->msg, sizeof c->msg,
               "the observed speeds need a sweep of nu over [%g, %g] at "
               "[fit] step = %g: %.3g speeds, more than map_max_rows = %ld "
               "(narrow the speeds or raise the step)",
               lo, hi, c->t.step, rows, base->map_max_rows);
      msg = c->msg;
    } else if (!(lo + c->t.step > lo && hi > lo)) {
      st = CYLSTAB_ERR_INPUT;
      line = c->rd.line;
      snprintf(c->msg, sizeof c->msg,
               "the observed speeds reach nu = %g, where [fit] step = %g is "
               "below the resolution of a double: no sweep (accepted: "
               "speeds with speed + step > speed)",
               hi, c->t.step);
      msg = c->msg;
    }
  }
  if (st != CYLSTAB_OK) {
    st = cylstab_diag_set(diag, st, "fit", line, "%.200s:%d: %s", path, line,
                          msg);
    free(c);
    return st;
  }
  *t = c->t;
  free(c);
  return CYLSTAB_OK;
}

void cylstab_fit_target_span(const cylstab_fit_target *t, double *lo,
                             double *hi) {
  double a = INFINITY, b = -INFINITY, anchor = INFINITY;
  for (size_t i = 0; i < t->n_obs; i++) {
    const cylstab_fit_obs *o = &t->obs[i];
    double w = o->kind == CYLSTAB_FIT_EDGE ? t->edge_search : 0.0;
    a = fmin(a, o->nu_a - w);
    b = fmax(b, o->nu_b + w);
    anchor = fmin(anchor, o->nu_a);
  }
  /* the grid through the lowest observed speed, reaching down to a (but
   * not to 0, nor below CYLSTAB_NU_MIN) and up to b */
  double k = floor((anchor - a) / t->step + 1e-9);
  double first = anchor - k * t->step;
  double floor_nu = fmax(0.5 * t->step, CYLSTAB_NU_MIN);
  if (first <= floor_nu) /* in one go: a loop of steps of 1e-300 never ends */
    first += (floor((floor_nu - first) / t->step) + 1.0) * t->step;
  double m = ceil((b - first) / t->step - 1e-9);
  *lo = first;
  *hi = first + (m < 1.0 ? 1.0 : m) * t->step;
}
