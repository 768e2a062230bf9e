/* The verbs equilibria and stability on a plugin model (cmd_model_eq.c);
 * help: the verb's help text. Each returns the exit code. */
#ifndef CYLSTAB_CLI_MODEL_IMPL_H
#define CYLSTAB_CLI_MODEL_IMPL_H

int cli_equilibria_model(int argc, char **argv, const char *help);
int cli_stability_model(int argc, char **argv, const char *help);

#endif
