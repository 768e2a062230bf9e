/* The append-only journal: the CRC-32 against its standard check value,
 * records that round-trip whatever their text, resuming an existing journal,
 * and every kind of damage a killed run, a full disk or a hand edit leaves:
 * a flipped byte, a line cut short, a duplicate, a damaged header, another
 * run's journal. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "cylstab/core/journal.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *RUN = "grid=a:b\nsweep=both\n";

/* A fresh path in a fresh folder (removed by done()). */
typedef struct tmp {
  char dir[64], path[96];
} tmp;

static void fresh(tmp *t) {
  snprintf(t->dir, sizeof t->dir, "/tmp/cylstab_journal_XXXXXX");
  assert_non_null(mkdtemp(t->dir));
  snprintf(t->path, sizeof t->path, "%s/j", t->dir);
}

static void done(tmp *t) {
  remove(t->path);
  rmdir(t->dir);
}

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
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

static void spit(const char *path, const char *b, size_t len) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(b, 1, len, f), len);
  fclose(f);
}

static void expect_fields(const cylstab_journal *j, size_t index, const char *a,
                          const char *b) {
  char *block = NULL;
  const char *f[2];
  assert_int_equal(cylstab_journal_get(j, index, &block, f, NULL), CYLSTAB_OK);
  assert_string_equal(f[0], a);
  assert_string_equal(f[1], b);
  free(block);
}

/* The check value of CRC-32/ISO-HDLC ("123456789" -> 0xCBF43926, the
 * catalogue value of the zlib/PNG CRC), and continuing over a split. */
static void crc32_should_give_the_standard_check_value(void **state) {
  (void)state;
  assert_true(cylstab_crc32(0, "123456789", 9) == 0xCBF43926u);
  assert_true(cylstab_crc32(0, "", 0) == 0u);
  uint32_t c = cylstab_crc32(0, "1234", 4);
  assert_true(cylstab_crc32(c, "56789", 5) == 0xCBF43926u);
}

/* Text with spaces, newlines, backslashes, escapes look-alikes and empty
 * fields comes back byte for byte, before and after reopening. */
static void journal_should_round_trip_any_text(void **state) {
  (void)state;
  tmp t;
  fresh(&t);
  cylstab_journal *j = NULL;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 5, 2, 0, &j, NULL, NULL),
                   CYLSTAB_OK);
  const char *r2[2] = {"a b\nc\\d \\n\\s", ""};
  const char *r0[2] = {"", "1,2,3\n4,5,6\n"};
  assert_int_equal(cylstab_journal_append(j, 2, r2, NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_journal_append(j, 0, r0, NULL), CYLSTAB_OK);
  /* an item already in: nothing written */
  assert_int_equal(cylstab_journal_append(j, 0, r2, NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_journal_append(j, 5, r2, NULL), CYLSTAB_ERR_INPUT);
  assert_int_equal(cylstab_journal_count(j), 2);
  assert_true(cylstab_journal_has(j, 2) && cylstab_journal_has(j, 0));
  assert_false(cylstab_journal_has(j, 1));
  expect_fields(j, 2, r2[0], r2[1]);
  expect_fields(j, 0, r0[0], r0[1]);
  cylstab_journal_free(j, 0);
  /* one line per record, after the header */
  size_t len;
  char *b = slurp(t.path, &len);
  size_t lines = 0;
  for (size_t i = 0; i < len; i++)
    lines += b[i] == '\n';
  assert_int_equal(lines, 3);
  free(b);
  /* resumed: the same records, then one more */
  cylstab_journal_scan scan;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 5, 2, 1, &j, &scan, NULL),
                   CYLSTAB_OK);
  assert_int_equal(scan.existed, 1);
  assert_int_equal(scan.n_records, 2);
  assert_int_equal(scan.n_corrupt, 0);
  expect_fields(j, 2, r2[0], r2[1]);
  const char *r1[2] = {"x", "y"};
  assert_int_equal(cylstab_journal_append(j, 1, r1, NULL), CYLSTAB_OK);
  cylstab_journal_free(j, 0);
  assert_int_equal(cylstab_journal_open(t.path, RUN, 5, 2, 1, &j, &scan, NULL),
                   CYLSTAB_OK);
  assert_int_equal(scan.n_records, 3);
  expect_fields(j, 1, "x", "y");
  cylstab_journal_free(j, 1); /* removes the file */
  struct stat sb;
  assert_int_not_equal(stat(t.path, &sb), 0);
  done(&t);
}

/* A journal is never overwritten by a new run, and resuming creates one
 * when there is none; path NULL is an anonymous journal. */
static void journal_should_not_overwrite_without_resume(void **state) {
  (void)state;
  tmp t;
  fresh(&t);
  cylstab_journal *j = NULL;
  cylstab_journal_scan scan;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 3, 1, 1, &j, &scan, NULL),
                   CYLSTAB_OK);
  assert_int_equal(scan.existed, 0);
  const char *r[1] = {"row"};
  assert_int_equal(cylstab_journal_append(j, 1, r, NULL), CYLSTAB_OK);
  cylstab_journal_free(j, 0);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_journal_open(t.path, RUN, 3, 1, 0, &j, NULL, &d),
                   CYLSTAB_ERR_INPUT);
  assert_null(j);
  assert_non_null(strstr(d.message, "already exists"));
  assert_int_equal(cylstab_journal_open(t.path, RUN, 3, 1, 1, &j, &scan, NULL),
                   CYLSTAB_OK);
  assert_int_equal(scan.n_records, 1);
  cylstab_journal_free(j, 1);
  done(&t);
  /* anonymous */
  assert_int_equal(cylstab_journal_open(NULL, RUN, 3, 1, 0, &j, NULL, NULL),
                   CYLSTAB_OK);
  assert_int_equal(cylstab_journal_append(j, 2, r, NULL), CYLSTAB_OK);
  char *block;
  const char *f[1];
  assert_int_equal(cylstab_journal_get(j, 2, &block, f, NULL), CYLSTAB_OK);
  assert_string_equal(f[0], "row");
  free(block);
  cylstab_journal_free(j, 1);
  /* not a regular file */
  assert_int_equal(
      cylstab_journal_open("/dev/null", RUN, 3, 1, 1, &j, NULL, &d),
      CYLSTAB_ERR_INPUT);
}

/* Damage: one byte of record 2 flipped, record 3 cut short (a kill in the
 * middle of its write), record 1 given twice. Only the intact first copy of
 * 1 counts; the damaged lines are listed with their line numbers and why;
 * the items they held are missing, get appended again, and the journal
 * reads cleanly after that (the new record starts on a line of its own). */
static void journal_should_detect_damaged_lines(void **state) {
  (void)state;
  tmp t;
  fresh(&t);
  cylstab_journal *j = NULL;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 4, 1, 0, &j, NULL, NULL),
                   CYLSTAB_OK);
  const char *r1[1] = {"one 1.5,2.5"}, *r2[1] = {"two 3.5,4.5"},
             *r3[1] = {"three 5.5,6.5"};
  assert_int_equal(cylstab_journal_append(j, 1, r1, NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_journal_append(j, 2, r2, NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_journal_append(j, 3, r3, NULL), CYLSTAB_OK);
  cylstab_journal_free(j, 0);
  size_t len;
  char *b = slurp(t.path, &len);
  char *l2 = strstr(b, "two"), *l3 = strstr(b, "three");
  assert_non_null(l2);
  assert_non_null(l3);
  /* the line of record 1, to append it again as a duplicate */
  char *l1 = strstr(b, "one");
  while (l1[-1] != '\n')
    l1--;
  size_t n1 = (size_t)(strchr(l1, '\n') - l1 + 1);
  char dup[256];
  memcpy(dup, l1, n1);
  l2[5] = '7'; /* "3.5" -> "7.5": the checksum no longer matches */
  /* cut short in the middle of record 3 */
  spit(t.path, b, (size_t)(l3 - b) + 6);
  cylstab_journal_scan scan;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 4, 1, 1, &j, &scan, NULL),
                   CYLSTAB_OK);
  assert_int_equal(scan.n_records, 1);
  assert_int_equal(scan.n_corrupt, 2);
  assert_int_equal(scan.n_listed, 2);
  assert_int_equal(scan.bad[0].line, 3);
  assert_string_equal(scan.bad[0].why, "checksum mismatch");
  assert_int_equal(scan.bad[1].line, 4);
  assert_non_null(strstr(scan.bad[1].why, "cut short"));
  assert_true(cylstab_journal_has(j, 1));
  assert_false(cylstab_journal_has(j, 2));
  assert_false(cylstab_journal_has(j, 3));
  assert_int_equal(cylstab_journal_append(j, 3, r3, NULL), CYLSTAB_OK);
  assert_int_equal(cylstab_journal_append(j, 2, r2, NULL), CYLSTAB_OK);
  cylstab_journal_free(j, 0);
  /* a duplicate of record 1 appended by hand */
  FILE *f = fopen(t.path, "ab");
  assert_non_null(f);
  fwrite(dup, 1, n1, f);
  fclose(f);
  assert_int_equal(cylstab_journal_open(t.path, RUN, 4, 1, 1, &j, &scan, NULL),
                   CYLSTAB_OK);
  assert_int_equal(scan.n_records, 3);
  assert_int_equal(scan.n_corrupt, 2); /* the two old damaged lines */
  assert_int_equal(scan.n_duplicate, 1);
  char *block;
  const char *fl[1];
  assert_int_equal(cylstab_journal_get(j, 3, &block, fl, NULL), CYLSTAB_OK);
  assert_string_equal(fl[0], "three 5.5,6.5");
  free(block);
  cylstab_journal_free(j, 1);
  free(b);
  done(&t);
}

/* A line "CRC BODY\n" with the journal's checksum of BODY, appended. */
static void put_record(const char *path, const char *body) {
  FILE *f = fopen(path, "ab");
  assert_non_null(f);
  fprintf(f, "%08x %s\n", (unsigned)cylstab_crc32(0, body, strlen(body)), body);
  fclose(f);
}

/* The caller's check: a record of item i holds "row=i" in its first field
 * and something in its second. */
static int check_row(size_t index, const char *const *fields, void *user,
                     const char **why) {
  (void)user;
  char want[32];
  snprintf(want, sizeof want, "row=%zu", index);
  if (strcmp(fields[0], want) != 0) {
    *why = "not the record of its item";
    return -1;
  }
  if (fields[1][0] == '\0') {
    *why = "an empty field";
    return -1;
  }
  return 0;
}

/* Records with a valid checksum were trusted whatever they held: "035"
 * was item 35, a record of other content or with an empty field counted,
 * and a duplicate was counted but not located. The index must be written
 * as the journal writes it, the caller's check sees every record (on
 * reading and in get), and duplicates are listed with the line used. */
static void journal_should_check_what_records_hold(void **state) {
  (void)state;
  tmp t;
  fresh(&t);
  cylstab_journal *j = NULL;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 40, 2, 0, &j, NULL, NULL),
                   CYLSTAB_OK);
  const char *r1[2] = {"row=1", "a"};
  assert_int_equal(cylstab_journal_append(j, 1, r1, NULL), CYLSTAB_OK);
  cylstab_journal_free(j, 0);
  put_record(t.path, "035 row=35 b");           /* line 3: a leading zero */
  put_record(t.path, "5 GARBAGE\\nMORE,1,2 x"); /* line 4: not row 5's */
  put_record(t.path, "6 row=6 ");               /* line 5: an empty field */
  put_record(t.path, "7 row=7 c");              /* line 6: good */
  put_record(t.path, "1 row=1 a");              /* line 7: a duplicate */
  cylstab_journal_scan scan;
  assert_int_equal(cylstab_journal_open_checked(
                       t.path, RUN, 40, 2, 1, check_row, NULL, &j, &scan, NULL),
                   CYLSTAB_OK);
  assert_int_equal(scan.n_records, 2);
  assert_int_equal(scan.n_corrupt, 3);
  assert_int_equal(scan.bad[0].line, 3);
  assert_string_equal(scan.bad[0].why, "an item index with a leading zero");
  assert_int_equal(scan.bad[1].line, 4);
  assert_string_equal(scan.bad[1].why, "not the record of its item");
  assert_int_equal(scan.bad[2].line, 5);
  assert_string_equal(scan.bad[2].why, "an empty field");
  assert_false(cylstab_journal_has(j, 35));
  assert_false(cylstab_journal_has(j, 5));
  assert_false(cylstab_journal_has(j, 6));
  assert_true(cylstab_journal_has(j, 7));
  assert_int_equal(scan.n_duplicate, 1);
  assert_int_equal(scan.n_dup_listed, 1);
  assert_int_equal(scan.dup[0].line, 7);
  assert_int_equal(scan.dup[0].item, 1);
  assert_int_equal(scan.dup[0].first, 2);
  expect_fields(j, 7, "row=7", "c");
  cylstab_journal_free(j, 1);
  done(&t);
}

/* Two runs resuming one journal at once both computed every missing item
 * and then found each other's records: the journal is locked while open,
 * and another process opening it is refused naming the holder. */
static void journal_should_be_locked_while_open(void **state) {
  (void)state;
  tmp t;
  fresh(&t);
  cylstab_journal *j = NULL;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 4, 1, 0, &j, NULL, NULL),
                   CYLSTAB_OK);
  char msg[512] = "";
  int fds[2];
  assert_int_equal(pipe(fds), 0);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) { /* another process */
    cylstab_journal *k = NULL;
    cylstab_diag d;
    cylstab_diag_clear(&d);
    int st = cylstab_journal_open(t.path, RUN, 4, 1, 1, &k, NULL, &d);
    char out[600];
    int n = snprintf(out, sizeof out, "%d %s", st, d.message);
    ssize_t w = write(fds[1], out, (size_t)n);
    _exit(w == n ? 0 : 1);
  }
  close(fds[1]);
  ssize_t got = read(fds[0], msg, sizeof msg - 1);
  close(fds[0]);
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(got > 0);
  msg[got] = '\0';
  char want[300];
  snprintf(want, sizeof want,
           "%d journal %s is in use by another run (process %ld holds its "
           "lock)",
           CYLSTAB_ERR_INPUT, t.path, (long)getpid());
  if (strstr(msg, want) == NULL)
    fail_msg("got: %s", msg);
  /* released when closed: the other process then opens it */
  cylstab_journal_free(j, 0);
  assert_int_equal(cylstab_journal_open(t.path, RUN, 4, 1, 1, &j, NULL, NULL),
                   CYLSTAB_OK);
  cylstab_journal_free(j, 1);
  done(&t);
}

/* Another run's journal (another description, another number of items) is
 * refused naming what differs; a damaged header is refused as such; the
 * file is left as it was. */
static void journal_should_refuse_another_run(void **state) {
  (void)state;
  tmp t;
  fresh(&t);
  cylstab_journal *j = NULL;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 4, 1, 0, &j, NULL, NULL),
                   CYLSTAB_OK);
  cylstab_journal_free(j, 0);
  cylstab_diag d;
  cylstab_diag_clear(&d);
  assert_int_equal(cylstab_journal_open(t.path, "grid=a:b\nsweep=up\n", 4, 1, 1,
                                        &j, NULL, &d),
                   CYLSTAB_ERR_INPUT);
  assert_null(j);
  assert_non_null(strstr(d.message, "another run"));
  assert_non_null(strstr(d.message, "'sweep=both' there, 'sweep=up' here"));
  assert_int_equal(cylstab_journal_open(t.path, RUN, 5, 1, 1, &j, NULL, &d),
                   CYLSTAB_ERR_INPUT);
  size_t len;
  char *b = slurp(t.path, &len);
  b[strlen("cylstab-journal 1 ") + 12] ^= 1;
  spit(t.path, b, len);
  assert_int_equal(cylstab_journal_open(t.path, RUN, 4, 1, 1, &j, NULL, &d),
                   CYLSTAB_ERR_INPUT);
  assert_non_null(strstr(d.message, "header line is damaged"));
  size_t len2;
  char *b2 = slurp(t.path, &len2);
  assert_int_equal(len, len2);
  assert_memory_equal(b, b2, len);
  free(b);
  free(b2);
  done(&t);
}

/* A full disk (here the file size limit, RLIMIT_FSIZE: the same short
 * write and error): the append fails with the reason, takes no more
 * records, and on resume the records before it are intact and the cut
 * one is not. */
static void journal_should_survive_a_full_disk(void **state) {
  (void)state;
  tmp t;
  fresh(&t);
  cylstab_journal *j = NULL;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 3, 1, 0, &j, NULL, NULL),
                   CYLSTAB_OK);
  const char *r0[1] = {"small"};
  assert_int_equal(cylstab_journal_append(j, 0, r0, NULL), CYLSTAB_OK);
  struct stat sb;
  assert_int_equal(stat(t.path, &sb), 0);
  struct rlimit old, lim;
  assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
  void (*prev)(int) = signal(SIGXFSZ, SIG_IGN);
  lim = old;
  lim.rlim_cur = (rlim_t)sb.st_size + 20;
  assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
  char big[200];
  memset(big, 'x', sizeof big - 1);
  big[sizeof big - 1] = '\0';
  const char *r1[1] = {big};
  cylstab_diag d;
  cylstab_diag_clear(&d);
  int st = cylstab_journal_append(j, 1, r1, &d);
  assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
  signal(SIGXFSZ, prev);
  assert_int_equal(st, CYLSTAB_ERR_IO);
  assert_non_null(strstr(d.message, "writing failed"));
  assert_int_equal(cylstab_journal_append(j, 2, r0, NULL), CYLSTAB_ERR_IO);
  cylstab_journal_free(j, 0);
  cylstab_journal_scan scan;
  assert_int_equal(cylstab_journal_open(t.path, RUN, 3, 1, 1, &j, &scan, NULL),
                   CYLSTAB_OK);
  assert_int_equal(scan.n_records, 1);
  assert_int_equal(scan.n_corrupt, 1);
  assert_true(cylstab_journal_has(j, 0));
  assert_false(cylstab_journal_has(j, 1));
  assert_int_equal(cylstab_journal_append(j, 1, r1, NULL), CYLSTAB_OK);
  cylstab_journal_free(j, 1);
  done(&t);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(crc32_should_give_the_standard_check_value),
      cmocka_unit_test(journal_should_round_trip_any_text),
      cmocka_unit_test(journal_should_not_overwrite_without_resume),
      cmocka_unit_test(journal_should_detect_damaged_lines),
      cmocka_unit_test(journal_should_check_what_records_hold),
      cmocka_unit_test(journal_should_be_locked_while_open),
      cmocka_unit_test(journal_should_refuse_another_run),
      cmocka_unit_test(journal_should_survive_a_full_disk),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
