/* hoplite tests — the netlist of a long chain, for the cost tests and benchmarks
 * (tests/unit/test_cost.c, tests/bench/bench_check.c).
 *
 *   hydraulic: a pressure source, n/2 pairs of a laminar orifice and a volume, an orifice
 *              and a tank (n/2*2 + 4 components, 2 per pair + 4 connections);
 *   signal:    a step and n gains in series (n + 1 components), listed last-first when
 *              `reverse` is set so that the S group's sort cannot place them in load order;
 *   mixed:     both, n/2 components each.
 * Every component name is padded with '_' to name_len characters (0: as short as they
 * come), so that long names can be tried.
 */
#ifndef HOPLITE_CHAIN_NETLIST_H
#define HOPLITE_CHAIN_NETLIST_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum { CHAIN_HYDRAULIC, CHAIN_SIGNAL, CHAIN_MIXED } chain_kind;

typedef struct chain_buf {
    char *s;
    size_t n, cap;
    int failed;
} chain_buf;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static inline void chain_put(chain_buf *b, const char *fmt, ...)
{
    if (b->failed)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->failed = 1;
            return;
        }
        if ((size_t)k < b->cap - b->n) {
            b->n += (size_t)k;
            return;
        }
        size_t cap = 2 * b->cap + (size_t)k + 1;
        char *s = realloc(b->s, cap);
        if (!s) {
            b->failed = 1;
            return;
        }
        b->s = s;
        b->cap = cap;
    }
}

/* prefix + i, padded with '_' to len characters, into out (room for len + 32). */
static inline const char *chain_name(char *out, const char *prefix, size_t i, size_t len)
{
    int k = sprintf(out, "%s%zu", prefix, i);
    size_t n = (size_t)k;
    while (n < len)
        out[n++] = '_';
    out[n] = '\0';
    return out;
}

static inline void chain_hydraulic(chain_buf *b, size_t pairs, size_t len, chain_buf *con)
{
    char *o = malloc(len + 32), *v = malloc(len + 32), *prev = malloc(len + 40);
    if (!o || !v || !prev) {
        b->failed = 1;
        free(o);
        free(v);
        free(prev);
        return;
    }
    chain_put(b, "  <component type=\"hydraulic.pressure_source\" name=\"src\">"
                 "<param name=\"p\" value=\"100 bar\"/></component>\n");
    strcpy(prev, "src.P1");
    for (size_t i = 0; i < pairs; i++) {
        chain_name(o, "o", i, len);
        chain_name(v, "v", i, len);
        chain_put(b, "  <component type=\"hydraulic.laminar_orifice\" name=\"%s\">"
                     "<param name=\"Kc\" value=\"1e-11\"/></component>\n", o);
        chain_put(b, "  <component type=\"hydraulic.volume\" name=\"%s\">"
                     "<param name=\"V\" value=\"0.5 L\"/></component>\n", v);
        chain_put(con, "  <connect from=\"%s\" to=\"%s.P1\"/>\n", prev, o);
        chain_put(con, "  <connect from=\"%s.P2\" to=\"%s.P1\"/>\n", o, v);
        sprintf(prev, "%s.P2", v);
    }
    chain_put(b, "  <component type=\"hydraulic.laminar_orifice\" name=\"oend\">"
                 "<param name=\"Kc\" value=\"1e-11\"/></component>\n"
                 "  <component type=\"hydraulic.tank\" name=\"tank\"/>\n");
    chain_put(con, "  <connect from=\"%s\" to=\"oend.P1\"/>\n"
                   "  <connect from=\"oend.P2\" to=\"tank.P1\"/>\n", prev);
    free(o);
    free(v);
    free(prev);
}

static inline void chain_signal(chain_buf *b, size_t n, int reverse, size_t len, chain_buf *con)
{
    char *g = malloc(len + 32), *prev = malloc(len + 40);
    if (!g || !prev) {
        b->failed = 1;
        free(g);
        free(prev);
        return;
    }
    chain_put(b, "  <component type=\"signal.step\" name=\"u\"/>\n");
    for (size_t i = 0; i < n; i++)
        chain_put(b, "  <component type=\"signal.gain\" name=\"%s\">"
                     "<param name=\"k\" value=\"1\"/></component>\n",
                  chain_name(g, "g", reverse ? n - 1 - i : i, len));
    strcpy(prev, "u.out");
    for (size_t i = 0; i < n; i++) {
        chain_name(g, "g", i, len);
        chain_put(con, "  <connect from=\"%s\" to=\"%s.in\"/>\n", prev, g);
        sprintf(prev, "%s.out", g);
    }
    free(g);
    free(prev);
}

/* The netlist (malloc'd, NUL-terminated, length in *len), or NULL when out of memory. */
static inline char *chain_netlist(size_t n, chain_kind kind, int reverse, size_t name_len,
                                  size_t *len)
{
    chain_buf b = {0}, con = {0};
    chain_put(&b, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                  "<model name=\"chain\" version=\"1\">\n"
                  "  <simulation start=\"0\" stop=\"0.001\" step=\"1e-5\" samples=\"11\"/>\n");
    if (kind != CHAIN_SIGNAL)
        chain_hydraulic(&b, (kind == CHAIN_MIXED ? n / 2 : n) / 2, name_len, &con);
    if (kind != CHAIN_HYDRAULIC)
        chain_signal(&b, kind == CHAIN_MIXED ? n / 2 : n, reverse, name_len, &con);
    chain_put(&b, "%s</model>\n", con.s ? con.s : "");
    free(con.s);
    if (b.failed || con.failed) {
        free(b.s);
        return NULL;
    }
    *len = b.n;
    return b.s;
}

#endif
