/* hydraulic.counterbalance_valve — a counterbalance valve with a spool force balance, a
 * flow-force term and a pilot (Q component). hoplite's own model (TLM_NOTES
 * "Counterbalance valve"); Hopsan has no such component (its overcentre valve is
 * hydraulic.overcentre_valve).
 *
 * Spool (poppet) opening x in m, 0 <= x <= x_max, from the force balance
 *   B*dx/dt + (k_s + k_ff*|dp|)*x = A*(dp + kappa*p_pil - p_ref),
 *   dp = p1 - p2,  p_pil = max(p_pilot - p2, 0)  (0 when P_PILOT is not connected),
 * at the pressures of this step. A is the
 * area the pressures act on, kappa the pilot area ratio, p_ref the setting (A*p_ref is the
 * spring preload), k_s the spring rate and B the viscous damping. The steady flow force on
 * a spool edge is F_ff = 2*Cq*w*cos(69 deg)*x*dp (forklift thesis section 2.3, "Equation
 * 11"), a closing force proportional to x*dp: k_ff (m) is its coefficient 2*Cq*w*cos(delta)
 * and enters as an extra, pressure-dependent stiffness. k_ff = 0 (the default) switches
 * it off. The pilot piston pushes against the outlet pressure p2 (a non-vented valve), so
 * the valve cracks at p1 = p_ref + p2 - kappa*p_pil: the opening pressure falls by kappa
 * per pascal of pilot pressure.
 * Discretisation: trapezoidal rule with the stiffness of the step,
 *   x_n = ((B/dt - K/2)*x_(n-1) + (F_n + F_(n-1))/2) / (B/dt + K/2),  K = k_s + k_ff*|dp|,
 * then clamped to [0, x_max] (the clamped x is stored), solved together with the flow:
 * the pressures p1 = c1 - Zc1*q(x), p2 = c2 + Zc2*q(x) of this step enter F_n, and x is
 * the root of x = clamp(x_n(x)) on [0, x_max] by bisection (45 halvings). Unlike Hopsan's
 * explicit pressure valves (previous-step pressures), this keeps the stiff loop valve ->
 * flow -> pressure -> valve stable at the usual time steps. B = 0 gives the static
 * balance x = F/K. init() puts the spool at the static balance of the start pressures.
 * Flow: opening area w*x, Ks = Cq*w*x*sqrt(2/rho), and the smooth laminar-turbulent law
 *   q = Ks*dp / (dp^2 + p_tr^2)^(1/4)
 * (laminar below about p_tr, turbulent above) solved against the TLM lines by bracketed
 * Newton, with the cavitation guard of hoplite/tlm.h (valves_tlm.h). Pilot port: q = 0,
 * p = max(c, 0).
 * Steady state: with q through the valve, dp solves
 *   dp = p_ref - kappa*p_pil + (k_s + k_ff*dp)*x/A,   q = Cq*w*x*sqrt(2/rho)*dp/(dp^2+p_tr^2)^(1/4),
 * so the back pressure dp grows with the flow, more steeply with the flow-force term on.
 * Check: tests/lib/valves/test_valves.c (cb_closed, cb_pilot, cb_flow_force).
 */
#include <math.h>

#include <hoplite/component.h>

#include "valves_types.h"

#include "valves_tlm.h"

enum { P1, P2, P_PILOT, XV };
enum {
    PAR_PREF,
    PAR_KAPPA,
    PAR_A,
    PAR_KS,
    PAR_KFF,
    PAR_B,
    PAR_XMAX,
    PAR_W,
    PAR_CQ,
    PAR_RHO,
    PAR_PTR
};

typedef struct {
    double x;      /* opening of the previous step, m */
    double f_prev; /* net pressure force of the previous step, N */
} cb_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "load side, inlet (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "outlet (q2 > 0 for flow P1 -> P2)"},
    [P_PILOT] = {"P_PILOT", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_OPTIONAL, NULL,
                 "pilot pressure acting to open the valve (no flow; optional)"},
    [XV] = {"xv", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "spool opening x"},
};
_Static_assert(HL_COUNT(ports) == XV + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_PREF] = {"p_ref", "Pa", 1.0e7, 0.0, HUGE_VAL, HL_PAR_INPUT,
                  "setting: cracking pressure drop with no pilot pressure", NULL},
    [PAR_KAPPA] = {"kappa", "", 3.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "pilot area ratio", NULL},
    [PAR_A] = {"A", "m^2", 1.0e-4, 1e-12, HUGE_VAL, 0, "area the pressures act on", NULL},
    [PAR_KS] = {"k_s", "N/m", 1.0e5, 1e-9, HUGE_VAL, 0, "spring rate", NULL},
    [PAR_KFF] =
        {"k_ff", "m", 0.0, 0.0, HUGE_VAL, 0,
         "flow-force coefficient 2*Cq*w*cos(delta), force per opening per pressure drop (0 = off)",
         NULL},
    [PAR_B] = {"B", "N*s/m", 500.0, 0.0, HUGE_VAL, 0, "viscous damping of the spool", NULL},
    [PAR_XMAX] = {"x_max", "m", 2.0e-3, 1e-12, HUGE_VAL, 0, "full opening", NULL},
    [PAR_W] = {"w", "m", 1.57e-2, 0.0, HUGE_VAL, 0,
               "area gradient of the opening (opening area / x)", NULL},
    [PAR_CQ] = {"Cq", "", 0.67, 0.0, HUGE_VAL, 0, "flow coefficient", NULL},
    [PAR_RHO] = {"rho", "kg/m^3", 870.0, 1e-6, HUGE_VAL, 0, "oil density", NULL},
    [PAR_PTR] = {"p_tr", "Pa", 5.0e4, 0.0, HUGE_VAL, 0,
                 "laminar-turbulent transition pressure drop (0 = purely turbulent)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_PTR + 1, "params[]: one row per parameter index");

/* What one opening x gives in this step: the flow solved against the lines, the
 * pressures, and the spool position the trapezoidal balance asks for. */
typedef struct {
    double c1, zc1, c2, zc2, cp; /* wave variables; cp < 0 when no pilot */
    double x_prev, f_prev, bd;   /* previous opening and force, B/dt */
} cb_ctx;

static double cb_ks(const hl_comp *c, double x)
{
    return c->par[PAR_CQ] * c->par[PAR_W] * x * sqrt(2.0 / c->par[PAR_RHO]);
}

/* Net opening force A*(dp + kappa*p_pil - p_ref), N, and stiffness k_s + k_ff*|dp|, N/m,
 * at pressures p1, p2 and pilot wave cp (< 0: none). */
static double cb_force(const hl_comp *c, double p1, double p2, double cp, double *stiff)
{
    double dp = p1 - p2;
    double ppil = 0.0;
    if (cp >= 0.0) {
        ppil = cp - p2;
        if (ppil < 0.0)
            ppil = 0.0;
    }
    *stiff = c->par[PAR_KS] + c->par[PAR_KFF] * fabs(dp);
    return c->par[PAR_A] * (dp + hl_pin(c, PAR_KAPPA) * ppil - hl_pin(c, PAR_PREF));
}

/* The opening the balance gives when the valve is at x in this step (unclamped); f is the
 * force at x. */
static double cb_target(const hl_comp *c, const cb_ctx *k, double x, double *f)
{
    double q = vlv_smooth_flow(cb_ks(c, x), c->par[PAR_PTR], k->c1, k->c2, k->zc1 + k->zc2);
    double p1 = k->c1 - k->zc1 * q, p2 = k->c2 + k->zc2 * q;
    double stiff;
    *f = cb_force(c, p1, p2, k->cp, &stiff);
    if (k->bd == 0.0) /* no damping: the static balance */
        return *f / stiff;
    return ((k->bd - 0.5 * stiff) * k->x_prev + 0.5 * (*f + k->f_prev)) / (k->bd + 0.5 * stiff);
}

static double clamp_x(double x, double xmax)
{
    if (x > xmax)
        return xmax;
    if (x < 0.0)
        return 0.0;
    return x;
}

static hl_status cb_init(hl_comp *c)
{
    cb_state *s = c->state;
    const double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double cp = hl_port_n(c, P_PILOT) > 0 ? hl_port(c, P_PILOT)[HL_HYD_P] : -1.0;
    double k;
    s->f_prev = cb_force(c, n1[HL_HYD_P], n2[HL_HYD_P], cp, &k);
    s->x = clamp_x(s->f_prev / k, c->par[PAR_XMAX]);
    hl_out(c, XV, s->x);
    return HL_OK;
}

static hl_status cb_step(hl_comp *c, double t)
{
    (void)t;
    cb_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    int pilot = hl_port_n(c, P_PILOT) > 0;
    cb_ctx k = {n1[HL_HYD_C], n1[HL_HYD_ZC], n2[HL_HYD_C], n2[HL_HYD_ZC],
                pilot ? fmax(hl_port(c, P_PILOT)[HL_HYD_C], 0.0) : -1.0,
                s->x, s->f_prev, c->par[PAR_B] / c->dt};
    double xmax = c->par[PAR_XMAX];
    /* Solve x = clamp(target(x)): h(x) = x - clamp(target(x)) is <= 0 at 0 and >= 0 at
     * x_max, and continuous; bisection to 1e-12 of x_max. */
    double f = 0.0, x;
    double g0 = clamp_x(cb_target(c, &k, 0.0, &f), xmax);
    if (g0 <= 0.0) {
        x = 0.0;
    } else {
        double fm;
        double gm = clamp_x(cb_target(c, &k, xmax, &fm), xmax);
        if (gm >= xmax) {
            x = xmax;
            f = fm;
        } else {
            double lo = 0.0, hi = xmax;
            for (int it = 0; it < 45; it++) {
                double mid = 0.5 * (lo + hi);
                double g = clamp_x(cb_target(c, &k, mid, &fm), xmax);
                if (mid - g > 0.0)
                    hi = mid;
                else
                    lo = mid;
            }
            x = 0.5 * (lo + hi);
            cb_target(c, &k, x, &f);
        }
    }
    s->x = x;
    s->f_prev = f;
    vlv_smooth_restriction(cb_ks(c, x), c->par[PAR_PTR], n1, n2);
    if (pilot)
        vlv_pilot_port(hl_port(c, P_PILOT));
    hl_out(c, XV, x);
    return HL_OK;
}

const hl_type hl_type_hydraulic_counterbalance_valve = {
    .name = "hydraulic.counterbalance_valve",
    .kind = HL_KIND_Q,
    .summary = "counterbalance valve: spool force balance with pilot and flow-force term",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(cb_state),
    .init = cb_init,
    .step = cb_step,
    .equations = "B*dx/dt + (k_s + k_ff*|dp|)*x = A*(dp + kappa*p_pil - p_ref), dp = p1 - p2, "
                 "p_pil = max(p_pilot - p2, 0) (previous step), trapezoidal, x clamped to "
                 "[0, x_max]; Ks = Cq*w*x*sqrt(2/rho); q = Ks*dp/(dp^2 + p_tr^2)^(1/4) solved "
                 "against the lines (bracketed Newton), cavitation guard; pilot port q = 0, "
                 "p = max(c, 0)  [hoplite; TLM_NOTES \"Counterbalance valve\"; forklift thesis "
                 "sections 2.3, 5.2]",
};
