/* hydraulic.valve_22 — a 2/2 spool valve, proportional or on/off (Q component).
 *
 * Equations (Hopsan Hydraulic22Valve, proportional = 1, and Hydraulic22DirectionalValve,
 * proportional = 0):
 *   spool target  u = clamp(in, 0, x_vmax)              (proportional, in is a position, m)
 *                 u = x_vmax if in > 0.5, else 0         (on/off, in is a 0/1 level)
 *   xv = LP2(u), G(s) = 1/(1 + 2*delta_h/omega_h*s + s^2/omega_h^2), bilinear, clamped to
 *        [0, x_vmax] (Hopsan SecondOrderTransferFunction, directional.h), started at the xv
 *        output's start value
 *   Ks = C_q*f*pi*d*max(xv, 0)*sqrt(2/rho); q = exact turbulent TLM law between PP and PA
 *        (hl_hyd_restriction with hl_hyd_turbulent_flow, hoplite/tlm.h: q_PA = q, q_PP = -q,
 *        p = c + Zc*q, cavitation guard).
 * As both Hopsan types, init() runs one step, so the spool filter is updated once at start.
 * Hopsan's Hydraulic22DirectionalValve names the ports P1, P2 (here PP, PA).
 * Checks: tests/lib/directional/test_directional.c (valve_22).
 */
#include <math.h>

#include <hoplite/component.h>

#include "directional.h"
#include "directional_types.h"

enum { PP, PA, XV };
enum { PAR_IN, PAR_CQ, PAR_RHO, PAR_D, PAR_F, PAR_XVMAX, PAR_OMEGA, PAR_DELTA, PAR_PROP };

typedef struct {
    dv_tf2 tf;
} v22_state;

static const hl_port_def ports[] = {
    [PP] = {"PP", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "inlet P (Hopsan on/off valve: P1)"},
    [PA] = {"PA", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "outlet A (Hopsan on/off valve: P2)"},
    [XV] = {"xv", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "spool position"},
};
_Static_assert(HL_COUNT(ports) == XV + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    DV_ROWS_COMMAND("command: spool position in m (proportional) or open if > 0.5 (on/off)"),
    [PAR_F] = {"f", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
               "fraction of the spool circumference opening", NULL},
    DV_ROWS_SPOOL(1.0, "1 proportional (Hopsan Hydraulic22Valve), 0 on/off "
                       "(Hydraulic22DirectionalValve)"),
};
_Static_assert(HL_COUNT(params) == PAR_PROP + 1, "params[]: one row per parameter index");

static hl_status valve22_step(hl_comp *c, double t)
{
    (void)t;
    v22_state *s = c->state;
    double xvmax = hl_pin(c, PAR_XVMAX);
    double xv = dv_spool_step(&s->tf, hl_pin(c, PAR_IN), xvmax, c->par[PAR_PROP] != 0.0);
    double ks = dv_edge_ks(hl_pin(c, PAR_CQ), hl_pin(c, PAR_F), hl_pin(c, PAR_D),
                           hl_pin(c, PAR_RHO), hl_hyd_pos(xv));
    hl_hyd_restriction(hl_hyd_turbulent_flow, ks, hl_port(c, PP), hl_port(c, PA));
    hl_out(c, XV, xv);
    return HL_OK;
}

static hl_status valve22_init(hl_comp *c)
{
    v22_state *s = c->state;
    dv_spool_start(&s->tf, c->dt, c->par[PAR_OMEGA], c->par[PAR_DELTA],
                   hl_start(c, XV, 0, HL_SIG_VALUE), hl_pin(c, PAR_XVMAX));
    return valve22_step(c, 0.0);
}

const hl_type hl_type_hydraulic_valve_22 = {
    .name = "hydraulic.valve_22",
    .kind = HL_KIND_Q,
    .summary = "2/2 spool valve, proportional or on/off, second-order spool",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(v22_state),
    .init = valve22_init,
    .step = valve22_step,
    .equations = "u = clamp(in, 0, x_vmax) (proportional) or x_vmax if in > 0.5 else 0 "
                 "(on/off); xv = LP2(u), 1/(1 + 2*delta_h/omega_h*s + s^2/omega_h^2), "
                 "bilinear, clamped to [0, x_vmax]; Ks = C_q*f*pi*d*xv*sqrt(2/rho); "
                 "q = Ks*(sqrt(cP - cA + K^2/4) - K/2), K = Ks*(ZcP + ZcA), mirrored for "
                 "cA > cP; qA = q, qP = -q; p = c + Zc*q; cavitation guard; init runs one "
                 "step  [Hopsan Hydraulic22Valve, Hydraulic22DirectionalValve]",
};
