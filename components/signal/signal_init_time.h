/* hoplite — components/signal private: the time a source's init() evaluates itself at.
 *
 * Hopsan's sources (SignalStep, SignalSineWave, SignalTime) call their step equations once
 * in initialize() at the start time, so that sample 0 shows the value at t_start of the
 * run. component.h gives init() no time: hl_comp carries dt but not the start time, and
 * the system clock is kernel-private. Until the contract offers it (asked for: a
 * `double hl_comp_time(const hl_comp *c)`, the start time during init), the sources take
 * the usual start time, 0 s; from the first step on they use the kernel's t and are exact
 * for any start time. Only sample 0 of a run that starts elsewhere than 0 is affected.
 */
#ifndef HOPLITE_SIGNAL_INIT_TIME_H
#define HOPLITE_SIGNAL_INIT_TIME_H

#include <hoplite/component.h>

static inline double signal_init_time(const hl_comp *c)
{
    (void)c;
    return 0.0;
}

#endif
