/* hydraulic.pressure_source_q — a pressure source of Q type (Q component).
 *
 * Equations (Hopsan HydraulicPressureSourceQ):
 *   p1 = p,  q1 = (p - c1)/Zc1,
 * i.e. the flow that the C component at P1 must take for its line p = c + Zc*q to give p
 * (q1 > 0 out of the source into the C component, node.h). Unlike the C-type
 * hydraulic.pressure_source it sits between C components (a volume, a line), as in
 * Hopsan's validation models. p may follow a signal (input port "p").
 * A C component with Zc1 = 0 (an ideal source, a tank) cannot take such a flow (Hopsan
 * divides by zero there): init() warns, naming the component, and the step then writes
 * q1 = 0 and p1 = c1 (the C side keeps its pressure) rather than an infinite flow.
 * Check: tests/lib/pumps/test_pumps.c (pressure_source_q).
 */
#include <math.h>

#include <hoplite/component.h>

#include "pumps_types.h"

enum { P1 };
enum { PAR_P };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "outlet held at p (q1 > 0 out of the source)"},
};
_Static_assert(HL_COUNT(ports) == P1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_P] = {"p", "Pa", 1.0e5, 0.0, HUGE_VAL, HL_PAR_INPUT, "set pressure (absolute)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_P + 1, "params[]: one row per parameter index");

static hl_status psource_q_init(hl_comp *c)
{
    /* C components are initialised before Q ones, so Zc at P1 is known here */
    double zc = hl_port(c, P1)[HL_HYD_ZC];
    if (!(zc > 0.0))
        hl_comp_warn(c, "P1.Zc",
                     "the C component at P1 has Zc = %g: a Q-type pressure source cannot set "
                     "the pressure there and delivers no flow; put a volume or line at P1",
                     zc);
    return HL_OK;
}

static hl_status psource_q_step(hl_comp *c, double t)
{
    (void)t;
    double *n = hl_port(c, P1);
    double zc = n[HL_HYD_ZC];
    if (zc > 0.0) {
        n[HL_HYD_Q] = (hl_pin(c, PAR_P) - n[HL_HYD_C]) / zc;
        n[HL_HYD_P] = hl_pin(c, PAR_P);
    } else {
        n[HL_HYD_Q] = 0.0;
        n[HL_HYD_P] = n[HL_HYD_C];
    }
    return HL_OK;
}

const hl_type hl_type_hydraulic_pressure_source_q = {
    .name = "hydraulic.pressure_source_q",
    .kind = HL_KIND_Q,
    .summary = "pressure source of Q type, p1 = p, q1 = (p - c1)/Zc1",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = psource_q_init,
    .step = psource_q_step,
    .equations = "p1 = p; q1 = (p - c1)/Zc1 (Zc1 = 0: q1 = 0, p1 = c1, warned at init)  "
                 "[Hopsan HydraulicPressureSourceQ]",
};
