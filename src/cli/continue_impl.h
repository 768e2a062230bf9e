/* cylstab continue: what its two kinds of branch share (cmd_continue.c for
 * cycles, cmd_continue_eq.c for equilibria). */
#ifndef CYLSTAB_CLI_CONTINUE_IMPL_H
#define CYLSTAB_CLI_CONTINUE_IMPL_H

/* The part of the verb's help about --of equilibrium (cmd_continue.c
 * prints it after its own). */
extern const char *const cli_continue_eq_help;

/* cylstab continue --of equilibrium (argv as cli_cmd_continue got it;
 * help: the verb's whole help text). Returns the exit code. */
int cli_cmd_continue_eq(int argc, char **argv, const char *help);

/* cylstab continue --model FILE.so: cycles of a plugin (cmd_continue_model.c;
 * help: the verb's whole help text). Returns the exit code. */
int cli_cmd_continue_model(int argc, char **argv, const char *help);

#endif
