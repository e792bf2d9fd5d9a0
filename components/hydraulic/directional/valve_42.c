/* hydraulic.valve_42 — a 4/2 directional spool valve, on/off or proportional (Q component).
 *
 * Equations (Hopsan Hydraulic42DirectionalValve):
 *   spool target  u = x_vmax if in > 0.5, else 0         (proportional = 0, Hopsan)
 *                 u = clamp(in, 0, x_vmax)              (proportional = 1, hoplite)
 *   xv = LP2(u), G(s) = 1/(1 + 2*delta_h/omega_h*s + s^2/omega_h^2), bilinear, clamped to
 *        [0, x_vmax] (directional.h); as Hopsan, the filter starts at clamp(in, 0, x_vmax)
 *        with the value of in at the start (not at the xv output's start value)
 *   x_PA = x_BT = xv, x_PB = x_AT = x_vmax - xv (both >= 0): at rest P to B and A to T,
 *        switched P to A and B to T
 *   Ks = C_q*f_ij*pi*d*x_ij*sqrt(2/rho) per path, exact turbulent TLM law (hoplite/tlm.h),
 *   qP = -qPA - qPB, qA = qPA - qAT, qB = qPB - qBT, qT = qAT + qBT; p = c + Zc*q;
 *   cavitation guard (dv_solve()).
 * Checks: tests/lib/directional/test_directional.c (valve_42).
 */
#include <math.h>

#include <hoplite/component.h>

#include "directional.h"
#include "directional_types.h"

enum { PP, PT, PA, PB, XV };
enum {
    PAR_IN, PAR_CQ, PAR_RHO, PAR_D, PAR_FPA, PAR_FBT, PAR_FPB, PAR_FAT, PAR_XVMAX, PAR_OMEGA,
    PAR_DELTA, PAR_PROP
};

typedef struct {
    dv_tf2 tf;
} v42_state;

static const hl_port_def ports[] = {
    [PP] = {"PP", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "supply port P"},
    [PT] = {"PT", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "tank port T"},
    [PA] = {"PA", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "load port A (to T at rest, to P "
            "when switched)"},
    [PB] = {"PB", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "load port B (to P at rest, to T "
            "when switched)"},
    [XV] = {"xv", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "spool position"},
};
_Static_assert(HL_COUNT(ports) == XV + 1, "ports[]: one row per port index");

/* Hopsan's order: f_pa, f_bt, f_pb, f_at */
static const hl_param_def params[] = {
    DV_ROWS_COMMAND("command: switched if > 0.5 (on/off) or spool position in m (proportional)"),
    [PAR_FPA] = {"f_pa", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                 "fraction of the spool circumference opening P-A", NULL},
    [PAR_FBT] = {"f_bt", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                 "fraction of the spool circumference opening B-T", NULL},
    [PAR_FPB] = {"f_pb", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                 "fraction of the spool circumference opening P-B", NULL},
    [PAR_FAT] = {"f_at", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                 "fraction of the spool circumference opening A-T", NULL},
    DV_ROWS_SPOOL(0.0, DV_PROP_ONOFF_TEXT),
};
_Static_assert(HL_COUNT(params) == PAR_PROP + 1, "params[]: one row per parameter index");

static hl_status valve42_init(hl_comp *c)
{
    v42_state *s = c->state;
    double xv0 = dv_spool_start(&s->tf, c->dt, c->par[PAR_OMEGA], c->par[PAR_DELTA],
                                hl_pin(c, PAR_IN), hl_pin(c, PAR_XVMAX));
    hl_out(c, XV, xv0);
    return HL_OK;
}

static hl_status valve42_step(hl_comp *c, double t)
{
    (void)t;
    v42_state *s = c->state;
    double xvmax = hl_pin(c, PAR_XVMAX);
    double xv = dv_spool_step(&s->tf, hl_pin(c, PAR_IN), xvmax, c->par[PAR_PROP] != 0.0);
    double cq = hl_pin(c, PAR_CQ), d = hl_pin(c, PAR_D), rho = hl_pin(c, PAR_RHO);
    double x_on = hl_hyd_pos(xv), x_off = hl_hyd_pos(xvmax - xv);
    /* node order of the solve: 0 = P, 1 = T, 2 = A, 3 = B */
    double *const n[4] = {hl_port(c, PP), hl_port(c, PT), hl_port(c, PA), hl_port(c, PB)};
    dv_path paths[4] = {
        {0, 2, dv_edge_ks(cq, hl_pin(c, PAR_FPA), d, rho, x_on)},
        {0, 3, dv_edge_ks(cq, hl_pin(c, PAR_FPB), d, rho, x_off)},
        {2, 1, dv_edge_ks(cq, hl_pin(c, PAR_FAT), d, rho, x_off)},
        {3, 1, dv_edge_ks(cq, hl_pin(c, PAR_FBT), d, rho, x_on)},
    };
    dv_solve(n, 4, paths, 4);
    hl_out(c, XV, xv);
    return HL_OK;
}

const hl_type hl_type_hydraulic_valve_42 = {
    .name = "hydraulic.valve_42",
    .kind = HL_KIND_Q,
    .summary = "4/2 directional spool valve (P-B, A-T at rest; P-A, B-T switched), on/off "
               "or proportional",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(v42_state),
    .init = valve42_init,
    .step = valve42_step,
    .equations = "u = x_vmax if in > 0.5 else 0 (on/off) or clamp(in, 0, x_vmax) "
                 "(proportional); xv = LP2(u), 1/(1 + 2*delta_h/omega_h*s + "
                 "s^2/omega_h^2), bilinear, clamped to [0, x_vmax], started at "
                 "clamp(in, 0, x_vmax); x_PA = x_BT = xv, x_PB = x_AT = x_vmax - xv; "
                 "Ks = C_q*f_ij*pi*d*x*sqrt(2/rho); exact turbulent TLM law per path; "
                 "qP = -qPA - qPB, qA = qPA - qAT, qB = qPB - qBT, qT = qAT + qBT; "
                 "p = c + Zc*q; cavitation guard  [Hopsan Hydraulic42DirectionalValve]",
};
