/* signal.gain — multiplies its input by k (S component).
 *
 * Equation (Hopsan SignalGain): out = k * in. k is an input variable (HL_PAR_INPUT): a
 * connected signal on k makes this a multiplier. Init computes the output from the input's
 * initial value, as Hopsan does, so sample 0 is consistent.
 * Check: tests/signal/test_signal.c, test "arithmetic".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN, OUT };
enum { PAR_K };

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, HL_UNIT_ANY, "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, HL_UNIT_ANY, "k * in"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_K] = {"k", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "gain factor", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_K + 1, "params[]: one row per parameter index");

static hl_status gain_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, hl_pin(c, PAR_K) * hl_in(c, IN));
    return HL_OK;
}

static hl_status gain_init(hl_comp *c)
{
    return gain_step(c, 0.0);
}

const hl_type hl_type_signal_gain = {
    .name = "signal.gain",
    .kind = HL_KIND_S,
    .summary = "gain: out = k * in",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = gain_init,
    .step = gain_step,
    .equations = "out = k * in  [Hopsan SignalGain]",
};
