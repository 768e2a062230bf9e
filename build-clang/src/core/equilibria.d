build-clang/src/core/equilibria.o: src/core/equilibria.c \
  include/cylstab/core/equilibria.h include/cylstab/core/errors.h \
  include/cylstab/core/ode.h include/cylstab/core/newton.h

include/cylstab/core/equilibria.h:

include/cylstab/core/errors.h:

include/cylstab/core/ode.h:

include/cylstab/core/newton.h:
