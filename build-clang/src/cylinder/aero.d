build-clang/src/cylinder/aero.o: src/cylinder/aero.c \
  include/cylstab/cylinder/aero.h include/cylstab/core/errors.h

include/cylstab/cylinder/aero.h:

include/cylstab/core/errors.h:
