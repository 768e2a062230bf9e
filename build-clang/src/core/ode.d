build-clang/src/core/ode.o: src/core/ode.c include/cylstab/core/ode.h \
  include/cylstab/core/errors.h

include/cylstab/core/ode.h:

include/cylstab/core/errors.h:
