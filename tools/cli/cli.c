/* hoplite CLI — helpers shared by the subcommands. */
#include "cli.h"
#include <hoplite/hmf.h>
#include <hoplite/netlist.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/library.h>

/* The --plugin paths of this process. main() sets them once, before any subcommand runs,
 * and nothing changes them afterwards: the CLI's one process-wide setting, kept here so
 * that every subcommand (present and future) loads the same plug-ins through
 * hl_cli_registry() without parsing the option itself. The strings are argv's. */
static struct {
    const char **paths;
    size_t n;
} cli_plugins;

size_t hl_cli_nplugins(void)
{
    return cli_plugins.n;
}

const char *hl_cli_plugin(size_t i)
{
    return i < cli_plugins.n ? cli_plugins.paths[i] : NULL;
}

/* The --limit and --max-memory values of this process, set by hl_cli_take_common the way
 * cli_plugins is (once, before any subcommand runs). A field left 0 is the default. */
static hl_limits cli_limits;

const hl_limits *hl_cli_limits(void)
{
    return &cli_limits;
}

hl_run_opts hl_cli_run_opts(void)
{
    hl_run_opts o = hl_run_opts_default();
    o.max_log_bytes = hl_limit_get(&cli_limits, HL_LIMIT_MEMORY);
    return o;
}

/* The value of --limit (arg "NAME=VALUE") or of --max-memory (arg "SIZE"; opt says which):
 * set it in cli_limits. Returns 1, or 0 after reporting a usage error (exit 2). */
static int take_limit(const char *opt, const char *arg)
{
    char names[512];
    hl_limit_names(names, sizeof names);
    const char *eq = strchr(arg, '=');
    int id = HL_LIMIT_MEMORY;
    if (strcmp(opt, "--limit") == 0) {
        char name[64];
        size_t len = eq ? (size_t)(eq - arg) : 0;
        if (!eq || len == 0) {
            hl_cli_usage_error(NULL, "--limit '%s': expected NAME=VALUE, NAME one of: %s", arg,
                               names);
            return 0;
        }
        snprintf(name, sizeof name, "%.*s", (int)(len < sizeof name ? len : sizeof name - 1),
                 arg);
        id = len < sizeof name ? hl_limit_find(name) : -1;
        if (id < 0) {
            const char *sug = hl_limit_suggest(name);
            hl_cli_usage_error(NULL,
                               "--limit '%s': unknown limit '%s'%s%s%s; the limits are: %s", arg,
                               name, sug ? " (did you mean '" : "", sug ? sug : "",
                               sug ? "'?)" : "", names);
            return 0;
        }
        arg = eq + 1;
    }
    size_t v = 0;
    char why[256];
    if (!hl_limit_parse((hl_limit_id)id, arg, &v, why, sizeof why)) {
        if (strcmp(opt, "--limit") == 0)
            hl_cli_usage_error(NULL, "--limit %s: %s", hl_limit_name((hl_limit_id)id), why);
        else
            hl_cli_usage_error(NULL, "%s: %s", opt, why);
        return 0;
    }
    hl_limit_set(&cli_limits, (hl_limit_id)id, v);
    return 1;
}

int hl_cli_take_common(int *argc, char **argv, int *exit_code)
{
    static const char *const limit_opts[] = {"--limit", "--max-memory"};
    int k = 1;
    int done = 0;
    for (int i = 1; i < *argc; i++) {
        const char *v = NULL;
        int r = done ? 0 : hl_cli_opt_value(*argc, argv, &i, "--plugin", &v);
        for (size_t o = 0; !done && r == 0 && o < 2; o++) {
            r = hl_cli_opt_value(*argc, argv, &i, limit_opts[o], &v);
            if (r < 0 || (r > 0 && !*v)) {
                *exit_code = hl_cli_usage_error(NULL, "%s needs %s", limit_opts[o],
                                                o == 0 ? "NAME=VALUE (hoplite --help lists "
                                                         "the limits)"
                                                       : "a SIZE (bytes, KiB, MiB, GiB)");
                return 0;
            }
            if (r > 0 && !take_limit(limit_opts[o], v)) {
                *exit_code = HL_EXIT_USAGE;
                return 0;
            }
            if (r > 0)
                r = 2; /* taken */
        }
        if (r == 2)
            continue;
        if (!done && strcmp(argv[i], "--") == 0)
            done = 1;
        if (r == 0) {
            argv[k++] = argv[i];
            continue;
        }
        if (r < 0 || !*v) {
            *exit_code = hl_cli_usage_error(NULL, "--plugin needs a PATH (a plug-in's .so file)");
            return 0;
        }
        const char **grown = realloc(cli_plugins.paths, (cli_plugins.n + 1) * sizeof *grown);
        if (!grown) {
            fputs("hoplite: out of memory\n", stderr);
            *exit_code = HL_EXIT_FAILED;
            return 0;
        }
        cli_plugins.paths = grown;
        cli_plugins.paths[cli_plugins.n++] = v;
    }
    argv[k] = NULL;
    *argc = k;
    return 1;
}

void hl_cli_common_help(FILE *f)
{
    fputs("Options of every command:\n"
          "  --plugin PATH  load the component plug-in PATH (a shared library) before\n"
          "                 anything else; may be repeated (docs/plugins.md)\n"
          "  --limit NAME=VALUE  set a resource limit; may be repeated. VALUE: bytes, with\n"
          "                 an optional suffix KiB, MiB, GiB, TiB; or a count\n"
          "                 (docs/robustness.md, \"Limits\"). NAME, default, what:\n",
          f);
    for (int i = 0; i < HL_LIMIT_COUNT; i++) {
        char v[HL_LIMIT_TEXT];
        fprintf(f, "    %-17s %-9s %s\n", hl_limit_name((hl_limit_id)i),
                hl_limit_format((hl_limit_id)i, hl_limit_get(NULL, (hl_limit_id)i), v,
                                sizeof v),
                hl_limit_what((hl_limit_id)i));
    }
    fputs("  --max-memory SIZE  the same as --limit memory=SIZE\n"
          "\n",
          f);
}

void hl_cli_exit_codes_help(FILE *f)
{
    hl_cli_common_help(f);
    fputs("Exit codes:\n"
          "  0  success\n"
          "  1  the simulation or check failed (numerical failure, component failure)\n"
          "  2  wrong usage (unknown option, missing argument, bad number)\n"
          "  3  unreadable or invalid input (missing file, malformed netlist, model error)\n",
          f);
}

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
    if (!d)
        return;
    for (size_t i = 0; i < hl_diag_count(d); i++)
        hl_cli_print_msg(hl_diag_get(d, i), f);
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

int hl_cli_is_help(const char *arg)
{
    return strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0;
}

int hl_cli_opt_value(int argc, char **argv, int *i, const char *name, const char **value)
{
    const char *a = argv[*i];
    size_t n = strlen(name);
    if (strncmp(a, name, n) != 0)
        return 0;
    if (a[n] == '=' && name[1] == '-') {
        /* "--name=VALUE"; short options take their value as the next argument only. */
        *value = a + n + 1;
        return 1;
    }
    if (a[n] != '\0')
        return 0;
    if (*i + 1 >= argc)
        return -1;
    *i += 1;
    *value = argv[*i];
    return 1;
}

int hl_cli_parse_double(const char *s, double *out)
{
    if (!s || !*s || strchr(" \t\n\r\f\v", s[0]))
        return 0;
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

int hl_cli_parse_long(const char *s, long *out)
{
    if (!s || !*s || strchr(" \t\n\r\f\v", s[0]))
        return 0;
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE)
        return 0;
    *out = v;
    return 1;
}

hl_status hl_cli_registry(hl_registry **out, hl_diag *d)
{
    *out = NULL;
    hl_registry *r = hl_registry_create(d);
    if (!r) {
        /* hl_registry_create has said why (the unit system failed to load). */
        return HL_ERR_INTERNAL;
    }
    hl_status s = hl_library_register(r, d);
    for (size_t i = 0; s == HL_OK && i < cli_plugins.n; i++)
        s = hl_plugin_load(r, cli_plugins.paths[i], hl_where_none(), d);
    if (s != HL_OK) {
        hl_registry_destroy(r);
        return s;
    }
    *out = r;
    return HL_OK;
}

hl_status hl_cli_load_model(const hl_registry *reg, const char *path, hl_diag *d,
                            hl_model **out)
{
    const hl_netlist_limits *lim = &cli_limits.netlist;
    return hl_hmf_is_hmf_path(path) ? hl_hmf_read_with_limits(reg, path, lim, d, out, NULL)
                                    : hl_netlist_read(reg, path, lim, d, out);
}

hl_status hl_cli_load_model_plugins(hl_registry *reg, const char *path, hl_diag *d,
                                    hl_model **out)
{
    const hl_netlist_limits *lim = &cli_limits.netlist;
    return hl_hmf_is_hmf_path(path) ? hl_hmf_read_with_limits(reg, path, lim, d, out, NULL)
                                    : hl_netlist_read_with_plugins(reg, path, lim, d, out);
}
