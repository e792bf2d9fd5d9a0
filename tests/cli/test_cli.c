/* hoplite CLI tests: run the `hoplite` executable as a user would and check exit codes,
 * standard output and error, and the files it writes (docs/cli.md).
 *
 * Environment (set by tests/cli/meson.build): HOPLITE_EXE is the executable,
 * HOPLITE_CLI_MODELS the folder of test netlists (tests/cli/models). Each test works in a
 * fresh temporary folder, removed when the test passes and kept (its path printed) when it
 * fails.
 */
#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <hoplite/library.h>
#include "testkit.h"

/* ------------------------------------------------------------------ harness ---- */

typedef struct cli {
    const char *exe;
    const char *models;
    char dir[PATH_MAX]; /* this test's temporary folder */
} cli;

typedef struct proc {
    int code;  /* exit status, or 128 + signal */
    char *out; /* standard output */
    char *err; /* standard error */
} proc;

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (n + 1 < cap)
            break;
        char *grown = realloc(buf, cap * 2);
        if (!grown) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = grown;
        cap *= 2;
    }
    fclose(f);
    if (buf)
        buf[n] = '\0';
    if (len)
        *len = n;
    return buf;
}

static void path_in(const cli *c, const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s", c->dir, name);
}

static void model_path(const cli *c, const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s", c->models, name);
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static int write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    int ok = fputs(text, f) >= 0;
    return fclose(f) == 0 && ok;
}

static void proc_free(proc *p)
{
    free(p->out);
    free(p->err);
    p->out = p->err = NULL;
}

/* Run hoplite with args (NULL-terminated, without argv[0]) in the test folder's parent
 * working directory; capture stdout and stderr through files in the test folder. */
static int run_cli(const cli *c, proc *p, const char *const *args)
{
    char outp[PATH_MAX + 16], errp[PATH_MAX + 16];
    path_in(c, ".stdout", outp, sizeof outp);
    path_in(c, ".stderr", errp, sizeof errp);
    const char *argv[64];
    size_t n = 0;
    argv[n++] = c->exe;
    for (size_t i = 0; args[i] && n < 63; i++)
        argv[n++] = args[i];
    argv[n] = NULL;

    memset(p, 0, sizeof *p);
    pid_t pid = fork();
    if (pid < 0)
        return 0;
    if (pid == 0) {
        int fo = open(outp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int fe = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fo < 0 || fe < 0 || dup2(fo, 1) < 0 || dup2(fe, 2) < 0)
            _exit(126);
        close(fo);
        close(fe);
        execv(c->exe, (char *const *)argv);
        _exit(127);
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR)
            return 0;
    p->code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    p->out = slurp(outp, NULL);
    p->err = slurp(errp, NULL);
    unlink(outp);
    unlink(errp);
    if (!p->out || !p->err) {
        proc_free(p);
        return 0;
    }
    return 1;
}

static void show(const proc *p)
{
    fprintf(stderr, "--- exit %d\n--- stdout:\n%s--- stderr:\n%s---\n", p->code,
            p->out ? p->out : "", p->err ? p->err : "");
}

/* Run hoplite with the given arguments into proc `p`. */
#define RUN(p, ...)                                                                        \
    do {                                                                                   \
        const char *const run_args_[] = {__VA_ARGS__, NULL};                               \
        ENSURE(run_cli(c, &(p), run_args_));                                               \
    } while (0)

#define ENSURE_CODE(p, expected)                                                           \
    do {                                                                                   \
        if ((p).code != (expected)) {                                                      \
            fprintf(stderr, "%s:%d: exit code %d, expected %d\n", __FILE__, __LINE__,      \
                    (p).code, (expected));                                                 \
            show(&(p));                                                                    \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

#define ENSURE_HAS(hay, needle)                                                            \
    do {                                                                                   \
        const char *h_ = (hay), *n_ = (needle);                                            \
        if (!h_ || !strstr(h_, n_)) {                                                      \
            fprintf(stderr, "%s:%d: expected to find \"%s\" in:\n%s\n", __FILE__,          \
                    __LINE__, n_, h_ ? h_ : "(null)");                                     \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

#define ENSURE_LACKS(hay, needle)                                                          \
    do {                                                                                   \
        const char *h_ = (hay), *n_ = (needle);                                            \
        if (h_ && strstr(h_, n_)) {                                                        \
            fprintf(stderr, "%s:%d: did not expect \"%s\" in:\n%s\n", __FILE__, __LINE__,  \
                    n_, h_);                                                               \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

static void remove_tree(const char *dir)
{
    DIR *d = opendir(dir);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            char p[PATH_MAX + 256];
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            struct stat st;
            if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
                remove_tree(p);
            else
                unlink(p);
        }
        closedir(d);
    }
    rmdir(dir);
}

/* Set up the environment and a temporary folder, run body, clean up. */
static int with_cli(int (*body)(cli *c))
{
    cli c;
    memset(&c, 0, sizeof c);
    c.exe = getenv("HOPLITE_EXE");
    c.models = getenv("HOPLITE_CLI_MODELS");
    if (!c.exe || !c.models) {
        fprintf(stderr, "HOPLITE_EXE and HOPLITE_CLI_MODELS must be set\n");
        return 1;
    }
    const char *tmp = getenv("TMPDIR");
    snprintf(c.dir, sizeof c.dir, "%s/hoplite-cli-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(c.dir)) {
        fprintf(stderr, "mkdtemp(%s): %s\n", c.dir, strerror(errno));
        return 1;
    }
    int r = body(&c);
    if (r == 0)
        remove_tree(c.dir);
    else
        fprintf(stderr, "test folder kept: %s\n", c.dir);
    return r;
}

#define CLI_TEST(name)                                                                     \
    static int body_##name(cli *c);                                                        \
    static int test_##name(void) { return with_cli(body_##name); }                         \
    static int body_##name(cli *c)

/* Names of the files in the test folder other than `keep` (a NULL-terminated list);
 * returns how many there are and prints them. */
static int stray_files(const cli *c, const char *const *keep)
{
    DIR *d = opendir(c->dir);
    int n = 0;
    if (!d)
        return -1;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        int kept = 0;
        for (size_t i = 0; keep && keep[i]; i++)
            kept |= strcmp(keep[i], e->d_name) == 0;
        if (!kept) {
            fprintf(stderr, "stray file in the test folder: %s\n", e->d_name);
            n++;
        }
    }
    closedir(d);
    return n;
}

/* --------------------------------------------------------------- JSON helpers ---- */

static cJSON *load_json(const char *path)
{
    char *text = slurp(path, NULL);
    if (!text) {
        fprintf(stderr, "cannot read %s\n", path);
        return NULL;
    }
    cJSON *j = cJSON_Parse(text);
    if (!j)
        fprintf(stderr, "%s does not parse as JSON near: %.60s\n", path,
                cJSON_GetErrorPtr() ? cJSON_GetErrorPtr() : "?");
    free(text);
    return j;
}

static cJSON *jget(const cJSON *o, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(o, key);
}

static double jnum(const cJSON *o, const char *key)
{
    const cJSON *v = jget(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Value of variable `name` at the last sample, NaN when missing. */
static double final_of(const cJSON *doc, const char *name)
{
    const cJSON *v = jget(jget(jget(doc, "variables"), name), "values");
    int n = cJSON_GetArraySize(v);
    if (!cJSON_IsArray(v) || n == 0)
        return NAN;
    const cJSON *last = cJSON_GetArrayItem(v, n - 1);
    return cJSON_IsNumber(last) ? last->valuedouble : NAN;
}

/* Remove the number after `"key":` (all occurrences), for comparisons that ignore it. */
static void strip_number(char *s, const char *key)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    size_t lp = strlen(pat);
    char *p = s;
    while ((p = strstr(p, pat)) != NULL) {
        char *v = p + lp, *e = v;
        while (*e && *e != ',' && *e != '}')
            e++;
        memmove(v, e, strlen(e) + 1);
        p = v;
    }
}

/* Run flow_volume.xml (or `model`) with extra args, JSON into `json`; exit code 0. */
static int run_json(cli *c, const char *model, const char *json, const char *const *extra)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64];
    model_path(c, model, mp, sizeof mp);
    path_in(c, json, jp, sizeof jp);
    const char *args[48] = {"run", mp, "-o", jp};
    size_t n = 4;
    for (size_t i = 0; extra && extra[i] && n < 47; i++)
        args[n++] = extra[i];
    args[n] = NULL;
    proc p;
    ENSURE(run_cli(c, &p, args));
    ENSURE_CODE(p, 0);
    proc_free(&p);
    return 0;
}

static cJSON *load_in(const cli *c, const char *name)
{
    char jp[PATH_MAX + 64];
    path_in(c, name, jp, sizeof jp);
    return load_json(jp);
}

/* ---------------------------------------------------------------- help, usage ---- */

CLI_TEST(help_main)
{
    proc p;
    RUN(p, "--help");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.out, "Usage: hoplite");
    ENSURE_HAS(p.out, "run");
    ENSURE_HAS(p.out, "check");
    ENSURE_HAS(p.out, "components");
    ENSURE_HAS(p.out, "Exit codes");
    char *main_help = p.out;
    p.out = NULL;
    proc_free(&p);
    RUN(p, "help");
    ENSURE_CODE(p, 0);
    ENSURE(strcmp(p.out, main_help) == 0);
    free(main_help);
    proc_free(&p);
    RUN(p, "--version");
    ENSURE_CODE(p, 0);
    char want[64];
    snprintf(want, sizeof want, "hoplite %s\n", hl_version());
    ENSURE(strcmp(p.out, want) == 0);
    proc_free(&p);
    return 0;
}

/* `hoplite CMD --help` and `hoplite help CMD`: exit 0, the same text, which names every
 * option in `opts` and the exit codes. */
static int check_help(cli *c, const char *cmd, const char *const *opts)
{
    proc p, q;
    RUN(p, cmd, "--help");
    ENSURE_CODE(p, 0);
    char usage[64];
    snprintf(usage, sizeof usage, "Usage: hoplite %s", cmd);
    ENSURE_HAS(p.out, usage);
    ENSURE_HAS(p.out, "Exit codes");
    ENSURE_HAS(p.out, "  2  wrong usage");
    ENSURE_HAS(p.out, "  3  unreadable or invalid input");
    for (size_t i = 0; opts[i]; i++)
        ENSURE_HAS(p.out, opts[i]);
    RUN(q, "help", cmd);
    ENSURE_CODE(q, 0);
    ENSURE(strcmp(p.out, q.out) == 0);
    proc_free(&q);
    RUN(q, cmd, "-h");
    ENSURE_CODE(q, 0);
    ENSURE(strcmp(p.out, q.out) == 0);
    proc_free(&q);
    proc_free(&p);
    return 0;
}

CLI_TEST(help_run)
{
    static const char *const opts[] = {" -o FILE",    "--csv FILE", "--set NAME=VALUE",
                                       "--stop T",    "--step DT",  "--samples N",
                                       "--log VAR",   "--threads N", "--exact-threads",
                                       "--help",      NULL};
    return check_help(c, "run", opts);
}

CLI_TEST(help_check)
{
    static const char *const opts[] = {"MODEL", "--help", NULL};
    return check_help(c, "check", opts);
}

CLI_TEST(help_components)
{
    static const char *const opts[] = {"[TYPE]", "--json", "--help", NULL};
    return check_help(c, "components", opts);
}

CLI_TEST(usage_unknown_command)
{
    proc p;
    RUN(p, "frobnicate");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "'frobnicate'");
    proc_free(&p);
    RUN(p, "help", "frobnicate");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "'frobnicate'");
    proc_free(&p);
    /* No command at all: the usage goes to stderr. */
    const char *const none[] = {NULL};
    ENSURE(run_cli(c, &p, none));
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "Usage: hoplite");
    ENSURE(p.out[0] == '\0');
    proc_free(&p);
    return 0;
}

CLI_TEST(usage_unknown_option)
{
    char mp[PATH_MAX];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    proc p;
    RUN(p, "--frobnicate");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "'--frobnicate'");
    proc_free(&p);
    RUN(p, "run", mp, "--frobnicate");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "'--frobnicate'");
    proc_free(&p);
    RUN(p, "check", "--frobnicate", mp);
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "'--frobnicate'");
    proc_free(&p);
    RUN(p, "components", "--frobnicate");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "'--frobnicate'");
    proc_free(&p);
    /* A second MODEL is not an option but still wrong usage. */
    RUN(p, "run", mp, mp);
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "unexpected argument");
    proc_free(&p);
    return 0;
}

CLI_TEST(usage_missing_argument)
{
    char mp[PATH_MAX];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    proc p;
    RUN(p, "run");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "missing MODEL");
    proc_free(&p);
    RUN(p, "check");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "missing MODEL");
    proc_free(&p);
    static const char *const opts[] = {"-o",    "--csv",     "--set",  "--log",
                                       "--stop", "--step", "--samples", "--threads"};
    for (size_t i = 0; i < sizeof opts / sizeof opts[0]; i++) {
        RUN(p, "run", mp, opts[i]);
        ENSURE_CODE(p, 2);
        ENSURE_HAS(p.err, opts[i]);
        ENSURE_HAS(p.err, "needs a value");
        proc_free(&p);
    }
    return 0;
}

CLI_TEST(usage_bad_number)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    path_in(c, "out.json", jp, sizeof jp);
    static const char *const bad[][2] = {
        {"--stop", "abc"},      {"--stop", "1 bar"},     {"--stop", "1e999"},
        {"--stop", "nan"},      {"--step", "0"},      {"--step", "-1e-3"},
        {"--step", ""},         {"--samples", "1.5"}, {"--samples", "0"},
        {"--samples", "-3"},    {"--threads", "-1"},  {"--threads", "two"},
        {"--threads", "99999"}, {"--stop", " 1"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        proc p;
        RUN(p, "run", mp, "-o", jp, bad[i][0], bad[i][1]);
        ENSURE_CODE(p, 2);
        /* The message names the option and quotes the value. */
        ENSURE_HAS(p.err, bad[i][0]);
        char quoted[64];
        snprintf(quoted, sizeof quoted, "'%s'", bad[i][1]);
        ENSURE_HAS(p.err, quoted);
        ENSURE(!file_exists(jp));
        proc_free(&p);
    }
    /* The --name=value form is parsed the same way. */
    proc p;
    RUN(p, "run", mp, "-o", jp, "--samples=zero");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "'zero'");
    proc_free(&p);
    return 0;
}

CLI_TEST(usage_set_malformed)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    path_in(c, "out.json", jp, sizeof jp);
    proc p;
    RUN(p, "run", mp, "-o", jp, "--set", "orifice.Kc");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "'orifice.Kc'");
    ENSURE_HAS(p.err, "NAME=VALUE");
    proc_free(&p);
    RUN(p, "run", mp, "-o", jp, "--set", "=5");
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "'=5'");
    proc_free(&p);
    ENSURE(!file_exists(jp));
    return 0;
}

/* An output file that is the model itself, or -o and --csv naming one file, is refused
 * before anything runs. */
CLI_TEST(usage_output_conflicts)
{
    char src[PATH_MAX], mp[PATH_MAX + 64], other[PATH_MAX + 64];
    model_path(c, "flow_volume.xml", src, sizeof src);
    path_in(c, "model.xml", mp, sizeof mp);
    path_in(c, "out", other, sizeof other);
    char *orig = slurp(src, NULL);
    ENSURE(orig && write_text(mp, orig));
    proc p;
    RUN(p, "run", mp, "-o", mp);
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "is the model itself");
    proc_free(&p);
    RUN(p, "run", mp, "--csv", mp);
    ENSURE_CODE(p, 2);
    proc_free(&p);
    char *now = slurp(mp, NULL);
    ENSURE(now && strcmp(now, orig) == 0);
    free(now);
    free(orig);
    RUN(p, "run", mp, "-o", other, "--csv", other);
    ENSURE_CODE(p, 2);
    ENSURE_HAS(p.err, "same file");
    proc_free(&p);
    RUN(p, "run", mp, "-o", "-", "--csv", "-");
    ENSURE_CODE(p, 2);
    proc_free(&p);
    const char *const keep[] = {"model.xml", NULL};
    ENSURE(stray_files(c, keep) == 0);
    return 0;
}

/* ---------------------------------------------------------------- components ---- */

CLI_TEST(components_list)
{
    proc p;
    RUN(p, "components");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.out, "NAME");
    /* One line per registered type: name, kind, summary. */
    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    ENSURE(r);
    ENSURE_OK(hl_library_register(r, d), d);
    size_t lines = 0;
    for (const char *s = p.out; *s; s++)
        lines += *s == '\n';
    ENSURE(lines == hl_registry_count(r) + 1);
    for (size_t i = 0; i < hl_registry_count(r); i++) {
        const hl_type *t = hl_registry_at(r, i);
        char line[512];
        /* Look for "\nNAME<spaces>KIND<spaces>SUMMARY\n". */
        const char *at = strstr(p.out, t->name);
        ENSURE(at && at[-1] == '\n');
        const char *eol = strchr(at, '\n');
        ENSURE(eol);
        snprintf(line, sizeof line, "%.*s", (int)(eol - at), at);
        static const char kinds[] = "SCQ";
        char kind[4] = {' ', kinds[t->kind], ' ', '\0'};
        ENSURE_HAS(line, kind);
        ENSURE_HAS(line, t->summary);
    }
    const char *vol = strstr(p.out, "\nhydraulic.volume ");
    ENSURE(vol);
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    proc_free(&p);
    return 0;
}

CLI_TEST(components_describe)
{
    proc p;
    RUN(p, "components", "hydraulic.volume");
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.out, "hydraulic.volume: ");
    ENSURE_HAS(p.out, "kind: C");
    /* Ports with their domain and direction. */
    ENSURE_HAS(p.out, "ports:");
    ENSURE_HAS(p.out, "P1");
    ENSURE_HAS(p.out, "P2");
    ENSURE_HAS(p.out, "hydraulic");
    ENSURE_HAS(p.out, "power");
    ENSURE_HAS(p.out, "q p c Zc");
    /* Every parameter of the table, on a line with its unit and default. */
    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    ENSURE(r);
    ENSURE_OK(hl_library_register(r, d), d);
    const hl_type *t = hl_registry_find(r, "hydraulic.volume");
    ENSURE(t && t->nparams >= 2);
    const char *params = strstr(p.out, "parameters:");
    ENSURE(params);
    for (int i = 0; i < t->nparams; i++) {
        char start[64];
        snprintf(start, sizeof start, "\n  %s ", t->params[i].name);
        const char *at = strstr(params, start);
        ENSURE(at);
        const char *eol = strchr(at + 1, '\n');
        ENSURE(eol);
        char line[512];
        snprintf(line, sizeof line, "%.*s", (int)(eol - at), at);
        char unit[64];
        snprintf(unit, sizeof unit, " %s ",
                 t->params[i].unit && *t->params[i].unit ? t->params[i].unit : "1");
        ENSURE_HAS(line, unit);
        /* The default prints in its shortest exact form, e.g. 0.001, 1000000000. */
        char def_short[64];
        for (int prec = 15; prec <= 17; prec++) {
            snprintf(def_short, sizeof def_short, " %.*g ", prec, t->params[i].def);
            if (strtod(def_short, NULL) == t->params[i].def)
                break;
        }
        ENSURE_HAS(line, def_short);
        if (t->params[i].flags & HL_PAR_INPUT)
            ENSURE_HAS(line, "input");
        if (t->params[i].summary)
            ENSURE_HAS(line, t->params[i].summary);
    }
    ENSURE_HAS(params, "m^3");
    ENSURE_HAS(params, "beta_e");
    ENSURE_HAS(p.out, "equations:");
    ENSURE_HAS(p.out, "Zc");
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    proc_free(&p);
    return 0;
}

CLI_TEST(components_unknown)
{
    proc p;
    RUN(p, "components", "no.such");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "'no.such'");
    ENSURE_HAS(p.err, "unknown component type");
    ENSURE(p.out[0] == '\0');
    proc_free(&p);
    /* A near miss gets a suggestion. */
    RUN(p, "components", "hydraulic.volum");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "hydraulic.volume");
    proc_free(&p);
    return 0;
}

CLI_TEST(components_json)
{
    char path[PATH_MAX + 64];
    proc p;
    RUN(p, "components", "--json");
    ENSURE_CODE(p, 0);
    path_in(c, "list.json", path, sizeof path);
    ENSURE(write_text(path, p.out));
    proc_free(&p);
    cJSON *list = load_json(path);
    ENSURE(list);
    ENSURE(strcmp(cJSON_GetStringValue(jget(list, "format")), "hoplite-components") == 0);
    const cJSON *types = jget(list, "types");
    ENSURE(cJSON_IsArray(types));

    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    ENSURE(r);
    ENSURE_OK(hl_library_register(r, d), d);
    ENSURE((size_t)cJSON_GetArraySize(types) == hl_registry_count(r));
    int found = 0;
    const cJSON *ty;
    cJSON_ArrayForEach(ty, types)
    {
        const char *name = cJSON_GetStringValue(jget(ty, "name"));
        ENSURE(name && hl_registry_find(r, name));
        found |= strcmp(name, "hydraulic.volume") == 0 &&
                 strcmp(cJSON_GetStringValue(jget(ty, "kind")), "C") == 0;
    }
    ENSURE(found);
    cJSON_Delete(list);

    /* One type, compared field by field with its table. */
    RUN(p, "components", "hydraulic.volume", "--json");
    ENSURE_CODE(p, 0);
    path_in(c, "volume.json", path, sizeof path);
    ENSURE(write_text(path, p.out));
    proc_free(&p);
    cJSON *doc = load_json(path);
    ENSURE(doc);
    const cJSON *vt = jget(doc, "type");
    const hl_type *t = hl_registry_find(r, "hydraulic.volume");
    ENSURE(t);
    ENSURE(strcmp(cJSON_GetStringValue(jget(vt, "name")), t->name) == 0);
    const cJSON *ports = jget(vt, "ports"), *params = jget(vt, "parameters");
    ENSURE(cJSON_GetArraySize(ports) == t->nports);
    ENSURE(cJSON_GetArraySize(params) == t->nparams);
    for (int i = 0; i < t->nparams; i++) {
        const cJSON *pj = cJSON_GetArrayItem(params, i);
        ENSURE(strcmp(cJSON_GetStringValue(jget(pj, "name")), t->params[i].name) == 0);
        ENSURE(strcmp(cJSON_GetStringValue(jget(pj, "unit")), t->params[i].unit) == 0);
        /* Exact: the numbers round-trip. */
        ENSURE(jnum(pj, "default") == t->params[i].def);
        if (isfinite(t->params[i].min))
            ENSURE(jnum(pj, "min") == t->params[i].min);
        else
            ENSURE(cJSON_IsNull(jget(pj, "min")));
        if (isfinite(t->params[i].max))
            ENSURE(jnum(pj, "max") == t->params[i].max);
        else
            ENSURE(cJSON_IsNull(jget(pj, "max")));
        ENSURE(cJSON_IsTrue(jget(pj, "input")) == ((t->params[i].flags & HL_PAR_INPUT) != 0));
    }
    for (int i = 0; i < t->nports; i++) {
        const cJSON *pj = cJSON_GetArrayItem(ports, i);
        ENSURE(strcmp(cJSON_GetStringValue(jget(pj, "name")), t->ports[i].name) == 0);
        ENSURE(strcmp(cJSON_GetStringValue(jget(pj, "domain")), "hydraulic") == 0);
        ENSURE(strcmp(cJSON_GetStringValue(jget(pj, "direction")), "power") == 0);
    }
    cJSON_Delete(doc);
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return 0;
}

/* ------------------------------------------------------------------- run ---- */

/* The flow_volume model's JSON: every field of the format, consistent with itself and
 * with the physics (steady state of a flow source into a volume draining through a
 * laminar orifice: p_volume - p_tank = q/Kc). */
CLI_TEST(run_json)
{
    ENSURE(run_json(c, "flow_volume.xml", "out.json", NULL) == 0);
    cJSON *doc = load_in(c, "out.json");
    ENSURE(doc);
    ENSURE(strcmp(cJSON_GetStringValue(jget(doc, "format")), "hoplite-results") == 0);
    ENSURE(jnum(doc, "version") == 1);
    ENSURE(strcmp(cJSON_GetStringValue(jget(doc, "model")), "flow_volume") == 0);
    ENSURE(strcmp(cJSON_GetStringValue(jget(doc, "hoplite_version")), hl_version()) == 0);

    const cJSON *sim = jget(doc, "simulation");
    ENSURE(cJSON_IsObject(sim));
    ENSURE(jnum(sim, "start") == 0.0);
    ENSURE(jnum(sim, "stop") == 0.2);
    ENSURE(jnum(sim, "step") == 1e-4);
    ENSURE(jnum(sim, "steps") == 2000);
    ENSURE(jnum(sim, "samples") == 101);
    ENSURE(jnum(sim, "threads") >= 1);
    ENSURE(jnum(sim, "wall_s") >= 0.0);
    ENSURE(cJSON_IsTrue(jget(sim, "complete")));

    const cJSON *par = jget(doc, "parameters");
    ENSURE(cJSON_IsObject(par));
    ENSURE(jnum(jget(par, "orifice.Kc"), "value") == 1e-10);
    ENSURE(cJSON_IsString(jget(jget(par, "orifice.Kc"), "unit")));
    ENSURE_REL(jnum(jget(par, "q_pump"), "value"), 1e-4, 1e-12);
    ENSURE_REL(jnum(jget(par, "pump.q"), "value"), 1e-4, 1e-12);
    ENSURE_REL(jnum(jget(par, "volume.V"), "value"), 1e-3, 1e-12);

    const cJSON *time = jget(doc, "time");
    ENSURE(cJSON_GetArraySize(time) == 101);
    ENSURE(cJSON_GetArrayItem(time, 0)->valuedouble == 0.0);
    ENSURE_NEAR(cJSON_GetArrayItem(time, 100)->valuedouble, 0.2, 1e-9);
    ENSURE_NEAR(cJSON_GetArrayItem(time, 50)->valuedouble, 0.1, 1e-9);

    const cJSON *vars = jget(doc, "variables"), *sum = jget(doc, "summary");
    ENSURE(cJSON_IsObject(vars) && cJSON_IsObject(sum));
    ENSURE(cJSON_GetArraySize(vars) == cJSON_GetArraySize(sum));
    ENSURE(cJSON_GetArraySize(vars) >= 4);
    const cJSON *v;
    cJSON_ArrayForEach(v, vars)
    {
        ENSURE(cJSON_IsString(jget(v, "unit")));
        const cJSON *vals = jget(v, "values");
        ENSURE(cJSON_GetArraySize(vals) == 101);
        double mn = HUGE_VAL, mx = -HUGE_VAL, s = 0.0, last = NAN;
        const cJSON *x;
        cJSON_ArrayForEach(x, vals)
        {
            ENSURE(cJSON_IsNumber(x));
            mn = fmin(mn, x->valuedouble);
            mx = fmax(mx, x->valuedouble);
            s += x->valuedouble;
            last = x->valuedouble;
        }
        const cJSON *st = jget(sum, v->string);
        ENSURE(st);
        ENSURE(jnum(st, "min") == mn);
        ENSURE(jnum(st, "max") == mx);
        ENSURE(jnum(st, "final") == last);
        ENSURE_NEAR(jnum(st, "mean"), s / 101.0, 1e-12 * fmax(fabs(mx), fabs(mn)));
    }
    ENSURE(strcmp(cJSON_GetStringValue(jget(jget(vars, "volume.P1.p"), "unit")), "Pa") == 0);
    ENSURE(strcmp(cJSON_GetStringValue(jget(jget(vars, "orifice.P2.q"), "unit")), "m^3/s") ==
           0);
    double dp = final_of(doc, "volume.P2.p") - final_of(doc, "tank.P1.p");
    fprintf(stderr, "flow_volume: p_volume - p_tank = %.9g Pa (q/Kc = 1e6), q_orifice = %.9g\n",
            dp, final_of(doc, "orifice.P2.q"));
    ENSURE_REL(dp, 1e-4 / 1e-10, 1e-3);
    ENSURE_REL(final_of(doc, "orifice.P2.q"), 1e-4, 1e-3);
    /* The pressure rose from the 1 bar start: the run did something. */
    const cJSON *p1 = jget(sum, "volume.P1.p");
    ENSURE(jnum(p1, "min") < 2e5 && jnum(p1, "max") > 1e6);

    ENSURE(cJSON_IsArray(jget(doc, "messages")));
    cJSON_Delete(doc);
    return 0;
}

/* Read CSV text into rows of fields (no quoting in our names). */
static size_t csv_rows(char *text, char **rows, size_t max)
{
    size_t n = 0;
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line && n < max;
         line = strtok_r(NULL, "\n", &save))
        rows[n++] = line;
    return n;
}

static size_t csv_fields(char *row, char **fields, size_t max)
{
    size_t n = 0;
    char *p = row;
    while (n < max) {
        fields[n++] = p;
        char *comma = strchr(p, ',');
        if (!comma)
            break;
        *comma = '\0';
        p = comma + 1;
    }
    return n;
}

CLI_TEST(run_csv)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64], cp[PATH_MAX + 64];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    path_in(c, "out.json", jp, sizeof jp);
    path_in(c, "out.csv", cp, sizeof cp);
    proc p;
    RUN(p, "run", mp, "-o", jp, "--csv", cp);
    ENSURE_CODE(p, 0);
    ENSURE(p.out[0] == '\0'); /* no summary when writing files */
    proc_free(&p);
    cJSON *doc = load_json(jp);
    ENSURE(doc);
    char *text = slurp(cp, NULL);
    ENSURE(text);
    /* the comment line: the run id the JSON has, and the completion flag */
    char idline[128];
    snprintf(idline, sizeof idline, "# hoplite-results version=1 run_id=%s complete=true \n",
             cJSON_GetStringValue(jget(jget(doc, "simulation"), "run_id")));
    ENSURE(strncmp(text, idline, strlen(idline)) == 0);
    char *rows[256];
    size_t nrows = csv_rows(text + strlen(idline), rows, 256);
    ENSURE(nrows == 2 + 101);
    const cJSON *vars = jget(doc, "variables");
    size_t nv = (size_t)cJSON_GetArraySize(vars);
    char *head[512], *units[512], *vals[512];
    ENSURE(csv_fields(rows[0], head, 512) == nv + 1);
    ENSURE(csv_fields(rows[1], units, 512) == nv + 1);
    ENSURE(strcmp(head[0], "time") == 0);
    ENSURE(strcmp(units[0], "s") == 0);
    /* Same names, units, order and values as the JSON (both exact). */
    size_t k = 1;
    const cJSON *v;
    cJSON_ArrayForEach(v, vars)
    {
        ENSURE(strcmp(head[k], v->string) == 0);
        ENSURE(strcmp(units[k], cJSON_GetStringValue(jget(v, "unit"))) == 0);
        k++;
    }
    const cJSON *time = jget(doc, "time");
    for (size_t r = 0; r < 101; r++) {
        ENSURE(csv_fields(rows[r + 2], vals, 512) == nv + 1);
        ENSURE(strtod(vals[0], NULL) == cJSON_GetArrayItem(time, (int)r)->valuedouble);
        k = 1;
        cJSON_ArrayForEach(v, vars)
        {
            double jv = cJSON_GetArrayItem(jget(v, "values"), (int)r)->valuedouble;
            if (strtod(vals[k], NULL) != jv) {
                fprintf(stderr, "row %zu %s: csv %s, json %.17g\n", r, v->string, vals[k], jv);
                return 1;
            }
            k++;
        }
    }
    free(text);
    cJSON_Delete(doc);
    return 0;
}

CLI_TEST(run_stdout_json)
{
    char mp[PATH_MAX];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    proc p;
    RUN(p, "run", mp, "-o", "-", "--samples", "5");
    ENSURE_CODE(p, 0);
    cJSON *doc = cJSON_Parse(p.out);
    ENSURE(doc);
    ENSURE(cJSON_GetArraySize(jget(doc, "time")) == 5);
    ENSURE(strcmp(cJSON_GetStringValue(jget(doc, "format")), "hoplite-results") == 0);
    cJSON_Delete(doc);
    proc_free(&p);
    return 0;
}

CLI_TEST(run_summary)
{
    char mp[PATH_MAX];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    proc p;
    RUN(p, "run", mp);
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.out, "model    flow_volume");
    ENSURE_HAS(p.out, "steps    2000\n");
    ENSURE_HAS(p.out, "samples  101\n");
    ENSURE_HAS(p.out, "wall     ");
    ENSURE_HAS(p.out, "threads  ");
    ENSURE_HAS(p.out, "final");
    ENSURE_HAS(p.out, "\nvolume.P1.p ");
    ENSURE_LACKS(p.out, "more\n");
    proc_free(&p);

    /* More than 40 logged variables: 40 rows, then "… N more". */
    ENSURE(run_json(c, "chain.xml", "chain.json", NULL) == 0);
    cJSON *doc = load_in(c, "chain.json");
    ENSURE(doc);
    const cJSON *vars = jget(doc, "variables");
    int nv = cJSON_GetArraySize(vars);
    ENSURE(nv > 40);
    model_path(c, "chain.xml", mp, sizeof mp);
    RUN(p, "run", mp);
    ENSURE_CODE(p, 0);
    char more[64];
    snprintf(more, sizeof more, "\n\xe2\x80\xa6 %d more\n", nv - 40);
    ENSURE_HAS(p.out, more);
    for (int i = 0; i < nv; i++) {
        char row[128];
        snprintf(row, sizeof row, "\n%s ", cJSON_GetArrayItem(vars, i)->string);
        if (i < 40)
            ENSURE_HAS(p.out, row);
        else
            ENSURE_LACKS(p.out, row);
    }
    cJSON_Delete(doc);
    proc_free(&p);
    return 0;
}

CLI_TEST(run_set)
{
    ENSURE(run_json(c, "flow_volume.xml", "base.json", NULL) == 0);
    const char *const kc[] = {"--set", "orifice.Kc=2e-10", NULL};
    ENSURE(run_json(c, "flow_volume.xml", "kc.json", kc) == 0);
    /* Applied in order: the last --set of a name wins. */
    const char *const q[] = {"--set", "q_pump=12 L/min", "--set", "volume.V=2 L",
                             "--set=q_pump=3 L/min", NULL};
    ENSURE(run_json(c, "flow_volume.xml", "q.json", q) == 0);
    cJSON *base = load_in(c, "base.json"), *dkc = load_in(c, "kc.json"),
          *dq = load_in(c, "q.json");
    ENSURE(base && dkc && dq);
    ENSURE(jnum(jget(jget(dkc, "parameters"), "orifice.Kc"), "value") == 2e-10);
    ENSURE_REL(jnum(jget(jget(dq, "parameters"), "q_pump"), "value"), 5e-5, 1e-12);
    ENSURE_REL(jnum(jget(jget(dq, "parameters"), "pump.q"), "value"), 5e-5, 1e-12);
    ENSURE_REL(jnum(jget(jget(dq, "parameters"), "volume.V"), "value"), 2e-3, 1e-12);
    double dp0 = final_of(base, "volume.P2.p") - final_of(base, "tank.P1.p");
    double dp1 = final_of(dkc, "volume.P2.p") - final_of(dkc, "tank.P1.p");
    double dp2 = final_of(dq, "volume.P2.p") - final_of(dq, "tank.P1.p");
    fprintf(stderr, "dp: base %.9g, Kc doubled %.9g, q halved %.9g Pa\n", dp0, dp1, dp2);
    ENSURE_REL(dp0, 1e6, 1e-3);
    ENSURE_REL(dp1, 5e5, 1e-3);
    ENSURE_REL(dp2, 5e5, 1e-3);
    cJSON_Delete(base);
    cJSON_Delete(dkc);
    cJSON_Delete(dq);
    return 0;
}

CLI_TEST(run_stop_samples)
{
    const char *const a[] = {"--stop", "0.1", "--samples", "11", NULL};
    ENSURE(run_json(c, "flow_volume.xml", "a.json", a) == 0);
    const char *const b[] = {"--samples=51", "--step", "5e-5", NULL};
    ENSURE(run_json(c, "flow_volume.xml", "b.json", b) == 0);
    cJSON *da = load_in(c, "a.json"), *db = load_in(c, "b.json");
    ENSURE(da && db);
    const cJSON *sa = jget(da, "simulation"), *sb = jget(db, "simulation");
    ENSURE(jnum(sa, "stop") == 0.1);
    ENSURE(jnum(sa, "samples") == 11);
    ENSURE(jnum(sa, "steps") == 1000);
    ENSURE(cJSON_GetArraySize(jget(da, "time")) == 11);
    ENSURE_NEAR(cJSON_GetArrayItem(jget(da, "time"), 10)->valuedouble, 0.1, 1e-9);
    ENSURE(cJSON_GetArraySize(jget(jget(jget(da, "variables"), "volume.P1.p"), "values")) ==
           11);
    ENSURE(jnum(sb, "step") == 5e-5);
    ENSURE(jnum(sb, "steps") == 4000);
    ENSURE(jnum(sb, "samples") == 51);
    ENSURE(cJSON_GetArraySize(jget(db, "time")) == 51);
    cJSON_Delete(da);
    cJSON_Delete(db);
    return 0;
}

CLI_TEST(run_log)
{
    const char *const a[] = {"--log", "volume.P1.p,orifice.P2.q", NULL};
    ENSURE(run_json(c, "flow_volume.xml", "a.json", a) == 0);
    const char *const b[] = {"--log", "tank.P1.p", "--log", "volume.P2.p", NULL};
    ENSURE(run_json(c, "flow_volume.xml", "b.json", b) == 0);
    cJSON *da = load_in(c, "a.json"), *db = load_in(c, "b.json");
    ENSURE(da && db);
    const cJSON *va = jget(da, "variables"), *vb = jget(db, "variables");
    ENSURE(cJSON_GetArraySize(va) == 2);
    ENSURE(strcmp(cJSON_GetArrayItem(va, 0)->string, "volume.P1.p") == 0);
    ENSURE(strcmp(cJSON_GetArrayItem(va, 1)->string, "orifice.P2.q") == 0);
    ENSURE(cJSON_GetArraySize(jget(da, "summary")) == 2);
    ENSURE(cJSON_GetArraySize(vb) == 2);
    ENSURE(jget(vb, "tank.P1.p") && jget(vb, "volume.P2.p"));
    cJSON_Delete(da);
    cJSON_Delete(db);
    return 0;
}

CLI_TEST(run_log_unknown)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    path_in(c, "out.json", jp, sizeof jp);
    proc p;
    RUN(p, "run", mp, "-o", jp, "--log", "volume.P1.p,nosuch.P1.p");
    ENSURE_CODE(p, 3);
    ENSURE_HAS(p.err, "nosuch.P1.p");
    ENSURE(!file_exists(jp));
    proc_free(&p);
    static const char *const empty[] = {"volume.P1.p,,tank.P1.p", "", ",tank.P1.p",
                                        "tank.P1.p,"};
    for (size_t i = 0; i < sizeof empty / sizeof empty[0]; i++) {
        RUN(p, "run", mp, "-o", jp, "--log", empty[i]);
        ENSURE_CODE(p, 2);
        ENSURE_HAS(p.err, "--log");
        ENSURE_HAS(p.err, "empty variable name");
        ENSURE(!file_exists(jp));
        proc_free(&p);
    }
    return 0;
}

CLI_TEST(run_deterministic)
{
    char mp[PATH_MAX], j1[PATH_MAX + 64], j2[PATH_MAX + 64], c1[PATH_MAX + 64],
        c2[PATH_MAX + 64];
    model_path(c, "chain.xml", mp, sizeof mp);
    path_in(c, "1.json", j1, sizeof j1);
    path_in(c, "2.json", j2, sizeof j2);
    path_in(c, "1.csv", c1, sizeof c1);
    path_in(c, "2.csv", c2, sizeof c2);
    proc p;
    RUN(p, "run", mp, "-o", j1, "--csv", c1);
    ENSURE_CODE(p, 0);
    proc_free(&p);
    RUN(p, "run", mp, "-o", j2, "--csv", c2);
    ENSURE_CODE(p, 0);
    proc_free(&p);
    size_t n1 = 0, n2 = 0;
    char *a = slurp(j1, &n1), *b = slurp(j2, &n2);
    ENSURE(a && b && n1 > 1000);
    ENSURE_HAS(a, "\"wall_s\":");
    strip_number(a, "wall_s");
    strip_number(b, "wall_s");
    /* each run has its own id, the same in its JSON and CSV */
    ENSURE_HAS(a, "\"run_id\":");
    strip_number(a, "run_id");
    strip_number(b, "run_id");
    ENSURE(strcmp(a, b) == 0);
    free(a);
    free(b);
    a = slurp(c1, &n1);
    b = slurp(c2, &n2);
    ENSURE(a && b && n1 == n2 && n1 > 1000);
    /* the same after the comment line with the run id */
    char *ra = strchr(a, '\n'), *rb = strchr(b, '\n');
    ENSURE(ra && rb && ra - a == rb - b && strncmp(a, b, 35) == 0);
    ENSURE(memcmp(ra, rb, n1 - (size_t)(ra - a)) == 0);
    ENSURE(strncmp(a, b, (size_t)(ra - a)) != 0);
    free(a);
    free(b);
    return 0;
}

CLI_TEST(run_threads)
{
    const char *const t1[] = {"--threads", "1", NULL};
    ENSURE(run_json(c, "chain.xml", "t1.json", t1) == 0);
    const char *const t2[] = {"--threads", "2", "--exact-threads", NULL};
    ENSURE(run_json(c, "chain.xml", "t2.json", t2) == 0);
    const char *const t0[] = {"--threads", "0", NULL};
    ENSURE(run_json(c, "chain.xml", "t0.json", t0) == 0);
    cJSON *d1 = load_in(c, "t1.json"), *d2 = load_in(c, "t2.json");
    ENSURE(d1 && d2);
    ENSURE(jnum(jget(d1, "simulation"), "threads") == 1);
    ENSURE(jnum(jget(d2, "simulation"), "threads") == 2);
    /* Same time axis and values, bit for bit. */
    ENSURE(cJSON_Compare(jget(d1, "time"), jget(d2, "time"), 1));
    ENSURE(cJSON_Compare(jget(d1, "variables"), jget(d2, "variables"), 1));
    ENSURE(cJSON_Compare(jget(d1, "summary"), jget(d2, "summary"), 1));
    cJSON_Delete(d1);
    cJSON_Delete(d2);
    char p1[PATH_MAX + 64], p2[PATH_MAX + 64];
    path_in(c, "t1.json", p1, sizeof p1);
    path_in(c, "t2.json", p2, sizeof p2);
    char *a = slurp(p1, NULL), *b = slurp(p2, NULL);
    ENSURE(a && b);
    strip_number(a, "wall_s");
    strip_number(b, "wall_s");
    strip_number(a, "threads");
    strip_number(b, "threads");
    strip_number(a, "run_id");
    strip_number(b, "run_id");
    /* Apart from wall time, thread count and the kernel's thread messages, the files are
     * the same text; compare up to "messages". */
    char *ma = strstr(a, "\"messages\":"), *mb = strstr(b, "\"messages\":");
    ENSURE(ma && mb);
    *ma = *mb = '\0';
    ENSURE(strcmp(a, b) == 0);
    free(a);
    free(b);
    return 0;
}

/* ------------------------------------------------------------ output files ---- */

CLI_TEST(atomic_untouched_on_load_failure)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64], cp[PATH_MAX + 64];
    model_path(c, "bad_unknown_type.xml", mp, sizeof mp);
    path_in(c, "out.json", jp, sizeof jp);
    path_in(c, "out.csv", cp, sizeof cp);
    ENSURE(write_text(jp, "old json\n"));
    ENSURE(write_text(cp, "old csv\n"));
    proc p;
    RUN(p, "run", mp, "-o", jp, "--csv", cp);
    ENSURE_CODE(p, 3);
    proc_free(&p);
    char *a = slurp(jp, NULL), *b = slurp(cp, NULL);
    ENSURE(a && strcmp(a, "old json\n") == 0);
    ENSURE(b && strcmp(b, "old csv\n") == 0);
    free(a);
    free(b);
    /* An unknown --log (found at init) also leaves them alone. */
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    RUN(p, "run", mp, "-o", jp, "--csv", cp, "--log", "nosuch.P1.p");
    ENSURE_CODE(p, 3);
    proc_free(&p);
    a = slurp(jp, NULL);
    ENSURE(a && strcmp(a, "old json\n") == 0);
    free(a);
    const char *const keep[] = {"out.json", "out.csv", NULL};
    ENSURE(stray_files(c, keep) == 0);
    /* A good run replaces them, leaving no temporary file behind. */
    RUN(p, "run", mp, "-o", jp, "--csv", cp);
    ENSURE_CODE(p, 0);
    proc_free(&p);
    a = slurp(jp, NULL);
    ENSURE(a && strncmp(a, "{\"format\":\"hoplite-results\"", 27) == 0);
    free(a);
    ENSURE(stray_files(c, keep) == 0);
    return 0;
}

CLI_TEST(output_unwritable)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    path_in(c, "no_such_folder/out.json", jp, sizeof jp);
    proc p;
    RUN(p, "run", mp, "-o", jp);
    ENSURE_CODE(p, 4); /* an output that cannot be written is not bad input */
    ENSURE_HAS(p.err, "no_such_folder/out.json");
    ENSURE_HAS(p.err, "No such file or directory");
    proc_free(&p);
    ENSURE(stray_files(c, NULL) == 0);
    return 0;
}

/* ----------------------------------------------------------- failing runs ---- */

CLI_TEST(run_nan_midway)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64], cp[PATH_MAX + 64];
    model_path(c, "nan_divide.xml", mp, sizeof mp);
    path_in(c, "out.json", jp, sizeof jp);
    path_in(c, "out.csv", cp, sizeof cp);
    proc p;
    RUN(p, "run", mp, "-o", jp, "--csv", cp);
    ENSURE_CODE(p, 1);
    /* The message names the component, the variable and the time of the failure. */
    ENSURE_HAS(p.err, "div");
    ENSURE_HAS(p.err, "in2");
    ENSURE_HAS(p.err, "t=0.05");
    proc_free(&p);
    cJSON *doc = load_json(jp);
    ENSURE(doc);
    const cJSON *sim = jget(doc, "simulation");
    ENSURE(cJSON_IsFalse(jget(sim, "complete")));
    double steps = jnum(sim, "steps"), samples = jnum(sim, "samples");
    fprintf(stderr, "nan run: %g steps, %g samples logged of 11\n", steps, samples);
    ENSURE(steps >= 49 && steps <= 51);
    ENSURE(samples >= 5 && samples <= 6);
    ENSURE(cJSON_GetArraySize(jget(doc, "time")) == (int)samples);
    /* The supply pressure followed 10 bar / 1 until the failure. */
    ENSURE_REL(final_of(doc, "supply.P1.p"), 1e6, 1e-9);
    /* The failure is in the messages, with its component and time. */
    int found = 0;
    const cJSON *m;
    cJSON_ArrayForEach(m, jget(doc, "messages"))
    {
        const char *lvl = cJSON_GetStringValue(jget(m, "level"));
        const char *comp = cJSON_GetStringValue(jget(m, "component"));
        if (lvl && strcmp(lvl, "error") == 0 && comp && strcmp(comp, "div") == 0) {
            ENSURE_NEAR(jnum(m, "time"), 0.05, 1.5e-3);
            found = 1;
        }
    }
    ENSURE(found);
    cJSON_Delete(doc);
    char *csv = slurp(cp, NULL);
    ENSURE(csv);
    size_t lines = 0;
    for (const char *s = csv; *s; s++)
        lines += *s == '\n';
    ENSURE(lines == 3 + (size_t)samples);
    ENSURE_HAS(csv, " complete=false\n");
    free(csv);
    /* Without output files, the summary says the run is incomplete. */
    RUN(p, "run", mp);
    ENSURE_CODE(p, 1);
    ENSURE_HAS(p.out, "INCOMPLETE");
    proc_free(&p);
    return 0;
}

/* ---------------------------------------------------------------- bad input ---- */

/* `run MODEL -o out.json` and `check MODEL` both exit `code`, name every needle on
 * stderr, and write no file. */
static int expect_bad(cli *c, const char *model, int code, const char *const *needles)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64];
    model_path(c, model, mp, sizeof mp);
    path_in(c, "out.json", jp, sizeof jp);
    proc p;
    RUN(p, "run", mp, "-o", jp);
    ENSURE_CODE(p, code);
    for (size_t i = 0; needles[i]; i++)
        ENSURE_HAS(p.err, needles[i]);
    ENSURE(!file_exists(jp));
    fprintf(stderr, "run %s -> %d:\n%s", model, p.code, p.err);
    proc_free(&p);
    RUN(p, "check", mp);
    ENSURE_CODE(p, code);
    for (size_t i = 0; needles[i]; i++)
        ENSURE_HAS(p.err, needles[i]);
    ENSURE(p.out[0] == '\0');
    proc_free(&p);
    ENSURE(stray_files(c, NULL) == 0);
    return 0;
}

CLI_TEST(check_ok)
{
    char mp[PATH_MAX];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    proc p;
    RUN(p, "check", mp);
    ENSURE_CODE(p, 0);
    ENSURE_HAS(p.out, "flow_volume");
    ENSURE_HAS(p.out, "no problems found");
    ENSURE(stray_files(c, NULL) == 0);
    proc_free(&p);
    return 0;
}

CLI_TEST(bad_unknown_type)
{
    const char *const n[] = {"bad_unknown_type.xml:6", "hydraulic.no_such_valve", NULL};
    return expect_bad(c, "bad_unknown_type.xml", 3, n);
}

CLI_TEST(bad_unknown_port)
{
    const char *const n[] = {"bad_unknown_port.xml:9", "P9", "orifice", NULL};
    return expect_bad(c, "bad_unknown_port.xml", 3, n);
}

CLI_TEST(bad_unconnected)
{
    const char *const n[] = {"orifice", "P2", NULL};
    return expect_bad(c, "bad_unconnected.xml", 3, n);
}

CLI_TEST(bad_c_to_c)
{
    const char *const n[] = {"bad_cc.xml:9", "supply", "volume", NULL};
    return expect_bad(c, "bad_cc.xml", 3, n);
}

CLI_TEST(bad_q_to_q)
{
    const char *const n[] = {"bad_qq.xml:10", "orifice_a", "orifice_b", NULL};
    return expect_bad(c, "bad_qq.xml", 3, n);
}

CLI_TEST(bad_duplicate)
{
    const char *const n[] = {"bad_duplicate.xml:8", "orifice", NULL};
    return expect_bad(c, "bad_duplicate.xml", 3, n);
}

CLI_TEST(bad_unit)
{
    const char *const n[] = {"bad_unit.xml:8", "'V'", "m^3", NULL};
    return expect_bad(c, "bad_unit.xml", 3, n);
}

CLI_TEST(bad_undefined_param)
{
    const char *const n[] = {"bad_undefined_param.xml:7", "V_undefined", NULL};
    return expect_bad(c, "bad_undefined_param.xml", 3, n);
}

CLI_TEST(bad_param_cycle)
{
    const char *const n[] = {"bad_param_cycle.xml:", "k_alpha", "k_beta", NULL};
    return expect_bad(c, "bad_param_cycle.xml", 3, n);
}

CLI_TEST(bad_missing_subsystem)
{
    const char *const n[] = {"bad_missing_subsystem.xml:6", "no_such_subsystem.xml", NULL};
    return expect_bad(c, "bad_missing_subsystem.xml", 3, n);
}

CLI_TEST(bad_malformed_xml)
{
    const char *const n[] = {"bad_malformed.xml:8", NULL};
    return expect_bad(c, "bad_malformed.xml", 3, n);
}

CLI_TEST(bad_missing_model)
{
    const char *const n[] = {"no_such_model.xml", NULL};
    return expect_bad(c, "no_such_model.xml", 3, n);
}

CLI_TEST(bad_set)
{
    char mp[PATH_MAX], jp[PATH_MAX + 64];
    model_path(c, "flow_volume.xml", mp, sizeof mp);
    path_in(c, "out.json", jp, sizeof jp);
    static const char *const bad[][2] = {
        {"orifice.Kx=1e-10", "orifice.Kx"}, /* unknown parameter of a known component */
        {"nosuch.Kc=1e-10", "nosuch.Kc"},   /* unknown component */
        {"q_pmup=1", "q_pmup"},             /* unknown model parameter */
        {"orifice.Kc=abc", "orifice.Kc"},   /* not a value */
        {"volume.V=3 bar", "volume.V"},     /* wrong dimension */
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        proc p;
        RUN(p, "run", mp, "-o", jp, "--set", bad[i][0]);
        ENSURE_CODE(p, 3);
        ENSURE_HAS(p.err, bad[i][1]);
        ENSURE(!file_exists(jp));
        fprintf(stderr, "--set %s -> %d:\n%s", bad[i][0], p.code, p.err);
        proc_free(&p);
    }
    return 0;
}

static const tk_test tests[] = {
    {"help_main", test_help_main},
    {"help_run", test_help_run},
    {"help_check", test_help_check},
    {"help_components", test_help_components},
    {"usage_unknown_command", test_usage_unknown_command},
    {"usage_unknown_option", test_usage_unknown_option},
    {"usage_missing_argument", test_usage_missing_argument},
    {"usage_bad_number", test_usage_bad_number},
    {"usage_set_malformed", test_usage_set_malformed},
    {"usage_output_conflicts", test_usage_output_conflicts},
    {"components_list", test_components_list},
    {"components_describe", test_components_describe},
    {"components_unknown", test_components_unknown},
    {"components_json", test_components_json},
    {"run_json", test_run_json},
    {"run_csv", test_run_csv},
    {"run_stdout_json", test_run_stdout_json},
    {"run_summary", test_run_summary},
    {"run_set", test_run_set},
    {"run_stop_samples", test_run_stop_samples},
    {"run_log", test_run_log},
    {"run_log_unknown", test_run_log_unknown},
    {"run_deterministic", test_run_deterministic},
    {"run_threads", test_run_threads},
    {"atomic_untouched_on_load_failure", test_atomic_untouched_on_load_failure},
    {"output_unwritable", test_output_unwritable},
    {"run_nan_midway", test_run_nan_midway},
    {"check_ok", test_check_ok},
    {"bad_unknown_type", test_bad_unknown_type},
    {"bad_unknown_port", test_bad_unknown_port},
    {"bad_unconnected", test_bad_unconnected},
    {"bad_c_to_c", test_bad_c_to_c},
    {"bad_q_to_q", test_bad_q_to_q},
    {"bad_duplicate", test_bad_duplicate},
    {"bad_unit", test_bad_unit},
    {"bad_undefined_param", test_bad_undefined_param},
    {"bad_param_cycle", test_bad_param_cycle},
    {"bad_missing_subsystem", test_bad_missing_subsystem},
    {"bad_malformed_xml", test_bad_malformed_xml},
    {"bad_missing_model", test_bad_missing_model},
    {"bad_set", test_bad_set},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
