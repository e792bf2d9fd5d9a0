/* hoplite CLI — the option parser, the options of every command, and the helpers the
 * subcommands share (cli.h). */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ messages ---- */

void hl_cli_print_msg(const hl_msg *msg, FILE *f)
{
    /* hl_msg_format already writes "file:line: component 'c': 'v': t=... s: level: text". */
    char small[1024];
    int want = hl_msg_format(msg, small, sizeof small);
    if (want < 0) {
        fprintf(f, "%s\n", msg->text ? msg->text : "");
        return;
    }
    if ((size_t)want < sizeof small) {
        fprintf(f, "%s\n", small);
        return;
    }
    size_t n = (size_t)want + 1;
    char *big = malloc(n);
    if (!big) {
        /* Out of memory: the truncated line still says what failed. */
        fprintf(f, "%s\n", small);
        return;
    }
    hl_msg_format(msg, big, n);
    fprintf(f, "%s\n", big);
    free(big);
}

void hl_cli_print_diag(const hl_diag *d, FILE *f)
{
    for (size_t i = 0; d && i < hl_diag_count(d); i++)
        hl_cli_print_msg(hl_diag_get(d, i), f);
}

void hl_cli_print_problems(const hl_diag *d, FILE *f)
{
    for (size_t i = 0; d && i < hl_diag_count(d); i++)
        if (hl_diag_get(d, i)->level != HL_LEVEL_INFO)
            hl_cli_print_msg(hl_diag_get(d, i), f);
}

size_t hl_cli_count_warnings(const hl_diag *d)
{
    size_t n = 0;
    for (size_t i = 0; d && i < hl_diag_count(d); i++)
        n += hl_diag_get(d, i)->level == HL_LEVEL_WARNING;
    return n;
}

int hl_cli_exit_code(hl_status s)
{
    int code = hl_status_exit_code(s);
    return s != HL_OK && code == HL_EXIT_OK ? HL_EXIT_FAILED : code;
}

int hl_cli_usage_error(const char *cmd, const char *fmt, ...)
{
    char text[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (cmd)
        fprintf(stderr, "hoplite %s: %s (see 'hoplite %s --help')\n", cmd, text, cmd);
    else
        fprintf(stderr, "hoplite: %s (see 'hoplite --help')\n", text);
    return HL_EXIT_USAGE;
}

int hl_cli_check_names(void *args, const hl_cli_opt *o, const char *v, const char *cmd)
{
    (void)args;
    /* Names themselves are checked where they are used; here only the list's shape. */
    size_t len = strlen(v);
    if (len == 0 || v[0] == ',' || v[len - 1] == ',' || strstr(v, ",,")) {
        hl_cli_usage_error(cmd, "%s '%s': empty variable name (expected VAR[,VAR...])",
                           o->name, v);
        return 0;
    }
    return 1;
}

int hl_cli_check_assign(void *args, const hl_cli_opt *o, const char *v, const char *cmd)
{
    (void)args;
    const char *eq = strchr(v, '=');
    if (!eq || eq == v) {
        hl_cli_usage_error(cmd, "%s '%s': expected NAME=VALUE, e.g. %s orifice.Kc=2e-11",
                           o->name, v, o->name);
        return 0;
    }
    return 1;
}

char **hl_cli_split_names(const hl_cli_list *l, size_t *n)
{
    size_t count = 0;
    for (size_t k = 0; k < l->n; k++)
        for (const char *p = l->v[k]; p; p = strchr(p, ','), p = p ? p + 1 : NULL)
            count++;
    char **names = calloc(count + 1, sizeof *names);
    *n = 0;
    if (!names)
        return NULL;
    for (size_t k = 0; k < l->n; k++) {
        const char *p = l->v[k];
        for (;;) {
            const char *comma = strchr(p, ',');
            size_t len = comma ? (size_t)(comma - p) : strlen(p);
            char *name = len ? malloc(len + 1) : NULL;
            if (len && !name) {
                hl_cli_names_free(names, *n);
                *n = 0;
                return NULL;
            }
            if (name) {
                memcpy(name, p, len);
                name[len] = '\0';
                names[(*n)++] = name;
            }
            if (!comma)
                break;
            p = comma + 1;
        }
    }
    return names;
}

void hl_cli_names_free(char **names, size_t n)
{
    for (size_t i = 0; names && i < n; i++)
        free(names[i]);
    free(names);
}

hl_job_opts hl_cli_job_opts(const hl_cli *cli, const char *model)
{
    hl_job_opts o = hl_job_opts_default();
    o.model = model;
    o.limits = cli->limits;
    o.plugins = cli->plugins;
    o.nplugins = cli->nplugins;
    o.trust = cli->trust;
    return o;
}

/* ------------------------------------------------------------ the help text ---- */

/* Width of the option column of a table: the longest "  NAME META", at most 22. */
static int opt_width(const hl_cli_opt *opts)
{
    int w = (int)strlen("  -h, --help");
    for (const hl_cli_opt *o = opts; o && o->name; o++) {
        int n = 2 + (int)strlen(o->name) + (o->alias ? (int)strlen(o->alias) + 2 : 0) +
                (o->meta ? 1 + (int)strlen(o->meta) : 0);
        if (n > w && n <= 22)
            w = n;
    }
    return w + 2;
}

static void print_opt(FILE *f, const hl_cli_opt *o, int width)
{
    char left[128];
    snprintf(left, sizeof left, "  %s%s%s%s%s", o->alias ? o->alias : "", o->alias ? ", " : "",
             o->name, o->meta ? " " : "", o->meta ? o->meta : "");
    int n = (int)strlen(left);
    fputs(left, f);
    /* a long left column: the text starts after two blanks on the same line */
    fprintf(f, "%*s", n < width ? width - n : 2, "");
    for (const char *p = o->help ? o->help : ""; *p;) {
        const char *nl = strchr(p, '\n');
        int len = nl ? (int)(nl - p) : (int)strlen(p);
        fprintf(f, "%.*s\n", len, p);
        if (!nl)
            break;
        p = nl + 1;
        fprintf(f, "%*s", width, "");
    }
    if (!o->help || !*o->help)
        fputc('\n', f);
    if (o->more_help)
        o->more_help(f);
}

static void print_text(FILE *f, const char *text)
{
    if (!text || !*text)
        return;
    fputs(text, f);
    if (text[strlen(text) - 1] != '\n')
        fputc('\n', f);
    fputc('\n', f);
}

void hl_cli_help(const hl_cli_cmd *cmd, FILE *f)
{
    fprintf(f, "Usage: hoplite %s %s\n\n", cmd->name, cmd->usage);
    print_text(f, cmd->about);
    fputs("Options:\n", f);
    int w = opt_width(cmd->opts);
    for (const hl_cli_opt *o = cmd->opts; o && o->name; o++)
        print_opt(f, o, w);
    static const hl_cli_opt help = {"--help", "-h", HL_OPT_FLAG, NULL, "show this help",
                                    HL_NOFIELD, HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL};
    print_opt(f, &help, w);
    fputc('\n', f);
    print_text(f, cmd->notes);
    hl_cli_exit_codes_help(f);
}

/* ----------------------------------------------------------------- parsing ---- */

static void *field_of(void *args, size_t off)
{
    return (char *)args + off;
}

/* Whether argv[*i] is option o, as "NAME VALUE", "NAME=VALUE" (long names only) or, for
 * a flag, "NAME". Returns 1 with *value set (advancing *i past a separate value), 0 when it
 * is another option, -1 when it is o but the value is missing. */
static int match(const hl_cli_opt *o, int argc, char **argv, int *i, const char **value)
{
    const char *names[2] = {o->name, o->alias};
    for (int k = 0; k < 2; k++) {
        const char *name = names[k], *a = argv[*i];
        if (!name)
            continue;
        size_t n = strlen(name);
        if (strncmp(a, name, n) != 0)
            continue;
        if (o->kind == HL_OPT_FLAG) {
            if (a[n] != '\0')
                continue;
            *value = NULL;
            return 1;
        }
        if (a[n] == '=' && name[1] == '-') {
            /* "--name=VALUE"; short options take their value as the next argument only */
            *value = a + n + 1;
            return 1;
        }
        if (a[n] != '\0')
            continue;
        if (*i + 1 >= argc)
            return -1;
        *i += 1;
        *value = argv[*i];
        return 1;
    }
    return 0;
}

static int missing_value(const hl_cli_opt *o, const char *cmd)
{
    if (o->needs)
        return hl_cli_usage_error(cmd, "%s needs %s", o->name, o->needs);
    return hl_cli_usage_error(cmd, "option %s needs a value", o->name);
}

static int bad_value(const hl_cli_opt *o, const char *v, const char *cmd)
{
    if (o->bad)
        return hl_cli_usage_error(cmd, "%s '%s': %s", o->name, v, o->bad);
    if (o->kind == HL_OPT_LONG)
        return hl_cli_usage_error(cmd, "%s '%s': expected a whole number from %.0f to %.0f",
                                  o->name, v, o->min, o->max);
    return hl_cli_usage_error(cmd, "%s '%s': expected a number %s %g", o->name, v,
                              o->flags & HL_OPT_ABOVE_MIN ? ">" : ">=", o->min);
}

/* A time with a unit ("5 s", "20 ms") in seconds, through the units of the netlists. */
static int parse_seconds(const char *v, double *x)
{
    size_t n = strlen(v);
    if (n == 0 || strchr(" \t\n\r\f\v", v[0]) || strchr(" \t\n\r\f\v", v[n - 1]))
        return 0; /* as hl_parse_double: no blanks around the value */
    hl_diag *d = hl_diag_create();
    hl_registry *r = d ? hl_registry_create(d) : NULL;
    int ok = r && hl_registry_quantity(r, v, "s", x, d, hl_where_none()) == HL_OK &&
             isfinite(*x);
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return ok;
}

static int in_range(const hl_cli_opt *o, double x)
{
    if (o->flags & HL_OPT_ABOVE_MIN ? !(x > o->min) : !(x >= o->min))
        return 0;
    return x <= o->max;
}

/* Take the value v of option o into args. 1 to go on, 0 after a usage error. */
static int take(const hl_cli_opt *o, void *args, const char *v, int nargs, const char *cmd)
{
    if (v && !*v && (o->flags & HL_OPT_NONEMPTY)) {
        missing_value(o, cmd);
        return 0;
    }
    if (o->seen != HL_NOFIELD)
        *(int *)field_of(args, o->seen) = 1;
    switch (o->kind) {
    case HL_OPT_FLAG:
        *(int *)field_of(args, o->field) = 1;
        break;
    case HL_OPT_STRING:
        if (o->take && !o->take(args, o, v, cmd))
            return 0;
        *(const char **)field_of(args, o->field) = v;
        return 1;
    case HL_OPT_LIST: {
        if (o->take && !o->take(args, o, v, cmd))
            return 0;
        hl_cli_list *l = field_of(args, o->field);
        if (!l->v && !(l->v = calloc((size_t)nargs + 1, sizeof *l->v))) {
            fprintf(stderr, "hoplite %s: out of memory\n", cmd ? cmd : "");
            return 0;
        }
        l->v[l->n++] = v;
        return 1;
    }
    case HL_OPT_DOUBLE: {
        double x;
        if ((!hl_parse_double(v, &x) && !((o->flags & HL_OPT_SECONDS) && parse_seconds(v, &x))) ||
            !in_range(o, x)) {
            bad_value(o, v, cmd);
            return 0;
        }
        *(double *)field_of(args, o->field) = x;
        break;
    }
    case HL_OPT_LONG: {
        /* a whole number, also in exponent form ("--samples 1e6"; exact below 2^53) */
        long x = 0;
        double dx;
        int ok = hl_parse_long(v, &x);
        if (!ok && hl_parse_double(v, &dx) && dx > -9007199254740992.0 &&
            dx < 9007199254740992.0 && dx == (double)(long)dx) { /* no libm: the CLI has none */
            x = (long)dx;
            ok = 1;
        }
        if (!ok || !in_range(o, (double)x)) {
            bad_value(o, v, cmd);
            return 0;
        }
        *(long *)field_of(args, o->field) = x;
        break;
    }
    case HL_OPT_CUSTOM:
        break;
    }
    return o->take ? o->take(args, o, v, cmd) : 1;
}

static void free_lists(const hl_cli_cmd *cmd, void *args)
{
    for (const hl_cli_opt *o = cmd->opts; o && o->name; o++)
        if (o->kind == HL_OPT_LIST)
            free(((hl_cli_list *)field_of(args, o->field))->v);
    if (cmd->args_field != HL_NOFIELD)
        free(((hl_cli_list *)field_of(args, cmd->args_field))->v);
}

int hl_cli_main(const hl_cli_cmd *cmd, const hl_cli *cli, int argc, char **argv)
{
    void *args = calloc(1, cmd->args_size ? cmd->args_size : 1);
    hl_cli_list *pos = NULL;
    if (args && cmd->args_field != HL_NOFIELD) {
        pos = field_of(args, cmd->args_field);
        pos->v = calloc((size_t)argc + 1, sizeof *pos->v);
    }
    if (!args || (cmd->args_field != HL_NOFIELD && !pos->v)) {
        fprintf(stderr, "hoplite %s: out of memory\n", cmd->name);
        free(args);
        return HL_EXIT_FAILED;
    }
    if (cmd->defaults)
        cmd->defaults(args);
    int code = -1, opts_done = 0;
    for (int i = 1; i < argc && code < 0; i++) {
        const char *a = argv[i];
        if (opts_done || a[0] != '-' || a[1] == '\0') {
            if (!pos || pos->n >= cmd->max_args)
                code = hl_cli_usage_error(cmd->name, "unexpected argument '%s'", a);
            else
                pos->v[pos->n++] = a;
            continue;
        }
        if (strcmp(a, "--") == 0) {
            opts_done = 1;
            continue;
        }
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            hl_cli_help(cmd, stdout);
            code = HL_EXIT_OK;
            break;
        }
        const hl_cli_opt *o = cmd->opts;
        const char *v = NULL;
        int r = 0;
        for (; o && o->name && (r = match(o, argc, argv, &i, &v)) == 0; o++)
            ;
        if (!o || !o->name)
            code = hl_cli_usage_error(cmd->name, "unknown option '%s'", a);
        else if (r < 0)
            code = missing_value(o, cmd->name);
        else if (!take(o, args, v, argc, cmd->name))
            code = HL_EXIT_USAGE;
    }
    if (code < 0 && (pos ? pos->n : 0) < cmd->min_args)
        code = hl_cli_usage_error(cmd->name, "%s", cmd->missing ? cmd->missing
                                                                : "missing arguments");
    if (code < 0)
        code = cmd->run(cli, args);
    free_lists(cmd, args);
    free(args);
    return code;
}

/* ------------------------------------------------ options of every command ---- */

void hl_cli_limits_help(FILE *f)
{
    fputs("Usage: hoplite COMMAND --limit NAME=VALUE ... | --max-memory SIZE\n"
          "\n"
          "Every command takes --limit NAME=VALUE (repeatable) and --max-memory SIZE (the\n"
          "same as --limit memory=SIZE). VALUE: bytes, with an optional suffix KiB, MiB,\n"
          "GiB, TiB; or a count (docs/robustness.md, \"Limits\"). An input beyond a limit\n"
          "stops the command (exit 3) with a message naming the option that raises it.\n"
          "\n"
          "Limits (NAME, default, what it bounds):\n",
          f);
    for (int i = 0; i < HL_LIMIT_COUNT; i++) {
        char v[HL_LIMIT_TEXT];
        fprintf(f, "    %-17s %-9s %s\n", hl_limit_name((hl_limit_id)i),
                hl_limit_format((hl_limit_id)i, hl_limit_get(NULL, (hl_limit_id)i), v,
                                sizeof v),
                hl_limit_what((hl_limit_id)i));
    }
}

/* Set limit id (NULL name: the memory limit of --max-memory) from `arg`. */
static int set_limit(hl_cli *cli, const char *opt, int id, const char *arg)
{
    size_t v = 0;
    char why[256];
    if (!hl_limit_parse((hl_limit_id)id, arg, &v, why, sizeof why)) {
        if (strcmp(opt, "--limit") == 0)
            hl_cli_usage_error(NULL, "--limit %s: %s", hl_limit_name((hl_limit_id)id), why);
        else
            hl_cli_usage_error(NULL, "%s: %s", opt, why);
        return 0;
    }
    hl_limit_set(&cli->limits, (hl_limit_id)id, v);
    return 1;
}

static int take_limit(void *args, const hl_cli_opt *o, const char *arg, const char *cmd)
{
    (void)cmd;
    char names[512];
    hl_limit_names(names, sizeof names);
    const char *eq = strchr(arg, '=');
    size_t len = eq ? (size_t)(eq - arg) : 0;
    if (!eq || len == 0) {
        hl_cli_usage_error(NULL, "--limit '%s': expected NAME=VALUE, NAME one of: %s", arg,
                           names);
        return 0;
    }
    char name[64];
    snprintf(name, sizeof name, "%.*s", (int)(len < sizeof name ? len : sizeof name - 1), arg);
    int id = len < sizeof name ? hl_limit_find(name) : -1;
    if (id < 0) {
        const char *sug = hl_limit_suggest(name);
        hl_cli_usage_error(NULL, "--limit '%s': unknown limit '%s'%s%s%s; the limits are: %s",
                           arg, name, sug ? " (did you mean '" : "", sug ? sug : "",
                           sug ? "'?)" : "", names);
        return 0;
    }
    return set_limit(args, o->name, id, eq + 1);
}

static int take_memory(void *args, const hl_cli_opt *o, const char *arg, const char *cmd)
{
    (void)cmd;
    return set_limit(args, o->name, HL_LIMIT_MEMORY, arg);
}

static const hl_cli_opt common_opts[] = {
    {"--plugin", NULL, HL_OPT_CUSTOM, "PATH",
     "load the component plug-in PATH (a shared library) before\n"
     "anything else; may be repeated (docs/plugins.md)",
     HL_NOFIELD, HL_NOFIELD, 0, 0, HL_OPT_NONEMPTY, NULL, "a PATH (a plug-in's .so file)", NULL,
     NULL},
    {"--allow-plugins", NULL, HL_OPT_FLAG, NULL,
     "load the plug-ins the model's netlists name (<plugin>): they\n"
     "run native code; without it only --plugin and --plugin-dir\n"
     "ones load (docs/robustness.md, \"Trust\")",
     offsetof(hl_cli, trust.allow_plugins), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--plugin-dir", NULL, HL_OPT_STRING, "DIR",
     "load the plug-ins a netlist names from within the folder DIR\n"
     "(default: $HOPLITE_TRUSTED_PLUGINS)",
     offsetof(hl_cli, trust.plugin_dir), HL_NOFIELD, 0, 0, HL_OPT_NONEMPTY, NULL, "a folder", NULL,
     NULL},
    {"--allow-paths", NULL, HL_OPT_FLAG, NULL,
     "let the model read subsystem and data files outside its own\n"
     "folder tree",
     offsetof(hl_cli, trust.allow_paths), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--limit", NULL, HL_OPT_CUSTOM, "NAME=VALUE",
     "set a resource limit; may be repeated ('hoplite help limits'\nlists the limits, their defaults and values)",
     HL_NOFIELD, HL_NOFIELD, 0, 0, HL_OPT_NONEMPTY, NULL,
     "NAME=VALUE ('hoplite help limits' lists the limits)", take_limit, NULL},
    {"--max-memory", NULL, HL_OPT_CUSTOM, "SIZE", "the same as --limit memory=SIZE", HL_NOFIELD,
     HL_NOFIELD, 0, 0, HL_OPT_NONEMPTY, NULL, "a SIZE (bytes, KiB, MiB, GiB)", take_memory,
     NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};

const hl_cli_opt *hl_cli_common_opts(void)
{
    return common_opts;
}

void hl_cli_exit_codes_help(FILE *f)
{
    fputs("Options of every command:\n", f);
    int w = opt_width(common_opts);
    for (const hl_cli_opt *o = common_opts; o->name; o++)
        print_opt(f, o, w);
    fputs("\n"
          "Exit codes:\n"
          "  0  success\n"
          "  1  the simulation or check failed (numerical failure, component failure)\n"
          "  2  wrong usage (unknown option, missing argument, bad number)\n"
          "  3  unreadable or invalid input (missing file, malformed netlist, model error)\n",
          f);
}

int hl_cli_take_common(hl_cli *cli, int *argc, char **argv, int *exit_code)
{
    cli->argv0 = argv[0];
    const char *env_dir = getenv("HOPLITE_TRUSTED_PLUGINS");
    if (env_dir && *env_dir && !cli->trust.plugin_dir)
        cli->trust.plugin_dir = env_dir;
    int k = 1, done = 0;
    for (int i = 1; i < *argc; i++) {
        if (done || strcmp(argv[i], "--") == 0) {
            done = 1;
            argv[k++] = argv[i];
            continue;
        }
        const hl_cli_opt *o = common_opts;
        const char *v = NULL;
        int r = 0;
        for (; o->name && (r = match(o, *argc, argv, &i, &v)) == 0; o++)
            ;
        if (!o->name) {
            argv[k++] = argv[i];
            continue;
        }
        if (o->kind == HL_OPT_FLAG) {
            *(int *)(void *)((char *)cli + o->field) = 1;
            continue;
        }
        if (r < 0 || !*v) {
            *exit_code = missing_value(o, NULL);
            return 0;
        }
        if (o->kind == HL_OPT_STRING) {
            *(const char **)(void *)((char *)cli + o->field) = v;
            continue;
        }
        if (o->take) {
            if (!o->take(cli, o, v, NULL)) {
                *exit_code = HL_EXIT_USAGE;
                return 0;
            }
            continue;
        }
        /* --plugin */
        const char **grown = realloc(cli->plugins, (cli->nplugins + 1) * sizeof *grown);
        if (!grown) {
            fputs("hoplite: out of memory\n", stderr);
            *exit_code = HL_EXIT_FAILED;
            return 0;
        }
        cli->plugins = grown;
        cli->plugins[cli->nplugins++] = v;
    }
    argv[k] = NULL;
    *argc = k;
    return 1;
}

void hl_cli_free(hl_cli *cli)
{
    free(cli->plugins);
    cli->plugins = NULL;
    cli->nplugins = 0;
}
