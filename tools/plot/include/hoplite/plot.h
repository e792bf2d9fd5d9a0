/* hoplite plots — stacked panels of traces sharing one x axis, drawn on a canvas
 * (draw/draw.h) and written as PNG or SVG. The API takes in-memory series, already in the
 * units to show, so any code (the `plot` command, a diagnosis report drawing "measured vs
 * simulated") can draw a figure from arrays.
 *
 * Layout: panels stacked top to bottom with equal heights, one shared x range (the union
 * of all series' x values, unless the spec fixes it); only the bottom panel labels the x
 * axis. Each axis has round tick values (1, 2 or 5 times a power of ten, about one tick per
 * 80 px), light grid lines, and a label "name [unit]". Each panel has a legend placed in
 * the corner where it hides the fewest points. Traces are polylines (one SVG <path> of
 * class "trace" each), or dots (HL_PLOT_POINTS: circles of class "point"); non-finite
 * values break a trace. Never prints.
 */
#ifndef HOPLITE_TOOLS_PLOT_H
#define HOPLITE_TOOLS_PLOT_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/registry.h>
#include <hoplite/results_read.h>
#include <hoplite/status.h>

#include <hoplite/draw.h>

typedef struct hl_plot_series {
    const char *label;    /* legend text; NULL or "" for no legend row */
    const double *x, *y;  /* n points, display units */
    size_t n;
    int color;            /* palette index (0..9, wraps); -1: next free colour of the panel */
    int dashed;           /* the style: HL_PLOT_LINE, HL_PLOT_DASHED (measured data overlaid
                             on simulated), HL_PLOT_POINTS (a dot per point, no line) */
} hl_plot_series;
enum { HL_PLOT_LINE = 0, HL_PLOT_DASHED = 1, HL_PLOT_POINTS = 2 };

typedef struct hl_plot_panel {
    const char *ylabel;   /* y axis name ("pressure", a variable name) */
    const char *yunit;    /* unit text shown as " [unit]"; NULL or "" for none */
    const hl_plot_series *series;
    size_t nseries;
} hl_plot_panel;

typedef struct hl_plot_spec {
    int width, height;    /* px */
    const char *title;    /* NULL or "" for none */
    const char *xlabel;   /* "time" */
    const char *xunit;    /* "s" */
    const hl_plot_panel *panels;
    size_t npanels;
} hl_plot_spec;

/* Where a panel ended up: the plot area in canvas px (left < right, top < bottom) and the
 * data range mapped onto it (x: xmin at left, y: ymin at bottom). A value v is drawn at
 * row top + (ymax - v) / (ymax - ymin) * (bottom - top). */
typedef struct hl_plot_axes {
    double left, top, right, bottom;
    double xmin, xmax, ymin, ymax;
} hl_plot_axes;

/* The palette colour of index i (wraps around). */
HL_API hl_color hl_plot_color(int i);

/* Round tick values covering [lo, hi] with about `target` intervals: the first tick
 * *first (<= lo), the spacing *step (1, 2 or 5 times a power of ten) and the count *n of
 * ticks up to the first one >= hi. lo < hi, both finite. */
HL_API void hl_plot_ticks(double lo, double hi, int target, double *first, double *step, int *n);

/* Draw the figure on c (its size is the figure's; spec->width/height are ignored). axes,
 * when not NULL, receives spec->npanels entries. Fails (HL_ERR_RANGE, with a message) for
 * no panels, a panel without any finite point, or an image too small for its panels. */
HL_API hl_status hl_plot_draw(hl_draw *c, const hl_plot_spec *spec, hl_plot_axes *axes,
                              hl_diag *d);

/* Draw on a new white canvas of spec->width x spec->height and write it (PNG or SVG by
 * the file name's extension, atomically). */
HL_API hl_status hl_plot_write(const hl_plot_spec *spec, const char *path, hl_diag *d);

/* ------------------------------------------------------ plots of results files ---- */

enum { HL_PLOT_MAX_PANELS = 16, HL_PLOT_MAX_VARS = 64 /* per panel */ };

typedef struct hl_plot_request_panel {
    const char *const *vars; /* full variable names, plotted against time */
    size_t nvars;
    const char *unit;        /* display unit ("bar", "L/min"); NULL: the request's, else the
                                file's */
} hl_plot_request_panel;

/* What `hoplite plot` draws (docs/plot.md): results files read with hl_dataset_read
 * (hoplite/results_read.h), one or more. */
typedef struct hl_plot_request {
    const hl_dataset *const *files;       /* nfiles >= 1 */
    size_t nfiles;
    const hl_dataset *measured;           /* columns named like a plotted variable are drawn
                                             dashed over it; NULL: none */
    const hl_plot_request_panel *panels;  /* stacked top to bottom; none (and no xy): every
                                             variable of the first file, a panel per unit */
    size_t npanels;
    const char *unit;   /* display unit of the panels without their own (with xy: of Y) */
    const char *xy;     /* "X,Y": one panel of Y against X instead; NULL: against time */
    const char *xunit;  /* display unit of X with xy */
    const char *title;  /* NULL or "" for none */
    int width, height;  /* px; 0: 900 wide, 200 + 250 per panel (at most 7) high */
} hl_plot_request;

/* Build the figure of r and write it to path (PNG or SVG by its extension). Every
 * variable must be in every file (HL_ERR_UNKNOWN_NAME with a suggestion otherwise); a unit
 * of the wrong dimension is HL_ERR_UNIT. Conversions use reg's unit system. */
HL_API hl_status hl_plot_results(const hl_plot_request *r, const hl_registry *reg,
                                 const char *path, hl_diag *d);

#endif
