/* hoplite-mpi — a batch plan (docs/batch.md) over the ranks of an MPI job (docs/mpi.md):
 *
 *   mpirun -n N hoplite-mpi batch PLAN.json [-o DIR] [--timeout S] [--redo-failed]
 *                                  [--plugin PATH]...
 *
 * A program of its own, so that hoplite itself never links MPI. Every rank opens the same
 * batch (hoplite/batch.h: the plan, the model, the run keys); rank 0 also checks every run,
 * holds the output folder's lock, takes the runs already done, and hands the others out,
 * longest first where an earlier batch recorded their wall time, then in plan order. The
 * other ranks make the runs in-process through libhoplite (hl_batch_run: results, then the
 * record, in the shared output folder) and send each run's packed outcome back; rank 0
 * keeps summary.json as hoplite batch does. Each worker has up to two runs handed to it
 * (the one it makes and the next), so it never waits for rank 0 between runs. Rank 0 makes
 * no runs itself (it stays free to answer at once, and to hear a stop) unless it is the
 * only rank. With --timeout, a rank makes each run in a process of its own
 * (hl_batch_run_isolated), killed when its time is up, which also keeps a crashing run
 * from taking the rank.
 *
 * A rank that dies takes the job with it (mpirun ends every rank). Rank 0 is told with
 * SIGTERM before it is killed (OpenMPI: a second later, if it does): it names the runs in
 * flight on standard error ("lost"), writes summary.json with them "running", and exits 1.
 * However the job ended, the next batch on the folder names the runs the last summary left
 * "running" and that have no record (hl_batch_was_lost), and does them again; it resumes
 * as hoplite batch does (a run recorded before the end is taken as done).
 */
#include <errno.h>
#include <math.h>
#include <mpi.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <hoplite/batch.h>
#include <hoplite/util.h>

/* Messages: rank 0 -> worker TAG_RUN (a uint64 run index; STOP: no more), worker -> rank 0
 * TAG_DONE (a uint64 run index, a byte OUTCOME then the packed outcome, or a byte LOST then
 * the text of why there is none). */
#define TAG_RUN 1
#define TAG_DONE 2
#define STOP UINT64_MAX
/* Runs handed to a worker at a time: the one it makes and the next. */
#define DEPTH 2
#define OUTCOME 1
#define LOST 0
/* The longest why-no-outcome text sent. */
#define WHY_MAX 256
/* Rank 0's sleeps between probes when idle, s: from, and at most */
#define IDLE_MIN 100e-6
#define IDLE_MAX 5e-3

static volatile sig_atomic_t stop_signal;

static void on_stop(int sig)
{
    stop_signal = sig;
}

typedef struct args {
    const char *plan, *out;
    int redo_failed;
    double timeout; /* s per run, 0: none */
    const char **plugins;
    size_t nplugins;
} args;

static void usage(FILE *f)
{
    fputs("Usage: mpirun -n N hoplite-mpi batch PLAN.json [-o DIR] [--timeout S] "
          "[--redo-failed] [--plugin PATH]...\n"
          "Run a batch plan (docs/batch.md) over the ranks of an MPI job: rank 0 hands the\n"
          "runs out and keeps DIR/summary.json, the other ranks make them. Output folder,\n"
          "records, summary and resuming are those of 'hoplite batch' (docs/mpi.md).\n"
          "--timeout S: each run in a process of its own, stopped after S s (wall clock) and\n"
          "recorded as timed out; the batch goes on.\n",
          f);
}

/* 0 ok, 2 usage error (reported by rank 0), 1 --help. */
static int parse(int argc, char **argv, args *a, int rank)
{
    memset(a, 0, sizeof *a);
    a->plugins = calloc((size_t)argc, sizeof *a->plugins);
    if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        if (rank == 0)
            usage(stdout);
        return 1;
    }
    if (argc < 2 || strcmp(argv[1], "batch") != 0) {
        if (rank == 0)
            fputs("hoplite-mpi: expected 'batch PLAN.json' (see --help)\n", stderr);
        return 2;
    }
    for (int i = 2; i < argc; i++) {
        const char *s = argv[i];
        if ((strcmp(s, "-o") == 0 || strcmp(s, "--plugin") == 0) && i + 1 < argc &&
            argv[i + 1][0]) {
            if (s[1] == 'o')
                a->out = argv[++i];
            else
                a->plugins[a->nplugins++] = argv[++i];
        } else if (strcmp(s, "--timeout") == 0) {
            char *end = NULL;
            double t = i + 1 < argc ? strtod(argv[i + 1], &end) : NAN;
            if (!end || end == argv[i + 1] || *end || !(t > 0) || !isfinite(t)) {
                if (rank == 0)
                    fprintf(stderr, "hoplite-mpi batch: --timeout '%s': expected seconds > 0\n",
                            i + 1 < argc ? argv[i + 1] : "");
                return 2;
            }
            a->timeout = t;
            i++;
        } else if (strcmp(s, "--redo-failed") == 0) {
            a->redo_failed = 1;
        } else if (strcmp(s, "--help") == 0) {
            if (rank == 0)
                usage(stdout);
            return 1;
        } else if (s[0] != '-' && !a->plan) {
            a->plan = s;
        } else {
            if (rank == 0)
                fprintf(stderr, "hoplite-mpi batch: unknown option or argument '%s' (see "
                                "--help)\n",
                        s);
            return 2;
        }
    }
    if (!a->plan) {
        if (rank == 0)
            fputs("hoplite-mpi batch: missing PLAN (a batch plan, .json)\n", stderr);
        return 2;
    }
    return 0;
}

static void print_diag(const hl_diag *d)
{
    for (size_t k = 0; d && k < hl_diag_count(d); k++) {
        const hl_msg *m = hl_diag_get(d, k);
        char line[2048];
        hl_msg_format(m, line, sizeof line);
        fprintf(stderr, "%s\n", line);
    }
}

static void on_failed(void *ctx, const char *run, const char *message, int earlier)
{
    (void)ctx;
    if (earlier)
        fprintf(stderr, "hoplite-mpi batch: run '%s' failed in an earlier batch (kept; "
                        "--redo-failed runs it again): %s\n",
                run, message ? message : "");
    else
        fprintf(stderr, "hoplite-mpi batch: run '%s' failed: %s\n", run,
                message ? message : "(no message)");
}

/* ------------------------------------------------------------------ workers ---- */

/* Make run i here (isolated: in a process of its own, bounded by the timeout) into buf:
 * OUTCOME and the packed outcome, or LOST and why there is none. Returns the bytes. */
static size_t make_run(hl_batch *b, int isolate, size_t i, unsigned char *buf, size_t cap)
{
    size_t n = 0;
    char why[WHY_MAX] = "the run left no record (its rank could not write it)";
    if (isolate)
        n = hl_batch_run_isolated(b, i, buf + 1, cap - 1, why, sizeof why);
    else
        n = hl_batch_run(b, i, buf + 1, cap - 1);
    if (n > 0) {
        buf[0] = OUTCOME;
        return 1 + n;
    }
    buf[0] = LOST;
    n = strlen(why);
    n = n < cap - 1 ? n : cap - 1;
    memcpy(buf + 1, why, n);
    return 1 + n;
}

/* The size of a buffer for make_run. */
static size_t run_buf_size(const hl_batch *b)
{
    size_t n = hl_batch_result_max(b);
    return 1 + (n > WHY_MAX ? n : WHY_MAX);
}

static void worker(hl_batch *b, int isolate)
{
    size_t cap = run_buf_size(b);
    unsigned char *buf = malloc(sizeof(uint64_t) + cap);
    for (;;) {
        uint64_t i;
        MPI_Recv(&i, 1, MPI_UINT64_T, 0, TAG_RUN, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (i == STOP)
            break;
        size_t n = buf ? make_run(b, isolate, (size_t)i, buf + sizeof i, cap) : 0;
        if (buf)
            memcpy(buf, &i, sizeof i);
        else
            buf = (unsigned char *)&i; /* out of memory: the run index alone, no outcome */
        MPI_Send(buf, (int)(sizeof i + n), MPI_BYTE, 0, TAG_DONE, MPI_COMM_WORLD);
        if (buf == (unsigned char *)&i)
            buf = NULL;
    }
    free(buf);
}

/* Give run i's outcome (n bytes of make_run at m; n = 0: none came) to the batch. */
static void ended(hl_batch *b, size_t i, const unsigned char *m, size_t n, double wall)
{
    if (n > 1 && m[0] == OUTCOME) {
        hl_batch_ended(b, i, m + 1, n - 1, NULL, wall);
    } else {
        char why[WHY_MAX + 1] = "the run left no record (its rank could not write it)";
        if (n > 1) {
            size_t k = n - 1 < WHY_MAX ? n - 1 : WHY_MAX;
            memcpy(why, m + 1, k);
            why[k] = '\0';
        }
        hl_batch_ended(b, i, NULL, 0, why, wall);
    }
}

/* ------------------------------------------------------------------- rank 0 ---- */

typedef struct sched {
    hl_batch *b;
    size_t *order, norder, next; /* the runs to do, in hand-out order */
    size_t *slots;               /* per rank, DEPTH runs in flight (SIZE_MAX: none) */
    double *sent;                /* ... and when they were handed out */
    int size;
    size_t inflight;
} sched;

static double *cost_of; /* for the sort: the runs' costs */

static int by_cost(const void *pa, const void *pb)
{
    size_t a = *(const size_t *)pa, b = *(const size_t *)pb;
    double ca = cost_of[a], cb = cost_of[b];
    /* known costs first, longest first; then plan order */
    int ka = !isnan(ca), kb = !isnan(cb);
    if (ka != kb)
        return kb - ka;
    if (ka && ca != cb)
        return ca < cb ? 1 : -1;
    return (a > b) - (a < b);
}

/* The next run to hand out (want()ed), or SIZE_MAX. */
static size_t take_next(sched *s)
{
    while (s->next < s->norder) {
        size_t i = s->order[s->next++];
        if (hl_batch_want(s->b, i))
            return i;
    }
    return SIZE_MAX;
}

static void hand_out(sched *s, int r)
{
    for (int k = 0; k < DEPTH; k++) {
        size_t *slot = &s->slots[(size_t)r * DEPTH + (size_t)k];
        if (*slot != SIZE_MAX)
            continue;
        size_t i = take_next(s);
        if (i == SIZE_MAX)
            return;
        uint64_t v = i;
        MPI_Send(&v, 1, MPI_UINT64_T, r, TAG_RUN, MPI_COMM_WORLD);
        *slot = i;
        s->sent[(size_t)r * DEPTH + (size_t)k] = hl_clock_seconds();
        s->inflight++;
    }
}

/* Take a worker's message; returns the run's time from hand-out to outcome, s (0 when
 * the message was not a run's). */
static double receive(sched *s, const MPI_Status *st, unsigned char *buf, int cap)
{
    int n = 0;
    MPI_Get_count(st, MPI_BYTE, &n);
    MPI_Recv(buf, cap, MPI_BYTE, st->MPI_SOURCE, TAG_DONE, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    uint64_t i;
    if (n < (int)sizeof i)
        return 0.0;
    memcpy(&i, buf, sizeof i);
    int r = st->MPI_SOURCE;
    for (int k = 0; k < DEPTH; k++) {
        size_t j = (size_t)r * DEPTH + (size_t)k;
        if (s->slots[j] != i)
            continue;
        double wall = hl_clock_seconds() - s->sent[j];
        s->slots[j] = SIZE_MAX;
        s->inflight--;
        ended(s->b, (size_t)i, buf + sizeof i, (size_t)n - sizeof i, wall);
        return wall;
    }
    return 0.0;
}

static int coordinator(hl_batch *b, int size, int isolate, hl_diag *d)
{
    const hl_plan *p = hl_batch_plan(b);
    hl_status st = hl_batch_begin(b, size, d);
    print_diag(d);
    hl_diag_clear(d);
    if (st == HL_OK && hl_batch_lost_count(b) > 0) {
        fprintf(stderr, "hoplite-mpi batch: %zu runs were lost by an earlier batch (under way "
                        "when it ended or lost a rank), done again now:",
                hl_batch_lost_count(b));
        for (size_t i = 0; i < p->nruns; i++)
            if (hl_batch_was_lost(b, i))
                fprintf(stderr, " %s", p->runs[i].name);
        fputc('\n', stderr);
    }
    sched s;
    memset(&s, 0, sizeof s);
    s.b = b;
    s.size = size;
    s.order = malloc((p->nruns + 1) * sizeof *s.order);
    cost_of = malloc((p->nruns + 1) * sizeof *cost_of);
    s.slots = malloc((size_t)size * DEPTH * sizeof *s.slots);
    s.sent = calloc((size_t)size * DEPTH, sizeof *s.sent);
    size_t cap = run_buf_size(b) + sizeof(uint64_t);
    unsigned char *buf = malloc(cap);
    if (!s.order || !cost_of || !s.slots || !s.sent || !buf) {
        fputs("hoplite-mpi batch: out of memory\n", stderr);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    for (size_t k = 0; k < (size_t)size * DEPTH; k++)
        s.slots[k] = SIZE_MAX;
    if (st == HL_OK) {
        for (size_t i = 0; i < p->nruns; i++) {
            const hl_run_outcome *o = hl_batch_outcome(b, i);
            if (o->state == HL_RUN_PENDING) {
                cost_of[i] = hl_batch_cost(b, i);
                s.order[s.norder++] = i;
            }
        }
        qsort(s.order, s.norder, sizeof *s.order, by_cost);
    }
    for (int r = 1; r < size; r++)
        hand_out(&s, r);
    /* Rank 0 idles in sleeps between probes, backing off (doubling) while nothing comes,
     * up to an eighth of the mean time from hand-out to outcome: each worker has DEPTH
     * runs in hand, so an answer that late still never leaves one waiting, and runs of a
     * second cost rank 0 some hundreds of wake-ups a second, not ten thousand (a 0.1 ms
     * poll was as much CPU time as a small run's own, taken from the workers on a busy
     * machine). */
    double idle = IDLE_MIN, walls = 0.0;
    size_t nwalls = 0;
    while (st == HL_OK && !stop_signal && (s.inflight > 0 || s.next < s.norder)) {
        int flag = 0;
        MPI_Status ms;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_DONE, MPI_COMM_WORLD, &flag, &ms);
        if (flag) {
            walls += receive(&s, &ms, buf, (int)cap);
            nwalls++;
            hand_out(&s, ms.MPI_SOURCE);
            idle = IDLE_MIN;
        } else if (size == 1 && s.next < s.norder) {
            /* the only rank: make the runs here */
            size_t i = take_next(&s);
            if (i != SIZE_MAX) {
                double t0 = hl_clock_seconds();
                size_t n = make_run(b, isolate, i, buf, cap);
                ended(b, i, buf, n, hl_clock_seconds() - t0);
            }
        } else {
            struct timespec ts = {0, (long)(idle * 1e9)};
            nanosleep(&ts, NULL);
            double cap_s = nwalls ? walls / (double)nwalls / 8.0 : IDLE_MIN;
            idle = fmin(fmax(2.0 * idle, IDLE_MIN), fmin(fmax(cap_s, IDLE_MIN), IDLE_MAX));
        }
        (void)hl_batch_tick(b);
    }
    /* the runs still in flight: lost (the job is ending under us), or none */
    size_t lost = 0;
    for (size_t k = 0; k < (size_t)size * DEPTH; k++)
        if (s.slots[k] != SIZE_MAX) {
            if (lost++ == 0)
                fprintf(stderr, "hoplite-mpi batch: stopped by signal %d (a rank died, or the "
                                "job was cancelled); runs lost, done again by the next batch:",
                        (int)stop_signal);
            fprintf(stderr, " %s", p->runs[s.slots[k]].name);
        }
    /* they stay "running" in the last summary: the next batch names them as lost */
    if (lost)
        fputc('\n', stderr);
    hl_status se = st == HL_OK || hl_batch_summary_path(b) ? hl_batch_end(b, d) : HL_OK;
    print_diag(d);
    if (!stop_signal)
        for (int r = 1; r < size; r++) {
            uint64_t v = STOP;
            MPI_Send(&v, 1, MPI_UINT64_T, r, TAG_RUN, MPI_COMM_WORLD);
        }
    size_t passed = 0, failed = 0, reused = 0;
    for (size_t i = 0; i < p->nruns; i++) {
        const hl_run_outcome *o = hl_batch_outcome(b, i);
        passed += o->state == HL_RUN_OK;
        failed += o->state == HL_RUN_FAILED;
        reused += o->reused;
    }
    if (st == HL_OK)
        fprintf(stderr,
                "hoplite-mpi batch: %zu runs: %zu passed, %zu failed (%zu done before), %d "
                "ranks; summary in %s\n",
                p->nruns, passed, failed, reused, size, hl_batch_summary_path(b));
    free(s.order);
    free(cost_of);
    free(s.slots);
    free(s.sent);
    free(buf);
    if (st != HL_OK || se != HL_OK)
        return hl_status_exit_code(st != HL_OK ? st : se) ? hl_status_exit_code(st != HL_OK ? st : se) : 1;
    return failed > 0 || passed != p->nruns ? 1 : 0;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    args a;
    int pc = parse(argc, argv, &a, rank);
    if (pc != 0) {
        free(a.plugins);
        MPI_Finalize();
        return pc == 1 ? 0 : 2;
    }
    if (rank == 0) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_stop;
        sigaction(SIGTERM, &sa, NULL);
        sigaction(SIGINT, &sa, NULL);
    }
    hl_diag *d = hl_diag_create();
    hl_batch_opts o;
    memset(&o, 0, sizeof o);
    o.plan = a.plan;
    o.out_dir = a.out;
    o.redo_failed = a.redo_failed;
    o.timeout = a.timeout;
    o.limits = hl_limits_default();
    o.plugins = a.plugins;
    o.nplugins = a.nplugins;
    o.skip_run_checks = rank != 0; /* rank 0 checks every run; the others trust it */
    o.on_failed = rank == 0 ? on_failed : NULL;
    hl_batch *b = NULL;
    hl_status s = d ? hl_batch_open(&o, &b, d) : HL_ERR_NOMEM;
    if (rank == 0)
        print_diag(d);
    hl_diag_clear(d);
    /* every rank must have opened the batch before rank 0 hands out runs */
    int ok = s == HL_OK, all = 0;
    MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
    int code;
    if (!all) {
        if (rank == 0 && ok)
            fputs("hoplite-mpi batch: another rank could not open the batch (is the plan on a "
                  "file system every rank sees?)\n",
                  stderr);
        code = ok ? 3 : hl_status_exit_code(s) ? hl_status_exit_code(s) : 3;
    } else if (rank == 0) {
        code = coordinator(b, size, a.timeout > 0, d);
    } else {
        worker(b, a.timeout > 0);
        code = 0;
    }
    hl_batch_close(b);
    hl_diag_destroy(d);
    free(a.plugins);
    if (rank == 0 && stop_signal) {
        /* the job is being torn down: leave now, with what is written */
        fflush(stderr);
        _exit(1);
    }
    MPI_Finalize();
    return code;
}
