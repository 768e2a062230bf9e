/* Helpers shared by the cylinder's and the tool's test files (the core's
 * helpers are in core/support_core.h). Every tests/test_*.c is its own
 * binary linked against the library and cmocka, so everything here is
 * static inline (no warning where a file does not use a helper). Include
 * after <cmocka.h>. */
#ifndef CYLSTAB_TESTS_SUPPORT_H
#define CYLSTAB_TESTS_SUPPORT_H

#include "core/support_core.h"

#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/options.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* The default parameters and the model built from them. */
static inline void support_default_model(cylstab_params *p, cylstab_model *m) {
  cylstab_params_default(p);
  assert_int_equal(cylstab_model_init(p, m, NULL), CYLSTAB_OK);
}

/* A fixed-step integrator under test: integrate ode from (0, y) to t1 with
 * step h, y overwritten by the end state (asserting success). */
typedef void (*support_fixed_step_fn)(const cylstab_ode *ode, double h,
                                      double t1, double *y);

/* System (10) with the default parameters at speed nu from the default
 * start {0, 0, 0, 0, 0.01, 0} over [0, t1]: run at h = map_step (*h) and
 * at h/2, err[k] = max-norm distance of the end state from CVODE at rtol
 * 1e-11, atol 1e-13. */
static inline void support_fixed_step_vs_cvode(double nu, double t1,
                                               support_fixed_step_fn run,
                                               double *h, double err[2]) {
  cylstab_params p;
  cylstab_model m;
  support_default_model(&p, &m);
  cylstab_ode ode;
  cylstab_model_ode(&m, nu, &ode);
  const double y0[CYLSTAB_NSTATE] = {0, 0, 0, 0, 0.01, 0};
  double ref[CYLSTAB_NSTATE];
  cylstab_integrate_opts io;
  cylstab_integrate_opts_from_params(&p, &io);
  io.rtol = 1e-11;
  io.atol = 1e-13;
  io.max_steps = 10000000;
  assert_int_equal(cylstab_integrate(&ode, &io, 0.0, y0, t1, ref, NULL),
                   CYLSTAB_OK);
  *h = p.map_step;
  for (int k = 0; k < 2; k++) {
    double y[CYLSTAB_NSTATE];
    memcpy(y, y0, sizeof y);
    run(&ode, p.map_step / (double)(1 << k), t1, y);
    err[k] = support_max_diff(y, ref, CYLSTAB_NSTATE);
  }
}

/* ---- the tool run as a program (the CLI tests) ---- */

/* The tool under test: $CYLSTAB_BIN, by default bin/cylstab. */
static inline const char *support_tool(void) {
  const char *b = getenv("CYLSTAB_BIN");
  return b != NULL && *b != '\0' ? b : "bin/cylstab";
}

/* The folder of this run's temporary files: made on first use with
 * mkdtemp under $TMPDIR (default /tmp) and removed, with what is in it,
 * when the program exits, so that two runs at once (make test beside make
 * asan) never share a file. */
static inline char *support_tmp_dir_buf_(void) {
  static char dir[256];
  return dir;
}
static inline void support_tmp_cleanup_(void) {
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", support_tmp_dir_buf_());
  if (system(cmd) != 0)
    fprintf(stderr, "could not remove %s\n", support_tmp_dir_buf_());
}
static inline const char *support_tmp_dir(void) {
  char *dir = support_tmp_dir_buf_();
  if (dir[0] == '\0') {
    const char *t = getenv("TMPDIR");
    snprintf(dir, 256, "%s/cylstab-test-XXXXXX",
             t != NULL && *t != '\0' ? t : "/tmp");
    assert_non_null(mkdtemp(dir));
    atexit(support_tmp_cleanup_);
  }
  return dir;
}

/* The path of the temporary file `name` of this run (support_tmp_dir) in
 * buf; returns buf. */
static inline const char *support_tmp_path(char *buf, size_t cap,
                                           const char *name) {
  int n = snprintf(buf, cap, "%s/%s", support_tmp_dir(), name);
  assert_true(n > 0 && (size_t)n < cap);
  return buf;
}

/* Up to cap - 1 bytes of the file at path into buf, NUL-terminated; "" if
 * it cannot be read. */
static inline void support_slurp(const char *path, char *buf, size_t cap) {
  buf[0] = '\0';
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return;
  size_t n = fread(buf, 1, cap - 1, f);
  buf[n] = '\0';
  fclose(f);
}

/* Run the shell command cmd with its standard output to out_path and its
 * standard error to err_path, then read both back (support_slurp) into
 * out and err. Returns the exit status, -1 if the command did not exit. */
static inline int support_run_captured(const char *cmd, const char *out_path,
                                       const char *err_path, char *out,
                                       size_t out_cap, char *err,
                                       size_t err_cap) {
  size_t len = strlen(cmd) + strlen(out_path) + strlen(err_path) + 16;
  char *full = malloc(len);
  assert_non_null(full);
  snprintf(full, len, "%s >%s 2>%s", cmd, out_path, err_path);
  int rc = system(full);
  free(full);
  support_slurp(out_path, out, out_cap);
  support_slurp(err_path, err, err_cap);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

#endif
