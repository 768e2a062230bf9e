/* libinih's whole-line reader (ini_impl.h). */
#include "ini_impl.h"

#include "cylstab/core/errors.h"

static char *refuse_read(cylstab_ini_lines *rd, const char *fmt, size_t v,
                         const char *what) {
  rd->read_status = CYLSTAB_ERR_INPUT;
  rd->read_line = rd->line;
  snprintf(rd->read_msg, sizeof rd->read_msg, fmt, v, what);
  return NULL; /* ends the parse */
}

char *cylstab_ini_lines_read(char *str, int num, void *stream) {
  cylstab_ini_lines *rd = stream;
  if (rd->read_status != CYLSTAB_OK || num < 4)
    return NULL;
  size_t cap = (size_t)num - 2, len = 0; /* room for '\n' and NUL */
  int c, first = 0, comment = 0, any = 0;
  while ((c = getc(rd->f)) != EOF) {
    any = 1;
    if (++rd->bytes > rd->max_bytes) {
      rd->line++;
      return refuse_read(rd,
                         "the file is longer than %zu bytes (%s is a few "
                         "kB)",
                         rd->max_bytes, rd->what);
    }
    if (c == '\n')
      break;
    if (c == '\r') { /* CR LF or a CR alone ends the line, as LF */
      int d = getc(rd->f);
      if (d == '\n')
        rd->bytes++;
      else if (d != EOF)
        ungetc(d, rd->f);
      break;
    }
    if (c == '\0') {
      rd->line++;
      return refuse_read(rd, "a NUL byte (at byte %zu): not a text file%s",
                         rd->bytes, "");
    }
    if (!first && c != ' ' && c != '\t') {
      first = 1;
      comment = c == '#' || c == ';';
    }
    if (len < cap)
      str[len++] = (char)c;
    else if (!comment) {
      rd->line++;
      return refuse_read(rd,
                         "line longer than %zu bytes (the INI reader's "
                         "limit; split the value or shorten the comment)%s",
                         cap, "");
    }
  }
  if (!any)
    return NULL; /* end of file (or a read error: ferror says) */
  rd->line++;
  str[len++] = '\n';
  str[len] = '\0';
  return str;
}
