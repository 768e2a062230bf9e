build-clang/src/core/integrate.o: src/core/integrate.c \
  include/cylstab/core/integrate.h include/cylstab/core/errors.h \
  include/cylstab/core/ode.h src/core/sundials_impl.h

include/cylstab/core/integrate.h:

include/cylstab/core/errors.h:

include/cylstab/core/ode.h:

src/core/sundials_impl.h:
