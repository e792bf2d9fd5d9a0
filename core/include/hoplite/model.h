/* hoplite — models: definition, construction, initialise, run, results.
 *
 * A model has two layers:
 *   - the DEFINITION: a tree of systems (the model, its subsystems) holding components,
 *     parameters, start values, ports, connections and log requests as the netlist wrote
 *     them (strings, with their file:line). Readers build it with the hl_def_* functions;
 *     the netlist writer walks it; overrides (--set) patch it. It is plain data, readable
 *     through the structs below.
 *   - the COMPILED model: made by hl_model_init() from the definition. Parameters are
 *     evaluated (units, expressions), nodes made and checked (one C and one Q port per power
 *     node), signal blocks sorted, buffers sized. hl_model_run() then steps it.
 * Ownership: hl_model_create() -> hl_model_destroy() frees everything, definition and
 * compiled state; strings passed in are copied. The registry and the diag list must outlive
 * the model.
 */
#ifndef HOPLITE_MODEL_H
#define HOPLITE_MODEL_H

#include <stddef.h>

#include "api.h"

#include "component.h"
#include "registry.h"
#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- definition tree ---- */
/* Every string in the tree is malloc'd and owned by the model (free()d by destroy); a
 * reader may set the plain fields it documents (sub->source, sub->step) directly. */

/* Source location of a definition item. file is the netlist that wrote it (owned). */
typedef struct hl_loc {
    char *file;
    int line;
} hl_loc;

typedef struct hl_def_param {
    char *name;  /* parameter name ("x_pa"), or a subsystem parameter's name */
    char *value; /* as written: "-0.05 mm", "p_sys", "pi*d^2/4" */
    hl_loc loc;
} hl_def_param;

typedef struct hl_def_start {
    char *port;  /* "P1" */
    char *var;   /* "p" */
    char *value; /* as written, "1 bar" */
    hl_loc loc;
} hl_def_start;

typedef struct hl_def_system hl_def_system;

/* A component, or a subsystem (type == NULL, sub != NULL), in load order. */
typedef struct hl_def_comp {
    char *type;          /* "hydraulic.volume"; NULL for a subsystem */
    char *name;          /* local name, unique within its system */
    hl_def_param *params; /* <param> values set on this element */
    size_t nparams;
    hl_def_start *starts;
    size_t nstarts;
    int has_xy;
    double x, y;         /* layout hints */
    int rotate;          /* drawing: degrees clockwise, 0, 90, 180 or 270 (netlist rotate=) */
    int flip;            /* drawing: 0, 'h' mirrored left-right or 'v' top-bottom, before
                            the rotation (netlist flip=) */
    hl_def_system *sub;  /* the subsystem, when this item is one */
    hl_loc loc;
    hl_def_system *owner; /* the system this item is in */
} hl_def_comp;

typedef struct hl_def_connect {
    char *from, *to; /* "comp.port" or, inside a subsystem, a bare boundary port name */
    hl_loc loc;
} hl_def_connect;

typedef struct hl_def_port {
    char *name; /* boundary port of a subsystem */
    int has_xy;
    double x, y;
    hl_loc loc;
} hl_def_port;

struct hl_def_system {
    char *name;            /* model name, or the subsystem's local name */
    char *file_ref;        /* subsystem read from this file (as written), NULL when inline */
    char *source;          /* file this system's content came from, NULL if built in code */
    double step;           /* 0: inherit the parent's step; else must divide it */
    hl_def_param *params;  /* <parameters>: name = value, evaluated in order of need */
    size_t nparams;
    hl_def_comp **comps;   /* items in load order; each separately allocated, so a pointer
                              returned by hl_def_add_* stays valid for the model's life */
    size_t ncomps;
    hl_def_connect *connects;
    size_t nconnects;
    hl_def_port *ports;
    size_t nports;
    hl_loc loc;
    int edited; /* changed through the hl_def_* calls since it was read from file_ref (the
                   reader clears it): the netlist writer then writes the content inline */
};

typedef struct hl_def_log {
    char *var; /* full variable name */
    hl_loc loc;
} hl_def_log;

/* A display unit (docs/netlist.md, <display>): variables whose full name is `var`, or whose
 * last dotted part is `var` ("p", "x", "out"), are shown in `unit` by run's summary and by
 * plot, and written with it to the JSON results ("display_unit"). Values stay SI. */
typedef struct hl_def_display {
    char *var;  /* a full variable name or a last part */
    char *unit; /* a unit string of the model's unit system (UDUNITS-2) */
    hl_loc loc;
} hl_def_display;

typedef struct hl_def_plugin {
    char *path; /* resolved by the reader: relative to the current directory, or absolute;
                   open it as it is */
    hl_loc loc;
} hl_def_plugin;

/* Simulation settings. samples = number of log points (first and last included). */
typedef struct hl_sim_settings {
    double start, stop, step; /* s */
    long samples;
    double log_start;         /* s; log from here (default: start) */
    int has_log_start;
} hl_sim_settings;

typedef struct hl_model hl_model;

/* Create an empty model named `name`; messages go to d (owned by the caller). */
HL_API hl_model *hl_model_create(const hl_registry *reg, const char *name, hl_diag *d);
HL_API void hl_model_destroy(hl_model *m);

HL_API const hl_registry *hl_model_registry(const hl_model *m);
HL_API hl_diag *hl_model_diag(const hl_model *m);
HL_API const char *hl_model_name(const hl_model *m);
/* The root system of the definition (the model itself). */
HL_API hl_def_system *hl_model_root(hl_model *m);
HL_API const hl_def_system *hl_model_root_c(const hl_model *m);

/* Settings (definition level, also written back). Defaults: 0..1 s, step 1e-3, 1024. */
HL_API hl_sim_settings *hl_model_settings(hl_model *m);
HL_API const hl_sim_settings *hl_model_settings_c(const hl_model *m);
/* Source file of the model (for messages and relative paths), may be NULL. */
HL_API void hl_model_set_source(hl_model *m, const char *file);
HL_API const char *hl_model_source(const hl_model *m);
/* Confine the data files the model's components read (a file a parameter names:
 * signal.table, signal.lookup) to the folder tree `root` (absolute, links resolved:
 * hl_path_real_folder of the model file); NULL: anywhere (the default). Copied; readers
 * given an hl_trust without allow_paths set it (docs/robustness.md, "Trust"). */
HL_API hl_status hl_model_confine(hl_model *m, const char *root);
/* The folder tree data files are confined to, or NULL. */
HL_API const char *hl_model_confined_to(const hl_model *m);

/* Input files: what the model was made from (the netlist or Hopsan model, its subsystem
 * files, the tables its components read, the plug-ins it loaded), recorded by whoever
 * reads them, so that no output replaces one (hl_results_write refuses such a path). A
 * file is known by device and inode: another name of it, or a link to it, is the same.
 * `what` says what it is for messages ("subsystem file", "table", "plug-in"). A path
 * that names no file is not recorded. HL_ERR_NOMEM is the only failure. */
HL_API hl_status hl_model_add_input(hl_model *m, const char *path, const char *what);
HL_API size_t hl_model_ninputs(const hl_model *m);
/* Input i's path as read (and what it is, when what is not NULL), or NULL. */
HL_API const char *hl_model_input(const hl_model *m, size_t i, const char **what);
/* The index of the input that `path` names (the same file), or -1. */
HL_API long hl_model_find_input(const hl_model *m, const char *path);

/* Building. Each call checks what it can at once (names, known types, duplicate names,
 * known parameters and ports) and records a message with `loc` on failure. */
HL_API hl_status hl_def_add_param(hl_model *m, hl_def_system *s, const char *name,
                                  const char *value, hl_where loc);
HL_API hl_status hl_def_add_component(hl_model *m, hl_def_system *s, const char *type,
                                      const char *name, hl_where loc, hl_def_comp **out);
/* Adds a subsystem item (type NULL) with an empty system; *out is the item, (*out)->sub the
 * system to fill (a reader sets sub->source, sub->step and fills it). */
HL_API hl_status hl_def_add_subsystem(hl_model *m, hl_def_system *parent, const char *name,
                                      const char *file_ref, hl_where loc, hl_def_comp **out);
/* Set a parameter on a component (the name is checked against the type at once), or a
 * parameter override on a subsystem item (checked at init, when the subsystem's parameters
 * are known). Setting the same name twice replaces the value. */
HL_API hl_status hl_def_set_param(hl_model *m, hl_def_comp *c, const char *name, const char *value,
                                  hl_where loc);
HL_API hl_status hl_def_set_start(hl_model *m, hl_def_comp *c, const char *port, const char *var,
                                  const char *value, hl_where loc);
HL_API void hl_def_set_xy(hl_def_comp *c, double x, double y);
/* How the item is drawn: rotate 0/90/180/270 degrees clockwise, flip 0/'h'/'v' (mirrored
 * before the rotation). HL_ERR_RANGE (nothing changed) for any other value. */
HL_API hl_status hl_def_set_orient(hl_def_comp *c, int rotate, int flip);
HL_API hl_status hl_def_add_port(hl_model *m, hl_def_system *s, const char *name, hl_where loc,
                                 hl_def_port **out);
/* Connections and log requests are checked at init (names resolve then); their loc is what
 * the messages point at. */
HL_API hl_status hl_def_add_connect(hl_model *m, hl_def_system *s, const char *from, const char *to,
                                hl_where loc);
HL_API hl_status hl_def_add_log(hl_model *m, const char *var, hl_where loc);
HL_API hl_status hl_def_add_plugin(hl_model *m, const char *path, hl_where loc);
/* A display unit rule; checked at init against the model's variables (a name that matches
 * none, or a unit of another dimension, is an error at loc). */
HL_API hl_status hl_def_add_display(hl_model *m, const char *var, const char *unit,
                                    hl_where loc);
HL_API size_t hl_model_ndisplaydefs(const hl_model *m);
HL_API const hl_def_display *hl_model_displaydef(const hl_model *m, size_t i);
/* Which rule of KEY=UNIT kind names variable `name`: 2 when key is the full name, 1 when it
 * is the name's last dotted part, 0 when neither. One rule for the netlist's <display>,
 * run's --unit and plot: a full name wins over a last part, and of two rules of one kind
 * the later wins. keylen: the key's length (it may be the front of "KEY=UNIT"). */
HL_API int hl_display_key_match(const char *key, size_t keylen, const char *name);

HL_API size_t hl_model_nlogdefs(const hl_model *m);
HL_API const hl_def_log *hl_model_logdef(const hl_model *m, size_t i);
HL_API size_t hl_model_nplugins(const hl_model *m);
HL_API const hl_def_plugin *hl_model_plugin(const hl_model *m, size_t i);
/* Replace the log list (the CLI's --log). */
HL_API void hl_model_clear_logs(hl_model *m);

/* The item of a system by local name, or NULL. */
HL_API hl_def_comp *hl_def_find(const hl_def_system *s, const char *name);

/* Override a parameter by full name: "valve.x_pa", "p_sys", "load.m_load",
 * "load.cyl.A_1". `loc` says where the override came from ("--set", a batch plan).
 * Unknown names are errors (with a suggestion). */
HL_API hl_status hl_model_override(hl_model *m, const char *fullname, const char *value,
                                   hl_where loc);
/* Parse "NAME=VALUE" and apply it with hl_model_override. */
HL_API hl_status hl_model_override_arg(hl_model *m, const char *arg, hl_where loc);

/* --------------------------------------------------------------- init and running ---- */

/* A consumer of logged samples as the run makes them (hl_run_opts.sink): with one, the
 * results buffers hold the kernel's ring of 32 rows instead of the whole run, so a run of
 * any length logs in flat memory. The kernel hands the ring's rows when it is full and at
 * the end of every hl_model_step (in one or two runs where the ring wraps) to block():
 * samples first .. first + n - 1 of the run (0-based), their
 * times t[k] (s) and values rows[k * nvars + i] (sample-major, SI, the variables in the
 * order of hl_results_name). The sink does its own I/O; the kernel does none. block()
 * returns 0, or nonzero after a failure of its own, which the kernel counts in
 * hl_results_sink_failures (the run goes on: stop it through the job layer). */
typedef struct hl_results_sink {
    int (*block)(void *ctx, const hl_model *m, size_t first, size_t n, const double *t,
                 const double *rows);
    void *ctx;
    size_t block_samples; /* not used by the kernel, which hands blocks of at most its
                             ring of 32 rows; for the sink's own gathering */
    int only_if_needed;   /* nonzero: stream only when the whole run's buffers would pass
                             max_log_bytes; else buffer as without a sink (the sink is
                             not called; hl_results_streamed says which) */
} hl_results_sink;

typedef struct hl_run_opts {
    int threads;       /* requested threads (1 = serial). The kernel may use fewer for a
                          small model, and says so in a message; 0 = the number of cores */
    int exact_threads; /* nonzero: use exactly `threads`, even for small models (tests) */
    size_t max_log_bytes; /* results buffer limit; 0 = default (1 GiB) */
    int check_every;   /* NaN/Inf check of the node values. 0 (the default): after every
                          step whose arithmetic raised an IEEE invalid, divide-by-zero or
                          overflow flag (and after every step once one has), before each
                          logged sample, and at least every 32 steps; N > 0: the same, at
                          least every N steps; 1 scans after every step
                          (docs/robustness.md, "Numerical faults") */
    const hl_results_sink *sink; /* NULL: the whole run in memory; else see above (the
                                    sink must outlive the run) */
    int no_init;       /* nonzero: build the model (variables, units, logs) without calling
                          any component's init; it cannot be run. For a caller that needs
                          the variables before it lets components' code run, in a worker
                          process (the batch's plan check) */
} hl_run_opts;

HL_API hl_run_opts hl_run_opts_default(void);

/* Compile the definition: evaluate parameters, build and check nodes, sort, size the
 * buffers, apply start values, and initialise S, C, Q. On failure every problem found is in
 * the diag list and the model stays a definition (init may be called again after fixes). */
HL_API hl_status hl_model_init(hl_model *m, const hl_run_opts *opts);

/* Check only: everything hl_model_init checks, without keeping the compiled model. */
HL_API hl_status hl_model_check(hl_model *m);
/* The same with the options a run would use (opts->max_log_bytes: whether the results
 * buffers fit); NULL: hl_run_opts_default(). */
HL_API hl_status hl_model_check_opts(hl_model *m, const hl_run_opts *opts);

/* Run from the current time to stop. Returns HL_OK, or the failure (the samples logged up to
 * it are kept and hl_model_complete() is 0). */
HL_API hl_status hl_model_run(hl_model *m);
/* Run n steps (or fewer at stop); for tests and benchmarks. */
HL_API hl_status hl_model_step(hl_model *m, long n);
/* Call finish() of every component and stop worker threads (also done by destroy). */
HL_API void hl_model_finish(hl_model *m);

/* ------------------------------------------------------------------------ results ---- */

HL_API long hl_model_steps_total(const hl_model *m);  /* steps of the whole run */
HL_API long hl_model_steps_done(const hl_model *m);
HL_API double hl_model_time(const hl_model *m);       /* current time, s */
HL_API int hl_model_threads_used(const hl_model *m);
HL_API int hl_model_complete(const hl_model *m);      /* 1 after a run to stop without failure */
HL_API double hl_model_wall_seconds(const hl_model *m);
/* Compiled components, subsystems' included. */
HL_API size_t hl_model_ncomponents(const hl_model *m);

HL_API size_t hl_results_nsamples(const hl_model *m);  /* samples logged so far */
HL_API size_t hl_results_nslots(const hl_model *m);
/* Whether the run streams its samples to a sink (hl_results_sink): then
 * hl_results_nsamples counts every sample logged, but hl_results_time and
 * hl_results_values hold none (NULL) and the samples are the sink's. */
HL_API int hl_results_streamed(const hl_model *m);
/* Blocks the sink reported failing (0 when none or no sink). */
HL_API size_t hl_results_sink_failures(const hl_model *m);    /* samples the run will log */
HL_API const double *hl_results_time(const hl_model *m);
HL_API size_t hl_results_nvars(const hl_model *m);
HL_API const char *hl_results_name(const hl_model *m, size_t i); /* full name "valve.PA.p" */
HL_API const char *hl_results_unit(const hl_model *m, size_t i); /* SI unit, "" for none */
/* The display unit of logged variable i by the model's <display> rules, or NULL (SI). */
HL_API const char *hl_results_display_unit(const hl_model *m, size_t i);
HL_API const double *hl_results_values(const hl_model *m, size_t i); /* nsamples values */
/* Index of a logged variable by full name, or -1. */
HL_API long hl_results_find(const hl_model *m, const char *name);

/* Evaluated parameters of the compiled model, by full name ("valve.x_pa"), SI. */
HL_API size_t hl_model_nparams(const hl_model *m);
HL_API const char *hl_model_param_name(const hl_model *m, size_t i);
HL_API double hl_model_param_value(const hl_model *m, size_t i);
HL_API const char *hl_model_param_unit(const hl_model *m, size_t i);
HL_API const char *hl_model_param_text(const hl_model *m, size_t i); /* text params, else NULL */

/* Every variable that can be logged, by full name (after init): for --log checks and docs. */
HL_API size_t hl_model_nvariables(const hl_model *m);
HL_API const char *hl_model_variable_name(const hl_model *m, size_t i);

/* A hash of all logged results (FNV-1a over the bytes of time and values): for
 * determinism checks. */
HL_API unsigned long long hl_results_hash(const hl_model *m);

#ifdef __cplusplus
}
#endif
#endif
