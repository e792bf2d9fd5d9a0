/* hydraulic.laminar_orifice — a laminar restriction q = Kc*(p1 - p2) (Q component).
 *
 * Equations (Hopsan HydraulicLaminarOrifice; TLM_NOTES "Components"):
 *   q2 = Kc*(c1 - c2) / (1 + Kc*(Zc1 + Zc2)),  q1 = -q2,
 *   p1 = c1 + Zc1*q1,  p2 = c2 + Zc2*q2,
 * with the cavitation guard of hoplite/tlm.h. q2 > 0 when the flow goes from P1 to P2 (out of
 * the orifice into whatever C component sits at P2, node.h). Kc may follow a signal (the
 * input port "Kc"), as Hopsan's input variable does; the law uses |Kc|, as Hopsan 2.x does
 * (fabs(Kc)), so a signal that goes negative does not turn the orifice into a pump. Like
 * Hopsan, init() does no step: the flows keep their start values until the first step.
 * Check: tests/components/test_hydraulic.c (laminar_dp, laminar_series, sign_orifice).
 */
#include <math.h>

#include <hoplite/component.h>
#include <hoplite/tlm.h>

#include "hydraulic_types.h"

enum { P1, P2 };
enum { PAR_KC };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "inlet (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "outlet (q2 > 0 for flow P1 -> P2)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_KC] = {"Kc", "m^3/(s*Pa)", 1.0e-11, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "pressure-flow coefficient q/(p1 - p2)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_KC + 1, "params[]: one row per parameter index");

static hl_status laminar_init(hl_comp *c)
{
    (void)c;
    return HL_OK;
}

static hl_status laminar_step(hl_comp *c, double t)
{
    (void)t;
    hl_hyd_restriction(hl_hyd_laminar_flow, fabs(hl_pin(c, PAR_KC)), hl_port(c, P1),
                       hl_port(c, P2));
    return HL_OK;
}

const hl_type hl_type_hydraulic_laminar_orifice = {
    .name = "hydraulic.laminar_orifice",
    .kind = HL_KIND_Q,
    .summary = "laminar orifice, q = Kc*(p1 - p2)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = laminar_init,
    .step = laminar_step,
    .equations = "q2 = |Kc|*(c1 - c2)/(1 + |Kc|*(Zc1 + Zc2)); q1 = -q2; p1 = c1 + Zc1*q1; "
                 "p2 = c2 + Zc2*q2; a port whose p < 0 is solved again with c = Zc = 0 and "
                 "p clamped >= 0  [Hopsan HydraulicLaminarOrifice]",
};
