/* signal.abs — absolute value (S component).
 *
 * Equation (Hopsan SignalAbsoluteValue): out = |in|. Init computes the output from the
 * input's initial value, as Hopsan does.
 * Check: tests/lib/signal/test_signal_blocks.c, test "min_max_abs".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN, OUT };

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "|in|"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status abs_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, fabs(hl_in(c, IN)));
    return HL_OK;
}

static hl_status abs_init(hl_comp *c)
{
    return abs_step(c, 0.0);
}

const hl_type hl_type_signal_abs = {
    .name = "signal.abs",
    .kind = HL_KIND_S,
    .summary = "absolute value: out = |in|",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = 0,
    .init = abs_init,
    .step = abs_step,
    .equations = "out = |in|  [Hopsan SignalAbsoluteValue]",
};
