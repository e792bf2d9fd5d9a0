/* mechanic.planar_mechanism — rigid bodies in a vertical plane joined by revolute hinges,
 * closed by up to two rigid couplers, driven by up to three linear actuators, with gravity
 * and a point load (Q component).
 *
 * Topology: a tree of n_bodies <= 4 bodies. Body i hangs on a revolute hinge at point
 * (hx_i, hy_i) of its parent parent_i (0 = ground: world coordinates; else that body's
 * frame), parent_i < i. Each body's frame has its origin at its own hinge and is turned by
 * its ABSOLUTE angle phi_i (rad, counter-clockwise from the world x axis; world y is up,
 * gravity -g along y). Closed loops (a four-bar: rocker and carriage both hinged on the
 * boom, joined by a link) are closed by couplers: coupler k is a massless rigid link of
 * length l_k between point p_k of body cp_body_k and point q_k of body cq_body_k (either
 * may be ground, 0), with a revolute joint at each end. Each coupler is one scalar
 * holonomic constraint on the tree's angles (below).
 * Generalised coordinates: the absolute angles q = (phi_1..phi_n), states y = (q, q').
 *
 * Kinematics: a point r (frame of body i) is at P = H_root + sum_{k in chain} R(phi_k) s_k
 * where the chain runs from the root body to i and s_k is body k's vector from its hinge to
 * the next hinge of the chain (the point r for k = i). Hence, with perp(x, y) = (-y, x),
 *   dP/dphi_k = perp(R(phi_k) s_k) = J_k,   d(J_k)/dt = -R(phi_k) s_k * phi_k'
 *   P'' = sum_k J_k phi_k'' + a_v,          a_v = -sum_k R(phi_k) s_k phi_k'^2.
 * Dynamics of the tree (Lagrange's equations, every body a mass m_i at its centre
 * (gx_i, gy_i) with inertia J_i about it, and the load m_load at (load_x, load_y) of body
 * load_body):
 *   M(q) q'' = Q,   M = sum_b m_b J_b^T J_b + sum_i J_i e_i e_i^T,
 *   Q = sum_b m_b J_b^T (g_vec - a_v,b) + sum_j F_j dL_j/dq
 * Actuator j joins point (ax_j, ay_j) of body a_body_j to (bx_j, by_j) of body b_body_j
 * (0 = ground); its length L_j = |P_b - P_a|, u_j the unit vector a -> b and
 * dL_j/dphi_k = u_j . (J_b,k - J_a,k). F_j is the force that EXTENDS the actuator:
 *   F_j = (c_j - Zc_j*L_j') + f_stop,j
 * with f_stop the end-stop contact of pm_stop_force() when stroke_j > 0 (stops at L0_j and
 * L0_j + stroke_j; give the cylinder use_sl = 0 then, so that it does not stop twice).
 *
 * Closed loops (Lagrange multipliers in the index-1 form, P. E. Nikravesh, "Computer-aided
 * analysis of mechanical systems", 1988; constraint stabilisation after J. Baumgarte,
 * Comput. Methods Appl. Mech. Eng. 1 (1972) 1-16).
 * Coupler k: d_k = P_q - P_p, r_k = |d_k|, u_k = d_k/r_k,
 *   Phi_k(q) = r_k - l_k = 0                        (m, the residual)
 *   G_k = dPhi_k/dq = u_k . (J_q - J_p)             (the constraint Jacobian row)
 *   Phi_k' = G_k q',  Phi_k'' = G_k q'' + u_k . (a_v,q - a_v,p) + (|d_k'|^2 - (u_k.d_k')^2)/r_k
 * The coupler's force lambda_k (N, > 0 pushes its ends apart: compression) enters as the
 * generalised force G^T lambda, and the acceleration-level constraint is stabilised,
 *   Phi_k'' + 2 w_c Phi_k' + w_c^2 Phi_k = 0   (critically damped drift, rate w_c),
 * which makes the augmented system, solved in every right-hand-side evaluation,
 *   [ M  -G^T ] [ q''    ]   [ Q     ]
 *   [ G   0   ] [ lambda ] = [ gamma ],  gamma_k = -u_k.(a_v,q - a_v,p)
 *                                          - (|d_k'|^2 - (u_k.d_k')^2)/r_k
 *                                          - 2 w_c Phi_k' - w_c^2 Phi_k
 * by the Schur complement: with X = M^-1 G^T and a = M^-1 Q (Cholesky of M),
 *   (G X) lambda = gamma - G a,   q'' = a + X lambda.
 * G X is m x m, m <= 2, positive definite while the couplers are independent (a four-bar
 * off its toggle positions). The states stay the tree's angles and rates, so CVODE BDF
 * sees an ordinary ODE; the constraint holds to the integrator's accuracy and its drift
 * decays at w_c.
 * Assembly at t0: the start rates are zero (Phi' = 0); for each coupler with solve_k > 0
 * the start angle of body solve_k is found by Newton on Phi = 0 from phi0 (which picks the
 * assembly branch); then every coupler's |Phi_k| must be below 1e-6 m, else init fails
 * naming the coupler.
 *
 * TLM coupling (TLM_NOTES; node.h sign convention): port A_j is the Q side of the node it
 * shares with a cylinder's rod port (a C component). The node's flow variable is the
 * rod's velocity in the cylinder's sense, which RETRACTS with positive v:
 *   x_j = -(L_j - L0_j),  v_j = -L_j',  F_j = c_j + Zc_j*v_j = c_j - Zc_j*L_j'
 * so x_j runs over [-s_l, 0] of hydraulic.cylinder when L0_j is the retracted pin-to-pin
 * length, and a bore-side pressure (c_j > 0) extends. c_j and Zc_j are held over the step
 * and the states are integrated from t - dt to t by CVODE (BDF) through the kernel's
 * continuous-state service (hoplite/ode.h): the impedance term Zc_j*L_j' is a stiff damping
 * that the implicit integrator takes in its stride.
 * Equivalent mass written to each port (the cylinder's volume floor needs it): with the
 * constrained inverse mass W = M^-1 - X (G X)^-1 X^T (W = M^-1 without couplers),
 *   me_j = 1 / (dL_j/dq^T W dL_j/dq)   (the mass the actuator feels along its axis).
 *
 * Co-simulation (exchange_steps k > 1): the mechanism reads c, Zc and writes x, v only
 * every k-th step; in between it keeps x and v (zero-order hold) and writes F = c + Zc*v
 * with the held v. At an exchange it restarts CVODE and integrates over the k steps since
 * the last one with the c, Zc just read (the telehandler paper's table 3, shared/seeds/001
 * section 5.2). End stops tied to the step (hydraulic.cylinder's use_sl) are unstable
 * then: use the mechanism's own (stroke_j).
 *
 * Outputs: phi_i (absolute angles, rad; 0 for bodies beyond n_bodies), L_j (m; 0 for an
 * unconnected actuator), F_ck (coupler force lambda_k, N, compression > 0), ratio_j: the
 * lever ratio of actuator j by virtual work,
 *   ratio_j = (dy_load/ds) / (dL_j/ds)
 * along the one-degree-of-freedom motion dq/ds in which every coupler stays closed
 * (G dq = 0) and the absolute angle of every body outside S_j is held; S_j is the distal
 * body b of actuator j (the larger of a_body_j, b_body_j) together with every body joined
 * to S_j by a coupler. That is the actuator force that holds the load's weight alone, per
 * newton of load. Without couplers S_j = {b} and ratio_j = (dy_load/dphi_b)/(dL_j/dphi_b).
 * ratio_j = 0 when that motion is locked or has more than one degree of freedom. For the
 * forks actuator driving the rocker of the forks four-bar, with the load on the forks, it
 * is the paper's forks lever ratio FLR = F_p/F_load (eq. 3) with the boom held.
 * Check: tests/telehandler/test_mechanism.c.
 */
#include <math.h>
#include <string.h>

#include <hoplite/component.h>
#include <hoplite/ode.h>

#include "mechanic_types.h"

#define NB 4 /* bodies at most */
#define NA 3 /* actuators at most */
#define NC 2 /* couplers (loop-closing constraints) at most */
#define PM_ASSEMBLY_TOL 1e-6 /* m: largest coupler residual accepted at the start */

enum { A1, A2, A3, O_PHI1, O_PHI2, O_PHI3, O_L1, O_L2, O_L3, O_R1, O_R2, O_R3, O_PHI4,
       O_FC1, O_FC2 };

/* parameter indices: n_bodies, then 8 per body (bodies 1..3), then 8 per actuator, then the
 * load and solver rows; appended after those (so that older parameter vectors keep their
 * meaning): body 4's block, 8 per coupler, the stabilisation rate */
enum { PAR_NB = 0, PAR_BODY0 = 1 };
enum { BP_PARENT, BP_HX, BP_HY, BP_PHI0, BP_M, BP_J, BP_GX, BP_GY, BP_N };
enum { PAR_ACT0 = PAR_BODY0 + (NB - 1) * BP_N };
enum { AP_BODYA, AP_AX, AP_AY, AP_BODYB, AP_BX, AP_BY, AP_L0, AP_STROKE, AP_N };
enum { PAR_LOAD_BODY = PAR_ACT0 + NA * AP_N, PAR_LOAD_X, PAR_LOAD_Y, PAR_M_LOAD, PAR_G,
       PAR_K_STOP, PAR_B_STOP, PAR_EXCHANGE, PAR_RTOL, PAR_ATOL, PAR_BODY4 };
enum { CP_BODYP, CP_PX, CP_PY, CP_BODYQ, CP_QX, CP_QY, CP_L, CP_SOLVE, CP_N };
enum { PAR_CPL0 = PAR_BODY4 + BP_N };
enum { PAR_W_C = PAR_CPL0 + NC * CP_N };

typedef struct {
    double x, y;
} vec2;

typedef struct {
    int nb;
    int parent[NB];
    vec2 hinge[NB];    /* hinge in the parent's frame (world for parent 0), m */
    vec2 com[NB];      /* centre of mass in the own frame, m */
    double m[NB], J[NB];
    int na;             /* connected actuators, listed in act[] */
    int act[NA];        /* port index of each connected actuator */
    int body_a[NA], body_b[NA], distal[NA];
    vec2 pa[NA], pb[NA];
    double L0[NA];
    double stroke[NA];  /* end stops at L0 and L0 + stroke (0: none), m */
    double k_stop, b_stop; /* end-stop contact stiffness N/m and damping N*s/m */
    int nc;             /* couplers in use, listed in cpl[] */
    int cpl[NC];        /* coupler number (0-based) of each one in use */
    int cbody_p[NC], cbody_q[NC];
    vec2 cp[NC], cq[NC];
    double cl[NC];      /* coupler lengths, m */
    double w_c;         /* Baumgarte stabilisation rate, rad/s */
    int free_set[NA][NB]; /* S_j of the lever ratio: bodies free in actuator j's motion */
    int load_body;
    vec2 load;
    double m_load, g;
    int k, count;       /* exchange every k steps; steps since the last exchange */
    double cj[NA], zj[NA]; /* held wave variables and impedances of the actuators, N, N*s/m */
    double xh[NA], vh[NA]; /* held node position and velocity (cylinder convention) */
    double y[2 * NB];
    hl_ode *ode;
} pm_state;

/* Port and parameter rows; the numbered ones come from macros. */
#define PM_ACT_PORT(N, F)                                                                  \
    {"A" #N, HL_DOMAIN_MECHANIC, HL_DIR_POWER, F, NULL,                                    \
     "actuator " #N ": x = -(L_" #N " - L0_" #N "), v = -dL/dt, F = c + Zc*v extends"}

static const hl_port_def ports[] = {
    PM_ACT_PORT(1, HL_PORT_OPTIONAL),
    PM_ACT_PORT(2, HL_PORT_OPTIONAL),
    PM_ACT_PORT(3, HL_PORT_OPTIONAL),
    {"phi_1", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "rad", "absolute angle of body 1"},
    {"phi_2", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "rad", "absolute angle of body 2"},
    {"phi_3", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "rad", "absolute angle of body 3"},
    {"L_1", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "pin-to-pin length of actuator 1"},
    {"L_2", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "pin-to-pin length of actuator 2"},
    {"L_3", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "pin-to-pin length of actuator 3"},
    {"ratio_1", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "lever ratio of actuator 1 (force/load)"},
    {"ratio_2", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "lever ratio of actuator 2 (force/load)"},
    {"ratio_3", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "lever ratio of actuator 3 (force/load)"},
    {"phi_4", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "rad", "absolute angle of body 4"},
    {"F_c1", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "N", "force in coupler 1 (compression > 0)"},
    {"F_c2", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "N", "force in coupler 2 (compression > 0)"},
};

#define PM_BODY_ROWS(N, PARENT, HX)                                                        \
    {"parent_" #N, "", PARENT, 0.0, (double)(N - 1), HL_PAR_INTEGER,                       \
     "body " #N "'s parent (0 = ground), < " #N, NULL},                                    \
        {"hx_" #N, "m", HX, -HUGE_VAL, HUGE_VAL, 0,                                        \
         "body " #N "'s hinge, x in the parent's frame (world if ground)", NULL},          \
        {"hy_" #N, "m", 0.0, -HUGE_VAL, HUGE_VAL, 0,                                       \
         "body " #N "'s hinge, y in the parent's frame (world if ground)", NULL},          \
        {"phi0_" #N, "rad", 0.0, -HUGE_VAL, HUGE_VAL, 0,                                   \
         "body " #N "'s absolute start angle (from world x, counter-clockwise)", NULL},    \
        {"m_" #N, "kg", 100.0, 1e-9, HUGE_VAL, 0, "body " #N "'s mass", NULL},             \
        {"J_" #N, "kg*m^2", 10.0, 1e-9, HUGE_VAL, 0,                                       \
         "body " #N "'s moment of inertia about its centre of mass", NULL},                \
        {"gx_" #N, "m", 0.5, -HUGE_VAL, HUGE_VAL, 0,                                       \
         "body " #N "'s centre of mass, x in its frame", NULL},                            \
        {"gy_" #N, "m", 0.0, -HUGE_VAL, HUGE_VAL, 0,                                       \
         "body " #N "'s centre of mass, y in its frame", NULL}

#define PM_ACT_ROWS(N)                                                                     \
    {"a_body_" #N, "", 0.0, 0.0, (double)NB, HL_PAR_INTEGER,                               \
     "body carrying actuator " #N "'s end a (0 = ground)", NULL},                          \
        {"ax_" #N, "m", 0.0, -HUGE_VAL, HUGE_VAL, 0,                                       \
         "actuator " #N "'s end a, x in its body's frame", NULL},                          \
        {"ay_" #N, "m", -0.5, -HUGE_VAL, HUGE_VAL, 0,                                      \
         "actuator " #N "'s end a, y in its body's frame", NULL},                          \
        {"b_body_" #N, "", 1.0, 0.0, (double)NB, HL_PAR_INTEGER,                           \
         "body carrying actuator " #N "'s end b (0 = ground)", NULL},                      \
        {"bx_" #N, "m", 0.5, -HUGE_VAL, HUGE_VAL, 0,                                       \
         "actuator " #N "'s end b, x in its body's frame", NULL},                          \
        {"by_" #N, "m", 0.0, -HUGE_VAL, HUGE_VAL, 0,                                       \
         "actuator " #N "'s end b, y in its body's frame", NULL},                          \
        {"L0_" #N, "m", 0.5, 0.0, HUGE_VAL, 0,                                             \
         "actuator " #N "'s pin-to-pin length where its port's x = 0 (fully retracted)",   \
         NULL},                                                                            \
        {"stroke_" #N, "m", 0.0, 0.0, HUGE_VAL, 0,                                         \
         "actuator " #N "'s end stops at L0 and L0 + stroke, in the mechanism (0: none)",  \
         NULL}

#define PM_CPL_ROWS(N)                                                                     \
    {"cp_body_" #N, "", 0.0, 0.0, (double)NB, HL_PAR_INTEGER,                              \
     "body carrying coupler " #N "'s end p (0 = ground; both ends 0: no coupler)", NULL},  \
        {"cpx_" #N, "m", 0.0, -HUGE_VAL, HUGE_VAL, 0,                                      \
         "coupler " #N "'s end p, x in its body's frame", NULL},                           \
        {"cpy_" #N, "m", 0.0, -HUGE_VAL, HUGE_VAL, 0,                                      \
         "coupler " #N "'s end p, y in its body's frame", NULL},                           \
        {"cq_body_" #N, "", 0.0, 0.0, (double)NB, HL_PAR_INTEGER,                          \
         "body carrying coupler " #N "'s end q (0 = ground)", NULL},                       \
        {"cqx_" #N, "m", 0.0, -HUGE_VAL, HUGE_VAL, 0,                                      \
         "coupler " #N "'s end q, x in its body's frame", NULL},                           \
        {"cqy_" #N, "m", 0.0, -HUGE_VAL, HUGE_VAL, 0,                                      \
         "coupler " #N "'s end q, y in its body's frame", NULL},                           \
        {"l_" #N, "m", 1.0, 1e-6, HUGE_VAL, 0,                                             \
         "coupler " #N "'s length, pin to pin (a rigid massless link)", NULL},             \
        {"solve_" #N, "", 0.0, 0.0, (double)NB, HL_PAR_INTEGER,                            \
         "body whose start angle is solved to close coupler " #N                           \
         " (from its phi0; 0 = the start angles must close it)",                           \
         NULL}

static const hl_param_def params[] = {
    {"n_bodies", "", 1.0, 1.0, (double)NB, HL_PAR_INTEGER, "number of bodies (1..4)", NULL},
    PM_BODY_ROWS(1, 0.0, 0.0),
    PM_BODY_ROWS(2, 1.0, 1.0),
    PM_BODY_ROWS(3, 2.0, 1.0),
    PM_ACT_ROWS(1),
    PM_ACT_ROWS(2),
    PM_ACT_ROWS(3),
    {"load_body", "", 0.0, 0.0, (double)NB, HL_PAR_INTEGER,
     "body carrying the point load (0 = no load)", NULL},
    {"load_x", "m", 1.0, -HUGE_VAL, HUGE_VAL, 0, "load point, x in its body's frame", NULL},
    {"load_y", "m", 0.0, -HUGE_VAL, HUGE_VAL, 0, "load point, y in its body's frame", NULL},
    {"m_load", "kg", 0.0, 0.0, HUGE_VAL, 0, "load mass (a point mass)", NULL},
    {"g", "m/s^2", 9.81, 0.0, HUGE_VAL, 0, "gravity, along -y", NULL},
    {"k_stop", "N/m", 1e9, 0.0, HUGE_VAL, 0, "end-stop contact stiffness (stroke_j > 0)", NULL},
    {"b_stop", "N*s/m", 1e6, 0.0, HUGE_VAL, 0, "end-stop contact damping (stroke_j > 0)", NULL},
    {"exchange_steps", "", 1.0, 1.0, 1e6, HL_PAR_INTEGER,
     "exchange with the ports every k steps (1 = coupled; k > 1 = co-simulation, ZOH)", NULL},
    {"rtol", "", 1e-6, 1e-12, 0.1, 0, "CVODE relative tolerance", NULL},
    {"atol", "", 1e-8, 1e-15, 1.0, 0, "CVODE absolute tolerance (rad, rad/s)", NULL},
    PM_BODY_ROWS(4, 3.0, 1.0),
    PM_CPL_ROWS(1),
    PM_CPL_ROWS(2),
    {"w_c", "rad/s", 50.0, 0.0, HUGE_VAL, 0,
     "couplers' Baumgarte stabilisation rate (constraint drift decays at w_c)", NULL},
};

/* the enums above index params[]: they must agree */
_Static_assert(PAR_W_C + 1 == sizeof params / sizeof params[0], "parameter enum and table");
_Static_assert(O_FC2 + 1 == sizeof ports / sizeof ports[0], "port enum and table");

static inline vec2 v_add(vec2 a, vec2 b)
{
    return (vec2){a.x + b.x, a.y + b.y};
}
static inline vec2 v_sub(vec2 a, vec2 b)
{
    return (vec2){a.x - b.x, a.y - b.y};
}
static inline vec2 v_rot(double cs, double sn, vec2 r)
{
    return (vec2){cs * r.x - sn * r.y, sn * r.x + cs * r.y};
}
static inline double v_dot(vec2 a, vec2 b)
{
    return a.x * b.x + a.y * b.y;
}

/* Kinematics of the tree at angles q, rates w: hinge positions and the rotated segments. */
typedef struct {
    vec2 H[NB];          /* world position of each body's hinge */
    vec2 seg[NB][NB];    /* seg[i][k]: R(phi_k) s_k for the chain of body i's hinge, k != i */
    int in_chain[NB][NB]; /* body k is a strict ancestor of body i */
    double cs[NB], sn[NB]; /* cos and sin of each body's angle */
} pm_kin;

static void pm_kinematics(const pm_state *s, const double *q, pm_kin *K)
{
    memset(K, 0, sizeof *K);
    for (int i = 0; i < s->nb; i++) {
        K->cs[i] = cos(q[i]);
        K->sn[i] = sin(q[i]);
    }
    for (int i = 0; i < s->nb; i++) {
        int p = s->parent[i] - 1; /* -1: ground */
        if (p < 0) {
            K->H[i] = s->hinge[i];
            continue;
        }
        vec2 d = v_rot(K->cs[p], K->sn[p], s->hinge[i]);
        K->H[i] = v_add(K->H[p], d);
        for (int k = 0; k < s->nb; k++) {
            K->in_chain[i][k] = K->in_chain[p][k];
            K->seg[i][k] = K->seg[p][k];
        }
        K->in_chain[i][p] = 1;
        K->seg[i][p] = d;
    }
}

/* Point r of body b (0 = ground: r is a world point). P, its Jacobian columns J[k] = dP/dphi_k
 * and its velocity-product acceleration av (may be NULL) at rates w. */
static vec2 pm_point(const pm_state *s, const pm_kin *K, const double *w,
                     int b, vec2 r, vec2 J[NB], vec2 *av)
{
    for (int k = 0; k < NB; k++)
        J[k] = (vec2){0.0, 0.0};
    if (av)
        *av = (vec2){0.0, 0.0};
    if (b == 0)
        return r;
    int i = b - 1;
    vec2 own = v_rot(K->cs[i], K->sn[i], r);
    for (int k = 0; k < s->nb; k++) {
        vec2 sk;
        if (k == i)
            sk = own;
        else if (K->in_chain[i][k])
            sk = K->seg[i][k];
        else
            continue;
        J[k] = (vec2){-sk.y, sk.x};
        if (av) {
            av->x -= sk.x * w[k] * w[k];
            av->y -= sk.y * w[k] * w[k];
        }
    }
    return v_add(K->H[i], own);
}

/* The distance from point pa of body ba to point pb of body bb: its length, the derivative
 * dL/dq (NB values) and, when av is given, its velocity-product term and the curvature term
 * of L'' = dL/dq q'' + *av (the Phi_k'' of the header) at rates w. */
static double pm_distance(const pm_state *s, const pm_kin *K, const double *w,
                          int ba, vec2 pa, int bb, vec2 pb, double dL[NB], double *av)
{
    vec2 Ja[NB], Jb[NB], aa, ab;
    vec2 Pa = pm_point(s, K, w, ba, pa, Ja, av ? &aa : NULL);
    vec2 Pb = pm_point(s, K, w, bb, pb, Jb, av ? &ab : NULL);
    vec2 d = v_sub(Pb, Pa);
    double L = sqrt(v_dot(d, d));
    vec2 u = L > 0.0 ? (vec2){d.x / L, d.y / L} : (vec2){0.0, 0.0};
    vec2 dd = {0.0, 0.0}; /* d' */
    for (int k = 0; k < NB; k++) {
        vec2 jd = v_sub(Jb[k], Ja[k]);
        dL[k] = v_dot(u, jd);
        if (av && k < s->nb) {
            dd.x += jd.x * w[k];
            dd.y += jd.y * w[k];
        }
    }
    if (av) {
        double ud = v_dot(u, dd);
        *av = v_dot(u, v_sub(ab, aa)) + (L > 0.0 ? (v_dot(dd, dd) - ud * ud) / L : 0.0);
    }
    return L;
}

/* Actuator j: length, dL/dphi (n values). */
static double pm_actuator(const pm_state *s, const pm_kin *K, int j,
                          double dL[NB])
{
    return pm_distance(s, K, NULL, s->body_a[j], s->pa[j], s->body_b[j], s->pb[j], dL,
                       NULL);
}

/* Coupler k (0-based among those in use): residual Phi_k = r_k - l_k, its gradient G_k and,
 * when gam is given, the velocity terms of Phi_k'' at rates w (without the stabilisation). */
static double pm_coupler(const pm_state *s, const pm_kin *K, const double *w,
                         int k, double G[NB], double *gam)
{
    return pm_distance(s, K, w, s->cbody_p[k], s->cp[k], s->cbody_q[k], s->cq[k], G, gam) -
           s->cl[k];
}

/* Cholesky factor of the n x n symmetric positive definite A, in place (lower triangle).
 * Returns 0, or -1 when A is not positive definite. */
static int pm_chol(int n, double A[NB][NB])
{
    for (int j = 0; j < n; j++) {
        double d = A[j][j];
        for (int k = 0; k < j; k++)
            d -= A[j][k] * A[j][k];
        if (!(d > 0.0))
            return -1;
        A[j][j] = sqrt(d);
        for (int i = j + 1; i < n; i++) {
            double v = A[i][j];
            for (int k = 0; k < j; k++)
                v -= A[i][k] * A[j][k];
            A[i][j] = v / A[j][j];
        }
    }
    return 0;
}

/* Solve L L^T x = b with the factor of pm_chol (b overwritten by x). */
static void pm_chol_solve(int n, double L[NB][NB], double *b)
{
    for (int i = 0; i < n; i++) {
        double v = b[i];
        for (int k = 0; k < i; k++)
            v -= L[i][k] * b[k];
        b[i] = v / L[i][i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double v = b[i];
        for (int k = i + 1; k < n; k++)
            v -= L[k][i] * b[k];
        b[i] = v / L[i][i];
    }
}

/* Add a point mass m at point r of body b to M and to Q (gravity and velocity products). */
static void pm_add_mass(const pm_state *s, const pm_kin *K, const double *w,
                        int b, vec2 r, double m, double M[NB][NB], double *Q)
{
    vec2 J[NB], av;
    (void)pm_point(s, K, w, b, r, J, &av);
    vec2 f = {-m * av.x, -m * (s->g + av.y)};
    for (int i = 0; i < s->nb; i++) {
        Q[i] += v_dot(J[i], f);
        for (int k = 0; k < s->nb; k++)
            M[i][k] += m * v_dot(J[i], J[k]);
    }
}

/* Mass matrix and the generalised forces of gravity and velocity products at (q, w). */
static void pm_mass(const pm_state *s, const pm_kin *K, const double *w,
                    double M[NB][NB], double *Q)
{
    memset(M, 0, sizeof(double) * NB * NB);
    for (int i = 0; i < NB; i++)
        Q[i] = 0.0;
    for (int i = 0; i < s->nb; i++) {
        pm_add_mass(s, K, w, i + 1, s->com[i], s->m[i], M, Q);
        M[i][i] += s->J[i];
    }
    if (s->load_body > 0 && s->m_load > 0.0)
        pm_add_mass(s, K, w, s->load_body, s->load, s->m_load, M, Q);
}

/* End-stop force of actuator j at length L, rate Ld (extends when > 0), N: a stiff
 * spring-damper contact beyond L0 and L0 + stroke that only pushes back (the end stops of
 * the telehandler paper's multibody model, section 4.2, kept in the mechanism so that a
 * co-simulated run integrates them with the mechanism's own states). With penetration d
 * (m) and its rate d' (m/s):
 *   f = max(0, k_stop*d + b_stop*d'*min(1, d/PM_STOP_RAMP))
 * The damping grows over the first PM_STOP_RAMP of penetration so that the force is
 * continuous at contact (a jump there makes CVODE's error test fail at any step size). */
#define PM_STOP_RAMP 1e-4 /* m */
static double pm_stop_force(const pm_state *s, int j, double L, double Ld)
{
    if (s->stroke[j] <= 0.0)
        return 0.0;
    double e = L - s->L0[j];
    if (e < 0.0) {
        double d = -e;
        return fmax(0.0, s->k_stop * d - s->b_stop * Ld * fmin(1.0, d / PM_STOP_RAMP));
    }
    if (e > s->stroke[j]) {
        double d = e - s->stroke[j];
        return -fmax(0.0, s->k_stop * d + s->b_stop * Ld * fmin(1.0, d / PM_STOP_RAMP));
    }
    return 0.0;
}

/* The couplers at (q, w) with the Cholesky factor L of M: the Jacobian rows G, X = M^-1 G^T
 * (column k in X[.][k]), the factor of the Schur complement S = G X, and (when w) gamma of
 * the header with the stabilisation. Returns 0, or -1 when S is singular (the couplers are
 * dependent: a toggle position). */
typedef struct {
    double G[NC][NB], X[NB][NC], S[NB][NB], gamma[NC];
} pm_loop;

static int pm_loop_setup(const pm_state *s, const pm_kin *K, const double *w,
                         double L[NB][NB], pm_loop *C)
{
    const int n = s->nb;
    memset(C, 0, sizeof *C);
    for (int k = 0; k < s->nc; k++) {
        double gv = 0.0;
        double phi = pm_coupler(s, K, w, k, C->G[k], w ? &gv : NULL);
        if (w) {
            double rate = 0.0;
            for (int i = 0; i < n; i++)
                rate += C->G[k][i] * w[i];
            C->gamma[k] = -gv - 2.0 * s->w_c * rate - s->w_c * s->w_c * phi;
        }
        double x[NB];
        for (int i = 0; i < n; i++)
            x[i] = C->G[k][i];
        pm_chol_solve(n, L, x);
        for (int i = 0; i < n; i++)
            C->X[i][k] = x[i];
    }
    for (int a = 0; a < s->nc; a++)
        for (int b = 0; b < s->nc; b++) {
            double v = 0.0;
            for (int i = 0; i < n; i++)
                v += C->G[a][i] * C->X[i][b];
            C->S[a][b] = v;
        }
    return s->nc > 0 ? pm_chol(s->nc, C->S) : 0;
}

/* What pm_accel computes on the way, for pm_write: the kinematics, the Cholesky factor of
 * M, the couplers' rows and Schur factor, each actuator's length, rate and dL/dq. */
typedef struct {
    pm_kin K;
    double M[NB][NB];
    pm_loop C;
    double L[NA], Ld[NA], dL[NA][NB];
} pm_work;

/* Accelerations q'' (n values) and coupler forces lambda (nc values, may be NULL) at state
 * y with the held inputs: M q'' = Q + sum_j F_j dL_j/dq + G^T lambda, G q'' = gamma.
 * Returns 0, or -1 when M or the couplers' Schur complement is singular. */
static int pm_accel(const pm_state *s, const double *y, double *qdd, double *lambda,
                    pm_work *W)
{
    const int n = s->nb;
    const double *q = y, *w = y + n;
    pm_kinematics(s, q, &W->K);
    double Q[NB];
    pm_mass(s, &W->K, w, W->M, Q);
    for (int j = 0; j < s->na; j++) {
        double *dL = W->dL[j];
        double L = W->L[j] = pm_actuator(s, &W->K, j, dL);
        double Ld = 0.0;
        for (int k = 0; k < n; k++)
            Ld += dL[k] * w[k];
        W->Ld[j] = Ld;
        double F = s->cj[j] - s->zj[j] * Ld + pm_stop_force(s, j, L, Ld);
        for (int k = 0; k < n; k++)
            Q[k] += F * dL[k];
    }
    memset(&W->C, 0, sizeof W->C);
    if (pm_chol(n, W->M) != 0)
        return -1;
    pm_chol_solve(n, W->M, Q); /* a = M^-1 Q */
    for (int i = 0; i < n; i++)
        qdd[i] = Q[i];
    if (s->nc == 0)
        return 0;
    pm_loop *C = &W->C;
    if (pm_loop_setup(s, &W->K, w, W->M, C) != 0)
        return -1;
    double mu[NB] = {0}; /* S mu = gamma - G a, mu = lambda (G^T lambda pushes the ends apart) */
    for (int k = 0; k < s->nc; k++) {
        double v = C->gamma[k];
        for (int i = 0; i < n; i++)
            v -= C->G[k][i] * Q[i];
        mu[k] = v;
    }
    pm_chol_solve(s->nc, C->S, mu);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < s->nc; k++)
            qdd[i] += C->X[i][k] * mu[k];
    if (lambda)
        for (int k = 0; k < s->nc; k++)
            lambda[k] = mu[k];
    return 0;
}

/* y' = f(y): q' = w, q'' from pm_accel with c, Zc held. */
static int pm_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    const pm_state *s = user;
    const int n = s->nb;
    double qdd[NB];
    pm_work W;
    if (pm_accel(s, y, qdd, NULL, &W) != 0)
        return -1;
    for (int i = 0; i < n; i++) {
        ydot[i] = y[n + i];
        ydot[n + i] = qdd[i];
    }
    return 0;
}

/* The lever ratio's motion of the header: a vector v (n values) with G v = 0 and v_i = 0
 * outside the set, by Gauss-Jordan elimination of G's columns in the set. Returns 1 when
 * that null space is one-dimensional (v then has 1 at its free column), else 0. */
static int pm_motion(const pm_state *s, const pm_loop *C, const int set[NB], double v[NB])
{
    int col[NB], ncol = 0;
    for (int i = 0; i < s->nb; i++) {
        v[i] = 0.0;
        if (set[i])
            col[ncol++] = i;
    }
    double A[NC][NB];
    double amax = 0.0;
    for (int r = 0; r < s->nc; r++)
        for (int k = 0; k < ncol; k++) {
            A[r][k] = C->G[r][col[k]];
            amax = fmax(amax, fabs(A[r][k]));
        }
    int rank = 0, pivot_col[NC], is_pivot[NB] = {0};
    for (int k = 0; k < ncol && rank < s->nc && amax > 0.0; k++) {
        int best = rank;
        for (int r = rank + 1; r < s->nc; r++)
            if (fabs(A[r][k]) > fabs(A[best][k]))
                best = r;
        if (!(fabs(A[best][k]) > 1e-9 * amax))
            continue;
        for (int c = 0; c < ncol; c++) {
            double tmp = A[rank][c];
            A[rank][c] = A[best][c];
            A[best][c] = tmp;
        }
        double d = A[rank][k];
        for (int c = 0; c < ncol; c++)
            A[rank][c] /= d;
        for (int r = 0; r < s->nc; r++) {
            if (r == rank)
                continue;
            double f = A[r][k];
            for (int c = 0; c < ncol; c++)
                A[r][c] -= f * A[rank][c];
        }
        pivot_col[rank++] = k;
        is_pivot[k] = 1;
    }
    if (ncol - rank != 1)
        return 0;
    int fr = 0;
    while (is_pivot[fr])
        fr++;
    v[col[fr]] = 1.0;
    for (int r = 0; r < rank; r++)
        v[col[pivot_col[r]]] = -A[r][fr];
    return 1;
}

/* Write the ports and outputs from the state y (an exchange, or init). */
static void pm_write(hl_comp *c, pm_state *s)
{
    const int n = s->nb;
    const double *q = s->y;
    static const int phi_out[NB] = {O_PHI1, O_PHI2, O_PHI3, O_PHI4};
    for (int i = 0; i < NB; i++)
        hl_out(c, phi_out[i], i < n ? q[i] : 0.0);
    for (int j = 0; j < NA; j++) {
        hl_out(c, O_L1 + j, 0.0);
        hl_out(c, O_R1 + j, 0.0);
    }
    for (int k = 0; k < NC; k++)
        hl_out(c, O_FC1 + k, 0.0);
    double lambda[NC] = {0.0, 0.0}, qdd[NB];
    pm_work W;
    int ok = pm_accel(s, s->y, qdd, lambda, &W) == 0; /* lengths and rates set even if not */
    for (int k = 0; k < s->nc && ok; k++)
        hl_out(c, O_FC1 + s->cpl[k], lambda[k]);
    const pm_loop *C = &W.C;
    vec2 Jl[NB];
    if (s->load_body > 0)
        (void)pm_point(s, &W.K, NULL, s->load_body, s->load, Jl, NULL);
    for (int j = 0; j < s->na; j++) {
        const double *dL = W.dL[j];
        double x[NB], Gx[NC];
        for (int k = 0; k < n; k++)
            x[k] = dL[k];
        /* 1/me = dL^T W dL, W the constrained inverse mass of the header */
        double g = 0.0;
        if (ok) {
            pm_chol_solve(n, W.M, x);
            for (int k = 0; k < n; k++)
                g += dL[k] * x[k];
            double mu[NB] = {0};
            for (int a = 0; a < s->nc; a++) {
                Gx[a] = 0.0;
                for (int k = 0; k < n; k++)
                    Gx[a] += C->G[a][k] * x[k];
                mu[a] = Gx[a];
            }
            if (s->nc > 0)
                pm_chol_solve(s->nc, W.C.S, mu);
            for (int a = 0; a < s->nc; a++)
                g -= Gx[a] * mu[a];
        }
        double me = g > 0.0 ? 1.0 / g : 1e12; /* an actuator that cannot move: very heavy */
        double ratio = 0.0, v[NB];
        if (ok && s->distal[j] > 0 && s->load_body > 0 && pm_motion(s, C, s->free_set[j], v)) {
            double dy = 0.0, dl = 0.0;
            for (int k = 0; k < n; k++) {
                dy += Jl[k].y * v[k];
                dl += dL[k] * v[k];
            }
            if (fabs(dl) > 1e-12)
                ratio = dy / dl;
        }
        double *nd = hl_port(c, s->act[j]);
        s->xh[j] = -(W.L[j] - s->L0[j]);
        s->vh[j] = -W.Ld[j];
        nd[HL_MEC_X] = s->xh[j];
        nd[HL_MEC_V] = s->vh[j];
        nd[HL_MEC_F] = nd[HL_MEC_C] + nd[HL_MEC_ZC] * s->vh[j];
        nd[HL_MEC_ME] = me;
        hl_out(c, O_L1 + (s->act[j] - A1), W.L[j]);
        hl_out(c, O_R1 + (s->act[j] - A1), ratio);
    }
}

/* Assembly at t0 (header): Newton on the couplers that name a body to solve, then every
 * coupler's residual checked. */
static hl_status pm_assemble(hl_comp *c, pm_state *s, const double *p)
{
    int sb[NC], rows[NC], nu = 0;
    for (int k = 0; k < s->nc; k++) {
        sb[k] = (int)p[PAR_CPL0 + s->cpl[k] * CP_N + CP_SOLVE];
        if (sb[k] > s->nb)
            return hl_comp_fail(c, HL_ERR_RANGE, params[PAR_CPL0 + s->cpl[k] * CP_N + CP_SOLVE].name,
                                "coupler %d: solve body %d > n_bodies = %d", s->cpl[k] + 1,
                                sb[k], s->nb);
        for (int u = 0; u < nu; u++)
            if (sb[k] > 0 && sb[rows[u]] == sb[k])
                return hl_comp_fail(c, HL_ERR_RANGE, NULL,
                                    "couplers %d and %d both solve body %d's start angle: "
                                    "name a different body for each",
                                    s->cpl[rows[u]] + 1, s->cpl[k] + 1, sb[k]);
        if (sb[k] > 0)
            rows[nu++] = k;
    }
    pm_kin K;
    double G[NB], r[NC], A[NC][NC];
    for (int it = 0; nu > 0; it++) {
        pm_kinematics(s, s->y, &K);
        double big = 0.0;
        for (int u = 0; u < nu; u++) {
            r[u] = pm_coupler(s, &K, NULL, rows[u], G, NULL);
            big = fmax(big, fabs(r[u]));
            for (int v = 0; v < nu; v++)
                A[u][v] = G[sb[rows[v]] - 1];
        }
        if (big < 1e-13)
            break;
        double det = nu == 1 ? A[0][0] : A[0][0] * A[1][1] - A[0][1] * A[1][0];
        if (it >= 50 || !(fabs(det) > 1e-14))
            return hl_comp_fail(c, HL_ERR_INIT, NULL,
                                "the couplers cannot be closed by turning the solve bodies "
                                "from their phi0 (Newton: residual %.3g m after %d "
                                "iterations%s)",
                                big, it, fabs(det) > 1e-14 ? "" : ", singular Jacobian");
        double dq[NC];
        if (nu == 1) {
            dq[0] = -r[0] / A[0][0];
        } else {
            dq[0] = -(r[0] * A[1][1] - r[1] * A[0][1]) / det;
            dq[1] = -(A[0][0] * r[1] - A[1][0] * r[0]) / det;
        }
        for (int u = 0; u < nu; u++)
            s->y[sb[rows[u]] - 1] += fmax(-0.5, fmin(0.5, dq[u])); /* rad, damped */
    }
    pm_kinematics(s, s->y, &K);
    for (int k = 0; k < s->nc; k++) {
        double res = pm_coupler(s, &K, NULL, k, G, NULL);
        if (!(fabs(res) < PM_ASSEMBLY_TOL))
            return hl_comp_fail(c, HL_ERR_INIT, params[PAR_CPL0 + s->cpl[k] * CP_N + CP_L].name,
                                "coupler %d is not closed at the start angles: its ends are "
                                "%.9g m apart, l_%d = %.9g m; give start angles that close "
                                "it or name the body to solve in solve_%d",
                                s->cpl[k] + 1, res + s->cl[k], s->cpl[k] + 1, s->cl[k],
                                s->cpl[k] + 1);
    }
    return HL_OK;
}

static const double *pm_body_par(const double *p, int i)
{
    return p + (i < NB - 1 ? PAR_BODY0 + i * BP_N : PAR_BODY4);
}

static hl_status pm_init(hl_comp *c)
{
    pm_state *s = c->state;
    const double *p = c->par;
    s->nb = (int)p[PAR_NB];
    for (int i = 0; i < NB; i++) {
        const double *b = pm_body_par(p, i);
        s->parent[i] = (int)b[BP_PARENT];
        s->hinge[i] = (vec2){b[BP_HX], b[BP_HY]};
        s->com[i] = (vec2){b[BP_GX], b[BP_GY]};
        s->m[i] = b[BP_M];
        s->J[i] = b[BP_J];
        s->y[i] = i < s->nb ? b[BP_PHI0] : 0.0;
    }
    s->na = 0;
    for (int j = 0; j < NA; j++) {
        if (hl_port_n(c, A1 + j) == 0)
            continue;
        const double *a = p + PAR_ACT0 + j * AP_N;
        int k = s->na++;
        s->act[k] = A1 + j;
        s->body_a[k] = (int)a[AP_BODYA];
        s->body_b[k] = (int)a[AP_BODYB];
        s->pa[k] = (vec2){a[AP_AX], a[AP_AY]};
        s->pb[k] = (vec2){a[AP_BX], a[AP_BY]};
        s->L0[k] = a[AP_L0];
        s->stroke[k] = a[AP_STROKE];
        s->distal[k] = s->body_a[k] > s->body_b[k] ? s->body_a[k] : s->body_b[k];
        if (s->body_a[k] > s->nb || s->body_b[k] > s->nb)
            return hl_comp_fail(c, HL_ERR_RANGE, ports[A1 + j].name,
                                "actuator %d joins body %d and body %d, but n_bodies = %d",
                                j + 1, s->body_a[k], s->body_b[k], s->nb);
        if (s->body_a[k] == s->body_b[k])
            return hl_comp_fail(c, HL_ERR_RANGE, ports[A1 + j].name,
                                "actuator %d has both ends on body %d: it cannot move", j + 1,
                                s->body_a[k]);
    }
    s->nc = 0;
    for (int j = 0; j < NC; j++) {
        const double *a = p + PAR_CPL0 + j * CP_N;
        int bp = (int)a[CP_BODYP], bq = (int)a[CP_BODYQ];
        if (bp == 0 && bq == 0)
            continue; /* no coupler */
        const char *pname = params[PAR_CPL0 + j * CP_N + CP_BODYP].name;
        if (bp > s->nb || bq > s->nb)
            return hl_comp_fail(c, HL_ERR_RANGE, pname,
                                "coupler %d joins body %d and body %d, but n_bodies = %d",
                                j + 1, bp, bq, s->nb);
        if (bp == bq)
            return hl_comp_fail(c, HL_ERR_RANGE, pname,
                                "coupler %d has both ends on body %d: it constrains nothing",
                                j + 1, bp);
        int k = s->nc++;
        s->cpl[k] = j;
        s->cbody_p[k] = bp;
        s->cbody_q[k] = bq;
        s->cp[k] = (vec2){a[CP_PX], a[CP_PY]};
        s->cq[k] = (vec2){a[CP_QX], a[CP_QY]};
        s->cl[k] = a[CP_L];
    }
    s->w_c = p[PAR_W_C];
    /* S_j of the lever ratio: the distal body and every body joined to it by couplers */
    for (int j = 0; j < s->na; j++) {
        int *set = s->free_set[j];
        for (int i = 0; i < NB; i++)
            set[i] = i + 1 == s->distal[j];
        for (int grown = 1; grown;) {
            grown = 0;
            for (int k = 0; k < s->nc; k++) {
                int a = s->cbody_p[k] - 1, b = s->cbody_q[k] - 1;
                int in = (a >= 0 && set[a]) || (b >= 0 && set[b]);
                if (in && a >= 0 && !set[a])
                    set[a] = grown = 1;
                if (in && b >= 0 && !set[b])
                    set[b] = grown = 1;
            }
        }
    }
    s->load_body = (int)p[PAR_LOAD_BODY];
    if (s->load_body > s->nb)
        return hl_comp_fail(c, HL_ERR_RANGE, "load_body", "load_body = %d > n_bodies = %d",
                            s->load_body, s->nb);
    s->load = (vec2){p[PAR_LOAD_X], p[PAR_LOAD_Y]};
    s->m_load = p[PAR_M_LOAD];
    s->g = p[PAR_G];
    s->k_stop = p[PAR_K_STOP];
    s->b_stop = p[PAR_B_STOP];
    s->k = (int)p[PAR_EXCHANGE];
    s->count = 0;
    for (int j = 0; j < s->na; j++) {
        const double *nd = hl_port(c, s->act[j]);
        s->cj[j] = nd[HL_MEC_C];
        s->zj[j] = nd[HL_MEC_ZC];
    }
    /* rates start at rest (so that Phi' = 0), angles assembled */
    for (int i = 0; i < s->nb; i++)
        s->y[s->nb + i] = 0.0;
    hl_status st = pm_assemble(c, s, p);
    if (st != HL_OK)
        return st;
    pm_kin K;
    pm_kinematics(s, s->y, &K);
    for (int j = 0; j < s->na; j++) {
        double dL[NB];
        double L = pm_actuator(s, &K, j, dL);
        if (!(L > 1e-9))
            return hl_comp_fail(c, HL_ERR_RANGE, ports[s->act[j]].name,
                                "actuator %d has zero length at the start angles",
                                s->act[j] - A1 + 1);
        /* the node holds its start x (set on the C side, the cylinder's rod port), which
         * the cylinder's init has used for its chamber volumes */
        double x = -(L - s->L0[j]);
        double x0 = hl_port(c, s->act[j])[HL_MEC_X];
        if (fabs(x - x0) > 1e-6)
            hl_comp_warn(c, ports[s->act[j]].name,
                         "the start angles put actuator %d at x = %.6g m (L = %.6g m), but "
                         "its node starts at x = %.6g m: give the rod port joined to %s the "
                         "start value x = %.6g m so that the cylinder starts with the right "
                         "volumes",
                         s->act[j] - A1 + 1, x, L, x0, ports[s->act[j]].name, x);
    }
    double ydot[2 * NB];
    if (pm_rhs(hl_time(c), s->y, ydot, s) != 0)
        return hl_comp_fail(c, HL_ERR_INIT, NULL,
                            s->nc > 0 ? "the mass matrix or the couplers' constraint "
                                        "Jacobian is singular at the start angles (a "
                                        "coupler at a toggle position?)"
                                      : "the mass matrix is singular at the start angles");
    hl_ode_def d = hl_ode_def_default();
    d.n = 2 * s->nb;
    d.rhs = pm_rhs;
    d.user = s;
    d.rtol = p[PAR_RTOL];
    d.atol = p[PAR_ATOL];
    d.max_steps = 100000; /* a co-simulated interval after a jump of the inputs */
    st = hl_ode_create(c, &d, hl_time(c), s->y, &s->ode);
    if (st != HL_OK)
        return st;
    pm_write(c, s);
    return HL_OK;
}

static hl_status pm_step(hl_comp *c, double t)
{
    pm_state *s = c->state;
    if (++s->count < s->k) {
        /* zero-order hold between exchanges */
        for (int j = 0; j < s->na; j++) {
            double *nd = hl_port(c, s->act[j]);
            nd[HL_MEC_X] = s->xh[j];
            nd[HL_MEC_V] = s->vh[j];
            nd[HL_MEC_F] = nd[HL_MEC_C] + nd[HL_MEC_ZC] * s->vh[j];
        }
        return HL_OK;
    }
    s->count = 0;
    for (int j = 0; j < s->na; j++) {
        const double *nd = hl_port(c, s->act[j]);
        s->cj[j] = nd[HL_MEC_C];
        s->zj[j] = nd[HL_MEC_ZC];
    }
    /* Coupled (k = 1), the held inputs change a little every step and CVODE keeps its
     * history across steps. Co-simulated, they jump at each exchange: restart the
     * integrator there so that its history from the previous interval, computed with the
     * old inputs, does not enter the new one (the co-simulation slave starts each
     * communication interval afresh). */
    hl_status st = HL_OK;
    if (s->k > 1)
        st = hl_ode_reset(s->ode, hl_ode_time(s->ode), s->y);
    if (st == HL_OK)
        st = hl_ode_advance(s->ode, t, s->y);
    if (st != HL_OK)
        return st;
    pm_write(c, s);
    return HL_OK;
}

static void pm_finish(hl_comp *c)
{
    pm_state *s = c->state;
    hl_ode_destroy(s->ode);
    s->ode = NULL;
}

const hl_type hl_type_mechanic_planar_mechanism = {
    .name = "mechanic.planar_mechanism",
    .kind = HL_KIND_Q,
    .summary = "planar tree of up to 4 rigid bodies on revolute hinges, closed by up to 2 "
               "rigid couplers, driven by up to 3 linear actuators, with gravity and a point "
               "load; states integrated by CVODE",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(pm_state),
    .init = pm_init,
    .step = pm_step,
    .finish = pm_finish,
    .equations = "M(q) q'' = sum_b m_b J_b^T (g_vec - a_v,b) "
                 "+ sum_j (c_j - Zc_j L_j' + f_stop,j) dL_j/dq + G^T lambda, "
                 "G q'' = -dG/dt q' - 2 w_c Phi' - w_c^2 Phi (couplers: Phi_k = |P_q - P_p| - "
                 "l_k, G = dPhi/dq), q = absolute body angles, J_b = dP_b/dq, integrated "
                 "from t - dt to t with c_j, Zc_j held (CVODE BDF); port j: x = -(L_j - "
                 "L0_j), v = -L_j', F = c + Zc*v, me = 1/(dL/dq^T W dL/dq), W = M^-1 - "
                 "M^-1 G^T (G M^-1 G^T)^-1 G M^-1  [Lagrange multipliers, Baumgarte; TLM "
                 "coupling]",
};
