/* hoplite — the command line program: dispatch to one subcommand (ARCHITECTURE §4).
 * The CLI never calls setlocale(): numbers are read and written in the "C" locale. */
#include <string.h>

#include "cli.h"

typedef struct subcommand {
    const char *name;
    int (*run)(int argc, char **argv);
    void (*help)(FILE *f);
    const char *summary;
} subcommand;

static const subcommand commands[] = {
    {"run", hl_cmd_run, hl_cmd_run_help, "run a netlist and write its results"},
    {"check", hl_cmd_check, hl_cmd_check_help, "load and check a netlist, run nothing"},
    {"components", hl_cmd_components, hl_cmd_components_help,
     "list the component library or describe one type"},
    {"import", hl_cmd_import, hl_cmd_import_help, "convert a Hopsan model (.hmf) to a netlist"},
    {"validate", hl_cmd_validate, hl_cmd_validate_help,
     "run a Hopsan validation case (.hvc) and compare with its reference"},
    {"plot", hl_cmd_plot, hl_cmd_plot_help, "plot results (and measured data) as PNG or SVG"},
    {"render", hl_cmd_render, hl_cmd_render_help, "draw the block diagram of a netlist"},
    {"batch", hl_cmd_batch, hl_cmd_batch_help,
     "run many variants and sweeps of a model in parallel, resumable"},
    {"diagnose", hl_cmd_diagnose, hl_cmd_diagnose_help,
     "find the effect a model misses against measured data, add it, show the gap shrink"},
    {"synth", hl_cmd_synth, hl_cmd_synth_help,
     "make test data from a model with a hidden effect, noise, offsets and delay"},
};

static const subcommand *find_command(const char *name)
{
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(commands[i].name, name) == 0)
            return &commands[i];
    return NULL;
}

static void main_help(FILE *f)
{
    fputs("Usage: hoplite COMMAND [ARGS...]\n"
          "       hoplite --version | --help | help [COMMAND]\n"
          "\n"
          "hoplite simulates fluid-power and mechatronic systems described by XML\n"
          "netlists, with transmission line modelling (TLM).\n"
          "\n"
          "Commands:\n",
          f);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-12s %s\n", commands[i].name, commands[i].summary);
    fputs("  help         show this help, or 'help COMMAND' for one command\n"
          "\n"
          "Options:\n"
          "  --version    print the version and exit\n"
          "  -h, --help   show this help\n"
          "\n"
          "'hoplite COMMAND --help' describes each command and its options.\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

int main(int argc, char **argv)
{
    /* --plugin PATH is an option of every command, wherever it stands (cli.h). */
    int common_exit = HL_EXIT_OK;
    if (!hl_cli_take_common(&argc, argv, &common_exit))
        return common_exit;
    if (argc < 2) {
        main_help(stderr);
        return HL_EXIT_USAGE;
    }
    const char *name = argv[1];
    if (hl_cli_is_help(name)) {
        main_help(stdout);
        return HL_EXIT_OK;
    }
    if (strcmp(name, "--version") == 0) {
        printf("hoplite %s\n", hl_version());
        return HL_EXIT_OK;
    }
    if (strcmp(name, "help") == 0) {
        if (argc < 3) {
            main_help(stdout);
            return HL_EXIT_OK;
        }
        if (argc > 3)
            return hl_cli_usage_error("help", "expected at most one COMMAND");
        const subcommand *c = find_command(argv[2]);
        if (!c)
            return hl_cli_usage_error(NULL, "unknown command '%s'", argv[2]);
        c->help(stdout);
        return HL_EXIT_OK;
    }
    if (name[0] == '-')
        return hl_cli_usage_error(NULL, "unknown option '%s'", name);
    const subcommand *c = find_command(name);
    if (!c)
        return hl_cli_usage_error(NULL, "unknown command '%s'", name);
    return c->run(argc - 1, argv + 1);
}
