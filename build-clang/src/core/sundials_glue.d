build-clang/src/core/sundials_glue.o: src/core/sundials_glue.c \
  src/core/sundials_impl.h include/cylstab/core/errors.h

src/core/sundials_impl.h:

include/cylstab/core/errors.h:
