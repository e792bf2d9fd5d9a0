/* hoplite netlist — the safe libxml2 set-up (xml_safe.h). */
#include "xml_safe.h"

#include <limits.h>
#include <pthread.h>
#include <stdio.h>

#include <libxml/SAX2.h>

static pthread_once_t init_once = PTHREAD_ONCE_INIT;

static void init_libxml(void)
{
    /* xmlInitParser is not reentrant: once per process, before the first context */
    xmlInitParser();
}

int nl_xml_sax_line(void *ctx)
{
    int l = xmlSAX2GetLineNumber(ctx);
    return l > 0 ? l : 1;
}

int nl_xml_line(const xmlNode *n)
{
    long l = xmlGetLineNo(n);
    return l < 0 ? 0 : (l > INT_MAX ? INT_MAX : (int)l);
}

static nl_xml_guard *guard_of(void *ctx)
{
    xmlParserCtxtPtr c = ctx;
    return c ? c->_private : NULL;
}

static void on_entity_decl(void *ctx, const xmlChar *name, int type, const xmlChar *public_id,
                           const xmlChar *system_id, xmlChar *content)
{
    (void)name;
    (void)type;
    (void)public_id;
    (void)system_id;
    (void)content;
    nl_xml_guard *g = guard_of(ctx);
    if (g && !g->entity_line)
        g->entity_line = nl_xml_sax_line(ctx);
    xmlStopParser(ctx);
}

static void on_unparsed_entity_decl(void *ctx, const xmlChar *name, const xmlChar *public_id,
                                    const xmlChar *system_id, const xmlChar *notation)
{
    (void)notation;
    on_entity_decl(ctx, name, 0, public_id, system_id, NULL);
}

static void on_reference(void *ctx, const xmlChar *name)
{
    on_entity_decl(ctx, name, 0, NULL, NULL, NULL);
}

static void on_internal_subset(void *ctx, const xmlChar *name, const xmlChar *external_id,
                               const xmlChar *system_id)
{
    if (external_id || system_id) {
        nl_xml_guard *g = guard_of(ctx);
        if (g && !g->external_dtd)
            g->external_dtd = nl_xml_sax_line(ctx);
        xmlStopParser(ctx);
        return;
    }
    xmlSAX2InternalSubset(ctx, name, external_id, system_id);
}

/* Structured errors: only running out of memory is kept (readers take the message from
 * their own hook or from the context's last error). */
static void on_xml_error(void *ctx, nl_xml_error *e)
{
    nl_xml_guard *g = guard_of(ctx);
    if (g && e && e->code == XML_ERR_NO_MEMORY)
        g->nomem = 1;
}

static void on_start_element(void *ctx, const xmlChar *localname, const xmlChar *prefix,
                             const xmlChar *uri, int nb_namespaces, const xmlChar **namespaces,
                             int nb_attributes, int nb_defaulted, const xmlChar **attributes)
{
    nl_xml_guard *g = guard_of(ctx);
    g->depth++;
    g->elements++;
    if (g->depth > g->max_depth) {
        g->depth_line = nl_xml_sax_line(ctx);
        xmlStopParser(ctx);
        return;
    }
    if (g->elements > g->max_elements) {
        g->count_line = nl_xml_sax_line(ctx);
        xmlStopParser(ctx);
        return;
    }
    /* attributes: nb_attributes 5-tuples (localname, prefix, URI, value, end). */
    for (int i = 0; i < nb_attributes; i++) {
        const xmlChar *const *a = attributes + 5 * i;
        size_t len = (size_t)(a[4] - a[3]);
        if (len > g->max_attr_bytes) {
            g->attr_line = nl_xml_sax_line(ctx);
            g->attr_len = len;
            snprintf(g->attr_name, sizeof g->attr_name, "%s", (const char *)a[0]);
            xmlStopParser(ctx);
            return;
        }
    }
    xmlSAX2StartElementNs(ctx, localname, prefix, uri, nb_namespaces, namespaces, nb_attributes,
                          nb_defaulted, attributes);
}

static void on_end_element(void *ctx, const xmlChar *localname, const xmlChar *prefix,
                           const xmlChar *uri)
{
    guard_of(ctx)->depth--;
    xmlSAX2EndElementNs(ctx, localname, prefix, uri);
}

void nl_xml_bound(xmlParserCtxtPtr ctxt)
{
    ctxt->sax->startElementNs = on_start_element;
    ctxt->sax->endElementNs = on_end_element;
}

xmlParserCtxtPtr nl_xml_context(nl_xml_guard *g)
{
    pthread_once(&init_once, init_libxml);
    xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
    if (!ctxt)
        return NULL;
    ctxt->_private = g;
    ctxt->sax->entityDecl = on_entity_decl;
    ctxt->sax->unparsedEntityDecl = on_unparsed_entity_decl;
    ctxt->sax->reference = on_reference;
    ctxt->sax->internalSubset = on_internal_subset;
    ctxt->sax->serror = on_xml_error;
    return ctxt;
}

int nl_xml_find_entity(const xmlNode *n)
{
    for (; n; n = n->next) {
        if (n->type == XML_ENTITY_REF_NODE || n->type == XML_ENTITY_NODE)
            return nl_xml_line(n) > 0 ? nl_xml_line(n) : 1;
        if (n->type == XML_ELEMENT_NODE) {
            for (const xmlAttr *a = n->properties; a; a = a->next)
                for (const xmlNode *c = a->children; c; c = c->next)
                    if (c->type == XML_ENTITY_REF_NODE)
                        return nl_xml_line(n) > 0 ? nl_xml_line(n) : 1;
            int l = nl_xml_find_entity(n->children);
            if (l)
                return l;
        }
    }
    return 0;
}
