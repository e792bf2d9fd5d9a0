/* hoplite — the NaN/Inf check of a step (finite.h). */
#include <math.h>
#include <string.h>

#include "finite.h"

/* Whether every node value is finite, in one addition per value: a sum is NaN or infinite
 * when any term is (Inf + -Inf is NaN), and finite terms keep it finite unless it overflows
 * (|sum| > 1.8e308, far beyond any physical node value), which only costs the full scan in
 * hl_model_check_finite() that then finds every value finite. Eight independent sums
 * vectorise (the lanes never mix, so no reassociation is needed); on x86-64 the function is
 * also built for AVX2 and AVX-512 and the loader picks what the processor has. */
/* Not under ThreadSanitizer: the clones' resolver runs while the dynamic loader relocates
 * the library, before the sanitizer's runtime is up, and crashes there. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_THREAD__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
static int nodes_finite(const double *v, size_t n)
{
    double a[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    size_t i = 0;
    for (; i + 8 <= n; i += 8)
        for (int k = 0; k < 8; k++)
            a[k] += v[i + (size_t)k];
    double sum = 0.0;
    for (; i < n; i++)
        sum += v[i];
    for (int k = 0; k < 8; k++)
        sum += a[k];
    return sum - sum == 0.0;
}

/* The clones are static: GCC gives the dispatcher of an extern target_clones function
 * default visibility whatever -fvisibility says, and the kernel must not export it. */
int hl_nodes_finite(const double *v, size_t n)
{
    return nodes_finite(v, n);
}

/* Rank of a variable entry as the origin of a non-finite value: the kind of the component
 * that writes it (S 0, C 1, Q 2: the order they run in within a step, so a NaN made by a C
 * component and passed on by a Q component in the same step is blamed on the C one), or 3
 * when the entry is not the writer's own (the wave variables c, Zc are written by C
 * components, the others by S and Q components). */
static int origin_rank(const hl_model *m, const hl_var_entry *v)
{
    if (v->writer == SIZE_MAX)
        return 3;
    const hl_comp *c = m->comps[v->writer];
    const char *dot = strrchr(v->name, '.');
    int wave = dot && (strcmp(dot, ".c") == 0 || strcmp(dot, ".Zc") == 0);
    if (wave != (c->type->kind == HL_KIND_C))
        return 3;
    return (int)c->type->kind;
}

hl_status hl_model_check_finite(hl_model *m)
{
    if (hl_nodes_finite(m->nodes, m->nnodevals))
        return HL_OK;
    size_t bad = 0;
    while (bad < m->nnodevals && isfinite(m->nodes[bad]))
        bad++;
    if (bad == m->nnodevals)
        return HL_OK; /* the sum overflowed; every value is finite */
    /* of the non-finite values, the one whose writer ran first in the step (lowest rank,
     * then lowest node index); one pass over the variables, no allocation */
    const hl_var_entry *best = NULL;
    int best_rank = 4;
    size_t best_at = SIZE_MAX;
    for (size_t i = 0; i < m->nvars; i++) {
        const hl_var_entry *v = &m->vars[i];
        if (v->ptr < m->nodes || v->ptr >= m->nodes + m->nnodevals || isfinite(*v->ptr))
            continue;
        size_t at = (size_t)(v->ptr - m->nodes);
        int rank = origin_rank(m, v);
        if (rank < best_rank || (rank == best_rank && at < best_at)) {
            best = v;
            best_rank = rank;
            best_at = at;
        }
    }
    if (best)
        bad = best_at;
    hl_where w = hl_where_none();
    w.time = m->t;
    const hl_comp *c = best && best->writer != SIZE_MAX ? m->comps[best->writer] : NULL;
    w.component = c ? c->name : NULL;
    w.variable = best ? best->name : NULL;
    /* at step 0 (the initialisation's values) there is nothing to keep: no sample was
     * logged and the model does not initialise, so nothing is written */
    if (m->step_no == 0)
        return hl_diag_error(m->diag, HL_ERR_NUMERIC, w,
                             "the value is %s after the initialisation (step 0); nothing was "
                             "run and no results are written (check the parameters of '%s' "
                             "and its neighbours)",
                             isnan(m->nodes[bad]) ? "NaN" : "infinite", c ? c->name : "?");
    return hl_diag_error(m->diag, HL_ERR_NUMERIC, w,
                         "the value became %s at step %ld; the run stopped (results up to "
                         "here are kept; check the parameters of '%s' and its neighbours, or "
                         "use a smaller step)",
                         isnan(m->nodes[bad]) ? "NaN" : "infinite", m->step_no,
                         c ? c->name : "?");
}
