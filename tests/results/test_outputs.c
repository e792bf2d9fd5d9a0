/* hoplite tests — results files end to end through the library: every format written
 * (JSON, CSV, MAT-file 5 and 7.3) reads back through hoplite's own reader with
 * bit-identical arrays, the same names and units, the run id and the completion flag; and
 * the rules of output files (docs/robustness.md, "Outputs"): a replaced file keeps its
 * mode, a read-only one is refused, a link is written through, and the I/O-failure walk:
 * every output operation failing in turn leaves the earlier file intact and no stray
 * file, with a message naming the path and the system's reason. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/files.h>
#include <hoplite/job.h>
#include <hoplite/results.h>
#include <hoplite/results_read.h>

#include "testkit.h"

#ifndef CLI_MODELS
#error "CLI_MODELS must name tests/cli/models"
#endif

typedef struct fixture {
    hl_diag *d;
    hl_job *job;
    hl_model *m;
    char dir[64];
} fixture;

/* flow_volume.xml run to the end (or stopped after `steps` steps when > 0). */
static int setup(fixture *f, const char *model, long steps)
{
    memset(f, 0, sizeof *f);
    f->d = hl_diag_create();
    hl_job_opts o = hl_job_opts_default();
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", CLI_MODELS, model);
    o.model = path;
    ENSURE_OK(hl_job_create(&o, f->d, &f->job), f->d);
    ENSURE_OK(hl_job_load(f->job, NULL, 0, f->d, &f->m, NULL), f->d);
    ENSURE_OK(hl_job_init(f->job, f->m), f->d);
    if (steps > 0) {
        ENSURE_OK(hl_model_step(f->m, steps), f->d);
        hl_model_finish(f->m);
    } else {
        ENSURE_OK(hl_job_run(f->m, NULL, NULL), f->d);
    }
    snprintf(f->dir, sizeof f->dir, "/tmp/hoplite-out-XXXXXX");
    ENSURE(mkdtemp(f->dir) != NULL);
    return 0;
}

static size_t count_entries(const char *dir)
{
    size_t n = 0;
    DIR *dd = opendir(dir);
    struct dirent *e;
    while (dd && (e = readdir(dd)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    if (dd)
        closedir(dd);
    return n;
}

static void remove_all(const char *dir)
{
    DIR *dd = opendir(dir);
    struct dirent *e;
    char p[PATH_MAX];
    while (dd && (e = readdir(dd)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        unlink(p);
    }
    if (dd)
        closedir(dd);
    rmdir(dir);
}

static void teardown(fixture *f)
{
    if (f->dir[0])
        remove_all(f->dir);
    hl_model_destroy(f->m);
    hl_job_destroy(f->job);
    hl_diag_destroy(f->d);
}

static int same_bits(const double *a, const double *b, size_t n)
{
    return n == 0 || memcmp(a, b, n * sizeof *a) == 0;
}

/* The dataset read back is the model's results, bit for bit. */
static int check_dataset(const hl_dataset *ds, const hl_model *m, const char *run_id,
                         int complete)
{
    size_t ns = hl_results_nsamples(m), nv = hl_results_nvars(m);
    ENSURE(ds->n == ns);
    ENSURE(ds->nvars == nv);
    ENSURE(same_bits(ds->time, hl_results_time(m), ns));
    for (size_t i = 0; i < nv; i++) {
        ENSURE(strcmp(ds->names[i], hl_results_name(m, i)) == 0);
        ENSURE(strcmp(ds->units[i], hl_results_unit(m, i)) == 0);
        ENSURE(same_bits(ds->values[i], hl_results_values(m, i), ns));
    }
    ENSURE(ds->run_id && strcmp(ds->run_id, run_id) == 0);
    ENSURE(ds->complete == complete);
    return 0;
}

static int roundtrip(const char *model, long steps)
{
    fixture f;
    if (setup(&f, model, steps))
        return 1;
    char id[HL_RUN_ID_SIZE];
    hl_results_meta meta = {*hl_model_settings_c(f.m), f.d, hl_run_id_make(id)};
    ENSURE(strlen(id) == 32);
    static const struct {
        const char *name;
        hl_write_opts wo;
    } outs[] = {{"r.json", {HL_RESULTS_AUTO, 0, 0}},
                {"r.csv", {HL_RESULTS_AUTO, 0, 0}},
                {"r5.mat", {HL_RESULTS_AUTO, 5, 0}},
                {"r73.mat", {HL_RESULTS_AUTO, 73, 0}},
                {"r.txt", {HL_RESULTS_CSV, 0, 0}}};
    for (size_t k = 0; k < sizeof outs / sizeof outs[0]; k++) {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", f.dir, outs[k].name);
        ENSURE_OK(hl_results_write(f.m, &meta, path, &outs[k].wo, f.d), f.d);
        hl_dataset *ds = NULL;
        ENSURE_OK(hl_dataset_read(path, &ds, f.d), f.d);
        int bad = check_dataset(ds, f.m, id, hl_model_complete(f.m));
        hl_dataset_free(ds);
        if (bad) {
            fprintf(stderr, "in %s\n", outs[k].name);
            return 1;
        }
    }
    ENSURE(count_entries(f.dir) == 5);
    teardown(&f);
    return 0;
}

static int test_roundtrip_all_formats(void) { return roundtrip("flow_volume.xml", 0); }
/* A run stopped midway: every format says incomplete. */
static int test_roundtrip_incomplete(void) { return roundtrip("flow_volume.xml", 500); }

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    char *buf = calloc(1, 1 << 20);
    if (buf)
        (void)!fread(buf, 1, (1 << 20) - 1, fp);
    fclose(fp);
    return buf;
}

static int put(const char *path, const char *text, mode_t mode)
{
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0)
        return 0;
    int ok = write(fd, text, strlen(text)) == (ssize_t)strlen(text);
    close(fd);
    return ok && chmod(path, mode) == 0;
}

/* A replaced file keeps its permissions; one without write permission is refused and left
 * as it was (also for root, whom access() would let write). */
static int test_mode_and_read_only(void)
{
    fixture f;
    if (setup(&f, "flow_volume.xml", 0))
        return 1;
    hl_results_meta meta = {*hl_model_settings_c(f.m), f.d, NULL};
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/kept.json", f.dir);
    ENSURE(put(path, "old", 0640));
    ENSURE_OK(hl_results_write(f.m, &meta, path, NULL, f.d), f.d);
    struct stat st;
    ENSURE(stat(path, &st) == 0 && (st.st_mode & 07777) == 0640);
    snprintf(path, sizeof path, "%s/ro.csv", f.dir);
    ENSURE(put(path, "precious", 0444));
    hl_diag_clear(f.d);
    ENSURE(hl_results_write(f.m, &meta, path, NULL, f.d) == HL_ERR_WRITE);
    ENSURE(tk_diag_has(f.d, path));
    ENSURE(tk_diag_has(f.d, "read-only"));
    char *t = slurp(path);
    ENSURE(t && strcmp(t, "precious") == 0);
    free(t);
    ENSURE(count_entries(f.dir) == 2);
    teardown(&f);
    return 0;
}

/* A link is written through (the file it names replaced, the link kept); /dev/null and a
 * link to it are written in place, never replaced. */
static int test_links_and_devices(void)
{
    fixture f;
    if (setup(&f, "flow_volume.xml", 0))
        return 1;
    hl_results_meta meta = {*hl_model_settings_c(f.m), f.d, NULL};
    char real[PATH_MAX], link[PATH_MAX], dev[PATH_MAX];
    snprintf(real, sizeof real, "%s/real.mat", f.dir);
    snprintf(link, sizeof link, "%s/link.mat", f.dir);
    snprintf(dev, sizeof dev, "%s/null.csv", f.dir);
    ENSURE(put(real, "old", 0644));
    ENSURE(symlink("real.mat", link) == 0);
    ENSURE(symlink("/dev/null", dev) == 0);
    ENSURE_OK(hl_results_write(f.m, &meta, link, NULL, f.d), f.d);
    struct stat st;
    ENSURE(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
    hl_dataset *ds = NULL;
    ENSURE_OK(hl_dataset_read(real, &ds, f.d), f.d);
    ENSURE(ds->n == hl_results_nsamples(f.m));
    hl_dataset_free(ds);
    static const char *const names[] = {"/dev/null", NULL};
    for (int k = 0; k < 2; k++) {
        const char *p = names[k] ? names[k] : dev;
        ENSURE_OK(hl_results_write(f.m, &meta, p, NULL, f.d), f.d);
        hl_write_opts mat = {HL_RESULTS_MAT, 0, 0};
        ENSURE_OK(hl_results_write(f.m, &meta, p, &mat, f.d), f.d);
        ENSURE(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode));
    }
    ENSURE(lstat(dev, &st) == 0 && S_ISLNK(st.st_mode));
    ENSURE(count_entries(f.dir) == 3);
    teardown(&f);
    return 0;
}

/* The I/O-failure walk: for each format, the n-th output operation fails (ENOSPC), for
 * every n until the write succeeds. Each failure: HL_ERR_WRITE, a message naming the path
 * and "No space left on device", the earlier file unchanged, nothing else in the folder. */
static int test_io_failure_walk(void)
{
    fixture f;
    if (setup(&f, "chain.xml", 0))
        return 1;
    hl_results_meta meta = {*hl_model_settings_c(f.m), f.d, NULL};
    static const char *const names[] = {"w.json", "w.csv", "w.mat", "w73.mat"};
    long total = 0;
    for (int k = 0; k < 4; k++) {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", f.dir, names[k]);
        ENSURE(put(path, "earlier results", 0644));
        hl_write_opts wo = {HL_RESULTS_AUTO, k == 3 ? 73 : 0, 1};
        long n = 1;
        for (;; n++) {
            hl_diag_clear(f.d);
            hl_io_fail_at(n, ENOSPC);
            hl_status s = hl_results_write(f.m, &meta, path, &wo, f.d);
            long seen = hl_io_count();
            hl_io_fail_at(0, 0);
            if (s == HL_OK) {
                ENSURE(seen < n); /* no operation was failed: the walk is over */
                break;
            }
            ENSURE(s == HL_ERR_WRITE);
            ENSURE(tk_diag_has(f.d, path));
            ENSURE(tk_diag_has(f.d, "No space left on device"));
            char *t = slurp(path);
            ENSURE(t && strcmp(t, "earlier results") == 0);
            free(t);
            ENSURE(count_entries(f.dir) == (size_t)k + 1);
            ENSURE(n < 100000);
        }
        /* the walk reached a write, a fsync and a rename at least */
        ENSURE(n >= 4);
        total += n - 1;
        hl_dataset *ds = NULL;
        ENSURE_OK(hl_dataset_read(path, &ds, f.d), f.d);
        ENSURE(ds->n == hl_results_nsamples(f.m));
        hl_dataset_free(ds);
    }
    fprintf(stderr, "%ld injected failures, none corrupted a file\n", total);
    teardown(&f);
    return 0;
}

/* The library refuses to write over an input of the model (here the table it read). */
static int test_refuses_inputs(void)
{
    fixture f;
    memset(&f, 0, sizeof f);
    f.d = hl_diag_create();
    hl_job_opts o = hl_job_opts_default();
    o.model = RESULTS_MODELS "/inputs.xml";
    ENSURE_OK(hl_job_create(&o, f.d, &f.job), f.d);
    ENSURE_OK(hl_job_load(f.job, NULL, 0, f.d, &f.m, NULL), f.d);
    ENSURE_OK(hl_job_init(f.job, f.m), f.d);
    ENSURE_OK(hl_job_run(f.m, NULL, NULL), f.d);
    ENSURE(hl_model_ninputs(f.m) == 3); /* netlist, subsystem file, table */
    hl_results_meta meta = {*hl_model_settings_c(f.m), f.d, NULL};
    static const char *const ins[] = {"inputs.xml", "volume.xml", "supply.csv"};
    for (int k = 0; k < 3; k++) {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", RESULTS_MODELS, ins[k]);
        hl_diag_clear(f.d);
        ENSURE(hl_results_write(f.m, &meta, path, NULL, f.d) == HL_ERR_USAGE);
        ENSURE(tk_diag_has(f.d, "one of the model's inputs"));
    }
    teardown(&f);
    return 0;
}

static const tk_test tests[] = {
    {"refuses_inputs", test_refuses_inputs},
    {"roundtrip_all_formats", test_roundtrip_all_formats},
    {"roundtrip_incomplete", test_roundtrip_incomplete},
    {"mode_and_read_only", test_mode_and_read_only},
    {"links_and_devices", test_links_and_devices},
    {"io_failure_walk", test_io_failure_walk},
    {NULL, NULL},
};

int main(int argc, char **argv) { return tk_main(argc, argv, tests); }
