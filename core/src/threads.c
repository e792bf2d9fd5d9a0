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
#include <sys/syscall.h>
#include <unistd.h>

#include "internal.h"

enum { SPIN_ITERATIONS = 4000 };

typedef struct barrier {
    atomic_int count;
    atomic_int gen;      /* generation: bumps when everyone has arrived */
    atomic_int sleepers; /* threads in (or about to enter) futex_wait */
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
    hl_pool *pool;
    int id;
    size_t c_lo, c_hi, q_lo, q_hi;
    hl_status status;
    pthread_t th;
    int started;
} worker;

struct hl_pool {
    hl_model *m;
    int n;
    worker *w;
    barrier bar;
    double t;
    int quit;
};

static hl_status run_range(hl_comp *const *list, size_t lo, size_t hi, double t)
{
    for (size_t i = lo; i < hi; i++) {
        hl_comp *c = list[i];
        hl_status s = c->type->step(c, t);
        if (s != HL_OK)
            return s;
    }
    return HL_OK;
}

static void do_share(worker *w)
{
    hl_pool *p = w->pool;
    hl_sys *top = p->m->top;
    hl_status s = run_range(top->c, w->c_lo, w->c_hi, p->t);
    barrier_wait(&p->bar);
    hl_status s2 = run_range(top->q, w->q_lo, w->q_hi, p->t);
    if (w->status == HL_OK)
        w->status = s != HL_OK ? s : s2;
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    hl_pool *p = w->pool;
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
    hl_pool *p = hl_calloc(1, sizeof *p);
    if (!p)
        return HL_ERR_NOMEM;
    p->m = m;
    p->n = nthreads;
    p->w = hl_calloc((size_t)nthreads, sizeof *p->w);
    if (!p->w) {
        free(p);
        return HL_ERR_NOMEM;
    }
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

hl_status hl_pool_step(hl_pool *p, double t)
{
    hl_sys *top = p->m->top;
    /* latches of both groups read values no component of this step has written yet */
    for (size_t i = 0; i < top->nlatch_c; i++)
        *top->latch_dst_c[i] = *top->latch_src_c[i];
    for (size_t i = 0; i < top->nlatch_q; i++)
        *top->latch_dst_q[i] = *top->latch_src_q[i];
    p->t = t;
    barrier_wait(&p->bar); /* release the workers */
    do_share(&p->w[0]);
    barrier_wait(&p->bar); /* all done */
    for (int k = 0; k < p->n; k++)
        if (p->w[k].status != HL_OK)
            return p->w[k].status;
    return HL_OK;
}
