/* hydraulic.check_valve — a check (non-return) valve, turbulent when open (Q component).
 *
 * Equations (Hopsan HydraulicCheckValve; TLM_NOTES "Components"):
 *   q2 = Ks*(sqrt(c1 - c2 + K^2/4) - K/2),  K = Ks*(Zc1 + Zc2)     when c1 > c2,
 *   q2 = 0                                                        otherwise,
 *   q1 = -q2,  p1 = c1 + Zc1*q1,  p2 = c2 + Zc2*q2,
 * i.e. q = Ks*sqrt(p1 - p2) solved exactly against the TLM lines, forward (P1 -> P2) only.
 * Cavitation guard of hoplite/tlm.h; the open/closed test is made again on the guarded c, as
 * Hopsan does. K_s in (m^3/s)/Pa^0.5 (given as a plain number, as in Hopsan); it may follow
 * a signal. Output x (Hopsan's "position, for animation"): 1 when the valve opens in this
 * step (c1 > c2 before the cavitation guard, as Hopsan sets it), else 0; before the first
 * step it holds its start value (default 0). Like Hopsan, init() does no step.
 * Check: tests/lib/valves/test_valves.c (check_forward, check_reverse).
 */
#include <math.h>

#include <hoplite/component.h>

#include "valves_types.h"

#include "valves_tlm.h"

enum { P1, P2, OUT_X };
enum { PAR_KS };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "inlet (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "outlet (q2 >= 0, flow P1 -> P2 only)"},
    [OUT_X] = {"x", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "1 while open (c1 > c2), else 0"},
};
_Static_assert(HL_COUNT(ports) == OUT_X + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_KS] = {"K_s", "", 5.0e-7, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "flow coefficient of the open valve, q = K_s*sqrt(p1 - p2), (m^3/s)/Pa^0.5", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_KS + 1, "params[]: one row per parameter index");

static hl_status check_init(hl_comp *c)
{
    hl_out(c, OUT_X, hl_start(c, OUT_X, 0, HL_SIG_VALUE));
    return HL_OK;
}

static hl_status check_step(hl_comp *c, double t)
{
    (void)t;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    /* the open test of the law on the unguarded c, which is what Hopsan's x reports */
    hl_out(c, OUT_X, n1[HL_HYD_C] > n2[HL_HYD_C] ? 1.0 : 0.0);
    hl_hyd_restriction(vlv_check_law, hl_pin(c, PAR_KS), n1, n2);
    return HL_OK;
}

const hl_type hl_type_hydraulic_check_valve = {
    .name = "hydraulic.check_valve",
    .kind = HL_KIND_Q,
    .summary = "check valve: turbulent flow P1 -> P2 when c1 > c2, closed otherwise",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = check_init,
    .step = check_step,
    .equations = "K = K_s*(Zc1 + Zc2); q2 = K_s*(sqrt(c1 - c2 + K^2/4) - K/2) if c1 > c2, "
                 "else 0; q1 = -q2; p = c + Zc*q; cavitation guard as the turbulent orifice "
                 "(open test repeated on the guarded c); x = 1 if c1 > c2, else 0  "
                 "[Hopsan HydraulicCheckValve]",
};
