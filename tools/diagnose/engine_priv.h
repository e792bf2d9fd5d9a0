/* hoplite diagnose — state shared by engine.c, loop.c and report.c (not a public API). */
#ifndef HOPLITE_DIAGNOSE_ENGINE_PRIV_H
#define HOPLITE_DIAGNOSE_ENGINE_PRIV_H

#include <hoplite/diagnose.h>

enum { DX_MAXCH = 64, DX_MAXREG = 32, DX_MAXACC = 8 };
/* Blocks of the run: every fifth is held out; the features are per block. */
enum { DX_NBLOCK = 20 };

/* A measured channel on the run's samples. */
typedef struct dx_chan {
    const hl_channel *mc;
    double *ylag;        /* measured at grid[i] + tau_k for every lag k (nlag * ngrid) */
    unsigned char *oklag;
    double *y;           /* measured at grid[i] + delay of the last evaluation */
    unsigned char *ok;   /* 1 where y holds a sample */
    unsigned char *held; /* 1 for held-out samples */
    double sigma;        /* weight: noise scale, SI (floored) */
    double noise;        /* noise estimate from the data, SI */
    double range;        /* max - min of the measured samples, SI */
} dx_chan;

/* The fit of one model to the data. */
typedef struct dx_eval {
    double j_train, j_held, j_all; /* sums of squared weighted residuals */
    double n_train, n_held;
    double j_floor;                /* j_train expected from the white noise alone */
    double neff;                   /* effective independent samples, all channels */
    double nrmse[DX_MAXCH];        /* RMS residual / range, per channel */
    double gain[DX_MAXCH], offset[DX_MAXCH];
    double gap;                    /* mean NRMSE over channels */
    double delay;                  /* s, time shift of the measurement (align) */
    int ok;
} dx_eval;

/* A candidate: an effect on one component. */
typedef struct dx_cand {
    const hl_effect *e;
    char comp[256];
    double nominal[HL_EFFECT_MAXPAR]; /* nominal value for rel ranges */
    /* screening */
    double screen_red;    /* best fractional reduction of J_train among the probes */
    double screen_u[HL_EFFECT_MAXPAR];
    double sig_match;     /* residual RMS in the effect's regime / overall */
    int screened_ok;
    /* fitting */
    int fitted;
    double u[HL_EFFECT_MAXPAR], theta[HL_EFFECT_MAXPAR], se[HL_EFFECT_MAXPAR];
    double corr;
    int identifiable;
    dx_eval ev;
    double bic, dbic;
    long nsims;
    int accepted, ambiguous;
    char reason[256];
} dx_cand;

typedef struct dx_ctx {
    const hl_registry *reg;
    hl_dx_opts o;
    hl_diag *d;
    int first_fail_logged;
    size_t ngrid;
    double *grid;
    double max_delay;        /* s, largest shift searched */
    size_t nlag;             /* lags searched: -lag0..lag0 steps of lag_dt */
    long lag0;
    double lag_dt;
    int lag_fixed;           /* 1: align() reuses fixed_bk, fixed_frac (the last alignment) */
    size_t fixed_bk;
    double fixed_frac;
    dx_chan ch[DX_MAXCH];
    size_t nch;
    char *reg_var[DX_MAXREG]; /* regime variables logged with the channels */
    char reg_kind[DX_MAXREG]; /* 'x' valve spool, 'v' velocity, 'p' position */
    char *reg_comp[DX_MAXREG];
    size_t nreg;
    hl_dx_edit acc[DX_MAXACC];
    int acc_off[DX_MAXACC];
    size_t nacc;
    long nsims;
    int features; /* 1: compare in the features that survive phase drift (block means,
                     envelopes, rates) instead of sample by sample */
    double phase_share; /* dx_phase_share of the baseline (auto comparison), else 0 */
    double feature_ratio;
} dx_ctx;

/* Simulate the current model (accepted edits) plus cand (may be NULL); out holds
 * (nch + nreg) * ngrid values. */
hl_status dx_simulate(dx_ctx *x, const hl_dx_edit *cand, double *out);
/* Residuals of a simulation against the data; rvec (may be NULL) gets the training
 * residuals, weighted. */
void dx_evaluate(dx_ctx *x, const double *sim, dx_eval *ev, double *rvec);
/* The share of the residual of sim that per-block time shifts remove (phase drift), and
 * the weighted mean square per sample (dx_phase_share in engine.c). */
double dx_phase_share(dx_ctx *x, const double *sim, double *excess);
/* Measured data at every lag searched (after the channels are set up). */
hl_status dx_prepare_lags(dx_ctx *x);
double dx_noise_sigma(const hl_channel *c);

/* report.c */
typedef struct dx_round {
    double delay;
    dx_eval base;
    double regime_rms[HL_SIG_COUNT];
    dx_cand *cand;
    size_t ncand;
    int winner; /* index or -1 */
    double neff;
} dx_round;

hl_status dx_write_report(dx_ctx *x, const dx_round *rounds, size_t nrounds,
                          const dx_eval *before, const dx_eval *after, const double *sim0,
                          const double *sim1, const char *outdir, hl_dx_result *res);

#endif
