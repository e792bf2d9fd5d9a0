/* signal.step — a step from y_0 to y_0 + y_A at t_step (S component).
 *
 * Equations (Hopsan SignalStep), t the time at the end of the step:
 *   out = y_0          t <  t_step
 *   out = y_0 + y_A    t >= t_step
 * so a step whose t_step equals a step time switches at that step. Init evaluates the same
 * at the start time (signal_init_time.h), as Hopsan does. All parameters are input
 * variables (HL_PAR_INPUT), as in Hopsan.
 * Check: tests/signal/test_signal.c, tests "sources" and "step_integrator".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_init_time.h"
#include "signal_types.h"

enum { OUT };
enum { PAR_Y0, PAR_YA, PAR_TSTEP };

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, HL_UNIT_ANY, "step output"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_Y0] = {"y_0", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                "base value (before the step)", NULL},
    [PAR_YA] = {"y_A", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                "amplitude (height of the step)", NULL},
    [PAR_TSTEP] = {"t_step", "s", 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "time of the step", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_TSTEP + 1, "params[]: one row per parameter index");

static hl_status step_step(hl_comp *c, double t)
{
    const double y0 = hl_pin(c, PAR_Y0);
    hl_out(c, OUT, t < hl_pin(c, PAR_TSTEP) ? y0 : y0 + hl_pin(c, PAR_YA));
    return HL_OK;
}

static hl_status step_init(hl_comp *c)
{
    return step_step(c, signal_init_time(c));
}

const hl_type hl_type_signal_step = {
    .name = "signal.step",
    .kind = HL_KIND_S,
    .summary = "step from y_0 to y_0 + y_A at t_step",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = step_init,
    .step = step_step,
    .equations = "out = y_0 for t < t_step, y_0 + y_A for t >= t_step  [Hopsan SignalStep]",
};
