/* hydraulic.relief_valve — a pressure relief valve with first-order spool dynamics and
 * hysteresis (Q component).
 *
 * Equations (Hopsan HydraulicPressureReliefValve, P. Krus; TLM_NOTES "Components"). The
 * valve state is a turbulent flow coefficient x (Hopsan's "equivalent spool position"
 * xv, (m^3/s)/Pa^0.5), q2 = x*sqrt(p1 - p2):
 *   x_max = q_nom/sqrt(p_nom),  Cs = sqrt(p_nom)/k_cs,  Cf = 1/(k_cf*sqrt(p_nom)),
 * with dp = p1 - p2 from the node pressures of the previous step and Zs = Zc1 + Zc2:
 *   b1    = Cs + Cf*dp          (b1 = Cs when Cf*dp < 0)
 *   gamma = 2*sqrt|dp| / (2*sqrt|dp| + Zs*x_prev)   (1 when the denominator is 0)
 *   b2    = max(gamma*Zs*sqrt|dp|, 0)
 *   xs    = (gamma*c1 + b2*x_prev/2 - p_max) / (b1 + b2)      static target
 *   xsh   = hysteresis of width p_h/(b1 + b2) around xs, from x_prev
 *   x     = 1/(1 + s/wc) of xsh, wc = (1 + b2/b1)/tao, bilinear, clamped to [0, x_max]
 *           (evaluated with one division: relief_step)
 *   q2    = turbulent flow through x solved against the lines (hoplite/tlm.h), q1 = -q2.
 * In steady state with Zs*x << sqrt(dp) this is x*(Cs + Cf*dp) = p1 - p_max: closed below
 * the cracking pressure p_max, and above it, at dp = p_nom, q = k_cs*(p1 - p_max) for the
 * spring alone (k_cf -> inf): k_cs and k_cf are the steady-state pressure-flow gradients
 * due to the spring and to the flow forces. b1, b2 and gamma use the previous step's
 * pressures, so the valve lags its node by one step, as Hopsan's does. p_nom is a constant 7e6 Pa in
 * Hopsan's relief valve; here it is a parameter with that default.
 * Cavitation guard of hoplite/tlm.h (Hopsan's guard keeps the filtered x of the step).
 * Check: tests/lib/valves/test_valves.c (relief_crack, relief_line, relief_hopsan).
 */
#include <math.h>

#include <hoplite/component.h>

#include "valves_types.h"

#include "valves_tlm.h"

enum { P1, P2, XV };
enum { PAR_PMAX, PAR_TAO, PAR_PH, PAR_KCS, PAR_KCF, PAR_QNOM, PAR_PNOM };

typedef struct {
    double cs, cf, xmax; /* constants from k_cs, k_cf, q_nom, p_nom */
    double x_prev;       /* x of the previous step */
    hl_lowpass lp;
} relief_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "high-pressure side (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "low-pressure side (q2 > 0 for relief flow P1 -> P2)"},
    [XV] = {"xv", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "",
            "equivalent spool position: flow coefficient x, (m^3/s)/Pa^0.5"},
};
_Static_assert(HL_COUNT(ports) == XV + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_PMAX] = {"p_max", "Pa", 2.0e7, 0.0, HUGE_VAL, HL_PAR_INPUT | HL_PAR_PRESSURE_SETTING,
                  "opening (cracking) pressure", NULL},
    [PAR_TAO] = {"tao", "s", 0.01, 1e-12, HUGE_VAL, HL_PAR_INPUT, "time constant of the spool",
                 NULL},
    [PAR_PH] = {"p_h", "Pa", 5.0e5, 0.0, HUGE_VAL, HL_PAR_INPUT, "hysteresis width", NULL},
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

static hl_status relief_init(hl_comp *c)
{
    relief_state *s = c->state;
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

static hl_status relief_step(hl_comp *c, double t)
{
    (void)t;
    relief_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double dp = n1[HL_HYD_P] - n2[HL_HYD_P];
    double zs = n1[HL_HYD_ZC] + n2[HL_HYD_ZC];
    double pmax = hl_pin(c, PAR_PMAX), tao = hl_pin(c, PAR_TAO), ph = hl_pin(c, PAR_PH);

    double b1 = s->cs + dp * s->cf;
    if (dp * s->cf < 0.0)
        b1 = s->cs;
    double adp = fabs(dp);
    double sq = sqrt(adp);
    double den = 2.0 * sq + zs * s->x_prev;
    double x;
    if (den > 0.0) {
        /* gamma = 2*sq/den and 1/(b1 + b2) share the denominator den: with
         * e = (b1 + b2)*den = b1*den + 2*Zs*|dp| (b2*den = gamma*Zs*sq*den = 2*Zs*|dp|),
         * xs*e = 2*sq*c1 + Zs*|dp|*x_prev - p_max*den, the hysteresis width times e is
         * p_h*den, and 2/wc times e is 2*tao*b1*den. The hysteresis is taken on the values
         * times e (> 0: the order is kept) and the low-pass divides by e once; Hopsan's
         * six divisions become one on the step's dependency chain, which sets the time of
         * a step of a circuit with a relief valve (Position Servo 6 % faster). Results
         * differ from the unscaled form by rounding only. b2 >= 0 here, so Hopsan's
         * b2 = max(b2, 0) is implied. */
        double e = b1 * den + 2.0 * zs * adp;
        double xse = 2.0 * sq * n1[HL_HYD_C] + zs * adp * s->x_prev - pmax * den;
        double xshe = hl_hysteresis(xse, ph * den, s->x_prev * e);
        x = vlv_lowpass_step_scaled(&s->lp, xshe, e, c->dt, 2.0 * tao * b1 * den, 0.0,
                                    s->xmax);
    } else {
        /* den = 0: sqrt|dp| = 0 and Zs*x_prev = 0 (den is a sum of two terms >= 0: Zc >= 0,
         * x in [0, x_max]), so gamma = 1 (Hopsan's guard) and b2 = 0 */
        double rb = 1.0 / b1;
        double xsh = hl_hysteresis((n1[HL_HYD_C] - pmax) * rb, ph * rb, s->x_prev);
        x = hl_lowpass_step(&s->lp, xsh, c->dt, 2.0 * tao * b1 * rb, 0.0, s->xmax);
    }

    hl_hyd_restriction(hl_hyd_turbulent_flow, x, n1, n2);
    s->x_prev = x;
    hl_out(c, XV, x);
    return HL_OK;
}

static int relief_max_step(const hl_comp *c, hl_step_limit *lim)
{
    return hl_step_limit_lag(lim, hl_pin(c, PAR_TAO), "the spool's time constant tao");
}

const hl_type hl_type_hydraulic_relief_valve = {
    .name = "hydraulic.relief_valve",
    .kind = HL_KIND_Q,
    .summary = "pressure relief valve, opens above p_max, first-order spool, hysteresis",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(relief_state),
    .init = relief_init,
    .step = relief_step,
    .equations = "x_max = q_nom/sqrt(p_nom); Cs = sqrt(p_nom)/k_cs; Cf = 1/(k_cf*sqrt(p_nom)); "
                 "dp = p1 - p2 (previous step); b1 = Cs + Cf*dp (Cs if Cf*dp < 0); gamma = "
                 "2*sqrt|dp|/(2*sqrt|dp| + (Zc1 + Zc2)*x_prev); b2 = gamma*(Zc1 + Zc2)*sqrt|dp|; "
                 "xs = (gamma*c1 + b2*x_prev/2 - p_max)/(b1 + b2); xsh = hysteresis(xs, "
                 "p_h/(b1 + b2), x_prev); x = 1/(1 + s/wc) of xsh, wc = (1 + b2/b1)/tao, "
                 "bilinear, clamped to [0, x_max]; q2 = turbulent flow through Ks = x against "
                 "the lines; q1 = -q2; cavitation guard  [Hopsan HydraulicPressureReliefValve]",
    .max_step = relief_max_step,
};
