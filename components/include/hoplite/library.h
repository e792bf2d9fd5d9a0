/* hoplite — the built-in component library. */
#ifndef HOPLITE_LIBRARY_H
#define HOPLITE_LIBRARY_H

#include <hoplite/registry.h>

/* NULL-terminated tables of each domain (components/<domain>/<domain>_lib.c). */
extern const hl_type *const hl_hydraulic_types[];
extern const hl_type *const hl_hydraulic_pumps_types[];       /* pumps, accumulator */
extern const hl_type *const hl_hydraulic_valves_types[];      /* pressure and check valves */
extern const hl_type *const hl_hydraulic_directional_types[]; /* 4/3, 2/2, 3/2, 4/2 */
extern const hl_type *const hl_hydraulic_actuators_types[];   /* cylinders, lines */
extern const hl_type *const hl_mechanic_types[];
extern const hl_type *const hl_signal_types[];

/* Register every built-in type in r. */
hl_status hl_library_register(hl_registry *r, hl_diag *d);

#endif
