/* hoplite — declarations of the directional valve types (components/hydraulic/directional).
 * Each type file includes this, so its definition is checked against the declaration. */
#ifndef HOPLITE_DIRECTIONAL_TYPES_H
#define HOPLITE_DIRECTIONAL_TYPES_H

#include <hoplite/component.h>

extern const hl_type hl_type_hydraulic_valve_43;
extern const hl_type hl_type_hydraulic_valve_43_ls;
extern const hl_type hl_type_hydraulic_valve_22;
extern const hl_type hl_type_hydraulic_valve_32;
extern const hl_type hl_type_hydraulic_valve_42;

#endif
