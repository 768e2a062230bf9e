/* Models of one's own from shared objects (plugin.h). */
#include "cylstab/core/plugin.h"

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int plugin_fail(const char *path, const char *why, cylstab_diag *diag) {
  return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "plugin", 0,
                          "%.120s: %.180s", path, why);
}

static int is_identifier(const char *s) {
  if (s == NULL || !(s[0] == '_' || (s[0] >= 'A' && s[0] <= 'Z') ||
                     (s[0] >= 'a' && s[0] <= 'z')))
    return 0;
  for (const char *p = s; *p != '\0'; p++)
    if (!(*p == '_' || (*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z') ||
          (*p >= '0' && *p <= '9')))
      return 0;
  return 1;
}

/* The names list: k entries, each non-empty, distinct. */
static const char *check_names(const char *const *names, size_t k,
                               int identifiers) {
  if (names == NULL)
    return "missing";
  for (size_t i = 0; i < k; i++) {
    if (names[i] == NULL || names[i][0] == '\0')
      return "an empty name";
    if (identifiers && !is_identifier(names[i]))
      return "a name that is not an identifier ([A-Za-z_][A-Za-z0-9_]*)";
    for (size_t j = 0; j < i; j++)
      if (strcmp(names[i], names[j]) == 0)
        return "a name given twice";
  }
  return NULL;
}

static int check(const char *path, const cylstab_plugin *pl,
                 cylstab_diag *diag) {
  char why[200];
  if (pl == NULL)
    return plugin_fail(path, "cylstab_plugin_get() returned NULL", diag);
  if (pl->name == NULL || pl->name[0] == '\0')
    return plugin_fail(path, "inconsistent: no name", diag);
  if (pl->rhs == NULL)
    return plugin_fail(path, "inconsistent: no right-hand side (rhs NULL)",
                       diag);
  if (pl->n < 1 || pl->n > CYLSTAB_PLUGIN_MAX_N) {
    snprintf(why, sizeof why, "inconsistent: n = %zu (1 <= n <= %d)", pl->n,
             CYLSTAB_PLUGIN_MAX_N);
    return plugin_fail(path, why, diag);
  }
  if (pl->n_par > CYLSTAB_PLUGIN_MAX_PAR) {
    snprintf(why, sizeof why, "inconsistent: n_par = %zu (at most %d)",
             pl->n_par, CYLSTAB_PLUGIN_MAX_PAR);
    return plugin_fail(path, why, diag);
  }
  const char *bad = check_names(pl->state_names, pl->n, 0);
  if (bad != NULL) {
    snprintf(why, sizeof why, "inconsistent state_names (n = %zu): %s", pl->n,
             bad);
    return plugin_fail(path, why, diag);
  }
  if (pl->n_par > 0) {
    bad = check_names(pl->par_names, pl->n_par, 1);
    if (bad != NULL) {
      snprintf(why, sizeof why, "inconsistent par_names (n_par = %zu): %s",
               pl->n_par, bad);
      return plugin_fail(path, why, diag);
    }
    if (pl->par_default == NULL)
      return plugin_fail(path, "inconsistent: par_default missing", diag);
    for (size_t i = 0; i < pl->n_par; i++)
      if (!isfinite(pl->par_default[i])) {
        snprintf(why, sizeof why,
                 "inconsistent: the default of %.40s is not finite",
                 pl->par_names[i]);
        return plugin_fail(path, why, diag);
      }
  }
  return CYLSTAB_OK;
}

int cylstab_plugin_open(const char *path, cylstab_plugin_model **out,
                        cylstab_diag *diag) {
  *out = NULL;
  if (path == NULL || path[0] == '\0')
    return plugin_fail("(no file)", "no file named", diag);
  /* a bare name is a file here, not a library to search for */
  char local[4096];
  const char *open_path = path;
  if (strchr(path, '/') == NULL) {
    if (strlen(path) + 3 > sizeof local)
      return plugin_fail(path, "name too long", diag);
    snprintf(local, sizeof local, "./%s", path);
    open_path = local;
  }
  dlerror();
  void *h = dlopen(open_path, RTLD_NOW | RTLD_LOCAL);
  if (h == NULL) {
    const char *e = dlerror();
    char why[220];
    snprintf(why, sizeof why, "cannot be loaded: %.190s",
             e != NULL ? e : "dlopen failed");
    return plugin_fail(path, why, diag);
  }
  dlerror();
  void *sym = dlsym(h, CYLSTAB_PLUGIN_SYMBOL);
  if (sym == NULL) {
    dlclose(h);
    return plugin_fail(path, "has no symbol " CYLSTAB_PLUGIN_SYMBOL, diag);
  }
  cylstab_plugin_get_fn get;
  memcpy(&get, &sym, sizeof get); /* POSIX: dlsym's object as a function */
  const cylstab_plugin *pl = get();
  int st = check(path, pl, diag);
  if (st != CYLSTAB_OK) {
    dlclose(h);
    return st;
  }
  cylstab_plugin_model *m = calloc(1, sizeof *m);
  if (m == NULL) {
    dlclose(h);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "plugin", 0,
                            "out of memory");
  }
  m->handle = h;
  m->pl = pl;
  for (size_t i = 0; i < pl->n_par; i++)
    m->par[i] = pl->par_default[i];
  *out = m;
  return CYLSTAB_OK;
}

void cylstab_plugin_close(cylstab_plugin_model *m) {
  if (m == NULL)
    return;
  if (m->handle != NULL)
    dlclose(m->handle);
  free(m);
}

int cylstab_plugin_par_index(const cylstab_plugin_model *m, const char *name,
                             size_t *idx, cylstab_diag *diag) {
  const cylstab_plugin *pl = m->pl;
  for (size_t i = 0; i < pl->n_par; i++)
    if (strcmp(pl->par_names[i], name) == 0) {
      *idx = i;
      return CYLSTAB_OK;
    }
  char list[200] = "";
  size_t len = 0;
  for (size_t i = 0; i < pl->n_par && len + 2 < sizeof list; i++) {
    int w = snprintf(list + len, sizeof list - len, "%s%s", i > 0 ? ", " : "",
                     pl->par_names[i]);
    if (w < 0)
      break;
    len += (size_t)w;
  }
  return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "plugin", 0,
                          "model %.40s has no parameter '%.40s' (it has: "
                          "%.150s)",
                          pl->name, name, pl->n_par > 0 ? list : "none");
}

int cylstab_plugin_set(cylstab_plugin_model *m, const char *name, double v,
                       cylstab_diag *diag) {
  size_t i;
  int st = cylstab_plugin_par_index(m, name, &i, diag);
  if (st != CYLSTAB_OK)
    return st;
  if (!isfinite(v))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "plugin", 0,
                            "%.40s = %g: must be finite", name, v);
  m->par[i] = v;
  return CYLSTAB_OK;
}

static int plugin_rhs(double t, const double *y, double p, double *f,
                      void *user) {
  cylstab_plugin_model *m = user;
  if (m->pl->n_par > 0)
    m->par[m->ipar] = p;
  return m->pl->rhs(t, y, m->par, f) != 0;
}

static int plugin_jac(double t, const double *y, double p, double *jac,
                      void *user) {
  cylstab_plugin_model *m = user;
  size_t n = m->pl->n;
  if (m->pl->n_par > 0)
    m->par[m->ipar] = p;
  if (m->pl->jac(t, y, m->par, m->jac_rm) != 0)
    return 1;
  for (size_t i = 0; i < n; i++) /* row major to column major */
    for (size_t j = 0; j < n; j++)
      jac[i + j * n] = m->jac_rm[i * n + j];
  return 0;
}

void cylstab_plugin_ode(cylstab_plugin_model *m, size_t ipar,
                        cylstab_ode *ode) {
  memset(ode, 0, sizeof *ode);
  m->ipar = m->pl->n_par > 0 && ipar < m->pl->n_par ? ipar : 0;
  ode->n = m->pl->n;
  ode->rhs = plugin_rhs;
  ode->jac = m->pl->jac != NULL ? plugin_jac : NULL;
  ode->p = m->pl->n_par > 0 ? m->par[m->ipar] : 0.0;
  ode->user = m;
  ode->names = m->pl->state_names;
}
