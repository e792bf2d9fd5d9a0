/* signal.low_pass — first-order low-pass filter 1/(1 + s/omega) with output limits (S).
 *
 * Equations (Hopsan SignalLP1Filter on FirstOrderTransferFunction; TLM_NOTES "Signals"):
 *   G(s) = 1 / (s/omega + 1), Tustin (signal_tf.h):
 *   y_n = (w*dt*(u_n + u_{n-1}) - (w*dt - 2)*y_{n-1}) / (w*dt + 2),  w = omega
 *   then clamped to [y_min, y_max]; the clamped value is stored as y_{n-1}.
 * Init: u_{-1} = in, y_{-1} = the start value of out (netlist start value, default 0),
 * clamped; out keeps its start value at sample 0, as in Hopsan.
 * Check: tests/lib/signal/test_signal_blocks.c, tests "low_pass_step" and "low_pass_limit".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_tf.h"
#include "signal_types.h"

enum { IN, OUT };
enum { PAR_OMEGA, PAR_YMIN, PAR_YMAX };

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "",
             "filtered input; starts at the start value of out"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_OMEGA] = {"omega", "rad/s", 1000.0, 1e-12, HUGE_VAL, 0, "break frequency", NULL},
    [PAR_YMIN] = {"y_min", HL_UNIT_ANY, -1.5e300, -HUGE_VAL, HUGE_VAL, 0, "lower output limit",
                  NULL},
    [PAR_YMAX] = {"y_max", HL_UNIT_ANY, 1.5e300, -HUGE_VAL, HUGE_VAL, 0, "upper output limit",
                  NULL},
};
_Static_assert(HL_COUNT(params) == PAR_YMAX + 1, "params[]: one row per parameter index");

static hl_status low_pass_init(hl_comp *c)
{
    sig_tf1 *f = c->state;
    const double w = c->par[PAR_OMEGA], lo = c->par[PAR_YMIN], hi = c->par[PAR_YMAX];
    if (lo > hi)
        return hl_comp_fail(c, HL_ERR_RANGE, "y_min", "y_min %g is above y_max %g", lo, hi);
    const double num[2] = {1.0, 0.0}, den[2] = {1.0, 1.0 / w};
    const double y0 = hl_start(c, OUT, 0, HL_SIG_VALUE);
    sig_tf1_init(f, c->dt, num, den, hl_in(c, IN), y0, lo, hi);
    hl_out(c, OUT, y0);
    return HL_OK;
}

static hl_status low_pass_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, sig_tf1_update(c->state, hl_in(c, IN)));
    return HL_OK;
}

static int low_pass_max_step(const hl_comp *c, hl_step_limit *lim)
{
    return hl_step_limit_lag(lim, 1.0 / c->par[PAR_OMEGA], "the time constant 1/omega");
}

const hl_type hl_type_signal_low_pass = {
    .name = "signal.low_pass",
    .kind = HL_KIND_S,
    .summary = "first-order low-pass filter 1/(1 + s/omega), output limited",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(sig_tf1),
    .init = low_pass_init,
    .step = low_pass_step,
    .equations = "G(s) = 1/(s/omega + 1), Tustin: y_n = (omega*dt*(u_n + u_{n-1}) - "
                 "(omega*dt - 2)*y_{n-1})/(omega*dt + 2), clamped to [y_min, y_max], the "
                 "clamped value stored; y_{-1} = start value of out, u_{-1} = in at init  "
                 "[Hopsan SignalLP1Filter, FirstOrderTransferFunction]",
    .max_step = low_pass_max_step,
};
