/* hoplite — the signal domain's table of built-in types (components/library.h). */
#include "library_tables.h"
#include "signal_types.h"

const hl_type *const hl_signal_types[] = {
    &hl_type_signal_constant,   &hl_type_signal_step,       &hl_type_signal_ramp,
    &hl_type_signal_sine,       &hl_type_signal_square,     &hl_type_signal_pulse,
    &hl_type_signal_gain,       &hl_type_signal_add,        &hl_type_signal_subtract,
    &hl_type_signal_multiply,   &hl_type_signal_divide,     &hl_type_signal_integrator,
    &hl_type_signal_unit_delay, &hl_type_signal_time,       &hl_type_signal_table,
    &hl_type_signal_saturation,
    &hl_type_signal_dead_zone,
    &hl_type_signal_rate_limiter,
    &hl_type_signal_low_pass,
    &hl_type_signal_low_pass_2,
    &hl_type_signal_high_pass,
    &hl_type_signal_transfer_function,
    &hl_type_signal_hysteresis,
    &hl_type_signal_pid,
    &hl_type_signal_compare,
    &hl_type_signal_switch,
    &hl_type_signal_lookup,
    &hl_type_signal_min,
    &hl_type_signal_max,
    &hl_type_signal_abs,
    &hl_type_signal_soft_step,
    &hl_type_signal_pulse_wave,
    &hl_type_signal_triple_route,
    &hl_type_signal_articulation,
    &hl_type_signal_input,
    &hl_type_signal_sr_latch,
    &hl_type_signal_power,
    NULL,
};
