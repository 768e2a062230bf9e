/* Where the tool's output goes (cli_out_* and the end of every verb), run
 * as a program ($CYLSTAB_BIN, default bin/cylstab): --out writes through
 * to a character device or a FIFO, through a symbolic link to the file it
 * names (the link stays), refuses other non-regular targets and an input
 * as the output, keeps a replaced file's mode; a failed write to standard
 * output is exit 1 with "writing failed: REASON"; a run interrupted by
 * SIGINT, SIGTERM or SIGHUP leaves the final name as it was and no
 * temporary. */
/* mknod, S_IFCHR, usleep */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static char dir[64];
static char out_text[1 << 16], err_text[1 << 12];

/* Run the tool with args (printf format) and return its exit status;
 * stdout and stderr in out_text, err_text. */
static int run(const char *fmt, ...) {
  char args[1024], cmd[1200], out_path[96], err_path[96];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  snprintf(cmd, sizeof cmd, "%s %s", support_tool(), args);
  snprintf(out_path, sizeof out_path, "%s/stdout", dir);
  snprintf(err_path, sizeof err_path, "%s/stderr", dir);
  int rc = support_run_captured(cmd, out_path, err_path, out_text,
                                sizeof out_text, err_text, sizeof err_text);
  assert_true(rc >= 0);
  return rc;
}

static const char *in_dir(const char *name) {
  static char path[4][128];
  static int k;
  k = (k + 1) % 4;
  snprintf(path[k], sizeof path[k], "%s/%s", dir, name);
  return path[k];
}

static void write_file(const char *name, const char *text) {
  FILE *f = fopen(in_dir(name), "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* "*.tmp.*" files in folder d. */
static int temporaries_in(const char *d) {
  DIR *h = opendir(d);
  assert_non_null(h);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(h)) != NULL)
    n += strstr(e->d_name, ".tmp.") != NULL;
  closedir(h);
  return n;
}

static int setup_dir(void **state) {
  (void)state;
  snprintf(dir, sizeof dir, "/tmp/cylstab-test-out-XXXXXX");
  return mkdtemp(dir) == NULL ? -1 : 0;
}

static int remove_dir(void **state) {
  (void)state;
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  return system(cmd) == 0 ? 0 : -1;
}

#define SIM "simulate --nu 2.28 --t-end 10"
#define HEADER "tau,theta,dtheta,gamma,dgamma,beta,dbeta,t_s,wx,wy,wz\n"

/* A character device is written through, never replaced by a file: a
 * private null device first (as root: mknod; the old code replaced it
 * with a 23 KB CSV), then the system's /dev/null and /dev/stdout. Where
 * mknod is refused (not root), the private device is not checked and the
 * case, after its other steps, says so and is skipped (a failure under
 * CI, which runs as root). */
static void out_should_write_through_a_character_device(void **state) {
  (void)state;
  struct stat st;
  int private_done = 0;
  char why[128] = "";
  if (mknod(in_dir("null"), S_IFCHR | 0666, makedev(1, 3)) == 0) {
    assert_int_equal(run(SIM " --out %s", in_dir("null")), 0);
    assert_int_equal(stat(in_dir("null"), &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    assert_int_equal(temporaries_in(dir), 0);
    private_done = 1;
  } else
    snprintf(why, sizeof why, "mknod refused (%s): no private device",
             strerror(errno));
  /* the system's /dev/null, which the old code, as root, would have
   * replaced: a machine without one cannot run the step; one that is not
   * a character device was replaced by something before the test */
  if (stat("/dev/null", &st) != 0 && errno == ENOENT)
    support_unavailable("no /dev/null");
  if (stat("/dev/null", &st) != 0 || !S_ISCHR(st.st_mode))
    fail_msg("/dev/null is not a character device before the test: "
             "something replaced it (as root: rm /dev/null; mknod -m 666 "
             "/dev/null c 1 3)");
  assert_int_equal(run(SIM " --out /dev/null"), 0);
  assert_int_equal(stat("/dev/null", &st), 0);
  assert_true(S_ISCHR(st.st_mode));
  assert_int_equal(temporaries_in("/dev"), 0);
  /* /dev/stdout: the CSV on standard output (here a file) */
  assert_int_equal(run(SIM " --out /dev/stdout"), 0);
  assert_true(strncmp(out_text, HEADER, strlen(HEADER)) == 0);
  assert_int_equal(lstat("/dev/stdout", &st), 0);
  assert_true(S_ISLNK(st.st_mode));
  if (!private_done)
    support_unavailable(why);
}

/* A FIFO is written through to its reader and stays a FIFO. */
static void out_should_write_through_a_fifo(void **state) {
  (void)state;
  assert_int_equal(mkfifo(in_dir("fifo"), 0600), 0);
  /* the reader: a child copying the FIFO into "copy" */
  pid_t reader = fork();
  assert_true(reader >= 0);
  if (reader == 0) {
    FILE *in = fopen(in_dir("fifo"), "rb"), *out = fopen(in_dir("copy"), "wb");
    int c;
    while (in != NULL && out != NULL && (c = getc(in)) != EOF)
      putc(c, out);
    if (out != NULL)
      fclose(out);
    _exit(0);
  }
  int rc = run(SIM " --out %s", in_dir("fifo"));
  /* the reader ends when the writer closes; if the FIFO was replaced it
   * waits for ever: stop it */
  int status = 0, ended = 0;
  for (int i = 0; i < 200 && !ended; i++) {
    ended = waitpid(reader, &status, WNOHANG) == reader;
    if (!ended)
      usleep(10000);
  }
  if (!ended) {
    kill(reader, SIGKILL);
    waitpid(reader, &status, 0);
  }
  assert_int_equal(rc, 0);
  assert_true(ended);
  struct stat st;
  assert_int_equal(stat(in_dir("fifo"), &st), 0);
  assert_true(S_ISFIFO(st.st_mode));
  char text[1 << 15];
  support_slurp(in_dir("copy"), text, sizeof text);
  assert_true(strncmp(text, HEADER, strlen(HEADER)) == 0);
  assert_non_null(strstr(text, "\n10,"));
}

/* Through a symbolic link (also a chain, also a dangling one) to the file
 * it names; the link stays a link. */
static void out_should_follow_a_symlink_and_keep_it(void **state) {
  (void)state;
  write_file("target.csv", "previous\n");
  assert_int_equal(symlink("target.csv", in_dir("link.csv")), 0);
  assert_int_equal(symlink("link.csv", in_dir("link2.csv")), 0);
  assert_int_equal(run(SIM " --out %s", in_dir("link2.csv")), 0);
  struct stat st;
  assert_int_equal(lstat(in_dir("link.csv"), &st), 0);
  assert_true(S_ISLNK(st.st_mode));
  assert_int_equal(lstat(in_dir("link2.csv"), &st), 0);
  assert_true(S_ISLNK(st.st_mode));
  char text[256];
  support_slurp(in_dir("target.csv"), text, sizeof text);
  assert_true(strncmp(text, HEADER, strlen(HEADER)) == 0);
  /* a dangling link: the file it names is created */
  assert_int_equal(symlink("made.csv", in_dir("dangling.csv")), 0);
  assert_int_equal(run(SIM " --out %s", in_dir("dangling.csv")), 0);
  assert_int_equal(lstat(in_dir("dangling.csv"), &st), 0);
  assert_true(S_ISLNK(st.st_mode));
  assert_int_equal(stat(in_dir("made.csv"), &st), 0);
  assert_true(S_ISREG(st.st_mode));
  /* a loop of links is refused */
  assert_int_equal(symlink("loop2", in_dir("loop1")), 0);
  assert_int_equal(symlink("loop1", in_dir("loop2")), 0);
  assert_int_equal(run(SIM " --out %s", in_dir("loop1")), 2);
  assert_int_equal(temporaries_in(dir), 0);
}

/* A directory, a block device: exit 2, one line, untouched. Where mknod
 * is refused (not root) the block device is not checked and the case says
 * so and is skipped (a failure under CI, which runs as root). */
static void out_should_refuse_other_non_regular_targets(void **state) {
  (void)state;
  assert_int_equal(mkdir(in_dir("sub"), 0700), 0);
  assert_int_equal(run(SIM " --out %s", in_dir("sub")), 2);
  assert_non_null(strstr(err_text, "a directory"));
  struct stat st;
  if (mknod(in_dir("blk"), S_IFBLK | 0600, makedev(7, 200)) != 0) {
    char why[128];
    snprintf(why, sizeof why, "mknod refused (%s): no block device",
             strerror(errno));
    assert_int_equal(temporaries_in(dir), 0);
    support_unavailable(why);
  }
  assert_int_equal(run(SIM " --out %s", in_dir("blk")), 2);
  assert_non_null(strstr(err_text, "a block device"));
  assert_int_equal(stat(in_dir("blk"), &st), 0);
  assert_true(S_ISBLK(st.st_mode));
  assert_int_equal(temporaries_in(dir), 0);
}

/* A replaced file keeps its mode (the old code made a 0600 file 0644); a
 * new one gets 0666 less the umask. */
static void out_should_keep_the_mode_of_a_replaced_file(void **state) {
  (void)state;
  write_file("secret.csv", "previous\n");
  assert_int_equal(chmod(in_dir("secret.csv"), 0600), 0);
  assert_int_equal(run(SIM " --out %s", in_dir("secret.csv")), 0);
  struct stat st;
  assert_int_equal(stat(in_dir("secret.csv"), &st), 0);
  assert_int_equal(st.st_mode & 07777, 0600);
  char cmd[512];
  snprintf(cmd, sizeof cmd, "umask 027; %s " SIM " --out %s", support_tool(),
           in_dir("fresh.csv"));
  assert_int_equal(system(cmd), 0);
  assert_int_equal(stat(in_dir("fresh.csv"), &st), 0);
  assert_int_equal(st.st_mode & 07777, 0640);
}

/* --params f --out f (also through a link) is refused before any work and
 * f is kept. */
static void out_should_refuse_an_input_as_the_output(void **state) {
  (void)state;
  write_file("p.ini", "[damping]\ndelta = 90\n");
  assert_int_equal(symlink("p.ini", in_dir("p-link.ini")), 0);
  assert_int_equal(
      run(SIM " --params %s --out %s", in_dir("p.ini"), in_dir("p.ini")), 2);
  assert_non_null(strstr(err_text, "same file as --params"));
  assert_int_equal(
      run(SIM " --params %s --out %s", in_dir("p.ini"), in_dir("p-link.ini")),
      2);
  assert_int_equal(run("map --nu 1:1.1:0.1 --params %s --out %s",
                       in_dir("p.ini"), in_dir("p.ini")),
                   2);
  char text[256];
  support_slurp(in_dir("p.ini"), text, sizeof text);
  assert_string_equal(text, "[damping]\ndelta = 90\n");
  assert_int_equal(temporaries_in(dir), 0);
}

/* Run the tool with args, its standard output to /dev/full; exit status,
 * stderr in err_text. */
static int run_full(const char *fmt, ...) {
  char args[1024], cmd[1400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(args, sizeof args, fmt, ap);
  va_end(ap);
  snprintf(cmd, sizeof cmd, "%s %s >/dev/full 2>%s", support_tool(), args,
           in_dir("stderr"));
  int rc = system(cmd);
  support_slurp(in_dir("stderr"), err_text, sizeof err_text);
  assert_true(WIFEXITED(rc));
  return WEXITSTATUS(rc);
}

/* Standard output on a full device: every verb says so, exit 1 (the old
 * code exited 0 with the whole output lost). */
static void stdout_errors_should_fail_every_verb(void **state) {
  (void)state;
  struct stat st;
  if (stat("/dev/full", &st) != 0)
    support_unavailable("no /dev/full");
  assert_int_equal(
      run("simulate --nu 2.28 --t-end 300 --out %s", in_dir("rec.csv")), 0);
  const char *cmds[] = {
      "params",
      "params --nu 2",
      "--help",
      "stability --help",
      "stability --nu 2.28",
      "stability --nu 2.28 --json",
      "equilibria --nu 2.28",
      "hopf --nu 1:3",
      "spectrum --nu 1:2:0.5 --out -",
      SIM " --out -",
      "map --nu 1:1.1:0.1 --quiet --out -",
  };
  for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
    int rc = run_full("%s", cmds[i]);
    if (rc != 1 || strstr(err_text, "writing failed: No space left") == NULL)
      fail_msg("%s > /dev/full: exit %d, stderr: %s", cmds[i], rc, err_text);
  }
  int rc = run_full("classify --in %s", in_dir("rec.csv"));
  assert_int_equal(rc, 1);
  assert_non_null(strstr(err_text, "writing failed"));
  rc = run_full("classify --in %s --json", in_dir("rec.csv"));
  assert_int_equal(rc, 1);
  assert_non_null(strstr(err_text, "writing failed"));
  /* and a full --out target (written through) */
  rc = run(SIM " --out /dev/full");
  assert_int_equal(rc, 1);
  assert_non_null(strstr(err_text, "writing failed: No space left"));
}

/* Occurrences of needle in hay. */
static int count_of(const char *hay, const char *needle) {
  int n = 0;
  for (const char *p = strstr(hay, needle); p != NULL;
       p = strstr(p + 1, needle))
    n++;
  return n;
}

/* --version and the unknown-verb line on a full or closed standard output
 * fail too (they exited 0 / 2 with the output lost), and a failure of
 * --out - is said once (the final check of standard output said it a
 * second time, as "Input/output error"). */
static void stdout_errors_should_be_reported_once(void **state) {
  (void)state;
  struct stat st;
  if (stat("/dev/full", &st) != 0) {
    print_message("no /dev/full: skipped\n");
    return;
  }
  const struct {
    const char *args;
    int rc;
  } cases[] = {
      {"--version", 1},
      {"no-such-verb --json", 2},
      {SIM " --out -", 1},
      {"map --nu 1:1.1:0.1 --quiet --out -", 1},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    int rc = run_full("%s", cases[i].args);
    if (rc != cases[i].rc || count_of(err_text, "writing failed") != 1 ||
        strstr(err_text, "No space left") == NULL)
      fail_msg("%s > /dev/full: exit %d, stderr: %s", cases[i].args, rc,
               err_text);
  }
  /* a closed standard output: EBADF, said once */
  const char *closed[] = {"--version", "params", SIM " --out -"};
  for (size_t i = 0; i < sizeof closed / sizeof closed[0]; i++) {
    char cmd[1400];
    snprintf(cmd, sizeof cmd, "%s %s >&- 2>%s", support_tool(), closed[i],
             in_dir("stderr"));
    int rc = system(cmd);
    support_slurp(in_dir("stderr"), err_text, sizeof err_text);
    if (!WIFEXITED(rc) || WEXITSTATUS(rc) != 1 ||
        count_of(err_text, "writing failed") != 1)
      fail_msg("%s >&-: status %#x, stderr: %s", closed[i], rc, err_text);
  }
}

/* Start the tool with args (argv, NULL-terminated) and the fatal signals
 * at their default action (a shell's background job would ignore SIGINT);
 * wait until a temporary exists in dir, send sig, and return the wait
 * status. */
static int interrupt(const char *const *args, int sig) {
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    int sigs[] = {SIGINT,  SIGTERM, SIGHUP,    SIGPIPE, SIGUSR1, SIGUSR2,
                  SIGALRM, SIGPROF, SIGVTALRM, SIGXCPU, SIGIO};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
      signal(sigs[i], SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    freopen("/dev/null", "w", stderr);
    /* through sh -c 'exec TOOL "$@"', TOOL split as a shell splits it
     * (CYLSTAB_BIN may be "valgrind ... bin/cylstab"); exec: the signal
     * goes to the tool itself */
    char script[1024];
    snprintf(script, sizeof script, "exec %s \"$@\"", support_tool());
    char *argv[40];
    size_t n = 0;
    argv[n++] = (char *)"sh";
    argv[n++] = (char *)"-c";
    argv[n++] = script;
    argv[n++] = (char *)"sh";
    for (size_t i = 0; args[i] != NULL && n < 39; i++)
      argv[n++] = (char *)args[i];
    argv[n] = NULL;
    execv("/bin/sh", argv);
    _exit(127);
  }
  /* up to 20 s for the temporary to appear (a loaded machine) */
  int seen = 0;
  for (int i = 0; i < 2000 && !seen; i++) {
    seen = temporaries_in(dir) > 0;
    if (!seen)
      usleep(10000);
    int status;
    if (!seen && waitpid(pid, &status, WNOHANG) == pid)
      fail_msg("the tool ended before it was interrupted (status %d)", status);
  }
  assert_true(seen);
  usleep(50000); /* well inside the writing */
  assert_int_equal(kill(pid, sig), 0);
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  return status;
}

/* simulate and map, each interrupted by SIGINT, SIGTERM and SIGHUP, with
 * and without a previous file: the final name holds the previous file or
 * nothing, no temporary is left, and the tool died of that signal (the
 * old code left FILE.tmp.XXXXXX behind every time). */
static void interrupted_runs_should_leave_the_previous_file(void **state) {
  (void)state;
  const char *target = in_dir("run.csv");
  const char *sim[] = {"simulate", "--nu", "2.28",  "--t-end", "50000",
                       "--dt-out", "0.01", "--out", target,    NULL};
  const char *map[] = {"map",  "--nu",  "0.5:3.5:0.0002", "--quiet", "--sweep",
                       "both", "--out", target,           NULL};
  const char *const *cmds[] = {sim, map};
  const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
  for (size_t c = 0; c < 2; c++)
    for (size_t s = 0; s < 3; s++)
      for (int previous = 0; previous < 2; previous++) {
        remove(target);
        if (previous)
          write_file("run.csv", "previous\n");
        int status = interrupt(cmds[c], sigs[s]);
        if (!WIFSIGNALED(status) || WTERMSIG(status) != sigs[s])
          fail_msg("%s, signal %d: status %#x", cmds[c][0], sigs[s], status);
        assert_int_equal(temporaries_in(dir), 0);
        struct stat st;
        if (previous) {
          char text[64];
          support_slurp(target, text, sizeof text);
          assert_string_equal(text, "previous\n");
        } else {
          assert_int_not_equal(stat(target, &st), 0);
        }
      }
}

/* The other signals whose default action ends the process (the user's,
 * timeout -s ALRM, the profiling timers, the CPU limit, SIGIO, a real-time
 * one), each sending simulate while it writes over a previous file: the
 * file kept, no temporary left (the old code cleaned up after six
 * signals only and left NAME.tmp.XXXXXX after each of these), the tool
 * dead of the signal. */
static void other_fatal_signals_should_leave_no_temporary(void **state) {
  (void)state;
  const char *target = in_dir("run.csv");
  const char *sim[] = {"simulate", "--nu", "2.28",  "--t-end", "50000",
                       "--dt-out", "0.01", "--out", target,    NULL};
  const int sigs[] = {SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM,
                      SIGPROF, SIGXCPU, SIGIO,   SIGRTMIN + 1};
  for (size_t s = 0; s < sizeof sigs / sizeof sigs[0]; s++) {
    write_file("run.csv", "previous\n");
    int status = interrupt(sim, sigs[s]);
    if (!WIFSIGNALED(status) || WTERMSIG(status) != sigs[s])
      fail_msg("signal %d: status %#x", sigs[s], status);
    if (temporaries_in(dir) != 0)
      fail_msg("signal %d left a temporary", sigs[s]);
    char text[64];
    support_slurp(target, text, sizeof text);
    assert_string_equal(text, "previous\n");
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(out_should_write_through_a_character_device),
      cmocka_unit_test(out_should_write_through_a_fifo),
      cmocka_unit_test(out_should_follow_a_symlink_and_keep_it),
      cmocka_unit_test(out_should_refuse_other_non_regular_targets),
      cmocka_unit_test(out_should_keep_the_mode_of_a_replaced_file),
      cmocka_unit_test(out_should_refuse_an_input_as_the_output),
      cmocka_unit_test(stdout_errors_should_fail_every_verb),
      cmocka_unit_test(stdout_errors_should_be_reported_once),
      cmocka_unit_test(interrupted_runs_should_leave_the_previous_file),
      cmocka_unit_test(other_fatal_signals_should_leave_no_temporary),
  };
  return cmocka_run_group_tests(tests, setup_dir, remove_dir);
}
