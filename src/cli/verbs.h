/* The verbs of the command-line tool: each is one call into the library. */
#ifndef CYLSTAB_CLI_VERBS_H
#define CYLSTAB_CLI_VERBS_H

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

#endif
