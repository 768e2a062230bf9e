build-clang/src/core/newton.o: src/core/newton.c \
  include/cylstab/core/newton.h include/cylstab/core/errors.h \
  src/core/sundials_impl.h

include/cylstab/core/newton.h:

include/cylstab/core/errors.h:

src/core/sundials_impl.h:
