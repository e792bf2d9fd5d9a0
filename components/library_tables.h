/* hoplite components — the NULL-terminated type table of each domain and family
 * (components/<domain>/<domain>_lib.c), which hl_library_register() registers. Internal to
 * components/ and its tests; the public API is hoplite/library.h. */
#ifndef HOPLITE_COMPONENTS_LIBRARY_TABLES_H
#define HOPLITE_COMPONENTS_LIBRARY_TABLES_H

#include <hoplite/component.h>

extern const hl_type *const hl_hydraulic_types[];
extern const hl_type *const hl_hydraulic_pumps_types[];       /* pumps, accumulator */
extern const hl_type *const hl_hydraulic_valves_types[];      /* pressure and check valves */
extern const hl_type *const hl_hydraulic_directional_types[]; /* 4/3, 2/2, 3/2, 4/2 */
extern const hl_type *const hl_hydraulic_actuators_types[];   /* cylinders, lines */
extern const hl_type *const hl_mechanic_types[];
extern const hl_type *const hl_signal_types[];

#endif
