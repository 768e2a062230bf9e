/* Labels and restart (restart_impl.h): reading FILE.json:LABEL. */
#include "restart_impl.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The sections of `cylstab params` that define the model (the others are
 * solver settings a restart may change). */
static int model_section(const char *s) {
  static const char *const sec[] = {"model", "body",    "air",
                                    "aero",  "damping", "similarity"};
  for (size_t i = 0; i < sizeof sec / sizeof sec[0]; i++)
    if (strcmp(s, sec[i]) == 0)
      return 1;
  return 0;
}

void cli_restart_add_params(cJSON *j, const cylstab_params *p) {
  cJSON *o = cJSON_AddObjectToObject(j, "parameters");
  for (size_t i = 0; o != NULL && i < cylstab_params_count(); i++) {
    const cylstab_param_info *info = cylstab_params_info(i);
    if (!model_section(info->section))
      continue;
    char buf[64];
    cylstab_params_format(p, i, buf, sizeof buf);
    cJSON_AddStringToObject(o, info->key, buf); /* reads back exactly */
  }
}

void cli_restart_label(const char *name, int k, char *buf, size_t len) {
  size_t l = strlen(name);
  int digit = l > 0 && isdigit((unsigned char)name[l - 1]);
  snprintf(buf, len, "%s%s%d", name, digit ? "_" : "", k);
}

int cli_restart_is_spec(const char *arg) {
  return arg != NULL && strchr(arg, ':') != NULL;
}

int cli_restart_wrong_type(const cli_ctx *ctx, const char *option,
                           const cli_restart *r, const char *what) {
  return cli_error(ctx, CLI_USAGE, "%s %s:%s: %s is a point of type %s; %s",
                   option, r->file, r->label, r->label, r->type, what);
}

/* The whole file, NUL-terminated (NULL and errno on failure). */
static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return NULL;
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  while (buf != NULL) {
    n += fread(buf + n, 1, cap - n - 1, f);
    if (n < cap - 1)
      break;
    char *nb = realloc(buf, cap * 2);
    if (nb == NULL) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb;
    cap *= 2;
  }
  int bad = ferror(f);
  fclose(f);
  if (buf != NULL && bad) {
    free(buf);
    errno = EIO;
    return NULL;
  }
  if (buf != NULL)
    buf[n] = '\0';
  return buf;
}

static int num(const cJSON *o, const char *key, double *v) {
  const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble))
    return 0;
  *v = x->valuedouble;
  return 1;
}

/* A numeric array of at most cap entries into v, its length into n. */
static int vec(const cJSON *o, const char *key, double *v, size_t cap,
               size_t *n) {
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsArray(a))
    return 0;
  size_t k = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, a) {
    if (k >= cap || !cJSON_IsNumber(e) || !isfinite(e->valuedouble))
      return 0;
    v[k++] = e->valuedouble;
  }
  *n = k;
  return k > 0;
}

/* The restart object of the point into r. */
static int read_restart(const cli_ctx *ctx, const char *option, const cJSON *rs,
                        cli_restart *r) {
  const cJSON *par = cJSON_GetObjectItemCaseSensitive(rs, "par");
  if (!cJSON_IsString(par) || !num(rs, "nu", &r->nu) ||
      !num(rs, "value", &r->value))
    return cli_error(ctx, CLI_USAGE,
                     "%s %s:%s: the point's restart data lack \"par\", "
                     "\"nu\" or \"value\"",
                     option, r->file, r->label);
  snprintf(r->par, sizeof r->par, "%s", par->valuestring);
  double omega = NAN;
  num(rs, "omega", &omega);
  if (cJSON_GetObjectItemCaseSensitive(rs, "x") != NULL) {
    cylstab_orbit *o = &r->pt.orbit;
    double m = 0.0;
    size_t nx = 0;
    if (!num(rs, "period", &o->period) || !(o->period > 0.0) ||
        !num(rs, "segments", &m) || !(m >= 1.0 && m <= CYLSTAB_ORBIT_MAX_M) ||
        m != floor(m) ||
        !vec(rs, "x", o->x, CYLSTAB_ORBIT_MAX_M * CYLSTAB_ORBIT_MAX_N, &nx) ||
        nx % (size_t)m != 0 || nx / (size_t)m > CYLSTAB_ORBIT_MAX_N)
      return cli_error(ctx, CLI_USAGE,
                       "%s %s:%s: the orbit (\"period\" > 0, \"segments\" "
                       "1..%d, \"x\": segments x n numbers) does not read",
                       option, r->file, r->label, CYLSTAB_ORBIT_MAX_M);
    o->m = (size_t)m;
    o->n = nx / o->m;
    o->p = r->value;
    r->pt.angle = NAN;
    num(rs, "angle", &r->pt.angle);
    r->pt.located = 1;
    r->has_orbit = 1;
  }
  if (cJSON_GetObjectItemCaseSensitive(rs, "state") != NULL) {
    if (!vec(rs, "state", r->h.x, CYLSTAB_HOPF_MAX_N, &r->h.n))
      return cli_error(ctx, CLI_USAGE,
                       "%s %s:%s: \"state\" is not an array of at most %d "
                       "numbers",
                       option, r->file, r->label, CYLSTAB_HOPF_MAX_N);
    r->h.p = r->value;
    r->h.omega = omega;
    r->h.mode = -1;
    r->has_state = 1;
  }
  if (!r->has_orbit && !r->has_state)
    return cli_error(ctx, CLI_USAGE,
                     "%s %s:%s: the point carries neither an orbit (\"x\") "
                     "nor a state",
                     option, r->file, r->label);
  return CLI_OK;
}

/* The file's model parameters against the parameter set (but the run's
 * own parameter, which the point gives). */
static int check_params(const cli_ctx *ctx, const char *option,
                        const cJSON *root, const cli_restart *r) {
  const cJSON *pj = cJSON_GetObjectItemCaseSensitive(root, "parameters");
  if (!cJSON_IsObject(pj))
    return cli_error(ctx, CLI_USAGE,
                     "%s %s:%s: the file has no \"parameters\" (the model's "
                     "parameters of the run that wrote it)",
                     option, r->file, r->label);
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    const cylstab_param_info *info = cylstab_params_info(i);
    if (!model_section(info->section) || strcmp(info->key, r->par) == 0)
      continue;
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(pj, info->key);
    char here[64];
    cylstab_params_format(&ctx->params, i, here, sizeof here);
    if (!cJSON_IsString(v) || strcmp(v->valuestring, here) != 0)
      return cli_error(ctx, CLI_USAGE,
                       "%s %s:%s: %s = %s in the file, %s here (the point "
                       "belongs to the file's parameters: --set %s=%s)",
                       option, r->file, r->label, info->key,
                       cJSON_IsString(v) ? v->valuestring : "(missing)", here,
                       info->key, cJSON_IsString(v) ? v->valuestring : "...");
  }
  return CLI_OK;
}

int cli_restart_load(const cli_ctx *ctx, const char *option, const char *spec,
                     cli_restart *r) {
  memset(r, 0, sizeof *r);
  const char *colon = strrchr(spec, ':');
  size_t lf = colon != NULL ? (size_t)(colon - spec) : 0;
  if (colon == NULL || lf == 0 || colon[1] == '\0' || lf >= sizeof r->file ||
      strlen(colon + 1) >= sizeof r->label)
    return cli_error(ctx, CLI_USAGE,
                     "%s '%s': expected FILE.json:LABEL (a file and a label "
                     "of its special points)",
                     option, spec);
  memcpy(r->file, spec, lf);
  r->file[lf] = '\0';
  snprintf(r->label, sizeof r->label, "%s", colon + 1);
  char *text = slurp(r->file);
  if (text == NULL)
    return cli_error(ctx, CLI_USAGE, "%s %s:%s: cannot read %s: %s", option,
                     r->file, r->label, r->file, strerror(errno));
  cJSON *root = cJSON_Parse(text);
  if (root == NULL) {
    const char *at = cJSON_GetErrorPtr();
    long off = at != NULL && at >= text ? (long)(at - text) : -1;
    free(text);
    return cli_error(ctx, CLI_USAGE,
                     "%s %s:%s: %s is not JSON (error near byte %ld)", option,
                     r->file, r->label, r->file, off);
  }
  free(text);
  const cJSON *sp = cJSON_GetObjectItemCaseSensitive(root, "special_points");
  const cJSON *pt = NULL, *e;
  char labels[256] = "";
  cJSON_ArrayForEach(e, sp) {
    const cJSON *l = cJSON_GetObjectItemCaseSensitive(e, "label");
    if (!cJSON_IsString(l))
      continue;
    if (strcmp(l->valuestring, r->label) == 0 && pt == NULL)
      pt = e;
    size_t n = strlen(labels);
    if (n + strlen(l->valuestring) + 8 < sizeof labels)
      snprintf(labels + n, sizeof labels - n, "%s%s", n > 0 ? ", " : "",
               l->valuestring);
    else if (n + 6 < sizeof labels && strstr(labels, "...") == NULL)
      snprintf(labels + n, sizeof labels - n, ", ...");
  }
  int rc = CLI_OK;
  if (pt == NULL) {
    rc = cli_error(ctx, CLI_USAGE,
                   "%s %s:%s: no special point labelled %s "
                   "in %s (%s%s)",
                   option, r->file, r->label, r->label, r->file,
                   labels[0] != '\0' ? "labels: " : "no labels", labels);
  } else {
    const cJSON *ty = cJSON_GetObjectItemCaseSensitive(pt, "type");
    snprintf(r->type, sizeof r->type, "%s",
             cJSON_IsString(ty) ? ty->valuestring : "?");
    const cJSON *rs = cJSON_GetObjectItemCaseSensitive(pt, "restart");
    if (!cJSON_IsObject(rs))
      rc = cli_error(ctx, CLI_USAGE,
                     "%s %s:%s: the point carries no restart data", option,
                     r->file, r->label);
    else if ((rc = read_restart(ctx, option, rs, r)) == CLI_OK)
      rc = check_params(ctx, option, root, r);
    if (rc == CLI_OK && r->has_orbit)
      r->pt.type = strcmp(r->type, "NS") == 0    ? CYLSTAB_PT_NS
                   : strcmp(r->type, "LPC") == 0 ? CYLSTAB_PT_LPC
                   : strcmp(r->type, "PD") == 0  ? CYLSTAB_PT_PD
                                                 : CYLSTAB_PT_REGULAR;
  }
  cJSON_Delete(root);
  return rc;
}
