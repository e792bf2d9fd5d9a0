/* signal.divide — quotient of two signals (S component).
 *
 * Equation (Hopsan SignalDivide): out = in1 / in2.
 * Division by zero: in a step it stops the run with HL_ERR_NUMERIC naming in2 (Hopsan stops
 * the simulation with an error too); the output is left at its last value, never Inf or NaN.
 * At initialise, like Hopsan, in2 = 0 only gives a warning and out = 0: inputs often start
 * at 0 before their sources have run a step. A finite quotient that overflows (in2 tiny)
 * stops the run the same way, naming out. Both inputs must be connected.
 * Check: tests/signal/test_signal.c, tests "arithmetic" and "divide_by_zero".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN1, IN2, OUT };

static const hl_port_def ports[] = {
    [IN1] = {"in1", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "dividend"},
    [IN2] = {"in2", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "divisor (must not be 0 during the run)"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "in1 / in2"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status divide_init(hl_comp *c)
{
    const double a = hl_in(c, IN1), b = hl_in(c, IN2);
    if (b == 0.0) {
        hl_comp_warn(c, "in2", "division by zero at initialise (in1 = %g, in2 = 0); the "
                                "output starts at 0", a);
        hl_out(c, OUT, 0.0);
        return HL_OK;
    }
    hl_out(c, OUT, a / b);
    return HL_OK;
}

static hl_status divide_step(hl_comp *c, double t)
{
    (void)t;
    const double a = hl_in(c, IN1), b = hl_in(c, IN2);
    if (b == 0.0)
        return hl_comp_fail(c, HL_ERR_NUMERIC, "in2",
                            "division by zero: in2 = 0 (in1 = %g); check the signal feeding "
                            "in2", a);
    const double q = a / b;
    if (!isfinite(q))
        return hl_comp_fail(c, HL_ERR_NUMERIC, "out",
                            "quotient is not finite: in1 = %g, in2 = %g", a, b);
    hl_out(c, OUT, q);
    return HL_OK;
}

const hl_type hl_type_signal_divide = {
    .name = "signal.divide",
    .kind = HL_KIND_S,
    .summary = "quotient of two signals: out = in1 / in2 (in2 = 0 stops the run)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = 0,
    .init = divide_init,
    .step = divide_step,
    .equations = "out = in1 / in2; in2 = 0 during the run is an error (HL_ERR_NUMERIC), at "
                 "initialise a warning with out = 0  [Hopsan SignalDivide]",
};
