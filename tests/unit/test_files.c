/* hoplite tests — the core helpers: whole-file reading, atomic output files through links,
 * devices and FIFOs (hoplite/files.h), edit distance and suggestions (hoplite/util.h). */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/files.h>
#include <hoplite/util.h>

#include "testkit.h"

static int make_tmp(char *dir, size_t n)
{
    snprintf(dir, n, "/tmp/hoplite-files-XXXXXX");
    return mkdtemp(dir) != NULL;
}

static int put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return 0;
    fputs(text, f);
    return fclose(f) == 0;
}

static char *get(const char *path)
{
    char *buf = NULL;
    size_t n = 0;
    return hl_file_read(path, 0, &buf, &n, NULL) == HL_OK ? buf : NULL;
}

/* Entries of dir whose name holds ".tmp." (temporary files left behind). */
static int count_tmp(const char *dir)
{
    DIR *dd = opendir(dir);
    int n = 0;
    for (struct dirent *e; dd && (e = readdir(dd)) != NULL;)
        n += strstr(e->d_name, ".tmp.") != NULL;
    if (dd)
        closedir(dd);
    return n;
}

static int test_read(void)
{
    char dir[64], path[128];
    ENSURE(make_tmp(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/a.txt", dir);
    ENSURE(put(path, "hello"));
    char *buf = NULL;
    size_t n = 0;
    hl_file_error e;
    ENSURE(hl_file_read(path, 0, &buf, &n, &e) == HL_OK);
    ENSURE(n == 5 && strcmp(buf, "hello") == 0);
    free(buf);
    /* the limit: 5 bytes pass a limit of 5, not of 4 (the size is in the error) */
    ENSURE(hl_file_read(path, 5, &buf, &n, &e) == HL_OK);
    free(buf);
    ENSURE(hl_file_read(path, 4, &buf, &n, &e) == HL_ERR_LIMIT);
    ENSURE(buf == NULL && e.fail == HL_FILE_TOO_BIG && e.size == 5);
    /* a missing file, a folder, a device */
    ENSURE(hl_file_read("/nonexistent/x", 0, &buf, &n, &e) == HL_ERR_IO);
    ENSURE(e.fail == HL_FILE_OPEN && e.err == ENOENT);
    ENSURE(hl_file_read(dir, 0, &buf, &n, &e) == HL_ERR_IO && e.fail == HL_FILE_NOT_REGULAR);
    ENSURE(hl_file_read("/dev/zero", 0, &buf, &n, &e) == HL_ERR_IO);
    ENSURE(e.fail == HL_FILE_NOT_REGULAR);
    /* a FIFO without a writer is refused at once, not waited on */
    char fifo[128];
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    ENSURE(mkfifo(fifo, 0600) == 0);
    ENSURE(hl_file_read(fifo, 0, &buf, &n, &e) == HL_ERR_IO && e.fail == HL_FILE_NOT_REGULAR);
    /* the message names what, the path and the limit's option */
    hl_diag *d = hl_diag_create();
    ENSURE(hl_file_read(path, 4, &buf, &n, &e) == HL_ERR_LIMIT);
    ENSURE(hl_file_report(d, hl_where_file(path, 0), "table", path, &e, 4, HL_LIMIT_FILE_SIZE) ==
           HL_ERR_LIMIT);
    ENSURE(tk_diag_has(d, "table '") && tk_diag_has(d, "is 5 bytes, more than the limit of 4"));
    ENSURE(tk_diag_has(d, "--limit file-size=SIZE"));
    hl_diag_destroy(d);
    unlink(fifo);
    unlink(path);
    rmdir(dir);
    return 0;
}

static int test_out_link(void)
{
    char dir[64], target[128], link[128];
    ENSURE(make_tmp(dir, sizeof dir));
    snprintf(target, sizeof target, "%s/real.json", dir);
    snprintf(link, sizeof link, "%s/link.json", dir);
    ENSURE(put(target, "old"));
    ENSURE(symlink("real.json", link) == 0);
    hl_diag *d = hl_diag_create();
    ENSURE_OK(hl_out_write_all(link, NULL, "new", 3, d), d);
    /* the link stays a link; the file it names has the new content */
    struct stat st;
    ENSURE(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
    char *t = get(target);
    ENSURE(t && strcmp(t, "new") == 0);
    free(t);
    ENSURE(!count_tmp(dir));
    /* a dangling link: the file it names is created */
    unlink(target);
    ENSURE_OK(hl_out_write_all(link, NULL, "again", 5, d), d);
    t = get(target);
    ENSURE(t && strcmp(t, "again") == 0);
    free(t);
    ENSURE(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
    unlink(link);
    unlink(target);
    rmdir(dir);
    hl_diag_destroy(d);
    return 0;
}

static void *drain(void *arg)
{
    const char *path = arg;
    int fd = open(path, O_RDONLY);
    static char got[64];
    ssize_t n = fd >= 0 ? read(fd, got, sizeof got - 1) : -1;
    got[n > 0 ? n : 0] = '\0';
    if (fd >= 0)
        close(fd);
    return got;
}

static int test_out_device_fifo(void)
{
    hl_diag *d = hl_diag_create();
    /* a device is written in place: no temporary file next to it, no rename over it */
    hl_out_file o;
    ENSURE_OK(hl_out_open(&o, "/dev/null", NULL, d), d);
    ENSURE(o.in_place && o.tmp == NULL);
    fputs("discarded", o.f);
    ENSURE_OK(hl_out_commit(&o, d), d);
    struct stat st;
    ENSURE(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode));
    /* a FIFO is written in place, to whoever reads it */
    char dir[64], fifo[128];
    ENSURE(make_tmp(dir, sizeof dir));
    snprintf(fifo, sizeof fifo, "%s/pipe", dir);
    ENSURE(mkfifo(fifo, 0600) == 0);
    pthread_t th;
    ENSURE(pthread_create(&th, NULL, drain, fifo) == 0);
    ENSURE_OK(hl_out_write_all(fifo, NULL, "through", 7, d), d);
    void *got = NULL;
    pthread_join(th, &got);
    ENSURE(got && strcmp(got, "through") == 0);
    ENSURE(stat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
    unlink(fifo);
    rmdir(dir);
    hl_diag_destroy(d);
    return 0;
}

static int test_suggest(void)
{
    ENSURE(hl_edit_distance("volume", "volume", 3) == 0);
    ENSURE(hl_edit_distance("volme", "volume", 3) == 1);
    ENSURE(hl_edit_distance("kitten", "sitting", 5) == 3);
    /* beyond the cap: cap + 1, found early for a long string */
    char longname[5000];
    memset(longname, 'x', sizeof longname - 1);
    longname[sizeof longname - 1] = '\0';
    ENSURE(hl_edit_distance(longname, "volume", 2) == 3);
    ENSURE(hl_edit_distance("abc", "xyz", 1) == 2);
    static const char *const names[] = {"hydraulic.volume", "hydraulic.tank", "signal.gain"};
    ENSURE(strcmp(hl_suggest("hydraulic.volme", names, 3, NULL), "hydraulic.volume") == 0);
    ENSURE(hl_suggest("mechanic.mass", names, 3, NULL) == NULL);
    ENSURE(hl_suggest("x", names, 0, NULL) == NULL);
    double t0 = hl_clock_seconds(), t1 = hl_clock_seconds();
    ENSURE(t1 >= t0 && t0 > 0);
    return 0;
}

static const tk_test tests[] = {
    {"read", test_read},
    {"out_link", test_out_link},
    {"out_device_fifo", test_out_device_fifo},
    {"suggest", test_suggest},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
