/* Fuzz target: the measured-data CSV reader of `hoplite diagnose`
 * (tools/diagnose/measured.c, docs/effects.md "Measured data") from a memory buffer.
 *
 * The input up to its first NUL byte is the data file (hl_measured_parse); what follows
 * the NUL, when there is one, is a map file (hl_measured_apply_map). A data file that reads
 * is then bound (hl_measured_bind) against a made-up model whose variables' SI units come
 * from the name's last part (".p" Pa, ".x" m, ".q" m^3/s, ".T" K, anything else with a '.'
 * dimensionless; a name without '.' is not a variable), and each bound channel is sampled
 * with hl_channel_at.
 *
 * Properties checked beyond "no crash, no leak, no sanitizer report": status and output
 * agree and a failure has a message; data that reads has at least one channel and one row,
 * every channel holds at most one sample per row, finite values and strictly increasing
 * times, and its variable is its column's name until a map renames it; after a map or a
 * bind every channel still has a variable and a unit; a bound channel has at least
 * HL_MEAS_MIN_SAMPLES samples and a gap threshold that is not negative.
 */
#include <math.h>
#include <string.h>

#include "fuzz_common.h"
#include <hoplite/measured.h>

static const char *unit_of(void *ctx, const char *var)
{
    (void)ctx;
    const char *dot = strrchr(var, '.');
    if (!dot)
        return NULL;
    static const char *const units[][2] = {
        {".p", "Pa"}, {".x", "m"}, {".q", "m^3/s"}, {".T", "K"}};
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (strcmp(dot, units[i][0]) == 0)
            return units[i][1];
    return "";
}

static void check_parsed(const hl_measured *m, const hl_diag *d)
{
    if (m->nch == 0 || m->nrows == 0 || !m->ch || !m->file || !m->time_unit)
        fz_fail("measured data that reads has no channel or no row", d);
    for (size_t i = 0; i < m->nch; i++) {
        const hl_channel *c = &m->ch[i];
        if (!c->column || !c->var || !c->unit || strcmp(c->column, c->var) != 0)
            fz_fail("a channel's column, variable or unit is missing", d);
        if (c->n > m->nrows)
            fz_fail("a channel has more samples than the file has rows", d);
        for (size_t k = 0; k < c->n; k++)
            if (!isfinite(c->t[k]) || !isfinite(c->v[k]) || (k > 0 && !(c->t[k] > c->t[k - 1])))
                fz_fail("a channel with a non-finite sample or a time not increasing", d);
    }
}

static void check_named(const hl_measured *m, const hl_diag *d)
{
    for (size_t i = 0; i < m->nch; i++)
        if (!m->ch[i].var || !m->ch[i].unit)
            fz_fail("a channel lost its variable or unit", d);
    if (!m->time_unit)
        fz_fail("the time unit is missing", d);
}

static void sample_bound(const hl_measured *m, const hl_diag *d)
{
    for (size_t i = 0; i < m->nch; i++) {
        const hl_channel *c = &m->ch[i];
        if (c->n < HL_MEAS_MIN_SAMPLES || !c->si_unit || c->gap < 0.0)
            fz_fail("a bound channel with too few samples, no SI unit or a negative gap", d);
        double t0 = c->t[0], t1 = c->t[c->n - 1], v = 0.0;
        for (int k = -1; k <= 9; k++) {
            double t = t0 + (t1 - t0) * (double)k / 8.0;
            int in = hl_channel_at(c, t, &v);
            if (in && !(t >= t0 && t <= t1))
                fz_fail("hl_channel_at gave a value outside the channel's time span", d);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    hl_diag *d = hl_diag_create();
    if (!d)
        return 0;
    const char *text = (const char *)data;
    const char *nul = size ? memchr(text, '\0', size) : NULL;
    size_t len = nul ? (size_t)(nul - text) : size;
    hl_measured *m = NULL;
    hl_status s = hl_measured_parse(text, len, "fuzz.csv", d, &m);
    if ((s == HL_OK) != (m != NULL))
        fz_fail("hl_measured_parse: status and output disagree", d);
    if (s != HL_OK && hl_diag_errors(d) == 0)
        fz_fail("hl_measured_parse failed without a message", d);
    if (m) {
        check_parsed(m, d);
        if (nul) {
            s = hl_measured_apply_map(m, nul + 1, size - len - 1, "fuzz-map.csv", d);
            if (s != HL_OK && hl_diag_errors(d) == 0)
                fz_fail("hl_measured_apply_map failed without a message", d);
            check_named(m, d);
        }
        if (s == HL_OK) {
            s = hl_measured_bind(m, fz_registry(), unit_of, NULL, d);
            if (s != HL_OK && hl_diag_errors(d) == 0)
                fz_fail("hl_measured_bind failed without a message", d);
            check_named(m, d);
            if (s == HL_OK)
                sample_bound(m, d);
        }
        hl_measured_free(m);
    }
    hl_diag_destroy(d);
    return 0;
}
