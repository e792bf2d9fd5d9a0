/* hydraulic.flow_source — an ideal flow source (Q component).
 *
 * Equations (Hopsan HydraulicFlowSourceQ; TLM_NOTES "Components"):
 *   q = q_set,  p = max(c + Zc*q, 0),
 * q_set > 0 pushes oil out of the source into the C component at P1 (node.h), raising its
 * pressure. q may follow a signal (the input port "q"). Like Hopsan, init() does one step.
 * Check: tests/components/test_hydraulic.c (volume_fill, sign_flow_source).
 */
#include <math.h>

#include <hoplite/component.h>

#include "hydraulic_types.h"

enum { P1 };
enum { PAR_Q };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "outlet, q > 0 leaves the source"},
};
_Static_assert(HL_COUNT(ports) == P1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_Q] = {"q", "m^3/s", 1.0e-3, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
               "set flow out of the source into the node", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_Q + 1, "params[]: one row per parameter index");

static hl_status fsource_step(hl_comp *c, double t)
{
    (void)t;
    double *n = hl_port(c, P1);
    double q = hl_pin(c, PAR_Q);
    double p = n[HL_HYD_C] + n[HL_HYD_ZC] * q;
    if (p < 0.0) /* not fmax(): keep a NaN visible to the kernel's check */
        p = 0.0;
    n[HL_HYD_Q] = q;
    n[HL_HYD_P] = p;
    return HL_OK;
}

static hl_status fsource_init(hl_comp *c)
{
    return fsource_step(c, 0.0);
}

const hl_type hl_type_hydraulic_flow_source = {
    .name = "hydraulic.flow_source",
    .kind = HL_KIND_Q,
    .summary = "ideal flow source, q out of the source into the node",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = fsource_init,
    .step = fsource_step,
    .equations = "q = q_set; p = max(c + Zc*q, 0)  [Hopsan HydraulicFlowSourceQ]",
};
