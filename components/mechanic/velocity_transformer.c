/* mechanic.velocity_transformer — an ideal velocity (and position) source (Q component).
 *
 * Equations (Hopsan MechanicVelocityTransformer):
 *   v1 = v,
 *   x1 = x (the input) when the x input is connected, else x1 = integral of v, trapezoidal
 *        (Hopsan's Integrator: x_n = x_{n-1} + dt/2 (v_n + v_{n-1})), starting at x's value,
 *   F1 = c1 + Zc1*v1  (the TLM boundary equation), me = m_e.
 * v > 0 moves the point out of the source into the C component at Pm1 (node.h), so it
 * compresses a spring there. With both inputs connected, or only x, the kinematic relation
 * between them is the user's (Hopsan warns; so does hoplite, at init).
 * Initialise (Hopsan): the integrator from (v, x) at start; Pm1 gets v, x and F = c + Zc*v.
 * Check: tests/lib/mechanic/test_mechanic_lib.c (vt_spring, vt_sine, vt_position_input).
 */
#include <math.h>

#include <hoplite/component.h>

#include "mechanic_types.h"

enum { PM1 };
enum { PAR_V, PAR_X, PAR_ME };

typedef struct {
    double x; /* integrated position, m */
    double v; /* velocity of the previous step, m/s */
} vt_state;

static const hl_port_def ports[] = {
    [PM1] = {"Pm1", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL, "the driven point"},
};
_Static_assert(HL_COUNT(ports) == PM1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_V] = {"v", "m/s", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "generated velocity", NULL},
    [PAR_X] = {"x", "m", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
               "generated position when connected, else the start position", NULL},
    [PAR_ME] = {"m_e", "kg", 10.0, 0.0, HUGE_VAL, 0, "equivalent mass reported at Pm1", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_ME + 1, "params[]: one row per parameter index");

/* Whether a parameter's signal input is connected (pin[] then points at the signal node). */
static int input_connected(const hl_comp *c, int par)
{
    return c->pin[par] != &c->par[par];
}

static hl_status vt_init(hl_comp *c)
{
    vt_state *s = c->state;
    double *n = hl_port(c, PM1);
    const int xin = input_connected(c, PAR_X), vin = input_connected(c, PAR_V);
    if (xin && !vin)
        hl_comp_warn(c, "x", "the position input is connected but the velocity is constant: "
                             "the kinematic relation between them is not enforced");
    else if (xin && vin)
        hl_comp_warn(c, "x", "both position and velocity inputs are connected: the kinematic "
                             "relation between them is not enforced");
    s->v = hl_pin(c, PAR_V);
    s->x = hl_pin(c, PAR_X);
    n[HL_MEC_ME] = c->par[PAR_ME];
    n[HL_MEC_F] = n[HL_MEC_C] + n[HL_MEC_ZC] * s->v;
    n[HL_MEC_X] = s->x;
    n[HL_MEC_V] = s->v;
    return HL_OK;
}

static hl_status vt_step(hl_comp *c, double t)
{
    (void)t;
    vt_state *s = c->state;
    double *n = hl_port(c, PM1);
    const double v = hl_pin(c, PAR_V);
    double x;
    if (input_connected(c, PAR_X)) {
        x = hl_pin(c, PAR_X);
    } else {
        s->x += 0.5 * c->dt * (v + s->v);
        x = s->x;
    }
    s->v = v;
    n[HL_MEC_F] = n[HL_MEC_C] + n[HL_MEC_ZC] * v;
    n[HL_MEC_X] = x;
    n[HL_MEC_V] = v;
    return HL_OK;
}

const hl_type hl_type_mechanic_velocity_transformer = {
    .name = "mechanic.velocity_transformer",
    .kind = HL_KIND_Q,
    .summary = "ideal velocity source: v = input, x = its integral (or the x input), "
               "F = c + Zc*v",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(vt_state),
    .init = vt_init,
    .step = vt_step,
    .equations = "v1 = v; x1 = x if the x input is connected, else x_n = x_{n-1} + "
                 "dt/2 (v_n + v_{n-1}) from x; F1 = c1 + Zc1*v1; me = m_e  "
                 "[Hopsan MechanicVelocityTransformer]",
};
