/* hydraulic.variable_pump — a variable-displacement pump with setting eps (Q component).
 *
 * Equations (Hopsan HydraulicVariableDisplacementPump, Hopsan 2.x; TLM_NOTES "Variable
 * displacement"), P1 suction, P2 delivery, q2 > 0 delivered:
 *   q2 = (eps*D_p*omega_p/(2*pi) + K_cp*(c1 - c2)) / (1 + K_cp*(Zc1 + Zc2)),
 *   q2 limited to [-c2/Zc2, c1/Zc1] (no negative pressure), q1 = -q2,
 *   p1 = c1 + Zc1*q1,  p2 = c2 + Zc2*q2,
 *   a' = a + omega_p*dt                                 shaft angle [rad]
 * i.e. q2 = eps*D_p*omega_p/(2*pi) - K_cp*(p2 - p1). eps is the displacement setting,
 * normally in [-1, 1] (negative reverses the flow); it is not clamped, as in Hopsan.
 * Hopsan's current version has no further cavitation branch; neither has this one.
 * Check: tests/lib/pumps/test_pumps.c (variable_eps, variable_eps_input).
 */
#include <math.h>

#include <hoplite/component.h>

#include "pump_tlm.h"
#include "pumps_types.h"

enum { P1, P2, OUT_A };
enum { PAR_EPS, PAR_OMEGA, PAR_D, PAR_KCP };

typedef struct {
    double a; /* shaft angle, rad */
} variable_pump_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "suction port (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "delivery port (q2 > 0 delivered)"},
    [OUT_A] = {"a", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "rad", "shaft angle, integral of omega_p"},
};
_Static_assert(HL_COUNT(ports) == OUT_A + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_EPS] = {"eps", "", 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                 "displacement setting, fraction of D_p (normally -1..1)", NULL},
    [PAR_OMEGA] = {"omega_p", "rad/s", 50.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "shaft speed",
                   NULL},
    [PAR_D] = {"D_p", "m^3/rev", 5.0e-5, 0.0, HUGE_VAL, HL_PAR_INPUT,
               "full displacement per revolution", NULL},
    [PAR_KCP] = {"K_cp", "m^3/(s*Pa)", 1.0e-12, 0.0, HUGE_VAL, HL_PAR_INPUT,
                 "leakage coefficient, q_leak = K_cp*(p2 - p1)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_KCP + 1, "params[]: one row per parameter index");

static hl_status variable_pump_init(hl_comp *c)
{
    variable_pump_state *s = c->state;
    s->a = hl_start(c, OUT_A, 0, HL_SIG_VALUE);
    hl_out(c, OUT_A, s->a);
    return HL_OK;
}

static hl_status variable_pump_step(hl_comp *c, double t)
{
    (void)t;
    variable_pump_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double w = hl_pin(c, PAR_OMEGA);
    double qg = hl_pin(c, PAR_D) * w * hl_pin(c, PAR_EPS) / PUMP_TWO_PI;
    double zc1 = n1[HL_HYD_ZC], zc2 = n2[HL_HYD_ZC];
    double q2 = pump_flow(qg, hl_pin(c, PAR_KCP), n1[HL_HYD_C], zc1, n2[HL_HYD_C], zc2);
    n1[HL_HYD_Q] = -q2;
    n1[HL_HYD_P] = n1[HL_HYD_C] - zc1 * q2;
    n2[HL_HYD_Q] = q2;
    n2[HL_HYD_P] = n2[HL_HYD_C] + zc2 * q2;
    s->a += w * c->dt;
    hl_out(c, OUT_A, s->a);
    return HL_OK;
}

const hl_type hl_type_hydraulic_variable_pump = {
    .name = "hydraulic.variable_pump",
    .kind = HL_KIND_Q,
    .summary = "variable-displacement pump, q2 = eps*D_p*omega_p/(2*pi) - K_cp*(p2 - p1)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(variable_pump_state),
    .init = variable_pump_init,
    .step = variable_pump_step,
    .equations = "q2 = (eps*D_p*omega_p/(2*pi) + K_cp*(c1 - c2))/(1 + K_cp*(Zc1 + Zc2)), "
                 "limited to [-c2/Zc2, c1/Zc1]; q1 = -q2; p = c + Zc*q; a += omega_p*dt  "
                 "[Hopsan HydraulicVariableDisplacementPump]",
};
