/* hoplite — node domain tables (the metadata rows of node.h). */
#include <string.h>

#include <hoplite/node.h>

static const hl_var_info hyd_vars[] = {
    {"q", "m^3/s", HL_ROLE_FLOW, 0.0, "flow, positive out of the Q component into the C one"},
    {"p", "Pa", HL_ROLE_INTENSITY, 1.0e5, "absolute pressure"},
    {"c", "Pa", HL_ROLE_WAVE, 1.0e5, "TLM wave variable"},
    {"Zc", "Pa*s/m^3", HL_ROLE_IMPEDANCE, 0.0, "characteristic impedance"},
};
static const hl_var_info mec_vars[] = {
    {"v", "m/s", HL_ROLE_FLOW, 0.0, "velocity, positive out of the Q component"},
    {"F", "N", HL_ROLE_INTENSITY, 0.0, "force"},
    {"x", "m", HL_ROLE_POSITION, 0.0, "position"},
    {"c", "N", HL_ROLE_WAVE, 0.0, "TLM wave variable"},
    {"Zc", "N*s/m", HL_ROLE_IMPEDANCE, 0.0, "characteristic impedance"},
    {"me", "kg", HL_ROLE_INERTIA, 1.0, "equivalent mass"},
};
static const hl_var_info rot_vars[] = {
    {"w", "rad/s", HL_ROLE_FLOW, 0.0, "angular velocity, positive out of the Q component"},
    {"T", "N*m", HL_ROLE_INTENSITY, 0.0, "torque"},
    {"a", "rad", HL_ROLE_POSITION, 0.0, "angle"},
    {"c", "N*m", HL_ROLE_WAVE, 0.0, "TLM wave variable"},
    {"Zc", "N*m*s/rad", HL_ROLE_IMPEDANCE, 0.0, "characteristic impedance"},
    {"Je", "kg*m^2", HL_ROLE_INERTIA, 1.0, "equivalent inertia"},
};
static const hl_var_info sig_vars[] = {
    {"value", "", HL_ROLE_VALUE, 0.0, "signal value"},
};

static const hl_domain_info domains[HL_DOMAIN_COUNT] = {
    {"hydraulic", HL_HYD_NVARS, hyd_vars},
    {"mechanic", HL_MEC_NVARS, mec_vars},
    {"rotational", HL_ROT_NVARS, rot_vars},
    {"signal", HL_SIG_NVARS, sig_vars},
};

const hl_domain_info *hl_domain_get(hl_domain d)
{
    return (unsigned)d < HL_DOMAIN_COUNT ? &domains[d] : NULL;
}

hl_domain hl_domain_by_name(const char *name)
{
    for (int i = 0; i < HL_DOMAIN_COUNT; i++)
        if (strcmp(domains[i].name, name) == 0)
            return (hl_domain)i;
    return HL_DOMAIN_COUNT;
}

int hl_domain_var_index(hl_domain d, const char *var)
{
    const hl_domain_info *di = hl_domain_get(d);
    for (int i = 0; di && i < di->nvars; i++)
        if (strcmp(di->vars[i].name, var) == 0)
            return i;
    return -1;
}
