/* signal.hysteresis — backlash of width y_h (S component).
 *
 * Equations (Hopsan SignalHysteresis with its ValveHysteresis utility, hl_hysteresis of
 * hoplite/tlm.h; TLM_NOTES "Signals"), y the output:
 *   y_n = in_n - y_h/2   if y_{n-1} < in_n - y_h/2
 *   y_n = in_n + y_h/2   if y_{n-1} > in_n + y_h/2
 *   y_n = y_{n-1}        otherwise
 * i.e. the output stays put while the input moves inside a band of width y_h around it,
 * and is dragged along at half the width behind the input otherwise (mechanical play).
 * y_h is an input variable of any unit (the input's). Init: y_0 = in, as Hopsan does.
 * Check: tests/lib/signal/test_signal_blocks.c, test "hysteresis".
 */
#include <math.h>

#include <hoplite/component.h>
#include <hoplite/tlm.h>

#include "signal_types.h"

enum { IN, OUT };
enum { PAR_YH };

typedef struct {
    double y; /* output of the previous step */
} hysteresis_state;

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "in with backlash of width y_h"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_YH] = {"y_h", HL_UNIT_ANY, 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "width of the hysteresis band", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_YH + 1, "params[]: one row per parameter index");

static hl_status hysteresis_init(hl_comp *c)
{
    hysteresis_state *s = c->state;
    s->y = hl_in(c, IN);
    hl_out(c, OUT, s->y);
    return HL_OK;
}

static hl_status hysteresis_step(hl_comp *c, double t)
{
    (void)t;
    hysteresis_state *s = c->state;
    s->y = hl_hysteresis(hl_in(c, IN), hl_pin(c, PAR_YH), s->y);
    hl_out(c, OUT, s->y);
    return HL_OK;
}

const hl_type hl_type_signal_hysteresis = {
    .name = "signal.hysteresis",
    .kind = HL_KIND_S,
    .summary = "hysteresis (backlash) of width y_h",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(hysteresis_state),
    .init = hysteresis_init,
    .step = hysteresis_step,
    .equations = "y = in - y_h/2 if y_prev < in - y_h/2; in + y_h/2 if y_prev > in + y_h/2; "
                 "else y_prev; init y = in  [Hopsan SignalHysteresis, ValveHysteresis]",
};
