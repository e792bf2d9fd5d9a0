/* hoplite — components/signal private: reading two numeric columns of a CSV file (or text).
 *
 * Shared by signal.table (a trace over time) and signal.lookup (a 1D table y(x)); the code
 * is in signal_csv.c. Everything here runs in init(), never in step(): it allocates, and
 * reports failures through hl_comp_fail() with "file:line[:column]" locations.
 *
 * Format (ARCHITECTURE §4 results are readable as they are):
 *   - cells separated by ',' (or ';' or a tab, whichever the first content line uses
 *     first); blank lines and lines starting with '#' are skipped; "\r\n" line ends are
 *     accepted; cells may be wrapped in double quotes and padded with blanks;
 *   - an optional header row of column names: the first content line, when any of its
 *     cells is not a number;
 *   - an optional units row right after the header: a line none of whose cells is a
 *     number;
 *   - data rows: the two chosen columns must hold finite numbers; other columns are not
 *     read, so they may hold anything.
 */
#ifndef HOPLITE_SIGNAL_CSV_H
#define HOPLITE_SIGNAL_CSV_H

#include <stddef.h>

#include <hoplite/component.h>

/* How a column is chosen. */
typedef struct sig_csv_col {
    const char *param; /* the parameter that names it, for messages ("column", "inid") */
    const char *spec;  /* header name or 1-based number; NULL when index is used */
    long index;        /* 0-based column number when spec is NULL */
} sig_csv_col;

/* The rows read: x_i = xy[2i], y_i = xy[2i+1]; line[i] is the row's line in the source. */
typedef struct sig_csv_xy {
    double *xy;
    int *line;
    size_t n;
} sig_csv_xy;

/* How to read. */
typedef struct sig_csv_opts {
    const char *file_param; /* parameter messages about the source name ("file") */
    const char *label;      /* the source's name in messages (a path, or "text") */
    size_t skip_lines;      /* lines dropped from the top before anything is read */
    /* When not NULL, x must increase strictly in file order; a row that does not fails
     * with "<label>:<line>: <x_name> X is not greater than Y on the row before; ...". */
    const char *x_name;
    /* Nonzero when the source is the netlist's own text (a `text` parameter): messages may
     * quote its cells. A file's content is never quoted (it may be any file the netlist
     * names: docs/robustness.md, "Trust"): messages give the line, column and what is
     * wrong there. */
    int quote;
} sig_csv_opts;

/* Read a whole regular file, at most SIG_CSV_MAX_BYTES, into a NUL-terminated malloc'd
 * buffer. NULL with errno set: EISDIR for a folder, EINVAL for anything else that is not a
 * regular file (a device, a FIFO: never waited on), EFBIG for a file over the limit. */
#define SIG_CSV_MAX_BYTES ((size_t)256 << 20)
char *sig_csv_read_file(const char *path);

/* Parse buf (modified in place) and fill out (malloc'd; free with sig_csv_xy_free). On
 * failure returns the status of hl_comp_fail() and leaves out empty. At least one data
 * row is required. */
hl_status sig_csv_parse(hl_comp *c, char *buf, const sig_csv_opts *o, const sig_csv_col *x,
                        const sig_csv_col *y, sig_csv_xy *out);

void sig_csv_xy_free(sig_csv_xy *t);

#endif
