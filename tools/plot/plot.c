/* hoplite plots — panels, axes, ticks and legends (plot.h). */
#include <hoplite/plot.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A ten-colour palette of well separated hues (the "tab10" set of matplotlib). */
static const hl_color PALETTE[10] = {
    {31, 119, 180, 255}, {214, 39, 40, 255},  {44, 160, 44, 255},   {255, 127, 14, 255},
    {148, 103, 189, 255}, {140, 86, 75, 255}, {227, 119, 194, 255}, {127, 127, 127, 255},
    {188, 189, 34, 255},  {23, 190, 207, 255},
};

static const hl_color INK = {0, 0, 0, 255};
static const hl_color GRID = {225, 225, 225, 255};

hl_color hl_plot_color(int i)
{
    if (i < 0)
        i = -i;
    return PALETTE[i % 10];
}

void hl_plot_ticks(double lo, double hi, int target, double *first, double *step, int *n)
{
    if (target < 1)
        target = 1;
    double raw = (hi - lo) / target;
    double mag = pow(10.0, floor(log10(raw)));
    double f = raw / mag;
    double s = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
    s *= mag;
    /* A small tolerance keeps a bound that is a multiple of the step from adding a tick
     * through rounding (0.30000000000000004 / 0.1). */
    double a = floor(lo / s + 1e-9), b = ceil(hi / s - 1e-9);
    *first = a * s;
    *step = s;
    *n = (int)(b - a) + 1;
}

/* Tick label text: enough decimals for the step, "%g" for very large or small values. */
static void tick_label(char *buf, size_t n, double v, double step)
{
    if (fabs(v) < step * 1e-9)
        v = 0.0;
    double big = fmax(fabs(v), step);
    if (big >= 1e6 || step < 1e-4) {
        snprintf(buf, n, "%.4g", v);
        return;
    }
    int dec = (int)ceil(-log10(step) - 1e-9);
    if (dec < 0)
        dec = 0;
    snprintf(buf, n, "%.*f", dec, v);
}

/* Finite range of the series' x (which = 0) or y (which = 1) values; 0 when none. */
static int series_range(const hl_plot_series *s, size_t ns, int which, double *lo, double *hi)
{
    int any = 0;
    for (size_t k = 0; k < ns; k++)
        for (size_t i = 0; i < s[k].n; i++) {
            double x = s[k].x[i], y = s[k].y[i];
            if (!isfinite(x) || !isfinite(y))
                continue;
            double v = which ? y : x;
            if (!any || v < *lo)
                *lo = v;
            if (!any || v > *hi)
                *hi = v;
            any = 1;
        }
    return any;
}

/* Widen a degenerate range so that a constant trace sits in the middle of its axis. */
static void widen(double *lo, double *hi)
{
    if (*hi > *lo)
        return;
    double pad = *lo == 0.0 ? 1.0 : fabs(*lo) * 0.1;
    *lo -= pad;
    *hi += pad;
}

typedef struct fig {
    hl_draw *c;
    double fs;   /* base font size, px */
    double lw;   /* trace width, px */
} fig;

static void axis_label_text(char *buf, size_t n, const char *name, const char *unit)
{
    if (unit && *unit)
        snprintf(buf, n, "%s%s[%s]", name ? name : "", name && *name ? " " : "", unit);
    else
        snprintf(buf, n, "%s", name ? name : "");
}

/* Count the points of a panel inside a rectangle (canvas px). */
static size_t points_in(const hl_plot_panel *p, const hl_plot_axes *a, double x0, double y0,
                        double x1, double y1)
{
    size_t count = 0;
    double sx = (a->right - a->left) / (a->xmax - a->xmin);
    double sy = (a->bottom - a->top) / (a->ymax - a->ymin);
    for (size_t k = 0; k < p->nseries; k++) {
        const hl_plot_series *s = &p->series[k];
        for (size_t i = 0; i < s->n; i++) {
            double px = a->left + (s->x[i] - a->xmin) * sx;
            double py = a->top + (a->ymax - s->y[i]) * sy;
            count += px >= x0 && px <= x1 && py >= y0 && py <= y1;
        }
    }
    return count;
}

static void draw_legend(fig *g, const hl_plot_panel *p, const hl_plot_axes *a,
                        const int *colors)
{
    double fs = g->fs * 0.9, row = fs * 1.35, swatch = fs * 2.2, pad = fs * 0.5;
    double w = 0.0;
    size_t rows = 0;
    for (size_t k = 0; k < p->nseries; k++) {
        const char *l = p->series[k].label;
        if (!l || !*l)
            continue;
        w = fmax(w, hl_draw_text_width(g->c, l, fs));
        rows++;
    }
    if (rows == 0)
        return;
    double bw = pad * 3 + swatch + w, bh = pad * 2 + row * (double)rows;
    double m = fs * 0.6;
    /* Corners: top-right, top-left, bottom-right, bottom-left; the first with the fewest
     * points under the box wins. */
    double cx[4] = {a->right - m - bw, a->left + m, a->right - m - bw, a->left + m};
    double cy[4] = {a->top + m, a->top + m, a->bottom - m - bh, a->bottom - m - bh};
    size_t best = 0, bestn = (size_t)-1;
    for (size_t i = 0; i < 4; i++) {
        /* Points just outside the box count too: a line there would touch it. */
        size_t n = points_in(p, a, cx[i] - m, cy[i] - m, cx[i] + bw + m, cy[i] + bh + m);
        if (n < bestn) {
            bestn = n;
            best = i;
        }
    }
    double x = cx[best], y = cy[best];
    hl_stroke frame = {{160, 160, 160, 255}, 1.0, 0.0, 0.0};
    hl_draw_set_class(g->c, "legend");
    hl_draw_rect(g->c, x, y, bw, bh, (hl_color){255, 255, 255, 230}, &frame);
    size_t r = 0;
    for (size_t k = 0; k < p->nseries; k++) {
        const hl_plot_series *s = &p->series[k];
        if (!s->label || !*s->label)
            continue;
        double ym = y + pad + row * ((double)r + 0.5);
        hl_stroke st = {hl_plot_color(colors[k]), g->lw, 0.0, 0.0};
        if (s->dashed == HL_PLOT_DASHED) {
            st.dash_on = 3.0 * g->lw;
            st.dash_off = 2.0 * g->lw;
        }
        if (s->dashed == HL_PLOT_POINTS)
            hl_draw_circle(g->c, x + pad + swatch / 2, ym, g->lw * 2.0, st.color, NULL);
        else
            hl_draw_line(g->c, x + pad, ym, x + pad + swatch, ym, &st);
        hl_text_style ts = {fs, INK, HL_ALIGN_LEFT, HL_VALIGN_MIDDLE, 0.0};
        hl_draw_text(g->c, x + 2 * pad + swatch, ym, s->label, &ts);
        r++;
    }
    hl_draw_set_class(g->c, NULL);
}

/* Whether x never decreases (a time series). */
static int monotonic(const double *x, size_t n)
{
    for (size_t i = 1; i < n; i++)
        if (x[i] < x[i - 1])
            return 0;
    return 1;
}

/* Map a series to canvas points in buf; returns the number of points. A time series with
 * many more samples than pixel columns keeps, per column, its first, lowest, highest and
 * last points (in sample order), which draws the same picture from a few points per
 * column; a gap (non-finite value) is kept as a break. */
static size_t map_series(const hl_plot_series *s, const hl_plot_axes *a, double *buf)
{
    double sx = (a->right - a->left) / (a->xmax - a->xmin);
    double sy = (a->bottom - a->top) / (a->ymax - a->ymin);
    size_t m = 0;
    int decimate = s->n > 8 * (size_t)(a->right - a->left) && monotonic(s->x, s->n);
    size_t i = 0;
    while (i < s->n) {
        double x = s->x[i], y = s->y[i];
        if (!isfinite(x) || !isfinite(y)) {
            buf[2 * m] = buf[2 * m + 1] = NAN;
            m++;
            i++;
            continue;
        }
        double col = floor((x - a->xmin) * sx);
        size_t j = i + 1, lo = i, hi = i;
        while (decimate && j < s->n && isfinite(s->x[j]) && isfinite(s->y[j]) &&
               floor((s->x[j] - a->xmin) * sx) == col) {
            if (s->y[j] < s->y[lo])
                lo = j;
            if (s->y[j] > s->y[hi])
                hi = j;
            j++;
        }
        size_t keep[4] = {i, lo < hi ? lo : hi, lo < hi ? hi : lo, j - 1};
        for (size_t k = 0; k < 4; k++) {
            if (k > 0 && keep[k] == keep[k - 1])
                continue;
            buf[2 * m] = a->left + (s->x[keep[k]] - a->xmin) * sx;
            buf[2 * m + 1] = a->top + (a->ymax - s->y[keep[k]]) * sy;
            m++;
        }
        i = j;
    }
    return m;
}

static void draw_series(fig *g, const hl_plot_series *s, const hl_plot_axes *a, int color,
                        double *buf)
{
    size_t m = map_series(s, a, buf);
    hl_stroke st = {hl_plot_color(color), g->lw, 0.0, 0.0};
    if (s->dashed == HL_PLOT_DASHED) {
        st.dash_on = 3.0 * g->lw;
        st.dash_off = 2.0 * g->lw;
    }
    if (s->dashed == HL_PLOT_POINTS) {
        hl_draw_set_class(g->c, "point");
        for (size_t k = 0; k < m; k++)
            if (isfinite(buf[2 * k]) && isfinite(buf[2 * k + 1]))
                hl_draw_circle(g->c, buf[2 * k], buf[2 * k + 1], g->lw * 2.0, st.color, NULL);
        hl_draw_set_class(g->c, NULL);
        return;
    }
    hl_draw_set_class(g->c, "trace");
    if (m == 1)
        hl_draw_circle(g->c, buf[0], buf[1], g->lw * 1.5, st.color, NULL);
    else
        hl_draw_polyline(g->c, buf, m, &st);
    hl_draw_set_class(g->c, NULL);
}

hl_status hl_plot_draw(hl_draw *c, const hl_plot_spec *spec, hl_plot_axes *axes, hl_diag *d)
{
    if (spec->npanels == 0)
        return hl_diag_error(d, HL_ERR_RANGE, hl_where_none(), "nothing to plot: no panels");
    double W = hl_draw_width(c), H = hl_draw_height(c);
    fig g = {c, 0.0, 0.0};
    g.fs = 13.0 * sqrt(W * H / (900.0 * 600.0));
    g.fs = fmin(fmax(g.fs, 9.0), 24.0);
    g.lw = fmax(1.5, g.fs / 8.0);

    /* Shared x range and each panel's y range. */
    double xlo = 0.0, xhi = 0.0;
    int anyx = 0;
    for (size_t p = 0; p < spec->npanels; p++) {
        const hl_plot_panel *pn = &spec->panels[p];
        double lo, hi;
        if (!series_range(pn->series, pn->nseries, 0, &lo, &hi))
            return hl_diag_error(d, HL_ERR_RANGE, hl_where_none(),
                                 "panel %zu (%s) has no finite point to plot", p + 1,
                                 pn->ylabel ? pn->ylabel : "");
        xlo = anyx ? fmin(xlo, lo) : lo;
        xhi = anyx ? fmax(xhi, hi) : hi;
        anyx = 1;
    }
    widen(&xlo, &xhi);

    double title_h = spec->title && *spec->title ? g.fs * 2.2 : g.fs * 1.2;
    double xlabel_h = g.fs * 3.6; /* tick labels and the axis label under the bottom panel */
    double gap = g.fs * 1.2;
    double right = W - g.fs * 1.5;
    double avail = H - title_h - xlabel_h - gap * (double)(spec->npanels - 1);
    double ph = avail / (double)spec->npanels;
    if (ph < 4.0 * g.fs)
        return hl_diag_error(d, HL_ERR_RANGE, hl_where_none(),
                             "the image (%gx%g px) is too small for %zu panels", W, H,
                             spec->npanels);

    /* Ticks first (their labels set the left margin, the same for every panel). */
    int xtarget = (int)fmax(2.0, (right - 100.0) / 90.0);
    double xf, xs;
    int xn;
    hl_plot_ticks(xlo, xhi, xtarget, &xf, &xs, &xn);
    double *yf = malloc(spec->npanels * sizeof *yf), *ys = malloc(spec->npanels * sizeof *ys);
    int *yn = malloc(spec->npanels * sizeof *yn);
    if (!yf || !ys || !yn) {
        free(yf);
        free(ys);
        free(yn);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    double ylab_w = 0.0;
    char buf[64];
    for (size_t p = 0; p < spec->npanels; p++) {
        const hl_plot_panel *pn = &spec->panels[p];
        double lo = 0.0, hi = 0.0;
        series_range(pn->series, pn->nseries, 1, &lo, &hi);
        widen(&lo, &hi);
        int target = (int)fmax(3.0, ph / 45.0);
        hl_plot_ticks(lo, hi, target, &yf[p], &ys[p], &yn[p]);
        for (int k = 0; k < yn[p]; k++) {
            tick_label(buf, sizeof buf, yf[p] + k * ys[p], ys[p]);
            ylab_w = fmax(ylab_w, hl_draw_text_width(c, buf, g.fs));
        }
    }
    double left = g.fs * 2.8 + ylab_w + g.fs * 0.8;

    if (spec->title && *spec->title) {
        hl_text_style ts = {g.fs * 1.2, INK, HL_ALIGN_CENTER, HL_VALIGN_MIDDLE, 0.0};
        hl_draw_set_class(c, "title");
        hl_draw_text(c, 0.5 * (left + right), title_h * 0.5, spec->title, &ts);
    }

    size_t maxn = 0;
    for (size_t p = 0; p < spec->npanels; p++)
        for (size_t k = 0; k < spec->panels[p].nseries; k++)
            if (spec->panels[p].series[k].n > maxn)
                maxn = spec->panels[p].series[k].n;
    double *pts = malloc(2 * (maxn ? maxn : 1) * sizeof *pts);
    int *colors = NULL;
    hl_status s = HL_OK;
    if (!pts) {
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        goto done;
    }

    hl_stroke frame = {INK, 1.0, 0.0, 0.0}, grid = {GRID, 1.0, 0.0, 0.0};
    hl_text_style tick_ts = {g.fs, INK, HL_ALIGN_RIGHT, HL_VALIGN_MIDDLE, 0.0};
    double tick = g.fs * 0.4;
    for (size_t p = 0; p < spec->npanels; p++) {
        const hl_plot_panel *pn = &spec->panels[p];
        hl_plot_axes a;
        a.left = round(left);
        a.right = round(right);
        a.top = round(title_h + (double)p * (ph + gap));
        a.bottom = round(a.top + ph);
        a.xmin = xf;
        a.xmax = xf + (xn - 1) * xs;
        a.ymin = yf[p];
        a.ymax = yf[p] + (yn[p] - 1) * ys[p];
        if (axes)
            axes[p] = a;
        double sx = (a.right - a.left) / (a.xmax - a.xmin);
        double sy = (a.bottom - a.top) / (a.ymax - a.ymin);

        hl_draw_set_class(c, "grid");
        for (int k = 0; k < xn; k++) {
            double x = a.left + k * xs * sx;
            if (k > 0 && k < xn - 1)
                hl_draw_line(c, x, a.top, x, a.bottom, &grid);
        }
        for (int k = 1; k < yn[p] - 1; k++) {
            double y = a.bottom - k * ys[p] * sy;
            hl_draw_line(c, a.left, y, a.right, y, &grid);
        }

        /* Colours: explicit ones kept, automatic ones take the next unused index. */
        free(colors);
        colors = malloc((pn->nseries ? pn->nseries : 1) * sizeof *colors);
        if (!colors) {
            s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
            goto done;
        }
        int next = 0;
        for (size_t k = 0; k < pn->nseries; k++) {
            if (pn->series[k].color >= 0) {
                colors[k] = pn->series[k].color;
                if (colors[k] >= next)
                    next = colors[k] + 1;
            } else {
                colors[k] = -1;
            }
        }
        for (size_t k = 0; k < pn->nseries; k++)
            if (colors[k] < 0)
                colors[k] = next++;
        hl_draw_set_class(c, "axis");
        hl_draw_rect(c, a.left, a.top, a.right - a.left, a.bottom - a.top, HL_NONE, &frame);
        for (int k = 0; k < xn; k++) {
            double x = a.left + k * xs * sx;
            hl_draw_line(c, x, a.bottom, x, a.bottom + tick, &frame);
            if (p + 1 == spec->npanels) {
                tick_label(buf, sizeof buf, xf + k * xs, xs);
                hl_text_style ts = {g.fs, INK, HL_ALIGN_CENTER, HL_VALIGN_TOP, 0.0};
                hl_draw_text(c, x, a.bottom + tick + g.fs * 0.2, buf, &ts);
            }
        }
        for (int k = 0; k < yn[p]; k++) {
            double y = a.bottom - k * ys[p] * sy;
            hl_draw_line(c, a.left - tick, y, a.left, y, &frame);
            tick_label(buf, sizeof buf, yf[p] + k * ys[p], ys[p]);
            hl_draw_text(c, a.left - tick - g.fs * 0.3, y, buf, &tick_ts);
        }
        char label[512];
        axis_label_text(label, sizeof label, pn->ylabel, pn->yunit);
        /* A label longer than its panel is tall would run into the neighbours' (issue 24:
         * "[bar]load.P2.x [mm]"): then only the unit, the names being in the legend. */
        if (hl_draw_text_width(c, label, g.fs) > a.bottom - a.top)
            axis_label_text(label, sizeof label, "", pn->yunit);
        hl_text_style yl = {g.fs, INK, HL_ALIGN_CENTER, HL_VALIGN_TOP, 90.0};
        hl_draw_text(c, g.fs * 0.5, 0.5 * (a.top + a.bottom), label, &yl);
        if (p + 1 == spec->npanels) {
            axis_label_text(label, sizeof label, spec->xlabel ? spec->xlabel : "time",
                            spec->xlabel ? spec->xunit : "s");
            hl_text_style xl = {g.fs, INK, HL_ALIGN_CENTER, HL_VALIGN_BOTTOM, 0.0};
            hl_draw_text(c, 0.5 * (a.left + a.right), H - g.fs * 0.4, label, &xl);
        }
        hl_draw_set_class(c, NULL);
        /* Traces over the frame, so that a value on an axis limit stays visible. */
        for (size_t k = 0; k < pn->nseries; k++)
            draw_series(&g, &pn->series[k], &a, colors[k], pts);
        draw_legend(&g, pn, &a, colors);
    }
done:
    free(colors);
    free(pts);
    free(yf);
    free(ys);
    free(yn);
    return s;
}

hl_status hl_plot_write(const hl_plot_spec *spec, const char *path, hl_diag *d)
{
    if (!hl_draw_format_of(path))
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, 0),
                             "unknown image format: the output file name must end in .png "
                             "or .svg");
    hl_draw *c = hl_draw_create(spec->width, spec->height, HL_RGB(255, 255, 255), d);
    if (!c)
        return hl_draw_create_status(d);
    hl_status s = hl_plot_draw(c, spec, NULL, d);
    if (s == HL_OK)
        s = hl_draw_write(c, path, d);
    hl_draw_destroy(c);
    return s;
}
