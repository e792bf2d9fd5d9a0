/* signal.time — the simulation time as a signal (S component).
 *
 * Equation (Hopsan SignalTime): out = t, the time at the end of the current step (the
 * time the step's values belong to). Init writes the start time (signal_init_time.h).
 * The output's unit is s.
 * Check: tests/signal/test_signal.c, test "sources".
 */
#include <hoplite/component.h>

#include "signal_init_time.h"
#include "signal_types.h"

enum { OUT };

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "s", "simulation time"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status time_step(hl_comp *c, double t)
{
    hl_out(c, OUT, t);
    return HL_OK;
}

static hl_status time_init(hl_comp *c)
{
    return time_step(c, signal_init_time(c));
}

const hl_type hl_type_signal_time = {
    .name = "signal.time",
    .kind = HL_KIND_S,
    .summary = "simulation time t as a signal (s)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = 0,
    .init = time_init,
    .step = time_step,
    .equations = "out = t  [Hopsan SignalTime]",
};
