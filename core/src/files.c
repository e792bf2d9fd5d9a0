/* hoplite — whole-file reading and atomic output files (hoplite/files.h). */
#include <errno.h>
#include <fcntl.h>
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

static void out_release(hl_out_file *o)
{
    free(o->path);
    free(o->target);
    free(o->tmp);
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

hl_status hl_out_open(hl_out_file *o, const char *path, const char *what, hl_diag *d)
{
    memset(o, 0, sizeof *o);
    o->what = what ? what : "output file";
    o->path = hl_strdup(path);
    if (!o->path)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    if (strcmp(path, "-") == 0) {
        o->f = stdout;
        o->is_stdout = 1;
        return HL_OK;
    }
    int lerr = 0;
    o->target = follow_links(path, &lerr);
    if (!o->target) {
        hl_status s =
            lerr ? hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0),
                                 "cannot write the %s '%s': %s", o->what, path, strerror(lerr))
                 : hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        out_release(o);
        return s;
    }
    struct stat st;
    if (stat(o->target, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
        /* A device or FIFO: written in place (there is nothing to replace atomically). */
        int fd = open(o->target, O_WRONLY | O_CLOEXEC | O_NOCTTY);
        o->f = fd >= 0 ? fdopen(fd, "w") : NULL;
        if (!o->f) {
            int e = errno;
            if (fd >= 0)
                close(fd);
            hl_status s = hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0),
                                        "cannot open the %s '%s': %s", o->what, o->target,
                                        strerror(e));
            out_release(o);
            return s;
        }
        o->in_place = 1;
        return HL_OK;
    }
    /* "<target>.tmp.<pid>": same folder, so rename() is atomic on POSIX file systems. */
    size_t n = strlen(o->target) + 32;
    o->tmp = hl_malloc(n);
    if (!o->tmp) {
        out_release(o);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    snprintf(o->tmp, n, "%s.tmp.%ld", o->target, (long)getpid());
    /* O_EXCL: never write through a file or link someone else left at the temporary
     * name. Mode 0666 is reduced by the umask like any new file. */
    int fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        int e = errno;
        hl_status s = hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0),
                                    "cannot create the %s '%s': %s", o->what, o->tmp,
                                    strerror(e));
        out_release(o);
        return s;
    }
    o->f = fdopen(fd, "w");
    if (!o->f) {
        int e = errno;
        close(fd);
        unlink(o->tmp);
        hl_status s = hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0),
                                    "cannot open the %s '%s': %s", o->what, o->tmp,
                                    strerror(e));
        out_release(o);
        return s;
    }
    return HL_OK;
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

hl_status hl_out_commit(hl_out_file *o, hl_diag *d)
{
    if (!o->f) {
        out_release(o);
        return hl_diag_error(d, HL_ERR_INTERNAL, hl_where_none(),
                             "output file committed without being open");
    }
    if (o->is_stdout) {
        int bad = fflush(stdout) != 0 || ferror(stdout);
        out_release(o);
        if (bad)
            return hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                                 "cannot write the results to standard output");
        return HL_OK;
    }
    const char *step = NULL;
    int e = 0;
    if (fflush(o->f) != 0 || ferror(o->f)) {
        step = "write";
        e = errno;
    } else if (!o->in_place && fsync(fileno(o->f)) != 0) {
        step = "fsync";
        e = errno;
    }
    if (fclose(o->f) != 0 && !step) {
        step = "close";
        e = errno;
    }
    o->f = NULL;
    if (o->in_place) {
        hl_status s = HL_OK;
        if (step)
            s = hl_diag_error(d, HL_ERR_IO, hl_where_file(o->path, 0),
                              "cannot write the %s ('%s' failed on '%s': %s)", o->what, step,
                              o->target, e ? strerror(e) : "I/O error");
        out_release(o);
        return s;
    }
    if (!step && rename(o->tmp, o->target) != 0) {
        step = "rename";
        e = errno;
    }
    if (step) {
        unlink(o->tmp);
        hl_status s = hl_diag_error(d, HL_ERR_IO, hl_where_file(o->path, 0),
                                    "cannot write the %s (%s of '%s' failed: %s); "
                                    "nothing was written",
                                    o->what, step, o->tmp, e ? strerror(e) : "I/O error");
        out_release(o);
        return s;
    }
    sync_parent_dir(o->target);
    out_release(o);
    return HL_OK;
}

void hl_out_abort(hl_out_file *o)
{
    if (o->f && !o->is_stdout)
        fclose(o->f);
    o->f = NULL;
    if (o->tmp)
        unlink(o->tmp);
    if (o->is_stdout)
        fflush(stdout);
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
