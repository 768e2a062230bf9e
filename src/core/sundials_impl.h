/* Glue shared by the modules that call SUNDIALS (integrate, equilibria,
 * periodic): SUNDIALS' own error messages are kept for the diagnostic
 * instead of printed, and failing flags are translated in one place. */
#ifndef CYLSTAB_SUNDIALS_IMPL_H
#define CYLSTAB_SUNDIALS_IMPL_H

#include "cylstab/core/errors.h"

#include <sundials/sundials_nvector.h>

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

/* nvector_ops.c: replace, in the operations of the serial vector v (its
 * clones copy them), the linear sum, scaling, constant fill, absolute
 * value, inverse, constant shift and weighted RMS norm by cylstab's loops
 * written for the short vectors here: the same results but for the norm's
 * last bits (its sum rounded in another order, in four partial sums
 * instead of one chain of dependent additions). CVODE's steps on a
 * system of tens of components spend most of their time in these
 * operations. */
void cylstab_nvector_own_ops(N_Vector v);

#endif
