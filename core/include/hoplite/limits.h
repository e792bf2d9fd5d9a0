/* hoplite — resource limits of every reader and of the results buffers, in one record
 * (docs/robustness.md, "Limits").
 *
 * hl_limits holds every limit a user can set: those of the netlist reader (hl_netlist_limits,
 * which the .hmf importer shares: file size and subsystem depth), the results buffers
 * (hl_run_opts.max_log_bytes), the reference data of a validation case, the batch plan and
 * the measured data of `hoplite diagnose`. A field left 0 takes its default, so a record
 * zero-filled (or filled before a field was added) is the defaults. Each limit has a name
 * ("file-size", "memory"): the command line sets it with --limit NAME=VALUE, and a message
 * about an exceeded limit names the option that raises it (hl_limit_hint). Exceeding a limit
 * is HL_ERR_LIMIT.
 */
#ifndef HOPLITE_LIMITS_H
#define HOPLITE_LIMITS_H

#include <stddef.h>

#include "api.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What opening a model may load and read beyond the model file itself (docs/robustness.md,
 * "Trust"): the readers of netlists and Hopsan models follow it when their limits carry
 * one (hl_netlist_limits.trust), and the job layer always gives one (hl_job_opts). A zero
 * record is the safe policy: no plug-in a netlist names is loaded (one loaded before under
 * the same file name, as by --plugin, stands in for it), and subsystem and data files
 * (tables, lookups) are read only within the folder tree of the model file (for a model
 * read from memory: the current directory's). */
typedef struct hl_trust {
    int allow_plugins;      /* load every plug-in a netlist names (<plugin path>) */
    const char *plugin_dir; /* also load those within this folder tree; NULL: none */
    int allow_paths;        /* subsystem and data files anywhere */
} hl_trust;

/* Limits of the XML netlist reader (netlist/netlist.h); hl_netlist_limits_default() gives
 * the defaults. The .hmf importer uses all but max_attr_bytes. */
typedef struct hl_netlist_limits {
    size_t max_file_bytes;  /* one file (model or subsystem), default 64 MiB */
    int max_depth;          /* XML element nesting, default 64 */
    size_t max_attr_bytes;  /* one attribute value, default 64 KiB */
    int max_subsystem_depth; /* nested subsystem files, default 32 */
    size_t max_components;  /* components and subsystem items, whole model, default 1,000,000 */
    size_t max_elements;    /* XML elements of one file, default 4,000,000 (bounds the memory
                               of libxml2's tree: about 120 bytes an element) */
    const hl_trust *trust;  /* what the model may load and read beyond its file; NULL:
                               everything (the library readers' default, for a caller that
                               chose its files; hl_job passes its options' policy) */
} hl_netlist_limits;

typedef struct hl_limits {
    hl_netlist_limits netlist;   /* netlist files; .hmf files (size, subsystem depth) */
    size_t max_log_bytes;        /* results buffers, bytes (hl_run_opts.max_log_bytes),
                                    default 1 GiB */
    size_t max_ref_bytes;        /* reference data of a validation case, default 256 MiB */
    size_t max_plan_bytes;       /* one batch plan file, default 64 MiB */
    size_t max_plan_runs;        /* runs one batch plan expands to, default 1,000,000 */
    size_t max_measured_bytes;   /* measured data file of diagnose, default 256 MiB */
    size_t max_measured_columns; /* columns of measured data, default 4096 */
    size_t max_measured_field;   /* bytes in one field of measured data, default 4096 */
} hl_limits;

/* Every limit by name; the order of the list in messages and docs. */
typedef enum hl_limit_id {
    HL_LIMIT_FILE_SIZE,        /* "file-size" */
    HL_LIMIT_XML_DEPTH,        /* "xml-depth" */
    HL_LIMIT_ATTR_SIZE,        /* "attr-size" */
    HL_LIMIT_SUBSYSTEM_DEPTH,  /* "subsystem-depth" */
    HL_LIMIT_COMPONENTS,       /* "components" */
    HL_LIMIT_ELEMENTS,         /* "elements" */
    HL_LIMIT_MEMORY,           /* "memory" (also --max-memory) */
    HL_LIMIT_REF_SIZE,         /* "ref-size" */
    HL_LIMIT_PLAN_SIZE,        /* "plan-size" */
    HL_LIMIT_PLAN_RUNS,        /* "plan-runs" */
    HL_LIMIT_MEASURED_SIZE,    /* "measured-size" */
    HL_LIMIT_MEASURED_COLUMNS, /* "measured-columns" */
    HL_LIMIT_MEASURED_FIELD,   /* "measured-field" */
    HL_LIMIT_COUNT
} hl_limit_id;

/* The defaults, every field set. */
HL_API hl_limits hl_limits_default(void);
/* *in with every field that is 0 (or negative) replaced by its default; NULL: defaults. */
HL_API hl_limits hl_limits_effective(const hl_limits *in);

/* The limit's name ("file-size"), and a few words on what it bounds. NULL for a bad id. */
HL_API const char *hl_limit_name(hl_limit_id id);
HL_API const char *hl_limit_what(hl_limit_id id);
/* 1 when the limit is a number of bytes (its values take KiB, MiB, GiB), 0 a count. */
HL_API int hl_limit_is_bytes(hl_limit_id id);
/* The largest value the limit may be set to (the depths are bounded by libxml2's own
 * nesting limit and by the reader's recursion). */
HL_API size_t hl_limit_max(hl_limit_id id);
/* The value in effect in l (NULL: the default). */
HL_API size_t hl_limit_get(const hl_limits *l, hl_limit_id id);
/* Set one limit; v must be from 1 to hl_limit_max(id) (returns 0, l unchanged, if not). */
HL_API int hl_limit_set(hl_limits *l, hl_limit_id id, size_t v);

/* The id of a name, or -1. */
HL_API int hl_limit_find(const char *name);
/* A limit name close to `name` (for "did you mean"), or NULL. */
HL_API const char *hl_limit_suggest(const char *name);
/* Every name, comma-separated, into buf (truncated to n). */
HL_API void hl_limit_names(char *buf, size_t n);

/* Parse a value of limit id: a whole number, for a byte limit with an optional suffix KiB,
 * MiB, GiB or TiB (powers of 1024; any case; "B" or no suffix: bytes). From 1 to
 * hl_limit_max(id). Returns 1 and *out, or 0 with the reason in why (n bytes). */
HL_API int hl_limit_parse(hl_limit_id id, const char *text, size_t *out, char *why, size_t n);
/* A value as text: bytes as "64 MiB" when a whole number of KiB, MiB or GiB, else as
 * "1120000024 bytes (1.04 GiB)" or "200 bytes"; a count as "1000000". Returns buf. */
HL_API const char *hl_limit_format(hl_limit_id id, size_t v, char *buf, size_t n);
/* Bytes as hl_limit_format writes them, for sizes that are not a limit's value. */
HL_API const char *hl_bytes_format(double bytes, char *buf, size_t n);
/* How the user raises the limit: "raise it with --limit file-size=SIZE",
 * "raise it with --max-memory SIZE". Never NULL. */
HL_API const char *hl_limit_hint(hl_limit_id id);

/* HL_LIMIT_TEXT: enough for any hl_limit_format text. The largest depths (hl_limit_max):
 * libxml2 refuses nesting deeper than 256 on its own (XML_PARSE_HUGE is never set); each
 * subsystem level is a recursion of the readers, so their depth stays well inside a stack. */
enum { HL_LIMIT_TEXT = 64, HL_LIMIT_XML_DEPTH_MAX = 256, HL_LIMIT_SUBSYSTEM_DEPTH_MAX = 1000 };

#ifdef __cplusplus
}
#endif

#endif
