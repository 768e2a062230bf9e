/* cylstab/core/journal.h — an append-only journal of the completed items of
 * a long run (the rows of a map grid), so that a run interrupted by a
 * signal, a killed process or a full disk resumes where it stopped: the
 * items that are in the journal intact are not computed again, the others
 * are, and the final output is assembled from the journal.
 *
 * The file is text, one line per record, each line checked by itself:
 *
 *   cylstab-journal 1 CRC ITEMS FIELDS RUN      the header (first line)
 *   CRC INDEX FIELD1 ... FIELDk                 one completed item
 *
 * CRC is the CRC-32 of the rest of the line after "CRC " up to the newline,
 * in 8 lower-case hex digits: the CRC-32 of ISO-HDLC / ITU-T V.42 (the one
 * of zlib and PNG: reflected polynomial 0xEDB88320, initial value and final
 * XOR 0xFFFFFFFF), which detects every error burst of up to 32 bits in a
 * line. ITEMS is the number of items of the run, FIELDS the number of text
 * fields of every record, RUN the run's description (the caller's text,
 * e.g. its grid and parameters, one `key=value` per line), INDEX the item
 * (0 .. ITEMS-1). Fields are escaped so that a record is one line without
 * spaces: backslash as "\\", newline as "\n", space as "\s".
 *
 * Reading back (resume), a record counts when its line ends in a newline,
 * its CRC matches, its index is in range and written as written here (no
 * leading zero), it has FIELDS valid fields, and the caller's check (if
 * any) finds them the record of that item;
 * the first such record of an item wins (a later one is a duplicate and
 * ignored). Every other line is corrupt: it is reported, and its item, not
 * being in the journal, is computed again. A line cut short by a kill or a
 * full disk is such a line; the journal is then continued on a new line.
 * New records are only ever appended (one write(2) per record, O_APPEND);
 * nothing is rewritten. No fsync: the journal survives the death of the
 * process, not a power failure of the machine. */
#ifndef CYLSTAB_CORE_JOURNAL_H
#define CYLSTAB_CORE_JOURNAL_H

#include "cylstab/core/errors.h"

#include <stddef.h>
#include <stdint.h>

typedef struct cylstab_journal cylstab_journal;

/* The CRC-32 above of n bytes (crc = 0 to start; pass a previous result to
 * continue over more bytes). */
uint32_t cylstab_crc32(uint32_t crc, const void *data, size_t n);

/* Lines of a journal rejected on reading, for the caller to report. */
#define CYLSTAB_JOURNAL_REPORT_MAX 8
typedef struct cylstab_journal_scan {
  int existed;        /* 1: an existing journal was read */
  size_t n_records;   /* items found intact */
  size_t n_corrupt;   /* lines rejected */
  size_t n_duplicate; /* intact records of an item already found */
  size_t n_listed;    /* of the rejected lines, the first n_listed: */
  struct {
    size_t line;  /* 1-based line number */
    char why[96]; /* e.g. "checksum mismatch" */
  } bad[CYLSTAB_JOURNAL_REPORT_MAX];
  size_t n_dup_listed; /* of the duplicates, the first n_dup_listed: */
  struct {
    size_t line, item; /* the duplicate's line and its item */
    size_t first;      /* the line of the record used */
  } dup[CYLSTAB_JOURNAL_REPORT_MAX];
} cylstab_journal_scan;

/* A caller's check of what a record holds (a checksum says only that the
 * line is as it was written): 0 if fields (the journal's number of them)
 * are a record of item index, else nonzero with *why (a static string) set.
 * Called on reading every record, and again by cylstab_journal_get. */
typedef int (*cylstab_journal_check_fn)(size_t index, const char *const *fields,
                                        void *user, const char **why);

/* Open the journal at path for a run of `items` items with `fields` text
 * fields each, described by run (any text; compared on resume).
 *   resume = 0: a new journal; the file must not exist (CYLSTAB_ERR_INPUT
 *               if it does: it may hold an interrupted run).
 *   resume = 1: an existing journal is read (scan says what was found);
 *               one written for another run (another description, number
 *               of items or of fields) or whose header is damaged is refused
 *               with CYLSTAB_ERR_INPUT naming the first line of the
 *               description that differs; a missing file is created.
 * path NULL: an anonymous journal in a temporary file (removed when freed),
 * for a run that is not to be resumed. A journal at a path is locked (an
 * fcntl write lock on the whole file) while it is open: one open by
 * another process at the same time is refused with CYLSTAB_ERR_INPUT
 * naming the process that holds the lock. scan may be NULL. On success
 * *out is the journal (free with cylstab_journal_free); on failure *out is
 * NULL and the file is as it was. */
int cylstab_journal_open(const char *path, const char *run, size_t items,
                         size_t fields, int resume, cylstab_journal **out,
                         cylstab_journal_scan *scan, cylstab_diag *diag);

/* The same with the caller's check of every record read (check NULL: none;
 * user is passed to it and must outlive the journal). A record it rejects
 * is a damaged line: reported with its why, its item computed again. */
int cylstab_journal_open_checked(const char *path, const char *run,
                                 size_t items, size_t fields, int resume,
                                 cylstab_journal_check_fn check, void *user,
                                 cylstab_journal **out,
                                 cylstab_journal_scan *scan,
                                 cylstab_diag *diag);

/* 1 if item index is in the journal intact, 0 otherwise. */
int cylstab_journal_has(const cylstab_journal *j, size_t index);

/* Number of items in the journal. */
size_t cylstab_journal_count(const cylstab_journal *j);

/* Append the record of item index (fields: the journal's number of
 * NUL-terminated strings). An item already in the journal: CYLSTAB_OK,
 * nothing written. A failed write (disk full, ...): CYLSTAB_ERR_IO with the
 * reason; a record cut short by it is corrupt on reading, and the journal
 * takes no more records. Not thread-safe: one append at a time. */
int cylstab_journal_append(cylstab_journal *j, size_t index,
                           const char *const *fields, cylstab_diag *diag);

/* The fields of item index, read back from the file and checked again:
 * *block (free it) holds them, fields[0 .. k-1] point into it. Not in the
 * journal: CYLSTAB_ERR_INPUT; changed on disk since: CYLSTAB_ERR_IO. */
int cylstab_journal_get(const cylstab_journal *j, size_t index, char **block,
                        const char **fields, cylstab_diag *diag);

/* Close the journal; with remove_file, delete its file too (the run is
 * complete). Accepts NULL. */
void cylstab_journal_free(cylstab_journal *j, int remove_file);

#endif
