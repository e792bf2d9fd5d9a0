/* hoplite — the signal domain's table of built-in types (components/library.h). */
#include "library.h"
#include "signal_types.h"

const hl_type *const hl_signal_types[] = {
    &hl_type_signal_constant,   &hl_type_signal_step,       &hl_type_signal_ramp,
    &hl_type_signal_sine,       &hl_type_signal_square,     &hl_type_signal_pulse,
    &hl_type_signal_gain,       &hl_type_signal_add,        &hl_type_signal_subtract,
    &hl_type_signal_multiply,   &hl_type_signal_divide,     &hl_type_signal_integrator,
    &hl_type_signal_unit_delay, &hl_type_signal_time,       &hl_type_signal_table,
    NULL,
};
