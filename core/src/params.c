/* hoplite — the parameters stage of the build (params.h).
 *
 * Every system has a scope: its parameters, evaluated lazily in dependency order (a
 * parameter's expression may name others of its system and of the systems around it), with
 * a subsystem item's overrides evaluated in the parent's scope. Component parameters and
 * start values are then expressions in the scope of their component's system. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "def.h"
#include "expr.h"
#include "memory.h"
#include "params.h"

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

struct hl_scope {
    struct hl_scope *parent;
    hl_sys *sys;
    scope_entry *e;
    size_t n;
};

typedef struct lookup_ctx {
    compile_ctx *cc;
    hl_scope *scope;
} lookup_ctx;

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
        return cc_note(cc, hl_diag_error(cc->m->diag, HL_ERR_EXPR, w,
                                      "parameter cycle: %s", chain));
    }
    if (cc->depth >= (int)(sizeof cc->stack / sizeof cc->stack[0])) {
        e->state = P_FAILED;
        return cc_note(cc, hl_diag_error(cc->m->diag, HL_ERR_LIMIT, w,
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
        return cc_note(cc, s);
    }
    e->state = P_DONE;
    return HL_OK;
}

void hl_scope_free(hl_scope *sc)
{
    if (!sc)
        return;
    for (size_t i = 0; i < sc->n; i++)
        hl_dim_free(sc->e[i].dim);
    free(sc->e);
    free(sc);
}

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
                cc_note(cc, hl_diag_error(cc->m->diag, HL_ERR_UNKNOWN_NAME, w,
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

/* name: in m->names (NULL: it could not be made). */
static hl_status add_param_entry(hl_model *m, char *name, double v, const char *unit,
                                 const char *text)
{
    if (!hl_grow(&m->params, &m->capparams, m->nparams, sizeof *m->params))
        return HL_ERR_NOMEM;
    hl_param_entry *e = &m->params[m->nparams++];
    e->name = name;
    e->value = v;
    e->unit = unit;
    e->text = text;
    e->unit_owned = NULL;
    return name ? HL_OK : HL_ERR_NOMEM;
}

/* hl_params_eval; and, for a value of any dimension (HL_UNIT_ANY), its SI unit as hoplite
 * spells it into carried[n] ("m" for "20 mm"; "" for a plain or dimensionless number). */
static hl_status eval_carried(compile_ctx *cc, hl_scope *sc, const char *text,
                              const char *unit, hl_where w, double *out, char *carried,
                              size_t n)
{
    lookup_ctx lc = {cc, sc};
    hl_dim *dim = NULL;
    double v;
    hl_status s = hl_expr_eval(cc->u, text, scope_lookup, &lc, &v, &dim, cc->m->diag, w);
    if (s != HL_OK)
        return cc_note(cc, s);
    s = hl_units_from_si(cc->u, dim, v, unit, out);
    if (carried && n) {
        carried[0] = '\0';
        if (s == HL_OK && !hl_dim_is_one(cc->u, dim))
            hl_dim_format(cc->u, dim, carried, n);
    }
    if (s != HL_OK) {
        char got[128];
        hl_dim_format(cc->u, dim, got, sizeof got);
        hl_diag_error(cc->m->diag, HL_ERR_UNIT, w,
                      "'%s' has the unit %s; expected a value in %s", text, got,
                      unit && *unit ? unit : "1 (dimensionless)");
        cc_note(cc, HL_ERR_UNIT);
        /* a model parameter used as the value: say also where it is defined */
        const scope_entry *def = NULL;
        for (const hl_scope *p = sc; p && !def; p = p->parent)
            for (size_t i = 0; i < p->n && !def; i++)
                if (strcmp(p->e[i].name, text) == 0 && p->e[i].loc)
                    def = &p->e[i];
        if (def) {
            hl_where dw = hl_loc_where(def->loc);
            dw.variable = def->name;
            char at[300] = "";
            if (w.file)
                snprintf(at, sizeof at, " at %s:%d", w.file, w.line);
            hl_diag_add(cc->m->diag, HL_OK, HL_LEVEL_INFO, dw,
                        "defined here as '%s' (%s), used%s where a value in %s is expected",
                        def->value, got, at, unit && *unit ? unit : "1");
        }
    }
    hl_dim_free(dim);
    return s;
}

hl_status hl_params_eval(compile_ctx *cc, hl_scope *sc, const char *text, const char *unit,
                         hl_where w, double *out)
{
    return eval_carried(cc, sc, text, unit, w, out, NULL, 0);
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
        char *full = hl_strpool_cat3(&m->names, c->name, ".", pd->name);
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
            char carried[128];
            if (eval_carried(cc, sc, set->value, pd->unit, w, &v, carried, sizeof carried) !=
                HL_OK)
                continue;
            /* the unit a source's values carry to its output (logs.c, signal units): the
             * one dimension of its any-dimension parameters, "" when they disagree */
            if (strcmp(pd->unit, HL_UNIT_ANY) == 0 && carried[0] && !c->priv->par_mixed) {
                if (!c->priv->par_unit)
                    c->priv->par_unit = hl_strpool_cat3(&m->names, carried, "", "");
                else if (strcmp(c->priv->par_unit, carried) != 0)
                    c->priv->par_mixed = 1;
            }
            if (!(v >= pd->min && v <= pd->max)) {
                hl_diag_error(m->diag, HL_ERR_RANGE, w,
                              "%s = %g %s is outside its range [%g, %g] %s", pd->name, v,
                              pd->unit, pd->min, pd->max, pd->unit);
                cc_note(cc, HL_ERR_RANGE);
            } else if ((pd->flags & HL_PAR_INTEGER) && v != floor(v)) {
                hl_diag_error(m->diag, HL_ERR_RANGE, w, "%s = %g must be a whole number",
                              pd->name, v);
                cc_note(cc, HL_ERR_RANGE);
            }
        }
        c->par[i] = v;
        if (add_param_entry(m, full, v, pd->unit, NULL) != HL_OK)
            return HL_ERR_NOMEM;
    }
    return HL_OK;
}

/* Number of node slots per port are known only after connections; starts are filled then. */

hl_status hl_stage_params(compile_ctx *cc)
{
    hl_model *m = cc->m;
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_status s = make_scope(cc, m->systems[i]);
        if (s != HL_OK)
            return cc_note(cc, s);
    }
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_scope *sc = m->systems[i]->scope;
        for (size_t k = 0; k < sc->n; k++) {
            if (eval_entry(cc, sc, &sc->e[k]) != HL_OK)
                continue;
            char unit[128] = "";
            if (!hl_dim_is_wild(sc->e[k].dim))
                hl_dim_format(cc->u, sc->e[k].dim, unit, sizeof unit);
            char *full = hl_strpool_cat3(&m->names, m->systems[i]->path, sc->e[k].name, "");
            if (add_param_entry(m, full, sc->e[k].v, NULL, NULL) != HL_OK)
                return cc_note(cc, HL_ERR_NOMEM);
            m->params[m->nparams - 1].unit_owned = hl_strdup(unit);
            m->params[m->nparams - 1].unit = m->params[m->nparams - 1].unit_owned;
        }
    }
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        if (comp_params(cc, c) == HL_ERR_NOMEM)
            return cc_note(cc, HL_ERR_NOMEM);
    }
    return HL_OK;
}
