/* hoplite — the order stage of the build (order.c): the S, C and Q groups of every system,
 * the S group sorted by its signal dependencies, and the latches of same-group signals.
 * Private to core/src. */
#ifndef HOPLITE_ORDER_H
#define HOPLITE_ORDER_H

#include "compile.h"

/* Stage: S, C, Q lists per system; S sorted (stable, load order; leftovers are an
 * algebraic loop, named); C and Q by type; same-group signal edges get latches. */
hl_status hl_stage_order(compile_ctx *cc);

#endif
