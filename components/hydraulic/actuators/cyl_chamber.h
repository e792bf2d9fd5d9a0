/* hoplite — shared parts of the C-type cylinders (hydraulic.cylinder, hydraulic.cylinder_single).
 * Header only, no state of its own.
 *
 * A chamber is a multi-port volume (Hopsan HydraulicCylinderC, "Cylinder volumes are
 * modelled the same way as the multiport volume") with N external connections of one
 * multi-port plus two internal ports: the piston (flow qi into the chamber, wave variable
 * ci) and the internal leakage (flow ql into the chamber, wave variable cl). With
 * M = N + 2 ports and Zc = M/2 * beta*dt / (V*(1 - alpha)):
 *   p_mean = (1/M) * sum_k (c_k + 2*Zc*q_k)           (over external and internal ports;
 *                                                      Hopsan divides the sum by M)
 *   c_k'   = alpha*c_k + (1 - alpha)*(2*p_mean - c_k - 2*Zc*q_k)
 * Flows are positive into the chamber (node.h: out of the Q component into this C one).
 */
#ifndef HOPLITE_CYL_CHAMBER_H
#define HOPLITE_CYL_CHAMBER_H

#include <hoplite/component.h>

/* Hopsan's fixed coefficients of HydraulicCylinderC: wave filter alpha and the stiffness
 * factor of the end stops and the minimum chamber volume (mWfak). */
#define CYL_ALPHA 0.1
#define CYL_WFAK 0.1

/* Zc of a chamber of volume v with n external connections, (n+2)/2*beta*dt/(v*(1-alpha)).
 * Hopsan divides three times, ((n+2)/2*beta/v*dt/(1-alpha)); one division here (the
 * divider is the busiest unit of a step), which moves Zc by an ulp or two. */
static inline double cyl_zc(int n, double beta, double v, double dt)
{
    return ((double)n + 2.0) * 0.5 * dt * (1.0 / (1.0 - CYL_ALPHA)) * beta / v;
}

/* Zc of both chambers of a double-acting cylinder (cyl_zc), with one division for the two:
 * Zc1 = K1*beta1*v2/(v1*v2), Zc2 = K2*beta2*v1/(v1*v2), an ulp from two divisions. */
static inline void cyl_zc_pair(int n1, double beta1, double v1, int n2, double beta2,
                               double v2, double dt, double *zc1, double *zc2)
{
    double r = 1.0 / (v1 * v2);
    double k = 0.5 * dt * (1.0 / (1.0 - CYL_ALPHA));
    *zc1 = ((double)n1 + 2.0) * k * beta1 * v2 * r;
    *zc2 = ((double)n2 + 2.0) * k * beta2 * v1 * r;
}

/* Mean pressure of the external nodes of `port` as the Q components wrote it in the
 * previous step (the pressure the bulk modulus is evaluated at), Pa. */
static inline double cyl_node_pressure(const hl_comp *c, int port)
{
    int n = hl_port_n(c, port);
    double s = 0.0;
    for (int k = 0; k < n; k++)
        s += hl_port_k(c, port, k)[HL_HYD_P];
    return s / (double)n;
}

/* One step of a chamber: updates the internal waves *ci, *cl and the external nodes' c and
 * Zc; returns p_mean. *cav is set when any external node reports p == 0 (cavitation,
 * Hopsan's test). */
static inline double cyl_chamber_step(hl_comp *c, int port, double zc, double *ci, double qi,
                                      double *cl, double ql, int *cav)
{
    const double a = CYL_ALPHA;
    int n = hl_port_n(c, port);
    if (n == 1) {
        /* the usual single connection: the loops below with n = 1, the same operations in
         * the same order, without the loop bookkeeping */
        double *nd = hl_port(c, port);
        double sum1 = (*ci + 2.0 * zc * qi) + (*cl + 2.0 * zc * ql);
        sum1 += nd[HL_HYD_C] + 2.0 * zc * nd[HL_HYD_Q];
        if (nd[HL_HYD_P] == 0.0)
            *cav = 1;
        double mean1 = sum1 * (1.0 / 3.0);
        *ci = a * *ci + (1.0 - a) * (2.0 * mean1 - *ci - 2.0 * zc * qi);
        *cl = a * *cl + (1.0 - a) * (2.0 * mean1 - *cl - 2.0 * zc * ql);
        nd[HL_HYD_C] = a * nd[HL_HYD_C] + (1.0 - a) * (2.0 * mean1 - nd[HL_HYD_C] -
                                                        2.0 * zc * nd[HL_HYD_Q]);
        nd[HL_HYD_ZC] = zc;
        return mean1;
    }
    double sum = (*ci + 2.0 * zc * qi) + (*cl + 2.0 * zc * ql);
    for (int k = 0; k < n; k++) {
        const double *nd = hl_port_k(c, port, k);
        sum += nd[HL_HYD_C] + 2.0 * zc * nd[HL_HYD_Q];
        if (nd[HL_HYD_P] == 0.0)
            *cav = 1;
    }
    double mean = sum * (1.0 / (double)(n + 2));
    *ci = a * *ci + (1.0 - a) * (2.0 * mean - *ci - 2.0 * zc * qi);
    *cl = a * *cl + (1.0 - a) * (2.0 * mean - *cl - 2.0 * zc * ql);
    for (int k = 0; k < n; k++) {
        double *nd = hl_port_k(c, port, k);
        nd[HL_HYD_C] = a * nd[HL_HYD_C] + (1.0 - a) * (2.0 * mean - nd[HL_HYD_C] -
                                                        2.0 * zc * nd[HL_HYD_Q]);
        nd[HL_HYD_ZC] = zc;
    }
    return mean;
}

/* End stops (Hopsan HydraulicCylinderC limitStroke, from old Hopsan): outside the stroke,
 * -x3 > s_l (fully out) or -x3 < 0 (fully in), a stiff spring-damper acts on the rod:
 *   Z0 = wfak*me/dt,  Zlim = Z0/(1 - 0.5),  F = Z0*(x3 + s_l)/dt  or  Z0*x3/dt,
 *   c_lim' = 0.5*c_lim + 0.5*(F + Zlim*v3);   inside the stroke Zlim = 0, c_lim' = 0.
 * The spring constant wfak*me/dt^2 is as high as the step allows. *clim is the filtered
 * wave of the stop (state); returns Zlim. */
static inline double cyl_end_stop(double *clim, double x3, double v3, double me, double sl,
                                  double dt)
{
    const double alfa = 0.5;
    double zlim = 0.0, cnew = 0.0;
    if (-x3 > sl || -x3 < 0.0) {
        double z0 = CYL_WFAK * me / dt;
        zlim = z0 / (1.0 - alfa);
        double f = (-x3 > sl) ? z0 * (x3 + sl) / dt : z0 * x3 / dt;
        cnew = f + zlim * v3;
    } else {
        *clim = 0.0;
    }
    *clim = alfa * *clim + (1.0 - alfa) * cnew;
    return zlim;
}

#endif
