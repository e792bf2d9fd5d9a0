/* hoplite — the hydraulic types of the built-in library (one file per type). */
#include "library_tables.h"
#include "hydraulic_types.h"

const hl_type *const hl_hydraulic_types[] = {
    &hl_type_hydraulic_volume,
    &hl_type_hydraulic_volume_multiport,
    &hl_type_hydraulic_laminar_orifice,
    &hl_type_hydraulic_turbulent_orifice,
    &hl_type_hydraulic_pressure_source,
    &hl_type_hydraulic_tank,
    &hl_type_hydraulic_flow_source,
    &hl_type_hydraulic_pressure_sensor,
    &hl_type_hydraulic_flow_sensor,
    NULL,
};
