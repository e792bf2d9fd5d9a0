/* hoplite — the translational mechanic types of the built-in library (one file per type). */
#include "library_tables.h"
#include "mechanic_types.h"

const hl_type *const hl_mechanic_types[] = {
    &hl_type_mechanic_mass,
    &hl_type_mechanic_spring,
    &hl_type_mechanic_force_source,
    &hl_type_mechanic_fixed_position,
    &hl_type_mechanic_position_sensor,
    &hl_type_mechanic_velocity_sensor,
    &hl_type_mechanic_force_sensor,
    &hl_type_mechanic_mass_friction,
    &hl_type_mechanic_free_length_wall,
    &hl_type_mechanic_lever,
    &hl_type_mechanic_velocity_transformer,
    &hl_type_mechanic_planar_mechanism,
    NULL,
};
