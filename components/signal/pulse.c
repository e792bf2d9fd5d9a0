/* signal.pulse — a single rectangular pulse (S component).
 *
 * Equations (Hopsan SignalPulse), t the time at the end of the step, dt the step:
 *   tm  = t + dt/2
 *   out = y_0 + y_A   if t_start <= tm < t_end
 *   out = y_0         otherwise
 * Testing the half-step time tm makes the pulse switch at the step nearest to t_start and
 * t_end, so a pulse whose edges fall on step times is not shifted by rounding of the
 * accumulated time. Init writes y_0, as Hopsan does. All parameters are input variables.
 * Check: tests/signal/test_signal.c, test "sources".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { OUT };
enum { PAR_Y0, PAR_YA, PAR_TSTART, PAR_TEND };

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, HL_UNIT_ANY, "pulse output"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_Y0] = {"y_0", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "base value", NULL},
    [PAR_YA] = {"y_A", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                "amplitude of the pulse", NULL},
    [PAR_TSTART] = {"t_start", "s", 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "time the pulse starts",
                    NULL},
    [PAR_TEND] = {"t_end", "s", 2.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "time the pulse ends",
                  NULL},
};
_Static_assert(HL_COUNT(params) == PAR_TEND + 1, "params[]: one row per parameter index");

static hl_status pulse_init(hl_comp *c)
{
    hl_out(c, OUT, hl_pin(c, PAR_Y0));
    return HL_OK;
}

static hl_status pulse_step(hl_comp *c, double t)
{
    const double tm = t + 0.5 * c->dt;
    const double y0 = hl_pin(c, PAR_Y0);
    if (tm >= hl_pin(c, PAR_TSTART) && tm < hl_pin(c, PAR_TEND))
        hl_out(c, OUT, y0 + hl_pin(c, PAR_YA));
    else
        hl_out(c, OUT, y0);
    return HL_OK;
}

const hl_type hl_type_signal_pulse = {
    .name = "signal.pulse",
    .kind = HL_KIND_S,
    .summary = "pulse of height y_A on y_0 from t_start to t_end",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = pulse_init,
    .step = pulse_step,
    .equations = "tm = t + dt/2; out = y_0 + y_A if t_start <= tm < t_end, else y_0; init "
                 "writes y_0  [Hopsan SignalPulse]",
};
