/* hoplite — units through UDUNITS-2.
 *
 * Values are converted to SI at initialise; only dimensions travel through expressions.
 * A dimension is the SI-coherent udunits unit of a quantity (e.g. m-1.kg.s-2 for a pressure),
 * found by formatting a unit's definition in base units and dropping its scale factor and
 * offset. Plain numbers are "wildcards": SI values of whatever dimension the context wants
 * (Hopsan models write bare SI numbers everywhere).
 * Additions to the UDUNITS-2 database (ARCHITECTURE §6): rev = 2*pi rad, deg = degree.
 *
 * The database is read when a value first needs it, not when the registry is made: reading
 * it (ut_read_xml) costs about 25 million instructions, more than importing and
 * initialising a Hopsan model, whose values are bare SI numbers that never need it. A unit
 * string of a type table is checked at registration against the list of the built-in
 * library's unit strings (units_known.c, each checked against UDUNITS-2 by the test
 * kernel/units_known) and only parsed, loading the database, when it is not in it.
 *
 * Threads: UDUNITS-2 is not thread-safe. Its unit parser keeps its state in globals
 * ("thread-compatible but not thread-safe: multi-threaded access must be externally
 * synchronized", lib/parser.y), as do the status every call sets (lib/status.c), the
 * database reader (lib/xml.c) and the error handler. Every call into it is made with
 * ut_lock held, one lock for the process, so that models on several threads may evaluate
 * their parameters at the same time. Nothing else is serialised: the step loop never
 * calls it.
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <udunits2.h>

#include <hoplite/alloc.h>
#include <hoplite/component.h>

#include "units.h"

struct hl_units {
    ut_system *sys; /* NULL until a value needs it (or when it failed to load) */
    ut_unit *one;
    int tried;      /* ut_read_xml was called */
};

/* Every call into UDUNITS-2 is made with this held (above). */
static pthread_mutex_t ut_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_once_t atfork_once = PTHREAD_ONCE_INIT;

/* A child forked while another thread held the lock (the worker pool forks) would wait for
 * it forever: the lock is taken around fork() and released on both sides. */
static void before_fork(void)
{
    pthread_mutex_lock(&ut_lock);
}

static void after_fork(void)
{
    pthread_mutex_unlock(&ut_lock);
}

static void install_atfork(void)
{
    pthread_atfork(before_fork, after_fork, after_fork);
}

static void lock(void)
{
    pthread_mutex_lock(&ut_lock);
}

static void unlock(void)
{
    pthread_mutex_unlock(&ut_lock);
}

/* Read the database now, once (ut_lock held). 0 when it cannot be read. */
static int loaded(const hl_units *cu)
{
    hl_units *u = (hl_units *)cu; /* loading is invisible to the const caller */
    if (u->sys || u->tried)
        return u->sys != NULL;
    u->tried = 1;
    /* The handler is process-wide in UDUNITS; ut_ignore keeps the library silent. */
    ut_set_error_message_handler(ut_ignore);
    u->sys = ut_read_xml(NULL);
    if (!u->sys)
        return 0;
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
    return 1;
}

struct hl_dim {
    int wild;
    ut_unit *u; /* NULL when wild */
};

hl_units *hl_units_create(hl_diag *d)
{
    pthread_once(&atfork_once, install_atfork);
    hl_units *u = hl_calloc(1, sizeof *u);
    if (!u) {
        hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory for the unit system");
        return NULL;
    }
    /* The database is read later (loaded()); that it is there is checked now, so that a
     * missing database is said where it was before, when the registry is made. */
    lock();
    ut_status st;
    const char *path = ut_get_path_xml(NULL, &st);
    FILE *f = path ? fopen(path, "r") : NULL;
    unlock();
    if (!f) {
        hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                      "cannot load the UDUNITS-2 database (install udunits-bin / "
                      "libudunits2-data, or set UDUNITS2_XML_PATH)");
        free(u);
        return NULL;
    }
    fclose(f);
    return u;
}

void hl_units_destroy(hl_units *u)
{
    if (!u)
        return;
    if (u->sys) {
        lock();
        ut_free_system(u->sys); /* frees `one` too */
        unlock();
    }
    free(u);
}

int hl_units_loaded(const hl_units *u)
{
    lock();
    int r = u->sys != NULL;
    unlock();
    return r;
}

/* Same dimension (ut_lock held). ut_are_convertible() also accepts reciprocal units (it would convert s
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

/* ut_lock held. */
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
    lock();
    ut_unit *c = ut_clone(a->u);
    hl_dim *d = c ? dim_new(c) : NULL;
    unlock();
    return d;
}

void hl_dim_free(hl_dim *d)
{
    if (!d)
        return;
    if (d->u) {
        lock();
        ut_free(d->u);
        unlock();
    }
    free(d);
}

int hl_dim_is_wild(const hl_dim *d)
{
    return d->wild;
}

/* The SI-coherent unit of `unit`: its definition in base units without scale or offset
 * (ut_lock held). */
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

/* ut_lock held; NULL when the database cannot be read or the unit does not parse. */
static ut_unit *parse_unit(const hl_units *u, const char *unit)
{
    if (!loaded(u))
        return NULL;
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
    if (strcmp(unit, HL_UNIT_ANY) == 0 || hl_units_known(unit))
        return 1;
    lock();
    ut_unit *r = parse_unit(u, unit);
    if (r)
        ut_free(r);
    unlock();
    return r != NULL;
}

hl_status hl_units_parse(const hl_units *u, const char *unit, hl_dim **dim)
{
    lock();
    ut_unit *r = parse_unit(u, unit);
    ut_unit *si = r ? si_of(u, r) : NULL;
    if (r)
        ut_free(r);
    *dim = si ? dim_new(si) : NULL;
    unlock();
    if (!si)
        return HL_ERR_UNIT;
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
    lock();
    hl_status st = HL_ERR_UNIT;
    ut_unit *r = parse_unit(u, unit);
    ut_unit *s = r ? si_of(u, r) : NULL;
    cv_converter *cv = s ? ut_get_converter(r, s) : NULL;
    if (r)
        ut_free(r);
    if (cv) {
        *si = snap_decimal(cv_convert_double(cv, value));
        cv_free(cv);
        *dim = dim_new(s);
        st = *dim ? HL_OK : HL_ERR_NOMEM;
    } else if (s) {
        ut_free(s);
    }
    unlock();
    return st;
}

hl_status hl_units_from_si(const hl_units *u, const hl_dim *dim, double si,
                           const char *declared, double *out)
{
    if (dim->wild || (declared && strcmp(declared, HL_UNIT_ANY) == 0)) {
        *out = si;
        return HL_OK;
    }
    lock();
    hl_status st = HL_ERR_UNIT;
    ut_unit *decl = parse_unit(u, declared ? declared : "");
    cv_converter *cv = decl && same_dim(u, dim->u, decl) ? ut_get_converter(dim->u, decl) : NULL;
    if (decl)
        ut_free(decl);
    if (cv) {
        *out = snap_decimal(cv_convert_double(cv, si));
        cv_free(cv);
        st = HL_OK;
    }
    unlock();
    return st;
}

hl_dim *hl_dim_mul(const hl_units *u, const hl_dim *a, const hl_dim *b)
{
    if (a->wild && b->wild)
        return hl_dim_wild();
    if (a->wild)
        return hl_dim_copy(u, b);
    if (b->wild)
        return hl_dim_copy(u, a);
    lock();
    ut_unit *r = ut_multiply(a->u, b->u);
    hl_dim *d = r ? dim_new(r) : NULL;
    unlock();
    return d;
}

hl_dim *hl_dim_div(const hl_units *u, const hl_dim *a, const hl_dim *b)
{
    if (a->wild && b->wild)
        return hl_dim_wild();
    if (b->wild)
        return hl_dim_copy(u, a);
    lock();
    /* a plain number over a dimension: the number is taken as dimensionless */
    ut_unit *r = a->wild ? ut_invert(b->u) : ut_divide(a->u, b->u);
    hl_dim *d = r ? dim_new(r) : NULL;
    unlock();
    return d;
}

hl_dim *hl_dim_pow(const hl_units *u, const hl_dim *a, int power)
{
    if (a->wild)
        return hl_dim_wild();
    (void)u;
    lock();
    ut_unit *r = ut_raise(a->u, power);
    hl_dim *d = r ? dim_new(r) : NULL;
    unlock();
    return d;
}

hl_dim *hl_dim_root(const hl_units *u, const hl_dim *a, int root)
{
    if (a->wild)
        return hl_dim_wild();
    (void)u;
    lock();
    ut_unit *r = ut_root(a->u, root);
    hl_dim *d = r ? dim_new(r) : NULL;
    unlock();
    return d;
}

hl_dim *hl_dim_add(const hl_units *u, const hl_dim *a, const hl_dim *b)
{
    if (a->wild)
        return hl_dim_copy(u, b);
    if (b->wild)
        return hl_dim_copy(u, a);
    lock();
    int same = same_dim(u, a->u, b->u);
    unlock();
    return same ? hl_dim_copy(u, a) : NULL;
}

int hl_dim_is_one(const hl_units *u, const hl_dim *a)
{
    if (a->wild)
        return 1;
    lock();
    int one = ut_are_convertible(a->u, u->one);
    unlock();
    return one;
}

void hl_dim_format(const hl_units *u, const hl_dim *a, char *buf, size_t n)
{
    (void)u;
    if (a->wild) {
        snprintf(buf, n, "a plain number");
        return;
    }
    lock();
    if (ut_format(a->u, buf, n, UT_ASCII) < 0)
        snprintf(buf, n, "?");
    unlock();
}
