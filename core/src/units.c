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

#include "map.h"
#include "units.h"

/* A unit string as written in values ("bar", "L/min") or declared by a type ("m^3"), parsed
 * once: building a model converts every value through one of a few dozen units, and UDUNITS
 * parses, formats and parses again for each (most of what checking a large model cost). */
typedef struct unit_entry {
    ut_unit *unit;         /* the unit */
    ut_unit *si;           /* its SI-coherent unit (si_of) */
    cv_converter *to_si;   /* unit -> si */
    cv_converter *from_si; /* si -> unit */
} unit_entry;

/* Distinct unit strings kept; later ones are converted the slow way (the cache lives as
 * long as the registry, and a file can name any number of units). */
enum { UNIT_CACHE_MAX = 512 };

struct hl_units {
    ut_system *sys; /* NULL until a value needs it (or when it failed to load) */
    ut_unit *one;
    int tried;      /* ut_read_xml was called */
    /* the unit cache: text -> index in cache[]; guarded by ut_lock (a registry, and so its
     * unit system, may serve models built on several threads) */
    hl_map index;
    unit_entry cache[UNIT_CACHE_MAX];
    size_t ncache;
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
    lock();
    for (size_t i = 0; i < u->ncache; i++) {
        ut_free(u->cache[i].unit);
        ut_free(u->cache[i].si);
        cv_free(u->cache[i].to_si);
        cv_free(u->cache[i].from_si);
    }
    if (u->sys)
        ut_free_system(u->sys); /* frees `one` too */
    unlock();
    hl_map_free(&u->index);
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

/* The cache entry of `text`, made on first use; NULL when it cannot be (the unit does not
 * parse, the cache is full, memory ran out: the caller takes the slow way, which reports
 * what went wrong). ut_lock held. */
static const unit_entry *cached(hl_units *u, const char *text)
{
    size_t i;
    if (hl_map_get(&u->index, text, &i))
        return &u->cache[i];
    if (u->ncache == UNIT_CACHE_MAX)
        return NULL;
    unit_entry e = {parse_unit(u, text), NULL, NULL, NULL};
    e.si = e.unit ? si_of(u, e.unit) : NULL;
    e.to_si = e.si ? ut_get_converter(e.unit, e.si) : NULL;
    e.from_si = e.si ? ut_get_converter(e.si, e.unit) : NULL;
    if (!e.to_si || !e.from_si || hl_map_put(&u->index, text, u->ncache) < 0) {
        ut_free(e.unit);
        ut_free(e.si);
        cv_free(e.to_si);
        cv_free(e.from_si);
        return NULL;
    }
    u->cache[u->ncache] = e;
    return &u->cache[u->ncache++];
}

/* The cached conversion of value in `text` to SI (to_si) or of an SI value of dimension
 * dim to `text` (dim given): 1 and *out, *si_unit (a copy of the entry's SI unit, for
 * to_si) when the cache has it, 0 when the caller must take the slow way. ut_lock held. */
static int convert_cached(const hl_units *uc, const char *text, const ut_unit *dim,
                          double value, double *out, ut_unit **si_unit)
{
    hl_units *u = (hl_units *)uc; /* the cache only: what a conversion returns is the same */
    const unit_entry *e = cached(u, text);
    int ok = 0;
    if (e && !dim) {
        *si_unit = ut_clone(e->si);
        ok = *si_unit != NULL;
        if (ok)
            *out = cv_convert_double(e->to_si, value);
    } else if (e && ut_compare(dim, e->si) == 0) {
        *out = cv_convert_double(e->from_si, value);
        ok = 1;
    }
    return ok;
}

hl_status hl_units_to_si(const hl_units *u, const char *unit, double value, double *si,
                         hl_dim **dim)
{
    lock();
    hl_status st = HL_ERR_UNIT;
    ut_unit *su = NULL;
    double v;
    if (convert_cached(u, unit, NULL, value, &v, &su)) {
        *si = snap_decimal(v);
        *dim = dim_new(su);
        unlock();
        return *dim ? HL_OK : HL_ERR_NOMEM;
    }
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
    double v;
    if (convert_cached(u, declared ? declared : "", dim->u, si, &v, NULL)) {
        unlock();
        *out = snap_decimal(v);
        return HL_OK;
    }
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

/* hoplite's unit spelling (docs/netlist.md, "Units"), one in everything it prints: symbols
 * of UDUNITS-2, a product with '*', integer powers with '^', at most one '/' with a
 * product after it in parentheses: "m^3/(s*Pa)", "N*s/m", "1/s". A dimension the built-in
 * library's tables name is spelled as they do (pressure "Pa", not "m-1.kg.s-2"); the
 * first of this list that matches wins (1/s rather than Hz or rad/s). */
static const char *const preferred[] = {
    "Pa",   "m^3/s", "m^3/(s*Pa)", "N",      "N*s/m",  "N/m", "Pa*s", "Pa*s/m^3",
    "Pa*s^2/m^3", "kg*m^2", "kg/m^3", "m/s", "m/s^2", "m^2", "m^3", "1/s",
};

/* UDUNITS' ASCII form of an SI-coherent unit ("m3.s-1", "m-1.kg.s-2") in the spelling
 * above ("m^3/s", "kg/(m*s^2)"); 0 when it is not a plain product of powers (left as it
 * is then). */
static int restyle(const char *in, char *buf, size_t n)
{
    char num[256] = "", den[256] = "";
    size_t nn = 0, nd = 0;
    const char *p = in;
    while (*p) {
        const char *sym = p;
        while ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || *p == '_')
            p++;
        size_t len = (size_t)(p - sym);
        long e = 1;
        if (*p == '-' || (*p >= '0' && *p <= '9')) {
            char *end;
            e = strtol(p, &end, 10);
            p = end;
        }
        if (!len || e == 0 || (*p && *p != '.') || len > 32)
            return 0;
        if (*p == '.')
            p++;
        char f[48];
        long a = e < 0 ? -e : e;
        if (a == 1)
            snprintf(f, sizeof f, "%.*s", (int)len, sym);
        else
            snprintf(f, sizeof f, "%.*s^%ld", (int)len, sym, a);
        char *side = e > 0 ? num : den;
        size_t *cnt = e > 0 ? &nn : &nd;
        size_t used = strlen(side);
        if (used + strlen(f) + 2 >= sizeof num)
            return 0;
        snprintf(side + used, sizeof num - used, "%s%s", *cnt ? "*" : "", f);
        ++*cnt;
    }
    if (!nn && !nd)
        return 0;
    if (!nd)
        snprintf(buf, n, "%s", num);
    else if (nd == 1)
        snprintf(buf, n, "%s/%s", nn ? num : "1", den);
    else
        snprintf(buf, n, "%s/(%s)", nn ? num : "1", den);
    return 1;
}

void hl_dim_format(const hl_units *u, const hl_dim *a, char *buf, size_t n)
{
    if (a->wild) {
        snprintf(buf, n, "a plain number");
        return;
    }
    lock();
    if (ut_are_convertible(a->u, u->one)) {
        unlock();
        snprintf(buf, n, "1");
        return;
    }
    for (size_t i = 0; i < sizeof preferred / sizeof preferred[0]; i++) {
        const unit_entry *e = cached((hl_units *)u, preferred[i]);
        if (e && ut_compare(a->u, e->si) == 0) {
            unlock();
            snprintf(buf, n, "%s", preferred[i]);
            return;
        }
    }
    char raw[256];
    if (ut_format(a->u, raw, sizeof raw, UT_ASCII) < 0)
        snprintf(buf, n, "?");
    else if (!restyle(raw, buf, n))
        snprintf(buf, n, "%s", raw);
    unlock();
}
