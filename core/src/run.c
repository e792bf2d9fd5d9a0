/* hoplite — initialise and run (the S -> C -> Q step, TLM_NOTES "Step semantics").
 *
 * One step: t += dt (repeated addition); every S item in sorted order; signal latches; every
 * C item; every Q item; the finite check; a log sample if this step is one. A subsystem item
 * runs its own S -> C -> Q (substeps times) inside the group its boundary put it in.
 * Stepping allocates nothing and calls no lookups: the lists and node pointers were
 * resolved at initialise.
 */
#include <math.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <hoplite/util.h>

#include "internal.h"

hl_run_opts hl_run_opts_default(void)
{
    hl_run_opts o = {1, 0, 0, 0};
    return o;
}

static inline hl_status run_list(hl_comp *const *list, size_t n, double t)
{
    for (size_t i = 0; i < n; i++) {
        hl_comp *c = list[i];
        hl_status s = c->type->step(c, t);
        if (s != HL_OK)
            return s;
    }
    return HL_OK;
}

static inline void run_latches(double *const *src, double *const *dst, size_t n)
{
    for (size_t i = 0; i < n; i++)
        *dst[i] = *src[i];
}

hl_status hl_latch_step(hl_comp *self, double t)
{
    (void)t;
    const hl_sys *s = self->state;
    run_latches(s->latch_src_c, s->latch_dst_c, s->nlatch_c);
    run_latches(s->latch_src_q, s->latch_dst_q, s->nlatch_q);
    return HL_OK;
}

/* One step of a system's groups at time t (serial): S, the latches, C, Q, from the one
 * list s->all (the latches are an item of it), so that every step function is called from
 * one call site: the processor's indirect-branch predictor then learns the model's whole
 * sequence of step functions at that site (an extra site for the S list took the Position
 * Servo 18 % longer). */
static hl_status sys_groups(hl_sys *s, double t)
{
    return run_list(s->all, s->nall, t);
}

hl_status hl_sys_step(hl_comp *self, double t)
{
    hl_sys *s = self->priv->sub;
    if (s->substeps == 1) {
        s->t = t;
        return sys_groups(s, t);
    }
    for (long k = 0; k < s->substeps; k++) {
        s->t += s->dt;
        hl_status st = sys_groups(s, s->t);
        if (st != HL_OK)
            return st;
    }
    /* keep the subsystem's clock on the parent's at the end of the parent step */
    s->t = t;
    return HL_OK;
}

static void log_sample(hl_model *m)
{
    size_t k = m->nsampled;
    m->log_time[k] = m->t;
    double *row = m->log_rows + k * m->nlog;
    double *const *src = m->log_ptr;
    for (size_t i = 0; i < m->nlog; i++)
        row[i] = *src[i];
    m->nsampled = k + 1;
}

/* Copy the rows logged since the last call into the variable-major results, in 32 x 32
 * tiles so that both sides stay in cache. Called at the end of every hl_model_step and
 * after init, so the results API always sees every sample logged. */
static void transpose_rows(hl_model *m)
{
    enum { TILE = 32 };
    size_t nlog = m->nlog, ns = m->nslots;
    for (size_t k0 = m->ntransposed; k0 < m->nsampled; k0 += TILE) {
        size_t k1 = k0 + TILE < m->nsampled ? k0 + TILE : m->nsampled;
        for (size_t i0 = 0; i0 < nlog; i0 += TILE) {
            size_t i1 = i0 + TILE < nlog ? i0 + TILE : nlog;
            for (size_t i = i0; i < i1; i++)
                for (size_t k = k0; k < k1; k++)
                    m->log_values[i * ns + k] = m->log_rows[k * nlog + i];
        }
    }
    m->ntransposed = m->nsampled;
}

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
    return hl_diag_error(m->diag, HL_ERR_NUMERIC, w,
                         "the value became %s at step %ld; the run stopped (results up to "
                         "here are kept; check the parameters of '%s' and its neighbours, or "
                         "use a smaller step)",
                         isnan(m->nodes[bad]) ? "NaN" : "infinite", m->step_no,
                         c ? c->name : "?");
}

static int ncores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (int)n;
}

/* Fewest components per thread and group for threading to pay. Measured with
 * tests/bench/bench_chain on the 2-core CI machine: a step costs about 4 ns per component
 * and the three barriers of a parallel step about 1.5 us, so two threads break even near
 * 500 components per group and win from 700 (1.9x at 3000). */
enum { MIN_COMPONENTS_PER_THREAD = 300 };

hl_status hl_model_init_compiled(hl_model *m, const hl_run_opts *opts);

hl_status hl_model_init(hl_model *m, const hl_run_opts *opts)
{
    hl_status s = hl_model_init_compiled(m, opts);
    if (s != HL_OK)
        return s;
    m->step_no = 0;
    m->nsampled = 0;
    m->ntransposed = 0;
    m->complete = 0;
    m->failed = 0;
    m->scan_always = 0;
    m->wall = 0;
    m->top->t = m->t;
    s = hl_model_check_finite(m);
    if (s != HL_OK) {
        m->failed = 1;
        return s;
    }
    if (m->sample_step[0] == 0)
        log_sample(m);
    transpose_rows(m);
    int req = m->opts.threads <= 0 ? ncores() : m->opts.threads;
    int eff = req;
    if (!m->opts.exact_threads) {
        size_t work = m->top->nc < m->top->nq ? m->top->nc : m->top->nq;
        size_t maxt = work / MIN_COMPONENTS_PER_THREAD;
        if (maxt < 1)
            maxt = 1;
        if ((size_t)eff > maxt)
            eff = (int)maxt;
        if (eff < req)
            hl_diag_add(m->diag, HL_OK, HL_LEVEL_INFO, hl_where_none(),
                        "using %d thread%s instead of %d: the model has too few components "
                        "per group (%zu C, %zu Q) for more threads to pay",
                        eff, eff == 1 ? "" : "s", req, m->top->nc, m->top->nq);
    }
    m->threads = eff;
    if (eff > 1) {
        s = hl_pool_create(m, eff, &m->pool);
        if (s != HL_OK) {
            hl_model_finish(m);
            return hl_diag_error(m->diag, s, hl_where_none(), "cannot start %d threads", eff);
        }
    }
    return HL_OK;
}

hl_status hl_model_check(hl_model *m)
{
    return hl_model_check_opts(m, NULL);
}

hl_status hl_model_check_opts(hl_model *m, const hl_run_opts *opts)
{
    hl_run_opts o = opts ? *opts : hl_run_opts_default();
    m->check_only = 1;
    hl_status s = hl_model_init_compiled(m, &o);
    m->check_only = 0;
    if (s != HL_OK)
        return s;
    hl_model_finish(m);
    hl_model_free_compiled(m);
    return HL_OK;
}

static double now_s(void)
{
    return hl_clock_seconds();
}

/* Fewest steps between two full scans of the node values when the exception flags are
 * clear (check_every 0): a value copied from something non-finite, which raises no flag
 * (a plug-in writing NAN, say), is still found within this many steps. A scan of the Load
 * Sensing System's nodes costs about a tenth of its step; one in 32 costs 0.3 %. */
enum { HL_SCAN_EVERY = 32 };

/* The first step number (1-based) at or after which something besides stepping is due: the
 * next logged sample, the last step `end`, or the periodic scan `next_scan`; every one of
 * them is a scan step (hl_model_step). */
static long next_event(const hl_model *m, long end, long next_scan)
{
    long ev = m->sample_step[m->nsampled];
    if (ev > end)
        ev = end;
    if (ev > next_scan)
        ev = next_scan;
    return ev;
}

/* The NaN/Inf check of a step (docs/robustness.md, "Numerical faults"). Every node value is
 * scanned after a step that raised an exception flag of HL_FE_NONFINITE, after every
 * step once any step has (m->scan_always: the components raise flags without making
 * non-finite node values, so the flags no longer tell), before every logged sample, after
 * the last step, and every `every` steps. A NaN or an infinity made by arithmetic is thus
 * found in the step that made it, as by a scan of every step, at the cost of reading the
 * flags. */
hl_status hl_model_step(hl_model *m, long n)
{
    if (!m->compiled || m->failed || m->finished)
        return hl_diag_error(m->diag, HL_ERR_STATE, hl_where_none(),
                             m->failed ? "the run has failed" : "the model is not initialised");
    double t0 = now_s();
    hl_sys *top = m->top;
    const double dt = top->dt;
    const int every = m->opts.check_every > 0 ? m->opts.check_every : HL_SCAN_EVERY;
    if (m->opts.check_every == 1)
        m->scan_always = 1;
    /* the caller's flags are put back on return: the kernel's own are its business */
#if HL_FE_NONFINITE
    fexcept_t caller_flags;
    fegetexceptflag(&caller_flags, HL_FE_NONFINITE);
    feclearexcept(HL_FE_NONFINITE);
#endif
    hl_status st = HL_OK;
    long end = m->step_no + n;
    if (end > m->nsteps)
        end = m->nsteps;
    /* step numbers are 1-based, as sample_step's; a scan step is the next event */
    long next_scan = m->step_no + every;
    long ev = next_event(m, end, next_scan);
    m->stepping = 1;
    while (m->step_no < end) {
        const long k = m->step_no + 1;
        m->t += dt;
        top->t = m->t;
        const int scan = k == ev || m->scan_always;
        int flag = 0;
        if (m->pool) {
            int bad = 0;
            st = run_list(top->s, top->ns, m->t);
            if (st == HL_OK)
                st = hl_pool_step(m->pool, m->t, scan, &bad, &flag);
            /* the threads checked their shares; the full scan names the variable */
            if (st == HL_OK && (bad || (flag && !scan)))
                st = hl_model_check_finite(m);
        } else {
            st = sys_groups(top, m->t);
            flag = hl_fp_take_flags();
            if (st == HL_OK && (scan || flag))
                st = hl_model_check_finite(m);
        }
        if (flag)
            m->scan_always = 1;
        m->step_no++;
        if (st != HL_OK)
            break;
        if (scan) {
            if (k == m->sample_step[m->nsampled])
                log_sample(m);
            next_scan = k + every;
            ev = next_event(m, end, next_scan);
        }
    }
    m->stepping = 0;
#if HL_FE_NONFINITE
    fesetexceptflag(&caller_flags, HL_FE_NONFINITE);
#endif
    transpose_rows(m);
    m->wall += now_s() - t0;
    if (st != HL_OK) {
        m->failed = 1;
        return st;
    }
    if (m->step_no >= m->nsteps)
        m->complete = 1;
    return HL_OK;
}

hl_status hl_model_run(hl_model *m)
{
    if (!m->compiled)
        return hl_diag_error(m->diag, HL_ERR_STATE, hl_where_none(),
                             "the model is not initialised");
    hl_status s = hl_model_step(m, m->nsteps - m->step_no);
    hl_model_finish(m);
    return s;
}

void hl_model_finish(hl_model *m)
{
    if (!m->compiled || m->finished)
        return;
    m->finished = 1;
    if (m->pool) {
        hl_pool_destroy(m->pool);
        m->pool = NULL;
    }
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->type->finish && c->priv->inited)
            c->type->finish(c);
    }
}
