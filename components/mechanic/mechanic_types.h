/* hoplite — declarations of the built-in translational mechanic types
 * (components/mechanic/<name>.c). Each type file includes this, so its definition is checked
 * against the declaration. */
#ifndef HOPLITE_MECHANIC_TYPES_H
#define HOPLITE_MECHANIC_TYPES_H

#include <hoplite/component.h>

extern const hl_type hl_type_mechanic_mass;
extern const hl_type hl_type_mechanic_spring;
extern const hl_type hl_type_mechanic_force_source;
extern const hl_type hl_type_mechanic_fixed_position;
extern const hl_type hl_type_mechanic_position_sensor;
extern const hl_type hl_type_mechanic_velocity_sensor;
extern const hl_type hl_type_mechanic_force_sensor;
extern const hl_type hl_type_mechanic_mass_friction;
extern const hl_type hl_type_mechanic_free_length_wall;
extern const hl_type hl_type_mechanic_lever;
extern const hl_type hl_type_mechanic_velocity_transformer;
extern const hl_type hl_type_mechanic_planar_mechanism;

#endif
