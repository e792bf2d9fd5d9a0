/* hoplite — declarations of the built-in hydraulic types (components/hydraulic/<name>.c).
 * Each type file includes this, so its definition is checked against the declaration. */
#ifndef HOPLITE_HYDRAULIC_TYPES_H
#define HOPLITE_HYDRAULIC_TYPES_H

#include <hoplite/component.h>

extern const hl_type hl_type_hydraulic_volume;
extern const hl_type hl_type_hydraulic_volume_multiport;
extern const hl_type hl_type_hydraulic_laminar_orifice;
extern const hl_type hl_type_hydraulic_turbulent_orifice;
extern const hl_type hl_type_hydraulic_pressure_source;
extern const hl_type hl_type_hydraulic_tank;
extern const hl_type hl_type_hydraulic_flow_source;
extern const hl_type hl_type_hydraulic_pressure_sensor;
extern const hl_type hl_type_hydraulic_flow_sensor;

#endif
