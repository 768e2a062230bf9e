/* cylstab.h — the whole public API of cylstab in one include.
 *
 *   #include <cylstab.h>
 *
 * Two layers (docs/library.md):
 *  - cylstab/core/: generic numerics for any ODE y' = f(t, y; p) given as a
 *    cylstab_ode (integrators, equilibria, linear stability, Hopf points
 *    and l1, periodic orbits by shooting with their Floquet multipliers,
 *    continuation of periodic branches, two-parameter curves of Hopf, fold,
 *    period-doubling and torus points, classification of time series);
 *    library libcylstab_core, pkg-config package cylstab_core;
 *  - cylstab/cylinder/: the suspended cylinder with stabilizer built on the
 *    core (aerodynamic tables, parameters, system (10), its equilibria,
 *    stability report and regime map); library libcylstab (core included),
 *    pkg-config package cylstab.
 * Every public header of both layers is included here (tests/tree.sh
 * checks that none is missing). */
#ifndef CYLSTAB_H
#define CYLSTAB_H

#include "cylstab/version.h"

#include "cylstab/core/abm.h"
#include "cylstab/core/classify.h"
#include "cylstab/core/continuation.h"
#include "cylstab/core/curve.h"
#include "cylstab/core/eqcont.h"
#include "cylstab/core/equilibria.h"
#include "cylstab/core/errors.h"
#include "cylstab/core/hopf.h"
#include "cylstab/core/integrate.h"
#include "cylstab/core/journal.h"
#include "cylstab/core/linalg.h"
#include "cylstab/core/newton.h"
#include "cylstab/core/ode.h"
#include "cylstab/core/periodic.h"
#include "cylstab/core/plugin.h"
#include "cylstab/core/rk4.h"
#include "cylstab/core/spectrum.h"

#include "cylstab/cylinder/aero.h"
#include "cylstab/cylinder/equilibria.h"
#include "cylstab/cylinder/fit.h"
#include "cylstab/cylinder/map.h"
#include "cylstab/cylinder/mapgrid.h"
#include "cylstab/cylinder/model.h"
#include "cylstab/cylinder/model_large.h"
#include "cylstab/cylinder/options.h"
#include "cylstab/cylinder/params.h"
#include "cylstab/cylinder/parmodel.h"
#include "cylstab/cylinder/rates.h"
#include "cylstab/cylinder/record.h"
#include "cylstab/cylinder/stability.h"

#endif
