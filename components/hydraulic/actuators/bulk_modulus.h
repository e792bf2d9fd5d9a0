/* hoplite — effective bulk modulus as a function of pressure (header only, no state).
 *
 * Used by hydraulic.volume, hydraulic.volume_multiport, hydraulic.cylinder and
 * hydraulic.cylinder_single. A component appends HL_BULK_PARAM_ROWS to its parameter table
 * and keeps its own constant bulk modulus parameter (beta_e or Beta_e, Hopsan's name).
 *
 *   use_beta_p = 0 (default): beta = the constant parameter, exactly Hopsan's model.
 *   use_beta_p = 1:           beta(p) = beta_e_lo                          p <= p_beta_lo
 *                             beta(p) = linear from beta_e_lo to beta_e_hi  in between
 *                             beta(p) = beta_e_hi                          p >= p_beta_hi
 * The defaults of the table are the telehandler paper's oil (shared/seeds/001: 12000 bar at
 * 20 bar rising to 18000 bar at 210 bar), used only when use_beta_p = 1.
 *
 * Discretisation: TLM fixes the characteristic impedance Zc before the step's flows are
 * known, so a component evaluates beta at the pressure of the PREVIOUS step (the pressures
 * the Q components wrote into its nodes, or its chamber pressure of the previous step) and
 * computes Zc = f(beta) for this step. The error is of order dbeta/dp * dp/dt * dt, i.e.
 * the step's pressure change times the table slope: negligible for dt well below the
 * volume's time constants. The pressure rise of a closed volume under a flow q then follows
 * dp/dt = beta(p) * q / V (tests/lib/actuators, bulk_fill).
 */
#ifndef HOPLITE_BULK_MODULUS_H
#define HOPLITE_BULK_MODULUS_H

#include <math.h>

#include <hoplite/component.h>

/* The five parameter rows, in this order; HL_BULK_NPARAMS of them. */
#define HL_BULK_NPARAMS 5
#define HL_BULK_PARAM_ROWS                                                                   \
    {"use_beta_p", "", 0.0, 0.0, 1.0, HL_PAR_INTEGER,                                        \
     "1: bulk modulus from pressure (beta_e_lo..beta_e_hi), 0: constant", NULL},            \
        {"p_beta_lo", "Pa", 20.0e5, 0.0, HUGE_VAL, 0,                                        \
         "pressure of the lower bulk-modulus point (use_beta_p = 1)", NULL},                \
        {"beta_e_lo", "Pa", 1.2e9, 1.0, HUGE_VAL, 0,                                         \
         "bulk modulus at and below p_beta_lo (use_beta_p = 1)", NULL},                     \
        {"p_beta_hi", "Pa", 210.0e5, 0.0, HUGE_VAL, 0,                                       \
         "pressure of the upper bulk-modulus point (use_beta_p = 1)", NULL},                \
        {"beta_e_hi", "Pa", 1.8e9, 1.0, HUGE_VAL, 0,                                         \
         "bulk modulus at and above p_beta_hi (use_beta_p = 1)", NULL}

typedef struct hl_bulk {
    int on;           /* use_beta_p */
    double p_lo, b_lo; /* Pa, Pa */
    double p_hi, b_hi; /* Pa, Pa */
} hl_bulk;

/* Read the five rows that start at parameter index `first`. */
static inline void hl_bulk_read(hl_bulk *b, const hl_comp *c, int first)
{
    b->on = c->par[first] != 0.0;
    b->p_lo = c->par[first + 1];
    b->b_lo = c->par[first + 2];
    b->p_hi = c->par[first + 3];
    b->b_hi = c->par[first + 4];
}

/* 0 when the table is usable (or off); else fails the component and returns its status. */
static inline hl_status hl_bulk_check(hl_comp *c, const hl_bulk *b)
{
    if (b->on && !(b->p_hi > b->p_lo))
        return hl_comp_fail(c, HL_ERR_INIT, "p_beta_hi",
                            "p_beta_hi = %g Pa must exceed p_beta_lo = %g Pa", b->p_hi, b->p_lo);
    return HL_OK;
}

/* Bulk modulus at pressure p (Pa): the constant beta_const when off, else the table. */
static inline double hl_bulk_beta(const hl_bulk *b, double beta_const, double p)
{
    if (!b->on)
        return beta_const;
    if (!(p > b->p_lo)) /* a NaN pressure lands here; the NaN node itself is reported */
        return b->b_lo;
    if (p >= b->p_hi)
        return b->b_hi;
    return b->b_lo + (b->b_hi - b->b_lo) * (p - b->p_lo) / (b->p_hi - b->p_lo);
}

#endif
