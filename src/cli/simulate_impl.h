/* The record formats of `cylstab simulate` other than its CSV. */
#ifndef CYLSTAB_CLI_SIMULATE_IMPL_H
#define CYLSTAB_CLI_SIMULATE_IMPL_H

/* simulate --format gy521 (the whole verb, its own options). */
int cli_simulate_gy521(int argc, char **argv);

/* cylstab simulate --model FILE.so (cmd_simulate_model.c; help: the
 * verb's help text). Returns the exit code. */
int cli_simulate_model(int argc, char **argv, const char *help);

#endif
