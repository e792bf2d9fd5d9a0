/* hoplite — the hydraulic actuators of the built-in library (one file per type). */
#include "library.h"

const hl_type *const hl_hydraulic_actuators_types[] = {
    NULL,
};
