/* hydraulic.overcentre_valve — an overcentre (load-holding) valve opened by the load
 * pressure and, with the pilot area ratio a_ratio, by a pilot pressure (Q component).
 *
 * Equations (Hopsan HydraulicOverCenterValve, M. Axin; TLM_NOTES "Components"). The state
 * is a turbulent flow coefficient x ((m^3/s)/Pa^0.5), q2 = x*sqrt(p1 - p2):
 *   x_max = q_nom/sqrt(p_nom),  Cs = sqrt(p_nom)/k_cs,  Cf = 1/(k_cf*sqrt(p_nom)),
 * with node pressures of the previous step:
 *   b1  = Cs + Cf*(p1 - p2)
 *   xs  = (p1 - p_ref + a_ratio*p_control)/b1                   static target
 *   xsh = hysteresis of width p_h/b1 around xs, from x_prev
 *   x   = 1/(1 + s/wc) of xsh, wc = 1/tao, bilinear, clamped to [0, x_max], starts at 0
 *   q2  = turbulent flow through x solved against the lines (hoplite/tlm.h), q1 = -q2;
 *   pilot port P_CONTROL: q = 0, p = max(c, 0).
 * So the valve is closed while p1 + a_ratio*p_control < p_ref, and the load pressure at
 * which it opens falls by a_ratio for every pascal of pilot pressure. p1 and p_control are
 * absolute pressures, as in Hopsan.
 * Check: tests/lib/valves/test_valves.c (overcentre_pilot).
 */
#include <math.h>

#include <hoplite/component.h>

#include "valves_types.h"

#include "valves_tlm.h"

enum { P1, P2, P_CONTROL, XV };
enum { PAR_PREF, PAR_PH, PAR_ARAT, PAR_TAO, PAR_KCS, PAR_KCF, PAR_QNOM, PAR_PNOM };

typedef struct {
    double cs, cf, xmax;
    double x_prev;
    hl_lowpass lp;
} ocv_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "load side, inlet (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "valve side, outlet (q2 > 0 for flow P1 -> P2)"},
    [P_CONTROL] = {"P_CONTROL", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
                   "pilot pressure acting to open the valve (no flow)"},
    [XV] = {"xv", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "",
            "equivalent spool position: flow coefficient x, (m^3/s)/Pa^0.5"},
};
_Static_assert(HL_COUNT(ports) == XV + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_PREF] = {"p_ref", "Pa", 2.0e6, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                  "opening pressure with no pilot pressure (setting)", NULL},
    [PAR_PH] = {"p_h", "Pa", 5.0e5, 0.0, HUGE_VAL, HL_PAR_INPUT, "hysteresis width", NULL},
    [PAR_ARAT] = {"a_ratio", "", 5.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "pilot area ratio", NULL},
    [PAR_TAO] = {"tao", "s", 0.01, 1e-12, HUGE_VAL, 0, "time constant of the spool", NULL},
    [PAR_KCS] = {"k_cs", "m^3/(s*Pa)", 1.0e-8, 1e-300, HUGE_VAL, 0,
                 "steady-state pressure-flow gradient due to the spring", NULL},
    [PAR_KCF] = {"k_cf", "m^3/(s*Pa)", 1.0e-8, 1e-300, HUGE_VAL, 0,
                 "steady-state pressure-flow gradient due to the flow forces", NULL},
    [PAR_QNOM] = {"q_nom", "m^3/s", 1.0e-3, 0.0, HUGE_VAL, 0,
                  "flow of the fully open valve at the pressure drop p_nom", NULL},
    [PAR_PNOM] = {"p_nom", "Pa", VLV_P_NOM_DEFAULT, 1e-300, HUGE_VAL, 0, "nominal pressure drop",
                  NULL},
};
_Static_assert(HL_COUNT(params) == PAR_PNOM + 1, "params[]: one row per parameter index");

static hl_status ocv_init(hl_comp *c)
{
    ocv_state *s = c->state;
    double sq = sqrt(c->par[PAR_PNOM]);
    s->xmax = c->par[PAR_QNOM] / sq;
    s->cs = sq / c->par[PAR_KCS];
    s->cf = 1.0 / (c->par[PAR_KCF] * sq);
    s->x_prev = 0.0;
    s->lp.u = 0.0;
    s->lp.y = 0.0;
    hl_out(c, XV, hl_start(c, XV, 0, HL_SIG_VALUE)); /* not written by Hopsan's init */
    return HL_OK;
}

static hl_status ocv_step(hl_comp *c, double t)
{
    (void)t;
    ocv_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2), *np = hl_port(c, P_CONTROL);
    double p1 = n1[HL_HYD_P];
    double b1 = s->cs + s->cf * (p1 - n2[HL_HYD_P]);
    double xs = (p1 - hl_pin(c, PAR_PREF) + hl_pin(c, PAR_ARAT) * np[HL_HYD_P]) / b1;
    double xsh = hl_hysteresis(xs, hl_pin(c, PAR_PH) / b1, s->x_prev);
    double x = hl_lowpass_step(&s->lp, xsh, c->dt, 2.0 * c->par[PAR_TAO], 0.0, s->xmax);
    hl_hyd_restriction(hl_hyd_turbulent_flow, x, n1, n2);
    vlv_pilot_port(np);
    s->x_prev = x;
    hl_out(c, XV, x);
    return HL_OK;
}

const hl_type hl_type_hydraulic_overcentre_valve = {
    .name = "hydraulic.overcentre_valve",
    .kind = HL_KIND_Q,
    .summary = "overcentre valve: opens when p1 + a_ratio*p_control exceeds p_ref",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(ocv_state),
    .init = ocv_init,
    .step = ocv_step,
    .equations = "x_max = q_nom/sqrt(p_nom); Cs = sqrt(p_nom)/k_cs; Cf = 1/(k_cf*sqrt(p_nom)); "
                 "b1 = Cs + Cf*(p1 - p2) (previous step); xs = (p1 - p_ref + "
                 "a_ratio*p_control)/b1; xsh = hysteresis(xs, p_h/b1, x_prev); x = 1/(1 + "
                 "tao*s) of xsh, bilinear, clamped to [0, x_max], starts at 0; q2 = turbulent "
                 "flow through Ks = x against the lines; q1 = -q2; pilot port q = 0, p = "
                 "max(c, 0)  [Hopsan HydraulicOverCenterValve]",
};
