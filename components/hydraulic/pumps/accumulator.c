/* hydraulic.accumulator — a gas (bladder/piston) accumulator with an inlet restriction
 * (Q component).
 *
 * Model (Hopsan HydraulicAckumulator, Compgen-generated; TLM_NOTES "Gas accumulator"):
 * the state of charge x = V_oil/V0 (0 empty, 1 full of oil) follows the inlet flow through
 * the laminar conductance Kca, the gas obeys the polytropic law:
 *   dx/dt = Kca*(p1 - pa)/V0,           x clamped to [0, 1]      (trapezoidal)
 *   pa    = p0 / (1 - x)^kappa           i.e. pa*Va^kappa = p0*V0^kappa, Va = V0*(1 - x)
 *   q1    = -V0*dx/dt                    (q1 < 0 while charging: oil flows into this Q
 *                                         component, node.h)
 *   p1    = c1 + Zc1*q1                  (p1 = 0 when that comes out <= 0)
 * Discretisation (as Hopsan): with K = Kca*dt/(2*V0) and the previous step's values (_o),
 *   x  = limit(x_o + K*((p1 - pa) + (p1_o - pa_o)), 0, 1)
 *   v  = Kca*(p1 - pa)/V0 * dlim         (dlim = 1 inside the limits, 1e-9 at a limit)
 * solved each step for (x, v, q1, pa, p1) by two Newton-Raphson iterations from the
 * previous values, the second one damped by 0.67 (Hopsan's EquationSystemSolver weights
 * 1, 0.67), with Hopsan's Jacobian (the limit's slope taken as dlim, onPositive(p1) as a
 * constant). The 5x5 linear system is solved by elimination in closed form.
 * Outputs: pa gas pressure, Va gas volume, xmp state of charge, vmp its rate (1/s) and
 * V_oil = V0*xmp the oil volume (hoplite addition; V_oil = V0 - Va).
 * Start: x from the start value of xmp (default 0, empty); pa = p0/(1 - x)^kappa from it
 * (Hopsan takes pa's own start value, which only differs when it is inconsistent).
 * V0, Kca, kappa, p0 are signal inputs, as in Hopsan 2.24 (its HydraulicAckumulator creates
 * them as ports: input variables), and are read every step; a signal outside the ranges
 * below stops the run naming the parameter.
 * Check: tests/lib/pumps/test_pumps.c (acc_isothermal, acc_adiabatic, acc_sizing,
 * acc_outputs).
 */
#include <math.h>

#include <hoplite/component.h>

#include "pumps_types.h"

enum { P1, OUT_PA, OUT_VA, OUT_X, OUT_V, OUT_VOIL };
enum { PAR_V0, PAR_KCA, PAR_KAPPA, PAR_P0 };

typedef struct {
    double x, v, q1, pa, p1; /* values at the end of the previous step */
    int live;                /* a parameter follows a signal: check its range each step */
} acc_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "oil port (q1 < 0 while charging)"},
    [OUT_PA] = {"pa", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "Pa", "gas pressure"},
    [OUT_VA] = {"Va", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m^3", "gas volume V0*(1 - xmp)"},
    [OUT_X] = {"xmp", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "state of charge, oil volume / V0"},
    [OUT_V] = {"vmp", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "1/s", "rate of xmp"},
    [OUT_VOIL] = {"V_oil", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m^3", "oil volume V0*xmp"},
};
_Static_assert(HL_COUNT(ports) == OUT_VOIL + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_V0] = {"V0", "m^3", 1.0e-3, 1e-12, HUGE_VAL, HL_PAR_INPUT, "accumulator (gas) volume",
                NULL},
    [PAR_KCA] = {"Kca", "m^3/(s*Pa)", 1.0e-8, 1e-30, HUGE_VAL, HL_PAR_INPUT, "inlet conductance",
                 NULL},
    [PAR_KAPPA] = {"kappa", "", 1.2, 1.0, 2.0, HL_PAR_INPUT,
                   "polytropic exponent of the gas (1 isothermal, 1.4 adiabatic)", NULL},
    [PAR_P0] = {"p0", "Pa", 1.0e7, 1.0, HUGE_VAL, HL_PAR_INPUT, "precharge pressure (gas at V0)",
                NULL},
};
_Static_assert(HL_COUNT(params) == PAR_P0 + 1, "params[]: one row per parameter index");

/* Hopsan's limit() and dxLimit(): the slope is 1e-9 (not 0) at the limits, so that the
 * Jacobian stays regular. */
static double lim01(double x)
{
    return x > 1.0 ? 1.0 : (x < 0.0 ? 0.0 : x);
}
static double dlim01(double x)
{
    return (x >= 1.0 || x <= 0.0) ? 1e-9 : 1.0;
}

static void acc_write(hl_comp *c, const acc_state *s, double v0)
{
    hl_out(c, OUT_PA, s->pa);
    hl_out(c, OUT_VA, v0 * (1.0 - s->x));
    hl_out(c, OUT_X, s->x);
    hl_out(c, OUT_V, s->v);
    hl_out(c, OUT_VOIL, v0 * s->x);
}

/* The ranges of the parameter table, for values that follow a signal (constants were
 * checked when the model was built). */
static hl_status acc_check(hl_comp *c, double v0, double kca, double kappa, double p0)
{
    if (!(v0 >= 1e-12))
        return hl_comp_fail(c, HL_ERR_RANGE, "V0", "V0 = %g m^3, needs >= 1e-12", v0);
    if (!(kca >= 1e-30))
        return hl_comp_fail(c, HL_ERR_RANGE, "Kca", "Kca = %g m^3/(s*Pa), needs >= 1e-30",
                            kca);
    if (!(kappa >= 1.0 && kappa <= 2.0))
        return hl_comp_fail(c, HL_ERR_RANGE, "kappa", "kappa = %g, needs 1 <= kappa <= 2",
                            kappa);
    if (!(p0 >= 1.0))
        return hl_comp_fail(c, HL_ERR_RANGE, "p0", "p0 = %g Pa, needs >= 1", p0);
    return HL_OK;
}

static hl_status acc_init(hl_comp *c)
{
    acc_state *s = c->state;
    const double v0 = hl_pin(c, PAR_V0), kappa = hl_pin(c, PAR_KAPPA), p0 = hl_pin(c, PAR_P0);
    for (int i = PAR_V0; i <= PAR_P0; i++)
        s->live |= hl_pin_live(c, i);
    if (s->live) {
        hl_status st = acc_check(c, v0, hl_pin(c, PAR_KCA), kappa, p0);
        if (st != HL_OK)
            return st;
    }
    double x0 = hl_start(c, OUT_X, 0, HL_SIG_VALUE);
    if (!(x0 >= 0.0 && x0 < 1.0))
        return hl_comp_fail(c, HL_ERR_INIT, "xmp",
                            "start value of xmp = %g, needs 0 <= xmp < 1", x0);
    const double *n = hl_port(c, P1);
    s->x = x0;
    s->v = 0.0;
    s->q1 = n[HL_HYD_Q];
    s->p1 = n[HL_HYD_P];
    s->pa = p0 / pow(1.0 - x0, kappa);
    acc_write(c, s, v0);
    return HL_OK;
}

static hl_status acc_step(hl_comp *c, double t)
{
    (void)t;
    acc_state *s = c->state;
    double *n = hl_port(c, P1);
    const double c1 = n[HL_HYD_C], zc1 = n[HL_HYD_ZC];
    const double v0 = hl_pin(c, PAR_V0), kca = hl_pin(c, PAR_KCA);
    const double kappa = hl_pin(c, PAR_KAPPA), p0 = hl_pin(c, PAR_P0);
    if (s->live) {
        hl_status st = acc_check(c, v0, kca, kappa, p0);
        if (st != HL_OK)
            return st;
    }
    const double k = kca * c->dt / (2.0 * v0);
    /* Hopsan's "delayed part": -(K*(p1_o - pa_o) + x_o) */
    const double d = -k * (s->p1 - s->pa) - s->x;
    static const double weight[2] = {1.0, 0.67};

    double x = s->x, v = s->v, q = s->q1, pa = s->pa, p = s->p1;
    for (int it = 0; it < 2; it++) {
        double arg = k * (p - pa) - d;
        double xl = lim01(arg);
        double dl = dlim01(xl);
        double onpos = p > 0.0 ? 1.0 : 0.0;
        double g1mx = 1.0 - x;
        /* residuals */
        double f0 = x - xl;
        double f1 = v + kca * (pa - p) * dl / v0;
        double f2 = q + v0 * v;
        double f3 = pa - p0 / pow(g1mx, kappa);
        double f4 = p - (c1 + q * zc1) * onpos;
        /* Jacobian entries (rows 0..4 as the residuals) */
        double a = k * dlim01(arg);               /* d f0 / d pa = -d f0 / d p */
        double b = kca * dl / v0;                 /* d f1 / d pa = -d f1 / d p */
        double g = kappa * p0 / pow(g1mx, kappa + 1.0); /* -d f3 / d x */
        double z = zc1 * onpos;                   /* -d f4 / d q */
        /* elimination: e = dpa - dp */
        double e = (f3 + g * f0 - f4 - z * (f2 - v0 * f1)) / (1.0 + g * a + z * v0 * b);
        double dx = f0 - a * e;
        double dv = f1 - b * e;
        double dq = f2 - v0 * dv;
        double dp = f4 + z * dq;
        double dpa = f3 + g * dx;
        double w = weight[it];
        x -= w * dx;
        v -= w * dv;
        q -= w * dq;
        pa -= w * dpa;
        p -= w * dp;
    }
    s->x = x;
    s->v = v;
    s->q1 = q;
    s->pa = pa;
    s->p1 = p;
    n[HL_HYD_P] = p;
    n[HL_HYD_Q] = q;
    acc_write(c, s, v0);
    return HL_OK;
}

const hl_type hl_type_hydraulic_accumulator = {
    .name = "hydraulic.accumulator",
    .kind = HL_KIND_Q,
    .summary = "gas accumulator, precharge p0, volume V0, polytropic exponent kappa",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(acc_state),
    .init = acc_init,
    .step = acc_step,
    .equations = "dx/dt = Kca*(p1 - pa)/V0 (trapezoidal, x limited to [0, 1]); pa = "
                 "p0/(1 - x)^kappa; q1 = -V0*dx/dt; p1 = c1 + Zc1*q1 (0 if negative); "
                 "two Newton iterations per step (weights 1, 0.67); Va = V0*(1 - x), "
                 "V_oil = V0*x  [Hopsan HydraulicAckumulator]",
};
