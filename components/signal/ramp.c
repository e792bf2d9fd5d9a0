/* signal.ramp — a ramp from y_0 to y_0 + y_A between t_start and t_end (S component).
 *
 * Equations (Hopsan SignalRamp), t the time at the end of the step:
 *   out = y_0                                          t <  t_start
 *   out = y_0 + y_A * (t - t_start) / (t_end - t_start)  t_start <= t < t_end
 *   out = y_0 + y_A                                    t >= t_end
 * The middle branch is only reached when t_end > t_start, so t_end <= t_start gives a step
 * at t_start and never divides by zero. The middle branch is evaluated in Hopsan's order,
 * ((t - t_start)/(t_end - t_start))*y_A + y_0, for Hopsan's samples to the last bit. Like
 * Hopsan, init writes y_0 whatever the start time. All four parameters are input variables (HL_PAR_INPUT), as in Hopsan.
 * Check: tests/signal/test_signal.c, test "sources".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { OUT };
enum { PAR_Y0, PAR_YA, PAR_TSTART, PAR_TEND };

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, HL_UNIT_ANY, "ramp output"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_Y0] = {"y_0", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "base value", NULL},
    [PAR_YA] = {"y_A", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                "amplitude (change over the ramp)", NULL},
    [PAR_TSTART] = {"t_start", "s", 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "time the ramp starts",
                    NULL},
    [PAR_TEND] = {"t_end", "s", 2.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "time the ramp ends", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_TEND + 1, "params[]: one row per parameter index");

static hl_status ramp_init(hl_comp *c)
{
    hl_out(c, OUT, hl_pin(c, PAR_Y0));
    return HL_OK;
}

static hl_status ramp_step(hl_comp *c, double t)
{
    const double y0 = hl_pin(c, PAR_Y0), ya = hl_pin(c, PAR_YA);
    const double t0 = hl_pin(c, PAR_TSTART), t1 = hl_pin(c, PAR_TEND);
    double y;
    if (t < t0)
        y = y0;
    else if (t < t1)
        y = ((t - t0) / (t1 - t0)) * ya + y0;
    else
        y = y0 + ya;
    hl_out(c, OUT, y);
    return HL_OK;
}

const hl_type hl_type_signal_ramp = {
    .name = "signal.ramp",
    .kind = HL_KIND_S,
    .summary = "ramp from y_0 to y_0 + y_A between t_start and t_end",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = ramp_init,
    .step = ramp_step,
    .equations = "out = y_0 for t < t_start; y_0 + y_A*(t - t_start)/(t_end - t_start) for "
                 "t_start <= t < t_end; y_0 + y_A for t >= t_end; init writes y_0  "
                 "[Hopsan SignalRamp]",
};
