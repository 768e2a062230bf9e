/* Glue shared by the modules that call SUNDIALS (integrate, equilibria,
 * periodic): SUNDIALS' own error messages are kept for the diagnostic
 * instead of printed, and failing flags are translated in one place. */
#ifndef CYLSTAB_SUNDIALS_IMPL_H
#define CYLSTAB_SUNDIALS_IMPL_H

#include "cylstab/core/errors.h"

/* The last message a SUNDIALS package reported: "function: message". */
typedef struct cylstab_sundials_msg {
  char text[256];
} cylstab_sundials_msg;

/* Error handler of the CVErrHandlerFn / KINErrHandlerFn shape; data is the
 * cylstab_sundials_msg that keeps the message. */
void cylstab_sundials_keep_error(int error_code, const char *module,
                                 const char *function, char *msg, void *data);

/* A SUNDIALS set-up flag: 0 for flag >= 0, otherwise CYLSTAB_ERR_SOLVER
 * with the callee's name and raw flag in diag. */
int cylstab_sundials_check(int flag, const char *fn, cylstab_diag *diag);

#endif
