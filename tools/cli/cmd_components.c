/* hoplite components — list the component library, or describe one type.
 *
 * Everything shown comes from the registered type tables (component.h), the same tables
 * that drive the netlist checks: name, kind, summary, ports, parameters (SI unit, default,
 * range, flags), type start values and equations. `--json` prints the same data as JSON
 * (docs/cli.md, "components --json").
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <hoplite/alloc.h>
#include <hoplite/results.h>

/* ---------------------------------------------------------------- text tables ---- */

/* A small table of owned strings, printed with aligned columns; the last column is not
 * padded (it holds summaries). */
typedef struct table {
    size_t ncols, nrows, cap;
    char **cells; /* nrows * ncols */
} table;

static int table_row(table *t, const char *const *cells)
{
    if (t->nrows == t->cap) {
        size_t cap = t->cap ? t->cap * 2 : 16;
        char **grown = realloc(t->cells, cap * t->ncols * sizeof *grown);
        if (!grown)
            return 0;
        t->cells = grown;
        t->cap = cap;
    }
    char **row = t->cells + t->nrows * t->ncols;
    for (size_t c = 0; c < t->ncols; c++)
        row[c] = NULL;
    t->nrows++;
    for (size_t c = 0; c < t->ncols; c++) {
        row[c] = hl_strdup(cells[c] ? cells[c] : "");
        if (!row[c])
            return 0;
    }
    return 1;
}

static void table_print(FILE *f, const table *t, const char *indent)
{
    size_t w[16] = {0};
    for (size_t r = 0; r < t->nrows; r++)
        for (size_t c = 0; c < t->ncols && c < 16; c++) {
            size_t n = strlen(t->cells[r * t->ncols + c]);
            if (n > w[c])
                w[c] = n;
        }
    for (size_t r = 0; r < t->nrows; r++) {
        fputs(indent, f);
        for (size_t c = 0; c < t->ncols; c++) {
            const char *s = t->cells[r * t->ncols + c];
            if (c + 1 == t->ncols)
                fputs(s, f);
            else
                fprintf(f, "%-*s  ", (int)w[c < 16 ? c : 15], s);
        }
        fputc('\n', f);
    }
}

static void table_free(table *t)
{
    for (size_t i = 0; i < t->nrows * t->ncols; i++)
        free(t->cells[i]);
    free(t->cells);
    t->cells = NULL;
    t->nrows = t->cap = 0;
}

/* ------------------------------------------------------------ names and flags ---- */

static const char *kind_name(hl_kind k)
{
    switch (k) {
    case HL_KIND_S:
        return "S";
    case HL_KIND_C:
        return "C";
    case HL_KIND_Q:
        return "Q";
    }
    return "?";
}

static const char *kind_long(hl_kind k)
{
    switch (k) {
    case HL_KIND_S:
        return "signal block or sensor";
    case HL_KIND_C:
        return "capacitive: writes c and Zc at its power ports";
    case HL_KIND_Q:
        return "resistive: writes flow and intensity at its power ports";
    }
    return "?";
}

static const char *dir_name(hl_dir d)
{
    switch (d) {
    case HL_DIR_POWER:
        return "power";
    case HL_DIR_IN:
        return "in";
    case HL_DIR_OUT:
        return "out";
    }
    return "?";
}

static const char *domain_name(hl_domain dom)
{
    const hl_domain_info *di = hl_domain_get(dom);
    return di ? di->name : "?";
}

typedef struct flag_name {
    unsigned bit;
    const char *name;
} flag_name;

static const flag_name port_flags[] = {{HL_PORT_OPTIONAL, "optional"},
                                       {HL_PORT_MULTI, "multi"},
                                       {HL_PORT_READ, "read"},
                                       {HL_PORT_NO_FEEDTHROUGH, "no_feedthrough"}};
static const flag_name param_flags[] = {
    {HL_PAR_INPUT, "input"}, {HL_PAR_TEXT, "text"}, {HL_PAR_INTEGER, "integer"}};

/* "optional,multi" or "-" */
static void flags_text(char *buf, size_t n, unsigned flags, const flag_name *names, size_t k)
{
    buf[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; i < k; i++) {
        if (!(flags & names[i].bit))
            continue;
        int w = snprintf(buf + used, n - used, "%s%s", used ? "," : "", names[i].name);
        if (w < 0 || (size_t)w >= n - used)
            break;
        used += (size_t)w;
    }
    if (used == 0)
        snprintf(buf, n, "-");
}

/* Node variables of a power port's domain: "q p c Zc". */
static void port_vars_text(char *buf, size_t n, const hl_port_def *p)
{
    buf[0] = '\0';
    if (p->dir != HL_DIR_POWER) {
        if (p->dir == HL_DIR_OUT)
            snprintf(buf, n, "logged as COMPONENT.%s", p->name);
        else
            snprintf(buf, n, "-");
        return;
    }
    const hl_domain_info *di = hl_domain_get(p->domain);
    size_t used = 0;
    for (int i = 0; di && i < di->nvars; i++) {
        int w = snprintf(buf + used, n - used, "%s%s", i ? " " : "", di->vars[i].name);
        if (w < 0 || (size_t)w >= n - used)
            break;
        used += (size_t)w;
    }
}

/* Display form of a number: shortest exact decimal; infinities as "inf"/"-inf". */
static void num_text(char *buf, size_t n, double x)
{
    if (isinf(x))
        snprintf(buf, n, "%s", x < 0 ? "-inf" : "inf");
    else if (isnan(x))
        snprintf(buf, n, "nan");
    else
        hl_json_number(x, buf, n);
}

/* ------------------------------------------------------------------- text output ---- */

static int list_text(const hl_registry *reg)
{
    table t = {3, 0, 0, NULL};
    const char *head[] = {"NAME", "KIND", "SUMMARY"};
    int ok = table_row(&t, head);
    for (size_t i = 0; ok && i < hl_registry_count(reg); i++) {
        const hl_type *ty = hl_registry_at(reg, i);
        const char *row[] = {ty->name, kind_name(ty->kind), ty->summary ? ty->summary : ""};
        ok = table_row(&t, row);
    }
    if (ok)
        table_print(stdout, &t, "");
    table_free(&t);
    if (!ok) {
        fputs("hoplite components: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    return HL_EXIT_OK;
}

static int describe_text(const hl_registry *reg, const hl_type *ty)
{
    FILE *f = stdout;
    const char *origin = hl_registry_origin(reg, ty->name);
    fprintf(f, "%s: %s\n", ty->name, ty->summary ? ty->summary : "");
    fprintf(f, "kind: %s (%s)\n", kind_name(ty->kind), kind_long(ty->kind));
    fprintf(f, "origin: %s\n", origin ? origin : "unknown");

    int ok = 1;
    fputs("\nports:\n", f);
    if (ty->nports == 0)
        fputs("  (none)\n", f);
    else {
        table t = {7, 0, 0, NULL};
        const char *head[] = {"NAME", "DOMAIN", "DIRECTION", "UNIT", "FLAGS", "VARIABLES",
                              "SUMMARY"};
        ok = table_row(&t, head);
        for (int i = 0; ok && i < ty->nports; i++) {
            const hl_port_def *p = &ty->ports[i];
            char flags[96], vars[96];
            flags_text(flags, sizeof flags, p->flags, port_flags, HL_COUNT(port_flags));
            port_vars_text(vars, sizeof vars, p);
            const char *unit = p->dir == HL_DIR_POWER ? "SI"
                               : (p->unit && *p->unit) ? p->unit
                                                       : "1";
            const char *row[] = {p->name, domain_name(p->domain), dir_name(p->dir), unit,
                                 flags, vars, p->summary ? p->summary : ""};
            ok = table_row(&t, row);
        }
        if (ok)
            table_print(f, &t, "  ");
        table_free(&t);
    }

    fputs("\nparameters:\n", f);
    int has_input = 0;
    if (ty->nparams == 0)
        fputs("  (none)\n", f);
    else {
        table t = {7, 0, 0, NULL};
        const char *head[] = {"NAME", "UNIT", "DEFAULT", "MIN", "MAX", "FLAGS", "SUMMARY"};
        ok = ok && table_row(&t, head);
        for (int i = 0; ok && i < ty->nparams; i++) {
            const hl_param_def *p = &ty->params[i];
            char def[64], lo[40], hi[40], flags[64];
            flags_text(flags, sizeof flags, p->flags, param_flags, HL_COUNT(param_flags));
            has_input |= (p->flags & HL_PAR_INPUT) != 0;
            if (p->flags & HL_PAR_TEXT) {
                snprintf(def, sizeof def, "\"%s\"", p->def_text ? p->def_text : "");
                snprintf(lo, sizeof lo, "-");
                snprintf(hi, sizeof hi, "-");
            } else {
                num_text(def, sizeof def, p->def);
                num_text(lo, sizeof lo, p->min);
                num_text(hi, sizeof hi, p->max);
            }
            const char *unit = (p->flags & HL_PAR_TEXT) ? "-"
                               : (p->unit && *p->unit) ? p->unit
                                                       : "1";
            const char *row[] = {p->name, unit, def, lo, hi, flags,
                                 p->summary ? p->summary : ""};
            ok = table_row(&t, row);
        }
        if (ok)
            table_print(f, &t, "  ");
        table_free(&t);
    }
    if (ty->nparams > 0)
        fputs("  (units are SI; '1' means dimensionless, '*' any unit (a signal port's: the\n"
              "   unit its source carries, docs/netlist.md); values in a netlist may carry\n"
              "   any unit of the same dimension, e.g. \"210 bar\", \"1.4 L\")\n",
              f);
    if (has_input)
        fputs("  (input: the parameter is also a signal input port of the same name; when\n"
              "   that port is connected, the signal replaces the value every step)\n",
              f);

    if (ty->nstarts > 0) {
        fputs("\nstart values (instead of the domain defaults):\n", f);
        for (int i = 0; i < ty->nstarts; i++) {
            char v[40];
            num_text(v, sizeof v, ty->starts[i].value);
            fprintf(f, "  %s.%s = %s\n", ty->starts[i].port, ty->starts[i].var, v);
        }
    }
    fputs("\nequations:\n", f);
    fprintf(f, "  %s\n", ty->equations && *ty->equations ? ty->equations : "(not documented)");
    if (!ok) {
        fputs("hoplite components: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    return HL_EXIT_OK;
}

/* ------------------------------------------------------------------- JSON output ---- */

/* A number as JSON (raw, exact; null for NaN and infinities). */
static int add_num(cJSON *o, const char *key, double x)
{
    char buf[40];
    return cJSON_AddRawToObject(o, key, hl_json_number(x, buf, sizeof buf)) != NULL;
}

static int add_flags(cJSON *o, unsigned flags, const flag_name *names, size_t k)
{
    cJSON *a = cJSON_AddArrayToObject(o, "flags");
    if (!a)
        return 0;
    for (size_t i = 0; i < k; i++)
        if (flags & names[i].bit) {
            cJSON *s = cJSON_CreateString(names[i].name);
            if (!s || !cJSON_AddItemToArray(a, s)) {
                cJSON_Delete(s);
                return 0;
            }
        }
    return 1;
}

static cJSON *type_brief_json(const hl_registry *reg, const hl_type *ty)
{
    cJSON *o = cJSON_CreateObject();
    const char *origin = hl_registry_origin(reg, ty->name);
    int ok = o != NULL;
    ok = ok && cJSON_AddStringToObject(o, "name", ty->name) != NULL;
    ok = ok && cJSON_AddStringToObject(o, "kind", kind_name(ty->kind)) != NULL;
    ok = ok && cJSON_AddStringToObject(o, "summary", ty->summary ? ty->summary : "") != NULL;
    ok = ok && cJSON_AddStringToObject(o, "origin", origin ? origin : "") != NULL;
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

static cJSON *type_full_json(const hl_registry *reg, const hl_type *ty)
{
    cJSON *o = type_brief_json(reg, ty);
    int ok = o != NULL;
    cJSON *ports = ok ? cJSON_AddArrayToObject(o, "ports") : NULL;
    ok = ok && ports;
    for (int i = 0; ok && i < ty->nports; i++) {
        const hl_port_def *p = &ty->ports[i];
        cJSON *po = cJSON_CreateObject();
        ok = po && cJSON_AddItemToArray(ports, po);
        if (!ok) {
            cJSON_Delete(po);
            break;
        }
        ok = cJSON_AddStringToObject(po, "name", p->name) != NULL;
        ok = ok && cJSON_AddStringToObject(po, "domain", domain_name(p->domain)) != NULL;
        ok = ok && cJSON_AddStringToObject(po, "direction", dir_name(p->dir)) != NULL;
        if (ok && p->dir == HL_DIR_POWER)
            ok = cJSON_AddNullToObject(po, "unit") != NULL;
        else if (ok)
            ok = cJSON_AddStringToObject(po, "unit", p->unit ? p->unit : "") != NULL;
        ok = ok && add_flags(po, p->flags, port_flags, HL_COUNT(port_flags));
        if (ok && p->dir == HL_DIR_POWER) {
            const hl_domain_info *di = hl_domain_get(p->domain);
            cJSON *vars = cJSON_AddArrayToObject(po, "variables");
            ok = vars != NULL;
            for (int k = 0; ok && di && k < di->nvars; k++) {
                cJSON *vo = cJSON_CreateObject();
                ok = vo && cJSON_AddItemToArray(vars, vo);
                if (!ok) {
                    cJSON_Delete(vo);
                    break;
                }
                ok = cJSON_AddStringToObject(vo, "name", di->vars[k].name) != NULL;
                ok = ok && cJSON_AddStringToObject(vo, "unit", di->vars[k].unit) != NULL;
            }
        }
        ok = ok && cJSON_AddStringToObject(po, "summary", p->summary ? p->summary : "");
    }
    cJSON *params = ok ? cJSON_AddArrayToObject(o, "parameters") : NULL;
    ok = ok && params;
    for (int i = 0; ok && i < ty->nparams; i++) {
        const hl_param_def *p = &ty->params[i];
        cJSON *po = cJSON_CreateObject();
        ok = po && cJSON_AddItemToArray(params, po);
        if (!ok) {
            cJSON_Delete(po);
            break;
        }
        ok = cJSON_AddStringToObject(po, "name", p->name) != NULL;
        if (p->flags & HL_PAR_TEXT) {
            ok = ok && cJSON_AddNullToObject(po, "unit") != NULL;
            ok = ok && cJSON_AddStringToObject(po, "default", p->def_text ? p->def_text : "");
            ok = ok && cJSON_AddNullToObject(po, "min") != NULL;
            ok = ok && cJSON_AddNullToObject(po, "max") != NULL;
        } else {
            ok = ok && cJSON_AddStringToObject(po, "unit", p->unit ? p->unit : "") != NULL;
            ok = ok && add_num(po, "default", p->def);
            ok = ok && add_num(po, "min", p->min);
            ok = ok && add_num(po, "max", p->max);
        }
        ok = ok && cJSON_AddBoolToObject(po, "input", (p->flags & HL_PAR_INPUT) != 0);
        ok = ok && add_flags(po, p->flags, param_flags, HL_COUNT(param_flags));
        ok = ok && cJSON_AddStringToObject(po, "summary", p->summary ? p->summary : "");
    }
    cJSON *starts = ok ? cJSON_AddArrayToObject(o, "starts") : NULL;
    ok = ok && starts;
    for (int i = 0; ok && i < ty->nstarts; i++) {
        cJSON *so = cJSON_CreateObject();
        ok = so && cJSON_AddItemToArray(starts, so);
        if (!ok) {
            cJSON_Delete(so);
            break;
        }
        ok = cJSON_AddStringToObject(so, "port", ty->starts[i].port) != NULL;
        ok = ok && cJSON_AddStringToObject(so, "var", ty->starts[i].var) != NULL;
        ok = ok && add_num(so, "value", ty->starts[i].value);
    }
    if (ok && ty->equations)
        ok = cJSON_AddStringToObject(o, "equations", ty->equations) != NULL;
    else if (ok)
        ok = cJSON_AddNullToObject(o, "equations") != NULL;
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

static int print_json(cJSON *doc)
{
    char *text = doc ? cJSON_Print(doc) : NULL;
    cJSON_Delete(doc);
    if (!text) {
        fputs("hoplite components: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    fputs(text, stdout);
    fputc('\n', stdout);
    cJSON_free(text);
    return HL_EXIT_OK;
}

static int list_json(const hl_registry *reg)
{
    cJSON *doc = cJSON_CreateObject();
    int ok = doc != NULL;
    ok = ok && cJSON_AddStringToObject(doc, "format", "hoplite-components") != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "version", 1) != NULL;
    ok = ok && cJSON_AddStringToObject(doc, "hoplite_version", hl_version()) != NULL;
    cJSON *types = ok ? cJSON_AddArrayToObject(doc, "types") : NULL;
    ok = ok && types;
    for (size_t i = 0; ok && i < hl_registry_count(reg); i++) {
        cJSON *t = type_brief_json(reg, hl_registry_at(reg, i));
        ok = t && cJSON_AddItemToArray(types, t);
        if (!ok)
            cJSON_Delete(t);
    }
    if (!ok) {
        cJSON_Delete(doc);
        doc = NULL;
    }
    return print_json(doc);
}

static int describe_json(const hl_registry *reg, const hl_type *ty)
{
    cJSON *doc = cJSON_CreateObject();
    int ok = doc != NULL;
    ok = ok && cJSON_AddStringToObject(doc, "format", "hoplite-component") != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "version", 1) != NULL;
    ok = ok && cJSON_AddStringToObject(doc, "hoplite_version", hl_version()) != NULL;
    cJSON *t = ok ? type_full_json(reg, ty) : NULL;
    if (!t || !cJSON_AddItemToObject(doc, "type", t)) {
        /* t is not owned by doc unless the add succeeded. */
        cJSON_Delete(t);
        cJSON_Delete(doc);
        doc = NULL;
    }
    return print_json(doc);
}

/* --------------------------------------------------------------------- command ---- */

typedef struct components_args {
    hl_cli_list pos; /* [TYPE] */
    int json;
} components_args;

static const hl_cli_opt components_opts[] = {
    {"--json", NULL, HL_OPT_FLAG, NULL, "print the same information as JSON on standard output",
     offsetof(components_args, json), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};

static int components(const hl_cli *cli, void *vargs)
{
    const components_args *a = vargs;
    const char *name = a->pos.n ? a->pos.v[0] : NULL;
    int json = a->json;
    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite components: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    hl_job_opts o = hl_cli_job_opts(cli, NULL);
    hl_job *job = NULL;
    hl_status s = hl_job_create(&o, d, &job);
    const hl_registry *reg = job ? hl_job_registry(job) : NULL;
    int code;
    if (s != HL_OK) {
        hl_cli_print_diag(d, stderr);
        code = hl_cli_exit_code(s);
    } else if (!name) {
        code = json ? list_json(reg) : list_text(reg);
    } else {
        const hl_type *ty = hl_registry_find(reg, name);
        if (!ty) {
            const char *near = hl_registry_suggest(reg, name);
            hl_where w = hl_where_none();
            if (near)
                s = hl_diag_error(d, HL_ERR_UNKNOWN_TYPE, w,
                                  "unknown component type '%s' (did you mean '%s'?); "
                                  "'hoplite components' lists the library",
                                  name, near);
            else
                s = hl_diag_error(d, HL_ERR_UNKNOWN_TYPE, w,
                                  "unknown component type '%s'; 'hoplite components' lists "
                                  "the library",
                                  name);
            hl_cli_print_diag(d, stderr);
            code = hl_status_exit_code(s);
        } else {
            code = json ? describe_json(reg, ty) : describe_text(reg, ty);
        }
    }
    if (code == HL_EXIT_OK && fflush(stdout) != 0) {
        fputs("hoplite components: cannot write to standard output\n", stderr);
        code = HL_EXIT_FAILED;
    }
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return code;
}

const hl_cli_cmd hl_cmd_components = {
    "components",
    "[TYPE] [--json]",
    "list the component library or describe one type",
    "Without TYPE, list every component type of the library: name, kind (C\n"
    "capacitive, Q resistive, S signal/sensor) and a one-line summary.\n"
    "With TYPE (e.g. hydraulic.volume), describe it: ports (name, domain,\n"
    "direction, unit, flags, node variables), parameters (name, SI unit, default,\n"
    "range, flags, summary; 'input' marks a parameter that is also a signal input\n"
    "port of the same name), type start values and equations.",
    components_opts,
    0,
    1,
    offsetof(components_args, pos),
    NULL,
    NULL,
    sizeof(components_args),
    NULL,
    components,
};
