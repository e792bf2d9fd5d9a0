/* hoplite — the worker pool (hoplite/workers.h): one forked process per task (reuse: per
 * worker, sent task after task over a socket), results through pipes, waiting with
 * poll(). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <hoplite/alloc.h>
#include <hoplite/util.h>
#include <hoplite/workers.h>

typedef struct slot {
    pid_t pid;       /* 0: free */
    int fd;          /* read end of the worker's pipe (reuse: its socket), -1 once closed */
    int busy;        /* a task was given to it and has not ended */
    size_t task;
    double started;  /* hl_clock_seconds() */
    int timed_out;
    char *buf;       /* the result so far */
    size_t n, cap;
} slot;

int hl_workers_cpus(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
        return CPU_COUNT(&set);
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* reuse: what a worker sends after each task, followed by `n` bytes of result. */
typedef struct msg_head {
    uint64_t task;
    int32_t code;
    uint32_t n;
} msg_head;

static int read_all(int fd, void *buf, size_t n)
{
    char *p = buf;
    while (n > 0) {
        ssize_t r = read(fd, p, n);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return -1;
        p += r;
        n -= (size_t)r;
    }
    return 0;
}

/* reuse: run task i, send its head and result, then read the next task's index; end when
 * the caller closes its end. */
static int serve(const hl_workers *w, size_t i, int fd, hl_task_out *out)
{
    for (;;) {
        out->n = 0;
        int code = w->task(w->ctx, i, out);
        size_t n = out->n < out->cap ? out->n : out->cap;
        msg_head h = {i, code, (uint32_t)n};
        if (write_all(fd, &h, sizeof h) != 0 || (n > 0 && write_all(fd, out->data, n) != 0))
            return 1;
        uint64_t next;
        if (read_all(fd, &next, sizeof next) != 0)
            return 0;
        i = (size_t)next;
    }
}

/* The worker: close what belongs to the caller and the other workers, run task i (reuse:
 * and then those it is sent), send the result, end. Never returns. */
static void worker(const hl_workers *w, size_t i, int fd, const slot *slots, int jobs,
                   pid_t parent)
{
    for (int k = 0; k < jobs; k++)
        if (slots[k].pid > 0 && slots[k].fd >= 0)
            close(slots[k].fd);
    /* die with the caller; if it is already gone, do nothing */
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent)
        _exit(1);
    hl_task_out out = {NULL, w->result_max, 0};
    out.data = hl_malloc(w->result_max ? w->result_max : 1);
    int code = 1;
    if (out.data && w->reuse)
        code = serve(w, i, fd, &out);
    else if (out.data) {
        code = w->task(w->ctx, i, &out);
        if (out.n > 0 && write_all(fd, out.data, out.n < out.cap ? out.n : out.cap) != 0)
            code = code ? code : 1;
    }
    close(fd);
    /* _exit: the caller's exit-time destructors and stdio buffers are not the worker's */
    _exit(code);
}

static void begin_task(slot *s, size_t i)
{
    s->busy = 1;
    s->task = i;
    s->started = hl_clock_seconds();
    s->timed_out = 0;
    s->n = 0;
}

/* reuse: send task i to the idle worker of s. 0 when it is gone (its end is then seen). */
static int send_task(slot *s, size_t i)
{
    uint64_t v = i;
    const char *p = (const char *)&v;
    size_t n = sizeof v;
    while (n > 0) {
        /* MSG_NOSIGNAL: a worker that died is seen at its socket's end, not by SIGPIPE */
        ssize_t r = send(s->fd, p, n, MSG_NOSIGNAL);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return 0;
        p += r;
        n -= (size_t)r;
    }
    begin_task(s, i);
    return 1;
}

/* Start a worker for task i in slot s. 0 when fork, pipe or socketpair failed (errno
 * set). */
static int start(const hl_workers *w, slot *slots, int jobs, slot *s, size_t i, pid_t parent)
{
    int p[2];
    /* reuse: one socket both ways (send() can then fail without SIGPIPE) */
    if ((w->reuse ? socketpair(AF_UNIX, SOCK_STREAM, 0, p) : pipe(p)) != 0)
        return 0;
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        int e = errno;
        close(p[0]);
        close(p[1]);
        errno = e;
        return 0;
    }
    if (pid == 0) {
        close(p[0]);
        worker(w, i, p[1], slots, jobs, parent);
    }
    close(p[1]);
    /* non-blocking: drain() reads what is there and returns to poll() */
    (void)fcntl(p[0], F_SETFD, FD_CLOEXEC);
    (void)fcntl(p[0], F_SETFL, O_NONBLOCK);
    s->pid = pid;
    s->fd = p[0];
    begin_task(s, i);
    return 1;
}

/* Read what the worker in s sent; 1 at the end of its pipe. */
static int drain(slot *s, size_t max)
{
    for (;;) {
        char tmp[4096];
        ssize_t r = read(s->fd, tmp, sizeof tmp);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK))
            return 0;
        if (r <= 0)
            return 1;
        size_t k = (size_t)r;
        if (s->n + k > max)
            k = max > s->n ? max - s->n : 0; /* more than a result may be: cut */
        if (s->n + k > s->cap) {
            size_t cap = s->cap ? s->cap : 4096;
            while (cap < s->n + k)
                cap *= 2;
            char *nb = hl_realloc(s->buf, cap);
            if (!nb)
                k = 0;
            else {
                s->buf = nb;
                s->cap = cap;
            }
        }
        memcpy(s->buf + s->n, tmp, k);
        s->n += k;
    }
}

/* reuse: the head and result of the task of s are all in its buffer: report the task's
 * end and leave the worker idle. 0 while not. */
static int take_result(const hl_workers *w, slot *s)
{
    msg_head h;
    if (!s->busy || s->n < sizeof h)
        return 0;
    memcpy(&h, s->buf, sizeof h);
    if (s->n < sizeof h + h.n)
        return 0;
    hl_task_end e;
    memset(&e, 0, sizeof e);
    e.task = s->task;
    e.started = 1;
    e.exited = 1;
    e.code = h.code;
    e.result = s->buf + sizeof h;
    e.nresult = h.n;
    e.wall = hl_clock_seconds() - s->started;
    s->busy = 0;
    s->n = 0;
    if (w->on_end)
        w->on_end(w->ctx, &e);
    return 1;
}

/* The worker of s has closed its pipe: wait for it and report its end (reuse: that of the
 * task it had, if any). */
static void finish(const hl_workers *w, slot *s)
{
    int ws = 0;
    while (waitpid(s->pid, &ws, 0) < 0 && errno == EINTR)
        ;
    hl_task_end e;
    memset(&e, 0, sizeof e);
    e.task = s->task;
    e.started = 1;
    e.exited = WIFEXITED(ws);
    e.code = e.exited ? WEXITSTATUS(ws) : -1;
    e.signal = WIFSIGNALED(ws) ? WTERMSIG(ws) : 0;
    e.timed_out = s->timed_out;
    /* reuse: what came of the task before the end is not its result */
    e.result = w->reuse ? NULL : s->buf;
    e.nresult = w->reuse ? 0 : s->n;
    e.wall = hl_clock_seconds() - s->started;
    int report = s->busy || !w->reuse;
    close(s->fd);
    s->fd = -1;
    s->pid = 0;
    s->busy = 0;
    if (report && w->on_end)
        w->on_end(w->ctx, &e);
}

/* reuse: no task is left for the idle worker of s: close its socket (it ends) and wait. */
static void retire(slot *s)
{
    close(s->fd);
    s->fd = -1;
    int ws;
    while (waitpid(s->pid, &ws, 0) < 0 && errno == EINTR)
        ;
    s->pid = 0;
}

hl_status hl_workers_run(const hl_workers *w, size_t n, hl_diag *d)
{
    int jobs = w->jobs < 1 ? 1 : w->jobs;
    if ((size_t)jobs > n)
        jobs = n > 0 ? (int)n : 1;
    slot *slots = hl_calloc((size_t)jobs, sizeof *slots);
    struct pollfd *pfd = hl_calloc((size_t)jobs, sizeof *pfd);
    if (!slots || !pfd) {
        free(slots);
        free(pfd);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    for (int k = 0; k < jobs; k++)
        slots[k].fd = -1;
    pid_t parent = getpid();
    size_t next = 0;
    int running = 0, stop = 0;
    double last_tick = hl_clock_seconds();
    for (;;) {
        /* start what fits */
        for (int k = 0; !stop && k < jobs && next < n; k++) {
            if (slots[k].pid != 0 && slots[k].busy)
                continue;
            while (next < n && w->want && !w->want(w->ctx, next))
                next++;
            if (next >= n)
                break;
            if (slots[k].pid != 0) {
                /* reuse: an idle worker; one that is gone is seen at its end */
                if (send_task(&slots[k], next)) {
                    running++;
                    next++;
                } else {
                    begin_task(&slots[k], next++); /* reported as ended with it */
                    running++;
                }
                continue;
            }
            if (!start(w, slots, jobs, &slots[k], next, parent)) {
                if (running > 0)
                    break; /* out of processes: wait for one to end, then try again */
                hl_task_end e;
                memset(&e, 0, sizeof e);
                e.task = next;
                e.err = errno;
                if (w->on_end)
                    w->on_end(w->ctx, &e);
                next++;
                k--; /* the slot is still free */
                continue;
            }
            running++;
            next++;
        }
        /* reuse: idle workers with nothing left to do end */
        for (int k = 0; w->reuse && (next >= n || stop) && k < jobs; k++)
            if (slots[k].pid != 0 && !slots[k].busy)
                retire(&slots[k]);
        if (running == 0 && (next >= n || stop))
            break;
        /* wait for a pipe, at most until the next tick or timeout */
        double now = hl_clock_seconds(), wait = 3600.0;
        if (w->tick > 0)
            wait = fmax(0.0, last_tick + w->tick - now);
        int np = 0;
        for (int k = 0; k < jobs; k++) {
            if (slots[k].pid == 0)
                continue;
            if (w->timeout > 0 && slots[k].busy && !slots[k].timed_out)
                wait = fmin(wait, fmax(0.0, slots[k].started + w->timeout - now));
            pfd[np].fd = slots[k].fd;
            pfd[np].events = POLLIN;
            pfd[np].revents = 0;
            np++;
        }
        int ms = (int)ceil(wait * 1000.0);
        int r = poll(pfd, (nfds_t)np, ms);
        if (r < 0 && errno != EINTR)
            (void)usleep(1000); /* not expected; do not spin */
        int ended = 0;
        for (int k = 0, q = 0; r > 0 && k < jobs; k++) {
            if (slots[k].pid == 0)
                continue;
            short ev = pfd[q++].revents;
            if (!(ev & (POLLIN | POLLHUP | POLLERR | POLLNVAL)))
                continue;
            /* reuse: a result is a head and at most result_max bytes */
            int at_end = drain(&slots[k], w->result_max + (w->reuse ? sizeof(msg_head) : 0));
            if (w->reuse && take_result(w, &slots[k])) {
                running--;
                ended = 1;
            }
            if (at_end) {
                running -= slots[k].busy;
                finish(w, &slots[k]);
                ended = 1;
            }
        }
        now = hl_clock_seconds();
        for (int k = 0; w->timeout > 0 && k < jobs; k++) {
            slot *s = &slots[k];
            if (s->pid > 0 && s->busy && !s->timed_out && now - s->started > w->timeout) {
                kill(s->pid, SIGKILL);
                s->timed_out = 1;
            }
        }
        if (w->on_tick && (ended || (w->tick > 0 && now - last_tick >= w->tick))) {
            if (w->on_tick(w->ctx))
                stop = 1;
            last_tick = now;
        }
    }
    for (int k = 0; k < jobs; k++)
        free(slots[k].buf);
    free(slots);
    free(pfd);
    return HL_OK;
}
