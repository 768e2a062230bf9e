/* cylstab hopf: the cylinder's scan (cmd_hopf.c) and a plugin's
 * (cmd_hopf_model.c). */
#ifndef CYLSTAB_CLI_HOPF_IMPL_H
#define CYLSTAB_CLI_HOPF_IMPL_H

/* cylstab hopf --model FILE.so (argv as cli_cmd_hopf got it; help: the
 * verb's help text). Returns the exit code. */
int cli_cmd_hopf_model(int argc, char **argv, const char *help);

#endif
