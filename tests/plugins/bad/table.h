/* What the bad test plug-ins share: a minimal valid S type table (out = in), and the
 * registration of one type. */
#ifndef TESTS_PLUGINS_BAD_TABLE_H
#define TESTS_PLUGINS_BAD_TABLE_H

#include <hoplite/plugin.h>

static const hl_port_def copy_ports[] = {
    {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "the input"},
};

static inline hl_status copy_init(hl_comp *c)
{
    hl_out(c, 1, hl_in(c, 0));
    return HL_OK;
}

static inline hl_status copy_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, 1, hl_in(c, 0));
    return HL_OK;
}

/* An initialiser of an hl_type with copy_ports, copy_init and the given step function. */
#define COPY_TYPE(NAME, SUMMARY, STEP)                                                       \
    {                                                                                        \
        .name = NAME, .kind = HL_KIND_S, .summary = SUMMARY, .ports = copy_ports,            \
        .nports = HL_COUNT(copy_ports), .init = copy_init, .step = STEP,                     \
    }

/* The entry point of a plug-in registering the one type TYPE (a static hl_type). */
#define ONE_TYPE_PLUGIN(PLUGIN_NAME, TYPE)                                                   \
    static hl_status one_type_register(hl_registry *r, const char *origin, hl_diag *d)      \
    {                                                                                        \
        return hl_registry_add(r, &TYPE, origin, d);                                         \
    }                                                                                        \
    HL_PLUGIN_DEFINE(PLUGIN_NAME, one_type_register)

#endif
