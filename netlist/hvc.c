/* hoplite netlist — Hopsan validation cases and their reference data (hoplite/hvc.h). */
#include <ctype.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>
#include <hoplite/files.h>
#include <hoplite/hvc.h>

#include "paths.h"
#include "xml_safe.h"

/* Most columns a reference row may have. */
#define HVC_MAX_COLS 256

/* The case being read. */
typedef struct hvc_reader {
    hl_hvc *c;
    hl_diag *d;
    locale_t loc; /* "C" numeric locale, whatever the process locale is */
} hvc_reader;

static hl_status bad(hvc_reader *h, hl_status s, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static hl_status bad(hvc_reader *h, hl_status s, int line, const char *fmt, ...)
{
    char text[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    return hl_diag_error(h->d, s, hl_where_file(h->c->path, line), "%s", text);
}

/* Trimmed text content of the first child element `name` of n (malloc'd), or NULL. */
static char *child_text(const xmlNode *n, const char *name)
{
    for (const xmlNode *c = n->children; c; c = c->next)
        if (c->type == XML_ELEMENT_NODE && strcmp((const char *)c->name, name) == 0) {
            xmlChar *t = xmlNodeGetContent(c);
            if (!t)
                return NULL;
            const char *s = (const char *)t;
            while (isspace((unsigned char)*s))
                s++;
            size_t len = strlen(s);
            while (len > 0 && isspace((unsigned char)s[len - 1]))
                len--;
            char *r = hl_strndup(s, len);
            xmlFree(t);
            return r;
        }
    return NULL;
}

static char *prop(const xmlNode *n, const char *name)
{
    xmlChar *v = xmlGetNoNsProp(n, (const xmlChar *)name);
    if (!v)
        return NULL;
    char *r = hl_strdup((const char *)v);
    xmlFree(v);
    return r;
}

static int is_el(const xmlNode *n, const char *name)
{
    return n && n->type == XML_ELEMENT_NODE && strcmp((const char *)n->name, name) == 0;
}

/* A whole non-negative number from text; 0 when malformed. */
static int parse_index(const char *s, int *out)
{
    if (!s || !*s)
        return 0;
    char *end = NULL;
    long v = strtol(s, &end, 10);
    if (*end || v < 0 || v > 100000)
        return 0;
    *out = (int)v;
    return 1;
}

/* Add (or find) the reference file `rel` (relative to the case file). */
static int ref_index(hvc_reader *h, const char *rel, size_t *out)
{
    hl_hvc *c = h->c;
    char *path = nl_path_resolve(c->path, rel);
    if (!path)
        return 0;
    for (size_t i = 0; i < c->nrefs; i++)
        if (strcmp(c->refs[i].path, path) == 0) {
            free(path);
            *out = i;
            return 1;
        }
    hl_hvc_ref *nr = hl_realloc(c->refs, (c->nrefs + 1) * sizeof *nr);
    if (!nr) {
        free(path);
        return 0;
    }
    c->refs = nr;
    memset(&c->refs[c->nrefs], 0, sizeof *c->refs);
    c->refs[c->nrefs].path = path;
    *out = c->nrefs++;
    return 1;
}

static hl_status add_var(hvc_reader *h, const char *name, int timecol, int col, double tol,
                         size_t ref)
{
    hl_hvc *c = h->c;
    hl_hvc_var *nv = hl_realloc(c->vars, (c->nvars + 1) * sizeof *nv);
    if (!nv)
        return HL_ERR_NOMEM;
    c->vars = nv;
    hl_hvc_var *v = &c->vars[c->nvars];
    memset(v, 0, sizeof *v);
    v->hopsan = hl_strdup(name);
    v->timecol = timecol;
    v->col = col;
    v->tol = tol;
    v->ref = ref;
    if (!v->hopsan)
        return HL_ERR_NOMEM;
    c->nvars++;
    return HL_OK;
}

/* The <tolerance>/<column>/<timecolumn> of a variable element. */
static hl_status var_fields(hvc_reader *h, const xmlNode *v, int need_timecol, int *timecol,
                            int *col, double *tol)
{
    char *tc = child_text(v, "timecolumn"), *cc = child_text(v, "column");
    char *tt = child_text(v, "tolerance");
    hl_status s = HL_OK;
    *timecol = 0;
    *tol = HL_HVC_DEFAULT_TOL;
    if (!parse_index(cc, col))
        s = bad(h, HL_ERR_PARSE, nl_xml_line(v), "<column> '%s': expected a column number",
                cc ? cc : "(missing)");
    else if (need_timecol && tc && !parse_index(tc, timecol))
        s = bad(h, HL_ERR_PARSE, nl_xml_line(v),
                "<timecolumn> '%s': expected a column number", tc);
    else if (tt) {
        char *end = NULL;
        *tol = strtod_l(tt, &end, h->loc);
        if (end == tt || *end || !(*tol > 0.0) || !isfinite(*tol))
            s = bad(h, HL_ERR_PARSE, nl_xml_line(v), "<tolerance> '%s': expected a number > 0",
                    tt);
    }
    free(tc);
    free(cc);
    free(tt);
    return s;
}

/* hvc 0.2: <hvdfile> and <variable name> elements with their columns. */
static hl_status read_v02(hvc_reader *h, const xmlNode *val)
{
    char *hvd = child_text(val, "hvdfile");
    size_t ri = 0;
    hl_status s = HL_OK;
    if (!hvd || !*hvd)
        s = bad(h, HL_ERR_PARSE, nl_xml_line(val), "no <hvdfile> (hvc 0.2)");
    else if (!ref_index(h, hvd, &ri))
        s = HL_ERR_NOMEM;
    free(hvd);
    for (const xmlNode *v = val->children; v && s == HL_OK; v = v->next) {
        if (!is_el(v, "variable"))
            continue;
        char *name = prop(v, "name");
        int tc = 0, col = 0;
        double tol = HL_HVC_DEFAULT_TOL;
        if (!name || !*name)
            s = bad(h, HL_ERR_PARSE, nl_xml_line(v), "<variable> without a name");
        else
            s = var_fields(h, v, 1, &tc, &col, &tol);
        if (s == HL_OK)
            s = add_var(h, name, tc, col, tol, ri);
        free(name);
    }
    return s;
}

/* hvc 0.1: <component name><port name><variable name><csvfile>...</variable>. */
static hl_status read_v01(hvc_reader *h, const xmlNode *val)
{
    hl_status s = HL_OK;
    for (const xmlNode *cn = val->children; cn && s == HL_OK; cn = cn->next) {
        if (!is_el(cn, "component"))
            continue;
        char *comp = prop(cn, "name");
        for (const xmlNode *pn = cn->children; pn && s == HL_OK; pn = pn->next) {
            if (!is_el(pn, "port"))
                continue;
            char *port = prop(pn, "name");
            for (const xmlNode *vn = pn->children; vn && s == HL_OK; vn = vn->next) {
                if (!is_el(vn, "variable"))
                    continue;
                char *var = prop(vn, "name");
                char *csv = child_text(vn, "csvfile");
                int tc = 0, col = 0;
                size_t ri = 0;
                double tol = HL_HVC_DEFAULT_TOL;
                if (!comp || !port || !var)
                    s = bad(h, HL_ERR_PARSE, nl_xml_line(vn),
                            "<component>, <port> and <variable> need a name");
                else if (!csv || !*csv)
                    s = bad(h, HL_ERR_PARSE, nl_xml_line(vn), "no <csvfile> (hvc 0.1)");
                else
                    s = var_fields(h, vn, 0, &tc, &col, &tol);
                if (s == HL_OK && !ref_index(h, csv, &ri))
                    s = HL_ERR_NOMEM;
                if (s == HL_OK) {
                    size_t n = strlen(comp) + strlen(port) + strlen(var) + 3;
                    char *full = hl_malloc(n);
                    if (!full)
                        s = HL_ERR_NOMEM;
                    else {
                        snprintf(full, n, "%s#%s#%s", comp, port, var);
                        s = add_var(h, full, 0, col, tol, ri);
                        free(full);
                    }
                }
                free(var);
                free(csv);
            }
            free(port);
        }
        free(comp);
    }
    return s;
}

static hl_status read_doc(hvc_reader *h, const xmlDoc *doc)
{
    hl_hvc *c = h->c;
    const xmlNode *root = xmlDocGetRootElement(doc);
    if (!is_el(root, "hopsanvalidationconfiguration"))
        return bad(h, HL_ERR_PARSE, root ? nl_xml_line(root) : 1,
                   "not a Hopsan validation configuration: expected "
                   "<hopsanvalidationconfiguration>");
    c->version = prop(root, "hvcversion");
    if (!c->version || (strcmp(c->version, "0.1") != 0 && strcmp(c->version, "0.2") != 0))
        return bad(h, HL_ERR_PARSE, nl_xml_line(root), "hvcversion '%s': hoplite reads 0.1 and 0.2",
                   c->version ? c->version : "(missing)");
    const xmlNode *val = NULL;
    for (const xmlNode *n = root->children; n && !val; n = n->next)
        if (is_el(n, "validation"))
            val = n;
    if (!val)
        return bad(h, HL_ERR_PARSE, nl_xml_line(root), "no <validation> element");
    char *mf = child_text(val, "modelfile");
    if (!mf || !*mf) {
        free(mf);
        return bad(h, HL_ERR_PARSE, nl_xml_line(val), "no <modelfile>");
    }
    c->model = nl_path_resolve(c->path, mf);
    free(mf);
    if (!c->model)
        return HL_ERR_NOMEM;
    hl_status s = strcmp(c->version, "0.1") == 0 ? read_v01(h, val) : read_v02(h, val);
    if (s == HL_OK && c->nvars == 0)
        s = bad(h, HL_ERR_PARSE, nl_xml_line(val), "no variables to compare");
    return s;
}

hl_status hl_hvc_read(const char *path, const hl_limits *lim, hl_hvc *c, hl_diag *d)
{
    memset(c, 0, sizeof *c);
    hvc_reader h = {c, d, (locale_t)0};
    c->path = hl_strdup(path);
    h.loc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (!c->path || !h.loc) {
        if (h.loc)
            freelocale(h.loc);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    }
    size_t max = hl_limit_get(lim, HL_LIMIT_FILE_SIZE);
    char *buf = NULL;
    size_t len = 0;
    hl_file_error e;
    hl_status s = hl_file_read(path, max, &buf, &len, &e);
    if (s != HL_OK) {
        char lt[HL_LIMIT_TEXT];
        if (e.fail == HL_FILE_NOT_REGULAR)
            s = bad(&h, HL_ERR_IO, 0, "cannot read the validation configuration: not a regular "
                                      "file");
        else if (e.fail == HL_FILE_TOO_BIG)
            s = bad(&h, HL_ERR_LIMIT, 0,
                    "the validation configuration is %llu bytes, more than the limit of %s; %s",
                    e.size, hl_limit_format(HL_LIMIT_FILE_SIZE, max, lt, sizeof lt),
                    hl_limit_hint(HL_LIMIT_FILE_SIZE));
        else if (e.fail == HL_FILE_NOMEM)
            s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
        else
            s = bad(&h, HL_ERR_IO, 0, "cannot read the validation configuration: %s",
                    strerror(e.err));
        freelocale(h.loc);
        return s;
    }
    nl_xml_guard g;
    memset(&g, 0, sizeof g);
    xmlParserCtxtPtr ctxt = len <= (size_t)INT32_MAX ? nl_xml_context(&g) : NULL;
    if (!ctxt) {
        free(buf);
        freelocale(h.loc);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    }
    xmlDocPtr doc = xmlCtxtReadMemory(ctxt, buf, (int)len, path, NULL, NL_XML_QUIET_OPTIONS);
    free(buf);
    if (g.entity_line || g.external_dtd)
        s = bad(&h, HL_ERR_PARSE, g.entity_line ? g.entity_line : g.external_dtd,
                "entities are not allowed");
    else if (!doc || !ctxt->wellFormed)
        s = g.nomem ? hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory")
                    : bad(&h, HL_ERR_PARSE, ctxt->lastError.line, "malformed XML: %s",
                          ctxt->lastError.message ? ctxt->lastError.message : "?");
    else if (nl_xml_find_entity(doc->children))
        s = bad(&h, HL_ERR_PARSE, 1, "entities are not allowed");
    xmlFreeParserCtxt(ctxt);
    if (s == HL_OK)
        s = read_doc(&h, doc);
    if (doc)
        xmlFreeDoc(doc);
    freelocale(h.loc);
    return s;
}

/* One row of comma-separated numbers (", " also) into vals; returns the count, or -1 when
 * malformed. */
static long parse_row(const char *p, double *vals, locale_t loc)
{
    long ncol = 0;
    for (;;) {
        char *end = NULL;
        double v = strtod_l(p, &end, loc);
        if (end == p || ncol >= HVC_MAX_COLS)
            return -1;
        vals[ncol++] = v;
        p = end;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == ',') {
            p++;
            continue;
        }
        while (isspace((unsigned char)*p))
            p++;
        return *p ? -1 : ncol;
    }
}

hl_status hl_hvc_read_ref(hl_hvc_ref *r, size_t max, hl_diag *d)
{
    if (max == 0)
        max = hl_limit_get(NULL, HL_LIMIT_REF_SIZE);
    char lt[HL_LIMIT_TEXT];
    hl_limit_format(HL_LIMIT_REF_SIZE, max, lt, sizeof lt);
    char *buf = NULL;
    size_t len = 0;
    hl_file_error e;
    hl_status s = hl_file_read(r->path, max, &buf, &len, &e);
    if (s != HL_OK) {
        hl_where w = hl_where_file(r->path, 0);
        if (e.fail == HL_FILE_NOT_REGULAR)
            return hl_diag_error(d, HL_ERR_IO, w,
                                 "cannot read the reference data: not a regular file");
        if (e.fail == HL_FILE_TOO_BIG && e.size)
            return hl_diag_error(d, HL_ERR_LIMIT, w,
                                 "reference data of %llu bytes, more than the limit of %s; %s",
                                 e.size, lt, hl_limit_hint(HL_LIMIT_REF_SIZE));
        if (e.fail == HL_FILE_TOO_BIG)
            return hl_diag_error(d, HL_ERR_LIMIT, w,
                                 "reference data larger than the limit of %s; %s", lt,
                                 hl_limit_hint(HL_LIMIT_REF_SIZE));
        if (e.fail == HL_FILE_NOMEM)
            return hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
        return hl_diag_error(d, HL_ERR_IO, w, "cannot open the reference data: %s",
                             strerror(e.err));
    }
    locale_t loc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (!loc) {
        free(buf);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(r->path, 0), "out of memory");
    }
    size_t cap = 0;
    int lineno = 0;
    double vals[HVC_MAX_COLS];
    /* line by line; a line is cut at a NUL byte in it (strtod stops there) */
    for (char *p = buf; s == HL_OK && p < buf + len;) {
        char *nl = memchr(p, '\n', (size_t)(buf + len - p));
        char *end = nl ? nl : buf + len;
        *end = '\0';
        lineno++;
        const char *q = p;
        p = end + 1;
        while (isspace((unsigned char)*q))
            q++;
        if (!*q)
            continue;
        long ncol = parse_row(q, vals, loc);
        if (ncol < 0) {
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(r->path, lineno),
                              "malformed reference data: expected comma-separated numbers");
            break;
        }
        if (r->nrows == 0)
            r->ncols = (size_t)ncol;
        else if ((size_t)ncol != r->ncols) {
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(r->path, lineno),
                              "row has %ld columns, the first row %zu", ncol, r->ncols);
            break;
        }
        if (r->nrows == cap) {
            cap = cap ? cap * 2 : 1024;
            double *nv = hl_realloc(r->v, cap * r->ncols * sizeof *nv);
            if (!nv) {
                s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(r->path, lineno),
                                  "out of memory");
                break;
            }
            r->v = nv;
        }
        memcpy(r->v + r->nrows * r->ncols, vals, (size_t)ncol * sizeof *vals);
        r->nrows++;
    }
    freelocale(loc);
    free(buf);
    if (s == HL_OK && r->nrows == 0)
        s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(r->path, 0),
                          "the reference data has no rows");
    return s;
}

hl_status hl_hvc_read_refs(hl_hvc *c, const hl_limits *lim, hl_diag *d)
{
    hl_status s = HL_OK;
    for (size_t i = 0; i < c->nrefs && s == HL_OK; i++)
        s = hl_hvc_read_ref(&c->refs[i], hl_limit_get(lim, HL_LIMIT_REF_SIZE), d);
    return s;
}

void hl_hvc_free(hl_hvc *c)
{
    if (!c)
        return;
    free(c->path);
    free(c->version);
    free(c->model);
    for (size_t i = 0; i < c->nvars; i++)
        free(c->vars[i].hopsan);
    free(c->vars);
    for (size_t i = 0; i < c->nrefs; i++) {
        free(c->refs[i].path);
        free(c->refs[i].v);
    }
    free(c->refs);
    memset(c, 0, sizeof *c);
}

/* ---------------------------------------------------------------- comparison ---- */

typedef struct tv {
    double t, v;
} tv;

static int cmp_tv(const void *a, const void *b)
{
    double x = ((const tv *)a)->t, y = ((const tv *)b)->t;
    return (x > y) - (x < y);
}

/* Linear interpolation in a time-sorted curve, held constant outside its range. */
static double interp(const tv *c, size_t n, double t)
{
    if (t <= c[0].t)
        return c[0].v;
    if (t >= c[n - 1].t)
        return c[n - 1].v;
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (c[mid].t <= t)
            lo = mid;
        else
            hi = mid;
    }
    double dt = c[hi].t - c[lo].t;
    if (!(dt > 0.0))
        return c[hi].v;
    return c[lo].v + (c[hi].v - c[lo].v) * (t - c[lo].t) / dt;
}

hl_status hl_hvc_compare(const hl_hvc *c, size_t i, const double *t, const double *y,
                         size_t n, hl_hvc_result *res, hl_diag *d)
{
    memset(res, 0, sizeof *res);
    const hl_hvc_var *v = &c->vars[i];
    const hl_hvc_ref *r = &c->refs[v->ref];
    if ((size_t)v->col >= r->ncols || (size_t)v->timecol >= r->ncols || r->nrows == 0)
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(c->path, 0),
                             "variable '%s' uses column %d, the reference data '%s' has %zu "
                             "columns (0..%zu)",
                             v->hopsan, v->col > v->timecol ? v->col : v->timecol, r->path,
                             r->ncols, r->ncols ? r->ncols - 1 : 0);
    tv *curve = hl_malloc(r->nrows * sizeof *curve);
    if (!curve)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    for (size_t k = 0; k < r->nrows; k++) {
        curve[k].t = r->v[k * r->ncols + (size_t)v->timecol];
        curve[k].v = r->v[k * r->ncols + (size_t)v->col];
    }
    qsort(curve, r->nrows, sizeof *curve, cmp_tv);
    res->pass = 1;
    res->worst_err = -1.0;
    res->first_fail_t = NAN;
    for (size_t k = 0; k < n; k++) {
        double ref = interp(curve, r->nrows, t[k]), sim = y[k];
        if (!isfinite(sim)) {
            res->nonfinite++;
            res->failures++;
            if (res->pass)
                res->first_fail_t = t[k];
            res->pass = 0;
            if (res->worst_err < HUGE_VAL) {
                res->worst_err = HUGE_VAL;
                res->worst_t = t[k];
                res->worst_sim = sim;
                res->worst_ref = ref;
            }
            continue;
        }
        if (fabs(ref) < HL_HVC_REF_ZERO || fabs(sim) < HL_HVC_SIM_ZERO)
            continue;
        res->compared++;
        double e = fabs(1.0 - sim / ref);
        if (e > res->worst_err) {
            res->worst_err = e;
            res->worst_t = t[k];
            res->worst_sim = sim;
            res->worst_ref = ref;
        }
        if (e > v->tol) {
            if (res->pass)
                res->first_fail_t = t[k];
            res->pass = 0;
            res->failures++;
        }
    }
    free(curve);
    return HL_OK;
}
