/* hoplite netlist — the ONE table mapping Hopsan component types to hoplite types
 * (docs/import.md lists it). Each row gives the hoplite type and only what differs: renamed
 * ports and parameters (with a scale when the units differ) and the Hopsan parameters that
 * hoplite does not have and that change nothing in the results. A Hopsan parameter or port
 * neither renamed, nor of the same name in the hoplite type, nor listed as ignored is an
 * import error: nothing is dropped silently.
 *
 * Hopsan writes every value in SI units (the `unit` attribute of a parameter is the SI
 * unit), and hoplite's parameters are SI as well, so a scale is only needed where the two
 * define a quantity differently. The names come from Hopsan's default component library
 * (componentLibraries/defaultLibrary) as found in the shared validation models.
 */
#include <string.h>

#include <hoplite/hmf.h>

/* Hopsan's "Beta_e" is hoplite's "beta_e" (same quantity, Pa). */
static const hl_hmf_rename VOLUME_PARAMS[] = {{"Beta_e", "beta_e", 0.0}, {NULL, NULL, 0.0}};
/* P_high: Hopsan's GUI warning level for high pressure; no effect on the results. */
static const char *const VOLUME_IGNORED[] = {"P_high", NULL};

/* rho, cp: density and heat capacity of Hopsan 2.x's laminar orifice, used only by its
 * heat-flow model (the flow law does not read them); hoplite's nodes carry no temperature. */
static const char *const LAMINAR_IGNORED[] = {"rho", "cp", NULL};

static const hl_hmf_rename TURB_PARAMS[] = {{"C_q", "Cq", 0.0}, {NULL, NULL, 0.0}};

/* Hopsan's mechanic one-port boundary components call their port Pm1. */
static const hl_hmf_rename PM1_PORTS[] = {{"Pm1", "P1", 0.0}, {NULL, NULL, 0.0}};

/* Hopsan's SignalConstant has one output, "y", whose start value y#Value is the constant
 * (Hopsan 2.24 still creates the port "y"). */
static const hl_hmf_rename CONSTANT_PORTS[] = {{"y", "out", 0.0}, {NULL, NULL, 0.0}};

/* Hopsan's SignalMax and SignalMin take any number of signals at one multi-port "in";
 * hoplite's take two: the first connection goes to in1, the second to in2. */
static const char *const IN_SPREAD[] = {"in", "in1", "in2", NULL};

/* SignalSink plots its inputs in Hopsan's GUI and computes nothing. */
static const char *const SINK_IGNORED[] = {"in", "in_bottom", "in_right", NULL};

/* Hopsan's 2/2 valves: Hydraulic22Valve is the proportional one; Hydraulic22DirectionalValve
 * the on/off one, whose ports are called P1 and P2. */
static const char *const PROPORTIONAL[] = {"proportional=1", NULL};
static const char *const ON_OFF[] = {"proportional=0", NULL};
static const hl_hmf_rename VALVE22_PORTS[] = {{"P1", "PP", 0.0}, {"P2", "PA", 0.0},
                                              {NULL, NULL, 0.0}};

/* Hopsan's SignalSRlatch (componentLibraries/defaultLibrary/Signal/Logic) names its
 * variables setCond, resetCond, Qstate and notQstate. */
static const hl_hmf_rename SRLATCH_PORTS[] = {{"setCond", "set", 0.0},
                                              {"resetCond", "reset", 0.0},
                                              {"Qstate", "Q", 0.0},
                                              {"notQstate", "notQ", 0.0},
                                              {NULL, NULL, 0.0}};

/* A row that only names the two types, and one with more fields (designated). Fields left
 * out are NULL: no renames, nothing ignored. */
#define ROW(hop, hl) {.hopsan = (hop), .hoplite = (hl)}
#define ROWX(hop, hl, ...) {.hopsan = (hop), .hoplite = (hl), __VA_ARGS__}

const hl_hmf_type hl_hmf_types[] = {
    /* hydraulic: volumes, orifices, sources, sensors */
    ROWX("HydraulicVolume", "hydraulic.volume", .params = VOLUME_PARAMS,
         .ignored = VOLUME_IGNORED),
    ROWX("HydraulicVolumeMultiPort", "hydraulic.volume_multiport", .params = VOLUME_PARAMS,
        .ignored = VOLUME_IGNORED),
    ROWX("HydraulicLaminarOrifice", "hydraulic.laminar_orifice", .ignored = LAMINAR_IGNORED),
    ROWX("HydraulicTurbulentOrifice", "hydraulic.turbulent_orifice", .params = TURB_PARAMS),
    ROW("HydraulicPressureSourceC", "hydraulic.pressure_source"),
    ROW("HydraulicPressureSourceQ", "hydraulic.pressure_source_q"),
    ROW("HydraulicMultiPressureSourceC", "hydraulic.multi_pressure_source"),
    ROW("HydraulicTankC", "hydraulic.tank"),
    ROW("HydraulicMultiTankC", "hydraulic.multi_tank"),
    ROW("HydraulicFlowSourceQ", "hydraulic.flow_source"),
    ROW("HydraulicPressureSensor", "hydraulic.pressure_sensor"),
    ROW("HydraulicFlowSensor", "hydraulic.flow_sensor"),
    /* hydraulic: pumps and accumulators */
    ROW("HydraulicFixedDisplacementPump", "hydraulic.fixed_pump"),
    ROW("HydraulicVariableDisplacementPump", "hydraulic.variable_pump"),
    ROW("HydraulicPressureControlledPump", "hydraulic.ls_pump"),
    ROW("HydraulicAckumulator", "hydraulic.accumulator"),
    /* hydraulic: pressure and check valves */
    ROW("HydraulicPressureReliefValve", "hydraulic.relief_valve"),
    ROW("HydraulicPressureCompensatingValve", "hydraulic.pressure_compensator"),
    ROW("HydraulicOverCenterValve", "hydraulic.overcentre_valve"),
    ROW("HydraulicCheckValve", "hydraulic.check_valve"),
    ROW("HydraulicPilotControlledCheckValve", "hydraulic.pilot_check_valve"),
    ROW("HydraulicShuttleValve", "hydraulic.shuttle_valve"),
    /* hydraulic: directional valves */
    ROWX("Hydraulic22Valve", "hydraulic.valve_22", .set = PROPORTIONAL),
    ROWX("Hydraulic22DirectionalValve", "hydraulic.valve_22", .ports = VALVE22_PORTS,
        .set = ON_OFF),
    ROW("Hydraulic32DirectionalValve", "hydraulic.valve_32"),
    ROW("Hydraulic42DirectionalValve", "hydraulic.valve_42"),
    ROW("Hydraulic43Valve", "hydraulic.valve_43"),
    ROW("Hydraulic43LoadSensingValve", "hydraulic.valve_43_ls"),
    /* hydraulic: cylinders and lines */
    ROW("HydraulicCylinderC", "hydraulic.cylinder"),
    ROW("HydraulicCylinderQ", "hydraulic.cylinder_q"),
    ROW("HydraulicPistonMload", "hydraulic.piston_mload"),
    ROW("HydraulicHose", "hydraulic.hose"),
    ROW("HydraulicTLMlossless", "hydraulic.line"),
    /* mechanic */
    ROW("MechanicTranslationalMass", "mechanic.mass"),
    ROW("MechanicTranslationalMassWithCoulombFriction", "mechanic.mass_friction"),
    ROW("MechanicTranslationalMassWithLever", "mechanic.lever"),
    ROW("MechanicTranslationalSpring", "mechanic.spring"),
    ROW("MechanicForceTransformer", "mechanic.force_source"),
    ROW("MechanicVelocityTransformer", "mechanic.velocity_transformer"),
    ROWX("MechanicFixedPosition", "mechanic.fixed_position", .ports = PM1_PORTS),
    ROW("MechanicFreeLengthWall", "mechanic.free_length_wall"),
    ROW("MechanicPositionSensor", "mechanic.position_sensor"),
    ROW("MechanicSpeedSensor", "mechanic.velocity_sensor"),
    ROW("MechanicForceSensor", "mechanic.force_sensor"),
    /* signal: sources */
    ROW("SignalStep", "signal.step"),
    ROW("SignalSoftStep", "signal.soft_step"),
    ROW("SignalRamp", "signal.ramp"),
    ROW("SignalSineWave", "signal.sine"),
    ROW("SignalSquareWave", "signal.square"),
    ROW("SignalPulse", "signal.pulse"),
    ROW("SignalPulseWave", "signal.pulse_wave"),
    ROWX("SignalConstant", "signal.constant", .ports = CONSTANT_PORTS),
    ROW("SignalTime", "signal.time"),
    /* signal: arithmetic and routing */
    ROW("SignalGain", "signal.gain"),
    ROW("SignalAdd", "signal.add"),
    ROW("SignalSubtract", "signal.subtract"),
    ROW("SignalMultiply", "signal.multiply"),
    ROW("SignalDivide", "signal.divide"),
    ROW("SignalAbsoluteValue", "signal.abs"),
    ROWX("SignalMax", "signal.max", .spread = IN_SPREAD),
    ROWX("SignalMin", "signal.min", .spread = IN_SPREAD),
    ROW("SignalTripleRoute", "signal.triple_route"),
    ROW("SignalGreaterThan", "signal.compare"),
    ROWX("SignalSRlatch", "signal.sr_latch", .ports = SRLATCH_PORTS),
    /* signal: dynamics and nonlinearities */
    ROW("SignalIntegrator2", "signal.integrator"),
    ROW("SignalUnitDelay", "signal.unit_delay"),
    ROW("SignalLP1Filter", "signal.low_pass"),
    ROW("SignalLP2Filter", "signal.low_pass_2"),
    ROW("SignalHP1Filter", "signal.high_pass"),
    ROW("SignalFirstOrderTransferFunction", "signal.transfer_function"),
    ROW("SignalRateLimiter", "signal.rate_limiter"),
    ROW("SignalSaturation", "signal.saturation"),
    ROW("SignalDeadZone", "signal.dead_zone"),
    ROW("SignalHysteresis", "signal.hysteresis"),
    ROW("SignalPID", "signal.pid"),
    ROW("Signal1DLookupTable", "signal.lookup"),
    /* dropped */
    ROWX("SignalSink", NULL, .ignored = SINK_IGNORED,
        .note = "dropped: a plotting sink with no physics; hoplite logs every signal output "
                "anyway when the model names no <log>, the sink's inputs included"),
    {.hopsan = NULL},
};

const hl_hmf_type *hl_hmf_type_find(const char *hopsan_type)
{
    if (!hopsan_type)
        return NULL;
    for (const hl_hmf_type *t = hl_hmf_types; t->hopsan; t++)
        if (strcmp(t->hopsan, hopsan_type) == 0)
            return t;
    return NULL;
}

/* Hopsan node data names (HopsanCore Nodes.cc) -> hoplite node variables (node.h), with
 * the SI unit Hopsan's name implies (Hopsan logs SI). */
typedef struct var_row {
    const char *domain, *hopsan, *hoplite, *unit;
} var_row;

static const var_row VARS[] = {
    {"hydraulic", "Flow", "q", "m^3/s"},
    {"hydraulic", "Pressure", "p", "Pa"},
    {"hydraulic", "WaveVariable", "c", "Pa"},
    {"hydraulic", "CharImpedance", "Zc", "Pa*s/m^3"},
    {"mechanic", "Velocity", "v", "m/s"},
    {"mechanic", "Force", "F", "N"},
    {"mechanic", "Position", "x", "m"},
    {"mechanic", "WaveVariable", "c", "N"},
    {"mechanic", "CharImpedance", "Zc", "N*s/m"},
    {"mechanic", "EquivalentMass", "me", "kg"},
    {"rotational", "AngularVelocity", "w", "rad/s"},
    {"rotational", "Torque", "T", "N*m"},
    {"rotational", "Angle", "a", "rad"},
    {"rotational", "WaveVariable", "c", "N*m"},
    {"rotational", "CharImpedance", "Zc", "N*m*s/rad"},
    {"rotational", "EquivalentInertia", "Je", "kg*m^2"},
    {NULL, NULL, NULL, NULL},
};

const char *hl_hmf_var_name(const char *domain, const char *hopsan_var)
{
    if (!domain || !hopsan_var)
        return NULL;
    for (const var_row *r = VARS; r->domain; r++)
        if (strcmp(r->domain, domain) == 0 && strcmp(r->hopsan, hopsan_var) == 0)
            return r->hoplite;
    return NULL;
}

const char *hl_hmf_var_hopsan(const char *domain, const char *var)
{
    if (!domain || !var)
        return NULL;
    for (const var_row *r = VARS; r->domain; r++)
        if (strcmp(r->domain, domain) == 0 && strcmp(r->hoplite, var) == 0)
            return r->hopsan;
    return NULL;
}

const char *hl_hmf_var_unit(const char *hopsan_var)
{
    if (!hopsan_var)
        return NULL;
    for (const var_row *r = VARS; r->domain; r++)
        if (strcmp(r->hopsan, hopsan_var) == 0)
            return r->unit;
    return NULL;
}

int hl_hmf_var_ignored(const char *hopsan_var)
{
    static const char *const names[] = {"Temperature",   "HeatFlow",       "WaveVariable",
                                        "CharImpedance", "EquivalentMass", "EquivalentInertia",
                                        NULL};
    for (int i = 0; names[i]; i++)
        if (strcmp(names[i], hopsan_var) == 0)
            return 1;
    return 0;
}
