/* signal.triple_route — selects one of three inputs by a route signal (S component).
 *
 * Equations (Hopsan SignalTripleRoute):
 *   out = in1   route < limit12
 *   out = in2   limit12 <= route < limit23
 *   out = in3   route >= limit23
 * The inputs are optional: unconnected they hold their start value (default 0, settable in
 * the netlist), as Hopsan's input variables hold their in#Value. Init computes the output
 * from the inputs' initial values, as Hopsan does.
 * Check: tests/lib/signal/test_signal_blocks.c, test "triple_route".
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { IN1, IN2, IN3, ROUTE, OUT };
enum { PAR_L12, PAR_L23 };

static const hl_port_def ports[] = {
    [IN1] = {"in1", HL_DOMAIN_SIGNAL, HL_DIR_IN, HL_PORT_OPTIONAL, "",
             "passed when route < limit12"},
    [IN2] = {"in2", HL_DOMAIN_SIGNAL, HL_DIR_IN, HL_PORT_OPTIONAL, "",
             "passed when limit12 <= route < limit23"},
    [IN3] = {"in3", HL_DOMAIN_SIGNAL, HL_DIR_IN, HL_PORT_OPTIONAL, "",
             "passed when route >= limit23"},
    [ROUTE] = {"route", HL_DOMAIN_SIGNAL, HL_DIR_IN, HL_PORT_OPTIONAL, "", "input selection"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "the selected input"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_L12] = {"limit12", HL_UNIT_ANY, 0.5, -HUGE_VAL, HUGE_VAL, 0,
                 "route value between input 1 and input 2", NULL},
    [PAR_L23] = {"limit23", HL_UNIT_ANY, 1.5, -HUGE_VAL, HUGE_VAL, 0,
                 "route value between input 2 and input 3", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_L23 + 1, "params[]: one row per parameter index");

static hl_status triple_route_step(hl_comp *c, double t)
{
    (void)t;
    const double r = hl_in(c, ROUTE);
    const int port = r < c->par[PAR_L12] ? IN1 : r < c->par[PAR_L23] ? IN2 : IN3;
    hl_out(c, OUT, hl_in(c, port));
    return HL_OK;
}

static hl_status triple_route_init(hl_comp *c)
{
    return triple_route_step(c, 0.0);
}

const hl_type hl_type_signal_triple_route = {
    .name = "signal.triple_route",
    .kind = HL_KIND_S,
    .summary = "selector of three inputs by route against limit12 and limit23",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = triple_route_init,
    .step = triple_route_step,
    .equations = "out = in1 if route < limit12; in2 if limit12 <= route < limit23; in3 if "
                 "route >= limit23  [Hopsan SignalTripleRoute]",
};
