build-clang/src/core/rk4.o: src/core/rk4.c include/cylstab/core/rk4.h \
  include/cylstab/core/errors.h include/cylstab/core/ode.h

include/cylstab/core/rk4.h:

include/cylstab/core/errors.h:

include/cylstab/core/ode.h:
