/* hoplite — compiling a model definition: instances, parameters, nodes, sorting, logs.
 *
 * Stages of hl_model_init (each reports every problem it finds before the next starts):
 *   1. instantiate: one hl_comp per component, one hl_sys per (sub)system, full names;
 *   2. parameters: system parameters (with subsystem overrides), component parameters and
 *      start values, evaluated with units and expressions (expr.c, units.c);
 *   3. connections: a union-find over port endpoints; each connect statement is checked as
 *      it joins two groups (domain, at most one C, one Q and one signal writer per node);
 *   4. nodes: one node per group, C/Q pairing and unconnected-port checks, subsystem kinds
 *      (all power boundary ports C -> C, all Q -> Q, none -> S, mixed is an error);
 *   5. groups: S, C, Q lists per system; S sorted (stable, load order; leftovers are an
 *      algebraic loop, named); same-group signal edges get latches;
 *   6. variables and logs; buffers sized; start values into nodes; init S, C, Q; the
 *      components that declared constant outputs leave the step lists.
 */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

hl_where hl_loc_where(const hl_loc *l);
const char *hl_suggest_among(const char *name, const char *const *names, size_t n);

/* ------------------------------------------------------------ subsystem pseudo-type ---- */

static hl_status sub_init(hl_comp *c);

static const hl_type subsystem_type = {
    .name = "core.subsystem",
    .kind = HL_KIND_S,
    .summary = "a subsystem running its own S -> C -> Q inside its parent's group",
    .init = sub_init,
    .step = hl_sys_step,
};

/* The latches of a system as an item of its serial step list, between S and C. */
static const hl_type latch_type = {
    .name = "core.latches",
    .kind = HL_KIND_S,
    .summary = "copies the signals latched between groups",
    .step = hl_latch_step,
};

/* ------------------------------------------------------------------ scopes ------------- */

enum { P_NEW, P_BUSY, P_DONE, P_FAILED };

typedef struct scope_entry {
    const char *name;
    const char *value;
    const hl_loc *loc;
    struct hl_scope *eval_in; /* scope the value's expression is evaluated in */
    int state;
    double v;
    hl_dim *dim;
} scope_entry;

typedef struct hl_scope {
    struct hl_scope *parent;
    hl_sys *sys;
    scope_entry *e;
    size_t n;
} hl_scope;

typedef struct compile_ctx {
    hl_model *m;
    const hl_units *u;
    hl_status first; /* first error status */
    /* stack of parameters being evaluated, for cycle messages */
    const char *stack[64];
    int depth;
} compile_ctx;

typedef struct lookup_ctx {
    compile_ctx *cc;
    hl_scope *scope;
} lookup_ctx;

static hl_status note(compile_ctx *cc, hl_status s)
{
    if (s != HL_OK && cc->first == HL_OK)
        cc->first = s;
    return s;
}

static hl_status eval_entry(compile_ctx *cc, hl_scope *sc, scope_entry *e);

static hl_status scope_lookup(void *ctx, const char *name, double *v, hl_dim **dim)
{
    lookup_ctx *lc = ctx;
    for (hl_scope *sc = lc->scope; sc; sc = sc->parent) {
        for (size_t i = 0; i < sc->n; i++) {
            scope_entry *e = &sc->e[i];
            if (strcmp(e->name, name) != 0)
                continue;
            hl_status s = eval_entry(lc->cc, sc, e);
            if (s != HL_OK)
                return s;
            *v = e->v;
            *dim = hl_dim_copy(lc->cc->u, e->dim);
            return *dim ? HL_OK : HL_ERR_NOMEM;
        }
    }
    return HL_ERR_UNKNOWN_NAME;
}

static hl_status eval_entry(compile_ctx *cc, hl_scope *sc, scope_entry *e)
{
    if (e->state == P_DONE)
        return HL_OK;
    if (e->state == P_FAILED)
        return HL_ERR_EXPR;
    hl_where w = hl_loc_where(e->loc);
    w.variable = e->name;
    if (e->state == P_BUSY) {
        char chain[512] = "";
        size_t k = 0;
        int startk = 0;
        for (int i = 0; i < cc->depth; i++)
            if (strcmp(cc->stack[i], e->name) == 0)
                startk = i;
        for (int i = startk; i < cc->depth && k < sizeof chain; i++)
            k += (size_t)snprintf(chain + k, sizeof chain - k, "%s -> ", cc->stack[i]);
        if (k < sizeof chain)
            snprintf(chain + k, sizeof chain - k, "%s", e->name);
        e->state = P_FAILED;
        return note(cc, hl_diag_error(cc->m->diag, HL_ERR_EXPR, w,
                                      "parameter cycle: %s", chain));
    }
    if (cc->depth >= (int)(sizeof cc->stack / sizeof cc->stack[0])) {
        e->state = P_FAILED;
        return note(cc, hl_diag_error(cc->m->diag, HL_ERR_LIMIT, w,
                                      "parameters refer to each other too deeply"));
    }
    e->state = P_BUSY;
    cc->stack[cc->depth++] = e->name;
    lookup_ctx lc = {cc, e->eval_in ? e->eval_in : sc};
    hl_status s = hl_expr_eval(cc->u, e->value, scope_lookup, &lc, &e->v, &e->dim,
                               cc->m->diag, w);
    cc->depth--;
    if (s != HL_OK) {
        /* the failing state is set before returning so that callers up the stack stop */
        if (e->state == P_BUSY)
            e->state = P_FAILED;
        return note(cc, s);
    }
    e->state = P_DONE;
    return HL_OK;
}

static void scope_free(hl_scope *sc)
{
    if (!sc)
        return;
    for (size_t i = 0; i < sc->n; i++)
        hl_dim_free(sc->e[i].dim);
    free(sc->e);
    free(sc);
}

/* ------------------------------------------------------------------ instantiate -------- */

static hl_sys *sys_new(hl_model *m, hl_sys *parent, const hl_def_system *def, const char *path)
{
    hl_sys *s = hl_calloc(1, sizeof *s);
    if (!s)
        return NULL;
    if (!hl_grow(&m->systems, &m->capsystems, m->nsystems, sizeof *m->systems)) {
        free(s);
        return NULL;
    }
    s->index = m->nsystems;
    m->systems[m->nsystems++] = s;
    s->parent = parent;
    s->def = def;
    s->path = hl_strdup(path);
    s->substeps = 1;
    return s->path ? s : NULL;
}

static hl_status instantiate(compile_ctx *cc, hl_sys *sys)
{
    hl_model *m = cc->m;
    const hl_def_system *def = sys->def;
    /* items array sized once: hl_grow with a throwaway capacity would realloc each time */
    sys->items = hl_calloc(def->ncomps ? def->ncomps : 1, sizeof *sys->items);
    if (!sys->items)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < def->ncomps; i++) {
        const hl_def_comp *dc = def->comps[i];
        const hl_type *t = dc->sub ? &subsystem_type : hl_registry_find(m->reg, dc->type);
        if (!t) {
            hl_where w = hl_loc_where(&dc->loc);
            w.component = dc->name;
            note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_TYPE, w,
                                   "unknown component type '%s'", dc->type));
            continue;
        }
        hl_comp *c = hl_calloc(1, sizeof *c);
        struct hl_comp_priv *p = hl_calloc(1, sizeof *p);
        if (!c || !p || !hl_grow(&m->comps, &m->capcomps, m->ncomps, sizeof *m->comps)) {
            free(c);
            free(p);
            return note(cc, HL_ERR_NOMEM);
        }
        c->type = t;
        c->priv = p;
        c->name = hl_asprintf("%s%s", sys->path, dc->name);
        if (!c->name) {
            free(c);
            free(p);
            return note(cc, HL_ERR_NOMEM);
        }
        p->model = m;
        p->sys = sys;
        p->def = dc;
        p->index = m->ncomps;
        m->comps[m->ncomps++] = c;
        sys->items[sys->nitems++] = c;
        if (dc->sub) {
            char *path = hl_asprintf("%s%s.", sys->path, dc->name);
            if (!path)
                return note(cc, HL_ERR_NOMEM);
            hl_sys *sub = sys_new(m, sys, dc->sub, path);
            free(path);
            if (!sub)
                return note(cc, HL_ERR_NOMEM);
            sub->self = c;
            p->sub = sub;
            c->state = sub;
            hl_status s = instantiate(cc, sub);
            if (s == HL_ERR_NOMEM)
                return s;
        }
    }
    return HL_OK;
}

/* ------------------------------------------------------------------ parameters --------- */

static hl_status make_scope(compile_ctx *cc, hl_sys *sys)
{
    const hl_def_system *def = sys->def;
    hl_scope *sc = hl_calloc(1, sizeof *sc);
    if (!sc)
        return HL_ERR_NOMEM;
    sc->sys = sys;
    sc->parent = sys->parent ? sys->parent->scope : NULL;
    sc->e = hl_calloc(def->nparams ? def->nparams : 1, sizeof *sc->e);
    if (!sc->e) {
        free(sc);
        return HL_ERR_NOMEM;
    }
    sc->n = def->nparams;
    for (size_t i = 0; i < def->nparams; i++) {
        sc->e[i].name = def->params[i].name;
        sc->e[i].value = def->params[i].value;
        sc->e[i].loc = &def->params[i].loc;
    }
    sys->scope = sc;
    /* overrides set on the subsystem item, evaluated in the parent's scope */
    if (sys->self) {
        const hl_def_comp *item = sys->self->priv->def;
        for (size_t k = 0; k < item->nparams; k++) {
            const hl_def_param *ov = &item->params[k];
            size_t i;
            for (i = 0; i < sc->n; i++)
                if (strcmp(sc->e[i].name, ov->name) == 0)
                    break;
            if (i == sc->n) {
                hl_where w = hl_loc_where(&ov->loc);
                w.component = sys->self->name;
                w.variable = ov->name;
                note(cc, hl_diag_error(cc->m->diag, HL_ERR_UNKNOWN_NAME, w,
                                       "subsystem '%s' has no parameter '%s'",
                                       sys->self->name, ov->name));
                continue;
            }
            sc->e[i].value = ov->value;
            sc->e[i].loc = &ov->loc;
            sc->e[i].eval_in = sc->parent;
        }
    }
    return HL_OK;
}

static hl_status add_param_entry(hl_model *m, char *name, double v, const char *unit,
                                 const char *text)
{
    if (!hl_grow(&m->params, &m->capparams, m->nparams, sizeof *m->params)) {
        free(name);
        return HL_ERR_NOMEM;
    }
    hl_param_entry *e = &m->params[m->nparams++];
    e->name = name;
    e->value = v;
    e->unit = unit;
    e->text = text;
    e->unit_owned = NULL;
    return name ? HL_OK : HL_ERR_NOMEM;
}

/* Evaluate `text` in `sc` as a value of unit `unit` (SI). */
static hl_status eval_value(compile_ctx *cc, hl_scope *sc, const char *text, const char *unit,
                            hl_where w, double *out)
{
    lookup_ctx lc = {cc, sc};
    hl_dim *dim = NULL;
    double v;
    hl_status s = hl_expr_eval(cc->u, text, scope_lookup, &lc, &v, &dim, cc->m->diag, w);
    if (s != HL_OK)
        return note(cc, s);
    s = hl_units_from_si(cc->u, dim, v, unit, out);
    if (s != HL_OK) {
        char got[128];
        hl_dim_format(cc->u, dim, got, sizeof got);
        hl_diag_error(cc->m->diag, HL_ERR_UNIT, w,
                      "'%s' has the unit %s; expected a value in %s", text, got,
                      unit && *unit ? unit : "1 (dimensionless)");
        note(cc, HL_ERR_UNIT);
    }
    hl_dim_free(dim);
    return s;
}

static hl_status comp_params(compile_ctx *cc, hl_comp *c)
{
    hl_model *m = cc->m;
    const hl_type *t = c->type;
    const hl_def_comp *dc = c->priv->def;
    hl_scope *sc = c->priv->sys->scope;
    int np = t->nparams;
    c->par = hl_calloc((size_t)(np ? np : 1), sizeof *c->par);
    c->pin = hl_calloc((size_t)(np ? np : 1), sizeof *c->pin);
    c->text = hl_calloc((size_t)(np ? np : 1), sizeof *c->text);
    if (!c->par || !c->pin || !c->text)
        return HL_ERR_NOMEM;
    for (int i = 0; i < np; i++) {
        const hl_param_def *pd = &t->params[i];
        const hl_def_param *set = NULL;
        for (size_t k = 0; k < dc->nparams; k++)
            if (strcmp(dc->params[k].name, pd->name) == 0)
                set = &dc->params[k];
        c->pin[i] = &c->par[i];
        char *full = hl_asprintf("%s.%s", c->name, pd->name);
        if (pd->flags & HL_PAR_TEXT) {
            c->par[i] = NAN;
            ((const char **)c->text)[i] = set ? set->value : (pd->def_text ? pd->def_text : "");
            if (add_param_entry(m, full, NAN, "", c->text[i]) != HL_OK)
                return HL_ERR_NOMEM;
            continue;
        }
        double v = pd->def;
        if (set) {
            hl_where w = hl_loc_where(&set->loc);
            w.component = c->name;
            w.variable = pd->name;
            if (eval_value(cc, sc, set->value, pd->unit, w, &v) != HL_OK) {
                free(full);
                continue;
            }
            if (!(v >= pd->min && v <= pd->max)) {
                hl_diag_error(m->diag, HL_ERR_RANGE, w,
                              "%s = %g %s is outside its range [%g, %g] %s", pd->name, v,
                              pd->unit, pd->min, pd->max, pd->unit);
                note(cc, HL_ERR_RANGE);
            } else if ((pd->flags & HL_PAR_INTEGER) && v != floor(v)) {
                hl_diag_error(m->diag, HL_ERR_RANGE, w, "%s = %g must be a whole number",
                              pd->name, v);
                note(cc, HL_ERR_RANGE);
            }
        }
        c->par[i] = v;
        if (add_param_entry(m, full, v, pd->unit, NULL) != HL_OK)
            return HL_ERR_NOMEM;
    }
    return HL_OK;
}

/* Number of node slots per port are known only after connections; starts are filled then. */

static hl_status system_params(compile_ctx *cc)
{
    hl_model *m = cc->m;
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_status s = make_scope(cc, m->systems[i]);
        if (s != HL_OK)
            return note(cc, s);
    }
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_scope *sc = m->systems[i]->scope;
        for (size_t k = 0; k < sc->n; k++) {
            if (eval_entry(cc, sc, &sc->e[k]) != HL_OK)
                continue;
            char unit[128] = "";
            if (!hl_dim_is_wild(sc->e[k].dim))
                hl_dim_format(cc->u, sc->e[k].dim, unit, sizeof unit);
            char *full = hl_asprintf("%s%s", m->systems[i]->path, sc->e[k].name);
            if (add_param_entry(m, full, sc->e[k].v, NULL, NULL) != HL_OK)
                return note(cc, HL_ERR_NOMEM);
            m->params[m->nparams - 1].unit_owned = hl_strdup(unit);
            m->params[m->nparams - 1].unit = m->params[m->nparams - 1].unit_owned;
        }
    }
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        if (comp_params(cc, c) == HL_ERR_NOMEM)
            return note(cc, HL_ERR_NOMEM);
    }
    return HL_OK;
}

/* ------------------------------------------------------------------ connections -------- */

enum { EL_COMP, EL_BOUNDARY };

typedef struct element {
    int kind;
    hl_comp *comp;   /* EL_COMP: the component */
    int port;        /* EL_COMP: port index (virtual input ports after the declared ones) */
    int k;           /* connection index of a multi-port */
    hl_sys *sys;     /* EL_BOUNDARY: the subsystem whose boundary port this is */
    int bport;       /* EL_BOUNDARY: index in sys->def->ports */
    size_t parent;   /* union-find */
    const hl_loc *loc; /* connect that attached it (for messages) */
    size_t node;     /* node index after grouping */
    size_t next;     /* next member of the same group, SIZE_MAX ends */
} element;

/* Per-group tallies, valid at the root. */
typedef struct tally {
    int domain; /* -1 unknown */
    int nc, nq, nout;
    size_t c_el, q_el, out_el; /* the element that is the C, Q or signal writer */
} tally;

typedef struct conn_ctx {
    element *el;
    tally *ta;
    size_t n, cap;
    /* per component: first element index of each port (multi-ports: list via ports) */
    size_t **port_el;   /* [ncomps][nports_all] element of a single port; multi: SIZE_MAX */
    size_t **boundary_el; /* [nsystems][nports] */
} conn_ctx;

static size_t uf_find(element *el, size_t i)
{
    while (el[i].parent != i) {
        el[i].parent = el[el[i].parent].parent;
        i = el[i].parent;
    }
    return i;
}

static int port_domain(const hl_comp *c, int port)
{
    if (port < c->type->nports)
        return (int)c->type->ports[port].domain;
    return HL_DOMAIN_SIGNAL;
}

static unsigned port_flags(const hl_comp *c, int port)
{
    if (port < c->type->nports)
        return c->type->ports[port].flags;
    return HL_PORT_OPTIONAL; /* virtual input of an input parameter */
}

static hl_dir port_dir(const hl_comp *c, int port)
{
    if (port < c->type->nports)
        return c->type->ports[port].dir;
    return HL_DIR_IN;
}

static const char *port_name(const hl_comp *c, int port)
{
    if (port < c->type->nports)
        return c->type->ports[port].name;
    int k = c->priv->input_param[port];
    return c->type->params[k].name;
}

static size_t new_element(conn_ctx *x)
{
    if (!hl_grow(&x->el, &x->cap, x->n, sizeof *x->el))
        return SIZE_MAX;
    size_t cap2 = x->cap;
    tally *nt = hl_realloc(x->ta, cap2 * sizeof *nt);
    if (!nt)
        return SIZE_MAX;
    x->ta = nt;
    size_t i = x->n++;
    memset(&x->el[i], 0, sizeof x->el[i]);
    x->el[i].parent = i;
    x->el[i].next = SIZE_MAX;
    x->ta[i].domain = -1;
    x->ta[i].nc = x->ta[i].nq = x->ta[i].nout = 0;
    x->ta[i].c_el = x->ta[i].q_el = x->ta[i].out_el = SIZE_MAX;
    return i;
}

/* Set the tally of a fresh component element. */
static void tally_comp(conn_ctx *x, size_t i)
{
    element *e = &x->el[i];
    tally *t = &x->ta[i];
    t->domain = port_domain(e->comp, e->port);
    if (t->domain == HL_DOMAIN_SIGNAL) {
        if (port_dir(e->comp, e->port) == HL_DIR_OUT) {
            t->nout = 1;
            t->out_el = i;
        }
    } else if (!(port_flags(e->comp, e->port) & HL_PORT_READ)) {
        if (e->comp->type->kind == HL_KIND_C) {
            t->nc = 1;
            t->c_el = i;
        } else if (e->comp->type->kind == HL_KIND_Q) {
            t->nq = 1;
            t->q_el = i;
        }
    }
}

static void el_name(const element *e, char *buf, size_t n)
{
    if (e->kind == EL_COMP) {
        if (port_flags(e->comp, e->port) & HL_PORT_MULTI)
            snprintf(buf, n, "%s.%s[%d]", e->comp->name, port_name(e->comp, e->port), e->k + 1);
        else
            snprintf(buf, n, "%s.%s", e->comp->name, port_name(e->comp, e->port));
    } else {
        const hl_sys *s = e->sys;
        snprintf(buf, n, "%s%s", s->path, s->def->ports[e->bport].name);
    }
}

static const char *kind_letter(const hl_comp *c)
{
    return c->type->kind == HL_KIND_C ? "C" : c->type->kind == HL_KIND_Q ? "Q" : "S";
}

/* Resolve an endpoint string within system sys. Multi-ports get a new element. */
static hl_status resolve_endpoint(compile_ctx *cc, conn_ctx *x, hl_sys *sys, const char *text,
                                  const hl_def_connect *dc, size_t *out)
{
    hl_model *m = cc->m;
    hl_where w = hl_loc_where(&dc->loc);
    const char *dot = strchr(text, '.');
    if (!dot) {
        const hl_def_system *def = sys->def;
        for (size_t i = 0; i < def->nports; i++) {
            if (strcmp(def->ports[i].name, text) == 0) {
                *out = x->boundary_el[sys->index][i];
                return HL_OK;
            }
        }
        return note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                      "'%s' is not of the form component.port%s", text,
                                      sys->self ? ", nor a port of this subsystem" : ""));
    }
    char cname[256];
    size_t n = (size_t)(dot - text);
    if (n >= sizeof cname)
        return note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w, "name too long"));
    memcpy(cname, text, n);
    cname[n] = '\0';
    const char *pname = dot + 1;
    hl_comp *c = NULL;
    for (size_t i = 0; i < sys->nitems; i++)
        if (strcmp(sys->items[i]->priv->def->name, cname) == 0)
            c = sys->items[i];
    if (!c) {
        const char *names[512];
        size_t nn = sys->nitems < 512 ? sys->nitems : 512;
        for (size_t i = 0; i < nn; i++)
            names[i] = sys->items[i]->priv->def->name;
        const char *sug = hl_suggest_among(cname, names, nn);
        return note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                      "connection to '%s': no component '%s'%s%s%s", text,
                                      cname, sug ? " (did you mean '" : "", sug ? sug : "",
                                      sug ? "'?)" : ""));
    }
    if (c->priv->sub) {
        hl_sys *sub = c->priv->sub;
        for (size_t i = 0; i < sub->def->nports; i++) {
            if (strcmp(sub->def->ports[i].name, pname) == 0) {
                *out = x->boundary_el[sub->index][i];
                return HL_OK;
            }
        }
        return note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                      "subsystem '%s' has no port '%s'", c->name, pname));
    }
    int pi = -1;
    for (int i = 0; i < c->priv->nports_all; i++)
        if (strcmp(port_name(c, i), pname) == 0)
            pi = i;
    if (pi < 0) {
        char list[512] = "";
        size_t k = 0;
        for (int i = 0; i < c->priv->nports_all && k < sizeof list; i++)
            k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", i ? ", " : "",
                                  port_name(c, i));
        w.component = c->name;
        return note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                      "%s has no port '%s'; its ports are: %s", c->type->name,
                                      pname, list));
    }
    if (port_flags(c, pi) & HL_PORT_MULTI) {
        size_t e = new_element(x);
        if (e == SIZE_MAX)
            return note(cc, HL_ERR_NOMEM);
        x->el[e].kind = EL_COMP;
        x->el[e].comp = c;
        x->el[e].port = pi;
        x->el[e].k = ((int *)c->port_count)[pi]++;
        tally_comp(x, e);
        *out = e;
        return HL_OK;
    }
    *out = x->port_el[c->priv->index][pi];
    return HL_OK;
}

static hl_status join(compile_ctx *cc, conn_ctx *x, size_t a, size_t b, const hl_def_connect *dc)
{
    hl_model *m = cc->m;
    size_t ra = uf_find(x->el, a), rb = uf_find(x->el, b);
    hl_where w = hl_loc_where(&dc->loc);
    char na[300], nb[300];
    el_name(&x->el[a], na, sizeof na);
    el_name(&x->el[b], nb, sizeof nb);
    if (ra == rb) {
        hl_diag_add(m->diag, HL_ERR_CONNECT, HL_LEVEL_WARNING, w,
                    "%s and %s are already connected", na, nb);
        return HL_OK;
    }
    tally *ta = &x->ta[ra], *tb = &x->ta[rb];
    if (ta->domain >= 0 && tb->domain >= 0 && ta->domain != tb->domain)
        return note(cc, hl_diag_error(m->diag, HL_ERR_CONNECT, w,
                                      "cannot connect %s (%s) to %s (%s)", na,
                                      hl_domain_get((hl_domain)ta->domain)->name, nb,
                                      hl_domain_get((hl_domain)tb->domain)->name));
    /* at most one C port, one Q port and one signal writer per node */
    static const char *const clash[3] = {
        "C-C connection: %s and %s are both C (capacitive) ports; a node joins one C and one "
        "Q port (put a Q component such as an orifice between them)",
        "Q-Q connection: %s and %s are both Q (resistive) ports; a node joins one C and one "
        "Q port (put a C component such as a volume between them)",
        "two signal outputs joined: %s and %s"};
    const size_t ea[3] = {ta->c_el, ta->q_el, ta->out_el}, eb[3] = {tb->c_el, tb->q_el, tb->out_el};
    const int na_[3] = {ta->nc, ta->nq, ta->nout}, nb_[3] = {tb->nc, tb->nq, tb->nout};
    for (int k = 0; k < 3; k++) {
        if (na_[k] + nb_[k] <= 1)
            continue;
        char c1[300], c2[300];
        el_name(&x->el[ea[k]], c1, sizeof c1);
        el_name(&x->el[eb[k]], c2, sizeof c2);
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
        return note(cc, hl_diag_error(m->diag, HL_ERR_CONNECT, w, clash[k], c1, c2));
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
    }
    /* merge b into a */
    x->el[rb].parent = ra;
    if (ta->domain < 0)
        ta->domain = tb->domain;
    ta->nc += tb->nc;
    ta->nq += tb->nq;
    ta->nout += tb->nout;
    if (ta->c_el == SIZE_MAX)
        ta->c_el = tb->c_el;
    if (ta->q_el == SIZE_MAX)
        ta->q_el = tb->q_el;
    if (ta->out_el == SIZE_MAX)
        ta->out_el = tb->out_el;
    if (!x->el[a].loc)
        x->el[a].loc = &dc->loc;
    if (!x->el[b].loc)
        x->el[b].loc = &dc->loc;
    return HL_OK;
}

/* Whether component c runs inside system s (directly or in a nested subsystem). */
static int inside(const hl_comp *c, const hl_sys *s)
{
    for (const hl_sys *p = c->priv->sys; p; p = p->parent)
        if (p == s)
            return 1;
    return 0;
}

static hl_status connect_all(compile_ctx *cc, conn_ctx *x)
{
    hl_model *m = cc->m;
    /* elements of every single (non-multi) port */
    x->port_el = hl_calloc(m->ncomps ? m->ncomps : 1, sizeof *x->port_el);
    x->boundary_el = hl_calloc(m->nsystems, sizeof *x->boundary_el);
    if (!x->port_el || !x->boundary_el)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        int np = c->priv->nports_all;
        x->port_el[i] = hl_calloc((size_t)(np ? np : 1), sizeof(size_t));
        if (!x->port_el[i])
            return HL_ERR_NOMEM;
        for (int p = 0; p < np; p++) {
            if (port_flags(c, p) & HL_PORT_MULTI) {
                x->port_el[i][p] = SIZE_MAX;
                continue;
            }
            size_t e = new_element(x);
            if (e == SIZE_MAX)
                return HL_ERR_NOMEM;
            x->el[e].kind = EL_COMP;
            x->el[e].comp = c;
            x->el[e].port = p;
            tally_comp(x, e);
            x->port_el[i][p] = e;
        }
    }
    for (size_t si = 0; si < m->nsystems; si++) {
        hl_sys *s = m->systems[si];
        size_t np = s->def->nports;
        x->boundary_el[si] = hl_calloc(np ? np : 1, sizeof(size_t));
        if (!x->boundary_el[si])
            return HL_ERR_NOMEM;
        for (size_t p = 0; p < np; p++) {
            size_t e = new_element(x);
            if (e == SIZE_MAX)
                return HL_ERR_NOMEM;
            x->el[e].kind = EL_BOUNDARY;
            x->el[e].sys = s;
            x->el[e].bport = (int)p;
            x->boundary_el[si][p] = e;
        }
    }
    for (size_t si = 0; si < m->nsystems; si++) {
        hl_sys *s = m->systems[si];
        for (size_t k = 0; k < s->def->nconnects; k++) {
            const hl_def_connect *dc = &s->def->connects[k];
            size_t a, b;
            if (resolve_endpoint(cc, x, s, dc->from, dc, &a) != HL_OK)
                continue;
            if (resolve_endpoint(cc, x, s, dc->to, dc, &b) != HL_OK)
                continue;
            if (join(cc, x, a, b, dc) == HL_ERR_NOMEM)
                return HL_ERR_NOMEM;
        }
    }
    return HL_OK;
}

/* ------------------------------------------------------------------ nodes -------------- */

static size_t domain_nvars(int d)
{
    return (size_t)hl_domain_get((hl_domain)(d < 0 ? HL_DOMAIN_SIGNAL : d))->nvars;
}

/* Kinds of subsystems from what their power boundary ports touch inside. Innermost first
 * (systems are created parent before child, so walk backwards). */
static hl_status classify_subsystems(compile_ctx *cc, conn_ctx *x, size_t *head)
{
    hl_model *m = cc->m;
    for (size_t si = m->nsystems; si-- > 1;) {
        hl_sys *s = m->systems[si];
        int kind = -1;
        int mixed = 0;
        char first[300] = "", other[300] = "";
        for (size_t p = 0; p < s->def->nports; p++) {
            size_t e = x->boundary_el[si][p];
            size_t r = uf_find(x->el, e);
            if (x->ta[r].domain < 0 || x->ta[r].domain == HL_DOMAIN_SIGNAL)
                continue;
            /* the C or Q member of the group that lies inside s */
            int k = -1;
            for (size_t j = head[r]; j != SIZE_MAX; j = x->el[j].next) {
                const element *ej = &x->el[j];
                if (ej->kind != EL_COMP || (port_flags(ej->comp, ej->port) & HL_PORT_READ))
                    continue;
                if (!inside(ej->comp, s))
                    continue;
                k = (int)ej->comp->type->kind;
                break;
            }
            if (k < 0)
                continue;
            if (kind < 0) {
                kind = k;
                snprintf(first, sizeof first, "%s", s->def->ports[p].name);
            } else if (k != kind) {
                mixed = 1;
                snprintf(other, sizeof other, "%s", s->def->ports[p].name);
            }
        }
        if (mixed) {
            hl_where w = hl_loc_where(&s->self->priv->def->loc);
            w.component = s->self->name;
            note(cc, hl_diag_error(m->diag, HL_ERR_CONNECT, w,
                                   "subsystem '%s' has both C and Q ports at its boundary "
                                   "(%s and %s); all its power ports must reach C "
                                   "components inside, or all Q",
                                   s->self->name, first, other));
        }
        s->self->priv->group = kind < 0 ? HL_KIND_S : (hl_kind)kind;
    }
    return HL_OK;
}

static hl_status build_nodes(compile_ctx *cc, conn_ctx *x)
{
    hl_model *m = cc->m;
    size_t n = x->n;
    /* group members: head[root] -> next chain */
    size_t *head = hl_malloc((n ? n : 1) * sizeof *head);
    size_t *node_of_root = hl_malloc((n ? n : 1) * sizeof *node_of_root);
    if (!head || !node_of_root) {
        free(head);
        free(node_of_root);
        return HL_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        head[i] = SIZE_MAX;
        node_of_root[i] = SIZE_MAX;
    }
    for (size_t i = n; i-- > 0;) {
        size_t r = uf_find(x->el, i);
        x->el[i].next = head[r];
        head[r] = i;
    }
    classify_subsystems(cc, x, head);

    /* checks per group, and node offsets */
    size_t off = 0;
    for (size_t r = 0; r < n; r++) {
        if (head[r] == SIZE_MAX)
            continue;
        tally *t = &x->ta[r];
        int ncomp = 0;
        size_t any_comp = SIZE_MAX;
        for (size_t j = head[r]; j != SIZE_MAX; j = x->el[j].next)
            if (x->el[j].kind == EL_COMP) {
                ncomp++;
                if (any_comp == SIZE_MAX)
                    any_comp = j;
            }
        if (t->domain >= 0 && t->domain != HL_DOMAIN_SIGNAL && (t->nc != 1 || t->nq != 1)) {
            /* a power node without its C or Q side */
            for (size_t j = head[r]; j != SIZE_MAX; j = x->el[j].next) {
                const element *e = &x->el[j];
                if (e->kind != EL_COMP)
                    continue;
                unsigned fl = port_flags(e->comp, e->port);
                int alone = ncomp == 1 && !e->loc;
                if (alone && (fl & HL_PORT_OPTIONAL))
                    break;
                char nm[300];
                el_name(e, nm, sizeof nm);
                hl_where w = e->loc ? hl_loc_where(e->loc) : hl_loc_where(&e->comp->priv->def->loc);
                w.component = e->comp->name;
                w.variable = port_name(e->comp, e->port);
                if (alone) {
                    note(cc, hl_diag_error(m->diag, HL_ERR_UNCONNECTED, w,
                                           "required port %s (%s) is not connected", nm,
                                           hl_domain_get((hl_domain)t->domain)->name));
                } else if (fl & HL_PORT_READ) {
                    continue;
                } else {
                    note(cc, hl_diag_error(
                                 m->diag, HL_ERR_UNCONNECTED, w,
                                 "port %s (%s component) joins no %s port: every %s node "
                                 "needs one C and one Q component",
                                 nm, kind_letter(e->comp), t->nc ? "Q" : "C",
                                 hl_domain_get((hl_domain)t->domain)->name));
                }
                break;
            }
        }
        if (t->domain == HL_DOMAIN_SIGNAL && t->nout == 0 && ncomp > 1) {
            /* inputs joined with no writer: allowed only through boundary ports left open */
            const element *e = &x->el[any_comp];
            hl_where w = e->loc ? hl_loc_where(e->loc) : hl_where_none();
            char nm[300];
            el_name(e, nm, sizeof nm);
            hl_diag_add(m->diag, HL_ERR_UNCONNECTED, HL_LEVEL_WARNING, w,
                        "signal inputs joined at %s have no output writing them; they read "
                        "their start values",
                        nm);
        }
        node_of_root[r] = off;
        off += domain_nvars(t->domain);
    }
    m->nodes = hl_calloc(off ? off : 1, sizeof *m->nodes);
    m->nnodevals = off;
    if (!m->nodes) {
        free(head);
        free(node_of_root);
        return HL_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++)
        x->el[i].node = node_of_root[uf_find(x->el, i)];

    free(head);
    free(node_of_root);
    return HL_OK;
}

/* Per-component slot layout: port_first/port_count, node pointers. */
static hl_status assign_slots(compile_ctx *cc, conn_ctx *x)
{
    hl_model *m = cc->m;
    /* count multi-port connections already in port_count; slots = max(count, 1) */
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        int np = c->priv->nports_all;
        int *first = (int *)c->port_first;
        int *count = (int *)c->port_count;
        int nslots = 0;
        for (int p = 0; p < np; p++) {
            first[p] = nslots;
            if (port_flags(c, p) & HL_PORT_MULTI) {
                nslots += count[p] > 0 ? count[p] : 1;
            } else {
                nslots += 1;
            }
        }
        c->priv->nslots = nslots;
        c->node = hl_calloc((size_t)(nslots ? nslots : 1), sizeof *c->node);
        c->priv->start = hl_calloc((size_t)(nslots ? nslots : 1) * HL_MAX_VARS, sizeof(double));
        if (!c->node || !c->priv->start)
            return HL_ERR_NOMEM;
    }
    /* multi-ports with no connection: count 0 (an optional one gets a private node) */
    for (size_t e = 0; e < x->n; e++) {
        element *el = &x->el[e];
        if (el->kind != EL_COMP)
            continue;
        hl_comp *c = el->comp;
        int slot = c->port_first[el->port] + el->k;
        c->node[slot] = &m->nodes[el->node];
        if (!(port_flags(c, el->port) & HL_PORT_MULTI)) {
            /* a port is connected when a connect statement joined it; a signal input only
             * when its node has a writer (else it reads its start value or parameter) */
            int connected = el->loc != NULL;
            if (port_domain(c, el->port) == HL_DOMAIN_SIGNAL &&
                port_dir(c, el->port) == HL_DIR_IN)
                connected = x->ta[uf_find(x->el, e)].nout > 0;
            ((int *)c->port_count)[el->port] = connected ? 1 : 0;
        }
    }
    /* a multi-port without connections */
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        for (int p = 0; p < c->priv->nports_all; p++) {
            if (!(port_flags(c, p) & HL_PORT_MULTI) || c->port_count[p] > 0)
                continue;
            const hl_def_comp *dc = c->priv->def;
            hl_where w = hl_loc_where(&dc->loc);
            w.component = c->name;
            w.variable = port_name(c, p);
            if (!(port_flags(c, p) & HL_PORT_OPTIONAL)) {
                note(cc, hl_diag_error(m->diag, HL_ERR_UNCONNECTED, w,
                                       "required port %s.%s is not connected", c->name,
                                       port_name(c, p)));
                continue;
            }
            /* private node for an optional multi-port with no connection */
            size_t e = new_element(x);
            if (e == SIZE_MAX)
                return HL_ERR_NOMEM;
            double *priv = hl_calloc(HL_MAX_VARS, sizeof *priv);
            if (!priv)
                return HL_ERR_NOMEM;
            x->el[e].kind = -1; /* not a node of the model */
            c->node[c->port_first[p]] = priv;
        }
    }
    return HL_OK;
}

/* ------------------------------------------------------------------ start values ------- */

/* Start values per slot: domain default, then the type's hl_start_def, then the netlist's
 * <start>. The mask records which were set explicitly in the netlist. */
static hl_status slot_starts(compile_ctx *cc, hl_comp *c, unsigned char *explicit_mask)
{
    const hl_type *t = c->type;
    const hl_def_comp *dc = c->priv->def;
    for (int p = 0; p < c->priv->nports_all; p++) {
        int dom = port_domain(c, p);
        const hl_domain_info *di = hl_domain_get((hl_domain)dom);
        int nk = (port_flags(c, p) & HL_PORT_MULTI) && c->port_count[p] > 0 ? c->port_count[p] : 1;
        for (int k = 0; k < nk; k++) {
            double *st = &c->priv->start[(size_t)(c->port_first[p] + k) * HL_MAX_VARS];
            for (int v = 0; v < di->nvars; v++)
                st[v] = di->vars[v].start;
            if (p >= t->nports) /* virtual input of an input parameter: the parameter */
                st[0] = c->par[c->priv->input_param[p]];
            for (int s = 0; s < t->nstarts; s++)
                if (p < t->nports && strcmp(t->starts[s].port, t->ports[p].name) == 0)
                    st[hl_domain_var_index((hl_domain)dom, t->starts[s].var)] = t->starts[s].value;
        }
    }
    for (size_t s = 0; s < dc->nstarts; s++) {
        const hl_def_start *ds = &dc->starts[s];
        int p = hl_type_port_index(t, ds->port);
        if (p < 0)
            continue; /* checked when the definition was built */
        int dom = port_domain(c, p);
        int v = hl_domain_var_index((hl_domain)dom, ds->var);
        const char *unit = dom == HL_DOMAIN_SIGNAL ? (t->ports[p].unit ? t->ports[p].unit : "")
                                                   : hl_domain_get((hl_domain)dom)->vars[v].unit;
        hl_where w = hl_loc_where(&ds->loc);
        w.component = c->name;
        char vn[200];
        snprintf(vn, sizeof vn, "%s.%s", ds->port, ds->var);
        w.variable = vn;
        double val;
        if (eval_value(cc, c->priv->sys->scope, ds->value, unit, w, &val) != HL_OK)
            continue;
        int nk = (port_flags(c, p) & HL_PORT_MULTI) && c->port_count[p] > 0 ? c->port_count[p] : 1;
        for (int k = 0; k < nk; k++) {
            size_t slot = (size_t)(c->port_first[p] + k);
            c->priv->start[slot * HL_MAX_VARS + (size_t)v] = val;
            explicit_mask[slot] |= (unsigned char)(1u << v);
        }
    }
    return HL_OK;
}

/* Write start values into nodes: for each variable, an explicit <start> on any port of the
 * node wins (the C port's first), else the defaults of the C port, else the Q port, else the
 * signal writer, else any port. Then c = intensity and Zc = 0 (TLM_NOTES, Initialise). */
static hl_status node_starts(compile_ctx *cc, conn_ctx *x)
{
    hl_model *m = cc->m;
    unsigned char **mask = hl_calloc(m->ncomps ? m->ncomps : 1, sizeof *mask);
    if (!mask)
        return HL_ERR_NOMEM;
    hl_status st = HL_OK;
    for (size_t i = 0; i < m->ncomps && st == HL_OK; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        mask[i] = hl_calloc((size_t)(c->priv->nslots ? c->priv->nslots : 1), 1);
        if (!mask[i]) {
            st = HL_ERR_NOMEM;
            break;
        }
        slot_starts(cc, c, mask[i]);
    }
    if (st == HL_OK) {
        /* rank: 0 explicit-C, 1 explicit-Q, 2 explicit-other, 3 default-C, 4 default-Q,
         * 5 default-writer, 6 any. For each node and variable keep the best rank seen. */
        unsigned char *rank = hl_malloc(m->nnodevals ? m->nnodevals : 1);
        if (!rank)
            st = HL_ERR_NOMEM;
        else {
            memset(rank, 255, m->nnodevals);
            for (size_t e = 0; e < x->n; e++) {
                element *el = &x->el[e];
                if (el->kind != EL_COMP)
                    continue;
                hl_comp *c = el->comp;
                size_t slot = (size_t)(c->port_first[el->port] + el->k);
                int dom = port_domain(c, el->port);
                size_t nv = domain_nvars(dom);
                int is_c = dom != HL_DOMAIN_SIGNAL && c->type->kind == HL_KIND_C &&
                           !(port_flags(c, el->port) & HL_PORT_READ);
                int is_q = dom != HL_DOMAIN_SIGNAL && c->type->kind == HL_KIND_Q;
                int is_w = dom == HL_DOMAIN_SIGNAL && port_dir(c, el->port) == HL_DIR_OUT;
                for (size_t v = 0; v < nv; v++) {
                    int expl = (mask[c->priv->index][slot] >> v) & 1;
                    int r = expl ? (is_c ? 0 : is_q ? 1 : 2) : (is_c ? 3 : is_q ? 4 : is_w ? 5 : 6);
                    if (r < rank[el->node + v]) {
                        rank[el->node + v] = (unsigned char)r;
                        m->nodes[el->node + v] = c->priv->start[slot * HL_MAX_VARS + v];
                    }
                }
            }
            /* c = intensity, Zc = 0, unless given explicitly (idempotent per node) */
            for (size_t e = 0; e < x->n; e++) {
                element *el = &x->el[e];
                if (el->kind != EL_COMP)
                    continue;
                int dom = port_domain(el->comp, el->port);
                if (dom == HL_DOMAIN_SIGNAL)
                    continue;
                size_t ci = dom == HL_DOMAIN_HYDRAULIC ? HL_HYD_C : HL_MEC_C;
                size_t ii = dom == HL_DOMAIN_HYDRAULIC ? HL_HYD_P : HL_MEC_F;
                size_t zi = dom == HL_DOMAIN_HYDRAULIC ? HL_HYD_ZC : HL_MEC_ZC;
                if (rank[el->node + ci] > 2)
                    m->nodes[el->node + ci] = m->nodes[el->node + ii];
                if (rank[el->node + zi] > 2)
                    m->nodes[el->node + zi] = 0.0;
            }
            free(rank);
        }
    }
    for (size_t i = 0; i < m->ncomps; i++)
        free(mask[i]);
    free(mask);
    return st;
}

/* ------------------------------------------------------------------ groups, sorting ---- */

/* The item of system s that contains component c (c itself, or the subsystem holding it). */
static hl_comp *item_in(hl_comp *c, const hl_sys *s)
{
    while (c && c->priv->sys != s)
        c = c->priv->sys->self;
    return c;
}

typedef struct edge_ctx {
    conn_ctx *x;
    size_t *writer_el; /* per node offset: element index of the signal writer, or SIZE_MAX */
} edge_ctx;

/* Writers an S item depends on: for every signal input of the item (its own, or any inside
 * it for a subsystem), the writer's item in the same system if that item is in the S group. */
static int item_deps(hl_model *m, edge_ctx *ec, hl_comp *item, hl_sys *s, hl_comp **deps,
                     int maxdeps)
{
    int nd = 0;
    conn_ctx *x = ec->x;
    for (size_t e = 0; e < x->n; e++) {
        element *el = &x->el[e];
        if (el->kind != EL_COMP || port_domain(el->comp, el->port) != HL_DOMAIN_SIGNAL)
            continue;
        if (port_dir(el->comp, el->port) != HL_DIR_IN)
            continue;
        if (item_in(el->comp, s) != item)
            continue;
        if (port_flags(el->comp, el->port) & HL_PORT_NO_FEEDTHROUGH)
            continue;
        size_t w = ec->writer_el[el->node];
        if (w == SIZE_MAX)
            continue;
        hl_comp *wi = item_in(x->el[w].comp, s);
        if (!wi || wi == item || wi->priv->group != HL_KIND_S)
            continue;
        int dup = 0;
        for (int k = 0; k < nd; k++)
            dup |= deps[k] == wi;
        if (!dup && nd < maxdeps)
            deps[nd++] = wi;
    }
    (void)m;
    return nd;
}

static int all_inputs_no_feedthrough(const hl_comp *c)
{
    if (c->priv->sub)
        return 0;
    int nin = 0, nnf = 0;
    for (int p = 0; p < c->type->nports; p++) {
        if (c->type->ports[p].dir != HL_DIR_IN)
            continue;
        nin++;
        nnf += (c->type->ports[p].flags & HL_PORT_NO_FEEDTHROUGH) != 0;
    }
    return nin > 0 && nin == nnf;
}

enum { MAX_DEPS = 256 };

static int by_type(const void *a, const void *b)
{
    const hl_comp *x = *(hl_comp *const *)a, *y = *(hl_comp *const *)b;
    int r = strcmp(x->type->name, y->type->name);
    if (r != 0)
        return r;
    return x->priv->index < y->priv->index ? -1 : x->priv->index > y->priv->index;
}


static hl_status sort_s(compile_ctx *cc, edge_ctx *ec, hl_sys *s)
{
    hl_model *m = cc->m;
    size_t n = s->ns;
    if (n == 0)
        return HL_OK;
    hl_comp **in = s->s;
    hl_comp **out = hl_calloc(n, sizeof *out);
    hl_comp ***dep = hl_calloc(n, sizeof *dep);
    int *ndep = hl_calloc(n, sizeof *ndep);
    if (!out || !dep || !ndep) {
        free(out);
        free(dep);
        free(ndep);
        return HL_ERR_NOMEM;
    }
    hl_comp *tmp[MAX_DEPS];
    int lost = 0;
    for (size_t i = 0; i < n; i++) {
        in[i]->priv->sort_mark = 0;
        ndep[i] = item_deps(m, ec, in[i], s, tmp, MAX_DEPS);
        dep[i] = hl_calloc((size_t)(ndep[i] ? ndep[i] : 1), sizeof **dep);
        if (dep[i])
            memcpy(dep[i], tmp, (size_t)ndep[i] * sizeof *tmp);
        else
            lost = 1;
    }
    if (lost) {
        for (size_t i = 0; i < n; i++)
            free(dep[i]);
        free(dep);
        free(ndep);
        free(out);
        return HL_ERR_NOMEM;
    }
    size_t placed = 0;
    /* blocks without feedthrough (unit delays) first: they read last step's inputs */
    for (size_t i = 0; i < n; i++)
        if (all_inputs_no_feedthrough(in[i])) {
            in[i]->priv->sort_mark = 1;
            out[placed++] = in[i];
        }
    /* Hopsan's stable sort: sweep in load order, place every block whose S writers are
     * placed, until a sweep places nothing */
    int progress = 1;
    while (progress && placed < n) {
        progress = 0;
        for (size_t i = 0; i < n; i++) {
            if (in[i]->priv->sort_mark)
                continue;
            int ready = 1;
            for (int k = 0; k < ndep[i] && ready; k++)
                ready = dep[i][k]->priv->sort_mark;
            if (ready) {
                in[i]->priv->sort_mark = 1;
                out[placed++] = in[i];
                progress = 1;
            }
        }
    }
    hl_status st = HL_OK;
    if (placed < n) {
        /* name one loop: walk unplaced dependencies until a block repeats */
        size_t start = 0;
        while (in[start]->priv->sort_mark)
            start++;
        hl_comp *chain[64];
        int nc = 0;
        hl_comp *cur = in[start];
        char msg[2048] = "";
        for (;;) {
            int seen = -1;
            for (int k = 0; k < nc; k++)
                if (chain[k] == cur)
                    seen = k;
            if (seen >= 0 || nc == 64) {
                size_t len = 0;
                for (int k = seen < 0 ? 0 : seen; k < nc && len < sizeof msg; k++)
                    len += (size_t)snprintf(msg + len, sizeof msg - len, "%s -> ", chain[k]->name);
                if (len < sizeof msg)
                    snprintf(msg + len, sizeof msg - len, "%s", cur->name);
                break;
            }
            chain[nc++] = cur;
            size_t ci = 0;
            while (in[ci] != cur)
                ci++;
            hl_comp *next = NULL;
            for (int k = 0; k < ndep[ci]; k++)
                if (!dep[ci][k]->priv->sort_mark)
                    next = dep[ci][k];
            if (!next)
                break;
            cur = next;
        }
        hl_where w = hl_loc_where(&in[start]->priv->def->loc);
        w.component = in[start]->name;
        st = note(cc, hl_diag_error(m->diag, HL_ERR_LOOP, w,
                                    "algebraic loop among signal blocks: %s (each block needs "
                                    "the others' output of the same step; break the loop with "
                                    "a signal.unit_delay)",
                                    msg));
        for (size_t i = 0; i < n; i++)
            if (!in[i]->priv->sort_mark)
                out[placed++] = in[i];
    }
    memcpy(s->s, out, n * sizeof *out);
    for (size_t i = 0; i < n; i++)
        free(dep[i]);
    free(dep);
    free(ndep);
    free(out);
    return st;
}

static hl_status build_groups(compile_ctx *cc, conn_ctx *x)
{
    hl_model *m = cc->m;
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (!c->priv->sub)
            c->priv->group = c->type->kind;
    }
    edge_ctx ec = {x, hl_malloc((m->nnodevals ? m->nnodevals : 1) * sizeof(size_t))};
    if (!ec.writer_el)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < m->nnodevals; i++)
        ec.writer_el[i] = SIZE_MAX;
    for (size_t e = 0; e < x->n; e++) {
        element *el = &x->el[e];
        if (el->kind == EL_COMP && port_domain(el->comp, el->port) == HL_DOMAIN_SIGNAL &&
            port_dir(el->comp, el->port) == HL_DIR_OUT)
            ec.writer_el[el->node] = e;
    }
    hl_status st = HL_OK;
    for (size_t si = 0; si < m->nsystems && st != HL_ERR_NOMEM; si++) {
        hl_sys *s = m->systems[si];
        size_t n = s->nitems;
        s->s = hl_calloc(n ? n : 1, sizeof *s->s);
        s->c = hl_calloc(n ? n : 1, sizeof *s->c);
        s->q = hl_calloc(n ? n : 1, sizeof *s->q);
        if (!s->s || !s->c || !s->q) {
            st = HL_ERR_NOMEM;
            break;
        }
        for (size_t i = 0; i < n; i++) {
            hl_comp *c = s->items[i];
            switch (c->priv->group) {
            case HL_KIND_S: s->s[s->ns++] = c; break;
            case HL_KIND_C: s->c[s->nc++] = c; break;
            case HL_KIND_Q: s->q[s->nq++] = c; break;
            }
        }
        if (sort_s(cc, &ec, s) == HL_ERR_NOMEM)
            st = HL_ERR_NOMEM;
        /* Stepping order within the C and within the Q group: by type name, then load
         * order. The order within a group changes no result (the latches below make every
         * same-group signal one step old), and components of one type in a row step
         * faster, the same code with the same call target (the Load Sensing System: 2 %).
         * The arena (compact()) follows this order; init keeps load order (sys_init). */
        qsort(s->c, s->nc, sizeof *s->c, by_type);
        qsort(s->q, s->nq, sizeof *s->q, by_type);
    }
    /* latches: a signal written by a C (Q) item and read by another C (Q) item of the same
     * system is read through a copy made before the group runs, i.e. one step old. This
     * keeps results independent of order and thread count. */
    for (size_t e = 0; e < x->n && st == HL_OK; e++) {
        element *el = &x->el[e];
        if (el->kind != EL_COMP || port_domain(el->comp, el->port) != HL_DOMAIN_SIGNAL ||
            port_dir(el->comp, el->port) != HL_DIR_IN)
            continue;
        size_t w = ec.writer_el[el->node];
        if (w == SIZE_MAX)
            continue;
        hl_comp *reader = el->comp, *writer = x->el[w].comp;
        /* find the lowest common system and the items there */
        hl_sys *s = reader->priv->sys;
        hl_comp *ri = NULL, *wi = NULL;
        for (; s; s = s->parent) {
            ri = item_in(reader, s);
            wi = item_in(writer, s);
            if (ri && wi)
                break;
        }
        if (!s || ri == wi || ri->priv->group != wi->priv->group || ri->priv->group == HL_KIND_S)
            continue;
        double *cell = hl_calloc(1, sizeof *cell);
        if (!cell) {
            st = HL_ERR_NOMEM;
            break;
        }
        double *src = &m->nodes[el->node];
        *cell = *src;
        int slot = reader->port_first[el->port];
        reader->node[slot] = cell;
        double ***srcs = ri->priv->group == HL_KIND_C ? &s->latch_src_c : &s->latch_src_q;
        double ***dsts = ri->priv->group == HL_KIND_C ? &s->latch_dst_c : &s->latch_dst_q;
        size_t *nl = ri->priv->group == HL_KIND_C ? &s->nlatch_c : &s->nlatch_q;
        double **ns_ = hl_realloc(*srcs, (*nl + 1) * sizeof **srcs);
        if (!ns_) {
            free(cell);
            st = HL_ERR_NOMEM;
            break;
        }
        *srcs = ns_;
        double **nd_ = hl_realloc(*dsts, (*nl + 1) * sizeof **dsts);
        if (!nd_) {
            free(cell);
            st = HL_ERR_NOMEM;
            break;
        }
        *dsts = nd_;
        (*srcs)[*nl] = src;
        (*dsts)[*nl] = cell;
        (*nl)++;
    }
    free(ec.writer_el);
    return st;
}

/* ------------------------------------------------------------------ variables, logs ---- */

static hl_status add_var(hl_model *m, char *name, const char *unit, double *ptr, int deflog,
                         size_t writer)
{
    if (!name)
        return HL_ERR_NOMEM;
    if (!hl_grow(&m->vars, &m->capvars, m->nvars, sizeof *m->vars)) {
        free(name);
        return HL_ERR_NOMEM;
    }
    hl_var_entry *v = &m->vars[m->nvars++];
    v->name = name;
    v->unit = unit ? unit : "";
    v->ptr = ptr;
    v->default_log = deflog;
    v->writer = writer;
    return HL_OK;
}

static hl_status build_vars(compile_ctx *cc, conn_ctx *x)
{
    hl_model *m = cc->m;
    for (size_t e = 0; e < x->n; e++) {
        element *el = &x->el[e];
        if (el->kind == EL_COMP) {
            hl_comp *c = el->comp;
            int dom = port_domain(c, el->port);
            const hl_domain_info *di = hl_domain_get((hl_domain)dom);
            char base[400];
            el_name(el, base, sizeof base);
            double *node = &m->nodes[el->node];
            if (dom == HL_DOMAIN_SIGNAL) {
                int out = port_dir(c, el->port) == HL_DIR_OUT;
                const char *unit = el->port < c->type->nports ? c->type->ports[el->port].unit
                                                              : c->type->params[c->priv->input_param[el->port]].unit;
                if (!out && !c->port_count[el->port])
                    continue; /* an unconnected input is not a model variable */
                if (add_var(m, hl_strdup(base), unit, node, out, c->priv->index) != HL_OK)
                    return HL_ERR_NOMEM;
                continue;
            }
            int read = (port_flags(c, el->port) & HL_PORT_READ) != 0;
            for (int v = 0; v < di->nvars; v++) {
                hl_var_role r = di->vars[v].role;
                int deflog = !read && (r == HL_ROLE_FLOW || r == HL_ROLE_INTENSITY ||
                                       r == HL_ROLE_POSITION);
                if (add_var(m, hl_asprintf("%s.%s", base, di->vars[v].name), di->vars[v].unit,
                            node + v, deflog, c->priv->index) != HL_OK)
                    return HL_ERR_NOMEM;
            }
        } else if (el->kind == EL_BOUNDARY) {
            size_t r = uf_find(x->el, e);
            int dom = x->ta[r].domain;
            if (dom < 0)
                continue;
            char base[400];
            el_name(el, base, sizeof base);
            const hl_domain_info *di = hl_domain_get((hl_domain)dom);
            double *node = &m->nodes[el->node];
            if (dom == HL_DOMAIN_SIGNAL) {
                if (add_var(m, hl_strdup(base), "", node, 0, SIZE_MAX) != HL_OK)
                    return HL_ERR_NOMEM;
                continue;
            }
            for (int v = 0; v < di->nvars; v++)
                if (add_var(m, hl_asprintf("%s.%s", base, di->vars[v].name), di->vars[v].unit,
                            node + v, 0, SIZE_MAX) != HL_OK)
                    return HL_ERR_NOMEM;
        }
    }
    /* keep the table in a stable, readable order: components in load order, ports in
     * table order (elements were created that way, multi-port connections last) */
    return HL_OK;
}

static long nearest_step(double t, double start, double dt)
{
    return (long)floor((t - start) / dt + 0.5);
}

static hl_status build_logs(compile_ctx *cc)
{
    hl_model *m = cc->m;
    hl_map byname = {0};
    for (size_t i = 0; i < m->nvars; i++)
        if (hl_map_put(&byname, m->vars[i].name, i) < 0) {
            hl_map_free(&byname);
            return HL_ERR_NOMEM;
        }
    size_t nlog = 0;
    size_t *idx = hl_calloc((m->nlogs ? m->nlogs : 0) + m->nvars + 1, sizeof *idx);
    if (!idx) {
        hl_map_free(&byname);
        return HL_ERR_NOMEM;
    }
    if (m->nlogs) {
        for (size_t i = 0; i < m->nlogs; i++) {
            size_t v;
            if (!hl_map_get(&byname, m->logs[i].var, &v)) {
                hl_where w = hl_loc_where(&m->logs[i].loc);
                w.variable = m->logs[i].var;
                const char *sug = NULL;
                {
                    const char **names = hl_calloc(m->nvars ? m->nvars : 1, sizeof *names);
                    if (names) {
                        for (size_t k = 0; k < m->nvars; k++)
                            names[k] = m->vars[k].name;
                        sug = hl_suggest_among(m->logs[i].var, names, m->nvars);
                        free(names);
                    }
                }
                note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                       "cannot log '%s': no such variable%s%s%s (names are "
                                       "component.port.variable or component.output)",
                                       m->logs[i].var, sug ? "; did you mean '" : "",
                                       sug ? sug : "", sug ? "'?" : ""));
                continue;
            }
            int dup = 0;
            for (size_t k = 0; k < nlog; k++)
                dup |= idx[k] == v;
            if (!dup)
                idx[nlog++] = v;
        }
    } else {
        for (size_t i = 0; i < m->nvars; i++)
            if (m->vars[i].default_log)
                idx[nlog++] = i;
    }
    hl_map_free(&byname);
    /* samples (TLM_NOTES, "Log samples") */
    const hl_sim_settings *st = &m->set;
    double log_start = st->has_log_start ? st->log_start : st->start;
    long log_steps = nearest_step(st->stop, log_start, st->step);
    if (log_steps < 0)
        log_steps = 0;
    long slots = st->samples < log_steps + 1 ? st->samples : log_steps + 1;
    if (slots < 1)
        slots = 1;
    size_t bytes_limit = m->opts.max_log_bytes ? m->opts.max_log_bytes
                                               : hl_limit_get(NULL, HL_LIMIT_MEMORY);
    /* time, the sample-major rows and the variable-major results */
    double need = (2.0 * (double)nlog + 1.0) * (double)slots * sizeof(double);
    if (need > (double)bytes_limit) {
        free(idx);
        /* the limit as "1 GiB = 1073741824 bytes", or "20199 bytes (19.7 KiB)" */
        char needt[HL_LIMIT_TEXT], limt[HL_LIMIT_TEXT], limb[HL_LIMIT_TEXT] = "";
        hl_limit_format(HL_LIMIT_MEMORY, bytes_limit, limt, sizeof limt);
        if (strstr(limt, "bytes") == NULL)
            snprintf(limb, sizeof limb, " = %zu bytes", bytes_limit);
        return note(cc, hl_diag_error(m->diag, HL_ERR_LIMIT, hl_where_file(m->source, 0),
                                      "the results would need %s for %zu variables x %ld "
                                      "samples, more than the results memory limit of %s%s; "
                                      "%s, or log fewer variables (--log) or fewer samples "
                                      "(--samples)",
                                      hl_bytes_format(need, needt, sizeof needt), nlog, slots,
                                      limt, limb, hl_limit_hint(HL_LIMIT_MEMORY)));
    }
    if (m->check_only)
        slots = 1; /* a check never steps: what the run would need was checked above */
    m->nslots = (size_t)slots;
    m->nlog = nlog;
    m->log_var = idx;
    m->log_ptr = hl_calloc(nlog ? nlog : 1, sizeof *m->log_ptr);
    m->log_time = hl_calloc((size_t)slots, sizeof *m->log_time);
    m->log_values = hl_calloc((nlog ? nlog : 1) * (size_t)slots, sizeof *m->log_values);
    m->log_rows = hl_calloc((nlog ? nlog : 1) * (size_t)slots, sizeof *m->log_rows);
    m->sample_step = hl_calloc((size_t)slots + 1, sizeof *m->sample_step);
    if (!m->log_ptr || !m->log_time || !m->log_values || !m->log_rows || !m->sample_step)
        return HL_ERR_NOMEM;
    /* Touch every page now: calloc hands out untouched zero pages, and faulting them in
     * one by one during the run costs more than the logging itself (microseconds each in a
     * virtual machine). The run then never waits on the memory system's bookkeeping. */
    memset(m->log_values, 0, (nlog ? nlog : 1) * (size_t)slots * sizeof *m->log_values);
    memset(m->log_rows, 0, (nlog ? nlog : 1) * (size_t)slots * sizeof *m->log_rows);
    memset(m->log_time, 0, (size_t)slots * sizeof *m->log_time);
    for (size_t i = 0; i < nlog; i++)
        m->log_ptr[i] = m->vars[idx[i]].ptr;
    double interval = slots > 1 ? (st->stop - log_start) / (double)(slots - 1) : 0.0;
    for (long k = 0; k < slots; k++) {
        long sidx = nearest_step(log_start + (double)k * interval, st->start, st->step);
        if (sidx > m->nsteps)
            sidx = m->nsteps;
        if (k > 0 && sidx <= m->sample_step[k - 1])
            sidx = m->sample_step[k - 1] + 1; /* never two samples at one step */
        m->sample_step[k] = sidx;
    }
    m->sample_step[slots] = LONG_MAX;
    return HL_OK;
}

/* ------------------------------------------------------------------ init, top level ---- */

static hl_status init_list(hl_comp **list, size_t n)
{
    hl_status first = HL_OK;
    for (size_t i = 0; i < n; i++) {
        hl_comp *c = list[i];
        c->priv->inited = 1;
        hl_status s = c->type->init(c);
        if (s != HL_OK && first == HL_OK)
            first = s;
        if (s != HL_OK && hl_diag_errors(c->priv->model->diag) == 0)
            hl_comp_fail(c, s, NULL, "initialisation failed (%s)", hl_status_text(s));
    }
    return first;
}

/* Initialise the items of one group in load order (the C and Q lists are in stepping
 * order, by type). */
static hl_status init_group(hl_sys *s, hl_kind g)
{
    hl_status first = HL_OK;
    for (size_t i = 0; i < s->nitems; i++) {
        hl_comp *c = s->items[i];
        if (c->priv->group != g)
            continue;
        hl_status st = init_list(&c, 1);
        if (first == HL_OK)
            first = st;
    }
    return first;
}

static hl_status sys_init(hl_sys *s)
{
    hl_status a = init_list(s->s, s->ns); /* in dependency order */
    hl_status b = init_group(s, HL_KIND_C);
    hl_status c = init_group(s, HL_KIND_Q);
    return a != HL_OK ? a : b != HL_OK ? b : c;
}

/* Leave the components whose init() declared constant outputs (hl_comp_set_constant) out
 * of a step list, keeping the order of the rest. */
static size_t drop_constant(hl_comp **list, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (!list[i]->priv->constant)
            list[k++] = list[i];
    return k;
}

/* After every system is initialised: the step lists without the constant components, and
 * the serial step list (sys_groups in run.c): S, an item that runs the latches (when
 * there are any), C, Q. */
static hl_status final_lists(hl_model *m)
{
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_sys *s = m->systems[i];
        s->ns = drop_constant(s->s, s->ns);
        s->nc = drop_constant(s->c, s->nc);
        s->nq = drop_constant(s->q, s->nq);
        size_t nl = s->nlatch_c + s->nlatch_q > 0;
        s->nall = s->ns + nl + s->nc + s->nq;
        s->all = hl_calloc(s->nall ? s->nall : 1, sizeof *s->all);
        if (!s->all)
            return HL_ERR_NOMEM;
        s->latch_item.type = &latch_type;
        s->latch_item.name = "(latches)";
        s->latch_item.state = s;
        hl_comp **a = s->all;
        memcpy(a, s->s, s->ns * sizeof *a);
        a += s->ns;
        if (nl)
            *a++ = &s->latch_item;
        memcpy(a, s->c, s->nc * sizeof *a);
        memcpy(a + s->nc, s->q, s->nq * sizeof *a);
    }
    return HL_OK;
}

static hl_status sub_init(hl_comp *c)
{
    return sys_init(c->priv->sub);
}

static hl_status set_times(compile_ctx *cc)
{
    hl_model *m = cc->m;
    hl_sim_settings *st = &m->set;
    hl_where w = hl_where_file(m->source, m->root->loc.line);
    if (!(isfinite(st->start) && isfinite(st->stop) && isfinite(st->step)) || st->step <= 0 ||
        st->stop < st->start)
        return note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, w,
                                      "invalid simulation times: start %g, stop %g, step %g "
                                      "(need step > 0 and stop >= start)",
                                      st->start, st->stop, st->step));
    double nsteps = floor((st->stop - st->start) / st->step + 0.5);
    if (nsteps > 1e15)
        return note(cc, hl_diag_error(m->diag, HL_ERR_LIMIT, w, "too many steps (%g)", nsteps));
    if (st->samples < 1)
        return note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, w,
                                      "samples must be at least 1 (got %ld)", st->samples));
    if (st->has_log_start && (st->log_start < st->start || st->log_start > st->stop))
        return note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, w,
                                      "log_start %g is outside the run [%g, %g]", st->log_start,
                                      st->start, st->stop));
    m->nsteps = (long)nsteps;
    m->t = st->start;
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_sys *s = m->systems[i];
        s->t = st->start;
        double parent_dt = s->parent ? s->parent->dt : st->step;
        if (s->def->step > 0 && s->parent) {
            double ratio = parent_dt / s->def->step;
            double r = floor(ratio + 0.5);
            if (r < 1 || fabs(ratio - r) > 1e-9 * r) {
                hl_where ws = hl_loc_where(&s->self->priv->def->loc);
                ws.component = s->self->name;
                note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, ws,
                                       "subsystem step %g s does not divide its parent's step "
                                       "%g s",
                                       s->def->step, parent_dt));
                r = 1;
            }
            s->substeps = (long)r;
            s->dt = parent_dt / r;
        } else {
            s->dt = parent_dt;
            s->substeps = 1;
        }
    }
    for (size_t i = 0; i < m->ncomps; i++)
        m->comps[i]->dt = m->comps[i]->priv->sys->dt;
    return HL_OK;
}

static void conn_free(conn_ctx *x, hl_model *m)
{
    if (x->port_el)
        for (size_t i = 0; i < m->ncomps; i++)
            free(x->port_el[i]);
    free(x->port_el);
    if (x->boundary_el)
        for (size_t i = 0; i < m->nsystems; i++)
            free(x->boundary_el[i]);
    free(x->boundary_el);
    free(x->el);
    free(x->ta);
}

void hl_model_free_compiled(hl_model *m)
{
    if (m->pool) {
        hl_pool_destroy(m->pool);
        m->pool = NULL;
    }
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (!c)
            continue;
        if (!c->priv->sub) {
            /* private nodes of optional multi-ports and latch cells are owned per slot */
            for (int s = 0; s < c->priv->nslots; s++) {
                double *p = c->node ? c->node[s] : NULL;
                if (p && !(p >= m->nodes && p < m->nodes + m->nnodevals))
                    free(p);
            }
        }
        if (!m->arena) {
            /* not yet compacted (a failed init): the pieces are separate allocations */
            if (!c->priv->sub)
                free(c->state);
            free(c->par);
            free((void *)c->pin);
            free(c->node);
            free((void *)c->port_first);
            free((void *)c->port_count);
        }
        free((void *)c->text);
        free(c->priv->start);
        free(c->priv->input_param);
        free(c->priv);
        free((char *)c->name);
        if (!m->arena)
            free(c);
    }
    free(m->comps);
    m->comps = NULL;
    m->ncomps = m->capcomps = 0;
    free(m->arena);
    m->arena = NULL;
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_sys *s = m->systems[i];
        free(s->path);
        free(s->s);
        free(s->c);
        free(s->q);
        free(s->all);
        free(s->items);
        free(s->latch_src_c);
        free(s->latch_dst_c);
        free(s->latch_src_q);
        free(s->latch_dst_q);
        scope_free(s->scope);
        free(s);
    }
    free(m->systems);
    m->systems = NULL;
    m->nsystems = m->capsystems = 0;
    m->top = NULL;
    free(m->nodes);
    m->nodes = NULL;
    m->nnodevals = 0;
    for (size_t i = 0; i < m->nvars; i++)
        free(m->vars[i].name);
    free(m->vars);
    m->vars = NULL;
    m->nvars = m->capvars = 0;
    for (size_t i = 0; i < m->nparams; i++) {
        free(m->params[i].name);
        free(m->params[i].unit_owned);
    }
    free(m->params);
    m->params = NULL;
    m->nparams = m->capparams = 0;
    free(m->log_ptr);
    free(m->log_var);
    free(m->log_time);
    free(m->log_values);
    free(m->log_rows);
    m->log_rows = NULL;
    m->ntransposed = 0;
    free(m->sample_step);
    m->log_ptr = NULL;
    m->log_var = NULL;
    m->log_time = m->log_values = NULL;
    m->sample_step = NULL;
    m->nlog = m->nslots = m->nsampled = 0;
    m->compiled = 0;
    m->complete = 0;
    m->failed = 0;
    m->step_no = 0;
    m->finished = 0;
}

/* Memory layout for stepping: every component's hot data (the hl_comp itself, its node
 * pointers, parameter values and pointers, port tables and state) is copied into one arena,
 * block after block in the order the groups run (S, C, Q, subsystems' insides after their
 * item), each block cache-line aligned. Stepping then walks memory forward instead of
 * chasing a dozen small allocations per component. */
enum { ARENA_ALIGN = 64 };

static size_t align_up(size_t n)
{
    return (n + ARENA_ALIGN - 1) & ~(size_t)(ARENA_ALIGN - 1);
}

static size_t block_size(const hl_comp *c)
{
    if (c->priv->sub)
        return align_up(sizeof(hl_comp));
    size_t np = (size_t)c->priv->nports_all, npar = (size_t)c->type->nparams;
    size_t n = sizeof(hl_comp);
    n += (size_t)c->priv->nslots * sizeof(double *);
    n += np * sizeof(double *);
    n += npar * (sizeof(double *) + sizeof(double));
    n += 2 * np * sizeof(int);
    n = (n + 15) & ~(size_t)15;
    n += c->type->state_size;
    return align_up(n);
}

static void order_sys(hl_sys *s, hl_comp **out, size_t *k)
{
    hl_comp **lists[3] = {s->s, s->c, s->q};
    size_t ns[3] = {s->ns, s->nc, s->nq};
    for (int g = 0; g < 3; g++)
        for (size_t i = 0; i < ns[g]; i++) {
            out[(*k)++] = lists[g][i];
            if (lists[g][i]->priv->sub)
                order_sys(lists[g][i]->priv->sub, out, k);
        }
}

static hl_status compact(hl_model *m)
{
    size_t n = m->ncomps;
    hl_comp **order = hl_calloc(n ? n : 1, sizeof *order);
    hl_comp **moved = hl_calloc(n ? n : 1, sizeof *moved);
    if (!order || !moved) {
        free(order);
        free(moved);
        return HL_ERR_NOMEM;
    }
    size_t k = 0;
    order_sys(m->top, order, &k);
    size_t total = 0;
    for (size_t i = 0; i < k; i++)
        total += block_size(order[i]);
    char *arena = aligned_alloc(ARENA_ALIGN, total ? total : ARENA_ALIGN);
    if (!arena) {
        free(order);
        free(moved);
        return HL_ERR_NOMEM;
    }
    memset(arena, 0, total ? total : ARENA_ALIGN);
    char *p = arena;
    for (size_t i = 0; i < k; i++) {
        hl_comp *c = order[i];
        size_t bs = block_size(c);
        hl_comp *nc = (hl_comp *)(void *)p;
        *nc = *c;
        char *q = p + sizeof(hl_comp);
        if (!c->priv->sub) {
            size_t np = (size_t)c->priv->nports_all, npar = (size_t)c->type->nparams;
            size_t nsl = (size_t)c->priv->nslots;
            double **node = (double **)(void *)q;
            memcpy(node, c->node, nsl * sizeof *node);
            q += nsl * sizeof(double *);
            double **port_node = (double **)(void *)q;
            for (size_t j = 0; j < np; j++)
                port_node[j] = node[c->port_first[j]];
            q += np * sizeof(double *);
            const double **pin = (const double **)(void *)q;
            q += npar * sizeof(double *);
            double *par = (double *)(void *)q;
            memcpy(par, c->par, npar * sizeof *par);
            q += npar * sizeof(double);
            for (size_t j = 0; j < npar; j++)
                pin[j] = c->pin[j] == &c->par[j] ? &par[j] : c->pin[j];
            int *first = (int *)(void *)q;
            memcpy(first, c->port_first, np * sizeof *first);
            q += np * sizeof(int);
            int *count = (int *)(void *)q;
            memcpy(count, c->port_count, np * sizeof *count);
            q += np * sizeof(int);
            q = arena + (((size_t)(q - arena) + 15) & ~(size_t)15);
            void *state = NULL;
            if (c->type->state_size) {
                state = q;
                memcpy(state, c->state, c->type->state_size);
            }
            free(c->node);
            free((void *)c->pin);
            free(c->par);
            free((void *)c->port_first);
            free((void *)c->port_count);
            free(c->state);
            nc->node = node;
            nc->port_node = port_node;
            nc->pin = pin;
            nc->par = par;
            nc->port_first = first;
            nc->port_count = count;
            nc->state = state;
        }
        moved[c->priv->index] = nc;
        p += bs;
    }
    for (size_t i = 0; i < n; i++)
        m->comps[i] = moved[i];
    /* the old structs share priv with the new ones; read them before freeing */
    for (size_t si = 0; si < m->nsystems; si++) {
        hl_sys *s = m->systems[si];
        hl_comp **lists[4] = {s->items, s->s, s->c, s->q};
        size_t ns[4] = {s->nitems, s->ns, s->nc, s->nq};
        for (int g = 0; g < 4; g++)
            for (size_t i = 0; i < ns[g]; i++)
                lists[g][i] = moved[lists[g][i]->priv->index];
        if (s->self)
            s->self = moved[s->self->priv->index];
    }
    for (size_t i = 0; i < k; i++)
        free(order[i]);
    m->arena = arena;
    free(order);
    free(moved);
    return HL_OK;
}

/* Ports of each component: the declared ones, then one virtual signal input per input
 * parameter. */
static hl_status layout_ports(hl_model *m)
{
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        const hl_type *t = c->type;
        int nin = 0;
        for (int k = 0; k < t->nparams; k++)
            nin += (t->params[k].flags & HL_PAR_INPUT) != 0;
        int np = t->nports + nin;
        c->priv->nports_all = np;
        c->priv->input_param = hl_malloc((size_t)(np ? np : 1) * sizeof(int));
        c->port_first = hl_calloc((size_t)(np ? np : 1), sizeof(int));
        c->port_count = hl_calloc((size_t)(np ? np : 1), sizeof(int));
        if (!c->priv->input_param || !c->port_first || !c->port_count)
            return HL_ERR_NOMEM;
        for (int p = 0; p < t->nports; p++)
            c->priv->input_param[p] = -1;
        int p = t->nports;
        for (int k = 0; k < t->nparams; k++)
            if (t->params[k].flags & HL_PAR_INPUT)
                c->priv->input_param[p++] = k;
        if (t->state_size) {
            c->state = hl_calloc(1, t->state_size);
            if (!c->state)
                return HL_ERR_NOMEM;
        }
    }
    return HL_OK;
}

/* pin[] of input parameters: the connected signal, else the parameter itself. */
static void bind_inputs(hl_model *m)
{
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        for (int p = c->type->nports; p < c->priv->nports_all; p++) {
            int k = c->priv->input_param[p];
            if (c->port_count[p] > 0)
                c->pin[k] = &c->node[c->port_first[p]][HL_SIG_VALUE];
            else
                c->node[c->port_first[p]][HL_SIG_VALUE] = c->par[k];
        }
    }
}

static hl_status compile(hl_model *m, compile_ctx *cc, conn_ctx *x)
{
    hl_status s;
    m->compiled = 1; /* the definition is frozen from here; reset on failure */
    hl_sys *top = sys_new(m, NULL, m->root, "");
    if (!top)
        return HL_ERR_NOMEM;
    m->top = top;
    if ((s = instantiate(cc, top)) == HL_ERR_NOMEM)
        return s;
    if (cc->first != HL_OK)
        return cc->first;
    if ((s = set_times(cc)) == HL_ERR_NOMEM || cc->first != HL_OK)
        return cc->first != HL_OK ? cc->first : s;
    if ((s = layout_ports(m)) != HL_OK)
        return s;
    if ((s = system_params(cc)) == HL_ERR_NOMEM)
        return s;
    if (cc->first != HL_OK)
        return cc->first;
    if ((s = connect_all(cc, x)) == HL_ERR_NOMEM)
        return s;
    if (cc->first != HL_OK)
        return cc->first;
    if ((s = build_nodes(cc, x)) != HL_OK)
        return s;
    if ((s = assign_slots(cc, x)) != HL_OK)
        return s;
    if (cc->first != HL_OK)
        return cc->first;
    if ((s = build_groups(cc, x)) == HL_ERR_NOMEM)
        return s;
    if (cc->first != HL_OK)
        return cc->first;
    if ((s = node_starts(cc, x)) != HL_OK)
        return s;
    if (cc->first != HL_OK)
        return cc->first;
    bind_inputs(m);
    if ((s = build_vars(cc, x)) != HL_OK)
        return s;
    if ((s = build_logs(cc)) != HL_OK)
        return s;
    if (cc->first != HL_OK)
        return cc->first;
    if ((s = compact(m)) != HL_OK)
        return s;
    /* initialise S, C, Q of the top system (subsystems initialise inside their slot) */
    m->t = m->set.start;
    if ((s = sys_init(top)) != HL_OK)
        return note(cc, s);
    return final_lists(m);
}

hl_status hl_model_init_compiled(hl_model *m, const hl_run_opts *opts);
hl_status hl_model_init_compiled(hl_model *m, const hl_run_opts *opts)
{
    if (m->compiled)
        return hl_diag_error(m->diag, HL_ERR_STATE, hl_where_file(m->source, 0),
                             "the model is already initialised");
    m->opts = opts ? *opts : hl_run_opts_default();
    compile_ctx cc = {m, hl_registry_units(m->reg), HL_OK, {0}, 0};
    conn_ctx x = {0};
    hl_status s = compile(m, &cc, &x);
    conn_free(&x, m);
    if (s == HL_ERR_NOMEM)
        hl_diag_error(m->diag, HL_ERR_NOMEM, hl_where_file(m->source, 0),
                      "out of memory while building the model");
    if (s != HL_OK) {
        /* components already initialised get their finish() */
        for (size_t i = 0; i < m->ncomps; i++) {
            hl_comp *c = m->comps[i];
            if (c->type->finish && c->priv->inited)
                c->type->finish(c);
        }
        hl_model_free_compiled(m);
        return s;
    }
    return HL_OK;
}
