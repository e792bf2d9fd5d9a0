/* mechanic.free_length_wall — an end stop with free travel: a massless point that moves
 * freely, damped by B, on the far side of stop_pos and is held at stop_pos once it gets
 * there (Q component). With a spring in front of it, it makes a one-sided contact: the spring
 * pushes on the stop but cannot pull on it.
 *
 * Equations (Hopsan MechanicFreeLengthWall, its .md "Theory"; the stop position stop_pos is
 * the current Hopsan version's parameter, 0 in the older sources): free, the point's own
 * force balance F1 = -B*v1 with F1 = c1 + Zc1*v1 gives
 *   v1 = -c1/(B + Zc1),   x1 = -c1/((B + Zc1) s),
 * each a bilinear (Tustin) filter of u = -c1 as Hopsan's FirstOrderTransferFunction, its
 * denominator refreshed every step with b = B + Zc1 (T = dt), in Hopsan's order of
 * floating-point operations (den {0, b} for x, {b, 0} for v):
 *   x_n = (1/(2 b_n)) (T u_n + T u_{n-1} + 2 b_n x_{n-1})
 *   v_n = (1/(b_n T)) (T u_n + T u_{n-1} - b_n T v_{n-1})
 * (the second is the static gain 1/b in the trapezoidal form; it equals u_n/b exactly once
 * its history is consistent, and alternates about it after a restart, as in Hopsan).
 * At the stop: if x_n <= stop_pos then x = stop_pos, v = 0, both filters restart there
 * (input history -c1, output history stop_pos and 0) and F1 = c1 + Zc1*v1 (= c1).
 * Free (x_n > stop_pos): F1 = 0, the point is in free space (Hopsan). me = m_e.
 * Sign convention (node.h): v1 > 0 moves the point out of the wall into the C component at
 * Pm1 (away from the stop, x grows); a positive c1 (the spring pushing) drives it towards
 * the stop.
 * Initialise (Hopsan): u history -c1 (the wave variable the C component at Pm1 set at its
 * initialisation), outputs from the start values x1_0 and v1_0.
 * B + Zc1 must be positive (a wall on a force source needs B > 0).
 * Check: tests/lib/mechanic/test_mechanic_lib.c (wall_stop, wall_bouncing_ball).
 */
#include <math.h>

#include <hoplite/component.h>

#include "mechanic_types.h"

enum { PM1 };
enum { PAR_B, PAR_ME, PAR_STOP };

typedef struct {
    double u1; /* input history -c1 of both filters, N */
    double x1; /* x filter output history, m */
    double v1; /* v filter output history, m/s */
} wall_state;

static const hl_port_def ports[] = {
    [PM1] = {"Pm1", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL,
             "the moving point (x > stop_pos free, x = stop_pos held)"},
};
_Static_assert(HL_COUNT(ports) == PM1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_B] = {"B", "N*s/m", 0.001, 0.0, HUGE_VAL, HL_PAR_INPUT,
               "viscous friction of the free point (B + Zc must be > 0)", NULL},
    [PAR_ME] = {"m_e", "kg", 1.0, 0.0, HUGE_VAL, 0, "equivalent mass reported at Pm1", NULL},
    [PAR_STOP] = {"stop_pos", "m", 0.0, -HUGE_VAL, HUGE_VAL, 0, "position of the stop", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_STOP + 1, "params[]: one row per parameter index");

static hl_status wall_init(hl_comp *c)
{
    wall_state *s = c->state;
    double *n = hl_port(c, PM1);
    s->u1 = -n[HL_MEC_C];
    s->x1 = n[HL_MEC_X];
    s->v1 = n[HL_MEC_V];
    n[HL_MEC_ME] = c->par[PAR_ME];
    return HL_OK;
}

static hl_status wall_step(hl_comp *c, double t)
{
    (void)t;
    wall_state *s = c->state;
    double *n = hl_port(c, PM1);
    const double c1 = n[HL_MEC_C], zc1 = n[HL_MEC_ZC];
    const double b = hl_pin(c, PAR_B) + zc1;
    if (!(b > 0.0))
        return hl_comp_fail(c, HL_ERR_COMPONENT, "B",
                            "B + Zc = %g N*s/m: the free point needs B + Zc > 0 (set B > 0 "
                            "when Pm1 meets a force source)",
                            b);
    /* Both filters in Hopsan's order (FirstOrderTransferFunction::setDen and ::update with
     * den = {0, b} for x and {b, 0} for v): the x filter works on positions of the size of
     * the travel, and its rounding decides where a free point meets the stop after many
     * steps. */
    const double u = -c1;
    const double T = c->dt;
    const double dx0 = 0.0 * T - 2.0 * b, dx1 = 0.0 * T + 2.0 * b;
    const double dv = b * T;
    double x = 1.0 / dx1 * (T * u + T * s->u1 - dx0 * s->x1);
    double v = 1.0 / dv * (T * u + T * s->u1 - dv * s->v1);
    const double stop = c->par[PAR_STOP];
    double f;
    if (x <= stop) {
        /* at the stop: held there, the filters restart from rest (Hopsan) */
        x = stop;
        v = 0.0;
        f = c1 + zc1 * v;
    } else {
        /* free: the point is in free space and carries no force (Hopsan writes F = 0) */
        f = 0.0;
    }
    s->u1 = u;
    s->x1 = x;
    s->v1 = v;
    n[HL_MEC_F] = f;
    n[HL_MEC_X] = x;
    n[HL_MEC_V] = v;
    n[HL_MEC_ME] = c->par[PAR_ME];
    return HL_OK;
}

const hl_type hl_type_mechanic_free_length_wall = {
    .name = "mechanic.free_length_wall",
    .kind = HL_KIND_Q,
    .summary = "end stop with free travel: moves freely (damped by B) above stop_pos, held "
               "at stop_pos",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(wall_state),
    .init = wall_init,
    .step = wall_step,
    .equations = "free: v = -c/(B+Zc), x = -c/((B+Zc) s), Tustin with b = B+Zc each step: "
                 "x_n = (T u_n + T u_{n-1} + 2b x_{n-1})/(2b), "
                 "v_n = (T u_n + T u_{n-1} - bT v_{n-1})/(bT), u = -c, F = 0; "
                 "x <= stop_pos: x = stop_pos, v = 0, filters restart, F = c + Zc*v; "
                 "me = m_e  [Hopsan MechanicFreeLengthWall]",
};
