/* hydraulic.pressure_compensator — a pressure compensating valve: a normally open valve
 * that throttles P1 -> P2 to hold p_open - p_close at p_ref (Q component).
 *
 * Equations (Hopsan HydraulicPressureCompensatingValve; TLM_NOTES "Components"). The
 * state is a turbulent flow coefficient x ((m^3/s)/Pa^0.5), q2 = x*sqrt(p1 - p2):
 *   x_max = q_nom/sqrt(p_nom),  Cs = sqrt(p_nom)/k_cs,  Cf = 1/(k_cf*sqrt(p_nom)),
 * with node pressures of the previous step:
 *   b1  = Cs + Cf*(p1 - p2)
 *   xs  = x_max - (p_open - p_ref - p_close)/b1                  static target
 *   xsh = hysteresis of width p_h/b1 around xs, from x_prev
 *   x   = 1/(1 + s/wc) of xsh, wc = 1/tao, bilinear, clamped to [0, x_max]
 *   q2  = turbulent flow through x solved against the lines (hoplite/tlm.h), q1 = -q2;
 *   pilot ports P_OPEN, P_CLOSE: q = 0, p = max(c, 0).
 * Starts fully open (x = x_max); the output xv holds its start value (default 0) until the
 * first step, as in Hopsan, which does not write it at initialise. In steady state the valve closes in proportion to the
 * excess of p_open - p_close over p_ref: p_open - p_close = p_ref + (x_max - x)*b1. As the
 * compensator of a constant-flow valve (forklift thesis, section 2.2), P_OPEN reads the
 * pressure upstream of the metering orifice and P_CLOSE the pressure downstream of it, so
 * the orifice sees a drop of about p_ref whatever the supply pressure, and its flow stays
 * at Cq*A*sqrt(2*p_ref/rho); below p_ref + the open valve's own drop the valve is fully
 * open and the flow falls as sqrt(dp) of the supply. p_nom is a constant 7e6 Pa in Hopsan;
 * here a parameter with that default.
 * Check: tests/lib/valves/test_valves.c (compensator_flow, compensator_low).
 */
#include <math.h>

#include <hoplite/component.h>

#include "valves_types.h"

#include "valves_tlm.h"

enum { P1, P2, P_OPEN, P_CLOSE, XV };
enum { PAR_PREF, PAR_PH, PAR_TAO, PAR_KCS, PAR_KCF, PAR_QNOM, PAR_PNOM };

typedef struct {
    double cs, cf, xmax;
    double x_prev;
    hl_lowpass lp;
} comp_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "inlet (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "outlet (q2 > 0 for flow P1 -> P2)"},
    [P_OPEN] = {"P_OPEN", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
                "pilot pressure acting to close the valve (no flow)"},
    [P_CLOSE] = {"P_CLOSE", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
                 "pilot pressure acting with the spring to open the valve (no flow)"},
    [XV] = {"xv", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "",
            "equivalent spool position: flow coefficient x, (m^3/s)/Pa^0.5"},
};
_Static_assert(HL_COUNT(ports) == XV + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_PREF] = {"p_ref", "Pa", 2.0e6, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                  "reference pressure difference p_open - p_close (spring setting)", NULL},
    [PAR_PH] = {"p_h", "Pa", 5.0e5, 0.0, HUGE_VAL, HL_PAR_INPUT, "hysteresis width", NULL},
    [PAR_TAO] = {"tao", "s", 0.01, 1e-12, HUGE_VAL, 0, "time constant of the spool", NULL},
    [PAR_KCS] = {"k_cs", "m^3/(s*Pa)", 1.0e-8, 1e-300, HUGE_VAL, 0,
                 "steady-state pressure-flow gradient due to the spring", NULL},
    [PAR_KCF] = {"k_cf", "m^3/(s*Pa)", 1.0e-8, 1e-300, HUGE_VAL, 0,
                 "steady-state pressure-flow gradient due to the flow forces", NULL},
    [PAR_QNOM] = {"q_nom", "m^3/s", 1.0e-3, 0.0, HUGE_VAL, 0,
                  "flow of the fully open valve at the pressure drop p_nom", NULL},
    [PAR_PNOM] = {"p_nom", "Pa", VLV_P_NOM_DEFAULT, 1e-300, HUGE_VAL, 0,
                  "nominal pressure drop (a constant 7e6 Pa in Hopsan)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_PNOM + 1, "params[]: one row per parameter index");

static hl_status comp_init(hl_comp *c)
{
    comp_state *s = c->state;
    double sq = sqrt(c->par[PAR_PNOM]);
    s->xmax = c->par[PAR_QNOM] / sq;
    s->cs = sq / c->par[PAR_KCS];
    s->cf = 1.0 / (c->par[PAR_KCF] * sq);
    s->x_prev = s->xmax;
    s->lp.u = s->xmax;
    s->lp.y = s->xmax;
    /* Hopsan does not write xv at initialise: it holds its start value (default 0) until
     * the first step, although the spool starts open */
    hl_out(c, XV, hl_start(c, XV, 0, HL_SIG_VALUE));
    return HL_OK;
}

static hl_status comp_step(hl_comp *c, double t)
{
    (void)t;
    comp_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double *no = hl_port(c, P_OPEN), *nc = hl_port(c, P_CLOSE);
    double b1 = s->cs + s->cf * (n1[HL_HYD_P] - n2[HL_HYD_P]);
    double xs = s->xmax - (no[HL_HYD_P] - hl_pin(c, PAR_PREF) - nc[HL_HYD_P]) / b1;
    double xsh = hl_hysteresis(xs, hl_pin(c, PAR_PH) / b1, s->x_prev);
    double x = hl_lowpass_step(&s->lp, xsh, c->dt, 2.0 * c->par[PAR_TAO], 0.0, s->xmax);
    hl_hyd_restriction(hl_hyd_turbulent_flow, x, n1, n2);
    vlv_pilot_port(no);
    vlv_pilot_port(nc);
    s->x_prev = x;
    hl_out(c, XV, x);
    return HL_OK;
}

const hl_type hl_type_hydraulic_pressure_compensator = {
    .name = "hydraulic.pressure_compensator",
    .kind = HL_KIND_Q,
    .summary = "pressure compensator: throttles P1 -> P2 to hold p_open - p_close at p_ref",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(comp_state),
    .init = comp_init,
    .step = comp_step,
    .equations = "x_max = q_nom/sqrt(p_nom); Cs = sqrt(p_nom)/k_cs; Cf = 1/(k_cf*sqrt(p_nom)); "
                 "b1 = Cs + Cf*(p1 - p2) (previous step); xs = x_max - (p_open - p_ref - "
                 "p_close)/b1; xsh = hysteresis(xs, p_h/b1, x_prev); x = 1/(1 + tao*s) of xsh, "
                 "bilinear, clamped to [0, x_max], starts at x_max; q2 = turbulent flow "
                 "through Ks = x against the lines; q1 = -q2; pilot ports q = 0, p = max(c, 0)"
                 "  [Hopsan HydraulicPressureCompensatingValve]",
};
