/* hoplite block diagrams — a netlist's definition drawn as blocks and wires (draw/draw.h).
 *
 * Each item of one system (the model, or a subsystem named by path) is a block:
 * simplified ISO 1219 symbols for pumps, accumulators, directional valves, cylinders,
 * tanks, orifices, check and relief valves and pressure sources; a labelled box (type
 * inside) for other types; a dashed box with its boundary ports for a subsystem. Ports are
 * dots with their names; power ports are always shown, signal ports of signal blocks
 * always and of other components when connected. Wires join ports with orthogonal routes,
 * coloured by domain (hydraulic blue solid, mechanic green solid, rotational purple solid,
 * signal red dashed). Component names are written under their blocks.
 *
 * Positions: when every item of the system has x/y hints (netlist attributes, the block's
 * centre in the netlist's units, y down), they are kept, scaled uniformly by the smallest
 * factor (at least 1) that keeps blocks from overlapping; otherwise an automatic layered
 * layout is used (blocks in columns by longest path along the wires, signal out -> in and
 * power from -> to as written; rows ordered by the mean row of their predecessors).
 * Never prints.
 */
#ifndef HOPLITE_TOOLS_RENDER_H
#define HOPLITE_TOOLS_RENDER_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/model.h>

#include <hoplite/draw.h>

typedef struct hl_render_opts {
    int width, height;  /* image size, px; 0 = from the layout (then fitted exactly) */
    const char *system; /* subsystem path to draw ("load", "load.inner"), NULL: the model */
    int auto_layout;    /* 1: ignore x/y hints */
    int all_ports;      /* 1: show every port of each type (hoplite studio), not only the
                           connected signal ports of components that are not signal blocks */
} hl_render_opts;

/* Where a block ended up, canvas px (for tests and image maps). */
typedef struct hl_render_box {
    const char *name; /* the item's local name (points into the model) */
    double x, y, w, h; /* top-left corner and size */
    int from_hints;   /* 1 when placed from the netlist's x/y */
} hl_render_box;

/* Lay out and draw the diagram on a new canvas (*out, destroy with hl_draw_destroy).
 * boxes, when not NULL, receives a malloc'd array (*nboxes entries, caller frees).
 * Fails for an unknown `system` path or an empty system (HL_ERR_UNKNOWN_NAME /
 * HL_ERR_RANGE, with a message), or when the font is missing. */
HL_API hl_status hl_render_draw(const hl_model *m, const hl_render_opts *o, hl_draw **out,
                                hl_render_box **boxes, size_t *nboxes, hl_diag *d);

/* The layout of the system o names (o->system, o->auto_layout, o->all_ports; the size is
 * not used) as JSON, for a program that draws the diagram itself (hoplite studio):
 *   {"system": "path" (absent for the model), "blocks": [BLOCK]}
 *   BLOCK = {"name", "kind": "item"|"port", "x", "y" (centre, layout px, y down), "w", "h",
 *            "from_hints", "svg": the symbol as SVG elements around (0, 0), drawn as this
 *            diagram draws it without the name, "ports": [{"name", "x", "y" (from the
 *            centre), "side": "left"|"right"|"top"|"bottom", "domain", "dir"}]}
 * A malloc'd string in *out (caller frees; len may be NULL). */
HL_API hl_status hl_render_layout_json(const hl_model *m, const hl_render_opts *o, char **out,
                                       size_t *len, hl_diag *d);
/* Every type of reg drawn alone with all its ports, as BLOCKs (above) by type name:
 *   {"types": {"hydraulic.volume": BLOCK, ...}}  (x, y are 0) */
HL_API hl_status hl_render_symbols_json(const hl_registry *reg, char **out, size_t *len,
                                        hl_diag *d);

/* Draw and write (PNG or SVG by the file name's extension, atomically). */
HL_API hl_status hl_render_write(const hl_model *m, const hl_render_opts *o, const char *path,
                                 hl_diag *d);

#endif
