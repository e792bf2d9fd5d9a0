/* hoplite — components/signal private: the signal domain's type tables, one per file
 * (components/signal/<name>.c), listed in signal_lib.c. Each type file includes this so
 * that its definition is checked against the declaration. */
#ifndef HOPLITE_SIGNAL_TYPES_H
#define HOPLITE_SIGNAL_TYPES_H

#include <hoplite/component.h>

extern const hl_type hl_type_signal_constant;
extern const hl_type hl_type_signal_step;
extern const hl_type hl_type_signal_ramp;
extern const hl_type hl_type_signal_sine;
extern const hl_type hl_type_signal_square;
extern const hl_type hl_type_signal_pulse;
extern const hl_type hl_type_signal_gain;
extern const hl_type hl_type_signal_add;
extern const hl_type hl_type_signal_subtract;
extern const hl_type hl_type_signal_multiply;
extern const hl_type hl_type_signal_divide;
extern const hl_type hl_type_signal_integrator;
extern const hl_type hl_type_signal_unit_delay;
extern const hl_type hl_type_signal_time;
extern const hl_type hl_type_signal_table;

#endif
