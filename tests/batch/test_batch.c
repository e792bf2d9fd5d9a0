/* hoplite batch, run as a user would (docs/batch.md): plans written into a temporary
 * folder, the `hoplite` executable started on them, exit codes, messages, results files,
 * run records and summary.json checked.
 *
 * Environment (tests/batch/meson.build): HOPLITE_EXE the executable, HOPLITE_BATCH_MODELS
 * the test netlists (tests/batch/models). Each test works in a fresh temporary folder,
 * removed when it passes and kept (its path printed) when it fails.
 */
#include <cjson/cJSON.h>
#include <hoplite/results.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <hoplite/util.h>

#include "testkit.h"

/* ------------------------------------------------------------------- harness ---- */

static const char *exe, *models;
static char dir[PATH_MAX]; /* this test's folder */

typedef struct proc {
    int code; /* exit status, or 128 + signal */
    char *out, *err;
} proc;

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        n += fread(buf + n, 1, cap - n - 1, f);
        if (n + 1 < cap)
            break;
        char *g = realloc(buf, cap * 2);
        if (!g)
            free(buf);
        buf = g;
        cap *= 2;
    }
    fclose(f);
    if (buf)
        buf[n] = '\0';
    return buf;
}

static void in_dir(const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s", dir, name);
}

static int write_file(const char *name, const char *text)
{
    char p[PATH_MAX + 64];
    in_dir(name, p, sizeof p);
    FILE *f = fopen(p, "wb");
    if (!f)
        return 0;
    int ok = fputs(text, f) >= 0;
    return fclose(f) == 0 && ok;
}

/* Write plan `name` from a template in which every "@M" stands for the models folder. */
static int write_plan(const char *name, const char *tmpl)
{
    char text[8192];
    size_t k = 0;
    for (const char *p = tmpl; *p && k + PATH_MAX < sizeof text; p++) {
        if (p[0] == '@' && p[1] == 'M') {
            k += (size_t)snprintf(text + k, sizeof text - k, "%s", models);
            p++;
        } else {
            text[k++] = *p;
        }
    }
    text[k] = '\0';
    return write_file(name, text);
}

/* Start hoplite with args (NULL-terminated) in the test folder, output to files there. */
static pid_t spawn(const char *const *args)
{
    const char *argv[32];
    size_t n = 0;
    argv[n++] = exe;
    for (size_t i = 0; args[i] && n < 31; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    fflush(stderr);
    pid_t pid = fork();
    if (pid == 0) {
        if (chdir(dir) != 0)
            _exit(126);
        int fo = open(".stdout", O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int fe = open(".stderr", O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fo < 0 || fe < 0 || dup2(fo, 1) < 0 || dup2(fe, 2) < 0)
            _exit(126);
        execv(exe, (char *const *)argv);
        _exit(127);
    }
    return pid;
}

static int finish(pid_t pid, proc *p)
{
    memset(p, 0, sizeof *p);
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR)
            return 0;
    p->code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    char o[PATH_MAX + 16], e[PATH_MAX + 16];
    in_dir(".stdout", o, sizeof o);
    in_dir(".stderr", e, sizeof e);
    p->out = slurp(o);
    p->err = slurp(e);
    return p->out && p->err;
}

static void proc_free(proc *p)
{
    free(p->out);
    free(p->err);
    memset(p, 0, sizeof *p);
}

#define RUN(p, ...)                                                                        \
    do {                                                                                   \
        const char *const args_[] = {__VA_ARGS__, NULL};                                   \
        pid_t pid_ = spawn(args_);                                                         \
        ENSURE(pid_ > 0);                                                                  \
        ENSURE(finish(pid_, &(p)));                                                        \
    } while (0)

#define ENSURE_CODE(p, want)                                                               \
    do {                                                                                   \
        if ((p).code != (want)) {                                                          \
            fprintf(stderr, "%s:%d: exit code %d, expected %d\n--- stdout:\n%s--- stderr:\n%s", \
                    __FILE__, __LINE__, (p).code, (want), (p).out, (p).err);               \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

#define ENSURE_HAS(hay, needle)                                                            \
    do {                                                                                   \
        const char *h_ = (hay), *n_ = (needle);                                            \
        if (!h_ || !strstr(h_, n_)) {                                                      \
            fprintf(stderr, "%s:%d: expected \"%s\" in:\n%s\n", __FILE__, __LINE__, n_,     \
                    h_ ? h_ : "(null)");                                                   \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

static int exists(const char *name)
{
    char p[PATH_MAX + 64];
    in_dir(name, p, sizeof p);
    struct stat st;
    return stat(p, &st) == 0;
}

/* Entries of the test folder's subfolder `sub` whose names contain `needle` (-1: no such
 * folder). */
static int entries_with(const char *sub, const char *needle)
{
    char p[PATH_MAX + 64];
    in_dir(sub, p, sizeof p);
    DIR *d = opendir(p);
    if (!d)
        return -1;
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        n += strstr(e->d_name, needle) != NULL;
    closedir(d);
    return n;
}

/* Parse a JSON file of the test folder (NULL when missing or malformed). */
static cJSON *read_json(const char *name)
{
    char p[PATH_MAX + 64];
    in_dir(name, p, sizeof p);
    char *t = slurp(p);
    cJSON *j = t ? cJSON_Parse(t) : NULL;
    free(t);
    return j;
}

static const cJSON *get(const cJSON *o, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(o, key);
}

static double num(const cJSON *o, const char *key)
{
    const cJSON *v = get(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const char *str(const cJSON *o, const char *key)
{
    const cJSON *v = get(o, key);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

/* The summary's entry of run `name`. */
static const cJSON *run_entry(const cJSON *summary, const char *name)
{
    const cJSON *runs = get(summary, "runs");
    for (const cJSON *r = runs ? runs->child : NULL; r; r = r->next)
        if (str(r, "name") && strcmp(str(r, "name"), name) == 0)
            return r;
    return NULL;
}

/* Number of files ending in ".json" in a folder of the test folder (temporaries apart). */
static int count_json(const char *sub)
{
    char p[PATH_MAX + 64];
    in_dir(sub, p, sizeof p);
    DIR *d = opendir(p);
    if (!d)
        return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        n += len > 5 && strcmp(e->d_name + len - 5, ".json") == 0 &&
             strcmp(e->d_name, "summary.json") != 0;
    }
    closedir(d);
    return n;
}

/* Identity of a file's current version: inode and modification time. */
typedef struct ident {
    ino_t ino;
    struct timespec mtime;
} ident;

static int ident_of(const char *name, ident *id)
{
    char p[PATH_MAX + 64];
    in_dir(name, p, sizeof p);
    struct stat st;
    if (stat(p, &st) != 0)
        return 0;
    id->ino = st.st_ino;
    id->mtime = st.st_mtim;
    return 1;
}

static int same_ident(const ident *a, const ident *b)
{
    return a->ino == b->ino && a->mtime.tv_sec == b->mtime.tv_sec &&
           a->mtime.tv_nsec == b->mtime.tv_nsec;
}

static void sleep_s(double s)
{
    struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&ts, NULL);
}

static int remove_one(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)ftw;
    return flag == FTW_DP ? rmdir(path) : unlink(path);
}

static void remove_tree(const char *path)
{
    nftw(path, remove_one, 16, FTW_DEPTH | FTW_PHYS);
}

/* Every test starts in a fresh temporary folder (ENSURE(fresh())) and ends with
 * `return pass();`, which removes it; a failing test leaves it for a look. */
static int fresh(void)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/hoplite-batch-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir))
        return 0;
    fprintf(stderr, "  test folder %s\n", dir);
    return 1;
}

static int pass(void)
{
    remove_tree(dir);
    return 0;
}

/* ---------------------------------------------------------------------- tests ---- */

/* The step response's 63.2 % time for 100 bar: p0 + (1 - 1/e) (ps - p0) with p0 = 1 bar,
 * ps = 100 bar (tests/batch/models/charge.xml). */
#define P63 "6358001.8 Pa"

static const char *const grid_plan =
    "{\"model\": \"@M/charge.xml\",\n"
    " \"sweeps\": [{\"name\": \"g\", \"grid\": {\"volume\": [\"0.5 L\", \"1 L\"],\n"
    "                                  \"kc\": [1e-11, 2e-11, 4e-11]}}],\n"
    " \"metrics\": [{\"name\": \"t63\", \"var\": \"gauge.out\", \"stat\": \"time_to\",\n"
    "               \"threshold\": \"" P63 "\"},\n"
    "             {\"var\": \"gauge.out\", \"stat\": \"max\"}]}\n";

static int test_grid_physics(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", grid_plan));
    RUN(p, "batch", "plan.json", "--jobs", "2");
    ENSURE_CODE(p, 0);
    ENSURE(strchr(p.err, '\r') == NULL); /* no progress line when stderr is not a tty */
    ENSURE_HAS(p.err, "6 runs: 6 passed, 0 failed");
    /* the workers' marks are gone with them, and no temporary file is left */
    ENSURE(entries_with("plan-results/.hoplite-batch", ".writing.") == 0);
    ENSURE(entries_with("plan-results/.hoplite-batch", ".tmp.") == 0);
    ENSURE(entries_with("plan-results", ".tmp.") == 0);
    cJSON *s = read_json("plan-results/summary.json");
    ENSURE(s);
    ENSURE(num(s, "total") == 6 && num(s, "passed") == 6 && num(s, "failed") == 0);
    ENSURE(cJSON_IsTrue(get(s, "complete")));
    static const double vol[2] = {0.5e-3, 1e-3}, kc[3] = {1e-11, 2e-11, 4e-11};
    static const char *const vol_text[2] = {"0.5 L", "1 L"};
    static const char *const kc_text[3] = {"1e-11", "2e-11", "4e-11"};
    double t63[2][3];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 3; j++) {
            char name[16], file[48];
            snprintf(name, sizeof name, "g-%d", 3 * i + j + 1);
            const cJSON *r = run_entry(s, name);
            ENSURE(r);
            ENSURE(strcmp(str(r, "status"), "ok") == 0);
            const cJSON *ov = get(r, "overrides");
            ENSURE(strcmp(str(ov, "volume"), vol_text[i]) == 0);
            ENSURE(strcmp(str(ov, "kc"), kc_text[j]) == 0);
            /* The results file says the run used those values. */
            snprintf(file, sizeof file, "plan-results/%s.json", name);
            cJSON *res = read_json(file);
            ENSURE(res);
            const cJSON *par = get(res, "parameters");
            ENSURE_REL(num(get(par, "chamber.V"), "value"), vol[i], 1e-12);
            ENSURE_REL(num(get(par, "orifice.Kc"), "value"), kc[j], 1e-12);
            ENSURE(cJSON_IsTrue(get(get(res, "simulation"), "complete")));
            cJSON_Delete(res);
            /* First order: p reaches 63.2 % of the step one time constant after it. */
            double tau = vol[i] / (1e9 * kc[j]);
            t63[i][j] = num(get(r, "metrics"), "t63");
            fprintf(stderr, "  %s: V = %s, Kc = %s: t63 - t_step = %.5f s, tau = %.5f s\n", name,
                    vol_text[i], kc_text[j], t63[i][j] - 0.05, tau);
            ENSURE_NEAR(t63[i][j] - 0.05, tau, 0.03 * tau + 1e-3);
            ENSURE(num(get(r, "metrics"), "max(gauge.out)") > 0.9e7);
        }
    /* A bigger volume charges slower, a bigger orifice faster. */
    for (int j = 0; j < 3; j++)
        ENSURE(t63[1][j] > t63[0][j]);
    for (int i = 0; i < 2; i++)
        ENSURE(t63[i][0] > t63[i][1] && t63[i][1] > t63[i][2]);
    cJSON_Delete(s);
    proc_free(&p);
    return pass();
}

/* Ten runs of ~0.2 s each (a 1e-7 s step), one at a time. */
static const char *const slow_plan =
    "{\"model\": \"@M/charge.xml\", \"settings\": {\"step\": 1e-7, \"samples\": 101},\n"
    " \"sweeps\": [{\"name\": \"k\", \"grid\": {\"kc\": [1e-11, 1.5e-11, 2e-11, 2.5e-11,\n"
    "   3e-11, 3.5e-11, 4e-11, 4.5e-11, 5e-11, 5.5e-11]}}]}\n";

static int test_resume_after_kill(void)
{
    ENSURE(fresh());
    ENSURE(write_plan("plan.json", slow_plan));
    const char *const args[] = {"batch", "plan.json", "-o", "out", "--jobs", "1", NULL};
    pid_t pid = spawn(args);
    ENSURE(pid > 0);
    /* Wait for three runs to be recorded, then kill the batch outright. */
    double t0 = (double)time(NULL);
    while (count_json("out/.hoplite-batch") < 3 && (double)time(NULL) - t0 < 120)
        sleep_s(0.01);
    kill(pid, SIGKILL);
    proc p;
    ENSURE(finish(pid, &p));
    ENSURE(p.code == 128 + SIGKILL);
    proc_free(&p);
    int done = count_json("out/.hoplite-batch");
    fprintf(stderr, "  killed with %d of 10 runs recorded\n", done);
    ENSURE(done >= 3);
    if (done == 10) {
        fprintf(stderr, "  the runs were too fast to kill the batch midway\n");
        return 1;
    }
    /* The batch's workers died with it: nothing more gets written. */
    sleep_s(0.5);
    ENSURE(count_json("out/.hoplite-batch") == done);
    ident before[10];
    int had[10];
    for (int k = 0; k < 10; k++) {
        char name[48];
        snprintf(name, sizeof name, "out/k-%02d.json", k + 1);
        had[k] = ident_of(name, &before[k]);
    }
    /* Again: the rest are done, the recorded ones are not touched. */
    RUN(p, "batch", "plan.json", "-o", "out", "--jobs", "2");
    ENSURE_CODE(p, 0);
    cJSON *s = read_json("out/summary.json");
    ENSURE(s);
    ENSURE(num(s, "passed") == 10 && num(s, "reused") >= done);
    int reused = (int)num(s, "reused");
    for (int k = 0; k < 10; k++) {
        char name[48], run[16];
        snprintf(run, sizeof run, "k-%02d", k + 1);
        snprintf(name, sizeof name, "out/%s.json", run);
        const cJSON *r = run_entry(s, run);
        ENSURE(r && strcmp(str(r, "status"), "ok") == 0);
        ident now;
        ENSURE(ident_of(name, &now));
        if (cJSON_IsTrue(get(r, "reused"))) {
            ENSURE(had[k] && same_ident(&before[k], &now));
        } else {
            ENSURE(!had[k] || !same_ident(&before[k], &now));
        }
    }
    /* A run whose results were written just before the kill, but not its record, is the
     * only one that may be done twice. */
    ENSURE(reused == done);
    cJSON_Delete(s);
    proc_free(&p);
    /* A third time: everything is done already. */
    for (int k = 0; k < 10; k++) {
        char name[48];
        snprintf(name, sizeof name, "out/k-%02d.json", k + 1);
        ENSURE(ident_of(name, &before[k]));
    }
    RUN(p, "batch", "plan.json", "-o", "out");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.err, "10 passed, 0 failed (10 done before)");
    for (int k = 0; k < 10; k++) {
        char name[48];
        ident now;
        snprintf(name, sizeof name, "out/k-%02d.json", k + 1);
        ENSURE(ident_of(name, &now) && same_ident(&before[k], &now));
    }
    proc_free(&p);
    return pass();
}

static int test_changed_run_redone(void)
{
    ENSURE(fresh());
    static const char *const a =
        "{\"model\": \"@M/charge.xml\", \"settings\": {\"stop\": 0.1},\n"
        " \"variants\": [{\"name\": \"one\", \"set\": {\"kc\": 1e-11}},\n"
        "              {\"name\": \"two\", \"set\": {\"kc\": 2e-11}},\n"
        "              {\"name\": \"three\", \"set\": {\"kc\": 3e-11}}]}\n";
    static const char *const b =
        "{\"model\": \"@M/charge.xml\", \"settings\": {\"stop\": 0.1},\n"
        " \"variants\": [{\"name\": \"one\", \"set\": {\"kc\": 1e-11}},\n"
        "              {\"name\": \"two\", \"set\": {\"kc\": 2.5e-11}},\n"
        "              {\"name\": \"three\", \"set\": {\"kc\": 3e-11}}]}\n";
    proc p;
    ENSURE(write_plan("plan.json", a));
    RUN(p, "batch", "plan.json");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    ident one, two;
    ENSURE(ident_of("plan-results/one.json", &one) && ident_of("plan-results/two.json", &two));
    ENSURE(write_plan("plan.json", b));
    RUN(p, "batch", "plan.json");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.err, "3 passed, 0 failed (2 done before)");
    ident one2, two2;
    ENSURE(ident_of("plan-results/one.json", &one2) && ident_of("plan-results/two.json", &two2));
    ENSURE(same_ident(&one, &one2) && !same_ident(&two, &two2));
    cJSON *r = read_json("plan-results/two.json");
    ENSURE(r);
    ENSURE_REL(num(get(get(r, "parameters"), "orifice.Kc"), "value"), 2.5e-11, 1e-12);
    cJSON_Delete(r);
    proc_free(&p);
    return pass();
}

/* Bytes of a results file changed in place (same size): its record's checksum no longer
 * matches, so the run is done again instead of being reused. */
static int test_changed_results_redone(void)
{
    ENSURE(fresh());
    static const char *const a =
        "{\"model\": \"@M/charge.xml\", \"settings\": {\"stop\": 0.1},\n"
        " \"variants\": [{\"name\": \"one\", \"set\": {\"kc\": 1e-11}},\n"
        "              {\"name\": \"two\", \"set\": {\"kc\": 2e-11}}]}\n";
    proc p;
    ENSURE(write_plan("plan.json", a));
    RUN(p, "batch", "plan.json");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    /* overwrite one byte of two.json in place: a digit of its first number */
    char two[PATH_MAX + 64];
    in_dir("plan-results/two.json", two, sizeof two);
    int fd = open(two, O_RDWR);
    ENSURE(fd >= 0);
    char buf[4096];
    ssize_t n = read(fd, buf, sizeof buf);
    ENSURE(n > 0);
    ssize_t at = -1;
    for (ssize_t k = 0; k < n && at < 0; k++)
        if (buf[k] >= '1' && buf[k] <= '8')
            at = k;
    ENSURE(at >= 0);
    char c = (char)(buf[at] + 1);
    ENSURE(pwrite(fd, &c, 1, at) == 1);
    close(fd);
    RUN(p, "batch", "plan.json");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.err, "2 passed, 0 failed (1 done before)");
    cJSON *r = read_json("plan-results/two.json");
    ENSURE(r);
    cJSON_Delete(r);
    proc_free(&p);
    /* What a power cut may leave of a record (they are not fsync'd one by one): an empty
     * file, or its first half. Neither is trusted: the run is done again. */
    static const char *const recs[2] = {"plan-results/.hoplite-batch/one.json",
                                        "plan-results/.hoplite-batch/two.json"};
    for (int k = 0; k < 2; k++) {
        char rec[PATH_MAX + 64];
        in_dir(recs[k], rec, sizeof rec);
        struct stat st;
        ENSURE(stat(rec, &st) == 0 && st.st_size > 2);
        ENSURE(truncate(rec, k == 0 ? 0 : st.st_size / 2) == 0);
        RUN(p, "batch", "plan.json");
        ENSURE_CODE(p, 0);
        ENSURE_HAS(p.err, "2 passed, 0 failed (1 done before)");
        proc_free(&p);
    }
    return pass();
}

static const char *const divide_plan =
    "{\"model\": \"@M/divide.xml\",\n"
    " \"sweeps\": [{\"name\": \"d\", \"grid\": {\"dip\": [0, 0.5, 1]}}],\n"
    " \"metrics\": [{\"var\": \"div.out\", \"stat\": \"max\"}]}\n";

static int test_diverging_run(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", divide_plan));
    RUN(p, "batch", "plan.json", "--jobs", "2");
    ENSURE_CODE(p, 1);
    ENSURE_HAS(p.err, "run 'd-3' failed");
    ENSURE_HAS(p.err, "division by zero");
    ENSURE_HAS(p.err, "3 runs: 2 passed, 1 failed");
    cJSON *s = read_json("plan-results/summary.json");
    ENSURE(s);
    ENSURE(num(s, "passed") == 2 && num(s, "failed") == 1 && cJSON_IsTrue(get(s, "complete")));
    /* 10 bar / (1 - dip) after the dip. */
    static const double want[2] = {1e6, 2e6};
    for (int k = 0; k < 2; k++) {
        char name[8];
        snprintf(name, sizeof name, "d-%d", k + 1);
        const cJSON *r = run_entry(s, name);
        ENSURE(r && strcmp(str(r, "status"), "ok") == 0 && num(r, "exit_code") == 0);
        ENSURE_REL(num(get(r, "metrics"), "max(div.out)"), want[k], 1e-12);
    }
    const cJSON *bad = run_entry(s, "d-3");
    ENSURE(bad && strcmp(str(bad, "status"), "failed") == 0 && num(bad, "exit_code") == 1);
    ENSURE_HAS(str(bad, "message"), "division by zero");
    ENSURE(cJSON_IsNull(get(get(bad, "metrics"), "max(div.out)")));
    /* What it logged up to the failure is there, marked incomplete. */
    cJSON *res = read_json("plan-results/d-3.json");
    ENSURE(res && cJSON_IsFalse(get(get(res, "simulation"), "complete")));
    cJSON_Delete(res);
    cJSON_Delete(s);
    proc_free(&p);

    /* Again: the failure is kept (same inputs, same failure), still exit 1; with
     * --redo-failed it is run again. */
    ident first, second, third;
    ENSURE(ident_of("plan-results/d-3.json", &first));
    RUN(p, "batch", "plan.json");
    ENSURE_CODE(p, 1);
    ENSURE_HAS(p.err, "(3 done before)");
    ENSURE(ident_of("plan-results/d-3.json", &second) && same_ident(&first, &second));
    proc_free(&p);
    RUN(p, "batch", "plan.json", "--redo-failed");
    ENSURE_CODE(p, 1);
    ENSURE_HAS(p.err, "(2 done before)");
    ENSURE(ident_of("plan-results/d-3.json", &third) && !same_ident(&first, &third));
    proc_free(&p);
    return pass();
}

static int test_timeout(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", "{\"model\": \"@M/charge.xml\", \"settings\": {\"step\": 1e-8},"
                                   " \"variants\": [{\"name\": \"slow\"}]}"));
    RUN(p, "batch", "plan.json", "--timeout", "0.2");
    ENSURE_CODE(p, 1);
    ENSURE_HAS(p.err, "run 'slow' failed: timed out");
    cJSON *s = read_json("plan-results/summary.json");
    ENSURE(s);
    ENSURE_HAS(str(run_entry(s, "slow"), "message"), "timed out");
    cJSON_Delete(s);
    /* Not recorded: a later batch (with more time) does it again. */
    ENSURE(!exists("plan-results/.hoplite-batch/slow.json"));
    ENSURE(!exists("plan-results/slow.json"));
    /* the killed worker's mark was removed when the batch ended */
    ENSURE(entries_with("plan-results/.hoplite-batch", ".writing.") == 0);
    proc_free(&p);
    return pass();
}

/* --plugin reaches the workers: a model of a plug-in type, swept over its parameter. */
static int test_plugin(void)
{
    ENSURE(fresh());
    const char *so = getenv("HOPLITE_PUMP_LOGIC");
    ENSURE(so && *so);
    ENSURE(write_plan("plan.json", "{\"model\": \"@M/plugin_logic.xml\",\n"
                                   " \"sweeps\": [{\"name\": \"p\", \"grid\": {\"logic.p_high\":\n"
                                   "   [\"140 bar\", \"230 bar\"]}}],\n"
                                   " \"metrics\": [{\"var\": \"logic.out\", \"stat\": \"final\"}]}\n"));
    proc p;
    RUN(p, "--plugin", so, "batch", "plan.json", "--jobs", "2");
    ENSURE_CODE(p, 0);
    cJSON *s = read_json("plan-results/summary.json");
    ENSURE(s && num(s, "passed") == 2);
    /* 150 bar starts at or above p_high = 140 bar (off), below 230 bar (on). */
    ENSURE(num(get(run_entry(s, "p-1"), "metrics"), "final(logic.out)") == 0);
    ENSURE(num(get(run_entry(s, "p-2"), "metrics"), "final(logic.out)") == 1);
    cJSON_Delete(s);
    proc_free(&p);
    /* Without the plug-in the type is unknown, before anything runs. */
    RUN(p, "batch", "plan.json", "-o", "without");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "unknown component type 'forklift.pump_logic'");
    ENSURE(!exists("without"));
    proc_free(&p);
    return pass();
}

/* A model whose one component is of the crash plug-in's type `type` (tests/plugins/bad). */
static int write_crash_model(const char *type)
{
    char text[1024];
    snprintf(text, sizeof text,
             "<model name=\"crash\" version=\"1\">\n"
             "  <simulation start=\"0\" stop=\"0.01\" step=\"1e-3\" samples=\"11\"/>\n"
             "  <component type=\"signal.constant\" name=\"src\"/>\n"
             "  <component type=\"%s\" name=\"bad\"/>\n"
             "  <connect from=\"src.out\" to=\"bad.in\"/>\n"
             "  <log var=\"src.out\"/>\n"
             "</model>\n",
             type);
    return write_file("crash.xml", text) &&
           write_plan("plan.json", "{\"model\": \"crash.xml\", \"variants\": "
                                   "[{\"name\": \"a\"}, {\"name\": \"b\"}]}");
}

/* A plug-in that crashes in init crashes the plan check too: that takes only the check's
 * worker (a warning says so), and each run then fails in its own worker, recorded. */
static int test_check_crash(void)
{
    ENSURE(fresh());
    const char *so = getenv("HOPLITE_CRASH_PLUGIN");
    ENSURE(so && *so);
    ENSURE(write_crash_model("test.segv_init"));
    proc p;
    RUN(p, "--plugin", so, "batch", "plan.json", "--jobs", "2");
    ENSURE_CODE(p, 1);
    ENSURE_HAS(p.err, "checking the runs' overrides did not finish: the worker process "
                      "exited with code 1");
    ENSURE_HAS(p.err, "SIGSEGV (invalid memory access) in plug-in");
    cJSON *s = read_json("plan-results/summary.json");
    ENSURE(s && num(s, "failed") == 2);
    cJSON_Delete(s);
    proc_free(&p);
    return pass();
}

/* A plug-in that hangs in init: --timeout bounds the plan check as it bounds each run. */
static int test_check_hang(void)
{
    ENSURE(fresh());
    const char *so = getenv("HOPLITE_CRASH_PLUGIN");
    ENSURE(so && *so);
    ENSURE(write_crash_model("test.hang_init"));
    proc p;
    double t0 = hl_clock_seconds();
    RUN(p, "--plugin", so, "batch", "plan.json", "--jobs", "2", "--timeout", "0.5");
    double took = hl_clock_seconds() - t0;
    ENSURE_CODE(p, 1);
    ENSURE_HAS(p.err, "checking the runs' overrides did not finish: timed out: stopped "
                      "after 0.5 s (--timeout)");
    ENSURE_HAS(p.err, "run 'a' failed: timed out");
    fprintf(stderr, "check_hang: the batch took %.2f s\n", took);
    ENSURE(took < 30.0);
    proc_free(&p);
    return pass();
}

/* A bad plan: exit 3, messages containing `n1` and `n2`, no output folder. */
static int expect_bad(const char *plan, const char *n1, const char *n2)
{
    proc p;
    ENSURE(write_plan("plan.json", plan));
    RUN(p, "batch", "plan.json");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, n1);
    ENSURE_HAS(p.err, n2);
    ENSURE(!exists("plan-results"));
    proc_free(&p);
    return pass();
}

static int test_bad_unknown_parameter(void)
{
    ENSURE(fresh());
    return expect_bad("{\"model\": \"@M/charge.xml\", \"variants\": [{\"name\": \"v1\","
                      " \"set\": {\"kcx\": 1e-11}}]}",
                      "plan.json: run 'v1': 'kcx': error: no parameter 'kcx' in the model",
                      "");
}

static int test_bad_unknown_component_parameter(void)
{
    ENSURE(fresh());
    return expect_bad("{\"model\": \"@M/charge.xml\", \"sweeps\": [{\"name\": \"s\","
                      " \"grid\": {\"orifice.Kx\": [1e-11, 2e-11]}}]}",
                      "plan.json: run 's-1'", "Kx");
}

static int test_bad_value(void)
{
    ENSURE(fresh());
    /* A value out of the parameter's range is bad input, found before any run. */
    return expect_bad("{\"model\": \"@M/charge.xml\", \"variants\": [{\"name\": \"ok\"},"
                      " {\"name\": \"neg\", \"set\": {\"volume\": \"-1 L\"}}]}",
                      "plan.json: run 'neg': error: the model does not check with this run's "
                      "overrides:\n",
                      "component 'chamber': 'V': error: V = -0.001 m^3 is outside its range");
}

static int test_bad_empty_sweep(void)
{
    ENSURE(fresh());
    if (expect_bad("{\"model\": \"@M/charge.xml\", \"sweeps\": [{\"grid\": {\"kc\": []}}]}",
                   "plan.json: error: sweeps[0].grid.kc: empty sweep", ""))
        return 1;
    ENSURE(fresh());
    return expect_bad("{\"model\": \"@M/charge.xml\", \"sweeps\": [{\"lhs\": {},"
                      " \"samples\": 5, \"seed\": 1}]}",
                      "sweeps[0].lhs: empty sweep", "");
}

static int test_bad_json(void)
{
    ENSURE(fresh());
    return expect_bad("{\"model\": \"@M/charge.xml\",\n \"variants\": [{\"name\": \"a\",}]}",
                      "plan.json:2: error: malformed JSON", "");
}

static int test_bad_missing_model(void)
{
    ENSURE(fresh());
    return expect_bad("{\"model\": \"nosuch.xml\", \"variants\": [{\"name\": \"a\"}]}",
                      "nosuch.xml", "error");
}

static int test_bad_metric_variable(void)
{
    ENSURE(fresh());
    return expect_bad("{\"model\": \"@M/charge.xml\", \"variants\": [{\"name\": \"a\"}],"
                      " \"metrics\": [{\"var\": \"gauge.outt\", \"stat\": \"max\"}]}",
                      "plan.json (metrics): 'gauge.outt'", "did you mean 'gauge.out'");
}

static int test_bad_threshold_unit(void)
{
    ENSURE(fresh());
    return expect_bad("{\"model\": \"@M/charge.xml\", \"variants\": [{\"name\": \"a\"}],"
                      " \"metrics\": [{\"var\": \"gauge.out\", \"stat\": \"time_to\","
                      " \"threshold\": \"5 mm\"}]}",
                      "metrics[0].threshold", "error");
}

static int test_bad_output_unwritable(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", "{\"model\": \"@M/charge.xml\", \"variants\": [{\"name\": \"a\"}]}"));
    ENSURE(write_file("afile", "not a folder\n"));
    RUN(p, "batch", "plan.json", "-o", "afile/out");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "afile/out: error: cannot use 'afile' as an output folder: it is not a "
                      "folder");
    proc_free(&p);
    return pass();
}

static int test_bad_overwrite(void)
{
    ENSURE(fresh());
    proc p;
    static const char *const plan =
        "{\"model\": \"@M/charge.xml\", \"variants\": [{\"name\": \"a\"}, {\"name\": \"plan\"}]}";
    ENSURE(write_plan("plan.json", plan));
    RUN(p, "batch", "plan.json", "-o", ".");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "the results of run 'plan' would overwrite the plan or the model");
    ENSURE(!exists("a.json"));
    char path[PATH_MAX + 64];
    in_dir("plan.json", path, sizeof path);
    char *text = slurp(path);
    ENSURE(text && strstr(text, "\"variants\""));
    free(text);
    proc_free(&p);
    return pass();
}

static int test_locked_output(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", "{\"model\": \"@M/charge.xml\", \"variants\": [{\"name\": \"a\"}]}"));
    char lock[PATH_MAX + 64];
    ENSURE(mkdir((in_dir("out", lock, sizeof lock), lock), 0777) == 0);
    in_dir("out/.hoplite-batch", lock, sizeof lock);
    ENSURE(mkdir(lock, 0777) == 0);
    in_dir("out/.hoplite-batch/lock", lock, sizeof lock);
    int fd = open(lock, O_RDWR | O_CREAT, 0666);
    ENSURE(fd >= 0 && flock(fd, LOCK_EX) == 0);
    RUN(p, "batch", "plan.json", "-o", "out");
    close(fd);
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "another 'hoplite batch' is writing to this output folder");
    ENSURE(!exists("out/a.json"));
    proc_free(&p);
    return pass();
}

static int test_list(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", "{\"model\": \"@M/charge.xml\", \"sweeps\": [{\"name\": \"u\","
                                   " \"random\": {\"kc\": {\"min\": 1e-11, \"max\": 2e-11}},"
                                   " \"samples\": 12, \"seed\": 5}]}"));
    RUN(p, "batch", "plan.json", "--list");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.out, "u-01\tto-do\tkc=");
    ENSURE_HAS(p.out, "u-12\tto-do\tkc=");
    ENSURE(!exists("plan-results"));
    char *first = strdup(p.out);
    proc_free(&p);
    /* The same plan and seed: the same runs, byte for byte. */
    RUN(p, "batch", "plan.json", "--list");
    ENSURE(first && strcmp(first, p.out) == 0);
    free(first);
    proc_free(&p);
    return pass();
}

static int test_usage(void)
{
    ENSURE(fresh());
    proc p;
    RUN(p, "batch");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "missing PLAN");
    proc_free(&p);
    RUN(p, "batch", "plan.json", "--jobs", "0");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "--jobs '0'");
    proc_free(&p);
    RUN(p, "batch", "--help");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.out, "Usage: hoplite batch PLAN.json");
    ENSURE_HAS(p.out, "--plugin PATH");
    proc_free(&p);
    RUN(p, "batch", "nosuch-plan.json");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "nosuch-plan.json: error: cannot read the plan");
    proc_free(&p);
    return pass();
}



/* summary.csv: a row per run, the overrides with their unit in the header, the metrics
 * with theirs, the numbers as summary.json has them. */
static int test_summary_csv(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", grid_plan));
    RUN(p, "batch", "plan.json");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    char path[PATH_MAX + 64];
    in_dir("plan-results/summary.csv", path, sizeof path);
    char *csv = slurp(path);
    ENSURE(csv);
    ENSURE_HAS(csv, "name,group,status,exit_code,volume [L],kc,t63 [s],max(gauge.out) [Pa],"
                    "wall_s [s],message\n");
    cJSON *s = read_json("plan-results/summary.json");
    ENSURE(s);
    /* g-5: volume 1 L, kc 2e-11; its t63 exactly as summary.json writes it */
    char t63[40], want[160];
    hl_json_number(num(get(run_entry(s, "g-5"), "metrics"), "t63"), t63, sizeof t63);
    snprintf(want, sizeof want, "\ng-5,g,ok,0,1,2e-11,%s,", t63);
    ENSURE_HAS(csv, want);
    int lines = 0;
    for (const char *c = csv; *c; c++)
        lines += *c == '\n';
    ENSURE(lines == 7); /* the header and 6 runs */
    cJSON_Delete(s);
    free(csv);
    return pass();
}


/* Morris on the step response with a model parameter nothing uses: its mu* is 0 (every
 * move of it leaves the runs identical), the volume's and the orifice's are not. */
static int test_morris_report(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json",
                      "{\"model\": \"@M/charge_unused.xml\", \"settings\": {\"stop\": 0.3,"
                      " \"samples\": 301},\n"
                      " \"sweeps\": [{\"name\": \"m\", \"morris\": {\n"
                      "   \"kc\": {\"min\": 1e-11, \"max\": 4e-11},\n"
                      "   \"volume\": {\"min\": 0.5, \"max\": 2, \"unit\": \"L\"},\n"
                      "   \"unused\": {\"min\": 0, \"max\": 100}}, \"samples\": 4, \"seed\": 8}],\n"
                      " \"metrics\": [{\"name\": \"t63\", \"var\": \"gauge.out\", \"stat\":"
                      " \"time_to\", \"threshold\": \"" P63 "\"}]}\n"));
    RUN(p, "batch", "plan.json", "--jobs", "2");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.err, "16 runs: 16 passed");
    ENSURE_HAS(p.err, "sensitivity indices in plan-results/sensitivity.txt");
    proc_free(&p);
    cJSON *s = read_json("plan-results/sensitivity.json");
    ENSURE(s);
    const cJSON *sw = cJSON_GetArrayItem(get(s, "sweeps"), 0);
    ENSURE(sw && strcmp(str(sw, "method"), "morris") == 0 && num(sw, "runs") == 16);
    const cJSON *t63 = get(get(sw, "metrics"), "t63");
    const cJSON *mus = get(t63, "mu_star");
    fprintf(stderr, "  mu*: kc %g s, volume %g s, unused %g s\n", num(mus, "kc"),
            num(mus, "volume"), num(mus, "unused"));
    ENSURE(num(mus, "unused") == 0.0);
    ENSURE(num(mus, "kc") > 0.01 && num(mus, "volume") > 0.01);
    /* a bigger orifice charges faster, a bigger volume slower */
    ENSURE(num(get(t63, "mu"), "kc") < 0 && num(get(t63, "mu"), "volume") > 0);
    ENSURE(exists("plan-results/sensitivity.txt"));
    cJSON_Delete(s);
    return pass();
}


static int count_of(const char *hay, const char *needle)
{
    int n = 0;
    for (const char *c = hay; (c = strstr(c, needle)) != NULL; c++)
        n++;
    return n;
}

/* hoplite plot of a batch: the metric against a swept parameter, a line per value of a
 * second one, named by its value as the plan wrote it; or a dot per run. */
static int test_plot_sweep(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", grid_plan));
    RUN(p, "batch", "plan.json");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    RUN(p, "plot", "plan-results/summary.json", "--metric", "t63", "--x", "kc", "--by",
        "volume", "-o", "by.svg");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    char path[PATH_MAX + 64];
    in_dir("by.svg", path, sizeof path);
    char *svg = slurp(path);
    ENSURE(svg);
    ENSURE_HAS(svg, "volume = 0.5 L");
    ENSURE_HAS(svg, "volume = 1 L");
    ENSURE_HAS(svg, "t63 [s]");
    ENSURE(count_of(svg, "class=\"trace\"") == 2);
    free(svg);
    RUN(p, "plot", "plan-results/summary.json", "--metric", "t63", "-o", "dots.svg");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    in_dir("dots.svg", path, sizeof path);
    svg = slurp(path);
    ENSURE(svg);
    ENSURE(count_of(svg, "class=\"point\"") == 6); /* a dot per run, x: volume (the first) */
    ENSURE_HAS(svg, "volume [L]");
    free(svg);
    RUN(p, "plot", "plan-results/summary.json", "--metric", "t64", "-o", "x.svg");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "no metric 't64' in the summary");
    ENSURE(!exists("x.svg"));
    proc_free(&p);
    return pass();
}

/* The points (x, y pairs, canvas px) of the k-th <path class="trace"> of an SVG (k from 0),
 * at most max; *dashed: it has a dash pattern. Returns how many, -1 when there is no k-th. */
static int svg_trace(const char *svg, int k, double *pts, int max, int *dashed)
{
    const char *c = svg;
    for (int i = 0; i <= k; i++) {
        c = strstr(c, "<path class=\"trace\"");
        if (!c)
            return -1;
        c++;
    }
    const char *end = strchr(c, '>');
    const char *dd = strstr(c, " d=\"");
    if (!end || !dd || dd > end)
        return -1;
    const char *da = strstr(c, "stroke-dasharray");
    *dashed = da && da < end;
    int n = 0;
    for (const char *q = dd + 4; *q && *q != '"' && n < max;) {
        if (*q == 'M' || *q == 'L' || *q == ' ') {
            q++;
            continue;
        }
        char *e1, *e2;
        double x = strtod(q, &e1), y = strtod(e1, &e2);
        if (e1 == q || e2 == e1)
            return -1;
        pts[2 * n] = x;
        pts[2 * n + 1] = y;
        n++;
        q = e2;
    }
    return n;
}

/* A carpet plot of the 3 (kc) x 2 (volume) grid: a solid line per kc through its two runs,
 * a dashed line per volume through its three, crossing at the runs (the same canvas
 * point); each volume line is the kc lines' points shifted by one offset; and the heights
 * follow t63 = t_step + tau, tau = V / (beta Kc) (docs/batch.md's example): ratios of pixel
 * differences equal ratios of tau differences, beta cancelling. */
static int test_plot_carpet(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", grid_plan));
    RUN(p, "batch", "plan.json");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    RUN(p, "plot", "plan-results/summary.json", "--metric", "t63", "--carpet", "kc,volume",
        "-o", "carpet.svg");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    char path[PATH_MAX + 64];
    in_dir("carpet.svg", path, sizeof path);
    char *svg = slurp(path);
    ENSURE(svg);
    ENSURE_HAS(svg, "kc = 1e-11");
    ENSURE_HAS(svg, "kc = 4e-11");
    ENSURE_HAS(svg, "volume = 0.5 L");
    ENSURE_HAS(svg, "volume = 1 L");
    ENSURE_HAS(svg, "t63 [s]");
    ENSURE(count_of(svg, "class=\"trace\"") == 5);
    const double kc[3] = {1e-11, 2e-11, 4e-11}, vol[2] = {0.5, 1.0};
    double node[3][2][2]; /* [kc][volume][x, y] from the kc lines */
    for (int i = 0; i < 3; i++) {
        double pts[8];
        int dashed;
        ENSURE(svg_trace(svg, i, pts, 4, &dashed) == 2 && !dashed);
        for (int j = 0; j < 2; j++) {
            node[i][j][0] = pts[2 * j];
            node[i][j][1] = pts[2 * j + 1];
        }
    }
    for (int j = 0; j < 2; j++) {
        double pts[8];
        int dashed;
        ENSURE(svg_trace(svg, 3 + j, pts, 4, &dashed) == 3 && dashed);
        for (int i = 0; i < 3; i++) /* the lines cross at the runs */
            ENSURE(fabs(pts[2 * i] - node[i][j][0]) < 0.02 &&
                   fabs(pts[2 * i + 1] - node[i][j][1]) < 0.02);
    }
    /* x: kc's offset u(kc) + volume's u(V), each 0 to 1 over its values */
    double shift = node[0][1][0] - node[0][0][0], unit = shift; /* u(1 L) = 1 */
    ENSURE(shift > 50);
    for (int i = 0; i < 3; i++) {
        ENSURE(fabs(node[i][1][0] - node[i][0][0] - shift) < 0.02);
        double u = (kc[i] - kc[0]) / (kc[2] - kc[0]);
        ENSURE(fabs(node[i][0][0] - node[0][0][0] - u * unit) < 0.05);
    }
    /* y: t63 against tau (y grows downwards; an affine map, so ratios of differences) */
    double tau00 = vol[0] / kc[0], dy_ref = node[0][1][1] - node[0][0][1];
    double dtau_ref = vol[1] / kc[0] - tau00;
    ENSURE(dy_ref < -50); /* a bigger volume charges slower: higher on the page */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 2; j++) {
            double want = (vol[j] / kc[i] - tau00) / dtau_ref;
            double got = (node[i][j][1] - node[0][0][1]) / dy_ref;
            ENSURE(fabs(got - want) < 0.01);
        }
    free(svg);
    /* two values at least of each, a grid: kc and a parameter no run sets */
    RUN(p, "plot", "plan-results/summary.json", "--metric", "t63", "--carpet", "kc,bulk", "-o",
        "x.svg");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "no grid of 'kc' and 'bulk'");
    ENSURE(!exists("x.svg"));
    proc_free(&p);
    RUN(p, "plot", "plan-results/summary.json", "--metric", "t63", "--carpet", "kc", "-o",
        "x.svg");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "--carpet wants two parameters");
    proc_free(&p);
    return pass();
}

/* ------------------------------------------------------------------ shards ---- */

/* 13 runs: shards of 4 take 4, 3, 3, 3. */
static const char *const shard_plan =
    "{\"model\": \"@M/charge.xml\", \"settings\": {\"stop\": 0.1, \"samples\": 101},\n"
    " \"variants\": [{\"name\": \"base\"}],\n"
    " \"sweeps\": [{\"name\": \"u\", \"random\": {\"kc\": {\"min\": 1e-11, \"max\": 4e-11},\n"
    "   \"volume\": {\"min\": 0.5, \"max\": 2, \"unit\": \"L\"}}, \"samples\": 12, \"seed\": 3}],\n"
    " \"metrics\": [{\"name\": \"t63\", \"var\": \"gauge.out\", \"stat\": \"time_to\",\n"
    "               \"threshold\": \"" P63 "\"}, {\"var\": \"gauge.out\", \"stat\": \"max\"}]}\n";

/* A summary without what differs between two batches of the same runs: the wall times,
 * the number of jobs and the output folder's name. */
static cJSON *comparable_summary(const char *name)
{
    cJSON *s = read_json(name);
    if (!s)
        return NULL;
    cJSON_DeleteItemFromObjectCaseSensitive(s, "wall_s");
    cJSON_DeleteItemFromObjectCaseSensitive(s, "jobs");
    cJSON_DeleteItemFromObjectCaseSensitive(s, "output");
    cJSON *runs = cJSON_GetObjectItemCaseSensitive(s, "runs");
    cJSON *r;
    cJSON_ArrayForEach(r, runs)
        cJSON_DeleteItemFromObjectCaseSensitive(r, "wall_s");
    return s;
}

/* Start hoplite with args in the test folder, its messages to file `err` there. */
static pid_t spawn_to(const char *const *args, const char *err)
{
    const char *argv[32];
    size_t n = 0;
    argv[n++] = exe;
    for (size_t i = 0; args[i] && n < 31; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    fflush(stderr);
    pid_t pid = fork();
    if (pid == 0) {
        int fe = chdir(dir) == 0 ? open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644) : -1;
        if (fe < 0 || dup2(fe, 1) < 0 || dup2(fe, 2) < 0)
            _exit(126);
        execv(exe, (char *const *)argv);
        _exit(127);
    }
    return pid;
}

static int test_shards_merge(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", shard_plan));
    RUN(p, "batch", "plan.json", "-o", "whole", "--jobs", "2");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    /* The four shards at once on one folder. */
    pid_t pids[4];
    for (int k = 0; k < 4; k++) {
        char shard[16], err[32];
        snprintf(shard, sizeof shard, "%d/4", k + 1);
        snprintf(err, sizeof err, "shard%d.txt", k + 1);
        const char *const args[] = {"batch", "plan.json", "-o", "out", "--shard", shard,
                                    "--jobs", "1", NULL};
        ENSURE((pids[k] = spawn_to(args, err)) > 0);
    }
    for (int k = 0; k < 4; k++) {
        int st = 0;
        ENSURE(waitpid(pids[k], &st, 0) == pids[k]);
        ENSURE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    }
    /* Each shard's summary holds its share, in plan order: run i in shard i % 4 + 1. */
    for (int k = 0; k < 4; k++) {
        char name[64];
        snprintf(name, sizeof name, "out/summary-%d-of-4.json", k + 1);
        cJSON *s = read_json(name);
        ENSURE(s);
        int want = k == 0 ? 4 : 3;
        ENSURE(num(s, "total") == want && num(s, "passed") == want);
        const cJSON *first = cJSON_GetArrayItem(get(s, "runs"), 0);
        const char *want_first[4] = {"base", "u-01", "u-02", "u-03"};
        ENSURE(first && strcmp(str(first, "name"), want_first[k]) == 0);
        cJSON_Delete(s);
    }
    ENSURE(!exists("out/summary.json"));
    RUN(p, "batch", "--merge", "out");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.err, "4 shards merged into out/summary.json");
    proc_free(&p);
    cJSON *a = comparable_summary("whole/summary.json"), *b = comparable_summary("out/summary.json");
    ENSURE(a && b);
    ENSURE(num(b, "total") == 13 && cJSON_IsTrue(get(b, "complete")));
    ENSURE(cJSON_Compare(a, b, 1));
    cJSON_Delete(a);
    cJSON_Delete(b);
    ENSURE(exists("out/summary.csv") && !exists("out/summary-1-of-4.csv"));
    /* A shard again: all its runs are done already. */
    RUN(p, "batch", "plan.json", "-o", "out", "--shard", "2/4");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.err, "3 runs: 3 passed, 0 failed (3 done before)");
    proc_free(&p);
    return pass();
}

static int test_merge_errors(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", shard_plan));
    RUN(p, "batch", "plan.json", "-o", "out", "--shard", "1/3");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    RUN(p, "batch", "plan.json", "-o", "out", "--shard", "3/3");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    RUN(p, "batch", "--merge", "out");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "shard 2 of 3 has no summary (summary-2-of-3.json)");
    ENSURE(!exists("out/summary.json"));
    proc_free(&p);
    RUN(p, "batch", "plan.json", "-o", "out", "--shard", "2/4");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    RUN(p, "batch", "--merge", "out");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "shard summaries of");
    proc_free(&p);
    RUN(p, "batch", "--merge", "nosuch");
    ENSURE_CODE(p, 3);
    proc_free(&p);
    RUN(p, "batch", "plan.json", "--shard", "5/4");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "--shard '5/4'");
    proc_free(&p);
    RUN(p, "batch", "plan.json", "--merge", "out");
    ENSURE_CODE(p, 2);
    proc_free(&p);
    return pass();
}

/* --slurm's script, run as Slurm would run its array tasks (SLURM_ARRAY_TASK_ID 1..N). */
static int test_slurm_script(void)
{
    ENSURE(fresh());
    proc p;
    ENSURE(write_plan("plan.json", shard_plan));
    /* the script names the plan by its absolute path, and so does its summary */
    char plan[PATH_MAX + 64];
    in_dir("plan.json", plan, sizeof plan);
    RUN(p, "batch", plan, "-o", "whole");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    RUN(p, "batch", "plan.json", "-o", "out", "--slurm", "--shards", "3", "--jobs", "2");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.out, "#!/bin/sh\n");
    ENSURE_HAS(p.out, "#SBATCH --array=1-3\n");
    ENSURE_HAS(p.out, "#SBATCH --cpus-per-task=2\n");
    ENSURE_HAS(p.out, "--shard \"$SLURM_ARRAY_TASK_ID/3\"");
    ENSURE(!exists("out"));
    ENSURE(write_file("job.sh", p.out));
    proc_free(&p);
    for (int k = 1; k <= 3; k++) {
        char cmd[PATH_MAX + 128];
        snprintf(cmd, sizeof cmd, "cd '%s' && SLURM_ARRAY_TASK_ID=%d sh job.sh 2>/dev/null", dir,
                 k);
        ENSURE(system(cmd) == 0);
    }
    RUN(p, "batch", "--merge", "out");
    ENSURE_CODE(p, 0);
    proc_free(&p);
    cJSON *a = comparable_summary("whole/summary.json"), *b = comparable_summary("out/summary.json");
    ENSURE(a && b && cJSON_Compare(a, b, 1));
    cJSON_Delete(a);
    cJSON_Delete(b);
    return pass();
}

static const tk_test tests[] = {
    {"grid_physics", test_grid_physics},
    {"resume_after_kill", test_resume_after_kill},
    {"changed_run_redone", test_changed_run_redone},
    {"diverging_run", test_diverging_run},
    {"timeout", test_timeout},
    {"plugin", test_plugin},
    {"check_crash", test_check_crash},
    {"changed_results_redone", test_changed_results_redone},
    {"check_hang", test_check_hang},
    {"bad_unknown_parameter", test_bad_unknown_parameter},
    {"bad_unknown_component_parameter", test_bad_unknown_component_parameter},
    {"bad_value", test_bad_value},
    {"bad_empty_sweep", test_bad_empty_sweep},
    {"bad_json", test_bad_json},
    {"bad_missing_model", test_bad_missing_model},
    {"bad_metric_variable", test_bad_metric_variable},
    {"bad_threshold_unit", test_bad_threshold_unit},
    {"bad_output_unwritable", test_bad_output_unwritable},
    {"bad_overwrite", test_bad_overwrite},
    {"locked_output", test_locked_output},
    {"list", test_list},
    {"usage", test_usage},
    {"summary_csv", test_summary_csv},
    {"morris_report", test_morris_report},
    {"plot_sweep", test_plot_sweep},
    {"plot_carpet", test_plot_carpet},
    {"shards_merge", test_shards_merge},
    {"merge_errors", test_merge_errors},
    {"slurm_script", test_slurm_script},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    exe = getenv("HOPLITE_EXE");
    models = getenv("HOPLITE_BATCH_MODELS");
    if (!exe || !models) {
        fprintf(stderr, "set HOPLITE_EXE and HOPLITE_BATCH_MODELS\n");
        return 2;
    }
    return tk_main(argc, argv, tests);
}
