/* signal.unit_delay — delays its input by one time step (S component).
 *
 * Equation (Hopsan SignalUnitDelay): out_n = in_{n-1}.
 * The input port has HL_PORT_NO_FEEDTHROUGH: it adds no ordering edge, and the kernel runs
 * the block before every other S block of its system (component.h). When it runs at step n
 * its input node still holds the value written at step n-1, so the step is simply
 * out = in. This is what lets a unit delay break an algebraic loop.
 * At initialise out = in as well, like Hopsan: the input node then holds its start value
 * (or what an upstream block's init wrote, if that ran first), so set a start value on
 * "in" to choose the delay's first output.
 * Check: tests/signal/test_signal.c, tests "unit_delay" and "unit_delay_loop".
 */
#include <hoplite/component.h>

#include "signal_types.h"

enum { IN, OUT };

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, HL_PORT_NO_FEEDTHROUGH, "",
            "input, read one step late"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "the input of the previous step"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status unit_delay_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, hl_in(c, IN));
    return HL_OK;
}

static hl_status unit_delay_init(hl_comp *c)
{
    return unit_delay_step(c, 0.0);
}

const hl_type hl_type_signal_unit_delay = {
    .name = "signal.unit_delay",
    .kind = HL_KIND_S,
    .summary = "one-step delay: out_n = in_{n-1}; breaks algebraic loops",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = 0,
    .init = unit_delay_init,
    .step = unit_delay_step,
    .equations = "out_n = in_{n-1} (the block runs before all other S blocks, reading its "
                 "input before it is updated); init: out = in  [Hopsan SignalUnitDelay]",
};
