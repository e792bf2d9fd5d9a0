/* hoplite CLI — the subcommands, the one option parser they share, and the helpers of the
 * command line (tools/cli/cli.c).
 *
 * Each subcommand is one file (cmd_<name>.c) defining an hl_cli_cmd: its name, its help
 * text, the table of its options and positional arguments, the record its arguments are
 * parsed into, and the function that runs it. hl_cli_main() parses the arguments by the
 * table (a usage error runs nothing and exits 2; --help prints the help generated from the
 * same table), then calls the command with the options of every command (hl_cli: --plugin,
 * --limit, --max-memory, taken out of argv by main() wherever they stand). Nothing is
 * process-wide: the record is passed down. The tables are plain data, so that shell
 * completion and a man page can be generated from them too (hl_cli_commands()).
 *
 * Exit codes (ARCHITECTURE §4): 0 success, 1 the simulation or check failed, 2 wrong usage,
 * 3 unreadable or invalid input. Human messages go to stderr, one per line; machine output
 * goes to files, or to stdout when asked.
 */
#ifndef HOPLITE_TOOLS_CLI_H
#define HOPLITE_TOOLS_CLI_H

#include <stddef.h>
#include <stdio.h>

#include <hoplite/hoplite.h>
#include <hoplite/files.h>
#include <hoplite/job.h>
#include <hoplite/util.h>

enum {
    HL_EXIT_OK = 0,
    HL_EXIT_FAILED = 1, /* the simulation or check failed */
    HL_EXIT_USAGE = 2,  /* wrong usage: unknown option, missing argument, bad number */
    HL_EXIT_INPUT = 3,  /* unreadable or invalid input */
    HL_EXIT_OUTPUT = 4  /* an output file could not be written (disk full, permission) */
};

/* The options of every command (docs/cli.md, "Options of every command"). */
typedef struct hl_cli {
    hl_limits limits;      /* --limit NAME=VALUE, --max-memory SIZE; 0 fields: defaults */
    const char **plugins;  /* --plugin PATH, in order (argv's strings) */
    size_t nplugins;
    hl_trust trust;        /* --allow-plugins, --allow-paths, --plugin-dir DIR (else
                              $HOPLITE_TRUSTED_PLUGINS) */
    const char *argv0;     /* the program as started */
} hl_cli;

/* Report a fatal signal or an exit() inside a plug-in, naming it and its component, and
 * make either a failure (exit code 1) (guard.c). Once, at the start of main(). */
void hl_cli_guard_install(void);

/* ------------------------------------------------------------ the option tables ---- */

typedef enum hl_opt_kind {
    HL_OPT_FLAG,   /* no value; sets an int field to 1 */
    HL_OPT_STRING, /* a const char * field (the last one given counts) */
    HL_OPT_LIST,   /* repeatable; appended to an hl_cli_list field */
    HL_OPT_DOUBLE, /* a double field, a finite number in [min, max] */
    HL_OPT_LONG,   /* a long field, a whole number in [min, max] */
    HL_OPT_CUSTOM  /* only the option's take() function */
} hl_opt_kind;

/* The values of a repeatable option (and the positional arguments), in order; the parser
 * allocates room for as many as there are arguments. */
typedef struct hl_cli_list {
    const char **v;
    size_t n;
} hl_cli_list;

enum hl_opt_flags {
    HL_OPT_ABOVE_MIN = 1u << 0, /* a number must be > min, not only >= min */
    HL_OPT_NONEMPTY = 1u << 1,  /* an empty value is refused like a missing one */
    HL_OPT_SECONDS = 1u << 2    /* HL_OPT_DOUBLE: a time, plain seconds or with a unit of
                                   time ("5 s", "20 ms", "2 min"), as in a netlist */
};

/* The field offset of an option that has none. */
#define HL_NOFIELD ((size_t)-1)

typedef struct hl_cli_opt hl_cli_opt;
struct hl_cli_opt {
    const char *name;  /* "--stop", "-o" */
    const char *alias; /* another spelling ("-j" of "--jobs"), or NULL */
    hl_opt_kind kind;
    const char *meta;  /* the value's name in the help ("T", "FILE"); NULL for a flag */
    const char *help;  /* the help text; '\n' separates its lines */
    size_t field;      /* offset of the destination in the command's argument record */
    size_t seen;       /* offset of an int set to 1 when the option is given, or HL_NOFIELD */
    double min, max;   /* range of a number */
    unsigned flags;    /* hl_opt_flags */
    const char *bad;   /* a bad value's message: "OPTION 'VALUE': BAD" */
    const char *needs; /* a missing value's message "OPTION needs NEEDS" (NULL: "option
                          OPTION needs a value") */
    /* Called with each value after the generic checks (HL_OPT_LIST: before it is
     * appended; HL_OPT_CUSTOM: to take it); returns 1 to go on, or 0 after reporting the
     * problem with hl_cli_usage_error(cmd, ...). May be NULL. */
    int (*take)(void *args, const hl_cli_opt *o, const char *value, const char *cmd);
    void (*more_help)(FILE *f); /* printed after the option's help (may be NULL) */
};

typedef struct hl_cli_cmd {
    const char *name;          /* "run" */
    const char *usage;         /* after "Usage: hoplite NAME ": "MODEL [options]" */
    const char *summary;       /* one line for the main help */
    const char *about;         /* the help's text before the options */
    const hl_cli_opt *opts;    /* terminated by an entry with name NULL */
    size_t min_args, max_args; /* positional arguments (max_args SIZE_MAX: any number) */
    size_t args_field;         /* offset of the hl_cli_list of positional arguments */
    const char *missing;       /* message when fewer than min_args ("missing MODEL ...") */
    const char *notes;         /* the help's text after the options, or NULL */
    size_t args_size;          /* size of the argument record */
    void (*defaults)(void *args); /* fill the defaults into the zeroed record; may be NULL */
    int (*run)(const hl_cli *cli, void *args); /* returns the exit code */
} hl_cli_cmd;

/* Every subcommand, NULL-terminated, in the order of the main help (main.c). */
const hl_cli_cmd *const *hl_cli_commands(void);
/* The command by name, or NULL. */
const hl_cli_cmd *hl_cli_find(const char *name);

/* Parse argv (argv[0] is the command's name) into a new argument record by the command's
 * table, then run the command. --help prints the help and returns 0; a usage error is
 * reported and returns HL_EXIT_USAGE. */
int hl_cli_main(const hl_cli_cmd *cmd, const hl_cli *cli, int argc, char **argv);
/* The command's --help text, generated from its table. */
void hl_cli_help(const hl_cli_cmd *cmd, FILE *f);

/* Take the options of every command out of argv (up to a "--"), into *cli. Returns 1 to go
 * on, or 0 with *exit_code set (a usage error, already reported). */
int hl_cli_take_common(hl_cli *cli, int *argc, char **argv, int *exit_code);
/* Free what hl_cli_take_common allocated. */
void hl_cli_free(hl_cli *cli);
/* The "Options of every command" and exit-code paragraphs every --help ends with. */
void hl_cli_exit_codes_help(FILE *f);
/* 'hoplite help limits': every resource limit, its default and what it bounds. */
void hl_cli_limits_help(FILE *f);
/* The options of every command (--plugin, --limit, --max-memory), NULL-terminated: for
 * the help, shell completion and the man page. */
const hl_cli_opt *hl_cli_common_opts(void);

/* The bash completion script and the man page (roff), generated from the tables of every
 * command (docgen.c): 'hoplite --bash-completion', 'hoplite --man'. */
void hl_cli_bash_completion(FILE *f);
void hl_cli_man_page(FILE *f);

/* ------------------------------------------------------------------- helpers ---- */

/* The job options of a command: the model, the common limits and plug-ins. */
hl_job_opts hl_cli_job_opts(const hl_cli *cli, const char *model);

/* Print one message to f as one line, formatted by hl_msg_format. */
void hl_cli_print_msg(const hl_msg *msg, FILE *f);
/* Print every message of d (all levels), in order; or only those above info. */
void hl_cli_print_diag(const hl_diag *d, FILE *f);
void hl_cli_print_problems(const hl_diag *d, FILE *f);

/* Warnings in d (--strict turns them into a failure). */
size_t hl_cli_count_warnings(const hl_diag *d);

/* The exit code of a status: its class (hl_status_exit_code), and never 0 for a failure. */
int hl_cli_exit_code(hl_status s);

/* Print "hoplite CMD: <text>" and a pointer to --help on stderr; returns HL_EXIT_USAGE. */
int hl_cli_usage_error(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;


/* Split each value of a list option at commas into one list of names, empty ones left out
 * (a malloc'd array of malloc'd copies; free with hl_cli_names_free). NULL when out of
 * memory. */
char **hl_cli_split_names(const hl_cli_list *l, size_t *n);
void hl_cli_names_free(char **names, size_t n);
/* An option check: a comma list without empty names ("VAR[,VAR...]"). */
int hl_cli_check_names(void *args, const hl_cli_opt *o, const char *value, const char *cmd);
/* An option check: "NAME=VALUE" with a non-empty NAME. */
int hl_cli_check_assign(void *args, const hl_cli_opt *o, const char *value, const char *cmd);

/* ------------------------------------------------------- the drawing library ---- */

/* The drawing library's functions (libhoplite-draw, hoplite/draw_api.h), loaded on first
 * use: only the commands that draw map OSMesa. NULL with a message in d naming the library
 * when it cannot be loaded. */
struct hl_draw_api;
const struct hl_draw_api *hl_cli_draw(const hl_cli *cli, hl_diag *d);
/* One of hoplite's libraries loaded only by the commands that need it (draw_load.c): the
 * file `env` names, else `soname`; `call` turns the address of `symbol` into the API table
 * of `version` (NULL: another version). NULL after a message that names the library
 * (`what`: "drawing") and how to get it (`package`, or `env`). */
typedef const void *(*hl_cli_api_call)(void *sym, int version);
const void *hl_cli_load_api(const char *env, const char *soname, const char *package,
                            const char *what, const char *symbol, int version,
                            hl_cli_api_call call, hl_diag *d);

#endif
