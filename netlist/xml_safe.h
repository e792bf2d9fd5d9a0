/* hoplite netlist — the one safe set-up of libxml2 for every XML reader of hoplite: the
 * netlist reader, the Hopsan model importer and the Hopsan validation case reader
 * (internal to netlist/).
 *
 * Safe means: no network (XML_PARSE_NONET), no entity of any kind (the parse stops at the
 * first declaration or reference, and the caller refuses the document), no external DTD
 * (refused the same way), no DTD loading, no defaulted attributes, no XInclude, and
 * libxml2's own hard limits kept (XML_PARSE_HUGE is never set). libxml2 itself is
 * initialised once per process, on first use, from whichever thread reads first.
 */
#ifndef HOPLITE_NETLIST_XML_SAFE_H
#define HOPLITE_NETLIST_XML_SAFE_H

#include <libxml/parser.h>
#include <libxml/tree.h>

/* libxml2 2.12 made the structured error argument const. */
#if LIBXML_VERSION >= 21200
typedef const xmlError nl_xml_error;
#else
typedef xmlError nl_xml_error;
#endif

/* What the guard's hooks saw; ctxt->_private points at it. A reader that keeps its own
 * state embeds the guard as that state's first member. */
typedef struct nl_xml_guard {
    int entity_line;  /* line of the first entity declaration or reference, 0: none */
    int external_dtd; /* line of a <!DOCTYPE> naming an external DTD, 0: none */
    int nomem;        /* libxml2 reported running out of memory */
    /* bounds of nl_xml_bound (hl_netlist_limits: max_depth, max_elements, max_attr_bytes),
     * set by the caller; what they stopped at: the line of the first element nested too
     * deep, past the element count, or with too long an attribute (its name and length) */
    int max_depth;
    size_t max_elements, max_attr_bytes;
    int depth_line, count_line, attr_line;
    size_t attr_len;
    char attr_name[64];
    int depth;        /* while parsing */
    size_t elements;
} nl_xml_guard;

/* The parse options: NONET and BIG_LINES (true line numbers past 65535), nothing else. */
#define NL_XML_OPTIONS (XML_PARSE_NONET | XML_PARSE_BIG_LINES)
/* The same with libxml2's own error output off, for readers that take the context's last
 * error instead of a structured error hook. */
#define NL_XML_QUIET_OPTIONS (NL_XML_OPTIONS | XML_PARSE_NOERROR | XML_PARSE_NOWARNING)

/* A parser context with the guard's hooks (entities and external DTDs stop the parse and
 * are recorded in *g, out of memory is recorded) and ctxt->_private = g. The caller may set
 * further SAX hooks (elements, its own serror) before xmlCtxtReadMemory. NULL when out of
 * memory. Free with xmlFreeParserCtxt. */
xmlParserCtxtPtr nl_xml_context(nl_xml_guard *g);

/* Bound the document by the guard's max_ fields as its elements arrive, before the tree can
 * grow: the first element past a bound stops the parser and its line is recorded in the
 * guard (depth_line, count_line, attr_line). After nl_xml_context, before the read. */
void nl_xml_bound(xmlParserCtxtPtr ctxt);

/* The line of the SAX event being handled (1 when unknown). */
int nl_xml_sax_line(void *ctx);
/* The line of an element (0 when unknown). */
int nl_xml_line(const xmlNode *n);
/* Any entity reference node left in the tree (belt and braces: the hooks stop the parser
 * before one can be made): its line, or 0. */
int nl_xml_find_entity(const xmlNode *n);

#endif
