build-clang/src/core/errors.o: src/core/errors.c \
  include/cylstab/core/errors.h

include/cylstab/core/errors.h:
