/* The verbs of the command-line tool: each is one call into the library. */
#ifndef CYLSTAB_CLI_VERBS_H
#define CYLSTAB_CLI_VERBS_H

#include <stddef.h>

typedef struct cli_verb {
  const char *name;
  int (*run)(int argc, char **argv);
  const char *summary;
} cli_verb;

int cli_cmd_params(int argc, char **argv);
int cli_cmd_simulate(int argc, char **argv);
int cli_cmd_classify(int argc, char **argv);
int cli_cmd_map(int argc, char **argv);
int cli_cmd_equilibria(int argc, char **argv);
int cli_cmd_stability(int argc, char **argv);
int cli_cmd_hopf(int argc, char **argv);
int cli_cmd_spectrum(int argc, char **argv);
int cli_cmd_orbit(int argc, char **argv);
int cli_cmd_continue(int argc, char **argv);
int cli_cmd_curve(int argc, char **argv);
int cli_cmd_regime(int argc, char **argv);
int cli_cmd_record(int argc, char **argv);
int cli_cmd_compare(int argc, char **argv);
int cli_cmd_fit(int argc, char **argv);

/* Every verb, in the order of `cylstab --help`. */
extern const cli_verb cli_verbs[];
extern const size_t cli_n_verbs;

/* "unknown verb 'NAME' (accepted: ...)" into msg (cap bytes), control
 * bytes escaped. */
void cli_unknown_verb(const char *name, char *msg, size_t cap);

#endif
