/* hoplite netlist — the Hopsan model (.hmf) importer (netlist/hmf.h, docs/import.md).
 *
 * What is read, following HopsanCore's own loader (HopsanCore CoreUtilities/HmfLoader.cc):
 *   - <hopsanmodelfile><system>: the top-level system. Its <simulationtime start stop
 *     timestep> and <simulationlogsettings numsamples starttime> (very old models: the
 *     `logsamples` attribute of <system>) are the model's settings.
 *   - in every system, in Hopsan's order: <parameters> (system parameters; values may be
 *     expressions over the parameters of this system and the systems around it), then
 *     <objects> (<component>, <system> embedded or with `external_path`, <systemport>),
 *     then <connections>, then <aliases>.
 *   - a component's <parameter name value>: "X#Value" is the value of parameter or input
 *     port X, "P#Var" a start value of power port P, a plain "X" a constant (Hopsan also
 *     reads a plain X as X#Value when the type has no constant X). Old files write "::"
 *     for "#"; Hopsan renames those the same way.
 * Ignored: <hopsangui> (but its <pose>: the x/y layout hint), <textboxwidget> and
 * <boxwidget> (GUI only), <info>, <requirements>, the <ports> list of a component (it
 * repeats the type's ports), start values of read-only (sensor) ports, and start values
 * of Temperature, HeatFlow and of the TLM internals (WaveVariable, CharImpedance,
 * EquivalentMass): Hopsan 2.x ignores those
 * with a "Failed to set parameter" warning, and the reference results were made that way.
 * Everything else unknown is an error with the file and line.
 */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/SAX2.h>
#include <libxml/tree.h>
#include <hoplite/alloc.h>
#include <hoplite/files.h>

#include <hoplite/hmf.h>

#include "expand.h"
#include "paths.h"
#include "xml_safe.h"

/* The size of one file and the nesting of external subsystem files are the netlist
 * reader's limits (hl_netlist_limits: max_file_bytes, max_subsystem_depth); the stack of
 * files being read holds the model and up to the largest settable depth. */
#define HMF_STACK (HL_LIMIT_SUBSYSTEM_DEPTH_MAX + 1)
/* Problems listed per import before the rest are only counted. */
#define HMF_MAX_PROBLEMS 200

/* ----------------------------------------------------------------- side table ---- */

typedef struct comp_rec {
    char *full;               /* hoplite full name, "Servo1.Gain" */
    const hl_hmf_type *map;
    const hl_type *type;
    int spread_used;          /* connections made so far to map->spread's Hopsan port */
} comp_rec;

typedef struct alias_rec {
    char *prefix; /* hoplite path of its system, "" or "Servo1." */
    char *name;   /* alias */
    char *target; /* Hopsan name "Comp#Port#Var" relative to that system */
} alias_rec;

struct hl_hmf_info {
    comp_rec *comps;
    size_t ncomps, capcomps;
    char **subs; /* hoplite full names of subsystems */
    size_t nsubs, capsubs;
    alias_rec *aliases;
    size_t naliases, capaliases;
    char **dropped;
    size_t ndropped, capdropped;
};

static int grow(void **p, size_t *cap, size_t n, size_t elem)
{
    if (n < *cap)
        return 1;
    size_t nc = *cap ? *cap * 2 : 16;
    void *q = hl_realloc(*p, nc * elem);
    if (!q)
        return 0;
    *p = q;
    *cap = nc;
    return 1;
}

static char *xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *r = hl_malloc(n);
    if (r)
        memcpy(r, s, n);
    return r;
}

static char *xasprintf(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
static char *xasprintf(const char *fmt, ...)
{
    va_list ap, ap2;
    va_start(ap, fmt);
    va_copy(ap2, ap);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *r = n >= 0 ? hl_malloc((size_t)n + 1) : NULL;
    if (r)
        vsnprintf(r, (size_t)n + 1, fmt, ap2);
    va_end(ap2);
    return r;
}

void hl_hmf_info_free(hl_hmf_info *info)
{
    if (!info)
        return;
    for (size_t i = 0; i < info->ncomps; i++)
        free(info->comps[i].full);
    for (size_t i = 0; i < info->nsubs; i++)
        free(info->subs[i]);
    for (size_t i = 0; i < info->naliases; i++) {
        free(info->aliases[i].prefix);
        free(info->aliases[i].name);
        free(info->aliases[i].target);
    }
    for (size_t i = 0; i < info->ndropped; i++)
        free(info->dropped[i]);
    free(info->comps);
    free(info->subs);
    free(info->aliases);
    free(info->dropped);
    free(info);
}

size_t hl_hmf_info_ndropped(const hl_hmf_info *info)
{
    return info ? info->ndropped : 0;
}

const char *hl_hmf_info_dropped(const hl_hmf_info *info, size_t i)
{
    return info && i < info->ndropped ? info->dropped[i] : NULL;
}

static comp_rec *find_comp(const hl_hmf_info *info, const char *full)
{
    for (size_t i = 0; i < info->ncomps; i++)
        if (strcmp(info->comps[i].full, full) == 0)
            return &info->comps[i];
    return NULL;
}

static int is_sub(const hl_hmf_info *info, const char *full)
{
    for (size_t i = 0; i < info->nsubs; i++)
        if (strcmp(info->subs[i], full) == 0)
            return 1;
    return 0;
}

/* -------------------------------------------------------------------- names ---- */

static int name_char(unsigned char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_';
}

/* Whether, after the leading underscores of s, comes a digit or '-' (the case that needs,
 * or had, the extra leading '_'). */
static int needs_prefix(const char *s)
{
    while (*s == '_')
        s++;
    return (*s >= '0' && *s <= '9') || *s == '-';
}

char *hl_hmf_mangle(const char *hopsan_name)
{
    size_t n = strlen(hopsan_name);
    char *body = hl_malloc(3 * n + 1);
    if (!body)
        return NULL;
    size_t k = 0;
    for (const unsigned char *p = (const unsigned char *)hopsan_name; *p; p++) {
        if (name_char(*p)) {
            body[k++] = (char)*p;
        } else {
            static const char hex[] = "0123456789abcdef";
            body[k++] = '-';
            body[k++] = hex[*p >> 4];
            body[k++] = hex[*p & 15];
        }
    }
    body[k] = '\0';
    if (!needs_prefix(body))
        return body;
    char *r = hl_malloc(k + 2);
    if (r) {
        r[0] = '_';
        memcpy(r + 1, body, k + 1);
    }
    free(body);
    return r;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    return -1;
}

char *hl_hmf_unmangle(const char *name)
{
    const char *s = name;
    if (s[0] == '_' && needs_prefix(s))
        s++;
    char *r = hl_malloc(strlen(s) + 1);
    if (!r)
        return NULL;
    size_t k = 0;
    for (const char *p = s; *p; p++) {
        if (*p != '-') {
            r[k++] = *p;
            continue;
        }
        int hi = hexval(p[1]), lo = hi >= 0 ? hexval(p[2]) : -1;
        if (hi < 0 || lo < 0) {
            free(r);
            return NULL;
        }
        r[k++] = (char)(hi * 16 + lo);
        p += 2;
    }
    r[k] = '\0';
    return r;
}

int hl_hmf_is_hmf_path(const char *path)
{
    size_t n = path ? strlen(path) : 0;
    return n > 4 && strcasecmp(path + n - 4, ".hmf") == 0;
}

/* ------------------------------------------------------------- import state ---- */

typedef struct imp {
    const hl_registry *reg;
    hl_diag *d;
    hl_model *m;
    hl_hmf_info *info;
    locale_t c_locale;
    hl_status first;
    size_t nerrors;
    hl_netlist_limits lim; /* in effect (hl_limits_effective) */
    const char *stack[HMF_STACK]; /* cleaned paths of the files being read */
    int depth;
    size_t nitems;         /* components and subsystems made so far (limit max_components) */
    int items_reported;    /* the limit was reported: nothing more is made */
    int quiet;             /* > 0 while an external file is read only to be counted */
    nl_count_table counts; /* what each external subsystem file expands to (expand.h) */
    char *root;            /* lim.trust without allow_paths: external subsystem and data
                              files only within this folder tree; else NULL */
} imp;

/* 1 when paths are confined and `path` lies outside the model's folder tree. */
static int outside(const imp *im, const char *path)
{
    return im->root && !hl_path_inside(im->root, path);
}

/* One system being read. */
typedef struct sysctx {
    imp *im;
    const char *file;  /* the file in messages and item locations */
    hl_def_system *sys;
    char *prefix;      /* hoplite path of the system's items: "" or "Servo1." */
    const struct sysctx *parent;
    char **dropped;    /* mangled local names of dropped components (and of those whose
                          type failed to import, so that their connections are not
                          reported again) */
    size_t ndropped, capdropped;
    char **wired;      /* "component\001port" (Hopsan's names) of every end of a <connect>
                          of this system, sorted; set while its objects are read */
    size_t nwired;
} sysctx;

static void note(imp *im, hl_status s)
{
    if (s == HL_OK || im->quiet)
        return;
    if (im->first == HL_OK)
        im->first = s;
    im->nerrors++;
}

static void err(imp *im, hl_status s, const char *file, int line, const char *comp,
                const char *var, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 7, 8)))
#endif
    ;
static void err(imp *im, hl_status s, const char *file, int line, const char *comp,
                const char *var, const char *fmt, ...)
{
    if (im->quiet)
        return;
    if (im->nerrors < HMF_MAX_PROBLEMS) {
        char text[1024];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(text, sizeof text, fmt, ap);
        va_end(ap);
        hl_where w = hl_where_file(file, line);
        w.component = comp;
        w.variable = var;
        hl_diag_error(im->d, s, w, "%s", text);
    }
    note(im, s);
}

static int is_el(const xmlNode *n, const char *name)
{
    return n && n->type == XML_ELEMENT_NODE && strcmp((const char *)n->name, name) == 0;
}

static const xmlNode *child(const xmlNode *n, const char *name)
{
    for (const xmlNode *c = n ? n->children : NULL; c; c = c->next)
        if (is_el(c, name))
            return c;
    return NULL;
}

/* Out of memory while reading an element's text: reported at the element, and noted so
 * that the import fails (an absent attribute and a failed copy both read as NULL). */
static void lost_text(imp *im, const xmlNode *n, const char *name)
{
    err(im, HL_ERR_NOMEM, n->doc ? (const char *)n->doc->URL : NULL, nl_xml_line(n), NULL, name,
        "out of memory");
}

/* Attribute value, malloc'd (free()), NULL when absent (or out of memory: reported). */
static char *attr(imp *im, const xmlNode *n, const char *name)
{
    xmlChar *v = xmlGetNoNsProp(n, (const xmlChar *)name);
    char *r = v ? xstrdup((const char *)v) : NULL;
    if (!r && (v || xmlHasNsProp(n, (const xmlChar *)name, NULL)))
        lost_text(im, n, name);
    xmlFree(v);
    return r;
}

/* Text content, malloc'd; NULL only when out of memory (reported). */
static char *text_of(imp *im, const xmlNode *n)
{
    xmlChar *v = xmlNodeGetContent(n);
    char *r = v ? xstrdup((const char *)v) : NULL;
    if (!r)
        lost_text(im, n, NULL);
    xmlFree(v);
    return r;
}

static hl_where where(const sysctx *sc, const xmlNode *n)
{
    return hl_where_file(sc->file, nl_xml_line(n));
}

/* ----------------------------------------------------------------- numbers ---- */

/* Shortest "%.*g" text that reads back to the same double. */
static void shortest(double v, char *buf, size_t n)
{
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

/* Whether `name` is a system parameter of sc's system or one around it. */
static int param_in_scope(const sysctx *sc, const char *name)
{
    for (const sysctx *s = sc; s; s = s->parent)
        for (size_t i = 0; i < s->sys->nparams; i++)
            if (strcmp(s->sys->params[i].name, name) == 0)
                return 1;
    return 0;
}

/* Convert a Hopsan value to hoplite text (malloc'd in *out): a number in any C notation
 * is written as the shortest decimal of the same double; true/false become 1/0; an
 * expression is kept with its numbers rewritten, each name checked against the system
 * parameters in scope (a name followed by '(' is a function). `scale` != 1 multiplies.
 * Returns 0 after reporting a problem at (sc, el). */
static int convert_value(const sysctx *sc, const xmlNode *el, const char *comp,
                         const char *pname, const char *raw, double scale, char **out)
{
    imp *im = sc->im;
    *out = NULL;
    const char *s = raw;
    while (isspace((unsigned char)*s))
        s++;
    size_t len = strlen(s);
    while (len > 0 && isspace((unsigned char)s[len - 1]))
        len--;
    if (len == 0) {
        err(im, HL_ERR_PARSE, sc->file, nl_xml_line(el), comp, pname, "empty value for '%s'",
            pname);
        return 0;
    }
    char *t = hl_malloc(len + 1);
    if (!t) {
        note(im, HL_ERR_NOMEM);
        return 0;
    }
    memcpy(t, s, len);
    t[len] = '\0';
    if (strcmp(t, "true") == 0 || strcmp(t, "false") == 0) {
        int v = t[0] == 't';
        free(t);
        *out = xasprintf("%g", v * (scale != 0.0 ? scale : 1.0));
        return *out != NULL;
    }
    /* Rebuild token by token. Each number grows to at most 24 characters. */
    size_t cap = 32 * len + 64, k = 0;
    char *o = hl_malloc(cap);
    if (!o) {
        free(t);
        note(im, HL_ERR_NOMEM);
        return 0;
    }
    int ok = 1;
    const char *p = t;
    while (*p && ok) {
        unsigned char c = (unsigned char)*p;
        if (isspace(c)) {
            /* one blank stays, so that "a b" does not become the name "ab" */
            if (k > 0 && o[k - 1] != ' ')
                o[k++] = ' ';
            o[k] = '\0';
            p++;
            continue;
        }
        if (isdigit(c) || (c == '.' && isdigit((unsigned char)p[1]))) {
            char *end = NULL;
            errno = 0;
            double v = strtod_l(p, &end, im->c_locale);
            /* A name after a number, even after blanks, is no Hopsan syntax; passed on,
             * hoplite would read it as a unit ("5 m"). */
            const char *after = end;
            while (isspace((unsigned char)*after))
                after++;
            if (end == p || isalpha((unsigned char)*after) || *after == '_' || *end == '.' ||
                !isfinite(v)) {
                err(im, HL_ERR_PARSE, sc->file, nl_xml_line(el), comp, pname,
                    "malformed number '%s' in the value of '%s'", t, pname);
                ok = 0;
                break;
            }
            char num[40];
            shortest(v, num, sizeof num);
            k += (size_t)snprintf(o + k, cap - k, "%s", num);
            p = end;
            continue;
        }
        if (isalpha(c) || c == '_') {
            const char *b = p;
            while (name_char((unsigned char)*p))
                p++;
            size_t nl = (size_t)(p - b);
            char name[256];
            if (nl >= sizeof name) {
                err(im, HL_ERR_EXPR, sc->file, nl_xml_line(el), comp, pname,
                    "name too long in the value of '%s'", pname);
                ok = 0;
                break;
            }
            memcpy(name, b, nl);
            name[nl] = '\0';
            const char *q = p;
            while (isspace((unsigned char)*q))
                q++;
            if (*q != '(' && !param_in_scope(sc, name)) {
                err(im, HL_ERR_EXPR, sc->file, nl_xml_line(el), comp, pname,
                    "the value '%s' of '%s' names '%s', which is not a system parameter of "
                    "this system or one around it",
                    t, pname, name);
                ok = 0;
                break;
            }
            k += (size_t)snprintf(o + k, cap - k, "%s", name);
            continue;
        }
        if (strchr("+-*/^(),", (int)c)) {
            o[k++] = (char)c;
            o[k] = '\0';
            p++;
            continue;
        }
        err(im, HL_ERR_PARSE, sc->file, nl_xml_line(el), comp, pname,
            "unexpected character '%c' in the value '%s' of '%s'", (char)c, t, pname);
        ok = 0;
    }
    free(t);
    if (!ok) {
        free(o);
        return 0;
    }
    o[k] = '\0';
    if (scale != 0.0 && scale != 1.0) {
        char num[40];
        shortest(scale, num, sizeof num);
        char *w = xasprintf("(%s)*%s", o, num);
        free(o);
        o = w;
    }
    *out = o;
    if (!o)
        note(im, HL_ERR_NOMEM);
    return o != NULL;
}

/* --------------------------------------------------------------- XML files ---- */

/* The tree is built without what the import never reads: the children of every
 * <hopsangui> but its <pose>, and their text. They are most of a Hopsan file (GUI
 * coordinates, animation, appearance: 62 % of the Position Servo's bytes), and the tree of
 * a whole file takes about 13 times its size in memory, each new page of it a page fault
 * (about 10 us each in a virtual machine). The parser still reads, and checks, all of it. */
typedef struct gui_filter {
    nl_xml_guard g; /* first: ctxt->_private points at both */
    int depth;      /* of the element being read, 1 = the root */
    int gui;        /* depth of the <hopsangui> being read, 0: none */
    int skip;       /* depth of the element whose subtree is left out, 0: none */
} gui_filter;

static gui_filter *filter_of(void *ctx)
{
    return ((xmlParserCtxtPtr)ctx)->_private;
}

static void gui_start(void *ctx, const xmlChar *localname, const xmlChar *prefix,
                      const xmlChar *uri, int nb_namespaces, const xmlChar **namespaces,
                      int nb_attributes, int nb_defaulted, const xmlChar **attributes)
{
    gui_filter *f = filter_of(ctx);
    f->depth++;
    f->g.elements++;
    /* the bounds of nl_xml_bound (xml_safe.h), before the tree can grow */
    if (f->depth > f->g.max_depth || f->g.elements > f->g.max_elements) {
        if (f->depth > f->g.max_depth)
            f->g.depth_line = nl_xml_sax_line(ctx);
        else
            f->g.count_line = nl_xml_sax_line(ctx);
        xmlStopParser(ctx);
        return;
    }
    if (f->skip)
        return;
    if (f->gui && f->depth == f->gui + 1 && strcmp((const char *)localname, "pose") != 0) {
        f->skip = f->depth;
        return;
    }
    if (!f->gui && strcmp((const char *)localname, "hopsangui") == 0)
        f->gui = f->depth;
    xmlSAX2StartElementNs(ctx, localname, prefix, uri, nb_namespaces, namespaces, nb_attributes,
                          nb_defaulted, attributes);
}

static void gui_end(void *ctx, const xmlChar *localname, const xmlChar *prefix,
                    const xmlChar *uri)
{
    gui_filter *f = filter_of(ctx);
    int d = f->depth--;
    if (f->skip) {
        if (d == f->skip)
            f->skip = 0;
        return;
    }
    if (d == f->gui)
        f->gui = 0;
    xmlSAX2EndElementNs(ctx, localname, prefix, uri);
}

static void gui_characters(void *ctx, const xmlChar *ch, int len)
{
    if (!filter_of(ctx)->skip)
        xmlSAX2Characters(ctx, ch, len);
}

static void gui_cdata(void *ctx, const xmlChar *ch, int len)
{
    if (!filter_of(ctx)->skip)
        xmlSAX2CDataBlock(ctx, ch, len);
}

static void gui_comment(void *ctx, const xmlChar *text)
{
    if (!filter_of(ctx)->skip)
        xmlSAX2Comment(ctx, text);
}

static void gui_pi(void *ctx, const xmlChar *target, const xmlChar *data)
{
    if (!filter_of(ctx)->skip)
        xmlSAX2ProcessingInstruction(ctx, target, data);
}

/* Read and parse one file; NULL after reporting (at file, or at the naming element). */
static xmlDocPtr load_doc(imp *im, const char *path, const char *from_file, int from_line)
{
    const char *mfile = from_file ? from_file : path;
    char *buf = NULL;
    size_t n = 0;
    hl_file_error fe;
    hl_status rs = hl_file_read(path, im->lim.max_file_bytes, &buf, &n, &fe);
    if (rs != HL_OK) {
        char lt[HL_LIMIT_TEXT];
        if (fe.fail == HL_FILE_OPEN)
            err(im, HL_ERR_IO, mfile, from_line, NULL, NULL,
                "cannot open Hopsan model '%s': %s", path, strerror(fe.err));
        else if (fe.fail == HL_FILE_NOT_REGULAR || fe.fail == HL_FILE_STAT)
            err(im, HL_ERR_IO, mfile, from_line, NULL, NULL,
                "cannot read Hopsan model '%s': not a regular file", path);
        else if (fe.fail == HL_FILE_TOO_BIG && fe.size)
            err(im, HL_ERR_LIMIT, mfile, from_line, NULL, NULL,
                "Hopsan model '%s' is %llu bytes, more than the limit of %s "
                "(max_file_bytes); %s",
                path, fe.size,
                hl_limit_format(HL_LIMIT_FILE_SIZE, im->lim.max_file_bytes, lt, sizeof lt),
                hl_limit_hint(HL_LIMIT_FILE_SIZE));
        else if (fe.fail == HL_FILE_TOO_BIG)
            err(im, HL_ERR_IO, mfile, from_line, NULL, NULL,
                "Hopsan model '%s' changed while being read", path);
        else if (fe.fail == HL_FILE_READ)
            err(im, HL_ERR_IO, mfile, from_line, NULL, NULL, "cannot read '%s': %s", path,
                strerror(fe.err));
        else
            note(im, HL_ERR_NOMEM);
        return NULL;
    }
    if (n == 0) {
        err(im, HL_ERR_PARSE, path, 1, NULL, NULL, "the file is empty, not a Hopsan model");
        free(buf);
        return NULL;
    }
    gui_filter gf;
    memset(&gf, 0, sizeof gf);
    xmlParserCtxtPtr ctxt = nl_xml_context(&gf.g);
    if (!ctxt) {
        free(buf);
        note(im, HL_ERR_NOMEM);
        return NULL;
    }
    ctxt->sax->startElementNs = gui_start;
    ctxt->sax->endElementNs = gui_end;
    ctxt->sax->characters = gui_characters;
    ctxt->sax->ignorableWhitespace = gui_characters;
    ctxt->sax->cdataBlock = gui_cdata;
    ctxt->sax->comment = gui_comment;
    ctxt->sax->processingInstruction = gui_pi;
    /* the netlist's element nesting and count bounds, checked as the elements arrive
     * (gui_start); a Hopsan model's attributes, such as its GUI data, are bounded by the
     * file size only */
    gf.g.max_depth = im->lim.max_depth;
    gf.g.max_elements = im->lim.max_elements;
    /* the parser's own error output is silenced and its last error taken from the context */
    xmlDocPtr doc = xmlCtxtReadMemory(ctxt, buf, (int)n, path, NULL, NL_XML_QUIET_OPTIONS);
    int wf = ctxt->wellFormed;
    int nomem = gf.g.nomem || ctxt->errNo == XML_ERR_NO_MEMORY ||
                ctxt->lastError.code == XML_ERR_NO_MEMORY;
    char msg[300] = "";
    int eline = 1;
    if (ctxt->lastError.message) {
        snprintf(msg, sizeof msg, "%s", ctxt->lastError.message);
        size_t k = strlen(msg);
        while (k > 0 && (msg[k - 1] == '\n' || msg[k - 1] == ' '))
            msg[--k] = '\0';
        eline = ctxt->lastError.line > 0 ? ctxt->lastError.line : 1;
    }
    ctxt->_private = NULL;
    xmlFreeParserCtxt(ctxt);
    free(buf);
    if (gf.g.entity_line || gf.g.external_dtd) {
        err(im, HL_ERR_PARSE, path, eline, NULL, NULL,
            "entities are not allowed in a Hopsan model read by hoplite");
        if (doc)
            xmlFreeDoc(doc);
        return NULL;
    }
    if (gf.g.depth_line || gf.g.count_line) {
        if (gf.g.depth_line)
            err(im, HL_ERR_LIMIT, path, gf.g.depth_line, NULL, NULL,
                "elements are nested deeper than the limit of %d levels (max_depth); %s",
                im->lim.max_depth, hl_limit_hint(HL_LIMIT_XML_DEPTH));
        else
            err(im, HL_ERR_LIMIT, path, gf.g.count_line, NULL, NULL,
                "the file has more than the limit of %zu elements (max_elements); %s",
                im->lim.max_elements, hl_limit_hint(HL_LIMIT_ELEMENTS));
        if (doc)
            xmlFreeDoc(doc);
        return NULL;
    }
    if (!doc || !wf) {
        /* libxml2 reports a failed allocation as XML_ERR_NO_MEMORY, or (setting up its
         * input) to no context at all: no document and no message */
        if (nomem || (!doc && !msg[0]))
            err(im, HL_ERR_NOMEM, path, eline, NULL, NULL, "out of memory parsing the XML");
        else
            err(im, HL_ERR_PARSE, path, eline, NULL, NULL, "malformed XML: %s",
                msg[0] ? msg : "not well-formed");
        if (doc)
            xmlFreeDoc(doc);
        return NULL;
    }
    const xmlNode *root = xmlDocGetRootElement(doc);
    if (!is_el(root, "hopsanmodelfile")) {
        err(im, HL_ERR_PARSE, path, root ? nl_xml_line(root) : 1, NULL, NULL,
            "not a Hopsan model: the root element is <%s>, expected <hopsanmodelfile>",
            root ? (const char *)root->name : "?");
        xmlFreeDoc(doc);
        return NULL;
    }
    return doc;
}

/* ------------------------------------------------------------ instance count ---- */

/* The most components and subsystems a model may have, plus one: what a count stops at. */
static size_t count_cap(const imp *im)
{
    return im->lim.max_components < SIZE_MAX ? im->lim.max_components + 1 : SIZE_MAX;
}

/* Count one component or subsystem about to be made (at file:line) against
 * max_components; 0 (reported once) when the model has reached it. */
static int count_item(imp *im, const char *file, int line)
{
    if (im->items_reported)
        return 0;
    if (++im->nitems <= im->lim.max_components)
        return 1;
    im->items_reported = 1;
    err(im, HL_ERR_LIMIT, file, line, NULL, NULL,
        "the model has more than the limit of %zu components and subsystems "
        "(max_components); %s",
        im->lim.max_components, hl_limit_hint(HL_LIMIT_COMPONENTS));
    return 0;
}

static size_t file_expansion(imp *im, const char *path, int depth);

/* Components and subsystems in the <objects> of system element sysel of file `file`, as
 * the import would make them (a component that is dropped or fails to map counted too: at
 * most count_cap()). */
static size_t system_expansion(imp *im, const char *file, const xmlNode *sysel, int depth)
{
    size_t n = 0, cap = count_cap(im);
    const xmlNode *objs = child(sysel, "objects");
    for (const xmlNode *o = objs ? objs->children : NULL; o && n < cap; o = o->next) {
        if (is_el(o, "component")) {
            n = nl_count_add(n, 1, cap);
        } else if (is_el(o, "system")) {
            n = nl_count_add(n, 1, cap);
            xmlChar *ext = xmlGetNoNsProp(o, (const xmlChar *)"external_path");
            if (!ext) {
                n = nl_count_add(n, system_expansion(im, file, o, depth), cap);
                continue;
            }
            char *path = nl_path_resolve(file, (const char *)ext);
            xmlFree(ext);
            if (path && !outside(im, path)) /* refused by the reading proper */
                n = nl_count_add(n, file_expansion(im, path, depth + 1), cap);
            free(path);
        }
    }
    return n;
}

typedef struct count_ctx {
    imp *im;
    int depth;
} count_ctx;

/* nl_count_file's count: read the file quietly and count its <system>. */
static size_t count_file(void *ctx, const char *path)
{
    const count_ctx *c = ctx;
    size_t n = 0;
    xmlDocPtr doc = load_doc(c->im, path, NULL, 0);
    const xmlNode *body = doc ? child(xmlDocGetRootElement(doc), "system") : NULL;
    if (body)
        n = system_expansion(c->im, path, body, c->depth);
    if (doc)
        xmlFreeDoc(doc);
    return n;
}

/* Components and subsystems one instance of the external subsystem file `path` expands
 * to, its own external files included; each file is read and counted once (im->counts).
 * A file that cannot be read, or leads back to itself, counts 0: the import proper
 * reports it. At most count_cap(). */
static size_t file_expansion(imp *im, const char *path, int depth)
{
    if (depth > im->lim.max_subsystem_depth || depth >= HMF_STACK)
        return 0;
    count_ctx c = {im, depth};
    im->quiet++;
    size_t n = nl_count_file(&im->counts, path, count_file, &c);
    im->quiet--;
    return n;
}

/* ------------------------------------------------------------- components ---- */

static const char *rename_of(const hl_hmf_rename *r, const char *name, double *scale)
{
    if (scale)
        *scale = 1.0;
    for (; r && r->hopsan; r++)
        if (strcmp(r->hopsan, name) == 0) {
            if (scale && r->scale != 0.0)
                *scale = r->scale;
            return r->hoplite;
        }
    return name;
}

static int in_list(const char *const *l, const char *name)
{
    for (; l && *l; l++)
        if (strcmp(*l, name) == 0)
            return 1;
    return 0;
}

/* Hoplite port index of a Hopsan port name, or -1. */
static int port_of(const hl_hmf_type *map, const hl_type *t, const char *hopsan_port)
{
    return hl_type_port_index(t, rename_of(map->ports, hopsan_port, NULL));
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Whether port `port` of component `comp` (Hopsan's names) is an end of a connection of
 * the system being read. */
static int is_wired(const sysctx *sc, const char *comp, const char *port)
{
    char *key = xasprintf("%s\001%s", comp, port);
    if (!key) {
        note(sc->im, HL_ERR_NOMEM);
        return 1; /* reported; the start value is then left out, as for a connected port */
    }
    int r = sc->nwired && bsearch(&key, sc->wired, sc->nwired, sizeof *sc->wired, cmp_str);
    free(key);
    return r;
}

/* One <parameter> of a component (`hname`: its name as Hopsan wrote it). */
static void read_comp_param(sysctx *sc, const xmlNode *pe, hl_def_comp *c,
                            const hl_hmf_type *map, const hl_type *t, const char *cname,
                            const char *hname)
{
    imp *im = sc->im;
    char *name = attr(im, pe, "name");
    char *value = attr(im, pe, "value");
    if (!name || !value) {
        err(im, HL_ERR_PARSE, sc->file, nl_xml_line(pe), cname, NULL,
            "<parameter> needs a name and a value");
        goto done;
    }
    /* Old files: "P1::Pressure" for "P1#Pressure". */
    for (char *q; (q = strstr(name, "::")) != NULL;) {
        *q = '#';
        memmove(q + 1, q + 2, strlen(q + 2) + 1);
    }
    char *hash = strchr(name, '#');
    const char *key = name, *var = NULL;
    if (hash) {
        *hash = '\0';
        var = hash + 1;
        if (strcmp(var, "Value") == 0)
            var = NULL;
    }
    if (in_list(map->ignored, key))
        goto done;
    if (var) {
        /* A start value of a power port. */
        int pi = port_of(map, t, key);
        if (pi < 0) {
            err(im, HL_ERR_UNKNOWN_NAME, sc->file, nl_xml_line(pe), cname, name,
                "start value '%s#%s': Hopsan port '%s' of %s has no counterpart in %s "
                "(netlist/hmf_map.c)",
                key, var, key, map->hopsan, map->hoplite);
            goto done;
        }
        const hl_port_def *pd = &t->ports[pi];
        if (pd->domain == HL_DOMAIN_SIGNAL || (pd->flags & HL_PORT_READ) ||
            hl_hmf_var_ignored(var))
            goto done;
        const hl_domain_info *di = hl_domain_get(pd->domain);
        const char *hv = hl_hmf_var_name(di ? di->name : "", var);
        if (!hv) {
            err(im, HL_ERR_UNKNOWN_NAME, sc->file, nl_xml_line(pe), cname, name,
                "start value '%s#%s': Hopsan variable '%s' has no hoplite counterpart in the "
                "%s domain",
                key, var, var, di ? di->name : "?");
            goto done;
        }
        char *v = NULL;
        if (convert_value(sc, pe, cname, name, value, 1.0, &v)) {
            note(im, hl_def_set_start(im->m, c, pd->name, hv, v, where(sc, pe)));
        }
        free(v);
        goto done;
    }
    double scale = 1.0;
    const char *hp = rename_of(map->params, key, &scale);
    int pi = hl_type_param_index(t, hp);
    if (pi >= 0) {
        char *v = NULL;
        if (convert_value(sc, pe, cname, key, value, scale, &v))
            note(im, hl_def_set_param(im->m, c, hp, v, where(sc, pe)));
        free(v);
        goto done;
    }
    /* The value of a signal port that is not a parameter: a start value of an output
     * (an integrator's out), or of an input. An unconnected input holds its value for the
     * whole run, in Hopsan (an input variable's default) and in hoplite (an unconnected
     * input reads its start value); a connected one reads its writer, and Hopsan ignores
     * the value, so it is left out. */
    int po = port_of(map, t, key);
    if (po >= 0 && t->ports[po].domain == HL_DOMAIN_SIGNAL) {
        const hl_port_def *pd = &t->ports[po];
        if (pd->dir == HL_DIR_OUT || (pd->flags & HL_PORT_OPTIONAL) ||
            !is_wired(sc, hname, key)) {
            char *v = NULL;
            if (convert_value(sc, pe, cname, key, value, 1.0, &v))
                note(im, hl_def_set_start(im->m, c, pd->name, "value", v, where(sc, pe)));
            free(v);
        }
        goto done;
    }
    err(im, HL_ERR_UNKNOWN_NAME, sc->file, nl_xml_line(pe), cname, key,
        "Hopsan parameter '%s' of %s has no counterpart in %s; map or list it in "
        "netlist/hmf_map.c",
        key, map->hopsan, map->hoplite);
done:
    free(name);
    free(value);
}

static void record_comp(imp *im, const char *full, const hl_hmf_type *map, const hl_type *t)
{
    hl_hmf_info *in = im->info;
    if (!grow((void **)&in->comps, &in->capcomps, in->ncomps, sizeof *in->comps)) {
        note(im, HL_ERR_NOMEM);
        return;
    }
    comp_rec *r = &in->comps[in->ncomps];
    r->full = xstrdup(full);
    r->map = map;
    r->type = t;
    r->spread_used = 0;
    if (!r->full) {
        note(im, HL_ERR_NOMEM);
        return;
    }
    in->ncomps++;
}

/* Hopsan's GUI position of a component or subsystem (<hopsangui><pose x= y=>: the
 * centre of its symbol in scene pixels, y down) becomes the item's layout hint for
 * `hoplite render`. A pose that is missing or not two finite numbers is left out. */
static void read_pose(imp *im, const xmlNode *el, hl_def_comp *c)
{
    const xmlNode *gui = child(el, "hopsangui");
    const xmlNode *pose = gui ? child(gui, "pose") : NULL;
    if (!pose)
        return;
    char *xs = attr(im, pose, "x"), *ys = attr(im, pose, "y");
    char *ex = NULL, *ey = NULL;
    double x = xs ? strtod(xs, &ex) : NAN, y = ys ? strtod(ys, &ey) : NAN;
    if (xs && ys && ex != xs && ey != ys && !*ex && !*ey && isfinite(x) && isfinite(y))
        hl_def_set_xy(c, x, y);
    free(xs);
    free(ys);
}

static void read_component(sysctx *sc, const xmlNode *el)
{
    imp *im = sc->im;
    char *type = attr(im, el, "typename");
    char *name = attr(im, el, "name");
    char *mname = NULL, *full = NULL;
    if (!type || !name || !*name) {
        err(im, HL_ERR_PARSE, sc->file, nl_xml_line(el), NULL, NULL,
            "<component> needs a typename and a name");
        goto done;
    }
    mname = hl_hmf_mangle(name);
    full = mname ? xasprintf("%s%s", sc->prefix, mname) : NULL;
    if (!full) {
        note(im, HL_ERR_NOMEM);
        goto done;
    }
    const hl_hmf_type *map = hl_hmf_type_find(type);
    if (!map) {
        err(im, HL_ERR_UNKNOWN_TYPE, sc->file, nl_xml_line(el), full, NULL,
            "Hopsan component type '%s' (component '%s') has no hoplite counterpart; "
            "docs/import.md lists the types that import",
            type, name);
        /* Connections to it are not reported again. */
        char *dm = xstrdup(mname);
        if (dm && grow((void **)&sc->dropped, &sc->capdropped, sc->ndropped, sizeof *sc->dropped))
            sc->dropped[sc->ndropped++] = dm;
        else
            free(dm); /* an error is already reported; only its follow-up messages repeat */
        goto done;
    }
    if (!map->hoplite) {
        /* both lists hold only complete entries: a failed copy is out of memory, never a
         * NULL name that a later lookup would compare */
        char *dm = xstrdup(mname), *df = xstrdup(full);
        if (dm && df &&
            grow((void **)&sc->dropped, &sc->capdropped, sc->ndropped, sizeof *sc->dropped) &&
            grow((void **)&im->info->dropped, &im->info->capdropped, im->info->ndropped,
                 sizeof *im->info->dropped)) {
            sc->dropped[sc->ndropped++] = dm;
            im->info->dropped[im->info->ndropped++] = df;
        } else {
            free(dm);
            free(df);
            note(im, HL_ERR_NOMEM);
        }
        goto done;
    }
    const hl_type *t = hl_registry_find(im->reg, map->hoplite);
    if (!t) {
        err(im, HL_ERR_UNKNOWN_TYPE, sc->file, nl_xml_line(el), full, NULL,
            "Hopsan component type '%s' maps to '%s', which is not in the library",
            type, map->hoplite);
        goto done;
    }
    if (!count_item(im, sc->file, nl_xml_line(el)))
        goto done;
    hl_def_comp *c = NULL;
    hl_status s = hl_def_add_component(im->m, sc->sys, map->hoplite, mname, where(sc, el), &c);
    note(im, s);
    if (s != HL_OK || !c)
        goto done;
    record_comp(im, full, map, t);
    read_pose(im, el, c);
    for (const char *const *fx = map->set; fx && *fx; fx++) {
        const char *eq = strchr(*fx, '=');
        char pn[64];
        if (!eq || (size_t)(eq - *fx) >= sizeof pn)
            continue;
        memcpy(pn, *fx, (size_t)(eq - *fx));
        pn[eq - *fx] = '\0';
        note(im, hl_def_set_param(im->m, c, pn, eq + 1, where(sc, el)));
    }
    const xmlNode *params = child(el, "parameters");
    for (const xmlNode *p = params ? params->children : NULL; p; p = p->next)
        if (is_el(p, "parameter"))
            read_comp_param(sc, p, c, map, t, full, name);
done:
    free(type);
    free(name);
    free(mname);
    free(full);
}

/* --------------------------------------------------------------- systems ---- */

static void read_system_body(sysctx *sc, const xmlNode *sysel);

/* <parameters> of a system: system parameters, added in order. */
static void read_sys_params(sysctx *sc, const xmlNode *sysel)
{
    imp *im = sc->im;
    const xmlNode *ps = child(sysel, "parameters");
    for (const xmlNode *p = ps ? ps->children : NULL; p; p = p->next) {
        if (!is_el(p, "parameter"))
            continue;
        char *name = attr(im, p, "name"), *value = attr(im, p, "value");
        if (!name || !value || !*name) {
            err(im, HL_ERR_PARSE, sc->file, nl_xml_line(p), NULL, NULL,
                "system <parameter> needs a name and a value");
        } else {
            char *v = NULL;
            if (convert_value(sc, p, NULL, name, value, 1.0, &v))
                note(im, hl_def_add_param(im->m, sc->sys, name, v, where(sc, p)));
            free(v);
        }
        free(name);
        free(value);
    }
}

static void add_sub_record(imp *im, const char *full)
{
    hl_hmf_info *in = im->info;
    if (!grow((void **)&in->subs, &in->capsubs, in->nsubs, sizeof *in->subs)) {
        note(im, HL_ERR_NOMEM);
        return;
    }
    in->subs[in->nsubs] = xstrdup(full);
    if (in->subs[in->nsubs])
        in->nsubs++;
}

static void read_subsystem(sysctx *sc, const xmlNode *el)
{
    imp *im = sc->im;
    char *name = attr(im, el, "name");
    char *ext = attr(im, el, "external_path");
    char *type = attr(im, el, "typename");
    char *mname = NULL, *full = NULL, *path = NULL, *clean = NULL;
    xmlDocPtr doc = NULL;
    if (!name || !*name) {
        err(im, HL_ERR_PARSE, sc->file, nl_xml_line(el), NULL, NULL, "<system> needs a name");
        goto done;
    }
    mname = hl_hmf_mangle(name);
    full = mname ? xasprintf("%s%s", sc->prefix, mname) : NULL;
    if (!full) {
        note(im, HL_ERR_NOMEM);
        goto done;
    }
    if (!ext && type && strcmp(type, "Subsystem") != 0) {
        err(im, HL_ERR_UNKNOWN_TYPE, sc->file, nl_xml_line(el), full, NULL,
            "Hopsan system type '%s' (system '%s') has no hoplite counterpart", type, name);
        goto done;
    }
    const xmlNode *body = el;
    const char *bodyfile = sc->file;
    if (ext) {
        path = nl_path_resolve(sc->file, ext);
        clean = path ? nl_path_clean(path) : NULL;
        if (!clean) {
            note(im, HL_ERR_NOMEM);
            goto done;
        }
        if (outside(im, path)) {
            err(im, HL_ERR_DENIED, sc->file, nl_xml_line(el), full, NULL,
                "external subsystem '%s' is outside the model's folder tree '%s': a model "
                "reads files only within its own folder unless paths are allowed "
                "(--allow-paths, docs/robustness.md \"Trust\")",
                ext, im->root);
            goto done;
        }
        for (int i = 0; i < im->depth; i++)
            if (strcmp(im->stack[i], clean) == 0) {
                err(im, HL_ERR_PARSE, sc->file, nl_xml_line(el), full, NULL,
                    "external subsystem '%s' includes itself", ext);
                goto done;
            }
        /* im->depth - 1 external files are open; this one would be level im->depth */
        if (im->depth > im->lim.max_subsystem_depth || im->depth >= HMF_STACK) {
            err(im, HL_ERR_LIMIT, sc->file, nl_xml_line(el), full, NULL,
                "external subsystem files are nested deeper than the limit of %d "
                "(max_subsystem_depth) at '%s'; %s",
                im->lim.max_subsystem_depth, ext, hl_limit_hint(HL_LIMIT_SUBSYSTEM_DEPTH));
            goto done;
        }
        if (!count_item(im, sc->file, nl_xml_line(el)))
            goto done;
        /* the instances the file would add, counted before one is made */
        size_t more = file_expansion(im, path, im->depth);
        if (more > im->lim.max_components || im->nitems > im->lim.max_components - more) {
            if (more >= count_cap(im))
                err(im, HL_ERR_LIMIT, sc->file, nl_xml_line(el), full, NULL,
                    "external subsystem '%s' expands to more than the limit of %zu "
                    "components and subsystems (max_components); %s",
                    ext, im->lim.max_components, hl_limit_hint(HL_LIMIT_COMPONENTS));
            else
                err(im, HL_ERR_LIMIT, sc->file, nl_xml_line(el), full, NULL,
                    "external subsystem '%s' expands to %zu components and subsystems, "
                    "which with the %zu before it are more than the limit of %zu "
                    "(max_components); %s",
                    ext, more, im->nitems, im->lim.max_components,
                    hl_limit_hint(HL_LIMIT_COMPONENTS));
            im->items_reported = 1;
            goto done;
        }
        doc = load_doc(im, path, sc->file, nl_xml_line(el));
        if (!doc)
            goto done;
        body = child(xmlDocGetRootElement(doc), "system");
        if (!body) {
            err(im, HL_ERR_PARSE, path, 1, NULL, NULL, "the Hopsan model has no <system>");
            goto done;
        }
        bodyfile = path;
    }
    if (!ext && !count_item(im, sc->file, nl_xml_line(el)))
        goto done;
    hl_def_comp *item = NULL;
    hl_status s = hl_def_add_subsystem(im->m, sc->sys, mname, NULL, where(sc, el), &item);
    note(im, s);
    if (s != HL_OK || !item)
        goto done;
    add_sub_record(im, full);
    read_pose(im, el, item);
    hl_def_system *sub = item->sub;
    if (ext)
        sub->source = xstrdup(path);
    const xmlNode *st = child(body, "simulationtime");
    char *inherit = st ? attr(im, st, "inherit_timestep") : NULL;
    char *ts = st ? attr(im, st, "timestep") : NULL;
    if (inherit && strcmp(inherit, "false") == 0 && ts) {
        char *end = NULL;
        double v = strtod_l(ts, &end, im->c_locale);
        if (end == ts || *end || !(v > 0.0))
            err(im, HL_ERR_PARSE, bodyfile, nl_xml_line(st), full, "timestep",
                "malformed number '%s' in timestep", ts);
        else
            sub->step = v;
    }
    free(inherit);
    free(ts);
    sysctx inner;
    memset(&inner, 0, sizeof inner);
    inner.im = im;
    inner.file = bodyfile;
    inner.sys = sub;
    inner.prefix = xasprintf("%s.", full);
    inner.parent = sc;
    if (!inner.prefix) {
        note(im, HL_ERR_NOMEM);
        goto done;
    }
    if (ext)
        im->stack[im->depth++] = clean;
    read_system_body(&inner, body);
    if (ext)
        im->depth--;
    /* Overrides of an external subsystem's parameters, evaluated where they are written. */
    if (ext) {
        const xmlNode *ps = child(el, "parameters");
        for (const xmlNode *p = ps ? ps->children : NULL; p; p = p->next) {
            if (!is_el(p, "parameter"))
                continue;
            char *pn = attr(im, p, "name"), *pv = attr(im, p, "value");
            if (pn && pv) {
                char *v = NULL;
                if (convert_value(sc, p, full, pn, pv, 1.0, &v))
                    note(im, hl_def_set_param(im->m, item, pn, v, where(sc, p)));
                free(v);
            }
            free(pn);
            free(pv);
        }
    }
    free(inner.prefix);
    for (size_t i = 0; i < inner.ndropped; i++)
        free(inner.dropped[i]);
    free(inner.dropped);
done:
    if (doc)
        xmlFreeDoc(doc);
    free(name);
    free(ext);
    free(type);
    free(mname);
    free(full);
    free(path);
    free(clean);
}

static void read_systemport(sysctx *sc, const xmlNode *el)
{
    imp *im = sc->im;
    char *name = attr(im, el, "name");
    if (!name || !*name) {
        err(im, HL_ERR_PARSE, sc->file, nl_xml_line(el), NULL, NULL, "<systemport> needs a name");
    } else {
        char *mname = hl_hmf_mangle(name);
        if (mname)
            note(im, hl_def_add_port(im->m, sc->sys, mname, where(sc, el), NULL));
        else
            note(im, HL_ERR_NOMEM);
        free(mname);
    }
    free(name);
}

static int is_dropped(const sysctx *sc, const char *mname)
{
    for (size_t i = 0; i < sc->ndropped; i++)
        if (sc->dropped[i] && strcmp(sc->dropped[i], mname) == 0)
            return 1;
    return 0;
}

/* One end of a connection as hoplite text (malloc'd in *out): "comp.port", "sub.port", or
 * a bare boundary port name. Returns 1, 0 when the end is a dropped component (the
 * connection goes), -1 after reporting a problem. */
static int conn_end(sysctx *sc, const xmlNode *el, const char *comp, const char *port,
                    char **out)
{
    imp *im = sc->im;
    *out = NULL;
    char *mc = hl_hmf_mangle(comp), *mp = hl_hmf_mangle(port);
    int r = -1;
    if (!mc || !mp) {
        note(im, HL_ERR_NOMEM);
        goto done;
    }
    for (size_t i = 0; i < sc->sys->nports; i++)
        if (strcmp(sc->sys->ports[i].name, mc) == 0) {
            *out = xstrdup(mc);
            r = 1;
            goto done;
        }
    if (is_dropped(sc, mc)) {
        r = 0;
        goto done;
    }
    const hl_def_comp *item = hl_def_find(sc->sys, mc);
    if (!item) {
        err(im, HL_ERR_CONNECT, sc->file, nl_xml_line(el), NULL, NULL,
            "connection to '%s.%s': there is no component '%s' in this system", comp, port,
            comp);
        goto done;
    }
    if (item->sub) {
        for (size_t i = 0; i < item->sub->nports; i++)
            if (strcmp(item->sub->ports[i].name, mp) == 0) {
                *out = xasprintf("%s.%s", mc, mp);
                r = 1;
                goto done;
            }
        err(im, HL_ERR_CONNECT, sc->file, nl_xml_line(el), NULL, NULL,
            "connection to '%s.%s': subsystem '%s' has no system port '%s'", comp, port, comp,
            port);
        goto done;
    }
    char *full = xasprintf("%s%s", sc->prefix, mc);
    comp_rec *rec = full ? find_comp(im->info, full) : NULL;
    free(full);
    if (!rec) {
        note(im, HL_ERR_NOMEM);
        goto done;
    }
    const char *hp = rename_of(rec->map->ports, port, NULL);
    const char *const *sp = rec->map->spread;
    if (sp && strcmp(sp[0], port) == 0) {
        int k = rec->spread_used++, n = 0;
        while (sp[1 + n])
            n++;
        if (k >= n) {
            err(im, HL_ERR_CONNECT, sc->file, nl_xml_line(el), NULL, NULL,
                "connection %d to '%s.%s': Hopsan's %s takes any number of signals at '%s', "
                "hoplite's %s takes %d",
                k + 1, comp, port, rec->map->hopsan, port, rec->map->hoplite, n);
            goto done;
        }
        hp = sp[1 + k];
    }
    int pi = hl_type_port_index(rec->type, hp);
    int ai = hl_type_param_index(rec->type, hp);
    if (pi < 0 && !(ai >= 0 && (rec->type->params[ai].flags & HL_PAR_INPUT))) {
        err(im, HL_ERR_CONNECT, sc->file, nl_xml_line(el), NULL, NULL,
            "connection to '%s.%s': the component (Hopsan %s, hoplite %s) has no port '%s'",
            comp, port, rec->map->hopsan, rec->map->hoplite, port);
        goto done;
    }
    *out = xasprintf("%s.%s", mc, hp);
    r = 1;
done:
    if (r > 0 && !*out) {
        note(im, HL_ERR_NOMEM); /* a lost name must fail the import, not drop the wire */
        r = -1;
    }
    free(mc);
    free(mp);
    return r;
}

static void read_connections(sysctx *sc, const xmlNode *sysel)
{
    imp *im = sc->im;
    const xmlNode *cs = child(sysel, "connections");
    for (const xmlNode *c = cs ? cs->children : NULL; c; c = c->next) {
        if (!is_el(c, "connect"))
            continue;
        char *a = attr(im, c, "startcomponent"), *ap = attr(im, c, "startport");
        char *b = attr(im, c, "endcomponent"), *bp = attr(im, c, "endport");
        if (!a || !ap || !b || !bp) {
            err(im, HL_ERR_PARSE, sc->file, nl_xml_line(c), NULL, NULL,
                "<connect> needs startcomponent, startport, endcomponent and endport");
        } else {
            char *from = NULL, *to = NULL;
            int ra = conn_end(sc, c, a, ap, &from);
            int rb = conn_end(sc, c, b, bp, &to);
            if (ra > 0 && rb > 0)
                note(im, hl_def_add_connect(im->m, sc->sys, from, to, where(sc, c)));
            free(from);
            free(to);
        }
        free(a);
        free(ap);
        free(b);
        free(bp);
    }
}

static void read_aliases(sysctx *sc, const xmlNode *sysel)
{
    imp *im = sc->im;
    const xmlNode *as = child(sysel, "aliases");
    for (const xmlNode *a = as ? as->children : NULL; a; a = a->next) {
        if (!is_el(a, "alias"))
            continue;
        char *type = attr(im, a, "type"), *name = attr(im, a, "name");
        const xmlNode *fn = child(a, "fullname");
        char *target = fn ? text_of(im, fn) : NULL;
        if (!name || !target) {
            err(im, HL_ERR_PARSE, sc->file, nl_xml_line(a), NULL, NULL,
                "<alias> needs a name and a <fullname>");
        } else if (!type || strcasecmp(type, "variable") == 0) {
            hl_hmf_info *in = im->info;
            if (grow((void **)&in->aliases, &in->capaliases, in->naliases,
                     sizeof *in->aliases)) {
                alias_rec *r = &in->aliases[in->naliases++];
                r->prefix = xstrdup(sc->prefix);
                r->name = xstrdup(name);
                r->target = xstrdup(target);
            } else {
                note(im, HL_ERR_NOMEM);
            }
        }
        free(type);
        free(name);
        free(target);
    }
}

/* sc->wired from the <connections> of sysel. */
static void read_wired(sysctx *sc, const xmlNode *sysel)
{
    imp *im = sc->im;
    size_t cap = 0;
    const xmlNode *cs = child(sysel, "connections");
    for (const xmlNode *c = cs ? cs->children : NULL; c; c = c->next) {
        if (!is_el(c, "connect"))
            continue;
        static const char *const ends[2][2] = {{"startcomponent", "startport"},
                                               {"endcomponent", "endport"}};
        for (int e = 0; e < 2; e++) {
            xmlChar *comp = xmlGetProp(c, (const xmlChar *)ends[e][0]);
            xmlChar *port = xmlGetProp(c, (const xmlChar *)ends[e][1]);
            char *key = comp && port ? xasprintf("%s\001%s", (const char *)comp,
                                                 (const char *)port)
                                     : NULL;
            if (key && grow((void **)&sc->wired, &cap, sc->nwired, sizeof *sc->wired))
                sc->wired[sc->nwired++] = key;
            else if (comp && port) {
                free(key);
                note(im, HL_ERR_NOMEM);
            } /* an end without names is reported by read_connections */
            xmlFree(comp);
            xmlFree(port);
        }
    }
    if (sc->nwired)
        qsort(sc->wired, sc->nwired, sizeof *sc->wired, cmp_str);
}

static void read_system_body(sysctx *sc, const xmlNode *sysel)
{
    read_sys_params(sc, sysel);
    read_wired(sc, sysel);
    const xmlNode *objs = child(sysel, "objects");
    for (const xmlNode *o = objs ? objs->children : NULL; o; o = o->next) {
        if (o->type != XML_ELEMENT_NODE)
            continue;
        if (is_el(o, "component"))
            read_component(sc, o);
        else if (is_el(o, "system"))
            read_subsystem(sc, o);
        else if (is_el(o, "systemport"))
            read_systemport(sc, o);
        else if (is_el(o, "textboxwidget") || is_el(o, "boxwidget") || is_el(o, "hopsangui"))
            continue; /* GUI only */
        else
            err(sc->im, HL_ERR_PARSE, sc->file, nl_xml_line(o), NULL, NULL,
                "unknown element <%s> in <objects>", (const char *)o->name);
    }
    for (size_t i = 0; i < sc->nwired; i++)
        free(sc->wired[i]);
    free(sc->wired);
    sc->wired = NULL;
    sc->nwired = 0;
    read_connections(sc, sysel);
    read_aliases(sc, sysel);
}

/* A number attribute of the top-level settings; 1 when absent or good. */
static int num_attr(imp *im, const char *file, const xmlNode *el, const char *name,
                    double *out, int *has)
{
    if (has)
        *has = 0;
    char *v = el ? attr(im, el, name) : NULL;
    if (!v)
        return 1;
    char *end = NULL;
    double x = strtod_l(v, &end, im->c_locale);
    int ok = end != v && *end == '\0' && isfinite(x);
    if (!ok)
        err(im, HL_ERR_PARSE, file, nl_xml_line(el), NULL, name, "malformed number '%s' in '%s'",
            v, name);
    else {
        *out = x;
        if (has)
            *has = 1;
    }
    free(v);
    return ok;
}

static void read_settings(imp *im, const char *file, const xmlNode *sysel)
{
    hl_sim_settings *st = hl_model_settings(im->m);
    const xmlNode *t = child(sysel, "simulationtime");
    num_attr(im, file, t, "start", &st->start, NULL);
    num_attr(im, file, t, "stop", &st->stop, NULL);
    num_attr(im, file, t, "timestep", &st->step, NULL);
    const xmlNode *ls = child(sysel, "simulationlogsettings");
    double ns = 0.0, lstart = 0.0;
    int has_ns = 0, has_ls = 0;
    num_attr(im, file, ls, "numsamples", &ns, &has_ns);
    num_attr(im, file, ls, "starttime", &lstart, &has_ls);
    double old = 0.0;
    int has_old = 0;
    num_attr(im, file, sysel, "logsamples", &old, &has_old);
    if (has_old) {
        ns = old;
        has_ns = 1;
    }
    if (has_ns) {
        if (!(ns >= 2.0 && ns <= 1e9 && floor(ns) == ns))
            err(im, HL_ERR_RANGE, file, nl_xml_line(ls ? ls : sysel), NULL, "numsamples",
                "number of log samples %g: expected a whole number >= 2", ns);
        else
            st->samples = (long)ns;
    }
    /* Hopsan logs from max(starttime, start). */
    if (has_ls && lstart > st->start && lstart < st->stop) {
        st->log_start = lstart;
        st->has_log_start = 1;
    }
    if (!(st->step > 0.0) || !(st->stop > st->start))
        err(im, HL_ERR_RANGE, file, nl_xml_line(t ? t : sysel), NULL, NULL,
            "simulation time: expected start < stop and timestep > 0 (start %g, stop %g, "
            "timestep %g)",
            st->start, st->stop, st->step);
}

hl_status hl_hmf_read(const hl_registry *reg, const char *path, hl_diag *d, hl_model **out,
                      hl_hmf_info **info_out)
{
    return hl_hmf_read_with_limits(reg, path, NULL, d, out, info_out);
}

hl_status hl_hmf_read_with_limits(const hl_registry *reg, const char *path,
                                  const hl_netlist_limits *limits, hl_diag *d, hl_model **out,
                                  hl_hmf_info **info_out)
{
    *out = NULL;
    if (info_out)
        *info_out = NULL;
    imp im;
    memset(&im, 0, sizeof im);
    im.reg = reg;
    im.d = d;
    hl_limits lim;
    memset(&lim, 0, sizeof lim);
    if (limits)
        lim.netlist = *limits;
    im.lim = hl_limits_effective(&lim).netlist;
    im.c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    im.info = hl_calloc(1, sizeof *im.info);
    int confine = im.lim.trust && !im.lim.trust->allow_paths;
    im.root = confine ? hl_path_real_folder(path) : NULL;
    if (!im.c_locale || !im.info || (confine && !im.root)) {
        int e = errno;
        if (im.c_locale)
            freelocale(im.c_locale);
        free(im.info);
        free(im.root);
        if (confine && !im.root && e != ENOMEM)
            return hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0),
                                 "cannot resolve the folder of '%s': %s", path, strerror(e));
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    }
    xmlDocPtr doc = load_doc(&im, path, NULL, 0);
    char *clean = nl_path_clean(path);
    const xmlNode *sysel = doc ? child(xmlDocGetRootElement(doc), "system") : NULL;
    if (doc && !sysel)
        err(&im, HL_ERR_PARSE, path, 1, NULL, NULL, "the Hopsan model has no <system>");
    if (sysel && clean) {
        char *sname = attr(&im, sysel, "name");
        /* The model keeps the top-level system's name as Hopsan wrote it. */
        im.m = hl_model_create(reg, sname && *sname ? sname : "model", d);
        free(sname);
        if (!im.m) {
            note(&im, HL_ERR_NOMEM);
        } else {
            hl_model_set_source(im.m, path);
            if (im.root && hl_model_confine(im.m, im.root) != HL_OK)
                note(&im, HL_ERR_NOMEM);
            read_settings(&im, path, sysel);
            sysctx sc;
            memset(&sc, 0, sizeof sc);
            sc.im = &im;
            sc.file = path;
            sc.sys = hl_model_root(im.m);
            sc.prefix = xstrdup("");
            im.stack[im.depth++] = clean;
            if (sc.prefix)
                read_system_body(&sc, sysel);
            else
                note(&im, HL_ERR_NOMEM);
            free(sc.prefix);
            for (size_t i = 0; i < sc.ndropped; i++)
                free(sc.dropped[i]);
            free(sc.dropped);
        }
    }
    if (doc)
        xmlFreeDoc(doc);
    free(clean);
    freelocale(im.c_locale);
    nl_count_free(&im.counts);
    free(im.root);
    hl_status s = im.first;
    if (s == HL_OK && !im.m)
        s = HL_ERR_NOMEM;
    if (im.nerrors > HMF_MAX_PROBLEMS)
        hl_diag_error(d, s, hl_where_file(path, 0), "%zu more problems not listed",
                      im.nerrors - HMF_MAX_PROBLEMS);
    if (s != HL_OK) {
        if (im.m)
            hl_model_destroy(im.m);
        hl_hmf_info_free(im.info);
        return s;
    }
    *out = im.m;
    if (info_out)
        *info_out = im.info;
    else
        hl_hmf_info_free(im.info);
    return HL_OK;
}

/* ------------------------------------------------------------ name lookup ---- */

/* Resolve "Comp#Port#Var" (or an alias) in the system with hoplite prefix `prefix`. */
static hl_status resolve_local(const hl_hmf_info *info, const char *prefix, const char *rest,
                               const char *whole, char **out, hl_diag *d, int depth)
{
    hl_where w = hl_where_none();
    w.variable = whole;
    const char *h1 = strchr(rest, '#');
    if (!h1) {
        for (size_t i = 0; i < info->naliases && depth < 4; i++)
            if (strcmp(info->aliases[i].prefix, prefix) == 0 &&
                strcmp(info->aliases[i].name, rest) == 0)
                return resolve_local(info, prefix, info->aliases[i].target, whole, out, d,
                                     depth + 1);
        return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w,
                             "'%s' is neither Comp#Port#Variable nor an alias of the model",
                             whole);
    }
    const char *h2 = strchr(h1 + 1, '#');
    if (!h2 || strchr(h2 + 1, '#'))
        return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w,
                             "'%s': expected Comp#Port#Variable", whole);
    char *comp = hl_strndup(rest, (size_t)(h1 - rest));
    char *port = hl_strndup(h1 + 1, (size_t)(h2 - h1 - 1));
    const char *var = h2 + 1;
    char *mc = comp ? hl_hmf_mangle(comp) : NULL;
    char *full = mc ? xasprintf("%s%s", prefix, mc) : NULL;
    hl_status s = HL_OK;
    if (!full || !port) {
        s = HL_ERR_NOMEM;
        goto done;
    }
    const comp_rec *rec = find_comp(info, full);
    if (!rec) {
        int dropped = 0;
        for (size_t i = 0; i < info->ndropped; i++)
            dropped |= strcmp(info->dropped[i], full) == 0;
        s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w,
                          dropped ? "'%s': component '%s' was dropped on import (its type has "
                                    "no physics)"
                                  : "'%s': no component '%s' in the model",
                          whole, comp);
        goto done;
    }
    const char *hp = rename_of(rec->map->ports, port, NULL);
    if (rec->map->spread && strcmp(rec->map->spread[0], port) == 0)
        hp = rec->map->spread[1]; /* the first connection stands for the multi-port */
    int pi = hl_type_port_index(rec->type, hp);
    int ai = hl_type_param_index(rec->type, hp);
    if (pi < 0 && ai >= 0 && (rec->type->params[ai].flags & HL_PAR_INPUT)) {
        if (strcmp(var, "Value") != 0) {
            s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w, "'%s': a signal port has only Value",
                              whole);
            goto done;
        }
        *out = xasprintf("%s.%s", full, hp);
        s = *out ? HL_OK : HL_ERR_NOMEM;
        goto done;
    }
    if (pi < 0) {
        s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w, "'%s': %s has no port '%s'", whole,
                          rec->map->hoplite, port);
        goto done;
    }
    const hl_port_def *pd = &rec->type->ports[pi];
    if (pd->domain == HL_DOMAIN_SIGNAL) {
        if (strcmp(var, "Value") != 0) {
            s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w, "'%s': a signal port has only Value",
                              whole);
            goto done;
        }
        *out = xasprintf("%s.%s", full, hp);
    } else {
        const hl_domain_info *di = hl_domain_get(pd->domain);
        const char *hv = hl_hmf_var_name(di ? di->name : "", var);
        if (!hv) {
            s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w,
                              "'%s': Hopsan variable '%s' has no hoplite counterpart", whole,
                              var);
            goto done;
        }
        /* A multi-port's first connection stands for the port (the ports of one multi-port
         * share the component's state); a HL_PORT_PLAIN_ONE port connected once, as Hopsan's
         * single port is, keeps the port's name. */
        if ((pd->flags & HL_PORT_MULTI) && !(pd->flags & HL_PORT_PLAIN_ONE))
            *out = xasprintf("%s.%s[1].%s", full, hp, hv);
        else
            *out = xasprintf("%s.%s.%s", full, hp, hv);
    }
    s = *out ? HL_OK : HL_ERR_NOMEM;
done:
    free(comp);
    free(port);
    free(mc);
    free(full);
    return s;
}

hl_status hl_hmf_resolve(const hl_hmf_info *info, const char *hopsan_name, char **out,
                         hl_diag *d)
{
    *out = NULL;
    char *prefix = xstrdup("");
    if (!prefix)
        return HL_ERR_NOMEM;
    const char *p = hopsan_name;
    int first = 1;
    hl_status s = HL_OK;
    for (const char *dollar; (dollar = strchr(p, '$')) != NULL; p = dollar + 1, first = 0) {
        char *field = hl_strndup(p, (size_t)(dollar - p));
        char *mf = field ? hl_hmf_mangle(field) : NULL;
        char *cand = mf ? xasprintf("%s%s", prefix, mf) : NULL;
        free(field);
        free(mf);
        if (!cand) {
            s = HL_ERR_NOMEM;
            break;
        }
        if (is_sub(info, cand)) {
            free(prefix);
            prefix = xasprintf("%s.", cand);
            free(cand);
            if (!prefix)
                return HL_ERR_NOMEM;
            continue;
        }
        free(cand);
        if (first)
            continue; /* legacy prefix: the top-level system's own name */
        hl_where w = hl_where_none();
        w.variable = hopsan_name;
        s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w, "'%s': no subsystem '%.*s'", hopsan_name,
                          (int)(dollar - p), p);
        break;
    }
    if (s == HL_OK)
        s = resolve_local(info, prefix, p, hopsan_name, out, d, 0);
    free(prefix);
    return s;
}

/* The Hopsan port of hoplite port `hp` of a component mapped by `map`. */
static const char *hopsan_port_of(const hl_hmf_type *map, const char *hp)
{
    if (map->spread)
        for (int k = 1; map->spread[k]; k++)
            if (strcmp(map->spread[k], hp) == 0)
                return map->spread[0];
    for (const hl_hmf_rename *r = map->ports; r && r->hopsan; r++)
        if (strcmp(r->hoplite, hp) == 0)
            return r->hopsan;
    return hp;
}

hl_status hl_hmf_hopsan_name(const hl_hmf_info *info, const char *name, char **out,
                             hl_diag *d)
{
    *out = NULL;
    hl_where w = hl_where_none();
    w.variable = name;
    /* the component: the longest recorded full name that `name` continues with a '.' */
    const comp_rec *rec = NULL;
    size_t best = 0;
    for (size_t i = 0; i < info->ncomps; i++) {
        size_t len = strlen(info->comps[i].full);
        if (len > best && strncmp(name, info->comps[i].full, len) == 0 && name[len] == '.') {
            rec = &info->comps[i];
            best = len;
        }
    }
    if (!rec)
        return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w,
                             "'%s' is not a variable of a component of the Hopsan model", name);
    const char *rest = name + best + 1;
    const char *dot = strchr(rest, '.');
    size_t plen = dot ? (size_t)(dot - rest) : strlen(rest);
    const char *br = memchr(rest, '[', plen);
    char *port = hl_strndup(rest, br ? (size_t)(br - rest) : plen);
    if (!port)
        return HL_ERR_NOMEM;
    const char *hvar = "Value";
    int pi = hl_type_port_index(rec->type, port);
    int ai = hl_type_param_index(rec->type, port);
    hl_status s = HL_OK;
    if (pi >= 0 && rec->type->ports[pi].domain != HL_DOMAIN_SIGNAL) {
        const hl_domain_info *di = hl_domain_get(rec->type->ports[pi].domain);
        hvar = dot ? hl_hmf_var_hopsan(di ? di->name : "", dot + 1) : NULL;
    } else if ((pi < 0 && (ai < 0 || !(rec->type->params[ai].flags & HL_PAR_INPUT))) || dot) {
        hvar = NULL;
    }
    if (!hvar) {
        s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w,
                          "'%s': no Hopsan variable of %s stands for it", name, rec->map->hopsan);
        free(port);
        return s;
    }
    /* Hopsan's path: the subsystems by '$', each name unmangled */
    size_t cap = 3 * strlen(name) + 64, n = 0;
    char *buf = malloc(cap);
    char *part = hl_strndup(rec->full, best);
    const char *p = part;
    if (!part) {
        free(buf);
        buf = NULL;
    }
    while (buf && p) {
        const char *sep = strchr(p, '.');
        char *field = hl_strndup(p, sep ? (size_t)(sep - p) : strlen(p));
        char *um = field ? hl_hmf_unmangle(field) : NULL;
        if (!um || n + strlen(um) + 2 >= cap) {
            free(field);
            free(um);
            free(buf);
            buf = NULL;
            break;
        }
        n += (size_t)snprintf(buf + n, cap - n, "%s%s", um, sep ? "$" : "");
        free(field);
        free(um);
        p = sep ? sep + 1 : NULL;
    }
    free(part);
    if (buf)
        *out = xasprintf("%s#%s#%s", buf, hopsan_port_of(rec->map, port), hvar);
    free(buf);
    free(port);
    return *out ? HL_OK : HL_ERR_NOMEM;
}
