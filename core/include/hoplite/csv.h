/* hoplite tools — the one CSV record scanner of the readers of tables: hoplite's own CSV
 * results (results_read.c) and measured data (diagnose/measured.c).
 *
 * Records are lines of fields separated by `sep`; a field in double quotes may hold the
 * separator, line breaks and "" for a quote. Blank lines are skipped; a record ends at LF,
 * CRLF or a lone CR. The fields of the current record are NUL-terminated copies in f[0..n),
 * owned by the scanner and replaced by the next call. Options:
 *   trim    blanks (space, tab) outside quotes are not part of a field;
 *   strict  a NUL byte anywhere, or a quote inside an unquoted field, is an error;
 *   max_columns, max_field   limits (0: none): more fields in a record, or more bytes in a
 *           field, is an error.
 * An error stops the scan: hl_csv_next() returns its kind, with the line it is reported at.
 */
#ifndef HOPLITE_CSV_SCAN_H
#define HOPLITE_CSV_SCAN_H

#include <stddef.h>

#include "api.h"

typedef enum hl_csv_error {
    HL_CSV_OK = 0,
    HL_CSV_UNTERMINATED,     /* a quoted field runs to the end of the data */
    HL_CSV_TEXT_AFTER_QUOTE, /* something other than a separator or line end follows it */
    HL_CSV_NUL,              /* strict: a NUL byte */
    HL_CSV_QUOTE_IN_FIELD,   /* strict: a quote inside an unquoted field */
    HL_CSV_FIELD_LIMIT,      /* a field longer than max_field */
    HL_CSV_COLUMN_LIMIT,     /* more than max_columns fields */
    HL_CSV_NOMEM
} hl_csv_error;

typedef struct hl_csv {
    const char *p, *end;
    int line;  /* 1-based line of the next byte */
    char sep;
    int trim, strict;
    size_t max_columns, max_field;
    char **f;  /* fields of the current record */
    size_t n, cap;
    int rec_line;  /* line where the current record starts */
    int err_line;  /* line an error is reported at (the record's, or the byte's for NUL and
                      a stray quote) */
    char *fb;      /* the field being read */
    size_t fcap;
} hl_csv;

/* A scanner over len bytes of buf (not copied: it must outlive the scanner). */
HL_API void hl_csv_init(hl_csv *c, const char *buf, size_t len, char sep);
/* The next record into f[0..n): HL_CSV_OK, with n == 0 at the end of the data. */
HL_API hl_csv_error hl_csv_next(hl_csv *c);
HL_API void hl_csv_free(hl_csv *c);

#endif
