/* signal.power — power of the magnitude: out = |in|^x (S component).
 *
 * Equation (Hopsan SignalPower): out = pow(|in|, x). The exponent x is an input variable
 * (HL_PAR_INPUT), default 0 as in Hopsan (so an unset block gives 1). The sign of the input
 * is dropped, as in Hopsan; an odd power sign(in)*|in|^x is this block times a sign
 * (signal.compare with y_on = 1, y_off = -1) through signal.multiply. pow() rules: 0^0 = 1,
 * 0^x = +inf for x < 0 (the kernel's NaN/Inf check then stops the run and names out).
 * Init computes the output from the input's initial value, as Hopsan does.
 * Check: tests/lib/signal/test_power.c.
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN, OUT };
enum { PAR_X };

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "|in|^x"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_X] = {"x", "", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "exponent", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_X + 1, "params[]: one row per parameter index");

static hl_status power_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, pow(fabs(hl_in(c, IN)), hl_pin(c, PAR_X)));
    return HL_OK;
}

static hl_status power_init(hl_comp *c)
{
    return power_step(c, 0.0);
}

const hl_type hl_type_signal_power = {
    .name = "signal.power",
    .kind = HL_KIND_S,
    .summary = "power of the magnitude: out = |in|^x",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = power_init,
    .step = power_step,
    .equations = "out = |in|^x  [Hopsan SignalPower]",
};
