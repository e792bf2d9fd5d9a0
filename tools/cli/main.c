/* hoplite — the command line program: dispatch to one subcommand (ARCHITECTURE §4).
 * The CLI never calls setlocale(): numbers are read and written in the "C" locale. */
#include <string.h>

#include "cli.h"

extern const hl_cli_cmd hl_cmd_run, hl_cmd_check, hl_cmd_components, hl_cmd_import,
    hl_cmd_validate, hl_cmd_plot, hl_cmd_render, hl_cmd_batch, hl_cmd_diagnose, hl_cmd_synth, hl_cmd_studio;

static const hl_cli_cmd *const commands[] = {
    &hl_cmd_run,  &hl_cmd_check,  &hl_cmd_components, &hl_cmd_import, &hl_cmd_validate,
    &hl_cmd_plot, &hl_cmd_render, &hl_cmd_batch,      &hl_cmd_diagnose, &hl_cmd_synth, &hl_cmd_studio,
    NULL,
};

const hl_cli_cmd *const *hl_cli_commands(void)
{
    return commands;
}

const hl_cli_cmd *hl_cli_find(const char *name)
{
    for (size_t i = 0; commands[i]; i++)
        if (strcmp(commands[i]->name, name) == 0)
            return commands[i];
    return NULL;
}

static void main_help(FILE *f)
{
    fputs("Usage: hoplite COMMAND [ARGS...]\n"
          "       hoplite --version | --help | help [COMMAND | limits]\n"
          "\n"
          "hoplite simulates fluid-power and mechatronic systems described by XML\n"
          "netlists, with transmission line modelling (TLM).\n"
          "\n"
          "Commands:\n",
          f);
    for (size_t i = 0; commands[i]; i++)
        fprintf(f, "  %-12s %s\n", commands[i]->name, commands[i]->summary);
    fputs("  help         show this help, or 'help COMMAND' for one command\n"
          "  help limits  the resource limits of --limit, their defaults\n"
          "\n"
          "Options:\n"
          "  --version    print the version and exit\n"
          "  --bash-completion, --man\n"
          "               print the bash completion script or the man page (roff), both\n"
          "               generated from the option tables; meson install installs them\n"
          "  -h, --help   show this help\n"
          "\n"
          "'hoplite COMMAND --help' describes each command and its options.\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

static int dispatch(hl_cli *cli, int argc, char **argv)
{
    if (argc < 2) {
        main_help(stderr);
        return HL_EXIT_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "-h") == 0 || strcmp(name, "--help") == 0) {
        main_help(stdout);
        return HL_EXIT_OK;
    }
    if (strcmp(name, "--bash-completion") == 0 || strcmp(name, "--man") == 0) {
        if (argc > 2)
            return hl_cli_usage_error(NULL, "%s takes no arguments", name);
        if (name[2] == 'b')
            hl_cli_bash_completion(stdout);
        else
            hl_cli_man_page(stdout);
        return fflush(stdout) == 0 ? HL_EXIT_OK : HL_EXIT_FAILED;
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
        if (strcmp(argv[2], "limits") == 0) {
            hl_cli_limits_help(stdout);
            return HL_EXIT_OK;
        }
        const hl_cli_cmd *c = hl_cli_find(argv[2]);
        if (!c)
            return hl_cli_usage_error(NULL, "unknown command '%s'", argv[2]);
        hl_cli_help(c, stdout);
        return HL_EXIT_OK;
    }
    if (name[0] == '-')
        return hl_cli_usage_error(NULL, "unknown option '%s'", name);
    const hl_cli_cmd *c = hl_cli_find(name);
    if (!c)
        return hl_cli_usage_error(NULL, "unknown command '%s'", name);
    return hl_cli_main(c, cli, argc - 1, argv + 1);
}

int main(int argc, char **argv)
{
    /* --plugin, --limit, --max-memory are options of every command, wherever they stand */
    hl_cli cli;
    memset(&cli, 0, sizeof cli);
    int code = HL_EXIT_OK;
    hl_cli_guard_install();
    if (hl_cli_take_common(&cli, &argc, argv, &code))
        code = dispatch(&cli, argc, argv);
    hl_cli_free(&cli);
    return code;
}
