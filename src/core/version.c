/* The library's own version (include/cylstab/version.h). */
#include "cylstab/version.h"

const char *cylstab_version(void) { return CYLSTAB_VERSION_STRING; }
