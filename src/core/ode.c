/* Helpers shared by every solver that works through cylstab_ode. */
#include "cylstab/core/ode.h"

#include "cylstab/core/errors.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Relative step of the central differences when no analytic Jacobian is
 * given: about cbrt(machine epsilon), which balances truncation (h^2) and
 * rounding (eps/h) errors. */
#define CYLSTAB_ODE_FD_STEP 6.0e-6

int cylstab_ode_jac_fd(const cylstab_ode *ode, double t, const double *y,
                       double h_rel, double *jac) {
  size_t n = ode->n;
  double *work = malloc(3 * n * sizeof *work);
  if (work == NULL)
    return CYLSTAB_ERR_NOMEM;
  double *yp = work, *fp = work + n, *fm = work + 2 * n;
  memcpy(yp, y, n * sizeof *yp);
  int status = CYLSTAB_OK;
  for (size_t j = 0; j < n && status == CYLSTAB_OK; j++) {
    double h = h_rel * fmax(1.0, fabs(y[j]));
    yp[j] = y[j] + h;
    if (ode->rhs(t, yp, ode->p, fp, ode->user) != 0)
      status = CYLSTAB_ERR_RHS;
    yp[j] = y[j] - h;
    if (status == CYLSTAB_OK && ode->rhs(t, yp, ode->p, fm, ode->user) != 0)
      status = CYLSTAB_ERR_RHS;
    yp[j] = y[j];
    for (size_t i = 0; i < n && status == CYLSTAB_OK; i++)
      jac[i + j * n] = (fp[i] - fm[i]) / (2.0 * h);
  }
  free(work);
  return status;
}

int cylstab_ode_jacobian(const cylstab_ode *ode, double t, const double *y,
                         double *jac) {
  if (ode->jac != NULL)
    return ode->jac(t, y, ode->p, jac, ode->user) == 0 ? CYLSTAB_OK
                                                       : CYLSTAB_ERR_RHS;
  return cylstab_ode_jac_fd(ode, t, y, CYLSTAB_ODE_FD_STEP, jac);
}
