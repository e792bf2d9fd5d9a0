/* mechanic.spring — a linear spring between two points (C component).
 *
 * Equations (Hopsan MechanicTranslationalSpring; TLM_NOTES "Components"):
 *   Zc  = k*dt / (1 - alpha)                                          [N*s/m]
 *   c1' = (1 - alpha)*(c2 + 2*Zc*v2) + alpha*c1
 *   c2' = (1 - alpha)*(c1 + 2*Zc*v1) + alpha*c2
 * with v positive into the spring at each port (node.h), so pushing both ends inwards
 * compresses it and raises both forces. alpha = 0 (default) is the lossless TLM spring;
 * 0 < alpha < 1 adds Hopsan's first-order filter of the wave variables (numerical damping).
 * Initialise (Hopsan): c1 = F2_0 + Zc*v2_0, c2 = F1_0 + Zc*v1_0 from the start values, so a
 * spring starts with the force its ports' start values give. k may follow a signal.
 * Check: tests/components/test_mechanic.c (oscillator, spring_static).
 */
#include <math.h>

#include <hoplite/component.h>

#include "mechanic_types.h"

enum { P1, P2 };
enum { PAR_K, PAR_ALPHA };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL, "end 1 (v1 > 0 compresses)"},
    [P2] = {"P2", HL_DOMAIN_MECHANIC, HL_DIR_POWER, 0, NULL, "end 2 (v2 > 0 compresses)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_K] = {"k", "N/m", 100.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "spring coefficient", NULL},
    [PAR_ALPHA] = {"alpha", "", 0.0, 0.0, 0.99, 0,
                   "filter coefficient of the wave variables (damping)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_ALPHA + 1, "params[]: one row per parameter index");

typedef struct {
    double dta; /* dt/(1 - alpha), s: Zc = k*dta, without a division per step */
} spring_state;

static hl_status spring_init(hl_comp *c)
{
    spring_state *s = c->state;
    double k = hl_pin(c, PAR_K), alpha = c->par[PAR_ALPHA];
    s->dta = c->dt / (1.0 - alpha);
    double zc = k * s->dta;
    /* The nodes hold the start values here (merged by the kernel: an explicit start on
     * either port of a node wins), so read them rather than this port's own hl_start(). */
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double c1 = n2[HL_MEC_F] + zc * n2[HL_MEC_V];
    double c2 = n1[HL_MEC_F] + zc * n1[HL_MEC_V];
    n1[HL_MEC_C] = c1;
    n2[HL_MEC_C] = c2;
    n1[HL_MEC_ZC] = zc;
    n2[HL_MEC_ZC] = zc;
    return HL_OK;
}

static hl_status spring_step(hl_comp *c, double t)
{
    (void)t;
    const spring_state *s = c->state;
    double alpha = c->par[PAR_ALPHA];
    double zc = hl_pin(c, PAR_K) * s->dta;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double c1 = n1[HL_MEC_C], c2 = n2[HL_MEC_C];
    n1[HL_MEC_C] = (1.0 - alpha) * (c2 + 2.0 * zc * n2[HL_MEC_V]) + alpha * c1;
    n2[HL_MEC_C] = (1.0 - alpha) * (c1 + 2.0 * zc * n1[HL_MEC_V]) + alpha * c2;
    n1[HL_MEC_ZC] = zc;
    n2[HL_MEC_ZC] = zc;
    return HL_OK;
}

/* The spring against the heavier of the masses at its ends (me, written by the Q
 * components in their init): omega = sqrt(k/me). The heavier end, because a fixed end
 * reports a nominal me of its own (mechanic.fixed_position's me). */
static int spring_max_step(const hl_comp *c, hl_step_limit *lim)
{
    double me = fmax(hl_port(c, P1)[HL_MEC_ME], hl_port(c, P2)[HL_MEC_ME]);
    if (!(me > 0.0))
        return 0;
    return hl_step_limit_oscillation(lim, sqrt(hl_pin(c, PAR_K) / me),
                                     "the period 2*pi*sqrt(me/k) of the spring and its mass");
}

const hl_type hl_type_mechanic_spring = {
    .name = "mechanic.spring",
    .kind = HL_KIND_C,
    .summary = "linear spring k between P1 and P2",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(spring_state),
    .init = spring_init,
    .step = spring_step,
    .equations = "Zc = k*dt/(1-alpha); c1' = (1-alpha)*(c2 + 2*Zc*v2) + alpha*c1; "
                 "c2' = (1-alpha)*(c1 + 2*Zc*v1) + alpha*c2; init: c1 = F2 + Zc*v2, "
                 "c2 = F1 + Zc*v1  [Hopsan MechanicTranslationalSpring]",
    .max_step = spring_max_step,
};
