/* Fuzz harness: the classify verb's CSV reader (src/cli/series_csv.c). */
#include "fuzz_common.h"

#include "series_csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *copy;
  FILE *f = fuzz_stream(data, size, &copy);
  if (f == NULL) {
    free(copy);
    return 0;
  }
  fuzz_quiet(1);
  cli_ctx ctx;
  cli_init(&ctx, "classify", 1);
  cli_series_csv r;
  int rc = cli_series_csv_read(&ctx, "fuzz.csv", f, 100000, &r);
  /* what the verb relies on: rows in every column the header named */
  if (rc == CLI_OK)
    for (int c = 0; c < CSV_N_COLS; c++)
      if (r.n > 0 && (r.idx[c] >= 0) != (r.v[c] != NULL))
        abort();
  cli_series_csv_free(&r);
  cli_finish(&ctx, rc);
  fuzz_quiet(0);
  fclose(f);
  free(copy);
  return 0;
}
