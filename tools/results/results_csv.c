/* hoplite CLI — CSV results (docs/cli.md, "CSV results").
 *
 * Row 1: "time" and the full names of the logged variables; row 2: their SI units ("s"
 * first; a dimensionless signal has an empty unit); then one row per logged sample. Values
 * use %.17g, which reads back to the same double; NaN and Inf print as glibc writes them
 * ("nan", "inf", "-inf"), which common CSV readers accept. Lines end in "\n".
 */
#include <hoplite/results.h>

#include <string.h>

/* A field, quoted as RFC 4180 asks when it holds a separator, a quote or a line break. */
static void csv_field(FILE *f, const char *s)
{
    if (!s)
        s = "";
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (const char *p = s; *p; p++) {
        if (*p == '"')
            fputc('"', f);
        fputc(*p, f);
    }
    fputc('"', f);
}

hl_status hl_results_write_csv(const hl_model *m, FILE *f, hl_diag *d)
{
    size_t nv = hl_results_nvars(m), ns = hl_results_nsamples(m);

    fputs("time", f);
    for (size_t i = 0; i < nv; i++) {
        fputc(',', f);
        csv_field(f, hl_results_name(m, i));
    }
    fputs("\ns", f);
    for (size_t i = 0; i < nv; i++) {
        fputc(',', f);
        csv_field(f, hl_results_unit(m, i));
    }
    fputc('\n', f);

    const double *t = hl_results_time(m);
    for (size_t k = 0; k < ns; k++) {
        fprintf(f, "%.17g", t[k]);
        for (size_t i = 0; i < nv; i++)
            fprintf(f, ",%.17g", hl_results_values(m, i)[k]);
        fputc('\n', f);
        if (ferror(f))
            break;
    }
    if (ferror(f))
        return hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                             "cannot write the CSV results (write error)");
    return HL_OK;
}
