build-clang/src/cylinder/equilibria.o: src/cylinder/equilibria.c \
  include/cylstab/cylinder/equilibria.h \
  include/cylstab/core/equilibria.h include/cylstab/core/errors.h \
  include/cylstab/core/ode.h include/cylstab/cylinder/model.h \
  include/cylstab/cylinder/aero.h include/cylstab/cylinder/params.h \
  include/cylstab/core/integrate.h

include/cylstab/cylinder/equilibria.h:

include/cylstab/core/equilibria.h:

include/cylstab/core/errors.h:

include/cylstab/core/ode.h:

include/cylstab/cylinder/model.h:

include/cylstab/cylinder/aero.h:

include/cylstab/cylinder/params.h:

include/cylstab/core/integrate.h:
