/* hydraulic.fixed_pump — a fixed-displacement pump driven at speed n_p (Q component).
 *
 * Equations (Hopsan HydraulicFixedDisplacementPump, Hopsan 2.x; TLM_NOTES "Fixed
 * displacement pump"), P1 the suction port, P2 the delivery port, q2 > 0 delivered:
 *   qg = eta_v(p2 - p1) * D_p*n_p/(2*pi)                 geometric flow [m^3/s]
 *   q2 = (qg + C_lp*(c1 - c2)) / (1 + C_lp*(Zc1 + Zc2))  i.e. q2 = qg - C_lp*(p2 - p1)
 *   q2 limited to [-c2/Zc2, c1/Zc1] (no negative pressure), q1 = -q2,
 *   p1 = c1 + Zc1*q1,  p2 = c2 + Zc2*q2,
 *   a' = a + n_p*dt                                     shaft angle [rad]
 * Cavitation guard as Hopsan's: if p1 or p2 still comes out negative, that side's c and Zc
 * are set to zero and q2 is solved again; p1 is then recomputed with the first q1 (as
 * Hopsan does), a side with p <= 0 is clamped to 0 and q2 kept from pushing it further.
 * D_p is in m^3/rev (per revolution), n_p in rad/s, hence the 2*pi. The angle a starts at 0
 * whatever its start value, as Hopsan's initialize() sets it.
 * hoplite extension (off by default): eta_v, the volumetric efficiency as a table over the
 * pressure rise p2 - p1 (pump_tlm.h); the pressure rise is that of the previous step (the
 * node pressures before this step writes them), as the efficiency of an explicit step.
 * With eta_v empty, eta_v = 1 and the pump is Hopsan's.
 * Check: tests/lib/pumps/test_pumps.c (fixed_flow, fixed_orifice, fixed_speed_input,
 * fixed_efficiency, fixed_efficiency_errors).
 */
#include <math.h>

#include <hoplite/component.h>
#include <hoplite/tlm.h>

#include "pump_tlm.h"
#include "pumps_types.h"

enum { P1, P2, OUT_A };
enum { PAR_N, PAR_D, PAR_CLP, PAR_ETA };

typedef struct {
    double a;            /* shaft angle, rad */
    pump_eff_table eff;  /* eta_v over p2 - p1; n = 0: off */
} fixed_pump_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "suction port (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "delivery port (q2 > 0 delivered)"},
    [OUT_A] = {"a", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "rad", "shaft angle, integral of n_p"},
};
_Static_assert(HL_COUNT(ports) == OUT_A + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_N] = {"n_p", "rad/s", 250.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "shaft speed", NULL},
    [PAR_D] = {"D_p", "m^3/rev", 5.0e-5, 0.0, HUGE_VAL, HL_PAR_INPUT, "displacement per revolution",
               NULL},
    [PAR_CLP] = {"C_lp", "m^3/(s*Pa)", 1.0e-12, 0.0, HUGE_VAL, HL_PAR_INPUT,
                 "leakage coefficient, q_leak = C_lp*(p2 - p1)", NULL},
    [PAR_ETA] =
        {"eta_v", "", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_TEXT,
         "volumetric efficiency table \"dp eta; dp eta; ...\" (dp = p2 - p1 in Pa); empty = 1", ""},
};
_Static_assert(HL_COUNT(params) == PAR_ETA + 1, "params[]: one row per parameter index");

static hl_status fixed_pump_init(hl_comp *c)
{
    fixed_pump_state *s = c->state;
    const char *what = "";
    int e = pump_eff_parse(hl_text(c, PAR_ETA), &s->eff, &what);
    if (e != 0)
        return hl_comp_fail(c, HL_ERR_INIT, "eta_v", "bad efficiency table '%s': %s",
                            hl_text(c, PAR_ETA), what);
    s->a = 0.0; /* Hopsan's initialize() sets a = 0 whatever its start value */
    hl_out(c, OUT_A, s->a);
    return HL_OK;
}

static hl_status fixed_pump_step(hl_comp *c, double t)
{
    (void)t;
    fixed_pump_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double n = hl_pin(c, PAR_N);
    double clp = hl_pin(c, PAR_CLP);
    double eta = pump_eff_lookup(&s->eff, n2[HL_HYD_P] - n1[HL_HYD_P]);
    double qg = eta * hl_pin(c, PAR_D) * n / PUMP_TWO_PI;

    double c1 = n1[HL_HYD_C], zc1 = n1[HL_HYD_ZC];
    double c2 = n2[HL_HYD_C], zc2 = n2[HL_HYD_ZC];
    double q2 = pump_flow(qg, clp, c1, zc1, c2, zc2);
    double q1 = -q2;
    double p1 = c1 + zc1 * q1;
    double p2 = c2 + zc2 * q2;
    if (hl_hyd_vacuum(p1, p2, &c1, &zc1, &c2, &zc2)) {
        q2 = (qg + clp * (c1 - c2)) / ((zc1 + zc2) * clp + 1.0);
        p1 = c1 + zc1 * q1; /* Hopsan: the first q1 */
        p2 = c2 + zc2 * q2;
        if (p1 <= 0.0) {
            p1 = 0.0;
            if (q2 > 0.0)
                q2 = 0.0;
        }
        if (p2 <= 0.0) {
            p2 = 0.0;
            if (q2 < 0.0)
                q2 = 0.0;
        }
        q1 = -q2;
    }
    n1[HL_HYD_P] = p1;
    n1[HL_HYD_Q] = q1;
    n2[HL_HYD_P] = p2;
    n2[HL_HYD_Q] = q2;
    s->a += n * c->dt;
    hl_out(c, OUT_A, s->a);
    return HL_OK;
}

const hl_type hl_type_hydraulic_fixed_pump = {
    .name = "hydraulic.fixed_pump",
    .kind = HL_KIND_Q,
    .summary = "fixed-displacement pump, q2 = eta_v*D_p*n_p/(2*pi) - C_lp*(p2 - p1)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(fixed_pump_state),
    .init = fixed_pump_init,
    .step = fixed_pump_step,
    .equations = "qg = eta_v(p2 - p1)*D_p*n_p/(2*pi); q2 = (qg + C_lp*(c1 - c2))/(1 + "
                 "C_lp*(Zc1 + Zc2)), limited to [-c2/Zc2, c1/Zc1]; q1 = -q2; p = c + Zc*q; "
                 "cavitation guard; a += n_p*dt; eta_v = 1 unless a table is given  "
                 "[Hopsan HydraulicFixedDisplacementPump]",
};
