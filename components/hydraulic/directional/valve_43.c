/* hydraulic.valve_43 — a closed-centre 4/3 spool valve (Q component).
 *
 * Equations (Hopsan Hydraulic43Valve; TLM_NOTES "Components"):
 *   spool:   xin = clamp(in, -x_vmax, x_vmax)
 *            xv  = LP2(xin), G(s) = 1/(1 + 2*delta_h/omega_h*s + s^2/omega_h^2), bilinear
 *                  transform, output clamped to +-x_vmax (Hopsan SecondOrderTransferFunction,
 *                  directional.h), started at the xv output's start value
 *   openings x_PA = max(xv - x_pa, 0),  x_PB = max(-xv - x_pb, 0),
 *            x_AT = max(-xv - x_at, 0), x_BT = max(xv - x_bt, 0)      [m]
 *            (an overlap < 0 is an underlap: that path leaks at the centre position)
 *   each path i->j: Ks = C_q*f_ij*pi*d*x_ij*sqrt(2/rho), solved with the exact turbulent TLM
 *            law q_ij = Ks*(sqrt(c_i - c_j + K^2/4) - K/2), K = Ks*(Zc_i + Zc_j)
 *            (hl_hyd_turbulent_flow, hoplite/tlm.h; mirrored for reverse flow)
 *   ports:   qP = -qPA - qPB, qA = qPA - qAT, qB = qPB - qBT, qT = qAT + qBT (positive out of
 *            the valve, node.h); p = c + Zc*q; cavitation guard of Hopsan's valve (a port
 *            with p < 0 is solved again with c = Zc = 0), see dv_solve() in directional.h.
 * hoplite extensions, off by default (the default reproduces Hopsan):
 *   spool_model = 1: the spool is a rate limiter instead of the low-pass, moving at most at
 *            r_rise (m/s) away from the centre and r_fall back towards it (the forklift
 *            thesis, section 5.1.2: the spool's rise is slower than its fall);
 *   flow_force = 1: the steady-state flow force (Merritt 1967, section 5.6)
 *            F_s = sum over edges of -+2*C_q*f_ij*pi*d*x_ij*|p_i - p_j|*cos(theta_jet)
 *            (each edge pushes to close itself; from the last step's openings and
 *            pressures) shifts the command by F_s/k_s before the spool dynamics. F_s is
 *            always computed and written to the output F_s.
 * Checks: tests/lib/directional/test_directional.c (flow_vs_xv, leakage_flow,
 * leakage_chamber, spool_step, rate_limiter, flow_force, cavitation, hopsan_43_case).
 */
#include <math.h>

#include <hoplite/component.h>

#include "directional_types.h"
#include "valve43_core.h"

enum { PP, PT, PA, PB, XV, FS };

static const hl_port_def ports[] = {
    [PP] = {"PP", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "supply port P"},
    [PT] = {"PT", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "tank port T"},
    [PA] = {"PA", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "load port A (P->A for xv > 0)"},
    [PB] = {"PB", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "load port B (P->B for xv < 0)"},
    [XV] = {"xv", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "spool position"},
    [FS] = {"F_s", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "N",
            "steady-state flow force on the spool, "
            "positive towards +xv"},
};
_Static_assert(HL_COUNT(ports) == FS + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    V43_PARAM_ROWS(870.0),
};
_Static_assert(HL_COUNT(params) == V43_NPARAMS, "params[]: one row per parameter index");

static hl_status valve43_init(hl_comp *c)
{
    v43_init(c, c->state, XV, FS);
    return HL_OK;
}

static hl_status valve43_step(hl_comp *c, double t)
{
    (void)t;
    double *const n[4] = {hl_port(c, PP), hl_port(c, PT), hl_port(c, PA), hl_port(c, PB)};
    v43_step(c, c->state, n, XV, FS);
    return HL_OK;
}

static int valve43_max_step(const hl_comp *c, hl_step_limit *lim)
{
    /* the spool's bilinear second-order filter: see signal.low_pass_2 */
    return hl_step_limit_lag(lim, 1.0 / c->par[V43_OMEGA], "the spool's time constant 1/omega_h");
}

const hl_type hl_type_hydraulic_valve_43 = {
    .name = "hydraulic.valve_43",
    .kind = HL_KIND_Q,
    .summary = "4/3 closed-centre spool valve, overlaps per path, second-order spool",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(v43_state),
    .init = valve43_init,
    .step = valve43_step,
    .equations = V43_EQUATIONS,
    .max_step = valve43_max_step,
};
