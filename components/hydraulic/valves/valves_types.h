/* hoplite — declarations of the pressure and check valve types (components/hydraulic/valves/).
 * Each type file includes this, so its definition is checked against the declaration. */
#ifndef HOPLITE_VALVES_TYPES_H
#define HOPLITE_VALVES_TYPES_H

#include <hoplite/component.h>

extern const hl_type hl_type_hydraulic_check_valve;
extern const hl_type hl_type_hydraulic_pilot_check_valve;
extern const hl_type hl_type_hydraulic_shuttle_valve;
extern const hl_type hl_type_hydraulic_relief_valve;
extern const hl_type hl_type_hydraulic_pressure_compensator;
extern const hl_type hl_type_hydraulic_overcentre_valve;
extern const hl_type hl_type_hydraulic_counterbalance_valve;

#endif
