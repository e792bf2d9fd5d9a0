/* hydraulic.flow_sensor — reports the q of the node it reads (S component).
 *
 * Equation (Hopsan HydraulicFlowSensor): out = q of the node at P1, as the node holds it.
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
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m^3/s",
             "flow, positive out of the node's Q component into its C component"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status flow_sensor_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, hl_port(c, P1)[HL_HYD_Q]);
    return HL_OK;
}

static hl_status flow_sensor_init(hl_comp *c)
{
    return flow_sensor_step(c, 0.0);
}

const hl_type hl_type_hydraulic_flow_sensor = {
    .name = "hydraulic.flow_sensor",
    .kind = HL_KIND_S,
    .summary = "flow sensor, out = q at P1 [m^3/s]",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = 0,
    .init = flow_sensor_init,
    .step = flow_sensor_step,
    .equations = "out = q(P1)  [Hopsan HydraulicFlowSensor]",
};
