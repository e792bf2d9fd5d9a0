/* hoplite netlist — pieces of the XML writer for the in-place writer (update.c), internal
 * to netlist/: the text of one item, a number, a path, exactly as hl_netlist_write writes
 * them, so that an element added to an existing file reads as the writer's would. */
#ifndef HOPLITE_NETLIST_WRITER_PARTS_H
#define HOPLITE_NETLIST_WRITER_PARTS_H

#include <stddef.h>

#include <hoplite/model.h>
#include <hoplite/netlist.h>

/* The <component> or <subsystem> element of c as the writer writes it at indentation
 * `level` (two spaces each) in the file out_path, without the leading indentation and the
 * final newline: *out malloc'd. Problems (a value XML cannot carry) go to d. */
hl_status nl_item_text(const hl_def_comp *c, int level, const char *out_path, hl_diag *d,
                       char **out);

/* The writer's form of a number (the shortest decimal that reads back to v, C locale);
 * 0 when v is not finite or out of memory. */
int nl_double_text(double v, char *out, size_t n);

/* 1 when every byte of v is part of a character XML 1.0 allows (the writer's check). */
int nl_xml_text_ok(const char *v);

/* A stored path (file reference, plug-in) as the writer writes it in out_path, keeping
 * as_written (may be NULL) when it reaches the same file; malloc'd, NULL out of memory. */
char *nl_output_path(const char *out_path, const char *stored, const char *as_written);

/* The limits as the reader applies them: a zero field is its default; reader.c. */
hl_netlist_limits nl_effective_limits(const hl_netlist_limits *in);

/* Read buf as the netlist file `path` (relative references resolved from its folder, as
 * hl_netlist_read would read the same bytes there); reader.c. */
hl_status nl_read_memory_as(const hl_registry *reg, const char *buf, size_t len,
                            const char *path, const hl_netlist_limits *limits, hl_diag *d,
                            hl_model **out);

#endif
