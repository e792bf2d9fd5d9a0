/* hoplite — model and registry documents in JSON (hoplite/netlist_json.h). */
#include <hoplite/netlist_json.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include <hoplite/alloc.h>
#include <hoplite/netlist.h>
#include <hoplite/node.h>

#include "edited.h"

/* ------------------------------------------------------------------ writing ---- */

static int add_str(cJSON *o, const char *k, const char *v)
{
    return cJSON_AddItemToObject(o, k, v ? cJSON_CreateString(v) : cJSON_CreateNull());
}

static int add_num(cJSON *o, const char *k, double v)
{
    return cJSON_AddItemToObject(o, k, isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull());
}

static cJSON *param_list(const hl_def_param *p, size_t n)
{
    cJSON *a = cJSON_CreateArray();
    for (size_t i = 0; a && i < n; i++) {
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(a, o) || !add_str(o, "name", p[i].name) ||
            !add_str(o, "value", p[i].value)) {
            cJSON_Delete(a);
            return NULL;
        }
    }
    return a;
}

static cJSON *system_json(const hl_def_system *s);

static cJSON *item_json(const hl_def_comp *c)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return NULL;
    int ok = add_str(o, "name", c->name);
    if (c->type)
        ok = ok && add_str(o, "type", c->type);
    if (c->has_xy)
        ok = ok && add_num(o, "x", c->x) && add_num(o, "y", c->y);
    if (c->rotate)
        ok = ok && add_num(o, "rotate", c->rotate);
    if (c->flip)
        ok = ok && add_str(o, "flip", c->flip == 'v' ? "v" : "h");
    ok = ok && cJSON_AddItemToObject(o, "params", param_list(c->params, c->nparams));
    if (c->type) {
        cJSON *st = cJSON_CreateArray();
        ok = ok && cJSON_AddItemToObject(o, "starts", st);
        for (size_t i = 0; ok && i < c->nstarts; i++) {
            cJSON *e = cJSON_CreateObject();
            ok = e && cJSON_AddItemToArray(st, e) && add_str(e, "port", c->starts[i].port) &&
                 add_str(e, "var", c->starts[i].var) && add_str(e, "value", c->starts[i].value);
        }
    }
    if (c->sub)
        ok = ok && cJSON_AddItemToObject(o, "system", system_json(c->sub));
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

static cJSON *system_json(const hl_def_system *s)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return NULL;
    int ok = add_str(o, "name", s->name);
    if (s->step > 0.0)
        ok = ok && add_num(o, "step", s->step);
    if (s->file_ref)
        ok = ok && add_str(o, "file", s->file_ref) && add_str(o, "source", s->source) &&
             cJSON_AddBoolToObject(o, "edited", nl_changed_since_read(s));
    ok = ok && cJSON_AddItemToObject(o, "params", param_list(s->params, s->nparams));
    cJSON *ports = cJSON_CreateArray(), *items = cJSON_CreateArray(),
          *conns = cJSON_CreateArray();
    ok = ok && cJSON_AddItemToObject(o, "ports", ports) &&
         cJSON_AddItemToObject(o, "items", items) && cJSON_AddItemToObject(o, "connects", conns);
    for (size_t i = 0; ok && i < s->nports; i++) {
        cJSON *e = cJSON_CreateObject();
        ok = e && cJSON_AddItemToArray(ports, e) && add_str(e, "name", s->ports[i].name);
        if (ok && s->ports[i].has_xy)
            ok = add_num(e, "x", s->ports[i].x) && add_num(e, "y", s->ports[i].y);
    }
    for (size_t i = 0; ok && i < s->ncomps; i++)
        ok = cJSON_AddItemToArray(items, item_json(s->comps[i]));
    for (size_t i = 0; ok && i < s->nconnects; i++) {
        cJSON *e = cJSON_CreateObject();
        ok = e && cJSON_AddItemToArray(conns, e) && add_str(e, "from", s->connects[i].from) &&
             add_str(e, "to", s->connects[i].to);
    }
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

static hl_status finish_json(cJSON *root, char **out, size_t *len, hl_diag *d)
{
    char *text = root ? cJSON_PrintUnformatted(root) : NULL;
    cJSON_Delete(root);
    if (!text)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory writing JSON");
    /* cJSON allocates with malloc (no hooks are set): the caller frees with free(). */
    *out = text;
    if (len)
        *len = strlen(text);
    return HL_OK;
}

hl_status hl_model_to_json(const hl_model *m, char **out, size_t *len, hl_diag *d)
{
    *out = NULL;
    cJSON *root = cJSON_CreateObject();
    const hl_sim_settings *st = hl_model_settings_c(m);
    cJSON *sim = cJSON_CreateObject(), *logs = cJSON_CreateArray(),
          *plugins = cJSON_CreateArray();
    int ok = root && add_str(root, "format", "hoplite-model") &&
             cJSON_AddNumberToObject(root, "version", 1) &&
             add_str(root, "name", hl_model_name(m)) &&
             cJSON_AddItemToObject(root, "simulation", sim) && add_num(sim, "start", st->start) &&
             add_num(sim, "stop", st->stop) && add_num(sim, "step", st->step) &&
             add_num(sim, "samples", (double)st->samples);
    if (ok && st->has_log_start)
        ok = add_num(sim, "log_start", st->log_start);
    ok = ok && cJSON_AddItemToObject(root, "system", system_json(hl_model_root_c(m))) &&
         cJSON_AddItemToObject(root, "logs", logs) &&
         cJSON_AddItemToObject(root, "plugins", plugins);
    for (size_t i = 0; ok && i < hl_model_nlogdefs(m); i++)
        ok = cJSON_AddItemToArray(logs, cJSON_CreateString(hl_model_logdef(m, i)->var));
    for (size_t i = 0; ok && i < hl_model_nplugins(m); i++)
        ok = cJSON_AddItemToArray(plugins, cJSON_CreateString(hl_model_plugin(m, i)->path));
    /* display units (<display>): only when there are some, so that a model without them
     * writes the document it always did */
    cJSON *displays = ok && hl_model_ndisplaydefs(m) ? cJSON_AddArrayToObject(root, "displays")
                                                     : NULL;
    for (size_t i = 0; displays && ok && i < hl_model_ndisplaydefs(m); i++) {
        const hl_def_display *e = hl_model_displaydef(m, i);
        cJSON *o = cJSON_CreateObject();
        ok = o && cJSON_AddItemToArray(displays, o) && add_str(o, "var", e->var) &&
             add_str(o, "unit", e->unit);
    }
    if (ok && hl_model_ndisplaydefs(m) && !displays)
        ok = 0;
    if (!ok) {
        if (!root) {
            cJSON_Delete(sim);
            cJSON_Delete(logs);
            cJSON_Delete(plugins);
        }
        cJSON_Delete(root);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory writing JSON");
    }
    return finish_json(root, out, len, d);
}

static const char *kind_name(hl_kind k)
{
    return k == HL_KIND_S ? "S" : k == HL_KIND_C ? "C" : "Q";
}

static const char *dir_name(hl_dir dir)
{
    return dir == HL_DIR_POWER ? "power" : dir == HL_DIR_IN ? "in" : "out";
}

static cJSON *type_json(const hl_registry *reg, const hl_type *t)
{
    cJSON *o = cJSON_CreateObject();
    cJSON *ports = cJSON_CreateArray(), *params = cJSON_CreateArray();
    int ok = o && add_str(o, "name", t->name) && add_str(o, "kind", kind_name(t->kind)) &&
             add_str(o, "summary", t->summary) &&
             add_str(o, "origin", hl_registry_origin(reg, t->name)) &&
             add_str(o, "equations", t->equations) && cJSON_AddItemToObject(o, "ports", ports) &&
             cJSON_AddItemToObject(o, "params", params);
    for (int i = 0; ok && i < t->nports; i++) {
        const hl_port_def *p = &t->ports[i];
        const hl_domain_info *di = hl_domain_get(p->domain);
        cJSON *e = cJSON_CreateObject();
        ok = e && cJSON_AddItemToArray(ports, e) && add_str(e, "name", p->name) &&
             add_str(e, "domain", di ? di->name : NULL) && add_str(e, "dir", dir_name(p->dir)) &&
             cJSON_AddBoolToObject(e, "optional", (p->flags & HL_PORT_OPTIONAL) != 0) &&
             cJSON_AddBoolToObject(e, "multi", (p->flags & HL_PORT_MULTI) != 0) &&
             cJSON_AddBoolToObject(e, "read", (p->flags & HL_PORT_READ) != 0) &&
             add_str(e, "unit", p->unit) && add_str(e, "summary", p->summary);
    }
    for (int i = 0; ok && i < t->nparams; i++) {
        const hl_param_def *p = &t->params[i];
        cJSON *e = cJSON_CreateObject();
        ok = e && cJSON_AddItemToArray(params, e) && add_str(e, "name", p->name) &&
             add_str(e, "unit", p->unit) && add_num(e, "default", p->def) &&
             add_num(e, "min", p->min) && add_num(e, "max", p->max) &&
             cJSON_AddBoolToObject(e, "text", (p->flags & HL_PAR_TEXT) != 0) &&
             cJSON_AddBoolToObject(e, "integer", (p->flags & HL_PAR_INTEGER) != 0) &&
             cJSON_AddBoolToObject(e, "input", (p->flags & HL_PAR_INPUT) != 0) &&
             add_str(e, "summary", p->summary) && add_str(e, "default_text", p->def_text);
    }
    if (!ok) {
        if (o) {
            cJSON_Delete(o);
        } else {
            cJSON_Delete(ports);
            cJSON_Delete(params);
        }
        return NULL;
    }
    return o;
}

hl_status hl_registry_to_json(const hl_registry *reg, char **out, size_t *len, hl_diag *d)
{
    *out = NULL;
    cJSON *root = cJSON_CreateObject(), *types = cJSON_CreateArray(),
          *domains = cJSON_CreateArray();
    int ok = root && cJSON_AddItemToObject(root, "types", types) &&
             cJSON_AddItemToObject(root, "domains", domains);
    for (size_t i = 0; ok && i < hl_registry_count(reg); i++)
        ok = cJSON_AddItemToArray(types, type_json(reg, hl_registry_at(reg, i)));
    for (int k = 0; ok && k < HL_DOMAIN_COUNT; k++) {
        const hl_domain_info *di = hl_domain_get((hl_domain)k);
        cJSON *e = cJSON_CreateObject(), *vars = cJSON_CreateArray();
        ok = e && cJSON_AddItemToArray(domains, e) && add_str(e, "name", di->name) &&
             cJSON_AddItemToObject(e, "vars", vars);
        for (int v = 0; ok && v < di->nvars; v++) {
            cJSON *ve = cJSON_CreateObject();
            ok = ve && cJSON_AddItemToArray(vars, ve) && add_str(ve, "name", di->vars[v].name) &&
                 add_str(ve, "unit", di->vars[v].unit);
        }
    }
    if (!ok) {
        if (!root) {
            cJSON_Delete(types);
            cJSON_Delete(domains);
        }
        cJSON_Delete(root);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory writing JSON");
    }
    return finish_json(root, out, len, d);
}

/* ------------------------------------------------------------------ reading ---- */

typedef struct reader {
    hl_model *m;
    hl_diag *d;
    const char *name;  /* the document, in messages */
    size_t max_comps, ncomps;
    hl_status first;   /* status of the first problem */
    int max_depth;
} reader;

static hl_status problem(reader *r, hl_status s, const char *comp, const char *fmt,
                         const char *what)
{
    hl_where w = hl_where_file(r->name, 0);
    w.component = comp;
    hl_diag_error(r->d, s, w, fmt, what);
    if (r->first == HL_OK)
        r->first = s;
    return s;
}

/* The string member k of o: NULL when missing; *bad set when present but not a string. */
static const char *str_of(const cJSON *o, const char *k, int *bad)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    if (!v || cJSON_IsNull(v))
        return NULL;
    if (!cJSON_IsString(v)) {
        *bad = 1;
        return NULL;
    }
    return v->valuestring;
}

/* The array member k of o (an empty array is the same as none); NULL when missing, *bad
 * when not an array. */
static const cJSON *arr_of(const cJSON *o, const char *k, int *bad)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    if (!v)
        return NULL;
    if (!cJSON_IsArray(v)) {
        *bad = 1;
        return NULL;
    }
    return v;
}

static int num_of(const cJSON *o, const char *k, double *out, int *bad)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    if (!v)
        return 0;
    if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble)) {
        *bad = 1;
        return 0;
    }
    *out = v->valuedouble;
    return 1;
}

static void read_system(reader *r, hl_def_system *s, const cJSON *js, const char *path,
                        int depth);

/* name=value pairs of one list: the system's parameters (item NULL) or an item's. */
static void read_params(reader *r, hl_def_system *s, hl_def_comp *item, const cJSON *list,
                        const char *where)
{
    const cJSON *e;
    cJSON_ArrayForEach(e, list)
    {
        int bad = !cJSON_IsObject(e);
        const char *n = bad ? NULL : str_of(e, "name", &bad);
        const char *v = bad ? NULL : str_of(e, "value", &bad);
        if (bad || !n || !v) {
            problem(r, HL_ERR_PARSE, where, "a parameter needs a string 'name' and 'value'%s",
                    "");
            continue;
        }
        hl_where w = hl_where_file(r->name, 0);
        hl_status st = item ? hl_def_set_param(r->m, item, n, v, w)
                            : hl_def_add_param(r->m, s, n, v, w);
        if (st != HL_OK && r->first == HL_OK)
            r->first = st;
    }
}

static void read_item(reader *r, hl_def_system *s, const cJSON *e, const char *path, int depth)
{
    int bad = !cJSON_IsObject(e);
    const char *name = bad ? NULL : str_of(e, "name", &bad);
    const char *type = bad ? NULL : str_of(e, "type", &bad);
    const cJSON *sys = bad ? NULL : cJSON_GetObjectItemCaseSensitive(e, "system");
    if (bad || !name || (!type && !cJSON_IsObject(sys)) || (type && sys)) {
        problem(r, HL_ERR_PARSE, path,
                "an item needs a string 'name' and either a 'type' or a 'system'%s", "");
        return;
    }
    if (++r->ncomps > r->max_comps) {
        problem(r, HL_ERR_LIMIT, name, "more than the component limit (--limit components)%s",
                "");
        return;
    }
    hl_where w = hl_where_file(r->name, 0);
    hl_def_comp *c = NULL;
    hl_status st;
    const char *file = NULL, *source = NULL;
    if (sys) {
        file = str_of(sys, "file", &bad);
        source = str_of(sys, "source", &bad);
        st = hl_def_add_subsystem(r->m, s, name, file, w, &c);
    } else {
        st = hl_def_add_component(r->m, s, type, name, w, &c);
    }
    if (st != HL_OK || !c) {
        if (r->first == HL_OK)
            r->first = st;
        return;
    }
    double x = 0.0, y = 0.0;
    int hx = num_of(e, "x", &x, &bad), hy = num_of(e, "y", &y, &bad);
    if (hx != hy)
        bad = 1;
    else if (hx)
        hl_def_set_xy(c, x, y);
    double rot = 0.0;
    const char *flip = str_of(e, "flip", &bad);
    if ((num_of(e, "rotate", &rot, &bad) || flip) &&
        (rot != floor(rot) || fabs(rot) > 360.0 ||
         hl_def_set_orient(c, (int)rot, flip && flip[0] && !flip[1] ? flip[0] : flip ? -1 : 0) !=
             HL_OK)) {
        problem(r, HL_ERR_PARSE, name,
                "item '%s': rotate is 0, 90, 180 or 270 and flip 'h' or 'v'", name);
        return;
    }
    const cJSON *params = arr_of(e, "params", &bad), *starts = arr_of(e, "starts", &bad);
    if (bad) {
        problem(r, HL_ERR_PARSE, name, "a member of item '%s' has the wrong kind of value",
                name);
        return;
    }
    read_params(r, s, c, params, name);
    const cJSON *se;
    cJSON_ArrayForEach(se, starts)
    {
        int b2 = !cJSON_IsObject(se);
        const char *port = b2 ? NULL : str_of(se, "port", &b2);
        const char *var = b2 ? NULL : str_of(se, "var", &b2);
        const char *val = b2 ? NULL : str_of(se, "value", &b2);
        if (b2 || !port || !var || !val) {
            problem(r, HL_ERR_PARSE, name, "a start value needs 'port', 'var' and 'value'%s",
                    "");
            continue;
        }
        st = hl_def_set_start(r->m, c, port, var, val, w);
        if (st != HL_OK && r->first == HL_OK)
            r->first = st;
    }
    if (sys) {
        if (depth + 1 > r->max_depth) {
            problem(r, HL_ERR_LIMIT, name, "subsystems nested too deep (--limit "
                                           "subsystem-depth)%s", "");
            return;
        }
        if (source) {
            c->sub->source = hl_strdup(source);
            if (!c->sub->source) {
                problem(r, HL_ERR_NOMEM, name, "out of memory%s", "");
                return;
            }
        }
        read_system(r, c->sub, sys, name, depth + 1);
        const cJSON *ed = cJSON_GetObjectItemCaseSensitive(sys, "edited");
        /* a file subsystem the document did not change is still what its file holds */
        if (file && cJSON_IsFalse(ed))
            c->sub->edited = 0;
    }
}

static void read_system(reader *r, hl_def_system *s, const cJSON *js, const char *path,
                        int depth)
{
    int bad = 0;
    const cJSON *params = arr_of(js, "params", &bad), *ports = arr_of(js, "ports", &bad),
                *items = arr_of(js, "items", &bad), *conns = arr_of(js, "connects", &bad);
    double step = 0.0;
    if (num_of(js, "step", &step, &bad) && step > 0.0)
        s->step = step;
    if (bad) {
        problem(r, HL_ERR_PARSE, path, "a member of system '%s' has the wrong kind of value",
                path ? path : "(model)");
        return;
    }
    read_params(r, s, NULL, params, path);
    hl_where w = hl_where_file(r->name, 0);
    const cJSON *e;
    cJSON_ArrayForEach(e, ports)
    {
        int b2 = !cJSON_IsObject(e);
        const char *n = b2 ? NULL : str_of(e, "name", &b2);
        if (b2 || !n) {
            problem(r, HL_ERR_PARSE, path, "a port needs a string 'name'%s", "");
            continue;
        }
        hl_def_port *p = NULL;
        hl_status st = hl_def_add_port(r->m, s, n, w, &p);
        if (st != HL_OK) {
            if (r->first == HL_OK)
                r->first = st;
            continue;
        }
        double x = 0.0, y = 0.0;
        if (num_of(e, "x", &x, &b2) && num_of(e, "y", &y, &b2)) {
            p->has_xy = 1;
            p->x = x;
            p->y = y;
        }
    }
    cJSON_ArrayForEach(e, items)
        read_item(r, s, e, path, depth);
    cJSON_ArrayForEach(e, conns)
    {
        int b2 = !cJSON_IsObject(e);
        const char *from = b2 ? NULL : str_of(e, "from", &b2);
        const char *to = b2 ? NULL : str_of(e, "to", &b2);
        if (b2 || !from || !to) {
            problem(r, HL_ERR_PARSE, path, "a connection needs string 'from' and 'to'%s", "");
            continue;
        }
        hl_status st = hl_def_add_connect(r->m, s, from, to, w);
        if (st != HL_OK && r->first == HL_OK)
            r->first = st;
    }
}

hl_status hl_model_from_json(const hl_registry *reg, const char *text, size_t len,
                             const char *name, const hl_netlist_limits *limits, hl_diag *d,
                             hl_model **out)
{
    *out = NULL;
    if (!name)
        name = "<json>";
    hl_netlist_limits lim = hl_netlist_limits_default();
    if (limits) {
        if (limits->max_file_bytes)
            lim.max_file_bytes = limits->max_file_bytes;
        if (limits->max_components)
            lim.max_components = limits->max_components;
        if (limits->max_subsystem_depth)
            lim.max_subsystem_depth = limits->max_subsystem_depth;
    }
    if (len > lim.max_file_bytes)
        return hl_diag_error(d, HL_ERR_LIMIT, hl_where_file(name, 0),
                             "the model document is %zu bytes, more than the file size "
                             "limit of %zu (--limit file-size)",
                             len, lim.max_file_bytes);
    cJSON *root = cJSON_ParseWithLength(text, len);
    if (!root || !cJSON_IsObject(root)) {
        cJSON_Delete(root);
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(name, 0),
                             "not a model document: the text is not a JSON object");
    }
    int bad = 0;
    const char *fmt = str_of(root, "format", &bad);
    const char *mname = str_of(root, "name", &bad);
    const cJSON *sys = cJSON_GetObjectItemCaseSensitive(root, "system");
    const cJSON *sim = cJSON_GetObjectItemCaseSensitive(root, "simulation");
    const cJSON *logs = arr_of(root, "logs", &bad), *plugins = arr_of(root, "plugins", &bad);
    const cJSON *displays = arr_of(root, "displays", &bad);
    if (bad || !fmt || strcmp(fmt, "hoplite-model") != 0 || !cJSON_IsObject(sys) ||
        (sim && !cJSON_IsObject(sim))) {
        cJSON_Delete(root);
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(name, 0),
                             "not a model document: it needs \"format\": \"hoplite-model\" "
                             "and a \"system\" object");
    }
    hl_model *m = hl_model_create(reg, mname ? mname : "model", d);
    if (!m) {
        cJSON_Delete(root);
        return HL_ERR_NOMEM;
    }
    reader r = {m, d, name, lim.max_components, 0, HL_OK, lim.max_subsystem_depth};
    hl_sim_settings *st = hl_model_settings(m);
    if (sim) {
        double v;
        if (num_of(sim, "start", &v, &bad))
            st->start = v;
        if (num_of(sim, "stop", &v, &bad))
            st->stop = v;
        if (num_of(sim, "step", &v, &bad))
            st->step = v;
        if (num_of(sim, "samples", &v, &bad)) {
            if (v != floor(v) || v < 2 || v > 1e15)
                bad = 1;
            else
                st->samples = (long)v;
        }
        if (num_of(sim, "log_start", &v, &bad)) {
            st->log_start = v;
            st->has_log_start = 1;
        }
        if (bad)
            problem(&r, HL_ERR_PARSE, NULL,
                    "the simulation settings need finite numbers (samples: a whole number "
                    "of at least 2)%s", "");
    }
    read_system(&r, hl_model_root(m), sys, NULL, 0);
    hl_where w = hl_where_file(name, 0);
    const cJSON *e;
    cJSON_ArrayForEach(e, logs)
    {
        if (!cJSON_IsString(e)) {
            problem(&r, HL_ERR_PARSE, NULL, "a log entry must be a variable name%s", "");
            continue;
        }
        hl_status s2 = hl_def_add_log(m, e->valuestring, w);
        if (s2 != HL_OK && r.first == HL_OK)
            r.first = s2;
    }
    cJSON_ArrayForEach(e, displays)
    {
        const cJSON *dv = cJSON_GetObjectItemCaseSensitive(e, "var");
        const cJSON *du = cJSON_GetObjectItemCaseSensitive(e, "unit");
        if (!cJSON_IsString(dv) || !cJSON_IsString(du)) {
            problem(&r, HL_ERR_PARSE, NULL,
                    "a display entry must be {\"var\": NAME, \"unit\": UNIT}%s", "");
            continue;
        }
        hl_status s2 = hl_def_add_display(m, dv->valuestring, du->valuestring, w);
        if (s2 != HL_OK && r.first == HL_OK)
            r.first = s2;
    }
    cJSON_ArrayForEach(e, plugins)
    {
        if (!cJSON_IsString(e)) {
            problem(&r, HL_ERR_PARSE, NULL, "a plug-in entry must be a path%s", "");
            continue;
        }
        hl_status s2 = hl_def_add_plugin(m, e->valuestring, w);
        if (s2 != HL_OK && r.first == HL_OK)
            r.first = s2;
    }
    cJSON_Delete(root);
    if (r.first != HL_OK) {
        hl_model_destroy(m);
        return r.first;
    }
    *out = m;
    return HL_OK;
}
