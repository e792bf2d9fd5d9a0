/* hoplite diagnose — the loop: alignment, screening, fitting, selection, report
 * (docs/effects.md, "How diagnose decides").
 *
 * Every simulation builds the model afresh from its file (the kernel compiles a model
 * once), applies the user's --set overrides and the effects (hl_effect_apply on the
 * definition tree), logs the measured variables and the regime variables, and runs it in
 * this process. Candidate screening and fits run in --jobs worker processes (fork); each
 * task depends only on its inputs and the seed, so the answer does not depend on --jobs.
 */
#ifndef HOPLITE_DIAGNOSE_ENGINE_H
#define HOPLITE_DIAGNOSE_ENGINE_H

#include <stdio.h>

#include <hoplite/hoplite.h>

#include <hoplite/effects.h>
#include <hoplite/measured.h>

/* An effect applied to one component with its parameters. */
typedef struct hl_dx_edit {
    const hl_effect *e;
    char comp[256];
    double theta[HL_EFFECT_MAXPAR];
} hl_dx_edit;

/* Load the model file, apply the overrides ("NAME=VALUE") and the edits, in that order. */
hl_status hl_dx_load(const hl_registry *reg, const char *path, char *const *sets,
                     size_t nsets, const hl_dx_edit *edits, size_t nedits, hl_diag *d,
                     hl_model **out);

/* The component (full name, type) of every component in the definition tree. */
typedef struct hl_dx_comp {
    char name[256];
    const hl_type *type;
} hl_dx_comp;
hl_status hl_dx_components(hl_model *m, hl_dx_comp **out, size_t *n);

typedef struct hl_dx_opts {
    const char *model_path;
    char *const *sets;     /* --set NAME=VALUE */
    size_t nsets;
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
    int progress;          /* 1: progress line on stderr */
    int no_holdout;        /* 1: fit on all samples (the held-out check always passes) */
} hl_dx_opts;

hl_dx_opts hl_dx_opts_default(void);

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

void hl_dx_result_free(hl_dx_result *res);

/* Run the whole diagnosis: meas must be bound to the model (the caller binds it with
 * hl_dx_bind). Writes the report folder outdir (created if missing): diagnosis.json,
 * patched.xml, plot data. */
hl_status hl_dx_run(const hl_registry *reg, hl_measured *meas, const hl_dx_opts *o,
                    const char *outdir, hl_dx_result *res, hl_diag *d);

/* Bind measured data to the model of o (names and units; hl_measured_bind). */
hl_status hl_dx_bind(const hl_registry *reg, hl_measured *meas, const hl_dx_opts *o,
                     hl_diag *d);

/* splitmix64: the deterministic generator of diagnose and synth. */
unsigned long long hl_dx_rand(unsigned long long *state);
/* Uniform in [0, 1). */
double hl_dx_uniform(unsigned long long *state);
/* Standard normal (Box-Muller). */
double hl_dx_normal(unsigned long long *state);

#endif
