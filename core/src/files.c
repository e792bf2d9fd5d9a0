/* hoplite — whole-file reading and atomic output files (hoplite/files.h). */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/alloc.h>
#include <hoplite/files.h>
#include <hoplite/limits.h>

static hl_status read_fail(hl_file_error *e, hl_file_fail f, int err, unsigned long long size)
{
    if (e) {
        e->fail = f;
        e->err = err;
        e->size = size;
    }
    switch (f) {
    case HL_FILE_TOO_BIG:
        return HL_ERR_LIMIT;
    case HL_FILE_NOMEM:
        return HL_ERR_NOMEM;
    default:
        return HL_ERR_IO;
    }
}

hl_status hl_file_read(const char *path, size_t max, char **out, size_t *len, hl_file_error *e)
{
    return hl_file_read_id(path, max, out, len, e, NULL);
}

hl_status hl_file_read_id(const char *path, size_t max, char **out, size_t *len,
                          hl_file_error *e, unsigned long long id[2])
{
    *out = NULL;
    if (len)
        *len = 0;
    if (e)
        memset(e, 0, sizeof *e);
    /* No object is larger than PTRDIFF_MAX; room for one byte past the limit and the NUL. */
    if (max == 0 || max > (size_t)PTRDIFF_MAX - 2)
        max = (size_t)PTRDIFF_MAX - 2;
    /* O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below. */
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    if (fd < 0)
        return read_fail(e, HL_FILE_OPEN, errno, 0);
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int err = errno;
        close(fd);
        return read_fail(e, HL_FILE_STAT, err, 0);
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return read_fail(e, HL_FILE_NOT_REGULAR, 0, 0);
    }
    if ((unsigned long long)st.st_size > (unsigned long long)max) {
        close(fd);
        return read_fail(e, HL_FILE_TOO_BIG, 0, (unsigned long long)st.st_size);
    }
    /* Room for the size fstat() gave and one byte more: a file that grew is then seen. */
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *buf = hl_malloc(cap + 1);
    if (!buf) {
        close(fd);
        return read_fail(e, HL_FILE_NOMEM, 0, 0);
    }
    for (;;) {
        if (n == cap) {
            if (cap > max) {
                free(buf);
                close(fd);
                return read_fail(e, HL_FILE_TOO_BIG, 0, 0);
            }
            size_t ncap = cap > (max + 1) / 2 ? max + 1 : cap * 2;
            char *nb = hl_realloc(buf, ncap + 1);
            if (!nb) {
                free(buf);
                close(fd);
                return read_fail(e, HL_FILE_NOMEM, 0, 0);
            }
            buf = nb;
            cap = ncap;
        }
        ssize_t k = read(fd, buf + n, cap - n);
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0) {
            int err = errno;
            free(buf);
            close(fd);
            return read_fail(e, HL_FILE_READ, err, 0);
        }
        if (k == 0)
            break;
        n += (size_t)k;
    }
    close(fd);
    if (n > max) {
        free(buf);
        return read_fail(e, HL_FILE_TOO_BIG, 0, 0);
    }
    buf[n] = '\0';
    if (id) {
        id[0] = (unsigned long long)st.st_dev;
        id[1] = (unsigned long long)st.st_ino;
    }
    *out = buf;
    if (len)
        *len = n;
    return HL_OK;
}

hl_status hl_file_report(hl_diag *d, hl_where w, const char *what, const char *path,
                         const hl_file_error *e, size_t max, int limit)
{
    char lt[HL_LIMIT_TEXT];
    switch (e->fail) {
    case HL_FILE_OPEN:
        return hl_diag_error(d, HL_ERR_IO, w, "cannot open %s '%s': %s", what, path,
                             strerror(e->err));
    case HL_FILE_STAT:
    case HL_FILE_READ:
        return hl_diag_error(d, HL_ERR_IO, w, "cannot read %s '%s': %s", what, path,
                             strerror(e->err));
    case HL_FILE_NOT_REGULAR:
        return hl_diag_error(d, HL_ERR_IO, w, "cannot read %s '%s': not a regular file", what,
                             path);
    case HL_FILE_TOO_BIG:
        hl_limit_format((hl_limit_id)limit, max, lt, sizeof lt);
        if (e->size)
            return hl_diag_error(d, HL_ERR_LIMIT, w,
                                 "%s '%s' is %llu bytes, more than the limit of %s; %s", what,
                                 path, e->size, lt, hl_limit_hint((hl_limit_id)limit));
        return hl_diag_error(d, HL_ERR_LIMIT, w, "%s '%s' is more than the limit of %s; %s",
                             what, path, lt, hl_limit_hint((hl_limit_id)limit));
    case HL_FILE_NOMEM:
        return hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory reading %s '%s'", what, path);
    case HL_FILE_OK:
        break;
    }
    return HL_OK;
}

/* --------------------------------------------------------- atomic output files ---- */

/* I/O fault injection (hoplite/files.h), per thread like the allocator's. */
static _Thread_local long io_fail_at;
static _Thread_local int io_fail_err;
static _Thread_local long io_count;

void hl_io_fail_at(long n, int err)
{
    io_fail_at = n > 0 ? n : 0;
    io_fail_err = err ? err : EIO;
    io_count = 0;
}

long hl_io_count(void) { return io_count; }

/* 1 (errno set) when this output operation is to fail. */
static int io_fault(void)
{
    if (io_fail_at == 0)
        return 0;
    if (++io_count == io_fail_at) {
        errno = io_fail_err;
        return 1;
    }
    return 0;
}

/* The stream of an output file: stdio over our own write function (fopencookie), so that
 * the first failure's errno is kept for the message and the injection point sees every
 * block written. */
typedef struct out_sink {
    int fd;
    int err; /* errno of the first failed write, 0: none */
} out_sink;

static ssize_t sink_write(void *c, const char *buf, size_t n)
{
    out_sink *k = c;
    if (k->err) {
        errno = k->err;
        return -1;
    }
    size_t done = 0;
    while (done < n) {
        ssize_t w = io_fault() ? -1 : write(k->fd, buf + done, n - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w < 0) {
            k->err = errno;
            return -1;
        }
        done += (size_t)w;
    }
    return (ssize_t)n;
}

static int sink_close(void *c)
{
    out_sink *k = c;
    int r = k->fd > STDERR_FILENO ? close(k->fd) : 0; /* standard output stays open */
    free(k);
    return r;
}

/* A stream writing to fd (which it closes, unless standard output). NULL: out of memory. */
static FILE *sink_open(int fd, out_sink **sk)
{
    out_sink *k = hl_malloc(sizeof *k);
    if (!k)
        return NULL;
    k->fd = fd;
    k->err = 0;
    cookie_io_functions_t io = {NULL, sink_write, NULL, sink_close};
    FILE *f = fopencookie(k, "w", io);
    if (!f) {
        free(k);
        return NULL;
    }
    /* blocks of 64 KiB: one write() per block */
    setvbuf(f, NULL, _IOFBF, 1 << 16);
    *sk = k;
    return f;
}

static void out_release(hl_out_file *o)
{
    free(o->path);
    free(o->target);
    free(o->tmp);
    free(o->named);
    memset(o, 0, sizeof *o);
}

/* The file that writing `path` replaces: path itself, or, for a symbolic link, what the
 * chain of links names (each relative target taken from its link's folder). NULL when out
 * of memory or for a chain of links that does not end (ELOOP in *err). */
static char *follow_links(const char *path, int *err)
{
    char *cur = hl_strdup(path);
    for (int hops = 0; cur && hops < 40; hops++) {
        struct stat st;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
            return cur;
        char link[PATH_MAX];
        ssize_t n = readlink(cur, link, sizeof link - 1);
        if (n < 0)
            return cur;
        link[n] = '\0';
        char *next;
        const char *slash = strrchr(cur, '/');
        if (link[0] == '/' || !slash) {
            next = hl_strdup(link);
        } else {
            size_t dn = (size_t)(slash - cur) + 1, ln = (size_t)n;
            next = hl_malloc(dn + ln + 1);
            if (next) {
                memcpy(next, cur, dn);
                memcpy(next + dn, link, ln + 1);
            }
        }
        free(cur);
        cur = next;
    }
    if (cur)
        *err = ELOOP;
    free(cur);
    return NULL;
}

static hl_status out_fail(hl_out_file *o, const char *path, const char *fmt, const char *arg,
                          int err)
{
    char text[64];
    snprintf(text, sizeof text, "%s", err ? strerror(err) : "I/O error");
    hl_status s = hl_diag_error(o->diag, err == ENOMEM ? HL_ERR_NOMEM : HL_ERR_WRITE,
                                hl_where_file(path, 0), fmt, o->what, arg, text);
    out_release(o);
    return s;
}

/* A private file in $TMPDIR (or /tmp) for a by-name writer whose output is a device, FIFO
 * or standard output: written there, then copied by hl_out_commit. */
static int private_tmp(hl_out_file *o)
{
    const char *dir = getenv("TMPDIR");
    if (!dir || !*dir)
        dir = "/tmp";
    size_t n = strlen(dir) + 32;
    o->named = hl_malloc(n);
    if (!o->named)
        return -1;
    snprintf(o->named, n, "%s/hoplite-out-XXXXXX", dir);
    int fd = io_fault() ? -1 : mkstemp(o->named);
    if (fd < 0) {
        free(o->named);
        o->named = NULL;
        return -1;
    }
    o->named_private = 1;
    return fd;
}

static hl_status out_open(hl_out_file *o, const char *path, const char *what, int named,
                          hl_diag *d)
{
    memset(o, 0, sizeof *o);
    o->what = what ? what : "output file";
    o->diag = d;
    o->path = hl_strdup(path);
    if (!o->path)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    if (strcmp(path, "-") == 0) {
        o->is_stdout = 1;
        o->in_place = 1;
        if (named) {
            int fd = private_tmp(o);
            if (fd < 0)
                return out_fail(o, path, "cannot write the %s '%s': %s", "-", errno);
            close(fd);
            return HL_OK;
        }
        o->f = stdout;
        return HL_OK;
    }
    struct stat st;
    int exists = stat(path, &st) == 0;
    if (exists && S_ISDIR(st.st_mode))
        return out_fail(o, path, "cannot write the %s '%s': %s", path, EISDIR);
    if (exists && !S_ISREG(st.st_mode)) {
        /* A device or FIFO (or a link to one, such as /dev/stdout): written in place,
         * opened by the path given; there is nothing to replace atomically. */
        int fd = io_fault() ? -1 : open(path, O_WRONLY | O_CLOEXEC | O_NOCTTY);
        if (fd < 0)
            return out_fail(o, path, "cannot open the %s '%s': %s", path, errno);
        o->in_place = 1;
        o->fd = fd;
        if (named) {
            int tfd = private_tmp(o);
            if (tfd < 0) {
                int e = errno;
                close(fd);
                return out_fail(o, path, "cannot write the %s '%s': %s", path, e);
            }
            close(tfd);
            return HL_OK;
        }
        out_sink *k = NULL;
        o->f = sink_open(fd, &k);
        if (!o->f) {
            close(fd);
            return out_fail(o, path, "cannot open the %s '%s': %s", path, ENOMEM);
        }
        o->sink = k;
        return HL_OK;
    }
    int lerr = 0;
    o->target = follow_links(path, &lerr);
    if (!o->target)
        return out_fail(o, path, "cannot write the %s '%s': %s", path, lerr ? lerr : ENOMEM);
    /* A file there is replaced with one of the same permissions; one nobody may write
     * (no write bit; root's access() would say yes) is refused. */
    mode_t mode = 0666;
    int keep_mode = 0;
    if (exists) {
        if ((st.st_mode & 0222) == 0 || access(o->target, W_OK) != 0)
            return out_fail(o, path,
                            "cannot write the %s '%s': %s (the file is read-only; it was "
                            "left as it was)",
                            path, errno == 0 || (st.st_mode & 0222) == 0 ? EACCES : errno);
        mode = st.st_mode & 07777;
        keep_mode = 1;
    }
    /* "<target>.tmp.<pid>": same folder, so rename() is atomic on POSIX file systems. */
    size_t n = strlen(o->target) + 32;
    o->tmp = hl_malloc(n);
    if (!o->tmp)
        return out_fail(o, path, "cannot write the %s '%s': %s", path, ENOMEM);
    snprintf(o->tmp, n, "%s%s%ld", o->target, HL_OUT_TMP_MARK, (long)getpid());
    /* O_EXCL: never write through a file or link someone else left at the temporary
     * name. Mode 0666 is reduced by the umask like any new file. */
    int fd = io_fault() ? -1 : open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        int e = errno;
        /* the folder is named in the message: that is what could not be written */
        return out_fail(o, path, "cannot write the %s '%s': %s", path, e);
    }
    if (keep_mode && (io_fault() || fchmod(fd, mode) != 0)) {
        int e = errno;
        close(fd);
        unlink(o->tmp);
        return out_fail(o, path, "cannot write the %s '%s': %s", path, e);
    }
    if (keep_mode && st.st_uid != geteuid())
        (void)!fchown(fd, st.st_uid, st.st_gid); /* kept where allowed (root) */
    if (named) {
        close(fd);
        o->named = hl_strdup(o->tmp);
        if (!o->named) {
            unlink(o->tmp);
            return out_fail(o, path, "cannot write the %s '%s': %s", path, ENOMEM);
        }
        return HL_OK;
    }
    out_sink *k = NULL;
    o->f = sink_open(fd, &k);
    if (!o->f) {
        close(fd);
        unlink(o->tmp);
        return out_fail(o, path, "cannot write the %s '%s': %s", path, ENOMEM);
    }
    o->sink = k;
    return HL_OK;
}

hl_status hl_out_open(hl_out_file *o, const char *path, const char *what, hl_diag *d)
{
    return out_open(o, path, what, 0, d);
}

hl_status hl_out_open_named(hl_out_file *o, const char *path, const char *what, hl_diag *d)
{
    return out_open(o, path, what, 1, d);
}

int hl_out_fd(const hl_out_file *o)
{
    return o->sink && !o->in_place ? o->sink->fd : -1;
}

int hl_out_error(const hl_out_file *o)
{
    return o->sink ? o->sink->err : 0;
}

/* fsync the folder holding `path` so that the rename itself is durable. Failure here is
 * not reported: the file is complete and in place; only crash durability is weaker. */
static void sync_parent_dir(const char *path)
{
    char *dir = hl_strdup(path);
    if (!dir)
        return;
    char *slash = strrchr(dir, '/');
    const char *name = ".";
    if (slash == dir)
        name = "/";
    else if (slash) {
        *slash = '\0';
        name = dir;
    }
    int fd = open(name, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    free(dir);
}

/* Copy the private file of a by-name writer to the device, FIFO or standard output.
 * 0, or the errno of what failed. */
static int copy_private(hl_out_file *o)
{
    int in = open(o->named, O_RDONLY | O_CLOEXEC);
    if (in < 0)
        return errno;
    int out = o->is_stdout ? STDOUT_FILENO : o->fd;
    if (o->is_stdout)
        fflush(stdout);
    char buf[1 << 16];
    int e = 0;
    for (;;) {
        ssize_t r = read(in, buf, sizeof buf);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0) {
            e = r < 0 ? errno : 0;
            break;
        }
        for (ssize_t done = 0; done < r;) {
            ssize_t w = io_fault() ? -1 : write(out, buf + done, (size_t)(r - done));
            if (w < 0 && errno == EINTR)
                continue;
            if (w < 0) {
                e = errno;
                break;
            }
            done += w;
        }
        if (e)
            break;
    }
    close(in);
    return e;
}

hl_status hl_out_commit(hl_out_file *o, hl_diag *d)
{
    o->diag = d;
    const char *shown = o->path ? o->path : "?";
    if (!o->f && !o->named) {
        out_release(o);
        return hl_diag_error(d, HL_ERR_INTERNAL, hl_where_none(),
                             "output file committed without being open");
    }
    int e = 0;
    if (o->named) {
        /* the by-name writer has closed its file: make it durable before the rename */
        if (!o->in_place && !o->no_sync) {
            int fd = open(o->named, O_RDONLY | O_CLOEXEC);
            if (fd < 0 || io_fault() || fsync(fd) != 0)
                e = errno;
            if (fd >= 0)
                close(fd);
        }
        if (o->in_place) {
            e = copy_private(o);
            unlink(o->named);
            if (!o->is_stdout)
                close(o->fd);
            if (e)
                return out_fail(o, shown, "cannot write the %s '%s': %s", shown, e);
            out_release(o);
            return HL_OK;
        }
    } else if (o->f == stdout) {
        int bad = fflush(stdout) != 0 || ferror(stdout);
        e = errno;
        if (bad)
            return out_fail(o, shown, "cannot write the %s '%s': %s", "standard output", e);
        out_release(o);
        return HL_OK;
    } else {
        int fd = o->sink ? o->sink->fd : fileno(o->f);
        if (fflush(o->f) != 0 || ferror(o->f))
            e = hl_out_error(o) ? hl_out_error(o) : errno ? errno : EIO;
        else if (!o->in_place && !o->no_sync && (io_fault() || fsync(fd) != 0))
            e = errno;
        o->sink = NULL; /* fclose frees it */
        if (fclose(o->f) != 0 && !e)
            e = errno ? errno : EIO;
        o->f = NULL;
        if (o->in_place) {
            if (e)
                return out_fail(o, shown, "cannot write the %s '%s': %s", shown, e);
            out_release(o);
            return HL_OK;
        }
    }
    if (!e && (io_fault() || rename(o->tmp, o->target) != 0))
        e = errno;
    if (e) {
        unlink(o->tmp);
        int existed = access(o->target, F_OK) == 0;
        return out_fail(o, shown,
                        existed ? "cannot write the %s '%s': %s; the file there was left as "
                                  "it was"
                                : "cannot write the %s '%s': %s; nothing was written",
                        shown, e);
    }
    if (!o->no_sync)
        sync_parent_dir(o->target);
    out_release(o);
    return HL_OK;
}

void hl_out_abort(hl_out_file *o)
{
    if (o->f && o->f != stdout)
        fclose(o->f);
    else if (o->f == stdout)
        fflush(stdout);
    o->f = NULL;
    if (o->named && o->in_place && !o->is_stdout)
        close(o->fd);
    if (o->named)
        unlink(o->named);
    if (o->tmp)
        unlink(o->tmp);
    out_release(o);
}

hl_status hl_out_write_all(const char *path, const char *what, const void *buf, size_t n,
                           hl_diag *d)
{
    hl_out_file o;
    hl_status s = hl_out_open(&o, path, what, d);
    if (s != HL_OK)
        return s;
    /* a short write leaves the stream's error flag set: the commit reports it */
    size_t w = n > 0 ? fwrite(buf, 1, n, o.f) : 0;
    (void)w;
    return hl_out_commit(&o, d);
}

int hl_same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (strcmp(a, "-") == 0 || strcmp(b, "-") == 0 || stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return 0;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* ------------------------------------------------------------- confinement ---- */

/* realpath() into an hl_malloc'd copy (so that allocation failures are injected like any
 * other); NULL with errno set. */
static char *real_path(const char *p)
{
    char *r = realpath(p, NULL);
    if (!r)
        return NULL;
    char *c = hl_strdup(r);
    free(r);
    if (!c)
        errno = ENOMEM;
    return c;
}

char *hl_path_real_folder(const char *file)
{
    const char *slash = file ? strrchr(file, '/') : NULL;
    if (!slash)
        return real_path(".");
    if (slash == file)
        return real_path("/");
    char *dir = hl_strndup(file, (size_t)(slash - file));
    if (!dir) {
        errno = ENOMEM;
        return NULL;
    }
    char *r = real_path(dir);
    free(dir);
    return r;
}

int hl_path_inside(const char *root, const char *path)
{
    if (!root || !path || !*path)
        return 0;
    char *real = real_path(path);
    if (!real && errno == ENOENT)
        real = hl_path_real_folder(path);
    if (!real)
        return 0;
    size_t n = strlen(root);
    while (n > 1 && root[n - 1] == '/')
        n--;
    /* "/" holds everything; else the root itself or a path continuing it with a '/' */
    int in = (n == 1 && root[0] == '/') ||
             (strncmp(real, root, n) == 0 && (real[n] == '\0' || real[n] == '/'));
    free(real);
    return in;
}
