/* signal.sine — a sine wave (S component).
 *
 * Equations (Hopsan SignalSineWave), t the time at the end of the step:
 *   out = 0                                              t <  t_start
 *   out = y_A * sin(2*pi*f * (t - t_start - y_offset))    t >= t_start
 * Note Hopsan's meaning of y_offset: a phase offset given as a TIME (s), not a value
 * offset; a value offset is an signal.add after the block. The argument is formed in
 * Hopsan's order, (((t - t_start) - y_offset)*2)*pi*f, so the samples are Hopsan's to the
 * last bit. Init evaluates the same at the start time (signal_init_time.h), as Hopsan does.
 * All parameters are input variables.
 * Check: tests/signal/test_signal.c, test "sources".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_init_time.h"
#include "signal_types.h"

/* pi (Hopsan's pi); M_PI is not part of ISO C. */
static const double PI = 3.14159265358979323846;

enum { OUT };
enum { PAR_F, PAR_YA, PAR_YOFFSET, PAR_TSTART };

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, HL_UNIT_ANY, "sine wave output"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_F] = {"f", "Hz", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "frequency", NULL},
    [PAR_YA] = {"y_A", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "amplitude", NULL},
    [PAR_YOFFSET] = {"y_offset", "s", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                     "phase offset as a time (Hopsan's meaning): out = y_A*sin(2*pi*f*(t - t_start "
                     "- y_offset))",
                     NULL},
    [PAR_TSTART] = {"t_start", "s", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                    "time the wave starts; out = 0 before", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_TSTART + 1, "params[]: one row per parameter index");

static hl_status sine_step(hl_comp *c, double t)
{
    const double ts = hl_pin(c, PAR_TSTART);
    double y = 0.0;
    if (t >= ts)
        y = hl_pin(c, PAR_YA) *
            sin((t - ts - hl_pin(c, PAR_YOFFSET)) * 2.0 * PI * hl_pin(c, PAR_F));
    hl_out(c, OUT, y);
    return HL_OK;
}

static hl_status sine_init(hl_comp *c)
{
    return sine_step(c, signal_init_time(c));
}

const hl_type hl_type_signal_sine = {
    .name = "signal.sine",
    .kind = HL_KIND_S,
    .summary = "sine wave y_A*sin(2*pi*f*(t - t_start - y_offset)) from t_start",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = sine_init,
    .step = sine_step,
    .equations = "out = 0 for t < t_start; out = y_A*sin(2*pi*f*(t - t_start - y_offset)) for "
                 "t >= t_start (y_offset is a time)  [Hopsan SignalSineWave]",
};
