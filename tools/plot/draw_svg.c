/* hoplite drawing layer — SVG output (draw.h): one element per recorded call.
 * Polylines are <path> elements (one per call, pieces split by non-finite points become
 * subpaths "M ... L ... M ..." of the same path), lines <line>, polygons <polygon>. Text is
 * placed at its computed baseline with text-anchor, so the layout matches the PNG. */
#include "draw_priv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/results.h>

/* A coordinate with at most 2 decimals, trailing zeros dropped ("12.5", "3"). */
static void num(FILE *f, double v)
{
    char buf[48];
    if (!isfinite(v))
        v = 0.0;
    snprintf(buf, sizeof buf, "%.2f", v);
    char *dot = strchr(buf, '.');
    if (dot) {
        char *e = buf + strlen(buf) - 1;
        while (e > dot && *e == '0')
            *e-- = '\0';
        if (e == dot)
            *e = '\0';
    }
    if (strcmp(buf, "-0") == 0)
        strcpy(buf, "0");
    fputs(buf, f);
}

/* ' name="number"' */
static void num_attr(FILE *f, const char *name, double v)
{
    fprintf(f, " %s=\"", name);
    num(f, v);
    fputc('"', f);
}

static void color_attr(FILE *f, const char *attr, hl_color c)
{
    if (c.a == 0) {
        fprintf(f, " %s=\"none\"", attr);
        return;
    }
    fprintf(f, " %s=\"#%02x%02x%02x\"", attr, c.r, c.g, c.b);
    if (c.a != 255)
        fprintf(f, " %s-opacity=\"%.3f\"", attr, c.a / 255.0);
}

static void stroke_attrs(FILE *f, const hl_stroke *s)
{
    color_attr(f, "stroke", s->color);
    if (s->color.a == 0)
        return;
    num_attr(f, "stroke-width", s->width);
    if (s->dash_on > 0.0 && s->dash_off > 0.0) {
        fputs(" stroke-dasharray=\"", f);
        num(f, s->dash_on);
        fputs(",", f);
        num(f, s->dash_off);
        fputs("\"", f);
    }
}

static void escaped(FILE *f, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<':
            fputs("&lt;", f);
            break;
        case '>':
            fputs("&gt;", f);
            break;
        case '&':
            fputs("&amp;", f);
            break;
        case '"':
            fputs("&quot;", f);
            break;
        default:
            /* Control characters cannot appear in XML 1.0 text. */
            if ((unsigned char)*s >= 0x20 || *s == '\t')
                fputc(*s, f);
        }
    }
}

static void class_attr(FILE *f, const hl_draw *c, const dl_item *it)
{
    if (it->cls >= 0) {
        fputs(" class=\"", f);
        escaped(f, c->classes[it->cls]);
        fputs("\"", f);
    }
}

static void write_item(FILE *f, const hl_draw *c, const dl_item *it)
{
    const double *p = c->pts + 2 * it->first;
    switch (it->kind) {
    case DL_LINE:
        fputs("<line", f);
        class_attr(f, c, it);
        num_attr(f, "x1", p[0]);
        num_attr(f, "y1", p[1]);
        num_attr(f, "x2", p[2]);
        num_attr(f, "y2", p[3]);
        stroke_attrs(f, &it->stroke);
        fputs("/>\n", f);
        break;
    case DL_POLYLINE: {
        fputs("<path", f);
        class_attr(f, c, it);
        fputs(" fill=\"none\"", f);
        stroke_attrs(f, &it->stroke);
        fputs(" stroke-linejoin=\"round\" d=\"", f);
        int pen = 0;
        for (size_t i = 0; i < it->npts; i++) {
            double x = p[2 * i], y = p[2 * i + 1];
            if (!isfinite(x) || !isfinite(y)) {
                pen = 0;
                continue;
            }
            fputs(pen ? " L" : (i ? " M" : "M"), f);
            num(f, x);
            fputc(' ', f);
            num(f, y);
            pen = 1;
        }
        fputs("\"/>\n", f);
        break;
    }
    case DL_POLYGON:
        fputs("<polygon", f);
        class_attr(f, c, it);
        color_attr(f, "fill", it->fill);
        stroke_attrs(f, &it->stroke);
        fputs(" fill-rule=\"evenodd\" points=\"", f);
        for (size_t i = 0; i < it->npts; i++) {
            if (i)
                fputc(' ', f);
            num(f, p[2 * i]);
            fputc(',', f);
            num(f, p[2 * i + 1]);
        }
        fputs("\"/>\n", f);
        break;
    case DL_RECT:
        fputs("<rect", f);
        class_attr(f, c, it);
        num_attr(f, "x", fmin(p[0], p[2]));
        num_attr(f, "y", fmin(p[1], p[3]));
        num_attr(f, "width", fabs(p[2] - p[0]));
        num_attr(f, "height", fabs(p[3] - p[1]));
        color_attr(f, "fill", it->fill);
        stroke_attrs(f, &it->stroke);
        fputs("/>\n", f);
        break;
    case DL_CIRCLE:
        fputs("<circle", f);
        class_attr(f, c, it);
        num_attr(f, "cx", p[0]);
        num_attr(f, "cy", p[1]);
        num_attr(f, "r", it->r);
        color_attr(f, "fill", it->fill);
        stroke_attrs(f, &it->stroke);
        fputs("/>\n", f);
        break;
    case DL_TEXT: {
        static const char *const anchors[] = {"start", "middle", "end"};
        double dy = hl_draw_baseline_offset(c, it->ts.valign, it->ts.size);
        fputs("<text", f);
        class_attr(f, c, it);
        num_attr(f, "x", p[0]);
        num_attr(f, "y", p[1] + dy);
        fputs(" font-family=\"DejaVu Sans, Verdana, sans-serif\"", f);
        num_attr(f, "font-size", it->ts.size);
        fprintf(f, " text-anchor=\"%s\"", anchors[it->ts.halign]);
        color_attr(f, "fill", it->ts.color);
        if (it->ts.angle != 0.0) {
            /* SVG rotates clockwise for positive angles (y down): negate. */
            fputs(" transform=\"rotate(", f);
            num(f, -it->ts.angle);
            fputc(' ', f);
            num(f, p[0]);
            fputc(' ', f);
            num(f, p[1]);
            fputs(")\"", f);
        }
        fputc('>', f);
        escaped(f, it->text);
        fputs("</text>\n", f);
        break;
    }
    }
}

hl_status hl_draw_write_svg(const hl_draw *c, const char *path, hl_diag *d)
{
    if (c->nomem)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                             "out of memory while drawing; nothing was written");
    hl_out_file o;
    hl_status s = hl_out_open(&o, path, NULL, d);
    if (s != HL_OK)
        return s;
    FILE *f = o.f;
    fprintf(f,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" "
            "height=\"%d\" viewBox=\"0 0 %d %d\">\n",
            c->width, c->height, c->width, c->height);
    fprintf(f, "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\"", c->width, c->height);
    color_attr(f, "fill", c->background);
    fputs("/>\n", f);
    for (size_t i = 0; i < c->nitems; i++)
        write_item(f, c, &c->items[i]);
    fputs("</svg>\n", f);
    return hl_out_commit(&o, d);
}

size_t hl_draw_count(const hl_draw *c)
{
    return c->nitems;
}

hl_status hl_draw_svg_items(const hl_draw *c, size_t first, size_t last, char **out,
                            size_t *len, hl_diag *d)
{
    *out = NULL;
    if (c->nomem)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory while drawing");
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    if (!f)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    for (size_t i = first; i < last && i < c->nitems; i++)
        write_item(f, c, &c->items[i]);
    if (fclose(f) != 0 || !buf) {
        free(buf);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    *out = buf;
    if (len)
        *len = n;
    return HL_OK;
}
