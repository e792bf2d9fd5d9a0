/* hoplite import — read a Hopsan model (.hmf) and write it as a hoplite netlist
 * (docs/import.md, docs/cli.md). The written netlist runs the same as the .hmf does with
 * `hoplite run`: both are the same definition tree.
 */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <hoplite/hmf.h>
#include <hoplite/netlist.h>
#include <hoplite/results.h>

void hl_cmd_import_help(FILE *f)
{
    fputs("Usage: hoplite import FILE.hmf -o MODEL.xml\n"
          "\n"
          "Read the Hopsan model FILE.hmf (settings, system parameters, components,\n"
          "start values, subsystems, system ports, connections) and write it as a\n"
          "hoplite netlist. Every Hopsan component type goes through one mapping table\n"
          "(docs/import.md); a type with no hoplite counterpart is an error naming it.\n"
          "Component names are kept as Hopsan wrote them, or mangled reversibly when\n"
          "hoplite does not allow them (docs/import.md, \"Names\"). The model is\n"
          "checked (as by 'hoplite check') before it is written.\n"
          "\n"
          "Options:\n"
          "  -o FILE      the netlist to write ('-': standard output); required\n"
          "  -h, --help   show this help\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

int hl_cmd_import(int argc, char **argv)
{
    static const char *const cmd = "import";
    const char *in = NULL, *outp = NULL;
    int opts_done = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (!opts_done && arg[0] == '-' && arg[1] != '\0') {
            if (strcmp(arg, "--") == 0) {
                opts_done = 1;
                continue;
            }
            if (hl_cli_is_help(arg)) {
                hl_cmd_import_help(stdout);
                return HL_EXIT_OK;
            }
            const char *v = NULL;
            int r = hl_cli_opt_value(argc, argv, &i, "-o", &v);
            if (r < 0)
                return hl_cli_usage_error(cmd, "option -o needs a value");
            if (r > 0) {
                outp = v;
                continue;
            }
            return hl_cli_usage_error(cmd, "unknown option '%s'", arg);
        }
        if (in)
            return hl_cli_usage_error(cmd, "unexpected argument '%s'", arg);
        in = arg;
    }
    if (!in)
        return hl_cli_usage_error(cmd, "missing FILE.hmf (a Hopsan model)");
    if (!outp)
        return hl_cli_usage_error(cmd, "missing -o MODEL.xml (the netlist to write)");
    if (strcmp(outp, in) == 0)
        return hl_cli_usage_error(cmd, "the output file '%s' is the Hopsan model itself", outp);

    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite import: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    hl_status s = hl_cli_registry(&reg, d);
    hl_run_opts opts = hl_cli_run_opts();
    if (s == HL_OK)
        s = hl_hmf_read_with_limits(reg, in, &hl_cli_limits()->netlist, d, &m, &info);
    if (s == HL_OK)
        s = hl_model_check_opts(m, &opts);
    if (s == HL_OK) {
        for (size_t i = 0; i < hl_hmf_info_ndropped(info); i++)
            hl_diag_add(d, HL_OK, HL_LEVEL_INFO, hl_where_file(in, 0),
                        "component '%s' (SignalSink, a plotting sink) is not imported: it has "
                        "no physics, and what it plotted is logged",
                        hl_hmf_info_dropped(info, i));
        if (strcmp(outp, "-") == 0) {
            char *text = NULL;
            size_t len = 0;
            s = hl_netlist_write_memory(m, &text, &len, d);
            if (s == HL_OK && (fwrite(text, 1, len, stdout) != len || fflush(stdout) != 0))
                s = hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                                  "cannot write to standard output");
            free(text);
        } else {
            s = hl_netlist_write(m, outp, d);
        }
    }
    hl_cli_print_diag(d, stderr);
    int code = hl_status_exit_code(s);
    if (s != HL_OK && code == HL_EXIT_OK)
        code = HL_EXIT_FAILED;
    hl_hmf_info_free(info);
    if (m)
        hl_model_destroy(m);
    if (reg)
        hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return code;
}
