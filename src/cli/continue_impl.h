/* cylstab continue: what its two kinds of branch share (cmd_continue.c for
 * cycles, cmd_continue_eq.c for equilibria). */
#ifndef CYLSTAB_CLI_CONTINUE_IMPL_H
#define CYLSTAB_CLI_CONTINUE_IMPL_H

/* The part of `cylstab continue --help` about --of equilibrium. */
#define CLI_CONTINUE_EQ_HELP                                                   \
  "\nBranches of equilibria:\n"                                                \
  "       cylstab continue --of equilibrium --par KEY --range A:B\n"           \
  "                        [--nu X | --velocity V] [--par0 Q] [--y0 LIST]\n"   \
  "                        [--direction both|up|down] [--switch] --out "       \
  "FILE.csv\n"                                                                 \
  "                        [--json] [--params FILE] [--set K=V]...\n\n"        \
  "Continue the branch of equilibria through the one at KEY = Q (the "         \
  "trivial\n"                                                                  \
  "state gamma = beta = 0, or --y0 refined by Newton) by pseudo-arclength "    \
  "in\n"                                                                       \
  "(state, KEY) to the ends of A:B (the steps cont_ds within "                 \
  "[cont_ds_min,\n"                                                            \
  "cont_ds_max] in the units of KEY and the state, Newton to eq_tol in at "    \
  "most\n"                                                                     \
  "eq_max_iter iterations), and detect and locate (to cont_locate_tol in "     \
  "arclength)\n"                                                               \
  "LP (a fold: a real eigenvalue through 0, KEY turning), BP (a branch "       \
  "point:\n"                                                                   \
  "the Jacobian singular without a fold, where another branch crosses) and "   \
  "H (a\n"                                                                     \
  "complex pair through the imaginary axis, with omega and l1).\n\n"           \
  "  --of equilibrium  branches of equilibria (--of cycle: the periodic "      \
  "orbits\n"                                                                   \
  "                    above, the default)\n"                                  \
  "  --par KEY         nu or a numeric key of `cylstab params` (mys, delta, "  \
  "mu,\n"                                                                      \
  "                    Jy, R1, ...); for a KEY other than nu at the speed "    \
  "--nu X\n"                                                                   \
  "  --range A:B       the range of KEY\n"                                     \
  "  --par0 Q          the start KEY = Q (default: its value in the "          \
  "parameters;\n"                                                              \
  "                    required for nu)\n"                                     \
  "  --y0 LIST         a guess of the starting equilibrium (6 numbers), "      \
  "refined\n"                                                                  \
  "                    by Newton at KEY = Q (default: the trivial one)\n"      \
  "  --direction D     both, up or down: the start tangent oriented with "     \
  "KEY\n"                                                                      \
  "                    increasing, reversed, or both (default)\n"              \
  "  --switch          also continue the other branch through every located "  \
  "BP\n"                                                                       \
  "                    (both ways from it; branch 1, 2, ... in the file)\n"    \
  "  --out FILE        CSV, one row per point in branch order: KEY,theta,"     \
  "dtheta,\n"                                                                  \
  "                    gamma,dgamma,beta,dbeta,n_unstable,label,located,"      \
  "residual,\n"                                                                \
  "                    branch (n_unstable: eigenvalues with Re > 0; label "    \
  "START,\n"                                                                   \
  "                    EP1.. (range end), MX1.. (stopped), LP1.., BP1.., "     \
  "H1..\n"                                                                     \
  "                    or empty; branch 0 the one started, k the k-th "        \
  "switched)\n"                                                                \
  "  --json            {\"file\", \"rows\", \"par\", \"nu\" (KEY not nu), "    \
  "\"special_points\":\n"                                                      \
  "                    [{\"label\", \"type\", KEY, \"state\", "                \
  "\"n_unstable\", \"located\",\n"                                             \
  "                    \"omega\", \"l1\" (H), \"branch\"}], \"ends\": "        \
  "[{\"branch\",\n"                                                            \
  "                    \"direction\", \"ok\", \"reason\"}], \"points\", "      \
  "\"newton_iters\",\n"                                                        \
  "                    \"failed_steps\"}\n"                                    \
  "A branch that stops before the range ends is written up to there and "      \
  "reported\nas a failure (exit code 1).\n"

/* The part of the verb's help about --of equilibrium (cmd_continue.c
 * prints it after its own). */
extern const char *const cli_continue_eq_help;

/* cylstab continue --of equilibrium (argv as cli_cmd_continue got it;
 * help: the verb's whole help text). Returns the exit code. */
int cli_cmd_continue_eq(int argc, char **argv, const char *help);

#endif
