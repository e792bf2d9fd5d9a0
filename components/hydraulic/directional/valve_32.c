/* hydraulic.valve_32 — a 3/2 directional spool valve, on/off or proportional (Q component).
 *
 * Equations (Hopsan Hydraulic32DirectionalValve):
 *   spool target  u = x_vmax if in > 0.5, else 0         (proportional = 0, Hopsan)
 *                 u = clamp(in, 0, x_vmax)              (proportional = 1, hoplite)
 *   xv = LP2(u), G(s) = 1/(1 + 2*delta_h/omega_h*s + s^2/omega_h^2), bilinear, clamped to
 *        [0, x_vmax], started at the xv output's start value (directional.h)
 *   x_PA = max(xv, 0), x_AT = max(x_vmax - xv, 0): at rest A is connected to T, when
 *        switched P to A
 *   Ks = C_q*f*pi*d*x*sqrt(2/rho) per path, exact turbulent TLM law (hoplite/tlm.h),
 *   qP = -qPA, qA = qPA - qAT, qT = qAT; p = c + Zc*q; cavitation guard (dv_solve()).
 * Checks: tests/lib/directional/test_directional.c (valve_32).
 */
#include <math.h>

#include <hoplite/component.h>

#include "directional.h"
#include "directional_types.h"

enum { PP, PT, PA, XV };
enum { PAR_IN, PAR_CQ, PAR_RHO, PAR_D, PAR_F, PAR_XVMAX, PAR_OMEGA, PAR_DELTA, PAR_PROP };

typedef struct {
    dv_tf2 tf;
} v32_state;

static const hl_port_def ports[] = {
    [PP] = {"PP", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "supply port P"},
    [PT] = {"PT", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "tank port T"},
    [PA] = {"PA", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "load port A (to T at rest, to P "
            "when switched)"},
    [XV] = {"xv", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "spool position"},
};
_Static_assert(HL_COUNT(ports) == XV + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    DV_ROWS_COMMAND("command: switched if > 0.5 (on/off) or spool position in m (proportional)"),
    [PAR_F] = {"f", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
               "fraction of the spool circumference opening", NULL},
    DV_ROWS_SPOOL(0.0, DV_PROP_ONOFF_TEXT),
};
_Static_assert(HL_COUNT(params) == PAR_PROP + 1, "params[]: one row per parameter index");

static hl_status valve32_init(hl_comp *c)
{
    v32_state *s = c->state;
    double xv0 = dv_spool_start(&s->tf, c->dt, c->par[PAR_OMEGA], c->par[PAR_DELTA],
                                hl_start(c, XV, 0, HL_SIG_VALUE), hl_pin(c, PAR_XVMAX));
    hl_out(c, XV, xv0);
    return HL_OK;
}

static hl_status valve32_step(hl_comp *c, double t)
{
    (void)t;
    v32_state *s = c->state;
    double xvmax = hl_pin(c, PAR_XVMAX);
    double xv = dv_spool_step(&s->tf, hl_pin(c, PAR_IN), xvmax, c->par[PAR_PROP] != 0.0);
    double cq = hl_pin(c, PAR_CQ), f = hl_pin(c, PAR_F), d = hl_pin(c, PAR_D);
    double rho = hl_pin(c, PAR_RHO);
    /* node order of the solve: 0 = P, 1 = T, 2 = A */
    double *const n[3] = {hl_port(c, PP), hl_port(c, PT), hl_port(c, PA)};
    dv_path paths[2] = {
        {0, 2, dv_edge_ks(cq, f, d, rho, hl_hyd_pos(xv))},
        {2, 1, dv_edge_ks(cq, f, d, rho, hl_hyd_pos(xvmax - xv))},
    };
    dv_solve(n, 3, paths, 2);
    hl_out(c, XV, xv);
    return HL_OK;
}

const hl_type hl_type_hydraulic_valve_32 = {
    .name = "hydraulic.valve_32",
    .kind = HL_KIND_Q,
    .summary = "3/2 directional spool valve (A to T at rest, P to A switched), on/off or "
               "proportional",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(v32_state),
    .init = valve32_init,
    .step = valve32_step,
    .equations = "u = x_vmax if in > 0.5 else 0 (on/off) or clamp(in, 0, x_vmax) "
                 "(proportional); xv = LP2(u), 1/(1 + 2*delta_h/omega_h*s + "
                 "s^2/omega_h^2), bilinear, clamped to [0, x_vmax]; x_PA = max(xv, 0), "
                 "x_AT = max(x_vmax - xv, 0); Ks = C_q*f*pi*d*x*sqrt(2/rho); exact "
                 "turbulent TLM law per path; qP = -qPA, qA = qPA - qAT, qT = qAT; "
                 "p = c + Zc*q; cavitation guard  [Hopsan Hydraulic32DirectionalValve]",
};
