/* hoplite drawing layer — one set of drawing calls, two outputs (PNG and SVG).
 *
 * A canvas records the calls (lines, polylines, filled polygons, rectangles, circles,
 * text) in order, as a display list. The list is then rendered:
 *   - raster: OpenGL through OSMesa (offscreen, llvmpipe, no display), supersampled
 *     HL_DRAW_SUPERSAMPLE times in each direction and box-filtered down, text rasterised by
 *     FreeType; written as PNG (libpng) without any time or text chunk, so the same calls
 *     give the same bytes;
 *   - vector: SVG 1.1 text, one element per call (a polyline is one <path>).
 * Coordinates are canvas pixels, x to the right, y DOWN, origin at the top-left corner;
 * widths and text sizes are pixels too. Items are painted in call order (later on top).
 *
 * Text uses DejaVu Sans (Debian fonts-dejavu-core), found at create time from a list of
 * usual paths, or the file named by the environment variable HOPLITE_FONT when set.
 * Measuring text (hl_draw_text_width) uses the same font, so layout is the same for both
 * outputs; an SVG viewer may substitute a similar font.
 *
 * Ownership: hl_draw_create() -> hl_draw_destroy(). Strings passed in are copied. Drawing
 * calls never fail visibly: an allocation failure is remembered and reported by the
 * output functions (HL_ERR_NOMEM). The canvas never prints.
 */
#ifndef HOPLITE_TOOLS_DRAW_H
#define HOPLITE_TOOLS_DRAW_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/status.h>

/* Supersampling factor of the raster output (each output pixel averages S x S samples). */
#define HL_DRAW_SUPERSAMPLE 3

/* 8-bit sRGB colour with alpha (255 opaque; a = 0 means "none" for fills and strokes). */
typedef struct hl_color {
    unsigned char r, g, b, a;
} hl_color;

#define HL_RGB(r_, g_, b_) ((hl_color){(unsigned char)(r_), (unsigned char)(g_), \
                                       (unsigned char)(b_), 255})
#define HL_NONE ((hl_color){0, 0, 0, 0})

/* How a line is stroked. width in px; dash = 0 for solid, else dash on/off lengths in px. */
typedef struct hl_stroke {
    hl_color color;
    double width;
    double dash_on, dash_off;
} hl_stroke;

typedef enum hl_halign { HL_ALIGN_LEFT, HL_ALIGN_CENTER, HL_ALIGN_RIGHT } hl_halign;
/* Vertical anchor of text: its baseline, the middle of capital letters, the top of the
 * font's ascender or the bottom of its descender at y. */
typedef enum hl_valign {
    HL_VALIGN_BASELINE,
    HL_VALIGN_MIDDLE,
    HL_VALIGN_TOP,
    HL_VALIGN_BOTTOM
} hl_valign;

typedef struct hl_text_style {
    double size; /* px: the font's em size */
    hl_color color;
    hl_halign halign;
    hl_valign valign;
    double angle; /* degrees, counter-clockwise on screen, about the anchor point */
} hl_text_style;

typedef struct hl_draw hl_draw;

/* A width x height canvas (px, 1..8192 each) filled with `background`. Returns NULL with
 * a message in d when the size is out of range or the font cannot be found or loaded
 * (the message lists the paths tried). */
HL_API hl_draw *hl_draw_create(int width, int height, hl_color background, hl_diag *d);
HL_API void hl_draw_destroy(hl_draw *c);
/* The status of the failure hl_draw_create() just reported in d (its last message):
 * HL_ERR_RANGE, HL_ERR_IO (font), HL_ERR_NOMEM; HL_ERR_INTERNAL when d holds none. */
HL_API hl_status hl_draw_create_status(const hl_diag *d);

HL_API int hl_draw_width(const hl_draw *c);
HL_API int hl_draw_height(const hl_draw *c);
/* Path of the font file in use. */
HL_API const char *hl_draw_font_path(const hl_draw *c);

/* Tag the items drawn from now on (SVG class attribute, e.g. "trace", "axis"); NULL or ""
 * for none. For tests and style sheets; the raster output ignores it. */
HL_API void hl_draw_set_class(hl_draw *c, const char *cls);
/* Map the points of everything drawn from now on by x' = m0 x + m2 y + m4,
 * y' = m1 x + m3 y + m5 (NULL: no mapping). Meant for quarter turns and mirrors (a rotated
 * symbol): circles keep their radius, rectangles stay axis-aligned, text stays upright at
 * its mapped anchor. */
HL_API void hl_draw_set_transform(hl_draw *c, const double m[6]);

/* A straight segment. */
HL_API void hl_draw_line(hl_draw *c, double x0, double y0, double x1, double y1,
                         const hl_stroke *s);
/* An open polyline through n points xy[2*i], xy[2*i+1] (n >= 2), round joins. Points with a
 * non-finite coordinate break the line into pieces. */
HL_API void hl_draw_polyline(hl_draw *c, const double *xy, size_t n, const hl_stroke *s);
/* A filled simple polygon (convex or not; even-odd rule), n >= 3 points, optional outline
 * (s may be NULL). */
HL_API void hl_draw_polygon(hl_draw *c, const double *xy, size_t n, hl_color fill,
                            const hl_stroke *s);
/* An axis-aligned rectangle, top-left (x, y), size w x h; fill and/or outline (s NULL or
 * s->color.a == 0: none). */
HL_API void hl_draw_rect(hl_draw *c, double x, double y, double w, double h, hl_color fill,
                         const hl_stroke *s);
/* A circle centred at (cx, cy), radius r; fill and/or outline. */
HL_API void hl_draw_circle(hl_draw *c, double cx, double cy, double r, hl_color fill,
                           const hl_stroke *s);
/* UTF-8 text anchored at (x, y). */
HL_API void hl_draw_text(hl_draw *c, double x, double y, const char *utf8, const hl_text_style *t);

/* Advance width of utf8 at `size` px (unhinted font metrics), px. */
HL_API double hl_draw_text_width(const hl_draw *c, const char *utf8, double size);
/* Font ascender (above the baseline, > 0) and descender (below, > 0) at `size`, px. */
HL_API double hl_draw_ascender(const hl_draw *c, double size);
HL_API double hl_draw_descender(const hl_draw *c, double size);

/* Render to a malloc'd RGBA buffer, rows top to bottom, 4 bytes per pixel, width*height
 * pixels (*rgba, caller frees). */
HL_API hl_status hl_draw_raster(const hl_draw *c, unsigned char **rgba, hl_diag *d);

/* Output by file name: ".png" or ".svg" (case-insensitive). Written atomically (temporary
 * file, then rename); on failure nothing is left at path. Unknown extension: HL_ERR_PARSE
 * with a message. */
HL_API hl_status hl_draw_write(const hl_draw *c, const char *path, hl_diag *d);
HL_API hl_status hl_draw_write_png(const hl_draw *c, const char *path, hl_diag *d);
HL_API hl_status hl_draw_write_svg(const hl_draw *c, const char *path, hl_diag *d);
/* Number of calls recorded so far (the index the next call gets). */
HL_API size_t hl_draw_count(const hl_draw *c);
/* The SVG elements of calls first..last-1 alone, as hl_draw_write_svg writes them (no
 * <svg> element around them): a malloc'd string (*out, caller frees; len may be NULL). For
 * pieces of a drawing shown elsewhere (hoplite studio's symbols). */
HL_API hl_status hl_draw_svg_items(const hl_draw *c, size_t first, size_t last, char **out,
                                   size_t *len, hl_diag *d);
/* Parse "WIDTHxHEIGHT" (pixels, each 100..8192) for the commands' --size. 1 on success. */
HL_API int hl_draw_parse_size(const char *s, int *w, int *h);
/* 'p' for a .png path, 's' for .svg, 0 otherwise. */
HL_API int hl_draw_format_of(const char *path);

#endif
