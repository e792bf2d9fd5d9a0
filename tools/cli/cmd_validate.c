/* hoplite validate — run a Hopsan validation configuration (.hvc) and compare the results
 * with its reference data the way Hopsan's validator does (HopsanCLI ModelValidation.cpp
 * and compareVectors(); TLM_NOTES "How Hopsan checks a validation case"; docs/import.md).
 *
 * For each listed variable, at every logged sample of the run, the reference curve (sorted
 * by time) is linearly interpolated at the sample's time, held at its first/last value
 * outside its range; a sample fails when |1 - sim/ref| > tolerance (default 0.01), except
 * that samples with |ref| < 1e-10 or |sim| < 1e-100 are skipped (Hopsan's rule). A NaN or
 * Inf in the results fails too, as does a run that stops early. The run is made three
 * times (1 thread, 1 thread again, exactly 2 threads) and the three must give bit-identical
 * logged values: hoplite is deterministic, so any difference is a defect.
 */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include "cli.h"
#include <hoplite/hmf.h>
#include <hoplite/netlist.h>
#include "paths.h"

/* Hopsan's thresholds (CliUtilities.cpp compareVectors()). */
#define REF_ZERO 1e-10
#define SIM_ZERO 1e-100
#define DEFAULT_TOL 0.01
/* Reference files at most this big. */
/* Runs for the consistency check: thread counts. */
static const int RUN_THREADS[] = {1, 1, 2};
#define NRUNS 3

typedef struct ref_data {
    char *path;
    size_t nrows, ncols;
    double *v; /* nrows * ncols, row major */
} ref_data;

typedef struct vcase {
    char *hopsan;   /* Hopsan variable name */
    char *hoplite;  /* resolved full name */
    int timecol, col;
    double tol;
    int ref;        /* index into refs */
    /* comparison results */
    int pass, nonfinite;
    size_t compared, failures;
    double worst_err, worst_t, worst_sim, worst_ref;
    double first_fail_t;
} vcase;

typedef struct vctx {
    const char *hvc;
    char *version;
    char *model;  /* resolved model path */
    vcase *vars;
    size_t nvars;
    ref_data *refs;
    size_t nrefs;
    locale_t loc;
    hl_diag *d;
    const hl_limits *lim; /* NULL: the defaults. The case (.hvc) and its model are bounded
                             by the netlist limits, reference data by max_ref_bytes */
} vctx;

void hl_cmd_validate_help(FILE *f)
{
    fputs("Usage: hoplite validate CASE.hvc [--json]\n"
          "\n"
          "Run a Hopsan validation configuration (hvc version 0.1 or 0.2): import its\n"
          "model, run it with the model's own settings, and compare each listed variable\n"
          "with the reference data as Hopsan does: the reference is interpolated at\n"
          "every logged sample and a sample fails when |1 - sim/ref| exceeds the\n"
          "variable's tolerance (default 0.01); samples with |ref| < 1e-10 are skipped.\n"
          "A NaN or Inf fails. The run is repeated (1 thread twice, then exactly 2\n"
          "threads) and the results must be identical. For each variable the worst\n"
          "sample (time, value, reference, relative error) is reported.\n"
          "\n"
          "Options:\n"
          "  --json       print a machine-readable report to standard output\n"
          "  -h, --help   show this help\n"
          "\n"
          "Exit code 0 only when every variable passes and the runs agree.\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

static void vctx_free(vctx *c)
{
    free(c->version);
    free(c->model);
    for (size_t i = 0; i < c->nvars; i++) {
        free(c->vars[i].hopsan);
        free(c->vars[i].hoplite);
    }
    free(c->vars);
    for (size_t i = 0; i < c->nrefs; i++) {
        free(c->refs[i].path);
        free(c->refs[i].v);
    }
    free(c->refs);
    if (c->loc)
        freelocale(c->loc);
}

static char *dupstr(const char *s)
{
    size_t n = strlen(s) + 1;
    char *r = malloc(n);
    if (r)
        memcpy(r, s, n);
    return r;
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
            char *r = malloc(len + 1);
            if (r) {
                memcpy(r, s, len);
                r[len] = '\0';
            }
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
    char *r = dupstr((const char *)v);
    xmlFree(v);
    return r;
}

static int line_of(const xmlNode *n)
{
    long l = xmlGetLineNo(n);
    return l < 0 ? 0 : (int)(l > 1000000000 ? 1000000000 : l);
}

static hl_status bad(vctx *c, hl_status s, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static hl_status bad(vctx *c, hl_status s, int line, const char *fmt, ...)
{
    char text[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    return hl_diag_error(c->d, s, hl_where_file(c->hvc, line), "%s", text);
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

/* Add (or find) the reference file `rel` (relative to the hvc). */
static int ref_index(vctx *c, const char *rel, int *out)
{
    char *path = nl_path_resolve(c->hvc, rel);
    if (!path)
        return 0;
    for (size_t i = 0; i < c->nrefs; i++)
        if (strcmp(c->refs[i].path, path) == 0) {
            free(path);
            *out = (int)i;
            return 1;
        }
    ref_data *nr = realloc(c->refs, (c->nrefs + 1) * sizeof *nr);
    if (!nr) {
        free(path);
        return 0;
    }
    c->refs = nr;
    memset(&c->refs[c->nrefs], 0, sizeof *c->refs);
    c->refs[c->nrefs].path = path;
    *out = (int)c->nrefs++;
    return 1;
}

static hl_status add_var(vctx *c, const char *name, int timecol, int col, double tol, int ref)
{
    vcase *nv = realloc(c->vars, (c->nvars + 1) * sizeof *nv);
    if (!nv)
        return HL_ERR_NOMEM;
    c->vars = nv;
    vcase *v = &c->vars[c->nvars];
    memset(v, 0, sizeof *v);
    v->hopsan = dupstr(name);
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
static hl_status var_fields(vctx *c, const xmlNode *v, int need_timecol, int *timecol, int *col,
                            double *tol)
{
    char *tc = child_text(v, "timecolumn"), *cc = child_text(v, "column");
    char *tt = child_text(v, "tolerance");
    hl_status s = HL_OK;
    *timecol = 0;
    *tol = DEFAULT_TOL;
    if (!parse_index(cc, col))
        s = bad(c, HL_ERR_PARSE, line_of(v), "<column> '%s': expected a column number",
                cc ? cc : "(missing)");
    else if (need_timecol && tc && !parse_index(tc, timecol))
        s = bad(c, HL_ERR_PARSE, line_of(v), "<timecolumn> '%s': expected a column number",
                tc);
    else if (tt) {
        char *end = NULL;
        *tol = strtod_l(tt, &end, c->loc);
        if (end == tt || *end || !(*tol > 0.0) || !isfinite(*tol))
            s = bad(c, HL_ERR_PARSE, line_of(v), "<tolerance> '%s': expected a number > 0", tt);
    }
    free(tc);
    free(cc);
    free(tt);
    return s;
}

static hl_status read_hvc(vctx *c)
{
    /* A regular file only (a device would be read forever), within the file-size limit.
     * A missing file is left to the parser, which reports it. */
    struct stat st;
    size_t max = hl_limit_get(c->lim, HL_LIMIT_FILE_SIZE);
    char lt[HL_LIMIT_TEXT];
    if (stat(c->hvc, &st) == 0 && !S_ISREG(st.st_mode))
        return bad(c, HL_ERR_IO, 0,
                   "cannot read the validation configuration: not a regular file");
    if (stat(c->hvc, &st) == 0 && (unsigned long long)st.st_size > (unsigned long long)max)
        return bad(c, HL_ERR_LIMIT, 0,
                   "the validation configuration is %lld bytes, more than the limit of %s; %s",
                   (long long)st.st_size, hl_limit_format(HL_LIMIT_FILE_SIZE, max, lt, sizeof lt),
                   hl_limit_hint(HL_LIMIT_FILE_SIZE));
    xmlInitParser();
    xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
    if (!ctxt)
        return HL_ERR_NOMEM;
    xmlDocPtr doc = xmlCtxtReadFile(ctxt, c->hvc, NULL,
                                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    hl_status s = HL_OK;
    if (!doc) {
        if (ctxt->lastError.code == XML_IO_LOAD_ERROR || ctxt->lastError.domain == XML_FROM_IO)
            s = bad(c, HL_ERR_IO, 0, "cannot read the validation configuration");
        else
            s = bad(c, HL_ERR_PARSE, ctxt->lastError.line, "malformed XML: %s",
                    ctxt->lastError.message ? ctxt->lastError.message : "?");
        xmlFreeParserCtxt(ctxt);
        return s;
    }
    xmlFreeParserCtxt(ctxt);
    const xmlNode *root = xmlDocGetRootElement(doc);
    const xmlNode *val = NULL;
    if (doc->intSubset && (doc->intSubset->entities || doc->intSubset->pentities)) {
        s = bad(c, HL_ERR_PARSE, 1, "entities are not allowed");
        goto done;
    }
    if (!root || strcmp((const char *)root->name, "hopsanvalidationconfiguration") != 0) {
        s = bad(c, HL_ERR_PARSE, root ? line_of(root) : 1,
                "not a Hopsan validation configuration: expected "
                "<hopsanvalidationconfiguration>");
        goto done;
    }
    c->version = prop(root, "hvcversion");
    if (!c->version || (strcmp(c->version, "0.1") != 0 && strcmp(c->version, "0.2") != 0)) {
        s = bad(c, HL_ERR_PARSE, line_of(root), "hvcversion '%s': hoplite reads 0.1 and 0.2",
                c->version ? c->version : "(missing)");
        goto done;
    }
    int v01 = strcmp(c->version, "0.1") == 0;
    for (const xmlNode *n = root->children; n; n = n->next)
        if (n->type == XML_ELEMENT_NODE && strcmp((const char *)n->name, "validation") == 0) {
            val = n;
            break;
        }
    if (!val) {
        s = bad(c, HL_ERR_PARSE, line_of(root), "no <validation> element");
        goto done;
    }
    char *mf = child_text(val, "modelfile");
    if (!mf || !*mf) {
        free(mf);
        s = bad(c, HL_ERR_PARSE, line_of(val), "no <modelfile>");
        goto done;
    }
    c->model = nl_path_resolve(c->hvc, mf);
    free(mf);
    if (!c->model) {
        s = HL_ERR_NOMEM;
        goto done;
    }
    if (!v01) {
        char *hvd = child_text(val, "hvdfile");
        int ri = -1;
        if (!hvd || !*hvd)
            s = bad(c, HL_ERR_PARSE, line_of(val), "no <hvdfile> (hvc 0.2)");
        else if (!ref_index(c, hvd, &ri))
            s = HL_ERR_NOMEM;
        free(hvd);
        if (s != HL_OK)
            goto done;
        for (const xmlNode *v = val->children; v && s == HL_OK; v = v->next) {
            if (v->type != XML_ELEMENT_NODE || strcmp((const char *)v->name, "variable") != 0)
                continue;
            char *name = prop(v, "name");
            int tc = 0, col = 0;
            double tol = DEFAULT_TOL;
            if (!name || !*name)
                s = bad(c, HL_ERR_PARSE, line_of(v), "<variable> without a name");
            else
                s = var_fields(c, v, 1, &tc, &col, &tol);
            if (s == HL_OK)
                s = add_var(c, name, tc, col, tol, ri);
            free(name);
        }
    } else {
        /* hvc 0.1: <component name><port name><variable name><csvfile>...</variable>. */
        for (const xmlNode *cn = val->children; cn && s == HL_OK; cn = cn->next) {
            if (cn->type != XML_ELEMENT_NODE || strcmp((const char *)cn->name, "component"))
                continue;
            char *comp = prop(cn, "name");
            for (const xmlNode *pn = cn->children; pn && s == HL_OK; pn = pn->next) {
                if (pn->type != XML_ELEMENT_NODE || strcmp((const char *)pn->name, "port"))
                    continue;
                char *port = prop(pn, "name");
                for (const xmlNode *vn = pn->children; vn && s == HL_OK; vn = vn->next) {
                    if (vn->type != XML_ELEMENT_NODE || strcmp((const char *)vn->name,
                                                               "variable"))
                        continue;
                    char *var = prop(vn, "name");
                    char *csv = child_text(vn, "csvfile");
                    int tc = 0, col = 0, ri = -1;
                    double tol = DEFAULT_TOL;
                    if (!comp || !port || !var)
                        s = bad(c, HL_ERR_PARSE, line_of(vn),
                                "<component>, <port> and <variable> need a name");
                    else if (!csv || !*csv)
                        s = bad(c, HL_ERR_PARSE, line_of(vn), "no <csvfile> (hvc 0.1)");
                    else
                        s = var_fields(c, vn, 0, &tc, &col, &tol);
                    if (s == HL_OK && !ref_index(c, csv, &ri))
                        s = HL_ERR_NOMEM;
                    if (s == HL_OK) {
                        size_t n = strlen(comp) + strlen(port) + strlen(var) + 3;
                        char *full = malloc(n);
                        if (!full)
                            s = HL_ERR_NOMEM;
                        else {
                            snprintf(full, n, "%s#%s#%s", comp, port, var);
                            s = add_var(c, full, 0, col, tol, ri);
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
    }
    if (s == HL_OK && c->nvars == 0)
        s = bad(c, HL_ERR_PARSE, line_of(val), "no variables to compare");
done:
    xmlFreeDoc(doc);
    return s;
}

/* Read one reference file: rows of comma-separated numbers (", " also), no header. */
static hl_status read_ref(vctx *c, ref_data *r)
{
    /* A regular file only: a device (/dev/zero) would be read forever, a FIFO waited on. */
    int fd = open(r->path, O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    struct stat st;
    if (fd >= 0 && (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))) {
        close(fd);
        return hl_diag_error(c->d, HL_ERR_IO, hl_where_file(r->path, 0),
                             "cannot read the reference data: not a regular file");
    }
    size_t max = hl_limit_get(c->lim, HL_LIMIT_REF_SIZE);
    char lt[HL_LIMIT_TEXT];
    hl_limit_format(HL_LIMIT_REF_SIZE, max, lt, sizeof lt);
    if (fd >= 0 && (unsigned long long)st.st_size > (unsigned long long)max) {
        close(fd);
        return hl_diag_error(c->d, HL_ERR_LIMIT, hl_where_file(r->path, 0),
                             "reference data of %lld bytes, more than the limit of %s; %s",
                             (long long)st.st_size, lt, hl_limit_hint(HL_LIMIT_REF_SIZE));
    }
    FILE *f = fd >= 0 ? fdopen(fd, "r") : NULL;
    if (!f) {
        int e = errno;
        if (fd >= 0)
            close(fd);
        return hl_diag_error(c->d, HL_ERR_IO, hl_where_file(r->path, 0),
                             "cannot open the reference data: %s", strerror(e));
    }
    size_t cap = 0;
    char *line = NULL;
    size_t lcap = 0, total = 0;
    ssize_t len;
    int lineno = 0;
    hl_status s = HL_OK;
    while ((len = getline(&line, &lcap, f)) >= 0) {
        lineno++;
        total += (size_t)len;
        if (total > max) {
            s = hl_diag_error(c->d, HL_ERR_LIMIT, hl_where_file(r->path, lineno),
                              "reference data larger than the limit of %s; %s", lt,
                              hl_limit_hint(HL_LIMIT_REF_SIZE));
            break;
        }
        const char *p = line;
        while (isspace((unsigned char)*p))
            p++;
        if (!*p)
            continue;
        size_t ncol = 0;
        double vals[256];
        for (;;) {
            char *end = NULL;
            double v = strtod_l(p, &end, c->loc);
            if (end == p || ncol >= 256) {
                s = hl_diag_error(c->d, HL_ERR_PARSE, hl_where_file(r->path, lineno),
                                  "malformed reference data: expected comma-separated numbers");
                break;
            }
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
            if (*p) {
                s = hl_diag_error(c->d, HL_ERR_PARSE, hl_where_file(r->path, lineno),
                                  "malformed reference data: expected comma-separated numbers");
            }
            break;
        }
        if (s != HL_OK)
            break;
        if (r->nrows == 0)
            r->ncols = ncol;
        else if (ncol != r->ncols) {
            s = hl_diag_error(c->d, HL_ERR_PARSE, hl_where_file(r->path, lineno),
                              "row has %zu columns, the first row %zu", ncol, r->ncols);
            break;
        }
        if (r->nrows == cap) {
            cap = cap ? cap * 2 : 1024;
            double *nv = realloc(r->v, cap * r->ncols * sizeof *nv);
            if (!nv) {
                s = HL_ERR_NOMEM;
                break;
            }
            r->v = nv;
        }
        memcpy(r->v + r->nrows * r->ncols, vals, ncol * sizeof *vals);
        r->nrows++;
    }
    free(line);
    fclose(f);
    if (s == HL_OK && r->nrows == 0)
        s = hl_diag_error(c->d, HL_ERR_PARSE, hl_where_file(r->path, 0),
                          "the reference data has no rows");
    return s;
}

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

/* Compare variable v (values y at times t, n samples) with its reference. */
static hl_status compare(vctx *c, vcase *v, const double *t, const double *y, size_t n)
{
    const ref_data *r = &c->refs[v->ref];
    if ((size_t)v->col >= r->ncols || (size_t)v->timecol >= r->ncols)
        return hl_diag_error(c->d, HL_ERR_PARSE, hl_where_file(c->hvc, 0),
                             "variable '%s' uses column %d, the reference data '%s' has %zu "
                             "columns (0..%zu)",
                             v->hopsan, v->col > v->timecol ? v->col : v->timecol, r->path,
                             r->ncols, r->ncols - 1);
    tv *curve = malloc(r->nrows * sizeof *curve);
    if (!curve)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < r->nrows; i++) {
        curve[i].t = r->v[i * r->ncols + (size_t)v->timecol];
        curve[i].v = r->v[i * r->ncols + (size_t)v->col];
    }
    qsort(curve, r->nrows, sizeof *curve, cmp_tv);
    v->pass = 1;
    v->worst_err = -1.0;
    v->first_fail_t = NAN;
    for (size_t i = 0; i < n; i++) {
        double ref = interp(curve, r->nrows, t[i]), sim = y[i];
        if (!isfinite(sim)) {
            v->nonfinite++;
            v->failures++;
            if (v->pass)
                v->first_fail_t = t[i];
            v->pass = 0;
            if (v->worst_err < HUGE_VAL) {
                v->worst_err = HUGE_VAL;
                v->worst_t = t[i];
                v->worst_sim = sim;
                v->worst_ref = ref;
            }
            continue;
        }
        if (fabs(ref) < REF_ZERO || fabs(sim) < SIM_ZERO)
            continue;
        v->compared++;
        double e = fabs(1.0 - sim / ref);
        if (e > v->worst_err) {
            v->worst_err = e;
            v->worst_t = t[i];
            v->worst_sim = sim;
            v->worst_ref = ref;
        }
        if (e > v->tol) {
            if (v->pass)
                v->first_fail_t = t[i];
            v->pass = 0;
            v->failures++;
        }
    }
    free(curve);
    return HL_OK;
}

/* One run's logged results, copied out of the model. */
typedef struct run_out {
    int threads_used;
    int complete;
    double stopped_at; /* s, the time reached */
    double wall;
    size_t n;
    double *t;
    double **y; /* [nvars][n] */
} run_out;

static void run_out_free(run_out *r, size_t nvars)
{
    free(r->t);
    if (r->y)
        for (size_t i = 0; i < nvars; i++)
            free(r->y[i]);
    free(r->y);
}

static hl_status do_run(vctx *c, const hl_registry *reg, int threads, int resolve, run_out *out)
{
    memset(out, 0, sizeof *out);
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    hl_status s;
    const hl_netlist_limits *nl = c->lim ? &c->lim->netlist : NULL;
    if (hl_hmf_is_hmf_path(c->model))
        s = hl_hmf_read_with_limits(reg, c->model, nl, c->d, &m, &info);
    else
        s = hl_netlist_read(reg, c->model, nl, c->d, &m);
    if (s != HL_OK)
        goto done;
    hl_model_clear_logs(m);
    for (size_t i = 0; i < c->nvars && s == HL_OK; i++) {
        vcase *v = &c->vars[i];
        if (resolve) {
            if (info) {
                s = hl_hmf_resolve(info, v->hopsan, &v->hoplite, c->d);
            } else {
                v->hoplite = dupstr(v->hopsan);
                s = v->hoplite ? HL_OK : HL_ERR_NOMEM;
            }
            if (s != HL_OK) {
                hl_diag_error(c->d, s, hl_where_file(c->hvc, 0),
                              "variable '%s' does not name a variable of the model",
                              v->hopsan);
                break;
            }
        }
        hl_where w = hl_where_file(c->hvc, 0);
        w.variable = v->hoplite;
        s = hl_def_add_log(m, v->hoplite, w);
    }
    if (s != HL_OK)
        goto done;
    hl_run_opts opts = hl_run_opts_default();
    opts.max_log_bytes = hl_limit_get(c->lim, HL_LIMIT_MEMORY);
    opts.threads = threads;
    opts.exact_threads = 1;
    s = hl_model_init(m, &opts);
    if (s != HL_OK)
        goto done;
    hl_status srun = hl_model_run(m);
    out->complete = hl_model_complete(m) && srun == HL_OK;
    out->stopped_at = hl_model_time(m);
    out->threads_used = hl_model_threads_used(m);
    out->wall = hl_model_wall_seconds(m);
    out->n = hl_results_nsamples(m);
    out->t = malloc((out->n ? out->n : 1) * sizeof *out->t);
    out->y = calloc(c->nvars, sizeof *out->y);
    if (!out->t || !out->y) {
        s = HL_ERR_NOMEM;
        goto done;
    }
    memcpy(out->t, hl_results_time(m), out->n * sizeof *out->t);
    for (size_t i = 0; i < c->nvars; i++) {
        long k = hl_results_find(m, c->vars[i].hoplite);
        out->y[i] = malloc((out->n ? out->n : 1) * sizeof **out->y);
        if (!out->y[i] || k < 0) {
            s = k < 0 ? hl_diag_error(c->d, HL_ERR_INTERNAL, hl_where_none(),
                                      "'%s' was not logged", c->vars[i].hoplite)
                      : HL_ERR_NOMEM;
            goto done;
        }
        memcpy(out->y[i], hl_results_values(m, (size_t)k), out->n * sizeof **out->y);
    }
done:
    hl_hmf_info_free(info);
    if (m)
        hl_model_destroy(m);
    return s;
}

/* Whether two runs logged bit-identical times and values; first difference in *where_t. */
static int identical(const run_out *a, const run_out *b, size_t nvars, double *where_t,
                     size_t *which)
{
    if (a->n != b->n) {
        *where_t = NAN;
        *which = SIZE_MAX;
        return 0;
    }
    for (size_t k = 0; k < a->n; k++)
        if (memcmp(&a->t[k], &b->t[k], sizeof(double)) != 0) {
            *where_t = a->t[k];
            *which = SIZE_MAX;
            return 0;
        }
    for (size_t i = 0; i < nvars; i++)
        for (size_t k = 0; k < a->n; k++)
            if (memcmp(&a->y[i][k], &b->y[i][k], sizeof(double)) != 0) {
                *where_t = a->t[k];
                *which = i;
                return 0;
            }
    return 1;
}

static cJSON *num(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

int hl_cmd_validate(int argc, char **argv)
{
    static const char *const cmd = "validate";
    const char *hvc = NULL;
    int json = 0, opts_done = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (!opts_done && arg[0] == '-' && arg[1] != '\0') {
            if (strcmp(arg, "--") == 0) {
                opts_done = 1;
                continue;
            }
            if (hl_cli_is_help(arg)) {
                hl_cmd_validate_help(stdout);
                return HL_EXIT_OK;
            }
            if (strcmp(arg, "--json") == 0) {
                json = 1;
                continue;
            }
            return hl_cli_usage_error(cmd, "unknown option '%s'", arg);
        }
        if (hvc)
            return hl_cli_usage_error(cmd, "unexpected argument '%s'", arg);
        hvc = arg;
    }
    if (!hvc)
        return hl_cli_usage_error(cmd, "missing CASE.hvc (a Hopsan validation configuration)");

    vctx c;
    memset(&c, 0, sizeof c);
    c.hvc = hvc;
    c.lim = hl_cli_limits();
    c.d = hl_diag_create();
    c.loc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    hl_registry *reg = NULL;
    run_out runs[NRUNS];
    memset(runs, 0, sizeof runs);
    int code = HL_EXIT_FAILED;
    if (!c.d || !c.loc) {
        fputs("hoplite validate: out of memory\n", stderr);
        goto out;
    }
    hl_status s = read_hvc(&c);
    for (size_t i = 0; i < c.nrefs && s == HL_OK; i++)
        s = read_ref(&c, &c.refs[i]);
    if (s == HL_OK)
        s = hl_cli_registry(&reg, c.d);
    for (int r = 0; r < NRUNS && s == HL_OK; r++)
        s = do_run(&c, reg, RUN_THREADS[r], r == 0, &runs[r]);
    if (s != HL_OK) {
        hl_cli_print_diag(c.d, stderr);
        code = hl_status_exit_code(s);
        if (code == HL_EXIT_OK)
            code = HL_EXIT_FAILED;
        goto out;
    }
    int all = 1;
    for (size_t i = 0; i < c.nvars && s == HL_OK; i++) {
        s = compare(&c, &c.vars[i], runs[0].t, runs[0].y[i], runs[0].n);
        all &= c.vars[i].pass;
    }
    if (s != HL_OK) {
        hl_cli_print_diag(c.d, stderr);
        code = hl_status_exit_code(s);
        goto out;
    }
    int complete = 1, consistent = 1;
    double diff_t = NAN;
    size_t diff_var = SIZE_MAX;
    int diff_run = -1;
    for (int r = 0; r < NRUNS; r++)
        complete &= runs[r].complete;
    for (int r = 1; r < NRUNS && consistent; r++)
        if (!identical(&runs[0], &runs[r], c.nvars, &diff_t, &diff_var)) {
            consistent = 0;
            diff_run = r;
        }
    /* A variable compared over part of the run only does not pass. */
    if (!complete)
        for (size_t i = 0; i < c.nvars; i++)
            c.vars[i].pass = 0;
    int pass = all && complete && consistent;

    if (json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "format", "hoplite-validation");
        cJSON_AddNumberToObject(o, "version", 1);
        cJSON_AddStringToObject(o, "case", hvc);
        cJSON_AddStringToObject(o, "hvcversion", c.version);
        cJSON_AddStringToObject(o, "model", c.model);
        cJSON_AddBoolToObject(o, "pass", pass);
        cJSON_AddBoolToObject(o, "complete", complete);
        cJSON_AddItemToObject(o, "stopped_at", complete ? cJSON_CreateNull()
                                                        : num(runs[0].stopped_at));
        cJSON_AddBoolToObject(o, "consistent", consistent);
        cJSON *ra = cJSON_AddArrayToObject(o, "runs");
        for (int r = 0; r < NRUNS; r++) {
            cJSON *ro = cJSON_CreateObject();
            cJSON_AddNumberToObject(ro, "threads", runs[r].threads_used);
            cJSON_AddNumberToObject(ro, "samples", (double)runs[r].n);
            cJSON_AddBoolToObject(ro, "complete", runs[r].complete);
            cJSON_AddItemToObject(ro, "wall_s", num(runs[r].wall));
            cJSON_AddItemToArray(ra, ro);
        }
        cJSON *va = cJSON_AddArrayToObject(o, "variables");
        for (size_t i = 0; i < c.nvars; i++) {
            const vcase *v = &c.vars[i];
            cJSON *vo = cJSON_CreateObject();
            cJSON_AddStringToObject(vo, "name", v->hopsan);
            cJSON_AddStringToObject(vo, "hoplite", v->hoplite);
            cJSON_AddBoolToObject(vo, "pass", v->pass);
            cJSON_AddNumberToObject(vo, "tolerance", v->tol);
            cJSON_AddNumberToObject(vo, "samples", (double)runs[0].n);
            cJSON_AddNumberToObject(vo, "compared", (double)v->compared);
            cJSON_AddNumberToObject(vo, "failures", (double)v->failures);
            cJSON_AddNumberToObject(vo, "nonfinite", (double)v->nonfinite);
            cJSON_AddItemToObject(vo, "first_failure_time", num(v->first_fail_t));
            cJSON *w = cJSON_CreateObject();
            int has = v->worst_err >= 0.0;
            cJSON_AddItemToObject(w, "time", has ? num(v->worst_t) : cJSON_CreateNull());
            cJSON_AddItemToObject(w, "value", has ? num(v->worst_sim) : cJSON_CreateNull());
            cJSON_AddItemToObject(w, "reference", has ? num(v->worst_ref) : cJSON_CreateNull());
            cJSON_AddItemToObject(w, "rel_error", has ? num(v->worst_err) : cJSON_CreateNull());
            cJSON_AddItemToObject(vo, "worst", w);
            cJSON_AddItemToArray(va, vo);
        }
        char *text = cJSON_PrintUnformatted(o);
        if (text) {
            puts(text);
            free(text);
        }
        cJSON_Delete(o);
    } else {
        printf("case     %s (hvc %s)\nmodel    %s\n", hvc, c.version, c.model);
        printf("runs     %d: threads", NRUNS);
        for (int r = 0; r < NRUNS; r++)
            printf(" %d", runs[r].threads_used);
        printf(", %zu samples each, %s\n", runs[0].n,
               consistent ? "identical results" : "RESULTS DIFFER");
        if (!complete)
            printf("INCOMPLETE: the run stopped at t = %.9g s\n", runs[0].stopped_at);
        for (size_t i = 0; i < c.nvars; i++) {
            const vcase *v = &c.vars[i];
            printf("%s  %s (%s): ", v->pass ? "PASS" : "FAIL", v->hopsan, v->hoplite);
            if (v->worst_err < 0.0)
                printf("no sample compared (reference below 1e-10 throughout)\n");
            else
                printf("worst |1 - sim/ref| = %.3g at t = %.6g s (sim %.9g, ref %.9g), "
                       "tolerance %g, %zu of %zu samples fail\n",
                       v->worst_err, v->worst_t, v->worst_sim, v->worst_ref, v->tol,
                       v->failures, v->compared + v->nonfinite);
        }
    }
    if (!complete)
        hl_diag_error(c.d, HL_ERR_NUMERIC, hl_where_file(hvc, 0),
                      "a run stopped before the stop time");
    if (!consistent) {
        if (diff_var == SIZE_MAX)
            hl_diag_error(c.d, HL_ERR_INTERNAL, hl_where_file(hvc, 0),
                          "run %d (%d threads) logged other times than run 1", diff_run + 1,
                          RUN_THREADS[diff_run]);
        else
            hl_diag_error(c.d, HL_ERR_INTERNAL, hl_where_file(hvc, 0),
                          "run %d (%d threads) differs from run 1 in '%s' at t = %g s",
                          diff_run + 1, RUN_THREADS[diff_run], c.vars[diff_var].hoplite,
                          diff_t);
    }
    hl_cli_print_diag(c.d, stderr);
    fprintf(stderr, "%s: %s\n", hvc, pass ? "PASS" : "FAIL");
    code = pass ? HL_EXIT_OK : HL_EXIT_FAILED;
out:
    for (int r = 0; r < NRUNS; r++)
        run_out_free(&runs[r], c.nvars);
    vctx_free(&c);
    if (reg)
        hl_registry_destroy(reg);
    hl_diag_destroy(c.d);
    return code;
}
