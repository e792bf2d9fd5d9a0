/* hydraulic.multi_pressure_source — an ideal pressure source whose port takes any number of
 * connections (C component).
 *
 * Equations (Hopsan HydraulicMultiPressureSourceC): at every connection k of MP
 *   c_k = p,  Zc_k = 0,
 * so each Q component connected sees p whatever flow it draws. p may follow a signal.
 * init() also writes p into each node's pressure (Hopsan overrides the start value).
 * Check: tests/lib/actuators/test_actuators.c (multi_sources).
 */
#include <math.h>

#include <hoplite/component.h>

#include "actuators_types.h"

enum { MP };
enum { PAR_P };

static const hl_port_def ports[] = {
    [MP] = {"MP", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_MULTI, NULL,
            "outlets at pressure p (any number, one node each)"},
};
_Static_assert(HL_COUNT(ports) == MP + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_P] = {"p", "Pa", 1.0e5, 0.0, HUGE_VAL, HL_PAR_INPUT, "set pressure (absolute)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_P + 1, "params[]: one row per parameter index");

static hl_status mps_step(hl_comp *c, double t)
{
    (void)t;
    double p = hl_pin(c, PAR_P);
    for (int k = 0; k < hl_port_n(c, MP); k++) {
        double *nd = hl_port_k(c, MP, k);
        nd[HL_HYD_C] = p;
        nd[HL_HYD_ZC] = 0.0;
    }
    return HL_OK;
}

static hl_status mps_init(hl_comp *c)
{
    double p = hl_pin(c, PAR_P);
    for (int k = 0; k < hl_port_n(c, MP); k++)
        hl_port_k(c, MP, k)[HL_HYD_P] = p;
    if (!hl_pin_live(c, PAR_P))
        hl_comp_set_constant(c); /* c and Zc never change */
    return mps_step(c, 0.0);
}

const hl_type hl_type_hydraulic_multi_pressure_source = {
    .name = "hydraulic.multi_pressure_source",
    .kind = HL_KIND_C,
    .summary = "ideal pressure source with any number of connections at MP, c = p, Zc = 0",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = mps_init,
    .step = mps_step,
    .equations = "c_k = p; Zc_k = 0 at every connection k  [Hopsan HydraulicMultiPressureSourceC]",
};
