build-clang/src/cylinder/map.o: src/cylinder/map.c \
  include/cylstab/cylinder/map.h include/cylstab/core/classify.h \
  include/cylstab/core/errors.h include/cylstab/core/periodic.h \
  include/cylstab/core/hopf.h include/cylstab/core/ode.h \
  include/cylstab/core/integrate.h include/cylstab/cylinder/model.h \
  include/cylstab/cylinder/aero.h include/cylstab/cylinder/params.h \
  src/cylinder/../core/hermite_impl.h include/cylstab/core/abm.h \
  include/cylstab/core/rk4.h include/cylstab/cylinder/options.h \
  include/cylstab/core/continuation.h include/cylstab/core/equilibria.h

include/cylstab/cylinder/map.h:

include/cylstab/core/classify.h:

include/cylstab/core/errors.h:

include/cylstab/core/periodic.h:

include/cylstab/core/hopf.h:

include/cylstab/core/ode.h:

include/cylstab/core/integrate.h:

include/cylstab/cylinder/model.h:

include/cylstab/cylinder/aero.h:

include/cylstab/cylinder/params.h:

src/cylinder/../core/hermite_impl.h:

include/cylstab/core/abm.h:

include/cylstab/core/rk4.h:

include/cylstab/cylinder/options.h:

include/cylstab/core/continuation.h:

include/cylstab/core/equilibria.h:
