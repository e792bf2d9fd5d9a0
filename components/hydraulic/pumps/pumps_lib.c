/* hoplite — the hydraulic pumps of the built-in library (one file per type). */
#include "library_tables.h"
#include "pumps_types.h"

const hl_type *const hl_hydraulic_pumps_types[] = {
    &hl_type_hydraulic_accumulator,
    &hl_type_hydraulic_fixed_pump,
    &hl_type_hydraulic_variable_pump,
    &hl_type_hydraulic_ls_pump,
    &hl_type_hydraulic_pressure_source_q,
    NULL,
};
