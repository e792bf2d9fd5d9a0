/* mechanic.force_source — an ideal force source (C component).
 *
 * Equations (Hopsan MechanicForceTransformer; TLM_NOTES "Components"):
 *   c = F,  Zc = 0,
 * so the Q component at the node (a mass) feels F whatever its velocity. F > 0 at a mass's
 * P1 pushes the mass towards its P2 side (positive x, node.h); at its P2, towards P1.
 * F may follow a signal (the input port "F"). init() also writes the node force.
 * Check: tests/components/test_mechanic.c (sign_force, mass_accel).
 */
#include <math.h>

#include <hoplite/component.h>

#include "mechanic_types.h"

enum { P1 };
enum { PAR_F };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL, "point where the force acts"},
};
_Static_assert(HL_COUNT(ports) == P1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_F] = {"F", "N", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, "generated force", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_F + 1, "params[]: one row per parameter index");

static hl_status fsrc_step(hl_comp *c, double t)
{
    (void)t;
    double *n = hl_port(c, P1);
    n[HL_MEC_C] = hl_pin(c, PAR_F);
    n[HL_MEC_ZC] = 0.0;
    return HL_OK;
}

static hl_status fsrc_init(hl_comp *c)
{
    hl_port(c, P1)[HL_MEC_F] = hl_pin(c, PAR_F);
    if (!hl_pin_live(c, PAR_F))
        hl_comp_set_constant(c); /* c and Zc never change */
    return fsrc_step(c, 0.0);
}

const hl_type hl_type_mechanic_force_source = {
    .name = "mechanic.force_source",
    .kind = HL_KIND_C,
    .summary = "ideal force source, c = F, Zc = 0",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = fsrc_init,
    .step = fsrc_step,
    .equations = "c = F; Zc = 0  [Hopsan MechanicForceTransformer]",
};
