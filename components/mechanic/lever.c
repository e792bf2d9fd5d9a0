/* mechanic.lever — a lever with a mass at its output end: motion ratio w, force ratio 1/w
 * (Q component).
 *
 * Model (Hopsan MechanicTranslationalMassWithLever): a lever pivoted at one end, P1 at
 * distance L_1 from the pivot and P2 at L_1 + L_2, so that
 *   w = (L_1 + L_2)/L_1,   v2 = -w*v1,   x2 = -w*x1,   F1 = w*F2 (static, massless),
 * with the mass m (and viscous friction B) at P2. The wave variables of P1 are carried to P2
 * through the ratio, c1' = c1/w, Zc1' = Zc1/w^2, and the mass obeys
 *   m*v2' + (B + Zc1/w^2 + Zc2)*v2 = c1/w - c2,
 * integrated as Hopsan's DoubleIntegratorWithDamping (the trapezoidal rule, in its order
 * of floating-point operations), with
 * u = (c1/w - c2)/m and w0 = (B + Zc1/w^2 + Zc2)*dt/m:
 *   v_n = ((2 - w0) v_{n-1} + dt (u_n + u_{n-1}))/(2 + w0),
 *   x_n = x_{n-1} + dt/2 (v_n + v_{n-1}).
 * Outputs: x2 = x, v2 = v, x1 = -x/w, v1 = -v/w, F1 = w*(c1/w - Zc1/w^2 * v) = c1 + Zc1*v1,
 * F2 = c2 + Zc2*v2, me1 = m*w (Hopsan's value), me2 = m.
 * Sign convention (node.h): as for mechanic.mass, a positive force at P1 (c1 > 0) pushes the
 * output P2 towards positive x2; w = 1 (L_2 = 0) is a plain mass without a length offset.
 * hoplite's addition: L_1 and L_2 are signal inputs (constants in Hopsan), so the ratio may
 * follow a signal, w recomputed every step; with a constant ratio the results are Hopsan's.
 * w must stay positive (L_1 > 0, L_2 > -L_1). m and B are signal inputs as in Hopsan.
 * Initialise (Hopsan): x = -w*x1_0, v = -w*v1_0 written to P2, u history
 * (F1_0/w - F2_0)/m (Hopsan writes (F1_0 - F2_0)/m, the same for w = 1 or zero start forces).
 * Check: tests/lib/mechanic/test_mechanic_lib.c (lever_force, lever_velocity).
 */
#include <math.h>

#include <hoplite/component.h>

#include "mechanic_types.h"

enum { P1, P2 };
enum { PAR_L1, PAR_L2, PAR_M, PAR_B };

typedef struct {
    double x; /* position of P2, m */
    double v; /* velocity of P2, m/s */
    double u; /* input history (c1/w - c2)/m, m/s^2 */
} lever_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL,
            "input end, L_1 from the pivot (x1 = -x/w, v1 = -v/w)"},
    [P2] = {"P2", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL,
            "output end with the mass, L_1 + L_2 from the pivot (x2 = x, v2 = v)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_L1] = {"L_1", "m", 1.0, 1e-12, HUGE_VAL, HL_PAR_INPUT, "distance from the pivot to P1",
                NULL},
    [PAR_L2] = {"L_2", "m", 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                "distance from P1 to P2 (motion ratio w = (L_1 + L_2)/L_1 > 0)", NULL},
    [PAR_M] = {"m", "kg", 1.0, 1e-12, HUGE_VAL, HL_PAR_INPUT, "mass at P2", NULL},
    [PAR_B] = {"B", "N*s/m", 10.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "viscous friction at P2", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_B + 1, "params[]: one row per parameter index");

/* Motion ratio w = v2/(-v1); fails (returns 0) unless positive and finite. */
static int lever_ratio(const hl_comp *c, double *w)
{
    const double l1 = hl_pin(c, PAR_L1);
    *w = (l1 + hl_pin(c, PAR_L2)) / l1;
    return *w > 0.0 && isfinite(*w);
}

static hl_status lever_init(hl_comp *c)
{
    lever_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double w;
    if (!lever_ratio(c, &w))
        return hl_comp_fail(c, HL_ERR_RANGE, "L_2",
                            "motion ratio (L_1 + L_2)/L_1 = %g must be positive", w);
    const double m = hl_pin(c, PAR_M);
    s->x = -n1[HL_MEC_X] * w;
    s->v = -n1[HL_MEC_V] * w;
    s->u = (n1[HL_MEC_F] / w - n2[HL_MEC_F]) / m;
    n2[HL_MEC_X] = s->x;
    n2[HL_MEC_V] = s->v;
    n1[HL_MEC_ME] = m * w;
    n2[HL_MEC_ME] = m;
    return HL_OK;
}

static hl_status lever_step(hl_comp *c, double t)
{
    (void)t;
    lever_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double w;
    if (!lever_ratio(c, &w))
        return hl_comp_fail(c, HL_ERR_COMPONENT, "L_2",
                            "motion ratio (L_1 + L_2)/L_1 = %g must be positive", w);
    const double m = hl_pin(c, PAR_M);
    if (!(m > 0.0))
        return hl_comp_fail(c, HL_ERR_COMPONENT, "m", "mass m = %g kg must be positive", m);
    const double T = c->dt;
    const double c1 = n1[HL_MEC_C] / w, zc1 = n1[HL_MEC_ZC] / (w * w);
    const double c2 = n2[HL_MEC_C], zc2 = n2[HL_MEC_ZC];
    /* Hopsan's order (setDamping((B + Zx1 + Zx2)/m*dt) and DoubleIntegratorWithDamping::
     * integrate) */
    const double w0 = (hl_pin(c, PAR_B) + zc1 + zc2) / m * T;
    const double u = (c1 - c2) / m;
    const double v = (2.0 - w0) / (2.0 + w0) * s->v + T / (2.0 + w0) * (u + s->u);
    s->x += 0.5 * T * (v + s->v);
    s->v = v;
    s->u = u;

    n1[HL_MEC_V] = -v / w;
    n1[HL_MEC_X] = -s->x / w;
    n1[HL_MEC_F] = (c1 - zc1 * v) * w;
    n1[HL_MEC_ME] = m * w;
    n2[HL_MEC_V] = v;
    n2[HL_MEC_X] = s->x;
    n2[HL_MEC_F] = c2 + zc2 * v;
    n2[HL_MEC_ME] = m;
    return HL_OK;
}

const hl_type hl_type_mechanic_lever = {
    .name = "mechanic.lever",
    .kind = HL_KIND_Q,
    .summary = "lever with a mass at P2: motion ratio w = (L_1 + L_2)/L_1, force ratio 1/w",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(lever_state),
    .init = lever_init,
    .step = lever_step,
    .equations = "w = (L_1 + L_2)/L_1; m*v2' + (B + Zc1/w^2 + Zc2)*v2 = c1/w - c2, trapezoidal "
                 "(DoubleIntegratorWithDamping); x2 = x, v2 = v, x1 = -x/w, v1 = -v/w, "
                 "F1 = c1 + Zc1*v1, F2 = c2 + Zc2*v2, me1 = m*w, me2 = m  "
                 "[Hopsan MechanicTranslationalMassWithLever]",
};
