/* tests/import — the Hopsan importer (netlist/hmf.c, hmf_map.c) and `hoplite import` /
 * `hoplite validate` (tools/cmd_import.c, cmd_validate.c); docs/import.md.
 *
 * models/tank_fill.hmf is a hand-written Hopsan model (a flow source filling a volume that
 * drains through a laminar orifice to a tank, a pressure sensor, a SignalSink, an embedded
 * subsystem with system ports, system parameters with an expression, names that need
 * mangling, an alias). Its reference data (tank_fill.hvd, .csv) is the ANALYTIC solution
 * p(t) = 1e5 + (q/Kc)(1 - exp(-t/tau)), tau = V/(Beta_e*Kc) = 0.1 s, not a hoplite run.
 * The shared Hopsan validation cases are read from HOPLITE_VALIDATION_DIR.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <hoplite/hmf.h>
#include <hoplite/library.h>
#include <hoplite/netlist.h>
#include "testkit.h"

/* ------------------------------------------------------------------ helpers ---- */

static const char *env_or(const char *name, const char *def)
{
    const char *v = getenv(name);
    return v && *v ? v : def;
}

static const char *models_dir(void)
{
    return env_or("HOPLITE_IMPORT_MODELS", "tests/import/models");
}

static const char *cases_dir(void)
{
    return env_or("HOPLITE_VALIDATION_DIR", "../shared/hopsan-validation");
}

static void model_path(char *buf, size_t n, const char *file)
{
    snprintf(buf, n, "%s/%s", models_dir(), file);
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    char *b = malloc(cap);
    while (b) {
        size_t k = fread(b + n, 1, cap - n - 1, f);
        n += k;
        if (n + 1 < cap)
            break;
        cap *= 2;
        char *nb = realloc(b, cap);
        if (!nb) {
            free(b);
            b = NULL;
        }
        b = nb;
    }
    fclose(f);
    if (b)
        b[n] = '\0';
    if (len)
        *len = n;
    return b;
}

static int spit(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    int ok = fputs(text, f) >= 0;
    return fclose(f) == 0 && ok;
}

/* Copy of s with the first `from` replaced by `to` (NULL when `from` is absent). */
static char *replace1(const char *s, const char *from, const char *to)
{
    const char *p = strstr(s, from);
    if (!p)
        return NULL;
    size_t a = (size_t)(p - s), fl = strlen(from), tl = strlen(to), rest = strlen(p + fl);
    char *r = malloc(a + tl + rest + 1);
    if (!r)
        return NULL;
    memcpy(r, s, a);
    memcpy(r + a, to, tl);
    memcpy(r + a + tl, p + fl, rest + 1);
    return r;
}

typedef struct tmpdir {
    char path[PATH_MAX];
} tmpdir;

static int tmp_make(tmpdir *t)
{
    snprintf(t->path, sizeof t->path, "%s/hoplite-import-XXXXXX", env_or("TMPDIR", "/tmp"));
    return mkdtemp(t->path) != NULL;
}

static void tmp_remove(const tmpdir *t)
{
    DIR *d = opendir(t->path);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            char p[PATH_MAX + 256];
            snprintf(p, sizeof p, "%s/%s", t->path, e->d_name);
            unlink(p);
        }
        closedir(d);
    }
    rmdir(t->path);
}

/* buf = t's path/name; "" if it does not fit (then opening it fails) */
static void tmp_file(const tmpdir *t, const char *name, char *buf, size_t n)
{
    int k = snprintf(buf, n, "%s/%s", t->path, name);
    if (k < 0 || (size_t)k >= n)
        buf[0] = '\0';
}

typedef struct proc {
    int code;
    char *out, *err;
} proc;

static void proc_free(proc *p)
{
    free(p->out);
    free(p->err);
    p->out = p->err = NULL;
}

/* Run the hoplite program with NULL-terminated args, capturing stdout and stderr. */
static int run_hoplite(proc *p, const char *const *args)
{
    const char *exe = getenv("HOPLITE_EXE");
    if (!exe)
        return 0;
    tmpdir t;
    if (!tmp_make(&t))
        return 0;
    char outp[PATH_MAX + 16], errp[PATH_MAX + 16];
    tmp_file(&t, "stdout", outp, sizeof outp);
    tmp_file(&t, "stderr", errp, sizeof errp);
    const char *argv[32];
    size_t n = 0;
    argv[n++] = exe;
    for (size_t i = 0; args[i] && n < 31; i++)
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
        execv(exe, (char *const *)argv);
        _exit(127);
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR)
            return 0;
    p->code = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
    p->out = slurp(outp, NULL);
    p->err = slurp(errp, NULL);
    tmp_remove(&t);
    return p->out && p->err;
}

static void show(const proc *p)
{
    fprintf(stderr, "--- exit %d\n--- stdout:\n%s--- stderr:\n%s---\n", p->code,
            p->out ? p->out : "", p->err ? p->err : "");
}

#define RUN_OK(p, code_, ...)                                                              \
    do {                                                                                   \
        const char *const run_args_[] = {__VA_ARGS__, NULL};                               \
        ENSURE(run_hoplite(&(p), run_args_));                                              \
        if ((p).code != (code_)) {                                                         \
            show(&(p));                                                                    \
            ENSURE((p).code == (code_));                                                   \
        }                                                                                  \
    } while (0)

static hl_registry *make_registry(hl_diag *d)
{
    hl_registry *r = hl_registry_create(d);
    if (r && hl_library_register(r, d) != HL_OK) {
        hl_registry_destroy(r);
        return NULL;
    }
    return r;
}

static const hl_def_param *param_of(const hl_def_comp *c, const char *name)
{
    for (size_t i = 0; i < c->nparams; i++)
        if (strcmp(c->params[i].name, name) == 0)
            return &c->params[i];
    return NULL;
}

/* ---------------------------------------------------------------- the names ---- */

static int test_mangle(void)
{
    static const char *const cases[][2] = {
        {"Hydraulic_Volume", "Hydraulic_Volume"}, {"4_3_Servo_Valve", "_4_3_Servo_Valve"},
        {"Flow Source", "Flow-20Source"},         {"_4x", "__4x"},
        {"a-b", "a-2db"},                         {"_abc", "_abc"},
        {" x", "_-20x"},
        {"Position / Velocity", "Position-20-2f-20Velocity"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *m = hl_hmf_mangle(cases[i][0]);
        ENSURE(m && strcmp(m, cases[i][1]) == 0);
        char *u = hl_hmf_unmangle(m);
        ENSURE(u && strcmp(u, cases[i][0]) == 0);
        free(m);
        free(u);
    }
    /* '-' is always an escape in a mangled name. */
    ENSURE(hl_hmf_unmangle("a-zz") == NULL);
    ENSURE(hl_hmf_is_hmf_path("a/b.HMF") && !hl_hmf_is_hmf_path("a.xml"));
    return 0;
}

/* -------------------------------------------------------------- the importer ---- */

static int test_import_model(void)
{
    char path[PATH_MAX];
    model_path(path, sizeof path, "tank_fill.hmf");
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    ENSURE(reg);
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    ENSURE_OK(hl_hmf_read(reg, path, d, &m, &info), d);
    ENSURE(strcmp(hl_model_name(m), "Tank Fill") == 0);
    const hl_sim_settings *st = hl_model_settings_c(m);
    ENSURE(st->start == 0.0 && st->stop == 0.5 && st->step == 1e-4 && st->samples == 251);
    const hl_def_system *root = hl_model_root_c(m);
    /* Six Hopsan components: five imported, the SignalSink dropped; one subsystem. */
    ENSURE(root->ncomps == 6);
    ENSURE(hl_hmf_info_ndropped(info) == 1);
    ENSURE(strcmp(hl_hmf_info_dropped(info, 0), "Scope") == 0);
    const hl_def_comp *vol = hl_def_find(root, "Hydraulic_Volume");
    ENSURE(vol && strcmp(vol->type, "hydraulic.volume") == 0);
    ENSURE(strcmp(param_of(vol, "V")->value, "V_sys") == 0);
    ENSURE(strcmp(param_of(vol, "beta_e")->value, "1e+09") == 0);
    ENSURE(param_of(vol, "P_high") == NULL);
    /* P1::Flow (old spelling), P1#Pressure, P2#Pressure; not Temperature, WaveVariable. */
    ENSURE(vol->nstarts == 3);
    const hl_def_comp *orif = hl_def_find(root, "_2_Orifice");
    ENSURE(orif && strcmp(param_of(orif, "Kc")->value, "Kc_o") == 0);
    ENSURE(hl_def_find(root, "Flow-20Source") != NULL);
    ENSURE(root->nparams == 4 && strcmp(root->params[3].value, "2*V_half") == 0);
    ENSURE(strcmp(root->params[2].value, "0.005") == 0); /* ".005" rewritten */
    const hl_def_comp *meter = hl_def_find(root, "Meter");
    ENSURE(meter && meter->sub && meter->sub->nports == 2 && meter->sub->ncomps == 1);
    ENSURE(strcmp(meter->sub->ports[0].name, "In") == 0);
    /* The connection to the sink is gone; six remain (one through the subsystem). */
    ENSURE(root->nconnects == 5);
    ENSURE_OK(hl_model_init(m, NULL), d);
    ENSURE_OK(hl_model_run(m), d);
    long k = hl_results_find(m, "Hydraulic_Volume.P2.p");
    ENSURE(k >= 0);
    /* The analytic solution at t = 0.5 s = 5 tau: p_t + (q/Kc)(1 - exp(-5)). */
    double p_end = hl_results_values(m, (size_t)k)[hl_results_nsamples(m) - 1];
    ENSURE_REL(p_end, 1e6 + 1e6 * (1.0 - exp(-5.0)), 1e-3);
    hl_hmf_info_free(info);
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_resolve(void)
{
    char path[PATH_MAX];
    model_path(path, sizeof path, "tank_fill.hmf");
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    ENSURE_OK(hl_hmf_read(reg, path, d, &m, &info), d);
    static const char *const ok[][2] = {
        {"Hydraulic_Volume#P1#Pressure", "Hydraulic_Volume.P1.p"},
        {"Hydraulic_Volume#P2#Flow", "Hydraulic_Volume.P2.q"},
        {"Hydraulic_Volume#P1#WaveVariable", "Hydraulic_Volume.P1.c"},
        {"Hydraulic_Volume#P1#CharImpedance", "Hydraulic_Volume.P1.Zc"},
        {"Tank Fill$Hydraulic_Volume#P1#Pressure", "Hydraulic_Volume.P1.p"},
        {"Pressure_Sensor#out#Value", "Pressure_Sensor.out"},
        {"Meter$Gain#out#Value", "Meter.Gain.out"},
        {"Meter$Gain#in#Value", "Meter.Gain.in"},
        {"Flow Source#P1#Pressure", "Flow-20Source.P1.p"},
        {"2_Orifice#Kc#Value", "_2_Orifice.Kc"},
        {"p_vol", "Hydraulic_Volume.P1.p"},
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        char *out = NULL;
        ENSURE_OK(hl_hmf_resolve(info, ok[i][0], &out, d), d);
        if (strcmp(out, ok[i][1]) != 0)
            fprintf(stderr, "%s -> %s, expected %s\n", ok[i][0], out, ok[i][1]);
        ENSURE(strcmp(out, ok[i][1]) == 0);
        free(out);
    }
    /* The reverse (hl_hmf_hopsan_name: `hoplite synth --names hopsan`) gives back Hopsan's
     * name of every resolved variable, without the legacy prefix and for aliases the
     * name itself. */
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        const char *want = ok[i][0];
        if (strncmp(want, "Tank Fill$", 10) == 0)
            want += 10;
        if (!strchr(want, '#'))
            continue;
        char *back = NULL;
        ENSURE_OK(hl_hmf_hopsan_name(info, ok[i][1], &back, d), d);
        if (strcmp(back, want) != 0)
            fprintf(stderr, "%s -> %s, expected %s\n", ok[i][1], back, want);
        ENSURE(strcmp(back, want) == 0);
        free(back);
    }
    static const char *const nohopsan[] = {"Nosuch.P1.p", "Hydraulic_Volume.P1.nonsense",
                                           "Hydraulic_Volume.P9.p", "Pressure_Sensor.out.p",
                                           "Hydraulic_Volume"};
    for (size_t i = 0; i < sizeof nohopsan / sizeof nohopsan[0]; i++) {
        char *back = NULL;
        hl_diag_clear(d);
        ENSURE(hl_hmf_hopsan_name(info, nohopsan[i], &back, d) == HL_ERR_UNKNOWN_NAME && !back);
        ENSURE(tk_diag_has(d, nohopsan[i]));
    }
    ENSURE(strcmp(hl_hmf_var_unit("Pressure"), "Pa") == 0 &&
           strcmp(hl_hmf_var_unit("Flow"), "m^3/s") == 0 &&
           strcmp(hl_hmf_var_unit("Position"), "m") == 0 &&
           strcmp(hl_hmf_var_unit("Velocity"), "m/s") == 0 &&
           strcmp(hl_hmf_var_unit("Force"), "N") == 0 && !hl_hmf_var_unit("Value"));
    static const char *const bad[] = {"Nosuch#P1#Pressure",
                                      "Hydraulic_Volume#P9#Pressure",
                                      "Hydraulic_Volume#P1#Nonsense",
                                      "Meter$Nosuch$Gain#out#Value",
                                      "no_alias",
                                      "Scope#in#Value",
                                      "a#b"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char *out = NULL;
        hl_diag_clear(d);
        ENSURE(hl_hmf_resolve(info, bad[i], &out, d) == HL_ERR_UNKNOWN_NAME && !out);
        ENSURE(tk_diag_has(d, bad[i]));
    }
    /* Every resolved name is a variable the compiled model can log (but the orifice's
     * Kc input, which is not connected and so is no variable). */
    ENSURE_OK(hl_model_init(m, NULL), d);
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        if (strcmp(ok[i][1], "_2_Orifice.Kc") == 0)
            continue;
        int found = 0;
        for (size_t k = 0; k < hl_model_nvariables(m); k++)
            found |= strcmp(hl_model_variable_name(m, k), ok[i][1]) == 0;
        ENSURE(found);
    }
    hl_hmf_info_free(info);
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* The imported definition, written as a netlist and read back, runs to the same bytes. */
/* Import `hmf`, write it as a netlist, read that back, run both: 0 when both runs log the
 * same variables (at least min_vars, and at least min_samples samples) with identical
 * results (hl_results_hash), else 1 with the reason printed. */
static int runs_same_as_netlist(const hl_registry *reg, const char *hmf, hl_diag *d,
                                size_t min_vars, size_t min_samples)
{
    hl_model *a = NULL, *b = NULL;
    char *text = NULL;
    size_t len = 0;
    int bad = 1;
    if (hl_hmf_read(reg, hmf, d, &a, NULL) == HL_OK &&
        hl_netlist_write_memory(a, &text, &len, d) == HL_OK &&
        hl_netlist_read_memory(reg, text, len, "imported.xml", NULL, d, &b) == HL_OK &&
        hl_model_init(a, NULL) == HL_OK && hl_model_init(b, NULL) == HL_OK &&
        hl_model_run(a) == HL_OK && hl_model_run(b) == HL_OK) {
        bad = !(hl_results_nvars(a) == hl_results_nvars(b) && hl_results_nvars(a) >= min_vars &&
                hl_results_nsamples(a) >= min_samples &&
                hl_results_hash(a) == hl_results_hash(b));
        if (bad)
            fprintf(stderr, "%s: the written netlist does not run the same\n", hmf);
    } else {
        fprintf(stderr, "%s: import, write, read or run failed\n", hmf);
        tk_print_diag(d);
    }
    free(text);
    hl_model_destroy(a);
    hl_model_destroy(b);
    return bad;
}

static int test_netlist_runs_same(void)
{
    char path[PATH_MAX];
    model_path(path, sizeof path, "tank_fill.hmf");
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    ENSURE(runs_same_as_netlist(reg, path, d, 11, 2) == 0);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* A subsystem inside a subsystem, with a space in its name and a parameter expression over
 * its parent's parameter: resolution walks both levels, the result is the same signal. */
static int test_nested_subsystem(void)
{
    char path[PATH_MAX];
    model_path(path, sizeof path, "nested.hmf");
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    ENSURE_OK(hl_hmf_read(reg, path, d, &m, &info), d);
    const hl_def_comp *meter = hl_def_find(hl_model_root_c(m), "Meter");
    ENSURE(meter && meter->sub);
    const hl_def_comp *inner = hl_def_find(meter->sub, "Inner-20Stage");
    ENSURE(inner && inner->sub && inner->sub->nports == 2 && inner->sub->ncomps == 2);
    char *out = NULL;
    ENSURE_OK(hl_hmf_resolve(info, "Meter$Inner Stage$Half#out#Value", &out, d), d);
    ENSURE(strcmp(out, "Meter.Inner-20Stage.Half.out") == 0);
    ENSURE_OK(hl_model_init(m, NULL), d);
    ENSURE_OK(hl_model_run(m), d);
    long kh = hl_results_find(m, out), kp = hl_results_find(m, "Pressure_Sensor.out");
    ENSURE(kh >= 0 && kp >= 0);
    size_t last = hl_results_nsamples(m) - 1;
    ENSURE_REL(hl_results_values(m, (size_t)kh)[last],
               1e-5 * hl_results_values(m, (size_t)kp)[last], 1e-12);
    free(out);
    hl_hmf_info_free(info);
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* An unconnected signal input holds its `in#Value` for the whole run, as an unconnected
 * Hopsan input variable holds its default; a connected one reads its writer, and its value
 * in the file is not used (Hopsan ignores it too). The connections that decide this are
 * those of the input's own system: the subsystem's Gain2 is unconnected although the top
 * level's Gain2 is connected. */
static int test_unconnected_input(void)
{
    static const char text[] =
        "<?xml version=\"1.0\"?>\n<hopsanmodelfile hmfversion=\"0.4\">\n"
        " <system typename=\"Subsystem\" name=\"Inputs\">\n"
        "  <simulationtime stop=\"0.01\" start=\"0\" timestep=\"0.001\"/>\n"
        "  <simulationlogsettings numsamples=\"11\" starttime=\"0\"/>\n"
        "  <objects>\n"
        "   <component typename=\"SignalGain\" name=\"Gain\"><parameters>\n"
        "    <parameter value=\"2\" name=\"in#Value\"/>\n"
        "    <parameter value=\"3\" name=\"k#Value\"/></parameters></component>\n"
        "   <component typename=\"SignalAbsoluteValue\" name=\"Abs\"><parameters>\n"
        "    <parameter value=\"-5\" name=\"in#Value\"/></parameters></component>\n"
        "   <component typename=\"SignalConstant\" name=\"Seven\"><parameters>\n"
        "    <parameter value=\"7\" name=\"y#Value\"/></parameters></component>\n"
        "   <component typename=\"SignalGain\" name=\"Gain2\"><parameters>\n"
        "    <parameter value=\"100\" name=\"in#Value\"/>\n"
        "    <parameter value=\"3\" name=\"k#Value\"/></parameters></component>\n"
        "   <system typename=\"Subsystem\" name=\"Sub\">\n"
        "    <objects>\n"
        "     <component typename=\"SignalGain\" name=\"Gain2\"><parameters>\n"
        "      <parameter value=\"4\" name=\"in#Value\"/>\n"
        "      <parameter value=\"3\" name=\"k#Value\"/></parameters></component>\n"
        "    </objects>\n"
        "    <connections/>\n"
        "   </system>\n"
        "  </objects>\n  <connections>\n"
        "   <connect startcomponent=\"Seven\" startport=\"y\" endcomponent=\"Gain2\" "
        "endport=\"in\"/>\n"
        "  </connections>\n </system>\n</hopsanmodelfile>\n";
    tmpdir t;
    ENSURE(tmp_make(&t));
    char p[PATH_MAX + 32];
    tmp_file(&t, "inputs.hmf", p, sizeof p);
    ENSURE(spit(p, text));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    hl_model *m = NULL;
    ENSURE_OK(hl_hmf_read(reg, p, d, &m, NULL), d);
    /* only the unconnected inputs get a start value */
    const hl_def_system *root = hl_model_root(m);
    const hl_def_comp *g = hl_def_find(root, "Gain"), *g2 = hl_def_find(root, "Gain2");
    ENSURE(g && g->nstarts == 1 && strcmp(g->starts[0].port, "in") == 0);
    ENSURE(g2 && g2->nstarts == 0);
    ENSURE_OK(hl_model_init(m, NULL), d);
    ENSURE_OK(hl_model_run(m), d);
    static const struct {
        const char *var;
        double value;
    } want[] = {{"Gain.out", 6.0}, {"Abs.out", 5.0}, {"Gain2.out", 21.0}, {"Sub.Gain2.out", 12.0}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        long k = hl_results_find(m, want[i].var);
        ENSURE(k >= 0);
        /* from sample 0 on: the value is there before the first step */
        for (size_t j = 0; j < hl_results_nsamples(m); j++) {
            double v = hl_results_values(m, (size_t)k)[j];
            if (v != want[i].value)
                fprintf(stderr, "%s = %g at sample %zu, want %g\n", want[i].var, v, j,
                        want[i].value);
            ENSURE(v == want[i].value);
        }
    }
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    tmp_remove(&t);
    return 0;
}

/* Hopsan's SignalSRlatch (setCond, resetCond, Qstate, notQstate) imported as signal.sr_latch:
 * set by a pulse over 2.2..4.2 ms, held after it, reset by a step at 7.2 ms; notQstate's own
 * start value (0.25, set apart from Qstate's 0) stands until the first step, as in Hopsan,
 * then notQ = 1 - Q. */
static int test_sr_latch(void)
{
    static const char text[] =
        "<?xml version=\"1.0\"?>\n<hopsanmodelfile hmfversion=\"0.4\">\n"
        " <system typename=\"Subsystem\" name=\"Latch\">\n"
        "  <simulationtime stop=\"0.01\" start=\"0\" timestep=\"0.001\"/>\n"
        "  <simulationlogsettings numsamples=\"11\" starttime=\"0\"/>\n"
        "  <objects>\n"
        "   <component typename=\"SignalPulse\" name=\"Set\"><parameters>\n"
        "    <parameter value=\"0\" name=\"y_0#Value\"/>\n"
        "    <parameter value=\"1\" name=\"y_A#Value\"/>\n"
        "    <parameter value=\"0.0022\" name=\"t_start#Value\"/>\n"
        "    <parameter value=\"0.0042\" name=\"t_end#Value\"/></parameters></component>\n"
        "   <component typename=\"SignalStep\" name=\"Reset\"><parameters>\n"
        "    <parameter value=\"0\" name=\"y_0#Value\"/>\n"
        "    <parameter value=\"1\" name=\"y_A#Value\"/>\n"
        "    <parameter value=\"0.0072\" name=\"t_step#Value\"/></parameters></component>\n"
        "   <component typename=\"SignalSRlatch\" name=\"SR\"><parameters>\n"
        "    <parameter value=\"0\" name=\"setCond#Value\"/>\n"
        "    <parameter value=\"0\" name=\"resetCond#Value\"/>\n"
        "    <parameter value=\"0\" name=\"Qstate#Value\"/>\n"
        "    <parameter value=\"0.25\" name=\"notQstate#Value\"/></parameters></component>\n"
        "  </objects>\n  <connections>\n"
        "   <connect startcomponent=\"Set\" startport=\"out\" endcomponent=\"SR\" "
        "endport=\"setCond\"/>\n"
        "   <connect startcomponent=\"Reset\" startport=\"out\" endcomponent=\"SR\" "
        "endport=\"resetCond\"/>\n"
        "  </connections>\n </system>\n</hopsanmodelfile>\n";
    tmpdir t;
    ENSURE(tmp_make(&t));
    char p[PATH_MAX + 32];
    tmp_file(&t, "latch.hmf", p, sizeof p);
    ENSURE(spit(p, text));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    ENSURE_OK(hl_hmf_read(reg, p, d, &m, &info), d);
    ENSURE_OK(hl_model_init(m, NULL), d);
    ENSURE_OK(hl_model_run(m), d);
    long kq = hl_results_find(m, "SR.Q"), kn = hl_results_find(m, "SR.notQ");
    ENSURE(kq >= 0 && kn >= 0 && hl_results_nsamples(m) == 11);
    const double *q = hl_results_values(m, (size_t)kq), *nq = hl_results_values(m, (size_t)kn);
    /* samples at 0, 1, ..., 10 ms: the pulse is on at 2 and 3 ms (signal.pulse tests the
     * half-step time), the step from 8 ms (t >= t_step) */
    static const double want_q[11] = {0, 0, 1, 1, 1, 1, 1, 1, 0, 0, 0};
    for (size_t j = 0; j < 11; j++) {
        double want_nq = j == 0 ? 0.25 : 1.0 - want_q[j];
        if (q[j] != want_q[j] || nq[j] != want_nq)
            fprintf(stderr, "sample %zu: Q %g notQ %g, want %g %g\n", j, q[j], nq[j],
                    want_q[j], want_nq);
        ENSURE(q[j] == want_q[j] && nq[j] == want_nq);
    }
    char *out = NULL;
    ENSURE_OK(hl_hmf_resolve(info, "SR#Qstate#Value", &out, d), d);
    ENSURE(strcmp(out, "SR.Q") == 0);
    free(out);
    hl_hmf_info_free(info);
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    tmp_remove(&t);
    return 0;
}

/* Hopsan's SignalMax/SignalMin multi-port "in": the first connection goes to in1, the
 * second to in2; a third is an error naming the component. */
static int test_spread_ports(void)
{
    static const char head[] =
        "<?xml version=\"1.0\"?>\n<hopsanmodelfile hmfversion=\"0.4\">\n"
        " <system typename=\"Subsystem\" name=\"MaxMin\">\n"
        "  <simulationtime stop=\"0.01\" start=\"0\" timestep=\"0.001\"/>\n"
        "  <objects>\n"
        "   <component typename=\"SignalConstant\" name=\"Three\"><parameters>\n"
        "    <parameter value=\"3\" name=\"y#Value\"/></parameters></component>\n"
        "   <component typename=\"SignalConstant\" name=\"Five\"><parameters>\n"
        "    <parameter value=\"5\" name=\"y#Value\"/></parameters></component>\n"
        "   <component typename=\"SignalMax\" name=\"Max\"/>\n"
        "   <component typename=\"SignalMin\" name=\"Min\"/>\n"
        "  </objects>\n  <connections>\n"
        "   <connect startcomponent=\"Three\" startport=\"out\" endcomponent=\"Max\" "
        "endport=\"in\"/>\n"
        "   <connect startcomponent=\"Five\" startport=\"out\" endcomponent=\"Max\" "
        "endport=\"in\"/>\n"
        "   <connect startcomponent=\"Min\" startport=\"in\" endcomponent=\"Five\" "
        "endport=\"out\"/>\n"
        "   <connect startcomponent=\"Three\" startport=\"out\" endcomponent=\"Min\" "
        "endport=\"in\"/>\n";
    static const char third[] =
        "   <connect startcomponent=\"Five\" startport=\"out\" endcomponent=\"Max\" "
        "endport=\"in\"/>\n";
    static const char tail[] = "  </connections>\n </system>\n</hopsanmodelfile>\n";
    tmpdir t;
    ENSURE(tmp_make(&t));
    char p[PATH_MAX + 32], text[4096];
    tmp_file(&t, "maxmin.hmf", p, sizeof p);
    snprintf(text, sizeof text, "%s%s", head, tail);
    ENSURE(spit(p, text));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    ENSURE_OK(hl_hmf_read(reg, p, d, &m, &info), d);
    ENSURE_OK(hl_model_init(m, NULL), d);
    ENSURE_OK(hl_model_run(m), d);
    long kx = hl_results_find(m, "Max.out"), kn = hl_results_find(m, "Min.out");
    ENSURE(kx >= 0 && kn >= 0);
    size_t last = hl_results_nsamples(m) - 1;
    ENSURE(hl_results_values(m, (size_t)kx)[last] == 5.0);
    ENSURE(hl_results_values(m, (size_t)kn)[last] == 3.0);
    char *out = NULL;
    ENSURE_OK(hl_hmf_resolve(info, "Max#in#Value", &out, d), d);
    ENSURE(strcmp(out, "Max.in1") == 0);
    free(out);
    hl_hmf_info_free(info);
    hl_model_destroy(m);
    snprintf(text, sizeof text, "%s%s%s", head, third, tail);
    ENSURE(spit(p, text));
    hl_diag_clear(d);
    ENSURE(hl_hmf_read(reg, p, d, &m, NULL) == HL_ERR_CONNECT && !m);
    ENSURE(tk_diag_has(d, "connection 3 to 'Max.in'") && tk_diag_has(d, "maxmin.hmf"));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    tmp_remove(&t);
    return 0;
}

/* An external subsystem (external_path) with a parameter override. */
static int test_external_subsystem(void)
{
    tmpdir t;
    ENSURE(tmp_make(&t));
    char path[PATH_MAX], main_p[PATH_MAX + 32], sub_p[PATH_MAX + 32];
    model_path(path, sizeof path, "tank_fill.hmf");
    char *orig = slurp(path, NULL);
    ENSURE(orig);
    /* The subsystem file: a model whose top system holds the gain and two system ports. */
    static const char sub[] =
        "<?xml version=\"1.0\"?>\n<hopsanmodelfile hmfversion=\"0.4\">\n"
        " <system typename=\"Subsystem\" name=\"MeterFile\">\n"
        "  <simulationtime stop=\"1\" start=\"0\" timestep=\"1e-5\"\n"
        "   inherit_timestep=\"true\"/>\n"
        "  <parameters><parameter type=\"double\" value=\"1\" name=\"to_bar\"/></parameters>\n"
        "  <objects>\n"
        "   <component typename=\"SignalGain\" name=\"Gain\"><parameters>\n"
        "    <parameter value=\"to_bar\" name=\"k#Value\"/></parameters></component>\n"
        "   <systemport typename=\"HopsanGUIContainerPort\" name=\"In\"/>\n"
        "   <systemport typename=\"HopsanGUIContainerPort\" name=\"Out\"/>\n"
        "  </objects>\n"
        "  <connections>\n"
        "   <connect startcomponent=\"In\" startport=\"In\"\n"
        "    endcomponent=\"Gain\" endport=\"in\"/>\n"
        "   <connect startcomponent=\"Gain\" startport=\"out\"\n"
        "    endcomponent=\"Out\" endport=\"Out\"/>\n"
        "  </connections>\n </system>\n</hopsanmodelfile>\n";
    tmp_file(&t, "meter.hmf", sub_p, sizeof sub_p);
    ENSURE(spit(sub_p, sub));
    char *m1 = replace1(orig, "cqstype=\"S\" name=\"Meter\" locked=\"false\">",
                        "cqstype=\"S\" name=\"Meter\" external_path=\"meter.hmf\">");
    ENSURE(m1);
    /* The override in the referencing file: to_bar = 1e-5 (the file says 1). */
    tmp_file(&t, "main.hmf", main_p, sizeof main_p);
    ENSURE(spit(main_p, m1));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    ENSURE_OK(hl_hmf_read(reg, main_p, d, &m, &info), d);
    const hl_def_comp *meter = hl_def_find(hl_model_root_c(m), "Meter");
    ENSURE(meter && meter->sub && meter->sub->source);
    ENSURE(strstr(meter->sub->source, "meter.hmf"));
    ENSURE(hl_def_find(meter->sub, "Gain") != NULL);
    ENSURE_OK(hl_model_init(m, NULL), d);
    ENSURE_OK(hl_model_run(m), d);
    long kb = hl_results_find(m, "Meter.Gain.out");
    long kp = hl_results_find(m, "Pressure_Sensor.out");
    ENSURE(kb >= 0 && kp >= 0);
    size_t last = hl_results_nsamples(m) - 1;
    ENSURE_REL(hl_results_values(m, (size_t)kb)[last],
               1e-5 * hl_results_values(m, (size_t)kp)[last], 1e-12);
    hl_hmf_info_free(info);
    hl_model_destroy(m);
    /* The same file without its subsystem file: an error naming both. */
    unlink(sub_p);
    hl_diag_clear(d);
    ENSURE(hl_hmf_read(reg, main_p, d, &m, NULL) == HL_ERR_IO && !m);
    ENSURE(tk_diag_has(d, "meter.hmf") && tk_diag_has(d, "main.hmf"));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    free(orig);
    free(m1);
    tmp_remove(&t);
    return 0;
}

/* External subsystem files s0 .. s30, each naming the next twice (s30: one gain), 2^30
 * instances in 31 small files: refused at once, at the first system of s0 naming s1, with
 * the file and the limit; the last few files, within the limit, import whole. Counting
 * also limits a model without external files. */
static int test_external_bomb(void)
{
    tmpdir t;
    ENSURE(tmp_make(&t));
    char path[PATH_MAX + 32], text[1024];
    for (int i = 0; i <= 30; i++) {
        if (i < 30)
            snprintf(text, sizeof text,
                     "<hopsanmodelfile hmfversion=\"0.4\">\n"
                     "<system typename=\"Subsystem\" name=\"s%d\"><objects>\n"
                     "<system name=\"a\" external_path=\"s%d.hmf\"/>\n"
                     "<system name=\"b\" external_path=\"s%d.hmf\"/>\n"
                     "</objects></system></hopsanmodelfile>\n",
                     i, i + 1, i + 1);
        else
            snprintf(text, sizeof text,
                     "<hopsanmodelfile hmfversion=\"0.4\">\n"
                     "<system typename=\"Subsystem\" name=\"s30\"><objects>\n"
                     "<component typename=\"SignalGain\" name=\"k\"/>\n"
                     "</objects></system></hopsanmodelfile>\n");
        char name[32];
        snprintf(name, sizeof name, "s%d.hmf", i);
        tmp_file(&t, name, path, sizeof path);
        ENSURE(spit(path, text));
    }
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    ENSURE(reg);
    hl_model *m = NULL;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    tmp_file(&t, "s0.hmf", path, sizeof path);
    ENSURE(hl_hmf_read(reg, path, d, &m, NULL) == HL_ERR_LIMIT && !m);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double dt = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    fprintf(stderr, "2^30 instances in 31 .hmf files refused in %.3f ms\n", 1e3 * dt);
    /* before: not refused at all (no count); 1.8 GB and still expanding after 40 s */
    ENSURE(dt < 2.0);
    ENSURE(hl_diag_errors(d) == 1);
    ENSURE(tk_diag_has(d, "s0.hmf:3: component 'a': error: external subsystem 's1.hmf' expands "
                          "to more than the limit of 1000000 components and subsystems "
                          "(max_components)"));
    /* s27: 2 items + 2 * s28 (2 + 2 * s29 (2 + 2 * s30 (1))) = 22 instances; with a limit
     * of 21, a and its 10 are made, then b with its 10 would be 22 */
    hl_netlist_limits lim = hl_netlist_limits_default();
    lim.max_components = 21;
    tmp_file(&t, "s27.hmf", path, sizeof path);
    hl_diag_clear(d);
    ENSURE(hl_hmf_read_with_limits(reg, path, &lim, d, &m, NULL) == HL_ERR_LIMIT && !m);
    ENSURE(tk_diag_has(d, "s27.hmf:4: component 'b': error: external subsystem 's28.hmf' "
                          "expands to 10 components and subsystems, which with the 12 before "
                          "it are more than the limit of 21 (max_components)"));
    lim.max_components = 22;
    hl_diag_clear(d);
    ENSURE_OK(hl_hmf_read_with_limits(reg, path, &lim, d, &m, NULL), d);
    ENSURE(hl_def_find(hl_def_find(hl_model_root_c(m), "a")->sub, "b") != NULL);
    hl_model_destroy(m);
    /* components are counted without external files too: s30's one gain fits a limit of
     * 1; tank_fill.hmf's third component is one too many for 2 */
    tmp_file(&t, "s30.hmf", path, sizeof path);
    lim.max_components = 1;
    hl_diag_clear(d);
    ENSURE_OK(hl_hmf_read_with_limits(reg, path, &lim, d, &m, NULL), d);
    hl_model_destroy(m);
    model_path(path, sizeof path, "tank_fill.hmf");
    lim.max_components = 2;
    hl_diag_clear(d);
    ENSURE(hl_hmf_read_with_limits(reg, path, &lim, d, &m, NULL) == HL_ERR_LIMIT && !m);
    ENSURE(tk_diag_has(d, "the model has more than the limit of 2 components and subsystems"));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    tmp_remove(&t);
    return 0;
}

/* One bad variant of tank_fill.hmf: the import fails with `status`, a message naming the
 * file and containing `needle`. */
static int bad_variant(const char *from, const char *to, hl_status status, const char *needle)
{
    tmpdir t;
    ENSURE(tmp_make(&t));
    char path[PATH_MAX], bad[PATH_MAX + 32];
    model_path(path, sizeof path, "tank_fill.hmf");
    char *orig = slurp(path, NULL);
    ENSURE(orig);
    char *text = from ? replace1(orig, from, to) : strdup(to);
    ENSURE(text);
    tmp_file(&t, "bad.hmf", bad, sizeof bad);
    ENSURE(spit(bad, text));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    hl_model *m = NULL;
    hl_status s = hl_hmf_read(reg, bad, d, &m, NULL);
    if (s != status || m || !tk_diag_has(d, "bad.hmf") || !tk_diag_has(d, needle)) {
        fprintf(stderr, "status %s, expected %s; messages:\n", hl_status_name(s),
                hl_status_name(status));
        tk_print_diag(d);
    }
    ENSURE(s == status && !m);
    ENSURE(tk_diag_has(d, "bad.hmf") && tk_diag_has(d, needle));
    /* The command line says the same, exit 3. */
    if (getenv("HOPLITE_EXE")) {
        char outp[PATH_MAX + 32];
        tmp_file(&t, "out.xml", outp, sizeof outp);
        proc p;
        RUN_OK(p, 3, "import", bad, "-o", outp);
        ENSURE(strstr(p.err, "bad.hmf") && strstr(p.err, needle));
        ENSURE(access(outp, F_OK) != 0);
        proc_free(&p);
    }
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    free(orig);
    free(text);
    tmp_remove(&t);
    return 0;
}

static int test_bad_unknown_type(void)
{
    return bad_variant("typename=\"HydraulicTankC\"", "typename=\"HydraulicNoSuchTank\"",
                       HL_ERR_UNKNOWN_TYPE, "HydraulicNoSuchTank");
}

static int test_bad_missing_port(void)
{
    return bad_variant("startport=\"P2\" startcomponent=\"2_Orifice\"",
                       "startport=\"P7\" startcomponent=\"2_Orifice\"", HL_ERR_CONNECT, "P7");
}

static int test_bad_missing_component(void)
{
    return bad_variant("startcomponent=\"2_Orifice\"", "startcomponent=\"3_Orifice\"",
                       HL_ERR_CONNECT, "3_Orifice");
}

static int test_bad_number(void)
{
    return bad_variant("value=\"1e+009\"", "value=\"1e+0x9\"", HL_ERR_PARSE, "1e+0x9");
}

/* "5 V_half" is no Hopsan syntax, even though V_half exists (hoplite would take a name
 * after a number for a unit). */
static int test_bad_number_name(void)
{
    return bad_variant("value=\"2*V_half\"", "value=\"5 V_half\"", HL_ERR_PARSE,
                       "malformed number");
}

static int test_bad_unknown_sysparam(void)
{
    return bad_variant("value=\"2*V_half\"", "value=\"2*V_hlaf\"", HL_ERR_EXPR, "V_hlaf");
}

static int test_bad_unknown_param(void)
{
    return bad_variant("name=\"P_high\"", "name=\"P_higher\"", HL_ERR_UNKNOWN_NAME, "P_higher");
}

static int test_bad_malformed_xml(void)
{
    return bad_variant("</objects>", "</objectz>", HL_ERR_PARSE, "malformed XML");
}

static int test_bad_not_hopsan(void)
{
    return bad_variant(NULL, "<?xml version=\"1.0\"?>\n<model name=\"x\"/>\n", HL_ERR_PARSE,
                       "hopsanmodelfile");
}

static int test_bad_entity(void)
{
    return bad_variant("<hopsanmodelfile ",
                       "<!DOCTYPE hopsanmodelfile [<!ENTITY a \"aaaaaaaa\">\n"
                       "<!ENTITY b \"&a;&a;\">]>\n<hopsanmodelfile ",
                       HL_ERR_PARSE, "entities are not allowed");
}

static int test_bad_missing_file(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    hl_model *m = NULL;
    ENSURE(hl_hmf_read(reg, "no/such/model.hmf", d, &m, NULL) == HL_ERR_IO && !m);
    ENSURE(tk_diag_has(d, "no/such/model.hmf"));
    proc p;
    RUN_OK(p, 3, "import", "no/such/model.hmf", "-o", "never.xml");
    ENSURE(strstr(p.err, "no/such/model.hmf"));
    proc_free(&p);
    RUN_OK(p, 3, "run", "no/such/model.hmf");
    ENSURE(strstr(p.err, "no/such/model.hmf"));
    proc_free(&p);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* The mapping table stays consistent with the library: every hoplite type exists, every
 * renamed port and parameter and every fixed parameter exists in it, no Hopsan type twice. */
static int test_map_table(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    ENSURE(reg);
    int rows = 0;
    for (const hl_hmf_type *r = hl_hmf_types; r->hopsan; r++, rows++) {
        ENSURE(hl_hmf_type_find(r->hopsan) == r);
        if (!r->hoplite)
            continue;
        const hl_type *t = hl_registry_find(reg, r->hoplite);
        if (!t)
            fprintf(stderr, "%s -> %s: not in the library\n", r->hopsan, r->hoplite);
        ENSURE(t);
        for (const hl_hmf_rename *p = r->ports; p && p->hopsan; p++)
            ENSURE(hl_type_port_index(t, p->hoplite) >= 0);
        for (const hl_hmf_rename *p = r->params; p && p->hopsan; p++)
            ENSURE(hl_type_param_index(t, p->hoplite) >= 0);
        for (const char *const *sp = r->spread ? r->spread + 1 : NULL; sp && *sp; sp++)
            ENSURE(hl_type_port_index(t, *sp) >= 0);
        for (const char *const *f = r->set; f && *f; f++) {
            char name[64];
            const char *eq = strchr(*f, '=');
            ENSURE(eq && (size_t)(eq - *f) < sizeof name);
            memcpy(name, *f, (size_t)(eq - *f));
            name[eq - *f] = '\0';
            ENSURE(hl_type_param_index(t, name) >= 0);
        }
    }
    ENSURE(rows > 30);
    ENSURE(strcmp(hl_hmf_var_name("hydraulic", "Pressure"), "p") == 0);
    ENSURE(strcmp(hl_hmf_var_name("mechanic", "Position"), "x") == 0);
    ENSURE(hl_hmf_var_name("hydraulic", "Position") == NULL);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* Settings of the shared models: a start before 0 with logging from 0, and the very old
 * `logsamples` attribute on <system>. */
static int test_settings(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    char p[PATH_MAX];
    hl_model *m = NULL;
    snprintf(p, sizeof p, "%s/hydraulic-fixed-displacement-pump-test/model.hmf", cases_dir());
    ENSURE_OK(hl_hmf_read(reg, p, d, &m, NULL), d);
    const hl_sim_settings *st = hl_model_settings_c(m);
    ENSURE(st->start == -5.0 && st->stop == 10.0 && st->step == 0.001 && st->samples == 2048);
    ENSURE(st->has_log_start && st->log_start == 0.0);
    hl_model_destroy(m);
    snprintf(p, sizeof p, "%s/variable-pump-with-pressure-control/model.hmf", cases_dir());
    ENSURE_OK(hl_hmf_read(reg, p, d, &m, NULL), d);
    st = hl_model_settings_c(m);
    ENSURE(st->samples == 2048 && st->stop == 3.0 && !st->has_log_start);
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* ---------------------------------------------------- the shared Hopsan cases ---- */

/* The shared cases this suite expects (../shared/hopsan-validation, README.md): the 19 with
 * a case.hvc and the 2 with a model only. Pinned, so that a case that stops importing (a row
 * lost from the type map, a folder gone) fails the tests that count them instead of being
 * reported as "not run". */
static const char *const SHARED_HVC_CASES[] = {
    "bouncing-ball",
    "hydraulic-22-on-off-valve-test",
    "hydraulic-22-valve-test",
    "hydraulic-32-on-off-valve-test",
    "hydraulic-42-on-off-valve-test",
    "hydraulic-43-load-sensing-valve-test",
    "hydraulic-43-valve-test",
    "hydraulic-ackumulator-test",
    "hydraulic-cylinder-q-test",
    "hydraulic-cylinder-q-test-2",
    "hydraulic-fixed-displacement-pump-test",
    "hydraulic-line-test",
    "hydraulic-pilot-controlled-check-valve",
    "hydraulic-variable-displacement-pump-test",
    "load-sensing-system",
    "pressure-controlled-pump-simple",
    "pressure-relief-valve-characteristics",
    "sub-system-example",
    "variable-pump-with-pressure-control",
    NULL,
};
static const char *const SHARED_MODEL_ONLY[] = {"dynamic-pressure-feedback", "position-servo",
                                                NULL};

static int listed(const char *const *list, const char *name)
{
    for (int i = 0; list[i]; i++)
        if (strcmp(list[i], name) == 0)
            return 1;
    return 0;
}

static int count_of(const char *const *list)
{
    int n = 0;
    while (list[n])
        n++;
    return n;
}

typedef struct case_list {
    char names[64][128];
    int n;
} case_list;

static int list_cases(case_list *cl)
{
    cl->n = 0;
    DIR *d = opendir(cases_dir());
    if (!d)
        return 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL && cl->n < 64) {
        if (e->d_name[0] == '.')
            continue;
        char p[PATH_MAX];
        snprintf(p, sizeof p, "%s/%s/model.hmf", cases_dir(), e->d_name);
        if (access(p, R_OK) == 0)
            snprintf(cl->names[cl->n++], sizeof cl->names[0], "%.127s", e->d_name);
    }
    closedir(d);
    /* exactly the expected cases: a folder lost or added must be noticed here */
    int ok = cl->n == count_of(SHARED_HVC_CASES) + count_of(SHARED_MODEL_ONLY);
    for (int i = 0; i < cl->n; i++)
        if (!listed(SHARED_HVC_CASES, cl->names[i]) && !listed(SHARED_MODEL_ONLY, cl->names[i])) {
            fprintf(stderr, "unexpected shared case %s\n", cl->names[i]);
            ok = 0;
        }
    if (!ok) {
        fprintf(stderr, "%s holds %d cases, expected the %d pinned in test_import.c\n",
                cases_dir(), cl->n, count_of(SHARED_HVC_CASES) + count_of(SHARED_MODEL_ONLY));
        return 0;
    }
    /* sorted, for a stable report */
    for (int i = 1; i < cl->n; i++)
        for (int j = i; j > 0 && strcmp(cl->names[j - 1], cl->names[j]) > 0; j--) {
            char tmp[128];
            memcpy(tmp, cl->names[j], sizeof tmp);
            memcpy(cl->names[j], cl->names[j - 1], sizeof tmp);
            memcpy(cl->names[j - 1], tmp, sizeof tmp);
        }
    return cl->n > 0;
}

/* Collect the component typenames of an hmf file (all systems) that have no hoplite
 * counterpart in `reg`, into buf (space-separated); returns their count. */
static int missing_types(const char *hmf, const hl_registry *reg, char *buf, size_t n)
{
    buf[0] = '\0';
    xmlDocPtr doc = xmlReadFile(hmf, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR);
    if (!doc)
        return -1;
    int count = 0;
    const xmlNode *stack[256];
    int sp = 0;
    stack[sp++] = xmlDocGetRootElement(doc);
    while (sp > 0) {
        const xmlNode *x = stack[--sp];
        for (const xmlNode *c = x->children; c; c = c->next) {
            if (c->type != XML_ELEMENT_NODE || strcmp((const char *)c->name, "hopsangui") == 0)
                continue;
            if (strcmp((const char *)c->name, "component") == 0) {
                xmlChar *tn = xmlGetProp(c, (const xmlChar *)"typename");
                const hl_hmf_type *map = tn ? hl_hmf_type_find((const char *)tn) : NULL;
                int ok = map && (!map->hoplite || hl_registry_find(reg, map->hoplite));
                if (!ok && tn && !strstr(buf, (const char *)tn)) {
                    size_t k = strlen(buf);
                    snprintf(buf + k, n - k, "%s%s", k ? " " : "", (const char *)tn);
                    count++;
                }
                xmlFree(tn);
                continue;
            }
            if (sp < 256)
                stack[sp++] = c;
        }
    }
    xmlFreeDoc(doc);
    return count;
}

/* Every pinned shared model imports (an unmapped type fails the test, naming it; the
 * messages for unmapped types are tested by bad_unknown_type). */
static int test_shared_import(void)
{
    case_list cl;
    ENSURE(list_cases(&cl));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    int imported = 0;
    for (int i = 0; i < cl.n; i++) {
        char hmf[PATH_MAX], miss[2048];
        snprintf(hmf, sizeof hmf, "%s/%s/model.hmf", cases_dir(), cl.names[i]);
        int nm = missing_types(hmf, reg, miss, sizeof miss);
        ENSURE(nm >= 0);
        hl_diag_clear(d);
        hl_model *m = NULL;
        hl_status s = hl_hmf_read(reg, hmf, d, &m, NULL);
        if (nm == 0) {
            if (s != HL_OK)
                tk_print_diag(d);
            ENSURE(s == HL_OK && m);
            imported++;
            printf("imports: %s\n", cl.names[i]);
            hl_model_destroy(m);
            continue;
        }
        /* a pinned case must import: an unmapped type is a lost case, not "not run" */
        fprintf(stderr, "%s: types without a hoplite counterpart: %s\n", cl.names[i], miss);
        tk_print_diag(d);
        hl_model_destroy(m);
        ENSURE(0 && "every shared model imports");
    }
    printf("%d of %d shared models import\n", imported, cl.n);
    ENSURE(imported == count_of(SHARED_HVC_CASES) + count_of(SHARED_MODEL_ONLY));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* Shared cases whose types all map but whose results do not yet match Hopsan's (the
 * components, not the import: see docs/import.md, "Validation status"). They are asserted
 * to FAIL, so that a fix shows up here and the list is updated. */
static const char *const KNOWN_FAIL[] = {NULL};

static int known_fail(const char *name)
{
    for (int i = 0; KNOWN_FAIL[i]; i++)
        if (strcmp(KNOWN_FAIL[i], name) == 0)
            return 1;
    return 0;
}

/* Every shared model that imports, written as a netlist and read back, runs to the same
 * bytes as the imported model itself. */
static int test_shared_netlist_same(void)
{
    case_list cl;
    ENSURE(list_cases(&cl));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    int n = 0;
    for (int i = 0; i < cl.n; i++) {
        char hmf[PATH_MAX], miss[2048];
        snprintf(hmf, sizeof hmf, "%s/%s/model.hmf", cases_dir(), cl.names[i]);
        if (missing_types(hmf, reg, miss, sizeof miss) != 0)
            continue;
        ENSURE(runs_same_as_netlist(reg, hmf, d, 1, 101) == 0);
        n++;
    }
    printf("%d shared models run the same from the written netlist\n", n);
    ENSURE(n > 0);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* Every pinned shared case with a case.hvc: `hoplite validate` passes (exit 1 for the
 * KNOWN_FAIL cases); a case whose types no longer all map fails the test. */
static int test_shared_validate(void)
{
    case_list cl;
    ENSURE(list_cases(&cl));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    int passed = 0, cases = 0;
    for (int i = 0; i < cl.n; i++) {
        char hvc[PATH_MAX], hmf[PATH_MAX], miss[2048];
        snprintf(hvc, sizeof hvc, "%s/%s/case.hvc", cases_dir(), cl.names[i]);
        snprintf(hmf, sizeof hmf, "%s/%s/model.hmf", cases_dir(), cl.names[i]);
        /* a case.hvc in exactly the pinned SHARED_HVC_CASES */
        ENSURE((access(hvc, R_OK) == 0) == listed(SHARED_HVC_CASES, cl.names[i]));
        if (!listed(SHARED_HVC_CASES, cl.names[i]))
            continue;
        cases++;
        int nm = missing_types(hmf, reg, miss, sizeof miss);
        proc p;
        if (nm == 0 && known_fail(cl.names[i])) {
            RUN_OK(p, 1, "validate", hvc);
            ENSURE(strstr(p.out, "FAIL  "));
            printf("KNOWN FAIL %s\n%s", cl.names[i], p.out);
        } else if (nm == 0) {
            RUN_OK(p, 0, "validate", hvc);
            passed++;
            printf("PASS %s\n%s", cl.names[i], p.out);
        } else {
            /* a pinned case whose types no longer all map is a lost case: fail */
            fprintf(stderr, "%s: types without a hoplite counterpart: %s\n", cl.names[i],
                    miss);
            ENSURE(0 && "every shared validation case runs");
        }
        proc_free(&p);
    }
    printf("%d of %d shared validation cases pass\n", passed, cases);
    ENSURE(cases == count_of(SHARED_HVC_CASES));
    ENSURE(passed + count_of(KNOWN_FAIL) == cases);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* The shared models without reference data import and run to completion. */
static int test_shared_run(void)
{
    static const char *const models[] = {"position-servo", "dynamic-pressure-feedback", NULL};
    for (int i = 0; models[i]; i++) {
        char hmf[PATH_MAX];
        snprintf(hmf, sizeof hmf, "%s/%s/model.hmf", cases_dir(), models[i]);
        proc p;
        RUN_OK(p, 0, "run", hmf);
        ENSURE(strstr(p.out, "steps    30000\n"));
        ENSURE(!strstr(p.out, "INCOMPLETE"));
        proc_free(&p);
    }
    return 0;
}

/* -------------------------------------------------------------- the validator ---- */

static size_t occurrences(const char *hay, const char *needle)
{
    size_t n = 0;
    for (const char *q = hay; (q = strstr(q, needle)) != NULL; q += strlen(needle))
        n++;
    return n;
}

/* The run is made three times; a warning of the run (Hopsan's Q-type cylinder test leaves
 * its stroke in the first millisecond) is said once, not once per run. */
static int test_validate_messages_once(void)
{
    char hvc[PATH_MAX];
    snprintf(hvc, sizeof hvc, "%s/hydraulic-cylinder-q-test/case.hvc", cases_dir());
    proc p;
    RUN_OK(p, 0, "validate", hvc);
    ENSURE(occurrences(p.err, "is outside the stroke") == 1);
    ENSURE(strstr(p.out, "identical results"));
    proc_free(&p);
    return 0;
}

static int test_validate_tank_fill(void)
{
    char hvc[PATH_MAX];
    model_path(hvc, sizeof hvc, "tank_fill.hvc");
    proc p;
    RUN_OK(p, 0, "validate", hvc);
    ENSURE(strstr(p.out, "PASS  Meter$Gain#out#Value (Meter.Gain.out)"));
    ENSURE(strstr(p.out, "PASS  p_vol (Hydraulic_Volume.P1.p)"));
    ENSURE(strstr(p.out, "identical results"));
    ENSURE(!strstr(p.out, "FAIL"));
    proc_free(&p);
    model_path(hvc, sizeof hvc, "tank_fill_v01.hvc");
    RUN_OK(p, 0, "validate", "--json", hvc);
    ENSURE(strstr(p.out, "\"format\":\"hoplite-validation\""));
    ENSURE(strstr(p.out, "\"hvcversion\":\"0.1\""));
    ENSURE(strstr(p.out, "\"pass\":true"));
    ENSURE(strstr(p.out, "\"hoplite\":\"Hydraulic_Volume.P2.p\""));
    ENSURE(strstr(p.out, "\"consistent\":true"));
    ENSURE(strstr(p.out, "\"rel_error\":"));
    proc_free(&p);
    return 0;
}

/* Copy the reference file src to dst with each row written once per scale in turn, every
 * value column (not column 0, the time) multiplied by that scale; *ncols is the columns of
 * one copy (the same in every row, else the copy fails). */
static int scale_reference(const char *src, const char *dst, const double *scales,
                           int nscales, int *ncols)
{
    FILE *in = fopen(src, "r"), *out = fopen(dst, "w");
    ENSURE(in && out);
    char line[65536];
    *ncols = -1;
    while (fgets(line, sizeof line, in)) {
        for (int k = 0; k < nscales; k++) {
            char *p = line;
            int col = 0;
            while (*p && *p != '\n') {
                char *end;
                double v = strtod(p, &end);
                if (end == p)
                    break;
                fprintf(out, "%s%.17g", col || k ? "," : "", col ? v * scales[k] : v);
                col++;
                p = end;
                while (*p == ' ' || *p == ',')
                    p++;
            }
            if (col == 0)
                break; /* a blank line stays blank */
            ENSURE(*ncols < 0 || col == *ncols);
            *ncols = col;
        }
        fputc('\n', out);
    }
    fclose(in);
    fclose(out);
    return 0;
}

/* Copy a case (model, hvc, reference files) into t with every value column (not column
 * 0, the time) of its reference scaled by `scale`. */
static int copy_case_scaled(const char *dir, const char *hvc_name, const char *const *refs,
                            const char *const *others, double scale, const tmpdir *t)
{
    char src[PATH_MAX + 64], dst[PATH_MAX + 64];
    for (int i = 0; others[i]; i++) {
        snprintf(src, sizeof src, "%s/%s", dir, others[i]);
        tmp_file(t, others[i], dst, sizeof dst);
        char *text = slurp(src, NULL);
        ENSURE(text && spit(dst, text));
        free(text);
    }
    (void)hvc_name;
    for (int i = 0; refs[i]; i++) {
        snprintf(src, sizeof src, "%s/%s", dir, refs[i]);
        tmp_file(t, refs[i], dst, sizeof dst);
        int ncols;
        ENSURE(scale_reference(src, dst, &scale, 1, &ncols) == 0);
    }
    return 0;
}

static const xmlNode *child_elem(const xmlNode *x, const char *name)
{
    for (const xmlNode *c = x ? x->children : NULL; c; c = c->next)
        if (c->type == XML_ELEMENT_NODE && strcmp((const char *)c->name, name) == 0)
            return c;
    return NULL;
}

/* Collect the <variable> elements with a <column> below x. */
static void collect_variables(xmlNode *x, xmlNode **vars, int *n, int max)
{
    for (xmlNode *c = x->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE)
            continue;
        if (strcmp((const char *)c->name, "variable") == 0 && child_elem(c, "column")) {
            if (*n < max)
                vars[*n] = c;
            (*n)++;
        } else {
            collect_variables(c, vars, n, max);
        }
    }
}

/* Copy the case dir/case.hvc (hvc 0.1 or 0.2) and its model into t with every compared
 * variable checked twice in one validation: first against its reference scaled by
 * scales[0], then (a copy of the <variable>, right after it) scaled by scales[1]. Each
 * reference file gets both scaled copies side by side in one row, and the copy's <column>
 * points into the second. One run of the model checks both scales. *nvars: the variables
 * of the original case. */
static int copy_case_two_scales(const char *dir, const double scales[2], const tmpdir *t,
                                int *nvars)
{
    char src[PATH_MAX + 64], dst[PATH_MAX + 64];
    ENSURE(snprintf(src, sizeof src, "%s/model.hmf", dir) < (int)sizeof src);
    tmp_file(t, "model.hmf", dst, sizeof dst);
    char *text = slurp(src, NULL);
    ENSURE(text && spit(dst, text));
    free(text);
    ENSURE(snprintf(src, sizeof src, "%s/case.hvc", dir) < (int)sizeof src);
    xmlDocPtr doc = xmlReadFile(src, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR);
    ENSURE(doc);
    xmlNode *vars[256];
    int n = 0;
    collect_variables(xmlDocGetRootElement(doc), vars, &n, 256);
    ENSURE(n > 0 && n <= 256);
    char names[8][256];
    int cols[8], nfiles = 0;
    for (int i = 0; i < n; i++) {
        /* hvc 0.1: the variable's <csvfile>; 0.2: its <validation>'s <hvdfile> */
        const xmlNode *f = child_elem(vars[i], "csvfile");
        for (const xmlNode *up = vars[i]->parent; !f && up; up = up->parent)
            if (up->type == XML_ELEMENT_NODE && strcmp((const char *)up->name, "validation") == 0)
                f = child_elem(up, "hvdfile");
        ENSURE(f);
        xmlChar *fname = xmlNodeGetContent(f);
        ENSURE(fname && !strchr((const char *)fname, '/'));
        int k = 0;
        while (k < nfiles && strcmp(names[k], (const char *)fname) != 0)
            k++;
        if (k == nfiles) {
            ENSURE(nfiles < 8);
            snprintf(names[k], sizeof names[k], "%s", (const char *)fname);
            ENSURE(snprintf(src, sizeof src, "%s/%s", dir, names[k]) < (int)sizeof src);
            tmp_file(t, names[k], dst, sizeof dst);
            ENSURE(scale_reference(src, dst, scales, 2, &cols[k]) == 0 && cols[k] > 1);
            nfiles++;
        }
        xmlFree(fname);
        xmlNode *copy = xmlCopyNode(vars[i], 1);
        ENSURE(copy);
        xmlNode *col = (xmlNode *)child_elem(copy, "column");
        xmlChar *ctext = xmlNodeGetContent(col);
        char colbuf[32];
        snprintf(colbuf, sizeof colbuf, "%d", atoi((const char *)ctext) + cols[k]);
        xmlFree(ctext);
        xmlNodeSetContent(col, (const xmlChar *)colbuf);
        ENSURE(xmlAddNextSibling(vars[i], copy));
    }
    tmp_file(t, "case.hvc", dst, sizeof dst);
    ENSURE(xmlSaveFile(dst, doc) > 0);
    xmlFreeDoc(doc);
    *nvars = n;
    return 0;
}

/* The tolerance rule, |1 - sim/ref| > tolerance fails (0.01 in every case here): with its
 * reference scaled by 1.015 a case must fail (|1 - 1/1.015| = 0.0148), scaled by 1.005 it
 * must still pass (0.0050 plus the case's own error, at most 9.6e-4). A rule with twice the
 * tolerance passes the first, one with half of it fails the second for tank_fill and
 * pressure-relief-valve-characteristics. */
static const double SCALE_FAILS = 1.015, SCALE_PASSES = 1.005;

static int test_validate_scaled_fails(void)
{
    /* The analytic tank-fill case, both file formats. */
    tmpdir t;
    static const char *const refs[] = {"tank_fill.hvd", "tank_fill.csv", NULL};
    static const char *const others[] = {"tank_fill.hmf", "tank_fill.hvc", "tank_fill_v01.hvc",
                                         NULL};
    char hvc[PATH_MAX + 32];
    proc p;
    ENSURE(tmp_make(&t));
    ENSURE(copy_case_scaled(models_dir(), NULL, refs, others, SCALE_FAILS, &t) == 0);
    tmp_file(&t, "tank_fill.hvc", hvc, sizeof hvc);
    RUN_OK(p, 1, "validate", hvc);
    ENSURE(strstr(p.out, "FAIL  Meter$Gain#out#Value") && !strstr(p.out, "PASS"));
    proc_free(&p);
    tmp_file(&t, "tank_fill_v01.hvc", hvc, sizeof hvc);
    RUN_OK(p, 1, "validate", "--json", hvc);
    ENSURE(strstr(p.out, "\"pass\":false"));
    proc_free(&p);
    tmp_remove(&t);
    ENSURE(tmp_make(&t));
    ENSURE(copy_case_scaled(models_dir(), NULL, refs, others, SCALE_PASSES, &t) == 0);
    tmp_file(&t, "tank_fill.hvc", hvc, sizeof hvc);
    RUN_OK(p, 0, "validate", hvc);
    ENSURE(!strstr(p.out, "FAIL"));
    proc_free(&p);
    tmp_file(&t, "tank_fill_v01.hvc", hvc, sizeof hvc);
    RUN_OK(p, 0, "validate", "--json", hvc);
    ENSURE(strstr(p.out, "\"pass\":true"));
    proc_free(&p);
    tmp_remove(&t);

    /* Every pinned shared case (less the KNOWN_FAIL ones) fails at the one scale and passes
     * at the other, every variable of it: the validation lists each variable twice,
     * FAIL then PASS. */
    case_list cl;
    ENSURE(list_cases(&cl));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = make_registry(d);
    static const double scales[2] = {SCALE_FAILS, SCALE_PASSES};
    int scaled = 0;
    for (int i = 0; i < cl.n; i++) {
        char dir[PATH_MAX], hmf[PATH_MAX + 16], miss[2048], hvcp[PATH_MAX + 16];
        snprintf(dir, sizeof dir, "%s/%s", cases_dir(), cl.names[i]);
        snprintf(hmf, sizeof hmf, "%s/model.hmf", dir);
        snprintf(hvcp, sizeof hvcp, "%s/case.hvc", dir);
        ENSURE((access(hvcp, R_OK) == 0) == listed(SHARED_HVC_CASES, cl.names[i]));
        if (!listed(SHARED_HVC_CASES, cl.names[i]))
            continue;
        ENSURE(missing_types(hmf, reg, miss, sizeof miss) == 0);
        if (known_fail(cl.names[i]))
            continue;
        int nvars = 0;
        ENSURE(tmp_make(&t));
        ENSURE(copy_case_two_scales(dir, scales, &t, &nvars) == 0);
        tmp_file(&t, "case.hvc", hvc, sizeof hvc);
        RUN_OK(p, 1, "validate", hvc);
        ENSURE(strstr(p.out, "identical results"));
        /* the verdict lines, in the order of the variables: FAIL, PASS, FAIL, PASS, ... */
        int k = 0;
        for (const char *line = p.out; line && *line; line = strchr(line, '\n'), line += !!line) {
            int fail = strncmp(line, "FAIL  ", 6) == 0, pass = strncmp(line, "PASS  ", 6) == 0;
            if (!fail && !pass)
                continue;
            if (fail != (k % 2 == 0))
                show(&p);
            ENSURE(fail == (k % 2 == 0));
            k++;
        }
        ENSURE(k == 2 * nvars);
        proc_free(&p);
        tmp_remove(&t);
        printf("%d variables fail scaled by %g, pass scaled by %g: %s\n", nvars, SCALE_FAILS,
               SCALE_PASSES, cl.names[i]);
        scaled++;
    }
    ENSURE(scaled + count_of(KNOWN_FAIL) == count_of(SHARED_HVC_CASES));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* A run that fails midway (a division by zero stops hoplite's run, as a NaN or Inf would)
 * fails the case, exit 1, with the reason. */
static int test_validate_nan(void)
{
    static const char hmf_text[] =
        "<?xml version=\"1.0\"?>\n<hopsanmodelfile hmfversion=\"0.4\">\n"
        " <system typename=\"Subsystem\" name=\"DivZero\">\n"
        "  <simulationtime stop=\"1\" start=\"0\" timestep=\"0.001\"/>\n"
        "  <simulationlogsettings numsamples=\"11\" starttime=\"0\"/>\n"
        "  <objects>\n"
        "   <component typename=\"SignalConstant\" name=\"One\"><parameters>\n"
        "    <parameter value=\"1\" name=\"y#Value\"/></parameters></component>\n"
        "   <component typename=\"SignalStep\" name=\"Drop\"><parameters>\n"
        "    <parameter value=\"1\" name=\"y_0#Value\"/>\n"
        "    <parameter value=\"-1\" name=\"y_A#Value\"/>\n"
        "    <parameter value=\"0.5\" name=\"t_step#Value\"/></parameters></component>\n"
        "   <component typename=\"SignalDivide\" name=\"Div\"/>\n"
        "  </objects>\n"
        "  <connections>\n"
        "   <connect startcomponent=\"One\" startport=\"out\"\n"
        "    endcomponent=\"Div\" endport=\"in1\"/>\n"
        "   <connect startcomponent=\"Drop\" startport=\"out\"\n"
        "    endcomponent=\"Div\" endport=\"in2\"/>\n"
        "  </connections>\n </system>\n</hopsanmodelfile>\n";
    static const char hvc_text[] =
        "<?xml version=\"1.0\"?>\n<hopsanvalidationconfiguration hvcversion=\"0.2\">\n"
        " <validation><modelfile>div.hmf</modelfile><hvdfile>div.hvd</hvdfile>\n"
        "  <variable name=\"Div#out#Value\"><column>1</column></variable>\n"
        " </validation>\n</hopsanvalidationconfiguration>\n";
    tmpdir t;
    ENSURE(tmp_make(&t));
    char p1[PATH_MAX + 32], p2[PATH_MAX + 32], p3[PATH_MAX + 32];
    tmp_file(&t, "div.hmf", p1, sizeof p1);
    tmp_file(&t, "div.hvc", p2, sizeof p2);
    tmp_file(&t, "div.hvd", p3, sizeof p3);
    ENSURE(spit(p1, hmf_text) && spit(p2, hvc_text) && spit(p3, "0, 1\n1, 1\n"));
    proc p;
    RUN_OK(p, 1, "validate", p2);
    ENSURE(strstr(p.err, "stopped before the stop time") && strstr(p.err, "division by zero"));
    ENSURE(strstr(p.out, "INCOMPLETE: the run stopped at t = 0.5"));
    ENSURE(strstr(p.out, "FAIL  Div"));
    proc_free(&p);
    RUN_OK(p, 1, "validate", "--json", p2);
    ENSURE(strstr(p.out, "\"complete\":false") && strstr(p.out, "\"pass\":false"));
    proc_free(&p);
    tmp_remove(&t);
    return 0;
}

/* Bad validation inputs: each exits 3 with a message naming the file. */
/* validate's consistency rule: the three runs (1 thread, 1 thread again, 2 threads) must
 * log bit-identical results. test.run_counter (plugin/run_counter.c) outputs 1 during the
 * first `same` initialisations of the process and 2 after: same = 1 makes run 2 differ,
 * same = 2 only run 3 (the 2-thread run); run 1 matches the reference in every case, so
 * only the consistency rule can fail it. same = 3 passes. `differ` is the run reported
 * ("run 2 (1 threads)"), NULL for none. */
static int validate_counter(int same, const char *differ)
{
    const char *plugin = getenv("HOPLITE_RUN_COUNTER");
    ENSURE(plugin && *plugin);
    tmpdir t;
    ENSURE(tmp_make(&t));
    char model[PATH_MAX + 32], hvc[PATH_MAX + 32], hvd[PATH_MAX + 32], text[1024];
    tmp_file(&t, "model.xml", model, sizeof model);
    tmp_file(&t, "case.hvc", hvc, sizeof hvc);
    tmp_file(&t, "ref.hvd", hvd, sizeof hvd);
    snprintf(text, sizeof text,
             "<model name=\"drift\" version=\"1\">\n"
             " <simulation start=\"0\" stop=\"0.01\" step=\"0.001\" samples=\"11\"/>\n"
             " <component type=\"test.run_counter\" name=\"counter\">\n"
             "  <param name=\"same\" value=\"%d\"/>\n"
             " </component>\n"
             "</model>\n",
             same);
    ENSURE(spit(model, text));
    ENSURE(spit(hvc, "<?xml version=\"1.0\"?>\n"
                     "<hopsanvalidationconfiguration hvcversion=\"0.2\">\n"
                     " <validation><modelfile>model.xml</modelfile><hvdfile>ref.hvd</hvdfile>\n"
                     "  <variable name=\"counter.out\"><column>1</column>"
                     "<tolerance>0.01</tolerance></variable>\n"
                     " </validation>\n</hopsanvalidationconfiguration>\n"));
    ENSURE(spit(hvd, "0, 1\n0.01, 1\n"));
    int want = differ ? 1 : 0;
    proc p;
    RUN_OK(p, want, "--plugin", plugin, "validate", hvc);
    ENSURE(strstr(p.out, "PASS  counter.out") && !strstr(p.out, "FAIL"));
    if (!differ) {
        ENSURE(strstr(p.out, "identical results") && !strstr(p.out, "RESULTS DIFFER"));
        ENSURE(!strstr(p.err, "differs"));
    } else {
        char msg[128];
        snprintf(msg, sizeof msg, "%s differs from run 1 in 'counter.out' at t = 0 s", differ);
        ENSURE(strstr(p.out, "RESULTS DIFFER"));
        if (!strstr(p.err, msg))
            show(&p);
        ENSURE(strstr(p.err, msg));
    }
    proc_free(&p);
    RUN_OK(p, want, "--plugin", plugin, "validate", "--json", hvc);
    ENSURE(strstr(p.out, differ ? "\"consistent\":false" : "\"consistent\":true"));
    ENSURE(strstr(p.out, differ ? "\"pass\":false" : "\"pass\":true"));
    proc_free(&p);
    tmp_remove(&t);
    return 0;
}

static int test_validate_inconsistent(void)
{
    ENSURE(validate_counter(3, NULL) == 0);
    ENSURE(validate_counter(1, "run 2 (1 threads)") == 0);
    ENSURE(validate_counter(2, "run 3 (2 threads)") == 0);
    return 0;
}

static int test_validate_bad(void)
{
    tmpdir t;
    ENSURE(tmp_make(&t));
    static const char *const refs[] = {"tank_fill.hvd", NULL};
    static const char *const others[] = {"tank_fill.hmf", "tank_fill.hvc", NULL};
    ENSURE(copy_case_scaled(models_dir(), NULL, refs, others, 1.0, &t) == 0);
    char hvc[PATH_MAX + 32], hmf[PATH_MAX + 32], hvd[PATH_MAX + 32];
    tmp_file(&t, "tank_fill.hvc", hvc, sizeof hvc);
    tmp_file(&t, "tank_fill.hmf", hmf, sizeof hmf);
    tmp_file(&t, "tank_fill.hvd", hvd, sizeof hvd);
    char *good = slurp(hvc, NULL), *model = slurp(hmf, NULL);
    ENSURE(good && model);
    proc p;

    RUN_OK(p, 3, "validate", "no/such/case.hvc");
    ENSURE(strstr(p.err, "no/such/case.hvc"));
    proc_free(&p);

    static const char *const edits[][3] = {
        /* from, to, expected text in the message */
        {"hvcversion=\"0.2\"", "hvcversion=\"0.9\"", "0.9"},
        {"</validation>", "</validatio>", "malformed XML"},
        {"<column>2</column>", "<column>two</column>", "two"},
        {"<column>2</column>", "<column>7</column>", "column 7"},
        {"<hvdfile>tank_fill.hvd</hvdfile>", "<hvdfile>nosuch.hvd</hvdfile>", "nosuch.hvd"},
        {"<modelfile>tank_fill.hmf</modelfile>", "<modelfile>nosuch.hmf</modelfile>",
         "nosuch.hmf"},
        {"name=\"p_vol\"", "name=\"Nosuch#P1#Pressure\"", "Nosuch#P1#Pressure"},
    };
    for (size_t i = 0; i < sizeof edits / sizeof edits[0]; i++) {
        char *text = replace1(good, edits[i][0], edits[i][1]);
        ENSURE(text && spit(hvc, text));
        free(text);
        RUN_OK(p, 3, "validate", hvc);
        if (!strstr(p.err, edits[i][2]) || (!strstr(p.err, "tank_fill.hvc") &&
                                             !strstr(p.err, "nosuch")))
            show(&p);
        ENSURE(strstr(p.err, edits[i][2]));
        ENSURE(strstr(p.err, "tank_fill.hvc") || strstr(p.err, "nosuch"));
        proc_free(&p);
    }
    /* A malformed reference file names that file and its line. */
    ENSURE(spit(hvc, good));
    ENSURE(spit(hvd, "0, 1, 2\n0.1, x, 3\n"));
    RUN_OK(p, 3, "validate", hvc);
    ENSURE(strstr(p.err, "tank_fill.hvd:2"));
    proc_free(&p);
    char orig_hvd[PATH_MAX];
    model_path(orig_hvd, sizeof orig_hvd, "tank_fill.hvd");
    char *hvd_text = slurp(orig_hvd, NULL);
    ENSURE(hvd_text && spit(hvd, hvd_text));
    free(hvd_text);
    /* An unknown Hopsan type in the model: exit 3 naming the type and the model. */
    char *bad = replace1(model, "typename=\"HydraulicTankC\"", "typename=\"HydraulicFooC\"");
    ENSURE(bad && spit(hmf, bad));
    RUN_OK(p, 3, "validate", hvc);
    ENSURE(strstr(p.err, "HydraulicFooC") && strstr(p.err, "tank_fill.hmf"));
    proc_free(&p);
    free(bad);
    free(good);
    free(model);
    tmp_remove(&t);
    return 0;
}

/* ---------------------------------------------------------- the command line ---- */

static int test_cli_import_and_run(void)
{
    tmpdir t;
    ENSURE(tmp_make(&t));
    char hmf[PATH_MAX], xml[PATH_MAX + 32], j1[PATH_MAX + 32], j2[PATH_MAX + 32];
    model_path(hmf, sizeof hmf, "tank_fill.hmf");
    tmp_file(&t, "tank.xml", xml, sizeof xml);
    tmp_file(&t, "a.csv", j1, sizeof j1);
    tmp_file(&t, "b.csv", j2, sizeof j2);
    proc p;
    RUN_OK(p, 0, "import", hmf, "-o", xml);
    ENSURE(strstr(p.err, "'Scope'")); /* the dropped sink is named */
    proc_free(&p);
    char *x = slurp(xml, NULL);
    ENSURE(x && strstr(x, "<model name=\"Tank Fill\"") && strstr(x, "name=\"_2_Orifice\""));
    free(x);
    RUN_OK(p, 0, "run", xml, "--csv", j1);
    proc_free(&p);
    RUN_OK(p, 0, "run", hmf, "--csv", j2);
    proc_free(&p);
    char *a = slurp(j1, NULL), *b = slurp(j2, NULL);
    /* the same after the first line, which carries each run's own id */
    const char *ra = a ? strchr(a, '\n') : NULL, *rb = b ? strchr(b, '\n') : NULL;
    ENSURE(ra && rb && strlen(a) > 1000 && strcmp(ra, rb) == 0);
    /* what the dropped sink plotted is logged: both signals that fed it */
    ENSURE(strstr(a, "Meter.Gain.out") && strstr(a, "Pressure_Sensor.out"));
    ENSURE(!strstr(a, "Scope"));
    free(a);
    free(b);
    RUN_OK(p, 0, "import", "--help");
    ENSURE(strstr(p.out, "Usage: hoplite import"));
    proc_free(&p);
    RUN_OK(p, 0, "validate", "--help");
    ENSURE(strstr(p.out, "Usage: hoplite validate"));
    proc_free(&p);
    RUN_OK(p, 2, "import", hmf);
    ENSURE(strstr(p.err, "-o"));
    proc_free(&p);
    RUN_OK(p, 2, "validate");
    proc_free(&p);
    tmp_remove(&t);
    return 0;
}

static const tk_test tests[] = {
    {"mangle", test_mangle},
    {"import_model", test_import_model},
    {"resolve", test_resolve},
    {"netlist_runs_same", test_netlist_runs_same},
    {"nested_subsystem", test_nested_subsystem},
    {"external_bomb", test_external_bomb},
    {"spread_ports", test_spread_ports},
    {"sr_latch", test_sr_latch},
    {"unconnected_input", test_unconnected_input},
    {"external_subsystem", test_external_subsystem},
    {"bad_unknown_type", test_bad_unknown_type},
    {"bad_missing_port", test_bad_missing_port},
    {"bad_missing_component", test_bad_missing_component},
    {"bad_number", test_bad_number},
    {"bad_number_name", test_bad_number_name},
    {"bad_unknown_sysparam", test_bad_unknown_sysparam},
    {"bad_unknown_param", test_bad_unknown_param},
    {"bad_malformed_xml", test_bad_malformed_xml},
    {"bad_not_hopsan", test_bad_not_hopsan},
    {"bad_entity", test_bad_entity},
    {"bad_missing_file", test_bad_missing_file},
    {"map_table", test_map_table},
    {"settings", test_settings},
    {"shared_import", test_shared_import},
    {"shared_netlist_same", test_shared_netlist_same},
    {"shared_validate", test_shared_validate},
    {"shared_run", test_shared_run},
    {"validate_tank_fill", test_validate_tank_fill},
    {"validate_scaled_fails", test_validate_scaled_fails},
    {"validate_nan", test_validate_nan},
    {"validate_messages_once", test_validate_messages_once},
    {"validate_inconsistent", test_validate_inconsistent},
    {"validate_bad", test_validate_bad},
    {"cli_import_and_run", test_cli_import_and_run},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
