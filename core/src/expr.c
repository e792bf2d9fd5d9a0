/* hoplite — parameter expressions with units.
 *
 * Grammar (whitespace ignored between tokens):
 *   value   := expr
 *   expr    := term (("+" | "-") term)*
 *   term    := unary (("*" | "/") unary)*
 *   unary   := ("-" | "+") unary | power
 *   power   := primary ["^" unary]  right-associative
 *   primary := number [unit] | name | name "(" expr ("," expr)* ")" | "(" expr ")"
 * A unit follows a number directly ("20 L/min", "p_sys - 1 bar", "0.00035 (L/min)/bar") and
 * runs to the next blank, ',' or '+' outside parentheses (or an unmatched ')'); the number
 * is converted to SI at once.
 * Names are model parameters (looked up through the caller's scope chain), then the
 * constant `pi`. Functions: sqrt abs exp log log10 sin cos tan asin acos atan atan2 min max
 * floor ceil. Dimensions travel with values (units.c): + and - need equal dimensions,
 * sqrt halves them, ^ takes an integer (or 0.5) exponent on a dimensioned base, the other
 * functions need dimensionless arguments.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>

#include "expr.h"

enum { EXPR_MAX_DEPTH = 200 };

typedef struct {
    const hl_units *u;
    const char *text;
    const char *p;
    hl_expr_lookup lookup;
    void *ctx;
    hl_diag *d;
    hl_where w;
    int depth;
    hl_status err; /* first error */
} parser;

typedef struct {
    double v;
    hl_dim *dim;
} val;

static void skip(parser *ps)
{
    while (*ps->p == ' ' || *ps->p == '\t' || *ps->p == '\n' || *ps->p == '\r')
        ps->p++;
}

static int fail(parser *ps, hl_status s, const char *what)
{
    if (ps->err == HL_OK) {
        ps->err = s;
        hl_diag_error(ps->d, s, ps->w, "%s in '%s' (at position %d)", what, ps->text,
                      (int)(ps->p - ps->text) + 1);
    }
    return 0;
}

static int parse_expr(parser *ps, val *out);

static int dim_fail(parser *ps, const char *op, const hl_dim *a, const hl_dim *b)
{
    char da[128], db[128], msg[400];
    hl_dim_format(ps->u, a, da, sizeof da);
    if (b) {
        hl_dim_format(ps->u, b, db, sizeof db);
        snprintf(msg, sizeof msg, "'%s' of incompatible units (%s and %s)", op, da, db);
    } else {
        snprintf(msg, sizeof msg, "'%s' needs a dimensionless argument, got %s", op, da);
    }
    return fail(ps, HL_ERR_UNIT, msg);
}

static int call_func(parser *ps, const char *fn, val *args, int nargs, val *out)
{
    static const struct {
        const char *name;
        double (*f)(double);
    } f1[] = {{"exp", exp},   {"log", log},   {"log10", log10}, {"sin", sin},
              {"cos", cos},   {"tan", tan},   {"asin", asin},   {"acos", acos},
              {"atan", atan}, {"floor", floor}, {"ceil", ceil}};
    if (strcmp(fn, "sqrt") == 0 || strcmp(fn, "abs") == 0) {
        if (nargs != 1)
            return fail(ps, HL_ERR_EXPR, "wrong number of arguments");
        int is_sqrt = fn[0] == 's';
        if (is_sqrt && args[0].v < 0)
            return fail(ps, HL_ERR_EXPR, "sqrt of a negative number");
        out->v = is_sqrt ? sqrt(args[0].v) : fabs(args[0].v);
        out->dim = is_sqrt ? hl_dim_root(ps->u, args[0].dim, 2) : hl_dim_copy(ps->u, args[0].dim);
        if (!out->dim)
            return fail(ps, HL_ERR_UNIT, "sqrt of a unit with odd powers");
        return 1;
    }
    if (strcmp(fn, "min") == 0 || strcmp(fn, "max") == 0 || strcmp(fn, "atan2") == 0) {
        if (nargs != 2)
            return fail(ps, HL_ERR_EXPR, "wrong number of arguments");
        hl_dim *d = hl_dim_add(ps->u, args[0].dim, args[1].dim);
        if (!d)
            return dim_fail(ps, fn, args[0].dim, args[1].dim);
        if (fn[0] == 'a') {
            out->v = atan2(args[0].v, args[1].v);
            hl_dim_free(d);
            out->dim = hl_dim_wild();
        } else {
            out->v = fn[1] == 'i' ? fmin(args[0].v, args[1].v) : fmax(args[0].v, args[1].v);
            out->dim = d;
        }
        return out->dim != NULL;
    }
    for (size_t i = 0; i < sizeof f1 / sizeof f1[0]; i++) {
        if (strcmp(fn, f1[i].name) != 0)
            continue;
        if (nargs != 1)
            return fail(ps, HL_ERR_EXPR, "wrong number of arguments");
        if (!hl_dim_is_one(ps->u, args[0].dim))
            return dim_fail(ps, fn, args[0].dim, NULL);
        out->v = f1[i].f(args[0].v);
        out->dim = hl_dim_wild();
        return out->dim != NULL;
    }
    return fail(ps, HL_ERR_EXPR, "unknown function");
}

static int parse_primary(parser *ps, val *out)
{
    skip(ps);
    const char *p = ps->p;
    if (isdigit((unsigned char)*p) || (*p == '.' && isdigit((unsigned char)p[1]))) {
        /* digits [. digits] [e [+-] digits]; no hex, inf or nan */
        const char *q = p;
        while (isdigit((unsigned char)*q))
            q++;
        if (*q == '.') {
            q++;
            while (isdigit((unsigned char)*q))
                q++;
        }
        if ((*q == 'e' || *q == 'E') &&
            (isdigit((unsigned char)q[1]) ||
             ((q[1] == '+' || q[1] == '-') && isdigit((unsigned char)q[2])))) {
            q += 2;
            while (isdigit((unsigned char)*q))
                q++;
        }
        char buf[64];
        size_t n = (size_t)(q - p);
        if (n >= sizeof buf)
            return fail(ps, HL_ERR_EXPR, "number too long");
        memcpy(buf, p, n);
        buf[n] = '\0';
        out->v = strtod(buf, NULL);
        ps->p = q;
        /* a unit right after a number: "20 L/min", "p_sys - 1 bar", "0.00035 (L/min)/bar",
         * "2 L/(min*bar)". The unit runs to the next blank, ',' or '+' outside parentheses,
         * or to a ')' that closes a parenthesis opened before the number. */
        const char *u = q;
        while (*u == ' ' || *u == '\t')
            u++;
        if (isalpha((unsigned char)*u) || *u == '%' || *u == '(' || (unsigned char)*u >= 0x80) {
            const char *e = u;
            int depth = 0;
            for (; *e; e++) {
                if (*e == '(') {
                    depth++;
                } else if (*e == ')') {
                    if (depth == 0)
                        break;
                    depth--;
                } else if (depth == 0 && (*e == ' ' || *e == '\t' || *e == ',' || *e == '+')) {
                    break;
                }
            }
            char unit[128];
            size_t ul = (size_t)(e - u);
            if (ul >= sizeof unit)
                return fail(ps, HL_ERR_UNIT, "unit too long");
            memcpy(unit, u, ul);
            unit[ul] = '\0';
            double si;
            if (hl_units_to_si(ps->u, unit, out->v, &si, &out->dim) != HL_OK) {
                char msg[200];
                snprintf(msg, sizeof msg, "unknown unit '%s'", unit);
                ps->p = u;
                return fail(ps, HL_ERR_UNIT, msg);
            }
            out->v = si;
            ps->p = e;
            return 1;
        }
        out->dim = hl_dim_wild();
        return out->dim != NULL;
    }
    if (isalpha((unsigned char)*p) || *p == '_') {
        const char *q = p;
        while (isalnum((unsigned char)*q) || *q == '_')
            q++;
        char name[128];
        size_t n = (size_t)(q - p);
        if (n >= sizeof name)
            return fail(ps, HL_ERR_EXPR, "name too long");
        memcpy(name, p, n);
        name[n] = '\0';
        ps->p = q;
        skip(ps);
        if (*ps->p == '(') {
            ps->p++;
            val args[2] = {{0, NULL}, {0, NULL}};
            int nargs = 0, ok = 1;
            skip(ps);
            if (*ps->p != ')') {
                for (;;) {
                    val a = {0, NULL};
                    if (!parse_expr(ps, &a)) {
                        ok = 0;
                        break;
                    }
                    if (nargs < 2)
                        args[nargs] = a;
                    else
                        hl_dim_free(a.dim);
                    nargs++;
                    skip(ps);
                    if (*ps->p == ',') {
                        ps->p++;
                        continue;
                    }
                    break;
                }
            }
            if (ok && *ps->p != ')')
                ok = fail(ps, HL_ERR_EXPR, "expected ')'");
            if (ok) {
                ps->p++;
                ok = call_func(ps, name, args, nargs > 2 ? 3 : nargs, out);
            }
            hl_dim_free(args[0].dim);
            hl_dim_free(args[1].dim);
            return ok;
        }
        hl_status s = ps->lookup ? ps->lookup(ps->ctx, name, &out->v, &out->dim)
                                 : HL_ERR_UNKNOWN_NAME;
        if (s == HL_ERR_UNKNOWN_NAME && strcmp(name, "pi") == 0) {
            out->v = M_PI;
            out->dim = hl_dim_wild();
            return out->dim != NULL;
        }
        if (s == HL_ERR_UNKNOWN_NAME) {
            char msg[200];
            snprintf(msg, sizeof msg, "undefined name '%s'", name);
            ps->p = p;
            return fail(ps, HL_ERR_EXPR, msg);
        }
        if (s != HL_OK) {
            /* the lookup reported it (cycle, error in the referenced parameter) */
            if (ps->err == HL_OK)
                ps->err = s;
            return 0;
        }
        return 1;
    }
    if (*p == '(') {
        ps->p++;
        if (!parse_expr(ps, out))
            return 0;
        skip(ps);
        if (*ps->p != ')') {
            hl_dim_free(out->dim);
            out->dim = NULL;
            return fail(ps, HL_ERR_EXPR, "expected ')'");
        }
        ps->p++;
        return 1;
    }
    return fail(ps, HL_ERR_EXPR, *p ? "unexpected character" : "unexpected end");
}

static int parse_unary(parser *ps, val *out);

static int parse_power(parser *ps, val *out)
{
    if (!parse_primary(ps, out))
        return 0;
    skip(ps);
    if (*ps->p != '^')
        return 1;
    ps->p++;
    val e = {0, NULL};
    if (!parse_unary(ps, &e)) {
        hl_dim_free(out->dim);
        out->dim = NULL;
        return 0;
    }
    int ok = 1;
    hl_dim *nd = NULL;
    if (!hl_dim_is_one(ps->u, e.dim)) {
        ok = dim_fail(ps, "^", e.dim, NULL);
    } else if (hl_dim_is_wild(out->dim) || hl_dim_is_one(ps->u, out->dim)) {
        nd = hl_dim_copy(ps->u, out->dim);
    } else if (e.v == floor(e.v) && fabs(e.v) <= 16) {
        nd = hl_dim_pow(ps->u, out->dim, (int)e.v);
    } else if (e.v == 0.5) {
        nd = hl_dim_root(ps->u, out->dim, 2);
    } else {
        ok = fail(ps, HL_ERR_UNIT, "a dimensioned value can only be raised to a whole power");
    }
    if (ok && !nd)
        ok = fail(ps, HL_ERR_UNIT, "cannot raise this unit to that power");
    if (ok)
        out->v = pow(out->v, e.v);
    hl_dim_free(e.dim);
    hl_dim_free(out->dim);
    out->dim = nd;
    return ok;
}

static int parse_unary(parser *ps, val *out)
{
    skip(ps);
    if (++ps->depth > EXPR_MAX_DEPTH)
        return fail(ps, HL_ERR_LIMIT, "expression nested too deeply");
    int r;
    if (*ps->p == '-' || *ps->p == '+') {
        int neg = *ps->p == '-';
        ps->p++;
        r = parse_unary(ps, out);
        if (r && neg)
            out->v = -out->v;
    } else {
        r = parse_power(ps, out);
    }
    ps->depth--;
    return r;
}

static int parse_term(parser *ps, val *out)
{
    if (!parse_unary(ps, out))
        return 0;
    for (;;) {
        skip(ps);
        char op = *ps->p;
        if (op != '*' && op != '/')
            return 1;
        ps->p++;
        val b = {0, NULL};
        if (!parse_unary(ps, &b)) {
            hl_dim_free(out->dim);
            out->dim = NULL;
            return 0;
        }
        hl_dim *nd = op == '*' ? hl_dim_mul(ps->u, out->dim, b.dim)
                               : hl_dim_div(ps->u, out->dim, b.dim);
        out->v = op == '*' ? out->v * b.v : out->v / b.v;
        hl_dim_free(b.dim);
        hl_dim_free(out->dim);
        out->dim = nd;
        if (!nd)
            return fail(ps, HL_ERR_UNIT, "cannot combine these units");
    }
}

static int parse_expr(parser *ps, val *out)
{
    if (++ps->depth > EXPR_MAX_DEPTH)
        return fail(ps, HL_ERR_LIMIT, "expression nested too deeply");
    if (!parse_term(ps, out)) {
        ps->depth--;
        return 0;
    }
    for (;;) {
        skip(ps);
        char op = *ps->p;
        if (op != '+' && op != '-')
            break;
        ps->p++;
        val b = {0, NULL};
        if (!parse_term(ps, &b)) {
            hl_dim_free(out->dim);
            out->dim = NULL;
            ps->depth--;
            return 0;
        }
        hl_dim *nd = hl_dim_add(ps->u, out->dim, b.dim);
        if (!nd) {
            dim_fail(ps, op == '+' ? "+" : "-", out->dim, b.dim);
            hl_dim_free(b.dim);
            hl_dim_free(out->dim);
            out->dim = NULL;
            ps->depth--;
            return 0;
        }
        out->v = op == '+' ? out->v + b.v : out->v - b.v;
        hl_dim_free(b.dim);
        hl_dim_free(out->dim);
        out->dim = nd;
    }
    ps->depth--;
    return 1;
}

hl_status hl_expr_eval(const hl_units *u, const char *text, hl_expr_lookup lookup, void *ctx,
                       double *v, hl_dim **dim, hl_diag *d, hl_where w)
{
    parser ps = {u, text, text, lookup, ctx, d, w, 0, HL_OK};
    val r = {0, NULL};
    *dim = NULL;
    skip(&ps);
    if (*ps.p == '\0') {
        fail(&ps, HL_ERR_EXPR, "empty value");
        return ps.err;
    }
    /* "200 bar(g)", "5 bar(a)": a gauge or absolute mark would read as a product with the
     * unit in parentheses (gram, are), a valid but meaningless dimension */
    for (const char *q = strchr(text, '('); q; q = strchr(q + 1, '(')) {
        if (q > text && isalpha((unsigned char)q[-1]) && (q[1] == 'g' || q[1] == 'a') &&
            q[2] == ')') {
            ps.p = q;
            fail(&ps, HL_ERR_UNIT,
                 q[1] == 'g' ? "'(g)' is not a unit: pressures are absolute in hoplite, so "
                               "write a gauge pressure with the tank's added, e.g. '200 bar + "
                               "1 bar' (1 bar: hydraulic.tank's default)"
                             : "'(a)' is not a unit: pressures are absolute in hoplite already; "
                               "leave it out");
            return ps.err;
        }
    }
    if (!parse_expr(&ps, &r)) {
        hl_dim_free(r.dim);
        /* Every syntax, unit and lookup failure records its error; a parse that failed
         * without one lost an allocation (a dimension could not be made). */
        if (ps.err == HL_OK)
            fail(&ps, HL_ERR_NOMEM, "out of memory evaluating the expression");
        return ps.err;
    }
    skip(&ps);
    if (*ps.p != '\0') {
        hl_dim_free(r.dim);
        fail(&ps, HL_ERR_EXPR, "unexpected text after the expression");
        return ps.err;
    }
    if (!isfinite(r.v)) {
        hl_dim_free(r.dim);
        fail(&ps, HL_ERR_EXPR, "the value is not a finite number");
        return ps.err;
    }
    *v = r.v;
    *dim = r.dim;
    return HL_OK;
}
