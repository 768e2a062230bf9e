/* Helpers of the tests that run grid maps as programs (test_cli_grid.c,
 * test_cli_mpi.c): a scratch folder, files read whole, a run started in
 * the background and stopped once its journal holds some rows. Include
 * after <cmocka.h> and support.h. */
#ifndef CYLSTAB_TESTS_SUPPORT_GRID_H
#define CYLSTAB_TESTS_SUPPORT_GRID_H

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* A fresh folder under $TMPDIR (or /tmp), its path in dir (size >= 64). */
static inline void grid_tmpdir(char *dir, const char *tag) {
  const char *t = getenv("TMPDIR");
  int n = snprintf(dir, 64, "%s/cylstab_%s_XXXXXX",
                   t != NULL && *t != '\0' && strlen(t) < 30 ? t : "/tmp", tag);
  assert_true(n > 0 && n < 64);
  assert_non_null(mkdtemp(dir));
}

/* Remove the folder and everything in it (flat). */
static inline void grid_rmdir(const char *dir) {
  char cmd[160];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
}

/* The whole file (NUL-terminated, *len bytes); NULL if it cannot be read. */
static inline char *grid_slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  assert_non_null(b);
  *len = fread(b, 1, (size_t)n, f);
  b[*len] = '\0';
  fclose(f);
  return b;
}

static inline int grid_exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* Lines of a file (0 if it cannot be read). */
static inline size_t grid_lines(const char *path) {
  size_t len = 0, n = 0;
  char *b = grid_slurp(path, &len);
  for (size_t i = 0; b != NULL && i < len; i++)
    n += b[i] == '\n';
  free(b);
  return n;
}

/* Two files hold the same bytes (both readable). */
static inline void grid_assert_same_file(const char *a, const char *b) {
  size_t la = 0, lb = 0;
  char *ca = grid_slurp(a, &la), *cb = grid_slurp(b, &lb);
  if (ca == NULL || cb == NULL || la != lb || memcmp(ca, cb, la) != 0)
    print_error("%s (%zu bytes) and %s (%zu bytes) differ\n", a, la, b, lb);
  assert_non_null(ca);
  assert_non_null(cb);
  assert_int_equal(la, lb);
  assert_memory_equal(ca, cb, la);
  free(ca);
  free(cb);
}

/* Run the shell command cmd; its exit status, -1 if it did not exit. */
static inline int grid_sh(const char *cmd) {
  int rc = system(cmd);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* Start `sh -c "exec CMD"` in the background: the pid is CMD's own. */
static inline pid_t grid_spawn(const char *cmd) {
  size_t n = strlen(cmd) + 8;
  char *full = malloc(n);
  assert_non_null(full);
  snprintf(full, n, "exec %s", cmd);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", full, (char *)NULL);
    _exit(127);
  }
  free(full);
  return pid;
}

/* Wait (polling every 10 ms, at most timeout_s) until the file has at
 * least `lines` lines; 1 if it did, 0 if the time ran out or the process
 * pid ended first. */
static inline int grid_wait_lines(const char *path, size_t lines, pid_t pid,
                                  double timeout_s) {
  struct timespec ts = {0, 10000000L};
  for (double t = 0.0; t < timeout_s; t += 0.01) {
    if (grid_lines(path) >= lines)
      return 1;
    int status;
    if (waitpid(pid, &status, WNOHANG) == pid)
      return 0;
    nanosleep(&ts, NULL);
  }
  return 0;
}

/* The whole status of pid once it ends. */
static inline int grid_wait(pid_t pid) {
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  return status;
}

#endif
