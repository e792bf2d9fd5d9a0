/* hydraulic.multi_tank — a tank whose port takes any number of connections (C component).
 *
 * Equations (Hopsan HydraulicMultiTankC): at every connection k of MP
 *   c_k = p,  Zc_k = 0,
 * with p a constant (default 1 bar absolute). init() writes p into each node's pressure and
 * wave variable (Hopsan overrides the start values); the step rewrites the same values.
 * Check: tests/lib/actuators/test_actuators.c (multi_sources).
 */
#include <math.h>

#include <hoplite/component.h>

#include "actuators_types.h"

enum { MP };
enum { PAR_P };

static const hl_port_def ports[] = {
    [MP] = {"MP", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_MULTI, NULL,
            "connections to the tank (any number, one node each)"},
};
_Static_assert(HL_COUNT(ports) == MP + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_P] = {"p", "Pa", 1.0e5, 0.0, HUGE_VAL, 0, "tank pressure (absolute)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_P + 1, "params[]: one row per parameter index");

static hl_status mtank_step(hl_comp *c, double t)
{
    (void)t;
    double p = c->par[PAR_P];
    for (int k = 0; k < hl_port_n(c, MP); k++) {
        double *nd = hl_port_k(c, MP, k);
        nd[HL_HYD_C] = p;
        nd[HL_HYD_ZC] = 0.0;
    }
    return HL_OK;
}

static hl_status mtank_init(hl_comp *c)
{
    for (int k = 0; k < hl_port_n(c, MP); k++)
        hl_port_k(c, MP, k)[HL_HYD_P] = c->par[PAR_P];
    hl_comp_set_constant(c); /* p is a plain parameter: c and Zc never change */
    return mtank_step(c, 0.0);
}

const hl_type hl_type_hydraulic_multi_tank = {
    .name = "hydraulic.multi_tank",
    .kind = HL_KIND_C,
    .summary = "tank with any number of connections at MP, c = p, Zc = 0",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = mtank_init,
    .step = mtank_step,
    .equations = "c_k = p; Zc_k = 0 at every connection k  [Hopsan HydraulicMultiTankC]",
};
