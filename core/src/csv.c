/* hoplite tools — the CSV record scanner (csv_scan.h). */
#include <hoplite/csv.h>

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void hl_csv_init(hl_csv *c, const char *buf, size_t len, char sep)
{
    memset(c, 0, sizeof *c);
    c->p = buf;
    c->end = buf + len;
    c->line = 1;
    c->sep = sep;
}

static void clear_fields(hl_csv *c)
{
    for (size_t i = 0; i < c->n; i++)
        free(c->f[i]);
    c->n = 0;
}

void hl_csv_free(hl_csv *c)
{
    clear_fields(c);
    free(c->f);
    free(c->fb);
    c->f = NULL;
    c->fb = NULL;
    c->cap = c->fcap = 0;
}

static hl_csv_error fail(hl_csv *c, hl_csv_error e, int line)
{
    c->err_line = line;
    return e;
}

/* Append ch to the field being read (*n bytes so far). */
static hl_csv_error field_add(hl_csv *c, size_t *n, char ch)
{
    size_t max = c->max_field ? c->max_field : SIZE_MAX - 2;
    if (*n >= max)
        return fail(c, HL_CSV_FIELD_LIMIT, c->rec_line);
    if (*n + 1 >= c->fcap) {
        size_t nc = c->fcap ? 2 * c->fcap : 256;
        if (nc > max + 1)
            nc = max + 1;
        if (nc < *n + 2)
            nc = *n + 2;
        char *nb = realloc(c->fb, nc);
        if (!nb)
            return fail(c, HL_CSV_NOMEM, c->rec_line);
        c->fb = nb;
        c->fcap = nc;
    }
    c->fb[(*n)++] = ch;
    return HL_CSV_OK;
}

static hl_csv_error field_push(hl_csv *c, size_t n)
{
    if (c->max_columns && c->n >= c->max_columns)
        return fail(c, HL_CSV_COLUMN_LIMIT, c->rec_line);
    if (c->n == c->cap) {
        size_t nc = c->cap ? 2 * c->cap : 16;
        char **nf = realloc(c->f, nc * sizeof *nf);
        if (!nf)
            return fail(c, HL_CSV_NOMEM, c->rec_line);
        c->f = nf;
        c->cap = nc;
    }
    char *s = malloc(n + 1);
    if (!s)
        return fail(c, HL_CSV_NOMEM, c->rec_line);
    if (n)
        memcpy(s, c->fb, n);
    s[n] = '\0';
    c->f[c->n++] = s;
    return HL_CSV_OK;
}

static void skip_blanks(hl_csv *c)
{
    while (c->p < c->end && (*c->p == ' ' || *c->p == '\t'))
        c->p++;
}

hl_csv_error hl_csv_next(hl_csv *c)
{
    clear_fields(c);
    while (c->p < c->end && (*c->p == '\n' || *c->p == '\r')) {
        if (*c->p == '\n')
            c->line++;
        c->p++;
    }
    if (c->p >= c->end)
        return HL_CSV_OK;
    c->rec_line = c->line;
    hl_csv_error e;
    for (;;) {
        size_t n = 0;
        if (c->trim)
            skip_blanks(c);
        if (c->p < c->end && *c->p == '"') {
            /* quoted: "" is a quote; the field may span lines */
            c->p++;
            for (;;) {
                if (c->p >= c->end)
                    return fail(c, HL_CSV_UNTERMINATED, c->rec_line);
                char ch = *c->p++;
                if (ch == '"') {
                    if (c->p < c->end && *c->p == '"')
                        c->p++;
                    else
                        break;
                }
                if (ch == '\n')
                    c->line++;
                if (c->strict && ch == '\0')
                    return fail(c, HL_CSV_NUL, c->line);
                if ((e = field_add(c, &n, ch)) != HL_CSV_OK)
                    return e;
            }
            if (c->trim)
                skip_blanks(c);
        } else {
            while (c->p < c->end && *c->p != c->sep && *c->p != '\n' && *c->p != '\r') {
                if (c->strict && *c->p == '\0')
                    return fail(c, HL_CSV_NUL, c->line);
                if (c->strict && *c->p == '"')
                    return fail(c, HL_CSV_QUOTE_IN_FIELD, c->line);
                if ((e = field_add(c, &n, *c->p++)) != HL_CSV_OK)
                    return e;
            }
            while (c->trim && n > 0 && (c->fb[n - 1] == ' ' || c->fb[n - 1] == '\t'))
                n--;
        }
        if ((e = field_push(c, n)) != HL_CSV_OK)
            return e;
        if (c->p >= c->end)
            return HL_CSV_OK;
        char ch = *c->p;
        if (ch == c->sep) {
            c->p++;
            continue;
        }
        if (ch == '\r' || ch == '\n') {
            /* LF, CRLF or a lone CR ends the record */
            if (ch == '\r')
                c->p++;
            if (c->p < c->end && *c->p == '\n')
                c->p++;
            c->line++;
            return HL_CSV_OK;
        }
        return fail(c, HL_CSV_TEXT_AFTER_QUOTE, c->rec_line);
    }
}
