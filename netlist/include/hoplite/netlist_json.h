/* hoplite — a model's definition and a registry as JSON (docs/studio.md, "The model
 * document"), for programs that edit models outside C: `hoplite studio` serves them to its
 * page and builds the model it runs, checks and saves from what the page sends back.
 *
 * The model document holds what the netlist holds, as written (values are strings, as in
 * the file), with positions:
 *   {"format": "hoplite-model", "version": 1, "name": "...",
 *    "simulation": {"start": s, "stop": s, "step": s, "samples": n[, "log_start": s]},
 *    "system": SYSTEM, "logs": ["gauge.out", ...], "plugins": ["path", ...]}
 *   SYSTEM = {"name": "...", "params": [{"name", "value"}], "ports": [{"name"[, "x", "y"]}],
 *             "items": [ITEM], "connects": [{"from", "to"}][, "step": s]
 *             [, "file": "as written", "source": "resolved path", "edited": false]}
 *   ITEM   = {"name": "...", "type": "hydraulic.volume"[, "x": px, "y": px]
 *             [, "rotate": 90][, "flip": "h"],
 *             "params": [{"name", "value"}], "starts": [{"port", "var", "value"}]}
 *            or, for a subsystem, {"name", "system": SYSTEM[, "x", "y"], "params": [...]}
 * A subsystem read from a file keeps "file" and "source"; while "edited" is false the
 * netlist writer writes it as a reference to its file (hl_netlist_write), as for a model
 * read from the netlist itself.
 *
 * The registry document lists every type with its documentation, ports and parameters:
 *   {"types": [{"name", "kind": "S"|"C"|"Q", "summary", "origin", "equations",
 *               "ports": [{"name", "domain", "dir": "power"|"in"|"out", "optional",
 *                          "multi", "read", "unit", "summary"}],
 *               "params": [{"name", "unit", "default", "min", "max", "text", "integer",
 *                           "input", "summary", "default_text"}]}],
 *    "domains": [{"name", "vars": [{"name", "unit"}]}]}
 * ("min"/"max" are null when unbounded.)
 *
 * Nothing is printed; problems go to d.
 */
#ifndef HOPLITE_NETLIST_JSON_H
#define HOPLITE_NETLIST_JSON_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/limits.h>
#include <hoplite/model.h>

/* The model's definition as a model document: a malloc'd NUL-terminated string (*out,
 * caller frees; *len its length, len may be NULL). HL_ERR_NOMEM when out of memory. */
HL_API hl_status hl_model_to_json(const hl_model *m, char **out, size_t *len, hl_diag *d);

/* Build a new model (*out) from a model document. `name` (NULL: "<json>") names the
 * document in messages. Every type, parameter and name is checked as the netlist reader's
 * hl_def_* calls check them, each problem reported with the item it concerns
 * (HL_ERR_PARSE for a document that is not one: not JSON, a member of the wrong kind;
 * HL_ERR_LIMIT past limits' file size or component count). On failure *out is NULL.
 * limits may be NULL (defaults). d must outlive the model. */
HL_API hl_status hl_model_from_json(const hl_registry *reg, const char *text, size_t len,
                                    const char *name, const hl_netlist_limits *limits,
                                    hl_diag *d, hl_model **out);

/* The registry as a registry document (*out malloc'd, caller frees; len may be NULL). */
HL_API hl_status hl_registry_to_json(const hl_registry *reg, char **out, size_t *len,
                                     hl_diag *d);

#endif
