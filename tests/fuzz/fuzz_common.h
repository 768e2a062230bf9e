/* Helpers of the fuzz harnesses (libFuzzer: each harness defines
 * LLVMFuzzerTestOneInput). The inputs are bytes; a reader takes a FILE,
 * so they are handed over through fmemopen. Messages the readers print
 * (cli_error: stderr, --help: stdout) go to /dev/null by swapping the
 * stdio streams, not the file descriptors: the sanitizers write their
 * reports to descriptor 2 directly, and those must not be lost. */
#ifndef CYLSTAB_FUZZ_COMMON_H
#define CYLSTAB_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static inline FILE *fuzz_null(void) {
  static FILE *f;
  if (f == NULL)
    f = fopen("/dev/null", "w");
  return f;
}

/* Swap stdout and stderr for /dev/null (quiet = 1) or back (quiet = 0). */
static inline void fuzz_quiet(int quiet) {
  static FILE *out, *err;
  if (quiet) {
    out = stdout;
    err = stderr;
    stdout = fuzz_null();
    stderr = fuzz_null();
  } else {
    stdout = out;
    stderr = err;
  }
}

/* The bytes as a stream (fmemopen refuses size 0: an empty stream then). */
static inline FILE *fuzz_stream(const uint8_t *data, size_t size, char **copy) {
  *copy = malloc(size + 1);
  if (*copy == NULL)
    return NULL;
  memcpy(*copy, data, size);
  (*copy)[size] = '\0';
  return size > 0 ? fmemopen(*copy, size, "r") : fmemopen(*copy, 1, "r");
}

#endif
