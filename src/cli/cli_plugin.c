/* --model FILE.so: a plugin model for a verb (cylstab/core/plugin.h). */
#include "cli.h"

#include "cylstab/core/plugin.h"

#include <string.h>

int cli_plugin_load(cli_ctx *ctx, const char *path,
                    cylstab_plugin_model **out) {
  cylstab_diag diag;
  cylstab_diag_clear(&diag);
  if (cylstab_plugin_open(path, out, &diag) != CYLSTAB_OK)
    return cli_error(ctx, CLI_USAGE, "--model %s", diag.message);
  /* --set NAME=V of the model's parameters go to it; the rest (solver
   * settings) stay for cli_load_params */
  size_t kept = 0;
  for (size_t i = 0; i < ctx->n_sets; i++) {
    const char *s = ctx->sets[i], *eq = strchr(s, '=');
    char name[64];
    size_t len = eq != NULL ? (size_t)(eq - s) : 0;
    size_t idx;
    if (eq != NULL && len < sizeof name) {
      memcpy(name, s, len);
      name[len] = '\0';
      if (cylstab_plugin_par_index(*out, name, &idx, NULL) == CYLSTAB_OK) {
        double v;
        const char *why;
        if (cylstab_parse_number(eq + 1, &v, &why) != 0)
          return cli_error(ctx, CLI_USAGE,
                           "--set %s: '%s' is %s (a parameter of the model "
                           "%s in --model %s: a finite number)",
                           s, eq + 1, why, (*out)->pl->name, path);
        (*out)->par[idx] = v;
        continue;
      }
    }
    ctx->sets[kept++] = s;
  }
  ctx->n_sets = kept;
  return CLI_OK;
}

int cli_wants_model(int argc, char **argv) {
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--model") == 0 || strncmp(argv[i], "--model=", 8) == 0)
      return 1;
  return 0;
}
