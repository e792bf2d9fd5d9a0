/* hydraulic.cylinder_single — single-acting cylinder: one C-type chamber, rod side to tank
 * (C component). hoplite's own, built on the scheme of Hopsan HydraulicCylinderC.
 *
 * Geometry as hydraulic.cylinder: x3 in [-s_l, 0] at the rod port P3, x3 = 0 retracted,
 * x3 = -s_l extended; the rod side (annulus A_2) is vented to a tank at constant p_t, so it
 * has no volume of its own and no port.
 *   V1 = V_1 - A_1*x3,  V1 >= beta*dt^2*A_1^2/(0.1*me)
 *   chamber 1: a multi-port volume with the connections of P1 plus the piston and leak
 *   ports (cyl_chamber.h), Zc1 = (N + 2)/2 * beta*dt / (V1*(1 - 0.1))
 *   piston flow into the chamber qi1 = A_1*v3
 *   leakage past the piston to the vented side, laminar against the chamber's line and the
 *   tank (Zc = 0): q_leak = c_leak*(cl1 - p_t) / (1 + c_leak*Zc1)
 *   rod port:  c3 = A_1*ci1 - A_2*p_t + c_lim,   Zx3 = A_1^2*Zc1 + B_p + Z_lim
 * with the end stops of cyl_end_stop() when use_sl = 1 and the cavitation rule of the
 * double-acting cylinder. Initialise: ci1 = p1 + Zc1*qi1, cl1 = p1 - Zc1*q_leak0,
 * q_leak0 = c_leak*(p1 - p_t), node c = p1 + Zc1*q.
 * Bulk modulus: Beta_e, or beta(p) of bulk_modulus.h at the port pressure of the previous
 * step when use_beta_p = 1.
 * Check: tests/lib/actuators/test_actuators.c (single_velocity, single_force).
 */
#include <math.h>

#include <hoplite/component.h>
#include <hoplite/tlm.h>

#include "actuators_types.h"
#include "bulk_modulus.h"
#include "cyl_chamber.h"

enum { P1, P3, Q_LEAK };
enum { PAR_A1, PAR_A2, PAR_SL, PAR_V1, PAR_BP, PAR_BETA, PAR_CLEAK, PAR_PT, PAR_USE_SL,
       PAR_BULK };

typedef struct {
    double ci1, cl1; /* internal wave variables of the piston and leak ports, Pa */
    double clim;     /* filtered end-stop wave, N */
    long steps;
    hl_bulk bulk;
} cyl1_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_MULTI, NULL,
            "chamber (piston side; pressure extends, x3 -> -s_l)"},
    [P3] = {"P3", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL,
            "rod (x3 in [-s_l, 0], F3 = c3 + Zx3*v3; needs me from the load)"},
    [Q_LEAK] = {"q_leak", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m^3/s",
                "leakage flow to the vented side"},
};
_Static_assert(HL_COUNT(ports) == Q_LEAK + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_A1] = {"A_1", "m^2", 0.001, 1e-12, HUGE_VAL, HL_PAR_INPUT, "piston area", NULL},
    [PAR_A2] = {"A_2", "m^2", 0.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "annulus area on the vented rod side (p_t acts on it)", NULL},
    [PAR_SL] = {"s_l", "m", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "stroke", NULL},
    [PAR_V1] = {"V_1", "m^3", 0.0003, 0.0, HUGE_VAL, HL_PAR_INPUT, "dead volume in the chamber",
                NULL},
    [PAR_BP] = {"B_p", "N*s/m", 1000.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "viscous friction", NULL},
    [PAR_BETA] = {"Beta_e", "Pa", 1.0e9, 1.0, HUGE_VAL, HL_PAR_INPUT,
                  "bulk modulus (use_beta_p = 0)", NULL},
    [PAR_CLEAK] = {"c_leak", "m^3/(s*Pa)", 0.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                   "leakage coefficient to the vented side, q_leak = c_leak*(p1 - p_t)", NULL},
    [PAR_PT] = {"p_t", "Pa", 1.0e5, 0.0, HUGE_VAL, 0, "pressure of the vented rod side (tank)",
                NULL},
    [PAR_USE_SL] = {"use_sl", "", 1.0, 0.0, 1.0, HL_PAR_INTEGER,
                    "1: end stops at x3 = 0 and x3 = -s_l", NULL},
    [PAR_BULK] = HL_BULK_PARAM_ROWS,
};
_Static_assert(HL_COUNT(params) == PAR_BULK + HL_BULK_NPARAMS,
               "params[]: one row per parameter index");

static double cyl1_volume(const hl_comp *c, double x3, double me, double beta)
{
    double a1 = hl_pin(c, PAR_A1), dt = c->dt;
    double v1 = hl_pin(c, PAR_V1) - a1 * x3;
    double vmin = beta * dt * dt * a1 * a1 / (CYL_WFAK * me);
    return v1 < vmin ? vmin : v1;
}

static hl_status cyl1_init(hl_comp *c)
{
    cyl1_state *s = c->state;
    hl_bulk_read(&s->bulk, c, PAR_BULK);
    hl_status st = hl_bulk_check(c, &s->bulk);
    if (st != HL_OK)
        return st;
    int n1 = hl_port_n(c, P1);
    if (n1 < 1)
        return hl_comp_fail(c, HL_ERR_UNCONNECTED, "P1", "P1 needs at least one connection");
    double a1 = hl_pin(c, PAR_A1), pt = c->par[PAR_PT];
    const double *m3 = hl_port(c, P3);
    double x3 = m3[HL_MEC_X], v3 = m3[HL_MEC_V];
    double p1 = hl_port_k(c, P1, 0)[HL_HYD_P];
    double beta = hl_bulk_beta(&s->bulk, hl_pin(c, PAR_BETA), p1);
    double zc1 = cyl_zc(n1, beta, cyl1_volume(c, x3, 1.0, beta), c->dt);
    s->ci1 = p1 + zc1 * a1 * v3;
    double qleak = hl_pin(c, PAR_CLEAK) * (p1 - pt);
    s->cl1 = p1 - zc1 * qleak;
    for (int k = 0; k < n1; k++) {
        double *nd = hl_port_k(c, P1, k);
        nd[HL_HYD_C] = p1 + zc1 * nd[HL_HYD_Q];
        nd[HL_HYD_ZC] = zc1;
    }
    double *w3 = hl_port(c, P3);
    w3[HL_MEC_C] = a1 * s->ci1 - hl_pin(c, PAR_A2) * pt;
    w3[HL_MEC_ZC] = a1 * a1 * zc1 + hl_pin(c, PAR_BP);
    hl_out(c, Q_LEAK, qleak);
    return HL_OK;
}

static hl_status cyl1_step(hl_comp *c, double t)
{
    (void)t;
    cyl1_state *s = c->state;
    const double dt = c->dt;
    double a1 = hl_pin(c, PAR_A1), a2 = hl_pin(c, PAR_A2), sl = hl_pin(c, PAR_SL);
    double cleak = hl_pin(c, PAR_CLEAK), beta_c = hl_pin(c, PAR_BETA), pt = c->par[PAR_PT];
    if (!(a1 > 0.0) || !(a2 >= 0.0) || !(sl >= 0.0) || !(cleak >= 0.0) || !(beta_c > 0.0))
        return hl_comp_fail(c, HL_ERR_COMPONENT, NULL,
                            "needs A_1 > 0, A_2 >= 0, s_l >= 0, c_leak >= 0, Beta_e > 0 "
                            "(A_1 = %g m^2)",
                            a1);
    double *m3 = hl_port(c, P3);
    double x3 = m3[HL_MEC_X], v3 = m3[HL_MEC_V], me = m3[HL_MEC_ME];
    if (!(me > 0.0)) {
        if (s->steps > 0)
            return hl_comp_fail(c, HL_ERR_COMPONENT, "P3.me",
                                "the equivalent mass at P3 must be > 0 (me = %g kg): "
                                "connect a mass",
                                me);
        me = 1.0;
    }
    s->steps++;

    double zc1o = hl_port_k(c, P1, 0)[HL_HYD_ZC];
    double qleak = hl_hyd_laminar_flow(cleak, s->cl1, pt, zc1o);
    double qi1 = v3 * a1;
    double beta = hl_bulk_beta(&s->bulk, beta_c, cyl_node_pressure(c, P1));
    double zc1 = cyl_zc(hl_port_n(c, P1), beta, cyl1_volume(c, x3, me, beta), dt);
    int cav = 0;
    cyl_chamber_step(c, P1, zc1, &s->ci1, qi1, &s->cl1, -qleak, &cav);

    double zlim = 0.0;
    if (c->par[PAR_USE_SL] != 0.0)
        zlim = cyl_end_stop(&s->clim, x3, v3, me, sl, dt);
    else
        s->clim = 0.0;
    double ci1m = s->ci1, zc1m = zc1;
    if (cav) {
        ci1m = hl_hyd_pos(s->ci1);
        zc1m = 0.0;
    }
    m3[HL_MEC_C] = a1 * ci1m - a2 * pt + s->clim;
    m3[HL_MEC_ZC] = a1 * a1 * zc1m + hl_pin(c, PAR_BP) + zlim;
    hl_out(c, Q_LEAK, qleak);
    return HL_OK;
}

const hl_type hl_type_hydraulic_cylinder_single = {
    .name = "hydraulic.cylinder_single",
    .kind = HL_KIND_C,
    .summary = "single-acting cylinder, one C-type chamber, rod side vented to tank",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(cyl1_state),
    .init = cyl1_init,
    .step = cyl1_step,
    .equations =
        "V1 = V_1 - A_1*x3 (x3 in [-s_l, 0]); chamber as a multi-port volume with N+2 ports, "
        "Zc1 = (N+2)/2*beta*dt/(V1*(1-0.1)); qi1 = A_1*v3; "
        "q_leak = c_leak*(cl1-p_t)/(1+c_leak*Zc1); c3 = A_1*ci1 - A_2*p_t + c_lim, "
        "Zx3 = A_1^2*Zc1 + B_p + Z_lim; end stops as hydraulic.cylinder  "
        "[hoplite, after Hopsan HydraulicCylinderC]",
};
