/* hoplite netlist — the XML reader (ARCHITECTURE §3, docs/netlist.md).
 *
 * Two passes per file:
 *   1. libxml2 builds a tree. The parser context is hardened: no network, no DTD loading,
 *      no entity substitution; SAX hooks refuse any entity declaration or reference and any
 *      external DTD, and bound the element depth, the element count and every attribute's
 *      length while parsing, before the tree can grow. libxml2's own messages go through
 *      the context's structured error handler into the hl_diag list (with file:line), so
 *      nothing is ever printed.
 *   2. the tree is walked and the model built with the hl_def_* calls of model.h. Every
 *      element and attribute is checked; all problems of a file are reported in one pass
 *      (an item that failed is still checked for syntax, without being built), then the
 *      read fails with the status of the first problem.
 * Subsystem files are read recursively from the <subsystem file="..."> that names them,
 * relative to that file's folder, with a stack of the files being read (device and inode)
 * to detect a file that includes itself.
 */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/SAX2.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>
#include <hoplite/alloc.h>
#include <hoplite/files.h>

#include <hoplite/plugin.h>
#include <hoplite/util.h>

#include <hoplite/netlist.h>

#include "expand.h"
#include "paths.h"
#include "plugin_path.h"
#include "writer_parts.h"
#include "xml_safe.h"


/* libxml2 messages kept per file: the parser stops at the first fatal error, so more than
 * a few are only warnings or consequences. */
#define MAX_XML_MESSAGES 20

/* Problems listed per read. Past this the walk stops with one last message: a hostile file
 * of a million unknown elements must not become a million messages. */
#define MAX_PROBLEMS 1000

hl_netlist_limits hl_netlist_limits_default(void)
{
    return hl_limits_default().netlist;
}

/* A zero (or negative) field of the caller's limits takes the default, so that a struct
 * filled before a field was added keeps working. */
hl_netlist_limits nl_effective_limits(const hl_netlist_limits *in)
{
    hl_limits l;
    memset(&l, 0, sizeof l);
    if (in)
        l.netlist = *in;
    return hl_limits_effective(&l).netlist;
}

/* ------------------------------------------------------------------ reader state ---- */

/* One file on the stack of files being read (innermost last). */
typedef struct file_frame {
    const char *path;  /* as in messages: the resolved path, or the memory buffer's name */
    int has_id;        /* dev/ino valid (0 for a memory buffer) */
    dev_t dev;
    ino_t ino;
    int depth;         /* 0: the model file; n: a subsystem file n levels down */
    const struct file_frame *parent;
} file_frame;

typedef struct reader {
    const hl_registry *reg;
    hl_registry *load; /* hl_netlist_read_with_plugins: load each <plugin> into it (the same
                          object as reg) as it is read; NULL: only record the paths */
    hl_diag *d;
    hl_netlist_limits lim;
    hl_model *m;
    locale_t c_locale;  /* "C" numeric locale for x/y, whatever the process locale is */
    hl_status first;    /* status of the first problem, HL_OK while there is none */
    size_t nerrors;
    size_t nitems;      /* components and subsystem items so far (limit max_components) */
    int items_reported; /* the item limit was reported once: nothing more is made */
    int stopped;        /* MAX_PROBLEMS reached and said so */
    int quiet;          /* > 0 while a subsystem file is read only to be counted: problems
                           are left to the reading proper, which reports them */
    nl_count_table counts; /* what each subsystem file expands to (expand.h) */
    char *root;         /* lim.trust without allow_paths: subsystem and data files only
                           within this folder tree (absolute, links resolved); else NULL */
    char *plugin_dir;   /* lim.trust's plugin_dir, resolved (NULL: none, or unresolvable) */
} reader;

/* 1 when paths are confined and `path` lies outside the model's folder tree. */
static int outside(const reader *r, const char *path)
{
    return r->root && !hl_path_inside(r->root, path);
}

/* The value of limit id in r's limits as text ("64 MiB"), into buf. */
static const char *lim_text(const reader *r, hl_limit_id id, char *buf, size_t n)
{
    hl_limits l;
    memset(&l, 0, sizeof l);
    l.netlist = r->lim;
    return hl_limit_format(id, hl_limit_get(&l, id), buf, n);
}

/* Where in which file the walk is. */
typedef struct walk {
    reader *r;
    const char *file;  /* file name in messages and in every item's hl_loc */
    const char *base;  /* relative paths are relative to this file's folder; NULL = cwd */
    const file_frame *frame;
} walk;

typedef enum sys_kind {
    SYS_ROOT,   /* the <model> of the file being read as the model */
    SYS_FILE,   /* the <model> of a subsystem file */
    SYS_INLINE  /* an inline <subsystem> */
} sys_kind;

static void note(reader *r, hl_status s)
{
    if (s == HL_OK || r->quiet)
        return;
    if (r->first == HL_OK)
        r->first = s;
    r->nerrors++;
}

/* Record an error at file:line (variable may be NULL) and note its status. */
static void rd_errv(reader *r, hl_status s, const char *file, int line, const char *variable,
                    const char *fmt, va_list ap)
{
    if (r->quiet)
        return;
    if (r->nerrors >= MAX_PROBLEMS) {
        note(r, s);
        return;
    }
    char small[512];
    va_list ap2;
    va_copy(ap2, ap);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    char *text = small;
    char *big = NULL;
    if (n >= (int)sizeof small) {
        big = hl_malloc((size_t)n + 1);
        if (big) {
            vsnprintf(big, (size_t)n + 1, fmt, ap2);
            text = big;
        }
    }
    va_end(ap2);
    hl_where w = hl_where_file(file, line);
    w.variable = variable;
    hl_diag_error(r->d, s, w, "%s", text);
    free(big);
    note(r, s);
}

static void rd_err(reader *r, hl_status s, const char *file, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static void rd_err(reader *r, hl_status s, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    rd_errv(r, s, file, line, NULL, fmt, ap);
    va_end(ap);
}

static void rd_err_var(reader *r, hl_status s, const char *file, int line, const char *var,
                       const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;
static void rd_err_var(reader *r, hl_status s, const char *file, int line, const char *var,
                       const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    rd_errv(r, s, file, line, var, fmt, ap);
    va_end(ap);
}

static const char *nm(const xmlNode *n)
{
    return (const char *)n->name;
}

static hl_where where_of(const walk *w, const xmlNode *n)
{
    return hl_where_file(w->file, nl_xml_line(n));
}

/* ---------------------------------------------------------------- suggestions ---- */

/* A candidate is suggested within 2 edits and less than half its own length. */
static size_t near_rule(const char *name, const char *cand)
{
    (void)name;
    size_t len = strlen(cand), half = len ? (len - 1) / 2 : 0;
    return half < 2 ? half : 2;
}

/* The candidate closest to name (near_rule), or NULL; cands is NULL-terminated. */
static const char *closest(const char *name, const char *const *cands)
{
    size_t n = 0;
    while (cands[n])
        n++;
    return hl_suggest(name, cands, n, near_rule);
}

/* "a, b, c" of a NULL-terminated list, into buf. */
static const char *list_of(const char *const *names, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; names[i]; i++) {
        int k = snprintf(buf + used, n - used, "%s%s", i ? ", " : "", names[i]);
        if (k < 0 || (size_t)k >= n - used)
            break;
        used += (size_t)k;
    }
    return buf;
}

/* ------------------------------------------------------------- libxml2 parsing ---- */

/* Per-parse state reached from the libxml2 callbacks through ctxt->_private. */
typedef struct parse_state {
    nl_xml_guard g;      /* first: the safe set-up's hooks find it at ctxt->_private */
    reader *r;
    const char *file;
    int messages;        /* libxml2 messages recorded */
    int xml_errors;      /* of which errors */
} parse_state;

static parse_state *state_of(void *ctx)
{
    xmlParserCtxtPtr c = ctx;
    return c->_private;
}

static void on_xml_error(void *ctx, nl_xml_error *e)
{
    parse_state *ps = state_of(ctx);
    if (!ps || !e)
        return;
    int warning = e->level == XML_ERR_WARNING;
    if (!warning)
        ps->xml_errors++;
    if (e->code == XML_ERR_NO_MEMORY) {
        rd_err(ps->r, HL_ERR_NOMEM, ps->file, e->line, "out of memory parsing the XML");
        return;
    }
    if (ps->messages >= MAX_XML_MESSAGES)
        return;
    ps->messages++;
    char text[512];
    snprintf(text, sizeof text, "%s", e->message ? e->message : "unknown XML error");
    size_t k = strlen(text);
    while (k > 0 && (text[k - 1] == '\n' || text[k - 1] == '\r' || text[k - 1] == ' '))
        text[--k] = '\0';
    if (warning) {
        if (ps->r->quiet)
            return;
        hl_diag_add(ps->r->d, HL_ERR_PARSE, HL_LEVEL_WARNING, hl_where_file(ps->file, e->line),
                    "XML warning: %s", text);
        return;
    }
    rd_err(ps->r, HL_ERR_PARSE, ps->file, e->line, "malformed XML: %s", text);
}

/* Parse one document; NULL (problems reported) on failure. */
static xmlDocPtr parse_doc(reader *r, const char *buf, size_t len, const char *file)
{
    if (len == 0) {
        rd_err(r, HL_ERR_PARSE, file, 1, "the file is empty; a netlist is a <model> element");
        return NULL;
    }
    if (len > r->lim.max_file_bytes || len > (size_t)INT_MAX) {
        char lt[HL_LIMIT_TEXT];
        rd_err(r, HL_ERR_LIMIT, file, 1,
               "the netlist is %zu bytes, more than the limit of %s (max_file_bytes); %s", len,
               lim_text(r, HL_LIMIT_FILE_SIZE, lt, sizeof lt), hl_limit_hint(HL_LIMIT_FILE_SIZE));
        return NULL;
    }
    parse_state ps;
    memset(&ps, 0, sizeof ps);
    ps.r = r;
    ps.file = file;
    xmlParserCtxtPtr ctxt = nl_xml_context(&ps.g);
    if (!ctxt) {
        rd_err(r, HL_ERR_NOMEM, file, 0, "out of memory creating the XML parser");
        return NULL;
    }
    /* the reader reports libxml2's messages itself, and bounds depth, count and
     * attribute length as the elements arrive */
    ctxt->sax->serror = on_xml_error;
    ps.g.max_depth = r->lim.max_depth;
    ps.g.max_elements = r->lim.max_elements;
    ps.g.max_attr_bytes = r->lim.max_attr_bytes;
    nl_xml_bound(ctxt);
    xmlDocPtr doc = xmlCtxtReadMemory(ctxt, buf, (int)len, file, NULL, NL_XML_OPTIONS);
    int well_formed = ctxt->wellFormed;
    ctxt->_private = NULL;
    xmlFreeParserCtxt(ctxt);

    int bad = 0;
    if (ps.g.entity_line) {
        rd_err(r, HL_ERR_PARSE, file, ps.g.entity_line,
               "entities are not allowed: a netlist may not declare or use entities "
               "(<!ENTITY ...>, &name;); write the text itself or a character reference");
        bad = 1;
    }
    if (ps.g.external_dtd) {
        rd_err(r, HL_ERR_PARSE, file, ps.g.external_dtd,
               "external DTDs are not allowed: remove the SYSTEM/PUBLIC part of <!DOCTYPE>");
        bad = 1;
    }
    if (ps.g.depth_line) {
        rd_err(r, HL_ERR_LIMIT, file, ps.g.depth_line,
               "elements are nested deeper than the limit of %d levels (max_depth); %s",
               r->lim.max_depth, hl_limit_hint(HL_LIMIT_XML_DEPTH));
        bad = 1;
    }
    if (ps.g.count_line) {
        rd_err(r, HL_ERR_LIMIT, file, ps.g.count_line,
               "the file has more than the limit of %zu elements (max_elements); %s",
               r->lim.max_elements, hl_limit_hint(HL_LIMIT_ELEMENTS));
        bad = 1;
    }
    if (ps.g.attr_line) {
        char lt[HL_LIMIT_TEXT];
        rd_err_var(r, HL_ERR_LIMIT, file, ps.g.attr_line, ps.g.attr_name,
                   "attribute '%s' is %zu bytes long, more than the limit of %s "
                   "(max_attr_bytes); %s",
                   ps.g.attr_name, ps.g.attr_len, lim_text(r, HL_LIMIT_ATTR_SIZE, lt, sizeof lt),
                   hl_limit_hint(HL_LIMIT_ATTR_SIZE));
        bad = 1;
    }
    if (!bad && (!doc || !well_formed || ps.xml_errors > 0)) {
        /* No document and no error reported: libxml2 could not even set up its input (it
         * reports that to no context), which only running out of memory does. */
        if (ps.xml_errors == 0 && !doc)
            rd_err(r, HL_ERR_NOMEM, file, 0, "out of memory: the XML parser could not start");
        else if (ps.xml_errors == 0)
            rd_err(r, HL_ERR_PARSE, file, 1, "malformed XML");
        bad = 1;
    }
    if (!bad) {
        int l = nl_xml_find_entity(doc->children);
        if (l) {
            rd_err(r, HL_ERR_PARSE, file, l, "entities are not allowed (entity reference)");
            bad = 1;
        }
    }
    if (bad) {
        if (doc)
            xmlFreeDoc(doc);
        return NULL;
    }
    return doc;
}

/* Read a whole regular file into a malloc'd NUL-terminated buffer (hl_file_read), its
 * identity into id. Problems are reported at (file, line): the file itself for the model,
 * the naming <subsystem> for a subsystem. */
static int load_file(reader *r, const char *path, const char *file, int line, const char *what,
                     char **out, size_t *len, unsigned long long id[2])
{
    hl_file_error e;
    if (hl_file_read_id(path, r->lim.max_file_bytes, out, len, &e, id) == HL_OK) {
        if (r->m)
            note(r, hl_model_add_input(r->m, path, what));
        return 1;
    }
    char lt[HL_LIMIT_TEXT];
    if (e.fail == HL_FILE_TOO_BIG && e.size)
        rd_err(r, HL_ERR_LIMIT, file, line,
               "%s '%s' is %llu bytes, more than the limit of %s (max_file_bytes); %s", what,
               path, e.size, lim_text(r, HL_LIMIT_FILE_SIZE, lt, sizeof lt),
               hl_limit_hint(HL_LIMIT_FILE_SIZE));
    else if (e.fail == HL_FILE_TOO_BIG)
        rd_err(r, HL_ERR_LIMIT, file, line,
               "%s '%s' is more than the limit of %s (max_file_bytes); %s", what, path,
               lim_text(r, HL_LIMIT_FILE_SIZE, lt, sizeof lt), hl_limit_hint(HL_LIMIT_FILE_SIZE));
    else if (e.fail == HL_FILE_NOMEM)
        rd_err(r, HL_ERR_NOMEM, file, line, "out of memory reading %s '%s'", what, path);
    else if (e.fail == HL_FILE_OPEN)
        rd_err(r, HL_ERR_IO, file, line, "cannot open %s '%s': %s", what, path,
               strerror(e.err));
    else if (e.fail == HL_FILE_NOT_REGULAR)
        rd_err(r, HL_ERR_IO, file, line, "cannot read %s '%s': not a regular file", what, path);
    else
        rd_err(r, HL_ERR_IO, file, line, "cannot read %s '%s': %s", what, path,
               strerror(e.err));
    return 0;
}

/* ---------------------------------------------------------------- attributes ---- */

typedef struct attr_def {
    const char *name;
    int required;
} attr_def;

#define MAX_ATTRS 8

/* Attribute values of one element, in the order of its attr_def table (NULL if absent). */
typedef struct attrs {
    char *v[MAX_ATTRS];
} attrs;

static void attrs_free(attrs *a)
{
    for (int i = 0; i < MAX_ATTRS; i++) {
        if (a->v[i])
            xmlFree(a->v[i]);
        a->v[i] = NULL;
    }
}

/* Fetch the attributes of el named in defs (NULL-name terminated); report unknown,
 * namespaced, missing or empty required ones. Returns 1 when every required attribute is
 * there (an unknown attribute is reported but does not stop the element from being built,
 * so that the checks that depend on it still run). */
static int get_attrs(const walk *w, const xmlNode *el, const attr_def *defs, attrs *out)
{
    memset(out, 0, sizeof *out);
    int ok = 1;
    const char *names[MAX_ATTRS + 1];
    size_t nd = 0;
    for (; defs[nd].name; nd++)
        names[nd] = defs[nd].name;
    names[nd] = NULL;
    for (const xmlAttr *a = el->properties; a; a = a->next) {
        const char *an = (const char *)a->name;
        size_t i = 0;
        while (i < nd && strcmp(an, defs[i].name) != 0)
            i++;
        if (a->ns || i == nd) {
            char allowed[256];
            const char *sug = a->ns ? NULL : closest(an, names);
            char hint[96] = "";
            if (sug)
                snprintf(hint, sizeof hint, "did you mean '%s'? ", sug);
            rd_err_var(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el), an,
                       "unknown attribute '%s%s%.60s' on <%s>; %sallowed: %s",
                       a->ns && a->ns->prefix ? (const char *)a->ns->prefix : "",
                       a->ns && a->ns->prefix ? ":" : "", an, nm(el), hint,
                       nd ? list_of(names, allowed, sizeof allowed) : "none");
            continue;
        }
        /* NULL from a value with text is out of memory; an empty value has no children */
        xmlChar *v = xmlNodeListGetString(el->doc, a->children, 1);
        if (!v && !a->children)
            v = xmlStrdup((const xmlChar *)"");
        if (!v) {
            rd_err(w->r, HL_ERR_NOMEM, w->file, nl_xml_line(el), "out of memory");
            ok = 0;
            continue;
        }
        out->v[i] = (char *)v;
    }
    for (size_t i = 0; i < nd; i++) {
        if (!defs[i].required)
            continue;
        if (!out->v[i]) {
            rd_err_var(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el), defs[i].name,
                       "<%s> needs a '%s' attribute", nm(el), defs[i].name);
            ok = 0;
        } else if (out->v[i][0] == '\0') {
            rd_err_var(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el), defs[i].name,
                       "attribute '%s' of <%s> is empty", defs[i].name, nm(el));
            ok = 0;
        }
    }
    return ok;
}

/* Whether a text or CDATA node holds only XML white space. */
static int blank(const xmlNode *n)
{
    for (const xmlChar *p = n->content; p && *p; p++)
        if (*p != ' ' && *p != '\t' && *p != '\n' && *p != '\r')
            return 0;
    return 1;
}

/* Report non-blank text directly inside el. Comments and processing instructions are
 * ignored. Returns 1 when n is not an element to look at (text, comment, ...). */
static int skip_non_element(const walk *w, const xmlNode *el, const xmlNode *n)
{
    if (n->type == XML_ELEMENT_NODE)
        return 0;
    if ((n->type == XML_TEXT_NODE || n->type == XML_CDATA_SECTION_NODE) && !blank(n)) {
        /* libxml2 stamps a text node with the line where the parser delivered it, its
         * last line; count back to the line of its first word. */
        const xmlChar *p = n->content;
        int total = 0, lead = 0;
        for (const xmlChar *q = p; *q; q++)
            total += *q == '\n';
        while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') {
            lead += *p == '\n';
            p++;
        }
        int line = nl_xml_line(n) ? nl_xml_line(n) - total + lead : nl_xml_line(el);
        if (line < nl_xml_line(el))
            line = nl_xml_line(el);
        char shown[40];
        size_t k = 0;
        while (k + 1 < sizeof shown && p[k] && p[k] != '\n' && p[k] != '\r') {
            shown[k] = (char)p[k];
            k++;
        }
        while (k > 0 && (shown[k - 1] == ' ' || shown[k - 1] == '\t'))
            k--;
        shown[k] = '\0';
        rd_err(w->r, HL_ERR_PARSE, w->file, line,
               "unexpected text '%s' in <%s>; values go in attributes", shown, nm(el));
    }
    return 1;
}

/* An element that takes no children: report any. */
static void no_children(const walk *w, const xmlNode *el)
{
    for (const xmlNode *n = el->children; n; n = n->next) {
        if (skip_non_element(w, el, n))
            continue;
        rd_err(w->r, HL_ERR_PARSE, w->file, nl_xml_line(n), "<%s> takes no child elements, found <%.60s>",
               nm(el), nm(n));
    }
}

/* Every element name of the format, for "did you mean". */
static const char *const all_elements[] = {"model",     "simulation", "parameters", "parameter",
                                           "plugin",    "component",  "param",      "start",
                                           "subsystem", "port",       "connect",    "log",
                                           "display",   NULL};

static int is_known_element(const char *name)
{
    for (size_t i = 0; all_elements[i]; i++)
        if (strcmp(all_elements[i], name) == 0)
            return 1;
    return 0;
}

/* An element not allowed in `parent`: unknown, or known but misplaced. */
static void bad_child(const walk *w, const xmlNode *parent, const xmlNode *n,
                      const char *const *allowed, const char *why)
{
    char list[256];
    const char *name = nm(n);
    if (n->ns) {
        rd_err(w->r, HL_ERR_PARSE, w->file, nl_xml_line(n),
               "unknown element <%s%s%.60s> in <%s>: netlist elements have no namespace",
               n->ns->prefix ? (const char *)n->ns->prefix : "", n->ns->prefix ? ":" : "",
               name, nm(parent));
    } else if (!is_known_element(name)) {
        const char *sug = closest(name, allowed);
        char hint[96] = "";
        if (sug)
            snprintf(hint, sizeof hint, "did you mean <%s>? ", sug);
        rd_err(w->r, HL_ERR_PARSE, w->file, nl_xml_line(n),
               "unknown element <%.60s> in <%s>; %sallowed here: %s", name, nm(parent), hint,
               list_of(allowed, list, sizeof list));
    } else {
        rd_err(w->r, HL_ERR_PARSE, w->file, nl_xml_line(n), "<%s> is not allowed in <%s>%s%s; allowed here: %s",
               name, nm(parent), why ? ": " : "", why ? why : "",
               list_of(allowed, list, sizeof list));
    }
}

/* ------------------------------------------------------------------- numbers ---- */

/* A plain number (layout coordinates): strtod in the C locale, whole string, finite. */
static int plain_number(const walk *w, const xmlNode *el, const char *attr, const char *text,
                        double *out)
{
    /* Overflow gives inf (refused); underflow gives a subnormal or 0, which is kept: the
     * writer may well have written the smallest subnormal. */
    char *end = NULL;
    double v = strtod_l(text, &end, w->r->c_locale);
    while (end && (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r'))
        end++;
    if (end == text || !end || *end != '\0' || !isfinite(v)) {
        rd_err_var(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el), attr,
                   "attribute '%s' of <%s> must be a number, got '%.60s'", attr, nm(el), text);
        return 0;
    }
    *out = v;
    return 1;
}

/* x and y together: 1 given, 0 neither, -1 wrong (reported). */
static int layout_xy(const walk *w, const xmlNode *el, const char *xs, const char *ys,
                     double *x, double *y)
{
    if (!xs && !ys)
        return 0;
    if (!xs || !ys) {
        rd_err_var(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el), xs ? "y" : "x",
                   "<%s> has '%s' without '%s'; give both layout coordinates or neither",
                   nm(el), xs ? "x" : "y", xs ? "y" : "x");
        return -1;
    }
    int okx = plain_number(w, el, "x", xs, x);
    int oky = plain_number(w, el, "y", ys, y);
    return okx && oky ? 1 : -1;
}

/* A time: number with optional unit, converted to s by the registry's unit system. */
static int time_value(const walk *w, const xmlNode *el, const char *attr, const char *text,
                      double *out)
{
    hl_where wh = where_of(w, el);
    wh.variable = attr;
    hl_status s = hl_registry_quantity(w->r->reg, text, "s", out, w->r->d, wh);
    if (s != HL_OK) {
        note(w->r, s);
        return 0;
    }
    if (!isfinite(*out)) {
        rd_err_var(w->r, HL_ERR_RANGE, w->file, nl_xml_line(el), attr,
                   "attribute '%s' of <%s> must be finite, got '%.60s'", attr, nm(el), text);
        return 0;
    }
    return 1;
}

static int whole_number(const walk *w, const xmlNode *el, const char *attr, const char *text,
                        long *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(text, &end, 10);
    while (end && (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r'))
        end++;
    if (end == text || !end || *end != '\0' || errno == ERANGE) {
        rd_err_var(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el), attr,
                   "attribute '%s' of <%s> must be a whole number, got '%.60s'", attr, nm(el),
                   text);
        return 0;
    }
    *out = v;
    return 1;
}

/* ------------------------------------------------------------------ elements ---- */

static void read_system(const walk *w, hl_def_system *s, const xmlNode *el, sys_kind kind,
                        hl_sim_settings *sim, hl_def_comp *item);

/* Count one component or subsystem item against max_components. */
static int count_item(const walk *w, const xmlNode *el)
{
    reader *r = w->r;
    if (r->items_reported)
        return 0;
    r->nitems++;
    if (r->nitems <= r->lim.max_components)
        return 1;
    if (!r->items_reported) {
        r->items_reported = 1;
        rd_err(r, HL_ERR_LIMIT, w->file, nl_xml_line(el),
               "the model has more than the limit of %zu components and subsystems "
               "(max_components); %s",
               r->lim.max_components, hl_limit_hint(HL_LIMIT_COMPONENTS));
    }
    return 0;
}

static const attr_def A_SIMULATION[] = {{"start", 0},   {"stop", 0},      {"step", 0},
                                        {"samples", 0}, {"log_start", 0}, {NULL, 0}};

/* <simulation>: into sim (which may be a scratch copy for a subsystem file). */
static void read_simulation(const walk *w, const xmlNode *el, hl_sim_settings *sim)
{
    attrs a;
    get_attrs(w, el, A_SIMULATION, &a);
    no_children(w, el);
    int ok_start = 1, ok_stop = 1, ok_step = 1;
    double v;
    long n;
    if (a.v[0]) {
        if ((ok_start = time_value(w, el, "start", a.v[0], &v)) != 0)
            sim->start = v;
    }
    if (a.v[1]) {
        if ((ok_stop = time_value(w, el, "stop", a.v[1], &v)) != 0)
            sim->stop = v;
    }
    if (a.v[2]) {
        if ((ok_step = time_value(w, el, "step", a.v[2], &v)) != 0)
            sim->step = v;
    }
    if (a.v[3] && whole_number(w, el, "samples", a.v[3], &n)) {
        if (n < 2)
            rd_err_var(w->r, HL_ERR_RANGE, w->file, nl_xml_line(el), "samples",
                       "samples must be at least 2 (the first and the last point), got %ld", n);
        else
            sim->samples = n;
    }
    int ok_log = 1;
    if (a.v[4]) {
        if ((ok_log = time_value(w, el, "log_start", a.v[4], &v)) != 0) {
            sim->log_start = v;
            sim->has_log_start = 1;
        }
    }
    if (ok_step && !(sim->step > 0.0))
        rd_err_var(w->r, HL_ERR_RANGE, w->file, nl_xml_line(el), "step",
                   "the time step must be positive, got %g s", sim->step);
    if (ok_start && ok_stop && !(sim->stop > sim->start))
        rd_err_var(w->r, HL_ERR_RANGE, w->file, nl_xml_line(el), "stop",
                   "stop (%g s) must be after start (%g s)", sim->stop, sim->start);
    if (ok_start && ok_stop && ok_log && sim->has_log_start &&
        !(sim->log_start >= sim->start && sim->log_start <= sim->stop))
        rd_err_var(w->r, HL_ERR_RANGE, w->file, nl_xml_line(el), "log_start",
                   "log_start (%g s) must lie between start (%g s) and stop (%g s)",
                   sim->log_start, sim->start, sim->stop);
    attrs_free(&a);
}

static const attr_def A_PARAMETER[] = {{"name", 1}, {"value", 1}, {NULL, 0}};

/* <parameters>: <parameter name value/> children. s NULL: check only. */
static void read_parameters(const walk *w, hl_def_system *s, const xmlNode *el)
{
    static const char *const allowed[] = {"parameter", NULL};
    attrs none;
    static const attr_def no_attrs[] = {{NULL, 0}};
    get_attrs(w, el, no_attrs, &none);
    for (const xmlNode *n = el->children; n; n = n->next) {
        if (skip_non_element(w, el, n))
            continue;
        if (n->ns || strcmp(nm(n), "parameter") != 0) {
            bad_child(w, el, n, allowed, NULL);
            continue;
        }
        attrs a;
        int ok = get_attrs(w, n, A_PARAMETER, &a);
        no_children(w, n);
        if (ok && s)
            note(w->r, hl_def_add_param(w->r->m, s, a.v[0], a.v[1], where_of(w, n)));
        attrs_free(&a);
    }
}

static const attr_def A_PARAM[] = {{"name", 1}, {"value", 1}, {NULL, 0}};
static const attr_def A_START[] = {{"port", 1}, {"var", 1}, {"value", 1}, {NULL, 0}};

/* A <param> child of a component or subsystem item. c NULL: check only. */
static void read_param(const walk *w, hl_def_comp *c, const xmlNode *n)
{
    attrs a;
    int ok = get_attrs(w, n, A_PARAM, &a);
    no_children(w, n);
    if (ok && c) {
        /* hl_def_set_param replaces a value set twice; in a file that is a slip. */
        const hl_def_param *prev = NULL;
        for (size_t i = 0; i < c->nparams && !prev; i++)
            if (strcmp(c->params[i].name, a.v[0]) == 0)
                prev = &c->params[i];
        if (prev) {
            hl_where wh = where_of(w, n);
            wh.component = c->name;
            wh.variable = a.v[0];
            note(w->r, hl_diag_error(w->r->d, HL_ERR_DUPLICATE, wh,
                                     "parameter '%.60s' of '%.60s' is set twice (first at line "
                                     "%d)",
                                     a.v[0], c->name, prev->loc.line));
        } else {
            note(w->r, hl_def_set_param(w->r->m, c, a.v[0], a.v[1], where_of(w, n)));
        }
    }
    attrs_free(&a);
}

static const attr_def A_COMPONENT[] = {
    {"type", 1}, {"name", 1}, {"x", 0}, {"y", 0}, {"rotate", 0}, {"flip", 0}, {NULL, 0}};

/* rotate= and flip= of an item (either may be NULL): set on c when both are right. */
static void read_orient(const walk *w, const xmlNode *el, const char *rot, const char *flip,
                        hl_def_comp *c)
{
    int r = 0, f = 0, ok = 1;
    if (rot) {
        if (!strcmp(rot, "0") || !strcmp(rot, "90") || !strcmp(rot, "180") ||
            !strcmp(rot, "270")) {
            r = atoi(rot);
        } else {
            rd_err_var(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el), "rotate",
                       "attribute 'rotate' of <%s> is 0, 90, 180 or 270 (degrees clockwise), "
                       "got '%.60s'", nm(el), rot);
            ok = 0;
        }
    }
    if (flip) {
        if (!strcmp(flip, "h") || !strcmp(flip, "v")) {
            f = flip[0];
        } else {
            rd_err_var(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el), "flip",
                       "attribute 'flip' of <%s> is 'h' (mirrored left-right) or 'v' "
                       "(top-bottom), got '%.60s'", nm(el), flip);
            ok = 0;
        }
    }
    if (ok && c)
        (void)hl_def_set_orient(c, r, f);
}

static void read_component(const walk *w, hl_def_system *s, const xmlNode *el)
{
    static const char *const allowed[] = {"param", "start", NULL};
    reader *r = w->r;
    attrs a;
    int ok = get_attrs(w, el, A_COMPONENT, &a);
    double x = 0.0, y = 0.0;
    int xy = layout_xy(w, el, a.v[2], a.v[3], &x, &y);
    hl_def_comp *c = NULL;
    /* hl_def_add_component checks the type (with a "did you mean" from
     * hl_registry_suggest) and the name's uniqueness. */
    if (ok && s && count_item(w, el)) {
        hl_status st = hl_def_add_component(r->m, s, a.v[0], a.v[1], where_of(w, el), &c);
        if (st != HL_OK) {
            note(r, st);
            c = NULL;
        }
    }
    if (c && xy == 1)
        hl_def_set_xy(c, x, y);
    read_orient(w, el, a.v[4], a.v[5], c);
    for (const xmlNode *n = el->children; n; n = n->next) {
        if (skip_non_element(w, el, n))
            continue;
        if (!n->ns && strcmp(nm(n), "param") == 0) {
            read_param(w, c, n);
        } else if (!n->ns && strcmp(nm(n), "start") == 0) {
            attrs sa;
            int sok = get_attrs(w, n, A_START, &sa);
            no_children(w, n);
            const hl_def_start *prev = NULL;
            for (size_t i = 0; sok && c && i < c->nstarts && !prev; i++)
                if (strcmp(c->starts[i].port, sa.v[0]) == 0 &&
                    strcmp(c->starts[i].var, sa.v[1]) == 0)
                    prev = &c->starts[i];
            if (prev) {
                hl_where wh = where_of(w, n);
                wh.component = c->name;
                wh.variable = sa.v[1];
                note(r, hl_diag_error(r->d, HL_ERR_DUPLICATE, wh,
                                      "start value %.60s.%.60s of '%.60s' is set twice (first "
                                      "at line %d)",
                                      sa.v[0], sa.v[1], c->name, prev->loc.line));
            } else if (sok && c) {
                note(r, hl_def_set_start(r->m, c, sa.v[0], sa.v[1], sa.v[2], where_of(w, n)));
            }
            attrs_free(&sa);
        } else {
            bad_child(w, el, n, allowed, NULL);
        }
    }
    attrs_free(&a);
}

/* The chain "a.xml -> b.xml -> a.xml" from the frame that matches to `again`. */
static void report_cycle(const walk *w, const xmlNode *el, const file_frame *match,
                         const char *again)
{
    const file_frame *stack[256];
    size_t n = 0;
    for (const file_frame *f = w->frame; f && n < 256; f = f->parent) {
        stack[n++] = f;
        if (f == match)
            break;
    }
    size_t len = strlen(again) + 1;
    for (size_t i = 0; i < n; i++)
        len += strlen(stack[i]->path) + 4;
    char *chain = hl_malloc(len);
    if (chain) {
        chain[0] = '\0';
        for (size_t i = n; i-- > 0;) {
            strcat(chain, stack[i]->path);
            strcat(chain, " -> ");
        }
        strcat(chain, again);
    }
    rd_err(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el),
           "subsystem file '%s' includes itself: %s", again, chain ? chain : again);
    free(chain);
}

static const attr_def A_MODEL[] = {{"name", 0}, {"version", 0}, {NULL, 0}};

/* Check <model>'s version; 1 when acceptable. */
static int check_version(const walk *w, const xmlNode *el, const char *version)
{
    if (!version || strcmp(version, "1") == 0)
        return 1;
    rd_err_var(w->r, HL_ERR_PARSE, w->file, nl_xml_line(el), "version",
               "unsupported netlist version '%.20s': this hoplite reads version 1", version);
    return 0;
}

/* Mark s and the systems inside it as unchanged since read (hl_def_system.edited). */
static void clear_edited(hl_def_system *s)
{
    s->edited = 0;
    for (size_t i = 0; i < s->ncomps; i++)
        if (s->comps[i]->sub)
            clear_edited(s->comps[i]->sub);
}

/* ------------------------------------------------------- counting subsystem files ---- */

/* The most components and subsystem items a model may have, plus one: what a count stops
 * at (it only has to tell "over the limit"). */
static size_t count_cap(const reader *r)
{
    return r->lim.max_components < SIZE_MAX ? r->lim.max_components + 1 : SIZE_MAX;
}

static size_t file_expansion(reader *r, const char *path, int depth);

/* Components and subsystem items inside the system element el of a file at base, as the
 * reading would make them: each <component> and <subsystem> one, a subsystem's file or
 * inline body what it holds. At most count_cap(). */
static size_t element_expansion(reader *r, const char *base, const xmlNode *el, int depth)
{
    size_t n = 0, cap = count_cap(r);
    for (const xmlNode *c = el->children; c && n < cap; c = c->next) {
        if (c->type != XML_ELEMENT_NODE || c->ns)
            continue;
        if (strcmp(nm(c), "component") == 0) {
            n = nl_count_add(n, 1, cap);
        } else if (strcmp(nm(c), "subsystem") == 0) {
            n = nl_count_add(n, 1, cap);
            xmlChar *file = xmlGetNoNsProp(c, (const xmlChar *)"file");
            if (!file) {
                n = nl_count_add(n, element_expansion(r, base, c, depth), cap);
                continue;
            }
            char *path = file[0] ? nl_path_resolve(base, (const char *)file) : NULL;
            xmlFree(file);
            if (path && !outside(r, path)) /* refused by the reading proper */
                n = nl_count_add(n, file_expansion(r, path, depth + 1), cap);
            free(path);
        }
    }
    return n;
}

typedef struct count_ctx {
    reader *r;
    int depth;
} count_ctx;

/* nl_count_file's count: read the file quietly and count its <model>. */
static size_t count_file(void *ctx, const char *path)
{
    const count_ctx *c = ctx;
    char *buf = NULL;
    size_t len = 0, n = 0;
    if (!load_file(c->r, path, path, 0, "subsystem file", &buf, &len, NULL))
        return 0;
    xmlDocPtr doc = parse_doc(c->r, buf, len, path);
    free(buf);
    const xmlNode *root = doc ? xmlDocGetRootElement(doc) : NULL;
    if (root && !root->ns && strcmp(nm(root), "model") == 0)
        n = element_expansion(c->r, path, root, c->depth);
    if (doc)
        xmlFreeDoc(doc);
    return n;
}

/* Components and subsystem items one instance of the subsystem file `path` (depth levels
 * below the model) expands to, its own subsystem files included; each file is read and
 * counted once (r->counts), so a file named 2^30 times over costs one reading. A file that
 * cannot be read, or that leads back to itself, counts 0 here: the reading proper reports
 * it. At most count_cap(). */
static size_t file_expansion(reader *r, const char *path, int depth)
{
    if (depth > r->lim.max_subsystem_depth)
        return 0;
    count_ctx c = {r, depth};
    r->quiet++;
    size_t n = nl_count_file(&r->counts, path, count_file, &c);
    r->quiet--;
    return n;
}

/* Read the file of a <subsystem file="..."> into item->sub. */
static void read_subsystem_file(const walk *w, hl_def_comp *item, const char *file_ref,
                                const xmlNode *el)
{
    reader *r = w->r;
    char *path = nl_path_resolve(w->base, file_ref);
    if (!path) {
        rd_err(r, HL_ERR_NOMEM, w->file, nl_xml_line(el), "out of memory");
        return;
    }
    if (w->frame->depth + 1 > r->lim.max_subsystem_depth) {
        rd_err(r, HL_ERR_LIMIT, w->file, nl_xml_line(el),
               "subsystem files are nested deeper than the limit of %d (max_subsystem_depth) "
               "at '%s'; %s",
               r->lim.max_subsystem_depth, path, hl_limit_hint(HL_LIMIT_SUBSYSTEM_DEPTH));
        free(path);
        return;
    }
    if (outside(r, path)) {
        rd_err(r, HL_ERR_DENIED, w->file, nl_xml_line(el),
               "subsystem file '%s' is outside the model's folder tree '%s': a model reads "
               "files only within its own folder unless paths are allowed (--allow-paths, "
               "docs/robustness.md \"Trust\")",
               file_ref, r->root);
        free(path);
        return;
    }
    struct stat st;
    if (stat(path, &st) != 0) {
        int e = errno;
        if (strcmp(path, file_ref) == 0)
            rd_err(r, HL_ERR_IO, w->file, nl_xml_line(el), "cannot read subsystem file '%s': %s",
                   file_ref, strerror(e));
        else
            rd_err(r, HL_ERR_IO, w->file, nl_xml_line(el),
                   "cannot read subsystem file '%s' (looked for '%s'): %s", file_ref, path,
                   strerror(e));
        free(path);
        return;
    }
    for (const file_frame *f = w->frame; f; f = f->parent) {
        if (f->has_id && f->dev == st.st_dev && f->ino == st.st_ino) {
            report_cycle(w, el, f, path);
            free(path);
            return;
        }
    }
    /* the instances this file would add, counted before one is made */
    size_t more = file_expansion(r, path, w->frame->depth + 1);
    if (more > r->lim.max_components || r->nitems > r->lim.max_components - more) {
        if (more >= count_cap(r))
            rd_err(r, HL_ERR_LIMIT, w->file, nl_xml_line(el),
                   "subsystem file '%s' expands to more than the limit of %zu components "
                   "and subsystems (max_components); %s",
                   path, r->lim.max_components, hl_limit_hint(HL_LIMIT_COMPONENTS));
        else
            rd_err(r, HL_ERR_LIMIT, w->file, nl_xml_line(el),
                   "subsystem file '%s' expands to %zu components and subsystems, which with "
                   "the %zu before it are more than the limit of %zu (max_components); %s",
                   path, more, r->nitems, r->lim.max_components,
                   hl_limit_hint(HL_LIMIT_COMPONENTS));
        r->items_reported = 1;
        free(path);
        return;
    }
    char *buf = NULL;
    size_t len = 0;
    unsigned long long id[2];
    if (!load_file(r, path, w->file, nl_xml_line(el), "subsystem file", &buf, &len, id)) {
        free(path);
        return;
    }
    xmlDocPtr doc = parse_doc(r, buf, len, path);
    free(buf);
    if (!doc) {
        free(path);
        return;
    }
    free(item->sub->source);
    item->sub->source = hl_strdup(path);
    if (!item->sub->source)
        rd_err(r, HL_ERR_NOMEM, w->file, nl_xml_line(el), "out of memory");
    file_frame frame = {path, 1, (dev_t)id[0], (ino_t)id[1], w->frame->depth + 1, w->frame};
    walk sub = {r, path, path, &frame};
    const xmlNode *root = xmlDocGetRootElement(doc);
    if (!root || root->ns || strcmp(nm(root), "model") != 0) {
        rd_err(r, HL_ERR_PARSE, path, root ? nl_xml_line(root) : 1,
               "a subsystem file has a <model> root element, found <%.60s>",
               root ? nm(root) : "nothing");
    } else {
        attrs a;
        get_attrs(&sub, root, A_MODEL, &a);
        check_version(&sub, root, a.v[1]);
        if (a.v[0] && a.v[0][0] == '\0')
            rd_err_var(r, HL_ERR_PARSE, path, nl_xml_line(root), "name",
                       "attribute 'name' of <model> is empty");
        attrs_free(&a);
        read_system(&sub, item->sub, root, SYS_FILE, NULL, NULL);
    }
    /* the content is as the file has it: only later changes make the writer inline it */
    clear_edited(item->sub);
    xmlFreeDoc(doc);
    free(path);
}

static const attr_def A_SUBSYSTEM[] = {{"name", 1},   {"file", 0}, {"x", 0},
                                       {"y", 0},      {"step", 0}, {"rotate", 0},
                                       {"flip", 0},   {NULL, 0}};

static void read_subsystem(const walk *w, hl_def_system *s, const xmlNode *el)
{
    reader *r = w->r;
    attrs a;
    int ok = get_attrs(w, el, A_SUBSYSTEM, &a);
    const char *file_ref = a.v[1];
    if (file_ref && file_ref[0] == '\0') {
        rd_err_var(r, HL_ERR_PARSE, w->file, nl_xml_line(el), "file",
                   "attribute 'file' of <subsystem> is empty; leave it out for an inline "
                   "subsystem");
        ok = 0;
    }
    double x = 0.0, y = 0.0, step = 0.0;
    int xy = layout_xy(w, el, a.v[2], a.v[3], &x, &y);
    if (a.v[4] && time_value(w, el, "step", a.v[4], &step) && !(step > 0.0)) {
        rd_err_var(r, HL_ERR_RANGE, w->file, nl_xml_line(el), "step",
                   "the subsystem's time step must be positive, got %g s", step);
        step = 0.0;
    }
    hl_def_comp *item = NULL;
    if (ok && s && count_item(w, el)) {
        hl_status st = hl_def_add_subsystem(r->m, s, a.v[0], file_ref, where_of(w, el), &item);
        if (st != HL_OK || !item || !item->sub) {
            note(r, st != HL_OK ? st : HL_ERR_INTERNAL);
            item = NULL;
        }
    }
    if (item) {
        if (xy == 1)
            hl_def_set_xy(item, x, y);
        item->sub->step = step;
    }
    read_orient(w, el, a.v[5], a.v[6], item);
    if (file_ref) {
        static const char *const allowed[] = {"param", NULL};
        for (const xmlNode *n = el->children; n; n = n->next) {
            if (skip_non_element(w, el, n))
                continue;
            if (!n->ns && strcmp(nm(n), "param") == 0)
                read_param(w, item, n);
            else
                bad_child(w, el, n, allowed,
                          "a subsystem read from a file takes only <param> overrides");
        }
        if (item && ok)
            read_subsystem_file(w, item, file_ref, el);
    } else {
        if (item && w->base) {
            free(item->sub->source);
            item->sub->source = hl_strdup(w->base);
            if (!item->sub->source)
                rd_err(w->r, HL_ERR_NOMEM, w->file, nl_xml_line(el), "out of memory");
        }
        read_system(w, item ? item->sub : NULL, el, SYS_INLINE, NULL, item);
    }
    attrs_free(&a);
}

static const attr_def A_PORT[] = {{"name", 1}, {"x", 0}, {"y", 0}, {NULL, 0}};
static const attr_def A_CONNECT[] = {{"from", 1}, {"to", 1}, {NULL, 0}};
static const attr_def A_LOG[] = {{"var", 1}, {"unit", 0}, {NULL, 0}};
static const attr_def A_DISPLAY[] = {{"var", 1}, {"unit", 1}, {NULL, 0}};
static const attr_def A_PLUGIN[] = {{"path", 1}, {NULL, 0}};

static void read_port(const walk *w, hl_def_system *s, const xmlNode *el)
{
    attrs a;
    int ok = get_attrs(w, el, A_PORT, &a);
    no_children(w, el);
    double x = 0.0, y = 0.0;
    int xy = layout_xy(w, el, a.v[1], a.v[2], &x, &y);
    if (ok && s) {
        hl_def_port *p = NULL;
        hl_status st = hl_def_add_port(w->r->m, s, a.v[0], where_of(w, el), &p);
        note(w->r, st);
        if (st == HL_OK && p && xy == 1) {
            p->has_xy = 1;
            p->x = x;
            p->y = y;
        }
    }
    attrs_free(&a);
}

/* Whether a plug-in of path's file name is in the registry (loaded by --plugin, say: it
 * stands in for the netlist's, as hl_plugin_load does). */
static int plugin_present(const hl_registry *reg, const char *path)
{
    const char *name = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    for (size_t i = 0; i < hl_registry_nplugins(reg); i++) {
        const char *have = hl_registry_plugin_path(reg, i);
        const char *hn = strrchr(have, '/') ? strrchr(have, '/') + 1 : have;
        if (strcmp(hn, name) == 0)
            return 1;
    }
    return 0;
}

/* Whether the trust lets the netlist load the plug-in at path (hl_trust). */
static int plugin_trusted(const reader *r, const char *path)
{
    const hl_trust *t = r->lim.trust;
    return !t || t->allow_plugins || plugin_present(r->reg, path) ||
           (r->plugin_dir && hl_path_inside(r->plugin_dir, path));
}

/* <plugin path>: resolved against the naming file's folder; a plug-in named twice (by the
 * model and a subsystem file, say) is listed once. A plug-in runs native code when it is
 * loaded, so one the trust does not allow is refused at its element (HL_ERR_DENIED), read
 * or not, before anything of it is opened. */
static void read_plugin(const walk *w, const xmlNode *el, int apply)
{
    reader *r = w->r;
    attrs a;
    int ok = get_attrs(w, el, A_PLUGIN, &a);
    no_children(w, el);
    if (ok && apply) {
        char searched[1024];
        char *written = nl_path_resolve(w->base, a.v[0]);
        char *path = written ? nl_plugin_find(written, w->base, searched, sizeof searched) : NULL;
        /* Said when the plug-in is loaded (r->load): a job's later loads of the same
         * model, which reuse the loaded plug-ins, do not repeat it. */
        if (written && path && strcmp(path, written) != 0 && r->load)
            hl_diag_add(r->d, HL_OK, HL_LEVEL_INFO, where_of(w, el),
                        "plug-in '%s' not there; using '%s' (the plug-in search path)", written,
                        path);
        else if (path && searched[0] && r->load)
            hl_diag_add(r->d, HL_OK, HL_LEVEL_INFO, where_of(w, el),
                        "plug-in '%s' not found there nor in: %s (docs/plugins.md)", written,
                        searched);
        free(written);
        if (!path) {
            rd_err(r, HL_ERR_NOMEM, w->file, nl_xml_line(el), "out of memory");
        } else {
            int dup = 0;
            for (size_t i = 0; i < hl_model_nplugins(r->m) && !dup; i++)
                dup = strcmp(hl_model_plugin(r->m, i)->path, path) == 0;
            if (!dup && r->load && !plugin_trusted(r, path)) {
                rd_err(r, HL_ERR_DENIED, w->file, nl_xml_line(el),
                       "plug-in '%s' named by the netlist is not loaded: a plug-in runs native "
                       "code, and one a netlist names loads only with --allow-plugins, from "
                       "the plug-in folder (--plugin-dir), or when given as --plugin %s",
                       a.v[0], path);
                dup = 1;
            }
            if (!dup)
                note(r, hl_def_add_plugin(r->m, path, where_of(w, el)));
            if (!dup)
                note(r, hl_model_add_input(r->m, path, "plug-in"));
            if (!dup && r->load)
                note(r, hl_plugin_load(r->load, path, where_of(w, el), r->d));
            free(path);
        }
    }
    attrs_free(&a);
}

/* The children of a system element: <model> (root or subsystem file) or inline
 * <subsystem>. s NULL: check only (the item could not be made). sim: the model's settings
 * for SYS_ROOT, NULL otherwise. item: the inline subsystem's item, which takes the <param>
 * overrides (NULL otherwise). */
static void read_system(const walk *w, hl_def_system *s, const xmlNode *el, sys_kind kind,
                        hl_sim_settings *sim, hl_def_comp *item)
{
    static const char *const model_allowed[] = {"simulation", "parameters", "plugin",
                                                "port",       "component",  "subsystem",
                                                "connect",    "log",        "display",
                                                NULL};
    static const char *const inline_allowed[] = {"parameters", "param",   "port", "component",
                                                 "subsystem",  "connect", NULL};
    const char *const *allowed = kind == SYS_INLINE ? inline_allowed : model_allowed;
    reader *r = w->r;
    int nsim = 0;
    hl_sim_settings scratch;
    if (sim)
        scratch = *sim;
    else
        scratch = (hl_sim_settings){0.0, 1.0, 1e-3, 1024, 0.0, 0};
    /* A file's <plugin> elements first, wherever they stand: the types they register must
     * be known before any <component> of the file names them. */
    if (kind != SYS_INLINE)
        for (const xmlNode *n = el->children; n; n = n->next)
            if (n->type == XML_ELEMENT_NODE && !n->ns && strcmp(nm(n), "plugin") == 0)
                read_plugin(w, n, s != NULL);
    for (const xmlNode *n = el->children; n; n = n->next) {
        if (r->nerrors >= MAX_PROBLEMS) {
            if (!r->stopped) {
                r->stopped = 1;
                hl_diag_error(r->d, r->first, hl_where_file(w->file, nl_xml_line(n)),
                              "stopped reading after %d problems", MAX_PROBLEMS);
            }
            return;
        }
        if (skip_non_element(w, el, n))
            continue;
        const char *name = nm(n);
        if (n->ns) {
            bad_child(w, el, n, allowed, NULL);
        } else if (strcmp(name, "component") == 0) {
            read_component(w, s, n);
        } else if (strcmp(name, "subsystem") == 0) {
            read_subsystem(w, s, n);
        } else if (strcmp(name, "parameters") == 0) {
            read_parameters(w, s, n);
        } else if (kind == SYS_INLINE && strcmp(name, "param") == 0) {
            /* an override of one of the subsystem's parameters, as on a file subsystem */
            read_param(w, s ? item : NULL, n);
        } else if (strcmp(name, "port") == 0) {
            read_port(w, s, n);
        } else if (strcmp(name, "connect") == 0) {
            attrs a;
            int ok = get_attrs(w, n, A_CONNECT, &a);
            no_children(w, n);
            if (ok && s)
                note(r, hl_def_add_connect(r->m, s, a.v[0], a.v[1], where_of(w, n)));
            attrs_free(&a);
        } else if (kind != SYS_INLINE && strcmp(name, "simulation") == 0) {
            if (++nsim > 1)
                rd_err(r, HL_ERR_DUPLICATE, w->file, nl_xml_line(n),
                       "a second <simulation> element; a model has at most one");
            /* A subsystem file's settings are checked but not used (docs/netlist.md). */
            read_simulation(w, n, (kind == SYS_ROOT && s && sim) ? sim : &scratch);
        } else if (kind != SYS_INLINE && strcmp(name, "log") == 0) {
            attrs a;
            int ok = get_attrs(w, n, A_LOG, &a);
            no_children(w, n);
            /* A subsystem file's log requests are ignored: the model decides what to log.
             * unit="...": a display unit for this variable, as <display> gives. */
            if (ok && kind == SYS_ROOT && s) {
                note(r, hl_def_add_log(r->m, a.v[0], where_of(w, n)));
                if (a.v[1])
                    note(r, hl_def_add_display(r->m, a.v[0], a.v[1], where_of(w, n)));
            }
            attrs_free(&a);
        } else if (kind != SYS_INLINE && strcmp(name, "display") == 0) {
            attrs a;
            int ok = get_attrs(w, n, A_DISPLAY, &a);
            no_children(w, n);
            /* like <log>: the top model decides how its variables are shown */
            if (ok && kind == SYS_ROOT && s)
                note(r, hl_def_add_display(r->m, a.v[0], a.v[1], where_of(w, n)));
            attrs_free(&a);
        } else if (kind != SYS_INLINE && strcmp(name, "plugin") == 0) {
            continue; /* read before the loop */
        } else {
            const char *why = NULL;
            if (kind == SYS_INLINE && (strcmp(name, "simulation") == 0 ||
                                       strcmp(name, "log") == 0 || strcmp(name, "plugin") == 0 ||
                                       strcmp(name, "display") == 0))
                why = "it belongs to the top <model> (or a subsystem file's <model>)";
            else if (strcmp(name, "param") == 0)
                why = "<param> sets a value on a <component> or a <subsystem>; model "
                      "parameters go in <parameters>";
            bad_child(w, el, n, allowed, why);
        }
    }
}

/* ------------------------------------------------------------------- entry points ---- */

static hl_status read_root(reader *r, const char *buf, size_t len, const char *file,
                           const char *base, const file_frame *frame, hl_model **out)
{
    xmlDocPtr doc = parse_doc(r, buf, len, file);
    if (!doc)
        return r->first != HL_OK ? r->first : HL_ERR_PARSE;
    walk w = {r, file, base, frame};
    const xmlNode *root = xmlDocGetRootElement(doc);
    if (!root || root->ns || strcmp(nm(root), "model") != 0) {
        rd_err(r, HL_ERR_PARSE, file, root ? nl_xml_line(root) : 1,
               "the root element of a netlist is <model>, found <%.60s>",
               root ? nm(root) : "nothing");
        xmlFreeDoc(doc);
        return r->first;
    }
    attrs a;
    get_attrs(&w, root, A_MODEL, &a);
    check_version(&w, root, a.v[1]);
    char *stem = NULL;
    const char *name = a.v[0];
    if (name && name[0] == '\0') {
        rd_err_var(r, HL_ERR_PARSE, file, nl_xml_line(root), "name",
                   "attribute 'name' of <model> is empty; leave it out to use the file name");
        name = NULL;
    }
    if (!name) {
        stem = nl_path_stem(file);
        name = stem && stem[0] ? stem : "model";
    }
    r->m = hl_model_create(r->reg, name, r->d);
    free(stem);
    attrs_free(&a);
    if (!r->m) {
        rd_err(r, HL_ERR_NOMEM, file, nl_xml_line(root), "cannot create the model");
        xmlFreeDoc(doc);
        return r->first;
    }
    hl_def_system *rs = hl_model_root(r->m);
    if (r->root && hl_model_confine(r->m, r->root) != HL_OK)
        rd_err(r, HL_ERR_NOMEM, file, 0, "out of memory");
    if (base) {
        hl_model_set_source(r->m, base);
        if (rs && !rs->source)
            rs->source = hl_strdup(base);
        if (!hl_model_source(r->m) || !rs || !rs->source)
            rd_err(r, HL_ERR_NOMEM, base, 0, "out of memory");
    }
    read_system(&w, rs, root, SYS_ROOT, hl_model_settings(r->m), NULL);
    xmlFreeDoc(doc);
    if (r->nerrors > 0) {
        hl_model_destroy(r->m);
        r->m = NULL;
        return r->first;
    }
    *out = r->m;
    return HL_OK;
}

/* The trust of the limits (hl_trust): the folder tree of `file` (the model file; NULL:
 * the current directory) when paths are confined, the plug-in folder resolved. 0 when a
 * folder cannot be resolved, after saying so. */
static int reader_trust(reader *r, const char *file, const char *shown)
{
    const hl_trust *t = r->lim.trust;
    if (!t)
        return 1;
    if (!t->allow_paths) {
        r->root = hl_path_real_folder(file);
        if (!r->root) {
            rd_err(r, errno == ENOMEM ? HL_ERR_NOMEM : HL_ERR_IO, shown, 0,
                   "cannot resolve the folder of '%s': %s", shown, strerror(errno));
            return 0;
        }
    }
    if (t->plugin_dir && t->plugin_dir[0]) {
        /* the folder of "DIR/x" is DIR itself, resolved */
        size_t n = strlen(t->plugin_dir);
        char *probe = hl_malloc(n + 3);
        if (probe) {
            memcpy(probe, t->plugin_dir, n);
            memcpy(probe + n, "/x", 3);
            r->plugin_dir = hl_path_real_folder(probe);
            free(probe);
        }
    }
    return 1;
}

static int reader_init(reader *r, const hl_registry *reg, const hl_netlist_limits *limits,
                       hl_diag *d)
{
    memset(r, 0, sizeof *r);
    r->reg = reg;
    r->d = d;
    r->lim = nl_effective_limits(limits);
    r->first = HL_OK;
    r->c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    return r->c_locale != (locale_t)0;
}

static void reader_done(reader *r)
{
    free(r->root);
    free(r->plugin_dir);
    if (r->c_locale)
        freelocale(r->c_locale);
    nl_count_free(&r->counts);
}

/* Read the model file `path` with an initialised reader. */
static hl_status read_file_root(reader *r, const char *path, hl_model **out)
{
    char *buf = NULL;
    size_t len = 0;
    unsigned long long id[2];
    if (!load_file(r, path, path, 0, "netlist", &buf, &len, id))
        return r->first;
    file_frame frame = {path, 1, (dev_t)id[0], (ino_t)id[1], 0, NULL};
    hl_status s = read_root(r, buf, len, path, path, &frame, out);
    free(buf);
    if (s == HL_OK && (s = hl_model_add_input(*out, path, "netlist")) != HL_OK) {
        hl_model_destroy(*out);
        *out = NULL;
    }
    return s;
}

/* hl_netlist_read and hl_netlist_read_with_plugins (load: the registry to load the
 * netlist's plug-ins into, or NULL); fn names the entry point in usage messages. */
static hl_status read_path(const hl_registry *reg, hl_registry *load, const char *path,
                           const hl_netlist_limits *limits, hl_diag *d, hl_model **out,
                           const char *fn)
{
    if (out)
        *out = NULL;
    if (!reg || !path || !out)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                             "%s needs a registry, a path and an output pointer", fn);
    reader r;
    if (!reader_init(&r, reg, limits, d))
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0),
                             "cannot create a C numeric locale");
    r.load = load;
    hl_status s = reader_trust(&r, path, path) ? read_file_root(&r, path, out) : r.first;
    reader_done(&r);
    return s;
}

hl_status hl_netlist_read(const hl_registry *reg, const char *path,
                          const hl_netlist_limits *limits, hl_diag *d, hl_model **out)
{
    return read_path(reg, NULL, path, limits, d, out, "hl_netlist_read");
}

hl_status hl_netlist_read_with_plugins(hl_registry *reg, const char *path,
                                       const hl_netlist_limits *limits, hl_diag *d,
                                       hl_model **out)
{
    return read_path(reg, reg, path, limits, d, out, "hl_netlist_read_with_plugins");
}

hl_status hl_netlist_read_memory(const hl_registry *reg, const char *buf, size_t len,
                                 const char *name, const hl_netlist_limits *limits, hl_diag *d,
                                 hl_model **out)
{
    if (out)
        *out = NULL;
    if (!reg || (!buf && len > 0) || !out)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                             "hl_netlist_read_memory needs a registry, a buffer and an output "
                             "pointer");
    if (!name)
        name = "<memory>";
    reader r;
    if (!reader_init(&r, reg, limits, d))
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(name, 0),
                             "cannot create a C numeric locale");
    file_frame frame = {name, 0, 0, 0, 0, NULL};
    hl_status s = reader_trust(&r, NULL, name)
                      ? read_root(&r, buf ? buf : "", len, name, NULL, &frame, out)
                      : r.first;
    reader_done(&r);
    return s;
}

hl_status nl_read_memory_as(const hl_registry *reg, const char *buf, size_t len,
                            const char *path, const hl_netlist_limits *limits, hl_diag *d,
                            hl_model **out)
{
    *out = NULL;
    reader r;
    if (!reader_init(&r, reg, limits, d))
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0),
                             "cannot create a C numeric locale");
    file_frame frame = {path, 0, 0, 0, 0, NULL};
    hl_status s = reader_trust(&r, path, path)
                      ? read_root(&r, buf, len, path, path, &frame, out)
                      : r.first;
    reader_done(&r);
    return s;
}
