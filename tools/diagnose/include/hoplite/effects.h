/* hoplite diagnose — the effects catalogue (docs/effects.md is its prose form).
 *
 * Each entry names a physical effect that a model may be missing, the component types it
 * applies to, the netlist change that adds it (parameters of the component set from the
 * effect's parameters theta, fixed settings, and components inserted and connected beside
 * it), the parameters with their fitting ranges, and the residual signature it predicts.
 * Candidates are (effect, component) pairs found by walking the model's definition tree:
 * no per-model lists.
 */
#ifndef HOPLITE_DIAGNOSE_EFFECTS_H
#define HOPLITE_DIAGNOSE_EFFECTS_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/hoplite.h>

/* The operating regime where an effect's residual concentrates. */
typedef enum hl_signature {
    HL_SIG_VALVE_CLOSED,   /* bias while the valve signal is zero */
    HL_SIG_PRESSURE_DIFF,  /* grows with the pressure difference across the component */
    HL_SIG_FLOW_ABS,       /* correlates with |flow| (or |velocity|) */
    HL_SIG_VELOCITY_SIGN,  /* a step with the sign of the velocity */
    HL_SIG_STROKE_END,     /* near the ends of the stroke */
    HL_SIG_EDGE_ASYM,      /* differs between rising and falling command edges */
    HL_SIG_DRIFT,          /* slow drift over the run */
    HL_SIG_TRANSIENT,      /* in fast transients (stiffness, resonance) */
    HL_SIG_COUNT
} hl_signature;

enum { HL_EFFECT_MAXPAR = 2, HL_EFFECT_MAXSET = 4, HL_EFFECT_MAXNEW = 5,
       HL_EFFECT_MAXCONN = 8, HL_EFFECT_MAXTYPES = 4 };

/* A parameter of an effect. Fitting is done in u in [0, 1]: theta = lo + u*(hi - lo), or
 * lo*(hi/lo)^u when log. The nominal value is that of the component parameter named by the
 * effect's first `set`. When rel, lo and hi are factors of it (accumulator precharge). When
 * extend, the range (and the test range) is of the value the change leaves, a positive
 * nominal subtracted from every end (and, for log, the logarithm taken of theta + nominal):
 * a change of the model's value (an `add` value) that removes an overlap the model already
 * has before it opens the edge (valve leakage: +0.1 mm overlap to -0.02 mm underlap is
 * theta = -0.12 mm). */
typedef struct hl_effect_param {
    const char *name;       /* "x_p" */
    const char *unit;       /* SI unit */
    const char *show_unit;  /* unit of the summary line ("mm"); NULL = SI */
    double lo, hi;          /* fitting range */
    int log, rel;
    double synth_lo, synth_hi; /* range `hoplite synth` draws from (same convention) */
    const char *summary;
    int extend;
} hl_effect_param;

/* A parameter value the effect writes: component parameter `param` (of the candidate's
 * component, or of an inserted one) = factor * theta[theta], or the fixed text when theta
 * is -1. When add, the component's own value plus factor * theta[theta] (a change relative
 * to the model: written as a number when the model's value is a quantity, else as
 * "(value) + (change)"). */
typedef struct hl_effect_value {
    const char *param;
    int theta;
    double factor;
    const char *text;
    int add;
} hl_effect_value;

/* A component the effect inserts, named "<component>_<suffix>" in the component's system. */
typedef struct hl_effect_new {
    const char *type;
    const char *suffix;
    hl_effect_value values[3];
} hl_effect_new;

typedef struct hl_effect {
    const char *id;       /* "valve_leakage" */
    const char *title;    /* "valve leakage P->A/B (negative overlap)" */
    const char *physics;  /* one paragraph */
    const char *types[HL_EFFECT_MAXTYPES]; /* component types it applies to (NULL-ended) */
    hl_effect_param par[HL_EFFECT_MAXPAR];
    int npar;
    hl_effect_value set[HL_EFFECT_MAXSET];   /* on the candidate's component */
    hl_effect_new ins[HL_EFFECT_MAXNEW];     /* inserted components */
    /* connections: "$C.PORT" is the candidate's component, "$suffix.PORT" an inserted one */
    const char *conn[HL_EFFECT_MAXCONN][2];
    hl_signature sig;
    const char *signature; /* one line, as docs/effects.md says it */
} hl_effect;

/* The catalogue: hl_effects_count() entries. */
HL_API size_t hl_effects_count(void);
HL_API const hl_effect *hl_effect_at(size_t i);
HL_API const hl_effect *hl_effect_find(const char *id);
HL_API const char *hl_signature_name(hl_signature s);

/* Whether the effect applies to a component of type t (the type is listed and has every
 * parameter and port the effect writes). */
HL_API int hl_effect_applies(const hl_effect *e, const hl_type *t);

/* The fitting range of parameter j (*lo, *hi, SI) for a component whose nominal value (the
 * SI value of the first `set` parameter) is `nominal`; and the range `hoplite synth` draws
 * from. */
HL_API void hl_effect_range(const hl_effect *e, int j, double nominal, double *lo, double *hi);
/* The shift of an extend parameter's range: the nominal when positive, else 0. */
HL_API double hl_effect_shift(const hl_effect *e, int j, double nominal);
HL_API void hl_effect_synth_range(const hl_effect *e, int j, double nominal, double *lo,
                                  double *hi);
/* theta of parameter j from u in [0, 1] (nominal: the component parameter's SI value, used
 * for rel and extend ranges), and back. */
HL_API double hl_effect_theta(const hl_effect *e, int j, double u, double nominal);
HL_API double hl_effect_u(const hl_effect *e, int j, double theta, double nominal);

/* Find a component of the definition tree by full name ("sub.valve"); NULL if none. *sys
 * receives the system holding it. */
HL_API hl_def_comp *hl_def_find_full(hl_model *m, const char *full, hl_def_system **sys);

/* Apply the effect to component `comp` (full name) of model m with parameters theta:
 * writes parameters and inserts components through the definition tree (hl_def_*), so
 * the netlist writer writes the change. */
HL_API hl_status hl_effect_apply(hl_model *m, const hl_effect *e, const char *comp,
                                 const double *theta, hl_diag *d);

#endif
