/* hoplite tests — the worker pool (hoplite/workers.h), both kinds: a process per task, and
 * reuse (a worker does task after task). Each task sends back its index, its square and
 * its worker's pid; task 3 crashes and task 5 outlives the timeout, so every kind of end is
 * seen, and the tasks after them still run. */
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

#include <hoplite/workers.h>

#include "testkit.h"

#define NTASKS 40
#define CRASH 3
#define SLOW 5

typedef struct res {
    uint64_t task, square;
    int64_t pid;
} res;

typedef struct pool_ctx {
    int ends[NTASKS];     /* times each task was reported */
    int ok[NTASKS];       /* reported with its right result */
    int signal[NTASKS], timed_out[NTASKS];
    int64_t pid[NTASKS];
} pool_ctx;

static int task(void *ctx, size_t i, hl_task_out *out)
{
    (void)ctx;
    if (i == CRASH)
        raise(SIGABRT); /* not SIGSEGV: AddressSanitizer would catch that one */
    if (i == SLOW)
        sleep(30);
    res r = {i, (uint64_t)i * i, (int64_t)getpid()};
    memcpy(out->data, &r, sizeof r);
    out->n = sizeof r;
    return (int)(i % 2); /* an odd task "fails": its exit code is its result too */
}

static void on_end(void *vctx, const hl_task_end *e)
{
    pool_ctx *c = vctx;
    if (e->task >= NTASKS)
        return;
    c->ends[e->task]++;
    c->signal[e->task] = e->signal;
    c->timed_out[e->task] = e->timed_out;
    res r;
    if (e->exited && e->nresult == sizeof r) {
        memcpy(&r, e->result, sizeof r);
        c->ok[e->task] = r.task == e->task && r.square == e->task * e->task &&
                         e->code == (int)(e->task % 2);
        c->pid[e->task] = r.pid;
    }
}

static int run_pool(int reuse, pool_ctx *c)
{
    memset(c, 0, sizeof *c);
    hl_workers w = {2, 1.0, 0.0, sizeof(res), c, NULL, task, on_end, NULL, reuse};
    ENSURE(hl_workers_run(&w, NTASKS, NULL) == HL_OK);
    for (size_t i = 0; i < NTASKS; i++) {
        ENSURE(c->ends[i] == 1);
        if (i == CRASH)
            ENSURE(c->signal[i] == SIGABRT && !c->ok[i]);
        else if (i == SLOW)
            ENSURE(c->timed_out[i] && c->signal[i] == SIGKILL && !c->ok[i]);
        else
            ENSURE(c->ok[i]);
    }
    return 0;
}

static size_t distinct_pids(const pool_ctx *c)
{
    size_t n = 0;
    for (size_t i = 0; i < NTASKS; i++) {
        int seen = c->pid[i] == 0;
        for (size_t k = 0; k < i && !seen; k++)
            seen = c->pid[k] == c->pid[i];
        n += !seen;
    }
    return n;
}

static int test_one_per_task(void)
{
    pool_ctx c;
    ENSURE(run_pool(0, &c) == 0);
    ENSURE(distinct_pids(&c) == NTASKS - 2); /* all but the two that sent nothing */
    return 0;
}

static int test_reuse(void)
{
    pool_ctx c;
    ENSURE(run_pool(1, &c) == 0);
    /* two workers, and one more after each of the two that died */
    size_t n = distinct_pids(&c);
    fprintf(stderr, "reuse: %zu worker processes for %d tasks\n", n, NTASKS);
    ENSURE(n >= 2 && n <= 4);
    return 0;
}

static const tk_test tests[] = {
    {"one_per_task", test_one_per_task},
    {"reuse", test_reuse},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
