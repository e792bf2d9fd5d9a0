/* signal.add — sum of two signals (S component).
 *
 * Equation (Hopsan SignalAdd):
 *   out = in1 + in2
 * The inputs may stay unconnected (HL_PORT_OPTIONAL); an unconnected input holds
 * its start value, 0.0 by default (Hopsan's default for this block),
 * or the value set as its start value in the netlist. Init computes the output from the
 * inputs' initial values, as Hopsan does.
 * Check: tests/signal/test_signal.c, test "arithmetic".
 */
#include <hoplite/component.h>

#include "signal_types.h"

enum { IN1, IN2, OUT };

static const hl_port_def ports[] = {
    [IN1] = {"in1", HL_DOMAIN_SIGNAL, HL_DIR_IN, HL_PORT_OPTIONAL, "", "first input"},
    [IN2] = {"in2", HL_DOMAIN_SIGNAL, HL_DIR_IN, HL_PORT_OPTIONAL, "", "second input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "in1 + in2"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_start_def starts[] = {
    {"in1", "value", 0.0},
    {"in2", "value", 0.0},
};

static hl_status add_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, hl_in(c, IN1) + hl_in(c, IN2));
    return HL_OK;
}

static hl_status add_init(hl_comp *c)
{
    return add_step(c, 0.0);
}

const hl_type hl_type_signal_add = {
    .name = "signal.add",
    .kind = HL_KIND_S,
    .summary = "sum of two signals: out = in1 + in2",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .starts = starts,
    .nstarts = HL_COUNT(starts),
    .state_size = 0,
    .init = add_init,
    .step = add_step,
    .equations = "out = in1 + in2;"
                 " unconnected inputs hold their start value (0.0)  [Hopsan SignalAdd]",
};
