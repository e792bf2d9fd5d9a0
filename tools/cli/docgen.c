/* hoplite CLI — the bash completion and the man page, generated from the option tables
 * (hoplite --bash-completion, hoplite --man; tools/meson.build installs both). Nothing here
 * is written by hand per option: a new option in a cmd_*.c table appears in --help, in the
 * completion and in the man page alike.
 */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* ------------------------------------------------------------ bash completion ---- */

static int takes_value(const hl_cli_opt *o)
{
    return o->kind != HL_OPT_FLAG;
}

/* The names (and aliases) of a table's options, space-separated, with or without those
 * that take a value. */
static void names(FILE *f, const hl_cli_opt *opts, int valued_only)
{
    for (const hl_cli_opt *o = opts; o && o->name; o++) {
        if (valued_only && !takes_value(o))
            continue;
        fprintf(f, " %s", o->name);
        if (o->alias)
            fprintf(f, " %s", o->alias);
    }
}

void hl_cli_bash_completion(FILE *f)
{
    const hl_cli_cmd *const *cmds = hl_cli_commands();
    fputs("# bash completion for hoplite, generated from its option tables by\n"
          "# 'hoplite --bash-completion' (tools/cli/docgen.c). Installed by meson install into\n"
          "# share/bash-completion/completions/hoplite; or: source <(hoplite --bash-completion)\n"
          "_hoplite()\n"
          "{\n"
          "    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}\n"
          "    local common='",
          f);
    names(f, hl_cli_common_opts(), 0);
    fputs(" '\n    local common_valued='", f);
    names(f, hl_cli_common_opts(), 1);
    fputs(" '\n    local commands='", f);
    for (size_t i = 0; cmds[i]; i++)
        fprintf(f, " %s", cmds[i]->name);
    fputs(" help'\n"
          "    # the command: the first word that is not an option of every command or its value\n"
          "    local cmd='' i w skip=0\n"
          "    for ((i = 1; i < COMP_CWORD; i++)); do\n"
          "        w=${COMP_WORDS[i]}\n"
          "        if ((skip)); then skip=0; continue; fi\n"
          "        if [[ \" $common_valued \" == *\" $w \"* ]]; then skip=1; continue; fi\n"
          "        if [[ $w != -* ]]; then cmd=$w; break; fi\n"
          "    done\n"
          "    if [[ \" $common_valued \" == *\" $prev \"* ]]; then\n"
          "        [[ $prev == --plugin ]] && COMPREPLY=($(compgen -f -- \"$cur\"))\n"
          "        return\n"
          "    fi\n"
          "    if [[ -z $cmd ]]; then\n"
          "        COMPREPLY=($(compgen -W \"$commands --version --help $common\" -- \"$cur\"))\n"
          "        return\n"
          "    fi\n"
          "    local opts valued\n"
          "    case $cmd in\n",
          f);
    for (size_t i = 0; cmds[i]; i++) {
        fprintf(f, "    %s)\n        opts='", cmds[i]->name);
        names(f, cmds[i]->opts, 0);
        fputs(" --help'\n        valued='", f);
        names(f, cmds[i]->opts, 1);
        fputs(" '\n        ;;\n", f);
    }
    fputs("    help)\n"
          "        COMPREPLY=($(compgen -W \"${commands% help} limits\" -- \"$cur\"))\n"
          "        return\n"
          "        ;;\n"
          "    *) return ;;\n"
          "    esac\n"
          "    if [[ \" $valued \" == *\" $prev \"* ]]; then\n"
          "        COMPREPLY=($(compgen -f -- \"$cur\"))\n"
          "        return\n"
          "    fi\n"
          "    if [[ $cur == -* ]]; then\n"
          "        COMPREPLY=($(compgen -W \"$opts $common\" -- \"$cur\"))\n"
          "    elif [[ $cmd == components ]]; then\n"
          "        COMPREPLY=($(compgen -W \"$(\"${COMP_WORDS[0]}\" components 2>/dev/null |"
          " awk 'NR > 1 { print $1 }')\" -- \"$cur\"))\n"
          "    else\n"
          "        COMPREPLY=($(compgen -f -- \"$cur\"))\n"
          "    fi\n"
          "}\n"
          "complete -o filenames -F _hoplite hoplite\n",
          f);
}

/* ------------------------------------------------------------------ man page ---- */

/* Text as roff: backslashes escaped, '-' as \-, a line starting with '.' or '\'' guarded. */
static void roff(FILE *f, const char *s)
{
    int bol = 1;
    for (; s && *s; s++) {
        if (bol && (*s == '.' || *s == '\''))
            fputs("\\&", f);
        bol = *s == '\n';
        if (*s == '\\')
            fputs("\\e", f);
        else if (*s == '-')
            fputs("\\-", f);
        else
            fputc(*s, f);
    }
}

static void roff_para(FILE *f, const char *s)
{
    if (!s || !*s)
        return;
    fputs(".PP\n", f);
    roff(f, s);
    if (s[strlen(s) - 1] != '\n')
        fputc('\n', f);
}

static void man_opts(FILE *f, const hl_cli_opt *opts)
{
    for (const hl_cli_opt *o = opts; o && o->name; o++) {
        /* the tag on one line: .BI "NAME " META (bold name, italic value) */
        fputs(o->meta ? ".TP\n.BI \"" : ".TP\n.B \"", f);
        if (o->alias) {
            roff(f, o->alias);
            fputs(", ", f);
        }
        roff(f, o->name);
        if (o->meta) {
            fputs(" \" \"", f);
            roff(f, o->meta);
        }
        fputs("\"\n", f);
        /* the help's own line breaks are for the terminal: one paragraph here */
        for (const char *p = o->help ? o->help : ""; *p; p++) {
            char one[2] = {*p == '\n' ? ' ' : *p, '\0'};
            roff(f, one);
        }
        fputc('\n', f);
    }
}

void hl_cli_man_page(FILE *f)
{
    const hl_cli_cmd *const *cmds = hl_cli_commands();
    fprintf(f,
            ".\\\" Generated from hoplite's option tables by 'hoplite --man' (tools/cli/docgen.c).\n"
            ".TH HOPLITE 1 \"\" \"hoplite %s\" \"User Commands\"\n"
            ".SH NAME\n"
            "hoplite \\- simulate fluid\\-power and mechatronic systems (TLM)\n"
            ".SH SYNOPSIS\n",
            hl_version());
    for (size_t i = 0; cmds[i]; i++) {
        fputs(".B hoplite ", f);
        roff(f, cmds[i]->name);
        fputc('\n', f);
        const char *nl = strchr(cmds[i]->usage, '\n');
        size_t n = nl ? (size_t)(nl - cmds[i]->usage) : strlen(cmds[i]->usage);
        char usage[256];
        snprintf(usage, sizeof usage, "%.*s", (int)(n < sizeof usage ? n : sizeof usage - 1),
                 cmds[i]->usage);
        roff(f, usage);
        fputs("\n.br\n", f);
    }
    fputs(".B hoplite help\n[COMMAND | limits]\n.br\n"
          ".B hoplite\n\\-\\-version | \\-\\-help | \\-\\-bash\\-completion | \\-\\-man\n"
          ".SH DESCRIPTION\n"
          "hoplite simulates fluid\\-power and mechatronic systems described by XML netlists,\n"
          "with transmission line modelling (TLM). Each command below has its own\n"
          ".B \\-\\-help\n"
          "with the same text.\n"
          ".SH COMMANDS\n",
          f);
    for (size_t i = 0; cmds[i]; i++) {
        fputs(".SS \"", f);
        roff(f, cmds[i]->name);
        fputs(" \\(em ", f);
        roff(f, cmds[i]->summary);
        fputs("\"\n", f);
        roff_para(f, cmds[i]->about);
        man_opts(f, cmds[i]->opts);
        roff_para(f, cmds[i]->notes);
    }
    fputs(".SH OPTIONS OF EVERY COMMAND\n", f);
    man_opts(f, hl_cli_common_opts());
    fputs(".SH LIMITS\n.nf\n", f);
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    if (m) {
        hl_cli_limits_help(m);
        fclose(m);
        roff(f, text);
        free(text);
    }
    fputs(".fi\n"
          ".SH EXIT STATUS\n"
          ".TP\n0\nsuccess\n"
          ".TP\n1\nthe simulation or check failed (numerical failure, component failure; "
          "with \\-\\-strict, a warning)\n"
          ".TP\n2\nwrong usage (unknown option, missing argument, bad number)\n"
          ".TP\n3\nunreadable or invalid input (missing file, malformed netlist, model error)\n"
          ".SH SEE ALSO\n"
          "The documentation in the source tree: docs/cli.md, docs/netlist.md, "
          "docs/tutorial.md, docs/checks.md.\n",
          f);
}
