/* hoplite — the hydraulic pressure and check valves of the built-in library (one file per
 * type). */
#include "library_tables.h"
#include "valves_types.h"

const hl_type *const hl_hydraulic_valves_types[] = {
    &hl_type_hydraulic_check_valve,
    &hl_type_hydraulic_pilot_check_valve,
    &hl_type_hydraulic_shuttle_valve,
    &hl_type_hydraulic_relief_valve,
    &hl_type_hydraulic_pressure_compensator,
    &hl_type_hydraulic_overcentre_valve,
    &hl_type_hydraulic_counterbalance_valve,
    NULL,
};
