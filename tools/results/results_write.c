/* hoplite — writing a run's results to a file by name: the format from the extension or the
 * caller, the atomic output file (hoplite/files.h), and messages that name the path and the
 * system's reason (hoplite/results.h). */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>
#include <unistd.h>

#include <hoplite/results.h>

#include "results_priv.h"

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), k = strlen(tail);
    if (n < k)
        return 0;
    for (size_t i = 0; i < k; i++) {
        char c = s[n - k + i];
        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
        if (c != tail[i])
            return 0;
    }
    return 1;
}

hl_results_format hl_results_format_of(const char *path)
{
    if (path && ends_with(path, ".mat"))
        return HL_RESULTS_MAT;
    if (path && ends_with(path, ".csv"))
        return HL_RESULTS_CSV;
    return HL_RESULTS_JSON;
}

const char *hl_results_format_name(hl_results_format f)
{
    switch (f) {
    case HL_RESULTS_CSV:
        return "CSV";
    case HL_RESULTS_MAT:
        return "MAT-file";
    case HL_RESULTS_JSON:
    case HL_RESULTS_AUTO:
        break;
    }
    return "JSON";
}

char *hl_run_id_make(char *buf)
{
    unsigned char r[16];
    ssize_t got = getrandom(r, sizeof r, GRND_NONBLOCK);
    if (got != (ssize_t)sizeof r) {
        /* no entropy yet (early boot): time and pid, still distinct between runs */
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        unsigned long long a = (unsigned long long)ts.tv_sec * 1000000000ull +
                               (unsigned long long)ts.tv_nsec;
        unsigned long long b = ((unsigned long long)getpid() << 32) ^ (uintptr_t)buf;
        memcpy(r, &a, 8);
        memcpy(r + 8, &b, 8);
    }
    static const char hex[] = "0123456789abcdef";
    for (int i = 0; i < 16; i++) {
        buf[2 * i] = hex[r[i] >> 4];
        buf[2 * i + 1] = hex[r[i] & 15];
    }
    buf[32] = '\0';
    return buf;
}

hl_status hl_results_to_stream(const hl_model *m, const hl_results_meta *meta, FILE *f,
                               hl_results_format fmt, hl_diag *d)
{
    const char *what = fmt == HL_RESULTS_CSV ? "CSV" : "JSON";
    if (hl_results_streamed(m))
        return hl_diag_error(d, HL_ERR_STATE, hl_where_none(),
                             "the run streamed its samples; they are not in memory to write");
    int err = fmt == HL_RESULTS_CSV ? hl_results_csv_to(m, meta, f)
                                    : hl_results_json_to(m, meta, f);
    if (err == ENOMEM)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                             "out of memory while writing the %s results", what);
    if (err)
        return hl_diag_error(d, HL_ERR_WRITE, hl_where_none(), "cannot write the %s results: %s",
                             what, strerror(err));
    return HL_OK;
}

hl_status hl_results_write(const hl_model *m, const hl_results_meta *meta, const char *path,
                           const hl_write_opts *wo, hl_diag *d)
{
    hl_results_format fmt = wo && wo->format != HL_RESULTS_AUTO ? wo->format
                                                                : hl_results_format_of(path);
    if (hl_results_streamed(m))
        return hl_diag_error(d, HL_ERR_STATE, hl_where_file(path, 0),
                             "the run streamed its samples (hl_results_stream); they are not "
                             "in memory to write again");
    long in = hl_model_find_input(m, path);
    if (in >= 0) {
        const char *what = NULL, *read = hl_model_input(m, (size_t)in, &what);
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_file(path, 0),
                             "the output file '%s' is one of the model's inputs (the %s '%s'); "
                             "choose another name",
                             path, what, read);
    }
    hl_out_file o;
    hl_status s;
    if (fmt == HL_RESULTS_MAT && hl_mat_version_for(m, wo ? wo->mat_version : 0) == 73) {
        /* matio writes HDF5 by name */
        s = hl_out_open_named(&o, path, "MAT-file", d);
        if (s != HL_OK)
            return s;
        o.no_sync = !(wo && wo->sync);
        s = hl_mat73_write_file(m, meta, o.named, path, d);
        if (s != HL_OK) {
            hl_out_abort(&o);
            return s;
        }
        return hl_out_commit(&o, d);
    }
    const char *what = fmt == HL_RESULTS_CSV   ? "CSV results"
                       : fmt == HL_RESULTS_MAT ? "MAT-file"
                                               : "JSON results";
    s = hl_out_open(&o, path, what, d);
    if (s != HL_OK)
        return s;
    o.no_sync = !(wo && wo->sync);
    int err = fmt == HL_RESULTS_CSV   ? hl_results_csv_to(m, meta, o.f)
              : fmt == HL_RESULTS_MAT ? hl_mat5_write(m, meta, o.f)
                                      : hl_results_json_to(m, meta, o.f);
    if (err == ENOMEM) {
        hl_out_abort(&o);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                             "out of memory while writing the %s '%s'", what, path);
    }
    /* a write error is reported by the commit, with the path and the reason */
    return hl_out_commit(&o, d);
}
