/* hoplite — components/signal private: the time a source's init() evaluates itself at.
 *
 * Hopsan's sources (SignalStep, SignalSineWave, SignalTime) call their step equations once
 * in initialize() at the start time, so that sample 0 shows the value at the run's start.
 */
#ifndef HOPLITE_SIGNAL_INIT_TIME_H
#define HOPLITE_SIGNAL_INIT_TIME_H

#include <hoplite/component.h>

static inline double signal_init_time(const hl_comp *c)
{
    return hl_time(c);
}

#endif
