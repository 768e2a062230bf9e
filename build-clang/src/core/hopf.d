build-clang/src/core/hopf.o: src/core/hopf.c include/cylstab/core/hopf.h \
  include/cylstab/core/errors.h include/cylstab/core/ode.h \
  src/core/dense_impl.h include/cylstab/core/equilibria.h \
  include/cylstab/core/linalg.h

include/cylstab/core/hopf.h:

include/cylstab/core/errors.h:

include/cylstab/core/ode.h:

src/core/dense_impl.h:

include/cylstab/core/equilibria.h:

include/cylstab/core/linalg.h:
