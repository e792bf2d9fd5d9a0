/* signal.dead_zone — zero inside [u_dstart, u_dend], input minus the band edge outside (S).
 *
 * Equations (Hopsan SignalDeadZone; TLM_NOTES "Signals"):
 *   out = in - u_dstart   in < u_dstart
 *   out = 0               u_dstart <= in <= u_dend
 *   out = in - u_dend     in > u_dend
 * Hopsan writes the middle branch with strict inequalities, so at in == u_dstart exactly it
 * falls through to in - u_dend; here both edges give 0 and the output is continuous (the
 * only difference, at a single input value). The band edges are input variables of any
 * unit. Init computes the output from the input's initial value, as Hopsan does.
 * Check: tests/lib/signal/test_signal_blocks.c, test "dead_zone".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN, OUT };
enum { PAR_START, PAR_END };

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "0 inside the band, in - edge outside"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_START] = {"u_dstart", HL_UNIT_ANY, -1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                   "start (lower edge) of the dead zone", NULL},
    [PAR_END] = {"u_dend", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                 "end (upper edge) of the dead zone", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_END + 1, "params[]: one row per parameter index");

static hl_status dead_zone_step(hl_comp *c, double t)
{
    (void)t;
    const double u = hl_in(c, IN), lo = hl_pin(c, PAR_START), hi = hl_pin(c, PAR_END);
    hl_out(c, OUT, u < lo ? u - lo : u > hi ? u - hi : 0.0);
    return HL_OK;
}

static hl_status dead_zone_init(hl_comp *c)
{
    return dead_zone_step(c, 0.0);
}

const hl_type hl_type_signal_dead_zone = {
    .name = "signal.dead_zone",
    .kind = HL_KIND_S,
    .summary = "dead zone: 0 inside [u_dstart, u_dend], in minus the edge outside",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = dead_zone_init,
    .step = dead_zone_step,
    .equations = "out = in - u_dstart if in < u_dstart; 0 if u_dstart <= in <= u_dend; "
                 "in - u_dend if in > u_dend  [Hopsan SignalDeadZone]",
};
