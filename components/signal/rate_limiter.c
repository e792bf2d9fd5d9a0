/* signal.rate_limiter — the output follows the input at a limited rate (S component).
 *
 * Equations (Hopsan SignalRateLimiter; TLM_NOTES "Signals"), y the output, dt the step:
 *   d = in_n - y_{n-1};  r = |c_up| if d >= 0, else |c_down|
 *   y_n = y_{n-1} + sign(d)*r*dt   if |d|/dt > r
 *   y_n = in_n                     otherwise
 * so the output rises at most c_up*dt and falls at most |c_down|*dt per step. Hopsan's
 * c_down is negative (default -1, the validation models use -0.1 and -0.2) and it adds
 * c*dt; taking magnitudes gives the same for those values and makes a positive c_down mean
 * the same fall rate instead of a rise. The rates are input variables of any unit (the
 * input's unit per second). Init: y_0 = in, as Hopsan does.
 * Check: tests/lib/signal/test_signal_blocks.c, test "rate_limiter".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN, OUT };
enum { PAR_CUP, PAR_CDOWN };

typedef struct {
    double y; /* output of the previous step */
} rate_limiter_state;

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "in, followed at most at the set rates"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_CUP] = {"c_up", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                 "maximum rise rate (input unit per s); its magnitude is used", NULL},
    [PAR_CDOWN] =
        {"c_down", HL_UNIT_ANY, -1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
         "maximum fall rate (input unit per s, negative as in Hopsan); its magnitude is used",
         NULL},
};
_Static_assert(HL_COUNT(params) == PAR_CDOWN + 1, "params[]: one row per parameter index");

static hl_status rate_limiter_init(hl_comp *c)
{
    rate_limiter_state *s = c->state;
    s->y = hl_in(c, IN);
    hl_out(c, OUT, s->y);
    return HL_OK;
}

static hl_status rate_limiter_step(hl_comp *c, double t)
{
    (void)t;
    rate_limiter_state *s = c->state;
    const double u = hl_in(c, IN);
    const double d = u - s->y;
    const double r = fabs(d >= 0.0 ? hl_pin(c, PAR_CUP) : hl_pin(c, PAR_CDOWN));
    if (fabs(d) / c->dt > r)
        s->y += (d >= 0.0 ? r : -r) * c->dt;
    else
        s->y = u;
    hl_out(c, OUT, s->y);
    return HL_OK;
}

const hl_type hl_type_signal_rate_limiter = {
    .name = "signal.rate_limiter",
    .kind = HL_KIND_S,
    .summary = "rate limiter: out follows in rising at most c_up, falling at most |c_down|",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(rate_limiter_state),
    .init = rate_limiter_init,
    .step = rate_limiter_step,
    .equations = "d = in - y_prev, r = |c_up| (d >= 0) or |c_down| (d < 0); y = y_prev + "
                 "sign(d)*r*dt if |d|/dt > r, else y = in; init y = in  "
                 "[Hopsan SignalRateLimiter]",
};
