/* hoplite component tests — a small fixture for building models in C.
 *
 *   fx f;
 *   if (fx_open(&f, "name")) return 1;
 *   hl_def_comp *src = fx_add(&f, "hydraulic.pressure_source", "src");
 *   fx_set(&f, src, "p", "100 bar");  fx_con(&f, "src.P1", "orif.P1");
 *   fx_sim(&f, 0.0, 0.1, 1e-4, 101);  ENSURE_OK(fx_run(&f), f.d);
 *   const double *q = fx_var(&f, "orif.P2.q");   fx_close(&f);
 *
 * Builder calls record the first failure in f.st (and the diag list); fx_run() returns it
 * before initialising, so a test checks once. fx_var() returns NULL for an unknown name.
 */
#ifndef HOPLITE_TEST_FIXTURE_H
#define HOPLITE_TEST_FIXTURE_H

#include <stdio.h>

#include <hoplite/hoplite.h>

#include <hoplite/library.h>
#include "testkit.h"

typedef struct fx {
    hl_diag *d;
    hl_registry *r;
    hl_model *m;
    hl_status st; /* first builder failure */
} fx;

static inline void fx_close(fx *f)
{
    hl_model_destroy(f->m);
    hl_registry_destroy(f->r);
    hl_diag_destroy(f->d);
    f->m = NULL;
    f->r = NULL;
    f->d = NULL;
}

/* 0 on success; on failure prints the diag list and returns 1 (f is closed). */
static inline int fx_open(fx *f, const char *name)
{
    f->st = HL_OK;
    f->r = NULL;
    f->m = NULL;
    f->d = hl_diag_create();
    if (!f->d)
        return 1;
    f->r = hl_registry_create(f->d);
    if (f->r && hl_library_register(f->r, f->d) == HL_OK)
        f->m = hl_model_create(f->r, name, f->d);
    if (!f->m) {
        tk_print_diag(f->d);
        fx_close(f);
        return 1;
    }
    return 0;
}

static inline void fx_note(fx *f, hl_status s)
{
    if (f->st == HL_OK && s != HL_OK)
        f->st = s;
}

/* Adds a component; the pointer stays valid for the model's life. NULL on failure. */
static inline hl_def_comp *fx_add(fx *f, const char *type, const char *name)
{
    hl_def_comp *c = NULL;
    fx_note(f, hl_def_add_component(f->m, hl_model_root(f->m), type, name, hl_where_none(), &c));
    return c;
}

static inline void fx_set(fx *f, hl_def_comp *c, const char *par, const char *value)
{
    if (!c) {
        fx_note(f, HL_ERR_UNKNOWN_NAME);
        return;
    }
    fx_note(f, hl_def_set_param(f->m, c, par, value, hl_where_none()));
}

static inline void fx_start(fx *f, hl_def_comp *c, const char *port, const char *var,
                            const char *value)
{
    if (!c) {
        fx_note(f, HL_ERR_UNKNOWN_NAME);
        return;
    }
    fx_note(f, hl_def_set_start(f->m, c, port, var, value, hl_where_none()));
}

/* Name-based variants: fx_addn() returns the name, fx_setn()/fx_startn() look it up. */
static inline const char *fx_addn(fx *f, const char *type, const char *name)
{
    fx_add(f, type, name);
    return name;
}

static inline hl_def_comp *fx_find(fx *f, const char *comp)
{
    hl_def_comp *c = hl_def_find(hl_model_root(f->m), comp);
    if (!c)
        fprintf(stderr, "no component '%s' in the definition\n", comp);
    return c;
}

static inline void fx_setn(fx *f, const char *comp, const char *par, const char *value)
{
    fx_set(f, fx_find(f, comp), par, value);
}

static inline void fx_startn(fx *f, const char *comp, const char *port, const char *var,
                             const char *value)
{
    fx_start(f, fx_find(f, comp), port, var, value);
}

static inline void fx_con(fx *f, const char *from, const char *to)
{
    fx_note(f, hl_def_add_connect(f->m, hl_model_root(f->m), from, to, hl_where_none()));
}

static inline void fx_log(fx *f, const char *var)
{
    fx_note(f, hl_def_add_log(f->m, var, hl_where_none()));
}

static inline void fx_sim(fx *f, double start, double stop, double step, long samples)
{
    hl_sim_settings *s = hl_model_settings(f->m);
    s->start = start;
    s->stop = stop;
    s->step = step;
    s->samples = samples;
}

/* Initialise (one thread) and run to stop. */
static inline hl_status fx_run(fx *f)
{
    if (f->st != HL_OK)
        return f->st;
    hl_run_opts o = hl_run_opts_default();
    o.threads = 1;
    hl_status s = hl_model_init(f->m, &o);
    if (s != HL_OK)
        return s;
    return hl_model_run(f->m);
}

/* Logged values of a variable by full name (hl_results_nsamples() of them), or NULL. */
static inline const double *fx_var(const fx *f, const char *name)
{
    long i = hl_results_find(f->m, name);
    if (i < 0) {
        fprintf(stderr, "no logged variable '%s'\n", name);
        return NULL;
    }
    return hl_results_values(f->m, (size_t)i);
}

static inline size_t fx_n(const fx *f)
{
    return hl_results_nsamples(f->m);
}

static inline const double *fx_time(const fx *f)
{
    return hl_results_time(f->m);
}

/* Least-squares slope of y over t for samples with t in [t0, t1]. */
static inline double fx_slope(const fx *f, const double *y, double t0, double t1)
{
    const double *t = fx_time(f);
    size_t n = fx_n(f);
    double st = 0.0, sy = 0.0, stt = 0.0, sty = 0.0, k = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (t[i] < t0 || t[i] > t1)
            continue;
        st += t[i];
        sy += y[i];
        stt += t[i] * t[i];
        sty += t[i] * y[i];
        k += 1.0;
    }
    return (k * sty - st * sy) / (k * stt - st * st);
}

/* A type's table check: name, kind, ports and parameters as listed (comma-separated, in
 * order), units given for every parameter and known to the registry, default within range,
 * summary and equations present. Prints what differs; 0 when all agree. */
static inline int fx_check_type(const hl_registry *r, const char *name, hl_kind kind,
                                const char *ports, const char *params)
{
    const hl_type *t = hl_registry_find(r, name);
    if (!t) {
        fprintf(stderr, "type %s not registered\n", name);
        return 1;
    }
    int bad = 0;
    if (t->kind != kind) {
        fprintf(stderr, "%s: kind %d, expected %d\n", name, (int)t->kind, (int)kind);
        bad = 1;
    }
    if (!t->summary || !*t->summary || !t->equations || !*t->equations) {
        fprintf(stderr, "%s: summary or equations missing\n", name);
        bad = 1;
    }
    char list[256] = "";
    size_t k = 0;
    for (int i = 0; i < t->nports && k < sizeof list; i++)
        k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", i ? "," : "", t->ports[i].name);
    if (strcmp(list, ports) != 0) {
        fprintf(stderr, "%s: ports '%s', expected '%s'\n", name, list, ports);
        bad = 1;
    }
    k = 0;
    list[0] = '\0';
    for (int i = 0; i < t->nparams && k < sizeof list; i++) {
        const hl_param_def *p = &t->params[i];
        k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", i ? "," : "", p->name);
        if (!p->unit || !p->summary || !*p->summary) {
            fprintf(stderr, "%s.%s: unit or summary missing\n", name, p->name);
            bad = 1;
        } else if (p->flags & HL_PAR_TEXT) {
            continue; /* no unit, no numeric default */
        } else if (*p->unit && strcmp(p->unit, HL_UNIT_ANY) != 0 &&
                   hl_registry_units_compatible(r, p->unit, p->unit) != 1) {
            fprintf(stderr, "%s.%s: unit '%s' unknown\n", name, p->name, p->unit);
            bad = 1;
        }
        if (!(p->def >= p->min && p->def <= p->max)) {
            fprintf(stderr, "%s.%s: default %g outside [%g, %g]\n", name, p->name, p->def,
                    p->min, p->max);
            bad = 1;
        }
    }
    if (strcmp(list, params) != 0) {
        fprintf(stderr, "%s: parameters '%s', expected '%s'\n", name, list, params);
        bad = 1;
    }
    return bad;
}

#endif
