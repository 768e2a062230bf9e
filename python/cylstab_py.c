/* The C side of the Python package (python/cylstab): the tool's verbs run
 * in the calling process by cli_embed_run, behind a flat interface that
 * ctypes calls without a structure to mirror. ctypes releases the GIL
 * around the call; the package reads the JSON and the CSV files. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

/* Exported for ctypes (the CLI's objects are linked into the same shared
 * object, which exports nothing else the package uses). */
int cylstab_py_run(int argc, char **argv, const volatile sig_atomic_t *cancel,
                   char *message, size_t message_cap, char *notes,
                   size_t notes_cap, char **json);
void cylstab_py_free(char *p);

/* The verb argv[0] with its options; the exit code (0, 1 solver failure, 2
 * bad input). message, notes: the failure's message and the notes, cut to
 * their room; *json: the JSON text of a verb run with --json that
 * succeeded (free with cylstab_py_free), else NULL. */
int cylstab_py_run(int argc, char **argv, const volatile sig_atomic_t *cancel,
                   char *message, size_t message_cap, char *notes,
                   size_t notes_cap, char **json) {
  cli_embed *e = calloc(1, sizeof *e);
  *json = NULL;
  if (e == NULL) {
    snprintf(message, message_cap, "out of memory");
    return CLI_FAIL;
  }
  e->cancel = cancel;
  int rc = cli_embed_run(argc, argv, e);
  snprintf(message, message_cap, "%s", e->message);
  snprintf(notes, notes_cap, "%s", e->notes);
  *json = e->json;
  free(e);
  return rc;
}

void cylstab_py_free(char *p) { free(p); }
