/* hoplite — the hydraulic actuators of the built-in library (one file per type). */
#include "library_tables.h"
#include "actuators_types.h"

const hl_type *const hl_hydraulic_actuators_types[] = {
    &hl_type_hydraulic_cylinder,
    &hl_type_hydraulic_cylinder_single,
    &hl_type_hydraulic_cylinder_q,
    &hl_type_hydraulic_piston_mload,
    &hl_type_hydraulic_line,
    &hl_type_hydraulic_hose,
    &hl_type_hydraulic_multi_pressure_source,
    &hl_type_hydraulic_multi_tank,
    NULL,
};
