/* hoplite diagnose — the loop: alignment, screening, fitting, selection, report
 * (docs/effects.md, "How diagnose decides"), and the test-data generator (synth).
 *
 * Every simulation builds the model afresh through the job (hoplite/job.h: the model
 * file, the user's --set overrides, limits and plug-ins), applies the effects
 * (hl_effect_apply on the definition tree), logs the measured variables and the regime
 * variables, and runs it. Candidate screening and fits run in --jobs worker processes
 * (hoplite/workers.h); each task depends only on its inputs and the seed, so the answer
 * does not depend on --jobs. Nothing is printed: progress goes to a callback, the report
 * to files and to hl_dx_result.
 */
#ifndef HOPLITE_DIAGNOSE_ENGINE_H
#define HOPLITE_DIAGNOSE_ENGINE_H

#include <stdio.h>

#include <hoplite/api.h>
#include <hoplite/hoplite.h>
#include <hoplite/job.h>

#include <hoplite/effects.h>
#include <hoplite/measured.h>

/* An effect applied to one component with its parameters. */
typedef struct hl_dx_edit {
    const hl_effect *e;
    char comp[256];
    double theta[HL_EFFECT_MAXPAR];
} hl_dx_edit;

/* Load the job's model (hl_job_load: its settings and overrides), the extra overrides,
 * then apply the edits, in that order. */
HL_API hl_status hl_dx_load(hl_job *job, const hl_override *extra, size_t nextra,
                            const hl_dx_edit *edits, size_t nedits, hl_diag *d, hl_model **out);

/* The component (full name, type) of every component in the definition tree. */
typedef struct hl_dx_comp {
    char name[256];
    const hl_type *type;
} hl_dx_comp;
HL_API hl_status hl_dx_components(hl_model *m, hl_dx_comp **out, size_t *n);

typedef struct hl_dx_opts {
    hl_job *job;           /* the model, its overrides (--set), limits and plug-ins */
    const char *only;      /* --effect ID[@COMPONENT]: consider only this; NULL = all */
    int jobs;              /* worker processes (>= 1) */
    unsigned long long seed;
    long budget;           /* simulations per candidate fit (all starts) */
    int nfit;              /* candidates fitted after screening */
    int starts;            /* starts per fit */
    int max_rounds;
    double max_delay;      /* s, largest time shift searched; < 0: 5 % of the run */
    double tolerance;      /* NRMSE (fraction) a channel may keep without counting as
                              unexplained, unless the noise is larger */
    /* called after each task with what is being done and how far (may be NULL) */
    void (*progress)(void *ctx, const char *what, size_t done, size_t total, long nsims);
    void *progress_ctx;
    int no_holdout;        /* 1: fit on all samples (the held-out check always passes) */
    int compare;           /* HL_DX_COMPARE_*: sample by sample, in features that survive
                              phase drift, or auto (docs/effects.md, "Features") */
} hl_dx_opts;

enum { HL_DX_COMPARE_AUTO = 0, HL_DX_COMPARE_SAMPLES = 1, HL_DX_COMPARE_FEATURES = 2 };

HL_API hl_dx_opts hl_dx_opts_default(void);

/* The data of one channel's figure (the report's plot_<name>.csv, as arrays): measured,
 * the model before and after the accepted effects (each with its fitted sensor offset and
 * gain) and the two residuals, on the time grid t, SI. NaN where the channel has no
 * sample. The drawing library draws it (the command line writes plot_<name>.png). */
typedef struct hl_dx_figure {
    char *var;  /* the channel's variable */
    char *unit; /* its SI unit ("" when none) */
    char *stem; /* "plot_<var>", '/' and '\\' replaced by '_': the report's file names */
    size_t n;
    double *t, *measured, *before, *after, *res_before, *res_after; /* [n] each */
} hl_dx_figure;

/* The result summary (the details are in the JSON document). Release with
 * hl_dx_result_free (also after a failed hl_dx_run). */
typedef struct hl_dx_result {
    int verdict;          /* 0 nothing significant, 1 effect(s) found, 2 unexplained residual
                             remains (with or without effects found) */
    size_t naccepted;
    hl_dx_edit accepted[8];
    char summary[2048];   /* the stdout text, several lines */
    long nsims;
    double wall;
    hl_dx_figure *figures; /* one per measured channel, filled with the report */
    size_t nfigures;
} hl_dx_result;

HL_API void hl_dx_result_free(hl_dx_result *res);

/* Run the whole diagnosis: meas must be bound to the model (the caller binds it with
 * hl_dx_bind). Writes the report folder outdir (created if missing): diagnosis.json,
 * patched.xml, plot data. */
HL_API hl_status hl_dx_run(hl_measured *meas, const hl_dx_opts *o, const char *outdir,
                           hl_dx_result *res, hl_diag *d);

/* Bind measured data to the model of o (names and units; hl_measured_bind). */
HL_API hl_status hl_dx_bind(hl_measured *meas, const hl_dx_opts *o, hl_diag *d);

/* What `hoplite synth` makes (docs/effects.md, "Test data"): the defaults are those of
 * hl_synth_opts_default. Lists are arrays of `n` entries (may be NULL when 0). */
typedef struct hl_synth_opts {
    const char *out;            /* the CSV to write (atomically) */
    const char *truth;          /* JSON of what was hidden, or NULL */
    const char *effect;         /* "ID[@COMPONENT]" to hide, or NULL for none */
    const char *const *logs;    /* measured variables (none: the model's <log> list) */
    size_t nlogs;
    const char *const *perturb; /* parameters (full names) perturbed by +-perturb_f */
    size_t nperturb;
    const double *size;         /* effect parameters, SI (fewer: drawn in the test range) */
    int nsize;
    const double *rate;         /* sample rate per channel, Hz (fewer: the last, or the
                                   model's log rate) */
    size_t nrate;
    const char *const *gaps;    /* "VAR:T0:T1": no samples of VAR between T0 and T1 */
    size_t ngaps;
    const char *const *units;   /* "VAR=UNIT": write VAR in UNIT (default SI) */
    size_t nunits;
    double perturb_f;           /* fraction of the nominal value */
    double noise, cnoise;       /* white and coloured noise sigma, fractions of the range */
    double ctime;               /* coloured noise's time constant, s */
    double quant;               /* quantisation step, fraction of the range */
    double offset, gain;        /* sensor offsets in +-offset of the range, gains 1 +- gain */
    double shift;               /* s the sensors lag by */
    long step_div;              /* simulate with the model's step / step_div */
    int names_hopsan;           /* 1: columns named as Hopsan names them ("Comp#Port#Var",
                                   the model must be a .hmf), SI values, no units row */
    unsigned long long seed;    /* of every random draw */
} hl_synth_opts;

HL_API hl_synth_opts hl_synth_opts_default(void);
/* Run the job's model (its --set overrides) with the effect added and write what sensors
 * would have measured, as the CSV that diagnose reads (and the truth, when asked). */
HL_API hl_status hl_dx_synth(hl_job *job, const hl_synth_opts *o, hl_diag *d);

/* splitmix64: the deterministic generator of diagnose and synth. */
HL_API unsigned long long hl_dx_rand(unsigned long long *state);
/* Uniform in [0, 1). */
HL_API double hl_dx_uniform(unsigned long long *state);
/* Standard normal (Box-Muller). */
HL_API double hl_dx_normal(unsigned long long *state);

#endif
