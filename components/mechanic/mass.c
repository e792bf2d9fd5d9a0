/* mechanic.mass — a body of mass m with viscous friction B and a spring k to ground,
 * moving between two ports (Q component).
 *
 * Model (Hopsan MechanicTranslationalMass; TLM_NOTES "Components"): the body's position x
 * (= x2, positive towards P2, node.h) obeys
 *   m*x'' + (B + Zc1 + Zc2)*x' + k*x = c1 - c2
 * where the line impedances Zc1, Zc2 of the C components at both ports act as extra
 * damping because F1 = c1 + Zc1*v1 = c1 - Zc1*v and F2 = c2 + Zc2*v. Discretised as
 * Hopsan does, with two bilinear (Tustin) filters, s -> (2/dt)*(1 - z^-1)/(1 + z^-1):
 *   x = G_x(s) (c1 - c2),          G_x = 1 / (m s^2 + (B + Zc1 + Zc2) s + k)
 *   v = G_v(s) (c1 - c2 - k*x),    G_v = 1 / (m s + (B + Zc1 + Zc2))
 * (SecondOrderTransferFunction / FirstOrderTransferFunction), the denominators refreshed
 * every step with the current Zc. With b = B + Zc1 + Zc2, T = dt, u = c1 - c2:
 *   x_n = (T^2 (u_n + 2 u_{n-1} + u_{n-2}) - (2kT^2 - 8m) x_{n-1}
 *          - (kT^2 - 2bT + 4m) x_{n-2}) / (kT^2 + 2bT + 4m)
 *   v_n = (T (w_n + w_{n-1}) - (bT - 2m) v_{n-1}) / (bT + 2m),   w = u - k*x
 * evaluated in Hopsan's order of floating-point operations (coefficients as setDen forms
 * them, x_n = (1/cy0)*(cu0 u_n + cu1 u_{n-1} + cu2 u_{n-2} - cy1 x_{n-1} - cy2 x_{n-2}) summed
 * left to right, likewise v_n). The x recursion is a double integrator damped by b/m, so a
 * rounding error e of x_n stays as an offset of about e*m/(b*T); with x near 10 m and
 * b*T/m = 1e-4 a systematically different rounding drifts by ~3e-7 m/s, which fails the
 * bouncing-ball validation case at the bottom of its late bounces (micrometres).
 * Gravity (hoplite): with the +x axis inclined by theta above the horizontal, the external
 * force u = c1 - c2 includes -m*g*sin(theta); theta = 0 (the default) is Hopsan's mass.
 * Limits: when x leaves [x_min, x_max] it is clamped, v = 0, and the filters restart from
 * rest there (x history = x_lim, u history = c1 - c2, v history = 0; Hopsan feeds the v
 * filter's input history with c1 - c2 too, which we keep for identical results).
 * Outputs: x2 = x, x1 = L - x, v2 = v, v1 = -v, F1 = c1 + Zc1*v1, F2 = c2 + Zc2*v2,
 * me = m at both ports. L = x1_0 + x2_0 from the start values (Hopsan's body length, 0
 * when the start positions agree, x1 = -x2, which is node.h's convention).
 * Initialise: x history from the start position x2_0 and velocity v2_0 (x_{-1} = x2_0,
 * x_{-2} = x2_0 - v2_0*dt; Hopsan intends this but reads its step before it is set),
 * u history F1_0 - F2_0, v history v2_0. Start velocities must satisfy v1_0 = -v2_0.
 * Check: tests/components/test_mechanic.c (oscillator, mass_accel, mass_limit, sign_force).
 */
#include <math.h>

#include <hoplite/component.h>

#include "mechanic_types.h"

enum { P1, P2 };
enum { PAR_M, PAR_B, PAR_K, PAR_XMIN, PAR_XMAX, PAR_THETA, PAR_G };

typedef struct {
    double xu1, xu2; /* G_x input history u_{n-1}, u_{n-2}, N */
    double xy1, xy2; /* G_x output history x_{n-1}, x_{n-2}, m */
    double vu1;      /* G_v input history w_{n-1}, N */
    double vy1;      /* G_v output history v_{n-1}, m/s */
    double len;      /* L = x1 + x2 at start, m */
    double fg;       /* gravity along +x, m*g*sin(theta), N (0 on the level) */
    /* the filter coefficients of the last (b, k): the same values and the same two
     * divisions as forming them every step, done again only when b or k changes (b holds
     * the neighbours' Zc, which a volume or a cylinder keeps for many steps) */
    double key_b, key_k;
    double rcy0, cy1, cy2; /* 1/cy0 and cy1, cy2 of G_x */
    double rdv1, dv0;      /* 1/dv1 and dv0 of G_v */
} mass_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL, "end 1 (x1 = -x, v1 = -v)"},
    [P2] = {"P2", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL, "end 2 (x2 = x, v2 = v)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_M] = {"m", "kg", 100.0, 1e-12, HUGE_VAL, 0, "mass", NULL},
    [PAR_B] = {"B", "N*s/m", 10.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "viscous friction coefficient",
               NULL},
    [PAR_K] = {"k", "N/m", 0.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
               "spring coefficient pulling x towards 0", NULL},
    [PAR_XMIN] = {"x_min", "m", -1.0e300, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                  "minimum position of P2 (x)", NULL},
    [PAR_XMAX] = {"x_max", "m", 1.0e300, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                  "maximum position of P2 (x)", NULL},
    [PAR_THETA] =
        {"theta", "rad", 0.0, -HUGE_VAL, HUGE_VAL, 0,
         "inclination of the +x axis (towards P2) above the horizontal: gravity pulls the body "
         "with m*g*sin(theta) towards P1 (90 deg: x points up); 0 = no gravity (Hopsan)",
         NULL},
    [PAR_G] = {"g", "m/s^2", 9.80665, 0.0, HUGE_VAL, 0, "acceleration of gravity", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_G + 1, "params[]: one row per parameter index");

/* At an end stop: hold x at the limit, stop, and restart both filters from rest there. */
static void mass_stop(mass_state *s, double xlim, double u, double *x, double *v)
{
    *x = xlim;
    *v = 0.0;
    s->xu1 = s->xu2 = u;
    s->xy1 = s->xy2 = xlim;
    s->vu1 = u;
    s->vy1 = 0.0;
}

static hl_status mass_init(hl_comp *c)
{
    mass_state *s = c->state;
    const double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double f1 = n1[HL_MEC_F], f2 = n2[HL_MEC_F];
    double x2 = n2[HL_MEC_X], v2 = n2[HL_MEC_V];
    if (n1[HL_MEC_V] != -v2)
        return hl_comp_fail(c, HL_ERR_INIT, "P1.v",
                            "start velocities disagree: P1.v = %g m/s must be -P2.v = %g m/s",
                            n1[HL_MEC_V], -v2);
    s->len = n1[HL_MEC_X] + x2;
    s->fg = c->par[PAR_THETA] == 0.0 ? 0.0
                                      : c->par[PAR_M] * c->par[PAR_G] * sin(c->par[PAR_THETA]);
    s->xu1 = s->xu2 = f1 - f2 - s->fg;
    s->xy1 = x2;
    s->xy2 = x2 - v2 * c->dt;
    s->vu1 = f1 - f2 - s->fg - hl_pin(c, PAR_K) * x2;
    s->vy1 = v2;
    s->key_b = NAN; /* no coefficients yet */
    double *w1 = hl_port(c, P1), *w2 = hl_port(c, P2);
    w1[HL_MEC_ME] = c->par[PAR_M];
    w2[HL_MEC_ME] = c->par[PAR_M];
    return HL_OK;
}

static hl_status mass_step(hl_comp *c, double t)
{
    (void)t;
    mass_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    const double m = c->par[PAR_M];
    const double k = hl_pin(c, PAR_K);
    const double T = c->dt;
    const double c1 = n1[HL_MEC_C], zc1 = n1[HL_MEC_ZC];
    const double c2 = n2[HL_MEC_C], zc2 = n2[HL_MEC_ZC];
    const double b = hl_pin(c, PAR_B) + zc1 + zc2;
    const double u = c1 - c2 - s->fg; /* - 0.0 on the level: Hopsan's u, bit for bit */

    /* G_x = 1/(m s^2 + b s + k), bilinear. The coefficients and the sum are formed in
     * Hopsan's order (SecondOrderTransferFunction::setDen and ::update): the recursion is
     * a lightly damped double integrator, so each rounding error of x becomes a lasting
     * offset of about 1/(b*T/m) times itself; over 10^6 steps a different order drifts by
     * micrometres (the bouncing-ball validation case). */
    const double cu0 = T * T, cu1 = 2.0 * T * T, cu2 = T * T;
    if (b != s->key_b || k != s->key_k) {
        const double cy0 = k * T * T + 2.0 * b * T + 4.0 * m;
        s->cy1 = 2.0 * k * T * T - 8.0 * m;
        s->cy2 = k * T * T - 2.0 * b * T + 4.0 * m;
        s->rcy0 = 1.0 / cy0;
        s->dv0 = b * T - 2.0 * m;
        s->rdv1 = 1.0 / (b * T + 2.0 * m);
        s->key_b = b;
        s->key_k = k;
    }
    const double cy1 = s->cy1, cy2 = s->cy2;
    double x = s->rcy0 *
               (cu0 * u + cu1 * s->xu1 + cu2 * s->xu2 - cy1 * s->xy1 - cy2 * s->xy2);
    s->xu2 = s->xu1;
    s->xu1 = u;
    s->xy2 = s->xy1;
    s->xy1 = x;

    /* G_v = 1/(m s + b), bilinear, input u - k*x with the new x; Hopsan's order
     * (FirstOrderTransferFunction::setDen and ::update) */
    double w = u - k * x;
    double v = s->rdv1 * (T * w + T * s->vu1 - s->dv0 * s->vy1);
    s->vu1 = w;
    s->vy1 = v;

    /* lower limit first, then upper (Hopsan's order: with x_min > x_max, x_max wins) */
    const double xmin = hl_pin(c, PAR_XMIN), xmax = hl_pin(c, PAR_XMAX);
    if (x < xmin)
        mass_stop(s, xmin, u, &x, &v);
    if (x > xmax)
        mass_stop(s, xmax, u, &x, &v);

    n1[HL_MEC_V] = -v;
    n1[HL_MEC_X] = s->len - x;
    n1[HL_MEC_F] = c1 - zc1 * v;
    n1[HL_MEC_ME] = m;
    n2[HL_MEC_V] = v;
    n2[HL_MEC_X] = x;
    n2[HL_MEC_F] = c2 + zc2 * v;
    n2[HL_MEC_ME] = m;
    return HL_OK;
}

/* The step against the body on its own spring k to ground (omega = sqrt(k/m)); springs and
 * oil columns at the ports check themselves against the mass (me). */
static int mass_max_step(const hl_comp *c, hl_step_limit *lim)
{
    return hl_step_limit_oscillation(lim, sqrt(hl_pin(c, PAR_K) / c->par[PAR_M]),
                                     "the period 2*pi*sqrt(m/k) of the mass on its spring k");
}

const hl_type hl_type_mechanic_mass = {
    .name = "mechanic.mass",
    .kind = HL_KIND_Q,
    .summary = "translational mass with viscous friction, spring to ground and end stops",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(mass_state),
    .init = mass_init,
    .step = mass_step,
    .equations = "m*x'' + (B + Zc1 + Zc2)*x' + k*x = c1 - c2 - m*g*sin(theta), discretised as Tustin filters "
                 "x = (c1-c2)/(m s^2 + (B+Zc1+Zc2) s + k), v = (c1-c2-k*x)/(m s + B+Zc1+Zc2); "
                 "at x_min/x_max: clamp x, v = 0, restart the filters; x2 = x, x1 = L - x, "
                 "v2 = v, v1 = -v, F = c + Zc*v, me = m  [Hopsan MechanicTranslationalMass]",
    .max_step = mass_max_step,
};
