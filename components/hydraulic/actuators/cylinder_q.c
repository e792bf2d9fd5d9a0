/* hydraulic.cylinder_q — a cylinder of Q type with its own inertia load (Q component).
 *
 * Model (Hopsan HydraulicCylinderQ): the piston and load (mass m_l, viscous friction B_p of
 * the piston and B_l of the load, spring k_l to x3 = 0) move under the chamber forces and the
 * line at P3; x3 in [0, s_l] is the extension, v3 > 0 extends (P3's node gets v3 > 0 flowing
 * into its C component, node.h). The chambers' lines give the impedance
 *   cx1 = A_1*c1 - A_2*c2,   Zx1 = A_1^2*Zc1 + A_2^2*Zc2
 * (the wave variables unclamped: later Hopsan sources clamp them at 0, but the Hopsan
 * version of the validation case hydraulic-cylinder-q-test-2 does not, and hoplite matches
 * its reference within 4.3e-6 so)
 *   m_l*x3'' + (B_l + B_p + Zx1 + Zx3)*x3' + k_l*x3 = cx1 - cx3
 * discretised as Hopsan does, with bilinear (Tustin) filters whose damping term is refreshed
 * every step:
 *   x3 = (cx1 - cx3) / (m_l s^2 + b s + k_l),   limited to [0, s_l]
 *   v3 = (cx1 - cx3 - k_l*x3) / (m_l s + b),    b = B_l + B_p + Zx1 + Zx3
 * When x3 is at a limit, v3 = 0 and the velocity filter restarts from rest (its input and
 * output history 0); the position filter stores the limited value (SecondOrderTransferFunction).
 * Outputs: F3 = cx3 + Zx3*v3, q1 = -A_1*v3, q2 = A_2*v3, p = c + Zc*q clamped at >= 0
 * (cavitation), x3, v3, and me = m_l at P3 (for C components that need the load's mass).
 * Initialise: position filter from the start x3 (clamped) with zero input history, velocity
 * filter output history v3 from the start velocity.
 * Check: tests/lib/actuators/test_actuators.c (cyl_q); Hopsan's hydraulic-cylinder-q-test-2.
 */
#include <math.h>

#include <hoplite/component.h>
#include <hoplite/tlm.h>

#include "actuators_types.h"

enum { P1, P2, P3 };
enum { PAR_A1, PAR_A2, PAR_BP, PAR_BL, PAR_KL, PAR_ML, PAR_SL };

typedef struct {
    double xu1, xu2, xy1, xy2; /* position filter input (N) and output (m) history */
    double vu1, vy1;           /* velocity filter input (N) and output (m/s) history */
} cylq_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "chamber 1 (pressure extends, x3 -> s_l)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "chamber 2 (pressure retracts, x3 -> 0)"},
    [P3] = {"P3", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL,
            "rod (x3 in [0, s_l] extension, v3 > 0 extends)"},
};
_Static_assert(HL_COUNT(ports) == P3 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_A1] = {"A_1", "m^2", 0.0001, 0.0, HUGE_VAL, HL_PAR_INPUT, "piston area 1", NULL},
    [PAR_A2] = {"A_2", "m^2", 0.0001, 0.0, HUGE_VAL, HL_PAR_INPUT, "piston area 2 (annulus)", NULL},
    [PAR_BP] = {"B_p", "N*s/m", 0.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "viscous friction of the piston",
                NULL},
    [PAR_BL] = {"B_l", "N*s/m", 0.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "viscous friction of the load",
                NULL},
    [PAR_KL] = {"k_l", "N/m", 100.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "stiffness of the load (towards x3 = 0)", NULL},
    [PAR_ML] = {"m_l", "kg", 0.05, 1e-12, HUGE_VAL, 0, "inertia of the load (with the piston)",
                NULL},
    [PAR_SL] = {"s_l", "m", 0.01, 0.0, HUGE_VAL, 0, "stroke", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_SL + 1, "params[]: one row per parameter index");

static hl_status cylq_init(hl_comp *c)
{
    cylq_state *s = c->state;
    double *m3 = hl_port(c, P3);
    double x3 = m3[HL_MEC_X], sl = c->par[PAR_SL];
    if (x3 > sl)
        x3 = sl;
    if (x3 < 0.0)
        x3 = 0.0;
    s->xu1 = s->xu2 = 0.0;
    s->xy1 = s->xy2 = x3;
    s->vu1 = 0.0;
    s->vy1 = m3[HL_MEC_V];
    m3[HL_MEC_ME] = c->par[PAR_ML];
    return HL_OK;
}

static hl_status cylq_step(hl_comp *c, double t)
{
    (void)t;
    cylq_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2), *m3 = hl_port(c, P3);
    const double T = c->dt, m = c->par[PAR_ML], sl = c->par[PAR_SL];
    double a1 = hl_pin(c, PAR_A1), a2 = hl_pin(c, PAR_A2), kl = hl_pin(c, PAR_KL);
    double c1 = n1[HL_HYD_C], zc1 = n1[HL_HYD_ZC], c2 = n2[HL_HYD_C], zc2 = n2[HL_HYD_ZC];
    double cx3 = m3[HL_MEC_C], zx3 = m3[HL_MEC_ZC];

    double cx1 = a1 * c1 - a2 * c2;
    double zx1 = a1 * a1 * zc1 + a2 * a2 * zc2;
    double b = hl_pin(c, PAR_BL) + hl_pin(c, PAR_BP) + zx1 + zx3;
    double u = cx1 - cx3;

    /* x3 = u/(m s^2 + b s + kl), bilinear; the output history keeps the limited value */
    double kt2 = kl * T * T;
    double x3 = (T * T * (u + 2.0 * s->xu1 + s->xu2) - (2.0 * kt2 - 8.0 * m) * s->xy1 -
                 (kt2 - 2.0 * b * T + 4.0 * m) * s->xy2) /
                (kt2 + 2.0 * b * T + 4.0 * m);
    int sat = 0;
    if (x3 >= sl) {
        x3 = sl;
        sat = 1;
    } else if (x3 <= 0.0) {
        x3 = 0.0;
        sat = 1;
    }
    s->xu2 = s->xu1;
    s->xu1 = u;
    s->xy2 = s->xy1;
    s->xy1 = x3;

    double v3;
    if (sat) {
        s->vu1 = 0.0;
        s->vy1 = 0.0;
        v3 = 0.0;
    } else {
        /* v3 = w/(m s + b), bilinear, w = u - kl*x3 */
        double w = u - kl * x3;
        v3 = (T * (w + s->vu1) - (b * T - 2.0 * m) * s->vy1) / (b * T + 2.0 * m);
        s->vu1 = w;
        s->vy1 = v3;
    }

    double q1 = -a1 * v3, q2 = a2 * v3;
    double p1 = c1 + zc1 * q1, p2 = c2 + zc2 * q2;
    n1[HL_HYD_P] = hl_hyd_clamp0(p1);
    n1[HL_HYD_Q] = q1;
    n2[HL_HYD_P] = hl_hyd_clamp0(p2);
    n2[HL_HYD_Q] = q2;
    m3[HL_MEC_F] = cx3 + zx3 * v3;
    m3[HL_MEC_X] = x3;
    m3[HL_MEC_V] = v3;
    m3[HL_MEC_ME] = m;
    return HL_OK;
}

const hl_type hl_type_hydraulic_cylinder_q = {
    .name = "hydraulic.cylinder_q",
    .kind = HL_KIND_Q,
    .summary = "cylinder of Q type with inertia load, friction, spring and stroke limits",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(cylq_state),
    .init = cylq_init,
    .step = cylq_step,
    .equations =
        "cx1 = A_1*c1 - A_2*c2, Zx1 = A_1^2*Zc1 + A_2^2*Zc2; "
        "x3 = (cx1 - cx3)/(m_l s^2 + (B_l+B_p+Zx1+Zx3) s + k_l) in [0, s_l], "
        "v3 = (cx1 - cx3 - k_l*x3)/(m_l s + B_l+B_p+Zx1+Zx3) (bilinear; 0 at a limit); "
        "F3 = cx3 + Zx3*v3, q1 = -A_1*v3, q2 = A_2*v3, p = max(c + Zc*q, 0)  "
        "[Hopsan HydraulicCylinderQ]",
};
