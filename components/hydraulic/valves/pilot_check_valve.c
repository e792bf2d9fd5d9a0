/* hydraulic.pilot_check_valve — a pilot-operated check valve (Q component).
 *
 * Equations (Hopsan HydraulicPilotControlledCheckValve):
 *   open  when  c1 > c2 + p_f                                  (forward cracking)
 *         or    c_pilot > (c1 - c2)/phi + c2 + p_f             (opened by the pilot)
 *   open:    q2 = turbulent flow through K_s solved against the lines (either direction:
 *            a pilot-opened valve lets the load flow back P2 -> P1),
 *   closed:  q2 = 0;   q1 = -q2,  p = c + Zc*q,
 *   pilot port: q = 0, p = max(c_pilot, 0);   output x = 1 when open, 0 when closed.
 * phi is the pilot area ratio (pilot piston area / seat area): with the load side at p2
 * and the free side at c1, the pilot opens the valve at p_pilot = p2 + p_f + (p1 - p2)/phi.
 * Cavitation guard of hoplite/tlm.h applied to the open valve's law. (Hopsan re-tests only
 * c1 > c2 after the guard, which stops a pilot-opened reverse flow into a port at vacuum;
 * hoplite keeps the valve open in that case. No validation case reaches that branch.)
 * Default K_s = 2.5e-8 as Hopsan's source; phi and p_f may follow signals.
 * Check: tests/lib/valves/test_valves.c (pilot_check_open, pilot_check_hopsan).
 */
#include <math.h>

#include <hoplite/component.h>

#include "valves_types.h"

#include "valves_tlm.h"

enum { P1, P2, P_PILOT, X };
enum { PAR_PHI, PAR_PF, PAR_KS };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "inlet, free-flow side (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "outlet, load side (q2 > 0 for flow P1 -> P2)"},
    [P_PILOT] = {"P_PILOT", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "pilot pressure (no flow)"},
    [X] = {"x", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "1 when the valve is open, 0 when closed"},
};
_Static_assert(HL_COUNT(ports) == X + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_PHI] = {"phi", "", 3.5, 1e-9, HUGE_VAL, HL_PAR_INPUT,
                 "pilot area ratio (pilot / seat area)", NULL},
    [PAR_PF] = {"p_f", "Pa", 1.0e5, 0.0, HUGE_VAL, HL_PAR_INPUT, "cracking pressure", NULL},
    [PAR_KS] = {"K_s", "", 2.5e-8, 0.0, HUGE_VAL, 0,
                "flow coefficient of the open valve, q = K_s*sqrt(|p1 - p2|), (m^3/s)/Pa^0.5",
                NULL},
};
_Static_assert(HL_COUNT(params) == PAR_KS + 1, "params[]: one row per parameter index");

static hl_status pcheck_init(hl_comp *c)
{
    hl_out(c, X, 0.0);
    return HL_OK;
}

static hl_status pcheck_step(hl_comp *c, double t)
{
    (void)t;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2), *np = hl_port(c, P_PILOT);
    double c1 = n1[HL_HYD_C], c2 = n2[HL_HYD_C], cp = np[HL_HYD_C];
    double phi = hl_pin(c, PAR_PHI), pf = hl_pin(c, PAR_PF);
    int open = (c1 > c2 + pf) || (cp > (c1 - c2) / phi + c2 + pf);
    hl_hyd_restriction(open ? hl_hyd_turbulent_flow : vlv_closed_law, c->par[PAR_KS], n1, n2);
    vlv_pilot_port(np);
    hl_out(c, X, open ? 1.0 : 0.0);
    return HL_OK;
}

const hl_type hl_type_hydraulic_pilot_check_valve = {
    .name = "hydraulic.pilot_check_valve",
    .kind = HL_KIND_Q,
    .summary = "pilot-operated check valve: opens forward above p_f, or by pilot pressure",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = pcheck_init,
    .step = pcheck_step,
    .equations = "open if c1 > c2 + p_f or c_pilot > (c1 - c2)/phi + c2 + p_f; open: q2 = "
                 "turbulent flow through K_s solved against the lines (both directions), "
                 "closed: q2 = 0; q1 = -q2; p = c + Zc*q; pilot port q = 0, p = max(c, 0); "
                 "x = 1 open, 0 closed  [Hopsan HydraulicPilotControlledCheckValve]",
};
