/* hoplite — the registry of component types (registry.h). */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/plugin.h>
#include <hoplite/util.h>

#include "expr.h"
#include "memory.h"
#include "registry.h"
#include "units.h"

/* A plug-in's type as the registry gives it out: a copy of the plug-in's table whose
 * init, step and finish are the guards below, which note on the calling thread which
 * component of which plug-in runs, for the report of a fatal signal or an exit() inside it
 * (hl_plugin_running). Built-in types are given out as they are, so the step loop of a
 * model without plug-ins is what it was. */
typedef struct reg_guard {
    hl_type t;          /* first: a component's c->type points here */
    const hl_type *real; /* the plug-in's own table */
    const char *origin; /* the entry's origin (the plug-in's path) */
} reg_guard;

typedef struct {
    const hl_type *type; /* the guard's copy for a plug-in's type */
    char *origin;
    unsigned long seq; /* registration order (hl_registry_mark) */
    reg_guard *guard;  /* owned; NULL for a built-in type */
} reg_entry;

/* What the thread runs of a plug-in: written before and cleared after each call into one
 * (pointers only, so that a signal handler can read them). */
static _Thread_local struct {
    const char *component; /* NULL while the plug-in loads */
    const char *plugin;
    const char *phase;     /* NULL: not inside a plug-in */
} running;

const char *hl_plugin_running(const char **component, const char **plugin)
{
    if (component)
        *component = running.component;
    if (plugin)
        *plugin = running.plugin;
    return running.phase;
}

void hl_plugin_enter(const char *component, const char *plugin, const char *phase)
{
    running.component = component;
    running.plugin = plugin;
    running.phase = phase;
}

static hl_status guard_init(hl_comp *c)
{
    const reg_guard *g = (const reg_guard *)(const void *)c->type;
    hl_plugin_enter(c->name, g->origin, "init");
    hl_status s = g->real->init(c);
    hl_plugin_enter(NULL, NULL, NULL);
    return s;
}

static hl_status guard_step(hl_comp *c, double t)
{
    const reg_guard *g = (const reg_guard *)(const void *)c->type;
    hl_plugin_enter(c->name, g->origin, "step");
    hl_status s = g->real->step(c, t);
    hl_plugin_enter(NULL, NULL, NULL);
    return s;
}

static void guard_finish(hl_comp *c)
{
    const reg_guard *g = (const reg_guard *)(const void *)c->type;
    hl_plugin_enter(c->name, g->origin, "finish");
    g->real->finish(c);
    hl_plugin_enter(NULL, NULL, NULL);
}

/* A plug-in library kept open for the registry's life (plugin.c), and how to close it. */
typedef struct {
    void *handle;
    void (*close)(void *handle);
    char *path;
} reg_plugin;

struct hl_registry {
    reg_entry *e; /* sorted by name */
    size_t n, cap;
    unsigned long next_seq;
    reg_plugin *libs; /* in load order */
    size_t nlibs, caplibs;
    hl_units *units;
};

hl_registry *hl_registry_create(hl_diag *d)
{
    hl_registry *r = hl_calloc(1, sizeof *r);
    if (!r)
        return NULL;
    r->units = hl_units_create(d);
    if (!r->units) {
        free(r);
        return NULL;
    }
    return r;
}

void hl_registry_destroy(hl_registry *r)
{
    if (!r)
        return;
    for (size_t i = 0; i < r->n; i++) {
        free(r->e[i].origin);
        free(r->e[i].guard);
    }
    free(r->e);
    /* The type tables live in the libraries: close them only after dropping the tables,
     * last loaded first. */
    for (size_t i = r->nlibs; i-- > 0;) {
        r->libs[i].close(r->libs[i].handle);
        free(r->libs[i].path);
    }
    free(r->libs);
    hl_units_destroy(r->units);
    free(r);
}

unsigned long hl_registry_mark(const hl_registry *r)
{
    return r->next_seq;
}

void hl_registry_rollback(hl_registry *r, unsigned long mark)
{
    size_t k = 0;
    for (size_t i = 0; i < r->n; i++) {
        if (r->e[i].seq >= mark) {
            free(r->e[i].origin);
            free(r->e[i].guard);
        } else
            r->e[k++] = r->e[i];
    }
    r->n = k;
}

hl_status hl_registry_claim(hl_registry *r, unsigned long mark, const char *origin)
{
    for (size_t i = 0; i < r->n; i++) {
        reg_entry *e = &r->e[i];
        if (e->seq < mark)
            continue;
        if (strcmp(e->origin, origin) != 0) {
            char *o = hl_strdup(origin);
            if (!o)
                return HL_ERR_NOMEM;
            free(e->origin);
            e->origin = o;
        }
        if (!e->guard) {
            reg_guard *g = hl_malloc(sizeof *g);
            if (!g)
                return HL_ERR_NOMEM;
            g->t = *e->type;
            g->real = e->type;
            g->t.init = guard_init;
            g->t.step = guard_step;
            g->t.finish = e->type->finish ? guard_finish : NULL;
            e->guard = g;
            e->type = &g->t;
        }
        e->guard->origin = e->origin;
    }
    return HL_OK;
}

hl_status hl_registry_keep_plugin(hl_registry *r, void *handle, void (*close)(void *),
                                  const char *path)
{
    if (!hl_grow(&r->libs, &r->caplibs, r->nlibs, sizeof *r->libs))
        return HL_ERR_NOMEM;
    char *p = hl_strdup(path);
    if (!p)
        return HL_ERR_NOMEM;
    r->libs[r->nlibs].handle = handle;
    r->libs[r->nlibs].close = close;
    r->libs[r->nlibs].path = p;
    r->nlibs++;
    return HL_OK;
}

int hl_registry_has_plugin(const hl_registry *r, const void *handle)
{
    for (size_t i = 0; i < r->nlibs; i++)
        if (r->libs[i].handle == handle)
            return 1;
    return 0;
}

size_t hl_registry_nplugins(const hl_registry *r)
{
    return r->nlibs;
}

const char *hl_registry_plugin_path(const hl_registry *r, size_t i)
{
    return i < r->nlibs ? r->libs[i].path : NULL;
}

const hl_units *hl_registry_units(const hl_registry *r)
{
    return r->units;
}

static long find_pos(const hl_registry *r, const char *name, int *found)
{
    size_t lo = 0, hi = r->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        int c = strcmp(r->e[mid].type->name, name);
        if (c == 0) {
            *found = 1;
            return (long)mid;
        }
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    *found = 0;
    return (long)lo;
}

/* "domain.snake_case": lowercase letters, digits and '_', exactly one or more dots
 * separating non-empty parts, starting with a letter. */
static int valid_type_name(const char *s)
{
    if (!islower((unsigned char)*s))
        return 0;
    int dots = 0;
    for (const char *p = s; *p; p++) {
        if (*p == '.') {
            if (p[1] == '\0' || p[1] == '.' || !islower((unsigned char)p[1]))
                return 0;
            dots++;
        } else if (!(islower((unsigned char)*p) || isdigit((unsigned char)*p) || *p == '_')) {
            return 0;
        }
    }
    return dots >= 1;
}

static int valid_ident(const char *s)
{
    if (!s || !(isalpha((unsigned char)*s) || *s == '_'))
        return 0;
    for (const char *p = s; *p; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_'))
            return 0;
    return 1;
}

static hl_status check_table(const hl_registry *r, const hl_type *t, const char *origin,
                             hl_diag *d)
{
    hl_where w = hl_where_file(origin, 0);
    const char *nm = t->name ? t->name : "(unnamed)";
    w.component = nm;
    hl_status bad = HL_OK;
#define BAD(...) (bad = hl_diag_error(d, HL_ERR_TYPE_TABLE, w, __VA_ARGS__))
    if (!t->name || !valid_type_name(t->name))
        BAD("type name '%s' is not of the form domain.snake_case", nm);
    if ((unsigned)t->kind > HL_KIND_Q)
        BAD("invalid kind %d", (int)t->kind);
    if (!t->init || !t->step)
        BAD("type table lacks a required function (%s)", !t->init ? "init" : "step");
    if (!t->summary)
        BAD("type table lacks a summary");
    if (t->nports < 0 || t->nparams < 0 || t->nstarts < 0 || (t->nports && !t->ports) ||
        (t->nparams && !t->params) || (t->nstarts && !t->starts))
        BAD("port, parameter or start tables do not match their counts");
    if (bad != HL_OK)
        return bad;
    for (int i = 0; i < t->nports; i++) {
        const hl_port_def *p = &t->ports[i];
        if (!valid_ident(p->name)) {
            BAD("port %d has an invalid name", i);
            continue;
        }
        for (int j = 0; j < i; j++)
            if (strcmp(t->ports[j].name, p->name) == 0)
                BAD("duplicate port '%s'", p->name);
        if ((unsigned)p->domain >= HL_DOMAIN_COUNT)
            BAD("port '%s' has an invalid domain", p->name);
        else if ((p->domain == HL_DOMAIN_SIGNAL) != (p->dir != HL_DIR_POWER))
            BAD("port '%s': signal ports are in/out, power ports are HL_DIR_POWER", p->name);
        if (p->domain == HL_DOMAIN_SIGNAL && p->unit && !hl_units_valid(r->units, p->unit))
            BAD("port '%s' has an unknown unit '%s'", p->name, p->unit);
        if (p->domain != HL_DOMAIN_SIGNAL && t->kind == HL_KIND_S && !(p->flags & HL_PORT_READ))
            BAD("power port '%s' of an S component must have HL_PORT_READ", p->name);
        if ((p->flags & HL_PORT_READ) && t->kind != HL_KIND_S)
            BAD("port '%s': only S components have read-only power ports", p->name);
        if ((p->flags & HL_PORT_MULTI) && p->domain == HL_DOMAIN_SIGNAL)
            BAD("signal port '%s' cannot be a multi-port", p->name);
        if ((p->flags & HL_PORT_PLAIN_ONE) && !(p->flags & HL_PORT_MULTI))
            BAD("port '%s': HL_PORT_PLAIN_ONE is for multi-ports", p->name);
        if ((p->flags & HL_PORT_NO_FEEDTHROUGH) && p->dir != HL_DIR_IN)
            BAD("port '%s': HL_PORT_NO_FEEDTHROUGH is for signal inputs", p->name);
    }
    for (int i = 0; i < t->nparams; i++) {
        const hl_param_def *p = &t->params[i];
        if (!valid_ident(p->name)) {
            BAD("parameter %d has an invalid name", i);
            continue;
        }
        for (int j = 0; j < i; j++)
            if (strcmp(t->params[j].name, p->name) == 0)
                BAD("duplicate parameter '%s'", p->name);
        if ((p->flags & HL_PAR_INPUT) && hl_type_port_index(t, p->name) >= 0)
            BAD("input parameter '%s' has the name of a port", p->name);
        if (p->flags & HL_PAR_TEXT) {
            if (p->flags & (HL_PAR_INPUT | HL_PAR_INTEGER))
                BAD("text parameter '%s' cannot be an input or integer", p->name);
            continue;
        }
        if (!p->unit || !hl_units_valid(r->units, p->unit))
            BAD("parameter '%s' has an unknown unit '%s'", p->name, p->unit ? p->unit : "");
        if ((p->flags & HL_PAR_PRESSURE_SETTING) && (!p->unit || strcmp(p->unit, "Pa") != 0))
            BAD("pressure setting '%s' must have the unit Pa", p->name);
        if (!(p->min <= p->def && p->def <= p->max))
            BAD("default of parameter '%s' (%g) is outside its range [%g, %g]", p->name,
                p->def, p->min, p->max);
    }
    for (int i = 0; i < t->nstarts; i++) {
        int pi = hl_type_port_index(t, t->starts[i].port ? t->starts[i].port : "");
        if (pi < 0 || hl_domain_var_index(t->ports[pi].domain, t->starts[i].var) < 0)
            BAD("start value %d names an unknown port or variable", i);
    }
#undef BAD
    return bad;
}

hl_status hl_registry_add(hl_registry *r, const hl_type *t, const char *origin, hl_diag *d)
{
    if (!t)
        return hl_diag_error(d, HL_ERR_TYPE_TABLE, hl_where_file(origin, 0),
                             "NULL type table");
    hl_status s = check_table(r, t, origin, d);
    if (s != HL_OK)
        return s;
    int found;
    long pos = find_pos(r, t->name, &found);
    if (found) {
        hl_where w = hl_where_file(origin, 0);
        w.component = t->name;
        return hl_diag_error(d, HL_ERR_DUPLICATE, w,
                             "type '%s' is already registered (from %s)", t->name,
                             r->e[pos].origin);
    }
    if (!hl_grow(&r->e, &r->cap, r->n, sizeof *r->e))
        return HL_ERR_NOMEM;
    char *o = hl_strdup(origin ? origin : "built-in");
    if (!o)
        return HL_ERR_NOMEM;
    memmove(&r->e[pos + 1], &r->e[pos], (r->n - (size_t)pos) * sizeof *r->e);
    r->e[pos].type = t;
    r->e[pos].origin = o;
    r->e[pos].seq = r->next_seq++;
    r->e[pos].guard = NULL;
    r->n++;
    return HL_OK;
}

hl_status hl_registry_add_all(hl_registry *r, const hl_type *const *types, const char *origin,
                              hl_diag *d)
{
    for (size_t i = 0; types && types[i]; i++) {
        hl_status s = hl_registry_add(r, types[i], origin, d);
        if (s != HL_OK)
            return s;
    }
    return HL_OK;
}

const hl_type *hl_registry_find(const hl_registry *r, const char *name)
{
    int found;
    long pos = find_pos(r, name, &found);
    return found ? r->e[pos].type : NULL;
}

const char *hl_registry_origin(const hl_registry *r, const char *name)
{
    int found;
    long pos = find_pos(r, name, &found);
    return found ? r->e[pos].origin : NULL;
}

size_t hl_registry_count(const hl_registry *r)
{
    return r->n;
}

const hl_type *hl_registry_at(const hl_registry *r, size_t i)
{
    return i < r->n ? r->e[i].type : NULL;
}

const char *hl_suggest_among(const char *name, const char *const *names, size_t n)
{
    return hl_suggest(name, names, n, NULL);
}

const char *hl_registry_suggest(const hl_registry *r, const char *name)
{
    const char *best = NULL;
    size_t cap = hl_suggest_default(name, NULL), bd = cap + 1;
    for (size_t i = 0; i < r->n; i++) {
        const char *cand = r->e[i].type->name;
        size_t dd = hl_edit_distance(name, cand, cap);
        /* also compare against the part after the domain ("volume" vs "hydraulic.volume") */
        const char *dot = strchr(cand, '.');
        if (dot && !strchr(name, '.')) {
            size_t d2 = hl_edit_distance(name, dot + 1, cap);
            if (d2 < dd)
                dd = d2;
        }
        if (dd < bd) {
            bd = dd;
            best = cand;
        }
    }
    return best;
}

hl_status hl_registry_quantity(const hl_registry *r, const char *text, const char *si_unit,
                               double *out, hl_diag *d, hl_where w)
{
    hl_dim *dim = NULL;
    double v;
    hl_status s = hl_expr_eval(r->units, text, NULL, NULL, &v, &dim, d, w);
    if (s != HL_OK)
        return s;
    s = hl_units_from_si(r->units, dim, v, si_unit, out);
    if (s != HL_OK) {
        char got[128];
        hl_dim_format(r->units, dim, got, sizeof got);
        hl_diag_error(d, HL_ERR_UNIT, w, "'%s' has the unit %s, expected a quantity in '%s'",
                      text, got, si_unit && *si_unit ? si_unit : "1");
    }
    hl_dim_free(dim);
    return s;
}

hl_status hl_registry_convert(const hl_registry *r, double value, const char *from,
                              const char *to, double *out)
{
    double si;
    hl_dim *dim = NULL;
    hl_status s = hl_units_to_si(r->units, from, value, &si, &dim);
    if (s != HL_OK)
        return s;
    s = hl_units_from_si(r->units, dim, si, to, out);
    hl_dim_free(dim);
    return s;
}

int hl_registry_units_compatible(const hl_registry *r, const char *a, const char *b)
{
    hl_dim *da = NULL, *db = NULL;
    if (hl_units_parse(r->units, a, &da) != HL_OK)
        return -1;
    if (hl_units_parse(r->units, b, &db) != HL_OK) {
        hl_dim_free(da);
        return -1;
    }
    hl_dim *s = hl_dim_add(r->units, da, db);
    int ok = s != NULL;
    hl_dim_free(s);
    hl_dim_free(da);
    hl_dim_free(db);
    return ok;
}
