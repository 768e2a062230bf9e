/* Private to the cylinder layer: the verdict text of the stability query
 * (verdict.c), called by cylstab_stability_query_run (stability.c). */
#ifndef CYLSTAB_VERDICT_IMPL_H
#define CYLSTAB_VERDICT_IMPL_H

#include "cylstab/cylinder/stability.h"

/* Fill q->verdict from the rest of q. */
void cylstab_stability_build_verdict(cylstab_stability_query *q);

#endif
