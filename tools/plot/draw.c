/* hoplite drawing layer — the canvas: recording calls, fonts and text metrics (draw.h). */
#include "draw_priv.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <hoplite/alloc.h>
#include <hoplite/results.h>

/* Where Debian (fonts-dejavu-core) and other common distributions put DejaVu Sans. */
static const char *const FONT_PATHS[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/local/share/fonts/DejaVuSans.ttf",
    NULL,
};

static int load_font(hl_draw *c, const char *path)
{
    if (FT_New_Face(c->ft, path, 0, &c->face) != 0) {
        c->face = NULL;
        return 0;
    }
    c->font_path = hl_strdup(path);
    if (!c->font_path) {
        FT_Done_Face(c->face);
        c->face = NULL;
        return 0;
    }
    return 1;
}

hl_draw *hl_draw_create(int width, int height, hl_color background, hl_diag *d)
{
    if (width < 1 || height < 1 || width > 8192 || height > 8192) {
        hl_diag_error(d, HL_ERR_RANGE, hl_where_none(),
                      "image size %dx%d is out of range (1..8192 pixels each way)", width,
                      height);
        return NULL;
    }
    hl_draw *c = calloc(1, sizeof *c);
    if (!c) {
        hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        return NULL;
    }
    c->width = width;
    c->height = height;
    c->background = background;
    c->cur_class = -1;
    if (FT_Init_FreeType(&c->ft) != 0) {
        free(c);
        hl_diag_error(d, HL_ERR_INTERNAL, hl_where_none(), "cannot initialise FreeType");
        return NULL;
    }
    const char *env = getenv("HOPLITE_FONT");
    if (env && *env) {
        if (!load_font(c, env)) {
            hl_diag_error(d, HL_ERR_IO, hl_where_file(env, 0),
                          "cannot load the font file named by HOPLITE_FONT");
            hl_draw_destroy(c);
            return NULL;
        }
        return c;
    }
    for (size_t i = 0; FONT_PATHS[i]; i++)
        if (load_font(c, FONT_PATHS[i]))
            return c;
    char tried[1024] = "";
    for (size_t i = 0; FONT_PATHS[i]; i++) {
        strncat(tried, i ? ", " : "", sizeof tried - strlen(tried) - 1);
        strncat(tried, FONT_PATHS[i], sizeof tried - strlen(tried) - 1);
    }
    hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                  "cannot find the DejaVu Sans font (tried %s); install the Debian package "
                  "fonts-dejavu-core or set HOPLITE_FONT to a TrueType file",
                  tried);
    hl_draw_destroy(c);
    return NULL;
}

hl_status hl_draw_create_status(const hl_diag *d)
{
    size_t n = d ? hl_diag_count(d) : 0;
    return n ? hl_diag_get(d, n - 1)->status : HL_ERR_INTERNAL;
}

void hl_draw_destroy(hl_draw *c)
{
    if (!c)
        return;
    for (size_t i = 0; i < c->nitems; i++)
        free(c->items[i].text);
    for (size_t i = 0; i < c->nclasses; i++)
        free(c->classes[i]);
    free(c->classes);
    free(c->items);
    free(c->pts);
    if (c->face)
        FT_Done_Face(c->face);
    FT_Done_FreeType(c->ft);
    free(c->font_path);
    free(c);
}

int hl_draw_width(const hl_draw *c) { return c->width; }
int hl_draw_height(const hl_draw *c) { return c->height; }
const char *hl_draw_font_path(const hl_draw *c) { return c->font_path; }

void hl_draw_set_class(hl_draw *c, const char *cls)
{
    c->cur_class = -1;
    if (!cls || !*cls)
        return;
    for (size_t i = 0; i < c->nclasses; i++)
        if (strcmp(c->classes[i], cls) == 0) {
            c->cur_class = (int)i;
            return;
        }
    char **nc = realloc(c->classes, (c->nclasses + 1) * sizeof *nc);
    char *s = hl_strdup(cls);
    if (!nc || !s) {
        if (nc)
            c->classes = nc;
        free(s);
        c->nomem = 1;
        return;
    }
    c->classes = nc;
    c->classes[c->nclasses] = s;
    c->cur_class = (int)c->nclasses++;
}

/* Append an item with room for npts points; NULL (and nomem set) on allocation failure. */
static dl_item *add_item(hl_draw *c, dl_kind kind, const double *xy, size_t npts)
{
    if (c->nitems == c->cap_items) {
        size_t n = c->cap_items ? 2 * c->cap_items : 64;
        dl_item *ni = realloc(c->items, n * sizeof *ni);
        if (!ni) {
            c->nomem = 1;
            return NULL;
        }
        c->items = ni;
        c->cap_items = n;
    }
    if (c->npts + npts > c->cap_pts) {
        size_t n = c->cap_pts ? c->cap_pts : 256;
        while (n < c->npts + npts)
            n *= 2;
        double *np = realloc(c->pts, 2 * n * sizeof *np);
        if (!np) {
            c->nomem = 1;
            return NULL;
        }
        c->pts = np;
        c->cap_pts = n;
    }
    dl_item *it = &c->items[c->nitems++];
    memset(it, 0, sizeof *it);
    it->kind = kind;
    it->first = c->npts;
    it->npts = npts;
    it->cls = c->cur_class;
    double *p = c->pts + 2 * c->npts;
    memcpy(p, xy, 2 * npts * sizeof *xy);
    if (c->has_xf) {
        const double *m = c->xf;
        for (size_t i = 0; i < npts; i++) {
            double x = p[2 * i], y = p[2 * i + 1];
            p[2 * i] = m[0] * x + m[2] * y + m[4];
            p[2 * i + 1] = m[1] * x + m[3] * y + m[5];
        }
        /* a rectangle stays one under quarter turns and mirrors: its two corners ordered
         * again (the outputs take the first as the top left) */
        if (kind == DL_RECT && npts == 2) {
            double x0 = fmin(p[0], p[2]), x1 = fmax(p[0], p[2]);
            double y0 = fmin(p[1], p[3]), y1 = fmax(p[1], p[3]);
            p[0] = x0, p[1] = y0, p[2] = x1, p[3] = y1;
        }
    }
    c->npts += npts;
    return it;
}

void hl_draw_set_transform(hl_draw *c, const double m[6])
{
    c->has_xf = m != NULL;
    if (m)
        memcpy(c->xf, m, sizeof c->xf);
}

static hl_stroke stroke_or_none(const hl_stroke *s)
{
    hl_stroke none = {HL_NONE, 0.0, 0.0, 0.0};
    return s ? *s : none;
}

void hl_draw_line(hl_draw *c, double x0, double y0, double x1, double y1, const hl_stroke *s)
{
    double xy[4] = {x0, y0, x1, y1};
    dl_item *it = add_item(c, DL_LINE, xy, 2);
    if (it)
        it->stroke = stroke_or_none(s);
}

void hl_draw_polyline(hl_draw *c, const double *xy, size_t n, const hl_stroke *s)
{
    if (n < 2)
        return;
    dl_item *it = add_item(c, DL_POLYLINE, xy, n);
    if (it)
        it->stroke = stroke_or_none(s);
}

void hl_draw_polygon(hl_draw *c, const double *xy, size_t n, hl_color fill,
                     const hl_stroke *s)
{
    if (n < 3)
        return;
    dl_item *it = add_item(c, DL_POLYGON, xy, n);
    if (it) {
        it->fill = fill;
        it->stroke = stroke_or_none(s);
    }
}

void hl_draw_rect(hl_draw *c, double x, double y, double w, double h, hl_color fill,
                  const hl_stroke *s)
{
    double xy[4] = {x, y, x + w, y + h};
    dl_item *it = add_item(c, DL_RECT, xy, 2);
    if (it) {
        it->fill = fill;
        it->stroke = stroke_or_none(s);
    }
}

void hl_draw_circle(hl_draw *c, double cx, double cy, double r, hl_color fill,
                    const hl_stroke *s)
{
    double xy[2] = {cx, cy};
    dl_item *it = add_item(c, DL_CIRCLE, xy, 1);
    if (it) {
        it->fill = fill;
        it->stroke = stroke_or_none(s);
        it->r = r;
    }
}

void hl_draw_text(hl_draw *c, double x, double y, const char *utf8, const hl_text_style *t)
{
    if (!utf8 || !*utf8)
        return;
    char *s = hl_strdup(utf8);
    if (!s) {
        c->nomem = 1;
        return;
    }
    double xy[2] = {x, y};
    dl_item *it = add_item(c, DL_TEXT, xy, 1);
    if (!it) {
        free(s);
        return;
    }
    it->text = s;
    it->ts = *t;
}

unsigned long hl_draw_utf8_next(const char **s)
{
    const unsigned char *p = (const unsigned char *)*s;
    unsigned long cp;
    int extra;
    if (p[0] < 0x80) {
        cp = p[0];
        extra = 0;
    } else if ((p[0] & 0xE0) == 0xC0) {
        cp = p[0] & 0x1Fu;
        extra = 1;
    } else if ((p[0] & 0xF0) == 0xE0) {
        cp = p[0] & 0x0Fu;
        extra = 2;
    } else if ((p[0] & 0xF8) == 0xF0) {
        cp = p[0] & 0x07u;
        extra = 3;
    } else {
        *s += 1;
        return 0xFFFDu;
    }
    for (int k = 1; k <= extra; k++) {
        if ((p[k] & 0xC0) != 0x80) {
            *s += k;
            return 0xFFFDu;
        }
        cp = (cp << 6) | (p[k] & 0x3Fu);
    }
    *s += extra + 1;
    return cp;
}

double hl_draw_text_width(const hl_draw *c, const char *utf8, double size)
{
    /* Unhinted advances in font units, so the width scales exactly with size and does
     * not depend on the size last set on the face. */
    double units = 0.0;
    const char *p = utf8;
    while (p && *p) {
        unsigned long cp = hl_draw_utf8_next(&p);
        FT_UInt gi = FT_Get_Char_Index(c->face, cp);
        FT_Fixed adv = 0;
        if (FT_Get_Advance(c->face, gi, FT_LOAD_NO_SCALE, &adv) == 0)
            units += (double)adv;
    }
    return units * size / (double)c->face->units_per_EM;
}

double hl_draw_ascender(const hl_draw *c, double size)
{
    return (double)c->face->ascender * size / (double)c->face->units_per_EM;
}

double hl_draw_descender(const hl_draw *c, double size)
{
    return -(double)c->face->descender * size / (double)c->face->units_per_EM;
}

double hl_draw_baseline_offset(const hl_draw *c, hl_valign v, double size)
{
    switch (v) {
    case HL_VALIGN_BASELINE:
        return 0.0;
    case HL_VALIGN_MIDDLE:
        /* DejaVu Sans capital height is 0.729 em: centre capitals and digits on y. */
        return 0.3645 * size;
    case HL_VALIGN_TOP:
        return hl_draw_ascender(c, size);
    case HL_VALIGN_BOTTOM:
        return -hl_draw_descender(c, size);
    }
    return 0.0;
}

double hl_draw_align_offset(hl_halign h, double w)
{
    switch (h) {
    case HL_ALIGN_LEFT:
        return 0.0;
    case HL_ALIGN_CENTER:
        return -0.5 * w;
    case HL_ALIGN_RIGHT:
        return -w;
    }
    return 0.0;
}

int hl_draw_parse_size(const char *s, int *w, int *h)
{
    char *end = NULL;
    long a = strtol(s, &end, 10);
    if (end == s || (*end != 'x' && *end != 'X'))
        return 0;
    const char *t = end + 1;
    long b = strtol(t, &end, 10);
    if (end == t || *end || a < 100 || b < 100 || a > 8192 || b > 8192)
        return 0;
    *w = (int)a;
    *h = (int)b;
    return 1;
}

int hl_draw_format_of(const char *path)
{
    size_t n = strlen(path);
    if (n >= 4 && strcasecmp(path + n - 4, ".png") == 0)
        return 'p';
    if (n >= 4 && strcasecmp(path + n - 4, ".svg") == 0)
        return 's';
    return 0;
}

hl_status hl_draw_write(const hl_draw *c, const char *path, hl_diag *d)
{
    switch (hl_draw_format_of(path)) {
    case 'p':
        return hl_draw_write_png(c, path, d);
    case 's':
        return hl_draw_write_svg(c, path, d);
    default:
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, 0),
                             "unknown image format: the output file name must end in .png "
                             "or .svg");
    }
}
