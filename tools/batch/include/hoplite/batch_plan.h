/* hoplite batch — the plan (docs/batch.md): reading it, expanding sweeps into runs, and the
 * summary metrics of one run.
 *
 * hl_plan_read() turns a plan file into a flat, ordered list of runs: the explicit variants
 * first, in plan order, then each sweep's runs in plan order. Every run carries the full,
 * ordered list of overrides it applies to the base model (the plan's common "set", then the
 * sweep's own "set", then the variant's or sample's values), as NAME and VALUE text exactly
 * as hl_model_override() takes them. Sampled sweeps (Latin hypercube, uniform random) draw
 * from a generator seeded by the plan, so the same plan gives the same runs, names and
 * values on every machine.
 *
 * Nothing here loads a model: names are checked against the model by the command
 * (cmd_batch.c). Problems go to the hl_diag list with the plan file's path; nothing prints.
 */
#ifndef HOPLITE_TOOLS_BATCH_PLAN_H
#define HOPLITE_TOOLS_BATCH_PLAN_H

#include <stdint.h>

#include <hoplite/api.h>
#include <hoplite/hoplite.h>

/* Most runs one plan may expand to by default (a typo in a grid should not fill the disk);
 * hl_limits.max_plan_runs (--limit plan-runs=N) sets another. */
#define HL_PLAN_MAX_RUNS 1000000L

typedef struct hl_plan_set {
    char *name;  /* full parameter name, "orifice.Kc", "p_sys" */
    char *value; /* as a netlist writes it: "2e-11", "1.5 L", "p_sys/2" */
} hl_plan_set;

typedef struct hl_plan_run {
    char *name;        /* unique within the plan: a variant's name, or "<sweep>-<k>" */
    char *group;       /* "variants", or the sweep's name */
    hl_plan_set *sets; /* applied in this order; a later one replaces an earlier */
    size_t nsets;
} hl_plan_run;

typedef enum hl_metric_stat {
    HL_METRIC_MIN,
    HL_METRIC_MAX,
    HL_METRIC_FINAL,
    HL_METRIC_MEAN,
    HL_METRIC_TIME_TO,     /* first time the variable crosses "threshold" */
    HL_METRIC_TIME_OF_MAX, /* time of the first sample at the maximum */
    HL_METRIC_TIME_OF_MIN
} hl_metric_stat;

typedef struct hl_plan_metric {
    char *name;            /* key in summary.json; default "<stat>(<var>)" */
    char *var;             /* logged variable, full name */
    hl_metric_stat stat;
    char *threshold_text;  /* time_to: the threshold as written ("63.2 bar", "0.5") */
    double threshold;      /* time_to: SI value, set by the command once the unit is known */
    int falling;           /* time_to: 1 = downward crossing, 0 = upward (the default) */
} hl_plan_metric;

/* A sensitivity sweep ("sobol" or "morris"): its runs are first_run .. first_run + nruns - 1
 * of the plan, made from the unit-cube points u (nruns x nparams, row-major) mapped onto
 * the parameters' ranges. */
typedef enum hl_sens_method { HL_SENS_SOBOL, HL_SENS_MORRIS } hl_sens_method;
typedef struct hl_plan_sens {
    char *name;           /* the sweep's */
    hl_sens_method method;
    size_t nparams;
    char **params;        /* the parameters, in the plan's order */
    size_t samples;       /* Sobol: N, the base sample; Morris: r, the trajectories */
    int levels;           /* Morris: p, the grid's levels (even) */
    size_t first_run, nruns; /* Sobol: N (k + 2); Morris: r (k + 1) */
    double *u;
} hl_plan_sens;

typedef struct hl_plan {
    char *path;       /* the plan file as given */
    char *model;      /* base model: resolved against the plan's folder */
    int has_stop, has_step, has_samples;
    double stop, step; /* s */
    long samples;
    char **logs;      /* settings.log: replaces the model's <log> list when nlogs > 0 */
    size_t nlogs;
    hl_plan_run *runs;
    size_t nruns;
    hl_plan_metric *metrics;
    size_t nmetrics;
    const char *results_ext; /* the runs' results files: NAME.json (NULL), .csv or .mat,
                                from hl_batch_opts.format (static text, not freed) */
    hl_plan_sens *sens; /* the sensitivity sweeps, in plan order */
    size_t nsens;
} hl_plan;

/* Read and expand a plan file. On failure *p is freed and zeroed and every problem found
 * is in d, each naming the file (and the line, for malformed JSON). */
HL_API hl_status hl_plan_read(const char *path, hl_plan *p, hl_diag *d);
/* The same from text already in memory; `path` names it in messages and resolves "model". */
HL_API hl_status hl_plan_parse(const char *text, size_t len, const char *path, hl_plan *p,
                               hl_diag *d);
/* The same with limits (NULL: the defaults): max_plan_bytes bounds the file, max_plan_runs
 * the runs it expands to; exceeding one is HL_ERR_LIMIT naming the option that raises it. */
HL_API hl_status hl_plan_read_with_limits(const char *path, const hl_limits *lim, hl_plan *p,
                                          hl_diag *d);
HL_API hl_status hl_plan_parse_with_limits(const char *text, size_t len, const char *path,
                                           const hl_limits *lim, hl_plan *p, hl_diag *d);
HL_API void hl_plan_free(hl_plan *p);

/* Sensitivity analysis (batch_sens.c; docs/batch.md "Sensitivity").
 *
 * Sobol indices from Saltelli sampling (Saltelli et al., Comput. Phys. Commun. 181, 2010):
 * the unit-cube points are two independent uniform samples A and B (N x k; per point, A's
 * k coordinates then B's, drawn in that order), then for each parameter i the N points
 * AB_i (A with coordinate i from B): N (k + 2) rows, in the order A, B, AB_1 ... AB_k. */
HL_API double *hl_sens_sobol_points(size_t k, size_t n, uint64_t seed);
/* From y over those rows (NaN: a failed run), the first-order indices S_i = E[f(B) (f(AB_i)
 * - f(A))] / V (Saltelli 2010) and the total ones ST_i = E[(f(A) - f(AB_i))^2] / (2 V)
 * (Jansen 1999), V the variance of f over A and B. 0 when y has a NaN or V = 0 (S, ST
 * NaN). */
HL_API int hl_sens_sobol(size_t k, size_t n, const double *y, double *s1, double *st);
/* Morris elementary effects (Morris, Technometrics 33, 1991; mu* of Campolongo, Cariboni
 * and Saltelli, Environ. Model. Softw. 22, 2007): r trajectories on a grid of p levels
 * (p even), step D = p / (2 (p - 1)); each trajectory is a base point of levels drawn
 * uniformly, then k moves, one per parameter in a random order, by +D where the
 * coordinate is below 1/2, else by -D: r (k + 1) rows. */
HL_API double *hl_sens_morris_points(size_t k, size_t r, int p, uint64_t seed);
/* Per parameter, over the r effects EE = (y(after) - y(before)) / (coordinate change)
 * (in units of y per whole range): mu (mean), mu* (mean of |EE|), sigma (standard
 * deviation, n - 1). 0 when y has a NaN. */
HL_API int hl_sens_morris(size_t k, size_t r, const double *u, const double *y, double *mu,
                          double *mustar, double *sigma);


HL_API const char *hl_metric_stat_name(hl_metric_stat s);

/* The metric of one logged series: t and v hold n samples (t in s, v in the variable's SI
 * unit). NaN when it is undefined: no samples, no finite sample, a threshold never crossed.
 * time_to interpolates linearly between the two samples around the first crossing: rising
 * is the first pair of consecutive finite samples a, b with a < threshold <= b, falling the
 * first with a > threshold >= b; a series that starts beyond the threshold has not crossed
 * it until it comes back and crosses. */
HL_API double hl_metric_compute(const hl_plan_metric *m, const double *t, const double *v,
                                size_t n);

/* The deterministic generator of sampled sweeps (SplitMix64, Steele, Lea & Flood,
 * "Fast splittable pseudorandom number generators", OOPSLA 2014): exposed for tests. */
typedef struct hl_plan_rng {
    uint64_t state;
} hl_plan_rng;
HL_API void hl_plan_rng_seed(hl_plan_rng *r, uint64_t seed);
HL_API uint64_t hl_plan_rng_next(hl_plan_rng *r);
/* Uniform in [0, 1), 53 random bits. */
HL_API double hl_plan_rng_uniform(hl_plan_rng *r);

#endif
