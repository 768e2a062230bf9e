/* cylstab/core/errors.h — status codes and diagnostics shared by every module.
 *
 * Every fallible function of the library returns an int status: 0 on success,
 * a positive CYLSTAB_* "named result" that is not an error (for example a
 * trajectory that left the divergence bound), or a negative code on failure.
 * Detail goes into a cylstab_diag the caller passes in (may be NULL). The
 * library never prints, aborts or exits. */
#ifndef CYLSTAB_CORE_ERRORS_H
#define CYLSTAB_CORE_ERRORS_H

#include <stddef.h>

/* X(name, value, message) */
#define CYLSTAB_STATUS_LIST(X)                                                 \
  X(CYLSTAB_OK, 0, "success")                                                  \
  X(CYLSTAB_DIVERGED, 1, "the state left the divergence bound")                \
  X(CYLSTAB_NOT_CONVERGED, 2, "not converged yet")                             \
  X(CYLSTAB_INTERRUPTED, 3, "stopped on request before the end")               \
  X(CYLSTAB_ERR_INPUT, -1, "invalid input")                                    \
  X(CYLSTAB_ERR_NOMEM, -2, "out of memory")                                    \
  X(CYLSTAB_ERR_SOLVER, -3, "solver failure")                                  \
  X(CYLSTAB_ERR_NOCONV, -4, "solver did not converge")                         \
  X(CYLSTAB_ERR_RHS, -5, "right-hand side failed (non-finite value)")          \
  X(CYLSTAB_ERR_IO, -6, "input/output error")                                  \
  X(CYLSTAB_ERR_LAPACK, -7, "LAPACK failure")

enum cylstab_status {
#define CYLSTAB_X_ENUM(name, value, msg) name = value,
  CYLSTAB_STATUS_LIST(CYLSTAB_X_ENUM)
#undef CYLSTAB_X_ENUM
};

/* Static string for a status code; never NULL. */
const char *cylstab_strerror(int status);

/* A diagnostic the caller owns: the library writes what went wrong, where,
 * and which callee returned which raw flag. */
typedef struct cylstab_diag {
  int status;        /* the status that was returned */
  char where[64];    /* library function or callee, e.g. "CVode" */
  int raw_flag;      /* the callee's own return flag, 0 if none */
  char message[320]; /* one line, no trailing newline */
} cylstab_diag;

/* Clear a diagnostic (NULL is accepted). */
void cylstab_diag_clear(cylstab_diag *diag);

/* Record a failure in diag (NULL is accepted) and return status, so that
 * callers can write `return cylstab_diag_set(diag, st, "where", 0, fmt, ...)`.
 * The arguments may include diag->message and diag->where themselves (to
 * prefix a callee's message: "at nu = %g: %s", diag->message). */
int cylstab_diag_set(cylstab_diag *diag, int status, const char *where,
                     int raw_flag, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

#endif
