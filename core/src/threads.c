/* hoplite — parallel stepping of the C and Q groups.
 *
 * The main thread runs the S group, then all threads (main included) run their share of the
 * C group, meet at a barrier, run their share of the Q group and meet again. Components of
 * one group touch only their own ports (one C and one Q port per node; same-group signal
 * reads go through latches), so the partition cannot change any result: runs are
 * bit-identical for any thread count.
 * The barrier spins briefly (a few microseconds) and then sleeps on a futex, so a thread
 * that shares its core with another process does not burn it.
 */
#include <errno.h>
#include <linux/futex.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "finite.h"
#include "step.h"
#include "threads.h"

enum { SPIN_ITERATIONS = 4000 };

/* Each field that threads write sits on its own cache line, so that spinning on `gen`
 * does not bounce with the arrivals' writes to `count`. */
typedef struct barrier {
    _Alignas(64) atomic_int count;
    _Alignas(64) atomic_int gen; /* generation: bumps when everyone has arrived */
    _Alignas(64) atomic_int sleepers; /* threads in (or about to enter) futex_wait */
    int n;
} barrier;

static void futex_wait(atomic_int *addr, int val)
{
    syscall(SYS_futex, (int *)addr, FUTEX_WAIT_PRIVATE, val, NULL, NULL, 0);
}

static void futex_wake_all(atomic_int *addr)
{
    syscall(SYS_futex, (int *)addr, FUTEX_WAKE_PRIVATE, 0x7fffffff, NULL, NULL, 0);
}

static inline void cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

static void barrier_wait(barrier *b)
{
    int gen = atomic_load_explicit(&b->gen, memory_order_acquire);
    if (atomic_fetch_add_explicit(&b->count, 1, memory_order_acq_rel) == b->n - 1) {
        atomic_store_explicit(&b->count, 0, memory_order_relaxed);
        atomic_fetch_add(&b->gen, 1); /* seq_cst: ordered with the sleepers check below */
        /* the wake-up is a system call (about a microsecond): only when someone sleeps */
        if (atomic_load(&b->sleepers) > 0)
            futex_wake_all(&b->gen);
        return;
    }
    for (int i = 0; i < SPIN_ITERATIONS; i++) {
        if (atomic_load_explicit(&b->gen, memory_order_acquire) != gen)
            return;
        cpu_relax();
    }
    atomic_fetch_add(&b->sleepers, 1);
    while (atomic_load(&b->gen) == gen)
        futex_wait(&b->gen, gen);
    atomic_fetch_sub(&b->sleepers, 1);
}

typedef struct worker {
    _Alignas(64) hl_pool *pool; /* one cache line per worker: status is written each step */
    int id;
    size_t c_lo, c_hi, q_lo, q_hi;
    size_t n_lo, n_hi; /* the share of the node array this thread checks for NaN/Inf */
    int nonfinite;
    int fpflag; /* this step raised a flag of HL_FE_NONFINITE on this thread */
    hl_status status;
    pthread_t th;
    int started;
} worker;

struct hl_pool {
    hl_model *m;
    int n;
    worker *w;
    double t;
    int quit;
    int check; /* check node values this step */
    barrier bar;
};

static void do_share(worker *w)
{
    hl_pool *p = w->pool;
    hl_sys *top = p->m->top;
    hl_status s = hl_run_list(top->c + w->c_lo, w->c_hi - w->c_lo, p->t);
    barrier_wait(&p->bar);
    hl_status s2 = hl_run_list(top->q + w->q_lo, w->q_hi - w->q_lo, p->t);
    if (w->status == HL_OK)
        w->status = s != HL_OK ? s : s2;
    /* each thread checks its share of the nodes, which are mostly those its own
     * components wrote: a check by one thread of everything would pull every node across
     * to its core each step (that halved the speed of two threads) */
    if (p->check)
        w->nonfinite = !hl_nodes_finite(p->m->nodes + w->n_lo, w->n_hi - w->n_lo);
    w->fpflag = hl_fp_take_flags();
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    hl_pool *p = w->pool;
#if HL_FE_NONFINITE
    feclearexcept(HL_FE_NONFINITE);
#endif

    for (;;) {
        barrier_wait(&p->bar); /* start of a step */
        if (p->quit)
            break;
        do_share(w);
        barrier_wait(&p->bar); /* end of the step */
    }
    return NULL;
}

static void split(size_t n, int parts, int k, size_t *lo, size_t *hi)
{
    *lo = n * (size_t)k / (size_t)parts;
    *hi = n * (size_t)(k + 1) / (size_t)parts;
}

hl_status hl_pool_create(hl_model *m, int nthreads, hl_pool **out)
{
    hl_pool *p = aligned_alloc(64, (sizeof *p + 63) & ~(size_t)63);
    if (!p)
        return HL_ERR_NOMEM;
    memset(p, 0, sizeof *p);
    p->m = m;
    p->n = nthreads;
    size_t wbytes = ((size_t)nthreads * sizeof *p->w + 63) & ~(size_t)63;
    p->w = aligned_alloc(64, wbytes);
    if (!p->w) {
        free(p);
        return HL_ERR_NOMEM;
    }
    memset(p->w, 0, wbytes);
    atomic_init(&p->bar.count, 0);
    atomic_init(&p->bar.gen, 0);
    atomic_init(&p->bar.sleepers, 0);
    p->bar.n = nthreads;
    for (int k = 0; k < nthreads; k++) {
        worker *w = &p->w[k];
        w->pool = p;
        w->id = k;
        split(m->top->nc, nthreads, k, &w->c_lo, &w->c_hi);
        split(m->top->nq, nthreads, k, &w->q_lo, &w->q_hi);
        split(m->nnodevals, nthreads, k, &w->n_lo, &w->n_hi);
    }
    for (int k = 1; k < nthreads; k++) {
        if (pthread_create(&p->w[k].th, NULL, worker_main, &p->w[k]) != 0) {
            /* stop the ones started: they wait at the start barrier with n participants,
             * so shrink it to those alive plus the main thread */
            p->bar.n = k;
            p->quit = 1;
            if (k > 1)
                barrier_wait(&p->bar);
            for (int j = 1; j < k; j++)
                pthread_join(p->w[j].th, NULL);
            free(p->w);
            free(p);
            return HL_ERR_INTERNAL;
        }
        p->w[k].started = 1;
    }
    *out = p;
    return HL_OK;
}

void hl_pool_destroy(hl_pool *p)
{
    if (!p)
        return;
    p->quit = 1;
    barrier_wait(&p->bar);
    for (int k = 1; k < p->n; k++)
        if (p->w[k].started)
            pthread_join(p->w[k].th, NULL);
    free(p->w);
    free(p);
}

hl_status hl_pool_step(hl_pool *p, double t, int check, int *nonfinite, int *fpflag)
{
    hl_sys *top = p->m->top;
    /* latches of both groups read values no component of this step has written yet */
    hl_latch_step(&top->latch_item, t);
    p->t = t;
    p->check = check;
    barrier_wait(&p->bar); /* release the workers */
    do_share(&p->w[0]);
    barrier_wait(&p->bar); /* all done */
    *nonfinite = 0;
    *fpflag = 0;
    for (int k = 0; k < p->n; k++) {
        *nonfinite |= check && p->w[k].nonfinite;
        *fpflag |= p->w[k].fpflag;
    }
    for (int k = 0; k < p->n; k++)
        if (p->w[k].status != HL_OK)
            return p->w[k].status;
    return HL_OK;
}
