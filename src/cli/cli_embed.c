/* The tool inside another program: a verb run on the calling thread with
 * its output kept in a cli_embed record instead of printed (cli.h). */
#include "cli.h"
#include "verbs.h"

#include <stdlib.h>
#include <string.h>

int cli_embed_run(int argc, char **argv, cli_embed *e) {
  const volatile sig_atomic_t *cancel = e->cancel;
  memset(e, 0, sizeof *e);
  e->cancel = cancel;
  if (argc < 1 || argv[0] == NULL) {
    e->code = CLI_USAGE;
    snprintf(e->message, sizeof e->message, "no verb given");
    return e->code;
  }
  for (size_t i = 0; i < cli_n_verbs; i++)
    if (strcmp(argv[0], cli_verbs[i].name) == 0) {
      cli_embed_begin(e);
      int rc = cli_verbs[i].run(argc, argv);
      cli_embed_end();
      e->code = rc;
      if (rc != CLI_OK && e->message[0] == '\0')
        snprintf(e->message, sizeof e->message, "failed (exit code %d)", rc);
      if (rc != CLI_OK) {
        free(e->json);
        e->json = NULL;
      }
      return rc;
    }
  e->code = CLI_USAGE;
  cli_unknown_verb(argv[0], e->message, sizeof e->message);
  return e->code;
}
