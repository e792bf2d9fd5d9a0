/* mechanic.position_sensor — reports the x of the node it reads (S component).
 *
 * Equation (Hopsan MechanicPositionSensor): out = x of the node at P1, as the node holds it.
 * Sensors run in the S group, before C and Q, so at the end of a step out holds the value
 * the Q component wrote in the previous step (TLM_NOTES "Step semantics"). P1 only reads:
 * it is neither the node's C nor its Q port and may join any mechanic node; like Hopsan's
 * read port it may stay unconnected (then out is P1's start value).
 * Check: tests/components/test_mechanic.c (sensors).
 */
#include <hoplite/component.h>

#include "mechanic_types.h"

enum { P1, OUT };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_MECHANIC, HL_DIR_POWER, HL_PORT_READ | HL_PORT_OPTIONAL, NULL,
            "node to measure (read only)"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m",
             "position, positive in the direction of positive v"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status position_sensor_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, hl_port(c, P1)[HL_MEC_X]);
    return HL_OK;
}

static hl_status position_sensor_init(hl_comp *c)
{
    return position_sensor_step(c, 0.0);
}

const hl_type hl_type_mechanic_position_sensor = {
    .name = "mechanic.position_sensor",
    .kind = HL_KIND_S,
    .summary = "position sensor, out = x at P1 [m]",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = 0,
    .init = position_sensor_init,
    .step = position_sensor_step,
    .equations = "out = x(P1)  [Hopsan MechanicPositionSensor]",
};
