/* hoplite diagnose — the effects catalogue table and its application to a netlist.
 * Sources of the effects: the forklift thesis (/work/shared/seeds/000_*.txt) sections 5.1.2
 * (spool rate limit), 5.1.3 (valve leakage by negative overlap), 5.2 (flow forces on the
 * counterbalance valve), 5.3 (friction rising near full angle), 3 (accumulator, polytropic
 * exponent 1.5, precharge); the telehandler paper (001_*.txt) for leakage and bulk modulus.
 * A parameter name "a|b" means: the first of a, b that the component's type has. */
#include <hoplite/effects.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const hl_effect catalogue[] = {
    {"valve_leakage", "valve leakage P->A/B (overlap reduced)",
     "A worn or underlapped spool lets oil pass from the supply port P to both load ports A "
     "and B while the spool is centred. The closed valve then builds pressure in both "
     "cylinder chambers, which falls again as soon as the valve opens a path to tank "
     "(thesis 5.1.3). Modelled by a change dx_p of the overlap of the P-A and P-B edges "
     "relative to the model's (negative: less overlap; past the model's overlap, an "
     "underlap open at centre).",
     {"hydraulic.valve_43", "hydraulic.valve_43_ls", NULL},
     /* the overlap the change leaves, -0.1 mm .. -0.1 um, log: the leakage flow grows with
      * the underlap times the spool circumference, so a relevant one spans decades between
      * valve sizes (the forklift's 8 mm spool leaks visibly at -2 um,
      * examples/forklift-steering); the change removes the model's overlap first (Hopsan's
      * Position Servo: +0.1 mm) */
     {{"dx_p", "m", "mm", -0.1e-3, -0.1e-6, 1, 0, -0.06e-3, -0.02e-3,
       "change of the overlap of the P-A and P-B edges (negative: less overlap)", 1}},
     1,
     {{"x_pa", 0, 1.0, NULL, 1}, {"x_pb", 0, 1.0, NULL, 1}},
     {{0}},
     {{0}},
     HL_SIG_VALVE_CLOSED, "pressure rises in both chambers while the valve signal is zero"},

    {"valve_overlap", "valve overlap reduced on every edge (worn spool)",
     "Wear rounds all four metering edges of the spool: the overlap of P-A, P-B, A-T and B-T "
     "falls by the same amount, dx, relative to the model's; past the model's overlap the "
     "valve is open at centre, P connected to A and B and both to T. The dead band around "
     "centre shrinks (a servo's gain near centre rises) and the centred valve holds both "
     "chambers at an intermediate pressure.",
     {"hydraulic.valve_43", "hydraulic.valve_43_ls", NULL},
     /* the range of valve_leakage: the overlap left -0.1 mm .. -0.1 um, log */
     {{"dx", "m", "mm", -0.1e-3, -0.1e-6, 1, 0, -0.06e-3, -0.02e-3,
       "change of the overlap of all four edges (negative: less overlap)", 1}},
     1,
     {{"x_pa", 0, 1.0, NULL, 1}, {"x_pb", 0, 1.0, NULL, 1}, {"x_at", 0, 1.0, NULL, 1},
      {"x_bt", 0, 1.0, NULL, 1}},
     {{0}},
     {{0}},
     HL_SIG_VALVE_CLOSED, "both chamber pressures move towards each other while the valve signal is zero"},

    {"cylinder_leakage", "cylinder internal leakage",
     "Oil passes the piston seal from the high- to the low-pressure chamber, q = c_leak*(p1 "
     "- p2). The cylinder creeps under load with the valve closed and the chamber pressures "
     "approach each other.",
     {"hydraulic.cylinder", NULL},
     {{"c_leak", "m^3/(s*Pa)", NULL, 1e-14, 1e-10, 1, 0, 2e-12, 6e-12,
       "internal leakage coefficient", 0}},
     1,
     {{"c_leak", 0, 1.0, NULL, 0}},
     {{0}},
     {{0}},
     HL_SIG_PRESSURE_DIFF, "residual grows with the pressure difference across the piston"},

    {"external_leakage_1", "external leakage, piston-side chamber",
     "Oil leaves the piston-side chamber to tank (a rod or port seal), q = Kc*p. The chamber "
     "pressure decays while the valve is closed and the position drifts.",
     {"hydraulic.cylinder", NULL},
     {{"Kc", "m^3/(s*Pa)", NULL, 1e-14, 1e-10, 1, 0, 2e-12, 6e-12,
       "leakage conductance to tank", 0}},
     1,
     {{0}},
     {{"hydraulic.laminar_orifice", "xleak1", {{"Kc", 0, 1.0, NULL, 0}}},
      {"hydraulic.tank", "xtank1", {{0}}}},
     {{"$C.P1", "$xleak1.P1"}, {"$xleak1.P2", "$xtank1.P1"}},
     HL_SIG_DRIFT, "slow drift of pressure and position while the valve is closed"},

    {"external_leakage_2", "external leakage, rod-side chamber",
     "Oil leaves the rod-side chamber to tank (the rod seal), q = Kc*p. The chamber pressure "
     "decays while the valve is closed and the position drifts.",
     {"hydraulic.cylinder", NULL},
     {{"Kc", "m^3/(s*Pa)", NULL, 1e-14, 1e-10, 1, 0, 2e-12, 6e-12,
       "leakage conductance to tank", 0}},
     1,
     {{0}},
     {{"hydraulic.laminar_orifice", "xleak2", {{"Kc", 0, 1.0, NULL, 0}}},
      {"hydraulic.tank", "xtank2", {{0}}}},
     {{"$C.P2", "$xleak2.P1"}, {"$xleak2.P2", "$xtank2.P1"}},
     HL_SIG_DRIFT, "slow drift of pressure and position while the valve is closed"},

    {"viscous_friction", "viscous friction",
     "A force proportional to velocity (seals, guides, oil shear), F = b*v: the load "
     "pressure needed to move rises with speed.",
     {"mechanic.mass_friction", "mechanic.mass", NULL},
     {{"b", "N*s/m", NULL, 10, 1e5, 1, 0, 3e3, 8e3, "viscous friction coefficient", 0}},
     1,
     {{"b|B", 0, 1.0, NULL, 0}},
     {{0}},
     {{0}},
     HL_SIG_FLOW_ABS, "pressure difference correlates with |velocity|"},

    {"coulomb_friction", "static and Coulomb friction",
     "A friction force of constant size against the direction of motion, F = f_k*sign(v), "
     "with a breakaway force f_s = 1.25*f_k at rest (stick-slip).",
     {"mechanic.mass_friction", NULL},
     {{"f_k", "N", NULL, 10, 2e4, 1, 0, 1.5e3, 3e3, "kinetic friction force", 0}},
     1,
     {{"f_k", 0, 1.0, NULL, 0}, {"f_s", 0, 1.25, NULL, 0}},
     {{0}},
     {{0}},
     HL_SIG_VELOCITY_SIGN, "a pressure step that changes sign with the velocity"},

    {"position_friction", "friction rising with position",
     "The friction grows towards the ends of the travel (thesis 5.3: cylinder pressures rise "
     "near full steering angle). Modelled as a position feedback scaling the friction, "
     "f_scale = 1 + k*x^2, with a position sensor and signal blocks inserted.",
     {"mechanic.mass_friction", NULL},
     {{"k", "1/m^2", NULL, 10, 1e5, 1, 0, 800, 1500, "friction growth with position squared", 0}},
     1,
     {{0}},
     {{"mechanic.position_sensor", "fxpos", {{0}}},
      {"signal.multiply", "fxsq", {{0}}},
      {"signal.gain", "fxk", {{"k", 0, 1.0, NULL, 0}}},
      {"signal.constant", "fxone", {{"y", -1, 0, "1", 0}}},
      {"signal.add", "fxsum", {{0}}}},
     {{"$fxpos.P1", "$C.P2"}, {"$fxpos.out", "$fxsq.in1"}, {"$fxpos.out", "$fxsq.in2"},
      {"$fxsq.out", "$fxk.in"}, {"$fxk.out", "$fxsum.in1"}, {"$fxone.out", "$fxsum.in2"}, {"$fxsum.out", "$C.f_scale"}},
     HL_SIG_STROKE_END, "residual grows near the ends of the stroke"},

    {"cbv_flow_force", "flow force on the counterbalance valve",
     "The jet through the counterbalance valve's opening pushes the spool towards closing "
     "with a force k_ff*|dp|*x (thesis 5.2, equation 11): the back pressure, and with it the "
     "system pressure, rises with the flow.",
     {"hydraulic.counterbalance_valve", NULL},
     {{"k_ff", "m", NULL, 1e-4, 1e-1, 1, 0, 4e-3, 1e-2, "flow-force coefficient", 0}},
     1,
     {{"k_ff", 0, 1.0, NULL, 0}},
     {{0}},
     {{0}},
     HL_SIG_FLOW_ABS, "back pressure correlates with |flow| through the valve"},

    {"spool_rate_limit", "spool rate limit (instead of a low-pass spool)",
     "The spool follows its command at a limited speed, faster back to the centre than away "
     "from it (thesis 5.1.2: rise slower than fall), rather than as a linear low-pass: large "
     "steps take longer, and rising and falling edges differ.",
     {"hydraulic.valve_43", "hydraulic.valve_43_ls", NULL},
     {{"r_rise", "m/s", "mm/s", 1e-4, 0.1, 1, 0, 1.5e-3, 3e-3, "spool speed away from centre", 0},
      {"r_fall", "m/s", "mm/s", 1e-4, 0.1, 1, 0, 3e-3, 6e-3, "spool speed towards centre", 0}},
     2,
     {{"spool_model", -1, 0, "1", 0}, {"r_rise", 0, 1.0, NULL, 0}, {"r_fall", 1, 1.0, NULL, 0}},
     {{0}},
     {{0}},
     HL_SIG_EDGE_ASYM, "residual differs between rising and falling command edges"},

    {"accumulator_kappa", "accumulator polytropic exponent",
     "The gas in the accumulator is compressed between isothermal (kappa = 1) and adiabatic "
     "(1.4 and above for a real gas at high pressure); the thesis found 1.5. A larger "
     "exponent makes the pressure swing more for the same oil volume.",
     {"hydraulic.accumulator", NULL},
     {{"kappa", "1", NULL, 1.0, 2.0, 0, 0, 1.4, 1.7, "polytropic exponent", 0}},
     1,
     {{"kappa", 0, 1.0, NULL, 0}},
     {{0}},
     {{0}},
     HL_SIG_TRANSIENT, "pressure swing too small or too large during charge and discharge"},

    {"accumulator_precharge", "accumulator precharge pressure",
     "The precharge has leaked or was set differently: the accumulator starts delivering oil "
     "at another pressure, which shifts the pressure level of charge and discharge.",
     {"hydraulic.accumulator", NULL},
     {{"p0", "Pa", "bar", 0.6, 1.4, 0, 1, 0.75, 0.85, "precharge pressure", 0}},
     1,
     {{"p0", 0, 1.0, NULL, 0}},
     {{0}},
     {{0}},
     HL_SIG_DRIFT, "pressure level offset that depends on the state of charge"},

    {"pump_efficiency", "pump volumetric efficiency",
     "Internal leakage of the pump, q_leak = C_lp*(p2 - p1), lowers the delivered flow as the "
     "pressure rises: charging slows down at high pressure.",
     {"hydraulic.fixed_pump", "hydraulic.variable_pump", "hydraulic.ls_pump", NULL},
     {{"C_lp", "m^3/(s*Pa)", NULL, 1e-13, 1e-9, 1, 0, 2e-11, 5e-11, "pump leakage coefficient", 0}},
     1,
     {{"C_lp|K_cp", 0, 1.0, NULL, 0}},
     {{0}},
     {{0}},
     HL_SIG_PRESSURE_DIFF, "flow deficit growing with the pump pressure"},

    {"bulk_modulus", "lower effective bulk modulus (entrained air)",
     "Air in the oil and hose compliance lower the effective bulk modulus: pressures build "
     "more slowly and the load oscillates at a lower frequency.",
     {"hydraulic.volume", "hydraulic.volume_multiport", "hydraulic.cylinder", NULL},
     {{"beta_e", "Pa", "bar", 5e7, 2e9, 1, 0, 1.5e8, 3e8, "effective bulk modulus", 0}},
     1,
     {{"beta_e|Beta_e", 0, 1.0, NULL, 0}},
     {{0}},
     {{0}},
     HL_SIG_TRANSIENT, "pressure transients slower, oscillations at lower frequency"},
};

static const char *const signature_names[HL_SIG_COUNT] = {
    "valve_closed", "pressure_difference", "abs_flow", "velocity_sign",
    "stroke_end",   "edge_asymmetry",      "drift",    "transient",
};

size_t hl_effects_count(void)
{
    return sizeof catalogue / sizeof catalogue[0];
}

const hl_effect *hl_effect_at(size_t i)
{
    return i < hl_effects_count() ? &catalogue[i] : NULL;
}

const hl_effect *hl_effect_find(const char *id)
{
    for (size_t i = 0; i < hl_effects_count(); i++)
        if (strcmp(catalogue[i].id, id) == 0)
            return &catalogue[i];
    return NULL;
}

const char *hl_signature_name(hl_signature s)
{
    return (unsigned)s < HL_SIG_COUNT ? signature_names[s] : "?";
}

/* The alternative of "a|b" that type t has, into buf; NULL when none. */
static const char *pick_param(const hl_type *t, const char *alts, char *buf, size_t n)
{
    const char *p = alts;
    while (*p) {
        const char *bar = strchr(p, '|');
        size_t len = bar ? (size_t)(bar - p) : strlen(p);
        if (len < n) {
            memcpy(buf, p, len);
            buf[len] = '\0';
            if (!t || hl_type_param_index(t, buf) >= 0)
                return buf;
        }
        if (!bar)
            break;
        p = bar + 1;
    }
    return NULL;
}

int hl_effect_applies(const hl_effect *e, const hl_type *t)
{
    int listed = 0;
    for (int i = 0; i < HL_EFFECT_MAXTYPES && e->types[i]; i++)
        if (strcmp(e->types[i], t->name) == 0)
            listed = 1;
    if (!listed)
        return 0;
    char buf[64];
    for (int i = 0; i < HL_EFFECT_MAXSET && e->set[i].param; i++)
        if (!pick_param(t, e->set[i].param, buf, sizeof buf))
            return 0;
    for (int i = 0; i < HL_EFFECT_MAXCONN && e->conn[i][0]; i++)
        for (int k = 0; k < 2; k++) {
            const char *end = e->conn[i][k];
            if (strncmp(end, "$C.", 3) == 0 && hl_type_port_index(t, end + 3) < 0 &&
                hl_type_param_index(t, end + 3) < 0)
                return 0;
        }
    return 1;
}

double hl_effect_shift(const hl_effect *e, int j, double nominal)
{
    return e->par[j].extend && nominal > 0 ? nominal : 0.0;
}

void hl_effect_range(const hl_effect *e, int j, double nominal, double *lo, double *hi)
{
    const hl_effect_param *p = &e->par[j];
    double sh = hl_effect_shift(e, j, nominal);
    *lo = p->lo;
    *hi = p->hi;
    if (p->rel) {
        *lo *= nominal;
        *hi *= nominal;
    }
    *lo -= sh;
    *hi -= sh;
}

void hl_effect_synth_range(const hl_effect *e, int j, double nominal, double *lo, double *hi)
{
    const hl_effect_param *p = &e->par[j];
    double sh = hl_effect_shift(e, j, nominal);
    *lo = p->synth_lo;
    *hi = p->synth_hi;
    if (p->rel) {
        *lo *= nominal;
        *hi *= nominal;
    }
    *lo -= sh;
    *hi -= sh;
}

double hl_effect_theta(const hl_effect *e, int j, double u, double nominal)
{
    double lo, hi, sh = hl_effect_shift(e, j, nominal);
    hl_effect_range(e, j, nominal, &lo, &hi);
    if (u < 0)
        u = 0;
    if (u > 1)
        u = 1;
    /* log: of the value the shift is added back to (the overlap the change leaves) */
    return e->par[j].log ? (lo + sh) * pow((hi + sh) / (lo + sh), u) - sh : lo + u * (hi - lo);
}

double hl_effect_u(const hl_effect *e, int j, double theta, double nominal)
{
    double lo, hi, sh = hl_effect_shift(e, j, nominal);
    hl_effect_range(e, j, nominal, &lo, &hi);
    double u = e->par[j].log ? log((theta + sh) / (lo + sh)) / log((hi + sh) / (lo + sh))
                             : (theta - lo) / (hi - lo);
    return isfinite(u) ? u : 0.0;
}

hl_def_comp *hl_def_find_full(hl_model *m, const char *full, hl_def_system **sys)
{
    hl_def_system *s = hl_model_root(m);
    char part[256];
    const char *p = full;
    for (;;) {
        const char *dot = strchr(p, '.');
        size_t len = dot ? (size_t)(dot - p) : strlen(p);
        if (len >= sizeof part)
            return NULL;
        memcpy(part, p, len);
        part[len] = '\0';
        hl_def_comp *c = hl_def_find(s, part);
        if (!c)
            return NULL;
        if (!dot) {
            if (sys)
                *sys = s;
            return c;
        }
        if (!c->sub)
            return NULL;
        s = c->sub;
        p = dot + 1;
    }
}

/* The value of parameter `param` of component c as written in the netlist (the type's
 * default when not set), into buf; NULL when the type has no such parameter. */
static const char *own_value(const hl_def_comp *c, const hl_type *t, const char *param,
                             char *buf, size_t n)
{
    for (size_t i = 0; i < c->nparams; i++)
        if (strcmp(c->params[i].name, param) == 0) {
            snprintf(buf, n, "%s", c->params[i].value);
            return buf;
        }
    int k = t ? hl_type_param_index(t, param) : -1;
    if (k < 0)
        return NULL;
    snprintf(buf, n, "%.17g", t->params[k].def);
    return buf;
}

/* Write value v of a hl_effect_value with theta into buf; for an `add` value, own is the
 * component's own value as written and unit the parameter's SI unit. */
static const char *value_text(const hl_registry *reg, const hl_effect_value *v,
                              const double *theta, const char *own, const char *unit,
                              char *buf, size_t n)
{
    if (v->theta < 0)
        return v->text;
    double dv = v->factor * theta[v->theta], x0;
    if (!v->add)
        snprintf(buf, n, "%.17g", dv);
    else if (hl_registry_quantity(reg, own, unit, &x0, NULL, hl_where_none()) == HL_OK)
        snprintf(buf, n, "%.17g", x0 + dv);
    else /* an expression over the model's parameters: kept, the change added to it */
        snprintf(buf, n, "(%s) + (%.17g)", own, dv);
    return buf;
}

/* Resolve "$C.PORT" / "$suffix.PORT" to a local "name.PORT". */
static void endpoint(const char *spec, const char *local, char *buf, size_t n)
{
    if (strncmp(spec, "$C.", 3) == 0) {
        snprintf(buf, n, "%s.%s", local, spec + 3);
        return;
    }
    snprintf(buf, n, "%s_%s", local, spec + 1);
}

hl_status hl_effect_apply(hl_model *m, const hl_effect *e, const char *comp,
                          const double *theta, hl_diag *d)
{
    hl_def_system *sys = NULL;
    hl_def_comp *c = hl_def_find_full(m, comp, &sys);
    hl_where w = {NULL, 0, comp, NULL, NAN};
    if (!c || !c->type)
        return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w, "no component '%s' for effect %s", comp,
                             e->id);
    const hl_type *t = hl_registry_find(hl_model_registry(m), c->type);
    const hl_registry *reg = hl_model_registry(m);
    char pbuf[64], vbuf[1100], own[1024];
    hl_where src = {"diagnose", 0, comp, NULL, NAN};
    for (int i = 0; i < HL_EFFECT_MAXSET && e->set[i].param; i++) {
        const char *pn = pick_param(t, e->set[i].param, pbuf, sizeof pbuf);
        const char *ov = pn ? own_value(c, t, pn, own, sizeof own) : NULL;
        if (!pn || !ov)
            return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w, "effect %s: type %s has no '%s'",
                                 e->id, c->type, e->set[i].param);
        const char *unit = t->params[hl_type_param_index(t, pn)].unit;
        hl_status s = hl_def_set_param(m, c, pn, value_text(reg, &e->set[i], theta, ov, unit,
                                                            vbuf, sizeof vbuf), src);
        if (s != HL_OK)
            return s;
    }
    const char *local = c->name;
    char name[320];
    for (int i = 0; i < HL_EFFECT_MAXNEW && e->ins[i].type; i++) {
        const hl_effect_new *nw = &e->ins[i];
        snprintf(name, sizeof name, "%s_%s", local, nw->suffix);
        hl_def_comp *nc = NULL;
        hl_status s = hl_def_add_component(m, sys, nw->type, name, src, &nc);
        if (s != HL_OK)
            return s;
        if (c->has_xy)
            hl_def_set_xy(nc, c->x + 40.0 * (i + 1), c->y + 60.0);
        for (int k = 0; k < 3 && nw->values[k].param; k++) {
            s = hl_def_set_param(m, nc, nw->values[k].param,
                                 value_text(reg, &nw->values[k], theta, "0", "", vbuf,
                                            sizeof vbuf), src);
            if (s != HL_OK)
                return s;
        }
    }
    char a[384], b[384];
    for (int i = 0; i < HL_EFFECT_MAXCONN && e->conn[i][0]; i++) {
        endpoint(e->conn[i][0], local, a, sizeof a);
        endpoint(e->conn[i][1], local, b, sizeof b);
        hl_status s = hl_def_add_connect(m, sys, a, b, src);
        if (s != HL_OK)
            return s;
    }
    return HL_OK;
}
