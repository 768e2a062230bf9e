build-clang/src/core/continuation.o: src/core/continuation.c \
  include/cylstab/core/continuation.h include/cylstab/core/errors.h \
  include/cylstab/core/periodic.h include/cylstab/core/hopf.h \
  include/cylstab/core/ode.h include/cylstab/core/integrate.h

include/cylstab/core/continuation.h:

include/cylstab/core/errors.h:

include/cylstab/core/periodic.h:

include/cylstab/core/hopf.h:

include/cylstab/core/ode.h:

include/cylstab/core/integrate.h:
