/* hoplite — kernel-private declarations. Nothing outside core/src includes this. */
#ifndef HOPLITE_INTERNAL_H
#define HOPLITE_INTERNAL_H

#include <fenv.h>
#include <pthread.h>
#if defined(__x86_64__) && defined(__SSE2__)
#include <xmmintrin.h>
#endif
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <hoplite/alloc.h>
#include <hoplite/hoplite.h>

#include "map.h"

/* ------------------------------------------------------------------ memory ------------ */
/* All kernel allocation goes through hoplite/alloc.h (hl_malloc ..., the fault-injection
 * hook); these two format into a new allocation the same way. */
char *hl_asprintf(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
char *hl_vasprintf(const char *fmt, va_list ap);

/* Grow *arr (element size es) so that it holds at least n+1 elements; 0 on failure. */
int hl_grow(void *arrp, size_t *cap, size_t n, size_t es);

hl_status hl_diag_addv_internal(hl_diag *d, hl_status s, hl_level lvl, hl_where w,
                                const char *fmt, va_list ap);

/* ------------------------------------------------------------------ units ------------- */
typedef struct hl_units hl_units;
hl_units *hl_units_create(hl_diag *d);
void hl_units_destroy(hl_units *u);
const hl_units *hl_registry_units(const hl_registry *r);
/* Whether the unit system has read its database yet (it does on first need). */
int hl_units_loaded(const hl_units *u);

/* A dimension: an SI-coherent udunits unit, or "wildcard" (a plain number: takes the
 * dimension its context wants). Owned by whoever holds it; free with hl_dim_free. */
typedef struct hl_dim hl_dim;
hl_dim *hl_dim_wild(void);
hl_dim *hl_dim_copy(const hl_units *u, const hl_dim *a);
void hl_dim_free(hl_dim *d);
int hl_dim_is_wild(const hl_dim *d);
/* Parse a unit string; *scale_to_si converts a value in it to its SI-coherent unit
 * (offset units such as degC handled through value conversion: use hl_units_to_si). */
hl_status hl_units_parse(const hl_units *u, const char *unit, hl_dim **dim);
/* value in `unit` -> SI value and its dimension. */
hl_status hl_units_to_si(const hl_units *u, const char *unit, double value, double *si,
                         hl_dim **dim);
/* Convert an SI value of dimension `dim` to the unit `declared` ("" dimensionless). Fails
 * (HL_ERR_UNIT) when the dimensions differ; a wildcard dim passes value unchanged. */
hl_status hl_units_from_si(const hl_units *u, const hl_dim *dim, double si,
                           const char *declared, double *out);
/* Arithmetic on dimensions (results newly allocated; NULL on mismatch for add). */
hl_dim *hl_dim_mul(const hl_units *u, const hl_dim *a, const hl_dim *b);
hl_dim *hl_dim_div(const hl_units *u, const hl_dim *a, const hl_dim *b);
hl_dim *hl_dim_pow(const hl_units *u, const hl_dim *a, int power);
hl_dim *hl_dim_root(const hl_units *u, const hl_dim *a, int root);
/* For + and -: the common dimension (wildcards adopt the other), NULL if incompatible. */
hl_dim *hl_dim_add(const hl_units *u, const hl_dim *a, const hl_dim *b);
/* Whether dimensionless (or wildcard). */
int hl_dim_is_one(const hl_units *u, const hl_dim *a);
/* Format a dimension for messages into buf. */
void hl_dim_format(const hl_units *u, const hl_dim *a, char *buf, size_t n);
int hl_units_valid(const hl_units *u, const char *unit);

/* ------------------------------------------------------------------ plug-ins ---------- */
/* The registry's side of the plug-in loader (plugin.c). Every entry carries the sequence
 * number of its registration, so that the loader can undo (rollback) or relabel (claim)
 * exactly what one plug-in's registration function added, whatever origin it passed. */
unsigned long hl_registry_mark(const hl_registry *r);
/* Remove every type registered since `mark`. */
void hl_registry_rollback(hl_registry *r, unsigned long mark);
/* Set the origin of every type registered since `mark` to `origin`. */
hl_status hl_registry_claim(hl_registry *r, unsigned long mark, const char *origin);
/* Keep an opened plug-in library (dlopen handle) until hl_registry_destroy, which closes it
 * after dropping the type tables; `path` is copied. */
hl_status hl_registry_keep_plugin(hl_registry *r, void *handle, const char *path);
/* Whether r already holds this dlopen handle (the same file, by whatever path). */
int hl_registry_has_plugin(const hl_registry *r, const void *handle);
/* dlclose() for registry.c (keeps <dlfcn.h> in plugin.c). */
void hl_plugin_close_handle(void *handle);

/* ------------------------------------------------------------------ expressions ------- */
/* Name lookup for expressions: returns HL_OK and sets *v and *dim (owned by the callee's
 * caller: the lookup returns a new dim), HL_ERR_UNKNOWN_NAME, or another error. */
typedef hl_status (*hl_expr_lookup)(void *ctx, const char *name, double *v, hl_dim **dim);

/* Evaluate "expr [unit]". *dim is a new dimension. The message (if any) goes to d at w. */
hl_status hl_expr_eval(const hl_units *u, const char *text, hl_expr_lookup lookup, void *ctx,
                       double *v, hl_dim **dim, hl_diag *d, hl_where w);

/* ------------------------------------------------------------------ model ------------- */
enum { HL_MAX_VARS = 6 };

typedef struct hl_sys hl_sys;

struct hl_comp_priv {
    hl_model *model;
    hl_sys *sys;          /* the system the component runs in */
    hl_sys *sub;          /* for a subsystem item: the system it runs */
    const hl_def_comp *def;
    double *start;        /* [nslots * HL_MAX_VARS] start values, SI */
    int nslots;
    int nports_all;       /* type->nports + input parameters */
    int *input_param;     /* [nports_all]: parameter index for a virtual input port, else -1 */
    hl_kind group;        /* the group it is stepped in (subsystems: from their boundary) */
    int sort_mark;
    int inited;           /* init() was called (so finish() is due) */
    int constant;         /* init() declared its outputs constant: not stepped */
    size_t index;         /* position in model->comps */
};

/* A compiled system: the model or one subsystem instance. */
struct hl_sys {
    size_t index;          /* position in model->systems (root 0) */
    hl_sys *parent;
    char *path;            /* full name prefix: "" for the root, "load." for a subsystem */
    const hl_def_system *def;
    hl_comp *self;         /* the subsystem item in the parent, NULL for the root */
    hl_comp **s, **c, **q; /* groups in run order */
    size_t ns, nc, nq;
    hl_comp **all;         /* the serial step: s, the latch item (if any latches), c, q */
    size_t nall;
    hl_comp latch_item;    /* runs the latches (hl_latch_step, state = this system) */
    hl_comp **items;       /* all direct items in load order */
    size_t nitems;
    double dt;
    long substeps;         /* steps per parent step (1 = same step) */
    double t;              /* the system's own time */
    /* signal latches: same-group signal edges read the previous step's value */
    double **latch_src_c, **latch_dst_c;
    size_t nlatch_c;
    double **latch_src_q, **latch_dst_q;
    size_t nlatch_q;
    /* parameters */
    struct hl_scope *scope;
};

typedef struct hl_var_entry {
    char *name;        /* full name */
    const char *unit;  /* SI unit string (static or owned by type tables) */
    double *ptr;
    int default_log;   /* logged when no <log> is given */
    size_t writer;     /* index of the component that writes it, or SIZE_MAX */
} hl_var_entry;

typedef struct hl_param_entry {
    char *name;
    double value;
    const char *unit;
    char *unit_owned;
    const char *text;
} hl_param_entry;

typedef struct hl_pool hl_pool;

typedef struct hl_worker hl_worker;

struct hl_model {
    const hl_registry *reg;
    hl_diag *diag;
    char *name;
    char *source;
    hl_sim_settings set;
    hl_def_system *root;
    hl_def_log *logs;
    size_t nlogs, caplogs;
    hl_def_plugin *plugins;
    size_t nplugins, capplugins;
    hl_map defnames; /* "<system ptr>/<name>" of every definition item, for duplicates */

    /* compiled */
    int compiled;
    hl_run_opts opts;
    hl_comp **comps;       /* every component instance, subsystem items included */
    char *arena;           /* the compacted instances (compile.c, compact()), or NULL */
    size_t ncomps, capcomps;
    hl_sys **systems;      /* every system, root first */
    size_t nsystems, capsystems;
    hl_sys *top;
    double *nodes;         /* all node variables */
    size_t nnodevals;
    hl_var_entry *vars;
    size_t nvars, capvars;
    hl_param_entry *params;
    size_t nparams, capparams;

    /* logging */
    size_t nlog;
    double **log_ptr;
    size_t *log_var;       /* index into vars */
    double *log_time;
    double *log_values;    /* [nlog * nslots], variable-major: what the results API returns */
    double *log_rows;      /* [nslots * nlog], sample-major: what a log sample writes (one
                              contiguous row, not nlog scattered cache lines) */
    size_t nslots, nsampled;
    size_t ntransposed;    /* rows already copied into log_values */
    long *sample_step;     /* step index at which sample k is taken */

    /* running */
    long nsteps, step_no;
    double t;
    int complete;
    int failed;
    double wall;
    int threads;
    hl_pool *pool;
    pthread_mutex_t fail_lock;
    int fail_lock_ok;
    int finished;
    int stepping; /* inside hl_model_step (messages carry the time) */
    int check_only; /* compiled by hl_model_check: the results buffers are checked against
                       the memory limit but not allocated */
    int scan_always; /* scan every node value after every step: check_every is 1, or the
                        components raised a floating-point exception flag (run.c) */
};

/* compile.c */
void hl_model_free_compiled(hl_model *m);
/* run.c */
hl_status hl_sys_step(hl_comp *self, double t);
/* Step of a system's latch item: copies the latched signals (state: the hl_sys). */
hl_status hl_latch_step(hl_comp *self, double t);
hl_status hl_model_check_finite(hl_model *m);
/* threads.c */
hl_status hl_pool_create(hl_model *m, int nthreads, hl_pool **out);
void hl_pool_destroy(hl_pool *p);
/* Run the C group then the Q group of the top system on the pool; returns the first
 * failing status. With check set, each thread also checks its share of the node values
 * and *nonfinite says whether any was NaN or infinite. *fpflag says whether the
 * arithmetic of any thread raised one of HL_FE_NONFINITE (each thread clears its own). */
hl_status hl_pool_step(hl_pool *p, double t, int check, int *nonfinite, int *fpflag);
/* Whether n node values are all finite (run.c). */
int hl_nodes_finite(const double *v, size_t n);

/* The IEEE exception flags that arithmetic raises when it makes a NaN or an infinity out
 * of finite operands (0/0, Inf-Inf, sqrt(-1): invalid; x/0: divide-by-zero; a result too
 * large: overflow). A value can only become non-finite without one of them by being
 * copied from something already non-finite. Where <fenv.h> lacks them, every test says
 * "raised", which makes the kernel scan the nodes after every step. Flags are per thread. */
#if defined(FE_INVALID) && defined(FE_DIVBYZERO) && defined(FE_OVERFLOW)
#define HL_FE_NONFINITE (FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW)
#else
#define HL_FE_NONFINITE 0
#endif

/* Whether this thread's arithmetic raised one of HL_FE_NONFINITE since the flags were last
 * cleared; clears them if so (clearing costs more than testing, so only then).
 * On x86-64 double arithmetic is SSE2, whose flags are in MXCSR (invalid bit 0,
 * divide-by-zero bit 2, overflow bit 3): one inline read of it per step instead of
 * fetestexcept(), a library call that also reads the x87 status word. Only long double
 * arithmetic uses the x87 unit; a NaN it makes is still found by the periodic scan. */
static inline int hl_fp_take_flags(void)
{
#if HL_FE_NONFINITE
#if defined(__x86_64__) && defined(__SSE2__)
    if (!(_mm_getcsr() & 0x0du))
        return 0;
#else
    if (!fetestexcept(HL_FE_NONFINITE))
        return 0;
#endif
    feclearexcept(HL_FE_NONFINITE);
#endif
    return 1;
}
/* def.c */
void hl_def_system_free(hl_def_system *s);
/* Copy w.file and w.line into l; 0 when the file name could not be copied. */
int hl_loc_set(hl_loc *l, hl_where w);
/* units in a scope: see compile.c */

#endif
