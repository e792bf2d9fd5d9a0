/* hoplite diagnose — measured data: reading, mapping to model variables, resampling.
 *
 * The file format (docs/effects.md, "Measured data"): CSV, comma-separated, RFC 4180
 * quoting. Row 1 names the columns: the first is time, the others name model variables by
 * full name ("pA.out", "cyl.P1.p"; Hopsan-style names for imported models). An optional
 * row 2 gives units ("s", "bar", "mm"): it is a units row when its first cell is not a
 * number. Then one row per time, strictly increasing. An empty cell means "no sample of this
 * channel at this time": channels may be logged at different rates and may have gaps.
 * A map file (--map) is the same CSV dialect with rows "column,variable[,unit]" that rename
 * columns and give (or replace) their units.
 *
 * The parser takes a buffer and its length (so it can be fuzzed: hl_measured_parse) and
 * never reads past it; it keeps the channels as read, with unit text, values not converted.
 * hl_measured_bind() then checks the names and units against a model and converts to SI.
 */
#ifndef HOPLITE_DIAGNOSE_MEASURED_H
#define HOPLITE_DIAGNOSE_MEASURED_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/hoplite.h>

/* One measured channel: its own samples (t strictly increasing), no missing values. */
typedef struct hl_channel {
    char *column;  /* column name as written in the file */
    char *var;     /* model variable (after the map; = column without a map) */
    char *unit;    /* unit as written ("" when none given) */
    char *si_unit; /* after bind: the model variable's SI unit */
    size_t n;
    double *t;     /* s (after bind; the time column's unit is applied at parse) */
    double *v;     /* as read; SI after bind */
    double gap;    /* after bind: spacing above which two neighbours are a gap, s */
} hl_channel;

typedef struct hl_measured {
    char *file;      /* name used in messages */
    char *time_unit; /* unit of the time column ("" = s) */
    size_t nrows;    /* data rows */
    hl_channel *ch;
    size_t nch;
    int bound;       /* 1 after hl_measured_bind */
    hl_limits lim;   /* the limits it was read with, in effect; a map is read with them */
} hl_measured;

/* Default limits of the reader (bad input is an error, never a crash); hl_limits'
 * max_measured_columns and max_measured_field (--limit measured-columns=N,
 * measured-field=SIZE) set others. */
enum { HL_MEAS_MAX_COLUMNS = 4096, HL_MEAS_MAX_FIELD = 4096 };
/* Fewest samples a channel needs to be diagnosed. */
enum { HL_MEAS_MIN_SAMPLES = 20 };

/* Parse measured data from buf[0..len). name is used in messages (file:line). On failure
 * *out is NULL and d holds the reason (HL_ERR_PARSE: malformed; HL_ERR_RANGE: time not
 * strictly increasing; HL_ERR_LIMIT: too many columns or too long a field). */
HL_API hl_status hl_measured_parse(const char *buf, size_t len, const char *name, hl_diag *d,
                                   hl_measured **out);
/* The same with limits (NULL: the defaults): max_measured_columns, max_measured_field. */
HL_API hl_status hl_measured_parse_with_limits(const char *buf, size_t len, const char *name,
                                               const hl_limits *lim, hl_diag *d, hl_measured **out);
/* Read a whole file into a malloc'd buffer (*buf, *len; caller frees), refusing one larger
 * than max bytes (HL_ERR_LIMIT) and naming the path in every message. */
HL_API hl_status hl_measured_slurp(const char *path, size_t max, hl_diag *d, char **buf,
                                   size_t *len);
/* Read a file (bounded to 256 MiB) and parse it. */
HL_API hl_status hl_measured_read(const char *path, hl_diag *d, hl_measured **out);
/* The same with limits (NULL: the defaults): max_measured_bytes bounds the file. */
HL_API hl_status hl_measured_read_with_limits(const char *path, const hl_limits *lim, hl_diag *d,
                                              hl_measured **out);
HL_API void hl_measured_free(hl_measured *m);

/* Apply a map file's text: rename columns to variables, set units. A map row naming a
 * column the data does not have is an error (HL_ERR_UNKNOWN_NAME). */
HL_API hl_status hl_measured_apply_map(hl_measured *m, const char *buf, size_t len,
                                       const char *name, hl_diag *d);

/* Check every channel against the model (initialised, or at least checked: its variables
 * are listed by hl_model_nvariables) and convert values to SI:
 *   - a variable that the model does not have: HL_ERR_UNKNOWN_NAME (with a suggestion);
 *   - a unit of another dimension than the variable's: HL_ERR_UNIT;
 *   - fewer than HL_MEAS_MIN_SAMPLES samples in a channel: HL_ERR_RANGE.
 * unit_of(var) gives the model variable's SI unit ("Pa"; NULL when there is no such
 * variable). */
typedef const char *(*hl_unit_of_fn)(void *ctx, const char *var);
HL_API hl_status hl_measured_bind(hl_measured *m, const hl_registry *reg, hl_unit_of_fn unit_of,
                                  void *ctx, hl_diag *d);

/* Value of channel c at time t by linear interpolation between its samples; returns 0 (no
 * value) outside the channel's time span or inside a gap, 1 otherwise. */
HL_API int hl_channel_at(const hl_channel *c, double t, double *v);

#endif
