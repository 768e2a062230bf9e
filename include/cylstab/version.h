/* The version of cylstab: of the tool, the libraries and their headers.
 *
 * Semantic versioning: MAJOR changes when the public API or ABI changes
 * incompatibly (it is the soname: libcylstab.so.MAJOR), MINOR when
 * something is added compatibly, PATCH for fixes. This file is the only
 * source of the number: the Makefile reads it for the shared libraries'
 * names and the pkg-config files, and `cylstab --version` prints it.
 *
 * CYLSTAB_VERSION_* are the version of the headers a program was compiled
 * with; cylstab_version() that of the library it runs with (the two differ
 * when a program built against one release runs with another shared
 * library of the same MAJOR).
 *
 * 1.0.0 is the first version: the first with an installable public API
 * (these headers, libcylstab.so.1, the pkg-config files), which MAJOR 1
 * promises to keep; a 0.x would promise nothing to the programs built
 * against it. */
#ifndef CYLSTAB_VERSION_H
#define CYLSTAB_VERSION_H

#define CYLSTAB_VERSION_MAJOR 1
#define CYLSTAB_VERSION_MINOR 0
#define CYLSTAB_VERSION_PATCH 0

#define CYLSTAB_VERSION_STR_(x) #x
#define CYLSTAB_VERSION_STR(x) CYLSTAB_VERSION_STR_(x)
/* "MAJOR.MINOR.PATCH" */
#define CYLSTAB_VERSION_STRING                                                 \
  CYLSTAB_VERSION_STR(CYLSTAB_VERSION_MAJOR)                                   \
  "." CYLSTAB_VERSION_STR(CYLSTAB_VERSION_MINOR) "." CYLSTAB_VERSION_STR(      \
      CYLSTAB_VERSION_PATCH)

/* One number for comparisons: MAJOR * 10000 + MINOR * 100 + PATCH. */
#define CYLSTAB_VERSION_NUMBER                                                 \
  (CYLSTAB_VERSION_MAJOR * 10000 + CYLSTAB_VERSION_MINOR * 100 +               \
   CYLSTAB_VERSION_PATCH)

/* The version of the library linked in, "MAJOR.MINOR.PATCH" (a static
 * string, never NULL). */
const char *cylstab_version(void);

#endif
