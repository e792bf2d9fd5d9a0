/* hoplite — running a built model: the step loop, its NaN/Inf checks and log samples (run.h;
 * TLM_NOTES "Step semantics").
 *
 * One step: t += dt (repeated addition); every S item in sorted order; signal latches; every
 * C item; every Q item; the finite check; a log sample if this step is one. A subsystem item
 * runs its own S -> C -> Q (substeps times) inside the group its boundary put it in.
 * Stepping allocates nothing and calls no lookups: the lists and node pointers were
 * resolved at initialise.
 */
#include <limits.h>
#include <math.h>
#include <string.h>

#include <hoplite/util.h>

#include "finite.h"
#include "run.h"
#include "step.h"
#include "threads.h"

/* The step of sample k (TLM_NOTES, "Log samples"): the step nearest to its time, at most
 * the last step, after the step `prev` of sample k - 1 (-1 for the first). */
static long sample_step(const hl_model *m, size_t k, long prev)
{
    if (k >= m->nslots)
        return LONG_MAX;
    double t = m->log_t0 + (double)k * m->log_every;
    long s = (long)floor((t - m->set.start) / m->set.step + 0.5);
    if (s > m->nsteps)
        s = m->nsteps;
    if (k > 0 && s <= prev)
        s = prev + 1; /* never two samples at one step */
    return s;
}

/* Hand the ring's samples k0 .. k1 - 1 to the sink, in one or two runs of rows (the ring
 * may wrap). */
static void to_sink(hl_model *m, size_t k0, size_t k1)
{
    const hl_results_sink *sk = m->opts.sink;
    while (k0 < k1) {
        size_t r = k0 % HL_LOG_RING, n = k1 - k0;
        if (n > HL_LOG_RING - r)
            n = HL_LOG_RING - r;
        if (sk->block(sk->ctx, m, k0, n, m->log_time + r, m->log_rows + r * m->nlog) != 0)
            m->sink_failures++;
        k0 += n;
    }
}

/* Copy the samples logged since the last call from the ring of rows into the
 * variable-major results, in tiles of HL_LOG_RING variables (or hand them to the sink).
 * Called when the ring is full, at the end of every hl_model_step and after the start, so
 * the results API (or the sink) always has every sample logged. */
static void transpose_rows(hl_model *m)
{
    size_t nlog = m->nlog, ns = m->nslots, k0 = m->ntransposed, k1 = m->nsampled;
    if (m->streaming) {
        to_sink(m, k0, k1);
        m->ntransposed = k1;
        return;
    }
    for (size_t i0 = 0; i0 < nlog; i0 += HL_LOG_RING) {
        size_t i1 = i0 + HL_LOG_RING < nlog ? i0 + HL_LOG_RING : nlog;
        for (size_t i = i0; i < i1; i++)
            for (size_t k = k0; k < k1; k++)
                m->log_values[i * ns + k] = m->log_rows[(k % HL_LOG_RING) * nlog + i];
    }
    m->ntransposed = k1;
}

static void log_sample(hl_model *m)
{
    size_t k = m->nsampled;
    /* in memory, the times are the results' own array; streamed, a ring as the rows */
    m->log_time[m->streaming ? k % HL_LOG_RING : k] = m->t;
    double *row = m->log_rows + (k % HL_LOG_RING) * m->nlog;
    double *const *src = m->log_ptr;
    for (size_t i = 0; i < m->nlog; i++)
        row[i] = *src[i];
    m->nsampled = k + 1;
    m->next_sample = sample_step(m, m->nsampled, m->next_sample);
    if (m->nsampled - m->ntransposed == HL_LOG_RING)
        transpose_rows(m);
}

hl_status hl_run_start(hl_model *m)
{
    m->step_no = 0;
    m->nsampled = 0;
    m->ntransposed = 0;
    m->complete = 0;
    m->failed = 0;
    m->scan_always = 0;
    m->wall = 0;
    m->top->t = m->t;
    hl_status s = hl_model_check_finite(m);
    if (s != HL_OK) {
        m->failed = 1;
        return s;
    }
    m->next_sample = sample_step(m, 0, -1);
    if (m->next_sample == 0)
        log_sample(m);
    transpose_rows(m);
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
    long ev = m->next_sample;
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
    if (!m->compiled || m->failed || m->finished || m->opts.no_init)
        return hl_diag_error(m->diag, HL_ERR_STATE, hl_where_none(),
                             m->failed    ? "the run has failed"
                             : m->compiled && m->opts.no_init
                                 ? "the model was built without initialising its components "
                                   "(hl_run_opts.no_init): it cannot be run"
                                 : "the model is not initialised");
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
    /* step numbers are 1-based, as next_sample's; a scan step is the next event */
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
            st = hl_run_list(top->s, top->ns, m->t);
            if (st == HL_OK)
                st = hl_pool_step(m->pool, m->t, scan, &bad, &flag);
            /* the threads checked their shares; the full scan names the variable */
            if (st == HL_OK && (bad || (flag && !scan)))
                st = hl_model_check_finite(m);
        } else {
            st = hl_sys_groups(top, m->t);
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
            if (k == m->next_sample) {
                log_sample(m);
                if (m->nwatch || m->npw_sets)
                    hl_model_watch(m);
            }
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
    hl_finish_inited(m);
}
