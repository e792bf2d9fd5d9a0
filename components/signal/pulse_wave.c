/* signal.pulse_wave — a periodic rectangular pulse train (S component).
 *
 * Equations (Hopsan SignalPulseWave), t the time at the end of the step, dt the step:
 *   tau  = t - t_start + dt/2
 *   high = (tau - floor(tau/dT)*dT) < D*dT
 *   out  = y_0 + y_A   if tau > 0 and high
 *   out  = y_0         otherwise
 * so the train starts at t_start and is high for the fraction D of each period dT. The
 * half step in tau makes edges that fall on step times switch at that step whatever the
 * rounding of the accumulated time (Hopsan's own remedy). Init writes y_0, as Hopsan
 * does. All parameters are input variables.
 * When none follows a signal, the output is known to hold until the next edge: the step
 * then evaluates the formula only within two steps of an edge (tau = 0, k*dT + D*dT or
 * k*dT), far wider than the rounding of tau, and holds its last value elsewhere, which gives
 * the same output at every step as evaluating it always.
 * Check: tests/lib/signal/test_signal_blocks.c, test "pulse_wave".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { OUT };
enum { PAR_Y0, PAR_YA, PAR_TSTART, PAR_DT, PAR_D };

typedef struct {
    int fixed;     /* no parameter follows a signal */
    double t_hold; /* before this time the output stays `out` (fixed only), s */
    double out;
} pulse_state;

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "pulse train output"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_Y0] = {"y_0", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "base value", NULL},
    [PAR_YA] = {"y_A", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                "amplitude of the pulses", NULL},
    [PAR_TSTART] = {"t_start", "s", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "time the train starts",
                    NULL},
    [PAR_DT] = {"dT", "s", 1.0, 1e-300, HUGE_VAL, HL_PAR_INPUT, "period", NULL},
    [PAR_D] = {"D", "", 0.5, 0.0, 1.0, HL_PAR_INPUT, "duty cycle: high fraction of each period",
               NULL},
};
_Static_assert(HL_COUNT(params) == PAR_D + 1, "params[]: one row per parameter index");

static hl_status pulse_wave_init(hl_comp *c)
{
    pulse_state *s = c->state;
    s->fixed = 1;
    for (int i = PAR_Y0; i <= PAR_D; i++)
        s->fixed &= !hl_pin_live(c, i);
    s->t_hold = -HUGE_VAL;
    hl_out(c, OUT, hl_pin(c, PAR_Y0));
    return HL_OK;
}

static hl_status pulse_wave_step(hl_comp *c, double t)
{
    pulse_state *s = c->state;
    if (t < s->t_hold) {
        hl_out(c, OUT, s->out);
        return HL_OK;
    }
    const double tau = t - hl_pin(c, PAR_TSTART) + 0.5 * c->dt;
    const double period = hl_pin(c, PAR_DT);
    const double k = floor(tau / period);
    const double width = hl_pin(c, PAR_D) * period;
    const int high = (tau - k * period) < width;
    const double y0 = hl_pin(c, PAR_Y0);
    s->out = tau > 0.0 && high ? y0 + hl_pin(c, PAR_YA) : y0;
    hl_out(c, OUT, s->out);
    if (s->fixed) {
        /* tau of the next edge; a NaN (infinite t_start) never holds */
        double edge = !(tau > 0.0) ? 0.0 : high ? k * period + width : (k + 1.0) * period;
        s->t_hold = t + (edge - tau) - 2.0 * c->dt;
    }
    return HL_OK;
}

const hl_type hl_type_signal_pulse_wave = {
    .name = "signal.pulse_wave",
    .kind = HL_KIND_S,
    .summary = "pulse train: y_0 + y_A for the fraction D of each period dT from t_start",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(pulse_state),
    .init = pulse_wave_init,
    .step = pulse_wave_step,
    .equations = "tau = t - t_start + dt/2; out = y_0 + y_A if tau > 0 and tau mod dT < D*dT, "
                 "else y_0; init out = y_0  [Hopsan SignalPulseWave]",
};
