/* hoplite drawing layer — raster output through OSMesa (legacy OpenGL 1.x/2.x calls) and
 * PNG through libpng (draw.h).
 *
 * The display list is drawn into an offscreen RGBA buffer HL_DRAW_SUPERSAMPLE times the
 * canvas size in each direction, then box-filtered down to the canvas size (antialiasing
 * that does not depend on the GL implementation's multisampling). Geometry:
 *   - strokes are quads per segment plus discs at the joints and ends (round joins/caps);
 *     translucent strokes go through the stencil buffer so that overlapping pieces of one
 *     stroke are blended once;
 *   - filled polygons use the stencil even-odd method (fan into the stencil with INVERT,
 *     then cover), so concave polygons fill correctly;
 *   - text strings are rasterised by FreeType into one 8-bit coverage bitmap, uploaded as
 *     an alpha texture and drawn as a quad (rotated by GL when the angle is not 0).
 * The PNG has no time, text or gamma chunk: the same display list gives the same bytes.
 */
/* glBlendFuncSeparate is OpenGL 1.4: declared by gl.h only with prototypes enabled. */
#define GL_GLEXT_PROTOTYPES 1
#include "draw_priv.h"

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/results.h>

#define SS HL_DRAW_SUPERSAMPLE

static const double PI = 3.14159265358979323846;

static void gl_color(hl_color c)
{
    glColor4ub(c.r, c.g, c.b, c.a);
}

/* Segments for a circle of radius r canvas px (about one per 1.5 supersampled px of
 * circumference, 12..96). */
static int circle_segments(double r)
{
    double n = ceil(2.0 * PI * r * SS / 6.0);
    if (n < 12.0)
        n = 12.0;
    if (n > 96.0)
        n = 96.0;
    return (int)n;
}

static void disc(double cx, double cy, double r)
{
    int n = circle_segments(r);
    glBegin(GL_TRIANGLE_FAN);
    glVertex2d(cx, cy);
    for (int k = 0; k <= n; k++) {
        double a = 2.0 * PI * (double)k / (double)n;
        glVertex2d(cx + r * cos(a), cy + r * sin(a));
    }
    glEnd();
}

/* One solid piece of a stroke: points (x, y) pairs, all finite, n >= 1. */
static void stroke_piece(const double *p, size_t n, double w)
{
    double h = 0.5 * w;
    glBegin(GL_TRIANGLES);
    for (size_t i = 0; i + 1 < n; i++) {
        double x0 = p[2 * i], y0 = p[2 * i + 1], x1 = p[2 * i + 2], y1 = p[2 * i + 3];
        double dx = x1 - x0, dy = y1 - y0, len = hypot(dx, dy);
        if (len <= 0.0)
            continue;
        double nx = -dy / len * h, ny = dx / len * h;
        glVertex2d(x0 + nx, y0 + ny);
        glVertex2d(x1 + nx, y1 + ny);
        glVertex2d(x1 - nx, y1 - ny);
        glVertex2d(x0 + nx, y0 + ny);
        glVertex2d(x1 - nx, y1 - ny);
        glVertex2d(x0 - nx, y0 - ny);
    }
    glEnd();
    /* Round joins and caps; skipped for hairlines where they would not show. */
    if (w * SS >= 2.0)
        for (size_t i = 0; i < n; i++)
            disc(p[2 * i], p[2 * i + 1], h);
}

/* Dash state along one stroke: a small buffer of the current dash's points (flushed with
 * one point of overlap when full), whether the pen is down and how far into the current
 * on/off stretch it is (px). */
typedef struct dash_pen {
    const hl_stroke *s;
    double buf[2 * 64];
    size_t nb;
    int on;
    double phase;
} dash_pen;

static void pen_add(dash_pen *d, double x, double y)
{
    if (d->nb == 64) {
        stroke_piece(d->buf, d->nb, d->s->width);
        d->buf[0] = d->buf[2 * 63];
        d->buf[1] = d->buf[2 * 63 + 1];
        d->nb = 1;
    }
    d->buf[2 * d->nb] = x;
    d->buf[2 * d->nb + 1] = y;
    d->nb++;
}

/* Walk the pen from its last point to (x1, y1), cutting dashes. */
static void pen_walk(dash_pen *d, double x0, double y0, double x1, double y1)
{
    double len = hypot(x1 - x0, y1 - y0), done = 0.0;
    while (done < len) {
        double stretch = d->on ? d->s->dash_on : d->s->dash_off;
        double stepd = fmin(stretch - d->phase, len - done);
        done += stepd;
        d->phase += stepd;
        double fx = x0 + (x1 - x0) * done / len, fy = y0 + (y1 - y0) * done / len;
        if (d->on)
            pen_add(d, fx, fy);
        if (d->phase >= stretch) {
            if (d->on && d->nb >= 2)
                stroke_piece(d->buf, d->nb, d->s->width);
            d->on = !d->on;
            d->phase = 0.0;
            d->nb = 0;
            if (d->on)
                pen_add(d, fx, fy);
        }
    }
}

/* Draw the stroke of points p[0..n) (non-finite points split it), dashed when asked. */
static void stroke_geometry(const double *p, size_t n, const hl_stroke *s)
{
    int dashed = s->dash_on > 0.0 && s->dash_off > 0.0;
    size_t i = 0;
    while (i < n) {
        while (i < n && !(isfinite(p[2 * i]) && isfinite(p[2 * i + 1])))
            i++;
        size_t j = i;
        while (j < n && isfinite(p[2 * j]) && isfinite(p[2 * j + 1]))
            j++;
        if (j > i && !dashed) {
            stroke_piece(p + 2 * i, j - i, s->width);
        } else if (j > i) {
            dash_pen d;
            d.s = s;
            d.nb = 0;
            d.on = 1;
            d.phase = 0.0;
            pen_add(&d, p[2 * i], p[2 * i + 1]);
            for (size_t k = i + 1; k < j; k++)
                pen_walk(&d, p[2 * k - 2], p[2 * k - 1], p[2 * k], p[2 * k + 1]);
            if (d.on && d.nb >= 2)
                stroke_piece(d.buf, d.nb, s->width);
        }
        i = j;
    }
}

/* Stroke with a translucent colour blended once per pixel: draw where the stencil is 0
 * and mark it, then clear the marks by drawing the same geometry again. */
static void stroke(const double *p, size_t n, const hl_stroke *s)
{
    if (s->color.a == 0 || !(s->width > 0.0))
        return;
    gl_color(s->color);
    if (s->color.a == 255) {
        stroke_geometry(p, n, s);
        return;
    }
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    stroke_geometry(p, n, s);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glStencilFunc(GL_ALWAYS, 0, 0xFF);
    glStencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
    stroke_geometry(p, n, s);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDisable(GL_STENCIL_TEST);
}

static void fill_polygon(const double *p, size_t n, hl_color fill)
{
    if (fill.a == 0)
        return;
    double x0 = p[0], y0 = p[1], x1 = p[0], y1 = p[1];
    for (size_t i = 1; i < n; i++) {
        x0 = fmin(x0, p[2 * i]);
        x1 = fmax(x1, p[2 * i]);
        y0 = fmin(y0, p[2 * i + 1]);
        y1 = fmax(y1, p[2 * i + 1]);
    }
    glEnable(GL_STENCIL_TEST);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glStencilFunc(GL_ALWAYS, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
    glBegin(GL_TRIANGLE_FAN);
    for (size_t i = 0; i < n; i++)
        glVertex2d(p[2 * i], p[2 * i + 1]);
    glEnd();
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    /* Cover: paint where the stencil is odd (non-zero after INVERTs), clearing it. */
    glStencilFunc(GL_NOTEQUAL, 0, 0xFF);
    glStencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
    gl_color(fill);
    glRectd(x0 - 1.0, y0 - 1.0, x1 + 1.0, y1 + 1.0);
    glDisable(GL_STENCIL_TEST);
}

/* Rasterise utf8 at `px` device pixels into a coverage bitmap; *ox is the pen start
 * column, *base the baseline row. Returns NULL on allocation failure or empty text. */
static unsigned char *text_bitmap(FT_Face face, const char *utf8, double px, int *bw,
                                  int *bh, int *ox, int *base)
{
    if (FT_Set_Char_Size(face, 0, (FT_F26Dot6)lround(px * 64.0), 72, 72) != 0)
        return NULL;
    double em = (double)face->units_per_EM;
    double asc = (double)face->ascender * px / em, desc = -(double)face->descender * px / em;
    double width = 0.0;
    for (const char *q = utf8; *q;) {
        FT_UInt gi = FT_Get_Char_Index(face, hl_draw_utf8_next(&q));
        FT_Fixed adv = 0;
        if (FT_Get_Advance(face, gi, FT_LOAD_NO_SCALE, &adv) == 0)
            width += (double)adv * px / em;
    }
    int pad = (int)ceil(px * 0.5) + 2; /* glyphs may overhang their advance box */
    *ox = pad;
    *base = (int)ceil(asc) + pad;
    *bw = (int)ceil(width) + 2 * pad;
    *bh = (int)ceil(asc + desc) + 2 * pad;
    unsigned char *bm = calloc((size_t)*bw * (size_t)*bh, 1);
    if (!bm)
        return NULL;
    double pen = 0.0;
    for (const char *q = utf8; *q;) {
        FT_UInt gi = FT_Get_Char_Index(face, hl_draw_utf8_next(&q));
        FT_Fixed adv = 0;
        FT_Get_Advance(face, gi, FT_LOAD_NO_SCALE, &adv);
        if (FT_Load_Glyph(face, gi, FT_LOAD_NO_HINTING | FT_LOAD_RENDER) == 0) {
            FT_Bitmap *g = &face->glyph->bitmap;
            int gx = *ox + (int)lround(pen) + face->glyph->bitmap_left;
            int gy = *base - face->glyph->bitmap_top;
            for (unsigned r = 0; r < g->rows; r++) {
                int y = gy + (int)r;
                if (y < 0 || y >= *bh)
                    continue;
                for (unsigned k = 0; k < g->width; k++) {
                    int x = gx + (int)k;
                    if (x < 0 || x >= *bw)
                        continue;
                    unsigned v = g->buffer[(int)r * g->pitch + (int)k];
                    unsigned char *dst = &bm[(size_t)y * (size_t)*bw + (size_t)x];
                    unsigned sum = *dst + v;
                    *dst = (unsigned char)(sum > 255 ? 255 : sum);
                }
            }
        }
        pen += (double)adv * px / em;
    }
    return bm;
}

static int draw_text(const hl_draw *c, const dl_item *it)
{
    const double *p = c->pts + 2 * it->first;
    double px = it->ts.size * SS;
    int bw, bh, ox, base;
    unsigned char *bm = text_bitmap(c->face, it->text, px, &bw, &bh, &ox, &base);
    if (!bm)
        return 0;
    double w = hl_draw_text_width(c, it->text, it->ts.size);
    /* Pen start relative to the anchor, canvas px, in the text's own (unrotated) frame. */
    double sx = hl_draw_align_offset(it->ts.halign, w);
    double sy = hl_draw_baseline_offset(c, it->ts.valign, it->ts.size);
    double angle = fmod(it->ts.angle, 360.0);
    int axis_aligned = fmod(fabs(angle), 90.0) == 0.0;

    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    GLint filter = axis_aligned ? GL_NEAREST : GL_LINEAR;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA, bw, bh, 0, GL_ALPHA, GL_UNSIGNED_BYTE, bm);
    free(bm);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glEnable(GL_TEXTURE_2D);

    glMatrixMode(GL_MODELVIEW);
    glPushMatrix();
    /* Snap the anchor to the supersampled grid so axis-aligned text maps texel to pixel. */
    double axp = round(p[0] * SS) / SS, ayp = round(p[1] * SS) / SS;
    glTranslated(axp, ayp, 0.0);
    /* y points down: a counter-clockwise angle on screen is a negative GL rotation. */
    glRotated(-angle, 0.0, 0.0, 1.0);
    double qx = round(sx * SS - ox) / SS, qy = round(sy * SS - base) / SS;
    double qw = bw / (double)SS, qh = bh / (double)SS;
    gl_color(it->ts.color);
    glBegin(GL_QUADS);
    glTexCoord2d(0.0, 0.0);
    glVertex2d(qx, qy);
    glTexCoord2d(1.0, 0.0);
    glVertex2d(qx + qw, qy);
    glTexCoord2d(1.0, 1.0);
    glVertex2d(qx + qw, qy + qh);
    glTexCoord2d(0.0, 1.0);
    glVertex2d(qx, qy + qh);
    glEnd();
    glPopMatrix();
    glDisable(GL_TEXTURE_2D);
    glDeleteTextures(1, &tex);
    return 1;
}

static int draw_item(const hl_draw *c, const dl_item *it)
{
    const double *p = c->pts + 2 * it->first;
    switch (it->kind) {
    case DL_LINE:
    case DL_POLYLINE:
        stroke(p, it->npts, &it->stroke);
        break;
    case DL_POLYGON: {
        fill_polygon(p, it->npts, it->fill);
        if (it->stroke.color.a) {
            /* Closed outline: the points and the first again. */
            double *q = malloc(2 * (it->npts + 1) * sizeof *q);
            if (!q)
                return 0;
            memcpy(q, p, 2 * it->npts * sizeof *q);
            q[2 * it->npts] = p[0];
            q[2 * it->npts + 1] = p[1];
            stroke(q, it->npts + 1, &it->stroke);
            free(q);
        }
        break;
    }
    case DL_RECT: {
        double x0 = p[0], y0 = p[1], x1 = p[2], y1 = p[3];
        if (it->fill.a) {
            gl_color(it->fill);
            glRectd(x0, y0, x1, y1);
        }
        double q[10] = {x0, y0, x1, y0, x1, y1, x0, y1, x0, y0};
        stroke(q, 5, &it->stroke);
        break;
    }
    case DL_CIRCLE: {
        if (it->fill.a) {
            gl_color(it->fill);
            disc(p[0], p[1], it->r);
        }
        if (it->stroke.color.a) {
            int n = circle_segments(it->r);
            double *q = malloc(2 * ((size_t)n + 1) * sizeof *q);
            if (!q)
                return 0;
            for (int k = 0; k <= n; k++) {
                double a = 2.0 * PI * (double)k / (double)n;
                q[2 * k] = p[0] + it->r * cos(a);
                q[2 * k + 1] = p[1] + it->r * sin(a);
            }
            stroke(q, (size_t)n + 1, &it->stroke);
            free(q);
        }
        break;
    }
    case DL_TEXT:
        return draw_text(c, it);
    }
    return 1;
}

hl_status hl_draw_raster(const hl_draw *c, unsigned char **rgba, hl_diag *d)
{
    *rgba = NULL;
    if (c->nomem)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory while drawing");
    int W = c->width * SS, H = c->height * SS;
    unsigned char *big = malloc((size_t)W * (size_t)H * 4);
    unsigned char *out = malloc((size_t)c->width * (size_t)c->height * 4);
    if (!big || !out) {
        free(big);
        free(out);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                             "out of memory for a %dx%d image", c->width, c->height);
    }
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 8, 0, NULL);
    if (!ctx || !OSMesaMakeCurrent(ctx, big, GL_UNSIGNED_BYTE, W, H)) {
        if (ctx)
            OSMesaDestroyContext(ctx);
        free(big);
        free(out);
        return hl_diag_error(d, HL_ERR_INTERNAL, hl_where_none(),
                             "cannot create an offscreen OpenGL context (OSMesa) for a "
                             "%dx%d image",
                             c->width, c->height);
    }
    /* Row 0 of the buffer is the top row of the image. */
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    glViewport(0, 0, W, H);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0.0, (double)c->width, (double)c->height, 0.0, -1.0, 1.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_DITHER);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glClearColor(c->background.r / 255.0f, c->background.g / 255.0f,
                 c->background.b / 255.0f, c->background.a / 255.0f);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    int ok = 1;
    for (size_t i = 0; i < c->nitems && ok; i++)
        ok = draw_item(c, &c->items[i]);
    glFinish();
    /* Unbind first: the context's framebuffer is released with it. */
    OSMesaMakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx);
    if (!ok) {
        free(big);
        free(out);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory while drawing");
    }
    /* Box filter SS x SS -> 1, rounding to nearest. */
    const unsigned n2 = SS * SS;
    for (int y = 0; y < c->height; y++)
        for (int x = 0; x < c->width; x++)
            for (int k = 0; k < 4; k++) {
                unsigned sum = 0;
                for (int j = 0; j < SS; j++) {
                    const unsigned char *row = big + ((size_t)(y * SS + j) * (size_t)W) * 4;
                    for (int i = 0; i < SS; i++)
                        sum += row[(size_t)(x * SS + i) * 4 + (size_t)k];
                }
                out[((size_t)y * (size_t)c->width + (size_t)x) * 4 + (size_t)k] =
                    (unsigned char)((sum + n2 / 2) / n2);
            }
    free(big);
    *rgba = out;
    return HL_OK;
}

/* libpng reports errors through longjmp; the message is kept for the diag entry. */
typedef struct png_err {
    jmp_buf jb;
    char text[200];
} png_err;

static void on_png_error(png_structp png, png_const_charp msg)
{
    png_err *e = png_get_error_ptr(png);
    snprintf(e->text, sizeof e->text, "%s", msg ? msg : "libpng error");
    longjmp(e->jb, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* Kept out of write_png so that no local of that function changes after setjmp. */
static int png_encode(FILE *f, const unsigned char *rgba, int w, int h, int alpha,
                      png_err *e)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, e, on_png_error,
                                              on_png_warning);
    if (!png) {
        snprintf(e->text, sizeof e->text, "out of memory");
        return 0;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        snprintf(e->text, sizeof e->text, "out of memory");
        return 0;
    }
    if (setjmp(e->jb)) {
        png_destroy_write_struct(&png, &info);
        return 0;
    }
    png_init_io(png, f);
    png_set_compression_level(png, 9);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8,
                 alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    if (!alpha)
        png_set_filler(png, 0, PNG_FILLER_AFTER); /* drop the 4th byte of each pixel */
    for (int y = 0; y < h; y++)
        png_write_row(png, rgba + (size_t)y * (size_t)w * 4);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return 1;
}

hl_status hl_draw_write_png(const hl_draw *c, const char *path, hl_diag *d)
{
    unsigned char *rgba = NULL;
    hl_status s = hl_draw_raster(c, &rgba, d);
    if (s != HL_OK)
        return s;
    hl_out_file o;
    s = hl_out_open(&o, path, NULL, d);
    if (s != HL_OK) {
        free(rgba);
        return s;
    }
    png_err e;
    memset(&e, 0, sizeof e);
    int ok = png_encode(o.f, rgba, c->width, c->height, c->background.a != 255, &e);
    free(rgba);
    if (!ok) {
        hl_out_abort(&o);
        return hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0),
                             "cannot write the PNG image (%s); nothing was written", e.text);
    }
    return hl_out_commit(&o, d);
}
