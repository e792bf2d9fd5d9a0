/* hoplite — declarations of the pump and accumulator types
 * (components/hydraulic/pumps/<name>.c). Each type file includes this, so its definition is
 * checked against the declaration. */
#ifndef HOPLITE_PUMPS_TYPES_H
#define HOPLITE_PUMPS_TYPES_H

#include <hoplite/component.h>

extern const hl_type hl_type_hydraulic_accumulator;
extern const hl_type hl_type_hydraulic_fixed_pump;
extern const hl_type hl_type_hydraulic_variable_pump;
extern const hl_type hl_type_hydraulic_ls_pump;
extern const hl_type hl_type_hydraulic_pressure_source_q;

#endif
