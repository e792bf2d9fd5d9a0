/* signal.compare — threshold with on/off output levels and an optional switching band (S).
 *
 * Equations, with the state "on":
 *   on_n = 1        in_n >  x_limit + x_h/2
 *   on_n = 0        in_n <= x_limit - x_h/2
 *   on_n = on_{n-1} otherwise (only possible when x_h > 0)
 *   out  = y_on if on_n, else y_off
 * With the defaults (x_h = 0, y_on = 1, y_off = 0) this is Hopsan's SignalGreaterThan:
 * out = (in > x_limit). x_h > 0 adds a switching hysteresis (a Schmitt trigger), off by
 * default. Init sets "on" from the input's initial value by the same rule with
 * on_{-1} = 0, and writes the output, as Hopsan's SignalGreaterThan does. All parameters
 * are input variables of any unit.
 * Check: tests/lib/signal/test_signal_blocks.c, test "compare".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN, OUT };
enum { PAR_XLIMIT, PAR_XH, PAR_YON, PAR_YOFF };

typedef struct {
    int on;
} compare_state;

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "y_on above the threshold, else y_off"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_XLIMIT] = {"x_limit", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "threshold",
                    NULL},
    [PAR_XH] = {"x_h", HL_UNIT_ANY, 0.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "width of the switching band around x_limit (0: none)", NULL},
    [PAR_YON] = {"y_on", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "output when on",
                 NULL},
    [PAR_YOFF] = {"y_off", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "output when off",
                  NULL},
};
_Static_assert(HL_COUNT(params) == PAR_YOFF + 1, "params[]: one row per parameter index");

static hl_status compare_step(hl_comp *c, double t)
{
    (void)t;
    compare_state *s = c->state;
    const double u = hl_in(c, IN), x = hl_pin(c, PAR_XLIMIT), h = 0.5 * hl_pin(c, PAR_XH);
    if (u > x + h)
        s->on = 1;
    else if (u <= x - h)
        s->on = 0;
    hl_out(c, OUT, s->on ? hl_pin(c, PAR_YON) : hl_pin(c, PAR_YOFF));
    return HL_OK;
}

static hl_status compare_init(hl_comp *c)
{
    compare_state *s = c->state;
    s->on = 0;
    return compare_step(c, 0.0);
}

const hl_type hl_type_signal_compare = {
    .name = "signal.compare",
    .kind = HL_KIND_S,
    .summary = "threshold: y_on when in > x_limit, else y_off; optional band x_h",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(compare_state),
    .init = compare_init,
    .step = compare_step,
    .equations = "on = 1 if in > x_limit + x_h/2; on = 0 if in <= x_limit - x_h/2; else on "
                 "unchanged; out = on ? y_on : y_off  [Hopsan SignalGreaterThan with the "
                 "defaults x_h = 0, y_on = 1, y_off = 0]",
};
