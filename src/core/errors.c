/* Status codes and the caller-owned diagnostic. */
#include "cylstab/core/errors.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *cylstab_strerror(int status) {
  switch (status) {
#define CYLSTAB_X_CASE(name, value, msg)                                       \
  case name:                                                                   \
    return msg;
    CYLSTAB_STATUS_LIST(CYLSTAB_X_CASE)
#undef CYLSTAB_X_CASE
  default:
    return "unknown status";
  }
}

void cylstab_diag_clear(cylstab_diag *diag) {
  if (diag != NULL)
    memset(diag, 0, sizeof *diag);
}

int cylstab_diag_set(cylstab_diag *diag, int status, const char *where,
                     int raw_flag, const char *fmt, ...) {
  if (diag == NULL)
    return status;
  /* Formatted into locals first: a caller may pass the diagnostic's own
   * message or where as an argument ("at nu = %g: %s", diag->message), and
   * vsnprintf into the buffer it reads from is undefined behaviour. */
  char msg[sizeof diag->message], at[sizeof diag->where];
  snprintf(at, sizeof at, "%s", where != NULL ? where : "");
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  diag->status = status;
  diag->raw_flag = raw_flag;
  memcpy(diag->where, at, sizeof at);
  memcpy(diag->message, msg, sizeof msg);
  return status;
}
