/* signal.saturation — limits its input to [y_lower, y_upper] (S component).
 *
 * Equations (Hopsan SignalSaturation):
 *   out = y_upper   in > y_upper
 *   out = y_lower   in < y_lower
 *   out = in        otherwise
 * The limits are input variables (HL_PAR_INPUT) of any unit, as in Hopsan. Init computes
 * the output from the input's initial value, as Hopsan does.
 * Check: tests/lib/signal/test_signal_blocks.c, test "saturation".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN, OUT };
enum { PAR_UPPER, PAR_LOWER };

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "in limited to [y_lower, y_upper]"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_UPPER] = {"y_upper", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "upper limit",
                   NULL},
    [PAR_LOWER] = {"y_lower", HL_UNIT_ANY, -1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "lower limit",
                   NULL},
};
_Static_assert(HL_COUNT(params) == PAR_LOWER + 1, "params[]: one row per parameter index");

static hl_status saturation_step(hl_comp *c, double t)
{
    (void)t;
    const double u = hl_in(c, IN), hi = hl_pin(c, PAR_UPPER), lo = hl_pin(c, PAR_LOWER);
    hl_out(c, OUT, u > hi ? hi : u < lo ? lo : u);
    return HL_OK;
}

static hl_status saturation_init(hl_comp *c)
{
    return saturation_step(c, 0.0);
}

const hl_type hl_type_signal_saturation = {
    .name = "signal.saturation",
    .kind = HL_KIND_S,
    .summary = "saturation: out = in limited to [y_lower, y_upper]",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = saturation_init,
    .step = saturation_step,
    .equations = "out = y_upper if in > y_upper; y_lower if in < y_lower; else in  "
                 "[Hopsan SignalSaturation]",
};
