/* hoplite — the hydraulic directional of the built-in library (one file per type). */
#include "library_tables.h"

#include "directional_types.h"

const hl_type *const hl_hydraulic_directional_types[] = {
    &hl_type_hydraulic_valve_43,
    &hl_type_hydraulic_valve_43_ls,
    &hl_type_hydraulic_valve_22,
    &hl_type_hydraulic_valve_32,
    &hl_type_hydraulic_valve_42,
    NULL,
};
