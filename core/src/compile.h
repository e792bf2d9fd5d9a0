/* hoplite — compiling a model definition: the context its stages share and the driver's
 * entry points (compile.c). Private to core/src.
 *
 * The stages (compile.c lists them in the order they run) each take the context and
 * return HL_OK, or HL_ERR_NOMEM (or another hard failure) to stop the build at once. A
 * problem in the model is reported to the model's diagnostics and noted in cc->first
 * (cc_note), so that one stage reports every problem it finds before the driver stops. */
#ifndef HOPLITE_COMPILE_H
#define HOPLITE_COMPILE_H

#include "model.h"
#include "units.h"

struct conn_ctx; /* the port endpoints and their union-find (nodes.h) */

typedef struct compile_ctx {
    hl_model *m;
    const hl_units *u;
    hl_status first; /* first error status */
    /* stack of parameters being evaluated, for cycle messages */
    const char *stack[64];
    int depth;
    struct conn_ctx *x; /* from the connections stage on */
} compile_ctx;

/* One stage of the build. */
typedef hl_status (*hl_stage_fn)(compile_ctx *cc);

/* Note s as the build's first error if it is one; returns s. */
static inline hl_status cc_note(compile_ctx *cc, hl_status s)
{
    if (s != HL_OK && cc->first == HL_OK)
        cc->first = s;
    return s;
}

/* Build m's instances, nodes, step lists and results buffers from its definition, and
 * initialise its components, with the run options opts (not NULL). On
 * failure every component whose init() ran has had its finish(), nothing compiled is
 * left, and the status says why (HL_ERR_NOMEM reported as such). */
hl_status hl_compile(hl_model *m, const hl_run_opts *opts);
/* Free everything hl_compile made and reset the run state (a model that was never
 * compiled, or was freed already, is left as it is). The thread pool must be gone. */
void hl_compile_free(hl_model *m);

#endif
