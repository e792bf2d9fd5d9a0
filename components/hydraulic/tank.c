/* hydraulic.tank — a reservoir at constant pressure (C component).
 *
 * Equations (Hopsan HydraulicTankC; TLM_NOTES "Components"):
 *   c_k = p,  Zc_k = 0   at every connection k of P1,
 * with p a constant (default 1 bar absolute). init() also sets the node pressure to p, as
 * Hopsan overrides the start value. c and Zc, which nothing else writes, never change, so
 * init declares the tank constant and the kernel does not step it (hl_comp_set_constant).
 * P1 takes any number of connections, one node each (as hydraulic.multi_tank's MP); with one
 * it is named as a single port, tank.P1 (HL_PORT_PLAIN_ONE).
 * Check: tests/components/test_hydraulic.c (sign_orifice, laminar_series, tank_many).
 */
#include <math.h>

#include <hoplite/component.h>

#include "hydraulic_types.h"

enum { P1 };
enum { PAR_P };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_MULTI | HL_PORT_PLAIN_ONE, NULL,
            "tank connection (any number, one node each)"},
};
_Static_assert(HL_COUNT(ports) == P1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_P] = {"p", "Pa", 1.0e5, 0.0, HUGE_VAL, 0, "tank pressure (absolute)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_P + 1, "params[]: one row per parameter index");

static hl_status tank_step(hl_comp *c, double t)
{
    (void)t;
    for (int k = 0; k < hl_port_n(c, P1); k++) {
        double *n = hl_port_k(c, P1, k);
        n[HL_HYD_C] = c->par[PAR_P];
        n[HL_HYD_ZC] = 0.0;
    }
    return HL_OK;
}

static hl_status tank_init(hl_comp *c)
{
    for (int k = 0; k < hl_port_n(c, P1); k++)
        hl_port_k(c, P1, k)[HL_HYD_P] = c->par[PAR_P];
    hl_comp_set_constant(c); /* p is a plain parameter: c and Zc never change */
    return tank_step(c, 0.0);
}

const hl_type hl_type_hydraulic_tank = {
    .name = "hydraulic.tank",
    .kind = HL_KIND_C,
    .summary = "tank (reservoir) at constant pressure p, c = p, Zc = 0",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = tank_init,
    .step = tank_step,
    .equations = "c_k = p; Zc_k = 0 at every connection k (p constant)  [Hopsan HydraulicTankC]",
};
