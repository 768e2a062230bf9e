/* Labels and restart: the special points of a run's JSON carry a label
 * (their type and ordinal along the run: NS1, H1, LPC2, ...) and what a
 * new run needs to start there (the state, or the orbit's segment starts,
 * period and parameter values), so that `continue` and `curve` can start
 * from FILE.json:LABEL without computing the branch again. */
#ifndef CYLSTAB_CLI_RESTART_IMPL_H
#define CYLSTAB_CLI_RESTART_IMPL_H

#include "cli.h"

#include "cylstab/core/continuation.h"
#include "cylstab/core/hopf.h"

/* One labelled point read back from a JSON file. */
typedef struct cli_restart {
  char file[512], label[64];
  char type[16]; /* the point's type: NS, LPC, PD, H, LP, BP, ... */
  char par[64];  /* the run's parameter ("nu" for a branch in nu) */
  double nu;     /* the speed at the point */
  double value;  /* the run's parameter at the point (= nu in nu) */
  int has_orbit; /* cycles: pt.orbit (x, m, n, period, p = value) */
  cylstab_cont_point pt;
  int has_state;        /* equilibria, Hopf points: h.x, h.n, h.p = value */
  cylstab_hopf_point h; /* omega > 0 when the point is a Hopf point */
} cli_restart;

/* 1 if ARG of --from names a point of a file (FILE:LABEL), 0 otherwise
 * (sim, hopf). */
int cli_restart_is_spec(const char *arg);

/* Reads FILE:LABEL (option: the option's name for messages): the file, its
 * JSON, the special point of that label and its restart data, and checks
 * that the file's model parameters (sections model, body, air, aero,
 * damping, similarity) are the parameter set's but for the run's own
 * parameter. Exit 2 with a one-line error naming the file and the label
 * otherwise. */
int cli_restart_load(const cli_ctx *ctx, const char *option, const char *spec,
                     cli_restart *r);

/* The refusal of a label of the wrong type: "--from FILE:LABEL: LABEL is
 * an X point; WHAT" (exit 2). */
int cli_restart_wrong_type(const cli_ctx *ctx, const char *option,
                           const cli_restart *r, const char *what);

/* The model parameters (the sections above) into j as "parameters":
 * {KEY: value}, what cli_restart_load checks against. */
void cli_restart_add_params(cJSON *j, const cylstab_params *p);

/* The label of the k-th (from 1) point of type name along a run: name
 * and k ("NS1"), with an underscore between a name ending in a digit and
 * k ("R1_2"). */
void cli_restart_label(const char *name, int k, char *buf, size_t len);

#endif
