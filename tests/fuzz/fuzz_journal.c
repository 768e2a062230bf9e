/* Fuzz harness: the journal reader (cylstab_journal_open with resume = 1,
 * what `map --par --resume` reads back after an interrupted run, a killed
 * process or a full disk), then every record found read back again
 * (cylstab_journal_get). The bytes are the journal file's contents; the
 * run it is opened for is fixed (16 items, 3 fields, the description
 * below), as the seeds were written. */
#include "fuzz_common.h"

#include "cylstab/core/journal.h"

#include <unistd.h>

#define FUZZ_JOURNAL_ITEMS 16
#define FUZZ_JOURNAL_FIELDS 3
static const char *const run_text = "grid=fuzz\nnu=1:2:0.5\nkey=value";

/* The file the journal is read from: one per process, rewritten for each
 * input (the reader takes a path). */
static const char *journal_path(void) {
  static char path[64];
  if (path[0] == '\0') {
    snprintf(path, sizeof path, "/tmp/cylstab-fuzz-journal-%ld",
             (long)getpid());
  }
  return path;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = journal_path();
  FILE *f = fopen(path, "wb");
  if (f == NULL)
    return 0;
  if (size > 0 && fwrite(data, 1, size, f) != size) {
    fclose(f);
    return 0;
  }
  fclose(f);
  cylstab_journal *j = NULL;
  cylstab_journal_scan scan;
  cylstab_diag d;
  cylstab_diag_clear(&d);
  if (cylstab_journal_open(path, run_text, FUZZ_JOURNAL_ITEMS,
                           FUZZ_JOURNAL_FIELDS, 1, &j, &scan,
                           &d) == CYLSTAB_OK) {
    size_t found = 0;
    for (size_t i = 0; i < FUZZ_JOURNAL_ITEMS; i++) {
      if (!cylstab_journal_has(j, i))
        continue;
      found++;
      char *block = NULL;
      const char *fields[FUZZ_JOURNAL_FIELDS];
      cylstab_diag_clear(&d);
      /* documented: an item in the journal reads back intact */
      if (cylstab_journal_get(j, i, &block, fields, &d) != CYLSTAB_OK)
        abort();
      for (size_t k = 0; k < FUZZ_JOURNAL_FIELDS; k++)
        if (fields[k] == NULL)
          abort();
      free(block);
    }
    if (found != cylstab_journal_count(j) || found != scan.n_records)
      abort();
    cylstab_journal_free(j, 0);
  } else if (j != NULL) {
    abort(); /* documented: *out is NULL on failure */
  }
  unlink(path);
  return 0;
}
