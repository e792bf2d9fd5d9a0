/* hoplite CLI — subcommands and the helpers they share (tools/cli.c).
 *
 * Each subcommand is one file (cmd_<name>.c) with an entry point taking the arguments after
 * the subcommand name (argv[0] is the subcommand name) and returning the process exit code
 * (ARCHITECTURE §4): 0 success, 1 the simulation or check failed, 2 wrong usage, 3
 * unreadable or invalid input. Human messages go to stderr, one per line; machine output
 * goes to files, or to stdout when asked.
 */
#ifndef HOPLITE_TOOLS_CLI_H
#define HOPLITE_TOOLS_CLI_H

#include <stdio.h>

#include <hoplite/hoplite.h>

enum {
    HL_EXIT_OK = 0,
    HL_EXIT_FAILED = 1, /* the simulation or check failed */
    HL_EXIT_USAGE = 2,  /* wrong usage: unknown option, missing argument, bad number */
    HL_EXIT_INPUT = 3   /* unreadable or invalid input */
};

/* Subcommands. */
int hl_cmd_run(int argc, char **argv);
int hl_cmd_check(int argc, char **argv);
int hl_cmd_components(int argc, char **argv);
void hl_cmd_run_help(FILE *f);
void hl_cmd_check_help(FILE *f);
void hl_cmd_components_help(FILE *f);
int hl_cmd_import(int argc, char **argv);   /* cmd_import.c */
int hl_cmd_validate(int argc, char **argv); /* cmd_validate.c */
void hl_cmd_import_help(FILE *f);
void hl_cmd_validate_help(FILE *f);
int hl_cmd_plot(int argc, char **argv);   /* cmd_plot.c */
int hl_cmd_render(int argc, char **argv); /* cmd_render.c */
void hl_cmd_plot_help(FILE *f);
void hl_cmd_render_help(FILE *f);
int hl_cmd_batch(int argc, char **argv); /* cmd_batch.c */
void hl_cmd_batch_help(FILE *f);
int hl_cmd_diagnose(int argc, char **argv); /* cmd_diagnose.c */
int hl_cmd_synth(int argc, char **argv);    /* cmd_synth.c */
void hl_cmd_diagnose_help(FILE *f);
void hl_cmd_synth_help(FILE *f);

/* The exit-code paragraph every --help ends with. */
void hl_cli_exit_codes_help(FILE *f);

/* Print one message to f as one line, formatted by hl_msg_format. */
void hl_cli_print_msg(const hl_msg *msg, FILE *f);
/* Print every message of d (all levels), in order. */
void hl_cli_print_diag(const hl_diag *d, FILE *f);

/* Print "hoplite CMD: <text>" and a pointer to --help on stderr; returns HL_EXIT_USAGE. */
int hl_cli_usage_error(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* "-h" or "--help". */
int hl_cli_is_help(const char *arg);

/* Match option `name` ("--stop", "-o") at argv[*i], as "NAME VALUE" or "--NAME=VALUE".
 * Returns 1 and sets *value (advancing *i past a separate value) when it matches, 0 when
 * argv[*i] is another option, -1 when it matches but the value is missing. */
int hl_cli_opt_value(int argc, char **argv, int *i, const char *name, const char **value);

/* Strict numbers: the whole string must be the number (leading/trailing blanks refused).
 * parse_double refuses NaN and Inf. Return 1 on success, 0 otherwise. */
int hl_cli_parse_double(const char *s, double *out);
int hl_cli_parse_long(const char *s, long *out);

/* Create a registry with the built-in library registered into *out, then every
 * --plugin of the command line (hl_cli_take_common) loaded into it. On failure *out is
 * NULL and the messages are in d. */
hl_status hl_cli_registry(hl_registry **out, hl_diag *d);
/* Load a model file: a Hopsan model (.hmf, imported) or a hoplite netlist. The plug-ins
 * a netlist names must already be in reg (loaded by hl_cli_load_model_plugins, or by
 * --plugin): reg is only read, so several threads may load models from one registry. */
hl_status hl_cli_load_model(const hl_registry *reg, const char *path, hl_diag *d,
                            hl_model **out);
/* The same, loading the netlist's <plugin> elements into reg as they are read
 * (hl_netlist_read_with_plugins). A subcommand's first load of the model its command line
 * names goes through this one (later loads of the same model may use hl_cli_load_model).
 * Changes reg: not while another thread uses it. Plug-ins stay loaded until
 * hl_registry_destroy(reg), which comes after the model's destroy. */
hl_status hl_cli_load_model_plugins(hl_registry *reg, const char *path, hl_diag *d,
                                    hl_model **out);

/* Options of every subcommand (docs/cli.md, "Options of every command"): --plugin PATH
 * (repeatable; also --plugin=PATH). main() takes them out of argv before dispatching, up to
 * a "--", so no subcommand's parser sees them, and hl_cli_registry() loads them. Returns
 * 1 to go on, or 0 with *exit_code set (a usage error, already reported). */
int hl_cli_take_common(int *argc, char **argv, int *exit_code);
/* The --plugin paths taken from the command line, in order (for a subcommand that starts
 * other hoplite processes and passes them on). */
size_t hl_cli_nplugins(void);
const char *hl_cli_plugin(size_t i);
/* The "Options of every command" paragraph of --help (hl_cli_exit_codes_help prints it). */
void hl_cli_common_help(FILE *f);
/* The limits of --limit NAME=VALUE and --max-memory SIZE (options of every command, taken
 * by hl_cli_take_common; docs/robustness.md, "Limits"): a field not set is 0, the default.
 * hl_cli_load_model* read with them; a subcommand passes the record (or the part it needs)
 * to every other reader. Forked batch workers inherit them. */
const hl_limits *hl_cli_limits(void);
/* hl_run_opts_default() with the results memory limit (--max-memory) set. */
hl_run_opts hl_cli_run_opts(void);

#endif
