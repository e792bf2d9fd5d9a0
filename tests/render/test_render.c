/* Block diagrams (tools/render.h): every component of a test netlist is drawn at its
 * position (x/y hints, scaled uniformly), a netlist without positions gets a layout
 * without overlapping boxes, and the raster has ink inside every box.
 * HOPLITE_RENDER_MODELS (tests/render/meson.build) is the folder of test netlists. */
#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include <hoplite/library.h>
#include <hoplite/hmf.h>
#include <hoplite/netlist.h>
#include <hoplite/render.h>
#include "testkit.h"

#include <cjson/cJSON.h>

typedef struct fixture {
    hl_diag *d;
    hl_registry *reg;
    hl_model *m;
    hl_draw *c;            /* the diagram, after draw() */
    hl_render_box *boxes; /* n boxes */
    size_t n;
} fixture;

static int load(fixture *f, const char *name)
{
    char path[PATH_MAX];
    const char *dir = getenv("HOPLITE_RENDER_MODELS");
    ENSURE(dir);
    snprintf(path, sizeof path, "%s/%s", dir, name);
    memset(f, 0, sizeof *f);
    f->d = hl_diag_create();
    f->reg = hl_registry_create(f->d);
    ENSURE(f->reg);
    ENSURE_OK(hl_library_register(f->reg, f->d), f->d);
    ENSURE_OK(hl_netlist_read(f->reg, path, NULL, f->d, &f->m), f->d);
    return 0;
}

static void unload(fixture *f)
{
    free(f->boxes);
    hl_draw_destroy(f->c);
    hl_model_destroy(f->m);
    hl_registry_destroy(f->reg);
    hl_diag_destroy(f->d);
}

/* Load netlist `name` and draw it with o into f->c, f->boxes. */
static int draw(fixture *f, const char *name, hl_render_opts o)
{
    ENSURE(load(f, name) == 0);
    ENSURE_OK(hl_render_draw(f->m, &o, &f->c, &f->boxes, &f->n, f->d), f->d);
    return 0;
}

static int overlap(const hl_render_box *a, const hl_render_box *b)
{
    return a->x < b->x + b->w && b->x < a->x + a->w && a->y < b->y + b->h &&
           b->y < a->y + a->h;
}

/* Non-white pixels inside a box (inset by 1 px). */
static int ink_in_box(const unsigned char *rgba, int w, int h, const hl_render_box *b)
{
    int n = 0;
    for (int y = (int)b->y + 1; y < (int)(b->y + b->h) - 1 && y < h; y++)
        for (int x = (int)b->x + 1; x < (int)(b->x + b->w) - 1 && x < w; x++) {
            const unsigned char *p = rgba + ((size_t)y * (size_t)w + (size_t)x) * 4;
            n += !(p[0] == 255 && p[1] == 255 && p[2] == 255);
        }
    return n;
}

/* Every box has ink, lies inside the canvas, and no two overlap. */
static int check_boxes(hl_draw *c, const hl_render_box *boxes, size_t n, hl_diag *d)
{
    unsigned char *rgba = NULL;
    ENSURE_OK(hl_draw_raster(c, &rgba, d), d);
    int w = hl_draw_width(c), h = hl_draw_height(c);
    for (size_t i = 0; i < n; i++) {
        const hl_render_box *b = &boxes[i];
        ENSURE(b->x >= 0 && b->y >= 0 && b->x + b->w <= w && b->y + b->h <= h);
        int ink = ink_in_box(rgba, w, h, b);
        if (ink < 20)
            fprintf(stderr, "box '%s' (%g,%g %gx%g) has %d ink pixels\n", b->name, b->x, b->y,
                    b->w, b->h, ink);
        ENSURE(ink >= 20);
        for (size_t j = i + 1; j < n; j++) {
            if (overlap(b, &boxes[j]))
                fprintf(stderr, "'%s' overlaps '%s'\n", b->name, boxes[j].name);
            ENSURE(!overlap(b, &boxes[j]));
        }
    }
    free(rgba);
    return 0;
}

static const hl_render_box *box_named(const hl_render_box *b, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(b[i].name, name) == 0)
            return &b[i];
    return NULL;
}

/* Box centres are the items' x/y hints under one scale (>= 1) and offset: fit them on the
 * first item and the first two that differ from it in x and in y, then check every item. */
static int check_hint_map(const fixture *f)
{
    const hl_def_system *root = hl_model_root_c(f->m);
    const hl_render_box *boxes = f->boxes;
    size_t n = f->n;
    ENSURE(n == root->ncomps);
    const hl_def_comp *a = root->comps[0], *bx = NULL, *by = NULL;
    for (size_t i = 1; i < root->ncomps; i++) {
        if (!bx && root->comps[i]->x != a->x)
            bx = root->comps[i];
        if (!by && root->comps[i]->y != a->y)
            by = root->comps[i];
    }
    ENSURE(bx && by);
    const hl_render_box *ba = box_named(boxes, n, a->name);
    const hl_render_box *bbx = box_named(boxes, n, bx->name);
    const hl_render_box *bby = box_named(boxes, n, by->name);
    ENSURE(ba && bbx && bby);
    double s = ((bbx->x + bbx->w / 2) - (ba->x + ba->w / 2)) / (bx->x - a->x);
    double sy = ((bby->y + bby->h / 2) - (ba->y + ba->h / 2)) / (by->y - a->y);
    ENSURE(s >= 1.0);
    ENSURE_NEAR(sy, s, 1e-9);
    double ox = ba->x + ba->w / 2 - s * a->x, oy = ba->y + ba->h / 2 - s * a->y;
    for (size_t i = 0; i < root->ncomps; i++) {
        const hl_def_comp *it = root->comps[i];
        const hl_render_box *b = box_named(boxes, n, it->name);
        ENSURE(b);
        ENSURE(b->from_hints);
        ENSURE_NEAR(b->x + b->w / 2, ox + s * it->x, 1e-6);
        ENSURE_NEAR(b->y + b->h / 2, oy + s * it->y, 1e-6);
    }
    ENSURE(check_boxes(f->c, boxes, n, f->d) == 0);
    return 0;
}

static int test_positions_from_hints(void)
{
    fixture f;
    ENSURE(draw(&f, "circuit.xml", (hl_render_opts){0, 0, NULL, 0, 0}) == 0);
    ENSURE(check_hint_map(&f) == 0);
    unload(&f);
    return 0;
}

/* A Hopsan model keeps Hopsan's layout: the importer turns each <pose> into x/y. */
static int test_hmf_positions(void)
{
    const char *dir = getenv("HOPLITE_VALIDATION_DIR");
    ENSURE(dir);
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/pressure-relief-valve-characteristics/model.hmf", dir);
    fixture f;
    memset(&f, 0, sizeof f);
    f.d = hl_diag_create();
    f.reg = hl_registry_create(f.d);
    ENSURE(f.reg);
    ENSURE_OK(hl_library_register(f.reg, f.d), f.d);
    ENSURE_OK(hl_hmf_read(f.reg, path, f.d, &f.m, NULL), f.d);
    const hl_def_system *root = hl_model_root_c(f.m);
    ENSURE(root->ncomps >= 3);
    for (size_t i = 0; i < root->ncomps; i++)
        ENSURE(root->comps[i]->has_xy);
    hl_render_opts o = {0, 0, NULL, 0, 0};
    ENSURE_OK(hl_render_draw(f.m, &o, &f.c, &f.boxes, &f.n, f.d), f.d);
    ENSURE(check_hint_map(&f) == 0);
    unload(&f);
    return 0;
}

static int test_auto_layout_no_overlap(void)
{
    fixture f;
    ENSURE(draw(&f, "circuit_nopos.xml", (hl_render_opts){0, 0, NULL, 0, 0}) == 0);
    const hl_render_box *boxes = f.boxes;
    size_t n = f.n;
    ENSURE(n == hl_model_root_c(f.m)->ncomps);
    for (size_t i = 0; i < n; i++)
        ENSURE(!boxes[i].from_hints);
    ENSURE(check_boxes(f.c, boxes, n, f.d) == 0);
    /* Signal flow runs left to right: the command is left of the valve it drives, the
     * valve left of the cylinder, the cylinder left of its load. */
    const hl_render_box *cmd = box_named(boxes, n, "command");
    const hl_render_box *valve = box_named(boxes, n, "valve");
    const hl_render_box *cyl = box_named(boxes, n, "cyl"), *mass = box_named(boxes, n, "load");
    ENSURE(cmd && valve && cyl && mass);
    ENSURE(cmd->x + cmd->w < valve->x);
    ENSURE(valve->x + valve->w < cyl->x);
    ENSURE(cyl->x + cyl->w < mass->x);
    unload(&f);
    /* The hinted netlist drawn with --auto-layout also separates its boxes. */
    ENSURE(draw(&f, "circuit.xml", (hl_render_opts){0, 0, NULL, 1, 0}) == 0);
    ENSURE(check_boxes(f.c, f.boxes, f.n, f.d) == 0);
    unload(&f);
    return 0;
}

static int test_fit_size(void)
{
    fixture f;
    ENSURE(draw(&f, "circuit.xml", (hl_render_opts){640, 400, NULL, 0, 0}) == 0);
    ENSURE(hl_draw_width(f.c) == 640 && hl_draw_height(f.c) == 400);
    ENSURE(check_boxes(f.c, f.boxes, f.n, f.d) == 0);
    unload(&f);
    return 0;
}

static int test_svg_names_and_wires(void)
{
    fixture f;
    ENSURE(load(&f, "circuit.xml") == 0);
    hl_render_opts o = {0, 0, NULL, 0, 0};
    char path[PATH_MAX];
    const char *t = getenv("TMPDIR");
    snprintf(path, sizeof path, "%s/hoplite-render-%ld.svg", t && *t ? t : "/tmp",
             (long)getpid());
    ENSURE_OK(hl_render_write(f.m, &o, path, f.d), f.d);
    FILE *fp = fopen(path, "rb");
    ENSURE(fp);
    static char svg[1 << 20];
    size_t len = fread(svg, 1, sizeof svg - 1, fp);
    fclose(fp);
    unlink(path);
    svg[len] = '\0';
    const hl_def_system *root = hl_model_root_c(f.m);
    for (size_t i = 0; i < root->ncomps; i++) {
        char needle[200];
        snprintf(needle, sizeof needle, ">%s</text>", root->comps[i]->name);
        if (!strstr(svg, needle))
            fprintf(stderr, "no %s in the SVG\n", needle);
        ENSURE(strstr(svg, needle));
    }
    /* One wire per connection; the signal one dashed, the mechanic one green. */
    size_t wires = 0, dashed = 0;
    const char *wire = "class=\"wire\"";
    for (const char *p = strstr(svg, wire); p; p = strstr(p + 1, wire)) {
        wires++;
        const char *e = strchr(p, '>');
        const char *da = strstr(p, "stroke-dasharray");
        dashed += da && da < e;
    }
    ENSURE(wires == root->nconnects);
    ENSURE(dashed == 1);
    ENSURE(strstr(svg, "class=\"wire\" fill=\"none\" stroke=\"#2e7d32\""));
    ENSURE(strstr(svg, ">subsystem</text>"));
    unload(&f);
    return 0;
}

static int test_subsystem_inside(void)
{
    fixture f;
    ENSURE(draw(&f, "circuit.xml", (hl_render_opts){0, 0, "meter", 0, 0}) == 0);
    ENSURE(f.n == 3); /* sens, bar and the boundary port P1 */
    ENSURE(box_named(f.boxes, f.n, "sens") && box_named(f.boxes, f.n, "bar") &&
           box_named(f.boxes, f.n, "P1"));
    ENSURE(check_boxes(f.c, f.boxes, f.n, f.d) == 0);
    hl_render_opts o = {0, 0, "nope", 0, 0};
    hl_draw *c = NULL;
    ENSURE(hl_render_draw(f.m, &o, &c, NULL, NULL, f.d) == HL_ERR_UNKNOWN_NAME);
    ENSURE(c == NULL);
    ENSURE(tk_diag_has(f.d, "no subsystem 'nope'"));
    unload(&f);
    return 0;
}

/* The layout document's block `name` (cJSON, in root). */
static cJSON *layout_block(cJSON *root, const char *name)
{
    cJSON *b;
    cJSON_ArrayForEach(b, cJSON_GetObjectItem(root, "blocks"))
        if (strcmp(cJSON_GetObjectItem(b, "name")->valuestring, name) == 0)
            return b;
    return NULL;
}

static cJSON *layout_of(const hl_model *m, hl_diag *d)
{
    hl_render_opts o;
    memset(&o, 0, sizeof o);
    o.all_ports = 1;
    char *text = NULL;
    if (hl_render_layout_json(m, &o, &text, NULL, d) != HL_OK)
        return NULL;
    cJSON *j = cJSON_Parse(text);
    free(text);
    return j;
}

/* rotate= and flip= (docs/netlist.md): the valve (ports on top and bottom) turned a
 * quarter clockwise, the cylinder mirrored: every port moves as the turn or the mirror
 * moves its offset from the centre, and its side with it; the box of the turned one is
 * the upright one's turned; the symbol is drawn otherwise (its SVG differs) and the
 * diagram still has ink in every box with no overlap. The attributes read from and write
 * to the netlist. */
static int test_rotate_flip(void)
{
    fixture f;
    ENSURE(load(&f, "circuit.xml") == 0);
    cJSON *up = layout_of(f.m, f.d);
    ENSURE(up != NULL);
    hl_def_system *root = hl_model_root(f.m);
    hl_def_comp *valve = NULL, *cyl = NULL;
    for (size_t i = 0; i < root->ncomps; i++) {
        if (!strcmp(root->comps[i]->name, "valve"))
            valve = root->comps[i];
        if (!strcmp(root->comps[i]->name, "cyl"))
            cyl = root->comps[i];
    }
    ENSURE(valve && cyl);
    ENSURE(hl_def_set_orient(valve, 45, 0) == HL_ERR_RANGE);
    ENSURE(hl_def_set_orient(valve, 90, 0) == HL_OK);
    ENSURE(hl_def_set_orient(cyl, 0, 'h') == HL_OK);
    cJSON *turned = layout_of(f.m, f.d);
    ENSURE(turned != NULL);
    static const char *const sides90[][2] = {
        {"left", "top"}, {"top", "right"}, {"right", "bottom"}, {"bottom", "left"}};
    static const char *const sidesh[][2] = {
        {"left", "right"}, {"right", "left"}, {"top", "top"}, {"bottom", "bottom"}};
    for (int k = 0; k < 2; k++) {
        const char *name = k == 0 ? "valve" : "cyl";
        cJSON *a = layout_block(up, name), *b = layout_block(turned, name);
        ENSURE(a && b);
        double aw = cJSON_GetObjectItem(a, "w")->valuedouble,
               ah = cJSON_GetObjectItem(a, "h")->valuedouble;
        double bw = cJSON_GetObjectItem(b, "w")->valuedouble,
               bh = cJSON_GetObjectItem(b, "h")->valuedouble;
        ENSURE(k == 0 ? (bw == ah && bh == aw) : (bw == aw && bh == ah));
        ENSURE(strcmp(cJSON_GetObjectItem(a, "svg")->valuestring,
                      cJSON_GetObjectItem(b, "svg")->valuestring) != 0);
        cJSON *pa = cJSON_GetObjectItem(a, "ports"), *pb = cJSON_GetObjectItem(b, "ports");
        ENSURE(cJSON_GetArraySize(pa) == cJSON_GetArraySize(pb) && cJSON_GetArraySize(pa) > 1);
        for (int i = 0; i < cJSON_GetArraySize(pa); i++) {
            cJSON *p = cJSON_GetArrayItem(pa, i), *q = cJSON_GetArrayItem(pb, i);
            double x = cJSON_GetObjectItem(p, "x")->valuedouble,
                   y = cJSON_GetObjectItem(p, "y")->valuedouble;
            double qx = cJSON_GetObjectItem(q, "x")->valuedouble,
                   qy = cJSON_GetObjectItem(q, "y")->valuedouble;
            /* a clockwise quarter turn on screen (y down): (x, y) -> (-y, x) */
            ENSURE_NEAR(qx, k == 0 ? -y : -x, 1e-9);
            ENSURE_NEAR(qy, k == 0 ? x : y, 1e-9);
            const char *s0 = cJSON_GetObjectItem(p, "side")->valuestring;
            const char *s1 = cJSON_GetObjectItem(q, "side")->valuestring;
            for (int j = 0; j < 4; j++)
                if (!strcmp(s0, (k == 0 ? sides90 : sidesh)[j][0]))
                    ENSURE(!strcmp(s1, (k == 0 ? sides90 : sidesh)[j][1]));
        }
    }
    ENSURE(cJSON_GetObjectItem(layout_block(turned, "valve"), "rotate")->valueint == 90);
    ENSURE(!strcmp(cJSON_GetObjectItem(layout_block(turned, "cyl"), "flip")->valuestring, "h"));
    cJSON_Delete(up);
    cJSON_Delete(turned);
    hl_render_opts o;
    memset(&o, 0, sizeof o);
    ENSURE_OK(hl_render_draw(f.m, &o, &f.c, &f.boxes, &f.n, f.d), f.d);
    ENSURE(check_boxes(f.c, f.boxes, f.n, f.d) == 0);
    /* the netlist carries them */
    char *text = NULL;
    ENSURE_OK(hl_netlist_write_memory(f.m, &text, NULL, f.d), f.d);
    ENSURE(strstr(text, "name=\"valve\" x=\"320\" y=\"200\" rotate=\"90\"/>") != NULL);
    ENSURE(strstr(text, "name=\"cyl\" x=\"460\" y=\"60\" flip=\"h\"/>") != NULL);
    hl_model *back = NULL;
    ENSURE_OK(hl_netlist_read_memory(f.reg, text, strlen(text), "turned.xml", NULL, f.d, &back),
              f.d);
    const hl_def_system *br = hl_model_root_c(back);
    int seen = 0;
    for (size_t i = 0; i < br->ncomps; i++) {
        if (!strcmp(br->comps[i]->name, "valve"))
            seen += br->comps[i]->rotate == 90 && br->comps[i]->flip == 0;
        if (!strcmp(br->comps[i]->name, "cyl"))
            seen += br->comps[i]->rotate == 0 && br->comps[i]->flip == 'h';
    }
    ENSURE(seen == 2);
    hl_model_destroy(back);
    free(text);
    /* a wrong value is refused with the attribute named */
    const char *bad = "<model><component type=\"hydraulic.tank\" name=\"t\" rotate=\"45\"/>"
                      "</model>";
    hl_diag *d2 = hl_diag_create();
    ENSURE(hl_netlist_read_memory(f.reg, bad, strlen(bad), "bad.xml", NULL, d2, &back) ==
           HL_ERR_PARSE);
    ENSURE(tk_diag_has(d2, "'rotate'"));
    hl_diag_destroy(d2);
    unload(&f);
    return 0;
}

static const tk_test tests[] = {
    {"rotate_flip", test_rotate_flip},
    {"positions_from_hints", test_positions_from_hints},
    {"hmf_positions", test_hmf_positions},
    {"auto_layout_no_overlap", test_auto_layout_no_overlap},
    {"fit_size", test_fit_size},
    {"svg_names_and_wires", test_svg_names_and_wires},
    {"subsystem_inside", test_subsystem_inside},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
