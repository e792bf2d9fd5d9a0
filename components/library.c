/* hoplite — registration of the built-in library. */
#include <hoplite/library.h>

#include "library_tables.h"

hl_status hl_library_register(hl_registry *r, hl_diag *d)
{
    static const hl_type *const *const domains[] = {
        hl_hydraulic_types,       hl_hydraulic_pumps_types,     hl_hydraulic_valves_types,
        hl_hydraulic_directional_types, hl_hydraulic_actuators_types, hl_mechanic_types,
        hl_signal_types};
    for (size_t i = 0; i < sizeof domains / sizeof domains[0]; i++) {
        hl_status s = hl_registry_add_all(r, domains[i], "built-in", d);
        if (s != HL_OK)
            return s;
    }
    return HL_OK;
}
