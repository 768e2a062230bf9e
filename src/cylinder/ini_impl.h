/* ini_impl.h — libinih's reader for the cylinder's INI files (the
 * parameter file, params.c, and the calibration target, fit_target.c):
 * whole lines, the file's line numbers, and refusals with the line.
 * Private to src/cylinder. */
#ifndef CYLSTAB_CYLINDER_INI_IMPL_H
#define CYLSTAB_CYLINDER_INI_IMPL_H

#include <stddef.h>
#include <stdio.h>

typedef struct cylstab_ini_lines {
  FILE *f;
  size_t max_bytes; /* longest file read */
  const char *what; /* for the message past max_bytes: "a parameter file" */
  int line;         /* lines read so far (the line being handled) */
  size_t bytes;     /* read so far */
  int read_status;  /* the reader's own refusal (CYLSTAB_ERR_INPUT), its line */
  int read_line;
  char read_msg[120];
} cylstab_ini_lines;

/* libinih's reader (ini_parse_stream's reader, stream = a
 * cylstab_ini_lines *): one whole line per call, ended by LF, CR LF or a
 * CR alone (a file saved with old Mac line ends is lines, not one line;
 * libinih itself ends lines at LF only) (its buffer, num bytes,
 * must hold the line, its newline and a NUL), so that libinih never sees a
 * line cut in two (it would read the tail of a long comment as a live key)
 * and the line count is the file's. A comment line too long for the buffer
 * is handed over cut (it is a comment either way); any other line that
 * long, a NUL byte (fgets would end the value there), and a file past
 * max_bytes are refused with the line's number (read_status, read_line,
 * read_msg), which ends the parse. */
char *cylstab_ini_lines_read(char *str, int num, void *stream);

#endif
