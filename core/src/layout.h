/* hoplite — the layout stages of the build (layout.c): each component's ports and state,
 * the binding of its input parameters, and the arena its hot data is compacted into for
 * stepping. Private to core/src. */
#ifndef HOPLITE_LAYOUT_H
#define HOPLITE_LAYOUT_H

#include "compile.h"

/* The ports of a component instance: the type's declared ports 0 .. nports-1, then one
 * virtual signal input per input parameter (HL_PAR_INPUT), nports .. nports_all-1. */
static inline int port_domain(const hl_comp *c, int port)
{
    if (port < c->type->nports)
        return (int)c->type->ports[port].domain;
    return HL_DOMAIN_SIGNAL;
}

static inline unsigned port_flags(const hl_comp *c, int port)
{
    if (port < c->type->nports)
        return c->type->ports[port].flags;
    return HL_PORT_OPTIONAL; /* virtual input of an input parameter */
}

static inline hl_dir port_dir(const hl_comp *c, int port)
{
    if (port < c->type->nports)
        return c->type->ports[port].dir;
    return HL_DIR_IN;
}

static inline const char *port_name(const hl_comp *c, int port)
{
    if (port < c->type->nports)
        return c->type->ports[port].name;
    int k = c->priv->input_param[port];
    return c->type->params[k].name;
}

/* Stage: every component's port tables (declared and virtual inputs) and its zeroed state. */
hl_status hl_stage_ports(compile_ctx *cc);
/* Stage: pin[] of input parameters: the connected signal, else the parameter itself. */
hl_status hl_stage_inputs(compile_ctx *cc);
/* Stage: the components' hot data compacted into one arena in stepping order. */
hl_status hl_stage_compact(compile_ctx *cc);

#endif
