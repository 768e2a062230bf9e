build-clang/src/cylinder/model.o: src/cylinder/model.c \
  include/cylstab/cylinder/model.h include/cylstab/core/ode.h \
  include/cylstab/cylinder/aero.h include/cylstab/cylinder/params.h \
  include/cylstab/core/errors.h include/cylstab/core/integrate.h

include/cylstab/cylinder/model.h:

include/cylstab/core/ode.h:

include/cylstab/cylinder/aero.h:

include/cylstab/cylinder/params.h:

include/cylstab/core/errors.h:

include/cylstab/core/integrate.h:
