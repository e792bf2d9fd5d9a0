/* hoplite — units through UDUNITS-2.
 *
 * Values are converted to SI at initialise; only dimensions travel through expressions.
 * A dimension is the SI-coherent udunits unit of a quantity (e.g. m-1.kg.s-2 for a pressure),
 * found by formatting a unit's definition in base units and dropping its scale factor and
 * offset. Plain numbers are "wildcards": SI values of whatever dimension the context wants
 * (Hopsan models write bare SI numbers everywhere).
 * Additions to the UDUNITS-2 database (ARCHITECTURE §6): rev = 2*pi rad, deg = degree.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <udunits2.h>

#include "internal.h"

struct hl_units {
    ut_system *sys;
    ut_unit *one;
};

struct hl_dim {
    int wild;
    ut_unit *u; /* NULL when wild */
};

hl_units *hl_units_create(hl_diag *d)
{
    /* The handler is process-wide in UDUNITS; ut_ignore keeps the library silent. */
    ut_set_error_message_handler(ut_ignore);
    hl_units *u = hl_calloc(1, sizeof *u);
    if (!u) {
        hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory for the unit system");
        return NULL;
    }
    u->sys = ut_read_xml(NULL);
    if (!u->sys) {
        hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                      "cannot load the UDUNITS-2 database (install udunits-bin / "
                      "libudunits2-data, or set UDUNITS2_XML_PATH)");
        free(u);
        return NULL;
    }
    u->one = ut_get_dimensionless_unit_one(u->sys);
    ut_unit *rad = ut_parse(u->sys, "rad", UT_ASCII);
    ut_unit *deg = ut_parse(u->sys, "degree", UT_ASCII);
    if (rad) {
        ut_unit *rev = ut_scale(2.0 * M_PI, rad);
        if (rev) {
            ut_map_name_to_unit("rev", UT_ASCII, rev);
            ut_map_name_to_unit("revolution", UT_ASCII, rev);
            ut_map_unit_to_name(rev, "rev", UT_ASCII);
            ut_free(rev);
        }
        ut_free(rad);
    }
    if (deg) {
        ut_map_name_to_unit("deg", UT_ASCII, deg);
        ut_free(deg);
    }
    return u;
}

void hl_units_destroy(hl_units *u)
{
    if (!u)
        return;
    ut_free_system(u->sys); /* frees `one` too */
    free(u);
}

/* Same dimension. ut_are_convertible() also accepts reciprocal units (it would convert s
 * to Hz by inverting the value), which a parameter must never do. */
static int same_dim(const hl_units *u, const ut_unit *a, const ut_unit *b)
{
    if (!ut_are_convertible(a, b))
        return 0;
    ut_unit *q = ut_divide(a, b);
    int ok = q && ut_are_convertible(q, u->one);
    if (q)
        ut_free(q);
    if (ok) {
        /* both dimensionless-convertible and reciprocal at once: a rad-like unit */
        ut_unit *p = ut_multiply(a, b);
        int recip = p && ut_are_convertible(p, u->one) && !ut_are_convertible(a, u->one);
        if (p)
            ut_free(p);
        ok = !recip;
    }
    return ok;
}

static hl_dim *dim_new(ut_unit *unit)
{
    hl_dim *d = hl_calloc(1, sizeof *d);
    if (!d) {
        ut_free(unit);
        return NULL;
    }
    d->u = unit;
    return d;
}

hl_dim *hl_dim_wild(void)
{
    hl_dim *d = hl_calloc(1, sizeof *d);
    if (d)
        d->wild = 1;
    return d;
}

hl_dim *hl_dim_copy(const hl_units *u, const hl_dim *a)
{
    (void)u;
    if (a->wild)
        return hl_dim_wild();
    ut_unit *c = ut_clone(a->u);
    return c ? dim_new(c) : NULL;
}

void hl_dim_free(hl_dim *d)
{
    if (!d)
        return;
    if (d->u)
        ut_free(d->u);
    free(d);
}

int hl_dim_is_wild(const hl_dim *d)
{
    return d->wild;
}

/* The SI-coherent unit of `unit`: its definition in base units without scale or offset. */
static ut_unit *si_of(const hl_units *u, const ut_unit *unit)
{
    char def[512];
    int n = ut_format(unit, def, sizeof def, UT_ASCII | UT_DEFINITION);
    if (n < 0 || (size_t)n >= sizeof def)
        return NULL;
    char *at = strchr(def, '@');
    if (at)
        *at = '\0';
    char *p = def;
    /* leading scale factor "100000 m-1.kg.s-2" or "0.01 1" */
    char *end;
    (void)strtod(p, &end);
    if (end != p)
        p = end;
    while (*p == ' ')
        p++;
    size_t len = strlen(p);
    while (len && p[len - 1] == ' ')
        p[--len] = '\0';
    if (*p == '\0' || strcmp(p, "1") == 0)
        return ut_clone(u->one);
    return ut_parse(u->sys, p, UT_ASCII);
}

static ut_unit *parse_unit(const hl_units *u, const char *unit)
{
    while (*unit == ' ')
        unit++;
    if (*unit == '\0')
        return ut_clone(u->one);
    ut_unit *r = ut_parse(u->sys, unit, UT_UTF8);
    if (!r) {
        /* UDUNITS wants no surrounding blanks */
        char buf[256];
        size_t n = strlen(unit);
        if (n >= sizeof buf)
            return NULL;
        memcpy(buf, unit, n + 1);
        while (n && buf[n - 1] == ' ')
            buf[--n] = '\0';
        r = ut_parse(u->sys, buf, UT_UTF8);
    }
    return r;
}

int hl_units_valid(const hl_units *u, const char *unit)
{
    if (strcmp(unit, HL_UNIT_ANY) == 0)
        return 1;
    ut_unit *r = parse_unit(u, unit);
    if (!r)
        return 0;
    ut_free(r);
    return 1;
}

hl_status hl_units_parse(const hl_units *u, const char *unit, hl_dim **dim)
{
    ut_unit *r = parse_unit(u, unit);
    if (!r)
        return HL_ERR_UNIT;
    ut_unit *si = si_of(u, r);
    ut_free(r);
    if (!si)
        return HL_ERR_UNIT;
    *dim = dim_new(si);
    return *dim ? HL_OK : HL_ERR_NOMEM;
}

/* UDUNITS computes scale factors with rounding error ("1 L" comes out as
 * 0.0010000000000000002 m^3, since L = dm^3 = 0.1^3 m^3). A converted value within two ulps
 * of a 15-significant-digit decimal is snapped to it, so that values written in decimal stay
 * the decimals a user expects; a genuine 16th or 17th digit is never touched. */
static double snap_decimal(double v)
{
    if (v == 0.0 || !isfinite(v))
        return v;
    char buf[32];
    snprintf(buf, sizeof buf, "%.15g", v);
    double r = strtod(buf, NULL);
    double ulp = nextafter(fabs(v), HUGE_VAL) - fabs(v);
    return fabs(r - v) <= 2.0 * ulp ? r : v;
}

hl_status hl_units_to_si(const hl_units *u, const char *unit, double value, double *si,
                         hl_dim **dim)
{
    ut_unit *r = parse_unit(u, unit);
    if (!r)
        return HL_ERR_UNIT;
    ut_unit *s = si_of(u, r);
    if (!s) {
        ut_free(r);
        return HL_ERR_UNIT;
    }
    cv_converter *cv = ut_get_converter(r, s);
    ut_free(r);
    if (!cv) {
        ut_free(s);
        return HL_ERR_UNIT;
    }
    *si = snap_decimal(cv_convert_double(cv, value));
    cv_free(cv);
    *dim = dim_new(s);
    return *dim ? HL_OK : HL_ERR_NOMEM;
}

hl_status hl_units_from_si(const hl_units *u, const hl_dim *dim, double si,
                           const char *declared, double *out)
{
    if (dim->wild || (declared && strcmp(declared, HL_UNIT_ANY) == 0)) {
        *out = si;
        return HL_OK;
    }
    ut_unit *decl = parse_unit(u, declared ? declared : "");
    if (!decl)
        return HL_ERR_UNIT;
    if (!same_dim(u, dim->u, decl)) {
        ut_free(decl);
        return HL_ERR_UNIT;
    }
    cv_converter *cv = ut_get_converter(dim->u, decl);
    ut_free(decl);
    if (!cv)
        return HL_ERR_UNIT;
    *out = snap_decimal(cv_convert_double(cv, si));
    cv_free(cv);
    return HL_OK;
}

hl_dim *hl_dim_mul(const hl_units *u, const hl_dim *a, const hl_dim *b)
{
    if (a->wild && b->wild)
        return hl_dim_wild();
    if (a->wild)
        return hl_dim_copy(u, b);
    if (b->wild)
        return hl_dim_copy(u, a);
    ut_unit *r = ut_multiply(a->u, b->u);
    return r ? dim_new(r) : NULL;
}

hl_dim *hl_dim_div(const hl_units *u, const hl_dim *a, const hl_dim *b)
{
    if (a->wild && b->wild)
        return hl_dim_wild();
    if (b->wild)
        return hl_dim_copy(u, a);
    /* a plain number over a dimension: the number is taken as dimensionless */
    ut_unit *r = a->wild ? ut_invert(b->u) : ut_divide(a->u, b->u);
    return r ? dim_new(r) : NULL;
}

hl_dim *hl_dim_pow(const hl_units *u, const hl_dim *a, int power)
{
    if (a->wild)
        return hl_dim_wild();
    (void)u;
    ut_unit *r = ut_raise(a->u, power);
    return r ? dim_new(r) : NULL;
}

hl_dim *hl_dim_root(const hl_units *u, const hl_dim *a, int root)
{
    if (a->wild)
        return hl_dim_wild();
    (void)u;
    ut_unit *r = ut_root(a->u, root);
    return r ? dim_new(r) : NULL;
}

hl_dim *hl_dim_add(const hl_units *u, const hl_dim *a, const hl_dim *b)
{
    if (a->wild)
        return hl_dim_copy(u, b);
    if (b->wild)
        return hl_dim_copy(u, a);
    if (!same_dim(u, a->u, b->u))
        return NULL;
    return hl_dim_copy(u, a);
}

int hl_dim_is_one(const hl_units *u, const hl_dim *a)
{
    return a->wild || ut_are_convertible(a->u, u->one);
}

void hl_dim_format(const hl_units *u, const hl_dim *a, char *buf, size_t n)
{
    (void)u;
    if (a->wild) {
        snprintf(buf, n, "a plain number");
        return;
    }
    if (ut_format(a->u, buf, n, UT_ASCII) < 0)
        snprintf(buf, n, "?");
}
