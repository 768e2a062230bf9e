/* Fuzz harness: the gyroscope record reader (cylstab_record_read, the
 * record and compare verbs), in the default GY-521 format. */
#include "fuzz_common.h"

#include "cylstab/cylinder/record.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *copy;
  FILE *f = fuzz_stream(data, size, &copy);
  if (f == NULL) {
    free(copy);
    return 0;
  }
  cylstab_record_format fmt;
  cylstab_record_format_default(&fmt);
  fmt.max_lines = 100000;
  cylstab_record rec;
  memset(&rec, 0, sizeof rec);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_record_read(f, "fuzz.log", &fmt, &rec, &d) == CYLSTAB_OK) {
    for (size_t i = 1; i < rec.n; i++)
      if (!(rec.t[i] > rec.t[i - 1]))
        abort(); /* documented: the time increases */
  }
  cylstab_record_free(&rec);
  fclose(f);
  free(copy);
  return 0;
}
