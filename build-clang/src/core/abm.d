build-clang/src/core/abm.o: src/core/abm.c include/cylstab/core/abm.h \
  include/cylstab/core/errors.h include/cylstab/core/ode.h \
  include/cylstab/core/rk4.h

include/cylstab/core/abm.h:

include/cylstab/core/errors.h:

include/cylstab/core/ode.h:

include/cylstab/core/rk4.h:
