/* signal.max — the larger of two inputs (S component).
 *
 * Equation (Hopsan SignalMax): out = max(in1, in2). Hopsan's SignalMax takes a multi-port "in" with
 * any number of connections; hoplite's signal inputs take one connection each, so the
 * block has two inputs and more are chained (an importer maps Hopsan's first two
 * connections to in1 and in2). Init computes the output from the inputs' initial values.
 * Check: tests/lib/signal/test_signal_blocks.c, test "min_max_abs".
 */
#include <hoplite/component.h>

#include "signal_types.h"

enum { IN1, IN2, OUT };

static const hl_port_def ports[] = {
    [IN1] = {"in1", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "first input"},
    [IN2] = {"in2", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "second input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "max(in1, in2)"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status max_step(hl_comp *c, double t)
{
    (void)t;
    const double a = hl_in(c, IN1), b = hl_in(c, IN2);
    hl_out(c, OUT, b > a ? b : a);
    return HL_OK;
}

static hl_status max_init(hl_comp *c)
{
    return max_step(c, 0.0);
}

const hl_type hl_type_signal_max = {
    .name = "signal.max",
    .kind = HL_KIND_S,
    .summary = "the larger of two inputs: out = max(in1, in2)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = 0,
    .init = max_init,
    .step = max_step,
    .equations = "out = max(in1, in2)  [Hopsan SignalMax, two inputs]",
};
