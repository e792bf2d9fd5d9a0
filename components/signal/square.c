/* signal.square — a square wave about y_0 (S component).
 *
 * Equations (Hopsan SignalSquareWave), t the time at the end of the step:
 *   out = y_0                                   t < t_start
 *   out = y_0 + y_A   if sin(2*pi*f*(t - t_start)) >= 0, else y_0 - y_A   t >= t_start
 * so the wave starts high at t_start and has period 1/f, half of it high. The sign of the
 * sine decides, as in Hopsan (at an exact half period sin() rounds to +1e-16 or so and the
 * output stays high for that step); the argument is formed in Hopsan's order,
 * ((t - t_start)*2)*pi*f, so that this rounding, and with it the step at which each edge
 * falls, is Hopsan's. Init writes y_0, as Hopsan does. All parameters are input variables
 * (HL_PAR_INPUT).
 * Check: tests/signal/test_signal.c, test "sources".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

/* pi (Hopsan's pi); M_PI is not part of ISO C. */
static const double PI = 3.14159265358979323846;

enum { OUT };
enum { PAR_Y0, PAR_YA, PAR_F, PAR_TSTART };

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, HL_UNIT_ANY, "square wave output"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_Y0] = {"y_0", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "base value", NULL},
    [PAR_YA] = {"y_A", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                "amplitude about the base value", NULL},
    [PAR_F] = {"f", "Hz", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "frequency", NULL},
    [PAR_TSTART] = {"t_start", "s", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "time the wave starts",
                    NULL},
};
_Static_assert(HL_COUNT(params) == PAR_TSTART + 1, "params[]: one row per parameter index");

static hl_status square_init(hl_comp *c)
{
    hl_out(c, OUT, hl_pin(c, PAR_Y0));
    return HL_OK;
}

static hl_status square_step(hl_comp *c, double t)
{
    const double y0 = hl_pin(c, PAR_Y0), ya = hl_pin(c, PAR_YA);
    const double ts = hl_pin(c, PAR_TSTART);
    double y;
    if (t < ts)
        y = y0;
    else if (sin((t - ts) * 2.0 * PI * hl_pin(c, PAR_F)) >= 0.0)
        y = y0 + ya;
    else
        y = y0 - ya;
    hl_out(c, OUT, y);
    return HL_OK;
}

const hl_type hl_type_signal_square = {
    .name = "signal.square",
    .kind = HL_KIND_S,
    .summary = "square wave y_0 +/- y_A of frequency f from t_start",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = square_init,
    .step = square_step,
    .equations = "out = y_0 for t < t_start; else y_0 + y_A if sin(2*pi*f*(t - t_start)) >= 0, "
                 "y_0 - y_A otherwise; init writes y_0  [Hopsan SignalSquareWave]",
};
