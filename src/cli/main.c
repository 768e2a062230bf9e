/* cylstab — bifurcation and stability analysis of a suspended cylinder with
 * a stabilizer in an air stream. Dispatches to the verbs. */
#include "cli.h"
#include "verbs.h"

#include "cylstab/version.h"

#include <string.h>

static void usage(FILE *f) {
  fprintf(f, "usage: cylstab VERB [options]   (cylstab VERB --help)\n"
             "       cylstab --version\n\n"
             "Bifurcation and stability analysis of a cylinder with a "
             "stabilizer hung\non a cable in an air stream (a sling load in a "
             "wind tunnel).\n\n"
             "Every verb takes --help, --json (the result as JSON on standard "
             "output,\nor a failure as {\"error\": ..., \"exit\": N}), "
             "--params FILE and --set KEY=VALUE;\na speed is --nu X or "
             "--velocity V (m/s), a range --nu A:B[:STEP] or\n--velocity "
             "A:B[:STEP]; long options are matched exactly.\n\nverbs:\n");
  for (size_t i = 0; i < cli_n_verbs; i++)
    fprintf(f, "  %-11s %s\n", cli_verbs[i].name, cli_verbs[i].summary);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return CLI_USAGE;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
      strcmp(argv[1], "help") == 0) {
    usage(stdout);
    return cli_close_stdout("help", CLI_OK);
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("cylstab %s\n", cylstab_version());
    return cli_close_stdout("version", CLI_OK);
  }
  for (size_t i = 0; i < cli_n_verbs; i++)
    if (strcmp(argv[1], cli_verbs[i].name) == 0)
      return cli_close_stdout(cli_verbs[i].name,
                              cli_verbs[i].run(argc - 1, argv + 1));
  char msg[512];
  cli_unknown_verb(argv[1], msg, sizeof msg);
  fprintf(stderr, "cylstab: %s\n", msg);
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--json") == 0) {
      cli_json_error_write(stdout, msg, CLI_USAGE);
      break;
    }
  return cli_close_stdout("usage", CLI_USAGE);
}
