build-clang/src/core/floquet.o: src/core/floquet.c \
  src/core/periodic_impl.h include/cylstab/core/newton.h \
  include/cylstab/core/errors.h include/cylstab/core/periodic.h \
  include/cylstab/core/hopf.h include/cylstab/core/ode.h \
  include/cylstab/core/integrate.h

src/core/periodic_impl.h:

include/cylstab/core/newton.h:

include/cylstab/core/errors.h:

include/cylstab/core/periodic.h:

include/cylstab/core/hopf.h:

include/cylstab/core/ode.h:

include/cylstab/core/integrate.h:
