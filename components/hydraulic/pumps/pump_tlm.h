/* hoplite — shared formulas of the displacement pumps (header only, no state).
 *
 * Pressures in Pa, flows in m^3/s, impedances in Pa*s/m^3. A pump takes oil in at P1 and
 * delivers it at P2; q2 > 0 is the delivered flow (out of the pump, a Q component, into the
 * C component at P2, node.h), q1 = -q2.
 */
#ifndef HOPLITE_PUMP_TLM_H
#define HOPLITE_PUMP_TLM_H

#include <math.h>
#include <stdlib.h>

#include <hoplite/node.h>

/* 2*pi: D_p is per revolution, speeds are in rad/s. */
#define PUMP_TWO_PI 6.283185307179586

/* The pump law solved against the lines p1 = c1 - Zc1*q2 and p2 = c2 + Zc2*q2 (Hopsan
 * HydraulicFixedDisplacementPump / HydraulicVariableDisplacementPump): with the geometric
 * flow qg and the leakage q_leak = C*(p2 - p1) from P2 back to P1, q2 = qg - q_leak gives
 *   q2 = (qg + C*(c1 - c2)) / (1 + C*(Zc1 + Zc2)),
 * then (Hopsan 2.x) limited to [-c2/Zc2, c1/Zc1] so that neither port pressure can go
 * negative; a side with Zc = 0 sets no limit (Hopsan's division gives +-inf there). */
static inline double pump_flow(double qg, double cl, double c1, double zc1, double c2,
                               double zc2)
{
    double q2 = (qg + cl * (c1 - c2)) / ((zc1 + zc2) * cl + 1.0);
    /* q2 < -c2/Zc2 as q2*Zc2 < -c2 (Zc2 > 0): no division unless the bound is taken */
    if (zc2 > 0.0 && q2 * zc2 < -c2)
        q2 = -c2 / zc2;
    if (zc1 > 0.0 && q2 * zc1 > c1)
        q2 = c1 / zc1;
    return q2;
}

/* ---------------------------------------------- volumetric efficiency table ---- */

/* hoplite extension of the fixed pump: the volumetric efficiency eta_v as a function of the
 * pressure rise dp = p2 - p1 (Pa), from a list of points, linear between them and held
 * beyond the ends. No points (an empty list) means eta_v = 1, Hopsan's pump. */
#define PUMP_EFF_MAX 32

typedef struct pump_eff_table {
    int n;                      /* points; 0 = off */
    double dp[PUMP_EFF_MAX];    /* Pa, strictly increasing */
    double eta[PUMP_EFF_MAX];   /* 1, each in (0, 1] */
} pump_eff_table;

/* Parse "dp eta; dp eta; ..." (dp in Pa; the two numbers of a point separated by blanks or
 * a comma, points by ';' or a newline). Returns 0, or a nonzero code and sets *what:
 * 1 syntax, 2 too many points, 3 dp not increasing, 4 eta outside (0, 1]. */
static inline int pump_eff_parse(const char *text, pump_eff_table *t, const char **what)
{
    const char *s = text;
    t->n = 0;
    *what = "";
    for (;;) {
        while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n' || *s == ';')
            s++;
        if (*s == '\0')
            return 0;
        if (t->n >= PUMP_EFF_MAX) {
            *what = "more than 32 points";
            return 2;
        }
        char *end = NULL;
        double dp = strtod(s, &end);
        if (end == s || !isfinite(dp)) {
            *what = "expected a pressure (Pa)";
            return 1;
        }
        s = end;
        while (*s == ' ' || *s == '\t')
            s++;
        if (*s == ',')
            s++;
        double eta = strtod(s, &end);
        if (end == s || !isfinite(eta)) {
            *what = "expected an efficiency after the pressure";
            return 1;
        }
        s = end;
        while (*s == ' ' || *s == '\t' || *s == '\r')
            s++;
        if (*s != '\0' && *s != ';' && *s != '\n') {
            *what = "expected ';' between points";
            return 1;
        }
        if (t->n > 0 && !(dp > t->dp[t->n - 1])) {
            *what = "pressures must increase strictly";
            return 3;
        }
        if (!(eta > 0.0 && eta <= 1.0)) {
            *what = "efficiency must be in (0, 1]";
            return 4;
        }
        t->dp[t->n] = dp;
        t->eta[t->n] = eta;
        t->n++;
    }
}

/* eta_v at pressure rise dp: 1 when the table is empty, else linear, ends held. */
static inline double pump_eff_lookup(const pump_eff_table *t, double dp)
{
    if (t->n == 0)
        return 1.0;
    if (dp <= t->dp[0])
        return t->eta[0];
    if (dp >= t->dp[t->n - 1])
        return t->eta[t->n - 1];
    int i = 1;
    while (dp > t->dp[i])
        i++;
    double w = (dp - t->dp[i - 1]) / (t->dp[i] - t->dp[i - 1]);
    return t->eta[i - 1] + w * (t->eta[i] - t->eta[i - 1]);
}

#endif
