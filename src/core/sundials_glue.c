/* See sundials_impl.h. */
#include "sundials_impl.h"

#include <stdio.h>

void cylstab_sundials_keep_error(int error_code, const char *module,
                                 const char *function, char *msg, void *data) {
  (void)error_code;
  (void)module;
  cylstab_sundials_msg *m = data;
  snprintf(m->text, sizeof m->text, "%s: %s", function, msg);
}

int cylstab_sundials_check(int flag, const char *fn, cylstab_diag *diag) {
  if (flag >= 0)
    return CYLSTAB_OK;
  return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, fn, flag,
                          "%s failed (flag %d)", fn, flag);
}
