/* Drawing layer and plots (tools/draw/draw.h, tools/plot.h, tools/results_read.h): tests
 * that look at the pixels of the raster output, at the SVG text, and at the bytes of the
 * PNG files. Files go to a fresh temporary folder ($TMPDIR or /tmp). */
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/plot.h>
#include <hoplite/results_read.h>
#include "testkit.h"

static char tmpdir[PATH_MAX];

static const char *tmp_path(const char *name)
{
    static char buf[PATH_MAX + 64];
    if (!tmpdir[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(tmpdir, sizeof tmpdir, "%s/hoplite-plot-XXXXXX", t && *t ? t : "/tmp");
        if (!mkdtemp(tmpdir))
            tmpdir[0] = '\0';
    }
    snprintf(buf, sizeof buf, "%s/%s", tmpdir, name);
    return buf;
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    if (b) {
        b[n] = '\0';
        if (len)
            *len = (size_t)n;
    }
    return b;
}

static size_t count_of(const char *hay, const char *needle)
{
    size_t n = 0;
    for (const char *p = strstr(hay, needle); p; p = strstr(p + 1, needle))
        n++;
    return n;
}

static int write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    int ok = fputs(text, f) >= 0;
    return fclose(f) == 0 && ok;
}

/* Pixel helpers on an RGBA buffer of width w. */
static const unsigned char *px(const unsigned char *rgba, int w, int x, int y)
{
    return rgba + ((size_t)y * (size_t)w + (size_t)x) * 4;
}

static int near_color(const unsigned char *p, hl_color c, int tol)
{
    return abs(p[0] - c.r) <= tol && abs(p[1] - c.g) <= tol && abs(p[2] - c.b) <= tol;
}

static int is_white(const unsigned char *p)
{
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

/* Non-white pixels in the rectangle [x0, x1) x [y0, y1). */
static int ink_in(const unsigned char *rgba, int w, int h, int x0, int y0, int x1, int y1)
{
    int n = 0;
    for (int y = y0 < 0 ? 0 : y0; y < y1 && y < h; y++)
        for (int x = x0 < 0 ? 0 : x0; x < x1 && x < w; x++)
            n += !is_white(px(rgba, w, x, y));
    return n;
}

/* ------------------------------------------------------------------ ticks ---- */

static int test_ticks_125(void)
{
    double f, s;
    int n;
    hl_plot_ticks(0.0, 9.3, 5, &f, &s, &n);
    ENSURE_NEAR(f, 0.0, 1e-12);
    ENSURE_NEAR(s, 2.0, 1e-12);
    ENSURE(n == 6); /* 0 2 4 6 8 10 */
    hl_plot_ticks(0.013, 0.087, 4, &f, &s, &n);
    ENSURE_NEAR(s, 0.02, 1e-15);
    ENSURE_NEAR(f, 0.0, 1e-15);
    ENSURE(n == 6); /* 0 .. 0.1 */
    hl_plot_ticks(-3.2e5, 1.1e5, 5, &f, &s, &n);
    ENSURE_NEAR(s, 1e5, 1e-6);
    ENSURE_NEAR(f, -4e5, 1e-6);
    ENSURE(n == 7);
    /* A range that is a whole number of steps gets no extra tick. */
    hl_plot_ticks(0.0, 0.6, 6, &f, &s, &n);
    ENSURE_NEAR(s, 0.1, 1e-15);
    ENSURE(n == 7);
    /* Many ranges: the step is 1, 2 or 5 times a power of ten and the ticks cover it. */
    unsigned seed = 12345u;
    for (int k = 0; k < 2000; k++) {
        seed = seed * 1103515245u + 12345u;
        double lo = ((double)(seed >> 8) / 16777216.0 - 0.5) * pow(10.0, (int)(seed % 13) - 6);
        seed = seed * 1103515245u + 12345u;
        double span = (double)((seed >> 8) + 1) / 16777216.0;
        double hi = lo + span * pow(10.0, (int)(seed % 11) - 5);
        int target = 2 + (int)(seed % 8);
        hl_plot_ticks(lo, hi, target, &f, &s, &n);
        double m = s / pow(10.0, floor(log10(s) + 1e-12));
        ENSURE(fabs(m - 1.0) < 1e-9 || fabs(m - 2.0) < 1e-9 || fabs(m - 5.0) < 1e-9);
        ENSURE(f <= lo + s * 1e-9);
        ENSURE(f + (n - 1) * s >= hi - s * 1e-9);
        ENSURE(n >= 2 && n <= 3 * target + 2);
        ENSURE(fabs(f / s - round(f / s)) < 1e-6 * fmax(1.0, fabs(f / s)));
    }
    return 0;
}

/* ------------------------------------------------------------- plot pixels ---- */

#define NPTS 201

typedef struct two_traces {
    double t[NPTS], flat[NPTS], ramp[NPTS];
    hl_plot_series s[2];
    hl_plot_panel panel;
    hl_plot_spec spec;
} two_traces;

/* A constant trace at `level` (colour 0) and a ramp 0 -> 10 (colour 1) over 0..2 s. */
static void make_two(two_traces *p, double level, const char *l0, const char *l1)
{
    for (int i = 0; i < NPTS; i++) {
        p->t[i] = 2.0 * i / (NPTS - 1);
        p->flat[i] = level;
        p->ramp[i] = 10.0 * i / (NPTS - 1);
    }
    p->s[0] = (hl_plot_series){l0, p->t, p->flat, NPTS, 0, 0};
    p->s[1] = (hl_plot_series){l1, p->t, p->ramp, NPTS, 1, 0};
    p->panel = (hl_plot_panel){"level", "bar", p->s, 2};
    p->spec = (hl_plot_spec){800, 500, NULL, "time", "s", &p->panel, 1};
}

static int render_plot(const hl_plot_spec *spec, unsigned char **rgba, hl_plot_axes *axes)
{
    hl_diag *d = hl_diag_create();
    hl_draw *c = hl_draw_create(spec->width, spec->height, HL_RGB(255, 255, 255), d);
    ENSURE(c);
    ENSURE_OK(hl_plot_draw(c, spec, axes, d), d);
    ENSURE_OK(hl_draw_raster(c, rgba, d), d);
    hl_draw_destroy(c);
    hl_diag_destroy(d);
    return 0;
}

static int test_constant_row(void)
{
    two_traces p;
    const double level = 3.7;
    make_two(&p, level, NULL, NULL); /* no legend over the traces */
    unsigned char *rgba = NULL;
    hl_plot_axes a;
    ENSURE(render_plot(&p.spec, &rgba, &a) == 0);
    /* The ramp fixes the y axis to the round range 0..10. */
    ENSURE_NEAR(a.ymin, 0.0, 1e-12);
    ENSURE_NEAR(a.ymax, 10.0, 1e-12);
    ENSURE_NEAR(a.xmin, 0.0, 1e-12);
    ENSURE_NEAR(a.xmax, 2.0, 1e-12);
    double row = a.top + (a.ymax - level) / (a.ymax - a.ymin) * (a.bottom - a.top);
    /* In every column the line's ink (coverage from the red channel, 0 on white, 1 on the
     * trace colour) has its centroid on `row` (pixel r spans [r, r + 1)) and adds up to
     * the line width; nothing of the trace colour lies 4 px or more away from it. */
    hl_color blue = hl_plot_color(0);
    int w = 800, cols = 0, bad = 0, strays = 0, skipped = 0, r0 = (int)floor(row);
    for (int x = (int)a.left + 4; x < (int)a.right - 4; x += 3) {
        double sum = 0.0, mom = 0.0;
        int mixed = 0;
        for (int y = r0 - 3; y <= r0 + 3; y++) {
            const unsigned char *q = px(rgba, w, x, y);
            double cov = (255.0 - q[0]) / (255.0 - blue.r);
            sum += cov;
            mom += cov * (y + 0.5);
            /* A pixel that is not a mix of white and the trace colour: a grid line or
             * the ramp crossing; such columns are not measured. */
            mixed |= fabs(q[1] - (255.0 - cov * (255.0 - blue.g))) > 12.0 ||
                     fabs(q[2] - (255.0 - cov * (255.0 - blue.b))) > 12.0;
        }
        if (mixed) {
            skipped++;
            continue;
        }
        cols++;
        if (!(fabs(mom / sum - row) < 0.2 && fabs(sum - 1.5) < 0.3)) {
            if (bad++ < 3)
                fprintf(stderr, "column %d: centroid %.3f (expected %.3f), coverage %.2f\n",
                        x, mom / sum, row, sum);
        }
        for (int dy = 4; dy < 30; dy++) {
            strays += near_color(px(rgba, w, x, r0 - dy), blue, 90);
            strays += near_color(px(rgba, w, x, r0 + dy), blue, 90);
        }
    }
    ENSURE(cols > 200 && skipped < cols / 8);
    ENSURE(bad == 0);
    ENSURE(strays == 0);
    free(rgba);
    return 0;
}

static int test_axes_and_labels(void)
{
    two_traces p;
    make_two(&p, 3.7, "flat", "ramp");
    unsigned char *rgba = NULL;
    hl_plot_axes a;
    ENSURE(render_plot(&p.spec, &rgba, &a) == 0);
    int w = 800, h = 500;
    int L = (int)a.left, R = (int)a.right, T = (int)a.top, B = (int)a.bottom;
    /* The frame: dark pixels all along the left and bottom edges. */
    int dark_left = 0, dark_bottom = 0;
    for (int y = T; y <= B; y++)
        dark_left += ink_in(rgba, w, h, L - 1, y, L + 2, y + 1) > 0;
    for (int x = L; x <= R; x++)
        dark_bottom += ink_in(rgba, w, h, x, B - 1, x + 1, B + 2) > 0;
    ENSURE(dark_left >= B - T);
    ENSURE(dark_bottom >= R - L);
    /* y tick labels at 0, 2, ..., 10 (ticks every 1 or 2) left of the axis at their
     * rows; blank half-way between integers, where no tick is. */
    for (int k = 0; k <= 10; k++) {
        int y = (int)lround(B - k * (B - T) / 10.0);
        if (k % 2 == 0)
            ENSURE(ink_in(rgba, w, h, L - 30, y - 4, L - 8, y + 4) > 10);
        if (k < 10) {
            int ym = (int)lround(B - (k + 0.5) * (B - T) / 10.0);
            ENSURE(ink_in(rgba, w, h, L - 30, ym - 2, L - 8, ym + 2) == 0);
        }
    }
    /* x tick labels "0.0" and "2.0" under the ends of the axis (0..2 s). */
    ENSURE(ink_in(rgba, w, h, L - 10, B + 6, L + 10, B + 22) > 10);
    ENSURE(ink_in(rgba, w, h, R - 10, B + 6, R + 10, B + 22) > 10);
    /* The axis labels: "time [s]" under the middle, "level [bar]" rotated at the left. */
    ENSURE(ink_in(rgba, w, h, (L + R) / 2 - 30, h - 22, (L + R) / 2 + 30, h) > 20);
    ENSURE(ink_in(rgba, w, h, 0, (T + B) / 2 - 30, 22, (T + B) / 2 + 30) > 20);
    /* Nothing drawn in the margin right of the frame (above the x tick labels). */
    ENSURE(ink_in(rgba, w, h, R + 3, 0, w, B + 3) == 0);
    /* The legend box sits in a corner with a "ramp" swatch of colour 1 in it. */
    hl_color red = hl_plot_color(1);
    int swatch = 0;
    for (int y = T; y < B; y++)
        for (int x = L; x < L + 120; x++)
            swatch += y < T + 60 && near_color(px(rgba, w, x, y), red, 30);
    ENSURE(swatch > 10); /* top-left: the only corner the ramp leaves empty */
    free(rgba);
    return 0;
}

static int test_svg_one_path_per_trace(void)
{
    two_traces p;
    make_two(&p, 3.7, "flat", "ramp");
    double m[NPTS];
    for (int i = 0; i < NPTS; i++)
        m[i] = 5.0 + sin(i * 0.1);
    hl_plot_series s2[1] = {{"measured", p.t, m, NPTS, 0, 1}};
    hl_plot_panel panels[2] = {p.panel, {"other", "", s2, 1}};
    p.spec.panels = panels;
    p.spec.npanels = 2;
    p.spec.title = "three traces";
    hl_diag *d = hl_diag_create();
    const char *path = tmp_path("three.svg");
    ENSURE_OK(hl_plot_write(&p.spec, path, d), d);
    char *svg = slurp(path, NULL);
    ENSURE(svg);
    ENSURE(strncmp(svg, "<?xml", 5) == 0);
    ENSURE(count_of(svg, "<path") == 3);
    ENSURE(count_of(svg, "class=\"trace\"") == 3);
    ENSURE(count_of(svg, "stroke-dasharray") >= 1); /* the measured trace (and its swatch) */
    ENSURE(strstr(svg, ">three traces</text>"));
    ENSURE(strstr(svg, ">level [bar]</text>"));
    ENSURE(strstr(svg, ">time [s]</text>"));
    ENSURE(strstr(svg, "</svg>\n"));
    /* Each trace path has one point per sample. */
    const char *q = strstr(svg, "<path");
    const char *e = strchr(q, '>');
    size_t ls = 0;
    for (const char *c = q; c < e; c++)
        ls += *c == 'L';
    ENSURE(ls == NPTS - 1);
    free(svg);
    hl_diag_destroy(d);
    return 0;
}

static int test_png_deterministic(void)
{
    two_traces p;
    make_two(&p, 3.7, "flat", "ramp");
    hl_diag *d = hl_diag_create();
    char a[PATH_MAX + 64], b[PATH_MAX + 64], c[PATH_MAX + 64];
    snprintf(a, sizeof a, "%s", tmp_path("a.png"));
    snprintf(b, sizeof b, "%s", tmp_path("b.png"));
    snprintf(c, sizeof c, "%s", tmp_path("c.png"));
    ENSURE_OK(hl_plot_write(&p.spec, a, d), d);
    ENSURE_OK(hl_plot_write(&p.spec, b, d), d);
    p.flat[100] = 3.8; /* one sample moved: the image must change */
    ENSURE_OK(hl_plot_write(&p.spec, c, d), d);
    size_t na, nb, nc;
    char *da = slurp(a, &na), *db = slurp(b, &nb), *dc = slurp(c, &nc);
    ENSURE(da && db && dc);
    ENSURE(na > 1000);
    ENSURE(memcmp(da, "\x89PNG\r\n\x1a\n", 8) == 0);
    ENSURE(na == nb && memcmp(da, db, na) == 0);
    ENSURE(na != nc || memcmp(da, dc, na) != 0);
    /* No time or text chunk. */
    ENSURE(!memmem(da, na, "tIME", 4) && !memmem(da, na, "tEXt", 4));
    free(da);
    free(db);
    free(dc);
    hl_diag_destroy(d);
    return 0;
}

static int test_plot_errors(void)
{
    two_traces p;
    make_two(&p, 3.7, NULL, NULL);
    hl_diag *d = hl_diag_create();
    /* No finite point. */
    for (int i = 0; i < NPTS; i++)
        p.flat[i] = p.ramp[i] = NAN;
    ENSURE(hl_plot_write(&p.spec, tmp_path("nan.png"), d) == HL_ERR_RANGE);
    ENSURE(tk_diag_has(d, "no finite point"));
    ENSURE(access(tmp_path("nan.png"), F_OK) != 0);
    /* An unwritable path: nothing is left behind, the message names the path. */
    make_two(&p, 3.7, NULL, NULL);
    hl_diag_clear(d);
    ENSURE(hl_plot_write(&p.spec, "/nonexistent-dir/x.png", d) == HL_ERR_WRITE);
    ENSURE(tk_diag_has(d, "/nonexistent-dir/x.png"));
    /* Unknown extension. */
    hl_diag_clear(d);
    ENSURE(hl_plot_write(&p.spec, tmp_path("x.gif"), d) == HL_ERR_PARSE);
    ENSURE(tk_diag_has(d, ".png or .svg"));
    hl_diag_destroy(d);
    return 0;
}

/* A long time series is drawn from a few points per pixel column, keeping each column's
 * extremes: a signal alternating 0, 1, 0, 1 ... over 100000 samples still fills the band
 * between the rows of 0 and 1 in every column, and a spike of one sample still shows. */
static int test_decimation(void)
{
    enum { N = 100000 };
    double *t = malloc(N * sizeof *t), *y = malloc(N * sizeof *y);
    ENSURE(t && y);
    for (int i = 0; i < N; i++) {
        t[i] = i * 1e-4;
        y[i] = i < N / 2 ? (double)(i % 2) : 0.5;
    }
    y[3 * N / 4] = 3.0; /* one-sample spike */
    hl_plot_series se = {NULL, t, y, N, 0, 0};
    hl_plot_panel pn = {"y", "", &se, 1};
    hl_plot_spec spec = {600, 300, NULL, "time", "s", &pn, 1};
    hl_diag *d = hl_diag_create();
    const char *path = tmp_path("long.svg");
    ENSURE_OK(hl_plot_write(&spec, path, d), d);
    char *svg = slurp(path, NULL);
    ENSURE(svg);
    const char *q = strstr(svg, "<path");
    ENSURE(q);
    size_t pts = 0;
    for (const char *c = q; *c && *c != '>'; c++)
        pts += *c == 'L';
    ENSURE(pts > 600 && pts < 4 * 600);
    free(svg);
    unsigned char *rgba = NULL;
    hl_plot_axes a;
    ENSURE(render_plot(&spec, &rgba, &a) == 0);
    double row0 = a.top + (a.ymax - 0.0) / (a.ymax - a.ymin) * (a.bottom - a.top);
    double row1 = a.top + (a.ymax - 1.0) / (a.ymax - a.ymin) * (a.bottom - a.top);
    double row3 = a.top + (a.ymax - 3.0) / (a.ymax - a.ymin) * (a.bottom - a.top);
    hl_color blue = hl_plot_color(0);
    double xhalf = a.left + (t[N / 2 - 1] - a.xmin) / (a.xmax - a.xmin) * (a.right - a.left);
    for (int x = (int)a.left + 3; x < (int)xhalf - 3; x += 2)
        for (int yy = (int)ceil(row1) + 1; yy < (int)row0 - 1; yy++)
            ENSURE(near_color(px(rgba, 600, x, yy), blue, 60));
    double xs = a.left + (t[3 * N / 4] - a.xmin) / (a.xmax - a.xmin) * (a.right - a.left);
    int spike = 0;
    for (int x = (int)xs - 2; x <= (int)xs + 2; x++)
        spike |= near_color(px(rgba, 600, x, (int)row3 + 2), blue, 80);
    ENSURE(spike);
    free(rgba);
    free(t);
    free(y);
    hl_diag_destroy(d);
    return 0;
}

/* ------------------------------------------------------------- primitives ---- */

static int test_draw_primitives(void)
{
    hl_diag *d = hl_diag_create();
    hl_draw *c = hl_draw_create(200, 100, HL_RGB(255, 255, 255), d);
    ENSURE(c);
    hl_draw_rect(c, 10, 10, 30, 20, HL_RGB(255, 0, 0), NULL);
    hl_draw_circle(c, 70, 20, 10, HL_RGB(0, 0, 255), NULL);
    /* A concave L: the notch at (115..130, 10..25) stays white. */
    double l[12] = {100, 10, 115, 10, 115, 25, 130, 25, 130, 40, 100, 40};
    hl_draw_polygon(c, l, 6, HL_RGB(0, 160, 0), NULL);
    hl_stroke dash = {HL_RGB(0, 0, 0), 2.0, 6.0, 6.0};
    hl_draw_line(c, 10, 60, 190, 60, &dash);
    hl_text_style ts = {14.0, HL_RGB(0, 0, 0), HL_ALIGN_LEFT, HL_VALIGN_BASELINE, 0.0};
    hl_draw_text(c, 10, 90, "Hg", &ts);
    unsigned char *rgba = NULL;
    ENSURE_OK(hl_draw_raster(c, &rgba, d), d);
    ENSURE(near_color(px(rgba, 200, 25, 20), HL_RGB(255, 0, 0), 0));
    ENSURE(is_white(px(rgba, 200, 45, 20)));
    ENSURE(near_color(px(rgba, 200, 70, 20), HL_RGB(0, 0, 255), 0));
    ENSURE(is_white(px(rgba, 200, 70, 33)));
    ENSURE(near_color(px(rgba, 200, 105, 15), HL_RGB(0, 160, 0), 0));
    ENSURE(near_color(px(rgba, 200, 125, 35), HL_RGB(0, 160, 0), 0));
    ENSURE(is_white(px(rgba, 200, 122, 17)));
    /* Dashes 6 on, 6 off from x = 10: (13, 60) is ink, (19, 60) is a gap. */
    ENSURE(near_color(px(rgba, 200, 13, 60), HL_RGB(0, 0, 0), 30));
    ENSURE(is_white(px(rgba, 200, 19, 60)));
    /* Text: ink above the baseline (cap height ~10 px), "g" descends below it. */
    ENSURE(ink_in(rgba, 200, 100, 10, 79, 30, 90) > 15);
    ENSURE(ink_in(rgba, 200, 100, 20, 91, 30, 95) > 0);
    ENSURE(ink_in(rgba, 200, 100, 10, 66, 40, 77) == 0);
    double tw = hl_draw_text_width(c, "Hg", 14.0);
    ENSURE(tw > 14.0 && tw < 25.0);
    ENSURE(ink_in(rgba, 200, 100, (int)(10 + tw + 2), 75, 60, 96) == 0);
    free(rgba);
    hl_draw_destroy(c);
    hl_diag_destroy(d);
    return 0;
}

static int test_font_missing(void)
{
    hl_diag *d = hl_diag_create();
    setenv("HOPLITE_FONT", "/nonexistent/Font.ttf", 1);
    hl_draw *c = hl_draw_create(100, 100, HL_RGB(255, 255, 255), d);
    unsetenv("HOPLITE_FONT");
    ENSURE(c == NULL);
    ENSURE(tk_diag_has(d, "/nonexistent/Font.ttf"));
    ENSURE(tk_diag_has(d, "HOPLITE_FONT"));
    hl_diag_clear(d);
    ENSURE(hl_draw_create(0, 100, HL_RGB(255, 255, 255), d) == NULL);
    ENSURE(tk_diag_has(d, "out of range"));
    hl_diag_destroy(d);
    return 0;
}

/* ---------------------------------------------------------- results reading ---- */

static int test_read_json(void)
{
    const char *path = tmp_path("r.json");
    ENSURE(write_text(path, "{\"format\":\"hoplite-results\",\"version\":1,\"model\":\"m\",\n"
                            "\"simulation\":{\"complete\":false},\n"
                            "\"time\":[0,0.5,1],\n"
                            "\"variables\":{\"a.P1.p\":{\"unit\":\"Pa\",\n"
                            "\"values\":[1e5,2e5,null]},\n"
                            "\"g.out\":{\"unit\":\"\",\"values\":[1,2,3]}}}\n"));
    hl_diag *d = hl_diag_create();
    hl_dataset *ds = NULL;
    ENSURE_OK(hl_dataset_read(path, &ds, d), d);
    ENSURE(ds->n == 3 && ds->nvars == 2);
    ENSURE(strcmp(ds->model, "m") == 0);
    ENSURE(ds->complete == 0);
    ENSURE_NEAR(ds->time[1], 0.5, 0);
    long i = hl_dataset_find(ds, "a.P1.p");
    ENSURE(i == 0);
    ENSURE(strcmp(ds->units[i], "Pa") == 0);
    ENSURE_NEAR(ds->values[i][1], 2e5, 0);
    ENSURE(isnan(ds->values[i][2]));
    ENSURE(strcmp(hl_dataset_suggest(ds, "a.P1.q"), "a.P1.p") == 0);
    hl_dataset_free(ds);
    /* Length mismatch and a foreign JSON are errors. */
    ENSURE(write_text(path, "{\"format\":\"hoplite-results\",\"time\":[0,1],"
                            "\"variables\":{\"x\":{\"unit\":\"\",\"values\":[1]}}}"));
    ENSURE(hl_dataset_read(path, &ds, d) == HL_ERR_PARSE && !ds);
    ENSURE(tk_diag_has(d, "as many as \"time\""));
    ENSURE(write_text(path, "{\"a\": 1}"));
    ENSURE(hl_dataset_read(path, &ds, d) == HL_ERR_PARSE);
    ENSURE(tk_diag_has(d, "not a hoplite results file"));
    ENSURE(write_text(path, "{\"format\": \n\n  [1,"));
    ENSURE(hl_dataset_read(path, &ds, d) == HL_ERR_PARSE);
    ENSURE(tk_diag_has(d, "malformed JSON"));
    hl_diag_destroy(d);
    return 0;
}

static int test_read_csv(void)
{
    const char *path = tmp_path("r.csv");
    hl_diag *d = hl_diag_create();
    hl_dataset *ds = NULL;
    /* hoplite's CSV: names, SI units, rows (quoted name with a comma). */
    ENSURE(write_text(path, "time,\"a,b\",g.out\ns,Pa,\n0,1,nan\n0.5,2,4\n1,3,5\n"));
    ENSURE_OK(hl_dataset_read(path, &ds, d), d);
    ENSURE(ds->n == 3 && ds->nvars == 2);
    ENSURE(strcmp(ds->names[0], "a,b") == 0 && strcmp(ds->units[0], "Pa") == 0);
    ENSURE(strcmp(ds->units[1], "") == 0);
    ENSURE(isnan(ds->values[1][0]));
    ENSURE_NEAR(ds->values[1][2], 5.0, 0);
    hl_dataset_free(ds);
    /* Measured data: time not first, "name [unit]" headers, semicolons, CRLF. */
    ENSURE(write_text(path, "p [bar];t\r\n1.5;0\r\n2.5;0.1\r\n"));
    ENSURE_OK(hl_dataset_read(path, &ds, d), d);
    ENSURE(ds->n == 2 && ds->nvars == 1);
    ENSURE(strcmp(ds->names[0], "p") == 0 && strcmp(ds->units[0], "bar") == 0);
    ENSURE_NEAR(ds->time[1], 0.1, 0);
    ENSURE_NEAR(ds->values[0][1], 2.5, 0);
    hl_dataset_free(ds);
    /* Errors, each with the file and the line. */
    static const struct {
        const char *text, *needle;
    } bad[] = {
        {"", "empty file"},
        {"  \n\n", "empty file"},
        {"time,x\ns,m\n", "no samples"},
        {"time,x\n0,1\n1\n", "r.csv:3: error: row has 1 fields"},
        {"time,x\n0,1\n1,abc\n", "r.csv:3: error: column 'x': 'abc' is not a number"},
        {"time,x\n1,1\n0,1\n", "r.csv:3: error: time '0' is not finite or goes backwards"},
        {"time,\"x\n0,1\n", "unterminated"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        hl_diag_clear(d);
        ENSURE(write_text(path, bad[i].text));
        ENSURE(hl_dataset_read(path, &ds, d) != HL_OK && !ds);
        if (!tk_diag_has(d, bad[i].needle)) {
            fprintf(stderr, "case %zu: expected '%s' in:\n", i, bad[i].needle);
            tk_print_diag(d);
            return 1;
        }
    }
    hl_diag_clear(d);
    ENSURE(hl_dataset_read(tmp_path("missing.csv"), &ds, d) == HL_ERR_IO);
    ENSURE(tk_diag_has(d, "missing.csv"));
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"ticks_125", test_ticks_125},
    {"constant_row", test_constant_row},
    {"axes_and_labels", test_axes_and_labels},
    {"svg_one_path_per_trace", test_svg_one_path_per_trace},
    {"png_deterministic", test_png_deterministic},
    {"plot_errors", test_plot_errors},
    {"decimation", test_decimation},
    {"draw_primitives", test_draw_primitives},
    {"font_missing", test_font_missing},
    {"read_json", test_read_json},
    {"read_csv", test_read_csv},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    int r = tk_main(argc, argv, tests);
    /* Remove the folder's files (a failed test keeps them for a look). */
    if (r == 0 && tmpdir[0]) {
        static const char *const names[] = {"three.svg", "a.png",   "b.png", "c.png",
                                            "r.json",    "r.csv",   "long.svg", NULL};
        for (size_t i = 0; names[i]; i++)
            unlink(tmp_path(names[i]));
        rmdir(tmpdir);
    } else if (tmpdir[0]) {
        fprintf(stderr, "files kept in %s\n", tmpdir);
    }
    return r;
}
