/* hoplite — the component contract.
 *
 * A component type is a `static const hl_type` table plus three functions. The same table
 * drives the netlist checks, `hoplite components TYPE`, the docs and the conformance test.
 * Built-in types and plug-in types use exactly this header and nothing else.
 *
 * Life of an instance (all owned by the kernel):
 *   1. the kernel allocates the instance, zeroes `state` (type->state_size bytes), evaluates
 *      the parameters into `par` (SI units), resolves every port to node pointers;
 *   2. it writes start values into the nodes, then calls init() for S, then C, then Q
 *      components (TLM_NOTES, "Initialise"); init may read start values with hl_start();
 *   3. every step it calls step(c, t) in the group order S -> C -> Q, with t the time at the
 *      end of the step (t = t_prev + dt);
 *   4. finish(), if given, is called once after the run (or after a failed one).
 * step() must not allocate, print, or touch anything outside its own ports and state:
 * components of one group run in parallel on several threads.
 */
#ifndef HOPLITE_COMPONENT_H
#define HOPLITE_COMPONENT_H

#include <stddef.h>

#include "api.h"

#include "node.h"
#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hl_kind {
    HL_KIND_S = 0, /* signal blocks and sensors: run first, in dependency order */
    HL_KIND_C = 1, /* capacitive: write c and Zc at their power ports */
    HL_KIND_Q = 2  /* resistive: read c, Zc, write flow and intensity at their power ports */
} hl_kind;

typedef enum hl_dir {
    HL_DIR_POWER = 0, /* hydraulic, mechanic or rotational port */
    HL_DIR_IN = 1,    /* signal input */
    HL_DIR_OUT = 2    /* signal output (also a logged "output variable": comp.out) */
} hl_dir;

enum hl_port_flags {
    /* A power port (or signal input) that may stay unconnected. An unconnected optional
     * port gets a private node holding its start values; hl_port_n() returns 0 for it. */
    HL_PORT_OPTIONAL = 1u << 0,
    /* A power port that takes any number of connections; each gets its own sub-port and
     * node (a multi-port volume). Needs at least one connection unless OPTIONAL. */
    HL_PORT_MULTI = 1u << 1,
    /* A power port that only reads its node (sensors). It does not count as the node's C
     * or Q port and may join any node; S components' power ports must have this flag. */
    HL_PORT_READ = 1u << 2,
    /* A signal input whose value does not reach an output in the same step (unit delay):
     * it adds no ordering edge, so it breaks an algebraic loop. The block runs before all
     * other S blocks and therefore reads its input's value from the previous step. */
    HL_PORT_NO_FEEDTHROUGH = 1u << 3,
    /* With HL_PORT_MULTI: a port with one connection is named and ordered as a single port
     * ("tank.P1.p", not "tank.P1[1].p"); with several they are "tank.P1[k]" as at every
     * multi-port. A type whose port was single (a tank, a pressure source) takes any number
     * of connections without renaming the variables of the models that connect it once. */
    HL_PORT_PLAIN_ONE = 1u << 4
};

/* The pressure watch's factor over the highest HL_PAR_PRESSURE_SETTING. A relief valve
 * limits the pressure where it sits; elsewhere a load's inertia or a line's reflected wave
 * legitimately rises above it: up to 2.2 times in the shared Hopsan validation models
 * (position-servo's chambers; a line's reflection doubles a pressure step), so 2 would warn
 * on sound circuits. Five times is beyond what these reach. */
#define HL_PRESSURE_WATCH_FACTOR 5.0

typedef struct hl_port_def {
    const char *name;    /* "P1", "PA", "in", "out", ... */
    hl_domain domain;
    hl_dir dir;
    unsigned flags;      /* hl_port_flags */
    const char *unit;    /* signal ports: SI unit of the value, "" dimensionless; else NULL */
    const char *summary; /* one line */
} hl_port_def;

enum hl_param_flags {
    /* The parameter is also a signal input port of the same name: when that port is
     * connected, *c->pin[i] follows the signal every step, else it is the parameter value
     * (Hopsan's "input variable"). Read such parameters through pin[], not par[]. */
    HL_PAR_INPUT = 1u << 0,
    /* A text parameter (file name, column name): no unit, no expression; read it with
     * hl_text(). par[i] is NaN. */
    HL_PAR_TEXT = 1u << 1,
    /* An integer-valued parameter (a count, a flag 0/1): must evaluate to a whole number. */
    HL_PAR_INTEGER = 1u << 2,
    /* An absolute pressure (Pa) the component caps: a relief valve's cracking pressure.
     * The kernel's run-time watch warns, once per node, for a hydraulic node pressure above
     * HL_PRESSURE_WATCH_FACTOR times the highest such setting in the model (docs/checks.md).
     * Not a pressure source's: sources stand for tanks at 1 bar as often as for supplies,
     * and pumps and loads rise far above them in sound circuits. */
    HL_PAR_PRESSURE_SETTING = 1u << 3
};

/* The unit of a parameter that takes any dimension ("100 bar" -> 1e7, "20 mm" -> 0.02). */
#define HL_UNIT_ANY "*"

typedef struct hl_param_def {
    const char *name;    /* "V", "beta_e", "x_pa" */
    const char *unit;    /* SI unit in UDUNITS-2 syntax ("m^3", "Pa", "m^3/rev"); "" if none;
                            HL_UNIT_ANY for a value of any dimension (a signal level), which
                            is converted to SI whatever unit it is given in */
    double def;          /* default, SI */
    double min, max;     /* allowed range, inclusive, SI; use -HUGE_VAL / HUGE_VAL for none */
    unsigned flags;      /* hl_param_flags */
    const char *summary; /* one line */
    const char *def_text; /* default of a HL_PAR_TEXT parameter, else NULL */
} hl_param_def;

/* A start value a type sets for one of its ports, replacing the domain default. */
typedef struct hl_start_def {
    const char *port;
    const char *var;
    double value; /* SI */
} hl_start_def;

typedef struct hl_comp hl_comp;

/* The largest step a component's dynamics can take (docs/checks.md): a type derives it
 * from its parameters and, for a pair with its neighbours, from what the components at its
 * ports wrote in init() (the C components' Zc, the Q components' equivalent mass me). */
typedef struct hl_step_limit {
    double max_step;  /* s: the step should be at most this */
    double time;      /* s: the time constant, period or wave time it comes from */
    const char *what; /* what `time` is and the rule, e.g. "the mass-load period 2*pi*sqrt(m/k),
                         10 steps per period"; static text */
} hl_step_limit;

typedef hl_status (*hl_init_fn)(hl_comp *c);
typedef hl_status (*hl_step_fn)(hl_comp *c, double t);
typedef void (*hl_finish_fn)(hl_comp *c);
/* Called by the kernel's check after every init() (the nodes hold every component's start
 * values and Zc): fill *lim and return 1 when the component limits the step, else 0. Must
 * not write anything. */
typedef int (*hl_max_step_fn)(const hl_comp *c, hl_step_limit *lim);
/* Called at every logged sample (not every step): 1 when a state has left its physical
 * range (a piston beyond its stroke), with a one-line message in msg naming the variable,
 * its value and the range; the kernel warns once per component. Must not write anything. */
typedef int (*hl_watch_fn)(const hl_comp *c, char *msg, size_t n);

typedef struct hl_type {
    const char *name;    /* "domain.snake_case", unique in a registry */
    hl_kind kind;
    const char *summary; /* one line */
    const hl_port_def *ports;
    int nports;
    const hl_param_def *params;
    int nparams;
    const hl_start_def *starts; /* optional, nstarts rows */
    int nstarts;
    size_t state_size;   /* bytes of per-instance state, zeroed before init */
    hl_init_fn init;     /* required */
    hl_step_fn step;     /* required */
    hl_finish_fn finish; /* optional */
    const char *equations; /* optional: the equations and their source, for docs/components */
    hl_max_step_fn max_step; /* optional: the largest step the component can take */
    hl_watch_fn watch;       /* optional: the run-time check of its states' range */
} hl_type;

/* Count of a static array, for the nports / nparams fields. */
#define HL_COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

/* A component instance as the type's functions see it. The kernel owns every field;
 * components read them and write only through node pointers, state and the helpers below.
 * The fields are public so that the hot path needs no function calls. */
struct hl_comp {
    const hl_type *type;
    const char *name;     /* full name, "load.cyl" */
    double dt;            /* time step of the system this component runs in, s */
    double *par;          /* [nparams] parameter values, SI, evaluated at initialise */
    const double **pin;   /* [nparams] live value of each parameter: &par[i], or the
                             connected signal node for HL_PAR_INPUT parameters */
    double **node;        /* node pointers, one per (sub)port, see hl_port() */
    const int *port_first; /* [nports + ninputs] index into node[] of the port's first node */
    const int *port_count; /* [nports + ninputs] connections of the port (0 if unconnected) */
    void *state;          /* type->state_size bytes */
    const char *const *text; /* [nparams] values of HL_PAR_TEXT parameters, else NULL */
    struct hl_comp_priv *priv; /* kernel-private: messages, start values, source location */
    double *const *port_node; /* [nports + ninputs] node of each port's first connection,
                                 node[port_first[p]], one load fewer on the hot path */
};

/* Node variables of port `port` (index into type->ports), first or only connection. */
static inline double *hl_port(const hl_comp *c, int port)
{
    return c->port_node[port];
}
/* Node variables of connection k (0-based) of a multi-port. */
static inline double *hl_port_k(const hl_comp *c, int port, int k)
{
    return c->node[c->port_first[port] + k];
}
/* Number of connections of a port: 0 (unconnected optional), 1, or n for a multi-port. */
static inline int hl_port_n(const hl_comp *c, int port)
{
    return c->port_count[port];
}
/* Current value of a signal input port, or of an unconnected one's start value. */
static inline double hl_in(const hl_comp *c, int port)
{
    return c->port_node[port][HL_SIG_VALUE];
}
/* Write a signal output port. */
static inline void hl_out(hl_comp *c, int port, double v)
{
    c->port_node[port][HL_SIG_VALUE] = v;
}
/* Live value of parameter i (follows its signal input when connected). */
static inline double hl_pin(const hl_comp *c, int i)
{
    return *c->pin[i];
}

/* Whether parameter i follows a connected signal (an HL_PAR_INPUT parameter whose input
 * port is connected), i.e. may change from step to step. A step function may cache what it
 * derives from parameters that are not live (computed once in init). */
static inline int hl_pin_live(const hl_comp *c, int i)
{
    return c->pin[i] != &c->par[i];
}

/* Whether port `port` is connected (signal inputs included). */
static inline int hl_connected(const hl_comp *c, int port)
{
    return c->port_count[port] > 0;
}

/* Start value of variable `var` (HL_HYD_P, ...) of port `port`, connection k: the value
 * set in the netlist, else the type's hl_start_def, else the domain default. SI. */
HL_API double hl_start(const hl_comp *c, int port, int k, int var);

/* Time of the component's system: the start time during init(), the time of the step being
 * computed during step() (the same t that step() receives). s. */
HL_API double hl_time(const hl_comp *c);

/* Text value of a HL_PAR_TEXT parameter (never NULL; "" if unset). */
HL_API const char *hl_text(const hl_comp *c, int param);

/* The netlist file a relative path in a parameter is relative to (the file that defined
 * the component), or NULL when built without a file. */
HL_API const char *hl_comp_source_file(const hl_comp *c);

/* Record that the component reads the file `path` (a table): one of its model's input
 * files, which no output may replace (hl_model_add_input). `what`: "table", ... */
HL_API void hl_comp_input_file(hl_comp *c, const char *path, const char *what);

/* The data file a parameter names (`param`: its name, for messages; `file`: its text),
 * resolved against the folder of hl_comp_source_file (an absolute path stays as it is),
 * into *out (malloc'd, caller frees). When the model is confined (hl_model_confine) and the
 * file lies outside that folder tree, it is refused: HL_ERR_DENIED with a message naming
 * the component, the parameter and the path as written. Read the file with hl_file_read
 * (files.h), and quote none of its content in messages: a line and column, and what is
 * wrong there. Returns HL_OK, HL_ERR_DENIED or HL_ERR_NOMEM (each with its message). */
HL_API hl_status hl_comp_data_file(hl_comp *c, const char *param, const char *file, char **out);

/* Report a failure from init/step/finish: records a message naming the component, the
 * variable (may be NULL) and the time, and returns s. Thread-safe; may allocate (the
 * run stops after it, so the no-allocation rule of step() does not apply to it). */
HL_API hl_status hl_comp_fail(hl_comp *c, hl_status s, const char *variable, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* From init() only: declare that the component's outputs are constants, i.e. that step()
 * would write exactly what init() has just written, every step (it reads no node, no time,
 * no state that changes, and no live parameter: see hl_pin_live). The kernel then leaves
 * the component out of the step lists (a tank, a constant source). Results are the same
 * as stepping it, bit for bit, because nothing else writes those node variables. */
HL_API void hl_comp_set_constant(hl_comp *c);

/* Record a warning from init (not from step()). */
HL_API void hl_comp_warn(hl_comp *c, const char *variable, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The two rules of the step-size checks (docs/checks.md), for
 * max_step functions.
 * An oscillation of angular frequency omega (rad/s; a mass on a spring or on an oil
 * column, a second-order spool): dt <= sqrt(0.1)/omega, about 20 steps per period. It is
 * the bound of Hopsan's HydraulicCylinderC, which keeps each chamber volume at least
 * beta*dt^2*A^2/(0.1*me) so that the load mass me on that oil column stays stable. */
static inline int hl_step_limit_oscillation(hl_step_limit *lim, double omega, const char *what)
{
    if (!(omega > 0.0) || !(omega < 1e300))
        return 0;
    lim->time = 6.283185307179586 / omega; /* the period */
    lim->max_step = 0.31622776601683794 / omega;
    lim->what = what;
    return 1;
}
/* A first-order lag of time constant tau (s; a spool's lag, a low-pass filter, an orifice
 * charging a volume): dt <= tau. Its bilinear (Tustin) form rings for dt > 2*tau, and at
 * dt = tau its pole is 1/3 against exp(-1) = 0.37 of the exact lag. */
static inline int hl_step_limit_lag(hl_step_limit *lim, double tau, const char *what)
{
    if (!(tau > 0.0) || !(tau < 1e300))
        return 0;
    lim->time = tau;
    lim->max_step = tau;
    lim->what = what;
    return 1;
}

/* Index of a port / parameter by name in a type table, or -1. For init() code that wants
 * names rather than enum indices, and for the kernel. */
HL_API int hl_type_port_index(const hl_type *t, const char *name);
HL_API int hl_type_param_index(const hl_type *t, const char *name);

#ifdef __cplusplus
}
#endif
#endif
