/* hydraulic.cylinder — double-acting cylinder with C-type chambers (C component).
 *
 * Model (Hopsan HydraulicCylinderC, Krus 1990; TLM_NOTES "Double-acting cylinder"):
 * geometry: the rod port P3 has position x3 in [-s_l, 0]; x3 = 0 is fully retracted and
 * x3 = -s_l fully extended (the mass at P3 with P3 on its P1 side moves +x when extending,
 * node.h). Chamber volumes and their floor (mWfak = 0.1):
 *   V1 = V_1 - A_1*x3,   V2 = V_2 + A_2*(s_l + x3),   Vi >= beta*dt^2*A_i^2/(0.1*me)
 * Each chamber is a multi-port volume (cyl_chamber.h) with the external connections of its
 * multi-port (P1 or P2) plus the piston port and the leakage port:
 *   Zc_i = (N_i + 2)/2 * beta_i*dt / (V_i*(1 - 0.1))
 *   piston flows into the chambers  qi1 = A_1*v3,  qi2 = -A_2*v3
 *   internal leakage 1 -> 2, laminar against both chambers' lines (hoplite/tlm.h):
 *     q_leak = c_leak*(cl1 - cl2) / (1 + c_leak*(Zc1 + Zc2))   (Zc of the previous step)
 * Rod port (TLM towards the Q component at P3, F3 = c3 + Zx3*v3):
 *   c3  = A_1*ci1 - A_2*ci2 + c_lim,   Zx3 = A_1^2*Zc1 + A_2^2*Zc2 + B_p + Z_lim
 * with the end stops c_lim, Z_lim of cyl_end_stop() when use_sl = 1. If a chamber's port
 * reports p == 0 (cavitation) its ci enters c3 as max(ci, 0) and its Zc as 0 (Hopsan).
 * Initialise (Hopsan): Zc from the start volumes with me = 1 kg in the floor, ci = p + Zc*qi,
 * cl1 = p1 - Zc1*q_leak0, cl2 = p2 + Zc2*q_leak0 (q_leak0 = c_leak*(p1 - p2)), node
 * c = p + Zc*q; p1, p2 from the first connection of each chamber.
 * The equivalent mass me must come from the Q component at P3 (a mass writes it at init).
 * Bulk modulus: Beta_e, or beta(p) of bulk_modulus.h at each chamber's port pressure of the
 * previous step when use_beta_p = 1 (off by default: Hopsan's model).
 * Check: tests/lib/actuators/test_actuators.c (cyl_velocity, cyl_force, cyl_end_stops,
 * cyl_leakage, bulk_cylinder).
 */
#include <math.h>
#include <stdio.h>

#include <hoplite/component.h>
#include <hoplite/tlm.h>

#include "actuators_types.h"
#include "bulk_modulus.h"
#include "cyl_chamber.h"

enum { P1, P2, P3, Q_LEAK };
enum { PAR_A1, PAR_A2, PAR_SL, PAR_V1, PAR_V2, PAR_BP, PAR_BETA, PAR_CLEAK, PAR_USE_SL,
       PAR_BULK };

typedef struct {
    double ci1, cl1, ci2, cl2; /* internal wave variables of the piston and leak ports, Pa */
    double clim;               /* filtered end-stop wave, N */
    long steps;                /* steps taken (the me check skips the first) */
    hl_bulk bulk;
    int live;                  /* a geometry/fluid parameter follows a signal */
    /* the chamber volume floors and the (me, beta1, beta2) they were computed for: me and
     * beta rarely change, so the two divisions are redone only when they do */
    double vmin_key[3], v1min, v2min;
} cyl_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_MULTI, NULL,
            "chamber 1 (piston side; pressure extends, x3 -> -s_l)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_MULTI, NULL,
            "chamber 2 (rod side; pressure retracts, x3 -> 0)"},
    [P3] = {"P3", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL,
            "rod (x3 in [-s_l, 0], F3 = c3 + Zx3*v3; needs me from the load)"},
    [Q_LEAK] = {"q_leak", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m^3/s", "internal leakage flow 1 -> 2"},
};
_Static_assert(HL_COUNT(ports) == Q_LEAK + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_A1] = {"A_1", "m^2", 0.001, 1e-12, HUGE_VAL, HL_PAR_INPUT, "piston area 1", NULL},
    [PAR_A2] = {"A_2", "m^2", 0.001, 0.0, HUGE_VAL, HL_PAR_INPUT, "piston area 2 (annulus)", NULL},
    [PAR_SL] = {"s_l", "m", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "stroke", NULL},
    [PAR_V1] = {"V_1", "m^3", 0.0003, 0.0, HUGE_VAL, HL_PAR_INPUT, "dead volume in chamber 1",
                NULL},
    [PAR_V2] = {"V_2", "m^3", 0.0003, 0.0, HUGE_VAL, HL_PAR_INPUT, "dead volume in chamber 2",
                NULL},
    [PAR_BP] = {"B_p", "N*s/m", 1000.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "viscous friction", NULL},
    [PAR_BETA] = {"Beta_e", "Pa", 1.0e9, 1.0, HUGE_VAL, HL_PAR_INPUT,
                  "bulk modulus (use_beta_p = 0)", NULL},
    [PAR_CLEAK] = {"c_leak", "m^3/(s*Pa)", 1.0e-11, 0.0, HUGE_VAL, HL_PAR_INPUT,
                   "internal leakage coefficient, q_leak = c_leak*(p1 - p2)", NULL},
    [PAR_USE_SL] = {"use_sl", "", 1.0, 0.0, 1.0, HL_PAR_INTEGER,
                    "1: end stops at x3 = 0 and x3 = -s_l", NULL},
    [PAR_BULK] = HL_BULK_PARAM_ROWS,
};
_Static_assert(HL_COUNT(params) == PAR_BULK + HL_BULK_NPARAMS,
               "params[]: one row per parameter index");

/* Chamber volumes at rod position x3 with the floor for equivalent mass me, m^3. */
static inline void cyl_volumes(const hl_comp *c, cyl_state *s, double x3, double me,
                               double beta1, double beta2, double *v1, double *v2)
{
    double a1 = hl_pin(c, PAR_A1), a2 = hl_pin(c, PAR_A2), dt = c->dt;
    *v1 = hl_pin(c, PAR_V1) - a1 * x3;
    *v2 = hl_pin(c, PAR_V2) + a2 * (hl_pin(c, PAR_SL) + x3);
    if (s->live || me != s->vmin_key[0] || beta1 != s->vmin_key[1] ||
        beta2 != s->vmin_key[2]) {
        s->v1min = beta1 * dt * dt * a1 * a1 / (CYL_WFAK * me);
        s->v2min = beta2 * dt * dt * a2 * a2 / (CYL_WFAK * me);
        s->vmin_key[0] = me;
        s->vmin_key[1] = beta1;
        s->vmin_key[2] = beta2;
    }
    if (*v1 < s->v1min)
        *v1 = s->v1min;
    if (*v2 < s->v2min)
        *v2 = s->v2min;
}

static hl_status cyl_bad(hl_comp *c, const char *what, double v)
{
    return hl_comp_fail(c, HL_ERR_COMPONENT, NULL, "%s (%g)", what, v);
}

static hl_status cyl_init(hl_comp *c)
{
    cyl_state *s = c->state;
    hl_bulk_read(&s->bulk, c, PAR_BULK);
    hl_status st = hl_bulk_check(c, &s->bulk);
    if (st != HL_OK)
        return st;
    static const int geo[] = {PAR_A1, PAR_A2, PAR_SL, PAR_V1, PAR_V2, PAR_BETA, PAR_CLEAK};
    for (size_t i = 0; i < sizeof geo / sizeof geo[0]; i++)
        s->live |= hl_pin_live(c, geo[i]);
    s->vmin_key[0] = NAN; /* no floor computed yet */
    int n1 = hl_port_n(c, P1), n2 = hl_port_n(c, P2);
    if (n1 < 1 || n2 < 1)
        return hl_comp_fail(c, HL_ERR_UNCONNECTED, n1 < 1 ? "P1" : "P2",
                            "each chamber needs at least one connection");
    double a1 = hl_pin(c, PAR_A1), a2 = hl_pin(c, PAR_A2), cleak = hl_pin(c, PAR_CLEAK);
    const double *m3 = hl_port(c, P3);
    double x3 = m3[HL_MEC_X], v3 = m3[HL_MEC_V];
    double p1 = hl_port_k(c, P1, 0)[HL_HYD_P], p2 = hl_port_k(c, P2, 0)[HL_HYD_P];
    double beta_c = hl_pin(c, PAR_BETA);
    double beta1 = hl_bulk_beta(&s->bulk, beta_c, p1), beta2 = hl_bulk_beta(&s->bulk, beta_c, p2);
    double v1, v2;
    cyl_volumes(c, s, x3, 1.0, beta1, beta2, &v1, &v2); /* me is not in the node yet (Hopsan) */
    double zc1, zc2;
    cyl_zc_pair(n1, beta1, v1, n2, beta2, v2, c->dt, &zc1, &zc2);
    s->ci1 = p1 + zc1 * a1 * v3;
    s->ci2 = p2 - zc2 * a2 * v3;
    double qleak = cleak * (p1 - p2);
    s->cl1 = p1 - zc1 * qleak;
    s->cl2 = p2 + zc2 * qleak;
    for (int k = 0; k < n1; k++) {
        double *nd = hl_port_k(c, P1, k);
        nd[HL_HYD_C] = p1 + zc1 * nd[HL_HYD_Q];
        nd[HL_HYD_ZC] = zc1;
    }
    for (int k = 0; k < n2; k++) {
        double *nd = hl_port_k(c, P2, k);
        nd[HL_HYD_C] = p2 + zc2 * nd[HL_HYD_Q];
        nd[HL_HYD_ZC] = zc2;
    }
    double *w3 = hl_port(c, P3);
    w3[HL_MEC_C] = a1 * s->ci1 - a2 * s->ci2;
    w3[HL_MEC_ZC] = a1 * a1 * zc1 + a2 * a2 * zc2 + hl_pin(c, PAR_BP);
    hl_out(c, Q_LEAK, qleak);
    return HL_OK;
}

static hl_status cyl_step(hl_comp *c, double t)
{
    (void)t;
    cyl_state *s = c->state;
    const double dt = c->dt;
    double a1 = hl_pin(c, PAR_A1), a2 = hl_pin(c, PAR_A2), sl = hl_pin(c, PAR_SL);
    double cleak = hl_pin(c, PAR_CLEAK), beta_c = hl_pin(c, PAR_BETA);
    /* constant parameters were range-checked when the model was built */
    if (s->live &&
        (!(a1 > 0.0) || !(a2 >= 0.0) || !(sl >= 0.0) || !(cleak >= 0.0) || !(beta_c > 0.0)))
        return cyl_bad(c, "needs A_1 > 0, A_2 >= 0, s_l >= 0, c_leak >= 0, Beta_e > 0; A_1",
                       a1);
    double *m3 = hl_port(c, P3);
    double x3 = m3[HL_MEC_X], v3 = m3[HL_MEC_V], me = m3[HL_MEC_ME];
    if (!(me > 0.0)) {
        /* the first step may precede the load writing me (Hopsan allows it, me = 1) */
        if (s->steps > 0)
            return hl_comp_fail(c, HL_ERR_COMPONENT, "P3.me",
                                "the equivalent mass at P3 must be > 0 (me = %g kg): "
                                "connect a mass",
                                me);
        me = 1.0;
    }
    s->steps++;

    /* leakage with the impedances of the previous step (still in the nodes) */
    double zc1o = hl_port_k(c, P1, 0)[HL_HYD_ZC], zc2o = hl_port_k(c, P2, 0)[HL_HYD_ZC];
    double qleak = hl_hyd_laminar_flow(cleak, s->cl1, s->cl2, zc1o + zc2o);
    double qi1 = v3 * a1, qi2 = -v3 * a2;

    double beta1 = beta_c, beta2 = beta_c;
    if (s->bulk.on) {
        beta1 = hl_bulk_beta(&s->bulk, beta_c, cyl_node_pressure(c, P1));
        beta2 = hl_bulk_beta(&s->bulk, beta_c, cyl_node_pressure(c, P2));
    }
    double v1, v2;
    cyl_volumes(c, s, x3, me, beta1, beta2, &v1, &v2);
    double zc1, zc2;
    cyl_zc_pair(hl_port_n(c, P1), beta1, v1, hl_port_n(c, P2), beta2, v2, dt, &zc1, &zc2);
    int cav1 = 0, cav2 = 0;
    cyl_chamber_step(c, P1, zc1, &s->ci1, qi1, &s->cl1, -qleak, &cav1);
    cyl_chamber_step(c, P2, zc2, &s->ci2, qi2, &s->cl2, qleak, &cav2);

    double zlim = 0.0;
    if (c->par[PAR_USE_SL] != 0.0)
        zlim = cyl_end_stop(&s->clim, x3, v3, me, sl, dt);
    else
        s->clim = 0.0;

    double ci1m = s->ci1, ci2m = s->ci2, zc1m = zc1, zc2m = zc2;
    if (cav1) {
        ci1m = hl_hyd_pos(s->ci1);
        zc1m = 0.0;
    }
    if (cav2) {
        ci2m = hl_hyd_pos(s->ci2);
        zc2m = 0.0;
    }
    m3[HL_MEC_C] = a1 * ci1m - a2 * ci2m + s->clim;
    m3[HL_MEC_ZC] = a1 * a1 * zc1m + a2 * a2 * zc2m + hl_pin(c, PAR_BP) + zlim;
    hl_out(c, Q_LEAK, qleak);
    return HL_OK;
}

/* The load mass me (from the Q component at P3) on each chamber's oil column at the start
 * position, omega_i = sqrt(Beta_e*A_i^2/(V_i*me)): the step at which Hopsan's floor of the
 * chamber volume (cyl_volumes, V_i >= Beta_e*dt^2*A_i^2/(CYL_WFAK*me)) takes over, i.e.
 * dt <= sqrt(CYL_WFAK)/omega_i, the oscillation rule. Above it the floor enlarges the
 * chamber to stay stable, so the cylinder is softer than its parameters say. */
static int cyl_max_step(const hl_comp *c, hl_step_limit *lim)
{
    const double *m3 = hl_port(c, P3);
    double me = m3[HL_MEC_ME], x3 = m3[HL_MEC_X], beta = hl_pin(c, PAR_BETA);
    double a[2] = {hl_pin(c, PAR_A1), hl_pin(c, PAR_A2)};
    double v[2] = {hl_pin(c, PAR_V1) - a[0] * x3, hl_pin(c, PAR_V2) + a[1] * (hl_pin(c, PAR_SL) + x3)};
    static const char *const what[2] = {
        "the period 2*pi*sqrt(me*V1/(Beta_e*A_1^2)) of the load mass me on chamber 1's oil",
        "the period 2*pi*sqrt(me*V2/(Beta_e*A_2^2)) of the load mass me on chamber 2's oil"};
    int found = 0;
    for (int k = 0; k < 2; k++) {
        hl_step_limit l;
        if (me > 0.0 && v[k] > 0.0 &&
            hl_step_limit_oscillation(&l, sqrt(beta * a[k] * a[k] / (v[k] * me)), what[k]) &&
            (!found || l.max_step < lim->max_step)) {
            *lim = l;
            found = 1;
        }
    }
    return found;
}

/* The piston beyond its stroke [-s_l, 0] by more than 5 % of it: the end stops did not hold. */
static int cyl_watch(const hl_comp *c, char *msg, size_t n)
{
    double x3 = hl_port(c, P3)[HL_MEC_X], sl = hl_pin(c, PAR_SL);
    double tol = 0.05 * sl + 1e-6;
    if (x3 >= -sl - tol && x3 <= tol)
        return 0;
    snprintf(msg, n, "the piston position P3.x = %.4g m is outside the stroke [%.4g, 0] m",
             x3, -sl);
    return 1;
}

const hl_type hl_type_hydraulic_cylinder = {
    .name = "hydraulic.cylinder",
    .kind = HL_KIND_C,
    .summary = "double-acting cylinder, C-type chambers, end stops, friction, internal leakage",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(cyl_state),
    .init = cyl_init,
    .step = cyl_step,
    .equations =
        "V1 = V_1 - A_1*x3, V2 = V_2 + A_2*(s_l + x3) (x3 in [-s_l, 0]); chambers as "
        "multi-port volumes with N+2 ports, Zc = (N+2)/2*beta*dt/(V*(1-0.1)); piston flows "
        "qi1 = A_1*v3, qi2 = -A_2*v3; q_leak = c_leak*(cl1-cl2)/(1+c_leak*(Zc1+Zc2)); "
        "c3 = A_1*ci1 - A_2*ci2 + c_lim, Zx3 = A_1^2*Zc1 + A_2^2*Zc2 + B_p + Z_lim; end stops "
        "k = 0.1*me/dt^2; beta = Beta_e or beta(p) of the previous step  "
        "[Hopsan HydraulicCylinderC]",
    .max_step = cyl_max_step,
    .watch = cyl_watch,
};
