/* signal.soft_step — a smooth (half-cosine) step from y_0 to y_0 + y_A (S component).
 *
 * Equations (Hopsan SignalSoftStep), t the time at the end of the step:
 *   out = y_0                                                   t <  t_start
 *   out = y_0 + y_A/2 * (1 + sin(pi*(t - t_start)/(t_end - t_start) - pi/2))
 *                                                               t_start <= t < t_end
 *   out = y_0 + y_A                                             t >= t_end
 * The middle branch equals y_0 + y_A/2 * (1 - cos(pi*(t - t_start)/(t_end - t_start))).
 * All parameters are input variables. Init writes y_0, as Hopsan does (whatever the start
 * time).
 * Check: tests/lib/signal/test_signal_blocks.c, test "soft_step".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

/* pi; M_PI is not part of ISO C. */
static const double PI = 3.14159265358979323846;

enum { OUT };
enum { PAR_TSTART, PAR_TEND, PAR_Y0, PAR_YA };

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, HL_UNIT_ANY, "soft step output"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_TSTART] = {"t_start", "s", 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "time the step starts",
                    NULL},
    [PAR_TEND] = {"t_end", "s", 2.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "time the step ends", NULL},
    [PAR_Y0] = {"y_0", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "base value", NULL},
    [PAR_YA] = {"y_A", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                "amplitude (height of the step)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_YA + 1, "params[]: one row per parameter index");

static hl_status soft_step_init(hl_comp *c)
{
    hl_out(c, OUT, hl_pin(c, PAR_Y0));
    return HL_OK;
}

static hl_status soft_step_step(hl_comp *c, double t)
{
    const double t0 = hl_pin(c, PAR_TSTART), t1 = hl_pin(c, PAR_TEND);
    const double y0 = hl_pin(c, PAR_Y0), ya = hl_pin(c, PAR_YA);
    double y;
    if (t < t0)
        y = y0;
    else if (t < t1)
        y = y0 + 0.5 * ya * sin((t - t0) * (PI / (t1 - t0)) - 0.5 * PI) + 0.5 * ya;
    else
        y = y0 + ya;
    hl_out(c, OUT, y);
    return HL_OK;
}

const hl_type hl_type_signal_soft_step = {
    .name = "signal.soft_step",
    .kind = HL_KIND_S,
    .summary = "smooth step from y_0 to y_0 + y_A between t_start and t_end",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = soft_step_init,
    .step = soft_step_step,
    .equations = "out = y_0 (t < t_start); y_0 + y_A/2*sin(pi*(t - t_start)/(t_end - t_start) "
                 "- pi/2) + y_A/2 (t_start <= t < t_end); y_0 + y_A (t >= t_end); init "
                 "out = y_0  [Hopsan SignalSoftStep]",
};
