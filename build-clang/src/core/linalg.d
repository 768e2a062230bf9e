build-clang/src/core/linalg.o: src/core/linalg.c \
  include/cylstab/core/linalg.h include/cylstab/core/errors.h

include/cylstab/core/linalg.h:

include/cylstab/core/errors.h:
