/* signal.low_pass_2 — second-order low-pass filter with output limits (S component).
 *
 * Equations (Hopsan SignalLP2Filter on SecondOrderTransferFunction; TLM_NOTES "Signals"):
 *   G(s) = 1 / (s^2/omega^2 + 2*delta*s/omega + 1), Tustin (signal_tf.h):
 *   y_n = (dt^2*(u_n + 2*u_{n-1} + u_{n-2}) - cy1*y_{n-1} - cy2*y_{n-2}) / cy0
 *   cy0 = dt^2 + 4*delta*dt/omega + 4/omega^2, cy1 = 2*dt^2 - 8/omega^2,
 *   cy2 = dt^2 - 4*delta*dt/omega + 4/omega^2
 *   an output beyond [y_min, y_max] is set to the limit and all stored values with it.
 * Init: u_{-1} = u_{-2} = in, y_{-1} = y_{-2} = the start value of out, clamped; out keeps
 * its start value at sample 0, as in Hopsan.
 * Check: tests/lib/signal/test_signal_blocks.c, test "low_pass_2".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_tf.h"
#include "signal_types.h"

enum { IN, OUT };
enum { PAR_OMEGA, PAR_DELTA, PAR_YMIN, PAR_YMAX };

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "",
             "filtered input; starts at the start value of out"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_OMEGA] = {"omega", "rad/s", 1000.0, 1e-12, HUGE_VAL, 0, "break frequency", NULL},
    [PAR_DELTA] = {"delta", "", 1.0, 0.0, HUGE_VAL, 0, "damping coefficient", NULL},
    [PAR_YMIN] = {"y_min", HL_UNIT_ANY, -1.5e300, -HUGE_VAL, HUGE_VAL, 0, "lower output limit",
                  NULL},
    [PAR_YMAX] = {"y_max", HL_UNIT_ANY, 1.5e300, -HUGE_VAL, HUGE_VAL, 0, "upper output limit",
                  NULL},
};
_Static_assert(HL_COUNT(params) == PAR_YMAX + 1, "params[]: one row per parameter index");

static hl_status low_pass_2_init(hl_comp *c)
{
    sig_tf2 *f = c->state;
    const double w = c->par[PAR_OMEGA], d = c->par[PAR_DELTA];
    const double lo = c->par[PAR_YMIN], hi = c->par[PAR_YMAX];
    if (lo > hi)
        return hl_comp_fail(c, HL_ERR_RANGE, "y_min", "y_min %g is above y_max %g", lo, hi);
    const double num[3] = {1.0, 0.0, 0.0}, den[3] = {1.0, 2.0 * d / w, 1.0 / (w * w)};
    const double y0 = hl_start(c, OUT, 0, HL_SIG_VALUE);
    sig_tf2_init(f, c->dt, num, den, hl_in(c, IN), y0, lo, hi);
    hl_out(c, OUT, y0);
    return HL_OK;
}

static hl_status low_pass_2_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, sig_tf2_update(c->state, hl_in(c, IN)));
    return HL_OK;
}

static int low_pass_2_max_step(const hl_comp *c, hl_step_limit *lim)
{
    /* the Tustin map puts a pole at z < 0 (ringing) for dt > 2/omega at delta = 1 */
    return hl_step_limit_lag(lim, 1.0 / c->par[PAR_OMEGA], "the time constant 1/omega");
}

const hl_type hl_type_signal_low_pass_2 = {
    .name = "signal.low_pass_2",
    .kind = HL_KIND_S,
    .summary = "second-order low-pass filter (omega, delta), output limited",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(sig_tf2),
    .init = low_pass_2_init,
    .step = low_pass_2_step,
    .equations = "G(s) = 1/(s^2/omega^2 + 2*delta*s/omega + 1), Tustin, second order; an "
                 "output beyond [y_min, y_max] is set to the limit with all stored values; "
                 "y_{-1} = y_{-2} = start value of out  [Hopsan SignalLP2Filter, "
                 "SecondOrderTransferFunction]",
    .max_step = low_pass_2_max_step,
};
