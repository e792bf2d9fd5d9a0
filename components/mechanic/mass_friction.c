/* mechanic.mass_friction — a body of mass m with static and kinetic (Coulomb) friction,
 * stick-slip, viscous friction b and end stops, moving between two ports (Q component).
 *
 * Model (Hopsan MechanicTranslationalMassWithCoulombFriction and its utility
 * DoubleIntegratorWithDampingAndCoulombFriction, the Apache-2.0 version): the body's position
 * x (= x2, positive towards P2, node.h) obeys
 *   m*v' + (b + Zc1 + Zc2)*v = c1 - c2 - F_f,   x' = v
 * where the line impedances Zc1, Zc2 act as extra damping (F1 = c1 - Zc1*v, F2 = c2 + Zc2*v),
 * and the friction force F_f is
 *   stuck (v = 0):  F_f = c1 - c2 (the body stays) while |c1 - c2| < s*f_s,
 *   sliding:        F_f = s*f_k*sign(v),
 * with s = f_scale (hoplite's addition, default 1 = Hopsan; negative values count as 0) and
 * the static force taken as max(f_s, f_k), so that a run-time f_s < f_k cannot chatter.
 * Discretisation (Hopsan's, in accelerations): u = (c1 - c2)/m, us = s*f_s/m, uk = s*f_k/m,
 * w0 = (b + Zc1 + Zc2)*dt/m, U = the effective acceleration of the previous step:
 *   stuck:   if u >= us the body starts moving forwards, if u <= -us backwards; neither v nor x
 *            change in the step that detects the breakaway (Hopsan's one-step latency).
 *   sliding forwards (backwards: mirror, ue = u + uk):
 *            ue = u - uk; if ue < -(2 - w0)/dt*v - U (the trapezoidal step would reverse v):
 *            stick: v = 0, x kept, U = 0;
 *            else  v_n = ((2 - w0)*v_{n-1} + dt*(ue + U))/(2 + w0),
 *                  x_n = x_{n-1} + dt/2*(v_n + v_{n-1}),  U = ue.
 *   (this is the trapezoidal rule for m*v' + (b + Zc1 + Zc2)*v = m*ue.)
 * Gravity (hoplite): the +x axis inclined by theta above the horizontal adds -g*sin(theta)
 * to u (and so to the force that must exceed the static friction); theta = 0 is Hopsan's.
 * Limits: x < x_min: x = x_min, v = max(v, 0), U = 0; then x > x_max: x = x_max,
 * v = min(v, 0), U = 0 (Hopsan's order and restart).
 * Outputs: x2 = x, x1 = L - x, v2 = v, v1 = -v, F1 = c1 + Zc1*v1, F2 = c2 + Zc2*v2, me = m.
 * L = x1_0 + x2_0 from the start values (0 when x1 = -x2, node.h's convention).
 * Deviations from Hopsan, all outside its default use (a start at rest with zero start forces,
 * where the results are identical):
 *   - Hopsan seeds U with F1_0 - F2_0 in newtons while U is an acceleration; hoplite seeds it
 *     with the effective acceleration ((c1 - c2) - s*f_k*sign(v))/m when the body starts
 *     sliding (v2_0 != 0) and 0 when it starts at rest;
 *   - Hopsan always starts stuck, keeping a non-zero start velocity while the position does
 *     not move; hoplite starts sliding in the direction of v2_0 when v2_0 != 0;
 *   - Hopsan keeps the last sliding U when the body sticks, so the first step after the next
 *     breakaway uses the deceleration of the previous slip; hoplite resets U to 0 (the body's
 *     acceleration while stuck).
 * Check: tests/lib/mechanic/test_mechanic_lib.c (friction_*, stick_slip).
 */
#include <math.h>

#include <hoplite/component.h>

#include "mechanic_types.h"

enum { P1, P2 };
enum { PAR_M, PAR_B, PAR_FS, PAR_FK, PAR_XMIN, PAR_XMAX, PAR_FSCALE, PAR_THETA, PAR_G };

typedef struct {
    double x;   /* position of P2, m */
    double v;   /* velocity of P2, m/s */
    double u;   /* effective acceleration of the previous step (U), m/s^2 */
    double len; /* L = x1 + x2 at start, m */
    double ag;  /* gravity along +x, g*sin(theta), m/s^2 (0 on the level) */
    int mode;   /* 0 stuck, +1 sliding towards P2, -1 towards P1 */
} friction_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL, "end 1 (x1 = L - x, v1 = -v)"},
    [P2] = {"P2", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL, "end 2 (x2 = x, v2 = v)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_M] = {"m", "kg", 100.0, 1e-12, HUGE_VAL, 0, "mass", NULL},
    [PAR_B] = {"b", "N*s/m", 10.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "viscous friction coefficient",
               NULL},
    [PAR_FS] = {"f_s", "N", 50.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "static friction force: the body sticks while the net force is below f_scale*f_s",
                NULL},
    [PAR_FK] = {"f_k", "N", 45.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "kinetic (Coulomb) friction force while sliding", NULL},
    [PAR_XMIN] = {"x_min", "m", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                  "minimum position of P2 (x)", NULL},
    [PAR_XMAX] = {"x_max", "m", 1.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                  "maximum position of P2 (x)", NULL},
    [PAR_FSCALE] = {"f_scale", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,
                    "factor on f_s and f_k (1 = Hopsan); negative signal values count as 0", NULL},
    [PAR_THETA] =
        {"theta", "rad", 0.0, -HUGE_VAL, HUGE_VAL, 0,
         "inclination of the +x axis (towards P2) above the horizontal: gravity pulls the body "
         "with m*g*sin(theta) towards P1 (90 deg: x points up); 0 = no gravity (Hopsan)",
         NULL},
    [PAR_G] = {"g", "m/s^2", 9.80665, 0.0, HUGE_VAL, 0, "acceleration of gravity", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_G + 1, "params[]: one row per parameter index");

/* Friction scale from its (possibly signal-driven) input, never negative. */
static double friction_scale(const hl_comp *c)
{
    return fmax(hl_pin(c, PAR_FSCALE), 0.0);
}

static hl_status friction_init(hl_comp *c)
{
    friction_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    const double m = c->par[PAR_M];
    const double fs = hl_pin(c, PAR_FS), fk = hl_pin(c, PAR_FK);
    if (n1[HL_MEC_V] != -n2[HL_MEC_V])
        return hl_comp_fail(c, HL_ERR_INIT, "P1.v",
                            "start velocities disagree: P1.v = %g m/s must be -P2.v = %g m/s",
                            n1[HL_MEC_V], -n2[HL_MEC_V]);
    if (fs < fk)
        return hl_comp_fail(c, HL_ERR_RANGE, "f_s",
                            "static friction f_s = %g N is below kinetic friction f_k = %g N",
                            fs, fk);
    s->len = n1[HL_MEC_X] + n2[HL_MEC_X];
    s->x = n2[HL_MEC_X];
    s->v = n2[HL_MEC_V];
    s->mode = s->v > 0.0 ? 1 : (s->v < 0.0 ? -1 : 0);
    s->ag = c->par[PAR_THETA] == 0.0 ? 0.0 : c->par[PAR_G] * sin(c->par[PAR_THETA]);
    /* the C components have written c at init (S, C, then Q), so c1 - c2 is known here */
    s->u = s->mode == 0 ? 0.0
                        : (n1[HL_MEC_C] - n2[HL_MEC_C] -
                           (double)s->mode * friction_scale(c) * fk) / m - s->ag;
    n1[HL_MEC_ME] = m;
    n2[HL_MEC_ME] = m;
    return HL_OK;
}

static hl_status friction_step(hl_comp *c, double t)
{
    (void)t;
    friction_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    const double m = c->par[PAR_M];
    const double T = c->dt;
    const double c1 = n1[HL_MEC_C], zc1 = n1[HL_MEC_ZC];
    const double c2 = n2[HL_MEC_C], zc2 = n2[HL_MEC_ZC];
    const double scale = friction_scale(c);
    const double fk = hl_pin(c, PAR_FK);
    const double uk = scale * fk / m;
    const double us = scale * fmax(hl_pin(c, PAR_FS), fk) / m;
    const double w0 = (hl_pin(c, PAR_B) + zc1 + zc2) * T / m;
    const double u = (c1 - c2) / m - s->ag; /* - 0.0 on the level: Hopsan's u */

    if (s->mode == 0) {
        if (u >= us)
            s->mode = 1;
        else if (u <= -us)
            s->mode = -1;
    } else {
        /* the effective acceleration below which this step would reverse the velocity */
        const double ues = -(2.0 - w0) / T * s->v - s->u;
        const double ue = s->mode > 0 ? u - uk : u + uk;
        if (s->mode > 0 ? ues > ue : ues < ue) {
            s->v = 0.0;
            s->u = 0.0;
            s->mode = 0;
        } else {
            double v = ((2.0 - w0) * s->v + T * (ue + s->u)) / (2.0 + w0);
            s->x += 0.5 * T * (v + s->v);
            s->v = v;
            s->u = ue;
        }
    }

    const double xmin = hl_pin(c, PAR_XMIN), xmax = hl_pin(c, PAR_XMAX);
    if (s->x < xmin) {
        s->x = xmin;
        s->v = fmax(s->v, 0.0);
        s->u = 0.0;
    }
    if (s->x > xmax) {
        s->x = xmax;
        s->v = fmin(s->v, 0.0);
        s->u = 0.0;
    }

    const double v = s->v;
    n1[HL_MEC_V] = -v;
    n1[HL_MEC_X] = s->len - s->x;
    n1[HL_MEC_F] = c1 - zc1 * v;
    n1[HL_MEC_ME] = m;
    n2[HL_MEC_V] = v;
    n2[HL_MEC_X] = s->x;
    n2[HL_MEC_F] = c2 + zc2 * v;
    n2[HL_MEC_ME] = m;
    return HL_OK;
}

const hl_type hl_type_mechanic_mass_friction = {
    .name = "mechanic.mass_friction",
    .kind = HL_KIND_Q,
    .summary = "translational mass with static and kinetic (Coulomb) friction, stick-slip, "
               "viscous friction and end stops",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(friction_state),
    .init = friction_init,
    .step = friction_step,
    .equations =
        "m*v' + (b + Zc1 + Zc2)*v = c1 - c2 - m*g*sin(theta) - F_f, x' = v; stuck while |c1 - c2| < s*f_s "
        "(s = f_scale), sliding F_f = s*f_k*sign(v); trapezoidal in accelerations u = (c1-c2)/m, "
        "ue = u -+ s*f_k/m, w0 = (b+Zc1+Zc2)*dt/m: v_n = ((2-w0) v_{n-1} + dt (ue_n + "
        "ue_{n-1}))/(2+w0), x_n = x_{n-1} + dt/2 (v_n + v_{n-1}); sticks (v = 0) when the step "
        "would reverse v; at x_min/x_max: clamp x, v only away from the stop; x2 = x, "
        "x1 = L - x, v1 = -v, F = c + Zc*v, me = m  "
        "[Hopsan MechanicTranslationalMassWithCoulombFriction]",
};
