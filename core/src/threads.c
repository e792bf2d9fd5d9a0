/* hoplite — parallel stepping of the C and Q groups.
 *
 * Each step is run as phases: the C group, then the Q group, then (on a scan step) the
 * check of the node values. A phase is cut into one share per thread, fixed when the pool
 * is made (the k-th slice of the group's list, or of the node array). The main thread runs
 * the S group and the latches, publishes a phase, and then every thread, main included,
 * claims shares of it, its own first, and runs each share it claims; the next phase is
 * published when every share of this one is done. Components of one group touch only
 * their own ports (one C and one Q port per node; same-group signal reads go through
 * latches), so neither the partition nor which thread runs a share can change a result:
 * runs are bit-identical for any thread count.
 *
 * Claiming instead of a barrier: a thread that is not running (the machine has more
 * runnable threads than processors, as when tests or other programs share it) holds no
 * one up, since the threads that run take its share; with a barrier every phase waited for
 * the scheduler to run every thread, milliseconds each, and a 2-thread run of a small
 * model took hours on a busy machine. Waiting threads spin briefly (a few microseconds)
 * and then sleep on a futex, so a thread that shares its core with another process does
 * not burn it.
 *
 * Invariants: phase numbers grow by one per published phase; share k's `claimed` holds the
 * last phase whose share k was claimed, so a claim is the exchange claimed: ph-1 -> ph,
 * which fails for a thread that saw an older phase. The phase's parameters (p->cur) are
 * written before it is published and read only by a thread holding a claim of it; they
 * cannot change before every share of the phase is done.
 */
#include <errno.h>
#include <linux/futex.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "finite.h"
#include "step.h"
#include "threads.h"

enum { SPIN_ITERATIONS = 4000 };

typedef enum phase_kind { PH_C, PH_Q, PH_CHECK } phase_kind;

/* One share of every phase; each on its own cache line (claimed and written each step). */
typedef struct share {
    _Alignas(64) atomic_ulong claimed;
    size_t c_lo, c_hi, q_lo, q_hi;
    size_t n_lo, n_hi;  /* the slice of the node array it checks for NaN/Inf */
    hl_status status_c; /* of this step's C phase, then Q phase */
    hl_status status_q;
    int nonfinite;
    int fpflag;         /* running it raised a flag of HL_FE_NONFINITE */
} share;

typedef struct phase_args {
    phase_kind kind;
    double t;
} phase_args;

typedef struct worker {
    _Alignas(64) hl_pool *pool;
    int id;
    pthread_t th;
    int started;
} worker;

struct hl_pool {
    hl_model *m;
    int n; /* threads = shares per phase */
    share *sh;
    worker *w;
    phase_args cur; /* of the published phase */
    atomic_int quit; /* published as a phase: the workers end (a late worker may still
                        read it for an earlier phase) */
    _Alignas(64) atomic_ulong phase; /* last published phase, 0: none yet */
    _Alignas(64) atomic_uint seq;    /* futex word: bumps with each phase */
    _Alignas(64) atomic_int sleepers;  /* workers in (or about to enter) futex_wait(seq) */
    _Alignas(64) atomic_int remaining; /* shares of the phase not done yet */
    _Alignas(64) atomic_int main_waits; /* the main thread sleeps on remaining */
};

static void futex_wait(void *addr, int val)
{
    syscall(SYS_futex, (int *)addr, FUTEX_WAIT_PRIVATE, val, NULL, NULL, 0);
}

static void futex_wake_all(void *addr)
{
    syscall(SYS_futex, (int *)addr, FUTEX_WAKE_PRIVATE, 0x7fffffff, NULL, NULL, 0);
}

static inline void cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

static void run_share(hl_pool *p, int k)
{
    share *s = &p->sh[k];
    hl_sys *top = p->m->top;
    switch (p->cur.kind) {
    case PH_C:
        s->status_c = hl_run_list(top->c + s->c_lo, s->c_hi - s->c_lo, p->cur.t);
        break;
    case PH_Q:
        s->status_q = hl_run_list(top->q + s->q_lo, s->q_hi - s->q_lo, p->cur.t);
        break;
    case PH_CHECK:
        /* the slice of a share is mostly the nodes its own components wrote: one thread
         * checking everything pulled every node across to its core (half the speed) */
        s->nonfinite = !hl_nodes_finite(p->m->nodes + s->n_lo, s->n_hi - s->n_lo);
        break;
    }
    s->fpflag |= hl_fp_take_flags();
}

/* Claim and run the shares of phase ph still free, share `first` first. */
static void work_phase(hl_pool *p, unsigned long ph, int first)
{
    for (int i = 0; i < p->n; i++) {
        int k = (first + i) % p->n;
        unsigned long want = ph - 1;
        if (atomic_load_explicit(&p->sh[k].claimed, memory_order_relaxed) != want ||
            !atomic_compare_exchange_strong(&p->sh[k].claimed, &want, ph))
            continue;
        run_share(p, k);
        /* seq_cst: ordered with the main thread's main_waits store and remaining load */
        if (atomic_fetch_sub(&p->remaining, 1) == 1 && atomic_load(&p->main_waits))
            futex_wake_all(&p->remaining);
    }
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    hl_pool *p = w->pool;
#if HL_FE_NONFINITE
    feclearexcept(HL_FE_NONFINITE);
#endif
    unsigned long seen = 0;
    for (;;) {
        unsigned int s = atomic_load(&p->seq);
        unsigned long ph = atomic_load_explicit(&p->phase, memory_order_acquire);
        if (ph != seen) {
            seen = ph;
            if (atomic_load_explicit(&p->quit, memory_order_relaxed))
                break;
            work_phase(p, ph, w->id);
            continue;
        }
        int moved = 0;
        for (int i = 0; i < SPIN_ITERATIONS && !moved; i++) {
            moved = atomic_load_explicit(&p->seq, memory_order_relaxed) != s;
            cpu_relax();
        }
        if (moved)
            continue;
        atomic_fetch_add(&p->sleepers, 1);
        if (atomic_load(&p->seq) == s)
            futex_wait(&p->seq, (int)s);
        atomic_fetch_sub(&p->sleepers, 1);
    }
    return NULL;
}

/* Publish the next phase (its arguments in p->cur already) and wake sleeping workers. */
static unsigned long publish(hl_pool *p)
{
    atomic_store_explicit(&p->remaining, p->n, memory_order_relaxed);
    unsigned long ph = atomic_load_explicit(&p->phase, memory_order_relaxed) + 1;
    atomic_store_explicit(&p->phase, ph, memory_order_release);
    atomic_fetch_add(&p->seq, 1); /* seq_cst: ordered with the sleepers check below */
    /* the wake-up is a system call (about a microsecond): only when someone sleeps */
    if (atomic_load(&p->sleepers) > 0)
        futex_wake_all(&p->seq);
    return ph;
}

/* Publish a phase, take part in it, and return when all of its shares are done. */
static void run_phase(hl_pool *p, phase_kind kind, double t)
{
    p->cur.kind = kind;
    p->cur.t = t;
    unsigned long ph = publish(p);
    work_phase(p, ph, 0);
    for (int i = 0; i < SPIN_ITERATIONS; i++) {
        if (atomic_load_explicit(&p->remaining, memory_order_acquire) == 0)
            return;
        cpu_relax();
    }
    /* a share is being run by a thread that lost its processor: sleep until it is done */
    atomic_store(&p->main_waits, 1);
    int left;
    while ((left = atomic_load(&p->remaining)) != 0)
        futex_wait(&p->remaining, left);
    atomic_store(&p->main_waits, 0);
}

static void split(size_t n, int parts, int k, size_t *lo, size_t *hi)
{
    *lo = n * (size_t)k / (size_t)parts;
    *hi = n * (size_t)(k + 1) / (size_t)parts;
}

/* End the workers started (w[1 .. n-1] with started set) and free the pool. */
static void pool_free(hl_pool *p)
{
    atomic_store_explicit(&p->quit, 1, memory_order_relaxed); /* the release is publish's */
    publish(p);
    for (int k = 1; k < p->n; k++)
        if (p->w[k].started)
            pthread_join(p->w[k].th, NULL);
    free(p->w);
    free(p->sh);
    free(p);
}

static void *alloc_lines(size_t n)
{
    size_t bytes = (n + 63) & ~(size_t)63;
    void *v = aligned_alloc(64, bytes);
    if (v)
        memset(v, 0, bytes);
    return v;
}

hl_status hl_pool_create(hl_model *m, int nthreads, hl_pool **out)
{
    hl_pool *p = alloc_lines(sizeof *p);
    if (!p)
        return HL_ERR_NOMEM;
    p->m = m;
    p->n = nthreads;
    p->sh = alloc_lines((size_t)nthreads * sizeof *p->sh);
    p->w = alloc_lines((size_t)nthreads * sizeof *p->w);
    if (!p->sh || !p->w) {
        free(p->sh);
        free(p->w);
        free(p);
        return HL_ERR_NOMEM;
    }
    atomic_init(&p->phase, 0);
    atomic_init(&p->seq, 0);
    atomic_init(&p->sleepers, 0);
    atomic_init(&p->remaining, 0);
    atomic_init(&p->main_waits, 0);
    atomic_init(&p->quit, 0);
    for (int k = 0; k < nthreads; k++) {
        share *s = &p->sh[k];
        atomic_init(&s->claimed, 0);
        split(m->top->nc, nthreads, k, &s->c_lo, &s->c_hi);
        split(m->top->nq, nthreads, k, &s->q_lo, &s->q_hi);
        split(m->nnodevals, nthreads, k, &s->n_lo, &s->n_hi);
        p->w[k].pool = p;
        p->w[k].id = k;
    }
    for (int k = 1; k < nthreads; k++) {
        if (pthread_create(&p->w[k].th, NULL, worker_main, &p->w[k]) != 0) {
            pool_free(p);
            return HL_ERR_INTERNAL;
        }
        p->w[k].started = 1;
    }
    *out = p;
    return HL_OK;
}

void hl_pool_destroy(hl_pool *p)
{
    if (p)
        pool_free(p);
}

hl_status hl_pool_step(hl_pool *p, double t, int check, int *nonfinite, int *fpflag)
{
    hl_sys *top = p->m->top;
    /* latches of both groups read values no component of this step has written yet */
    hl_latch_step(&top->latch_item, t);
    for (int k = 0; k < p->n; k++)
        p->sh[k].fpflag = 0;
    run_phase(p, PH_C, t);
    run_phase(p, PH_Q, t);
    /* after the Q phase: every node of this step written (a check inside the Q phase read
     * nodes other threads were still writing) */
    if (check)
        run_phase(p, PH_CHECK, t);
    /* the main thread's own flags (the S group's, the latches') count whether or not it
     * ran a share */
    *fpflag = hl_fp_take_flags();
    *nonfinite = 0;
    for (int k = 0; k < p->n; k++) {
        *nonfinite |= check && p->sh[k].nonfinite;
        *fpflag |= p->sh[k].fpflag;
    }
    for (int k = 0; k < p->n; k++) {
        hl_status s = p->sh[k].status_c != HL_OK ? p->sh[k].status_c : p->sh[k].status_q;
        if (s != HL_OK)
            return s;
    }
    return HL_OK;
}
