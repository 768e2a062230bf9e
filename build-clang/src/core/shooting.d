build-clang/src/core/shooting.o: src/core/shooting.c \
  src/core/periodic_impl.h include/cylstab/core/newton.h \
  include/cylstab/core/errors.h include/cylstab/core/periodic.h \
  include/cylstab/core/hopf.h include/cylstab/core/ode.h \
  include/cylstab/core/integrate.h src/core/dense_impl.h

src/core/periodic_impl.h:

include/cylstab/core/newton.h:

include/cylstab/core/errors.h:

include/cylstab/core/periodic.h:

include/cylstab/core/hopf.h:

include/cylstab/core/ode.h:

include/cylstab/core/integrate.h:

src/core/dense_impl.h:
