/* Fuzz harness: the INI parameter file reader (cylstab_params_load_file,
 * libinih underneath), then the checks of the parameter set. */
#include "fuzz_common.h"

#include "cylstab/cylinder/params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *copy;
  FILE *f = fuzz_stream(data, size, &copy);
  if (f == NULL) {
    free(copy);
    return 0;
  }
  cylstab_params p;
  cylstab_params_default(&p);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_params_load_file(&p, f, "fuzz.ini", &d) == CYLSTAB_OK) {
    cylstab_derived dv;
    if (cylstab_params_derive(&p, &dv, &d) == CYLSTAB_OK) {
      char buf[64];
      for (size_t i = 0; i < cylstab_params_count(); i++)
        cylstab_params_format(&p, i, buf, sizeof buf);
    }
  }
  /* a message is one line, NUL-terminated within its buffer */
  if (memchr(d.message, '\0', sizeof d.message) == NULL ||
      strchr(d.message, '\n') != NULL)
    abort();
  fclose(f);
  free(copy);
  return 0;
}
