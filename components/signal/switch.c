/* signal.switch — selects one of two inputs by a control signal (S component).
 *
 * Equation: out = in1 if ctrl > x_limit, else in2 (an if-then-else: a true control value,
 * 1 against the default threshold 0.5, passes in1). No direct Hopsan counterpart: Hopsan's
 * selector, SignalTripleRoute (signal.triple_route), passes its first input below the
 * threshold, the reverse of this block. x_limit is an input variable of any unit. Init
 * computes the output from the inputs' initial values.
 * Check: tests/lib/signal/test_signal_blocks.c, test "switch".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN1, IN2, CTRL, OUT };
enum { PAR_XLIMIT };

static const hl_port_def ports[] = {
    [IN1] = {"in1", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "passed when ctrl > x_limit"},
    [IN2] = {"in2", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "passed otherwise"},
    [CTRL] = {"ctrl", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "control signal"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "in1 or in2"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_XLIMIT] = {"x_limit", HL_UNIT_ANY, 0.5, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                    "threshold on ctrl above which in1 is passed", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_XLIMIT + 1, "params[]: one row per parameter index");

static hl_status switch_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, hl_in(c, CTRL) > hl_pin(c, PAR_XLIMIT) ? hl_in(c, IN1) : hl_in(c, IN2));
    return HL_OK;
}

static hl_status switch_init(hl_comp *c)
{
    return switch_step(c, 0.0);
}

const hl_type hl_type_signal_switch = {
    .name = "signal.switch",
    .kind = HL_KIND_S,
    .summary = "selector: out = in1 if ctrl > x_limit, else in2",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = switch_init,
    .step = switch_step,
    .equations = "out = in1 if ctrl > x_limit, else in2  [no Hopsan counterpart]",
};
