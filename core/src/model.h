/* hoplite — the compiled model: instances, systems, variable tables, results buffers and
 * run state (model.c creates and destroys it; compile.c and its stages fill it; run.c
 * steps it). Private to core/src; the public side is hoplite/model.h.
 *
 * Who calls whom inside core/src (no circle; the services memory.c, status.c, map.c,
 * units.c, expr.c, registry.c, node.c and comp_api.c are called from everywhere):
 *   model.c   -> compile.c (hl_compile, hl_compile_free), run.c (hl_run_start,
 *                hl_model_finish), threads.c (hl_pool_create), def.c (hl_def_system_free)
 *   compile.c -> its stages: layout.c, params.c, nodes.c, order.c, logs.c; step.c
 *                (hl_subsystem_type, hl_sys_init, hl_step_lists, hl_finish_inited)
 *   nodes.c   -> params.c (hl_params_eval, for start values)
 *   logs.c    -> nodes.c (hl_el_name)
 *   run.c     -> step.c, finite.c, threads.c (hl_pool_step, hl_pool_destroy)
 *   threads.c -> step.c (hl_run_list, hl_latch_step), finite.c
 *   step.c, finite.c, def.c, the stages -> none of the above but as listed.
 */
#ifndef HOPLITE_MODEL_IMPL_H
#define HOPLITE_MODEL_IMPL_H

#include <pthread.h>
#include <stddef.h>

#include <hoplite/hoplite.h>

#include "map.h"
#include "memory.h"

/* The most variables a node of any domain has (hoplite/node.h: mechanic and rotational
 * nodes have 6); a component's start values are stored HL_MAX_VARS per slot. */
enum { HL_MAX_VARS = 6 };

/* Log samples held sample-major before they are copied into the variable-major results
 * (model.log_rows): one 32 x 32 tile of the copy, so both sides of it stay in cache. */
enum { HL_LOG_RING = 32 };

typedef struct hl_sys hl_sys;
struct hl_scope; /* a system's parameters (params.c) */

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
    /* the SI unit its any-dimension (HL_UNIT_ANY) parameters were given in ("m" for
     * y = "20 mm"), NULL when none had a dimension; par_mixed: they disagreed */
    const char *par_unit;
    int par_mixed;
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
    int pressure;      /* a hydraulic node's pressure p (the run-time pressure watch) */
} hl_var_entry;

typedef struct hl_param_entry {
    char *name;
    double value;
    const char *unit;
    char *unit_owned;
    const char *text;
} hl_param_entry;

typedef struct hl_pool hl_pool;

/* A component whose states the run watches (hl_type.watch; physcheck.c). */
typedef struct hl_watch_entry {
    hl_comp *comp;
    int warned; /* warned once already */
} hl_watch_entry;

/* The pressure watch: every hydraulic node's pressure, once, and the model's pressure
 * settings (HL_PAR_PRESSURE_SETTING), read at each logged sample. */
typedef struct hl_pwatch_node {
    const double *p;  /* the node's pressure, Pa */
    const char *name; /* the first variable naming it, "pump.P2.p" */
    size_t writer;    /* the component that writes it (m->comps), or SIZE_MAX */
    int warned;
} hl_pwatch_node;
typedef struct hl_pwatch_set {
    const double *value; /* the setting, Pa (follows its signal when one is connected) */
    const hl_comp *comp;
    const char *param;
} hl_pwatch_set;

struct hl_model {
    const hl_registry *reg;
    hl_diag *diag;
    char *name;
    char *source;
    struct hl_inputs *inputs; /* the files it was made from (inputs.c) */
    char *confine;   /* hl_model_confine: data files only within this folder tree, or NULL */
    hl_sim_settings set;
    hl_def_system *root;
    hl_def_log *logs;
    size_t nlogs, caplogs;
    hl_def_plugin *plugins;
    size_t nplugins, capplugins;
    hl_def_display *displays;
    size_t ndisplays, capdisplays;
    hl_map defnames; /* "<system ptr>/<name>" of every definition item, for duplicates */

    /* compiled */
    int compiled;
    hl_run_opts opts;
    hl_strpool names;      /* every compiled name: components, system paths, variables and
                              parameters (freed together) */
    hl_comp **comps;       /* every component instance, subsystem items included */
    char *arena;           /* the compacted instances (layout.c), or NULL */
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
    const char **log_display; /* [nlog] display unit by the <display> rules (into displays),
                                 or NULL */
    double *log_time;      /* [nslots], then log_values in the same buffer (hl_buffer_alloc,
                              log_bytes bytes) */
    double *log_values;    /* [nlog * nslots], variable-major: what the results API returns */
    size_t log_bytes;
    double *log_rows;      /* [HL_LOG_RING * nlog], sample-major: sample k is row
                              k % HL_LOG_RING, what a log sample writes (one contiguous row,
                              not nlog scattered cache lines); copied into log_values every
                              HL_LOG_RING samples and at the end of every hl_model_step */
    size_t nslots, nsampled; /* samples of the whole run, samples logged so far */
    size_t ntransposed;    /* samples already copied into log_values (or to the sink) */
    /* sample k is taken at the step nearest to log_t0 + k * log_every (s), never two at
     * one step (run.c, sample_step); next_sample is the step of sample nsampled */
    double log_t0, log_every;
    long next_sample;
    /* streaming to opts.sink (hl_results_sink): log_time is a ring of HL_LOG_RING times
     * like log_rows, log_values is NULL, and the rows go to the sink instead */
    int streaming;
    size_t sink_failures;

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
    hl_watch_entry *watch; /* the components with a watch, run at logged samples */
    size_t nwatch;
    hl_pwatch_node *pw_nodes; /* the pressure watch (none without a pressure setting) */
    size_t npw_nodes;
    hl_pwatch_set *pw_sets;
    size_t npw_sets;
    double pw_max;               /* the highest setting seen so far, Pa */
    const hl_pwatch_set *pw_top; /* the setting that gave it */
};

void hl_inputs_free(struct hl_inputs *in);

/* physcheck.c: the step against each component's declared largest step (warnings), and
 * the run-time watch of states leaving their range at logged samples. */
void hl_model_check_steps(hl_model *m);
hl_status hl_model_watch_init(hl_model *m);
void hl_model_pwatch_free(hl_model *m);
void hl_model_watch(hl_model *m);

#endif
