/* The append-only journal of completed items; see journal.h for the file
 * format. POSIX file I/O (open, write, pread): one write(2) per record on
 * an O_APPEND descriptor, so that records of one process never interleave,
 * and reads by offset for the final assembly. */
#include "cylstab/core/journal.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#define MAGIC "cylstab-journal 1 "

/* CRC-32 four bits at a time: NIBBLE[i] is the remainder of the nibble i
 * (the reflected polynomial 0xEDB88320 applied four times to i). */
static const uint32_t NIBBLE[16] = {
    0x00000000u, 0x1db71064u, 0x3b6e20c8u, 0x26d930acu,
    0x76dc4190u, 0x6b6b51f4u, 0x4db26158u, 0x5005713cu,
    0xedb88320u, 0xf00f9344u, 0xd6d6a3e8u, 0xcb61b38cu,
    0x9b64c2b0u, 0x86d3d2d4u, 0xa00ae278u, 0xbdbdf21cu};

uint32_t cylstab_crc32(uint32_t crc, const void *data, size_t n) {
  const unsigned char *p = data;
  crc = ~crc;
  for (size_t i = 0; i < n; i++) {
    crc ^= p[i];
    crc = (crc >> 4) ^ NIBBLE[crc & 0xfu];
    crc = (crc >> 4) ^ NIBBLE[crc & 0xfu];
  }
  return ~crc;
}

struct cylstab_journal {
  int fd;
  char *path; /* NULL: anonymous (already unlinked) */
  size_t items, fields;
  cylstab_journal_check_fn check; /* the caller's check of a record, or NULL */
  void *check_user;
  off_t *offset; /* per item: start of its record, -1 if none */
  size_t *length;
  size_t count;
  off_t end;  /* bytes in the file */
  int broken; /* a write failed part-way: no more records */
};

/* ---- escaping ---- */

static size_t escaped_len(const char *s) {
  size_t n = 0;
  for (; *s != '\0'; s++)
    n += (*s == '\\' || *s == '\n' || *s == ' ') ? 2 : 1;
  return n;
}

static char *escape_into(char *out, const char *s) {
  for (; *s != '\0'; s++) {
    if (*s == '\\' || *s == '\n' || *s == ' ') {
      *out++ = '\\';
      *out++ = *s == '\\' ? '\\' : *s == '\n' ? 'n' : 's';
    } else
      *out++ = *s;
  }
  return out;
}

/* Decode s[0 .. n-1] into out (NUL-terminated, at most n + 1 bytes);
 * -1 on a bad escape or a raw space/newline. */
static int unescape(const char *s, size_t n, char *out) {
  size_t k = 0;
  for (size_t i = 0; i < n; i++) {
    char c = s[i];
    if (c == ' ' || c == '\n')
      return -1;
    if (c == '\\') {
      if (++i >= n)
        return -1;
      c = s[i] == '\\' ? '\\' : s[i] == 'n' ? '\n' : s[i] == 's' ? ' ' : 0;
      if (c == 0)
        return -1;
    }
    out[k++] = c;
  }
  out[k] = '\0';
  return 0;
}

/* ---- lines ---- */

static int hex8(const char *s, uint32_t *out) {
  uint32_t v = 0;
  for (int i = 0; i < 8; i++) {
    char c = s[i];
    int d = c >= '0' && c <= '9'   ? c - '0'
            : c >= 'a' && c <= 'f' ? c - 'a' + 10
                                   : -1;
    if (d < 0)
      return -1;
    v = (v << 4) | (uint32_t)d;
  }
  *out = v;
  return 0;
}

/* A line "CRC BODY\n" (len bytes, newline included) whose CRC matches:
 * *body and *body_len (without the newline). -1 with why otherwise. */
static int checked_body(const char *line, size_t len, const char **body,
                        size_t *body_len, const char **why) {
  uint32_t crc;
  if (len == 0 || line[len - 1] != '\n') {
    *why = "line cut short (no newline)";
    return -1;
  }
  if (len < 10 || line[8] != ' ' || hex8(line, &crc) != 0) {
    *why = "no checksum";
    return -1;
  }
  *body = line + 9;
  *body_len = len - 10;
  if (cylstab_crc32(0, *body, *body_len) != crc) {
    *why = "checksum mismatch";
    return -1;
  }
  return 0;
}

/* A decimal number of at most 19 digits ending at a space or the end,
 * written as the journal writes it (%zu): no leading zero but in "0", so
 * that one number has one spelling ("035" is not item 35). */
static int parse_count(const char *s, size_t n, size_t *used, size_t *out) {
  size_t i = 0, v = 0;
  while (i < n && s[i] >= '0' && s[i] <= '9' && i < 19)
    v = v * 10 + (size_t)(s[i++] - '0');
  if (i == 0 || (i < n && s[i] != ' ') || (i > 1 && s[0] == '0'))
    return -1;
  *used = i;
  *out = v;
  return 0;
}

/* Split the fields of a record body after its index into out (a buffer of
 * at least n + 1 bytes per field), fields pointers into it. */
static int split_fields(const char *s, size_t n, size_t k, char *out,
                        const char **fields) {
  size_t start = 0, f = 0;
  for (size_t i = 0; i <= n; i++) {
    if (i < n && s[i] != ' ')
      continue;
    if (f >= k)
      return -1;
    if (unescape(s + start, i - start, out) != 0)
      return -1;
    fields[f++] = out;
    out += i - start + 1;
    start = i + 1;
  }
  return f == k ? 0 : -1;
}

/* Check a record line; *index on success. */
static int check_record(const cylstab_journal *j, const char *line, size_t len,
                        size_t *index, char *scratch, const char **fields,
                        const char **why) {
  const char *body;
  size_t n, used;
  if (checked_body(line, len, &body, &n, why) != 0)
    return -1;
  if (n > 1 && body[0] == '0' && body[1] >= '0' && body[1] <= '9') {
    *why = "an item index with a leading zero";
    return -1;
  }
  if (parse_count(body, n, &used, index) != 0 || used >= n) {
    *why = "no item index";
    return -1;
  }
  if (*index >= j->items) {
    *why = "item index out of range";
    return -1;
  }
  if (split_fields(body + used + 1, n - used - 1, j->fields, scratch, fields) !=
      0) {
    *why = "bad fields";
    return -1;
  }
  /* a valid checksum says the line is as written, not that it is the
   * record of its item: the caller's check of what a record holds */
  if (j->check != NULL && j->check(*index, fields, j->check_user, why) != 0)
    return -1;
  return 0;
}

/* ---- the header ---- */

/* "ITEMS FIELDS RUN" with RUN escaped. */
static char *header_body(size_t items, size_t fields, const char *run,
                         size_t *len) {
  size_t cap = escaped_len(run) + 48;
  char *b = malloc(cap);
  if (b == NULL)
    return NULL;
  int k = snprintf(b, cap, "%zu %zu ", items, fields);
  char *e = escape_into(b + k, run);
  *e = '\0';
  *len = (size_t)(e - b);
  return b;
}

/* The first line of a (run description) that differs from b, into buf. */
static void first_difference(const char *a, const char *b, char *buf,
                             size_t len) {
  while (*a != '\0' || *b != '\0') {
    size_t na = strcspn(a, "\n"), nb = strcspn(b, "\n");
    if (na != nb || strncmp(a, b, na) != 0) {
      snprintf(buf, len, "'%.*s' there, '%.*s' here", (int)(na > 80 ? 80 : na),
               a, (int)(nb > 80 ? 80 : nb), b);
      return;
    }
    a += na + (a[na] == '\n');
    b += nb + (b[nb] == '\n');
  }
  snprintf(buf, len, "the numbers of items or fields");
}

static int write_all(cylstab_journal *j, const char *buf, size_t len,
                     cylstab_diag *diag) {
  size_t done = 0;
  while (done < len) {
    ssize_t w = write(j->fd, buf + done, len - done);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0) {
      int e = w < 0 ? errno : ENOSPC;
      if (done > 0)
        j->broken = 1;
      j->end += (off_t)done;
      return cylstab_diag_set(diag, CYLSTAB_ERR_IO, "journal", e,
                              "journal %.200s: writing failed: %s",
                              j->path != NULL ? j->path : "(temporary)",
                              strerror(e));
    }
    done += (size_t)w;
  }
  j->end += (off_t)len;
  return CYLSTAB_OK;
}

static int write_header(cylstab_journal *j, const char *run,
                        cylstab_diag *diag) {
  size_t n;
  char *body = header_body(j->items, j->fields, run, &n);
  char *line = body != NULL ? malloc(n + 32) : NULL;
  if (line == NULL) {
    free(body);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "journal", 0,
                            "out of memory");
  }
  int k =
      snprintf(line, n + 32, MAGIC "%08" PRIx32 " ", cylstab_crc32(0, body, n));
  memcpy(line + k, body, n);
  line[(size_t)k + n] = '\n';
  int st = write_all(j, line, (size_t)k + n + 1, diag);
  free(line);
  free(body);
  return st;
}

/* Read the header line; CYLSTAB_ERR_INPUT when damaged or another run's. */
static int check_header(const cylstab_journal *j, const char *line, size_t len,
                        const char *run, cylstab_diag *diag) {
  const char *path = j->path;
  size_t m = strlen(MAGIC);
  const char *body, *why = "";
  size_t n;
  if (len < m || strncmp(line, MAGIC, m) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", 0,
                            "%.200s is not a cylstab journal (no header)",
                            path);
  if (checked_body(line + m, len - m, &body, &n, &why) != 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", 0,
                            "%.200s: the header line is damaged (%s); remove "
                            "the journal to start again",
                            path, why);
  size_t want_n;
  char *want = header_body(j->items, j->fields, run, &want_n);
  if (want == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "journal", 0,
                            "out of memory");
  int same = want_n == n && memcmp(want, body, n) == 0;
  free(want);
  if (same)
    return CYLSTAB_OK;
  /* name the first line of the description that differs */
  char *stored = malloc(n + 1), msg[200];
  size_t used1, used2, items, fields;
  if (stored != NULL && parse_count(body, n, &used1, &items) == 0 &&
      used1 < n &&
      parse_count(body + used1 + 1, n - used1 - 1, &used2, &fields) == 0 &&
      used1 + used2 + 2 <= n &&
      unescape(body + used1 + used2 + 2, n - used1 - used2 - 2, stored) == 0)
    first_difference(stored, run, msg, sizeof msg);
  else
    snprintf(msg, sizeof msg, "an unreadable description");
  free(stored);
  return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", 0,
                          "%.200s was written by another run (%s); remove it "
                          "to start again",
                          path, msg);
}

static void note_bad(cylstab_journal_scan *scan, size_t line, const char *why) {
  scan->n_corrupt++;
  if (scan->n_listed < CYLSTAB_JOURNAL_REPORT_MAX) {
    scan->bad[scan->n_listed].line = line;
    snprintf(scan->bad[scan->n_listed].why,
             sizeof scan->bad[scan->n_listed].why, "%s", why);
    scan->n_listed++;
  }
}

/* What an existing journal needs written once it is locked again. */
enum { PENDING_NONE, PENDING_HEADER, PENDING_NEWLINE };

/* Read an existing journal: header, then every record; *pending says what
 * to write (nothing is written here: the read releases the lock). */
static int scan_file(cylstab_journal *j, const char *run,
                     cylstab_journal_scan *scan, int *pending,
                     cylstab_diag *diag) {
  *pending = PENDING_NONE;
  int fd2 = dup(j->fd);
  FILE *f = fd2 >= 0 ? fdopen(fd2, "r") : NULL;
  if (f == NULL) {
    if (fd2 >= 0)
      close(fd2);
    return cylstab_diag_set(diag, CYLSTAB_ERR_IO, "journal", errno,
                            "journal %.200s: cannot read it", j->path);
  }
  char *line = NULL, *scratch = NULL;
  size_t cap = 0, scratch_cap = 0, line_no = 0;
  const char **fields = malloc(j->fields * sizeof *fields);
  off_t off = 0;
  int st = fields != NULL ? CYLSTAB_OK
                          : cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "journal",
                                             0, "out of memory");
  ssize_t got;
  int last_nl = 1;
  size_t *first_line = calloc(j->items, sizeof *first_line);
  if (first_line == NULL && st == CYLSTAB_OK)
    st = cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "journal", 0,
                          "out of memory");
  while (st == CYLSTAB_OK && (got = getline(&line, &cap, f)) > 0) {
    size_t len = (size_t)got;
    line_no++;
    last_nl = line[len - 1] == '\n';
    if (line_no == 1) {
      st = check_header(j, line, len, run, diag);
    } else {
      if (scratch_cap < len + j->fields + 1) {
        free(scratch);
        scratch_cap = len + j->fields + 1;
        scratch = malloc(scratch_cap);
        if (scratch == NULL) {
          st = cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "journal", 0,
                                "out of memory");
          break;
        }
      }
      size_t index;
      const char *why = "";
      if (memchr(line, '\0', len) != NULL)
        note_bad(scan, line_no, "NUL byte");
      else if (check_record(j, line, len, &index, scratch, fields, &why) != 0)
        note_bad(scan, line_no, why);
      else if (j->offset[index] >= 0) {
        if (scan->n_dup_listed < CYLSTAB_JOURNAL_REPORT_MAX) {
          scan->dup[scan->n_dup_listed].line = line_no;
          scan->dup[scan->n_dup_listed].item = index;
          scan->dup[scan->n_dup_listed].first = first_line[index];
          scan->n_dup_listed++;
        }
        scan->n_duplicate++;
      } else {
        j->offset[index] = off;
        j->length[index] = len;
        first_line[index] = line_no;
        j->count++;
        scan->n_records++;
      }
    }
    off += (off_t)len;
  }
  if (st == CYLSTAB_OK && ferror(f))
    st = cylstab_diag_set(diag, CYLSTAB_ERR_IO, "journal", errno,
                          "journal %.200s: reading failed", j->path);
  free(line);
  free(scratch);
  free(fields);
  free(first_line);
  fclose(f); /* releases this process's fcntl lock: taken again after */
  if (st != CYLSTAB_OK)
    return st;
  j->end = off;
  if (line_no == 0) /* empty: killed before its header; start it */
    *pending = PENDING_HEADER;
  else if (!last_nl) /* continue a line cut short on a line of its own */
    *pending = PENDING_NEWLINE;
  return CYLSTAB_OK;
}

/* An fcntl lock on the whole journal, held while it is open: a second run
 * resuming the same journal at the same time is refused naming the
 * process that holds it (both would compute every missing row, and each
 * would find the other's records where it expected its own). Released
 * when the process closes any descriptor of the file, or ends. */
static int lock_file(const cylstab_journal *j, cylstab_diag *diag) {
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (fcntl(j->fd, F_SETLK, &fl) == 0)
    return CYLSTAB_OK;
  int e = errno;
  if (e != EACCES && e != EAGAIN)
    return cylstab_diag_set(diag, CYLSTAB_ERR_IO, "journal", e,
                            "journal %.200s: cannot lock it: %s", j->path,
                            strerror(e));
  struct flock who;
  memset(&who, 0, sizeof who);
  who.l_type = F_WRLCK;
  who.l_whence = SEEK_SET;
  if (fcntl(j->fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK &&
      who.l_pid > 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", e,
                            "journal %.200s is in use by another run "
                            "(process %ld holds its lock): let it finish, or "
                            "stop it and resume then",
                            j->path, (long)who.l_pid);
  return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", e,
                          "journal %.200s is in use by another run (another "
                          "process holds its lock): let it finish, or stop "
                          "it and resume then",
                          j->path);
}

int cylstab_journal_open(const char *path, const char *run, size_t items,
                         size_t fields, int resume, cylstab_journal **out,
                         cylstab_journal_scan *scan, cylstab_diag *diag) {
  return cylstab_journal_open_checked(path, run, items, fields, resume, NULL,
                                      NULL, out, scan, diag);
}

int cylstab_journal_open_checked(const char *path, const char *run,
                                 size_t items, size_t fields, int resume,
                                 cylstab_journal_check_fn check, void *user,
                                 cylstab_journal **out,
                                 cylstab_journal_scan *scan,
                                 cylstab_diag *diag) {
  *out = NULL;
  cylstab_journal_scan local;
  if (scan == NULL)
    scan = &local;
  memset(scan, 0, sizeof *scan);
  if (items == 0 || fields == 0 || run == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", 0,
                            "a journal needs items, fields and a description");
  cylstab_journal *j = calloc(1, sizeof *j);
  if (j == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "journal", 0,
                            "out of memory");
  j->fd = -1;
  j->items = items;
  j->fields = fields;
  j->check = check;
  j->check_user = user;
  j->offset = malloc(items * sizeof *j->offset);
  j->length = calloc(items, sizeof *j->length);
  if (path != NULL)
    j->path = strdup(path);
  if (j->offset == NULL || j->length == NULL || (path != NULL && !j->path)) {
    cylstab_journal_free(j, 0);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "journal", 0,
                            "out of memory");
  }
  for (size_t i = 0; i < items; i++)
    j->offset[i] = -1;
  int st = CYLSTAB_OK, created = 0;
  if (path == NULL) {
    const char *dir = getenv("TMPDIR");
    char tmpl[512];
    snprintf(tmpl, sizeof tmpl, "%s/cylstab-journal.XXXXXX",
             dir != NULL && *dir != '\0' ? dir : "/tmp");
    j->fd = mkstemp(tmpl);
    if (j->fd >= 0)
      unlink(tmpl);
    created = 1;
  } else {
    j->fd = open(path, O_RDWR | O_APPEND | O_CREAT | O_EXCL, 0644);
    if (j->fd >= 0)
      created = 1;
    else if (errno == EEXIST && resume)
      j->fd = open(path, O_RDWR | O_APPEND);
    else if (errno == EEXIST) {
      cylstab_journal_free(j, 0);
      return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", EEXIST,
                              "journal %.200s already exists (an interrupted "
                              "run: resume it or remove it)",
                              path);
    }
  }
  if (j->fd < 0) {
    int e = errno;
    cylstab_journal_free(j, 0);
    return cylstab_diag_set(diag, CYLSTAB_ERR_IO, "journal", e,
                            "journal %.200s: cannot open it: %s",
                            path != NULL ? path : "(temporary)", strerror(e));
  }
  struct stat sb;
  if (fstat(j->fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
    cylstab_journal_free(j, 0);
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", 0,
                            "journal %.200s is not a regular file", path);
  }
  int locked_out = 0; /* another process holds the lock: not ours to remove */
  if (path != NULL && (st = lock_file(j, diag)) != CYLSTAB_OK)
    locked_out = 1;
  if (st == CYLSTAB_OK && created)
    st = write_header(j, run, diag);
  else if (st == CYLSTAB_OK) {
    scan->existed = 1;
    int pending;
    st = scan_file(j, run, scan, &pending, diag);
    if (st == CYLSTAB_OK) /* the read closed a descriptor of it */
      locked_out = (st = lock_file(j, diag)) != CYLSTAB_OK;
    if (st == CYLSTAB_OK && pending == PENDING_HEADER)
      st = write_header(j, run, diag);
    else if (st == CYLSTAB_OK && pending == PENDING_NEWLINE)
      st = write_all(j, "\n", 1, diag);
  }
  if (st != CYLSTAB_OK) {
    /* a journal created here goes again; an existing one stays as it was */
    cylstab_journal_free(j, created && !locked_out);
    return st;
  }
  *out = j;
  return CYLSTAB_OK;
}

int cylstab_journal_has(const cylstab_journal *j, size_t index) {
  return j != NULL && index < j->items && j->offset[index] >= 0;
}

size_t cylstab_journal_count(const cylstab_journal *j) {
  return j != NULL ? j->count : 0;
}

int cylstab_journal_append(cylstab_journal *j, size_t index,
                           const char *const *fields, cylstab_diag *diag) {
  if (index >= j->items)
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", 0,
                            "item %zu out of range (%zu items)", index,
                            j->items);
  if (j->offset[index] >= 0)
    return CYLSTAB_OK;
  if (j->broken)
    return cylstab_diag_set(diag, CYLSTAB_ERR_IO, "journal", 0,
                            "journal %.200s: an earlier write failed",
                            j->path != NULL ? j->path : "(temporary)");
  size_t cap = 32;
  for (size_t f = 0; f < j->fields; f++)
    cap += escaped_len(fields[f]) + 1;
  char *line = malloc(cap);
  if (line == NULL)
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "journal", 0,
                            "out of memory");
  char *body = line + 9;
  char *e = body + snprintf(body, cap - 9, "%zu", index);
  for (size_t f = 0; f < j->fields; f++) {
    *e++ = ' ';
    e = escape_into(e, fields[f]);
  }
  size_t n = (size_t)(e - body);
  char crc[10];
  snprintf(crc, sizeof crc, "%08" PRIx32 " ", cylstab_crc32(0, body, n));
  memcpy(line, crc, 9);
  *e++ = '\n';
  off_t at = j->end;
  size_t len = (size_t)(e - line);
  int st = write_all(j, line, len, diag);
  free(line);
  if (st != CYLSTAB_OK)
    return st;
  j->offset[index] = at;
  j->length[index] = len;
  j->count++;
  return CYLSTAB_OK;
}

int cylstab_journal_get(const cylstab_journal *j, size_t index, char **block,
                        const char **fields, cylstab_diag *diag) {
  *block = NULL;
  if (!cylstab_journal_has(j, index))
    return cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "journal", 0,
                            "item %zu is not in the journal", index);
  size_t len = j->length[index];
  char *line = malloc(len);
  char *out = malloc(len + j->fields + 1);
  if (line == NULL || out == NULL) {
    free(line);
    free(out);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "journal", 0,
                            "out of memory");
  }
  size_t done = 0;
  while (done < len) {
    ssize_t r =
        pread(j->fd, line + done, len - done, j->offset[index] + (off_t)done);
    if (r < 0 && errno == EINTR)
      continue;
    if (r <= 0)
      break;
    done += (size_t)r;
  }
  size_t got;
  const char *why = "short read";
  int ok = done == len &&
           check_record(j, line, len, &got, out, fields, &why) == 0 &&
           got == index;
  free(line);
  if (!ok) {
    free(out);
    return cylstab_diag_set(diag, CYLSTAB_ERR_IO, "journal", 0,
                            "journal %.200s: the record of item %zu changed "
                            "on disk (%s)",
                            j->path != NULL ? j->path : "(temporary)", index,
                            why);
  }
  *block = out;
  return CYLSTAB_OK;
}

void cylstab_journal_free(cylstab_journal *j, int remove_file) {
  if (j == NULL)
    return;
  if (j->fd >= 0)
    close(j->fd);
  if (remove_file && j->path != NULL)
    unlink(j->path);
  free(j->path);
  free(j->offset);
  free(j->length);
  free(j);
}
