/* hoplite — the hydraulic valves of the built-in library (one file per type). */
#include "library.h"

const hl_type *const hl_hydraulic_valves_types[] = {
    NULL,
};
