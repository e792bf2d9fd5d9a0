/* telehandler_cosim — the telehandler's co-simulation (the paper's table 3,
 * shared/seeds/001 sections 4 and 5.2): the hydraulics and the mechanism as two models in
 * one process, each stepped by its own solver, exchanging values every communication
 * interval H.
 *
 *   telehandler_cosim MODEL.xml --interval H [--split NAME] [--stop T] [--set NAME=VALUE]...
 *
 * MODEL.xml is the coupled netlist (examples/telehandler/model.xml). The program reads it,
 * applies the --set overrides, and splits it at the component NAME (default "mech", the
 * mechanic.planar_mechanism) into two models with the same parameters and settings:
 *   - the hydraulics: every other component. Each mechanic port of NAME that was joined to
 *     a component (a cylinder's rod, a C port) is now driven by a
 *     mechanic.velocity_transformer whose velocity and position come from two signal.input
 *     blocks: the mechanism's v and x at the last communication point;
 *   - the mechanism: NAME alone, each of those ports loaded by a mechanic.force_source whose
 *     force comes from a signal.input: the rod force F = c + Zc*v of the hydraulics at the
 *     last communication point. NAME's exchange_steps is set to H/dt, so that it reads that
 *     force once per interval and its CVODE integrator, restarted there, advances over the
 *     whole interval (mechanic.planar_mechanism).
 * Signal ports of NAME joined to the hydraulics are forwarded the same way (a signal.input
 * on the reading side). The hydraulics keep the fixed TLM step; the mechanism's states are
 * integrated by CVODE with the force held over each interval.
 *
 * Scheme (Jacobi, zero-order hold): at t = 0, H, 2H, ... each model gets the other's
 * outputs at that instant and holds them over the next interval; then both advance by H.
 * This is what the paper's AMESim-Virtual.Lab co-simulation exchanges (AMESim computes the
 * actuator forces, Virtual.Lab returns positions and velocities, section 4).
 *
 * Output: the logged variables of both models, time first, as CSV on standard output (the
 * netlist's <log> list: mechanism variables from the mechanism, the rest from the
 * hydraulics); on standard error a summary with the CPU time of the stepping loop. Exit
 * code 0 when both models ran to the end, 1 when one failed (what was logged up to the
 * failure is still written, and the reason is on standard error), 2 for wrong usage, 3 for
 * a model that cannot be read or split.
 *
 * Only the public headers (core/include/hoplite/, netlist/netlist.h) and the built-in
 * library's registration are used; values cross between the models through
 * hoplite/embed.h.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hoplite/hoplite.h>

#include <hoplite/library.h>
#include <hoplite/netlist.h>

enum { MAX_LINKS = 16, NAME_LEN = 200 };

/* One port of the split component joined to the rest of the model. */
typedef struct link {
    char port[NAME_LEN];  /* the split component's port ("A1") */
    char other[2 * NAME_LEN + 2]; /* the other end ("tba.P3") */
    int mech;             /* 1: a mechanic power port; 0: a signal */
    int to_hyd;           /* signals: 1 when the split component's output feeds the rest */
    /* variable indices, found after init */
    long h_f, h_v, h_x;   /* mechanic: hydraulics' rod force (read), v and x inputs (set) */
    long m_f, m_v, m_x;   /* mechanic: mechanism's force input (set), v and x (read) */
    long from, to;        /* signals: read in one model, set in the other */
} link;

typedef struct split {
    hl_model *hyd, *mech;
    link links[MAX_LINKS];
    int nlinks;
} split;

static void print_diag(const hl_diag *d)
{
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        char buf[2048];
        hl_msg_format(hl_diag_get(d, i), buf, sizeof buf);
        fprintf(stderr, "%s\n", buf);
    }
}

/* A name composed of at most three parts shorter than NAME_LEN (split_end and main refuse
 * longer ones), so the buffer always holds it. */
typedef struct nbuf {
    char s[4 * NAME_LEN];
} nbuf;

static const char *nb(nbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static const char *nb(nbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(b->s, sizeof b->s, fmt, ap);
    va_end(ap);
    return b->s;
}

static hl_where loc_where(const hl_loc *l)
{
    return hl_where_file(l->file, l->line);
}

/* "comp.port" -> comp and port; 0 when s has no dot. */
static int split_end(const char *s, char *comp, char *port)
{
    const char *dot = strchr(s, '.');
    if (!dot || (size_t)(dot - s) >= NAME_LEN || strlen(dot + 1) >= NAME_LEN)
        return 0;
    memcpy(comp, s, (size_t)(dot - s));
    comp[dot - s] = '\0';
    strcpy(port, dot + 1);
    return 1;
}

/* Copies component c (type, parameters, start values, layout) into system s of m. */
static hl_status copy_comp(hl_model *m, const hl_def_comp *c, hl_def_comp **out)
{
    hl_def_system *s = hl_model_root(m);
    hl_status st = hl_def_add_component(m, s, c->type, c->name, loc_where(&c->loc), out);
    for (size_t i = 0; st == HL_OK && i < c->nparams; i++)
        st = hl_def_set_param(m, *out, c->params[i].name, c->params[i].value,
                              loc_where(&c->params[i].loc));
    for (size_t i = 0; st == HL_OK && i < c->nstarts; i++)
        st = hl_def_set_start(m, *out, c->starts[i].port, c->starts[i].var,
                              c->starts[i].value, loc_where(&c->starts[i].loc));
    if (st == HL_OK && c->has_xy)
        hl_def_set_xy(*out, c->x, c->y);
    return st;
}

static hl_status add(hl_model *m, const char *type, const char *name, const char *par,
                     const char *value)
{
    hl_def_comp *c = NULL;
    hl_status st = hl_def_add_component(m, hl_model_root(m), type, name, hl_where_none(), &c);
    if (st == HL_OK && par)
        st = hl_def_set_param(m, c, par, value, hl_where_none());
    return st;
}

static hl_status con(hl_model *m, const char *from, const char *to)
{
    return hl_def_add_connect(m, hl_model_root(m), from, to, hl_where_none());
}

/* The hydraulics and the mechanism from the definition of a. */
static hl_status make_split(const hl_registry *reg, hl_model *a, const char *name, hl_diag *d,
                            split *sp)
{
    const hl_def_system *root = hl_model_root_c(a);
    const hl_def_comp *sc = hl_def_find(root, name);
    hl_where nowhere = hl_where_file(hl_model_source(a), 0);
    if (strlen(name) >= NAME_LEN || !sc || !sc->type)
        return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, nowhere,
                             "no component '%s' to split the model at", name);
    const hl_type *st_type = hl_registry_find(reg, sc->type);
    if (hl_type_param_index(st_type, "exchange_steps") < 0)
        return hl_diag_error(d, HL_ERR_USAGE, loc_where(&sc->loc),
                             "'%s' (%s) has no parameter exchange_steps: the split component "
                             "must integrate its own states over a communication interval",
                             name, sc->type);
    hl_model *m[2] = {hl_model_create(reg, "hydraulics", d), hl_model_create(reg, "mechanism", d)};
    sp->hyd = m[0];
    sp->mech = m[1];
    if (!m[0] || !m[1])
        return HL_ERR_NOMEM;
    hl_status st = HL_OK;
    for (int k = 0; k < 2; k++) {
        *hl_model_settings(m[k]) = *hl_model_settings_c(a);
        hl_model_set_source(m[k], hl_model_source(a));
        for (size_t i = 0; st == HL_OK && i < root->nparams; i++)
            st = hl_def_add_param(m[k], hl_model_root(m[k]), root->params[i].name,
                                  root->params[i].value, loc_where(&root->params[i].loc));
        for (size_t i = 0; st == HL_OK && i < hl_model_nplugins(a); i++)
            st = hl_def_add_plugin(m[k], hl_model_plugin(a, i)->path,
                                   loc_where(&hl_model_plugin(a, i)->loc));
    }
    for (size_t i = 0; st == HL_OK && i < root->ncomps; i++) {
        const hl_def_comp *c = root->comps[i];
        if (!c->type)
            return hl_diag_error(d, HL_ERR_USAGE, loc_where(&c->loc),
                                 "'%s' is a subsystem: the split handles flat models only",
                                 c->name);
        hl_def_comp *copy;
        st = copy_comp(c == sc ? m[1] : m[0], c, &copy);
    }
    /* connections: within the hydraulics kept; those of the split component become links */
    for (size_t i = 0; st == HL_OK && i < root->nconnects; i++) {
        const hl_def_connect *cn = &root->connects[i];
        char c1[NAME_LEN], p1[NAME_LEN], c2[NAME_LEN], p2[NAME_LEN];
        if (!split_end(cn->from, c1, p1) || !split_end(cn->to, c2, p2))
            return hl_diag_error(d, HL_ERR_USAGE, loc_where(&cn->loc),
                                 "connection %s - %s: the split handles comp.port ends only",
                                 cn->from, cn->to);
        int s1 = strcmp(c1, name) == 0, s2 = strcmp(c2, name) == 0;
        if (!s1 && !s2) {
            st = hl_def_add_connect(m[0], hl_model_root(m[0]), cn->from, cn->to,
                                    loc_where(&cn->loc));
            continue;
        }
        if (s1 && s2)
            return hl_diag_error(d, HL_ERR_USAGE, loc_where(&cn->loc),
                                 "'%s' is connected to itself", name);
        if (sp->nlinks == MAX_LINKS)
            return hl_diag_error(d, HL_ERR_LIMIT, loc_where(&cn->loc),
                                 "more than %d connections of '%s'", MAX_LINKS, name);
        link *l = &sp->links[sp->nlinks++];
        memset(l, 0, sizeof *l);
        strcpy(l->port, s1 ? p1 : p2);
        strcpy(l->other, s1 ? cn->to : cn->from);
        int pi = hl_type_port_index(st_type, l->port);
        if (pi < 0)
            return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, loc_where(&cn->loc),
                                 "%s has no port '%s'", sc->type, l->port);
        const hl_port_def *pd = &st_type->ports[pi];
        nbuf src, in, dev;
        if (pd->domain == HL_DOMAIN_MECHANIC) {
            /* hydraulics: velocity source with v and x inputs; mechanism: force source */
            l->mech = 1;
            nb(&dev, "cosim_%s", l->port);
            st = add(m[0], "mechanic.velocity_transformer", dev.s, NULL, NULL);
            if (st == HL_OK)
                st = con(m[0], nb(&in, "%s.Pm1", dev.s), l->other);
            for (int k = 0; st == HL_OK && k < 2; k++) {
                const char *var = k ? "x" : "v";
                st = add(m[0], "signal.input", nb(&src, "cosim_%s_%s", l->port, var), NULL,
                         NULL);
                if (st == HL_OK)
                    st = con(m[0], nb(&src, "cosim_%s_%s.out", l->port, var),
                             nb(&in, "%s.%s", dev.s, var));
            }
            hl_def_comp *fs = NULL;
            if (st == HL_OK)
                st = hl_def_add_component(m[1], hl_model_root(m[1]), "mechanic.force_source",
                                          dev.s, hl_where_none(), &fs);
            /* the start values of the other end's port (a cylinder's rod position): the
             * mechanism checks its start angles against them */
            char oc[NAME_LEN], op[NAME_LEN];
            const hl_def_comp *other = split_end(l->other, oc, op) ? hl_def_find(root, oc)
                                                                   : NULL;
            for (size_t j = 0; st == HL_OK && other && j < other->nstarts; j++)
                if (strcmp(other->starts[j].port, op) == 0)
                    st = hl_def_set_start(m[1], fs, "P1", other->starts[j].var,
                                          other->starts[j].value,
                                          loc_where(&other->starts[j].loc));
            if (st == HL_OK)
                st = con(m[1], nb(&in, "%s.P1", dev.s), nb(&src, "%s.%s", name, l->port));
            if (st == HL_OK)
                st = add(m[1], "signal.input", nb(&src, "cosim_%s_F", l->port), NULL, NULL);
            if (st == HL_OK)
                st = con(m[1], nb(&src, "cosim_%s_F.out", l->port), nb(&in, "%s.F", dev.s));
        } else if (pd->domain == HL_DOMAIN_SIGNAL) {
            /* the reading side gets a signal.input named after the port */
            l->to_hyd = pd->dir == HL_DIR_OUT;
            hl_model *reader = l->to_hyd ? m[0] : m[1];
            st = add(reader, "signal.input", nb(&src, "cosim_%s", l->port), NULL, NULL);
            if (st == HL_OK)
                st = con(reader, nb(&src, "cosim_%s.out", l->port),
                         l->to_hyd ? l->other : nb(&in, "%s.%s", name, l->port));
        } else {
            return hl_diag_error(d, HL_ERR_USAGE, loc_where(&cn->loc),
                                 "connection %s - %s: only mechanic and signal ports can be "
                                 "split", cn->from, cn->to);
        }
    }
    size_t nl = strlen(name);
    for (size_t i = 0; st == HL_OK && i < hl_model_nlogdefs(a); i++) {
        const hl_def_log *lg = hl_model_logdef(a, i);
        int mine = strncmp(lg->var, name, nl) == 0 && lg->var[nl] == '.';
        st = hl_def_add_log(mine ? m[1] : m[0], lg->var, loc_where(&lg->loc));
    }
    return st;
}

static long need(hl_model *m, const char *name, hl_diag *d)
{
    long i = hl_model_variable_find(m, name);
    if (i < 0)
        hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_none(),
                      "the %s model has no variable '%s'", hl_model_name(m), name);
    return i;
}

/* Finds the exchanged variables of both initialised models; -1 when one is missing. */
static int find_links(split *sp, const char *name, hl_diag *d)
{
    nbuf b;
    int bad = 0;
    for (int i = 0; i < sp->nlinks; i++) {
        link *l = &sp->links[i];
        if (l->mech) {
            bad |= (l->h_f = need(sp->hyd, nb(&b, "cosim_%s.Pm1.F", l->port), d)) < 0;
            bad |= (l->h_v = need(sp->hyd, nb(&b, "cosim_%s_v.out", l->port), d)) < 0;
            bad |= (l->h_x = need(sp->hyd, nb(&b, "cosim_%s_x.out", l->port), d)) < 0;
            bad |= (l->m_f = need(sp->mech, nb(&b, "cosim_%s_F.out", l->port), d)) < 0;
            bad |= (l->m_v = need(sp->mech, nb(&b, "%s.%s.v", name, l->port), d)) < 0;
            bad |= (l->m_x = need(sp->mech, nb(&b, "%s.%s.x", name, l->port), d)) < 0;
        } else {
            hl_model *reader = l->to_hyd ? sp->hyd : sp->mech;
            bad |= (l->to = need(reader, nb(&b, "cosim_%s.out", l->port), d)) < 0;
            const char *from = l->to_hyd ? nb(&b, "%s.%s", name, l->port) : l->other;
            bad |= (l->from = need(l->to_hyd ? sp->mech : sp->hyd, from, d)) < 0;
        }
    }
    return bad ? -1 : 0;
}

/* The communication point: each model's inputs from the other's current outputs. */
static hl_status exchange(split *sp, int to_hyd, int to_mech)
{
    hl_status st = HL_OK;
    for (int i = 0; st == HL_OK && i < sp->nlinks; i++) {
        const link *l = &sp->links[i];
        if (l->mech) {
            if (to_mech)
                st = hl_model_variable_set(sp->mech, (size_t)l->m_f,
                                           hl_model_variable_value(sp->hyd, (size_t)l->h_f));
            if (st == HL_OK && to_hyd)
                st = hl_model_variable_set(sp->hyd, (size_t)l->h_v,
                                           hl_model_variable_value(sp->mech, (size_t)l->m_v));
            if (st == HL_OK && to_hyd)
                st = hl_model_variable_set(sp->hyd, (size_t)l->h_x,
                                           hl_model_variable_value(sp->mech, (size_t)l->m_x));
        } else if (l->to_hyd ? to_hyd : to_mech) {
            hl_model *from = l->to_hyd ? sp->mech : sp->hyd, *to = l->to_hyd ? sp->hyd : sp->mech;
            st = hl_model_variable_set(to, (size_t)l->to,
                                       hl_model_variable_value(from, (size_t)l->from));
        }
    }
    return st;
}

/* The hydraulics' inputs take the mechanism's start state (positions, velocities, the
 * equivalent masses the cylinders size their volume floors with) before its init. */
static hl_status seed_hydraulics(split *sp, const char *name, hl_diag *d)
{
    hl_def_system *root = hl_model_root(sp->hyd);
    hl_status st = HL_OK;
    for (int i = 0; st == HL_OK && i < sp->nlinks; i++) {
        const link *l = &sp->links[i];
        if (!l->mech)
            continue;
        const char *var[3] = {"v", "x", "me"};
        for (int k = 0; st == HL_OK && k < 3; k++) {
            nbuf b, v;
            long j = need(sp->mech, nb(&b, "%s.%s.%s", name, l->port, var[k]), d);
            if (j < 0)
                return HL_ERR_UNKNOWN_NAME;
            nb(&v, "%.17g", hl_model_variable_value(sp->mech, (size_t)j));
            if (k < 2)
                nb(&b, "cosim_%s_%s", l->port, var[k]);
            else
                nb(&b, "cosim_%s", l->port);
            st = hl_def_set_param(sp->hyd, hl_def_find(root, b.s), k < 2 ? "y" : "m_e", v.s,
                                  hl_where_none());
        }
    }
    return st;
}

static void write_csv(const hl_model *h, const hl_model *m)
{
    size_t n = hl_results_nsamples(h) < hl_results_nsamples(m) ? hl_results_nsamples(h)
                                                               : hl_results_nsamples(m);
    const hl_model *both[2] = {h, m};
    printf("time");
    for (int k = 0; k < 2; k++)
        for (size_t i = 0; i < hl_results_nvars(both[k]); i++)
            printf(",%s", hl_results_name(both[k], i));
    printf("\n");
    const double *t = hl_results_time(h);
    for (size_t s = 0; s < n; s++) {
        printf("%.17g", t[s]);
        for (int k = 0; k < 2; k++)
            for (size_t i = 0; i < hl_results_nvars(both[k]); i++)
                printf(",%.17g", hl_results_values(both[k], i)[s]);
        printf("\n");
    }
}

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int usage(void)
{
    fprintf(stderr, "usage: telehandler_cosim MODEL.xml --interval SECONDS [--split NAME] "
                    "[--stop T] [--set NAME=VALUE]...\n");
    return 2;
}

int main(int argc, char **argv)
{
    const char *path = NULL, *name = "mech";
    double interval = 0.0, stop = NAN;
    const char **sets = calloc((size_t)argc, sizeof *sets);
    int nsets = 0;
    if (!sets)
        return 1;
    for (int i = 1; i < argc; i++) {
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end = NULL;
        if (strcmp(argv[i], "--interval") == 0 && v) {
            interval = strtod(v, &end);
            i++;
        } else if (strcmp(argv[i], "--stop") == 0 && v) {
            stop = strtod(v, &end);
            i++;
        } else if (strcmp(argv[i], "--split") == 0 && v) {
            name = v;
            i++;
        } else if (strcmp(argv[i], "--set") == 0 && v) {
            sets[nsets++] = v;
            i++;
        } else if (argv[i][0] != '-' && !path) {
            path = argv[i];
        } else {
            fprintf(stderr, "telehandler_cosim: unknown argument '%s'\n", argv[i]);
            free(sets);
            return usage();
        }
        if (end && (*end || end == v)) {
            fprintf(stderr, "telehandler_cosim: '%s' is not a number\n", v);
            free(sets);
            return usage();
        }
    }
    if (!path || !(interval > 0.0)) {
        free(sets);
        return usage();
    }
    hl_diag *d = hl_diag_create();
    hl_registry *reg = d ? hl_registry_create(d) : NULL;
    hl_model *a = NULL;
    split sp = {0};
    int rc = 3;
    if (!reg || hl_library_register(reg, d) != HL_OK ||
        hl_netlist_read(reg, path, NULL, d, &a) != HL_OK)
        goto out;
    for (int i = 0; i < nsets; i++)
        if (hl_model_override_arg(a, sets[i], hl_where_file("--set", 0)) != HL_OK)
            goto out;
    if (!isnan(stop))
        hl_model_settings(a)->stop = stop;
    const double dt = hl_model_settings_c(a)->step;
    const long k = lround(interval / dt);
    if (k < 1 || fabs((double)k * dt - interval) > 1e-9 * interval) {
        hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                      "the interval %g s is not a whole number of steps of %g s", interval, dt);
        goto out;
    }
    if (make_split(reg, a, name, d, &sp) != HL_OK)
        goto out;
    char ks[32];
    snprintf(ks, sizeof ks, "%ld", k);
    if (hl_def_set_param(sp.mech, hl_def_find(hl_model_root(sp.mech), name), "exchange_steps",
                         ks, hl_where_none()) != HL_OK)
        goto out;
    hl_run_opts o = hl_run_opts_default();
    o.threads = 1;
    rc = 1;
    double c0 = cpu_s();
    if (hl_model_init(sp.mech, &o) != HL_OK || seed_hydraulics(&sp, name, d) != HL_OK ||
        hl_model_init(sp.hyd, &o) != HL_OK || find_links(&sp, name, d) != 0 ||
        exchange(&sp, 0, 1) != HL_OK)
        goto out;
    hl_status st = HL_OK;
    long nex = 0;
    while (st == HL_OK && !hl_model_complete(sp.hyd)) {
        st = hl_model_step(sp.hyd, k);
        if (st == HL_OK)
            st = hl_model_step(sp.mech, k);
        if (st == HL_OK)
            st = exchange(&sp, 1, 1);
        nex++;
    }
    double cpu = cpu_s() - c0;
    hl_model_finish(sp.hyd);
    hl_model_finish(sp.mech);
    write_csv(sp.hyd, sp.mech);
    fprintf(stderr,
            "telehandler_cosim: %s split at '%s': hydraulics %zu components, mechanism %zu; "
            "interval %g s (%ld steps of %g s), %ld exchanges to t = %g s; stepping %.3f s "
            "CPU; %s\n",
            path, name, hl_model_ncomponents(sp.hyd), hl_model_ncomponents(sp.mech),
            interval, k, dt, nex, hl_model_time(sp.hyd), cpu,
            st == HL_OK ? "complete" : "FAILED");
    if (st == HL_OK && fflush(stdout) == 0 && !ferror(stdout))
        rc = 0;
out:
    print_diag(d);
    hl_model_destroy(sp.hyd);
    hl_model_destroy(sp.mech);
    hl_model_destroy(a);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    free(sets);
    return rc;
}
