/* hydraulic.pressure_source — an ideal pressure source (C component).
 *
 * Equations (Hopsan HydraulicPressureSourceC; TLM_NOTES "Components"):
 *   c_k = p,  Zc_k = 0   at every connection k of P1,
 * so each Q component connected sees p whatever flow it draws. p may follow a signal (the
 * input port "p"). init() also writes the node pressure, so that the first sample holds p.
 * P1 takes any number of connections, one node each (as hydraulic.multi_pressure_source's
 * MP); with one it is named as a single port, src.P1 (HL_PORT_PLAIN_ONE).
 * Check: tests/components/test_hydraulic.c (laminar_dp, sensor_input, tank_many).
 */
#include <math.h>

#include <hoplite/component.h>

#include "hydraulic_types.h"

enum { P1 };
enum { PAR_P };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_MULTI | HL_PORT_PLAIN_ONE, NULL,
            "outlet at pressure p (any number of connections, one node each)"},
};
_Static_assert(HL_COUNT(ports) == P1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_P] = {"p", "Pa", 1.0e5, 0.0, HUGE_VAL, HL_PAR_INPUT, "set pressure (absolute)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_P + 1, "params[]: one row per parameter index");

static hl_status psource_step(hl_comp *c, double t)
{
    (void)t;
    double p = hl_pin(c, PAR_P);
    for (int k = 0; k < hl_port_n(c, P1); k++) {
        double *n = hl_port_k(c, P1, k);
        n[HL_HYD_C] = p;
        n[HL_HYD_ZC] = 0.0;
    }
    return HL_OK;
}

static hl_status psource_init(hl_comp *c)
{
    for (int k = 0; k < hl_port_n(c, P1); k++)
        hl_port_k(c, P1, k)[HL_HYD_P] = hl_pin(c, PAR_P);
    if (!hl_pin_live(c, PAR_P))
        hl_comp_set_constant(c); /* c and Zc never change */
    return psource_step(c, 0.0);
}

const hl_type hl_type_hydraulic_pressure_source = {
    .name = "hydraulic.pressure_source",
    .kind = HL_KIND_C,
    .summary = "ideal pressure source, c = p, Zc = 0",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = psource_init,
    .step = psource_step,
    .equations = "c_k = p; Zc_k = 0 at every connection k  [Hopsan HydraulicPressureSourceC]",
};
