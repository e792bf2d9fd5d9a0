/* hoplite — the model definition tree (model.h, "definition tree"). */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "def.h"
#include "memory.h"
#include "model.h"
#include "registry.h"

/* Grow an array held as (ptr, n) without a capacity field: capacity is the next power of
 * two >= n (at least 4), so growth happens when n is 0 or a power of two. */
static int grow_pow2(void *arrp, size_t n, size_t es)
{
    if (n >= 4 && (n & (n - 1)) != 0)
        return 1;
    void **arr = arrp;
    size_t cap = n < 4 ? 4 : 2 * n;
    if (n > 0 && n < 4)
        return 1;
    void *p = hl_realloc(*arr, cap * es);
    if (!p)
        return 0;
    *arr = p;
    return 1;
}

int hl_loc_set(hl_loc *l, hl_where w)
{
    l->file = w.file ? hl_strdup(w.file) : NULL;
    l->line = w.line;
    return !w.file || l->file;
}

hl_where hl_loc_where(const hl_loc *l)
{
    return hl_where_file(l->file, l->line);
}

static int valid_name(const char *s)
{
    if (!s || !(isalpha((unsigned char)*s) || *s == '_'))
        return 0;
    for (const char *p = s; *p; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_' || *p == '-'))
            return 0;
    return 1;
}

static void param_free(hl_def_param *p)
{
    free(p->name);
    free(p->value);
    free(p->loc.file);
}

static void comp_free(hl_def_comp *c)
{
    free(c->type);
    free(c->name);
    for (size_t i = 0; i < c->nparams; i++)
        param_free(&c->params[i]);
    free(c->params);
    for (size_t i = 0; i < c->nstarts; i++) {
        free(c->starts[i].port);
        free(c->starts[i].var);
        free(c->starts[i].value);
        free(c->starts[i].loc.file);
    }
    free(c->starts);
    if (c->sub)
        hl_def_system_free(c->sub);
    free(c->loc.file);
}

void hl_def_system_free(hl_def_system *s)
{
    if (!s)
        return;
    free(s->name);
    free(s->file_ref);
    free(s->source);
    for (size_t i = 0; i < s->nparams; i++)
        param_free(&s->params[i]);
    free(s->params);
    for (size_t i = 0; i < s->ncomps; i++) {
        comp_free(s->comps[i]);
        free(s->comps[i]);
    }
    free(s->comps);
    for (size_t i = 0; i < s->nconnects; i++) {
        free(s->connects[i].from);
        free(s->connects[i].to);
        free(s->connects[i].loc.file);
    }
    free(s->connects);
    for (size_t i = 0; i < s->nports; i++) {
        free(s->ports[i].name);
        free(s->ports[i].loc.file);
    }
    free(s->ports);
    free(s->loc.file);
    free(s);
}

static hl_status check_state(hl_model *m, hl_where loc)
{
    if (m->compiled)
        return hl_diag_error(m->diag, HL_ERR_STATE, loc,
                             "the model is already initialised; change the definition before "
                             "hl_model_init");
    return HL_OK;
}

hl_status hl_def_add_param(hl_model *m, hl_def_system *s, const char *name, const char *value,
                           hl_where loc)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    if (!valid_name(name) || strchr(name, '-'))
        return hl_diag_error(m->diag, HL_ERR_PARSE, loc,
                             "invalid parameter name '%s' (letters, digits and '_', not "
                             "starting with a digit)",
                             name ? name : "");
    for (size_t i = 0; i < s->nparams; i++)
        if (strcmp(s->params[i].name, name) == 0)
            return hl_diag_error(m->diag, HL_ERR_DUPLICATE, loc,
                                 "parameter '%s' is already defined at %s:%d", name,
                                 s->params[i].loc.file ? s->params[i].loc.file : "?",
                                 s->params[i].loc.line);
    if (!grow_pow2(&s->params, s->nparams, sizeof *s->params))
        return HL_ERR_NOMEM;
    hl_def_param *p = &s->params[s->nparams];
    memset(p, 0, sizeof *p);
    p->name = hl_strdup(name);
    p->value = hl_strdup(value ? value : "");
    int loc_ok = hl_loc_set(&p->loc, loc);
    if (!p->name || !p->value || !loc_ok) {
        param_free(p); /* never counted: the list holds only whole entries */
        return HL_ERR_NOMEM;
    }
    s->nparams++;
    s->edited = 1;
    return HL_OK;
}

/* The key of item `name` of system s in m->defnames: s's address in hex, '/', the name.
 * In buf when it fits (n bytes), else in a new allocation the caller frees (NULL when out
 * of memory). Names have no length limit. */
static char *item_key(const hl_def_system *s, const char *name, char *buf, size_t n)
{
    char head[2 * sizeof(uintptr_t) + 2];
    uintptr_t a = (uintptr_t)s;
    size_t k = 0;
    do {
        head[k++] = "0123456789abcdef"[a & 15u];
        a >>= 4;
    } while (a);
    for (size_t i = 0; i < k / 2; i++) {
        char t = head[i];
        head[i] = head[k - 1 - i];
        head[k - 1 - i] = t;
    }
    head[k++] = '/';
    head[k] = '\0';
    size_t len = hl_concat3(buf, n, head, name, "");
    return len < n ? buf : hl_strcat3(head, name, "");
}

/* A new item named `name` for s (name checked, room made in s->comps), not yet listed:
 * see list_item. *out is the item (NULL when it could not be allocated). */
static hl_status new_item(hl_model *m, hl_def_system *s, const char *name, hl_where loc,
                          hl_def_comp **out)
{
    if (!valid_name(name))
        return hl_diag_error(m->diag, HL_ERR_PARSE, loc,
                             "invalid component name '%s' (letters, digits, '_' and '-', "
                             "starting with a letter or '_')",
                             name ? name : "");
    char small[256];
    char *key = item_key(s, name, small, sizeof small);
    if (!key)
        return HL_ERR_NOMEM;
    size_t prev;
    int dup = hl_map_get(&m->defnames, key, &prev);
    if (key != small)
        free(key);
    if (dup) {
        const hl_def_comp *o = s->comps[prev];
        return hl_diag_error(m->diag, HL_ERR_DUPLICATE, loc,
                             "duplicate name '%s' (first defined at %s:%d)", name,
                             o->loc.file ? o->loc.file : "?", o->loc.line);
    }
    if (!grow_pow2(&s->comps, s->ncomps, sizeof *s->comps))
        return HL_ERR_NOMEM;
    hl_def_comp *c = hl_calloc(1, sizeof *c);
    if (!c)
        return HL_ERR_NOMEM;
    c->name = hl_strdup(name);
    int loc_ok = hl_loc_set(&c->loc, loc);
    *out = c;
    return c->name && loc_ok ? HL_OK : HL_ERR_NOMEM;
}

/* List an item made by new_item (and completed by the caller) in s; on failure the item
 * is freed. Items enter the tree whole, so that a failed allocation never leaves a
 * component without a type or a subsystem without its system. */
static hl_status list_item(hl_model *m, hl_def_system *s, hl_def_comp *c, hl_status st)
{
    char small[256];
    char *key = st == HL_OK ? item_key(s, c->name, small, sizeof small) : NULL;
    if (st == HL_OK && (!key || hl_map_put(&m->defnames, key, s->ncomps) < 0))
        st = HL_ERR_NOMEM;
    if (key != small)
        free(key);
    if (st != HL_OK) {
        comp_free(c);
        free(c);
        return st;
    }
    c->owner = s;
    s->comps[s->ncomps++] = c;
    s->edited = 1;
    return HL_OK;
}

hl_status hl_def_add_component(hl_model *m, hl_def_system *s, const char *type,
                               const char *name, hl_where loc, hl_def_comp **out)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    if (out)
        *out = NULL;
    const hl_type *t = type ? hl_registry_find(m->reg, type) : NULL;
    if (!t) {
        const char *sug = type ? hl_registry_suggest(m->reg, type) : NULL;
        hl_where w = loc;
        w.component = name;
        return hl_diag_error(m->diag, HL_ERR_UNKNOWN_TYPE, w,
                             "unknown component type '%s'%s%s%s (hoplite components lists "
                             "the library)",
                             type ? type : "", sug ? "; did you mean '" : "", sug ? sug : "",
                             sug ? "'?" : "");
    }
    hl_def_comp *c = NULL;
    st = new_item(m, s, name, loc, &c);
    if (!c)
        return st;
    c->type = hl_strdup(type);
    if (st == HL_OK && !c->type)
        st = HL_ERR_NOMEM;
    st = list_item(m, s, c, st);
    if (out && st == HL_OK)
        *out = c;
    return st;
}

hl_status hl_def_add_subsystem(hl_model *m, hl_def_system *parent, const char *name,
                               const char *file_ref, hl_where loc, hl_def_comp **out)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    if (out)
        *out = NULL;
    hl_def_comp *c = NULL;
    st = new_item(m, parent, name, loc, &c);
    if (!c)
        return st;
    c->sub = hl_calloc(1, sizeof *c->sub);
    if (c->sub) {
        c->sub->name = hl_strdup(name);
        c->sub->file_ref = file_ref ? hl_strdup(file_ref) : NULL;
        int loc_ok = hl_loc_set(&c->sub->loc, loc);
        if (!c->sub->name || !loc_ok || (file_ref && !c->sub->file_ref))
            st = HL_ERR_NOMEM;
    } else {
        st = HL_ERR_NOMEM;
    }
    st = list_item(m, parent, c, st);
    if (out && st == HL_OK)
        *out = c;
    return st;
}

hl_status hl_def_set_param(hl_model *m, hl_def_comp *c, const char *name, const char *value,
                           hl_where loc)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    hl_where w = loc;
    w.component = c->name;
    if (c->type) {
        const hl_type *t = hl_registry_find(m->reg, c->type);
        if (t && hl_type_param_index(t, name) < 0) {
            char list[1024] = "";
            size_t k = 0;
            const char *names[256];
            int nn = t->nparams < 256 ? t->nparams : 256;
            for (int i = 0; i < t->nparams && k < sizeof list; i++) {
                k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", i ? ", " : "",
                                      t->params[i].name);
                if (i < nn)
                    names[i] = t->params[i].name;
            }
            const char *sug = hl_suggest_among(name, names, (size_t)nn);
            w.variable = name;
            return hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                 "%s has no parameter '%s'%s%s%s; its parameters are: %s",
                                 c->type, name, sug ? " (did you mean '" : "", sug ? sug : "",
                                 sug ? "'?)" : "", t->nparams ? list : "(none)");
        }
    }
    if (c->owner)
        c->owner->edited = 1;
    for (size_t i = 0; i < c->nparams; i++) {
        if (strcmp(c->params[i].name, name) == 0) {
            char *v = hl_strdup(value ? value : "");
            if (!v)
                return HL_ERR_NOMEM;
            free(c->params[i].value);
            c->params[i].value = v;
            free(c->params[i].loc.file);
            /* a lost file name leaves the entry whole, only without its file */
            return hl_loc_set(&c->params[i].loc, loc) ? HL_OK : HL_ERR_NOMEM;
        }
    }
    if (!grow_pow2(&c->params, c->nparams, sizeof *c->params))
        return HL_ERR_NOMEM;
    hl_def_param *p = &c->params[c->nparams];
    memset(p, 0, sizeof *p);
    p->name = hl_strdup(name);
    p->value = hl_strdup(value ? value : "");
    int loc_ok = hl_loc_set(&p->loc, loc);
    if (!p->name || !p->value || !loc_ok) {
        param_free(p);
        return HL_ERR_NOMEM;
    }
    c->nparams++;
    return HL_OK;
}

hl_status hl_def_set_start(hl_model *m, hl_def_comp *c, const char *port, const char *var,
                           const char *value, hl_where loc)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    hl_where w = loc;
    w.component = c->name;
    if (!c->type)
        return hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                             "start values are set on components, not on subsystem '%s'",
                             c->name);
    const hl_type *t = hl_registry_find(m->reg, c->type);
    int pi = t ? hl_type_port_index(t, port) : -1;
    if (pi < 0)
        return hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w, "%s has no port '%s'", c->type,
                             port);
    if (hl_domain_var_index(t->ports[pi].domain, var) < 0) {
        const hl_domain_info *di = hl_domain_get(t->ports[pi].domain);
        char list[256] = "";
        size_t k = 0;
        for (int i = 0; i < di->nvars && k < sizeof list; i++)
            k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", i ? ", " : "",
                                  di->vars[i].name);
        return hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                             "port '%s' (%s) has no variable '%s'; its variables are: %s",
                             port, di->name, var, list);
    }
    if (c->owner)
        c->owner->edited = 1;
    for (size_t i = 0; i < c->nstarts; i++) {
        if (strcmp(c->starts[i].port, port) == 0 && strcmp(c->starts[i].var, var) == 0) {
            char *v = hl_strdup(value ? value : "");
            if (!v)
                return HL_ERR_NOMEM;
            free(c->starts[i].value);
            c->starts[i].value = v;
            return HL_OK;
        }
    }
    if (!grow_pow2(&c->starts, c->nstarts, sizeof *c->starts))
        return HL_ERR_NOMEM;
    hl_def_start *s = &c->starts[c->nstarts];
    memset(s, 0, sizeof *s);
    s->port = hl_strdup(port);
    s->var = hl_strdup(var);
    s->value = hl_strdup(value ? value : "");
    int loc_ok = hl_loc_set(&s->loc, loc);
    if (!s->port || !s->var || !s->value || !loc_ok) {
        free(s->port);
        free(s->var);
        free(s->value);
        free(s->loc.file);
        return HL_ERR_NOMEM;
    }
    c->nstarts++;
    return HL_OK;
}

hl_status hl_def_set_orient(hl_def_comp *c, int rotate, int flip)
{
    if ((rotate != 0 && rotate != 90 && rotate != 180 && rotate != 270) ||
        (flip != 0 && flip != 'h' && flip != 'v'))
        return HL_ERR_RANGE;
    if (c->owner && (c->rotate != rotate || c->flip != flip))
        c->owner->edited = 1;
    c->rotate = rotate;
    c->flip = flip;
    return HL_OK;
}

void hl_def_set_xy(hl_def_comp *c, double x, double y)
{
    if (c->owner)
        c->owner->edited = 1;
    c->has_xy = 1;
    c->x = x;
    c->y = y;
}

hl_status hl_def_add_port(hl_model *m, hl_def_system *s, const char *name, hl_where loc,
                          hl_def_port **out)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    if (out)
        *out = NULL;
    if (!valid_name(name) || strchr(name, '-'))
        return hl_diag_error(m->diag, HL_ERR_PARSE, loc, "invalid port name '%s'",
                             name ? name : "");
    for (size_t i = 0; i < s->nports; i++)
        if (strcmp(s->ports[i].name, name) == 0)
            return hl_diag_error(m->diag, HL_ERR_DUPLICATE, loc, "duplicate port '%s'", name);
    if (!grow_pow2(&s->ports, s->nports, sizeof *s->ports))
        return HL_ERR_NOMEM;
    hl_def_port *p = &s->ports[s->nports];
    memset(p, 0, sizeof *p);
    p->name = hl_strdup(name);
    int loc_ok = hl_loc_set(&p->loc, loc);
    if (!p->name || !loc_ok) {
        free(p->name);
        free(p->loc.file);
        return HL_ERR_NOMEM;
    }
    s->nports++;
    s->edited = 1;
    if (out)
        *out = p;
    return HL_OK;
}

hl_status hl_def_add_connect(hl_model *m, hl_def_system *s, const char *from, const char *to,
                         hl_where loc)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    if (!from || !to || !*from || !*to)
        return hl_diag_error(m->diag, HL_ERR_PARSE, loc, "a connection needs 'from' and 'to'");
    if (!grow_pow2(&s->connects, s->nconnects, sizeof *s->connects))
        return HL_ERR_NOMEM;
    hl_def_connect *c = &s->connects[s->nconnects];
    memset(c, 0, sizeof *c);
    c->from = hl_strdup(from);
    c->to = hl_strdup(to);
    int loc_ok = hl_loc_set(&c->loc, loc);
    if (!c->from || !c->to || !loc_ok) {
        free(c->from);
        free(c->to);
        free(c->loc.file);
        return HL_ERR_NOMEM;
    }
    s->nconnects++;
    s->edited = 1;
    return HL_OK;
}

hl_status hl_def_add_log(hl_model *m, const char *var, hl_where loc)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    if (!var || !*var)
        return hl_diag_error(m->diag, HL_ERR_PARSE, loc, "empty log variable name");
    if (!hl_grow(&m->logs, &m->caplogs, m->nlogs, sizeof *m->logs))
        return HL_ERR_NOMEM;
    hl_def_log *l = &m->logs[m->nlogs];
    l->var = hl_strdup(var);
    int loc_ok = hl_loc_set(&l->loc, loc);
    if (!l->var || !loc_ok) {
        free(l->var);
        free(l->loc.file);
        return HL_ERR_NOMEM;
    }
    m->nlogs++;
    return HL_OK;
}

hl_status hl_def_add_plugin(hl_model *m, const char *path, hl_where loc)
{
    if (!path || !*path)
        return hl_diag_error(m->diag, HL_ERR_PARSE, loc, "empty plug-in path");
    if (!hl_grow(&m->plugins, &m->capplugins, m->nplugins, sizeof *m->plugins))
        return HL_ERR_NOMEM;
    hl_def_plugin *p = &m->plugins[m->nplugins];
    p->path = hl_strdup(path);
    int loc_ok = hl_loc_set(&p->loc, loc);
    if (!p->path || !loc_ok) {
        free(p->path);
        free(p->loc.file);
        return HL_ERR_NOMEM;
    }
    m->nplugins++;
    return HL_OK;
}

hl_status hl_def_add_display(hl_model *m, const char *var, const char *unit, hl_where loc)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    if (!var || !*var || !unit || !*unit)
        return hl_diag_error(m->diag, HL_ERR_PARSE, loc,
                             "a display unit needs a variable name and a unit");
    if (!hl_grow(&m->displays, &m->capdisplays, m->ndisplays, sizeof *m->displays))
        return HL_ERR_NOMEM;
    hl_def_display *e = &m->displays[m->ndisplays];
    e->var = hl_strdup(var);
    e->unit = hl_strdup(unit);
    int loc_ok = hl_loc_set(&e->loc, loc);
    if (!e->var || !e->unit || !loc_ok) {
        free(e->var);
        free(e->unit);
        free(e->loc.file);
        return HL_ERR_NOMEM;
    }
    m->ndisplays++;
    return HL_OK;
}

size_t hl_model_ndisplaydefs(const hl_model *m) { return m->ndisplays; }
const hl_def_display *hl_model_displaydef(const hl_model *m, size_t i)
{
    return i < m->ndisplays ? &m->displays[i] : NULL;
}

int hl_display_key_match(const char *key, size_t keylen, const char *name)
{
    size_t n = strlen(name);
    if (n == keylen && strncmp(key, name, keylen) == 0)
        return 2;
    const char *last = strrchr(name, '.');
    last = last ? last + 1 : name;
    return strlen(last) == keylen && strncmp(key, last, keylen) == 0 ? 1 : 0;
}

size_t hl_model_nlogdefs(const hl_model *m) { return m->nlogs; }
const hl_def_log *hl_model_logdef(const hl_model *m, size_t i)
{
    return i < m->nlogs ? &m->logs[i] : NULL;
}
size_t hl_model_nplugins(const hl_model *m) { return m->nplugins; }
const hl_def_plugin *hl_model_plugin(const hl_model *m, size_t i)
{
    return i < m->nplugins ? &m->plugins[i] : NULL;
}

void hl_model_clear_logs(hl_model *m)
{
    for (size_t i = 0; i < m->nlogs; i++) {
        free(m->logs[i].var);
        free(m->logs[i].loc.file);
    }
    m->nlogs = 0;
}

hl_def_comp *hl_def_find(const hl_def_system *s, const char *name)
{
    for (size_t i = 0; i < s->ncomps; i++)
        if (strcmp(s->comps[i]->name, name) == 0)
            return s->comps[i];
    return NULL;
}

hl_status hl_model_override(hl_model *m, const char *fullname, const char *value,
                            hl_where loc)
{
    hl_status st = check_state(m, loc);
    if (st != HL_OK)
        return st;
    hl_where w = loc;
    w.variable = fullname;
    /* walk "a.b.c.param": a, b are subsystem items, c a component or subsystem, param last */
    hl_def_system *s = m->root;
    const char *p = fullname;
    for (;;) {
        const char *dot = strchr(p, '.');
        if (!dot) {
            /* p is a parameter of system s */
            for (size_t i = 0; i < s->nparams; i++) {
                if (strcmp(s->params[i].name, p) == 0) {
                    char *v = hl_strdup(value);
                    if (!v)
                        return HL_ERR_NOMEM;
                    free(s->params[i].value);
                    s->params[i].value = v;
                    s->edited = 1;
                    return HL_OK;
                }
            }
            return hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                 "no parameter '%s' in %s%s (give a model parameter, or "
                                 "component.parameter)",
                                 p, s == m->root ? "the model" : "subsystem ",
                                 s == m->root ? "" : s->name);
        }
        char *head = hl_strndup(p, (size_t)(dot - p)); /* names have no length limit */
        if (!head)
            return HL_ERR_NOMEM;
        hl_def_comp *c = hl_def_find(s, head);
        if (!c) {
            st = hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                               "no component or subsystem '%s'%s%s", head,
                               s == m->root ? "" : " in subsystem ",
                               s == m->root ? "" : s->name);
            free(head);
            return st;
        }
        free(head);
        const char *rest = dot + 1;
        if (c->sub && strchr(rest, '.')) {
            s = c->sub;
            p = rest;
            continue;
        }
        if (c->sub) {
            /* a subsystem parameter: an override on the item, checked at init */
            int known = 0;
            for (size_t i = 0; i < c->sub->nparams; i++)
                known |= strcmp(c->sub->params[i].name, rest) == 0;
            if (!known)
                return hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                     "subsystem '%s' has no parameter '%s'", c->name, rest);
        }
        return hl_def_set_param(m, c, rest, value, loc);
    }
}

hl_status hl_model_override_arg(hl_model *m, const char *arg, hl_where loc)
{
    const char *eq = strchr(arg, '=');
    if (!eq || eq == arg)
        return hl_diag_error(m->diag, HL_ERR_USAGE, loc,
                             "'%s' is not of the form NAME=VALUE", arg);
    size_t n = (size_t)(eq - arg);
    while (n && arg[n - 1] == ' ')
        n--;
    char *name = hl_strndup(arg, n); /* names have no length limit */
    if (!name)
        return HL_ERR_NOMEM;
    const char *v = eq + 1;
    while (*v == ' ')
        v++;
    hl_status st = hl_model_override(m, name, v, loc);
    free(name);
    return st;
}

