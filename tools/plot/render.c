/* hoplite block diagrams — layout and drawing (render.h). */
#include <hoplite/render.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

static const double PI = 3.14159265358979323846;

typedef enum side { S_LEFT, S_RIGHT, S_TOP, S_BOTTOM } side;

/* Symbol families (simplified ISO 1219-1 graphics). */
typedef enum sym {
    SYM_BOX,
    SYM_SUBSYS,
    SYM_BOUNDARY, /* a boundary port of the subsystem being drawn */
    SYM_PUMP,
    SYM_SOURCE,
    SYM_ACCU,
    SYM_VALVE3,
    SYM_VALVE2,
    SYM_CYL,
    SYM_TANK,
    SYM_ORIFICE,
    SYM_CHECK,
    SYM_RELIEF
} sym;

typedef struct rport {
    const char *name;
    hl_domain dom;
    hl_dir dir;
    unsigned flags; /* hl_port_flags of the type's port */
    side sd;
    double dx, dy; /* from the block's centre, layout px */
} rport;

typedef struct block {
    const char *name;
    const hl_def_comp *item; /* NULL for a boundary port */
    const hl_type *type;     /* NULL for subsystems and boundary ports */
    sym sym;
    rport *ports;
    size_t nports;
    double w, h, cx, cy;     /* w, h: the box as drawn (turned with the symbol) */
    double sw, sh;           /* the symbol's own width and height, before turning */
    int rotate, flip;        /* hl_def_comp's: degrees clockwise; 0, 'h' or 'v' */
    int layer;
    double order;
    int from_hints;
} block;

typedef struct layout {
    const hl_def_system *sys;
    block *b;
    size_t n;
    hl_draw *c;
    double sc, ox, oy; /* canvas = layout * sc + offset */
} layout;

static const hl_color INK = {30, 30, 30, 255};
static const hl_color WHITE = {255, 255, 255, 255};
static const double PORT_LEAD = 14.0; /* wire leaves a port straight for this long, px */
static const double PORT_FONT = 8.5; /* port names, px */

static hl_color domain_color(hl_domain d)
{
    switch (d) {
    case HL_DOMAIN_HYDRAULIC:
        return (hl_color){31, 78, 156, 255};
    case HL_DOMAIN_MECHANIC:
        return (hl_color){46, 125, 50, 255};
    case HL_DOMAIN_ROTATIONAL:
        return (hl_color){123, 31, 162, 255};
    default:
        return (hl_color){200, 40, 40, 255};
    }
}

static hl_stroke domain_stroke(hl_domain d, double sc)
{
    hl_stroke s = {domain_color(d), 2.0 * sc, 0.0, 0.0};
    if (d == HL_DOMAIN_SIGNAL) {
        s.width = 1.5 * sc;
        s.dash_on = 6.0 * sc;
        s.dash_off = 4.0 * sc;
    } else if (d != HL_DOMAIN_HYDRAULIC) {
        s.width = 2.5 * sc;
    }
    return s;
}

static sym symbol_of(const char *type)
{
    static const struct {
        const char *needle;
        sym s;
    } map[] = {
        {"check_valve", SYM_CHECK},  {"relief_valve", SYM_RELIEF}, {"valve_43", SYM_VALVE3},
        {"valve_42", SYM_VALVE2},    {"valve_32", SYM_VALVE2},     {"valve_22", SYM_VALVE2},
        {"pump", SYM_PUMP},          {"pressure_source", SYM_SOURCE},
        {"accumulator", SYM_ACCU},   {"cylinder", SYM_CYL},        {"piston", SYM_CYL},
        {"tank", SYM_TANK},          {"orifice", SYM_ORIFICE},
    };
    if (strncmp(type, "hydraulic.", 10) != 0)
        return SYM_BOX;
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (strstr(type, map[i].needle))
            return map[i].s;
    return SYM_BOX;
}

/* "comp.port" -> the item name length and the port; a bare name is a boundary port. */
static int split_end(const char *end, size_t *comp_len, const char **port)
{
    const char *dot = strchr(end, '.');
    if (!dot) {
        *comp_len = 0;
        *port = end;
        return 0;
    }
    *comp_len = (size_t)(dot - end);
    *port = dot + 1;
    return 1;
}

static int end_is(const char *end, const char *comp, const char *port)
{
    size_t n;
    const char *p;
    if (!split_end(end, &n, &p))
        return comp == NULL && strcmp(p, port) == 0;
    return comp && strlen(comp) == n && strncmp(end, comp, n) == 0 && strcmp(p, port) == 0;
}

static int port_connected(const hl_def_system *s, const char *comp, const char *port)
{
    for (size_t i = 0; i < s->nconnects; i++)
        if (end_is(s->connects[i].from, comp, port) || end_is(s->connects[i].to, comp, port))
            return 1;
    return 0;
}

/* Domain and direction of the port `port` of item `it` (depth bounds nested subsystems).
 * Returns 0 when unknown. */
static int item_port_info(const hl_registry *reg, const hl_def_comp *it, const char *port,
                          hl_domain *dom, hl_dir *dir, int depth);

/* What a subsystem's boundary port joins inside: the domain and direction of the inner
 * port it is wired to. */
static int boundary_info(const hl_registry *reg, const hl_def_system *s, const char *port,
                         hl_domain *dom, hl_dir *dir, int depth)
{
    if (depth > 32)
        return 0;
    for (size_t i = 0; i < s->nconnects; i++) {
        const char *a = s->connects[i].from, *b = s->connects[i].to, *other = NULL;
        if (end_is(a, NULL, port))
            other = b;
        else if (end_is(b, NULL, port))
            other = a;
        if (!other)
            continue;
        size_t n;
        const char *p;
        if (!split_end(other, &n, &p))
            continue;
        for (size_t k = 0; k < s->ncomps; k++)
            if (strlen(s->comps[k]->name) == n && strncmp(s->comps[k]->name, other, n) == 0 &&
                item_port_info(reg, s->comps[k], p, dom, dir, depth + 1))
                return 1;
    }
    return 0;
}

static int item_port_info(const hl_registry *reg, const hl_def_comp *it, const char *port,
                          hl_domain *dom, hl_dir *dir, int depth)
{
    if (!it->type)
        return it->sub && boundary_info(reg, it->sub, port, dom, dir, depth);
    const hl_type *t = hl_registry_find(reg, it->type);
    if (!t)
        return 0;
    int pi = hl_type_port_index(t, port);
    if (pi >= 0) {
        *dom = t->ports[pi].domain;
        *dir = t->ports[pi].dir;
        return 1;
    }
    int qi = hl_type_param_index(t, port);
    if (qi >= 0 && (t->params[qi].flags & HL_PAR_INPUT)) {
        *dom = HL_DOMAIN_SIGNAL;
        *dir = HL_DIR_IN;
        return 1;
    }
    return 0;
}

/* Which side of its block a port sits on. */
static side side_of(const block *b, const rport *p, size_t power_index, size_t npower)
{
    int hyd = p->dom == HL_DOMAIN_HYDRAULIC;
    switch (b->sym) {
    case SYM_VALVE3:
    case SYM_VALVE2:
        if (!strcmp(p->name, "PA") || !strcmp(p->name, "PB"))
            return S_TOP;
        if (!strcmp(p->name, "PP") || !strcmp(p->name, "PT"))
            return S_BOTTOM;
        break;
    case SYM_CYL:
        if (hyd)
            return S_BOTTOM;
        if (p->dir == HL_DIR_POWER)
            return S_RIGHT;
        break;
    case SYM_PUMP:
        if (hyd)
            return power_index == 0 ? S_BOTTOM : S_TOP;
        break;
    case SYM_ACCU:
        if (hyd)
            return S_BOTTOM;
        break;
    case SYM_TANK:
        if (hyd)
            return S_TOP;
        break;
    case SYM_SOURCE:
        if (hyd)
            return S_RIGHT;
        break;
    default:
        break;
    }
    if (p->dir == HL_DIR_IN)
        return S_LEFT;
    if (p->dir == HL_DIR_OUT)
        return S_RIGHT;
    /* Sensors (S components) read their node from above. */
    if (b->type && b->type->kind == HL_KIND_S)
        return S_TOP;
    return power_index < (npower + 1) / 2 && npower > 1 ? S_LEFT
           : npower == 1                                 ? S_LEFT
                                                         : S_RIGHT;
}

static int add_port(block *b, const char *name, hl_domain dom, hl_dir dir, unsigned flags)
{
    rport *np = realloc(b->ports, (b->nports + 1) * sizeof *np);
    if (!np)
        return 0;
    b->ports = np;
    rport *p = &b->ports[b->nports++];
    memset(p, 0, sizeof *p);
    p->name = name;
    p->dom = dom;
    p->dir = dir;
    p->flags = flags;
    return 1;
}

/* The ports a block shows (see render.h). */
static int collect_ports(const hl_registry *reg, const hl_def_system *s, block *b, int all)
{
    const hl_def_comp *it = b->item;
    if (!it)
        return 1;
    if (!it->type) {
        for (size_t i = 0; i < it->sub->nports; i++) {
            hl_domain dom = HL_DOMAIN_HYDRAULIC;
            hl_dir dir = HL_DIR_POWER;
            boundary_info(reg, it->sub, it->sub->ports[i].name, &dom, &dir, 0);
            if (!add_port(b, it->sub->ports[i].name, dom, dir, 0))
                return 0;
        }
        return 1;
    }
    const hl_type *t = b->type;
    if (!t)
        return 1;
    for (int i = 0; i < t->nports; i++) {
        const hl_port_def *pd = &t->ports[i];
        int show = all || pd->dir == HL_DIR_POWER || t->kind == HL_KIND_S ||
                   port_connected(s, it->name, pd->name);
        if (show && !add_port(b, pd->name, pd->domain, pd->dir, pd->flags))
            return 0;
    }
    for (int i = 0; i < t->nparams; i++)
        if ((t->params[i].flags & HL_PAR_INPUT) &&
            port_connected(s, it->name, t->params[i].name))
            if (!add_port(b, t->params[i].name, HL_DOMAIN_SIGNAL, HL_DIR_IN, 0))
                return 0;
    return 1;
}

/* The block's orientation as the 2x2 part of an hl_draw transform (m0 m1 m2 m3): the
 * mirror (flip 'h': x -> -x; 'v': y -> -y) first, then the clockwise quarter turns
 * (screen y grows downwards, so a clockwise turn takes +x to +y). */
static void orient_matrix(const block *b, double m[4])
{
    double fx = b->flip == 'h' ? -1.0 : 1.0, fy = b->flip == 'v' ? -1.0 : 1.0;
    double co = b->rotate == 90 || b->rotate == 270 ? 0.0 : b->rotate == 180 ? -1.0 : 1.0;
    double si = b->rotate == 90 ? 1.0 : b->rotate == 270 ? -1.0 : 0.0;
    m[0] = co * fx;
    m[1] = si * fx;
    m[2] = -si * fy;
    m[3] = co * fy;
}

static side side_of_dir(double dx, double dy)
{
    return dx < -0.5 ? S_LEFT : dx > 0.5 ? S_RIGHT : dy < -0.5 ? S_TOP : S_BOTTOM;
}

static void lead_dir(side sd, double *dx, double *dy);

/* Turn the block's ports and box with its orientation (shape_block placed them upright). */
static void orient_block(block *b)
{
    b->sw = b->w;
    b->sh = b->h;
    if (!b->rotate && !b->flip)
        return;
    double m[4];
    orient_matrix(b, m);
    for (size_t i = 0; i < b->nports; i++) {
        rport *p = &b->ports[i];
        double x = p->dx, y = p->dy, ux, uy;
        p->dx = m[0] * x + m[2] * y;
        p->dy = m[1] * x + m[3] * y;
        lead_dir(p->sd, &ux, &uy);
        p->sd = side_of_dir(m[0] * ux + m[2] * uy, m[1] * ux + m[3] * uy);
    }
    if (b->rotate == 90 || b->rotate == 270) {
        b->w = b->sh;
        b->h = b->sw;
    }
}

/* Size the block and place its ports along its sides. */
static void shape_block(hl_draw *c, block *b)
{
    size_t npower = 0, count[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < b->nports; i++)
        npower += b->ports[i].dir == HL_DIR_POWER;
    for (size_t i = 0, k = 0; i < b->nports; i++) {
        rport *p = &b->ports[i];
        p->sd = side_of(b, p, k, npower);
        k += p->dir == HL_DIR_POWER;
        count[p->sd]++;
    }
    double w = 80.0, h = 56.0;
    switch (b->sym) {
    case SYM_VALVE3:
    case SYM_CYL:
        w = 120.0;
        h = 50.0;
        break;
    case SYM_VALVE2:
        w = 90.0;
        h = 50.0;
        break;
    case SYM_BOUNDARY:
        w = h = 18.0;
        break;
    case SYM_BOX:
    case SYM_SUBSYS: {
        /* Room for the type text in the middle and the port names along both sides. */
        const char *label = b->type ? strchr(b->type->name, '.') + 1 : "subsystem";
        double side_w[2] = {0.0, 0.0};
        for (size_t i = 0; i < b->nports; i++)
            if (b->ports[i].sd == S_LEFT || b->ports[i].sd == S_RIGHT)
                side_w[b->ports[i].sd] =
                    fmax(side_w[b->ports[i].sd],
                         hl_draw_text_width(c, b->ports[i].name, PORT_FONT) + 8.0);
        double text_w = hl_draw_text_width(c, label, 11.0);
        w = fmax(w, text_w + 16.0 + 2.0 * fmax(side_w[0], side_w[1]));
        break;
    }
    default:
        w = 64.0;
        h = 64.0;
    }
    size_t lr = count[S_LEFT] > count[S_RIGHT] ? count[S_LEFT] : count[S_RIGHT];
    size_t tb = count[S_TOP] > count[S_BOTTOM] ? count[S_TOP] : count[S_BOTTOM];
    h = fmax(h, 16.0 * (double)(lr + 1));
    w = fmax(w, 36.0 * (double)(tb + 1));
    b->w = w;
    b->h = h;
    size_t seen[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < b->nports; i++) {
        rport *p = &b->ports[i];
        double f = (double)(++seen[p->sd]) / (double)(count[p->sd] + 1);
        switch (p->sd) {
        case S_LEFT:
            p->dx = -w / 2;
            p->dy = -h / 2 + f * h;
            break;
        case S_RIGHT:
            p->dx = w / 2;
            p->dy = -h / 2 + f * h;
            break;
        case S_TOP:
            p->dx = -w / 2 + f * w;
            p->dy = -h / 2;
            break;
        case S_BOTTOM:
            p->dx = -w / 2 + f * w;
            p->dy = h / 2;
            break;
        }
    }
    orient_block(b);
}

/* Block index of a connection end, and the port in it; -1 when it names nothing drawn. */
static long find_end(const layout *L, const char *end, const rport **port)
{
    size_t n;
    const char *p;
    int dotted = split_end(end, &n, &p);
    for (size_t i = 0; i < L->n; i++) {
        const block *b = &L->b[i];
        if (dotted ? !(b->item && strlen(b->name) == n && strncmp(b->name, end, n) == 0)
                   : !(b->sym == SYM_BOUNDARY && strcmp(b->name, p) == 0))
            continue;
        for (size_t k = 0; k < b->nports; k++)
            if (strcmp(b->ports[k].name, p) == 0) {
                *port = &b->ports[k];
                return (long)i;
            }
    }
    return -1;
}

/* ------------------------------------------------------------------- layout ---- */

static void layout_hints(layout *L)
{
    /* The smallest uniform scale >= 1 that separates every pair of blocks (with room for
     * the name under each block) along x or along y. */
    double s = 1.0;
    for (size_t i = 0; i < L->n; i++)
        for (size_t j = i + 1; j < L->n; j++) {
            const block *a = &L->b[i], *b = &L->b[j];
            double dx = fabs(a->cx - b->cx), dy = fabs(a->cy - b->cy);
            double nx = (a->w + b->w) / 2 + 24.0, ny = (a->h + b->h) / 2 + 34.0;
            double need = fmin(dx > 0 ? nx / dx : HUGE_VAL, dy > 0 ? ny / dy : HUGE_VAL);
            if (isfinite(need) && need > s)
                s = need;
        }
    if (s > 50.0)
        s = 50.0;
    for (size_t i = 0; i < L->n; i++) {
        L->b[i].cx *= s;
        L->b[i].cy *= s;
        L->b[i].from_hints = 1;
    }
}

static int cmp_order(const void *a, const void *b)
{
    const block *x = *(const block *const *)a, *y = *(const block *const *)b;
    if (x->order < y->order)
        return -1;
    if (x->order > y->order)
        return 1;
    return 0;
}

/* Edges as block index pairs u -> v (signal out -> in; power from -> to as written, but
 * towards a sensor). */
static size_t build_edges(const layout *L, size_t (*e)[2])
{
    size_t ne = 0;
    for (size_t i = 0; i < L->sys->nconnects; i++) {
        const rport *pa = NULL, *pb = NULL;
        long a = find_end(L, L->sys->connects[i].from, &pa);
        long b = find_end(L, L->sys->connects[i].to, &pb);
        if (a < 0 || b < 0 || a == b)
            continue;
        /* Sensors (read-only power ports) follow the node they read. */
        if (pa->dir == HL_DIR_IN || pb->dir == HL_DIR_OUT || (pa->flags & HL_PORT_READ)) {
            long t = a;
            a = b;
            b = t;
        }
        e[ne][0] = (size_t)a;
        e[ne][1] = (size_t)b;
        ne++;
    }
    return ne;
}

static int layout_auto(layout *L)
{
    size_t n = L->n, ne;
    size_t (*e)[2] = malloc((L->sys->nconnects + 1) * sizeof *e);
    int *state = calloc(n + 1, sizeof *state);
    size_t *stack = malloc((n + 1) * sizeof *stack), *next = calloc(n + 1, sizeof *next);
    block **col = malloc((n + 1) * sizeof *col);
    if (!e || !state || !stack || !next || !col) {
        free(e);
        free(state);
        free(stack);
        free(next);
        free(col);
        return 0;
    }
    ne = build_edges(L, e);
    /* Break cycles: a depth-first search in load order drops edges back to the stack. */
    for (size_t r = 0; r < n; r++) {
        if (state[r])
            continue;
        size_t sp = 0;
        stack[sp++] = r;
        state[r] = 1;
        next[r] = 0;
        while (sp) {
            size_t u = stack[sp - 1];
            int pushed = 0;
            while (next[u] < ne) {
                size_t k = next[u]++;
                if (e[k][0] != u)
                    continue;
                size_t v = e[k][1];
                if (state[v] == 1) {
                    e[k][0] = e[k][1] = (size_t)-1; /* back edge */
                } else if (state[v] == 0) {
                    state[v] = 1;
                    next[v] = 0;
                    stack[sp++] = v;
                    pushed = 1;
                    break;
                }
            }
            if (!pushed && next[u] >= ne) {
                state[u] = 2;
                sp--;
            }
        }
    }
    /* Longest-path layers (the graph is acyclic now; n passes settle it). */
    for (size_t i = 0; i < n; i++)
        L->b[i].layer = 0;
    for (size_t pass = 0; pass < n; pass++) {
        int changed = 0;
        for (size_t k = 0; k < ne; k++) {
            if (e[k][0] == (size_t)-1)
                continue;
            block *u = &L->b[e[k][0]], *v = &L->b[e[k][1]];
            if (v->layer < u->layer + 1) {
                v->layer = u->layer + 1;
                changed = 1;
            }
        }
        if (!changed)
            break;
    }
    /* A block nothing leads to (a command, a tank, an accumulator) moves right to sit
     * just before the first block it feeds, instead of piling up in column 0. */
    for (size_t i = 0; i < n; i++) {
        int has_in = 0, first_out = -1;
        for (size_t k = 0; k < ne; k++) {
            if (e[k][0] == (size_t)-1)
                continue;
            has_in |= e[k][1] == i;
            if (e[k][0] == i && (first_out < 0 || L->b[e[k][1]].layer < first_out))
                first_out = L->b[e[k][1]].layer;
        }
        if (!has_in && first_out > 0)
            L->b[i].layer = first_out - 1;
    }
    int nlayers = 0;
    for (size_t i = 0; i < n; i++) {
        L->b[i].order = (double)i;
        if (L->b[i].layer + 1 > nlayers)
            nlayers = L->b[i].layer + 1;
    }
    /* Rows: two sweeps of the barycentre of each block's neighbours in earlier layers. */
    for (int sweep = 0; sweep < 2; sweep++)
        for (int l = 0; l < nlayers; l++) {
            size_t m = 0;
            for (size_t i = 0; i < n; i++)
                if (L->b[i].layer == l)
                    col[m++] = &L->b[i];
            for (size_t i = 0; i < m; i++) {
                double sum = 0.0;
                size_t cnt = 0;
                size_t self = (size_t)(col[i] - L->b);
                for (size_t k = 0; k < ne; k++) {
                    if (e[k][0] == (size_t)-1)
                        continue;
                    size_t other = e[k][0] == self ? e[k][1] : e[k][1] == self ? e[k][0] : n;
                    if (other < n && L->b[other].layer < l) {
                        sum += L->b[other].order;
                        cnt++;
                    }
                }
                if (cnt)
                    col[i]->order = sum / (double)cnt + 1e-6 * (double)self;
            }
            qsort(col, m, sizeof *col, cmp_order);
            for (size_t i = 0; i < m; i++)
                col[i]->order = (double)i;
        }
    /* Grid: column width from the widest block of the layer, one row height for all. */
    double rowh = 0.0, x = 0.0;
    for (size_t i = 0; i < n; i++)
        rowh = fmax(rowh, L->b[i].h);
    rowh += 60.0;
    for (int l = 0; l < nlayers; l++) {
        double cw = 0.0;
        for (size_t i = 0; i < n; i++)
            if (L->b[i].layer == l)
                cw = fmax(cw, L->b[i].w);
        for (size_t i = 0; i < n; i++)
            if (L->b[i].layer == l) {
                L->b[i].cx = x + cw / 2;
                L->b[i].cy = L->b[i].order * rowh;
            }
        x += cw + 90.0;
    }
    free(e);
    free(state);
    free(stack);
    free(next);
    free(col);
    return 1;
}

/* ------------------------------------------------------------------ drawing ---- */

static double X(const layout *L, double x) { return L->ox + x * L->sc; }
static double Y(const layout *L, double y) { return L->oy + y * L->sc; }

/* Draw a polyline given in block-local units (u, v in [-1, 1] of the half sizes). */
static void local_poly(const layout *L, const block *b, const double *uv, size_t n,
                       const hl_stroke *s, hl_color fill)
{
    double pts[2 * 32];
    if (n > 32)
        n = 32;
    for (size_t i = 0; i < n; i++) {
        pts[2 * i] = X(L, b->cx + uv[2 * i] * b->w / 2);
        pts[2 * i + 1] = Y(L, b->cy + uv[2 * i + 1] * b->h / 2);
    }
    if (fill.a)
        hl_draw_polygon(L->c, pts, n, fill, s);
    else
        hl_draw_polyline(L->c, pts, n, s);
}

static void arrow(const layout *L, const block *b, double u0, double v0, double u1, double v1,
                  const hl_stroke *s)
{
    double line[4] = {u0, v0, u1, v1};
    local_poly(L, b, line, 2, s, HL_NONE);
    /* Head: a filled triangle at (u1, v1), in canvas px so it keeps its shape. */
    double x1 = X(L, b->cx + u1 * b->w / 2), y1 = Y(L, b->cy + v1 * b->h / 2);
    double x0 = X(L, b->cx + u0 * b->w / 2), y0 = Y(L, b->cy + v0 * b->h / 2);
    double len = hypot(x1 - x0, y1 - y0);
    if (len <= 0)
        return;
    double ux = (x1 - x0) / len, uy = (y1 - y0) / len, hs = 6.0 * L->sc;
    double tri[6] = {x1, y1, x1 - ux * hs - uy * hs * 0.5, y1 - uy * hs + ux * hs * 0.5,
                     x1 - ux * hs + uy * hs * 0.5, y1 - uy * hs - ux * hs * 0.5};
    hl_draw_polygon(L->c, tri, 3, s->color, NULL);
}

static void draw_symbol(const layout *L, const block *b)
{
    hl_stroke s = {INK, 1.6 * L->sc, 0.0, 0.0};
    double x = X(L, b->cx - b->w / 2), y = Y(L, b->cy - b->h / 2);
    double w = b->w * L->sc, h = b->h * L->sc, cx = X(L, b->cx), cy = Y(L, b->cy);
    double r = fmin(w, h) * 0.36;
    switch (b->sym) {
    case SYM_PUMP: {
        hl_draw_circle(L->c, cx, cy, r, WHITE, &s);
        double tri[6] = {cx, cy - r, cx - r * 0.45, cy - r * 0.25, cx + r * 0.45,
                         cy - r * 0.25};
        hl_draw_polygon(L->c, tri, 3, INK, NULL);
        /* ISO 1219-1: an arrow across the circle means variable displacement; a fixed pump
         * has none */
        if (b->type && !strstr(b->type->name, "fixed")) {
            double ku = 1.2 * r / (b->w * L->sc / 2), kv = 1.2 * r / (b->h * L->sc / 2);
            arrow(L, b, -ku, kv, ku, -kv, &s);
        }
        break;
    }
    case SYM_SOURCE: {
        hl_draw_circle(L->c, cx, cy, r, WHITE, &s);
        double tri[6] = {cx + r, cy, cx + r * 0.35, cy - r * 0.4, cx + r * 0.35, cy + r * 0.4};
        hl_draw_polygon(L->c, tri, 3, INK, NULL);
        hl_text_style ts = {r * 0.9, INK, HL_ALIGN_CENTER, HL_VALIGN_MIDDLE, 0.0};
        hl_draw_text(L->c, cx - r * 0.25, cy, "p", &ts);
        break;
    }
    case SYM_ACCU: {
        /* A capsule (rectangle with round ends) split by the separating element. */
        double rw = r * 0.75, rh = r * 1.25;
        double pts[2 * 42];
        size_t k = 0;
        for (int i = 0; i <= 20; i++, k++) {
            double a = PI + PI * i / 20.0;
            pts[2 * k] = cx + rw * cos(a);
            pts[2 * k + 1] = cy - rh + rw + rw * sin(a);
        }
        for (int i = 0; i <= 20; i++, k++) {
            double a = PI * i / 20.0;
            pts[2 * k] = cx + rw * cos(a);
            pts[2 * k + 1] = cy + rh - rw + rw * sin(a);
        }
        hl_draw_polygon(L->c, pts, k, WHITE, &s);
        hl_draw_line(L->c, cx - rw, cy, cx + rw, cy, &s);
        break;
    }
    case SYM_VALVE3:
    case SYM_VALVE2: {
        int n = b->sym == SYM_VALVE3 ? 3 : 2;
        double sq = fmin(w / (n + 0.6), h * 0.9), x0 = cx - sq * n / 2, y0 = cy - sq / 2;
        hl_stroke thin = {INK, 1.2 * L->sc, 0.0, 0.0};
        for (int i = 0; i < n; i++)
            hl_draw_rect(L->c, x0 + i * sq, y0, sq, sq, WHITE, &s);
        /* Outer left square: parallel flow paths P -> A, B -> T; right: crossed. */
        block cell = *b;
        cell.w = sq / L->sc;
        cell.h = sq / L->sc;
        cell.cx = (x0 + sq / 2 - L->ox) / L->sc;
        cell.cy = (cy - L->oy) / L->sc;
        arrow(L, &cell, -0.5, 0.8, -0.5, -0.8, &thin);
        arrow(L, &cell, 0.5, -0.8, 0.5, 0.8, &thin);
        cell.cx = (x0 + sq * (n - 0.5) - L->ox) / L->sc;
        arrow(L, &cell, -0.5, 0.8, 0.5, -0.8, &thin);
        arrow(L, &cell, 0.5, 0.8, -0.5, -0.8, &thin);
        if (n == 3) {
            /* Closed centre: four blocked ports (T symbols). */
            cell.cx = (cx - L->ox) / L->sc;
            double t[4][4] = {{-0.5, 1.0, -0.5, 0.5},
                              {0.5, 1.0, 0.5, 0.5},
                              {-0.5, -1.0, -0.5, -0.5},
                              {0.5, -1.0, 0.5, -0.5}};
            for (int i = 0; i < 4; i++) {
                local_poly(L, &cell, t[i], 2, &thin, HL_NONE);
                double bar[4] = {t[i][2] - 0.2, t[i][3], t[i][2] + 0.2, t[i][3]};
                local_poly(L, &cell, bar, 2, &thin, HL_NONE);
            }
        }
        break;
    }
    case SYM_CYL: {
        double bx = x + w * 0.05, bw = w * 0.6, bh = h * 0.6, by = cy - bh / 2;
        hl_draw_rect(L->c, bx, by, bw, bh, WHITE, &s);
        double px = bx + bw * 0.35;
        hl_draw_rect(L->c, px - 2.0 * L->sc, by, 4.0 * L->sc, bh, INK, NULL);
        hl_draw_rect(L->c, px, cy - bh * 0.12, x + w - px, bh * 0.24, WHITE, &s);
        break;
    }
    case SYM_TANK: {
        double tw = r * 2.0, th = r * 1.2, ty = cy - th * 0.2;
        double u[8] = {cx - tw / 2, ty, cx - tw / 2, ty + th, cx + tw / 2, ty + th,
                       cx + tw / 2, ty};
        hl_draw_polyline(L->c, u, 4, &s);
        break;
    }
    case SYM_ORIFICE: {
        hl_draw_line(L->c, x, cy, x + w, cy, &s);
        double top[2 * 13], bot[2 * 13];
        for (int i = 0; i <= 12; i++) {
            double a = PI * i / 12.0, px = cx - r * 0.6 * cos(a);
            top[2 * i] = px;
            top[2 * i + 1] = cy - r * 0.8 + r * 0.55 * sin(a);
            bot[2 * i] = px;
            bot[2 * i + 1] = cy + r * 0.8 - r * 0.55 * sin(a);
        }
        hl_draw_polyline(L->c, top, 13, &s);
        hl_draw_polyline(L->c, bot, 13, &s);
        break;
    }
    case SYM_CHECK: {
        hl_draw_line(L->c, x, cy, cx - r * 0.3, cy, &s);
        hl_draw_line(L->c, cx + r * 0.3, cy, x + w, cy, &s);
        double seat[6] = {cx + r * 0.7, cy - r * 0.7, cx + r * 0.1, cy, cx + r * 0.7,
                          cy + r * 0.7};
        hl_draw_polyline(L->c, seat, 3, &s);
        hl_draw_circle(L->c, cx - r * 0.15, cy, r * 0.4, WHITE, &s);
        break;
    }
    case SYM_RELIEF: {
        double sq = r * 1.8;
        hl_draw_rect(L->c, cx - sq / 2, cy - sq / 2, sq, sq, WHITE, &s);
        block cell = *b;
        cell.w = sq / L->sc;
        cell.h = sq / L->sc;
        arrow(L, &cell, 0.2, 1.0, 0.2, -1.0, &s);
        double spring[2 * 8];
        for (int i = 0; i < 8; i++) {
            spring[2 * i] = cx + sq / 2 + (i % 2 ? 4.0 : -4.0) * L->sc + 6.0 * L->sc;
            spring[2 * i + 1] = cy - sq / 2 + sq * i / 7.0;
        }
        hl_draw_polyline(L->c, spring, 8, &s);
        hl_stroke pilot = {INK, 1.0 * L->sc, 3.0 * L->sc, 3.0 * L->sc};
        hl_draw_line(L->c, cx - sq / 2 - 6.0 * L->sc, cy + sq / 2, cx - sq / 2 - 6.0 * L->sc,
                     cy - sq / 2, &pilot);
        break;
    }
    case SYM_BOUNDARY: {
        double dm[8] = {cx, y, x + w, cy, cx, y + h, x, cy};
        hl_draw_polygon(L->c, dm, 4, WHITE, &s);
        break;
    }
    case SYM_SUBSYS:
    case SYM_BOX: {
        hl_stroke frame = s;
        if (b->sym == SYM_SUBSYS) {
            frame.dash_on = 6.0 * L->sc;
            frame.dash_off = 3.0 * L->sc;
        }
        hl_draw_rect(L->c, x, y, w, h, WHITE, &frame);
        const char *label = b->type ? strchr(b->type->name, '.') + 1 : "subsystem";
        hl_text_style ts = {11.0 * L->sc, INK, HL_ALIGN_CENTER, HL_VALIGN_MIDDLE, 0.0};
        hl_draw_text(L->c, cx, cy, label, &ts);
        break;
    }
    }
}

static void draw_block(const layout *L, const block *b, int with_name)
{
    hl_draw_set_class(L->c, "block");
    if (b->rotate || b->flip) {
        /* the upright symbol, turned about the block's centre as it is recorded */
        block up = *b;
        up.w = b->sw;
        up.h = b->sh;
        double m[6], px = X(L, b->cx), py = Y(L, b->cy);
        orient_matrix(b, m);
        m[4] = px - (m[0] * px + m[2] * py);
        m[5] = py - (m[1] * px + m[3] * py);
        hl_draw_set_transform(L->c, m);
        draw_symbol(L, &up);
        hl_draw_set_transform(L->c, NULL);
    } else {
        draw_symbol(L, b);
    }
    hl_draw_set_class(L->c, "port");
    for (size_t i = 0; i < b->nports; i++) {
        const rport *p = &b->ports[i];
        double px = X(L, b->cx + p->dx), py = Y(L, b->cy + p->dy);
        hl_draw_circle(L->c, px, py, 3.2 * L->sc, domain_color(p->dom), NULL);
        if (b->sym == SYM_BOUNDARY)
            continue;
        /* Port names sit inside the block, next to their dot. */
        hl_text_style ts = {PORT_FONT * L->sc, (hl_color){90, 90, 90, 255}, HL_ALIGN_LEFT,
                            HL_VALIGN_MIDDLE, 0.0};
        double tx = px, ty = py, pad = 5.0 * L->sc;
        switch (p->sd) {
        case S_LEFT:
            tx += pad;
            break;
        case S_RIGHT:
            tx -= pad;
            ts.halign = HL_ALIGN_RIGHT;
            break;
        case S_TOP:
            ty += pad + 3.0 * L->sc;
            ts.halign = HL_ALIGN_CENTER;
            break;
        case S_BOTTOM:
            ty -= pad + 3.0 * L->sc;
            ts.halign = HL_ALIGN_CENTER;
            break;
        }
        hl_draw_text(L->c, tx, ty, p->name, &ts);
    }
    if (with_name) {
        hl_draw_set_class(L->c, "name");
        hl_text_style ns = {12.0 * L->sc, INK, HL_ALIGN_CENTER, HL_VALIGN_TOP, 0.0};
        hl_draw_text(L->c, X(L, b->cx), Y(L, b->cy + b->h / 2 + 4.0), b->name, &ns);
    }
    hl_draw_set_class(L->c, NULL);
}

static void lead_dir(side sd, double *dx, double *dy)
{
    *dx = sd == S_LEFT ? -1.0 : sd == S_RIGHT ? 1.0 : 0.0;
    *dy = sd == S_TOP ? -1.0 : sd == S_BOTTOM ? 1.0 : 0.0;
}

/* Whether the segment (x0, y0)-(x1, y1) (horizontal or vertical, layout px) crosses the
 * inside of a block. */
static int segment_hits(const layout *L, double x0, double y0, double x1, double y1)
{
    for (size_t i = 0; i < L->n; i++) {
        const block *b = &L->b[i];
        double bx0 = b->cx - b->w / 2 + 1.0, bx1 = b->cx + b->w / 2 - 1.0;
        double by0 = b->cy - b->h / 2 + 1.0, by1 = b->cy + b->h / 2 - 1.0;
        if (fmax(x0, x1) > bx0 && fmin(x0, x1) < bx1 && fmax(y0, y1) > by0 &&
            fmin(y0, y1) < by1)
            return 1;
    }
    return 0;
}

static int route_hits(const layout *L, const double *p, size_t n)
{
    for (size_t i = 0; i + 1 < n; i++)
        if (segment_hits(L, p[2 * i], p[2 * i + 1], p[2 * i + 2], p[2 * i + 3]))
            return 1;
    return 0;
}

/* An orthogonal route from port a to port b: straight out of each port for PORT_LEAD, then one
 * or two bends. Of the candidate routes the first that crosses no block is taken. */
static void draw_wire(const layout *L, const block *ba, const rport *pa, const block *bb,
                      const rport *pb)
{
    double ax = ba->cx + pa->dx, ay = ba->cy + pa->dy, bx = bb->cx + pb->dx,
           by = bb->cy + pb->dy;
    double adx, ady, bdx, bdy;
    lead_dir(pa->sd, &adx, &ady);
    lead_dir(pb->sd, &bdx, &bdy);
    double a1x = ax + PORT_LEAD * adx, a1y = ay + PORT_LEAD * ady, b1x = bx + PORT_LEAD * bdx,
           b1y = by + PORT_LEAD * bdy;
    double mx = 0.5 * (a1x + b1x), my = 0.5 * (a1y + b1y);
    /* Middle points of the candidates (layout px): vertical-middle Z, horizontal-middle Z,
     * and the two L shapes. */
    double cand[4][4] = {{mx, a1y, mx, b1y},
                         {a1x, my, b1x, my},
                         {b1x, a1y, b1x, a1y},
                         {a1x, b1y, a1x, b1y}};
    int ah = ady == 0.0, bh = bdy == 0.0;
    int order[4] = {0, 1, 2, 3};
    if (!ah && !bh) {
        order[0] = 1;
        order[1] = 0;
    } else if (ah != bh) {
        order[0] = ah ? 2 : 3;
        order[1] = ah ? 3 : 2;
        order[2] = 0;
        order[3] = 1;
    }
    double route[2 * 6];
    size_t n = 0;
    for (int k = 0; k < 4; k++) {
        const double *c = cand[order[k]];
        double r[12] = {ax, ay, a1x, a1y, c[0], c[1], c[2], c[3], b1x, b1y, bx, by};
        memcpy(route, r, sizeof r);
        n = 6;
        /* Only the port leads may touch the two blocks themselves. */
        if (!route_hits(L, route + 2, 4))
            break;
        if (k == 3) {
            const double *c0 = cand[order[0]];
            double r0[12] = {ax, ay, a1x, a1y, c0[0], c0[1], c0[2], c0[3], b1x, b1y, bx, by};
            memcpy(route, r0, sizeof r0);
        }
    }
    double pts[2 * 6];
    for (size_t i = 0; i < n; i++) {
        pts[2 * i] = X(L, route[2 * i]);
        pts[2 * i + 1] = Y(L, route[2 * i + 1]);
    }
    hl_stroke s = domain_stroke(pa->dom == HL_DOMAIN_SIGNAL || pb->dom == HL_DOMAIN_SIGNAL
                                    ? HL_DOMAIN_SIGNAL
                                    : pa->dom,
                                L->sc);
    hl_draw_set_class(L->c, "wire");
    hl_draw_polyline(L->c, pts, n, &s);
    hl_draw_set_class(L->c, NULL);
}

static void draw_legend(const layout *L, double x, double y)
{
    static const struct {
        hl_domain d;
        const char *name;
    } rows[] = {{HL_DOMAIN_HYDRAULIC, "hydraulic"},
                {HL_DOMAIN_MECHANIC, "mechanic"},
                {HL_DOMAIN_ROTATIONAL, "rotational"},
                {HL_DOMAIN_SIGNAL, "signal"}};
    hl_draw_set_class(L->c, "legend");
    for (size_t i = 0; i < 4; i++) {
        hl_stroke s = domain_stroke(rows[i].d, 1.0);
        hl_draw_line(L->c, x, y, x + 26.0, y, &s);
        hl_text_style ts = {11.0, INK, HL_ALIGN_LEFT, HL_VALIGN_MIDDLE, 0.0};
        hl_draw_text(L->c, x + 32.0, y, rows[i].name, &ts);
        x += 40.0 + hl_draw_text_width(L->c, rows[i].name, 11.0) + 18.0;
    }
    hl_draw_set_class(L->c, NULL);
}

/* The system at `path` ("a.b"), or NULL. */
static const hl_def_system *find_system(const hl_def_system *root, const char *path)
{
    const hl_def_system *s = root;
    while (path && *path) {
        const char *dot = strchr(path, '.');
        size_t n = dot ? (size_t)(dot - path) : strlen(path);
        const hl_def_system *next = NULL;
        for (size_t i = 0; i < s->ncomps; i++)
            if (s->comps[i]->sub && strlen(s->comps[i]->name) == n &&
                strncmp(s->comps[i]->name, path, n) == 0)
                next = s->comps[i]->sub;
        if (!next)
            return NULL;
        s = next;
        path = dot ? dot + 1 : NULL;
    }
    return s;
}

static void layout_free(layout *L)
{
    for (size_t i = 0; i < L->n; i++)
        free(L->b[i].ports);
    free(L->b);
}

/* The blocks of the system o names laid out as the diagram places them: x/y hints kept
 * (scaled apart) when every item has them, else the automatic layout. meas measures text.
 * On failure L is freed. */
static hl_status build_layout(const hl_model *m, const hl_render_opts *o, hl_draw *meas,
                              layout *L, hl_diag *d)
{
    const hl_registry *reg = hl_model_registry(m);
    const hl_def_system *sys = find_system(hl_model_root_c(m), o->system);
    if (!sys)
        return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_none(),
                             "no subsystem '%s' in model '%s'", o->system, hl_model_name(m));
    size_t nitems = sys->ncomps + (o->system ? sys->nports : 0);
    if (nitems == 0)
        return hl_diag_error(d, HL_ERR_RANGE, hl_where_none(),
                             "nothing to draw: %s '%s' has no components",
                             o->system ? "subsystem" : "model",
                             o->system ? o->system : hl_model_name(m));
    *L = (layout){sys, calloc(nitems, sizeof(block)), 0, meas, 1.0, 0.0, 0.0};
    if (!L->b)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    int all_xy = !o->auto_layout;
    for (size_t i = 0; i < sys->ncomps; i++) {
        const hl_def_comp *it = sys->comps[i];
        block *b = &L->b[L->n++];
        b->name = it->name;
        b->item = it;
        b->type = it->type ? hl_registry_find(reg, it->type) : NULL;
        b->sym = it->type ? symbol_of(it->type) : SYM_SUBSYS;
        b->cx = it->x;
        b->cy = it->y;
        b->rotate = it->rotate;
        b->flip = it->flip;
        all_xy &= it->has_xy;
        if (!collect_ports(reg, sys, b, o->all_ports))
            goto nomem;
    }
    for (size_t i = 0; o->system && i < sys->nports; i++) {
        block *b = &L->b[L->n++];
        const hl_def_port *p = &sys->ports[i];
        b->name = p->name;
        b->sym = SYM_BOUNDARY;
        b->cx = p->x;
        b->cy = p->y;
        all_xy &= p->has_xy;
        hl_domain dom = HL_DOMAIN_HYDRAULIC;
        hl_dir dir = HL_DIR_POWER;
        boundary_info(reg, sys, p->name, &dom, &dir, 0);
        if (!add_port(b, p->name, dom, dir, 0))
            goto nomem;
    }
    for (size_t i = 0; i < L->n; i++)
        shape_block(meas, &L->b[i]);
    if (all_xy)
        layout_hints(L);
    else if (!layout_auto(L))
        goto nomem;
    return HL_OK;
nomem:
    layout_free(L);
    return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
}

hl_status hl_render_draw(const hl_model *m, const hl_render_opts *o, hl_draw **out,
                         hl_render_box **boxes, size_t *nboxes, hl_diag *d)
{
    *out = NULL;
    if (boxes) {
        *boxes = NULL;
        *nboxes = 0;
    }
    /* A measuring canvas for text widths; the real one is made once the size is known. */
    hl_draw *meas = hl_draw_create(1, 1, WHITE, d);
    if (!meas)
        return hl_draw_create_status(d);
    layout L;
    hl_status st = build_layout(m, o, meas, &L, d);
    if (st != HL_OK) {
        hl_draw_destroy(meas);
        return st;
    }
    const hl_def_system *sys = L.sys;

    /* Extents, with room for names under blocks and a title and legend. */
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (size_t i = 0; i < L.n; i++) {
        const block *b = &L.b[i];
        double nw = fmax(b->w, hl_draw_text_width(meas, b->name, 12.0));
        x0 = fmin(x0, b->cx - nw / 2 - PORT_LEAD);
        x1 = fmax(x1, b->cx + nw / 2 + PORT_LEAD);
        y0 = fmin(y0, b->cy - b->h / 2 - PORT_LEAD);
        y1 = fmax(y1, b->cy + b->h / 2 + 22.0);
    }
    const double margin = 24.0, title_h = 34.0, legend_h = 30.0;
    double lw = x1 - x0, lh = y1 - y0;
    double legend_w = 420.0;
    int W = o->width, H = o->height;
    if (W <= 0 || H <= 0) {
        W = (int)ceil(fmax(lw, legend_w) + 2 * margin);
        H = (int)ceil(lh + 2 * margin + title_h + legend_h);
        if (W > 8192 || H > 8192) {
            st = hl_diag_error(d, HL_ERR_RANGE, hl_where_none(),
                               "the diagram would be %dx%d px, more than 8192 each way; give "
                               "--size to fit it into a smaller image",
                               W, H);
            goto done;
        }
        L.sc = 1.0;
    } else {
        double sw = (W - 2 * margin) / lw, sh = (H - 2 * margin - title_h - legend_h) / lh;
        L.sc = fmin(sw, sh);
        if (!(L.sc > 0.0)) {
            st = hl_diag_error(d, HL_ERR_RANGE, hl_where_none(),
                               "the image (%dx%d px) is too small for the diagram", W, H);
            goto done;
        }
    }
    L.ox = 0.5 * W - 0.5 * (x0 + x1) * L.sc;
    L.oy = margin + title_h - y0 * L.sc;
    hl_draw *c = hl_draw_create(W, H, WHITE, d);
    if (!c) {
        st = hl_draw_create_status(d);
        goto done;
    }
    L.c = c;
    hl_text_style ts = {15.0, INK, HL_ALIGN_LEFT, HL_VALIGN_MIDDLE, 0.0};
    char title[300];
    snprintf(title, sizeof title, "%s%s%s", hl_model_name(m), o->system ? " / " : "",
             o->system ? o->system : "");
    hl_draw_set_class(c, "title");
    hl_draw_text(c, margin, margin + title_h * 0.4, title, &ts);
    for (size_t i = 0; i < sys->nconnects; i++) {
        const rport *pa = NULL, *pb = NULL;
        long a = find_end(&L, sys->connects[i].from, &pa);
        long b = find_end(&L, sys->connects[i].to, &pb);
        if (a >= 0 && b >= 0)
            draw_wire(&L, &L.b[a], pa, &L.b[b], pb);
    }
    for (size_t i = 0; i < L.n; i++)
        draw_block(&L, &L.b[i], 1);
    draw_legend(&L, margin, H - margin - legend_h * 0.3);
    if (boxes) {
        *boxes = malloc(L.n * sizeof **boxes);
        if (!*boxes) {
            hl_draw_destroy(c);
            goto nomem;
        }
        for (size_t i = 0; i < L.n; i++) {
            const block *b = &L.b[i];
            (*boxes)[i] = (hl_render_box){b->name, X(&L, b->cx - b->w / 2),
                                          Y(&L, b->cy - b->h / 2), b->w * L.sc, b->h * L.sc,
                                          b->from_hints};
        }
        *nboxes = L.n;
    }
    *out = c;
    goto done;
nomem:
    st = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
done:
    layout_free(&L);
    hl_draw_destroy(meas);
    return st;
}

hl_status hl_render_write(const hl_model *m, const hl_render_opts *o, const char *path,
                          hl_diag *d)
{
    if (!hl_draw_format_of(path))
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, 0),
                             "unknown image format: the output file name must end in .png "
                             "or .svg");
    hl_draw *c = NULL;
    hl_status s = hl_render_draw(m, o, &c, NULL, NULL, d);
    if (s == HL_OK)
        s = hl_draw_write(c, path, d);
    hl_draw_destroy(c);
    return s;
}

/* ------------------------------------------------------- the studio's symbols ---- */

static const char *const SIDE_NAMES[] = {"left", "right", "top", "bottom"};

/* One block as a JSON object: its place (centre, layout px), size, ports (offsets from the
 * centre) and its symbol as SVG elements drawn around the origin by draw_block, without
 * the name. The symbol is drawn on c at the origin (a copy of b centred there). */
static cJSON *block_json(hl_draw *c, const block *b, hl_diag *d)
{
    layout one = {NULL, NULL, 0, c, 1.0, 0.0, 0.0};
    block at0 = *b;
    at0.cx = at0.cy = 0.0;
    size_t first = hl_draw_count(c);
    draw_block(&one, &at0, 0);
    char *svg = NULL;
    if (hl_draw_svg_items(c, first, hl_draw_count(c), &svg, NULL, d) != HL_OK)
        return NULL;
    cJSON *o = cJSON_CreateObject(), *ports = cJSON_CreateArray();
    int ok = o && ports && cJSON_AddStringToObject(o, "name", b->name ? b->name : "") &&
             cJSON_AddStringToObject(o, "kind", b->item ? "item" : "port") &&
             cJSON_AddNumberToObject(o, "x", b->cx) && cJSON_AddNumberToObject(o, "y", b->cy) &&
             cJSON_AddNumberToObject(o, "w", b->w) && cJSON_AddNumberToObject(o, "h", b->h) &&
             cJSON_AddBoolToObject(o, "from_hints", b->from_hints) &&
             cJSON_AddNumberToObject(o, "rotate", b->rotate) &&
             cJSON_AddStringToObject(o, "flip", b->flip == 'h' ? "h" : b->flip == 'v' ? "v" : "") &&
             cJSON_AddStringToObject(o, "svg", svg);
    free(svg);
    if (ok)
        ok = cJSON_AddItemToObject(o, "ports", ports);
    else
        cJSON_Delete(ports);
    for (size_t i = 0; ok && i < b->nports; i++) {
        const rport *p = &b->ports[i];
        const hl_domain_info *di = hl_domain_get(p->dom);
        cJSON *e = cJSON_CreateObject();
        ok = e && cJSON_AddItemToArray(ports, e) && cJSON_AddStringToObject(e, "name", p->name) &&
             cJSON_AddNumberToObject(e, "x", p->dx) && cJSON_AddNumberToObject(e, "y", p->dy) &&
             cJSON_AddStringToObject(e, "side", SIDE_NAMES[p->sd]) &&
             cJSON_AddStringToObject(e, "domain", di ? di->name : "signal") &&
             cJSON_AddStringToObject(e, "dir", p->dir == HL_DIR_POWER ? "power"
                                               : p->dir == HL_DIR_IN  ? "in"
                                                                      : "out");
    }
    if (!ok) {
        cJSON_Delete(o);
        hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        return NULL;
    }
    return o;
}

static hl_status json_out(cJSON *root, char **out, size_t *len, hl_diag *d)
{
    char *text = root ? cJSON_PrintUnformatted(root) : NULL;
    cJSON_Delete(root);
    if (!text)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    *out = text;
    if (len)
        *len = strlen(text);
    return HL_OK;
}

hl_status hl_render_layout_json(const hl_model *m, const hl_render_opts *o, char **out,
                                size_t *len, hl_diag *d)
{
    *out = NULL;
    hl_draw *c = hl_draw_create(1, 1, WHITE, d);
    if (!c)
        return hl_draw_create_status(d);
    layout L;
    hl_status st = build_layout(m, o, c, &L, d);
    if (st != HL_OK) {
        hl_draw_destroy(c);
        return st;
    }
    cJSON *root = cJSON_CreateObject(), *blocks = cJSON_CreateArray();
    int ok = root && blocks && cJSON_AddItemToObject(root, "blocks", blocks);
    if (!ok)
        cJSON_Delete(blocks);
    if (ok && o->system)
        ok = cJSON_AddStringToObject(root, "system", o->system) != NULL;
    for (size_t i = 0; ok && i < L.n; i++) {
        cJSON *b = block_json(c, &L.b[i], d);
        ok = b && cJSON_AddItemToArray(blocks, b);
    }
    layout_free(&L);
    hl_draw_destroy(c);
    if (!ok) {
        cJSON_Delete(root);
        return hl_diag_errors(d) ? HL_ERR_NOMEM
                                 : hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                                                 "out of memory");
    }
    return json_out(root, out, len, d);
}

hl_status hl_render_symbols_json(const hl_registry *reg, char **out, size_t *len, hl_diag *d)
{
    *out = NULL;
    hl_draw *c = hl_draw_create(1, 1, WHITE, d);
    if (!c)
        return hl_draw_create_status(d);
    cJSON *root = cJSON_CreateObject(), *types = cJSON_CreateObject();
    int ok = root && types && cJSON_AddItemToObject(root, "types", types);
    if (!ok)
        cJSON_Delete(types);
    for (size_t i = 0; ok && i < hl_registry_count(reg); i++) {
        const hl_type *t = hl_registry_at(reg, i);
        block b;
        memset(&b, 0, sizeof b);
        b.name = t->name;
        b.type = t;
        b.sym = symbol_of(t->name);
        for (int k = 0; ok && k < t->nports; k++)
            ok = add_port(&b, t->ports[k].name, t->ports[k].domain, t->ports[k].dir,
                          t->ports[k].flags);
        if (ok) {
            shape_block(c, &b);
            cJSON *e = block_json(c, &b, d);
            ok = e && cJSON_AddItemToObject(types, t->name, e);
        }
        free(b.ports);
    }
    hl_draw_destroy(c);
    if (!ok) {
        cJSON_Delete(root);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    return json_out(root, out, len, d);
}
