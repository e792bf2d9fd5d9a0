/* signal.constant — a constant signal, and signal.input — a signal an embedding program
 * sets between steps (S components).
 *
 * Equation (Hopsan SignalConstant): out = y. Hopsan's block has no input variable; y is a
 * plain parameter, evaluated once at initialise. The output is written at init (so sample 0
 * holds y, over any start value set on the node), and init declares it constant, so the
 * kernel does not step the block (hl_comp_set_constant).
 * signal.input is the same block under the name that says what it is for: in a netlist run
 * it is the constant y; a program that steps the model sets its output between steps with
 * hl_model_variable_set (hoplite/embed.h), which the kernel allows for exactly the outputs
 * of blocks it does not step, as nothing else writes them.
 * Check: tests/signal/test_signal.c, test "sources"; tests/unit/test_embed.c.
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { OUT };
enum { PAR_Y };

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, HL_UNIT_ANY, "the constant value y"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_Y] = {"y", HL_UNIT_ANY, 1.0, -HUGE_VAL, HUGE_VAL, 0, "constant value", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_Y + 1, "params[]: one row per parameter index");

static hl_status constant_init(hl_comp *c)
{
    hl_out(c, OUT, c->par[PAR_Y]);
    hl_comp_set_constant(c); /* y is a plain parameter */
    return HL_OK;
}

static hl_status constant_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, c->par[PAR_Y]);
    return HL_OK;
}

static const hl_port_def input_ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, HL_UNIT_ANY,
             "y, or the value an embedding program set (hl_model_variable_set)"},
};
_Static_assert(HL_COUNT(input_ports) == OUT + 1, "input_ports[]: one row per port index");

static const hl_param_def input_params[] = {
    [PAR_Y] = {"y", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, 0, "value until a program sets it",
               NULL},
};
_Static_assert(HL_COUNT(input_params) == PAR_Y + 1, "input_params[]: one row per parameter index");

const hl_type hl_type_signal_input = {
    .name = "signal.input",
    .kind = HL_KIND_S,
    .summary = "signal set between steps by a program that embeds the model; y until then",
    .ports = input_ports,
    .nports = HL_COUNT(input_ports),
    .params = input_params,
    .nparams = HL_COUNT(input_params),
    .state_size = 0,
    .init = constant_init,
    .step = constant_step,
    .equations = "out = y at init; then what hl_model_variable_set writes (hoplite/embed.h)",
};

const hl_type hl_type_signal_constant = {
    .name = "signal.constant",
    .kind = HL_KIND_S,
    .summary = "constant signal y",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = constant_init,
    .step = constant_step,
    .equations = "out = y  [Hopsan SignalConstant]",
};
