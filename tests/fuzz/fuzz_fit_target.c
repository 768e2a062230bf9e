/* Fuzz harness: the calibration target reader (cylstab_fit_target_load_file,
 * libinih underneath), then the target's speed grid. */
#include "fuzz_common.h"

#include "cylstab/cylinder/fit.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *copy;
  FILE *f = fuzz_stream(data, size, &copy);
  if (f == NULL) {
    free(copy);
    return 0;
  }
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_fit_target t;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_fit_target_load_file(&t, f, "fuzz.ini", &p, &d) == CYLSTAB_OK) {
    /* a target read is whole: free parameters and observations within
     * their bounds, a grid that starts above 0 */
    if (t.n_free < 1 || t.n_free > CYLSTAB_FIT_MAX_FREE || t.n_obs < 1 ||
        t.n_obs > CYLSTAB_FIT_MAX_OBS)
      abort();
    for (size_t i = 0; i < t.n_obs; i++)
      if (!(t.obs[i].nu_a > 0.0) || !(t.obs[i].nu_a <= t.obs[i].nu_b))
        abort();
    double lo, hi;
    cylstab_fit_target_span(&t, &lo, &hi);
    if (!(lo > 0.0) || !(hi > lo))
      abort();
  }
  if (memchr(d.message, '\0', sizeof d.message) == NULL ||
      strchr(d.message, '\n') != NULL)
    abort();
  fclose(f);
  free(copy);
  return 0;
}
