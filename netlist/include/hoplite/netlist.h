/* hoplite — the XML netlist (ARCHITECTURE §3, docs/netlist.md).
 *
 * Reading is safe: no network, no DTD loading, no external entities, no entity expansion,
 * bounded file size, nesting depth and attribute length; every unknown element or attribute
 * is an error with file and line. Subsystem files are read relative to the file naming them.
 */
#ifndef HOPLITE_NETLIST_H
#define HOPLITE_NETLIST_H

#include <hoplite/api.h>
#include <hoplite/limits.h>
#include <hoplite/model.h>

/* Limits: hl_netlist_limits (in <hoplite/limits.h>, part of the one record of every
 * limit, hl_limits); hl_netlist_limits_default() gives the defaults. A field left 0 takes
 * its default (so a struct zero-filled, or filled before a field was added, stays valid).
 * Exceeding one is HL_ERR_LIMIT with file:line and the --limit option that raises it. */

HL_API hl_netlist_limits hl_netlist_limits_default(void);

/* Read a netlist file into a new model. On failure *out is NULL, d holds every problem
 * found (each with file:line, at most 1000) and the status is that of the first (the
 * statuses of each problem: docs/netlist.md, "Errors"). libxml2 never prints; its messages
 * are in d. limits may be NULL
 * (defaults). d may be NULL (messages dropped). The model's messages go to d as well, so d
 * must outlive the model.
 * Paths: a <subsystem file> or <plugin path> is relative to the folder of the file naming
 * it. The model stores plug-in paths resolved (relative to the current directory, or
 * absolute, lexically cleaned); file_ref stays as written and sub->source holds the resolved
 * file. Thread-safety: the reader keeps no global state and sets no libxml2 global; reads
 * on several threads at once are safe once libxml2 is initialised, which the first read
 * does (xmlInitParser): let one read (or xmlInitParser()) happen on one thread first. */
HL_API hl_status hl_netlist_read(const hl_registry *reg, const char *path,
                                 const hl_netlist_limits *limits, hl_diag *d, hl_model **out);
/* As hl_netlist_read, and load the plug-ins the netlist names into reg while reading
 * (hl_plugin_load, plugin.h): each file's <plugin> elements are loaded before any of its
 * components is read, wherever they stand in the file, so that their types resolve. A
 * plug-in that fails to load is a problem of the read, at the <plugin> element's file:line.
 * Loaded plug-ins stay in reg (also when the read fails) until hl_registry_destroy. */
HL_API hl_status hl_netlist_read_with_plugins(hl_registry *reg, const char *path,
                                              const hl_netlist_limits *limits, hl_diag *d,
                                              hl_model **out);
/* Read from memory; `name` (NULL: "<memory>") is used as the file name in messages and
 * for the default model name, relative paths are relative to the current directory, and
 * the model gets no source file. */
HL_API hl_status hl_netlist_read_memory(const hl_registry *reg, const char *buf, size_t len,
                                        const char *name, const hl_netlist_limits *limits,
                                        hl_diag *d, hl_model **out);

/* Write the model's definition as a netlist. Subsystems read from files are written as
 * references to those files (with their overrides); inline ones inline. The file is written
 * to "<path>.tmp.<pid>" in the same folder, fsync'd and renamed into place, so `path` holds
 * either the old or the complete new text. File references and plug-in paths are rewritten
 * relative to the new file's folder when the written form would not reach the same file
 * from there (docs/netlist.md, "Writing"). Values are written as stored; the numbers of
 * <simulation>, step and x/y as the shortest decimal that reads back to the same double.
 * Fails with HL_ERR_RANGE (nothing written) for a value XML cannot carry (control
 * characters, invalid UTF-8, a non-finite number), HL_ERR_IO when the file cannot be
 * written. */
HL_API hl_status hl_netlist_write(const hl_model *m, const char *path, hl_diag *d);
/* Write the model over the netlist file `path` it was read from, keeping the rest of the
 * file: the file's XML tree is edited in place (changed values and positions set, removed
 * items, parameters, start values, connections and logs taken out, new ones added after
 * their kind's last element with their neighbours' indentation), so comments, unknown
 * elements, attribute order and layout stay, and a number whose text still reads as the
 * model's value ("10 ms") keeps that text (docs/netlist.md, "Writing over a file"). The
 * edited text is read back as that file and must be the model (it writes as the model
 * writes); when it is not (a change the edit cannot express, such as items reordered), or
 * `path` does not hold a netlist libxml2 reads, this is hl_netlist_write. Atomic, as
 * hl_netlist_write. *kept (may be NULL) is 1 when the file was edited in place. limits
 * bound the reading of the old file (NULL: defaults). */
HL_API hl_status hl_netlist_write_over(const hl_model *m, const char *path,
                                       const hl_netlist_limits *limits, hl_diag *d,
                                       int *kept);
/* Write to a malloc'd NUL-terminated string (*out, caller frees; *len its length, len may
 * be NULL). Paths are written relative to the current directory (the way
 * hl_netlist_read_memory reads them). */
HL_API hl_status hl_netlist_write_memory(const hl_model *m, char **out, size_t *len, hl_diag *d);

#endif
