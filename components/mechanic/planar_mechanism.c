/* mechanic.planar_mechanism — rigid bodies in a vertical plane joined by revolute hinges,
 * driven by up to three linear actuators, with gravity and a point load (Q component).
 *
 * Topology: a tree of n_bodies <= 3 bodies. Body i hangs on a revolute hinge at point
 * (hx_i, hy_i) of its parent parent_i (0 = ground: world coordinates; else that body's
 * frame), parent_i < i. Each body's frame has its origin at its own hinge and is turned by
 * its ABSOLUTE angle phi_i (rad, counter-clockwise from the world x axis; world y is up,
 * gravity -g along y). A closed kinematic loop (a four-bar) is not modelled: replace it
 * by its equivalent direct attachment (examples/telehandler/README.md).
 * Generalised coordinates: the absolute angles q = (phi_1..phi_n), states y = (q, q').
 *
 * Kinematics: a point r (frame of body i) is at P = H_root + sum_{k in chain} R(phi_k) s_k
 * where the chain runs from the root body to i and s_k is body k's vector from its hinge to
 * the next hinge of the chain (the point r for k = i). Hence, with perp(x, y) = (-y, x),
 *   dP/dphi_k = perp(R(phi_k) s_k) = J_k,   d(J_k)/dt = -R(phi_k) s_k * phi_k'
 *   P'' = sum_k J_k phi_k'' + a_v,          a_v = -sum_k R(phi_k) s_k phi_k'^2.
 * Dynamics (Lagrange's equations, every body a mass m_i at its centre (gx_i, gy_i) with
 * inertia J_i about it, and the load m_load at (load_x, load_y) of body load_body):
 *   M(q) q'' = Q,   M = sum_b m_b J_b^T J_b + sum_i J_i e_i e_i^T,
 *   Q = sum_b m_b J_b^T (g_vec - a_v,b) + sum_j F_j dL_j/dq
 * Actuator j joins point (ax_j, ay_j) of body a_body_j to (bx_j, by_j) of body b_body_j
 * (0 = ground); its length L_j = |P_b - P_a|, u_j the unit vector a -> b and
 * dL_j/dphi_k = u_j . (J_b,k - J_a,k). F_j is the force that EXTENDS the actuator:
 *   F_j = (c_j - Zc_j*L_j') + f_stop,j
 * with f_stop the end-stop contact of pm_stop_force() when stroke_j > 0 (stops at L0_j and
 * L0_j + stroke_j; give the cylinder use_sl = 0 then, so that it does not stop twice).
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
 * Equivalent mass written to each port (the cylinder's volume floor needs it):
 *   me_j = 1 / (dL_j/dq^T M^-1 dL_j/dq)   (the mass the actuator feels along its axis).
 *
 * Co-simulation (exchange_steps k > 1): the mechanism reads c, Zc and writes x, v only
 * every k-th step; in between it keeps x and v (zero-order hold) and writes F = c + Zc*v
 * with the held v. At an exchange it restarts CVODE and integrates over the k steps since
 * the last one with the c, Zc just read (the telehandler paper's table 3, shared/seeds/001
 * section 5.2). End stops tied to the step (hydraulic.cylinder's use_sl) are unstable
 * then: use the mechanism's own (stroke_j).
 *
 * Outputs: phi_i (absolute angles, rad; 0 for bodies beyond n_bodies), L_j (m; 0 for an
 * unconnected actuator), ratio_j = (dy_load/dphi_b)/(dL_j/dphi_b) with b the distal body of
 * actuator j (the larger of a_body_j, b_body_j): the actuator force that holds the load's
 * weight alone, per newton of load, other bodies' absolute angles held. For the forks'
 * actuator with the load on the forks this is the paper's forks lever ratio FLR (eq. 3).
 * Check: tests/telehandler/test_mechanism.c.
 */
#include <math.h>
#include <string.h>

#include <hoplite/component.h>
#include <hoplite/ode.h>

#include "mechanic_types.h"

#define NB 3 /* bodies at most */
#define NA 3 /* actuators at most */

enum { A1, A2, A3, O_PHI1, O_PHI2, O_PHI3, O_L1, O_L2, O_L3, O_R1, O_R2, O_R3 };

/* parameter indices: n_bodies, then 8 per body, then 7 per actuator, then the rest */
enum { PAR_NB = 0, PAR_BODY0 = 1 };
enum { BP_PARENT, BP_HX, BP_HY, BP_PHI0, BP_M, BP_J, BP_GX, BP_GY, BP_N };
enum { PAR_ACT0 = PAR_BODY0 + NB * BP_N };
enum { AP_BODYA, AP_AX, AP_AY, AP_BODYB, AP_BX, AP_BY, AP_L0, AP_STROKE, AP_N };
enum { PAR_LOAD_BODY = PAR_ACT0 + NA * AP_N, PAR_LOAD_X, PAR_LOAD_Y, PAR_M_LOAD, PAR_G,
       PAR_K_STOP, PAR_B_STOP, PAR_EXCHANGE, PAR_RTOL, PAR_ATOL };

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

static const hl_param_def params[] = {
    {"n_bodies", "", 1.0, 1.0, (double)NB, HL_PAR_INTEGER, "number of bodies (1..3)", NULL},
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
};

static inline vec2 v_add(vec2 a, vec2 b)
{
    return (vec2){a.x + b.x, a.y + b.y};
}
static inline vec2 v_sub(vec2 a, vec2 b)
{
    return (vec2){a.x - b.x, a.y - b.y};
}
static inline vec2 v_rot(double phi, vec2 r)
{
    double cs = cos(phi), sn = sin(phi);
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
} pm_kin;

static void pm_kinematics(const pm_state *s, const double *q, pm_kin *K)
{
    memset(K, 0, sizeof *K);
    for (int i = 0; i < s->nb; i++) {
        int p = s->parent[i] - 1; /* -1: ground */
        if (p < 0) {
            K->H[i] = s->hinge[i];
            continue;
        }
        vec2 d = v_rot(q[p], s->hinge[i]);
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
static vec2 pm_point(const pm_state *s, const pm_kin *K, const double *q, const double *w,
                     int b, vec2 r, vec2 J[NB], vec2 *av)
{
    for (int k = 0; k < NB; k++)
        J[k] = (vec2){0.0, 0.0};
    if (av)
        *av = (vec2){0.0, 0.0};
    if (b == 0)
        return r;
    int i = b - 1;
    vec2 own = v_rot(q[i], r);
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

/* Actuator j: length, dL/dphi (n values). */
static double pm_actuator(const pm_state *s, const pm_kin *K, const double *q, int j,
                          double dL[NB])
{
    vec2 Ja[NB], Jb[NB];
    vec2 pa = pm_point(s, K, q, NULL, s->body_a[j], s->pa[j], Ja, NULL);
    vec2 pb = pm_point(s, K, q, NULL, s->body_b[j], s->pb[j], Jb, NULL);
    vec2 d = v_sub(pb, pa);
    double L = sqrt(v_dot(d, d));
    vec2 u = L > 0.0 ? (vec2){d.x / L, d.y / L} : (vec2){0.0, 0.0};
    for (int k = 0; k < NB; k++)
        dL[k] = v_dot(u, v_sub(Jb[k], Ja[k]));
    return L;
}

/* Solve the n x n symmetric positive definite system A x = b by Cholesky (A overwritten).
 * Returns 0, or -1 when A is not positive definite. */
static int pm_solve(int n, double A[NB][NB], double *b)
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
    for (int i = 0; i < n; i++) {
        double v = b[i];
        for (int k = 0; k < i; k++)
            v -= A[i][k] * b[k];
        b[i] = v / A[i][i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double v = b[i];
        for (int k = i + 1; k < n; k++)
            v -= A[k][i] * b[k];
        b[i] = v / A[i][i];
    }
    return 0;
}

/* Add a point mass m at point r of body b to M and to Q (gravity and velocity products). */
static void pm_add_mass(const pm_state *s, const pm_kin *K, const double *q, const double *w,
                        int b, vec2 r, double m, double M[NB][NB], double *Q)
{
    vec2 J[NB], av;
    (void)pm_point(s, K, q, w, b, r, J, &av);
    vec2 f = {-m * av.x, -m * (s->g + av.y)};
    for (int i = 0; i < s->nb; i++) {
        Q[i] += v_dot(J[i], f);
        for (int k = 0; k < s->nb; k++)
            M[i][k] += m * v_dot(J[i], J[k]);
    }
}

/* Mass matrix and the generalised forces of gravity and velocity products at (q, w). */
static void pm_mass(const pm_state *s, const pm_kin *K, const double *q, const double *w,
                    double M[NB][NB], double *Q)
{
    memset(M, 0, sizeof(double) * NB * NB);
    for (int i = 0; i < NB; i++)
        Q[i] = 0.0;
    for (int i = 0; i < s->nb; i++) {
        pm_add_mass(s, K, q, w, i + 1, s->com[i], s->m[i], M, Q);
        M[i][i] += s->J[i];
    }
    if (s->load_body > 0 && s->m_load > 0.0)
        pm_add_mass(s, K, q, w, s->load_body, s->load, s->m_load, M, Q);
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

/* y' = f(y): q' = w, M w' = Q + sum_j (c_j - Zc_j L_j') dL_j/dq, with c, Zc held. */
static int pm_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    const pm_state *s = user;
    const int n = s->nb;
    const double *q = y, *w = y + n;
    pm_kin K;
    pm_kinematics(s, q, &K);
    double M[NB][NB], Q[NB];
    pm_mass(s, &K, q, w, M, Q);
    for (int j = 0; j < s->na; j++) {
        double dL[NB];
        double L = pm_actuator(s, &K, q, j, dL);
        double Ld = 0.0;
        for (int k = 0; k < n; k++)
            Ld += dL[k] * w[k];
        double F = s->cj[j] - s->zj[j] * Ld + pm_stop_force(s, j, L, Ld);
        for (int k = 0; k < n; k++)
            Q[k] += F * dL[k];
    }
    if (pm_solve(n, M, Q) != 0)
        return -1;
    for (int i = 0; i < n; i++) {
        ydot[i] = w[i];
        ydot[n + i] = Q[i];
    }
    return 0;
}

/* Length, rate, equivalent mass and lever ratio of actuator j at state y. */
static void pm_act_state(const pm_state *s, const pm_kin *K, const double *y, int j,
                         double *L, double *Ld, double *me, double *ratio)
{
    const int n = s->nb;
    const double *q = y, *w = y + n;
    double dL[NB], M[NB][NB], Q[NB], x[NB];
    *L = pm_actuator(s, K, q, j, dL);
    *Ld = 0.0;
    for (int k = 0; k < n; k++) {
        *Ld += dL[k] * w[k];
        x[k] = dL[k];
    }
    pm_mass(s, K, q, w, M, Q);
    double g = 0.0;
    if (pm_solve(n, M, x) == 0)
        for (int k = 0; k < n; k++)
            g += dL[k] * x[k];
    *me = g > 0.0 ? 1.0 / g : 1e12; /* an actuator that cannot move the bodies: very heavy */
    *ratio = 0.0;
    int b = s->distal[j];
    if (b > 0 && s->load_body > 0 && fabs(dL[b - 1]) > 1e-12) {
        vec2 J[NB];
        (void)pm_point(s, K, q, w, s->load_body, s->load, J, NULL);
        *ratio = J[b - 1].y / dL[b - 1];
    }
}

/* Write the ports and outputs from the state y (an exchange, or init). */
static void pm_write(hl_comp *c, pm_state *s)
{
    pm_kin K;
    pm_kinematics(s, s->y, &K);
    for (int i = 0; i < NB; i++)
        hl_out(c, O_PHI1 + i, i < s->nb ? s->y[i] : 0.0);
    for (int j = 0; j < NA; j++) {
        hl_out(c, O_L1 + j, 0.0);
        hl_out(c, O_R1 + j, 0.0);
    }
    for (int j = 0; j < s->na; j++) {
        double L, Ld, me, ratio;
        pm_act_state(s, &K, s->y, j, &L, &Ld, &me, &ratio);
        double *nd = hl_port(c, s->act[j]);
        s->xh[j] = -(L - s->L0[j]);
        s->vh[j] = -Ld;
        nd[HL_MEC_X] = s->xh[j];
        nd[HL_MEC_V] = s->vh[j];
        nd[HL_MEC_F] = nd[HL_MEC_C] + nd[HL_MEC_ZC] * s->vh[j];
        nd[HL_MEC_ME] = me;
        hl_out(c, O_L1 + (s->act[j] - A1), L);
        hl_out(c, O_R1 + (s->act[j] - A1), ratio);
    }
}

static hl_status pm_init(hl_comp *c)
{
    pm_state *s = c->state;
    const double *p = c->par;
    s->nb = (int)p[PAR_NB];
    for (int i = 0; i < NB; i++) {
        const double *b = p + PAR_BODY0 + i * BP_N;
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
    /* rates start at rest */
    for (int i = 0; i < s->nb; i++)
        s->y[s->nb + i] = 0.0;
    pm_kin K;
    pm_kinematics(s, s->y, &K);
    for (int j = 0; j < s->na; j++) {
        double dL[NB];
        double L = pm_actuator(s, &K, s->y, j, dL);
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
    hl_ode_def d = hl_ode_def_default();
    d.n = 2 * s->nb;
    d.rhs = pm_rhs;
    d.user = s;
    d.rtol = p[PAR_RTOL];
    d.atol = p[PAR_ATOL];
    d.max_steps = 100000; /* a co-simulated interval after a jump of the inputs */
    hl_status st = hl_ode_create(c, &d, hl_time(c), s->y, &s->ode);
    if (st != HL_OK)
        return st;
    double ydot[2 * NB];
    if (pm_rhs(hl_time(c), s->y, ydot, s) != 0) {
        hl_ode_destroy(s->ode);
        s->ode = NULL;
        return hl_comp_fail(c, HL_ERR_INIT, NULL,
                            "the mass matrix is singular at the start angles");
    }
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
    .summary = "planar tree of up to 3 rigid bodies on revolute hinges driven by up to 3 "
               "linear actuators, with gravity and a point load; states integrated by CVODE",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(pm_state),
    .init = pm_init,
    .step = pm_step,
    .finish = pm_finish,
    .equations = "M(q) q'' = sum_b m_b J_b^T (g_vec - a_v,b) "
                 "+ sum_j (c_j - Zc_j L_j' + f_stop,j) dL_j/dq, q = absolute body angles, J_b = dP_b/dq, integrated from t - dt to t with "
                 "c_j, Zc_j held (CVODE BDF); port j: x = -(L_j - L0_j), v = -L_j', "
                 "F = c + Zc*v, me = 1/(dL/dq^T M^-1 dL/dq)  [Lagrange; TLM coupling]",
};
