/* hoplite netlist — the XML writer (docs/netlist.md, "Writing").
 *
 * The definition tree is written back in a fixed order (simulation, parameters, plug-ins,
 * ports, items in load order, connections, logs) with two-space indentation, so that
 * writing the model read from a written file gives the same bytes. Values are written as
 * stored (the text the netlist or an override gave); the doubles (simulation settings, a
 * subsystem's step, x/y) as the shortest decimal that strtod reads back to the same
 * double, in the C locale whatever the process locale is.
 */
#include <errno.h>
#include <fcntl.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/alloc.h>
#include <hoplite/files.h>

#include <hoplite/netlist.h>
#include "edited.h"
#include "paths.h"
#include "writer_parts.h"

typedef struct writer {
    char *buf;
    size_t len, cap;
    int oom;
    hl_diag *d;
    hl_status first;
    const char *out_path; /* file being written, NULL for memory (paths relative to cwd) */
    char *out_dir;        /* folder of out_path, NULL for memory */
    locale_t c_locale;
} writer;

static void fail(writer *w, hl_status s)
{
    if (w->first == HL_OK)
        w->first = s;
}

static void put(writer *w, const char *s, size_t n)
{
    if (w->oom)
        return;
    if (w->len + n + 1 > w->cap) {
        size_t cap = w->cap ? w->cap : 4096;
        while (cap < w->len + n + 1)
            cap *= 2;
        char *p = hl_realloc(w->buf, cap);
        if (!p) {
            w->oom = 1;
            return;
        }
        w->buf = p;
        w->cap = cap;
    }
    memcpy(w->buf + w->len, s, n);
    w->len += n;
    w->buf[w->len] = '\0';
}

static void puts_(writer *w, const char *s)
{
    put(w, s, strlen(s));
}

static void indent(writer *w, int level)
{
    for (int i = 0; i < level; i++)
        put(w, "  ", 2);
}

static hl_where loc_where(const hl_loc *l)
{
    return l ? hl_where_file(l->file, l->line) : hl_where_none();
}

/* Length of the valid UTF-8 sequence at p that XML 1.0 allows as a character, or 0. */
static size_t xml_char_len(const unsigned char *p)
{
    unsigned c = p[0];
    if (c < 0x80)
        return (c >= 0x20 || c == '\t' || c == '\n' || c == '\r') ? 1 : 0;
    size_t n;
    unsigned cp;
    if (c >= 0xC2 && c <= 0xDF) {
        n = 2;
        cp = c & 0x1Fu;
    } else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        cp = c & 0x0Fu;
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        cp = c & 0x07u;
    } else {
        return 0;
    }
    for (size_t i = 1; i < n; i++) {
        if ((p[i] & 0xC0u) != 0x80u)
            return 0;
        cp = (cp << 6) | (p[i] & 0x3Fu);
    }
    /* overlong forms, surrogates, U+FFFE/U+FFFF and beyond U+10FFFF are not characters */
    if ((n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000) || cp > 0x10FFFF ||
        (cp >= 0xD800 && cp <= 0xDFFF) || cp == 0xFFFE || cp == 0xFFFF)
        return 0;
    return n;
}

/* name="value" with XML escaping. Tab, newline and carriage return are written as
 * character references, so that attribute-value normalisation reads them back unchanged.
 * A value XML cannot hold is an error naming the item's location. */
static void attr(writer *w, const char *name, const char *value, const hl_loc *loc)
{
    put(w, " ", 1);
    puts_(w, name);
    put(w, "=\"", 2);
    const unsigned char *p = (const unsigned char *)(value ? value : "");
    while (*p) {
        size_t n = xml_char_len(p);
        if (n == 0) {
            fail(w, hl_diag_error(w->d, HL_ERR_RANGE, loc_where(loc),
                                  "cannot write attribute '%s': its value holds a byte (0x%02X) "
                                  "that is not an XML character (control character or "
                                  "invalid UTF-8)",
                                  name, (unsigned)*p));
            p++;
            continue;
        }
        switch (*p) {
        case '&': puts_(w, "&amp;"); break;
        case '<': puts_(w, "&lt;"); break;
        case '>': puts_(w, "&gt;"); break;
        case '"': puts_(w, "&quot;"); break;
        case '\t': puts_(w, "&#9;"); break;
        case '\n': puts_(w, "&#10;"); break;
        case '\r': puts_(w, "&#13;"); break;
        default: put(w, (const char *)p, n); break;
        }
        p += n;
    }
    put(w, "\"", 1);
}

/* The shortest decimal that reads back to exactly v: the least precision p (1..17) whose
 * "%.*g" round-trips (17 significant digits always do, IEEE 754-2008 §5.12.2), written in
 * plain notation rather than with an exponent while the value is below 1e17 ("10", not
 * "1e+01"): the extra digits %g then prints are the correctly rounded ones. */
static void format_double(writer *w, double v, char *out, size_t n)
{
    int p = 1;
    for (; p < 17; p++) {
        snprintf(out, n, "%.*g", p, v);
        if (strtod_l(out, NULL, w->c_locale) == v)
            break;
    }
    snprintf(out, n, "%.*g", p, v);
    /* decimal exponent of the p-digit form, from "%.*e" */
    char e[48];
    snprintf(e, sizeof e, "%.*e", p - 1, v);
    const char *x = strchr(e, 'e');
    int exp10 = x ? atoi(x + 1) : 0;
    if (exp10 >= p && exp10 < 17) {
        char plain[48];
        snprintf(plain, sizeof plain, "%.*g", exp10 + 1, v);
        size_t k = strlen(plain);
        if (k < n && strtod_l(plain, NULL, w->c_locale) == v)
            memcpy(out, plain, k + 1);
    }
}

static void num_attr(writer *w, const char *name, double v, const hl_loc *loc)
{
    if (!isfinite(v)) {
        fail(w, hl_diag_error(w->d, HL_ERR_RANGE, loc_where(loc),
                              "cannot write %s = %g: not a finite number", name, v));
        return;
    }
    char buf[40];
    format_double(w, v, buf, sizeof buf);
    attr(w, name, buf, NULL);
}

/* A path as it should appear in the written file. `stored` is how the model holds it
 * (relative to the current directory, or absolute); `as_written` is the original text when
 * known. The original is kept when it still reaches the same file from the new location;
 * else the stored path is made relative to the new file's folder (or kept as stored for a
 * memory write, which is read relative to the current directory). Returns malloc'd text. */
static char *path_for_output(writer *w, const char *stored, const char *as_written)
{
    if (as_written && (as_written[0] == '/' || !stored))
        return hl_strdup(as_written);
    char *clean = nl_path_clean(stored);
    if (!clean)
        return NULL;
    if (as_written) {
        char *again = nl_path_resolve(w->out_path, as_written);
        int same = again && strcmp(again, clean) == 0;
        free(again);
        if (same) {
            free(clean);
            return hl_strdup(as_written);
        }
    }
    if (!w->out_dir)
        return clean;
    char *rel = nl_path_relative(clean, w->out_dir);
    free(clean);
    return rel;
}

static void path_attr(writer *w, const char *name, const char *stored, const char *as_written,
                      const hl_loc *loc)
{
    char *p = path_for_output(w, stored, as_written);
    if (!p) {
        w->oom = 1;
        return;
    }
    attr(w, name, p, loc);
    free(p);
}

static void write_param_list(writer *w, const char *tag, const hl_def_param *ps, size_t n,
                             int level)
{
    for (size_t i = 0; i < n; i++) {
        indent(w, level);
        put(w, "<", 1);
        puts_(w, tag);
        attr(w, "name", ps[i].name, &ps[i].loc);
        attr(w, "value", ps[i].value, &ps[i].loc);
        puts_(w, "/>\n");
    }
}

static void write_xy(writer *w, int has_xy, double x, double y, const hl_loc *loc)
{
    if (!has_xy)
        return;
    num_attr(w, "x", x, loc);
    num_attr(w, "y", y, loc);
}

/* rotate= and flip= of an item, when it is not drawn as it comes */
static void write_orient(writer *w, const hl_def_comp *c)
{
    if (c->rotate) {
        char buf[8];
        snprintf(buf, sizeof buf, "%d", c->rotate);
        attr(w, "rotate", buf, &c->loc);
    }
    if (c->flip)
        attr(w, "flip", c->flip == 'v' ? "v" : "h", &c->loc);
}

static void write_system_body(writer *w, const hl_def_system *s, int level);

int nl_changed_since_read(const hl_def_system *s)
{
    if (s->edited)
        return 1;
    for (size_t i = 0; i < s->ncomps; i++)
        if (s->comps[i]->sub && nl_changed_since_read(s->comps[i]->sub))
            return 1;
    return 0;
}

static void write_item(writer *w, const hl_def_comp *c, int level)
{
    indent(w, level);
    if (c->sub) {
        const hl_def_system *sub = c->sub;
        /* a file subsystem is written as a reference to its file while the file holds its
         * content; one changed since (an override of a component inside it, a component
         * added by a diagnose effect) is written inline, with its overrides */
        int by_ref = sub->file_ref && !nl_changed_since_read(sub);
        puts_(w, "<subsystem");
        attr(w, "name", c->name, &c->loc);
        if (by_ref)
            path_attr(w, "file", sub->source, sub->file_ref, &c->loc);
        write_xy(w, c->has_xy, c->x, c->y, &c->loc);
        write_orient(w, c);
        if (sub->step > 0.0)
            num_attr(w, "step", sub->step, &c->loc);
        if (by_ref) {
            /* the file holds the content; the item carries only its overrides */
            if (c->nparams == 0) {
                puts_(w, "/>\n");
                return;
            }
            puts_(w, ">\n");
            write_param_list(w, "param", c->params, c->nparams, level + 1);
        } else {
            if (sub->nparams == 0 && sub->nports == 0 && sub->ncomps == 0 &&
                sub->nconnects == 0 && c->nparams == 0) {
                puts_(w, "/>\n");
                return;
            }
            puts_(w, ">\n");
            write_param_list(w, "param", c->params, c->nparams, level + 1);
            write_system_body(w, sub, level + 1);
        }
        indent(w, level);
        puts_(w, "</subsystem>\n");
        return;
    }
    puts_(w, "<component");
    attr(w, "type", c->type, &c->loc);
    attr(w, "name", c->name, &c->loc);
    write_xy(w, c->has_xy, c->x, c->y, &c->loc);
    write_orient(w, c);
    if (c->nparams == 0 && c->nstarts == 0) {
        puts_(w, "/>\n");
        return;
    }
    puts_(w, ">\n");
    write_param_list(w, "param", c->params, c->nparams, level + 1);
    for (size_t i = 0; i < c->nstarts; i++) {
        const hl_def_start *st = &c->starts[i];
        indent(w, level + 1);
        puts_(w, "<start");
        attr(w, "port", st->port, &st->loc);
        attr(w, "var", st->var, &st->loc);
        attr(w, "value", st->value, &st->loc);
        puts_(w, "/>\n");
    }
    indent(w, level);
    puts_(w, "</component>\n");
}

/* Parameters, ports, items, connections of a system (the parts a subsystem shares with
 * the model). */
static void write_system_body(writer *w, const hl_def_system *s, int level)
{
    if (s->nparams > 0) {
        indent(w, level);
        puts_(w, "<parameters>\n");
        write_param_list(w, "parameter", s->params, s->nparams, level + 1);
        indent(w, level);
        puts_(w, "</parameters>\n");
    }
    for (size_t i = 0; i < s->nports; i++) {
        const hl_def_port *p = &s->ports[i];
        indent(w, level);
        puts_(w, "<port");
        attr(w, "name", p->name, &p->loc);
        write_xy(w, p->has_xy, p->x, p->y, &p->loc);
        puts_(w, "/>\n");
    }
    for (size_t i = 0; i < s->ncomps; i++)
        write_item(w, s->comps[i], level);
    for (size_t i = 0; i < s->nconnects; i++) {
        indent(w, level);
        puts_(w, "<connect");
        attr(w, "from", s->connects[i].from, &s->connects[i].loc);
        attr(w, "to", s->connects[i].to, &s->connects[i].loc);
        puts_(w, "/>\n");
    }
}

static void write_model(writer *w, const hl_model *m)
{
    const hl_def_system *root = hl_model_root_c(m);
    puts_(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<model");
    attr(w, "name", hl_model_name(m), NULL);
    attr(w, "version", "1", NULL);
    puts_(w, ">\n");

    /* hl_model_settings has no const form; the settings are only read here. */
    const hl_sim_settings *set = hl_model_settings_c(m);
    indent(w, 1);
    puts_(w, "<simulation");
    num_attr(w, "start", set->start, NULL);
    num_attr(w, "stop", set->stop, NULL);
    num_attr(w, "step", set->step, NULL);
    char samples[32];
    snprintf(samples, sizeof samples, "%ld", set->samples);
    attr(w, "samples", samples, NULL);
    if (set->has_log_start)
        num_attr(w, "log_start", set->log_start, NULL);
    puts_(w, "/>\n");

    /* Every plug-in the model needs, those named by subsystem files included (reading
     * lists a plug-in once however many files name it). */
    for (size_t i = 0; i < hl_model_nplugins(m); i++) {
        const hl_def_plugin *p = hl_model_plugin(m, i);
        indent(w, 1);
        puts_(w, "<plugin");
        path_attr(w, "path", p->path, NULL, &p->loc);
        puts_(w, "/>\n");
    }
    write_system_body(w, root, 1);
    for (size_t i = 0; i < hl_model_nlogdefs(m); i++) {
        const hl_def_log *l = hl_model_logdef(m, i);
        indent(w, 1);
        puts_(w, "<log");
        attr(w, "var", l->var, &l->loc);
        puts_(w, "/>\n");
    }
    for (size_t i = 0; i < hl_model_ndisplaydefs(m); i++) {
        const hl_def_display *e = hl_model_displaydef(m, i);
        indent(w, 1);
        puts_(w, "<display");
        attr(w, "var", e->var, &e->loc);
        attr(w, "unit", e->unit, &e->loc);
        puts_(w, "/>\n");
    }
    puts_(w, "</model>\n");
}

/* Build the text into w->buf; HL_OK or the first problem (reported). */
static hl_status render(writer *w, const hl_model *m)
{
    w->c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (!w->c_locale)
        return hl_diag_error(w->d, HL_ERR_NOMEM, hl_where_none(),
                             "cannot create a C numeric locale");
    /* snprintf follows the thread's locale: switch this thread to "C" while formatting. */
    locale_t old = uselocale(w->c_locale);
    write_model(w, m);
    uselocale(old);
    freelocale(w->c_locale);
    w->c_locale = (locale_t)0;
    if (w->oom)
        fail(w, hl_diag_error(w->d, HL_ERR_NOMEM, hl_where_none(),
                              "out of memory writing the netlist"));
    return w->first;
}

/* A writer for the file out_path (NULL: memory); 0 when out of memory. */
static int writer_init(writer *w, hl_diag *d, const char *out_path)
{
    memset(w, 0, sizeof *w);
    w->d = d;
    w->first = HL_OK;
    w->out_path = out_path;
    if (out_path && !(w->out_dir = nl_path_dir(out_path)))
        return 0;
    return 1;
}

hl_status hl_netlist_write_memory(const hl_model *m, char **out, size_t *len, hl_diag *d)
{
    if (out)
        *out = NULL;
    if (len)
        *len = 0;
    if (!m || !out)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                             "hl_netlist_write_memory needs a model and an output pointer");
    writer w;
    writer_init(&w, d, NULL);
    hl_status s = render(&w, m);
    if (s != HL_OK) {
        free(w.buf);
        return s;
    }
    *out = w.buf;
    if (len)
        *len = w.len;
    return HL_OK;
}

hl_status hl_netlist_write(const hl_model *m, const char *path, hl_diag *d)
{
    if (!m || !path || !*path)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                             "hl_netlist_write needs a model and a path");
    writer w;
    if (!writer_init(&w, d, path))
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    hl_status s = render(&w, m);
    if (s != HL_OK) {
        free(w.buf);
        free(w.out_dir);
        return s;
    }
    /* atomic: the old file stays whole until the new one is complete (hoplite/files.h) */
    s = hl_out_write_all(path, "netlist", w.buf ? w.buf : "", w.len, d);
    free(w.buf);
    free(w.out_dir);
    return s;
}

/* ------------------------------------------------- pieces (writer_parts.h) ---- */

hl_status nl_item_text(const hl_def_comp *c, int level, const char *out_path, hl_diag *d,
                       char **out)
{
    *out = NULL;
    writer w;
    int ok = writer_init(&w, d, out_path);
    w.c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (!ok || !w.c_locale) {
        free(w.out_dir);
        if (w.c_locale)
            freelocale(w.c_locale);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(out_path, 0), "out of memory");
    }
    locale_t old = uselocale(w.c_locale);
    write_item(&w, c, level);
    uselocale(old);
    freelocale(w.c_locale);
    free(w.out_dir);
    if (w.oom)
        fail(&w, hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                               "out of memory writing the netlist"));
    if (w.first != HL_OK) {
        free(w.buf);
        return w.first;
    }
    /* without the indentation before it and the newline after it */
    size_t skip = (size_t)level * 2;
    size_t n = w.len > skip ? w.len - skip : 0;
    if (n && w.buf[skip + n - 1] == '\n')
        n--;
    memmove(w.buf, w.buf + skip, n);
    w.buf[n] = '\0';
    *out = w.buf;
    return HL_OK;
}

int nl_double_text(double v, char *out, size_t n)
{
    if (!isfinite(v))
        return 0;
    writer w;
    memset(&w, 0, sizeof w);
    w.c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (!w.c_locale)
        return 0;
    locale_t old = uselocale(w.c_locale);
    format_double(&w, v, out, n);
    uselocale(old);
    freelocale(w.c_locale);
    return 1;
}

int nl_xml_text_ok(const char *v)
{
    const unsigned char *p = (const unsigned char *)v;
    while (*p) {
        size_t n = xml_char_len(p);
        if (n == 0)
            return 0;
        p += n;
    }
    return 1;
}

char *nl_output_path(const char *out_path, const char *stored, const char *as_written)
{
    writer w;
    if (!writer_init(&w, NULL, out_path))
        return NULL;
    char *p = path_for_output(&w, stored, as_written);
    free(w.out_dir);
    return p;
}
