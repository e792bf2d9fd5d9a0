/* signal.transfer_function — first-order transfer function (a_1*s + a_0)/(b_1*s + b_0) (S).
 *
 * Equations (Hopsan SignalFirstOrderTransferFunction on FirstOrderTransferFunction),
 * Tustin (signal_tf.h):
 *   y_n = ((a_0*dt + 2*a_1)*u_n + (a_0*dt - 2*a_1)*u_{n-1} - (b_0*dt - 2*b_1)*y_{n-1})
 *         / (b_0*dt + 2*b_1)
 * No output limits (Hopsan's defaults, +-1.5e300). The coefficients take any unit (a_1 and
 * b_1 multiply s, so they are naturally in s when a_0, b_0 are dimensionless). Init fails
 * when b_0*dt + 2*b_1 = 0. Init: u_{-1} = in, y_{-1} = the start value of out; out keeps
 * its start value at sample 0, as in Hopsan.
 * Check: tests/lib/signal/test_signal_blocks.c, test "transfer_function".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_tf.h"
#include "signal_types.h"

enum { IN, OUT };
enum { PAR_A1, PAR_A0, PAR_B1, PAR_B0 };

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "",
             "filtered input; starts at the start value of out"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_A1] = {"a_1", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, 0, "numerator coefficient of s",
                NULL},
    [PAR_A0] = {"a_0", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, 0, "numerator constant coefficient",
                NULL},
    [PAR_B1] = {"b_1", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, 0, "denominator coefficient of s",
                NULL},
    [PAR_B0] = {"b_0", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, 0, "denominator constant coefficient",
                NULL},
};
_Static_assert(HL_COUNT(params) == PAR_B0 + 1, "params[]: one row per parameter index");

static hl_status transfer_function_init(hl_comp *c)
{
    sig_tf1 *f = c->state;
    const double num[2] = {c->par[PAR_A0], c->par[PAR_A1]};
    const double den[2] = {c->par[PAR_B0], c->par[PAR_B1]};
    const double y0 = hl_start(c, OUT, 0, HL_SIG_VALUE);
    if (!sig_tf1_init(f, c->dt, num, den, hl_in(c, IN), y0, -1.5e300, 1.5e300))
        return hl_comp_fail(c, HL_ERR_RANGE, "b_1",
                            "b_0*dt + 2*b_1 = 0 (b_0 = %g, b_1 = %g, dt = %g): the discrete "
                            "filter has no causal update",
                            den[0], den[1], c->dt);
    hl_out(c, OUT, y0);
    return HL_OK;
}

static hl_status transfer_function_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, sig_tf1_update(c->state, hl_in(c, IN)));
    return HL_OK;
}

const hl_type hl_type_signal_transfer_function = {
    .name = "signal.transfer_function",
    .kind = HL_KIND_S,
    .summary = "first-order transfer function (a_1*s + a_0)/(b_1*s + b_0)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(sig_tf1),
    .init = transfer_function_init,
    .step = transfer_function_step,
    .equations = "G(s) = (a_1*s + a_0)/(b_1*s + b_0), Tustin: y_n = ((a_0*dt + 2*a_1)*u_n + "
                 "(a_0*dt - 2*a_1)*u_{n-1} - (b_0*dt - 2*b_1)*y_{n-1})/(b_0*dt + 2*b_1); "
                 "y_{-1} = start value of out  [Hopsan SignalFirstOrderTransferFunction]",
};
