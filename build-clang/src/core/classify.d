build-clang/src/core/classify.o: src/core/classify.c \
  include/cylstab/core/classify.h include/cylstab/core/errors.h \
  src/core/hermite_impl.h

include/cylstab/core/classify.h:

include/cylstab/core/errors.h:

src/core/hermite_impl.h:
