/* hydraulic.turbulent_orifice — a sharp-edged orifice q = Cq*A*sqrt(2*dp/rho) (Q component).
 *
 * Equations (Hopsan HydraulicTurbulentOrifice with TurbulentFlowFunction; TLM_NOTES
 * "Common discretisations"):
 *   Ks = Cq*|A|*sqrt(2/rho)                                         [m^3/(s*Pa^0.5)]
 *   K  = Ks*(Zc1 + Zc2)
 *   q2 =  Ks*(sqrt(c1 - c2 + K^2/4) - K/2)  if c1 > c2, mirrored otherwise,  q1 = -q2,
 *   p1 = c1 + Zc1*q1,  p2 = c2 + Zc2*q2,
 * which is the exact solution of q2 = Ks*sqrt(p1 - p2) with p1 = c1 - Zc1*q2 and
 * p2 = c2 + Zc2*q2; cavitation guard of hoplite/tlm.h. A, Cq and rho may follow signals.
 * Like Hopsan, init() does one step so that the first sample holds the start flow.
 * Default rho: 870 kg/m^3 as TLM_NOTES gives it (Hopsan's table says 890).
 * Check: tests/components/test_hydraulic.c (turbulent_dp, turbulent_series).
 */
#include <math.h>

#include <hoplite/component.h>
#include <hoplite/tlm.h>

#include "hydraulic_types.h"

enum { P1, P2 };
enum { PAR_A, PAR_CQ, PAR_RHO };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "inlet (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "outlet (q2 > 0 for flow P1 -> P2)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_A] = {"A", "m^2", 1.0e-5, 0.0, HUGE_VAL, HL_PAR_INPUT, "opening area", NULL},
    [PAR_CQ] = {"Cq", "", 0.67, 0.0, HUGE_VAL, HL_PAR_INPUT, "flow (discharge) coefficient", NULL},
    [PAR_RHO] = {"rho", "kg/m^3", 870.0, 1e-6, HUGE_VAL, HL_PAR_INPUT, "oil density", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_RHO + 1, "params[]: one row per parameter index");

static hl_status turbulent_step(hl_comp *c, double t)
{
    (void)t;
    double ks = hl_pin(c, PAR_CQ) * fabs(hl_pin(c, PAR_A)) * sqrt(2.0 / hl_pin(c, PAR_RHO));
    hl_hyd_restriction(hl_hyd_turbulent_flow, ks, hl_port(c, P1), hl_port(c, P2));
    return HL_OK;
}

static hl_status turbulent_init(hl_comp *c)
{
    return turbulent_step(c, 0.0);
}

const hl_type hl_type_hydraulic_turbulent_orifice = {
    .name = "hydraulic.turbulent_orifice",
    .kind = HL_KIND_Q,
    .summary = "turbulent orifice, q = Cq*A*sqrt(2*(p1 - p2)/rho)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = turbulent_init,
    .step = turbulent_step,
    .equations = "Ks = Cq*|A|*sqrt(2/rho); K = Ks*(Zc1 + Zc2); q2 = Ks*(sqrt(c1 - c2 + K^2/4) "
                 "- K/2) if c1 > c2, else -Ks*(sqrt(c2 - c1 + K^2/4) - K/2); q1 = -q2; "
                 "p = c + Zc*q; cavitation guard as the laminar orifice  "
                 "[Hopsan HydraulicTurbulentOrifice, TurbulentFlowFunction]",
};
