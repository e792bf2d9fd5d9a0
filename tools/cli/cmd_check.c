/* hoplite check — load a netlist and check it (hl_model_check) without running it.
 *
 * Prints every message (warnings included) to stderr; on success one line to stdout. The
 * exit code is the class of the first failure's status (hl_status_exit_code): a malformed
 * or inconsistent netlist is invalid input (3), a component whose init() refuses its
 * parameters is a failed check (1).
 */
#include <string.h>

#include "cli.h"
#include <hoplite/netlist.h>

void hl_cmd_check_help(FILE *f)
{
    fputs("Usage: hoplite check MODEL\n"
          "(a MODEL ending in .hmf is a Hopsan model, imported first)\n"
          "\n"
          "Load the netlist MODEL and check it as 'hoplite run' would before running:\n"
          "the XML, component types, ports and connections (one C and one Q port per\n"
          "power node), parameters (units, expressions, ranges), subsystems, log\n"
          "requests, signal ordering, and each component's initialisation. Nothing is\n"
          "run and nothing is written. Every problem found is printed to standard error,\n"
          "one per line, with the file and line, component or variable it concerns.\n"
          "\n"
          "Options:\n"
          "  -h, --help   show this help\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

int hl_cmd_check(int argc, char **argv)
{
    static const char *const cmd = "check";
    const char *model = NULL;
    int opts_done = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (!opts_done && arg[0] == '-' && arg[1] != '\0') {
            if (strcmp(arg, "--") == 0) {
                opts_done = 1;
                continue;
            }
            if (hl_cli_is_help(arg)) {
                hl_cmd_check_help(stdout);
                return HL_EXIT_OK;
            }
            return hl_cli_usage_error(cmd, "unknown option '%s'", arg);
        }
        if (model)
            return hl_cli_usage_error(cmd, "unexpected argument '%s'", arg);
        model = arg;
    }
    if (!model)
        return hl_cli_usage_error(cmd, "missing MODEL (a netlist file)");

    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite check: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    hl_status s = hl_cli_registry(&reg, d);
    if (s == HL_OK)
        s = hl_cli_load_model_plugins(reg, model, d, &m);
    hl_run_opts opts = hl_cli_run_opts();
    if (s == HL_OK)
        s = hl_model_check_opts(m, &opts);
    if (s == HL_OK) {
        size_t warnings = 0;
        for (size_t i = 0; i < hl_diag_count(d); i++)
            warnings += hl_diag_get(d, i)->level == HL_LEVEL_WARNING;
        if (warnings)
            printf("%s: model '%s' checked: no errors, %zu warning%s\n", model,
                   hl_model_name(m), warnings, warnings == 1 ? "" : "s");
        else
            printf("%s: model '%s' checked: no problems found\n", model, hl_model_name(m));
    }
    hl_cli_print_diag(d, stderr);
    int code = hl_status_exit_code(s);
    if (s != HL_OK && code == HL_EXIT_OK)
        code = HL_EXIT_FAILED;
    if (m)
        hl_model_destroy(m);
    if (reg)
        hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return code;
}
