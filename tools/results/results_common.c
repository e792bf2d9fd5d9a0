/* hoplite CLI — atomic output files and per-variable statistics (results.h). */
#include <hoplite/results.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

static void out_release(hl_out_file *o)
{
    free(o->path);
    free(o->tmp);
    o->path = NULL;
    o->tmp = NULL;
    o->f = NULL;
    o->is_stdout = 0;
}

hl_status hl_out_open(hl_out_file *o, const char *path, hl_diag *d)
{
    memset(o, 0, sizeof *o);
    if (strcmp(path, "-") == 0) {
        o->f = stdout;
        o->is_stdout = 1;
        o->path = dup_str(path);
        if (!o->path)
            return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        return HL_OK;
    }
    o->path = dup_str(path);
    /* "<path>.tmp.<pid>": same folder, so rename() is atomic on POSIX file systems. */
    size_t n = strlen(path) + 32;
    o->tmp = malloc(n);
    if (!o->path || !o->tmp) {
        out_release(o);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    snprintf(o->tmp, n, "%s.tmp.%ld", path, (long)getpid());
    /* O_EXCL: never write through a file or link someone else left at the temporary
     * name. Mode 0666 is reduced by the umask like any new file. */
    int fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        int e = errno;
        hl_status s = hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0),
                                    "cannot create the output file '%s': %s", o->tmp,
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
                                    "cannot open the output file '%s': %s", o->tmp,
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
    char *dir = dup_str(path);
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
    } else if (fsync(fileno(o->f)) != 0) {
        step = "fsync";
        e = errno;
    }
    if (fclose(o->f) != 0 && !step) {
        step = "close";
        e = errno;
    }
    o->f = NULL;
    if (!step && rename(o->tmp, o->path) != 0) {
        step = "rename";
        e = errno;
    }
    if (step) {
        unlink(o->tmp);
        hl_status s = hl_diag_error(d, HL_ERR_IO, hl_where_file(o->path, 0),
                                    "cannot write the output file (%s of '%s' failed: %s); "
                                    "nothing was written",
                                    step, o->tmp, e ? strerror(e) : "I/O error");
        out_release(o);
        return s;
    }
    sync_parent_dir(o->path);
    out_release(o);
    return HL_OK;
}

void hl_out_abort(hl_out_file *o)
{
    if (o->f && !o->is_stdout) {
        fclose(o->f);
        o->f = NULL;
    }
    if (o->tmp)
        unlink(o->tmp);
    if (o->is_stdout)
        fflush(stdout);
    out_release(o);
}

hl_var_stats hl_stats_compute(const double *v, size_t n)
{
    hl_var_stats st = {NAN, NAN, NAN, NAN, 0};
    if (n == 0 || !v)
        return st;
    st.final = v[n - 1];
    double sum = 0.0;
    size_t finite = 0;
    for (size_t i = 0; i < n; i++) {
        double x = v[i];
        if (!isfinite(x)) {
            st.nonfinite++;
            continue;
        }
        if (finite == 0 || x < st.min)
            st.min = x;
        if (finite == 0 || x > st.max)
            st.max = x;
        sum += x;
        finite++;
    }
    if (finite > 0)
        st.mean = sum / (double)finite;
    return st;
}
