/* mechanic.fixed_position — a point that does not move (Q component).
 *
 * Equations (Hopsan MechanicFixedPosition; TLM_NOTES "Components"):
 *   v = 0,  x = x0 (P1's start position),  F = c  (p = c + Zc*v with v = 0),  me = m_e.
 * m_e is the equivalent mass the fixed point reports to the C side (Hopsan's default 1 kg).
 * Hopsan writes v and me only at init; nothing else writes them at this node, so writing
 * v, x and me every step as well changes no result and keeps the node consistent.
 * Check: tests/components/test_mechanic.c (spring_static).
 */
#include <math.h>

#include <hoplite/component.h>

#include "mechanic_types.h"

enum { P1 };
enum { PAR_ME };

typedef struct {
    double x0; /* m */
} fixed_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL, "the fixed point"},
};
_Static_assert(HL_COUNT(ports) == P1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_ME] = {"m_e", "kg", 1.0, 0.0, HUGE_VAL, 0, "equivalent mass reported at P1", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_ME + 1, "params[]: one row per parameter index");

static hl_status fixed_step(hl_comp *c, double t)
{
    (void)t;
    const fixed_state *s = c->state;
    double *n = hl_port(c, P1);
    n[HL_MEC_V] = 0.0;
    n[HL_MEC_X] = s->x0;
    n[HL_MEC_F] = n[HL_MEC_C];
    n[HL_MEC_ME] = c->par[PAR_ME];
    return HL_OK;
}

static hl_status fixed_init(hl_comp *c)
{
    fixed_state *s = c->state;
    s->x0 = hl_port(c, P1)[HL_MEC_X];
    double *n = hl_port(c, P1);
    n[HL_MEC_V] = 0.0;
    n[HL_MEC_ME] = c->par[PAR_ME];
    return HL_OK;
}

const hl_type hl_type_mechanic_fixed_position = {
    .name = "mechanic.fixed_position",
    .kind = HL_KIND_Q,
    .summary = "fixed point: v = 0, x = start position, F = c",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(fixed_state),
    .init = fixed_init,
    .step = fixed_step,
    .equations = "v = 0; x = x0 (start value); F = c; me = m_e  [Hopsan MechanicFixedPosition]",
};
