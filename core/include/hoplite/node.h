/* hoplite — node domains and their variables.
 *
 * A node joins ports of one domain and holds that domain's variables as doubles, in the
 * fixed order below. A component reads and writes a node through a `double *` that points
 * at the node's first variable; index it with the HL_<DOMAIN>_<VAR> constants.
 *
 * SIGN CONVENTION (every component keeps it; tests/unit/test_signs.c checks it):
 *   A hydraulic, mechanic or rotational node joins exactly one C port and one Q port.
 *   The flow variable (q, v, w) is positive when it flows OUT OF THE Q COMPONENT and INTO
 *   THE C COMPONENT at that node. The TLM relation at every such node is
 *       intensity = c + Zc * flow          (p = c + Zc*q,  F = c + Zc*v,  T = c + Zc*w)
 *   so flow pushed into a capacitance raises its pressure (force, torque) above the wave
 *   variable c. This is Hopsan's convention; sensors report node values as they are.
 *   Example: a laminar orifice with p1 > p2 writes q2 = +Q (out of the orifice into the
 *   downstream volume) and q1 = -Q at its inlet.
 *   Mechanic positions x follow the same direction as v (x grows when v > 0). Two-port
 *   mechanic Q components (a mass) write x2 = x, x1 = -x, v2 = v, v1 = -v, so a positive
 *   position of the body means movement towards its P2 side.
 *   Pressures are absolute (Pa); 1 bar = 1e5 Pa is the default start pressure.
 */
#ifndef HOPLITE_NODE_H
#define HOPLITE_NODE_H

#include "api.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hl_domain {
    HL_DOMAIN_HYDRAULIC = 0,
    HL_DOMAIN_MECHANIC = 1,   /* translational */
    HL_DOMAIN_ROTATIONAL = 2,
    HL_DOMAIN_SIGNAL = 3,
    HL_DOMAIN_COUNT
} hl_domain;

/* Hydraulic node: q (m^3/s), p (Pa), c (Pa), Zc (Pa*s/m^3). */
enum { HL_HYD_Q = 0, HL_HYD_P = 1, HL_HYD_C = 2, HL_HYD_ZC = 3, HL_HYD_NVARS = 4 };
/* Mechanic node: v (m/s), F (N), x (m), c (N), Zc (N*s/m), me (kg). */
enum { HL_MEC_V = 0, HL_MEC_F = 1, HL_MEC_X = 2, HL_MEC_C = 3, HL_MEC_ZC = 4, HL_MEC_ME = 5,
       HL_MEC_NVARS = 6 };
/* Rotational node: w (rad/s), T (N*m), a (rad), c (N*m), Zc (N*m*s/rad), Je (kg*m^2). */
enum { HL_ROT_W = 0, HL_ROT_T = 1, HL_ROT_A = 2, HL_ROT_C = 3, HL_ROT_ZC = 4, HL_ROT_JE = 5,
       HL_ROT_NVARS = 6 };
/* Signal node: value (unit declared by the writing port). */
enum { HL_SIG_VALUE = 0, HL_SIG_NVARS = 1 };

typedef enum hl_var_role {
    HL_ROLE_FLOW,       /* q, v, w: through variable, sign as above */
    HL_ROLE_INTENSITY,  /* p, F, T: across/effort variable */
    HL_ROLE_POSITION,   /* x, a: integral of the flow variable */
    HL_ROLE_WAVE,       /* c: TLM wave variable, written by the C component */
    HL_ROLE_IMPEDANCE,  /* Zc: characteristic impedance, written by the C component */
    HL_ROLE_INERTIA,    /* me, Je: equivalent mass/inertia seen by the C side */
    HL_ROLE_VALUE       /* signal value */
} hl_var_role;

/* Const metadata row of one node variable. */
typedef struct hl_var_info {
    const char *name;    /* short name used in full names ("p" in "valve.PA.p") */
    const char *unit;    /* SI unit, UDUNITS-2 syntax ("Pa", "m^3/s"); "" for signals */
    hl_var_role role;
    double start;        /* default start value, SI */
    const char *summary; /* one line */
} hl_var_info;

typedef struct hl_domain_info {
    const char *name;         /* "hydraulic", "mechanic", "rotational", "signal" */
    int nvars;
    const hl_var_info *vars;  /* nvars rows, in node order */
} hl_domain_info;

/* The metadata table of a domain; NULL for an invalid domain. */
HL_API const hl_domain_info *hl_domain_get(hl_domain d);
/* Domain by name ("hydraulic"); returns HL_DOMAIN_COUNT when unknown. */
HL_API hl_domain hl_domain_by_name(const char *name);
/* Variable index by short name within a domain, or -1. */
HL_API int hl_domain_var_index(hl_domain d, const char *var);

#ifdef __cplusplus
}
#endif
#endif
