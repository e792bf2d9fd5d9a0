/* hoplite — declarations of the built-in actuator and line types
 * (components/hydraulic/actuators/<name>.c). Each type file includes this, so its
 * definition is checked against the declaration. */
#ifndef HOPLITE_ACTUATORS_TYPES_H
#define HOPLITE_ACTUATORS_TYPES_H

#include <hoplite/component.h>

extern const hl_type hl_type_hydraulic_cylinder;
extern const hl_type hl_type_hydraulic_cylinder_single;
extern const hl_type hl_type_hydraulic_cylinder_q;
extern const hl_type hl_type_hydraulic_piston_mload;
extern const hl_type hl_type_hydraulic_line;
extern const hl_type hl_type_hydraulic_hose;
extern const hl_type hl_type_hydraulic_multi_pressure_source;
extern const hl_type hl_type_hydraulic_multi_tank;

#endif
