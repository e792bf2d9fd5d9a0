/* hoplite synth — "measured" test data from a model with an effect added and hidden
 * (docs/effects.md, "Test data"). The generator is the library's (hoplite/diagnose.h,
 * hl_dx_synth); this command parses its options. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/diagnose.h>

#include "cli.h"

enum { SY_MAXLIST = 64 };

typedef struct synth_args {
    hl_cli_list pos; /* MODEL */
    const char *out, *effect, *truth, *names;
    const char *logs, *perturb, *size, *rate; /* comma lists, the last one given counts */
    hl_cli_list sets, gaps, units;
    double perturb_f, noise, cnoise, ctime, quant, offset, gain, shift;
    long step_div, seed;
} synth_args;

static int check_unit(void *args, const hl_cli_opt *o, const char *v, const char *cmd)
{
    (void)args;
    (void)o;
    if (!strchr(v, '=')) {
        hl_cli_usage_error(cmd, "--unit needs VAR=UNIT");
        return 0;
    }
    return 1;
}

static int check_names(void *args, const hl_cli_opt *o, const char *v, const char *cmd)
{
    (void)args;
    (void)o;
    if (strcmp(v, "hoplite") != 0 && strcmp(v, "hopsan") != 0) {
        hl_cli_usage_error(cmd, "--names needs hoplite or hopsan");
        return 0;
    }
    return 1;
}

#define F(x) offsetof(synth_args, x)
#define FRACTION(opt, field, meta, help)                                                     \
    {opt, NULL, HL_OPT_DOUBLE, meta, help, F(field), HL_NOFIELD, 0, HUGE_VAL, 0,               \
     "needs a number >= 0", "a number", NULL, NULL}
static const hl_cli_opt synth_opts[] = {
    {"-o", NULL, HL_OPT_STRING, "FILE", "output CSV (written atomically); required", F(out),
     HL_NOFIELD, 0, 0, 0, NULL, "a file", NULL, NULL},
    {"--log", NULL, HL_OPT_STRING, "VAR[,VAR...]",
     "measured variables (default: the model's <log> list)", F(logs), HL_NOFIELD, 0, 0, 0,
     NULL, "a list", NULL, NULL},
    {"--effect", NULL, HL_OPT_STRING, "ID[@COMP]",
     "hide this effect (on COMP; default: the first component\n"
     "it applies to); none by default",
     F(effect), HL_NOFIELD, 0, 0, 0, NULL, "an effect id", NULL, NULL},
    {"--size", NULL, HL_OPT_STRING, "V[,V]",
     "effect parameters, SI (default: drawn in the effect's test\nrange)", F(size), HL_NOFIELD,
     0, 0, 0, NULL, "a list", NULL, NULL},
    {"--set", NULL, HL_OPT_LIST, "NAME=VALUE", "override a parameter first (may be repeated)",
     F(sets), HL_NOFIELD, 0, 0, 0, NULL, "NAME=VALUE", NULL, NULL},
    {"--perturb-param", NULL, HL_OPT_STRING, "N[,N...]",
     "parameters (full names) perturbed by up to\n+-F (--perturb F, default 0.1) of their nominal value",
     F(perturb), HL_NOFIELD, 0, 0, 0, NULL, "a list", NULL, NULL},
    FRACTION("--perturb", perturb_f, "F", "the perturbation's fraction (default 0.1)"),
    {"--step-div", NULL, HL_OPT_LONG, "K", "simulate with the model's step / K (default 4)",
     F(step_div), HL_NOFIELD, 1, 1000, 0, "needs a whole number 1..1000", NULL, NULL, NULL},
    FRACTION("--noise", noise, "F",
             "white noise, sigma as a fraction of each channel's range\n(default 0.005)"),
    FRACTION("--colour-noise", cnoise, "F",
             "coloured (first-order, --colour-time S, default 0.05 s)\n"
             "noise, sigma as a fraction of the range (default 0.003)"),
    FRACTION("--colour-time", ctime, "S", "the coloured noise's time constant, s"),
    FRACTION("--quant", quant, "F",
             "quantisation step as a fraction of the range (default 0.001)"),
    FRACTION("--offset", offset, "F", "sensor offsets drawn in +-F of the range (default 0.02)"),
    FRACTION("--gain", gain, "F", "sensor gains drawn in 1 +- F (default 0.02)"),
    FRACTION("--shift", shift, "S", "time shift: the sensors lag by S seconds (default 0.004)"),
    {"--rate", NULL, HL_OPT_STRING, "HZ[,HZ...]",
     "sample rate per channel (default: the model's log rate)", F(rate), HL_NOFIELD, 0, 0, 0,
     NULL, "a list", NULL, NULL},
    {"--gap", NULL, HL_OPT_LIST, "VAR:T0:T1",
     "no samples of VAR between T0 and T1 (may be repeated)", F(gaps), HL_NOFIELD, 0, 0, 0,
     NULL, "VAR:T0:T1", NULL, NULL},
    {"--unit", NULL, HL_OPT_LIST, "VAR=UNIT", "write VAR in UNIT (default SI; may be repeated)",
     F(units), HL_NOFIELD, 0, 0, 0, NULL, "VAR=UNIT", check_unit, NULL},
    {"--names", NULL, HL_OPT_STRING, "hoplite|hopsan",
     "column names: hoplite's full names with a units row (default),\n"
     "or as Hopsan writes them for a .hmf model (Comp#Port#Var, SI,\nno units row)",
     F(names), HL_NOFIELD, 0, 0, 0, NULL, "hoplite or hopsan", check_names, NULL},
    {"--truth", NULL, HL_OPT_STRING, "FILE", "write what was hidden (JSON)", F(truth),
     HL_NOFIELD, 0, 0, 0, NULL, "a file", NULL, NULL},
    {"--seed", NULL, HL_OPT_LONG, "N", "random seed (default 1)", F(seed), HL_NOFIELD, 0,
     (double)0x7fffffffL, 0, "needs a whole number >= 0", NULL, NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};
#undef FRACTION
#undef F

static void synth_defaults(void *vargs)
{
    synth_args *a = vargs;
    hl_synth_opts o = hl_synth_opts_default();
    a->perturb_f = o.perturb_f;
    a->noise = o.noise;
    a->cnoise = o.cnoise;
    a->ctime = o.ctime;
    a->quant = o.quant;
    a->offset = o.offset;
    a->gain = o.gain;
    a->shift = o.shift;
    a->step_div = o.step_div;
    a->seed = (long)o.seed;
}

/* Numbers of a comma list ("--size", "--rate"): 0 after a usage error. --rate wants > 0. */
static int numbers(const char *opt, const char *list, double *out, size_t max, size_t *n)
{
    *n = 0;
    if (!list)
        return 1;
    hl_cli_list l = {&list, 1};
    size_t ni = 0;
    char **items = hl_cli_split_names(&l, &ni);
    int ok = items != NULL;
    for (size_t k = 0; ok && k < ni; k++) {
        double x;
        if (!*items[k])
            continue;
        if (!hl_parse_double(items[k], &x) || (strcmp(opt, "--rate") == 0 && x <= 0)) {
            hl_cli_usage_error("synth", "%s: bad number '%s'", opt, items[k]);
            ok = 0;
        } else if (*n < max) {
            out[(*n)++] = x;
        }
    }
    hl_cli_names_free(items, ni);
    return ok;
}

static int synth(const hl_cli *cli, void *vargs)
{
    const synth_args *a = vargs;
    if (!a->out)
        return hl_cli_usage_error("synth", "-o FILE is required");
    if (a->sets.n > SY_MAXLIST || a->gaps.n > SY_MAXLIST || a->units.n > SY_MAXLIST)
        return hl_cli_usage_error("synth", "at most %d of each of --set, --gap, --unit",
                                  SY_MAXLIST);
    hl_synth_opts o = hl_synth_opts_default();
    double size[HL_EFFECT_MAXPAR], rate[64];
    size_t nsize = 0, nlogs = 0, nperturb = 0;
    if (!numbers("--size", a->size, size, HL_EFFECT_MAXPAR, &nsize) ||
        !numbers("--rate", a->rate, rate, 64, &o.nrate))
        return HL_EXIT_USAGE;
    const char *lv = a->logs, *pv = a->perturb;
    hl_cli_list ll = {&lv, lv ? 1 : 0}, pl = {&pv, pv ? 1 : 0};
    char **logs = hl_cli_split_names(&ll, &nlogs);
    char **perturb = hl_cli_split_names(&pl, &nperturb);
    hl_override *sets = calloc(a->sets.n + 1, sizeof *sets);
    hl_diag *d = hl_diag_create();
    int rc = HL_EXIT_FAILED;
    if (!logs || !perturb || !sets || !d) {
        fputs("hoplite synth: out of memory\n", stderr);
        goto done;
    }
    o.out = a->out;
    o.truth = a->truth;
    o.effect = a->effect;
    o.logs = (const char *const *)logs;
    o.nlogs = nlogs;
    o.perturb = (const char *const *)perturb;
    o.nperturb = nperturb;
    o.size = size;
    o.nsize = (int)nsize;
    o.rate = rate;
    o.gaps = a->gaps.v;
    o.ngaps = a->gaps.n;
    o.units = a->units.v;
    o.nunits = a->units.n;
    o.perturb_f = a->perturb_f;
    o.noise = a->noise;
    o.cnoise = a->cnoise;
    o.ctime = a->ctime;
    o.quant = a->quant;
    o.offset = a->offset;
    o.gain = a->gain;
    o.shift = a->shift;
    o.step_div = a->step_div;
    o.seed = (unsigned long long)a->seed;
    o.names_hopsan = a->names && strcmp(a->names, "hopsan") == 0;
    for (size_t i = 0; i < a->sets.n; i++) {
        sets[i].value = a->sets.v[i];
        sets[i].where = hl_where_file("--set", 0);
    }
    hl_job_opts jo = hl_cli_job_opts(cli, a->pos.v[0]);
    jo.overrides = sets;
    jo.noverrides = a->sets.n;
    hl_job *job = NULL;
    hl_status s = hl_job_create(&jo, d, &job);
    if (s == HL_OK) {
        /* the first load brings in the plug-ins the netlist names */
        hl_model *first = NULL;
        s = hl_job_load(job, NULL, 0, d, &first, NULL);
        hl_model_destroy(first);
    }
    if (s == HL_OK)
        s = hl_dx_synth(job, &o, d);
    if (s != HL_OK)
        hl_cli_print_problems(d, stderr);
    rc = hl_cli_exit_code(s);
    hl_job_destroy(job);
done:
    hl_diag_destroy(d);
    free(sets);
    hl_cli_names_free(logs, nlogs);
    hl_cli_names_free(perturb, nperturb);
    return rc;
}

const hl_cli_cmd hl_cmd_synth = {
    "synth",
    "MODEL -o DATA.csv [options]",
    "make test data from a model with a hidden effect, noise, offsets and delay",
    "Run MODEL with an effect of the catalogue added (docs/effects.md) and write what\n"
    "sensors would have measured, as the CSV that 'hoplite diagnose' reads. All\n"
    "random draws come from --seed.",
    synth_opts,
    1,
    1,
    offsetof(synth_args, pos),
    "expected MODEL",
    NULL,
    sizeof(synth_args),
    synth_defaults,
    synth,
};
