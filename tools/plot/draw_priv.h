/* hoplite drawing layer — the display list shared by the canvas (draw.c) and its outputs
 * (draw_gl.c: OSMesa raster and PNG; draw_svg.c: SVG). Private to tools/draw/. */
#ifndef HOPLITE_TOOLS_DRAW_PRIV_H
#define HOPLITE_TOOLS_DRAW_PRIV_H

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_ADVANCES_H

#include <hoplite/draw.h>

typedef enum dl_kind { DL_POLYLINE, DL_POLYGON, DL_RECT, DL_CIRCLE, DL_TEXT, DL_LINE } dl_kind;

/* One recorded call. Points live in the canvas's shared array: pts[2*first ...], npts of
 * them. RECT: points (x, y), (x + w, y + h). CIRCLE: point (cx, cy), radius r. TEXT: point
 * (x, y) and text, style. LINE: two points. */
typedef struct dl_item {
    dl_kind kind;
    size_t first, npts;
    hl_color fill;
    hl_stroke stroke; /* stroke.color.a == 0: no outline */
    double r;
    char *text;
    hl_text_style ts;
    int cls; /* index into the class table, -1 for none */
} dl_item;

struct hl_draw {
    int width, height;
    hl_color background;
    dl_item *items;
    size_t nitems, cap_items;
    double *pts;
    size_t npts, cap_pts;
    char **classes;
    size_t nclasses;
    int cur_class;
    int has_xf;    /* hl_draw_set_transform: points are mapped by xf as they are recorded */
    double xf[6];
    int nomem; /* an allocation failed while recording */
    FT_Library ft;
    FT_Face face;
    char *font_path;
};

/* Decode one UTF-8 code point at *s, advancing it; invalid bytes give U+FFFD. */
unsigned long hl_draw_utf8_next(const char **s);
/* Offset of the baseline below the anchor y for valign, at size px. */
double hl_draw_baseline_offset(const hl_draw *c, hl_valign v, double size);
/* x offset of the start of the text from the anchor, for halign and advance width w. */
double hl_draw_align_offset(hl_halign h, double w);

#endif
