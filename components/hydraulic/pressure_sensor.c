/* hydraulic.pressure_sensor — reports the p of the node it reads (S component).
 *
 * Equation (Hopsan HydraulicPressureSensor): out = p of the node at P1, as the node holds it.
 * Sensors run in the S group, before C and Q, so at the end of a step out holds the value
 * the Q component wrote in the previous step (TLM_NOTES "Step semantics"). P1 only reads:
 * it is neither the node's C nor its Q port and may join any hydraulic node; like Hopsan's
 * read port it may stay unconnected (then out is P1's start value).
 * Check: tests/components/test_hydraulic.c (sensors).
 */
#include <hoplite/component.h>

#include "hydraulic_types.h"

enum { P1, OUT };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_READ | HL_PORT_OPTIONAL, NULL,
            "node to measure (read only)"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "Pa", "pressure"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status pressure_sensor_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, hl_port(c, P1)[HL_HYD_P]);
    return HL_OK;
}

static hl_status pressure_sensor_init(hl_comp *c)
{
    return pressure_sensor_step(c, 0.0);
}

const hl_type hl_type_hydraulic_pressure_sensor = {
    .name = "hydraulic.pressure_sensor",
    .kind = HL_KIND_S,
    .summary = "pressure sensor, out = p at P1 [Pa]",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = 0,
    .init = pressure_sensor_init,
    .step = pressure_sensor_step,
    .equations = "out = p(P1)  [Hopsan HydraulicPressureSensor]",
};
