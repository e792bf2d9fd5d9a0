/* signal.integrator — trapezoidal integrator (S component).
 *
 * Equation (Hopsan SignalIntegrator2, its Integrator utility; TLM_NOTES "integrators are
 * trapezoidal"), with u the input and y the output at step n:
 *   y_n = y_{n-1} + dt/2 * (u_n + u_{n-1})
 * y_0 is the start value of the output port (netlist start value on "out", default 0);
 * u_0 is the input's value at initialise. The output depends on the input of the same step
 * (feed-through), so an integrator does not break an algebraic loop.
 * Unit: the output is the time integral of the input, i.e. the input's unit times s; signal
 * ports here carry no unit ("").
 * Check: tests/signal/test_signal.c, test "step_integrator" (a step gives the exact ramp).
 */
#include <hoplite/component.h>

#include "signal_types.h"

enum { IN, OUT };

typedef struct {
    double y; /* output at the previous step */
    double u; /* input at the previous step */
} integrator_state;

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "signal to integrate"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "",
             "time integral of in; starts at the start value of out"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status integrator_init(hl_comp *c)
{
    integrator_state *s = c->state;
    s->y = hl_start(c, OUT, 0, HL_SIG_VALUE);
    s->u = hl_in(c, IN);
    hl_out(c, OUT, s->y);
    return HL_OK;
}

static hl_status integrator_step(hl_comp *c, double t)
{
    (void)t;
    integrator_state *s = c->state;
    const double u = hl_in(c, IN);
    s->y += 0.5 * c->dt * (u + s->u);
    s->u = u;
    hl_out(c, OUT, s->y);
    return HL_OK;
}

const hl_type hl_type_signal_integrator = {
    .name = "signal.integrator",
    .kind = HL_KIND_S,
    .summary = "trapezoidal integrator; starts at the start value of out",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = sizeof(integrator_state),
    .init = integrator_init,
    .step = integrator_step,
    .equations = "y_n = y_{n-1} + dt/2*(u_n + u_{n-1}), y_0 = start value of out, u_0 = in at "
                 "initialise  [Hopsan SignalIntegrator2, trapezoidal]",
};
