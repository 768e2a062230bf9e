build-clang/src/cli/cmd_classify.o: src/cli/cmd_classify.c src/cli/cli.h \
  include/cylstab/core/errors.h include/cylstab/cylinder/model.h \
  include/cylstab/core/ode.h include/cylstab/cylinder/aero.h \
  include/cylstab/cylinder/params.h include/cylstab/core/integrate.h \
  include/cylstab/cylinder/options.h include/cylstab/core/classify.h \
  include/cylstab/core/continuation.h include/cylstab/core/periodic.h \
  include/cylstab/core/hopf.h include/cylstab/core/equilibria.h \
  src/cli/verbs.h

src/cli/cli.h:

include/cylstab/core/errors.h:

include/cylstab/cylinder/model.h:

include/cylstab/core/ode.h:

include/cylstab/cylinder/aero.h:

include/cylstab/cylinder/params.h:

include/cylstab/core/integrate.h:

include/cylstab/cylinder/options.h:

include/cylstab/core/classify.h:

include/cylstab/core/continuation.h:

include/cylstab/core/periodic.h:

include/cylstab/core/hopf.h:

include/cylstab/core/equilibria.h:

src/cli/verbs.h:
