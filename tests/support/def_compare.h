/* hoplite tests — two definition trees compared field by field (the netlist round trip:
 * tests/netlist/test_netlist_roundtrip.c, tests/fuzz/fuzz_netlist.c). Locations (file,
 * line) are not compared: a tree read back from written text comes from another file.
 * dc_compare_models returns 0 when the two are the same model, else prints the first
 * difference ("trees differ at root/load/params[0]: value: ...") to stderr and returns 1.
 */
#ifndef HOPLITE_DEF_COMPARE_H
#define HOPLITE_DEF_COMPARE_H

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <hoplite/hoplite.h>

/* Each check prints where the trees differ ("root/load/params[0].value") and fails. */
#define DC_DIFF(path, ...)                                                                 \
    do {                                                                                   \
        fprintf(stderr, "trees differ at %s: ", path);                                     \
        fprintf(stderr, __VA_ARGS__);                                                      \
        fputc('\n', stderr);                                                               \
        return 1;                                                                          \
    } while (0)

static inline int dc_same_str(const char *a, const char *b)
{
    return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

/* Doubles must come back bit for bit (the writer's shortest round-trip form). */
static inline int dc_same_dbl(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

#define DC_STR(path, field, a, b)                                                          \
    do {                                                                                   \
        if (!dc_same_str((a), (b)))                                                        \
            DC_DIFF(path, "%s: '%s' vs '%s'", field, (a) ? (a) : "(null)",                 \
                    (b) ? (b) : "(null)");                                                 \
    } while (0)
#define DC_DBL(path, field, a, b)                                                          \
    do {                                                                                   \
        if (!dc_same_dbl((a), (b)))                                                        \
            DC_DIFF(path, "%s: %.17g vs %.17g", field, (a), (b));                          \
    } while (0)
#define DC_N(path, field, a, b)                                                            \
    do {                                                                                   \
        if ((a) != (b))                                                                    \
            DC_DIFF(path, "%s: %zu vs %zu", field, (size_t)(a), (size_t)(b));              \
    } while (0)

/* A path in the tree for messages, truncated if it must be (it is only printed). */
static inline void dc_subpath(char *out, size_t n, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static inline void dc_subpath(char *out, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(out, n, fmt, ap);
    va_end(ap);
}

static inline int dc_compare_params(const char *path, const char *what,
                                    const hl_def_param *a, size_t na, const hl_def_param *b,
                                    size_t nb)
{
    DC_N(path, what, na, nb);
    for (size_t i = 0; i < na; i++) {
        char p[512];
        dc_subpath(p, sizeof p, "%s/%s[%zu]", path, what, i);
        DC_STR(p, "name", a[i].name, b[i].name);
        DC_STR(p, "value", a[i].value, b[i].value);
    }
    return 0;
}

static inline int dc_compare_systems(const char *path, const hl_def_system *a,
                                     const hl_def_system *b);

static inline int dc_compare_comp(const char *path, const hl_def_comp *a,
                                  const hl_def_comp *b)
{
    DC_STR(path, "type", a->type, b->type);
    DC_STR(path, "name", a->name, b->name);
    if (dc_compare_params(path, "params", a->params, a->nparams, b->params, b->nparams))
        return 1;
    DC_N(path, "nstarts", a->nstarts, b->nstarts);
    for (size_t i = 0; i < a->nstarts; i++) {
        char p[512];
        dc_subpath(p, sizeof p, "%s/starts[%zu]", path, i);
        DC_STR(p, "port", a->starts[i].port, b->starts[i].port);
        DC_STR(p, "var", a->starts[i].var, b->starts[i].var);
        DC_STR(p, "value", a->starts[i].value, b->starts[i].value);
    }
    DC_N(path, "rotate", a->rotate, b->rotate);
    DC_N(path, "flip", a->flip, b->flip);
    DC_N(path, "has_xy", a->has_xy, b->has_xy);
    if (a->has_xy) {
        DC_DBL(path, "x", a->x, b->x);
        DC_DBL(path, "y", a->y, b->y);
    }
    if (!a->sub != !b->sub)
        DC_DIFF(path, "subsystem on one side only");
    return a->sub ? dc_compare_systems(path, a->sub, b->sub) : 0;
}

static inline int dc_compare_systems(const char *path, const hl_def_system *a,
                                     const hl_def_system *b)
{
    DC_STR(path, "name", a->name, b->name);
    if (!a->file_ref != !b->file_ref)
        DC_DIFF(path, "file subsystem on one side only");
    /* A file reference may be spelled differently after a write to another folder; what
     * must agree is the file it reaches (the reader stores it cleaned and resolved). An
     * inline system's source is simply the file it was read from, so it is not compared. */
    if (a->file_ref)
        DC_STR(path, "source (resolved file_ref)", a->source, b->source);
    DC_DBL(path, "step", a->step, b->step);
    if (dc_compare_params(path, "parameters", a->params, a->nparams, b->params, b->nparams))
        return 1;
    DC_N(path, "nports", a->nports, b->nports);
    for (size_t i = 0; i < a->nports; i++) {
        char p[512];
        dc_subpath(p, sizeof p, "%s/ports[%zu]", path, i);
        DC_STR(p, "name", a->ports[i].name, b->ports[i].name);
        DC_N(p, "has_xy", a->ports[i].has_xy, b->ports[i].has_xy);
        if (a->ports[i].has_xy) {
            DC_DBL(p, "x", a->ports[i].x, b->ports[i].x);
            DC_DBL(p, "y", a->ports[i].y, b->ports[i].y);
        }
    }
    DC_N(path, "ncomps", a->ncomps, b->ncomps);
    for (size_t i = 0; i < a->ncomps; i++) {
        char p[512];
        dc_subpath(p, sizeof p, "%s/%s", path, a->comps[i]->name ? a->comps[i]->name : "?");
        if (dc_compare_comp(p, a->comps[i], b->comps[i]))
            return 1;
    }
    DC_N(path, "nconnects", a->nconnects, b->nconnects);
    for (size_t i = 0; i < a->nconnects; i++) {
        char p[512];
        dc_subpath(p, sizeof p, "%s/connects[%zu]", path, i);
        DC_STR(p, "from", a->connects[i].from, b->connects[i].from);
        DC_STR(p, "to", a->connects[i].to, b->connects[i].to);
    }
    return 0;
}

/* 0 when the two definitions are the same model; else prints the first difference. */
static inline int dc_compare_models(hl_model *a, hl_model *b)
{
    DC_STR("model", "name", hl_model_name(a), hl_model_name(b));
    const hl_sim_settings *sa = hl_model_settings(a), *sb = hl_model_settings(b);
    DC_DBL("simulation", "start", sa->start, sb->start);
    DC_DBL("simulation", "stop", sa->stop, sb->stop);
    DC_DBL("simulation", "step", sa->step, sb->step);
    DC_N("simulation", "samples", sa->samples, sb->samples);
    DC_N("simulation", "has_log_start", sa->has_log_start, sb->has_log_start);
    if (sa->has_log_start)
        DC_DBL("simulation", "log_start", sa->log_start, sb->log_start);
    DC_N("model", "nplugins", hl_model_nplugins(a), hl_model_nplugins(b));
    for (size_t i = 0; i < hl_model_nplugins(a); i++)
        DC_STR("plugins", "path", hl_model_plugin(a, i)->path, hl_model_plugin(b, i)->path);
    DC_N("model", "nlogs", hl_model_nlogdefs(a), hl_model_nlogdefs(b));
    for (size_t i = 0; i < hl_model_nlogdefs(a); i++)
        DC_STR("logs", "var", hl_model_logdef(a, i)->var, hl_model_logdef(b, i)->var);
    DC_N("model", "ndisplays", hl_model_ndisplaydefs(a), hl_model_ndisplaydefs(b));
    for (size_t i = 0; i < hl_model_ndisplaydefs(a); i++) {
        DC_STR("displays", "var", hl_model_displaydef(a, i)->var, hl_model_displaydef(b, i)->var);
        DC_STR("displays", "unit", hl_model_displaydef(a, i)->unit,
               hl_model_displaydef(b, i)->unit);
    }
    return dc_compare_systems("root", hl_model_root_c(a), hl_model_root_c(b));
}

#endif
