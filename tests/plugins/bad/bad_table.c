/* A plug-in with one good type and then one the registry refuses (no step function, a
 * parameter default outside its range): the loader must remove the good one again. */
#include "table.h"

static const hl_param_def broken_params[] = {
    {"gain", "", 5.0, 0.0, 1.0, 0, "default outside [0, 1]", NULL},
};

static const hl_type good_type =
    COPY_TYPE("badtable.good", "a valid type registered before the broken one", copy_step);

static const hl_type broken_type = {
    .name = "badtable.broken",
    .kind = HL_KIND_S,
    .summary = "no step function",
    .ports = copy_ports,
    .nports = HL_COUNT(copy_ports),
    .params = broken_params,
    .nparams = HL_COUNT(broken_params),
    .init = copy_init,
    .step = NULL,
};

static const hl_type *const types[] = {&good_type, &broken_type, NULL};

static hl_status bad_register(hl_registry *r, const char *origin, hl_diag *d)
{
    return hl_registry_add_all(r, types, origin, d);
}

HL_PLUGIN_DEFINE("bad-table", bad_register)
