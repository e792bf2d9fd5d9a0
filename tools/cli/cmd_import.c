/* hoplite import — read a Hopsan model (.hmf) and write it as a hoplite netlist
 * (docs/import.md, docs/cli.md). The written netlist runs the same as the .hmf does with
 * `hoplite run`: both are the same definition tree.
 */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/hmf.h>
#include <hoplite/netlist.h>

#include "cli.h"

typedef struct import_args {
    hl_cli_list pos; /* FILE.hmf */
    const char *out; /* -o MODEL.xml, "-": standard output */
} import_args;

static const hl_cli_opt import_opts[] = {
    {"-o", NULL, HL_OPT_STRING, "FILE", "the netlist to write ('-': standard output); required",
     offsetof(import_args, out), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};

static int import(const hl_cli *cli, void *vargs)
{
    static const char *const cmd = "import";
    const import_args *a = vargs;
    const char *in = a->pos.v[0], *outp = a->out;
    if (!outp)
        return hl_cli_usage_error(cmd, "missing -o MODEL.xml (the netlist to write)");
    if (strcmp(outp, in) == 0 || hl_same_file(outp, in))
        return hl_cli_usage_error(cmd, "the output file '%s' is the Hopsan model itself", outp);

    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite import: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    hl_job_opts o = hl_cli_job_opts(cli, in);
    hl_job *job = NULL;
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    hl_status s = hl_job_create(&o, d, &job);
    /* a Hopsan model whatever its name: the importer, not the netlist reader */
    if (s == HL_OK)
        s = hl_hmf_read_with_limits(hl_job_registry(job), in, &o.limits.netlist, d, &m, &info);
    if (s == HL_OK)
        s = hl_job_check(job, m);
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
    hl_hmf_info_free(info);
    if (m)
        hl_model_destroy(m);
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return hl_cli_exit_code(s);
}

const hl_cli_cmd hl_cmd_import = {
    "import",
    "FILE.hmf -o MODEL.xml",
    "convert a Hopsan model (.hmf) to a netlist",
    "Read the Hopsan model FILE.hmf (settings, system parameters, components,\n"
    "start values, subsystems, system ports, connections) and write it as a\n"
    "hoplite netlist. Every Hopsan component type goes through one mapping table\n"
    "(docs/import.md); a type with no hoplite counterpart is an error naming it.\n"
    "Component names are kept as Hopsan wrote them, or mangled reversibly when\n"
    "hoplite does not allow them (docs/import.md, \"Names\"). The model is\n"
    "checked (as by 'hoplite check') before it is written.",
    import_opts,
    1,
    1,
    offsetof(import_args, pos),
    "missing FILE.hmf (a Hopsan model)",
    NULL,
    sizeof(import_args),
    NULL,
    import,
};
