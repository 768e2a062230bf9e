#include "verbs.h"
int cli_cmd_continue(int argc, char **argv) { (void)argc; (void)argv; return 2; }
