/* hoplite — status codes and diagnostics.
 *
 * One X-macro list generates the status enum and its message table (the SUNDIALS way).
 * Every function that can fail returns an hl_status; the details (what, where, what to do)
 * go into an hl_diag list that the caller owns. Library code never prints and never exits:
 * the command line decides what to show.
 */
#ifndef HOPLITE_STATUS_H
#define HOPLITE_STATUS_H

#include <stddef.h>

#include "api.h"

#ifdef __cplusplus
extern "C" {
#endif

/* X(name, exit-class, default text). exit-class is the CLI exit code the status maps to:
 * 1 simulation/check failed, 2 wrong usage, 3 unreadable or invalid input, 4 an output could
 * not be written (full disk, no permission, a read-only target: the input was fine). */
#define HL_STATUS_LIST(X)                                                                    \
    X(HL_OK, 0, "ok")                                                                        \
    X(HL_ERR_NOMEM, 1, "out of memory")                                                      \
    X(HL_ERR_USAGE, 2, "wrong usage")                                                        \
    X(HL_ERR_IO, 3, "cannot read or write a file")                                           \
    X(HL_ERR_PARSE, 3, "malformed input")                                                    \
    X(HL_ERR_LIMIT, 3, "input exceeds a configured limit")                                   \
    X(HL_ERR_UNKNOWN_TYPE, 3, "unknown component type")                                      \
    X(HL_ERR_UNKNOWN_NAME, 3, "unknown name")                                                \
    X(HL_ERR_DUPLICATE, 3, "duplicate name")                                                 \
    X(HL_ERR_CONNECT, 3, "invalid connection")                                               \
    X(HL_ERR_UNCONNECTED, 3, "required port not connected")                                  \
    X(HL_ERR_UNIT, 3, "wrong unit")                                                          \
    X(HL_ERR_EXPR, 3, "invalid parameter expression")                                        \
    X(HL_ERR_RANGE, 3, "value out of range")                                                 \
    X(HL_ERR_LOOP, 3, "algebraic loop among signal blocks")                                  \
    X(HL_ERR_TYPE_TABLE, 3, "invalid component type table")                                  \
    X(HL_ERR_STATE, 2, "operation not allowed in the model's current state")                 \
    X(HL_ERR_INIT, 1, "component initialisation failed")                                     \
    X(HL_ERR_NUMERIC, 1, "numerical failure during the run")                                 \
    X(HL_ERR_COMPONENT, 1, "component reported a failure")                                   \
    X(HL_ERR_INTERNAL, 1, "internal error")                                                  \
    X(HL_ERR_STOPPED, 1, "the run was stopped before its stop time")                         \
    X(HL_ERR_WRITE, 4, "cannot write an output file")                                         \
    X(HL_ERR_DENIED, 3, "not allowed without the user's consent")

typedef enum hl_status {
#define HL_X_ENUM(name, exitc, text) name,
    HL_STATUS_LIST(HL_X_ENUM)
#undef HL_X_ENUM
        HL_STATUS_COUNT
} hl_status;

/* The default one-line text of a status ("unknown component type"). Never NULL. */
HL_API const char *hl_status_text(hl_status s);
/* The short symbolic name ("HL_ERR_UNKNOWN_TYPE"). Never NULL. */
HL_API const char *hl_status_name(hl_status s);
/* The command-line exit code class of a status (0 to 4), ARCHITECTURE §4. */
HL_API int hl_status_exit_code(hl_status s);

typedef enum hl_level { HL_LEVEL_INFO, HL_LEVEL_WARNING, HL_LEVEL_ERROR } hl_level;

/* One message: what failed and where. Fields that do not apply are NULL / 0 / NaN.
 * All strings are owned by the hl_diag list that holds the message. */
typedef struct hl_msg {
    hl_level level;
    hl_status status;
    char *file;      /* source file (netlist, CSV, plug-in), or NULL */
    int line;        /* 1-based line in file, 0 when unknown */
    char *component; /* full component name ("load.cyl"), or NULL */
    char *variable;  /* variable or parameter name ("P1.p", "x_pa"), or NULL */
    double time;     /* simulation time in s, NaN when not during a run */
    char *text;      /* the message itself, one sentence with what to do where it helps */
} hl_msg;

/* A growable list of messages. Create with hl_diag_create, destroy with hl_diag_destroy.
 * Not thread-safe: one list per thread of use. */
typedef struct hl_diag hl_diag;

HL_API hl_diag *hl_diag_create(void);
HL_API void hl_diag_destroy(hl_diag *d);
HL_API void hl_diag_clear(hl_diag *d);
HL_API size_t hl_diag_count(const hl_diag *d);
HL_API const hl_msg *hl_diag_get(const hl_diag *d, size_t i);
/* Number of messages at HL_LEVEL_ERROR. */
HL_API size_t hl_diag_errors(const hl_diag *d);

/* Where a message points. Zero-initialise and fill what is known; time = NaN when unknown
 * (use HL_WHERE_NONE or hl_where_file()). */
typedef struct hl_where {
    const char *file;
    int line;
    const char *component;
    const char *variable;
    double time;
} hl_where;

HL_API hl_where hl_where_none(void);
HL_API hl_where hl_where_file(const char *file, int line);

/* Append a message (printf-style text). Returns status unchanged, so that error paths read
 * `return hl_diag_add(d, HL_ERR_UNIT, HL_LEVEL_ERROR, w, "...")`. d may be NULL (message
 * dropped). On allocation failure the message is dropped and the status still returned. */
HL_API hl_status hl_diag_add(hl_diag *d, hl_status s, hl_level lvl, hl_where w,
                             const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Shorthand for an error-level message. */
HL_API hl_status hl_diag_error(hl_diag *d, hl_status s, hl_where w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Format message i as one line: "file:line: component 'c', variable 'v', t=…: text".
 * Writes at most n bytes including the terminator; returns the length it wanted. */
HL_API int hl_msg_format(const hl_msg *m, char *buf, size_t n);

/* Copy every message of src to the end of dst. */
HL_API hl_status hl_diag_append(hl_diag *dst, const hl_diag *src);

#ifdef __cplusplus
}
#endif
#endif
