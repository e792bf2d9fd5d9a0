/* hoplite netlist — writing a model over the netlist file it came from, in place
 * (hl_netlist_write_over, hoplite/netlist.h; docs/netlist.md, "Writing over a file").
 *
 * The file's own libxml2 tree is edited: each element of the netlist vocabulary is matched
 * to the definition by what names it (a component or subsystem by name, a parameter by
 * name, a start value by port and variable, a connection by its two ends, a log by its
 * variable, a plug-in by the file it reaches), changed attributes are set, elements the
 * model no longer has are removed with the whitespace before them, and new ones are added
 * after their kind's last element with the indentation of their neighbours. Everything
 * else — comments, processing instructions, unknown elements and attributes, attribute
 * order, quoting-independent text, whitespace — stays as it was. A number (simulation
 * times, x/y, a subsystem's step) keeps its text while that text still reads as the same
 * value ("10 ms" for 0.01 s).
 *
 * The result is checked before anything is written: it is read back as the file would be
 * read and must write (hl_netlist_write_memory) exactly as the model does. When it does
 * not — a change the element-wise edit cannot express, such as items reordered — or the
 * file is not a netlist libxml2 reads, the model is written by hl_netlist_write instead.
 */
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/hash.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <hoplite/alloc.h>
#include <hoplite/files.h>
#include <hoplite/netlist.h>

#include "edited.h"
#include "paths.h"
#include "writer_parts.h"
#include "xml_safe.h"

typedef struct upd {
    const hl_model *m;
    const char *path;
    hl_diag *d;
    hl_status first;
    int unsure; /* something the edit cannot express: write the whole file instead */
    locale_t c_locale;
} upd;

static void upd_fail(upd *u, hl_status s)
{
    if (u->first == HL_OK)
        u->first = s;
}

static int is_el(const xmlNode *n)
{
    return n && n->type == XML_ELEMENT_NODE && !n->ns;
}

static int el_named(const xmlNode *n, const char *name)
{
    return is_el(n) && strcmp((const char *)n->name, name) == 0;
}

/* Where each kind of element goes among its siblings (the writer's order). -1: not ours. */
static int section(const xmlNode *n)
{
    static const char *const order[] = {"simulation", "plugin", "param", "start",
                                        "parameters", "port", "component", "connect", "log"};
    if (!is_el(n))
        return -1;
    if (strcmp((const char *)n->name, "subsystem") == 0)
        return 6;
    for (int i = 0; i < (int)(sizeof order / sizeof order[0]); i++)
        if (strcmp((const char *)n->name, order[i]) == 0)
            return i;
    return -1;
}

static int blank_text(const xmlNode *n)
{
    if (!n || n->type != XML_TEXT_NODE)
        return 0;
    for (const xmlChar *p = n->content; p && *p; p++)
        if (*p != ' ' && *p != '\t' && *p != '\n' && *p != '\r')
            return 0;
    return 1;
}

/* An element and the whitespace that puts it on its own line. */
static void remove_el(xmlNode *n)
{
    xmlNode *prev = n->prev;
    if (blank_text(prev)) {
        xmlUnlinkNode(prev);
        xmlFreeNode(prev);
    }
    xmlUnlinkNode(n);
    xmlFreeNode(n);
}

/* The line break and indentation before an element: a neighbour's (like) when it has one,
 * else its parent's and one step more (a tab when the parent is indented with tabs, two
 * spaces otherwise; `deeper` 0: the parent's own, for its end tag). */
static xmlNode *indent_node(xmlNode *parent, xmlNode *like, int deeper)
{
    if (like && blank_text(like->prev) && strchr((const char *)like->prev->content, '\n'))
        return xmlNewDocText(like->doc, like->prev->content);
    const char *base = "\n";
    if (parent && blank_text(parent->prev) && strchr((const char *)parent->prev->content, '\n'))
        base = strrchr((const char *)parent->prev->content, '\n');
    const char *step = strchr(base, '\t') ? "\t" : "  ";
    size_t n = strlen(base);
    char *t = hl_malloc(n + 3);
    if (!t)
        return NULL;
    memcpy(t, base, n + 1);
    if (deeper)
        strcat(t, step);
    xmlNode *ws = xmlNewDocText(parent ? parent->doc : NULL, (const xmlChar *)t);
    free(t);
    return ws;
}

/* The element after which something goes "after" e on its line: past a comment or text
 * that ends e's line (<param .../> <!-- note -->). */
static xmlNode *line_end(xmlNode *e)
{
    while (e->next && (e->next->type == XML_COMMENT_NODE ||
                       (e->next->type == XML_TEXT_NODE && blank_text(e->next) &&
                        !strchr((const char *)e->next->content, '\n'))))
        e = e->next;
    return e;
}

/* Put `node` into parent after `after` (NULL: after the last child of a section not later
 * than its own), on its own line. Elements first, then text: libxml2 merges adjacent text
 * nodes, so the indentation goes in before an element, never next to other text. */
static void insert_el(upd *u, xmlNode *parent, xmlNode *after, xmlNode *node)
{
    if (!node) {
        upd_fail(u, HL_ERR_NOMEM);
        return;
    }
    int sec = section(node);
    xmlNode *like = NULL;
    if (!after) {
        for (xmlNode *c = parent->children; c; c = c->next) {
            int s = section(c);
            if (s >= 0 && s <= sec)
                after = c;
            if (s >= 0 && !like)
                like = c;
        }
    }
    if (after) {
        like = after;
        after = line_end(after);
    }
    xmlNode *ws = indent_node(parent, like, 1);
    if (!ws) {
        xmlFreeNode(node);
        upd_fail(u, HL_ERR_NOMEM);
        return;
    }
    if (after) {
        xmlAddNextSibling(after, node);
        xmlAddPrevSibling(node, ws);
    } else if (parent->children) {
        xmlAddPrevSibling(parent->children, node);
        xmlAddPrevSibling(node, ws);
    } else {
        /* an empty element gets children: its end tag on a line of its own */
        xmlNode *end = indent_node(parent, NULL, 0);
        xmlAddChild(parent, ws);
        xmlAddChild(parent, node);
        if (end)
            xmlAddChild(parent, end);
    }
}

/* attribute a of n is v (NULL: absent); the value is checked as the writer checks it. */
static void set_attr(upd *u, xmlNode *n, const char *a, const char *v)
{
    xmlChar *cur = xmlGetNoNsProp(n, (const xmlChar *)a);
    int same = (!cur && !v) || (cur && v && strcmp((const char *)cur, v) == 0);
    xmlFree(cur);
    if (same)
        return;
    if (!v) {
        xmlUnsetNsProp(n, NULL, (const xmlChar *)a);
        return;
    }
    if (!nl_xml_text_ok(v)) {
        upd_fail(u, hl_diag_error(u->d, HL_ERR_RANGE, hl_where_file(u->path, 0),
                                  "cannot write attribute '%s': its value holds a byte that is "
                                  "not an XML character (control character or invalid UTF-8)",
                                  a));
        return;
    }
    if (!xmlSetProp(n, (const xmlChar *)a, (const xmlChar *)v))
        upd_fail(u, HL_ERR_NOMEM);
}

/* A plain number attribute (x, y, step): kept while its text reads as v. */
static void set_num(upd *u, xmlNode *n, const char *a, double v)
{
    xmlChar *cur = xmlGetNoNsProp(n, (const xmlChar *)a);
    if (cur) {
        char *end = NULL;
        double old = strtod_l((const char *)cur, &end, u->c_locale);
        int same = end != (char *)cur && *end == '\0' && memcmp(&old, &v, sizeof v) == 0;
        xmlFree(cur);
        if (same)
            return;
    }
    char buf[40];
    if (!nl_double_text(v, buf, sizeof buf)) {
        upd_fail(u, hl_diag_error(u->d, HL_ERR_RANGE, hl_where_file(u->path, 0),
                                  "cannot write %s = %g: not a finite number", a, v));
        return;
    }
    set_attr(u, n, a, buf);
}

/* A time attribute of <simulation> (start, stop, step, log_start: a number with an
 * optional unit, in s): kept while it reads as v. */
static void set_time(upd *u, xmlNode *n, const char *a, double v)
{
    xmlChar *cur = xmlGetNoNsProp(n, (const xmlChar *)a);
    if (cur) {
        double old = NAN;
        hl_diag *scratch = hl_diag_create();
        int same = scratch &&
                   hl_registry_quantity(hl_model_registry(u->m), (const char *)cur, "s", &old,
                                        scratch, hl_where_none()) == HL_OK &&
                   memcmp(&old, &v, sizeof v) == 0;
        hl_diag_destroy(scratch);
        xmlFree(cur);
        if (same)
            return;
    }
    set_num(u, n, a, v);
}

static void set_xy(upd *u, xmlNode *n, int has_xy, double x, double y)
{
    if (!has_xy) {
        set_attr(u, n, "x", NULL);
        set_attr(u, n, "y", NULL);
        return;
    }
    set_num(u, n, "x", x);
    set_num(u, n, "y", y);
}

/* rotate= and flip= of an item element (absent when 0) */
static void set_orient(upd *u, xmlNode *n, const hl_def_comp *c)
{
    xmlChar *cur = xmlGetNoNsProp(n, (const xmlChar *)"rotate");
    int same = cur ? atoi((const char *)cur) == c->rotate : c->rotate == 0;
    xmlFree(cur);
    if (!same) {
        char buf[8];
        snprintf(buf, sizeof buf, "%d", c->rotate);
        set_attr(u, n, "rotate", c->rotate ? buf : NULL);
    }
    set_attr(u, n, "flip", c->flip == 'v' ? "v" : c->flip == 'h' ? "h" : NULL);
}

/* A new leaf element <tag a0="v0" a1="v1" .../> (NULL-terminated name, value pairs). */
static xmlNode *new_leaf(upd *u, xmlDocPtr doc, const char *tag, const char *const *av)
{
    xmlNode *n = xmlNewDocNode(doc, NULL, (const xmlChar *)tag, NULL);
    for (size_t i = 0; n && av[i]; i += 2)
        set_attr(u, n, av[i], av[i + 1]);
    return n;
}

/* The element children of parent named tag, and a table from a key of each to it (the
 * first of a key; a later duplicate is left unmatched and so removed). */
typedef struct matcher {
    xmlHashTablePtr byname;
    xmlNode **nodes;
    size_t n;
    char *used;
} matcher;

typedef char *(*key_fn)(const xmlNode *n);

static char *attr_key(const xmlNode *n, const char *a)
{
    xmlChar *v = xmlGetNoNsProp(n, (const xmlChar *)a);
    char *k = v ? hl_strdup((const char *)v) : NULL;
    xmlFree(v);
    return k;
}

static char *name_key(const xmlNode *n)
{
    return attr_key(n, "name");
}

static char *var_key(const xmlNode *n)
{
    return attr_key(n, "var");
}

/* Two attributes joined by a byte no XML attribute holds. */
static char *join2(const char *x, const char *y);

static char *pair_key2(const xmlNode *n, const char *a, const char *b)
{
    char *x = attr_key(n, a), *y = attr_key(n, b);
    char *k = x && y ? join2(x, y) : NULL;
    free(x);
    free(y);
    return k;
}

static char *connect_key(const xmlNode *n)
{
    return pair_key2(n, "from", "to");
}

static char *start_key(const xmlNode *n)
{
    return pair_key2(n, "port", "var");
}

static char *join2(const char *x, const char *y)
{
    size_t lx = strlen(x), ly = strlen(y);
    char *k = hl_malloc(lx + ly + 2);
    if (k) {
        memcpy(k, x, lx);
        k[lx] = '\x01';
        memcpy(k + lx + 1, y, ly + 1);
    }
    return k;
}

static int item_tag(const xmlNode *n)
{
    return el_named(n, "component") || el_named(n, "subsystem");
}

static int matcher_add(upd *u, matcher *mt, size_t *cap, xmlNode *e)
{
    if (mt->n == *cap) {
        *cap = *cap ? 2 * *cap : 16;
        xmlNode **p = hl_realloc(mt->nodes, *cap * sizeof *p);
        if (!p) {
            upd_fail(u, HL_ERR_NOMEM);
            return 0;
        }
        mt->nodes = p;
    }
    mt->nodes[mt->n++] = e;
    return 1;
}

/* Collect the <tag> children of parent (tag NULL: its items; `inner`: those inside its
 * <parameters> children), keyed by key(). 0 when out of memory (reported). */
static int matcher_init(upd *u, matcher *mt, xmlNode *parent, const char *tag, int inner,
                        key_fn key)
{
    memset(mt, 0, sizeof *mt);
    size_t cap = 0;
    for (xmlNode *c = parent->children; c; c = c->next) {
        if (inner) {
            if (el_named(c, "parameters"))
                for (xmlNode *e = c->children; e; e = e->next)
                    if (el_named(e, tag) && !matcher_add(u, mt, &cap, e))
                        return 0;
        } else if ((tag ? el_named(c, tag) : item_tag(c)) && !matcher_add(u, mt, &cap, c)) {
            return 0;
        }
    }
    mt->used = hl_calloc(mt->n ? mt->n : 1, 1);
    mt->byname = xmlHashCreate((int)(mt->n > 8 ? mt->n : 8));
    if (!mt->used || !mt->byname) {
        upd_fail(u, HL_ERR_NOMEM);
        return 0;
    }
    for (size_t i = 0; i < mt->n; i++) {
        char *k = key(mt->nodes[i]);
        /* the index + 1 as the payload (0 is "absent"); the first of a key wins */
        if (k)
            (void)xmlHashAddEntry(mt->byname, (const xmlChar *)k, (void *)(uintptr_t)(i + 1));
        free(k);
    }
    return 1;
}

/* The unused element of key k, marked used; NULL when none. */
static xmlNode *matcher_take(matcher *mt, const char *k)
{
    if (!k)
        return NULL;
    uintptr_t i = (uintptr_t)xmlHashLookup(mt->byname, (const xmlChar *)k);
    if (!i || mt->used[i - 1])
        return NULL;
    mt->used[i - 1] = 1;
    return mt->nodes[i - 1];
}

/* Remove every element not taken, then free the matcher. */
static void matcher_finish(matcher *mt)
{
    for (size_t i = 0; i < mt->n && mt->used; i++)
        if (!mt->used[i])
            remove_el(mt->nodes[i]);
    xmlHashFree(mt->byname, NULL);
    free(mt->nodes);
    free(mt->used);
}

/* name/value parameter elements <tag> under parent (for system parameters, parent is the
 * system and they live in <parameters>). */
static void update_params(upd *u, xmlNode *parent, const char *tag, const hl_def_param *ps,
                          size_t n)
{
    int sys = strcmp(tag, "parameter") == 0;
    matcher mt;
    if (!matcher_init(u, &mt, parent, tag, sys, name_key)) {
        matcher_finish(&mt);
        return;
    }
    xmlNode *prev = NULL;
    for (size_t i = 0; i < n && u->first == HL_OK; i++) {
        xmlNode *e = matcher_take(&mt, ps[i].name);
        if (e) {
            set_attr(u, e, "value", ps[i].value);
            prev = e;
            continue;
        }
        const char *av[] = {"name", ps[i].name, "value", ps[i].value, NULL};
        xmlNode *node = new_leaf(u, parent->doc, tag, av);
        if (prev) {
            insert_el(u, prev->parent, prev, node);
        } else if (sys) {
            xmlNode *group = NULL;
            for (xmlNode *c = parent->children; c && !group; c = c->next)
                if (el_named(c, "parameters"))
                    group = c;
            if (!group) {
                group = xmlNewDocNode(parent->doc, NULL, (const xmlChar *)"parameters", NULL);
                insert_el(u, parent, NULL, group);
                if (!group)
                    break;
            }
            xmlNode *last = NULL;
            for (xmlNode *c = group->children; c; c = c->next)
                if (el_named(c, "parameter"))
                    last = c;
            insert_el(u, group, last, node);
        } else {
            insert_el(u, parent, NULL, node);
        }
        prev = node;
    }
    matcher_finish(&mt);
    /* a <parameters> left empty goes too (the writer writes none) */
    if (sys && n == 0) {
        xmlNode *next;
        for (xmlNode *c = parent->children; c; c = next) {
            next = c->next;
            if (!el_named(c, "parameters"))
                continue;
            int empty = 1;
            for (xmlNode *e = c->children; e && empty; e = e->next)
                empty = blank_text(e);
            if (empty)
                remove_el(c);
        }
    }
}

static void update_starts(upd *u, xmlNode *el, const hl_def_comp *c)
{
    matcher mt;
    if (!matcher_init(u, &mt, el, "start", 0, start_key)) {
        matcher_finish(&mt);
        return;
    }
    for (size_t i = 0; i < c->nstarts && u->first == HL_OK; i++) {
        const hl_def_start *s = &c->starts[i];
        char *k = join2(s->port, s->var);
        if (!k) {
            upd_fail(u, HL_ERR_NOMEM);
            break;
        }
        xmlNode *e = matcher_take(&mt, k);
        free(k);
        if (e) {
            set_attr(u, e, "value", s->value);
            continue;
        }
        const char *av[] = {"port", s->port, "var", s->var, "value", s->value, NULL};
        insert_el(u, el, NULL, new_leaf(u, el->doc, "start", av));
    }
    matcher_finish(&mt);
}

/* A whole item as the writer writes it, parsed in the context of parent. */
static xmlNode *item_node(upd *u, xmlNode *parent, const hl_def_comp *c, int level)
{
    char *text = NULL;
    hl_status s = nl_item_text(c, level, u->path, u->d, &text);
    if (s != HL_OK) {
        upd_fail(u, s);
        return NULL;
    }
    xmlNode *list = NULL;
    xmlParserErrors pe = xmlParseInNodeContext(parent, text, (int)strlen(text),
                                               NL_XML_QUIET_OPTIONS, &list);
    free(text);
    if (pe != XML_ERR_OK || !list || list->next) {
        xmlFreeNodeList(list);
        u->unsure = 1;
        return NULL;
    }
    return list;
}

static void update_system(upd *u, xmlNode *el, const hl_def_system *s, int level);

/* One existing item element brought to c; 0 when it must be replaced whole. */
static int update_item(upd *u, xmlNode *e, const hl_def_comp *c, int level)
{
    if (!c->sub) {
        if (!el_named(e, "component"))
            return 0;
        set_attr(u, e, "type", c->type);
        set_xy(u, e, c->has_xy, c->x, c->y);
        set_orient(u, e, c);
        update_params(u, e, "param", c->params, c->nparams);
        update_starts(u, e, c);
        return 1;
    }
    if (!el_named(e, "subsystem"))
        return 0;
    const hl_def_system *sub = c->sub;
    int by_ref = sub->file_ref && !nl_changed_since_read(sub);
    xmlChar *file = xmlGetNoNsProp(e, (const xmlChar *)"file");
    int has_file = file != NULL;
    if (by_ref != has_file) {
        xmlFree(file);
        return 0;
    }
    if (by_ref) {
        char *out = nl_output_path(u->path, sub->source, (const char *)file);
        if (!out)
            upd_fail(u, HL_ERR_NOMEM);
        else
            set_attr(u, e, "file", out);
        free(out);
    }
    xmlFree(file);
    set_xy(u, e, c->has_xy, c->x, c->y);
    set_orient(u, e, c);
    if (sub->step > 0.0)
        set_num(u, e, "step", sub->step);
    else
        set_attr(u, e, "step", NULL);
    update_params(u, e, "param", c->params, c->nparams);
    if (!by_ref)
        update_system(u, e, sub, level + 1);
    return 1;
}

/* Parameters, ports, items and connections of a system element (the model or an inline
 * subsystem); `level` is its children's indentation. */
static void update_system(upd *u, xmlNode *el, const hl_def_system *s, int level)
{
    update_params(u, el, "parameter", s->params, s->nparams);

    matcher mt;
    if (matcher_init(u, &mt, el, "port", 0, name_key)) {
        xmlNode *prev = NULL;
        for (size_t i = 0; i < s->nports && u->first == HL_OK; i++) {
            const hl_def_port *p = &s->ports[i];
            xmlNode *e = matcher_take(&mt, p->name);
            if (!e) {
                const char *av[] = {"name", p->name, NULL};
                e = new_leaf(u, el->doc, "port", av);
                insert_el(u, el, prev, e);
                if (!e)
                    break;
            }
            set_xy(u, e, p->has_xy, p->x, p->y);
            prev = e;
        }
    }
    matcher_finish(&mt);

    if (matcher_init(u, &mt, el, NULL, 0, name_key)) {
        xmlNode *prev = NULL;
        for (size_t i = 0; i < s->ncomps && u->first == HL_OK; i++) {
            const hl_def_comp *c = s->comps[i];
            xmlNode *e = matcher_take(&mt, c->name);
            if (e && !update_item(u, e, c, level)) {
                /* a component became a subsystem, a file one is now inline, ...: the
                 * writer's element in its place */
                xmlNode *node = item_node(u, el, c, level);
                if (!node)
                    break;
                xmlReplaceNode(e, node);
                xmlFreeNode(e);
                e = node;
            } else if (!e) {
                e = item_node(u, el, c, level);
                if (!e)
                    break;
                insert_el(u, el, prev, e);
            }
            prev = e;
        }
    }
    matcher_finish(&mt);

    if (matcher_init(u, &mt, el, "connect", 0, connect_key)) {
        for (size_t i = 0; i < s->nconnects && u->first == HL_OK; i++) {
            char *k = join2(s->connects[i].from, s->connects[i].to);
            if (!k) {
                upd_fail(u, HL_ERR_NOMEM);
                break;
            }
            xmlNode *e = matcher_take(&mt, k);
            free(k);
            if (e)
                continue;
            xmlNode *last = NULL;
            for (xmlNode *c = el->children; c; c = c->next)
                if (el_named(c, "connect"))
                    last = c;
            const char *av[] = {"from", s->connects[i].from, "to", s->connects[i].to, NULL};
            insert_el(u, el, last, new_leaf(u, el->doc, "connect", av));
        }
    }
    matcher_finish(&mt);
}

static void update_model(upd *u, xmlNode *root)
{
    const hl_model *m = u->m;
    xmlChar *name = xmlGetNoNsProp(root, (const xmlChar *)"name");
    if (name)
        set_attr(u, root, "name", hl_model_name(m));
    xmlFree(name);

    const hl_sim_settings *st = hl_model_settings_c(m);
    xmlNode *sim = NULL;
    for (xmlNode *c = root->children; c && !sim; c = c->next)
        if (el_named(c, "simulation"))
            sim = c;
    if (!sim) {
        sim = xmlNewDocNode(root->doc, NULL, (const xmlChar *)"simulation", NULL);
        insert_el(u, root, NULL, sim);
    }
    if (sim) {
        set_time(u, sim, "start", st->start);
        set_time(u, sim, "stop", st->stop);
        set_time(u, sim, "step", st->step);
        xmlChar *cur = xmlGetNoNsProp(sim, (const xmlChar *)"samples");
        char buf[32];
        snprintf(buf, sizeof buf, "%ld", st->samples);
        if (!cur || strtol((const char *)cur, NULL, 10) != st->samples)
            set_attr(u, sim, "samples", buf);
        xmlFree(cur);
        if (st->has_log_start)
            set_time(u, sim, "log_start", st->log_start);
        else
            set_attr(u, sim, "log_start", NULL);
    }

    /* plug-ins: by the file each reaches from this file's folder */
    matcher mt;
    memset(&mt, 0, sizeof mt);
    size_t np = hl_model_nplugins(m);
    size_t have = 0;
    for (xmlNode *c = root->children; c; c = c->next)
        have += el_named(c, "plugin");
    if (have != np) {
        u->unsure = 1;
    } else {
        size_t i = 0;
        for (xmlNode *c = root->children; c; c = c->next) {
            if (!el_named(c, "plugin"))
                continue;
            char *as = attr_key(c, "path");
            char *out = as ? nl_output_path(u->path, hl_model_plugin(m, i)->path, as) : NULL;
            if (!out || strcmp(out, as) != 0)
                u->unsure = 1;
            free(as);
            free(out);
            i++;
        }
    }

    update_system(u, root, hl_model_root_c(m), 1);

    if (matcher_init(u, &mt, root, "log", 0, var_key)) {
        for (size_t i = 0; i < hl_model_nlogdefs(m) && u->first == HL_OK; i++) {
            const char *v = hl_model_logdef(m, i)->var;
            if (matcher_take(&mt, v))
                continue;
            xmlNode *last = NULL;
            for (xmlNode *c = root->children; c; c = c->next)
                if (el_named(c, "log"))
                    last = c;
            const char *av[] = {"var", v, NULL};
            insert_el(u, root, last, new_leaf(u, root->doc, "log", av));
        }
    }
    matcher_finish(&mt);
}

/* The edited document's text, as the file had it: without an XML declaration when the
 * file had none. malloc'd. */
static char *doc_text(xmlDocPtr doc, int had_decl, size_t *len)
{
    xmlChar *mem = NULL;
    int n = 0;
    xmlDocDumpMemoryEnc(doc, &mem, &n, doc->encoding ? (const char *)doc->encoding : "UTF-8");
    if (!mem)
        return NULL;
    const char *p = (const char *)mem;
    size_t k = (size_t)n;
    if (!had_decl && k > 5 && memcmp(p, "<?xml", 5) == 0) {
        const char *e = memchr(p, '\n', k);
        if (e) {
            k -= (size_t)(e + 1 - p);
            p = e + 1;
        }
    }
    char *out = hl_malloc(k + 1);
    if (out) {
        memcpy(out, p, k);
        out[k] = '\0';
        *len = k;
    }
    xmlFree(mem);
    return out;
}

/* The netlist text of a model for the comparison (memory form: paths as stored). */
static char *plain_text(const hl_model *m, size_t *len)
{
    hl_diag *d = hl_diag_create();
    char *t = NULL;
    if (d && hl_netlist_write_memory(m, &t, len, d) != HL_OK)
        t = NULL;
    hl_diag_destroy(d);
    return t;
}

/* The in-place text, or NULL (*st HL_OK) when the whole file must be written instead. */
static char *edit_in_place(upd *u, const char *old, size_t oldlen, size_t *len,
                           const hl_netlist_limits *limits)
{
    nl_xml_guard g;
    memset(&g, 0, sizeof g);
    hl_netlist_limits lim = nl_effective_limits(limits);
    xmlParserCtxtPtr ctxt = nl_xml_context(&g);
    if (!ctxt)
        return NULL;
    g.max_depth = lim.max_depth;
    g.max_elements = lim.max_elements;
    g.max_attr_bytes = lim.max_attr_bytes;
    nl_xml_bound(ctxt);
    xmlDocPtr doc = xmlCtxtReadMemory(ctxt, old, (int)oldlen, u->path, NULL,
                                      NL_XML_QUIET_OPTIONS);
    int ok = doc && ctxt->wellFormed && !g.entity_line && !g.external_dtd && !g.depth_line &&
             !g.count_line && !g.attr_line && !g.nomem;
    xmlFreeParserCtxt(ctxt);
    xmlNode *root = ok ? xmlDocGetRootElement(doc) : NULL;
    char *text = NULL;
    if (root && el_named(root, "model") && !nl_xml_find_entity(doc->children)) {
        update_model(u, root);
        if (u->first == HL_OK && !u->unsure)
            text = doc_text(doc, oldlen > 5 && memcmp(old, "<?xml", 5) == 0, len);
    }
    if (doc)
        xmlFreeDoc(doc);
    if (!text)
        return NULL;
    /* the edited text must be the model: read as the file, written as the model is */
    hl_diag *d2 = hl_diag_create();
    hl_model *back = NULL;
    int same = 0;
    if (d2 && nl_read_memory_as(hl_model_registry(u->m), text, *len, u->path, limits, d2,
                                &back) == HL_OK) {
        size_t la = 0, lb = 0;
        char *a = plain_text(u->m, &la), *b = plain_text(back, &lb);
        same = a && b && la == lb && memcmp(a, b, la) == 0;
        free(a);
        free(b);
    }
    if (back)
        hl_model_destroy(back);
    hl_diag_destroy(d2);
    if (!same) {
        free(text);
        return NULL;
    }
    return text;
}

hl_status hl_netlist_write_over(const hl_model *m, const char *path,
                                const hl_netlist_limits *limits, hl_diag *d, int *kept)
{
    if (kept)
        *kept = 0;
    if (!m || !path || !*path)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                             "hl_netlist_write_over needs a model and a path");
    hl_netlist_limits lim = nl_effective_limits(limits);
    char *old = NULL;
    size_t oldlen = 0;
    hl_file_error fe;
    if (hl_file_read(path, lim.max_file_bytes, &old, &oldlen, &fe) != HL_OK || oldlen == 0 ||
        oldlen > (size_t)INT_MAX) {
        free(old);
        return hl_netlist_write(m, path, d);
    }
    upd u = {m, path, d, HL_OK, 0, newlocale(LC_NUMERIC_MASK, "C", (locale_t)0)};
    if (!u.c_locale) {
        free(old);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0),
                             "cannot create a C numeric locale");
    }
    size_t len = 0;
    char *text = edit_in_place(&u, old, oldlen, &len, limits);
    freelocale(u.c_locale);
    free(old);
    if (u.first != HL_OK) {
        free(text);
        return u.first;
    }
    if (!text)
        return hl_netlist_write(m, path, d);
    hl_status s = hl_out_write_all(path, "netlist", text, len, d);
    free(text);
    if (s == HL_OK && kept)
        *kept = 1;
    return s;
}
